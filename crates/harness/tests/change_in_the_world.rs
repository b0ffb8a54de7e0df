//! Change in the world (`[settings.change]`, docs/DECISIONS.md §13): with every amount at zero the
//! grids are exactly those without the table; with change, each grid is simulated in its day's
//! rearranged office from the same poses, the same whichever path builds it; bad values are
//! refused by key and range.

mod common;

use placelearn_harness::files::load_environment;
use placelearn_harness::progress::Silent;
use placelearn_harness::settings::Settings;
use placelearn_harness::simulate::{
    DayWorlds, ScanPlan, SimulationCache, build_dataset, build_sensed_dataset, encounter_world,
    simulate_grid,
};
use placelearn_sim::Environment;

fn office() -> Environment {
    load_environment(&common::office()).unwrap()
}

/// Four places × 3 grids of 9 scans (cheap), sonar error 0.15.
fn small() -> Settings {
    let mut s = Settings::default();
    s.protocol.places = [
        "lower-left-room",
        "lower-right-room",
        "middle-right-room",
        "left-of-table",
    ]
    .map(String::from)
    .to_vec();
    s.protocol.grids_per_place = 3;
    s.protocol.n_train = 8;
    s.protocol.n_test = 2;
    s.strategy.scans_per_position = 9;
    s.sonar.error = 0.15;
    s
}

fn grids(env: &Environment, s: &Settings, seed: u64) -> Vec<placelearn_grid::EvidenceGrid> {
    let checked = s.check_in(env).unwrap();
    build_dataset(env, &checked, seed, &Silent)
        .unwrap()
        .grids
        .into_iter()
        .map(|g| g.grid)
        .collect()
}

/// Zero amounts, whatever the days, give bit for bit the grids of the direct path (the scan
/// plan's readings fused in the environment as written), which every study used before the
/// table existed.
#[test]
fn zero_change_gives_exactly_todays_grids() {
    let env = office();
    let plain = small();
    let mut zero = small();
    zero.change.days = Some(2);
    zero.change.rotation_deg = 0.0;
    let simulation = plain.check_simulation().unwrap();
    let direct: Vec<_> = [
        "lower-left-room",
        "lower-right-room",
        "middle-right-room",
        "left-of-table",
    ]
    .iter()
    .flat_map(|name| {
        let place = env.place_index(name).unwrap();
        let (env, simulation) = (&env, &simulation);
        (0..3).map(move |i| simulate_grid(env, simulation, 17, place, i).unwrap().1)
    })
    .collect();
    assert_eq!(grids(&env, &plain, 17), direct);
    assert_eq!(grids(&env, &zero, 17), direct);
    assert_eq!(
        toml::to_string(&zero.check_simulation().unwrap()).unwrap(),
        toml::to_string(&simulation).unwrap(),
        "no change, no change text"
    );
}

/// Under change the poses are those without it (paired), the grids of rooms with moveable
/// furniture differ, every day's world keeps the robot clear, a rerun gives the same grids, and
/// the sensed dataset (baselines) holds the same grids as the grid dataset.
#[test]
fn changed_grids_come_from_the_same_poses_in_each_days_world() {
    let env = office();
    let mut changed = small();
    changed.change.displacement_m = 1.0;
    changed.change.rotation_deg = 30.0;
    changed.change.removal = 0.25;
    let plain = small().check_in(&env).unwrap();
    let checked = changed.check_in(&env).unwrap();
    let before = build_dataset(&env, &plain, 23, &Silent).unwrap();
    let after = build_dataset(&env, &checked, 23, &Silent).unwrap();
    for (a, b) in before.grids.iter().zip(&after.grids) {
        assert_eq!(a.scan_positions, b.scan_positions);
    }
    let differ = before
        .grids
        .iter()
        .zip(&after.grids)
        .filter(|(a, b)| a.grid != b.grid)
        .count();
    assert!(differ >= 6, "only {differ} of 12 grids changed");
    assert_eq!(grids(&env, &changed, 23), grids(&env, &changed, 23));
    let sensed = build_sensed_dataset(&env, &checked, 23, &Silent).unwrap();
    for (g, c) in after.grids.iter().zip(&sensed.cases) {
        assert_eq!(&g.grid, c.case.grid());
    }
}

