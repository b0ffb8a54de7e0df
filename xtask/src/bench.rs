//! `cargo xtask bench`: the figures that matter for speed, measured on this machine with the
//! project's own office and settings (criterion benches give the same per-function figures with
//! statistics; this command gives the whole picture in one table).

use placelearn_harness::progress::Silent;
use placelearn_harness::{
    bench::median_duration,
    files::load_environment,
    protocol::ScoreMatrix,
    settings::Settings,
    simulate::{ScanPlan, build_dataset},
};
use placelearn_learner::{
    Metric, RegistrationWindow, TernaryGrid, register_naive, register_ternary,
};
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

/// Options of `bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Repetitions of each timed operation (the median is reported).
    #[arg(long, default_value_t = 15)]
    reps: usize,
    /// Instead of the table: the time of every ordered pair of the office's score matrix on one
    /// thread, per metric, same place and different place.
    #[arg(long)]
    pairs: bool,
    /// With --pairs: the ternary match only (Moravec/Blackwell in its three log bases takes a few
    /// minutes).
    #[arg(long, requires = "pairs")]
    ternary_only: bool,
    /// Instead of the table: write the office's 36 grids as CSV (ternary classes and log-odds)
    /// into this folder, for tools/scipy_correlate.py.
    #[arg(long, value_name = "DIR")]
    export_grids: Option<std::path::PathBuf>,
    /// Instead of the table: recognition against 100, 1 000 and 10 000 stored cases, exhaustive
    /// against the search that prunes across cases.
    #[arg(long)]
    library: bool,
    /// Instead of the table: cost curves, time and memory against number of grids (36 … 1152)
    /// and against grid side (64, 128, 256 cells), with fitted exponents.
    #[arg(long)]
    scaling: bool,
    /// Instead of the table: only the second table of --scaling (per-pair registration and
    /// per-grid simulation against grid side, 9.6 m square), for these sides, e.g.
    /// `--scaling-side 16,32,64,96,192` (the cell sizes of experiments/resolution.toml).
    #[arg(long, value_delimiter = ',', value_name = "SIDES")]
    scaling_side: Vec<usize>,
    /// Instead of the table: simulate and score a 64-room generated building with 18 grids per
    /// place (1152 grids), against the 60 s target, with bytes per pair and peak memory.
    #[arg(long)]
    building: bool,
    /// Instead of the table: time per recognition of every method of
    /// experiments/baselines.toml against the number of cases stored, on one thread.
    #[arg(long)]
    baselines: bool,
    /// Instead of the table: wall time per stop of unsupervised learning without and with the
    /// map's expectations, on the learning tours of every unsupervised study in experiments/.
    #[arg(long)]
    tour: bool,
    /// Instead of the table: memory per place and time per recognition of cases only and of
    /// the four uses of a generalised grid (extra case, prior, attention, the generalised grids
    /// alone), on the office under change.
    #[arg(long)]
    two_level: bool,
    /// With --tour: datasets (learning tours) timed per condition.
    #[arg(long, default_value_t = 8, requires = "tour")]
    tour_datasets: usize,
    /// Shrink the chosen mode to a smoke size (seconds, not minutes): one repetition, the
    /// smallest sizes of each sweep, quick-scale studies. The figures are then meaningless;
    /// `.ci/run` calls every mode so that none breaks silently.
    #[arg(long)]
    smoke: bool,
}

/// Median wall time of `reps` calls of `f` (the median by the harness's one rule).
fn median<T>(reps: usize, mut f: impl FnMut() -> T) -> Duration {
    let times: Vec<Duration> = (0..reps.max(1))
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed()
        })
        .collect();
    median_duration(&times)
}

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

