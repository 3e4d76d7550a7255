//! The bifurcations of the paper preset found by continuation alone, each confirmed by a
//! brute-force sweep (a continuation sweep with follow, blocks = 1) across it:
//! - the 1/1 orbit loses stability as ω decreases by a Neimark-Sacker bifurcation;
//! - at ζ = 0.013 and ω = 1.09 (within the range 1.085–1.095 that `reproduce`'s §5.2 scan
//!   chooses from: 1.095 in the full study, 1.085 with --quick) the 1/1 orbit period-doubles
//!   as μk22 increases;
//! - the 2/2 orbit that coexists with the 1/1 at ω = 1.15 is joined to the 1/1 branch by a
//!   period doubling above 1.15.

use wheelrail::analysis::MotionLabel;
use wheelrail::analysis::sweep::{SweepMode, SweepSpec, run_sweep};
use wheelrail::model::{ContactLaw, WheelRail, WheelRailParams};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::stability::{
    Bifurcation, BifurcationKind, Branch, BranchSpec, ContinuationOptions, MultiplierKind,
    continue_orbit, stability_map_options, switch_at_period_doubling,
};
use wheelrail::{Method, Param, Tolerances};

/// The final state of a DP5 run from rest at tolerance `rtol`, and its q.
fn settle(params: WheelRailParams, rtol: f64, periods: u64) -> ([f64; 4], String) {
    let mut spec = RunSpec {
        params,
        transient_periods: periods,
        record_periods: 40,
        ..RunSpec::default()
    };
    spec.solver.method = Method::Dp5;
    spec.solver.tol = Tolerances {
        rtol,
        atol: rtol * 1e-3,
    };
    let out = simulate(&spec).unwrap();
    (out.final_state, out.periodicity.q())
}

fn branch(
    params: WheelRailParams,
    start: [f64; 4],
    param: Param,
    to: f64,
    periods: usize,
) -> Branch<4> {
    let sys = WheelRail::new(params, ContactLaw::OneSided).unwrap();
    let spec = BranchSpec {
        param,
        from: params.get(param),
        to,
        phase: 0.0,
        periods,
    };
    continue_orbit(
        &sys,
        start,
        &spec,
        &ContinuationOptions::default(),
        &stability_map_options(),
    )
    .unwrap()
}

fn first(branch: &Branch<4>, pick: impl Fn(&Bifurcation<4>) -> bool) -> Bifurcation<4> {
    branch
        .bifurcations
        .iter()
        .find(|b| pick(b))
        .cloned()
        .unwrap_or_else(|| panic!("not found among {:?}", branch.bifurcations))
}

/// q at each value of a follow sweep from `start` over `values` (in order).
fn follow(
    params: WheelRailParams,
    start: [f64; 4],
    param: Param,
    from: f64,
    to: f64,
    points: usize,
) -> Vec<(f64, Option<(usize, usize)>)> {
    let spec = SweepSpec {
        base: RunSpec {
            params,
            transient_periods: 600,
            record_periods: 60,
            initial: start,
            ..RunSpec::default()
        },
        param,
        from,
        to,
        points,
        mode: SweepMode::Follow,
        blocks: 1,
        analyses: Default::default(),
    };
    let mut results = run_sweep(&spec, &[], &|_| {});
    results.sort_by(|a, b| {
        let (da, db) = ((a.value - from).abs(), (b.value - from).abs());
        da.total_cmp(&db)
    });
    results
        .iter()
        .map(|r| {
            let per = r.outcome.as_ref().unwrap().periodicity;
            (
                r.value,
                (per.label == MotionLabel::Periodic).then_some((per.p, per.n)),
            )
        })
        .collect()
}

#[test]
fn the_1_1_orbit_loses_stability_by_a_neimark_sacker_bifurcation_as_omega_decreases() {
    let params = WheelRailParams::paper();
    let (start, q) = settle(params, 1e-9, 400);
    assert_eq!(q, "1/1");
    let b = branch(params, start, Param::Omega, 1.08, 1);
    let ns = first(&b, |_| true);
    // The first bifurcation met going down is a Neimark-Sacker point: a complex pair
    // crosses the unit circle with arg μ ≈ 2.47 (rotation number ≈ 0.393), near the
    // paper's Hopf point at 1.138 but below it.
    let BifurcationKind::NeimarkSacker {
        argument,
        rotation_number,
    } = ns.kind
    else {
        panic!("expected a Neimark-Sacker point, got {:?}", ns.kind);
    };
    assert!((ns.param - 1.12233).abs() < 1e-4, "ω_NS = {}", ns.param);
    assert!(ns.uncertainty.unwrap() < 1e-8 * ns.param);
    assert!(
        (argument - 2.4707).abs() < 1e-3
            && (rotation_number - argument / std::f64::consts::TAU).abs() < 1e-15
    );
    let critical = ns
        .floquet
        .multipliers
        .iter()
        .filter(|m| {
            matches!(m.kind, MultiplierKind::ComplexPair { .. }) && (m.modulus - 1.0).abs() < 1e-6
        })
        .count();
    assert_eq!(critical, 2, "one complex pair on the unit circle");
    let (i, j) = ns.between;
    assert!(b.points[i].stable() && !b.points[j].stable());
    // The brute force: following the 1/1 motion down across ω_NS, it stays 1/1 above and is
    // aperiodic below.
    let sweep = follow(
        params,
        start,
        Param::Omega,
        ns.param + 0.004,
        ns.param - 0.004,
        3,
    );
    assert_eq!(sweep[0].1, Some((1, 1)), "{sweep:?}");
    assert_eq!(
        sweep[2].1, None,
        "below ω_NS the 1/1 motion is gone: {sweep:?}"
    );
}

