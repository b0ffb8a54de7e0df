//! The report's section "What sets the cases a place needs": for every study that records
//! coverage (`protocol.coverage`), per number of places the area of a place, the cases per place
//! and per m² to 90%, how close the nearest same-place case lies, how accurate the test grids
//! with a close case are, and the score margin; then what the numbers decide — area or
//! look-alikes — with claim 5c's rule applied to places of fixed extent.

use crate::claims::Verdict;
use crate::claims::rules::{pct, points, points_short};
use crate::experiment::file::{Condition, Experiment};
use crate::protocol::measure::Measure;
use crate::protocol::rows::{CurveRow, cases_to, curve, dataset_values};
use crate::protocol::{Estimate, PairedDifference, cases_per_m2, place_area_m2};
use crate::report::coverage_model::{
    Terms, capped_conditions, coverage_conditions, fit_on, prediction_rows,
};
use crate::report::evidence::cases_per_place_judgement;
use crate::report::summary::{contrast_values, pairable};
use crate::study::results::{StudyOutcome, StudyResults};
use std::fmt::Write;

/// The level the section's crossovers are taken at.
const LEVEL: f64 = 0.9;

/// Whether a study records coverage, so that the section has a row of it.
pub(crate) fn records_coverage(results: &StudyResults) -> bool {
    !coverage_conditions(results).is_empty()
}

/// Whether a study's coverage conditions differ in their number of places (a scaling study),
/// rather than in the world at one number of places.
fn places_vary(results: &StudyResults) -> bool {
    let conditions = coverage_conditions(results);
    let k = |i: usize| conditions[i].0.settings.protocol().places_per_run();
    !conditions.is_empty() && k(0) != k(conditions.len() - 1)
}

/// A contrast's two conditions' mean `measure` and their paired difference, compactly:
/// `59.7% → 43.5% | +16.2 ± 4.8 (8 of 8 higher)`, or `None` when they cannot be paired.
fn compact_contrast(
    exp: &Experiment,
    results: &StudyResults,
    spec: &crate::experiment::file::ContrastSpec,
    measure: Measure,
) -> Option<String> {
    let a = contrast_values(exp, results, &spec.a, measure);
    let b = contrast_values(exp, results, &spec.b, measure);
    pairable(&a, &b).then(|| {
        let d = PairedDifference::of(&a, &b);
        format!(
            "{} → {} | {} ({} of {} higher)",
            pct(Estimate::of(&a).mean),
            pct(Estimate::of(&b).mean),
            points_short(&d),
            d.positive,
            d.estimate.n
        )
    })
}

/// For a study at one number of places whose contrasts compare distinctiveness
/// (`loo_accuracy`): a table row per such contrast, what making its factor alike (`a` as
/// drawn, `b` alike) does to distinctiveness and to accuracy after the last case, paired by
/// dataset. Empty for any other study.
fn likeness_rows(exp: &Experiment, results: &StudyResults) -> Vec<String> {
    if places_vary(results) {
        return Vec::new();
    }
    exp.file
        .contrasts
        .iter()
        .filter(|c| c.measure == Measure::LooAccuracy)
        .filter_map(|c| {
            Some(format!(
                "| {} | {} | {} |",
                c.name,
                compact_contrast(exp, results, c, Measure::LooAccuracy)?,
                compact_contrast(exp, results, c, Measure::Accuracy)?
            ))
        })
        .collect()
}

/// The sweep key of the paper's first open factor, grid resolution.
const CELL_SIZE_KEY: &str = "grid.cell_m";

/// For a study that sweeps the cell size: each of its contrasts, compactly, in its own
/// measure; `None` for any other study.
fn resolution_line(exp: &Experiment, results: &StudyResults) -> Option<String> {
    if !exp.sweep_keys().iter().any(|k| k == CELL_SIZE_KEY) {
        return None;
    }
    let parts: Vec<String> = exp
        .file
        .contrasts
        .iter()
        .filter_map(|c| {
            let cell = compact_contrast(exp, results, c, c.measure)?
                .replace(" | ", ": ")
                .replacen(" (", " points (", 1);
            Some(format!("{} {cell}", c.name))
        })
        .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "*{}* ({}): {}",
            exp.file.title,
            match exp.file.contrasts.first().map(|c| c.measure) {
                Some(Measure::AccuracyArea) => "mean accuracy over the curve",
                _ => "accuracy after the last case",
            },
            parts.join("; ")
        )
    })
}

