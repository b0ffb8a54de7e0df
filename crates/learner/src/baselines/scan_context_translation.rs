//! Scan Context with a search over its polar centre (`scan-context-translation`, issue 28
//! part 6), as Scan Context++ does (Kim, Choi & Kim 2021, "Scan Context++: Structural Place
//! Recognition Robust to Rotation and Lateral Variations in Urban Environments", IEEE T-RO):
//! the query's descriptor is recomputed around centres moved on a small grid of cell offsets,
//! and the distance to a stored case is the smallest over those centres and the rotations.
//!
//! The descriptor, its bins and its distance are [`scan_context`](crate::baselines::ScanContext)'s
//! own ([`PolarLayout::describe_around`] moves the centre; cells beyond the grid are unknown and
//! add nothing); only the query moves, the stored descriptors are centred on their robots.
//! Centres are searched as *shifts* in the registration convention: shift `(d_row, d_col)`
//! describes the query around its cell `(−d_row, −d_col)` from its centre, so that a match at
//! shift `d` puts the robot at the stored case's position plus `d` in metres
//! ([`GridGeometry::shift_to_metres`](placelearn_grid::GridGeometry::shift_to_metres)), the
//! position rule of the evidence-grid library. The shifts are every multiple of
//! `offset_step_cells` with `|d_row|, |d_col| ≤ max_offset_cells` (Scan Context++ augments by
//! lateral offsets of a few metres of lidar; here the offsets are cells of 0.15 m). Ties go to
//! the smaller shift by the registration tie-break, then the smaller rotation. Every stored
//! case is compared (no ring-key prefilter), so the method has pair scores; the score is the
//! similarity `1 − distance`.

use crate::baselines::recognizer::{
    PairScore, PlaceGuess, PlaceRecognizer, SensedCase, best_pair_guess, check_place,
};
use crate::baselines::scan_context::{PolarLayout, ScanContext, ScanContextParams};
use crate::error::{LearnerError, invalid};
use crate::registration::tie_key;
use placelearn_grid::{EvidenceGrid, Point2};
use serde::{Deserialize, Serialize};

/// Default largest centre offset, cells (8 cells = 1.2 m at 0.15 m: the metre within which
/// issue 28 finds the evidence-grid library recognises positions).
pub const DEFAULT_MAX_OFFSET_CELLS: usize = 8;

/// Default spacing of the centre offsets, cells (a ring of the default descriptor is 1.6 cells
/// wide, so a 2-cell step keeps every centre within a ring of a searched one).
pub const DEFAULT_OFFSET_STEP_CELLS: usize = 2;

/// Parameters of Scan Context with a centre search. In files: `rings`, `sectors`,
/// `max_radius_m` and `max_turn_sectors` as for `scan-context` (no `candidates`: every case is
/// compared), `max_offset_cells` (0 to 64) and `offset_step_cells` (1 to 64, at most
/// `max_offset_cells` unless that is 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScanContextTranslationParams {
    /// Rings between the centre and `max_radius_m`.
    pub rings: usize,
    /// Sectors over 360°, a multiple of 4.
    pub sectors: usize,
    /// Outer radius, metres; `None` = the largest disc inside the grid.
    pub max_radius_m: Option<f64>,
    /// Largest rotation searched either way, sectors; `None` = every rotation.
    pub max_turn_sectors: Option<usize>,
    /// Largest centre offset searched along each axis, cells.
    pub max_offset_cells: usize,
    /// Spacing of the centre offsets, cells.
    pub offset_step_cells: usize,
}

impl Default for ScanContextTranslationParams {
    fn default() -> Self {
        let base = ScanContextParams::default();
        Self {
            rings: base.rings,
            sectors: base.sectors,
            max_radius_m: None,
            max_turn_sectors: None,
            max_offset_cells: DEFAULT_MAX_OFFSET_CELLS,
            offset_step_cells: DEFAULT_OFFSET_STEP_CELLS,
        }
    }
}

impl ScanContextTranslationParams {
    /// The descriptor's own parameters (every case compared, no prefilter).
    pub fn scan_context(&self) -> ScanContextParams {
        ScanContextParams {
            rings: self.rings,
            sectors: self.sectors,
            max_radius_m: self.max_radius_m,
            candidates: None,
            max_turn_sectors: self.max_turn_sectors,
        }
    }

    /// Checks every parameter against its allowed range (named by its field name).
    pub fn validate(&self) -> Result<(), LearnerError> {
        self.scan_context().validate()?;
        if self.max_offset_cells > 64 {
            return Err(invalid(
                "max_offset_cells",
                self.max_offset_cells,
                "0 to 64",
            ));
        }
        let step_limit = self.max_offset_cells.max(1);
        if !(1..=step_limit).contains(&self.offset_step_cells) {
            return Err(invalid(
                "offset_step_cells",
                self.offset_step_cells,
                "1 to max_offset_cells (1 when max_offset_cells is 0)",
            ));
        }
        Ok(())
    }

