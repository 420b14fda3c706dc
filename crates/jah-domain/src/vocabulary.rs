//! UpdateDomainTheory: the static facts of one level's theory, generated from that
//! level's world model for one (sub-)problem.
//!
//! The world vocabulary (predicate names and meanings, for a level whose elements are of
//! kind `K` — `Node`, `Space`, `Room` or `Floor` — and whose parents are of kind `P`):
//!
//! | predicate | meaning |
//! |---|---|
//! | `Next<K>(A, B)` | A and B are adjacent elements of the region |
//! | `Next<K>Toward(A, B, T)` | B is a neighbour of A from which T can be reached in the region; listed nearest-to-T first |
//! | `Entry<K>(P1, E, P2)` | E, of parent P2, is adjacent to an element of parent P1; listed by the distance of the route through it |
//! | `Next<P>(P1, P2)` | parents P1 and P2 are adjacent |
//! | `In<P>(E, P)` | E belongs to parent P |
//! | `ObjectAt(O, E)` | object O is in (or at) element E |
//! | `Home(E)` | the robot's start node is in (or is) E |
//! | `NodeIn(N, E)` | node N, named in the goal, is in E |
//! | `SpaceIn(S, E)` | space S, named in the goal, is (in) E |
//! | `Dist(A, B, D)` | L0: the edge A–B is D whole centimetres long |
//! | `Bearing(A, B, H)` | L0: facing B from A is heading H (whole degrees from the start heading) |
//! | `Rotation(A, H, B, LR, R)` | L0: at A with heading H, facing B takes a turn of R degrees LR |
//!
//! Only the predicates a theory declares are generated. The orderings are heuristic
//! knowledge from the world model (distances to a target); they decide which choice the
//! planner tries first, never what it accepts: every step is still proved.

use crate::model::{WorldLevel, WorldModel};
use crate::node_facts::{NodeFacts, Toward, Wanted};
use ec_logic::statics::FactSource;
use ec_logic::{NameKind, Sym, Term, Theory};
use rustc_hash::{FxHashMap, FxHashSet};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

/// `f(args…)` for an interned functor.
fn app<const N: usize>(f: Sym, args: [Term; N]) -> Term {
    Term::App(f, ec_logic::Args::from_exact(args.into_iter()))
}

/// The seeds of a shortest-path tree, as a key: nodes and their starting costs' bits,
/// sorted.
type Seeds = Vec<(u32, u64)>;

fn seeds_key(seeds: &[(u32, f64)]) -> Seeds {
    let mut key: Seeds = seeds.iter().map(|&(n, c)| (n, c.to_bits())).collect();
    key.sort_unstable();
    key.dedup();
    key
}

/// Shortest-path trees by their seeds, oldest first.
#[derive(Clone, Default)]
struct Trees(Vec<(Seeds, Arc<Vec<f64>>)>);

