#!/usr/bin/env python3
"""`dataset generate` over 1000 objects, killed (SIGKILL) at 5 random points and resumed,
against one uninterrupted run of the same settings.

    python3 experiments/dataset/kill_resume.py BIN OUT [--objects 1000] [--kills 5] [--seed 1]

The objects are procedural (`dexgrasp objects generate --seed 11`, 8 categories; seed 7
makes the committed library, whose test instances are held out), one unit per object,
with a cheap synthesis (60 annealing iterations, 2 candidates per grasp asked, 256 cloud
points): the run is about the bookkeeping, not the grasps. The kill times are drawn
(seeded) over the reference run's wall time. Writes OUT/kill_resume.json and prints a
Markdown table: per run segment its units on disk at start and end, whether it was
killed, and its peak RSS (wait4's ru_maxrss); then the unit count, duplicates, temporary
files left, and whether every file (units and manifest.json) equals the uninterrupted
run's (SHA-256 over the sorted files).
"""
import argparse
import hashlib
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time


def units_on_disk(out):
    d = os.path.join(out, "units")
    if not os.path.isdir(d):
        return 0, 0
    names = os.listdir(d)
    real = [n for n in names if n.endswith(".safetensors") and not n.startswith(".")]
    return len(real), len(names) - len(real)


def checksum(out):
    h = hashlib.sha256()
    files = ["manifest.json"] + sorted(
        os.path.join("units", n) for n in os.listdir(os.path.join(out, "units")) if not n.startswith(".")
    )
    for f in files:
        h.update(f.encode())
        with open(os.path.join(out, f), "rb") as fh:
            h.update(hashlib.sha256(fh.read()).digest())
    return h.hexdigest()


def run(cmd, kill_after=None):
    """Run cmd; SIGKILL it after kill_after seconds if given. (killed, seconds, peak RSS MiB)."""
    t0 = time.time()
    log = tempfile.TemporaryFile()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=log)
    killed = False
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid != 0:
            break
        if kill_after is not None and not killed and time.time() - t0 > kill_after:
            os.kill(p.pid, signal.SIGKILL)
            killed = True
        time.sleep(0.02)
    p.returncode = os.waitstatus_to_exitcode(status)
    log.seek(0)
    err = log.read().decode(errors="replace")
    if not killed and p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {err[-2000:]}")
    return killed, time.time() - t0, ru.ru_maxrss / 1024.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin")
    ap.add_argument("out")
    ap.add_argument("--objects", type=int, default=1000)
    ap.add_argument("--kills", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    per_cat = -(-a.objects // 8)
    objs = os.path.join(a.out, "objects")
    if not os.path.isdir(objs):
        subprocess.run([a.bin, "objects", "generate", "--out", objs, "--per-category", str(per_cat), "--seed", "11"],
                       check=True, stderr=subprocess.DEVNULL)
    # the first `objects` in name order would be bottles only: take every category in turn
    by_cat = {}
    for n in sorted(os.listdir(objs)):
        by_cat.setdefault(n.rsplit("_", 1)[0], []).append(n)
    names = [x for group in zip(*by_cat.values()) for x in group][: a.objects]
    set_path = os.path.join(a.out, "set.txt")
    with open(set_path, "w") as f:
        f.write("".join(os.path.abspath(os.path.join(objs, n)) + "\n" for n in names))
    cfg = os.path.join(a.out, "cheap.json")
    with open(cfg, "w") as f:
        f.write('{"anneal": {"iterations": 60}}\n')
    common = ["dataset", "generate", "--set", set_path, "--per-object", "1", "--variants", "1", "--points", "256",
              "--candidates-factor", "2", "--config", cfg, "--seed", str(a.seed)]
    ref = os.path.join(a.out, "uninterrupted")
    cut = os.path.join(a.out, "killed")
    subprocess.run(["rm", "-rf", cut], check=True)
    rec = os.path.join(a.out, "uninterrupted.json")
    if os.path.exists(os.path.join(ref, "manifest.json")) and os.path.exists(rec):
        # an earlier complete reference run of the same settings is kept (its units carry
        # their resume key: a run with other settings would have been refused)
        with open(rec) as f:
            r = json.load(f)
        ref_s, ref_rss = r["seconds"], r["peak_rss_mib"]
    else:
        subprocess.run(["rm", "-rf", ref], check=True)
        _, ref_s, ref_rss = run([a.bin, *common, "--out", ref])
        with open(rec, "w") as f:
            json.dump({"seconds": ref_s, "peak_rss_mib": ref_rss}, f)
    rng = random.Random(a.seed)
    # kill points spread over the run: the i-th segment lasts a random share of it
    segments = []
    for i in range(a.kills):
        after = rng.uniform(0.05, 0.3) * ref_s
        start, _ = units_on_disk(cut)
        killed, secs, rss = run([a.bin, *common, "--out", cut], kill_after=after)
        end, temps = units_on_disk(cut)
        segments.append({"segment": i + 1, "units_at_start": start, "units_at_end": end, "killed": killed,
                         "seconds": round(secs, 1), "peak_rss_mib": round(rss, 1), "temp_files": temps})
    start, _ = units_on_disk(cut)
    killed, secs, rss = run([a.bin, *common, "--out", cut])
    end, temps = units_on_disk(cut)
    segments.append({"segment": a.kills + 1, "units_at_start": start, "units_at_end": end, "killed": killed,
                     "seconds": round(secs, 1), "peak_rss_mib": round(rss, 1), "temp_files": temps})
    with open(os.path.join(cut, "manifest.json")) as f:
        m = json.load(f)
    idx = [u["spec"]["index"] for u in m["units"]] + [u for u, _ in m["failed"]]
    res = {
        "objects": a.objects,
        "uninterrupted_seconds": round(ref_s, 1),
        "uninterrupted_peak_rss_mib": round(ref_rss, 1),
        "segments": segments,
        "units_in_manifest": len(m["units"]),
        "failed_units": len(m["failed"]),
        "duplicate_indices": len(idx) - len(set(idx)),
        "unit_files": units_on_disk(cut)[0],
        "checksum_uninterrupted": checksum(ref),
        "checksum_killed_and_resumed": checksum(cut),
    }
    res["identical"] = res["checksum_uninterrupted"] == res["checksum_killed_and_resumed"]
    with open(os.path.join(a.out, "kill_resume.json"), "w") as f:
        json.dump(res, f, indent=1)
    print(f"uninterrupted: {res['uninterrupted_seconds']} s, peak RSS {res['uninterrupted_peak_rss_mib']} MiB\n")
    print("| segment | units at start | units at end | killed | seconds | peak RSS (MiB) | temp files |")
    print("|---|---|---|---|---|---|---|")
    for s in segments:
        print(f"| {s['segment']} | {s['units_at_start']} | {s['units_at_end']} | {'yes' if s['killed'] else 'no'} | "
              f"{s['seconds']} | {s['peak_rss_mib']} | {s['temp_files']} |")
    print(f"\nunits in manifest {res['units_in_manifest']} (+{res['failed_units']} failed), unit files "
          f"{res['unit_files']}, duplicate indices {res['duplicate_indices']}, every file equal to the "
          f"uninterrupted run's: {res['identical']}")
    if not res["identical"] or res["duplicate_indices"]:
        sys.exit(1)


if __name__ == "__main__":
    main()
