//! The index of a predicate's stored clauses: by their first argument, and built when
//! first asked for, by their second.

use super::*;

#[derive(Clone, Debug, Default)]
pub(super) struct Predicate {
    pub(super) clauses: Vec<StaticClause>,
    /// The clauses by their first argument, kept as clauses are added.
    pub(super) by_first: ArgIndex,
    /// The same for the second argument, built at the first goal whose first argument
    /// is unbound and second is not (`NextNode(M, n4)`); dropped when a clause is added.
    pub(super) by_second: std::sync::OnceLock<ArgIndex>,
    /// Whether some clause is a rule or has variables (else: ground facts only).
    pub(super) rules: bool,
}

/// Clause indices by one argument's value (for clauses with a constant or integer there),
/// and the clauses that match any value there (a variable or compound).
#[derive(Clone, Debug, Default)]
pub(super) struct ArgIndex {
    pub(super) by_value: HashMap<Key, Vec<u32>>,
    pub(super) open: Vec<u32>,
}

impl ArgIndex {
    /// Adds clause `id`, whose argument is `arg`.
    pub(super) fn insert(&mut self, arg: Option<&Term>, id: u32) {
        match arg.and_then(key_of) {
            Some(k) if !matches!(k, Key::Functor(..)) => {
                self.by_value.entry(k).or_default().push(id)
            }
            _ => self.open.push(id),
        }
    }

    /// The clauses whose argument is `k`, ascending.
    pub(super) fn hits(&self, k: &Key) -> &[u32] {
        self.by_value.get(k).map_or(&[][..], |v| &v[..])
    }
}

impl Predicate {
    pub(super) fn second_index(&self) -> &ArgIndex {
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
pub(super) fn merged<E>(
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
pub(super) enum Key {
    Sym(Sym),
    Int(i64),
    Functor(Sym, usize),
}

pub(super) fn key_of(t: &Term) -> Option<Key> {
    match t {
        Term::Sym(s) => Some(Key::Sym(*s)),
        Term::Int(i) => Some(Key::Int(*i)),
        Term::App(f, a) => Some(Key::Functor(*f, a.len())),
        _ => None,
    }
}

/// The index key of argument `t` under `b`: a constant or an integer (compound terms and
/// variables are not indexed).
pub(super) fn index_key(t: Option<&Term>, b: &Bindings) -> Option<Key> {
    t.map(|a| b.deref(a))
        .and_then(key_of)
        .filter(|k| !matches!(k, Key::Functor(..)))
}
