//! Pseudo-arclength continuation of periodic orbits in one parameter, with the detection
//! and location of their bifurcations, and branch switching at a period doubling.
//!
//! The unknowns are `u = (x, p/σ)`: the state on the stroboscopic section and the parameter
//! scaled by `σ` (the width of the parameter range by default), so that both weigh alike in
//! the arclength. A branch point `u` satisfies `F(u) = Pⁿ(x, p) − x = 0`. From a point `u`
//! with unit tangent `v` (the null vector of `DF = [DPⁿ − I, σ ∂Pⁿ/∂p]`), the predictor is
//! `u + h v` and Keller's corrector solves `F(u) = 0`, `v · (u − u_pred) = 0` by Newton's
//! method (Keller 1977; Allgower & Georg, *Introduction to Numerical Continuation Methods*,
//! 1990, ch. 2). The step `h` grows after easy corrections and halves after failed ones.
//! Nothing depends on stability: unstable orbits are followed as well as stable ones.
//!
//! Between consecutive points the test functions
//! - `ψ_fold = det(DPⁿ − I)` (a real multiplier through +1),
//! - `ψ_pd = det(DPⁿ + I)` (a real multiplier through −1),
//! - `ψ_ns = det(DPⁿ ⊙ DPⁿ − I)`, the bialternate product (a complex pair through the unit
//!   circle; a sign change without a change in the complex multipliers outside the circle
//!   is a neutral saddle and is skipped),
//! - the number of impacts in n periods (grazing: an extremum of the contact surface
//!   function passes through zero and the impact count changes),
//!
//! are watched. A sign change (a count change for grazing) is located by the Illinois
//! method on the arclength between the two points (bisection for the count), each trial
//! point corrected onto the branch, until the parameter is bracketed to
//! [`ContinuationOptions::locate_tol`] in
//! arclength (so to at most that times `σ` in the parameter). A fold is told from a branch point by the
//! sign change of the tangent's parameter component (Seydel 2010, §5.2).
//!
//! Each located point is then located again with the map's integration tolerances
//! tightened ×1/100, and its uncertainty is the larger of the shift between the two values
//! and the bracket (the rule and its cost are stated in `relocate.rs`,
//! [`crate::stability::TIGHTENING`]): the bracket alone says nothing of the map's error.
//! A sign change of the first three that happens only across a grazing, or that its locator
//! places where the orbit touches the surface, is the multipliers' jump there, reported as
//! the grazing (with the multipliers on either side), never as a fold, period doubling or
//! Neimark-Sacker point (the rule of [`crate::stability::sign_change_cause`]).

use super::StabilityError;
use super::arclength::{Equations, Evaluated, Next, Steps, correct, inf_norm, tangent, trace};
use super::floquet::{Floquet, MultiplierKind, floquet_multipliers};
use super::grazing::{
    GRAZING_TOUCH, MultiplierJump, SignChangeCause, sign_change_cause, touches_surface,
};
use super::linalg::{bialternate_square, det_shifted, dmatrix, null_vector};
use super::map::{MapImage, MapOptions, stroboscopic_map};
use super::neimark_sacker::neimark_sacker_argument;
use super::orbit::{NewtonOptions, find_orbit};
use crate::error::{ParamError, check_finite, check_positive};
use crate::system::Forced;
use crate::tangent::TangentDim;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Which way to go from the start point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Toward the end of the range.
    Forward,
    /// Away from it.
    Backward,
    /// Both ways: the backward part first, reversed, then the forward part.
    Both,
}

/// Options of the continuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContinuationOptions {
    /// First arclength step (scaled units).
    pub step: f64,
    /// Smallest step before the continuation gives up.
    pub step_min: f64,
    /// Largest step.
    pub step_max: f64,
    /// Most points on the branch (each way).
    pub max_points: usize,
    /// The corrector (and the start's Newton method).
    pub newton: NewtonOptions,
    /// The parameter scale σ; the width of the range when `None`.
    pub param_scale: Option<f64>,
    /// Bifurcation points are located until they are bracketed to this arclength (scaled
    /// units), so the parameter is bracketed to at most this times σ.
    pub locate_tol: f64,
    /// Whether to detect and locate bifurcations.
    pub detect: bool,
    /// Which way to go.
    pub direction: Direction,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            step: 0.02,
            step_min: 1e-9,
            step_max: 0.05,
            max_points: 2000,
            newton: NewtonOptions {
                max_iterations: 8,
                ..NewtonOptions::default()
            },
            param_scale: None,
            locate_tol: 1e-11,
            detect: true,
            direction: Direction::Forward,
        }
    }
}

impl ContinuationOptions {
    /// Checks the options.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("step", self.step)?;
        check_positive("step_min", self.step_min)?;
        check_positive("step_max", self.step_max)?;
        if self.step_min > self.step || self.step > self.step_max {
            return Err(ParamError::new(
                "step",
                self.step,
                format!(
                    "must lie in [step_min, step_max] = [{}, {}]",
                    self.step_min, self.step_max
                ),
            ));
        }
        if let Some(s) = self.param_scale {
            check_positive("param_scale", s)?;
        }
        check_positive("locate_tol", self.locate_tol)?;
        if self.max_points < 2 {
            return Err(ParamError::new(
                "max_points",
                self.max_points as f64,
                "must be >= 2",
            ));
        }
        self.newton.validate()
    }
}

