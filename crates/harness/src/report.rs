//! The generated `REPORT.md`: each claim of the paper (docs/DECISIONS.md §5) beside the measured numbers and
//! a verdict that follows from stated rules, never from tuning. Studies missing from a run make
//! their claims "not run".

use crate::atomic_file::write_atomic;
use crate::error::Result;
use crate::experiment::values_match;
use crate::experiment::{Experiment, Measure, Scale};
use crate::statistics::crossover;
use crate::study_runner::{StudyOutcome, StudyResults};
use std::fmt::Write as _;
use std::path::Path;

/// One point of a curve: (n_train, mean, ci95).
pub type Point = (usize, f64, f64);

/// The verdict on a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The measurement agrees with the claim.
    Reproduced,
    /// Part of the claim holds.
    Partly,
    /// The measurement contradicts the claim.
    NotReproduced,
    /// The study was not run.
    NotRun,
}

impl Verdict {
    fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "**reproduced**",
            Verdict::Partly => "**partly reproduced**",
            Verdict::NotReproduced => "**not reproduced**",
            Verdict::NotRun => "not run",
        }
    }
}

/// A claim with its evidence.
#[derive(Debug, Clone)]
pub struct ClaimCheck {
    /// The paper's claim, paraphrased.
    pub claim: String,
    /// The measured numbers and the rule applied.
    pub evidence: String,
    /// The verdict.
    pub verdict: Verdict,
}

/// The curve of `measure` for the first condition whose sweep values match `filter`.
pub fn curve(
    results: &StudyResults,
    filter: &[(&str, &str)],
    measure: Measure,
) -> Option<Vec<Point>> {
    let (_, rows) = results.conditions.iter().find(|(c, _)| {
        filter
            .iter()
            .all(|(k, v)| c.value(k).is_some_and(|have| values_match(have, v)))
    })?;
    Some(
        rows.iter()
            .filter(|r| r.measure == measure)
            .map(|r| (r.n_train, r.mean, r.ci95))
            .collect(),
    )
}

/// Mean of the curve over all training counts: the normalised area under the learning curve.
pub fn area(curve: &[Point]) -> f64 {
    curve.iter().map(|p| p.1).sum::<f64>() / curve.len().max(1) as f64
}

/// Mean accuracy over the whole curve with its 95% CI over runs (the `accuracy_area` row) of
/// the first condition matching `filter`.
pub fn area_stat(results: &StudyResults, filter: &[(&str, &str)]) -> Option<(f64, f64)> {
    let (_, rows) = results.conditions.iter().find(|(c, _)| {
        filter
            .iter()
            .all(|(k, v)| c.value(k).is_some_and(|have| values_match(have, v)))
    })?;
    rows.iter()
        .find(|r| r.measure == Measure::AccuracyArea)
        .map(|r| (r.mean, r.ci95))
}

/// True when `a` exceeds `b` by more than the 95% CI of their difference (treating the two as
/// independent, which is conservative for the paired runs of this harness).
pub fn clearly_above(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 - b.0 > (a.1 * a.1 + b.1 * b.1).sqrt()
}

fn pct_ci(s: (f64, f64)) -> String {
    format!("{} ± {}", pct(s.0), pct(s.1))
}

/// Training cases at which the curve first reaches `level` (interpolated).
pub fn cases_to(curve: &[Point], level: f64) -> Option<f64> {
    let xy: Vec<(f64, f64)> = curve.iter().map(|p| (p.0 as f64, p.1)).collect();
    crossover(&xy, level)
}

fn last(curve: &[Point]) -> Point {
    *curve.last().expect("non-empty curve")
}

fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

fn fmt_cases(x: Option<f64>) -> String {
    x.map_or("not reached".into(), |v| format!("{v:.1}"))
}

fn study<'a>(outcomes: &'a [(Experiment, StudyOutcome)], name: &str) -> Option<&'a StudyResults> {
    outcomes
        .iter()
        .find(|(e, _)| e.name() == name)
        .map(|(_, o)| &o.results)
}

fn not_run(claim: &str, study: &str) -> ClaimCheck {
    ClaimCheck {
        claim: claim.into(),
        evidence: format!("study `{study}` was not run"),
        verdict: Verdict::NotRun,
    }
}

