//! Shortest-path distances over the L0 graph inside a region of the world — the
//! orderings' measure of "nearer" — and the trees kept with the world model for the
//! whole graph.

use crate::lists::Lists;
use crate::model::WorldModel;
use rustc_hash::FxHashMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

/// The seeds of a shortest-path tree, as a key: nodes and their starting costs' bits,
/// sorted.
pub(crate) type Seeds = Vec<(u32, u64)>;

pub(crate) fn seeds_key(seeds: &[(u32, f64)]) -> Seeds {
    let mut key: Seeds = seeds.iter().map(|&(n, c)| (n, c.to_bits())).collect();
    key.sort_unstable();
    key.dedup();
    key
}

/// Shortest-path trees by their seeds, oldest first.
#[derive(Clone, Default)]
pub(crate) struct Trees(Vec<(Seeds, Arc<Vec<f64>>)>);

impl Trees {
    pub(crate) fn find(&self, key: &Seeds) -> Option<Arc<Vec<f64>>> {
        self.0
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, t)| t.clone())
    }

    /// Keeps `tree`, forgetting the oldest first when `limit` are kept.
    pub(crate) fn keep(&mut self, key: Seeds, tree: Arc<Vec<f64>>, limit: usize) {
        if self.0.len() >= limit {
            self.0.remove(0);
        }
        self.0.push((key, tree));
    }
}

/// Shortest-path trees over the whole L0 graph, by their seeds, kept with the world model:
/// the highest level's orderings and the legs' potentials ask for the same ones (from the
/// robot's start, from the object), each a Dijkstra over every node. The last
/// [`WholeTrees::KEPT`] are kept.
#[derive(Default)]
pub struct WholeTrees(std::sync::Mutex<Trees>);

impl WholeTrees {
    /// How many trees are kept.
    pub const KEPT: usize = 8;

    /// The tree of `seeds`, computed (outside the lock) if it is not kept.
    pub(crate) fn get_or(
        &self,
        seeds: &[(u32, f64)],
        compute: impl FnOnce() -> Vec<f64>,
    ) -> Arc<Vec<f64>> {
        let key = seeds_key(seeds);
        let lock = || self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(tree) = lock().find(&key) {
            return tree;
        }
        let tree = Arc::new(compute());
        lock().keep(key, tree.clone(), Self::KEPT);
        tree
    }
}

impl Clone for WholeTrees {
    fn clone(&self) -> WholeTrees {
        let kept = self.0.lock().unwrap_or_else(|e| e.into_inner()).clone();
        WholeTrees(std::sync::Mutex::new(kept))
    }
}

impl std::fmt::Debug for WholeTrees {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map_or(0, |k| k.0.len());
        write!(f, "WholeTrees({n} kept)")
    }
}

/// The L0 nodes of a region, with shortest-path distances computed inside it.
pub(crate) struct Region {
    local: LocalIndex,
    nodes: Vec<u32>,
    /// For a part of the world, its edges by position: those of the node at position
    /// `i` are `edges[starts[i]..starts[i + 1]]` (the whole world's are `whole`).
    starts: Vec<u32>,
    edges: Vec<(u32, f64)>,
    /// The whole world's edges, by node.
    whole: Arc<Lists<(u32, f64)>>,
}

/// Node → position in the region: the node itself when the region is the whole world
/// (of that many nodes), a table when it is most of it, a map when it is a small part.
enum LocalIndex {
    Whole(u32),
    Dense(Vec<u32>),
    Sparse(FxHashMap<u32, u32>),
}

impl LocalIndex {
    #[inline]
    fn get(&self, n: u32) -> Option<u32> {
        match self {
            LocalIndex::Whole(count) => (n < *count).then_some(n),
            LocalIndex::Dense(v) => v.get(n as usize).copied().filter(|&i| i != u32::MAX),
            LocalIndex::Sparse(m) => m.get(&n).copied(),
        }
    }
}

impl Region {
    /// The region of `elements` (ascending, distinct) of `level`: their L0 nodes.
    pub(crate) fn new(model: &WorldModel, level: usize, elements: &[u32]) -> Region {
        // All of them are the whole world.
        if elements.len() == model.levels[level].len() {
            let count = model.node_count() as u32;
            return Region {
                local: LocalIndex::Whole(count),
                nodes: (0..count).collect(),
                starts: Vec::new(),
                edges: Vec::new(),
                whole: model.edges.clone(),
            };
        }
        let mut nodes = Vec::new();
        for &e in elements {
            nodes.extend_from_slice(&model.levels[level].members[e as usize]);
        }
        nodes.sort_unstable();
        nodes.dedup();
        let local = if nodes.len() * 8 >= model.node_count() {
            let mut v = vec![u32::MAX; model.node_count()];
            for (i, &n) in nodes.iter().enumerate() {
                v[n as usize] = i as u32;
            }
            LocalIndex::Dense(v)
        } else {
            LocalIndex::Sparse(
                nodes
                    .iter()
                    .enumerate()
                    .map(|(i, &n)| (n, i as u32))
                    .collect(),
            )
        };
        let mut starts = Vec::with_capacity(nodes.len() + 1);
        let degrees: usize = nodes.iter().map(|&n| model.edges[n as usize].len()).sum();
        let mut edges = Vec::with_capacity(degrees);
        starts.push(0);
        for &n in &nodes {
            edges.extend(
                model.edges[n as usize]
                    .iter()
                    .filter_map(|&(m, w)| Some((local.get(m)?, w))),
            );
            starts.push(edges.len() as u32);
        }
        Region {
            local,
            nodes,
            starts,
            edges,
            whole: model.edges.clone(),
        }
    }

