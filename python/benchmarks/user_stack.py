"""Stack use of a large user system's analyses: the smallest main-thread stack (``ulimit
-s``, KiB) with which a child process runs the orbit (shooting: the tangent dynamics of the
stroboscopic map) and the Lyapunov spectrum (a tangent run) of a chain of n/2 masses with
one rigid stop (python/tests/test_user_chain.py's system, numba cfuncs), found by
bisection to 16 KiB, beside the same child running a 2-component integration (the Python
interpreter's and numba's own need). The solver keeps its stages on the stack: a
tangent state of n(n + 2) doubles, 1680 for n = 40, per stage.

    python python/benchmarks/user_stack.py [--dims 12 20 40]

Prints a Markdown table. Needs numba.
"""

import argparse
import math
import subprocess
import sys


def child(dim: int, what: str) -> None:
    import numba
    import numpy as np

    import wheelrail as wr

    if what == "baseline":
        wr.System(2, lambda t, y, m, p: (y[1], -y[0])).integrate((1.0, 0.0), 10.0)
        return
    n = dim // 2

    @numba.cfunc(wr.RHS_SIGNATURE)
    def rhs(t, y, dy, mode, p):
        for i in range(n):
            dy[i] = y[n + i]
        for i in range(n):
            left = y[i - 1] if i > 0 else 0.0
            right = y[i + 1] if i < n - 1 else 0.0
            dy[n + i] = left + right - 2.0 * y[i] - 0.1 * y[n + i]
        dy[n] += p[0] * math.cos(p[1] * t)

    def impact(k, direction, mode, t, y):
        if direction != "rising":
            return None
        z = list(y)
        z[n] = -0.8 * y[n]
        return (mode, z)

    system = wr.System(dim, rhs, surfaces=[wr.Plane([1.0] + [0.0] * (dim - 1), 1.0)],
                       on_crossing=impact, params={"a": 2.0, "omega": 0.4}, forcing="omega")
    y0 = np.zeros(dim)
    if what == "orbit":
        system.orbit(y0, transient=20)
    else:
        system.lyapunov_spectrum(y0, intervals=5, settle_intervals=1)


def runs(dim: int, what: str, kib: int) -> bool:
    cmd = f"ulimit -s {kib} && exec {sys.executable} {__file__} --child {dim} {what}"
    return subprocess.run(["bash", "-c", cmd], capture_output=True).returncode == 0


def smallest(dim: int, what: str, lo: int = 16, hi: int = 65536) -> int:
    if not runs(dim, what, hi):
        raise RuntimeError(f"dim {dim} {what}: fails even with {hi} KiB")
    while hi - lo > 16:
        mid = (lo + hi) // 2
        if runs(dim, what, mid):
            hi = mid
        else:
            lo = mid
    return hi


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--dims", type=int, nargs="+", default=[12, 20, 40])
    ap.add_argument("--child", nargs=2)
    a = ap.parse_args()
    if a.child:
        child(int(a.child[0]), a.child[1])
        return
    base = smallest(2, "baseline")
    print(f"baseline (Python, numba, a 2-component integration): {base} KiB\n")
    print("| dim | tangent doubles | orbit (KiB) | spectrum (KiB) | over baseline (KiB) |")
    print("|---|---|---|---|---|")
    for dim in a.dims:
        o, s = smallest(dim, "orbit"), smallest(dim, "spectrum")
        print(f"| {dim} | {dim * (dim + 2)} | {o} | {s} | {max(o, s) - base} |")


if __name__ == "__main__":
    main()
