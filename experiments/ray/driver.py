#!/usr/bin/env python3
"""Run `dexgrasp dataset generate` or `dexgrasp bench` in shards on a Ray cluster.

Each shard K/N is one Ray task: it runs the dexgrasp binary with `--shard K/N` into a
temporary folder on its node and returns the files it wrote (dataset: `units/*`, bench:
`objects/*`) to the driver, which writes them into OUT. A task whose process fails, or
whose worker dies, is retried (`--retries`). When every shard is in, the driver runs the
same command once more on this machine without `--shard`: it finds every unit / object
result under the same resume key, synthesizes nothing, and writes what a one-process run
writes (the dataset's `manifest.json`, the bench's summary, report, CSV and plots) — a
dataset so made has the bytes of a one-process run with the same seed, and a bench the
same figures but for its timings.

    python3 experiments/ray/driver.py [--address HOST:PORT] [--shards N] [--bin PATH]
        [--threads-per-shard T] [--retries R] [--report FILE] {dataset,bench} -- ARGS...

ARGS are those of `dexgrasp dataset generate` / `dexgrasp bench` and must hold `--out OUT`
(`--shard` is the driver's). Every node runs the binary at the same path, in this
directory, with the object files at the same paths (a shared file system, or the same
checkout on every node); only the files written travel back, through Ray's object store.

Testing hook: `--kill-first-attempt K` makes the first attempt of shard K end its worker
process (as a node that dies would), to show the retry.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

RAY_VERSION = "2.60.0"

COMMANDS = {
    # subcommand words, the folder of per-item files each shard returns
    "dataset": (["dataset", "generate"], "units"),
    "bench": (["bench"], "objects"),
}


def split_out(args):
    """ARGS without `--out X` / `--out=X`, and X."""
    rest, out, i = [], None, 0
    while i < len(args):
        a = args[i]
        if a == "--out" and i + 1 < len(args):
            out = args[i + 1]
            i += 2
            continue
        if a.startswith("--out="):
            out = a[len("--out="):]
        elif a == "--shard" or a.startswith("--shard="):
            sys.exit("driver: --shard is the driver's; give --shards N to it instead")
        else:
            rest.append(a)
        i += 1
    if out is None:
        sys.exit("driver: the dexgrasp arguments must hold --out OUT")
    return rest, out


def run_shard(binary, words, args, folder, k, n, threads, cwd, kill_marker):
    """One shard on whatever node Ray picked: the files of `folder/` it wrote, by name."""
    if kill_marker is not None and not os.path.exists(kill_marker):
        open(kill_marker, "w").close()
        os._exit(1)  # the worker dies: Ray retries the task elsewhere
    tmp = tempfile.mkdtemp(prefix=f"dexgrasp-shard{k}of{n}-")
    try:
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        cmd = [binary, *words, *args, "--out", tmp, "--shard", f"{k}/{n}"]
        p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"shard {k}/{n}: exit {p.returncode}: {p.stderr[-2000:]}")
        d = os.path.join(tmp, folder)
        files = {}
        for name in sorted(os.listdir(d)):
            with open(os.path.join(d, name), "rb") as f:
                files[name] = f.read()
        return {"shard": k, "files": files, "log": p.stderr.strip().splitlines()[-1:]}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_atomic(path, data):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--address", default=os.environ.get("RAY_ADDRESS", "auto"))
    ap.add_argument("--shards", type=int, default=8)
    ap.add_argument("--bin", default="target/release/dexgrasp")
    ap.add_argument("--threads-per-shard", type=int, default=1)
    ap.add_argument("--retries", type=int, default=3)
    ap.add_argument("--report", help="JSON with shards, seconds, shards/s, nodes")
    ap.add_argument("--kill-first-attempt", type=int, metavar="K")
    ap.add_argument("command", choices=sorted(COMMANDS))
    ap.add_argument("args", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    args = a.args[1:] if a.args[:1] == ["--"] else a.args
    if a.shards < 1:
        sys.exit("driver: --shards must be ≥ 1")
    words, folder = COMMANDS[a.command]
    rest, out = split_out(args)
    binary = os.path.abspath(a.bin)
    if not os.access(binary, os.X_OK):
        sys.exit(f"driver: {binary}: not an executable (build with cargo build --release)")

    import ray

    if ray.__version__ != RAY_VERSION:
        print(f"driver: warning: ray {ray.__version__}, tested with {RAY_VERSION}", file=sys.stderr)
    ray.init(address=a.address, logging_level="ERROR", log_to_driver=False)
    nodes = [x for x in ray.nodes() if x["Alive"] and x["Resources"].get("CPU", 0) > 0]
    task = ray.remote(num_cpus=a.threads_per_shard, max_retries=a.retries, retry_exceptions=True)(run_shard)
    cwd = os.getcwd()
    marker_dir = tempfile.mkdtemp(prefix="dexgrasp-ray-")
    t0 = time.time()
    pending = {}
    for k in range(1, a.shards + 1):
        marker = os.path.join(marker_dir, "killed") if a.kill_first_attempt == k else None
        ref = task.remote(binary, words, rest, folder, k, a.shards, a.threads_per_shard, cwd, marker)
        pending[ref] = k
    dest = os.path.join(out, folder)
    os.makedirs(dest, exist_ok=True)
    done = 0
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1)
        k = pending.pop(ready[0])
        try:
            r = ray.get(ready[0])
        except Exception as e:  # retries spent
            sys.exit(f"driver: shard {k}/{a.shards} failed after {a.retries} retries: {e}")
        for name, data in r["files"].items():
            write_atomic(os.path.join(dest, name), data)
        done += 1
        print(f"shard {k}/{a.shards} in ({done}/{a.shards}): {len(r['files'])} files; {' '.join(r['log'])}", file=sys.stderr)
    shard_s = time.time() - t0
    killed = os.path.exists(os.path.join(marker_dir, "killed"))
    shutil.rmtree(marker_dir, ignore_errors=True)
    ray.shutdown()
    # the merge: the one-process command over the collected files (all reused)
    t1 = time.time()
    p = subprocess.run([binary, *words, *rest, "--out", out], capture_output=True, text=True)
    sys.stderr.write(p.stderr)
    sys.stdout.write(p.stdout)
    if p.returncode != 0:
        sys.exit(f"driver: the merge run failed (exit {p.returncode})")
    report = {
        "command": a.command,
        "shards": a.shards,
        "nodes_with_cpus": len(nodes),
        "cpus": sum(x["Resources"].get("CPU", 0) for x in nodes),
        "threads_per_shard": a.threads_per_shard,
        "shard_seconds": round(shard_s, 3),
        "shards_per_second": round(a.shards / shard_s, 4),
        "merge_seconds": round(time.time() - t1, 3),
        "killed_worker_retried": killed,
    }
    print(json.dumps(report), file=sys.stderr)
    if a.report:
        write_atomic(a.report, (json.dumps(report, indent=1) + "\n").encode())


if __name__ == "__main__":
    main()