impl Trees {
    fn find(&self, key: &Seeds) -> Option<Arc<Vec<f64>>> {
        self.0
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, t)| t.clone())
    }

    /// Keeps `tree`, forgetting the oldest first when `limit` are kept.
    fn keep(&mut self, key: Seeds, tree: Arc<Vec<f64>>, limit: usize) {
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
    fn get_or(&self, seeds: &[(u32, f64)], compute: impl FnOnce() -> Vec<f64>) -> Arc<Vec<f64>> {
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

/// What a (sub-)problem's facts are generated for.
#[derive(Clone, Debug)]
pub struct Scope {
    /// The world level of the theory.
    pub level: WorldLevel,
    /// The elements of that level in the region, ascending.
    pub elements: Vec<u32>,
    /// The robot's L0 node.
    pub node: u32,
    /// The robot's heading (whole degrees from its start heading).
    pub heading: i64,
    /// Distance from every L0 node to where the current leg of the route ends, when
    /// known: it orders the `Entry…` facts.
    pub leg: Option<Arc<Vec<f64>>>,
    /// Elements for which `Next…Toward` facts are generated.
    pub targets: Vec<u32>,
    /// Nodes named in the goal (for `NodeIn`).
    pub goal_nodes: Vec<u32>,
    /// Spaces named in the goal (for `SpaceIn`), as L1 elements.
    pub goal_spaces: Vec<u32>,
    /// For some targets of `Next…Toward`, the node the robot comes from on its way there
    /// (the previous site of the task); for the others, the robot's node.
    pub sources: Vec<(u32, u32)>,
    /// The L0 nodes the task is about (the goal's objects and nodes, the robot's start):
    /// with no leg known, `Next…Toward` facts lead to these inside a target element.
    pub task_nodes: Vec<u32>,
    /// When to give up: generation stops (and returns `None`) once it has passed.
    pub deadline: Option<std::time::Instant>,
}

/// Counts of what was generated, for the statistics.
#[derive(Clone, Debug, Default)]
pub struct Generated {
    /// Static facts stored up front (those produced on demand are counted as they are
    /// produced: `StaticDb::produced_on_demand`).
    pub facts: usize,
}

/// Frees `value` on another thread: freeing the hundreds of thousands of terms of a
/// whole-world theory takes tens of milliseconds, which should not be the caller's.
pub fn free_later<T: Send + 'static>(value: T) {
    let _ = std::thread::Builder::new()
        .name("free-later".into())
        .spawn(move || drop(value));
}

/// Returns `base` with the static facts of `scope` added; `None` if the scope's deadline
/// passed first.
pub fn update_domain_theory(
    base: &Theory,
    model: &WorldModel,
    scope: &Scope,
) -> Option<(Theory, Generated)> {
    let mut theory = base.clone();
    let Facts { stored, on_demand } = split_facts(&theory, model, scope)?;
    let count = stored.len();
    if let Some(source) = on_demand {
        let source = Arc::new(source);
        for (name, arity) in source.predicates() {
            theory.statics.add_source(name, arity, source.clone());
        }
    }
    let mut rest = stored.into_iter();
    let mut i = 0usize;
    while let Some(f) = rest.next() {
        i += 1;
        if i.is_multiple_of(4096)
            && scope
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
        {
            free_later((rest, theory));
            return None;
        }
        // The vocabulary makes ground facts of declared statics only (`wants` above):
        // they go straight into the static store, without `Theory::add_fact`'s checks.
        debug_assert_eq!(theory.check_fact(&f), Ok(()));
        theory.statics.add_fact(f);
    }
    Some((theory, Generated { facts: count }))
}

/// The facts of `scope`, for the predicates `theory` declares, in the order they are to
/// be tried; `None` if the scope's deadline passed first. (A sub-problem's theory gets
/// the L0 ones about nodes — `NextNode`, `InSpace`, `Dist`, `Bearing`, `Rotation`,
/// `NextNodeToward` — on demand instead.)
pub fn facts(theory: &Theory, model: &WorldModel, scope: &Scope) -> Option<Vec<Term>> {
    let Facts {
        mut stored,
        on_demand,
    } = split_facts(theory, model, scope)?;
    if let Some(source) = on_demand {
        for (name, arity) in source.predicates() {
            source.all_facts(name, arity, &mut stored);
        }
    }
    Some(stored)
}

/// A scope's facts: those to store, and the L0 ones to produce on demand.
struct Facts {
    stored: Vec<Term>,
    on_demand: Option<NodeFacts>,
}

fn split_facts(theory: &Theory, model: &WorldModel, scope: &Scope) -> Option<Facts> {
    let mut ticks = 0u32;
    let mut late = || {
        ticks = ticks.wrapping_add(1);
        ticks.is_multiple_of(512)
            && scope
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
    };
    let k = scope.level.index();
    let noun = scope.level.noun();
    let sym = Sym::new;
    let parent_noun = WorldLevel::from_index(k + 1).map(WorldLevel::noun);
    let wants =
        |name: &str, arity: usize| theory.kind_of(Sym::new(name), arity) == Some(NameKind::Static);
    let lv = &model.levels[k];
    let term = |e: u32| lv.terms[e as usize].clone();
    let region = Arc::new(Region::new(model, k, &scope.elements));
    let mut wanted = Wanted::default();
    let mut towards = Vec::new();
    let in_scope: FxHashSet<u32> = scope.elements.iter().copied().collect();
    let mut out = Vec::new();

    // Next<K>(A, B).
    let next = format!("Next{noun}");
    let next_s = Sym::new(&next);
    if wants(&next, 2) && k == 0 {
        wanted.next = Some(next_s);
    } else if wants(&next, 2) {
        for &a in &scope.elements {
            for &b in &lv.neighbours[a as usize] {
                if in_scope.contains(&b) {
                    out.push(app(next_s, [term(a), term(b)]));
                }
            }
        }
    }

    // Shortest-path trees inside the region, each computed once per call: the same seeds
    // come back (at the highest level the robot's node is home, and the object's node is
    // both a target and where the way home starts).
    // A region of the whole world shares its trees with the model (and so with the legs'
    // potentials and later calls).
    let whole = region.nodes.len() == model.node_count();
    let mut trees = Trees::default();
    let mut shortest = |seeds: &[(u32, f64)]| -> Arc<Vec<f64>> {
        if whole {
            return model
                .whole_trees
                .get_or(seeds, || region.dijkstra_seeded(model, seeds));
        }
        let key = seeds_key(seeds);
        if let Some(tree) = trees.find(&key) {
            return tree;
        }
        let tree = Arc::new(region.dijkstra_seeded(model, seeds));
        trees.keep(key, tree.clone(), usize::MAX);
        tree
    };
    // Distances inside the region from the robot's node.
    let from_robot = shortest(&[(scope.node, 0.0)]);

    // Next<K>Toward(A, B, T).
    let toward = format!("Next{noun}Toward");
    let toward_s = Sym::new(&toward);
    let entry = format!("Entry{noun}");
    // The L0 edges between two elements of the region, `(A, B, x, y, length)` for x in A
    // and y in B, by (A, B) and then x (both ways: an edge is there as x–y and as y–x).
    // Routes from an element to a neighbour go through these.
    let mut cross: Vec<(u32, u32, u32, u32, f64)> = Vec::new();
    if (k >= 1 && wants(&toward, 3)) || (parent_noun.is_some() && wants(&entry, 3)) {
        for &a in &scope.elements {
            for &x in &lv.members[a as usize] {
                for &(y, w) in &model.edges[x as usize] {
                    let b = lv.of_node[y as usize];
                    if b != a && in_scope.contains(&b) {
                        cross.push((a, b, x, y, w));
                    }
                }
            }
        }
        cross.sort_by_key(|c| (c.0, c.1));
    }
    // The edges of `cross` from element `a`, found from `from` on (elements are visited
    // in ascending order).
    let from_element = |a: u32, from: &mut usize| -> std::ops::Range<usize> {
        while *from < cross.len() && cross[*from].0 < a {
            *from += 1;
        }
        let start = *from;
        while *from < cross.len() && cross[*from].0 == a {
            *from += 1;
        }
        start..*from
    };
    if wants(&toward, 3) {
        for &t in &scope.targets {
            if !in_scope.contains(&t) {
                continue;
            }
            // The cost of reaching the leg's end through T when the leg is known; else
            // the distance to the task's nodes in T, or to T.
            let members: Vec<u32> = lv.members[t as usize]
                .iter()
                .copied()
                .filter(|&n| region.contains(n))
                .collect();
            let seeds: Vec<(u32, f64)> = match &scope.leg {
                Some(leg) => members.iter().map(|&n| (n, leg[n as usize])).collect(),
                None => {
                    let task: Vec<(u32, f64)> = members
                        .iter()
                        .filter(|n| scope.task_nodes.contains(n))
                        .map(|&n| (n, 0.0))
                        .collect();
                    if task.is_empty() {
                        members.iter().map(|&n| (n, 0.0)).collect()
                    } else {
                        task
                    }
                }
            };
            let dt = shortest(&seeds);
            // Where the robot comes from on its way to T: the key of a move A→B is the
            // length of the best route from there through A and B to T, exact for the
            // elements of a shortest route.
            let source = scope
                .sources
                .iter()
                .find(|s| s.0 == t)
                .map_or(scope.node, |s| s.1);
            let ds = if source == scope.node {
                None
            } else {
                Some(shortest(&[(source, 0.0)]))
            };
            if k == 0 {
                wanted.toward = Some(toward_s);
                towards.push(Toward {
                    target: t,
                    to_target: dt,
                    from_source: ds.unwrap_or_else(|| from_robot.clone()),
                });
                continue;
            }
            let base = |x: u32| region.get(ds.as_ref().unwrap_or(&from_robot), x);
            let mut cursor = 0;
            for &a in &scope.elements {
                if late() {
                    return None;
                }
                let edges = &cross[from_element(a, &mut cursor)];
                if a == t {
                    continue;
                }
                // For each neighbour B (ascending), the best route through an edge to it.
                let mut choices: Vec<(f64, u32)> = Vec::new();
                for run in edges.chunk_by(|p, q| p.1 == q.1) {
                    let best = run
                        .iter()
                        .map(|&(_, _, x, y, w)| base(x) + w + region.get(&dt, y))
                        .fold(f64::INFINITY, f64::min);
                    if best.is_finite() {
                        choices.push((best, run[0].1));
                    }
                }
                choices.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
                for (_, b) in choices {
                    out.push(app(toward_s, [term(a), term(b), term(t)]));
                }
            }
        }
    }

    if let Some(pn) = parent_noun {
        let up = &model.levels[k + 1];
        let parent = |e: u32| lv.parent[e as usize];
        let pterm = |p: u32| up.terms[p as usize].clone();
        // Entry<K>(P1, E, P2), by the length of the route through E: from the robot to a
        // node x of another parent P1, then over an edge to y in E.
        if wants(&entry, 3) {
            let mut entries: Vec<(f64, u32, u32, u32)> = Vec::new();
            let mut cursor = 0;
            for &e in &scope.elements {
                let pe = parent(e);
                let mut best: FxHashMap<u32, f64> = FxHashMap::default();
                for &(_, a, y, x, w) in &cross[from_element(e, &mut cursor)] {
                    if parent(a) == pe {
                        continue;
                    }
                    let after = scope.leg.as_ref().map_or(0.0, |leg| leg[y as usize]);
                    let cost = region.get(&from_robot, x) + w + after;
                    if !cost.is_finite() {
                        continue;
                    }
                    let slot = best.entry(parent(a)).or_insert(f64::INFINITY);
                    *slot = slot.min(cost);
                }
                for (p1, cost) in best {
                    entries.push((cost, p1, e, pe));
                }
            }
            entries.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)).then(p.2.cmp(&q.2)));
            for (_, p1, e, p2) in entries {
                out.push(app(Sym::new(&entry), [pterm(p1), term(e), pterm(p2)]));
            }
        }
        // Next<P>(P1, P2) between the parents of the region.
        let next_parent = format!("Next{pn}");
        let next_parent_s = Sym::new(&next_parent);
        if wants(&next_parent, 2) {
            let mut parents: Vec<u32> = scope.elements.iter().map(|&e| parent(e)).collect();
            parents.sort_unstable();
            parents.dedup();
            for &p in &parents {
                for &q in &up.neighbours[p as usize] {
                    if parents.binary_search(&q).is_ok() {
                        out.push(app(next_parent_s, [pterm(p), pterm(q)]));
                    }
                }
            }
        }
        // In<P>(E, P).
        let in_parent = format!("In{pn}");
        let in_parent_s = Sym::new(&in_parent);
        if wants(&in_parent, 2) && k == 0 {
            wanted.in_parent = Some(in_parent_s);
        } else if wants(&in_parent, 2) {
            for &e in &scope.elements {
                out.push(app(in_parent_s, [term(e), pterm(parent(e))]));
            }
        }
    }

    if wants("ObjectAt", 2) {
        for (name, node) in &model.object_list {
            out.push(app(
                sym("ObjectAt"),
                [Term::sym(name), term(lv.of_node[*node as usize])],
            ));
        }
    }
    if wants("Home", 1) {
        out.push(app(sym("Home"), [term(lv.of_node[model.start as usize])]));
    }
    if wants("NodeIn", 2) {
        for &n in &scope.goal_nodes {
            out.push(app(
                sym("NodeIn"),
                [
                    model.levels[0].terms[n as usize].clone(),
                    term(lv.of_node[n as usize]),
                ],
            ));
        }
    }
    if k >= 1 && wants("SpaceIn", 2) {
        for &s in &scope.goal_spaces {
            // The space's element at this level: itself, its room, its room's floor.
            let mut e = s;
            for up in 1..k {
                e = model.levels[up].parent[e as usize];
            }
            out.push(app(
                sym("SpaceIn"),
                [model.levels[1].terms[s as usize].clone(), term(e)],
            ));
        }
    }

    if k == 0 {
        let name = |n: &str, arity| wants(n, arity).then(|| sym(n));
        wanted.dist = name("Dist", 3);
        wanted.bearing = name("Bearing", 3);
        wanted.rotation = name("Rotation", 5);
    }
    // (A theory that declares none of them gets no source.)
    let on_demand = wanted.any().then(|| {
        NodeFacts::new(
            model,
            region.clone(),
            (scope.node, scope.heading),
            wanted,
            towards,
        )
    });
    Some(Facts {
        stored: out,
        on_demand,
    })
}

