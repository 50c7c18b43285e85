#!/usr/bin/env bash
# Closed-loop execution on the held-out test scenes (issue 5's recipe, fewer queries if asked):
# the 300 test scenes of run.sh (generated into OUT/test unless there), then plan-bench with
# EXEC executions per level, then the outcomes counted (success per level with its 95 % Wilson
# interval, and why each failed run failed).
#   experiments/scenes/execute.sh BIN OUT [EXEC] [TAG]
# e.g. experiments/scenes/execute.sh target/release/dexgrasp runs/exec 3 new
# EXEC may instead be a .jsonl file of queries (plan-bench --execute-queries), e.g. the failed
# lines of an earlier run: grep '"success":false' runs/exec/new/executions.jsonl > failed.jsonl
# Before/after: build an older commit in a worktree and run it with another TAG on the same OUT
# (git worktree add /tmp/before COMMIT && (cd /tmp/before && cargo build --release)).
set -euo pipefail
bin=$(realpath "$1"); out=$2; exec_n=${3:-10}; tag=${4:-bench}
if [[ "$exec_n" == *.jsonl ]]; then
  exec_arg=(--execute-queries "$(realpath "$exec_n")")
else
  exec_arg=(--execute "$exec_n")
fi
cd "$(dirname "$0")/../.."
if [[ ! -f "$out/test/100299/scene.json" ]]; then
  "$bin" scene generate --set experiments/sets/scenes_test.txt --num-scenes 300 --count 8-20 --seed 2 \
    --start 100000 --config experiments/scenes/gen.json --out "$out/test"
fi
start=$(date +%s)
"$bin" plan-bench --scenes "$out/test" --out "$out/$tag" "${exec_arg[@]}"
echo "plan-bench with ${exec_arg[*]}: $(( $(date +%s) - start )) s"
python3 - "$out/$tag/executions.jsonl" <<'PY'
import json, sys
from collections import Counter, defaultdict
runs = [json.loads(l) for l in open(sys.argv[1])]
per = defaultdict(lambda: [0, 0])
why = Counter()
for r in runs:
    ex = r["execution"]
    per[r["difficulty"]][0] += ex["success"]
    per[r["difficulty"]][1] += 1
    if not ex["success"]:
        o = ex["outcome"]
        for prefix in ["blocked: no usable grasp for", "target still covered by"]:
            if o.startswith(prefix):
                o = prefix + " ..."
        why[o] += 1
def wilson(s, n, z=1.96):
    # Wilson score interval of a binomial proportion (95 %)
    p = s / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / d
    return 100 * (c - h), 100 * (c + h)
for lvl in ["No-Occ", "Easy", "Medium", "Hard"]:
    if lvl in per:
        s, n = per[lvl]
        lo, hi = wilson(s, n)
        print(f"{lvl}: {s}/{n} = {100 * s / n:.1f} % (95 % Wilson interval {lo:.1f}–{hi:.1f} %)")
for o, n in why.most_common():
    print(f"  {n} x {o}")
PY
