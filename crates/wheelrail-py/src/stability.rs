//! Stability from Python: periodic orbits by shooting, the map primitives (P, DP, ∂P/∂p),
//! continuation with its located bifurcations, branch switching and two-parameter curves,
//! as `wheelrail orbit` and `wheelrail continue` compute them. Every computation runs with
//! the GIL released.

use crate::convert::{
    flat_array, integration_error, no_panic, param_error, rows_array, unknown_name, vec_array,
};
use crate::model::{contact_from, params_from};
use crate::run::{method_from, spec_from};
use numpy::PyArray2;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::time::Instant;
use wheelrail::model::{ContactMode, WheelRail};
use wheelrail::run::RunSpec;
use wheelrail::stability::{
    Bifurcation, BifurcationCurve, BifurcationKind, Branch, BranchEnd, BranchSpec,
    ContinuationOptions, ContinueSpec, CurveSpec, Direction, Floquet, ImpactPoint, ImpactSection,
    MapImage, MapOptions, MultiplierKind, NewtonOptions, PeriodicOrbit, StabilityError,
    continue_bifurcation, continue_from_orbit, eliminated_component, find_orbit, impact_map,
    orbit_from_run, stability_map_options, stroboscopic_map, switch_at_period_doubling,
};
use wheelrail::system::{CrossingDirection, Forced};
use wheelrail::tangent::TangentDim;
use wheelrail::{Param, Tolerances};

pyo3::create_exception!(
    wheelrail,
    StabilityFailed,
    pyo3::exceptions::PyRuntimeError,
    "A stability computation found no answer: Newton's method did not converge, the \
     section was not reached, or a linear system was singular. The message says which, \
     with the residual and what to try."
);

/// A stability error as the Python exception a user expects: a bad value is a `ValueError`,
/// a failed integration `IntegrationFailed`, and a computation without an answer
/// `StabilityFailed`.
pub fn stability_error(e: StabilityError) -> PyErr {
    match e {
        StabilityError::Invalid(p) => param_error(p),
        StabilityError::Integration(e) => integration_error(e),
        StabilityError::NotOnSection { .. } => PyValueError::new_err(e.to_string()),
        other => StabilityFailed::new_err(other.to_string()),
    }
}

/// As [`stability_error`], with what was being done in front of a `StabilityFailed`
/// message.
pub(crate) fn stability_error_in(what: &str, e: StabilityError) -> PyErr {
    match e {
        StabilityError::Invalid(_)
        | StabilityError::Integration(_)
        | StabilityError::NotOnSection { .. } => stability_error(e),
        other => StabilityFailed::new_err(format!("{what}: {other}")),
    }
}

/// The library's defaults of the stability computations: the map options
/// (`stability_map_options`), Newton's method and the continuation.
#[pyfunction]
pub fn stability_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let map = stability_map_options();
    let newton = NewtonOptions::default();
    let cont = ContinuationOptions::default();
    let d = PyDict::new(py);
    d.set_item("map_method", map.solver.method.name())?;
    d.set_item("map_rtol", map.solver.tol.rtol)?;
    d.set_item("map_atol", map.solver.tol.atol)?;
    d.set_item("newton_tol", newton.tol)?;
    d.set_item("newton_max_iterations", newton.max_iterations)?;
    d.set_item("step", cont.step)?;
    d.set_item("step_min", cont.step_min)?;
    d.set_item("step_max", cont.step_max)?;
    d.set_item("max_points", cont.max_points)?;
    d.set_item("corrector_iterations", cont.newton.max_iterations)?;
    d.set_item("locate_tol", cont.locate_tol)?;
    Ok(d)
}

/// Map and Newton options from `{map_method, map_rtol, map_atol, newton_tol}`.
pub(crate) fn stability_from(d: &Bound<'_, PyDict>) -> PyResult<(MapOptions, NewtonOptions)> {
    use crate::convert::item;
    let mut map = stability_map_options();
    map.solver.method = method_from(&item::<String>(d, "map_method")?)?;
    map.solver.tol = Tolerances::new(item(d, "map_rtol")?, item(d, "map_atol")?)
        .map_err(|e| rename(e, "map_"))?;
    map.solver.validate().map_err(param_error)?;
    let newton = NewtonOptions {
        tol: item(d, "newton_tol")?,
        ..NewtonOptions::default()
    };
    newton.validate().map_err(param_error)?;
    Ok((map, newton))
}

