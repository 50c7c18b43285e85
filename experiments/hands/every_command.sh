#!/usr/bin/env bash
# Issue 13, "every command works with every hand": runs grasp (three stages, the in-process
# hold test), eval (the field's metrics and physics), view (rerun), bench (one object),
# hand export (MJCF and URDF) and hand check (with --rerun), and plan --execute on one
# generated bin, with each hand; prints one line per hand and command with its exit status
# and writes OUT/every_command.md. A failing command does not stop the others.
#   experiments/hands/every_command.sh BIN OUT [HAND_SPEC ...]
# Default hands: the open hand, the synthetic MANO right hand and the fetched Allegro, Shadow
# and LEAP (scripts/synthetic_mano.py, scripts/fetch_hands.sh).
set -uo pipefail
bin=$(realpath "$1"); out=$(realpath -m "$2")
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
hands=("${@:3}")
if [[ ${#hands[@]} -eq 0 ]]; then
  python3 "$root/scripts/synthetic_mano.py" --seed 1 --out "$out/mano_files" > /dev/null
  "$root/scripts/fetch_hands.sh" "$out/robot_hands" > /dev/null
  hands=(open "mano:$out/mano_files/MANO_RIGHT.pkl" "$out/robot_hands/allegro/urdf/allegro_right_hand.urdf"
    "$out/robot_hands/shadow/hand/shadow_hand.xml" "$out/robot_hands/leap/urdf/ghand_right.urdf")
fi
obj="$root/objects/ycb/005_tomato_soup_can.stl"
printf 'objects/ycb/005_tomato_soup_can.stl\n' > "$out/one.txt"
sed "s#^#$root/#" "$out/one.txt" > "$out/one_abs.txt"
# one bin of the test scenes' objects, 6 of them
"$bin" scene generate --set "$root/experiments/sets/scenes_test.txt" --num-scenes 1 --count 6 --seed 3 --out "$out/scenes" > /dev/null 2>&1
table="$out/every_command.md"
echo "| hand | grasp | eval | view | bench | hand export mjcf | hand export urdf | hand check | plan --execute |" > "$table"
echo "|---|---|---|---|---|---|---|---|---|" >> "$table"
for spec in "${hands[@]}"; do
  name=$(basename "${spec%%:betas*}"); name=${name%.*}
  d="$out/$name"; mkdir -p "$d"
  harg=(); [[ "$spec" != open ]] && harg=(--hand "$spec")
  row="| $name |"
  run() {
    local label=$1; shift
    if "$@" > "$d/$label.log" 2>&1; then r=ok; else r="exit $?"; fi
    echo "$name $label: $r"; row="$row $r |"
  }
  run grasp "$bin" grasp "$obj" --num 4 --seed 1 --out "$d/grasps.json" "${harg[@]}"
  run eval "$bin" eval "$d/grasps.json" --out "$d/grasps.eval.json" "${harg[@]}"
  run view "$bin" view "$d/grasps.json" --rerun "$d/view.rrd" "${harg[@]}"
  run bench "$bin" bench --set "$out/one_abs.txt" --num 4 --seed 1 --out "$d/bench" "${harg[@]}"
  run export_mjcf "$bin" hand export --format mjcf --out "$d/export" "${harg[@]}"
  run export_urdf "$bin" hand export --format urdf --out "$d/export" "${harg[@]}"
  if [[ "$spec" == open ]]; then
    run check "$bin" hand check "$root/hand_models/dexhand.json" --rerun "$d/check.rrd"
  else
    run check "$bin" hand check "$spec" --rerun "$d/check.rrd"
  fi
  run plan "$bin" plan --scene "$out/scenes/00000" --target 1 --execute --out "$d/plan.json" "${harg[@]}"
  echo "$row" >> "$table"
done
cat "$table"
