//! How well a node graph serves the map it was built from, measured against the map's
//! free space at the robot's radius: the cells where the robot fits, a disc of its radius
//! round the cell's centre overlapping no occupied cell's square
//! ([`DistanceField::fits`]). (A costmap's test, the radius between cell centres, lets the
//! disc overlap an occupied cell by up to half a cell's diagonal.)
//!
//! - **Coverage**: the share of the cells where the robot fits that see a node — a
//!   straight segment to it along which every cell has the robot's clearance. A cell
//!   counts when one of its [`QualityParams::nearest_nodes`] nearest nodes is in sight
//!   (a sample of [`QualityParams::coverage_samples`] cells).
//! - **Stretch**: for random pairs of cells where the robot fits and that reach each other,
//!   the route through the graph — a straight segment from the first cell to a node it
//!   sees, the graph's edges, a straight segment from a node the second cell sees — over
//!   the shortest path in free space at the robot's radius: an 8-connected path with
//!   exact diagonal costs (no corner cut), shortened by line of sight (each stretch of it
//!   replaced by the straight segment from its start to the farthest point in sight), so
//!   within about a percent of the any-angle shortest path.
//! - **Economy**: nodes and dead ends; spurs (dead-end branches) shorter than the
//!   clearance at the junction they leave; nodes outside the graph's largest connected
//!   component, and of those, how many stand where the robot cannot reach the largest
//!   component's nodes at all (the free space itself is apart there).

use crate::distance::DistanceField;
use crate::occupancy::OccupancyGrid;
use crate::topology::{NodeGraph, NodeKind};
use petgraph::graph::NodeIndex;
use petgraph::visit::EdgeRef;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use world_model::synthetic::SplitMix64;

/// How the measures are sampled.
#[derive(Clone, Debug)]
pub struct QualityParams {
    /// Robot radius, metres.
    pub robot_radius: f64,
    /// Cells the stretch is measured from (one shortest-path tree each). The pairs of one
    /// source share its surroundings, so the percentiles need many sources not to hang on
    /// a few.
    pub sources: usize,
    /// Cells each source's stretch is measured to.
    pub targets_per_source: usize,
    /// Cells sampled for the coverage.
    pub coverage_samples: usize,
    /// Nodes nearest a cell that are tried for sight of it.
    pub nearest_nodes: usize,
    /// Seed of the samples.
    pub seed: u64,
}

impl Default for QualityParams {
    fn default() -> Self {
        QualityParams {
            robot_radius: 0.2,
            sources: 240,
            targets_per_source: 25,
            coverage_samples: 20_000,
            nearest_nodes: 64,
            seed: 1,
        }
    }
}

/// The measures of one graph.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphQuality {
    /// Cells where the robot fits.
    pub fit_cells: usize,
    /// Cells sampled for the coverage.
    pub coverage_samples: usize,
    /// The share of them that see a node.
    pub coverage: f64,
    /// Stretch of each pair measured, ascending.
    pub stretch: Vec<f64>,
    /// Pairs not measured because one of their cells sees no node.
    pub unrouted: usize,
    /// Nodes.
    pub nodes: usize,
    /// Dead ends among them.
    pub dead_ends: usize,
    /// Dead-end branches shorter than the clearance at their junction.
    pub short_spurs: usize,
    /// Pairs of nodes in one cell or in two touching cells (a robot's step of a few
    /// centimetres between them), and of those (`.1`) the pairs in one cell.
    pub crowded: (usize, usize),
    /// Nodes outside the largest connected component.
    pub stranded: usize,
    /// Of those, the nodes from which the robot cannot reach the largest component's.
    pub stranded_apart: usize,
}

impl GraphQuality {
    /// The stretch at quantile `q` (0 to 1) of the pairs measured.
    pub fn stretch_quantile(&self, q: f64) -> f64 {
        if self.stretch.is_empty() {
            return f64::NAN;
        }
        let i = ((self.stretch.len() - 1) as f64 * q).round() as usize;
        self.stretch[i]
    }
}

/// The cells where the robot fits, their connected pieces, and sight between cells.
struct Free {
    width: usize,
    height: usize,
    /// Metres per cell.
    resolution: f64,
    fit: Vec<bool>,
    /// Each cell's piece of the free space (8-connected, no corner cut), `u32::MAX` where
    /// the robot does not fit.
    piece: Vec<u32>,
}

