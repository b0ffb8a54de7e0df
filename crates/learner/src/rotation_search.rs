//! The exact branch and bound over rotations and translations for the ternary match, in the
//! spirit of Cartographer's correlative scan matcher, searching every rotation at once.
//!
//! One tree over the window's shifts (the square sets of `shift_tree.rs`, split into quadrants
//! down to single shifts) carries at each set the rotations still alive there, each with its
//! bound. A set's children are bounded for all its alive rotations by one batched kernel
//! (`ternary_search/batch.rs`: the stored grid's planes are shifted once and the rotations,
//! interleaved four to a vector, are matched against them in one pass over the rows); a
//! rotation whose bound cannot beat the incumbent is dropped from the set. The alive rotations
//! of the sets on the current path live in one arena, a stack of ranges. Sets are visited best
//! bound first, so the incumbent, shared by all rotations, is good early. (Per-rotation row and
//! column count bounds, tried before the batched kernel, cost more than they pruned.)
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
use crate::shift_tree::{TOP_LEVEL, clip};
use crate::ternary_search::Batch;

/// The total tie-break key of a (rotation, shift): smaller wins among equal scores.
type Key = (RotationKey, (i64, i32, i32));

/// The best (rotation, shift) so far.
#[derive(Debug, Clone, Copy)]
struct Best {
    score: i64,
    rotation: usize,
    d_row: i32,
    d_col: i32,
    key: Key,
}

/// Whether a (rotation, set of shifts whose smallest shift key is `shift_key`) bounded by
/// `bound` can still matter against the best so far: it can score more, or as much while some
/// pair of the set wins the tie.
#[inline]
fn matters(
    best: Option<Best>,
    rotation: RotationKey,
    shift_key: (i64, i32, i32),
    bound: i64,
) -> bool {
    best.is_none_or(|b| bound > b.score || (bound == b.score && (rotation, shift_key) < b.key))
}

/// A rotation's tie-break key ([`RotationCandidate::tie_key`]).
type RotationKey = (u32, i32);

/// A set of shifts `[r0, r0 + 2^level) × [c0, c0 + 2^level)` and its alive rotations: the
/// range `alive` of the search's arena, each `(rotation, bound)` (its exact score for a single
/// shift).
#[derive(Debug, Clone, Copy)]
struct Set {
    r0: i32,
    c0: i32,
    alive: (usize, usize),
    /// The largest bound among the alive rotations.
    top: i64,
}

/// The state of one search over rotations.
struct Joint<'a> {
    rotations: Vec<RotationCandidate>,
    /// The rotations' tie-break keys.
    keys: Vec<RotationKey>,
    /// The rotations' short-term grids against the stored grid.
    batch: Batch<'a>,
    rows: (i32, i32),
    cols: (i32, i32),
    best: Option<Best>,
    /// The rotations of one batched call.
    picked: Vec<usize>,
    /// The alive rotations of the sets being searched, a stack of ranges (no allocation per
    /// set).
    arena: Vec<(usize, i64)>,
}

impl<'a> Joint<'a> {
    /// The window's part of the set `[r0, r0 + side) × [c0, c0 + side)`, inclusive, if any.
    fn clip(&self, r0: i32, c0: i32, side: i32) -> Option<(i32, i32, i32, i32)> {
        clip(self.rows, self.cols, r0, c0, side)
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

    /// The set of side `2^level` at `(r0, c0)` with the alive rotations among the arena's
    /// `rotations` and their bounds (exact scores at level 0), pushed onto the arena; `None`
    /// when none is alive.
    fn bound(&mut self, r0: i32, c0: i32, level: usize, rotations: (usize, usize)) -> Option<Set> {
        let side = 1i32 << level;
        let shift_key = self.min_key(r0, c0, side);
        self.picked.clear();
        self.picked
            .extend(self.arena[rotations.0..rotations.1].iter().map(|&(j, _)| j));
        let sums = self.batch.run(&self.picked, r0, c0, level);
        let (best, keys) = (self.best, &self.keys);
        let start = self.arena.len();
        for &j in &self.picked {
            let b = sums.get(j);
            if matters(best, keys[j], shift_key, b) {
                self.arena.push((j, b));
            }
        }
        let alive = &self.arena[start..];
        let top = alive.iter().map(|&(_, b)| b).max()?;
        Some(Set {
            r0,
            c0,
            alive: (start, self.arena.len()),
            top,
        })
    }

    /// Keeps `(rotation j, shift (r, c))` scoring `score` if it beats the best so far.
    fn offer(&mut self, j: usize, score: i64, r: i32, c: i32) {
        let shift_key = tie_key(r, c);
        if matters(self.best, self.keys[j], shift_key, score) {
            self.best = Some(Best {
                score,
                rotation: j,
                d_row: r,
                d_col: c,
                key: (self.keys[j], shift_key),
            });
        }
    }

    /// Orders sets best bound first, then by their nearest shift (a stable sort).
    fn sort(&self, sets: &mut [Set], side: i32) {
        let key = |set: &Set| {
            (
                std::cmp::Reverse(set.top),
                self.min_key(set.r0, set.c0, side),
            )
        };
        for i in 1..sets.len() {
            let mut j = i;
            while j > 0 && key(&sets[j - 1]) > key(&sets[j]) {
                sets.swap(j - 1, j);
                j -= 1;
            }
        }
    }

    /// Searches the sets `sets` of side `2^level` (their alive rotations in the arena), best
    /// bound first.
    fn visit_all(&mut self, sets: &mut [Set], level: usize) {
        let side = 1i32 << level;
        self.sort(sets, side);
        for &set in sets.iter() {
            let (start, end) = set.alive;
            if level == 0 {
                for i in start..end {
                    let (j, score) = self.arena[i];
                    self.offer(j, score, set.r0, set.c0);
                }
                continue;
            }
            // The rotations still alive against the best so far, compacted in place.
            let shift_key = self.min_key(set.r0, set.c0, side);
            let mut kept = start;
            for i in start..end {
                let (j, b) = self.arena[i];
                if matters(self.best, self.keys[j], shift_key, b) {
                    self.arena[kept] = (j, b);
                    kept += 1;
                }
            }
            if kept == start {
                continue;
            }
            let mark = self.arena.len();
            let half = side / 2;
            let mut kids = [set; 4];
            let mut n = 0;
            for (dr, dc) in [(0, 0), (0, half), (half, 0), (half, half)] {
                let (r, c) = (set.r0 + dr, set.c0 + dc);
                if self.clip(r, c, half).is_some()
                    && let Some(kid) = self.bound(r, c, level - 1, (start, kept))
                {
                    kids[n] = kid;
                    n += 1;
                }
            }
            self.visit_all(&mut kids[..n], level - 1);
            self.arena.truncate(mark);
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
        keys: short
            .iter()
            .map(|(rotation, _)| rotation.tie_key())
            .collect(),
        batch,
        rows,
        cols,
        best: None,
        picked: Vec::new(),
        arena: (0..short.len()).map(|j| (j, i64::MAX)).collect(),
    };
    let all = (0, short.len());
    let side = 1i32 << TOP_LEVEL;
    let mut tiles = Vec::new();
    for r0 in (rows.0..=rows.1).step_by(side as usize) {
        for c0 in (cols.0..=cols.1).step_by(side as usize) {
            tiles.extend(joint.bound(r0, c0, TOP_LEVEL, all));
        }
    }
    joint.visit_all(&mut tiles, TOP_LEVEL);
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
