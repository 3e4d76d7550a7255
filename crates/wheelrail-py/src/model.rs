//! The model from Python: parameter names and rules, presets, the contact laws, physical
//! inputs by Eq 9, and the speed mappings. Parameters cross the boundary as a dictionary
//! `{name: value}` with the CLI's names.

use crate::convert::{param_error, unknown_name};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wheelrail::model::{self, PRESETS, PhysicalInputs, RailSource, SpeedMapping};
use wheelrail::{ContactLaw, Param, WheelRailParams};

/// `[(name, description)]` of every parameter, in the library's order.
#[pyfunction]
pub fn parameters() -> Vec<(&'static str, &'static str)> {
    Param::ALL
        .iter()
        .map(|p| (p.name(), p.description()))
        .collect()
}

/// `[(name, description)]` of every preset.
#[pyfunction]
pub fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.iter().map(|p| (p.name, p.description)).collect()
}

/// The names of the contact laws.
#[pyfunction]
pub fn contact_laws() -> Vec<&'static str> {
    ContactLaw::ALL.iter().map(|c| c.name()).collect()
}

/// The parameters of preset `name` as `{name: value}`.
#[pyfunction]
pub fn preset<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    params_dict(py, &model::preset(name).map_err(unknown_name)?)
}

/// Checks one value against the rule of parameter `name`.
#[pyfunction]
pub fn check_param(name: &str, value: f64) -> PyResult<()> {
    Param::parse(name)
        .map_err(unknown_name)?
        .check(value)
        .map_err(param_error)
}

/// The parameter set as `{name: value}`.
pub fn params_dict<'py>(py: Python<'py>, p: &WheelRailParams) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for param in Param::ALL {
        d.set_item(param.name(), p.get(param))?;
    }
    Ok(d)
}

/// A checked parameter set from `{name: value}` over the `paper` preset: unknown names and
/// values that break a rule are `ValueError`s naming them.
pub fn params_from(d: &Bound<'_, PyDict>) -> PyResult<WheelRailParams> {
    let mut p = WheelRailParams::paper();
    for (k, v) in d.iter() {
        let name: String = k.extract()?;
        let param = Param::parse(&name).map_err(unknown_name)?;
        let value: f64 = v.extract().map_err(|_| {
            PyValueError::new_err(format!("parameter `{name}` must be a number, got {v}"))
        })?;
        p.set(param, value).map_err(param_error)?;
    }
    Ok(p)
}

/// A contact law by name.
pub fn contact_from(name: &str) -> PyResult<ContactLaw> {
    ContactLaw::parse(name).map_err(unknown_name)
}

/// Names of the fields of the physical inputs (Table 2 and §3), with their defaults.
#[pyfunction]
pub fn physical_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let p = PhysicalInputs::default();
    for (name, v) in physical_fields(&p) {
        d.set_item(name, v)?;
    }
    d.set_item("rail", p.rail.name())?;
    Ok(d)
}

fn physical_fields(p: &PhysicalInputs) -> [(&'static str, f64); 20] {
    p.numbers()
}

fn set_physical(p: &mut PhysicalInputs, name: &str, v: f64) -> PyResult<()> {
    // Python takes `rail` in the same dictionary, so it is among the known names.
    p.set_number(name, v).map_err(|mut e| {
        e.known.push("rail".into());
        unknown_name(e)
    })
}

/// Physical inputs from `{name: value}` (any subset; `rail` is `printed`, `recomputed` or
/// `given`).
pub fn physical_from(d: &Bound<'_, PyDict>) -> PyResult<PhysicalInputs> {
    let mut p = PhysicalInputs::default();
    for (k, v) in d.iter() {
        let name: String = k.extract()?;
        if name == "rail" {
            let rail: String = v.extract()?;
            p.rail = match rail.as_str() {
                "printed" => RailSource::Printed,
                "recomputed" => RailSource::Recomputed,
                "given" => RailSource::Given,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "unknown rail source `{other}`; known: printed, recomputed, given"
                    )));
                }
            };
            continue;
        }
        let value: f64 = v.extract().map_err(|_| {
            PyValueError::new_err(format!("physical input `{name}` must be a number, got {v}"))
        })?;
        set_physical(&mut p, &name, value)?;
    }
    Ok(p)
}

