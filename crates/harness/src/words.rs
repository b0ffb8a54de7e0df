//! Sweep values in words, for legends and axis titles: "one position (45 scans)" rather than
//! `strategy.positions = 1`. Keys without a phrase fall back to `key = value`.

/// A number word for small counts.
fn count_word(n: usize) -> String {
    const WORDS: [&str; 10] = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
    ];
    WORDS
        .get(n)
        .map_or_else(|| n.to_string(), |w| w.to_string())
}

/// Sweep key `key` at `value` in words. `scans_per_position` (from the condition's settings,
/// when known) lets positions say how many scans a grid fuses.
pub(crate) fn describe(key: &str, value: &str, scans_per_position: Option<usize>) -> String {
    let number = value.parse::<f64>().ok();
    let whole = number
        .filter(|v| v.fract() == 0.0 && *v >= 0.0)
        .map(|v| v as usize);
    match (key, whole) {
        ("strategy.positions", Some(n)) => {
            let positions = if n == 1 {
                "one position".to_string()
            } else {
                format!("{} positions", count_word(n))
            };
            match scans_per_position {
                Some(s) => format!("{positions} ({} scans)", n * s),
                None => positions,
            }
        }
        ("protocol.subset_size", Some(k)) => format!("{k} places"),
        ("strategy.scans_per_position", Some(1)) => "1 scan per position".into(),
        ("strategy.scans_per_position", Some(s)) => format!("{s} scans per position"),
        ("sonar.error", _) => format!("sonar error {value}"),
        ("sonar.critical_grazing_deg", _) => format!("critical angle {value}°"),
        ("sonar.rays_per_cone", Some(1)) => "one ray per cone".into(),
        ("sonar.rays_per_cone", Some(n)) => format!("{n} rays per cone"),
        ("grid.clamp_log_odds", _) => format!("log-odds clamp ±{value}"),
        ("protocol.place_scale", _) => format!("place regions × {value}"),
        ("sonar.noise_scope", _) => match value {
            "reading" => "noise per reading".into(),
            "scan" => "noise per ring scan".into(),
            "transducer" => "fixed bias per transducer".into(),
            other => format!("noise per {other}"),
        },
        ("sonar.far_echo", _) => match value {
            "no-echo" => "far echoes dropped".into(),
            "clamp" => "far echoes clamped".into(),
            other => format!("far echoes: {other}"),
        },
        ("grid.cell_m", _) => format!("{value} m cells"),
        ("robot.compass_error_deg", Some(0)) => "perfect compass".into(),
        ("robot.compass_error_deg", Some(n)) => format!("compass error up to ±{n}°"),
        ("robot.compass_error_deg", _) => format!("compass error up to ±{value}°"),
        ("learner.rotation_window_deg", Some(0)) => "no rotation search".into(),
        ("learner.rotation_window_deg", Some(n)) => format!("rotation search ±{n}°"),
        ("learner.rotation_window_deg", _) => format!("rotation search ±{value}°"),
        ("learner.tau", _) => format!("τ = {value}"),
        ("learner.metric", _) => match value {
            "ternary" => "ternary F".into(),
            "moravec-blackwell" => "Moravec/Blackwell".into(),
            other => other.into(),
        },
        _ => format!("{key} = {value}"),
    }
}

/// The x-axis title of a sweep key.
pub(crate) fn axis_title(key: &str) -> String {
    match key {
        "protocol.subset_size" => "Number of places".into(),
        "sonar.error" => "Sonar error parameter".into(),
        "strategy.positions" => "Scan positions per grid".into(),
        "strategy.scans_per_position" => "Ring scans per position".into(),
        "protocol.place_scale" => "Scale of the place regions (1 = the environment file's)".into(),
        "sonar.critical_grazing_deg" => "Critical grazing angle (degrees)".into(),
        "learner.tau" => "Confidence threshold τ".into(),
        "robot.compass_error_deg" => "Compass error (degrees, largest of a uniform error)".into(),
        "learner.rotation_window_deg" => "Rotations searched either way (degrees)".into(),
        other => other.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_keys_read_as_words() {
        assert_eq!(
            describe("strategy.positions", "1", Some(45)),
            "one position (45 scans)"
        );
        assert_eq!(
            describe("strategy.positions", "2", Some(45)),
            "two positions (90 scans)"
        );
        assert_eq!(describe("strategy.positions", "2", None), "two positions");
        assert_eq!(describe("protocol.subset_size", "4", None), "4 places");
        assert_eq!(describe("sonar.error", "0.15", None), "sonar error 0.15");
        assert_eq!(
            describe("learner.metric", "moravec-blackwell", None),
            "Moravec/Blackwell"
        );
        assert_eq!(
            describe("robot.compass_error_deg", "0.0", None),
            "perfect compass"
        );
        assert_eq!(
            describe("robot.compass_error_deg", "10", None),
            "compass error up to ±10°"
        );
        assert_eq!(
            describe("learner.rotation_window_deg", "0", None),
            "no rotation search"
        );
        assert_eq!(
            describe("learner.rotation_window_deg", "25.0", None),
            "rotation search ±25°"
        );
        assert_eq!(
            describe("learner.rotation_window_deg", "2.5", None),
            "rotation search ±2.5°"
        );
        assert_eq!(
            describe("robot.radius_m", "0.3", None),
            "robot.radius_m = 0.3"
        );
    }
}
