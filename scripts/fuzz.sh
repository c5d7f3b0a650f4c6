#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang in build-fuzz/ (or
# $FUZZ_BUILD_DIR) and runs them on their seed corpus.
#   bash scripts/fuzz.sh TARGET SECONDS [libFuzzer flags]   one harness
#   bash scripts/fuzz.sh all SECONDS [libFuzzer flags]      each in turn, SECONDS each
# TARGET: obj off ply stl xyz pcd labels safetensors checkpoint. E.g. 10^6 executions:
#   bash scripts/fuzz.sh ply 3600 -runs=1000000
# Seeds are read from fuzz/corpus/TARGET and never written; inputs that find new
# code go to build-fuzz/corpus/TARGET (kept for the next run), and a crashing,
# leaking, hanging or too-greedy input to build-fuzz/findings/TARGET-*.
# Exits non-zero on the first finding.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
targets=(obj off ply stl xyz pcd labels safetensors checkpoint)
usage() { echo "usage: bash scripts/fuzz.sh {all|${targets[*]// /|}} SECONDS [libFuzzer flags]" >&2; exit 2; }
[ $# -ge 2 ] || usage
what="$1" seconds="$2"
shift 2
[[ "$seconds" =~ ^[0-9]+$ ]] || usage
if [ "$what" = all ]; then
  run=("${targets[@]}")
elif [[ " ${targets[*]} " == *" $what "* ]]; then
  run=("$what")
else
  usage
fi

cmake -S "$root" -B "$build" -G Ninja -DGEOGRAD_FUZZ=ON -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_COMPILER="${FUZZ_CXX:-clang++-14}" >/dev/null
nice ninja -C "$build" -j"$(nproc)" "${run[@]/#/fuzz_}"

mkdir -p "$build/findings"
for t in "${run[@]}"; do
  mkdir -p "$build/corpus/$t"
  echo "fuzz.sh: $t for ${seconds}s" >&2
  # An input running over 10 s is a hang. Inputs stay small (the seeds are <= 16 KB),
  # so a single allocation over 64 MB means a header count drove it.
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -malloc_limit_mb=64 -print_final_stats=1 \
    -artifact_prefix="$build/findings/$t-" "$@" "$build/corpus/$t" "$root/fuzz/corpus/$t"
done
