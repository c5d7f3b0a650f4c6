#!/usr/bin/env python3
"""Writes tests/golden/data/spectral_operators.safetensors for
tests/golden/spectral_golden_test.cpp (CI never runs this): DiffusionNet's precompute
(nmwsharp/diffusion-net at b1019b0, src/diffusion_net/geometry.py compute_operators,
k_eig = 32, and compute_hks_autoscale with 16 times) on one real mesh,
data/shrec_16_mini/alien/test/T124.obj (250 vertices), read in file order.

The reference runs in float64, but hands L, gradX and gradY back through
utils.sparse_np_to_torch, which rounds their values to float32; the test allows for
that. Eigenvector signs are the solver's: the test aligns them.

Stored in geograd's operator-file layout (spectral/operator_cache.h, whose reader the
test uses): vertices, faces, frames (V, 3, 3), mass, evals, evecs, hks (V, 16), and
L / gradX / gradY as CSR (NAME.row_offsets, NAME.columns int32, NAME.values).

    DIFFNET_SRC=.../diffusion-net/src PYTHONPATH=<site dir with potpourri3d,
    robust_laplacian> /work/venv/bin/python tests/golden/make_spectral_goldens.py
"""
import os
import sys

import numpy as np
import scipy.sparse as sp
import torch
from safetensors.numpy import save_file

HERE = os.path.dirname(os.path.abspath(__file__))
MESH = os.path.join(HERE, "..", "..", "data", "shrec_16_mini", "alien", "test", "T124.obj")
K_EIG = 32
HKS_TIMES = 16


def read_obj(path):
    verts, faces = [], []
    for line in open(path):
        parts = line.split()
        if parts and parts[0] == "v":
            verts.append([float(x) for x in parts[1:4]])
        elif parts and parts[0] == "f":
            faces.append([int(c.split("/")[0]) - 1 for c in parts[1:4]])
    return np.array(verts, dtype=np.float64), np.array(faces, dtype=np.int64)


def csr(prefix, m, n):
    m = m.coalesce()
    idx = m.indices().numpy()
    c = sp.csr_matrix((m.values().numpy().astype(np.float64), (idx[0], idx[1])), shape=(n, n))
    c.sort_indices()
    return {prefix + ".row_offsets": c.indptr.astype(np.int32), prefix + ".columns": c.indices.astype(np.int32),
            prefix + ".values": c.data.astype(np.float64)}


def main():
    sys.path.insert(0, os.environ["DIFFNET_SRC"])
    from diffusion_net import geometry
    v, f = read_obj(MESH)
    frames, mass, L, evals, evecs, gx, gy = geometry.compute_operators(torch.tensor(v), torch.tensor(f), k_eig=K_EIG)
    hks = geometry.compute_hks_autoscale(evals, evecs, HKS_TIMES)
    n = v.shape[0]
    out = {"vertices": v, "faces": f.astype(np.int32), "frames": frames.numpy(), "mass": mass.numpy(),
           "evals": evals.numpy(), "evecs": evecs.numpy(), "hks": hks.numpy()}
    for name, m in (("L", L), ("gradX", gx), ("gradY", gy)):
        out.update(csr(name, m, n))
    out = {k: np.ascontiguousarray(a) for k, a in out.items()}
    path = os.path.join(HERE, "data", "spectral_operators.safetensors")
    # The metadata of geograd's operator files (spectral/operator_cache.h), so the test
    # reads this file with geograd's own reader.
    save_file(out, path, metadata={"format": "geograd.spectral_operators", "version": "1",
                                   "eigenpairs": str(K_EIG), "mesh": "data/shrec_16_mini/alien/test/T124.obj",
                                   "reference": "nmwsharp/diffusion-net b1019b0"})
    print(path, {k: a.shape for k, a in out.items()})


if __name__ == "__main__":
    main()
