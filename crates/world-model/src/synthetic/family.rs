//! Families of generated buildings, sized by the number of nodes: the lattice rooms of
//! [`building`](super::building) and buildings of other shapes, for benchmarks that should
//! not hold for one shape only.

use super::sketch::Sketch;
use super::{BuildingParams, building, corridors, halls, patches};
use crate::world::World;
use std::fmt;
use std::str::FromStr;

/// A family of generated buildings.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Family {
    /// [`building`](super::building)'s rooms of 10 × 10 lattice nodes in two spaces (its
    /// objects, the cup too, at random nodes).
    Lattice,
    /// Rooms of 4–5 side-by-side patches (spaces), each a jittered square lattice of 25–49
    /// nodes 1.2 m apart, 1–2 entry edges between patches, one door between neighbouring
    /// rooms, about 15 % of the inner edges dropped as obstacles.
    Patches,
    /// Long corridors two nodes wide with small rooms of 3 × 3 nodes on both sides, joined
    /// by a spine corridor.
    Corridors,
    /// Open halls of 24 × 24 nodes in sixteen spaces, 5 % of the inner edges dropped.
    Halls,
    /// Floors of patch rooms, each floor above the last, joined by one staircase each.
    Floors,
}

impl Family {
    /// Every family, in the order of this list.
    pub const ALL: [Family; 5] = [
        Family::Lattice,
        Family::Patches,
        Family::Corridors,
        Family::Halls,
        Family::Floors,
    ];

    /// Its name, as `gen-world --family` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Family::Lattice => "lattice",
            Family::Patches => "patches",
            Family::Corridors => "corridors",
            Family::Halls => "halls",
            Family::Floors => "floors",
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Family {
    type Err = String;
    fn from_str(s: &str) -> Result<Family, String> {
        Family::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
                format!("{s}: not a family of buildings ({})", names.join(", "))
            })
    }
}

/// Nodes of a patch room on average (4.5 patches of 25, 36 or 49 nodes).
const PATCH_ROOM_NODES: f64 = 4.5 * (25.0 + 36.0 + 49.0) / 3.0;

/// A building of `family` with about `nodes` nodes (at least one room's worth) and three
/// objects — but for [`Family::Lattice`], the cup among the tenth of the nodes farthest
/// from the robot; the same for the same seed.
pub fn family_building(family: Family, nodes: usize, seed: u64) -> World {
    let n = nodes.max(1) as f64;
    if family == Family::Lattice {
        let rooms = (n / 100.0).round().max(1.0) as usize;
        return building(&BuildingParams {
            rooms: (columns(rooms), rooms.div_ceil(columns(rooms))),
            room_nodes: (10, 10),
            seed,
            ..BuildingParams::default()
        });
    }
    let mut s = Sketch::new(seed);
    match family {
        Family::Lattice => unreachable!("drawn above"),
        Family::Patches => patches::draw(&mut s, rooms_of(n, PATCH_ROOM_NODES), 0.0),
        Family::Corridors => {
            // A corridor of L columns holds about 6.5 L nodes with its rooms; corridors
            // about twice as long as the building is deep in them.
            let length = (((n / 6.5).sqrt() * 2.0 / 8.0).round().max(1.0) as usize) * 8;
            let count = (n / (6.5 * length as f64)).round().max(1.0) as usize;
            corridors::draw(&mut s, count, length, 0.0);
        }
        Family::Halls => halls::draw(&mut s, rooms_of(n, halls::HALL_NODES as f64), 0.0),
        Family::Floors => {
            let floors = (n / 2000.0).round().clamp(2.0, 10.0) as usize;
            let rooms = rooms_of(n / floors as f64, PATCH_ROOM_NODES);
            let mut starts = Vec::new();
            for f in 0..floors {
                let (first_room, first_node) = (s.room_count(), s.node_count());
                patches::draw(&mut s, rooms, 0.0);
                s.floor(first_room);
                starts.push(first_node);
                if f > 0 {
                    let below: Vec<usize> = (starts[f - 1]..first_node).collect();
                    let above: Vec<usize> = (first_node..s.node_count()).collect();
                    let from = below[s.rng.below(below.len())];
                    let to = s.nearest(from, &above);
                    s.edge(from, to, false);
                }
            }
        }
    }
    s.drop_inner_edges(if family == Family::Halls { 0.05 } else { 0.15 });
    s.finish(3)
}