/// What to continue: the orbit of period `periods` on the section at `phase`, in `param`,
/// within `[from, to]` (either order), starting near the state given to
/// [`continue_orbit`] at the system's current value of `param`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BranchSpec<P> {
    /// The parameter.
    pub param: P,
    /// One end of the range; `Forward` heads toward `to`.
    pub from: f64,
    /// The other end.
    pub to: f64,
    /// The stroboscopic section's forcing phase.
    pub phase: f64,
    /// Forcing periods per period of the orbit.
    pub periods: usize,
}

/// The test functions at a branch point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestFunctions {
    /// det(DPⁿ − I).
    pub fold: f64,
    /// det(DPⁿ + I).
    pub period_doubling: f64,
    /// det(DPⁿ ⊙ DPⁿ − I).
    pub neimark_sacker: f64,
    /// The extremum of the impact surface function nearest to zero (signed), if any.
    pub grazing: Option<f64>,
}

/// A point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint<const N: usize> {
    /// Parameter value.
    pub param: f64,
    /// State on the section.
    #[serde(with = "serde_array")]
    pub state: [f64; N],
    /// Multipliers.
    pub floquet: Floquet,
    /// Impacts in one period of the orbit (the p of q = p/n).
    pub impacts: usize,
    /// The state at each of those impacts (at the surface, before the crossing's action),
    /// in time order: the points the orbit leaves on the impact section.
    pub impact_states: Vec<Vec<f64>>,
    /// Test functions.
    pub test: TestFunctions,
    /// The unit tangent in scaled coordinates (N state components, then p/σ).
    pub tangent: Vec<f64>,
    /// Arclength from the start (scaled; negative on the backward part).
    pub arclength: f64,
}

impl<const N: usize> BranchPoint<N> {
    /// Whether the orbit is stable.
    pub fn stable(&self) -> bool {
        self.floquet.is_stable()
    }
}

/// The type of a bifurcation point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum BifurcationKind {
    /// A real multiplier through +1 where the branch turns back in the parameter.
    Fold,
    /// A real multiplier through +1 where the branch goes on (another branch crosses).
    BranchPoint,
    /// A real multiplier through −1: an orbit of twice the period is born.
    PeriodDoubling,
    /// A complex pair through the unit circle: an invariant circle (a torus) is born.
    NeimarkSacker {
        /// arg μ of the critical pair, in (0, π).
        argument: f64,
        /// arg μ / 2π: the rotation number of the born circle per period of the orbit.
        rotation_number: f64,
    },
    /// The orbit touches the impact surface: the number of impacts per period changes.
    Grazing {
        /// Impacts per period on the side of the earlier branch point.
        impacts_before: usize,
        /// Impacts per period on the other side; `None` when the branch ends at the
        /// grazing (the corrector cannot cross it, as for a rigid impact, whose map has a
        /// square-root singularity there).
        impacts_after: Option<usize>,
    },
}

impl BifurcationKind {
    /// A short name: `fold`, `branch-point`, `period-doubling`, `neimark-sacker`, `grazing`.
    pub fn name(&self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::BranchPoint => "branch-point",
            BifurcationKind::PeriodDoubling => "period-doubling",
            BifurcationKind::NeimarkSacker { .. } => "neimark-sacker",
            BifurcationKind::Grazing { .. } => "grazing",
        }
    }
}

/// A located bifurcation point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bifurcation<const N: usize> {
    /// The type.
    pub kind: BifurcationKind,
    /// The located parameter value.
    pub param: f64,
    /// The uncertainty of `param`: the larger of `bracket` and the shift of the point when
    /// it is located again with the map's integration tolerances tightened ×1/100
    /// ([`crate::stability::TIGHTENING`]); `None` when that relocation failed.
    pub uncertainty: Option<f64>,
    /// Width of the final location bracket in the parameter (for a branch that ends at a
    /// grazing, the extrapolation's distance from the last point).
    pub bracket: f64,
    /// The state there.
    #[serde(with = "serde_array")]
    pub state: [f64; N],
    /// The multipliers there.
    pub floquet: Floquet,
    /// The branch points on either side (indices into [`Branch::points`]).
    pub between: (usize, usize),
    /// The unit tangent there (scaled coordinates).
    pub tangent: Vec<f64>,
    /// At a grazing located between two branch points: the multipliers on either side,
    /// where they jump (see [`crate::stability::sign_change_cause`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jump: Option<MultiplierJump>,
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
pub enum BranchEnd {
    /// It reached an end of the parameter range.
    Bound {
        /// The end.
        value: f64,
    },
    /// It reached the most points.
    MaxPoints,
    /// The corrector failed even at the smallest step.
    StepTooSmall {
        /// The last parameter value reached.
        param: f64,
        /// The error of the last failure.
        error: String,
    },
    /// The caller's watch asked it to stop (the explorer's Stop button).
    Stopped {
        /// The last parameter value reached.
        param: f64,
    },
}

