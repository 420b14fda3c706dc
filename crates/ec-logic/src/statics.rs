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
use std::sync::{Arc, Mutex, OnceLock};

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

#[derive(Clone, Debug, Default)]
struct Predicate {
    clauses: Vec<StaticClause>,
    /// The clauses by their first argument, kept as clauses are added.
    by_first: ArgIndex,
    /// The same for the second argument, built at the first goal whose first argument
    /// is unbound and second is not (`NextNode(M, n4)`); dropped when a clause is added.
    by_second: std::sync::OnceLock<ArgIndex>,
    /// Whether some clause is a rule or has variables (else: ground facts only).
    rules: bool,
}

/// Clause indices by one argument's value (for clauses with a constant or integer there),
/// and the clauses that match any value there (a variable or compound).
#[derive(Clone, Debug, Default)]
struct ArgIndex {
    by_value: HashMap<Key, Vec<u32>>,
    open: Vec<u32>,
}

impl ArgIndex {
    /// Adds clause `id`, whose argument is `arg`.
    fn insert(&mut self, arg: Option<&Term>, id: u32) {
        match arg.and_then(key_of) {
            Some(k) if !matches!(k, Key::Functor(..)) => {
                self.by_value.entry(k).or_default().push(id)
            }
            _ => self.open.push(id),
        }
    }

    /// The clauses whose argument is `k`, ascending.
    fn hits(&self, k: &Key) -> &[u32] {
        self.by_value.get(k).map_or(&[][..], |v| &v[..])
    }
}

impl Predicate {
    fn second_index(&self) -> &ArgIndex {
        self.by_second.get_or_init(|| {
            let mut index = ArgIndex::default();
            for (id, c) in self.clauses.iter().enumerate() {
                index.insert(c.head.args().get(1), id as u32);
            }
            index
        })
    }
}

