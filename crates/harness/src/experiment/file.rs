//! Experiment files (`experiments/*.toml`): base settings, sweeps over any setting, figures, and
//! the overrides of the quick version; expanded into checked conditions before any work.

use crate::claims::names::Claim;
use crate::error::{HarnessError, Result};
use crate::experiment::environment_source::EnvironmentSource;
use crate::experiment::methods::{Method, MethodTable, parse_methods};
use crate::files::toml_file::{parse_toml, read_text};
use crate::protocol::measure::Measure;
use crate::settings::checked::CheckedSettings;
use crate::settings::error::SettingsError;
use crate::settings::key_lines::line_of_key;
use crate::settings::raw::Settings;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One axis of a sweep: a settings key (e.g. `sonar.error`) and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    /// Dotted key under `[settings]`, e.g. `strategy.positions`.
    pub key: String,
    /// Values, each of the type the key expects.
    pub values: Vec<toml::Value>,
    /// Settings that move with this axis, not swept on their own: each key's array holds one
    /// value per entry of `values` (`with = { "learner.rotation_step_deg" = [1.0, 1.0, 2.5] }`).
    /// They are not columns of the CSV: the axis's value names the condition.
    #[serde(default)]
    pub with: toml::Table,
}

/// What a figure plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FigureKind {
    /// Mean with 95% CI against the number of training cases, one line per series (and per
    /// measure, when `measures` lists several).
    LearningCurve,
    /// Training cases needed to reach `threshold` accuracy against a sweep key (Figure 5b).
    Crossover,
    /// The measure after the last stored case (or `accuracy_area`) against a sweep key `x`,
    /// with 95% CIs over datasets, one line per series.
    Sweep,
    /// Accuracy after the last stored case against the distance from the test grid to the
    /// nearest stored case of its own place, one line per series.
    ByDistance,
    /// Accuracy (or `measure`) against the coverage density, training cases per place per m²
    /// of place, one line per series (studies with `protocol.coverage`).
    ByDensity,
    /// Each place's accuracy after the last stored case against how distinct it is from its
    /// grids alone (its leave-one-out accuracy), one point per place and dataset, one colour per
    /// series (studies with `protocol.coverage`).
    ByDistinctiveness,
    /// Every grid of every dataset recognised by leave-one-out against the others, for the one
    /// condition its `filter` picks: a confusion matrix of places with each place's accuracy and
    /// separation (`<file>.csv` beside the figure).
    Confusion,
    /// An unsupervised study's learned map of dataset 0 (without expectations) over the floor
    /// plan, for the one condition its `filter` picks.
    LearnedMap,
}

impl FigureKind {
    /// The kind's name in experiment files.
    pub fn name(self) -> &'static str {
        match self {
            FigureKind::LearningCurve => "learning-curve",
            FigureKind::Crossover => "crossover",
            FigureKind::Sweep => "sweep",
            FigureKind::ByDistance => "by-distance",
            FigureKind::ByDensity => "by-density",
            FigureKind::ByDistinctiveness => "by-distinctiveness",
            FigureKind::Confusion => "confusion",
            FigureKind::LearnedMap => "learned-map",
        }
    }
}

/// A figure to draw from the study's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureSpec {
    /// Output file stem under the results folder (`fig3a` → `fig3a.png`, `fig3a.svg`).
    pub file: String,
    /// Title above the plot.
    pub title: String,
    /// Kind of figure.
    #[serde(default = "default_kind")]
    pub kind: FigureKind,
    /// Measure on the y axis (learning curves, sweeps).
    #[serde(default = "default_measure")]
    pub measure: Measure,
    /// Several measures of one kind on one learning-curve figure, one line each (instead of
    /// `measure`), e.g. the position error split by recognition outcome.
    #[serde(default)]
    pub measures: Vec<Measure>,
    /// Sweep key whose values make the lines; none = one line.
    #[serde(default)]
    pub series: Option<String>,
    /// Sweep key on the x axis (crossover figures).
    #[serde(default)]
    pub x: Option<String>,
    /// Accuracy level of a crossover figure.
    #[serde(default = "default_threshold")]
    pub threshold: f64,
    /// Only conditions whose sweep values equal these (`{ "strategy.positions" = 1 }`).
    #[serde(default)]
    pub filter: toml::Table,
    /// Draw 95% confidence intervals as error bars.
    #[serde(default = "default_true")]
    pub error_bars: bool,
    /// Sweep figures: the x axis in doublings (log₂ scale, labelled with the values 2, 4, 8, …),
    /// where a growth by a constant step per doubling is a straight line.
    #[serde(default)]
    pub log2_x: bool,
    /// Confusion figures: only this dataset (from 0). Places are pooled by name over the
    /// datasets otherwise, which means something only when every dataset is drawn in one world;
    /// a generated building per dataset names different rooms alike, so there a confusion figure
    /// must pick one dataset.
    #[serde(default)]
    pub dataset: Option<usize>,
}

