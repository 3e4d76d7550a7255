//! The generic parameter sweep, map and basins (`analysis::param_sweep`,
//! `analysis::param_map`) against closed forms and published values.

use std::f64::consts::{PI, TAU};
use wheelrail_core::analysis::MotionClass;
use wheelrail_core::analysis::attractors::{BasinLabel, MatchOptions};
use wheelrail_core::analysis::gate_evidence::GateOptions;
use wheelrail_core::analysis::param_map::{ParamAxis, StateAxis, basins, param_map};
use wheelrail_core::analysis::param_sweep::{
    Direction, SweepError, SweepMode, SweepOptions, SweepPoint, run_point, sweep,
};
use wheelrail_core::reference::{
    BouncingBall, BouncingBallParam, Duffing, DuffingParam, ImpactOscillator, ImpactOscillatorParam,
};
use wheelrail_core::{Solver, SolverOptions};

fn q<const N: usize>(p: &SweepPoint<N>) -> String {
    p.outcome.as_ref().unwrap().periodicity.q()
}

/// The linear impact oscillator x'' + 0.1x' + x = A cos 0.5t with a rigid stop at d = 1
/// (restitution 0.8): its non-impacting period-1 orbit grazes the stop at A_gr = d·√((k −
/// ω²)² + (cω)²) = 0.751665 (known-values.md; COCO's hspo demos). The sweep follows the
/// orbit up in A from its exact state at A = 0.81·A_gr (X = A/√(…) at phase ωt − φ,
/// tan φ = cω/(k − ω²)); the free transient of each step is at the natural frequency 1 =
/// 2ω, in antiphase with the forced peak, so it never reaches the stop below A_gr. Below
/// A_gr every point is 0/1 (n = 1, no impact: how the periodicity test labels a
/// non-impacting orbit); the first point above impacts, so the label changes between the
/// two values that bracket A_gr, one spacing apart.
#[test]
fn impact_oscillator_label_changes_at_the_grazing_amplitude() {
    let (c, k, w) = (0.1, 1.0, 0.5);
    let sys = ImpactOscillator {
        c,
        k,
        amplitude: 0.5,
        omega: w,
        stop: 1.0,
        restitution: 0.8,
    };
    let a_gr = sys.grazing_amplitude();
    assert!((a_gr - 0.751665).abs() < 1e-6);
    let values: Vec<f64> = (0..10).map(|i| a_gr * (0.81 + 0.04 * i as f64)).collect();
    let gain = 1.0 / ((k - w * w).powi(2) + (c * w).powi(2)).sqrt();
    let phi = (c * w).atan2(k - w * w);
    let x0 = values[0] * gain;
    let start = [x0 * phi.cos(), x0 * w * phi.sin()];
    let opts = SweepOptions {
        transient: 300,
        record: 20,
        mode: SweepMode::Follow(Direction::Up),
        ..SweepOptions::default()
    };
    let s = sweep(
        &sys,
        ImpactOscillatorParam::Amplitude,
        &values,
        start,
        &opts,
    )
    .unwrap();
    for p in &s {
        let d = p.outcome.as_ref().unwrap();
        if p.value < a_gr {
            assert_eq!(q(p), "0/1", "A = {}", p.value);
            assert!(d.impacts.is_empty());
        } else {
            assert!(
                !d.impacts.is_empty(),
                "A = {}: no impact above A_gr",
                p.value
            );
            assert_ne!(q(p), "0/1");
        }
    }
    let last_free = s.iter().rposition(|p| q(p) == "0/1").unwrap();
    assert!(values[last_free] < a_gr && a_gr < values[last_free + 1]);
    assert!(values[last_free + 1] - values[last_free] <= 0.04 * a_gr + 1e-12);
}

