//! From an occupancy map to a world model: the node graph, rooms from the room
//! segmentation, spaces from a semantics file's regions or one per room.
//!
//! Names: rooms `r1…`, nodes `n1…` in the node graph's order; a node inside a semantics
//! region is in the space named by the region (whose room is the one holding most of the
//! region's nodes), any other node in its room's space `sK` (for room `rK`). Objects and
//! the robot go to their nearest node; without a semantics file the robot starts at the
//! node with the most clearance in the largest connected piece of the node graph, heading
//! 0°.

use crate::distance::DistanceField;
use crate::gvd::{self, CellSet, GvdParams};
use crate::labels::Labels;
use crate::occupancy::OccupancyGrid;
use crate::segmentation::{SegmentationParams, segment_rooms};
use crate::semantics::Semantics;
use crate::topology::{NodeGraph, topology_of};
use std::collections::BTreeMap;
use world_model::world::{Node, Object, Robot, Space, World};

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
    /// Bridges laid through gaps the GVD leaves out ([`crate::bridges`]).
    pub bridges: usize,
}

impl BuiltWorld {
    /// The pieces of the node graph other than the largest: for each, its nodes and the
    /// rooms they are in (a robot in one piece cannot be planned into another). After the
    /// bridges, these are pieces the free space at the robot's radius keeps apart.
    pub fn cut_off(&self) -> Vec<(usize, Vec<String>)> {
        let n = self.graph.node_count();
        let (piece, sizes) = crate::topology::pieces(&self.graph);
        let Some(largest) = crate::topology::largest_piece(&sizes) else {
            return Vec::new();
        };
        let room_of = |i: usize| {
            let space = &self.world.nodes[i].space;
            self.world
                .spaces
                .iter()
                .find(|s| &s.name == space)
                .map_or_else(String::new, |s| s.room.clone())
        };
        (0..sizes.len())
            .filter(|&p| p != largest)
            .map(|p| {
                let mut rooms: Vec<String> =
                    (0..n).filter(|&i| piece[i] == p).map(room_of).collect();
                rooms.sort();
                rooms.dedup();
                (sizes[p], rooms)
            })
            .collect()
    }
}

