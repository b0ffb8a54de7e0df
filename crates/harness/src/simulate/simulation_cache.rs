//! Work that conditions of a study can share when they simulate the same scans: the noise-free
//! ranges of a scan position (the ray casts do not depend on the sonar error, so every noise
//! level of a study casts them once), the ray hits they come from (nor do the hits depend on the
//! critical grazing angle, so a sweep over it casts once; up to [`HITS_HELD`] hits are kept, and
//! forgotten between studies), and the summed evidence of a grid's first scan position (a
//! two-position grid starts with exactly the readings of the one-position grid of the same
//! draws, so it only adds its second position).
//!
//! Ranges and evidence are held in groups, one per environment as written (the caller's
//! `group`: a rearranged day's world falls in its environment's group), so that a runner can
//! forget the groups no grid still to come is simulated in ([`SimulationCache::keep_groups`]).
//!
//! Every cache is keyed by content (SHA-256 of everything the value depends on), never by a
//! judgement of which settings matter, and a cached grid is bit for bit the grid of the direct
//! path ([`ScanPlan::readings`] and [`ScanPlan::grid`]; tested).

use crate::error::Result;
use crate::settings::checked::SimulationSettings;
use crate::simulate::scan_plan::ScanPlan;
use placelearn_grid::{Evidence, EvidenceGrid, Pose, SonarReading};
use placelearn_sim::{Environment, RayHit};
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

type Key = [u8; 32];

/// The most ray hits the cache keeps (24 bytes each: about 200 MB); past it, hits are cast
/// again for each critical angle (the results do not depend on what is kept).
pub const HITS_HELD: usize = 1 << 23;

/// Ray hits by scan position, and how many hits they hold in all.
type HitStore = (HashMap<Key, Arc<Vec<Option<RayHit>>>>, usize);

/// Cached values by group (an environment as written) and content key.
type Groups<V> = HashMap<u64, HashMap<Key, Arc<V>>>;

/// The groups a cache keeps and stores into: `None` = every group.
type KeptGroups = Mutex<Option<HashSet<u64>>>;

/// Shared noise-free ranges, ray hits and first-position evidence; safe to use from many threads.
#[derive(Debug, Default)]
pub struct SimulationCache {
    ranges: Mutex<Groups<Vec<Option<f64>>>>,
    hits: Mutex<HitStore>,
    evidence: Mutex<Groups<Evidence>>,
    /// The groups whose noise-free ranges are kept (some grid still to come is simulated in
    /// them: see [`SimulationCache::keep_groups`]); others are cast for their own grid alone.
    ranges_kept: KeptGroups,
    /// The groups whose first-position evidence is kept (some grid still to come can start from
    /// it); others sum each grid's evidence for that grid alone.
    evidence_kept: KeptGroups,
    /// Whether ray hits are cast for their own ranges only (no other critical angle to come:
    /// see [`SimulationCache::hold_ray_hits`]).
    hits_unshared: AtomicBool,
}

/// SHA-256 of a sequence of 64-bit words.
fn digest(words: impl IntoIterator<Item = u64>) -> Key {
    let mut h = Sha256::new();
    for w in words {
        h.update(w.to_le_bytes());
    }
    h.finalize().into()
}

fn pose_words(poses: &[Pose]) -> impl Iterator<Item = u64> + '_ {
    poses.iter().flat_map(|p| {
        [
            p.position.x.to_bits(),
            p.position.y.to_bits(),
            p.heading_rad.to_bits(),
        ]
    })
}

/// Everything the ray hits of the scans at `poses` depend on: the environment, the sonar's cone,
/// rays and range, the ring, and the poses.
fn hit_words<'a>(
    environment_id: u64,
    settings: &SimulationSettings,
    poses: &'a [Pose],
) -> impl Iterator<Item = u64> + 'a {
    let (sonar, robot) = (settings.sonar(), settings.robot());
    [
        environment_id,
        sonar.halfcone_deg.to_bits(),
        sonar.rays_per_cone as u64,
        sonar.max_range_m.to_bits(),
        robot.sonar_count as u64,
        robot.ring_radius_m.to_bits(),
    ]
    .into_iter()
    .chain(pose_words(poses))
}