    pub(crate) fn contains(&self, n: u32) -> bool {
        self.local.get(n).is_some()
    }

    /// The region's nodes, ascending.
    pub(crate) fn nodes(&self) -> &[u32] {
        &self.nodes
    }

    /// Node `n`'s position in [`Region::nodes`].
    pub(crate) fn position(&self, n: u32) -> Option<u32> {
        self.local.get(n)
    }

    /// `d`'s value at node `n` (`d` is indexed by position; infinite outside).
    pub(crate) fn get(&self, d: &[f64], n: u32) -> f64 {
        self.local.get(n).map_or(f64::INFINITY, |i| d[i as usize])
    }

    /// `min over seeds (n, c) of c + distance(n, ·)`, moving only inside the region.
    pub(crate) fn dijkstra_seeded(&self, seeds: &[(u32, f64)]) -> Vec<f64> {
        // A key is one word: a distance's bits (for the non-negative numbers here they
        // order as the numbers do) with the position in the low bits. The key orders by
        // distance only up to those bits, so a node may be settled before one a hair
        // nearer, and then settled again when its distance falls: the distances are
        // exact all the same (they are read from `d`, and every decrease is pushed).
        let n = self.nodes.len();
        let low = n.next_power_of_two().trailing_zeros();
        let position = (1u64 << low) - 1;
        let key = |dist: f64, i: u32| (dist.to_bits() & !position) | u64::from(i);
        let mut d = vec![f64::INFINITY; n];
        let mut heap = BinaryHeap::new();
        for &(s, c) in seeds {
            debug_assert!(c >= 0.0, "a seed's cost is a distance");
            if let Some(i) = self.local.get(s)
                && c < d[i as usize]
            {
                d[i as usize] = c;
                heap.push(Reverse(key(c, i)));
            }
        }
        let whole = matches!(self.local, LocalIndex::Whole(_));
        while let Some(Reverse(k)) = heap.pop() {
            let i = (k & position) as u32;
            let dist = d[i as usize];
            if key(dist, i) < k {
                // Pushed before its distance fell.
                continue;
            }
            // Positions are nodes in the whole world, whose edges are `whole`'s.
            let edges = if whole {
                &self.whole[i as usize][..]
            } else {
                &self.edges[self.starts[i as usize] as usize..self.starts[i as usize + 1] as usize]
            };
            for &(j, w) in edges {
                let nd = dist + w;
                if nd < d[j as usize] {
                    d[j as usize] = nd;
                    heap.push(Reverse(key(nd, j)));
                }
            }
        }
        d
    }
}

/// Distances from `sources` over the whole L0 graph (computed once per model for the same
/// sources: [`WholeTrees`]).
pub fn distances_from(model: &WorldModel, sources: &[u32]) -> Arc<Vec<f64>> {
    let seeds: Vec<(u32, f64)> = sources.iter().map(|&s| (s, 0.0)).collect();
    model.whole_trees.get_or(&seeds, || {
        let all: Vec<u32> = (0..model.node_count() as u32).collect();
        Region::new(model, 0, &all).dijkstra_seeded(&seeds)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use world_model::synthetic::{BuildingParams, building};
    use world_model::world::check_world;

    /// Distances from `source` by a plain Bellman–Ford relaxation over the model's edges.
    fn reference(model: &WorldModel, source: u32) -> Vec<f64> {
        let mut d = vec![f64::INFINITY; model.node_count()];
        d[source as usize] = 0.0;
        loop {
            let mut changed = false;
            for a in 0..model.node_count() {
                for &(b, w) in &model.edges[a] {
                    if d[a] + w < d[b as usize] {
                        d[b as usize] = d[a] + w;
                        changed = true;
                    }
                }
            }
            if !changed {
                return d;
            }
        }
    }

    #[test]
    fn whole_world_trees_are_kept_and_right() {
        let world = building(&BuildingParams::default());
        let model = WorldModel::new(check_world(world, "generated").unwrap());
        let first = distances_from(&model, &[0]);
        assert_eq!(*first, reference(&model, 0));
        // Asked again: the same tree, not a new one.
        assert!(Arc::ptr_eq(&first, &distances_from(&model, &[0])));
        // Only the last few are kept; a forgotten one is computed again, the same.
        for s in 1..=WholeTrees::KEPT as u32 {
            distances_from(&model, &[s]);
        }
        let again = distances_from(&model, &[0]);
        assert!(!Arc::ptr_eq(&first, &again));
        assert_eq!(first, again);
    }
}
