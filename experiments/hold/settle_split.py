#!/usr/bin/env python3
"""MuJoCo hold rate of a run_set.sh folder split by what the synthesis predicted.

    python3 experiments/hold/settle_split.py DIR [SETTLE_DIR]

DIR: a run_set.sh folder (grasps files + mujoco_hold.json). Prints held / grasps per tier:
'hold' (metrics.holds), 'unsettled' (passed the load check, failed the settle check) and
'noload' (failed the load check), and per load-residual band. With SETTLE_DIR (one
<object>.txt per grasps file from examples/settle_split.rs: rank, settle mm, settle deg),
also the split by settle thresholds for grasps made without the settle check.
"""
import glob
import json
import os
import sys
from collections import Counter

d = sys.argv[1]
sdir = sys.argv[2] if len(sys.argv) > 2 else None
mj = json.load(open(os.path.join(d, "mujoco_hold.json")))["grasps"]
held = {(os.path.basename(g["file"])[:-5], g["rank"]): g["held"] for g in mj}
rows = []
for f in sorted(glob.glob(os.path.join(d, "*.json"))):
    name = os.path.basename(f)[:-5]
    if "." in name or name in ("mujoco_hold", "requests"):
        continue
    for rank, g in enumerate(json.load(open(f))["grasps"]):
        m = g["metrics"]
        tier = "hold" if m["holds"] else ("unsettled" if "settle_mm" in m else "noload")
        settle = (m.get("settle_mm"), m.get("settle_deg"))
        if sdir:
            r, mm, deg = open(os.path.join(sdir, name + ".txt")).read().split("\n")[rank].split()
            settle = (float(mm), float(deg))
        rows.append((name, tier, m["load_residual"], settle, held[(name, rank)]))


def line(label, sel):
    n = len(sel)
    h = sum(r[4] for r in sel)
    print(f"{label}: {h}/{n} held" + (f" ({100 * h / n:.1f} %)" if n else ""))


line("all", rows)
for t in ["hold", "unsettled", "noload"]:
    line(f"tier {t}", [r for r in rows if r[1] == t])
for lo, hi in [(0, 0.07), (0.07, 0.15), (0.15, 0.3), (0.3, 9)]:
    line(f"load residual ({lo}, {hi}]", [r for r in rows if lo < r[2] <= hi or (lo == 0 and r[2] == 0)])
if sdir:
    for mm, deg in [(3, 1e9), (5, 10), (8, 10), (1e9, 15), (1e9, 1e9)]:
        ok = [r for r in rows if r[3][0] <= mm and r[3][1] <= deg]
        bad = [r for r in rows if not (r[3][0] <= mm and r[3][1] <= deg)]
        line(f"settled <= {mm:g} mm, <= {deg:g} deg", ok)
        line(f"  not settled", bad)
    for lc in [True, False]:
        for st in [True, False]:
            sel = [r for r in rows if (r[2] <= 0.07) == lc and (r[3][0] <= 5 and r[3][1] <= 10) == st]
            line(f"load check (0.07) {lc}, settled (5 mm, 10 deg) {st}", sel)
per = Counter()
for r in rows:
    per[(r[0], r[4])] += 1
print("; ".join(f"{n} {per[(n, True)]}/{per[(n, True)] + per[(n, False)]}" for n in sorted({r[0] for r in rows})))
