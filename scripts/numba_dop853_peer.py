#!/usr/bin/env python3
"""The strongest numba peer of wheelrail's default integrator: DOP853 for the one-sided
wheel-rail model of paper Eq 8 (the `paper` preset), written to do no more work than the
engine does, so that a speed comparison measures the engine and not a weak peer.

What makes it strong (scripts/numba_peers.py, the older peer, does none of these):
  - the stages are unrolled: the step is generated as straight-line code with the tableau's
    non-zero coefficients as literals (wheelrail's own numbers, read from
    `workprecision --tableaux`), the 16 stages held in scalar locals, so nothing is
    allocated or indexed in the loop;
  - events are located on DOP853's 7th-order dense output (three extra stages, built only
    for a step that crosses x1 = b or turns back towards it), by the engine's Illinois rule
    on the x1 component alone, instead of re-integrating the step for every iterate;
  - the step-size controller is the engine's, operation for operation (PI with beta 0.04,
    the same approximate log2 / exp2 through frexp / ldexp, the same start step (Hairer's
    hinit) and the step size of each contact mode remembered across switches), so both
    take the same steps and the comparison is per step as well as per period;
  - the vector field folds its coefficients per contact mode as the engine does.
The forcing is the engine's fast sine (Cody-Waite reduction and fdlibm's kernels) at every
stage, so that both compute the same numbers (PEER_SINE=libm takes math.sin instead: it
agrees with the engine only to the rounding that the transient from rest amplifies); the
engine's own bookkeeping (non-finite checks, the chattering guard, observers)
has no counterpart here, which can only favour the peer.

Commands (build first: `cargo build --release -p wheelrail-bench --bin sections --bin
workprecision`; numpy and numba: `pip install numpy numba`):
  check   the peer against the engine on the impact-section points from rest at
          omega = 1.15 (rtol 1e-9, atol 1e-11): same step counts, points within 1e-10;
  period  time per forcing period of a long run, engine and peer alternating (ABAB),
          thread CPU time, the process start and the JIT compilation left out;
  sweep   the independent 200-point omega sweep over [1.08, 1.15], 500 + 100 periods per
          point: wheelrail on 2 threads (`sections sweep`) against the peer on 2 processes,
          alternating;
  ab      two builds of the engine (`--base` a copy of the older `sections`), alternating:
          CPU time per period and whether their results are identical.
Every timing line carries the load average (os.getloadavg) at its start.
"""
import argparse
import json
import math
import multiprocessing
import os
import statistics
import subprocess
import sys
import time

import numpy as np
from numba import njit

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# SECTIONS_BIN: another build of the engine's `sections` (e.g. one for the host CPU).
SECTIONS = os.environ.get("SECTIONS_BIN", os.path.join(ROOT, "target", "release", "sections"))
WORKPRECISION = os.path.join(ROOT, "target", "release", "workprecision")

# The `paper` preset (WheelRailParams::paper).
PAPER = dict(omega=1.15, tau=0.0, b=0.55, zeta=0.013, mu_m=1.39, mu_c2=0.714, mu_c3=0.039,
             mu_k21=0.9125, mu_k22=1091.0, mu_k3=34125.0, p2=0.4, forcing=1.0)

# Indices of the solver state kept between calls (the engine's Solver fields).
S_T, S_Y, S_F, S_H, S_MODE, S_HMEM, S_HSET, S_BETA, S_LASTREJ, S_SIGMA = (
    0, 1, 5, 9, 10, 11, 13, 15, 16, 17)
STATE_LEN = 18
# Counters: accepted, rejected, f-evaluations, impacts stored, error flag, rejected
# attempts before the first accepted step after a switch into contact and out of it.
C_ACC, C_REJ, C_EVALS, C_IMP, C_ERR, C_REJ_IN, C_REJ_OUT = range(7)
# Then the rejected and the accepted attempts in free flight and in contact.
C_REJ_FREE, C_REJ_CONTACT, C_ACC_FREE, C_ACC_CONTACT = range(7, 11)


def mode_coefficients(p):
    """The engine's ModeCoefficients (model/wheel_rail.rs) for H = 0 (free) and H = 1
    (contact): [f1, a0, a1, a2, a3, a_const, f3, c0, c1, c2, c3, c_cubic]."""
    rows = []
    for h in (0.0, 1.0):
        two_zeta = 2.0 * p["zeta"]
        m = 1.0 / p["mu_m"]
        rows.append([
            (1.0 - p["p2"]) * p["forcing"],
            -1.0 - p["mu_k3"] * h, -two_zeta * (1.0 + p["mu_c3"] * h), 1.0, two_zeta,
            p["mu_k3"] * h * p["b"],
            p["p2"] * p["forcing"] * m,
            m, two_zeta * m, -(1.0 + p["mu_k21"]) * m, -two_zeta * (1.0 + p["mu_c2"]) * m,
            -p["mu_k22"] * m,
        ])
    return np.array(rows)


