"""The half car of docs/vehicle.md as a 20-component user system with numba cfuncs
(python/examples/vehicle.py), written again in Python from its equations, against the Rust
model `wheelrail::vehicle::HalfCar`: the rest state under gravity kept, the period-1 orbit
and its multipliers (with Liouville's formula), and the grazing its continuation locates.

The Rust numbers come from `cargo run --release -p wheelrail --example vehicle` (printed
to 6 digits; docs/vehicle.md): at ω = 0.9 the orbit is 0/1 with the largest multiplier
|μ| = 0.773425 (−0.740786 ± 0.222312i) and det = 1.82083e-18, and the branch continued up
in ω grazes (wheel 1 first leaves the rail) at ω = 1.027131. Two implementations, one in
Rust matrices and one in numba loops over numpy-built matrices, agree only if both have
every sign, scale and delay right.
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

pytest.importorskip("numba")
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "examples"))
import vehicle  # noqa: E402

RUST_LEAD = complex(-0.740786, 0.222312)
RUST_DET = 1.82083e-18
RUST_GRAZING = 1.027131


@pytest.fixture(scope="module")
def car():
    return vehicle.half_car(0.9)


@pytest.fixture(scope="module")
def orbit(car):
    system, p = car
    return system.orbit(vehicle.static_equilibrium(p), transient=300)


def test_the_half_car_is_a_compiled_20_component_system(car):
    system, _ = car
    assert system.dim == 20 and 20 in vehicle.wr.SYSTEM_DIMS
    assert system.compiled


def test_rest_state_under_gravity_is_kept_without_forcing():
    system, p = vehicle.half_car(0.9, forcing=0.0)
    rest = vehicle.static_equilibrium(p)
    end = system.integrate(rest, 50.0).final_state
    assert np.abs(end - rest).max() < 1e-9
    # Each wheel stands on the rail with its share of the weight: δ = (W/μkH)^{2/3}.
    load = p["gravity"] * (1 + p["mu_m"] + p["mu_c"] / 4)
    assert rest[0] - p["b"] == pytest.approx((load / p["mu_kh"]) ** (2 / 3), rel=1e-14)


def test_orbit_and_multipliers_match_the_rust_model(orbit):
    o = orbit
    assert o.q == "0/1" and o.stable and o.jacobian == "user"
    assert o.residual <= 1e-10 * (1 + np.abs(o.state).max())
    lead = o.multipliers[0]
    assert abs(abs(lead) - abs(RUST_LEAD)) < 2e-6
    assert min(abs(lead - RUST_LEAD), abs(lead - RUST_LEAD.conjugate())) < 2e-6
    assert o.floquet.determinant == pytest.approx(RUST_DET, rel=1e-4)
    # Liouville: det(monodromy) = exp(∫ tr ∂f/∂y dt) (every switch continuous).
    assert o.floquet.determinant == pytest.approx(o.liouville["product"], rel=1e-6)


def test_continuation_locates_the_grazing_of_the_rust_model(car, orbit):
    system, _ = car
    # The Rust example's steps: the states (bogies 65 length units down under their weight)
    # are large beside ω, so 40 default steps would not reach the grazing.
    c = system.continuation("omega", 0.9, 1.03, orbit.state, max_points=40, step=0.5,
                            step_max=2.0)
    grazings = [b for b in c.bifurcations if b.kind == "grazing"]
    assert len(grazings) == 1, [(b.kind, b.value) for b in c.bifurcations]
    assert abs(grazings[0].value - RUST_GRAZING) < 1e-5
    assert c.main.states.shape[1] == 20
