"""MuJoCo's own forward kinematics of an MJCF hand (tests/mjcf.rs): for each joint vector,
every hinge's anchor, axis and body and every body's rotation, relative to the hand's top
body frame, and each named collidable geom's centre, z axis, type, size and body there.

    python3 tests/py/mjcf_fk.py MODEL.xml TOP_BODY CONFIGS.json  ->  JSON on stdout
CONFIGS.json: a list of {joint name: angle (rad)}; joints not named stay at 0.
"""
import json
import sys

import mujoco
import numpy as np


def main():
    model_path, top, cfg_path = sys.argv[1:4]
    m = mujoco.MjModel.from_xml_path(model_path)
    d = mujoco.MjData(m)
    tb = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, top)
    configs = json.load(open(cfg_path))
    out = []
    for cfg in configs:
        d.qpos[:] = m.qpos0
        for name, v in cfg.items():
            j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
            assert j >= 0, name
            d.qpos[m.jnt_qposadr[j]] = v
        mujoco.mj_kinematics(m, d)
        rt, pt = d.xmat[tb].reshape(3, 3), d.xpos[tb]
        rel = lambda x: (rt.T @ (x - pt)).tolist()
        joints = {}
        for j in range(m.njnt):
            if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
                continue
            joints[mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)] = {
                "anchor": rel(d.xanchor[j]),
                "axis": (rt.T @ d.xaxis[j]).tolist(),
                "body": mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.jnt_bodyid[j]),
            }
        bodies = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b): (rt.T @ d.xmat[b].reshape(3, 3)).tolist()
                  for b in range(1, m.nbody)}
        geoms = {}
        for g in range(m.ngeom):
            if m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0:
                continue
            n = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g)
            if n is None:
                continue
            geoms[n] = {"center": rel(d.geom_xpos[g]), "z": (rt.T @ d.geom_xmat[g].reshape(3, 3)[:, 2]).tolist(),
                        "type": int(m.geom_type[g]), "size": m.geom_size[g].tolist(),
                        "body": mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g])}
        out.append({"joints": joints, "bodies": bodies, "geoms": geoms})
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
