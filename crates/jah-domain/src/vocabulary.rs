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
//! planner tries first, never what it accepts: every step is still proved. A model made
//! [`WorldModel::with_order`] lists the choices of `Next<K>Toward` and `Entry<K>` as its
//! world file does, or shuffled, instead ([`crate::FactOrder`]).

use crate::distances::{Region, Trees, seeds_key};
use crate::element_facts::{CrossEdge, ElementFacts, ElementWanted, toward_choices};
use crate::model::{Elements, WorldLevel, WorldModel};
use crate::node_facts::{NodeFacts, Toward, Wanted};
use ec_logic::statics::FactSource;
use ec_logic::{NameKind, Sym, Term, Theory};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

/// `f(args…)` for an interned functor.
fn app<const N: usize>(f: Sym, args: [Term; N]) -> Term {
    Term::App(f, ec_logic::Args::from_exact(args.into_iter()))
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
    /// The predicate that places objects ([`crate::roles::Roles::object`]): its facts
    /// are generated when the theory declares it a static.
    pub object: Sym,
    /// When to give up: generation stops (and returns `None`) once it has passed.
    pub deadline: Option<std::time::Instant>,
    /// When given, facts of these statics only, of those the theory declares: for a
    /// theory whose queries read no others (the effects of actions executed one after
    /// another, [`ec_logic::Theory::statics_read_by_effects`]).
    pub only: Option<Vec<(Sym, usize)>>,
}

