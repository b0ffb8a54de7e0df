//! Running a study: for each condition, the dataset and its score matrix (computed once and
//! shared between the conditions and studies that need them), the protocol, and the condition's
//! rows, saved atomically as soon as it is finished so that an interrupted sweep resumes where it
//! stopped.

use crate::error::{HarnessError, Result};
use crate::experiment::file::{Condition, Experiment, StudyKind};
use crate::files::atomic::write_atomic;
use crate::progress::Progress;
use crate::progress::Silent;
use crate::protocol::confusion::Confusion;
use crate::protocol::generalised_scores::GeneralisedScores;
use crate::protocol::learning_curve::{run_protocol_answers, run_protocol_with_heading};
use crate::protocol::measure::Measure;
use crate::protocol::method_answers::MethodAnswers;
use crate::protocol::rows::{CurveRow, StudyTable, curve_rows, pooled_rows};
use crate::protocol::score_matrix::{ScoreMatrix, on_demand_pays};
use crate::protocol::statistics::RunningStats;
use crate::protocol::two_level_answers::TwoLevelAnswers;
use crate::seeds::dataset_seed;
use crate::settings::raw::ProtocolSettings;
use crate::simulate::dataset::{Dataset, build_dataset_sharing};
use crate::simulate::sensed_dataset::{SensedDataset, build_sensed_dataset_sharing};
use crate::simulate::simulation_cache::SimulationCache;
use crate::simulate::tour::{Tour, simulate_tour};
use crate::study::cache_keys::{DatasetKey, MatrixKey, condition_fingerprint, environment_id};
use crate::study::held_counts::HeldCounts;
use crate::study::results::{StudyOutcome, StudyResults};
use crate::study::tour_context::tour_context_rows;
use crate::study::units::{Unit, study_units, units_table};
use crate::study::unsupervised::{LEARNING_TOUR, TEST_TOUR, unsupervised_rows};
use crate::study::wanted::{
    EnvironmentKey, Wanted, condition_identity, condition_registrar, dataset_key, matrix_key,
};
use placelearn_learner::{Metric, RecognizerSpec, RotationWindow};
use placelearn_sim::{BuildingVariation, Environment};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Options of a study run.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Recompute every condition even if an interrupted run left it finished.
    pub force: bool,
    /// Stop after this many freshly computed units (one dataset of one condition each; to test
    /// interruption); `None` = all.
    pub stop_after: Option<usize>,
}

/// Runs studies, keeping the environments, datasets and score matrices it computed so that
/// conditions and studies that need the same ones share them.
#[derive(Default)]
pub struct StudyRunner {
    /// Environments by identity (`EnvironmentSource::identity`) and place shape
    /// (`ProtocolSettings::place_shape_bits`).
    environments: HashMap<EnvironmentKey, Arc<Environment>>,
    datasets: HashMap<DatasetKey, Arc<Dataset>>,
    /// The same datasets with each case's readings, for the baselines' methods.
    sensed: HashMap<DatasetKey, Arc<SensedDataset>>,
    matrices: HashMap<MatrixKey, Arc<ScoreMatrix>>,
    /// Registrations against generalised grids, by dataset and registration (shared by the
    /// two-level conditions of one dataset).
    generalised: HashMap<MatrixKey, Arc<GeneralisedScores>>,
    /// Ray casts and first-position evidence shared by all datasets.
    simulation: SimulationCache,
    /// Tours of unsupervised studies, by environment, grid-making settings, places, stops and
    /// seed.
    tours: HashMap<String, Arc<(Tour, Tour)>>,
    /// What the studies after the one running will ask for ([`StudyRunner::expect_later`]).
    later: Wanted,
}

impl std::fmt::Debug for StudyRunner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StudyRunner")
            .field("environments", &self.environments.len())
            .field("datasets", &self.datasets.len())
            .field("matrices", &self.matrices.len())
            .finish()
    }
}

/// Folder of the finished conditions of an unfinished study (or shard, `<study>.part-I-of-N`).
pub fn partial_dir(out_dir: &Path, study: &str) -> PathBuf {
    out_dir.join(".partial").join(study)
}

