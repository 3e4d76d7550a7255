//! A piecewise-smooth system given from Python, integrated by the library's event-locating
//! solver: a vector field per mode, switching surfaces, and what happens at a crossing
//! (record, switch mode, or reset the state).
//!
//! The vector field and the surfaces are either Python callables (called with the GIL
//! taken for each evaluation, so other Python threads run in between) or compiled C
//! functions given by address (numba `cfunc`s, ctypes, a shared library), called directly
//! with the GIL released. A hyperplane surface `normal · y = offset` needs no callback at
//! all. Crossings are rare, so their handler is always a Python callable.
//!
//! A Python exception inside a callback cannot unwind through the solver: the bridge keeps
//! the first one, makes the field non-finite so the solver stops, and raises that exception
//! at the boundary.

use crate::convert::{flat_array, integration_error, no_panic, param_error, vec_array};
use crate::run::stats_dict;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::{Arc, Mutex};
use wheelrail::integrate::{ActionKind, Crossing, Flow, Observer, Segment, SurfaceId};
use wheelrail::reference::ImpactOscillator;
use wheelrail::section::Recorder;
use wheelrail::system::{CrossingAction, CrossingDirection, PiecewiseSmooth, SurfaceGradient};
use wheelrail::{Solver, SolverOptions, Tolerances};

/// Largest state dimension a user system may have (the solver works on fixed-size arrays,
/// one instance per dimension: `user_analysis::SYSTEM_DIMS` lists them).
pub const MAX_DIM: usize = 40;

/// `void rhs(double t, const double *y, double *dy, int64_t mode, const double *params)`.
type CRhs = unsafe extern "C" fn(f64, *const f64, *mut f64, i64, *const f64);
/// `double g(double t, const double *y, const double *params)`.
type CSurface = unsafe extern "C" fn(f64, *const f64, *const f64) -> f64;

enum Rhs {
    Python(Py<PyAny>),
    C(CRhs),
}

/// A user-supplied Jacobian ∂f/∂y: a Python callable `jac(t, y, mode, params)` returning
/// N×N numbers (rows, or flat row-major), or a C function of the vector field's signature
/// writing N·N values row-major.
enum Jacobian {
    Python(Py<PyAny>),
    C(CRhs),
}

enum Surface {
    Plane { normal: Vec<f64>, offset: f64 },
    Python(Py<PyAny>),
    C(CSurface),
}

enum InitialMode {
    Fixed(i64),
    Python(Py<PyAny>),
}

/// A piecewise-smooth system defined in Python (see the `wheelrail.System` class, which
/// builds it and documents the callback signatures).
#[pyclass(frozen, module = "wheelrail._wheelrail")]
pub struct NativeSystem {
    dim: usize,
    rhs: Rhs,
    surfaces: Vec<Surface>,
    on_crossing: Option<Py<PyAny>>,
    initial_mode: InitialMode,
    params: Vec<f64>,
    /// The name of each parameter (for errors and results).
    pub(crate) param_names: Vec<String>,
    /// The parameters that are the forcing frequency ω and (optionally) its phase τ at
    /// t = 0: what makes the system `Forced` (stroboscopic maps, shooting, continuation).
    pub(crate) forcing: Option<(usize, Option<usize>)>,
    jacobian: Option<Jacobian>,
    /// The surface and direction whose crossings count as impacts (the p of q = p/n).
    pub(crate) impact_surface: Option<(usize, CrossingDirection)>,
}

/// Reads an address given as an int (a C function pointer); `None` for anything else.
fn c_address(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    if obj.is_callable() {
        return Ok(None);
    }
    let addr: usize = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "expected a Python callable or the address (int) of a C function, got {}",
            obj.get_type().name().map_or("?".into(), |n| n.to_string())
        ))
    })?;
    if addr == 0 {
        return Err(PyValueError::new_err(
            "a C function address must not be 0 (NULL)",
        ));
    }
    Ok(Some(addr))
}

