//! Generated buildings: rooms on a grid, each a jittered lattice of navigation nodes split
//! into spaces, joined by doors; optionally several floors of them, joined by stairs. For
//! tests, benchmarks and experiments at any size; the same parameters and seed give the
//! same world on every machine (the generator has its own fixed pseudo-random sequence,
//! SplitMix64, rather than a library's, whose streams may change between versions).
//!
//! [`building`] draws rooms of one lattice each; [`family_building`] draws a building of
//! any [`Family`] (patch rooms, corridors with small rooms, open halls, floors) sized by
//! its number of nodes.

use crate::world::{Floor, Node, Object, Robot, Space, World};
use sketch::find;

mod corridors;
mod family;
mod halls;
mod patches;
mod sketch;

pub use family::{Family, family_building};

/// Shape of a generated building.
#[derive(Clone, Debug)]
pub struct BuildingParams {
    /// Rooms along x and y.
    pub rooms: (usize, usize),
    /// Nodes of each room along x and y (at least 1 each).
    pub room_nodes: (usize, usize),
    /// Spaces per room, 1 to 4 (the room's lattice cut into blocks).
    pub spaces_per_room: usize,
    /// Distance between lattice nodes, metres.
    pub spacing: f64,
    /// Largest random offset of a node from its lattice point, as a fraction of
    /// `spacing` (0 to 0.3).
    pub jitter: f64,
    /// Probability of a diagonal edge in each lattice cell.
    pub diagonals: f64,
    /// Probability that a door joins two adjacent rooms beyond those that keep the
    /// building connected.
    pub extra_doors: f64,
    /// Rooms cut off from the rest (their doors removed): the building is then not
    /// connected.
    pub isolated_rooms: usize,
    /// Objects, placed at random nodes, named `cup`, `obj1`, `obj2`, ….
    pub objects: usize,
    /// Floors (at least 1), each its own grid of rooms over the same ground plan, floor
    /// `k + 1` above floor `k`, joined by one staircase: an edge from a node of a random
    /// room of floor `k` to the neighbouring lattice position of the same room above.
    /// With more than one, the world file names its floors `f1`, `f2`, ….
    pub floors: usize,
    /// The seed.
    pub seed: u64,
}

impl Default for BuildingParams {
    fn default() -> Self {
        BuildingParams {
            rooms: (3, 2),
            room_nodes: (4, 4),
            spaces_per_room: 2,
            spacing: 1.0,
            jitter: 0.2,
            diagonals: 0.2,
            extra_doors: 0.3,
            isolated_rooms: 0,
            objects: 3,
            floors: 1,
            seed: 1,
        }
    }
}

/// SplitMix64: the generator's own pseudo-random sequence, the same on every machine (and
/// for tests that want one of their own).
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next number.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Shuffles `items` (Fisher–Yates, from the last item down).
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i + 1);
            items.swap(i, j);
        }
    }

    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Generates a building.
pub fn building(p: &BuildingParams) -> World {
    let mut rng = SplitMix64(p.seed ^ 0x5EED_0FB0_11D1);
    let (nx, ny) = (p.room_nodes.0.max(1), p.room_nodes.1.max(1));
    let gap = 1.0; // metres between rooms (a wall and a door)
    let plan = Plan {
        p,
        rooms: (p.rooms.0.max(1), p.rooms.1.max(1)),
        nodes: (nx, ny),
        room_size: (nx as f64 * p.spacing + gap, ny as f64 * p.spacing + gap),
        jitter: p.jitter.clamp(0.0, 0.3) * p.spacing,
    };
    let mut parts = Parts::default();
    let mut floors = Vec::new();
    let per_floor = plan.rooms.0 * plan.rooms.1;
    for floor in 0..p.floors.max(1) {
        let base = floor * per_floor;
        for local in 0..per_floor {
            plan.room(&mut rng, base, local, &mut parts);
        }
        plan.doors(&mut rng, base, &mut parts.edges);
        if p.floors > 1 {
            floors.push(Floor {
                name: format!("f{}", floor + 1),
                rooms: parts.rooms[base..].to_vec(),
            });
        }
        if floor > 0 {
            plan.staircase(&mut rng, base, &mut parts.edges);
        }
    }
    let Parts {
        rooms,
        spaces,
        nodes,
        edges,
    } = parts;
    let n = nodes.len();
    let mut objects = Vec::new();
    for o in 0..p.objects {
        objects.push(Object {
            name: if o == 0 {
                "cup".into()
            } else {
                format!("obj{o}")
            },
            node: nodes[rng.below(n)].name.clone(),
        });
    }
    let robot = Robot {
        node: nodes[rng.below(n)].name.clone(),
        heading: ((rng.unit() * 360.0 - 180.0) * 10.0).round() / 10.0,
    };
    World {
        rooms,
        spaces,
        edges: edges
            .into_iter()
            .map(|(a, b)| (nodes[a].name.clone(), nodes[b].name.clone()))
            .collect(),
        nodes,
        objects,
        robot,
        floors,
        initially: Vec::new(),
        facts: Vec::new(),
    }
}

/// The ground plan of every floor: the grid of rooms and each room's lattice.
struct Plan<'a> {
    p: &'a BuildingParams,
    rooms: (usize, usize),
    nodes: (usize, usize),
    room_size: (f64, f64),
    jitter: f64,
}

/// The world's lists as they are made; edges by node index.
#[derive(Default)]
struct Parts {
    rooms: Vec<String>,
    spaces: Vec<Space>,
    nodes: Vec<Node>,
    edges: Vec<(usize, usize)>,
}