/// Why a world cannot be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BuildError {
    /// The map has no room for the robot.
    Map(String),
    /// The semantics file does not fit the map.
    Semantics(String),
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::Map(m) | BuildError::Semantics(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for BuildError {}

/// Builds the world model of a map. Fails when no place has room for the robot, or when
/// the semantics do not fit the map (a region with no node, a name taken twice).
pub fn build_world(
    grid: &OccupancyGrid,
    gvd_params: &GvdParams,
    seg_params: &SegmentationParams,
    semantics: Option<&Semantics>,
) -> Result<BuiltWorld, BuildError> {
    let field = DistanceField::of_free_space(grid);
    let raw = gvd::skeleton(&field, grid.resolution, gvd_params);
    let (mut graph, skeleton) = topology_of(grid, &field, &raw, gvd_params);
    if graph.node_count() == 0 {
        return Err(BuildError::Map(format!(
            "no place in the map has room for a robot of radius {} m",
            gvd_params.robot_radius
        )));
    }
    let (labels, _) = segment_rooms(grid, &field, &skeleton, seg_params);
    let bridges = crate::bridges::add_bridges(&mut graph, grid, &field, gvd_params.robot_radius);
    let gvd_nodes = graph.node_count();
    if gvd_params.corner_nodes {
        crate::corners::corner_nodes(&mut graph, grid, &field, &labels, gvd_params.robot_radius);
    }
    crate::shortcuts::add_shortcuts(&mut graph, &field, &labels, grid.resolution, gvd_params);
    crate::corners::drop_loose(&mut graph, gvd_nodes);
    let empty = Semantics::default();
    let sem = semantics.unwrap_or(&empty);
    let places = Places::assign(&graph, &labels, sem)?;
    let space_of_cell = places.space_of_cells(grid, &labels, sem);
    Ok(BuiltWorld {
        world: places.world(&graph, sem),
        graph,
        skeleton,
        rooms: labels,
        space_of_cell,
        bridges,
    })
}

/// Where every node is: its room, its semantics region, its space.
struct Places {
    /// Each node's position.
    positions: Vec<(f64, f64)>,
    /// Rooms are the segments that hold a node, numbered in node order.
    room_of_label: BTreeMap<u32, usize>,
    node_room: Vec<usize>,
    /// Each node's region: the first region containing it.
    node_region: Vec<Option<usize>>,
    spaces: Vec<Space>,
    /// Each region's space, and each room's default space (`usize::MAX`: none).
    region_space: Vec<usize>,
    default_space: Vec<usize>,
    node_space: Vec<usize>,
}

impl Places {
    fn assign(graph: &NodeGraph, labels: &Labels, sem: &Semantics) -> Result<Places, BuildError> {
        let mut room_of_label: BTreeMap<u32, usize> = BTreeMap::new();
        let mut node_room = Vec::with_capacity(graph.node_count());
        for n in graph.node_weights() {
            let label = labels.get(n.cell.0, n.cell.1);
            let next = room_of_label.len();
            node_room.push(*room_of_label.entry(label).or_insert(next));
        }
        let positions: Vec<(f64, f64)> = graph.node_weights().map(|n| (n.x, n.y)).collect();
        let node_region: Vec<Option<usize>> = positions
            .iter()
            .map(|&(x, y)| sem.regions.iter().position(|r| r.contains(x, y)))
            .collect();
        let mut places = Places {
            positions,
            default_space: vec![usize::MAX; room_of_label.len()],
            room_of_label,
            node_room,
            node_region,
            spaces: Vec::new(),
            region_space: vec![usize::MAX; sem.regions.len()],
            node_space: Vec::new(),
        };
        places.region_spaces(sem)?;
        places.default_spaces(sem)?;
        places.node_space = (0..places.node_room.len())
            .map(|i| {
                places.node_region[i].map_or(places.default_space[places.node_room[i]], |r| {
                    places.region_space[r]
                })
            })
            .collect();
        let positions = &places.positions;
        let nearest = |x: f64, y: f64| {
            nearest_of(positions, 0..positions.len(), x, y).expect("at least one node")
        };
        let renumber = split_by_marks(
            graph,
            sem,
            &places.node_room,
            &places.node_region,
            &nearest,
            &mut places.spaces,
            &mut places.node_space,
        );
        for s in places
            .region_space
            .iter_mut()
            .chain(places.default_space.iter_mut())
        {
            if *s != usize::MAX {
                *s = renumber.get(*s).copied().unwrap_or(usize::MAX);
            }
        }
        Ok(places)
    }

    /// The node nearest to `(x, y)`.
    fn nearest(&self, x: f64, y: f64) -> usize {
        nearest_of(&self.positions, 0..self.positions.len(), x, y).expect("at least one node")
    }

    /// A space for each region, in the room holding most of its nodes (ties: the lower).
    fn region_spaces(&mut self, sem: &Semantics) -> Result<(), BuildError> {
        for (ri, region) in sem.regions.iter().enumerate() {
            let mut count: BTreeMap<usize, usize> = BTreeMap::new();
            for (i, r) in self.node_region.iter().enumerate() {
                if *r == Some(ri) {
                    *count.entry(self.node_room[i]).or_default() += 1;
                }
            }
            let Some((&room, _)) = count
                .iter()
                .max_by_key(|&(&room, &n)| (n, std::cmp::Reverse(room)))
            else {
                return Err(BuildError::Semantics(format!(
                    "region `{}` contains no node: check its coordinates (metres, map frame)",
                    region.name
                )));
            };
            self.region_space[ri] = self.spaces.len();
            self.spaces.push(Space {
                name: region.name.clone(),
                room: format!("r{}", room + 1),
            });
        }
        Ok(())
    }

    /// A default space for each room that keeps nodes outside every region.
    fn default_spaces(&mut self, sem: &Semantics) -> Result<(), BuildError> {
        for (i, &room) in self.node_room.iter().enumerate() {
            if self.node_region[i].is_none() && self.default_space[room] == usize::MAX {
                let name = format!("s{}", room + 1);
                if sem.regions.iter().any(|r| r.name == name) {
                    return Err(BuildError::Semantics(format!(
                        "region name `{name}` is the name of a room's default space: rename the region"
                    )));
                }
                self.default_space[room] = self.spaces.len();
                self.spaces.push(Space {
                    name,
                    room: format!("r{}", room + 1),
                });
            }
        }
        Ok(())
    }

    /// The world file's content.
    fn world(&self, graph: &NodeGraph, sem: &Semantics) -> World {
        let mut rooms: Vec<String> = self.spaces.iter().map(|s| s.room.clone()).collect();
        rooms.sort_by_key(|r| r[1..].parse::<usize>().unwrap_or(0));
        rooms.dedup();
        let nodes: Vec<Node> = graph
            .node_weights()
            .enumerate()
            .map(|(i, n)| Node {
                name: format!("n{}", i + 1),
                space: self.spaces[self.node_space[i]].name.clone(),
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
        let objects: Vec<Object> = sem
            .objects
            .iter()
            .map(|o| Object {
                name: o.name.clone(),
                node: format!("n{}", self.nearest(o.x, o.y) + 1),
            })
            .collect();
        let robot = match &sem.robot {
            Some(start) => Robot {
                node: format!("n{}", self.nearest(start.x, start.y) + 1),
                heading: start.heading,
            },
            None => Robot {
                node: default_start(&nodes, &edges),
                heading: 0.0,
            },
        };
        World {
            rooms,
            spaces: self.spaces.clone(),
            nodes,
            edges,
            objects,
            robot,
            floors: Vec::new(),
            initially: sem.initially.clone(),
            facts: sem.facts.clone(),
        }
    }

    /// Space of every cell, for `--labels`: its region if inside one, else its room's
    /// default space, or in a room split by marked objects the space of the nearest of
    /// the room's nodes (0 where there is none).
    fn space_of_cells(&self, grid: &OccupancyGrid, labels: &Labels, sem: &Semantics) -> Vec<u16> {
        let rooms = self.room_of_label.len();
        let mut split_rooms = vec![false; rooms];
        let mut room_nodes: Vec<Vec<usize>> = vec![Vec::new(); rooms];
        for (i, &room) in self.node_room.iter().enumerate() {
            if self.node_region[i].is_none() {
                room_nodes[room].push(i);
                if self.node_space[i] != self.default_space[room] {
                    split_rooms[room] = true;
                }
            }
        }
        let mut space_of_cell = vec![0u16; grid.width() * grid.height()];
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let label = labels.get(x, y);
                if label == 0 {
                    continue;
                }
                let (wx, wy) = grid.cell_to_world(x as f64, y as f64);
                let space = match sem.regions.iter().position(|r| r.contains(wx, wy)) {
                    Some(r) if self.region_space[r] != usize::MAX => Some(self.region_space[r]),
                    _ => self.room_of_label.get(&label).and_then(|&room| {
                        if split_rooms[room] {
                            // The space of the room's nearest node outside every region.
                            nearest_of(&self.positions, room_nodes[room].iter().copied(), wx, wy)
                                .map(|n| self.node_space[n])
                        } else {
                            Some(self.default_space[room]).filter(|&s| s != usize::MAX)
                        }
                    }),
                };
                if let Some(s) = space {
                    space_of_cell[y * grid.width() + x] = u16::try_from(s + 1).unwrap_or(u16::MAX);
                }
            }
        }
        space_of_cell
    }
}

/// Where the robot starts when nothing says: the node with the most clearance in the
/// largest connected piece of the node graph (a map often has small unreachable pockets;
/// starting in one, nothing could be planned).
fn default_start(nodes: &[Node], edges: &[(String, String)]) -> String {
    let index: std::collections::HashMap<&str, usize> = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.name.as_str(), i))
        .collect();
    let mut uf = petgraph::unionfind::UnionFind::<usize>::new(nodes.len());
    for (a, b) in edges {
        if let (Some(&i), Some(&j)) = (index.get(a.as_str()), index.get(b.as_str())) {
            uf.union(i, j);
        }
    }
    let mut size = vec![0usize; nodes.len()];
    for i in 0..nodes.len() {
        size[uf.find(i)] += 1;
    }
    let best = (0..nodes.len())
        .max_by(|&i, &j| {
            let key = |k: usize| (size[uf.find(k)], nodes[k].clearance.unwrap_or(0.0));
            let (a, b) = (key(i), key(j));
            a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(j.cmp(&i))
        })
        .unwrap_or(0);
    nodes
        .get(best)
        .map_or_else(|| "n1".into(), |n| n.name.clone())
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

