#!/usr/bin/env python3
"""Writes tests/golden/data/meshcnn_{classifier,segmenter}.safetensors: whole
small MeshCNN networks run by the reference implementation itself
(ranahanocka/MeshCNN's MeshConvNet / MeshEncoderDecoder, Mesh, MeshConv,
MeshPool, MeshUnpool, in float64), for tests/golden/meshcnn_net_golden_test.cpp.
CI never runs this.

  classifier: ncf [16, 32], pool_res [600, 450], 1 residual block, GroupNorm
      with 4 groups, fc 20, 4 classes, 2 SHREC meshes (750 edges); loss: mean
      cross-entropy with labels [1, 3].
  segmenter: the U-Net with ncf [8, 16, 32], pool_res [1800, 1350], 1 residual
      block, 8 classes, 2 human_seg meshes of 2250 edges; loss: mean per-edge
      cross-entropy against their .eseg labels. No padding: geograd's padded
      rows deliberately differ from the reference's (see mesh/mesh_conv.h), and
      the U-Net's instance norm would carry that difference to every edge.
Both run in training mode (BatchNorm uses batch statistics). Weights are drawn
here (seeded), not the reference's init, so every parameter matters. float64:
the U-Net's gradients are ill-conditioned enough (instance norms over few
distinct values) that float32 results agree only to ~1e-3 unless both sides
happen to sum in the same order; in float64 any correct order agrees to ~1e-10.

  x (B, E, 5)             the reference's raw input features (channels-last, zero padded)
  labels                  int64: (B,) classes or (B, E) edge labels, -1 = ignored
  param.<name>            every parameter under geograd's names and shapes
                          (MeshConv "X.conv.weight" (O, C, 1, 5) -> "X.weight" (O, 5C))
  buffer.<name>           norm running statistics after the forward pass
  logits (B, classes) or (B, E, classes), loss (), grad.<name> for every parameter
Metadata: "meshes" (paths under shared/data), "config" (JSON).

The reference is exported from a bare git mirror at the pinned commit:
    mkdir -p /tmp/mref && git --git-dir=$MESHCNN_GIT archive \
        5bf0b899d48eb204b9b73bc1af381be20f4d7df1 models util | tar -x -C /tmp/mref
    MESHCNN_SRC=/tmp/mref /work/venv/bin/python tests/golden/make_meshcnn_net_goldens.py
"""
import functools
import json
import os
import shutil
import sys
import tempfile
import types

import numpy as np
import torch
from safetensors.torch import save_file

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data"))
sys.path.insert(0, os.path.normpath(os.path.join(SHARED, "..", "bench", "peers")))
sys.path.insert(0, os.environ["MESHCNN_SRC"])
import meshcnn_compat  # noqa: E402  (NumPy 2 shim for the reference's cache writer)

meshcnn_compat.install()
from models.layers.mesh import Mesh  # noqa: E402
from models.networks import MeshConvNet, MeshEncoderDecoder  # noqa: E402

CLASSIFIER = {"meshes": ["shrec_16/alien/train/T133.obj", "shrec_16/ants/train/T140.obj"], "labels": [1, 3],
              "config": {"ncf": [16, 32], "pool_res": [600, 450], "resblocks": 1, "num_groups": 4, "fc_n": 20,
                         "nclasses": 4, "ninput_edges": 750}}
SEGMENTER = {"meshes": ["human_seg/train/MIT_animation__meshes_bouncing__meshes__mesh_0000.obj",
                        "human_seg/train/adobe__MaleScan003_tri_fixed.obj"],
             "config": {"ncf": [8, 16, 32], "pool_res": [1800, 1350], "resblocks": 1, "nclasses": 8,
                        "ninput_edges": 2250}}


def load_meshes(tmp, paths, hold_history):
    opt = types.SimpleNamespace(num_aug=1, scale_verts=False, flip_edges=0, slide_verts=0)
    meshes = []
    for rel in paths:
        local = os.path.join(tmp, os.path.basename(rel))
        shutil.copy(os.path.join(SHARED, rel), local)  # the reference writes a cache beside the file
        meshes.append(Mesh(file=local, opt=opt, hold_history=hold_history, export_folder=""))
    return meshes


def padded_features(meshes, rows):
    x = torch.zeros(len(meshes), 5, rows)
    for b, m in enumerate(meshes):
        x[b, :, : m.edges_count] = torch.from_numpy(m.features).double()
    return x


