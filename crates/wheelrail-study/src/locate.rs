//! Continuation evidence of the study's bifurcation claims: the periodic orbit a claim
//! starts from (its `before` state, q = p/n) is found by shooting from the point of the
//! claim's sweep that shows q = p/n nearest to the paper's location, continued over the
//! sweep's whole range in both directions ([`wheelrail::stability::continue_orbit`], stable
//! and unstable parts alike), and every bifurcation located on it is handed to the judge
//! with its Floquet multipliers.
//!
//! The maps run at [`stability_map_options`] (DOP853, rtol 1e-11), whatever the sweeps'
//! own tolerance: the located values are then limited by the location tolerance, not by
//! the integration.

use crate::claims::{BifurcationKind, Claim, ClaimKind, ClaimedState, Location};
use crate::evidence::{ContinuationEvidence, CrisisCollision, LocatedBifurcation};
use crate::gather::SweepRun;
use wheelrail::analysis::MotionLabel;
use wheelrail::analysis::crisis::{CrisisOptions, collision};
use wheelrail::analysis::sweep::{PointData, PointResult};
use wheelrail::model::{Param, WheelRail};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::stability::{
    BifurcationKind as Located, Branch, BranchSpec, ContinuationOptions, Direction, NewtonOptions,
    StabilityError, continue_orbit, find_orbit, stability_map_options,
};

/// Why a claim has no continuation evidence.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContinuationGap {
    /// The claim is not a bifurcation continuation can locate (a crisis, a state), or it
    /// names no periodic state before the bifurcation to continue.
    #[error("the claim names no periodic orbit whose bifurcations continuation can locate")]
    NotLocatable,
    /// No point of the sweep shows the orbit the claim starts from.
    #[error("no point of the sweep {sweep} shows q = {p}/{n} to start the continuation from")]
    NoStart {
        /// The sweep searched.
        sweep: String,
        /// The claimed impacts per n periods.
        p: usize,
        /// The claimed period.
        n: usize,
    },
    /// Shooting from the sweep's point found an orbit of a shorter period.
    #[error(
        "shooting from the sweep's point at {value} converged to an orbit of minimal period \
         {minimal}, not the claimed {n}"
    )]
    ShorterPeriod {
        /// The sweep's parameter value there.
        value: f64,
        /// The minimal period found.
        minimal: usize,
        /// The period wanted.
        n: usize,
    },
    /// Shooting or continuation failed.
    #[error("at {value}: {error}")]
    Failed {
        /// The parameter value it started from.
        value: f64,
        /// The error.
        error: StabilityError,
    },
}

/// The kind of a located bifurcation as the claims name them (`None` for a branch point,
/// which no claim names).
pub fn claim_kind(kind: &Located) -> Option<BifurcationKind> {
    match kind {
        Located::Fold => Some(BifurcationKind::Fold),
        Located::BranchPoint => None,
        Located::PeriodDoubling => Some(BifurcationKind::PeriodDoubling),
        Located::NeimarkSacker { .. } => Some(BifurcationKind::Torus),
        Located::Grazing { .. } => Some(BifurcationKind::Grazing),
    }
}

/// The sweep point a continuation of the q = p/n orbit starts from: a successful point
/// with that q, nearest to the paper's location `at`.
fn start_point<'a>(
    at: &Location,
    (p, n): (usize, usize),
    points: &'a [PointResult],
) -> Option<(f64, &'a PointData)> {
    points
        .iter()
        .filter_map(|pt| match &pt.outcome {
            Ok(d)
                if d.periodicity.label == MotionLabel::Periodic
                    && (d.periodicity.p, d.periodicity.n) == (p, n) =>
            {
                Some((pt.value, d))
            }
            _ => None,
        })
        .min_by(|a, b| at.distance(a.0).0.total_cmp(&at.distance(b.0).0))
}

/// Continues the orbit `claim` starts from over the range of `sweep` and returns the
/// evidence, with the branch itself (for figures).
///
/// ```no_run
/// # use wheelrail_study::{paper_claims, locate::locate_bifurcations};
/// # fn demo(sweep: &wheelrail_study::gather::SweepRun) {
/// let claims = paper_claims();
/// let hopf = claims.iter().find(|c| c.id == "5.1-hopf").unwrap();
/// match locate_bifurcations(hopf, sweep) {
///     Ok((evidence, _branch)) => println!("{} located points", evidence.located.len()),
///     Err(gap) => println!("no continuation evidence: {gap}"),
/// }
/// # }
/// ```
pub fn locate_bifurcations(
    claim: &Claim,
    sweep: &SweepRun,
) -> Result<(ContinuationEvidence, Branch<4>), ContinuationGap> {
    let ClaimKind::Bifurcation {
        bifurcation,
        at,
        before: Some(ClaimedState::Periodic { p, n }),
        ..
    } = &claim.kind
    else {
        return Err(ContinuationGap::NotLocatable);
    };
    if *bifurcation == BifurcationKind::BoundaryCrisis {
        return Err(ContinuationGap::NotLocatable);
    }
    let (value, data) =
        start_point(at, (*p, *n), &sweep.points).ok_or_else(|| ContinuationGap::NoStart {
            sweep: sweep.name.clone(),
            p: *p,
            n: *n,
        })?;
    let failed = |error: StabilityError| ContinuationGap::Failed { value, error };
    let param: Param = sweep.spec.param;
    let mut params = sweep.spec.base.params;
    params.set(param, value).map_err(|e| failed(e.into()))?;
    let sys = WheelRail::new(params, sweep.spec.base.contact).map_err(|e| failed(e.into()))?;
    let map = stability_map_options();
    let orbit = find_orbit(
        &sys,
        data.final_state,
        params.tau,
        *n,
        &NewtonOptions::default(),
        &map,
    )
    .map_err(failed)?;
    if orbit.minimal_periods != *n {
        return Err(ContinuationGap::ShorterPeriod {
            value,
            minimal: orbit.minimal_periods,
            n: *n,
        });
    }
    let spec = BranchSpec {
        param,
        from: sweep.spec.from,
        to: sweep.spec.to,
        phase: params.tau,
        periods: *n,
    };
    let opts = ContinuationOptions {
        direction: Direction::Both,
        ..ContinuationOptions::default()
    };
    let branch = continue_orbit(&sys, orbit.state, &spec, &opts, &map).map_err(failed)?;
    Ok((evidence_of(&branch, opts.locate_tol), branch))
}

