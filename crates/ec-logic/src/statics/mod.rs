//! Static knowledge: facts and Horn clauses with negation as failure, indexed on the
//! predicate and its first argument, and a bounded depth-first solver for them.
//!
//! Static predicates are those that do not change over time: `NextNode(n1, n2)`,
//! `EntryNode(s1, n4, s2)`, `Dist(n1, n2, 150)`. In HiPAWO they are generated from each
//! level's world model.

use crate::bindings::{Bindings, Env};
use crate::symbol::Sym;
use crate::syntax::CmpOp;
use crate::term::Term;
#[cfg(test)]
use crate::term::Var;
use crate::theory::Literal;
use rustc_hash::FxHashMap as HashMap;
use std::sync::Arc;

mod index;
mod on_demand;
mod solver;
#[cfg(test)]
mod tests;

use index::{Key, Predicate, index_key, key_of, merged};
pub use on_demand::FactSource;
use on_demand::OnDemand;

/// A static fact or rule `head <- body`, stored with local variables.
#[derive(Clone, Debug)]
pub struct StaticClause {
    /// The head atom.
    pub head: Term,
    /// Body literals: static atoms and comparisons only.
    pub body: Vec<Literal>,
    /// Number of local variables.
    pub nvars: usize,
}

/// Why a static proof stopped without an answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StaticError {
    /// Rules recursed deeper than [`StaticLimits::max_depth`].
    TooDeep(String),
    /// More than [`StaticLimits::max_steps`] resolution steps.
    TooManySteps,
    /// An integer comparison met a non-integer.
    NotAnInteger(String),
}

impl std::fmt::Display for StaticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StaticError::TooDeep(g) => write!(f, "static rules recursed too deep proving {g}"),
            StaticError::TooManySteps => f.write_str("static proof took too many steps"),
            StaticError::NotAnInteger(g) => write!(f, "comparison of non-integers in {g}"),
        }
    }
}

/// Bounds on one static proof.
#[derive(Copy, Clone, Debug)]
pub struct StaticLimits {
    /// Deepest chain of rule applications.
    pub max_depth: usize,
    /// Most resolution steps.
    pub max_steps: u64,
}

impl Default for StaticLimits {
    fn default() -> Self {
        StaticLimits {
            max_depth: 256,
            max_steps: 10_000_000,
        }
    }
}

/// Whether to look for more solutions.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Go on enumerating.
    Continue,
    /// Stop: enough solutions.
    Stop,
}

/// A run-time static goal.
#[derive(Clone, Debug)]
pub enum StaticGoal {
    /// A positive or negated atom.
    Atom(Term, bool),
    /// A comparison, possibly negated.
    Compare(CmpOp, Term, Term, bool),
}

/// The static facts and rules of a theory.
#[derive(Clone, Debug, Default)]
pub struct StaticDb {
    preds: HashMap<(Sym, usize), Predicate>,
    /// Predicates whose facts (after their stored clauses) come from a [`FactSource`].
    on_demand: HashMap<(Sym, usize), OnDemand>,
}

impl StaticDb {
    /// The predicates `roots` and those the bodies of their rules read, transitively:
    /// every predicate a proof of one of `roots` may look up.
    pub fn read_from(&self, roots: impl IntoIterator<Item = (Sym, usize)>) -> Vec<(Sym, usize)> {
        let mut seen = rustc_hash::FxHashSet::default();
        let mut out = Vec::new();
        let mut todo: Vec<(Sym, usize)> = roots.into_iter().collect();
        while let Some(p) = todo.pop() {
            if !seen.insert(p) {
                continue;
            }
            out.push(p);
            let Some(pred) = self.preds.get(&p) else {
                continue;
            };
            for clause in pred.clauses.iter().filter(|c| !c.body.is_empty()) {
                todo.extend(clause.body.iter().filter_map(Literal::static_predicate));
            }
        }
        out
    }

