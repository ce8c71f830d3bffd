//! `ftarm.CollisionWorld`: a robot in a scene, with configuration and edge queries.

use crate::arrays::{read_exact, read_states};
use crate::errors::{input_error, plan_to_py};
use crate::robot::Robot;
use crate::scene::Scene;
use ftarm_plan::{CollisionData, CollisionWorld as RsWorld, EdgeMode, WorldOptions};
use numpy::PyArray1;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// The robot's collision geometry (URDF collision elements; meshes as convex hulls) in a
/// scene. Robot pairs on the same or adjacent links, pairs in `disabled_pairs` (link names)
/// and pairs proven never to collide are not checked. A robot shape and an obstacle closer
/// than `padding` (m) count as colliding; two robot shapes closer than `self_padding` (m,
/// default 0). A robot pair that collides at every sampled configuration is refused with its
/// names. `options`: a `CollisionOptions` (or a dict with its keys) in place of the keywords.
/// The world keeps the scene's obstacles: calls that take a world and a scene check that they
/// match.
#[pyclass(module = "ftarm._core", frozen)]
pub struct CollisionWorld {
    pub world: Arc<RsWorld>,
    data: Mutex<CollisionData>,
}

/// The outcome of an edge check.
#[pyclass(module = "ftarm._core", frozen, get_all)]
pub struct EdgeCheck {
    /// True when the whole segment is free (certified) or every sample is (sampled).
    pub free: bool,
    /// Where along the edge (0 to 1) the collision was found; 1.0 when free.
    pub s: f64,
    /// The colliding pair (link or obstacle names), None when free.
    pub pair: Option<(String, String)>,
    /// Configurations evaluated.
    pub evaluations: usize,
}

#[pymethods]
impl EdgeCheck {
    fn __repr__(&self) -> String {
        match &self.pair {
            None => format!("EdgeCheck(free=True, evaluations={})", self.evaluations),
            Some((a, b)) => format!(
                "EdgeCheck(free=False, s={:.6}, pair=('{a}', '{b}'), evaluations={})",
                self.s, self.evaluations
            ),
        }
    }
}

impl CollisionWorld {
    fn lock(&self) -> std::sync::MutexGuard<'_, CollisionData> {
        self.data.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn names(&self, pair: (usize, usize)) -> (String, String) {
        self.world.pair_names(pair)
    }

    /// Run `f` on one state, or on every row of a batch in parallel (GIL released).
    fn map_states<'py, T: Send + Copy + numpy::Element>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        f: impl Fn(&RsWorld, &mut CollisionData, &[f64]) -> T + Sync,
    ) -> PyResult<Result<T, Bound<'py, PyArray1<T>>>> {
        let dof = self.world.dof();
        let states = read_states(q, "q", dof)?;
        match states.rows {
            None => Ok(Ok(f(&self.world, &mut self.lock(), states.data()))),
            Some(n) => {
                let data = states.data();
                let world: &RsWorld = &self.world;
                // Rows by index, so that a robot without moving joints (rows of zero values)
                // still gets one answer per row.
                let out: Vec<T> = py.detach(|| {
                    (0..n)
                        .into_par_iter()
                        .map_init(
                            || CollisionData::new(world),
                            |cd, k| f(world, cd, &data[k * dof..(k + 1) * dof]),
                        )
                        .collect()
                });
                Ok(Err(PyArray1::from_vec(py, out)))
            }
        }
    }
}

#[pymethods]
impl CollisionWorld {
    #[new]
    #[pyo3(signature = (robot, scene = None, disabled_pairs = None, padding = None, self_padding = None, options = None))]
    fn new(
        py: Python<'_>,
        robot: &Robot,
        scene: Option<&Scene>,
        disabled_pairs: Option<&Bound<'_, PyAny>>,
        padding: Option<f64>,
        self_padding: Option<f64>,
        options: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let options = match options {
            Some(v) => {
                crate::options::refuse_keywords(
                    &[
                        ("disabled_pairs", disabled_pairs.is_some()),
                        ("padding", padding.is_some()),
                        ("self_padding", self_padding.is_some()),
                    ],
                    "options",
                    "ftarm.CollisionOptions(padding=0.01)",
                )?;
                crate::options::section_from_py(v, "options", "CollisionWorld", "collision")?
            }
            None => {
                let d = WorldOptions::default();
                WorldOptions {
                    disabled_pairs: pairs_of(disabled_pairs)?,
                    padding: padding.unwrap_or(d.padding),
                    self_padding: self_padding.unwrap_or(d.self_padding),
                    ..d
                }
            }
        };
        let obstacles = scene.map(|s| s.inner.obstacles.clone()).unwrap_or_default();
        let model = robot.model.clone();
        let world = py
            .detach(|| RsWorld::new(model, &obstacles, &options))
            .map_err(plan_to_py)?;
        let data = Mutex::new(CollisionData::new(&world));
        Ok(CollisionWorld {
            world: Arc::new(world),
            data,
        })
    }

