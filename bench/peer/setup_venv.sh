#!/usr/bin/env bash
# A Python venv with the peer benchmarks' packages (PyTorch from PyPI, NumPy, SciPy, trimesh,
# safetensors, PyTorch Geometric for the point-model peers, and open3d-cpu for the point-cloud
# reconstruction peers), at .venv-bench beside the
# repo's root unless a path is given; idempotent. Prints the venv's python.
# torch_geometric is pure Python; its compiled helpers (torch-cluster, pyg-lib, torch-scatter)
# have no wheels for this torch build and are not needed: the peers build kNN graphs densely.
set -euo pipefail
venv=${1:-$(cd "$(dirname "$0")/../.." && pwd)/.venv-bench}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import torch, numpy, scipy, trimesh, safetensors" 2>/dev/null ||
  "$venv/bin/pip" install -q torch numpy scipy trimesh safetensors
"$venv/bin/python" -c "import torch_geometric" 2>/dev/null || "$venv/bin/pip" install -q torch_geometric
"$venv/bin/python" -c "import open3d" 2>/dev/null || "$venv/bin/pip" install -q open3d-cpu
echo "$venv/bin/python"
