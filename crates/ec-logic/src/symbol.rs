//! Interned names: constants, functors, predicates.
//!
//! Every name in a domain theory is interned once, so that comparing two names is
//! comparing two integers. The table is global to the process and only grows; a
//! planner's vocabulary is small and fixed, so nothing is ever freed.

use rustc_hash::FxHashMap as HashMap;
use std::fmt;
use std::sync::{OnceLock, RwLock};

/// An interned name.
#[derive(Copy, Clone, PartialEq, Eq, Hash)]
pub struct Sym(u32);

struct Interner {
    ids: HashMap<&'static str, u32>,
    names: Vec<&'static str>,
}

fn interner() -> &'static RwLock<Interner> {
    static TABLE: OnceLock<RwLock<Interner>> = OnceLock::new();
    TABLE.get_or_init(|| {
        RwLock::new(Interner {
            ids: HashMap::default(),
            names: Vec::new(),
        })
    })
}

impl Sym {
    /// The symbol for `name`, interning it on first use.
    pub fn new(name: &str) -> Sym {
        if let Some(&id) = interner()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .ids
            .get(name)
        {
            return Sym(id);
        }
        let mut table = interner().write().unwrap_or_else(|e| e.into_inner());
        if let Some(&id) = table.ids.get(name) {
            return Sym(id);
        }
        let id = u32::try_from(table.names.len()).expect("more than 2^32 distinct names");
        let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
        table.names.push(leaked);
        table.ids.insert(leaked, id);
        Sym(id)
    }

    /// Makes room in the table for `additional` names about to be interned (a world
    /// model's hundred thousand node names), so that it does not grow step by step.
    pub fn reserve(additional: usize) {
        let mut table = interner().write().unwrap_or_else(|e| e.into_inner());
        table.ids.reserve(additional);
        table.names.reserve(additional);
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
