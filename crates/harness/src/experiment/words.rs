//! Sweep values in words, for legends and axis titles: "one position (45 scans)" rather than
//! `strategy.positions = 1`, "Scan Context (20 rings × 60 sectors, …)" rather than
//! `method = scan-context`. Keys without a phrase fall back to `key = value`.

use crate::experiment::file::{Condition, METHOD_KEY};
use placelearn_learner::{DEFAULT_TAU, MetricKind, RecognizerSpec};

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
        ("protocol.subset_size" | "protocol.place_count", Some(k)) => format!("{k} places"),
        ("strategy.scans_per_position", Some(1)) => "1 scan per position".into(),
        ("strategy.scans_per_position", Some(s)) => format!("{s} scans per position"),
        ("sonar.error", _) => format!("sonar error {value}"),
        ("sonar.critical_grazing_deg", _) => format!("critical angle {value}°"),
        ("sonar.rays_per_cone", Some(1)) => "one ray per cone".into(),
        ("sonar.rays_per_cone", Some(n)) => format!("{n} rays per cone"),
        ("grid.clamp_log_odds", _) => format!("log-odds clamp ±{value}"),
        ("protocol.place_scale", _) => format!("place regions × {value}"),
        ("protocol.place_radius_m", _) => format!("places of radius {value} m"),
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
        ("tour.drift_translation", _) => format!("odometry drift {value} of the path"),
        ("tour.drift_heading_deg", _) => format!("heading drift {value}° per leg"),
        ("unsupervised.threshold", _) => format!("threshold {value}"),
        ("learner.tau", _) => format!("τ = {value}"),
        ("learner.two_level", _) => match value {
            "off" => "cases only".into(),
            "extra-case" => "generalised grid as an extra case".into(),
            "prior" => "generalised grids as a prior over places".into(),
            "attention" => "cases weighted by the generalised grid".into(),
            "generalised-only" => "generalised grids only".into(),
            other => format!("two-level {other}"),
        },
        ("learner.context", _) => match value {
            "none" => "nearest case, no context".into(),
            "recent-places" => "recent places as context (a filter over places)".into(),
            other => format!("context {other}"),
        },
        ("learner.prior_places", _) => format!("prior keeps {value} places"),
        ("change.displacement_m", Some(0)) => "furniture in place".into(),
        ("change.displacement_m", _) => format!("furniture moved up to {value} m"),
        ("change.rotation_deg", _) => format!("furniture turned up to ±{value}°"),
        ("change.removal", _) => format!("removal probability {value}"),
        ("change.addition", _) => format!("new-box probability {value}"),
        ("learner.mb_log_base", _) => format!("log base {value}"),
        ("building.furniture", _) => match value {
            "false" => "empty rooms".into(),
            _ => "furnished rooms".into(),
        },
        ("building.uniform_rooms", _) => match value {
            "true" => "rooms all 4.5 × 4.75 m".into(),
            _ => "rooms of drawn sizes".into(),
        },
        ("building.centred_doors", _) => match value {
            "true" => "doors centred".into(),
            _ => "doors at drawn offsets".into(),
        },
        ("learner.metric", _) => match value {
            "ternary" => "ternary F".into(),
            "moravec-blackwell" => "Moravec/Blackwell".into(),
            other => other.into(),
        },
        _ => format!("{key} = {value}"),
    }
}

/// Condition `c`'s value `value` of key `key` in words: its method's words for
/// [`METHOD_KEY`], otherwise [`describe`] with the condition's scans per position.
pub(crate) fn describe_in(c: &Condition, key: &str, value: &str) -> String {
    match (&c.method, key) {
        (Some(m), METHOD_KEY) => method_words(&m.spec),
        _ => describe(key, value, Some(c.settings.strategy().scans_per_position)),
    }
}

/// A method and the parameters that tell it apart, in words.
pub(crate) fn method_words(spec: &RecognizerSpec) -> String {
    let tau = |tau: f32| match tau == DEFAULT_TAU {
        true => String::new(),
        false => format!(" (τ = {tau})"),
    };
    let rotation = match spec.rotations() {
        Some(r) if !r.is_off() => format!(
            ", rotation search ±{}° in steps of {}°",
            r.rotation_window_deg, r.rotation_step_deg
        ),
        Some(_) => ", no rotation search".into(),
        None => String::new(),
    };
    match *spec {
        RecognizerSpec::EvidenceGrid {
            metric: MetricKind::Ternary,
            tau: t,
            ..
        } => format!("evidence-grid library, ternary F{}{rotation}", tau(t)),
        RecognizerSpec::EvidenceGrid {
            metric: MetricKind::MoravecBlackwell,
            ..
        } => format!("evidence-grid library, Moravec/Blackwell{rotation}"),
        RecognizerSpec::Elden(p) => format!(
            "ELDEN-style means and variances ({} bearing bins)",
            p.bearing_bins
        ),
        RecognizerSpec::EldenNearest(p) => format!(
            "nearest case on raw readings ({} bearing bins)",
            p.bearing_bins
        ),
        RecognizerSpec::ScanContext(p) => {
            let mut parts = vec![format!("{} rings × {} sectors", p.rings, p.sectors)];
            if let Some(r) = p.max_radius_m {
                parts.push(format!("to {r} m"));
            }
            parts.push(match p.candidates {
                Some(k) => format!("ring-key prefilter of {k}"),
                None => "no prefilter".into(),
            });
            parts.push(match p.max_turn_sectors {
                Some(0) => "no rotation".into(),
                Some(n) => format!("turns up to ±{n} sectors"),
                None => "every rotation".into(),
            });
            format!("Scan Context ({})", parts.join(", "))
        }
        RecognizerSpec::FftCorrelation { tau: t } => {
            format!("ternary F by FFT correlation{}", tau(t))
        }
        RecognizerSpec::LogOddsCorrelation {} => {
            "plain log-odds correlation over the registration window".into()
        }
        RecognizerSpec::DftMagnitude {} => "cosine of normalised |2-D DFT| magnitudes".into(),
        RecognizerSpec::ScanContextTranslation(p) => format!(
            "Scan Context with a centre search ({} rings × {} sectors, centres ±{} cells in steps of {}, {})",
            p.rings,
            p.sectors,
            p.max_offset_cells,
            p.offset_step_cells,
            match p.max_turn_sectors {
                Some(0) => "no rotation".to_string(),
                Some(n) => format!("turns up to ±{n} sectors"),
                None => "every rotation".into(),
            }
        ),
    }
}

