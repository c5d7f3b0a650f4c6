#!/usr/bin/env bash
# The long accuracy runs behind docs/results.md, each with its reference recipe,
# resumable across sessions (a run continued later gives the same result as one
# uninterrupted run):
#   bash scripts/accuracy_runs.sh JOB...      run (or continue) the jobs one after another
#   PARALLEL=2 bash scripts/accuracy_runs.sh JOB...   ... two at a time (one core each)
#   bash scripts/accuracy_runs.sh list        the job names
#   python3 scripts/accuracy_table.py RUNS    best / final epoch of every job so far
# geograd jobs write RUNS/JOB.{safetensors,last.safetensors,metrics.jsonl,curves.svg}
# and continue from RUNS/JOB.last.safetensors; the PyTorch reference jobs
# (ref-*, bench/peer/train_points_ref.py on the exact points geograd samples) write
# RUNS/JOB.jsonl and continue from RUNS/JOB.pt. A finished job is skipped.
# Environment: DATA (default ../shared/data), RUNS (default runs/), GEOGRAD
# (default build/apps/geograd, e.g. from scripts/demo.sh), THREADS (default 1 per
# job), NICE (niceness of the geograd jobs, default 19), PARALLEL (jobs at a time,
# default 1), STOP_AFTER (end each job after this epoch of its schedule), PYTHON and
# DGCNN_SRC / POINTNET_SRC / POINTNET2_SRC for the reference jobs
# (bench/peer/setup_point_refs.sh).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="${DATA:-$root/../shared/data}"
runs="${RUNS:-$root/runs}"
geograd="${GEOGRAD:-$root/build/apps/geograd}"
python="${PYTHON:-/work/venv/bin/python}"
threads="${THREADS:-1}"
jemalloc=/usr/lib/x86_64-linux-gnu/libjemalloc.so.2

