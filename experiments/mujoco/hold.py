#!/usr/bin/env python3
"""Hold test in MuJoCo with DexGraspBench's "fc" protocol, for dexgrasp's grasps.

    python3 experiments/mujoco/hold.py HAND.xml grasps.json [grasps.json ...] \
        [--object MESH] [--gt GRASPS=MESH ...] [--out results.json] [--cache DIR]

HAND.xml comes from `dexgrasp hand export --format mjcf`; each grasps.json (schema
dexgrasp.grasps/2 or later) names its object's mesh in object.source (or give --object, or
--gt per file: a point cloud's grasps are tested against its ground-truth mesh). The object is
decomposed into convex pieces with CoACD (cached by the mesh's hash), given mass 0.1 kg, and
placed at the origin of its own frame, where the grasps are.

Protocol (../../shared/ANCHORS.md §7, DexGraspBench src/task/eval_func/fc_mocap.py):
no gravity, 4 ms steps, implicitfast, elliptic cones, noslip 2 iterations, impratio 10;
friction 0.6 sliding / 0.02 torsional, condim 4, hand solimp (0.5, 0.99, 1e-4) and solref
(0.005, 1) (in the exported file); hand root on a free joint welded to a mocap body. For each
of +x -x +y -y +z -z: reset at the pregrasp; move mocap and joint targets linearly to the grasp
(10 x 10 steps), then to the squeeze (10 x 10 steps); then push the object with 10 m/s^2 x mass
along the direction for 10 x 50 steps (2 s), checking after every 50 steps. Held when the object
moved < 5 cm and turned < 15 deg throughout, in all six; the stricter figure uses 2 cm. A
pregrasp with a contact deeper than 1 cm fails.

Needs mujoco==4.1.0, coacd==1.0.14, trimesh (pip). Prints a summary and writes per-grasp
results as JSON.
"""
import argparse
import hashlib
import json
import os
import sys

import numpy as np

import mujoco

MASS = 0.1
ACC = 10.0
DIRS = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


def convex_pieces(mesh_path, cache, threshold=0.05):
    """CoACD convex pieces of a mesh (list of (vertices, faces)), cached as .npz."""
    import coacd
    import trimesh

    data = open(mesh_path, "rb").read()
    key = hashlib.sha256(data).hexdigest()[:16]
    os.makedirs(cache, exist_ok=True)
    f = os.path.join(cache, f"{os.path.basename(mesh_path)}.{key}.t{threshold}.npz")
    if os.path.exists(f):
        z = np.load(f)
        n = int(z["n"])
        return [(z[f"v{i}"], z[f"f{i}"]) for i in range(n)]
    m = trimesh.load(mesh_path, force="mesh")
    coacd.set_log_level("error")
    parts = coacd.run_coacd(coacd.Mesh(m.vertices, m.faces), threshold=threshold, max_convex_hull=64, seed=1)
    out = [(np.asarray(v, float), np.asarray(fc, int)) for v, fc in parts]
    np.savez(f, n=len(out), **{f"v{i}": v for i, (v, _) in enumerate(out)}, **{f"f{i}": fc for i, (_, fc) in enumerate(out)})
    return out


def mesh_files(source):
    """The mesh files of an object source: a mesh file, or a folder of part meshes."""
    if os.path.isdir(source):
        return sorted(
            os.path.join(source, n) for n in os.listdir(source) if n.lower().endswith((".stl", ".obj", ".ply"))
        )
    return [source]


def build_model(hand_xml, pieces):
    spec = mujoco.MjSpec.from_file(hand_xml)
    spec.option.timestep = 0.004
    spec.option.gravity = [0, 0, 0]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.noslip_iterations = 2
    spec.option.impratio = 10
    # the hand's root body: the first under <worldbody> (`wrist` for the open and MANO hands, the
    # URDF's root link for a robot hand)
    root = spec.worldbody.first_body()
    root_name = root.name
    root.add_freejoint(name="hand_root")
    spec.worldbody.add_body(name="hand_mocap", mocap=True)
    weld = spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD, name1="hand_mocap", name2=root_name, objtype=mujoco.mjtObj.mjOBJ_BODY
    )
    # MjSpec's default weld data is not the XML default (its anchor is (0, 1, 0) m, 1 m from the
    # wrist, and a 1 N push then swings the hand by ~4 cm): set the XML one, anchor and relative
    # pose zero, relative quaternion identity, torque scale 1.
    weld.data = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]
    # MuJoCo's default weld (solref 0.02) lets the hand trail the mocap by ~4 mm while moving
    weld.solref = [0.004, 1.0]
    obj = spec.worldbody.add_body(name="object")
    obj.add_freejoint(name="object_root")
    for i, (v, f) in enumerate(pieces):
        spec.add_mesh(name=f"piece{i}", uservert=v.flatten().tolist(), userface=f.flatten().tolist())
        obj.add_geom(
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=f"piece{i}",
            condim=4,
            friction=[0.6, 0.02, 0.0001],
            density=1000.0,
        )
    m = spec.compile()
    # rescale the object's density so that it weighs MASS
    bid = m.body("object").id
    scale = MASS / m.body_mass[bid]
    for g in obj.geoms:
        g.density = 1000.0 * scale
    return spec.compile()


