//! Generated office floors: deterministic for a seed, from 2 to 500 rooms.
//!
//! Layout: the rooms are split over `B = ⌈rooms / 20⌉` bands stacked south to north. A band is
//! a corridor (1.8–2.6 m wide) with a row of rooms on each side (at most 10 per row; the north
//! row takes the odd one), each room 3–6 m wide and its row 3.5–6 m deep, every room with one
//! door (0.9–1.1 m) onto the corridor. With more than one band, a 2.2 m spine corridor along
//! the west side joins the band corridors. Rows are stretched to the longest row's length, so
//! room widths vary within and between rows.
//!
//! Furniture, all against walls away from the door or in the room's middle: a desk on the back
//! wall (85 % of rooms), a shelf on a side wall in the back half (60 %), a table in the middle
//! (50 %; rectangular, or a regular polygon of 5–8 sides like the paper's octagonal table).
//! Every piece of furniture is marked `moveable` (a flag only: no draw depends on it, so a
//! seed's geometry is what it was before the flag existed).
//! Places: one per room (`room-1` … in band order, south row then north row, west to east), the
//! room's interior inset by 5 cm; optionally corridor places (`corridor-B-J`), each band
//! corridor cut into pieces of about 8 m. Coordinates are rounded to centimetres.
//!
//! Door and corridor widths may be drawn from other ranges ([`BuildingWidths`], opt-in; the
//! same draws in the same order, so only the widths and what they move change), and the
//! generator reports where each room is ([`BuildingLayout`]) for ground-truth label images.

use crate::environment_spec::{
    EnvironmentSpec, PlaceSpec, RectSpec, RegularSpec, ShapeSpec, WallSpec,
};
use crate::error::{SimError, invalid};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildingParams {
    /// Number of rooms (2 to 500), one place each.
    pub rooms: usize,
    /// Seed of the layout: the same seed gives the same building.
    pub seed: u64,
    /// Also make places of the corridors.
    #[serde(default)]
    pub corridor_places: bool,
}

/// The ranges that door and band-corridor widths are drawn from, metres. The default is the
/// generator's original layout (doors 0.9–1.1 m, corridors 1.8–2.6 m), so that a building of a
/// seed stays the same; other ranges are opt-in ([`generate_building_layout`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildingWidths {
    /// Door widths `[least, most)`, metres (0.6 to 2.2, least below most).
    pub door_m: [f64; 2],
    /// Band-corridor widths `[least, most)`, metres (1.0 to 4.0, least below most).
    pub corridor_m: [f64; 2],
}

impl Default for BuildingWidths {
    fn default() -> Self {
        Self {
            door_m: [0.9, 1.1],
            corridor_m: [1.8, 2.6],
        }
    }
}

impl BuildingWidths {
    fn validate(&self) -> Result<(), SimError> {
        let ok = |r: [f64; 2], lo: f64, hi: f64| {
            r.iter().all(|v| v.is_finite() && (lo..=hi).contains(v)) && r[0] < r[1]
        };
        if !ok(self.door_m, 0.6, 2.2) {
            return Err(invalid(
                "door_m",
                format!("{:?}", self.door_m),
                "[least, most] with 0.6 ≤ least < most ≤ 2.2 (metres; a room is at least 3 m wide)",
            ));
        }
        if !ok(self.corridor_m, 1.0, 4.0) {
            return Err(invalid(
                "corridor_m",
                format!("{:?}", self.corridor_m),
                "[least, most] with 1.0 ≤ least < most ≤ 4.0 (metres)",
            ));
        }
        Ok(())
    }
}

/// What the generator makes alike, one factor at a time (what makes two rooms alike to the
/// learner). The default changes nothing. Every variation makes the same random draws in the
/// same order as the default and only overrides what they give, so a seed's building differs
/// from its default only in the factor varied: the same rooms, doors and furniture elsewhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BuildingVariation {
    /// Furnish the rooms (desk, shelf, table as drawn); `false`: every room empty.
    pub furniture: bool,
    /// Every room 4.5 m wide and every row 4.75 m deep (the middles of the drawn ranges) instead
    /// of the drawn sizes. Rooms are then all one size when the two rows of each band hold the
    /// same number of rooms (an even number per band); a shorter row is still stretched.
    pub uniform_rooms: bool,
    /// Every door in the middle of its room's corridor wall instead of at a drawn offset.
    pub centred_doors: bool,
}