/// Why a branch ended, in words (the CLI's `continue` adds its option names).
///
/// ```
/// use wheelrail_core::stability::BranchEnd;
/// assert_eq!(BranchEnd::Bound { value: 0.85 }.to_string(), "at the end of the range, 0.85");
/// ```
impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BranchEnd::Bound { value } => write!(f, "at the end of the range, {value}"),
            BranchEnd::MaxPoints => write!(f, "at the most points allowed"),
            BranchEnd::StepTooSmall { param, error } => write!(
                f,
                "the corrector failed at {param} even at the smallest step ({error})"
            ),
            BranchEnd::Stopped { param } => write!(f, "stopped by the caller at {param}"),
        }
    }
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch<const N: usize> {
    /// The parameter's name.
    pub param: String,
    /// Forcing periods per period of the orbits.
    pub periods: usize,
    /// The section's forcing phase.
    pub phase: f64,
    /// The parameter scale σ.
    pub param_scale: f64,
    /// The points, in arclength order.
    pub points: Vec<BranchPoint<N>>,
    /// The located bifurcation points, in arclength order.
    pub bifurcations: Vec<Bifurcation<N>>,
    /// Why the forward part ended.
    pub end: BranchEnd,
    /// Why the backward part ended, when there was one.
    pub start_end: Option<BranchEnd>,
}

mod serde_array {
    use serde::de::Error;
    use serde::ser::SerializeSeq;
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer, const N: usize>(v: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(N))?;
        for x in v {
            seq.serialize_element(x)?;
        }
        seq.end()
    }
    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<[f64; N], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        v.try_into().map_err(|v: Vec<f64>| {
            D::Error::custom(format!("expected {N} numbers, got {}", v.len()))
        })
    }
}

/// What the one-parameter equations compute at a point besides `F` and `DF`.
pub(crate) struct OrbitData<S: Forced<N>, const N: usize> {
    pub x: [f64; N],
    pub p: f64,
    pub image: MapImage<N, S::Mode>,
    pub floquet: Floquet,
    pub test: TestFunctions,
}

type Eval<S, const N: usize> = Evaluated<OrbitData<S, N>>;

/// A located point between two branch points: its arclength from the first, its kind, the
/// corrected point, the parameter bracket's width and, at a grazing, the multipliers' jump.
type Found<S, const N: usize> = (
    f64,
    BifurcationKind,
    Eval<S, N>,
    f64,
    Option<MultiplierJump>,
);

/// The equations `F(x, p/σ) = Pⁿ(x, p) − x` of a branch, and its range.
pub(crate) struct Tracer<'a, S: Forced<N>, const N: usize, const M: usize> {
    pub sys: &'a S,
    pub param: S::Param,
    pub phase: f64,
    pub periods: usize,
    pub sigma: f64,
    pub lo: f64,
    pub hi: f64,
    pub opts: ContinuationOptions,
    pub map: MapOptions,
}

impl<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize> Equations
    for Tracer<'_, S, N, M>
{
    type Point = OrbitData<S, N>;

    fn evaluate(&self, z: &[f64]) -> Result<Eval<S, N>, StabilityError> {
        let x: [f64; N] = std::array::from_fn(|i| z[i]);
        let p = z[N] * self.sigma;
        let width = self.hi - self.lo;
        if !(p >= self.lo - 0.5 * width && p <= self.hi + 0.5 * width) {
            return Err(ParamError::new(
                "continuation parameter",
                p,
                "the corrector left the range far behind",
            )
            .into());
        }
        self.evaluate_at(x, p)
    }

    fn converged(&self, e: &Eval<S, N>) -> bool {
        inf_norm(&e.residual) <= self.opts.newton.tol * (1.0 + inf_norm(&e.point.x))
    }
}