/// Each grid is the direct simulation of its plan in its day's world: grid `i` of every place
/// on day `i`, every day's world clear of the robot at that day's positions, fixed objects in
/// place, and worlds of different days different.
#[test]
fn each_grid_is_simulated_in_its_days_world() {
    let env = office();
    let mut changed = small();
    changed.change.displacement_m = 0.5;
    changed.change.removal = 0.5;
    let checked = changed.check_in(&env).unwrap();
    let simulation = checked.simulation();
    let places: Vec<usize> = checked
        .protocol()
        .places
        .iter()
        .map(|n| env.place_index(n).unwrap())
        .collect();
    let plans: Vec<ScanPlan> = places
        .iter()
        .flat_map(|&p| (0..3).map(move |i| (p, i)))
        .map(|(p, i)| ScanPlan::for_grid(&env, simulation, 5, p, i).unwrap())
        .collect();
    let worlds = DayWorlds::new((1, &env), simulation, 5, &plans, 3).unwrap();
    let changed_days: Vec<usize> = worlds.changed().map(|(d, _)| d).collect();
    assert_eq!(changed_days, [0, 1, 2]);
    let octagon = |e: &Environment| {
        e.obstacles()
            .iter()
            .find(|o| o.name == "octagonal table")
            .map(|o| o.polygon.clone())
    };
    for (day, world) in worlds.changed() {
        assert_eq!(octagon(world), octagon(&env), "the fixed table stays");
        assert!(world.obstacles().len() < env.obstacles().len() + 1);
        for (k, plan) in plans.iter().enumerate() {
            if k % 3 == day {
                for &p in &plan.positions {
                    assert!(world.disc_is_free(p, simulation.robot().radius_m));
                }
            }
        }
    }
    let outlines = |d: usize| format!("{:?}", worlds.for_grid(d).1.obstacles());
    assert_ne!(outlines(0), outlines(1));
    let dataset = build_dataset(&env, &checked, 5, &Silent).unwrap();
    let cache = SimulationCache::new();
    for (k, plan) in plans.iter().enumerate() {
        let (place, index) = (places[k / 3], k % 3);
        let world = worlds.for_grid(index).1;
        let readings = plan.readings(
            world,
            simulation,
            &mut ScanPlan::noise_for_grid(5, place, index),
        );
        assert_eq!(
            plan.grid(simulation, &readings).unwrap(),
            dataset.grids[k].grid
        );
        let (_, cached) = cache
            .simulate(
                worlds.for_grid(index),
                simulation,
                plan,
                &mut ScanPlan::noise_for_grid(5, place, index),
            )
            .unwrap();
        assert_eq!(cached, dataset.grids[k].grid);
    }
}

/// `encounter_world` (what `placelearn render --change-seed` draws) is the world the dataset's
/// grid of that encounter is simulated in: every grid of the dataset, simulated from its scan
/// plan in the world `encounter_world` gives for its index, is the dataset's grid.
#[test]
fn the_encounter_world_is_the_one_the_dataset_is_simulated_in() {
    let env = office();
    let mut changed = small();
    changed.change.displacement_m = 1.0;
    changed.change.removal = 0.25;
    let checked = changed.check_in(&env).unwrap();
    let simulation = checked.simulation();
    let places: Vec<usize> = checked
        .protocol()
        .places
        .iter()
        .map(|n| env.place_index(n).unwrap())
        .collect();
    let dataset = build_dataset(&env, &checked, 5, &Silent).unwrap();
    let worlds: Vec<Environment> = (0..3)
        .map(|i| {
            encounter_world(&env, simulation, 5, &places, 3, i)
                .unwrap()
                .expect("every day of this dataset is rearranged")
        })
        .collect();
    let outlines = |e: &Environment| format!("{:?}", e.obstacles());
    assert_ne!(outlines(&worlds[0]), outlines(&env));
    assert_ne!(
        outlines(&worlds[0]),
        outlines(&worlds[1]),
        "each encounter on a day of its own"
    );
    for (k, labelled) in dataset.grids.iter().enumerate() {
        let (place, index) = (places[k / 3], k % 3);
        let plan = ScanPlan::for_grid(&env, simulation, 5, place, index).unwrap();
        let readings = plan.readings(
            &worlds[index],
            simulation,
            &mut ScanPlan::noise_for_grid(5, place, index),
        );
        assert_eq!(plan.grid(simulation, &readings).unwrap(), labelled.grid);
    }
    let e = encounter_world(&env, simulation, 5, &places, 3, 3).unwrap_err();
    assert!(e.to_string().contains("encounter = 3"), "{e}");
    let plain = small().check_in(&env).unwrap();
    assert!(
        encounter_world(&env, plain.simulation(), 5, &places, 3, 1)
            .unwrap()
            .is_none(),
        "no change: the environment as written"
    );
}

