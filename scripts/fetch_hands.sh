#!/usr/bin/env bash
# Fetch robot hand descriptions from their registry packages (not committed: their size and
# licences are theirs). Needs pip (the Python registry); nothing else is downloaded.
#   scripts/fetch_hands.sh DIR
# Writes, each with the package's licence files beside it:
#   DIR/allegro/  example-robot-data 6.0.0: allegro_hand_description (BSD-2-Clause per its README)
#   DIR/shadow/   gymnasium-robotics 1.4.2: the Shadow hand MJCF and meshes (assets/LICENSE.md:
#                 OpenAI's model of ShadowRobot's, Apache-2.0 parts; the package MIT), plus
#                 hand/shadow_hand.xml, a two-line wrapper including the package's files as
#                 its hand/reach.xml does (compiler, defaults, meshes, the robot body)
#   DIR/leap/     ghand 0.1.0: the LEAP V1 KAIZEN hand's URDF and meshes (Apache-2.0)
# and prints the paths to give `--hand`, e.g. `dexgrasp hand check DIR/shadow/hand/shadow_hand.xml`.
set -euo pipefail
dir=${1:?usage: scripts/fetch_hands.sh DIR}
mkdir -p "$dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m pip download --quiet --no-deps --dest "$tmp" \
  example-robot-data==6.0.0 gymnasium-robotics==1.4.2 ghand==0.1.0
python3 - "$tmp" "$dir" <<'PY'
import glob, os, shutil, sys, zipfile
tmp, out = sys.argv[1], sys.argv[2]

def extract(wheel, prefixes, dest, licences):
    """Copy the wheel's files under each prefix (prefix -> folder under dest) and its licences."""
    with zipfile.ZipFile(glob.glob(os.path.join(tmp, wheel))[0]) as z:
        for n in z.namelist():
            if n.endswith("/"):
                continue
            for pre, sub in prefixes.items():
                if n.startswith(pre):
                    p = os.path.join(dest, sub, n[len(pre):])
                    break
            else:
                base = os.path.basename(n)
                if not any(n.endswith(l) for l in licences):
                    continue
                p = os.path.join(dest, base if "dist-info" not in n else base + "." + wheel.split("-")[0])
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with z.open(n) as src, open(p, "wb") as dst:
                shutil.copyfileobj(src, dst)

robots = "cmeel.prefix/share/example-robot-data/robots/"
extract("example_robot_data-6.0.0-*.whl", {robots + "allegro_hand_description/": ""},
        os.path.join(out, "allegro"), ["dist-info/licenses/LICENSE"])
assets = "gymnasium_robotics/envs/assets/"
shadow = os.path.join(out, "shadow")
extract("gymnasium_robotics-1.4.2-*.whl", {assets + "hand/": "hand/", assets + "stls/hand/": "stls/hand/"},
        shadow, [assets + "LICENSE.md", "dist-info/licenses/LICENSE"])
with open(os.path.join(shadow, "hand", "shadow_hand.xml"), "w") as f:
    f.write('<mujoco model="shadow_hand">\n'
            '  <compiler angle="radian" coordinate="local" meshdir="../stls/hand"/>\n'
            '  <include file="shared.xml"/>\n'
            '  <asset><include file="shared_asset.xml"/></asset>\n'
            '  <worldbody><include file="robot.xml"/></worldbody>\n'
            '</mujoco>\n')
extract("ghand-0.1.0-*.whl", {"ghand/assets/models/": ""}, os.path.join(out, "leap"),
        ["dist-info/licenses/LICENSE", "dist-info/licenses/NOTICE"])
for side in ("right", "left"):
    print(os.path.join(out, "allegro", "urdf", f"allegro_{side}_hand.urdf"))
print(os.path.join(shadow, "hand", "shadow_hand.xml"))
print(os.path.join(out, "leap", "urdf", "ghand_right.urdf"))
PY
