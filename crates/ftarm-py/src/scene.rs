//! `ftarm.Scene`: obstacles and radiation sources, from a file, a dict or built in.

use crate::errors::plan_to_py;
use ftarm_plan::Scene as RsScene;
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Obstacles (box, sphere, cylinder, capsule, mesh; each named, with a pose in the robot's
/// base frame) and point radiation sources. Build one with `from_file`, `from_dict`,
/// `builtin("seed3boxes")` or `Scene()` and `add_obstacle` / `add_source`.
#[pyclass(module = "ftarm._core", skip_from_py_object)]
#[derive(Clone)]
pub struct Scene {
    pub inner: RsScene,
}

/// A Python scene description (dicts, lists, numbers, strings; numpy arrays and scalars too)
/// as JSON, walked here rather than through `json.dumps` so that a NaN or an unsupported value
/// is reported at its field (`obstacles[1].radius`). Nesting deeper than [`MAX_DEPTH`] (as a
/// dict that contains itself) is an error, not a stack overflow.
fn to_json(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Value> {
    to_json_at(obj, field, 0, &scene_error)
}

/// A scene field's error.
fn scene_error(field: &str, message: String) -> PyErr {
    plan_to_py(ftarm_plan::PlanError::Scene {
        field: field.to_string(),
        message,
    })
}

/// [`to_json`] for other descriptions (a scenario), with their own error at a field.
pub(crate) fn to_json_as(
    obj: &Bound<'_, PyAny>,
    err: &dyn Fn(&str, String) -> PyErr,
) -> PyResult<Value> {
    to_json_at(obj, "", 0, err)
}

/// The deepest nesting a scene description may have (a scene file's is 4 or 5).
const MAX_DEPTH: usize = 32;

fn to_json_at(
    obj: &Bound<'_, PyAny>,
    field: &str,
    depth: usize,
    err: &dyn Fn(&str, String) -> PyErr,
) -> PyResult<Value> {
    use pyo3::types::{PyBool, PyComplex, PyFloat, PyInt, PyString, PyTuple};
    let bad = |message: String| {
        err(
            if field.is_empty() {
                "(document)"
            } else {
                field
            },
            message,
        )
    };
    let at = |key: &str| {
        if field.is_empty() {
            key.to_string()
        } else {
            format!("{field}.{key}")
        }
    };
    if depth > MAX_DEPTH {
        return Err(bad(format!(
            "nested more than {MAX_DEPTH} levels deep (a dict or list that contains itself?)"
        )));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::from(i));
        }
        return Err(bad(format!("the integer {obj} is out of range")));
    }
    if obj.is_instance_of::<PyFloat>() {
        let x: f64 = obj.extract()?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| bad(format!("expected a finite number, got {x}")));
    }
    if let Ok(text) = obj.cast::<PyString>() {
        return Ok(Value::String(text.to_str()?.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| bad(format!("keys must be strings, got {k}")))?;
            let value = to_json_at(&v, &at(&key), depth + 1, err)?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items: PyResult<Vec<Value>> = obj
            .try_iter()?
            .enumerate()
            .map(|(i, v)| to_json_at(&v?, &format!("{field}[{i}]"), depth + 1, err))
            .collect();
        return items.map(Value::Array);
    }
    if obj.is_instance_of::<PyComplex>() {
        return Err(bad(format!("expected a real number, got {obj}")));
    }
    // An options object (`ftarm.NtsmOptions(...)`) stands for its scenario entry.
    if obj.hasattr("_scenario_entry")? {
        let entry = obj.call_method0("_scenario_entry")?;
        return to_json_at(&entry, field, depth + 1, err);
    }
    // numpy arrays and scalars: as the Python values they stand for.
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return to_json_at(&plain, field, depth + 1, err);
        }
    }
    Err(bad(format!(
        "cannot be read: a value of type {}",
        obj.get_type().name()?
    )))
}

fn from_json(v: &Value, base: &Path) -> PyResult<RsScene> {
    RsScene::from_value(v, base).map_err(plan_to_py)
}

#[pymethods]
impl Scene {
    /// An empty scene.
    #[new]
    #[pyo3(signature = (name = "scene"))]
    fn new(name: &str) -> Self {
        Scene {
            inner: RsScene {
                name: name.to_string(),
                ..RsScene::default()
            },
        }
    }

