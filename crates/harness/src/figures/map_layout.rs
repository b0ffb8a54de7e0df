//! Where a learned topological map is drawn over the floor plan: each learned place at the mean
//! true position of the stops stored under it, each edge between two different places with its
//! count. The true positions are the simulator's hidden truth, used for the drawing only (the
//! learner never sees them).

use placelearn_grid::Point2;
use placelearn_learner::TopologicalMap;

/// A learned place as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct LayoutNode {
    /// The learned place's id.
    pub place: usize,
    /// The mean true position of its stops, metres.
    pub position: Point2,
    /// Stops stored under it.
    pub stops: usize,
}

/// A move between two different learned places as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct LayoutEdge {
    /// One end (the smaller place id).
    pub a: usize,
    /// The other end.
    pub b: usize,
    /// Moves between them, either way.
    pub count: usize,
}

/// A learned map laid over the floor plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MapLayout {
    /// The learned places with at least one stop, by id.
    pub nodes: Vec<LayoutNode>,
    /// The edges between different places, in the map's order (moves that stay in one place
    /// are left out: they have no line to draw).
    pub edges: Vec<LayoutEdge>,
    /// Moves that stayed in one learned place.
    pub loops: usize,
}

/// The layout of `map` whose stops, in order, were stored under the learned place and stood at
/// the true position of each pair of `stops`.
pub fn map_layout(map: &TopologicalMap, stops: &[(usize, Point2)]) -> MapLayout {
    let places = stops.iter().map(|s| s.0 + 1).max().unwrap_or(0);
    let mut sums = vec![(0.0, 0.0, 0usize); places.max(map.places())];
    for &(place, p) in stops {
        let s = &mut sums[place];
        *s = (s.0 + p.x, s.1 + p.y, s.2 + 1);
    }
    let nodes = sums
        .iter()
        .enumerate()
        .filter(|(_, s)| s.2 > 0)
        .map(|(place, &(x, y, n))| LayoutNode {
            place,
            position: Point2::new(x / n as f64, y / n as f64),
            stops: n,
        })
        .collect();
    let (loops, moves): (Vec<_>, Vec<_>) = map.edges().iter().partition(|e| e.a == e.b);
    MapLayout {
        nodes,
        edges: moves
            .into_iter()
            .map(|e| LayoutEdge {
                a: e.a,
                b: e.b,
                count: e.count,
            })
            .collect(),
        loops: loops.iter().map(|e| e.count).sum(),
    }
}

impl MapLayout {
    /// The position of learned place `place`, when it has stops.
    pub fn position(&self, place: usize) -> Option<Point2> {
        self.nodes
            .iter()
            .find(|n| n.place == place)
            .map(|n| n.position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_stand_at_the_mean_true_position_of_their_stops() {
        let mut map = TopologicalMap::default();
        let (p0, p1) = (map.add_place(), map.add_place());
        // Stops: 0 at (0,0), 1 at (4,2), 0 at (2,2), 0 at (1,5): moves 0→1, 1→0, 0→0.
        let learned = [p0, p1, p0, p0];
        for &p in &learned {
            map.add_case(p);
        }
        map.add_move(p0, p1, (4.0, 2.0), (4.0, 2.0));
        map.add_move(p1, p0, (-2.0, 0.0), (-2.0, 0.0));
        map.add_move(p0, p0, (-1.0, 3.0), (0.0, 0.0));
        let positions = [
            Point2::new(0.0, 0.0),
            Point2::new(4.0, 2.0),
            Point2::new(2.0, 2.0),
            Point2::new(1.0, 5.0),
        ];
        let stops: Vec<(usize, Point2)> = learned.into_iter().zip(positions).collect();
        let layout = map_layout(&map, &stops);
        assert_eq!(layout.nodes.len(), 2);
        assert_eq!(layout.nodes[0].stops, 3);
        assert_eq!(layout.position(p0), Some(Point2::new(1.0, 7.0 / 3.0)));
        assert_eq!(layout.position(p1), Some(Point2::new(4.0, 2.0)));
        assert_eq!(
            layout.edges,
            vec![LayoutEdge {
                a: 0,
                b: 1,
                count: 2
            }]
        );
        assert_eq!(layout.loops, 1);
        // A stop under a place the map does not hold yet still gets its node.
        let later = map_layout(&map, &[(2, Point2::new(1.0, 1.0))]);
        assert_eq!(later.position(2), Some(Point2::new(1.0, 1.0)));
        assert_eq!(later.position(0), None);
    }
}
