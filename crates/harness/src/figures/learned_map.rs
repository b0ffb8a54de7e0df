//! A learned topological map drawn over the floor plan it was learned in: each learned place a
//! numbered disc at the mean true position of its stops ([`MapLayout`]), each edge a line
//! labelled with its count, with a legend in words under the title.

use super::canvas::write_figure;
use super::environment::EnvironmentMap;
use crate::error::Result;
use crate::figures::map_layout::MapLayout;
use placelearn_sim::Environment;
use std::path::Path;

/// The legend of a learned map, in words, one line each.
fn legend(layout: &MapLayout) -> Vec<String> {
    vec![
        "blue discs: the learned places, numbered in the order found, each drawn at".into(),
        "the mean true position of its stops (the disc's area grows with its stops)".into(),
        format!(
            "blue lines: moves between stops in two learned places, with how many ({} moves \
             stayed in one place)",
            layout.loops
        ),
    ]
}

/// Draws `layout` over the floor plan of `env` (walls, furniture, the true places in colour),
/// titled `title`, to `path` (PNG or SVG by extension).
pub fn render_learned_map(
    env: &Environment,
    layout: &MapLayout,
    title: &str,
    path: &Path,
) -> Result<()> {
    let map = EnvironmentMap::new(env, &[], None, title.to_string(), Vec::new())
        .with_layout(layout, legend(layout));
    write_figure(&map, path)
}