#[pymethods]
impl NativeSystem {
    /// Builds the system; `surfaces` is a list of `("plane", normal, offset)`,
    /// `("python", callable)` or `("c", address)` entries; `param_names` names `params`
    /// (default `p0, p1, …`), `forcing` and `phase` are the indices of ω and τ among them,
    /// `jacobian` a callable or C address, `impact_surface` `(k, "rising" | "falling")`.
    #[new]
    #[pyo3(signature = (dim, rhs, surfaces, on_crossing, initial_mode, params, param_names = None, forcing = None, phase = None, jacobian = None, impact_surface = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        dim: usize,
        rhs: &Bound<'_, PyAny>,
        surfaces: Vec<Bound<'_, PyTuple>>,
        on_crossing: Option<Bound<'_, PyAny>>,
        initial_mode: &Bound<'_, PyAny>,
        params: Vec<f64>,
        param_names: Option<Vec<String>>,
        forcing: Option<usize>,
        phase: Option<usize>,
        jacobian: Option<Bound<'_, PyAny>>,
        impact_surface: Option<(usize, String)>,
    ) -> PyResult<Self> {
        if !crate::user_analysis::SYSTEM_DIMS.contains(&dim) {
            return Err(crate::user_analysis::dim_error(dim));
        }
        let rhs = match c_address(rhs)? {
            // SAFETY: the caller promises the address is a C function of the documented
            // signature (the Python layer checks numba signatures); this is the raw
            // function-pointer contract of ctypes and numba.
            Some(a) => Rhs::C(unsafe { std::mem::transmute::<usize, CRhs>(a) }),
            None => Rhs::Python(rhs.clone().unbind()),
        };
        let mut surfs = Vec::with_capacity(surfaces.len());
        for (k, s) in surfaces.iter().enumerate() {
            let kind: String = s.get_item(0)?.extract()?;
            surfs.push(match kind.as_str() {
                "plane" => {
                    let normal: Vec<f64> = s.get_item(1)?.extract()?;
                    let offset: f64 = s.get_item(2)?.extract()?;
                    if normal.len() != dim {
                        return Err(PyValueError::new_err(format!(
                            "surface {k}: the plane normal has {} components; the state has {dim}",
                            normal.len()
                        )));
                    }
                    if normal.iter().chain([&offset]).any(|v| !v.is_finite())
                        || normal.iter().all(|v| *v == 0.0)
                    {
                        return Err(PyValueError::new_err(format!(
                            "surface {k}: the plane needs a finite, non-zero normal and a finite offset"
                        )));
                    }
                    Surface::Plane { normal, offset }
                }
                "python" => Surface::Python(s.get_item(1)?.unbind()),
                "c" => {
                    let a = c_address(&s.get_item(1)?)?.ok_or_else(|| {
                        PyTypeError::new_err(format!("surface {k}: expected a C address"))
                    })?;
                    // SAFETY: as for the vector field above.
                    Surface::C(unsafe { std::mem::transmute::<usize, CSurface>(a) })
                }
                other => {
                    return Err(PyValueError::new_err(format!(
                        "surface {k}: unknown kind `{other}`; known: plane, python, c"
                    )));
                }
            });
        }
        let initial_mode = if initial_mode.is_callable() {
            InitialMode::Python(initial_mode.clone().unbind())
        } else {
            InitialMode::Fixed(initial_mode.extract().map_err(|_| {
                PyTypeError::new_err("initial_mode must be an int or a callable (t, y) -> int")
            })?)
        };
        if let Some(i) = params.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "invalid value {} for `params[{i}]`: must be a finite number",
                params[i]
            )));
        }
        let param_names = match param_names {
            Some(names) if names.len() != params.len() => {
                return Err(PyValueError::new_err(format!(
                    "`param_names` has {} names; there are {} parameters",
                    names.len(),
                    params.len()
                )));
            }
            Some(names) => names,
            None => (0..params.len()).map(|i| format!("p{i}")).collect(),
        };
        let index = |what: &str, i: Option<usize>| -> PyResult<Option<usize>> {
            match i {
                Some(i) if i >= params.len() => Err(PyValueError::new_err(format!(
                    "invalid value {i} for `{what}`: a parameter index, must be < {}",
                    params.len()
                ))),
                other => Ok(other),
            }
        };
        let omega = index("forcing", forcing)?;
        let tau = index("phase", phase)?;
        if omega.is_none() && tau.is_some() {
            return Err(PyValueError::new_err(
                "`phase` needs `forcing` (the parameter that is the forcing frequency ω)",
            ));
        }
        if let Some(i) = omega {
            wheelrail::error::check_positive(&param_names[i], params[i]).map_err(param_error)?;
        }
        let jacobian = match jacobian {
            None => None,
            Some(j) => Some(match c_address(&j)? {
                // SAFETY: as for the vector field: the Python layer checks numba signatures.
                Some(a) => Jacobian::C(unsafe { std::mem::transmute::<usize, CRhs>(a) }),
                None => Jacobian::Python(j.unbind()),
            }),
        };
        let impact_surface = match impact_surface {
            None => None,
            Some((k, _)) if k >= surfs.len() => {
                return Err(PyValueError::new_err(format!(
                    "invalid value {k} for `impact_surface`: a surface index, must be < {}",
                    surfs.len()
                )));
            }
            Some((k, d)) => Some((
                k,
                match d.as_str() {
                    "rising" => CrossingDirection::Rising,
                    "falling" => CrossingDirection::Falling,
                    other => {
                        return Err(PyValueError::new_err(format!(
                            "unknown direction `{other}` of `impact_surface`; known: rising, falling"
                        )));
                    }
                },
            )),
        };
        Ok(NativeSystem {
            dim,
            rhs,
            surfaces: surfs,
            on_crossing: on_crossing.map(Bound::unbind),
            initial_mode,
            params,
            param_names,
            forcing: omega.map(|w| (w, tau)),
            jacobian,
            impact_surface,
        })
    }

    /// State dimension.
    #[getter]
    pub(crate) fn dim(&self) -> usize {
        self.dim
    }

    /// Number of switching surfaces.
    #[getter]
    fn surface_count(&self) -> usize {
        self.surfaces.len()
    }

    /// Which Jacobian ∂f/∂y the analyses use: `"user"` or the central differences of
    /// `PiecewiseSmooth::jacobian`.
    #[getter]
    pub(crate) fn jacobian(&self) -> &'static str {
        match self.jacobian {
            Some(_) => "user",
            None => CENTRAL_DIFFERENCES,
        }
    }

    /// Whether every evaluation in the step loop is compiled (no Python call per step).
    #[getter]
    fn compiled(&self) -> bool {
        matches!(self.rhs, Rhs::C(_))
            && self
                .surfaces
                .iter()
                .all(|s| !matches!(s, Surface::Python(_)))
    }

    /// Integrates from `(t0, y0)` to `t_end`; see `wheelrail.System.integrate`.
    #[pyo3(signature = (y0, t0, t_end, options, dt, record_from, forcing, strobe_phase))]
    #[allow(clippy::too_many_arguments)]
    fn integrate<'py>(
        &self,
        py: Python<'py>,
        y0: Vec<f64>,
        t0: f64,
        t_end: f64,
        options: &Bound<'py, PyDict>,
        dt: Option<f64>,
        record_from: Option<f64>,
        forcing: Option<(f64, f64)>,
        strobe_phase: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if y0.len() != self.dim {
            return Err(PyValueError::new_err(format!(
                "y0 has {} components; the system has dim = {}",
                y0.len(),
                self.dim
            )));
        }
        let job = Job::new(options, t0, t_end, dt, record_from, forcing, strobe_phase)?;
        macro_rules! run_dim {
            ($($n:literal)*) => {
                match self.dim {
                    $($n => {
                        let bridge = Bridge::<$n>::new(self);
                        let y: [f64; $n] = y0.as_slice().try_into().expect("checked length");
                        let out = py.detach(|| no_panic(|| job.run(&bridge, y)));
                        bridge.raise()?;
                        out?.into_dict(py)
                    })*
                    _ => unreachable!("dim checked in new"),
                }
            };
        }
        run_dim!(1 2 3 4 5 6 7 8 12 20 40)
    }
}

