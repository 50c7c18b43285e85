#!/usr/bin/env python3
"""How often each kind of candidate holds in MuJoCo, and what a fill order returns.

    experiments/mujoco/run_set.sh BIN experiments/sets/fill_dev.txt OUT 256 3 \
        --config experiments/hold/all_candidates.json
    python3 experiments/hold/fill_order.py OUT [NUM]

The run asks for 256 grasps at a budget of one candidate each, so every valid candidate of
the first 256 comes back with its metrics and is put through MuJoCo. This script prints

1. MuJoCo's hold rate per kind of candidate: predicted to hold (`metrics.holds`); settled but
   failed the rapier hold test after holding N push directions (`metrics.hold_directions`);
   passed the load check but not the settle check, by how far past the settle threshold it
   moved (`max(settle_mm / 5, settle_deg / 10)`); failed the load check;
2. per object, what a request for NUM grasps (default 16) at the default budget of 16 NUM
   candidates would return under the driver's rounds (`optim::driver`: the first round
   NUM candidates, then as many as the yield so far says are needed, 1.2 x), ordered by the
   current rule (`FILL_MIN_DIRECTIONS`) and by the rule before it (settled first, then by
   energy), with how many of those held in MuJoCo.
"""
import glob
import json
import math
import os
import sys
from collections import defaultdict

d = sys.argv[1]
num = int(sys.argv[2]) if len(sys.argv) > 2 else 16
SETTLE_MM, SETTLE_DEG, MAX_LR, MIN_DIRS = 5.0, 10.0, 0.15, 2
mj = json.load(open(os.path.join(d, "mujoco_hold.json")))["grasps"]
held = {(os.path.basename(g["file"])[:-5], g["rank"]): g["held"] for g in mj}


def settled(m):
    return m.get("settle_mm") is not None and m["settle_mm"] <= SETTLE_MM and m["settle_deg"] <= SETTLE_DEG


def kind(m):
    if m["holds"]:
        return "predicted to hold"
    if m.get("hold_directions") is not None:
        return f"settled, failed the hold test after {m['hold_directions']} directions"
    if m.get("settle_mm") is not None:
        past = max(m["settle_mm"] / SETTLE_MM, m["settle_deg"] / SETTLE_DEG)
        return "load check, not settled, " + ("< 1.5x" if past < 1.5 else "1.5-3x" if past < 3 else ">= 3x") + " the threshold"
    return "failed the load check"


def before(g):
    m = g["metrics"]
    return (not m["holds"], not settled(m), m["load_residual"] > MAX_LR, g["energy"], g["candidate"])


def now(g):
    m = g["metrics"]
    dirs = m.get("hold_directions") or 0
    if m["holds"]:
        group = 0
    elif settled(m) and dirs >= MIN_DIRS:
        group = 1
    elif not settled(m) and m["load_residual"] <= MAX_LR:
        group = 2
    elif settled(m):
        group = 3
    else:
        group = 4
    return (group, -dirs, g["energy"], g["candidate"])


files = []
for f in sorted(glob.glob(os.path.join(d, "*.json"))):
    name = os.path.basename(f)[:-5]
    if "." in name or name in ("mujoco_hold", "requests"):
        continue
    gs = json.load(open(f))["grasps"]
    for r, g in enumerate(gs):
        g["mj"] = held[(name, r)]
    files.append((name, gs))

rate = defaultdict(lambda: [0, 0])
for _, gs in files:
    for g in gs:
        k = kind(g["metrics"])
        rate[k][0] += g["mj"]
        rate[k][1] += 1
print("| candidate | held in MuJoCo |\n|---|---|")
for k in sorted(rate):
    h, n = rate[k]
    print(f"| {k} | {h} / {n} ({100 * h / n:.0f} %) |")

print(f"\n| object | candidates tried | valid | predicted to hold | returned, held (before) | returned, held (now) |\n|---|---|---|---|---|---|")
tot = [0, 0, 0]
for name, gs in files:
    byc = {g["candidate"]: g for g in gs}
    mx, start, nh = 16 * num, 0, 0
    while nh < num and start < mx:
        size = num if start == 0 else math.ceil((num - nh) / max(nh / start, 0.2) * 1.2)
        end = min(start + max(size, 1), mx)
        nh += sum(1 for c in range(start, end) if c in byc and byc[c]["metrics"]["holds"])
        start = end
    pool = [byc[c] for c in range(start) if c in byc]
    b = sum(g["mj"] for g in sorted(pool, key=before)[:num])
    a = sum(g["mj"] for g in sorted(pool, key=now)[:num])
    n = min(num, len(pool))
    tot[0] += n
    tot[1] += b
    tot[2] += a
    print(f"| {name} | {start} | {len(pool)} | {sum(g['metrics']['holds'] for g in pool)} | {b} / {n} | {a} / {n} |")
print(f"| all | | | | {tot[1]} / {tot[0]} | {tot[2]} / {tot[0]} |")
