#!/usr/bin/env bash
# Raw proposals for two requests on the held-out procedural mug: the mean share of each
# proposal's contacts on the requested region (metrics.target_share of the touching ones).
#   experiments/train/prompts.sh BIN [MODEL…]   (default models: cvae diffusion, the bundled ones)
set -euo pipefail
bin="$1"; shift
models=("${@:-cvae diffusion}")
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
for m in ${models[@]}; do
  for pr in "grasp the mug by its handle" "hand me the mug"; do
    "$bin" grasp "$here/../../objects/procedural/mug_04" --prompt "$pr" --num 32 --seed 1 \
      --proposer "$m" --refine-steps 0 --out "$tmp/g.json" 2>/dev/null
    python3 - "$tmp/g.json" "$m" "$pr" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))["grasps"]
ts = [x["metrics"]["target_share"] for x in g if x["metrics"]["fingers_in_contact"] > 0]
print(f"{sys.argv[2]} | {sys.argv[3]} | {len(ts)} of {len(g)} touching | {100 * sum(ts) / max(len(ts), 1):.1f} %")
PY
  done
done
