#!/usr/bin/env bash
# Installs the Debian bookworm packages geograd needs to build, test and benchmark.
# Idempotent: asks dpkg first and only calls apt-get for what is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libflann-dev liblz4-dev liblzf-dev
  libspectra-dev                    # the sparse eigensolver (header-only)
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
  libjemalloc2 python3 xz-utils
  strace                            # the kill-at-every-write resume test
  libusb-1.0-0                      # open3d-cpu's wheel links it (the reconstruction peers, bench/peer/)
  clang-14 libfuzzer-14-dev lld-14  # the fuzz/ harnesses (scripts/fuzz.sh)
  libclang-rt-14-dev                # their sanitizer and fuzzer runtimes (only recommended by clang-14)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
