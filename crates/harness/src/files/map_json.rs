//! The topological map as JSON in networkx's node-link form: `{"directed": false,
//! "multigraph": false, "graph": {}, "nodes": [{"id": 0, "cases": 4, "x_m": …, "y_m": …}, …],
//! "links": [{"source": 0, "target": 1, "count": 3, "mean_dx_m": …, "mean_dy_m": …}, …]}`, read
//! by `networkx.node_link_graph(data, edges="links")` (networkx ≥ 3.4; older versions read
//! "links" by default). A node's `x_m`, `y_m` (its estimated position) are written when given;
//! files without them read as before.

use crate::error::{HarnessError, Result};
use placelearn_learner::{NodeLink, TopologicalMap};
use std::path::Path;

/// The map as pretty-printed node-link JSON, node `i` at `positions[i]` (metres, east and
/// north) where that is given (`&[]`: no positions).
pub fn map_json(map: &TopologicalMap, positions: &[Option<(f64, f64)>]) -> String {
    serde_json::to_string_pretty(&map.node_link_at(positions))
        .expect("a node-link graph serialises")
        + "\n"
}

/// Reads node-link JSON written by [`map_json`]; errors name the file, line and column.
pub fn read_map_json(path: &Path, text: &str) -> Result<NodeLink> {
    serde_json::from_str(text).map_err(|e| {
        HarnessError::config(
            path,
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })
}
