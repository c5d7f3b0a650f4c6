"""Markdown table of the point-model side-by-side run (bench/run_points_bench.sh).

usage: python3 points_table.py RECORD.jsonl

RECORD.jsonl: lines of bench/peer/guarded.py. geograd lines (tag side=geograd) hold the Google
Benchmark JSON of one benchmark of bench/dgcnn_bench or bench/pointnet_bench; peer lines (side=peer,
workload=..., impl=..., alloc=default|jemalloc) the JSON line of a peer script. Times are per
batch call (training step: forward, loss, backward, optimiser step; inference: eval forward without
autograd). A geograd benchmark joins the first workload whose pattern matches its name; any left
over are listed under the table, so none is dropped silently. Speed-up = the peer's faster
allocator / geograd. Peak RSS: of the whole benchmark process (wait4), the same for both sides.
Noise: the largest number of cores other processes kept busy during any of the row's timings
(above ~0.25 the row is suspect).
"""
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_results import fmt, gbench_entries, gbench_ms, row  # noqa: E402

# (workload key, label, pattern for geograd's benchmark names)
WORKLOADS = [
    ("dgcnn_train", "DGCNN cls training step (batch 16, 1024 points, k 20)", r"^BM_dgcnn_cls_train_step$"),
    ("dgcnn_infer", "DGCNN cls inference (batch 16)", r"^BM_dgcnn_cls_inference$"),
    # bench/pointnet_bench.cpp: argument 0 = no T-Nets, 1 = input T-Net only, 2 = both
    ("pointnet_vanilla_train", "PointNet cls training step, no T-Nets (batch 32)", r"^BM_pointnet_cls_train_step/0$"),
    ("pointnet_vanilla_infer", "PointNet cls inference, no T-Nets (batch 32)", r"^BM_pointnet_cls_inference/0$"),
    ("pointnet_tnet_train", "PointNet cls training step, both T-Nets (batch 32)", r"^BM_pointnet_cls_train_step/2$"),
    ("pointnet_tnet_infer", "PointNet cls inference, both T-Nets (batch 32)", r"^BM_pointnet_cls_inference/2$"),
    ("pointnet2_ssg_train", "PointNet++ SSG cls training step (batch 16, 1024 points)",
     r"^BM_pointnet2_ssg_train_step$"),
    ("pointnet2_ssg_infer", "PointNet++ SSG cls inference (batch 16)", r"^BM_pointnet2_ssg_inference$"),
]


def load(path):
    geograd, peers = {}, {}
    leftover = []
    with open(path) as f:
        records = [json.loads(line) for line in f]
    for r in records:
        if r.get("side") == "geograd":
            for name, b in gbench_entries(r["result"]).items():
                key = next((w[0] for w in WORKLOADS if re.search(w[2], name, re.I)), None)
                entry = {"name": name, "ms": gbench_ms(b), "rss": r["peak_rss_mb"], "noise": r["noise"]}
                if key is None or key in geograd:
                    leftover.append(entry)
                else:
                    geograd[key] = entry
        elif r.get("side") == "peer":
            res = r["result"]
            slot = peers.setdefault(r["workload"], {}).setdefault(res.get("impl", r.get("impl")), {})
            slot[r["alloc"]] = {"ms": res["median_ms"], "rss": r["peak_rss_mb"], "noise": r["noise"]}
    return geograd, peers, leftover


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    geograd, peers, leftover = load(sys.argv[1])
    lines = [row(["workload", "geograd ms", "peer", "peer ms (as installed)", "peer ms (jemalloc)",
                  "speed-up vs faster peer allocator", "peak RSS MB: geograd / peer / peer jemalloc", "noise"]),
             row(["---"] * 8)]
    summary = []
    for key, label, _ in WORKLOADS:
        g = geograd.get(key)
        impls = peers.get(key, {}) or {"-": {}}
        fastest = None
        for impl, by_alloc in impls.items():
            d, j = by_alloc.get("default"), by_alloc.get("jemalloc")
            best = min((x["ms"] for x in (d, j) if x), default=None)
            if best is not None and (fastest is None or best < fastest[0]):
                fastest = (best, impl, "jemalloc" if j and j["ms"] == best else "as installed")
            speed = "-" if g is None or best is None else "%.2fx" % (best / g["ms"])
            rss = " / ".join(fmt(x["rss"] if x else None, 4) for x in (g, d, j))
            noise = max([x["noise"] for x in (g, d, j) if x] + [0.0])
            lines.append(row([label, fmt(g and g["ms"]), impl, fmt(d and d["ms"]), fmt(j and j["ms"]), speed, rss,
                              "%.2f" % noise]))
        if g and fastest and len(impls) > 1:
            summary.append("%s: geograd %.2fx the fastest peer (%s, %s)" % (label, fastest[0] / g["ms"], fastest[1],
                                                                           fastest[2]))
    if summary:
        lines += [""] + ["- " + s for s in summary]
    if leftover:
        lines += ["", "geograd benchmarks without a peer row: " +
                  ", ".join("%s %s ms" % (e["name"], fmt(e["ms"])) for e in leftover)]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
