"""Markdown table of the MeshCNN side-by-side run (bench/run_meshcnn_bench.sh).

usage: python meshcnn_table.py REFERENCE.jsonl GEOGRAD.json
REFERENCE.jsonl: lines from ../shared/bench/peers/bench_meshcnn.py with an "alloc"
field added; GEOGRAD.json: Google Benchmark JSON of bench/meshcnn_bench.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_results import fmt, gbench_ms  # noqa: E402


def reference(path):
    ref = {}
    for line in open(path):
        r = json.loads(line)
        if r["mode"] == "prep":
            ref[("prep_750", r["alloc"])] = r["cls"]["from_scratch_noaug_ms"]
            ref[("prep_2250", r["alloc"])] = r["seg"]["from_scratch_noaug_ms"]
            continue
        part = r["workload"].replace("meshcnn_", "")
        key = f"{part}_train_step" if r["mode"] == "train" else f"{part}_inference"
        ref[(key, r["alloc"])] = r["median_ms"] if r["mode"] == "train" else r["per_mesh_ms"]
    return ref


def ours(path):
    out = {}
    for b in json.load(open(path))["benchmarks"]:
        name = b["name"].split("/")[0].replace("BM_meshcnn_", "")
        ms = gbench_ms(b)
        if name.endswith("inference"):
            ms /= b["meshes"]
        out[name] = (ms, b.get("other_cores", 0.0))
    return out


def main():
    ref, geo = reference(sys.argv[1]), ours(sys.argv[2])
    rows = [("cls_train_step", "training step, cls (750 edges, batch 16)"),
            ("seg_train_step", "training step, seg U-Net (2280 edges, batch 12)"),
            ("cls_inference", "inference per mesh, cls (batch 16)"),
            ("seg_inference", "inference per mesh, seg (batch 12)"),
            ("prep_750", "preprocessing per mesh, 750 edges"),
            ("prep_2250", "preprocessing per mesh, 2250 edges")]
    print("| workload | reference ms (as installed) | reference ms (jemalloc) | geograd ms | "
          "speed-up vs jemalloc | other cores busy (geograd run) |")
    print("|---|---|---|---|---|---|")
    for key, label in rows:
        d, j = ref.get((key, "default")), ref.get((key, "jemalloc"))
        g, noise = geo.get(key, (None, 0))
        speed = "-" if g is None or j is None else f"{j / g:.1f}x"
        print(f"| {label} | {fmt(d)} | {fmt(j)} | {fmt(g)} | {speed} | {noise:.2f} |")


if __name__ == "__main__":
    main()
