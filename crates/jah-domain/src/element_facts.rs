//! The facts of a level above nodes that a sub-problem's theory gets on demand, for the
//! elements its task does not name (an [`ec_logic::statics::FactSource`]): any element of
//! the region can be travelled to, and any node or space placed, though only the task's
//! are worth computing up front.
//!
//! - `Next<K>Toward(A, B, T)` for a target T other than the task's: the neighbours B of
//!   A in the order of the best route from the robot through A and B to T, asked for by
//!   A and T (one shortest-path tree from T per target asked about).
//! - `NodeIn(N, E)` for a node N the goal does not name, and `SpaceIn(S, E)` for a space:
//!   the element of this level N (or S) is in.
//!
//! The answers are those the stored facts of a task that named T, N or S would give.

use crate::distances::Region;
use crate::fact_order::FactOrder;
use crate::model::Elements;
use ec_logic::statics::FactSource;
use ec_logic::{Sym, Term};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::{Arc, Mutex};

/// An L0 edge between two elements of a region: `(A, B, x, y, length)` for node x of A
/// and y of B.
pub(crate) type CrossEdge = (u32, u32, u32, u32, f64);

/// The neighbours B of an element A, each by the best route over its edges `edges` (all
/// from A, sorted by B): `base(x)` to reach x, the edge, `to_target(y)` from y on; those
/// that reach the target at all, cheapest first (ties by B), or in `order`'s order of
/// choices (under [`FactOrder::World`], B as the world file lists the elements).
pub(crate) fn toward_choices(
    edges: &[CrossEdge],
    base: impl Fn(u32) -> f64,
    to_target: impl Fn(u32) -> f64,
    order: FactOrder,
) -> Vec<u32> {
    let mut choices: Vec<(f64, u32)> = Vec::new();
    for run in edges.chunk_by(|p, q| p.1 == q.1) {
        let best = run
            .iter()
            .map(|&(_, _, x, y, w)| base(x) + w + to_target(y))
            .fold(f64::INFINITY, f64::min);
        if best.is_finite() {
            choices.push((best, run[0].1));
        }
    }
    if order.by_route() {
        choices.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    } else if let Some(a) = edges.first().map(|e| e.0) {
        choices.sort_by_key(|&(_, b)| (order.rank(a, b, u64::from(b)), b));
    }
    choices.into_iter().map(|c| c.1).collect()
}

/// Which predicates are produced, by their interned names.
#[derive(Clone, Copy, Default)]
pub(crate) struct ElementWanted {
    pub toward: Option<Sym>,
    pub node_in: Option<Sym>,
    pub space_in: Option<Sym>,
}

impl ElementWanted {
    pub(crate) fn any(&self) -> bool {
        self.toward.is_some() || self.node_in.is_some() || self.space_in.is_some()
    }
}

/// A level's facts on demand, for one region.
pub(crate) struct ElementFacts {
    pub wanted: ElementWanted,
    pub levels: Arc<[Elements; 4]>,
    /// The level.
    pub k: usize,
    pub region: Arc<Region>,
    /// The region's elements, ascending.
    pub elements: Vec<u32>,
    /// The L0 edges between elements of the region, sorted by (A, B).
    pub cross: Vec<CrossEdge>,
    /// Distance inside the region from the robot's node, by position.
    pub from_robot: Arc<Vec<f64>>,
    /// Targets whose `Next<K>Toward` facts are stored.
    pub known_targets: FxHashSet<u32>,
    /// Nodes and spaces whose `NodeIn` and `SpaceIn` facts are stored.
    pub known_nodes: FxHashSet<u32>,
    pub known_spaces: FxHashSet<u32>,
    /// Distances to each target asked about, by position.
    pub to_target: Mutex<FxHashMap<u32, Arc<Vec<f64>>>>,
    /// How the choices of `Next<K>Toward` are ordered.
    pub order: FactOrder,
}

impl ElementFacts {
    fn lv(&self) -> &Elements {
        &self.levels[self.k]
    }

    fn element(&self, t: &Term) -> Option<u32> {
        let e = self.lv().find_sym(t.as_sym()?)?;
        self.elements.binary_search(&e).is_ok().then_some(e)
    }