/// The evidence of a continued branch: its covered interval, and each located point of a
/// kind a claim can name, with the q of the orbit there, its multipliers and its
/// uncertainty. The tolerance is the largest location uncertainty from two map tolerances
/// (at least `locate_tol`; a point whose relocation failed counts with its bracket, and
/// its row says that its uncertainty is unavailable).
pub fn evidence_of(branch: &Branch<4>, locate_tol: f64) -> ContinuationEvidence {
    let lo = branch
        .points
        .iter()
        .map(|b| b.param)
        .fold(f64::INFINITY, f64::min);
    let hi = branch
        .points
        .iter()
        .map(|b| b.param)
        .fold(f64::NEG_INFINITY, f64::max);
    let located: Vec<LocatedBifurcation> = branch
        .bifurcations
        .iter()
        .filter_map(|b| {
            let kind = claim_kind(&b.kind)?;
            let impacts = branch.points.get(b.between.0).map(|pt| pt.impacts)?;
            Some(LocatedBifurcation {
                kind,
                value: b.param,
                orbit: Some((impacts, branch.periods)),
                multipliers: b.floquet.multipliers.iter().map(|m| (m.re, m.im)).collect(),
                uncertainty: b.uncertainty,
                bracket: b.bracket,
            })
        })
        .collect();
    let tolerance = branch
        .bifurcations
        .iter()
        .map(|b| b.uncertainty.unwrap_or(b.bracket))
        .fold(locate_tol, f64::max);
    ContinuationEvidence {
        from: lo,
        to: hi,
        tolerance,
        located,
    }
}

/// The collision evidence of every entry into aperiodic motion of `sweep` (a point whose
/// periodicity test fails right after a point with q = p/n): the p/n orbit is found by
/// shooting at the entry's parameter from the end state of the point before (Newton's
/// method converges to the orbit whether or not it is still stable), its impact-section
/// points are integrated over its n periods, and their distance to the entry point's
/// section points is compared with the contact distance of the crisis rule
/// ([`wheelrail::analysis::crisis::collision`]), in the section coordinates
/// (phase, x1', x2, x2'). An entry whose shooting fails, or converges to an orbit of another
/// period, has no collision evidence (the judge then finds no collision).
pub fn crisis_collisions(sweep: &SweepRun, opts: &CrisisOptions) -> Vec<CrisisCollision> {
    let section = |d: &PointData| -> Vec<Vec<f64>> {
        d.section
            .iter()
            .map(|p| vec![p.phase, p.state[1], p.state[2], p.state[3]])
            .collect()
    };
    let map = stability_map_options();
    sweep
        .points
        .windows(2)
        .filter_map(|pair| {
            let (Ok(prev), Ok(entry)) = (&pair[0].outcome, &pair[1].outcome) else {
                return None;
            };
            if prev.periodicity.label != MotionLabel::Periodic
                || entry.periodicity.label == MotionLabel::Periodic
            {
                return None;
            }
            let n = prev.periodicity.n;
            let value = pair[1].value;
            let spec = sweep.spec.point_spec(value, prev.final_state);
            let sys = WheelRail::new(spec.params, spec.contact).ok()?;
            let orbit = find_orbit(
                &sys,
                prev.final_state,
                spec.params.tau,
                n,
                &NewtonOptions::default(),
                &map,
            )
            .ok()?;
            if orbit.minimal_periods != n {
                return None;
            }
            let run = RunSpec {
                initial: orbit.state,
                transient_periods: 0,
                record_periods: n as u64,
                ..spec
            };
            let out = simulate(&run).ok()?;
            let orbit_points: Vec<Vec<f64>> = out
                .section
                .iter()
                .map(|p| vec![p.phase, p.state[1], p.state[2], p.state[3]])
                .collect();
            let c = collision(&section(entry), &orbit_points, opts)?;
            Some(CrisisCollision {
                value,
                orbit: (prev.periodicity.p, n),
                stable: orbit.floquet.is_stable(),
                collision: c,
            })
        })
        .collect()
}
