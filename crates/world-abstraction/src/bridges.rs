//! Bridges between the pieces of the node graph. The GVD keeps only cells with some
//! clearance to spare beyond the robot's radius, so a gap the robot fits through — a
//! passage between furniture, a door left narrow by the scan — can leave the nodes beyond
//! it in a piece of the graph of their own, and no plan leads there. Where the free space
//! at the robot's radius joins two pieces, [`add_bridges`] joins them too: from the nodes
//! of each piece but the largest, the shortest way through the cells where the robot fits
//! to the nearest node of another piece, straightened into segments, a waypoint node at
//! each bend. Pieces the free space keeps apart stay apart.
//!
//! "Where the robot fits" is measured between cell centres, as a costmap inflates its
//! obstacles: a cell whose centre is at least the radius from every occupied cell's
//! centre. That asks less than the GVD's nodes and edges, the shortcuts and
//! [`crate::quality`]'s free space (a disc of the radius overlapping no occupied cell's
//! square), so that no place a costmap-driven robot reaches is left without a plan; the
//! clearances a bridge records (lower bounds, as everywhere) can be below the radius: by up
//! to half a cell's diagonal at its nodes, a cell's diagonal along its edges.

use crate::distance::DistanceField;
use crate::occupancy::OccupancyGrid;
use crate::topology::{CELL_MARGIN, CENTRE_MARGIN, NavEdge, NavNode, NodeGraph, NodeKind};
use crate::topology::{largest_piece, pieces, segment_clearance};
use petgraph::graph::NodeIndex;
use petgraph::unionfind::UnionFind;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// Joins the pieces of `graph` that the free space of `grid` (distance field `field`)
/// joins at clearance `radius` (metres); returns how many bridges were laid. Rounds: in
/// each, every piece but the largest (pieces joined earlier in the round as one) is
/// joined to the nearest node of another, until a round joins none.
pub fn add_bridges(
    graph: &mut NodeGraph,
    grid: &OccupancyGrid,
    field: &DistanceField,
    radius: f64,
) -> usize {
    let mut cells = Cells::new(grid, field, radius);
    let mut added = 0;
    loop {
        let (mut piece, sizes) = pieces(graph);
        let Some(largest) = largest_piece(&sizes).filter(|_| sizes.len() > 1) else {
            return added;
        };
        let mut joined = UnionFind::<usize>::new(sizes.len());
        let before = added;
        for p in (0..sizes.len()).filter(|&p| p != largest) {
            let root = joined.find_mut(p);
            if root == joined.find_mut(largest) {
                continue;
            }
            let from: Vec<NodeIndex> = graph
                .node_indices()
                .filter(|v| joined.find_mut(piece[v.index()]) == root)
                .collect();
            let node_at: HashMap<usize, NodeIndex> = graph
                .node_indices()
                .filter(|v| joined.find_mut(piece[v.index()]) != root)
                .map(|v| (cells.index(graph[v].cell), v))
                .collect();
            // (A way of one cell would be two nodes in one cell: no segment to lay.)
            if let Some((path, a, b)) = cells.way(graph, &from, &node_at).filter(|w| w.0.len() > 1)
            {
                cells.lay(graph, &path, (a, b));
                // The bridge's waypoints are of the pieces it joins.
                piece.resize(graph.node_count(), root);
                joined.union(root, piece[b.index()]);
                added += 1;
            }
        }
        if added == before {
            return added;
        }
    }
}

/// The cells a bridge may pass, and a shortest-way search over them.
struct Cells<'a> {
    grid: &'a OccupancyGrid,
    field: &'a DistanceField,
    width: usize,
    height: usize,
    /// The least squared distance (cells²) from a passable cell's centre to an occupied
    /// cell's.
    least_squared: f64,
    /// The least clearance bound (metres) of a segment of a bridge: a step between two
    /// passable cells has at least this.
    least_segment: f64,
    dist: Vec<f64>,
    prev: Vec<u32>,
    touched: Vec<usize>,
}