/// Whether the section cites a study's contrasts itself (a study of what makes rooms alike), so
/// that *Beyond the paper* need not repeat them.
pub(crate) fn cites_in_section(exp: &Experiment, results: &StudyResults) -> bool {
    !exp.file.predicts
        && ((records_coverage(results) && !likeness_rows(exp, results).is_empty())
            || resolution_line(exp, results).is_some())
}

/// Whether a study's places have one fixed extent (`protocol.place_radius_m`).
fn has_fixed_extent(results: &StudyResults) -> bool {
    results
        .conditions
        .iter()
        .any(|(c, _)| c.settings.protocol().place_radius_m.is_some())
}

/// The pooled value of `measure` after the condition's last case.
fn last(c: &Condition, rows: &[CurveRow], measure: Measure) -> Option<f64> {
    let n = c.settings.protocol().n_train;
    rows.iter()
        .find(|r| r.dataset.is_none() && r.measure == measure && r.n_train == n)
        .map(|r| r.mean)
}

/// Per-dataset accuracy of the test grids whose nearest same-place case lies within 0.5 m,
/// after the last case.
fn close_accuracy(c: &Condition, rows: &[CurveRow]) -> Vec<(usize, f64)> {
    dataset_values(
        rows,
        Measure::AccuracyNearest(0),
        c.settings.protocol().n_train,
    )
}

/// `x` to `digits` decimals, or "—".
fn number(x: Option<f64>, digits: usize) -> String {
    x.map_or("—".into(), |x| format!("{x:.digits$}"))
}

/// Table rows of one study: its fewest, middle and most places.
fn table_rows(exp: &Experiment, results: &StudyResults) -> Vec<String> {
    let conditions = coverage_conditions(results);
    // The fewest, the middle and the most places: the page stays short; STUDIES.md has all.
    let shown = [0, conditions.len() / 2, conditions.len().saturating_sub(1)];
    conditions
        .into_iter()
        .enumerate()
        .filter(|(i, _)| shown.contains(i))
        .map(|(_, (c, rows))| {
            let k = c.settings.protocol().places_per_run();
            let cases = cases_to(&curve(rows, Measure::Accuracy), LEVEL);
            format!(
                "| {} | {k} | {} | {} | {} | {} | {} | {} |",
                exp.file.title,
                number(place_area_m2(rows), 1),
                cases.map_or("not reached".into(), |n| format!("{:.1}", n / k as f64)),
                number(cases.and_then(|n| cases_per_m2(rows, n, k)), 2),
                number(last(c, rows, Measure::CoverageM), 2),
                last(c, rows, Measure::AccuracyNearest(0)).map_or("—".into(), pct),
                number(last(c, rows, Measure::Margin), 0),
            )
        })
        .collect()
}

/// Whether test grids with a same-place case within 0.5 m lose accuracy as places are added:
/// the fewest against the most places, paired by dataset.
fn close_case_line(exp: &Experiment, results: &StudyResults) -> Option<(String, PairedDifference)> {
    let conditions = coverage_conditions(results);
    let (few, many) = (conditions.first()?, conditions.last()?);
    let (kf, km) = (
        few.0.settings.protocol().places_per_run(),
        many.0.settings.protocol().places_per_run(),
    );
    if kf == km {
        return None;
    }
    let diff = paired(
        &close_accuracy(few.0, few.1),
        &close_accuracy(many.0, many.1),
    );
    let line = format!(
        "*{}*: with the nearest same-place case within 0.5 m, accuracy is {} at {kf} places and {} at {km}: {:+.1} ± {:.1} points ({kf} − {km}), higher in {} of {} datasets",
        exp.file.title,
        last(few.0, few.1, Measure::AccuracyNearest(0)).map_or("—".into(), pct),
        last(many.0, many.1, Measure::AccuracyNearest(0)).map_or("—".into(), pct),
        100.0 * diff.estimate.mean,
        100.0 * diff.estimate.ci95,
        diff.positive,
        diff.estimate.n,
    );
    Some((line, diff))
}

