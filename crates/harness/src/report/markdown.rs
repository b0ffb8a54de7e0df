//! The generated `REPORT.md`, a page a reader takes in at a glance: the verdict counts, the
//! claims table (the paper's figure beside ours, the verdict of the stated rule of
//! [`crate::claims::rules`]), the setup, the statistics, the results by figure in the paper's
//! order, why our results differ, what sets the cases a place needs, places that change, what
//! lies beyond the paper, limitations and how to reproduce.
//! Every study's full table goes to `STUDIES.md` ([`crate::report::studies`]). Both are pure
//! functions of the code, the experiment files and their seeds: wall times go to `timings.csv`
//! instead ([`write_timings`]).

use crate::claims::rules::pct_ci;
use crate::claims::{Claim, ClaimCheck, Judgement, PaperSection, Verdict};
use crate::error::Result;
use crate::experiment::file::{Experiment, Scale, StudyKind};
use crate::files::atomic::write_atomic;
use crate::protocol::measure::Measure;
use crate::report::evidence;
use crate::report::section_table::section_table;
use crate::report::setup::{LIMITATIONS, REPRODUCE, SETUP, STATISTICS};
use crate::report::studies::studies_text;
use crate::report::summary::{contrasts, headline, summarise};
use crate::study::results::StudyOutcome;
use std::fmt::Write as _;
use std::path::Path;

/// Every claim, judged on each study that lists it (`claims = [...]` in its file), in run
/// order (a claim tested in two worlds gets two verdicts), with the studies that explain it as
/// supporting evidence; a claim the project cannot test gets its reason once, and a claim no
/// study of this run lists is "not run".
pub fn check_claims(outcomes: &[(Experiment, StudyOutcome)]) -> Vec<ClaimCheck> {
    Claim::ALL
        .iter()
        .flat_map(|&claim| {
            if let Some(why) = claim.untestable() {
                return vec![ClaimCheck {
                    claim,
                    study: None,
                    judgement: evidence::untestable(why),
                }];
            }
            let supporting: Vec<&crate::study::results::StudyResults> = outcomes
                .iter()
                .filter(|(e, _)| e.file.explains.contains(&claim))
                .map(|(_, o)| &o.results)
                .collect();
            let checks: Vec<ClaimCheck> = outcomes
                .iter()
                .filter(|(e, _)| e.file.claims.contains(&claim))
                .map(|(exp, o)| ClaimCheck {
                    claim,
                    study: Some(exp.name().to_string()),
                    judgement: evidence::judge(claim, &o.results, &supporting),
                })
                .collect();
            if checks.is_empty() {
                vec![ClaimCheck {
                    claim,
                    study: None,
                    judgement: Judgement::not_run("no study of this run checks it"),
                }]
            } else {
                checks
            }
        })
        .collect()
}

/// The experiment named `name`.
fn study<'a>(
    outcomes: &'a [(Experiment, StudyOutcome)],
    name: &str,
) -> Option<&'a (Experiment, StudyOutcome)> {
    outcomes.iter().find(|(e, _)| e.name() == name)
}

/// The figure a claim's row links to: the first of the judged study's figures that shows the
/// claim (by the figure files the paper's studies draw), else its first figure.
fn figure_link(check: &ClaimCheck, outcomes: &[(Experiment, StudyOutcome)]) -> String {
    let Some((exp, _)) = check.study.as_deref().and_then(|s| study(outcomes, s)) else {
        return "—".into();
    };
    let preferred: &[&str] = match check.claim {
        Claim::PositionErrorFalls => &["fig3b"],
        Claim::CrossoverLinear => &["fig5b"],
        Claim::NoiseLowersAsymptote | Claim::NoiseSlowsLearning => &["fig4a"],
        Claim::CasesPerPlaceConstant => &["scaling-90", "scaling-willow-90"],
        _ => &[],
    };
    let figures = &exp.file.figures;
    figures
        .iter()
        .find(|f| preferred.contains(&f.file.as_str()))
        .or(figures.first())
        .map_or("—".into(), |f| format!("[{}]({}.png)", f.file, f.file))
}

