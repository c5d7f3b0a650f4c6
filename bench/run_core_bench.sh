#!/usr/bin/env bash
# Runs geograd's core benchmarks and their PyTorch peer in one go, then prints a
# markdown table of ratios (bench/peer/core_table.py):
#   bash bench/run_core_bench.sh [--quick]
# geograd: gemm_bench, mlp_bench, gather_linear_bench (5 repetitions, medians),
# page_faults_bench. PyTorch (bench/peer/bench_core.py) twice: as installed, and
# with jemalloc never returning pages (the usual PyTorch-on-CPU tuning).
# Everything at THREADS=2 threads. Environment: BUILD_DIR (default build/),
# PYTHON (default /work/venv/bin/python), OUT (default $BUILD_DIR/bench-results).
# --quick: one repetition and short runs, to check the pipeline (not a measurement).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-/work/venv/bin/python}"
out="${OUT:-$build/bench-results}"
threads="${THREADS:-2}"
jemalloc=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2
reps=5 peer_args=()
if [ "${1:-}" = "--quick" ]; then
  reps=1 peer_args=(--quick)
elif [ -n "${1:-}" ]; then
  echo "usage: bash bench/run_core_bench.sh [--quick]" >&2; exit 2
fi

"$python" -c "import torch" || { echo "run_core_bench: $python has no torch (set PYTHON)" >&2; exit 1; }
[ -f "$jemalloc" ] || { echo "run_core_bench: $jemalloc missing (Debian package libjemalloc2)" >&2; exit 1; }

benches=(gemm_bench mlp_bench gather_linear_bench page_faults_bench)
[ -f "$build/build.ninja" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target "${benches[@]}"
mkdir -p "$out"

export GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" MKL_NUM_THREADS="$threads"
for b in gemm_bench mlp_bench gather_linear_bench; do
  echo "== $b" >&2
  "$build/bench/$b" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$b.json" --benchmark_out_format=json >&2
done
echo "== page_faults_bench" >&2
"$build/bench/page_faults_bench" --benchmark_out="$out/page_faults_bench.json" --benchmark_out_format=json >&2

echo "== PyTorch, default allocator" >&2
"$python" "$root/bench/peer/bench_core.py" --threads "$threads" "${peer_args[@]}" > "$out/torch-default.json"
echo "== PyTorch, jemalloc" >&2
LD_PRELOAD="$jemalloc" MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1 \
  "$python" "$root/bench/peer/bench_core.py" --threads "$threads" "${peer_args[@]}" > "$out/torch-jemalloc.json"

echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) CPUs"
python3 "$root/bench/peer/core_table.py" "$out"
