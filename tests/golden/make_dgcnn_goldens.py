#!/usr/bin/env python3
"""Writes tests/golden/data/dgcnn_{edgeconv,classifier,segmenter}.safetensors for
tests/golden/dgcnn_golden_test.cpp (CI never runs this).

The models are written here in the reference's unfused form (WangYueFt/dgcnn
pytorch/model.py, (B, C, N) layout): kNN from -|x_i|^2 + 2 x_i.x_j - |x_j|^2 and
topk (self included), get_graph_feature -> (B, 2C, N, k) = [x_j - x_i, x_i],
Conv2d(1x1, no bias) + BatchNorm2d + LeakyReLU(0.2) + max over k, rebuilt on the
current features at every layer.

  edgeconv    one EdgeConv layer, x (2, 48, 5) as its own features (k = 8, 5 -> 12)
  classifier  DGCNN with small widths: EdgeConv 16, 32 -> conv3 emb 64 (+bn3) ->
              max || mean -> linear1 32 (no bias) + bn4 -> linear2 16 + bn5 ->
              linear3 5 classes; x (4, 32, 3), k = 8, dropout p = 0 (it is random);
              loss: DGCNN's cal_loss (label smoothing eps = 0.2: 1 - eps on the
              class, eps / (C - 1) elsewhere), mean over the batch.
  segmenter   DGCNN_semseg (antao97/dgcnn.pytorch) with small widths: conv1 + conv2
              on every edge (first graph: kNN of xyz), conv3 + conv4, conv5 (all
              width 8) -> conv6 emb 16 -> max over points, tiled, concat x1 x2 x3 ->
              conv7 16 -> conv8 12 -> conv9 4 classes (no bias); x (2, 32, 3), k = 6.
  classifier_sgd  the classifier trained three SGD steps with the reference's
              optimiser settings, one batch each (a trajectory: momentum, weight
              decay and the running statistics over several steps).
The others run one training-mode step (batch statistics). BatchNorm weights, biases and
running statistics are randomised, a third of the gammas negative, so the fused
op's min branch is exercised. Weights and inputs are float32; the reference runs in
float64 from those exact values.

Near-ties would make the result depend on rounding (which neighbour is the k-th,
which entry is the max, which side of 0 LeakyReLU sees), so each seed is checked:
the gap between the k-th and (k+1)-th distance, between the two largest entries of
every max, and |z| before every LeakyReLU must exceed a margin; else the next seed.

Stored: input, target, state.<name> (the torch state_dict as it is: Conv weights
(O, I, 1, 1), and the "convN.1.*" aliases of "bnN.*"), output, loss, grad.input,
grad.<param>, state_after.<buffer>.

    /work/venv/bin/python tests/golden/make_dgcnn_goldens.py [NAME...]   (default: all)
"""
import json
import os
import sys

import torch
import torch.nn as nn
import torch.nn.functional as F
from safetensors.torch import save_file

from golden_common import gradients_and_buffers

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
EPS_SMOOTH = 0.2
MARGIN = 5e-6  # relative to the largest magnitude of the compared quantity; float32 rounding is ~1e-7
MARGIN_F64 = 1e-9  # for a golden compared in float64 only (float64 rounding is ~1e-16)


class Margins:
    """Smallest relative gaps seen during one forward pass."""
    def __init__(self):
        self.worst = float("inf")

    def gap(self, sorted_desc, what):
        # sorted_desc: (..., m) sorted descending along the last dim
        g = (sorted_desc[..., 0] - sorted_desc[..., 1]).min().item()
        scale = sorted_desc.abs().max().item() + 1e-30
        self.worst = min(self.worst, g / scale)

    def away_from_zero(self, z):
        self.worst = min(self.worst, z.abs().min().item() / (z.abs().max().item() + 1e-30))


M = Margins()


def knn(x, k):  # x (B, C, N) -> (B, N, k)
    inner = -2 * torch.matmul(x.transpose(2, 1), x)
    xx = torch.sum(x ** 2, dim=1, keepdim=True)
    neg_dist = -xx - inner - xx.transpose(2, 1)
    top = neg_dist.topk(k=k + 1, dim=-1)
    M.gap(top.values[..., k - 1:k + 1], "knn")  # k-th vs (k+1)-th neighbour
    return top.indices[..., :k]


