//! Attractors of a grid of runs, found by one rule in the order of the grid, for any
//! system: the matching that the wheel-rail model's basins (`wheelrail::analysis::basins`)
//! and the generic basins ([`crate::analysis::param_map::basins`]) use. In the spirit of
//! the recurrence method of Attractors.jl (Datseris & Wagemakers 2022), which labels a
//! trajectory by the recurring section cells it settles in:
//!
//! 1. A **periodic** run (q = p/n) ends on a cycle of n stroboscopic points (the last n of
//!    its record). The cycle is first reduced to its smallest period: the least divisor d
//!    of n (with p·d/n whole) for which the points repeat after d periods to the run's own
//!    periodicity tolerance, giving q = (p·d/n)/d (the periodicity test can reject d when
//!    an impact falls on the edge of its counting window, and report a multiple). The run
//!    reaches a known attractor when that attractor has the same reduced p and n and, for
//!    some rotation of the cycle, every point lies within `tol` times the attractor's
//!    scale (∞-norm, scale = max(1, largest |coordinate|)) of the attractor's point.
//!    Otherwise it founds a new attractor, of which it is the representative.
//! 2. A **quasi-periodic** or **chaotic** run is summarised by the box of its recorded
//!    stroboscopic points; it reaches a known attractor of the same class whose box
//!    overlaps its own (widened by `tol` times the scale in every coordinate), else it
//!    founds one.
//! 3. **Not settled**, **unclassified** (aperiodic without λ1) and **failed** runs reach no
//!    attractor; they are counted apart.
//!
//! Each periodic attractor can then be refined by shooting ([`refine`]).

use crate::analysis::classify::{ExponentEvidence, MotionClass};
use crate::analysis::{MotionLabel, Periodicity};
use crate::error::IntegrationError;
use crate::stability::{MapOptions, Multiplier, NewtonOptions, find_orbit};
use crate::system::Forced;
use crate::tangent::TangentDim;
use serde::{Deserialize, Serialize};

/// What one grid point's run reached (a summary of its record).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinRun {
    /// q = p/n of the recorded window.
    pub periodicity: Periodicity,
    /// The label by [`crate::analysis::classify()`].
    pub class: MotionClass,
    /// λ1 with its evidence, where computed.
    pub lyapunov: Option<ExponentEvidence>,
    /// Why λ1 failed, where it did.
    pub lyapunov_error: Option<IntegrationError>,
    /// The last n stroboscopic points of a periodic run (its cycle), in time order.
    pub cycle: Vec<Vec<f64>>,
    /// The box (per-coordinate minimum and maximum) of the recorded stroboscopic points of
    /// an aperiodic run.
    pub bounds: Option<(Vec<f64>, Vec<f64>)>,
    /// Forcing periods of transient integrated.
    pub transient_used: u64,
    /// Accepted steps of the run.
    pub accepted_steps: u64,
}

impl BasinRun {
    /// A run's summary from its record: the last n stroboscopic points of a periodic
    /// record (its cycle), or the box of all of them for an aperiodic one.
    pub fn of_record<const N: usize>(
        strobe: &[[f64; N]],
        periodicity: Periodicity,
        class: MotionClass,
        lyapunov: Option<ExponentEvidence>,
        lyapunov_error: Option<IntegrationError>,
        transient_used: u64,
        accepted_steps: u64,
    ) -> BasinRun {
        let (cycle, bounds) = match periodicity.label {
            MotionLabel::Periodic => (
                strobe[strobe.len().saturating_sub(periodicity.n)..]
                    .iter()
                    .map(|s| s.to_vec())
                    .collect(),
                None,
            ),
            MotionLabel::Aperiodic => {
                let lo = (0..N)
                    .map(|c| strobe.iter().map(|s| s[c]).fold(f64::INFINITY, f64::min))
                    .collect();
                let hi = (0..N)
                    .map(|c| {
                        strobe
                            .iter()
                            .map(|s| s[c])
                            .fold(f64::NEG_INFINITY, f64::max)
                    })
                    .collect();
                (Vec::new(), Some((lo, hi)))
            }
        };
        BasinRun {
            periodicity,
            class,
            lyapunov,
            lyapunov_error,
            cycle,
            bounds,
            transient_used,
            accepted_steps,
        }
    }
}