impl Scope {
    /// Every element of `level`, the robot where `model` starts it facing its start
    /// heading, nothing else known (no leg, no targets, no task): the scope of a theory
    /// of the whole level (objects placed by `ObjectAt`).
    pub fn whole_level(model: &WorldModel, level: WorldLevel) -> Scope {
        Scope {
            level,
            elements: (0..model.levels[level.index()].len() as u32).collect(),
            node: model.start,
            heading: 0,
            leg: None,
            targets: Vec::new(),
            goal_nodes: Vec::new(),
            goal_spaces: Vec::new(),
            sources: Vec::new(),
            task_nodes: Vec::new(),
            object: Sym::new(&crate::roles::Roles::default().object),
            deadline: None,
            only: None,
        }
    }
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
    let Facts {
        stored,
        nodes,
        elements,
    } = split_facts(&theory, model, scope)?;
    let count = stored.len();
    if let Some(source) = nodes {
        let source = Arc::new(source);
        for (name, arity) in source.predicates() {
            theory.statics.add_source(name, arity, source.clone());
        }
    }
    if let Some(source) = elements {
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
/// `NextNodeToward` — and those about elements the task does not name on demand
/// instead.)
pub fn facts(theory: &Theory, model: &WorldModel, scope: &Scope) -> Option<Vec<Term>> {
    let Facts {
        mut stored,
        nodes,
        elements,
    } = split_facts(theory, model, scope)?;
    if let Some(source) = nodes {
        for (name, arity) in source.predicates() {
            source.all_facts(name, arity, &mut stored);
        }
    }
    if let Some(source) = elements {
        for (name, arity) in source.predicates() {
            source.all_facts(name, arity, &mut stored);
        }
    }
    Some(stored)
}

/// A scope's facts: those to store, and the sources of those produced on demand (the L0
/// ones, or those of the elements the task does not name).
struct Facts {
    stored: Vec<Term>,
    nodes: Option<NodeFacts>,
    elements: Option<ElementFacts>,
}

fn split_facts(theory: &Theory, model: &WorldModel, scope: &Scope) -> Option<Facts> {
    let mut g = Generation::new(theory, model, scope);
    g.next_elements();
    g.toward()?;
    g.parents();
    g.objects_and_home();
    g.named_nodes_and_spaces();
    Some(g.finish())
}

/// The facts of one scope as they are generated, family by family.
struct Generation<'a> {
    theory: &'a Theory,
    model: &'a WorldModel,
    scope: &'a Scope,
    /// The level, and its elements.
    k: usize,
    lv: &'a Elements,
    region: Arc<Region>,
    /// The scope's elements as a set, when they are not listed ascending (else they are
    /// searched: most scopes are a region's thousands of nodes, asked about a few).
    unsorted: Option<FxHashSet<u32>>,
    /// Shortest-path trees inside the region, each computed once per call: the same seeds
    /// come back (at the highest level the robot's node is home, and the object's node is
    /// both a target and where the way home starts). A region of the whole world shares
    /// its trees with the model (and so with the legs' potentials and later calls).
    trees: Trees,
    /// Distances inside the region from the robot's node.
    from_robot: Arc<Vec<f64>>,
    /// The L0 edges between two elements of the region, `(A, B, x, y, length)` for x in
    /// A and y in B, by (A, B) and then x (both ways: an edge is there as x–y and as
    /// y–x). Routes from an element to a neighbour go through these.
    cross: Vec<CrossEdge>,
    stored: Vec<Term>,
    /// What the L0 source produces, and for which targets.
    wanted: Wanted,
    towards: Vec<Toward>,
    /// What the source of the elements the task does not name produces.
    element_wanted: ElementWanted,
    ticks: u32,
}

impl<'a> Generation<'a> {
    fn new(theory: &'a Theory, model: &'a WorldModel, scope: &'a Scope) -> Generation<'a> {
        let k = scope.level.index();
        let region = Arc::new(Region::new(model, k, &scope.elements));
        let mut g = Generation {
            theory,
            model,
            scope,
            k,
            lv: &model.levels[k],
            region,
            unsorted: (!scope.elements.is_sorted())
                .then(|| scope.elements.iter().copied().collect()),
            trees: Trees::default(),
            from_robot: Arc::new(Vec::new()),
            cross: Vec::new(),
            stored: Vec::new(),
            wanted: Wanted::default(),
            towards: Vec::new(),
            element_wanted: ElementWanted::default(),
            ticks: 0,
        };
        // Distances from the robot's node order the moves toward a target and the entries
        // of the levels above; a theory that reads neither (one with the statics of its
        // effect axioms alone) does without them.
        let noun = scope.level.noun();
        if k >= 1 || g.wants(&format!("Next{noun}Toward"), 3) || g.wants(&format!("Entry{noun}"), 3)
        {
            g.from_robot = g.shortest(&[(scope.node, 0.0)]);
        }
        g
    }

    fn wants(&self, name: &str, arity: usize) -> bool {
        self.wants_sym(Sym::new(name), arity)
    }

    fn wants_sym(&self, name: Sym, arity: usize) -> bool {
        self.theory.kind_of(name, arity) == Some(NameKind::Static)
            && self
                .scope
                .only
                .as_ref()
                .is_none_or(|only| only.contains(&(name, arity)))
    }

    /// Whether element `e` is in the scope.
    fn in_scope(&self, e: u32) -> bool {
        match &self.unsorted {
            Some(set) => set.contains(&e),
            None => self.scope.elements.binary_search(&e).is_ok(),
        }
    }

    fn term(&self, e: u32) -> Term {
        self.lv.terms[e as usize].clone()
    }

    /// Whether the scope's deadline has passed (read every 512 calls).
    fn late(&mut self) -> bool {
        self.ticks = self.ticks.wrapping_add(1);
        self.ticks.is_multiple_of(512)
            && self
                .scope
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
    }

    /// The shortest-path tree of `seeds` inside the region.
    fn shortest(&mut self, seeds: &[(u32, f64)]) -> Arc<Vec<f64>> {
        let region = &self.region;
        if region.nodes().len() == self.model.node_count() {
            return self
                .model
                .whole_trees
                .get_or(seeds, || region.dijkstra_seeded(seeds));
        }
        let key = seeds_key(seeds);
        if let Some(tree) = self.trees.find(&key) {
            return tree;
        }
        let tree = Arc::new(region.dijkstra_seeded(seeds));
        self.trees.keep(key, tree.clone(), usize::MAX);
        tree
    }

    /// `Next<K>(A, B)`.
    fn next_elements(&mut self) {
        let next = format!("Next{}", self.scope.level.noun());
        if !self.wants(&next, 2) {
            return;
        }
        let next_s = Sym::new(&next);
        if self.k == 0 {
            self.wanted.next = Some(next_s);
            return;
        }
        for &a in &self.scope.elements {
            for &b in &self.lv.neighbours[a as usize] {
                if self.in_scope(b) {
                    let f = app(next_s, [self.term(a), self.term(b)]);
                    self.stored.push(f);
                }
            }
        }
    }

    /// `Next<K>Toward(A, B, T)` for the scope's targets (L0: their distances, for the
    /// source); the cross edges that `Entry<K>` needs too. `None` if the deadline passed.
    fn toward(&mut self) -> Option<()> {
        let (k, noun) = (self.k, self.scope.level.noun());
        let toward = format!("Next{noun}Toward");
        let toward_s = Sym::new(&toward);
        let entry = format!("Entry{noun}");
        let has_parent = WorldLevel::from_index(k + 1).is_some();
        let wants_toward = self.wants(&toward, 3);
        if (k >= 1 && wants_toward) || (has_parent && self.wants(&entry, 3)) {
            let lv = self.lv;
            for &a in &self.scope.elements {
                for &x in &lv.members[a as usize] {
                    for &(y, w) in &self.model.edges[x as usize] {
                        let b = lv.of_node[y as usize];
                        if b != a && self.in_scope(b) {
                            self.cross.push((a, b, x, y, w));
                        }
                    }
                }
            }
            self.cross.sort_by_key(|c| (c.0, c.1));
        }
        if !wants_toward {
            return Some(());
        }
        if k == 0 {
            self.wanted.toward = Some(toward_s);
        } else {
            self.element_wanted.toward = Some(toward_s);
        }
        let scope = self.scope;
        for &t in &scope.targets {
            if !self.in_scope(t) {
                continue;
            }
            // The cost of reaching the leg's end through T when the leg is known; else
            // the distance to the task's nodes in T, or to T.
            let members: Vec<u32> = self.lv.members[t as usize]
                .iter()
                .copied()
                .filter(|&n| self.region.contains(n))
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
            let dt = self.shortest(&seeds);
            // Where the robot comes from on its way to T: the key of a move A→B is the
            // length of the best route from there through A and B to T, exact for the
            // elements of a shortest route.
            let source = scope
                .sources
                .iter()
                .find(|s| s.0 == t)
                .map_or(scope.node, |s| s.1);
            let from_source = if source == scope.node {
                self.from_robot.clone()
            } else {
                self.shortest(&[(source, 0.0)])
            };
            if k == 0 {
                self.towards.push(Toward {
                    target: t,
                    to_target: dt,
                    from_source,
                });
                continue;
            }
            let mut cursor = 0;
            for &a in &scope.elements {
                if self.late() {
                    return None;
                }
                let from = cursor + self.cross[cursor..].partition_point(|c| c.0 < a);
                let to = from + self.cross[from..].partition_point(|c| c.0 == a);
                cursor = to;
                if a == t {
                    continue;
                }
                let region = &self.region;
                let choices = toward_choices(
                    &self.cross[from..to],
                    |x| region.get(&from_source, x),
                    |y| region.get(&dt, y),
                    self.model.order,
                );
                for b in choices {
                    let f = app(toward_s, [self.term(a), self.term(b), self.term(t)]);
                    self.stored.push(f);
                }
            }
        }
        Some(())
    }

    /// `Entry<K>(P1, E, P2)`, `Next<P>(P1, P2)` and `In<Q>(E, Q)` for every level Q above.
    fn parents(&mut self) {
        let k = self.k;
        let Some(pn) = WorldLevel::from_index(k + 1).map(WorldLevel::noun) else {
            return;
        };
        let (lv, up) = (self.lv, &self.model.levels[k + 1]);
        let parent = |e: u32| lv.parent[e as usize];
        let pterm = |p: u32| up.terms[p as usize].clone();
        let scope = self.scope;
        // Entry<K>(P1, E, P2), by the length of the route through E: from the robot to a
        // node x of another parent P1, then over an edge to y in E.
        let entry = format!("Entry{}", scope.level.noun());
        if self.wants(&entry, 3) {
            let mut entries: Vec<(f64, u32, u32, u32)> = Vec::new();
            for &e in &scope.elements {
                let from = self.cross.partition_point(|c| c.0 < e);
                let to = self.cross.partition_point(|c| c.0 <= e);
                let pe = parent(e);
                let mut best: FxHashMap<u32, f64> = FxHashMap::default();
                for &(_, a, y, x, w) in &self.cross[from..to] {
                    if parent(a) == pe {
                        continue;
                    }
                    let after = scope.leg.as_ref().map_or(0.0, |leg| leg[y as usize]);
                    let cost = self.region.get(&self.from_robot, x) + w + after;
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
            let order = self.model.order;
            if order.by_route() {
                entries.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)).then(p.2.cmp(&q.2)));
            } else {
                // As listed: by the entry node, then the element entered from.
                let listed = |e: u32, p1: u32| (u64::from(e) << 32) | u64::from(p1);
                entries.sort_by_key(|&(_, p1, e, _)| (order.rank(p1, e, listed(e, p1)), e, p1));
            }
            let entry_s = Sym::new(&entry);
            for (_, p1, e, p2) in entries {
                let f = app(entry_s, [pterm(p1), self.term(e), pterm(p2)]);
                self.stored.push(f);
            }
        }
        // Next<P>(P1, P2) between the parents of the region.
        let next_parent = format!("Next{pn}");
        if self.wants(&next_parent, 2) {
            let next_parent_s = Sym::new(&next_parent);
            let mut parents: Vec<u32> = scope.elements.iter().map(|&e| parent(e)).collect();
            parents.sort_unstable();
            parents.dedup();
            for &p in &parents {
                for &q in &up.neighbours[p as usize] {
                    if parents.binary_search(&q).is_ok() {
                        self.stored.push(app(next_parent_s, [pterm(p), pterm(q)]));
                    }
                }
            }
        }
        // In<Q>(E, Q): the parent, the parent's parent, …
        for q in k + 1..4 {
            let name = format!("In{}", WorldLevel::from_index(q).expect("a level").noun());
            if !self.wants(&name, 2) {
                continue;
            }
            let s = Sym::new(&name);
            if k == 0 {
                self.wanted.in_level[q - 1] = Some(s);
                continue;
            }
            let above = &self.model.levels[q];
            for &e in &scope.elements {
                let mut a = e;
                for l in k..q {
                    a = self.model.levels[l].parent[a as usize];
                }
                let f = app(s, [self.term(e), above.terms[a as usize].clone()]);
                self.stored.push(f);
            }
        }
    }

