#!/usr/bin/env bash
# Fetch robot hand descriptions from their registry packages (not committed: their size and
# licences are theirs). Needs pip (the Python registry); nothing else is downloaded.
#   scripts/fetch_hands.sh DIR
# Writes DIR/allegro/ (example-robot-data 6.0.0: allegro_hand_description, BSD-2-Clause per its
# README; the package's LICENSE copied beside it) and prints the URDF paths, e.g.
#   dexgrasp hand check DIR/allegro/urdf/allegro_right_hand.urdf
# LEAP (ghand) and Shadow (gymnasium-robotics MJCF) are not read by dexgrasp yet.
set -euo pipefail
dir=${1:?usage: scripts/fetch_hands.sh DIR}
mkdir -p "$dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m pip download --quiet --no-deps --dest "$tmp" example-robot-data==6.0.0
python3 - "$tmp" "$dir" <<'PY'
import glob, os, shutil, sys, zipfile
tmp, out = sys.argv[1], sys.argv[2]
whl = glob.glob(os.path.join(tmp, "example_robot_data-6.0.0-*.whl"))[0]
pre = "cmeel.prefix/share/example-robot-data/robots/allegro_hand_description/"
dest = os.path.join(out, "allegro")
with zipfile.ZipFile(whl) as z:
    for n in z.namelist():
        if n.startswith(pre) and not n.endswith("/"):
            p = os.path.join(dest, n[len(pre):])
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with z.open(n) as src, open(p, "wb") as dst:
                shutil.copyfileobj(src, dst)
        elif n.endswith("dist-info/licenses/LICENSE"):
            os.makedirs(dest, exist_ok=True)
            with z.open(n) as src, open(os.path.join(dest, "LICENSE.example-robot-data"), "wb") as dst:
                shutil.copyfileobj(src, dst)
for side in ("right", "left"):
    print(os.path.join(dest, "urdf", f"allegro_{side}_hand.urdf"))
PY
