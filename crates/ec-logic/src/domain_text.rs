//! A theory and a problem written as a domain file ([`crate::domain_file`]): what a
//! program built in memory (a sub-problem of a hierarchical planner, with the static
//! facts it generated) can be saved as, read back, and planned again.
//!
//! Every clause is written from its compiled form, in the order the theory tries it:
//! effect axioms, compound-action definitions, static rules, `Initially(F)`. The static
//! facts follow, each predicate's in its order, those of a [`crate::statics::FactSource`]
//! after the stored ones, as the solver tries them. Names are written as the clause syntax
//! reads them back (a constant that would read as a variable is quoted); variables are
//! `X1`, `X2`, … except in compound-action definitions, which keep the names they were
//! written with.

use crate::statics::StaticClause;
use crate::term::{Term, Var};
use crate::theory::{ActionKind, EffectKind, Literal, NameKind, Problem, Theory};
use serde::Serialize;

/// The fields of a domain file, for writing (each list left out when empty).
#[derive(Serialize)]
struct Written {
    name: String,
    #[serde(skip_serializing_if = "String::is_empty")]
    description: String,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    fluents: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    primitives: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    compounds: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    statics: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    axioms: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    facts: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    initially: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    goal: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    tasks: Vec<String>,
}

/// The domain file (RON) of `theory` and `problem`, called `name`.
pub fn write_domain_file(
    name: &str,
    description: &str,
    theory: &Theory,
    problem: &Problem,
) -> String {
    let mut w = Written {
        name: name.to_owned(),
        description: description.to_owned(),
        fluents: Vec::new(),
        primitives: Vec::new(),
        compounds: Vec::new(),
        statics: Vec::new(),
        axioms: Vec::new(),
        facts: Vec::new(),
        initially: problem.initially.iter().map(Term::to_string).collect(),
        goal: problem.goal.iter().map(ToString::to_string).collect(),
        tasks: problem.tasks.iter().map(Term::to_string).collect(),
    };
    let mut statics = Vec::new();
    for (name, arity, kind) in theory.declarations() {
        let signature = format!("{name}/{arity}");
        match kind {
            NameKind::Fluent => w.fluents.push(signature),
            NameKind::Action(ActionKind::Primitive) => w.primitives.push(signature),
            NameKind::Action(ActionKind::Compound) => w.compounds.push(signature),
            NameKind::Static => {
                w.statics.push(signature);
                statics.push((name, arity));
            }
        }
    }
    for ax in theory.effects.iter() {
        let head = match ax.kind {
            EffectKind::Initiates => "Initiates",
            EffectKind::Terminates => "Terminates",
        };
        let names = |v: Var| format!("X{}", v.0 + 1);
        let head = format!(
            "{head}({}, {}, {})",
            written(&ax.action, &names),
            written(&ax.fluent, &names),
            names(ax.time)
        );
        w.axioms.push(clause(&head, &ax.body, theory, &names));
    }
    for d in theory.decompositions.iter() {
        let names = |v: Var| d.var_names[v.0 as usize].clone();
        let head = format!(
            "Happens({}, {}, {})",
            written(&d.action, &names),
            names(d.start),
            names(d.end)
        );
        w.axioms.push(clause(&head, &d.body, theory, &names));
    }
    let mut source = Vec::new();
    for (name, arity) in statics {
        let clauses = theory.statics.clauses(name, arity);
        // The loader adds axioms before facts: the facts after the predicate's last rule
        // are written as facts, everything before it (in order) as axioms.
        let is_fact = |c: &StaticClause| c.body.is_empty() && c.nvars == 0;
        let facts_from = clauses
            .iter()
            .rposition(|c| !is_fact(c))
            .map_or(0, |i| i + 1);
        let names = |v: Var| format!("X{}", v.0 + 1);
        for c in &clauses[..facts_from] {
            let head = written(&c.head, &names);
            w.axioms.push(clause(&head, &c.body, theory, &names));
        }
        w.facts
            .extend(clauses[facts_from..].iter().map(|c| c.head.to_string()));
        source.clear();
        theory.statics.source_facts(name, arity, &mut source);
        w.facts.extend(source.iter().map(Term::to_string));
    }
    w.axioms
        .extend(theory.initially.iter().map(|f| format!("Initially({f})")));
    // Quoted constants ('Cellar') stay as they are written, unescaped.
    let config = ron::ser::PrettyConfig::default().escape_strings(false);
    let mut text = ron::ser::to_string_pretty(&w, config).expect("a domain file serializes");
    text.push('\n');
    text
}

