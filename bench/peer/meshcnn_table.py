"""Markdown table of the MeshCNN side-by-side run (bench/run_meshcnn_bench.sh).

usage: python meshcnn_table.py REFERENCE.jsonl GEOGRAD.json [GEOGRAD_BF16.json]
REFERENCE.jsonl: lines from ../shared/bench/peers/bench_meshcnn.py with an "alloc"
field added; GEOGRAD.json: Google Benchmark JSON of bench/meshcnn_bench (float32);
GEOGRAD_BF16.json: the same with GEOGRAD_MATMUL_PRECISION=bf16 (extra columns).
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


def speedup(ref_ms, ms):
    return "-" if ms is None or ref_ms is None else f"{ref_ms / ms:.1f}x"


def table(ref_path, geo_path, bf16_path=None):
    ref, geo = reference(ref_path), ours(geo_path)
    bf16 = ours(bf16_path) if bf16_path else None
    rows = [("cls_train_step", "training step, cls (750 edges, batch 16)"),
            ("seg_train_step", "training step, seg U-Net (2280 edges, batch 12)"),
            ("cls_inference", "inference per mesh, cls (batch 16)"),
            ("seg_inference", "inference per mesh, seg (batch 12)"),
            ("prep_750", "preprocessing per mesh, 750 edges"),
            ("prep_2250", "preprocessing per mesh, 2250 edges")]
    head = "| workload | reference ms (as installed) | reference ms (jemalloc) | geograd fp32 ms | speed-up vs jemalloc |"
    if bf16 is not None:
        head += " geograd bf16 ms | speed-up vs jemalloc |"
    lines = [head + " other cores busy (geograd runs) |", "|---" * (head.count("|")) + "|"]
    for key, label in rows:
        d, j = ref.get((key, "default")), ref.get((key, "jemalloc"))
        g, noise = geo.get(key, (None, 0))
        row = f"| {label} | {fmt(d)} | {fmt(j)} | {fmt(g)} | {speedup(j, g)} |"
        if bf16 is not None:
            b, noise_b = bf16.get(key, (None, 0))
            row += f" {fmt(b)} | {speedup(j, b)} |"
            noise = max(noise, noise_b)
        lines.append(row + f" {noise:.2f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(table(*sys.argv[1:4]))
