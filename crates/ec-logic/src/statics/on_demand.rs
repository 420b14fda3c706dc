//! Facts produced when a goal first asks for them ([`FactSource`]), kept by the
//! arguments they were asked for.

use super::*;
use std::sync::{Mutex, OnceLock};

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
    /// Whether `name(args…)` is one of the source's facts, its arguments constants or
    /// integers: the answer of looking for it in [`FactSource::all_facts`], given without
    /// producing any fact. `None` if the source does not answer so (the facts by the
    /// first argument are then produced and searched).
    fn contains(&self, _name: Sym, _args: &[Term]) -> Option<bool> {
        None
    }
}

/// Lists of facts kept by a key.
pub(super) type FactLists<K> = Mutex<HashMap<K, Arc<[Term]>>>;

/// Lists of facts kept by a key, for a source that may not index them so (`None`).
pub(super) type IndexedFactLists<K> = Mutex<HashMap<K, Option<Arc<[Term]>>>>;

/// A predicate of a [`FactSource`], and the facts it has produced so far.
pub(super) struct OnDemand {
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
    pub(super) fn new(source: Arc<dyn FactSource>) -> OnDemand {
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
    pub(super) fn facts_by_first_third(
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
    pub(super) fn facts_by_first_two(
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

    /// Whether the source has the fact `name(args…)`, when it answers without producing
    /// facts ([`FactSource::contains`]).
    pub(super) fn contains(&self, name: Sym, args: &[Term]) -> Option<bool> {
        self.source.contains(name, args)
    }

    /// The facts whose second argument has key `second`, if the source indexes them so.
    pub(super) fn facts_by_second(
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
    pub(super) fn facts(
        &self,
        (name, arity): (Sym, usize),
        first: Option<(Key, &Term)>,
    ) -> Arc<[Term]> {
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
    /// Every fact of `name/arity` the source has, in order, without keeping them.
    pub(super) fn every_fact(&self, (name, arity): (Sym, usize), out: &mut Vec<Term>) {
        self.source.all_facts(name, arity, out);
    }

    pub(super) fn produced(&self) -> usize {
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
