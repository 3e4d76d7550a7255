#!/usr/bin/env python3
"""A sweep with and without early exit on settled motion (`--settle`): wall times, the
transient periods used, and whether every point gets the same label (label, p, n).

The default is the Fig 9 sweep as `reproduce` runs it: omega 1.08..1.15, continuation up
and down (`--follow both --blocks 1`), 300 transient + 150 recorded periods. With
`--independent` every point starts from rest instead (the 1000-point benchmark sweep is
`--independent --points 1000 --transient 500 --record 100`). The two runs alternate
`--repeat` times (full, settle, full, ...) so that both see the same load on a shared
machine; the best wall and CPU (user + system) time of each is reported, and the labels
of the last pair compared.

Usage: python3 scripts/compare_settle.py [--points 351] [--threads 2] [--repeat 1]
       [--independent] [--transient 300] [--record 150] [--settle-args '...'] [--binary PATH]
Needs a release build: cargo build --release -p wheelrail-cli. Standard library only.
"""
import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time


def sweep(a, out, extra):
    follow = [] if a.independent else ["--follow", "both", "--blocks", "1"]
    cmd = [a.binary, "sweep", "--param", "omega", "--from", "1.08", "--to", "1.15",
           "--points", str(a.points), *follow,
           "--transient", str(a.transient), "--record", str(a.record),
           "--threads", str(a.threads), "--out", out] + extra
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    rows = {}
    used = 0
    dirs = ["."] if a.independent else ["up", "down"]
    for direction in dirs:
        with open(os.path.join(out, direction, "summary.csv")) as f:
            for r in csv.DictReader(f):
                rows[(direction, r["value"])] = (r["label"], r["p"], r["n"])
                used += int(r["transient_used"] or 0)
    return elapsed, cpu, rows, used


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=351)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=1, help="alternating pairs of runs")
    ap.add_argument("--independent", action="store_true", help="every point from rest")
    ap.add_argument("--transient", type=int, default=300)
    ap.add_argument("--record", type=int, default=150)
    ap.add_argument("--settle-args", default="", help="extra options, e.g. '--settle-min 200'")
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..",
                                                   "target", "release", "wheelrail"))
    a = ap.parse_args()
    if not os.path.exists(a.binary):
        sys.exit(f"no wheelrail binary at {a.binary}; run `cargo build --release -p wheelrail-cli`")
    times_full, times_early, cpu_full, cpu_early = [], [], [], []
    with tempfile.TemporaryDirectory() as d:
        for i in range(a.repeat):
            t_full, c_full, full, used_full = sweep(a, os.path.join(d, f"full{i}"), [])
            t_early, c_early, early, used_early = sweep(a, os.path.join(d, f"early{i}"),
                                                        ["--settle"] + a.settle_args.split())
            times_full.append(t_full)
            times_early.append(t_early)
            cpu_full.append(c_full)
            cpu_early.append(c_early)
    t_full, t_early = min(times_full), min(times_early)
    c_full, c_early = min(cpu_full), min(cpu_early)
    differ = sorted(k for k in full if full[k] != early.get(k))
    n = len(full)
    mode = "independent" if a.independent else "continuation up and down"
    print(f"omega sweep 1.08..1.15, {a.points} points, {mode} ({n} runs), "
          f"{a.transient} + {a.record} periods, {a.threads} threads, best of {a.repeat}")
    def times(ts):
        return " ".join(f"{t:.2f}" for t in ts)
    print(f"full transient:  wall {t_full:7.2f} s, CPU {c_full:7.2f} s, {used_full} transient "
          f"periods (wall: {times(times_full)}; CPU: {times(cpu_full)})")
    print(f"--settle:        wall {t_early:7.2f} s, CPU {c_early:7.2f} s, {used_early} transient "
          f"periods ({100 * used_early / max(used_full, 1):.0f} %), wall {100 * t_early / t_full:.0f} %, "
          f"CPU {100 * c_early / c_full:.0f} % (wall: {times(times_early)}; CPU: {times(cpu_early)})")
    print(f"labels (label, p, n) differing: {len(differ)} of {n}")
    for k in differ:
        print(f"  {k[0]} omega = {k[1]}: full {full[k]}, settle {early[k]}")
    print(json.dumps({"t_full_s": t_full, "t_settle_s": t_early, "cpu_full_s": c_full,
                      "cpu_settle_s": c_early, "runs": n,
                      "transient_full": used_full, "transient_settle": used_early,
                      "labels_differing": len(differ)}))


if __name__ == "__main__":
    main()