# JOB -> "geograd PRESET DATASET SEED [PRECISION [EPOCHS [DECAY [FLAG...]]]]" or "ref
# MODEL SAMPLE SEED EPOCHS" (SAMPLE: a `geograd sample` file made on first use, named
# after its dataset and task; PRECISION: geograd's --precision, fp32 when absent;
# EPOCHS: the schedule's length, the preset's when absent or "-"; a reference job
# states it, the same as its geograd twin's; DECAY: MeshCNN's --decay-epochs, the
# default when absent or "-"; FLAGs: more `geograd train` options). The -e60 pairs
# are DGCNN's recipe on a 60-epoch cosine schedule, both sides: the reference's 250
# epochs take ~12 h of one core (-s1 .. -s4: our side with seeds 1 to 4, which also
# sample other points, to show how much one run varies and pin down the mean;
# ref-...-e60-s1: the reference with seed 1 on the seed-0 points, its own run-to-run
# spread); the -e100 PointNet++ pair, the first 100 of the 200 epochs on both
# sides (its step decay does not depend on the length: the reference's 200 take
# ~4 h of one core). The MeshCNN segmentation jobs train 100 + 100
# epochs, a third of the reference's (and the presets') 100 + 500, except
# meshcnn-human-seg-e600-bf16: the full schedule in bf16 (~5 h of one core instead
# of ~10; its first 100 epochs, at the constant lr, follow the same schedule as
# meshcnn-human-seg's in fp32, which shows what bf16 changes). meshcnn-coseg-chairs-exact:
# chairs with exact features and vertex slides (in parity mode the reference's
# epsilon keeps every vertex of the unit-sized chairs from sliding);
# meshcnn-human-seg-exact-bf16: the same for the unit-sized humans, in bf16
# (-noslide: exact features alone, to tell what the features and the slides each do);
# meshcnn-coseg-vases-exact: vases with exact features and slides (the reference
# gives vases no augmentation); meshcnn-coseg-aliens-exact: exact features only
# (the aliens preset slides already); meshcnn-coseg-vases-s1, -aliens-s1:
# meshcnn-coseg-vases / -aliens with seed 1, for the spread between runs.
# pointnet2-seg-human-e100: PointNet++'s first 100 of its 251 step-decay epochs on
# human_seg (lr 3e-5 by then, at its 1e-5 floor from epoch 140; ~1.5 h of one core
# instead of 3.8). The -so3 segmentations train with rotations uniform over SO(3)
# (`--rotate so3`): human_seg's meshes share no orientation (a third of the test
# meshes lie along z, no training mesh does), which MeshCNN's features do not see
# but point networks do. -so3-normals: the same with each point's surface normal as
# three more input channels (`--normals`), as PointNet++'s part segmentation takes them.
# diffusionnet-*: the DiffusionNet presets (HKS input, 200 epochs, the reference's recipes).
# meshgraph-gcn-human-seg-e150: the GCN vertex segmenter (preset gcn-seg, SO(3)
# rotations) for 150 of its preset's 200 epochs (the step decay does not depend on
# the length; ~10 s per epoch on one core).
job_spec() {
  case "$1" in
    meshcnn-shrec16)        echo "geograd shrec_16 shrec_16 1" ;;
    meshcnn-shrec16-bf16)   echo "geograd shrec_16 shrec_16 1 bf16" ;;
    meshcnn-human-seg)      echo "geograd human_seg human_seg 0 fp32 200" ;;
    meshcnn-human-seg-e600-bf16) echo "geograd human_seg human_seg 0 bf16 600 500" ;;
    meshcnn-coseg-vases)    echo "geograd coseg_vases coseg_vases 0 fp32 200" ;;
    meshcnn-coseg-vases-exact) echo "geograd coseg_vases coseg_vases 0 fp32 200 - --features exact --slide-verts 0.2" ;;
    meshcnn-coseg-vases-s1) echo "geograd coseg_vases coseg_vases 1 fp32 200" ;;
    meshcnn-coseg-chairs)   echo "geograd coseg_chairs coseg_chairs 0 fp32 200" ;;
    meshcnn-coseg-chairs-exact) echo "geograd coseg_chairs coseg_chairs 0 fp32 200 - --features exact --slide-verts 0.2" ;;
    meshcnn-human-seg-exact-bf16) echo "geograd human_seg human_seg 0 bf16 200 - --features exact --slide-verts 0.2" ;;
    meshcnn-human-seg-exact-noslide-bf16) echo "geograd human_seg human_seg 0 bf16 200 - --features exact --slide-verts 0" ;;
    meshcnn-coseg-aliens)   echo "geograd coseg_aliens coseg_aliens 0 fp32 200" ;;
    meshcnn-coseg-aliens-exact) echo "geograd coseg_aliens coseg_aliens 0 fp32 200 - --features exact" ;;
    meshcnn-coseg-aliens-s1) echo "geograd coseg_aliens coseg_aliens 1 fp32 200" ;;
    pointnet-cls-shrec16)   echo "geograd pointnet-cls shrec_16 0" ;;
    dgcnn-cls-shrec16)      echo "geograd dgcnn-cls shrec_16 0" ;;
    dgcnn-cls-shrec16-e60)  echo "geograd dgcnn-cls shrec_16 0 fp32 60" ;;
    dgcnn-cls-shrec16-e60-s1) echo "geograd dgcnn-cls shrec_16 1 fp32 60" ;;
    dgcnn-cls-shrec16-e60-s2) echo "geograd dgcnn-cls shrec_16 2 fp32 60" ;;
    dgcnn-cls-shrec16-e60-s3) echo "geograd dgcnn-cls shrec_16 3 fp32 60" ;;
    dgcnn-cls-shrec16-e60-s4) echo "geograd dgcnn-cls shrec_16 4 fp32 60" ;;
    pointnet2-cls-shrec16)  echo "geograd pointnet2-ssg-cls shrec_16 0" ;;
    pointnet2-cls-shrec16-e100) echo "geograd pointnet2-ssg-cls shrec_16 0 fp32 100" ;;
    pointnet2-seg-human)    echo "geograd pointnet2-seg human_seg 0" ;;
    dgcnn-seg-human)        echo "geograd dgcnn-seg human_seg 0" ;;
    pointnet2-seg-human-e100) echo "geograd pointnet2-seg human_seg 0 fp32 100" ;;
    pointnet2-seg-human-so3-e100) echo "geograd pointnet2-seg human_seg 0 fp32 100 - --rotate so3" ;;
    dgcnn-seg-human-so3)    echo "geograd dgcnn-seg human_seg 0 fp32 - - --rotate so3" ;;
    pointnet2-seg-human-so3-normals-e100) echo "geograd pointnet2-seg human_seg 0 fp32 100 - --rotate so3 --normals" ;;
    diffusionnet-shrec16)   echo "geograd diffusionnet_shrec_16 shrec_16 0" ;;
    diffusionnet-human-seg) echo "geograd diffusionnet_human_seg human_seg 0" ;;
    meshgraph-gcn-human-seg-e150) echo "geograd gcn-seg human_seg 0 fp32 150" ;;
    ref-pointnet-cls-shrec16)  echo "ref pointnet_ft shrec_16-cls-1024 0 250" ;;
    ref-dgcnn-cls-shrec16)     echo "ref dgcnn shrec_16-cls-1024 0 250" ;;
    ref-dgcnn-cls-shrec16-e60) echo "ref dgcnn shrec_16-cls-1024 0 60" ;;
    ref-dgcnn-cls-shrec16-e60-s1) echo "ref dgcnn shrec_16-cls-1024 1 60" ;;
    ref-pointnet2-cls-shrec16) echo "ref pointnet2_ssg shrec_16-cls-1024 0 200" ;;
    ref-pointnet2-cls-shrec16-e100) echo "ref pointnet2_ssg shrec_16-cls-1024 0 100" ;;
    *) return 1 ;;
  esac
}
jobs_list="meshcnn-shrec16 meshcnn-shrec16-bf16 meshcnn-human-seg meshcnn-human-seg-e600-bf16 meshcnn-coseg-vases meshcnn-coseg-chairs meshcnn-coseg-chairs-exact meshcnn-human-seg-exact-bf16 meshcnn-human-seg-exact-noslide-bf16 meshcnn-coseg-vases-exact meshcnn-coseg-vases-s1 meshcnn-coseg-aliens meshcnn-coseg-aliens-exact meshcnn-coseg-aliens-s1
pointnet-cls-shrec16 dgcnn-cls-shrec16 dgcnn-cls-shrec16-e60 dgcnn-cls-shrec16-e60-s1 dgcnn-cls-shrec16-e60-s2 dgcnn-cls-shrec16-e60-s3 dgcnn-cls-shrec16-e60-s4 pointnet2-cls-shrec16 pointnet2-cls-shrec16-e100 pointnet2-seg-human dgcnn-seg-human pointnet2-seg-human-e100 pointnet2-seg-human-so3-e100 dgcnn-seg-human-so3 pointnet2-seg-human-so3-normals-e100
diffusionnet-shrec16 diffusionnet-human-seg
meshgraph-gcn-human-seg-e150
ref-pointnet-cls-shrec16 ref-dgcnn-cls-shrec16 ref-dgcnn-cls-shrec16-e60 ref-dgcnn-cls-shrec16-e60-s1 ref-pointnet2-cls-shrec16 ref-pointnet2-cls-shrec16-e100"

