#!/usr/bin/env bash
# Issue 21's GCN comparison in one run: geograd's bench/gcn_bench (3-layer GCN, 16 -> 64 -> 64
# -> 8, forward + backward) beside PyG's GCNConv and a hand-written torch.sparse.mm CSR GCN on
# the same graph, for two 10k-vertex meshes:
#   rocker-arm   the 10,044-vertex common-3d-test-models mesh (peer: bench/peer/bench_gcn_mesh.py)
#   icosphere5   trimesh's icosphere(5), 10,242 vertices, the graph of the issue's numbers (peer:
#                ../shared/bench/peers/bench_gcn.py; geograd reads the same mesh, written as OBJ)
# each in its own process at THREADS=2 threads, noise-guarded (bench/peer/guarded.py: waits for
# a quiet machine, repeats a noisy attempt up to TRIES times, keeps the quietest), then a table:
#   bash bench/run_graph_bench.sh
# Environment: BUILD_DIR (default build/), PYTHON (default /work/main/.venv-bench/bin/python:
# torch, torch_geometric, trimesh), OUT (default $BUILD_DIR/graph-bench-results), THREADS, TRIES
# (4), MAX_NOISE (0.25), NO_WAIT (set: do not wait for a quiet machine), REPS (geograd
# repetitions, 5), SHARED_PEERS (default ../shared/bench/peers).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-/work/main/.venv-bench/bin/python}"
out="${OUT:-$build/graph-bench-results}"
threads="${THREADS:-2}" reps="${REPS:-5}"
guard=(--tries "${TRIES:-4}" --max-noise "${MAX_NOISE:-0.25}")
[ -n "${NO_WAIT:-}" ] && guard+=(--no-wait)
peer="$root/bench/peer"
shared_peers="${SHARED_PEERS:-$root/../shared/bench/peers}"

rm -rf "$out"
mkdir -p "$out"
export PYTHONWARNINGS=ignore GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" \
  MKL_NUM_THREADS="$threads" OPENBLAS_NUM_THREADS="$threads"
record="$out/records.jsonl"
cmake --build "$build" --target gcn_bench >&2
# The shared peer's graph, vertex for vertex.
"$python" - "$out/icosphere5.obj" <<'PY'
import sys
import trimesh
m = trimesh.creation.icosphere(subdivisions=5)
with open(sys.argv[1], "w") as f:
    f.writelines("v %.9g %.9g %.9g\n" % tuple(v) for v in m.vertices)
    f.writelines("f %d %d %d\n" % tuple(t + 1) for t in m.faces)
PY
geograd_run() {  # MESH_TAG [MESH_FILE]
  GCN_BENCH_MESH="${2:-}" python3 "$peer/guarded.py" --record "$record" --tag side=geograd --tag mesh="$1" \
    --gbench-out "$out/gcn_bench_$1.json" "${guard[@]}" -- \
    "$build/bench/gcn_bench" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/gcn_bench_$1.json" --benchmark_out_format=json
}
geograd_run rocker-arm
geograd_run icosphere5 "$out/icosphere5.obj"
for impl in pyg torch_csr; do
  python3 "$peer/guarded.py" --record "$record" --tag side=peer --tag mesh=rocker-arm --tag impl="$impl" "${guard[@]}" -- \
    "$python" "$peer/bench_gcn_mesh.py" --impl "$impl" --threads "$threads"
  python3 "$peer/guarded.py" --record "$record" --tag side=peer --tag mesh=icosphere5 --tag impl="$impl" "${guard[@]}" -- \
    "$python" "$peer/torch_compat.py" "$shared_peers/bench_gcn.py" --impl "$impl" --threads "$threads"
done
{
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
    "$(nproc) CPUs, $threads threads, load $(cut -d' ' -f1-3 /proc/loadavg);" \
    "PyTorch $("$python" -c 'import torch; print(torch.__version__)')"
  echo
  python3 "$peer/graph_table.py" "$record"
} | tee "$out/table.md"
