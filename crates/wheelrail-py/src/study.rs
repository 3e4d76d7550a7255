//! The paper study from Python: `wheelrail_study::run_study` on the engine's threads with
//! the GIL released (Ctrl-C stops its sweeps), its report as JSON, which the package turns
//! into Python data, and as the Markdown of `wheelrail reproduce`'s REPORT.md.

use crate::convert::{no_panic, param_error};
use crate::model::{contact_from, params_from};
use crate::run::method_from;
use crate::sweep::{run_interruptible, worker_pool};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use wheelrail::Tolerances;
use wheelrail::analysis::sweep::{PointResult, SweepSpec, run_sweep_cancellable};
use wheelrail_study::{
    ModelSetup, RenderContext, Rules, StudyError, StudyHooks, StudyOptions, StudySettings,
    render_markdown, run_study,
};

/// Runs the study's sweeps in memory, each stopping (with an error) once `stop` is set.
struct Stoppable<'a> {
    stop: &'a AtomicBool,
}

impl StudyHooks for Stoppable<'_> {
    fn sweep(&self, name: &str, spec: &SweepSpec) -> Result<Vec<PointResult>, StudyError> {
        run_sweep_cancellable(spec, &[], &|_| {}, &|| self.stop.load(Ordering::Relaxed)).map_err(
            |c| StudyError::Sweep {
                name: name.to_string(),
                source: Box::new(c),
            },
        )
    }
}

/// Runs the paper study (the `paper` preset with `params` in force, as
/// `wheelrail reproduce --set ...`) and returns `(report_json, markdown, elapsed_s,
/// threads)`: the [`wheelrail_study::StudyReport`] (every claim with its evidence and
/// verdict) and the report text. No files are written.
#[pyfunction]
#[pyo3(signature = (params, contact, method, rtol, atol, quick, threads))]
#[allow(clippy::too_many_arguments)]
pub fn reproduce_raw(
    py: Python<'_>,
    params: &Bound<'_, PyDict>,
    contact: &str,
    method: &str,
    rtol: f64,
    atol: f64,
    quick: bool,
    threads: Option<i64>,
) -> PyResult<(String, String, f64, usize)> {
    let options = StudyOptions {
        model: ModelSetup {
            params: params_from(params)?,
            contact: contact_from(contact)?,
            method: method_from(method)?,
            tol: Tolerances::new(rtol, atol).map_err(param_error)?,
        },
        settings: if quick {
            StudySettings::quick()
        } else {
            StudySettings::full()
        },
        rules: Rules::default(),
    };
    let (pool, threads) = worker_pool(threads)?;
    let stop = AtomicBool::new(false);
    let started = Instant::now();
    let outcome = run_interruptible(py, &stop, || {
        pool.install(|| run_study(&options, &Stoppable { stop: &stop }))
    })?;
    let outcome = outcome.map_err(|e| match e {
        StudyError::Param(p) => param_error(p),
        StudyError::Sweep { .. } if stop.load(Ordering::Relaxed) => {
            PyKeyboardInterrupt::new_err(format!("reproduce interrupted: {e}"))
        }
        other => PyRuntimeError::new_err(other.to_string()),
    })?;
    let elapsed = started.elapsed().as_secs_f64();
    no_panic(|| {
        let json = serde_json::to_string(&outcome.report)
            .map_err(|e| PyValueError::new_err(format!("cannot encode the report: {e}")))?;
        let markdown = render_markdown(
            &outcome.report,
            &RenderContext {
                command: format!(
                    "wheelrail.reproduce(quick={})",
                    if quick { "True" } else { "False" }
                ),
                elapsed_s: elapsed,
                threads,
                files: Vec::new(),
                skipped: Vec::new(),
                sensitivity: None,
            },
        );
        Ok((json, markdown, elapsed, threads))
    })
}
