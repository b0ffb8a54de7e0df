//! Readings in the believed frame of a robot whose compass errs (the rotation extension of
//! paper §3 and footnote 4).
//!
//! A robot with compass error `e` believes its heading is `true heading + e`. It builds its grid
//! from the readings as it believes they were taken: every beam turned by `e`, and every
//! transducer position placed by the believed heading, which amounts to rotating the true
//! positions by `e` about the robot's first position (the grid's centre). For the two-position
//! strategy this also places the second position where odometry, measured in the robot's own
//! frame, would put it: the true displacement from the first position rotated by `e`. The grid
//! built from these readings is the world rotated by `+e` (counter-clockwise) about the first
//! position.

use crate::error::{GridError, invalid};
use crate::geometry::Point2;
use crate::reading::SonarReading;
use std::borrow::Cow;

/// The readings as a robot whose believed heading is its true heading plus `heading_error_rad`
/// (counter-clockwise) records them: each origin rotated about `first_position` by the error and
/// each bearing increased by it. Range, half-cone and maximum range are unchanged.
///
/// A zero error returns the readings themselves, bit for bit (no arithmetic is applied), so a
/// perfect compass reproduces the world-aligned grids exactly.
///
/// Errors when the error or the pivot is not finite.
///
/// ```
/// use placelearn_grid::{Point2, SonarReading, readings_in_believed_frame};
/// let reading = SonarReading {
///     origin: Point2::new(1.0, 0.0),
///     bearing_rad: 0.0,
///     range_m: 2.0,
///     halfcone_rad: 0.2,
///     max_range_m: 6.0,
/// };
/// let readings = [reading];
/// let turned = readings_in_believed_frame(&readings, Point2::new(0.0, 0.0), 90f64.to_radians())
///     .unwrap();
/// assert!((turned[0].origin.x - 0.0).abs() < 1e-12 && (turned[0].origin.y - 1.0).abs() < 1e-12);
/// assert!((turned[0].bearing_rad - 90f64.to_radians()).abs() < 1e-12);
/// ```
pub fn readings_in_believed_frame(
    readings: &[SonarReading],
    first_position: Point2,
    heading_error_rad: f64,
) -> Result<Cow<'_, [SonarReading]>, GridError> {
    if !heading_error_rad.is_finite() {
        return Err(invalid(
            "heading_error_rad",
            heading_error_rad,
            "a finite angle (radians)",
        ));
    }
    if !(first_position.x.is_finite() && first_position.y.is_finite()) {
        return Err(invalid(
            "first_position",
            format!("{first_position:?}"),
            "finite coordinates",
        ));
    }
    if heading_error_rad == 0.0 {
        return Ok(Cow::Borrowed(readings));
    }
    Ok(Cow::Owned(
        readings
            .iter()
            .map(|r| SonarReading {
                origin: r.origin.rotated_about(first_position, heading_error_rad),
                bearing_rad: r.bearing_rad + heading_error_rad,
                ..*r
            })
            .collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(x: f64, y: f64, bearing_rad: f64) -> SonarReading {
        SonarReading {
            origin: Point2::new(x, y),
            bearing_rad,
            range_m: 1.5,
            halfcone_rad: 0.2,
            max_range_m: 6.0,
        }
    }

    #[test]
    fn zero_error_is_the_identity_bit_for_bit() {
        let rs = [reading(0.1, 0.3, 1.0), reading(2.7, -1.1, -0.4)];
        let out = readings_in_believed_frame(&rs, Point2::new(0.3, 0.7), 0.0).unwrap();
        assert!(matches!(out, Cow::Borrowed(_)));
        assert_eq!(&*out, &rs);
        // -0.0 is a zero error too.
        let out = readings_in_believed_frame(&rs, Point2::new(0.3, 0.7), -0.0).unwrap();
        assert_eq!(&*out, &rs);
    }

    #[test]
    fn every_origin_turns_about_the_first_position_and_every_bearing_by_the_error() {
        let pivot = Point2::new(1.0, 2.0);
        let e = 30f64.to_radians();
        // A reading at the pivot's east (first position) and one from a second position 1 m north.
        let rs = [reading(1.5, 2.0, 0.0), reading(1.0, 3.0, 0.5)];
        let out = readings_in_believed_frame(&rs, pivot, e).unwrap();
        let close = |p: Point2, x: f64, y: f64| (p.x - x).abs() < 1e-12 && (p.y - y).abs() < 1e-12;
        assert!(close(
            out[0].origin,
            1.0 + 0.5 * e.cos(),
            2.0 + 0.5 * e.sin()
        ));
        // The second position, as odometry in the robot's frame would place it.
        assert!(close(out[1].origin, 1.0 - e.sin(), 2.0 + e.cos()));
        assert!((out[0].bearing_rad - e).abs() < 1e-15);
        assert!((out[1].bearing_rad - 0.5 - e).abs() < 1e-15);
        assert_eq!(out[1].range_m, rs[1].range_m);
        // Distances to the pivot are kept.
        for (a, b) in rs.iter().zip(out.iter()) {
            assert!((a.origin.distance(pivot) - b.origin.distance(pivot)).abs() < 1e-12);
        }
    }

    #[test]
    fn non_finite_input_is_refused() {
        let rs = [reading(0.0, 0.0, 0.0)];
        let err = readings_in_believed_frame(&rs, Point2::new(0.0, 0.0), f64::NAN).unwrap_err();
        assert!(err.to_string().contains("heading_error_rad"), "{err}");
        let err =
            readings_in_believed_frame(&rs, Point2::new(f64::INFINITY, 0.0), 0.1).unwrap_err();
        assert!(err.to_string().contains("first_position"), "{err}");
    }
}
