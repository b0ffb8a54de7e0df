//! Free space as a raster, and the length of the shortest collision-free path between two
//! positions: how far the robot drives between two stops of a tour.
//!
//! A raster cell is free when the robot's disc centred on the cell's centre touches nothing
//! (free space inflated by the robot radius). Paths move to the 8 neighbours of a cell and
//! by knight's moves (steps of 1, √2 and √5 cell sides; a step needs the cells it cuts past
//! free too) and are found by Dijkstra's algorithm. The length is that of the raster path
//! from the start's cell to the goal's cell, plus the straight distances from the start to its
//! cell's centre and from the goal's cell centre to the goal, so it is never below the straight
//! distance by more than a cell.

use crate::environment::Environment;
use crate::error::SimError;
use placelearn_grid::Point2;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Largest number of raster cells (a 10 000 × 10 000 raster).
pub const MAX_FREE_SPACE_CELLS: usize = 100_000_000;

/// The free space of an environment for a robot of a given radius, on a square raster.
#[derive(Debug, Clone)]
pub struct FreeSpace {
    origin: Point2,
    cell_m: f64,
    cols: usize,
    rows: usize,
    free: Vec<bool>,
}

impl FreeSpace {
    /// Rasterises the free space of `env` for a robot of radius `radius_m` with cells of
    /// `cell_m` metres over the environment's bounds.
    pub fn new(env: &Environment, radius_m: f64, cell_m: f64) -> Result<Self, SimError> {
        if !(cell_m.is_finite() && cell_m > 0.0) {
            return Err(crate::error::invalid("cell_m", cell_m, "0 < cell_m"));
        }
        let (lo, hi) = env.bounds();
        let cols = ((hi.x - lo.x) / cell_m).ceil().max(1.0) as usize;
        let rows = ((hi.y - lo.y) / cell_m).ceil().max(1.0) as usize;
        if cols.saturating_mul(rows) > MAX_FREE_SPACE_CELLS {
            return Err(crate::error::invalid(
                "cell_m",
                cell_m,
                "large enough for at most 10^8 raster cells over the environment",
            ));
        }
        let mut free = vec![false; cols * rows];
        for row in 0..rows {
            for col in 0..cols {
                let centre = Point2::new(
                    lo.x + (col as f64 + 0.5) * cell_m,
                    lo.y + (row as f64 + 0.5) * cell_m,
                );
                free[row * cols + col] = env.disc_is_free(centre, radius_m);
            }
        }
        Ok(Self {
            origin: lo,
            cell_m,
            cols,
            rows,
            free,
        })
    }

    /// The raster's cell side, metres.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Number of free cells.
    pub fn free_cells(&self) -> usize {
        self.free.iter().filter(|&&f| f).count()
    }

    fn centre(&self, index: usize) -> Point2 {
        let (row, col) = (index / self.cols, index % self.cols);
        Point2::new(
            self.origin.x + (col as f64 + 0.5) * self.cell_m,
            self.origin.y + (row as f64 + 0.5) * self.cell_m,
        )
    }

