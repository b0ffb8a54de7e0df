//! The topological map as JSON in networkx's node-link form: `{"directed": false,
//! "multigraph": false, "graph": {}, "nodes": [{"id": 0, "cases": 4}, …], "links": [{"source":
//! 0, "target": 1, "count": 3, "mean_dx_m": …, "mean_dy_m": …}, …]}`, read by
//! `networkx.node_link_graph(data, edges="links")` (networkx ≥ 3.4; older versions read
//! "links" by default).

use crate::error::{HarnessError, Result};
use placelearn_learner::{NodeLink, TopologicalMap};
use std::path::Path;

/// The map as pretty-printed node-link JSON.
pub fn map_json(map: &TopologicalMap) -> String {
    serde_json::to_string_pretty(&map.node_link()).expect("a node-link graph serialises") + "\n"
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