/// Removes a finished study's (or shard's) partial folder, and `.partial` itself once empty.
pub(crate) fn remove_partial(partial: &Path) -> Result<()> {
    std::fs::remove_dir_all(partial).map_err(|e| HarnessError::io(partial, e))?;
    if let Some(parent) = partial.parent() {
        let _ = std::fs::remove_dir(parent); // only succeeds when empty
    }
    Ok(())
}

/// The rows of the one condition a saved partial file (of a condition or a shard's unit)
/// holds.
pub(crate) fn read_saved_rows(file: &Path) -> Result<Vec<CurveRow>> {
    Ok(StudyTable::read(file)?
        .conditions
        .into_iter()
        .next()
        .map(|c| c.rows)
        .unwrap_or_default())
}

/// The CSV a study writes: `<out_dir>/<study>.csv`.
pub fn study_csv(out_dir: &Path, study: &str) -> PathBuf {
    out_dir.join(format!("{study}.csv"))
}

/// A condition's per-dataset rows followed by the rows pooled over its datasets: the order of
/// the study CSV.
pub fn with_pooled_rows(mut rows: Vec<CurveRow>) -> Vec<CurveRow> {
    let pooled = pooled_rows(&rows);
    rows.extend(pooled);
    rows
}

/// The fingerprint of each condition of an experiment (environment, settings, seed, version,
/// and whether the study records heading errors): the key of its saved partial results.
pub fn condition_fingerprints(exp: &Experiment) -> Result<Vec<String>> {
    let env_bytes = exp.environment.fingerprint_bytes()?;
    let env_name = exp.environment.to_string();
    Ok(exp
        .conditions
        .iter()
        .map(|c| {
            let method = c.method.as_ref().map(|m| &m.spec);
            condition_fingerprint(
                &env_name,
                &env_bytes,
                &c.settings,
                exp.file.seed,
                method,
                exp.records_heading(),
            )
        })
        .collect())
}

impl StudyRunner {
    /// A runner with empty caches.
    pub fn new() -> Self {
        Self::default()
    }

    /// Tells the runner what the studies to run after the next ones will ask for, so that what
    /// they share with it is kept while the rest is forgotten ([`Wanted`]).
    pub fn expect_later(&mut self, later: Wanted) {
        self.later = later;
    }

    /// Forgets every environment, cached dataset, sensed dataset and matrix that nothing `wanted`
    /// can use, and the simulation cache's ranges and first-position evidence of every environment no
    /// wanted dataset still has to be simulated in ([`Wanted::groups_to_simulate`]); the freed
    /// memory goes back to the operating system.
    fn forget_unwanted(&mut self, wanted: &Wanted) {
        self.environments.retain(|k, _| wanted.keeps_environment(k));
        self.datasets.retain(|k, _| wanted.keeps_dataset(k));
        self.sensed.retain(|k, _| wanted.keeps_dataset(k));
        self.matrices.retain(|k, _| wanted.keeps_matrix(k));
        self.generalised.retain(|k, _| wanted.keeps_matrix(k));
        let (ranges, evidence) = wanted.groups_to_simulate(
            |k| self.datasets.contains_key(k) || self.datasets.keys().any(|c| k.is_prefix_of(c)),
            |k| self.sensed.contains_key(k),
        );
        self.simulation.keep_groups(ranges, evidence);
        super::freed_memory::return_freed_memory();
    }

    /// How many environments, datasets and score matrices the runner holds, and how many scan positions'
    /// noise-free ranges and grids' first-position evidence its simulation cache holds.
    pub fn held_counts(&self) -> HeldCounts {
        let (ranges, first_evidence) = self.simulation.held_counts();
        HeldCounts {
            environments: self.environments.len(),
            datasets: self.datasets.len() + self.sensed.len(),
            matrices: self.matrices.len(),
            ranges,
            first_evidence,
        }
    }

    /// Dataset `d`'s environment of a study, loaded (or generated) once.
    pub fn environment(&mut self, exp: &Experiment, d: usize) -> Result<Arc<Environment>> {
        self.shaped_environment(
            exp,
            d,
            &ProtocolSettings::default(),
            &BuildingVariation::default(),
        )
    }

