//! Two-parameter curves of a user system's located bifurcations: a fold, period-doubling or
//! Neimark-Sacker point that `wheelrail.System.continuation` located is continued in a
//! second parameter by the core's `stability::continue_bifurcation`, as
//! `wheelrail.continue_bifurcation` does for the model. The located point travels to Python
//! as its JSON (the library's serde form), since its state size is a const generic.

use crate::convert::no_panic;
use crate::stability::{continuation_from, curve_dict, stability_error, stability_from};
use crate::user::{Bridge, NativeSystem};
use crate::user_analysis::{UserParam, dim_error, dispatch};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wheelrail::stability::{Bifurcation, CurveSpec, continue_bifurcation};
use wheelrail::system::PiecewiseSmooth;
use wheelrail::tangent::TangentDim;

/// The handle of a user system's located point: its JSON.
pub(crate) fn user_handle<const N: usize>(
    py: Python<'_>,
    b: &Bifurcation<N>,
) -> PyResult<Py<PyAny>> {
    let json = serde_json::to_string(b)
        .map_err(|e| PyValueError::new_err(format!("cannot keep the located point: {e}")))?;
    Ok(json.into_pyobject(py)?.into_any().unbind())
}

/// The curve of the located point `handle` (its JSON) of a user system in parameters
/// `first` (the one it was located in, over `first_range`) and `second` (indices; over
/// `second_range`, starting at the system's value); see `wheelrail.System.two_param`.
#[pyfunction]
#[pyo3(signature = (system, handle, first, first_range, second, second_range, phase, periods, continuation, stability))]
#[allow(clippy::too_many_arguments)]
pub fn user_two_param_raw<'py>(
    py: Python<'py>,
    system: &Bound<'py, NativeSystem>,
    handle: &str,
    first: usize,
    first_range: (f64, f64),
    second: usize,
    second_range: (f64, f64),
    phase: f64,
    periods: usize,
    continuation: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system.get();
    for (name, p) in [("first", first), ("second", second)] {
        if p >= sys.param_names.len() {
            return Err(PyValueError::new_err(format!(
                "invalid value {p} for `{name}`: a parameter index, must be < {}",
                sys.param_names.len()
            )));
        }
    }
    let spec = CurveSpec {
        first: UserParam(first),
        first_range,
        second: UserParam(second),
        second_range,
        phase,
        periods,
    };
    dispatch!(
        sys.dim(),
        curve_n(py, sys, handle, &spec, continuation, stability)
    )
}

fn curve_n<'py, const N: usize, const M: usize>(
    py: Python<'py>,
    sys: &NativeSystem,
    handle: &str,
    spec: &CurveSpec<UserParam>,
    continuation: &Bound<'py, PyDict>,
    stability: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>>
where
    for<'a> Bridge<'a, N>: TangentDim<N, M> + PiecewiseSmooth<N, Mode = i64>,
{
    let b: Bifurcation<N> = serde_json::from_str(handle).map_err(|e| {
        PyValueError::new_err(format!(
            "the located point does not belong to a system of dim = {N}: {e}"
        ))
    })?;
    let (map, newton) = stability_from(stability)?;
    let opts = continuation_from(continuation, &newton)?;
    // The system carries the second parameter's start; the first starts at the located
    // point's value (`continue_bifurcation`'s rule).
    let base = Bridge::<N>::new(sys);
    let curve = py.detach(|| no_panic(|| Ok(continue_bifurcation(&base, &b, spec, &opts, &map))));
    base.raise()?;
    let curve = curve?.map_err(stability_error)?;
    curve_dict::<N>(py, &curve)
}