/// A tolerance error of the map named as the Python keyword (`map_rtol`, `map_atol`).
fn rename(mut e: wheelrail::ParamError, prefix: &str) -> PyErr {
    e.name = format!("{prefix}{}", e.name);
    param_error(e)
}

fn periods_from(name: &str, n: Option<i64>) -> PyResult<Option<usize>> {
    match n {
        None => Ok(None),
        Some(n) if n >= 1 => Ok(Some(n as usize)),
        Some(n) => Err(PyValueError::new_err(format!(
            "invalid value {n} for `{name}`: must be >= 1"
        ))),
    }
}

/// The orbit `wheelrail orbit` starts from: shooting from `start_state` on the
/// stroboscopic section at phase τ (period `period`, default 1), or from the end of the run
/// of `spec` (period `period`, default the n its periodicity test finds). Returns the
/// start run's q when there was one.
fn start_orbit(
    spec: &RunSpec,
    start_state: Option<[f64; 4]>,
    period: Option<usize>,
    newton: &NewtonOptions,
    map: &MapOptions,
) -> Result<(PeriodicOrbit<4, ContactMode>, Option<String>), StabilityError> {
    match start_state {
        Some(state) => {
            let sys = WheelRail::new(spec.params, spec.contact)?;
            let orbit = find_orbit(
                &sys,
                state,
                spec.params.tau,
                period.unwrap_or(1),
                newton,
                map,
            )?;
            Ok((orbit, None))
        }
        None => {
            let (orbit, run) = orbit_from_run(spec, period, newton, map)?;
            Ok((orbit, Some(run.periodicity.q())))
        }
    }
}

fn kind_name(k: &MultiplierKind) -> &'static str {
    match k {
        MultiplierKind::RealPositive => "real-positive",
        MultiplierKind::RealNegative => "real-negative",
        MultiplierKind::ComplexPair { .. } => "complex-pair",
    }
}

/// The multipliers as arrays (largest modulus first) and their counts.
pub fn floquet_dict<'py>(py: Python<'py>, f: &Floquet) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let m = &f.multipliers;
    d.set_item("re", vec_array(py, m.iter().map(|m| m.re).collect()))?;
    d.set_item("im", vec_array(py, m.iter().map(|m| m.im).collect()))?;
    d.set_item(
        "modulus",
        vec_array(py, m.iter().map(|m| m.modulus).collect()),
    )?;
    d.set_item(
        "argument",
        vec_array(
            py,
            m.iter()
                .map(|m| match m.kind {
                    MultiplierKind::ComplexPair { argument } => argument,
                    _ => f64::NAN,
                })
                .collect(),
        ),
    )?;
    d.set_item(
        "kind",
        m.iter().map(|m| kind_name(&m.kind)).collect::<Vec<_>>(),
    )?;
    d.set_item("stable", f.is_stable())?;
    d.set_item("unstable", f.unstable)?;
    d.set_item("real_above_one", f.real_above_one)?;
    d.set_item("real_below_minus_one", f.real_below_minus_one)?;
    d.set_item("complex_outside", f.complex_outside)?;
    d.set_item("determinant", f.determinant)?;
    Ok(d)
}

fn matrix<'py, const N: usize>(py: Python<'py>, m: &[[f64; N]; N]) -> Bound<'py, PyArray2<f64>> {
    rows_array(py, m.iter().copied())
}