fn default_kind() -> FigureKind {
    FigureKind::LearningCurve
}
fn default_measure() -> Measure {
    Measure::Accuracy
}
fn default_threshold() -> f64 {
    0.9
}
fn default_true() -> bool {
    true
}

/// What a study does with each condition and dataset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StudyKind {
    /// The paper's learning curves: supervised storage of labelled cases, recognition of test
    /// cases after each stored case (the `protocol` table).
    #[default]
    LearningCurves,
    /// The same protocol run with every method of the file's `[[methods]]` tables (issue 16):
    /// each method is a condition (sweep key [`METHOD_KEY`], slowest), on the same datasets,
    /// partitions and storage orders.
    Baselines,
    /// Places learned without labels on a tour (the `tour` and `unsupervised` tables), with a
    /// topological map and expectations, judged against the hidden true places.
    Unsupervised,
    /// Recent places as context (docs/DECISIONS.md §15): the stops of one tour stored as
    /// labelled cases, the stops of a second tour recognised in order with or without the
    /// recent places (`learner.context`).
    TourContext,
}

/// The condition column of a baselines study that names its method.
pub const METHOD_KEY: &str = "method";

/// A comparison the report states for a study: condition `a` against condition `b` (each
/// picked by its sweep values, as a figure filter), paired by dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContrastSpec {
    /// What the comparison shows, in words (`noise per reading`).
    pub name: String,
    /// The first condition's sweep values.
    pub a: toml::Table,
    /// The second condition's sweep values.
    pub b: toml::Table,
    /// The measure compared: `accuracy` (after the last stored case), `accuracy_area`, or
    /// `loo_accuracy` (how distinct the places are, in studies with `protocol.coverage`).
    #[serde(default = "default_contrast_measure")]
    pub measure: Measure,
}

fn default_contrast_measure() -> Measure {
    Measure::AccuracyArea
}

/// An experiment file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Short name; the CSV is `<name>.csv`.
    pub name: String,
    /// One-line title.
    pub title: String,
    /// What the study does and which claim of the paper it checks.
    #[serde(default)]
    pub description: String,
    /// What the study measures (default: the paper's learning curves).
    #[serde(default)]
    pub kind: StudyKind,
    /// The environment: a file relative to the experiment file (`"../configs/office.toml"`, a
    /// map YAML), or a generated building per dataset (`{ generated = { rooms = 64 } }`).
    pub environment: EnvironmentSource,
    /// Base seed of every random stream of the study.
    pub seed: u64,
    /// Base settings of every condition.
    #[serde(default)]
    pub settings: Settings,
    /// Sweep axes; the conditions are their cartesian product (first axis slowest).
    #[serde(default)]
    pub sweep: Vec<SweepAxis>,
    /// Figures to draw.
    #[serde(default)]
    pub figures: Vec<FigureSpec>,
    /// Settings overrides (`"protocol.runs" = 40`) for the quick version.
    #[serde(default)]
    pub quick: toml::Table,
    /// The paper's claims this study checks (`["4a", "4b", "4c"]`): the report judges each on
    /// the study that lists it.
    #[serde(default)]
    pub claims: Vec<Claim>,
    /// The claims whose departure from the paper this study tests a hypothesis about: the
    /// report cites its numbers under those claims.
    #[serde(default)]
    pub explains: Vec<Claim>,
    /// The condition the others are compared with (sweep values, as a figure filter); the first
    /// condition when empty.
    #[serde(default)]
    pub baseline: toml::Table,
    /// A study that tests the report's model of the cases a place needs where it was not
    /// fitted: its results never fit the model, they are only compared with its predictions.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub predicts: bool,
    /// The comparisons the report cites for this study (under the claims it explains).
    #[serde(default)]
    pub contrasts: Vec<ContrastSpec>,
    /// The methods of a baselines study, one `[[methods]]` table each (see
    /// [`parse_methods`](crate::experiment::parse_methods)); none in other studies.
    #[serde(default)]
    pub methods: Vec<MethodTable>,
}