pub fn run(mut args: Args, root: &Path) -> anyhow::Result<()> {
    if args.smoke {
        args.reps = 1;
        args.tour_datasets = 1;
        args.ternary_only = true;
    }
    let env = load_environment(&root.join("configs/office.toml"))?;
    let raw = Settings::default();
    let places: Vec<&str> = raw.protocol.places.iter().map(String::as_str).collect();
    let mut one = raw.clone();
    one.protocol.datasets = 1;
    let settings = one.check(&places)?;
    if let Some(dir) = &args.export_grids {
        let dataset = build_dataset(&env, &settings, 1995, &Silent)?;
        return crate::export_grids::run(&dataset, dir);
    }
    if args.building {
        return crate::bench_building::run(args.smoke);
    }
    if args.tour {
        return crate::bench_tour::run(root, args.tour_datasets, args.reps, args.smoke);
    }
    if args.baselines {
        return crate::bench_baselines::run(root, args.reps, args.smoke);
    }
    if let Some(&bad) = args
        .scaling_side
        .iter()
        .find(|&&s| !(2..=1024).contains(&s))
    {
        anyhow::bail!("--scaling-side {bad}: allowed range is 2 to 1024 cells");
    }
    if !args.scaling_side.is_empty() {
        return crate::bench_scaling::run_sides(&env, &one, &args.scaling_side, 6);
    }
    if args.scaling {
        return crate::bench_scaling::run(&env, &one, args.smoke);
    }
    if args.two_level {
        return crate::bench_two_level::run(&env, &one, args.reps.min(3), args.smoke);
    }
    if args.library {
        return crate::bench_library::run(&env, &one, args.reps.min(3), args.smoke);
    }
    if args.pairs {
        let dataset = build_dataset(&env, &settings, 1995, &Silent)?;
        let metrics: &[Metric] = if args.ternary_only {
            &[Metric::default()]
        } else {
            &[
                Metric::default(),
                Metric::MoravecBlackwell,
                Metric::MoravecBlackwellBase {
                    base: placelearn_learner::MbLogBase::E,
                },
                Metric::MoravecBlackwellBase {
                    base: placelearn_learner::MbLogBase::Ten,
                },
            ]
        };
        return crate::bench_pairs::run(&dataset, settings.window(), args.reps.min(3), metrics);
    }
    // Grid 0 of the lower-left room, as the experiments draw it.
    let place = env.place_index("lower-left-room")?;
    let plan = ScanPlan::for_grid(&env, &settings, 1995, place, 0)?;
    let mut noise = ScanPlan::noise_for_grid(1995, place, 0);
    let pose = plan.poses(&settings)[0];

    let scan = median(args.reps * 20, || {
        settings
            .sonar()
            .scan_ring(&env, settings.robot(), pose, &mut noise)
    });
    println!(
        "ring scan (16 sonars × 11 rays)            {:>10.1} µs   {:>9.0} scans/s",
        us(scan),
        1.0 / scan.as_secs_f64()
    );

    let readings = plan.readings(&env, &settings, &mut noise);
    let fuse = median(args.reps, || plan.grid(&settings, &readings));
    println!(
        "grid fusion (720 readings, 64×64)          {:>10.1} µs   {:>9.0} readings/s",
        us(fuse),
        readings.len() as f64 / fuse.as_secs_f64()
    );

    let t = Instant::now();
    let dataset = build_dataset(&env, &settings, 1995, &Silent)?;
    let d = t.elapsed();
    println!(
        "one-position grids, simulated + fused      {:>10.1} ms   {:>9.1} grids/s ({} grids, {} threads)",
        d.as_secs_f64() * 1e3 / dataset.grids.len() as f64,
        dataset.grids.len() as f64 / d.as_secs_f64(),
        dataset.grids.len(),
        rayon::current_num_threads()
    );

    let (a, b) = (&dataset.grids[0].grid, &dataset.grids[1].grid);
    let window = RegistrationWindow::half_grid(a.geometry());
    let tau = 2.0 / 3.0;
    let naive = median(args.reps.min(3), || {
        register_naive(a, b, &placelearn_learner::TernaryMatch { tau }, window)
    });
    let (ta, tb) = (TernaryGrid::new(a, tau)?, TernaryGrid::new(b, tau)?);
    let fast = median(args.reps * 20, || register_ternary(&ta, &tb, window));
    let same = register_naive(a, b, &placelearn_learner::TernaryMatch { tau }, window)?
        == register_ternary(&ta, &tb, window)?;
    println!(
        "ternary registration 64×64, ±32 naive      {:>10.1} µs",
        us(naive)
    );
    println!(
        "ternary registration 64×64, ±32 fast       {:>10.1} µs   {:.0}× faster, identical result: {same}",
        us(fast),
        naive.as_secs_f64() / fast.as_secs_f64()
    );
    let mb = Metric::MoravecBlackwell;
    let (ma, mbb) = (mb.prepare(a), mb.prepare(b));
    let mbt = median(args.reps.min(3), || mb.register(&ma, &mbb, window));
    println!(
        "Moravec/Blackwell registration 64×64, ±32  {:>10.1} µs",
        us(mbt)
    );

    let t = Instant::now();
    let m = ScoreMatrix::compute(&dataset, Metric::default(), window, &Silent)?;
    let d = t.elapsed();
    let pairs = m.len() * (m.len() - 1);
    println!(
        "score matrix, 36 grids (1260 pairs)        {:>10.1} ms   {:>9.1} µs/pair ({} threads)",
        d.as_secs_f64() * 1e3,
        us(d) / pairs as f64,
        rayon::current_num_threads()
    );
    Ok(())
}
