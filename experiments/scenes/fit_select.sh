#!/usr/bin/env bash
# How the pose fit's search settings were chosen (twenty-ninth session), on development scenes
# only: 300 development scenes of the recipe (gen.json) and 100 deep-bin development scenes
# (gen_deep.json), both the development objects and seed 1; per setting plan-bench's
# perception figures on both, and on the first 48 scenes of each `fit_diag`'s count of
# visible instances fitted with amodal IoU < 0.8 and of wrong graph edges (missed + extra).
# Usage: experiments/scenes/fit_select.sh BIN FIT_DIAG OUT
#   BIN: target/release/dexgrasp; FIT_DIAG: target/release/examples/fit_diag
set -euo pipefail
B=$1
D=$2
OUT=$3
R=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
gen() { # name count config
  [ -d "$OUT/$1" ] || "$B" scene generate --set "$R/experiments/sets/scenes_dev.txt" --num-scenes "$2" \
    --count 8-20 --seed 1 --start 0 --config "$R/experiments/scenes/$3" --out "$OUT/$1" >/dev/null
}
gen dev300 300 gen.json
gen deep100 100 gen_deep.json
gen dev48 48 gen.json
gen deep48 48 gen_deep.json
CONFIGS=(
  'before:{"anchors":0,"screen_iterations":3}'
  'anchors1:{"anchors":1,"screen_iterations":3}'
  'anchors2:{"anchors":2,"screen_iterations":3}'
  'screen6:{"anchors":0,"screen_iterations":6}'
  'anchors1_screen6:{"anchors":1,"screen_iterations":6}'
  'anchors1_screen8:{"anchors":1,"screen_iterations":8}'
  'anchors2_screen4:{"anchors":2,"screen_iterations":4}'
  'anchors2_screen6:{"anchors":2,"screen_iterations":6}'
  'anchors2_screen8:{"anchors":2,"screen_iterations":8}'
)
# ONLY="name …" runs (and tabulates) those settings alone
if [ -n "${ONLY:-}" ]; then
  SEL=()
  for c in "${CONFIGS[@]}"; do
    for o in $ONLY; do [ "${c%%:*}" = "$o" ] && SEL+=("$c"); done
  done
  CONFIGS=("${SEL[@]}")
fi
for c in "${CONFIGS[@]}"; do
  name=${c%%:*}
  fit=${c#*:}
  echo "{\"fit\":$fit}" > "$OUT/cfg_$name.json"
  for s in dev300 deep100; do
    [ -f "$OUT/pb_${s}_$name/summary.json" ] || "$B" plan-bench --scenes "$OUT/$s" --out "$OUT/pb_${s}_$name" \
      --config "$OUT/cfg_$name.json" >/dev/null
  done
  for s in dev48 deep48; do
    [ -f "$OUT/diag_${s}_$name.csv" ] || FIT="$fit" "$D" "$OUT/$s" > "$OUT/diag_${s}_$name.csv" 2> "$OUT/edges_${s}_$name.txt"
  done
done
python3 - "$OUT" "${CONFIGS[@]}" <<'EOF'
import csv, json, sys
out = sys.argv[1]
print("| setting | dev overall | dev Hard SR-F1 / MP_NED | deep overall | deep Hard SR-F1 / MP_NED | IoU < 0.8 (dev / deep, of 544 / 525) | wrong edges (dev / deep) |")
print("|---|---|---|---|---|---|---|")
for c in sys.argv[2:]:
    name, fit = c.split(":", 1)
    row = [f"`{fit}`"]
    for s in ["dev300", "deep100"]:
        p = json.load(open(f"{out}/pb_{s}_{name}/summary.json"))["perception"]
        h = p["levels"]["Hard"]
        row += [f"{100 * p['overall']:.1f}", f"{100 * h['sr_f1']:.1f} / {h['mp_ned']:.3f}"]
    bad, edges = [], []
    for s in ["dev48", "deep48"]:
        rows = list(csv.DictReader(open(f"{out}/diag_{s}_{name}.csv")))
        bad.append(str(sum(float(r["iou"]) < 0.8 for r in rows)))
        edges.append(str(sum(l.startswith(("FN", "FP")) for l in open(f"{out}/edges_{s}_{name}.txt"))))
    row += [" / ".join(bad), " / ".join(edges)]
    print("| " + " | ".join(row) + " |")
EOF