    /// Whether the arm collides at q (dof,) (self-collision included): a bool; for (N, dof),
    /// a bool array (N,).
    fn in_collision<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        Ok(
            match self.map_states(py, q, |w, cd, q| cd.in_collision(w, q))? {
                Ok(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
                Err(a) => a.into_any().unbind(),
            },
        )
    }

    /// The colliding pair at q (link or obstacle names), or None when free.
    fn colliding_pair(&self, q: &Bound<'_, PyAny>) -> PyResult<Option<(String, String)>> {
        let q = read_exact(q, "q", &[self.world.dof()])?;
        let hit = self.lock().first_collision(&self.world, &q);
        Ok(hit.map(|p| self.names(p)))
    }

    /// Signed distance (m) between the closest pair at q and the pair's names: the gap, or
    /// minus the penetration depth when they collide. For (N, dof): the distances (N,).
    fn clearance<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        let dof = self.world.dof();
        let states = read_states(q, "q", dof)?;
        if states.rows.is_none() {
            let c = self.lock().clearance(&self.world, states.data());
            let names = if c.pair.0 == usize::MAX {
                None
            } else {
                Some(self.names(c.pair))
            };
            return Ok((c.distance, names).into_pyobject(py)?.into_any().unbind());
        }
        Ok(
            match self.map_states(py, q, |w, cd, q| cd.clearance(w, q).distance)? {
                Ok(d) => d.into_pyobject(py)?.into_any().unbind(),
                Err(a) => a.into_any().unbind(),
            },
        )
    }

    /// Check the straight joint-space segment from qa to qb. mode "certified" (the default)
    /// proves it free between samples as well; "sampled" checks configurations at most
    /// `resolution` apart in every joint.
    #[pyo3(signature = (qa, qb, mode = "certified", resolution = 0.01))]
    fn check_edge(
        &self,
        py: Python<'_>,
        qa: &Bound<'_, PyAny>,
        qb: &Bound<'_, PyAny>,
        mode: &str,
        resolution: f64,
    ) -> PyResult<EdgeCheck> {
        let dof = self.world.dof();
        let (qa, qb) = (read_exact(qa, "qa", &[dof])?, read_exact(qb, "qb", &[dof])?);
        let mode = match mode {
            "certified" => EdgeMode::Certified,
            "sampled" => {
                let m = EdgeMode::Sampled { resolution };
                m.validate("resolution").map_err(plan_to_py)?;
                m
            }
            other => {
                return Err(input_error(format!(
                    "mode: expected 'certified' or 'sampled', got '{other}'"
                )));
            }
        };
        let e = py.detach(|| self.lock().check_edge(&self.world, &qa, &qb, mode));
        Ok(EdgeCheck {
            free: e.free,
            s: e.s,
            pair: (!e.free).then(|| self.names(e.pair)),
            evaluations: e.evaluations,
        })
    }

    /// Names of every shape: robot collision geometries, then obstacles.
    #[getter]
    fn object_names(&self) -> Vec<String> {
        self.world.objects.iter().map(|o| o.name.clone()).collect()
    }

    /// The checked pairs, as (owner, owner) names (link or obstacle).
    #[getter]
    fn checked_pairs(&self) -> Vec<(String, String)> {
        self.world.pairs.iter().map(|&p| self.names(p)).collect()
    }

    /// Robot pairs proven never to collide at any configuration (not checked).
    #[getter]
    fn never_colliding_pairs(&self) -> Vec<(String, String)> {
        self.world
            .never_colliding
            .iter()
            .map(|&p| self.names(p))
            .collect()
    }

    /// Robot-obstacle padding (m).
    #[getter]
    fn padding(&self) -> f64 {
        self.world.padding
    }

    /// Robot-robot padding (m).
    #[getter]
    fn self_padding(&self) -> f64 {
        self.world.self_padding
    }

    fn __repr__(&self) -> String {
        format!(
            "CollisionWorld({} objects, {} pairs checked)",
            self.world.objects.len(),
            self.world.pairs.len()
        )
    }
}

/// The link pairs of the keyword `disabled_pairs`.
fn pairs_of(disabled_pairs: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, String)>> {
    match disabled_pairs {
        None => Ok(Vec::new()),
        Some(list) => list
            .try_iter()
            .map_err(|_| input_error("disabled_pairs: expected a list of (link, link) pairs"))?
            .enumerate()
            .map(|(k, item)| {
                item?.extract::<(String, String)>().map_err(|_| {
                    input_error(format!(
                        "disabled_pairs[{k}]: expected a pair of link names"
                    ))
                })
            })
            .collect(),
    }
}
