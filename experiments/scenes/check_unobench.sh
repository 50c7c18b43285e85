#!/usr/bin/env bash
# Score a plan-bench output folder with UNOBench's own evaluator and print ours beside it.
# Usage: experiments/scenes/check_unobench.sh PATH/TO/UnoGrasp/unograsp/evaluation/evaluate_som.py BENCH_DIR
# (needs numpy, scipy and editdistance; UNOBench's code is not part of this repository)
set -euo pipefail
EVAL=$1
DIR=$2
python3 "$EVAL" --pred_path "$DIR/unobench_pred.jsonl" --gt_path "$DIR/unobench_gt.json"
python3 - "$DIR/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["perception"]
print("=== dexgrasp plan-bench (same files) ===")
for lvl in ["No-Occ", "Easy", "Medium", "Hard"]:
    v = s["levels"].get(lvl)
    if v:
        print(f"{lvl}: SR P={v['sr_p']:.4f} R={v['sr_r']:.4f} F1={v['sr_f1']:.4f} ({v['samples']}); "
              f"OP={v['op']:.4f} OR={v['or']:.4f} OF1={v['of1']:.4f}; MP_NED={v['mp_ned']:.4f}")
print(f"overall {s['overall']:.3f}")
PY
