"""Speed of a user-defined system from Python against the same system built into the
library: the linear impact oscillator x'' + c x' + k x = A cos ωt with a rigid stop at
x = 1 and restitution 0.8 (c = 0.1, k = 1, A = 1.5, ω = 1.2), integrated to t = T with DP5
at rtol = 1e-9, atol = 1e-12, by the same solver and observer:

- native: `wheelrail::reference::ImpactOscillator` (Rust);
- numba cfunc: the vector field compiled with numba, passed by address (the fast path);
- Python: the vector field as a Python function (one Python call per evaluation).

The crossing handler (one Python call per located crossing) and the stop (a `Plane`) are
the same in the two user-defined variants. Every variant takes the same steps and gives
the same impacts bit for bit (checked here). Prints a Markdown table; best of `--repeat`.

    python python/benchmarks/user_system.py [--t-end 20000] [--repeat 5]
"""

import argparse
import math
import time

import numpy as np

import wheelrail as wr
from wheelrail._system import _reference_impact_oscillator

C, K, A, W, D, R = 0.1, 1.0, 1.5, 1.2, 1.0, 0.8


def impact(k, direction, mode, t, y):
    return (mode, (D, -R * y[1])) if direction == "rising" else None


def python_rhs(t, y, mode, p):
    c, k, a, w = p
    return (y[1], a * math.cos(w * t) - c * y[1] - k * y[0])


def best_of(repeat, fn):
    best, out = float("inf"), None
    for _ in range(repeat):
        started = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - started)
    return best, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=20000.0)
    ap.add_argument("--repeat", type=int, default=5)
    # BENCHMARKS.md was measured with DP5 (the package's default is the library's, DOP853).
    ap.add_argument("--method", default="dp5")
    args = ap.parse_args()
    variants = {
        "native (Rust reference)": lambda: _reference_impact_oscillator(
            C, K, A, W, D, R, (0.0, 0.0), args.t_end, method=args.method),
    }
    try:
        import numba

        @numba.cfunc(wr.RHS_SIGNATURE)
        def compiled_rhs(t, y, dy, mode, p):
            dy[0] = y[1]
            dy[1] = p[2] * math.cos(p[3] * t) - p[0] * y[1] - p[1] * y[0]

        fast = wr.System(2, compiled_rhs, surfaces=[wr.Plane([1, 0], D)], on_crossing=impact,
                         params=(C, K, A, W))
        variants[f"numba cfunc (numba {numba.__version__})"] = lambda: fast.integrate(
            (0.0, 0.0), args.t_end, method=args.method)
    except ImportError:
        print("numba not installed: pip install numba (skipping the compiled variant)")
    slow = wr.System(2, python_rhs, surfaces=[wr.Plane([1, 0], D)], on_crossing=impact,
                     params=(C, K, A, W))
    variants["Python callbacks"] = lambda: slow.integrate((0.0, 0.0), args.t_end,
                                                               method=args.method)

    rows, ref, base = [], None, None
    for name, fn in variants.items():
        secs, tr = best_of(args.repeat, fn)
        if ref is None:
            ref, base = tr, secs
        same = np.array_equal(tr.crossings.array, ref.crossings.array) and tr.stats == ref.stats
        steps = tr.stats["accepted_steps"] + tr.stats["rejected_steps"]
        rows.append((name, secs, 1e9 * secs / tr.stats["rhs_evals"], secs / base,
                     tr.stats["rhs_evals"], steps, tr.stats["resets"], same))
    print(f"t_end = {args.t_end:g}, {args.method}, best of {args.repeat}\n")
    print("| variant | time (s) | ns per f-eval | × native | f-evals | steps | impacts | same result |")
    print("|---|---|---|---|---|---|---|---|")
    for name, secs, ns, ratio, evals, steps, resets, same in rows:
        print(f"| {name} | {secs:.4f} | {ns:.0f} | {ratio:.1f} | {evals} | {steps} | {resets} | "
              f"{'yes' if same else 'NO'} |")


if __name__ == "__main__":
    main()
