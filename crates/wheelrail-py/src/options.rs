//! The library's one rule for option combinations (`wheelrail::options::check`), for the
//! Python layer: it describes what the user gave in a dictionary, and gets back the
//! warnings, or a `ValueError` with the message the CLI prints for the same combination.

use crate::convert::{item, unknown_name};
use pyo3::conversion::FromPyObjectOwned;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wheelrail::options::{OptionsGiven, SectionKind, check};
use wheelrail::{ContactLaw, Param};

/// A value of `given`, or `None` when the key is absent or `None`.
fn get<'py, T: FromPyObjectOwned<'py>>(
    given: &Bound<'py, PyDict>,
    key: &str,
) -> PyResult<Option<T>> {
    if given_key(given, key)? {
        item(given, key).map(Some)
    } else {
        Ok(None)
    }
}

/// Whether `key` is present with a value other than `None`.
fn given_key(given: &Bound<'_, PyDict>, key: &str) -> PyResult<bool> {
    Ok(given.get_item(key)?.is_some_and(|v| !v.is_none()))
}

fn param(name: Option<String>) -> PyResult<Option<Param>> {
    name.map(|n| Param::parse(&n).map_err(unknown_name))
        .transpose()
}

/// Judges the options in `given` (keys: `section`, `strobe_phase`, `plane_normal`,
/// `plane_offset`, `plane_direction`, `contact`, `set` (parameter names), `swept`,
/// `second`, `record`, `zero_one`, `lyapunov`, `lyapunov_d0`, `points`, `blocks`; a
/// missing or `None` key is "not given") by the library's rule; returns the warnings.
#[pyfunction]
pub fn check_options(given: &Bound<'_, PyDict>) -> PyResult<Vec<String>> {
    let section = match get::<String>(given, "section")?.as_deref() {
        None => None,
        Some("impact") => Some(SectionKind::Impact),
        Some("strobe") => Some(SectionKind::Strobe),
        Some("plane") => Some(SectionKind::Plane),
        // An unknown section is named by the run specification's own check.
        Some(_) => None,
    };
    let contact = get::<String>(given, "contact")?
        .map(|n| ContactLaw::parse(&n).map_err(unknown_name))
        .transpose()?;
    let set = get::<Vec<String>>(given, "set")?
        .unwrap_or_default()
        .into_iter()
        .map(|n| Param::parse(&n).map_err(unknown_name))
        .collect::<PyResult<Vec<Param>>>()?;
    let o = OptionsGiven {
        section,
        strobe_phase: given_key(given, "strobe_phase")?,
        plane_normal: given_key(given, "plane_normal")?,
        plane_offset: given_key(given, "plane_offset")?,
        plane_direction: given_key(given, "plane_direction")?,
        contact,
        set,
        speed: false,
        speed_map: false,
        swept: param(get(given, "swept")?)?,
        second: param(get(given, "second")?)?,
        record: get(given, "record")?,
        zero_one: get(given, "zero_one")?.unwrap_or(false),
        lyapunov: get(given, "lyapunov")?,
        lyapunov_d0: get(given, "lyapunov_d0")?,
        lyapunov_spectrum: None,
        spectrum_error_control: false,
        points: get(given, "points")?,
        blocks: get(given, "blocks")?,
        along: None,
        study: false,
    };
    check(&o)
        .map(|w| w.iter().map(ToString::to_string).collect())
        .map_err(|e| PyValueError::new_err(e.to_string()))
}