#[test]
fn the_1_1_orbit_period_doubles_in_mu_k22_at_zeta_0_013() {
    let mut params = WheelRailParams::paper();
    params.zeta = 0.013;
    params.omega = 1.09;
    // At μk22 = 1100 the motion from rest is aperiodic; Newton's method finds the unstable
    // 1/1 orbit there, and its branch is followed down.
    params.mu_k22 = 1100.0;
    let (start, _) = settle(params, 1e-9, 300);
    let b = branch(params, start, Param::MuK22, 650.0, 1);
    let pds: Vec<&Bifurcation<4>> = b
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pds.len(), 2, "{:?}", b.bifurcations);
    // Going up in μk22 the 1/1 orbit first doubles at about 720.05 (the paper: 2/2 at 750),
    // and is stable again above about 835.22.
    let pd = pds
        .iter()
        .min_by(|a, b| a.param.total_cmp(&b.param))
        .unwrap();
    assert!((pd.param - 720.05).abs() < 0.1, "μk22_PD = {}", pd.param);
    assert!(pd.uncertainty.unwrap() < 1e-8 * pd.param);
    assert!(
        pd.floquet
            .multipliers
            .iter()
            .any(|m| (m.re + 1.0).abs() < 1e-6 && m.im == 0.0)
    );
    // The brute force: from the 1/1 orbit at about 700 on this branch, following up across
    // the period doubling gives 1/1 below and 2/2 above.
    let near = b
        .points
        .iter()
        .min_by(|a, c| (a.param - 700.0).abs().total_cmp(&(c.param - 700.0).abs()))
        .unwrap();
    assert!(
        near.stable(),
        "the 1/1 orbit below the period doubling is stable"
    );
    let at = WheelRailParams {
        mu_k22: near.param,
        ..params
    };
    let sweep = follow(at, near.state, Param::MuK22, near.param, pd.param + 10.0, 3);
    assert_eq!(sweep[0].1, Some((1, 1)), "{sweep:?}");
    assert_eq!(sweep[2].1, Some((2, 2)), "{sweep:?}");
}

#[test]
fn the_coexisting_2_2_orbit_at_omega_1_15_is_born_in_a_period_doubling_of_the_1_1() {
    let params = WheelRailParams::paper();
    // DP5 at rtol 1e-10 from rest reaches the 2/2 motion at ω = 1.15, at 1e-9 the 1/1.
    let (start2, q) = settle(params, 1e-10, 500);
    assert_eq!(q, "2/2");
    let (start1, q) = settle(params, 1e-9, 400);
    assert_eq!(q, "1/1");
    // The 1/1 branch as ω increases: period doublings at about 1.1578 and 1.2031.
    let one = branch(params, start1, Param::Omega, 1.25, 1);
    let pds: Vec<&Bifurcation<4>> = one
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pds.len(), 2, "{:?}", one.bifurcations);
    let upper = pds
        .iter()
        .max_by(|a, b| a.param.total_cmp(&b.param))
        .unwrap();
    assert!((upper.param - 1.20305).abs() < 1e-4, "{}", upper.param);
    // Switch onto the doubled branch there and follow it down to 1.15: it arrives at the
    // 2/2 orbit found by simulation (at one of the two points of the 2-cycle).
    let sys = WheelRail::new(params, ContactLaw::OneSided).unwrap();
    let spec = BranchSpec {
        param: Param::Omega,
        from: 1.25,
        to: 1.15,
        phase: 0.0,
        periods: 1,
    };
    let doubled = switch_at_period_doubling(
        &sys,
        upper,
        &spec,
        &ContinuationOptions::default(),
        &stability_map_options(),
    )
    .unwrap();
    let end = doubled.points.last().unwrap();
    assert_eq!(
        end.param, 1.15,
        "the doubled branch reaches 1.15: {:?}",
        doubled.end
    );
    assert!(
        doubled
            .points
            .iter()
            .skip(1)
            .all(|p| p.impacts == 2 && p.stable())
    );
    let two_cycle = {
        let at = WheelRail::new(params, ContactLaw::OneSided).unwrap();
        let once = wheelrail::stability::stroboscopic_map(
            &at,
            start2,
            0.0,
            1,
            None,
            &stability_map_options(),
        )
        .unwrap();
        [start2, once.coords]
    };
    let distance = two_cycle
        .iter()
        .map(|x| {
            (0..4)
                .map(|i| (x[i] - end.state[i]).abs())
                .fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        distance < 1e-6,
        "the doubled branch ends {distance:e} from the simulated 2/2 orbit"
    );
    // The brute force: following the 2/2 motion up across the period doubling, it becomes
    // 1/1.
    let sweep = follow(params, start2, Param::Omega, 1.15, upper.param + 0.005, 8);
    let below = sweep.iter().filter(|(w, _)| *w < upper.param - 1e-3);
    assert!(below.clone().all(|(_, q)| *q == Some((2, 2))), "{sweep:?}");
    assert_eq!(sweep.last().unwrap().1, Some((1, 1)), "{sweep:?}");
}
