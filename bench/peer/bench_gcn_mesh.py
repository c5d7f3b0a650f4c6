#!/usr/bin/env python3
"""The peer of bench/gcn_bench.cpp: a 3-layer GCN (16 -> 64 -> 64 -> 8, ReLU) forward +
cross-entropy over all vertices + backward on the vertex graph of
common-3d-test-models' rocker-arm.obj (10,044 vertices, 60,264 directed edges), in the
style of ../shared/bench/peers/bench_gcn.py (which uses an icosphere):

  --impl pyg        torch_geometric.nn.GCNConv (cached=False: gcn_norm in every forward)
  --impl torch_csr  A_hat = D^-1/2 (A + I) D^-1/2 built once as a torch CSR tensor,
                    layer = A_hat @ (x W^T) + b by torch.sparse.mm

Prints one JSON line (median ms of forward + backward, and forward alone under no_grad).

    PY=/work/main/.venv-bench/bin/python
    $PY bench/peer/bench_gcn_mesh.py --impl pyg --threads 2
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import point_refs  # noqa: E402,F401  (puts the shared peers on sys.path)
from common import emit, setup_threads, timeit  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
MESH = os.path.join(HERE, "..", "..", "..", "shared", "data", "common-3d-test-models", "data", "rocker-arm.obj")


def vertex_edges(path):
    """Both directions of every face edge, once each, as (source, target) rows."""
    import numpy as np
    verts, faces = 0, []
    for line in open(path):
        if line.startswith("v "):
            verts += 1
        elif line.startswith("f "):
            idx = [int(c.split("/")[0]) - 1 for c in line.split()[1:]]
            faces += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    f = np.asarray(faces)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e = np.unique(np.concatenate([e, e[:, ::-1]]), axis=0)
    return verts, e[e[:, 0] != e[:, 1]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--impl", choices=["pyg", "torch_csr"], required=True)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reps", type=int, default=9)
    a = ap.parse_args()
    setup_threads(a.threads)
    import torch
    import torch.nn as nn
    import torch_compat  # noqa: F401  (before PyG)
    import torch.nn.functional as F
    torch.manual_seed(0)
    N, e = vertex_edges(MESH)
    ei = torch.from_numpy(e.T.copy()).long()  # (2, E): source, target
    g = torch.Generator().manual_seed(3)
    x = torch.randn(N, 16, generator=g)
    y = torch.randint(0, 8, (N,), generator=g)
    dims = [16, 64, 64, 8]
    if a.impl == "pyg":
        from torch_geometric.nn import GCNConv
        convs = nn.ModuleList([GCNConv(dims[i], dims[i + 1]) for i in range(3)])

        def layer(i, h):
            return convs[i](h, ei)
        net = convs
        name = "PyG GCNConv"
    else:
        loops = torch.arange(N)
        row, col = torch.cat([ei[1], loops]), torch.cat([ei[0], loops])  # target, source
        deg = torch.zeros(N).index_add_(0, row, torch.ones(row.numel()))
        dinv = deg.pow(-0.5)
        A = torch.sparse_coo_tensor(torch.stack([row, col]), dinv[row] * dinv[col], (N, N)).coalesce().to_sparse_csr()
        lins = nn.ModuleList([nn.Linear(dims[i], dims[i + 1], bias=False) for i in range(3)])
        biases = nn.ParameterList([nn.Parameter(torch.zeros(dims[i + 1])) for i in range(3)])

        def layer(i, h):
            return torch.sparse.mm(A, lins[i](h)) + biases[i]
        net = nn.ModuleList([lins, biases])
        name = "torch CSR (torch.sparse.mm)"

    def forward():
        h = x
        for i in range(3):
            h = layer(i, h)
            if i < 2:
                h = F.relu(h)
        return h

    def fwd():
        with torch.no_grad():
            forward()

    def fwd_bwd():
        net.zero_grad()
        F.cross_entropy(forward(), y).backward()
    r_f = timeit(fwd, reps=a.reps, warmup=3, min_time=0.2)
    r = timeit(fwd_bwd, reps=a.reps, warmup=3, min_time=0.2)
    out = {"workload": "gcn3_rocker_arm", "impl": name, "threads": a.threads, "vertices": N,
           "directed_edges": int(ei.shape[1]), "mode": "fwd+bwd", "torch": torch.__version__}
    out.update(r)
    out["fwd_median_ms"] = round(r_f["median_ms"], 3)
    emit(out)


if __name__ == "__main__":
    main()