def graph_feature(x, k):  # (B, C, N) -> (B, 2C, N, k)
    B, C, N = x.shape
    idx = knn(x, k) + torch.arange(B).view(-1, 1, 1) * N
    pts = x.transpose(2, 1).reshape(B * N, C)
    nbr = pts[idx.reshape(-1), :].view(B, N, k, C)
    centre = x.transpose(2, 1).view(B, N, 1, C).expand(B, N, k, C)
    return torch.cat((nbr - centre, centre), dim=3).permute(0, 3, 1, 2).contiguous()


def checked_max(y, dim):
    M.gap(y.transpose(dim, -1).sort(dim=-1, descending=True).values, "max")
    return y.max(dim=dim)[0]


def lrelu(z):
    M.away_from_zero(z)
    return F.leaky_relu(z, 0.2)


class EdgeConvNet(nn.Module):
    """One EdgeConv layer: conv1 = Sequential(Conv2d, bn1, LeakyReLU) as the reference."""
    def __init__(self, cin, cout, k):
        super().__init__()
        self.k = k
        self.bn1 = nn.BatchNorm2d(cout)
        self.conv1 = nn.Sequential(nn.Conv2d(2 * cin, cout, kernel_size=1, bias=False), self.bn1,
                                   nn.LeakyReLU(negative_slope=0.2))

    def forward(self, x):  # x (B, N, C) channels-last in and out
        e = graph_feature(x.transpose(1, 2), self.k)
        z = self.bn1(self.conv1[0](e))
        return checked_max(lrelu(z), -1).transpose(1, 2)


class SmallDGCNN(nn.Module):
    """The reference DGCNN class with widths (16, 32), emb 64, head 32, 16."""
    def __init__(self, k, classes, edge=(16, 32), emb=64, head=(32, 16)):
        super().__init__()
        self.k = k
        L = len(edge)
        for i, w in enumerate(edge, start=1):
            setattr(self, f"bn{i}", nn.BatchNorm2d(w))
        setattr(self, f"bn{L + 1}", nn.BatchNorm1d(emb))
        cin = 3
        self.edge = []
        for i, w in enumerate(edge, start=1):
            setattr(self, f"conv{i}", nn.Sequential(nn.Conv2d(2 * cin, w, kernel_size=1, bias=False),
                                                    getattr(self, f"bn{i}"), nn.LeakyReLU(negative_slope=0.2)))
            self.edge.append(i)
            cin = w
        setattr(self, f"conv{L + 1}", nn.Sequential(nn.Conv1d(sum(edge), emb, kernel_size=1, bias=False),
                                                    getattr(self, f"bn{L + 1}"), nn.LeakyReLU(negative_slope=0.2)))
        self.L = L
        self.linear1 = nn.Linear(2 * emb, head[0], bias=False)
        setattr(self, f"bn{L + 2}", nn.BatchNorm1d(head[0]))
        self.linear2 = nn.Linear(head[0], head[1])
        setattr(self, f"bn{L + 3}", nn.BatchNorm1d(head[1]))
        self.linear3 = nn.Linear(head[1], classes)

    def forward(self, xyz):  # (B, N, 3) -> (B, classes)
        x = xyz.transpose(1, 2)
        outs = []
        for i in self.edge:
            seq = getattr(self, f"conv{i}")
            x = checked_max(lrelu(seq[1](seq[0](graph_feature(x, self.k)))), -1)
            outs.append(x)
        seq = getattr(self, f"conv{self.L + 1}")
        h = lrelu(seq[1](seq[0](torch.cat(outs, dim=1))))
        g = torch.cat((checked_max(h, -1), h.mean(dim=-1)), 1)
        g = lrelu(getattr(self, f"bn{self.L + 2}")(self.linear1(g)))
        g = lrelu(getattr(self, f"bn{self.L + 3}")(self.linear2(g)))
        return self.linear3(g)


