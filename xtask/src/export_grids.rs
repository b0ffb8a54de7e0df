//! `cargo xtask bench --export-grids DIR`: writes the office's grids (the ones `bench` times) as
//! CSV files, so that other tools (`tools/scipy_correlate.py`) can time the same registrations.
//!
//! `DIR/index.csv` lists `grid,place,x_m,y_m`; `DIR/ternary_NN.csv` holds grid NN's ternary
//! classes (−1, 0, +1 with the default τ = 2/3), one grid row per line, row 0 first;
//! `DIR/log_odds_NN.csv` holds its log-odds (shortest round-trip decimal `f32`).

use anyhow::Context;
use placelearn_harness::simulate::Dataset;
use placelearn_learner::{DEFAULT_TAU, classify};
use std::fmt::Write as _;
use std::path::Path;

/// Writes every grid of `dataset` into `dir` (created if missing).
pub fn run(dataset: &Dataset, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut index = String::from("grid,place,x_m,y_m\n");
    for (i, g) in dataset.grids.iter().enumerate() {
        writeln!(
            index,
            "{i},{},{},{}",
            dataset.places[g.place], g.position.x, g.position.y
        )?;
        let cols = g.grid.cols();
        let (mut ternary, mut log_odds) = (String::new(), String::new());
        for row in g.grid.log_odds().chunks_exact(cols) {
            let classes: Vec<String> = row
                .iter()
                .map(|&l| classify(l, DEFAULT_TAU).to_string())
                .collect();
            let values: Vec<String> = row.iter().map(|l| l.to_string()).collect();
            writeln!(ternary, "{}", classes.join(","))?;
            writeln!(log_odds, "{}", values.join(","))?;
        }
        for (name, text) in [("ternary", ternary), ("log_odds", log_odds)] {
            let path = dir.join(format!("{name}_{i:02}.csv"));
            std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        }
    }
    let path = dir.join("index.csv");
    std::fs::write(&path, index).with_context(|| format!("writing {}", path.display()))?;
    println!("wrote {} grids to {}", dataset.grids.len(), dir.display());
    Ok(())
}
