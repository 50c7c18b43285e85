#!/usr/bin/env python3
"""Write the fuzz targets' seed corpus (fuzz/corpus/<target>/): small valid inputs of every
format the program reads (src/fuzzing.rs lists the targets), made here or copied from the
repository. Deterministic; rerun after a format changes:

    python3 experiments/fuzz/make_corpus.py [BIN]

BIN (default target/release/dexgrasp) writes the grasps.json and scene seeds."""
import json, os, shutil, struct, subprocess, sys, tempfile, zlib
import numpy as np

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(root, "fuzz", "corpus")
binary = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "target", "release", "dexgrasp")

V = np.array([[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0, 0, 0.05]], dtype=float)
F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]


def put(target, name, data):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def normals(v, f):
    n = np.zeros_like(v)
    for a, b, c in f:
        n[[a, b, c]] += np.cross(v[b] - v[a], v[c] - v[a])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


# PLY: ascii mesh, binary mesh, ascii labelled cloud with normals
hdr = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
put("ply", "mesh_ascii.ply", hdr + "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    + "".join(f"{x} {y} {z}\n" for x, y, z in V) + "".join(f"3 {a} {b} {c}\n" for a, b, c in F))
b = ("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
     "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n").encode()
b += b"".join(struct.pack("<3f", *p) for p in V) + b"".join(struct.pack("<B3i", 3, *t) for t in F)
put("ply", "mesh_binary.ply", b)
N = normals(V, F)
put("ply", "cloud_ascii.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty int label\nend_header\n"
    + "".join(f"{p[0]} {p[1]} {p[2]} {n[0]:.4f} {n[1]:.4f} {n[2]:.4f} {i % 2}\n" for i, (p, n) in enumerate(zip(V, N))))
# OBJ
put("obj", "tetra.obj", "# tetrahedron\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in V)
    + "vn 0 0 1\n" + "".join(f"f {a + 1}//1 {b + 1}//1 {c + 1}//1\n" for a, b, c in F))
# STL: ascii and binary
s = "solid t\n"
for t in F:
    s += " facet normal 0 0 0\n  outer loop\n" + "".join(f"   vertex {V[i][0]} {V[i][1]} {V[i][2]}\n" for i in t) + "  endloop\n endfacet\n"
put("stl", "tetra_ascii.stl", s + "endsolid t\n")
put("stl", "tetra_binary.stl", b"\0" * 80 + struct.pack("<I", 4) + b"".join(
    struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in t) + b"\0\0" for t in F))
# NPY: f64 N×3, f32 N×4 (label last)
for name, arr in [("xyz_f64.npy", V.astype("<f8")), ("xyzl_f32.npy", np.hstack([V, [[0], [1], [1], [0]]]).astype("<f4"))]:
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, name)
        np.save(p, arr)
        put("npy", name, open(p, "rb").read())
# PCD: ascii and binary, as ROS / Open3D write them
ph = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n"
put("pcd", "ascii.pcd", ph + "DATA ascii\n" + "".join(f"{x} {y} {z}\n" for x, y, z in V))
put("pcd", "binary.pcd", (ph + "DATA binary\n").encode() + b"".join(struct.pack("<3f", *p) for p in V))
# XYZ
put("xyz", "points.xyz", "".join(f"{x} {y} {z}\n" for x, y, z in V))
# parts sidecars: regions (meshes) and labels (clouds)
put("parts", "regions.parts.json", json.dumps({"default": "body", "regions": [{"part": "handle", "min": [0.04, -1, -1], "max": [1, 1, 1]}]}))
shutil.copy(os.path.join(root, "objects", "clouds", "mug_04.parts.json"), os.path.join(out, "parts", "labels.parts.json"))
# hand, config, set
put("hand", "dexhand.json", open(os.path.join(root, "hand_models", "dexhand.json"), "rb").read())
put("config", "weights.json", json.dumps({"weights": {"cone": 1.0}, "validity": {"max_penetration_mm": 5.0}}))
put("config", "stages.json", json.dumps({"energy": {"rank_eps": 0.01}, "anneal": {"iterations": 200}, "stages": {"touch_iterations": 20}}))
put("set", "set.txt", "# objects\n../objects/procedural/mug_00 handle\nmesh.stl - gt=mesh.stl\n")


# PNG: 16-bit depth and 8-bit mask, written by hand (zlib + chunks)
def png(w, h, bits, rows):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + r for r in rows)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


put("png", "depth16.png", png(4, 3, 16, [b"".join(struct.pack(">H", 400 + 10 * (x + y)) for x in range(4)) for y in range(3)]))
put("png", "mask8.png", png(4, 3, 8, [bytes([255 if x > 1 else 0 for x in range(4)]) for y in range(3)]))
# safetensors: a small file in the layout our dataset units use (JSON header, f32 data)
data = V.astype("<f4").tobytes()
header = json.dumps({"cloud": {"dtype": "F32", "shape": [4, 3], "data_offsets": [0, len(data)]}, "__metadata__": {"object": "tetra"}}).encode()
put("safetensors", "small.safetensors", struct.pack("<Q", len(header)) + header + data)
# grasps.json and a scene (scene.json, gt.json) from the binary
if os.path.exists(binary):
    with tempfile.TemporaryDirectory() as d:
        g = os.path.join(d, "g.json")
        subprocess.run([binary, "grasp", "--num", "1", "--seed", "1", "--out", g], check=True, capture_output=True)
        put("grasps", "demo.json", open(g, "rb").read())
        sset = os.path.join(d, "set.txt")
        with open(sset, "w") as f:
            f.write(os.path.join(root, "objects", "procedural", "bottle_00") + "\n" + os.path.join(root, "objects", "procedural", "mug_00") + "\n")
        subprocess.run([binary, "scene", "generate", "--set", sset, "--num-scenes", "1", "--count", "3", "--seed", "2", "--out", os.path.join(d, "s")], check=True, capture_output=True)
        for n in ["scene.json", "gt.json"]:
            put(n.split(".")[0] if n == "scene.json" else "gt", n, open(os.path.join(d, "s", "00000", n), "rb").read())
else:
    print(f"{binary} not found: grasps, scene and gt seeds not written", file=sys.stderr)
for t in sorted(os.listdir(out)):
    print(t, len(os.listdir(os.path.join(out, t))))