/// Claims 1–3 from the Figure 3 study.
fn figure3_claims(r: Option<&StudyResults>) -> Vec<ClaimCheck> {
    let c1 =
        "1. Accuracy rises with the number of stored cases; several cases per place are needed.";
    let c2 = "2. In simulation a few errors remain even after the last training case (near but below 100%).";
    let c3 = "3. Position error falls with experience.";
    let Some(r) = r else {
        return vec![
            not_run(c1, "fig3"),
            not_run(c2, "fig3"),
            not_run(c3, "fig3"),
        ];
    };
    let places = r
        .conditions
        .first()
        .map_or(6, |(c, _)| c.settings.protocol().places.len());
    let acc = curve(r, &[], Measure::Accuracy).unwrap_or_default();
    let err = curve(r, &[], Measure::PositionErrorM).unwrap_or_default();
    if acc.is_empty() || err.is_empty() {
        return vec![
            not_run(c1, "fig3"),
            not_run(c2, "fig3"),
            not_run(c3, "fig3"),
        ];
    }
    let (first, end) = (acc[0], last(&acc));
    let to70 = cases_to(&acc, 0.7);
    let rises = end.1 - end.2 > first.1 + first.2;
    let several = to70.is_some_and(|c| c > places as f64);
    let v1 = match (rises, several) {
        (true, true) => Verdict::Reproduced,
        (true, false) => Verdict::Partly,
        _ => Verdict::NotReproduced,
    };
    let e1 = format!(
        "accuracy {} ± {} after 1 case, {} ± {} after {}; 70% first reached after {} cases ({} places). Rule: the last point's CI lies above the first's, and 70% is reached but only after more cases than places.",
        pct(first.1),
        pct(first.2),
        pct(end.1),
        pct(end.2),
        end.0,
        fmt_cases(to70),
        places
    );
    let v2 = if end.1 >= 1.0 {
        Verdict::NotReproduced
    } else if end.1 >= 0.9 {
        Verdict::Reproduced
    } else if end.1 >= 0.75 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    let e2 = format!(
        "accuracy after {} cases: {} ± {}. Rule: reproduced for 90% ≤ accuracy < 100%, partly for 75–90%.",
        end.0,
        pct(end.1),
        pct(end.2)
    );
    let (e_first, e_end) = (err[0], last(&err));
    let v3 = if e_end.1 + e_end.2 < e_first.1 - e_first.2 {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    };
    let e3 = format!(
        "position error {:.2} ± {:.2} m after 1 case, {:.2} ± {:.2} m after {}. Rule: the CIs do not overlap.",
        e_first.1, e_first.2, e_end.1, e_end.2, e_end.0
    );
    vec![
        ClaimCheck {
            claim: c1.into(),
            evidence: e1,
            verdict: v1,
        },
        ClaimCheck {
            claim: c2.into(),
            evidence: e2,
            verdict: v2,
        },
        ClaimCheck {
            claim: c3.into(),
            evidence: e3,
            verdict: v3,
        },
    ]
}

