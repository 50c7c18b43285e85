#!/usr/bin/env bash
# MuJoCo hold test (DexGraspBench "fc" protocol, hold.py) of dexgrasp's grasps on a set file.
#   experiments/mujoco/run_set.sh BIN SET OUT [NUM] [SEED] [GRASP FLAGS...]
# e.g. experiments/mujoco/run_set.sh target/release/dexgrasp experiments/sets/ycb_test.txt runs/mj_ycb_test 32 1
#      experiments/mujoco/run_set.sh target/release/dexgrasp experiments/sets/ycb_test.txt runs/mj_ycb_test_validated 32 1 --validate
# JOBS=N sets how many grasp files MuJoCo tests at once (default: all cores).
# Needs: pip install mujoco==4.1.0 coacd==1.0.14 trimesh
set -euo pipefail
bin=$(realpath "$1"); set_file=$(realpath "$2"); out=$3; num=${4:-32}; seed=${5:-1}
extra=("${@:6}")
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
hand=$("$bin" hand export --format mjcf --out "$out")
files=()
names=()
while read -r path part; do
  [[ -z "$path" || "$path" == \#* ]] && continue
  obj=$(realpath "$(dirname "$set_file")/$path")
  name=$(basename "${obj%.*}")
  names+=("\"$name\"")
  args=(grasp "$obj" --num "$num" --seed "$seed" --out "$out/$name.json")
  [[ -n "${part:-}" ]] && args+=(--part "$part")
  args+=("${extra[@]}")
  /usr/bin/time -f "$name: %e s" "$bin" "${args[@]}" 2>&1 | grep -E "grasps \(|validate:|: [0-9.]+ s$" || true
  [[ -f "$out/$name.json" ]] && files+=("$out/$name.json")
done < "$set_file"
(IFS=,; echo "{\"num\": $num, \"objects\": [${names[*]}]}") > "$out/requests.json"
python3 "$here/hold.py" "$hand" "${files[@]}" --jobs "${JOBS:-$(nproc)}" --out "$out/mujoco_hold.json"
