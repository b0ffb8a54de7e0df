//! The simulated world of the paper (docs/DECISIONS.md §2): an office of walls, doors, furniture and an
//! octagonal table in parry2d geometry, named place regions, and a Nomad 200 with a ring of 16
//! sonars whose physics follow the paper's `halfcone`, `critical` and `error` parameters.
//!
//! Beyond the paper's office: an [`OccupancyMap`] (ROS map_server's pixel rule) becomes an
//! environment with [`map_environment`] (walls traced along the solid pixels' edges and
//! simplified), its places come from a label raster ([`places_from_labels`]) or an automatic
//! room segmentation ([`segment_rooms`]), and [`generate_building`] makes office floors of 2 to
//! 500 rooms from a seed. Obstacles marked `moveable` can be rearranged for a day
//! ([`Environment::rearranged`] with [`ChangeParams`]): moved, turned, taken away, or joined by
//! new boxes.
//!
//! ```
//! use placelearn_sim::{EnvironmentSpec, RobotSpec, SonarParams, WallSpec};
//! use placelearn_grid::Pose;
//! use rand::SeedableRng;
//! // A 4 m square room, no noise: the sensor facing east reads the wall 2 m away.
//! let spec = EnvironmentSpec {
//!     name: "square".into(),
//!     description: String::new(),
//!     walls: vec![WallSpec { points: vec![[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]], closed: true }],
//!     obstacles: vec![],
//!     places: vec![],
//! };
//! let env = spec.build().unwrap();
//! let sonar = SonarParams { error: 0.0, ..SonarParams::default() };
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let scan = sonar.scan_ring(&env, &RobotSpec::nomad_200(), Pose::new(0.0, 0.0, 0.0), &mut rng);
//! assert_eq!(scan.len(), 16);
//! assert!((scan[0].range_m - (2.0 - 0.225)).abs() < 0.02);
//! ```
#![warn(missing_docs)]

mod building;
mod building_truth;
mod change;
mod compass;
pub mod constriction_segmentation;
mod contour;
mod convex_overlap;
pub mod corridor_merge;
mod environment;
mod environment_spec;
mod error;
mod error_model;
mod free_space;
mod map_environment;
mod occupancy_map;
mod pixel_neighbours;
mod place_labels;
mod polygon;
mod reachability;
mod rearrangement;
mod robot;
mod room_segmentation;
mod room_shape;
mod sampling;
mod segmentation_score;
mod sonar;
mod two_scale_segmentation;

pub use building::{
    BuildingLayout, BuildingParams, BuildingVariation, BuildingWidths, generate_building,
    generate_building_layout, generate_varied_building,
};
pub use building_truth::{
    BuildingRaster, WALL_HALF_THICKNESS_M, label_pgm, map_pgm, map_yaml, rasterise_building,
};
pub use change::{
    ChangeParams, MAX_CHANGE_ROTATION_DEG, MAX_DISPLACEMENT_M, MAX_PLACEMENT_ATTEMPTS,
};
pub use compass::{Compass, MAX_COMPASS_ERROR_DEG};
pub use environment::{Environment, Obstacle, Place, RayHit};
pub use environment_spec::{
    EnvironmentSpec, PlaceSpec, PointSpec, RectSpec, RegularSpec, ShapeSpec, WallSpec,
};
pub use error::SimError;
pub use error_model::{ErrorModel, standard_normal};
pub use free_space::{FreeSpace, MAX_FREE_SPACE_CELLS};
pub use map_environment::{MapGeometryOptions, has_free_pixel, map_environment, map_wall_rings};
pub use occupancy_map::{
    MAX_MAP_PIXELS, MapImage, MapMetadata, MapMode, Occupancy, OccupancyMap, PixelChannels,
    UnknownCells, check_map_size,
};
pub use place_labels::{LabelImage, places_from_labels};
pub use polygon::Polygon;
pub use reachability::{FreeParts, MIN_REACHABLE_SHARE, PlaceReach, Reach};
pub use rearrangement::{ChangeStream, Rearrangement};
pub use robot::RobotSpec;
pub use room_segmentation::{
    RoomSegmentation, SegmentationMethod, SegmentationParams, segment_rooms,
};
pub use room_shape::{RoomShape, room_shapes};
pub use sampling::{MAX_SAMPLING_ATTEMPTS, sample_nearby_position, sample_position};
pub use segmentation_score::{MATCH_IOU, SegmentationScore, check_truth_size, score_segmentation};
pub use sonar::{FarEcho, INCH_M, NoiseScope, SonarParams};
