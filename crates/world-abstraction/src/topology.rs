//! The L0 navigation graph: nodes at the GVD's junctions and dead ends and along its long
//! edges, joined by straight edges the robot can drive (Turn, then Goto).
//!
//! Steps: trace the skeleton into a graph of pixel paths between junction and dead-end
//! cells; prune spurs (dead-end branches shorter than [`GvdParams::spur_factor`] times the
//! clearance at their junction: branches into corners and wall noise); place nodes along
//! each path every [`GvdParams::node_spacing`]; split a straight segment between two
//! consecutive nodes until its clearance, checked cell by cell, is at least the robot
//! radius.

use crate::distance::DistanceField;
use crate::gvd::{self, CellSet, GvdParams};
use crate::occupancy::OccupancyGrid;
use crate::waypoints;
use petgraph::graph::{NodeIndex, UnGraph};
use rustc_hash::FxHashMap;

/// What a navigation node is on the GVD.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// Three or more GVD branches meet.
    Junction,
    /// A GVD branch ends.
    DeadEnd,
    /// Placed along a GVD branch.
    Waypoint,
}

/// A navigation place.
#[derive(Clone, Debug, PartialEq)]
pub struct NavNode {
    /// Its grid cell.
    pub cell: (usize, usize),
    /// World position, metres.
    pub x: f64,
    /// World position, metres.
    pub y: f64,
    /// A lower bound on the distance to the nearest obstacle, metres.
    pub clearance: f64,
    /// Junction, dead end or waypoint.
    pub kind: NodeKind,
}

/// A straight, drivable connection between two navigation places.
#[derive(Clone, Debug, PartialEq)]
pub struct NavEdge {
    /// Length, metres.
    pub length: f64,
    /// Direction from the edge's first node to its second, degrees counter-clockwise from
    /// +x in [0, 360).
    pub bearing: f64,
    /// A lower bound on the clearance along the whole segment, metres.
    pub clearance: f64,
}

/// The L0 graph.
pub type NodeGraph = UnGraph<NavNode, NavEdge>;

/// Builds the navigation graph of a grid's free space.
pub fn node_graph(grid: &OccupancyGrid, params: &GvdParams) -> NodeGraph {
    let field = DistanceField::of_free_space(grid);
    let skeleton = gvd::skeleton(&field, grid.resolution, params);
    topology_of(grid, &field, &skeleton, params).0
}

/// Each node's connected piece of `graph` (numbered from 0 in node order), and each
/// piece's size.
pub fn pieces(graph: &NodeGraph) -> (Vec<usize>, Vec<usize>) {
    let mut piece = vec![usize::MAX; graph.node_count()];
    let mut sizes = Vec::new();
    for start in graph.node_indices() {
        if piece[start.index()] != usize::MAX {
            continue;
        }
        let id = sizes.len();
        let mut stack = vec![start];
        piece[start.index()] = id;
        let mut size = 0;
        while let Some(v) = stack.pop() {
            size += 1;
            for m in graph.neighbors(v) {
                if piece[m.index()] == usize::MAX {
                    piece[m.index()] = id;
                    stack.push(m);
                }
            }
        }
        sizes.push(size);
    }
    (piece, sizes)
}

/// From node `from` along its edge `first`, on through nodes of two edges: the first node
/// reached with other than two (or `from` again, round a ring), and the metres walked.
pub fn along_waypoints(
    graph: &NodeGraph,
    from: NodeIndex,
    first: petgraph::graph::EdgeReference<'_, NavEdge>,
) -> (NodeIndex, f64) {
    use petgraph::visit::EdgeRef;
    let (mut prev, mut at, mut length) = (from, first.target(), first.weight().length);
    while at != from && graph.neighbors(at).count() == 2 {
        let Some(e) = graph.edges(at).find(|e| e.target() != prev) else {
            break;
        };
        length += e.weight().length;
        (prev, at) = (at, e.target());
    }
    (at, length)
}

