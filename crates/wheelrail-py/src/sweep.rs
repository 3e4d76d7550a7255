//! `sweep` from Python: one direction of a bifurcation sweep on the engine's rayon threads,
//! with the GIL released and Ctrl-C checked between points.

use crate::convert::{flat_array, no_panic, panic_error, param_error, rows_array, vec_array};
use crate::run::{motion_dict, spec_from};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use wheelrail::Param;
use wheelrail::analysis::classify;
use wheelrail::analysis::sweep::{
    Cancelled, PointResult, SweepMode, SweepSpec, run_sweep_cancellable,
};

/// Columns of the per-point summary (`SUMMARY_COLUMNS` of the Python layer).
const SUMMARY_WIDTH: usize = 9;

/// How often the waiting thread looks for a signal (Ctrl-C) while a sweep runs.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs one sweep direction: `base` is a run specification (as for `simulate`), the points
/// are `points` values from `start` to `stop` of `param`, independent or a continuation in
/// `blocks` blocks, on `threads` worker threads (all cores when `None`). `ordinate` is the
/// column index in `[t, phase, x1, v1, x2, v2]` whose range the summary reports.
#[pyfunction]
#[pyo3(signature = (base, param, start, stop, points, follow, blocks, threads, ordinate, gate_cap=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_raw<'py>(
    py: Python<'py>,
    base: &Bound<'py, PyDict>,
    param: &str,
    start: f64,
    stop: f64,
    points: i64,
    follow: bool,
    blocks: i64,
    threads: Option<i64>,
    ordinate: usize,
    gate_cap: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut base = spec_from(base)?;
    base.sample_dt = None;
    let param = Param::parse(param).map_err(crate::convert::unknown_name)?;
    if points < 1 {
        return Err(PyValueError::new_err(format!(
            "invalid value {points} for `points`: must be >= 1"
        )));
    }
    // The library checks `blocks >= 1` for a continuation; independent runs ignore it.
    let blocks = usize::try_from(blocks).map_err(|_| {
        PyValueError::new_err(format!("invalid value {blocks} for `blocks`: must be >= 1"))
    })?;
    if ordinate > 5 {
        return Err(PyValueError::new_err(format!(
            "invalid ordinate column {ordinate}: must be in 0..=5"
        )));
    }
    let spec = SweepSpec {
        base,
        param,
        from: start,
        to: stop,
        points: points as usize,
        mode: if follow {
            SweepMode::Follow
        } else {
            SweepMode::Independent
        },
        blocks,
        // The convergence gate with a cap of `gate_cap` periods, as `wheelrail sweep --gate
        // --gate-cap N` runs it.
        analyses: wheelrail::analysis::sweep::PointAnalyses {
            convergence_gate: gate_cap.map(|cap| wheelrail::analysis::gate_run::GateOptions {
                cap,
                ..Default::default()
            }),
            ..Default::default()
        },
    };
    spec.validate().map_err(param_error)?;
    py.detach(|| spec.check_step_budget())
        .map_err(param_error)?;
    let (pool, threads) = worker_pool(threads)?;
    let started = Instant::now();
    let results = run_sweep_interruptible(py, &spec, &pool)?;
    let elapsed = started.elapsed().as_secs_f64();
    results_dict(py, &spec, &results, ordinate, threads, elapsed)
}

/// The library's worker pool of `threads` threads (all cores when `None`), and its size.
pub fn worker_pool(threads: Option<i64>) -> PyResult<(rayon::ThreadPool, usize)> {
    use wheelrail::analysis::pool::PoolError;
    wheelrail::analysis::pool::worker_pool(threads).map_err(|e| match e {
        PoolError::Threads(p) => param_error(p),
        start @ PoolError::Start { .. } => PyRuntimeError::new_err(start.to_string()),
    })
}

/// Runs the sweep on `pool` through [`run_interruptible`]: on Ctrl-C no new point starts.
fn run_sweep_interruptible(
    py: Python<'_>,
    spec: &SweepSpec,
    pool: &rayon::ThreadPool,
) -> PyResult<Vec<PointResult>> {
    let stop = AtomicBool::new(false);
    let r = run_interruptible(py, &stop, || {
        pool.install(|| run_sweep_cancellable(spec, &[], &|_| {}, &|| stop.load(Ordering::Relaxed)))
    })?;
    r.map_err(|Cancelled { finished, points }| {
        PyKeyboardInterrupt::new_err(format!(
            "sweep interrupted after {finished} of {points} points"
        ))
    })
}

/// Runs `job` on a helper thread while this thread waits with the GIL released, waking
/// every [`SIGNAL_POLL`] to let Python handle signals. On Ctrl-C (or any signal handler
/// that raises) `stop` is set, so that a job that watches it starts no new work; the work
/// already running finishes, and the signal's exception is raised. A panic in the job
/// becomes a `RuntimeError`.
pub fn run_interruptible<R: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    job: impl FnOnce() -> R + Send,
) -> PyResult<R> {
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        scope.spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(job));
            // The receiver lives until this thread is joined at the end of the scope.
            let _ = tx.send(r);
        });
        let mut rx = rx;
        loop {
            // The receiver moves into the closure and back: a `&Receiver` is not `Send`.
            let (back, received) = py.detach(move || {
                let r = rx.recv_timeout(SIGNAL_POLL);
                (rx, r)
            });
            rx = back;
            match received {
                Ok(Ok(result)) => return Ok(result),
                Ok(Err(payload)) => return Err(panic_error(payload)),
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(PyRuntimeError::new_err(
                        "internal error in wheelrail: the worker thread ended without a result",
                    ));
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        stop.store(true, Ordering::Relaxed);
                        // Wait for the running work to finish, then raise the signal's
                        // exception (KeyboardInterrupt for Ctrl-C).
                        let _ = py.detach(move || rx.recv().is_ok());
                        return Err(e);
                    }
                }
            }
        }
    })
}

