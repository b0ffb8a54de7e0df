//! The branch and bound over shifts with the spectral bound (`spectra.rs`): a set of shifts is
//! bounded by the largest spectral bound of its shifts, and
//! a single shift whose spectral bound may win goes on to the per-cell bound and the exact sum of
//! [`Search`]. The spectral bound is exact but for pairs of unsaturated cells, so on the
//! project's grids only one to a few shifts per pair reach the exact sum.

use super::Search;
use super::spectra::padded_size;
use crate::shift_tree::{Need, SetBound};

/// The spectral bounds of one pair over the window.
pub(crate) struct SpectralSearch<'a> {
    search: Search<'a>,
    /// The bound of every shift of the window, row-major, `width` shifts a row.
    bounds: Vec<f64>,
    width: usize,
}

impl<'a> SpectralSearch<'a> {
    /// The spectral bounds of `search`'s pair, if both grids have spectra that match for its
    /// window (else the search is handed back).
    pub fn new(search: Search<'a>) -> Result<Self, Search<'a>> {
        let g = search.a.geometry;
        let (m_r, m_c) = (search.rows.1, search.cols.1);
        let size = padded_size(g.rows, g.cols, m_r as usize, m_c as usize);
        let bounds = match (search.a.spectra(size), search.b.spectra(size)) {
            (Some(a), Some(b)) if a.matches(b) => a.bounds(b, m_r, m_c, search.margin),
            _ => return Err(search),
        };
        Ok(Self {
            search,
            bounds,
            width: (2 * m_c + 1) as usize,
        })
    }

    /// The per-cell search it hands single shifts to.
    pub fn search(&self) -> &Search<'a> {
        &self.search
    }

    /// The shift of the largest bound (the first of them in row-major order): scored first,
    /// it most often is the best shift.
    pub fn peak(&self) -> (i32, i32) {
        let mut best = 0;
        for (i, &bound) in self.bounds.iter().enumerate() {
            if bound > self.bounds[best] {
                best = i;
            }
        }
        (
            self.search.rows.0 + (best / self.width) as i32,
            self.search.cols.0 + (best % self.width) as i32,
        )
    }

    /// The largest bound of the shifts `[r0, r0 + side) × [c0, c0 + side)` in the window.
    fn largest(&self, r0: i32, c0: i32, side: i32) -> f64 {
        let (i, j) = (
            (r0 - self.search.rows.0) as usize,
            (c0 - self.search.cols.0) as usize,
        );
        let rows = self.bounds.len() / self.width;
        let (i_end, j_end) = (
            (i + side as usize).min(rows),
            (j + side as usize).min(self.width),
        );
        let mut largest = f64::NEG_INFINITY;
        for row in self.bounds[i * self.width..i_end * self.width].chunks_exact(self.width) {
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
        self.search.bound(r0, c0, 0, need)
    }
}