/// The largest of the pieces whose sizes are `sizes` (the first of equals).
pub fn largest_piece(sizes: &[usize]) -> Option<usize> {
    (0..sizes.len()).max_by_key(|&i| (sizes[i], std::cmp::Reverse(i)))
}

/// The skeleton's cells that survive spur pruning: the GVD the node graph is built on.
pub fn pruned_skeleton(skeleton: &CellSet, field: &DistanceField, params: &GvdParams) -> CellSet {
    pruned(skeleton, field, params).cells(skeleton.width(), skeleton.height())
}

/// The navigation graph and the pruned skeleton of an already computed distance field
/// and skeleton, from one tracing of the skeleton.
pub fn topology_of(
    grid: &OccupancyGrid,
    field: &DistanceField,
    skeleton: &CellSet,
    params: &GvdParams,
) -> (NodeGraph, CellSet) {
    let sg = pruned(skeleton, field, params);
    (
        sg.navigation_graph(grid, field, params),
        sg.cells(skeleton.width(), skeleton.height()),
    )
}

/// A junction of a skeleton: its cell (the widest of its cluster) and the paths that leave
/// it, each from the junction's cell outward to the next junction or end (a loop back to
/// the same junction is listed from both of its ends).
pub(crate) struct Junction {
    pub(crate) cell: (usize, usize),
    pub(crate) branches: Vec<Vec<(usize, usize)>>,
}

/// The junctions (three or more paths) of an already pruned skeleton.
pub(crate) fn junctions(skeleton: &CellSet, field: &DistanceField) -> Vec<Junction> {
    let mut sg = SkeletonGraph::trace(skeleton, field);
    sg.dissolve_degree_two();
    let mut out: Vec<Junction> = Vec::new();
    let mut at = vec![usize::MAX; sg.vertices.len()];
    for p in sg.paths.iter().filter(|p| p.alive) {
        for (v, forward) in [(p.a, true), (p.b, false)] {
            if at[v] == usize::MAX {
                at[v] = out.len();
                out.push(Junction {
                    cell: sg.vertices[v].cell,
                    branches: Vec::new(),
                });
            }
            let mut cells = p.cells.clone();
            if !forward {
                cells.reverse();
            }
            out[at[v]].branches.push(cells);
        }
    }
    out.retain(|j| j.branches.len() >= 3);
    out
}

/// The skeleton traced into paths, spurs pruned.
fn pruned(skeleton: &CellSet, field: &DistanceField, params: &GvdParams) -> SkeletonGraph {
    let mut sg = SkeletonGraph::trace(skeleton, field);
    sg.prune_spurs(field, params.spur_factor);
    sg
}

/// From the distance between a cell's centre and its nearest obstacle cell's centre to a
/// lower bound on the clearance of any point of the cell: half a cell's diagonal for the
/// point, half a diagonal for the obstacle's square.
pub(crate) const CELL_MARGIN: f64 = std::f64::consts::SQRT_2;

/// From a cell centre's distance to a lower bound on the centre's own clearance.
pub(crate) const CENTRE_MARGIN: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// A lower bound on the clearance (cells) of the straight segment between two cell centres.
pub fn segment_clearance(field: &DistanceField, a: (usize, usize), b: (usize, usize)) -> f64 {
    let (ax, ay) = (a.0 as f64, a.1 as f64);
    let (bx, by) = (b.0 as f64, b.1 as f64);
    let len = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
    let steps = (len * 4.0).ceil().max(1.0) as usize;
    let mut least = f64::INFINITY;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let (x, y) = (ax + t * (bx - ax), ay + t * (by - ay));
        let (cx, cy) = (x.round() as usize, y.round() as usize);
        least = least.min(field.distance(cx, cy) - CELL_MARGIN);
    }
    least
}

