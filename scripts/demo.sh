#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the `geograd`
# command line, then runs the demo job below on data shipped in data/.
#   bash scripts/demo.sh           (DEMO_EPOCHS=N to train longer or shorter)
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
}

demo_job
