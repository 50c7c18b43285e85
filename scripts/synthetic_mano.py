#!/usr/bin/env python3
"""Write synthetic hand model files in MANO's layout (never the licensed MANO data).

    python3 scripts/synthetic_mano.py --seed 1 --out DIR

writes
- DIR/MANO_RIGHT.pkl: pickle protocol 0, J_regressor as a scipy.sparse csc_matrix
  (the layout of the chumpy-free file that smplx's tools/clean_ch.py writes);
- DIR/MANO_LEFT.pkl: the mirrored (x -> -x) hand, pickle protocol 4;
- DIR/MANO_RIGHT.npz: the right hand's arrays, J_regressor dense, deflate-compressed;
- DIR/MANO_RIGHT_p5.pkl: the right hand again, pickle protocol 5 (numpy's _frombuffer).

Same array names, shapes and dtypes as MANO 1.2: v_template (778, 3), f (1538, 3) uint32,
J_regressor (16, 778), J (16, 3), kintree_table (2, 16), weights (778, 16),
shapedirs (778, 3, 10), posedirs (778, 3, 135), hands_components (45, 45), hands_mean (45,),
hands_coeffs (1554, 45), bs_style, bs_type. The numbers are random (seeded): the template is
sampled on the surfaces of our own open hand (hand_models/dexhand.json, CC0), skinning
weights tie each vertex to its link's joint and that joint's parent, J_regressor averages
random vertices near each rest joint, shape directions are random linear stretches,
pose correctives small noise, the PCA basis a random rotation. Needs numpy only: scipy's
csc_matrix is written under its own module path by a stand-in class.
"""
import argparse
import json
import os
import pickle
import sys
import types

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HAND = os.path.join(HERE, "..", "hand_models", "dexhand.json")
NV, NF = 778, 1538


def stand_in_csc(module):
    """A class pickled as `module.csc_matrix` (scipy's path), state a dict like scipy's."""
    mod = types.ModuleType(module)
    cls = type("csc_matrix", (), {"__module__": module})
    mod.csc_matrix = cls
    parts = module.split(".")
    for i in range(1, len(parts) + 1):
        name = ".".join(parts[:i])
        sys.modules.setdefault(name, types.ModuleType(name))
    sys.modules[module] = mod
    for i in range(1, len(parts)):
        setattr(sys.modules[".".join(parts[:i])], parts[i], sys.modules[".".join(parts[: i + 1])])
    return cls


def to_csc(dense, cls):
    rows, cols = dense.shape
    data, indices, indptr = [], [], [0]
    for c in range(cols):
        nz = np.nonzero(dense[:, c])[0]
        data.extend(dense[nz, c])
        indices.extend(nz)
        indptr.append(len(data))
    m = cls.__new__(cls)
    m.__dict__.update(
        {
            "_shape": (rows, cols),
            "maxprint": 50,
            "data": np.array(data, dtype=np.float64),
            "indices": np.array(indices, dtype=np.int32),
            "indptr": np.array(indptr, dtype=np.int32),
        }
    )
    return m


def sample_surface(shape, n, rng):
    """n points on a capsule or rounded box surface (joint frame)."""
    if "capsule" in shape:
        c = shape["capsule"]
        a, b, r = np.array(c["a"], float), np.array(c["b"], float), c["radius"]
        ax = b - a
        length = np.linalg.norm(ax)
        u = ax / length
        t = np.cross(u, [0.3, 0.5, 0.8])
        t /= np.linalg.norm(t)
        w = np.cross(u, t)
        s = rng.uniform(-0.5 * r, length + 0.5 * r, n)
        phi = rng.uniform(0, 2 * np.pi, n)
        d = np.outer(np.cos(phi), t) + np.outer(np.sin(phi), w)
        core = a + np.outer(np.clip(s, 0, length), u)
        out = d * r
        cap = (s < 0) | (s > length)
        # caps: tilt toward the axis end
        h = np.where(s < 0, s, s - length)
        out[cap] = (d[cap] * np.sqrt(np.maximum(r * r - h[cap] ** 2, 0))[:, None]) + np.outer(h[cap], u)
        return core + out
    c = shape["rounded_box"]
    center, half, r = np.array(c["center"], float), np.array(c["half_extents"], float), c["radius"]
    p = rng.uniform(-1, 1, (n, 3))
    k = rng.integers(0, 3, n)
    p[np.arange(n), k] = np.sign(rng.uniform(-1, 1, n))
    core = p * half
    normal = np.zeros((n, 3))
    normal[np.arange(n), k] = p[np.arange(n), k]
    return center + core + normal * r


