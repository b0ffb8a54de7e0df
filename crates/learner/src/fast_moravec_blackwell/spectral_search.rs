//! The branch and bound over shifts with the spectral bound (`spectra.rs`): a set of shifts is
//! bounded by the largest spectral bound of its shifts, and
//! a single shift whose spectral bound may win goes on to the per-cell bound and the exact sum of
//! [`Search`]. The spectral bound is exact but for pairs of unsaturated cells, so on the
//! project's grids only one to a few shifts per pair reach the exact sum.

use super::Search;
use super::spectra::padded_size;
use crate::shift_tree::{Need, SetBound};

/// Most shifts whose bound may reach the score of the shift of the largest bound. Past it the
/// spectral bound is too loose to pay (grids with few saturated cells, or a saturation so near 1
/// that the polynomial is loose): each such shift costs a per-cell bound, and the per-cell
/// search of the whole window costs about five hundred.
const LOOSE_SHIFTS: usize = 256;

/// The spectral bounds of one pair over the window.
pub(crate) struct SpectralSearch<'a> {
    search: Search<'a>,
    /// The bound of every shift of the window, row-major.
    bounds: Vec<f64>,
    /// The shift of the largest bound (the first in row-major order) and its exact score.
    peak: (i32, i32, f64),
}

impl<'a> SpectralSearch<'a> {
    /// The spectral bounds of `search`'s pair, if both grids have spectra that match for its
    /// window and the bounds are tight enough to pay (else the search is handed back): at most
    /// [`LOOSE_SHIFTS`] shifts may reach the exact score of the shift of the largest bound.
    pub fn new(search: Search<'a>) -> Result<Self, Search<'a>> {
        let g = search.a.geometry;
        let (m_r, m_c) = (search.rows.1, search.cols.1);
        let size = padded_size(g.rows, g.cols, m_r as usize, m_c as usize);
        let bounds = match (search.a.spectra(size), search.b.spectra(size)) {
            (Some(a), Some(b)) if a.matches(b) => a.bounds(b, m_r, m_c, search.margin),
            _ => return Err(search),
        };
        // A bound that is not a number would compare below everything and prune its shift.
        if !bounds.iter().all(|b| b.is_finite()) {
            return Err(search);
        }
        let width = (2 * m_c + 1) as usize;
        let mut best = 0;
        for (i, &bound) in bounds.iter().enumerate() {
            if bound > bounds[best] {
                best = i;
            }
        }
        let (r, c) = (
            search.rows.0 + (best / width) as i32,
            search.cols.0 + (best % width) as i32,
        );
        let anything = Need {
            score: f64::NEG_INFINITY,
            strict: false,
        };
        let score = search
            .exact(i64::from(r), i64::from(c), anything)
            .expect("nothing is hopeless against −∞");
        let loose = bounds.iter().filter(|&&b| b >= score).count();
        if loose > LOOSE_SHIFTS {
            return Err(search);
        }
        Ok(Self {
            search,
            bounds,
            peak: (r, c, score),
        })
    }

    /// The per-cell search it hands single shifts to.
    pub fn search(&self) -> &Search<'a> {
        &self.search
    }

    /// The shift of the largest bound (the first of them in row-major order): scored first,
    /// it most often is the best shift.
    pub fn peak(&self) -> (i32, i32) {
        (self.peak.0, self.peak.1)
    }

    /// The largest bound of the shifts `[r0, r0 + side) × [c0, c0 + side)` in the window.
    fn largest(&self, r0: i32, c0: i32, side: i32) -> f64 {
        let (rows, cols) = (self.search.rows, self.search.cols);
        let width = (cols.1 - cols.0 + 1) as usize;
        let (i, j) = ((r0 - rows.0) as usize, (c0 - cols.0) as usize);
        let (i_end, j_end) = (
            (i + side as usize).min((rows.1 - rows.0 + 1) as usize),
            (j + side as usize).min(width),
        );
        let mut largest = f64::NEG_INFINITY;
        for row in self.bounds[i * width..i_end * width].chunks_exact(width) {
            for &bound in &row[j..j_end] {
                largest = if bound > largest { bound } else { largest };
            }
        }
        largest
    }
}

impl SetBound for SpectralSearch<'_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let bound = self.largest(r0, c0, 1 << level);
        if need.hopeless(bound) {
            return None;
        }
        if level > 0 {
            return Some(bound);
        }
        if (r0, c0) == (self.peak.0, self.peak.1) {
            // Scored already; hopeless exactly when its exact sum would have said so.
            let score = self.peak.2;
            return (!need.hopeless(score)).then_some(score);
        }
        self.search.bound(r0, c0, 0, need)
    }
}