/// An orbit as a dictionary (`wheelrail orbit`'s orbit.json); for the model and for user
/// systems of any size.
pub(crate) fn orbit_dict<'py, const N: usize, M>(
    py: Python<'py>,
    orbit: &PeriodicOrbit<N, M>,
    start_q: Option<String>,
    elapsed: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let image = &orbit.image;
    let d = PyDict::new(py);
    d.set_item("state", vec_array(py, orbit.state.to_vec()))?;
    d.set_item("phase", orbit.phase)?;
    d.set_item("periods", orbit.periods)?;
    d.set_item("impacts", image.impacts)?;
    d.set_item("q", orbit.q())?;
    d.set_item("residual", orbit.residual)?;
    d.set_item("iterations", orbit.iterations)?;
    d.set_item(
        "residual_history",
        vec_array(py, orbit.residual_history.clone()),
    )?;
    d.set_item("floquet", floquet_dict(py, &orbit.floquet)?)?;
    d.set_item("monodromy", matrix(py, &image.jacobian))?;
    let liouville = PyDict::new(py);
    liouville.set_item("trace_integral", image.trace_integral)?;
    liouville.set_item("log_det_saltation", image.log_det_saltation)?;
    // As `wheelrail orbit`: Liouville's formula with jumps gives det of the monodromy.
    liouville.set_item(
        "product",
        (image.trace_integral + image.log_det_saltation).exp(),
    )?;
    d.set_item("liouville", liouville)?;
    // As `wheelrail orbit`: the rising crossings of the rail, the state before the
    // crossing's action.
    let impacts: Vec<_> = image
        .crossings
        .iter()
        .filter(|c| c.direction == CrossingDirection::Rising)
        .collect();
    d.set_item(
        "impact_states",
        rows_array(py, impacts.iter().map(|c| c.state_before)),
    )?;
    d.set_item(
        "impact_times",
        vec_array(py, impacts.iter().map(|c| c.t).collect()),
    )?;
    d.set_item(
        "start",
        if start_q.is_some() {
            "run"
        } else {
            "start-state"
        },
    )?;
    d.set_item("start_q", start_q)?;
    d.set_item("stats", crate::run::stats_dict(py, &image.stats)?)?;
    d.set_item("elapsed_s", elapsed)?;
    Ok(d)
}

/// A periodic orbit as `wheelrail orbit` finds it (see [`start_orbit`]), with its
/// multipliers, monodromy matrix and the Liouville check.
#[pyfunction]
#[pyo3(signature = (spec, stability, start_state = None, period = None))]
pub fn orbit_raw<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
    start_state: Option<[f64; 4]>,
    period: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = spec_from(spec)?;
    let (map, newton) = stability_from(stability)?;
    let period = periods_from("period", period)?;
    let what = if start_state.is_some() {
        "no periodic orbit found from start_state"
    } else {
        "no periodic orbit found from the end of the run (try a longer transient, period= or start_state=)"
    };
    let (orbit, start_q, elapsed) = py.detach(|| {
        no_panic(|| {
            let started = Instant::now();
            let (orbit, q) = start_orbit(&spec, start_state, period, &newton, &map)
                .map_err(|e| stability_error_in(what, e))?;
            Ok((orbit, q, started.elapsed().as_secs_f64()))
        })
    })?;
    orbit_dict(py, &orbit, start_q, elapsed)
}

fn param_from(name: Option<&str>) -> PyResult<Option<Param>> {
    name.map(|n| Param::parse(n).map_err(unknown_name))
        .transpose()
}

fn image_dict<'py>(
    py: Python<'py>,
    image: &MapImage<4, ContactMode>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t_start", image.t_start)?;
    d.set_item("t_end", image.t_end)?;
    d.set_item("end_state", vec_array(py, image.end_state.to_vec()))?;
    d.set_item("end_mode", mode_name(image.end_mode))?;
    d.set_item("coords", vec_array(py, image.coords.to_vec()))?;
    d.set_item("jacobian", matrix(py, &image.jacobian))?;
    match image.param_derivative {
        Some(v) => d.set_item("param_derivative", vec_array(py, v.to_vec()))?,
        None => d.set_item("param_derivative", py.None())?,
    }
    d.set_item("impacts", image.impacts)?;
    let mut rows = Vec::with_capacity(image.crossings.len() * 12);
    for c in &image.crossings {
        rows.extend([
            c.t,
            c.surface as f64,
            match c.direction {
                CrossingDirection::Rising => 1.0,
                CrossingDirection::Falling => -1.0,
            },
            c.det_saltation,
        ]);
        rows.extend(c.state_before);
        rows.extend(c.state_after);
    }
    d.set_item("crossings", flat_array(py, rows, 12))?;
    d.set_item("trace_integral", image.trace_integral)?;
    d.set_item("log_det_saltation", image.log_det_saltation)?;
    d.set_item("stats", crate::run::stats_dict(py, &image.stats)?)?;
    Ok(d)
}