/// The L0 nodes of a region, with shortest-path distances computed inside it.
pub(crate) struct Region {
    local: LocalIndex,
    nodes: Vec<u32>,
    /// For a part of the world, its edges by position: those of the node at position
    /// `i` are `edges[starts[i]..starts[i + 1]]` (the whole world's are the model's).
    starts: Vec<u32>,
    edges: Vec<(u32, f64)>,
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
    fn new(model: &WorldModel, level: usize, elements: &[u32]) -> Region {
        // `elements` are ascending and distinct: all of them are the whole world.
        if elements.len() == model.levels[level].len() {
            let count = model.node_count() as u32;
            return Region {
                local: LocalIndex::Whole(count),
                nodes: (0..count).collect(),
                starts: Vec::new(),
                edges: Vec::new(),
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
        let mut edges = Vec::new();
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
    fn dijkstra_seeded(&self, model: &WorldModel, seeds: &[(u32, f64)]) -> Vec<f64> {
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
            // Positions are nodes in the whole world, whose edges are the model's.
            let edges = if whole {
                &model.edges[i as usize][..]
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
        Region::new(model, 0, &all).dijkstra_seeded(model, &seeds)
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

    /// Every solution of `name(first, X, …)` (or with the first argument open), as text.
    fn answers(theory: &Theory, name: &str, arity: usize, first: Option<Term>) -> Vec<String> {
        answers_at(theory, name, arity, first.map(|f| (0, f)).as_slice())
    }

    /// The answers to `name(X1, …)` with the arguments `at` gives (`(i, value)`).
    fn answers_at(theory: &Theory, name: &str, arity: usize, at: &[(usize, Term)]) -> Vec<String> {
        use ec_logic::statics::{Flow, StaticGoal, StaticLimits};
        let mut b = ec_logic::Bindings::new();
        let mut args: Vec<Term> = (0..arity).map(|_| b.fresh()).collect();
        for (i, v) in at {
            args[*i] = v.clone();
        }
        let atom = Term::app(name, args);
        let mut out = Vec::new();
        let goal = [StaticGoal::Atom(atom.clone(), true)];
        let limits = StaticLimits::default();
        theory
            .statics
            .solve(&goal, &mut b, limits, &mut 0, &mut |b| {
                out.push(b.resolve(&atom).to_string());
                Flow::Continue
            })
            .unwrap();
        out
    }

    #[test]
    fn node_facts_on_demand_answer_as_stored_ones() {
        // A building of 2 × 2 rooms, 2 spaces each, with diagonals: nodes of several
        // degrees and headings.
        let params = BuildingParams {
            rooms: (2, 2),
            room_nodes: (4, 3),
            spaces_per_room: 2,
            diagonals: 0.5,
            ..BuildingParams::default()
        };
        let model = WorldModel::new(check_world(building(&params), "generated").unwrap());
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/fetch-report");
        let h = crate::load_hierarchy(&dir).unwrap();
        let base = &h.levels[0].theory;
        // The nodes of two adjacent spaces, the robot in the first facing 30°, two
        // targets (one of them outside: no facts for it), one with a source elsewhere.
        let lv = &model.levels[1];
        let (s0, s1) = (0, lv.neighbours[0][0]);
        let mut elements: Vec<u32> = [s0, s1]
            .iter()
            .flat_map(|&s| lv.members[s as usize].to_vec())
            .collect();
        elements.sort_unstable();
        let outside = (0..model.node_count() as u32)
            .find(|n| !elements.contains(n))
            .unwrap();
        let scope = Scope {
            level: WorldLevel::Nodes,
            node: elements[0],
            heading: 30,
            leg: None,
            targets: vec![elements[elements.len() - 1], outside, elements[2]],
            goal_nodes: Vec::new(),
            goal_spaces: Vec::new(),
            sources: vec![(elements[2], elements[1])],
            task_nodes: Vec::new(),
            deadline: None,
            elements: elements.clone(),
        };
        let (lazy, generated) = update_domain_theory(base, &model, &scope).unwrap();
        let mut eager = base.clone();
        let all = facts(base, &model, &scope).unwrap();
        assert!(all.len() > 3 * generated.facts, "most facts are on demand");
        for f in all {
            eager.statics.add_fact(f);
        }
        let mut asked = 0;
        for (name, arity) in [
            ("NextNode", 2),
            ("InSpace", 2),
            ("Dist", 3),
            ("Bearing", 3),
            ("Rotation", 5),
            ("NextNodeToward", 3),
        ] {
            for n in elements.iter().chain([&outside]) {
                let first = Some(model.levels[0].terms[*n as usize].clone());
                let want = answers(&eager, name, arity, first.clone());
                asked += want.len();
                assert_eq!(
                    answers(&lazy, name, arity, first),
                    want,
                    "{name} at node {n}"
                );
            }
            assert_eq!(
                answers(&lazy, name, arity, None),
                answers(&eager, name, arity, None)
            );
        }
        // `NextNode(M, n)`, its first argument open: the facts by their second.
        let node = |n: u32| model.levels[0].terms[n as usize].clone();
        for &n in elements.iter().chain([&outside]) {
            let second = [(1, node(n))];
            let want = answers_at(&eager, "NextNode", 2, &second);
            asked += want.len();
            assert_eq!(
                answers_at(&lazy, "NextNode", 2, &second),
                want,
                "NextNode(_, {n})"
            );
        }
        // With the first two arguments given: a node and each node (NextNode, Dist,
        // Bearing), a node and each heading 0..360 (Rotation).
        let mut pairs = 0;
        for &a in elements.iter().take(6).chain([&outside]) {
            let seconds: [(&str, usize, Vec<Term>); 4] = [
                ("NextNode", 2, elements.iter().map(|&m| node(m)).collect()),
                ("Dist", 3, elements.iter().map(|&m| node(m)).collect()),
                ("Bearing", 3, elements.iter().map(|&m| node(m)).collect()),
                ("Rotation", 5, (0..360).map(Term::Int).collect()),
            ];
            for (name, arity, values) in seconds {
                for v in values {
                    let at = [(0, node(a)), (1, v)];
                    let want = answers_at(&eager, name, arity, &at);
                    pairs += want.len();
                    assert_eq!(answers_at(&lazy, name, arity, &at), want, "{name}{at:?}");
                }
            }
        }
        assert!(pairs > 50, "{pairs} answers with two arguments compared");
        assert!(asked > 100, "{asked} answers compared");
        // And the facts are those of the first version, which stored them all (its code,
        // as the reference): per predicate, the same list in the same order.
        let all = facts(base, &model, &scope).unwrap();
        let of = |name: &str, list: &[Term]| -> Vec<String> {
            list.iter()
                .filter(|f| f.functor().is_some_and(|(s, _)| s.as_str() == name))
                .map(Term::to_string)
                .collect()
        };
        let want = reference_node_facts(&model, &scope);
        for name in [
            "NextNode",
            "InSpace",
            "Dist",
            "Bearing",
            "Rotation",
            "NextNodeToward",
        ] {
            assert!(!of(name, &want).is_empty(), "{name}");
            assert_eq!(of(name, &all), of(name, &want), "{name}");
        }
    }

    /// The L0 facts as the first version generated them, up front (no leg, no late
    /// check).
    fn reference_node_facts(model: &WorldModel, scope: &Scope) -> Vec<Term> {
        use crate::model::turn_between;
        let lv = &model.levels[0];
        let term = |e: u32| lv.terms[e as usize].clone();
        let region = Region::new(model, 0, &scope.elements);
        let in_scope: FxHashSet<u32> = scope.elements.iter().copied().collect();
        let mut out = Vec::new();
        for &t in &scope.targets {
            if !in_scope.contains(&t) {
                continue;
            }
            let dt = region.dijkstra_seeded(model, &[(t, 0.0)]);
            let source = scope
                .sources
                .iter()
                .find(|s| s.0 == t)
                .map_or(scope.node, |s| s.1);
            let ds = region.dijkstra_seeded(model, &[(source, 0.0)]);
            for &a in &scope.elements {
                if a == t {
                    continue;
                }
                let mut choices: Vec<(f64, u32)> = Vec::new();
                for &(b, w) in &model.edges[a as usize] {
                    if in_scope.contains(&b) {
                        let best = region.get(&ds, a) + w + region.get(&dt, b);
                        if best.is_finite() {
                            choices.push((best, b));
                        }
                    }
                }
                choices.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
                for (_, b) in choices {
                    out.push(Term::app("NextNodeToward", [term(a), term(b), term(t)]));
                }
            }
        }
        for &a in &scope.elements {
            for &b in &lv.neighbours[a as usize] {
                if in_scope.contains(&b) {
                    out.push(Term::app("NextNode", [term(a), term(b)]));
                }
            }
            let space = lv.parent[a as usize];
            out.push(Term::app(
                "InSpace",
                [term(a), model.levels[1].terms[space as usize].clone()],
            ));
            for &(b, w) in &model.edges[a as usize] {
                if in_scope.contains(&b) {
                    let cm = (w * 100.0).round() as i64;
                    out.push(Term::app("Dist", [term(a), term(b), Term::Int(cm)]));
                    let h = model.heading_toward(a, b);
                    out.push(Term::app("Bearing", [term(a), term(b), Term::Int(h)]));
                }
            }
            let mut headings: Vec<i64> = model.edges[a as usize]
                .iter()
                .map(|&(p, _)| model.heading_toward(p, a))
                .collect();
            if a == scope.node {
                headings.push(scope.heading);
            }
            headings.sort_unstable();
            headings.dedup();
            for h in headings {
                for &(b, _) in &model.edges[a as usize] {
                    if in_scope.contains(&b) {
                        let (lr, r) = turn_between(h, model.heading_toward(a, b));
                        out.push(Term::app(
                            "Rotation",
                            [term(a), Term::Int(h), term(b), Term::sym(lr), Term::Int(r)],
                        ));
                    }
                }
            }
        }
        out
    }
}
