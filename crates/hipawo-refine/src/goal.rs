//! The user's goal: a conjunction of literals such as `Delivered(cup, n9), not
//! Locked(study)`, each a ground fluent (possibly negated) whose arguments are names of
//! the world (objects, nodes, spaces, rooms, floors, or constants its facts use) or
//! integers.

use ec_logic::ground::{parse_ground_atom, split_top_level};
use ec_logic::{GoalLiteral, Term};
use jah_domain::WorldModel;
use std::fmt;

/// A parsed, checked goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// The goal as written, normalised: its literals joined by `, ` (`Reported(cup)`).
    pub text: String,
    /// The literals, in the order written.
    pub literals: Vec<GoalLiteral>,
    /// Each literal as written, normalised.
    pub literal_texts: Vec<String>,
    /// Objects the goal names, by their node.
    pub objects: Vec<u32>,
    /// Nodes it names.
    pub nodes: Vec<u32>,
    /// Spaces it names (L1 elements).
    pub spaces: Vec<u32>,
    /// For each literal, the nodes of the objects and nodes it names, in the order it
    /// names them: the places serving it visits (used to order choices only).
    pub sites: Vec<Vec<u32>>,
}

impl Goal {
    /// Every literal's sites, in the literals' order.
    pub fn all_sites(&self) -> Vec<u32> {
        self.sites.iter().flatten().copied().collect()
    }

    /// Two literals no state satisfies together, a fluent and its negation (the goal's
    /// literals are ground): their places in the goal, the first such pair.
    pub fn contradiction(&self) -> Option<(usize, usize)> {
        let l = &self.literals;
        (0..l.len()).find_map(|i| {
            (i + 1..l.len())
                .find(|&j| l[i].positive != l[j].positive && l[i].fluent == l[j].fluent)
                .map(|j| (i, j))
        })
    }
}

/// Why a goal is not one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GoalError {
    /// The goal as given.
    pub goal: String,
    /// Byte offset of the problem in it.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for GoalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "goal `{}`, column {}: {}",
            self.goal,
            self.offset + 1,
            self.message
        )
    }
}

impl std::error::Error for GoalError {}

/// Parses `text` — literals separated by top-level commas, each `F` or `not F` — and
/// checks that every name it uses is known to the world.
pub fn parse_goal(text: &str, model: &WorldModel) -> Result<Goal, GoalError> {
    let error = |offset: usize, message: String| GoalError {
        goal: text.trim().to_owned(),
        offset,
        message,
    };
    let mut goal = Goal {
        text: String::new(),
        literals: Vec::new(),
        literal_texts: Vec::new(),
        objects: Vec::new(),
        nodes: Vec::new(),
        spaces: Vec::new(),
        sites: Vec::new(),
    };
    for (start, part) in split_top_level(text) {
        let trimmed = part.trim_start();
        let mut offset = start + part.len() - trimmed.len();
        let trimmed = trimmed.trim_end();
        if trimmed.is_empty() {
            return Err(error(
                offset,
                "expected a literal such as `Reported(cup)`".into(),
            ));
        }
        let (positive, atom) = match negation(trimmed) {
            Some(rest) => {
                let a = rest.trim_start();
                offset += trimmed.len() - a.len();
                (false, a)
            }
            None => (true, trimmed),
        };
        let fluent = parse_ground_atom(atom).map_err(|e| error(offset + e.offset, e.message))?;
        let mut sites = Vec::new();
        check_names(&fluent, model, &mut goal, &mut sites)
            .map_err(|m| error(offset, format!("`{atom}`: {m}")))?;
        goal.literal_texts.push(if positive {
            written(&fluent)
        } else {
            format!("not {}", written(&fluent))
        });
        goal.literals.push(GoalLiteral { fluent, positive });
        goal.sites.push(if positive { sites } else { Vec::new() });
    }
    goal.text = goal.literal_texts.join(", ");
    Ok(goal)
}

/// The atom after a leading `not`, `¬` or `\+`.
fn negation(literal: &str) -> Option<&str> {
    for prefix in ["¬", "\\+"] {
        if let Some(rest) = literal.strip_prefix(prefix) {
            return Some(rest);
        }
    }
    literal
        .strip_prefix("not")
        .filter(|rest| rest.starts_with(|c: char| c.is_whitespace()))
}

/// `t` as the user writes it: names bare, whatever their case.
pub(crate) fn written(t: &Term) -> String {
    match t {
        Term::Sym(s) => s.as_str().to_owned(),
        Term::App(f, args) => {
            let args: Vec<String> = args.iter().map(written).collect();
            format!("{f}({})", args.join(", "))
        }
        other => other.to_string(),
    }
}

/// Checks that each name among `t`'s arguments is known to the world, and records the
/// objects, nodes and spaces it names (their nodes in `sites`).
fn check_names(
    t: &Term,
    model: &WorldModel,
    goal: &mut Goal,
    sites: &mut Vec<u32>,
) -> Result<(), String> {
    for a in t.args() {
        match a {
            Term::Int(_) => {}
            Term::App(..) => check_names(a, model, goal, sites)?,
            Term::Sym(s) => {
                let name = s.as_str();
                let mut known = false;
                if let Some(&n) = model.objects.get(name) {
                    goal.objects.push(n);
                    sites.push(n);
                    known = true;
                }
                if let Some(n) = model.levels[0].find(name) {
                    goal.nodes.push(n);
                    sites.push(n);
                    known = true;
                }
                if let Some(sp) = model.levels[1].find(name) {
                    goal.spaces.push(sp);
                    known = true;
                }
                known |= model.levels[2].find(name).is_some()
                    || model.levels[3].find(name).is_some()
                    || in_statements(model, name);
                if !known {
                    return Err(format!(
                        "`{name}` is not an object, node, space, room or floor of the world, nor a name its facts use"
                    ));
                }
            }
            _ => return Err(format!("`{a}` is not a name or an integer")),
        }
    }
    Ok(())
}

/// Whether `name` is a constant of one of the world's statements (`initially`, `facts`).
fn in_statements(model: &WorldModel, name: &str) -> bool {
    let w = model.world.elements();
    w.initially.iter().chain(&w.facts).any(|s| {
        parse_ground_atom(s).is_ok_and(|t| {
            let mut found = false;
            visit_constants(&t, &mut |c| found |= c == name);
            found
        })
    })
}

fn visit_constants(t: &Term, f: &mut impl FnMut(&str)) {
    for a in t.args() {
        match a {
            Term::Sym(s) => f(s.as_str()),
            Term::App(..) => visit_constants(a, f),
            _ => {}
        }
    }
}