/// The tolerance of attractor matching (rule of the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchOptions {
    /// Relative distance (∞-norm, to the attractor's scale max(1, largest |coordinate|))
    /// within which two section points are the same.
    pub tol: f64,
}

impl Default for MatchOptions {
    fn default() -> Self {
        MatchOptions { tol: 1e-3 }
    }
}

/// The kind of an attractor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum AttractorKind {
    /// A periodic orbit with q = p/n.
    Periodic {
        /// Impacts per period of the orbit.
        p: usize,
        /// Forcing periods per period of the orbit.
        n: usize,
    },
    /// A quasi-periodic attractor (λ1 within its bound of zero).
    QuasiPeriodic,
    /// A chaotic attractor.
    Chaotic,
}

impl AttractorKind {
    /// `p/n`, `quasi-periodic` or `chaotic`.
    pub fn name(&self) -> String {
        match self {
            AttractorKind::Periodic { p, n } => format!("{p}/{n}"),
            AttractorKind::QuasiPeriodic => "quasi-periodic".into(),
            AttractorKind::Chaotic => "chaotic".into(),
        }
    }

    fn of(class: &MotionClass) -> Option<AttractorKind> {
        match *class {
            MotionClass::Periodic { p, n } => Some(AttractorKind::Periodic { p, n }),
            MotionClass::QuasiPeriodic => Some(AttractorKind::QuasiPeriodic),
            MotionClass::Chaotic => Some(AttractorKind::Chaotic),
            MotionClass::NotSettled | MotionClass::Unclassified => None,
        }
    }
}

/// A periodic attractor refined by shooting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefinedOrbit {
    /// The state of the orbit on the stroboscopic section of the grid's phase.
    pub state: Vec<f64>,
    /// q = p/n of the orbit (p counted by the map).
    pub q: String,
    /// `|Pⁿ(x) − x|∞` at `state`.
    pub residual: f64,
    /// The Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// The relative distance from `state` to the nearest point of the cycle the runs
    /// reached (∞-norm over the attractor's scale).
    pub distance_to_cycle: f64,
}

/// One attractor found on the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attractor {
    /// Its number, from 1, in the order of the first grid point that reached it.
    pub id: usize,
    /// Its kind (q for a periodic orbit).
    pub kind: AttractorKind,
    /// The grid index of its representative (the first point that reached it).
    pub representative: usize,
    /// The representative's initial state.
    pub start: Vec<f64>,
    /// The cycle of a periodic attractor as its representative reached it (n points of the
    /// reduced period).
    pub cycle: Vec<Vec<f64>>,
    /// The box of an aperiodic attractor's representative.
    pub bounds: Option<(Vec<f64>, Vec<f64>)>,
    /// Grid points in its basin.
    pub basin_points: usize,
    /// Their share of the grid.
    pub fraction: f64,
    /// The orbit refined by shooting, when asked and converged.
    pub orbit: Option<RefinedOrbit>,
    /// Why the refinement failed, when it did.
    pub refine_error: Option<String>,
}

/// What a grid point reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "label", rename_all = "kebab-case")]
pub enum BasinLabel {
    /// Attractor `id`.
    Attractor {
        /// Its number, from 1.
        id: usize,
    },
    /// Aperiodic and contracting: not on its attractor yet.
    NotSettled,
    /// Aperiodic without λ1.
    Unclassified,
    /// The integration stopped.
    Failed,
}

