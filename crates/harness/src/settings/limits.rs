//! The limits settings are checked against, each held once: the largest clamp on a cell's
//! log-odds, the largest registration shift (and the one check of a shift window against it),
//! the memory a dataset may need, the most days a change study spreads encounters over and the
//! most places a two-level prior keeps.

use crate::settings::error::SettingsError;

/// Largest clamp on a cell's log-odds (p within 2·10⁻⁹ of 0 or 1).
pub const MAX_CLAMP_LOG_ODDS: f32 = 20.0;
/// Largest registration shift, cells.
pub const MAX_SHIFT_CELLS: usize = 4096;
/// Memory a dataset and its score matrix may need, MiB.
pub const MAX_DATASET_MIB: u128 = 8192;
/// Most days the encounters of a place may be spread over (`change.days`).
pub const MAX_CHANGE_DAYS: usize = 10_000;
/// Most places a two-level prior may keep (`learner.prior_places`).
pub const MAX_PRIOR_PLACES: usize = 10_000;

/// Refuses a shift window wider than [`MAX_SHIFT_CELLS`], naming its settings key.
pub fn check_shift_cells(key: &str, cells: usize) -> Result<(), SettingsError> {
    if cells > MAX_SHIFT_CELLS {
        return Err(SettingsError::invalid(
            key,
            cells,
            format!("0 to {MAX_SHIFT_CELLS}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_is_inclusive_and_the_error_names_the_key() {
        assert!(check_shift_cells("learner.max_shift_cells", MAX_SHIFT_CELLS).is_ok());
        let e = check_shift_cells("unsupervised.expectation_window_cells", MAX_SHIFT_CELLS + 1)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid unsupervised.expectation_window_cells = 4097: allowed range is 0 to 4096"
        );
    }
}
