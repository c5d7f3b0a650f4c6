#!/usr/bin/env bash
# Point models side by side: geograd's benchmarks (bench/dgcnn_bench, bench/pointnet_bench) and the
# PyTorch references (DGCNN: WangYueFt/dgcnn and the same net on PyG EdgeConv; PointNet: the dgcnn
# repo's T-Net-free PointNet and fxia22's with both T-Nets; PointNet++ SSG: yanx27), in one run,
# then a markdown table (bench/peer/points_table.py):
#   bash bench/run_points_bench.sh [--quick]
# Every workload runs in its own process at THREADS=2 threads; the peers twice, as installed and
# with jemalloc never returning pages (LD_PRELOAD, MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1).
# Each run waits for a quiet machine and is repeated (up to TRIES times) while other processes
# kept more than MAX_NOISE cores busy during it; the quietest attempt is kept, with its peak RSS
# (bench/peer/guarded.py).
# Environment: BUILD_DIR (default build/), PYTHON (default /work/venv/bin/python: torch,
# torch_geometric, numpy; bench/peer/setup_venv.sh makes one), OUT (default
# $BUILD_DIR/points-bench-results), THREADS, TRIES (default 4), MAX_NOISE (default 0.25),
# REPS (geograd repetitions, default 5), BENCHES (default "dgcnn_bench pointnet_bench"),
# FILTER (which of their benchmarks run: by default those with a row in the table), ONLY (a
# regex: run only the peers whose workload key matches, e.g. ONLY=pointnet2 to redo one).
# The references: DGCNN_SRC, POINTNET_SRC, POINTNET2_SRC (exported trees), or else DGCNN_GIT,
# POINTNET_GIT, POINTNET2_GIT (bare git dirs, exported at the pinned commits by
# bench/peer/setup_point_refs.sh into $OUT/ref, never into the repository).
# --quick: one repetition, no waiting or retries, small peer batches: checks the pipeline only.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-/work/venv/bin/python}"
out="${OUT:-$build/points-bench-results}"
threads="${THREADS:-2}" tries="${TRIES:-4}" max_noise="${MAX_NOISE:-0.25}" reps="${REPS:-5}"
filter="${FILTER:-^BM_(dgcnn_cls_|pointnet_cls_.*/[02]/|pointnet2_ssg_)}"
jemalloc=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2
peer="$root/bench/peer"
peers="${PEERS_DIR:-$root/../shared/bench/peers}"
guard=(--tries "$tries" --max-noise "$max_noise")
peer_args=()
quick=0
if [ "${1:-}" = "--quick" ]; then
  quick=1 reps=1 guard=(--tries 1 --no-wait) peer_args=(--reps 1 --batch 4 --points 512)
elif [ -n "${1:-}" ]; then
  echo "usage: bash bench/run_points_bench.sh [--quick]" >&2; exit 2
fi

"$python" -c "import torch, torch_geometric" 2>/dev/null ||
  { echo "run_points_bench: $python lacks torch or torch_geometric (bench/peer/setup_venv.sh)" >&2; exit 1; }
[ -f "$jemalloc" ] || { echo "run_points_bench: $jemalloc missing (Debian package libjemalloc2)" >&2; exit 1; }
[ -d "$peers" ] || { echo "run_points_bench: no peer scripts at $peers (set PEERS_DIR)" >&2; exit 1; }

rm -rf "$out"
mkdir -p "$out"
if [ -z "${DGCNN_SRC:-}" ] || [ -z "${POINTNET_SRC:-}" ] || [ -z "${POINTNET2_SRC:-}" ]; then
  eval "$(bash "$peer/setup_point_refs.sh" "$out/ref" 2> >(grep -v 'invalid object' >&2))"
fi
export DGCNN_SRC POINTNET_SRC POINTNET2_SRC PEERS_DIR="$peers" PYTHONWARNINGS=ignore
export GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" MKL_NUM_THREADS="$threads" \
  OPENBLAS_NUM_THREADS="$threads"
record="$out/records.jsonl"

# geograd: each benchmark of each binary in its own process.
[ -f "$build/build.ninja" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >&2
for bench in ${BENCHES:-dgcnn_bench pointnet_bench}; do
  if [ ! -f "$root/bench/$bench.cpp" ]; then
    echo "run_points_bench: bench/$bench.cpp does not exist yet; its rows stay empty" >&2
    continue
  fi
  cmake --build "$build" --target "$bench" >&2
  for name in $("$build/bench/$bench" --benchmark_list_tests | grep -E "$filter"); do
    file="$out/$(echo "${name#BM_}" | tr '/:' '--').json"
    python3 "$peer/guarded.py" --record "$record" --tag side=geograd --gbench-out "$file" "${guard[@]}" -- \
      "$build/bench/$bench" --benchmark_filter="^$name\$" --benchmark_repetitions="$reps" \
      --benchmark_report_aggregates_only=true --benchmark_out="$file" --benchmark_out_format=json
  done
done

# The peers: script, --impl, workload key in points_table.py (+ _train / _infer).
configs=("$peers/bench_dgcnn.py ref dgcnn" "$peers/bench_dgcnn.py pyg dgcnn"
         "$peers/bench_pointnet.py vanilla pointnet_vanilla" "$peers/bench_pointnet.py tnet pointnet_tnet"
         "$peer/bench_pointnet2.py ssg pointnet2_ssg")
for config in "${configs[@]}"; do
  read -r script impl workload <<< "$config"
  [[ "$workload" =~ ${ONLY:-.} ]] || continue
  for mode in train infer; do
    for alloc in default jemalloc; do
      echo "peer $(basename "$script") --impl $impl --mode $mode ($alloc)" >&2
      env_args=()
      [ "$alloc" = jemalloc ] && env_args=(LD_PRELOAD="$jemalloc" MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1)
      python3 "$peer/guarded.py" --record "$record" --tag side=peer --tag workload="${workload}_$mode" \
        --tag impl="$impl" --tag alloc="$alloc" "${guard[@]}" -- \
        env "${env_args[@]}" "$python" "$script" --impl "$impl" --mode "$mode" --threads "$threads" \
        "${peer_args[@]}"
    done
  done
done

{
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
    "$(nproc) CPUs, $threads threads; PyTorch $("$python" -c 'import torch; print(torch.__version__)')"
  [ "$quick" = 1 ] && echo "QUICK RUN (--quick): peer shapes are smaller, one repetition: a pipeline check, not a result"
  echo
  python3 "$peer/points_table.py" "$record"
} | tee "$out/table.md"
