#!/usr/bin/env bash
# The settle check on the YCB development objects, in MuJoCo (the figures behind
# validity.max_settle_mm / max_settle_deg / max_load_residual_settled, experiments/README.md).
#   experiments/hold/settle_dev.sh BIN OUT [NUM] [SEED]
# e.g. cargo build --release --example settle_split
#      experiments/hold/settle_dev.sh target/release/dexgrasp runs/settle_dev 16 3
# OUT/off: grasps made without the settle check, each then settled by examples/settle_split.rs
# (BIN's folder/examples/settle_split) and held in MuJoCo: the split by settle thresholds.
# OUT/on: the defaults (with it), held in MuJoCo, split by what the synthesis predicted.
# OUT/strict: the same with the load check at its cloud threshold (max_load_residual_settled 0.07).
set -euo pipefail
bin=$(realpath "$1"); out=$2; num=${3:-16}; seed=${4:-3}
here=$(cd "$(dirname "$0")" && pwd)
split=$(dirname "$bin")/examples/settle_split
set_file=$here/../sets/ycb_dev.txt
mkdir -p "$out/off/settle" "$out/on" "$out/strict"
echo '{"validity": {"settle_check": false}}' > "$out/off.json"
"$here/../mujoco/run_set.sh" "$bin" "$set_file" "$out/off" "$num" "$seed" --config "$(realpath "$out/off.json")"
for f in "$out"/off/0*.json; do
  n=$(basename "$f" .json)
  src=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['object']['source'])" "$f")
  "$split" "$f" "$src" > "$out/off/settle/$n.txt"
done
"$here/../mujoco/run_set.sh" "$bin" "$set_file" "$out/on" "$num" "$seed"
echo '{"validity": {"max_load_residual_settled": 0.07}}' > "$out/strict.json"
"$here/../mujoco/run_set.sh" "$bin" "$set_file" "$out/strict" "$num" "$seed" --config "$(realpath "$out/strict.json")"
echo "== without the settle check"
python3 "$here/settle_split.py" "$out/off" "$out/off/settle"
echo "== with it (defaults)"
python3 "$here/settle_split.py" "$out/on"
echo "== with it, load check at 0.07"
python3 "$here/settle_split.py" "$out/strict"
