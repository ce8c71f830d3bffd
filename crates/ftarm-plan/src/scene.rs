//! Scenes: obstacles and radiation sources around the robot, from JSON (a file or a Python
//! dict). Every error names the field at fault, e.g. `obstacles[2].half_extents`.
//!
//! ```json
//! {"name": "cell", "obstacles": [
//!    {"name": "table", "type": "box", "half_extents": [0.5, 0.3, 0.02],
//!     "position": [0.6, 0, 0.4], "quat_wxyz": [1, 0, 0, 0]},
//!    {"name": "drum", "type": "cylinder", "radius": 0.3, "length": 0.9, "pose": [[...4x4...]]},
//!    {"name": "pipe", "type": "capsule", "radius": 0.05, "length": 1.0, "position": [...]},
//!    {"name": "ball", "type": "sphere", "radius": 0.1, "position": [...]},
//!    {"name": "shield", "type": "box", "size": [0.1, 1, 1], "position": [...], "material": "lead"},
//!    {"name": "valve", "type": "mesh", "file": "valve.stl", "scale": [1, 1, 1], "convex": false}],
//!  "sources": [{"name": "Co-60", "position": [0.5, 0.5, 0.2], "dose_rate_at_1m": 2.0e-3}],
//!  "background_dose_rate": 1.0e-6}
//! ```
//! The paper's scene format (`"boxes"` with `center`, `half_extents`, `quat_wxyz`) is read too.
//! Cylinder and capsule axes are along z; `length` excludes a capsule's caps. Dose rates are in
//! Sv/h; mesh paths are relative to the scene file's folder. An obstacle shields gamma rays when
//! it has an `attenuation` (linear coefficient, 1/m) or a `material` (`lead`, `steel`,
//! `concrete`, `water`: see [`MATERIALS`](crate::dose::MATERIALS)). A scene may also carry
//! survey readings, interpolated into a dose map ([`survey`](crate::survey)):
//! `"survey": {"method": "rbf", "readings": [{"position": [0.4, 0.1, 0.3], "dose_rate": 2e-3}]}`.

use crate::collision::convert::quat_wxyz_to_matrix;
use crate::collision::mesh_io::read_mesh;
use crate::collision::{Obstacle, ShapeSpec};
use crate::dose::MAX_DOSE_RATE;
use crate::error::{PlanError, Result};
use ftarm_model::spatial::Se3;
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A point source of radiation: its dose rate falls off with the inverse square of distance.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    pub name: String,
    pub position: Vector3<f64>,
    /// Dose rate at 1 m (Sv/h).
    pub dose_rate_at_1m: f64,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    pub name: String,
    pub obstacles: Vec<Obstacle>,
    pub sources: Vec<Source>,
    /// Dose rate everywhere (Sv/h).
    pub background_dose_rate: f64,
    /// A dose-rate map from survey readings, added to the sources' field.
    pub survey: Option<crate::survey::Survey>,
    /// Start and goal configurations when the scene carries them (as the paper's does).
    pub start: Option<Vec<f64>>,
    pub goal: Option<Vec<f64>>,
}

fn err(field: &str, message: impl Into<String>) -> PlanError {
    PlanError::Scene {
        field: field.to_string(),
        message: message.into(),
    }
}

fn number(v: &Value, field: &str) -> Result<f64> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(err(field, format!("expected a finite number, got {v}"))),
    }
}

fn numbers<const N: usize>(v: &Value, field: &str) -> Result<[f64; N]> {
    let a = v
        .as_array()
        .filter(|a| a.len() == N)
        .ok_or_else(|| err(field, format!("expected {N} numbers, got {v}")))?;
    let mut out = [0.0; N];
    for (k, x) in a.iter().enumerate() {
        out[k] = number(x, &format!("{field}[{k}]"))?;
    }
    Ok(out)
}

