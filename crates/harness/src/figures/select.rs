//! Choosing and naming the conditions a figure plots: the figure's `filter` (by
//! [`Condition::matches`]), the sweep values that tell its lines apart, legend labels and chance
//! levels.

use crate::experiment::file::Condition;
use crate::experiment::words::describe;
use crate::protocol::rows::CurveRow;

/// The sweep values of `c` except those of the `excluded` keys: what tells a line apart.
pub(crate) fn identity(c: &Condition, excluded: &[&str]) -> Vec<(String, String)> {
    c.values
        .iter()
        .filter(|(k, _)| !excluded.contains(&k.as_str()))
        .cloned()
        .collect()
}

/// A legend label in words (see [`describe`]), such as `one position (45 scans), sonar error
/// 0.15`; `None` when there is nothing to tell apart. `scans_per_position` comes from the
/// condition's settings when they are known.
pub(crate) fn label(
    identity: &[(String, String)],
    scans_per_position: Option<usize>,
) -> Option<String> {
    if identity.is_empty() {
        return None;
    }
    Some(
        identity
            .iter()
            .map(|(k, v)| describe(k, v, scans_per_position))
            .collect::<Vec<_>>()
            .join(", "),
    )
}

/// The chance level of a condition: one over the number of places it discriminates.
pub(crate) fn chance(c: &Condition) -> Option<f64> {
    let k = c.settings.protocol().places_per_run();
    (k > 0).then(|| 1.0 / k as f64)
}

/// Distinct values of `levels`, largest first (so that labels stack from the top).
pub(crate) fn distinct_levels(levels: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for l in levels {
        if !out.iter().any(|o| (o - l).abs() < 1e-12) {
            out.push(l);
        }
    }
    out.sort_by(|a, b| b.total_cmp(a));
    out
}

/// A selected condition: its line identity (`(key, value)` pairs), the condition, its rows.
pub(crate) type Selected<'a> = (Vec<(String, String)>, &'a Condition, &'a [CurveRow]);

/// The conditions of `conditions` that pass `filter`, each with its line identity.
pub(crate) fn selected<'a>(
    conditions: &'a [(Condition, Vec<CurveRow>)],
    filter: &toml::Table,
    excluded: &[&str],
) -> Vec<Selected<'a>> {
    conditions
        .iter()
        .filter(|(c, _)| c.matches(filter))
        .map(|(c, rows)| (identity(c, excluded), c, rows.as_slice()))
        .collect()
}
