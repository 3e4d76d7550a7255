"""A user `wr.System` through the analyses (issue 16): shooting with Floquet multipliers,
continuation with located bifurcations and the Lyapunov spectrum, each against a closed
form or a published value named in the test."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

import wheelrail as wr

CENTRAL = "central differences, step ε^(1/3)·max(|x|,1)"

# Lorenz σ = 10, ρ = 28, β = 8/3.
SIGMA, RHO, BETA = 10.0, 28.0, 8.0 / 3.0
# Sprott, "Lyapunov exponent spectrum of the Lorenz system" (known-values.md): λ = (0.9056,
# 0, −14.5723); ChaosTools.jl's tests accept λ1 in (0.85, 0.95).
LORENZ_SPECTRUM = (0.9056, 0.0, -14.5723)


def lorenz(t, y, mode, p):
    s, r, b = p
    return (s * (y[1] - y[0]), y[0] * (r - y[2]) - y[1], y[0] * y[1] - b * y[2])


def lorenz_jacobian(t, y, mode, p):
    s, r, b = p
    return ((-s, s, 0.0), (r - y[2], -1.0, -y[0]), (y[1], y[0], -b))


def lorenz_spectrum(system):
    start = system.integrate((1.0, 1.0, 1.0), 20.0).final_state  # onto the attractor
    return system.lyapunov_spectrum(start, interval=1.0, intervals=500, settle_intervals=10,
                                    rtol=1e-8, atol=1e-10)


def check_lorenz(s):
    # The exponents within 0.06 of Sprott's (500 time units: the bounds are 0.01-0.04),
    # and their sum exactly −(σ + 1 + β), the constant trace of ∂f/∂y (Liouville).
    assert np.abs(s.exponents - LORENZ_SPECTRUM).max() < 0.06, s.exponents
    assert 0.85 < s.exponents[0] < 0.95
    assert s.sum == pytest.approx(-(SIGMA + 1.0 + BETA), abs=1e-5)
    assert s.trace_average == pytest.approx(-(SIGMA + 1.0 + BETA), abs=1e-9)
    assert s.liouville_error < 1e-5
    assert s.error_control == "full" and s.interval == 1.0


def test_lorenz_spectrum_from_python_callables():
    params = {"sigma": SIGMA, "rho": RHO, "beta": BETA}
    user = lorenz_spectrum(wr.System(3, lorenz, params=params, jacobian=lorenz_jacobian))
    check_lorenz(user)
    assert user.jacobian == "user"
    # Without a Jacobian the tangent dynamics use the core's central differences.
    fd = lorenz_spectrum(wr.System(3, lorenz, params=params))
    check_lorenz(fd)
    assert fd.jacobian == CENTRAL


def test_lorenz_spectrum_from_numba_cfuncs():
    numba = pytest.importorskip("numba")

    @numba.cfunc(wr.RHS_SIGNATURE)
    def rhs(t, y, dy, mode, p):
        dy[0] = p[0] * (y[1] - y[0])
        dy[1] = y[0] * (p[1] - y[2]) - y[1]
        dy[2] = y[0] * y[1] - p[2] * y[2]

    @numba.cfunc(wr.JACOBIAN_SIGNATURE)
    def jac(t, y, j, mode, p):
        j[0], j[1], j[2] = -p[0], p[0], 0.0
        j[3], j[4], j[5] = p[1] - y[2], -1.0, -y[0]
        j[6], j[7], j[8] = y[1], y[0], -p[2]

    params = {"sigma": SIGMA, "rho": RHO, "beta": BETA}
    compiled = wr.System(3, rhs, params=params, jacobian=jac)
    assert compiled.compiled and compiled.jacobian == "user"
    s = lorenz_spectrum(compiled)
    check_lorenz(s)
    # The same arithmetic as the Python callables: the same spectrum.
    py = lorenz_spectrum(wr.System(3, lorenz, params=params, jacobian=lorenz_jacobian))
    assert np.allclose(s.exponents, py.exponents, rtol=0, atol=1e-9)


def oscillator_rhs(t, y, mode, p):
    c, k, a, w, d, r = p
    return (y[1], a * math.cos(w * t) - c * y[1] - k * y[0])


def oscillator_jacobian(t, y, mode, p):
    c, k = p[0], p[1]
    return ((0.0, 1.0), (-k, -c))


def oscillator_impact(k, direction, mode, t, y, p):
    # The rigid stop x = d with restitution r: v → −r v.
    return (mode, (y[0], -p[5] * y[1])) if direction == "rising" else None


def oscillator(jacobian=None, **values):
    """x'' + c x' + k x = a cos ωt with a rigid stop at x = d, restitution r."""
    p = dict(c=0.1, k=1.0, a=0.5, omega=1.2, d=1.0, r=0.8)
    p.update(values)
    return wr.System(2, oscillator_rhs, surfaces=[wr.Plane([1.0, 0.0], p["d"])],
                     on_crossing=oscillator_impact, params=p, names=("x", "v"),
                     forcing="omega", impact_surface=(0, "rising"), jacobian=jacobian)


