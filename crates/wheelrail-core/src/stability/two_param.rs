//! Two-parameter continuation of a fold, period-doubling or Neimark-Sacker point: the curve
//! in the plane of two parameters along which the bifurcation persists.
//!
//! The unknowns are `z = (x, p1/σ1, p2/σ2)`; the equations are `Pⁿ(x) − x = 0` and the
//! bifurcation's test function `ψ(x, p1, p2) = 0` (the same as in the one-parameter
//! detection: `det(DPⁿ − I)`, `det(DPⁿ + I)`, or `det(DPⁿ ⊙ DPⁿ − I)`), a curve in
//! `R^(N+2)` traced by the shared pseudo-arclength driver. The rows of `Pⁿ(x) − x` have the
//! exact derivatives of the tangent dynamics; the row of `ψ`, which needs second
//! derivatives of the map, is a central difference (Govaerts 2000, §10.2, calls this the
//! simplest of the minimally augmented systems).

use super::StabilityError;
use super::arclength::{Equations, Evaluated, Next, Steps, correct, inf_norm, tangent, trace};
use super::continuation::{
    Bifurcation, BifurcationKind, BranchEnd, ContinuationOptions, critical_argument,
};
use super::floquet::{Floquet, floquet_multipliers};
use super::linalg::{bialternate_square, det_shifted, dmatrix};
use super::map::{MapOptions, stroboscopic_map};
use super::relocate::{stated, tightened_map};
use crate::error::{ParamError, check_finite};
use crate::system::Forced;
use crate::tangent::TangentDim;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Which bifurcation a curve continues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurveKind {
    /// A real multiplier at +1.
    Fold,
    /// A real multiplier at −1.
    PeriodDoubling,
    /// A complex pair on the unit circle.
    NeimarkSacker,
}

impl CurveKind {
    /// The curve of a located bifurcation, if it has one.
    pub fn of(kind: &BifurcationKind) -> Option<CurveKind> {
        match kind {
            BifurcationKind::Fold | BifurcationKind::BranchPoint => Some(CurveKind::Fold),
            BifurcationKind::PeriodDoubling => Some(CurveKind::PeriodDoubling),
            BifurcationKind::NeimarkSacker { .. } => Some(CurveKind::NeimarkSacker),
            BifurcationKind::Grazing { .. } => None,
        }
    }

    /// `fold`, `period-doubling` or `neimark-sacker`.
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Fold => "fold",
            CurveKind::PeriodDoubling => "period-doubling",
            CurveKind::NeimarkSacker => "neimark-sacker",
        }
    }

    fn test(self, monodromy: &DMatrix<f64>) -> f64 {
        match self {
            CurveKind::Fold => det_shifted(monodromy, 1.0),
            CurveKind::PeriodDoubling => det_shifted(monodromy, -1.0),
            CurveKind::NeimarkSacker => det_shifted(&bialternate_square(monodromy), 1.0),
        }
    }
}

/// The second parameter and the box in which the curve is followed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveSpec<P> {
    /// The first parameter (the one the bifurcation was located in).
    pub first: P,
    /// Its range, either order.
    pub first_range: (f64, f64),
    /// The second parameter; the system's current value is the start.
    pub second: P,
    /// Its range, either order; the curve starts toward its second end.
    pub second_range: (f64, f64),
    /// The stroboscopic section's phase.
    pub phase: f64,
    /// Forcing periods per period of the orbit.
    pub periods: usize,
}

/// A point of a bifurcation curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// The first parameter.
    pub first: f64,
    /// The second parameter.
    pub second: f64,
    /// The state on the section.
    pub state: Vec<f64>,
    /// The multipliers.
    pub floquet: Floquet,
    /// Impacts per period of the orbit.
    pub impacts: usize,
    /// For a Neimark-Sacker curve, arg μ of the critical pair.
    pub argument: Option<f64>,
    /// The uncertainty of `first` at this `second`, from two map tolerances, by the rule of
    /// the one-parameter located points ([`Bifurcation::uncertainty`]): the point corrected
    /// again at the same second parameter with the map's tolerances tightened by
    /// [`TIGHTENING`](super::TIGHTENING), and `max(SAFETY · |first_tight − first|, the
    /// corrector's tolerance in the first parameter)` ([`SAFETY`](super::SAFETY)); `None`
    /// when the tight corrector does not converge.
    #[serde(default)]
    pub uncertainty: Option<f64>,
}

