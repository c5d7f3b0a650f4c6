#!/usr/bin/env bash
# End-to-end remeshing time, stage by stage: `geograd reconstruct --json` on a mesh of
# 20k faces (rocker-arm, 20,088 faces, from ../shared/data) with --method dsr and with
# --method isotropic (CGAL, the baseline), at each budget, in one run. Prints the CPU,
# the load before the run (other jobs slow it), and one markdown row per run.
#   bash bench/run_remesh_bench.sh [MESH...]
# Environment: BUILD_DIR (default build/), THREADS (default 2), BUDGETS (default
# "2000 10000"), EXTRA (more reconstruct flags for dsr, e.g. "--adaptive").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
threads="${THREADS:-2}"
export GEOGRAD_NUM_THREADS="$threads" OMP_NUM_THREADS="$threads"
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=("$root/../shared/data/common-3d-test-models/data/rocker-arm.obj")
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
lscpu | grep 'Model name'
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), threads $threads"
echo "| mesh | faces in | budget | method | vertices | faces | stages (s) | total (s) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
for mesh in "${meshes[@]}"; do
  for budget in ${BUDGETS:-2000 10000}; do
    for method in isotropic dsr; do
      flags=(--method "$method" --vertices "$budget")
      [ "$method" = dsr ] && flags+=(${EXTRA:-})
      "$build/apps/geograd" --quiet reconstruct "$mesh" --out "$out/out.ply" "${flags[@]}" --json >"$out/run.json"
      python3 - "$mesh" "$budget" "$method" "$out/run.json" <<'PY'
import json, os, sys
mesh, budget, method, path = sys.argv[1:]
r = json.load(open(path))
stages = ", ".join(f"{k} {v:.2f}" for k, v in r["seconds"].items() if k != "total")
print(f"| {os.path.basename(mesh)} | {r['input_faces']} | {budget} | {method} | {r['vertices']} | {r['faces']} | {stages} | "
      f"{r['seconds']['total']:.1f} |")
PY
    done
  done
done
