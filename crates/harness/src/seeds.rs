//! Seed derivation: every random stream is a pure function of the study seed and the stream's
//! coordinates, so results do not depend on thread count or run order.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Stream tag: robot positions and headings of a dataset's grids.
pub const STREAM_POSITIONS: u64 = 1;
/// Stream tag: sonar noise of a dataset's grids.
pub const STREAM_NOISE: u64 = 2;
/// Stream tag: partitions and storage orders of the runs.
pub const STREAM_RUNS: u64 = 3;
/// Stream tag: the check, before any work, that the robot fits in every place.
pub const STREAM_PLACE_CHECK: u64 = 4;
/// Stream tag: the seed of each dataset of a study.
pub const STREAM_DATASET: u64 = 5;
/// Stream tag: the places a dataset draws when the protocol gives a place count.
pub const STREAM_PLACE_CHOICE: u64 = 6;
/// Stream tag: the compass error of a dataset's grids (its own stream, so that a perfect
/// compass, which draws nothing, leaves every other stream as it was).
pub const STREAM_COMPASS: u64 = 7;
/// Stream tag: the route and stop poses of a tour (with the tour's index).
pub const STREAM_TOUR: u64 = 8;
/// Stream tag: the sonar noise of a tour's stops (with the tour's index and the stop).
pub const STREAM_TOUR_NOISE: u64 = 9;
/// Stream tag: the odometry errors of a tour (with the tour's index).
pub const STREAM_TOUR_ODOMETRY: u64 = 10;
/// Stream tag: the rearrangement of the moveable objects on each day (with the day, then 0 and
/// the object or 1 and the place of a new box; docs/DECISIONS.md §13). Its own stream, so a
/// condition without change draws nothing from it and every other stream stays as it was.
pub const STREAM_CHANGE: u64 = 11;

/// The seed of dataset `d` of a study with seed `study_seed`: every grid of the dataset (its
/// positions, headings and noise) and every partition of its runs derive from it.
pub fn dataset_seed(study_seed: u64, d: usize) -> u64 {
    derive_seed(study_seed, &[STREAM_DATASET, d as u64])
}

/// SplitMix64 finaliser: a bijective mixing of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A seed derived from `base` and a path of coordinates (stream tag, indices, ...).
pub fn derive_seed(base: u64, path: &[u64]) -> u64 {
    path.iter().fold(mix(base), |acc, &p| mix(acc ^ mix(p)))
}

/// A ChaCha8 generator for the stream at `path` under `base`.
pub fn rng_for(base: u64, path: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive_seed(base, path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_by_path() {
        assert_ne!(derive_seed(1, &[1, 2]), derive_seed(1, &[2, 1]));
        assert_ne!(derive_seed(1, &[1]), derive_seed(2, &[1]));
        assert_ne!(derive_seed(1, &[]), derive_seed(1, &[0]));
    }

    /// Golden values (computed independently from the SplitMix64 definition): a change to the
    /// derivation would silently change every dataset, so it must fail here first.
    #[test]
    fn seeds_are_stable_across_versions() {
        assert_eq!(derive_seed(0, &[]), 0xe220_a839_7b1d_cdaf);
        assert_eq!(derive_seed(1995, &[3, 7]), 0x54bf_761a_fb38_6911);
    }
}