/// The clearance (cells) of the straight segment between two cell centres when it keeps
/// at least `least` from every obstacle cell's square, `None` when it does not: a lower
/// bound as [`segment_clearance`]'s, tighter near the obstacles. Where that bound falls
/// below `least` at a point of the segment (sampled four times a cell), the point's
/// distance to each obstacle square nearby is measured, less half the step between the
/// points (the most the segment can come closer between two of them).
pub fn segment_clearance_at_least(
    field: &DistanceField,
    a: (usize, usize),
    b: (usize, usize),
    least: f64,
) -> Option<f64> {
    let (ax, ay) = (a.0 as f64, a.1 as f64);
    let (bx, by) = (b.0 as f64, b.1 as f64);
    let len = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
    let steps = (len * 4.0).ceil().max(1.0) as usize;
    let gap = 0.5 * len / steps as f64;
    let mut bound = f64::INFINITY;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let (x, y) = (ax + t * (bx - ax), ay + t * (by - ay));
        let mut here = field.distance(x.round() as usize, y.round() as usize) - CELL_MARGIN;
        if here < least {
            here = field.square_clearance((x, y), least) - gap;
            if here < least {
                return None;
            }
        }
        bound = bound.min(here);
    }
    Some(bound)
}

#[derive(Clone, Debug)]
struct Vertex {
    cell: (usize, usize),
    alive: bool,
}

#[derive(Clone, Debug)]
struct Path {
    a: usize,
    b: usize,
    /// Cells from `a`'s cell to `b`'s cell, both included.
    cells: Vec<(usize, usize)>,
    alive: bool,
}

impl Path {
    fn length(&self) -> f64 {
        self.cells
            .windows(2)
            .map(|w| {
                let (dx, dy) = (w[0].0 as f64 - w[1].0 as f64, w[0].1 as f64 - w[1].1 as f64);
                (dx * dx + dy * dy).sqrt()
            })
            .sum()
    }
}

/// The skeleton as a graph of pixel paths.
#[derive(Clone, Debug, Default)]
struct SkeletonGraph {
    vertices: Vec<Vertex>,
    paths: Vec<Path>,
}

impl SkeletonGraph {
    fn trace(skel: &CellSet, field: &DistanceField) -> SkeletonGraph {
        let mut g = SkeletonGraph::default();
        let mut clusters = Clusters::find(skel, field, &mut g.vertices);
        let mut visited = vec![false; skel.width() * skel.height()];
        g.trace_paths(skel, &clusters, &mut visited);
        g.trace_rings(skel, &mut clusters.of_cell, &mut visited);
        g
    }

    /// The paths out of every cluster's cells: straight to a neighbouring cluster, or
    /// walked along the skeleton's path cells to the cluster they reach (or back to the
    /// cluster itself at a dead end).
    fn trace_paths(&mut self, skel: &CellSet, clusters: &Clusters, visited: &mut [bool]) {
        let idx = |(x, y): (usize, usize)| y * skel.width() + x;
        let mut direct = std::collections::HashSet::new();
        for (id, cells) in clusters.members.iter().enumerate() {
            for &p in cells {
                for q in skel.neighbours8(p.0, p.1) {
                    let cq = clusters.of_cell.get(&idx(q)).copied();
                    if cq == Some(id) {
                        continue;
                    }
                    if let Some(cq) = cq {
                        if direct.insert((id.min(cq), id.max(cq))) {
                            let mut cells = clusters.route(p);
                            cells.reverse();
                            cells.extend(clusters.route(q));
                            self.paths.push(Path {
                                a: id,
                                b: cq,
                                cells,
                                alive: true,
                            });
                        }
                        continue;
                    }
                    if visited[idx(q)] {
                        continue;
                    }
                    let (end, walked, last) = walk(skel, &clusters.of_cell, visited, p, q);
                    let mut cells = clusters.route(p);
                    cells.reverse();
                    cells.extend(walked);
                    let end = match (end, last) {
                        (Some(e), Some(l)) => {
                            cells.extend(clusters.route(l));
                            e
                        }
                        _ => {
                            cells.push(self.vertices[id].cell);
                            id
                        }
                    };
                    self.paths.push(Path {
                        a: id,
                        b: end,
                        cells,
                        alive: true,
                    });
                }
            }
        }
    }

