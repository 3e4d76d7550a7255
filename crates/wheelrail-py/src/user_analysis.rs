//! A user system (`NativeSystem`) through the library's analyses: it is `Forced` (its
//! forcing frequency ω and phase τ are parameters the user names) and `TangentDim`, so
//! shooting with Floquet multipliers (`stability::find_orbit`), continuation with the
//! located bifurcations (`stability::continue_orbit`) and the Lyapunov spectrum
//! (`analysis::lyapunov_spectrum`) take it as they take the built-in model. The results
//! use the model's converters (`stability::orbit_dict`, `branch_dict`,
//! `analysis::spectrum_dict`) and say which Jacobian ∂f/∂y was used.
//!
//! The state size is a const generic of the core, so each size the analyses accept is one
//! monomorphised instance ([`SYSTEM_DIMS`]); another size is a `ValueError` naming them.

use crate::analysis::{error_control_from, spectrum_dict};
use crate::convert::{integration_error, no_panic, param_error, vec_array};
use crate::stability::{
    branch_dict, continuation_from, orbit_dict, stability_error_in, stability_from, switch_all,
};
use crate::user::{Bridge, NativeSystem, solver_options};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::fmt;
use std::time::Instant;
use wheelrail::ParamError;
use wheelrail::analysis::lyapunov_spectrum::{SpectrumOptions, lyapunov_spectrum};
use wheelrail::stability::{
    BranchSpec, MapOptions, NewtonOptions, PeriodicOrbit, StabilityError, continue_orbit,
    find_orbit,
};
use wheelrail::system::{CrossingDirection, Forced, ForcingPhase, PiecewiseSmooth};
use wheelrail::tangent::TangentDim;
use wheelrail::{Solver, SolverOptions};

/// A parameter of a user system: its index in `params` (the name is the system's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UserParam(pub usize);

impl fmt::Display for UserParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "p{}", self.0)
    }
}

impl<const N: usize> Forced<N> for Bridge<'_, N> {
    type Param = UserParam;

    fn forcing(&self) -> ForcingPhase {
        // The analyses that need a forcing check `forcing_of` first; ω = 1 is never used.
        let (omega, tau) = self.sys.forcing.unwrap_or((usize::MAX, None));
        ForcingPhase {
            omega: self.params.get(omega).copied().unwrap_or(1.0),
            tau: tau.map_or(0.0, |i| self.params[i]),
        }
    }

    fn param(&self, p: UserParam) -> f64 {
        self.params[p.0]
    }

    fn with_param(&self, p: UserParam, value: f64) -> Result<Self, ParamError> {
        let name = &self.sys.param_names[p.0];
        if self.sys.forcing.is_some_and(|(w, _)| w == p.0) {
            wheelrail::error::check_positive(name, value)?;
        } else {
            wheelrail::error::check_finite(name, value)?;
        }
        let mut s = self.clone();
        s.params[p.0] = value;
        Ok(s)
    }

    fn impact_section(&self) -> Option<(usize, CrossingDirection)> {
        self.sys.impact_surface
    }
}

/// The state sizes a user system may have, for integration and every analysis (each one
/// compiled instance of the core's generic code, the tangent state of size N(N + 2)
/// included).
pub const SYSTEM_DIMS: &[usize] = &[1, 2, 3, 4, 5, 6, 7, 8, 12, 20, 40];

// Kinematic rows and a constant trace cannot be known for a user system: the defaults
// (none, and the five-point Gauss rule for ∫ tr ∂f/∂y) hold for any vector field.
macro_rules! tangent_dims {
    ($(($n:literal, $m:literal))*) => {
        $(impl TangentDim<$n, $m> for Bridge<'_, $n> {})*
    };
}
tangent_dims!((1, 3)(2, 8)(3, 15)(4, 24)(5, 35)(6, 48)(7, 63)(8, 80)(
    12, 168
)(20, 440)(40, 1680));

/// Runs `$f::<N, M>($args…)` for the system's size, or the error naming the sizes.
macro_rules! dispatch {
    ($dim:expr, $f:ident($($arg:expr),*)) => {
        match $dim {
            1 => $f::<1, 3>($($arg),*),
            2 => $f::<2, 8>($($arg),*),
            3 => $f::<3, 15>($($arg),*),
            4 => $f::<4, 24>($($arg),*),
            5 => $f::<5, 35>($($arg),*),
            6 => $f::<6, 48>($($arg),*),
            7 => $f::<7, 63>($($arg),*),
            8 => $f::<8, 80>($($arg),*),
            12 => $f::<12, 168>($($arg),*),
            20 => $f::<20, 440>($($arg),*),
            40 => $f::<40, 1680>($($arg),*),
            d => Err(dim_error(d)),
        }
    };
}
pub(crate) use dispatch;

/// The error for a state size without a compiled instance, naming the sizes there are.
pub(crate) fn dim_error(dim: usize) -> PyErr {
    let sizes: Vec<String> = SYSTEM_DIMS.iter().map(|d| d.to_string()).collect();
    PyValueError::new_err(format!(
        "invalid value {dim} for `dim`: user systems are compiled for the state sizes {}",
        sizes.join(", ")
    ))
}

/// A state of exactly `N` numbers.
pub(crate) fn state_of<const N: usize>(name: &str, v: &[f64]) -> PyResult<[f64; N]> {
    let s: [f64; N] = v.try_into().map_err(|_| {
        PyValueError::new_err(format!(
            "`{name}` has {} components; the system has dim = {N}",
            v.len()
        ))
    })?;
    if let Some(i) = s.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "invalid value {} for `{name}[{i}]`: must be a finite number",
            s[i]
        )));
    }
    Ok(s)
}