/// The bouncing ball on a table z = Γ sin t with restitution e = 0.5 (Holmes 1982, J.
/// Sound Vib. 84): its period-1 orbit period-doubles at Γ_PD = 1.526824. Followed up in Γ
/// from the period-1 orbit at 0.90·Γ_PD, the label is 1/1 below Γ_PD and 2/2 above, and
/// changes between the two values that bracket Γ_PD, one spacing (0.04·Γ_PD) apart.
#[test]
fn bouncing_ball_period_doubles_within_one_spacing_of_gamma_pd() {
    let e = 0.5;
    let gpd = BouncingBall::gamma_period_doubling(e);
    assert!((gpd - 1.526824).abs() < 1e-6);
    let values: Vec<f64> = [0.90, 0.94, 0.98, 1.02, 1.04]
        .iter()
        .map(|f| f * gpd)
        .collect();
    let sys = BouncingBall {
        gamma: values[0],
        restitution: e,
    };
    // Take-off at the impact phase φ with velocity π (one table period of flight), run to
    // t = 2π: the orbit's state at phase 0.
    let phi = sys.period1_phase().unwrap();
    let mut run = Solver::new(&sys, phi, [sys.table(phi), PI], SolverOptions::default()).unwrap();
    run.integrate_to(TAU, &mut ()).unwrap();
    let opts = SweepOptions {
        transient: 2000,
        record: 16,
        mode: SweepMode::Follow(Direction::Up),
        ..SweepOptions::default()
    };
    let s = sweep(&sys, BouncingBallParam::Gamma, &values, run.state(), &opts).unwrap();
    let labels: Vec<String> = s.iter().map(q).collect();
    assert_eq!(
        labels,
        ["1/1", "1/1", "1/1", "2/2", "2/2"],
        "Γ = {values:?}"
    );
}

/// The hardening Duffing oscillator x'' + 0.1x' + x + 0.3x³ = 0.5 cos ωt has coexisting
/// small and large period-1 orbits between its two folds; harmonic balance,
/// [(1 − ω² + ¾βa²)² + (δω)²]a² = γ², puts them at ω ≈ 1.33 and 1.71 (three amplitudes
/// for ω in between: 0.41, 2.19 and 2.48 at ω = 1.5). Followed up in ω from rest at 1.0
/// the sweep stays on the large branch through the band; followed down from 2.0 on the
/// small one. Outside the band the two directions end on the same orbit.
#[test]
fn follow_up_and_down_differ_across_the_duffing_hysteresis() {
    let sys = Duffing {
        delta: 0.1,
        alpha: 1.0,
        beta: 0.3,
        gamma: 0.5,
        omega: 1.0,
    };
    let values: Vec<f64> = (0..11).map(|i| 1.0 + 0.1 * i as f64).collect();
    let run = |direction| {
        let opts = SweepOptions {
            transient: 400,
            record: 10,
            mode: SweepMode::Follow(direction),
            ..SweepOptions::default()
        };
        sweep(&sys, DuffingParam::Omega, &values, [0.0, 0.0], &opts).unwrap()
    };
    let (up, down) = (run(Direction::Up), run(Direction::Down));
    // The amplitude of a near-harmonic orbit from its stroboscopic point.
    let amplitude = |p: &SweepPoint<2>| {
        let y = p.outcome.as_ref().unwrap().final_state;
        (y[0] * y[0] + (y[1] / p.value).powi(2)).sqrt()
    };
    for i in 0..values.len() {
        assert_eq!((up[i].index, down[i].index), (i, i));
        assert_eq!(q(&up[i]), "0/1");
        assert_eq!(q(&down[i]), "0/1");
        let (a_up, a_down) = (amplitude(&up[i]), amplitude(&down[i]));
        let w = values[i];
        if (1.35..=1.65).contains(&w) {
            assert!(
                a_up > 1.5 && a_down < 0.8,
                "ω = {w}: {a_up} up, {a_down} down"
            );
        }
        if !(1.25..=1.75).contains(&w) {
            assert!(
                (a_up - a_down).abs() < 1e-6,
                "ω = {w}: {a_up} up, {a_down} down"
            );
        }
    }
    // The down sweep's first point is the highest value: it starts from rest.
    assert_eq!(down[10].start, [0.0, 0.0]);
    assert_eq!(
        down[9].start,
        down[10].outcome.as_ref().unwrap().final_state
    );
}

