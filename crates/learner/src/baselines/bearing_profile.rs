//! The ELDEN-style attributes of one case: one range per compass bearing bin, reduced from the
//! case's raw sonar readings in the world frame.
//!
//! Bin `k` of `n` covers world bearings `[k·w − w/2, k·w + w/2)` with `w = 360°/n`, so bin 0 is
//! centred on east (+x) and bins go counter-clockwise. With `n` equal to the ring's sonar count
//! (16 on the Nomad 200), one ring scan puts exactly one reading in every bin whatever the
//! turret heading, so a bin is the compass-corrected version of one transducer's reading — the
//! attribute ELDEN averages.
//!
//! Reduction within a case: a case holds many readings per bin (the paper's 45 ring scans, 1°
//! apart, give 45); the bin's value is their **median**, because sonar errors are heavy-tailed
//! (a specular miss reads the maximum range, a multipath echo too far) and the median of a bin is
//! not dragged by a few of them. A no-echo reading counts as the maximum range it reports
//! (`range_m = max_range_m`): that is the raw value a reading-based system sees. A bin without
//! any reading (possible with few scans or more bins than sonars) has no value and is left out
//! of every match and every update. All the case's readings count, from every position it was
//! scanned from (both, for the two-position strategy), as the grid fuses them all: the range is
//! the raw reading, measured from its transducer, not re-centred on the case position.

use crate::error::{LearnerError, invalid};
use placelearn_grid::SonarReading;
use std::f64::consts::TAU;

/// Most bearing bins allowed: 1° bins.
pub const MAX_BEARING_BINS: usize = 360;

/// Checks a number of bearing bins (`bearing_bins`, 1 to 360).
pub fn validate_bearing_bins(bearing_bins: usize) -> Result<(), LearnerError> {
    if (1..=MAX_BEARING_BINS).contains(&bearing_bins) {
        Ok(())
    } else {
        Err(invalid("bearing_bins", bearing_bins, "1 to 360"))
    }
}

/// The bin of a world bearing (radians, any value) among `bins` equal bins, bin 0 centred on
/// east.
pub fn bearing_bin(bearing_rad: f64, bins: usize) -> usize {
    let width = TAU / bins as f64;
    let turns = (bearing_rad + width / 2.0).rem_euclid(TAU);
    // `rem_euclid` can round up to exactly TAU; that bearing belongs to bin 0.
    ((turns / width) as usize) % bins
}

/// One value per bearing bin of one case: the median range of its readings, metres.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingProfile {
    ranges_m: Vec<Option<f64>>,
}

impl BearingProfile {
    /// Reduces readings (world frame) to one median range per bin.
    ///
    /// Errors when `bearing_bins` is outside 1 to 360 or there is no reading at all.
    pub fn from_readings(
        readings: &[SonarReading],
        bearing_bins: usize,
    ) -> Result<Self, LearnerError> {
        validate_bearing_bins(bearing_bins)?;
        if readings.is_empty() {
            return Err(LearnerError::MissingReadings);
        }
        let mut per_bin: Vec<Vec<f64>> = vec![Vec::new(); bearing_bins];
        for r in readings {
            let range = if r.is_echo() {
                r.range_m
            } else {
                r.max_range_m
            };
            per_bin[bearing_bin(r.bearing_rad, bearing_bins)].push(range);
        }
        Ok(Self {
            ranges_m: per_bin.into_iter().map(median).collect(),
        })
    }

    /// A profile from given per-bin values (`None` = no reading in that bin).
    ///
    /// Errors when there are no bins, more than 360, or a value is not a finite number ≥ 0.
    pub fn from_ranges(ranges_m: Vec<Option<f64>>) -> Result<Self, LearnerError> {
        validate_bearing_bins(ranges_m.len())?;
        if let Some(bad) = ranges_m
            .iter()
            .flatten()
            .find(|r| !(r.is_finite() && **r >= 0.0))
        {
            return Err(invalid("range_m", bad, "a finite number ≥ 0 (metres)"));
        }
        Ok(Self { ranges_m })
    }

    /// The per-bin ranges, metres; `None` where the case had no reading.
    pub fn ranges_m(&self) -> &[Option<f64>] {
        &self.ranges_m
    }

    /// Number of bins.
    pub fn bins(&self) -> usize {
        self.ranges_m.len()
    }

