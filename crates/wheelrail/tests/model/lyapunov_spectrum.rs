//! The Lyapunov spectrum by tangent dynamics and QR re-orthonormalisation (Benettin et al.
//! 1980; Shimada & Nagashima 1979), with saltation at every switch and reset (Müller 1995),
//! against the known values of `known-values.md`.

use crate::common::tolerant;
use wheelrail::analysis::lyapunov::{LyapunovOptions, largest_exponent};
use wheelrail::analysis::lyapunov_spectrum::{SpectrumOptions, lyapunov_spectrum};
use wheelrail::model::{ContactLaw, WheelRail, WheelRailParams};
use wheelrail::reference::{Duffing, ImpactOscillator, Lorenz};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::tangent::TangentErrorControl;
use wheelrail::{Method, SolverOptions};

fn dop853(rtol: f64) -> SolverOptions {
    tolerant(Method::Dop853, rtol)
}

/// The spectrum's default options (the step control watches the tangent vectors too).
fn options(interval: f64, intervals: u64) -> SpectrumOptions {
    SpectrumOptions::new(interval, intervals, 20)
}

/// The built-in model with forcing = 0 from near rest never reaches the rail (x1 < b), and
/// its cubic air spring vanishes to first order at x2 = 0: the motion decays as the damped
/// linear 2-DOF system x1'' = −2ζ(x1' − x2') − (x1 − x2),
/// μm x2'' = 2ζx1' − 2ζ(1 + μc2)x2' + x1 − (1 + μk21)x2 (paper Eq 8 without contact and
/// forcing), whose exponents are the
/// real parts of its eigenvalues, each complex pair's twice. With the state-only control the
/// steps grew with the decaying state and λ3,4 came out −0.0325 instead of −0.0256.
#[test]
fn unforced_model_has_the_exponents_of_the_damped_linear_system() {
    let mut p = WheelRailParams::paper();
    p.forcing = 0.0;
    let a = nalgebra::Matrix4::new(
        0.0,
        1.0,
        0.0,
        0.0,
        -1.0,
        -2.0 * p.zeta,
        1.0,
        2.0 * p.zeta,
        0.0,
        0.0,
        0.0,
        1.0,
        1.0 / p.mu_m,
        2.0 * p.zeta / p.mu_m,
        -(1.0 + p.mu_k21) / p.mu_m,
        -2.0 * p.zeta * (1.0 + p.mu_c2) / p.mu_m,
    );
    let mut expected: Vec<f64> = a.complex_eigenvalues().iter().map(|z| z.re).collect();
    expected.sort_by(|x, y| y.total_cmp(x));
    assert!((expected[2] + 0.0256).abs() < 5e-5, "{expected:?}");
    let sys = WheelRail::new(p, ContactLaw::OneSided).unwrap();
    let s = lyapunov_spectrum(
        &sys,
        0.0,
        [1e-3, 0.0, 5e-4, 0.0],
        dop853(1e-10),
        &options(p.forcing_period(), 600),
    )
    .unwrap();
    eprintln!(
        "forcing = 0: {:?} vs Re eig {expected:?}, {} RHS evaluations",
        s.exponents, s.stats.rhs_evals
    );
    assert_eq!(s.crossings, 0, "never reaches the rail");
    for (i, (got, want)) in s.exponents.iter().zip(&expected).enumerate() {
        assert!((got - want).abs() < 1e-3, "λ{} = {got} vs {want}", i + 1);
    }
    let trace: f64 = expected.iter().sum();
    assert!(
        (s.sum() - trace).abs() < 1e-8,
        "Σλ = {} vs tr A = {trace}",
        s.sum()
    );
}

