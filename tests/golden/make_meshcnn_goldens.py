#!/usr/bin/env python3
"""Writes the MeshCNN golden files of tests/golden/data/ (CI never runs this):
MeshConv, MeshPool and MeshUnpool computed by meshcnn_reference.py (the
reference's algorithms in plain PyTorch, float64) on real meshes from
../shared/data, for tests/golden/meshcnn_golden_test.cpp.

  meshcnn_conv.safetensors         2 SHREC meshes (750 edges), C=5 -> O=7:
      x (B,E,C), gemm (B,E,4), weight (O,C,1,5), bias, seed (B,E,O),
      out, grad.x, grad.weight, grad.bias          [loss = sum(seed * out)]
  meshcnn_pool_<set>.safetensors   a pool/unpool chain, parity rules:
      x0 -> pool -> x1 -> pool -> x2 -> pool -> x3 -> unpool -> u2 -> u1 -> u0
      level<k>.gemm (B,rows_k,4) / level<k>.edges (B,rows_k,2) (-1 past a mesh's
      edges), level<k>.x (B,rows_k,C), level<k>.occurrences (B,rows_{k-1}),
      unpool<k>.x, w3, w0, grad.x0               [loss = sum(w3*x3) + sum(w0*u0)]
      shrec: 4 SHREC meshes, rows 750 -> 600, 450, 300, C=3
      human: 2 human_seg meshes, rows 2280 -> 1800, 1350, 600, C=2
Metadata: "meshes" (JSON list of paths under shared/data), "rows" (JSON list).
Inputs are drawn in float32 and stored in float64, so a float32 run sees the
same values.

    /work/venv/bin/python tests/golden/make_meshcnn_goldens.py
"""
import glob
import json
import os
import sys

import numpy as np
import torch
from safetensors.torch import save_file

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import meshcnn_reference as ref  # noqa: E402

SHARED = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data"))
OUT = os.path.join(HERE, "data")


def draw(gen, *shape, scale=1.0):
    return (torch.randn(*shape, generator=gen, dtype=torch.float32) * scale).double()


def first_meshes(pattern, n):
    paths = sorted(glob.glob(os.path.join(SHARED, pattern)))
    step = len(paths) // n
    return [paths[i * step] for i in range(n)]


def padded(arrays, rows, width):
    out = torch.full((len(arrays), rows, width), -1, dtype=torch.int32)
    for b, a in enumerate(arrays):
        out[b, : len(a)] = torch.from_numpy(np.asarray(a, dtype=np.int32))
    return out


def metadata(paths, rows):
    return {"meshes": json.dumps([os.path.relpath(p, SHARED) for p in paths]), "rows": json.dumps(rows)}


def channels_last(x):
    return x.permute(0, 2, 1).contiguous()


def make_conv():
    gen = torch.Generator().manual_seed(11)
    paths = first_meshes("shrec_16/*/train/*.obj", 2)
    meshes = [ref.RefMesh(p) for p in paths]
    E, C, O = 750, 5, 7
    assert all(m.count == E for m in meshes)
    x = draw(gen, 2, C, E).requires_grad_()
    weight = draw(gen, O, C, 1, 5, scale=0.3).requires_grad_()
    bias = draw(gen, O, scale=0.3).requires_grad_()
    seed = draw(gen, 2, O, E)
    out = ref.mesh_conv(x, [m.gemm for m in meshes], weight, bias)
    (out * seed).sum().backward()
    tensors = {
        "x": channels_last(x.detach()), "gemm": padded([m.gemm for m in meshes], E, 4),
        "weight": weight.detach(), "bias": bias.detach(), "seed": channels_last(seed),
        "out": channels_last(out.detach()), "grad.x": channels_last(x.grad),
        "grad.weight": weight.grad, "grad.bias": bias.grad,
    }
    save_file(tensors, os.path.join(OUT, "meshcnn_conv.safetensors"), metadata(paths, [E]))


def min_key_gap(x, meshes):
    """Smallest relative gap between sorted priorities (ties would make the order fragile)."""
    gap = np.inf
    for b, m in enumerate(meshes):
        k = np.sort((x[b, :, : m.count].detach() ** 2).sum(0).numpy())
        gap = min(gap, float(np.min(np.diff(k)) / k.max()))
    return gap


def make_pool(name, pattern, n, rows, channels, seed):
    gen = torch.Generator().manual_seed(seed)
    paths = first_meshes(pattern, n)
    meshes = [ref.RefMesh(p) for p in paths]
    x0 = draw(gen, n, channels, rows[0]).requires_grad_()
    tensors = {"x0": channels_last(x0.detach()), "level0.gemm": padded([m.gemm for m in meshes], rows[0], 4),
               "level0.edges": padded([m.edges for m in meshes], rows[0], 2)}
    x = x0
    for k, target in enumerate(rows[1:], start=1):
        print(f"  {name} level {k}: smallest relative key gap {min_key_gap(x, meshes):.2e}")
        x = ref.mesh_pool(x, meshes, target)
        tensors[f"level{k}.x"] = channels_last(x.detach())
        tensors[f"level{k}.gemm"] = padded([m.gemm for m in meshes], target, 4)
        tensors[f"level{k}.edges"] = padded([m.edges for m in meshes], target, 2)
        occ = torch.ones(n, rows[k - 1], dtype=torch.float64)
        for b, m in enumerate(meshes):
            o = m.history[-1][1]
            occ[b, : len(o)] = o
        tensors[f"level{k}.occurrences"] = occ
        print(f"  {name} level {k}: edges {[m.count for m in meshes]}, so far {[m.stats for m in meshes]}")
    x3 = x
    for k in range(len(rows) - 2, -1, -1):
        x = ref.mesh_unpool(x, meshes, rows[k])
        tensors[f"unpool{k}.x"] = channels_last(x.detach())
    w3, w0 = draw(gen, *x3.shape), draw(gen, *x.shape)
    ((w3 * x3).sum() + (w0 * x).sum()).backward()
    tensors.update({"w3": channels_last(w3), "w0": channels_last(w0), "grad.x0": channels_last(x0.grad)})
    save_file(tensors, os.path.join(OUT, f"meshcnn_pool_{name}.safetensors"), metadata(paths, rows))


def main():
    os.makedirs(OUT, exist_ok=True)
    make_conv()
    make_pool("shrec", "shrec_16/*/train/*.obj", 4, [750, 600, 450, 300], 3, 12)
    make_pool("human", "human_seg/train/*.obj", 2, [2280, 1800, 1350, 600], 2, 13)
    print("wrote", OUT)


if __name__ == "__main__":
    main()
