//! A user system (`NativeSystem`) through the core's generic sweep, two-parameter map and
//! basins (`analysis::param_sweep`, `analysis::param_map`), for every compiled state size
//! (`user_analysis::SYSTEM_DIMS`). The points run on the core's worker pool with the GIL
//! released: a compiled (numba cfunc) system runs in parallel at native speed, a Python
//! callable takes the GIL for each evaluation. The Python layer (`wheelrail.System.sweep`,
//! `.map`, `.basins`) names the columns.

use crate::convert::{flat_array, param_error, vec_array};
use crate::run::motion_dict;
use crate::sweep::run_interruptible;
use crate::user::{Bridge, NativeSystem, solver_options};
use crate::user_analysis::{UserParam, dim_error, dispatch, forcing_of, state_of};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use wheelrail::IntegrationError;
use wheelrail::analysis::PeriodicityOptions;
use wheelrail::analysis::attractors::{BasinLabel, MatchOptions};
use wheelrail::analysis::gate_evidence::GateOptions;
use wheelrail::analysis::param_map::{
    ParamAxis, StateAxis, basins_cancellable, param_map_cancellable,
};
use wheelrail::analysis::param_sweep::{
    Direction, PointData, SweepError, SweepMode, SweepOptions, sweep_cancellable,
};
use wheelrail::analysis::pool::PoolError;
use wheelrail::system::PiecewiseSmooth;
use wheelrail::tangent::TangentDim;

/// The sweep options from the Python layer's dictionary: `transient`, `record`, `phase`
/// (or None), `periodicity_tol`, `n_max`, `lyapunov` (periods or None), `gate_cap`
/// (periods or None), `threads` (or None), and the solver's keys.
fn sweep_options(d: &Bound<'_, PyDict>, mode: SweepMode) -> PyResult<SweepOptions> {
    use crate::convert::item;
    let gate_cap: Option<u64> = item(d, "gate_cap")?;
    let opts = SweepOptions {
        solver: solver_options(d)?,
        transient: item(d, "transient")?,
        record: item(d, "record")?,
        phase: item(d, "phase")?,
        periodicity: PeriodicityOptions {
            tol: item(d, "periodicity_tol")?,
            n_max: item(d, "n_max")?,
        },
        mode,
        lyapunov: item(d, "lyapunov")?,
        gate: gate_cap.map(|cap| GateOptions {
            cap,
            ..GateOptions::default()
        }),
        threads: item(d, "threads")?,
        ..SweepOptions::default()
    };
    opts.validate().map_err(param_error)?;
    Ok(opts)
}

fn sweep_error(e: SweepError) -> PyErr {
    match e {
        SweepError::Param(p) => param_error(p),
        SweepError::Pool(PoolError::Threads(p)) => param_error(p),
        SweepError::Pool(start) => PyRuntimeError::new_err(start.to_string()),
        // Raised only after a signal, whose own exception run_interruptible raises instead.
        SweepError::Cancelled => PyKeyboardInterrupt::new_err("the sweep was cancelled"),
    }
}

fn param_index(sys: &NativeSystem, param: usize, what: &str) -> PyResult<UserParam> {
    if param >= sys.param_names.len() {
        return Err(PyValueError::new_err(format!(
            "invalid value {param} for `{what}`: a parameter index, must be < {}",
            sys.param_names.len()
        )));
    }
    Ok(UserParam(param))
}

/// The per-point columns shared by sweeps, maps and basins, appended for one point.
struct Columns<'py> {
    py: Python<'py>,
    summary: Vec<f64>,
    finals: Vec<f64>,
    steps: Vec<f64>,
    labels: Bound<'py, PyList>,
    qs: Bound<'py, PyList>,
    errors: Bound<'py, PyList>,
    motions: Bound<'py, PyList>,
    gated: Bound<'py, PyList>,
    convergence: Bound<'py, PyList>,
    modulus_max: Vec<f64>,
    extensions: Vec<f64>,
}