/// A continued bifurcation curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BifurcationCurve {
    /// Which bifurcation.
    pub kind: CurveKind,
    /// The first parameter's name.
    pub first: String,
    /// The second parameter's name.
    pub second: String,
    /// The points, in arclength order.
    pub points: Vec<CurvePoint>,
    /// Why the curve ended.
    pub end: BranchEnd,
}

struct CurveData<const N: usize> {
    x: [f64; N],
    first: f64,
    second: f64,
    floquet: Floquet,
    impacts: usize,
}

struct CurveTracer<'a, S: Forced<N>, const N: usize, const M: usize> {
    sys: &'a S,
    kind: CurveKind,
    spec: CurveSpec<S::Param>,
    sigma: (f64, f64),
    opts: ContinuationOptions,
    map: MapOptions,
}

/// Step of the central differences of ψ in the scaled unknowns.
const PSI_STEP: f64 = 1e-5;

impl<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize> CurveTracer<'_, S, N, M> {
    fn unscaled(&self, z: &[f64]) -> ([f64; N], f64, f64) {
        (
            std::array::from_fn(|i| z[i]),
            z[N] * self.sigma.0,
            z[N + 1] * self.sigma.1,
        )
    }

    fn system(&self, first: f64, second: f64) -> Result<S, StabilityError> {
        Ok(self
            .sys
            .with_param(self.spec.first, first)?
            .with_param(self.spec.second, second)?)
    }

    fn psi(&self, z: &[f64]) -> Result<f64, StabilityError> {
        let (x, a, b) = self.unscaled(z);
        let sys = self.system(a, b)?;
        let image = stroboscopic_map(&sys, x, self.spec.phase, self.spec.periods, None, &self.map)?;
        Ok(self.kind.test(&dmatrix(&image.jacobian)))
    }
}

impl<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize> Equations
    for CurveTracer<'_, S, N, M>
{
    type Point = CurveData<N>;

    fn evaluate(&self, z: &[f64]) -> Result<Evaluated<CurveData<N>>, StabilityError> {
        let (x, a, b) = self.unscaled(z);
        let sys = self.system(a, b)?;
        let (phase, n) = (self.spec.phase, self.spec.periods);
        let with_first = stroboscopic_map(&sys, x, phase, n, Some(self.spec.first), &self.map)?;
        let with_second = stroboscopic_map(&sys, x, phase, n, Some(self.spec.second), &self.map)?;
        let (d1, d2) = (
            with_first.param_derivative.expect("asked for"),
            with_second.param_derivative.expect("asked for"),
        );
        let mut jacobian = DMatrix::zeros(N + 1, N + 2);
        let mut residual = Vec::with_capacity(N + 1);
        for i in 0..N {
            for j in 0..N {
                jacobian[(i, j)] = with_first.jacobian[i][j] - if i == j { 1.0 } else { 0.0 };
            }
            jacobian[(i, N)] = self.sigma.0 * d1[i];
            jacobian[(i, N + 1)] = self.sigma.1 * d2[i];
            residual.push(with_first.coords[i] - x[i]);
        }
        let monodromy = dmatrix(&with_first.jacobian);
        residual.push(self.kind.test(&monodromy));
        for j in 0..N + 2 {
            let (mut up, mut down) = (z.to_vec(), z.to_vec());
            up[j] += PSI_STEP;
            down[j] -= PSI_STEP;
            jacobian[(N, j)] = (self.psi(&up)? - self.psi(&down)?) / (2.0 * PSI_STEP);
        }
        Ok(Evaluated {
            z: z.to_vec(),
            residual,
            jacobian,
            point: CurveData {
                x,
                first: a,
                second: b,
                floquet: floquet_multipliers(&with_first.jacobian)?,
                impacts: with_first.impacts,
            },
        })
    }

    fn converged(&self, e: &Evaluated<CurveData<N>>) -> bool {
        let tol = self.opts.newton.tol;
        inf_norm(&e.residual[..N]) <= tol * (1.0 + inf_norm(&e.point.x))
            && e.residual[N].abs() <= 100.0 * tol
    }
}

