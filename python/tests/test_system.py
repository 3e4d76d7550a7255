"""User-defined piecewise-smooth systems: Python callbacks and compiled functions against the
library's own impact oscillator, closed forms, and errors."""

import math

import numpy as np
import pytest

import wheelrail as wr
from wheelrail._system import _reference_impact_oscillator

# The linear impact oscillator of the library's reference module (known-values.md):
# x'' + c x' + k x = A cos ωt, rigid stop at x = d = 1, restitution r.
C, K, A, W, D, R = 0.1, 1.0, 1.5, 1.2, 1.0, 0.8


def impact(k, direction, mode, t, y):
    return (mode, (D, -R * y[1])) if direction == "rising" else None


def python_oscillator():
    def rhs(t, y, mode, p):
        c, k, a, w = p
        return (y[1], a * math.cos(w * t) - c * y[1] - k * y[0])

    return wr.System(2, rhs, surfaces=[wr.Plane([1, 0], D)], on_crossing=impact,
                     params=(C, K, A, W), names=("x", "v"))


def test_python_callbacks_equal_the_native_system_bit_for_bit():
    ref = _reference_impact_oscillator(C, K, A, W, D, R, (0.0, 0.0), 300.0, dt=0.25)
    tr = python_oscillator().integrate((0.0, 0.0), 300.0, dt=0.25)
    assert tr.stats == ref.stats and tr.stats["resets"] > 10
    assert np.array_equal(tr.crossings.array, ref.crossings.array)
    assert np.array_equal(tr.samples.array, ref.samples.array)
    assert tr.final_state.tolist() == ref.final_state.tolist()
    # The table layout: rising crossings reset, falling ones are only recorded.
    cr = tr.crossings
    assert cr.columns == ("t", "surface", "direction", "mode_before", "mode_after", "action",
                          "x", "v", "x_after", "v_after")
    rising = cr["direction"] == 1
    assert (cr["action"][rising] == 2).all() and np.allclose(cr["v_after"][rising],
                                                             -R * cr["v"][rising])


def test_numba_cfunc_equals_the_native_system_bit_for_bit():
    numba = pytest.importorskip("numba")

    @numba.cfunc(wr.RHS_SIGNATURE)
    def rhs(t, y, dy, mode, p):
        dy[0] = y[1]
        dy[1] = p[2] * math.cos(p[3] * t) - p[0] * y[1] - p[1] * y[0]

    @numba.cfunc(wr.SURFACE_SIGNATURE)
    def stop(t, y, p):
        return y[0] - 1.0

    sys = wr.System(2, rhs, surfaces=[wr.Plane([1, 0], D)], on_crossing=impact,
                    params=(C, K, A, W))
    assert sys.compiled
    ref = _reference_impact_oscillator(C, K, A, W, D, R, (0.0, 0.0), 300.0, dt=0.25)
    tr = sys.integrate((0.0, 0.0), 300.0, dt=0.25)
    assert np.array_equal(tr.crossings.array, ref.crossings.array)
    assert np.array_equal(tr.samples.array, ref.samples.array)
    # A compiled surface function gives the same impacts (its rate comes from central
    # differences, which only the grazing check uses).
    tr2 = wr.System(2, rhs, surfaces=[stop], on_crossing=impact, params=(C, K, A, W)).integrate(
        (0.0, 0.0), 300.0)
    assert np.array_equal(tr2.crossings.array[:, :6], ref.crossings.array[:, :6])

    @numba.cfunc("void(float64, CPointer(float64), CPointer(float64), int64)")
    def wrong(t, y, dy, mode):
        dy[0] = 0.0

    with pytest.raises(TypeError, match="signature"):
        wr.System(2, wrong)


def test_mode_switching_against_a_closed_form():
    # x' = +1 in mode 0 and −1 in mode 1; reaching x = 1 switches to mode 1. From x = 0:
    # x(t) = t up to t = 1, then 2 − t, so x(3) = −1 with one switch at t = 1; the orbit
    # then leaves the surface downwards, which the solver reports as a falling crossing at
    # the same time (recorded only).
    sys = wr.System(1, lambda t, y, mode, p: (1.0 if mode == 0 else -1.0,),
                    surfaces=[wr.Plane([1.0], 1.0)],
                    on_crossing=lambda k, d, mode, t, y: 1 if d == "rising" else None)
    tr = sys.integrate((0.0,), 3.0, dt=0.5)
    assert tr.final_state[0] == pytest.approx(-1.0, abs=1e-12)
    assert tr.final_mode == 1 and tr.stats["switches"] == 1
    assert tr.crossings["t"].tolist() == pytest.approx([1.0, 1.0], abs=1e-12)
    assert tr.crossings["direction"].tolist() == [1.0, -1.0]
    assert tr.crossings["action"].tolist() == [1.0, 0.0]
    assert np.allclose(tr.samples["y0"], [0, 0.5, 1.0, 0.5, 0.0, -0.5, -1.0], atol=1e-12)