# ---------------------------------------------------------------------------------------
# The engine's controller arithmetic (integrate/stepper.rs), operation for operation.

LOG2_1E_MINUS_4 = -13.287712379549449
# PEER_BETA and PEER_SAFETY change the controller from the engine's, for experiments with
# the step control only (the check then fails by design).
_BETA = float(os.environ.get("PEER_BETA", "0.04"))
HALF_EXPO = 0.5 * (1.0 / 8.0 - _BETA * 0.2)
HALF_BETA = 0.5 * _BETA
LOG2_SAFETY = math.log2(float(os.environ.get("PEER_SAFETY", "0.9")))
FAC_MIN, FAC_MAX = 0.333, 6.0
SQRT_2 = math.sqrt(2.0)
LN_2 = math.log(2.0)


@njit(inline="always")
def approx_log2(x):
    m, e = math.frexp(x)  # x = m 2^e, m in [0.5, 1): the engine's bit extraction
    m = 2.0 * m
    exponent = e - 1
    if m > SQRT_2:
        m *= 0.5
        exponent += 1
    u = m - 1.0
    p = 1.442701804015166 + u * (-0.7212084175200626 + u * (0.4797933946132134 + u * (
        -0.36641418082669386 + u * (0.318414028309493 + u * -0.20686279173673888))))
    return float(exponent) + u * p


@njit(inline="always")
def approx_exp2(x):
    x = min(max(x, -1000.0), 1000.0)
    n = float(int(x))
    if n > x:
        n -= 1.0
    f = x - n
    z = f * LN_2
    p = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z * (1.0 / 24.0 + z * (
        1.0 / 120.0 + z * (1.0 / 720.0 + z / 5040.0))))))
    return math.ldexp(p, int(n))


# The engine's fast sine (model/fast_sin.rs): Cody-Waite reduction by π/2 and fdlibm's
# kernels; libm beyond |x| = 1.6e6.
PIO2_1 = 1.57079632673412561417
PIO2_1T = 6.07710050650619224932e-11
INV_PIO2 = 2.0 / math.pi
ROUNDER = 6755399441055744.0
S1, S2, S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
S4, S5, S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
C1, C2, C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
C4, C5, C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@njit(inline="always")
def fast_sin(x):
    if x != x or abs(x) > 1.6e6:
        return math.sin(x)
    n = (x * INV_PIO2 + ROUNDER) - ROUNDER
    r = (x - n * PIO2_1) - n * PIO2_1T
    z = r * r
    q = int(n) & 3
    if q == 0 or q == 2:
        p = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))
        v = r + r * z * (S1 + z * p)
    else:
        p = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))
        v = 1.0 - (0.5 * z - z * p)
    return v if q < 2 else -v


@njit(inline="always")
def poly_value(th, r0, r1, r2, r3, r4, r5, r6, r7):
    """Hairer's nested form r0 + θ(r1 + (1−θ)(r2 + θ(r3 + (1−θ)(…)))), as dense.rs."""
    q = r7
    q = r6 + th * q
    q = r5 + (1.0 - th) * q
    q = r4 + th * q
    q = r3 + (1.0 - th) * q
    q = r2 + th * q
    q = r1 + (1.0 - th) * q
    return r0 + th * q


@njit(inline="always")
def poly_slope(th, r0, r1, r2, r3, r4, r5, r6, r7):
    """θ-derivative of poly_value, by the recurrence of dense.rs."""
    q = r7
    dq = 0.0
    rs = (r6, r5, r4, r3, r2, r1, r0)
    for i in range(7):
        k = 6 - i
        if k % 2 == 1:
            f, df = 1.0 - th, -1.0
        else:
            f, df = th, 1.0
        dq = df * q + f * dq
        q = rs[i] + f * q
    return dq


@njit
def locate(kind, sigma, b, h, y00, y10, k00, f10, r0, r1, r2, r3, r4, r5, r6, r7,
           a, ha, bb, hb):
    """The engine's locate_crossing (integrate/rootfind.rs) on σ(x1 − b) (kind 0) or on
    −σ x1' (kind 1) along the dense output of the step, exact at both ends."""
    fa = max(ha, 0.0)
    fb = hb
    last_side = 0
    stalls = 0
    eps = 2.220446049250313e-16
    for _ in range(400):
        width = bb - a
        floor = 2.0 * eps * max(max(abs(a), abs(bb)), 2.2250738585072014e-308)
        if width <= floor:
            break
        bisect = fa <= 0.0 or stalls >= 2
        if bisect:
            c = 0.5 * (a + bb)
        else:
            c = bb - fb * (bb - a) / (fb - fa)
        if not (c > a and c < bb):
            c = 0.5 * (a + bb)
            if not (c > a and c < bb):
                break
        if kind == 0:
            if c >= 1.0:
                x = y10
            elif c <= 0.0:
                x = y00
            else:
                x = poly_value(c, r0, r1, r2, r3, r4, r5, r6, r7)
            fc = sigma * (x - b)
        else:
            if c >= 1.0:
                v = f10
            elif c <= 0.0:
                v = k00
            else:
                v = poly_slope(c, r0, r1, r2, r3, r4, r5, r6, r7) / h
            fc = -(sigma * v)
        if fc < 0.0:
            bb = c
            fb = fc
            if last_side == -1:
                fa *= 0.5
            last_side = -1
        else:
            a = c
            fa = fc
            if last_side == 1:
                fb *= 0.5
            last_side = 1
        if not bisect and (bb - a) > 0.5 * width:
            stalls += 1
        else:
            stalls = 0
    return bb