/// Whether two studies draw their datasets in the same worlds (the same file, or the same
/// generated buildings).
fn same_worlds(a: &Experiment, b: &Experiment) -> bool {
    a.environment.identity(a.file.seed, 0) == b.environment.identity(b.file.seed, 0)
}

/// At the fewest places, accuracy with room-sized places against 1 m discs in the same worlds,
/// paired by dataset: how much of the ceiling at small k the extent of a place explains.
fn extent_line(
    rooms: (&Experiment, &StudyResults),
    discs: (&Experiment, &StudyResults),
) -> Option<String> {
    let (r, d) = (coverage_conditions(rooms.1), coverage_conditions(discs.1));
    let (few_r, few_d) = (r.first()?, d.first()?);
    let k = few_r.0.settings.protocol().places_per_run();
    if few_d.0.settings.protocol().places_per_run() != k {
        return None;
    }
    let (a, b) = (final_accuracy(*few_d), final_accuracy(*few_r));
    if a.len() != b.len() || a.iter().zip(&b).any(|(x, y)| x.0 != y.0) {
        return None;
    }
    let diff = paired(&a, &b);
    Some(format!(
        "*{}* at {k} places: places of {} m² (nearest same-place case {} m away) reach {} after the last case; cut to 1 m discs ({} m², {} m) in the same worlds, {}: {:+.1} ± {:.1} points, higher in {} of {} datasets",
        rooms.0.file.title,
        number(place_area_m2(few_r.1), 1),
        number(last(few_r.0, few_r.1, Measure::CoverageM), 2),
        last(few_r.0, few_r.1, Measure::Accuracy).map_or("—".into(), pct),
        number(place_area_m2(few_d.1), 1),
        number(last(few_d.0, few_d.1, Measure::CoverageM), 2),
        last(few_d.0, few_d.1, Measure::Accuracy).map_or("—".into(), pct),
        100.0 * diff.estimate.mean,
        100.0 * diff.estimate.ci95,
        diff.positive,
        diff.estimate.n,
    ))
}

/// Per-dataset accuracy after a condition's last case.
fn final_accuracy((c, rows): (&Condition, &[CurveRow])) -> Vec<(usize, f64)> {
    dataset_values(rows, Measure::Accuracy, c.settings.protocol().n_train)
}

/// The paired difference `a − b` over the datasets both have.
fn paired(a: &[(usize, f64)], b: &[(usize, f64)]) -> PairedDifference {
    let (x, y): (Vec<f64>, Vec<f64>) = a
        .iter()
        .filter_map(|(d, x)| b.iter().find(|(e, _)| e == d).map(|(_, y)| (*x, *y)))
        .unzip();
    PairedDifference::of(&x, &y)
}