    /// Dataset `d`'s environment with its place regions shaped by the protocol (scaled by
    /// `place_scale`, or cut to `place_radius_m` about their centres), built once.
    fn shaped_environment(
        &mut self,
        exp: &Experiment,
        d: usize,
        protocol: &ProtocolSettings,
        variation: &BuildingVariation,
    ) -> Result<Arc<Environment>> {
        let shape = protocol.place_shape_bits();
        let key = (
            exp.environment.varied_identity(exp.file.seed, d, variation),
            shape,
        );
        if let Some(e) = self.environments.get(&key) {
            return Ok(e.clone());
        }
        let env = if shape == ProtocolSettings::default().place_shape_bits() {
            Arc::new(exp.environment.load_varied(exp.file.seed, d, variation)?)
        } else {
            let file = self.shaped_environment(exp, d, &ProtocolSettings::default(), variation)?;
            Arc::new(match protocol.place_radius_m {
                Some(r) => file
                    .with_places_within(r)
                    .map_err(|e| HarnessError::config(&exp.path, e.to_string()))?,
                None => file.with_places_scaled(protocol.place_scale),
            })
        };
        self.environments.insert(key, env.clone());
        Ok(env)
    }

    /// The environment dataset `d` of a condition is drawn in: the experiment's (dataset `d`'s
    /// building, when generated), with the condition's place shape.
    pub fn condition_environment(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
    ) -> Result<Arc<Environment>> {
        self.shaped_environment(exp, d, c.settings.protocol(), c.settings.building())
    }

    /// Checks, before any work, that the robot fits somewhere in every place of every condition
    /// (a place filled by furniture, or too narrow for the robot's disc, would otherwise be found
    /// only when its first grid is simulated).
    pub fn check_places(&mut self, exp: &Experiment) -> Result<()> {
        let mut checked: Vec<(String, String, u64, [u64; 2])> = Vec::new();
        // A shared environment is checked once; generated buildings, each dataset's.
        let datasets = |c: &Condition| match exp.environment.is_shared() {
            true => 1,
            false => c.settings.protocol().datasets,
        };
        for (c, d) in exp
            .conditions
            .iter()
            .flat_map(|c| (0..datasets(c)).map(move |d| (c, d)))
        {
            let env = self.condition_environment(exp, c, d)?;
            let robot = *c.settings.robot();
            let protocol = c.settings.protocol();
            let (shape_key, shape_value) = match protocol.place_radius_m {
                Some(r) => ("protocol.place_radius_m", r),
                None => ("protocol.place_scale", protocol.place_scale),
            };
            for name in &protocol.places {
                let key = (
                    condition_identity(exp, c, d),
                    name.clone(),
                    robot.radius_m.to_bits(),
                    protocol.place_shape_bits(),
                );
                if checked.contains(&key) {
                    continue;
                }
                let place = env.place(name)?;
                let mut rng =
                    crate::seeds::rng_for(exp.file.seed, &[crate::seeds::STREAM_PLACE_CHECK]);
                placelearn_sim::sample_position(&env, &robot, place, &mut rng).map_err(|e| {
                    HarnessError::config(
                        &exp.path,
                        format!(
                            "{e} (robot radius {} m, {shape_key} = {shape_value}); enlarge the place, raise {shape_key} or move the furniture",
                            robot.radius_m
                        ),
                    )
                })?;
                checked.push(key);
            }
        }
        Ok(())
    }

    /// Dataset `d` of a condition, simulated once.
    pub fn dataset(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
        progress: &dyn Progress,
    ) -> Result<(DatasetKey, Arc<Dataset>)> {
        let (seed, identity, key) = dataset_key(exp, c, d);
        if let Some(d) = self.datasets.get(&key) {
            return Ok((key, d.clone()));
        }
        // A prefix is sliced afresh when asked for (not held beside the dataset it is cut from).
        if let Some(bigger) = self.datasets.iter().find(|(k, _)| key.is_prefix_of(k)) {
            let d = Arc::new(bigger.1.prefix(key.places.len()));
            return Ok((key, d));
        }
        let env = self.condition_environment(exp, c, d)?;
        let environment_id = environment_id(&identity);
        let d = Arc::new(build_dataset_sharing(
            &env,
            environment_id,
            &c.settings,
            seed,
            &self.simulation,
            progress,
        )?);
        self.datasets.insert(key.clone(), d.clone());
        Ok((key, d))
    }