/// Continues a located fold, period-doubling or Neimark-Sacker point of a branch in two
/// parameters. `sys` carries the second parameter's start value; the first starts at the
/// located point's value.
pub fn continue_bifurcation<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    bifurcation: &Bifurcation<N>,
    spec: &CurveSpec<S::Param>,
    opts: &ContinuationOptions,
    map: &MapOptions,
) -> Result<BifurcationCurve, StabilityError> {
    opts.validate()?;
    let kind = CurveKind::of(&bifurcation.kind).ok_or_else(|| {
        ParamError::new(
            "bifurcation",
            bifurcation.param,
            "a grazing point has no two-parameter curve here; continue a fold, period doubling or Neimark-Sacker point",
        )
    })?;
    for v in [
        spec.first_range.0,
        spec.first_range.1,
        spec.second_range.0,
        spec.second_range.1,
    ] {
        check_finite("curve range", v)?;
    }
    let (lo1, hi1) = (
        spec.first_range.0.min(spec.first_range.1),
        spec.first_range.0.max(spec.first_range.1),
    );
    let (lo2, hi2) = (
        spec.second_range.0.min(spec.second_range.1),
        spec.second_range.0.max(spec.second_range.1),
    );
    if lo1 == hi1 || lo2 == hi2 {
        return Err(ParamError::new("curve range", lo1, "both ranges must have a width").into());
    }
    let second0 = sys.param(spec.second);
    if !(lo1..=hi1).contains(&bifurcation.param) || !(lo2..=hi2).contains(&second0) {
        return Err(ParamError::new(
            spec.second.to_string(),
            second0,
            format!(
                "the start ({}, {second0}) must lie in the box [{lo1}, {hi1}] × [{lo2}, {hi2}]",
                bifurcation.param
            ),
        )
        .into());
    }
    let tracer: CurveTracer<'_, S, N, M> = CurveTracer {
        sys,
        kind,
        spec: *spec,
        sigma: opts.param_scale.map_or((hi1 - lo1, hi2 - lo2), |s| (s, s)),
        opts: *opts,
        map: *map,
    };
    let mut z0: Vec<f64> = bifurcation.state.to_vec();
    z0.push(bifurcation.param / tracer.sigma.0);
    z0.push(second0 / tracer.sigma.1);
    // Correct the start onto the curve at the given second parameter.
    let mut fix_second = vec![0.0; N + 2];
    fix_second[N + 1] = 1.0;
    let (start, _) = correct(&tracer, &z0, &fix_second, &opts.newton)?;
    let toward = (spec.second_range.1 - spec.second_range.0).signum();
    let mut along = vec![0.0; N + 2];
    along[N + 1] = toward;
    let v0 = tangent(&start, &along);
    // The same equations at the tightened map, for each point's uncertainty.
    let tight: CurveTracer<'_, S, N, M> = CurveTracer {
        map: tightened_map(map),
        ..tracer
    };
    let floor = opts.newton.tol * tracer.sigma.0;
    let uncertainty = |e: &Evaluated<CurveData<N>>| {
        let (again, _) = correct(&tight, &e.z, &fix_second, &opts.newton).ok()?;
        stated(again.point.first - e.point.first, floor)
    };
    let to_point = |e: &Evaluated<CurveData<N>>| CurvePoint {
        first: e.point.first,
        second: e.point.second,
        state: e.point.x.to_vec(),
        floquet: e.point.floquet.clone(),
        impacts: e.point.impacts,
        argument: (kind == CurveKind::NeimarkSacker).then(|| critical_argument(&e.point.floquet)),
        uncertainty: uncertainty(e),
    };
    let mut points = vec![to_point(&start)];
    let steps = Steps {
        first: opts.step,
        min: opts.step_min,
        max: opts.step_max,
    };
    let result = trace(
        &tracer,
        start,
        v0,
        steps,
        &opts.newton,
        opts.max_points.saturating_sub(1),
        |_, _, b, _, _| {
            let (a, c) = (b.point.first, b.point.second);
            if a < lo1 || a > hi1 {
                return Next::Stop(BranchEnd::Bound { value: a });
            }
            if c < lo2 || c > hi2 {
                return Next::Stop(BranchEnd::Bound { value: c });
            }
            points.push(to_point(b));
            Next::Continue
        },
    );
    let end = match result {
        Ok(Some(end)) => end,
        Ok(None) => BranchEnd::MaxPoints,
        Err((_, err)) => BranchEnd::StepTooSmall {
            param: points.last().map_or(f64::NAN, |p| p.second),
            error: err.to_string(),
        },
    };
    Ok(BifurcationCurve {
        kind,
        first: spec.first.to_string(),
        second: spec.second.to_string(),
        points,
        end,
    })
}
