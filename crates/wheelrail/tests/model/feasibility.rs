//! Runs that cannot be carried out are refused before the first step, naming the value to
//! change: an overflowing forcing or state, a forcing period the solver cannot resolve, a
//! run beyond the step budget, and sweeps too large for memory.

use wheelrail::Param;
use wheelrail::analysis::sweep::{MAX_POINTS, SweepMode, SweepSpec};
use wheelrail::integrate::tableau::{DOP853, DP5, RK4, Tableau};
use wheelrail::run::{RunSpec, STABILITY_RADIUS_BOUND, simulate};
use wheelrail::{ContactLaw, Tolerances};

/// The stability function R(z) of an explicit tableau: one step of y' = λy from y = 1,
/// z = hλ (Hairer & Wanner II, §IV.2, Eq 2.3), in complex arithmetic.
fn stability<const S: usize>(t: &Tableau<S>, z: (f64, f64)) -> f64 {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let mut k = [(0.0, 0.0); S];
    for i in 0..S {
        let mut sum = (1.0, 0.0);
        for (a, kj) in t.a[i].iter().zip(&k).take(i) {
            sum.0 += a * kj.0;
            sum.1 += a * kj.1;
        }
        k[i] = mul(z, sum);
    }
    let mut r = (1.0, 0.0);
    for (b, ki) in t.b.iter().zip(&k) {
        r.0 += b * ki.0;
        r.1 += b * ki.1;
    }
    (r.0 * r.0 + r.1 * r.1).sqrt()
}

/// The largest |z| at which the step is stable, scanning 720 rays out to radius 20.
fn stability_radius<const S: usize>(t: &Tableau<S>, substeps: u32) -> f64 {
    let mut radius: f64 = 0.0;
    for k in 0..720 {
        let theta = std::f64::consts::TAU * k as f64 / 720.0;
        for i in 1..=2000 {
            let r = i as f64 * 0.01;
            let z = (
                r * theta.cos() / substeps as f64,
                r * theta.sin() / substeps as f64,
            );
            if stability(t, z).powi(substeps as i32) <= 1.0 {
                radius = radius.max(r);
            }
        }
    }
    radius
}

/// The bound used by `min_steps` holds for every method: RK4 (attempts of two half steps,
/// the step doubling), DP5 and DOP853. The radii themselves are 2·2.96, 3.97 and 7.10.
#[test]
fn stability_regions_lie_within_the_bound() {
    let radii = [
        ("rk4 doubled", stability_radius(&RK4, 2)),
        ("dp5", stability_radius(&DP5, 1)),
        ("dop853", stability_radius(&DOP853, 1)),
    ];
    for (name, r) in radii {
        assert!(r > 2.0, "{name}: radius {r} is implausibly small");
        assert!(r < STABILITY_RADIUS_BOUND, "{name}: radius {r}");
    }
    // DP5 is stable on the negative real axis down to about -3.3.
    assert!(stability(&DP5, (-3.2, 0.0)) <= 1.0 && stability(&DP5, (-3.4, 0.0)) > 1.0);
}

fn short() -> RunSpec {
    RunSpec {
        transient_periods: 10,
        record_periods: 5,
        ..RunSpec::default()
    }
}

/// `min_steps` is a lower bound: even at loose tolerances under the rigid law (no stiff
/// contact spring) the solver takes more steps.
#[test]
fn min_steps_is_a_lower_bound_on_the_work() {
    for (contact, rtol) in [(ContactLaw::OneSided, 1e-9), (ContactLaw::Rigid, 1e-3)] {
        let mut spec = short();
        spec.contact = contact;
        spec.solver.tol = Tolerances::new(rtol, rtol).unwrap();
        let out = simulate(&spec).unwrap();
        let steps = (out.stats.accepted_steps + out.stats.rejected_steps) as f64;
        assert!(
            steps >= spec.min_steps(),
            "{contact:?}: {steps} steps < bound {}",
            spec.min_steps()
        );
    }
}

