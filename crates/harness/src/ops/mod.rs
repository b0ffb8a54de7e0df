//! The library side of the command-line tools, one module per command: reproducing every study
//! (`reproduce`), finding rooms in a map and checking them (`find_places`, `room_checks`), writing a generated building
//! (`generate_building`). May import: everything below.

pub(crate) mod find_places;
pub(crate) mod generate_building;
pub(crate) mod reproduce;
pub(crate) mod room_checks;

pub use find_places::{FoundPlaces, WrittenPlaces, find_places, write_automatic_places};
pub use generate_building::{building_toml, write_generated_building};
pub use reproduce::{
    experiment_files, load_all, merge_experiment, report_from_csvs, reproduce, run_experiment,
    write_overview,
};
pub use room_checks::{
    RoomChecks, RoomRow, SWALLOW_FLAG, SWALLOW_MIN_AREA_M2, SWALLOW_MIN_NEIGHBOURS,
    UNREACHABLE_FLAG, Unreachable, WEDGE_FLAG, WEDGE_MAX_COMPACTNESS, WEDGE_MAX_FREE_SHARE,
    check_rooms, room_table,
};
