//! From an occupancy map to a world model: the node graph, rooms from the room
//! segmentation, and (until semantics files exist) one space per room.
//!
//! Names: rooms `r1…`, spaces `s1…` (space `sK` is room `rK`'s), nodes `n1…` in the node
//! graph's order. The robot starts at `n1`, heading 0°, unless the caller moves it.

use crate::distance::DistanceField;
use crate::gvd::{self, CellSet, GvdParams};
use crate::occupancy::OccupancyGrid;
use crate::segmentation::{Labels, SegmentationParams, segment_rooms};
use crate::topology::{NodeGraph, node_graph, pruned_skeleton};
use crate::world::{Node, Robot, Space, World};
use std::collections::BTreeMap;

/// A world model built from a map, with what it was built from.
#[derive(Clone, Debug)]
pub struct BuiltWorld {
    /// The world file's content.
    pub world: World,
    /// The L0 graph (node `i` is `n{i+1}`).
    pub graph: NodeGraph,
    /// The pruned GVD.
    pub skeleton: CellSet,
    /// Room segment of every cell.
    pub rooms: Labels,
    /// Space id (1-based, as in `--labels`) of every cell, 0 elsewhere.
    pub space_of_cell: Vec<u16>,
}

/// Builds the world model of a map.
pub fn build_world(
    grid: &OccupancyGrid,
    gvd_params: &GvdParams,
    seg_params: &SegmentationParams,
) -> Option<BuiltWorld> {
    let field = DistanceField::of_free_space(grid);
    let raw = gvd::skeleton(&field, grid.resolution, gvd_params);
    let skeleton = pruned_skeleton(&raw, &field, gvd_params);
    let graph = node_graph(grid, gvd_params);
    if graph.node_count() == 0 {
        return None;
    }
    let (labels, _) = segment_rooms(grid, &field, &skeleton, seg_params);
    // Rooms are the segments that hold a node, numbered in node order.
    let mut room_of_label: BTreeMap<u32, usize> = BTreeMap::new();
    let mut node_room = Vec::with_capacity(graph.node_count());
    for n in graph.node_weights() {
        let label = labels.get(n.cell.0, n.cell.1);
        let next = room_of_label.len();
        node_room.push(*room_of_label.entry(label).or_insert(next));
    }
    let rooms: Vec<String> = (1..=room_of_label.len()).map(|i| format!("r{i}")).collect();
    let spaces: Vec<Space> = (1..=room_of_label.len())
        .map(|i| Space {
            name: format!("s{i}"),
            room: format!("r{i}"),
        })
        .collect();
    let nodes: Vec<Node> = graph
        .node_weights()
        .zip(&node_room)
        .enumerate()
        .map(|(i, (n, &room))| Node {
            name: format!("n{}", i + 1),
            space: format!("s{}", room + 1),
            x: round_mm(n.x),
            y: round_mm(n.y),
            clearance: Some(round_mm(n.clearance)),
        })
        .collect();
    let edges: Vec<(String, String)> = graph
        .edge_indices()
        .map(|e| {
            let (a, b) = graph.edge_endpoints(e).expect("edge");
            (format!("n{}", a.index() + 1), format!("n{}", b.index() + 1))
        })
        .collect();
    let mut space_of_cell = vec![0u16; grid.width() * grid.height()];
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if let Some(&room) = room_of_label.get(&labels.get(x, y))
                && labels.get(x, y) != 0
            {
                space_of_cell[y * grid.width() + x] = u16::try_from(room + 1).unwrap_or(u16::MAX);
            }
        }
    }
    Some(BuiltWorld {
        world: World {
            rooms,
            spaces,
            nodes,
            edges,
            objects: Vec::new(),
            robot: Robot {
                node: "n1".into(),
                heading: 0.0,
            },
        },
        graph,
        skeleton,
        rooms: labels,
        space_of_cell,
    })
}

fn round_mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// The `--labels` image: 16-bit grey, the map's size, one id per space (1-based), 0
/// elsewhere; image row 0 at the top.
pub fn labels_png(built: &BuiltWorld, width: usize, height: usize) -> Vec<u8> {
    let mut img =
        image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::new(width as u32, height as u32);
    for y in 0..height {
        for x in 0..width {
            img.put_pixel(
                x as u32,
                (height - 1 - y) as u32,
                image::Luma([built.space_of_cell[y * width + x]]),
            );
        }
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("encoding a PNG in memory does not fail");
    out.into_inner()
}