    /// Dataset `d` of a condition with every case's readings, simulated once (through the same
    /// simulation cache as [`StudyRunner::dataset`], so its grids are that dataset's).
    pub fn sensed_dataset(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
        progress: &dyn Progress,
    ) -> Result<Arc<SensedDataset>> {
        let (seed, identity, key) = dataset_key(exp, c, d);
        if let Some(d) = self.sensed.get(&key) {
            return Ok(d.clone());
        }
        let env = self.condition_environment(exp, c, d)?;
        let environment_id = environment_id(&identity);
        let d = Arc::new(build_sensed_dataset_sharing(
            &env,
            environment_id,
            &c.settings,
            seed,
            &self.simulation,
            progress,
        )?);
        self.sensed.insert(key, d.clone());
        Ok(d)
    }

    /// The score matrix of dataset `d` of a condition under its metric and window, computed
    /// once.
    pub fn matrix(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
        progress: &dyn Progress,
    ) -> Result<(Arc<Dataset>, Arc<ScoreMatrix>)> {
        let registrar = (c.settings.metric(), c.settings.rotations());
        self.matrix_with(exp, c, d, registrar, progress)
    }

    /// The score matrix of dataset `d` of a condition under `metric`, the condition's window and
    /// `rotations`, computed once.
    fn matrix_with(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
        (metric, rotations): (Metric, RotationWindow),
        progress: &dyn Progress,
    ) -> Result<(Arc<Dataset>, Arc<ScoreMatrix>)> {
        let (dataset_key, dataset) = self.dataset(exp, c, d, progress)?;
        let key = matrix_key(dataset_key, c, (metric, rotations));
        if let Some(m) = self.matrices.get(&key) {
            return Ok((dataset, m.clone()));
        }
        let bigger = self
            .matrices
            .iter()
            .find(|(k, _)| k.same_registration(&key) && key.dataset.is_prefix_of(&k.dataset));
        if let Some((_, m)) = bigger {
            let m = Arc::new(m.prefix(dataset.grids.len()));
            return Ok((dataset, m));
        }
        // Where it pays, each cell is registered when first asked for, most only above a floor
        // (`protocol/deciding_offers.rs`); the same registrations either way.
        let lazy = rotations.is_off()
            && on_demand_pays(
                metric,
                c.settings.protocol(),
                dataset.places.len(),
                dataset.grids.len(),
            );
        let m = Arc::new(match lazy {
            true => ScoreMatrix::lazy(&dataset, metric, c.settings.window())?,
            false => ScoreMatrix::compute_rotated(
                &dataset,
                metric,
                c.settings.window(),
                rotations,
                progress,
            )?,
        });
        self.matrices.insert(key, m.clone());
        Ok((dataset, m))
    }

    /// Computes one condition's rows: the rows of each of its datasets, then the rows pooled
    /// over datasets.
    pub fn run_condition(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        progress: &dyn Progress,
    ) -> Result<Vec<CurveRow>> {
        let datasets = c.settings.protocol().datasets;
        progress.begin(&format!("{} [{}]", exp.name(), c.label()), datasets as u64);
        let mut rows = Vec::new();
        for d in 0..datasets {
            rows.extend(self.dataset_rows(exp, c, d)?);
            progress.advance(1);
        }
        progress.end();
        Ok(with_pooled_rows(rows))
    }

    /// The study's measurement inside dataset `d` of a condition (by the study's kind): the
    /// unit of work a shard computes.
    pub fn dataset_rows(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
    ) -> Result<Vec<CurveRow>> {
        match exp.file.kind {
            StudyKind::LearningCurves => self.learning_curve_rows(exp, c, d),
            StudyKind::Baselines => self.baseline_rows(exp, c, d),
            StudyKind::Unsupervised => self.unsupervised_rows(exp, c, d),
            StudyKind::TourContext => {
                let tours = self.tours(exp, c, d)?;
                tour_context_rows(&c.settings, &tours.0, &tours.1, d)
            }
        }
    }

