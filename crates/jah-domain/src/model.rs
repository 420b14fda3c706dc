//! The world model seen level by level: the L0 nodes with their geometry, and the
//! elements of each higher level (spaces, rooms) with their members, parents and
//! neighbours, all derived from a checked world file.
//!
//! World abstraction is sound only when each element is connected inside: a robot in a
//! space must be able to reach every node of it without leaving it. A space whose nodes
//! fall into several connected pieces (or a room whose spaces do) is therefore split
//! into one element per piece, named `name`, `name#2`, `name#3`, … in the order of their
//! lowest node; [`WorldModel::splits`] says which were.

use crate::fact_order::FactOrder;
use crate::lists::Lists;
use ec_logic::{Sym, Term};
use rustc_hash::FxHashMap;
use serde::Deserialize;
use std::sync::Arc;
use world_model::world::CheckedWorld;

/// A level of the world model.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WorldLevel {
    /// L0: GVD navigation nodes.
    Nodes = 0,
    /// L1: spaces.
    Spaces = 1,
    /// L2: rooms.
    Rooms = 2,
    /// L3: floors (a world without floors has one, `building`).
    Floors = 3,
}

impl WorldLevel {
    /// The level's number: 0 for nodes.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The level numbered `i`.
    pub fn from_index(i: usize) -> Option<WorldLevel> {
        match i {
            0 => Some(WorldLevel::Nodes),
            1 => Some(WorldLevel::Spaces),
            2 => Some(WorldLevel::Rooms),
            3 => Some(WorldLevel::Floors),
            _ => None,
        }
    }

    /// The element kind as it appears in predicate names: `Node`, `Space`, `Room`,
    /// `Floor`.
    pub fn noun(self) -> &'static str {
        match self {
            WorldLevel::Nodes => "Node",
            WorldLevel::Spaces => "Space",
            WorldLevel::Rooms => "Room",
            WorldLevel::Floors => "Floor",
        }
    }
}

/// The elements of one level.
#[derive(Clone, Debug, Default)]
pub struct Elements {
    /// Element names (interned: those of `terms`).
    pub names: Vec<&'static str>,
    /// Element names as constants.
    pub terms: Vec<Term>,
    /// The element each L0 node belongs to.
    pub of_node: Vec<u32>,
    /// Each element's parent at the next level up (empty at the highest level).
    pub parent: Vec<u32>,
    /// Each element's L0 nodes, ascending.
    pub members: Lists<u32>,
    /// Each element's neighbours: elements of the same level joined to it by an L0 edge,
    /// ascending.
    pub neighbours: Lists<u32>,
    /// Each element's children at the level below, ascending (none at L0).
    pub children: Lists<u32>,
    /// Element index by name (its symbol).
    index: FxHashMap<Sym, u32>,
}

impl Elements {
    /// The element called `name`.
    pub fn find(&self, name: &str) -> Option<u32> {
        Sym::lookup(name).and_then(|s| self.find_sym(s))
    }

