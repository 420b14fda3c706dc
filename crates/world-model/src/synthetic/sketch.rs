//! A building as it is drawn: rooms, spaces, nodes and edges added one by one, inner
//! edges dropped as obstacles without cutting a space apart, then objects placed and the
//! robot set down. What every family of generated buildings shares.

use super::SplitMix64;
use crate::world::{Floor, Node, Object, Robot, Space, World};

/// The world's lists as they are drawn; edges by node index.
pub(crate) struct Sketch {
    pub(crate) rng: SplitMix64,
    rooms: Vec<String>,
    spaces: Vec<Space>,
    nodes: Vec<Node>,
    /// Edges, and whether each is an inner edge of a space that may be dropped.
    edges: Vec<(usize, usize, bool)>,
    floors: Vec<Floor>,
}

impl Sketch {
    pub(crate) fn new(seed: u64) -> Sketch {
        Sketch {
            rng: SplitMix64(seed ^ 0xFA41_11E5_0B5E),
            rooms: Vec::new(),
            spaces: Vec::new(),
            nodes: Vec::new(),
            edges: Vec::new(),
            floors: Vec::new(),
        }
    }

    /// A new room, `r1`, `r2`, …; its index.
    pub(crate) fn room(&mut self) -> usize {
        self.rooms.push(format!("r{}", self.rooms.len() + 1));
        self.rooms.len() - 1
    }

    /// A new space of room `room`, named for the room and its number in it; its index.
    pub(crate) fn space(&mut self, room: usize) -> usize {
        let room = self.rooms[room].clone();
        let k = 1 + self.spaces.iter().filter(|s| s.room == room).count();
        self.spaces.push(Space {
            name: format!("{room}s{k}"),
            room,
        });
        self.spaces.len() - 1
    }

    /// A new node of space `space` at `(x, y)` (rounded to the millimetre); its index.
    pub(crate) fn node(&mut self, space: usize, x: f64, y: f64) -> usize {
        self.nodes.push(Node {
            name: format!("n{}", self.nodes.len() + 1),
            space: self.spaces[space].name.clone(),
            x: (x * 1000.0).round() / 1000.0,
            y: (y * 1000.0).round() / 1000.0,
            clearance: None,
        });
        self.nodes.len() - 1
    }

    /// Node `i`'s position.
    pub(crate) fn position(&self, i: usize) -> (f64, f64) {
        (self.nodes[i].x, self.nodes[i].y)
    }

    /// An edge; `inner` if it lies inside one space and may be dropped as an obstacle.
    pub(crate) fn edge(&mut self, a: usize, b: usize, inner: bool) {
        self.edges.push((a, b, inner));
    }

    /// Number of rooms so far.
    pub(crate) fn room_count(&self) -> usize {
        self.rooms.len()
    }

    /// Number of nodes so far.
    pub(crate) fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// A jittered lattice of `nx × ny` nodes of space `space`, `spacing` metres apart from
    /// `origin`, each offset by up to `jitter` metres, its neighbours joined by inner
    /// edges; the node indices row by row.
    pub(crate) fn lattice(
        &mut self,
        space: usize,
        origin: (f64, f64),
        size: (usize, usize),
        spacing: f64,
        jitter: f64,
    ) -> Vec<usize> {
        self.grid(origin, size, spacing, jitter, |_, _| space)
    }

    /// Room `room` as blocks: `bx × by` spaces of `w × h` lattice nodes each, `spacing`
    /// metres apart from `origin`, jittered by up to `jitter`; every lattice neighbour
    /// joined, inner edges within a block and entry edges between blocks. The node indices
    /// of the whole `bx·w × by·h` lattice, row by row.
    pub(crate) fn blocks(
        &mut self,
        room: usize,
        origin: (f64, f64),
        (bx, by): (usize, usize),
        (w, h): (usize, usize),
        spacing: f64,
        jitter: f64,
    ) -> Vec<usize> {
        let spaces: Vec<usize> = (0..bx * by).map(|_| self.space(room)).collect();
        let size = (bx * w, by * h);
        self.grid(origin, size, spacing, jitter, |i, j| {
            spaces[(j / h) * bx + i / w]
        })
    }

