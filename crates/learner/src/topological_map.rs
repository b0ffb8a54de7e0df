//! The topological map of unsupervised place learning: learned places are nodes, and an edge
//! joins the places of two consecutive stops, with how often that happened and the mean
//! odometry between them. Written as a node-link graph that networkx's `node_link_graph` reads.

use serde::{Deserialize, Serialize};

/// An undirected edge between places `a ≤ b`; translations are kept in the direction a → b.
#[derive(Debug, Clone, PartialEq)]
pub struct MapEdge {
    /// The first place (the smaller id).
    pub a: usize,
    /// The second place.
    pub b: usize,
    /// Number of moves between them (either way).
    pub count: usize,
    sum_odometry_m: (f64, f64),
    sum_frame_m: (f64, f64),
}

impl MapEdge {
    /// Mean odometry translation of the moves, metres, in the direction a → b.
    pub fn mean_odometry_m(&self) -> (f64, f64) {
        let n = self.count as f64;
        (self.sum_odometry_m.0 / n, self.sum_odometry_m.1 / n)
    }

    /// Mean translation from place a's frame (its first case's centre) to place b's, metres.
    pub fn mean_frame_m(&self) -> (f64, f64) {
        let n = self.count as f64;
        (self.sum_frame_m.0 / n, self.sum_frame_m.1 / n)
    }
}

/// Places (nodes, with their number of cases) and the moves between them (edges).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TopologicalMap {
    cases: Vec<usize>,
    edges: Vec<MapEdge>,
}

impl TopologicalMap {
    /// Adds a place without cases; returns its id (0, 1, …).
    pub fn add_place(&mut self) -> usize {
        self.cases.push(0);
        self.cases.len() - 1
    }

    /// Counts one more case of `place`.
    pub fn add_case(&mut self, place: usize) {
        self.cases[place] += 1;
    }

    /// Number of places.
    pub fn places(&self) -> usize {
        self.cases.len()
    }

    /// Cases of each place.
    pub fn cases(&self) -> &[usize] {
        &self.cases
    }

    /// The edges, in order of first use.
    pub fn edges(&self) -> &[MapEdge] {
        &self.edges
    }

    /// Records a move from place `from` to place `to` with its odometry and the translation
    /// between the two places' frames it implies, both in the direction from → to.
    pub fn add_move(
        &mut self,
        from: usize,
        to: usize,
        odometry_m: (f64, f64),
        frame_m: (f64, f64),
    ) {
        let (a, b, sign) = if from <= to {
            (from, to, 1.0)
        } else {
            (to, from, -1.0)
        };
        let i = match self.edges.iter().position(|e| e.a == a && e.b == b) {
            Some(i) => i,
            None => {
                self.edges.push(MapEdge {
                    a,
                    b,
                    count: 0,
                    sum_odometry_m: (0.0, 0.0),
                    sum_frame_m: (0.0, 0.0),
                });
                self.edges.len() - 1
            }
        };
        let e = &mut self.edges[i];
        e.count += 1;
        e.sum_odometry_m.0 += sign * odometry_m.0;
        e.sum_odometry_m.1 += sign * odometry_m.1;
        e.sum_frame_m.0 += sign * frame_m.0;
        e.sum_frame_m.1 += sign * frame_m.1;
    }

    /// The places joined to `place` by an edge (itself too, for a loop), in edge order, each with
    /// the mean translation from `place`'s frame to its frame, metres.
    pub fn neighbours(&self, place: usize) -> Vec<(usize, (f64, f64))> {
        self.edges
            .iter()
            .filter_map(|e| {
                let (x, y) = e.mean_frame_m();
                if e.a == place {
                    Some((e.b, (x, y)))
                } else if e.b == place {
                    Some((e.a, (-x, -y)))
                } else {
                    None
                }
            })
            .collect()
    }

    /// The map as a node-link graph, its nodes without positions.
    pub fn node_link(&self) -> NodeLink {
        self.node_link_at(&[])
    }

    /// The map as a node-link graph, node `i` at `positions[i]` (metres, east and north) where
    /// that is given.
    pub fn node_link_at(&self, positions: &[Option<(f64, f64)>]) -> NodeLink {
        NodeLink {
            directed: false,
            multigraph: false,
            graph: GraphAttributes {},
            nodes: self
                .cases
                .iter()
                .enumerate()
                .map(|(id, &cases)| {
                    let at = positions.get(id).copied().flatten();
                    NodeLinkNode {
                        id,
                        cases,
                        x_m: at.map(|p| p.0),
                        y_m: at.map(|p| p.1),
                    }
                })
                .collect(),
            links: self
                .edges
                .iter()
                .map(|e| {
                    let (dx, dy) = e.mean_odometry_m();
                    NodeLinkLink {
                        source: e.a,
                        target: e.b,
                        count: e.count,
                        mean_dx_m: dx,
                        mean_dy_m: dy,
                    }
                })
                .collect(),
        }
    }
}

/// A graph in networkx's node-link form (`networkx.node_link_graph(data, edges="links")`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeLink {
    /// Always false: moves are counted both ways.
    pub directed: bool,
    /// Always false: one edge per pair of places.
    pub multigraph: bool,
    /// Graph attributes (none).
    pub graph: GraphAttributes,
    /// One node per learned place.
    pub nodes: Vec<NodeLinkNode>,
    /// One link per pair of places visited one after the other.
    pub links: Vec<NodeLinkLink>,
}

/// Graph attributes of a [`NodeLink`]: none, written as `{}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct GraphAttributes {}

/// A node: a learned place.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeLinkNode {
    /// The place's id.
    pub id: usize,
    /// Cases stored under it.
    pub cases: usize,
    /// Its estimated position east, metres (`placelearn learn --map`: dead-reckoned, see
    /// [`dead_reckoned_places`](crate::dead_reckoned_places)); left out when not estimated, so
    /// files without it read as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_m: Option<f64>,
    /// Its estimated position north, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_m: Option<f64>,
}

/// A link: moves between two places.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeLinkLink {
    /// The smaller place id.
    pub source: usize,
    /// The larger place id.
    pub target: usize,
    /// Number of moves between them.
    pub count: usize,
    /// Mean odometry east from source to target, metres.
    pub mean_dx_m: f64,
    /// Mean odometry north from source to target, metres.
    pub mean_dy_m: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_both_ways_share_one_edge_with_signed_means() {
        let mut m = TopologicalMap::default();
        let (a, b, c) = (m.add_place(), m.add_place(), m.add_place());
        m.add_move(a, b, (2.0, 0.0), (2.0, 0.0));
        m.add_move(b, a, (-4.0, 0.0), (-3.0, 0.0));
        m.add_move(b, c, (0.0, 1.0), (0.0, 1.0));
        assert_eq!(m.edges().len(), 2);
        assert_eq!(m.edges()[0].count, 2);
        assert_eq!(m.edges()[0].mean_odometry_m(), (3.0, 0.0));
        assert_eq!(m.neighbours(b), vec![(a, (-2.5, 0.0)), (c, (0.0, 1.0))]);
        assert_eq!(m.neighbours(a), vec![(b, (2.5, 0.0))]);
        let g = m.node_link();
        assert_eq!(g.nodes.len(), 3);
        assert_eq!((g.links[1].source, g.links[1].target), (1, 2));
    }
}