/// Calls `f` on the union of two ascending lists of clause indices, in ascending order
/// (clause order), until it stops.
fn merged<E>(
    hits: &[u32],
    open: &[u32],
    mut f: impl FnMut(u32) -> Result<Flow, E>,
) -> Result<Flow, E> {
    let (mut i, mut j) = (0, 0);
    while i < hits.len() || j < open.len() {
        let id = if j >= open.len() || (i < hits.len() && hits[i] < open[j]) {
            i += 1;
            hits[i - 1]
        } else {
            j += 1;
            open[j - 1]
        };
        if f(id)? == Flow::Stop {
            return Ok(Flow::Stop);
        }
    }
    Ok(Flow::Continue)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Key {
    Sym(Sym),
    Int(i64),
    Functor(Sym, usize),
}

fn key_of(t: &Term) -> Option<Key> {
    match t {
        Term::Sym(s) => Some(Key::Sym(*s)),
        Term::Int(i) => Some(Key::Int(*i)),
        Term::App(f, a) => Some(Key::Functor(*f, a.len())),
        _ => None,
    }
}

/// The index key of argument `t` under `b`: a constant or an integer (compound terms and
/// variables are not indexed).
fn index_key(t: Option<&Term>, b: &Bindings) -> Option<Key> {
    t.map(|a| b.deref(a))
        .and_then(key_of)
        .filter(|k| !matches!(k, Key::Functor(..)))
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

/// Ground facts of static predicates produced when a goal first asks for them, by the
/// value of their first argument, instead of all stored up front: a building's `Rotation`
/// facts at the few nodes a plan passes, out of every node of the region.
///
/// The answers must be those of storing [`FactSource::all_facts`] as facts: for every
/// value `v`, `facts_with_first(v)` is the sub-list of `all_facts` whose first argument
/// is `v`, in the same order.
pub trait FactSource: Send + Sync {
    /// Appends the facts of `name/arity` whose first argument is `first` (a constant or
    /// an integer), in the order they are to be tried.
    fn facts_with_first(&self, name: Sym, arity: usize, first: &Term, out: &mut Vec<Term>);
    /// Appends every fact of `name/arity`, in the order they are to be tried (for goals
    /// whose first argument is unbound or compound).
    fn all_facts(&self, name: Sym, arity: usize, out: &mut Vec<Term>);
    /// Appends the facts of `name/arity` whose second argument is `second` (a constant or
    /// an integer): the sub-list of [`FactSource::all_facts`] with that second argument,
    /// in its order. Returns `false`, appending nothing, if the source does not index
    /// that predicate so (goals whose first argument is unbound then scan all facts).
    fn facts_with_second(
        &self,
        _name: Sym,
        _arity: usize,
        _second: &Term,
        _out: &mut Vec<Term>,
    ) -> bool {
        false
    }
    /// Appends the facts of `name/arity` whose first two arguments are `first` and
    /// `second` (constants or integers): the sub-list of
    /// [`FactSource::facts_with_first`] with that second argument, in its order. Returns
    /// `false`, appending nothing, if the source does not index that predicate so (the
    /// list by the first argument is then filtered).
    fn facts_with_first_two(
        &self,
        _name: Sym,
        _arity: usize,
        _first: &Term,
        _second: &Term,
        _out: &mut Vec<Term>,
    ) -> bool {
        false
    }
    /// Appends the facts of `name/arity` whose first and third arguments are `first` and
    /// `third` (constants or integers): the sub-list of [`FactSource::facts_with_first`]
    /// with that third argument, in its order (`NextNodeToward(n4, B, n9)`: the moves from
    /// n4 toward n9). Returns `false`, appending nothing, if the source does not index
    /// that predicate so (the list by the first argument is then filtered).
    fn facts_with_first_and_third(
        &self,
        _name: Sym,
        _arity: usize,
        _first: &Term,
        _third: &Term,
        _out: &mut Vec<Term>,
    ) -> bool {
        false
    }
}

/// Lists of facts kept by a key.
type FactLists<K> = Mutex<HashMap<K, Arc<[Term]>>>;

/// Lists of facts kept by a key, for a source that may not index them so (`None`).
type IndexedFactLists<K> = Mutex<HashMap<K, Option<Arc<[Term]>>>>;

/// A predicate of a [`FactSource`], and the facts it has produced so far.
struct OnDemand {
    source: Arc<dyn FactSource>,
    by_first: FactLists<Key>,
    /// By the second argument, for sources that index it (`None`: one that does not).
    by_second: IndexedFactLists<Key>,
    /// By the first two arguments: the sub-lists of `by_first` (`Rotation(n4, 90, …)`,
    /// `Dist(n4, n5, …)` match a few of a node's facts).
    by_first_two: FactLists<(Key, Key)>,
    /// How many of those the source produced (the others are copies from `by_first`).
    produced_by_first_two: std::sync::atomic::AtomicUsize,
    /// By the first and third arguments, for sources that index them so (`None`: one
    /// that does not).
    by_first_third: IndexedFactLists<(Key, Key)>,
    all: OnceLock<Arc<[Term]>>,
}

impl OnDemand {
    fn new(source: Arc<dyn FactSource>) -> OnDemand {
        OnDemand {
            source,
            by_first: Mutex::default(),
            by_second: Mutex::default(),
            by_first_two: Mutex::default(),
            produced_by_first_two: Default::default(),
            by_first_third: Mutex::default(),
            all: OnceLock::new(),
        }
    }

    /// The facts whose first and third arguments have keys `keys`, if the source indexes
    /// them so.
    fn facts_by_first_third(
        &self,
        (name, arity): (Sym, usize),
        keys: (Key, Key),
        (first, third): (&Term, &Term),
    ) -> Option<Arc<[Term]>> {
        let lock = || {
            self.by_first_third
                .lock()
                .unwrap_or_else(|e| e.into_inner())
        };
        if let Some(facts) = lock().get(&keys) {
            return facts.clone();
        }
        let mut out = Vec::new();
        let facts = self
            .source
            .facts_with_first_and_third(name, arity, first, third, &mut out)
            .then(|| Arc::<[Term]>::from(out));
        lock().insert(keys, facts.clone());
        facts
    }

    /// The facts whose first two arguments have keys `keys` (the terms `first`, `second`): those
    /// of [`OnDemand::facts`] for the first, in their order, with that second — from the
    /// source if it indexes them so.
    fn facts_by_first_two(
        &self,
        predicate: (Sym, usize),
        keys: (Key, Key),
        (first, second): (&Term, &Term),
    ) -> Arc<[Term]> {
        let lock = || self.by_first_two.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(facts) = lock().get(&keys) {
            return facts.clone();
        }
        let mut out = Vec::new();
        let facts: Arc<[Term]> =
            if self
                .source
                .facts_with_first_two(predicate.0, predicate.1, first, second, &mut out)
            {
                self.produced_by_first_two
                    .fetch_add(out.len(), std::sync::atomic::Ordering::Relaxed);
                out.into()
            } else {
                self.facts(predicate, Some((keys.0, first)))
                    .iter()
                    .filter(|f| f.args().get(1).and_then(key_of) == Some(keys.1))
                    .cloned()
                    .collect()
            };
        lock().insert(keys, facts.clone());
        facts
    }

    /// The facts whose second argument has key `second`, if the source indexes them so.
    fn facts_by_second(
        &self,
        (name, arity): (Sym, usize),
        (key, term): (Key, &Term),
    ) -> Option<Arc<[Term]>> {
        let lock = || self.by_second.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(facts) = lock().get(&key) {
            return facts.clone();
        }
        let mut out = Vec::new();
        let facts = self
            .source
            .facts_with_second(name, arity, term, &mut out)
            .then(|| Arc::<[Term]>::from(out));
        lock().insert(key, facts.clone());
        facts
    }

    /// The facts whose first argument has key `first` (all of them for `None`).
    fn facts(&self, (name, arity): (Sym, usize), first: Option<(Key, &Term)>) -> Arc<[Term]> {
        let Some((key, term)) = first else {
            return self
                .all
                .get_or_init(|| {
                    let mut out = Vec::new();
                    self.source.all_facts(name, arity, &mut out);
                    out.into()
                })
                .clone();
        };
        let lock = || self.by_first.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(facts) = lock().get(&key) {
            return facts.clone();
        }
        let mut out = Vec::new();
        self.source.facts_with_first(name, arity, term, &mut out);
        let facts: Arc<[Term]> = out.into();
        lock().insert(key, facts.clone());
        facts
    }

    /// How many facts the source has produced (counting the lists by first, by second
    /// and by first two arguments and the whole list separately).
    fn produced(&self) -> usize {
        let by_first: usize = self
            .by_first
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .values()
            .map(|f| f.len())
            .sum();
        let by_second: usize = self
            .by_second
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .values()
            .map(|f| f.as_ref().map_or(0, |f| f.len()))
            .sum();
        let by_first_third: usize = self
            .by_first_third
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .values()
            .map(|f| f.as_ref().map_or(0, |f| f.len()))
            .sum();
        by_first
            + by_second
            + by_first_third
            + self
                .produced_by_first_two
                .load(std::sync::atomic::Ordering::Relaxed)
            + self.all.get().map_or(0, |f| f.len())
    }
}

impl Clone for OnDemand {
    fn clone(&self) -> OnDemand {
        let by_first = self
            .by_first
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let by_second = self
            .by_second
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let by_first_two = self
            .by_first_two
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let by_first_third = self
            .by_first_third
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        OnDemand {
            by_first_third: Mutex::new(by_first_third),
            source: self.source.clone(),
            by_first: Mutex::new(by_first),
            by_second: Mutex::new(by_second),
            by_first_two: Mutex::new(by_first_two),
            produced_by_first_two: self
                .produced_by_first_two
                .load(std::sync::atomic::Ordering::Relaxed)
                .into(),
            all: self.all.clone(),
        }
    }
}

impl std::fmt::Debug for OnDemand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "OnDemand({} produced)", self.produced())
    }
}