/// A claim's label in the table: its number and statement, with the world when the claim is
/// judged in several.
fn claim_cell(
    check: &ClaimCheck,
    checks: &[ClaimCheck],
    outcomes: &[(Experiment, StudyOutcome)],
) -> String {
    let several = checks.iter().filter(|c| c.claim == check.claim).count() > 1;
    let world = match (
        several,
        check.study.as_deref().and_then(|s| study(outcomes, s)),
    ) {
        (true, Some((exp, _))) => format!(" *({})*", exp.file.title),
        _ => String::new(),
    };
    format!(
        "**{}** {}{world}",
        check.claim.id(),
        check.claim.statement()
    )
}

/// The abstract: what was run and the verdict counts.
fn abstract_text(
    checks: &[ClaimCheck],
    outcomes: &[(Experiment, StudyOutcome)],
    scale: Scale,
) -> String {
    let counts: Vec<String> = Verdict::ALL
        .iter()
        .filter_map(|v| {
            let n = checks.iter().filter(|c| c.judgement.verdict == *v).count();
            (n > 0).then(|| format!("{n} {}", v.words()))
        })
        .collect();
    let datasets = outcomes
        .iter()
        .filter_map(|(e, _)| e.conditions.first().map(|c| c.settings.protocol().datasets))
        .max()
        .unwrap_or(0);
    format!(
        "We reran the simulated half of Langley & Pfleger (1995), *Case-Based Acquisition of Place Knowledge*, in {} studies{} with up to {datasets} independently drawn datasets each. Of the paper's {} claims (one row per claim and world): {}. The physical robot's results cannot be rerun here.",
        outcomes.len(),
        if scale == Scale::Quick {
            " at QUICK scale (a smoke test, not the reproduction)"
        } else {
            ""
        },
        checks.len(),
        counts.join(", ")
    )
}

/// The results of one section: plots, each study's short table, and one line per claim.
fn section(
    md: &mut String,
    sec: PaperSection,
    checks: &[ClaimCheck],
    outcomes: &[(Experiment, StudyOutcome)],
) {
    let studies: Vec<&(Experiment, StudyOutcome)> = outcomes
        .iter()
        .filter(|(e, _)| e.file.claims.iter().any(|c| c.section() == sec))
        .collect();
    if studies.is_empty() {
        return;
    }
    let _ = writeln!(md, "## {}\n", sec.title());
    let plots: Vec<String> = studies
        .iter()
        .flat_map(|(e, _)| e.file.figures.iter())
        .map(|f| format!("![{}]({}.png)", f.title, f.file))
        .collect();
    let _ = writeln!(md, "{}\n", plots.join(" "));
    for (exp, o) in &studies {
        if matches!(
            exp.file.kind,
            StudyKind::LearningCurves | StudyKind::Baselines
        ) {
            md.push_str(&section_table(exp, &o.results));
            md.push('\n');
        }
    }
    let cases_needed = outcomes
        .iter()
        .any(|(_, o)| super::cases_needed::records_coverage(&o.results));
    for c in checks
        .iter()
        .filter(|c| c.claim.section() == sec && c.claim.untestable().is_none())
    {
        let see = match c.claim {
            Claim::CrossoverLinear | Claim::CasesPerPlaceConstant if cases_needed => {
                " Why the cases per place grow: *What sets the cases a place needs*."
            }
            _ => "",
        };
        let _ = writeln!(
            md,
            "- **{}** {}: {}{see}",
            c.claim.id(),
            c.judgement.verdict.words(),
            c.judgement.evidence
        );
    }
    md.push('\n');
}