/// What `NativeSystem::jacobian` says without a user Jacobian: the rule of the core's
/// default `PiecewiseSmooth::jacobian` (`system::central_step`).
pub(crate) const CENTRAL_DIFFERENCES: &str = "central differences, step ε^(1/3)·max(|x|,1)";

/// The system as the solver sees it, for one state size `N`, with its parameter values
/// (a copy per `Forced::with_param`) and the first Python error raised in a callback
/// (shared by the copies).
#[derive(Clone)]
pub(crate) struct Bridge<'a, const N: usize> {
    pub(crate) sys: &'a NativeSystem,
    pub(crate) params: Vec<f64>,
    error: Arc<Mutex<Option<PyErr>>>,
}

impl<'a, const N: usize> Bridge<'a, N> {
    pub(crate) fn new(sys: &'a NativeSystem) -> Self {
        Bridge {
            sys,
            params: sys.params.clone(),
            error: Arc::new(Mutex::new(None)),
        }
    }

    /// The first Python exception raised in a callback, if any.
    pub(crate) fn raise(&self) -> PyResult<()> {
        let taken = match self.error.lock() {
            Ok(mut slot) => slot.take(),
            Err(p) => p.into_inner().take(),
        };
        taken.map_or(Ok(()), Err)
    }

    fn failed(&self) -> bool {
        self.error.lock().map_or(true, |e| e.is_some())
    }

