//! The ground terms a search meets, numbered once: threat checks and loop-check keys
//! compare numbers, not terms.

use super::*;

/// Ground terms met, numbered: found from a term under the search's bindings without
/// resolving it first (a term is resolved once, when it is first met).
#[derive(Default)]
pub(super) struct GroundTerms {
    pub(super) index: hashbrown::HashTable<u32>,
    pub(super) terms: Vec<Term>,
}

impl GroundTerms {
    pub(super) fn with_capacity(n: usize) -> GroundTerms {
        GroundTerms {
            index: hashbrown::HashTable::with_capacity(n),
            terms: Vec::with_capacity(n),
        }
    }

    /// `t` under `b` as a term of a loop-check key.
    pub(super) fn key_term(&mut self, t: &Term, b: &Bindings) -> KeyTerm {
        match self.id(t, b) {
            Some(id) => KeyTerm::Ground(id),
            None => KeyTerm::Open(b.resolve(t)),
        }
    }

    /// The number of `t` under `b`, numbered if new; `None` if `t` is not ground.
    pub(super) fn id(&mut self, t: &Term, b: &Bindings) -> Option<u32> {
        use std::hash::{BuildHasher, Hasher};
        let hash_of = |t: &Term, b: &Bindings| {
            let mut h = rustc_hash::FxBuildHasher.build_hasher();
            b.hash_resolved(t, &mut h).then(|| h.finish())
        };
        let hash = hash_of(t, b)?;
        let terms = &self.terms;
        if let Some(&id) = self
            .index
            .find(hash, |&id| b.is_resolved_form(&terms[id as usize], t))
        {
            return Some(id);
        }
        let id = u32::try_from(self.terms.len()).expect("fewer than 2^32 ground terms");
        self.terms.push(b.resolve(t));
        let empty = Bindings::new();
        let terms = &self.terms;
        self.index.insert_unique(hash, id, |&i| {
            hash_of(&terms[i as usize], &empty).expect("a resolved ground term")
        });
        Some(id)
    }
}