/// Lorenz σ = 10, ρ = 28, β = 8/3: λ1 ≈ 0.906, λ2 = 0, λ3 ≈ −14.57, and exactly
/// Σλ = −(σ + 1 + β) = −13.6667 (Sprott; ChaosTools.jl tests λ1 ∈ (0.85, 0.95)).
#[test]
fn lorenz_spectrum() {
    let s = lyapunov_spectrum(
        &Lorenz::default(),
        0.0,
        [1.0, 1.0, 20.0],
        dop853(1e-10),
        &options(1.0, 2000),
    )
    .unwrap();
    let [l1, l2, l3] = [s.exponents[0], s.exponents[1], s.exponents[2]];
    eprintln!("Lorenz: {:?}, sum {}", s.exponents, s.sum());
    assert!(l1 > 0.85 && l1 < 0.95, "λ1 = {l1}");
    assert!(l2.abs() < 0.02, "λ2 = {l2}");
    assert!(l3 > -14.7 && l3 < -14.4, "λ3 = {l3}");
    let exact = -(10.0 + 1.0 + 8.0 / 3.0);
    assert!(
        (s.sum() - exact).abs() < 1e-6,
        "Σλ = {} vs {exact}",
        s.sum()
    );
    assert!((s.liouville_sum() - exact).abs() < 1e-9);
    // Kaplan-Yorke: 2 + (λ1 + λ2)/|λ3| ≈ 2.06.
    let d = s.kaplan_yorke_dimension();
    assert!(d > 2.04 && d < 2.08, "D_KY = {d}");
}

/// x'' + 0.2x' − x + x³ = 0.3 cos t: λ1 ∈ (0.14, 0.18), exactly λ1 + λ2 = −0.2
/// (ChaosTools.jl continuous Lyapunov tests).
#[test]
fn forced_duffing_spectrum() {
    let s = lyapunov_spectrum(
        &Duffing::chaotic(),
        0.0,
        [0.1, 0.0],
        dop853(1e-10),
        &options(std::f64::consts::TAU, 1500),
    )
    .unwrap();
    eprintln!("Duffing: {:?}", s.exponents);
    assert!(
        s.exponents[0] > 0.14 && s.exponents[0] < 0.18,
        "λ1 = {}",
        s.exponents[0]
    );
    assert!((s.sum() + 0.2).abs() < 1e-7, "Σλ = {}", s.sum());
}

/// Rigid impacts: each contributes ln r² to the sum, so Σλ = −c + 2 ln r × (impacts per
/// unit time), the Liouville identity with jumps.
#[test]
fn impact_oscillator_sum_includes_the_saltation() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.5,
        omega: 1.2,
        stop: 1.0,
        restitution: 0.8,
    };
    let period = std::f64::consts::TAU / sys.omega;
    let s = lyapunov_spectrum(&sys, 0.0, [0.0, 0.0], dop853(1e-11), &options(period, 300)).unwrap();
    assert!(s.crossings > 100, "the orbit impacts");
    let impacts_per_time = s.saltation_rate / (2.0 * 0.8f64.ln());
    assert!(impacts_per_time > 0.1);
    assert!((s.trace_average + 0.1).abs() < 1e-12);
    assert!(
        (s.sum() - s.liouville_sum()).abs() < 1e-7,
        "Σλ = {} vs Liouville {}",
        s.sum(),
        s.liouville_sum()
    );
}

