//! Recognition that prunes across cases: the nearest stored case (highest registered score, ties
//! to the lowest case index) found without registering every case in full.
//!
//! Cases are visited in order of a cheap upper bound on their score (for the ternary match, the
//! agreements the class counts allow: `min(occupied) + min(empty)`; none for
//! Moravec/Blackwell), and each is searched only for shifts that beat the best case so far
//! (`shift_tree::best_shift_above`): a case that cannot beat it is dropped as soon as its sets of
//! shifts are, most often at the top level of the shift tree, after the row and column count
//! bounds alone. The visit stops at the first case whose bound is below the best score. A case is
//! passed over only when it cannot beat the best so far, or could only tie it with a higher index
//! (ties go to the lowest index), so the answer is exactly the exhaustive loop's
//! ([`nearest_case_exhaustive`], held equal by a property test).

use crate::error::LearnerError;
use crate::fast_moravec_blackwell;
use crate::fast_ternary::TernaryGrid;
use crate::metric::{Metric, PreparedGrid};
use crate::registration::{Registration, RegistrationWindow, overlap_cells};
use crate::shift_tree::{Floor, SetBound, best_shift_above};
use crate::ternary_search;
use placelearn_grid::GridGeometry;

/// The nearest case by the exhaustive loop: `metric.register(short, case)` for every case, the
/// highest score winning, ties to the lowest index; `None` for no cases. The reference for
/// [`nearest_case`].
pub fn nearest_case_exhaustive(
    metric: Metric,
    window: RegistrationWindow,
    short: &PreparedGrid,
    cases: &[PreparedGrid],
) -> Result<Option<(usize, Registration)>, LearnerError> {
    let mut best: Option<(usize, Registration)> = None;
    for (index, stored) in cases.iter().enumerate() {
        let reg = metric.register(short, stored, window)?;
        if best.is_none_or(|(_, b)| reg.score > b.score) {
            best = Some((index, reg));
        }
    }
    Ok(best)
}

/// The nearest case, exactly as [`nearest_case_exhaustive`], visiting cases in order of an upper
/// bound on their score and stopping when no remaining case can beat the best found.
///
/// Errors as [`Metric::register`] (an invalid metric, grids prepared for another metric,
/// different geometries).
pub fn nearest_case(
    metric: Metric,
    window: RegistrationWindow,
    short: &PreparedGrid,
    cases: &[PreparedGrid],
) -> Result<Option<(usize, Registration)>, LearnerError> {
    metric.validate()?;
    for stored in std::iter::once(short).chain(cases) {
        if !metric.prepared_for(stored) {
            return Err(metric.mismatch(short, stored));
        }
    }
    match short {
        PreparedGrid::Ternary(a) => search(
            cases,
            |stored| match stored {
                PreparedGrid::Ternary(b) => count_bound(a, b),
                _ => f64::INFINITY,
            },
            |stored| match stored {
                PreparedGrid::Ternary(b) => ternary_search::search_bounds(a, b, window),
                other => Err(metric.mismatch(short, other)),
            },
            |s| s.window(),
            a.geometry(),
        ),
        PreparedGrid::MoravecBlackwell(a) => search(
            cases,
            |_| f64::INFINITY,
            |stored| match stored {
                PreparedGrid::MoravecBlackwell(b) => {
                    fast_moravec_blackwell::PairBound::checked(a, b, window)
                }
                other => Err(metric.mismatch(short, other)),
            },
            |s| s.window(),
            a.geometry(),
        ),
    }
}

/// An upper bound on the ternary score at any shift: the score is at most the number of cells
/// that agree, and at most `min(occupied)` of them agree occupied, `min(empty)` agree empty.
pub(crate) fn count_bound(a: &TernaryGrid, b: &TernaryGrid) -> f64 {
    let (occ_a, occ_b) = (a.occupied_cells(), b.occupied_cells());
    let (emp_a, emp_b) = (a.known_cells() - occ_a, b.known_cells() - occ_b);
    (occ_a.min(occ_b) + emp_a.min(emp_b)) as f64
}

/// The pruned search over cases, given each case's score bound, how to build a case's bounds
/// over sets of shifts, and how to read their window.
fn search<'c, S: SetBound>(
    cases: &'c [PreparedGrid],
    score_bound: impl Fn(&'c PreparedGrid) -> f64,
    bounds: impl Fn(&'c PreparedGrid) -> Result<S, LearnerError>,
    window_of: impl Fn(&S) -> ((i32, i32), (i32, i32)),
    geometry: &GridGeometry,
) -> Result<Option<(usize, Registration)>, LearnerError> {
    let mut order: Vec<(f64, usize)> = cases
        .iter()
        .enumerate()
        .map(|(index, stored)| (score_bound(stored), index))
        .collect();
    // Best bound first, then the lowest index.
    order.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut best: Option<(usize, Registration)> = None;
    for (bound, index) in order {
        let floor = match best {
            None => Floor {
                score: f64::NEG_INFINITY,
                strict: false,
            },
            Some((best_index, b)) => {
                if bound < b.score {
                    // No case from here on can reach the best score.
                    break;
                }
                // A later case must score more; an earlier one wins a tie.
                let strict = index > best_index;
                if strict && bound == b.score {
                    continue;
                }
                Floor {
                    score: b.score,
                    strict,
                }
            }
        };
        let s = bounds(&cases[index])?;
        let (rows, cols) = window_of(&s);
        if let Some((score, d_row, d_col)) = best_shift_above(&s, rows, cols, floor) {
            best = Some((
                index,
                Registration {
                    score,
                    shift_rows: d_row,
                    shift_cols: d_col,
                    overlap_cells: overlap_cells(geometry, d_row, d_col),
                },
            ));
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::{EvidenceGrid, Point2};

    /// Every 1 × 3 grid of ternary classes.
    fn all_grids() -> Vec<EvidenceGrid> {
        let geometry = GridGeometry {
            rows: 1,
            cols: 3,
            cell_m: 0.1,
        };
        (0..27)
            .map(|i: i32| {
                let v = (0..3)
                    .map(|k| [0.0, 3.0, -3.0][(i / 3i32.pow(k) % 3) as usize])
                    .collect();
                EvidenceGrid::from_log_odds(geometry, Point2::new(0.0, 0.0), 4.0, v).unwrap()
            })
            .collect()
    }

    /// The case that is visited later because its bound is lower, yet ties the best score with
    /// a lower index, must win: found among all 1 × 3 grids and checked.
    #[test]
    fn a_later_visited_case_that_ties_with_a_lower_index_wins() {
        let metric = Metric::default();
        let window = RegistrationWindow::new(0, 2);
        let grids: Vec<_> = all_grids().iter().map(|g| metric.prepare(g)).collect();
        let bound_and_score = |q: &PreparedGrid, c: &PreparedGrid| {
            let (PreparedGrid::Ternary(a), PreparedGrid::Ternary(b)) = (q, c) else {
                unreachable!()
            };
            (
                count_bound(a, b),
                metric.register(q, c, window).unwrap().score,
            )
        };
        let mut checked = 0;
        for q in &grids {
            for x in &grids {
                let (bound_x, score_x) = bound_and_score(q, x);
                for b in &grids {
                    let (bound_b, score_b) = bound_and_score(q, b);
                    if bound_x > score_x && score_b == score_x && bound_b == score_b {
                        // Case 0 (b) is visited after case 1 (x) and must win the tie.
                        let cases = [b.clone(), x.clone()];
                        let found = nearest_case(metric, window, q, &cases).unwrap().unwrap();
                        assert_eq!(found.0, 0);
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 0, "no such configuration among 1 × 3 grids");
    }
}