    fn keep(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
    }

    fn call_py<T>(&self, f: impl FnOnce(Python<'_>) -> PyResult<T>) -> Option<T> {
        if self.failed() {
            return None;
        }
        match Python::attach(f) {
            Ok(v) => Some(v),
            Err(e) => {
                self.keep(e);
                None
            }
        }
    }
}

/// A Python sequence of exactly `N` floats.
fn extract_state<const N: usize>(v: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    let list: Vec<f64> = v.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{what} must return a sequence of {N} floats, got {v}"
        ))
    })?;
    list.as_slice().try_into().map_err(|_| {
        PyValueError::new_err(format!(
            "{what} must return {N} values (the state dimension), got {}",
            list.len()
        ))
    })
}

impl<const N: usize> PiecewiseSmooth<N> for Bridge<'_, N> {
    type Mode = i64;

    fn initial_mode(&self, t: f64, y: &[f64; N]) -> i64 {
        match &self.sys.initial_mode {
            InitialMode::Fixed(m) => *m,
            InitialMode::Python(f) => self
                .call_py(|py| f.bind(py).call1((t, y.to_vec()))?.extract())
                .unwrap_or(0),
        }
    }

    fn rhs(&self, mode: i64, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        match &self.sys.rhs {
            // SAFETY: `y` and `dy` hold N values and `params` its length, as the signature
            // documents; the function comes from the user (see `NativeSystem::new`).
            Rhs::C(f) => unsafe {
                f(t, y.as_ptr(), dy.as_mut_ptr(), mode, self.params.as_ptr());
            },
            Rhs::Python(f) => {
                let r = self.call_py(|py| {
                    let v = f.bind(py).call1((
                        t,
                        PyTuple::new(py, y)?,
                        mode,
                        self.params_tuple(py)?,
                    ))?;
                    extract_state::<N>(&v, "rhs")
                });
                *dy = r.unwrap_or([f64::NAN; N]);
            }
        }
    }

    fn surface_count(&self) -> usize {
        self.sys.surfaces.len()
    }

    fn surface_value(&self, k: usize, t: f64, y: &[f64; N]) -> f64 {
        match &self.sys.surfaces[k] {
            Surface::Plane { normal, offset } => {
                normal.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() - offset
            }
            // SAFETY: as for the C vector field.
            Surface::C(g) => unsafe { g(t, y.as_ptr(), self.params.as_ptr()) },
            Surface::Python(g) => self
                .call_py(|py| {
                    g.bind(py)
                        .call1((t, PyTuple::new(py, y)?, self.params_tuple(py)?))?
                        .extract::<f64>()
                })
                .unwrap_or(f64::NAN),
        }
    }

    fn surface_rate(&self, k: usize, t: f64, y: &[f64; N], dy: &[f64; N]) -> f64 {
        match &self.sys.surfaces[k] {
            Surface::Plane { normal, .. } => normal.iter().zip(dy).map(|(a, b)| a * b).sum(),
            // ∂g/∂t + ∇g · y' from central differences of the surface function.
            _ => {
                let g: SurfaceGradient<N> = self.surface_gradient(k, t, y);
                g.dt + g.dy.iter().zip(dy).map(|(a, b)| a * b).sum::<f64>()
            }
        }
    }

    fn on_crossing(
        &self,
        k: usize,
        direction: CrossingDirection,
        mode: i64,
        t: f64,
        y: &[f64; N],
    ) -> CrossingAction<i64, N> {
        let Some(handler) = &self.sys.on_crossing else {
            return CrossingAction::Record;
        };
        let dir = match direction {
            CrossingDirection::Rising => "rising",
            CrossingDirection::Falling => "falling",
        };
        self.call_py(|py| {
            let r = handler.bind(py).call1((
                k,
                dir,
                mode,
                t,
                PyTuple::new(py, y)?,
                self.params_tuple(py)?,
            ))?;
            crossing_action::<N>(&r)
        })
        // After an error the field is NaN and the solver stops; recording is harmless.
        .unwrap_or(CrossingAction::Record)
    }

    fn jacobian(&self, mode: i64, t: f64, y: &[f64; N], jac: &mut [[f64; N]; N]) {
        match &self.sys.jacobian {
            None => CoreDefault(self).jacobian(mode, t, y, jac),
            // SAFETY: `jac` is N·N contiguous f64 (an array of arrays), as documented.
            Some(Jacobian::C(f)) => unsafe {
                f(
                    t,
                    y.as_ptr(),
                    jac.as_mut_ptr().cast::<f64>(),
                    mode,
                    self.params.as_ptr(),
                );
            },
            Some(Jacobian::Python(f)) => {
                let r = self.call_py(|py| {
                    let v = f.bind(py).call1((
                        t,
                        PyTuple::new(py, y)?,
                        mode,
                        self.params_tuple(py)?,
                    ))?;
                    extract_matrix::<N>(&v)
                });
                *jac = r.unwrap_or([[f64::NAN; N]; N]);
            }
        }
    }
}