impl<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize> Tracer<'_, S, N, M> {
    fn scaled(&self, x: &[f64; N], p: f64) -> Vec<f64> {
        let mut u: Vec<f64> = x.to_vec();
        u.push(p / self.sigma);
        u
    }

    /// Evaluates the map, its derivatives, the multipliers and the test functions at (x, p).
    pub(crate) fn evaluate_at(&self, x: [f64; N], p: f64) -> Result<Eval<S, N>, StabilityError> {
        let sys = self.sys.with_param(self.param, p)?;
        let image = stroboscopic_map(
            &sys,
            x,
            self.phase,
            self.periods,
            Some(self.param),
            &self.map,
        )?;
        let dp = image.param_derivative.expect("asked for");
        let mut df = DMatrix::zeros(N, N + 1);
        for i in 0..N {
            for j in 0..N {
                df[(i, j)] = image.jacobian[i][j] - if i == j { 1.0 } else { 0.0 };
            }
            df[(i, N)] = self.sigma * dp[i];
        }
        let floquet = floquet_multipliers(&image.jacobian)?;
        let test = test_functions(&image, sys.impact_section().map(|s| s.0));
        Ok(Evaluated {
            z: self.scaled(&x, p),
            residual: (0..N).map(|i| image.coords[i] - x[i]).collect(),
            jacobian: df,
            point: OrbitData {
                x,
                p,
                image,
                floquet,
                test,
            },
        })
    }

    fn point(&self, e: &Eval<S, N>, tangent: &[f64], sign: f64, arclength: f64) -> BranchPoint<N> {
        BranchPoint {
            param: e.point.p,
            state: e.point.x,
            floquet: e.point.floquet.clone(),
            impacts: e.point.image.impacts,
            impact_states: impact_states(self.sys, &e.point.image),
            test: e.point.test,
            tangent: tangent.iter().map(|x| sign * x).collect(),
            arclength: sign * arclength,
        }
    }

    /// The point where the branch leaves the range through `bound`: Newton at fixed p.
    fn at_bound(&self, from: &Eval<S, N>, to: &Eval<S, N>, bound: f64) -> Option<Eval<S, N>> {
        let (a, b) = (&from.point, &to.point);
        let w = (bound - a.p) / (b.p - a.p);
        let guess: [f64; N] = std::array::from_fn(|i| a.x[i] + w * (b.x[i] - a.x[i]));
        let sys = self.sys.with_param(self.param, bound).ok()?;
        let orbit = find_orbit(
            &sys,
            guess,
            self.phase,
            self.periods,
            &self.opts.newton,
            &self.map,
        )
        .ok()?;
        self.evaluate_at(orbit.state, bound).ok()
    }

    /// Traces the branch from `start` along `v0`; `sign` = −1 for the backward part, whose
    /// points are stored with reversed tangents and negative arclengths.
    fn trace_branch(
        &self,
        start: Eval<S, N>,
        v0: Vec<f64>,
        sign: f64,
        points: &mut Vec<BranchPoint<N>>,
        bifurcations: &mut Vec<Bifurcation<N>>,
        watch: &dyn Fn(&BranchPoint<N>) -> bool,
    ) -> BranchEnd {
        points.push(self.point(&start, &v0, sign, 0.0));
        if let Some(first) = points.last()
            && !watch(first)
        {
            return BranchEnd::Stopped { param: first.param };
        }
        let mut s = 0.0;
        let steps = Steps {
            first: self.opts.step,
            min: self.opts.step_min,
            max: self.opts.step_max,
        };
        let last_p = std::cell::Cell::new(start.point.p);
        let result = trace(
            self,
            start,
            v0,
            steps,
            &self.opts.newton,
            self.opts.max_points.saturating_sub(1),
            |a, va, b, vb, h| {
                let (p, index) = (b.point.p, points.len() - 1);
                if p < self.lo || p > self.hi {
                    // Leaving the range: end exactly on its boundary.
                    let bound = if p < self.lo { self.lo } else { self.hi };
                    // A branch that starts on the boundary and leaves at once has nothing
                    // more to add there.
                    let on_bound = a.point.p == bound;
                    if let Some(e) = (!on_bound).then(|| self.at_bound(a, b, bound)).flatten() {
                        let ve = tangent(&e, va);
                        let he = h * (bound - a.point.p) / (p - a.point.p);
                        self.detect(a, va, &e, &ve, he, index, sign, bifurcations);
                        points.push(self.point(&e, &ve, sign, s + he));
                        // The watch sees this last point too (the branch ends here anyway).
                        if let Some(point) = points.last() {
                            watch(point);
                        }
                    }
                    return Next::Stop(BranchEnd::Bound { value: bound });
                }
                self.detect(a, va, b, vb, h, index, sign, bifurcations);
                s += h;
                points.push(self.point(b, vb, sign, s));
                last_p.set(p);
                match points.last() {
                    Some(point) if !watch(point) => Next::Stop(BranchEnd::Stopped { param: p }),
                    _ => Next::Continue,
                }
            },
        );
        match result {
            Ok(Some(end)) => end,
            Ok(None) => BranchEnd::MaxPoints,
            Err((_, err)) => {
                bifurcations.extend(grazing_end(points).map(|mut g| {
                    g.uncertainty = self.grazing_end_uncertainty(points, g.param, g.bracket);
                    g
                }));
                BranchEnd::StepTooSmall {
                    param: last_p.get(),
                    error: err.to_string(),
                }
            }
        }
    }

    /// Detects and locates the bifurcations between `a` (point `ia`) and `b`.
    #[allow(clippy::too_many_arguments)]
    fn detect(
        &self,
        a: &Eval<S, N>,
        va: &[f64],
        b: &Eval<S, N>,
        vb: &[f64],
        h: f64,
        ia: usize,
        sign: f64,
        out: &mut Vec<Bifurcation<N>>,
    ) {
        if !self.opts.detect {
            return;
        }
        let (ta, tb) = (&a.point.test, &b.point.test);
        // A change of the impact count first: a smooth test function's sign change across
        // its bracket is the multipliers' jump, not a bifurcation of its own (the rule of
        // `sign_change_cause`).
        let (before, after) = (a.point.image.impacts, b.point.image.impacts);
        let grazing = if before != after {
            self.locate_count(a, va, h, before)
        } else {
            None
        };
        let bracket = grazing.as_ref().map(|(e, _, _, lo)| (lo.0, e.point.test));
        let changes = |f: fn(&TestFunctions) -> f64| {
            sign_change_cause(f(ta), bracket.map(|(lo, hi)| (f(&lo), f(&hi))), f(tb))
                == SignChangeCause::Smooth
        };
        let mut found: Vec<Found<S, N>> = Vec::new();
        if changes(|t| t.fold)
            && let Some((e, width, s)) = self.locate(a, va, h, |e| e.point.test.fold)
        {
            // The tangent's parameter component changes sign at a fold.
            let kind = if va[N] * vb[N] < 0.0 {
                BifurcationKind::Fold
            } else {
                BifurcationKind::BranchPoint
            };
            found.push((s, kind, e, width, None));
        }
        if changes(|t| t.period_doubling)
            && let Some((e, width, s)) = self.locate(a, va, h, |e| e.point.test.period_doubling)
        {
            found.push((s, BifurcationKind::PeriodDoubling, e, width, None));
        }
        // A sign change without a change of the complex multipliers outside the unit
        // circle is a neutral saddle (a real pair with μ1 μ2 = 1), not a bifurcation; so is
        // a root where the pair with product 1 is real (`neimark_sacker_argument`), as when a
        // complex pair outside meets the real axis while a real pair passes μ1 μ2 = 1.
        if changes(|t| t.neimark_sacker)
            && a.point.floquet.complex_outside != b.point.floquet.complex_outside
            && let Some((e, width, s)) = self.locate(a, va, h, |e| e.point.test.neimark_sacker)
            && let Some(argument) = neimark_sacker_argument(&e.point.floquet)
        {
            let kind = BifurcationKind::NeimarkSacker {
                argument,
                rotation_number: argument / std::f64::consts::TAU,
            };
            found.push((s, kind, e, width, None));
        }
        // A smooth point located where the orbit touches the surface is the grazing's.
        found.retain(|(_, _, e, _, _)| !touches_surface(e.point.test.grazing));
        if let Some((e, width, s, (_, floquet_before))) = grazing {
            let kind = BifurcationKind::Grazing {
                impacts_before: before,
                impacts_after: Some(after),
            };
            let jump = MultiplierJump {
                before: floquet_before,
                after: e.point.floquet.clone(),
            };
            found.push((s, kind, e, width, Some(jump)));
        }
        found.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (_, kind, e, bracket, jump) in found {
            let t = tangent(&e, va);
            let uncertainty = self.uncertainty(a, va, h, &kind, e.point.p, bracket);
            out.push(Bifurcation {
                kind,
                param: e.point.p,
                uncertainty,
                bracket,
                state: e.point.x,
                floquet: e.point.floquet.clone(),
                between: (ia, ia + 1),
                tangent: t.iter().map(|x| sign * x).collect(),
                jump,
            });
        }
    }

    /// The corrected point at arclength `s` from `a` along `va`.
    fn at_arclength(&self, a: &Eval<S, N>, va: &[f64], s: f64) -> Option<Eval<S, N>> {
        let z_pred: Vec<f64> = a.z.iter().zip(va).map(|(x, v)| x + s * v).collect();
        correct(self, &z_pred, va, &self.opts.newton)
            .ok()
            .map(|(e, _)| e)
    }

    /// The Illinois method on a test function along the arclength in (0, h). Returns the
    /// located point, the width of the final parameter bracket and the arclength.
    pub(super) fn locate(
        &self,
        a: &Eval<S, N>,
        va: &[f64],
        h: f64,
        test: impl Fn(&Eval<S, N>) -> f64,
    ) -> Option<(Eval<S, N>, f64, f64)> {
        let b = self.at_arclength(a, va, h)?;
        let (mut lo, mut hi) = (0.0, h);
        let (mut f_lo, mut f_hi) = (test(a), test(&b));
        let (mut p_lo, mut p_hi) = (a.point.p, b.point.p);
        let mut best = b;
        // +1 when the last update moved `lo`, −1 when it moved `hi`.
        let mut side = 0i8;
        for _ in 0..100 {
            // The arclength bracket bounds the parameter's: |dp/ds| <= σ.
            if hi - lo <= self.opts.locate_tol {
                break;
            }
            let mut s = hi - f_hi * (hi - lo) / (f_hi - f_lo);
            if !(s > lo && s < hi) {
                s = 0.5 * (lo + hi);
            }
            let e = self.at_arclength(a, va, s)?;
            let f = test(&e);
            if f.signum() == f_lo.signum() {
                (lo, f_lo, p_lo) = (s, f, e.point.p);
                if side == 1 {
                    f_hi *= 0.5;
                }
                side = 1;
            } else {
                (hi, f_hi, p_hi) = (s, f, e.point.p);
                if side == -1 {
                    f_lo *= 0.5;
                }
                side = -1;
            }
            best = e;
        }
        Some((best, (p_hi - p_lo).abs(), lo))
    }

    /// Bisection along the arclength in (0, h) for the change of the impact count. Returns
    /// the first located point with another count, the width of the parameter bracket, the
    /// arclength, and the test functions and multipliers at the bracket's other end (the
    /// last point with the count `before`).
    #[allow(clippy::type_complexity)]
    pub(super) fn locate_count(
        &self,
        a: &Eval<S, N>,
        va: &[f64],
        h: f64,
        before: usize,
    ) -> Option<(Eval<S, N>, f64, f64, (TestFunctions, Floquet))> {
        let (mut lo, mut hi) = (0.0, h);
        let mut p_lo = a.point.p;
        let mut lo_side = (a.point.test, a.point.floquet.clone());
        let mut changed: Option<Eval<S, N>> = None;
        for _ in 0..100 {
            if hi - lo <= self.opts.locate_tol {
                break;
            }
            let s = 0.5 * (lo + hi);
            let e = self.at_arclength(a, va, s)?;
            if e.point.image.impacts == before {
                lo = s;
                p_lo = e.point.p;
                lo_side = (e.point.test, e.point.floquet.clone());
            } else {
                hi = s;
                changed = Some(e);
            }
        }
        let e = match changed {
            Some(e) => e,
            None => self.at_arclength(a, va, hi)?,
        };
        let width = (e.point.p - p_lo).abs();
        Some((e, width, lo, lo_side))
    }
}

