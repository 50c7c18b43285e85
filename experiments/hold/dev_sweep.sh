#!/usr/bin/env bash
# Hold rate of one configuration on the YCB development objects (articulated rapier hold test,
# `dexgrasp eval`), the sweep behind the squeeze's normal force (experiments/README.md).
#   experiments/hold/dev_sweep.sh BIN OUT CONFIG_JSON [NUM] [SEED]
# e.g. experiments/hold/dev_sweep.sh target/release/dexgrasp runs/sweep/nf5 '{"stages":{"normal_force":5}}' 16 3
# Prints: held / grasps, the failures that turned more than 15°, and held / grasps per object.
set -euo pipefail
bin=$(realpath "$1"); out=$2; cfg=$3; num=${4:-16}; seed=${5:-3}
here=$(cd "$(dirname "$0")" && pwd)
set_file=$here/../sets/ycb_dev.txt
mkdir -p "$out"
echo "$cfg" > "$out/config.json"
while read -r path part; do
  [[ -z "$path" || "$path" == \#* ]] && continue
  obj=$(realpath "$(dirname "$set_file")/$path")
  name=$(basename "${obj%.*}")
  args=(grasp "$obj" --num "$num" --seed "$seed" --config "$out/config.json" --out "$out/$name.json")
  [[ -n "${part:-}" ]] && args+=(--part "$part")
  "$bin" "${args[@]}" > "$out/$name.log" 2>&1
  "$bin" eval "$out/$name.json" --object "$obj" > /dev/null
done < "$set_file"
python3 - "$out" <<'P'
import glob, json, os, sys
out = sys.argv[1]
total = held = turned = 0
per = []
for f in sorted(glob.glob(os.path.join(out, "*.eval.json"))):
    grasps = json.load(open(f))["grasps"]
    h = sum(g["eval"]["hold"]["held"] for g in grasps)
    turned += sum(1 for g in grasps if not g["eval"]["hold"]["held"] and g["eval"]["hold"]["max_rotation_deg"] >= 15)
    held += h
    total += len(grasps)
    per.append(f"{os.path.basename(f).split('.')[0]} {h}/{len(grasps)}")
print(f"held {held}/{total} = {100 * held / max(total, 1):.1f} %, failures that turned >= 15 deg: {turned}")
print("; ".join(per))
P
