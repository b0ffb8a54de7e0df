//! Errors of the harness: every one names the file (and where it can, the line and key) at fault.

use std::path::PathBuf;
use thiserror::Error;

/// What can go wrong while loading configs, running studies or writing results.
#[derive(Debug, Error)]
pub enum HarnessError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A TOML file is malformed or has an unknown key or a value of the wrong type.
    #[error("{path}:{line}:{column}: {message}")]
    Toml {
        /// The file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// The parser's message (it names the key).
        message: String,
    },
    /// A config value is out of its allowed range or inconsistent with others.
    #[error("{path}: {message}")]
    Config {
        /// The file.
        path: PathBuf,
        /// What is wrong: the key, the value, the allowed range.
        message: String,
    },
    /// The settings of one condition of an experiment file were refused.
    #[error("{path}{}: condition [{condition}]: {error}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    InvalidSettings {
        /// The experiment file.
        path: PathBuf,
        /// 1-based line where the refused key is written, when it is.
        line: Option<usize>,
        /// The condition's sweep values (`base` without a sweep).
        condition: String,
        /// What is wrong.
        #[source]
        error: Box<crate::settings::error::SettingsError>,
    },
    /// Settings outside an experiment file (a settings file of the command-line tool) were
    /// refused.
    #[error("{}{error}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Settings {
        /// The settings file, if there is one.
        path: Option<PathBuf>,
        /// What is wrong.
        #[source]
        error: Box<crate::settings::error::SettingsError>,
    },
    /// A CSV file of readings or results is malformed.
    #[error("{path}:{line}: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A plot could not be drawn.
    #[error("plotting {path}: {message}")]
    Plot {
        /// The image file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
    /// The simulator refused.
    #[error(transparent)]
    Sim(#[from] placelearn_sim::SimError),
    /// The grid crate refused.
    #[error(transparent)]
    Grid(#[from] placelearn_grid::GridError),
    /// The learner refused.
    #[error(transparent)]
    Learner(#[from] placelearn_learner::LearnerError),
    /// A place-recognition method of a baselines study could not run on a dataset.
    #[error("method {method}: {message}")]
    Method {
        /// The method's `kind`.
        method: String,
        /// What went wrong.
        message: String,
    },
}

impl HarnessError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        HarnessError::Io {
            path: path.into(),
            source,
        }
    }

    /// A config error in `path`.
    pub fn config(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        HarnessError::Config {
            path: path.into(),
            message: message.into(),
        }
    }
}

/// Result with a [`HarnessError`].
pub type Result<T, E = HarnessError> = std::result::Result<T, E>;
