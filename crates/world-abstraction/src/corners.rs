//! Corner nodes. The shortest way between two places bends only at the corners an
//! obstacle turns toward the free space (a door's jamb, the end of a wall, the corner of a
//! pillar or a table); the GVD runs down the middle of the free space and has no node
//! there, so a way along it swings wide of every such corner, and a place in a room's
//! corner reaches the graph only at the room's middle. [`corner_nodes`] places a node
//! beside each such corner, [`STAND_OFF`] beyond the robot's radius off it along the
//! corner's bisector, in a room that holds nodes of the GVD; [`crate::shortcuts`] then
//! joins them to the nodes of their room in sight, and [`drop_loose`] takes away those
//! left with fewer than two edges (a node of one edge would be a spur).
//!
//! A corner is found from the distance field's nearest obstacle cells: the cells of a
//! ring round the obstacles (between [`RING`] metres beyond the robot's radius) whose
//! nearest obstacle cell is one and the same make a wedge; along a straight wall each
//! obstacle cell is nearest to a thin strip of the ring, at a corner to a wedge as wide as
//! the corner turns. Obstacle cells nearest to a wedge of at least [`LEAST_TURN`] are
//! corners; of corners closer than [`SPACING`], the one with the widest wedge is kept.

use crate::distance::DistanceField;
use crate::labels::Labels;
use crate::occupancy::OccupancyGrid;
use crate::topology::{CENTRE_MARGIN, NavNode, NodeGraph, NodeKind};
use std::collections::HashMap;

/// The ring round the obstacles, metres beyond the robot's radius: from, to.
pub const RING: (f64, f64) = (0.1, 0.3);

/// The least turn of a corner, radians (30°).
pub const LEAST_TURN: f64 = std::f64::consts::PI / 6.0;

/// Corner nodes closer than this, metres, are one.
pub const SPACING: f64 = 0.5;

/// How far beyond the robot's radius a corner node stands off its corner, metres (at
/// least two cells): with the radius, the clearance a robot keeps passing the corner.
pub const STAND_OFF: f64 = 0.2;

/// The ring cells an obstacle cell is nearest to: how many, and the sum of the unit
/// vectors from it to them (along the wedge's bisector).
#[derive(Clone, Copy, Debug, Default)]
struct Wedge {
    cells: f64,
    x: f64,
    y: f64,
}

/// Adds a node beside each corner of the obstacles of `grid` (distance field `field`)
/// for a robot of radius `radius` metres, in the rooms of `labels` that hold a node of
/// `graph`; returns how many.
pub fn corner_nodes(
    graph: &mut NodeGraph,
    grid: &OccupancyGrid,
    field: &DistanceField,
    labels: &Labels,
    radius: f64,
) -> usize {
    let rooms: std::collections::BTreeSet<u32> = graph
        .node_weights()
        .map(|n| labels.get(n.cell.0, n.cell.1))
        .collect();
    let res = grid.resolution;
    let r = radius / res;
    let (inner, outer) = (r + RING.0 / res, r + RING.1 / res);
    // Each obstacle cell's share of the ring.
    let mut wedge: HashMap<(i32, i32), Wedge> = HashMap::new();
    let (inner_sq, outer_sq) = (inner * inner, outer * outer);
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let sq = field.squared(x, y) as f64;
            if sq < inner_sq || sq > outer_sq || !grid.is_free(x, y) {
                continue;
            }
            let o = field.nearest(x, y);
            let d = sq.sqrt();
            let w = wedge.entry(o).or_default();
            w.cells += 1.0;
            w.x += (x as f64 - f64::from(o.0)) / d;
            w.y += (y as f64 - f64::from(o.1)) / d;
        }
    }
    // A wedge of angle θ holds about θ / 2 · (outer² − inner²) cells of the ring.
    let least = LEAST_TURN / 2.0 * (outer_sq - inner_sq);
    let mut corners: Vec<((i32, i32), Wedge)> = wedge
        .into_iter()
        .filter(|(_, w)| w.cells >= least)
        .collect();
    corners.sort_by(|a, b| b.1.cells.total_cmp(&a.1.cells).then(a.0.cmp(&b.0)));
    let off = r + (STAND_OFF / res).max(2.0);
    let spacing = SPACING / res;
    let mut placed: Vec<(f64, f64)> = Vec::new();
    let mut added = 0;
    for (o, Wedge { x: sx, y: sy, .. }) in corners {
        let len = sx.hypot(sy);
        if len < 1e-9 {
            continue;
        }
        let (px, py) = (
            f64::from(o.0) + sx / len * off,
            f64::from(o.1) + sy / len * off,
        );
        let (cx, cy) = (px.round(), py.round());
        if cx < 0.0 || cy < 0.0 || cx >= grid.width() as f64 || cy >= grid.height() as f64 {
            continue;
        }
        let cell = (cx as usize, cy as usize);
        let clearance = (field.distance(cell.0, cell.1) - CENTRE_MARGIN) * res;
        if !grid.is_free(cell.0, cell.1)
            || clearance < radius
            || !rooms.contains(&labels.get(cell.0, cell.1))
        {
            continue;
        }
        if placed
            .iter()
            .any(|&(qx, qy)| (qx - px).hypot(qy - py) < spacing)
        {
            continue;
        }
        placed.push((px, py));
        let (x, y) = grid.cell_to_world(cx, cy);
        graph.add_node(NavNode {
            cell,
            x,
            y,
            clearance,
            kind: NodeKind::Waypoint,
        });
        added += 1;
    }
    added
}