impl Free {
    fn new(grid: &OccupancyGrid, field: &DistanceField, radius: f64) -> Free {
        let (width, height) = (grid.width(), grid.height());
        let min = radius / grid.resolution;
        let fit: Vec<bool> = (0..width * height)
            .map(|i| grid.is_free(i % width, i / width) && field.fits(i % width, i / width, min))
            .collect();
        let mut free = Free {
            width,
            height,
            resolution: grid.resolution,
            fit,
            piece: vec![u32::MAX; width * height],
        };
        let mut next = 0;
        for start in 0..width * height {
            if !free.fit[start] || free.piece[start] != u32::MAX {
                continue;
            }
            let mut stack = vec![start];
            free.piece[start] = next;
            while let Some(c) = stack.pop() {
                let next_cells: Vec<usize> = free.moves(c).map(|m| m.0).collect();
                for n in next_cells {
                    if free.piece[n] == u32::MAX {
                        free.piece[n] = next;
                        stack.push(n);
                    }
                }
            }
            next += 1;
        }
        free
    }

    fn xy(&self, c: usize) -> (i64, i64) {
        ((c % self.width) as i64, (c / self.width) as i64)
    }

    /// The 8 moves from cell `c` to fit cells, with their lengths in cells (no corner
    /// cut).
    fn moves(&self, c: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        crate::occupancy::moves8(c, self.width, self.height, |n| self.fit[n])
    }

    /// Whether the segment from cell `a` to cell `b` keeps the robot's clearance, checked
    /// cell by cell (Bresenham).
    fn sees(&self, a: (i64, i64), b: (i64, i64)) -> bool {
        crate::occupancy::line_cells(a, b)
            .all(|(x, y)| self.fit[y as usize * self.width + x as usize])
    }

    /// Length in metres between two cells' centres.
    fn metres(&self, a: (i64, i64), b: (i64, i64)) -> f64 {
        (((a.0 - b.0).pow(2) + (a.1 - b.1).pow(2)) as f64).sqrt() * self.resolution
    }
}

/// The nodes in a coarse grid of buckets, for the nodes nearest a cell.
struct NodeIndexGrid {
    bucket: usize,
    columns: usize,
    rows: usize,
    buckets: Vec<Vec<(NodeIndex, (i64, i64))>>,
}

impl NodeIndexGrid {
    fn new(graph: &NodeGraph, free: &Free) -> NodeIndexGrid {
        let bucket = ((2.0 / free.resolution).ceil() as usize).max(1);
        let (columns, rows) = (free.width.div_ceil(bucket), free.height.div_ceil(bucket));
        let mut buckets = vec![Vec::new(); columns * rows];
        for n in graph.node_indices() {
            let (x, y) = graph[n].cell;
            buckets[(y / bucket) * columns + x / bucket].push((n, (x as i64, y as i64)));
        }
        NodeIndexGrid {
            bucket,
            columns,
            rows,
            buckets,
        }
    }

    /// Up to `k` nodes nearest cell `at`, with their cells: rings of buckets outward until
    /// `k` are found and no nearer one can be outside.
    fn nearest(&self, at: (i64, i64), k: usize) -> Vec<(NodeIndex, (i64, i64))> {
        let (bx, by) = (at.0 as usize / self.bucket, at.1 as usize / self.bucket);
        let mut found: Vec<(i64, NodeIndex, (i64, i64))> = Vec::new();
        let most = self.columns.max(self.rows);
        for ring in 0..=most {
            let (x0, x1) = (bx.saturating_sub(ring), (bx + ring).min(self.columns - 1));
            let (y0, y1) = (by.saturating_sub(ring), (by + ring).min(self.rows - 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if x.abs_diff(bx) != ring && y.abs_diff(by) != ring {
                        continue;
                    }
                    for &(n, c) in &self.buckets[y * self.columns + x] {
                        found.push(((c.0 - at.0).pow(2) + (c.1 - at.1).pow(2), n, c));
                    }
                }
            }
            // Every node outside the rings so far is farther than `ring` buckets.
            let reach = (ring * self.bucket) as i64;
            if found.len() >= k && found.iter().filter(|f| f.0 <= reach * reach).count() >= k {
                break;
            }
        }
        found.sort_by_key(|f| (f.0, f.1));
        found.into_iter().take(k).map(|f| (f.1, f.2)).collect()
    }
}

