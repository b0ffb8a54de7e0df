//! The bounds a pair of grids gives the branch and bound: the spectral bound when both grids
//! have spectra that match for the window (the common case: the same saturation and the window
//! of their first registration), the per-cell bound with line bounds otherwise. Either way the
//! search's result is exactly the naive loop's; only its speed differs.

use super::spectral_search::SpectralSearch;
use super::{MbGrid, Search};
use crate::error::LearnerError;
use crate::registration::{RegistrationWindow, check_same_geometry};
use crate::shift_tree::{Need, SetBound};
use crate::ternary_search::register_ternary_pair;

/// The bounds of one pair of grids over one window.
pub(crate) enum PairBound<'a> {
    /// Every shift bounded at once by one inverse FFT (`spectra.rs`).
    Spectral(SpectralSearch<'a>),
    /// Per-cell bounds over window extremes, and per-line bounds.
    PerCell(Search<'a>),
}

impl<'a> PairBound<'a> {
    /// The best bounds available for `(a, b)` over `window` (errors when the geometries
    /// differ).
    pub fn checked(
        a: &'a MbGrid,
        b: &'a MbGrid,
        window: RegistrationWindow,
    ) -> Result<Self, LearnerError> {
        check_same_geometry(&a.geometry, &b.geometry)?;
        Ok(match SpectralSearch::new(Search::new(a, b, window)) {
            Ok(spectral) => Self::Spectral(spectral),
            Err(search) => Self::PerCell(search.with_lines()),
        })
    }

    /// The window's row and column shifts, inclusive.
    pub fn window(&self) -> ((i32, i32), (i32, i32)) {
        let search = match self {
            Self::Spectral(s) => s.search(),
            Self::PerCell(s) => s,
        };
        (search.rows, search.cols)
    }

    /// Shifts likely to score well, to be scored first so that the search starts with a good
    /// incumbent (the result does not depend on them): the shift of the largest spectral bound,
    /// or else the ternary match's best shift (found a hundred times faster than the per-cell
    /// search; most often the Moravec/Blackwell one or near it).
    pub fn hints(&self) -> Vec<(i32, i32)> {
        match self {
            Self::Spectral(s) => vec![s.peak()],
            Self::PerCell(s) => {
                let (rows, cols) = (s.rows.1 as usize, s.cols.1 as usize);
                register_ternary_pair(
                    &s.a.ternary,
                    &s.b.ternary,
                    RegistrationWindow::new(rows, cols),
                )
                .map(|(r, _)| vec![(r.shift_rows, r.shift_cols)])
                .unwrap_or_default()
            }
        }
    }
}

impl SetBound for PairBound<'_> {
    fn bound(&self, r0: i32, c0: i32, level: usize, need: Need) -> Option<f64> {
        match self {
            Self::Spectral(s) => s.bound(r0, c0, level, need),
            Self::PerCell(s) => s.bound(r0, c0, level, need),
        }
    }
}