/// `head <- body`, or `head` alone.
fn clause(head: &str, body: &[Literal], theory: &Theory, names: &dyn Fn(Var) -> String) -> String {
    if body.is_empty() {
        return head.to_owned();
    }
    let body: Vec<String> = body.iter().map(|l| literal(l, theory, names)).collect();
    format!("{head} <- {}", body.join(", "))
}

/// A body literal in the clause syntax.
fn literal(l: &Literal, theory: &Theory, names: &dyn Fn(Var) -> String) -> String {
    let t = |t: &Term| written(t, names);
    let not = |positive: bool| if positive { "" } else { "not " };
    match l {
        Literal::HoldsAt {
            fluent,
            time,
            positive,
        } => format!("{}HoldsAt({}, {})", not(*positive), t(fluent), t(time)),
        Literal::Happens { action, start, end } => {
            if theory.action_kind(action) == Some(ActionKind::Compound) || start != end {
                format!("Happens({}, {}, {})", t(action), t(start), t(end))
            } else {
                format!("Happens({}, {})", t(action), t(start))
            }
        }
        Literal::Before { earlier, later } => format!("{} < {}", t(earlier), t(later)),
        Literal::NotClipped { from, fluent, to } => {
            format!("not Clipped({}, {}, {})", t(from), t(fluent), t(to))
        }
        Literal::Static { atom, positive } => format!("{}{}", not(*positive), t(atom)),
        Literal::Compare {
            op,
            left,
            right,
            positive,
        } => format!("{}{} {} {}", not(*positive), t(left), op, t(right)),
    }
}

/// `t` with its variables named by `names`.
fn written(t: &Term, names: &dyn Fn(Var) -> String) -> String {
    match t {
        Term::Var(v) => names(*v),
        Term::App(f, args) => {
            let args: Vec<String> = args.iter().map(|a| written(a, names)).collect();
            format!("{f}({})", args.join(", "))
        }
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain_file::load_str;
    use std::path::Path;

    const DOMAIN: &str = r#"(
        name: "rooms",
        fluents: ["At(room)", "Lit(room)"],
        primitives: ["Go(from, to)", "Switch(room)"],
        compounds: ["Visit(room)"],
        statics: ["Next(a, b)", "Near(a, b)", "Dark(room)"],
        axioms: [
            "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y), X != Y",
            "Terminates(Go(X, Y), At(X), T)",
            "Initiates(Switch(R), Lit(R), T) <- HoldsAt(At(R), T), not HoldsAt(Lit(R), T), Dark(R)",
            "Happens(Visit(Room), T1, T2) <- HoldsAt(At(Room), T1)",
            "Happens(Visit(Room), T1, T3) <- HoldsAt(At(From), T1), Next(From, Room), Happens(Go(From, Room), T2), T1 < T2, T2 < T3, not Clipped(T2, At(Room), T3)",
            "Near(A, B) <- Next(A, B)",
            "Near(A, B) <- Next(A, C), Next(C, B), A != B",
            "Dark('Cellar')",
            "Initially(At(r1))",
        ],
        facts: ["Next(r1, r2)", "Next(r2, r1)", "Next(r2, 'Cellar')", "Next('Cellar', r2)"],
        goal: ["Lit('Cellar')", "not At(r1)"],
    )"#;

    #[test]
    fn a_written_domain_reads_back_as_the_same_theory() {
        let d = load_str(DOMAIN, Path::new("rooms.ron"), "rooms").unwrap();
        let mut problem = d.problem.clone();
        problem.tasks.push(Term::app("Visit", [Term::sym("r2")]));
        let text = write_domain_file("rooms", "", &d.theory, &problem);
        let again = load_str(&text, Path::new("again.ron"), "again").unwrap();
        assert_eq!(
            write_domain_file("rooms", "", &again.theory, &again.problem),
            text
        );
        assert_eq!(again.problem.tasks, problem.tasks);
        assert_eq!(again.theory.effects.len(), 3);
        assert_eq!(again.theory.decompositions.len(), 2);
        let cellar = Term::sym("Cellar");
        assert_eq!(
            again.problem.goal[0].fluent,
            Term::app("Lit", [cellar.clone()])
        );
        assert!(text.contains("\"Dark('Cellar')\""), "{text}");
        assert!(
            text.contains("\"Happens(Visit(Room), T1, T3) <- HoldsAt(At(From), T1), Next(From, Room), Happens(Go(From, Room), T2), T1 < T2, T2 < T3, not Clipped(T2, At(Room), T3)\""),
            "{text}"
        );
        let rules = again.theory.statics.clauses(crate::Sym::new("Near"), 2);
        assert_eq!(rules.len(), 2);
    }
}
