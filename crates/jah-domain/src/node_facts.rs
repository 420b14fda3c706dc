//! The L0 facts of a sub-problem that are produced when the planner first asks for them
//! (an [`ec_logic::statics::FactSource`]): `NextNode`, `InSpace` (and `InRoom`,
//! `InFloor`), `Dist`, `Bearing`, `Rotation` and `NextNodeToward`, by their first
//! argument, a node (and `NextNode` by its second too; `NextNodeToward` by its first and
//! third, toward any node of the region, the task's targets or not).
//!
//! These are most of a region's facts (`Rotation` alone is one per heading the robot can
//! have at a node and neighbour to face), and a plan asks about the few nodes its search
//! passes: on a 10,000-node building, about 130 nodes' worth of the 101,000 facts that
//! were generated up front. The answers are those of the facts stored up front, in the
//! same order ([`FactSource::all_facts`] is that list; the lists by first argument are its
//! sub-lists).

use crate::distances::Region;
use crate::fact_order::FactOrder;
use crate::model::{Elements, WorldModel, quantised_heading, turn_between};
use ec_logic::statics::FactSource;
use ec_logic::{Sym, Term};
use rustc_hash::FxHashMap;
use std::sync::{Arc, Mutex};

/// An edge from a node of the region to a neighbour in it.
#[derive(Clone, Copy)]
struct Edge {
    /// The neighbour (world node index).
    to: u32,
    /// Length, metres.
    length: f64,
    /// The neighbour's position.
    at: (f64, f64),
    /// Its rank among the node's choices when they are not ordered by the route
    /// ([`FactOrder::rank`]).
    rank: u64,
}

/// `NextNodeToward(·, ·, T)` for one target T: the distances that order the moves.
pub(crate) struct Toward {
    /// T (world node index).
    pub target: u32,
    /// Distance inside the region from each node to T (the leg's cost through T).
    pub to_target: Arc<Vec<f64>>,
    /// Distance inside the region from where the robot comes from on its way to T.
    pub from_source: Arc<Vec<f64>>,
}

/// Which predicates are produced, by their interned names (`None`: not declared).
#[derive(Clone, Copy, Default)]
pub(crate) struct Wanted {
    pub dist: Option<Sym>,
    pub bearing: Option<Sym>,
    pub rotation: Option<Sym>,
    pub toward: Option<Sym>,
    /// `NextNode(A, B)`: B is a neighbour of A in the region.
    pub next: Option<Sym>,
    /// `InSpace(A, S)`, `InRoom(A, R)`, `InFloor(A, F)`: node A is in that element of L1,
    /// L2, L3.
    pub in_level: [Option<Sym>; 3],
}

impl Wanted {
    /// Whether any is produced.
    pub fn any(&self) -> bool {
        self.dist.is_some()
            || self.bearing.is_some()
            || self.rotation.is_some()
            || self.toward.is_some()
            || self.next.is_some()
            || self.in_level.iter().any(Option::is_some)
    }
}

/// The L0 facts of one region, on demand.
pub(crate) struct NodeFacts {
    wanted: Wanted,
    region: Arc<Region>,
    /// The world's elements: the nodes' constants, and for `In<Level>` the levels above.
    levels: Arc<[Elements; 4]>,
    /// Each node's position (by position in the region).
    xy: Vec<(f64, f64)>,
    /// The edges of each node to neighbours in the region, in edge order.
    edge_start: Vec<u32>,
    edges: Vec<Edge>,
    /// The positions of all of each node's neighbours, in the region or not: the robot
    /// can arrive from any of them (headings are computed when asked for, as
    /// [`WorldModel::heading_toward`] does).
    from_start: Vec<u32>,
    from: Vec<(f64, f64)>,
    /// The robot's node (position) and heading; the start heading.
    robot: (Option<u32>, i64),
    start_heading: f64,
    /// How the choices of `NextNodeToward` are ordered.
    order: FactOrder,
    towards: Vec<Toward>,
    /// `towards`' positions by target.
    target_index: FxHashMap<u32, usize>,
    /// Distance inside the region from the robot's node: where moves toward a target no
    /// toward the task names come from.
    from_robot: Arc<Vec<f64>>,
    /// The `Toward`s of the other targets asked about.
    other_towards: Mutex<FxHashMap<u32, Arc<Toward>>>,
    left: Term,
    right: Term,
}

