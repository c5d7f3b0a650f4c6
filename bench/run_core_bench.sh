#!/usr/bin/env bash
# Runs geograd's core benchmarks and their PyTorch peer in one go, then prints a
# markdown table of ratios (bench/peer/core_table.py):
#   bash bench/run_core_bench.sh [--quick]
# geograd: gemm_bench, mlp_bench, gather_linear_bench (5 repetitions, medians),
# page_faults_bench. PyTorch (bench/peer/bench_core.py) twice: as installed, and
# with jemalloc never returning pages (the usual PyTorch-on-CPU tuning).
# Everything at THREADS=2 threads.
#
# The machine may be shared: every workload runs on its own, and is run again
# (up to TRIES times, after a pause) while the cores used by other processes
# during it exceed MAX_NOISE; the quietest attempt is kept, and the table shows
# its noise. Environment: BUILD_DIR (default build/), PYTHON (default
# /work/venv/bin/python), OUT (default $BUILD_DIR/bench-results), THREADS,
# TRIES (default 6), MAX_NOISE (default 0.2).
# --quick: one repetition, short runs, no retries: checks the pipeline only.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-/work/venv/bin/python}"
out="${OUT:-$build/bench-results}"
threads="${THREADS:-2}" tries="${TRIES:-6}" max_noise="${MAX_NOISE:-0.2}"
jemalloc=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2
table="$root/bench/peer/core_table.py"
reps=5 peer_args=()
if [ "${1:-}" = "--quick" ]; then
  reps=1 tries=1 peer_args=(--quick)
elif [ -n "${1:-}" ]; then
  echo "usage: bash bench/run_core_bench.sh [--quick]" >&2; exit 2
fi

"$python" -c "import torch" || { echo "run_core_bench: $python has no torch (set PYTHON)" >&2; exit 1; }
[ -f "$jemalloc" ] || { echo "run_core_bench: $jemalloc missing (Debian package libjemalloc2)" >&2; exit 1; }

[ -f "$build/build.ninja" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target gemm_bench mlp_bench gather_linear_bench page_faults_bench >&2
rm -rf "$out"
mkdir -p "$out"
export GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" MKL_NUM_THREADS="$threads"

# guarded FILE CMD...: runs CMD (which writes its JSON results to FILE) until the
# results saw fewer than $max_noise cores busy elsewhere, at most $tries times.
guarded() {
  local file="$1" best="" noise
  shift
  for ((try = 1; try <= tries; ++try)); do
    "$@" >&2
    noise="$(python3 "$table" --noise "$file")"
    if [ -z "$best" ] || python3 -c "import sys; sys.exit(not $noise < $best)"; then
      best="$noise"
      cp "$file" "$file.best"
    fi
    python3 -c "import sys; sys.exit(not $noise < $max_noise)" && break
    echo "run_core_bench: $(basename "$file"): $noise cores busy elsewhere, attempt $try of $tries" >&2
    [ "$try" -lt "$tries" ] && sleep 20
  done
  mv "$file.best" "$file"
}

# geograd: one benchmark per run.
for bench in gemm_bench mlp_bench gather_linear_bench; do
  for name in $("$build/bench/$bench" --benchmark_list_tests); do
    file="$out/$(echo "${name#BM_}" | tr '/:' '--').json"
    guarded "$file" "$build/bench/$bench" --benchmark_filter="^$name\$" \
      --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
      --benchmark_out="$file" --benchmark_out_format=json
  done
done
# Fault counts do not depend on how busy the machine is: one run.
"$build/bench/page_faults_bench" --benchmark_out="$out/page_faults.json" --benchmark_out_format=json >&2

# PyTorch: the same workloads, one per process, with each allocator.
keys=(sgemm_nn/64 sgemm_nn/256 sgemm_nn/1024 sgemm_nt/1024 mlp_train_step
      gather_linear_fwd/mesh gather_linear_fwd_bwd/mesh gather_linear_fwd/knn gather_linear_fwd_bwd/knn)
for key in "${keys[@]}"; do
  tag="${key//\//-}"
  guarded "$out/torch-default-$tag.json" \
    "$python" "$root/bench/peer/bench_core.py" --threads "$threads" --only "^$key\$" \
    --out "$out/torch-default-$tag.json" "${peer_args[@]}"
  guarded "$out/torch-jemalloc-$tag.json" \
    env LD_PRELOAD="$jemalloc" MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1 \
    "$python" "$root/bench/peer/bench_core.py" --threads "$threads" --only "^$key\$" \
    --out "$out/torch-jemalloc-$tag.json" "${peer_args[@]}"
done

echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) CPUs"
echo
python3 "$table" "$out"
