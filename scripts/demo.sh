#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the `geograd`
# command line, then runs the demo job below on data shipped in data/.
#   bash scripts/demo.sh           (DEMO_EPOCHS=N / DEMO_POINT_EPOCHS=N: MeshCNN / PointNet epochs)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"

bash "$root/scripts/setup-debian.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target geograd
geograd="$build/apps/geograd"

# --- the demo job ---------------------------------------------------------
# MeshCNN classification on data/shrec_16_mini (6 SHREC classes, 96 training and
# 24 test meshes): train, measure test accuracy, classify one mesh of each class.
# Then the same meshes as point clouds (1024 points sampled per mesh) with PointNet,
# and a segmentation of a human body with the shipped MeshCNN model (coloured PLY).
demo_job() {
  local data="$root/data/shrec_16_mini" model="$build/demo/shrec_16_mini.safetensors"
  mkdir -p "$(dirname "$model")"
  "$geograd" train --preset shrec_16 --data "$data" --out "$model" --epochs "${DEMO_EPOCHS:-15}"
  "$geograd" eval --model "$model" --data "$data"
  local meshes=()
  for class_dir in "$data"/*/; do
    meshes+=("$(find "${class_dir%/}/test" -name '*.obj' | sort | head -n 1)")
  done
  "$geograd" classify --model "$model" "${meshes[@]}"

  local points_model="$build/demo/pointnet_mini.safetensors"
  "$geograd" train --preset pointnet-cls --data "$data" --out "$points_model" --epochs "${DEMO_POINT_EPOCHS:-20}"
  "$geograd" eval --model "$points_model" --data "$data"
  "$geograd" classify --model "$points_model" "${meshes[@]}"

  local body="$root/data/human_seg_mini/test/shrec__12.obj"
  "$geograd" segment --model "$root/data/models/human_seg.safetensors" "$body" --out "$build/demo/body_parts.ply"
}

demo_job