fn mode_name(m: ContactMode) -> &'static str {
    match m {
        ContactMode::Free => "free",
        ContactMode::Contact => "contact",
    }
}

fn system_from(params: &Bound<'_, PyDict>, contact: &str) -> PyResult<WheelRail> {
    WheelRail::new(params_from(params)?, contact_from(contact)?).map_err(param_error)
}

/// The stroboscopic map at forcing phase `phase`, iterated `periods` times, from `x`, with
/// `DP` and (when `param` is named) `∂P/∂param`.
#[pyfunction]
#[pyo3(signature = (params, contact, x, phase, periods, param, stability))]
#[allow(clippy::too_many_arguments)]
pub fn stroboscopic_map_raw<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyDict>,
    contact: &str,
    x: [f64; 4],
    phase: f64,
    periods: i64,
    param: Option<&str>,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system_from(params, contact)?;
    let (map, _) = stability_from(stability)?;
    let periods = periods_from("periods", Some(periods))?.expect("given");
    let param = param_from(param)?;
    let image = py.detach(|| {
        no_panic(|| stroboscopic_map(&sys, x, phase, periods, param, &map).map_err(stability_error))
    })?;
    image_dict(py, &image)
}

/// The impact map (x1 = b crossed rising, the model's impact section) iterated `iterates`
/// times from the impact at time `t` in state `state` (at the rail, before the crossing's
/// action, arriving in `mode`), with `DP` and (when `param` is named) `∂P/∂param` in the
/// coordinates `u = (t, the state without the eliminated component)`.
#[pyfunction]
#[pyo3(signature = (params, contact, t, state, mode, iterates, param, stability))]
#[allow(clippy::too_many_arguments)]
pub fn impact_map_raw<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyDict>,
    contact: &str,
    t: f64,
    state: [f64; 4],
    mode: &str,
    iterates: i64,
    param: Option<&str>,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system_from(params, contact)?;
    let (map, _) = stability_from(stability)?;
    let iterates = periods_from("iterates", Some(iterates))?.expect("given");
    let param = param_from(param)?;
    let mode = match mode {
        "free" => ContactMode::Free,
        "contact" => ContactMode::Contact,
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown mode `{other}`; known: free, contact"
            )));
        }
    };
    let (surface, direction) = sys
        .impact_section()
        .ok_or_else(|| PyRuntimeError::new_err("the model has no impact section"))?;
    let section = ImpactSection { surface, direction };
    let start = ImpactPoint { t, state, mode };
    let (image, eliminated) = py.detach(|| {
        no_panic(|| {
            let image =
                impact_map(&sys, start, section, iterates, param, &map).map_err(stability_error)?;
            Ok((image, eliminated_component(&sys, surface, t, &state)))
        })
    })?;
    let d = image_dict(py, &image)?;
    d.set_item("eliminated", eliminated)?;
    Ok(d)
}

/// Continuation options from the dictionary the Python layer builds.
pub(crate) fn continuation_from(
    d: &Bound<'_, PyDict>,
    newton: &NewtonOptions,
) -> PyResult<ContinuationOptions> {
    use crate::convert::item;
    let direction: String = item(d, "direction")?;
    let max_points: i64 = item(d, "max_points")?;
    let mut o = ContinuationOptions {
        direction: match direction.as_str() {
            "forward" => Direction::Forward,
            "backward" => Direction::Backward,
            "both" => Direction::Both,
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown direction `{other}`; known: forward, backward, both"
                )));
            }
        },
        step: item(d, "step")?,
        step_min: item(d, "step_min")?,
        step_max: item(d, "step_max")?,
        max_points: usize::try_from(max_points).map_err(|_| {
            PyValueError::new_err(format!(
                "invalid value {max_points} for `max_points`: must be >= 2"
            ))
        })?,
        ..ContinuationOptions::default()
    };
    o.newton.tol = newton.tol;
    o.validate().map_err(param_error)?;
    Ok(o)
}

/// A located bifurcation, kept whole so that it can be handed back to the library
/// (`continue_bifurcation`, `switch_at_period_doubling`) exactly as it was computed.
#[pyclass(frozen, module = "wheelrail._wheelrail")]
pub struct BifurcationHandle {
    inner: Bifurcation<4>,
}