    /// The paper's protocol inside dataset `d` with the condition's method: the evidence-grid
    /// library through the dataset's score matrix (as in the paper's studies), every other
    /// method through [`MethodAnswers`] on the same cases; the partitions and storage orders
    /// are the same for every method.
    fn baseline_rows(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
    ) -> Result<Vec<CurveRow>> {
        let method = c.method.as_ref().ok_or_else(|| {
            HarnessError::config(
                &exp.path,
                format!("condition [{}] has no method", c.label()),
            )
        })?;
        let seed = dataset_seed(exp.file.seed, d);
        let protocol = c.settings.protocol();
        let curve = match (condition_registrar(exp, c), method.spec) {
            (Some(registrar), RecognizerSpec::EvidenceGrid { .. }) => {
                let (dataset, matrix) = self.matrix_with(exp, c, d, registrar, &Silent)?;
                let heading = |t, s| matrix.heading_correction_deg(t, s);
                run_protocol_with_heading(
                    &dataset,
                    &c.settings.geometry(),
                    protocol,
                    seed,
                    matrix.as_ref(),
                    exp.records_heading()
                        .then_some(&heading as &(dyn Fn(usize, usize) -> f64 + Sync)),
                )
            }
            (_, spec) => {
                if protocol.competing_cases.is_some() {
                    return Err(HarnessError::config(
                        &exp.path,
                        format!(
                            "condition [{}]: protocol.competing_cases caps the evidence-grid library's competing cases; method {} does not recognise by stored cases' scores",
                            c.label(),
                            method.name
                        ),
                    ));
                }
                let (_, dataset) = self.dataset(exp, c, d, &Silent)?;
                let cases = self.sensed_dataset(exp, c, d, &Silent)?;
                let answers = MethodAnswers::new(&spec, c.settings.window(), cases)?;
                answers.check_aligned(&dataset)?;
                run_protocol_answers(&dataset, protocol, seed, &|test, train| {
                    answers.answers(test, train)
                })?
            }
        };
        Ok(curve_rows(&curve, d))
    }

    /// The learning and test tours of dataset `d` of a condition, simulated once (conditions
    /// that differ only in drift or in the learner share them).
    pub fn tours(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
    ) -> Result<Arc<(Tour, Tour)>> {
        let seed = dataset_seed(exp.file.seed, d);
        let identity = condition_identity(exp, c, d);
        let t = c.settings.tour();
        let key = format!(
            "{identity}|{}|{:?}|{}|{}|{seed}",
            DatasetKey::new(&identity, &c.settings, seed).grid_making,
            crate::simulate::dataset::dataset_places(c.settings.protocol(), seed),
            t.stops,
            t.raster_cell_m.to_bits(),
        );
        if let Some(t) = self.tours.get(&key) {
            return Ok(t.clone());
        }
        let env = self.condition_environment(exp, c, d)?;
        let places = crate::simulate::dataset::dataset_places(c.settings.protocol(), seed)
            .iter()
            .map(|name| env.place_index(name))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let tour = |index| simulate_tour(&env, &c.settings, t, &places, seed, index);
        let tours = Arc::new((tour(LEARNING_TOUR)?, tour(TEST_TOUR)?));
        self.tours.insert(key, tours.clone());
        Ok(tours)
    }

    /// Unsupervised place learning inside dataset `d` of a condition.
    fn unsupervised_rows(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
    ) -> Result<Vec<CurveRow>> {
        let tours = self.tours(exp, c, d)?;
        unsupervised_rows(&c.settings, &tours.0, &tours.1, d)
    }