    /// The free cell nearest to `p` (by the distance of its centre) within two cells of the cell
    /// holding `p`; a collision-free position always has one unless the raster is much coarser
    /// than the robot.
    pub(crate) fn free_cell_near(&self, p: Point2) -> Option<usize> {
        let col = ((p.x - self.origin.x) / self.cell_m).floor() as i64;
        let row = ((p.y - self.origin.y) / self.cell_m).floor() as i64;
        let mut best: Option<(f64, usize)> = None;
        for dr in -2..=2 {
            for dc in -2..=2 {
                let (r, c) = (row + dr, col + dc);
                if r < 0 || c < 0 || r >= self.rows as i64 || c >= self.cols as i64 {
                    continue;
                }
                let index = r as usize * self.cols + c as usize;
                if !self.free[index] {
                    continue;
                }
                let d = self.centre(index).distance(p);
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, index));
                }
            }
        }
        best.map(|(_, i)| i)
    }

    /// The length of the shortest collision-free path from `from` to `to`, metres, or `None`
    /// when no raster path joins them (or either has no free cell nearby).
    pub fn path_length(&self, from: Point2, to: Point2) -> Option<f64> {
        let start = self.free_cell_near(from)?;
        let goal = self.free_cell_near(to)?;
        let ends = from.distance(self.centre(start)) + to.distance(self.centre(goal));
        let steps = self.raster_steps(start, goal)?;
        Some(ends + steps * self.cell_m)
    }

    /// Dijkstra over the 16-neighbour raster (the 8 neighbours and the 8 knight's moves):
    /// path length from `start` to `goal` in cell sides.
    fn raster_steps(&self, start: usize, goal: usize) -> Option<f64> {
        // Costs in units of 1/1000 cell side, integers so that the heap order is exact.
        let mut dist = vec![u64::MAX; self.free.len()];
        let mut heap = BinaryHeap::new();
        dist[start] = 0;
        heap.push(Reverse((0u64, start)));
        while let Some(Reverse((d, i))) = heap.pop() {
            if i == goal {
                return Some(d as f64 / 1000.0);
            }
            if d > dist[i] {
                continue;
            }
            for (j, cost) in self.moves_from(i) {
                let nd = d + cost;
                if nd < dist[j] {
                    dist[j] = nd;
                    heap.push(Reverse((nd, j)));
                }
            }
        }
        None
    }

    /// The cells one move reaches from cell `i`, with the move's cost in 1/1000 cell sides:
    /// the one rule of which raster steps the robot can take, used by paths and by
    /// [`FreeSpace::components`]. Symmetric: `j` is reached from `i` exactly when `i` is
    /// reached from `j` (a move and its reverse need the same cells free).
    pub(crate) fn moves_from(&self, i: usize) -> impl Iterator<Item = (usize, u64)> + '_ {
        let (row, col) = ((i / self.cols) as i64, (i % self.cols) as i64);
        let cell = move |(pr, pc): (i64, i64)| -> Option<usize> {
            let (r, c) = (row + pr, col + pc);
            (r >= 0 && c >= 0 && r < self.rows as i64 && c < self.cols as i64)
                .then(|| r as usize * self.cols + c as usize)
        };
        MOVES.iter().filter_map(move |&(dr, dc, cost, passes)| {
            let j = cell((dr, dc))?;
            let clear = self.free[j]
                && passes
                    .iter()
                    .flatten()
                    .all(|&p| cell(p).is_some_and(|k| self.free[k]));
            clear.then_some((j, cost))
        })
    }

    /// The raster's size, `(cols, rows)`; cell `row * cols + col` has its centre at
    /// `origin + ((col + ½) · cell_m, (row + ½) · cell_m)`.
    pub(crate) fn size(&self) -> (usize, usize) {
        (self.cols, self.rows)
    }

    /// True when cell `index` is free.
    pub(crate) fn is_free(&self, index: usize) -> bool {
        self.free[index]
    }

    /// The centre of cell `index`.
    pub(crate) fn cell_centre(&self, index: usize) -> Point2 {
        self.centre(index)
    }

    /// The columns and rows `(c0, r0, c1, r1)`, inclusive, of the cells that overlap the box
    /// from `lo` to `hi`; `None` when it misses the raster.
    pub(crate) fn cells_within(
        &self,
        lo: Point2,
        hi: Point2,
    ) -> Option<(usize, usize, usize, usize)> {
        let index = |v: f64, o: f64| ((v - o) / self.cell_m).floor();
        let (c0, c1) = (index(lo.x, self.origin.x), index(hi.x, self.origin.x));
        let (r0, r1) = (index(lo.y, self.origin.y), index(hi.y, self.origin.y));
        let (cols, rows) = (self.cols as f64, self.rows as f64);
        if c1 < 0.0 || r1 < 0.0 || c0 >= cols || r0 >= rows {
            return None;
        }
        let clamp = |v: f64, n: f64| v.clamp(0.0, n - 1.0) as usize;
        Some((
            clamp(c0, cols),
            clamp(r0, rows),
            clamp(c1, cols),
            clamp(r1, rows),
        ))
    }
}

/// A raster move: row and column step, cost in 1/1000 cell sides, and the cells (relative to
/// the start) it passes between or through, which must be free too.
type Move = (i64, i64, u64, [Option<(i64, i64)>; 2]);

