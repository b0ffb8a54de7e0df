//! Coverage density: how many training cases a place holds per square metre of its area, from a
//! study's rows (studies with `protocol.coverage`, which record each place's area). One rule for
//! the density figures and the report.

use crate::protocol::measure::Measure;
use crate::protocol::rows::CurveRow;

/// The pooled mean area of a place of a condition, m² (its [`Measure::PlaceAreaM2`] row), if
/// recorded.
pub fn place_area_m2(rows: &[CurveRow]) -> Option<f64> {
    rows.iter()
        .find(|r| r.dataset.is_none() && r.measure == Measure::PlaceAreaM2)
        .map(|r| r.mean)
}

/// The coverage density after `cases` training cases among `places_per_run` places: cases per
/// place per m² of place (`None` without a recorded area). `cases` may be fractional (a
/// crossover).
pub fn cases_per_m2(rows: &[CurveRow], cases: f64, places_per_run: usize) -> Option<f64> {
    Some(density(cases, places_per_run, place_area_m2(rows)?))
}

/// The coverage density of `cases` training cases among `places_per_run` places of `area_m2`
/// each: cases per place per m² of place. For many points of one condition, look the area up
/// once ([`place_area_m2`]) and call this.
pub fn density(cases: f64, places_per_run: usize, area_m2: f64) -> f64 {
    cases / places_per_run as f64 / area_m2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_is_cases_per_place_over_the_pooled_area() {
        let row = |dataset, mean| CurveRow {
            dataset,
            n_train: 16,
            measure: Measure::PlaceAreaM2,
            n: 4,
            mean,
            ci95: 0.0,
        };
        assert_eq!(cases_per_m2(&[], 16.0, 4), None);
        // The per-dataset row is not the pooled one.
        let rows = [row(Some(0), 8.0), row(None, 2.0)];
        assert_eq!(place_area_m2(&rows), Some(2.0));
        assert_eq!(cases_per_m2(&rows, 16.0, 4), Some(2.0));
    }
}
