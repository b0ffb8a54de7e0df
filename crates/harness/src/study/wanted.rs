//! What the conditions still to run will ask the study runner for: their environments, the keys
//! of their datasets, sensed datasets and score matrices, and which of those datasets can start a grid from another
//! grid's first-position evidence. The runner forgets every environment, cached dataset and
//! matrix that no wanted key can use, and the simulation cache's ranges and evidence of every environment no
//! wanted dataset still has to be simulated in, so a full reproduction holds one study's working
//! set at a time instead of every study's (the results do not depend on what is cached: every
//! cache is keyed by content and exact).

use crate::experiment::file::{Condition, Experiment, FigureKind, StudyKind};
use crate::seeds::dataset_seed;
use crate::settings::raw::ProtocolSettings;
use crate::study::cache_keys::{DatasetKey, MatrixKey, environment_id, rotation_bits};
use placelearn_learner::{Metric, RecognizerSpec, RotationWindow};
use std::collections::HashSet;
use std::sync::Arc;

/// Dataset `d` of a condition: its seed, its environment's identity and its cache key.
pub(crate) fn dataset_key(exp: &Experiment, c: &Condition, d: usize) -> (u64, String, DatasetKey) {
    let seed = dataset_seed(exp.file.seed, d);
    let identity = condition_identity(exp, c, d);
    let key = DatasetKey::new(&identity, &c.settings, seed);
    (seed, identity, key)
}

/// The identity of the environment dataset `d` of a condition is drawn in: the experiment's,
/// with what the condition's `[building]` makes alike.
pub(crate) fn condition_identity(exp: &Experiment, c: &Condition, d: usize) -> String {
    exp.environment
        .varied_identity(exp.file.seed, d, c.settings.building())
}

/// The registration a condition's score matrix is made with (metric and rotations), or `None`
/// when the condition reads no score matrix (unsupervised studies, tours, and baselines' methods other
/// than the evidence-grid library).
pub(crate) fn condition_registrar(
    exp: &Experiment,
    c: &Condition,
) -> Option<(Metric, RotationWindow)> {
    match exp.file.kind {
        StudyKind::LearningCurves => Some((c.settings.metric(), c.settings.rotations())),
        StudyKind::Unsupervised | StudyKind::TourContext => None,
        StudyKind::Baselines => match c.method.as_ref().map(|m| &m.spec)? {
            spec @ RecognizerSpec::EvidenceGrid { metric, tau, .. } => Some((
                Metric::new(*metric, *tau),
                // The method's own rotation window, or the study's.
                spec.rotations().unwrap_or(c.settings.rotations()),
            )),
            _ => None,
        },
    }
}

/// The key of the score matrix of a dataset under a registration and the condition's window.
pub(crate) fn matrix_key(
    dataset: DatasetKey,
    c: &Condition,
    (metric, rotations): (Metric, RotationWindow),
) -> MatrixKey {
    MatrixKey {
        metric: metric.into(),
        rotation_bits: rotation_bits(rotations),
        ..MatrixKey::new(dataset, &c.settings)
    }
}

/// Whether grids of a condition can start from the first-position evidence that another
/// condition's grids summed: a grid of more than one position (its first position is the
/// one-position grid's), or one that smooths or clamps that evidence otherwise.
fn reuses_first_evidence(c: &Condition) -> bool {
    let s = c.settings.simulation();
    s.strategy().positions > 1
        || s.smooth_sigma_cells() > 0.0
        || s.clamp_log_odds() != placelearn_grid::DEFAULT_CLAMP_LOG_ODDS
}

/// An environment as the runner holds it: its identity and its place shape
/// (`ProtocolSettings::place_shape_bits`).
pub(crate) type EnvironmentKey = (String, [u64; 2]);

/// The environment dataset `d` of a condition is drawn in, and the one as written it is shaped
/// from.
fn environment_keys(exp: &Experiment, c: &Condition, d: usize) -> [Arc<EnvironmentKey>; 2] {
    let identity = condition_identity(exp, c, d);
    let written = ProtocolSettings::default().place_shape_bits();
    let shape = c.settings.protocol().place_shape_bits();
    [
        Arc::new((identity.clone(), shape)),
        Arc::new((identity, written)),
    ]
}

/// The environments, datasets and matrices some conditions still to run will ask for. The keys
/// are shared (`Arc`), so that the union of what every later condition and study wants, built
/// once per condition of a reproduction, costs a pointer per key rather than a copy.
#[derive(Debug, Clone, Default)]
pub struct Wanted {
    environments: HashSet<Arc<EnvironmentKey>>,
    datasets: HashSet<Arc<DatasetKey>>,
    /// The datasets whose cases (grids with readings) are asked for too (baselines' methods).
    sensed: HashSet<Arc<DatasetKey>>,
    matrices: HashSet<Arc<MatrixKey>>,
    /// The datasets whose grids can start from another grid's first-position evidence.
    evidence_users: HashSet<Arc<DatasetKey>>,
}

impl Wanted {
    /// What condition `c` of `exp` asks for, over all its datasets.
    pub(crate) fn of_condition(exp: &Experiment, c: &Condition) -> Self {
        let mut wanted = Self::default();
        for d in 0..c.settings.protocol().datasets {
            wanted.extend(&Self::of_unit(exp, c, d));
        }
        wanted
    }