impl NodeFacts {
    /// The facts of `region` (an L0 region: its nodes are the scope's elements) with the
    /// robot at `robot` facing `heading`; `towards` for the task's targets of
    /// `NextNodeToward`, in their order; `from_robot` the distances from the robot's node
    /// inside the region.
    pub(crate) fn new(
        model: &WorldModel,
        region: Arc<Region>,
        (robot, heading): (u32, i64),
        wanted: Wanted,
        towards: Vec<Toward>,
        from_robot: Arc<Vec<f64>>,
    ) -> NodeFacts {
        let nodes = region.nodes();
        let degrees: usize = nodes.iter().map(|&a| model.edges[a as usize].len()).sum();
        let mut xy = Vec::with_capacity(nodes.len());
        let mut edge_start = Vec::with_capacity(nodes.len() + 1);
        let mut edges = Vec::with_capacity(degrees);
        let mut from_start = Vec::with_capacity(nodes.len() + 1);
        let mut from = Vec::with_capacity(degrees);
        edge_start.push(0);
        from_start.push(0);
        let robot_at = region.position(robot);
        for &a in nodes {
            xy.push(model.xy[a as usize]);
            for &(b, length) in &model.edges[a as usize] {
                let at = model.xy[b as usize];
                if region.contains(b) {
                    let rank = match model.order {
                        FactOrder::Route => 0,
                        order => order.rank(a, b, model.listed_rank(a, b)),
                    };
                    edges.push(Edge {
                        to: b,
                        length,
                        at,
                        rank,
                    });
                }
                from.push(at);
            }
            edge_start.push(edges.len() as u32);
            from_start.push(from.len() as u32);
        }
        let target_index = towards
            .iter()
            .enumerate()
            .map(|(i, t)| (t.target, i))
            .collect();
        NodeFacts {
            wanted,
            region,
            levels: model.levels.clone(),
            xy,
            edge_start,
            edges,
            from_start,
            from,
            robot: (robot_at, heading),
            start_heading: model.heading,
            order: model.order,
            towards,
            target_index,
            from_robot,
            other_towards: Mutex::default(),
            left: Term::sym("left"),
            right: Term::sym("right"),
        }
    }

    fn edges_of(&self, i: usize) -> &[Edge] {
        &self.edges[self.edge_start[i] as usize..self.edge_start[i + 1] as usize]
    }

    /// The heading of facing `e`'s neighbour from the node in position `i`.
    fn heading_along(&self, i: usize, e: &Edge) -> i64 {
        quantised_heading(self.xy[i], e.at, self.start_heading)
    }

