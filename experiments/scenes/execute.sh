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
python3 experiments/scenes/exec_summary.py "$out/$tag/executions.jsonl"