    /// `ObjectAt(O, E)` (when the predicate that places objects is a static) and
    /// `Home(E)`.
    fn objects_and_home(&mut self) {
        let lv = self.lv;
        let object = self.scope.object;
        if self.wants_sym(object, 2) {
            for (name, node) in &self.model.object_list {
                let f = app(
                    object,
                    [Term::sym(name), self.term(lv.of_node[*node as usize])],
                );
                self.stored.push(f);
            }
        }
        if self.wants("Home", 1) {
            let f = app(
                Sym::new("Home"),
                [self.term(lv.of_node[self.model.home as usize])],
            );
            self.stored.push(f);
        }
    }

    /// `NodeIn(N, E)` and `SpaceIn(S, E)`: stored for those the goal names, on demand for
    /// the others (above L0).
    fn named_nodes_and_spaces(&mut self) {
        let (k, lv, scope) = (self.k, self.lv, self.scope);
        if self.wants("NodeIn", 2) {
            for &n in &scope.goal_nodes {
                let f = app(
                    Sym::new("NodeIn"),
                    [
                        self.model.levels[0].terms[n as usize].clone(),
                        self.term(lv.of_node[n as usize]),
                    ],
                );
                self.stored.push(f);
            }
            if k >= 1 {
                self.element_wanted.node_in = Some(Sym::new("NodeIn"));
            }
        }
        if k >= 1 && self.wants("SpaceIn", 2) {
            for &s in &scope.goal_spaces {
                // The space's element at this level: itself, its room, its room's floor.
                let mut e = s;
                for up in 1..k {
                    e = self.model.levels[up].parent[e as usize];
                }
                let f = app(
                    Sym::new("SpaceIn"),
                    [self.model.levels[1].terms[s as usize].clone(), self.term(e)],
                );
                self.stored.push(f);
            }
            self.element_wanted.space_in = Some(Sym::new("SpaceIn"));
        }
    }

