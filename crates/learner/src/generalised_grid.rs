//! The generalised grid of a place (docs/DECISIONS.md §14): its stored encounters registered
//! into one frame and averaged, the paper's "evidence grid that averages over all encounters
//! with a given place", and the attention it gives a case.
//!
//! The frame is the place's first stored case. Every other case is placed in it by its
//! registration against that case (the learner's registration, case as the short-term grid,
//! first case as the stored one): shift `(dr, dc)` puts the case's cell `(r, c)` on frame cell
//! `(r + dr, c + dc)`; cells shifted out of the frame are dropped. A frame cell of the
//! generalised grid is the **mean log-odds over the cases that hold evidence there** (log-odds
//! ≠ 0), and 0 (the prior) where none does: a cell seen by one encounter keeps that encounter's
//! evidence, a cell on which encounters disagree (furniture moved) falls toward 0, so the
//! generalised grid has fewer near-certain cells where the place changes. The sum is taken in
//! `f64` in the order the cases are added and divided once, so the generalised grid of identical
//! encounters is the encounter bit for bit. [`GeneralisedGrid`] adds cases one at a time,
//! [`generalised_grid`] all at once.

use crate::error::LearnerError;
use crate::registration::check_same_geometry;
use crate::ternary::{classify_with_threshold, log_odds_threshold, validate_tau};
use placelearn_grid::EvidenceGrid;

/// One stored case of a place placed in the place's frame: its grid's cell `(r, c)` lies on
/// frame cell `(r + shift_rows, c + shift_cols)` (0, 0 for the frame case itself).
#[derive(Debug, Clone, Copy)]
pub struct FramedCase<'a> {
    /// The case's grid.
    pub grid: &'a EvidenceGrid,
    /// Row shift into the frame, cells.
    pub shift_rows: i32,
    /// Column shift into the frame, cells.
    pub shift_cols: i32,
}

impl<'a> FramedCase<'a> {
    /// A case placed in the frame by `shift` (`(rows, cols)`).
    pub fn new(grid: &'a EvidenceGrid, (shift_rows, shift_cols): (i32, i32)) -> Self {
        Self {
            grid,
            shift_rows,
            shift_cols,
        }
    }

    /// Each run of the case's cells that lands inside a frame of the same geometry, row by
    /// row: `(first cell in the case, first cell in the frame, length)`.
    fn runs(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        let (rows, cols) = (self.grid.rows() as i64, self.grid.cols() as i64);
        let (dr, dc) = (i64::from(self.shift_rows), i64::from(self.shift_cols));
        let (c0, c1) = ((-dc).max(0), (cols - dc).min(cols));
        (0..rows)
            .filter(move |r| (0..rows).contains(&(r + dr)) && c0 < c1)
            .map(move |r| {
                (
                    (r * cols + c0) as usize,
                    ((r + dr) * cols + c0 + dc) as usize,
                    (c1 - c0) as usize,
                )
            })
    }
}

/// A place's generalised grid built one case at a time (see the module docs): the running sum
/// of evidence and count of cases holding evidence at each frame cell.
#[derive(Debug, Clone)]
pub struct GeneralisedGrid {
    frame: EvidenceGrid,
    sum: Vec<f64>,
    count: Vec<u32>,
}

impl GeneralisedGrid {
    /// An empty generalised grid in the frame of `frame` (its geometry, centre and clamp); add
    /// the frame case itself with shift (0, 0).
    pub fn new(frame: &EvidenceGrid) -> Self {
        let cells = frame.geometry().cells();
        Self {
            frame: frame.clone(),
            sum: vec![0.0; cells],
            count: vec![0; cells],
        }
    }

    /// Adds one case. Errors when its geometry is not the frame's.
    pub fn add(&mut self, case: &FramedCase<'_>) -> Result<(), LearnerError> {
        check_same_geometry(case.grid.geometry(), self.frame.geometry())?;
        let log_odds = case.grid.log_odds();
        for (from, to, len) in case.runs() {
            let cells = log_odds[from..from + len].iter();
            let targets = self.sum[to..to + len]
                .iter_mut()
                .zip(&mut self.count[to..to + len]);
            for (&l, (sum, count)) in cells.zip(targets) {
                if l != 0.0 {
                    *sum += f64::from(l);
                    *count += 1;
                }
            }
        }
        Ok(())
    }

