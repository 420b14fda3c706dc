//! The user's goal: a ground fluent such as `Reported(cup)` or `At(n8)`, whose arguments
//! are names of the world (objects, nodes, spaces, rooms) or integers.

use ec_logic::Term;
use jah_domain::WorldModel;

/// A parsed, checked goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// The goal as written, normalised (`Reported(cup)`).
    pub text: String,
    /// The fluent.
    pub fluent: Term,
    /// Objects it names, with their node.
    pub objects: Vec<u32>,
    /// Nodes it names.
    pub nodes: Vec<u32>,
    /// Spaces it names (L1 elements).
    pub spaces: Vec<u32>,
    /// The nodes of the objects and nodes it names, in the order it names them: the
    /// order the task visits them in (used to order choices only).
    pub sites: Vec<u32>,
}

/// Parses `text` as `Name(arg, …)` (or `Name`) and checks each argument names something
/// in the world.
pub fn parse_goal(text: &str, model: &WorldModel) -> Result<Goal, String> {
    let t = text.trim();
    let (name, args) = match t.find('(') {
        Some(open) => {
            let Some(inner) = t[open + 1..].strip_suffix(')') else {
                return Err(format!(
                    "goal `{t}`: expected `Name(arg, ...)` with a closing `)`"
                ));
            };
            let args: Vec<&str> = if inner.trim().is_empty() {
                Vec::new()
            } else {
                inner.split(',').map(str::trim).collect()
            };
            (t[..open].trim(), args)
        }
        None => (t, Vec::new()),
    };
    let ident = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|c| c.is_alphanumeric() || c == '_' || c == '#' || c == '-' || c == '.')
    };
    if !ident(name) || !name.starts_with(|c: char| c.is_alphabetic()) {
        return Err(format!("goal `{t}`: `{name}` is not a fluent name"));
    }
    let mut goal = Goal {
        text: String::new(),
        fluent: Term::sym(name),
        objects: Vec::new(),
        nodes: Vec::new(),
        spaces: Vec::new(),
        sites: Vec::new(),
    };
    let mut terms = Vec::new();
    for a in &args {
        if a.is_empty() || !ident(a) {
            return Err(format!("goal `{t}`: `{a}` is not a name"));
        }
        if let Ok(i) = a.parse::<i64>() {
            terms.push(Term::Int(i));
            continue;
        }
        let mut known = false;
        if let Some(&n) = model.objects.get(*a) {
            goal.objects.push(n);
            goal.sites.push(n);
            known = true;
        }
        if let Some(n) = model.levels[0].find(a) {
            goal.nodes.push(n);
            goal.sites.push(n);
            known = true;
        }
        if let Some(s) = model.levels[1].find(a) {
            goal.spaces.push(s);
            known = true;
        }
        if model.levels[2].find(a).is_some() || model.levels[3].find(a).is_some() {
            known = true;
        }
        if !known {
            return Err(format!(
                "goal `{t}`: `{a}` is not an object, node, space, room or floor of the world"
            ));
        }
        terms.push(Term::sym(a));
    }
    goal.fluent = if args.is_empty() {
        Term::app(name, [])
    } else {
        Term::app(name, terms)
    };
    goal.text = if args.is_empty() {
        name.to_owned()
    } else {
        format!("{name}({})", args.join(", "))
    };
    Ok(goal)
}
