#!/usr/bin/env bash
# The recipe of the bundled proposer checkpoints (models/*.safetensors): a dataset of holding
# grasps on the development objects (experiments/sets/dataset_dev.txt), then each model.
#
#   experiments/train/recipe.sh BIN OUT [PER_OBJECT] [VARIANTS] [EPOCHS] [DIFFUSION_EPOCHS] [VIEW_SHARE]
#
# VIEW_SHARE (default 0, as the bundled checkpoints were trained): the share of samples that
# see a unit's one-view cloud instead of the complete one (TrainParams::view_share).
# BIN: the dexgrasp binary; OUT: a work folder (dataset in OUT/data, checkpoints, logs and
# loss curves in OUT/). Resumable: a killed run restarted with the same arguments keeps the
# dataset units already written. Wall times go to OUT/times.txt.
set -euo pipefail
bin="$1"; out="$2"; per="${3:-16}"; var="${4:-8}"; epochs="${5:-150}"; depochs="${6:-$epochs}"
share="${7:-0}"
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$out"
t0=$(date +%s)
"$bin" dataset generate --set "$here/../sets/dataset_dev.txt" --per-object "$per" --variants "$var" \
  --seed 1 --out "$out/data"
t1=$(date +%s)
echo "dataset generate (per-object $per, variants $var): $((t1 - t0)) s" | tee -a "$out/times.txt"
for m in cvae diffusion; do
  n=$epochs; [ "$m" = diffusion ] && n=$depochs
  s=$(date +%s)
  echo "{\"view_share\": $share}" > "$out/train.json"
  "$bin" train --data "$out/data" --model "$m" --epochs "$n" --seed 1 --config "$out/train.json" \
    --out "$out/$m.safetensors"
  e=$(date +%s)
  echo "train $m ($n epochs): $((e - s)) s" | tee -a "$out/times.txt"
done
