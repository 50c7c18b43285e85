#!/usr/bin/env bash
# Whole-process speed of the embedded demo (`grasp --num 32 --seed 1`: the mug's handle) for two
# binaries, alternating, RUNS runs each, then the rapier hold test of each one's output
# (`dexgrasp eval`): holding grasps per second = held / wall time.
#   experiments/speed_demo.sh NEW_BIN OLD_BIN [RUNS] [OUT]
# Run it alone on the machine; the figures to compare are the ratios within one run.
set -euo pipefail
new=$(realpath "$1"); old=$(realpath "$2"); runs=${3:-2}; out=${4:-runs/speed_demo}
mkdir -p "$out"
for i in $(seq "$runs"); do
  for b in new old; do
    bin=$new; [[ $b == old ]] && bin=$old
    /usr/bin/time -f "$b run $i: %e s wall, %M KB" "$bin" grasp --num 32 --seed 1 --out "$out/$b.json" 2>&1 |
      grep -E "grasps \(| s wall"
  done
done
for b in new old; do
  bin=$new; [[ $b == old ]] && bin=$old
  "$bin" eval "$out/$b.json" --out "$out/$b.eval.json" >/dev/null
  python3 -c "import json,sys; print(sys.argv[2], 'rapier sim_success_rate', json.load(open(sys.argv[1]))['eval_summary']['sim_success_rate'])" "$out/$b.eval.json" "$b"
done
