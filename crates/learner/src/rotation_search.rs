//! The exact branch and bound over rotations and translations for the ternary match, in the
//! spirit of Cartographer's correlative scan matcher, searching every rotation at once.
//!
//! One tree over the window's shifts (the square sets of `shift_tree.rs`, split into quadrants
//! down to single shifts) carries at each set the rotations still alive there, each with its
//! bound. A set's children are bounded for all its alive rotations by one batched kernel
//! (`ternary_search/batch.rs`: the stored grid's planes are shifted once and every rotation is
//! matched against them), after each rotation's cheap row and column bounds; a rotation whose
//! bound cannot beat the incumbent is dropped from the set. Sets are visited best bound first,
//! so the incumbent, shared by all rotations, is good early.
//!
//! Pruning never changes the answer. The order of [`RotatedRegistration::is_better_than`] is a
//! total order on (score, rotation, shift): a higher score, then the smaller rotation key
//! ([`RotationCandidate::tie_key`]), then the smaller shift key. A rotation is dropped from a
//! set only when its bound is below the incumbent's score, or equal to it while every (rotation,
//! shift) of the set has a larger key than the incumbent's; the best pair is never dropped, so
//! the search ends with exactly the exhaustive search's result (a property test holds them
//! equal, ties included).
//!
//! What it buys depends on how sharply the score peaks over rotation. On the office's 64 × 64
//! grids it hardly peaks (over ±10° the best score of a pair changes by 5–10%, less than the
//! bounds' slack), so nearly every rotation is searched down to its best shifts; the batching
//! makes each of those searches cheaper than a translation-only registration. Measured figures
//! are in ARCHITECTURE.md.

use crate::error::LearnerError;
use crate::fast_ternary::TernaryGrid;
use crate::registration::{Registration, RegistrationWindow, overlap_cells, tie_key};
use crate::rotated_registration::RotatedRegistration;
use crate::rotation_window::RotationCandidate;
use crate::shift_tree::{Need, TOP_LEVEL};
use crate::ternary_search::Batch;

/// The total tie-break key of a (rotation, shift): smaller wins among equal scores.
type Key = ((u32, i32), (i64, i32, i32));

/// The best (rotation, shift) so far.
#[derive(Debug, Clone, Copy)]
struct Best {
    score: i64,
    rotation: usize,
    d_row: i32,
    d_col: i32,
    key: Key,
}

/// What a (rotation, set of shifts whose smallest shift key is `shift_key`) must score to matter
/// against the best so far: at least its score, or more when every pair of the set loses ties.
fn need(best: Option<Best>, rotation: RotationCandidate, shift_key: (i64, i32, i32)) -> Need {
    match best {
        None => Need {
            score: f64::NEG_INFINITY,
            strict: false,
        },
        Some(b) => Need {
            score: b.score as f64,
            strict: (rotation.tie_key(), shift_key) >= b.key,
        },
    }
}

/// The alive rotations of a set, each with its bound (its exact score for a single shift).
type Alive = Vec<(usize, i64)>;

/// The state of one search over rotations.
struct Joint<'a> {
    rotations: Vec<RotationCandidate>,
    /// The rotations' short-term grids against the stored grid.
    batch: Batch<'a>,
    rows: (i32, i32),
    cols: (i32, i32),
    best: Option<Best>,
    /// The rotations of one batched call.
    picked: Vec<usize>,
}

impl<'a> Joint<'a> {
    /// The window's part of the set `[r0, r0 + side) × [c0, c0 + side)`, inclusive, if any.
    fn clip(&self, r0: i32, c0: i32, side: i32) -> Option<(i32, i32, i32, i32)> {
        let (r_lo, r_hi) = (r0.max(self.rows.0), (r0 + side - 1).min(self.rows.1));
        let (c_lo, c_hi) = (c0.max(self.cols.0), (c0 + side - 1).min(self.cols.1));
        (r_lo <= r_hi && c_lo <= c_hi).then_some((r_lo, r_hi, c_lo, c_hi))
    }

    /// The smallest shift key of the window's part of a set (the shift nearest (0, 0)).
    fn min_key(&self, r0: i32, c0: i32, side: i32) -> (i64, i32, i32) {
        match self.clip(r0, c0, side) {
            Some((r_lo, r_hi, c_lo, c_hi)) => {
                tie_key(0i32.clamp(r_lo, r_hi), 0i32.clamp(c_lo, c_hi))
            }
            None => (i64::MAX, i32::MAX, i32::MAX),
        }
    }

    /// What rotation `j` must score on a set whose smallest shift key is `shift_key` to matter.
    fn need(&self, j: usize, shift_key: (i64, i32, i32)) -> Need {
        need(self.best, self.rotations[j], shift_key)
    }

