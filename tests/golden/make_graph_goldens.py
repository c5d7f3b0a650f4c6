#!/usr/bin/env python3
"""Writes tests/golden/data/graph_{gcn,cheb,gat_concat,gat_mean}.safetensors for
tests/golden/graph_golden_test.cpp (CI never runs this): one forward and backward
of a PyTorch Geometric layer on the vertex graph of a real mesh,
data/shrec_16_mini/alien/test/T124.obj (250 vertices, 744 edges, both directions).

  gcn         GCNConv(6, 8)                     (self loops, symmetric normalisation)
  cheb        ChebConv(6, 8, K=3)               (normalization 'sym', lambda_max 2)
  gat_concat  GATConv(6, 4, heads=2)            (concat, LeakyReLU 0.2, dropout 0)
  gat_mean    GATConv(6, 4, heads=2, concat=False)

Input: per vertex its centred, unit-scaled xyz and 3 seeded random channels. Every
parameter (biases included, which PyG zeroes) is set from a seeded normal, stored
as float32; the layer then runs in float64 from those exact values. Loss: sum of
output * loss_weights (seeded), so grad.output is loss_weights.

Stored: input, edge_index (2, E) int64 (source, target) as built here from the
faces, loss_weights, state.<name> (the PyG state_dict), output, loss, grad.input,
grad.<param>.

    /work/main/.venv-bench/bin/python tests/golden/make_graph_goldens.py
"""
import os

import torch
from safetensors.torch import save_file

if not hasattr(torch.jit, "script"):  # torch 2.16 dropped it; PyG 2.8.1 calls it at import
    torch.jit.script = lambda obj=None, *args, **kwargs: obj
from torch_geometric.nn import ChebConv, GATConv, GCNConv  # noqa: E402

from meshcnn_reference import read_obj  # noqa: E402  (vertices and faces in file order)

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "data")
MESH = os.path.join(HERE, "..", "..", "data", "shrec_16_mini", "alien", "test", "T124.obj")


def vertex_edge_index(faces):
    """Both directions of every face edge, once each, sorted by (target, source)."""
    edges = set()
    for f in faces:
        for k in range(3):
            a, b = f[k], f[(k + 1) % 3]
            if a != b:
                edges.add((a, b))
                edges.add((b, a))
    pairs = sorted(edges, key=lambda e: (e[1], e[0]))
    return torch.tensor(pairs, dtype=torch.int64).t().contiguous()


def make(name, layer, x32, edge_index, gen):
    with torch.no_grad():
        for p in layer.parameters():
            p.copy_(torch.randn(p.shape, generator=gen, dtype=torch.float32) * 0.5)
    state = {f"state.{k}": v.detach().float().clone() for k, v in layer.state_dict().items()}
    layer = layer.double()
    layer.train()  # dropout is 0: training mode changes nothing but is what the C++ side runs
    x = x32.double().requires_grad_(True)
    out = layer(x, edge_index)
    w = torch.randn(out.shape, generator=gen, dtype=torch.float32)
    loss = (out * w.double()).sum()
    loss.backward()
    tensors = {"input": x32, "edge_index": edge_index, "loss_weights": w, "output": out.detach(),
               "loss": loss.detach().reshape(1), "grad.input": x.grad}
    tensors.update(state)
    tensors.update({f"grad.{k}": p.grad for k, p in layer.named_parameters()})
    save_file({k: v.contiguous() for k, v in tensors.items()}, os.path.join(OUT, f"graph_{name}.safetensors"))
    print(name, tuple(out.shape), "loss %.6f" % loss.item())


def main():
    torch.manual_seed(0)
    verts, faces = read_obj(MESH)
    verts, faces = torch.from_numpy(verts), faces.tolist()
    edge_index = vertex_edge_index(faces)
    gen = torch.Generator().manual_seed(21)
    xyz = verts - verts.mean(0)
    xyz = xyz / xyz.abs().max()
    x32 = torch.cat([xyz, torch.randn(len(verts), 3, generator=gen, dtype=torch.float64)], 1).float()
    print("mesh", len(verts), "vertices,", edge_index.shape[1], "directed edges")
    make("gcn", GCNConv(6, 8), x32, edge_index, gen)
    make("cheb", ChebConv(6, 8, K=3), x32, edge_index, gen)
    make("gat_concat", GATConv(6, 4, heads=2, concat=True, dropout=0.0), x32, edge_index, gen)
    make("gat_mean", GATConv(6, 4, heads=2, concat=False, dropout=0.0), x32, edge_index, gen)


if __name__ == "__main__":
    main()