# ---------------------------------------------------------------------------------------
# Code generation of the integrator with unrolled stages.

def _lit(x):
    return repr(float(x))


def _rhs(t_expr, ys, out, lines, ind):
    """The engine's WheelRail::rhs: dy = [v1, f1 s + a·y + a0, v2, f3 s + c·y + c3 x2³]."""
    y0, y1, y2, y3 = ys
    lines.append(f"{ind}s_ = SIN(omega * ({t_expr}) + tau)")
    lines.append(f"{ind}{out}_0 = {y1}")
    lines.append(f"{ind}{out}_1 = (cf1 * s_ + ca0) + (ca1 * {y0} + ca2 * {y1})"
                 f" + (ca3 * {y2} + ca4 * {y3})")
    lines.append(f"{ind}{out}_2 = {y3}")
    lines.append(f"{ind}{out}_3 = (cf3 * s_ + cc3 * ({y2} * {y2} * {y2}))"
                 f" + (cc0 * {y0} + cc1 * {y1}) + (cc2 * {y2} + cc4 * {y3})")


def _combine(target, weights, stages, lines, ind):
    """target_n = y_n + Σ_j (h w_j) k_j,n over the non-zero weights, in the order of j."""
    for j in stages:
        if weights[j] != 0.0:
            lines.append(f"{ind}hw{j}_ = h * {_lit(weights[j])}")
    for n in range(4):
        expr = f"y_{n}"
        for j in stages:
            if weights[j] != 0.0:
                expr = f"{expr} + hw{j}_ * k{j}_{n}"
        lines.append(f"{ind}{target}_{n} = {expr}")


def _wsum(weights, stages, n):
    terms = [f"{_lit(weights[j])} * k{j}_{n}" for j in stages if weights[j] != 0.0]
    return " + ".join(terms) if terms else "0.0"