/// The wheel-rail model in its chaotic regime (ω = 1.0935, the paper's §5.1): the sum is
/// −2ζ(1 + μc3 × contact fraction) − 2ζ(1 + μc2)/μm with det S = 1, and the largest
/// exponent agrees with the two-orbit estimate within their error bounds.
#[test]
fn wheel_rail_spectrum_agrees_with_the_two_orbit_estimate() {
    let mut params = WheelRailParams::paper();
    params.omega = 1.0935;
    let spec = RunSpec {
        params,
        transient_periods: 300,
        record_periods: 1,
        ..RunSpec::default()
    };
    let start = simulate(&spec).unwrap();
    let sys = WheelRail::new(params, ContactLaw::OneSided).unwrap();
    let period = params.forcing_period();
    let t0 = start.final_time;
    // The state-only step control, so that the tangent run takes the steps of the state
    // alone, as the two-orbit estimate's reference orbit does: the two then follow the same
    // trajectory through the chaos (the default full control takes other steps, and the
    // trajectories part within a few hundred periods).
    let mut opts = options(period, 600);
    opts.tangent.error_control = TangentErrorControl::StateOnly;
    let s = lyapunov_spectrum(&sys, t0, start.final_state, dop853(1e-10), &opts).unwrap();
    assert_eq!(s.saltation_rate, 0.0, "det S = 1 at every contact switch");
    let p = params;
    let contact_fraction =
        (s.trace_average + 2.0 * p.zeta + 2.0 * p.zeta * (1.0 + p.mu_c2) / p.mu_m)
            / (-2.0 * p.zeta * p.mu_c3);
    assert!(
        contact_fraction > 0.0 && contact_fraction < 0.5,
        "{contact_fraction}"
    );
    assert!((s.sum() - s.liouville_sum()).abs() < 1e-8);
    let two_orbit = largest_exponent(
        &sys,
        t0,
        start.final_state,
        dop853(1e-10),
        LyapunovOptions {
            d0: 1e-7,
            interval: period,
            intervals: 600,
            settle_intervals: 20,
        },
    )
    .unwrap();
    let l1 = s.exponents[0];
    eprintln!(
        "wheel-rail ω = 1.0935: {:?} ± {:?}; two-orbit {} ± {}",
        s.exponents,
        s.evidence.iter().map(|e| e.bound()).collect::<Vec<_>>(),
        two_orbit.exponent,
        two_orbit.evidence.bound()
    );
    assert!(l1 > 0.02, "chaotic: λ1 = {l1}");
    // Both follow the same trajectory, one through the tangent flow and one through a
    // companion orbit 1e-7 away, so they agree far better than either's error bound.
    assert!(
        (l1 - two_orbit.exponent).abs() <= 0.01 * l1,
        "spectrum λ1 = {l1} vs two-orbit {}",
        two_orbit.exponent
    );
}

/// The cost of the two step controls on the paper preset, for BENCHMARKS.md (run with
/// `--nocapture`): vector-field evaluations of the spectrum over 200 forcing periods after
/// 20, at the stable 1/1 orbit (ω = 1.15) and in the chaotic regime (ω = 1.0935), from the
/// end of a 300-period run. Each spectrum must still satisfy Liouville's formula.
#[test]
fn spectrum_cost_of_the_two_error_controls() {
    for omega in [1.15, 1.0935] {
        let mut params = WheelRailParams::paper();
        params.omega = omega;
        let spec = RunSpec {
            params,
            transient_periods: 300,
            record_periods: 1,
            ..RunSpec::default()
        };
        let start = simulate(&spec).unwrap();
        let sys = WheelRail::new(params, ContactLaw::OneSided).unwrap();
        let mut evals = Vec::new();
        for control in [TangentErrorControl::Full, TangentErrorControl::StateOnly] {
            let mut opts = options(params.forcing_period(), 200);
            opts.tangent.error_control = control;
            let started = std::time::Instant::now();
            let s = lyapunov_spectrum(
                &sys,
                start.final_time,
                start.final_state,
                spec.solver,
                &opts,
            )
            .unwrap();
            let wall = started.elapsed().as_secs_f64();
            assert!((s.sum() - s.liouville_sum()).abs() < 1e-8, "{control:?}");
            eprintln!(
                "spectrum cost, ω = {omega}, {control:?}: {} RHS evaluations, {} steps, {wall:.3} s; {:?}",
                s.stats.rhs_evals, s.stats.accepted_steps, s.exponents
            );
            evals.push(s.stats.rhs_evals as f64);
        }
        eprintln!(
            "spectrum cost, ω = {omega}: full / state-only = {:.2}",
            evals[0] / evals[1]
        );
    }
}