/// Eq 9 applied to physical inputs: the derived parameters and the intermediate values
/// (K3 and C3 recomputed, the velocity-square integral, ω1, the consistent μk22).
#[pyfunction]
pub fn derive_physical<'py>(
    py: Python<'py>,
    inputs: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = physical_from(inputs)?.derive().map_err(param_error)?;
    let out = PyDict::new(py);
    out.set_item("params", params_dict(py, &d.params)?)?;
    let used = PyDict::new(py);
    for (name, v) in physical_fields(&d.inputs) {
        used.set_item(name, v)?;
    }
    used.set_item("rail", d.inputs.rail.name())?;
    out.set_item("inputs", used)?;
    out.set_item("k3_recomputed", d.k3_recomputed)?;
    out.set_item("c3_recomputed", d.c3_recomputed)?;
    out.set_item("velocity_square_integral", d.velocity_square_integral)?;
    out.set_item("k3", d.k3)?;
    out.set_item("c3", d.c3)?;
    out.set_item("omega_1", d.omega_1)?;
    out.set_item("mu_k22_consistent", d.mu_k22_consistent)?;
    out.set_item("mu_k22_gap_scaled", d.mu_k22_gap_scaled)?;
    let h = &d.hertz;
    let hertz = PyDict::new(py);
    for (name, v) in [
        ("contact_modulus", h.theory.contact_modulus),
        ("equivalent_radius", h.theory.equivalent_radius),
        ("eccentricity", h.theory.eccentricity),
        ("axis_ratio", h.theory.axis_ratio),
        ("c_h_theory", h.theory.c_h),
        ("c_h_sphere", h.theory.c_h_sphere),
        ("c_h", h.c_h),
        ("length_scale", h.length_scale),
        ("velocity_scale", h.velocity_scale),
        ("mu_kh", h.mu_kh),
        ("hc_alpha", h.hc_alpha),
        ("mu_kh_gap_scale", h.mu_kh_gap_scale),
        ("load", h.load),
        ("approach", h.approach),
        ("linearised_stiffness", h.linearised_stiffness),
    ] {
        hertz.set_item(name, v)?;
    }
    out.set_item("hertz", hertz)?;
    Ok(out)
}

/// `[(name, label)]` of the speed ↔ ω mappings.
#[pyfunction]
pub fn speed_mappings() -> Vec<(&'static str, String)> {
    [
        SpeedMapping::PaperEmpirical,
        SpeedMapping::Eq9Printed,
        SpeedMapping::Eq9Consistent,
    ]
    .iter()
    .map(|m| (m.name(), m.label()))
    .collect()
}

/// ω for a vehicle speed in km/h by the named mapping (M1 and K1 enter the Eq 9 forms).
#[pyfunction]
#[pyo3(signature = (speed_kmh, mapping = "empirical", m1 = 950.0, k1 = 2.4e6))]
pub fn omega_from_speed(speed_kmh: f64, mapping: &str, m1: f64, k1: f64) -> PyResult<f64> {
    SpeedMapping::parse(mapping)
        .map_err(unknown_name)?
        .omega_from_speed(speed_kmh, m1, k1)
        .map_err(param_error)
}

/// The vehicle speed in km/h for ω by the named mapping.
#[pyfunction]
#[pyo3(signature = (omega, mapping = "empirical", m1 = 950.0, k1 = 2.4e6))]
pub fn speed_from_omega(omega: f64, mapping: &str, m1: f64, k1: f64) -> PyResult<f64> {
    SpeedMapping::parse(mapping)
        .map_err(unknown_name)?
        .speed_from_omega(omega, m1, k1)
        .map_err(param_error)
}