    /// Adds a fact or rule.
    pub fn add(&mut self, clause: StaticClause) {
        let Some((f, n)) = clause.head.functor() else {
            return;
        };
        let pred = self.preds.entry((f, n)).or_default();
        pred.by_second.take();
        pred.rules |= clause.nvars > 0 || !clause.body.is_empty();
        let id = pred.clauses.len() as u32;
        pred.by_first.insert(clause.head.args().first(), id);
        pred.clauses.push(clause);
    }

    /// Adds a ground fact.
    pub fn add_fact(&mut self, atom: Term) {
        self.add(StaticClause {
            head: atom,
            body: Vec::new(),
            nvars: 0,
        });
    }

    /// Takes the facts of `name/arity` from `source`, when a goal asks for them; they are
    /// tried after the predicate's stored clauses. Replaces an earlier source of it.
    pub fn add_source(&mut self, name: Sym, arity: usize, source: Arc<dyn FactSource>) {
        self.on_demand.insert((name, arity), OnDemand::new(source));
    }

    /// How many facts the predicates' sources have produced so far.
    pub fn produced_on_demand(&self) -> usize {
        self.on_demand.values().map(OnDemand::produced).sum()
    }

    /// Number of clauses stored, all predicates together (not those of sources).
    pub fn len(&self) -> usize {
        self.preds.values().map(|p| p.clauses.len()).sum()
    }

    /// Whether there is no clause.
    pub fn is_empty(&self) -> bool {
        self.preds.values().all(|p| p.clauses.is_empty())
    }

    /// Number of clauses of `name/arity`.
    pub fn count(&self, name: Sym, arity: usize) -> usize {
        self.preds
            .get(&(name, arity))
            .map_or(0, |p| p.clauses.len())
    }

    /// The stored facts and rules of `name/arity`, in the order they are tried.
    pub fn clauses(&self, name: Sym, arity: usize) -> &[StaticClause] {
        self.preds
            .get(&(name, arity))
            .map_or(&[], |p| &p.clauses[..])
    }

    /// Whether `name/arity` takes facts from a [`FactSource`].
    pub fn has_source(&self, name: Sym, arity: usize) -> bool {
        self.on_demand.contains_key(&(name, arity))
    }

    /// Appends every fact the source of `name/arity` has (none without a source), in the
    /// order they are tried; they are not kept, and do not count as produced.
    pub fn source_facts(&self, name: Sym, arity: usize, out: &mut Vec<Term>) {
        if let Some(s) = self.on_demand.get(&(name, arity)) {
            s.every_fact((name, arity), out);
        }
    }

    /// Every ground fact of `name/arity` (rules are not run).
    pub fn facts(&self, name: Sym, arity: usize) -> impl Iterator<Item = &Term> {
        self.preds
            .get(&(name, arity))
            .into_iter()
            .flat_map(|p| p.clauses.iter())
            .filter(|c| c.body.is_empty() && c.nvars == 0)
            .map(|c| &c.head)
    }
}

/// Evaluates a comparison. `=` unifies (bindings are left for the caller to keep or undo).
pub fn compare(op: CmpOp, l: &Term, r: &Term, b: &mut Bindings) -> Result<bool, StaticError> {
    match op {
        CmpOp::Eq => Ok(b.unify(l, r)),
        CmpOp::Ne => {
            let mark = b.mark();
            let unifies = b.unify(l, r);
            b.undo(mark);
            Ok(!unifies)
        }
        _ => {
            let (x, y) = match (b.deref(l), b.deref(r)) {
                (Term::Int(x), Term::Int(y)) => (*x, *y),
                _ => {
                    return Err(StaticError::NotAnInteger(format!(
                        "{} {op} {}",
                        b.resolve(l),
                        b.resolve(r)
                    )));
                }
            };
            Ok(match op {
                CmpOp::Lt => x < y,
                CmpOp::Le => x <= y,
                CmpOp::Gt => x > y,
                CmpOp::Ge => x >= y,
                CmpOp::Eq | CmpOp::Ne => unreachable!(),
            })
        }
    }
}
