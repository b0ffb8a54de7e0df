//! The branch and bound over shifts with the spectral bound (`spectra.rs`): a set of shifts is
//! bounded by the largest spectral bound of its shifts (one look-up in a pyramid of maxima), and
//! a single shift whose spectral bound may win goes on to the per-cell bound and the exact sum of
//! [`Search`]. The spectral bound is exact but for pairs of unsaturated cells, so on the
//! project's grids only one to a few shifts per pair reach the exact sum.

use super::Search;
use super::spectra::padded_size;
use crate::shift_tree::{Need, SetBound, TOP_LEVEL};

/// The spectral bounds of one pair over the window, and their maxima over the sets of the
/// branch and bound.
pub(super) struct SpectralSearch<'s, 'a> {
    search: &'s Search<'a>,
    /// Level `l`: the largest bound of each set of side `2^l` whose corner lies a multiple of
    /// `2^l` from the window's first shift, row-major, `dims[l]` sets.
    levels: Vec<Vec<f64>>,
    dims: Vec<(usize, usize)>,
}

impl<'s, 'a> SpectralSearch<'s, 'a> {
    /// The spectral bounds of `search`'s pair, if both grids have spectra that match for its
    /// window.
    pub fn new(search: &'s Search<'a>) -> Option<Self> {
        let g = search.a.geometry;
        let (m_r, m_c) = (search.rows.1, search.cols.1);
        let size = padded_size(g.rows, g.cols, m_r as usize, m_c as usize);
        let (a, b) = (search.a.spectra(size)?, search.b.spectra(size)?);
        if !a.matches(b) {
            return None;
        }
        let base = a.bounds(b, m_r, m_c, search.margin);
        let mut dims = vec![((2 * m_r + 1) as usize, (2 * m_c + 1) as usize)];
        let mut levels = vec![base];
        for level in 1..=TOP_LEVEL {
            let (next, next_dims) = halve(&levels[level - 1], dims[level - 1]);
            levels.push(next);
            dims.push(next_dims);
        }
        Some(Self {
            search,
            levels,
            dims,
        })
    }

    /// The shift of the largest bound (the first of them in row-major order): scored first,
    /// it most often is the best shift.
    pub fn peak(&self) -> (i32, i32) {
        // Down the pyramid: from the best top-level set into a child that holds its maximum.
        let top = &self.levels[TOP_LEVEL];
        let mut at = (0..top.len()).fold(0, |best, i| if top[i] > top[best] { i } else { best });
        let (mut r, mut c) = (at / self.dims[TOP_LEVEL].1, at % self.dims[TOP_LEVEL].1);
        for level in (0..TOP_LEVEL).rev() {
            let (rows, cols) = self.dims[level];
            let want = self.levels[level + 1][at];
            let child = [(0, 0), (0, 1), (1, 0), (1, 1)]
                .into_iter()
                .map(|(dr, dc)| (2 * r + dr, 2 * c + dc))
                .find(|&(y, x)| y < rows && x < cols && self.levels[level][y * cols + x] == want)
                .expect("a set's maximum is one of its children's");
            (r, c) = child;
            at = r * cols + c;
        }
        (self.search.rows.0 + r as i32, self.search.cols.0 + c as i32)
    }
}

/// The maxima of `rows × cols` values (row-major) over squares of two by two, the last row and
/// column of an odd side standing alone.
fn halve(values: &[f64], (rows, cols): (usize, usize)) -> (Vec<f64>, (usize, usize)) {
    let (half_rows, half_cols) = (rows.div_ceil(2), cols.div_ceil(2));
    let max_of = |pair: &[f64]| pair.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut across = Vec::with_capacity(rows * half_cols);
    for row in values.chunks_exact(cols) {
        across.extend(row.chunks(2).map(max_of));
    }
    let mut down = Vec::with_capacity(half_rows * half_cols);
    for pair in across.chunks(2 * half_cols) {
        let (top, bottom) = pair.split_at(half_cols.min(pair.len()));
        if bottom.is_empty() {
            down.extend_from_slice(top);
        } else {
            down.extend(top.iter().zip(bottom).map(|(a, b)| a.max(*b)));
        }
    }
    (down, (half_rows, half_cols))
}

impl SetBound for SpectralSearch<'_, '_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        let i = ((r0 - self.search.rows.0) >> level) as usize;
        let j = ((c0 - self.search.cols.0) >> level) as usize;
        let bound = self.levels[level][i * self.dims[level].1 + j];
        if need.hopeless(bound) {
            return None;
        }
        if level > 0 {
            return Some(bound);
        }
        self.search.bound(r0, c0, 0, need)
    }
}
