//! The library side of the command-line tools, one module per command: reproducing every study
//! (`reproduce`), finding rooms in a map (`find_places`), writing a generated building
//! (`generate_building`). May import: everything below.

pub(crate) mod find_places;
pub(crate) mod generate_building;
pub(crate) mod reproduce;

pub use find_places::{FoundPlaces, find_places, write_automatic_places};
pub use generate_building::{building_toml, write_generated_building};
pub use reproduce::{
    experiment_files, load_all, merge_experiment, report_from_csvs, reproduce, run_experiment,
    write_overview,
};