@pytest.mark.parametrize("jacobian", [None, oscillator_jacobian])
def test_linear_oscillator_multipliers_are_exp_lambda_t(jacobian):
    # Never reaching its stop, the oscillator is linear: the monodromy is exp(J T), with
    # eigenvalues exp(λ± T), λ± = −c/2 ± i sqrt(k − c²/4) (the Rust test
    # `linear_oscillator_monodromy_is_the_matrix_exponential`, crates/wheelrail/tests/model/
    # tangent.rs).
    c, k, w = 0.3, 2.0, 0.9
    o = oscillator(jacobian, c=c, k=k, a=0.2, omega=w, d=50.0).orbit((0.1, -0.2))
    t = 2 * math.pi / w
    mu = cmath.exp(complex(-c / 2, math.sqrt(k - c * c / 4)) * t)
    got = sorted(o.multipliers, key=lambda z: z.imag)
    want = sorted([mu, mu.conjugate()], key=lambda z: z.imag)
    assert abs(got[0] - want[0]) < 1e-9 and abs(got[1] - want[1]) < 1e-9, got
    assert o.q == "0/1" and o.residual < 1e-10 and o.stable
    assert o.jacobian == ("user" if jacobian else CENTRAL)
    assert o.monodromy.shape == (2, 2) and o.impact_states.columns == ("t", "x", "v")


@pytest.mark.parametrize("jacobian", [None, oscillator_jacobian])
def test_impacting_orbit_determinant_is_r_to_the_2p_times_exp_minus_cnt(jacobian):
    # A rigid impact's saltation matrix has det = r², so an orbit with p impacts in n periods
    # has det(monodromy) = r^{2p} exp(−c n T) (known-values.md, "Determinant (Liouville)
    # identities"; Müller 1995).
    c, r, w = 0.1, 0.8, 1.2
    o = oscillator(jacobian, c=c, r=r, omega=w).orbit((0.0, 0.0), transient=200)
    assert o.q == "1/1" and o.stable
    exact = r ** (2 * o.impacts) * math.exp(-c * o.periods * 2 * math.pi / w)
    assert o.floquet.determinant == pytest.approx(exact, rel=1e-8)
    assert o.liouville["product"] == pytest.approx(exact, rel=1e-8)
    assert len(o.impact_states) == 1
    assert o.impact_states["x"][0] == pytest.approx(1.0, abs=1e-12)


def test_user_and_central_difference_jacobians_give_the_same_multipliers():
    a = oscillator(oscillator_jacobian).orbit((0.0, 0.0), transient=200)
    b = oscillator().orbit((0.0, 0.0), transient=200)
    assert np.abs(a.multipliers - b.multipliers).max() < 1e-7
    assert np.abs(a.state - b.state).max() < 1e-9


