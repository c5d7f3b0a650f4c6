#!/usr/bin/env bash
# Learned surfaces (reconstruct --method sdf | occupancy) against CGAL Poisson on
# clouds sampled from meshes, in one run: per mesh, 20000 points drawn uniformly by
# area (Open3D's sample_points_uniformly, seed 0), written without normals (every
# method estimates them the same way), each method timed by its own --json and
# compared with the true mesh by `geograd compare` (Chamfer, F-score at 1% of the
# diagonal, normal consistency). Prints one markdown row per mesh and method.
#   bash bench/run_neural_surface_bench.sh [MESH...]   (default: bunny and fertility)
# Environment: BUILD_DIR (default build/), PYTHON (with open3d; default the peer venv
# /work/venv-peer/bin/python), OUT (scratch folder, default /tmp/neural_surface_bench),
# LEARNED_FLAGS (for sdf and occupancy, default "--width 128 --batch 4096 --steps 1000
# --resolution 128"), THREADS (default 2).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}" python="${PYTHON:-/work/venv-peer/bin/python}" out="${OUT:-/tmp/neural_surface_bench}"
learned="${LEARNED_FLAGS:---width 128 --batch 4096 --steps 1000 --resolution 128}"
export GEOGRAD_NUM_THREADS="${THREADS:-2}" OMP_NUM_THREADS="${THREADS:-2}"
data="$root/../shared/data/libigl-tutorial-data"
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=("$data/bunny.off" "$data/fertility.off")
mkdir -p "$out"
lscpu | grep 'Model name'
uptime
"$python" - "$out" "${meshes[@]}" <<'PY'
import os, sys
import open3d as o3d
o3d.utility.random.seed(0)
for path in sys.argv[2:]:
    name = os.path.splitext(os.path.basename(path))[0]
    pts = o3d.io.read_triangle_mesh(path).sample_points_uniformly(number_of_points=20000).points
    o3d.io.write_point_cloud(os.path.join(sys.argv[1], name + "_20k.ply"), o3d.geometry.PointCloud(pts), write_ascii=False)
PY
echo "| mesh | method | faces | seconds | Chamfer L1 | Chamfer L2 | F-score | normal consistency | manifold | boundary loops |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for mesh in "${meshes[@]}"; do
  name="$(basename "${mesh%.*}")"
  for method in poisson sdf occupancy; do
    flags=""
    [ "$method" = poisson ] || flags="$learned"
    result="$out/${name}_$method"
    # shellcheck disable=SC2086
    "$build/apps/geograd" --quiet reconstruct "$out/${name}_20k.ply" --out "$result.ply" --method "$method" $flags \
      --json > "$result.json"
    "$build/apps/geograd" compare "$mesh" "$result.ply" --json > "$result.compare.json"
    python3 - "$name" "$method" "$result.json" "$result.compare.json" <<'PY'
import json, sys
r, c = json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
print("| %s | %s | %d | %.1f | %.5f | %.3g | %.4f | %.4f | %s | %d |" % (
    sys.argv[1], sys.argv[2], r["faces"], r["seconds"]["total"], c["chamfer_l1"], c["chamfer_l2"], c["fscore"],
    c["normal_consistency"], r["manifold"], r["boundary_loops"]))
PY
  done
done
uptime
