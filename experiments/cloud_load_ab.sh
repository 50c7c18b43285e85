#!/usr/bin/env bash
# Cloud loading time (normals, outliers, fill: `dexgrasp objects info`), two binaries A/B,
# interleaved rounds so that machine noise hits both alike.
#   experiments/cloud_load_ab.sh OLD_BIN NEW_BIN SET [ROUNDS]
# Prints the total seconds of each binary over the set's clouds and their ratio.
set -euo pipefail
old=$1; new=$2; set_file=$(realpath "$3"); rounds=${4:-3}
clouds=()
while read -r path _; do
  [[ -z "$path" || "$path" == \#* ]] && continue
  clouds+=("$(realpath "$(dirname "$set_file")/$path")")
done < "$set_file"
t_old=0; t_new=0
now() { date +%s.%N; }
for _ in $(seq "$rounds"); do
  for c in "${clouds[@]}"; do
    a=$(now); "$old" objects info "$c" > /dev/null; b=$(now)
    "$new" objects info "$c" > /dev/null; d=$(now)
    t_old=$(echo "$t_old + $b - $a" | bc); t_new=$(echo "$t_new + $d - $b" | bc)
  done
done
echo "old ${t_old} s, new ${t_new} s over ${#clouds[@]} clouds x ${rounds}; new/old $(echo "scale=2; $t_new / $t_old" | bc)"
