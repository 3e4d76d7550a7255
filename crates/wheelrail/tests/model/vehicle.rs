//! The half car of `wheelrail::vehicle` (issue 16 item 6): its static equilibrium under
//! gravity against the closed form of statics and Hertz's law (each wheel carries its share
//! of the weight, δ = (W/μkH)^{2/3}), its reduction to the built-in model (Eq 8 under the
//! `hertz` law) with the car body held and the axles in phase, its closed-form Jacobian
//! against central differences, and the delays of the wheels' forcing.

// Index loops mirror the component-wise formulas.
#![allow(clippy::needless_range_loop)]

use wheelrail::Tolerances;
use wheelrail::system::Forced;
use wheelrail::vehicle::{
    BODY_BOUNCE, DOF, HalfCar, STATE, VehicleParam, VehicleParams, WHEELS, bogie_bounce,
    bogie_pitch,
};
use wheelrail::{ContactLaw, PiecewiseSmooth, Solver, SolverOptions, WheelRail, WheelRailParams};

fn tight() -> SolverOptions {
    SolverOptions {
        tol: Tolerances::new(1e-11, 1e-13).unwrap(),
        ..SolverOptions::default()
    }
}

fn field(car: &HalfCar, t: f64, y: &[f64; STATE]) -> [f64; STATE] {
    let mut dy = [0.0; STATE];
    car.rhs(car.initial_mode(t, y), t, y, &mut dy);
    dy
}

/// Gravity on, forcing off, the Table 2 damping ζ = 0.22 so that the run settles quickly.
#[test]
fn vehicle_static_equilibrium_is_the_closed_form_of_statics_and_hertz() {
    let mut p = VehicleParams {
        gravity: 0.5,
        ..VehicleParams::default()
    };
    p.wheel.forcing = 0.0;
    p.wheel.zeta = 0.22;
    let car = HalfCar::new(p).unwrap();
    let eq = car.static_equilibrium().unwrap();
    // Statics: each wheel carries g (1 + μm + μc/4): itself, half its bogie side, a quarter
    // of the car body's side.
    let w = p.gravity * (1.0 + p.wheel.mu_m + p.body_mass / 4.0);
    let delta = (w / p.wheel.mu_kh).powf(2.0 / 3.0);
    for j in 0..WHEELS {
        assert!((eq[2 * j] - p.wheel.b - delta).abs() < 1e-14, "wheel {j}");
        assert!((car.wheel_force(j, &eq) - w).abs() < 1e-12 * w);
    }
    // It is a fixed point of the vector field: every acceleration vanishes.
    let f = field(&car, 0.0, &eq);
    let worst = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst < 1e-12, "|f| = {worst:e}");
    // And the flow reaches it: from up to 0.05 above it (the wheels off the rail at first).
    let mut y0 = eq;
    for k in 0..DOF {
        y0[2 * k] -= 0.05 * (k as f64 + 1.0) / DOF as f64;
    }
    let mut run = Solver::new(&car, 0.0, y0, tight()).unwrap();
    run.integrate_to(3000.0, &mut ()).unwrap();
    let y = run.state();
    let err = (0..STATE).fold(0.0f64, |m, i| m.max((y[i] - eq[i]).abs()));
    assert!(err < 1e-7, "distance {err:e}");
    for j in 0..WHEELS {
        let load = car.wheel_force(j, &y);
        assert!((load - w).abs() < 1e-6 * w, "wheel {j}: load {load} vs {w}");
    }
    // No closed form without gravity or with the car body held.
    let held = HalfCar::new(VehicleParams {
        body_held: true,
        ..p
    })
    .unwrap();
    assert!(held.static_equilibrium().is_none());
    let weightless = VehicleParams {
        gravity: 0.0,
        ..VehicleParams::default()
    };
    assert!(
        HalfCar::new(weightless)
            .unwrap()
            .static_equilibrium()
            .is_none()
    );
}