/// The bridge's vector field alone, so that its `jacobian` is the core's default central
/// difference (`PiecewiseSmooth::jacobian`) rather than a copy of it.
struct CoreDefault<'b, 'a, const N: usize>(&'b Bridge<'a, N>);

impl<const N: usize> PiecewiseSmooth<N> for CoreDefault<'_, '_, N> {
    type Mode = i64;

    fn initial_mode(&self, t: f64, y: &[f64; N]) -> i64 {
        self.0.initial_mode(t, y)
    }

    fn rhs(&self, mode: i64, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.0.rhs(mode, t, y, dy);
    }
}

/// An N×N matrix from a callback: N rows of N numbers, or N·N numbers row-major.
fn extract_matrix<const N: usize>(v: &Bound<'_, PyAny>) -> PyResult<[[f64; N]; N]> {
    let flat: Vec<f64> = match v.extract::<Vec<Vec<f64>>>() {
        Ok(rows) if rows.len() == N && rows.iter().all(|r| r.len() == N) => {
            rows.into_iter().flatten().collect()
        }
        Ok(rows) => {
            return Err(PyValueError::new_err(format!(
                "jacobian must return {N}×{N} values, got {} rows",
                rows.len()
            )));
        }
        Err(_) => v.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "jacobian must return {N} rows of {N} floats (or {} floats), got {v}",
                N * N
            ))
        })?,
    };
    if flat.len() != N * N {
        return Err(PyValueError::new_err(format!(
            "jacobian must return {} values ({N}×{N}), got {}",
            N * N,
            flat.len()
        )));
    }
    Ok(std::array::from_fn(|i| {
        std::array::from_fn(|j| flat[i * N + j])
    }))
}

impl<const N: usize> Bridge<'_, N> {
    fn params_tuple<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, &self.params)
    }
}

/// `None` → record; `m` → switch to mode m; `(m, state)` → reset to `state` in mode m.
fn crossing_action<const N: usize>(r: &Bound<'_, PyAny>) -> PyResult<CrossingAction<i64, N>> {
    if r.is_none() {
        return Ok(CrossingAction::Record);
    }
    if let Ok(mode) = r.extract::<i64>() {
        return Ok(CrossingAction::Switch(mode));
    }
    if let Ok((mode, state)) = r.extract::<(i64, Bound<'_, PyAny>)>() {
        let state = extract_state::<N>(&state, "on_crossing's reset state")?;
        return Ok(CrossingAction::Reset { mode, state });
    }
    Err(PyTypeError::new_err(format!(
        "on_crossing must return None (record), a mode (switch) or (mode, state) (reset), got {r}"
    )))
}