/// The forcing of a system that states one, or the error saying how to state it.
pub(crate) fn forcing_of<const N: usize>(b: &Bridge<'_, N>, what: &str) -> PyResult<ForcingPhase> {
    match b.sys.forcing {
        Some(_) => Ok(b.forcing()),
        None => Err(PyValueError::new_err(format!(
            "{what} needs a periodically forced system: name the parameter that is the \
             forcing frequency ω (`forcing=\"name\"` in wheelrail.System)"
        ))),
    }
}

/// Where the shooting starts: `y0` at phase `phase`, after `transient` forcing periods of
/// the map's integrator when `transient > 0` (a run onto the attractor).
fn settle<const N: usize>(
    b: &Bridge<'_, N>,
    y0: [f64; N],
    phase: f64,
    transient: u64,
    solver: SolverOptions,
) -> Result<[f64; N], StabilityError> {
    if transient == 0 {
        return Ok(y0);
    }
    let f = b.forcing();
    let t0 = f.time_of_phase(phase);
    let mut run = Solver::new(b, t0, y0, solver)?;
    run.integrate_to(t0 + transient as f64 * f.period(), &mut ())?;
    Ok(run.state())
}

/// The periodic orbit through (near) `y0` on the section at `phase`, as `find_orbit`.
fn shoot<const N: usize, const M: usize>(
    b: &Bridge<'_, N>,
    y0: [f64; N],
    phase: f64,
    periods: usize,
    transient: u64,
    newton: &NewtonOptions,
    map: &MapOptions,
) -> Result<PeriodicOrbit<N, i64>, StabilityError>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let start = settle(b, y0, phase, transient, map.solver)?;
    find_orbit(b, start, phase, periods, newton, map)
}

/// A periodic orbit of a user system by shooting; see `wheelrail.System.orbit`.
#[pyfunction]
#[pyo3(signature = (system, y0, phase, periods, transient, stability))]
pub fn user_orbit_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    y0: Vec<f64>,
    phase: Option<f64>,
    periods: usize,
    transient: u64,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system.get();
    dispatch!(
        sys.dim(),
        orbit_n(py, sys, &y0, phase, periods, transient, stability)
    )
}

#[allow(clippy::too_many_arguments)]
fn orbit_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    y0: &[f64],
    phase: Option<f64>,
    periods: usize,
    transient: u64,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let b = Bridge::<N>::new(sys);
    let y0 = state_of::<N>("y0", y0)?;
    let phase = phase.unwrap_or(forcing_of(&b, "orbit")?.tau);
    let periods = periods_at_least_one(periods)?;
    let (map, newton) = stability_from(stability)?;
    let found = py.detach(|| {
        no_panic(|| {
            let started = Instant::now();
            let orbit = shoot::<N, M>(&b, y0, phase, periods, transient, &newton, &map);
            Ok((orbit, started.elapsed().as_secs_f64()))
        })
    });
    b.raise()?;
    let (orbit, elapsed) = found?;
    let orbit = orbit.map_err(|e| stability_error_in("no periodic orbit found from y0", e))?;
    let d = orbit_dict(py, &orbit, None, elapsed)?;
    d.set_item("jacobian", sys.jacobian())?;
    Ok(d)
}

fn periods_at_least_one(periods: usize) -> PyResult<usize> {
    if periods == 0 {
        return Err(PyValueError::new_err(
            "invalid value 0 for `period`: must be >= 1",
        ));
    }
    Ok(periods)
}

/// The continuation of a user system's orbit in parameter `param` (an index) from `start`
/// to `end`; see `wheelrail.System.continuation`.
#[pyfunction]
#[pyo3(signature = (system, y0, phase, periods, transient, param, start, end, continuation, stability, switch))]
#[allow(clippy::too_many_arguments)]
pub fn user_continuation_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    y0: Vec<f64>,
    phase: Option<f64>,
    periods: usize,
    transient: u64,
    param: usize,
    start: f64,
    end: f64,
    continuation: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
    switch: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system.get();
    let args = Continue {
        phase,
        periods,
        transient,
        param,
        start,
        end,
        switch,
    };
    dispatch!(
        sys.dim(),
        continuation_n(py, sys, &y0, &args, continuation, stability)
    )
}