/// The 16 moves: straight (1), diagonal (√2, past both orthogonal cells) and knight's moves
/// (√5, through the two cells the segment crosses). The length of a raster path is within
/// about 3% of the straight line's in the open (8 neighbours alone: 8%).
const MOVES: [Move; 16] = {
    const S: u64 = 1000;
    const D: u64 = 1414;
    const K: u64 = 2236;
    [
        (0, 1, S, [None, None]),
        (0, -1, S, [None, None]),
        (1, 0, S, [None, None]),
        (-1, 0, S, [None, None]),
        (1, 1, D, [Some((0, 1)), Some((1, 0))]),
        (1, -1, D, [Some((0, -1)), Some((1, 0))]),
        (-1, 1, D, [Some((0, 1)), Some((-1, 0))]),
        (-1, -1, D, [Some((0, -1)), Some((-1, 0))]),
        (1, 2, K, [Some((0, 1)), Some((1, 1))]),
        (-1, 2, K, [Some((0, 1)), Some((-1, 1))]),
        (1, -2, K, [Some((0, -1)), Some((1, -1))]),
        (-1, -2, K, [Some((0, -1)), Some((-1, -1))]),
        (2, 1, K, [Some((1, 0)), Some((1, 1))]),
        (2, -1, K, [Some((1, 0)), Some((1, -1))]),
        (-2, 1, K, [Some((-1, 0)), Some((-1, 1))]),
        (-2, -1, K, [Some((-1, 0)), Some((-1, -1))]),
    ]
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{EnvironmentSpec, WallSpec};

    /// An 8 × 4 m box split by a wall at x = 4, with a 1 m door at y 1.5–2.5 when `door`.
    fn two_rooms(door: bool) -> Environment {
        let wall = |points: Vec<[f64; 2]>, closed| WallSpec { points, closed };
        let mut walls = vec![wall(
            vec![[0.0, 0.0], [8.0, 0.0], [8.0, 4.0], [0.0, 4.0]],
            true,
        )];
        if door {
            walls.push(wall(vec![[4.0, 0.0], [4.0, 1.5]], false));
            walls.push(wall(vec![[4.0, 2.5], [4.0, 4.0]], false));
        } else {
            walls.push(wall(vec![[4.0, 0.0], [4.0, 4.0]], false));
        }
        EnvironmentSpec {
            name: "two-rooms".into(),
            description: String::new(),
            walls,
            obstacles: vec![],
            places: vec![],
        }
        .build()
        .unwrap()
    }

    #[test]
    fn paths_go_through_the_door() {
        let fs = FreeSpace::new(&two_rooms(true), 0.229, 0.1).unwrap();
        // Same room, nothing in the way: about the straight distance.
        let same = fs
            .path_length(Point2::new(1.0, 1.0), Point2::new(3.0, 1.0))
            .unwrap();
        assert!((same - 2.0).abs() < 0.15, "{same}");
        // From (3, 0.8) to (5, 0.8) the wall below the door forces a detour up to y ≥ 1.5 + r.
        let through = fs
            .path_length(Point2::new(3.0, 0.8), Point2::new(5.0, 0.8))
            .unwrap();
        let rise: f64 = 1.5 + 0.229 - 0.8;
        let detour = 2.0 * (1.0 + rise * rise).sqrt();
        assert!(through > detour - 0.05, "{through} vs {detour}");
        // Longer by the raster: the ends to cell centres (≤ 0.14 m here) and corners
        // rounded by whole cells.
        assert!(through < 1.03 * detour + 0.5, "{through} vs {detour}");
    }

    #[test]
    fn a_closed_door_leaves_no_path() {
        let env = two_rooms(false);
        let fs = FreeSpace::new(&env, 0.229, 0.1).unwrap();
        assert_eq!(
            fs.path_length(Point2::new(2.0, 2.0), Point2::new(6.0, 2.0)),
            None
        );
        assert!(
            fs.path_length(Point2::new(2.0, 2.0), Point2::new(1.0, 3.0))
                .is_some()
        );
        assert!(FreeSpace::new(&env, 0.229, 0.0).is_err());
    }
}