def test_python_surface_and_initial_mode_callables():
    # Harmonic oscillator y = (sin t, cos t); the surface y0 = 0.5 is crossed at t = π/6
    # (rising) and 5π/6 (falling).
    sys = wr.System(2, lambda t, y, m, p: (y[1], -y[0]), surfaces=[lambda t, y, p: y[0] - 0.5],
                    initial_mode=lambda t, y: 7)
    tr = sys.integrate((0.0, 1.0), 3.0, rtol=1e-12, atol=1e-14)
    assert tr.crossings["t"].tolist() == pytest.approx([math.pi / 6, 5 * math.pi / 6], abs=1e-9)
    assert tr.crossings["direction"].tolist() == [1.0, -1.0]
    assert tr.final_mode == 7


def test_stroboscopic_points_of_a_forced_system():
    tr = python_oscillator().integrate((0.0, 0.0), 20 * 2 * math.pi / W, forcing=(W, 0.0),
                                       record_from=10 * 2 * math.pi / W)
    assert len(tr.strobe) in (10, 11)
    assert np.allclose(np.diff(tr.strobe["t"]), 2 * math.pi / W, rtol=1e-12)


def test_callback_errors_become_python_exceptions():
    def boom(t, y, mode, p):
        if t > 0.5:
            raise RuntimeError("my model broke")
        return (-y[0],)

    with pytest.raises(RuntimeError, match="my model broke"):
        wr.System(1, boom).integrate((1.0,), 2.0)
    with pytest.raises(ValueError, match="rhs must return 2 values"):
        wr.System(2, lambda t, y, m, p: (1.0,)).integrate((0.0, 0.0), 1.0)
    with pytest.raises(TypeError, match="sequence of 1 floats"):
        wr.System(1, lambda t, y, m, p: "x").integrate((0.0,), 1.0)
    with pytest.raises(TypeError, match="on_crossing must return None"):
        wr.System(1, lambda t, y, m, p: (1.0,), surfaces=[wr.Plane([1.0], 0.5)],
                  on_crossing=lambda *a: "bad").integrate((0.0,), 1.0)
    # A reset that puts the state back just before the surface it is driven across
    # chatters: a clear error, not a hang.
    with pytest.raises(wr.IntegrationFailed, match="chattering at t = 0.50"):
        wr.System(1, lambda t, y, m, p: (1.0,), surfaces=[wr.Plane([1.0], 0.5)],
                  on_crossing=lambda k, d, m, t, y: (m, (0.5 - 1e-6,))).integrate((0.0,), 1.0)


def test_bad_definitions():
    f = lambda t, y, m, p: (0.0,)  # noqa: E731
    for dim in (0, 9):
        with pytest.raises(ValueError, match=f"invalid value {dim} for `dim`: user systems are "
                                             "compiled for the state sizes 1, 2, 3"):
            wr.System(dim, f)
    with pytest.raises(ValueError, match="plane normal has 2 components; the state has 1"):
        wr.System(1, f, surfaces=[wr.Plane([1, 0], 0.0)])
    with pytest.raises(ValueError, match="non-zero normal"):
        wr.System(1, f, surfaces=[wr.Plane([0.0], 0.0)])
    with pytest.raises(TypeError, match="expected a Python callable"):
        wr.System(1, "not a function")
    with pytest.raises(ValueError, match="must not be 0"):
        wr.System(1, 0)
    with pytest.raises(ValueError, match="`params\\[0\\]`"):
        wr.System(1, f, params=(float("inf"),))
    with pytest.raises(ValueError, match="`t_end`: must be >= t0"):
        wr.System(1, f).integrate((0.0,), -1.0)
    with pytest.raises(ValueError, match="`rtol`"):
        wr.System(1, f).integrate((0.0,), 1.0, rtol=2.0)
    with pytest.raises(ValueError, match="`names` has 2 entries"):
        wr.System(1, f, names=("a", "b"))