fn reading_words(readings: &[SonarReading]) -> impl Iterator<Item = u64> + '_ {
    readings.iter().flat_map(|r| {
        [
            r.origin.x.to_bits(),
            r.origin.y.to_bits(),
            r.bearing_rad.to_bits(),
            r.range_m.to_bits(),
            r.halfcone_rad.to_bits(),
            r.max_range_m.to_bits(),
        ]
    })
}

/// Whether `group` is among `kept` (`None` = every group).
fn is_kept(kept: &KeptGroups, group: u64) -> bool {
    kept.lock()
        .expect("cache lock")
        .as_ref()
        .is_none_or(|k| k.contains(&group))
}

/// The value of `key` in `group`, if held.
fn held<V>(groups: &Mutex<Groups<V>>, group: u64, key: &Key) -> Option<Arc<V>> {
    groups
        .lock()
        .expect("cache lock")
        .get(&group)
        .and_then(|g| g.get(key))
        .cloned()
}

/// Holds `value` under `key` in `group` when the group is kept.
fn hold<V>(groups: &Mutex<Groups<V>>, kept: &KeptGroups, group: u64, key: Key, value: &Arc<V>) {
    if is_kept(kept, group) {
        groups
            .lock()
            .expect("cache lock")
            .entry(group)
            .or_default()
            .insert(key, value.clone());
    }
}