    /// The centre shifts searched, `(d_row, d_col)` row-major.
    pub fn shifts(&self) -> Vec<(i32, i32)> {
        let (m, step) = (self.max_offset_cells as i32, self.offset_step_cells as i32);
        let steps: Vec<i32> = (-(m / step)..=m / step).map(|k| k * step).collect();
        steps
            .iter()
            .flat_map(|&r| steps.iter().map(move |&c| (r, c)))
            .collect()
    }
}

/// The best centre and rotation of a query against one stored descriptor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentredMatch {
    /// The distance, in [0, 1].
    pub distance: f64,
    /// The centre shift, registration convention (rows, columns).
    pub shift: (i32, i32),
    /// The query's counter-clockwise turn relative to the stored case, sectors.
    pub turn_sectors: usize,
}

/// A query described around every searched centre.
#[derive(Debug, Clone, PartialEq)]
pub struct CentredQuery {
    descriptors: Vec<((i32, i32), ScanContext)>,
}

impl CentredQuery {
    /// The smallest distance to `stored` over the centres and the rotations within
    /// `max_turn_sectors`; ties to the smaller shift (registration tie-break), then the smaller
    /// rotation.
    pub fn best_against(
        &self,
        stored: &ScanContext,
        max_turn_sectors: usize,
    ) -> Result<CentredMatch, LearnerError> {
        let mut best: Option<CentredMatch> = None;
        for (shift, query) in &self.descriptors {
            let (distance, turn_sectors) = query.distance_within(stored, max_turn_sectors)?;
            let better = best.is_none_or(|b| {
                distance < b.distance
                    || (distance == b.distance
                        && tie_key(shift.0, shift.1) < tie_key(b.shift.0, b.shift.1))
            });
            if better {
                best = Some(CentredMatch {
                    distance,
                    shift: *shift,
                    turn_sectors,
                });
            }
        }
        best.ok_or_else(|| invalid("max_offset_cells", "none", "at least one centre"))
    }
}

/// A library of Scan Context descriptors matched with a search over the query's centre.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanContextTranslationLibrary {
    params: ScanContextTranslationParams,
    layout: Option<PolarLayout>,
    cases: Vec<(String, Point2, ScanContext)>,
}

impl ScanContextTranslationLibrary {
    /// An empty library. Errors when the parameters are out of range.
    pub fn new(params: ScanContextTranslationParams) -> Result<Self, LearnerError> {
        params.validate()?;
        Ok(Self {
            params,
            layout: None,
            cases: Vec::new(),
        })
    }

    fn layout(&self) -> Result<&PolarLayout, LearnerError> {
        self.layout.as_ref().ok_or(LearnerError::EmptyLibrary)
    }

    /// The query described around every searched centre.
    ///
    /// Errors when nothing is stored yet or the grid's geometry differs.
    pub fn describe_query(&self, grid: &EvidenceGrid) -> Result<CentredQuery, LearnerError> {
        let layout = self.layout()?;
        let descriptors = self
            .params
            .shifts()
            .into_iter()
            .map(|(dr, dc)| Ok(((dr, dc), layout.describe_around(grid, -dr, -dc)?)))
            .collect::<Result<_, LearnerError>>()?;
        Ok(CentredQuery { descriptors })
    }

    fn max_turn(&self) -> usize {
        self.params
            .max_turn_sectors
            .unwrap_or(self.params.sectors / 2)
    }

    /// The best centre and rotation against every stored case, in storage order.
    pub fn matches(&self, grid: &EvidenceGrid) -> Result<Vec<CentredMatch>, LearnerError> {
        let query = self.describe_query(grid)?;
        self.cases
            .iter()
            .map(|(_, _, stored)| query.best_against(stored, self.max_turn()))
            .collect()
    }

    fn pair_scores_of(&self, case: &SensedCase) -> Result<Vec<PairScore>, LearnerError> {
        let geometry = *self.layout()?.geometry();
        Ok(self
            .matches(case.grid())?
            .iter()
            .zip(&self.cases)
            .map(|(m, (_, position, _))| {
                let (dx, dy) = geometry.shift_to_metres(m.shift.0, m.shift.1);
                PairScore {
                    score: 1.0 - m.distance,
                    estimated_position: Some(Point2::new(position.x + dx, position.y + dy)),
                }
            })
            .collect())
    }
}

impl PlaceRecognizer for ScanContextTranslationLibrary {
    fn label(&self) -> String {
        let p = &self.params;
        let radius = p.max_radius_m.map_or("grid".into(), |r| r.to_string());
        let turn = p.max_turn_sectors.map_or("all".into(), |t| t.to_string());
        format!(
            "scan-context-translation(rings={},sectors={},max_radius_m={radius},\
             max_turn_sectors={turn},max_offset_cells={},offset_step_cells={})",
            p.rings, p.sectors, p.max_offset_cells, p.offset_step_cells
        )
    }