/// Full scale or the quick version.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// As the file says.
    Full,
    /// With the file's `[quick]` overrides.
    Quick,
}

/// One condition of a study: its sweep values and its checked settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// `(key, value)` of each sweep axis, in axis order (a baselines study's [`METHOD_KEY`]
    /// first).
    pub values: Vec<(String, String)>,
    /// The settings of this condition, checked.
    pub settings: CheckedSettings,
    /// The method of a baselines study's condition; `None` in the paper's studies.
    pub method: Option<Method>,
}

/// A label such as `sonar.error=0.15, strategy.positions=2` (`base` when there is no sweep).
fn label(values: &[(String, String)]) -> String {
    if values.is_empty() {
        return "base".into();
    }
    values
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Condition {
    /// A label such as `sonar.error=0.15, strategy.positions=2` (`base` when there is no sweep).
    pub fn label(&self) -> String {
        label(&self.values)
    }

    /// The value of sweep key `key` in this condition.
    pub fn value(&self, key: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Whether this condition has every sweep value of `filter` (see [`values_match`]).
    pub fn matches(&self, filter: &toml::Table) -> bool {
        filter.iter().all(|(key, want)| {
            self.value(key)
                .is_some_and(|have| values_match(have, &value_label(want)))
        })
    }
}

/// Whether a sweep value (as its label) equals `want`: as labels, or as numbers when both are
/// numeric, so that `1` matches `1.0`. The one comparison of sweep values, used by figure
/// filters and by the report.
pub fn values_match(have: &str, want: &str) -> bool {
    have == want
        || matches!(
            (have.parse::<f64>(), want.parse::<f64>()),
            (Ok(a), Ok(b)) if a == b
        )
}

/// A loaded, checked experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Where it was read from.
    pub path: PathBuf,
    /// The file's content.
    pub file: ExperimentFile,
    /// The environment, its file resolved against the experiment file's folder.
    pub environment: EnvironmentSource,
    /// Conditions in sweep order.
    pub conditions: Vec<Condition>,
}

/// A TOML value as a plain label: strings without quotes.
pub fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Sets dotted `key` in `table` to `value`, creating tables on the way.
fn set_key(
    table: &mut toml::Table,
    key: &str,
    value: toml::Value,
) -> std::result::Result<(), String> {
    let mut parts = key.split('.').peekable();
    let mut t = table;
    while let Some(part) = parts.next() {
        if part.is_empty() {
            return Err(format!("malformed key {key:?}"));
        }
        if parts.peek().is_none() {
            t.insert(part.to_string(), value);
            return Ok(());
        }
        let entry = t
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| format!("key {key:?}: {part:?} is not a table"))?;
    }
    Err(format!("malformed key {key:?}"))
}

