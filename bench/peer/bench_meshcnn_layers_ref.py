#!/usr/bin/env python3
"""The reference's MeshCNN layers timed in PyTorch on the shapes of
bench/mesh_layers_bench.cpp (12 human_seg training meshes, first by name,
padded to 2280 edges; levels 2280 -> 1800 -> 1350 -> 600).

The layers are tests/golden/meshcnn_reference.py: the reference's algorithms as
it runs them (a Python loop over a heap per mesh, a dense E x E union matrix,
numpy edge arrays; MeshConv builds its gather index on every call), checked
against geograd by tests/golden/meshcnn_golden_test.cpp. Times are the median
of --repeat runs, in milliseconds, with torch.set_num_threads(--threads).

    /work/venv/bin/python bench/peer/bench_meshcnn_layers_ref.py [--threads 2]
"""
import argparse
import copy
import glob
import os
import statistics
import sys
import time

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "golden"))
import meshcnn_reference as ref  # noqa: E402

SHARED = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data"))
ROWS = [2280, 1800, 1350, 600]
CHANNELS = [32, 64, 128, 256]
BATCH = 12


def timed(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    paths = sorted(glob.glob(os.path.join(SHARED, "human_seg", "train", "*.obj")))[:BATCH]
    levels = [[ref.RefMesh(p) for p in paths]]
    for i in range(3):  # the meshes at each level, pooled once by random features
        meshes = copy.deepcopy(levels[-1])
        ref.mesh_pool(torch.randn(BATCH, CHANNELS[i], ROWS[i], dtype=torch.float64), meshes, ROWS[i + 1])
        levels.append(meshes)

    print(f"reference layers, torch {torch.__version__}, {args.threads} threads, median of {args.repeat} (ms)")
    for i, c_in in enumerate([5] + CHANNELS):
        level = max(0, i - 1)
        E, C, O = ROWS[level], c_in, CHANNELS[level]
        gemms = [m.gemm for m in levels[level]]
        x = torch.randn(BATCH, C, E, requires_grad=True)
        w = (torch.randn(O, C, 1, 5) * 0.02).requires_grad_()
        b = torch.zeros(O, requires_grad=True)
        seed = torch.randn(BATCH, O, E)
        with torch.no_grad():
            fwd = timed(lambda: ref.mesh_conv(x, gemms, w, b), args.repeat)
        fwd_bwd = timed(lambda: ref.mesh_conv(x, gemms, w, b).backward(seed), args.repeat)
        print(f"mesh_conv   E={E} C={C} O={O}: forward {fwd:9.1f}  forward+backward {fwd_bwd:9.1f}")

    for i in range(3):
        x = torch.randn(BATCH, CHANNELS[i], ROWS[i], requires_grad=True)
        seed = torch.randn(BATCH, CHANNELS[i], ROWS[i + 1])
        copies = [copy.deepcopy(levels[i]) for _ in range(args.repeat)]
        it = iter(copies)
        pool = timed(lambda: ref.mesh_pool(x, next(it), ROWS[i + 1]).backward(seed), args.repeat)
        up_meshes = [copy.deepcopy(levels[i]) for _ in range(args.repeat)]
        for m in up_meshes:
            with torch.no_grad():
                ref.mesh_pool(x, m, ROWS[i + 1])
        it = iter(up_meshes)
        xu = torch.randn(BATCH, CHANNELS[i], ROWS[i + 1], requires_grad=True)
        seed_u = torch.randn(BATCH, CHANNELS[i], ROWS[i])
        unpool = timed(lambda: ref.mesh_unpool(xu, next(it), ROWS[i]).backward(seed_u), args.repeat)
        print(f"mesh_pool   {ROWS[i]} -> {ROWS[i + 1]} C={CHANNELS[i]}: forward+backward {pool:9.1f}   "
              f"mesh_unpool back: forward+backward {unpool:9.1f}")


if __name__ == "__main__":
    main()
