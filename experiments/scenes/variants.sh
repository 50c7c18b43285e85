#!/usr/bin/env bash
# The held-out test scenes' variants, each generated with the test split's objects and seed
# (so the same objects drop) and put through plan-bench (all three modes, no execution):
#   noise: the sensor-noise variant (gen_noise.json: depth σ 1 mm at 0.8 m growing with the
#          square of the range, half the pixels at depth edges dropped);
#   tall:  25 cm walls (gen_tall.json: more objects stay, piles get taller);
#   deep:  a 20 × 15 cm bin with 30 cm walls (gen_deep.json: deeper piles, about all dropped
#          objects stay in).
# Usage: experiments/scenes/variants.sh [VARIANT ...]   (default: noise tall deep;
# DEXGRASP=binary, OUT=folder, N=scenes per variant)
set -euo pipefail
cd "$(dirname "$0")/../.."
B=${DEXGRASP:-target/release/dexgrasp}
OUT=${OUT:-experiments/scenes/out}
N=${N:-300}
for v in "${@:-noise tall deep}"; do
  for w in $v; do
    $B scene generate --set experiments/sets/scenes_test.txt --num-scenes "$N" --count 8-20 --seed 2 \
      --start 100000 --config "experiments/scenes/gen_$w.json" --out "$OUT/test_$w"
    $B plan-bench --scenes "$OUT/test_$w" --out "$OUT/bench_test_$w"
  done
done