class SmallDGCNNSeg(nn.Module):
    """The reference DGCNN_semseg with every EdgeConv width `edge`, emb, head widths."""
    def __init__(self, k, classes, edge=8, emb=16, head=(16, 12)):
        super().__init__()
        self.k = k
        shapes = [(6, edge), (edge, edge), (2 * edge, edge), (edge, edge), (2 * edge, edge), (3 * edge, emb),
                  (emb + 3 * edge, head[0]), (head[0], head[1])]
        for i, (cin, cout) in enumerate(shapes, start=1):
            two_d = i <= 5
            bn = (nn.BatchNorm2d if two_d else nn.BatchNorm1d)(cout)
            conv = (nn.Conv2d if two_d else nn.Conv1d)(cin, cout, kernel_size=1, bias=False)
            setattr(self, f"bn{i}", bn)
            setattr(self, f"conv{i}", nn.Sequential(conv, bn, nn.LeakyReLU(negative_slope=0.2)))
        self.dp1 = nn.Dropout(p=0)  # random: off, as in the classifier's golden
        self.conv9 = nn.Conv1d(head[1], classes, kernel_size=1, bias=False)

    def layer(self, i, x):
        seq = getattr(self, f"conv{i}")
        return lrelu(seq[1](seq[0](x)))

    def forward(self, xyz):  # (B, N, 3) -> (B, N, classes)
        x = xyz.transpose(1, 2)
        N = x.size(2)
        x1 = checked_max(self.layer(2, self.layer(1, graph_feature(x, self.k))), -1)
        x2 = checked_max(self.layer(4, self.layer(3, graph_feature(x1, self.k))), -1)
        x3 = checked_max(self.layer(5, graph_feature(x2, self.k)), -1)
        local = torch.cat((x1, x2, x3), dim=1)
        g = checked_max(self.layer(6, local), -1).unsqueeze(-1).repeat(1, 1, N)
        h = self.layer(8, self.layer(7, torch.cat((g, local), dim=1)))
        return self.conv9(self.dp1(h)).transpose(1, 2)


def cal_loss(logits, target):  # the reference's smoothed cross-entropy
    C = logits.size(1)
    one_hot = torch.zeros_like(logits).scatter(1, target.view(-1, 1), 1)
    one_hot = one_hot * (1 - EPS_SMOOTH) + (1 - one_hot) * EPS_SMOOTH / (C - 1)
    return -(one_hot * F.log_softmax(logits, dim=1)).sum(dim=1).mean()


def randomize(model, gen):
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, (nn.BatchNorm1d, nn.BatchNorm2d)):
                g = torch.rand(m.weight.shape, generator=gen) + 0.5
                g[::3] *= -1
                m.weight.copy_(g)
                m.bias.copy_(torch.rand(m.bias.shape, generator=gen) - 0.5)
                m.running_mean.copy_(torch.randn(m.running_mean.shape, generator=gen) * 0.1)
                m.running_var.copy_(torch.rand(m.running_var.shape, generator=gen) + 0.5)
                m.num_batches_tracked.fill_(3)


def start(build, seed):
    """A fresh margin record, the model with weights drawn from `seed`, its state as
    state.<name>, and the generator for the inputs."""
    global M
    M = Margins()
    torch.manual_seed(seed)
    gen = torch.Generator().manual_seed(seed)
    model = build()
    randomize(model, gen)
    return model, {f"state.{k}": v.detach().clone() for k, v in model.state_dict().items()}, gen


def run(build, shape, classes, seed):
    """Draws weights and inputs from `seed`; returns the step's tensors and the worst margin."""
    model, initial, gen = start(build, seed)
    x = torch.rand(shape, generator=gen) * 2 - 1
    target = torch.randint(0, classes, (shape[0],), generator=gen, dtype=torch.int32) if classes else None
    model = model.double().train()
    xd = x.double().requires_grad_(True)
    out = model(xd)
    if classes:
        loss = cal_loss(out, target.long())
    else:  # a fixed random projection of the layer's output
        w = torch.rand(out.shape, generator=gen, dtype=torch.float64) * 2 - 1
        loss = (w * out).sum()
    loss.backward()
    t = dict(initial)
    t["input"] = x
    if classes:
        t["target"] = target
    else:
        t["loss_weights"] = w
    t["output"] = out.detach()
    t["loss"] = loss.detach()
    t["grad.input"] = xd.grad
    t.update(gradients_and_buffers(model))
    return {k: v.contiguous() for k, v in t.items()}, M.worst


