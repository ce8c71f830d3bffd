//! `[scene]`: a built-in scene or a scene file, plus obstacles and sources given inline with
//! the keys of a scene file.

use crate::error::{Result, field};
use ftarm_plan::Scene;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The scene: `builtin` or `file` (or neither: empty), then `obstacles`, `sources`,
/// `background_dose_rate` and `survey` added to it, each entry as in a scene file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneSpec {
    /// A scene shipped with ftarm (`seed3boxes`, `indoor_table`, `outdoor_yard`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub builtin: Option<String>,
    /// A scene file (JSON, relative to the scenario's folder).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
    /// More obstacles, each with a scene file's keys.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<serde_json::Value>,
    /// More point sources (`position`, `dose_rate_at_1m` in Sv/h, `name`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sources: Vec<serde_json::Value>,
    /// A uniform dose rate (Sv/h) replacing the scene's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub background_dose_rate: Option<f64>,
    /// Survey readings (a scene file's `survey`: `method`, `power`, `readings`) replacing the
    /// scene's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub survey: Option<serde_json::Value>,
}

impl SceneSpec {
    pub(crate) fn validate(&self, source_name: &str) -> Result<()> {
        if self.builtin.is_some() && self.file.is_some() {
            return Err(field(
                source_name,
                "scene.file",
                "give builtin or file, not both",
            ));
        }
        Ok(())
    }

    /// The scene it names; relative paths resolve against `base_dir`. Errors in the inline
    /// entries name them under `scene.` (`scene.obstacles[1].radius`).
    pub fn load(&self, source_name: &str, base_dir: &Path) -> Result<Scene> {
        let mut scene = match (&self.builtin, &self.file) {
            (Some(name), _) => Scene::builtin(name)?,
            (None, Some(file)) => Scene::from_file(&base_dir.join(file))?,
            (None, None) => Scene::default(),
        };
        let mut extra = serde_json::Map::new();
        extra.insert("obstacles".into(), self.obstacles.clone().into());
        extra.insert("sources".into(), self.sources.clone().into());
        if let Some(b) = self.background_dose_rate {
            extra.insert("background_dose_rate".into(), b.into());
        }
        if let Some(sv) = &self.survey {
            extra.insert("survey".into(), sv.clone());
        }
        let more =
            Scene::from_value(&serde_json::Value::Object(extra), base_dir).map_err(
                |e| match e {
                    ftarm_plan::PlanError::Scene { field: f, message } => {
                        field(source_name, &format!("scene.{f}"), message)
                    }
                    other => other.into(),
                },
            )?;
        append_unique(
            &mut scene.obstacles,
            more.obstacles,
            |o| &o.name,
            ("obstacles", "an obstacle"),
            source_name,
        )?;
        append_unique(
            &mut scene.sources,
            more.sources,
            |s| &s.name,
            ("sources", "a source"),
            source_name,
        )?;
        if self.background_dose_rate.is_some() {
            scene.background_dose_rate = more.background_dose_rate;
        }
        if self.survey.is_some() {
            scene.survey = more.survey;
        }
        Ok(scene)
    }
}

/// Append `more` to `list` (the scene's obstacles or sources), refusing a name it already has;
/// `key` is the field (`obstacles`), `noun` what one entry is (`an obstacle`).
fn append_unique<T>(
    list: &mut Vec<T>,
    more: Vec<T>,
    name: impl Fn(&T) -> &String,
    (key, noun): (&str, &str),
    source_name: &str,
) -> Result<()> {
    for (k, item) in more.into_iter().enumerate() {
        if list.iter().any(|x| name(x) == name(&item)) {
            return Err(field(
                source_name,
                &format!("scene.{key}[{k}].name"),
                format!("'{}' is already {noun} of the scene", name(&item)),
            ));
        }
        list.push(item);
    }
    Ok(())
}