/// A grazing at which a branch ended: the extremum of the impact surface function nearest
/// to zero reached [`GRAZING_TOUCH`] at the last point and the corrector could not go on.
/// The touch distance is smooth on the side of the branch, so its linear extrapolation from
/// the last two points locates the grazing (to second order in their spacing, which the
/// step control has shrunk to the smallest step).
fn grazing_end<const N: usize>(points: &[BranchPoint<N>]) -> Option<Bifurcation<N>> {
    let [.., a, b] = points else { return None };
    let (ga, gb) = (a.test.grazing?, b.test.grazing?);
    if gb.abs() > GRAZING_TOUCH || ga.signum() != gb.signum() || gb.abs() >= ga.abs() {
        return None;
    }
    let w = gb / (ga - gb);
    let param = extrapolate_grazing(a.param, ga, b.param, gb);
    let bracket = (param - b.param).abs();
    Some(Bifurcation {
        kind: BifurcationKind::Grazing {
            impacts_before: b.impacts,
            impacts_after: None,
        },
        param,
        uncertainty: Some(bracket),
        bracket,
        state: std::array::from_fn(|i| b.state[i] + w * (b.state[i] - a.state[i])),
        floquet: b.floquet.clone(),
        between: (points.len() - 2, points.len() - 1),
        tangent: b.tangent.clone(),
        jump: None,
    })
}