#[test]
fn infeasible_runs_name_the_value_to_change() {
    let mut s = RunSpec::default();
    assert!(s.validate().is_ok());

    // A forcing period of 6e300: beyond any step budget (the 48 s run).
    s.params.omega = 1e-300;
    let e = s.validate().unwrap_err();
    assert_eq!(e.name, "omega", "{e}");
    assert!(
        e.rule.contains("steps") && e.rule.contains("max_steps"),
        "{e}"
    );

    // A forcing period of 6e-300: below the time resolution (the 0-step run).
    s.params.omega = 1e300;
    let e = s.validate().unwrap_err();
    assert_eq!(e.name, "omega", "{e}");
    assert!(e.rule.contains("resolution"), "{e}");
    // ω = 1e12 still resolves a period; 1e13 does not.
    s.params.omega = 1e12;
    assert!(s.check_feasible().is_ok());
    s.params.omega = 1e13;
    assert_eq!(s.check_feasible().unwrap_err().name, "omega");

    // An overflowing amplitude (the "step size underflowed").
    s.params.omega = 1.15;
    s.params.forcing = 1e200;
    let e = s.validate().unwrap_err();
    assert_eq!(e.name, "forcing", "{e}");
    assert!(e.rule.contains("overflow"), "{e}");
    s.params.forcing = 1e50;
    assert!(s.check_feasible().is_ok());
    s.params.forcing = 1.0;
    s.initial = [0.0, 0.0, -1e150, 0.0];
    assert_eq!(s.validate().unwrap_err().name, "initial state");
    s.initial = [0.0; 4];

    // A record too long for the step budget blames the record, a transient the transient.
    s.record_periods = 1_000_000_000;
    assert_eq!(s.validate().unwrap_err().name, "record");
    s.record_periods = 100;
    s.transient_periods = u64::MAX; // no overflow in transient + record
    let e = s.validate().unwrap_err();
    assert_eq!(e.name, "transient", "{e}");
    s.transient_periods = 500;

    // A small budget: the default run needs at least a few hundred steps.
    s.solver.max_steps = 10;
    let e = s.validate().unwrap_err();
    assert!(e.rule.contains("max_steps = 10"), "{e}");

    // The free system at rest is integrated exactly by any step: no bound.
    s.params.forcing = 0.0;
    assert!(s.check_feasible().is_ok());
}

#[test]
fn the_sample_limit_names_dt_and_the_record() {
    let mut s = short();
    s.sample_dt = Some(1e-9);
    let e = s.validate().unwrap_err();
    assert_eq!(e.name, "dt");
    assert!(e.rule.contains("5 recorded periods"), "{e}");
}

fn sweep(points: usize, from: f64, to: f64) -> SweepSpec {
    SweepSpec {
        base: short(),
        param: Param::Omega,
        from,
        to,
        points,
        mode: SweepMode::Independent,
        blocks: 1,
        analyses: Default::default(),
    }
}

#[test]
fn sweeps_too_large_or_degenerate_are_refused_before_allocating() {
    // 1e11 points would need 8e11 bytes for the values alone: refused before `values()`.
    let e = sweep(100_000_000_000, 1.0, 1.1).validate().unwrap_err();
    assert_eq!(e.name, "points");
    assert!(e.rule.contains(&MAX_POINTS.to_string()), "{e}");
    // One point with from != to would silently run only `from`.
    let e = sweep(1, 1.0, 1.1).validate().unwrap_err();
    assert_eq!(e.name, "points");
    assert!(e.rule.contains("only `from`"), "{e}");
    assert!(sweep(1, 1.1, 1.1).validate().is_ok());
    // Every value of the sweep is checked for feasibility.
    let e = sweep(3, 1e-300, 1.0).validate().unwrap_err();
    assert_eq!(e.name, "omega", "{e}");
}
