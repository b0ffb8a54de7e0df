//! Settings of the benches that simulate and score grids without a learning-curve protocol.

use placelearn_harness::settings::Settings;

/// `settings` for a bench that simulates and scores grids but runs no learning-curve protocol:
/// the check holds the protocol's split (`n_train + n_test`) to the pool of grids, so it is set
/// to one training and one test case, which fit any pool a bench draws.
pub fn simulation_only(mut settings: Settings) -> Settings {
    settings.protocol.n_train = 1;
    settings.protocol.n_test = 1;
    settings
}

#[cfg(test)]
mod tests {
    use super::simulation_only;
    use placelearn_harness::settings::Settings;

    #[test]
    fn simulation_only_settings_pass_the_check_on_the_smallest_pool() {
        let mut raw = Settings::default();
        let places: Vec<String> = raw.protocol.places.clone();
        let names: Vec<&str> = places.iter().map(String::as_str).collect();
        raw.protocol.grids_per_place = 1;
        assert!(
            raw.check(&names).is_err(),
            "the default split needs a pool of 36"
        );
        let mut s = simulation_only(raw);
        s.protocol.grids_per_place = 1;
        s.check(&names)
            .expect("one training and one test case fit 6 grids");
    }
}