    /// What dataset `d` of condition `c` of `exp` asks for (one unit of a study's work).
    pub(crate) fn of_unit(exp: &Experiment, c: &Condition, d: usize) -> Self {
        let mut wanted = Self::default();
        wanted.environments.extend(environment_keys(exp, c, d));
        // Unsupervised studies and tours make their own grids: no dataset or matrix.
        if matches!(
            exp.file.kind,
            StudyKind::Unsupervised | StudyKind::TourContext
        ) {
            return wanted;
        }
        let key = Arc::new(dataset_key(exp, c, d).2);
        // The two-level learner's generalised scores are keyed by the settings' matrix key.
        wanted
            .matrices
            .insert(Arc::new(MatrixKey::new((*key).clone(), &c.settings)));
        if let Some(registrar) = condition_registrar(exp, c) {
            wanted
                .matrices
                .insert(Arc::new(matrix_key((*key).clone(), c, registrar)));
        }
        if reuses_first_evidence(c) {
            wanted.evidence_users.insert(key.clone());
        }
        // Baselines' methods other than the evidence-grid library read the cases.
        if exp.file.kind == StudyKind::Baselines && condition_registrar(exp, c).is_none() {
            wanted.sensed.insert(key.clone());
        }
        wanted.datasets.insert(key);
        wanted
    }

    /// What the figures of `exp` drawn after its conditions ask for (the confusion figures'
    /// conditions' matrices, of the figure's one dataset when it names one; the learned maps'
    /// environments of dataset 0).
    pub(crate) fn of_figures(exp: &Experiment) -> Self {
        let mut wanted = Self::default();
        for spec in &exp.file.figures {
            let Some(c) = exp.conditions.iter().find(|c| c.matches(&spec.filter)) else {
                continue;
            };
            match spec.kind {
                FigureKind::LearnedMap => wanted.environments.extend(environment_keys(exp, c, 0)),
                FigureKind::Confusion => wanted.extend(&match spec.dataset {
                    Some(d) => Self::of_unit(exp, c, d),
                    None => Self::of_condition(exp, c),
                }),
                _ => {}
            }
        }
        wanted
    }

    /// Everything `exp` asks for: its conditions and its figures.
    pub fn of_experiment(exp: &Experiment) -> Self {
        let mut wanted = Self::of_figures(exp);
        for c in &exp.conditions {
            wanted.extend(&Self::of_condition(exp, c));
        }
        wanted
    }

    /// Adds what `other` wants.
    pub fn extend(&mut self, other: &Wanted) {
        self.environments.extend(other.environments.iter().cloned());
        self.datasets.extend(other.datasets.iter().cloned());
        self.sensed.extend(other.sensed.iter().cloned());
        self.matrices.extend(other.matrices.iter().cloned());
        self.evidence_users
            .extend(other.evidence_users.iter().cloned());
    }

    /// The datasets asked for.
    pub(crate) fn datasets(&self) -> impl Iterator<Item = &DatasetKey> {
        self.datasets.iter().map(|k| &**k)
    }

    /// Whether a held environment of key `key` is asked for.
    pub(crate) fn keeps_environment(&self, key: &EnvironmentKey) -> bool {
        self.environments.contains(key)
    }

    /// Whether a cached dataset of key `key` can serve a wanted one (itself, or a wanted
    /// prefix of its places).
    pub(crate) fn keeps_dataset(&self, key: &DatasetKey) -> bool {
        self.datasets.contains(key) || self.datasets.iter().any(|w| w.is_prefix_of(key))
    }

    /// Whether a cached matrix of key `key` can serve a wanted one (itself, or the matrix of a
    /// wanted prefix of its dataset under the same registration).
    pub(crate) fn keeps_matrix(&self, key: &MatrixKey) -> bool {
        self.matrices.contains(key)
            || self
                .matrices
                .iter()
                .any(|w| w.same_registration(key) && w.dataset.is_prefix_of(&key.dataset))
    }

    /// The simulation cache's groups (environment ids) worth keeping: those whose noise-free
    /// ranges a wanted dataset still to be simulated can read (one neither `cached` nor served
    /// by a cached bigger one, or whose cases are asked for and not `sensed_cached`), and those
    /// whose first-position evidence such a dataset's grids can start from.
    pub(crate) fn groups_to_simulate(
        &self,
        cached: impl Fn(&DatasetKey) -> bool,
        sensed_cached: impl Fn(&DatasetKey) -> bool,
    ) -> (HashSet<u64>, HashSet<u64>) {
        let pending = |k: &DatasetKey| !cached(k) || (self.sensed.contains(k) && !sensed_cached(k));
        let (mut ranges, mut evidence) = (HashSet::new(), HashSet::new());
        for k in &self.datasets {
            let group = environment_id(&k.environment);
            let user = self.evidence_users.contains(k);
            // A group already kept for what this dataset could add needs no look at the cache.
            if ranges.contains(&group) && (!user || evidence.contains(&group)) {
                continue;
            }
            if pending(k) {
                ranges.insert(group);
                if user {
                    evidence.insert(group);
                }
            }
        }
        (ranges, evidence)
    }
}