    /// The paper's protocol inside dataset `d` of a condition (with the two-level learner when
    /// `learner.two_level` is not off).
    fn learning_curve_rows(
        &mut self,
        exp: &Experiment,
        c: &Condition,
        d: usize,
    ) -> Result<Vec<CurveRow>> {
        let (dataset, matrix) = self.matrix(exp, c, d, &Silent)?;
        let learner = c.settings.learner();
        if !learner.two_level.is_off() {
            let key = MatrixKey::new(dataset_key(exp, c, d).2, &c.settings);
            let scores = self.generalised.entry(key).or_default().clone();
            let two = TwoLevelAnswers::new(
                &dataset,
                (&matrix, scores),
                (c.settings.metric(), c.settings.window()),
                (learner.two_level, learner.prior_places, learner.tau),
                c.settings.geometry(),
            );
            let seed = dataset_seed(exp.file.seed, d);
            let curve = run_protocol_answers(&dataset, c.settings.protocol(), seed, &|t, s| {
                two.answers(t, s)
            })?;
            return Ok(curve_rows(&curve, d));
        }
        let heading = |t, s| matrix.heading_correction_deg(t, s);
        let curve = run_protocol_with_heading(
            &dataset,
            &c.settings.geometry(),
            c.settings.protocol(),
            dataset_seed(exp.file.seed, d),
            matrix.as_ref(),
            exp.records_heading()
                .then_some(&heading as &(dyn Fn(usize, usize) -> f64 + Sync)),
        );
        let mut rows = curve_rows(&curve, d);
        if c.settings.protocol().coverage {
            let env = self.condition_environment(exp, c, d)?;
            rows.push(place_area_row(&env, &dataset, d, curve.points.len())?);
            rows.extend(loo_accuracy_rows(&dataset, &matrix, d, curve.points.len()));
        }
        Ok(rows)
    }

    /// Runs every condition of a study, dataset by dataset: all conditions of dataset 0, then
    /// of dataset 1, … ([`study_units`]), so that what one dataset's conditions share (its
    /// grids, the matrix a smaller set of places is sliced from) is held for one dataset at a
    /// time: before each dataset's first unit to compute goes what its units, the units after
    /// them, the figures and the later studies cannot use. Each finished unit (one dataset of
    /// one condition) is written to `<out_dir>/.partial/<study>/` at once; a rerun reuses them
    /// (unless `force`), and the folder is removed when the study completes. Returns `Ok(None)`
    /// when stopped early by `options.stop_after`.
    pub fn run_study(
        &mut self,
        exp: &Experiment,
        out_dir: &Path,
        options: RunOptions,
        progress: &dyn Progress,
    ) -> Result<Option<StudyOutcome>> {
        let start = Instant::now();
        self.check_places(exp)?;
        // Ray hits serve a sweep over the critical angle, and only the study's own.
        let angles: std::collections::HashSet<u64> = exp
            .conditions
            .iter()
            .map(|c| {
                c.settings
                    .simulation()
                    .sonar()
                    .critical_grazing_deg
                    .to_bits()
            })
            .collect();
        self.simulation.hold_ray_hits(angles.len() > 1);
        let partial = partial_dir(out_dir, exp.name());
        if options.force && partial.exists() {
            std::fs::remove_dir_all(&partial).map_err(|e| HarnessError::io(&partial, e))?;
        }
        let fingerprints = condition_fingerprints(exp)?;
        let units = study_units(exp);
        let file_of = |u: &Unit| {
            partial.join(format!(
                "{:03}-{}-{}.csv",
                u.condition, u.dataset, fingerprints[u.condition]
            ))
        };
        let done: Vec<bool> = units.iter().map(|u| file_of(u).exists()).collect();
        // What each unit still to compute asks for; before a dataset's first unit to compute,
        // the runner forgets what neither its units, the units after them, the study's figures
        // nor the later studies can use.
        let wants: Vec<Option<Wanted>> = units
            .iter()
            .zip(&done)
            .map(|(u, &done)| {
                (!done).then(|| Wanted::of_unit(exp, &exp.conditions[u.condition], u.dataset))
            })
            .collect();
        let mut after_study = self.later.clone();
        after_study.extend(&Wanted::of_figures(exp));
        let wanted_from = |i: usize| {
            let mut w = after_study.clone();
            for want in wants[i..].iter().flatten() {
                w.extend(want);
            }
            w
        };
        let mut rows: Vec<Vec<CurveRow>> = vec![Vec::new(); exp.conditions.len()];
        let (mut resumed, mut computed) = (0, 0);
        let mut forgot_before = None;
        let datasets = units.last().map_or(0, |u| u.dataset + 1);
        for (i, u) in units.iter().enumerate() {
            let file = file_of(u);
            if i == 0 || units[i - 1].dataset != u.dataset {
                if i > 0 {
                    progress.end();
                }
                let wave = units.iter().filter(|v| v.dataset == u.dataset).count();
                progress.begin(
                    &format!(
                        "{}: dataset {}/{datasets} ({wave} conditions)",
                        exp.name(),
                        u.dataset + 1
                    ),
                    wave as u64,
                );
            }
            let unit_rows = if done[i] {
                resumed += 1;
                read_saved_rows(&file)?
            } else {
                // Once per dataset, before its first unit to compute: forgetting weighs every
                // key the later studies want, and malloc_trim walks the whole heap.
                if forgot_before != Some(u.dataset) {
                    forgot_before = Some(u.dataset);
                    self.forget_unwanted(&wanted_from(i));
                }
                if options.stop_after == Some(computed) {
                    progress.end();
                    return Ok(None);
                }
                let c = &exp.conditions[u.condition];
                let r = self.dataset_rows(exp, c, u.dataset)?;
                write_atomic(
                    &file,
                    units_table(exp, &[(*u, r.clone())]).to_csv().as_bytes(),
                )?;
                computed += 1;
                r
            };
            rows[u.condition].extend(unit_rows);
            progress.advance(1);
        }
        if !units.is_empty() {
            progress.end();
        }
        // What only this study's units wanted goes now, before its figures are drawn.
        self.forget_unwanted(&after_study);
        if resumed > 0 {
            progress.note(&format!(
                "{}: resumed {resumed} finished unit(s) (a dataset of a condition each) of an interrupted run",
                exp.name()
            ));
        }
        let results = StudyResults {
            name: exp.name().to_string(),
            keys: exp.sweep_keys(),
            seed: exp.file.seed,
            conditions: exp
                .conditions
                .iter()
                .cloned()
                .zip(rows.into_iter().map(with_pooled_rows))
                .collect(),
        };
        write_atomic(&study_csv(out_dir, exp.name()), results.to_csv().as_bytes())?;
        remove_partial(&partial)?;
        Ok(Some(StudyOutcome {
            results,
            elapsed: start.elapsed(),
            resumed,
        }))
    }
}

