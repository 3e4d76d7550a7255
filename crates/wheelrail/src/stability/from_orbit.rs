//! The continuation of `wheelrail continue` as one typed function, so that the command, the
//! Python package and the browser explorer run the same code: the branch of a periodic
//! orbit, optionally the branches of twice the period switched onto at its period doublings,
//! and optionally the two-parameter curves of its located folds, period doublings and
//! Neimark-Sacker points.

use super::{
    Bifurcation, BifurcationCurve, BifurcationKind, Branch, BranchEnd, BranchPoint, BranchSpec,
    ContinuationOptions, CurveKind, CurveSpec, MapOptions, PeriodicOrbit, StabilityError,
    continue_bifurcation, continue_orbit_watched, switch_at_period_doubling,
};
use crate::model::{ContactMode, Param, WheelRail};
use crate::run::RunSpec;

/// What to continue: the parameter, its range and the numerical options.
#[derive(Debug, Clone)]
pub struct ContinueSpec {
    /// The continuation parameter.
    pub param: Param,
    /// The start value: the run's value of `param`, where the start orbit was found.
    pub from: f64,
    /// The end value.
    pub to: f64,
    /// Steps, tolerances and direction of the continuation.
    pub options: ContinuationOptions,
    /// The Poincaré map's integration.
    pub map: MapOptions,
    /// Switch at every period doubling of the main branch onto the branch of twice the
    /// period, and continue that too.
    pub switch: bool,
    /// The second parameter and its range `(second, from, to)`: continue the curve of every
    /// fold, period doubling and Neimark-Sacker point of the main branch in both parameters.
    pub second: Option<(Param, f64, f64)>,
}

/// A two-parameter curve that could not be continued.
#[derive(Debug, Clone)]
pub struct CurveFailure {
    /// The kind of the located point the curve was to start from.
    pub kind: BifurcationKind,
    /// Its value of the first parameter.
    pub param: f64,
    /// Why the curve failed.
    pub error: StabilityError,
}

/// A continued branch and its name (`main`, `doubled-1`, …, as in branch.csv).
#[derive(Debug, Clone)]
pub struct NamedBranch {
    /// `main`, or `doubled-K` for the branch switched onto at the K-th period doubling.
    pub name: String,
    /// The branch.
    pub branch: Branch<4>,
}

/// The result of [`continue_from_orbit`].
#[derive(Debug, Clone)]
pub struct Continued {
    /// The branch specification used (its phase and period are the start orbit's).
    pub spec: BranchSpec<Param>,
    /// The main branch first, then the switched ones.
    pub branches: Vec<NamedBranch>,
    /// The period doublings where the switch failed, and why.
    pub switch_failures: Vec<(f64, StabilityError)>,
    /// The two-parameter curves (with [`ContinueSpec::second`]), in the order of their start
    /// points on the main branch.
    pub curves: Vec<BifurcationCurve>,
    /// The located points whose curve failed, and why.
    pub curve_failures: Vec<CurveFailure>,
}

impl Continued {
    /// Every located bifurcation with the name of its branch, in branch order.
    pub fn bifurcations(&self) -> Vec<(&str, &Bifurcation<4>)> {
        self.branches
            .iter()
            .flat_map(|b| {
                b.branch
                    .bifurcations
                    .iter()
                    .map(move |x| (b.name.as_str(), x))
            })
            .collect()
    }
}

/// Continues `orbit`, a periodic orbit of `run`'s model (found by
/// [`orbit_from_run`](super::orbit_from_run) or [`find_orbit`](super::find_orbit) at
/// `spec.from`), in `spec.param` toward `spec.to`, and with `spec.switch` the branches of
/// twice the period at its period doublings, and with `spec.second` the two-parameter curves
/// of the main branch's folds, period doublings and Neimark-Sacker points. `watch` sees every
/// point of the main branch as it is added; returning `false` stops the continuation
/// ([`BranchEnd::Stopped`]) and skips the switches and the curves.
///
/// ```
/// use wheelrail::run::RunSpec;
/// use wheelrail::stability::*;
/// use wheelrail::{Method, Param};
/// // The paper preset's 1/1 orbit at ω = 1.15, continued down: a Neimark-Sacker point at
/// // ω = 1.1223270 (the worked example of this module).
/// let mut run = RunSpec { transient_periods: 300, record_periods: 20, ..RunSpec::default() };
/// run.solver.method = Method::Dp5;
/// let map = stability_map_options();
/// let (orbit, _) = orbit_from_run(&run, None, &NewtonOptions::default(), &map).unwrap();
/// let spec = ContinueSpec { param: Param::Omega, from: 1.15, to: 1.08,
///     options: ContinuationOptions::default(), map, switch: false, second: None };
/// let done = continue_from_orbit(&run, &orbit, &spec, &|_| true).unwrap();
/// let (branch, ns) = done.bifurcations()[0];
/// assert_eq!(branch, "main");
/// assert!((ns.param - 1.1223270).abs() < 1e-6);
/// ```
pub fn continue_from_orbit(
    run: &RunSpec,
    orbit: &PeriodicOrbit<4, ContactMode>,
    spec: &ContinueSpec,
    watch: &dyn Fn(&BranchPoint<4>) -> bool,
) -> Result<Continued, StabilityError> {
    let sys = WheelRail::new(run.params, run.contact)?;
    let branch_spec = BranchSpec {
        param: spec.param,
        from: spec.from,
        to: spec.to,
        phase: orbit.phase,
        periods: orbit.periods,
    };
    let main = continue_orbit_watched(
        &sys,
        orbit.state,
        &branch_spec,
        &spec.options,
        &spec.map,
        watch,
    )?;
    let stopped = matches!(main.end, BranchEnd::Stopped { .. });
    let mut branches = Vec::new();
    let mut switch_failures = Vec::new();
    if spec.switch && !stopped {
        let pds = main
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::PeriodDoubling);
        for (k, pd) in pds.enumerate() {
            match switch_at_period_doubling(&sys, pd, &branch_spec, &spec.options, &spec.map) {
                Ok(b) => branches.push(NamedBranch {
                    name: format!("doubled-{}", k + 1),
                    branch: b,
                }),
                Err(e) => switch_failures.push((pd.param, e)),
            }
        }
    }
    let mut curves = Vec::new();
    let mut curve_failures = Vec::new();
    if let Some((second, lo, hi)) = spec.second.filter(|_| !stopped) {
        let curve_spec = CurveSpec {
            first: spec.param,
            first_range: (spec.from, spec.to),
            second,
            second_range: (lo, hi),
            phase: branch_spec.phase,
            periods: branch_spec.periods,
        };
        for b in main
            .bifurcations
            .iter()
            .filter(|b| CurveKind::of(&b.kind).is_some())
        {
            match continue_bifurcation(&sys, b, &curve_spec, &spec.options, &spec.map) {
                Ok(c) => curves.push(c),
                Err(error) => curve_failures.push(CurveFailure {
                    kind: b.kind,
                    param: b.param,
                    error,
                }),
            }
        }
    }
    branches.insert(
        0,
        NamedBranch {
            name: "main".to_string(),
            branch: main,
        },
    );
    Ok(Continued {
        spec: branch_spec,
        branches,
        switch_failures,
        curves,
        curve_failures,
    })
}