impl BasinLabel {
    /// The `label` column of basins.csv: `attractor`, `not-settled`, `unclassified` or
    /// `failed`.
    pub fn column(&self) -> &'static str {
        match self {
            BasinLabel::Attractor { .. } => "attractor",
            BasinLabel::NotSettled => "not-settled",
            BasinLabel::Unclassified => "unclassified",
            BasinLabel::Failed => "failed",
        }
    }
}

/// The attractors of a grid and the label of every point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Basins {
    /// Per grid point, in index order.
    pub labels: Vec<BasinLabel>,
    /// The attractors, by id.
    pub attractors: Vec<Attractor>,
    /// Points not settled.
    pub not_settled: usize,
    /// Points unclassified.
    pub unclassified: usize,
    /// Points whose integration failed.
    pub failed: usize,
}

fn scale_of<'a>(points: impl IntoIterator<Item = &'a Vec<f64>>) -> f64 {
    points
        .into_iter()
        .flat_map(|p| p.iter())
        .fold(1.0f64, |m, v| m.max(v.abs()))
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(
            0.0f64,
            |m, d| if d.is_nan() { f64::INFINITY } else { m.max(d) },
        )
}

/// The kind and cycle of a periodic run reduced to the cycle's smallest period (rule 1 of
/// the module docs); other kinds unchanged.
fn reduced(kind: AttractorKind, run: &BasinRun) -> (AttractorKind, Vec<Vec<f64>>) {
    let AttractorKind::Periodic { p, n } = kind else {
        return (kind, run.cycle.clone());
    };
    let tol = run.periodicity.tol_abs;
    let cycle = &run.cycle;
    for d in (1..n).filter(|d| n % d == 0 && (p * d) % n == 0) {
        if cycle.len() == n && (0..n).all(|k| distance(&cycle[k], &cycle[(k + d) % n]) <= tol) {
            let kind = AttractorKind::Periodic { p: p * d / n, n: d };
            return (kind, cycle[n - d..].to_vec());
        }
    }
    (kind, cycle.clone())
}

/// Whether `cycle` is `reference` up to a rotation, within `tol` relative.
fn cycles_match(cycle: &[Vec<f64>], reference: &[Vec<f64>], tol: f64) -> bool {
    let n = reference.len();
    if cycle.len() != n || n == 0 {
        return false;
    }
    let limit = tol * scale_of(reference);
    (0..n).any(|r| (0..n).all(|k| distance(&cycle[k], &reference[(k + r) % n]) <= limit))
}

fn boxes_overlap(a: &(Vec<f64>, Vec<f64>), b: &(Vec<f64>, Vec<f64>), tol: f64) -> bool {
    let margin = tol * scale_of([&a.0, &a.1, &b.0, &b.1]);
    (0..a.0.len()).all(|c| a.0[c] <= b.1[c] + margin && b.0[c] <= a.1[c] + margin)
}