def quat(rot):
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(rot, float).flatten())
    return q


class Tester:
    def __init__(self, model, dof_names):
        self.m = model
        self.d = mujoco.MjData(model)
        self.hand_q = model.joint("hand_root").qposadr[0]
        self.obj_q = model.joint("object_root").qposadr[0]
        self.obj_b = model.body("object").id
        self.mocap = model.body("hand_mocap").mocapid[0]
        self.jadr = {n: model.joint(n).qposadr[0] for n in dof_names}
        self.act = {n: model.actuator(n).id for n in dof_names}
        self.hand_bodies = set(
            b for b in range(model.nbody) if b not in (0, self.obj_b) and model.body(b).name != "hand_mocap"
        )

    def set_targets(self, wrist_t, wrist_q, joints):
        self.d.mocap_pos[self.mocap] = wrist_t
        self.d.mocap_quat[self.mocap] = wrist_q
        for n, v in joints.items():
            self.d.ctrl[self.act[n]] = v

    def deepest_contact(self):
        deep = 0.0
        for i in range(self.d.ncon):
            c = self.d.contact[i]
            b1, b2 = self.m.geom_bodyid[c.geom1], self.m.geom_bodyid[c.geom2]
            if self.obj_b in (b1, b2) and (b1 in self.hand_bodies or b2 in self.hand_bodies):
                deep = max(deep, -c.dist)
        return deep

    def run(self, stages, direction):
        """One direction: returns (max displacement m, max rotation deg, pregrasp depth m)."""
        m, d = self.m, self.d
        mujoco.mj_resetData(m, d)
        pre, grasp, sq = stages
        d.qpos[self.obj_q : self.obj_q + 7] = [0, 0, 0, 1, 0, 0, 0]
        d.qpos[self.hand_q : self.hand_q + 3] = pre[0]
        d.qpos[self.hand_q + 3 : self.hand_q + 7] = pre[1]
        for n, v in pre[2].items():
            d.qpos[self.jadr[n]] = v
        self.set_targets(*pre)
        mujoco.mj_forward(m, d)
        depth = self.deepest_contact()
        for a, b in ((pre, grasp), (grasp, sq)):
            for k in range(1, 11):
                s = k / 10
                t = (1 - s) * a[0] + s * b[0]
                qq = slerp(a[1], b[1], s)
                self.set_targets(t, qq, {n: (1 - s) * a[2][n] + s * b[2][n] for n in a[2]})
                mujoco.mj_step(m, d, 10)
        # displacement and rotation are measured from the start pose (object at its origin)
        p_start = np.zeros(3)
        r_start = np.eye(3)
        d.xfrc_applied[self.obj_b, :3] = np.array(direction, float) * ACC * MASS
        worst_d, worst_a = 0.0, 0.0
        for _ in range(10):
            mujoco.mj_step(m, d, 50)
            p = d.xpos[self.obj_b]
            r = d.xmat[self.obj_b].reshape(3, 3)
            worst_d = max(worst_d, float(np.linalg.norm(p - p_start)))
            c = (np.trace(r_start.T @ r) - 1) / 2
            worst_a = max(worst_a, float(np.degrees(np.arccos(np.clip(c, -1, 1)))))
        d.xfrc_applied[self.obj_b] = 0
        return worst_d, worst_a, depth


def slerp(q0, q1, s):
    q0 = np.asarray(q0, float)
    q1 = np.asarray(q1, float)
    dot = float(np.dot(q0, q1))
    if dot < 0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        q = q0 + s * (q1 - q0)
        return q / np.linalg.norm(q)
    th = np.arccos(dot)
    return (np.sin((1 - s) * th) * q0 + np.sin(s * th) * q1) / np.sin(th)


