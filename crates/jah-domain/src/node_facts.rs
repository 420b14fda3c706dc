//! The L0 facts of a sub-problem that are produced when the planner first asks for them
//! (an [`ec_logic::statics::FactSource`]): `NextNode`, `InSpace`, `Dist`, `Bearing`,
//! `Rotation` and `NextNodeToward`, by their first argument, a node (and `NextNode` by
//! its second too).
//!
//! These are most of a region's facts (`Rotation` alone is one per heading the robot can
//! have at a node and neighbour to face), and a plan asks about the few nodes its search
//! passes: on a 10,000-node building, about 130 nodes' worth of the 101,000 facts that
//! were generated up front. The answers are those of the facts stored up front, in the
//! same order ([`FactSource::all_facts`] is that list; the lists by first argument are its
//! sub-lists).

use crate::model::{WorldModel, quantised_heading, turn_between};
use crate::vocabulary::Region;
use ec_logic::statics::FactSource;
use ec_logic::{Sym, Term};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// An edge from a node of the region to a neighbour in it.
#[derive(Clone, Copy)]
struct Edge {
    /// The neighbour (world node index).
    to: u32,
    /// Length, metres.
    length: f64,
    /// The neighbour's position.
    at: (f64, f64),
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
    /// `InSpace(A, S)`: node A is in space S.
    pub in_parent: Option<Sym>,
}

impl Wanted {
    /// Whether any is produced.
    pub fn any(&self) -> bool {
        self.dist.is_some()
            || self.bearing.is_some()
            || self.rotation.is_some()
            || self.toward.is_some()
            || self.next.is_some()
            || self.in_parent.is_some()
    }
}

/// The L0 facts of one region, on demand.
pub(crate) struct NodeFacts {
    wanted: Wanted,
    region: Arc<Region>,
    /// Node constant → position in the region.
    local: FxHashMap<Sym, u32>,
    terms: Vec<Term>,
    /// Each node's space (by position in the region), for `InSpace`.
    parents: Vec<Term>,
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
    towards: Vec<Toward>,
    left: Term,
    right: Term,
}