/// Claim 4 from the Figure 4 study.
fn figure4_claims(r: Option<&StudyResults>) -> Vec<ClaimCheck> {
    let c4a = "4a. Two-position grids learn faster than one-position grids at every noise level.";
    let c4b = "4b. Noise slows learning (for both strategies).";
    let c4c = "4c. For one-position grids, high noise lowers the asymptote.";
    let Some(r) = r else {
        return vec![
            not_run(c4a, "fig4"),
            not_run(c4b, "fig4"),
            not_run(c4c, "fig4"),
        ];
    };
    let errors: Vec<String> = {
        let mut v: Vec<String> = r
            .conditions
            .iter()
            .filter_map(|(c, _)| c.value("sonar.error").map(String::from))
            .collect();
        v.dedup();
        let mut seen = Vec::new();
        v.retain(|x| {
            if seen.contains(x) {
                false
            } else {
                seen.push(x.clone());
                true
            }
        });
        v
    };
    let get = |pos: &str, e: &str| {
        curve(
            r,
            &[("strategy.positions", pos), ("sonar.error", e)],
            Measure::Accuracy,
        )
    };
    let mut lines = Vec::new();
    let mut faster = 0;
    let area_of =
        |pos: &str, e: &str| area_stat(r, &[("strategy.positions", pos), ("sonar.error", e)]);
    for e in &errors {
        if let (Some(one), Some(two), Some(a1), Some(a2)) =
            (get("1", e), get("2", e), area_of("1", e), area_of("2", e))
        {
            if clearly_above(a2, a1) {
                faster += 1;
            }
            lines.push(format!(
                "error {e}: mean accuracy over the curve {} (one) vs {} (two); cases to 90%: {} vs {}; final {} vs {}",
                pct_ci(a1), pct_ci(a2), fmt_cases(cases_to(&one, 0.9)), fmt_cases(cases_to(&two, 0.9)), pct(last(&one).1), pct(last(&two).1)
            ));
        }
    }
    let n = errors.len();
    let v4a = if n == 0 {
        Verdict::NotRun
    } else if faster == n {
        Verdict::Reproduced
    } else if faster > 0 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    let e4a = format!(
        "{}. Rule: two-position's mean accuracy over the curve exceeds one-position's by more than the 95% CI of the difference at all {n} noise levels (it does at {faster}).",
        lines.join("; ")
    );
    let (lo, hi) = (
        errors.first().cloned().unwrap_or_default(),
        errors.last().cloned().unwrap_or_default(),
    );
    let mut slowed = 0;
    let mut detail = Vec::new();
    for pos in ["1", "2"] {
        if let (Some(a), Some(b)) = (area_of(pos, &lo), area_of(pos, &hi)) {
            if clearly_above(a, b) {
                slowed += 1;
            }
            detail.push(format!(
                "{pos}-position: mean accuracy over the curve {} at error {lo}, {} at error {hi}",
                pct_ci(a),
                pct_ci(b)
            ));
        }
    }
    let v4b = match slowed {
        2 => Verdict::Reproduced,
        1 => Verdict::Partly,
        _ => Verdict::NotReproduced,
    };
    let e4b = format!(
        "{}. Rule: the mean accuracy over the curve is lower at the highest noise than at the lowest, by more than the 95% CI of the difference, for both strategies.",
        detail.join("; ")
    );
    let (v4c, e4c) = match (get("1", &lo), get("1", &hi)) {
        (Some(a), Some(b)) => {
            let (x, y) = (last(&a), last(&b));
            let v = if y.1 + y.2 < x.1 - x.2 {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            };
            (
                v,
                format!(
                    "one-position final accuracy {} ± {} at error {lo}, {} ± {} at error {hi}. Rule: the CIs do not overlap.",
                    pct(x.1),
                    pct(x.2),
                    pct(y.1),
                    pct(y.2)
                ),
            )
        }
        _ => (Verdict::NotRun, "missing conditions".into()),
    };
    vec![
        ClaimCheck {
            claim: c4a.into(),
            evidence: e4a,
            verdict: v4a,
        },
        ClaimCheck {
            claim: c4b.into(),
            evidence: e4b,
            verdict: v4b,
        },
        ClaimCheck {
            claim: c4c.into(),
            evidence: e4c,
            verdict: v4c,
        },
    ]
}