    /// The stored facts and the sources.
    fn finish(mut self) -> Facts {
        let scope = self.scope;
        if self.k == 0 {
            let name = |n: &str, arity| self.wants(n, arity).then(|| Sym::new(n));
            let (dist, bearing, rotation) =
                (name("Dist", 3), name("Bearing", 3), name("Rotation", 5));
            self.wanted.dist = dist;
            self.wanted.bearing = bearing;
            self.wanted.rotation = rotation;
        }
        // (A theory that declares none of them gets no source.)
        let nodes = self.wanted.any().then(|| {
            NodeFacts::new(
                self.model,
                self.region.clone(),
                (scope.node, scope.heading),
                self.wanted,
                std::mem::take(&mut self.towards),
                self.from_robot.clone(),
            )
        });
        let elements = (self.k >= 1 && self.element_wanted.any()).then(|| ElementFacts {
            wanted: self.element_wanted,
            levels: self.model.levels.clone(),
            k: self.k,
            region: self.region.clone(),
            elements: scope.elements.clone(),
            known_targets: scope
                .targets
                .iter()
                .copied()
                .filter(|&t| self.in_scope(t))
                .collect(),
            known_nodes: scope.goal_nodes.iter().copied().collect(),
            known_spaces: scope.goal_spaces.iter().copied().collect(),
            cross: std::mem::take(&mut self.cross),
            from_robot: self.from_robot.clone(),
            to_target: Default::default(),
            order: self.model.order,
        });
        Facts {
            stored: self.stored,
            nodes,
            elements,
        }
    }
}

#[cfg(test)]
mod tests;