    /// Rings with no junction or end: one of their cells made a vertex, the ring a path
    /// from it to itself.
    fn trace_rings(&mut self, skel: &CellSet, cluster: &mut Cluster, visited: &mut [bool]) {
        let idx = |(x, y): (usize, usize)| y * skel.width() + x;
        for c in skel.iter() {
            if cluster.contains_key(&idx(c)) || visited[idx(c)] {
                continue;
            }
            let id = self.vertices.len();
            self.vertices.push(Vertex {
                cell: c,
                alive: true,
            });
            cluster.insert(idx(c), id);
            visited[idx(c)] = true;
            if let Some(q) = skel.neighbours8(c.0, c.1).next() {
                let (_, mut cells, _) = walk(skel, cluster, visited, c, q);
                cells.insert(0, c);
                cells.push(c);
                self.paths.push(Path {
                    a: id,
                    b: id,
                    cells,
                    alive: true,
                });
            }
        }
    }

    /// The cells of the live paths and vertices.
    fn cells(&self, width: usize, height: usize) -> CellSet {
        let mut out = CellSet::new(width, height);
        for p in self.paths.iter().filter(|p| p.alive) {
            for &(x, y) in &p.cells {
                out.set(x, y, true);
            }
        }
        for v in self.vertices.iter().filter(|v| v.alive) {
            out.set(v.cell.0, v.cell.1, true);
        }
        out
    }

    fn degree(&self, v: usize) -> usize {
        self.paths
            .iter()
            .filter(|p| p.alive)
            .map(|p| usize::from(p.a == v) + usize::from(p.b == v))
            .sum()
    }

    /// Removes thinning artefacts: rings shorter than π times their vertex's clearance,
    /// and of two parallel paths both that short, the longer (a real loop around an
    /// obstacle is at least about 2π times its clearance long).
    fn drop_pixel_loops(&mut self, field: &DistanceField) {
        let clearance = |v: &Vertex| field.distance(v.cell.0, v.cell.1);
        for i in 0..self.paths.len() {
            let p = &self.paths[i];
            if !p.alive {
                continue;
            }
            let short = std::f64::consts::PI
                * clearance(&self.vertices[p.a]).min(clearance(&self.vertices[p.b]));
            if p.a == p.b && p.length() < short {
                self.paths[i].alive = false;
                continue;
            }
            let parallel = (0..self.paths.len()).find(|&j| {
                let q = &self.paths[j];
                j != i
                    && q.alive
                    && ((q.a, q.b) == (p.a, p.b) || (q.a, q.b) == (p.b, p.a))
                    && q.length() < short
            });
            if let Some(j) = parallel
                && p.length() < short
            {
                let longer = if self.paths[j].length() >= p.length() {
                    j
                } else {
                    i
                };
                self.paths[longer].alive = false;
            }
        }
    }

    fn prune_spurs(&mut self, field: &DistanceField, factor: f64) {
        self.drop_pixel_loops(field);
        loop {
            let mut changed = false;
            let degrees: Vec<usize> = (0..self.vertices.len()).map(|v| self.degree(v)).collect();
            for i in 0..self.paths.len() {
                let p = &self.paths[i];
                if !p.alive || p.a == p.b {
                    continue;
                }
                let (end, junction) = match (degrees[p.a], degrees[p.b]) {
                    (1, d) if d >= 3 => (p.a, p.b),
                    (d, 1) if d >= 3 => (p.b, p.a),
                    _ => continue,
                };
                let (jx, jy) = self.vertices[junction].cell;
                if p.length() < factor * field.distance(jx, jy) {
                    self.paths[i].alive = false;
                    self.vertices[end].alive = false;
                    changed = true;
                }
            }
            changed |= self.dissolve_degree_two();
            if changed {
                self.drop_pixel_loops(field);
            }
            if !changed {
                break;
            }
        }
    }