def generate(tab):
    """The source of `integrate_to`, with DOP853's stages unrolled."""
    A, C, B, E5, E3 = tab["a"], tab["c"], tab["b"], tab["e5"], tab["e3"]
    XA, XC, D = tab["extra_a"], tab["extra_c"], tab["dense"]
    L = []
    L.append("def integrate_to(st, t_end, omega, tau, b, CF, rtol, atol, imp, cnt, record):")
    L.append("    t = st[0]")
    for n in range(4):
        L.append(f"    y_{n} = st[{S_Y + n}]")
        L.append(f"    fy_{n} = st[{S_F + n}]")
    L.append(f"    h = st[{S_H}]")
    L.append(f"    mode = int(st[{S_MODE}])")
    L.append(f"    beta_old = st[{S_BETA}]")
    L.append(f"    last_rejected = st[{S_LASTREJ}] != 0.0")
    L.append(f"    sigma = st[{S_SIGMA}]")
    L.append("    cap = imp.shape[0]")
    L.append("    acc = 0; rej = 0; evals = 0; nimp = cnt[3]; attempts = 0")
    L.append("    after_switch = False")

    def load_coeffs(ind):
        names = ["cf1", "ca1", "ca2", "ca3", "ca4", "ca0", "cf3", "cc0", "cc1", "cc2", "cc4",
                 "cc3"]
        for i, nm in enumerate(names):
            L.append(f"{ind}{nm} = CF[mode, {i}]")
    load_coeffs("    ")
    L.append("    tol_end = 4.0 * 2.220446049250313e-16 * max(abs(t_end), 1.0)")
    L.append("    while True:")
    ind = "        "
    L.append(f"{ind}remaining = t_end - t")
    L.append(f"{ind}if remaining <= tol_end:")
    L.append(f"{ind}    t = max(t_end, t)")
    L.append(f"{ind}    break")
    L.append(f"{ind}attempts += 1")
    L.append(f"{ind}if attempts > 100000000 or h <= 0.0:")
    L.append(f"{ind}    cnt[4] = 1")
    L.append(f"{ind}    break")
    L.append(f"{ind}last = h >= remaining * (1.0 - 1e-12)")
    L.append(f"{ind}if last:")
    L.append(f"{ind}    h = remaining")
    for n in range(4):
        L.append(f"{ind}k0_{n} = fy_{n}")
    for i in range(1, 12):
        _combine(f"yi{i}", A[i], range(i), L, ind)
        _rhs(f"t + {_lit(C[i])} * h", [f"yi{i}_{n}" for n in range(4)], f"k{i}", L, ind)
    _combine("y1", B, range(12), L, ind)
    # Hairer's combined 5th/3rd-order estimate, squared (stepper.rs).
    L.append(f"{ind}e5 = 0.0")
    L.append(f"{ind}e3 = 0.0")
    for n in range(4):
        L.append(f"{ind}sc = atol + rtol * max(abs(y_{n}), abs(y1_{n}))")
        L.append(f"{ind}s5 = ({_wsum(E5, range(12), n)}) / sc")
        L.append(f"{ind}s3 = ({_wsum(E3, range(12), n)}) / sc")
        L.append(f"{ind}e5 += s5 * s5")
        L.append(f"{ind}e3 += s3 * s3")
    L.append(f"{ind}deno = e5 + 0.01 * e3")
    L.append(f"{ind}err_sq = h * h * e5 * e5 / (deno * 4.0) if deno > 0.0 else 0.0")
    L.append(f"{ind}evals += 11")
    L.append(f"{ind}if err_sq > 1.0:")
    L.append(f"{ind}    rej += 1")
    L.append(f"{ind}    cnt[7 + mode] += 1")
    L.append(f"{ind}    if after_switch:")
    L.append(f"{ind}        cnt[5 + (1 - mode)] += 1")
    L.append(f"{ind}    ratio = approx_exp2(LOG2_SAFETY - HALF_EXPO * approx_log2(err_sq))")
    L.append(f"{ind}    h = h * max(ratio, FAC_MIN)")
    L.append(f"{ind}    last_rejected = True")
    L.append(f"{ind}    continue")
    L.append(f"{ind}t1 = t_end if last else t + h")
    _rhs("t1", [f"y1_{n}" for n in range(4)], "k12", L, ind)
    L.append(f"{ind}evals += 1")
    L.append(f"{ind}acc += 1")
    L.append(f"{ind}after_switch = False")
    L.append(f"{ind}cnt[9 + mode] += 1")
    # Controller.accept
    L.append(f"{ind}l2 = approx_log2(max(err_sq, 1e-300))")
    L.append(f"{ind}ratio = approx_exp2(LOG2_SAFETY - HALF_EXPO * l2 + beta_old)")
    L.append(f"{ind}ratio = min(max(ratio, FAC_MIN), FAC_MAX)")
    L.append(f"{ind}beta_old = HALF_BETA * max(l2, 2.0 * LOG2_1E_MINUS_4)")
    L.append(f"{ind}h_next = h * ratio")
    L.append(f"{ind}if last_rejected:")
    L.append(f"{ind}    h_next = min(h_next, h)")
    L.append(f"{ind}last_rejected = False")
    # Crossing detection on [0, 1] with no interior samples (the engine's default).
    L.append(f"{ind}hu = max(sigma * (y_0 - b), 0.0)")
    L.append(f"{ind}du = sigma * k0_0")
    L.append(f"{ind}hwv = sigma * (y1_0 - b)")
    L.append(f"{ind}dwv = sigma * k12_0")
    L.append(f"{ind}if hwv < 0.0 or (du < 0.0 and dwv > 0.0):")
    ind2 = ind + "    "
    # Dense output: Hermite part, three extra stages, the four DOP853 coefficients.
    for n in range(4):
        L.append(f"{ind2}diff_ = y1_{n} - y_{n}")
        L.append(f"{ind2}bspl_ = h * k0_{n} - diff_")
        L.append(f"{ind2}r0_{n} = y_{n}")
        L.append(f"{ind2}r1_{n} = diff_")
        L.append(f"{ind2}r2_{n} = bspl_")
        L.append(f"{ind2}r3_{n} = diff_ - h * k12_{n} - bspl_")
    for s in range(3):
        stage = 13 + s
        _combine(f"yx{stage}", XA[s], range(stage), L, ind2)
        _rhs(f"t + {_lit(XC[s])} * h", [f"yx{stage}_{n}" for n in range(4)], f"k{stage}",
             L, ind2)
    L.append(f"{ind2}evals += 3")
    for i in range(4):
        for n in range(4):
            L.append(f"{ind2}r{4 + i}_{n} = h * ({_wsum(D[i], range(16), n)})")
    rr = ", ".join(f"r{j}_0" for j in range(8))
    common = f"sigma, b, h, y_0, y1_0, k0_0, k12_0, {rr}"
    L.append(f"{ind2}theta = -1.0")
    L.append(f"{ind2}if hwv < 0.0:")
    L.append(f"{ind2}    theta = locate(0, {common}, 0.0, hu, 1.0, hwv)")
    L.append(f"{ind2}else:")
    L.append(f"{ind2}    tmin = locate(1, {common}, 0.0, -du, 1.0, -dwv)")
    L.append(f"{ind2}    if tmin >= 1.0:")
    L.append(f"{ind2}        xm = y1_0")
    L.append(f"{ind2}    elif tmin <= 0.0:")
    L.append(f"{ind2}        xm = y_0")
    L.append(f"{ind2}    else:")
    L.append(f"{ind2}        xm = poly_value(tmin, {rr})")
    L.append(f"{ind2}    hmin = sigma * (xm - b)")
    L.append(f"{ind2}    if hmin < 0.0:")
    L.append(f"{ind2}        theta = locate(0, {common}, 0.0, hu, tmin, hmin)")
    L.append(f"{ind2}if theta >= 0.0:")
    ind3 = ind2 + "    "
    L.append(f"{ind3}if theta >= 1.0:")
    L.append(f"{ind3}    tc = t1")
    for n in range(4):
        L.append(f"{ind3}    ys_{n} = y1_{n}")
    L.append(f"{ind3}else:")
    L.append(f"{ind3}    tc = t + theta * h")
    for n in range(4):
        L.append(f"{ind3}    ys_{n} = poly_value(theta, "
                 + ", ".join(f"r{j}_{n}" for j in range(8)) + ")")
    # A rising crossing (σ = −1 before it) is an impact: record (t, x1', x2, x2').
    L.append(f"{ind3}if sigma < 0.0 and record and nimp < cap:")
    L.append(f"{ind3}    imp[nimp, 0] = tc")
    L.append(f"{ind3}    imp[nimp, 1] = ys_1")
    L.append(f"{ind3}    imp[nimp, 2] = ys_2")
    L.append(f"{ind3}    imp[nimp, 3] = ys_3")
    L.append(f"{ind3}    nimp += 1")
    # Switch: remember this mode's step, take the new mode's, a fresh derivative.
    L.append(f"{ind3}st[{S_HMEM} + mode] = h_next")
    L.append(f"{ind3}st[{S_HSET} + mode] = 1.0")
    L.append(f"{ind3}mode = 1 - mode")
    L.append(f"{ind3}after_switch = True")
    L.append(f"{ind3}sigma = -sigma")
    load_coeffs(ind3)
    L.append(f"{ind3}h = st[{S_HMEM} + mode] if st[{S_HSET} + mode] != 0.0 else h_next")
    L.append(f"{ind3}t = tc")
    for n in range(4):
        L.append(f"{ind3}y_{n} = ys_{n}")
    _rhs("t", [f"y_{n}" for n in range(4)], "fy", L, ind3)
    L.append(f"{ind3}evals += 1")
    L.append(f"{ind3}continue")
    L.append(f"{ind}t = t1")
    for n in range(4):
        L.append(f"{ind}y_{n} = y1_{n}")
        L.append(f"{ind}fy_{n} = k12_{n}")
    L.append(f"{ind}h = h_next")
    # Store the solver state back.
    L.append("    st[0] = t")
    for n in range(4):
        L.append(f"    st[{S_Y + n}] = y_{n}")
        L.append(f"    st[{S_F + n}] = fy_{n}")
    L.append(f"    st[{S_H}] = h")
    L.append(f"    st[{S_MODE}] = float(mode)")
    L.append(f"    st[{S_BETA}] = beta_old")
    L.append(f"    st[{S_LASTREJ}] = 1.0 if last_rejected else 0.0")
    L.append(f"    st[{S_SIGMA}] = sigma")
    L.append("    cnt[0] += acc; cnt[1] += rej; cnt[2] += evals; cnt[3] = nimp")
    L.append("    return t")
    return "\n".join(L) + "\n"