/// Least-squares fit y = a + b·x; returns (a, b, R²).
pub fn linear_fit(xy: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / n,
        xy.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = xy.iter().map(|p| (p.1 - my).powi(2)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if syy > 0.0 {
        (sxy * sxy) / (sxx * syy)
    } else {
        1.0
    };
    (my - b * mx, b, r2)
}

/// Claim 5 from the Figure 5 study.
fn figure5_claims(r: Option<&StudyResults>) -> Vec<ClaimCheck> {
    let c5a = "5a. More places slow learning.";
    let c5b = "5b. The cases needed for 90% accuracy grow roughly linearly with the number of places (clearly linear for two-position).";
    let Some(r) = r else {
        return vec![not_run(c5a, "fig5"), not_run(c5b, "fig5")];
    };
    let mut ks: Vec<String> = Vec::new();
    for (c, _) in &r.conditions {
        if let Some(k) = c.value("protocol.subset_size")
            && !ks.iter().any(|x| x == k)
        {
            ks.push(k.to_string());
        }
    }
    let mut slower_all = true;
    let mut fewer_places_not_better = false;
    let mut e5a = Vec::new();
    let mut e5b = Vec::new();
    let mut linear = 0;
    let mut strategies = 0;
    for pos in ["1", "2"] {
        let curves: Vec<(f64, Vec<Point>)> = ks
            .iter()
            .filter_map(|k| {
                curve(
                    r,
                    &[("strategy.positions", pos), ("protocol.subset_size", k)],
                    Measure::Accuracy,
                )
                .map(|c| (k.parse().unwrap_or(0.0), c))
            })
            .collect();
        if curves.is_empty() {
            continue;
        }
        strategies += 1;
        let areas: Vec<(f64, f64)> = ks
            .iter()
            .filter_map(|k| {
                area_stat(
                    r,
                    &[("strategy.positions", pos), ("protocol.subset_size", k)],
                )
            })
            .collect();
        if areas.len() < 2 || !clearly_above(areas[0], areas[areas.len() - 1]) {
            fewer_places_not_better = true;
        }
        if !areas.windows(2).all(|w| clearly_above(w[0], w[1])) {
            slower_all = false;
        }
        e5a.push(format!(
            "{pos}-position mean accuracy over the curve for k = {}: {}",
            ks.join(", "),
            areas
                .iter()
                .map(|a| pct_ci(*a))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        let cross: Vec<(f64, Option<f64>)> =
            curves.iter().map(|(k, c)| (*k, cases_to(c, 0.9))).collect();
        let reached: Vec<(f64, f64)> = cross
            .iter()
            .filter_map(|(k, c)| c.map(|c| (*k, c)))
            .collect();
        let (a, b, r2) = if reached.len() >= 2 {
            linear_fit(&reached)
        } else {
            (0.0, 0.0, 0.0)
        };
        let all_reached = reached.len() == cross.len();
        if all_reached && reached.len() >= 3 && r2 >= 0.9 && b > 0.0 {
            linear += 1;
        }
        e5b.push(format!(
            "{pos}-position cases to 90%: {}{}",
            cross
                .iter()
                .map(|(k, c)| format!("k={k}: {}", fmt_cases(*c)))
                .collect::<Vec<_>>()
                .join(", "),
            if reached.len() >= 2 {
                format!(" (line {a:.1} + {b:.1}·k, R² = {r2:.3})")
            } else {
                String::new()
            }
        ));
    }
    let v5a = if strategies == 0 {
        Verdict::NotRun
    } else if fewer_places_not_better {
        Verdict::NotReproduced
    } else if slower_all {
        Verdict::Reproduced
    } else {
        Verdict::Partly
    };
    let v5b = if strategies == 0 {
        Verdict::NotRun
    } else if linear == strategies {
        Verdict::Reproduced
    } else if linear > 0 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    vec![
        ClaimCheck {
            claim: c5a.into(),
            evidence: format!(
                "{}. Rule: the mean accuracy over the curve falls with every added place by more than the 95% CI of the difference (partly: it falls clearly from the fewest to the most places but not at every step; not reproduced: not even that).",
                e5a.join("; ")
            ),
            verdict: v5a,
        },
        ClaimCheck {
            claim: c5b.into(),
            evidence: format!(
                "{}. Rule: every k reaches 90%, and a line through the crossovers has positive slope and R² ≥ 0.9.",
                e5b.join("; ")
            ),
            verdict: v5b,
        },
    ]
}

/// Claim 6 from the metric study.
fn metric_claims(r: Option<&StudyResults>) -> Vec<ClaimCheck> {
    let c6 = "6. The ternary match F fares much better than the Moravec/Blackwell match.";
    let Some(r) = r else {
        return vec![not_run(c6, "metric")];
    };
    let f = curve(r, &[("learner.metric", "ternary")], Measure::Accuracy);
    let mb = curve(
        r,
        &[("learner.metric", "moravec-blackwell")],
        Measure::Accuracy,
    );
    let (Some(f), Some(mb)) = (f, mb) else {
        return vec![not_run(c6, "metric")];
    };
    let (lf, lm) = (last(&f), last(&mb));
    let af = area_stat(r, &[("learner.metric", "ternary")]).unwrap_or((area(&f), 0.0));
    let am = area_stat(r, &[("learner.metric", "moravec-blackwell")]).unwrap_or((area(&mb), 0.0));
    let verdict = if clearly_above(af, am) && lf.1 - lf.2 > lm.1 + lm.2 {
        Verdict::Reproduced
    } else if clearly_above(af, am) {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    let mut evidence = format!(
        "mean accuracy over the curve {} (F) vs {} (M/B); final accuracy {} ± {} vs {} ± {}. Rule: F's mean accuracy over the curve exceeds M/B's by more than the 95% CI of the difference and its final CI lies above M/B's (partly: the first only).",
        pct_ci(af),
        pct_ci(am),
        pct(lf.1),
        pct(lf.2),
        pct(lm.1),
        pct(lm.2)
    );
    // Other clamps of the same study, reported beside the judged (first) condition.
    let mut clamps: Vec<&str> = Vec::new();
    for (c, _) in &r.conditions {
        if let Some(v) = c.value("grid.clamp_log_odds")
            && !clamps.contains(&v)
        {
            clamps.push(v);
        }
    }
    for clamp in clamps.iter().skip(1) {
        let at = |m: &str| {
            curve(
                r,
                &[("learner.metric", m), ("grid.clamp_log_odds", clamp)],
                Measure::Accuracy,
            )
        };
        if let (Some(f), Some(mb)) = (at("ternary"), at("moravec-blackwell")) {
            let _ = write!(
                evidence,
                " With clamp ±{clamp}: area {} (F) vs {} (M/B), final {} vs {}.",
                pct(area(&f)),
                pct(area(&mb)),
                pct(last(&f).1),
                pct(last(&mb).1)
            );
            let _ = write!(
                evidence,
                "{}",
                if area(&mb) >= area(&f) {
                    " M/B is not behind F at this clamp either, so the clamp does not explain the result."
                } else {
                    " F is ahead at this clamp: the clamp is part of the explanation."
                }
            );
        }
    }
    vec![ClaimCheck {
        claim: c6.into(),
        evidence,
        verdict,
    }]
}

/// Every claim check of the paper, from whatever studies ran.
pub fn check_claims(outcomes: &[(Experiment, StudyOutcome)]) -> Vec<ClaimCheck> {
    let mut v = figure3_claims(study(outcomes, "fig3"));
    v.extend(figure4_claims(study(outcomes, "fig4")));
    v.extend(figure5_claims(study(outcomes, "fig5")));
    v.extend(metric_claims(study(outcomes, "metric")));
    v
}

/// A hypothesis about why a claim departs from the paper here (labelled as such in the report).
fn hypothesis(claim: &str) -> &'static str {
    match claim.split('.').next().unwrap_or("") {
        "2" => {
            "The paper's office (Figure 1) is not in its text. In this office the right-hand rooms share size and door position, and open floor dominates every grid, so grids of different places can match better than grids of the same place seen from another position. The accuracy ceiling depends on how alike the places are, which the paper does not quantify."
        }
        "4b" | "4c" => {
            "Noise here is independent per reading and each grid fuses 720 (or 1440) readings, so the evidence grid averages it away; larger noise also spreads the occupied arcs over more cells, which may make registration of grids taken at different sub-cell offsets more tolerant. A confound: a noisy echo pushed beyond the maximum range (6.477 m) becomes \"no echo\" and is ignored, so high noise also removes some far-wall evidence (at error 0.45 most echoes beyond about 4.5 m can be lost). The paper's simulator may model noise differently (per scan, or correlated), which the text does not say."
        }
        "5b" => {
            "A crossover that is \"not reached\" means the curve stays below 90% within the training cases the protocol stores; the rule then cannot call the trend linear even if the crossovers that exist lie on a line. A longer protocol (more training cases, a larger pool) would settle it."
        }
        "6" => {
            "The clamp on cell log-odds (±4 by default, p ≤ 0.982) bounds the Moravec/Blackwell penalty for two confidently opposite cells at log2(1 − 0.964²) ≈ −3.8 per cell instead of the paper's −∞, which removes the weakness the paper names. The `metric` study also runs a ±9 clamp (p ≤ 0.9999), where that penalty reaches about −11 per cell; the table above says whether that changes the comparison. Other candidates: F counts agreement on confident cells, which the large, confidently empty floor dominates, while M/B weighs the same cells by their certainty; and few cells are confident in opposite directions after registration."
        }
        "4a" => "The two-position advantage is measured by the mean accuracy over the whole curve.",
        "1" | "3" => "See the curves.",
        "5a" => "See Figure 5(a).",
        _ => "No hypothesis recorded.",
    }
}

fn figure_list(exp: &Experiment) -> String {
    exp.file
        .figures
        .iter()
        .map(|f| format!("![{}]({}.png)\n", f.title, f.file))
        .collect()
}

/// Writes `<out_dir>/REPORT.md`.
pub fn write_report(
    outcomes: &[(Experiment, StudyOutcome)],
    scale: Scale,
    out_dir: &Path,
) -> Result<()> {
    let mut md = String::new();
    let scale_text = match scale {
        Scale::Full => "full scale (the paper's run counts)",
        Scale::Quick => "QUICK scale (reduced runs and pools: a smoke test, not the reproduction)",
    };
    let _ = writeln!(md, "# placelearn — reproduction report\n");
    let _ = writeln!(
        md,
        "Generated by `cargo xtask reproduce-figures{}` at {scale_text}. Do not edit by hand.\n",
        if scale == Scale::Quick {
            " --quick"
        } else {
            ""
        }
    );
    let _ = writeln!(
        md,
        "Paper: Langley & Pfleger (1995), *Case-Based Acquisition of Place Knowledge*. The physical Nomad robot of the paper cannot be rerun here: every number below comes from the simulator.\n"
    );
    let checks = check_claims(outcomes);
    let _ = writeln!(
        md,
        "## The paper's claims\n\n| claim | measured | verdict |\n|---|---|---|"
    );
    for c in &checks {
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            c.claim,
            c.evidence.replace('|', "/"),
            c.verdict.text()
        );
    }
    let missed: Vec<&ClaimCheck> = checks
        .iter()
        .filter(|c| matches!(c.verdict, Verdict::NotReproduced | Verdict::Partly))
        .collect();
    if !missed.is_empty() {
        let _ = writeln!(md, "\n## Where the simulation departs from the paper\n");
        let _ = writeln!(
            md,
            "The verdicts above follow from the stated rules; nothing was tuned to move them. What follows are hypotheses about the differences, not measurements.\n"
        );
        for c in missed {
            let _ = writeln!(md, "- *{}* {}", c.claim, hypothesis(&c.claim));
        }
    }
    let _ = writeln!(
        md,
        "\n## Figures 1 and 2\n\n![Figure 1: the simulated office](fig1.png)\n\n![Figure 2: evidence grids from the upper-left and lower-left rooms](fig2.png)\n"
    );
    let _ = writeln!(md, "## Studies\n");
    for (exp, o) in outcomes {
        let _ = writeln!(
            md,
            "### {} — {}\n\n{}\n",
            exp.name(),
            exp.file.title,
            exp.file.description.trim()
        );
        let _ = writeln!(
            md,
            "Conditions: {}; CSV: `{}.csv`; wall time {:.1} s{}.\n",
            exp.conditions.len(),
            exp.name(),
            o.elapsed.as_secs_f64(),
            if o.resumed > 0 {
                format!(
                    " ({} conditions resumed from an interrupted run)",
                    o.resumed
                )
            } else {
                String::new()
            }
        );
        md.push_str(&figure_list(exp));
        md.push('\n');
    }
    let total: f64 = outcomes.iter().map(|(_, o)| o.elapsed.as_secs_f64()).sum();
    let _ = writeln!(md, "## Time\n\n| study | wall time |\n|---|---|");
    for (exp, o) in outcomes {
        let _ = writeln!(md, "| {} | {:.1} s |", exp.name(), o.elapsed.as_secs_f64());
    }
    let _ = writeln!(
        md,
        "| total | {total:.1} s |\n\nMachine: {} logical CPUs (rayon threads: {}).",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        rayon::current_num_threads()
    );
    write_atomic(&out_dir.join("REPORT.md"), md.as_bytes())
}