/// The dictionary of a finished sweep direction (also for `wheelrail.distributed`).
pub(crate) fn results_dict<'py>(
    py: Python<'py>,
    spec: &SweepSpec,
    results: &[PointResult],
    ordinate: usize,
    threads: usize,
    elapsed: f64,
) -> PyResult<Bound<'py, PyDict>> {
    no_panic(|| {
        let n = results.len();
        let mut rows = Vec::new();
        let mut point_index = Vec::new();
        let mut summary = Vec::with_capacity(n * SUMMARY_WIDTH);
        let (mut starts, mut finals) = (Vec::with_capacity(4 * n), Vec::with_capacity(4 * n));
        let labels = PyList::empty(py);
        let qs = PyList::empty(py);
        let errors = PyList::empty(py);
        let motions = PyList::empty(py);
        // The convergence gate's columns (None / NaN where it did not run).
        let gated = PyList::empty(py);
        let convergence = PyList::empty(py);
        let mut modulus_max = Vec::with_capacity(n);
        let mut extensions = Vec::with_capacity(n);
        let mut steps = Vec::with_capacity(n);
        for (i, r) in results.iter().enumerate() {
            starts.extend_from_slice(&r.start);
            match r.outcome.as_ref().ok().and_then(|d| d.gate.as_ref()) {
                Some(g) => {
                    gated.append(g.verdict.label())?;
                    convergence.append(g.verdict.state())?;
                    modulus_max.push(g.verdict.modulus().unwrap_or(f64::NAN));
                    extensions.push(g.extensions as f64);
                }
                None => {
                    gated.append(py.None())?;
                    convergence.append(py.None())?;
                    modulus_max.push(f64::NAN);
                    extensions.push(f64::NAN);
                }
            }
            match &r.outcome {
                Ok(d) => {
                    for p in &d.section {
                        let row = p.row();
                        rows.push([r.value, row[0], row[1], row[2], row[3], row[4], row[5]]);
                        point_index.push(i as f64);
                    }
                    let per = d.periodicity;
                    let ord: Vec<f64> = d.section.iter().map(|p| p.row()[ordinate]).collect();
                    let (lo, hi) = ord
                        .iter()
                        .fold((f64::NAN, f64::NAN), |(a, b), &v| (a.min(v), b.max(v)));
                    summary.extend_from_slice(&[
                        r.value,
                        per.impacts_per_period,
                        per.p as f64,
                        per.n as f64,
                        per.mismatch.unwrap_or(f64::NAN),
                        lo,
                        hi,
                        d.contact_fraction,
                        d.transient_used as f64,
                    ]);
                    finals.extend_from_slice(&d.final_state);
                    labels.append(per.label.name())?;
                    qs.append(per.q())?;
                    errors.append(py.None())?;
                    motions.append(motion_dict(py, &classify(&per, None))?)?;
                    steps.push(d.stats.accepted_steps as f64);
                }
                Err(e) => {
                    summary.extend_from_slice(&[
                        r.value,
                        f64::NAN,
                        0.0,
                        0.0,
                        f64::NAN,
                        f64::NAN,
                        f64::NAN,
                        f64::NAN,
                        f64::NAN,
                    ]);
                    finals.extend_from_slice(&[f64::NAN; 4]);
                    labels.append("failed")?;
                    qs.append("failed")?;
                    errors.append(e.to_string())?;
                    motions.append(py.None())?;
                    steps.push(f64::NAN);
                }
            }
        }
        let d = PyDict::new(py);
        d.set_item("param", spec.param.name())?;
        d.set_item(
            "values",
            vec_array(py, results.iter().map(|r| r.value).collect()),
        )?;
        d.set_item("points", rows_array(py, rows))?;
        d.set_item("point_index", vec_array(py, point_index))?;
        d.set_item("summary", flat_array(py, summary, SUMMARY_WIDTH))?;
        d.set_item("start", flat_array(py, starts, 4))?;
        d.set_item("final_state", flat_array(py, finals, 4))?;
        d.set_item("accepted_steps", vec_array(py, steps))?;
        d.set_item("label", labels)?;
        d.set_item("q", qs)?;
        d.set_item("error", errors)?;
        d.set_item("motion", motions)?;
        d.set_item("gated_label", gated)?;
        d.set_item("convergence", convergence)?;
        d.set_item("modulus_max", vec_array(py, modulus_max))?;
        d.set_item("gate_extensions", vec_array(py, extensions))?;
        d.set_item("threads", threads)?;
        d.set_item("elapsed_s", elapsed)?;
        Ok(d)
    })
}