def test_grazing_amplitude_is_located_by_continuation():
    # The non-impacting orbit grazes the stop at A_gr = d sqrt((k − ω²)² + (cω)²):
    # 1.258968 at ω = 1.5 with k = 1, c = 0.1, d = 1 (known-values.md; the Rust test
    # `impact_oscillator_grazing_is_located_at_the_closed_form_amplitude`).
    w = 1.5
    exact = math.sqrt((1.0 - w * w) ** 2 + (0.1 * w) ** 2)
    assert exact == pytest.approx(1.258968, abs=1e-6)
    c = oscillator(omega=w, a=0.5 * exact).continuation("a", 0.5 * exact, 1.2 * exact,
                                                        (0.0, 0.0), transient=300)
    assert [b.kind for b in c.bifurcations] == ["grazing"]  # no fold or PD from the jump
    g = c.bifurcations[0]
    assert g.impacts_before == 0 and g.impacts_after is None
    assert abs(g.value - exact) < 1e-8 * exact
    assert g.uncertainty is not None and g.uncertainty < 1e-7
    assert c.main.points.columns[:3] == ("a", "x", "v")
    assert c.main.param == "a" and c.jacobian == CENTRAL


def ball_surface(t, y, p):
    return y[0] - p[0] * math.sin(t)  # the table at Γ sin t


def ball_reset(k, direction, mode, t, y, p):
    gamma, e = p[0], p[1]
    if direction != "falling":
        return None
    w = gamma * math.cos(t)
    return (mode, (gamma * math.sin(t), w - e * (y[1] - w)))


@pytest.mark.parametrize("e", [0.5, 0.8])
def test_bouncing_ball_period_doubling_is_located_by_continuation(e):
    # Γ_PD = sqrt((π(1−e)/(1+e))² + (2(1+e²)/(1+e)²)²) (Holmes 1982, J. Sound Vib. 84;
    # 1.526824 at e = 0.5, 1.070836 at e = 0.8, known-values.md).
    g1 = math.pi * (1 - e) / (1 + e)
    exact = math.sqrt(g1 ** 2 + (2 * (1 + e * e) / (1 + e) ** 2) ** 2)
    assert exact == pytest.approx({0.5: 1.526824, 0.8: 1.070836}[e], abs=1e-6)
    gamma = 1.3 * g1
    ball = wr.System(2, lambda t, y, m, p: (y[1], -1.0), surfaces=[ball_surface],
                     on_crossing=ball_reset, params={"gamma": gamma, "e": e, "omega": 1.0},
                     forcing="omega", impact_surface=(0, "falling"))
    # On the period-1 orbit, one time unit after take-off at phase φ, Γ cos φ = π(1−e)/(1+e)
    # (as the Rust test `bouncing_ball_period_doubling_is_located_to_1e_8`).
    phi = math.acos(g1 / gamma)
    start = (gamma * math.sin(phi) + math.pi - 0.5, math.pi - 1.0)
    c = ball.continuation("gamma", gamma, 2.0, start, phase=phi + 1.0, map_rtol=1e-12,
                          map_atol=1e-15)
    pd = [b for b in c.bifurcations if b.kind == "period-doubling"]
    assert len(pd) == 1, c.bifurcations
    assert abs(pd[0].value - exact) < 1e-8, (pd[0].value, exact)
    i, j = pd[0].between
    assert c.main.stable[i] and not c.main.stable[j]
    assert (c.main.points["impacts"] == 1).all()


def test_analysis_errors_name_the_value_and_the_rule():
    free = wr.System(1, lambda t, y, m, p: (-y[0],))
    with pytest.raises(ValueError, match="forcing frequency"):
        free.orbit((0.0,))
    with pytest.raises(ValueError, match="interval"):
        free.lyapunov_spectrum((1.0,))
    with pytest.raises(ValueError, match="y0 has 2 components"):
        free.lyapunov_spectrum((1.0, 2.0), interval=1.0)
    with pytest.raises(ValueError, match="intervals"):
        free.lyapunov_spectrum((1.0,), interval=1.0, intervals=1)
    with pytest.raises(ValueError, match="error_control"):
        free.lyapunov_spectrum((1.0,), interval=1.0, error_control="state")
    big = max(wr.SYSTEM_DIMS) + 1
    sizes = ", ".join(str(d) for d in wr.SYSTEM_DIMS)
    with pytest.raises(ValueError, match=f"invalid value {big} for `dim`.*sizes {sizes}$"):
        wr.System(big, lambda t, y, m, p: [-v for v in y])
    osc = oscillator()
    with pytest.raises(ValueError, match="unknown parameter `A`; known: c, k, a, omega, d, r"):
        osc.continuation("A", 0.5, 1.0, (0.0, 0.0))
    with pytest.raises(ValueError, match="invalid value NaN for `a`: must be a finite number"):
        osc.continuation("a", float("nan"), 1.0, (0.0, 0.0))
    with pytest.raises(ValueError, match="invalid value -1 for `omega`: must be > 0"):
        osc.replace(omega=-1.0)
    with pytest.raises(ValueError, match="unknown parameter `w` for `forcing`"):
        wr.System(1, lambda t, y, m, p: (0.0,), params={"omega": 1.0}, forcing="w")
    bad = wr.System(2, oscillator_rhs, params=osc.param_values, forcing="omega",
                    jacobian=lambda t, y, m, p: (1.0, 2.0, 3.0))
    with pytest.raises(ValueError, match="jacobian must return 4 values"):
        bad.orbit((0.0, 0.0))