/// Columns of the summary: value (or cell index), impacts per period, p, n, mismatch,
/// transient used, λ1 (NaN where not computed).
const SUMMARY_WIDTH: usize = 7;

impl<'py> Columns<'py> {
    fn new(py: Python<'py>) -> Self {
        Columns {
            py,
            summary: Vec::new(),
            finals: Vec::new(),
            steps: Vec::new(),
            labels: PyList::empty(py),
            qs: PyList::empty(py),
            errors: PyList::empty(py),
            motions: PyList::empty(py),
            gated: PyList::empty(py),
            convergence: PyList::empty(py),
            modulus_max: Vec::new(),
            extensions: Vec::new(),
        }
    }

    fn push<const N: usize>(
        &mut self,
        key: f64,
        outcome: &Result<PointData<N>, IntegrationError>,
    ) -> PyResult<()> {
        let py = self.py;
        match outcome {
            Ok(d) => {
                let per = d.periodicity;
                self.summary.extend_from_slice(&[
                    key,
                    per.impacts_per_period,
                    per.p as f64,
                    per.n as f64,
                    per.mismatch.unwrap_or(f64::NAN),
                    d.transient_used as f64,
                    d.lyapunov.map_or(f64::NAN, |e| e.exponent),
                ]);
                self.finals.extend_from_slice(&d.final_state);
                self.steps.push(d.stats.accepted_steps as f64);
                self.labels.append(per.label.name())?;
                self.qs.append(per.q())?;
                self.motions.append(motion_dict(py, &d.class)?)?;
                match &d.lyapunov_error {
                    Some(e) => self.errors.append(format!("λ1: {e}"))?,
                    None => self.errors.append(py.None())?,
                }
                match &d.gate {
                    Some(g) => {
                        self.gated.append(g.verdict.label())?;
                        self.convergence.append(g.verdict.state())?;
                        self.modulus_max
                            .push(g.verdict.modulus().unwrap_or(f64::NAN));
                        self.extensions.push(g.extensions as f64);
                    }
                    None => {
                        self.gated.append(py.None())?;
                        self.convergence.append(py.None())?;
                        self.modulus_max.push(f64::NAN);
                        self.extensions.push(f64::NAN);
                    }
                }
            }
            Err(e) => {
                let nan = f64::NAN;
                self.summary
                    .extend_from_slice(&[key, nan, 0.0, 0.0, nan, nan, nan]);
                self.finals.extend_from_slice(&[nan; N]);
                self.steps.push(nan);
                self.labels.append("failed")?;
                self.qs.append("failed")?;
                self.motions.append(py.None())?;
                self.errors.append(e.to_string())?;
                self.gated.append(py.None())?;
                self.convergence.append(py.None())?;
                self.modulus_max.push(nan);
                self.extensions.push(nan);
            }
        }
        Ok(())
    }

    fn into_dict<const N: usize>(self) -> PyResult<Bound<'py, PyDict>> {
        let py = self.py;
        let d = PyDict::new(py);
        d.set_item("summary", flat_array(py, self.summary, SUMMARY_WIDTH))?;
        d.set_item("final_state", flat_array(py, self.finals, N))?;
        d.set_item("accepted_steps", vec_array(py, self.steps))?;
        d.set_item("label", self.labels)?;
        d.set_item("q", self.qs)?;
        d.set_item("error", self.errors)?;
        d.set_item("motion", self.motions)?;
        d.set_item("gated_label", self.gated)?;
        d.set_item("convergence", self.convergence)?;
        d.set_item("modulus_max", vec_array(py, self.modulus_max))?;
        d.set_item("gate_extensions", vec_array(py, self.extensions))?;
        Ok(d)
    }
}

