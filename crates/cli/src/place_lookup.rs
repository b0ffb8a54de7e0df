//! A place named on the command line, looked up in an environment (the sim's
//! `Environment::place_index`), with an error that names the environment file, lists its places
//! briefly and suggests the name meant when only spelling differs (`room 3` for `room-3`).

use anyhow::{Result, anyhow};
use placelearn_sim::{Environment, SimError};
use std::path::Path;

/// Places listed in full in an unknown-place error; longer lists show their ends.
const LISTED_IN_FULL: usize = 12;

/// A name folded for a lenient comparison: lower case, spaces and underscores as hyphens.
fn folded(name: &str) -> String {
    name.trim()
        .to_lowercase()
        .chars()
        .map(|c| if c == ' ' || c == '_' { '-' } else { c })
        .collect()
}

/// The index of the place called `name` in `env` (loaded from `env_path`), or an error naming
/// the file, the places it defines and a near match.
pub fn place_index(env: &Environment, env_path: &Path, name: &str) -> Result<usize> {
    match env.place_index(name) {
        Ok(i) => Ok(i),
        Err(SimError::UnknownPlace { .. }) => Err(unknown_place(env, env_path, name)),
        Err(e) => Err(e.into()),
    }
}

fn unknown_place(env: &Environment, env_path: &Path, name: &str) -> anyhow::Error {
    let names: Vec<&str> = env.places().iter().map(|p| p.name.as_str()).collect();
    let listed = if names.len() <= LISTED_IN_FULL {
        names.join(", ")
    } else {
        format!(
            "{}, …, {}",
            names[..LISTED_IN_FULL - 2].join(", "),
            names[names.len() - 2..].join(", ")
        )
    };
    let hint = names
        .iter()
        .find(|n| folded(n) == folded(name))
        .map_or(String::new(), |n| format!(" (did you mean {n:?}?)"));
    if names.is_empty() {
        return anyhow!(
            "{}: unknown place {name:?}: the environment defines no places",
            env_path.display()
        );
    }
    anyhow!(
        "{}: unknown place {name:?}{hint}; the environment defines {} places: {listed}",
        env_path.display(),
        names.len()
    )
}

/// The indices of the places `names` in `env` (every place, in file order, when `names` is
/// empty), each looked up as [`place_index`] does.
pub fn place_indices(env: &Environment, env_path: &Path, names: &[String]) -> Result<Vec<usize>> {
    if names.is_empty() {
        return Ok((0..env.places().len()).collect());
    }
    names
        .iter()
        .map(|n| place_index(env, env_path, n))
        .collect()
}