    /// A scene from a JSON file (mesh paths relative to its folder).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Scene {
            inner: RsScene::from_file(&path).map_err(plan_to_py)?,
        })
    }

    /// A scene from a dict of the file's layout; mesh paths relative to `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (scene, base_dir = None))]
    fn from_dict(scene: &Bound<'_, PyDict>, base_dir: Option<PathBuf>) -> PyResult<Self> {
        let value = to_json(scene.as_any(), "")?;
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        Ok(Scene {
            inner: from_json(&value, &base)?,
        })
    }

    /// A scene shipped with ftarm: "seed3boxes" (the paper's Table 1 scene).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        Ok(Scene {
            inner: RsScene::builtin(name).map_err(plan_to_py)?,
        })
    }

    /// Names of the scenes shipped with ftarm.
    #[staticmethod]
    fn builtin_names() -> Vec<&'static str> {
        RsScene::builtin_names()
    }

    /// Add one obstacle, given as the keys of a scene file's obstacle entry, e.g.
    /// `add_obstacle(name="table", type="box", half_extents=[0.5, 0.3, 0.02], position=[...])`.
    #[pyo3(signature = (base_dir = None, **obstacle))]
    fn add_obstacle(
        &mut self,
        py: Python<'_>,
        base_dir: Option<PathBuf>,
        obstacle: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let entry = obstacle.cloned().unwrap_or_else(|| PyDict::new(py));
        if !entry.contains("name")? {
            entry.set_item("name", format!("obstacle_{}", self.inner.obstacles.len()))?;
        }
        let doc = PyDict::new(py);
        doc.set_item("obstacles", PyList::new(py, [entry])?)?;
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let one = from_json(&to_json(doc.as_any(), "")?, &base)?;
        let o = one
            .obstacles
            .into_iter()
            .next()
            .expect("one obstacle was given");
        if self.inner.obstacles.iter().any(|x| x.name == o.name) {
            return Err(crate::errors::plan_to_py(ftarm_plan::PlanError::Scene {
                field: "name".into(),
                message: format!("an obstacle named '{}' is already in the scene", o.name),
            }));
        }
        self.inner.obstacles.push(o);
        Ok(())
    }

    /// Add a point source: position (m, base frame) and dose rate at 1 m (Sv/h).
    #[pyo3(signature = (position, dose_rate_at_1m, name = None))]
    fn add_source(
        &mut self,
        py: Python<'_>,
        position: &Bound<'_, PyAny>,
        dose_rate_at_1m: f64,
        name: Option<String>,
    ) -> PyResult<()> {
        let position = crate::arrays::read_tuple::<3>(position, "position")?;
        let entry = PyDict::new(py);
        entry.set_item("position", position)?;
        entry.set_item("dose_rate_at_1m", dose_rate_at_1m)?;
        entry.set_item(
            "name",
            name.unwrap_or_else(|| format!("source_{}", self.inner.sources.len())),
        )?;
        let doc = PyDict::new(py);
        doc.set_item("sources", PyList::new(py, [entry])?)?;
        let one = from_json(&to_json(doc.as_any(), "")?, Path::new("."))?;
        for src in &one.sources {
            if self.inner.sources.iter().any(|x| x.name == src.name) {
                return Err(plan_to_py(ftarm_plan::PlanError::Scene {
                    field: "name".into(),
                    message: format!("a source named '{}' is already in the scene", src.name),
                }));
            }
        }
        self.inner.sources.extend(one.sources);
        Ok(())
    }

    /// Set the scene's survey: dose rates `dose_rates` (N,) (Sv/h, > 0) read at `points`
    /// (N, 3) (m, base frame), interpolated in log space by `method` "rbf" (the polyharmonic
    /// spline with a linear term, through every reading) or "idw" (inverse-distance weighting
    /// with `power`, 2 by default), clamped to the readings' range. The map adds to the
    /// sources' field, in the planner's cost and in the dose metrics alike.
    #[pyo3(signature = (points, dose_rates, method = "rbf", power = None))]
    fn set_survey(
        &mut self,
        points: &Bound<'_, PyAny>,
        dose_rates: &Bound<'_, PyAny>,
        method: &str,
        power: Option<f64>,
    ) -> PyResult<()> {
        use ftarm_plan::survey::{Interpolation, Survey};
        let states = crate::arrays::read_states(points, "points", 3)?;
        let n = states.rows.unwrap_or(1);
        let rates = crate::arrays::read_exact(dose_rates, "dose_rates", &[n])?;
        let method = match (method, power) {
            ("rbf", None) => Interpolation::RadialBasis,
            ("rbf", Some(_)) => {
                return Err(crate::errors::input_error(
                    "power: only the idw method has a power",
                ));
            }
            ("idw", p) => Interpolation::InverseDistance {
                power: p.unwrap_or(2.0),
            },
            (other, _) => {
                return Err(crate::errors::input_error(format!(
                    "method: unknown method '{other}' (rbf, idw)"
                )));
            }
        };
        let xyz = states
            .data()
            .chunks_exact(3)
            .map(|p| nalgebra::Vector3::new(p[0], p[1], p[2]))
            .collect();
        // The map's fields, as this call's arguments: readings[i].position is points[i].
        let argument = |field: &str| match field.strip_prefix("readings") {
            Some(rest) if rest.ends_with(".dose_rate") => {
                format!("dose_rates{}", rest.trim_end_matches(".dose_rate"))
            }
            Some(rest) => format!("points{}", rest.trim_end_matches(".position")),
            None => field.to_string(),
        };
        let survey = Survey::new(xyz, rates, method).map_err(|e| match e {
            ftarm_plan::PlanError::Input { arg, message } => {
                crate::errors::input_error(format!("{}: {message}", argument(&arg)))
            }
            other => plan_to_py(other),
        })?;
        self.inner.survey = Some(survey);
        Ok(())
    }

    /// The survey as a dict (`method`, `power` for idw, `points` (N, 3), `dose_rates` (N,)),
    /// or None.
    #[getter]
    fn survey<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(sv) = &self.inner.survey else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("method", sv.method.name())?;
        if let ftarm_plan::survey::Interpolation::InverseDistance { power } = sv.method {
            d.set_item("power", power)?;
        }
        let flat: Vec<f64> = sv.points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        let points = numpy::PyArray1::from_vec(py, flat).reshape([sv.points.len(), 3])?;
        d.set_item("points", points)?;
        d.set_item(
            "dose_rates",
            numpy::PyArray1::from_vec(py, sv.rates.clone()),
        )?;
        Ok(Some(d))
    }

    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Obstacle names, in order.
    #[getter]
    fn obstacle_names(&self) -> Vec<String> {
        self.inner
            .obstacles
            .iter()
            .map(|o| o.name.clone())
            .collect()
    }

    /// Each obstacle as a dict: name, type, pose (4x4 as nested lists), its sizes, and its
    /// attenuation coefficient (1/m) when it shields.
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        use ftarm_plan::ShapeSpec;
        self.inner
            .obstacles
            .iter()
            .map(|o| {
                let d = PyDict::new(py);
                d.set_item("name", &o.name)?;
                d.set_item("type", o.shape.kind())?;
                let t = o.pose.to_homogeneous();
                let rows: Vec<Vec<f64>> = (0..4)
                    .map(|i| (0..4).map(|j| t[(i, j)]).collect())
                    .collect();
                d.set_item("pose", rows)?;
                if let Some(mu) = o.attenuation {
                    d.set_item("attenuation", mu)?;
                }
                match &o.shape {
                    ShapeSpec::Box { half_extents } => {
                        d.set_item("half_extents", half_extents.to_vec())?
                    }
                    ShapeSpec::Sphere { radius } => d.set_item("radius", radius)?,
                    ShapeSpec::Cylinder {
                        radius,
                        half_length,
                    }
                    | ShapeSpec::Capsule {
                        radius,
                        half_length,
                    } => {
                        d.set_item("radius", radius)?;
                        d.set_item("length", 2.0 * half_length)?;
                    }
                    ShapeSpec::ConvexMesh { points } => d.set_item("vertices", points.clone())?,
                    ShapeSpec::TriMesh {
                        vertices,
                        triangles,
                    } => {
                        d.set_item("vertices", vertices.clone())?;
                        d.set_item("triangles", triangles.clone())?;
                    }
                }
                Ok(d)
            })
            .collect()
    }

    /// Each source as a dict: name, position, dose_rate_at_1m (Sv/h).
    #[getter]
    fn sources<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .sources
            .iter()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("name", &s.name)?;
                d.set_item("position", [s.position.x, s.position.y, s.position.z])?;
                d.set_item("dose_rate_at_1m", s.dose_rate_at_1m)?;
                Ok(d)
            })
            .collect()
    }

    #[getter]
    fn background_dose_rate(&self) -> f64 {
        self.inner.background_dose_rate
    }

    /// Dose rate (Sv/h) at `points` (3,) or (N, 3) (m, base frame): the background plus each
    /// source's rate at 1 m over the squared distance, attenuated through each shielding
    /// obstacle by exp(-mu x chord), as Eq. 1's dose term sees it: mu is the obstacle's own
    /// (its `attenuation` or `material`), else `attenuation` (1/m; 0: it does not shield). A
    /// float for one point, an array (N,) for a batch.
    #[pyo3(signature = (points, attenuation = 0.0))]
    fn dose_rate<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        attenuation: f64,
    ) -> PyResult<Py<PyAny>> {
        let s = &self.inner;
        let field = ftarm_plan::dose::DoseField::of_scene(s, attenuation).map_err(plan_to_py)?;
        let states = crate::arrays::read_states(points, "points", 3)?;
        let rate = |p: &[f64]| field.rate(&nalgebra::Vector3::new(p[0], p[1], p[2]));
        let data = states.data();
        Ok(match states.rows {
            None => rate(data).into_pyobject(py)?.into_any().unbind(),
            Some(_) => {
                let rates: Vec<f64> = data.chunks_exact(3).map(rate).collect();
                numpy::PyArray1::from_vec(py, rates).into_any().unbind()
            }
        })
    }

    /// The start configuration the scene carries, if any.
    #[getter]
    fn start(&self) -> Option<Vec<f64>> {
        self.inner.start.clone()
    }

    /// The goal configuration the scene carries, if any.
    #[getter]
    fn goal(&self) -> Option<Vec<f64>> {
        self.inner.goal.clone()
    }

    fn __repr__(&self) -> String {
        let survey = match &self.inner.survey {
            Some(sv) => format!(", a survey of {} readings", sv.points.len()),
            None => String::new(),
        };
        format!(
            "Scene('{}', {} obstacles, {} sources{survey})",
            self.inner.name,
            self.inner.obstacles.len(),
            self.inner.sources.len()
        )
    }
}
