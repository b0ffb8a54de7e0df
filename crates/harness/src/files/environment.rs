//! Loading environment files (`configs/*.toml`, or a map: see `map_environment_file`) with
//! errors that name the file.

use crate::error::{HarnessError, Result};
use crate::files::toml_file::load_toml;
use placelearn_sim::{Environment, EnvironmentSpec};
use std::path::Path;

/// Reads, parses and validates an environment file: a TOML of walls, obstacles and places, a
/// TOML naming an occupancy map (`map = "…yaml"`), or a bare map_server YAML.
pub fn load_environment(path: &Path) -> Result<Environment> {
    if let Some(env) = crate::files::map_environment::load_if_map_environment(path)? {
        return Ok(env);
    }
    let spec: EnvironmentSpec = load_toml(path)?;
    spec.build()
        .map_err(|e| HarnessError::config(path, e.to_string()))
}

/// The place names of an environment file.
pub fn place_names(path: &Path) -> Result<Vec<String>> {
    Ok(load_environment(path)?
        .places()
        .iter()
        .map(|p| p.name.clone())
        .collect())
}
