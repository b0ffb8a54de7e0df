//! `cargo xtask bench --two-level`: memory per place and time per recognition of the paper's
//! learner (cases only) and of the four uses of a place's generalised grid (extra case, prior,
//! attention, the generalised grids alone; docs/DECISIONS.md §14), on the office under change (each grid on a day of its
//! own, moveable furniture moved up to 1 m and taken away with probability 0.25, as in
//! experiments/changing-places.toml).
//!
//! A library of the protocol's six places with N cases each (grids 0 … N−1 of each place, stored
//! place by place) is built and its generalised grids made (`PlaceLibrary::build_generalised`);
//! the test grids are the next grids of each place, taken on days of their own. Memory is the
//! library file's bytes (`PlaceLibrary::to_bytes`, format 2) over the places: cases only without
//! the generalised grids, the four two-level modes all store the same cases plus one
//! generalised grid per place. Time is the best of `reps` passes over the test grids, one
//! thread, through the command line's own entry points: `PlaceLibrary::recognize` (cases only)
//! and `PlaceLibrary::recognize_two_level` (the rule `two_level_winner` of the studies). The
//! accuracy on the test grids is a sanity column.

use placelearn_harness::progress::Silent;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::build_dataset;
use placelearn_learner::{
    DEFAULT_PRIOR_PLACES, Metric, PlaceLibrary, RegistrationWindow, TwoLevelMode,
};
use placelearn_sim::Environment;
use std::time::Instant;

/// Cases per place of the libraries, and test grids per place (full, then `--smoke`).
const CASES_PER_PLACE: [usize; 2] = [6, 18];
const TESTS_PER_PLACE: usize = 10;
const SMOKE_CASES_PER_PLACE: [usize; 1] = [2];
const SMOKE_TESTS_PER_PLACE: usize = 1;

/// The amounts of change between days (those of changing-places' middle condition).
const DISPLACEMENT_M: f64 = 1.0;
const REMOVAL: f64 = 0.25;

/// Runs the bench: one table per library size.
pub fn run(env: &Environment, settings: &Settings, reps: usize, smoke: bool) -> anyhow::Result<()> {
    let (sizes, tests): (&[usize], usize) = match smoke {
        true => (&SMOKE_CASES_PER_PLACE, SMOKE_TESTS_PER_PLACE),
        false => (&CASES_PER_PLACE, TESTS_PER_PLACE),
    };
    let largest = sizes.iter().copied().max().unwrap_or(1);
    let mut s = crate::bench_settings::simulation_only(settings.clone());
    s.change.displacement_m = DISPLACEMENT_M;
    s.change.removal = REMOVAL;
    s.protocol.grids_per_place = largest + tests;
    let per = s.protocol.grids_per_place;
    let dataset = build_dataset(env, &s.check_in(env)?, 1995, &Silent)?;
    let window = RegistrationWindow::half_grid(&settings.grid.geometry());
    let metric = Metric::default();
    let places = dataset.places.len();
    let queries: Vec<_> = dataset
        .grids
        .iter()
        .enumerate()
        .filter(|(i, _)| i % per >= largest)
        .map(|(_, g)| (&g.grid, dataset.places[g.place].as_str()))
        .collect();
    println!(
        "two levels of grid: {places} office places under change (displacement {DISPLACEMENT_M} m, removal {REMOVAL}, a day per grid), {} test grids, ternary, one thread (best of {reps}); off = cases only, prior keeps the best {DEFAULT_PRIOR_PLACES} places:",
        queries.len()
    );
    for &n in sizes {
        let mut cases_only = PlaceLibrary::new(metric, window)?;
        for (i, g) in dataset.grids.iter().enumerate() {
            if i % per < n {
                cases_only.add(dataset.places[g.place].clone(), g.position, g.grid.clone())?;
            }
        }
        let mut two_level = cases_only.clone();
        let t = Instant::now();
        two_level.build_generalised()?;
        let build_ms = t.elapsed().as_secs_f64() * 1e3 / places as f64;
        let bytes = |l: &PlaceLibrary| l.to_bytes().len() as f64 / places as f64 / 1024.0;
        let (cases_kib, two_kib) = (bytes(&cases_only), bytes(&two_level));
        println!(
            "  {n} cases per place: library file {cases_kib:.1} KiB per place with cases only, {two_kib:.1} KiB with the generalised grid; generalised grids built in {build_ms:.2} ms per place"
        );
        println!(
            "    {:<16} {:>14} {:>16} {:>9}",
            "mode", "KiB per place", "ms per query", "accuracy"
        );
        for mode in TwoLevelMode::ALL {
            let recognise = |grid| -> anyhow::Result<String> {
                Ok(match mode {
                    TwoLevelMode::Off => cases_only.recognize(grid)?.place,
                    _ => {
                        two_level
                            .recognize_two_level(grid, mode, DEFAULT_PRIOR_PLACES)?
                            .recognition
                            .place
                    }
                })
            };
            let mut best = f64::INFINITY;
            let mut correct = 0;
            for _ in 0..reps.max(1) {
                correct = 0;
                let t = Instant::now();
                for &(grid, truth) in &queries {
                    correct += usize::from(recognise(grid)? == truth);
                }
                best = best.min(t.elapsed().as_secs_f64());
            }
            let kib = match mode {
                TwoLevelMode::Off => cases_kib,
                _ => two_kib,
            };
            println!(
                "    {:<16} {kib:>14.1} {:>16.3} {:>8.1}%",
                mode.name(),
                best * 1e3 / queries.len() as f64,
                100.0 * correct as f64 / queries.len() as f64
            );
        }
    }
    Ok(())
}