impl Default for BuildingVariation {
    fn default() -> Self {
        Self {
            furniture: true,
            uniform_rooms: false,
            centred_doors: false,
        }
    }
}

impl BuildingVariation {
    /// Whether nothing is varied.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// A short tag of what is varied, for identities and names: empty when nothing is.
    pub fn tag(&self) -> String {
        let mut parts = Vec::new();
        if !self.furniture {
            parts.push("empty");
        }
        if self.uniform_rooms {
            parts.push("uniform");
        }
        if self.centred_doors {
            parts.push("centred-doors");
        }
        parts.join("+")
    }
}

/// Width of every room with uniform rooms, metres.
const UNIFORM_ROOM_WIDTH_M: f64 = 4.5;
/// Depth of every row with uniform rooms, metres.
const UNIFORM_ROW_DEPTH_M: f64 = 4.75;

/// A generated building and where its rooms are: what [`generate_building_layout`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildingLayout {
    /// The building.
    pub spec: EnvironmentSpec,
    /// Each room's extent `[x0, y0, x1, y1]` between its walls' centre lines, metres, in the
    /// order of the places `room-1`, `room-2`, ….
    pub rooms: Vec<[f64; 4]>,
    /// The extents of the corridor system (band corridors, and the spine when there is one),
    /// one open space.
    pub corridors: Vec<[f64; 4]>,
}

/// Rooms per row at most.
const MAX_ROOMS_PER_ROW: usize = 10;
/// Width of the west spine corridor, metres.
const SPINE_WIDTH_M: f64 = 2.2;
/// Inset of a place from its room's walls, metres.
const PLACE_INSET_M: f64 = 0.05;
/// Target length of a corridor place, metres.
const CORRIDOR_PLACE_M: f64 = 8.0;