/// The zero of the touch distance `g`, linear through `(pa, ga)` and `(pb, gb)`.
pub(super) fn extrapolate_grazing(pa: f64, ga: f64, pb: f64, gb: f64) -> f64 {
    pb + gb / (ga - gb) * (pb - pa)
}

/// The states at the impacts of a map image.
fn impact_states<S: Forced<N>, const N: usize>(
    sys: &S,
    image: &MapImage<N, S::Mode>,
) -> Vec<Vec<f64>> {
    let Some((k, d)) = sys.impact_section() else {
        return Vec::new();
    };
    image
        .crossings
        .iter()
        .filter(|c| c.surface == k && c.direction == d)
        .map(|c| c.state_before.to_vec())
        .collect()
}

/// The test functions of a map image.
fn test_functions<const N: usize, Mode>(
    image: &MapImage<N, Mode>,
    impact_surface: Option<usize>,
) -> TestFunctions {
    let a = dmatrix(&image.jacobian);
    let grazing = image
        .extrema
        .iter()
        .filter(|e| Some(e.surface) == impact_surface)
        .map(|e| e.value)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()));
    TestFunctions {
        fold: det_shifted(&a, 1.0),
        period_doubling: det_shifted(&a, -1.0),
        neimark_sacker: det_shifted(&bialternate_square(&a), 1.0),
        grazing,
    }
}

/// The argument of the complex pair nearest to the unit circle (NaN without a pair).
pub(crate) fn critical_argument(f: &Floquet) -> f64 {
    f.multipliers
        .iter()
        .filter_map(|m| match m.kind {
            MultiplierKind::ComplexPair { argument } => Some((m.modulus, argument)),
            _ => None,
        })
        .min_by(|x, y| (x.0 - 1.0).abs().total_cmp(&(y.0 - 1.0).abs()))
        .map_or(f64::NAN, |(_, arg)| arg)
}

impl<const N: usize> Branch<N> {
    /// The numbers of point `i` as `wheelrail continue` writes them in branch.csv (after the
    /// branch name): the parameter, the N state components, the period, the impacts, stable
    /// (1 or 0), the number of unstable multipliers, each multiplier as (re, im, |μ|), the
    /// fold, period-doubling, Neimark-Sacker and grazing test functions (NaN without a
    /// grazing test) and the arclength.
    pub fn row(&self, i: usize) -> Vec<f64> {
        let p = &self.points[i];
        let mut row = vec![p.param];
        row.extend(p.state);
        row.extend([
            self.periods as f64,
            p.impacts as f64,
            f64::from(u8::from(p.stable())),
            p.floquet.unstable as f64,
        ]);
        for m in &p.floquet.multipliers {
            row.extend([m.re, m.im, m.modulus]);
        }
        row.extend([
            p.test.fold,
            p.test.period_doubling,
            p.test.neimark_sacker,
            p.test.grazing.unwrap_or(f64::NAN),
            p.arclength,
        ]);
        row
    }

    fn empty(param: String, periods: usize, phase: f64, param_scale: f64) -> Self {
        Branch {
            param,
            periods,
            phase,
            param_scale,
            points: Vec::new(),
            bifurcations: Vec::new(),
            end: BranchEnd::MaxPoints,
            start_end: None,
        }
    }
}

/// Checks a branch specification and builds its tracer.
fn tracer<'a, S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &'a S,
    spec: &BranchSpec<S::Param>,
    opts: &ContinuationOptions,
    map: &MapOptions,
) -> Result<Tracer<'a, S, N, M>, StabilityError> {
    opts.validate()?;
    check_finite("from", spec.from)?;
    check_finite("to", spec.to)?;
    check_finite("phase", spec.phase)?;
    if spec.periods == 0 {
        return Err(ParamError::new("periods", 0.0, "must be >= 1").into());
    }
    if spec.from == spec.to {
        return Err(ParamError::new("to", spec.to, "must differ from `from`").into());
    }
    let (lo, hi) = (spec.from.min(spec.to), spec.from.max(spec.to));
    let mut map = *map;
    map.extrema = sys.impact_section().is_some();
    Ok(Tracer {
        sys,
        param: spec.param,
        phase: spec.phase,
        periods: spec.periods,
        sigma: opts.param_scale.unwrap_or(hi - lo),
        lo,
        hi,
        opts: *opts,
        map,
    })
}

