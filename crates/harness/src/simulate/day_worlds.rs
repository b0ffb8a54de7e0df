//! The worlds a dataset's grids are simulated in (docs/DECISIONS.md §13): the environment as
//! written when the condition has no change, otherwise one rearranged world per day.
//!
//! Every grid's scan plan (positions, heading, compass error) is drawn in the environment as
//! written, so the robot stands at the same poses under every amount of change (paired
//! comparisons). The world of day `k` of the dataset seeded `seed` is
//! [`Environment::rearranged`] with the condition's amounts, keeping the robot's disc clear at
//! every scan position of the dataset's grids on day `k`; object `j` draws from
//! `derive_seed(seed, [STREAM_CHANGE, k, 0, j])` and the new box of place `p` from
//! `[STREAM_CHANGE, k, 1, p]` (`j`, `p` the positions in the environment file). A day whose
//! draws change nothing is the environment itself, with its cache id; a changed world's id is
//! derived from the environment's id and its obstacles' outlines, so worlds share ray casts in
//! the simulation cache only when their geometry is the same.

use crate::error::Result;
use crate::seeds::{STREAM_CHANGE, derive_seed, rng_for};
use crate::settings::checked::SimulationSettings;
use crate::simulate::scan_plan::ScanPlan;
use placelearn_sim::{ChangeStream, Environment};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// The scan plans of a dataset's grids, place-major: grid `index` of the environment's place
/// `places[k]` at position `k · per + index`, in parallel.
pub(crate) fn dataset_plans(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    places: &[usize],
    per: usize,
) -> Result<Vec<ScanPlan>> {
    (0..places.len() * per)
        .into_par_iter()
        .map(|i| ScanPlan::for_grid(env, settings, seed, places[i / per], i % per))
        .collect()
}

/// The world of each day a dataset's grids are taken on, with its simulation-cache id.
#[derive(Debug)]
pub struct DayWorlds<'a> {
    base: (u64, &'a Environment),
    /// The changed worlds by day; a day absent here is the environment as written.
    days: BTreeMap<usize, (u64, Environment)>,
    settings: &'a SimulationSettings,
}

impl<'a> DayWorlds<'a> {
    /// The worlds of a dataset seeded `seed` whose grid `i` (of `per` per place, place-major)
    /// is scanned along `plans[i]`; `env` is the environment as written with its cache id.
    pub fn new(
        env: (u64, &'a Environment),
        settings: &'a SimulationSettings,
        seed: u64,
        plans: &[ScanPlan],
        per: usize,
    ) -> Result<Self> {
        let change = settings.change();
        let mut worlds = Self {
            base: env,
            days: BTreeMap::new(),
            settings,
        };
        if change.is_none() {
            return Ok(worlds);
        }
        let mut clear: BTreeMap<usize, Vec<placelearn_grid::Point2>> = BTreeMap::new();
        for (i, plan) in plans.iter().enumerate() {
            clear
                .entry(change.day_of(i % per))
                .or_default()
                .extend(plan.positions.iter().copied());
        }
        let built = clear
            .into_par_iter()
            .map(|(day, positions)| Ok((day, day_world(env.1, settings, seed, day, &positions)?)))
            .collect::<Result<Vec<_>>>()?;
        for (day, world) in built {
            if let Some(world) = world {
                let id = world_id(env.0, &world);
                worlds.days.insert(day, (id, world));
            }
        }
        Ok(worlds)
    }

    /// The world (with its cache id) grid `index` of a place is simulated in.
    pub fn for_grid(&self, index: usize) -> (u64, &Environment) {
        let day = self.settings.change().day_of(index);
        match self.days.get(&day) {
            Some((id, world)) => (*id, world),
            None => self.base,
        }
    }

    /// The changed worlds, by day (days that changed nothing are absent).
    pub fn changed(&self) -> impl Iterator<Item = (usize, &Environment)> {
        self.days.iter().map(|(day, (_, world))| (*day, world))
    }
}

/// The world grid `index` of every place is simulated in, in the dataset seeded `seed` of the
/// environment's places `places` (indices, in dataset order) with `per` grids each: `None` when
/// it is the environment as written (no change, or the day's draws changed nothing), otherwise
/// the rearranged world of that grid's day, exactly the one
/// [`build_dataset`](crate::simulate::build_dataset) simulates it in (the same scan plans, the
/// same [`DayWorlds`]). Errors when `index` is not below `per` or a scan plan cannot be drawn.
pub fn encounter_world(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    places: &[usize],
    per: usize,
    index: usize,
) -> Result<Option<Environment>> {
    if index >= per {
        return Err(crate::error::HarnessError::Settings {
            path: None,
            error: Box::new(crate::settings::SettingsError::invalid(
                "encounter",
                index,
                format!(
                    "0 to {} (below the grids per place, {per})",
                    per.saturating_sub(1)
                ),
            )),
        });
    }
    let plans = dataset_plans(env, settings, seed, places, per)?;
    let mut worlds = DayWorlds::new((0, env), settings, seed, &plans, per)?;
    let day = settings.change().day_of(index);
    Ok(worlds.days.remove(&day).map(|(_, world)| world))
}

/// The world of day `day` of a dataset (or tour) seeded `seed`: `env` rearranged by the
/// condition's change, keeping the robot's disc clear at `positions` (the scan positions of
/// that day's grids); `None` when the day's draws change nothing (or there is no change).
pub(crate) fn day_world(
    env: &Environment,
    settings: &SimulationSettings,
    seed: u64,
    day: usize,
    positions: &[placelearn_grid::Point2],
) -> Result<Option<Environment>> {
    let change = settings.change();
    if change.is_none() {
        return Ok(None);
    }
    let streams = |s: ChangeStream| {
        let path = match s {
            ChangeStream::Object(j) => [STREAM_CHANGE, day as u64, 0, j as u64],
            ChangeStream::Addition(p) => [STREAM_CHANGE, day as u64, 1, p as u64],
        };
        rng_for(seed, &path)
    };
    let r = env.rearranged(
        &change.amounts(),
        positions,
        settings.robot().radius_m,
        &streams,
    )?;
    Ok((!r.is_unchanged()).then_some(r.environment))
}

/// The cache id of a rearranged world: the environment's id and every obstacle's outline.
fn world_id(base: u64, world: &Environment) -> u64 {
    let mut words = vec![world.obstacles().len() as u64];
    for o in world.obstacles() {
        words.push(o.polygon.vertices().len() as u64);
        for v in o.polygon.vertices() {
            words.extend([v.x.to_bits(), v.y.to_bits()]);
        }
    }
    derive_seed(base, &words)
}
