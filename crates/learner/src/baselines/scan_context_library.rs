//! The Scan Context-style recogniser: every case's [`ScanContext`] is stored; a new case takes
//! the place of the stored case at the smallest rotation-invariant distance, searched among the
//! `candidates` cases nearest to it by ring key (Kim & Kim's two-stage search; their k-d tree
//! is a linear scan here, which returns the same k nearest).
//!
//! Candidates are the `k` smallest squared ring-key distances, ties to the lower case index;
//! the winner is the candidate with the highest similarity `1 − distance` (in [0, 1]), ties to
//! the lower case index, so with `k` at least the library size the answer is the exhaustive
//! nearest neighbour. The score is the winner's similarity; the position
//! estimate is the retrieved case's position (the descriptor registers rotation, not
//! translation).

use crate::baselines::recognizer::{
    PairScore, PlaceGuess, PlaceRecognizer, SensedCase, check_place,
};
use crate::baselines::scan_context::{PolarLayout, ScanContext, ScanContextParams};
use crate::error::LearnerError;
use placelearn_grid::{EvidenceGrid, Point2};

/// The best stored case for a query, with the rotation that aligns them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanContextMatch {
    /// Index of the stored case, in storage order.
    pub case_index: usize,
    /// The rotation-invariant distance, in [0, 1].
    pub distance: f64,
    /// The query's counter-clockwise turn relative to the stored case, in sectors.
    pub shift_sectors: usize,
}

/// A library of Scan Context descriptors with a ring-key prefilter.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanContextLibrary {
    params: ScanContextParams,
    /// Built from the first stored case's geometry.
    layout: Option<PolarLayout>,
    cases: Vec<(String, Point2, ScanContext)>,
}

impl ScanContextLibrary {
    /// An empty library. Errors when the parameters are out of range.
    pub fn new(params: ScanContextParams) -> Result<Self, LearnerError> {
        params.validate()?;
        Ok(Self {
            params,
            layout: None,
            cases: Vec::new(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> ScanContextParams {
        self.params
    }

    /// The descriptors stored, in storage order.
    pub fn descriptors(&self) -> impl Iterator<Item = &ScanContext> {
        self.cases.iter().map(|(_, _, sc)| sc)
    }

    /// The descriptor of a grid with this library's layout (built for the first grid stored).
    ///
    /// Errors when nothing is stored yet or the grid's geometry differs from the stored cases'.
    pub fn describe(&self, grid: &EvidenceGrid) -> Result<ScanContext, LearnerError> {
        self.layout
            .as_ref()
            .ok_or(LearnerError::EmptyLibrary)?
            .describe(grid)
    }

    /// Stores a labelled grid at `position`.
    pub fn add(
        &mut self,
        place: &str,
        position: Point2,
        grid: &EvidenceGrid,
    ) -> Result<(), LearnerError> {
        check_place(place)?;
        if self.layout.is_none() {
            self.layout = Some(PolarLayout::new(&self.params, *grid.geometry())?);
        }
        let descriptor = self.describe(grid)?;
        self.cases.push((place.to_owned(), position, descriptor));
        Ok(())
    }

    /// The `k` stored cases nearest to `query` by ring key (all when `candidates` is `None`),
    /// ordered by key distance, ties to the lower index.
    pub fn candidates(&self, query: &ScanContext) -> Vec<usize> {
        let mut keyed: Vec<(f64, usize)> = self
            .descriptors()
            .map(|stored| query.ring_key_distance_sq(stored))
            .enumerate()
            .map(|(i, d)| (d, i))
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let k = self.params.candidates.unwrap_or(keyed.len());
        keyed.into_iter().take(k).map(|(_, i)| i).collect()
    }

    /// The best stored case for a query descriptor: ring-key candidates, then the full
    /// distance.
    ///
    /// Errors when the library is empty or the descriptor's size differs.
    pub fn best_match(&self, query: &ScanContext) -> Result<ScanContextMatch, LearnerError> {
        let max_turn = self
            .params
            .max_turn_sectors
            .unwrap_or(self.params.sectors / 2);
        let mut best: Option<ScanContextMatch> = None;
        for case_index in self.candidates(query) {
            let (distance, shift_sectors) =
                query.distance_within(&self.cases[case_index].2, max_turn)?;
            let better = best.is_none_or(|b| {
                let (similarity, best_similarity) = (1.0 - distance, 1.0 - b.distance);
                similarity > best_similarity
                    || (similarity == best_similarity && case_index < b.case_index)
            });
            if better {
                best = Some(ScanContextMatch {
                    case_index,
                    distance,
                    shift_sectors,
                });
            }
        }
        best.ok_or(LearnerError::EmptyLibrary)
    }
}

impl PlaceRecognizer for ScanContextLibrary {
    fn label(&self) -> String {
        let radius = self
            .params
            .max_radius_m
            .map_or("grid".to_string(), |r| r.to_string());
        let candidates = self
            .params
            .candidates
            .map_or("all".to_string(), |k| k.to_string());
        let turn = self
            .params
            .max_turn_sectors
            .map_or("all".to_string(), |t| t.to_string());
        format!(
            "scan-context(rings={},sectors={},max_radius_m={radius},candidates={candidates},\
             max_turn_sectors={turn})",
            self.params.rings, self.params.sectors
        )
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        self.add(place, case.position(), case.grid())
    }

    fn recognize(&self, case: &SensedCase) -> Result<PlaceGuess, LearnerError> {
        let found = self.best_match(&self.describe(case.grid())?)?;
        let (place, position, _) = &self.cases[found.case_index];
        Ok(PlaceGuess {
            place: place.clone(),
            score: 1.0 - found.distance,
            case_index: Some(found.case_index),
            estimated_position: Some(*position),
        })
    }

    fn stored_cases(&self) -> usize {
        self.cases.len()
    }

    /// The similarity `1 − distance` against every case, when there is no prefilter
    /// (`candidates` absent); `None` with a prefilter.
    fn pair_scores(&self, case: &SensedCase) -> Option<Result<Vec<PairScore>, LearnerError>> {
        self.params.candidates.is_none().then(|| {
            let query = self.describe(case.grid())?;
            let max_turn = self
                .params
                .max_turn_sectors
                .unwrap_or(self.params.sectors / 2);
            self.cases
                .iter()
                .map(|(_, position, stored)| {
                    Ok(PairScore {
                        score: 1.0 - query.distance_within(stored, max_turn)?.0,
                        estimated_position: Some(*position),
                    })
                })
                .collect()
        })
    }
}