/// Independent points do not depend on the thread count, and the gate confirms a stable
/// non-impacting orbit of the impact oscillator (|μ|max = e^{−cT/2}, T = 2π/ω).
#[test]
fn independent_points_are_the_same_on_any_thread_count_and_the_gate_confirms() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.3,
        omega: 0.5,
        stop: 1.0,
        restitution: 0.8,
    };
    let values = [0.2, 0.3, 0.4, 0.5];
    let opts = |threads| SweepOptions {
        transient: 200,
        record: 40,
        gate: Some(GateOptions {
            cap: 400,
            ..GateOptions::default()
        }),
        threads: Some(threads),
        ..SweepOptions::default()
    };
    let one = sweep(
        &sys,
        ImpactOscillatorParam::Amplitude,
        &values,
        [0.0; 2],
        &opts(1),
    )
    .unwrap();
    let two = sweep(
        &sys,
        ImpactOscillatorParam::Amplitude,
        &values,
        [0.0; 2],
        &opts(2),
    )
    .unwrap();
    assert_eq!(one, two);
    let expected = (-0.1 * (TAU / 0.5) / 2.0).exp();
    for p in &one {
        let g = p.outcome.as_ref().unwrap().gate.as_ref().unwrap();
        let m = g.verdict.modulus().unwrap();
        assert!(
            (m - expected).abs() < 1e-6,
            "|μ| = {m}, expected {expected}"
        );
        assert_eq!(g.verdict.label(), "0/1");
        assert!(g.verdict.settled());
    }
}

/// A map over (A, ω) of the impact oscillator: each cell is the sweep's point at its
/// parameters (bit for bit), and the non-impacting cells are exactly those with A below
/// A_gr(ω) = 0.751665 at ω = 0.5 and 1.258968 at ω = 1.5 (known-values.md).
#[test]
fn a_parameter_map_labels_each_cell_as_its_sweep_point() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.1,
        omega: 0.5,
        stop: 1.0,
        restitution: 0.8,
    };
    let amps = ParamAxis {
        param: ImpactOscillatorParam::Amplitude,
        values: vec![0.2, 0.3, 0.4],
    };
    let omegas = ParamAxis {
        param: ImpactOscillatorParam::Omega,
        values: vec![0.5, 1.5],
    };
    let opts = SweepOptions {
        transient: 300,
        record: 10,
        ..SweepOptions::default()
    };
    let m = param_map(&sys, &amps, &omegas, [0.0, 0.0], &opts).unwrap();
    assert_eq!(m.cells.len(), 6);
    for (k, cell) in m.cells.iter().enumerate() {
        let (a, w) = (amps.values[k % 3], omegas.values[k / 3]);
        let here = ImpactOscillator {
            amplitude: a,
            omega: w,
            ..sys
        };
        assert_eq!(cell, &run_point(&here, [0.0, 0.0], &opts));
        let d = cell.as_ref().unwrap();
        assert!(a < here.grazing_amplitude());
        assert_eq!(d.periodicity.q(), "0/1", "A = {a}, ω = {w}");
    }
}

/// The unforced double well x'' + 0.2x' − x + x³ = 0: its two wells (±1, 0) have basins
/// exchanged by (x, v) → (−x, −v), so on a grid symmetric under that map (with no point
/// on the saddle's stable manifold) each basin holds exactly half the points, and opposite
/// points reach opposite wells (the model crate's basins test of the same system).
#[test]
fn double_well_basins_are_two_equal_halves() {
    let sys = Duffing {
        delta: 0.2,
        alpha: -1.0,
        beta: 1.0,
        gamma: 0.0,
        omega: 1.0,
    };
    let xs = vec![-1.3, -0.7, -0.2, 0.2, 0.7, 1.3];
    let x = StateAxis {
        component: 0,
        values: xs.clone(),
    };
    let v = StateAxis {
        component: 1,
        values: xs.iter().map(|x| x * 0.9).collect(),
    };
    let opts = SweepOptions {
        transient: 60,
        record: 8,
        ..SweepOptions::default()
    };
    let b = basins(&sys, &x, &v, [0.0, 0.0], &opts, &MatchOptions::default()).unwrap();
    assert_eq!(b.basins.attractors.len(), 2);
    for a in &b.basins.attractors {
        assert_eq!(a.fraction, 0.5);
        assert!((a.cycle[0][0].abs() - 1.0).abs() < 1e-6);
    }
    let n = b.starts.len();
    for k in 0..n {
        let (BasinLabel::Attractor { id: a }, BasinLabel::Attractor { id: o }) =
            (b.basins.labels[k], b.basins.labels[n - 1 - k])
        else {
            panic!("cell {k} reached no attractor");
        };
        assert_ne!(a, o, "cells {k} and {} reach the same well", n - 1 - k);
    }
}

