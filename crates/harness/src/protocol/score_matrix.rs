//! The pairwise registered-score matrix of a dataset: a registration depends only on the pair
//! of grids, so it is computed once per dataset and metric and the runs index it. Under a
//! rotation search (`learner.rotation_window_deg > 0`) each cell is the best registration over
//! rotations of the test grid and translations, and the matrix also holds its rotation, the
//! heading correction.
//!
//! A matrix is computed up front ([`ScoreMatrix::compute`]) or on demand
//! ([`ScoreMatrix::lazy`]): then a cell is registered when first asked for, and the protocol
//! asks for most cells only above a floor ([`PairRegistrations::registration_above`]), which
//! a search that cannot beat the floor answers early. Either way every registration read is
//! exactly the same.

use crate::error::Result;
use crate::progress::Progress;
use crate::protocol::deciding_offers::PairRegistrations;
use crate::settings::raw::ProtocolSettings;
use crate::simulate::dataset::Dataset;
use placelearn_learner::{
    Metric, PreparedGrid, Registration, RegistrationWindow, RotationWindow, check_same_geometry,
};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// `registration(test, stored)` for every ordered pair of distinct grids of a dataset, or of
/// its first grids (a [`ScoreMatrix::prefix`] shares its cells with the whole).
#[derive(Debug, Clone)]
pub struct ScoreMatrix {
    /// Grids of this matrix (the first `n` of the cells' grids).
    n: usize,
    cells: Arc<Cells>,
}

/// The cells of a matrix of `size` grids, row-major.
#[derive(Debug)]
struct Cells {
    size: usize,
    registrations: Registrations,
    /// The rotation of each cell's registration, degrees; `None` when no rotation was searched.
    headings: Option<Vec<f64>>,
}

/// How the registrations are held.
#[derive(Debug)]
enum Registrations {
    /// Every registration, computed up front.
    Computed(Vec<Registration>),
    /// Each registered when first asked for.
    OnDemand(OnDemand),
}

/// Registrations computed when first asked for, and what the searches below a floor showed.
/// Most of a big dataset's pairs are only ever searched below a floor, so the registrations
/// found are kept sparsely, per test grid.
#[derive(Debug)]
struct OnDemand {
    metric: Metric,
    window: RegistrationWindow,
    prepared: Vec<PreparedGrid>,
    /// Per test grid, the registrations computed so far, by stored grid.
    exact: Vec<Mutex<HashMap<usize, Registration>>>,
    /// One bit per ordered pair (`test · size + stored`): set once `exact` holds it, so that
    /// the many pairs never computed are told without a lock.
    computed: Vec<AtomicU64>,
    /// Per unordered pair ([`pair_index`]), the bits of an `f64` its score is known to be at
    /// most (`+∞` when nothing is known): a pair's two directions share their score.
    at_most: Vec<AtomicU64>,
}

/// The index of the unordered pair `{a, b}` (`a ≠ b`) among the `size · (size − 1) / 2` pairs
/// of `size` grids.
fn pair_index(size: usize, a: usize, b: usize) -> usize {
    let (i, j) = (a.min(b), a.max(b));
    i * (2 * size - i - 1) / 2 + (j - i - 1)
}

/// The registration of the diagonal (a grid against itself is never asked for).
const DIAGONAL: Registration = Registration {
    score: f64::NAN,
    shift_rows: 0,
    shift_cols: 0,
    overlap_cells: 0,
};

/// Why an on-demand registration cannot fail: [`ScoreMatrix::lazy`] checked the metric and
/// that every grid shares one geometry.
const CHECKED: &str = "the matrix checked the metric and the grids' geometry";

impl OnDemand {
    /// The registration `(test, stored)` if computed.
    fn known(&self, test: usize, stored: usize) -> Option<Registration> {
        let at = test * self.prepared.len() + stored;
        if self.computed[at / 64].load(Ordering::Acquire) & (1 << (at % 64)) == 0 {
            return None;
        }
        let row = self.exact[test]
            .lock()
            .expect("no thread panics holding a row");
        row.get(&stored).copied()
    }

    /// Keeps the registration `(test, stored)`, unless another thread kept it (the same).
    fn keep(&self, test: usize, stored: usize, registration: Registration) {
        let mut row = self.exact[test]
            .lock()
            .expect("no thread panics holding a row");
        row.entry(stored).or_insert(registration);
        drop(row);
        let at = test * self.prepared.len() + stored;
        self.computed[at / 64].fetch_or(1 << (at % 64), Ordering::Release);
    }

