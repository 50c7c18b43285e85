#!/usr/bin/env bash
# Thin-walled development proxies (never test objects): an open cup and a shallow dish with
# 1.2 mm walls, as thin as the YCB mug's and bowl's, made by trimesh (revolved profile,
# deterministic); then `grasp` and the articulated hold test (`eval`) on each.
#   experiments/hold/thin_walls.sh BIN OUT [NUM] [SEED] [CONFIG_JSON]
# Prints per object: candidates tried / valid, penetration rejections, delivered, held.
set -euo pipefail
bin=$(realpath "$1"); out=$2; num=${3:-16}; seed=${4:-3}; cfg=${5:-'{}'}
mkdir -p "$out"
echo "$cfg" > "$out/config.json"
python3 - "$out" <<'P'
import sys, numpy as np, trimesh
out = sys.argv[1]
def cup(r, h, wall, floor):
    prof = np.array([(0, 0), (r, 0), (r, h), (r - wall, h), (r - wall, floor), (0, floor)])
    m = trimesh.creation.revolve(prof, sections=96)
    m.fix_normals()
    assert m.is_watertight and m.volume > 0
    return m
cup(0.04, 0.09, 0.0012, 0.002).export(f"{out}/thin_cup.stl")
cup(0.075, 0.05, 0.0012, 0.002).export(f"{out}/thin_dish.stl")
P
for name in thin_cup thin_dish; do
  "$bin" grasp "$out/$name.stl" --num "$num" --seed "$seed" --config "$out/config.json" --out "$out/$name.json" > "$out/$name.log" 2>&1
  "$bin" eval "$out/$name.json" --object "$out/$name.stl" > /dev/null
  python3 - "$out" "$name" "$num" <<'P'
import json, sys
out, name, num = sys.argv[1], sys.argv[2], int(sys.argv[3])
g = json.load(open(f"{out}/{name}.json"))
e = json.load(open(f"{out}/{name}.eval.json"))["grasps"]
held = sum(x["eval"]["hold"]["held"] for x in e)
print(f"{name}: tried {g['candidates_tried']}, valid {g['candidates_valid']}, penetration rejections "
      f"{g['rejections']['penetration']}, delivered {len(g['grasps'])}/{num}, held {held}/{len(e)}")
P
done