#[pymethods]
impl BifurcationHandle {
    /// The bifurcation's type (`fold`, `branch-point`, `period-doubling`,
    /// `neimark-sacker`, `grazing`).
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind.name()
    }

    /// The located parameter value.
    #[getter]
    fn value(&self) -> f64 {
        self.inner.param
    }

    fn __repr__(&self) -> String {
        format!(
            "<BifurcationHandle {} at {}>",
            self.inner.kind.name(),
            self.inner.param
        )
    }
}

fn end_dict<'py>(py: Python<'py>, e: &BranchEnd) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match e {
        BranchEnd::Bound { value } => {
            d.set_item("reason", "bound")?;
            d.set_item("value", *value)?;
        }
        BranchEnd::MaxPoints => d.set_item("reason", "max-points")?,
        BranchEnd::StepTooSmall { param, error } => {
            d.set_item("reason", "step-too-small")?;
            d.set_item("param", *param)?;
            d.set_item("error", error.as_str())?;
        }
        BranchEnd::Stopped { param } => {
            d.set_item("reason", "stopped")?;
            d.set_item("param", *param)?;
        }
    }
    Ok(d)
}

/// What a located bifurcation keeps to be handed back to the library: the model's
/// [`BifurcationHandle`], `None` for a user system.
pub(crate) type HandleOf<const N: usize> = fn(Python<'_>, &Bifurcation<N>) -> PyResult<Py<PyAny>>;

/// The model's [`BifurcationHandle`] of a located point.
fn model_handle(py: Python<'_>, b: &Bifurcation<4>) -> PyResult<Py<PyAny>> {
    Ok(Py::new(py, BifurcationHandle { inner: b.clone() })?.into_any())
}

fn bifurcation_dict<'py, const N: usize>(
    py: Python<'py>,
    b: &Bifurcation<N>,
    handle: HandleOf<N>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", b.kind.name())?;
    d.set_item("value", b.param)?;
    d.set_item("uncertainty", b.uncertainty)?;
    d.set_item("bracket", b.bracket)?;
    d.set_item("state", vec_array(py, b.state.to_vec()))?;
    d.set_item("floquet", floquet_dict(py, &b.floquet)?)?;
    d.set_item("between", b.between)?;
    d.set_item("tangent", vec_array(py, b.tangent.clone()))?;
    let (argument, rotation) = match b.kind {
        BifurcationKind::NeimarkSacker {
            argument,
            rotation_number,
        } => (argument, rotation_number),
        _ => (f64::NAN, f64::NAN),
    };
    d.set_item("argument", argument)?;
    d.set_item("rotation_number", rotation)?;
    let (before, after) = match b.kind {
        BifurcationKind::Grazing {
            impacts_before,
            impacts_after,
        } => (Some(impacts_before), impacts_after),
        _ => (None, None),
    };
    d.set_item("impacts_before", before)?;
    d.set_item("impacts_after", after)?;
    // At a grazing between two branch points: the multipliers on either side, where they
    // jump (`stability::sign_change_cause`).
    match &b.jump {
        Some(j) => {
            let jump = PyDict::new(py);
            jump.set_item("before", floquet_dict(py, &j.before)?)?;
            jump.set_item("after", floquet_dict(py, &j.after)?)?;
            d.set_item("jump", jump)?;
        }
        None => d.set_item("jump", py.None())?,
    }
    d.set_item("handle", handle(py, b)?)?;
    Ok(d)
}

/// Columns of a branch table of an N-component system (`Branch::row`): the parameter,
/// the state, periods, impacts, stable, unstable, (re, im, |μ|) of the N multipliers, the
/// four test functions and the arclength (the numeric columns of the CLI's branch.csv; 26
/// for the model).
const fn branch_width(n: usize) -> usize {
    4 * n + 10
}