/// The static facts and rules of a theory.
#[derive(Clone, Debug, Default)]
pub struct StaticDb {
    preds: HashMap<(Sym, usize), Predicate>,
    /// Predicates whose facts (after their stored clauses) come from a [`FactSource`].
    on_demand: HashMap<(Sym, usize), OnDemand>,
}

struct Cont<'a> {
    goals: &'a [StaticGoal],
    next: Option<&'a Cont<'a>>,
}

impl StaticDb {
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

    /// Every ground fact of `name/arity` (rules are not run).
    pub fn facts(&self, name: Sym, arity: usize) -> impl Iterator<Item = &Term> {
        self.preds
            .get(&(name, arity))
            .into_iter()
            .flat_map(|p| p.clauses.iter())
            .filter(|c| c.body.is_empty() && c.nvars == 0)
            .map(|c| &c.head)
    }

    /// Proves the conjunction `goals`, calling `on_solution` with the bindings of each
    /// solution in clause order. Bindings made are undone before returning. Returns
    /// [`Flow::Stop`] if `on_solution` asked to stop. `steps` counts resolution steps.
    pub fn solve(
        &self,
        goals: &[StaticGoal],
        b: &mut Bindings,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Result<Flow, StaticError> {
        if let [StaticGoal::Atom(atom, true)] = goals
            && let Some(flow) = self.solve_facts(atom, b, limits, steps, on_solution)
        {
            return flow;
        }
        let cont = Cont { goals, next: None };
        let mark = b.mark();
        let r = self.solve_cont(&cont, b, 0, limits, steps, on_solution);
        b.undo(mark);
        r
    }

    /// [`StaticDb::solve`] of one atom whose predicate has ground facts only (no rule, no
    /// [`FactSource`]): its matching facts in clause order, each unified in turn; `None`
    /// for any other predicate. The same solutions and steps as the general proof.
    fn solve_facts(
        &self,
        atom: &Term,
        b: &mut Bindings,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Option<Result<Flow, StaticError>> {
        let atom = b.deref(atom);
        let key = atom.functor()?;
        let pred = self.preds.get(&key)?;
        if pred.rules || self.on_demand.contains_key(&key) {
            return None;
        }
        *steps += 1;
        if *steps > limits.max_steps {
            return Some(Err(StaticError::TooManySteps));
        }
        let atom = atom.clone();
        let mut try_fact = |id: u32, b: &mut Bindings| {
            let mark = b.mark();
            let flow = if b.unify_ground(&pred.clauses[id as usize].head, &atom) {
                on_solution(b)
            } else {
                Flow::Continue
            };
            b.undo(mark);
            flow
        };
        let first = index_key(atom.args().first(), b);
        Some(match first {
            Some(k) => merged(pred.by_first.hits(&k), &pred.by_first.open, |id| {
                Ok(try_fact(id, b))
            }),
            None => {
                let all = 0..pred.clauses.len() as u32;
                let stopped = all.into_iter().any(|id| try_fact(id, b) == Flow::Stop);
                Ok(if stopped { Flow::Stop } else { Flow::Continue })
            }
        })
    }

    /// Whether the stored atom `pat`, its local variables set in `env`, is a fact — when
    /// that can be answered by looking it up: the atom is ground under `b` and its
    /// predicate has ground facts only (no rule, no [`FactSource`]). `None` otherwise:
    /// ask [`StaticDb::solve`]. One look-up is one resolution step of `solve`'s; the
    /// caller counts it.
    pub fn ground_fact(&self, pat: &Term, env: &Env, b: &Bindings) -> Option<bool> {
        /// Whether the ground `fact` is `pat` under `env` and `b` (`false` where `pat` is
        /// not ground there: a fact is ground).
        fn is_instance(fact: &Term, pat: &Term, env: &Env, b: &Bindings) -> bool {
            match pat {
                Term::Var(v) => env.get(*v).is_some_and(|t| match fact {
                    Term::App(..) => b.is_resolved_form(fact, t),
                    atomic => b.deref(t) == atomic,
                }),
                Term::App(f, pargs) => match fact {
                    Term::App(g, fargs) => {
                        f == g
                            && pargs.len() == fargs.len()
                            && fargs
                                .iter()
                                .zip(pargs.iter())
                                .all(|(x, p)| is_instance(x, p, env, b))
                    }
                    _ => false,
                },
                atomic => fact == atomic,
            }
        }
        let key = pat.functor()?;
        if !self.on_demand.is_empty() && self.on_demand.contains_key(&key) {
            return None;
        }
        let Some(pred) = self.preds.get(&key) else {
            return b.is_ground_instance(pat, env).then_some(false);
        };
        if pred.rules {
            return None;
        }
        let first = match pat.args().first() {
            Some(Term::Var(v)) => env.get(*v).and_then(|t| index_key(Some(t), b)),
            stored => index_key(stored, b),
        };
        let holds = |id: &u32| is_instance(&pred.clauses[*id as usize].head, pat, env, b);
        match first {
            // A fact that matches makes the atom ground; none that does, and the atom is
            // a fact only if it is ground (else it is for `solve` to enumerate).
            Some(k) => {
                if pred.by_first.hits(&k).iter().any(holds) || pred.by_first.open.iter().any(holds)
                {
                    Some(true)
                } else {
                    b.is_ground_instance(pat, env).then_some(false)
                }
            }
            None if !b.is_ground_instance(pat, env) => None,
            None => Some(
                pred.clauses
                    .iter()
                    .any(|c| is_instance(&c.head, pat, env, b)),
            ),
        }
    }

    /// Whether the conjunction has a solution. Bindings are undone.
    pub fn provable(
        &self,
        goals: &[StaticGoal],
        b: &mut Bindings,
        limits: StaticLimits,
        steps: &mut u64,
    ) -> Result<bool, StaticError> {
        let mut found = false;
        self.solve(goals, b, limits, steps, &mut |_| {
            found = true;
            Flow::Stop
        })?;
        Ok(found)
    }

    fn solve_cont(
        &self,
        cont: &Cont<'_>,
        b: &mut Bindings,
        depth: usize,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Result<Flow, StaticError> {
        let Some((goal, rest)) = cont.goals.split_first() else {
            return match cont.next {
                Some(next) => self.solve_cont(next, b, depth, limits, steps, on_solution),
                None => Ok(on_solution(b)),
            };
        };
        let rest = Cont {
            goals: rest,
            next: cont.next,
        };
        *steps += 1;
        if *steps > limits.max_steps {
            return Err(StaticError::TooManySteps);
        }
        match goal {
            StaticGoal::Compare(op, l, r, positive) => {
                let mark = b.mark();
                let holds = compare(*op, l, r, b)?;
                let ok = holds == *positive;
                if !*positive || *op != CmpOp::Eq {
                    b.undo(mark);
                }
                if ok {
                    let flow = self.solve_cont(&rest, b, depth, limits, steps, on_solution);
                    b.undo(mark);
                    return flow;
                }
                b.undo(mark);
                Ok(Flow::Continue)
            }
            StaticGoal::Atom(atom, false) => {
                let one = [StaticGoal::Atom(atom.clone(), true)];
                if self.provable_at(&one, b, depth + 1, limits, steps)? {
                    Ok(Flow::Continue)
                } else {
                    self.solve_cont(&rest, b, depth, limits, steps, on_solution)
                }
            }
            StaticGoal::Atom(atom, true) => {
                if depth > limits.max_depth {
                    return Err(StaticError::TooDeep(b.resolve(atom).to_string()));
                }
                let atom = b.deref(atom).clone();
                let Some((f, n)) = atom.functor() else {
                    return Ok(Flow::Continue);
                };
                let pred = self.preds.get(&(f, n));
                let on_demand = self.on_demand.get(&(f, n));
                if pred.is_none() && on_demand.is_none() {
                    return Ok(Flow::Continue);
                }
                let first = atom.args().first().map(|a| b.deref(a).clone());
                let first_key = index_key(first.as_ref(), b);
                if let Some(pred) = pred {
                    let flow = self.try_stored(
                        pred,
                        &atom,
                        first_key,
                        &rest,
                        b,
                        depth,
                        limits,
                        steps,
                        on_solution,
                    )?;
                    if flow == Flow::Stop {
                        return Ok(Flow::Stop);
                    }
                }
                let Some(on_demand) = on_demand else {
                    return Ok(Flow::Continue);
                };
                let second = atom.args().get(1).map(|a| b.deref(a).clone());
                let second_key = index_key(second.as_ref(), b);
                let third = atom.args().get(2).map(|a| b.deref(a).clone());
                let third_key = index_key(third.as_ref(), b);
                let facts = match (first_key, second_key, &first, &second) {
                    (Some(k1), Some(k2), Some(first), Some(second)) => {
                        on_demand.facts_by_first_two((f, n), (k1, k2), (first, second))
                    }
                    (Some(k1), None, Some(first_t), _)
                        if let (Some(k3), Some(third)) = (third_key, &third)
                            && let Some(facts) = on_demand.facts_by_first_third(
                                (f, n),
                                (k1, k3),
                                (first_t, third),
                            ) =>
                    {
                        facts
                    }
                    (None, Some(k2), _, _) => second
                        .as_ref()
                        .and_then(|second| on_demand.facts_by_second((f, n), (k2, second)))
                        .unwrap_or_else(|| on_demand.facts((f, n), None)),
                    _ => on_demand.facts((f, n), first_key.zip(first.as_ref())),
                };
                for fact in facts.iter() {
                    let mark = b.mark();
                    if b.unify_ground(fact, &atom) {
                        let flow = self.solve_cont(&rest, b, depth, limits, steps, on_solution);
                        b.undo(mark);
                        if flow? == Flow::Stop {
                            return Ok(Flow::Stop);
                        }
                    } else {
                        b.undo(mark);
                    }
                }
                Ok(Flow::Continue)
            }
        }
    }

    /// Tries the stored clauses of `pred` on `atom` (its first argument's key
    /// `first_key`), in clause order, each solution continued with `rest`.
    #[allow(clippy::too_many_arguments)]
    fn try_stored(
        &self,
        pred: &Predicate,
        atom: &Term,
        first_key: Option<Key>,
        rest: &Cont<'_>,
        b: &mut Bindings,
        depth: usize,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Result<Flow, StaticError> {
        let mut env = Env::default();
        let mut try_clause = |id: u32, b: &mut Bindings, steps: &mut u64| {
            let clause = &pred.clauses[id as usize];
            let mark = b.mark();
            let unified = if clause.nvars == 0 {
                b.unify_ground(&clause.head, atom)
            } else {
                env.reset(clause.nvars);
                b.unify_pattern(&clause.head, &mut env, atom)
            };
            if !unified {
                b.undo(mark);
                return Ok(Flow::Continue);
            }
            let flow = if clause.body.is_empty() {
                self.solve_cont(rest, b, depth, limits, steps, on_solution)
            } else {
                let body: Vec<StaticGoal> = clause
                    .body
                    .iter()
                    .map(|l| l.to_static_goal(b, &mut env))
                    .collect();
                let inner = Cont {
                    goals: &body,
                    next: Some(rest),
                };
                self.solve_cont(&inner, b, depth + 1, limits, steps, on_solution)
            };
            b.undo(mark);
            flow
        };
        let second_key = match first_key {
            None if pred.clauses.len() > 8 => index_key(atom.args().get(1), b),
            _ => None,
        };
        let index = match (first_key, second_key) {
            (Some(k), _) => Some((&pred.by_first, k)),
            (None, Some(k)) => Some((pred.second_index(), k)),
            (None, None) => None,
        };
        if let Some((index, k)) = index {
            merged(index.hits(&k), &index.open, |id| try_clause(id, b, steps))
        } else {
            for id in 0..pred.clauses.len() as u32 {
                if try_clause(id, b, steps)? == Flow::Stop {
                    return Ok(Flow::Stop);
                }
            }
            Ok(Flow::Continue)
        }
    }

    fn provable_at(
        &self,
        goals: &[StaticGoal],
        b: &mut Bindings,
        depth: usize,
        limits: StaticLimits,
        steps: &mut u64,
    ) -> Result<bool, StaticError> {
        let mark = b.mark();
        let mut found = false;
        let cont = Cont { goals, next: None };
        let r = self.solve_cont(&cont, b, depth, limits, steps, &mut |_| {
            found = true;
            Flow::Stop
        });
        b.undo(mark);
        r.map(|_| found)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(f: &str, a: &str, b: &str) -> Term {
        Term::app(f, [Term::sym(a), Term::sym(b)])
    }

    /// The values of `X` in the solutions of `P(X, second)`, in the order given.
    fn firsts(db: &StaticDb, second: &str) -> (Vec<String>, u64) {
        let mut b = Bindings::new();
        let x = b.fresh();
        let goal = [StaticGoal::Atom(
            Term::app("P", [x.clone(), Term::sym(second)]),
            true,
        )];
        let (mut out, mut steps) = (Vec::new(), 0);
        db.solve(
            &goal,
            &mut b,
            StaticLimits::default(),
            &mut steps,
            &mut |b| {
                out.push(b.resolve(&x).to_string());
                Flow::Continue
            },
        )
        .unwrap();
        (out, steps)
    }

    #[test]
    fn second_argument_index_keeps_clause_order() {
        let mut db = StaticDb::default();
        for i in 0..20 {
            db.add_fact(fact(
                "P",
                &format!("a{i}"),
                if i % 3 == 0 { "x" } else { "y" },
            ));
        }
        // A rule whose second argument is a variable matches any value there.
        db.add(StaticClause {
            head: Term::app("P", [Term::sym("r"), Term::Var(Var(0))]),
            body: Vec::new(),
            nvars: 1,
        });
        db.add_fact(fact("P", "last", "x"));
        let (found, steps) = firsts(&db, "x");
        let want: Vec<String> = (0..20)
            .filter(|i| i % 3 == 0)
            .map(|i| format!("a{i}"))
            .chain(["r".to_string(), "last".to_string()])
            .collect();
        assert_eq!((found, steps), (want, 1));
        // The query went through the index, which a new clause drops.
        let pred = |db: &StaticDb| db.preds[&(Sym::new("P"), 2)].by_second.get().is_some();
        assert!(pred(&db));
        // A clause added after the index was built is found too.
        db.add_fact(fact("P", "later", "x"));
        assert!(!pred(&db));
        assert_eq!(firsts(&db, "x").0.last().map(String::as_str), Some("later"));
    }

    /// `P(aI, bJ)` for I in 0..4, J in 0..3, produced on demand; counts its calls.
    struct Grid(std::sync::atomic::AtomicUsize);

    impl FactSource for Grid {
        fn facts_with_first(&self, name: Sym, _: usize, first: &Term, out: &mut Vec<Term>) {
            self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let mut all = Vec::new();
            self.all_facts(name, 2, &mut all);
            out.extend(all.into_iter().filter(|f| f.args()[0] == *first));
        }
        fn all_facts(&self, _: Sym, _: usize, out: &mut Vec<Term>) {
            for j in 0..3 {
                for i in 0..4 {
                    out.push(fact("P", &format!("a{i}"), &format!("b{j}")));
                }
            }
        }
    }

    /// The solutions of `P(first, second)` (a variable for `None`), as text, in order.
    fn answers(db: &StaticDb, first: Option<&str>, second: Option<&str>) -> Vec<String> {
        let mut b = Bindings::new();
        let (x, y) = (b.fresh(), b.fresh());
        let arg = |v: Option<&str>, var: &Term| v.map_or(var.clone(), Term::sym);
        let atom = Term::app("P", [arg(first, &x), arg(second, &y)]);
        let goal = [StaticGoal::Atom(atom.clone(), true)];
        let mut out = Vec::new();
        db.solve(&goal, &mut b, StaticLimits::default(), &mut 0, &mut |b| {
            out.push(b.resolve(&atom).to_string());
            Flow::Continue
        })
        .unwrap();
        out
    }

    #[test]
    fn facts_on_demand_answer_as_stored_facts_do() {
        let source = Arc::new(Grid(Default::default()));
        let mut lazy = StaticDb::default();
        let mut eager = StaticDb::default();
        // A stored clause of the same predicate comes first in both.
        for db in [&mut lazy, &mut eager] {
            db.add_fact(fact("P", "a1", "first"));
        }
        lazy.add_source(Sym::new("P"), 2, source.clone());
        let mut all = Vec::new();
        source.all_facts(Sym::new("P"), 2, &mut all);
        for f in all {
            eager.add_fact(f);
        }
        for first in [None, Some("a0"), Some("a1"), Some("a9")] {
            for second in [None, Some("b2"), Some("first")] {
                assert_eq!(
                    answers(&lazy, first, second),
                    answers(&eager, first, second),
                    "P({first:?}, {second:?})"
                );
            }
        }
        assert_eq!(
            answers(&lazy, Some("a1"), None)[..2],
            ["P(a1, first)", "P(a1, b0)"]
        );
        // Each first argument asked of the source once (a0, a1, a9), then kept; the
        // whole list once.
        assert_eq!(source.0.load(std::sync::atomic::Ordering::Relaxed), 3);
        assert_eq!(lazy.produced_on_demand(), 3 + 3 + 12);
        assert_eq!(lazy.clone().produced_on_demand(), 18);
    }

    #[test]
    fn ground_fact_answers_as_a_proof_does_and_only_for_fact_tables() {
        let mut db = StaticDb::default();
        for (a, b) in [("n1", "n2"), ("n2", "n3"), ("n2", "n1")] {
            db.add_fact(fact("Next", a, b));
        }
        // A compound first argument is not indexed: the fact is found by a scan.
        db.add_fact(Term::app(
            "In",
            [Term::app("box", [Term::sym("a")]), Term::sym("r1")],
        ));
        db.add(StaticClause {
            head: Term::app("Near", [Term::Var(Var(0)), Term::Var(Var(1))]),
            body: vec![Literal::Static {
                atom: Term::app("Next", [Term::Var(Var(0)), Term::Var(Var(1))]),
                positive: true,
            }],
            nvars: 2,
        });
        // The stored atom `P(X, Y)`, X and Y set to run-time terms: one a bound variable.
        let mut b = Bindings::new();
        let v = b.fresh();
        let pat = |p: &str| Term::app(p, [Term::Var(Var(0)), Term::Var(Var(1))]);
        let env_of = |b: &mut Bindings, x: Term, y: &str| {
            let mut env = Env::new(2);
            assert!(b.unify(&v, &x));
            env.set(Var(0), v.clone());
            env.set(Var(1), Term::sym(y));
            env
        };
        let proved = |db: &StaticDb, b: &mut Bindings, atom: Term| {
            db.provable(
                &[StaticGoal::Atom(atom, true)],
                b,
                StaticLimits::default(),
                &mut 0,
            )
            .unwrap()
        };
        for (x, y) in [("n1", "n2"), ("n2", "n1"), ("n1", "n3"), ("n9", "n2")] {
            let m = b.mark();
            let env = env_of(&mut b, Term::sym(x), y);
            let want = proved(&db, &mut b, fact("Next", x, y));
            assert_eq!(
                db.ground_fact(&pat("Next"), &env, &b),
                Some(want),
                "{x} {y}"
            );
            // A rule's predicate is proved, not looked up.
            assert_eq!(db.ground_fact(&pat("Near"), &env, &b), None);
            // An undeclared predicate has no fact.
            assert_eq!(db.ground_fact(&pat("Far"), &env, &b), Some(false));
            b.undo(m);
        }
        let boxed = Term::app("box", [Term::sym("a")]);
        let env = env_of(&mut b, boxed, "r1");
        assert_eq!(db.ground_fact(&pat("In"), &env, &b), Some(true));
        // Not ground: an unset or unbound variable.
        let mut open = Env::new(2);
        open.set(Var(0), b.fresh());
        open.set(Var(1), Term::sym("n2"));
        assert_eq!(db.ground_fact(&pat("Next"), &open, &b), None);
        assert_eq!(db.ground_fact(&pat("Next"), &Env::new(2), &b), None);
        // The first argument ground, the second not: some facts are about it, none
        // matches, and still it is not a fact's look-up.
        for second in [Some(b.fresh()), None] {
            let mut half = Env::new(2);
            half.set(Var(0), Term::sym("n2"));
            if let Some(t) = second {
                half.set(Var(1), t);
            }
            assert_eq!(db.ground_fact(&pat("Next"), &half, &b), None);
        }
        // A predicate with a source is asked of it.
        db.add_source(
            Sym::new("Next"),
            2,
            Arc::new(Grid(std::sync::atomic::AtomicUsize::new(0))),
        );
        let mut env = Env::new(2);
        env.set(Var(0), Term::sym("n1"));
        env.set(Var(1), Term::sym("n2"));
        assert_eq!(db.ground_fact(&pat("Next"), &env, &b), None);
    }

    #[test]
    fn a_fact_table_is_enumerated_as_the_general_proof_enumerates_it() {
        let mut db = StaticDb::default();
        for (a, b) in [("n1", "n2"), ("n2", "n3"), ("n2", "n1"), ("n3", "n2")] {
            db.add_fact(fact("Next", a, b));
        }
        db.add_fact(Term::app(
            "Next",
            [Term::app("box", [Term::sym("a")]), Term::sym("n1")],
        ));
        // Each pattern alone (the fact-table path) and followed by `1 = 1` (the general
        // proof, which counts one more step per solution for the comparison).
        let run = |first: Option<Term>, second: Option<&str>, general: bool| {
            let mut b = Bindings::new();
            let (x, y) = (b.fresh(), b.fresh());
            let atom = Term::app("Next", [first.unwrap_or(x), second.map_or(y, Term::sym)]);
            let mut goals = vec![StaticGoal::Atom(atom.clone(), true)];
            if general {
                goals.push(StaticGoal::Compare(
                    CmpOp::Eq,
                    Term::Int(1),
                    Term::Int(1),
                    true,
                ));
            }
            let (mut out, mut steps) = (Vec::new(), 0);
            db.solve(
                &goals,
                &mut b,
                StaticLimits::default(),
                &mut steps,
                &mut |b| {
                    out.push(b.resolve(&atom).to_string());
                    Flow::Continue
                },
            )
            .unwrap();
            assert_eq!(b.len(), 2, "bindings undone");
            (out, steps)
        };
        let boxed = Term::app("box", [Term::sym("a")]);
        for first in [
            None,
            Some(Term::sym("n2")),
            Some(Term::sym("n9")),
            Some(boxed),
        ] {
            for second in [None, Some("n1")] {
                let (fast, fast_steps) = run(first.clone(), second, false);
                let (slow, slow_steps) = run(first.clone(), second, true);
                assert_eq!(fast, slow, "Next({first:?}, {second:?})");
                assert_eq!(fast_steps + slow.len() as u64, slow_steps);
            }
        }
        assert_eq!(
            run(Some(Term::sym("n2")), None, false).0,
            ["Next(n2, n3)", "Next(n2, n1)"]
        );
    }
}