/// The x-axis title of a sweep key.
pub(crate) fn axis_title(key: &str) -> String {
    match key {
        "protocol.subset_size" | "protocol.place_count" => "Number of places".into(),
        "sonar.error" => "Sonar error parameter".into(),
        "strategy.positions" => "Scan positions per grid".into(),
        "strategy.scans_per_position" => "Ring scans per position".into(),
        "protocol.place_scale" => "Scale of the place regions (1 = the environment file's)".into(),
        "protocol.place_radius_m" => "Radius of every place (metres)".into(),
        "sonar.critical_grazing_deg" => "Critical grazing angle (degrees)".into(),
        "learner.tau" => "Confidence threshold τ".into(),
        "unsupervised.threshold" => "Threshold on the normalised score (new place below it)".into(),
        "tour.drift_translation" => "Odometry drift (fraction of the path length)".into(),
        "learner.mb_log_base" => "Base of the Moravec/Blackwell logarithm".into(),
        "grid.clamp_log_odds" => "Log-odds clamp".into(),
        "robot.compass_error_deg" => "Compass error (degrees, largest of a uniform error)".into(),
        "learner.rotation_window_deg" => "Rotations searched either way (degrees)".into(),
        "change.displacement_m" => "Largest displacement of the furniture between days (m)".into(),
        "change.removal" => "Probability a piece of furniture is taken away for a day".into(),
        other => other.into(),
    }
}

/// Sweep values of condition `c` in words (each by `describe_in`), joined by `", "`: a legend
/// label or a table's condition column. `None` when there are no values to tell apart.
pub fn values_in_words(c: &Condition, values: &[(String, String)]) -> Option<String> {
    if values.is_empty() {
        return None;
    }
    Some(
        values
            .iter()
            .map(|(k, v)| describe_in(c, k, v))
            .collect::<Vec<_>>()
            .join(", "),
    )
}

/// A condition's sweep values in words; `base` without a sweep.
pub fn condition_words(c: &Condition) -> String {
    values_in_words(c, &c.values).unwrap_or_else(|| "base".into())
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
        assert_eq!(describe("protocol.place_count", "64", None), "64 places");
        assert_eq!(
            describe("tour.drift_translation", "0.05", None),
            "odometry drift 0.05 of the path"
        );
        assert_eq!(
            describe("unsupervised.threshold", "0.5", None),
            "threshold 0.5"
        );
        assert_eq!(axis_title("protocol.place_count"), "Number of places");
        assert_eq!(
            describe("learner.two_level", "extra-case", None),
            "generalised grid as an extra case"
        );
        assert_eq!(
            describe("learner.context", "recent-places", None),
            "recent places as context (a filter over places)"
        );
        assert_eq!(
            describe("change.displacement_m", "0.0", None),
            "furniture in place"
        );
        assert_eq!(
            describe("change.displacement_m", "0.5", None),
            "furniture moved up to 0.5 m"
        );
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

    #[test]
    fn methods_read_as_words() {
        let words = |text: &str| method_words(&toml::from_str(text).unwrap());
        assert_eq!(
            words("kind = \"scan-context\"\nrings = 20\nsectors = 60\ncandidates = 10"),
            "Scan Context (20 rings × 60 sectors, ring-key prefilter of 10, every rotation)"
        );
        assert_eq!(
            words("kind = \"evidence-grid\""),
            "evidence-grid library, ternary F"
        );
        assert_eq!(
            words("kind = \"evidence-grid\"\nmetric = \"moravec-blackwell\""),
            "evidence-grid library, Moravec/Blackwell"
        );
        assert_eq!(
            words("kind = \"evidence-grid\"\nrotation_window_deg = 10"),
            "evidence-grid library, ternary F, rotation search ±10° in steps of 1°"
        );
        assert_eq!(
            words("kind = \"fft-correlation\"\ntau = 0.5"),
            "ternary F by FFT correlation (τ = 0.5)"
        );
        assert_eq!(
            words("kind = \"elden\"\nbearing_bins = 16"),
            "ELDEN-style means and variances (16 bearing bins)"
        );
    }
}