impl SimulationCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// How many scan positions' noise-free ranges and grids' first-position evidence the cache
    /// holds.
    pub fn held_counts(&self) -> (usize, usize) {
        fn count<V>(groups: &Mutex<Groups<V>>) -> usize {
            let groups = groups.lock().expect("cache lock");
            groups.values().map(HashMap::len).sum()
        }
        (count(&self.ranges), count(&self.evidence))
    }

    /// Keeps the noise-free ranges of the groups in `ranges` and the first-position evidence of
    /// those in `evidence`, forgets the rest, and from now on stores only into those groups
    /// (grids of other groups are simulated for themselves alone: the same sums in the same
    /// order, so the same grids).
    pub fn keep_groups(&self, ranges: HashSet<u64>, evidence: HashSet<u64>) {
        self.ranges
            .lock()
            .expect("cache lock")
            .retain(|g, _| ranges.contains(g));
        self.evidence
            .lock()
            .expect("cache lock")
            .retain(|g, _| evidence.contains(g));
        *self.ranges_kept.lock().expect("cache lock") = Some(ranges);
        *self.evidence_kept.lock().expect("cache lock") = Some(evidence);
    }

    /// The noise-free ranges of the scans at `poses` in the environment identified by
    /// `environment_id` (the caller's: equal ids must mean equal geometry), cast once.
    fn true_ranges(
        &self,
        group: u64,
        (environment_id, env): (u64, &Environment),
        settings: &SimulationSettings,
        poses: &[Pose],
    ) -> Arc<Vec<Option<f64>>> {
        let sonar = settings.sonar();
        let key = digest(
            [sonar.critical_grazing_deg.to_bits()]
                .into_iter()
                .chain(hit_words(environment_id, settings, poses)),
        );
        if let Some(r) = held(&self.ranges, group, &key) {
            return r;
        }
        let hits = self.ray_hits((environment_id, env), settings, poses);
        let ranges = Arc::new(sonar.true_ranges_from_hits(&hits));
        hold(&self.ranges, &self.ranges_kept, group, key, &ranges);
        ranges
    }

    /// The ray hits of the scans at `poses` ([`placelearn_sim::SonarParams::ray_hits`]), cast
    /// once while the cache holds fewer than [`HITS_HELD`] hits.
    fn ray_hits(
        &self,
        (environment_id, env): (u64, &Environment),
        settings: &SimulationSettings,
        poses: &[Pose],
    ) -> Arc<Vec<Option<RayHit>>> {
        let key = digest(hit_words(environment_id, settings, poses));
        if let Some(h) = self.hits.lock().expect("cache lock").0.get(&key) {
            return h.clone();
        }
        let hits = Arc::new(settings.sonar().ray_hits(env, settings.robot(), poses));
        if self.hits_unshared.load(Ordering::Relaxed) {
            return hits;
        }
        let mut store = self.hits.lock().expect("cache lock");
        if store.1 + hits.len() <= HITS_HELD {
            store.1 += hits.len();
            store.0.insert(key, hits.clone());
        }
        hits
    }

    /// The readings of `plan` (noise from `noise`; true, world-frame readings) and its grid in
    /// the robot's believed frame: the same as
    /// [`ScanPlan::readings`] followed by [`ScanPlan::grid`], with the ray casts and the first
    /// position's evidence shared through the cache (in the group of the environment's own id).
    pub fn simulate(
        &self,
        env: (u64, &Environment),
        settings: &SimulationSettings,
        plan: &ScanPlan,
        noise: &mut ChaCha8Rng,
    ) -> Result<(Vec<SonarReading>, EvidenceGrid)> {
        self.simulate_in(env.0, env, settings, plan, noise)
    }

    /// [`SimulationCache::simulate`] in the world `env` (with its cache id), holding what it
    /// shares in `group`: the id of the environment as written that `env` is a day's world of.
    pub fn simulate_in(
        &self,
        group: u64,
        env: (u64, &Environment),
        settings: &SimulationSettings,
        plan: &ScanPlan,
        noise: &mut ChaCha8Rng,
    ) -> Result<(Vec<SonarReading>, EvidenceGrid)> {
        let poses = plan.poses(settings);
        let per_position = settings.strategy().scans_per_position;
        let mut true_ranges = Vec::with_capacity(poses.len() * settings.robot().sonar_count);
        for chunk in poses.chunks(per_position) {
            true_ranges.extend(
                self.true_ranges(group, env, settings, chunk)
                    .iter()
                    .copied(),
            );
        }
        let readings = settings.sonar().readings_from_true_ranges(
            settings.robot(),
            &poses,
            &true_ranges,
            noise,
        );
        let first = per_position * settings.robot().sonar_count;
        let believed = plan.believed(&readings)?;
        let mut evidence = match is_kept(&self.evidence_kept, group) {
            false => first_position_evidence(settings, plan, &believed[..first])?,
            true => (*self.first_evidence(group, settings, plan, &believed[..first])?).clone(),
        };
        evidence.add(settings.sensor_model(), &believed[first..])?;
        let grid = settings.grid_of(&evidence)?;
        Ok((readings, grid))
    }

    /// The evidence of a plan's first-position readings (as the robot records them), summed
    /// once.
    fn first_evidence(
        &self,
        group: u64,
        settings: &SimulationSettings,
        plan: &ScanPlan,
        readings: &[SonarReading],
    ) -> Result<Arc<Evidence>> {
        let g = settings.geometry();
        let model = settings.sensor_model();
        let key = digest(
            [
                g.rows as u64,
                g.cols as u64,
                g.cell_m.to_bits(),
                plan.positions[0].x.to_bits(),
                plan.positions[0].y.to_bits(),
                model.k_empty.to_bits(),
                model.k_occupied.to_bits(),
                model.range_uncertainty_m.to_bits(),
                model.min_range_m.to_bits(),
                match model.no_echo {
                    placelearn_grid::NoEchoPolicy::Ignore => u64::MAX,
                    placelearn_grid::NoEchoPolicy::ClearTo { range_m } => range_m.to_bits(),
                },
            ]
            .into_iter()
            .chain(reading_words(readings)),
        );
        if let Some(e) = held(&self.evidence, group, &key) {
            return Ok(e);
        }
        let evidence = Arc::new(first_position_evidence(settings, plan, readings)?);
        hold(&self.evidence, &self.evidence_kept, group, key, &evidence);
        Ok(evidence)
    }

    /// Forgets the ray hits, and holds those cast from now on (up to `HITS_HELD`) only when
    /// `hold`: a study whose conditions share one critical angle reads each scan's hits once,
    /// into its ranges, and never again.
    pub fn hold_ray_hits(&self, hold: bool) {
        self.forget_ray_hits();
        self.hits_unshared.store(!hold, Ordering::Relaxed);
    }

    /// Forgets the ray hits: they serve the critical angles of one study's sweep, while the
    /// ranges cast from them stay for every study.
    pub fn forget_ray_hits(&self) {
        *self.hits.lock().expect("cache lock") = HitStore::default();
    }

    /// Forgets everything (to bound memory).
    pub fn clear(&self) {
        self.ranges.lock().expect("cache lock").clear();
        self.forget_ray_hits();
        self.evidence.lock().expect("cache lock").clear();
    }
}