/// Why our results differ: each study that tests a hypothesis about a claim, once, with its
/// decisive numbers.
fn why_differ(md: &mut String, checks: &[ClaimCheck], outcomes: &[(Experiment, StudyOutcome)]) {
    let _ = writeln!(md, "## Why our results differ\n");
    let missed: Vec<Claim> = {
        let mut v: Vec<Claim> = checks
            .iter()
            .filter(|c| {
                !matches!(
                    c.judgement.verdict,
                    Verdict::Reproduced | Verdict::Untestable | Verdict::NotRun
                )
            })
            .map(|c| c.claim)
            .collect();
        v.dedup();
        v
    };
    let mut printed = 0;
    for claim in &missed {
        for (exp, o) in outcomes
            .iter()
            .filter(|(e, _)| e.file.explains.first() == Some(claim))
        {
            let explains: Vec<&str> = exp.file.explains.iter().map(|c| c.id()).collect();
            let lines = headline(exp, &o.results);
            let _ = writeln!(
                md,
                "- **{}** (claims {}): {}.",
                exp.file.title,
                explains.join(", "),
                if lines.is_empty() {
                    "see its table in STUDIES.md".to_string()
                } else {
                    lines.join("; ")
                }
            );
            printed += 1;
        }
    }
    let unexplained: Vec<&str> = missed
        .iter()
        .filter(|c| !outcomes.iter().any(|(e, _)| e.file.explains.contains(c)))
        .map(|c| c.id())
        .collect();
    if !unexplained.is_empty() {
        let _ = writeln!(
            md,
            "- No study here tests why for claims {}.",
            unexplained.join(", ")
        );
    }
    if printed == 0 && unexplained.is_empty() {
        let _ = writeln!(md, "Every tested claim reproduced.");
    }
    md.push('\n');
}

/// Key rows of the studies beyond the paper: the declared contrasts (the first three of each
/// study), the largest building of the scaling studies, and unsupervised learning's best
/// adjusted Rand index.
fn beyond(md: &mut String, outcomes: &[(Experiment, StudyOutcome)]) {
    let mut rows: Vec<(String, String)> = Vec::new();
    for (exp, o) in outcomes {
        let paper = exp.file.claims.iter().any(|c| c.untestable().is_none());
        if exp.file.claims.contains(&Claim::CasesPerPlaceConstant) {
            // The largest building: the conditions with the most places.
            let most = o
                .results
                .conditions
                .iter()
                .map(|(c, _)| c.settings.protocol().places_per_run())
                .max();
            let at_most: Vec<String> = o
                .results
                .conditions
                .iter()
                .zip(summarise(exp, &o.results))
                .filter(|((c, _), _)| Some(c.settings.protocol().places_per_run()) == most)
                .map(|(_, s)| format!("{} {}", s.label, pct_ci(&s.final_accuracy)))
                .collect();
            rows.push((
                exp.file.title.clone(),
                format!("after the last case: {}", at_most.join("; ")),
            ));
            continue;
        }
        if paper
            || !exp.file.explains.is_empty()
            || crate::report::cases_needed::cites_in_section(exp, &o.results)
            || crate::report::places_that_change::in_section(&o.results)
        {
            continue;
        }
        if exp.file.kind == StudyKind::Unsupervised {
            let best = o
                .results
                .conditions
                .iter()
                .filter_map(|(c, r)| {
                    let row = r
                        .iter()
                        .find(|r| r.dataset.is_none() && r.measure == Measure::AdjustedRand)?;
                    Some((
                        crate::experiment::words::condition_words(c),
                        row.mean,
                        row.ci95,
                    ))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((label, mean, ci)) = best {
                rows.push((
                    exp.file.title.clone(),
                    format!("best adjusted Rand index {mean:.3} ± {ci:.3} ({label})"),
                ));
            }
            continue;
        }
        for line in contrasts(exp, &o.results).into_iter().take(3) {
            rows.push((exp.file.title.clone(), line));
        }
    }
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "## Beyond the paper\n\n| study | key result |\n|---|---|"
    );
    let mut last = String::new();
    for (title, result) in rows {
        let shown = if title == last {
            "″".to_string()
        } else {
            title.clone()
        };
        let _ = writeln!(md, "| {shown} | {} |", result.replace('|', "/"));
        last = title;
    }
    md.push('\n');
}

/// The text of `REPORT.md`.
pub fn report_text(outcomes: &[(Experiment, StudyOutcome)], scale: Scale) -> String {
    let mut md = String::new();
    let command = match scale {
        Scale::Full => "cargo xtask reproduce-figures",
        Scale::Quick => "cargo xtask reproduce-figures --quick",
    };
    let _ = writeln!(md, "# placelearn — reproduction report\n");
    let _ = writeln!(
        md,
        "Generated by `{command}`; do not edit by hand. Every study's full table is in [STUDIES.md](STUDIES.md).\n"
    );
    let checks = check_claims(outcomes);
    let _ = writeln!(
        md,
        "## Abstract\n\n{}\n",
        abstract_text(&checks, outcomes, scale)
    );
    let _ = writeln!(
        md,
        "## The paper's claims\n\n| claim | paper | ours (95% CI over datasets) | verdict | figure |\n|---|---|---|---|---|"
    );
    for c in &checks {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            claim_cell(c, &checks, outcomes),
            c.claim.paper(),
            c.judgement.ours.replace('|', "/"),
            c.judgement.verdict.text(),
            figure_link(c, outcomes)
        );
    }
    let _ = writeln!(
        md,
        "\n## Setup\n\n| what the paper leaves open | our choice | claims it touches |\n|---|---|---|"
    );
    for (open, choice, claims) in SETUP {
        let _ = writeln!(md, "| {open} | {choice} | {claims} |");
    }
    let _ = writeln!(
        md,
        "\n![Figure 1: the simulated office](fig1.png) ![Figure 2: evidence grids from two rooms](fig2.png)\n"
    );
    let _ = writeln!(md, "## Statistics\n\n{STATISTICS}\n");
    for sec in PaperSection::ALL {
        section(&mut md, sec, &checks, outcomes);
    }
    why_differ(&mut md, &checks, outcomes);
    super::cases_needed::cases_needed_section(&mut md, outcomes);
    super::places_that_change::places_that_change_section(&mut md, outcomes);
    beyond(&mut md, outcomes);
    let _ = writeln!(md, "## Limitations\n");
    for l in LIMITATIONS {
        let _ = writeln!(md, "- {l}");
    }
    for c in checks
        .iter()
        .filter(|c| c.judgement.verdict == Verdict::Untestable)
    {
        let _ = writeln!(
            md,
            "- Claim {} ({}) {}",
            c.claim.id(),
            c.claim.statement().trim_end_matches('.'),
            cannot_be_tested(&c.judgement.evidence)
        );
    }
    let _ = writeln!(md, "\n## How to reproduce\n\n{REPRODUCE}");
    md
}