    /// The headings the robot arrives with at the node in position `i`, one from each
    /// neighbour, in the neighbours' order.
    fn arrival_headings(&self, i: usize) -> impl Iterator<Item = i64> + '_ {
        let from = &self.from[self.from_start[i] as usize..self.from_start[i + 1] as usize];
        from.iter()
            .map(move |&p| quantised_heading(p, self.xy[i], self.start_heading))
    }

    /// The headings the robot can have at the node in position `i`, ascending: arrived
    /// from a neighbour, or its present heading if it stands there.
    fn headings_at(&self, i: usize) -> Vec<i64> {
        let mut hs: Vec<i64> = self.arrival_headings(i).collect();
        if self.robot.0 == Some(i as u32) {
            hs.push(self.robot.1);
        }
        hs.sort_unstable();
        hs.dedup();
        hs
    }

    /// Whether `h` is one of [`NodeFacts::headings_at`] `i`.
    fn has_heading(&self, i: usize, h: i64) -> bool {
        self.robot == (Some(i as u32), h) || self.arrival_headings(i).any(|a| a == h)
    }

    /// The edge from the node in position `i` to the node named `b`, if the region has it.
    fn edge_to(&self, i: usize, b: &Term) -> Option<&Edge> {
        let to = self.region.nodes()[self.position_of(b)?];
        self.edges_of(i).iter().find(|e| e.to == to)
    }

    /// The turn from heading `h` at the node in position `i` to face along `e`: the side
    /// (`left` or `right`) and the degrees.
    fn turn(&self, i: usize, h: i64, e: &Edge) -> (&Term, i64) {
        let (side, r) = turn_between(h, self.heading_along(i, e));
        (
            if side == "left" {
                &self.left
            } else {
                &self.right
            },
            r,
        )
    }

    fn term_of(&self, node: u32) -> Term {
        self.levels[0].terms[node as usize].clone()
    }

    /// The constant of the node in position `i`.
    fn term_at(&self, i: usize) -> &Term {
        &self.levels[0].terms[self.region.nodes()[i] as usize]
    }

    /// The position in the region of the node named `t`.
    fn position_of(&self, t: &Term) -> Option<usize> {
        let node = self.levels[0].find_sym(t.as_sym()?)?;
        self.region.position(node).map(|i| i as usize)
    }

    /// The facts of predicate `name` at the node in position `i`, appended to `out`;
    /// for `NextNodeToward`, those of target `towards[t]` only.
    fn facts_at(&self, name: Sym, i: usize, t: Option<usize>, out: &mut Vec<Term>) {
        let w = self.wanted;
        let a = self.term_at(i);
        if let Some(q) = w.in_level.iter().position(|&s| s == Some(name)) {
            let lv = &self.levels[q + 1];
            let e = lv.of_node[self.region.nodes()[i] as usize];
            out.push(app(name, [a.clone(), lv.terms[e as usize].clone()]));
        } else if [w.next, w.dist, w.bearing].contains(&Some(name)) {
            for e in self.edges_of(i) {
                self.edge_fact(name, i, e, out);
            }
        } else if Some(name) == w.rotation {
            for h in self.headings_at(i) {
                self.rotations_at(name, i, h, out);
            }
        } else if Some(name) == w.toward {
            let range = t.map_or(0..self.towards.len(), |t| t..t + 1);
            for tw in &self.towards[range] {
                self.toward_at(name, i, tw, out);
            }
            if t.is_none() {
                // And toward every other node of the region, in node order.
                for &other in self.region.nodes() {
                    if !self.target_index.contains_key(&other) {
                        self.toward_at(name, i, &self.other_toward(other), out);
                    }
                }
            }
        }
    }

    /// The `Toward` of target `t`, a node of the region the task does not name: moves
    /// toward it are ordered from the robot's node.
    fn other_toward(&self, t: u32) -> Arc<Toward> {
        let mut cache = self.other_towards.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry(t)
            .or_insert_with(|| {
                Arc::new(Toward {
                    target: t,
                    to_target: Arc::new(self.region.dijkstra_seeded(&[(t, 0.0)])),
                    from_source: self.from_robot.clone(),
                })
            })
            .clone()
    }

    /// The fact of predicate `name` (`NextNode`, `Dist` or `Bearing`) for edge `e` of the
    /// node in position `i`.
    fn edge_fact(&self, name: Sym, i: usize, e: &Edge, out: &mut Vec<Term>) {
        let (a, b) = (self.term_at(i).clone(), self.term_of(e.to));
        let w = self.wanted;
        out.push(if Some(name) == w.next {
            app(name, [a, b])
        } else if Some(name) == w.dist {
            app(name, [a, b, Term::Int((e.length * 100.0).round() as i64)])
        } else {
            app(name, [a, b, Term::Int(self.heading_along(i, e))])
        });
    }

    /// The `Rotation` facts at the node in position `i` with heading `h`: one per edge.
    fn rotations_at(&self, name: Sym, i: usize, h: i64, out: &mut Vec<Term>) {
        let a = self.term_at(i);
        for e in self.edges_of(i) {
            let (lr, r) = self.turn(i, h, e);
            out.push(app(
                name,
                [
                    a.clone(),
                    Term::Int(h),
                    self.term_of(e.to),
                    lr.clone(),
                    Term::Int(r),
                ],
            ));
        }
    }

    /// `NextNodeToward(A, B, T)` for A in position `i`: the neighbours B from which T can
    /// be reached, by the move's best route to T (from where the robot comes from,
    /// through A and B) shortest first, or in the world's order of choices.
    fn toward_at(&self, name: Sym, i: usize, tw: &Toward, out: &mut Vec<Term>) {
        let a = self.region.nodes()[i];
        if a == tw.target {
            return;
        }
        let base = self.region.get(&tw.from_source, a);
        let mut choices: Vec<(f64, u64, u32)> = Vec::new();
        for e in self.edges_of(i) {
            let best = base + e.length + self.region.get(&tw.to_target, e.to);
            if best.is_finite() {
                choices.push((best, e.rank, e.to));
            }
        }
        if self.order.by_route() {
            choices.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.2.cmp(&q.2)));
        } else {
            choices.sort_by_key(|c| (c.1, c.2));
        }
        let t = self.term_of(tw.target);
        for (_, _, b) in choices {
            out.push(app(
                name,
                [self.term_at(i).clone(), self.term_of(b), t.clone()],
            ));
        }
    }

    /// The predicates produced, with their arities.
    pub(crate) fn predicates(&self) -> Vec<(Sym, usize)> {
        let w = self.wanted;
        [
            (w.next, 2),
            (w.in_level[0], 2),
            (w.in_level[1], 2),
            (w.in_level[2], 2),
            (w.dist, 3),
            (w.bearing, 3),
            (w.rotation, 5),
            (w.toward, 3),
        ]
        .into_iter()
        .filter_map(|(s, n)| s.map(|s| (s, n)))
        .collect()
    }
}

