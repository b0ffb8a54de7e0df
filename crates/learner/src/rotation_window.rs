//! The rotations searched by registration under compass error: `θ = k·step` for every integer
//! `k` with `|k·step| ≤ window`, and the order among them that breaks ties.

use crate::error::{LearnerError, invalid};

/// Largest `rotation_window_deg / rotation_step_deg` accepted: 1800 candidates each way.
pub const MAX_ROTATION_STEPS: f64 = 1800.0;

/// The rotations of the short-term grid searched by registration: `θ ∈ [−window, +window]` in
/// steps of `step` degrees, always including `θ = 0` exactly. The default window 0 searches no
/// rotation (the paper's translation-only registration).
///
/// Valid when `0 ≤ rotation_window_deg ≤ 180`, `rotation_step_deg > 0`, `rotation_step_deg ≤
/// rotation_window_deg` unless the window is 0, and the window holds at most 1800 steps each way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationWindow {
    /// Largest rotation searched either way, degrees (Θ).
    pub rotation_window_deg: f64,
    /// Spacing of the rotations searched, degrees (Δ).
    pub rotation_step_deg: f64,
}

impl Default for RotationWindow {
    /// No rotation search: window 0 (step 1°).
    fn default() -> Self {
        Self::off()
    }
}

/// One rotation searched: `angle_deg = index · step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationCandidate {
    /// The step count `k`, negative for clockwise rotations.
    pub index: i32,
    /// The rotation θ, degrees counter-clockwise.
    pub angle_deg: f64,
}

impl RotationCandidate {
    /// The tie-break key among rotations: smaller is preferred among equal scores, that is the
    /// smaller `|θ|`, then the negative (clockwise) one of `±θ`.
    pub fn tie_key(&self) -> (u32, i32) {
        (self.index.unsigned_abs(), self.index)
    }
}

impl RotationWindow {
    /// No rotation search (window 0).
    pub const fn off() -> Self {
        Self {
            rotation_window_deg: 0.0,
            rotation_step_deg: 1.0,
        }
    }

    /// `±window_deg` in steps of `step_deg`, unchecked (see [`RotationWindow::validate`]).
    pub const fn new(window_deg: f64, step_deg: f64) -> Self {
        Self {
            rotation_window_deg: window_deg,
            rotation_step_deg: step_deg,
        }
    }

    /// Checks the window and step (see the type's documentation for the allowed ranges).
    pub fn validate(&self) -> Result<(), LearnerError> {
        let (window, step) = (self.rotation_window_deg, self.rotation_step_deg);
        if !(step.is_finite() && step > 0.0) {
            return Err(invalid(
                "rotation_step_deg",
                step,
                "a finite number > 0 (degrees)",
            ));
        }
        if !(window.is_finite() && (0.0..=180.0).contains(&window)) {
            return Err(invalid(
                "rotation_window_deg",
                window,
                "0 ≤ rotation_window_deg ≤ 180 (degrees)",
            ));
        }
        if window > 0.0 && step > window {
            return Err(invalid(
                "rotation_step_deg",
                format!("{step} (with rotation_window_deg = {window})"),
                "at most rotation_window_deg, unless rotation_window_deg = 0",
            ));
        }
        if window / step > MAX_ROTATION_STEPS {
            return Err(invalid(
                "rotation_step_deg",
                format!("{step} (with rotation_window_deg = {window})"),
                "at least rotation_window_deg / 1800 (at most 3601 rotations)",
            ));
        }
        Ok(())
    }

    /// True when only `θ = 0` is searched.
    pub fn is_off(&self) -> bool {
        self.steps_each_way() == 0
    }

    /// `K`, the number of steps searched each way: the largest `k` with `k·step ≤ window`
    /// (with a relative tolerance of 1e-9, so that a window of 0.3 in steps of 0.1 holds 3).
    fn steps_each_way(&self) -> i32 {
        let ratio = self.rotation_window_deg / self.rotation_step_deg;
        if ratio.is_finite() && ratio > 0.0 {
            (ratio * (1.0 + 1e-9)).floor().min(MAX_ROTATION_STEPS) as i32
        } else {
            0
        }
    }

    /// The rotations searched, from `−K·step` to `+K·step` (index order), after validation.
    ///
    /// ```
    /// use placelearn_learner::RotationWindow;
    /// let angles: Vec<f64> = RotationWindow::new(2.0, 1.0)
    ///     .candidates()
    ///     .unwrap()
    ///     .iter()
    ///     .map(|c| c.angle_deg)
    ///     .collect();
    /// assert_eq!(angles, [-2.0, -1.0, 0.0, 1.0, 2.0]);
    /// assert!(RotationWindow::new(5.0, 10.0).candidates().is_err());
    /// ```
    pub fn candidates(&self) -> Result<Vec<RotationCandidate>, LearnerError> {
        self.validate()?;
        let k = self.steps_each_way();
        Ok((-k..=k)
            .map(|index| RotationCandidate {
                index,
                angle_deg: if index == 0 {
                    0.0
                } else {
                    f64::from(index) * self.rotation_step_deg
                },
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angles(w: f64, s: f64) -> Vec<f64> {
        RotationWindow::new(w, s)
            .candidates()
            .unwrap()
            .iter()
            .map(|c| c.angle_deg)
            .collect()
    }

    #[test]
    fn candidates_span_the_window_and_include_zero() {
        assert_eq!(angles(0.0, 1.0), [0.0]);
        assert_eq!(angles(0.0, 500.0), [0.0]);
        assert_eq!(angles(10.0, 1.0).len(), 21);
        assert_eq!(angles(10.0, 3.0), [-9.0, -6.0, -3.0, 0.0, 3.0, 6.0, 9.0]);
        assert_eq!(angles(0.3, 0.1).len(), 7);
        assert_eq!(angles(180.0, 90.0), [-180.0, -90.0, 0.0, 90.0, 180.0]);
        assert!(RotationWindow::off().is_off());
        assert!(RotationWindow::new(0.5, 0.5).candidates().unwrap().len() == 3);
        assert!(!RotationWindow::new(0.5, 0.5).is_off());
    }

    #[test]
    fn the_tie_key_prefers_small_then_clockwise_rotations() {
        let c = |index| RotationCandidate {
            index,
            angle_deg: f64::from(index),
        };
        assert!(c(0).tie_key() < c(-1).tie_key());
        assert!(c(-1).tie_key() < c(1).tie_key());
        assert!(c(1).tie_key() < c(-2).tie_key());
    }

    #[test]
    fn bad_windows_are_clear_errors() {
        let err = |w, s| {
            RotationWindow::new(w, s)
                .candidates()
                .unwrap_err()
                .to_string()
        };
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = err(10.0, bad);
            assert!(e.contains("rotation_step_deg") && e.contains("> 0"), "{e}");
        }
        for bad in [180.5, -0.1, f64::NAN] {
            let e = err(bad, 1.0);
            assert!(
                e.contains("rotation_window_deg") && e.contains("180"),
                "{e}"
            );
        }
        let e = err(5.0, 10.0);
        assert!(
            e.contains("rotation_step_deg") && e.contains("rotation_window_deg = 5"),
            "{e}"
        );
        let e = err(180.0, 1e-3);
        assert!(e.contains("3601"), "{e}");
    }
}
