#!/usr/bin/env python3
"""PyTorch peer of bench/inclusion_score_bench.cpp: the soft regular triangulation's
scores, forward and backward of their sum, computed densely as the authors' code
does (Rakotosaona et al. 2021, diff_triangles/weighted_triangulation2D.py): an
N x N distance matrix for the K = 80 neighbours, all K(K-1)/2 pairs' power vertices,
the T = 2800 nearest (700 per quadrant), and one N x T x K tensor of half-plane
distances, reduced by min. float32, the same points as geograd (same formula).

  python bench/peer/bench_inclusion_score.py [--n 1000] [--threads 2] [--reps 5]

Prints one JSON object: ms per step (median), peak RSS in MB, and whether the
dense tensor fit (an N too large for memory reports the error instead).
"""
import argparse
import json
import math
import resource
import statistics
import time

import torch

K, T, SHARPNESS, EPS = 80, 2800, 1000.0, 1e-6


def jittered_grid(n):
    side = math.ceil(math.sqrt(n))
    i = torch.arange(n, dtype=torch.float64)
    x = (torch.remainder(i, side) + 0.5 + 0.3 * torch.sin(12.9898 * i)) / side
    y = (torch.div(i, side, rounding_mode="floor") + 0.5 + 0.3 * torch.sin(78.233 * i)) / side
    w = 0.02 * (1 + torch.sin(3.7 * i)) / (side * side)
    return torch.stack([x, y], 1).float(), w.float()


def scores(p, w):
    n = p.shape[0]
    with torch.no_grad():
        nb = torch.topk(torch.cdist(p, p), K + 1, largest=False).indices[:, 1:]
    d = p[nb] - p[:, None, :]                                  # N x K x 2, centred on p_i
    r2 = (d * d).sum(-1)
    alpha = 0.5 - (w[:, None] - w[nb]) / (2 * r2)
    mid = (1 - alpha)[..., None] * d
    normal = d / torch.sqrt(r2)[..., None]
    planes = torch.cat([normal, -(mid * normal).sum(-1, keepdim=True)], -1)   # N x K x 3
    a, b = torch.triu_indices(K, K, 1)
    inter = torch.cross(planes[:, a], planes[:, b], dim=-1)   # N x P x 3
    parallel = inter[..., 2].abs() < EPS
    vert = inter[..., :2] / torch.where(parallel, torch.ones_like(inter[..., 2]), inter[..., 2])[..., None]
    vert = torch.where(parallel[..., None], torch.full_like(vert, 1e7), vert)
    with torch.no_grad():
        dist = (vert * vert).sum(-1)
        picks = []
        for sx, sy in ((-1, -1), (-1, 1), (1, -1), (1, 1)):
            inside = (vert[..., 0] * sx > 0) & (vert[..., 1] * sy > 0)
            picks.append(torch.topk(torch.where(inside, dist, dist * 1000), T // 4, largest=False).indices)
        pick = torch.cat(picks, 1)                             # N x T
    v = torch.gather(vert, 1, pick[..., None].expand(-1, -1, 2))
    ja, jb = a[pick], b[pick]
    h = (planes[:, None, :, :2] * v[:, :, None, :]).sum(-1) + planes[:, None, :, 2]   # N x T x K
    own = torch.zeros_like(h, dtype=torch.bool)
    own.scatter_(2, ja[..., None], True)
    own.scatter_(2, jb[..., None], True)
    h = torch.where(own, torch.full_like(h, -1e10), h)
    return torch.sigmoid(SHARPNESS * (-h).min(2).values)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    p0, w0 = jittered_grid(args.n)
    times = []
    try:
        for rep in range(args.reps + 1):
            p, w = p0.clone().requires_grad_(), w0.clone().requires_grad_()
            start = time.perf_counter()
            scores(p, w).sum().backward()
            if rep:  # the first is warm-up
                times.append(1000 * (time.perf_counter() - start))
        result = {"n": args.n, "ms": statistics.median(times), "fits": True}
    except RuntimeError as e:  # out of memory
        result = {"n": args.n, "fits": False, "error": str(e).splitlines()[0][:200]}
    result["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    result["threads"] = args.threads
    result["torch"] = torch.__version__
    print(json.dumps(result))


if __name__ == "__main__":
    main()
