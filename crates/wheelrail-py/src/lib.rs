//! The native part of the `wheelrail` Python package (`wheelrail._wheelrail`).
//!
//! It only converts: Python values in, library calls with the GIL released, numpy arrays and
//! dictionaries out. The Pythonic API (the `Model`, result objects with named columns,
//! plotting, pandas) is the pure-Python layer in `python/wheelrail`.

mod analysis;
mod convert;
mod distributed;
mod model;
mod options;
mod run;
mod stability;
mod study;
mod sweep;
mod user;
mod user_analysis;
mod user_curve;
mod user_sweep;

use pyo3::prelude::*;

/// Native core of the `wheelrail` package; use the `wheelrail` module, not this one.
#[pymodule]
fn _wheelrail(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "IntegrationFailed",
        m.py().get_type::<convert::IntegrationFailed>(),
    )?;
    m.add_function(wrap_pyfunction!(model::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(model::presets, m)?)?;
    m.add_function(wrap_pyfunction!(model::contact_laws, m)?)?;
    m.add_function(wrap_pyfunction!(model::preset, m)?)?;
    m.add_function(wrap_pyfunction!(model::check_param, m)?)?;
    m.add_function(wrap_pyfunction!(model::physical_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(model::derive_physical, m)?)?;
    m.add_function(wrap_pyfunction!(model::speed_mappings, m)?)?;
    m.add_function(wrap_pyfunction!(model::omega_from_speed, m)?)?;
    m.add_function(wrap_pyfunction!(model::speed_from_omega, m)?)?;
    m.add_function(wrap_pyfunction!(options::check_options, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(run::method_names, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate_raw, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_raw, m)?)?;
    m.add_function(wrap_pyfunction!(study::reproduce_raw, m)?)?;
    m.add_function(wrap_pyfunction!(user::reference_impact_oscillator, m)?)?;
    distributed_functions(m)?;
    m.add_class::<user::NativeSystem>()?;
    m.add("MAX_DIM", user::MAX_DIM)?;
    // Stability (issue 9, phase 2).
    m.add(
        "StabilityFailed",
        m.py().get_type::<stability::StabilityFailed>(),
    )?;
    m.add_function(wrap_pyfunction!(stability::stability_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(stability::orbit_raw, m)?)?;
    m.add_function(wrap_pyfunction!(stability::stroboscopic_map_raw, m)?)?;
    m.add_function(wrap_pyfunction!(stability::impact_map_raw, m)?)?;
    m.add_function(wrap_pyfunction!(stability::continuation_raw, m)?)?;
    m.add_function(wrap_pyfunction!(stability::continue_bifurcation_raw, m)?)?;
    m.add_class::<stability::BifurcationHandle>()?;
    m.add_function(wrap_pyfunction!(analysis::analysis_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::lyapunov_spectrum_raw, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::zero_one_raw, m)?)?;
    // A user system through the analyses (issue 16).
    m.add_function(wrap_pyfunction!(user_analysis::user_orbit_raw, m)?)?;
    m.add_function(wrap_pyfunction!(user_analysis::user_continuation_raw, m)?)?;
    m.add_function(wrap_pyfunction!(
        user_analysis::user_lyapunov_spectrum_raw,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(user_curve::user_two_param_raw, m)?)?;
    m.add_function(wrap_pyfunction!(user_sweep::user_sweep_raw, m)?)?;
    m.add_function(wrap_pyfunction!(user_sweep::user_map_raw, m)?)?;
    m.add_function(wrap_pyfunction!(user_sweep::user_basins_raw, m)?)?;
    m.add("SYSTEM_DIMS", user_analysis::SYSTEM_DIMS.to_vec())?;
    Ok(())
}

/// The units of `wheelrail.distributed` (see `distributed.rs`).
fn distributed_functions(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(distributed::sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::sweep_unit, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::sweep_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::map_plan, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::map_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::map_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::basins_plan, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::basins_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::basins_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::journal_spec, m)?)?;
    m.add_function(wrap_pyfunction!(distributed::write_text_atomic, m)?)?;
    Ok(())
}