/// A sweep of a user system's parameter `param` (an index) over `values` from `y0`;
/// `mode` is `independent`, `up` or `down`. See `wheelrail.System.sweep`.
#[pyfunction]
#[pyo3(signature = (system, param, values, y0, mode, options))]
pub fn user_sweep_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    param: usize,
    values: Vec<f64>,
    y0: Vec<f64>,
    mode: &str,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let mode = match mode {
        "independent" => SweepMode::Independent,
        "up" => SweepMode::Follow(Direction::Up),
        "down" => SweepMode::Follow(Direction::Down),
        other => {
            return Err(PyValueError::new_err(format!(
                "invalid value `{other}` for `mode`: must be independent, up or down"
            )));
        }
    };
    let sys = system.get();
    let param = param_index(sys, param, "param")?;
    let opts = sweep_options(options, mode)?;
    dispatch!(sys.dim(), sweep_n(py, sys, param, &values, &y0, &opts))
}

fn sweep_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    param: UserParam,
    values: &[f64],
    y0: &[f64],
    opts: &SweepOptions,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let b = Bridge::<N>::new(sys);
    let y0 = state_of::<N>("y0", y0)?;
    forcing_of(&b, "sweep")?;
    let started = Instant::now();
    let stop = AtomicBool::new(false);
    let out = run_interruptible(py, &stop, || {
        sweep_cancellable(&b, param, values, y0, opts, &|| {
            stop.load(Ordering::Relaxed)
        })
    });
    b.raise()?;
    let points = out?.map_err(sweep_error)?;
    let elapsed = started.elapsed().as_secs_f64();
    let mut cols = Columns::new(py);
    let (mut rows, mut index, mut starts) = (Vec::new(), Vec::new(), Vec::new());
    for p in &points {
        starts.extend_from_slice(&p.start);
        if let Ok(d) = &p.outcome {
            for s in &d.section {
                rows.extend_from_slice(&[p.value, s.t, s.phase]);
                rows.extend_from_slice(&s.state);
                index.push(p.index as f64);
            }
        }
        cols.push(p.value, &p.outcome)?;
    }
    let d = cols.into_dict::<N>()?;
    d.set_item("values", vec_array(py, values.to_vec()))?;
    d.set_item("points", flat_array(py, rows, N + 3))?;
    d.set_item("point_index", vec_array(py, index))?;
    d.set_item("start", flat_array(py, starts, N))?;
    d.set_item("elapsed_s", elapsed)?;
    d.set_item("jacobian", sys.jacobian())?;
    Ok(d)
}

/// A map of a user system over parameters `x` and `y` (indices) from `y0`, each cell an
/// independent sweep point; see `wheelrail.System.map`.
#[pyfunction]
#[pyo3(signature = (system, x, x_values, y, y_values, y0, options))]
#[allow(clippy::too_many_arguments)]
pub fn user_map_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    x: usize,
    x_values: Vec<f64>,
    y: usize,
    y_values: Vec<f64>,
    y0: Vec<f64>,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system.get();
    let x = ParamAxis {
        param: param_index(sys, x, "x")?,
        values: x_values,
    };
    let y = ParamAxis {
        param: param_index(sys, y, "y")?,
        values: y_values,
    };
    let opts = sweep_options(options, SweepMode::Independent)?;
    dispatch!(sys.dim(), map_n(py, sys, &x, &y, &y0, &opts))
}

fn map_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    x: &ParamAxis<UserParam>,
    y: &ParamAxis<UserParam>,
    y0: &[f64],
    opts: &SweepOptions,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let b = Bridge::<N>::new(sys);
    let y0 = state_of::<N>("y0", y0)?;
    forcing_of(&b, "map")?;
    let started = Instant::now();
    let stop = AtomicBool::new(false);
    let out = run_interruptible(py, &stop, || {
        param_map_cancellable(&b, x, y, y0, opts, &|| stop.load(Ordering::Relaxed))
    });
    b.raise()?;
    let map = out?.map_err(sweep_error)?;
    let elapsed = started.elapsed().as_secs_f64();
    let mut cols = Columns::new(py);
    for (k, cell) in map.cells.iter().enumerate() {
        cols.push(k as f64, cell)?;
    }
    let d = cols.into_dict::<N>()?;
    d.set_item("x", vec_array(py, map.x))?;
    d.set_item("y", vec_array(py, map.y))?;
    d.set_item("elapsed_s", elapsed)?;
    d.set_item("jacobian", sys.jacobian())?;
    Ok(d)
}

