//! What a dataset and a score matrix depend on, as typed keys for the caches of the study runner,
//! and the fingerprint that names a condition's partial results. Keys and fingerprints are built
//! from one canonical serialisation (TOML of the checked settings), never from `Debug` strings.

use crate::settings::checked::{CheckedSettings, SimulationSettings};
use placelearn_learner::{Metric, RecognizerSpec, RegistrationWindow, RotationWindow};
use serde::Serialize;
use sha2::{Digest, Sha256};

/// The settings that decide what a grid looks like (everything but the learner), serialised.
#[derive(Serialize)]
struct GridMaking<'a> {
    robot: &'a placelearn_sim::RobotSpec,
    sonar: &'a placelearn_sim::SonarParams,
    strategy: &'a placelearn_grid::SensingStrategy,
    geometry: placelearn_grid::GridGeometry,
    clamp_log_odds: f32,
    #[serde(skip_serializing_if = "crate::settings::raw::is_zero")]
    smooth_sigma_cells: f64,
    sensor_model: &'a placelearn_grid::SensorModel,
    #[serde(skip_serializing_if = "crate::settings::ChangeSettings::is_none")]
    change: &'a crate::settings::ChangeSettings,
}

/// Canonical text of a serialisable value: TOML, fields in declaration order, floats in their
/// shortest exact form.
pub(crate) fn canonical<T: Serialize>(value: &T) -> String {
    toml::to_string(value).expect("checked settings serialise to TOML")
}

/// Everything the grids of a dataset depend on.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct DatasetKey {
    /// The environment (see `EnvironmentSource::identity`).
    pub environment: String,
    /// Canonical text of the grid-making settings.
    pub grid_making: String,
    /// The places, in protocol order.
    pub places: Vec<String>,
    /// Grids per place.
    pub grids_per_place: usize,
    /// What shapes the place regions (`ProtocolSettings::place_shape_bits`).
    pub place_shape_bits: [u64; 2],
    /// The dataset's seed.
    pub seed: u64,
    /// Whether the world changes between days (`[change]`; its amounts are in `grid_making`).
    pub changes_world: bool,
}

impl DatasetKey {
    /// The key of the dataset seeded `seed` of `settings` in the environment identified by
    /// `environment`.
    pub fn new(environment: &str, settings: &CheckedSettings, seed: u64) -> Self {
        let s: &SimulationSettings = settings.simulation();
        Self {
            environment: environment.to_string(),
            grid_making: canonical(&GridMaking {
                robot: s.robot(),
                sonar: s.sonar(),
                strategy: s.strategy(),
                geometry: s.geometry(),
                clamp_log_odds: s.clamp_log_odds(),
                smooth_sigma_cells: s.smooth_sigma_cells(),
                sensor_model: s.sensor_model(),
                change: s.change(),
            }),
            places: crate::simulate::dataset::dataset_places(settings.protocol(), seed),
            grids_per_place: settings.protocol().grids_per_place,
            place_shape_bits: settings.protocol().place_shape_bits(),
            seed,
            changes_world: !s.change().is_none(),
        }
    }
}

impl DatasetKey {
    /// Whether this dataset is the first places of `other`'s (all else equal): its grids are
    /// then the first grids of `other` (place-major), because grid `i` of a place depends only
    /// on the place, `i` and the seed. Never under change in the world: a day's world keeps
    /// every scan position of the dataset's grids on that day clear, so it depends on the
    /// dataset's places.
    pub fn is_prefix_of(&self, other: &DatasetKey) -> bool {
        !self.changes_world
            && other.places.starts_with(&self.places)
            && self.all_but_places() == other.all_but_places()
    }

    /// Every field but the places: equal for two keys one of which is a prefix of the other.
    pub(crate) fn all_but_places(&self) -> (&str, &str, usize, [u64; 2], u64, bool) {
        let DatasetKey {
            environment,
            grid_making,
            places: _,
            grids_per_place,
            place_shape_bits,
            seed,
            changes_world,
        } = self;
        (
            environment,
            grid_making,
            *grids_per_place,
            *place_shape_bits,
            *seed,
            *changes_world,
        )
    }
}