/// The half car with the car body held, all axles at the same place along the rail (so all
/// in phase) and all wheels starting alike is the paper's model four times over: each wheel
/// is x1 of Eq 8 under the `hertz` law, each bogie's bounce is x2, and no bogie pitches.
#[test]
fn vehicle_with_body_held_and_axles_in_phase_is_the_built_in_model() {
    let wheel = WheelRailParams {
        omega: 1.1,
        ..WheelRailParams::paper()
    };
    let p = VehicleParams {
        wheel,
        wheelbase: 0.0,
        bogie_distance: 0.0,
        body_held: true,
        gravity: 0.0,
        ..VehicleParams::default()
    };
    let car = HalfCar::new(p).unwrap();
    let single = WheelRail::new(wheel, ContactLaw::Hertz).unwrap();
    let start = [0.3, 0.2, -0.1, 0.05];
    let mut y0 = [0.0; STATE];
    for j in 0..WHEELS {
        y0[2 * j] = start[0];
        y0[2 * j + 1] = start[1];
    }
    for i in 0..2 {
        y0[2 * bogie_bounce(i)] = start[2];
        y0[2 * bogie_bounce(i) + 1] = start[3];
    }
    let period = wheel.forcing_period();
    let mut a = Solver::new(&car, 0.0, y0, tight()).unwrap();
    let mut b = Solver::new(&single, 0.0, start, tight()).unwrap();
    // The built-in model at a 10× tighter tolerance: its own integration error, which the
    // motion's sensitivity grows from period to period, is the yardstick.
    let tighter = SolverOptions {
        tol: Tolerances::new(1e-12, 1e-14).unwrap(),
        ..SolverOptions::default()
    };
    let mut c = Solver::new(&single, 0.0, start, tighter).unwrap();
    let mut contacts = 0;
    let mut worst_ratio = 0.0f64;
    for k in 1..=20 {
        let t = k as f64 * period;
        a.integrate_to(t, &mut ()).unwrap();
        b.integrate_to(t, &mut ()).unwrap();
        c.integrate_to(t, &mut ()).unwrap();
        let (ya, yb, yc) = (a.state(), b.state(), c.state());
        let own = (0..4).fold(0.0f64, |m, i| m.max((yb[i] - yc[i]).abs()));
        let mut d = 0.0f64;
        for j in 0..WHEELS {
            for c in 0..2 {
                d = d.max((ya[2 * j + c] - yb[c]).abs());
            }
        }
        for i in 0..2 {
            for c in 0..2 {
                d = d.max((ya[2 * bogie_bounce(i) + c] - yb[2 + c]).abs());
                assert!(ya[2 * bogie_pitch(i) + c].abs() < 1e-12);
            }
        }
        assert!(
            d <= 10.0 * own + 1e-9,
            "period {k}: half car vs built-in {d:e}, built-in's own error {own:e}"
        );
        worst_ratio = worst_ratio.max(d / (own + 1e-12));
        assert_eq!(ya[2 * BODY_BOUNCE], 0.0);
        contacts = b.stats().switches;
    }
    eprintln!("worst |half car − built-in| / built-in's own error: {worst_ratio:.2}");
    // The comparison covers contacts, not only free flight.
    assert!(contacts > 5, "{contacts} switches");
}

#[test]
fn vehicle_jacobian_is_the_derivative_of_the_field() {
    let mut p = VehicleParams::default();
    p.wheel.hc_alpha = 0.05;
    let car = HalfCar::new(p).unwrap();
    // Wheels 1 and 3 in the rail, the air springs deflected (the cubic term matters).
    let mut y = [0.0; STATE];
    for k in 0..STATE {
        y[k] = 0.1 * ((k * 7 % 11) as f64 - 5.0) / 5.0;
    }
    y[0] = 0.6;
    y[4] = 0.62;
    let mode = car.initial_mode(0.4, &y);
    assert_eq!(mode, 0b0101);
    let mut jac = [[0.0; STATE]; STATE];
    car.jacobian(mode, 0.4, &y, &mut jac);
    let h = 1e-6;
    for c in 0..STATE {
        let (mut yp, mut ym) = (y, y);
        yp[c] += h;
        ym[c] -= h;
        let (mut fp, mut fm) = ([0.0; STATE], [0.0; STATE]);
        car.rhs(mode, 0.4, &yp, &mut fp);
        car.rhs(mode, 0.4, &ym, &mut fm);
        for r in 0..STATE {
            let fd = (fp[r] - fm[r]) / (2.0 * h);
            assert!(
                (jac[r][c] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "J[{r}][{c}] = {} vs {fd}",
                jac[r][c]
            );
        }
    }
}

/// Wheel j meets the joint 2π a_j/Λ later in phase: at rest at the time when wheel j's
/// forcing phase is π/2, its wheel's acceleration is F(1 − p2).
#[test]
fn vehicle_forcing_of_each_wheel_is_delayed_by_its_axle_position() {
    let car = HalfCar::new(VehicleParams {
        gravity: 0.0,
        ..VehicleParams::default()
    })
    .unwrap();
    let p = car.params();
    let a = p.axle_positions();
    assert_eq!(a, [0.0, 2.5, 17.5, 20.0]);
    let omega = car.param(VehicleParam::Omega);
    for j in 0..WHEELS {
        let t = (std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * a[j] / p.wavelength) / omega;
        let f = field(&car, t, &[0.0; STATE]);
        let want = p.wheel.forcing * (1.0 - p.wheel.p2);
        assert!(
            (f[2 * j + 1] - want).abs() < 1e-12,
            "wheel {j}: {}",
            f[2 * j + 1]
        );
    }
}

#[test]
fn vehicle_rejects_bad_parameters_by_name() {
    let bad = VehicleParams {
        wavelength: 0.0,
        ..VehicleParams::default()
    };
    let e = HalfCar::new(bad).unwrap_err().to_string();
    assert!(e.contains("wavelength"), "{e}");
    let car = HalfCar::new(VehicleParams::default()).unwrap();
    let e = car.with_param(VehicleParam::Gravity, -1.0).unwrap_err();
    assert!(e.to_string().contains("gravity"), "{e}");
    assert!(car.with_param(VehicleParam::Omega, f64::NAN).is_err());
}
