"""The half car of ``wheelrail::vehicle`` (docs/vehicle.md) as a :class:`wheelrail.System`
with numba cfuncs: one side of a vehicle, its car body and two bogie frames with bounce and
pitch, four wheels with the Hertz contact and Hunt-Crossley damping, each forced by the
weld joint with the delay 2π a_j/Λ of its axle: 10 degrees of freedom, 20 state components.

The model is assembled here from its equations (a mass, stiffness and damping matrix from
the connections, the cubic air springs, the Hertz forces), written again in Python rather
than bound from Rust, so that python/tests/test_vehicle.py can hold the two against each
other. Run it for the orbit, its multipliers and a short continuation in ω (to the grazing)::

    python python/examples/vehicle.py

Needs numba (``pip install numba``).
"""

from __future__ import annotations

import math

import numpy as np

import wheelrail as wr

DOF, STATE, WHEELS = 10, 20, 4
BODY_BOUNCE, BODY_PITCH = 8, 9

# The paper's printed set (section 5) for the wheel, primary suspension and air spring.
PAPER = dict(b=0.55, mu_m=1.39, mu_c2=0.714, mu_k21=0.9125, mu_k22=1091.0, p2=0.4, tau=0.0)
# Table 2: M1 (kg), K1 (N/m), C1 (N s/m); the weld joint's depths δ1, δ2 (mm).
M1, K1, C1 = 950.0, 2.4e6, 21e3
DELTA1, DELTA2 = 0.3, 0.2
# The paper's printed (speed km/h, ω) pairs, for its empirical speed map v = a ω.
SPEED_PAIRS = [(246.0, 1.08), (263.0, 1.15), (259.0, 1.1382), (250.0, 1.0972),
               (256.0, 1.1245), (249.4, 1.0945)]
# Huo & Dai, Shock and Vibration 2019, 2015465, Table 1: car body mass and pitch inertia,
# bogie mass and pitch inertia, semi-distance of the bogie centres, semi-wheelbase.
MC, ICY, MT, ITY, LC, LT = 34_500.0, 1_560_400.0, 3500.0, 1722.0, 8.75, 1.25
FORCING = 70.0  # the joint force amplitude in units of K1 L: an assumption (docs/vehicle.md)


def bogie_bounce(i):
    return WHEELS + 2 * i


def bogie_pitch(i):
    return WHEELS + 2 * i + 1


def wheel_place(j):
    """The bogie of wheel j and the sign of its axle (+1 front, −1 rear)."""
    return j // 2, 1.0 if j % 2 == 0 else -1.0


def parameters(omega=0.9, forcing=FORCING):
    """Every number of the model, derived as docs/vehicle.md states."""
    length = math.hypot(DELTA1, DELTA2) * 1e-3
    a_v = sum(v * w for v, w in SPEED_PAIRS) / sum(w * w for _, w in SPEED_PAIRS)
    hertz = wr.Model().params  # the built-in hertz law's μkH and α
    return dict(
        PAPER,
        omega=omega,
        zeta=C1 / (2 * math.sqrt(K1 * M1)),
        forcing=forcing,
        mu_kh=float(hertz["mu_kh"]),
        hc_alpha=float(hertz["hc_alpha"]),
        gravity=9.80665 * M1 / (K1 * length),
        wavelength=2 * math.pi * (a_v / 3.6) * math.sqrt(M1 / K1),
        rho_t=ITY / (MT * LT ** 2),
        mu_c=MC / 2 / M1,
        rho_c=ICY / (MC * LC ** 2),
        axles=(0.0, 2 * LT, 2 * LC, 2 * LC + 2 * LT),
    )


def matrices(p):
    """M⁻¹K, M⁻¹C, the forcing directions, the air-spring vectors and their cubic
    coefficients, the gravity accelerations and the delays of the half car."""
    mass = np.ones(DOF)
    for i in range(2):
        mass[bogie_bounce(i)] = 2 * p["mu_m"]
        mass[bogie_pitch(i)] = 2 * p["mu_m"] * p["rho_t"]
    mass[BODY_BOUNCE] = p["mu_c"]
    mass[BODY_PITCH] = p["mu_c"] * p["rho_c"]
    k = np.zeros((DOF, DOF))
    c = np.zeros((DOF, DOF))
    forcing = np.zeros((WHEELS, DOF))
    two_zeta = 2 * p["zeta"]
    for j in range(WHEELS):
        i, sign = wheel_place(j)
        w = np.zeros(DOF)
        w[j], w[bogie_bounce(i)], w[bogie_pitch(i)] = 1.0, -1.0, -sign
        k += np.outer(w, w)
        c += two_zeta * np.outer(w, w)
        forcing[j, j] = p["forcing"] * (1 - p["p2"])
        forcing[j, bogie_bounce(i)] = p["forcing"] * p["p2"]
        forcing[j, bogie_pitch(i)] = p["forcing"] * p["p2"] * sign
    air = np.zeros((2, DOF))
    for i in range(2):
        air[i, bogie_bounce(i)], air[i, BODY_BOUNCE] = 1.0, -1.0
        air[i, BODY_PITCH] = -1.0 if i == 0 else 1.0
        k += 2 * p["mu_k21"] * np.outer(air[i], air[i])
        c += 2 * two_zeta * p["mu_c2"] * np.outer(air[i], air[i])
    gravity = np.zeros(DOF)
    gravity[[0, 1, 2, 3, bogie_bounce(0), bogie_bounce(1), BODY_BOUNCE]] = p["gravity"]
    cubic = 2 * p["mu_k22"] * air / mass[None, :]
    delays = np.array([2 * math.pi * a / p["wavelength"] for a in p["axles"]])
    return k / mass[:, None], c / mass[:, None], forcing / mass[None, :], air, cubic, gravity, delays