    /// The registration `(test, stored)`, computed (both directions, with one search) if not
    /// yet.
    fn get(&self, test: usize, stored: usize) -> Registration {
        if let Some(r) = self.known(test, stored) {
            return r;
        }
        let (forward, backward) = self
            .metric
            .register_pair(&self.prepared[test], &self.prepared[stored], self.window)
            .expect(CHECKED);
        self.keep(stored, test, backward);
        self.keep(test, stored, forward);
        forward
    }

    /// The registration of `(test, stored)` when its score is more than `floor`.
    fn above(&self, test: usize, stored: usize, floor: f64) -> Option<Registration> {
        if let Some(r) = self.known(test, stored) {
            return r.into_option_above(floor);
        }
        if let Some(r) = self.known(stored, test)
            && r.score <= floor
        {
            return None;
        }
        let bound = &self.at_most[pair_index(self.prepared.len(), test, stored)];
        if f64::from_bits(bound.load(Ordering::Relaxed)) <= floor {
            return None;
        }
        let found = self
            .metric
            .register_above(
                &self.prepared[test],
                &self.prepared[stored],
                self.window,
                floor,
            )
            .expect(CHECKED);
        match found {
            Some(r) => self.keep(test, stored, r),
            None => lower(bound, floor),
        }
        found
    }
}

/// Every grid of `dataset` prepared for `metric` (in parallel), after checking the metric.
fn prepare(dataset: &Dataset, metric: Metric) -> Result<Vec<PreparedGrid>> {
    metric.validate()?;
    Ok(dataset
        .grids
        .par_iter()
        .map(|g| metric.prepare(&g.grid))
        .collect())
}

/// Lowers the bound held in `bits` to `value` when `value` is lower.
fn lower(bits: &AtomicU64, value: f64) {
    let _ = bits.fetch_update(Ordering::Relaxed, Ordering::Relaxed, |old| {
        (value < f64::from_bits(old)).then_some(value.to_bits())
    });
}

/// Whether the runs of `protocol` on a dataset of `grids` grids of `places` places are better
/// served by a matrix registered on demand ([`ScoreMatrix::lazy`]) than by one computed up
/// front ([`ScoreMatrix::compute`]): under a metric whose search stops early below a floor
/// ([`Metric::stops_early_below_a_floor`]), when the runs ask for fewer than
/// [`ON_DEMAND_MAX_ASKS`] registrations per ordered pair (each test grid against each stored
/// case, in every run of every subset of places). A floor search at 128 places took 4.2 µs
/// against 27.0 µs for a full registration (one thread), which the matrix's pair search spends
/// on both directions of a pair at once; a pair asked for many times over, each time below
/// another floor, is cheaper registered once in full: Figure 5's runs ask for each pair about 68
/// times, and on demand it took 27.5 s against 12–17 s; `resolution` (31 times) 75 s against
/// 33–47 s; `scaling-willow` (1.4 times) 25.8 s against 36–42 s. Only the speed differs: the
/// registrations read are the same.
pub fn on_demand_pays(
    metric: Metric,
    protocol: &ProtocolSettings,
    places: usize,
    grids: usize,
) -> bool {
    let subsets = protocol
        .subset_size
        .map_or(1, |k| binomial(places, k.min(places)));
    let asked =
        (protocol.runs as u128) * subsets * (protocol.n_test as u128) * (protocol.n_train as u128);
    let pairs = (grids as u128) * (grids.saturating_sub(1) as u128);
    metric.stops_early_below_a_floor() && asked < ON_DEMAND_MAX_ASKS * pairs
}

/// Registrations the runs may ask for per ordered pair for [`on_demand_pays`] to choose a
/// matrix registered on demand.
pub const ON_DEMAND_MAX_ASKS: u128 = 3;

/// `n` choose `k`.
fn binomial(n: usize, k: usize) -> u128 {
    (0..k).fold(1u128, |acc, i| acc * (n - i) as u128 / (i + 1) as u128)
}