/// The scalar arguments of a continuation.
struct Continue {
    phase: Option<f64>,
    periods: usize,
    transient: u64,
    param: usize,
    start: f64,
    end: f64,
    switch: bool,
}

fn continuation_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    y0: &[f64],
    a: &Continue,
    continuation: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'b> Bridge<'b, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    if a.param >= sys.param_names.len() {
        return Err(PyValueError::new_err(format!(
            "invalid value {} for `param`: a parameter index, must be < {}",
            a.param,
            sys.param_names.len()
        )));
    }
    let param = UserParam(a.param);
    let base = Bridge::<N>::new(sys);
    let b = base.with_param(param, a.start).map_err(param_error)?;
    let y0 = state_of::<N>("y0", y0)?;
    let phase = a.phase.unwrap_or(forcing_of(&b, "continuation")?.tau);
    let periods = periods_at_least_one(a.periods)?;
    let (map, newton) = stability_from(stability)?;
    let opts = continuation_from(continuation, &newton)?;
    let done = py.detach(|| {
        no_panic(|| {
            let started = Instant::now();
            let orbit = shoot::<N, M>(&b, y0, phase, periods, a.transient, &newton, &map)
                .map_err(|e| stability_error_in("no periodic orbit found at the start", e));
            let run = orbit.and_then(|orbit| {
                let spec = BranchSpec {
                    param,
                    from: a.start,
                    to: a.end,
                    phase: orbit.phase,
                    periods: orbit.periods,
                };
                let main = continue_orbit(&b, orbit.state, &spec, &opts, &map)
                    .map_err(|e| stability_error_in("the continuation failed to start", e))?;
                let (mut branches, warnings) = if a.switch {
                    switch_all(&b, &main, &spec, &opts, &map)
                } else {
                    (Vec::new(), Vec::new())
                };
                branches.insert(0, ("main".to_string(), main));
                Ok((orbit, branches, warnings))
            });
            Ok((run, started.elapsed().as_secs_f64()))
        })
    });
    b.raise()?;
    let (run, elapsed) = done?;
    let (orbit, branches, warnings) = run?;
    let d = PyDict::new(py);
    d.set_item("start_orbit", orbit_dict(py, &orbit, None, 0.0)?)?;
    let list = PyList::empty(py);
    for (name, br) in &branches {
        list.append(branch_dict(
            py,
            name,
            br,
            crate::user_curve::user_handle::<N>,
        )?)?;
    }
    d.set_item("branches", list)?;
    d.set_item("curves", PyList::empty(py))?;
    d.set_item("warnings", warnings)?;
    d.set_item("elapsed_s", elapsed)?;
    d.set_item("jacobian", sys.jacobian())?;
    Ok(d)
}

/// The Lyapunov spectrum of a user system from `y0` at `t0`, re-orthonormalised every
/// `interval`; see `wheelrail.System.lyapunov_spectrum`.
#[pyfunction]
#[pyo3(signature = (system, y0, t0, interval, intervals, settle_intervals, grazing_tol, error_control, options))]
#[allow(clippy::too_many_arguments)]
pub fn user_lyapunov_spectrum_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    y0: Vec<f64>,
    t0: f64,
    interval: Option<f64>,
    intervals: u64,
    settle_intervals: u64,
    grazing_tol: f64,
    error_control: &str,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system.get();
    let solver = solver_options(options)?;
    let control = error_control_from(error_control)?;
    wheelrail::error::check_finite("t0", t0).map_err(param_error)?;
    if intervals < 2 {
        return Err(PyValueError::new_err(format!(
            "invalid value {intervals} for `intervals`: must be >= 2"
        )));
    }
    let args = (t0, interval, intervals, settle_intervals, grazing_tol);
    let d = dispatch!(sys.dim(), spectrum_n(py, sys, &y0, args, control, solver))?;
    d.set_item("error_control", control.name())?;
    d.set_item("jacobian", sys.jacobian())?;
    Ok(d)
}

fn spectrum_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    y0: &[f64],
    (t0, interval, intervals, settle_intervals, grazing_tol): (f64, Option<f64>, u64, u64, f64),
    control: wheelrail::tangent::TangentErrorControl,
    solver: SolverOptions,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let b = Bridge::<N>::new(sys);
    let y0 = state_of::<N>("y0", y0)?;
    let interval = match interval {
        Some(dt) => dt,
        None => forcing_of(&b, "lyapunov_spectrum without `interval`")?.period(),
    };
    let mut opts = SpectrumOptions::new(interval, intervals, settle_intervals);
    opts.tangent.grazing_tol = grazing_tol;
    opts.tangent.error_control = control;
    opts.validate().map_err(param_error)?;
    let out = py.detach(|| no_panic(|| Ok(lyapunov_spectrum(&b, t0, y0, solver, &opts))));
    b.raise()?;
    let spectrum = out?.map_err(integration_error)?;
    let d = spectrum_dict(py, &spectrum)?;
    d.set_item("start_state", vec_array(py, y0.to_vec()))?;
    d.set_item("interval", interval)?;
    Ok(d)
}
