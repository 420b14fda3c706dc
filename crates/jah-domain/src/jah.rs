//! The JAH check (Joint of Action Hierarchies, paper §4): between two adjacent levels,
//! every primitive action of the upper level is a root compound action of the lower one,
//! with the same arguments (arity), and with matching conditions:
//!
//! - **post-conditions:** every fluent the upper primitive initiates that the lower level
//!   also declares is initiated by some primitive its lower decomposition can reach;
//! - **pre-conditions:** every fluent the upper primitive requires that the lower level
//!   also declares is required somewhere in its lower decomposition (a guard, or a
//!   precondition of a primitive it reaches) — except the robot's pose fluents
//!   ([`crate::roles::Roles::is_pose`]: `AtNode`, `AtSpace`, `AtRoom`, `Heading`, …),
//!   which are abstracted from level to level rather than shared;
//! - **root:** no other compound action of the lower level uses it as a sub-action
//!   (but a whole task defined at both levels may, such as CA's `FindObjandReport` at L0).
//!
//! So refining an upper step is decomposing the compound action of the same name one
//! level down, and the sub-plan does what the step promised.

use crate::hierarchy::{Hierarchy, Level};
use ec_logic::theory::Literal;
use ec_logic::{ActionKind, EffectKind, NameKind, Sym, Theory};
use file_error::FileError;
use std::collections::{BTreeSet, VecDeque};

type Name = (Sym, usize);

/// Checks the JAH property between every two adjacent levels.
pub fn check(h: &Hierarchy) -> Result<(), FileError> {
    for k in 0..h.top() {
        let (lower, upper) = (&h.levels[k], &h.levels[k + 1]);
        for (name, arity, kind) in upper.theory.declarations() {
            if kind != NameKind::Action(ActionKind::Primitive) {
                continue;
            }
            let fail = |why: String| {
                let message = format!(
                    "JAH: primitive action `{name}/{arity}` of level L{} {why} at level L{} ({})",
                    upper.number,
                    lower.number,
                    files(lower)
                );
                signature_error(upper, name.as_str(), message)
            };
            match lower.theory.kind_of(name, arity) {
                Some(NameKind::Action(ActionKind::Compound)) => {}
                Some(other) => {
                    return Err(fail(format!(
                        "is declared as {other:?}, not a compound action,"
                    )));
                }
                None => {
                    let arities: Vec<String> = lower
                        .theory
                        .declarations()
                        .filter(|d| d.0 == name)
                        .map(|d| d.1.to_string())
                        .collect();
                    return Err(fail(if arities.is_empty() {
                        "has no compound action of the same name".into()
                    } else {
                        format!(
                            "has a compound action of that name with {} argument(s), not {arity},",
                            arities.join(" or ")
                        )
                    }));
                }
            }
            if let Some(user) = used_by(&lower.theory, &upper.theory, (name, arity)) {
                return Err(fail(format!(
                    "is not a root compound action: `{user}` uses it"
                )));
            }
            let tree = Reach::of(&lower.theory, (name, arity));
            for f in initiated_by(&upper.theory, (name, arity)) {
                if declared_fluent(&lower.theory, f) && !tree.initiated.contains(&f) {
                    return Err(fail(format!(
                        "initiates `{}/{}`, which nothing its decomposition reaches initiates",
                        f.0, f.1
                    )));
                }
            }
            for f in required_by(&upper.theory, (name, arity)) {
                if h.roles.is_pose(f.0.as_str()) || !declared_fluent(&lower.theory, f) {
                    continue;
                }
                if !tree.required.contains(&f) {
                    return Err(fail(format!(
                        "requires `{}/{}`, which its decomposition never requires",
                        f.0, f.1
                    )));
                }
            }
        }
    }
    Ok(())
}

fn files(level: &Level) -> String {
    level
        .files
        .iter()
        .map(|f| f.display().to_string())
        .collect::<Vec<_>>()
        .join(" + ")
}

fn declared_fluent(t: &Theory, f: Name) -> bool {
    t.kind_of(f.0, f.1) == Some(NameKind::Fluent)
}

/// A compound action of `t` whose definition uses `action` as a sub-action, other than
/// `action` itself and the actions `upper` declares too (a whole task defined at both
/// levels, such as the CA planner's `FindObjandReport` at L0).
fn used_by(t: &Theory, upper: &Theory, action: Name) -> Option<String> {
    t.decompositions.iter().find_map(|d| {
        let own = d.action.functor() == Some(action)
            || d.action
                .functor()
                .is_some_and(|(s, n)| matches!(upper.kind_of(s, n), Some(NameKind::Action(_))));
        d.body.iter().find_map(|l| match l {
            Literal::Happens { action: a, .. } if a.functor() == Some(action) && !own => {
                d.action.functor().map(|(s, n)| format!("{s}/{n}"))
            }
            _ => None,
        })
    })
}

fn initiated_by(t: &Theory, action: Name) -> BTreeSet<Name> {
    t.effects
        .iter()
        .filter(|e| e.kind == EffectKind::Initiates && e.action.functor() == Some(action))
        .filter_map(|e| e.fluent.functor())
        .collect()
}

fn required_by(t: &Theory, action: Name) -> BTreeSet<Name> {
    let mut out = BTreeSet::new();
    for e in t
        .effects
        .iter()
        .filter(|e| e.kind == EffectKind::Initiates && e.action.functor() == Some(action))
    {
        holds_in(&e.body, &mut out);
    }
    out
}

fn holds_in(body: &[Literal], out: &mut BTreeSet<Name>) {
    for l in body {
        if let Literal::HoldsAt { fluent, .. } = l
            && let Some(f) = fluent.functor()
        {
            out.insert(f);
        }
    }
}

/// What a compound action's decompositions reach, transitively.
struct Reach {
    initiated: BTreeSet<Name>,
    required: BTreeSet<Name>,
}

impl Reach {
    fn of(t: &Theory, root: Name) -> Reach {
        let mut seen = BTreeSet::from([root]);
        let mut queue = VecDeque::from([root]);
        let mut reach = Reach {
            initiated: BTreeSet::new(),
            required: BTreeSet::new(),
        };
        while let Some(c) = queue.pop_front() {
            for d in t
                .decompositions
                .iter()
                .filter(|d| d.action.functor() == Some(c))
            {
                holds_in(&d.body, &mut reach.required);
                for l in &d.body {
                    let Literal::Happens { action, .. } = l else {
                        continue;
                    };
                    let Some(a) = action.functor() else { continue };
                    match t.kind_of(a.0, a.1) {
                        Some(NameKind::Action(ActionKind::Compound)) if seen.insert(a) => {
                            queue.push_back(a);
                        }
                        Some(NameKind::Action(ActionKind::Primitive)) => {
                            reach.initiated.extend(initiated_by(t, a));
                            reach.required.extend(required_by(t, a));
                        }
                        _ => {}
                    }
                }
            }
        }
        reach
    }
}

/// An error pointing at the signature of `name` in the level's files.
fn signature_error(level: &Level, name: &str, message: String) -> FileError {
    for (f, text) in level.files.iter().zip(&level.sources) {
        for pat in [format!("\"{name}("), format!("\"{name}/")] {
            if let Some(off) = text.find(&pat) {
                let (line, column) = file_error::location::line_col(text, off);
                return FileError {
                    file: f.clone(),
                    line,
                    column,
                    message,
                };
            }
        }
    }
    FileError::whole(
        level
            .files
            .last()
            .map_or(std::path::Path::new(""), |p| p.as_path()),
        message,
    )
}