/// A mode as a number, for the crossing table.
trait ModeId: Copy + PartialEq {
    fn id(self) -> f64;
}

impl ModeId for i64 {
    fn id(self) -> f64 {
        self as f64
    }
}

impl ModeId for () {
    fn id(self) -> f64 {
        0.0
    }
}

/// One integration: solver options, the window and the sampling.
struct Job {
    options: SolverOptions,
    t0: f64,
    t_end: f64,
    dt: Option<f64>,
    record_from: f64,
    forcing: Option<(f64, f64)>,
    strobe_phase: Option<f64>,
}

/// Solver options from `{method, rtol, atol, max_steps, interior_samples}`, checked.
pub(crate) fn solver_options(options: &Bound<'_, PyDict>) -> PyResult<SolverOptions> {
    use crate::convert::item;
    let method = crate::run::method_from(&item::<String>(options, "method")?)?;
    let options = SolverOptions {
        method,
        tol: Tolerances::new(item(options, "rtol")?, item(options, "atol")?)
            .map_err(param_error)?,
        max_steps: item(options, "max_steps")?,
        interior_samples: item(options, "interior_samples")?,
        ..SolverOptions::default()
    };
    options.validate().map_err(param_error)?;
    Ok(options)
}

impl Job {
    fn new(
        options: &Bound<'_, PyDict>,
        t0: f64,
        t_end: f64,
        dt: Option<f64>,
        record_from: Option<f64>,
        forcing: Option<(f64, f64)>,
        strobe_phase: Option<f64>,
    ) -> PyResult<Job> {
        let options = solver_options(options)?;
        let finite = |name: &str, v: f64| wheelrail::error::check_finite(name, v);
        finite("t0", t0).map_err(param_error)?;
        finite("t_end", t_end).map_err(param_error)?;
        if t_end < t0 {
            return Err(PyValueError::new_err(format!(
                "invalid value {t_end} for `t_end`: must be >= t0 = {t0}"
            )));
        }
        let record_from = record_from.unwrap_or(t0);
        finite("record_from", record_from).map_err(param_error)?;
        if let Some(dt) = dt {
            wheelrail::error::check_positive("dt", dt).map_err(param_error)?;
            let n = (t_end - record_from) / dt;
            if n > 5e7 {
                return Err(PyValueError::new_err(format!(
                    "invalid value {dt} for `dt`: gives {n:.3e} samples; at most 5e7 are allowed"
                )));
            }
        }
        if let Some((omega, tau)) = forcing {
            wheelrail::error::check_positive("forcing omega", omega).map_err(param_error)?;
            finite("forcing tau", tau).map_err(param_error)?;
        }
        Ok(Job {
            options,
            t0,
            t_end,
            dt,
            record_from,
            forcing,
            strobe_phase,
        })
    }

    fn run<S, const N: usize>(&self, sys: &S, y0: [f64; N]) -> PyResult<Integrated>
    where
        S: PiecewiseSmooth<N>,
        S::Mode: ModeId,
    {
        let mut solver = Solver::new(sys, self.t0, y0, self.options).map_err(integration_error)?;
        let (omega, tau) = self.forcing.unwrap_or((1.0, 0.0));
        let mut rec = Recorder::<N, S::Mode>::new(omega, tau, self.record_from)
            .with_strobe_phase(self.strobe_phase.unwrap_or(tau));
        if let Some(dt) = self.dt {
            rec = rec.with_samples(dt);
        }
        let mut obs = Collect {
            rec,
            record_from: self.record_from,
            crossings: Vec::new(),
        };
        solver
            .integrate_to(self.t_end, &mut obs)
            .map_err(integration_error)?;
        let mut samples = Vec::with_capacity(obs.rec.samples.len() * (N + 1));
        for (t, y) in &obs.rec.samples {
            samples.push(*t);
            samples.extend_from_slice(y);
        }
        let mut strobe = Vec::new();
        if self.forcing.is_some() {
            for p in &obs.rec.strobe {
                strobe.push(p.t);
                strobe.extend_from_slice(&p.state);
            }
        }
        Ok(Integrated {
            dim: N,
            samples,
            strobe,
            crossings: obs.crossings,
            final_time: solver.time(),
            final_state: solver.state().to_vec(),
            final_mode: solver.mode().id(),
            stats: solver.stats(),
        })
    }
}

