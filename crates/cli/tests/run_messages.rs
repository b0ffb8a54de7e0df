//! What `placelearn run` tells its user besides the files it writes: the summary per condition
//! and the paired contrasts at the end.

#[macro_use]
mod common;

use common::{TempDir, ok, write_experiment};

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
