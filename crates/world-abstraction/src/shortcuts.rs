//! Straight shortcuts in the node graph. The GVD runs along the middle of the free space,
//! so a route along it zigzags across an open room, follows every bend of a corridor and
//! goes through a door by the door's own node. Two nodes that see each other with the
//! robot's clearance, at most [`GvdParams::shortcut_length`] apart, whose way along the
//! graph is longer than [`SHORTCUT_SAVING`] times the straight segment, are joined by that
//! segment when they are in one room, or in two rooms the graph joins already and the
//! segment goes from the one room into the other through no third (a straight way
//! through their door): the robot drives it as it drives any edge (Turn, then Goto).
//! Pairs are taken shortest first, each against the graph with the shortcuts added before
//! it, so a shortcut that an earlier one makes redundant is not added.
//!
//! "With the robot's clearance": no point of the segment nearer than the robot's radius to
//! an obstacle cell's square
//! ([`segment_clearance_at_least`](crate::topology::segment_clearance_at_least)).

use crate::distance::DistanceField;
use crate::gvd::GvdParams;
use crate::labels::Labels;
use crate::topology::{NavEdge, NodeGraph, segment_clearance_at_least};
use petgraph::graph::NodeIndex;
use petgraph::visit::EdgeRef;
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

/// A shortcut is added when the way along the graph is longer than this factor times the
/// straight segment.
pub const SHORTCUT_SAVING: f64 = 1.02;

/// Adds the shortcuts of `graph` (nodes in the rooms `labels` gives, the free space's
/// distance field `field`, metres per cell `resolution`); returns how many.
pub fn add_shortcuts(
    graph: &mut NodeGraph,
    field: &DistanceField,
    labels: &Labels,
    resolution: f64,
    params: &GvdParams,
) -> usize {
    if params.shortcut_length <= 0.0 {
        return 0;
    }
    let room = |n: NodeIndex| labels.get(graph[n].cell.0, graph[n].cell.1);
    // Rooms the graph joins: an edge between them.
    let joined: BTreeSet<(u32, u32)> = graph
        .edge_references()
        .map(|e| (room(e.source()), room(e.target())))
        .filter(|(p, q)| p != q)
        .map(|(p, q)| (p.min(q), p.max(q)))
        .collect();
    // Candidate pairs, shortest first: those whose way along the graph before the
    // shortcuts is too long (shortcuts only shorten ways, so the others never qualify).
    let mut search = Search::new(graph.node_count());
    let mut pairs: Vec<(f64, NodeIndex, NodeIndex)> = Vec::new();
    let nodes: Vec<NodeIndex> = graph.node_indices().collect();
    for (i, &a) in nodes.iter().enumerate() {
        let mut searched = false;
        for &b in &nodes[i + 1..] {
            let (dx, dy) = (graph[a].x - graph[b].x, graph[a].y - graph[b].y);
            let squared = dx * dx + dy * dy;
            let (p, q) = (room(a), room(b));
            if squared > params.shortcut_length.powi(2)
                || (p != q && !joined.contains(&(p.min(q), p.max(q))))
            {
                continue;
            }
            if !searched {
                search.run(graph, a, None, params.shortcut_length * SHORTCUT_SAVING);
                searched = true;
            }
            let d = squared.sqrt();
            if d <= params.shortcut_length
                && search.dist[b.index()] > d * SHORTCUT_SAVING
                && (p == q || through_door(labels, graph[a].cell, graph[b].cell))
            {
                pairs.push((d, a, b));
            }
        }
    }
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)).then(p.2.cmp(&q.2)));
    // A pair whose shortcut would leave a spur waits: a later shortcut may end the spur
    // (join its dead end) and let it through, so the pairs left waiting are tried again,
    // in the same order, until a round adds none.
    let mut added = 0;
    loop {
        let mut waiting = Vec::new();
        let before = added;
        for (d, a, b) in pairs {
            let limit = d * SHORTCUT_SAVING;
            search.run(graph, a, Some(b), limit);
            if search.dist[b.index()] <= limit {
                continue;
            }
            let least = params.robot_radius / resolution;
            let Some(clear) =
                segment_clearance_at_least(field, graph[a].cell, graph[b].cell, least)
            else {
                continue;
            };
            if leaves_spur(graph, a) || leaves_spur(graph, b) {
                waiting.push((d, a, b));
                continue;
            }
            let (dx, dy) = (graph[b].x - graph[a].x, graph[b].y - graph[a].y);
            graph.add_edge(
                a,
                b,
                NavEdge {
                    length: d,
                    bearing: dy.atan2(dx).to_degrees().rem_euclid(360.0),
                    clearance: clear * resolution,
                },
            );
            added += 1;
        }
        if added == before || waiting.is_empty() {
            return added;
        }
        pairs = waiting;
    }
}