impl Experiment {
    /// Reads, parses and checks an experiment file and its environment's place names.
    pub fn load(path: &Path, scale: Scale) -> Result<Self> {
        let text = read_text(path)?;
        let file: ExperimentFile = parse_toml(path, &text)?;
        let base_dir = path.parent().unwrap_or(Path::new("."));
        if let Some(message) = file.environment.missing_file(base_dir) {
            return Err(HarnessError::config(path, message));
        }
        let environment = file.environment.resolved(base_dir);
        // The place names of the first dataset's environment (the same names in every generated
        // building of one description).
        let places: Vec<String> = environment
            .load(file.seed, 0)?
            .places()
            .iter()
            .map(|p| p.name.clone())
            .collect();
        let places: Vec<&str> = places.iter().map(String::as_str).collect();
        let methods = study_methods(path, &text, &file)?;
        let conditions = with_methods(
            expand(&file, scale).map_err(|m| HarnessError::config(path, m))?,
            &methods,
        )
        .into_iter()
        .map(|(values, settings, method)| {
            let settings =
                settings
                    .check(&places)
                    .map_err(|error| HarnessError::InvalidSettings {
                        path: path.to_path_buf(),
                        line: match &error {
                            SettingsError::Invalid { key, .. } => line_of_key(&text, key),
                            _ => None,
                        },
                        condition: label(&values),
                        error: Box::new(error),
                    })?;
            Ok(Condition {
                values,
                settings,
                method,
            })
        })
        .collect::<Result<Vec<_>>>()?;
        if file.kind == StudyKind::Unsupervised
            && let Some(c) = conditions.iter().find(|c| !c.settings.change().is_none())
        {
            return Err(HarnessError::config(
                path,
                format!(
                    "condition [{}]: [settings.change] is not supported by unsupervised studies (tours under change are measured by kind = \"tour-context\")",
                    c.label()
                ),
            ));
        }
        if let Some(c) = conditions
            .iter()
            .find(|c| !c.settings.learner().two_level.is_off())
        {
            let why = match file.kind {
                StudyKind::LearningCurves
                    if conditions.iter().any(|c| c.settings.has_heading()) =>
                {
                    Some(
                        "a study that records heading errors (compass error or rotation search in some condition)",
                    )
                }
                StudyKind::LearningCurves => None,
                StudyKind::Baselines => Some("baselines studies (name the learner as a method)"),
                StudyKind::Unsupervised => Some("unsupervised studies"),
                StudyKind::TourContext => Some(
                    "tour-context studies (a stop is recognised by nearest case or the filter over places)",
                ),
            };
            if let Some(why) = why {
                return Err(HarnessError::config(
                    path,
                    format!(
                        "condition [{}]: learner.two_level = {:?} is not supported by {why}",
                        c.label(),
                        c.settings.learner().two_level.name()
                    ),
                ));
            }
        }
        check_context(path, &file, &conditions)?;
        let keys = condition_keys(&file);
        let is_key = |key: &str| keys.iter().any(|k| k == key);
        for (i, f) in file.figures.iter().enumerate() {
            for key in f.series.iter().chain(f.x.iter()).chain(f.filter.keys()) {
                if !is_key(key) {
                    return Err(HarnessError::config(
                        path,
                        format!(
                            "figures[{i}] ({}) names {key:?}, which is not a sweep key",
                            f.file
                        ),
                    ));
                }
            }
            if f.kind == FigureKind::Confusion && f.dataset.is_none() && !environment.is_shared() {
                return Err(HarnessError::config(
                    path,
                    format!(
                        "figures[{i}] ({}): a confusion figure of a study with a generated building per dataset needs `dataset = N` (rooms of different buildings share names, so they cannot be pooled)",
                        f.file
                    ),
                ));
            }
            let datasets = conditions
                .iter()
                .map(|c| c.settings.protocol().datasets)
                .min()
                .unwrap_or(0);
            if let Some(d) = f.dataset.filter(|&d| d >= datasets) {
                return Err(HarnessError::config(
                    path,
                    format!(
                        "figures[{i}] ({}): dataset = {d}, but the study has {datasets} dataset(s) (0 to {})",
                        f.file,
                        datasets.saturating_sub(1)
                    ),
                ));
            }
            if f.log2_x {
                let x = f.x.as_deref().unwrap_or_default();
                let positive = conditions.iter().all(|c| {
                    c.value(x)
                        .and_then(|v| v.parse::<f64>().ok())
                        .is_some_and(|v| v > 0.0)
                });
                if f.kind != FigureKind::Sweep || !positive {
                    return Err(HarnessError::config(
                        path,
                        format!(
                            "figures[{i}] ({}): log2_x = true needs kind = \"sweep\" and an `x` whose every value is a number above 0",
                            f.file
                        ),
                    ));
                }
            }
            if matches!(f.kind, FigureKind::Crossover | FigureKind::Sweep) && f.x.is_none() {
                return Err(HarnessError::config(
                    path,
                    format!(
                        "figures[{i}] ({}): a {} figure needs `x`",
                        f.file,
                        f.kind.name()
                    ),
                ));
            }
        }
        let unique = |what: String, filter: &toml::Table| -> Result<()> {
            if let Some(key) = filter.keys().find(|k| !is_key(k)) {
                return Err(HarnessError::config(
                    path,
                    format!("{what} names {key:?}, which is not a sweep key"),
                ));
            }
            let n = conditions.iter().filter(|c| c.matches(filter)).count();
            if n != 1 {
                return Err(HarnessError::config(
                    path,
                    format!("{what} must pick exactly one condition; it picks {n}"),
                ));
            }
            Ok(())
        };
        if !file.baseline.is_empty() {
            unique("baseline".into(), &file.baseline)?;
        }
        for (i, f) in file.figures.iter().enumerate() {
            if f.kind == FigureKind::LearnedMap {
                if file.kind != StudyKind::Unsupervised {
                    return Err(HarnessError::config(
                        path,
                        format!(
                            "figures[{i}] ({}): a learned-map figure needs kind = \"unsupervised\"",
                            f.file
                        ),
                    ));
                }
                unique(format!("figures[{i}] ({}).filter", f.file), &f.filter)?;
            }
        }
        for (i, c) in file.contrasts.iter().enumerate() {
            unique(format!("contrasts[{i}].a"), &c.a)?;
            unique(format!("contrasts[{i}].b"), &c.b)?;
            if !matches!(
                c.measure,
                Measure::Accuracy | Measure::AccuracyArea | Measure::LooAccuracy
            ) {
                return Err(HarnessError::config(
                    path,
                    format!(
                        "contrasts[{i}].measure = {:?}: allowed \"accuracy\", \"accuracy_area\" or \"loo_accuracy\" (with protocol.coverage)",
                        c.measure.name()
                    ),
                ));
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            file,
            environment,
            conditions,
        })
    }

