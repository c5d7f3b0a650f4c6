#!/usr/bin/env python3
"""Writes tests/golden/data/meshcnn_classifier.safetensors: a whole small MeshCNN
classifier run by the reference implementation itself (ranahanocka/MeshCNN's
MeshConvNet, Mesh, MeshConv, MeshPool, GroupNorm, in float32), for
tests/golden/meshcnn_net_golden_test.cpp. CI never runs this.

Network: ncf [16, 32], pool_res [600, 450], 1 residual block, GroupNorm with 4
groups, fc 20, 4 classes, on 2 SHREC meshes (750 edges) in training mode (the
residual blocks' BatchNorm uses batch statistics). Weights are drawn here
(seeded), not the reference's init, so every parameter matters. Loss: mean
cross-entropy with labels [1, 3].

  x (B, E, 5)             the reference's raw input features (channels-last)
  labels (B,)             int64
  param.<name>            every parameter under geograd's names and shapes
                          (MeshConv "X.conv.weight" (O, C, 1, 5) -> "X.weight" (O, 5C))
  buffer.<name>           BatchNorm running statistics after the forward pass
  logits (B, classes), loss (), grad.<name> for every parameter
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
from models.networks import MeshConvNet  # noqa: E402

MESHES = ["shrec_16/alien/train/T133.obj", "shrec_16/ants/train/T140.obj"]
CONFIG = {"ncf": [16, 32], "pool_res": [600, 450], "resblocks": 1, "num_groups": 4, "fc_n": 20,
          "nclasses": 4, "ninput_edges": 750}
LABELS = [1, 3]


def load_meshes(tmp):
    opt = types.SimpleNamespace(num_aug=1, scale_verts=False, flip_edges=0, slide_verts=0)
    meshes = []
    for rel in MESHES:
        local = os.path.join(tmp, os.path.basename(rel))
        shutil.copy(os.path.join(SHARED, rel), local)  # the reference writes a cache beside the file
        meshes.append(Mesh(file=local, opt=opt, hold_history=False, export_folder=""))
    return meshes


def draw_weights(net, gen):
    """Norm scales near 1, everything else N(0, 0.3^2)."""
    norms = (torch.nn.GroupNorm, torch.nn.BatchNorm2d)
    with torch.no_grad():
        for m in net.modules():
            for pname, p in m.named_parameters(recurse=False):
                scale_of_norm = isinstance(m, norms) and pname == "weight"
                p.copy_((1 if scale_of_norm else 0) + (0.2 if scale_of_norm else 0.3) * torch.randn(p.shape, generator=gen))


def geograd_name(name):
    return name.replace(".conv.weight", ".weight").replace(".conv.bias", ".bias")


def geograd_shape(t):
    return t.reshape(t.shape[0], -1) if t.dim() == 4 else t  # (O, C, 1, 5) -> (O, 5C), same order


def main():
    c = CONFIG
    gen = torch.Generator().manual_seed(21)
    with tempfile.TemporaryDirectory() as tmp:
        meshes = load_meshes(tmp)
        assert all(m.edges_count == c["ninput_edges"] for m in meshes)
        norm = functools.partial(torch.nn.GroupNorm, affine=True, num_groups=c["num_groups"])
        net = MeshConvNet(norm, 5, c["ncf"], c["nclasses"], c["ninput_edges"], c["pool_res"], c["fc_n"],
                          c["resblocks"])
        draw_weights(net, gen)
        net.train()
        x = torch.from_numpy(np.stack([m.features for m in meshes])).float()  # (B, 5, E)
        labels = torch.tensor(LABELS)
        logits = net(x.unsqueeze(-1), np.array(meshes))
        loss = torch.nn.functional.cross_entropy(logits, labels)
        loss.backward()
    tensors = {"x": x.permute(0, 2, 1).contiguous(), "labels": labels, "logits": logits.detach(),
               "loss": loss.detach()}
    for name, p in net.named_parameters():
        tensors["param." + geograd_name(name)] = geograd_shape(p.detach()).contiguous()
        tensors["grad." + geograd_name(name)] = geograd_shape(p.grad).contiguous()
    for name, b in net.named_buffers():
        tensors["buffer." + geograd_name(name)] = b.detach().clone()
    meta = {"meshes": json.dumps(MESHES), "config": json.dumps(c)}
    out = os.path.join(HERE, "data", "meshcnn_classifier.safetensors")
    save_file(tensors, out, meta)
    print("wrote", out, "loss", float(loss.detach()))


if __name__ == "__main__":
    main()
