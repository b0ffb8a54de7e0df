//! The checks `placelearn places` runs on the rooms it found before writing them: can the robot
//! reach each room from the others (on the free space tours plan their paths on,
//! [`tour_free_space`] and [`Reach`]), and does its shape look like sensor spray or like
//! a corridor merged with open areas ([`RoomShape`]). The rows of the room table it prints.
//!
//! The flags, with their thresholds (stated in docs/cli.md):
//!
//! - **unreachable**: less than half the room's free space joins the main free space
//!   ([`PlaceReach::reachable`]).
//! - **thin wedge: sensor spray?**: compactness `4π · area / perimeter²` below
//!   [`WEDGE_MAX_COMPACTNESS`] *and* the robot's disc fits at less than [`WEDGE_MAX_FREE_SHARE`]
//!   of the room's area. A laser fanning out through a window or glass leaves rays of free
//!   pixels narrower than the robot, with unknown between them; a large room with a ragged
//!   border of furniture is not compact either, but the robot fits in most of it.
//! - **corridor and open areas in one?**: area at least [`SWALLOW_MIN_AREA_M2`] and bordering at
//!   least [`SWALLOW_MIN_NEIGHBOURS`] other rooms: a hub that many rooms open onto and too large
//!   for one office or one corridor.

use crate::error::Result;
use crate::settings::tour::TourSettings;
use crate::simulate::tour::tour_free_space;
use placelearn_grid::Point2;
use placelearn_sim::{
    Environment, OccupancyMap, PlaceReach, Reach, RobotSpec, RoomSegmentation, RoomShape,
    room_shapes,
};
use std::fmt::Write;

/// What `places` does with rooms the robot cannot reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Unreachable {
    /// Leave them out of the environment file (the other rooms keep their names).
    #[default]
    Drop,
    /// Write them, each with a comment saying it cannot be reached.
    Keep,
}

/// How `places` checks its rooms: the robot and the tour raster of the tours that will run on
/// them, and what to do with rooms they cannot reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoomChecks {
    /// The robot (its radius inflates the walls).
    pub robot: RobotSpec,
    /// The tour settings (`raster_cell_m`: the raster of free space).
    pub tour: TourSettings,
    /// Drop or keep rooms the robot cannot reach.
    pub unreachable: Unreachable,
}

impl Default for RoomChecks {
    fn default() -> Self {
        Self {
            robot: RobotSpec::nomad_200(),
            tour: TourSettings::default(),
            unreachable: Unreachable::Drop,
        }
    }
}

/// One room as `places` reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct RoomRow {
    /// The place's name (`room-k`).
    pub name: String,
    /// The centroid of its outline, metres.
    pub centroid: Point2,
    /// Its shape measures (area among them).
    pub shape: RoomShape,
    /// How much of its free space the robot reaches from the main part.
    pub reach: PlaceReach,
}

/// Compactness below which a room may be a thin wedge.
pub const WEDGE_MAX_COMPACTNESS: f64 = 0.1;

/// Share of its area free for the robot's disc below which a room may be a thin wedge.
pub const WEDGE_MAX_FREE_SHARE: f64 = 0.5;

/// Area from which a room bordering [`SWALLOW_MIN_NEIGHBOURS`] rooms or more is flagged as a
/// corridor and open areas in one, square metres.
pub const SWALLOW_MIN_AREA_M2: f64 = 120.0;

/// Bordering rooms from which a room of [`SWALLOW_MIN_AREA_M2`] or more is flagged.
pub const SWALLOW_MIN_NEIGHBOURS: usize = 6;

/// Flag of a room the robot cannot reach.
pub const UNREACHABLE_FLAG: &str = "unreachable";
/// Flag of a thin wedge.
pub const WEDGE_FLAG: &str = "thin wedge: sensor spray?";
/// Flag of a room that swallows a corridor and open areas.
pub const SWALLOW_FLAG: &str = "corridor and open areas in one?";

impl RoomRow {
    /// True when the robot can reach the room.
    pub fn reachable(&self) -> bool {
        self.reach.reachable()
    }

    /// Share of the room's area where the robot's disc fits (its free cells' area over its
    /// pixels' area).
    pub fn free_share(&self) -> f64 {
        if self.shape.area_m2 > 0.0 {
            self.reach.free_m2() / self.shape.area_m2
        } else {
            0.0
        }
    }

    /// True when the room looks like sensor spray (see the module docs).
    pub fn is_thin_wedge(&self) -> bool {
        self.shape.compactness() < WEDGE_MAX_COMPACTNESS && self.free_share() < WEDGE_MAX_FREE_SHARE
    }

    /// True when the room looks like a corridor and open areas merged (see the module docs).
    pub fn swallows_corridor(&self) -> bool {
        self.shape.area_m2 >= SWALLOW_MIN_AREA_M2
            && self.shape.neighbours.len() >= SWALLOW_MIN_NEIGHBOURS
    }