def load_tableaux():
    out = subprocess.run([WORKPRECISION, "--tableaux"], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)["dop853"]


_INTEGRATE = None
# The sine of the forcing: "fast" (the engine's, the default) or "libm" (math.sin).
SINE = os.environ.get("PEER_SINE", "fast")


def kernel():
    """The jitted, unrolled integrator (generated and compiled once per process)."""
    global _INTEGRATE
    if _INTEGRATE is None:
        src = generate(load_tableaux())
        sine = {"fast": fast_sin, "libm": njit(inline="always")(lambda x: math.sin(x))}[SINE]
        ns = dict(math=math, SIN=sine, approx_log2=approx_log2, approx_exp2=approx_exp2,
                  poly_value=poly_value, locate=locate, LOG2_SAFETY=LOG2_SAFETY,
                  HALF_EXPO=HALF_EXPO, HALF_BETA=HALF_BETA, FAC_MIN=FAC_MIN,
                  FAC_MAX=FAC_MAX, LOG2_1E_MINUS_4=LOG2_1E_MINUS_4)
        exec(compile(src, "<numba_dop853_peer generated>", "exec"), ns)
        _INTEGRATE = njit(ns["integrate_to"])
    return _INTEGRATE


@njit
def start_state(t0, y, CF, b, omega, tau, rtol, atol):
    """The engine's Solver::new: the initial mode and side, f(t0, y0) and hinit's step."""
    st = np.zeros(STATE_LEN)
    mode = 1 if (y[0] > b or (y[0] == b and y[1] > 0.0)) else 0
    f = np.zeros(4)
    c = CF[mode]
    s = fast_sin(omega * t0 + tau)
    f[0] = y[1]
    f[1] = (c[0] * s + c[5]) + (c[1] * y[0] + c[2] * y[1]) + (c[3] * y[2] + c[4] * y[3])
    f[2] = y[3]
    f[3] = (c[6] * s + c[11] * (y[2] * y[2] * y[2])) + (c[7] * y[0] + c[8] * y[1]) + (
        c[9] * y[2] + c[10] * y[3])
    # hinit (HNW I, §II.4), as stepper.rs.
    dnf = 0.0
    dny = 0.0
    for i in range(4):
        sc = atol + rtol * abs(y[i])
        dnf += (f[i] / sc) ** 2
        dny += (y[i] / sc) ** 2
    dnf = math.sqrt(dnf / 4.0)
    dny = math.sqrt(dny / 4.0)
    h = 1e-6 if (dnf <= 1e-10 or dny <= 1e-10) else 0.01 * dny / dnf
    y1 = y + h * f
    s = fast_sin(omega * (t0 + h) + tau)
    f1 = np.empty(4)
    f1[0] = y1[1]
    f1[1] = (c[0] * s + c[5]) + (c[1] * y1[0] + c[2] * y1[1]) + (c[3] * y1[2] + c[4] * y1[3])
    f1[2] = y1[3]
    f1[3] = (c[6] * s + c[11] * (y1[2] * y1[2] * y1[2])) + (c[7] * y1[0] + c[8] * y1[1]) + (
        c[9] * y1[2] + c[10] * y1[3])
    d2 = 0.0
    for i in range(4):
        sc = atol + rtol * abs(y[i])
        d2 += ((f1[i] - f[i]) / sc) ** 2
    der2 = math.sqrt(d2 / 4.0) / h
    der12 = max(der2, dnf)
    if der12 <= 1e-15:
        h1 = max(h * 1e-3, 1e-6)
    else:
        h1 = (0.01 / der12) ** (1.0 / 8.0)
    st[S_T] = t0
    st[S_Y:S_Y + 4] = y
    st[S_F:S_F + 4] = f
    st[S_H] = min(100.0 * h, h1)
    st[S_MODE] = mode
    st[S_BETA] = _BETA * LOG2_1E_MINUS_4
    g = y[0] - b
    side = 1.0 if g > 0.0 else (-1.0 if g < 0.0 else (
        1.0 if f[0] > 0.0 else (-1.0 if f[0] < 0.0 else -1.0)))
    st[S_SIGMA] = side
    return st