    /// `Next<K>Toward(A, ·, T)` for element `a` of the region and target `t`.
    fn toward(&self, name: Sym, a: u32, t: u32, out: &mut Vec<Term>) {
        if a == t || self.known_targets.contains(&t) {
            return;
        }
        let dt = {
            let mut cache = self.to_target.lock().unwrap_or_else(|e| e.into_inner());
            cache
                .entry(t)
                .or_insert_with(|| {
                    let seeds: Vec<(u32, f64)> = self.lv().members[t as usize]
                        .iter()
                        .map(|&n| (n, 0.0))
                        .collect();
                    Arc::new(self.region.dijkstra_seeded(&seeds))
                })
                .clone()
        };
        let from = self.cross.partition_point(|c| c.0 < a);
        let to = self.cross.partition_point(|c| c.0 <= a);
        let choices = toward_choices(
            &self.cross[from..to],
            |x| self.region.get(&self.from_robot, x),
            |y| self.region.get(&dt, y),
            self.order,
        );
        let terms = &self.lv().terms;
        for b in choices {
            out.push(app(
                name,
                [
                    terms[a as usize].clone(),
                    terms[b as usize].clone(),
                    terms[t as usize].clone(),
                ],
            ));
        }
    }

    /// The element of this level space `s` is (in).
    fn element_of_space(&self, s: u32) -> u32 {
        let mut e = s;
        for up in 1..self.k {
            e = self.levels[up].parent[e as usize];
        }
        e
    }

    fn node_in(&self, name: Sym, n: u32, out: &mut Vec<Term>) {
        if !self.known_nodes.contains(&n) {
            let e = self.lv().of_node[n as usize];
            out.push(app(
                name,
                [
                    self.levels[0].terms[n as usize].clone(),
                    self.lv().terms[e as usize].clone(),
                ],
            ));
        }
    }

    fn space_in(&self, name: Sym, s: u32, out: &mut Vec<Term>) {
        if !self.known_spaces.contains(&s) {
            let e = self.element_of_space(s);
            out.push(app(
                name,
                [
                    self.levels[1].terms[s as usize].clone(),
                    self.lv().terms[e as usize].clone(),
                ],
            ));
        }
    }

    /// The predicates produced, with their arities.
    pub(crate) fn predicates(&self) -> Vec<(Sym, usize)> {
        let w = self.wanted;
        [(w.toward, 3), (w.node_in, 2), (w.space_in, 2)]
            .into_iter()
            .filter_map(|(s, n)| s.map(|s| (s, n)))
            .collect()
    }
}

impl FactSource for ElementFacts {
    fn facts_with_first(&self, name: Sym, _arity: usize, first: &Term, out: &mut Vec<Term>) {
        let w = self.wanted;
        if Some(name) == w.toward {
            if let Some(a) = self.element(first) {
                for &t in &self.elements {
                    self.toward(name, a, t, out);
                }
            }
        } else if Some(name) == w.node_in {
            if let Some(n) = first.as_sym().and_then(|s| self.levels[0].find_sym(s)) {
                self.node_in(name, n, out);
            }
        } else if Some(name) == w.space_in
            && let Some(s) = first.as_sym().and_then(|s| self.levels[1].find_sym(s))
        {
            self.space_in(name, s, out);
        }
    }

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
        if let (Some(a), Some(t)) = (self.element(first), self.element(third)) {
            self.toward(name, a, t, out);
        }
        true
    }

    fn facts_with_second(
        &self,
        name: Sym,
        _arity: usize,
        second: &Term,
        out: &mut Vec<Term>,
    ) -> bool {
        let w = self.wanted;
        if Some(name) != w.node_in && Some(name) != w.space_in {
            return false;
        }
        let Some(e) = second.as_sym().and_then(|s| self.lv().find_sym(s)) else {
            return true;
        };
        if Some(name) == w.node_in {
            for &n in &self.lv().members[e as usize] {
                self.node_in(name, n, out);
            }
        } else {
            for s in 0..self.levels[1].len() as u32 {
                if self.element_of_space(s) == e {
                    self.space_in(name, s, out);
                }
            }
        }
        true
    }

    fn all_facts(&self, name: Sym, _arity: usize, out: &mut Vec<Term>) {
        let w = self.wanted;
        if Some(name) == w.toward {
            // Target by target, as the stored facts are.
            for &t in &self.elements {
                for &a in &self.elements {
                    self.toward(name, a, t, out);
                }
            }
        } else if Some(name) == w.node_in {
            for n in 0..self.levels[0].len() as u32 {
                self.node_in(name, n, out);
            }
        } else if Some(name) == w.space_in {
            for s in 0..self.levels[1].len() as u32 {
                self.space_in(name, s, out);
            }
        }
    }
}

/// `f(args…)` for an interned functor.
fn app<const N: usize>(f: Sym, args: [Term; N]) -> Term {
    Term::App(f, ec_logic::Args::from_exact(args.into_iter()))
}