    /// Joins the two paths of every vertex with exactly two (other than a ring's own).
    fn dissolve_degree_two(&mut self) -> bool {
        let mut changed = false;
        for v in 0..self.vertices.len() {
            if !self.vertices[v].alive {
                continue;
            }
            let incident: Vec<usize> = (0..self.paths.len())
                .filter(|&i| self.paths[i].alive && (self.paths[i].a == v || self.paths[i].b == v))
                .collect();
            if incident.len() != 2 || incident.iter().any(|&i| self.paths[i].a == self.paths[i].b) {
                continue;
            }
            let (p1, p2) = (
                self.paths[incident[0]].clone(),
                self.paths[incident[1]].clone(),
            );
            // Orient p1 to end at v and p2 to start at v.
            let mut c1 = p1.cells.clone();
            let s1 = if p1.b == v {
                p1.a
            } else {
                c1.reverse();
                p1.b
            };
            let mut c2 = p2.cells.clone();
            let e2 = if p2.a == v {
                p2.b
            } else {
                c2.reverse();
                p2.a
            };
            c1.pop();
            c1.extend(c2);
            self.paths[incident[0]] = Path {
                a: s1,
                b: e2,
                cells: c1,
                alive: true,
            };
            self.paths[incident[1]].alive = false;
            self.vertices[v].alive = false;
            changed = true;
        }
        changed
    }

    fn navigation_graph(
        &self,
        grid: &OccupancyGrid,
        field: &DistanceField,
        params: &GvdParams,
    ) -> NodeGraph {
        let res = grid.resolution;
        let radius_cells = params.robot_radius / res;
        let spacing_cells = (params.node_spacing / res).max(1.0);
        let mut graph = NodeGraph::default();
        let mut index: Vec<Option<NodeIndex>> = vec![None; self.vertices.len()];
        let node = |cell: (usize, usize), kind| {
            let (x, y) = grid.cell_to_world(cell.0 as f64, cell.1 as f64);
            NavNode {
                cell,
                x,
                y,
                clearance: (field.distance(cell.0, cell.1) - CENTRE_MARGIN) * res,
                kind,
            }
        };
        for (v, vertex) in self.vertices.iter().enumerate() {
            if !vertex.alive {
                continue;
            }
            let kind = match self.degree(v) {
                0 | 1 => NodeKind::DeadEnd,
                2 => NodeKind::Waypoint,
                _ => NodeKind::Junction,
            };
            index[v] = Some(graph.add_node(node(vertex.cell, kind)));
        }
        // The node at each cell: paths that leave a large cluster run along the same
        // cells for a while (the routes to its representative), and a path merged
        // through a dissolved vertex may go in and back out along one route. A cell
        // holds one node, so shared stretches share their waypoints and edges.
        let mut at_cell: FxHashMap<(usize, usize), NodeIndex> = FxHashMap::default();
        for (v, vertex) in self.vertices.iter().enumerate() {
            if let Some(i) = index[v] {
                at_cell.entry(vertex.cell).or_insert(i);
            }
        }
        let paths: Vec<Path> = self
            .paths
            .iter()
            .filter(|p| p.alive)
            .map(|p| Path {
                cells: waypoints::without_backtracks(&p.cells),
                ..p.clone()
            })
            // A ring that only went out and back is no ring.
            .filter(|p| p.a != p.b || p.cells.len() > 3)
            .collect();
        let mut pair_count = std::collections::HashMap::new();
        for p in &paths {
            *pair_count.entry((p.a.min(p.b), p.a.max(p.b))).or_insert(0) += 1;
        }
        for p in &paths {
            let length = p.length();
            // Evenly spaced waypoints; a ring needs two, a parallel path one, so that the
            // graph has neither self-loops nor parallel edges.
            let mut pieces = (length / spacing_cells).ceil().max(1.0) as usize;
            if p.a == p.b {
                pieces = pieces.max(3);
            } else if pair_count[&(p.a.min(p.b), p.a.max(p.b))] > 1 {
                pieces = pieces.max(2);
            }
            let mut cuts = waypoints::cuts(&p.cells, length, length / pieces as f64, |c| {
                at_cell.contains_key(&c)
            });
            // Split any segment that does not keep the robot's clearance.
            let mut i = 0;
            while i + 1 < cuts.len() {
                let (s, e) = (cuts[i], cuts[i + 1]);
                if e - s >= 2 && segment_clearance(field, p.cells[s], p.cells[e]) < radius_cells {
                    cuts.insert(i + 1, (s + e) / 2);
                } else {
                    i += 1;
                }
            }
            let mut prev = index[p.a].expect("alive vertex");
            for (k, &c) in cuts.iter().enumerate().skip(1) {
                let here = if k == cuts.len() - 1 {
                    index[p.b].expect("alive vertex")
                } else {
                    let cell = p.cells[c];
                    *at_cell
                        .entry(cell)
                        .or_insert_with(|| graph.add_node(node(cell, NodeKind::Waypoint)))
                };
                if here != prev && graph.find_edge(prev, here).is_none() {
                    let (a, b) = (&graph[prev], &graph[here]);
                    let (dx, dy) = (b.x - a.x, b.y - a.y);
                    let clearance = segment_clearance(field, a.cell, b.cell) * res;
                    graph.add_edge(
                        prev,
                        here,
                        NavEdge {
                            length: (dx * dx + dy * dy).sqrt(),
                            bearing: dy.atan2(dx).to_degrees().rem_euclid(360.0),
                            clearance,
                        },
                    );
                }
                prev = here;
            }
        }
        drop_short_spurs(&mut graph);
        settle_kinds(&mut graph);
        graph
    }
}

