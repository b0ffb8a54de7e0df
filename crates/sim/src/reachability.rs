//! Which places the robot can drive between: the connected parts of a [`FreeSpace`] raster
//! under its one move rule ([`FreeSpace::path_length`] finds a path exactly when both ends lie
//! in the same part), and how much of each place's free space lies in the *main* part, the one
//! holding the most free cells of the places considered.
//!
//! A place is **reachable** when at least [`MIN_REACHABLE_SHARE`] of its free cells (cells whose
//! centre lies in the place and where the robot's disc touches nothing) lie in the main part.
//! A tour then reaches it from any stop in the main part: each position it draws in the place
//! (uniform over the free positions) lands in the main part with about that chance.

use crate::environment::Environment;
use crate::free_space::FreeSpace;
use placelearn_grid::Point2;
use std::collections::VecDeque;

/// Share of a place's free cells that must lie in the main part for the place to count as
/// reachable.
pub const MIN_REACHABLE_SHARE: f64 = 0.5;

/// The connected parts of a free-space raster: each free cell's part number (1, 2, …).
#[derive(Debug, Clone)]
pub struct FreeParts {
    /// Per cell, 0 for a blocked cell, else its part (1, 2, …).
    part: Vec<u32>,
    /// Number of parts.
    count: u32,
}

impl FreeParts {
    /// The connected parts of `free`: two free cells share a part when a chain of the raster's
    /// moves joins them.
    pub fn of(free: &FreeSpace) -> Self {
        let (cols, rows) = free.size();
        let mut part = vec![0u32; cols * rows];
        let mut count = 0u32;
        let mut queue = VecDeque::new();
        for seed in 0..part.len() {
            if part[seed] != 0 || !free.is_free(seed) {
                continue;
            }
            count += 1;
            part[seed] = count;
            queue.push_back(seed);
            while let Some(i) = queue.pop_front() {
                for (j, _) in free.moves_from(i) {
                    if part[j] == 0 {
                        part[j] = count;
                        queue.push_back(j);
                    }
                }
            }
        }
        Self { part, count }
    }

    /// Number of parts.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// The part of raster cell `index` (0 when blocked).
    fn part_of_cell(&self, index: usize) -> u32 {
        self.part[index]
    }
}

/// How much of one place's free space the robot can reach from the main part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceReach {
    /// Free cells whose centre lies in the place.
    pub free_cells: usize,
    /// Those of them in the main part.
    pub main_cells: usize,
    /// Side of a raster cell, metres.
    pub cell_m: f64,
}

impl PlaceReach {
    /// Free area of the place, square metres (on the raster).
    pub fn free_m2(&self) -> f64 {
        self.free_cells as f64 * self.cell_m * self.cell_m
    }

    /// Free area in the main part, square metres.
    pub fn main_m2(&self) -> f64 {
        self.main_cells as f64 * self.cell_m * self.cell_m
    }

    /// Share of the free cells in the main part (0 for a place with no free cell).
    pub fn share(&self) -> f64 {
        if self.free_cells == 0 {
            0.0
        } else {
            self.main_cells as f64 / self.free_cells as f64
        }
    }

    /// True when the robot can reach the place from the main part (see the module docs).
    pub fn reachable(&self) -> bool {
        self.free_cells > 0 && self.share() >= MIN_REACHABLE_SHARE
    }
}

/// The free space's parts, its main part, and the reach of each place considered.
#[derive(Debug, Clone)]
pub struct Reach {
    parts: FreeParts,
    main: Option<u32>,
    /// The reach of each place considered, in the order given.
    pub places: Vec<PlaceReach>,
}

impl Reach {
    /// The reach of each of the places numbered `places` (positions in `env`'s list of places),
    /// in that order, on the free space `free` of `env`; the main part is the one holding the
    /// most free cells of these places (ties to the part found first, scanning the raster from
    /// its first cell).
    pub fn of(env: &Environment, free: &FreeSpace, places: &[usize]) -> Self {
        let parts = FreeParts::of(free);
        let (cols, _) = free.size();
        // Per place, its free cells' parts.
        let cells_by_place: Vec<Vec<u32>> = places
            .iter()
            .map(|&k| {
                let region = &env.places()[k].region;
                let (lo, hi) = region.bounds();
                let Some((c0, r0, c1, r1)) = free.cells_within(lo, hi) else {
                    return vec![];
                };
                let mut found = vec![];
                for r in r0..=r1 {
                    for c in c0..=c1 {
                        let i = r * cols + c;
                        if free.is_free(i) && region.contains(free.cell_centre(i)) {
                            found.push(parts.part_of_cell(i));
                        }
                    }
                }
                found
            })
            .collect();
        let mut per_part = vec![0usize; parts.count() as usize + 1];
        for &p in cells_by_place.iter().flatten() {
            per_part[p as usize] += 1;
        }
        let main = (1..per_part.len())
            .filter(|&p| per_part[p] > 0)
            .max_by(|&a, &b| per_part[a].cmp(&per_part[b]).then(b.cmp(&a)))
            .map(|p| p as u32);
        let places = cells_by_place
            .iter()
            .map(|cells| PlaceReach {
                free_cells: cells.len(),
                main_cells: cells.iter().filter(|&&p| Some(p) == main).count(),
                cell_m: free.cell_m(),
            })
            .collect();
        Self {
            parts,
            main,
            places,
        }
    }

