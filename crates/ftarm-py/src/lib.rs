//! `ftarm._core`: the Python bindings of ftarm. Conversion and validation only; every
//! algorithm lives in the other crates.

mod arrays;
mod collision;
mod dose;
mod errors;
mod ik;
mod options;
mod plan;
mod robot;
mod scene;
mod simulate;
mod system;
mod trajectory;
mod whole;

use pyo3::prelude::*;

/// The URDF text of a built-in robot (`"ur5"`).
#[pyfunction]
#[pyo3(signature = (name = "ur5"))]
fn builtin_urdf(name: &str) -> PyResult<&'static str> {
    ftarm_model::builtin_urdf(name).map_err(errors::to_py)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<ik::IkResult>()?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<collision::CollisionWorld>()?;
    m.add_class::<collision::EdgeCheck>()?;
    m.add_class::<plan::PlanResult>()?;
    m.add_class::<trajectory::SmoothedPath>()?;
    m.add_class::<trajectory::Trajectory>()?;
    m.add_class::<simulate::SimResult>()?;
    m.add_class::<system::Scenario>()?;
    m.add_class::<system::RunResult>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::path_metrics, m)?)?;
    m.add_function(wrap_pyfunction!(dose::dose_per_point, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::ilc, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(system::option_sections, m)?)?;
    m.add_function(wrap_pyfunction!(system::option_values, m)?)?;
    Ok(())
}
