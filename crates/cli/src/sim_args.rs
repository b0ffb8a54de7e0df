//! The simulation options every subcommand shares: a settings file, the most used settings as
//! flags, and the seed; checked into the harness's [`SimulationSettings`].

use anyhow::Result;
use clap::{Args, ValueEnum};
use placelearn_grid::SensingStrategy;
use placelearn_harness::{
    HarnessError,
    files::load_toml,
    settings::{Settings, SimulationSettings},
};
use std::path::PathBuf;

/// Simulation settings: a settings file and the most used settings as flags.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// Settings file: TOML with the tables `[robot]`, `[sonar]`, `[strategy]`, `[grid]`,
    /// `[sensor_model]` and `[learner]` of an experiment file's settings (every key optional)
    /// [default: the paper's settings: Nomad 200, 16 sonars, halfcone 12.5°, error 0.15, 64 × 64
    /// cells of 0.15 m]
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Relative sonar range error, 0 ≤ ERROR < 1 (overrides sonar.error) [default: 0.15]
    #[arg(long, value_name = "ERROR", allow_negative_numbers = true)]
    pub error: Option<f64>,
    /// Seed of every random choice: positions, headings and sonar noise
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// The sensing strategy as a flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StrategyArg {
    /// 45 ring scans 1° apart from one position
    One,
    /// 45 ring scans at each of two positions at most 1 m apart, in the same place
    Two,
}

impl SimArgs {
    /// The raw settings: the settings file (or the defaults) with the flags applied; a
    /// `[change]` table is refused (only `render --change-seed` draws a changed world).
    pub fn raw_settings(&self, strategy: Option<StrategyArg>) -> Result<Settings> {
        self.load(strategy, false)
    }

    /// The settings file (or the defaults) with the flags applied, checked (every table but the
    /// protocol, which only experiment files use); a `[change]` table is refused.
    pub fn settings(&self, strategy: Option<StrategyArg>) -> Result<SimulationSettings> {
        self.checked(self.load(strategy, false)?)
    }

    /// As [`settings`](Self::settings), but keeping a `[change]` table (checked by the
    /// harness's one check of it), for the one command that draws a changed world.
    pub fn settings_with_change(
        &self,
        strategy: Option<StrategyArg>,
    ) -> Result<SimulationSettings> {
        self.checked(self.load(strategy, true)?)
    }

    /// The settings file (or the defaults) with the flags applied; `[change]` refused unless
    /// `allow_change`, `learner.two_level` always.
    fn load(&self, strategy: Option<StrategyArg>, allow_change: bool) -> Result<Settings> {
        let mut s: Settings = match &self.settings {
            Some(path) => load_toml(path)?,
            None => Settings::default(),
        };
        if !allow_change && !s.change.is_none() {
            anyhow::bail!(
                "{}: [change] (change in the world between days) applies to the datasets of experiment files; the command-line tool simulates the environment as written (`placelearn render --change-seed N` draws a changed world)",
                self.settings
                    .as_ref()
                    .map_or("settings".into(), |p| p.display().to_string())
            );
        }
        if !s.learner.two_level.is_off() {
            anyhow::bail!(
                "{}: learner.two_level applies to the learning-curve studies of experiment files; on the command line use `train --two-level` and `recognize --two-level MODE`",
                self.settings
                    .as_ref()
                    .map_or("settings".into(), |p| p.display().to_string())
            );
        }
        if let Some(e) = self.error {
            s.sonar.error = e;
        }
        s.strategy.positions = match strategy {
            Some(StrategyArg::One) => SensingStrategy::one_position().positions,
            Some(StrategyArg::Two) => SensingStrategy::two_position().positions,
            None => s.strategy.positions,
        };
        Ok(s)
    }

    /// `s` checked (every table but the protocol, which only experiment files use).
    fn checked(&self, s: Settings) -> Result<SimulationSettings> {
        s.check_simulation().map_err(|error| {
            HarnessError::Settings {
                path: self.settings.clone(),
                error: Box::new(error),
            }
            .into()
        })
    }
}