    /// The element whose name is the symbol `name`.
    pub fn find_sym(&self, name: Sym) -> Option<u32> {
        self.index.get(&name).copied()
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

/// A world model: nodes, spaces and rooms with everything the planners derive from them.
#[derive(Clone, Debug)]
pub struct WorldModel {
    /// The world file it was made from.
    pub world: CheckedWorld,
    /// Elements of L0 (nodes), L1 (spaces), L2 (rooms), L3 (floors); shared with the
    /// sources of facts produced on demand.
    pub levels: Arc<[Elements; 4]>,
    /// Node positions, metres.
    pub xy: Vec<(f64, f64)>,
    /// Each node's neighbours with the edge length in metres, ascending by node, without
    /// duplicates or self-loops.
    pub edges: Arc<Lists<(u32, f64)>>,
    /// The node the robot plans from: the world's start, or where [`WorldModel::with_start`]
    /// puts it.
    pub start: u32,
    /// The heading the robot plans from, degrees: the reference of the `Heading` fluent's
    /// whole degrees.
    pub heading: f64,
    /// The robot's home: the world file's start node, where a task reports back.
    pub home: u32,
    /// Each object's node, by name.
    pub objects: FxHashMap<String, u32>,
    /// Objects in file order, with their node.
    pub object_list: Vec<(String, u32)>,
    /// Spaces or rooms of the file that were split into connected pieces.
    pub splits: Vec<String>,
    /// Shortest-path trees over the whole graph, computed once for the same seeds.
    pub whole_trees: crate::distances::WholeTrees,
    /// How the world's facts order a planner's choices ([`FactOrder::Route`] unless
    /// [`WorldModel::with_order`] says otherwise).
    pub order: FactOrder,
}

impl WorldModel {
    /// The model of a checked world.
    pub fn new(world: CheckedWorld) -> WorldModel {
        let w = world.elements();
        let xy: Vec<(f64, f64)> = w.nodes.iter().map(|v| (v.x, v.y)).collect();
        let edges = weighted_edges(&world.adjacency, &xy);
        let mut splits = Vec::new();
        Sym::reserve(w.nodes.len() + w.spaces.len() + w.rooms.len() + w.floors.len() + 1);
        let mut levels = levels(&world, &edges, &mut splits);
        for l in &mut levels {
            l.index = l
                .terms
                .iter()
                .enumerate()
                .map(|(i, t)| (t.as_sym().expect("element names are constants"), i as u32))
                .collect();
        }
        let object_list: Vec<(String, u32)> = w
            .objects
            .iter()
            .zip(&world.object_node)
            .map(|(o, &n)| (o.name.clone(), n))
            .collect();
        let start = world.robot_node;
        let heading = w.robot.heading;
        WorldModel {
            objects: object_list.iter().cloned().collect(),
            object_list,
            levels: Arc::new(levels),
            xy,
            edges: Arc::new(edges),
            start,
            heading,
            home: start,
            splits,
            world,
            whole_trees: Default::default(),
            order: FactOrder::Route,
        }
    }

    /// The same world with its facts offering a planner's choices in `order`.
    pub fn with_order(mut self, order: FactOrder) -> WorldModel {
        self.order = order;
        self
    }

    /// The rank of `b` among `a`'s neighbours in the world file: the position of their
    /// edge among `a`'s edges, as the file lists them.
    pub fn listed_rank(&self, a: u32, b: u32) -> u64 {
        let listed = &self.world.adjacency[a as usize];
        listed
            .iter()
            .position(|&n| n == b as usize)
            .unwrap_or(listed.len()) as u64
    }

    /// The same world with the robot planning from `node` facing `heading` (degrees, REP
    /// 103): its home stays the world file's start.
    pub fn with_start(mut self, node: u32, heading: f64) -> WorldModel {
        self.start = node;
        self.heading = heading;
        self
    }

    /// The element of level `level` that L0 node `node` belongs to.
    pub fn element_of(&self, level: usize, node: u32) -> u32 {
        self.levels[level].of_node[node as usize]
    }

    /// Number of L0 nodes.
    pub fn node_count(&self) -> usize {
        self.xy.len()
    }

    /// Bearing of node `b` seen from node `a`, degrees counter-clockwise from +x.
    pub fn bearing(&self, a: u32, b: u32) -> f64 {
        bearing_between(self.xy[a as usize], self.xy[b as usize])
    }

    /// The heading the robot has after turning at `a` to face `b`, in whole degrees
    /// counter-clockwise from its start heading, in `0..360`: turns are whole degrees, so
    /// the robot's heading is always its start heading plus a whole number, and the turn
    /// toward `b` ends at the one of those nearest to the bearing (`Bearing(a, b, K)`).
    pub fn heading_toward(&self, a: u32, b: u32) -> i64 {
        quantised_heading(self.xy[a as usize], self.xy[b as usize], self.heading)
    }
}

/// [`WorldModel::heading_toward`] from the positions: facing `to` from `from`, in whole
/// degrees counter-clockwise from the start heading `start`, in `0..360`.
pub fn quantised_heading(from: (f64, f64), to: (f64, f64), start: f64) -> i64 {
    ((bearing_between(from, to) - start).round() as i64).rem_euclid(360)
}

/// Bearing of position `to` seen from `from`, degrees counter-clockwise from +x.
fn bearing_between(from: (f64, f64), to: (f64, f64)) -> f64 {
    (to.1 - from.1).atan2(to.0 - from.0).to_degrees()
}

/// `(left_or_right, degrees)` of the turn from heading `from` to heading `to`, both in
/// whole degrees: the shorter way, left (counter-clockwise) on a tie at 180.
pub fn turn_between(from: i64, to: i64) -> (&'static str, i64) {
    let d = (to - from).rem_euclid(360);
    if d <= 180 {
        ("left", d)
    } else {
        ("right", 360 - d)
    }
}

/// Splits the groups of `items` (given by `group_of`) into connected pieces under
/// `adjacent`; returns the pieces as elements (with `of_node` mapping items to pieces and
/// `members` unset for non-node items) and the group of each piece.
fn pieces(
    count: usize,
    group_of: &[usize],
    group_names: &[String],
    adjacent: &Lists<u32>,
    splits: &mut Vec<String>,
) -> (Elements, Vec<usize>) {
    let mut piece = vec![u32::MAX; count];
    let mut names = Vec::new();
    let mut origin = Vec::new();
    let mut seen_in_group = vec![0usize; group_names.len()];
    for s in 0..count {
        if piece[s] != u32::MAX {
            continue;
        }
        let g = group_of[s];
        let id = names.len() as u32;
        seen_in_group[g] += 1;
        let name = if seen_in_group[g] == 1 {
            group_names[g].clone()
        } else {
            if seen_in_group[g] == 2 {
                splits.push(group_names[g].clone());
            }
            format!("{}#{}", group_names[g], seen_in_group[g])
        };
        names.push(name);
        origin.push(g);
        piece[s] = id;
        let mut stack = vec![s];
        while let Some(i) = stack.pop() {
            for &j in &adjacent[i] {
                let j = j as usize;
                if group_of[j] == g && piece[j] == u32::MAX {
                    piece[j] = id;
                    stack.push(j);
                }
            }
        }
    }
    let members = Lists::grouped(&piece, names.len());
    let syms: Vec<Sym> = names.iter().map(|s: &String| Sym::new(s)).collect();
    (
        Elements {
            terms: syms.iter().map(|&s| Term::Sym(s)).collect(),
            names: syms.iter().map(|s| s.as_str()).collect(),
            of_node: piece,
            members,
            ..Elements::default()
        },
        origin,
    )
}

/// The elements of a level above spaces: the names and terms of its pieces (`over`), the
/// element of each node, and from them the members; the neighbours from those of the
/// level below (`below`, each of whose elements is in `of_below`): two elements are
/// joined by an L0 edge exactly when two of their children are.
fn level_over(over: Elements, of_node: Vec<u32>, of_below: &[u32], below: &Lists<u32>) -> Elements {
    let count = over.names.len();
    Elements {
        members: Lists::grouped(&of_node, count),
        neighbours: neighbours_of(of_below, count, below),
        names: over.names,
        terms: over.terms,
        of_node,
        ..Elements::default()
    }
}

/// Neighbouring elements: those joined by an edge of the level below.
fn neighbours_of(of: &[u32], count: usize, below: &Lists<u32>) -> Lists<u32> {
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    for (i, list) in below.iter().enumerate() {
        let a = of[i];
        for &j in list {
            let b = of[j as usize];
            if a != b {
                pairs.push((a, b));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    Lists::from_pairs(count, &pairs)
}

/// Each node's neighbours with the edges' lengths, in node order (no loops, each
/// neighbour once).
fn weighted_edges(adjacency: &[Vec<usize>], xy: &[(f64, f64)]) -> Lists<(u32, f64)> {
    let mut edges = Lists::with_capacity(adjacency.len(), adjacency.iter().map(Vec::len).sum());
    let mut list: Vec<u32> = Vec::new();
    for (i, adj) in adjacency.iter().enumerate() {
        list.clear();
        list.extend(adj.iter().map(|&j| j as u32).filter(|&j| j as usize != i));
        list.sort_unstable();
        list.dedup();
        edges.push(list.iter().map(|&j| {
            let (a, b) = (xy[i], xy[j as usize]);
            (j, ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt())
        }));
    }
    edges
}

/// The four levels: L0 every node its own element; L1 the spaces, L2 the rooms and L3
/// the floors, each split into connected pieces (recorded in `splits`).
fn levels(
    world: &CheckedWorld,
    edges: &Lists<(u32, f64)>,
    splits: &mut Vec<String>,
) -> [Elements; 4] {
    let w = world.elements();
    let n = w.nodes.len();
    let node_syms = Sym::new_all(w.nodes.iter().map(|v| v.name.as_str()));
    let mut nodes = Elements {
        names: node_syms.iter().map(|s| s.as_str()).collect(),
        terms: node_syms.into_iter().map(Term::Sym).collect(),
        of_node: (0..n as u32).collect(),
        parent: Vec::new(),
        members: Lists::singletons(n),
        neighbours: {
            let mut nb = Lists::with_capacity(n, edges.iter().map(<[_]>::len).sum());
            for l in edges.iter() {
                nb.push(l.iter().map(|e| e.0));
            }
            nb
        },
        ..Elements::default()
    };

    // L1: the spaces, split into connected pieces.
    let space_of: Vec<usize> = world.node_space.iter().map(|&s| s as usize).collect();
    let space_names: Vec<String> = w.spaces.iter().map(|s| s.name.clone()).collect();
    let (mut spaces, space_origin) = pieces(n, &space_of, &space_names, &nodes.neighbours, splits);

    // L2: rooms, over space pieces, split likewise.
    let room_of_piece: Vec<usize> = space_origin
        .iter()
        .map(|&s| world.space_room[s] as usize)
        .collect();
    let piece_neighbours = neighbours_of(&spaces.of_node, spaces.len(), &nodes.neighbours);
    let (rooms_over_pieces, room_origin) = pieces(
        spaces.len(),
        &room_of_piece,
        &w.rooms,
        &piece_neighbours,
        splits,
    );
    spaces.neighbours = piece_neighbours;
    spaces.parent = rooms_over_pieces.of_node.clone();
    nodes.parent = spaces.of_node.clone();
    let room_of_node: Vec<u32> = spaces
        .of_node
        .iter()
        .map(|&p| spaces.parent[p as usize])
        .collect();
    let mut rooms = level_over(
        rooms_over_pieces,
        room_of_node.clone(),
        &spaces.parent,
        &spaces.neighbours,
    );

    // L3: floors, over room pieces, split likewise.
    let (floor_names, floor_of_room) = floors_of_rooms(world);
    let mut unreported = Vec::new();
    let floor_of_piece: Vec<usize> = room_origin.iter().map(|&r| floor_of_room[r]).collect();
    let (floors_over_pieces, _) = pieces(
        rooms.names.len(),
        &floor_of_piece,
        &floor_names,
        &rooms.neighbours,
        // A building that is not connected is not worth a word when it has no
        // floors: the default floor's pieces go unreported.
        if w.floors.is_empty() {
            &mut unreported
        } else {
            splits
        },
    );
    rooms.parent = floors_over_pieces.of_node.clone();
    let floor_of_node: Vec<u32> = room_of_node
        .iter()
        .map(|&r| rooms.parent[r as usize])
        .collect();
    let mut floors = level_over(
        floors_over_pieces,
        floor_of_node,
        &rooms.parent,
        &rooms.neighbours,
    );

    spaces.children = Lists::grouped(&nodes.parent, spaces.names.len());
    rooms.children = Lists::grouped(&spaces.parent, rooms.names.len());
    floors.children = Lists::grouped(&rooms.parent, floors.names.len());
    [nodes, spaces, rooms, floors]
}

/// The floors' names and each room's floor; one floor, `building`, when the file names
/// none.
fn floors_of_rooms(world: &CheckedWorld) -> (Vec<String>, Vec<usize>) {
    let w = world.elements();
    if w.floors.is_empty() {
        return (vec!["building".to_owned()], vec![0; w.rooms.len()]);
    }
    let mut of = vec![0; w.rooms.len()];
    for (f, rooms) in world.floor_rooms.iter().enumerate() {
        for &r in rooms {
            of[r as usize] = f;
        }
    }
    (w.floors.iter().map(|f| f.name.clone()).collect(), of)
}

#[cfg(test)]
mod tests {
    use super::*;
    use world_model::synthetic::{BuildingParams, building};
    use world_model::world::check_world;

    #[test]
    fn neighbours_above_spaces_are_those_the_node_edges_give() {
        for (floors, isolated) in [(1, 0), (3, 2)] {
            let params = BuildingParams {
                rooms: (4, 3),
                room_nodes: (3, 3),
                spaces_per_room: 2,
                diagonals: 0.3,
                extra_doors: 0.5,
                isolated_rooms: isolated,
                floors,
                ..BuildingParams::default()
            };
            let model = WorldModel::new(check_world(building(&params), "generated").unwrap());
            let nodes = &model.levels[0].neighbours;
            for level in 1..4 {
                let lv = &model.levels[level];
                let want = neighbours_of(&lv.of_node, lv.len(), nodes);
                assert!(want.iter().any(|l| !l.is_empty()) || lv.len() == 1);
                assert_eq!(lv.neighbours, want, "level {level}, {floors} floors");
            }
        }
    }
}