/// The cell match of a score matrix, exactly (the threshold by its bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MetricKey {
    /// Ternary F with threshold `tau` (its `f32` bits).
    Ternary {
        /// `tau.to_bits()`.
        tau_bits: u32,
    },
    /// Moravec/Blackwell.
    MoravecBlackwell,
    /// Moravec/Blackwell in another log base.
    MoravecBlackwellBase {
        /// The base.
        base: placelearn_learner::MbLogBase,
    },
}

impl From<Metric> for MetricKey {
    fn from(m: Metric) -> Self {
        match m {
            Metric::Ternary { tau } => MetricKey::Ternary {
                tau_bits: tau.to_bits(),
            },
            Metric::MoravecBlackwell => MetricKey::MoravecBlackwell,
            Metric::MoravecBlackwellBase { base } => MetricKey::MoravecBlackwellBase { base },
        }
    }
}

/// A rotation window as a key: its window and step, `f64` bits.
pub fn rotation_bits(rotations: RotationWindow) -> [u64; 2] {
    [
        rotations.rotation_window_deg.to_bits(),
        rotations.rotation_step_deg.to_bits(),
    ]
}

/// Everything a score matrix depends on.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct MatrixKey {
    /// Its dataset.
    pub dataset: DatasetKey,
    /// The cell match.
    pub metric: MetricKey,
    /// The registration window.
    pub window: RegistrationWindow,
    /// The rotations searched: window and step (`f64` bits).
    pub rotation_bits: [u64; 2],
}

impl MatrixKey {
    /// The key of the score matrix of `settings`' dataset, metric and window.
    pub fn new(dataset: DatasetKey, settings: &CheckedSettings) -> Self {
        Self {
            dataset,
            metric: settings.metric().into(),
            window: settings.window(),
            rotation_bits: rotation_bits(settings.rotations()),
        }
    }

    /// Whether `other` registers with the same metric, window and rotations (its dataset may
    /// differ).
    pub fn same_registration(&self, other: &MatrixKey) -> bool {
        self.metric == other.metric
            && self.window == other.window
            && self.rotation_bits == other.rotation_bits
    }
}

/// Everything a condition's rows depend on, hashed (SHA-256, first 16 hex digits): the
/// environment's identity and bytes, the checked settings, the seed and this build's version,
/// and the method of a baselines study's condition (its canonical parameters).
/// A rerun after any edit gets another fingerprint, so stale partial results are never reused.
/// `records_heading` (the study records heading errors, which depends on its other conditions)
/// adds a part only when true, so the fingerprints of studies without a heading are unchanged.
pub fn condition_fingerprint(
    environment: &str,
    environment_bytes: &[u8],
    settings: &CheckedSettings,
    seed: u64,
    method: Option<&RecognizerSpec>,
    records_heading: bool,
) -> String {
    let mut h = Sha256::new();
    let method = method.map(canonical);
    let heading: &[u8] = if records_heading { b"heading" } else { b"" };
    for part in [
        environment.as_bytes(),
        environment_bytes,
        canonical(settings).as_bytes(),
        seed.to_string().as_bytes(),
        env!("CARGO_PKG_VERSION").as_bytes(),
    ]
    .into_iter()
    .chain(method.as_deref().map(str::as_bytes))
    .chain((!heading.is_empty()).then_some(heading))
    {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part);
    }
    hex(&h.finalize()[..8])
}

