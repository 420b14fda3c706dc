//! What a world file says beyond its places: the task fluents that hold at the start
//! (`initially: ["Locked(study)"]`) and static facts about its elements
//! (`facts: ["KeyOf(key1, study)"]`), read against a hierarchical domain.
//!
//! A fact goes to every level whose theory declares its predicate (with that arity) as a
//! static; a world may carry facts other domains use, so a fact whose predicate no level
//! declares is left out. An initial fluent must be a fluent of some level: a task state
//! the domain cannot represent would otherwise be ignored, and a plan made as if the
//! study were open. Errors name the world file and the statement's line and column.

use crate::hierarchy::Hierarchy;
use crate::model::WorldModel;
use ec_logic::{NameKind, Sym, Term};
use file_error::FileError;

/// A world's statements, parsed and checked against a domain.
#[derive(Clone, Debug, Default)]
pub struct WorldStatements {
    /// Task fluents that hold at the start.
    pub initially: Vec<Term>,
    /// Static facts some level of the domain declares.
    pub facts: Vec<Term>,
}

/// Reads `model`'s world statements against `h`.
pub fn read_world_statements(
    h: &Hierarchy,
    model: &WorldModel,
) -> Result<WorldStatements, FileError> {
    let w = model.world.elements();
    let at = |positions: &[(usize, usize)], i: usize, message: String| {
        let (line, column) = positions.get(i).copied().unwrap_or((0, 0));
        FileError {
            file: model.world.origin.clone(),
            line,
            column,
            message,
        }
    };
    let mut out = WorldStatements::default();
    for (i, text) in w.initially.iter().enumerate() {
        let here = |m: String| at(&model.world.initially_at, i, format!("`{text}`: {m}"));
        let f = ec_logic::ground::parse_ground_atom(text).map_err(|e| here(e.message))?;
        check_kind(h, &f, NameKind::Fluent, true).map_err(here)?;
        out.initially.push(f);
    }
    for (i, text) in w.facts.iter().enumerate() {
        let here = |m: String| at(&model.world.facts_at, i, format!("`{text}`: {m}"));
        let f = ec_logic::ground::parse_ground_atom(text).map_err(|e| here(e.message))?;
        if check_kind(h, &f, NameKind::Static, false).map_err(here)? {
            out.facts.push(f);
        }
    }
    Ok(out)
}

/// Whether some level declares `atom`'s name with its arity as `kind`; an error if a
/// level declares the name otherwise (another arity or kind), or if none declares it and
/// `required`.
fn check_kind(h: &Hierarchy, atom: &Term, kind: NameKind, required: bool) -> Result<bool, String> {
    let (name, arity) = atom.functor().ok_or("not an atom")?;
    let mut found = false;
    for l in &h.levels {
        match l.theory.kind_of(name, arity) {
            Some(k) if k == kind => found = true,
            Some(other) => {
                return Err(format!(
                    "level L{} of domain `{}` declares `{name}/{arity}` as a {other}, not a {kind}",
                    l.number, h.name
                ));
            }
            None => {
                if let Some((_, n, k)) = l.theory.declarations().find(|d| d.0 == name) {
                    return Err(format!(
                        "level L{} of domain `{}` declares `{name}` as a {k} of {n} argument(s), not {arity}",
                        l.number, h.name
                    ));
                }
            }
        }
    }
    if !found && required {
        return Err(format!(
            "no level of domain `{}` declares a {kind} `{name}/{arity}`: the domain cannot take this state into account",
            h.name
        ));
    }
    Ok(found)
}

impl Hierarchy {
    /// The same domain with `facts` added to every level that declares their predicate
    /// as a static.
    pub fn with_facts(&self, facts: &[Term]) -> Hierarchy {
        let mut h = self.clone();
        if facts.is_empty() {
            return h;
        }
        for l in &mut h.levels {
            for f in facts {
                let Some((name, arity)) = f.functor() else {
                    continue;
                };
                if l.theory.kind_of(name, arity) == Some(NameKind::Static) {
                    l.theory.statics.add_fact(f.clone());
                }
            }
        }
        h
    }

    /// Whether some level declares `name/arity` as a fluent.
    pub fn declares_fluent(&self, name: Sym, arity: usize) -> bool {
        self.levels
            .iter()
            .any(|l| l.theory.kind_of(name, arity) == Some(NameKind::Fluent))
    }
}