    /// The alive rotations among `rotations` on the set of side `2^level` at `(r0, c0)`, with
    /// their bounds (exact scores at level 0).
    fn bound(&mut self, r0: i32, c0: i32, level: usize, rotations: &[(usize, i64)]) -> Alive {
        let side = 1i32 << level;
        let shift_key = self.min_key(r0, c0, side);
        self.picked.clear();
        self.picked.extend(rotations.iter().map(|&(j, _)| j));
        let bounds = self.batch.run(&self.picked, r0, c0, level);
        let (best, candidates) = (self.best, &self.rotations);
        self.picked
            .iter()
            .zip(bounds)
            .filter(|&(&j, &b)| !need(best, candidates[j], shift_key).hopeless(b as f64))
            .map(|(&j, &b)| (j, b))
            .collect()
    }

    /// Keeps `(rotation j, shift (r, c))` scoring `score` if it beats the best so far.
    fn offer(&mut self, j: usize, score: i64, r: i32, c: i32) {
        let key = (self.rotations[j].tie_key(), tie_key(r, c));
        if self
            .best
            .is_none_or(|b| score > b.score || (score == b.score && key < b.key))
        {
            self.best = Some(Best {
                score,
                rotation: j,
                d_row: r,
                d_col: c,
                key,
            });
        }
    }

    /// Searches the sets `sets` (each with its alive rotations and bounds) of side `2^level`,
    /// best bound first.
    fn visit_all(&mut self, mut sets: Vec<(i32, i32, Alive)>, level: usize) {
        let side = 1i32 << level;
        let top = |alive: &Alive| alive.iter().map(|&(_, b)| b).max().unwrap_or(i64::MIN);
        sets.sort_by_cached_key(|(r, c, alive)| {
            (std::cmp::Reverse(top(alive)), self.min_key(*r, *c, side))
        });
        for (r0, c0, mut alive) in sets {
            let shift_key = self.min_key(r0, c0, side);
            if level == 0 {
                for (j, score) in alive {
                    self.offer(j, score, r0, c0);
                }
                continue;
            }
            alive.retain(|&(j, b)| !self.need(j, shift_key).hopeless(b as f64));
            if alive.is_empty() {
                continue;
            }
            let half = side / 2;
            let mut kids = Vec::with_capacity(4);
            for (dr, dc) in [(0, 0), (0, half), (half, 0), (half, half)] {
                let (r, c) = (r0 + dr, c0 + dc);
                if self.clip(r, c, half).is_some() {
                    let kid = self.bound(r, c, level - 1, &alive);
                    if !kid.is_empty() {
                        kids.push((r, c, kid));
                    }
                }
            }
            self.visit_all(kids, level - 1);
        }
    }
}

/// The best rotated registration of the short-term grid's rotations (`short`, each with its
/// rotation) against `stored`: exactly the exhaustive search's result under
/// [`RotatedRegistration::is_better_than`], found by one branch and bound over rotations and
/// shifts.
///
/// Errors when a pair differs in geometry or threshold, or when `short` is empty.
pub(crate) fn register_rotated_ternary(
    short: &[(RotationCandidate, &TernaryGrid)],
    stored: &TernaryGrid,
    window: RegistrationWindow,
) -> Result<RotatedRegistration, LearnerError> {
    let batch = Batch::new(
        short.iter().map(|&(_, grid)| grid).collect(),
        stored,
        window,
    )?;
    let (rows, cols) = batch.window();
    let mut joint = Joint {
        rotations: short.iter().map(|&(rotation, _)| rotation).collect(),
        batch,
        rows,
        cols,
        best: None,
        picked: Vec::new(),
    };
    let all: Alive = (0..short.len()).map(|j| (j, i64::MAX)).collect();
    let side = 1i32 << TOP_LEVEL;
    let mut tiles = Vec::new();
    for r0 in (rows.0..=rows.1).step_by(side as usize) {
        for c0 in (cols.0..=cols.1).step_by(side as usize) {
            let alive = joint.bound(r0, c0, TOP_LEVEL, &all);
            if !alive.is_empty() {
                tiles.push((r0, c0, alive));
            }
        }
    }
    joint.visit_all(tiles, TOP_LEVEL);
    let best = joint
        .best
        .ok_or_else(|| LearnerError::GeometryMismatch("no rotation searched".into()))?;
    Ok(RotatedRegistration {
        registration: Registration {
            score: best.score as f64,
            shift_rows: best.d_row,
            shift_cols: best.d_col,
            overlap_cells: overlap_cells(stored.geometry(), best.d_row, best.d_col),
        },
        rotation: joint.rotations[best.rotation],
    })
}
