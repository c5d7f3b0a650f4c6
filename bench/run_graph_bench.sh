#!/usr/bin/env bash
# Issue 21's GCN comparison in one run: geograd's bench/gcn_bench (3-layer GCN, 16 -> 64 -> 64
# -> 8, forward + backward on the 10,044-vertex rocker-arm vertex graph) beside PyG's GCNConv
# and a hand-written torch.sparse.mm CSR GCN (bench/peer/bench_gcn_mesh.py) on the same graph,
# each in its own process at THREADS=2 threads, noise-guarded (bench/peer/guarded.py: waits for
# a quiet machine, repeats a noisy attempt up to TRIES times, keeps the quietest), then a table:
#   bash bench/run_graph_bench.sh
# Environment: BUILD_DIR (default build/), PYTHON (default /work/main/.venv-bench/bin/python:
# torch, torch_geometric), OUT (default $BUILD_DIR/graph-bench-results), THREADS, TRIES (4),
# MAX_NOISE (0.25), REPS (geograd repetitions, 5).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-/work/main/.venv-bench/bin/python}"
out="${OUT:-$build/graph-bench-results}"
threads="${THREADS:-2}" reps="${REPS:-5}"
guard=(--tries "${TRIES:-4}" --max-noise "${MAX_NOISE:-0.25}")
peer="$root/bench/peer"

rm -rf "$out"
mkdir -p "$out"
export PYTHONWARNINGS=ignore GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" \
  MKL_NUM_THREADS="$threads" OPENBLAS_NUM_THREADS="$threads"
record="$out/records.jsonl"
cmake --build "$build" --target gcn_bench >&2
python3 "$peer/guarded.py" --record "$record" --tag side=geograd --gbench-out "$out/gcn_bench.json" "${guard[@]}" -- \
  "$build/bench/gcn_bench" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/gcn_bench.json" --benchmark_out_format=json
for impl in pyg torch_csr; do
  python3 "$peer/guarded.py" --record "$record" --tag side=peer --tag impl="$impl" "${guard[@]}" -- \
    "$python" "$peer/bench_gcn_mesh.py" --impl "$impl" --threads "$threads"
done
{
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
    "$(nproc) CPUs, $threads threads; PyTorch $("$python" -c 'import torch; print(torch.__version__)')"
  echo
  python3 "$peer/graph_table.py" "$record"
} | tee "$out/table.md"
