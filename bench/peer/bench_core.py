#!/usr/bin/env python3
"""PyTorch peer of geograd's core benchmarks: the same workloads on the same shapes.

  python bench/peer/bench_core.py [--threads 2] [--only REGEX] [--out FILE] [--quick]

Workloads (keys of the printed JSON object; geograd's names in brackets):
  sgemm_nn/{64,256,1024}, sgemm_nt/1024  GFLOP/s of torch.mm(A, B[.t()], out=C)
                                         [gemm_bench]
  mlp_train_step    ms: x (256, 256) -> 3 x (Linear 1024 + ReLU) -> Linear 10,
                    cross_entropy, backward, Adam(lr=1e-3)  [mlp_bench]
  mlp_step_minor_faults   minor page faults of each of the first 20 steps of a
                    fresh model  [page_faults_bench]
  gather_linear_{fwd,fwd_bwd}/{mesh,knn}  ms of index_select + reshape + linear,
                    the two-op version of geograd's gather_linear  [gather_linear_bench]
                    mesh: N = M = 12000, K = 5, C = Cout = 64; knn: N = M = 16384, K = 20

Timing: warm-up, then `reps` samples (median reported); each sample repeats the
call until it has run for at least `min_time` seconds. "other_cores" is the mean
number of cores busy with other processes during the samples (from /proc/stat):
the machine is shared, and a number taken while it is well above 0 is suspect.
Writes one JSON object (to --out, else stdout); progress goes to stderr. --only
runs the workloads whose key matches REGEX (the MLP's two keys come together).
"""
import argparse
import json
import os
import re
import resource
import statistics
import sys
import time


def busy_seconds():
    """Non-idle CPU seconds summed over all CPUs since boot."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    idle = v[3] + v[4]
    return (sum(v[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def measure(fn, reps, min_time, warmup=2):
    """Median seconds per call of fn, and the other-cores noise indicator."""
    for _ in range(warmup):
        fn()
    per_call, others = [], []
    for _ in range(reps):
        b0, c0, t0 = busy_seconds(), time.process_time(), time.perf_counter()
        n = 0
        while True:
            fn()
            n += 1
            wall = time.perf_counter() - t0
            if wall >= min_time:
                break
        cpu, busy = time.process_time() - c0, busy_seconds() - b0
        per_call.append(wall / n)
        others.append(max(0.0, busy - cpu) / wall)
    return statistics.median(per_call), round(statistics.mean(others), 3)


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def wanted(a, *keys):
    return any(re.search(a.only, k) for k in keys)


def bench_gemm(torch, res, a):
    for trans, sizes in (("nn", (64, 256, 1024)), ("nt", (1024,))):
        for n in sizes:
            key = "sgemm_%s/%d" % (trans, n)
            if not wanted(a, key):
                continue
            A, B, C = torch.randn(n, n), torch.randn(n, n), torch.empty(n, n)
            Bop = B.t() if trans == "nt" else B
            t, other = measure(lambda: torch.mm(A, Bop, out=C), a.reps, a.min_time, warmup=3)
            res[key] = {"gflops": 2 * n ** 3 / t / 1e9, "ms": t * 1e3, "other_cores": other}
            log(key, "%.1f GFLOP/s" % res[key]["gflops"])


def make_mlp(torch):
    torch.manual_seed(0)
    nn = torch.nn
    layers, width = [], 256
    for _ in range(3):
        layers += [nn.Linear(width, 1024), nn.ReLU()]
        width = 1024
    model = nn.Sequential(*layers, nn.Linear(width, 10))
    x = torch.randn(256, 256)
    y = torch.randint(0, 10, (256,))
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)

    def step():
        opt.zero_grad()
        loss = torch.nn.functional.cross_entropy(model(x), y)
        loss.backward()
        opt.step()
        return loss
    return step


def bench_mlp(torch, res, a):
    if not wanted(a, "mlp_train_step", "mlp_step_minor_faults"):
        return
    step = make_mlp(torch)
    faults = []
    for _ in range(20):
        f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        step()
        faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0)
    res["mlp_step_minor_faults"] = {"per_step": faults}
    log("mlp minor faults per step:", faults)
    t, other = measure(step, a.reps, max(a.min_time, 0.5))
    res["mlp_train_step"] = {"ms": t * 1e3, "other_cores": other}
    log("mlp_train_step %.2f ms" % (t * 1e3))


def bench_gather_linear(torch, res, a):
    F = torch.nn.functional
    for label, n, k in (("mesh", 12000, 5), ("knn", 16384, 20)):
        modes = [m for m in ("fwd", "fwd_bwd") if wanted(a, "gather_linear_%s/%s" % (m, label))]
        if not modes:
            continue
        g = torch.Generator().manual_seed(1)
        c = cout = 64
        x = torch.randn(n, c, generator=g)
        nbr = torch.randint(0, n, (n * k,), generator=g)  # int64: what index_select takes
        w = (torch.randn(cout, k * c, generator=g) * 0.05)
        b = (torch.randn(cout, generator=g) * 0.05)
        seed = torch.randn(n, cout, generator=g)

        def fwd():
            with torch.no_grad():
                return F.linear(x.index_select(0, nbr).view(n, k * c), w, b)

        xg, wg, bg = (t.clone().requires_grad_() for t in (x, w, b))

        def fwd_bwd():
            for t in (xg, wg, bg):
                t.grad = None
            F.linear(xg.index_select(0, nbr).view(n, k * c), wg, bg).backward(seed)

        for mode, fn in (("fwd", fwd), ("fwd_bwd", fwd_bwd)):
            if mode not in modes:
                continue
            t, other = measure(fn, a.reps, a.min_time)
            key = "gather_linear_%s/%s" % (mode, label)
            res[key] = {"ms": t * 1e3, "other_cores": other}
            log(key, "%.3f ms" % (t * 1e3))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--min-time", type=float, default=0.25)
    ap.add_argument("--only", default="", help="run only the workloads whose key matches this regex")
    ap.add_argument("--out", help="write the JSON here instead of stdout")
    ap.add_argument("--quick", action="store_true", help="3 reps of 0.05 s (a smoke run, not a measurement)")
    a = ap.parse_args()
    if a.quick:
        a.reps, a.min_time = 3, 0.05
    import torch
    torch.set_num_threads(a.threads)
    res = {"impl": "torch %s" % torch.__version__, "threads": torch.get_num_threads(),
           "allocator": "LD_PRELOAD=" + os.environ["LD_PRELOAD"] if os.environ.get("LD_PRELOAD") else "default",
           "malloc_conf": os.environ.get("MALLOC_CONF", "")}
    bench_gemm(torch, res, a)
    bench_mlp(torch, res, a)
    bench_gather_linear(torch, res, a)
    text = json.dumps(res, indent=1) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
