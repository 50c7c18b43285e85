#!/usr/bin/env bash
# One-view partial clouds of the YCB held-out meshes (issue 11's benchmark set), seeded:
# each mesh rendered by the planner's ray caster (`dexgrasp objects render`) from 0.45 m at
# azimuth 30°, elevation 30°, 320 × 240 px, f = 300 px, with σ = 1 mm depth noise, 2 % flying
# pixels and 1 % dropped returns (seed 1), written to objects/views/<name>/ (depth.png,
# mask.png, intrinsics.json, camera_pose.json, view.ply + view.parts.json), and the set file
# ycb_partial_test.txt beside this script (metrics against the meshes: gt=); with `dev`, the
# development meshes of ycb_dev.txt into ycb_partial_dev.txt (the unseen-side model's
# constants are chosen on these).
#   experiments/sets/make_partial.sh BIN [test|dev]
set -euo pipefail
bin=$(realpath "$1")
which=${2:-test}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
case $which in
  test) what="held-out test meshes (make_partial.sh; nothing is tuned on these)" ;;
  dev) what="development meshes (make_partial.sh dev; constants may be tuned on these)" ;;
  *) echo "make_partial.sh: the set is test or dev, not $which" >&2; exit 2 ;;
esac
set_out=$here/ycb_partial_$which.txt
tmp=$set_out.tmp
echo "# One-view partial clouds of the YCB $what." > "$tmp"
while read -r path part; do
  [[ -z "$path" || "$path" == \#* ]] && continue
  name=ycb_$(basename "${path%.*}")
  "$bin" objects render "$here/$path" --out "$root/objects/views/$name" --distance 0.45 --azimuth 30 \
    --elevation 30 --noise-mm 1 --outliers 0.02 --dropout 0.01 --seed 1 --cloud
  echo "../../objects/views/$name/view.ply ${part:--} gt=$path" >> "$tmp"
done < "$here/ycb_$which.txt"
mv "$tmp" "$set_out"
echo "wrote $set_out"
