#!/usr/bin/env bash
# The scene benchmark: 300 development scenes (development objects, seed 1) and 300
# held-out test scenes (held-out objects, seed 2), 8-20 objects each, then plan-bench on
# both (closed-loop execution on 10 test queries per level).
# Usage: experiments/scenes/run.sh   (DEXGRASP=path/to/binary, OUT=folder, GEN=generation
# config, N=scenes per split, EXEC=executions per level to override)
set -euo pipefail
cd "$(dirname "$0")/../.."
B=${DEXGRASP:-target/release/dexgrasp}
OUT=${OUT:-experiments/scenes/out}
N=${N:-300}
EXEC=${EXEC:-10}
GEN=${GEN:-experiments/scenes/gen.json}
$B scene generate --set experiments/sets/scenes_dev.txt --num-scenes "$N" --count 8-20 --seed 1 --start 0 \
  --config "$GEN" --out "$OUT/dev"
$B scene generate --set experiments/sets/scenes_test.txt --num-scenes "$N" --count 8-20 --seed 2 --start 100000 \
  --config "$GEN" --out "$OUT/test"
$B plan-bench --scenes "$OUT/dev" --out "$OUT/bench_dev"
$B plan-bench --scenes "$OUT/test" --out "$OUT/bench_test" --execute "$EXEC"
