//! A match score comparable across grids: the ternary score of a registration divided by the
//! number of cells of the overlap where at least one of the two grids is confident.
//!
//! The ternary score `M = Σ s·l` counts +1 for every overlapping cell where both grids are
//! confident the same way and −1 where they are confident opposite ways; its size grows with
//! the overlap and with how much of each grid is known, so a raw score says nothing about
//! whether two grids show the same place. Dividing by the confident cells of the overlap (of
//! either grid) gives a value in [−1, 1]: 1 when both grids know exactly the same cells of the
//! overlap and agree on all of them; lower when they disagree, or when one grid knows cells the
//! other does not (a wall one sees where the other saw nothing). An overlap without any
//! confident cell scores 0.

use crate::fast_ternary::TernaryGrid;
use crate::registration::{Registration, overlap};

/// Number of cells of the overlap at the registration's shift where `short` or `stored` (or
/// both) is confident.
pub fn confident_overlap_cells(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    registration: &Registration,
) -> usize {
    let g = short.geometry();
    let (dr, dc) = (registration.shift_rows, registration.shift_cols);
    if dr.unsigned_abs() as usize >= g.rows || dc.unsigned_abs() as usize >= g.cols {
        return 0;
    }
    let (r0, r1) = overlap(dr, g.rows);
    let (c0, c1) = overlap(dc, g.cols);
    let mut n = 0;
    for r in r0..r1 {
        let rs = (r as i64 + i64::from(dr)) as usize;
        for c in c0..c1 {
            let cs = (c as i64 + i64::from(dc)) as usize;
            if short.class_at(r, c) != 0 || stored.class_at(rs, cs) != 0 {
                n += 1;
            }
        }
    }
    n
}

/// The normalised score of a ternary registration of `short` against `stored`, in [−1, 1]:
/// its score over [`confident_overlap_cells`] (0 when there are none).
pub fn normalised_score(
    short: &TernaryGrid,
    stored: &TernaryGrid,
    registration: &Registration,
) -> f64 {
    match confident_overlap_cells(short, stored, registration) {
        0 => 0.0,
        n => registration.score / n as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RegistrationWindow, register_ternary};
    use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};

    fn grid(cells: &[(usize, usize, f32)]) -> TernaryGrid {
        let g = GridGeometry {
            rows: 8,
            cols: 8,
            cell_m: 0.5,
        };
        let mut v = vec![0.0f32; 64];
        for &(r, c, l) in cells {
            v[r * 8 + c] = l;
        }
        let e = EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, v).unwrap();
        TernaryGrid::new(&e, 2.0 / 3.0).unwrap()
    }

    #[test]
    fn identical_grids_score_one_and_opposite_grids_minus_one() {
        let cells = [(1, 1, 3.0), (1, 2, 3.0), (4, 4, -3.0), (5, 4, -3.0)];
        let a = grid(&cells);
        let r = register_ternary(&a, &a, RegistrationWindow::new(0, 0)).unwrap();
        assert_eq!(normalised_score(&a, &a, &r), 1.0);
        let flipped: Vec<_> = cells.iter().map(|&(r, c, l)| (r, c, -l)).collect();
        let b = grid(&flipped);
        let r = register_ternary(&a, &b, RegistrationWindow::new(0, 0)).unwrap();
        assert_eq!(normalised_score(&a, &b, &r), -1.0);
    }

    #[test]
    fn cells_only_one_grid_knows_lower_the_score() {
        let a = grid(&[(1, 1, 3.0), (1, 2, 3.0)]);
        let b = grid(&[(1, 1, 3.0), (1, 2, 3.0), (6, 6, 3.0), (6, 5, -3.0)]);
        let r = register_ternary(&a, &b, RegistrationWindow::new(0, 0)).unwrap();
        assert_eq!(r.score, 2.0);
        assert_eq!(confident_overlap_cells(&a, &b, &r), 4);
        assert_eq!(normalised_score(&a, &b, &r), 0.5);
        let empty = grid(&[]);
        let r = register_ternary(&empty, &empty, RegistrationWindow::new(0, 0)).unwrap();
        assert_eq!(normalised_score(&empty, &empty, &r), 0.0);
    }
}
