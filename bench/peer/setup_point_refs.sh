#!/usr/bin/env bash
# Exports the point-model reference implementations at pinned commits into DEST
# (default: a folder the caller names; nothing of them is committed here) and
# prints the environment train_points_ref.py and the peer benchmarks read.
#   eval "$(DGCNN_GIT=... POINTNET_GIT=... POINTNET2_GIT=... bash bench/peer/setup_point_refs.sh DEST)"
# Each *_GIT is a bare git dir (a clone or mirror) of:
#   DGCNN_GIT      WangYueFt/dgcnn                   f765b469a67730658ba554e97dc11723a7bab628
#   POINTNET_GIT   fxia22/pointnet.pytorch           bafbf401e0af19be3262e448c59313fd2be0e421
#   POINTNET2_GIT  yanx27/Pointnet_Pointnet2_pytorch eb64fe0b4c24055559cea26299cb485dcb43d8dd
# The first two match ../../../shared/bench/peers/setup_refs.sh; that script also
# needs the MeshCNN and DiffusionNet clones, which point models do not.
set -euo pipefail
dest=${1:?usage: setup_point_refs.sh DEST}
mkdir -p "$dest"
dest=$(cd "$dest" && pwd)

export_repo() {  # gitdir-variable commit subfolder paths...
  local var=$1 commit=$2 sub=$3
  shift 3
  local gd=${!var:-}
  [ -n "$gd" ] && [ -d "$gd" ] || { echo "setup_point_refs: set $var to a bare git dir" >&2; exit 1; }
  git --git-dir="$gd" cat-file -e "$commit^{commit}" 2>/dev/null ||
    { echo "setup_point_refs: $var ($gd) lacks commit $commit" >&2; exit 1; }
  rm -rf "${dest:?}/$sub"
  mkdir -p "$dest/$sub"
  # (a mirror may lack the repos' large weight files; git archive then warns
  # "invalid object" about them, harmlessly: only the paths below are read)
  git --git-dir="$gd" archive "$commit" "$@" | tar -x -C "$dest/$sub"
  echo "$commit" > "$dest/$sub/COMMIT"  # train_points_ref.py records it
}

export_repo DGCNN_GIT f765b469a67730658ba554e97dc11723a7bab628 dgcnn \
  pytorch/model.py pytorch/util.py pytorch/data.py pytorch/main.py
export_repo POINTNET_GIT bafbf401e0af19be3262e448c59313fd2be0e421 pointnet \
  pointnet/__init__.py pointnet/model.py utils/train_classification.py
export_repo POINTNET2_GIT eb64fe0b4c24055559cea26299cb485dcb43d8dd pointnet2 \
  models/pointnet2_utils.py models/pointnet2_cls_ssg.py models/pointnet2_cls_msg.py \
  models/pointnet2_part_seg_ssg.py provider.py train_classification.py

cat <<OUT
export DGCNN_SRC=$dest/dgcnn/pytorch
export POINTNET_SRC=$dest/pointnet
export POINTNET2_SRC=$dest/pointnet2
OUT
