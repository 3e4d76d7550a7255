#!/usr/bin/env python3
"""Work-precision diagram of the wheel-rail impact map: the error of the impact-section
point (t, x1', x2, x2') after 20 forcing periods, against a DOP853 reference at rtol 1e-13,
versus CPU time (one thread; on a shared machine wall time also counts the waits for a
core), for every wheelrail method and for two peers, at rtol 1e-6 ... 1e-12
(atol = rtol * 1e-3):
  - numba-jitted DP5 and DOP853 with exact event location (scripts/numba_peers.py);
  - scipy's solve_ivp (RK45, DOP853), restarted at every switch of the contact with a
    terminal event (scipy has no switching).
The problem is the `paper` preset at omega = 1.15, one-sided contact, started at an impact
near its stable 1/1 orbit (phase 1.588, state (0.55, 1.19, 0.127, 0.0036)).

Writes crates/wheelrail-bench/figures/work_precision.{png,csv} and prints the table.
Usage: python3 scripts/work_precision.py [--min-time 0.3] [--skip-scipy] [--replot]
Needs numpy, scipy, numba and matplotlib (pip install numpy scipy numba matplotlib) and
`cargo build --release -p wheelrail-bench --bin workprecision`.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import numba_peers as npeer  # noqa: E402

PERIODS = 20
START_PHASE = 1.588
START = np.array([0.55, 1.19, 0.127, 0.0036])
RTOLS = [10.0 ** -e for e in range(6, 13)]


def best_time(fn, min_time):
    """CPU seconds per call (this thread's CPU time, which leaves out the time spent waiting
    for a core on a shared machine): best of 3 batches, each at least min_time / 3."""
    reps, best = 1, math.inf
    for _ in range(3):
        while True:
            start = time.thread_time()
            for _ in range(reps):
                fn()
            dt = time.thread_time() - start
            if dt < min_time / 3:
                reps *= 2
                continue
            best = min(best, dt / reps)
            break
    return best


def numba_runs(tab, min_time):
    P = npeer.PAPER
    omega = P[0]
    t0 = START_PHASE / omega
    t_sec = t0 + PERIODS * 2 * math.pi / omega
    rows = []
    for name, kind, expo, beta, fmin, fmax, fsal in [
            ("dp5", 0, 0.2 - 0.04 * 0.75, 0.04, 0.2, 10.0, True),
            ("dop853", 1, 1.0 / 8.0 - 0.04 * 0.2, 0.04, 0.333, 6.0, False)]:
        t = tab[name]
        A = np.array(t["a"], dtype=np.float64)
        C = np.array(t["c"], dtype=np.float64)
        B = np.array(t["b"], dtype=np.float64)
        E = np.array(t["e"] if kind == 0 else t["e5"], dtype=np.float64)
        E3 = np.array(t["e"] if kind == 0 else t["e3"], dtype=np.float64)
        for rtol in RTOLS:
            args = (kind, t0, START, t_sec, P, A, C, B, E, E3, rtol, rtol * 1e-3, expo, beta,
                    fmin, fmax, fsal)
            ti, yi, attempts, _ = npeer.impact_after(*args)  # compiles on first call
            secs = best_time(lambda: npeer.impact_after(*args), min_time)
            rows.append({"impl": "numba", "method": name, "rtol": rtol, "seconds": secs,
                         "attempts": int(attempts), "point": [ti, yi[1], yi[2], yi[3]]})
            print(f"  numba {name} rtol {rtol:.0e}: {secs * 1e3:.3f} ms", file=sys.stderr)
    return rows


def scipy_runs():
    from scipy.integrate import solve_ivp
    P = npeer.PAPER
    omega, b = P[0], P[2]
    t0 = START_PHASE / omega
    t_sec = t0 + PERIODS * 2 * math.pi / omega

    def f(t, y, mode):
        out = np.empty(4)
        npeer.rhs(t, y, mode, P, out)
        return out

    rows = []
    for name, method in [("rk45", "RK45"), ("dop853", "DOP853")]:
        for rtol in RTOLS:
            start = time.thread_time()
            t, y = t0, START.copy()
            mode = 1 if y[0] > b or (y[0] == b and y[1] > 0) else 0
            attempts = 0
            point = None
            while point is None:
                def event(t, y, mode):
                    return y[0] - b
                event.terminal = True
                event.direction = 1.0 if mode == 0 else -1.0
                sol = solve_ivp(f, (t, t_sec + 4 * math.pi / omega), y, method=method,
                                args=(mode,), events=event, rtol=rtol, atol=rtol * 1e-3)
                attempts += sol.t.size - 1
                if sol.status != 1:
                    raise RuntimeError("no impact found")
                t, y = sol.t_events[0][0], sol.y_events[0][0]
                if mode == 0 and t > t_sec:
                    point = [t, y[1], y[2], y[3]]
                mode = 1 - mode
            secs = time.thread_time() - start
            rows.append({"impl": "scipy", "method": name, "rtol": rtol, "seconds": secs,
                         "attempts": attempts, "point": point})
            print(f"  scipy {name} rtol {rtol:.0e}: {secs:.2f} s", file=sys.stderr)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--min-time", type=float, default=0.3)
    ap.add_argument("--skip-scipy", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "crates", "wheelrail-bench", "figures"))
    ap.add_argument("--replot", action="store_true",
                    help="only redraw the figure from the CSV in --out")
    a = ap.parse_args()
    if a.replot:
        with open(os.path.join(a.out, "work_precision.csv")) as fh:
            rows = [{"impl": r["impl"], "method": r["method"], "rtol": float(r["rtol"]),
                     "us_per_period": float(r["us_per_period"]), "error": float(r["error"])}
                    for r in csv.DictReader(fh)]
        plot(rows, a.out)
        return
    binary = os.path.join(ROOT, "target", "release", "workprecision")
    if not os.path.exists(binary):
        sys.exit("run `cargo build --release -p wheelrail-bench --bin workprecision` first")
    tab = json.loads(subprocess.run([binary, "--tableaux"], check=True, capture_output=True,
                                    text=True).stdout)
    print("wheelrail ...", file=sys.stderr)
    out = subprocess.run([binary, "--periods", str(PERIODS), "--min-time", str(a.min_time)],
                         check=True, capture_output=True, text=True).stdout
    lines = [json.loads(l) for l in out.splitlines() if l.strip()]
    ref = np.array(next(l for l in lines if l.get("reference"))["point"])
    rows = [l for l in lines if not l.get("reference")]
    print("numba ...", file=sys.stderr)
    rows += numba_runs(tab, a.min_time)
    if not a.skip_scipy:
        print("scipy ...", file=sys.stderr)
        rows += scipy_runs()
    for r in rows:
        r["error"] = float(np.max(np.abs(np.array(r["point"]) - ref)))
        r["us_per_period"] = r["seconds"] / PERIODS * 1e6
    os.makedirs(a.out, exist_ok=True)
    tmp = os.path.join(a.out, "work_precision.csv.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["impl", "method", "rtol", "us_per_period", "error", "attempts"])
        for r in rows:
            w.writerow([r["impl"], r["method"], f"{r['rtol']:.0e}", f"{r['us_per_period']:.4g}",
                        f"{r['error']:.3e}", r["attempts"]])
    os.replace(tmp, os.path.join(a.out, "work_precision.csv"))
    plot(rows, a.out)
    print(f"{'impl':<10}{'method':<8}" + "".join(f"{r:>10.0e}" for r in RTOLS))
    keys = sorted({(r["impl"], r["method"]) for r in rows}, key=lambda k: (k[0] != "wheelrail", k))
    for k in keys:
        rr = {r["rtol"]: r for r in rows if (r["impl"], r["method"]) == k}
        print(f"{k[0]:<10}{k[1]:<8}" + "".join(
            f"{rr[t]['us_per_period']:>10.1f}" if t in rr else f"{'':>10}" for t in RTOLS)
            + "   us/period")
        print(f"{'':<18}" + "".join(
            f"{rr[t]['error']:>10.1e}" if t in rr else f"{'':>10}" for t in RTOLS) + "   error")


def plot(rows, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    style = {
        ("wheelrail", "dp5"): ("C0", "o", "-"), ("wheelrail", "tsit5"): ("C1", "s", "-"),
        ("wheelrail", "vern6"): ("C2", "^", "-"), ("wheelrail", "dop853"): ("C3", "D", "-"),
        ("wheelrail", "rk4"): ("C4", "v", "-"),
        ("numba", "dp5"): ("C0", "o", "--"), ("numba", "dop853"): ("C3", "D", "--"),
        ("scipy", "rk45"): ("C0", "o", ":"), ("scipy", "dop853"): ("C3", "D", ":"),
    }
    fig, ax = plt.subplots(figsize=(7.0, 5.4), dpi=150)
    for key, (color, marker, ls) in style.items():
        rr = sorted((r for r in rows if (r["impl"], r["method"]) == key), key=lambda r: r["rtol"])
        if not rr:
            continue
        ax.loglog([r["us_per_period"] for r in rr], [max(r["error"], 1e-16) for r in rr],
                  color=color, marker=marker, ls=ls, ms=5, label=f"{key[0]} {key[1]}",
                  mfc="none" if key[0] != "wheelrail" else color)
    ax.set_xlabel("CPU time per forcing period (µs, one thread)")
    ax.set_ylabel("error of the impact point after 20 periods")
    ax.set_title("Wheel-rail impact map, paper preset, ω = 1.15\n"
                 "rtol 1e-6 … 1e-12 (atol = rtol·1e-3); one thread")
    from matplotlib.ticker import NullFormatter
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.grid(True, which="major", alpha=0.4)
    # Below the axes: inside, it would hide the scipy curves at the top right.
    ax.legend(fontsize=8, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.12),
              frameon=False)
    fig.tight_layout()
    tmp = os.path.join(outdir, "work_precision.tmp.png")
    fig.savefig(tmp, bbox_inches="tight")
    os.replace(tmp, os.path.join(outdir, "work_precision.png"))


if __name__ == "__main__":
    main()