/// The evidence of a plan's first-position readings (as the robot records them), summed.
fn first_position_evidence(
    settings: &SimulationSettings,
    plan: &ScanPlan,
    readings: &[SonarReading],
) -> Result<Evidence> {
    let mut evidence = Evidence::new(settings.geometry(), plan.positions[0])?;
    evidence.add(settings.sensor_model(), readings)?;
    Ok(evidence)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::environment::load_environment;
    use crate::settings::raw::Settings;
    use placelearn_sim::NoiseScope;

    fn office() -> Environment {
        load_environment(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/office.toml"),
        )
        .unwrap()
    }

    /// Cached simulation is bit for bit the direct path, for every noise level, scope and
    /// strategy, in an order where every cache entry is reused.
    #[test]
    fn cached_grids_equal_direct_grids() {
        let env = office();
        let cache = SimulationCache::new();
        for positions in [1, 2] {
            for error in [0.0, 0.15, 0.45] {
                for scope in [
                    NoiseScope::Reading,
                    NoiseScope::Scan,
                    NoiseScope::Transducer,
                ] {
                    let mut raw = Settings::default();
                    raw.strategy.positions = positions;
                    raw.strategy.scans_per_position = 9;
                    raw.sonar.error = error;
                    raw.sonar.noise_scope = scope;
                    let s = raw.check_simulation().unwrap();
                    for (place, index) in [(0, 0), (3, 2)] {
                        let plan = ScanPlan::for_grid(&env, &s, 11, place, index).unwrap();
                        let mut noise = ScanPlan::noise_for_grid(11, place, index);
                        let direct_readings = plan.readings(&env, &s, &mut noise);
                        let direct = plan.grid(&s, &direct_readings).unwrap();
                        let mut noise = ScanPlan::noise_for_grid(11, place, index);
                        let (readings, grid) =
                            cache.simulate((1, &env), &s, &plan, &mut noise).unwrap();
                        assert_eq!(readings, direct_readings);
                        assert_eq!(grid, direct, "{positions} {error} {scope:?}");
                    }
                }
            }
        }
        // Ray casts were shared between noise levels and strategies.
        assert!(cache.held_counts().0 < 2 * 2 * 3 * 3);
    }

    /// Without kept first-position evidence a grid is still bit for bit the direct path's, for
    /// one and two positions, and the cache holds no evidence.
    #[test]
    fn unshared_evidence_gives_the_same_grids() {
        let env = office();
        let cache = SimulationCache::new();
        // The office (cache id 1) keeps its ranges but no evidence.
        cache.keep_groups(HashSet::from([1]), HashSet::new());
        for positions in [1, 2] {
            let mut raw = Settings::default();
            raw.strategy.positions = positions;
            raw.strategy.scans_per_position = 9;
            raw.sonar.error = 0.15;
            let s = raw.check_simulation().unwrap();
            for (place, index) in [(0, 0), (3, 2)] {
                let plan = ScanPlan::for_grid(&env, &s, 11, place, index).unwrap();
                let mut noise = ScanPlan::noise_for_grid(11, place, index);
                let direct = plan.grid(&s, &plan.readings(&env, &s, &mut noise)).unwrap();
                let mut noise = ScanPlan::noise_for_grid(11, place, index);
                let (_, grid) = cache.simulate((1, &env), &s, &plan, &mut noise).unwrap();
                assert_eq!(grid, direct, "{positions} {place} {index}");
            }
        }
        assert_eq!(cache.held_counts().1, 0);
        cache.keep_groups(HashSet::from([1]), HashSet::from([1]));
        let s = Settings::default().check_simulation().unwrap();
        let plan = ScanPlan::for_grid(&env, &s, 11, 0, 0).unwrap();
        let mut noise = ScanPlan::noise_for_grid(11, 0, 0);
        cache.simulate((1, &env), &s, &plan, &mut noise).unwrap();
        assert_eq!(cache.held_counts().1, 1);
    }

    /// Groups not kept hold nothing and give the direct path's grids; kept groups keep what
    /// they hold while the others' entries are forgotten.
    #[test]
    fn only_kept_groups_hold_ranges_and_evidence() {
        let env = office();
        let cache = SimulationCache::new();
        let mut raw = Settings::default();
        raw.strategy.positions = 2;
        raw.strategy.scans_per_position = 9;
        let s = raw.check_simulation().unwrap();
        let grid = |group: u64, index: usize| {
            let plan = ScanPlan::for_grid(&env, &s, 11, 1, index).unwrap();
            let mut noise = ScanPlan::noise_for_grid(11, 1, index);
            let direct = plan.grid(&s, &plan.readings(&env, &s, &mut noise)).unwrap();
            let mut noise = ScanPlan::noise_for_grid(11, 1, index);
            let (_, cached) = cache
                .simulate_in(group, (1, &env), &s, &plan, &mut noise)
                .unwrap();
            assert_eq!(cached, direct, "group {group}, grid {index}");
        };
        cache.keep_groups(HashSet::new(), HashSet::new());
        grid(5, 0);
        assert_eq!(cache.held_counts(), (0, 0));
        cache.keep_groups(HashSet::from([5, 6]), HashSet::from([6]));
        grid(5, 0);
        grid(6, 1);
        // Two positions of each grid; first-position evidence of group 6's grid only.
        assert_eq!(cache.held_counts(), (4, 1));
        grid(6, 1);
        cache.keep_groups(HashSet::from([6]), HashSet::new());
        assert_eq!(cache.held_counts(), (2, 0));
        grid(6, 1);
        assert_eq!(cache.held_counts(), (2, 0));
    }

    /// Without smoothing (absent, or σ = 0 written out) a grid is bit for bit the fused,
    /// clamped evidence of the grid crate's `build_grid`, the path every grid took before
    /// smoothing existed; with σ > 0 the cached and the direct paths give the same smoothed
    /// grid, and it differs from the unsmoothed one.
    #[test]
    fn smoothing_is_off_by_default_and_the_same_on_both_paths() {
        let env = office();
        let cache = SimulationCache::new();
        for positions in [1, 2] {
            let mut raw = Settings::default();
            raw.strategy.positions = positions;
            raw.strategy.scans_per_position = 9;
            raw.sonar.error = 0.15;
            let plain = raw.check_simulation().unwrap();
            let mut zero = raw.clone();
            zero.grid.smooth_sigma_cells = 0.0;
            let zero = zero.check_simulation().unwrap();
            let mut blurred = raw.clone();
            blurred.grid.smooth_sigma_cells = 1.0;
            let blurred = blurred.check_simulation().unwrap();
            let plan = ScanPlan::for_grid(&env, &plain, 5, 2, 1).unwrap();
            let readings = plan.readings(&env, &plain, &mut ScanPlan::noise_for_grid(5, 2, 1));
            let today = placelearn_grid::build_grid(
                plain.geometry(),
                plain.clamp_log_odds(),
                plain.sensor_model(),
                plan.positions[0],
                &readings,
            )
            .unwrap();
            for s in [&plain, &zero] {
                let mut noise = ScanPlan::noise_for_grid(5, 2, 1);
                let (_, cached) = cache.simulate((1, &env), s, &plan, &mut noise).unwrap();
                assert_eq!(cached, today);
                assert_eq!(plan.grid(s, &readings).unwrap(), today);
            }
            let mut noise = ScanPlan::noise_for_grid(5, 2, 1);
            let (_, cached) = cache
                .simulate((1, &env), &blurred, &plan, &mut noise)
                .unwrap();
            let direct = plan.grid(&blurred, &readings).unwrap();
            assert_eq!(cached, direct);
            assert_eq!(
                direct,
                placelearn_grid::smooth_log_odds(today.clone(), 1.0).unwrap()
            );
            assert_ne!(direct, today);
        }
    }

    /// A sweep over the critical angle casts its rays once: the ranges and grids are those of
    /// the direct path for every angle, from one set of ray hits per scan position.
    #[test]
    fn critical_angles_share_their_ray_hits() {
        let env = office();
        let cache = SimulationCache::new();
        let mut echoes = Vec::new();
        for critical in [0.0, 30.0, 60.0] {
            let mut raw = Settings::default();
            raw.strategy.scans_per_position = 9;
            raw.sonar.critical_grazing_deg = critical;
            let s = raw.check_simulation().unwrap();
            let plan = ScanPlan::for_grid(&env, &s, 11, 2, 1).unwrap();
            let mut noise = ScanPlan::noise_for_grid(11, 2, 1);
            let direct_readings = plan.readings(&env, &s, &mut noise);
            let direct = plan.grid(&s, &direct_readings).unwrap();
            let mut noise = ScanPlan::noise_for_grid(11, 2, 1);
            let (readings, grid) = cache.simulate((1, &env), &s, &plan, &mut noise).unwrap();
            assert_eq!(readings, direct_readings, "{critical}");
            assert_eq!(grid, direct, "{critical}");
            echoes.push(readings.iter().filter(|r| r.is_echo()).count());
        }
        // The angle matters (more rays reflect away at steeper angles), yet one set of hits
        // served all three.
        assert!(
            echoes[0] >= echoes[1] && echoes[1] > echoes[2],
            "{echoes:?}"
        );
        assert_eq!(cache.held_counts().0, 3);
        assert_eq!(cache.hits.lock().unwrap().0.len(), 1);
        // Not held, the hits are cast again for a new angle, and the grid is the same.
        cache.hold_ray_hits(false);
        let mut raw = Settings::default();
        raw.strategy.scans_per_position = 9;
        raw.sonar.critical_grazing_deg = 45.0;
        let s = raw.check_simulation().unwrap();
        let plan = ScanPlan::for_grid(&env, &s, 11, 2, 1).unwrap();
        let mut noise = ScanPlan::noise_for_grid(11, 2, 1);
        let direct = plan.grid(&s, &plan.readings(&env, &s, &mut noise)).unwrap();
        let mut noise = ScanPlan::noise_for_grid(11, 2, 1);
        let (_, grid) = cache.simulate((1, &env), &s, &plan, &mut noise).unwrap();
        assert_eq!(grid, direct);
        assert!(cache.hits.lock().unwrap().0.is_empty());
    }

    /// Under compass error the cached grid is still the direct path's, the error is drawn per
    /// grid from its own stream (positions and noise untouched), and the grid differs from the
    /// perfect compass's.
    #[test]
    fn cached_grids_equal_direct_grids_under_compass_error() {
        let env = office();
        let cache = SimulationCache::new();
        for positions in [1, 2] {
            let mut raw = Settings::default();
            raw.strategy.positions = positions;
            raw.strategy.scans_per_position = 9;
            let perfect = raw.check_simulation().unwrap();
            raw.robot.compass_error_deg = 8.0;
            let s = raw.check_simulation().unwrap();
            for (place, index) in [(0, 0), (3, 2)] {
                let plan = ScanPlan::for_grid(&env, &s, 11, place, index).unwrap();
                let straight = ScanPlan::for_grid(&env, &perfect, 11, place, index).unwrap();
                assert_eq!(straight.compass_error_deg, 0.0);
                assert_eq!(plan.positions, straight.positions);
                assert_eq!(plan.heading_rad, straight.heading_rad);
                assert!(plan.compass_error_deg.abs() <= 8.0 && plan.compass_error_deg != 0.0);
                let mut noise = ScanPlan::noise_for_grid(11, place, index);
                let direct_readings = plan.readings(&env, &s, &mut noise);
                let direct = plan.grid(&s, &direct_readings).unwrap();
                let mut noise = ScanPlan::noise_for_grid(11, place, index);
                let (readings, grid) = cache.simulate((1, &env), &s, &plan, &mut noise).unwrap();
                assert_eq!(readings, direct_readings);
                assert_eq!(grid, direct, "{positions} {place} {index}");
                let mut noise = ScanPlan::noise_for_grid(11, place, index);
                let (_, straight_grid) = cache
                    .simulate((1, &env), &perfect, &straight, &mut noise)
                    .unwrap();
                assert_ne!(grid, straight_grid);
            }
        }
    }
}
