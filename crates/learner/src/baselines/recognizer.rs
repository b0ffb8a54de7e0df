//! What every place-recognition method sees and answers: a [`SensedCase`] (the evidence grid
//! and the raw readings it was built from), the [`PlaceRecognizer`] trait, and its
//! [`PlaceGuess`].

use crate::error::LearnerError;
use placelearn_grid::{EvidenceGrid, Point2, SonarReading, check_reading};

/// One observation of a place: the evidence grid and the sonar readings fused into it.
///
/// The grid is centred on the robot's (first) position, which is the case's position; the
/// readings are in the world frame (`origin` in world metres, `bearing_rad` counter-clockwise
/// from world +x, as the compass gives it). Grid-based methods read the grid, reading-based
/// methods (ELDEN-style) the readings; both come from the same scans, so every method is run on
/// the same data.
#[derive(Debug, Clone, PartialEq)]
pub struct SensedCase {
    grid: EvidenceGrid,
    readings: Vec<SonarReading>,
}

impl SensedCase {
    /// A case from its grid and readings.
    ///
    /// Errors when a reading cannot be interpreted (non-finite origin or bearing, negative or
    /// non-finite range, bad half-cone or maximum range). An empty reading list is allowed (a
    /// grid-only case); reading-based methods then refuse it when they see it.
    pub fn new(grid: EvidenceGrid, readings: Vec<SonarReading>) -> Result<Self, LearnerError> {
        for reading in &readings {
            check_reading(reading)?;
        }
        Ok(Self { grid, readings })
    }

    /// The evidence grid.
    pub fn grid(&self) -> &EvidenceGrid {
        &self.grid
    }

    /// The raw readings, world frame, in the order given.
    pub fn readings(&self) -> &[SonarReading] {
        &self.readings
    }

    /// The case's position: the grid's centre (the robot's first position), metres.
    pub fn position(&self) -> Point2 {
        self.grid.centre()
    }
}

/// The answer of [`PlaceRecognizer::recognize`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceGuess {
    /// The recognised place.
    pub place: String,
    /// The method's match score of the winner; higher is better. Its unit depends on the method
    /// (see each method's documentation); scores of different methods are not comparable.
    pub score: f64,
    /// For methods that retrieve one stored case, the index of that case in storage order;
    /// `None` for methods that match a summary of a place (ELDEN-style means).
    pub case_index: Option<usize>,
    /// The method's estimate of where the robot stands, when it gives one: the retrieved case's
    /// position, plus the registration shift for the grid-registration methods.
    pub estimated_position: Option<Point2>,
}

/// A place-recognition method: learns from labelled cases, recognises the place of a new one.
///
/// Every method of the baseline study implements this trait, so a harness runs them all the
/// same way: store the training cases in order, recognising the test cases whenever it wants a
/// point of the learning curve. Recognition never changes the recogniser.
pub trait PlaceRecognizer: std::fmt::Debug + Send + Sync {
    /// A label for reports and file names, with the parameters that matter, e.g.
    /// `scan-context(rings=20,sectors=60)`.
    fn label(&self) -> String;

    /// Learns one labelled case. The same place may be stored many times.
    ///
    /// Errors when the place name is empty or the case is unusable for this method (a grid of
    /// another geometry than the cases stored so far, no readings for a reading-based method).
    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError>;

    /// The place of a new case. Ties go to the place (or case) stored first.
    ///
    /// Errors when nothing is stored yet or the case is unusable for this method.
    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError>;

    /// Number of cases stored so far.
    fn stored_cases(&self) -> usize;

    /// For nearest-neighbour methods whose score of a stored case depends on that pair alone:
    /// the score of `case` against every stored case, in storage order, so that
    /// [`recognize`](Self::recognize) is the first highest of them (a `NaN` score means the pair
    /// cannot be compared and never wins). A harness can then compute a dataset's pair scores
    /// once and replay any storage order, as `ScoreMatrix` does for the grid library.
    ///
    /// `None` for methods whose answer depends on the whole library: ELDEN-style means (a
    /// place's model averages its cases) and Scan Context with a ring-key prefilter (the
    /// candidates depend on the other cases). The default is `None`.
    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        let _ = case;
        None
    }
}

/// The score of a case against one stored case ([`PlaceRecognizer::pair_scores`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairScore {
    /// The method's score of the pair; higher is better, `NaN` when they cannot be compared.
    pub score: f64,
    /// Where the robot stands if the stored case is the match, when the method says.
    pub estimated_position: Option<Point2>,
}

/// Refuses an empty (or all-blank) place name.
pub(crate) fn check_place(place: &str) -> Result<(), LearnerError> {
    if place.trim().is_empty() {
        Err(crate::error::invalid(
            "place",
            format!("{place:?}"),
            "a non-empty place name",
        ))
    } else {
        Ok(())
    }
}

/// The index of the highest score, ties to the lowest index (`NaN` never wins); `None` when no
/// score is a number.
pub(crate) fn best_index(scores: impl IntoIterator<Item = f64>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (index, score) in scores.into_iter().enumerate() {
        if !score.is_nan() && best.is_none_or(|(_, b)| score > b) {
            best = Some((index, score));
        }
    }
    best.map(|(index, _)| index)
}

/// The guess of a method that scores every stored case: the best-scoring case (by
/// [`best_index`]) and its place, score and position estimate. `place_of` names case `i`'s
/// place.
pub(crate) fn best_pair_guess<'a>(
    scores: &[PairScore],
    place_of: impl Fn(usize) -> &'a str,
) -> Result<PlaceGuess, LearnerError> {
    let index = best_index(scores.iter().map(|s| s.score)).ok_or(LearnerError::EmptyLibrary)?;
    Ok(PlaceGuess {
        place: place_of(index).to_owned(),
        score: scores[index].score,
        case_index: Some(index),
        estimated_position: scores[index].estimated_position,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::GridGeometry;

    #[test]
    fn best_index_prefers_the_first_of_equals_and_skips_nan() {
        assert_eq!(best_index([1.0, 3.0, 3.0, 2.0]), Some(1));
        assert_eq!(best_index([f64::NAN, -1.0]), Some(1));
        assert_eq!(best_index([f64::NAN]), None);
        assert_eq!(best_index(std::iter::empty()), None);
    }

    #[test]
    fn cases_refuse_bad_readings_and_blank_places() {
        let grid = EvidenceGrid::new(GridGeometry::default(), Point2::new(1.0, 2.0)).unwrap();
        let good = SonarReading {
            origin: Point2::new(1.0, 2.0),
            bearing_rad: 0.0,
            range_m: 2.0,
            halfcone_rad: 0.2,
            max_range_m: 6.0,
        };
        let case = SensedCase::new(grid.clone(), vec![good]).unwrap();
        assert_eq!(case.position(), Point2::new(1.0, 2.0));
        let bad = SonarReading {
            range_m: f64::NAN,
            ..good
        };
        let err = SensedCase::new(grid, vec![good, bad]).unwrap_err();
        assert!(err.to_string().contains("range"), "{err}");
        assert!(check_place(" ").is_err());
        assert!(check_place("office").is_ok());
    }
}
