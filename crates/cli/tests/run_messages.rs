//! What `placelearn run` tells its user besides the files it writes: the summary per condition
//! and the paired contrasts at the end, and warnings, with numbers, before a meaningless run.

#[macro_use]
mod common;

use common::{TempDir, ok, placelearn, write_experiment};

/// How many `85.2% ± 2.0%` estimates a line holds.
fn estimates(line: &str) -> usize {
    line.split(" ± ")
        .skip(1)
        .filter(|rest| rest.split_whitespace().next().is_some_and(is_percent))
        .count()
}

/// Whether `word` is a percentage with one decimal, `2.0%`.
fn is_percent(word: &str) -> bool {
    word.trim_end_matches([',', ')'])
        .strip_suffix('%')
        .and_then(|n| n.parse::<f64>().ok())
        .is_some_and(|v| (0.0..=100.0).contains(&v))
}

#[test]
fn run_ends_with_the_summary_per_condition_and_the_contrasts() {
    let dir = TempDir::new("run-summary");
    let exp = write_experiment(
        &dir.0,
        "two-scans",
        "[settings.protocol]\nplaces = [\"lower-left-room\", \"right-of-table\"]\n\
         datasets = 3\ngrids_per_place = 3\nruns = 5\nn_train = 4\nn_test = 1\n\
         [[sweep]]\nkey = \"strategy.scans_per_position\"\nvalues = [1, 45]\n\
         [[contrasts]]\nname = \"45 scans against 1\"\nmeasure = \"accuracy\"\n\
         a = { \"strategy.scans_per_position\" = 45 }\nb = { \"strategy.scans_per_position\" = 1 }\n\
         [quick]\n\"protocol.runs\" = 3\n",
    );
    let out = ok(args!(
        "run {} -o {} --quick",
        exp.display(),
        dir.file("results")
    ));
    let lines: Vec<&str> = out.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with("Summary (accuracy, mean ± 95% CI over 3 dataset(s)):"))
        .unwrap_or_else(|| panic!("no summary: {out}"));
    let header = lines[start + 1];
    assert!(
        header.contains("condition")
            && header.contains("after the last case")
            && header.contains("mean over the curve"),
        "{out}"
    );
    for (row, label) in ["1 scan per position", "45 scans per position"]
        .iter()
        .enumerate()
    {
        let line = lines[start + 2 + row];
        assert!(line.trim_start().starts_with(label), "{line}\n{out}");
        assert_eq!(estimates(line), 2, "final and mean over the curve: {line}");
    }
    let contrasts = lines[start + 4];
    assert!(contrasts.starts_with("Contrasts (paired"), "{out}");
    let contrast = lines[start + 5];
    assert!(
        contrast.contains("45 scans against 1: accuracy after the last case")
            && contrast.contains("points, ")
            && contrast.contains(" of 3"),
        "{contrast}"
    );
    assert_eq!(
        estimates(contrast),
        2,
        "both conditions' values: {contrast}"
    );
}

#[test]
fn run_warns_with_numbers_of_a_grid_far_beyond_the_sonar_and_goes_on() {
    let dir = TempDir::new("run-warns");
    let exp = write_experiment(
        &dir.0,
        "huge-cells",
        "[settings.grid]\ncell_m = 5.0\n\
         [settings.protocol]\nplaces = [\"lower-left-room\", \"right-of-table\"]\n\
         datasets = 2\ngrids_per_place = 3\nruns = 2\nn_train = 4\nn_test = 1\n",
    );
    let (code, stdout, stderr) =
        placelearn(&args!("run {} -o {}", exp.display(), dir.file("results")));
    assert_eq!(code, 0, "the run goes on: {stderr}");
    let warning = stderr
        .lines()
        .find(|l| l.starts_with("warning: the grid is 64 × 64 cells of 5 m"))
        .unwrap_or_else(|| panic!("no warning: {stderr}"));
    for number in [
        "320.0 m × 320.0 m",
        "sonar.max_range_m = 6.48 m",
        "49.4×",
        "99.9% of each grid's cells stay unknown",
        "the run goes on",
    ] {
        assert!(warning.contains(number), "{number}: {warning}");
    }
    assert!(stdout.contains("Summary (accuracy"), "{stdout}");
    // The default grid runs without a word.
    let quiet = write_experiment(
        &dir.0,
        "default-cells",
        "[settings.protocol]\nplaces = [\"lower-left-room\", \"right-of-table\"]\n\
         datasets = 2\ngrids_per_place = 3\nruns = 2\nn_train = 4\nn_test = 1\n",
    );
    let (code, _, stderr) =
        placelearn(&args!("run {} -o {}", quiet.display(), dir.file("results")));
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("warning"), "{stderr}");
}