impl FactSource for NodeFacts {
    fn facts_with_first(&self, name: Sym, _arity: usize, first: &Term, out: &mut Vec<Term>) {
        if let Some(i) = self.position_of(first) {
            self.facts_at(name, i, None, out);
        }
    }

    /// `NextNode`, `Dist`, `Bearing`: the fact for the edge to the second argument;
    /// `Rotation`: the row of the heading given as the second.
    fn facts_with_first_two(
        &self,
        name: Sym,
        _arity: usize,
        first: &Term,
        second: &Term,
        out: &mut Vec<Term>,
    ) -> bool {
        let w = self.wanted;
        if ![w.next, w.dist, w.bearing, w.rotation].contains(&Some(name)) {
            return false;
        }
        let Some(i) = self.position_of(first) else {
            return true;
        };
        if Some(name) == w.rotation {
            if let Term::Int(h) = *second
                && self.has_heading(i, h)
            {
                self.rotations_at(name, i, h, out);
            }
        } else if let Some(e) = self.edge_to(i, second) {
            self.edge_fact(name, i, e, out);
        }
        true
    }

    /// `NextNodeToward`: the moves from the first toward the third.
    fn facts_with_first_and_third(
        &self,
        name: Sym,
        _arity: usize,
        first: &Term,
        third: &Term,
        out: &mut Vec<Term>,
    ) -> bool {
        if Some(name) != self.wanted.toward {
            return false;
        }
        if let (Some(i), Some(t)) = (self.position_of(first), self.position_of(third)) {
            let t = self.region.nodes()[t];
            match self.target_index.get(&t) {
                Some(&k) => self.toward_at(name, i, &self.towards[k], out),
                None => self.toward_at(name, i, &self.other_toward(t), out),
            }
        }
        true
    }

    /// `NextNode` only: the region's edges are both ways, so the facts `NextNode(A, B)`
    /// of a node B are B's neighbours A, ascending as in the list of all.
    fn facts_with_second(
        &self,
        name: Sym,
        _arity: usize,
        second: &Term,
        out: &mut Vec<Term>,
    ) -> bool {
        if Some(name) != self.wanted.next {
            return false;
        }
        if let Some(i) = self.position_of(second) {
            for e in self.edges_of(i) {
                out.push(app(name, [self.term_of(e.to), second.clone()]));
            }
        }
        true
    }

    /// `In<Level>` is answered from the node's elements above, `NextNode`, `Dist`,
    /// `Bearing` and `Rotation` from the region's edges; `NextNodeToward` (an order of
    /// moves) is not.
    fn contains(&self, name: Sym, args: &[Term]) -> Option<bool> {
        let w = self.wanted;
        if Some(name) == w.toward {
            return None;
        }
        let Some(i) = args.first().and_then(|a| self.position_of(a)) else {
            return Some(false);
        };
        if let Some(q) = w.in_level.iter().position(|&s| s == Some(name)) {
            let lv = &self.levels[q + 1];
            let e = lv.of_node[self.region.nodes()[i] as usize];
            return Some(args.get(1) == Some(&lv.terms[e as usize]));
        }
        let edge = |b: &Term| self.edge_to(i, b);
        Some(match args {
            [_, b] if Some(name) == w.next => edge(b).is_some(),
            [_, b, Term::Int(d)] if Some(name) == w.dist => {
                edge(b).is_some_and(|e| (e.length * 100.0).round() as i64 == *d)
            }
            [_, b, Term::Int(h)] if Some(name) == w.bearing => {
                edge(b).is_some_and(|e| self.heading_along(i, e) == *h)
            }
            [_, Term::Int(h), b, lr, Term::Int(r)] if Some(name) == w.rotation => {
                self.has_heading(i, *h) && edge(b).is_some_and(|e| self.turn(i, *h, e) == (lr, *r))
            }
            _ => false,
        })
    }

    fn all_facts(&self, name: Sym, _arity: usize, out: &mut Vec<Term>) {
        let n = self.region.nodes().len();
        if Some(name) == self.wanted.toward {
            // Target by target, as the planner is to try them: the task's, then every
            // other node of the region.
            for t in 0..self.towards.len() {
                for i in 0..n {
                    self.facts_at(name, i, Some(t), out);
                }
            }
            for &other in self.region.nodes() {
                if !self.target_index.contains_key(&other) {
                    let tw = self.other_toward(other);
                    for i in 0..n {
                        self.toward_at(name, i, &tw, out);
                    }
                }
            }
        } else {
            for i in 0..n {
                self.facts_at(name, i, None, out);
            }
        }
    }
}

/// `f(args…)` for an interned functor.
fn app<const N: usize>(f: Sym, args: [Term; N]) -> Term {
    Term::App(f, ec_logic::Args::from_exact(args.into_iter()))
}
