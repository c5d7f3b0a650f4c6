#!/usr/bin/env python3
"""Markdown table of geograd's core benchmarks against the PyTorch peer.

  python3 bench/peer/core_table.py RESULTS_DIR
  python3 bench/peer/core_table.py --noise FILE   (the largest other_cores in FILE)

RESULTS_DIR (written by bench/run_core_bench.sh) holds Google Benchmark JSON
files (geograd; medians of repetitions) and the peer's outputs
torch-default*.json and torch-jemalloc*.json (bench/peer/bench_core.py), which
are merged per allocator.
Ratios are "how many times better geograd is": geograd / torch for GFLOP/s,
torch / geograd for times. "noise" is the largest other_cores seen by either
side for that row (cores busy with other processes; above ~0.25 the row is suspect).
"""
import json
import pathlib
import sys

SHAPES = {"0": "mesh", "1": "knn"}


def geograd_results(d):
    """{canonical name: benchmark entry}: medians when there are repetitions."""
    out = {}
    for f in sorted(d.glob("*.json")):
        data = json.loads(f.read_text())
        for b in data.get("benchmarks", []):
            if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            name = b.get("run_name", b["name"])
            parts = [p for p in name.split("/") if ":" not in p and p != "real_time"]
            base = parts[0][3:] if parts[0].startswith("BM_") else parts[0]
            args = [SHAPES.get(p, p) if base.startswith("gather_linear") else p for p in parts[1:]]
            b["noise"] = max_noise(f)  # the file's worst, as run_core_bench.sh judged it
            out["/".join([base] + args)] = b
    return out


def eigen_simd(d):
    for f in sorted(d.glob("*.json")):
        simd = json.loads(f.read_text()).get("context", {}).get("eigen_simd")
        if simd:
            return simd
    return "?"


def peer_results(d, allocator):
    merged = {}
    for f in sorted(d.glob("torch-%s*.json" % allocator)):
        merged.update(json.loads(f.read_text()))
    return merged


def max_noise(path):
    """Largest other_cores of a geograd (Google Benchmark) or peer result file."""
    data = json.loads(pathlib.Path(path).read_text())
    # (a benchmark's stddev and cv aggregates are spreads, not noise levels)
    entries = [b for b in data.get("benchmarks", []) if b.get("aggregate_name") not in ("stddev", "cv")]
    entries = entries or [v for v in data.values() if isinstance(v, dict)]
    return max([e.get("other_cores", 0) for e in entries] + [0])


def ms(b):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["real_time"] * scale


def fmt(x, digits=3):
    if x is None:
        return "-"
    return ("%%.%dg" % digits) % x if abs(x) < 1000 else "%.0f" % x


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def row(cells):
    return "| " + " | ".join(cells) + " |"


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--noise":
        print("%.3f" % max_noise(sys.argv[2]))
        return
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = pathlib.Path(sys.argv[1])
    g = geograd_results(d)
    t_def, t_jem = peer_results(d, "default"), peer_results(d, "jemalloc")

    lines = ["geograd: %s threads, Eigen SIMD %s; PyTorch: %s, %s threads. Ratio = how many times better"
             " geograd is (GFLOP/s: geograd / torch; times: torch / geograd)." % (
                 int(next(iter(g.values()))["threads"]) if g else "?", eigen_simd(d), t_def["impl"],
                 t_def["threads"]), "",
             row(["workload", "unit", "geograd", "torch default", "ratio", "torch jemalloc", "ratio", "noise"]),
             row(["---"] * 8)]

    def add(label, unit, gval, key, field, higher_better, noise):
        tv = [p.get(key, {}).get(field) for p in (t_def, t_jem)]
        rs = [ratio(gval, t) if higher_better else ratio(t, gval) for t in tv]
        noise = max([noise] + [p.get(key, {}).get("other_cores", 0) for p in (t_def, t_jem)])
        lines.append(row([label, unit, fmt(gval), fmt(tv[0]), fmt(rs[0], 2), fmt(tv[1]), fmt(rs[1], 2),
                          "%.2f" % noise]))

    for name in ("sgemm_nn/64", "sgemm_nn/256", "sgemm_nn/1024", "sgemm_nt/1024"):
        if name in g:
            add(name, "GFLOP/s", g[name]["GFLOP/s"], name, "gflops", True, g[name]["noise"])
    if "mlp_train_step" in g:
        add("MLP train step (256 x [256, 3x1024, 10], Adam)", "ms", ms(g["mlp_train_step"]), "mlp_train_step", "ms",
            False, g["mlp_train_step"]["noise"])
    for mode in ("fwd", "fwd_bwd"):
        for shape in ("mesh", "knn"):
            peer_key = "gather_linear_%s/%s" % (mode, shape)
            for impl in ("fused", "two_op"):
                name = "gather_linear_%s_%s/%s" % (impl, mode, shape)
                if name in g:
                    add("%s %s, geograd %s" % (peer_key.split("/")[0], shape, impl.replace("_", "-")), "ms",
                        ms(g[name]), peer_key, "ms", False, g[name]["noise"])

    pf = g.get("mlp_step_minor_faults")
    if pf:
        lines += ["", "Minor page faults per MLP training step (getrusage ru_minflt):", "",
                  row(["implementation", "step 1", "step 2", "max from step 3"]), row(["---"] * 4),
                  row(["geograd", "%d" % pf["faults_step1"], "%d" % pf["faults_step2"],
                       "%d" % pf["faults_max_step3+"]])]
        for label, p in (("torch default", t_def), ("torch jemalloc", t_jem)):
            steps = p.get("mlp_step_minor_faults", {}).get("per_step")
            if steps:
                lines.append(row([label, str(steps[0]), str(steps[1]), str(max(steps[2:]))]))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
