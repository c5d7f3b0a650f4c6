#!/usr/bin/env bash
# DiffusionNet's per-mesh precompute, training step and inference, geograd against the
# reference, on the same 5k-vertex mesh in one run: bench/spectral_bench
# (spectral::compute_operators, k = 128; the human_seg network's step and forward) and
# ../shared/bench/peers/bench_diffusionnet.py --mode precompute|train|infer.
#   bash bench/run_spectral_bench.sh
# Environment: BUILD_DIR (default build/), PYTHON (default .venv-bench/bin/python beside the
# repository's root), THREADS (default 2), PEERS (default ../shared/bench/peers), and for the
# reference DIFFNET_SRC (nmwsharp/diffusion-net/src at b1019b0) and PEER_EXTRA (a site dir
# with robust_laplacian, potpourri3d, scikit-learn: see the peers' README); without
# DIFFNET_SRC only geograd runs.
set -euo pipefail
threads="${THREADS:-2}"
export GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads" MKL_NUM_THREADS="$threads"
lscpu | grep 'Model name'
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
python="${PYTHON:-$root/.venv-bench/bin/python}"
peers="${PEERS:-$root/../shared/bench/peers}"
mesh="$(mktemp -d)/diffusionnet_5k.obj"
"$python" "$root/bench/peer/export_diffusionnet_mesh.py" "$peers" "$mesh"
GEOGRAD_SPECTRAL_MESH="$mesh" "$build/bench/spectral_bench" --benchmark_format=console 2>&1 | grep BM_
if [ -n "${DIFFNET_SRC:-}" ]; then
  for mode in precompute train infer; do
    PYTHONPATH="${PEER_EXTRA:-}" "$python" "$peers/bench_diffusionnet.py" --mode "$mode" --threads "$threads" --reps "${REPS:-5}"
  done
fi
rm -rf "$(dirname "$mesh")"
