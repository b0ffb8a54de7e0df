//! Branch and bound over the shifts of a registration window, shared by the fast paths.
//!
//! The window's shifts are covered by square sets of side `2^TOP_LEVEL`, split into quadrants
//! down to single shifts. A metric supplies, for any set, an upper bound on the score of its
//! shifts (and for a single shift its exact score); sets are visited best bound first, and a set
//! whose bound cannot beat the best so far under the tie-break rule is dropped. Pruning therefore
//! never changes the result: it is exactly the exhaustive search's.
//!
//! **Both directions at once.** Both metrics' scores are symmetric: the score of (short `a`,
//! stored `b`) at shift `t` is that of (`b`, `a`) at `−t`, term for term in the same order. The
//! window is symmetric too, so one search over `a`'s scores answers both registrations: they
//! share the best score and differ only in the tie-break among equal scores (the key of `t` for
//! `(a, b)`, of `−t` for `(b, a)`). [`best_shift_pair`] keeps one incumbent per direction and
//! drops a set only when it is hopeless for both.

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

/// The part of the set `[r0, r0 + side) × [c0, c0 + side)` inside the window `rows × cols`
/// (inclusive ranges), as inclusive `(r_lo, r_hi, c_lo, c_hi)`, if any.
pub(crate) fn clip(
    rows: (i32, i32),
    cols: (i32, i32),
    r0: i32,
    c0: i32,
    side: i32,
) -> Option<(i32, i32, i32, i32)> {
    let (r_lo, r_hi) = (r0.max(rows.0), (r0 + side - 1).min(rows.1));
    let (c_lo, c_hi) = (c0.max(cols.0), (c0 + side - 1).min(cols.1));
    (r_lo <= r_hi && c_lo <= c_hi).then_some((r_lo, r_hi, c_lo, c_hi))
}

/// A metric's bounds over sets of shifts.
pub(crate) trait SetBound {
    /// For the set `[r0, r0 + 2^level) × [c0, c0 + 2^level)`: an upper bound on the score of
    /// every shift in it (for `level == 0`, the exact score of the shift `(r0, c0)`), or `None`
    /// when the metric can show that the set is hopeless for `need`.
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64>;
}

/// Per-line bounds (one per row shift or column shift of the window, from its first shift) and
/// their maxima over every run of `2^level` consecutive shifts, `level ≤ TOP_LEVEL`, so that a
/// set's best line bound is one look-up.
#[derive(Debug, Clone)]
pub(crate) struct LineMax<T> {
    /// Shifts of the window along the line.
    len: usize,
    /// `max[level·len + i]`: the largest bound of shifts `i .. i + 2^level` (clipped to the
    /// window).
    max: Vec<T>,
}

impl<T: Copy + PartialOrd> LineMax<T> {
    /// The maxima of `bounds` over every run of `2^level` shifts.
    pub fn new(bounds: Vec<T>) -> Self {
        let len = bounds.len();
        let mut max = bounds;
        let Some(&fill) = max.first() else {
            return Self { len, max };
        };
        max.resize(len * (TOP_LEVEL + 1), fill);
        for level in 1..=TOP_LEVEL {
            let half = (1usize << (level - 1)).min(len);
            let (done, rest) = max.split_at_mut(level * len);
            let (prev, here) = (&done[(level - 1) * len..], &mut rest[..len]);
            // A run reaching past the line's end is the run that stops there.
            for ((out, &a), &b) in here.iter_mut().zip(prev).zip(&prev[half..]) {
                *out = if b > a { b } else { a };
            }
            here[len - half..].copy_from_slice(&prev[len - half..]);
        }
        Self { len, max }
    }

    /// The largest bound of shifts `start .. start + 2^level` (indices from the window's first
    /// shift, clipped to the window).
    #[inline]
    pub fn get(&self, start: usize, level: usize) -> T {
        debug_assert!(start < self.len);
        self.max[level * self.len + start]
    }
}

/// The best shift `(score, d_row, d_col)` of the window `rows × cols` (inclusive ranges) and
/// its exact score.
pub(crate) fn best_shift<B: SetBound>(
    metric: &B,
    rows: (i32, i32),
    cols: (i32, i32),
) -> (f64, i32, i32) {
    best_shift_hinted(metric, rows, cols, &[])
}

/// [`best_shift`], scoring the shifts `hints` (likely good ones) first, so that the search
/// starts with a good incumbent; the result is the same.
pub(crate) fn best_shift_hinted<B: SetBound>(
    metric: &B,
    rows: (i32, i32),
    cols: (i32, i32),
    hints: &[(i32, i32)],
) -> (f64, i32, i32) {
    let mut tree = Tree::new(metric, rows, cols, false, None);
    tree.score_hints(hints);
    let tiles = tree.tiles();
    tree.run(tiles).0.best
}

