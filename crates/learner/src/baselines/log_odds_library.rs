//! The log-odds correlation recogniser (`log-odds-correlation`, issue 28 part 6): the
//! evidence-grid case library with F replaced by the plain correlation of the two log-odds
//! grids ([`log_odds_correlation`](crate::baselines::LogOddsCorrelator)), maximised over the
//! same registration window — registration without the ternary classes, the template matching
//! of Moravec & Elfes (1985) on log-odds.
//!
//! Recognition is the nearest neighbour by registered correlation, ties to the case stored
//! first; the score is that correlation (a sum of log-odds products, unbounded); the position
//! estimate is the case's position plus the registration shift, as for the evidence-grid
//! library.

use crate::baselines::log_odds_correlation::{LogOddsCorrelator, LogOddsSpectrum};
use crate::baselines::recognizer::{
    PairScore, PlaceGuess, PlaceRecognizer, SensedCase, best_pair_guess, check_place,
};
use crate::error::LearnerError;
use crate::registration::RegistrationWindow;
use placelearn_grid::Point2;

/// A case library registered by plain log-odds correlation.
#[derive(Debug, Clone)]
pub struct LogOddsCorrelationLibrary {
    window: RegistrationWindow,
    /// Planned for the first stored grid's geometry.
    correlator: Option<LogOddsCorrelator>,
    cases: Vec<(String, Point2, LogOddsSpectrum)>,
}

impl LogOddsCorrelationLibrary {
    /// An empty library searching the shifts of `window`.
    pub fn new(window: RegistrationWindow) -> Self {
        Self {
            window,
            correlator: None,
            cases: Vec::new(),
        }
    }

    fn correlator(&self) -> Result<&LogOddsCorrelator, LearnerError> {
        self.correlator.as_ref().ok_or(LearnerError::EmptyLibrary)
    }

    fn pair_scores_of(&self, case: &SensedCase) -> Result<Vec<PairScore>, LearnerError> {
        let correlator = self.correlator()?;
        let short = correlator.spectrum(case.grid())?;
        self.cases
            .iter()
            .map(|(_, position, stored)| {
                let reg = correlator.register(&short, stored)?;
                let (dx, dy) = reg.shift_m(correlator.geometry());
                Ok(PairScore {
                    score: reg.score,
                    estimated_position: Some(Point2::new(position.x + dx, position.y + dy)),
                })
            })
            .collect()
    }
}

impl PlaceRecognizer for LogOddsCorrelationLibrary {
    fn label(&self) -> String {
        format!(
            "log-odds-correlation(window=±{}×±{})",
            self.window.max_shift_rows, self.window.max_shift_cols
        )
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        check_place(place)?;
        if self.correlator.is_none() {
            self.correlator = Some(LogOddsCorrelator::new(
                *case.grid().geometry(),
                self.window,
            )?);
        }
        let spectrum = self.correlator()?.spectrum(case.grid())?;
        self.cases
            .push((place.to_owned(), case.position(), spectrum));
        Ok(())
    }

    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        let scores = self.pair_scores_of(case)?;
        best_pair_guess(&scores, |i| &self.cases[i].0)
    }

    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        Some(self.pair_scores_of(case))
    }

    fn stored_cases(&self) -> usize {
        self.cases.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::{EvidenceGrid, GridGeometry};

    #[test]
    fn a_shifted_view_is_recognised_with_its_position() {
        let geometry = GridGeometry {
            rows: 16,
            cols: 16,
            cell_m: 0.5,
        };
        // Two places: an occupied bar along a row, or along a column.
        let case = |x: f64, f: &dyn Fn(i64, i64) -> bool, shift: (i64, i64)| {
            let values = (0..256)
                .map(|i| {
                    let (r, c) = (i / 16 + shift.0, i % 16 + shift.1);
                    if f(r, c) { 2.0 } else { -0.5 }
                })
                .collect();
            let grid =
                EvidenceGrid::from_log_odds(geometry, Point2::new(x, 0.0), 10.0, values).unwrap();
            SensedCase::new(grid, Vec::new()).unwrap()
        };
        let row_bar = |r: i64, c: i64| r == 5 && (3..12).contains(&c);
        let col_bar = |r: i64, c: i64| c == 7 && (2..10).contains(&r);
        let mut library = LogOddsCorrelationLibrary::new(RegistrationWindow::new(4, 4));
        assert!(library.recognize(&case(0.0, &row_bar, (0, 0))).is_err());
        library.store("row", &case(0.0, &row_bar, (0, 0))).unwrap();
        library.store("col", &case(20.0, &col_bar, (0, 0))).unwrap();
        // Seen from one row up and two columns left: short (r, c) is stored (r + 1, c − 2).
        let guess = library.recognize(&case(99.0, &col_bar, (1, -2))).unwrap();
        assert_eq!(guess.place, "col");
        assert_eq!(guess.case_index, Some(1));
        // Shift (1, −2) cells of 0.5 m: 1 m west, 0.5 m south of the stored case.
        assert_eq!(guess.estimated_position, Some(Point2::new(19.0, -0.5)));
        assert_eq!(library.stored_cases(), 2);
        assert!(library.label().contains("±4×±4"));
    }
}
