//! Simulating the robot: where grid `i` of a place is scanned from (`scan_plan`), the world of
//! each day a grid is taken on under change (`day_worlds`), the caches of ray casts and
//! first-position evidence (`simulation_cache`), the datasets of grids and of
//! sensed cases (grids plus readings), and tours through the places with their CSV. May import:
//! `settings`, the base files (`error`, `seeds`, `progress`) and `files`.

pub(crate) mod dataset;
pub(crate) mod day_worlds;
pub(crate) mod scan_plan;
pub(crate) mod sensed_dataset;
pub(crate) mod simulation_cache;
pub(crate) mod tour;
pub(crate) mod tour_csv;

pub use dataset::{Dataset, LabelledGrid, build_dataset, build_dataset_sharing, dataset_places};
pub use day_worlds::{DayWorlds, encounter_world};
pub use scan_plan::{ScanPlan, simulate_grid};
pub use sensed_dataset::{
    LabelledCase, SensedDataset, build_sensed_dataset, build_sensed_dataset_sharing,
    recorded_sensed_case, simulate_case,
};
pub use simulation_cache::SimulationCache;
pub use tour::{Tour, TourStop, simulate_tour, tour_free_space};
pub use tour_csv::{recorded_tour_text, tour_csv, tour_reading_rows};