/// Both directions of a symmetric metric over a symmetric window (`rows.0 == −rows.1`,
/// `cols.0 == −cols.1`): the best shift for `(a, b)` and the best shift for `(b, a)`, each as
/// `(score, d_row, d_col)` in its own direction's coordinates.
pub(crate) fn best_shift_pair<B: SetBound>(
    metric: &B,
    rows: (i32, i32),
    cols: (i32, i32),
) -> ((f64, i32, i32), (f64, i32, i32)) {
    best_shift_pair_hinted(metric, rows, cols, &[])
}

/// [`best_shift_pair`], scoring the shifts `hints` (likely good ones, in `a`'s coordinates)
/// first, so that the search starts with a good incumbent; the result is the same.
pub(crate) fn best_shift_pair_hinted<B: SetBound>(
    metric: &B,
    rows: (i32, i32),
    cols: (i32, i32),
    hints: &[(i32, i32)],
) -> ((f64, i32, i32), (f64, i32, i32)) {
    debug_assert!(rows.0 == -rows.1 && cols.0 == -cols.1, "symmetric window");
    let mut tree = Tree::new(metric, rows, cols, true, None);
    tree.score_hints(hints);
    let tiles = tree.tiles();
    let (forward, backward) = tree.run(tiles);
    let (score, r, c) = backward.best;
    (forward.best, (score, -r, -c))
}

/// A score that a search must beat: a shift matters only if it scores more than `score`, or
/// exactly `score` when not `strict`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Floor {
    pub score: f64,
    pub strict: bool,
}

/// [`best_shift`], but only among shifts that beat `floor`: `None` when no shift does. When
/// some shift does, the result is exactly [`best_shift`]'s (the best shift beats the floor, and
/// so do all shifts tied with it).
pub(crate) fn best_shift_above<B: SetBound>(
    metric: &B,
    rows: (i32, i32),
    cols: (i32, i32),
    floor: Floor,
) -> Option<(f64, i32, i32)> {
    let tree = Tree::new(metric, rows, cols, false, Some(floor));
    let tiles = tree.tiles();
    let (best, _) = tree.run(tiles);
    (best.key != FLOOR_STRICT && best.key != NO_KEY).then_some(best.best)
}

/// The best `(score, d_row, d_col)` so far for one direction, with its tie-break key.
#[derive(Debug, Clone, Copy)]
struct Incumbent {
    best: (f64, i32, i32),
    key: (i64, i32, i32),
}

/// The state of one search.
struct Tree<'m, B> {
    metric: &'m B,
    rows: (i32, i32),
    cols: (i32, i32),
    /// Whether the second incumbent (the mirrored direction) is tracked.
    mirror: bool,
    /// The incumbents of the direct and the mirrored direction. Both see every exact score, so
    /// they always hold the same score.
    incumbents: [Incumbent; 2],
}

const NO_KEY: (i64, i32, i32) = (i64::MAX, i32::MAX, i32::MAX);

/// An `f64` ordered by `total_cmp`, for sort keys.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrdF64(f64);

impl Eq for OrdF64 {}

impl PartialOrd for OrdF64 {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for OrdF64 {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The keys of an incumbent standing for a floor rather than a shift: every set loses ties
/// against a strict floor (`FLOOR_STRICT` is below every key), none against a non-strict one.
const FLOOR_STRICT: (i64, i32, i32) = (i64::MIN, i32::MIN, i32::MIN);

impl<'m, B: SetBound> Tree<'m, B> {
    fn new(
        metric: &'m B,
        rows: (i32, i32),
        cols: (i32, i32),
        mirror: bool,
        floor: Option<Floor>,
    ) -> Self {
        let start = match floor {
            None => Incumbent {
                best: (f64::NEG_INFINITY, 0, 0),
                key: NO_KEY,
            },
            Some(f) => Incumbent {
                best: (f.score, 0, 0),
                key: if f.strict { FLOOR_STRICT } else { NO_KEY },
            },
        };
        Self {
            metric,
            rows,
            cols,
            mirror,
            incumbents: [start, start],
        }
    }

    /// Scores the single shifts `hints` (those inside the window) as incumbents.
    fn score_hints(&mut self, hints: &[(i32, i32)]) {
        for &(r, c) in hints {
            if self.clip(r, c, 1).is_some()
                && let Some(score) = self.set_bound(r, c, 0)
            {
                self.visit(score, r, c, 0);
            }
        }
    }