/// Bytes as lower-case hexadecimal digits.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The simulation cache's id of an environment, from its identity
/// (`EnvironmentSource::identity`): also the group its ranges and evidence are held in.
pub(crate) fn environment_id(identity: &str) -> u64 {
    crate::seeds::derive_seed(0, &identity.bytes().map(u64::from).collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::raw::Settings;

    fn checked(s: &Settings) -> CheckedSettings {
        let places: Vec<&str> = s.protocol.places.iter().map(String::as_str).collect();
        s.check(&places).unwrap()
    }

    #[test]
    fn the_learner_does_not_change_the_dataset_but_changes_the_matrix() {
        let a = Settings::default();
        let mut b = a.clone();
        b.learner.tau = 0.5;
        let (ka, kb) = (
            DatasetKey::new("e.toml", &checked(&a), 1),
            DatasetKey::new("e.toml", &checked(&b), 1),
        );
        assert_eq!(ka, kb);
        assert_ne!(
            MatrixKey::new(ka, &checked(&a)),
            MatrixKey::new(kb, &checked(&b))
        );
        let mut c = a.clone();
        c.sonar.error = 0.3;
        assert_ne!(
            DatasetKey::new("e.toml", &checked(&a), 1),
            DatasetKey::new("e.toml", &checked(&c), 1)
        );
    }

    #[test]
    fn the_compass_changes_the_dataset_and_the_rotations_the_matrix() {
        let a = Settings::default();
        let key = |s: &Settings| DatasetKey::new("e.toml", &checked(s), 1);
        let mut compass = a.clone();
        compass.robot.compass_error_deg = 5.0;
        assert_ne!(key(&a), key(&compass));
        let mut gaussian = compass.clone();
        gaussian.robot.compass_error_model = placelearn_sim::ErrorModel::Gaussian;
        assert_ne!(key(&compass), key(&gaussian));
        let mut rotated = a.clone();
        rotated.learner.rotation_window_deg = 10.0;
        assert_eq!(key(&a), key(&rotated));
        let (ma, mr) = (
            MatrixKey::new(key(&a), &checked(&a)),
            MatrixKey::new(key(&rotated), &checked(&rotated)),
        );
        assert!(!ma.same_registration(&mr));
        let mut step = rotated.clone();
        step.learner.rotation_step_deg = 2.5;
        assert!(!mr.same_registration(&MatrixKey::new(key(&step), &checked(&step))));
        assert!(ma.same_registration(&ma.clone()));
    }

    /// Change in the world changes the dataset (and so every matrix of it) and stops prefix
    /// sharing; without change the key is as before (no change text in it).
    #[test]
    fn change_in_the_world_changes_the_dataset_and_is_never_a_prefix() {
        let a = Settings::default();
        let key = |s: &Settings| DatasetKey::new("e.toml", &checked(s), 1);
        assert!(!key(&a).grid_making.contains("change"));
        let mut moved = a.clone();
        moved.change.displacement_m = 0.5;
        let mut further = moved.clone();
        further.change.displacement_m = 1.0;
        let mut removed = a.clone();
        removed.change.removal = 0.5;
        let keys = [key(&a), key(&moved), key(&further), key(&removed)];
        for (i, k) in keys.iter().enumerate() {
            for other in &keys[i + 1..] {
                assert_ne!(k, other);
            }
        }
        let mut days_only = a.clone();
        days_only.change.days = Some(2);
        assert_eq!(
            key(&days_only),
            key(&a),
            "days without change change nothing"
        );
        let mut fewer = moved.clone();
        fewer.protocol.places.truncate(3);
        fewer.protocol.n_train = 15;
        assert!(!key(&fewer).is_prefix_of(&key(&moved)));
        let mut plain_fewer = a.clone();
        plain_fewer.protocol.places.truncate(3);
        plain_fewer.protocol.n_train = 15;
        assert!(key(&plain_fewer).is_prefix_of(&key(&a)));
    }

    #[test]
    fn fingerprints_change_with_any_input_and_are_stable() {
        let s = checked(&Settings::default());
        let f = condition_fingerprint("e.toml", b"walls", &s, 1, None, false);
        assert_eq!(f.len(), 16);
        assert_eq!(
            f,
            condition_fingerprint("e.toml", b"walls", &s, 1, None, false)
        );
        assert_ne!(
            f,
            condition_fingerprint("e.toml", b"wall", &s, 1, None, false)
        );
        assert_ne!(
            f,
            condition_fingerprint("e.toml", b"walls", &s, 2, None, false)
        );
        assert_ne!(
            f,
            condition_fingerprint("e.toml", b"walls", &s, 1, None, true)
        );
        let mut other = Settings::default();
        other.protocol.runs = 399;
        assert_ne!(
            f,
            condition_fingerprint("e.toml", b"walls", &checked(&other), 1, None, false)
        );
        let elden: RecognizerSpec = toml::from_str("kind = \"elden\"").unwrap();
        let sc: RecognizerSpec = toml::from_str("kind = \"scan-context\"").unwrap();
        let with =
            |m: &RecognizerSpec| condition_fingerprint("e.toml", b"walls", &s, 1, Some(m), false);
        assert_ne!(f, with(&elden));
        assert_ne!(with(&elden), with(&sc));
        assert_eq!(with(&sc), with(&sc));
    }
}
