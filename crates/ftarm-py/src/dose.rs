//! `ftarm.dose_per_point`: the dose each point of the arm accumulates along a timed motion.

use crate::collision::CollisionWorld;
use crate::errors::{input_error, plan_to_py};
use crate::scene::Scene;
use ftarm_plan::dose_points::{ArmPoints, DosePoint};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The dose (Sv) accumulated at each of `points` (frame names of `world`'s robot; None: each
/// moving joint's frame, where its actuator sits, and the tool frame) along the motion `q`
/// (N, dof) at times `t` (N,) (s, increasing), from `scene`'s field: the trapezoidal integral
/// of the dose rate (Sv/h). `attenuation`: the linear attenuation coefficient (1/m) of the
/// obstacles without one of their own. A dict, frame name to dose.
#[pyfunction]
#[pyo3(signature = (world, scene, t, q, points = None, attenuation = 0.0))]
pub fn dose_per_point<'py>(
    py: Python<'py>,
    world: &CollisionWorld,
    scene: &Scene,
    t: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    points: Option<Vec<String>>,
    attenuation: f64,
) -> PyResult<Bound<'py, PyDict>> {
    world
        .world
        .check_scene(&scene.inner.obstacles, "scene")
        .map_err(plan_to_py)?;
    let dof = world.world.dof();
    let states = crate::arrays::read_states(q, "q", dof)?;
    let n = states.rows.unwrap_or(1);
    let times = crate::arrays::read_exact(t, "t", &[n])?;
    if let Some(k) = (1..n).find(|&k| times[k] < times[k - 1]) {
        return Err(input_error(format!(
            "t: must not decrease, but t[{k}] = {} < t[{}] = {}",
            times[k],
            k - 1,
            times[k - 1]
        )));
    }
    let rows: Vec<Vec<f64>> = states
        .data()
        .chunks_exact(dof)
        .map(|r| r.to_vec())
        .collect();
    let spec: Option<Vec<DosePoint>> = points.map(|names| {
        names
            .into_iter()
            .map(|frame| DosePoint { frame, weight: 1.0 })
            .collect()
    });
    let resolved = ArmPoints::resolve(&world.world.model, spec.as_deref())
        .map_err(|e| input_error(e.to_string().replace("dose_points", "points")))?;
    let w = world.world.clone();
    let doses = py
        .detach(|| {
            ftarm_plan::planners::metrics::trajectory_dose_per_point(
                &w,
                &scene.inner,
                &times,
                &rows,
                attenuation,
                &resolved,
            )
        })
        .map_err(plan_to_py)?;
    let out = PyDict::new(py);
    for (name, d) in resolved.names.iter().zip(doses) {
        out.set_item(name, d)?;
    }
    Ok(out)
}