def stage(rec):
    return (np.array(rec["wrist"]["translation"], float), quat(rec["wrist"]["rotation"]), dict(rec["joints"]))


def test_file(work):
    """The protocol on every grasp of one grasps file; returns the per-grasp records."""
    gpath, src, hand, cache, threshold = work
    gf = json.load(open(gpath))
    pieces = []
    for f in mesh_files(src):
        pieces += convex_pieces(f, cache, threshold)
    model = build_model(hand, pieces)
    tester = Tester(model, gf["hand"]["dof_names"])
    out = []
    for g in gf["grasps"]:
        st = (stage(g["pregrasp"]), stage(g), stage(g["squeeze"]))
        runs = [tester.run(st, dr) for dr in DIRS]
        depth = runs[0][2]
        disp = max(r[0] for r in runs)
        ang = max(r[1] for r in runs)
        ok_pre = depth <= 0.01
        out.append(
            {
                "file": gpath,
                "object": gf["object"]["name"],
                "rank": g["rank"],
                "held": bool(ok_pre and disp < 0.05 and ang < 15.0),
                "held_2cm": bool(ok_pre and disp < 0.02 and ang < 15.0),
                "max_displacement_m": disp,
                "max_rotation_deg": ang,
                "pregrasp_depth_m": depth,
                "per_direction_m": [r[0] for r in runs],
            }
        )
    return out


def report(sub):
    """Print one file's line and pass its records on."""
    if sub:
        print(
            f"{sub[0]['object']}: {sum(r['held'] for r in sub)}/{len(sub)} held "
            f"({sum(r['held_2cm'] for r in sub)} at 2 cm)",
            flush=True,
        )
    return sub


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("hand")
    ap.add_argument("grasps", nargs="+")
    ap.add_argument("--object", help="mesh file or part folder (default: the file's object.source)")
    ap.add_argument(
        "--gt",
        action="append",
        default=[],
        metavar="GRASPS=MESH",
        help="the mesh (or part folder) of one grasps file, e.g. the ground truth of a point cloud (repeatable)",
    )
    ap.add_argument("--out")
    ap.add_argument(
        "--coacd-threshold",
        type=float,
        default=0.02,
        help="CoACD concavity threshold (0.05 leaves hulls up to ~6 mm outside YCB surfaces; 0.02 about 2 mm)",
    )
    ap.add_argument("--cache", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".cache"))
    ap.add_argument("--jobs", type=int, default=1, help="grasp files tested in parallel (one process each)")
    a = ap.parse_args()
    gt = {}
    for item in a.gt:
        g, sep, m = item.partition("=")
        if not sep:
            sys.exit(f"--gt {item!r}: expected GRASPS=MESH")
        gt[os.path.realpath(g)] = m
    work = []
    for gpath in a.grasps:
        gf = json.load(open(gpath))
        if not gf.get("schema", "").startswith("dexgrasp.grasps/") or gf["schema"] < "dexgrasp.grasps/2":
            sys.exit(f"{gpath}: needs schema dexgrasp.grasps/2 (pregrasp and squeeze stages)")
        src = gt.get(os.path.realpath(gpath)) or a.object or gf["object"]["source"]
        if not os.path.exists(src):
            sys.exit(f"{gpath}: object source {src!r} not found; pass --object")
        work.append((gpath, src, a.hand, a.cache, a.coacd_threshold))
    results = []
    if a.jobs > 1:
        import multiprocessing

        with multiprocessing.Pool(a.jobs) as pool:
            per_file = pool.imap(test_file, work)
            for sub in per_file:
                results += report(sub)
    else:
        for w in work:
            results += report(test_file(w))
    n = len(results)
    held = sum(r["held"] for r in results)
    held2 = sum(r["held_2cm"] for r in results)
    summary = {
        "grasps": n,
        "held": held,
        "held_2cm": held2,
        "hold_rate": held / n if n else 0.0,
        "hold_rate_2cm": held2 / n if n else 0.0,
        "protocol": "DexGraspBench fc: no gravity, dt 4 ms, mu 0.6/0.02, 1 N (0.1 kg x 10 m/s^2) x 6 dirs, 2 s, < 5 cm and < 15 deg",
    }
    print(json.dumps(summary))
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w") as f:
            json.dump({"summary": summary, "grasps": results}, f, indent=1)
        os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
