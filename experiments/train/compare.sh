#!/usr/bin/env bash
# Proposers side by side on a held-out set (issue 10's table): hull initialization with the
# whole schedule, each learned model refined with a fifth of it, and each model's raw
# proposals (no refinement, every proposal evaluated).
#
#   experiments/train/compare.sh BIN OUT CVAE DIFFUSION [SET] [NUM] [REFINE]
#
# CVAE / DIFFUSION: checkpoints (or `cvae` / `diffusion` for the bundled ones). Writes one
# bench folder per run under OUT and prints the table (experiments/train/table.py).
set -euo pipefail
bin="$1"; out="$2"; cvae="$3"; diff="$4"
here="$(cd "$(dirname "$0")" && pwd)"
set="${5:-$here/../sets/ycb_test.txt}"; num="${6:-32}"; refine="${7:-80}"
mkdir -p "$out"
run() { # name, extra flags…
  local name="$1"; shift
  local s; s=$(date +%s)
  "$bin" bench --set "$set" --num "$num" --seed 1 --out "$out/$name" "$@" > /dev/null
  echo "$name: $(( $(date +%s) - s )) s" | tee -a "$out/times.txt"
}
# learned runs first: load on the machine early (a build finishing) weighs against them
run cvae_refine --proposer "$cvae" --refine-steps "$refine"
run diffusion_refine --proposer "$diff" --refine-steps "$refine"
run hull
run cvae_raw --proposer "$cvae" --refine-steps 0
run diffusion_raw --proposer "$diff" --refine-steps 0
python3 "$here/table.py" "$out"