/// The library's recorder for samples and stroboscopic points, and every crossing.
struct Collect<const N: usize, M> {
    rec: Recorder<N, M>,
    record_from: f64,
    /// Rows `t, surface, direction (+1/−1), mode before, mode after, action (0 record,
    /// 1 switch, 2 reset), state before (N), state after (N)`.
    crossings: Vec<f64>,
}

impl<const N: usize, M: ModeId> Observer<N, M> for Collect<N, M> {
    fn on_segment(&mut self, seg: &Segment<'_, N, M>) {
        self.rec.on_segment(seg);
    }

    fn on_crossing(&mut self, c: &Crossing<N, M>) -> Flow {
        if c.t >= self.record_from {
            let k = match c.surface {
                SurfaceId::System(k) | SurfaceId::Watch(k) => k as f64,
            };
            let dir = match c.direction {
                CrossingDirection::Rising => 1.0,
                CrossingDirection::Falling => -1.0,
            };
            let action = match c.action {
                ActionKind::Record => 0.0,
                ActionKind::Switch => 1.0,
                ActionKind::Reset => 2.0,
            };
            self.crossings.extend_from_slice(&[
                c.t,
                k,
                dir,
                c.mode_before.id(),
                c.mode_after.id(),
                action,
            ]);
            self.crossings.extend_from_slice(&c.state_before);
            self.crossings.extend_from_slice(&c.state_after);
        }
        Flow::Continue
    }
}

/// The results of one integration, before conversion.
struct Integrated {
    dim: usize,
    samples: Vec<f64>,
    strobe: Vec<f64>,
    crossings: Vec<f64>,
    final_time: f64,
    final_state: Vec<f64>,
    final_mode: f64,
    stats: wheelrail::integrate::Stats,
}

impl Integrated {
    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let n = self.dim;
        let d = PyDict::new(py);
        d.set_item("samples", flat_array(py, self.samples, n + 1))?;
        d.set_item("strobe", flat_array(py, self.strobe, n + 1))?;
        d.set_item("crossings", flat_array(py, self.crossings, 6 + 2 * n))?;
        d.set_item("final_time", self.final_time)?;
        d.set_item("final_state", vec_array(py, self.final_state))?;
        d.set_item("final_mode", self.final_mode as i64)?;
        d.set_item("stats", stats_dict(py, &self.stats)?)?;
        Ok(d)
    }
}

/// The library's own linear impact oscillator (`wheelrail::reference::ImpactOscillator`:
/// x'' + c x' + k x = A cos ωt, rigid stop at x = d, restitution r), integrated like a user
/// system: the native baseline of the user-system benchmark and tests.
#[pyfunction]
#[pyo3(signature = (c, k, amplitude, omega, stop, restitution, y0, t0, t_end, options, dt, record_from, forcing, strobe_phase))]
#[allow(clippy::too_many_arguments)]
pub fn reference_impact_oscillator<'py>(
    py: Python<'py>,
    c: f64,
    k: f64,
    amplitude: f64,
    omega: f64,
    stop: f64,
    restitution: f64,
    y0: [f64; 2],
    t0: f64,
    t_end: f64,
    options: &Bound<'py, PyDict>,
    dt: Option<f64>,
    record_from: Option<f64>,
    forcing: Option<(f64, f64)>,
    strobe_phase: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = ImpactOscillator {
        c,
        k,
        amplitude,
        omega,
        stop,
        restitution,
    };
    let job = Job::new(options, t0, t_end, dt, record_from, forcing, strobe_phase)?;
    let out = py.detach(|| no_panic(|| job.run(&sys, y0)))?;
    out.into_dict(py)
}
