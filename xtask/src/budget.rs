//! `budget.toml`: each study's budget of wall time and peak resident memory, at full and at
//! quick scale, and the one rule that says when a measured study is over it (by more than the
//! file's stated tolerance). `cargo xtask reproduce-figures --budget` measures and checks.

use anyhow::{Context, bail};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// How far over its budget a study may go before the check fails.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Allowed relative excess of wall time (0.5 = +50%).
    pub wall: f64,
    /// Allowed absolute excess of wall time in seconds, whichever of the two is larger (short
    /// studies are dominated by process start and the machine's load).
    pub wall_floor_s: f64,
    /// Allowed relative excess of peak resident memory (0.25 = +25%).
    pub memory: f64,
    /// Allowed absolute excess of peak resident memory in MiB, whichever of the two is larger
    /// (a small study's peak is mostly the process itself: its binary and allocator, which
    /// grow with the code, not with the study).
    pub memory_floor_mib: f64,
}

/// One study's budget.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyBudget {
    /// Wall time in seconds.
    pub wall_s: f64,
    /// Peak resident set in MiB; absent where it was never measured (then not checked).
    pub peak_mib: Option<f64>,
}

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BudgetFile {
    /// The tolerance of every check.
    pub tolerance: Tolerance,
    /// Budgets at full scale, by study name.
    pub full: BTreeMap<String, StudyBudget>,
    /// Budgets at quick scale, by study name.
    pub quick: BTreeMap<String, StudyBudget>,
}

impl BudgetFile {
    /// Reads and checks `path` (every figure finite and non-negative).
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let file: Self = toml::from_str(&text)
            .with_context(|| format!("{}: not a budget file", path.display()))?;
        let t = file.tolerance;
        for (key, v) in [
            ("tolerance.wall", t.wall),
            ("tolerance.wall_floor_s", t.wall_floor_s),
            ("tolerance.memory", t.memory),
            ("tolerance.memory_floor_mib", t.memory_floor_mib),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                bail!(
                    "{}: {key} = {v} must be a finite number ≥ 0",
                    path.display()
                );
            }
        }
        for (scale, table) in [("full", &file.full), ("quick", &file.quick)] {
            for (study, b) in table {
                for (key, v) in [("wall_s", Some(b.wall_s)), ("peak_mib", b.peak_mib)] {
                    if let Some(v) = v
                        && !(v.is_finite() && v > 0.0)
                    {
                        bail!(
                            "{}: {scale}.{study}.{key} = {v} must be a finite number > 0",
                            path.display()
                        );
                    }
                }
            }
        }
        Ok(file)
    }
}

/// What was measured of one study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Wall time in seconds.
    pub wall_s: f64,
    /// Peak resident set in MiB.
    pub peak_mib: f64,
}

/// The verdict on one measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Within budget plus tolerance.
    Within,
    /// Over budget plus tolerance.
    Over,
    /// No budget to compare with.
    Unbudgeted,
}

impl Verdict {
    fn text(self) -> &'static str {
        match self {
            Verdict::Within => "ok",
            Verdict::Over => "OVER",
            Verdict::Unbudgeted => "no budget",
        }
    }
}

/// The one rule: wall time is over when it exceeds the budget by more than both the relative
/// and the absolute tolerance; memory likewise, by more than both of its tolerances.
pub fn judge(budget: &StudyBudget, t: &Tolerance, m: &Measured) -> (Verdict, Verdict) {
    let wall_limit = (budget.wall_s * (1.0 + t.wall)).max(budget.wall_s + t.wall_floor_s);
    let wall = if m.wall_s > wall_limit {
        Verdict::Over
    } else {
        Verdict::Within
    };
    let memory = match budget.peak_mib {
        None => Verdict::Unbudgeted,
        Some(b) if m.peak_mib > (b * (1.0 + t.memory)).max(b + t.memory_floor_mib) => Verdict::Over,
        Some(_) => Verdict::Within,
    };
    (wall, memory)
}

