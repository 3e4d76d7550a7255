#!/usr/bin/env python3
"""Fig 9 sweep (omega 1.08..1.15, continuation up and down, 300 transient + 150 recorded
periods, as `reproduce` runs it) with and without early exit on settled motion (`--settle`):
wall times, the transient periods used, and whether every point gets the same q = p/n.

Usage: python3 scripts/compare_settle.py [--points 351] [--threads 2] [--binary PATH]
Needs a release build: cargo build --release -p wheelrail-cli. Standard library only.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time


def sweep(binary, out, points, threads, extra):
    cmd = [binary, "sweep", "--param", "omega", "--from", "1.08", "--to", "1.15",
           "--points", str(points), "--follow", "both", "--blocks", "1",
           "--transient", "300", "--record", "150", "--threads", str(threads),
           "--out", out] + extra
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    elapsed = time.perf_counter() - start
    rows = {}
    used = 0
    for direction in ("up", "down"):
        with open(os.path.join(out, direction, "summary.csv")) as f:
            for r in csv.DictReader(f):
                rows[(direction, r["value"])] = (r["label"], r["p"], r["n"])
                used += int(r["transient_used"] or 0)
    return elapsed, rows, used


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=351)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--settle-args", default="", help="extra options, e.g. '--settle-min 200'")
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..",
                                                   "target", "release", "wheelrail"))
    a = ap.parse_args()
    if not os.path.exists(a.binary):
        sys.exit(f"no wheelrail binary at {a.binary}; run `cargo build --release -p wheelrail-cli`")
    with tempfile.TemporaryDirectory() as d:
        t_full, full, used_full = sweep(a.binary, os.path.join(d, "full"), a.points, a.threads, [])
        t_early, early, used_early = sweep(a.binary, os.path.join(d, "early"), a.points,
                                           a.threads, ["--settle"] + a.settle_args.split())
    differ = sorted(k for k in full if full[k] != early.get(k))
    n = len(full)
    print(f"Fig 9 sweep, {a.points} points up and down ({n} runs), 300 + 150 periods, "
          f"{a.threads} threads")
    print(f"full transient:  {t_full:7.2f} s, {used_full} transient periods")
    print(f"--settle:        {t_early:7.2f} s, {used_early} transient periods "
          f"({100 * used_early / max(used_full, 1):.0f} %), time {100 * t_early / t_full:.0f} %")
    print(f"labels (label, p, n) differing: {len(differ)} of {n}")
    for k in differ:
        print(f"  {k[0]} omega = {k[1]}: full {full[k]}, settle {early[k]}")
    print(json.dumps({"t_full_s": t_full, "t_settle_s": t_early, "runs": n,
                      "transient_full": used_full, "transient_settle": used_early,
                      "labels_differing": len(differ)}))


if __name__ == "__main__":
    main()