/// The control that holds the competing cases fixed (`protocol.competing_cases`): its fall in
/// accuracy from the fewest to the most places, and at the most places what the cap is worth
/// against the same worlds' uncapped study (`uncapped`, the same datasets and partitions).
/// Returns the line and the capped fall (few − many).
fn capped_line(
    capped: (&Experiment, &StudyResults),
    uncapped: &[(&Experiment, &StudyResults)],
) -> Option<(String, PairedDifference)> {
    let conditions = capped_conditions(capped.1);
    let (few, many) = (*conditions.first()?, *conditions.last()?);
    let k = |c: &Condition| c.settings.protocol().places_per_run();
    let (kf, km) = (k(few.0), k(many.0));
    let cap = many.0.settings.protocol().competing_cases?;
    let fall = paired(&final_accuracy(few), &final_accuracy(many));
    let mut line = format!(
        "*{}*: each test grid against every stored case of its own place and the first {cap} of other places: accuracy after the last case {} at {kf} places and {} at {km}: {} ({kf} − {km})",
        capped.0.file.title,
        last(few.0, few.1, Measure::Accuracy).map_or("—".into(), pct),
        last(many.0, many.1, Measure::Accuracy).map_or("—".into(), pct),
        points(&fall),
    );
    let same = uncapped.iter().find_map(|(e, r)| {
        let c = coverage_conditions(r)
            .into_iter()
            .find(|(c, _)| k(c) == km)?;
        (same_worlds(e, capped.0)
            && c.0.settings.protocol().place_shape_bits()
                == many.0.settings.protocol().place_shape_bits())
        .then_some((*e, c))
    });
    if let Some((e, plain)) = same {
        let _ = write!(
            line,
            "; every case competing, in the same worlds and partitions (*{}*), {} at {km} places: the cap is worth {}",
            e.file.title,
            last(plain.0, plain.1, Measure::Accuracy).map_or("—".into(), pct),
            points(&paired(&final_accuracy(many), &final_accuracy(plain))),
        );
    }
    Some((line, fall))
}

/// What the section's numbers decide between "a place needs cases in proportion to its area"
/// and "more places bring look-alikes": the area hypothesis alone is rejected when, with the
/// extent held fixed, claim 5c's rule still fails (`fixed`), and test grids with a same-place
/// case within 0.5 m still lose accuracy as places are added (`close`, few − many, clearly
/// positive in every study).
///
/// With the control that holds the competing cases fixed (`capped`, its falls few − many), the
/// decision also says which kind of look-alike it is: the number of stored cases to be fooled
/// by (no clear fall with the cap) or the variety of places (a clear fall remains).
pub(crate) fn decision(
    fixed: &[Verdict],
    close: &[PairedDifference],
    capped: &[PairedDifference],
) -> String {
    let base = area_decision(fixed, close);
    if capped.is_empty() || !base.starts_with("area alone is rejected") {
        return base;
    }
    let control = match capped.iter().any(PairedDifference::clearly_positive) {
        false => {
            "With the competing cases held at a fixed number, accuracy shows no clear fall as places are added (its 95% CI includes 0), and the cap is worth points at the most places (the line above): most of the loss comes from the number of other places' stored cases a test grid can be fooled by, which grows with k at a fixed number of cases per place; a smaller effect of how varied the places are is not excluded by these datasets."
        }
        true => {
            "With the competing cases held at a fixed number, accuracy still falls clearly as places are added: beyond their number, more places bring more varied look-alikes."
        }
    };
    format!("{base} {control}")
}

/// [`decision`] between area and look-alikes, before the control on competing cases.
fn area_decision(fixed: &[Verdict], close: &[PairedDifference]) -> String {
    if fixed.is_empty() || close.is_empty() {
        return "undecided: no study holds the extent of a place fixed and records coverage".into();
    }
    let fixed_fails = fixed.iter().all(|v| *v == Verdict::NotReproduced);
    let close_falls = close.iter().all(PairedDifference::clearly_positive);
    match (fixed_fails, close_falls) {
        (true, true) => "area alone is rejected. With every place the same 1 m disc, and the nearest same-place case as close at every number of places, the cases a place needs still grow with the number of places, and even test grids with a same-place case within 0.5 m are recognised less often among more places. What grows with k is the number of look-alikes a test grid can be confused with, not the area to cover.".into(),
        (false, false) => "the area hypothesis holds: with places of one extent the cases per place stay within the rule's band and close test grids keep their accuracy as places are added.".into(),
        _ => "mixed: holding the extent fixed and holding the distance to the nearest case fixed disagree (see the lines above); neither hypothesis is decided.".into(),
    }
}