/// Whether the segment from cell `a` to cell `b` (of two rooms) leaves `a`'s room once,
/// for `b`'s, through no other room: the cells it crosses are `a`'s room's, then `b`'s,
/// with cells of no room (a doorway the segmentation left out) anywhere.
fn through_door(labels: &Labels, a: (usize, usize), b: (usize, usize)) -> bool {
    let (from, to) = (labels.get(a.0, a.1), labels.get(b.0, b.1));
    let (dx, dy) = (b.0 as f64 - a.0 as f64, b.1 as f64 - a.1 as f64);
    // Two samples a cell.
    let steps = (dx.hypot(dy) * 2.0).ceil().max(1.0) as usize;
    let mut entered = false;
    (0..=steps).all(|i| {
        let t = i as f64 / steps as f64;
        // Non-negative: rounding half up.
        let x = (a.0 as f64 + t * dx + 0.5) as usize;
        let y = (a.1 as f64 + t * dy + 0.5) as usize;
        match labels.get(x, y) {
            0 => true,
            l if l == to => {
                entered = true;
                true
            }
            l => l == from && !entered,
        }
    })
}

/// Whether a shortcut at `n` would leave a spur: `n` is a waypoint of a dead-end branch,
/// and the rest of the branch beyond it is shorter than its clearance — the branch the
/// GVD's spur pruning would have cut had `n` been a junction.
fn leaves_spur(graph: &NodeGraph, n: NodeIndex) -> bool {
    if graph.neighbors(n).count() != 2 {
        return false;
    }
    graph.edges(n).any(|first| {
        let (at, length) = crate::topology::along_waypoints(graph, n, first);
        graph.neighbors(at).count() == 1 && length < graph[n].clearance
    })
}

/// A Dijkstra search bounded by a distance, reusing its arrays.
struct Search {
    dist: Vec<f64>,
    touched: Vec<usize>,
    heap: BinaryHeap<Reverse<(u64, usize)>>,
}

impl Search {
    fn new(nodes: usize) -> Search {
        Search {
            dist: vec![f64::INFINITY; nodes],
            touched: Vec::new(),
            heap: BinaryHeap::new(),
        }
    }

