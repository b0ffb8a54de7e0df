//! The generated `REPORT.md` (placeholder until the report module lands).

use crate::error::Result;
use crate::experiment::{Experiment, Scale};
use crate::study::StudyOutcome;
use std::path::Path;

/// Writes the report.
pub fn write_report(
    _outcomes: &[(Experiment, StudyOutcome)],
    _scale: Scale,
    _out_dir: &Path,
) -> Result<()> {
    Ok(())
}
