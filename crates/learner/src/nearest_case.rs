//! The recognition rule, in one place: nearest neighbour over registered scores, and the
//! position estimate of the winning case.
//!
//! Both the [`PlaceLibrary`](crate::PlaceLibrary) and the harness's learning-curve protocol
//! recognise through [`NearestCase`], so the figures and the command-line tool apply the same
//! rule.

use crate::registration::Registration;
use placelearn_grid::{GridGeometry, Point2};

/// Nearest-neighbour selection over cases offered one at a time, in storage order.
///
/// The case with the highest registered score wins; among equal scores the case offered first
/// (stored first) is kept. Offering cases incrementally gives the answer after every stored case,
/// which is what a learning curve records. Registered scores are finite (sums of finite cell
/// matches).
///
/// ```
/// use placelearn_learner::{NearestCase, Registration};
/// let reg = |score| Registration { score, shift_rows: 0, shift_cols: 0, overlap_cells: 1 };
/// let mut nearest = NearestCase::default();
/// nearest.offer(7, reg(3.0));
/// nearest.offer(2, reg(5.0));
/// nearest.offer(9, reg(5.0)); // a tie: the case offered first stays
/// assert_eq!(nearest.best().map(|(case, r)| (case, r.score)), Some((2, 5.0)));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NearestCase {
    best: Option<(usize, Registration)>,
}

impl NearestCase {
    /// Offers case `case` (any identifier: a library index, a dataset index) with its
    /// registration against the grid being recognised.
    pub fn offer(&mut self, case: usize, registration: Registration) {
        if self
            .best
            .as_ref()
            .is_none_or(|(_, best)| registration.score > best.score)
        {
            self.best = Some((case, registration));
        }
    }

    /// The winning case so far and its registration; `None` before any offer.
    pub fn best(&self) -> Option<(usize, &Registration)> {
        self.best.as_ref().map(|(case, r)| (*case, r))
    }
}

/// The position estimate of a recognition: the stored case's position plus the registration
/// shift in metres (the short-term robot stands at the stored grid's centre plus the shift).
pub fn estimated_position(
    case_position: Point2,
    registration: &Registration,
    geometry: &GridGeometry,
) -> Point2 {
    let (dx, dy) = registration.shift_m(geometry);
    Point2::new(case_position.x + dx, case_position.y + dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reg(score: f64) -> Registration {
        Registration {
            score,
            shift_rows: 0,
            shift_cols: 0,
            overlap_cells: 1,
        }
    }

    #[test]
    fn highest_score_wins_and_ties_keep_the_first() {
        let mut n = NearestCase::default();
        assert_eq!(n.best(), None);
        n.offer(0, reg(1.0));
        n.offer(1, reg(1.0));
        assert_eq!(n.best().unwrap().0, 0);
        n.offer(2, reg(1.5));
        assert_eq!(n.best().unwrap().0, 2);
        n.offer(3, reg(-4.0));
        assert_eq!(n.best().unwrap().0, 2);
    }

    #[test]
    fn the_estimate_adds_the_shift_in_metres() {
        let g = GridGeometry {
            rows: 10,
            cols: 10,
            cell_m: 0.5,
        };
        let r = Registration {
            score: 1.0,
            shift_rows: 0,
            shift_cols: 2,
            overlap_cells: 80,
        };
        let (dx, dy) = r.shift_m(&g);
        let p = estimated_position(Point2::new(1.0, 2.0), &r, &g);
        assert_eq!(p, Point2::new(1.0 + dx, 2.0 + dy));
        assert!((dx.abs() - 1.0).abs() < 1e-12 && dy == 0.0);
    }
}
