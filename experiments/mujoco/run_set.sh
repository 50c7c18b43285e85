#!/usr/bin/env bash
# MuJoCo hold test (DexGraspBench "fc" protocol, hold.py) of dexgrasp's grasps on a set file.
#   experiments/mujoco/run_set.sh BIN SET OUT [NUM] [SEED] [GRASP FLAGS...]
# e.g. experiments/mujoco/run_set.sh target/release/dexgrasp experiments/sets/ycb_test.txt runs/mj_ycb_test 32 1
#      experiments/mujoco/run_set.sh target/release/dexgrasp experiments/sets/ycb_test.txt runs/mj_ycb_test_validated 32 1 --validate
# A set line is `PATH [PART] [gt=MESH]`: a cloud's grasps are tested against its gt mesh
# (listed in OUT/gt.tsv for compare_rapier.sh).
# JOBS=N sets how many grasp files MuJoCo tests at once (default: all cores).
# HAND=SPEC grasps and tests with that hand (`--hand SPEC`: a hand JSON or mano:FILE[:betas=…]).
# Needs: pip install mujoco==4.1.0 coacd==1.0.14 trimesh
set -euo pipefail
bin=$(realpath "$1"); set_file=$(realpath "$2"); out=$3; num=${4:-32}; seed=${5:-1}
extra=("${@:6}")
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
hand_args=()
[[ -n "${HAND:-}" ]] && hand_args=(--hand "$HAND")
hand=$("$bin" hand export --format mjcf --out "$out" "${hand_args[@]}")
files=()
names=()
gts=()
rm -f "$out/gt.tsv" "$out/gt.tsv.tmp"
while read -r path rest; do
  [[ -z "$path" || "$path" == \#* ]] && continue
  obj=$(realpath "$(dirname "$set_file")/$path")
  name=$(basename "${obj%.*}")
  # a one-view cloud is <object>/view.ply: name it by its folder
  [[ "$name" == view ]] && name=$(basename "$(dirname "$obj")")
  part=""; gt=""
  for tok in $rest; do
    case "$tok" in
      gt=*) gt=$(realpath "$(dirname "$set_file")/${tok#gt=}") ;;
      -) ;;  # the whole object
      *) part=$tok ;;
    esac
  done
  names+=("\"$name\"")
  # a failed run must not leave an older run's file to be tested
  rm -f "$out/$name.json"
  args=(grasp "$obj" --num "$num" --seed "$seed" --out "$out/$name.json")
  [[ -n "$part" ]] && args+=(--part "$part")
  args+=("${hand_args[@]}" "${extra[@]}")
  /usr/bin/time -f "$name: %e s" "$bin" "${args[@]}" 2>&1 | grep -E "grasps \(|validate:|: [0-9.]+ s$" || true
  if [[ -f "$out/$name.json" ]]; then
    files+=("$out/$name.json")
    if [[ -n "$gt" ]]; then
      gts+=(--gt "$out/$name.json=$gt")
      printf '%s\t%s\n' "$name" "$gt" >> "$out/gt.tsv.tmp"
    fi
  fi
done < "$set_file"
if [[ -f "$out/gt.tsv.tmp" ]]; then mv "$out/gt.tsv.tmp" "$out/gt.tsv"; fi
(IFS=,; echo "{\"num\": $num, \"objects\": [${names[*]}]}") > "$out/requests.json"
python3 "$here/hold.py" "$hand" "${files[@]}" "${gts[@]}" --jobs "${JOBS:-$(nproc)}" --out "$out/mujoco_hold.json"
