#!/usr/bin/env bash
# Shards per second of `dataset generate` on a local Ray cluster with 1 and 2 worker nodes
# (one CPU each), and the merged dataset against one process with the same seed.
#
#   experiments/ray/measure.sh BIN OUT [OBJECTS] [SHARDS]
#
# OBJECTS procedural objects (`objects generate --seed 11`, every category in turn; default
# 104), one unit each, the cheap synthesis of experiments/dataset/kill_resume.py; SHARDS
# shards (default 16). Writes OUT/ray.md (the table) and OUT/ray_{1,2}.json (the driver's
# reports).
set -euo pipefail
bin="$(realpath "$1")"; out="$(realpath -m "$2")"; n="${3:-104}"; shards="${4:-16}"
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$out"
per=$(( (n + 7) / 8 ))
[ -d "$out/objects" ] || "$bin" objects generate --out "$out/objects" --per-category "$per" --seed 11 2>/dev/null
python3 - "$out" "$n" <<'EOF'
import os, sys
out, n = sys.argv[1], int(sys.argv[2])
objs = os.path.join(out, "objects")
cats = {}
for name in sorted(os.listdir(objs)):
    cats.setdefault(name.rsplit("_", 1)[0], []).append(name)
names = [x for g in zip(*cats.values()) for x in g][:n]
open(os.path.join(out, "set.txt"), "w").write("".join(os.path.join(objs, x) + "\n" for x in names))
open(os.path.join(out, "cheap.json"), "w").write('{"anneal": {"iterations": 60}}\n')
EOF
args=(--set "$out/set.txt" --per-object 1 --variants 1 --points 256 --candidates-factor 2 --config "$out/cheap.json" --seed 1)
rm -rf "$out/one" "$out/ray_1" "$out/ray_2"
t0=$(date +%s.%N)
"$bin" dataset generate "${args[@]}" --out "$out/one" 2>/dev/null
one_s=$(echo "$(date +%s.%N) - $t0" | bc)
echo "| workers (1 CPU each) | shards | shard phase (s) | shards/s | merge (s) | equal to one process |" > "$out/ray.md"
echo "|---|---|---|---|---|---|" >> "$out/ray.md"
trap '"$here/local_cluster.sh" stop' EXIT
for w in 1 2; do
  "$here/local_cluster.sh" stop
  addr=$("$here/local_cluster.sh" start "$w" 1 6391)
  python3 "$here/driver.py" --address "$addr" --shards "$shards" --bin "$bin" --report "$out/ray_$w.json" \
    dataset -- "${args[@]}" --out "$out/ray_$w" 2>"$out/ray_$w.log"
  same=$(diff -r "$out/one" "$out/ray_$w" >/dev/null && echo yes || echo no)
  python3 -c "import json,sys; r=json.load(open('$out/ray_$w.json')); print(f\"| $w | {r['shards']} | {r['shard_seconds']:.1f} | {r['shards_per_second']:.3f} | {r['merge_seconds']:.1f} | $same |\")" >> "$out/ray.md"
done
echo "" >> "$out/ray.md"
echo "one process (2 threads): ${one_s%???????} s for the same $n units" >> "$out/ray.md"
cat "$out/ray.md"