    /// The study's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// Whether the study records heading errors: some condition has a heading to estimate
    /// ([`SimulationSettings::has_heading`](crate::settings::SimulationSettings::has_heading)). Then
    /// every condition records them, 0 where the compass is perfect and no rotation is searched;
    /// otherwise none does, and the study's rows are those of the paper's protocol.
    pub fn records_heading(&self) -> bool {
        self.conditions.iter().any(|c| c.settings.has_heading())
    }

    /// The number of stored cases at which a condition's final rows are: the protocol's
    /// `n_train`, or in a tour-context study the first tour's stops (each stored as a case).
    pub fn final_cases(&self, c: &Condition) -> usize {
        match self.file.kind {
            StudyKind::TourContext => c.settings.tour().stops,
            StudyKind::LearningCurves | StudyKind::Baselines | StudyKind::Unsupervised => {
                c.settings.protocol().n_train
            }
        }
    }

    /// The condition keys (the CSV's condition columns): a baselines study's [`METHOD_KEY`],
    /// then the sweep keys in axis order.
    pub fn sweep_keys(&self) -> Vec<String> {
        condition_keys(&self.file)
    }
}

/// `learner.context` belongs to tour-context studies, and those register translation only.
fn check_context(path: &Path, file: &ExperimentFile, conditions: &[Condition]) -> Result<()> {
    let tour = file.kind == StudyKind::TourContext;
    for c in conditions {
        let context = c.settings.learner().context;
        if !tour && !context.is_none() {
            return Err(HarnessError::config(
                path,
                format!(
                    "condition [{}]: learner.context = {:?} needs kind = \"tour-context\" (allowed here: \"none\")",
                    c.label(),
                    context.name()
                ),
            ));
        }
        if tour && c.settings.has_heading() {
            return Err(HarnessError::config(
                path,
                format!(
                    "condition [{}]: tour-context studies register translation only: robot.compass_error_deg and learner.rotation_window_deg must be 0",
                    c.label()
                ),
            ));
        }
    }
    Ok(())
}

/// A baselines study's [`METHOD_KEY`], then the sweep keys in axis order.
fn condition_keys(file: &ExperimentFile) -> Vec<String> {
    let method = (file.kind == StudyKind::Baselines).then(|| METHOD_KEY.to_string());
    method
        .into_iter()
        .chain(file.sweep.iter().map(|a| a.key.clone()))
        .collect()
}

/// The methods of a study, parsed and checked: a baselines study needs `[[methods]]` and no
/// sweep axis named [`METHOD_KEY`]; other studies take no `[[methods]]`.
fn study_methods(path: &Path, text: &str, file: &ExperimentFile) -> Result<Vec<Method>> {
    match file.kind {
        StudyKind::Baselines => {
            if file.sweep.iter().any(|a| a.key == METHOD_KEY) {
                return Err(HarnessError::config(
                    path,
                    format!(
                        "sweep key {METHOD_KEY:?} is the methods' column of a baselines study: list methods as [[methods]] tables"
                    ),
                ));
            }
            parse_methods(path, text, &file.methods)
        }
        StudyKind::LearningCurves | StudyKind::Unsupervised | StudyKind::TourContext
            if !file.methods.is_empty() =>
        {
            Err(HarnessError::config(
                path,
                "[[methods]] tables belong to a study of kind = \"baselines\"",
            ))
        }
        StudyKind::LearningCurves | StudyKind::Unsupervised | StudyKind::TourContext => {
            Ok(Vec::new())
        }
    }
}

