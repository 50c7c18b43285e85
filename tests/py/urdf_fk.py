"""yourdfpy's forward kinematics of a URDF hand (tests/urdf.rs): for each joint vector, each
revolute joint's child-link origin and world axis, relative to the root link's frame.

    python3 tests/py/urdf_fk.py HAND.urdf CONFIGS.json  ->  JSON on stdout
CONFIGS.json: a list of {joint name: angle (rad)}; joints not named stay at 0.
"""
import json
import sys

import numpy as np
import yourdfpy


def main():
    path, cfg_path = sys.argv[1:3]
    u = yourdfpy.URDF.load(path, build_scene_graph=True, load_meshes=False, build_collision_scene_graph=False)
    out = []
    for cfg in json.load(open(cfg_path)):
        u.update_cfg({j: cfg.get(j, 0.0) for j in u.actuated_joint_names})
        joints = {}
        for j in u.robot.joints:
            if j.type not in ("revolute", "continuous"):
                continue
            t = u.get_transform(frame_to=j.child, frame_from=u.base_link)
            axis = np.asarray(j.axis if j.axis is not None else [1.0, 0.0, 0.0], dtype=float)
            joints[j.name] = {"origin": t[:3, 3].tolist(), "axis": (t[:3, :3] @ (axis / np.linalg.norm(axis))).tolist()}
        out.append(joints)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
