"""numba-jitted peers of wheelrail: Dormand-Prince 5(4) and DOP853 for the one-sided
wheel-rail model of paper Eq 8 (the `paper` preset), with exact event location, written as a
careful numba user would: @njit(nopython) throughout, preallocated float64 arrays, no Python
objects inside the loop, the tableaux as arrays.

The step control is the same as wheelrail's (Hairer's PI controller: DP5 expo 0.17,
beta 0.04, factors [0.2, 10]; DOP853 expo 0.117, beta 0.04, factors [0.333, 6]; safety 0.9;
scaled RMS norms; DOP853's combined 5th/3rd-order estimate), and the step size of each
contact mode is remembered across switches, as wheelrail does.

Event location: a step whose end lies on the other side of x1 = b is re-integrated from its
start with sub-steps θh, and θ is found by the Illinois variant of regula falsi to
floating-point resolution. The located state is then the method's own solution at the
crossing (as exact as a dense output of the method's order, and exact for DOP853's order 8
too). The start of the next step is the crossing, with a fresh derivative.

The coefficients come from wheelrail's tableaux (`workprecision --tableaux`), so both sides
integrate with the very same numbers.
"""
import math

import numpy as np
from numba import njit

# omega, tau, b, zeta, mu_m, mu_c2, mu_c3, mu_k21, mu_k22, mu_k3, p2, forcing
PAPER = np.array([1.15, 0.0, 0.55, 0.013, 1.39, 0.714, 0.039, 0.9125, 1091.0, 34125.0, 0.4,
                  1.0])


@njit(cache=True)
def rhs(t, y, mode, P, out):
    omega, tau, b, zeta, mu_m = P[0], P[1], P[2], P[3], P[4]
    mu_c2, mu_c3, mu_k21, mu_k22, mu_k3, p2, forcing = P[5], P[6], P[7], P[8], P[9], P[10], P[11]
    h = 1.0 if mode == 1 else 0.0
    s = forcing * math.sin(omega * t + tau)
    x1, v1, x2, v2 = y[0], y[1], y[2], y[3]
    tz = 2.0 * zeta
    out[0] = v1
    out[1] = ((1.0 - p2) * s - tz * (1.0 + mu_c3 * h) * v1 + tz * v2 - x1 + x2
              - mu_k3 * h * (x1 - b))
    out[2] = v2
    out[3] = (p2 * s + tz * v1 - tz * (1.0 + mu_c2) * v2 + x1 - (1.0 + mu_k21) * x2
              - mu_k22 * x2 * x2 * x2) / mu_m


@njit(cache=True)
def step(t, y, h, mode, P, A, C, B, K, ytmp, y1):
    """One explicit RK step: K[0] must hold f(t, y); fills K[1:S] and y1."""
    S = A.shape[0]
    for i in range(1, S):
        for n in range(4):
            acc = y[n]
            for j in range(i):
                a = A[i, j]
                if a != 0.0:
                    acc += h * a * K[j, n]
            ytmp[n] = acc
        rhs(t + C[i] * h, ytmp, mode, P, K[i])
    for n in range(4):
        acc = y[n]
        for j in range(S):
            bj = B[j]
            if bj != 0.0:
                acc += h * bj * K[j, n]
        y1[n] = acc


@njit(cache=True)
def error_sq(kind, y, y1, h, K, E, E3, rtol, atol):
    S = E.shape[0]
    if kind == 0:
        s = 0.0
        for n in range(4):
            e = 0.0
            for j in range(S):
                e += E[j] * K[j, n]
            sc = atol + rtol * max(abs(y[n]), abs(y1[n]))
            r = h * e / sc
            s += r * r
        return s / 4.0
    e5 = 0.0
    e3 = 0.0
    for n in range(4):
        s5 = 0.0
        s3 = 0.0
        for j in range(S):
            s5 += E[j] * K[j, n]
            s3 += E3[j] * K[j, n]
        sc = atol + rtol * max(abs(y[n]), abs(y1[n]))
        e5 += (s5 / sc) ** 2
        e3 += (s3 / sc) ** 2
    deno = e5 + 0.01 * e3
    if deno <= 0.0:
        return 0.0
    return h * h * e5 * e5 / (deno * 4.0)


