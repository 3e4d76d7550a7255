#!/usr/bin/env python3
"""Time the `paper` preset at omega = 1.15 (rtol = 1e-9, atol = 1e-12, from rest) with
wheelrail and with scipy's solve_ivp (RK45 and DOP853), side by side in one run.

scipy has no switching: each run is restarted at every crossing of x1 = b, with a terminal
event whose direction depends on the mode (rising while free, falling in contact), which is
how a scipy user would integrate this piecewise-smooth system.

Usage: python3 scripts/compare_scipy.py [--periods-scipy 40] [--periods-rust 2000]
Needs numpy and scipy (pip install numpy scipy) and a release build of wheelrail
(`cargo build --release -p wheelrail-cli`).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

P = dict(omega=1.15, tau=0.0, b=0.55, zeta=0.013, mu_m=1.39, mu_c2=0.714, mu_c3=0.039,
         mu_k21=0.9125, mu_k22=1091.0, mu_k3=34125.0, p2=0.4)


def rhs(t, y, h):
    x1, v1, x2, v2 = y
    s = math.sin(P["omega"] * t + P["tau"])
    tz = 2.0 * P["zeta"]
    a1 = ((1 - P["p2"]) * s - tz * (1 + P["mu_c3"] * h) * v1 + tz * v2 - x1 + x2
          - P["mu_k3"] * h * (x1 - P["b"]))
    a2 = (P["p2"] * s + tz * v1 - tz * (1 + P["mu_c2"]) * v2 + x1 - (1 + P["mu_k21"]) * x2
          - P["mu_k22"] * x2 ** 3) / P["mu_m"]
    return [v1, a1, v2, a2]


def run_scipy(method, periods):
    period = 2 * math.pi / P["omega"]
    t_end = periods * period
    t, y, h = 0.0, np.zeros(4), 0.0
    steps = impacts = 0
    start = time.perf_counter()
    while t < t_end:
        def event(t, y, h):
            return y[0] - P["b"]
        event.terminal = True
        event.direction = 1.0 if h == 0.0 else -1.0
        sol = solve_ivp(rhs, (t, t_end), y, method=method, args=(h,), events=event,
                        rtol=1e-9, atol=1e-12)
        steps += sol.t.size - 1
        if sol.status == 1:
            t = sol.t_events[0][0]
            y = sol.y_events[0][0]
            if h == 0.0:
                impacts += 1
            h = 1.0 - h
        else:
            t = sol.t[-1]
            y = sol.y[:, -1]
    elapsed = time.perf_counter() - start
    return elapsed / periods * 1e6, steps / periods, impacts / periods


def run_rust(binary, method, periods):
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([binary, "simulate", "--transient", "0", "--record", str(periods),
                        "--rtol", "1e-9", "--atol", "1e-12", "--method", method,
                        "--dt", "1e9", "--out", d], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(d, "run.json")) as f:
            run = json.load(f)
    st = run["stats"]
    return (run["elapsed_s"] / periods * 1e6, st["accepted_steps"] / periods,
            run["impacts_recorded"] / periods)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--periods-scipy", type=int, default=40)
    ap.add_argument("--periods-rust", type=int, default=2000)
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..",
                                                   "target", "release", "wheelrail"))
    a = ap.parse_args()
    if not os.path.exists(a.binary):
        sys.exit(f"no wheelrail binary at {a.binary}; run `cargo build --release -p wheelrail-cli`")
    rows = []
    for label, sp_method, wr_method in [("RK45 vs dp5", "RK45", "dp5"),
                                        ("DOP853 vs dop853", "DOP853", "dop853")]:
        s_us, s_steps, s_imp = run_scipy(sp_method, a.periods_scipy)
        r_us, r_steps, r_imp = run_rust(a.binary, wr_method, a.periods_rust)
        rows.append((label, s_us, s_steps, s_imp, r_us, r_steps, r_imp, s_us / r_us))
    print(f"paper preset, omega = 1.15, rtol = 1e-9, atol = 1e-12, from rest; scipy over "
          f"{a.periods_scipy} periods, wheelrail over {a.periods_rust} periods")
    print(f"{'methods':<18} {'scipy us/period':>16} {'steps/period':>13} "
          f"{'wheelrail us/period':>20} {'steps/period':>13} {'ratio':>8}")
    for label, s_us, s_steps, s_imp, r_us, r_steps, r_imp, ratio in rows:
        print(f"{label:<18} {s_us:>16.0f} {s_steps:>13.1f} {r_us:>20.1f} {r_steps:>13.1f} "
              f"{ratio:>7.0f}x")


if __name__ == "__main__":
    main()