/// The nodes cell `at` sees among its `k` nearest, with the segment's length in metres.
fn seen(free: &Free, index: &NodeIndexGrid, at: (i64, i64), k: usize) -> Vec<(NodeIndex, f64)> {
    index
        .nearest(at, k)
        .into_iter()
        .filter(|&(_, c)| free.sees(at, c))
        .map(|(n, c)| (n, free.metres(at, c)))
        .collect()
}

/// Measures `graph` against the free space of `grid` (whose distance field is `field`).
pub fn measure(
    grid: &OccupancyGrid,
    field: &DistanceField,
    graph: &NodeGraph,
    params: &QualityParams,
) -> GraphQuality {
    let free = Free::new(grid, field, params.robot_radius);
    let index = NodeIndexGrid::new(graph, &free);
    let fit: Vec<usize> = (0..free.fit.len()).filter(|&c| free.fit[c]).collect();
    let mut rng = SplitMix64(params.seed);
    let mut covered = 0;
    let samples = params.coverage_samples.min(fit.len());
    for _ in 0..samples {
        let c = fit[rng.below(fit.len())];
        if !seen(&free, &index, free.xy(c), params.nearest_nodes).is_empty() {
            covered += 1;
        }
    }
    let (stretch, unrouted) = stretches(&free, &index, graph, &fit, params, &mut rng);
    let (stranded, stranded_apart) = stranded(graph, &free);
    GraphQuality {
        fit_cells: fit.len(),
        coverage_samples: samples,
        coverage: if samples == 0 {
            0.0
        } else {
            covered as f64 / samples as f64
        },
        stretch,
        unrouted,
        nodes: graph.node_count(),
        dead_ends: graph
            .node_weights()
            .filter(|n| n.kind == NodeKind::DeadEnd)
            .count(),
        short_spurs: short_spurs(graph),
        crowded: crowded(graph),
        stranded,
        stranded_apart,
    }
}

/// The stretch of random pairs, ascending, and how many pairs had a cell that sees no
/// node.
fn stretches(
    free: &Free,
    index: &NodeIndexGrid,
    graph: &NodeGraph,
    fit: &[usize],
    params: &QualityParams,
    rng: &mut SplitMix64,
) -> (Vec<f64>, usize) {
    let (mut out, mut unrouted) = (Vec::new(), 0);
    if fit.is_empty() {
        return (out, unrouted);
    }
    for _ in 0..params.sources {
        let s = fit[rng.below(fit.len())];
        let (dist, prev) = cell_tree(free, s);
        let from_s = seen(free, index, free.xy(s), params.nearest_nodes);
        let on_graph = graph_distances(graph, &from_s);
        let mut done = 0;
        let mut tries = 0;
        while done < params.targets_per_source && tries < 50 * params.targets_per_source {
            tries += 1;
            let g = fit[rng.below(fit.len())];
            if g == s || !dist[g].is_finite() {
                continue;
            }
            done += 1;
            let to_g = seen(free, index, free.xy(g), params.nearest_nodes);
            let route = to_g
                .iter()
                .map(|&(b, d)| on_graph[b.index()] + d)
                .fold(f64::INFINITY, f64::min);
            if from_s.is_empty() || !route.is_finite() {
                unrouted += 1;
                continue;
            }
            let shortest = string_pulled(free, &prev, s, g);
            if shortest > 0.0 {
                out.push(route / shortest);
            }
        }
    }
    out.sort_by(f64::total_cmp);
    (out, unrouted)
}

/// Shortest 8-connected distances (cells) from cell `s` over the fit cells, and each
/// cell's predecessor.
fn cell_tree(free: &Free, s: usize) -> (Vec<f64>, Vec<u32>) {
    let mut dist = vec![f64::INFINITY; free.fit.len()];
    let mut prev = vec![u32::MAX; free.fit.len()];
    let mut heap = BinaryHeap::new();
    dist[s] = 0.0;
    heap.push(Reverse((0u64, s)));
    while let Some(Reverse((d, c))) = heap.pop() {
        let d = f64::from_bits(d);
        if d > dist[c] {
            continue;
        }
        for (n, w) in free.moves(c) {
            let nd = d + w;
            if nd < dist[n] {
                dist[n] = nd;
                prev[n] = c as u32;
                // Non-negative floats order as their bits.
                heap.push(Reverse((nd.to_bits(), n)));
            }
        }
    }
    (dist, prev)
}