    /// A jittered lattice of `nx × ny` nodes, node `(i, j)` in space `space_of(i, j)`,
    /// every lattice neighbour joined (an inner edge when both are in one space); the node
    /// indices row by row.
    fn grid(
        &mut self,
        origin: (f64, f64),
        (nx, ny): (usize, usize),
        spacing: f64,
        jitter: f64,
        space_of: impl Fn(usize, usize) -> usize,
    ) -> Vec<usize> {
        let mut ids = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let x = origin.0 + i as f64 * spacing + (self.rng.unit() * 2.0 - 1.0) * jitter;
                let y = origin.1 + j as f64 * spacing + (self.rng.unit() * 2.0 - 1.0) * jitter;
                let id = self.node(space_of(i, j), x, y);
                if i > 0 {
                    let inner = space_of(i - 1, j) == space_of(i, j);
                    self.edge(ids[j * nx + i - 1], id, inner);
                }
                if j > 0 {
                    let inner = space_of(i, j - 1) == space_of(i, j);
                    self.edge(ids[(j - 1) * nx + i], id, inner);
                }
                ids.push(id);
            }
        }
        ids
    }

    /// The node among `candidates` nearest to node `a` in the plane.
    pub(crate) fn nearest(&self, a: usize, candidates: &[usize]) -> usize {
        let (x, y) = self.position(a);
        let d = |&b: &usize| {
            let (bx, by) = self.position(b);
            (bx - x).powi(2) + (by - y).powi(2)
        };
        *candidates
            .iter()
            .min_by(|p, q| d(p).total_cmp(&d(q)))
            .expect("candidates")
    }

    /// Records the rooms drawn since room `first` as floor `f<k>`.
    pub(crate) fn floor(&mut self, first: usize) {
        let name = format!("f{}", self.floors.len() + 1);
        self.floors.push(Floor {
            name,
            rooms: self.rooms[first..].to_vec(),
        });
    }

    /// Drops about `share` of the inner edges, never one that a space needs to stay
    /// connected in itself: a random spanning forest of the inner edges is kept, and the
    /// others are dropped with the probability that removes `share` of all of them.
    pub(crate) fn drop_inner_edges(&mut self, share: f64) {
        let mut order: Vec<usize> = (0..self.edges.len()).filter(|&e| self.edges[e].2).collect();
        self.rng.shuffle(&mut order);
        let mut parent: Vec<usize> = (0..self.nodes.len()).collect();
        let mut spare = Vec::new();
        for e in order.iter().copied() {
            let (a, b, _) = self.edges[e];
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra == rb {
                spare.push(e);
            } else {
                parent[ra] = rb;
            }
        }
        let p = if spare.is_empty() {
            0.0
        } else {
            (share * order.len() as f64 / spare.len() as f64).min(1.0)
        };
        let mut dropped = vec![false; self.edges.len()];
        for e in spare {
            dropped[e] = self.rng.unit() < p;
        }
        let mut k = 0;
        self.edges.retain(|_| {
            k += 1;
            !dropped[k - 1]
        });
    }

    /// The finished world: `objects` objects, the first (`cup`) among the tenth of the
    /// nodes farthest from the robot in edges, the others anywhere; the robot at a random
    /// node with a random heading.
    pub(crate) fn finish(mut self, objects: usize) -> World {
        let n = self.nodes.len();
        let start = self.rng.below(n);
        let hops = self.hops_from(start);
        let mut far: Vec<usize> = (0..n).filter(|&i| hops[i] != usize::MAX).collect();
        far.sort_by_key(|&i| std::cmp::Reverse(hops[i]));
        far.truncate((far.len() / 10).max(1));
        let mut placed = Vec::new();
        for o in 0..objects {
            let node = if o == 0 {
                far[self.rng.below(far.len())]
            } else {
                self.rng.below(n)
            };
            placed.push(Object {
                name: if o == 0 {
                    "cup".into()
                } else {
                    format!("obj{o}")
                },
                node: self.nodes[node].name.clone(),
            });
        }
        let heading = ((self.rng.unit() * 360.0 - 180.0) * 10.0).round() / 10.0;
        let edges = self
            .edges
            .iter()
            .map(|&(a, b, _)| (self.nodes[a].name.clone(), self.nodes[b].name.clone()))
            .collect();
        World {
            robot: Robot {
                node: self.nodes[start].name.clone(),
                heading,
            },
            rooms: self.rooms,
            spaces: self.spaces,
            nodes: self.nodes,
            edges,
            objects: placed,
            floors: if self.floors.len() > 1 {
                self.floors
            } else {
                Vec::new()
            },
            initially: Vec::new(),
            facts: Vec::new(),
        }
    }

    /// Edges from node `start` to every node (`usize::MAX` where none leads).
    fn hops_from(&self, start: usize) -> Vec<usize> {
        let mut next = vec![Vec::new(); self.nodes.len()];
        for &(a, b, _) in &self.edges {
            next[a].push(b);
            next[b].push(a);
        }
        let mut hops = vec![usize::MAX; self.nodes.len()];
        hops[start] = 0;
        let mut queue = std::collections::VecDeque::from([start]);
        while let Some(a) = queue.pop_front() {
            for &b in &next[a] {
                if hops[b] == usize::MAX {
                    hops[b] = hops[a] + 1;
                    queue.push_back(b);
                }
            }
        }
        hops
    }
}

/// The root of `a`'s set, halving the path on the way.
pub(crate) fn find(parent: &mut [usize], mut a: usize) -> usize {
    while parent[a] != a {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    a
}
