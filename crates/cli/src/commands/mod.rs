//! One module per subcommand: its clap arguments and its `run`.

pub mod grid;
pub mod plot;
pub mod recognize;
pub mod render;
pub mod run;
pub mod scan;
pub mod train;