/// The length in metres of the tree's path from `s` to `g`, shortened by line of sight.
fn string_pulled(free: &Free, prev: &[u32], s: usize, g: usize) -> f64 {
    let mut path = vec![g];
    let mut c = g;
    while c != s {
        c = prev[c] as usize;
        path.push(c);
    }
    path.reverse();
    let mut length = 0.0;
    let mut anchor = 0;
    while anchor + 1 < path.len() {
        let a = free.xy(path[anchor]);
        let mut last = anchor + 1;
        for (i, &p) in path.iter().enumerate().skip(anchor + 2) {
            if free.sees(a, free.xy(p)) {
                last = i;
            } else {
                break;
            }
        }
        length += free.metres(a, free.xy(path[last]));
        anchor = last;
    }
    length
}

/// Distances in metres along the graph from the nodes `from` (each with its start
/// offset).
fn graph_distances(graph: &NodeGraph, from: &[(NodeIndex, f64)]) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; graph.node_count()];
    let mut heap = BinaryHeap::new();
    for &(n, d) in from {
        if d < dist[n.index()] {
            dist[n.index()] = d;
            heap.push(Reverse((d.to_bits(), n.index())));
        }
    }
    while let Some(Reverse((d, n))) = heap.pop() {
        let d = f64::from_bits(d);
        if d > dist[n] {
            continue;
        }
        for e in graph.edges(NodeIndex::new(n)) {
            let m = e.target().index();
            let nd = d + e.weight().length;
            if nd < dist[m] {
                dist[m] = nd;
                heap.push(Reverse((nd.to_bits(), m)));
            }
        }
    }
    dist
}

/// Dead-end branches shorter than the clearance at the junction they leave: from each
/// dead end along nodes of degree 2 to the first node of degree 3 or more.
fn short_spurs(graph: &NodeGraph) -> usize {
    let mut count = 0;
    for start in graph
        .node_indices()
        .filter(|&n| graph.neighbors(n).count() == 1)
    {
        let Some(first) = graph.edges(start).find(|e| e.target() != start) else {
            continue;
        };
        let (at, length) = crate::topology::along_waypoints(graph, start, first);
        if graph.neighbors(at).count() >= 3 && length < graph[at].clearance {
            count += 1;
        }
    }
    count
}

/// Pairs of nodes at most one cell apart (8-neighbours), and of those the pairs in one cell.
fn crowded(graph: &NodeGraph) -> (usize, usize) {
    let mut at: rustc_hash::FxHashMap<(usize, usize), usize> = rustc_hash::FxHashMap::default();
    for n in graph.node_weights() {
        *at.entry(n.cell).or_default() += 1;
    }
    let (mut near, mut same) = (0, 0);
    for (&(x, y), &k) in &at {
        same += k * (k - 1) / 2;
        // Each touching pair of cells once: the four neighbours after this cell.
        for (dx, dy) in [(1isize, 0isize), (-1, 1), (0, 1), (1, 1)] {
            let (Some(nx), Some(ny)) = (x.checked_add_signed(dx), y.checked_add_signed(dy)) else {
                continue;
            };
            if let Some(&m) = at.get(&(nx, ny)) {
                near += k * m;
            }
        }
    }
    (near + same, same)
}