class Peer:
    """One trajectory of the peer, from rest at t = 0 (as `sections`)."""

    def __init__(self, omega, rtol, atol, capacity):
        p = dict(PAPER, omega=omega)
        self.omega, self.tau, self.b = omega, p["tau"], p["b"]
        self.rtol, self.atol = rtol, atol
        self.period = 2.0 * math.pi / omega
        self.CF = mode_coefficients(p)
        self.st = start_state(0.0, np.zeros(4), self.CF, self.b, omega, self.tau, rtol, atol)
        self.imp = np.zeros((capacity, 4))
        self.cnt = np.zeros(11, dtype=np.int64)
        self.cnt[C_EVALS] = 2  # f(t0, y0) and hinit's evaluation, as the engine counts

    def integrate_to(self, t_end, record=True):
        kernel()(self.st, t_end, self.omega, self.tau, self.b, self.CF, self.rtol, self.atol,
                 self.imp, self.cnt, record)
        if self.cnt[C_ERR]:
            raise RuntimeError(f"peer failed at t = {self.st[S_T]}")

    def impacts(self):
        return self.imp[:self.cnt[C_IMP]]


def engine(*args, binary=SECTIONS):
    out = subprocess.run([binary, *map(str, args)], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)


def cmd_check(a):
    ref = engine("run", a.omega, a.periods, a.rtol, a.atol)
    peer = Peer(a.omega, a.rtol, a.atol, 8 * a.periods + 8)
    peer.integrate_to(a.periods * peer.period)
    pi = peer.impacts()
    ei = np.array(ref["impacts"])
    print(f"engine: {ref['accepted']} accepted, {ref['rejected']} rejected, "
          f"{ref['rhs_evals']} f-evals, {len(ei)} impacts")
    print(f"peer:   {peer.cnt[C_ACC]} accepted, {peer.cnt[C_REJ]} rejected "
          f"({peer.cnt[C_REJ_IN]} of them right after entering contact, "
          f"{peer.cnt[C_REJ_OUT]} right after leaving it; {peer.cnt[C_REJ_FREE]} in free "
          f"flight, {peer.cnt[C_REJ_CONTACT]} in contact; accepted {peer.cnt[C_ACC_FREE]} "
          f"free, {peer.cnt[C_ACC_CONTACT]} in contact), "
          f"{peer.cnt[C_EVALS]} f-evals, {len(pi)} impacts")
    if len(pi) != len(ei):
        print("FAIL: different numbers of impacts")
        return 1
    scale = np.maximum(1.0, np.abs(ei))
    dev = np.abs(pi - ei) / scale
    worst = float(dev.max()) if len(ei) else 0.0
    fstate = float(np.max(np.abs(peer.st[S_Y:S_Y + 4] - np.array(ref["state"]))))
    print(f"largest difference on the section points (relative to max(1, |value|)): "
          f"{worst:.3e}; final state: {fstate:.3e}")
    same = (peer.cnt[C_ACC] == ref["accepted"] and peer.cnt[C_REJ] == ref["rejected"]
            and peer.cnt[C_EVALS] == ref["rhs_evals"])
    print("step counts identical" if same else "step counts differ")
    ok = worst <= 1e-10
    print("PASS: within 1e-10" if ok else "FAIL: beyond 1e-10")
    return 0 if ok else 1


