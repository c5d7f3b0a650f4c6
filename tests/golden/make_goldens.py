#!/usr/bin/env python3
"""Writes the PyTorch golden files of tests/golden/data/ (CI never runs this).

Each file holds one model's forward and backward on fixed inputs:
  input, target, class_weights  the batch (float32 / int32)
  state.<name>                  the model's state_dict before the step (float32),
                                under PyTorch's names, so geograd loads it as is
  output, loss                  forward results (float64)
  grad.input, grad.<param>      gradients of the loss (float64)
  state_after.<buffer>          buffers after the step (BatchNorm running stats)
Weights and inputs are drawn in float32 and the reference is then computed in
float64 from those exact values, so the goldens are the true results of the
float32 inputs; the C++ test runs geograd in float32 (loose tolerance) and in
float64 (tight tolerance) against them.

Models (features are channels-last: (B, N, C), a 1x1 convolution is a Linear on rows):
  mlp        Linear(6,16) ReLU Linear(16,12) ReLU Linear(12,5); cross-entropy
  conv_norm  Linear(5,8,no bias) BatchNorm(8, training) ReLU Linear(8,12) GroupNorm(3,12)
             GELU Linear(12,12) LayerNorm(12) Linear(12,4); per-point
             cross-entropy with class weights and label smoothing 0.1

    /work/venv/bin/python tests/golden/make_goldens.py
"""
import json
import os

import torch
import torch.nn as nn
import torch.nn.functional as F
from safetensors.torch import save_file

from golden_common import gradients_and_buffers

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
LABEL_SMOOTHING = 0.1


class ConvNorm(nn.Module):
    def __init__(self):
        super().__init__()
        # No bias before a training-mode BatchNorm (as real networks do): the batch
        # mean cancels it, so its gradient is exactly 0 and only rounding noise
        # would be compared.
        self.conv1 = nn.Linear(5, 8, bias=False)
        self.bn = nn.BatchNorm1d(8)
        self.conv2 = nn.Linear(8, 12)
        self.gn = nn.GroupNorm(3, 12)
        self.conv3 = nn.Linear(12, 12)
        self.ln = nn.LayerNorm(12)
        self.head = nn.Linear(12, 4)

    def forward(self, x):  # x: (B, N, C); torch's norms want channels at dim 1
        x = self.conv1(x)
        x = F.relu(self.bn(x.transpose(1, 2)).transpose(1, 2))
        x = self.conv2(x)
        x = F.gelu(self.gn(x.transpose(1, 2)).transpose(1, 2))
        x = self.ln(self.conv3(x))
        return self.head(x)


def randomize_norms(model, gen):
    """Non-trivial affine weights and running statistics, so every term is tested."""
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, (nn.BatchNorm1d, nn.GroupNorm, nn.LayerNorm)):
                m.weight.copy_(torch.rand(m.weight.shape, generator=gen) + 0.5)
                m.bias.copy_(torch.rand(m.bias.shape, generator=gen) - 0.5)
            if isinstance(m, nn.BatchNorm1d):
                m.running_mean.copy_(torch.randn(m.running_mean.shape, generator=gen) * 0.1)
                m.running_var.copy_(torch.rand(m.running_var.shape, generator=gen) + 0.5)
                m.num_batches_tracked.fill_(3)


def golden(name, model, x, target, class_weights, loss_fn, description):
    initial = {f"state.{k}": v.detach().clone().contiguous() for k, v in model.state_dict().items()}
    model = model.double().train()
    xd = x.double().requires_grad_(True)
    out = model(xd)
    loss = loss_fn(out, target.long(), class_weights.double())
    loss.backward()

    tensors = dict(initial)
    tensors["input"] = x
    tensors["target"] = target
    tensors["class_weights"] = class_weights
    tensors["output"] = out.detach()
    tensors["loss"] = loss.detach()
    tensors["grad.input"] = xd.grad
    tensors.update(gradients_and_buffers(model))
    tensors = {k: v.contiguous() for k, v in tensors.items()}
    metadata = {"description": description, "torch_version": torch.__version__,
                "label_smoothing": json.dumps(LABEL_SMOOTHING)}
    path = os.path.join(OUT, f"{name}.safetensors")
    save_file(tensors, path, metadata=metadata)
    print(f"wrote {path}: loss {loss.item():.9f}")


def main():
    os.makedirs(OUT, exist_ok=True)

    torch.manual_seed(1234)
    gen = torch.Generator().manual_seed(1234)
    mlp = nn.Sequential(nn.Linear(6, 16), nn.ReLU(), nn.Linear(16, 12), nn.ReLU(), nn.Linear(12, 5))
    x = torch.randn(32, 6, generator=gen)
    target = torch.randint(0, 5, (32,), generator=gen, dtype=torch.int32)
    golden("mlp", mlp, x, target, torch.ones(5),
           lambda out, t, w: F.cross_entropy(out, t),
           "MLP 6-16-12-5 with ReLU, cross-entropy (mean)")

    torch.manual_seed(5678)
    gen = torch.Generator().manual_seed(5678)
    conv = ConvNorm()
    randomize_norms(conv, gen)
    x = torch.randn(3, 16, 5, generator=gen)
    target = torch.randint(0, 4, (3, 16), generator=gen, dtype=torch.int32)
    class_weights = torch.rand(4, generator=gen) * 1.5 + 0.5
    golden("conv_norm", conv, x, target, class_weights,
           # torch's segmentation layout is (B, C, N); ours is channels-last (B, N, C)
           lambda out, t, w: F.cross_entropy(out.transpose(1, 2), t, weight=w, label_smoothing=LABEL_SMOOTHING),
           "1x1 conv + BatchNorm(train) + GroupNorm + LayerNorm, ReLU/GELU, weighted label-smoothed cross-entropy")


if __name__ == "__main__":
    main()