    /// The generalised grid of the cases added so far.
    pub fn grid(&self) -> Result<EvidenceGrid, LearnerError> {
        let mean = self
            .sum
            .iter()
            .zip(&self.count)
            .map(|(&s, &n)| {
                if n == 0 {
                    0.0
                } else {
                    (s / f64::from(n)) as f32
                }
            })
            .collect();
        Ok(EvidenceGrid::from_log_odds(
            *self.frame.geometry(),
            self.frame.centre(),
            self.frame.clamp_log_odds(),
            mean,
        )?)
    }
}

/// The generalised grid of the cases of one place, `cases[0]` its frame (see the module
/// docs): the geometry, centre and clamp of `cases[0]`'s grid. Errors when there is no case
/// or the geometries differ.
pub fn generalised_grid(cases: &[FramedCase<'_>]) -> Result<EvidenceGrid, LearnerError> {
    let frame = cases
        .first()
        .ok_or_else(|| LearnerError::InvalidParameter {
            key: "cases",
            value: "0".into(),
            allowed: "at least one case to generalise",
        })?;
    let mut general = GeneralisedGrid::new(frame.grid);
    for case in cases {
        general.add(case)?;
    }
    general.grid()
}

/// The case as the attention mode matches it: each cell whose frame cell lies in the
/// generalised grid keeps its evidence where the generalised grid is confident there (ternary
/// class ≠ 0 at threshold `tau`, weight 1) and is set to the prior where it is not (weight 0);
/// cells shifted out of the frame keep their evidence (the generalised grid says nothing there).
/// Matching the result is the cell match weighted by the generalised grid's ternary certainty:
/// exactly, for the ternary match and the base-2 Moravec/Blackwell match, where a cell at the
/// prior scores 0.
pub fn attended_case(
    case: &FramedCase<'_>,
    generalised: &EvidenceGrid,
    tau: f32,
) -> Result<EvidenceGrid, LearnerError> {
    validate_tau(tau)?;
    check_same_geometry(case.grid.geometry(), generalised.geometry())?;
    let threshold = log_odds_threshold(tau);
    let general = generalised.log_odds();
    let mut cells = case.grid.log_odds().to_vec();
    for (from, to, len) in case.runs() {
        for (cell, &g) in cells[from..from + len]
            .iter_mut()
            .zip(&general[to..to + len])
        {
            if classify_with_threshold(g, threshold) == 0 {
                *cell = 0.0;
            }
        }
    }
    Ok(EvidenceGrid::from_log_odds(
        *case.grid.geometry(),
        case.grid.centre(),
        case.grid.clamp_log_odds(),
        cells,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::{GridGeometry, Point2};

    const G: GridGeometry = GridGeometry {
        rows: 6,
        cols: 5,
        cell_m: 0.5,
    };

    fn grid(cells: Vec<f32>) -> EvidenceGrid {
        EvidenceGrid::from_log_odds(G, Point2::new(1.0, 2.0), 4.0, cells).unwrap()
    }

    fn pattern(seed: u32) -> Vec<f32> {
        (0..30u32)
            .map(|i| match (i * 7 + seed) % 5 {
                0 => 0.0,
                1 => 3.7,
                2 => -2.9,
                3 => 0.31,
                _ => -4.0,
            })
            .collect()
    }

    #[test]
    fn identical_encounters_generalise_to_the_encounter() {
        let case = grid(pattern(1));
        for n in 1..=7 {
            let framed = vec![FramedCase::new(&case, (0, 0)); n];
            assert_eq!(generalised_grid(&framed).unwrap(), case, "{n} copies");
        }
    }

    #[test]
    fn cells_average_over_the_cases_that_saw_them() {
        let mut a = vec![0.0; 30];
        let mut b = vec![0.0; 30];
        a[7] = 4.0; // seen occupied by a, free by b: the encounters disagree
        b[7] = -4.0;
        a[8] = 3.0; // seen by a only
        b[13] = 2.0; // b's cell (2, 3) lands on frame (1, 3) = 8 under shift (-1, 0)
        let (a, b) = (grid(a), grid(b));
        let g =
            generalised_grid(&[FramedCase::new(&a, (0, 0)), FramedCase::new(&b, (0, 0))]).unwrap();
        assert_eq!(g.log_odds()[7], 0.0);
        assert_eq!(g.log_odds()[8], 3.0);
        assert_eq!(g.log_odds()[13], 2.0);
        assert_eq!(g.centre(), a.centre());
        let shifted =
            generalised_grid(&[FramedCase::new(&a, (0, 0)), FramedCase::new(&b, (-1, 0))]).unwrap();
        assert_eq!(shifted.log_odds()[8], 2.5);
        assert_eq!(shifted.log_odds()[13], 0.0);
        assert_eq!(
            shifted.log_odds()[2],
            -4.0,
            "b's row 0 shifted out; b[7] lands on 2"
        );
    }

    /// Against a cell-by-cell reference, for shifts in every direction (some past the grid),
    /// and built one case at a time as the batch builds it.
    #[test]
    fn shifted_cases_match_a_cell_by_cell_reference() {
        let cases: Vec<EvidenceGrid> = (0..4).map(|k| grid(pattern(k + 3))).collect();
        let shifts = [(0, 0), (-2, 3), (4, -1), (1, 7)];
        let framed: Vec<FramedCase<'_>> = cases
            .iter()
            .zip(shifts)
            .map(|(g, s)| FramedCase::new(g, s))
            .collect();
        let (mut sum, mut count) = (vec![0.0f64; 30], vec![0u32; 30]);
        for f in &framed {
            for r in 0..6i32 {
                for c in 0..5i32 {
                    let (fr, fc) = (r + f.shift_rows, c + f.shift_cols);
                    let l = f.grid.log_odds()[(r * 5 + c) as usize];
                    if (0..6).contains(&fr) && (0..5).contains(&fc) && l != 0.0 {
                        sum[(fr * 5 + fc) as usize] += f64::from(l);
                        count[(fr * 5 + fc) as usize] += 1;
                    }
                }
            }
        }
        let expected: Vec<f32> = sum
            .iter()
            .zip(&count)
            .map(|(&s, &n)| {
                if n == 0 {
                    0.0
                } else {
                    (s / f64::from(n)) as f32
                }
            })
            .collect();
        let batch = generalised_grid(&framed).unwrap();
        assert_eq!(batch.log_odds(), &expected[..]);
        let mut one_by_one = GeneralisedGrid::new(&cases[0]);
        for f in &framed {
            one_by_one.add(f).unwrap();
        }
        assert_eq!(one_by_one.grid().unwrap(), batch);
    }

    #[test]
    fn no_case_or_another_geometry_is_an_error() {
        assert!(generalised_grid(&[]).is_err());
        let a = grid(pattern(0));
        let other = EvidenceGrid::new(
            GridGeometry {
                rows: 5,
                cols: 5,
                cell_m: 0.5,
            },
            Point2::new(0.0, 0.0),
        )
        .unwrap();
        assert!(
            generalised_grid(&[FramedCase::new(&a, (0, 0)), FramedCase::new(&other, (0, 0))])
                .is_err()
        );
    }

    #[test]
    fn attention_keeps_what_the_generalised_grid_is_sure_of() {
        let case = grid(pattern(2));
        // Against its own generalised grid (one case) nothing it is confident of is dropped,
        // and what it is unsure of is unsure either way.
        let own = generalised_grid(&[FramedCase::new(&case, (0, 0))]).unwrap();
        let kept = attended_case(&FramedCase::new(&case, (0, 0)), &own, 2.0 / 3.0).unwrap();
        let t = log_odds_threshold(2.0 / 3.0);
        for (a, b) in kept.log_odds().iter().zip(case.log_odds()) {
            assert_eq!(
                classify_with_threshold(*a, t),
                classify_with_threshold(*b, t)
            );
        }
        // Where the generalised grid is unsure the case's evidence is dropped; cells shifted
        // out of the frame keep theirs.
        let mut general = vec![4.0f32; 30];
        general[3] = 0.5;
        general[4] = -0.2;
        let general = grid(general);
        let framed = FramedCase::new(&case, (0, 1));
        let attended = attended_case(&framed, &general, 2.0 / 3.0).unwrap();
        for (i, (&a, &b)) in attended.log_odds().iter().zip(case.log_odds()).enumerate() {
            let (r, c) = (i / 5, i % 5);
            let lands_unsure = c + 1 < 5 && (r * 5 + c + 1 == 3 || r * 5 + c + 1 == 4);
            assert_eq!(a, if lands_unsure { 0.0 } else { b }, "cell {i}");
        }
        assert!(attended_case(&framed, &general, 1.5).is_err());
    }
}