def peer_period_run(omega, periods, rtol, atol):
    peer = Peer(omega, rtol, atol, 8 * periods + 8)
    start = time.thread_time()
    peer.integrate_to(periods * peer.period)
    cpu = time.thread_time() - start
    return cpu, peer


def spread(xs):
    return f"median {statistics.median(xs):.2f} (min {min(xs):.2f}, max {max(xs):.2f})"


def old_peer_run(omega, periods, rtol, atol):
    """scripts/numba_peers.py's DOP853 (tableau loops, events by re-integration) over the
    same run: from rest to the first impact after `periods` periods."""
    import numba_peers as npeer
    tab = load_tableaux()
    P = npeer.PAPER.copy()
    P[0] = omega
    arr = lambda k: np.array(tab[k], dtype=np.float64)  # noqa: E731
    start = time.thread_time()
    _, _, attempts, evals = npeer.impact_after(
        1, 0.0, np.zeros(4), periods * 2.0 * math.pi / omega, P, arr("a"), arr("c"), arr("b"),
        arr("e5"), arr("e3"), rtol, atol, 1.0 / 8.0 - 0.04 * 0.2, 0.04, 0.333, 6.0, False)
    return time.thread_time() - start, attempts


def cmd_period(a):
    sys.path.insert(0, HERE)
    kernel()
    peer_period_run(a.omega, 10, a.rtol, a.atol)  # compile outside the timing
    old_peer_run(a.omega, 10, a.rtol, a.atol)
    e_us, p_us, o_us, loads = [], [], [], []
    for r in range(a.repeat):
        loads.append(os.getloadavg()[0])
        ref = engine("run", a.omega, a.periods, a.rtol, a.atol, 0)
        cpu, peer = peer_period_run(a.omega, a.periods, a.rtol, a.atol)
        ocpu, oatt = old_peer_run(a.omega, a.periods, a.rtol, a.atol)
        e_us.append(ref["cpu_s"] / a.periods * 1e6)
        p_us.append(cpu / a.periods * 1e6)
        o_us.append(ocpu / a.periods * 1e6)
        print(f"repeat {r}: load {loads[-1]:.2f}: wheelrail {e_us[-1]:.2f} µs/period, "
              f"peer {p_us[-1]:.2f}, old peer {o_us[-1]:.2f}; wheelrail/peer "
              f"{e_us[-1] / p_us[-1]:.3f}", flush=True)
    per = a.periods
    print(f"steps per period: wheelrail {ref['accepted'] / per:.2f} accepted + "
          f"{ref['rejected'] / per:.2f} rejected, {ref['rhs_evals'] / per:.1f} f-evals; "
          f"peer {peer.cnt[C_ACC] / per:.2f} + {peer.cnt[C_REJ] / per:.2f}, "
          f"{peer.cnt[C_EVALS] / per:.1f} f-evals; old peer {oatt / per:.2f} attempts")
    print(f"µs/period: wheelrail {spread(e_us)}; peer {spread(p_us)}; old peer "
          f"{spread(o_us)}")
    print(f"wheelrail/peer {spread([e / p for e, p in zip(e_us, p_us)])}; wheelrail/old "
          f"peer {spread([e / o for e, o in zip(e_us, o_us)])}; load {spread(loads)}")


def _sweep_chunk(args):
    omegas, transient, record, rtol, atol = args
    out = []
    for omega in omegas:
        peer = Peer(omega, rtol, atol, 8 * record + 8)
        peer.integrate_to(transient * peer.period, record=False)
        peer.integrate_to((transient + record) * peer.period, record=True)
        imp = peer.impacts()
        out.append((len(imp), float(imp[:, 1].sum())))
    return out