/// The [`Measure::PlaceAreaM2`] row of dataset `d`: the mean area of its places' regions (as the
/// protocol shapes them), `n` the number of places.
fn place_area_row(
    env: &Environment,
    dataset: &Dataset,
    d: usize,
    n_train: usize,
) -> Result<CurveRow> {
    let mut areas = RunningStats::default();
    for name in &dataset.places {
        areas.push(env.place(name)?.region.signed_area().abs());
    }
    Ok(CurveRow {
        dataset: Some(d),
        n_train,
        measure: Measure::PlaceAreaM2,
        n: areas.count(),
        mean: areas.mean(),
        ci95: areas.ci95(),
    })
}

/// The [`Measure::LooAccuracy`] row of dataset `d` (how distinct its places are from its grids
/// alone: each place's leave-one-out accuracy, [`Confusion`], averaged over the places), and a
/// [`Measure::LooAccuracyPlace`] row per place.
fn loo_accuracy_rows(
    dataset: &Dataset,
    matrix: &ScoreMatrix,
    d: usize,
    n_train: usize,
) -> Vec<CurveRow> {
    let mut confusion = Confusion::default();
    confusion.add_dataset(dataset, matrix);
    let row = |measure, stats: &RunningStats| CurveRow {
        dataset: Some(d),
        n_train,
        measure,
        n: stats.count(),
        mean: stats.mean(),
        ci95: stats.ci95(),
    };
    let mut places = RunningStats::default();
    let mut rows = Vec::new();
    // A fresh confusion numbers the places in the dataset's order.
    for p in 0..confusion.places.len() {
        // Each of the place's grids, 1 when recognised as its own place.
        let mut one = RunningStats::default();
        let grids: u64 = confusion.counts[p].iter().sum();
        for g in 0..grids {
            one.push(f64::from(u8::from(g < confusion.counts[p][p])));
        }
        places.push(confusion.accuracy(p));
        let index = u16::try_from(p).expect("at most 65535 places");
        rows.push(row(Measure::LooAccuracyPlace(index), &one));
    }
    rows.insert(0, row(Measure::LooAccuracy, &places));
    rows
}
