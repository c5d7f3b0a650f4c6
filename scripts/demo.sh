#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the `geograd`
# command line, then runs the demo job below on data shipped in data/ (falling
# back to ../shared/data when data/ has no mesh yet).
#   bash scripts/demo.sh
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"

bash "$root/scripts/setup-debian.sh"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)" --target geograd
geograd="$build/apps/geograd"

# The first mesh file under the given folders, in sorted order.
first_mesh() {
  find "$@" -type f \( -name '*.obj' -o -name '*.off' -o -name '*.ply' -o -name '*.stl' \) 2>/dev/null | sort | head -n 1
}

# --- the demo job ---------------------------------------------------------
demo_job() {
  local mesh
  mesh="$(first_mesh "$root/data")"
  [ -n "$mesh" ] || mesh="$(first_mesh "$root/../shared/data/shrec_16")"
  [ -n "$mesh" ] || { echo "demo: no mesh found in data/ or ../shared/data/shrec_16" >&2; exit 1; }
  "$geograd" --version
  echo "== geograd info $mesh"
  "$geograd" info "$mesh"
}

demo_job
