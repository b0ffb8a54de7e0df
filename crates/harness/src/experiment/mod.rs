//! Experiment files: the TOML study description and its sweeps (`file`), the `[[methods]]` tables
//! of a baselines study (`methods`), where a dataset's world comes from (`environment_source`),
//! and conditions in words (`words`). May import: `claims` and below.

pub(crate) mod environment_source;
pub(crate) mod file;
pub(crate) mod methods;
pub(crate) mod words;

pub use environment_source::{EnvironmentSource, GeneratedSpec};
pub use file::{
    Condition, ContrastSpec, Experiment, ExperimentFile, FigureKind, FigureSpec, METHOD_KEY,
    RawCondition, Scale, StudyKind, SweepAxis, expand, value_label, values_match,
};
pub use methods::{Method, MethodTable, method_of_kind, parse_methods};
pub use words::{condition_words, values_in_words};
