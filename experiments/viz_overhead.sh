#!/usr/bin/env bash
# Wall time of `dexgrasp grasp --num 32` with and without rerun logging, run in turn
# (A B A B …) so machine drift hits both; prints each median and the ratio of medians.
# Usage: experiments/viz_overhead.sh [path/to/dexgrasp] [pairs]
set -euo pipefail
B="${1:-target/release/dexgrasp}"
N="${2:-7}"
T="$(mktemp -d)"
run() { local s e; s=$(date +%s.%N); "$B" grasp --num 32 --seed 1 --out "$T/g.json" "$@" 2>/dev/null; e=$(date +%s.%N); echo "$e - $s" | bc; }
"$B" grasp --num 32 --seed 1 --out "$T/g.json" 2>/dev/null   # warm-up
a=(); b=()
for _ in $(seq "$N"); do
  a+=("$(run)")
  b+=("$(run --rerun "$T/g.rrd")")
done
med() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2)? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
ma=$(med "${a[@]}"); mb=$(med "${b[@]}")
echo "without rerun: median ${ma} s (${a[*]})"
echo "with --rerun:  median ${mb} s (${b[*]})"
echo "ratio: $(echo "scale=3; $mb / $ma" | bc)"
rm -rf "$T"