stop_args=()
[ -n "${STOP_AFTER:-}" ] && stop_args=(--stop-after "$STOP_AFTER")

run_geograd() {  # JOB PRESET DATASET SEED [PRECISION [EPOCHS [DECAY [FLAG...]]]]
  local out="$runs/$1.safetensors" resume=() precision=(--precision "${5:-fp32}") epochs=() flags=("${@:8}")
  [ -n "${6:-}" ] && [ "$6" != - ] && epochs=(--epochs "$6")
  [ -n "${7:-}" ] && [ "$7" != - ] && epochs+=(--decay-epochs "$7")
  [ -f "$runs/$1.last.safetensors" ] && resume=(--resume "$runs/$1.last.safetensors")
  local status=0
  nice -n "${NICE:-19}" "$geograd" --threads "$threads" "${precision[@]}" train --preset "$2" --data "$data/$3" --out "$out" --seed "$4" "${epochs[@]}" \
    "${flags[@]}" "${resume[@]}" "${stop_args[@]}" 2>> "$runs/$1.log" || status=$?
  if [ "$status" -ne 0 ] && tail -n 1 "$runs/$1.log" | grep -q "nothing to train"; then
    echo "$1: finished earlier" >&2
  elif [ "$status" -ne 0 ]; then
    echo "$1: failed, see $runs/$1.log" >&2
    return "$status"
  fi
}

