//! Figures of a study (placeholder until the plotting module lands).

use crate::error::Result;
use crate::experiment::Experiment;
use crate::study::{StudyOutcome, StudyResults, Workbench};
use std::path::Path;

/// Draws the figures an experiment file asks for.
pub fn draw_study_figures(
    _exp: &Experiment,
    _results: &StudyResults,
    _out_dir: &Path,
) -> Result<()> {
    Ok(())
}

/// Draws Figure 1 (the office) and Figure 2 (example grids).
pub fn draw_office_and_grids(
    _wb: &mut Workbench,
    _outcomes: &[(Experiment, StudyOutcome)],
    _out_dir: &Path,
) -> Result<()> {
    Ok(())
}
