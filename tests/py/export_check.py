"""Load dexgrasp's exported MJCF and URDF in the real tools and compare their forward
kinematics with dexgrasp's own (poses and expected frames written by tests/export.rs).

usage: export_check.py HAND.xml HAND.urdf POSES.json  -> prints one JSON line of errors
"""
import json
import sys

import mujoco
import numpy as np
import yourdfpy


def main():
    mj_path, urdf_path, poses_path = sys.argv[1:4]
    poses = json.load(open(poses_path))
    m = mujoco.MjModel.from_xml_path(mj_path)
    d = mujoco.MjData(m)
    u = yourdfpy.URDF.load(urdf_path, load_meshes=False, build_scene_graph=True)
    out = {
        "mjcf_pos_err": 0.0,
        "mjcf_rot_err": 0.0,
        "mjcf_capsule_err": 0.0,
        "urdf_pos_err": 0.0,
        "urdf_rot_err": 0.0,
        "mjcf_root_parent": int(m.body_parentid[m.body("wrist").id]),
        "mjcf_njnt": int(m.njnt),
        "mjcf_nu": int(m.nu),
        "urdf_actuated": sorted(u.actuated_joint_names),
        "mjcf_joint_names": sorted(m.joint(i).name for i in range(m.njnt)),
        "mjcf_actuator_joints": sorted(m.joint(m.actuator_trnid[i, 0]).name for i in range(m.nu)),
        "mjcf_kp": sorted(set(float(x) for x in m.actuator_gainprm[:, 0])),
        "mjcf_total_mass": float(m.body_subtreemass[m.body("wrist").id]),
        "poses": len(poses),
    }
    for p in poses:
        d.qpos[:] = 0.0
        for name, val in p["joints"].items():
            d.qpos[m.joint(name).qposadr[0]] = val
        mujoco.mj_kinematics(m, d)
        u.update_cfg(p["joints"])
        for name, fr in p["frames"].items():
            pos = np.array(fr["pos"])
            rot = np.array(fr["rot"])
            b = m.body(name).id
            out["mjcf_pos_err"] = max(out["mjcf_pos_err"], float(np.abs(d.xpos[b] - pos).max()))
            out["mjcf_rot_err"] = max(out["mjcf_rot_err"], float(np.abs(d.xmat[b].reshape(3, 3) - rot).max()))
            t = u.get_transform(frame_to=name, frame_from=u.base_link)
            out["urdf_pos_err"] = max(out["urdf_pos_err"], float(np.abs(t[:3, 3] - pos).max()))
            out["urdf_rot_err"] = max(out["urdf_rot_err"], float(np.abs(t[:3, :3] - rot).max()))
        for name, (a, b, r) in p["capsules"].items():
            g = m.geom(name).id
            c = d.geom_xpos[g]
            z = d.geom_xmat[g].reshape(3, 3)[:, 2]
            half = m.geom_size[g][1]
            ends = [c - z * half, c + z * half]
            a, b = np.array(a), np.array(b)
            e = min(
                max(np.abs(ends[0] - a).max(), np.abs(ends[1] - b).max()),
                max(np.abs(ends[0] - b).max(), np.abs(ends[1] - a).max()),
            )
            out["mjcf_capsule_err"] = max(out["mjcf_capsule_err"], float(e), abs(float(m.geom_size[g][0]) - r))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
