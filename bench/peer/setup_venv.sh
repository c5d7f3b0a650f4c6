#!/usr/bin/env bash
# A Python venv with the peer benchmarks' packages (PyTorch from PyPI, NumPy, SciPy, trimesh,
# safetensors), at .venv-bench beside the repo's root; idempotent.
set -euo pipefail
venv=${1:-$(cd "$(dirname "$0")/../.." && pwd)/.venv-bench}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import torch, numpy, scipy, trimesh, safetensors" 2>/dev/null ||
  "$venv/bin/pip" install -q torch numpy scipy trimesh safetensors
echo "$venv/bin/python"