/// Rooms of `per_room` nodes that make about `n` nodes.
fn rooms_of(n: f64, per_room: f64) -> usize {
    (n / per_room).round().max(1.0) as usize
}

/// Columns of a grid of `rooms` rooms, as square as it goes (the last row may be short).
pub(crate) fn columns(rooms: usize) -> usize {
    (rooms as f64).sqrt().ceil().max(1.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::check_world;
    use std::collections::{HashMap, VecDeque};

    /// Edges from node `from` to every node along the edges `keep` accepts.
    fn hops(world: &World, from: usize, keep: impl Fn(usize, usize) -> bool) -> Vec<Option<usize>> {
        let index: HashMap<&str, usize> = world
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (n.name.as_str(), i))
            .collect();
        let mut next = vec![Vec::new(); world.nodes.len()];
        for (a, b) in &world.edges {
            let (a, b) = (index[a.as_str()], index[b.as_str()]);
            if keep(a, b) {
                next[a].push(b);
                next[b].push(a);
            }
        }
        let mut hops = vec![None; world.nodes.len()];
        hops[from] = Some(0);
        let mut queue = VecDeque::from([from]);
        while let Some(a) = queue.pop_front() {
            for &b in &next[a] {
                if hops[b].is_none() {
                    hops[b] = hops[a].map(|h| h + 1);
                    queue.push_back(b);
                }
            }
        }
        hops
    }

    #[test]
    fn every_family_draws_a_connected_building_of_about_the_size_asked() {
        for family in Family::ALL {
            for nodes in [1_600, 10_000] {
                let world = family_building(family, nodes, 3);
                let n = world.nodes.len();
                assert!(
                    (n as f64 / nodes as f64 - 1.0).abs() < 0.3,
                    "{family} at {nodes}: {n} nodes"
                );
                assert!(
                    hops(&world, 0, |_, _| true).iter().all(Option::is_some),
                    "{family}"
                );
                let checked = check_world(world.clone(), "generated").expect("a valid world");
                assert_eq!(checked.world().objects[0].name, "cup");
                assert_eq!(world, family_building(family, nodes, 3), "{family}: seeded");
                assert_ne!(
                    world,
                    family_building(family, nodes, 4),
                    "{family}: seeds differ"
                );
            }
        }
    }

    #[test]
    fn every_space_stays_connected_in_itself_when_inner_edges_are_dropped() {
        for family in Family::ALL {
            let world = family_building(family, 1_600, 5);
            let space: Vec<&str> = world.nodes.iter().map(|n| n.space.as_str()).collect();
            for s in &world.spaces {
                let first = space.iter().position(|&x| x == s.name).expect("a member");
                let inside = |a: usize| space[a] == s.name;
                let reached = hops(&world, first, |a, b| inside(a) && inside(b));
                let split = (0..space.len()).any(|i| inside(i) && reached[i].is_none());
                assert!(!split, "{family}: {} split", s.name);
            }
        }
    }

    #[test]
    fn the_cup_lies_among_the_nodes_farthest_from_the_robot() {
        for family in Family::ALL.into_iter().filter(|&f| f != Family::Lattice) {
            let world = family_building(family, 1_600, 7);
            let at = |name: &str| {
                world
                    .nodes
                    .iter()
                    .position(|n| n.name == name)
                    .expect("node")
            };
            let hops = hops(&world, at(&world.robot.node), |_, _| true);
            let cup = hops[at(&world.objects[0].node)];
            let farther = hops.iter().filter(|&&h| h > cup).count();
            assert!(
                farther <= world.nodes.len() / 10,
                "{family}: {farther} nodes farther"
            );
        }
    }
}