impl NodeFacts {
    /// The facts of `region` (an L0 region: its nodes are the scope's elements) with the
    /// robot at `robot` facing `heading`; `towards` for the targets of `NextNodeToward`,
    /// in their order.
    pub(crate) fn new(
        model: &WorldModel,
        region: Arc<Region>,
        (robot, heading): (u32, i64),
        wanted: Wanted,
        towards: Vec<Toward>,
    ) -> NodeFacts {
        let lv = &model.levels[0];
        let nodes = region.nodes();
        let mut local = FxHashMap::default();
        local.reserve(nodes.len());
        let mut terms = Vec::with_capacity(nodes.len());
        let mut parents = Vec::with_capacity(if wanted.in_parent.is_some() {
            nodes.len()
        } else {
            0
        });
        let mut xy = Vec::with_capacity(nodes.len());
        let (mut edge_start, mut edges) = (Vec::with_capacity(nodes.len() + 1), Vec::new());
        let (mut from_start, mut from) = (Vec::with_capacity(nodes.len() + 1), Vec::new());
        edge_start.push(0);
        from_start.push(0);
        let robot_at = region.position(robot);
        for (i, &a) in nodes.iter().enumerate() {
            let term = lv.terms[a as usize].clone();
            if let Term::Sym(s) = term {
                local.insert(s, i as u32);
            }
            terms.push(term);
            if wanted.in_parent.is_some() {
                parents.push(model.levels[1].terms[lv.parent[a as usize] as usize].clone());
            }
            xy.push(model.xy[a as usize]);
            for &(b, length) in &model.edges[a as usize] {
                let at = model.xy[b as usize];
                if region.contains(b) {
                    edges.push(Edge { to: b, length, at });
                }
                from.push(at);
            }
            edge_start.push(edges.len() as u32);
            from_start.push(from.len() as u32);
        }
        NodeFacts {
            wanted,
            region,
            local,
            terms,
            parents,
            xy,
            edge_start,
            edges,
            from_start,
            from,
            robot: (robot_at, heading),
            start_heading: model.heading,
            towards,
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

    /// The headings the robot can have at the node in position `i`, ascending: arrived
    /// from a neighbour, or its present heading if it stands there.
    fn headings_at(&self, i: usize) -> Vec<i64> {
        let from = &self.from[self.from_start[i] as usize..self.from_start[i + 1] as usize];
        let mut hs: Vec<i64> = from
            .iter()
            .map(|&p| quantised_heading(p, self.xy[i], self.start_heading))
            .collect();
        if self.robot.0 == Some(i as u32) {
            hs.push(self.robot.1);
        }
        hs.sort_unstable();
        hs.dedup();
        hs
    }

    fn term_of(&self, node: u32) -> Term {
        let i = self.region.position(node).expect("a node of the region");
        self.terms[i as usize].clone()
    }

    /// The facts of predicate `name` at the node in position `i`, appended to `out`;
    /// for `NextNodeToward`, those of target `towards[t]` only.
    fn facts_at(&self, name: Sym, i: usize, t: Option<usize>, out: &mut Vec<Term>) {
        let w = self.wanted;
        let a = &self.terms[i];
        if Some(name) == w.in_parent {
            out.push(app(name, [a.clone(), self.parents[i].clone()]));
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
        }
    }

    /// The fact of predicate `name` (`NextNode`, `Dist` or `Bearing`) for edge `e` of the
    /// node in position `i`.
    fn edge_fact(&self, name: Sym, i: usize, e: &Edge, out: &mut Vec<Term>) {
        let (a, b) = (self.terms[i].clone(), self.term_of(e.to));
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
        let a = &self.terms[i];
        for e in self.edges_of(i) {
            let (lr, r) = turn_between(h, self.heading_along(i, e));
            let lr = if lr == "left" {
                &self.left
            } else {
                &self.right
            };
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

    /// `NextNodeToward(A, B, T)` for A in position `i`: the neighbours B, the move's best
    /// route to T (from where the robot comes from, through A and B) shortest first.
    fn toward_at(&self, name: Sym, i: usize, tw: &Toward, out: &mut Vec<Term>) {
        let a = self.region.nodes()[i];
        if a == tw.target {
            return;
        }
        let base = self.region.get(&tw.from_source, a);
        let mut choices: Vec<(f64, u32)> = Vec::new();
        for e in self.edges_of(i) {
            let best = base + e.length + self.region.get(&tw.to_target, e.to);
            if best.is_finite() {
                choices.push((best, e.to));
            }
        }
        choices.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
        let t = self.term_of(tw.target);
        for (_, b) in choices {
            out.push(app(
                name,
                [self.terms[i].clone(), self.term_of(b), t.clone()],
            ));
        }
    }

    /// The predicates produced, with their arities.
    pub(crate) fn predicates(&self) -> Vec<(Sym, usize)> {
        let w = self.wanted;
        [
            (w.next, 2),
            (w.in_parent, 2),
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
        if let Some(&i) = first.as_sym().and_then(|s| self.local.get(&s)) {
            self.facts_at(name, i as usize, None, out);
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
        let Some(&i) = first.as_sym().and_then(|s| self.local.get(&s)) else {
            return true;
        };
        let i = i as usize;
        if Some(name) == w.rotation {
            if let Term::Int(h) = *second
                && self.headings_at(i).contains(&h)
            {
                self.rotations_at(name, i, h, out);
            }
        } else if let Some(e) = self
            .edges_of(i)
            .iter()
            .find(|e| Some(&self.term_of(e.to)) == Some(second))
        {
            self.edge_fact(name, i, e, out);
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
        if let Some(&i) = second.as_sym().and_then(|s| self.local.get(&s)) {
            for e in self.edges_of(i as usize) {
                out.push(app(name, [self.term_of(e.to), second.clone()]));
            }
        }
        true
    }

    fn all_facts(&self, name: Sym, _arity: usize, out: &mut Vec<Term>) {
        let n = self.terms.len();
        if Some(name) == self.wanted.toward {
            // Target by target, as the planner is to try them.
            for t in 0..self.towards.len() {
                for i in 0..n {
                    self.facts_at(name, i, Some(t), out);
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