def test_an_exception_in_a_callback_is_raised_by_the_analysis():
    def rhs(t, y, mode, p):
        if t > 1.0:
            raise ZeroDivisionError("from the user's rhs")
        return (-y[0] + math.cos(p[0] * t),)

    s = wr.System(1, rhs, params={"w": 1.0}, forcing="w")
    with pytest.raises(ZeroDivisionError, match="from the user's rhs"):
        s.orbit((0.0,))
    with pytest.raises(ZeroDivisionError, match="from the user's rhs"):
        s.continuation("w", 1.0, 1.5, (0.0,))
    with pytest.raises(ZeroDivisionError, match="from the user's rhs"):
        s.lyapunov_spectrum((0.0,), intervals=3, settle_intervals=0)


def duffing(t, y, mode, p):
    delta, a, w = p
    return (y[1], a * math.cos(w * t) - delta * y[1] + y[0] - y[0] ** 3)


def test_forced_duffing_spectrum_and_the_zero_one_test():
    # x'' + 0.2x' − x + x³ = 0.3 cos t is chaotic: λ1 in (0.14, 0.18) and, exactly,
    # λ1 + λ2 = −0.2 (ChaosTools.jl's continuous Lyapunov tests, known-values.md); the 0-1
    # test (Gottwald & Melbourne) gives K ≈ 1 on its stroboscopic x, K ≈ 0 on a periodic
    # orbit's.
    s = wr.System(2, duffing, params={"delta": 0.2, "a": 0.3, "omega": 1.0}, forcing="omega",
                  jacobian=lambda t, y, m, p: ((0.0, 1.0), (1.0 - 3 * y[0] ** 2, -p[0])))
    tr = s.integrate((1.0, 0.0), 2 * math.pi * 2000, forcing=(1.0, 0.0))
    spectrum = s.lyapunov_spectrum(tr.final_state, intervals=1000, settle_intervals=10)
    assert 0.14 < spectrum.exponents[0] < 0.18, spectrum
    assert spectrum.sum == pytest.approx(-0.2, abs=1e-8)
    assert wr.zero_one_test(tr.strobe["y0"][100:]).k > 0.9
    periodic = oscillator().integrate((0.0, 0.0), 2 * math.pi / 1.2 * 1200,
                                      forcing=(1.2, 0.0))
    assert abs(wr.zero_one_test(periodic.strobe["x"][200:]).k) < 0.1


def test_the_plots_draw_a_user_continuation_by_its_state_names():
    pytest.importorskip("matplotlib")
    c = oscillator(omega=1.5, a=0.6).continuation("a", 0.6, 1.5, (0.0, 0.0), transient=300)
    ax = wr.plot.branch(c, y="v")
    assert ax.get_ylabel() == "v" and ax.get_xlabel() == "a"
    # The branch's line ends at the grazing, where its marker is drawn at (A_gr, v).
    g = c.bifurcations[0]
    xs, ys = ax.lines[-1].get_data()
    assert xs[0] == g.value and ys[0] == g.state[1]
    with pytest.raises(ValueError, match="unknown ordinate `x1`; known: x, v, max_modulus"):
        wr.plot.branch(c, y="x1")
    assert wr.plot.multipliers(c.start_orbit).get_xlabel() == "Re μ"