fn vector(v: &Value, field: &str) -> Result<Vec<f64>> {
    let a = v
        .as_array()
        .ok_or_else(|| err(field, format!("expected a list of numbers, got {v}")))?;
    a.iter()
        .enumerate()
        .map(|(k, x)| number(x, &format!("{field}[{k}]")))
        .collect()
}

/// An error naming the first key of object `o` not in `allowed`: a typo is never ignored.
fn check_keys(o: &Value, field: &str, allowed: &[&str]) -> Result<()> {
    if let Some(map) = o.as_object() {
        if let Some(k) = map.keys().find(|k| !allowed.contains(&k.as_str())) {
            let at = if field.is_empty() {
                k.clone()
            } else {
                format!("{field}.{k}")
            };
            return Err(err(
                &at,
                format!("unknown key (expected one of: {})", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

/// An error when two keys that say the same thing are both given (one would be ignored).
fn one_of(o: &Value, field: &str, a: &str, b: &str) -> Result<()> {
    if o.get(a).is_some() && o.get(b).is_some() {
        return Err(err(
            &format!("{field}.{b}"),
            format!("give {a} or {b}, not both"),
        ));
    }
    Ok(())
}

/// A string field when present (another type is an error naming it).
fn optional_string(o: &Value, key: &str, field: &str) -> Result<Option<String>> {
    match o.get(key) {
        None => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(other) => {
            let at = if field.is_empty() {
                key.to_string()
            } else {
                format!("{field}.{key}")
            };
            Err(err(&at, format!("expected a string, got {other}")))
        }
    }
}

fn get<'a>(o: &'a Value, key: &str, field: &str) -> Result<&'a Value> {
    o.get(key)
        .ok_or_else(|| err(&format!("{field}.{key}"), "missing"))
}

/// Positions beyond [`ftarm_model::limits::MAX_LENGTH`] from the base are outside what the
/// collision queries handle.
fn within_reach(p: &[f64; 3], field: &str) -> Result<()> {
    let limit = ftarm_model::limits::MAX_LENGTH;
    if p.iter().all(|x| x.abs() <= limit) {
        Ok(())
    } else {
        Err(err(
            field,
            format!("{p:?} lies beyond {limit} m of the base, outside what ftarm handles"),
        ))
    }
}

/// The pose of an object: `pose` (4x4), or `position`/`center` with an optional `quat_wxyz`.
fn pose(o: &Value, field: &str) -> Result<Se3> {
    if let Some(m) = o.get("pose") {
        let f = format!("{field}.pose");
        let rows = m
            .as_array()
            .filter(|r| r.len() == 4)
            .ok_or_else(|| err(&f, "expected a 4x4 matrix (list of 4 rows)"))?;
        let mut t = [[0.0; 4]; 4];
        for (i, r) in rows.iter().enumerate() {
            t[i] = numbers::<4>(r, &format!("{f}[{i}]"))?;
        }
        let r = Matrix3::new(
            t[0][0], t[0][1], t[0][2], t[1][0], t[1][1], t[1][2], t[2][0], t[2][1], t[2][2],
        );
        if (r.transpose() * r - Matrix3::identity()).amax() > 1e-6 || r.determinant() < 0.0 {
            return Err(err(&f, "the upper-left 3x3 block is not a rotation"));
        }
        if t[3] != [0.0, 0.0, 0.0, 1.0] {
            return Err(err(&f, "the last row must be [0, 0, 0, 1]"));
        }
        within_reach(&[t[0][3], t[1][3], t[2][3]], &f)?;
        return Ok(Se3::new(r, Vector3::new(t[0][3], t[1][3], t[2][3])));
    }
    let (p, key) = match (o.get("position"), o.get("center")) {
        (Some(p), _) => (numbers::<3>(p, &format!("{field}.position"))?, "position"),
        (None, Some(c)) => (numbers::<3>(c, &format!("{field}.center"))?, "center"),
        (None, None) => ([0.0; 3], "position"),
    };
    within_reach(&p, &format!("{field}.{key}"))?;
    let r = match o.get("quat_wxyz") {
        Some(q) => {
            let f = format!("{field}.quat_wxyz");
            let q = numbers::<4>(q, &f)?;
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n < 1e-9 {
                return Err(err(&f, "a zero quaternion is not a rotation"));
            }
            quat_wxyz_to_matrix(q)
        }
        None => Matrix3::identity(),
    };
    Ok(Se3::new(r, Vector3::from(p)))
}

fn shape(o: &Value, field: &str, base: &Path) -> Result<ShapeSpec> {
    let kind = match o.get("type") {
        Some(t) => t
            .as_str()
            .ok_or_else(|| err(&format!("{field}.type"), "expected a string"))?,
        None => "box",
    };
    let sizes: &[&str] = match kind {
        "box" => &["half_extents", "size"],
        "sphere" => &["radius"],
        "cylinder" | "capsule" => &["radius", "length"],
        "mesh" | "convex_mesh" => &["file", "scale", "convex"],
        other => {
            return Err(err(
                &format!("{field}.type"),
                format!(
                    "unknown shape '{other}' (box, sphere, cylinder, capsule, mesh, convex_mesh)"
                ),
            ));
        }
    };
    let mut allowed = vec![
        "name",
        "type",
        "pose",
        "position",
        "center",
        "quat_wxyz",
        "attenuation",
        "material",
    ];
    allowed.extend_from_slice(sizes);
    check_keys(o, field, &allowed)?;
    one_of(o, field, "half_extents", "size")?;
    one_of(o, field, "position", "center")?;
    for k in ["position", "center", "quat_wxyz"] {
        one_of(o, field, "pose", k)?;
    }
    let half_length = |key: &str| -> Result<f64> {
        Ok(number(get(o, key, field)?, &format!("{field}.{key}"))? / 2.0)
    };
    Ok(match kind {
        "box" => {
            let half_extents = match (o.get("half_extents"), o.get("size")) {
                (Some(h), _) => numbers::<3>(h, &format!("{field}.half_extents"))?,
                (None, Some(s)) => numbers::<3>(s, &format!("{field}.size"))?.map(|x| x / 2.0),
                (None, None) => {
                    return Err(err(
                        &format!("{field}.half_extents"),
                        "missing (or give size)",
                    ));
                }
            };
            ShapeSpec::Box { half_extents }
        }
        "sphere" => ShapeSpec::Sphere {
            radius: number(get(o, "radius", field)?, &format!("{field}.radius"))?,
        },
        "cylinder" => ShapeSpec::Cylinder {
            radius: number(get(o, "radius", field)?, &format!("{field}.radius"))?,
            half_length: half_length("length")?,
        },
        "capsule" => ShapeSpec::Capsule {
            radius: number(get(o, "radius", field)?, &format!("{field}.radius"))?,
            half_length: half_length("length")?,
        },
        "mesh" | "convex_mesh" => {
            let f = format!("{field}.file");
            let file = get(o, "file", field)?
                .as_str()
                .ok_or_else(|| err(&f, "expected a path"))?;
            let path = if Path::new(file).is_absolute() {
                PathBuf::from(file)
            } else {
                base.join(file)
            };
            let scale = match o.get("scale") {
                Some(s) => numbers::<3>(s, &format!("{field}.scale"))?,
                None => [1.0; 3],
            };
            if scale.contains(&0.0) {
                return Err(err(
                    &format!("{field}.scale"),
                    format!("{scale:?}: a zero scale flattens the mesh"),
                ));
            }
            let convex = kind == "convex_mesh"
                || match o.get("convex") {
                    None => false,
                    Some(Value::Bool(b)) => *b,
                    Some(other) => {
                        return Err(err(
                            &format!("{field}.convex"),
                            format!("expected true or false, got {other}"),
                        ));
                    }
                };
            // A file that cannot be read stays a mesh error (an OSError in Python), with the
            // field that named it.
            let (vertices, triangles) = read_mesh(&path, scale).map_err(|e| match e {
                PlanError::Mesh { path, message } => PlanError::Mesh {
                    path,
                    message: format!("{message} (scene field {f})"),
                },
                other => other,
            })?;
            if convex {
                ShapeSpec::ConvexMesh { points: vertices }
            } else {
                ShapeSpec::TriMesh {
                    vertices,
                    triangles,
                }
            }
        }
        other => {
            return Err(err(
                &format!("{field}.type"),
                format!(
                    "unknown shape '{other}' (box, sphere, cylinder, capsule, mesh, convex_mesh)"
                ),
            ));
        }
    })
}

/// `survey`: `{"method": "rbf" (the default) | "idw", "power": p (idw only, 2 by default),
/// "readings": [{"position": [x, y, z], "dose_rate": Sv/h}, ...]}`.
fn survey(v: &Value) -> Result<crate::survey::Survey> {
    use crate::survey::{Interpolation, Survey};
    if !v.is_object() {
        return Err(err("survey", "expected an object"));
    }
    check_keys(v, "survey", &["method", "power", "readings"])?;
    let method = match optional_string(v, "method", "survey")?.as_deref() {
        Some("idw") => Interpolation::InverseDistance {
            power: match v.get("power") {
                Some(p) => number(p, "survey.power")?,
                None => 2.0,
            },
        },
        None | Some("rbf") => {
            if v.get("power").is_some() {
                return Err(err("survey.power", "only the idw method has a power"));
            }
            Interpolation::RadialBasis
        }
        Some(other) => {
            return Err(err(
                "survey.method",
                format!("unknown method '{other}' (idw, rbf)"),
            ));
        }
    };
    let list = get(v, "readings", "survey")?
        .as_array()
        .ok_or_else(|| err("survey.readings", "expected a list"))?;
    let (mut points, mut rates) = (Vec::new(), Vec::new());
    for (i, r) in list.iter().enumerate() {
        let field = format!("survey.readings[{i}]");
        if !r.is_object() {
            return Err(err(&field, "expected an object"));
        }
        check_keys(r, &field, &["position", "dose_rate"])?;
        let f = format!("{field}.position");
        let p = numbers::<3>(get(r, "position", &field)?, &f)?;
        within_reach(&p, &f)?;
        points.push(Vector3::from(p));
        rates.push(number(
            get(r, "dose_rate", &field)?,
            &format!("{field}.dose_rate"),
        )?);
    }
    Survey::new(points, rates, method).map_err(|e| match e {
        PlanError::Input { arg, message } => err(&format!("survey.{arg}"), message),
        other => other,
    })
}

/// An obstacle's shielding: `attenuation` (1/m) or a `material` of
/// [`MATERIALS`](crate::dose::MATERIALS); neither: `None`.
fn shielding(o: &Value, field: &str, shape: &ShapeSpec) -> Result<Option<f64>> {
    one_of(o, field, "attenuation", "material")?;
    let (key, mu) = match (o.get("attenuation"), optional_string(o, "material", field)?) {
        (Some(a), _) => {
            let f = format!("{field}.attenuation");
            let mu = number(a, &f)?;
            if mu < 0.0 {
                return Err(err(&f, format!("must be >= 0 (1/m), got {mu}")));
            }
            ("attenuation", mu)
        }
        (None, Some(name)) => {
            let mu = crate::dose::material_attenuation(&name).ok_or_else(|| {
                let names: Vec<&str> = crate::dose::MATERIALS.iter().map(|(n, _)| *n).collect();
                err(
                    &format!("{field}.material"),
                    format!(
                        "unknown material '{name}' (known: {}; or give attenuation in 1/m)",
                        names.join(", ")
                    ),
                )
            })?;
            ("material", mu)
        }
        (None, None) => return Ok(None),
    };
    if matches!(shape, ShapeSpec::TriMesh { .. }) {
        return Err(err(
            &format!("{field}.{key}"),
            "a non-convex mesh cannot shield (a ray's path through it is not one interval): \
             give type convex_mesh",
        ));
    }
    Ok(Some(mu))
}

impl Scene {
    /// A scene from JSON text; mesh paths are relative to `base_dir`.
    pub fn from_json_str(text: &str, base_dir: &Path) -> Result<Scene> {
        let v: Value = serde_json::from_str(text)
            .map_err(|e| err("(document)", format!("not valid JSON: {e}")))?;
        Scene::from_value(&v, base_dir)
    }

    /// A scene from a JSON file.
    pub fn from_file(path: &Path) -> Result<Scene> {
        let cannot = |message: String| PlanError::Scene {
            field: path.display().to_string(),
            message: format!("cannot read: {message}"),
        };
        let bytes = ftarm_model::limits::read_bounded(path).map_err(|e| cannot(e.to_string()))?;
        let text = String::from_utf8(bytes).map_err(|e| cannot(format!("not UTF-8 text: {e}")))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scene::from_json_str(&text, base).map_err(|e| match e {
            PlanError::Scene { field, message } => PlanError::Scene {
                field: format!("{}: {field}", path.display()),
                message,
            },
            PlanError::Mesh {
                path: mesh,
                message,
            } => PlanError::Mesh {
                path: mesh,
                message: message.replace(
                    "(scene field ",
                    &format!("(scene {}, field ", path.display()),
                ),
            },
            other => other,
        })
    }

    pub fn from_value(v: &Value, base_dir: &Path) -> Result<Scene> {
        if !v.is_object() {
            return Err(err("(document)", "expected an object"));
        }
        // The paper's scene file also documents its robot, frame, joints and floor in words.
        check_keys(
            v,
            "",
            &[
                "name",
                "description",
                "obstacles",
                "boxes",
                "sources",
                "background_dose_rate",
                "survey",
                "start",
                "goal",
                "robot",
                "frame",
                "joint_names",
                "floor",
            ],
        )?;
        let mut scene = Scene {
            name: optional_string(v, "name", "")?.unwrap_or_else(|| "scene".into()),
            ..Scene::default()
        };
        let mut names = std::collections::HashSet::new();
        for key in ["obstacles", "boxes"] {
            let Some(list) = v.get(key) else { continue };
            let list = list.as_array().ok_or_else(|| err(key, "expected a list"))?;
            for (i, o) in list.iter().enumerate() {
                let field = format!("{key}[{i}]");
                if !o.is_object() {
                    return Err(err(&field, "expected an object"));
                }
                let name = match o.get("name") {
                    Some(n) => n
                        .as_str()
                        .ok_or_else(|| err(&format!("{field}.name"), "expected a string"))?
                        .to_string(),
                    None => format!("{key}_{i}"),
                };
                if !names.insert(name.clone()) {
                    return Err(err(
                        &format!("{field}.name"),
                        format!("'{name}' is used twice"),
                    ));
                }
                let shape = shape(o, &field, base_dir)?;
                // Catch bad sizes here, where the field can be named.
                shape.build(&field)?;
                let attenuation = shielding(o, &field, &shape)?;
                scene.obstacles.push(Obstacle {
                    name,
                    shape,
                    pose: pose(o, &field)?,
                    attenuation,
                });
            }
        }
        if let Some(list) = v.get("sources") {
            let list = list
                .as_array()
                .ok_or_else(|| err("sources", "expected a list"))?;
            let mut source_names = std::collections::HashSet::new();
            for (i, s) in list.iter().enumerate() {
                let field = format!("sources[{i}]");
                if !s.is_object() {
                    return Err(err(&field, "expected an object"));
                }
                check_keys(s, &field, &["name", "position", "dose_rate_at_1m"])?;
                let rate = number(
                    get(s, "dose_rate_at_1m", &field)?,
                    &format!("{field}.dose_rate_at_1m"),
                )?;
                if !(0.0..=MAX_DOSE_RATE).contains(&rate) {
                    return Err(err(
                        &format!("{field}.dose_rate_at_1m"),
                        format!("must be 0 to {MAX_DOSE_RATE:e} Sv/h, got {rate}"),
                    ));
                }
                scene.sources.push(Source {
                    name: {
                        let name = optional_string(s, "name", &field)?
                            .unwrap_or_else(|| format!("source_{i}"));
                        if !source_names.insert(name.clone()) {
                            return Err(err(
                                &format!("{field}.name"),
                                format!("'{name}' is used twice"),
                            ));
                        }
                        name
                    },
                    position: {
                        let f = format!("{field}.position");
                        let p = numbers::<3>(get(s, "position", &field)?, &f)?;
                        within_reach(&p, &f)?;
                        Vector3::from(p)
                    },
                    dose_rate_at_1m: rate,
                });
            }
        }
        if let Some(b) = v.get("background_dose_rate") {
            scene.background_dose_rate = number(b, "background_dose_rate")?;
            if !(0.0..=MAX_DOSE_RATE).contains(&scene.background_dose_rate) {
                return Err(err(
                    "background_dose_rate",
                    format!(
                        "must be 0 to {MAX_DOSE_RATE:e} Sv/h, got {}",
                        scene.background_dose_rate
                    ),
                ));
            }
        }
        if let Some(sv) = v.get("survey") {
            scene.survey = Some(survey(sv)?);
        }
        for (key, slot) in [("start", &mut scene.start), ("goal", &mut scene.goal)] {
            if let Some(q) = v.get(key) {
                *slot = Some(vector(q, key)?);
            }
        }
        Ok(scene)
    }
}

/// Scenes shipped with ftarm, by name.
const BUILTIN: &[(&str, &str)] = &[
    (
        "seed3boxes",
        include_str!("../assets/scenes/seed3boxes.json"),
    ),
    (
        "indoor_table",
        include_str!("../assets/scenes/indoor_table.json"),
    ),
    (
        "outdoor_yard",
        include_str!("../assets/scenes/outdoor_yard.json"),
    ),
    ("shelf", include_str!("../assets/scenes/shelf.json")),
];

impl Scene {
    /// A scene shipped with ftarm: `"seed3boxes"` (the paper's Table 1 scene), `"indoor_table"`
    /// and `"outdoor_yard"` (its Figs. 7-8, with a radiation source in the yard), `"shelf"` (a
    /// narrow passage: from one compartment of an open shelf into the one above).
    pub fn builtin(name: &str) -> Result<Scene> {
        let text = BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| {
                let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
                err(
                    "name",
                    format!(
                        "unknown built-in scene '{name}' (available: {})",
                        names.join(", ")
                    ),
                )
            })?;
        Scene::from_json_str(text, Path::new("."))
    }

    /// Names of the scenes shipped with ftarm.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_field() {
        let bad = [
            (
                r#"{"obstacles": [{"type": "box", "half_extents": [1, 2]}]}"#,
                "obstacles[0].half_extents",
            ),
            (
                r#"{"obstacles": [{"type": "sphere"}]}"#,
                "obstacles[0].radius",
            ),
            (
                r#"{"obstacles": [{"type": "cone", "radius": 1}]}"#,
                "obstacles[0].type",
            ),
            (
                r#"{"boxes": [{"half_extents": [1, 1, 1], "quat_wxyz": [0, 0, 0, 0]}]}"#,
                "boxes[0].quat_wxyz",
            ),
            (
                r#"{"obstacles": [{"type": "box", "size": [1, 1, 1], "pose": [[1,0,0,0],[0,1,0,0],[0,0,2,0],[0,0,0,1]]}]}"#,
                "obstacles[0].pose",
            ),
            (
                r#"{"obstacles": [{"type": "mesh", "file": "nowhere.stl"}]}"#,
                "obstacles[0].file",
            ),
            (
                r#"{"sources": [{"position": [0, 0, 0], "dose_rate_at_1m": -1}]}"#,
                "sources[0].dose_rate_at_1m",
            ),
            (
                r#"{"obstacles": [{"type": "capsule", "radius": 0.1, "length": "long"}]}"#,
                "obstacles[0].length",
            ),
            (
                r#"{"obstacles": [{"name": "a", "size": [1, 1, 1]}, {"name": "a", "size": [1, 1, 1]}]}"#,
                "obstacles[1].name",
            ),
            (
                r#"{"obstacles": [{"size": [1, 1, 1], "material": "unobtainium"}]}"#,
                "obstacles[0].material",
            ),
            (
                r#"{"survey": {"readings": [{"position": [0, 0, 0], "dose_rate": 1e-3}, {"position": [1, 0, 0], "dose_rate": -1}]}}"#,
                "survey.readings[1].dose_rate",
            ),
            (
                r#"{"survey": {"method": "kriging", "readings": []}}"#,
                "survey.method",
            ),
            (
                r#"{"survey": {"method": "rbf", "power": 3, "readings": []}}"#,
                "survey.power",
            ),
            (
                r#"{"survey": {"readings": [{"position": [0, 0], "dose_rate": 1}]}}"#,
                "survey.readings[0].position",
            ),
            (
                r#"{"obstacles": [{"size": [1, 1, 1], "attenuation": -3}]}"#,
                "obstacles[0].attenuation",
            ),
            (
                r#"{"obstacles": [{"size": [1, 1, 1], "attenuation": 3, "material": "lead"}]}"#,
                "obstacles[0].material",
            ),
        ];
        for (text, field) in bad {
            let e = Scene::from_json_str(text, Path::new("."))
                .unwrap_err()
                .to_string();
            assert!(e.contains(field), "{text}: {e}");
        }
    }

    #[test]
    fn obstacles_shield_by_material_or_coefficient_and_others_do_not() {
        let text = r#"{"obstacles": [
            {"name": "wall", "size": [0.1, 1, 1], "material": "Lead"},
            {"name": "slab", "size": [0.1, 1, 1], "attenuation": 12.5},
            {"name": "crate", "size": [0.1, 1, 1]}]}"#;
        let s = Scene::from_json_str(text, Path::new(".")).unwrap();
        let mu: Vec<Option<f64>> = s.obstacles.iter().map(|o| o.attenuation).collect();
        assert_eq!(mu, vec![Some(126.0), Some(12.5), None]);
    }

    #[test]
    fn reads_every_kind_and_the_papers_format() {
        let text = r#"{"name": "t", "obstacles": [
            {"name": "b", "type": "box", "size": [0.2, 0.4, 0.6], "position": [1, 2, 3]},
            {"name": "s", "type": "sphere", "radius": 0.1},
            {"name": "c", "type": "cylinder", "radius": 0.1, "length": 0.5, "quat_wxyz": [0, 1, 0, 0]},
            {"name": "k", "type": "capsule", "radius": 0.1, "length": 0.5}],
          "boxes": [{"name": "p", "center": [0.4, 0.4, 0.1], "half_extents": [0.1, 0.1, 0.1]}],
          "sources": [{"position": [0, 0, 1], "dose_rate_at_1m": 0.5}],
          "background_dose_rate": 1e-6, "start": [0, 1], "goal": [1, 0]}"#;
        let s = Scene::from_json_str(text, Path::new(".")).unwrap();
        assert_eq!(s.obstacles.len(), 5);
        assert_eq!(
            s.obstacles[0].shape,
            ShapeSpec::Box {
                half_extents: [0.1, 0.2, 0.3]
            }
        );
        assert_eq!(s.obstacles[0].pose.translation, Vector3::new(1.0, 2.0, 3.0));
        // 180 degrees about x.
        assert!((s.obstacles[2].pose.rotation[(1, 1)] + 1.0).abs() < 1e-12);
        assert_eq!(
            s.obstacles[3].shape,
            ShapeSpec::Capsule {
                radius: 0.1,
                half_length: 0.25
            }
        );
        assert_eq!(s.sources[0].dose_rate_at_1m, 0.5);
        assert_eq!(s.start, Some(vec![0.0, 1.0]));
    }
}
