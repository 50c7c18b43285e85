#!/usr/bin/env python3
"""Reference MANO linear blend skinning in numpy, independent of dexgrasp's Rust code.

    python3 tests/py/mano_lbs.py CASES.json OUT.json

CASES.json: {"file": "MANO_*.pkl or .npz", "cases": [{"betas": [10], "global_orient": [3],
"hand_pose": [45] or [ncomps], "use_pca": bool, "flat_hand_mean": bool, "transl": [3]}]}.
OUT.json: {"cases": [{"joints": [[3] x 16], "vertices": [[3] x 778]}]}.

The convention is smplx's MANO layer (smplx/body_models.py, smplx/lbs.py): the full pose is
global_orient + hand_pose, hand_pose = coeffs @ hands_components[:ncomps] with PCA, plus
hands_mean unless flat_hand_mean; v_shaped = v_template + shapedirs . betas;
J = J_regressor v_shaped; v_posed = v_shaped + posedirs . (R_1..15 - I); rigid transforms
along kintree_table; vertices = sum_j w_j G_j (v_posed - J_j) + transl.
"""
import json
import pickle
import sys

import numpy as np


class CscStandIn:
    """Unpickles scipy's csc_matrix without scipy (its state is a dict of arrays)."""

    def __setstate__(self, state):
        self.__dict__.update(state)

    def dense(self):
        rows, cols = self._shape
        out = np.zeros((rows, cols))
        for c in range(cols):
            for k in range(self.indptr[c], self.indptr[c + 1]):
                out[self.indices[k], c] = self.data[k]
        return out


class Unpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if name == "csc_matrix":
            return CscStandIn
        return super().find_class(module, name)


def load(path):
    if path.endswith(".npz"):
        return {k: v for k, v in np.load(path).items()}
    with open(path, "rb") as f:
        m = Unpickler(f, encoding="latin1").load()
    if isinstance(m["J_regressor"], CscStandIn):
        m["J_regressor"] = m["J_regressor"].dense()
    return m


def rodrigues(w):
    th = np.linalg.norm(w)
    if th < 1e-12:
        return np.eye(3)
    k = w / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def lbs(m, case):
    betas = np.array(case["betas"], float)
    hp = np.array(case["hand_pose"], float)
    if case["use_pca"]:
        hp = hp @ np.asarray(m["hands_components"])[: len(hp)]
    if not case["flat_hand_mean"]:
        hp = hp + np.asarray(m["hands_mean"])
    pose = np.concatenate([np.array(case["global_orient"], float), hp]).reshape(16, 3)
    sd = np.asarray(m["shapedirs"])[:, :, : len(betas)]
    v_shaped = np.asarray(m["v_template"]) + sd @ betas
    J = np.asarray(m["J_regressor"]) @ v_shaped
    R = np.array([rodrigues(p) for p in pose])
    pf = (R[1:] - np.eye(3)).reshape(-1)
    v_posed = v_shaped + np.asarray(m["posedirs"]) @ pf
    parents = np.asarray(m["kintree_table"])[0].astype(np.int64)
    G = np.zeros((16, 4, 4))
    for j in range(16):
        T = np.eye(4)
        T[:3, :3] = R[j]
        T[:3, 3] = J[j] - (J[parents[j]] if j > 0 else 0)
        G[j] = T if j == 0 else G[parents[j]] @ T
    joints = G[:, :3, 3].copy()
    A = G.copy()
    for j in range(16):
        A[j, :3, 3] = G[j, :3, 3] - G[j, :3, :3] @ J[j]
    W = np.asarray(m["weights"])
    T = np.einsum("vj,jab->vab", W, A)
    v = np.einsum("vab,vb->va", T[:, :3, :3], v_posed) + T[:, :3, 3]
    t = np.array(case["transl"], float)
    return joints + t, v + t


def main():
    spec = json.load(open(sys.argv[1]))
    m = load(spec["file"])
    out = []
    for c in spec["cases"]:
        j, v = lbs(m, c)
        out.append({"joints": j.tolist(), "vertices": v.tolist()})
    json.dump({"cases": out}, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