def build(seed):
    rng = np.random.default_rng(seed)
    hand = json.load(open(HAND))
    names = [j["name"] for j in hand["joints"]]
    parent = [-1 if j["parent"] is None else names.index(j["parent"]) for j in hand["joints"]]
    rest = np.zeros((16, 3))
    for i, j in enumerate(hand["joints"]):
        rest[i] = (rest[parent[i]] if parent[i] >= 0 else 0) + np.array(j["origin"], float)
    links = hand["links"]
    counts = [NV - 37 * (len(links) - 1)] + [37] * (len(links) - 1)
    verts, owner = [], []
    for link, n in zip(links, counts):
        j = names.index(link["joint"])
        verts.append(rest[j] + sample_surface(link["shape"], n, rng))
        owner += [j] * n
    v = np.concatenate(verts) + rng.normal(0, 5e-4, (NV, 3))
    owner = np.array(owner)
    weights = np.zeros((NV, 16))
    for i, j in enumerate(owner):
        if parent[j] < 0:
            weights[i, j] = 1.0
        else:
            a = rng.uniform(0.7, 1.0)
            weights[i, j] = a
            weights[i, parent[j]] = 1.0 - a
    jreg = np.zeros((16, NV))
    for j in range(16):
        d = np.linalg.norm(v - rest[j], axis=1)
        near = np.argsort(d)[:12]
        w = rng.uniform(0.5, 1.5, len(near))
        jreg[j, near] = w / w.sum()
    shapedirs = np.zeros((NV, 3, 10))
    for k in range(10):
        a = rng.normal(0, 0.02, (3, 3))
        shapedirs[:, :, k] = (v - rest[0]) @ a.T + rng.normal(0, 2e-4, (NV, 3))
    posedirs = rng.normal(0, 3e-4, (NV, 3, 135))
    q, _ = np.linalg.qr(rng.normal(size=(45, 45)))
    kintree = np.array([[4294967295] + parent[1:], list(range(16))], dtype=np.int64)
    return {
        "v_template": v,
        "f": rng.integers(0, NV, (NF, 3)).astype(np.uint32),
        "J_regressor": jreg,
        "J": jreg @ v,
        "kintree_table": kintree,
        "weights": weights,
        "shapedirs": shapedirs,
        "posedirs": posedirs,
        "hands_components": q,
        "hands_mean": rng.normal(0, 0.1, 45),
        "hands_coeffs": rng.normal(0, 0.3, (1554, 45)),
        "bs_style": "lbs",
        "bs_type": "lrotmin",
    }


def mirrored(m):
    m = dict(m)
    m["v_template"] = m["v_template"] * [-1, 1, 1]
    sd = m["shapedirs"].copy()
    sd[:, 0, :] *= -1
    m["shapedirs"] = sd
    m["J"] = m["J_regressor"] @ m["v_template"]
    m["f"] = m["f"][:, [0, 2, 1]].copy()
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    right = build(a.seed)
    left = mirrored(right)
    for name, model, proto, module in [
        ("MANO_RIGHT.pkl", right, 0, "scipy.sparse.csc"),
        ("MANO_LEFT.pkl", left, 4, "scipy.sparse._csc"),
        ("MANO_RIGHT_p5.pkl", right, 5, "scipy.sparse._csc"),
    ]:
        m = dict(model)
        m["J_regressor"] = to_csc(m["J_regressor"], stand_in_csc(module))
        with open(os.path.join(a.out, name), "wb") as f:
            pickle.dump(m, f, protocol=proto)
    np.savez_compressed(os.path.join(a.out, "MANO_RIGHT.npz"), **right)


if __name__ == "__main__":
    main()
