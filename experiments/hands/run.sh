#!/usr/bin/env bash
# Issue 13's per-hand table on the YCB test set (32 grasps per object, seed 1): the open hand,
# the synthetic MANO hands (scripts/synthetic_mano.py --seed 1; right and left), Allegro (right),
# Shadow (MJCF) and LEAP (URDF) (scripts/fetch_hands.sh), each through experiments/mujoco/run_set.sh (synthesis +
# DexGraspBench's MuJoCo hold test), one after the other so their grasps/s compare.
#   experiments/hands/run.sh BIN OUT [HAND ...]     (default: open mano_right mano_left allegro_right shadow leap)
# Writes OUT/<hand>/ (run_set.sh's folder, with time.txt) and OUT/table.md.
# Needs: pip install mujoco==4.1.0 coacd==1.0.14 trimesh
set -euo pipefail
bin=$(realpath "$1"); out=$2
here=$(cd "$(dirname "$0")" && pwd)
root="$here/../.."
mkdir -p "$out"
hands=("${@:3}")
[[ ${#hands[@]} -eq 0 ]] && hands=(open mano_right mano_left allegro_right shadow leap)
python3 "$root/scripts/synthetic_mano.py" --seed 1 --out "$out/mano_files"
[[ " ${hands[*]} " =~ " "(allegro_|shadow|leap) ]] && "$root/scripts/fetch_hands.sh" "$out/robot_hands" > /dev/null
declare -A spec=([open]="" [mano_right]="mano:$out/mano_files/MANO_RIGHT.pkl" [mano_left]="mano:$out/mano_files/MANO_LEFT.pkl"
  [allegro_right]="$out/robot_hands/allegro/urdf/allegro_right_hand.urdf"
  [shadow]="$out/robot_hands/shadow/hand/shadow_hand.xml" [leap]="$out/robot_hands/leap/urdf/ghand_right.urdf")
for h in "${hands[@]}"; do
  start=$(date +%s.%N)
  HAND="${spec[$h]}" "$root/experiments/mujoco/run_set.sh" "$bin" "$root/experiments/sets/ycb_test.txt" "$out/$h" 32 1
  echo "$start $(date +%s.%N)" > "$out/$h/time.txt"
done
python3 "$here/table.py" "$out" "${hands[@]}" > "$out/table.md"
cat "$out/table.md"