/// The basins of a user system over state components `x` and `y` (indices) of `y0`;
/// see `wheelrail.System.basins`.
#[pyfunction]
#[pyo3(signature = (system, x, x_values, y, y_values, y0, match_tol, options))]
#[allow(clippy::too_many_arguments)]
pub fn user_basins_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    x: usize,
    x_values: Vec<f64>,
    y: usize,
    y_values: Vec<f64>,
    y0: Vec<f64>,
    match_tol: f64,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system.get();
    let x = StateAxis {
        component: x,
        values: x_values,
    };
    let y = StateAxis {
        component: y,
        values: y_values,
    };
    let opts = sweep_options(options, SweepMode::Independent)?;
    let matching = MatchOptions { tol: match_tol };
    dispatch!(sys.dim(), basins_n(py, sys, &x, &y, &y0, &opts, &matching))
}

fn basins_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    x: &StateAxis,
    y: &StateAxis,
    y0: &[f64],
    opts: &SweepOptions,
    matching: &MatchOptions,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let b = Bridge::<N>::new(sys);
    let y0 = state_of::<N>("y0", y0)?;
    forcing_of(&b, "basins")?;
    let started = Instant::now();
    let stop = AtomicBool::new(false);
    let out = run_interruptible(py, &stop, || {
        basins_cancellable(&b, x, y, y0, opts, matching, &|| {
            stop.load(Ordering::Relaxed)
        })
    });
    b.raise()?;
    let grid = out?.map_err(sweep_error)?;
    let elapsed = started.elapsed().as_secs_f64();
    let mut cols = Columns::new(py);
    for (k, cell) in grid.cells.iter().enumerate() {
        cols.push(k as f64, cell)?;
    }
    let d = cols.into_dict::<N>()?;
    let ids: Vec<f64> = grid
        .basins
        .labels
        .iter()
        .map(|l| match l {
            BasinLabel::Attractor { id } => *id as f64,
            _ => 0.0,
        })
        .collect();
    let kinds = PyList::empty(py);
    for l in &grid.basins.labels {
        kinds.append(l.column())?;
    }
    let attractors = PyList::empty(py);
    for a in &grid.basins.attractors {
        let ad = PyDict::new(py);
        ad.set_item("id", a.id)?;
        ad.set_item("kind", a.kind.name())?;
        ad.set_item("representative", a.representative)?;
        ad.set_item("start", vec_array(py, a.start.clone()))?;
        let cycle: Vec<f64> = a.cycle.iter().flatten().copied().collect();
        ad.set_item("cycle", flat_array(py, cycle, N))?;
        ad.set_item("basin_points", a.basin_points)?;
        ad.set_item("fraction", a.fraction)?;
        attractors.append(ad)?;
    }
    let starts: Vec<f64> = grid.starts.iter().flatten().copied().collect();
    d.set_item("x", vec_array(py, grid.x))?;
    d.set_item("y", vec_array(py, grid.y))?;
    d.set_item("start", flat_array(py, starts, N))?;
    d.set_item("attractor", vec_array(py, ids))?;
    d.set_item("basin_label", kinds)?;
    d.set_item("attractors", attractors)?;
    d.set_item("not_settled", grid.basins.not_settled)?;
    d.set_item("unclassified", grid.basins.unclassified)?;
    d.set_item("failed", grid.basins.failed)?;
    d.set_item("elapsed_s", elapsed)?;
    d.set_item("jacobian", sys.jacobian())?;
    Ok(d)
}