/// Finds the attractors of a grid by the rule of the module docs: `runs[k]` is grid point
/// k's run (or the error that stopped it) and `starts[k]` its initial state.
///
/// ```
/// use wheelrail_core::analysis::attractors::{BasinLabel, BasinRun, MatchOptions, identify};
/// use wheelrail_core::analysis::{MotionClass, PeriodicityOptions, detect_period};
/// // Two runs on the same fixed point (within 1e-5) and one on another.
/// let run = |x: f64| {
///     let per = detect_period(&[[x, 0.0]; 4], 0.0, 1.0, &[], PeriodicityOptions::default());
///     Ok(BasinRun { periodicity: per, class: MotionClass::Periodic { p: 0, n: 1 }, lyapunov: None,
///         lyapunov_error: None, cycle: vec![vec![x, 0.0]], bounds: None, transient_used: 10,
///         accepted_steps: 100 })
/// };
/// let runs = vec![run(1.0), run(-1.0), run(1.00001)];
/// let starts = vec![vec![0.5, 0.0], vec![-0.5, 0.0], vec![0.6, 0.0]];
/// let b = identify(&runs, &starts, &MatchOptions::default());
/// assert_eq!(b.attractors.len(), 2);
/// assert_eq!(b.labels[2], BasinLabel::Attractor { id: 1 });
/// assert_eq!(b.attractors[0].fraction, 2.0 / 3.0);
/// ```
pub fn identify(
    runs: &[Result<BasinRun, IntegrationError>],
    starts: &[Vec<f64>],
    opts: &MatchOptions,
) -> Basins {
    let mut attractors: Vec<Attractor> = Vec::new();
    let mut labels = Vec::with_capacity(runs.len());
    let (mut not_settled, mut unclassified, mut failed) = (0, 0, 0);
    for (index, run) in runs.iter().enumerate() {
        let label = match run {
            Err(_) => {
                failed += 1;
                BasinLabel::Failed
            }
            Ok(r) => match AttractorKind::of(&r.class) {
                None if r.class == MotionClass::NotSettled => {
                    not_settled += 1;
                    BasinLabel::NotSettled
                }
                None => {
                    unclassified += 1;
                    BasinLabel::Unclassified
                }
                Some(kind) => {
                    let (kind, cycle) = reduced(kind, r);
                    let known = attractors.iter_mut().find(|a| {
                        a.kind == kind
                            && match (&a.bounds, &r.bounds) {
                                (Some(ab), Some(rb)) => boxes_overlap(ab, rb, opts.tol),
                                (None, None) => cycles_match(&cycle, &a.cycle, opts.tol),
                                _ => false,
                            }
                    });
                    let id = match known {
                        Some(a) => {
                            a.basin_points += 1;
                            a.id
                        }
                        None => {
                            let id = attractors.len() + 1;
                            attractors.push(Attractor {
                                id,
                                kind,
                                representative: index,
                                start: starts.get(index).cloned().unwrap_or_default(),
                                cycle,
                                bounds: r.bounds.clone(),
                                basin_points: 1,
                                fraction: 0.0,
                                orbit: None,
                                refine_error: None,
                            });
                            id
                        }
                    };
                    BasinLabel::Attractor { id }
                }
            },
        };
        labels.push(label);
    }
    let total = runs.len().max(1) as f64;
    for a in &mut attractors {
        a.fraction = a.basin_points as f64 / total;
    }
    Basins {
        labels,
        attractors,
        not_settled,
        unclassified,
        failed,
    }
}

/// Refines every periodic attractor of `basins` by shooting on the stroboscopic map of
/// `sys` at `phase` ([`find_orbit`]), from the first point of its cycle: the exact state,
/// q, and the Floquet multipliers. A failure is recorded in the attractor's
/// `refine_error`; aperiodic attractors are left as they are.
pub fn refine<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    phase: f64,
    basins: &mut Basins,
    newton: &NewtonOptions,
    map: &MapOptions,
) {
    for a in &mut basins.attractors {
        let AttractorKind::Periodic { n, .. } = a.kind else {
            continue;
        };
        let Ok(guess) = <[f64; N]>::try_from(a.cycle[0].as_slice()) else {
            a.refine_error = Some(format!("the cycle point has not {N} coordinates"));
            continue;
        };
        match find_orbit(sys, guess, phase, n, newton, map) {
            Ok(orbit) => {
                let state = orbit.state.to_vec();
                let scale = scale_of(&a.cycle);
                let distance_to_cycle = a
                    .cycle
                    .iter()
                    .map(|c| distance(c, &state) / scale)
                    .fold(f64::INFINITY, f64::min);
                a.orbit = Some(RefinedOrbit {
                    q: orbit.q(),
                    residual: orbit.residual,
                    stable: orbit.floquet.is_stable(),
                    multipliers: orbit.floquet.multipliers.clone(),
                    state,
                    distance_to_cycle,
                });
            }
            Err(e) => a.refine_error = Some(e.to_string()),
        }
    }
}