/// Nodes outside the graph's largest connected component, and of those the ones whose
/// piece of the free space holds none of the largest component's nodes.
fn stranded(graph: &NodeGraph, free: &Free) -> (usize, usize) {
    let (component, sizes) = crate::topology::pieces(graph);
    let Some(largest) = crate::topology::largest_piece(&sizes) else {
        return (0, 0);
    };
    let piece_of = |n: NodeIndex| {
        let (x, y) = graph[n].cell;
        free.piece[y * free.width + x]
    };
    let main_pieces: std::collections::BTreeSet<u32> = graph
        .node_indices()
        .filter(|n| component[n.index()] == largest)
        .map(piece_of)
        .collect();
    let outside: Vec<NodeIndex> = graph
        .node_indices()
        .filter(|n| component[n.index()] != largest)
        .collect();
    let apart = outside
        .iter()
        .filter(|&&n| !main_pieces.contains(&piece_of(n)))
        .count();
    (outside.len(), apart)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topology::{NavEdge, NavNode, node_graph};

    /// A wall around `w × h` cells of 5 cm, and inside it the walls `blocked` gives.
    fn walled(w: usize, h: usize, blocked: impl Fn(usize, usize) -> bool) -> OccupancyGrid {
        OccupancyGrid::from_fn(w, h, |x, y| {
            x == 0 || y == 0 || x == w - 1 || y == h - 1 || blocked(x, y)
        })
    }

    fn node(grid: &OccupancyGrid, cell: (usize, usize)) -> NavNode {
        let (x, y) = grid.cell_to_world(cell.0 as f64, cell.1 as f64);
        NavNode {
            cell,
            x,
            y,
            clearance: 0.5,
            kind: NodeKind::Waypoint,
        }
    }

    fn edge(graph: &mut NodeGraph, a: NodeIndex, b: NodeIndex) {
        let length = (graph[a].x - graph[b].x).hypot(graph[a].y - graph[b].y);
        graph.add_edge(
            a,
            b,
            NavEdge {
                length,
                bearing: 0.0,
                clearance: 0.3,
            },
        );
    }

    #[test]
    fn a_straight_corridor_is_covered_and_its_routes_are_nearly_straight() {
        // A corridor 10 m long, 1.2 m wide.
        let grid = walled(202, 26, |_, _| false);
        let field = DistanceField::of_free_space(&grid);
        let graph = node_graph(&grid, &crate::gvd::GvdParams::default());
        let q = measure(&grid, &field, &graph, &QualityParams::default());
        assert!(q.coverage > 0.999, "{q:?}");
        assert_eq!((q.stranded, q.unrouted), (0, 0));
        assert!(
            q.stretch_quantile(0.5) < 1.05,
            "{:?}",
            q.stretch_quantile(0.5)
        );
        assert!(
            q.stretch.iter().all(|&s| s >= 0.99),
            "no route shorter than the shortest"
        );
    }

    #[test]
    fn a_detour_a_blind_room_and_stranded_nodes_are_measured() {
        // Two rooms side by side, a wall between them with no door, 4 m × 3 m each.
        let grid = walled(162, 62, |x, _| x == 81);
        let field = DistanceField::of_free_space(&grid);
        let mut g = NodeGraph::default();
        // The left room: a route round three sides of it (a detour for cells along its
        // fourth); one node in its middle alone (stranded, in reach of the others).
        let left: Vec<NodeIndex> = [(10, 10), (10, 50), (70, 50), (70, 10)]
            .iter()
            .map(|&c| g.add_node(node(&grid, c)))
            .collect();
        for w in left.windows(2) {
            edge(&mut g, w[0], w[1]);
        }
        g.add_node(node(&grid, (40, 30)));
        // The right room: one node (stranded, and the free space is apart).
        g.add_node(node(&grid, (120, 30)));
        let q = measure(&grid, &field, &g, &QualityParams::default());
        assert_eq!((q.nodes, q.stranded, q.stranded_apart), (6, 2, 1));
        // Every cell of the left room sees a node; the right room's cells see its one.
        assert!(q.coverage > 0.99, "{q:?}");
        // Routes from one room to the other are not measured (they do not reach), and
        // some in the left room go the long way round.
        assert!(q.stretch_quantile(1.0) > 1.5, "{:?}", q.stretch);
        assert!(q.stretch.iter().all(|&s| s >= 0.99));
    }

    #[test]
    fn spurs_shorter_than_their_junction_clearance_are_counted() {
        let grid = walled(102, 102, |_, _| false);
        let mut g = NodeGraph::default();
        let centre = g.add_node(node(&grid, (50, 50)));
        for c in [(90, 50), (10, 50), (50, 90), (50, 55)] {
            let n = g.add_node(node(&grid, c));
            edge(&mut g, centre, n);
        }
        // The junction's clearance is 0.5 m; the branch to (50, 55) is 0.25 m long.
        assert_eq!(short_spurs(&g), 1);
    }

    #[test]
    fn nodes_in_one_cell_or_touching_cells_are_crowded() {
        let grid = walled(102, 102, |_, _| false);
        let mut g = NodeGraph::default();
        // Two in (10, 10), one touching them diagonally, one two cells off, one apart;
        // (0, 5) beside (1, 4) tests the neighbour to the left.
        for c in [
            (10, 10),
            (10, 10),
            (11, 11),
            (12, 10),
            (50, 50),
            (1, 4),
            (0, 5),
        ] {
            g.add_node(node(&grid, c));
        }
        // Pairs: the two in (10, 10); each of them with (11, 11); (11, 11) with (12, 10);
        // (1, 4) with (0, 5).
        assert_eq!(crowded(&g), (5, 1));
    }
}