/// A raw condition with its method (baselines studies).
type MethodCondition = (Vec<(String, String)>, Settings, Option<Method>);

/// The raw conditions crossed with the methods (each method slowest, its name the first
/// value); the raw conditions themselves when there are no methods.
fn with_methods(raw: Vec<RawCondition>, methods: &[Method]) -> Vec<MethodCondition> {
    if methods.is_empty() {
        return raw.into_iter().map(|(v, s)| (v, s, None)).collect();
    }
    methods
        .iter()
        .flat_map(|m| {
            raw.iter().map(move |(values, settings)| {
                let values = std::iter::once((METHOD_KEY.to_string(), m.name.clone()))
                    .chain(values.iter().cloned())
                    .collect();
                (values, settings.clone(), Some(m.clone()))
            })
        })
        .collect()
}

/// A condition before its settings are checked: `(key, value)` of each sweep axis and the raw
/// settings.
pub type RawCondition = (Vec<(String, String)>, Settings);

/// The sweep values and raw settings of each condition of a file: base settings, then quick
/// overrides, then each sweep combination (first axis slowest).
pub fn expand(
    file: &ExperimentFile,
    scale: Scale,
) -> std::result::Result<Vec<RawCondition>, String> {
    let base = toml::Table::try_from(&file.settings).map_err(|e| format!("settings: {e}"))?;
    let mut base = base;
    if scale == Scale::Quick {
        for (k, v) in &file.quick {
            set_key(&mut base, k, v.clone()).map_err(|e| format!("quick: {e}"))?;
        }
    }
    for (i, axis) in file.sweep.iter().enumerate() {
        if axis.values.is_empty() {
            return Err(format!("sweep[{i}] ({}) has no values", axis.key));
        }
        if file.sweep[..i].iter().any(|a| a.key == axis.key) {
            return Err(format!("sweep[{i}]: key {:?} is swept twice", axis.key));
        }
        for (key, companion) in &axis.with {
            let n = companion.as_array().map(Vec::len);
            if n != Some(axis.values.len()) {
                return Err(format!(
                    "sweep[{i}] ({}): with.{key:?} must be an array of {} values, one per value",
                    axis.key,
                    axis.values.len()
                ));
            }
            if file.sweep.iter().any(|a| &a.key == key) {
                return Err(format!(
                    "sweep[{i}] ({}): with.{key:?} is also a sweep key",
                    axis.key
                ));
            }
        }
    }
    // Each combination: the swept (key, value) pairs, and every setting to apply (the swept
    // ones and their companions).
    type Combo = (Vec<(String, toml::Value)>, Vec<(String, toml::Value)>);
    let mut combos: Vec<Combo> = vec![(vec![], vec![])];
    for axis in &file.sweep {
        combos = combos
            .into_iter()
            .flat_map(|(swept, applied)| {
                axis.values.iter().enumerate().map(move |(j, v)| {
                    let (mut swept, mut applied) = (swept.clone(), applied.clone());
                    swept.push((axis.key.clone(), v.clone()));
                    applied.push((axis.key.clone(), v.clone()));
                    for (key, companion) in &axis.with {
                        let value = companion.as_array().expect("checked above")[j].clone();
                        applied.push((key.clone(), value));
                    }
                    (swept, applied)
                })
            })
            .collect();
    }
    combos
        .into_iter()
        .map(|(combo, applied)| {
            let mut t = base.clone();
            for (k, v) in &applied {
                set_key(&mut t, k, v.clone())?;
            }
            let settings: Settings =
                toml::Value::Table(t)
                    .try_into()
                    .map_err(|e: toml::de::Error| {
                        let at = combo
                            .iter()
                            .map(|(k, v)| format!("{k} = {v}"))
                            .collect::<Vec<_>>()
                            .join(", ");
                        format!("condition [{at}]: {}", e.message().trim())
                    })?;
            let values = combo
                .iter()
                .map(|(k, v)| (k.clone(), value_label(v)))
                .collect();
            Ok((values, settings))
        })
        .collect()
}