    /// Distances along `graph` from `from`, up to `limit` metres (infinite beyond); with
    /// `until`, an A* search toward it (the straight line is a lower bound of any way,
    /// every edge being a straight segment) that stops once it is settled or cannot be
    /// reached within `limit`.
    fn run(&mut self, graph: &NodeGraph, from: NodeIndex, until: Option<NodeIndex>, limit: f64) {
        for t in self.touched.drain(..) {
            self.dist[t] = f64::INFINITY;
        }
        self.heap.clear();
        let h = |n: usize| {
            until.map_or(0.0, |u| {
                let (p, q) = (&graph[NodeIndex::new(n)], &graph[u]);
                ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt()
            })
        };
        self.dist[from.index()] = 0.0;
        self.touched.push(from.index());
        self.heap
            .push(Reverse((h(from.index()).to_bits(), from.index())));
        while let Some(Reverse((f, n))) = self.heap.pop() {
            let d = self.dist[n];
            if f64::from_bits(f) > d + h(n) + 1e-9 {
                continue;
            }
            if until.is_some_and(|u| u.index() == n) {
                return;
            }
            for e in graph.edges(NodeIndex::new(n)) {
                let m = e.target().index();
                let nd = d + e.weight().length;
                if nd < self.dist[m] && nd + h(m) <= limit {
                    if self.dist[m].is_infinite() {
                        self.touched.push(m);
                    }
                    self.dist[m] = nd;
                    // Non-negative floats order as their bits.
                    self.heap.push(Reverse(((nd + h(m)).to_bits(), m)));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::occupancy::OccupancyGrid;
    use crate::topology::node_graph;

    #[test]
    fn nodes_of_a_room_in_sight_of_each_other_are_never_far_apart_along_the_graph() {
        // An L-shaped hall and a square room with a pillar, 5 cm cells.
        let grid = OccupancyGrid::from_fn(200, 160, |x, y| {
            let wall = x == 0 || y == 0 || x == 199 || y == 159;
            let l_cut = x > 80 && x < 140 && y > 60;
            let pillar = (150..170).contains(&x) && (20..40).contains(&y);
            wall || l_cut || pillar
        });
        let field = DistanceField::of_free_space(&grid);
        let params = GvdParams::default();
        let mut graph = node_graph(&grid, &params);
        let before = graph.edge_count();
        let labels = Labels::from_vec(
            grid.width(),
            grid.height(),
            vec![1; grid.width() * grid.height()],
        );
        let added = add_shortcuts(&mut graph, &field, &labels, grid.resolution, &params);
        assert!(added > 0 && graph.edge_count() == before + added);
        let mut search = Search::new(graph.node_count());
        for e in graph.edge_indices().skip(before) {
            let w = &graph[e];
            assert!(w.length <= params.shortcut_length && w.clearance >= params.robot_radius);
        }
        for a in graph.node_indices() {
            search.run(&graph, a, None, f64::INFINITY);
            for b in graph.node_indices() {
                let d = (graph[a].x - graph[b].x).hypot(graph[a].y - graph[b].y);
                let least = params.robot_radius / grid.resolution;
                let clear = segment_clearance_at_least(&field, graph[a].cell, graph[b].cell, least)
                    .map_or(0.0, |c| c * grid.resolution);
                // A pair one of whose nodes would be left a spur's junction is the
                // exception.
                let spur = leaves_spur(&graph, a) || leaves_spur(&graph, b);
                if a != b && d <= params.shortcut_length && clear >= params.robot_radius && !spur {
                    assert!(
                        search.dist[b.index()] <= d * SHORTCUT_SAVING + 1e-9,
                        "{a:?} {b:?}: {} along the graph, {d} straight",
                        search.dist[b.index()]
                    );
                }
            }
        }
    }

    #[test]
    fn shortcuts_join_two_rooms_through_their_door_never_through_a_third_and_none_when_off() {
        // Three rooms in a row, 5 cm cells: walls at x = 60 and x = 120, each with a
        // doorway 0.8 m wide, the first low, the second high.
        let grid = OccupancyGrid::from_fn(180, 100, |x, y| {
            let outer = x == 0 || y == 0 || x == 179 || y == 99;
            let first = x == 60 && !(20..36).contains(&y);
            let second = x == 120 && !(64..80).contains(&y);
            outer || first || second
        });
        let room_of = |x: usize| match x {
            0..60 => 1,
            60..120 => 2,
            _ => 3,
        };
        let raw = (0..grid.width() * grid.height())
            .map(|i| room_of(i % grid.width()))
            .collect();
        let rooms = Labels::from_vec(grid.width(), grid.height(), raw);
        let field = DistanceField::of_free_space(&grid);
        let params = GvdParams::default();
        let base = node_graph(&grid, &params);
        let mut graph = base.clone();
        let added = add_shortcuts(&mut graph, &field, &rooms, grid.resolution, &params);
        let room = |n: NodeIndex| room_of(graph[n].cell.0);
        let mut across = 0;
        for e in graph.edge_indices().skip(base.edge_count()) {
            let (a, b) = graph.edge_endpoints(e).expect("an edge");
            let (p, q) = (room(a), room(b));
            assert!(p.abs_diff(q) <= 1, "{a:?} in room {p}, {b:?} in room {q}");
            if p != q {
                across += 1;
                assert!(through_door(&rooms, graph[a].cell, graph[b].cell));
            }
        }
        assert!(
            added > 0 && across > 0,
            "{added} added, {across} between rooms"
        );
        // A segment from room 1 to room 3 crosses room 2.
        assert!(!through_door(&rooms, (30, 50), (150, 50)));
        let off = GvdParams {
            shortcut_length: 0.0,
            ..params
        };
        let mut graph = base.clone();
        assert_eq!(
            add_shortcuts(&mut graph, &field, &rooms, grid.resolution, &off),
            0
        );
        assert_eq!(graph.edge_count(), base.edge_count());
    }
}