/// Bad inputs are refused before any point runs, each error naming the value and its rule.
#[test]
fn bad_inputs_are_refused_with_the_rule() {
    let sys = Duffing {
        delta: 0.1,
        alpha: 1.0,
        beta: 0.3,
        gamma: 0.5,
        omega: 1.0,
    };
    let opts = SweepOptions::default();
    let err = |r: Result<Vec<SweepPoint<2>>, SweepError>| r.unwrap_err().to_string();
    let e = err(sweep(&sys, DuffingParam::Omega, &[], [0.0; 2], &opts));
    assert!(e.contains("`values`") && e.contains("empty"), "{e}");
    let e = err(sweep(
        &sys,
        DuffingParam::Omega,
        &[1.0, f64::NAN],
        [0.0; 2],
        &opts,
    ));
    assert!(e.contains("values[1]") && e.contains("finite"), "{e}");
    let e = err(sweep(
        &sys,
        DuffingParam::Omega,
        &[1.0, -2.0],
        [0.0; 2],
        &opts,
    ));
    assert!(e.contains("-2") && e.contains("omega"), "{e}");
    let e = err(sweep(
        &sys,
        DuffingParam::Omega,
        &[1.0],
        [f64::INFINITY, 0.0],
        &opts,
    ));
    assert!(e.contains("start[0]"), "{e}");
    let short = SweepOptions {
        record: 1,
        ..SweepOptions::default()
    };
    let e = err(sweep(&sys, DuffingParam::Omega, &[1.0], [0.0; 2], &short));
    assert!(e.contains("`record`") && e.contains(">= 2"), "{e}");
    let threads = SweepOptions {
        threads: Some(0),
        ..SweepOptions::default()
    };
    let e = err(sweep(&sys, DuffingParam::Omega, &[1.0], [0.0; 2], &threads));
    assert!(e.contains("threads"), "{e}");
    let axis = |values: Vec<f64>| ParamAxis {
        param: DuffingParam::Omega,
        values,
    };
    let e = param_map(&sys, &axis(vec![1.0]), &axis(vec![1.0]), [0.0; 2], &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("must differ"), "{e}");
    let st = |component| StateAxis {
        component,
        values: vec![0.1],
    };
    let m = MatchOptions::default();
    let e = basins(&sys, &st(0), &st(2), [0.0; 2], &opts, &m)
        .unwrap_err()
        .to_string();
    assert!(e.contains("y component") && e.contains("below 2"), "{e}");
    let e = basins(&sys, &st(1), &st(1), [0.0; 2], &opts, &m)
        .unwrap_err()
        .to_string();
    assert!(e.contains("must differ"), "{e}");
}

/// λ1 of each point when asked: the damped linear oscillator that never reaches its stop
/// has λ1 = −c/2 (the closed form of `largest_exponent`'s example), and the label of the one
/// rule stays periodic with it.
#[test]
fn lyapunov_exponent_of_each_point_is_minus_c_over_two() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.1,
        omega: 0.7,
        stop: 100.0,
        restitution: 0.8,
    };
    let opts = SweepOptions {
        transient: 50,
        record: 10,
        lyapunov: Some(400),
        ..SweepOptions::default()
    };
    let s = sweep(
        &sys,
        ImpactOscillatorParam::Amplitude,
        &[0.1, 0.2],
        [0.0; 2],
        &opts,
    )
    .unwrap();
    for p in &s {
        let d = p.outcome.as_ref().unwrap();
        let l = d.lyapunov.expect("λ1 asked for").exponent;
        assert!((l + 0.05).abs() < 2e-3, "λ1 = {l}");
        assert_eq!(d.class, MotionClass::Periodic { p: 0, n: 1 });
    }
}