/// The section, or nothing when no study records coverage.
pub(crate) fn cases_needed_section(md: &mut String, outcomes: &[(Experiment, StudyOutcome)]) {
    let studies: Vec<&(Experiment, StudyOutcome)> = outcomes
        .iter()
        .filter(|(e, o)| {
            !e.file.predicts && records_coverage(&o.results) && places_vary(&o.results)
        })
        .collect();
    if studies.is_empty() {
        return;
    }
    let _ = writeln!(md, "## What sets the cases a place needs\n");
    let _ = writeln!(
        md,
        "The paper predicts a fixed number of cases per place and leaves open three factors: grid resolution (*Grid resolution* below), the distinctiveness of places (*What makes rooms alike* and the model's D below) and their complexity, the separate grids a place needs, which grows with its area (the table's area and nearest same-place case, and *Area held fixed*). The table has rows for the fewest, the middle and the most places of each study, one-position grids where a study has both, after the last case (8 cases per place); cases to {} on the pooled curve; the nearest same-place case is the mean distance from a test grid to the closest stored case of its own place; the margin is the best own-place score minus the best other-place score.\n",
        pct(LEVEL)
    );
    let _ = writeln!(
        md,
        "| world | places | area of a place (m²) | cases per place to {0} | cases per m² to {0} | nearest same-place case (m) | accuracy, same-place case within 0.5 m | margin |\n|---|---|---|---|---|---|---|---|",
        pct(LEVEL)
    );
    for (exp, o) in &studies {
        for (i, row) in table_rows(exp, &o.results).into_iter().enumerate() {
            let row = match i {
                0 => row,
                _ => row.replacen(&exp.file.title, "″", 1),
            };
            let _ = writeln!(md, "{row}");
        }
    }
    md.push('\n');
    let mut fixed_verdicts = Vec::new();
    let mut close_differences = Vec::new();
    for (exp, o) in &studies {
        if has_fixed_extent(&o.results) {
            let j = cases_per_place_judgement(&o.results);
            fixed_verdicts.push(j.verdict);
            let _ = writeln!(
                md,
                "- **Area held fixed** (*{}*): the prediction (claim 5c's rule) is {} with places of one extent: {}",
                exp.file.title,
                j.verdict.words(),
                j.evidence
            );
        }
    }
    let mut close_lines = Vec::new();
    for (exp, o) in &studies {
        if let Some((line, diff)) = close_case_line(exp, &o.results) {
            close_differences.push(diff);
            close_lines.push(line);
        }
    }
    if !close_lines.is_empty() {
        let _ = writeln!(
            md,
            "- **Look-alikes at fixed coverage**: {}.",
            close_lines.join("; ")
        );
    }
    let mut extent_lines = Vec::new();
    for (discs, od) in studies.iter().filter(|(_, o)| has_fixed_extent(&o.results)) {
        for (rooms, or) in studies
            .iter()
            .filter(|(e, o)| !has_fixed_extent(&o.results) && same_worlds(e, discs))
        {
            if let Some(line) = extent_line((rooms, &or.results), (discs, &od.results)) {
                extent_lines.push(line);
            }
        }
    }
    if !extent_lines.is_empty() {
        let _ = writeln!(
            md,
            "- **Area at the fewest places**: {}.",
            extent_lines.join("; ")
        );
    }
    let plain: Vec<(&Experiment, &StudyResults)> =
        studies.iter().map(|(e, o)| (e, &o.results)).collect();
    let mut capped_falls = Vec::new();
    for (exp, o) in outcomes
        .iter()
        .filter(|(_, o)| !capped_conditions(&o.results).is_empty())
    {
        if let Some((line, fall)) = capped_line((exp, &o.results), &plain) {
            capped_falls.push(fall);
            let _ = writeln!(md, "- **Competing cases held fixed**: {line}.");
        }
    }
    let _ = writeln!(
        md,
        "- **What the numbers decide**: {}\n",
        decision(&fixed_verdicts, &close_differences, &capped_falls)
    );
    likeness_table(md, outcomes);
    for (exp, o) in outcomes.iter().filter(|(e, _)| !e.file.predicts) {
        if let Some(line) = resolution_line(exp, &o.results) {
            let _ = writeln!(
                md,
                "**Grid resolution**, the paper's first open factor (the registration window the same in metres): {line}.\n"
            );
        }
    }
    model_paragraph(md, outcomes);
}