SGD_LRS = (0.1, 0.06, 0.03)  # one per step, as a schedule would set them


def run_sgd(build, shape, classes, seed):
    """Three training steps of the reference's recipe (torch SGD, momentum 0.9, weight
    decay 1e-4 on every parameter, cal_loss) on three batches: the trajectory."""
    model, t, gen = start(build, seed)
    model = model.double().train()
    opt = torch.optim.SGD(model.parameters(), lr=SGD_LRS[0], momentum=0.9, weight_decay=1e-4)
    for step, lr in enumerate(SGD_LRS):
        x = torch.rand(shape, generator=gen) * 2 - 1
        target = torch.randint(0, classes, (shape[0],), generator=gen, dtype=torch.int32)
        for group in opt.param_groups:
            group["lr"] = lr
        opt.zero_grad()
        loss = cal_loss(model(x.double()), target.long())
        loss.backward()
        opt.step()
        t[f"input.{step}"], t[f"target.{step}"], t[f"loss.{step}"] = x, target, loss.detach()
    t.update({f"final.{k}": v.detach().clone() for k, v in model.state_dict().items()})
    return {k: v.contiguous() for k, v in t.items()}, M.worst


def write(name, build, shape, classes, description, extra, run=run, margin_needed=MARGIN):
    for seed in range(100, 200):
        tensors, margin = run(build, shape, classes, seed)
        if margin > margin_needed:
            break
    else:
        raise SystemExit(f"{name}: no seed without near-ties")
    metadata = {"description": description, "torch_version": torch.__version__, "seed": str(seed),
                "margin": repr(margin), **{k: json.dumps(v) for k, v in extra.items()}}
    path = os.path.join(OUT, f"dgcnn_{name}.safetensors")
    save_file(tensors, path, metadata=metadata)
    print(f"wrote {path}: seed {seed}, margin {margin:.2e}, loss {tensors.get('loss', tensors.get('loss.0')).item():.9f}, "
          f"{os.path.getsize(path)} bytes")


GOLDENS = {  # name -> write()'s arguments after the name
    "edgeconv": (lambda: EdgeConvNet(5, 12, 8), (2, 48, 5), 0,
                 "one EdgeConv layer (5 -> 12, k = 8), train mode; loss = sum(loss_weights * output)", {"k": 8}),
    "classifier": (lambda: SmallDGCNN(8, 5), (4, 32, 3), 5,
                   "DGCNN EdgeConv 16, 32, emb 64, head 32, 16, 5 classes, k = 8, train mode, cal_loss eps 0.2",
                   {"k": 8, "edge": [16, 32], "emb_dims": 64, "head": [32, 16], "num_classes": 5,
                    "label_smoothing_dgcnn": EPS_SMOOTH}),
    "classifier_sgd": (lambda: SmallDGCNN(8, 5), (4, 32, 3), 5,
                       "the classifier above trained three steps: torch SGD (momentum 0.9, weight decay 1e-4), "
                       "lr 0.1, 0.06, 0.03, cal_loss eps 0.2, a new batch each step; final.<name> = the state after",
                       {"k": 8, "lrs": list(SGD_LRS), "momentum": 0.9, "weight_decay": 1e-4}, run_sgd, MARGIN_F64),
    "segmenter": (lambda: SmallDGCNNSeg(6, 4), (2, 32, 3), 0,
                  "DGCNN_semseg, EdgeConv width 8, emb 16, head 16, 12, 4 classes, k = 6, train mode; "
                  "loss = sum(loss_weights * output)",
                  {"k": 6, "edge": 8, "emb_dims": 16, "head": [16, 12], "num_classes": 4}),
}


def main():
    os.makedirs(OUT, exist_ok=True)
    for name in sys.argv[1:] or GOLDENS:  # the names given, or all
        write(name, *GOLDENS[name])


if __name__ == "__main__":
    main()
