#!/usr/bin/env bash
# The articulated rapier hold test (`dexgrasp eval`, sim_success_rate) against the MuJoCo one
# (hold.py) on the same grasps, grasp by grasp.
#   experiments/mujoco/compare_rapier.sh BIN DIR [TAG] [EVAL_CONFIG]
# DIR is a run_set.sh folder (grasps files + mujoco_hold.json; for clouds gt.tsv names their
# meshes). Writes DIR/<object>.eval_TAG.json and prints per object and overall: held by
# rapier, by MuJoCo, and their agreement.
set -euo pipefail
bin=$(realpath "$1"); dir=$2; tag=${3:-rapier}; cfg=${4:-}
start=$(date +%s)
for f in "$dir"/*.json; do
  n=$(basename "$f" .json); case $n in *.eval_*|mujoco_hold|requests) continue;; esac
  src=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['object']['source'])" "$f")
  # a point cloud's grasps: the ground-truth mesh run_set.sh recorded
  if [[ -f "$dir/gt.tsv" ]]; then
    gt=$(awk -F'\t' -v n="$n" '$1 == n {print $2}' "$dir/gt.tsv")
    if [[ -n "$gt" ]]; then src=$gt; fi
  fi
  args=(eval "$f" --object "$src" --out "$dir/$n.eval_$tag.json")
  [[ -n "$cfg" ]] && args+=(--config "$cfg")
  "$bin" "${args[@]}" > /dev/null
done
echo "rapier wall time $(( $(date +%s) - start )) s"
python3 - "$dir" "$tag" <<'PY'
import glob, json, os, sys
d, tag = sys.argv[1], sys.argv[2]
mj = json.load(open(f"{d}/mujoco_hold.json"))["grasps"]
tot = [0, 0, 0, 0]  # both, rapier only, MuJoCo only, neither
for f in sorted(glob.glob(f"{d}/*.eval_{tag}.json")):
    e = json.load(open(f))
    # keyed by the grasps file (one-view clouds all have the object name `view`)
    name = os.path.basename(f)[: -len(f".eval_{tag}.json")]
    m = {g["rank"]: g["held"] for g in mj if os.path.basename(g["file"]) == f"{name}.json"}
    r = [g["eval"]["hold"]["held"] for g in e["grasps"]]
    q = [m[g["rank"]] for g in e["grasps"]]
    c = [sum(a and b for a, b in zip(r, q)), sum(a and not b for a, b in zip(r, q)),
         sum(b and not a for a, b in zip(r, q)), sum(not a and not b for a, b in zip(r, q))]
    tot = [x + y for x, y in zip(tot, c)]
    print(f"| {name} | {sum(r)}/{len(r)} | {sum(q)}/{len(q)} | {c[0] + c[3]}/{len(r)} |")
n = max(sum(tot), 1)
rh, mh = tot[0] + tot[1], tot[0] + tot[2]
print(f"| all | {rh}/{n} ({100 * rh / n:.1f} %) | {mh}/{n} ({100 * mh / n:.1f} %) | {tot[0] + tot[3]}/{n} ({100 * (tot[0] + tot[3]) / n:.1f} %) |")
print(f"MuJoCo hold rate of the grasps rapier holds: {tot[0]}/{max(rh, 1)} ({100 * tot[0] / max(rh, 1):.1f} %); "
      f"of those it drops: {tot[2]}/{max(n - rh, 1)} ({100 * tot[2] / max(n - rh, 1):.1f} %)")
PY
