//! One module per subcommand: its clap arguments and its `run`.

pub mod generate;
pub mod grid;
pub mod learn;
pub mod merge;
pub mod places;
pub mod plot;
pub mod recognize;
pub mod recognize_method;
pub mod render;
pub mod run;
pub mod scan;
pub mod tour;
pub mod train;
