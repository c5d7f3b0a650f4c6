#!/usr/bin/env python3
"""The markdown table of bench/run_graph_bench.sh from its records (bench/peer/guarded.py):
median ms of the 3-layer GCN's forward + backward and forward alone, per mesh and
implementation, and each time over geograd's on that mesh.

    python3 bench/peer/graph_table.py RECORDS.jsonl
"""
import json
import sys


def geograd_ms(result, name):
    """Median real time (ms) of benchmark `name` in a Google Benchmark JSON result."""
    for b in result["benchmarks"]:
        if b["run_name"] == name and b.get("aggregate_name") == "median":
            return b["real_time"]
    raise SystemExit("graph_table.py: no median of %s in the geograd record" % name)


def main(path):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    print("| mesh | implementation | fwd+bwd ms | fwd ms | fwd+bwd / geograd's | other cores busy |")
    print("| --- | --- | --- | --- | --- | --- |")
    for mesh in dict.fromkeys(r.get("mesh", "rocker-arm") for r in rows):
        here = [r for r in rows if r.get("mesh", "rocker-arm") == mesh]
        ours = next(r for r in here if r["side"] == "geograd")
        fb = geograd_ms(ours["result"], "BM_gcn3_fwd_bwd/real_time")
        table = [("geograd (A_hat once)", fb, geograd_ms(ours["result"], "BM_gcn3_fwd/real_time"), ours["noise"]),
                 ("geograd (gcn_norm every step)", geograd_ms(ours["result"], "BM_gcn3_fwd_bwd_norm/real_time"), None,
                  ours["noise"])]
        for r in here:
            if r["side"] == "peer":
                table.append((r["result"]["impl"], r["result"]["median_ms"], r["result"]["fwd_median_ms"], r["noise"]))
        for name, ms, fwd, noise in table:
            print("| %s | %s | %.2f | %s | %.2f | %.2f |"
                  % (mesh, name, ms, "-" if fwd is None else "%.2f" % fwd, ms / fb, noise))

if __name__ == "__main__":
    main(sys.argv[1])