    fn store(&mut self, place: &str, case: &SensedCase) -> Result<(), LearnerError> {
        check_place(place)?;
        if self.layout.is_none() {
            self.layout = Some(PolarLayout::new(
                &self.params.scan_context(),
                *case.grid().geometry(),
            )?);
        }
        let descriptor = self.layout()?.describe(case.grid())?;
        self.cases
            .push((place.to_owned(), case.position(), descriptor));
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
    use placelearn_grid::GridGeometry;

    fn case(x: f64, f: impl Fn(i64, i64) -> f32) -> SensedCase {
        let geometry = GridGeometry {
            rows: 40,
            cols: 40,
            cell_m: 0.25,
        };
        let values = (0..1600).map(|i| f(i / 40, i % 40)).collect();
        let grid =
            EvidenceGrid::from_log_odds(geometry, Point2::new(x, 0.0), 10.0, values).unwrap();
        SensedCase::new(grid, Vec::new()).unwrap()
    }

    /// A room of walls, off-centre, with a pillar: seen from `(dr, dc)` cells away, short cell
    /// `(r, c)` is room cell `(r + dr, c + dc)`.
    fn room(dr: i64, dc: i64) -> impl Fn(i64, i64) -> f32 {
        move |r, c| {
            let (r, c) = (r + dr, c + dc);
            let wall = ((r == 8 || r == 30) && (6..=34).contains(&c))
                || ((c == 6 || c == 34) && (8..=30).contains(&r))
                || ((12..=14).contains(&r) && (24..=26).contains(&c));
            if wall { 3.0 } else { 0.0 }
        }
    }

    #[test]
    fn the_centre_search_finds_an_offset_centre() {
        let params = ScanContextTranslationParams {
            max_offset_cells: 6,
            offset_step_cells: 2,
            max_turn_sectors: Some(0),
            ..Default::default()
        };
        let mut library = ScanContextTranslationLibrary::new(params).unwrap();
        library.store("room", &case(10.0, room(0, 0))).unwrap();
        // The query robot stands 4 rows up and 2 columns right... of the stored one's view:
        // short cell (r, c) is stored cell (r + 4, c − 2), registration shift (4, −2).
        let query = case(0.0, room(4, -2));
        let m = library.matches(query.grid()).unwrap()[0];
        assert_eq!(m.shift, (4, -2));
        assert_eq!(m.distance, 0.0);
        // Position: stored (10, 0) + (−2 · 0.25 east, −4 · 0.25 north).
        let guess = library.recognize(&query).unwrap();
        assert_eq!(guess.estimated_position, Some(Point2::new(9.5, -1.0)));
        assert_eq!(guess.score, 1.0);
        // Plain Scan Context (no centre search) does not match exactly.
        let plain = ScanContextTranslationParams {
            max_offset_cells: 0,
            offset_step_cells: 1,
            ..params
        };
        let mut plain = ScanContextTranslationLibrary::new(plain).unwrap();
        plain.store("room", &case(10.0, room(0, 0))).unwrap();
        let m0 = plain.matches(query.grid()).unwrap()[0];
        assert_eq!(m0.shift, (0, 0));
        assert!(m0.distance > 0.0, "{m0:?}");
    }

    #[test]
    fn the_right_place_wins_over_a_centred_look_alike() {
        let params = ScanContextTranslationParams {
            max_turn_sectors: Some(2),
            ..Default::default()
        };
        let mut library = ScanContextTranslationLibrary::new(params).unwrap();
        library.store("room", &case(0.0, room(0, 0))).unwrap();
        // Another place: the same walls without the pillar.
        let bare = |r: i64, c: i64| {
            if (12..=14).contains(&r) && (24..=26).contains(&c) {
                0.0
            } else {
                room(0, 0)(r, c)
            }
        };
        library.store("bare", &case(50.0, bare)).unwrap();
        let guess = library.recognize(&case(0.0, room(-6, 4))).unwrap();
        assert_eq!(guess.place, "room");
        assert_eq!(guess.case_index, Some(0));
    }

    #[test]
    fn parameters_are_checked_and_shifts_listed() {
        let ok = ScanContextTranslationParams::default();
        ok.validate().unwrap();
        assert_eq!(ok.shifts().len(), 81);
        assert_eq!(ok.shifts()[0], (-8, -8));
        let none = ScanContextTranslationParams {
            max_offset_cells: 0,
            offset_step_cells: 1,
            ..ok
        };
        assert_eq!(none.shifts(), vec![(0, 0)]);
        let bad = [
            (
                ScanContextTranslationParams {
                    max_offset_cells: 65,
                    ..ok
                },
                "max_offset_cells",
            ),
            (
                ScanContextTranslationParams {
                    offset_step_cells: 0,
                    ..ok
                },
                "offset_step_cells",
            ),
            (
                ScanContextTranslationParams {
                    offset_step_cells: 9,
                    ..ok
                },
                "offset_step_cells",
            ),
            (
                ScanContextTranslationParams { sectors: 30, ..ok },
                "sectors",
            ),
        ];
        for (params, key) in bad {
            let err = params.validate().unwrap_err().to_string();
            assert!(err.contains(key), "{err}");
            assert!(ScanContextTranslationLibrary::new(params).is_err());
        }
    }
}