run_ref() {  # JOB MODEL SAMPLE SEED EPOCHS
  local sample="$runs/$3.safetensors" dataset="${3%%-*}" rest="${3#*-}"
  local task="${rest%%-*}" points="${rest#*-}"
  if grep -q '"summary": true' "$runs/$1.jsonl" 2>/dev/null; then
    echo "$1: finished earlier" >&2
    return 0
  fi
  [ -f "$sample" ] || "$geograd" sample --data "$data/$dataset" --task "$task" --points "$points" --seed "$4" \
    --out "$sample" >&2
  # jemalloc keeping its pages is the usual PyTorch-on-CPU tuning; it changes
  # the speed, not the numbers.
  local preload=()
  [ -f "$jemalloc" ] && preload=(env LD_PRELOAD="$jemalloc" MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1)
  nice -n 19 "${preload[@]}" "$python" "$root/bench/peer/train_points_ref.py" --model "$2" --data "$sample" --threads "$threads" \
    --seed "$4" --epochs "$5" --checkpoint "$runs/$1.pt" "${stop_args[@]}" >> "$runs/$1.jsonl" 2>> "$runs/$1.log"
}

# All of the work is in main, read whole before it starts: bash reads a script
# from its file as it goes, so a long run would otherwise pick up edits made to
# this file while it runs.
main() {
  [ $# -gt 0 ] || { echo "usage: bash scripts/accuracy_runs.sh JOB... | list" >&2; exit 2; }
  if [ "$1" = list ]; then
    echo "$jobs_list" | tr ' ' '\n'
    exit 0
  fi
  for job in "$@"; do
    job_spec "$job" > /dev/null || { echo "accuracy_runs: no job '$job' (see: list)" >&2; exit 2; }
  done
  [ -x "$geograd" ] || { echo "accuracy_runs: no $geograd (bash scripts/demo.sh builds it; or set GEOGRAD)" >&2; exit 1; }
  mkdir -p "$runs"
  if [ "${PARALLEL:-1}" -gt 1 ] && [ $# -gt 1 ]; then
    # Each job in a child run of this script, at most PARALLEL at once.
    printf '%s\n' "$@" | PARALLEL=1 xargs -P "$PARALLEL" -n 1 bash "${BASH_SOURCE[0]}"
    exit $?
  fi
  for job in "$@"; do
    read -r kind a b seed e5 e6 e7 extra <<< "$(job_spec "$job")"
    read -r -a flags <<< "${extra:-}"
    echo "$job: $(date -u '+%Y-%m-%d %H:%M UTC') $kind $a on $b, seed $seed ${e5:-} ${e6:-} ${e7:-} ${extra:-}" | tee -a "$runs/$job.log" >&2
    if [ "$kind" = geograd ]; then
      run_geograd "$job" "$a" "$b" "$seed" "${e5:-}" "${e6:-}" "${e7:-}" "${flags[@]}"
    else
      run_ref "$job" "$a" "$b" "$seed" "$e5"
    fi
  done
}

main "$@"; exit $?
