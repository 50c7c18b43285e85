#!/usr/bin/env bash
# Unlabelled copies of the held-out YCB test clouds with a part request (issue 11's segmenter
# figures; whole-object requests need no labels): the complete 8k-point clouds of
# ycb_cloud_test.txt and, when make_partial.sh has run, the one-view partial clouds of
# ycb_partial_test.txt, each written without its `label` column
# to objects/unlabelled/<name>.ply (a view's camera sidecar copied beside it), and the set files ycb_unlabelled_test.txt /
# ycb_partial_unlabelled_test.txt beside this script (same requests, metrics against the
# meshes: gt=). `grasp` then predicts the parts with the segmenter.
#   experiments/sets/make_unlabelled.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$root/objects/unlabelled"
python3 - "$here" "$root" <<'PY'
import os, sys
here, root = sys.argv[1], sys.argv[2]
def strip(src, dst):
    with open(src) as f:
        lines = f.read().split("\n")
    end = lines.index("end_header")
    props = [l for l in lines[:end] if l.startswith("property")]
    col = [i for i, l in enumerate(props) if l.split()[-1] == "label"]
    if lines[0] != "ply" or "format ascii 1.0" not in lines[1] or len(col) != 1:
        sys.exit(f"{src}: expected an ASCII PLY with one label property")
    col = col[0]
    head = [l for l in lines[:end] if l != props[col]] + ["end_header"]
    body = []
    for l in lines[end + 1:]:
        if l.strip():
            v = l.split()
            body.append(" ".join(v[:col] + v[col + 1:]))
    tmp = dst + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(head + body) + "\n")
    os.replace(tmp, dst)
for src_set, dst_set in [("ycb_cloud_test.txt", "ycb_unlabelled_test.txt"),
                         ("ycb_partial_test.txt", "ycb_partial_unlabelled_test.txt")]:
    out = [f"# The part requests of {src_set}, without labels (make_unlabelled.sh; nothing is tuned on these)."]
    for line in open(os.path.join(here, src_set)):
        t = line.split()
        # whole-object requests need no labels: only the part requests
        if not t or t[0].startswith("#") or len(t) < 2 or t[1] == "-" or t[1].startswith("gt="):
            continue
        src = os.path.normpath(os.path.join(here, t[0]))
        if not os.path.exists(src):
            print(f"skipping {dst_set}: {src} is missing (run make_partial.sh first)")
            out = None
            break
        name = os.path.basename(os.path.dirname(src)) if os.path.basename(src) == "view.ply" else os.path.splitext(os.path.basename(src))[0]
        if src_set.startswith("ycb_partial"):
            name += "_view"
        dst = os.path.join(root, "objects", "unlabelled", name + ".ply")
        strip(src, dst)
        # a one-view cloud keeps its camera: its unseen side is modelled as the labelled one's
        cam = src[: -len(".ply")] + ".camera.json"
        if os.path.exists(cam):
            with open(cam) as f, open(dst[: -len(".ply")] + ".camera.json", "w") as g:
                g.write(f.read())
        out.append(" ".join([f"../../objects/unlabelled/{name}.ply"] + t[1:]))
    if out:
        with open(os.path.join(here, dst_set), "w") as f:
            f.write("\n".join(out) + "\n")
        print(f"wrote {dst_set} ({len(out) - 1} clouds)")
PY
