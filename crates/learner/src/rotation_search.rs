//! The exact branch and bound over rotations and translations for the ternary match, in the
//! spirit of Cartographer's correlative scan matcher: bound every rotation from the coarse
//! top-level sets of shifts, search the rotations best bound first with the existing
//! translation branch and bound, and stop as soon as no rotation left can beat the best so far
//! under the tie-break of [`RotatedRegistration::is_better_than`].
//!
//! Each rotation's translation search ([`best_shift`] over the bounds of
//! [`register_ternary`](crate::register_ternary)) runs behind an adapter that drops every set of
//! shifts that cannot beat the incumbent from the rotations searched before. Against an
//! incumbent of another rotation, the tie-break is the same for every shift of a rotation (the
//! rotation key decides ties), so the adapter asks for "more than the incumbent's score" when
//! the rotation loses ties and "at least it" when it wins them. What survives is exactly the
//! rotation's own best shift if that beats the incumbent, and nothing otherwise: the pruning
//! never changes the answer, which is the exhaustive search's (a property test holds them equal).
//!
//! What it buys depends on how sharply the score peaks over rotation. On the office's 64 × 64
//! grids it hardly peaks: over ±10° the best score of a pair changes by 5–10%, while the
//! top-level bounds exceed the best score by 50–90% and the finer ones by more than that 5–10%,
//! so nearly every rotation is searched down to its best shifts. Measured (benches/rotation.rs
//! in the harness): ±10° in 1° steps costs about 15–19 times a translation-only registration,
//! the exhaustive search over rotations 18–25 times.

use crate::error::LearnerError;
use crate::fast_ternary::TernaryGrid;
use crate::registration::{Registration, RegistrationWindow, overlap_cells};
use crate::rotated_registration::RotatedRegistration;
use crate::rotation_window::RotationCandidate;
use crate::shift_tree::{Need, SetBound, TOP_LEVEL, best_shift};
use crate::ternary_search::search_bounds;

/// Any score will do: no pruning.
const NO_PRUNING: Need = Need {
    score: f64::NEG_INFINITY,
    strict: false,
};

/// The more demanding of two needs: a set hopeless under either is hopeless under it.
fn stronger(a: Need, b: Need) -> Need {
    if a.score > b.score {
        a
    } else if b.score > a.score {
        b
    } else {
        Need {
            score: a.score,
            strict: a.strict || b.strict,
        }
    }
}

/// One rotation's translation search, with its top-level set bounds computed once.
struct RotationPlan<B> {
    rotation: RotationCandidate,
    bounds: B,
    rows: (i32, i32),
    cols: (i32, i32),
    /// Top-level set bounds, row-major over the sets anchored at `rows.0 + i·side`,
    /// `cols.0 + j·side`.
    top: Vec<Option<f64>>,
    top_cols: usize,
    /// The largest top-level bound: no shift of this rotation scores more.
    upper: f64,
}

impl<B: SetBound> RotationPlan<B> {
    fn new(rotation: RotationCandidate, bounds: B, rows: (i32, i32), cols: (i32, i32)) -> Self {
        let side = 1i32 << TOP_LEVEL;
        let anchors = |(lo, hi): (i32, i32)| (lo..=hi).step_by(side as usize);
        let top_cols = anchors(cols).count();
        let top: Vec<Option<f64>> = anchors(rows)
            .flat_map(|r0| anchors(cols).map(move |c0| (r0, c0)))
            .map(|(r0, c0)| bounds.bound(r0, c0, TOP_LEVEL, NO_PRUNING))
            .collect();
        let upper = top
            .iter()
            .flatten()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        Self {
            rotation,
            bounds,
            rows,
            cols,
            top,
            top_cols,
            upper,
        }
    }

    /// The precomputed bound of a top-level set, if `(r0, c0)` anchors one.
    fn cached_top(&self, r0: i32, c0: i32) -> Option<Option<f64>> {
        let side = 1i32 << TOP_LEVEL;
        let (dr, dc) = (r0 - self.rows.0, c0 - self.cols.0);
        if dr < 0 || dc < 0 || dr % side != 0 || dc % side != 0 {
            return None;
        }
        let (i, j) = ((dr / side) as usize, (dc / side) as usize);
        (j < self.top_cols)
            .then(|| self.top.get(i * self.top_cols + j).copied())
            .flatten()
    }
}

/// A rotation's bounds, dropping every set that cannot beat the incumbent.
struct AgainstIncumbent<'p, B> {
    plan: &'p RotationPlan<B>,
    incumbent: Need,
}

impl<B: SetBound> SetBound for AgainstIncumbent<'_, B> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let need = stronger(need, self.incumbent);
        let cached = (level == TOP_LEVEL)
            .then(|| self.plan.cached_top(r0, c0))
            .flatten();
        let bound = match cached {
            Some(bound) => bound?,
            None => self.plan.bounds.bound(r0, c0, level, need)?,
        };
        (!need.hopeless(bound)).then_some(bound)
    }
}

/// The best rotated registration of the short-term grid's rotations (`short`, each with its
/// rotation) against `stored`: exactly the exhaustive search's result under
/// [`RotatedRegistration::is_better_than`], found by branch and bound over rotations.
///
/// Errors when a pair differs in geometry or threshold, or when `short` is empty.
pub(crate) fn register_rotated_ternary(
    short: &[(RotationCandidate, &TernaryGrid)],
    stored: &TernaryGrid,
    window: RegistrationWindow,
) -> Result<RotatedRegistration, LearnerError> {
    let g = stored.geometry();
    let (rows, cols) = (window.row_shifts(g), window.col_shifts(g));
    let (rows, cols) = ((*rows.start(), *rows.end()), (*cols.start(), *cols.end()));
    let mut plans = short
        .iter()
        .map(|&(rotation, grid)| {
            let bounds = search_bounds(grid, stored, window)?;
            Ok(RotationPlan::new(rotation, bounds, rows, cols))
        })
        .collect::<Result<Vec<_>, LearnerError>>()?;
    // Best bound first; among equal bounds the rotation that wins ties.
    plans.sort_by(|a, b| {
        b.upper
            .total_cmp(&a.upper)
            .then_with(|| a.rotation.tie_key().cmp(&b.rotation.tie_key()))
    });
    let mut best: Option<RotatedRegistration> = None;
    for plan in &plans {
        let incumbent = match &best {
            None => NO_PRUNING,
            Some(b) => Need {
                score: b.score(),
                // This rotation's shifts lose ties against the incumbent when its key is larger.
                strict: plan.rotation.tie_key() > b.rotation.tie_key(),
            },
        };
        if incumbent.hopeless(plan.upper) {
            // Every rotation left is hopeless too: its bound is lower, or equal with a larger
            // tie key (the sort order), so it also loses ties against the incumbent.
            break;
        }
        let search = AgainstIncumbent { plan, incumbent };
        let (score, d_row, d_col) = best_shift(&search, plan.rows, plan.cols);
        if !incumbent.hopeless(score) {
            best = Some(RotatedRegistration {
                registration: Registration {
                    score,
                    shift_rows: d_row,
                    shift_cols: d_col,
                    overlap_cells: overlap_cells(stored.geometry(), d_row, d_col),
                },
                rotation: plan.rotation,
            });
        }
    }
    best.ok_or_else(|| LearnerError::GeometryMismatch("no rotation searched".into()))
}
