//! ELDEN-style means and variances: with noise-free repeats a place's mean is the true range of
//! every bin; with noisy repeats it converges to it (error shrinking as 1/√n); both variants
//! recognise clearly different rooms.

mod common;

use common::SplitMix64;
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2, SonarReading};
use placelearn_learner::baselines::{
    BearingProfile, EldenLibrary, EldenNearestLibrary, EldenNearestParams, EldenParams,
};
use placelearn_learner::{PlaceRecognizer, SensedCase};

/// The true range of bin `b` of 16 in the synthetic world below, metres.
fn true_range(bin: usize) -> f64 {
    1.0 + 0.25 * bin as f64
}

/// 45 ring scans of 16 sonars, turret 1° apart from `heading_deg`, in a world where the range
/// depends only on the world bearing bin; each range times `1 + noise·u`, u uniform in [−1, 1].
fn scan(heading_deg: f64, noise: f64, rng: &mut SplitMix64) -> SensedCase {
    let mut readings = Vec::new();
    for s in 0..45 {
        for sensor in 0..16 {
            let bearing = (heading_deg + s as f64 + 22.5 * sensor as f64).to_radians();
            let bin = placelearn_learner::baselines::bearing_bin(bearing, 16);
            readings.push(SonarReading {
                origin: Point2::new(0.0, 0.0),
                bearing_rad: bearing,
                range_m: true_range(bin) * (1.0 + noise * rng.symmetric()),
                halfcone_rad: 12.5f64.to_radians(),
                max_range_m: 6.477,
            });
        }
    }
    let grid = EvidenceGrid::new(GridGeometry::default(), Point2::new(0.0, 0.0)).unwrap();
    SensedCase::new(grid, readings).unwrap()
}

#[test]
fn noise_free_repeats_give_the_true_ranges_and_no_variance() {
    let mut rng = SplitMix64(1);
    let mut lib = EldenLibrary::new(EldenParams::default()).unwrap();
    for repeat in 0..5 {
        // Any turret heading: the compass turns the readings to the world frame.
        lib.store("office", &scan(37.0 * repeat as f64, 0.0, &mut rng))
            .unwrap();
    }
    let model = &lib.models()[0];
    assert_eq!(model.cases(), 5);
    for bin in 0..16 {
        assert_eq!(model.count(bin), 5);
        assert_eq!(model.mean_m(bin), Some(true_range(bin)), "bin {bin}");
        assert_eq!(model.variance_m2(bin), Some(0.0), "bin {bin}");
    }
}

#[test]
fn noisy_repeats_converge_to_the_true_ranges() {
    let noise = 0.15;
    let mut rng = SplitMix64(2);
    let mut lib = EldenLibrary::new(EldenParams::default()).unwrap();
    let worst = |lib: &EldenLibrary| {
        (0..16)
            .map(|b| (lib.models()[0].mean_m(b).unwrap() - true_range(b)).abs())
            .fold(0.0f64, f64::max)
    };
    let mut errors = Vec::new();
    for n in 1..=400 {
        lib.store("office", &scan(rng.unit() * 360.0, noise, &mut rng))
            .unwrap();
        if [4, 400].contains(&n) {
            errors.push(worst(&lib));
        }
    }
    // The median of 45 readings of ±15 % uniform noise has a standard deviation of about
    // 1.3 % of the range (≤ 0.07 m here); the mean of 400 medians about 0.0035 m.
    assert!(
        errors[1] < 0.02,
        "worst bin error after 400 cases: {}",
        errors[1]
    );
    assert!(
        errors[1] < errors[0] / 3.0,
        "errors {errors:?} do not shrink"
    );
    // And the variance estimates the spread of a case's median: nonzero, small.
    for b in 0..16 {
        let sd = lib.models()[0].variance_m2(b).unwrap().sqrt();
        assert!(sd > 0.001 && sd < 0.05 * true_range(b), "bin {b}: sd {sd}");
    }
}

#[test]
fn both_variants_recognise_clearly_different_rooms() {
    let geometry = GridGeometry::default();
    let data = common::distinct_rooms(geometry, 10, 0.3, 0.15, 5);
    let mut means = EldenLibrary::new(EldenParams::default()).unwrap();
    let mut nearest = EldenNearestLibrary::new(EldenNearestParams::default()).unwrap();
    for (place, case) in data.iter().step_by(2) {
        means.store(&format!("room-{place}"), case).unwrap();
        nearest.store(&format!("room-{place}"), case).unwrap();
    }
    assert_eq!(means.models().len(), 4);
    assert_eq!(means.stored_cases(), 20);
    for (place, case) in data.iter().skip(1).step_by(2) {
        let guess = means.recognize(case).unwrap();
        assert_eq!(guess.place, format!("room-{place}"));
        assert!(guess.score > 0.0 && guess.score <= 16.0);
        assert_eq!((guess.case_index, guess.estimated_position), (None, None));
        let guess = nearest.recognize(case).unwrap();
        assert_eq!(guess.place, format!("room-{place}"));
        let index = guess.case_index.unwrap();
        assert_eq!(guess.estimated_position, Some(data[2 * index].1.position()));
        assert!(guess.score <= 0.0);
    }
}

#[test]
fn reading_based_methods_refuse_cases_without_readings() {
    let grid = EvidenceGrid::new(GridGeometry::default(), Point2::new(0.0, 0.0)).unwrap();
    let bare = SensedCase::new(grid, Vec::new()).unwrap();
    let mut means = EldenLibrary::new(EldenParams::default()).unwrap();
    let err = means.store("a", &bare).unwrap_err();
    assert!(err.to_string().contains("readings"), "{err}");
    let mut nearest = EldenNearestLibrary::new(EldenNearestParams::default()).unwrap();
    assert!(nearest.store("a", &bare).is_err());
    assert!(nearest.recognize(&bare).is_err());
    // A profile of the wrong size is refused, not silently truncated.
    let mut rng = SplitMix64(3);
    nearest.store("a", &scan(0.0, 0.0, &mut rng)).unwrap();
    let eight = BearingProfile::from_ranges(vec![Some(1.0); 8]).unwrap();
    assert!(nearest.recognize_profile(&eight).is_err());
}
