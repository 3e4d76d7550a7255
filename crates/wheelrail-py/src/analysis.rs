//! Analyses from Python: the full Lyapunov spectrum with its Liouville check
//! (`analysis::lyapunov_spectrum`) and the 0-1 test for chaos (`analysis::zero_one`).

use crate::convert::{integration_error, no_panic, param_error, vec_array};
use crate::run::{motion_dict, periodicity_dict, spec_from};
use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wheelrail::analysis::classify;
use wheelrail::analysis::lyapunov_spectrum::{
    LyapunovSpectrum, SPECTRUM_ERROR_CONTROL, SpectrumOptions, lyapunov_spectrum,
};
use wheelrail::analysis::run_summary::LYAPUNOV_SETTLE_PERIODS;
use wheelrail::analysis::zero_one::{ZeroOneOptions, zero_one_test};
use wheelrail::model::WheelRail;
use wheelrail::run::simulate;
use wheelrail::tangent::{TangentErrorControl, TangentOptions};

/// The library's defaults of the analyses: the settling periods of a Lyapunov estimate
/// after a run, and the 0-1 test's frequency count and seed.
#[pyfunction]
pub fn analysis_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let z = ZeroOneOptions::default();
    let d = PyDict::new(py);
    d.set_item("lyapunov_settle_periods", LYAPUNOV_SETTLE_PERIODS)?;
    d.set_item("zero_one_frequencies", z.frequencies)?;
    d.set_item("zero_one_seed", z.seed)?;
    d.set_item("grazing_tol", TangentOptions::default().grazing_tol)?;
    d.set_item("spectrum_error_control", SPECTRUM_ERROR_CONTROL.name())?;
    Ok(d)
}

/// The Lyapunov spectrum of the wheel-rail model by tangent dynamics, re-orthonormalised
/// every forcing period, over `periods` periods after `settle_periods`. It starts at t = 0
/// (phase τ) from `start_state`, or, when that is `None`, from the final state of the run
/// of `spec` (which ends after whole forcing periods, as `lyapunov_after_run` does for λ1);
/// then the motion class of the run is the library's rule applied to the run's
/// periodicity and λ1 of the spectrum.
#[pyfunction]
#[pyo3(signature = (spec, start_state, periods, settle_periods, grazing_tol, error_control))]
pub fn lyapunov_spectrum_raw<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyDict>,
    start_state: Option<[f64; 4]>,
    periods: u64,
    settle_periods: u64,
    grazing_tol: f64,
    error_control: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = spec_from(spec)?;
    let control = error_control_from(error_control)?;
    let mut opts = SpectrumOptions::new(spec.params.forcing_period(), periods, settle_periods);
    opts.tangent.grazing_tol = grazing_tol;
    opts.tangent.error_control = control;
    if periods < 2 {
        return Err(PyValueError::new_err(format!(
            "invalid value {periods} for `periods`: must be >= 2"
        )));
    }
    opts.validate().map_err(param_error)?;
    let (spectrum, run, start) = py.detach(|| {
        no_panic(|| {
            let sys = WheelRail::new(spec.params, spec.contact).map_err(param_error)?;
            let (start, run) = match start_state {
                Some(s) => (s, None),
                None => {
                    let out = simulate(&spec).map_err(integration_error)?;
                    (out.final_state, Some(out.periodicity))
                }
            };
            let spectrum = lyapunov_spectrum(&sys, 0.0, start, spec.solver, &opts)
                .map_err(integration_error)?;
            Ok((spectrum, run, start))
        })
    })?;
    let d = spectrum_dict(py, &spectrum)?;
    d.set_item("error_control", control.name())?;
    d.set_item("start_state", vec_array(py, start.to_vec()))?;
    match run {
        Some(per) => {
            d.set_item("periodicity", periodicity_dict(py, &per)?)?;
            d.set_item(
                "motion",
                motion_dict(py, &classify(&per, spectrum.evidence.first()))?,
            )?;
        }
        None => {
            d.set_item("periodicity", py.None())?;
            d.set_item("motion", py.None())?;
        }
    }
    Ok(d)
}

/// The tangent step control named `name`, or a `ValueError` listing the names.
pub(crate) fn error_control_from(name: &str) -> PyResult<TangentErrorControl> {
    TangentErrorControl::parse(name).ok_or_else(|| {
        let names: Vec<&str> = TangentErrorControl::ALL.iter().map(|c| c.name()).collect();
        PyValueError::new_err(format!(
            "invalid value `{name}` for `error_control`: one of {}",
            names.join(", ")
        ))
    })
}

/// A spectrum as a dictionary (exponents, their evidence and the Liouville check).
pub(crate) fn spectrum_dict<'py>(
    py: Python<'py>,
    s: &LyapunovSpectrum,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let e = &s.evidence;
    d.set_item("exponents", vec_array(py, s.exponents.clone()))?;
    d.set_item(
        "standard_errors",
        vec_array(py, e.iter().map(|e| e.standard_error).collect()),
    )?;
    d.set_item("drifts", vec_array(py, e.iter().map(|e| e.drift).collect()))?;
    d.set_item(
        "bounds",
        vec_array(py, e.iter().map(|e| e.bound()).collect()),
    )?;
    d.set_item("time", s.time)?;
    d.set_item("trace_average", s.trace_average)?;
    d.set_item("saltation_rate", s.saltation_rate)?;
    d.set_item("crossings", s.crossings)?;
    d.set_item("sum", s.sum())?;
    d.set_item("liouville_sum", s.liouville_sum())?;
    d.set_item("kaplan_yorke_dimension", s.kaplan_yorke_dimension())?;
    d.set_item("rhs_evals", s.stats.rhs_evals)?;
    Ok(d)
}

/// The 0-1 test for chaos on a series sampled at equal intervals: `(K, K_min, K_max,
/// samples)`.
#[pyfunction]
#[pyo3(signature = (series, frequencies, seed))]
pub fn zero_one_raw(
    py: Python<'_>,
    series: PyReadonlyArray1<'_, f64>,
    frequencies: usize,
    seed: u64,
) -> PyResult<(f64, f64, f64, usize)> {
    let phi = series.as_slice()?.to_vec();
    let opts = ZeroOneOptions { frequencies, seed };
    let r = py.detach(|| no_panic(|| zero_one_test(&phi, &opts).map_err(param_error)))?;
    Ok((r.k, r.k_range.0, r.k_range.1, r.samples))
}