@njit(cache=True)
def locate(t, y, h, mode, P, A, C, B, K, ytmp, ysub, sigma):
    """θ in (0, 1] where σ(x1 − b) turns negative on sub-steps θh from (t, y), by Illinois."""
    b = P[2]
    f0 = K[0].copy()
    a, fa = 0.0, sigma * (y[0] - b)
    if fa < 0.0:
        fa = 0.0
    c, fc = 1.0, -1.0
    step(t, y, h, mode, P, A, C, B, K, ytmp, ysub)
    fc = sigma * (ysub[0] - b)
    side = 0
    for _ in range(200):
        if c - a <= 4e-16:
            break
        m = c - fc * (c - a) / (fc - fa)
        if not (m > a and m < c):
            m = 0.5 * (a + c)
        K[0, :] = f0
        step(t, y, m * h, mode, P, A, C, B, K, ytmp, ysub)
        fm = sigma * (ysub[0] - b)
        if fm < 0.0:
            c, fc = m, fm
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = m, fm
            if side == 1:
                fc *= 0.5
            side = 1
    K[0, :] = f0
    step(t, y, c * h, mode, P, A, C, B, K, ytmp, ysub)
    return c


@njit(cache=True)
def impact_after(kind, t0, y0, t_section, P, A, C, B, E, E3, rtol, atol, expo, beta, fmin,
                 fmax, fsal):
    """Integrates from (t0, y0) in free flight to t_section, then to the next impact (x1 = b
    entering the rail). Returns t, the state there, and the attempts and f-evaluations."""
    S = A.shape[0]
    K = np.zeros((S + 1, 4))
    ytmp = np.zeros(4)
    y1 = np.zeros(4)
    ysub = np.zeros(4)
    y = y0.copy()
    t = t0
    b = P[2]
    mode = 1 if y[0] > b or (y[0] == b and y[1] > 0.0) else 0
    f = np.zeros(4)
    rhs(t, y, mode, P, f)
    evals = 1
    attempts = 0
    hmode = np.array([1e-3, 1e-5])
    h = hmode[mode]
    err_old = 1e-4
    rejected = False
    while True:
        target_reached = t >= t_section
        if not target_reached:
            h = min(h, t_section - t)
        K[0, :] = f
        step(t, y, h, mode, P, A, C, B, K, ytmp, y1)
        evals += S - 1
        attempts += 1
        err = error_sq(kind, y, y1, h, K, E, E3, rtol, atol)
        if err > 1.0:
            h *= max(fmin, 0.9 * err ** (-0.5 * expo))
            rejected = True
            continue
        fac = 0.9 * err ** (-0.5 * expo) * err_old ** beta if err > 0.0 else fmax
        fac = min(fmax, max(fmin, fac))
        err_old = max(math.sqrt(err), 1e-4)
        h_next = h * fac
        if rejected:
            h_next = min(h_next, h)
        rejected = False
        sigma = 1.0 if mode == 1 else -1.0  # side of x1 − b: +1 in contact
        if sigma * (y1[0] - b) < 0.0:
            theta = locate(t, y, h, mode, P, A, C, B, K, ytmp, ysub, sigma)
            evals += 0  # counted below
            t = t + theta * h
            for n in range(4):
                y[n] = ysub[n]
            hmode[mode] = h_next
            entering = mode == 0
            mode = 1 - mode
            rhs(t, y, mode, P, f)
            evals += 1
            h = hmode[mode]
            if entering and t > t_section:
                return t, y, attempts, evals
            continue
        t = t + h
        for n in range(4):
            y[n] = y1[n]
        if fsal:
            for n in range(4):
                f[n] = K[S - 1, n]
        else:
            rhs(t, y, mode, P, f)
            evals += 1
        h = h_next
