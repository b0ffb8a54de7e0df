//! What the conditions still to run will ask the study runner for: the keys of their datasets and
//! score matrices, and whether any of them can start a grid from another grid's first-position
//! evidence. The runner forgets every cached dataset and matrix that no wanted key can use, so a
//! full reproduction holds one study's working set at a time instead of every study's (the
//! results do not depend on what is cached: every cache is keyed by content and exact).

use crate::experiment::file::{Condition, Experiment, FigureKind, StudyKind};
use crate::seeds::dataset_seed;
use crate::study::cache_keys::{DatasetKey, MatrixKey, rotation_bits};
use placelearn_learner::{Metric, RecognizerSpec, RotationWindow};
use std::collections::HashSet;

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

/// The datasets and matrices some conditions still to run will ask for.
#[derive(Debug, Clone, Default)]
pub struct Wanted {
    datasets: HashSet<DatasetKey>,
    matrices: HashSet<MatrixKey>,
    first_evidence: bool,
}

impl Wanted {
    /// What condition `c` of `exp` asks for, over all its datasets.
    pub(crate) fn of_condition(exp: &Experiment, c: &Condition) -> Self {
        let mut wanted = Self {
            first_evidence: reuses_first_evidence(c),
            ..Self::default()
        };
        // Unsupervised studies and tours make their own grids: no dataset or matrix.
        if matches!(
            exp.file.kind,
            StudyKind::Unsupervised | StudyKind::TourContext
        ) {
            return wanted;
        }
        for d in 0..c.settings.protocol().datasets {
            let key = dataset_key(exp, c, d).2;
            // The two-level learner's generalised scores are keyed by the settings' matrix key.
            wanted
                .matrices
                .insert(MatrixKey::new(key.clone(), &c.settings));
            if let Some(registrar) = condition_registrar(exp, c) {
                wanted
                    .matrices
                    .insert(matrix_key(key.clone(), c, registrar));
            }
            wanted.datasets.insert(key);
        }
        wanted
    }

    /// What the figures of `exp` drawn after its conditions ask for (the confusion figures'
    /// conditions' matrices).
    pub(crate) fn of_figures(exp: &Experiment) -> Self {
        let mut wanted = Self::default();
        for spec in exp
            .file
            .figures
            .iter()
            .filter(|f| f.kind == FigureKind::Confusion)
        {
            if let Some(c) = exp.conditions.iter().find(|c| c.matches(&spec.filter)) {
                wanted.extend(&Self::of_condition(exp, c));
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
        self.datasets.extend(other.datasets.iter().cloned());
        self.matrices.extend(other.matrices.iter().cloned());
        self.first_evidence |= other.first_evidence;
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

    /// Whether some wanted grid can start from cached first-position evidence.
    pub(crate) fn first_evidence(&self) -> bool {
        self.first_evidence
    }
}