/// What makes two rooms alike: the table of every study that makes one factor of its world
/// alike at a time ([`likeness_rows`]).
fn likeness_table(md: &mut String, outcomes: &[(Experiment, StudyOutcome)]) {
    for (exp, o) in outcomes.iter().filter(|(e, _)| !e.file.predicts) {
        let rows = likeness_rows(exp, &o.results);
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(
            md,
            "**What makes rooms alike** (*{}*; distinctiveness D is the leave-one-out accuracy of the grids; differences in points, as drawn − alike, paired by building):\n\n| factor made alike | D, as drawn → alike | difference | accuracy after the last case | difference |\n|---|---|---|---|---|",
            exp.file.title
        );
        for row in rows {
            let _ = writeln!(md, "{row}");
        }
        md.push('\n');
    }
}

/// The model, fitted without and with distinctiveness, and its test on the worlds it was not
/// fitted on.
fn model_paragraph(md: &mut String, outcomes: &[(Experiment, StudyOutcome)]) {
    let (Some((plain, n)), Some((distinct, nd))) = (
        fit_on(Terms::Coverage, outcomes),
        fit_on(Terms::WithDistinctiveness, outcomes),
    ) else {
        return;
    };
    let b = |m: &crate::report::coverage_model::CoverageModel, i: usize| m.coefficients[i];
    let _ = writeln!(
        md,
        "**A model that predicts.** Fitted on {n} points (every condition and number of cases of the studies above): accuracy = 1/k + (1 − 1/k) · σ({:.2} {:+.2} · ln(cases per m²) {:+.2} · log₂ k). With distinctiveness (each condition's leave-one-out accuracy of its grids, D, computed from the grids alone), on {nd} points: σ({:.2} {:+.2} · ln(cases per m²) {:+.2} · log₂ k {:+.2} · logit D above chance). Tested on worlds they were not fitted on, before they saw them:\n",
        b(&plain, 0),
        b(&plain, 1),
        b(&plain, 2),
        b(&distinct, 0),
        b(&distinct, 1),
        b(&distinct, 2),
        b(&distinct, 3),
    );
    let rows = prediction_rows(&[&plain, &distinct], outcomes);
    if !rows.is_empty() {
        let _ = writeln!(
            md,
            "| world (not fitted) | places | cases per m² after the last case | distinctiveness D | measured | predicted from coverage and k (mean error over the curve, points) | predicted with D (mean error) |\n|---|---|---|---|---|---|---|"
        );
        for row in rows {
            let _ = writeln!(md, "{row}");
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "The model takes D per world and number of places; each place's own accuracy against its own D is drawn in the distinctiveness figures (e.g. [scaling-distinctiveness](scaling-distinctiveness.png)).\n"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_decision_follows_both_tests() {
        let clear = PairedDifference::of(&[0.99, 1.0, 0.98], &[0.9, 0.92, 0.91]);
        let none = PairedDifference::of(&[0.9, 0.95, 0.91], &[0.91, 0.93, 0.92]);
        let not = Verdict::NotReproduced;
        assert!(decision(&[not], &[clear], &[]).starts_with("area alone is rejected"));
        assert!(
            decision(&[Verdict::Reproduced], &[none], &[]).starts_with("the area hypothesis holds")
        );
        assert!(decision(&[not], &[none], &[]).starts_with("mixed"));
        assert!(decision(&[not, Verdict::Partly], &[clear], &[]).starts_with("mixed"));
        assert!(decision(&[], &[clear], &[]).starts_with("undecided"));
        // The control on competing cases names the kind of look-alike, only once area is out.
        let cases = decision(&[not], &[clear], &[none]);
        assert!(cases.starts_with("area alone is rejected") && cases.contains("can be fooled by"));
        let variety = decision(&[not], &[clear], &[clear]);
        assert!(variety.contains("more varied look-alikes"));
        assert!(!decision(&[not], &[none], &[clear]).contains("varied"));
    }
}