/// Each node's kind as its edges make it: a waypoint that shared stretches branch from is
/// a junction; a junction the spurs left is one no more, and a node they left at the end
/// of a branch is a dead end.
fn settle_kinds(graph: &mut NodeGraph) {
    for i in graph.node_indices() {
        graph[i].kind = match (graph[i].kind, graph.edges(i).count()) {
            (_, 3..) => NodeKind::Junction,
            (_, 0 | 1) => NodeKind::DeadEnd,
            (NodeKind::Junction, _) => NodeKind::Waypoint,
            (kind, _) => kind,
        };
    }
}

/// Drops, until none is left, the dead-end branches shorter than the clearance at the
/// waypoint they leave (where paths that shared cells part: the skeleton's pruning
/// measured them from their cluster's representative cell, and passed them).
fn drop_short_spurs(graph: &mut NodeGraph) {
    use petgraph::visit::EdgeRef;
    loop {
        let mut dropped = vec![false; graph.node_count()];
        let mut any = false;
        for start in graph.node_indices() {
            if dropped[start.index()] || graph.neighbors(start).count() != 1 {
                continue;
            }
            let Some(first) = graph.edges(start).find(|e| e.target() != start) else {
                continue;
            };
            let (at, length) = along_waypoints(graph, start, first);
            if at == start
                || graph[at].kind != NodeKind::Waypoint
                || graph.neighbors(at).count() < 3
                || length >= graph[at].clearance
            {
                continue;
            }
            let (mut prev, mut here) = (start, first.target());
            dropped[start.index()] = true;
            while here != at {
                dropped[here.index()] = true;
                let Some(next) = graph.neighbors(here).find(|&m| m != prev) else {
                    break;
                };
                (prev, here) = (here, next);
            }
            any = true;
        }
        if !any {
            return;
        }
        *graph = graph.filter_map(
            |i, n| (!dropped[i.index()]).then(|| n.clone()),
            |_, e| Some(e.clone()),
        );
    }
}

/// The vertex (cluster) of each non-path skeleton cell, by grid index.
type Cluster = FxHashMap<usize, usize>;

/// The clusters of the skeleton's cells that are not on a path (degree ≠ 2): each one a
/// vertex at its cell of most clearance, with routes inside it towards that cell. The
/// skeleton is a small share of the grid: its cells' clusters and routes are kept by
/// index in maps, not in arrays of the grid's size (which cost their pages at every
/// tracing).
struct Clusters {
    /// Each clustered cell's cluster.
    of_cell: Cluster,
    /// Each clustered cell's next cell towards its cluster's representative (itself for
    /// the representative).
    parent: FxHashMap<usize, usize>,
    /// Each cluster's cells, in row order.
    members: Vec<Vec<(usize, usize)>>,
    width: usize,
}