/// Prints each study's figures beside its budget and fails, naming them, when any study is over
/// its budget or has none (a new study needs a line in `budget.toml`), or when the file budgets
/// a study that did not run.
pub fn check(
    file: &BudgetFile,
    scale_name: &str,
    measured: &[(String, Measured)],
) -> anyhow::Result<()> {
    let table = match scale_name {
        "quick" => &file.quick,
        _ => &file.full,
    };
    let t = file.tolerance;
    println!(
        "\nbudget ({scale_name} scale; over = wall > max(budget × {:.2}, budget + {} s), memory > max(budget × {:.2}, budget + {} MiB)):",
        1.0 + t.wall,
        t.wall_floor_s,
        1.0 + t.memory,
        t.memory_floor_mib
    );
    println!(
        "| study | wall s | budget s | | peak MiB | budget MiB | |\n|---|---|---|---|---|---|---|"
    );
    let mut failures = Vec::new();
    for (study, m) in measured {
        let Some(b) = table.get(study) else {
            println!(
                "| {study} | {:.2} | — | no budget | {:.0} | — | no budget |",
                m.wall_s, m.peak_mib
            );
            failures.push(format!("{study} has no budget in [{scale_name}]"));
            continue;
        };
        let (wall, memory) = judge(b, &t, m);
        println!(
            "| {study} | {:.2} | {:.2} | {} | {:.0} | {} | {} |",
            m.wall_s,
            b.wall_s,
            wall.text(),
            m.peak_mib,
            b.peak_mib.map_or("—".into(), |p| format!("{p:.0}")),
            memory.text()
        );
        if wall == Verdict::Over {
            failures.push(format!(
                "{study} took {:.2} s (budget {:.2} s)",
                m.wall_s, b.wall_s
            ));
        }
        if memory == Verdict::Over {
            failures.push(format!(
                "{study} peaked at {:.0} MiB (budget {:.0} MiB)",
                m.peak_mib,
                b.peak_mib.unwrap_or(0.0)
            ));
        }
    }
    let total: f64 = measured.iter().map(|(_, m)| m.wall_s).sum();
    let peak = measured.iter().map(|(_, m)| m.peak_mib).fold(0.0, f64::max);
    println!("all studies: {total:.1} s, largest peak {peak:.0} MiB");
    for study in table.keys() {
        if !measured.iter().any(|(s, _)| s == study) {
            failures.push(format!(
                "[{scale_name}] budgets {study}, which did not run (remove the line?)"
            ));
        }
    }
    if !failures.is_empty() {
        bail!("over budget.toml: {}", failures.join("; "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Tolerance = Tolerance {
        wall: 0.5,
        wall_floor_s: 1.0,
        memory: 0.25,
        memory_floor_mib: 8.0,
    };

    fn m(wall_s: f64, peak_mib: f64) -> Measured {
        Measured { wall_s, peak_mib }
    }

    #[test]
    fn wall_is_over_only_past_both_tolerances() {
        let b = StudyBudget {
            wall_s: 10.0,
            peak_mib: Some(100.0),
        };
        assert_eq!(judge(&b, &T, &m(15.0, 100.0)).0, Verdict::Within);
        assert_eq!(judge(&b, &T, &m(15.1, 100.0)).0, Verdict::Over);
        let short = StudyBudget {
            wall_s: 0.2,
            peak_mib: None,
        };
        assert_eq!(judge(&short, &T, &m(1.2, 5.0)).0, Verdict::Within);
        assert_eq!(judge(&short, &T, &m(1.3, 5.0)).0, Verdict::Over);
    }

    #[test]
    fn memory_is_over_past_its_tolerance_and_unchecked_without_a_budget() {
        let b = StudyBudget {
            wall_s: 10.0,
            peak_mib: Some(100.0),
        };
        assert_eq!(judge(&b, &T, &m(1.0, 125.0)).1, Verdict::Within);
        assert_eq!(judge(&b, &T, &m(1.0, 126.0)).1, Verdict::Over);
        // A small study: the absolute floor decides.
        let small = StudyBudget {
            wall_s: 1.0,
            peak_mib: Some(19.0),
        };
        assert_eq!(judge(&small, &T, &m(1.0, 27.0)).1, Verdict::Within);
        assert_eq!(judge(&small, &T, &m(1.0, 27.5)).1, Verdict::Over);
        let none = StudyBudget {
            wall_s: 10.0,
            peak_mib: None,
        };
        assert_eq!(judge(&none, &T, &m(1.0, 1e6)).1, Verdict::Unbudgeted);
    }

    fn file(quick: &[(&str, f64)]) -> BudgetFile {
        BudgetFile {
            tolerance: T,
            full: BTreeMap::new(),
            quick: quick
                .iter()
                .map(|&(s, w)| {
                    (
                        s.to_string(),
                        StudyBudget {
                            wall_s: w,
                            peak_mib: Some(50.0),
                        },
                    )
                })
                .collect(),
        }
    }

    #[test]
    fn check_names_the_study_over_budget_missing_or_stale() {
        let f = file(&[("a", 1.0), ("b", 1.0)]);
        check(
            &f,
            "quick",
            &[("a".into(), m(1.0, 40.0)), ("b".into(), m(1.0, 40.0))],
        )
        .expect("within");
        let e = check(
            &f,
            "quick",
            &[("a".into(), m(9.0, 40.0)), ("b".into(), m(1.0, 40.0))],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("a took 9.00 s"), "{e}");
        let e = check(
            &f,
            "quick",
            &[("a".into(), m(1.0, 40.0)), ("c".into(), m(1.0, 40.0))],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("c has no budget") && e.contains("budgets b"),
            "{e}"
        );
    }

    #[test]
    fn the_committed_budget_file_loads() {
        let root = crate::project::project_root();
        let f = BudgetFile::load(&root.join("budget.toml")).expect("budget.toml");
        assert!(!f.quick.is_empty() && !f.full.is_empty());
    }

    #[test]
    fn a_bad_figure_is_refused_with_its_key() {
        let dir = std::env::temp_dir().join(format!("budget-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("budget.toml");
        std::fs::write(
            &path,
            "[tolerance]\nwall = 0.5\nwall_floor_s = 1\nmemory = 0.25\nmemory_floor_mib = 8\n[full]\n[quick]\nfig3 = { wall_s = -1 }\n",
        )
        .unwrap();
        let e = BudgetFile::load(&path).unwrap_err().to_string();
        assert!(e.contains("quick.fig3.wall_s"), "{e}");
        std::fs::write(&path, "[tolerance]\nwall = 0.5\n").unwrap();
        let e = format!("{:#}", BudgetFile::load(&path).unwrap_err());
        assert!(e.contains("wall_floor_s") || e.contains("missing"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