def static_equilibrium(p):
    """The closed-form rest state under gravity (docs/vehicle.md)."""
    load = p["gravity"] * (1 + p["mu_m"] + p["mu_c"] / 4)
    x = p["b"] + (load / p["mu_kh"]) ** (2 / 3)
    z = x - (p["gravity"] - load)
    target = -p["mu_c"] * p["gravity"] / 2
    s = 0.0
    for _ in range(100):
        s -= (2 * p["mu_k21"] * s + 2 * p["mu_k22"] * s ** 3 - target) / (
            2 * p["mu_k21"] + 6 * p["mu_k22"] * s * s)
    q = np.zeros(DOF)
    q[:WHEELS] = x
    q[bogie_bounce(0)] = q[bogie_bounce(1)] = z
    q[BODY_BOUNCE] = z - s
    y = np.zeros(STATE)
    y[0::2] = q
    return y


def compiled(p):
    """The vector field and its Jacobian as numba cfuncs (the matrices frozen in)."""
    import numba

    stiff, damp, forcing, air, cubic, gravity, delays = matrices(p)

    @numba.cfunc(wr.RHS_SIGNATURE)
    def rhs(t, y, dy, mode, q):
        omega, tau, b, kh, alpha = q[0], q[1], q[2], q[3], q[4]
        s0 = 0.0
        s1 = 0.0
        for m in range(DOF):
            s0 += air[0, m] * y[2 * m]
            s1 += air[1, m] * y[2 * m]
        for r in range(DOF):
            a = gravity[r] - cubic[0, r] * s0 ** 3 - cubic[1, r] * s1 ** 3
            for m in range(DOF):
                a -= stiff[r, m] * y[2 * m] + damp[r, m] * y[2 * m + 1]
            for j in range(WHEELS):
                a += forcing[j, r] * math.sin(omega * t + tau - delays[j])
            if r < WHEELS:
                delta = y[2 * r] - b
                if delta > 0.0:
                    g = 1.0 + 1.5 * alpha * y[2 * r + 1]
                    if g > 0.0:
                        a -= kh * delta * math.sqrt(delta) * g
            dy[2 * r] = y[2 * r + 1]
            dy[2 * r + 1] = a

    @numba.cfunc(wr.JACOBIAN_SIGNATURE)
    def jac(t, y, out, mode, q):
        b, kh, alpha = q[2], q[3], q[4]
        for n in range(STATE * STATE):
            out[n] = 0.0
        s0 = 0.0
        s1 = 0.0
        for m in range(DOF):
            s0 += air[0, m] * y[2 * m]
            s1 += air[1, m] * y[2 * m]
        for r in range(DOF):
            out[(2 * r) * STATE + 2 * r + 1] = 1.0
            row = (2 * r + 1) * STATE
            for m in range(DOF):
                out[row + 2 * m] = (-stiff[r, m] - 3 * cubic[0, r] * s0 * s0 * air[0, m]
                                    - 3 * cubic[1, r] * s1 * s1 * air[1, m])
                out[row + 2 * m + 1] = -damp[r, m]
            if r < WHEELS:
                delta = y[2 * r] - b
                if delta > 0.0:
                    g = 1.0 + 1.5 * alpha * y[2 * r + 1]
                    if g > 0.0:
                        sq = math.sqrt(delta)
                        out[row + 2 * r] -= 1.5 * kh * sq * g
                        out[row + 2 * r + 1] -= 1.5 * alpha * kh * delta * sq

    return rhs, jac


def half_car(omega=0.9, forcing=FORCING):
    """The half car as a :class:`wheelrail.System` of 20 components: surface j is wheel j's
    contact x_j = b, the mode the bit mask of the wheels in contact."""
    p = parameters(omega, forcing)
    rhs, jac = compiled(p)
    b = p["b"]

    def on_crossing(k, direction, mode, t, y):
        return mode | (1 << k) if direction == "rising" else mode & ~(1 << k)

    def initial_mode(t, y):
        return sum(1 << j for j in range(WHEELS) if y[2 * j] > b)

    surfaces = [wr.Plane([1.0 if i == 2 * j else 0.0 for i in range(STATE)], b)
                for j in range(WHEELS)]
    names = [f"{n}{s}" for n in ("x1", "x2", "x3", "x4", "z1", "u1", "z2", "u2", "zc", "uc")
             for s in ("", "'")]
    system = wr.System(STATE, rhs, jacobian=jac, surfaces=surfaces, on_crossing=on_crossing,
                       initial_mode=initial_mode,
                       params={"omega": p["omega"], "tau": p["tau"], "b": b,
                               "mu_kh": p["mu_kh"], "hc_alpha": p["hc_alpha"]},
                       names=names, forcing="omega", phase="tau",
                       impact_surface=(0, "rising"))
    return system, p


def main():
    system, p = half_car(0.9)
    rest = static_equilibrium(p)
    o = system.orbit(rest, transient=300)
    lead = o.multipliers[0]
    print(f"ω = 0.9: q = {o.q}, residual {o.residual:.1e}, stable {o.stable}, "
          f"largest |μ| = {abs(lead):.6f} ({lead:.6f}), Jacobian: {o.jacobian}")
    # Arclength steps as in the Rust example: the states are large beside ω.
    c = system.continuation("omega", 0.9, 1.03, o.state, max_points=40, step=0.5, step_max=2.0)
    print(f"continuation to ω = 1.03: {len(c.main.states)} points, bifurcations "
          f"{[(b.kind, round(b.value, 6)) for b in c.bifurcations]}")


if __name__ == "__main__":
    main()