impl Plan<'_> {
    /// Index of lattice node `(i, j)` of room `room` (numbered over all floors).
    fn id(&self, room: usize, i: usize, j: usize) -> usize {
        let (nx, ny) = self.nodes;
        room * nx * ny + j * nx + i
    }

    /// The space (0..4) of lattice node `(i, j)`: the lattice cut into blocks, 2 spaces
    /// split along x, 3 or 4 in both directions.
    fn space_of(&self, i: usize, j: usize) -> usize {
        let (nx, ny) = self.nodes;
        let k = self.p.spaces_per_room.clamp(1, 4);
        let cut_x = if k >= 2 { nx / 2 } else { nx };
        let cut_y = if k >= 3 { ny / 2 } else { ny };
        let a = usize::from(i >= cut_x && k >= 2);
        let b = usize::from(j >= cut_y && k >= 3);
        match (k, a, b) {
            (3, 1, _) => 1,
            (3, 0, b) => 2 * b,
            _ => a + 2 * b,
        }
    }

    /// Room `local` of the floor whose first room is `base`: its spaces, its lattice of
    /// nodes and their edges, some cells with a diagonal.
    fn room(&self, rng: &mut SplitMix64, base: usize, local: usize, out: &mut Parts) {
        let (p, (nx, ny)) = (self.p, self.nodes);
        let r = base + local;
        let (cx, cy) = (local % self.rooms.0, local / self.rooms.0);
        let room = format!("r{}", r + 1);
        let mut used = [false; 4];
        for j in 0..ny {
            for i in 0..nx {
                used[self.space_of(i, j).min(3)] = true;
            }
        }
        for (s, &u) in used.iter().enumerate() {
            if u {
                out.spaces.push(Space {
                    name: format!("r{}s{}", r + 1, s + 1),
                    room: room.clone(),
                });
            }
        }
        for j in 0..ny {
            for i in 0..nx {
                let x = cx as f64 * self.room_size.0
                    + i as f64 * p.spacing
                    + (rng.unit() * 2.0 - 1.0) * self.jitter;
                let y = cy as f64 * self.room_size.1
                    + j as f64 * p.spacing
                    + (rng.unit() * 2.0 - 1.0) * self.jitter;
                out.nodes.push(Node {
                    name: format!("n{}", out.nodes.len() + 1),
                    space: format!("r{}s{}", r + 1, self.space_of(i, j) + 1),
                    x: (x * 1000.0).round() / 1000.0,
                    y: (y * 1000.0).round() / 1000.0,
                    clearance: None,
                });
                let id = |i, j| self.id(r, i, j);
                if i + 1 < nx {
                    out.edges.push((id(i, j), id(i + 1, j)));
                }
                if j + 1 < ny {
                    out.edges.push((id(i, j), id(i, j + 1)));
                }
                if i + 1 < nx && j + 1 < ny && rng.unit() < p.diagonals {
                    if rng.unit() < 0.5 {
                        out.edges.push((id(i, j), id(i + 1, j + 1)));
                    } else {
                        out.edges.push((id(i + 1, j), id(i, j + 1)));
                    }
                }
            }
        }
        out.rooms.push(room);
    }

    /// The doors of the floor whose first room is `base`: a random spanning tree of the
    /// room grid, then extra doors; none to an isolated room.
    fn doors(&self, rng: &mut SplitMix64, base: usize, edges: &mut Vec<(usize, usize)>) {
        let (p, (rx, ry), (nx, ny)) = (self.p, self.rooms, self.nodes);
        let mut walls = Vec::new();
        for r in 0..rx * ry {
            let (cx, cy) = (r % rx, r / rx);
            if cx + 1 < rx {
                walls.push((r, r + 1, true));
            }
            if cy + 1 < ry {
                walls.push((r, r + rx, false));
            }
        }
        rng.shuffle(&mut walls);
        let mut parent: Vec<usize> = (0..rx * ry).collect();
        let mut isolated = vec![false; rx * ry];
        for _ in 0..p.isolated_rooms.min(rx * ry) {
            isolated[rng.below(rx * ry)] = true;
        }
        for (a, b, horizontal) in walls {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            let tree = ra != rb;
            if !(tree || rng.unit() < p.extra_doors) || isolated[a] || isolated[b] {
                continue;
            }
            parent[ra] = rb;
            if horizontal {
                let j = rng.below(ny);
                edges.push((self.id(base + a, nx - 1, j), self.id(base + b, 0, j)));
            } else {
                let i = rng.below(nx);
                edges.push((self.id(base + a, i, ny - 1), self.id(base + b, i, 0)));
            }
        }
    }

    /// A staircase to the floor whose first room is `base` from the floor below.
    fn staircase(&self, rng: &mut SplitMix64, base: usize, edges: &mut Vec<(usize, usize)>) {
        let (nx, ny) = self.nodes;
        let per_floor = self.rooms.0 * self.rooms.1;
        let room = rng.below(per_floor);
        let (i, j) = (rng.below(nx), rng.below(ny));
        let (i2, j2) = if i + 1 < nx {
            (i + 1, j)
        } else if i > 0 {
            (i - 1, j)
        } else if j + 1 < ny {
            (i, j + 1)
        } else if j > 0 {
            (i, j - 1)
        } else {
            (i, j)
        };
        edges.push((
            self.id(base - per_floor + room, i, j),
            self.id(base + room, i2, j2),
        ));
    }
}
