#!/usr/bin/env python3
# Success per level (95 % Wilson intervals) and failure causes of an executions.jsonl;
# with more files, also "after": their lines replace the same queries of the first (a rerun of
# some queries, plan-bench --execute-queries).
#   experiments/scenes/exec_summary.py executions.jsonl [rerun/executions.jsonl ...]
import json, sys
from collections import Counter, defaultdict
base = [json.loads(l) for l in open(sys.argv[1])]
re = {}
for f in sys.argv[2:]:
    for l in open(f):
        r = json.loads(l); re[(r["image_id"], r["query_object"])] = r
def wilson(s, n, z=1.96):
    p = s / n; d = 1 + z*z/n; c = (p + z*z/(2*n))/d
    h = z*((p*(1-p)/n + z*z/(4*n*n))**0.5)/d
    return 100*(c-h), 100*(c+h)
cases = [("before" if re else "runs", base)]
if re:
    cases.append(("after", [re.get((r["image_id"], r["query_object"]), r) for r in base]))
for name, runs in cases:
    per = defaultdict(lambda: [0, 0]); why = Counter()
    for r in runs:
        ex = r["execution"]; per[r["difficulty"]][0] += ex["success"]; per[r["difficulty"]][1] += 1
        if not ex["success"]:
            o = ex["outcome"]
            for p in ["blocked: no usable grasp for", "target still covered by"]:
                if o.startswith(p): o = p + " ..."
            why[o] += 1
    tot = sum(v[0] for v in per.values()), sum(v[1] for v in per.values())
    print(f"{name}: {tot[0]}/{tot[1]}")
    for lvl in ["No-Occ", "Easy", "Medium", "Hard"]:
        s, n = per[lvl]; lo, hi = wilson(s, n)
        print(f"  {lvl}: {s}/{n} = {100*s/n:.1f} % ({lo:.1f}–{hi:.1f} %)")
    for o, n in why.most_common(): print(f"    {n} x {o}")