/// Takes away the corner nodes (those from index `first` on) with fewer than two edges,
/// until none is left; the nodes before `first` keep their indices.
pub fn drop_loose(graph: &mut NodeGraph, first: usize) {
    loop {
        let loose = |g: &NodeGraph, n: petgraph::graph::NodeIndex| {
            n.index() >= first && g.neighbors(n).count() < 2
        };
        if !graph.node_indices().any(|n| loose(graph, n)) {
            return;
        }
        *graph = graph.filter_map(
            |n, w| (!loose(graph, n)).then(|| w.clone()),
            |_, e| Some(e.clone()),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gvd::GvdParams;
    use crate::topology::node_graph;

    #[test]
    fn a_pillar_gets_a_node_off_each_corner_and_the_walls_none() {
        // A 10 m × 8 m room (5 cm cells) and a 1 m square pillar in it.
        let pillar = |x: usize, y: usize| (90..110).contains(&x) && (70..90).contains(&y);
        let grid = OccupancyGrid::from_fn(200, 160, |x, y| {
            x == 0 || y == 0 || x == 199 || y == 159 || pillar(x, y)
        });
        let field = DistanceField::of_free_space(&grid);
        let params = GvdParams::default();
        let mut graph = node_graph(&grid, &params);
        let gvd = graph.clone();
        let labels = Labels::from_vec(200, 160, vec![1; 200 * 160]);
        let added = corner_nodes(&mut graph, &grid, &field, &labels, params.robot_radius);
        assert_eq!(added, 4);
        // Each stands off its own corner by the radius and the stand-off, along the
        // diagonal.
        let off = (params.robot_radius + STAND_OFF) / grid.resolution;
        let mut corners = [(89.0, 69.0), (110.0, 69.0), (89.0, 90.0), (110.0, 90.0)].to_vec();
        for n in graph.node_indices().skip(gvd.node_count()) {
            let (x, y) = (graph[n].cell.0 as f64, graph[n].cell.1 as f64);
            let at = corners
                .iter()
                .position(|&(cx, cy)| ((x - cx).hypot(y - cy) - off).abs() <= 1.5)
                .unwrap_or_else(|| panic!("node at ({x}, {y}) is off no corner"));
            corners.remove(at);
            assert!(graph[n].clearance >= params.robot_radius);
        }
        // Joined to the room's nodes in sight; none is left with fewer than two edges, and
        // the GVD's nodes keep their places.
        crate::shortcuts::add_shortcuts(&mut graph, &field, &labels, grid.resolution, &params);
        drop_loose(&mut graph, gvd.node_count());
        assert!(graph.node_count() > gvd.node_count());
        for n in graph.node_indices() {
            if n.index() < gvd.node_count() {
                assert_eq!(graph[n], gvd[n]);
            } else {
                assert!(graph.neighbors(n).count() >= 2);
            }
        }
    }
}