fn cm(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

fn rect(min: [f64; 2], max: [f64; 2]) -> RectSpec {
    RectSpec {
        min: [cm(min[0]), cm(min[1])],
        max: [cm(max[0]), cm(max[1])],
    }
}

fn wall(a: [f64; 2], b: [f64; 2]) -> WallSpec {
    WallSpec {
        points: vec![[cm(a[0]), cm(a[1])], [cm(b[0]), cm(b[1])]],
        closed: false,
    }
}

/// One row of rooms: the x boundaries of its rooms and its door intervals.
struct Row {
    bounds: Vec<f64>,
    doors: Vec<(f64, f64)>,
    depth: f64,
}

fn row(rng: &mut ChaCha8Rng, rooms: usize) -> (Vec<f64>, f64) {
    let widths = (0..rooms).map(|_| rng.random_range(3.0..6.0)).collect();
    (widths, rng.random_range(3.5..6.0))
}

/// Walls of a corridor-side wall at height `y` from `x0` to `x1`, interrupted by `doors`.
fn door_wall(y: f64, x0: f64, x1: f64, doors: &[(f64, f64)], walls: &mut Vec<WallSpec>) {
    let mut cur = x0;
    for &(a, b) in doors {
        walls.push(wall([cur, y], [a, y]));
        cur = b;
    }
    walls.push(wall([cur, y], [x1, y]));
}

/// A room's extent `[x0, x1] × [y0, y1]`, metres, and whether its door is in its south wall.
#[derive(Clone, Copy)]
struct RoomBox {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    door_south: bool,
}

/// Furniture of `room`, labelled `label`.
fn furnish(rng: &mut ChaCha8Rng, label: &str, room: &RoomBox, out: &mut Vec<ShapeSpec>) {
    let RoomBox {
        x0,
        x1,
        y0,
        y1,
        door_south,
    } = *room;
    let (w, d) = (x1 - x0, y1 - y0);
    // `back(t)` maps a distance t from the back wall to y.
    let back = |t: f64| if door_south { y1 - t } else { y0 + t };
    let span = |a: f64, b: f64| [a.min(b), a.max(b)];
    if rng.random_range(0.0..1.0) < 0.85 {
        let len = rng.random_range(1.2..(w - 1.0).min(2.0));
        let depth = rng.random_range(0.6..0.8);
        let x = x0 + rng.random_range(0.05..w - len - 0.05);
        let ys = span(back(0.05), back(0.05 + depth));
        out.push(ShapeSpec {
            name: format!("{label} desk"),
            rect: Some(rect([x, ys[0]], [x + len, ys[1]])),
            moveable: true,
            ..Default::default()
        });
    }
    if rng.random_range(0.0..1.0) < 0.6 {
        // In the back part of a side wall: from 0.9 m off the back wall (clear of a desk) to
        // 1.2 m short of the corridor wall (clear of the door).
        let len = rng.random_range(1.0..(d - 2.2).min(2.0));
        let depth = rng.random_range(0.35..0.45);
        let east = rng.random_range(0.0..1.0) < 0.5;
        let xs = if east {
            [x1 - 0.05 - depth, x1 - 0.05]
        } else {
            [x0 + 0.05, x0 + 0.05 + depth]
        };
        let t = rng.random_range(0.9..d - 1.2 - len);
        let ys = span(back(t), back(t + len));
        out.push(ShapeSpec {
            name: format!("{label} shelf"),
            rect: Some(rect([xs[0], ys[0]], [xs[1], ys[1]])),
            moveable: true,
            ..Default::default()
        });
    }
    if rng.random_range(0.0..1.0) < 0.5 {
        let centre = [x0 + w / 2.0, y0 + d / 2.0];
        if rng.random_range(0.0..1.0) < 0.5 {
            let (hw, hd) = (rng.random_range(0.4..0.7), rng.random_range(0.3..0.5));
            out.push(ShapeSpec {
                name: format!("{label} table"),
                rect: Some(rect(
                    [centre[0] - hw, centre[1] - hd],
                    [centre[0] + hw, centre[1] + hd],
                )),
                moveable: true,
                ..Default::default()
            });
        } else {
            let sides = rng.random_range(5..=8usize);
            out.push(ShapeSpec {
                name: format!("{label} {sides}-sided table"),
                regular: Some(RegularSpec {
                    centre: [cm(centre[0]), cm(centre[1])],
                    radius: cm(rng.random_range(0.4..0.6)),
                    sides,
                    rotation_deg: cm(rng.random_range(0.0..90.0)),
                }),
                moveable: true,
                ..Default::default()
            });
        }
    }
}

/// Generates the building `params` asks for (see the module docs for the layout).
pub fn generate_building(params: &BuildingParams) -> Result<EnvironmentSpec, SimError> {
    generate_building_layout(params, &BuildingWidths::default()).map(|layout| layout.spec)
}

/// Generates the building `params` asks for with door and corridor widths drawn from `widths`,
/// and says where its rooms are. With the default widths the spec is [`generate_building`]'s.
pub fn generate_building_layout(
    params: &BuildingParams,
    widths: &BuildingWidths,
) -> Result<BuildingLayout, SimError> {
    generate_varied_building(params, widths, &BuildingVariation::default())
}

/// [`generate_building_layout`] with one or more factors made alike ([`BuildingVariation`]);
/// with the default variation it is that building.
pub fn generate_varied_building(
    params: &BuildingParams,
    widths: &BuildingWidths,
    variation: &BuildingVariation,
) -> Result<BuildingLayout, SimError> {
    if !(2..=500).contains(&params.rooms) {
        return Err(invalid("rooms", params.rooms, "2 to 500"));
    }
    widths.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let bands = params.rooms.div_ceil(2 * MAX_ROOMS_PER_ROW);
    let x_start = if bands > 1 { SPINE_WIDTH_M } else { 0.0 };
    // Rooms per band, then widths and depths of each row: (south, north) per band.
    let mut rows_raw: Vec<[(Vec<f64>, f64); 2]> = Vec::new();
    let mut corridors = Vec::new();
    for b in 0..bands {
        let n = params.rooms / bands + usize::from(b < params.rooms % bands);
        let uniform = |(widths, depth): (Vec<f64>, f64)| match variation.uniform_rooms {
            true => (
                vec![UNIFORM_ROOM_WIDTH_M; widths.len()],
                UNIFORM_ROW_DEPTH_M,
            ),
            false => (widths, depth),
        };
        let south = uniform(row(&mut rng, n / 2));
        let north = uniform(row(&mut rng, n - n / 2));
        rows_raw.push([south, north]);
        corridors.push(rng.random_range(widths.corridor_m[0]..widths.corridor_m[1]));
    }
    let length = rows_raw
        .iter()
        .flat_map(|r| r.iter().map(|(w, _)| w.iter().sum::<f64>()))
        .fold(0.0f64, f64::max);
    let x_end = cm(x_start + length);
    let rows: Vec<[Row; 2]> = rows_raw
        .into_iter()
        .map(|pair| {
            pair.map(|(room_widths, depth)| {
                let scale = length / room_widths.iter().sum::<f64>();
                let mut bounds = vec![x_start];
                for w in &room_widths {
                    bounds.push(bounds.last().copied().unwrap_or(0.0) + w * scale);
                }
                let bounds: Vec<f64> = bounds.into_iter().map(cm).collect();
                let doors = bounds
                    .windows(2)
                    .map(|s| {
                        let door = rng.random_range(widths.door_m[0]..widths.door_m[1]);
                        let drawn = rng.random_range(s[0] + 0.3..s[1] - 0.3 - door);
                        let a = match variation.centred_doors {
                            true => (s[0] + s[1] - door) / 2.0,
                            false => drawn,
                        };
                        (cm(a), cm(a + door))
                    })
                    .collect();
                Row {
                    bounds,
                    doors,
                    depth: cm(depth),
                }
            })
        })
        .collect();
    let mut walls = Vec::new();
    let mut obstacles = Vec::new();
    let mut places = Vec::new();
    let mut corridor_places = Vec::new();
    let mut room_boxes = Vec::new();
    let mut corridor_boxes = Vec::new();
    let mut y0 = 0.0f64;
    let mut room = 0;
    for (b, [south, north]) in rows.iter().enumerate() {
        let cw = cm(corridors[b]);
        let ys = [
            (y0, y0 + south.depth),
            (y0 + south.depth + cw, y0 + south.depth + cw + north.depth),
        ];
        for (side, r) in [south, north].into_iter().enumerate() {
            let (ya, yb) = ys[side];
            let door_south = side == 1;
            let corridor_y = if door_south { ya } else { yb };
            door_wall(corridor_y, x_start, x_end, &r.doors, &mut walls);
            for &x in &r.bounds[1..r.bounds.len() - 1] {
                walls.push(wall([x, ya], [x, yb]));
            }
            if bands > 1 {
                walls.push(wall([x_start, ya], [x_start, yb]));
            }
            for s in r.bounds.windows(2) {
                room += 1;
                let label = format!("room-{room}");
                let extent = RoomBox {
                    x0: s[0],
                    x1: s[1],
                    y0: ya,
                    y1: yb,
                    door_south,
                };
                // Drawn even for empty rooms, so that every later draw is the default's.
                let mut furniture = Vec::new();
                furnish(&mut rng, &label, &extent, &mut furniture);
                if variation.furniture {
                    obstacles.extend(furniture);
                }
                room_boxes.push([s[0], ya, s[1], yb]);
                places.push(PlaceSpec {
                    name: label,
                    polygon: None,
                    rect: Some(rect(
                        [s[0] + PLACE_INSET_M, ya + PLACE_INSET_M],
                        [s[1] - PLACE_INSET_M, yb - PLACE_INSET_M],
                    )),
                });
            }
        }
        let (ca, cb) = (ys[0].1, ys[1].0);
        corridor_boxes.push([x_start, ca, x_end, cb]);
        let pieces = ((x_end - x_start) / CORRIDOR_PLACE_M).round().max(1.0) as usize;
        let step = (x_end - x_start) / pieces as f64;
        for j in 0..pieces {
            let xa = x_start + j as f64 * step;
            corridor_places.push(PlaceSpec {
                name: format!("corridor-{}-{}", b + 1, j + 1),
                polygon: None,
                rect: Some(rect(
                    [xa + PLACE_INSET_M, ca + PLACE_INSET_M],
                    [xa + step - PLACE_INSET_M, cb - PLACE_INSET_M],
                )),
            });
        }
        y0 = ys[1].1;
        if b + 1 < bands {
            walls.push(wall([x_start, y0], [x_end, y0]));
        }
    }
    walls.insert(
        0,
        WallSpec {
            points: vec![[0.0, 0.0], [x_end, 0.0], [x_end, cm(y0)], [0.0, cm(y0)]],
            closed: true,
        },
    );
    if params.corridor_places {
        places.extend(corridor_places);
    }
    if bands > 1 {
        corridor_boxes.push([0.0, 0.0, x_start, cm(y0)]);
    }
    let spec = EnvironmentSpec {
        name: match variation.is_default() {
            true => format!("building-{}-rooms-seed-{}", params.rooms, params.seed),
            false => format!(
                "building-{}-rooms-seed-{}-{}",
                params.rooms,
                params.seed,
                variation.tag()
            ),
        },
        description: format!(
            "Generated office floor: {} rooms in {bands} band(s) of two rows along a corridor{}, seed {}",
            params.rooms,
            if bands > 1 {
                ", joined by a west spine corridor"
            } else {
                ""
            },
            params.seed
        ),
        walls,
        obstacles,
        places,
    };
    Ok(BuildingLayout {
        spec,
        rooms: room_boxes,
        corridors: corridor_boxes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn room_count_out_of_range_is_refused() {
        for rooms in [0, 1, 501] {
            let e = generate_building(&BuildingParams {
                rooms,
                seed: 1,
                corridor_places: false,
            })
            .unwrap_err()
            .to_string();
            assert!(e.contains("rooms") && e.contains("2 to 500"), "{e}");
        }
    }

    #[test]
    fn furniture_is_moveable_and_walls_are_not_obstacles() {
        let spec = generate_building(&BuildingParams {
            rooms: 12,
            seed: 3,
            corridor_places: false,
        })
        .unwrap();
        assert!(!spec.obstacles.is_empty());
        assert!(spec.obstacles.iter().all(|o| o.moveable), "{spec:?}");
        let env = spec.build().unwrap();
        assert!(env.obstacles().iter().all(|o| o.moveable));
        // The flag is written out, so a saved building keeps it.
        let text = serde_json::to_string(&spec).unwrap();
        assert_eq!(
            text.matches("\"moveable\":true").count(),
            spec.obstacles.len()
        );
    }

    #[test]
    fn a_variation_changes_only_its_factor() {
        let params = BuildingParams {
            rooms: 16,
            seed: 5,
            corridor_places: false,
        };
        let widths = BuildingWidths::default();
        let build = |v: BuildingVariation| generate_varied_building(&params, &widths, &v).unwrap();
        let plain = build(BuildingVariation::default());
        assert_eq!(plain, generate_building_layout(&params, &widths).unwrap());
        let empty = build(BuildingVariation {
            furniture: false,
            ..Default::default()
        });
        assert!(empty.spec.obstacles.is_empty() && !plain.spec.obstacles.is_empty());
        assert_eq!(empty.spec.walls, plain.spec.walls);
        assert_eq!(empty.spec.places, plain.spec.places);
        let uniform = build(BuildingVariation {
            uniform_rooms: true,
            ..Default::default()
        });
        for r in &uniform.rooms {
            assert!(
                (r[2] - r[0] - 4.5).abs() < 0.011 && (r[3] - r[1] - 4.75).abs() < 0.011,
                "{r:?}"
            );
        }
        // The same furniture is drawn (one piece per draw), only moved with its room.
        assert_eq!(uniform.spec.obstacles.len(), plain.spec.obstacles.len());
        let centred = build(BuildingVariation {
            centred_doors: true,
            ..Default::default()
        });
        assert_eq!(centred.rooms, plain.rooms);
        assert_eq!(centred.spec.obstacles, plain.spec.obstacles);
        assert_ne!(centred.spec.walls, plain.spec.walls);
        assert!(centred.spec.name.ends_with("-centred-doors"));
    }

    #[test]
    fn one_place_per_room_and_it_builds() {
        for rooms in [2, 3, 21, 40, 41] {
            let spec = generate_building(&BuildingParams {
                rooms,
                seed: 9,
                corridor_places: true,
            })
            .unwrap();
            let env = spec.build().unwrap();
            let named_rooms = env
                .places()
                .iter()
                .filter(|p| p.name.starts_with("room-"))
                .count();
            assert_eq!(named_rooms, rooms);
            assert!(env.places().iter().any(|p| p.name.starts_with("corridor-")));
        }
    }
}
