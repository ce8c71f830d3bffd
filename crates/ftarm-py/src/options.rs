//! Options arguments: an options object of `ftarm.options` (or a dict with the same keys) read
//! as the scenario schema's typed section, with the schema's errors.

use crate::errors::ftarm_error;
use pyo3::prelude::*;
use serde::de::DeserializeOwned;

/// `value` (an options object of the scenario's `section`, or a dict with its keys) as the
/// section's type `T`, for the argument `arg` of the function `source`. A `section` of
/// tagged tables (`planner`, `controller`) takes any of its options classes; an options
/// object of another section, an unknown key or a wrong type is an error that begins with
/// `arg` (a `ScenarioError` at `arg.field` for the last two). An empty `section`: plain
/// values only (the fault dicts).
pub fn section_from_py<T: DeserializeOwned>(
    value: &Bound<'_, PyAny>,
    arg: &str,
    source: &str,
    section: &str,
) -> PyResult<T> {
    let mut value = value.clone();
    if value.hasattr("_scenario_entry")? {
        let given: String = value.getattr("section")?.extract()?;
        let tagged = given.split_once('.').map(|(head, _)| head) == Some(section);
        if !(tagged || given == section) {
            return Err(crate::errors::input_error(format!(
                "{arg}: expected the options of [{section}], got {} (the options of [{given}])",
                value.get_type().name()?
            )));
        }
        if !tagged {
            value = value.call_method0("to_dict")?;
        }
    }
    let err = |field: &str, message: String| {
        let at = match field {
            "(document)" => arg.to_string(),
            f if f.starts_with('[') => format!("{arg}{f}"),
            f => format!("{arg}.{f}"),
        };
        Python::attach(|py| ftarm_error(py, "ScenarioError", format!("{at}: {message}")))
    };
    let json = crate::scene::to_json_as(&value, &err)?;
    ftarm_system::scenario::sections::read(json, source, arg).map_err(argument_error)
}

/// A system error about an argument's value: a `ScenarioError` that begins with the field's
/// path (`faults[0].joint: ...`), as the other argument errors begin with the argument.
pub fn argument_error(e: ftarm_system::SystemError) -> PyErr {
    match e {
        ftarm_system::SystemError::Scenario { path, message, .. } => {
            Python::attach(|py| ftarm_error(py, "ScenarioError", format!("{path}: {message}")))
        }
        other => crate::system::system_to_py(other),
    }
}

/// Refuses the keyword arguments in `given` that are set when `arg` is an options object:
/// those values belong in it.
pub fn refuse_keywords(given: &[(&str, bool)], arg: &str, example: &str) -> PyResult<()> {
    match given.iter().find(|(_, set)| *set) {
        Some((name, _)) => Err(crate::errors::input_error(format!(
            "{name}: give it in the options object of `{arg}` ({example}), not as a keyword, \
             when `{arg}` is an options object"
        ))),
        None => Ok(()),
    }
}
