//! Where a study's grids are simulated: one environment file for every dataset, or a generated
//! building per dataset (each dataset a different building of the same description, from the
//! dataset's seed), so that verdicts can hold across buildings as well as across draws.

use crate::error::Result;
use crate::files::environment::load_environment;
use crate::seeds::derive_seed;
use placelearn_sim::{
    BuildingParams, BuildingVariation, BuildingWidths, Environment, generate_building,
    generate_varied_building,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Stream tag: the layout of dataset `d`'s generated building.
const STREAM_BUILDING: u64 = 7;

/// A generated building as an experiment file describes it (the seed comes from the dataset).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratedSpec {
    /// Rooms (2 to 500), one place each.
    pub rooms: usize,
    /// Also make places of the corridors.
    #[serde(default)]
    pub corridor_places: bool,
}

/// The `environment` of an experiment file: a path (TOML, map YAML) relative to the file, or
/// `{ generated = { rooms = 64 } }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum EnvironmentSource {
    /// An environment file.
    File(PathBuf),
    /// A generated building per dataset.
    Generated {
        /// Its description.
        generated: GeneratedSpec,
    },
}

impl EnvironmentSource {
    /// The source with a file path resolved against `base_dir` (the experiment file's folder).
    pub fn resolved(&self, base_dir: &Path) -> Self {
        match self {
            EnvironmentSource::File(p) => EnvironmentSource::File(base_dir.join(p)),
            generated => generated.clone(),
        }
    }

    /// What is wrong when the source, as written in an experiment file in `base_dir`, is a file
    /// that does not exist: the key, the path as written and as resolved, and for a relative
    /// path that it resolves against the experiment file's folder. `None` when nothing is.
    pub fn missing_file(&self, base_dir: &Path) -> Option<String> {
        let EnvironmentSource::File(written) = self else {
            return None;
        };
        let resolved = base_dir.join(written);
        if resolved.exists() {
            return None;
        }
        let how = if written.is_absolute() {
            String::new()
        } else {
            let folder = if base_dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                base_dir
            };
            format!(
                " (a relative environment path resolves against the experiment file's folder, {}, \
                 not the current directory)",
                folder.display()
            )
        };
        Some(format!(
            "environment = {:?}: no such file {}{how}",
            written.display().to_string(),
            resolved.display()
        ))
    }

    /// The file, if the source is one.
    pub fn path(&self) -> Option<&Path> {
        match self {
            EnvironmentSource::File(p) => Some(p),
            EnvironmentSource::Generated { .. } => None,
        }
    }

    /// The building parameters of dataset `d` of a study seeded `study_seed` (generated
    /// sources only).
    fn building(spec: GeneratedSpec, study_seed: u64, d: usize) -> BuildingParams {
        BuildingParams {
            rooms: spec.rooms,
            seed: derive_seed(study_seed, &[STREAM_BUILDING, d as u64]),
            corridor_places: spec.corridor_places,
        }
    }

    /// What identifies dataset `d`'s environment: the file's path, or the generated building's
    /// parameters with its seed.
    pub fn identity(&self, study_seed: u64, d: usize) -> String {
        match self {
            EnvironmentSource::File(p) => p.display().to_string(),
            EnvironmentSource::Generated { generated } => {
                let b = Self::building(*generated, study_seed, d);
                format!(
                    "generated:rooms={}:corridor_places={}:seed={}",
                    b.rooms, b.corridor_places, b.seed
                )
            }
        }
    }

    /// [`identity`](Self::identity) of dataset `d`'s building made alike by `variation` (the
    /// same as `identity` when nothing is varied).
    pub fn varied_identity(
        &self,
        study_seed: u64,
        d: usize,
        variation: &BuildingVariation,
    ) -> String {
        match variation.is_default() {
            true => self.identity(study_seed, d),
            false => format!("{}:{}", self.identity(study_seed, d), variation.tag()),
        }
    }

    /// [`load`](Self::load) of dataset `d`'s building made alike by `variation`; an environment
    /// file cannot be varied.
    pub fn load_varied(
        &self,
        study_seed: u64,
        d: usize,
        variation: &BuildingVariation,
    ) -> Result<Environment> {
        if variation.is_default() {
            return self.load(study_seed, d);
        }
        match self {
            EnvironmentSource::File(p) => Err(crate::error::HarnessError::config(
                p,
                format!(
                    "[building] ({}) varies a generated building; this environment is a file: use environment = {{ generated = {{ rooms = N }} }}",
                    variation.tag()
                ),
            )),
            EnvironmentSource::Generated { generated } => {
                let params = Self::building(*generated, study_seed, d);
                let layout =
                    generate_varied_building(&params, &BuildingWidths::default(), variation)?;
                Ok(layout.spec.build()?)
            }
        }
    }

    /// Whether every dataset has the same environment.
    pub fn is_shared(&self) -> bool {
        matches!(self, EnvironmentSource::File(_))
    }

    /// Loads (or generates) dataset `d`'s environment.
    pub fn load(&self, study_seed: u64, d: usize) -> Result<Environment> {
        match self {
            EnvironmentSource::File(p) => load_environment(p),
            EnvironmentSource::Generated { generated } => {
                let spec = generate_building(&Self::building(*generated, study_seed, d))?;
                Ok(spec.build()?)
            }
        }
    }

    /// The bytes a resumed result must match: the file's content, or the generated building's
    /// description.
    pub fn fingerprint_bytes(&self) -> Result<Vec<u8>> {
        match self {
            EnvironmentSource::File(p) => {
                std::fs::read(p).map_err(|e| crate::error::HarnessError::io(p, e))
            }
            EnvironmentSource::Generated { generated } => Ok(format!(
                "generated:rooms={}:corridor_places={}",
                generated.rooms, generated.corridor_places
            )
            .into_bytes()),
        }
    }
}

impl std::fmt::Display for EnvironmentSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EnvironmentSource::File(p) => write!(f, "{}", p.display()),
            EnvironmentSource::Generated { generated } => write!(
                f,
                "a generated building of {} rooms per dataset",
                generated.rooms
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generated_buildings_differ_by_dataset_and_repeat_by_seed() {
        let src = EnvironmentSource::Generated {
            generated: GeneratedSpec {
                rooms: 6,
                corridor_places: false,
            },
        };
        assert_ne!(src.identity(1, 0), src.identity(1, 1));
        assert_eq!(src.identity(1, 0), src.identity(1, 0));
        let a = src.load(1, 0).unwrap();
        assert_eq!(a.places().len(), 6);
        assert_eq!(
            format!("{:?}", src.load(1, 0).unwrap().walls()),
            format!("{:?}", a.walls())
        );
        let file = EnvironmentSource::File("x.toml".into()).resolved(Path::new("experiments"));
        assert_eq!(file.path(), Some(Path::new("experiments/x.toml")));
        assert!(file.is_shared() && !src.is_shared());
    }

    #[test]
    fn both_forms_parse_from_toml() {
        #[derive(Deserialize)]
        struct F {
            environment: EnvironmentSource,
        }
        let f: F = toml::from_str("environment = \"../configs/office.toml\"").unwrap();
        assert!(matches!(f.environment, EnvironmentSource::File(_)));
        let f: F = toml::from_str("environment = { generated = { rooms = 12 } }").unwrap();
        assert_eq!(
            f.environment,
            EnvironmentSource::Generated {
                generated: GeneratedSpec {
                    rooms: 12,
                    corridor_places: false
                }
            }
        );
    }
}