/// "cannot be tested: " and `text` with its first letter in lower case.
fn cannot_be_tested(text: &str) -> String {
    let mut chars = text.chars();
    chars.next().map_or(String::new(), |f| {
        format!("cannot be tested: {}{}", f.to_lowercase(), chars.as_str())
    })
}

/// Writes `<out_dir>/REPORT.md` and `<out_dir>/STUDIES.md`.
pub fn write_report(
    outcomes: &[(Experiment, StudyOutcome)],
    scale: Scale,
    out_dir: &Path,
) -> Result<()> {
    write_atomic(
        &out_dir.join("REPORT.md"),
        report_text(outcomes, scale).as_bytes(),
    )?;
    write_atomic(
        &out_dir.join("STUDIES.md"),
        studies_text(outcomes).as_bytes(),
    )
}

/// Writes `<out_dir>/timings.csv`: each study's wall time and resumed units, and the
/// machine's parallelism (these vary from run to run, so they stay out of `REPORT.md`; the file is
/// untracked, listed in `.gitignore`, and `docs/speed.md` is its curated copy).
pub fn write_timings(outcomes: &[(Experiment, StudyOutcome)], out_dir: &Path) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let threads = rayon::current_num_threads().to_string();
    w.write_record(["study", "conditions", "resumed", "wall_s", "threads"])
        .expect("writing to memory");
    for (exp, o) in outcomes {
        w.write_record([
            exp.name(),
            &exp.conditions.len().to_string(),
            &o.resumed.to_string(),
            &format!("{:.2}", o.elapsed.as_secs_f64()),
            &threads,
        ])
        .expect("writing to memory");
    }
    let bytes = w.into_inner().expect("writing to memory");
    write_atomic(&out_dir.join("timings.csv"), &bytes)
}
