#!/usr/bin/env python3
"""The per-hand table of experiments/hands/run.sh: for each hand folder (run_set.sh's output)
the figures of experiments/mujoco/summarize.py, grasps/s from the grasps files' own timing
(grasps delivered over the summed `timing.total_s`, synthesis only), and the ratio of each
hand's grasps/s to the first hand's (same script, same machine).

    python3 experiments/hands/table.py OUT HAND [HAND ...]
"""
import glob
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    out, hands = sys.argv[1], sys.argv[2:]
    rows = []
    for h in hands:
        d = os.path.join(out, h)
        fig = json.loads(subprocess.check_output([sys.executable, os.path.join(HERE, "..", "mujoco", "summarize.py"), d]))
        secs = grasps = 0
        name = None
        for f in glob.glob(os.path.join(d, "*.json")):
            if f.endswith(("mujoco_hold.json", "requests.json")) or ".eval_" in os.path.basename(f):
                continue
            g = json.load(open(f))
            secs += g["timing"]["total_s"]
            grasps += len(g["grasps"])
            name = g["hand"]["name"]
        rows.append((h, name, fig, grasps / secs if secs else 0.0))
    base = rows[0][3] or 1.0
    print("| hand | delivered | hold (MuJoCo, 5 cm) | median max penetration | ≥ 3 digits & ≥ 80 % on part | grasps/s | × first |")
    print("|---|---|---|---|---|---|---|")
    for h, name, f, gps in rows:
        print(
            f"| {h} (`{name}`) | {100 * f['delivered']:.1f} % | {100 * f['hold_rate']:.1f} % | "
            f"{f['median_max_penetration_mm']:.2f} mm | {100 * f['digits3_part80']:.1f} % | {gps:.2f} | {gps / base:.2f} |"
        )


if __name__ == "__main__":
    main()
