//! Settings: what an experiment file's `[settings]` tables say (`raw`), the limits they are
//! checked against (`limits`), the check itself into `CheckedSettings` (`checked`), the tour and
//! unsupervised tables (`tour`), change in the world between days (`change`), the error that
//! names the key and its allowed range (`error`), the line of a key in a TOML text
//! (`key_lines`), and the warnings about settings that pass the check yet make a study
//! meaningless (`warnings`). Pure data and rules: nothing here reads a
//! file. The check is `Settings::check` (and `check_simulation`), written beside the types it
//! makes in `checked.rs`: raw → checked in one place, as ripgrep's `lowargs` → `hiargs`.
//! May import: nothing else of the crate.

pub(crate) mod change;
pub(crate) mod checked;
pub(crate) mod error;
pub(crate) mod key_lines;
pub(crate) mod limits;
pub(crate) mod raw;
pub(crate) mod tour;
pub(crate) mod warnings;

pub use change::ChangeSettings;
pub use checked::{CheckedProtocol, CheckedSettings, SimulationSettings};
pub use error::SettingsError;
pub use limits::{
    MAX_CHANGE_DAYS, MAX_CLAMP_LOG_ODDS, MAX_DATASET_MIB, MAX_PRIOR_PLACES, MAX_SHIFT_CELLS,
    check_shift_cells,
};
pub use raw::{GridSettings, LearnerSettings, ProtocolSettings, Settings};
pub use tour::{MAX_TOUR_STOPS, TourSettings, UnsupervisedSettings};
pub use warnings::{GRID_SIDE_PER_RANGE_WARNED, setting_warnings};
