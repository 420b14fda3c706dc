//! Interned names: constants, functors, predicates.
//!
//! Every name in a domain theory is interned once, so that comparing two names is
//! comparing two integers. The table is global to the process and only grows; a
//! planner's vocabulary is small and fixed, so nothing is ever freed.

use std::fmt;
use std::hash::BuildHasher;
use std::sync::{OnceLock, RwLock};

/// An interned name.
#[derive(Copy, Clone, PartialEq, Eq, Hash)]
pub struct Sym(u32);

struct Interner {
    /// The names' numbers, by name (the table holds numbers only: the names are in
    /// `names`).
    ids: hashbrown::HashTable<u32>,
    names: Vec<&'static str>,
}

fn name_hash(name: &str) -> u64 {
    rustc_hash::FxBuildHasher.hash_one(name)
}

impl Interner {
    /// The number of `name`, if interned.
    fn get(&self, name: &str) -> Option<u32> {
        self.ids
            .find(name_hash(name), |&id| self.names[id as usize] == name)
            .copied()
    }

    /// The number of `name`, interning it (its text `leaked`, kept forever) if new.
    fn intern(&mut self, leaked: &'static str) -> u32 {
        let hash = name_hash(leaked);
        let names = &self.names;
        if let Some(&id) = self.ids.find(hash, |&id| names[id as usize] == leaked) {
            return id;
        }
        let id = u32::try_from(self.names.len()).expect("more than 2^32 distinct names");
        self.names.push(leaked);
        let names = &self.names;
        self.ids
            .insert_unique(hash, id, |&i| name_hash(names[i as usize]));
        id
    }
}

fn interner() -> &'static RwLock<Interner> {
    static TABLE: OnceLock<RwLock<Interner>> = OnceLock::new();
    TABLE.get_or_init(|| {
        RwLock::new(Interner {
            ids: hashbrown::HashTable::new(),
            names: Vec::new(),
        })
    })
}

impl Sym {
    /// The symbol for `name`, interning it on first use.
    pub fn new(name: &str) -> Sym {
        if let Some(id) = interner()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(name)
        {
            return Sym(id);
        }
        let mut table = interner().write().unwrap_or_else(|e| e.into_inner());
        if let Some(id) = table.get(name) {
            return Sym(id);
        }
        let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
        Sym(table.intern(leaked))
    }

    /// The symbols for `names`, in order, interning those not yet interned: the same as
    /// [`Sym::new`] on each, under one lock, with the new names' text kept in one block
    /// (a world model's hundred thousand node names).
    pub fn new_all<'a>(names: impl IntoIterator<Item = &'a str>) -> Vec<Sym> {
        let names: Vec<&str> = names.into_iter().collect();
        let mut table = interner().write().unwrap_or_else(|e| e.into_inner());
        let known: Vec<Option<u32>> = names.iter().map(|n| table.get(n)).collect();
        let mut text = String::new();
        for (n, k) in names.iter().zip(&known) {
            if k.is_none() {
                text.push_str(n);
            }
        }
        let text: &'static str = Box::leak(text.into_boxed_str());
        let mut at = 0;
        let mut out = Vec::with_capacity(names.len());
        for (n, k) in names.iter().zip(known) {
            if let Some(id) = k {
                out.push(Sym(id));
                continue;
            }
            let name = &text[at..at + n.len()];
            at += n.len();
            // A name given twice in `names` is interned at its first.
            out.push(Sym(table.intern(name)));
        }
        out
    }

    /// The symbol for `name` if it has been interned (it is not interned otherwise).
    pub fn lookup(name: &str) -> Option<Sym> {
        interner()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(name)
            .map(Sym)
    }

    /// Makes room in the table for `additional` names about to be interned (a world
    /// model's hundred thousand node names), so that it does not grow step by step.
    pub fn reserve(additional: usize) {
        let mut table = interner().write().unwrap_or_else(|e| e.into_inner());
        let Interner { ids, names } = &mut *table;
        ids.reserve(additional, |&i| name_hash(names[i as usize]));
        names.reserve(additional);
    }

    /// The symbol's number: names are numbered from 0 in the order they are interned
    /// (equal symbols, equal numbers).
    pub fn index(self) -> u32 {
        self.0
    }

    /// The name this symbol stands for.
    pub fn as_str(self) -> &'static str {
        interner().read().unwrap_or_else(|e| e.into_inner()).names[self.0 as usize]
    }
}

impl fmt::Debug for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialOrd for Sym {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// Symbols order by name, so that sorted output does not depend on interning order.
impl Ord for Sym {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        if self.0 == other.0 {
            std::cmp::Ordering::Equal
        } else {
            self.as_str().cmp(other.as_str())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interning_many_is_interning_each() {
        let before = Sym::new("sym-test-known");
        let names = [
            "sym-test-a",
            "sym-test-known",
            "sym-test-b",
            "sym-test-a",
            "",
        ];
        let all = Sym::new_all(names);
        assert_eq!(all[1], before);
        assert_eq!(all[0], all[3]);
        for (s, n) in all.iter().zip(names) {
            assert_eq!(*s, Sym::new(n));
            assert_eq!(s.as_str(), n);
            assert_eq!(Sym::lookup(n), Some(*s));
        }
        assert_eq!(Sym::lookup("sym-test-never"), None);
    }
}
