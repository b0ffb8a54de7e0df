//! Files in and out: atomic writes, TOML text, raster images (PGM/PNG maps and label images),
//! ROS map_server occupancy maps, environment files (TOML or map), recorded readings CSV,
//! recorded tours, learned-map JSON. Each file's format in one place. May import: `settings`,
//! `error`, `seeds`, `progress`.

pub(crate) mod atomic;
pub(crate) mod environment;
pub(crate) mod map_environment;
pub(crate) mod map_json;
pub(crate) mod occupancy_map;
pub(crate) mod places_toml;
pub(crate) mod raster;
pub mod readings_csv;
pub(crate) mod recorded_tour;
pub(crate) mod toml_file;

pub use atomic::write_atomic;
pub use environment::{load_environment, place_names};
pub use map_environment::{
    LabelsSpec, MapEnvironmentFile, SegmentationSpec, is_map_yaml, load_bare_map,
    load_map_environment, read_map_environment_file,
};
pub use map_json::{map_json, read_map_json};
pub use occupancy_map::{MapYaml, load_occupancy_map, parse_map_yaml};
pub use places_toml::{POINTS_PER_LINE, places_toml};
pub use raster::{read_label_image, read_map_image};
pub use recorded_tour::{
    ODOMETRY_COLUMNS, RecordedStop, parse_recorded_tour, read_recorded_tour, recorded_tour_csv,
};
pub use toml_file::{load_toml, parse_toml};