/// With `days = 1` every encounter sees the same rearranged world.
#[test]
fn one_day_is_one_world() {
    let env = office();
    let mut s = small();
    s.change.displacement_m = 1.0;
    s.change.days = Some(1);
    let checked = s.check_in(&env).unwrap();
    let plans: Vec<ScanPlan> = (0..3)
        .map(|i| ScanPlan::for_grid(&env, checked.simulation(), 9, 0, i).unwrap())
        .collect();
    let worlds = DayWorlds::new((1, &env), checked.simulation(), 9, &plans, 3).unwrap();
    assert_eq!(worlds.changed().count(), 1);
    let ids: Vec<u64> = (0..3).map(|i| worlds.for_grid(i).0).collect();
    assert!(ids.iter().all(|&id| id == ids[0] && id != 1), "{ids:?}");
}

#[test]
fn bad_change_values_are_refused_by_key_and_range() {
    let env = office();
    type Edit = fn(&mut Settings);
    let cases: [(&str, Edit); 4] = [
        (
            "invalid change.displacement_m = -0.5: allowed range is 0 ≤ displacement_m ≤ 20 (metres)",
            |s| s.change.displacement_m = -0.5,
        ),
        (
            "invalid change.removal = 1.5: allowed range is 0 ≤ removal ≤ 1 (a probability)",
            |s| s.change.removal = 1.5,
        ),
        (
            "invalid change.addition = -0.25: allowed range is 0 ≤ addition ≤ 1 (a probability)",
            |s| s.change.addition = -0.25,
        ),
        (
            "invalid change.days = 0: allowed range is 1 to 10000",
            |s| s.change.days = Some(0),
        ),
    ];
    for (message, edit) in cases {
        let mut s = small();
        edit(&mut s);
        assert_eq!(s.check_in(&env).unwrap_err().to_string(), message);
    }
}

/// An experiment file's `[settings.change]` table is read and checked with its line.
#[test]
fn an_experiment_file_with_a_bad_change_names_the_line() {
    let dir = common::scratch("change-file");
    let path = common::write_experiment(
        &dir,
        "bad-change",
        "[settings.change]\ndisplacement_m = 1.0\nremoval = -0.1\n",
    );
    let e = placelearn_harness::experiment::Experiment::load(
        &path,
        placelearn_harness::experiment::Scale::Full,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("change.removal = -0.1") && e.contains("0 ≤ removal ≤ 1"),
        "{e}"
    );
    assert!(e.contains("bad-change.toml:7:"), "{e}");
}

/// Tours are simulated in the environment as written, so an unsupervised study with change is
/// refused before any work rather than silently ignoring the table.
#[test]
fn unsupervised_studies_refuse_change() {
    let dir = common::scratch("change-tour");
    let path = common::write_experiment(
        &dir,
        "tour-change",
        "kind = \"unsupervised\"\n[settings.change]\nremoval = 0.5\n",
    );
    let e = placelearn_harness::experiment::Experiment::load(
        &path,
        placelearn_harness::experiment::Scale::Full,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("[settings.change] is not supported by unsupervised studies"),
        "{e}"
    );
}