    /// The main part (`None` when no place considered has a free cell).
    pub fn main(&self) -> Option<u32> {
        self.main
    }

    /// True when a path of `free` (the raster this was computed on) joins position `p` to the
    /// main part: exactly when [`FreeSpace::path_length`] finds a path from `p` to a position
    /// in the main part.
    pub fn joins_main(&self, free: &FreeSpace, p: Point2) -> bool {
        free.free_cell_near(p)
            .is_some_and(|i| Some(self.parts.part_of_cell(i)) == self.main)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{EnvironmentSpec, PlaceSpec, RectSpec, WallSpec};

    /// An 8 × 4 m box split by a wall at x = 4 with a door of `door_m` at y 1.5 …, and three
    /// places: the left room, the right room and a 1 m strip of the left room.
    fn two_rooms(door_m: f64) -> Environment {
        let wall = |points: Vec<[f64; 2]>| WallSpec {
            points,
            closed: false,
        };
        let rect = |name: &str, min: [f64; 2], max: [f64; 2]| PlaceSpec {
            name: name.into(),
            polygon: None,
            rect: Some(RectSpec { min, max }),
        };
        EnvironmentSpec {
            name: "two-rooms".into(),
            description: String::new(),
            walls: vec![
                WallSpec {
                    points: vec![[0.0, 0.0], [8.0, 0.0], [8.0, 4.0], [0.0, 4.0]],
                    closed: true,
                },
                wall(vec![[4.0, 0.0], [4.0, 1.5]]),
                wall(vec![[4.0, 1.5 + door_m], [4.0, 4.0]]),
            ],
            obstacles: vec![],
            places: vec![
                rect("left", [0.0, 0.0], [4.0, 4.0]),
                rect("right", [4.0, 0.0], [8.0, 4.0]),
                rect("left-strip", [0.0, 0.0], [1.0, 4.0]),
            ],
        }
        .build()
        .unwrap()
    }

    #[test]
    fn a_door_wider_than_the_robot_joins_the_rooms_and_a_narrow_one_does_not() {
        let radius = 0.229;
        let open = two_rooms(1.0);
        let free = FreeSpace::new(&open, radius, 0.1).unwrap();
        assert_eq!(FreeParts::of(&free).count(), 1);
        let all = Reach::of(&open, &free, &[0, 1, 2]);
        let reach = &all.places;
        assert_eq!(all.main(), Some(1));
        assert!(all.joins_main(&free, Point2::new(6.0, 2.0)));
        assert!(reach.iter().all(|r| r.reachable() && r.share() == 1.0));
        // About (4 − 2r)² m² of free space in each room.
        let room = (4.0 - 2.0 * radius) * (4.0 - 2.0 * radius);
        assert!((reach[0].free_m2() - room).abs() < 0.6, "{reach:?}");

        // A 0.3 m door lets no 0.46 m disc through: two parts; the left room, counted twice
        // (its strip is a place too), is the main part.
        let closed = two_rooms(0.3);
        let free = FreeSpace::new(&closed, radius, 0.1).unwrap();
        assert_eq!(FreeParts::of(&free).count(), 2);
        let all = Reach::of(&closed, &free, &[0, 1, 2]);
        let reach = &all.places;
        assert!(all.joins_main(&free, Point2::new(2.0, 2.0)));
        assert!(!all.joins_main(&free, Point2::new(6.0, 2.0)));
        assert!(reach[0].reachable() && reach[2].reachable(), "{reach:?}");
        assert!(
            !reach[1].reachable() && reach[1].main_cells == 0,
            "{reach:?}"
        );
        // The same rule as the paths: none from the left room into the right.
        assert_eq!(
            free.path_length(Point2::new(2.0, 2.0), Point2::new(6.0, 2.0)),
            None
        );
        // Considered alone, the right room is its own main part.
        let right = Reach::of(&closed, &free, &[1]);
        assert!(right.places[0].reachable() && right.joins_main(&free, Point2::new(6.0, 2.0)));
    }
}