impl<'a> Cells<'a> {
    fn new(grid: &'a OccupancyGrid, field: &'a DistanceField, radius: f64) -> Cells<'a> {
        let (width, height) = (grid.width(), grid.height());
        let least = radius / grid.resolution;
        Cells {
            grid,
            field,
            width,
            height,
            least_squared: least * least,
            least_segment: (least - CELL_MARGIN) * grid.resolution,
            dist: Vec::new(),
            prev: Vec::new(),
            touched: Vec::new(),
        }
    }

    fn index(&self, (x, y): (usize, usize)) -> usize {
        y * self.width + x
    }

    fn passable(&self, c: usize) -> bool {
        let (x, y) = self.xy(c);
        self.grid.is_free(x, y) && self.field.squared(x, y) as f64 >= self.least_squared
    }

    /// The moves from cell `c` to passable cells (no corner cut).
    fn moves(&self, c: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        crate::occupancy::moves8(c, self.width, self.height, |n| self.passable(n))
    }

    /// The shortest way through passable cells from a node of `from` (whose cell is
    /// passable) to the cell of a node of `node_at`: its cells, and the two nodes.
    fn way(
        &mut self,
        graph: &NodeGraph,
        from: &[NodeIndex],
        node_at: &HashMap<usize, NodeIndex>,
    ) -> Option<(Vec<usize>, NodeIndex, NodeIndex)> {
        if self.dist.is_empty() {
            self.dist = vec![f64::INFINITY; self.width * self.height];
            self.prev = vec![u32::MAX; self.width * self.height];
        }
        for c in self.touched.drain(..) {
            (self.dist[c], self.prev[c]) = (f64::INFINITY, u32::MAX);
        }
        let mut heap = BinaryHeap::new();
        let mut source: HashMap<usize, NodeIndex> = HashMap::new();
        for &v in from {
            let c = self.index(graph[v].cell);
            if self.passable(c) && source.insert(c, v).is_none() {
                self.dist[c] = 0.0;
                self.touched.push(c);
                heap.push(Reverse((0u64, c)));
            }
        }
        while let Some(Reverse((d, c))) = heap.pop() {
            let d = f64::from_bits(d);
            if d > self.dist[c] {
                continue;
            }
            if let Some(&b) = node_at.get(&c) {
                let mut path = vec![c];
                while self.prev[*path.last()?] != u32::MAX {
                    path.push(self.prev[*path.last()?] as usize);
                }
                path.reverse();
                let a = source[&path[0]];
                return Some((path, a, b));
            }
            let steps: Vec<(usize, f64)> = self.moves(c).collect();
            for (m, step) in steps {
                let nd = d + step;
                if nd < self.dist[m] {
                    if self.dist[m].is_infinite() {
                        self.touched.push(m);
                    }
                    (self.dist[m], self.prev[m]) = (nd, c as u32);
                    // Non-negative floats order as their bits.
                    heap.push(Reverse((nd.to_bits(), m)));
                }
            }
        }
        None
    }

    /// Adds the bridge along `path` (cells, from node `from`'s cell to node `to`'s):
    /// straightened greedily — each segment runs to the last cell of the path in sight of
    /// its start with the robot's clearance — with a waypoint at each bend.
    fn lay(&self, graph: &mut NodeGraph, path: &[usize], (from, to): (NodeIndex, NodeIndex)) {
        let (grid, field) = (self.grid, self.field);
        let res = grid.resolution;
        let clearance = |a: usize, b: usize| segment_clearance(field, self.xy(a), self.xy(b)) * res;
        let (mut at, mut i) = (from, 0);
        while i + 1 < path.len() {
            let mut j = i + 1;
            let mut clear = clearance(path[i], path[j]);
            while j + 1 < path.len() {
                let next = clearance(path[i], path[j + 1]);
                if next < self.least_segment {
                    break;
                }
                (j, clear) = (j + 1, next);
            }
            let end = if j + 1 == path.len() {
                to
            } else {
                let cell = self.xy(path[j]);
                let (x, y) = grid.cell_to_world(cell.0 as f64, cell.1 as f64);
                graph.add_node(NavNode {
                    cell,
                    x,
                    y,
                    clearance: (field.distance(cell.0, cell.1) - CENTRE_MARGIN) * res,
                    kind: NodeKind::Waypoint,
                })
            };
            let (dx, dy) = (graph[end].x - graph[at].x, graph[end].y - graph[at].y);
            graph.add_edge(
                at,
                end,
                NavEdge {
                    length: dx.hypot(dy),
                    bearing: dy.atan2(dx).to_degrees().rem_euclid(360.0),
                    clearance: clear,
                },
            );
            (at, i) = (end, j);
        }
    }

    fn xy(&self, c: usize) -> (usize, usize) {
        (c % self.width, c / self.width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gvd::GvdParams;
    use crate::topology::node_graph;

    /// Two rooms of 3 m × 3 m (5 cm cells) and the wall between them at x = 60–61, with a
    /// gap of `gap` free cells in it (none for 0).
    fn two_rooms(gap: usize) -> OccupancyGrid {
        let (lo, hi) = (30 - gap / 2, 30 - gap / 2 + gap);
        OccupancyGrid::from_fn(122, 62, |x, y| {
            let outer = x == 0 || y == 0 || x == 121 || y == 61;
            outer || ((60..62).contains(&x) && !(lo..hi).contains(&y))
        })
    }

    fn piece_count(graph: &NodeGraph) -> usize {
        pieces(graph).1.len()
    }

    #[test]
    fn a_gap_the_robot_fits_through_but_the_gvd_drops_is_bridged() {
        // Nine free cells: the middle one is 5 cells (0.25 m) from the jambs, room for a
        // robot of 0.2 m but less than the GVD's margin keeps.
        let grid = two_rooms(9);
        let field = DistanceField::of_free_space(&grid);
        let params = GvdParams::default();
        let mut graph = node_graph(&grid, &params);
        assert_eq!(piece_count(&graph), 2, "the GVD itself keeps the gap");
        let (nodes, edges) = (graph.node_count(), graph.edge_count());
        assert_eq!(
            add_bridges(&mut graph, &grid, &field, params.robot_radius),
            1
        );
        assert_eq!(piece_count(&graph), 1);
        let least = params.robot_radius - CELL_MARGIN * grid.resolution;
        for e in graph.edge_indices().skip(edges) {
            let (a, b) = graph.edge_endpoints(e).unwrap();
            assert!(graph[e].clearance >= least, "{:?}", graph[e]);
            let through = crate::occupancy::line_cells(
                (graph[a].cell.0 as i64, graph[a].cell.1 as i64),
                (graph[b].cell.0 as i64, graph[b].cell.1 as i64),
            );
            for (x, y) in through {
                assert!(grid.is_free(x as usize, y as usize));
            }
        }
        for n in graph.node_indices().skip(nodes) {
            let (x, y) = graph[n].cell;
            assert!(field.distance(x, y) * grid.resolution >= params.robot_radius);
        }
        // The bridge crosses the wall once: every new edge but the crossing one stays on
        // one side of it.
        let crossing = graph
            .edge_indices()
            .skip(edges)
            .filter(|&e| {
                let (a, b) = graph.edge_endpoints(e).unwrap();
                (graph[a].cell.0 < 60) != (graph[b].cell.0 < 60)
            })
            .count();
        assert_eq!(crossing, 1);
    }

    #[test]
    fn pieces_the_free_space_keeps_apart_stay_apart() {
        let params = GvdParams::default();
        // No gap; and a gap of 5 cells, whose middle is 3 cells (0.15 m) from the jambs.
        for gap in [0, 5] {
            let grid = two_rooms(gap);
            let field = DistanceField::of_free_space(&grid);
            let mut graph = node_graph(&grid, &params);
            let before = (graph.node_count(), graph.edge_count());
            assert_eq!(
                add_bridges(&mut graph, &grid, &field, params.robot_radius),
                0
            );
            assert_eq!((graph.node_count(), graph.edge_count()), before);
            assert_eq!(piece_count(&graph), 2, "gap {gap}");
        }
    }
}