/// The node among `candidates` nearest to `(x, y)` (the first of equals).
fn nearest_of(
    positions: &[(f64, f64)],
    candidates: impl Iterator<Item = usize>,
    x: f64,
    y: f64,
) -> Option<usize> {
    let d = |n: usize| (positions[n].0 - x).powi(2) + (positions[n].1 - y).powi(2);
    candidates.min_by(|&a, &b| d(a).total_cmp(&d(b)))
}

/// Splits the rooms that hold objects marked with a space (`space: Some("kitchen")` in
/// the semantics file): each of the room's nodes outside every region goes to the space
/// of the marked object nearest to it along the graph, inside the room; nodes no marked
/// object reaches keep the room's default space. A mark used in several rooms names a
/// space in each: `kitchen`, `kitchen-2`, …; a space left with no node is dropped.
/// Returns the new index of every old space (`usize::MAX` for a dropped one).
fn split_by_marks(
    graph: &NodeGraph,
    sem: &Semantics,
    node_room: &[usize],
    node_region: &[Option<usize>],
    nearest: &dyn Fn(f64, f64) -> usize,
    spaces: &mut Vec<Space>,
    node_space: &mut [usize],
) -> Vec<usize> {
    use petgraph::visit::EdgeRef;
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    // Seeds: (node, mark) for marked objects whose node lies outside every region.
    let mut seeds: Vec<(usize, &str)> = Vec::new();
    for o in &sem.objects {
        if let Some(mark) = &o.space {
            let n = nearest(o.x, o.y);
            if node_region[n].is_none() {
                seeds.push((n, mark.as_str()));
            }
        }
    }
    if seeds.is_empty() {
        return (0..spaces.len()).collect();
    }
    // One space per (room, mark), in the order the marks appear.
    let mut space_of: BTreeMap<(usize, &str), usize> = BTreeMap::new();
    let mut seed_space = Vec::with_capacity(seeds.len());
    for &(n, mark) in &seeds {
        let room = node_room[n];
        let s = *space_of.entry((room, mark)).or_insert_with(|| {
            let mut name = mark.to_owned();
            let mut k = 2;
            while spaces.iter().any(|s| s.name == name) {
                name = format!("{mark}-{k}");
                k += 1;
            }
            spaces.push(Space {
                name,
                room: format!("r{}", room + 1),
            });
            spaces.len() - 1
        });
        seed_space.push(s);
    }
    // Multi-source Dijkstra over the graph, inside each room, outside the regions.
    let n = node_room.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut owner = vec![usize::MAX; n];
    let mut heap = BinaryHeap::new();
    for (k, &(node, _)) in seeds.iter().enumerate() {
        if dist[node] > 0.0 {
            dist[node] = 0.0;
            owner[node] = seed_space[k];
            heap.push((Reverse(0u64), node));
        }
    }
    while let Some((Reverse(d), a)) = heap.pop() {
        let d = f64::from_bits(d);
        if d > dist[a] {
            continue;
        }
        for e in graph.edges(petgraph::graph::NodeIndex::new(a)) {
            let b = if e.source().index() == a {
                e.target().index()
            } else {
                e.source().index()
            };
            if node_room[b] != node_room[a] || node_region[b].is_some() {
                continue;
            }
            let nd = d + e.weight().length;
            if nd < dist[b] {
                dist[b] = nd;
                owner[b] = owner[a];
                heap.push((Reverse(nd.to_bits()), b));
            }
        }
    }
    for i in 0..n {
        if owner[i] != usize::MAX {
            node_space[i] = owner[i];
        }
    }
    // Drop spaces that lost all their nodes (a default space taken over by marks).
    let used: std::collections::BTreeSet<usize> = node_space.iter().copied().collect();
    let keep: Vec<usize> = (0..spaces.len()).filter(|s| used.contains(s)).collect();
    let mut renumber = vec![usize::MAX; spaces.len()];
    for (new, &old) in keep.iter().enumerate() {
        renumber[old] = new;
    }
    let kept: Vec<Space> = keep.iter().map(|&s| spaces[s].clone()).collect();
    *spaces = kept;
    for s in node_space.iter_mut() {
        *s = renumber[*s];
    }
    renumber
}
