//! Branch and bound over the shifts of a registration window, shared by the fast paths.
//!
//! The window's shifts are covered by square sets of side `2^TOP_LEVEL`, split into quadrants
//! down to single shifts. A metric supplies, for any set, an upper bound on the score of its
//! shifts (and for a single shift its exact score); sets are visited best bound first, and a set
//! whose bound cannot beat the best so far under the tie-break rule is dropped. Pruning therefore
//! never changes the result: it is exactly the exhaustive search's.

use crate::registration::tie_key;

/// Side of the top-level sets is `2^TOP_LEVEL` shifts.
pub(crate) const TOP_LEVEL: usize = 4;

/// What a set's shifts must score to matter: at least `score`, or more than `score` when
/// `strict` (every shift of the set loses ties against the best so far).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Need {
    pub score: f64,
    pub strict: bool,
}

impl Need {
    /// True when a set whose scores are at most `bound` cannot matter.
    #[inline]
    pub fn hopeless(&self, bound: f64) -> bool {
        bound < self.score || (self.strict && bound == self.score)
    }
}

/// A metric's bounds over sets of shifts.
pub(crate) trait SetBound {
    /// For the set `[r0, r0 + 2^level) × [c0, c0 + 2^level)`: an upper bound on the score of
    /// every shift in it (for `level == 0`, the exact score of the shift `(r0, c0)`), or `None`
    /// when the metric can show that the set is hopeless for `need`.
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64>;
}

/// The best shift of the window `rows × cols` (inclusive ranges) and its exact score.
pub(crate) fn best_shift<B: SetBound>(
    metric: &B,
    rows: (i32, i32),
    cols: (i32, i32),
) -> (f64, i32, i32) {
    let mut tree = Tree {
        metric,
        rows,
        cols,
        best: (f64::NEG_INFINITY, 0, 0),
        best_key: (i64::MAX, i32::MAX, i32::MAX),
    };
    let side = 1i32 << TOP_LEVEL;
    let mut tiles = Vec::new();
    for r0 in (rows.0..=rows.1).step_by(side as usize) {
        for c0 in (cols.0..=cols.1).step_by(side as usize) {
            if let Some(bound) = tree.set_bound(r0, c0, TOP_LEVEL) {
                tiles.push((bound, r0, c0));
            }
        }
    }
    tree.sort(&mut tiles, side);
    for (bound, r, c) in tiles {
        tree.visit(bound, r, c, TOP_LEVEL);
    }
    tree.best
}

/// The state of one search.
struct Tree<'m, B> {
    metric: &'m B,
    rows: (i32, i32),
    cols: (i32, i32),
    /// Best (score, d_row, d_col) so far.
    best: (f64, i32, i32),
    best_key: (i64, i32, i32),
}

impl<B: SetBound> Tree<'_, B> {
    /// The window's part of the set `[r0, r0 + side) × [c0, c0 + side)`, inclusive, if any.
    fn clip(&self, r0: i32, c0: i32, side: i32) -> Option<(i32, i32, i32, i32)> {
        let (r_lo, r_hi) = (r0.max(self.rows.0), (r0 + side - 1).min(self.rows.1));
        let (c_lo, c_hi) = (c0.max(self.cols.0), (c0 + side - 1).min(self.cols.1));
        (r_lo <= r_hi && c_lo <= c_hi).then_some((r_lo, r_hi, c_lo, c_hi))
    }

    /// The smallest tie-break key of the window's part of a set (the shift nearest (0, 0)).
    fn min_key(&self, r0: i32, c0: i32, side: i32) -> (i64, i32, i32) {
        match self.clip(r0, c0, side) {
            Some((r_lo, r_hi, c_lo, c_hi)) => {
                tie_key(0i32.clamp(r_lo, r_hi), 0i32.clamp(c_lo, c_hi))
            }
            None => (i64::MAX, i32::MAX, i32::MAX),
        }
    }

    fn need(&self, r0: i32, c0: i32, side: i32) -> Need {
        Need {
            score: self.best.0,
            strict: self.min_key(r0, c0, side) >= self.best_key,
        }
    }

    /// The set's bound, unless it lies outside the window or is hopeless.
    fn set_bound(&self, r0: i32, c0: i32, level: usize) -> Option<f64> {
        let side = 1i32 << level;
        self.clip(r0, c0, side)?;
        let need = self.need(r0, c0, side);
        let bound = self.metric.bound(r0, c0, level, need)?;
        (!need.hopeless(bound)).then_some(bound)
    }

    /// Orders sets best bound first, then by their nearest shift.
    fn sort(&self, sets: &mut [(f64, i32, i32)], side: i32) {
        sets.sort_by(|x, y| {
            y.0.total_cmp(&x.0).then_with(|| {
                self.min_key(x.1, x.2, side)
                    .cmp(&self.min_key(y.1, y.2, side))
            })
        });
    }

    /// Searches the set of side `2^level` at (r0, c0) whose bound is `bound`.
    fn visit(&mut self, bound: f64, r0: i32, c0: i32, level: usize) {
        let side = 1i32 << level;
        if self.need(r0, c0, side).hopeless(bound) {
            return;
        }
        if level == 0 {
            // A single shift: the bound is its exact score, and it beats the best so far.
            self.best = (bound, r0, c0);
            self.best_key = tie_key(r0, c0);
            return;
        }
        let half = side / 2;
        let mut kids = [(0.0, 0, 0); 4];
        let mut n = 0;
        for (dr, dc) in [(0, 0), (0, half), (half, 0), (half, half)] {
            if let Some(b) = self.set_bound(r0 + dr, c0 + dc, level - 1) {
                kids[n] = (b, r0 + dr, c0 + dc);
                n += 1;
            }
        }
        let kids = &mut kids[..n];
        self.sort(kids, half);
        for &(b, r, c) in kids.iter() {
            self.visit(b, r, c, level - 1);
        }
    }
}