/// Continues the period-`spec.periods` orbit through `start` in `spec.param`, within the
/// range `[spec.from, spec.to]`, and locates its bifurcations. The start need only be near
/// the orbit at the system's current parameter value, which must lie in the range: Newton's
/// method corrects it first.
///
/// ```
/// use wheelrail_core::reference::{BouncingBall, BouncingBallParam};
/// use wheelrail_core::stability::{BifurcationKind, BranchSpec, ContinuationOptions, continue_orbit, MapOptions};
/// // The bouncing ball's period-1 orbit loses stability by period doubling at
/// // Γ_PD = 1.526824 for e = 0.5 (Holmes 1982).
/// let ball = BouncingBall { gamma: 1.2, restitution: 0.5 };
/// let phi = ball.period1_phase().unwrap();
/// let pi = std::f64::consts::PI;
/// let start = [ball.table(phi) + pi - 0.5, pi - 1.0];
/// let spec = BranchSpec { param: BouncingBallParam::Gamma, from: 1.2, to: 1.7, phase: phi + 1.0, periods: 1 };
/// let branch = continue_orbit(&ball, start, &spec, &ContinuationOptions::default(), &MapOptions::default()).unwrap();
/// let pd = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::PeriodDoubling).unwrap();
/// assert!((pd.param - BouncingBall::gamma_period_doubling(0.5)).abs() < 1e-6);
/// ```
pub fn continue_orbit<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    start: [f64; N],
    spec: &BranchSpec<S::Param>,
    opts: &ContinuationOptions,
    map: &MapOptions,
) -> Result<Branch<N>, StabilityError> {
    continue_orbit_watched(sys, start, spec, opts, map, &|_| true)
}

/// [`continue_orbit`] with a watch: `watch` sees every point as it is added (for progress)
/// and stops the continuation by returning `false`, which ends the branch being traced with
/// [`BranchEnd::Stopped`] (under [`Direction::Both`], at most one more point starts the
/// other way before the watch stops that too). Otherwise the result is the same, bit for bit.
///
/// ```
/// use wheelrail_core::reference::{BouncingBall, BouncingBallParam};
/// use wheelrail_core::stability::*;
/// let ball = BouncingBall { gamma: 1.2, restitution: 0.5 };
/// let phi = ball.period1_phase().unwrap();
/// let pi = std::f64::consts::PI;
/// let spec = BranchSpec { param: BouncingBallParam::Gamma, from: 1.2, to: 1.7, phase: phi + 1.0, periods: 1 };
/// let (opts, map) = (ContinuationOptions::default(), MapOptions::default());
/// let seen = std::cell::Cell::new(0);
/// let branch = continue_orbit_watched(&ball, [ball.table(phi) + pi - 0.5, pi - 1.0], &spec, &opts, &map,
///     &|_| { seen.set(seen.get() + 1); seen.get() < 3 }).unwrap();
/// assert_eq!(branch.points.len(), 3);
/// assert!(matches!(branch.end, BranchEnd::Stopped { .. }));
/// ```
pub fn continue_orbit_watched<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    start: [f64; N],
    spec: &BranchSpec<S::Param>,
    opts: &ContinuationOptions,
    map: &MapOptions,
    watch: &dyn Fn(&BranchPoint<N>) -> bool,
) -> Result<Branch<N>, StabilityError> {
    let tracer: Tracer<'_, S, N, M> = tracer(sys, spec, opts, map)?;
    let p0 = sys.param(spec.param);
    if !(tracer.lo..=tracer.hi).contains(&p0) {
        return Err(ParamError::new(
            spec.param.to_string(),
            p0,
            format!(
                "the start must lie in the continuation range [{}, {}]",
                tracer.lo, tracer.hi
            ),
        )
        .into());
    }
    let orbit = find_orbit(
        sys,
        start,
        spec.phase,
        spec.periods,
        &opts.newton,
        &tracer.map,
    )?;
    let first = tracer.evaluate_at(orbit.state, p0)?;
    let mut toward = vec![0.0; N + 1];
    toward[N] = (spec.to - spec.from).signum();
    let v = tangent(&first, &toward);
    let reversed: Vec<f64> = v.iter().map(|x| -x).collect();
    let mut branch = Branch::empty(
        spec.param.to_string(),
        spec.periods,
        spec.phase,
        tracer.sigma,
    );
    let run =
        |v0: Vec<f64>,
         sign: f64|
         -> Result<(Vec<BranchPoint<N>>, Vec<Bifurcation<N>>, BranchEnd), StabilityError> {
            let start = tracer.evaluate_at(orbit.state, p0)?;
            let (mut points, mut bifurcations) = (Vec::new(), Vec::new());
            let end = tracer.trace_branch(start, v0, sign, &mut points, &mut bifurcations, watch);
            Ok((points, bifurcations, end))
        };
    match opts.direction {
        Direction::Forward => {
            (branch.points, branch.bifurcations, branch.end) = run(v, 1.0)?;
        }
        Direction::Backward => {
            (branch.points, branch.bifurcations, branch.end) = run(reversed, -1.0)?;
        }
        Direction::Both => {
            let (mut back, back_bifs, back_end) = run(reversed, -1.0)?;
            let (forward, forward_bifs, end) = run(v, 1.0)?;
            // The backward points come first, reversed; the start point is shared.
            let offset = back.len() - 1;
            back.reverse();
            back.pop();
            let mut bifurcations: Vec<Bifurcation<N>> = back_bifs
                .into_iter()
                .rev()
                .map(|mut b| {
                    b.between = (offset - b.between.1, offset - b.between.0);
                    b
                })
                .collect();
            bifurcations.extend(forward_bifs.into_iter().map(|mut b| {
                b.between = (b.between.0 + offset, b.between.1 + offset);
                b
            }));
            back.extend(forward);
            branch.points = back;
            branch.bifurcations = bifurcations;
            branch.end = end;
            branch.start_end = Some(back_end);
        }
    }
    Ok(branch)
}