def edge_labels(paths, rows):
    """The .eseg labels (1-based in the files) as 0-based classes, -1 past a mesh's edges."""
    out = torch.full((len(paths), rows), -1, dtype=torch.int64)
    for b, rel in enumerate(paths):
        name = os.path.splitext(os.path.basename(rel))[0] + ".eseg"
        seg = np.loadtxt(os.path.join(SHARED, os.path.dirname(os.path.dirname(rel)), "seg", name), dtype=np.int64)
        out[b, : len(seg)] = torch.from_numpy(seg - 1)
    return out


def draw_weights(net, gen):
    """Norm scales near 1, everything else N(0, 0.3^2)."""
    norms = (torch.nn.GroupNorm, torch.nn.BatchNorm2d)
    with torch.no_grad():
        for m in net.modules():
            for pname, p in m.named_parameters(recurse=False):
                scale_of_norm = isinstance(m, norms) and pname == "weight"
                p.copy_((1 if scale_of_norm else 0) + (0.2 if scale_of_norm else 0.3) *
                   torch.randn(p.shape, generator=gen, dtype=torch.float32))


def geograd_name(name, n_up=0):
    """The reference's parameter name -> geograd's (the U-Net's lists are flat in geograd)."""
    name = name.replace(".conv.weight", ".weight").replace(".conv.bias", ".bias")
    name = name.replace("encoder.convs.", "encoder.").replace("decoder.up_convs.", "decoder.")
    return name.replace("decoder.final_conv.", "decoder.%d." % n_up)


def geograd_shape(t):
    return t.reshape(t.shape[0], -1) if t.dim() == 4 else t  # (O, C, 1, 5) -> (O, 5C), same order


def run_reference(spec, build, hold_history, labels_of, loss_of, n_up=0):
    c = spec["config"]
    gen = torch.Generator().manual_seed(21)
    with tempfile.TemporaryDirectory() as tmp:
        meshes = load_meshes(tmp, spec["meshes"], hold_history)
        net = build(c)
        draw_weights(net, gen)
        net.train()
        x = padded_features(meshes, c["ninput_edges"])  # (B, 5, E)
        labels = labels_of(spec, c)
        logits = net(x.unsqueeze(-1), np.array(meshes))
        loss = loss_of(logits, labels)
        loss.backward()
    if logits.dim() == 3:
        logits = logits.permute(0, 2, 1)  # (B, classes, E) -> (B, E, classes)
    tensors = {"x": x.permute(0, 2, 1).contiguous(), "labels": labels, "logits": logits.detach().contiguous(),
               "loss": loss.detach()}
    for name, p in net.named_parameters():
        tensors["param." + geograd_name(name, n_up)] = geograd_shape(p.detach()).contiguous()
        tensors["grad." + geograd_name(name, n_up)] = geograd_shape(p.grad).contiguous()
    for name, b in net.named_buffers():
        tensors["buffer." + geograd_name(name, n_up)] = b.detach().clone()
    return tensors, {"meshes": json.dumps(spec["meshes"]), "config": json.dumps(c)}, float(loss.detach())


def classifier(c):
    norm = functools.partial(torch.nn.GroupNorm, affine=True, num_groups=c["num_groups"])
    return MeshConvNet(norm, 5, c["ncf"], c["nclasses"], c["ninput_edges"], c["pool_res"], c["fc_n"], c["resblocks"])


def segmenter(c):
    return MeshEncoderDecoder([c["ninput_edges"]] + c["pool_res"], [5] + c["ncf"], c["ncf"][::-1] + [c["nclasses"]],
                              blocks=c["resblocks"], transfer_data=True)


def main():
    torch.set_default_dtype(torch.float64)
    cls = run_reference(CLASSIFIER, classifier, False, lambda spec, c: torch.tensor(spec["labels"]),
                        torch.nn.functional.cross_entropy)
    seg = run_reference(SEGMENTER, segmenter, True, lambda spec, c: edge_labels(spec["meshes"], c["ninput_edges"]),
                        lambda out, y: torch.nn.functional.cross_entropy(out, y, ignore_index=-1),
                        n_up=len(SEGMENTER["config"]["ncf"]) - 1)
    for name, (tensors, meta, loss) in (("classifier", cls), ("segmenter", seg)):
        out = os.path.join(HERE, "data", "meshcnn_%s.safetensors" % name)
        save_file(tensors, out, meta)
        print("wrote", out, "loss", loss)


if __name__ == "__main__":
    main()
