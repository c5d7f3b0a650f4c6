#!/usr/bin/env bash
# MeshCNN side by side: the reference implementation (PyTorch, 2 threads; as
# installed and with jemalloc set never to return memory) and geograd, in one run,
# on the same synthetic meshes (750-edge classification, 2250-edge segmentation).
#   bash bench/run_meshcnn_bench.sh [BUILD_DIR]
# Needs: a build with bench/meshcnn_bench; a bare git dir of ranahanocka/MeshCNN
# in MESHCNN_GIT (the reference is exported from it at the pinned commit into a
# temporary folder, never into this repository); PY, a Python with torch and numpy
# (bench/peer/setup_venv.sh makes one); ../shared/bench/peers (the peer scripts).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
peers=$here/../../shared/bench/peers
: "${MESHCNN_GIT:?set MESHCNN_GIT to a bare git dir of ranahanocka/MeshCNN}"
PY=${PY:-$here/../.venv-bench/bin/python}
jemalloc=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

mkdir -p "$work/meshcnn"
git --git-dir="$MESHCNN_GIT" archive 5bf0b899d48eb204b9b73bc1af381be20f4d7df1 models data options util \
  | tar -x -C "$work/meshcnn"
export MESHCNN_SRC=$work/meshcnn MESHCNN_DATA=$work/data OMP_NUM_THREADS=2 MKL_NUM_THREADS=2
"$PY" "$peers/make_meshcnn_data.py" "$work/data" >&2

out=$work/results.jsonl
for alloc in default jemalloc; do
  for job in "cls train" "cls infer" "seg train" "seg infer" "prep train"; do
    set -- $job
    echo "reference $1 $2 ($alloc)" >&2
    if [ $alloc = jemalloc ]; then
      LD_PRELOAD=$jemalloc MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1 \
        "$PY" "$peers/bench_meshcnn.py" --part "$1" --mode "$2" --threads 2 | sed "s/^{/{\"alloc\": \"$alloc\", /" >> "$out"
    else
      "$PY" "$peers/bench_meshcnn.py" --part "$1" --mode "$2" --threads 2 | sed "s/^{/{\"alloc\": \"$alloc\", /" >> "$out"
    fi
  done
done
echo "geograd (float32, then bf16 matmul precision)" >&2
GEOGRAD_NUM_THREADS=2 GEOGRAD_MESHCNN_BENCH_DATA=$work/data "$build/bench/meshcnn_bench" \
  --benchmark_format=json > "$work/geograd.json"
GEOGRAD_MATMUL_PRECISION=bf16 GEOGRAD_NUM_THREADS=2 GEOGRAD_MESHCNN_BENCH_DATA=$work/data "$build/bench/meshcnn_bench" \
  --benchmark_filter='train|inference' --benchmark_format=json > "$work/geograd-bf16.json"
"$PY" "$here/peer/meshcnn_table.py" "$out" "$work/geograd.json" "$work/geograd-bf16.json"
