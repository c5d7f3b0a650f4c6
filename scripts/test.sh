#!/usr/bin/env bash
# Builds geograd and runs the whole test suite.
#   bash scripts/test.sh              Release build in build/ (or $BUILD_DIR)
#   bash scripts/test.sh --sanitize   ASan + UBSan build in build-asan/ (or $BUILD_DIR)
# Uses ccache when installed (see CMakeLists.txt). Exits non-zero if anything
# fails; the last line is ctest's count of passed and failed tests.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
config=(-DCMAKE_BUILD_TYPE=Release)
case "${1:-}" in
  "") ;;
  --sanitize)
    build="${BUILD_DIR:-$root/build-asan}"
    # -O1 -g and no -DNDEBUG: readable stack traces, GEOGRAD_ASSERT checked, tests still quick.
    config=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DGEOGRAD_SANITIZE=ON)
    export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:check_initialization_order=1:allocator_may_return_null=1}"
    export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
    ;;
  *) echo "usage: bash scripts/test.sh [--sanitize]" >&2; exit 2 ;;
esac

bash "$root/scripts/setup-debian.sh"
cmake -S "$root" -B "$build" -G Ninja "${config[@]}"
cmake --build "$build" -j"$(nproc)"
cd "$build"
set +e
ctest --output-on-failure -j2 2>&1 | tee ctest.log
rc=${PIPESTATUS[0]}
set -e
# ctest prints the count before its list of failures; repeat it as the last line.
grep -E '^[0-9]+% tests passed' ctest.log | tail -n 1 || { echo "test.sh: ctest printed no summary" >&2; exit 1; }
exit "$rc"
