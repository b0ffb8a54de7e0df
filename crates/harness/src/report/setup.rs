//! The fixed text of REPORT.md: what the paper leaves open and what this project chose (from
//! docs/DECISIONS.md), the statistics, the limitations and how to reproduce.

/// `(what the paper leaves open, our choice, claims it touches)`.
pub const SETUP: [(&str, &str, &str); 13] = [
    (
        "the office (Figure 1 is not in the text)",
        "a 16 m × 12 m suite, the six places of footnote 2; right-hand rooms alike",
        "all",
    ),
    (
        "grid size and cell size",
        "64 × 64 cells of 0.15 m (9.6 m square), centred on the robot, world-aligned",
        "all",
    ),
    (
        "sensor model (Moravec/Blackwell's learned table is lost)",
        "Moravec–Elfes cone: k_e 0.3, k_o 0.4, range band ±0.2 m",
        "2, 6",
    ),
    (
        "log-odds clamp of a cell",
        "±4 (p in 0.018–0.982); the metric studies also try ±2, ±9, ±20",
        "6",
    ),
    ("rays per sonar cone", "11 rays over the 25° cone", "2"),
    (
        "what the critical angle is measured from",
        "from the surface: grazing at 30° or less reflects away, no echo",
        "2",
    ),
    (
        "noise model of the error parameter",
        "range × (1 + uniform(−error, +error)), independent per reading",
        "4b, 4c",
    ),
    (
        "noisy echoes past the maximum range; no-echo readings",
        "reported as no echo; a no-echo reading marks nothing",
        "4b, 4c",
    ),
    (
        "\"nearby\" second position",
        "within 1 m in the same place",
        "4a",
    ),
    (
        "F's thresholds (\"> 2/3\", signs lost)",
        "certainty 2p − 1 beyond ±2/3 (p > 5/6 or p < 1/6)",
        "6",
    ),
    (
        "base of the Moravec/Blackwell logarithm",
        "base 2 (a cell at the prior scores 0); e and 10 tried",
        "6",
    ),
    (
        "registration window",
        "whole-cell translations within ±32 cells (half the grid), no rotation",
        "all",
    ),
    (
        "extent of a place",
        "the room or area as drawn (up to about 4 m across)",
        "2",
    ),
];

/// How numbers and verdicts are computed, in one paragraph.
pub const STATISTICS: &str = "Every study draws its grids (positions, headings, sonar noise) several times, each an independent *dataset* from its own seed, and runs the paper's protocol inside each (400 random partitions and storage orders unless a study says otherwise). A number is the mean over datasets with a 95% t-interval over the dataset means. Conditions of a study share each dataset's poses and partitions, so a comparison is the paired per-dataset difference: its mean, its 95% CI and how many datasets go each way; a difference is clear when its CI excludes 0. Each claim has one stated rule, unit-tested, and the verdict follows from it: reproduced, partly, not reproduced, inconclusive (the test cannot decide; the line says what would), or depends on settings (the line names the setting and the values on each side).";

/// The limitations, one per line.
pub const LIMITATIONS: [&str; 4] = [
    "Every number comes from a simulator built from the paper's words: the office, the sensor model and the noise model are our choices (Setup), and the results depend on them (Why our results differ).",
    "The paper prints its curves without numbers, so the paper column quotes its words; our rules compare against the numbers those words imply, fixed before the results.",
    "Datasets are few (8 to 20 per study), so small effects stay unclear; a clear difference is one whose 95% CI excludes 0, with no correction for the many comparisons.",
    "Curves end where the paper's protocol ends (33 training cases in Figures 3–4), so asymptotes are not measured.",
];

/// How to reproduce, as Markdown.
pub const REPRODUCE: &str = "`cargo xtask reproduce-figures` runs every study at full scale into `results/`, `--quick` the quick version into `results/quick/`, and `--check` reruns the quick version and compares it with `results/quick/` byte for byte. The experiment files are in `experiments/`; the decisions behind Setup are in `docs/DECISIONS.md`.";