def peer_sweep(points, procs, transient, record, rtol, atol):
    omegas = [1.08 + 0.07 * i / (points - 1) for i in range(points)]
    chunks = [(omegas[i::4 * procs], transient, record, rtol, atol) for i in range(4 * procs)]
    wall = time.perf_counter()
    cpu0 = _children_cpu()
    pool = multiprocessing.get_context("fork").Pool(procs)
    res = pool.map(_sweep_chunk, chunks, chunksize=1)
    pool.close()
    pool.join()
    wall = time.perf_counter() - wall
    cpu = _children_cpu() - cpu0
    flat = [x for r in res for x in r]
    return wall, cpu, sum(x[0] for x in flat), sum(x[1] for x in flat)


def _children_cpu():
    import resource
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def cmd_ab(a):
    """Two builds of the engine's `sections` (a copy of the old one, `--base`, and this
    tree's), alternating: CPU time per period and whether their results are identical."""
    t_a, t_b, loads = [], [], []
    for r in range(a.repeat):
        loads.append(os.getloadavg()[0])
        ra = engine("run", a.omega, a.periods, a.rtol, a.atol, binary=a.base)
        rb = engine("run", a.omega, a.periods, a.rtol, a.atol)
        t_a.append(ra["cpu_s"] / a.periods * 1e6)
        t_b.append(rb["cpu_s"] / a.periods * 1e6)
        print(f"repeat {r}: load {loads[-1]:.2f}: base {t_a[-1]:.2f} µs/period, "
              f"this tree {t_b[-1]:.2f} µs/period, ratio {t_b[-1] / t_a[-1]:.3f}", flush=True)
    same = all(ra[k] == rb[k] for k in ("accepted", "rejected", "rhs_evals", "state",
                                        "impacts_total"))
    print(f"base: {ra['accepted']} accepted, {ra['rejected']} rejected, {ra['rhs_evals']} "
          f"f-evals; this tree: {rb['accepted']}, {rb['rejected']}, {rb['rhs_evals']}; "
          f"final states and counters {'identical' if same else 'DIFFERENT'}")
    ratios = [b / x for x, b in zip(t_a, t_b)]
    print(f"base µs/period {spread(t_a)}; this tree {spread(t_b)}; ratio {spread(ratios)}; "
          f"load {spread(loads)}")


def cmd_sweep(a):
    kernel()
    _sweep_chunk(([1.15], 2, 2, a.rtol, a.atol))  # compile before forking
    ew, pw, ec, pc, loads = [], [], [], [], []
    for r in range(a.repeat):
        loads.append(os.getloadavg()[0])
        ref = engine("sweep", a.points, 2, a.transient, a.record, a.rtol, a.atol)
        wall, cpu, nimp, chk = peer_sweep(a.points, 2, a.transient, a.record, a.rtol, a.atol)
        ew.append(ref["wall_s"])
        pw.append(wall)
        ec.append(ref["cpu_s"])
        pc.append(cpu)
        print(f"repeat {r}: load {loads[-1]:.2f}: wheelrail (2 threads) {ew[-1]:.3f} s wall, "
              f"{ec[-1]:.3f} s CPU, {ref['impacts']} impacts (x1' sum "
              f"{ref['checksum_v1']:.12g}); peer (2 processes) {wall:.3f} s wall, "
              f"{cpu:.3f} s CPU, {nimp} impacts (x1' sum {chk:.12g}); wall ratio "
              f"{ew[-1] / pw[-1]:.3f}, CPU ratio {ec[-1] / pc[-1]:.3f}", flush=True)
    print(f"wall: wheelrail s {spread(ew)}; peer s {spread(pw)}; ratio "
          f"{spread([e / p for e, p in zip(ew, pw)])}")
    print(f"CPU: wheelrail s {spread(ec)}; peer s {spread(pc)}; ratio "
          f"{spread([e / p for e, p in zip(ec, pc)])}; load {spread(loads)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("check", "period", "sweep", "ab"):
        s = sub.add_parser(name)
        s.add_argument("--base", default=SECTIONS, help="ab: the other sections binary")
        s.add_argument("--omega", type=float, default=1.15)
        s.add_argument("--rtol", type=float, default=1e-9)
        s.add_argument("--atol", type=float, default=1e-11)
        s.add_argument("--repeat", type=int, default=5)
        s.add_argument("--periods", type=int, default=2000 if name == "check" else 20000)
        s.add_argument("--points", type=int, default=200)
        s.add_argument("--transient", type=int, default=500)
        s.add_argument("--record", type=int, default=100)
    a = ap.parse_args()
    return {"check": cmd_check, "period": cmd_period, "sweep": cmd_sweep, "ab": cmd_ab}[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main() or 0)