impl Clusters {
    /// The clusters of `skel`, their vertices pushed onto `vertices`.
    fn find(skel: &CellSet, field: &DistanceField, vertices: &mut Vec<Vertex>) -> Clusters {
        let w = skel.width();
        let idx = |(x, y): (usize, usize)| y * w + x;
        let degree = |c: (usize, usize)| skel.neighbours8(c.0, c.1).count();
        let mut out = Clusters {
            of_cell: FxHashMap::default(),
            parent: FxHashMap::default(),
            members: Vec::new(),
            width: w,
        };
        for c in skel.iter() {
            if degree(c) == 2 || out.of_cell.contains_key(&idx(c)) {
                continue;
            }
            let id = vertices.len();
            let mut stack = vec![c];
            out.of_cell.insert(idx(c), id);
            let mut cells = Vec::new();
            while let Some(p) = stack.pop() {
                cells.push(p);
                for q in skel.neighbours8(p.0, p.1) {
                    if degree(q) != 2 && !out.of_cell.contains_key(&idx(q)) {
                        out.of_cell.insert(idx(q), id);
                        stack.push(q);
                    }
                }
            }
            cells.sort_unstable_by_key(|&(x, y)| (y, x));
            let best = *cells
                .iter()
                .max_by_key(|&&(x, y)| (field.squared(x, y), std::cmp::Reverse((y, x))))
                .expect("a cluster has a cell");
            // Routes inside the cluster, towards its representative cell.
            out.parent.insert(idx(best), idx(best));
            let mut queue = std::collections::VecDeque::from([best]);
            while let Some(p) = queue.pop_front() {
                for q in skel.neighbours8(p.0, p.1) {
                    if out.of_cell.get(&idx(q)) == Some(&id) && !out.parent.contains_key(&idx(q)) {
                        out.parent.insert(idx(q), idx(p));
                        queue.push_back(q);
                    }
                }
            }
            vertices.push(Vertex {
                cell: best,
                alive: true,
            });
            out.members.push(cells);
        }
        out
    }

    /// The cells from `c` (in a cluster) to its cluster's representative.
    fn route(&self, c: (usize, usize)) -> Vec<(usize, usize)> {
        let w = self.width;
        let mut cells = vec![c];
        let mut i = c.1 * w + c.0;
        while self.parent[&i] != i {
            i = self.parent[&i];
            cells.push((i % w, i / w));
        }
        cells
    }
}

/// What [`walk`] found: the cluster reached (if any), the path cells walked, and the
/// cluster cell reached.
type Walked = (Option<usize>, Vec<(usize, usize)>, Option<(usize, usize)>);

/// Walks from `from` through `first` along path cells (degree 2) until a vertex cell;
/// returns that vertex's cluster (if any), the path cells walked, and the cluster cell
/// reached.
fn walk(
    skel: &CellSet,
    cluster: &Cluster,
    visited: &mut [bool],
    from: (usize, usize),
    first: (usize, usize),
) -> Walked {
    let w = skel.width();
    let idx = |(x, y): (usize, usize)| y * w + x;
    let mut cells = Vec::new();
    let (mut prev, mut cur) = (from, first);
    loop {
        if let Some(&c) = cluster.get(&idx(cur)) {
            return (Some(c), cells, Some(cur));
        }
        if visited[idx(cur)] {
            // Back at the start of a ring.
            return (None, cells, None);
        }
        visited[idx(cur)] = true;
        cells.push(cur);
        let next = skel
            .neighbours8(cur.0, cur.1)
            .find(|&q| {
                q != prev && (cluster.contains_key(&idx(q)) || !visited[idx(q)] || q == from)
            })
            .or_else(|| skel.neighbours8(cur.0, cur.1).find(|&q| q != prev));
        match next {
            Some(n) => {
                prev = cur;
                cur = n;
            }
            None => return (None, cells, None),
        }
    }
}
