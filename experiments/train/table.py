#!/usr/bin/env python3
"""Print the proposer comparison table from the bench folders of compare.sh."""
import json, os, sys

out = sys.argv[1]
rows = [("hull", "hull"), ("cvae_refine", "CVAE + refine"), ("diffusion_refine", "diffusion + refine"),
        ("cvae_raw", "CVAE raw"), ("diffusion_raw", "diffusion raw")]
# any other bench folder (views.sh's) gets a row under its own name
known = {d for d, _ in rows}
rows += [(d, d) for d in sorted(os.listdir(out))
         if d not in known and os.path.exists(os.path.join(out, d, "summary.json"))]
print("| starts | anneal it. | delivered | hold (articulated) | hold 2 cm | holding grasps/s | "
      "median pen. (mm) | pen. depth (mm) | intersection (cm³) | sim. displ. (cm) | part acc. | "
      "≥3 digits & ≥80 % on part | entropy (per object) | entropy (pooled) | joint std (rad) |")
print("|" + "---|" * 15)
for d, name in rows:
    f = os.path.join(out, d, "summary.json")
    if not os.path.exists(f):
        continue
    s = json.load(open(f))
    pct = lambda v: "n/a" if v is None else f"{100 * v:.1f} %"
    for k in ("penetration_mm_median", "penetration_depth_mm_mean", "intersection_volume_cm3_mean"):
        s[k] = float("nan") if s.get(k) is None else s[k]
    hold = s.get("sim_success_rate")
    hgs = s["grasps_per_second"] * (hold or 0.0)
    print(f"| {name} | {s.get('anneal_iterations')} | {100 * s['delivered']:.1f} % | {pct(hold)} | "
          f"{pct(s.get('sim_success_rate_2cm'))} | {hgs:.2f} | {s['penetration_mm_median']:.2f} | "
          f"{s['penetration_depth_mm_mean']:.2f} | {s['intersection_volume_cm3_mean']:.3f} | "
          f"{'n/a' if s.get('sim_displacement_cm_mean') is None else '%.2f' % s['sim_displacement_cm_mean']} | "
          f"{pct(s.get('part_accuracy'))} | {100 * s['share_3_fingers_and_target_80']:.1f} % | "
          f"{s['diversity_entropy']:.2f} | "
          f"{'n/a' if s.get('diversity_entropy_pooled') is None else '%.2f' % s['diversity_entropy_pooled']} | "
          f"{s['joint_std_rad']:.3f} |")