/// A point whose integration fails keeps its typed error, and a continuation goes on from
/// where the failed point started: k = −10⁴ makes x grow as e^{100 t} until the state
/// overflows.
#[test]
fn a_failed_point_keeps_its_error_and_the_continuation_goes_on() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.1,
        omega: 0.7,
        stop: 1e300,
        restitution: 0.8,
    };
    let opts = SweepOptions {
        transient: 50,
        record: 4,
        mode: SweepMode::Follow(Direction::Up),
        ..SweepOptions::default()
    };
    let start = [0.01, 0.0];
    let s = sweep(
        &sys,
        ImpactOscillatorParam::K,
        &[1.0, -1e4, 2.0],
        start,
        &opts,
    )
    .unwrap();
    assert!(s[1].outcome.is_err(), "{:?}", s[1].outcome);
    assert_eq!(s[1].start, start);
    // Up: −10⁴ first (it fails), then 1 from the same start, then 2 from 1's end.
    assert_eq!(s[0].start, start);
    assert_eq!(s[2].start, s[0].outcome.as_ref().unwrap().final_state);
}

/// Cancellation (Ctrl-C in Python): a cancel test that says stop after k points ends the
/// sweep, the map and the basins with `Cancelled` (independent and followed runs alike),
/// and one that never does gives the uncancelled result.
#[test]
fn a_cancelled_sweep_map_or_basin_grid_says_so() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use wheelrail_core::analysis::param_map::{basins_cancellable, param_map_cancellable};
    use wheelrail_core::analysis::param_sweep::sweep_cancellable;
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.5,
        omega: 0.5,
        stop: 1.0,
        restitution: 0.8,
    };
    let values = [0.3, 0.4, 0.5, 0.6];
    let after = |k: usize| {
        let asked = AtomicUsize::new(0);
        move || asked.fetch_add(1, Ordering::Relaxed) >= k
    };
    for mode in [SweepMode::Independent, SweepMode::Follow(Direction::Up)] {
        let opts = SweepOptions {
            transient: 20,
            record: 4,
            mode,
            threads: Some(1),
            ..SweepOptions::default()
        };
        let p = ImpactOscillatorParam::Amplitude;
        let full = sweep(&sys, p, &values, [0.0, 0.0], &opts).unwrap();
        let never = sweep_cancellable(&sys, p, &values, [0.0, 0.0], &opts, &|| false).unwrap();
        assert_eq!(full.len(), never.len());
        for (a, b) in full.iter().zip(&never) {
            assert_eq!(
                a.outcome.as_ref().unwrap().final_state,
                b.outcome.as_ref().unwrap().final_state
            );
        }
        let r = sweep_cancellable(&sys, p, &values, [0.0, 0.0], &opts, &after(2));
        assert!(
            matches!(r, Err(SweepError::Cancelled)),
            "{mode:?}: {:?}",
            r.map(|v| v.len())
        );
    }
    let opts = SweepOptions {
        transient: 20,
        record: 4,
        threads: Some(1),
        ..SweepOptions::default()
    };
    let x = ParamAxis {
        param: ImpactOscillatorParam::Amplitude,
        values: vec![0.3, 0.5],
    };
    let y = ParamAxis {
        param: ImpactOscillatorParam::Omega,
        values: vec![0.5, 0.6],
    };
    let r = param_map_cancellable(&sys, &x, &y, [0.0, 0.0], &opts, &after(1));
    assert!(matches!(r, Err(SweepError::Cancelled)));
    let sx = StateAxis {
        component: 0,
        values: vec![-0.5, 0.5],
    };
    let sy = StateAxis {
        component: 1,
        values: vec![-0.5, 0.5],
    };
    let m = MatchOptions::default();
    let r = basins_cancellable(&sys, &sx, &sy, [0.0, 0.0], &opts, &m, &after(3));
    assert!(matches!(r, Err(SweepError::Cancelled)));
    assert!(basins_cancellable(&sys, &sx, &sy, [0.0, 0.0], &opts, &m, &|| false).is_ok());
}