    /// The bounds of the top-level sets that can beat the incumbents, best first.
    fn tiles(&self) -> Vec<(f64, i32, i32)> {
        let side = 1i32 << TOP_LEVEL;
        let mut tiles = Vec::new();
        for r0 in (self.rows.0..=self.rows.1).step_by(side as usize) {
            for c0 in (self.cols.0..=self.cols.1).step_by(side as usize) {
                if let Some(bound) = self.set_bound(r0, c0, TOP_LEVEL) {
                    tiles.push((bound, r0, c0));
                }
            }
        }
        self.sort(&mut tiles, side);
        tiles
    }

    /// Searches the top-level sets `tiles` (best first); the incumbents at the end.
    fn run(mut self, tiles: Vec<(f64, i32, i32)>) -> (Incumbent, Incumbent) {
        for (bound, r, c) in tiles {
            self.visit(bound, r, c, TOP_LEVEL);
        }
        (self.incumbents[0], self.incumbents[1])
    }

    /// The window's part of the set `[r0, r0 + side) × [c0, c0 + side)`, inclusive, if any.
    fn clip(&self, r0: i32, c0: i32, side: i32) -> Option<(i32, i32, i32, i32)> {
        clip(self.rows, self.cols, r0, c0, side)
    }

    /// The smallest tie-break keys of the window's part of a set (the shift nearest (0, 0)):
    /// as seen by the direct direction, and by the mirrored one (the key of `−t`).
    fn min_keys(&self, r0: i32, c0: i32, side: i32) -> [(i64, i32, i32); 2] {
        match self.clip(r0, c0, side) {
            Some((r_lo, r_hi, c_lo, c_hi)) => {
                let direct = tie_key(0i32.clamp(r_lo, r_hi), 0i32.clamp(c_lo, c_hi));
                let mirrored = tie_key(0i32.clamp(-r_hi, -r_lo), 0i32.clamp(-c_hi, -c_lo));
                [direct, mirrored]
            }
            None => [NO_KEY, NO_KEY],
        }
    }

    fn need(&self, r0: i32, c0: i32, side: i32) -> Need {
        let [direct, mirrored] = self.min_keys(r0, c0, side);
        let [a, b] = &self.incumbents;
        Need {
            score: a.best.0,
            strict: direct >= a.key && (!self.mirror || mirrored >= b.key),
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
        sets.sort_by_cached_key(|&(bound, r, c)| {
            (
                std::cmp::Reverse(OrdF64(bound)),
                self.min_keys(r, c, side)[0],
            )
        });
    }

    /// Records the exact `score` of shift `(r, c)` in each direction's incumbent it beats.
    fn offer(&mut self, score: f64, r: i32, c: i32) {
        let keys = [tie_key(r, c), tie_key(-r, -c)];
        for (incumbent, key) in self.incumbents.iter_mut().zip(keys) {
            if score > incumbent.best.0 || (score == incumbent.best.0 && key < incumbent.key) {
                *incumbent = Incumbent {
                    best: (score, r, c),
                    key,
                };
            }
        }
    }

    /// Searches the set of side `2^level` at (r0, c0) whose bound is `bound`.
    fn visit(&mut self, bound: f64, r0: i32, c0: i32, level: usize) {
        let side = 1i32 << level;
        if self.need(r0, c0, side).hopeless(bound) {
            return;
        }
        if level == 0 {
            // A single shift: the bound is its exact score.
            self.offer(bound, r0, c0);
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
        // Best bound first, then nearest shift (a small insertion sort: at most four sets).
        let key = |&(b, r, c): &(f64, i32, i32)| {
            (OrdF64(b), std::cmp::Reverse(self.min_keys(r, c, half)[0]))
        };
        for i in 1..kids.len() {
            let mut j = i;
            while j > 0 && key(&kids[j - 1]) < key(&kids[j]) {
                kids.swap(j - 1, j);
                j -= 1;
            }
        }
        for &(b, r, c) in kids.iter() {
            self.visit(b, r, c, level - 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_maxima_are_the_maxima_of_each_run() {
        let bounds: Vec<i64> = (0..37).map(|i| (i * 7919 % 23) - 11).collect();
        let line = LineMax::new(bounds.clone());
        for level in 0..=TOP_LEVEL {
            for start in 0..bounds.len() {
                let end = (start + (1 << level)).min(bounds.len());
                let want = bounds[start..end].iter().copied().max().unwrap();
                assert_eq!(line.get(start, level), want, "level {level} start {start}");
            }
        }
    }
}
