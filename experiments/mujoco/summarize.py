#!/usr/bin/env python3
"""Issue 9's figures for one run_set.sh folder: MuJoCo hold rate (5 cm and 2 cm), delivered,
median max penetration at the grasp, grasps with >= 3 digits and >= 80 % of contacts on the
part (from the grasps' own metrics: a cloud's labels), and the hold rate split by dexgrasp's
own prediction (metrics.holds: the load, settle and hold checks). Where compare_rapier.sh has
run, also the part accuracy and the digits-and-part share evaluated on the mesh
(`*_mesh`: a cloud's gt= mesh and its true parts). Delivered counts every
request of the run (run_set.sh writes them to OUT/requests.json: an object that wrote no grasps
file still asked for NUM); without that file, only the objects that wrote a file.

    python3 experiments/mujoco/summarize.py OUT [--markdown]
"""
import glob
import json
import os
import sys
from statistics import median


def main():
    out = sys.argv[1]
    hold = json.load(open(os.path.join(out, "mujoco_hold.json")))
    # keyed by file name: hold.py records the paths it was given (absolute or relative)
    res = {(os.path.basename(r["file"]), r["rank"]): r for r in hold["grasps"]}
    req = got = 0
    pens, good, split = [], 0, {True: [0, 0], False: [0, 0]}
    gt = [0, 0.0, 0]  # grasps evaluated on the mesh, their part accuracy sum, digits & part
    per_object = []
    requests = None
    if os.path.exists(os.path.join(out, "requests.json")):
        requests = json.load(open(os.path.join(out, "requests.json")))
    for f in sorted(glob.glob(os.path.join(out, "*.json"))):
        if f.endswith(("mujoco_hold.json", "requests.json")) or ".eval_" in os.path.basename(f):
            continue
        g = json.load(open(f))
        req += g["num_requested"]
        got += len(g["grasps"])
        held = 0
        for gr in g["grasps"]:
            m = gr["metrics"]
            pens.append(m["max_penetration_mm"])
            good += m["fingers_in_contact"] >= 3 and m["target_share"] >= 0.8
            r = res[(os.path.basename(f), gr["rank"])]
            split[m["holds"]][0] += 1
            split[m["holds"]][1] += r["held"]
            held += r["held"]
        # named as run_set.sh named the file (one-view clouds are all objects called `view`)
        per_object.append((os.path.basename(f)[: -len(".json")], len(g["grasps"]), g["num_requested"], held))
        # against the ground truth (compare_rapier.sh's `eval` files: a cloud's grasps
        # evaluated on its gt= mesh, whose parts are the true ones)
        ev = f[: -len(".json")] + ".eval_rapier.json"
        if os.path.exists(ev):
            for e in json.load(open(ev))["grasps"]:
                x = e["eval"]
                gt[0] += 1
                gt[1] += x["part_accuracy"]
                gt[2] += x["fingers_in_contact"] >= 3 and x["part_accuracy"] >= 0.8
    if requests is not None:
        written = {name for name, _, _, _ in per_object}
        for name in requests["objects"]:
            if name not in written:
                per_object.append((name, 0, requests["num"], 0))
        req = requests["num"] * len(requests["objects"])
    s = hold["summary"]
    n = max(got, 1)
    fig = {
        "grasps": got,
        "hold_rate": s["hold_rate"],
        "hold_rate_2cm": s["hold_rate_2cm"],
        "delivered": got / max(req, 1),
        "median_max_penetration_mm": median(pens) if pens else None,
        "digits3_part80": good / n,
        "hold_rate_predicted": split[True][1] / max(split[True][0], 1),
        "grasps_predicted": split[True][0],
        "hold_rate_not_predicted": split[False][1] / max(split[False][0], 1),
        "grasps_not_predicted": split[False][0],
    }
    if gt[0]:
        fig["part_accuracy_mesh"] = gt[1] / gt[0]
        fig["digits3_part80_mesh"] = gt[2] / gt[0]
    print(json.dumps(fig, indent=1))
    if "--markdown" in sys.argv:
        print("| object | delivered | held (5 cm) |\n|---|---|---|")
        for name, k, r, h in per_object:
            print(f"| {name} | {k}/{r} | {h}/{k} |")


if __name__ == "__main__":
    main()