/// Switches at a period doubling onto the branch of orbits of twice the period and
/// continues it, within the same range. The predictor leaves the period-doubling point
/// along `(w, 0)`, `w` the eigenvector of the multiplier −1, which is a null direction of
/// `P²ⁿ − I` there; the corrector keeps that component, so it converges onto the doubled
/// branch (a pitchfork of `P²ⁿ`) rather than back onto the original one.
///
/// ```
/// use wheelrail_core::reference::{BouncingBall, BouncingBallParam};
/// use wheelrail_core::stability::*;
/// let ball = BouncingBall { gamma: 1.2, restitution: 0.5 };
/// let phi = ball.period1_phase().unwrap();
/// let pi = std::f64::consts::PI;
/// let spec = BranchSpec { param: BouncingBallParam::Gamma, from: 1.2, to: 1.7, phase: phi + 1.0, periods: 1 };
/// let (opts, map) = (ContinuationOptions::default(), MapOptions::default());
/// let branch = continue_orbit(&ball, [ball.table(phi) + pi - 0.5, pi - 1.0], &spec, &opts, &map).unwrap();
/// let pd = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::PeriodDoubling).unwrap();
/// let doubled = switch_at_period_doubling(&ball, pd, &spec, &opts, &map).unwrap();
/// assert_eq!(doubled.periods, 2);
/// // The doubled orbits exist beyond Γ_PD and are stable just after it (a supercritical flip).
/// assert!(doubled.points[1].param > pd.param && doubled.points[1].stable());
/// ```
pub fn switch_at_period_doubling<
    S: Forced<N> + TangentDim<N, M>,
    const N: usize,
    const M: usize,
>(
    sys: &S,
    period_doubling: &Bifurcation<N>,
    spec: &BranchSpec<S::Param>,
    opts: &ContinuationOptions,
    map: &MapOptions,
) -> Result<Branch<N>, StabilityError> {
    if period_doubling.kind != BifurcationKind::PeriodDoubling {
        return Err(ParamError::new(
            "bifurcation",
            period_doubling.param,
            format!(
                "must be a period doubling, not a {}",
                period_doubling.kind.name()
            ),
        )
        .into());
    }
    let doubled_spec = BranchSpec {
        periods: 2 * spec.periods,
        ..*spec
    };
    let tracer: Tracer<'_, S, N, M> = tracer(sys, &doubled_spec, opts, map)?;
    let (x, p) = (period_doubling.state, period_doubling.param);
    let at = sys.with_param(spec.param, p)?;
    let single = stroboscopic_map(&at, x, spec.phase, spec.periods, None, &tracer.map)?;
    let mut shifted = dmatrix(&single.jacobian);
    for i in 0..N {
        shifted[(i, i)] += 1.0;
    }
    let w = null_vector(&shifted);
    let mut direction: Vec<f64> = w.clone();
    direction.push(0.0);
    let mut z_pred = tracer.scaled(&x, p);
    for (zi, d) in z_pred.iter_mut().zip(&direction) {
        *zi += opts.step * d;
    }
    let (first, _) = correct(&tracer, &z_pred, &direction, &opts.newton)?;
    // The corrected point must be a genuine orbit of twice the period, not the original.
    let here = sys.with_param(spec.param, first.point.p)?;
    let once = stroboscopic_map(
        &here,
        first.point.x,
        spec.phase,
        spec.periods,
        None,
        &tracer.map,
    )?;
    let split = (0..N)
        .map(|i| (once.coords[i] - first.point.x[i]).abs())
        .fold(0.0, f64::max);
    if split <= 100.0 * opts.newton.tol * (1.0 + inf_norm(&first.point.x)) {
        return Err(StabilityError::NotConverged {
            iterations: 0,
            residual: split,
            tolerance: opts.newton.tol,
            hint: "the corrector fell back onto the original branch; try a larger step",
        });
    }
    let v = tangent(&first, &direction);
    let mut branch = Branch::empty(
        spec.param.to_string(),
        doubled_spec.periods,
        spec.phase,
        tracer.sigma,
    );
    branch.end = tracer.trace_branch(
        first,
        v,
        1.0,
        &mut branch.points,
        &mut branch.bifurcations,
        &|_| true,
    );
    Ok(branch)
}
