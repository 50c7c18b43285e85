#!/usr/bin/env bash
# Does training on one-view clouds help a learned proposer on one-view clouds? Two models of
# one kind on the same dataset (recipe.sh's, whose units carry a one-view cloud beside the
# complete one): `view_share` 0 (complete clouds only, as the bundled checkpoints were
# trained) and the default 0.5; then each one's raw proposals (no refinement) on the held-out
# one-view YCB clouds and on the held-out YCB meshes, and its refined proposals (the last
# REFINE annealing iterations, default 80; 0 skips them) on the one-view clouds, one `bench`
# run each, seed 1; with MESHES=1 also the refined proposals on the held-out meshes.
# MODEL=cvae (default) or diffusion; EXTRA: more training settings, JSON members (e.g.
# '"beta_kl": 0.3'), which also name the run.
#   experiments/train/views.sh BIN DATA OUT [EPOCHS=100] [NUM=32]
set -euo pipefail
bin="$1"; data="$2"; out="$3"; epochs="${4:-100}"; num="${5:-32}"
model="${MODEL:-cvae}"; refine="${REFINE:-80}"; extra="${EXTRA:-}"; meshes="${MESHES:-0}"
here="$(cd "$(dirname "$0")" && pwd)"
tag=$model; [ -n "$extra" ] && tag=${model}_$(echo "$extra" | tr -cd 'a-z0-9.')
mkdir -p "$out/$tag"
for share in 0 0.5; do
  ckpt="$out/$tag/share$share.safetensors"
  if [ ! -f "$ckpt" ]; then
    echo "{\"view_share\": $share${extra:+, $extra}}" > "$out/$tag/share$share.json"
    s=$(date +%s)
    "$bin" train --data "$data" --model "$model" --epochs "$epochs" --seed 1 \
      --config "$out/$tag/share$share.json" --out "$ckpt" > /dev/null
    echo "train $tag share $share ($epochs epochs): $(( $(date +%s) - s )) s" | tee -a "$out/times.txt"
  fi
done
bench() { # set, share, refine steps, folder
  local s; s=$(date +%s)
  "$bin" bench --set "$here/../sets/$1.txt" --num "$num" --seed 1 --out "$out/$tag/$4/share$2" \
    --proposer "$out/$tag/share$2.safetensors" --refine-steps "$3" > /dev/null
  echo "bench $tag $4 share $2: $(( $(date +%s) - s )) s" | tee -a "$out/times.txt"
}
for set in ycb_partial_test ycb_test; do
  for share in 0 0.5; do bench "$set" "$share" 0 "$set"; done
  echo "## $tag, $set, raw"
  python3 "$here/table.py" "$out/$tag/$set"
done
if [ "$refine" != 0 ]; then
  for share in 0 0.5; do bench ycb_partial_test "$share" "$refine" ycb_partial_test_refine; done
  echo "## $tag, ycb_partial_test, refined ($refine iterations)"
  python3 "$here/table.py" "$out/$tag/ycb_partial_test_refine"
fi
if [ "$refine" != 0 ] && [ "$meshes" = 1 ]; then
  for share in 0.5 0; do bench ycb_test "$share" "$refine" ycb_test_refine; done
  echo "## $tag, ycb_test, refined ($refine iterations)"
  python3 "$here/table.py" "$out/$tag/ycb_test_refine"
fi