    /// Root-mean-square difference over the bins where both profiles have a value, metres;
    /// `None` when they share no bin.
    ///
    /// Errors when the two profiles have different numbers of bins.
    pub fn rms_distance_m(&self, other: &BearingProfile) -> Result<Option<f64>, LearnerError> {
        check_same_bins(self.bins(), other.bins())?;
        let (mut sum, mut shared) = (0.0, 0usize);
        for (a, b) in self.ranges_m.iter().zip(&other.ranges_m) {
            if let (Some(a), Some(b)) = (a, b) {
                sum += (a - b) * (a - b);
                shared += 1;
            }
        }
        Ok((shared > 0).then(|| (sum / shared as f64).sqrt()))
    }
}

/// Errors unless two profiles (or a profile and a place model) have the same number of bins.
pub(crate) fn check_same_bins(a: usize, b: usize) -> Result<(), LearnerError> {
    if a == b {
        Ok(())
    } else {
        Err(LearnerError::DescriptorMismatch(format!(
            "{a} bearing bins against {b}"
        )))
    }
}

/// The median of a bin's values (mean of the middle two for an even count); `None` if empty.
fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    Some(if values.len() % 2 == 1 {
        values[mid]
    } else {
        (values[mid - 1] + values[mid]) / 2.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_grid::Point2;

    fn reading(bearing_deg: f64, range_m: f64) -> SonarReading {
        SonarReading {
            origin: Point2::new(0.0, 0.0),
            bearing_rad: bearing_deg.to_radians(),
            range_m,
            halfcone_rad: 12.5f64.to_radians(),
            max_range_m: 6.5,
        }
    }

    #[test]
    fn bins_are_centred_on_east_and_go_counter_clockwise() {
        assert_eq!(bearing_bin(0.0, 16), 0);
        assert_eq!(bearing_bin(11.0f64.to_radians(), 16), 0);
        assert_eq!(bearing_bin(12.0f64.to_radians(), 16), 1);
        assert_eq!(bearing_bin(-11.0f64.to_radians(), 16), 0);
        assert_eq!(bearing_bin(-12.0f64.to_radians(), 16), 15);
        assert_eq!(bearing_bin(90.0f64.to_radians(), 16), 4);
        assert_eq!(bearing_bin(90.0f64.to_radians() + TAU * 3.0, 16), 4);
        assert_eq!(bearing_bin(TAU - 1e-17, 16), 0);
        assert_eq!(bearing_bin(1.0, 1), 0);
    }

    #[test]
    fn one_ring_scan_fills_every_bin_once_at_any_heading() {
        for heading_deg in [0.0, 0.3, 11.25, 17.0, 44.9] {
            let mut counts = [0usize; 16];
            for s in 0..16 {
                counts[bearing_bin((heading_deg + 22.5 * s as f64).to_radians(), 16)] += 1;
            }
            assert_eq!(counts, [1; 16], "heading {heading_deg}°");
        }
    }

    #[test]
    fn a_bin_is_the_median_and_no_echo_reads_the_maximum() {
        let readings = [
            reading(0.0, 1.0),
            reading(1.0, 5.0),
            reading(-1.0, 1.2),
            reading(90.0, 2.0),
            reading(91.0, 6.5), // no echo
            reading(180.0, 3.0),
            reading(181.0, 9.0), // beyond the maximum: no echo, counts as 6.5
        ];
        let p = BearingProfile::from_readings(&readings, 4).unwrap();
        assert_eq!(p.ranges_m(), &[Some(1.2), Some(4.25), Some(4.75), None]);
        let q = BearingProfile::from_ranges(vec![Some(1.2), Some(4.25), None, Some(1.0)]).unwrap();
        // Shared bins 0 and 1 are equal.
        assert_eq!(p.rms_distance_m(&q).unwrap(), Some(0.0));
        let r = BearingProfile::from_ranges(vec![None, None, Some(1.0), None]).unwrap();
        assert_eq!(q.rms_distance_m(&r).unwrap(), None);
        let five = BearingProfile::from_ranges(vec![None; 5]).unwrap();
        assert!(matches!(
            p.rms_distance_m(&five),
            Err(LearnerError::DescriptorMismatch(_))
        ));
    }

    #[test]
    fn bad_input_is_refused() {
        let err = BearingProfile::from_readings(&[reading(0.0, 1.0)], 0).unwrap_err();
        assert!(err.to_string().contains("bearing_bins"), "{err}");
        assert!(err.to_string().contains("1 to 360"), "{err}");
        assert!(BearingProfile::from_readings(&[reading(0.0, 1.0)], 361).is_err());
        assert_eq!(
            BearingProfile::from_readings(&[], 16).unwrap_err(),
            LearnerError::MissingReadings
        );
        assert!(BearingProfile::from_ranges(vec![Some(-1.0)]).is_err());
        assert!(BearingProfile::from_ranges(vec![]).is_err());
    }
}