/// A branch as a dictionary; `handle` keeps each located point for the library.
pub(crate) fn branch_dict<'py, const N: usize>(
    py: Python<'py>,
    name: &str,
    b: &Branch<N>,
    handle: HandleOf<N>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = b.points.len();
    let mut table = Vec::with_capacity(n * branch_width(N));
    let mut tangents = Vec::with_capacity(n * (N + 1));
    let mut impact_rows = Vec::new();
    for (i, p) in b.points.iter().enumerate() {
        table.extend(b.row(i));
        tangents.extend(&p.tangent);
        for s in &p.impact_states {
            impact_rows.push(i as f64);
            impact_rows.extend(s);
        }
    }
    let d = PyDict::new(py);
    d.set_item("name", name)?;
    d.set_item("param", b.param.as_str())?;
    d.set_item("periods", b.periods)?;
    d.set_item("phase", b.phase)?;
    d.set_item("param_scale", b.param_scale)?;
    d.set_item("table", flat_array(py, table, branch_width(N)))?;
    d.set_item("tangent", flat_array(py, tangents, N + 1))?;
    d.set_item("impact_points", flat_array(py, impact_rows, N + 1))?;
    let bifs = PyList::empty(py);
    for x in &b.bifurcations {
        bifs.append(bifurcation_dict(py, x, handle)?)?;
    }
    d.set_item("bifurcations", bifs)?;
    d.set_item("end", end_dict(py, &b.end)?)?;
    match &b.start_end {
        Some(e) => d.set_item("start_end", end_dict(py, e)?)?,
        None => d.set_item("start_end", py.None())?,
    }
    Ok(d)
}

/// A two-parameter curve of an N-component system as a dictionary: its kind, the two
/// parameters' names, the table `first, second, state…, impacts, argument`, the
/// multipliers (`(points, N)` real and imaginary parts) and why it ended. For the model
/// (N = 4) and for user systems alike.
pub(crate) fn curve_dict<'py, const N: usize>(
    py: Python<'py>,
    c: &BifurcationCurve,
) -> PyResult<Bound<'py, PyDict>> {
    let mut table = Vec::with_capacity(c.points.len() * (N + 4));
    let (mut re, mut im) = (Vec::new(), Vec::new());
    for p in &c.points {
        table.extend([p.first, p.second]);
        table.extend(p.state.iter().copied());
        table.extend([p.impacts as f64, p.argument.unwrap_or(f64::NAN)]);
        re.extend(p.floquet.multipliers.iter().map(|m| m.re));
        im.extend(p.floquet.multipliers.iter().map(|m| m.im));
    }
    let d = PyDict::new(py);
    d.set_item("kind", c.kind.name())?;
    d.set_item("first", c.first.as_str())?;
    d.set_item("second", c.second.as_str())?;
    d.set_item("table", flat_array(py, table, N + 4))?;
    d.set_item("multipliers_re", flat_array(py, re, N))?;
    d.set_item("multipliers_im", flat_array(py, im, N))?;
    d.set_item("end", end_dict(py, &c.end)?)?;
    Ok(d)
}

/// The branches of twice the period switched onto at every period doubling of `main`
/// (`doubled-1`, …), and a warning for each switch that failed (as `wheelrail continue`).
pub(crate) fn switch_all<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    main: &Branch<N>,
    spec: &BranchSpec<S::Param>,
    opts: &ContinuationOptions,
    map: &MapOptions,
) -> (Vec<(String, Branch<N>)>, Vec<String>) {
    let (mut branches, mut warnings) = (Vec::new(), Vec::new());
    let pds = main
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling);
    for (k, pd) in pds.enumerate() {
        match switch_at_period_doubling(sys, pd, spec, opts, map) {
            Ok(b) => branches.push((format!("doubled-{}", k + 1), b)),
            Err(e) => warnings.push(format!(
                "no switch at the period doubling at {}: {e}",
                pd.param
            )),
        }
    }
    (branches, warnings)
}

/// Everything a continuation produced, before conversion.
struct Continued {
    orbit: PeriodicOrbit<4, ContactMode>,
    start_q: Option<String>,
    branches: Vec<(String, Branch<4>)>,
    curves: Vec<BifurcationCurve>,
    warnings: Vec<String>,
    elapsed: f64,
}