impl ScoreMatrix {
    /// Registers every ordered pair (test grid `i` against stored grid `j`, `i ≠ j`), rows in
    /// parallel. Each grid is prepared for the metric once, and each unordered pair is searched
    /// once for both directions ([`Metric::register_pair`], exactly the two registrations).
    pub fn compute(
        dataset: &Dataset,
        metric: Metric,
        window: RegistrationWindow,
        progress: &dyn Progress,
    ) -> Result<Self> {
        let prepared = prepare(dataset, metric)?;
        let n = prepared.len();
        progress.begin("registering pairs", (n * n.saturating_sub(1)) as u64);
        // Row i holds the pairs (i, j) for j > i, both directions each.
        let rows = (0..n)
            .into_par_iter()
            .map(|i| {
                let row = (i + 1..n)
                    .map(|j| metric.register_pair(&prepared[i], &prepared[j], window))
                    .collect::<std::result::Result<Vec<_>, _>>();
                progress.advance(2 * (n - i - 1) as u64);
                row
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        progress.end();
        let mut cells = vec![DIAGONAL; n * n];
        for (i, row) in rows.into_iter().enumerate() {
            for (k, (forward, backward)) in row.into_iter().enumerate() {
                let j = i + 1 + k;
                cells[i * n + j] = forward;
                cells[j * n + i] = backward;
            }
        }
        Ok(Self::of(n, Registrations::Computed(cells), None))
    }

    /// The matrix of every ordered pair of `dataset`'s grids, each registered when first asked
    /// for ([`ScoreMatrix::get`]) — both directions of a pair with one search, as
    /// [`ScoreMatrix::compute`] does — or, through
    /// [`PairRegistrations::registration_above`], only when its score beats a floor. Each grid
    /// is prepared once, here (in parallel); what is read is exactly what
    /// [`ScoreMatrix::compute`] holds.
    ///
    /// Errors when the metric is invalid or the grids do not share one geometry.
    pub fn lazy(dataset: &Dataset, metric: Metric, window: RegistrationWindow) -> Result<Self> {
        let prepared = prepare(dataset, metric)?;
        if let Some(first) = prepared.first() {
            for other in &prepared {
                check_same_geometry(first.geometry(), other.geometry())?;
            }
        }
        let n = prepared.len();
        let on_demand = OnDemand {
            metric,
            window,
            prepared,
            exact: (0..n).map(|_| Mutex::default()).collect(),
            computed: (0..(n * n).div_ceil(64))
                .map(|_| AtomicU64::new(0))
                .collect(),
            at_most: (0..n * n.saturating_sub(1) / 2)
                .map(|_| AtomicU64::new(f64::INFINITY.to_bits()))
                .collect(),
        };
        Ok(Self::of(n, Registrations::OnDemand(on_demand), None))
    }

    /// A matrix of `n` grids holding `registrations`.
    fn of(n: usize, registrations: Registrations, headings: Option<Vec<f64>>) -> Self {
        Self {
            n,
            cells: Arc::new(Cells {
                size: n,
                registrations,
                headings,
            }),
        }
    }

    /// [`ScoreMatrix::compute`] searching the rotations of `rotations` as well: cell `(i, j)` is
    /// [`Metric::register_rotated`] of test grid `i` (rotated about its centre) against stored
    /// grid `j`, the best (θ, shift) with ties to the smaller `|θ|` (the learner's rule), and
    /// [`ScoreMatrix::heading_correction_deg`] its θ. A window of no rotation is exactly
    /// [`ScoreMatrix::compute`]. Rows in parallel; each test grid's rotations are prepared once,
    /// in its row (memory: one row's rotations per thread).
    pub fn compute_rotated(
        dataset: &Dataset,
        metric: Metric,
        window: RegistrationWindow,
        rotations: RotationWindow,
        progress: &dyn Progress,
    ) -> Result<Self> {
        rotations.validate()?;
        if rotations.is_off() {
            return Self::compute(dataset, metric, window, progress);
        }
        let prepared = prepare(dataset, metric)?;
        let n = prepared.len();
        progress.begin(
            "registering pairs over rotations",
            (n * n.saturating_sub(1)) as u64,
        );
        let rows = (0..n)
            .into_par_iter()
            .map(|i| {
                let short = metric.prepare_rotations(&dataset.grids[i].grid, &rotations)?;
                let row = (0..n)
                    .map(|j| {
                        if j == i {
                            return Ok((DIAGONAL, 0.0));
                        }
                        let r = metric.register_rotated(&short, &prepared[j], window)?;
                        Ok((r.registration, r.rotation_deg()))
                    })
                    .collect::<std::result::Result<Vec<_>, placelearn_learner::LearnerError>>();
                progress.advance(n.saturating_sub(1) as u64);
                row
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        progress.end();
        let (cells, headings) = rows.into_iter().flatten().unzip();
        Ok(Self::of(n, Registrations::Computed(cells), Some(headings)))
    }

    /// The matrix of `registration(test, stored)` for every ordered pair of `n` grids, without
    /// rotations (unit tests of what reads a matrix).
    #[cfg(test)]
    pub(crate) fn from_fn(n: usize, registration: impl Fn(usize, usize) -> Registration) -> Self {
        let cells = (0..n * n)
            .map(|i| match (i / n, i % n) {
                (t, s) if t == s => DIAGONAL,
                (t, s) => registration(t, s),
            })
            .collect();
        Self::of(n, Registrations::Computed(cells), None)
    }

    /// Number of grids.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for a matrix of no grids.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The registration of test grid `test` against stored grid `stored` (`test ≠ stored`).
    pub fn get(&self, test: usize, stored: usize) -> Registration {
        debug_assert_ne!(test, stored);
        debug_assert!(test < self.n && stored < self.n);
        match &self.cells.registrations {
            Registrations::Computed(cells) => cells[test * self.cells.size + stored],
            Registrations::OnDemand(on_demand) => on_demand.get(test, stored),
        }
    }

    /// The heading correction of [`ScoreMatrix::get`]`(test, stored)`: the rotation of the test
    /// grid, degrees counter-clockwise (0 when no rotation was searched).
    pub fn heading_correction_deg(&self, test: usize, stored: usize) -> f64 {
        debug_assert_ne!(test, stored);
        let size = self.cells.size;
        self.cells
            .headings
            .as_ref()
            .map_or(0.0, |h| h[test * size + stored])
    }

    /// The matrix of the first `n` grids only (the dataset of a prefix of the places), sharing
    /// this matrix's cells.
    ///
    /// # Panics
    ///
    /// When `n` exceeds the number of grids.
    pub fn prefix(&self, n: usize) -> Self {
        assert!(n <= self.n, "a prefix of {n} of {} grids", self.n);
        Self {
            n,
            cells: Arc::clone(&self.cells),
        }
    }
}

impl PairRegistrations for ScoreMatrix {
    fn registration(&self, test: usize, stored: usize) -> Registration {
        self.get(test, stored)
    }

    fn registration_above(&self, test: usize, stored: usize, floor: f64) -> Option<Registration> {
        debug_assert_ne!(test, stored);
        debug_assert!(test < self.n && stored < self.n);
        let size = self.cells.size;
        match &self.cells.registrations {
            Registrations::Computed(cells) => cells[test * size + stored].into_option_above(floor),
            Registrations::OnDemand(on_demand) => on_demand.above(test, stored, floor),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn protocol(
        runs: usize,
        n_train: usize,
        n_test: usize,
        subset: Option<usize>,
    ) -> ProtocolSettings {
        ProtocolSettings {
            runs,
            n_train,
            n_test,
            subset_size: subset,
            ..ProtocolSettings::default()
        }
    }

    #[test]
    fn on_demand_pays_where_each_pair_is_asked_for_a_few_times_at_most() {
        let ternary = Metric::default();
        // Scaling to 128 places: 100 runs of 1024 stored cases and 8 tests, 1536 grids.
        assert!(on_demand_pays(
            ternary,
            &protocol(100, 1024, 8, None),
            128,
            1536
        ));
        // Figure 5: every subset of 2 of 6 places (15), 400 runs of 35 and 1, 108 grids.
        assert!(!on_demand_pays(
            ternary,
            &protocol(400, 35, 1, Some(2)),
            6,
            108
        ));
        // Just below and at the limit of asks per ordered pair (10 grids: 90 pairs).
        assert!(on_demand_pays(ternary, &protocol(1, 269, 1, None), 3, 10));
        assert!(!on_demand_pays(ternary, &protocol(1, 270, 1, None), 3, 10));
        // No search stops early under Moravec/Blackwell.
        assert!(!on_demand_pays(
            Metric::MoravecBlackwell,
            &protocol(100, 1024, 8, None),
            128,
            1536
        ));
        assert_eq!(binomial(6, 2), 15);
        assert_eq!(binomial(6, 6), 1);
    }
}
