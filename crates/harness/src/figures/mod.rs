//! Figures of the studies, styled like the paper's (docs/DECISIONS.md §5): learning curves with 95%
//! confidence intervals (Figures 3–5a), the crossover scaling curve (Figure 5b) with its CSV,
//! the office map (Figure 1) and example evidence grids (Figure 2), as PNG and SVG.
//!
//! Drawing uses plotters with the embedded DejaVu Sans font (no system fonts are needed);
//! every file is replaced atomically and every failure is a [`HarnessError::Plot`] or an I/O
//! error naming the file.
//!
//! [`HarnessError::Plot`]: crate::error::HarnessError::Plot

//!
//! May import: `study` and below.

pub(crate) mod canvas;
pub(crate) mod confusion;
pub(crate) mod crossover;
pub(crate) mod csv_plot;
pub(crate) mod curves;
pub(crate) mod environment;
pub(crate) mod grids;
pub(crate) mod layout_layer;
pub(crate) mod learned_map;
pub(crate) mod map_layers;
pub(crate) mod map_layout;
pub(crate) mod room_overlay;
pub(crate) mod select;
pub(crate) mod study_figures;
pub(crate) mod sweep;
#[cfg(test)]
mod tests;

pub use csv_plot::plot_csv;
pub use environment::{draw_office, render_environment};
pub use grids::{draw_example_grids, render_grid_png};
pub use learned_map::render_learned_map;
pub use map_layout::{LayoutEdge, LayoutNode, MapLayout, map_layout};
pub use room_overlay::{OverlayLabel, render_room_overlay};
pub use study_figures::{
    draw_confusions, draw_learned_maps, draw_office_and_grids, draw_study_figures,
};