/// What `wheelrail continue` does: the start orbit at `param = start` (as `orbit_raw`),
/// its branch toward `end` with the bifurcations located, with `switch` the branches of
/// twice the period from every period doubling, and with `second = (name, a, b)` the
/// two-parameter curves of every located fold, period doubling and Neimark-Sacker point.
#[pyfunction]
#[pyo3(signature = (spec, stability, start_state, period, param, start, end, continuation, switch, second))]
#[allow(clippy::too_many_arguments)]
pub fn continuation_raw<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
    start_state: Option<[f64; 4]>,
    period: Option<i64>,
    param: &str,
    start: f64,
    end: f64,
    continuation: &Bound<'py, PyDict>,
    switch: bool,
    second: Option<(String, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let param = Param::parse(param).map_err(unknown_name)?;
    let mut spec = spec_from(spec)?;
    spec.params.set(param, start).map_err(param_error)?;
    let (map, newton) = stability_from(stability)?;
    let opts = continuation_from(continuation, &newton)?;
    let period = periods_from("period", period)?;
    let second = match second {
        None => None,
        Some((name, a, b)) => Some((Param::parse(&name).map_err(unknown_name)?, a, b)),
    };
    let done = py.detach(|| {
        no_panic(|| {
            let started = Instant::now();
            let (orbit, start_q) = start_orbit(&spec, start_state, period, &newton, &map)
                .map_err(|e| stability_error_in("no periodic orbit found at the start", e))?;
            let continue_spec = ContinueSpec {
                param,
                from: start,
                to: end,
                options: opts,
                map,
                switch,
                second,
            };
            let done = continue_from_orbit(&spec, &orbit, &continue_spec, &|_| true)
                .map_err(|e| stability_error_in("the continuation failed to start", e))?;
            let mut warnings: Vec<String> = done
                .switch_failures
                .iter()
                .map(|(at, e)| format!("no switch at the period doubling at {at}: {e}"))
                .collect();
            warnings.extend(done.curve_failures.iter().map(|f| {
                format!(
                    "the {} curve from {} failed: {}",
                    f.kind.name(),
                    f.param,
                    f.error
                )
            }));
            Ok(Continued {
                orbit,
                start_q,
                branches: done
                    .branches
                    .into_iter()
                    .map(|b| (b.name, b.branch))
                    .collect(),
                curves: done.curves,
                warnings,
                elapsed: started.elapsed().as_secs_f64(),
            })
        })
    })?;
    let d = PyDict::new(py);
    d.set_item(
        "start_orbit",
        orbit_dict(py, &done.orbit, done.start_q, 0.0)?,
    )?;
    let branches = PyList::empty(py);
    for (name, b) in &done.branches {
        branches.append(branch_dict(py, name, b, model_handle)?)?;
    }
    d.set_item("branches", branches)?;
    let curves = PyList::empty(py);
    for c in &done.curves {
        curves.append(curve_dict::<4>(py, c)?)?;
    }
    d.set_item("curves", curves)?;
    d.set_item("warnings", done.warnings)?;
    d.set_item("elapsed_s", done.elapsed)?;
    Ok(d)
}

/// Continues a located fold, period-doubling or Neimark-Sacker point in the plane of its
/// parameter `first` (over `first_range`) and `second` (over `second_range`, starting at
/// its value in `params`), as `wheelrail continue --second` does.
#[pyfunction]
#[pyo3(signature = (params, contact, bifurcation, first, first_range, second, second_range, phase, periods, continuation, stability))]
#[allow(clippy::too_many_arguments)]
pub fn continue_bifurcation_raw<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyDict>,
    contact: &str,
    bifurcation: &Bound<'py, BifurcationHandle>,
    first: &str,
    first_range: (f64, f64),
    second: &str,
    second_range: (f64, f64),
    phase: f64,
    periods: i64,
    continuation: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system_from(params, contact)?;
    let (map, newton) = stability_from(stability)?;
    let opts = continuation_from(continuation, &newton)?;
    let spec = CurveSpec {
        first: Param::parse(first).map_err(unknown_name)?,
        first_range,
        second: Param::parse(second).map_err(unknown_name)?,
        second_range,
        phase,
        periods: periods_from("periods", Some(periods))?.expect("given"),
    };
    let b = &bifurcation.get().inner;
    let curve = py.detach(|| {
        no_panic(|| continue_bifurcation(&sys, b, &spec, &opts, &map).map_err(stability_error))
    })?;
    curve_dict::<4>(py, &curve)
}