    /// The room's flags, in a fixed order (empty for a plausible room).
    pub fn flags(&self) -> Vec<&'static str> {
        [
            (!self.reachable(), UNREACHABLE_FLAG),
            (self.is_thin_wedge(), WEDGE_FLAG),
            (self.swallows_corridor(), SWALLOW_FLAG),
        ]
        .into_iter()
        .filter_map(|(on, flag)| on.then_some(flag))
        .collect()
    }

    /// The room in the one-message list of unreachable rooms: `room-16 (5.2 m², 0.4 of 3.1 m²
    /// free space joins the rest)`.
    pub fn unreachable_note(&self) -> String {
        format!(
            "{} ({:.1} m², {:.1} of {:.1} m² of its free space joins the rest)",
            self.name,
            self.shape.area_m2,
            self.reach.main_m2(),
            self.reach.free_m2()
        )
    }
}

/// The rows of the rooms of `segmentation`, built as `env`'s places (one per room, in order),
/// under `checks`.
pub fn check_rooms(
    map: &OccupancyMap,
    segmentation: &RoomSegmentation,
    env: &Environment,
    checks: &RoomChecks,
) -> Result<Vec<RoomRow>> {
    let free = tour_free_space(env, &checks.robot, &checks.tour)?;
    let all: Vec<usize> = (0..env.places().len()).collect();
    let reach = Reach::of(env, &free, &all).places;
    let shapes = room_shapes(map, segmentation);
    Ok(env
        .places()
        .iter()
        .zip(shapes)
        .zip(reach)
        .map(|((place, shape), reach)| RoomRow {
            name: place.name.clone(),
            centroid: place.region.centroid(),
            shape,
            reach,
        })
        .collect())
}

/// The room table: one line per room, columns name, area m², centroid x and y m, compactness,
/// share of the area free for the robot's disc, rooms bordered, and flags.
pub fn room_table(rows: &[RoomRow]) -> String {
    let width = rows.iter().map(|r| r.name.len()).max().unwrap_or(4).max(4);
    let mut out = format!(
        "{:<width$}  {:>8}  {:>8}  {:>8}  {:>7}  {:>5}  {:>7}  flags\n",
        "room", "area_m2", "x_m", "y_m", "compact", "free", "borders"
    );
    for r in rows {
        let line = format!(
            "{:<width$}  {:>8.1}  {:>8.2}  {:>8.2}  {:>7.3}  {:>5.2}  {:>7}  {}",
            r.name,
            r.shape.area_m2,
            r.centroid.x,
            r.centroid.y,
            r.shape.compactness(),
            r.free_share(),
            r.shape.neighbours.len(),
            r.flags().join("; ")
        );
        let _ = writeln!(out, "{}", line.trim_end());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    /// A room of `area_m2` with perimeter `perimeter_m`, `borders` neighbours, `free_cells` free
    /// 0.1 m cells of which `main_cells` in the main part.
    fn row(area_m2: f64, perimeter_m: f64, borders: u32, free: usize, main: usize) -> RoomRow {
        RoomRow {
            name: "room-1".into(),
            centroid: Point2::new(1.0, 2.0),
            shape: RoomShape {
                label: 1,
                area_m2,
                perimeter_m,
                neighbours: (2..2 + borders).collect::<BTreeSet<u32>>(),
            },
            reach: PlaceReach {
                free_cells: free,
                main_cells: main,
                cell_m: 0.1,
            },
        }
    }

    #[test]
    fn each_flag_needs_its_own_measures() {
        // A 3 × 3 m office, the robot fits in 60% of it: no flag.
        assert!(row(9.0, 12.0, 1, 540, 540).flags().is_empty());
        // Half its free space in the main part is enough; less is unreachable.
        assert!(row(9.0, 12.0, 1, 540, 270).flags().is_empty());
        assert_eq!(row(9.0, 12.0, 1, 540, 269).flags(), [UNREACHABLE_FLAG]);
        // Ragged (compactness 4π·9/40² = 0.07) and the robot fits in 40%: a wedge.
        assert_eq!(row(9.0, 40.0, 1, 360, 360).flags(), [WEDGE_FLAG]);
        // Ragged but the robot fits in most of it (a cluttered lab): not a wedge.
        assert!(row(9.0, 40.0, 1, 540, 540).flags().is_empty());
        // Large and bordering six rooms; five are not enough, nor is a smaller area.
        let hub = row(200.0, 400.0, 6, 14_000, 14_000);
        assert_eq!(hub.flags(), [SWALLOW_FLAG]);
        assert!(row(200.0, 400.0, 5, 14_000, 14_000).flags().is_empty());
        assert!(row(100.0, 400.0, 6, 7_000, 7_000).flags().is_empty());
        let table = room_table(&[hub]);
        assert_eq!(table.lines().count(), 2, "{table}");
        assert!(
            table.lines().nth(1).unwrap().ends_with(SWALLOW_FLAG),
            "{table}"
        );
    }
}
