#!/usr/bin/env bash
# The soft regular triangulation side by side with its dense PyTorch peer, in one run:
# bench/inclusion_score_bench (each N in its own process, so peak_rss_mb is that N's)
# and bench/peer/bench_inclusion_score.py at N = 1000 (at N = 10000 the peer's dense
# N x T x K tensor alone is 9 GB, several of which the graph keeps: not run).
#   bash bench/run_recon_bench.sh
# Environment: BUILD_DIR (default build/), PYTHON (default .venv-bench/bin/python beside
# the repository's root: bench/peer/setup_venv.sh makes it), THREADS (default 2).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-$root/.venv-bench/bin/python}"
threads="${THREADS:-2}"
export GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" MKL_NUM_THREADS="$threads"
lscpu | grep 'Model name'
for n in 1000 10000; do
  "$build/bench/inclusion_score_bench" --benchmark_filter="N:$n/" --benchmark_format=console 2>&1 | grep BM_
done
"$python" "$root/bench/peer/bench_inclusion_score.py" --n 1000 --threads "$threads" --reps "${REPS:-3}"
