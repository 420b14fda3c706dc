//! The same task as flat PDDL, for other planners: STRIPS with types, the robot's turns
//! folded into moves (a move along an edge is one action), the world's nodes and objects
//! as PDDL objects. With `action_costs`, each move costs the edge's length in whole
//! centimetres (`:action-costs`, minimised), so that a cost-optimal plan is a
//! shortest-distance one.
//!
//! Goals: `Reported(O)`, `Found(O)`, `At(N)`, `Delivered(O, N)`. Names are kept where PDDL
//! allows them and made so otherwise (`[^A-Za-z0-9_-]` → `_`, a letter first, unique).

use crate::goal::Goal;
use jah_domain::WorldModel;
use std::collections::HashSet;
use std::fmt::Write as _;

/// A domain and a problem file.
#[derive(Clone, Debug)]
pub struct PddlTask {
    /// `domain.pddl`.
    pub domain: String,
    /// `problem.pddl`.
    pub problem: String,
}

/// PDDL names for a list of names: valid, unique, stable.
pub(crate) fn pddl_names(
    names: &[impl AsRef<str>],
    prefix: &str,
    taken: &mut HashSet<String>,
) -> Vec<String> {
    names
        .iter()
        .map(|n| {
            let mut s: String = n
                .as_ref()
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                        c.to_ascii_lowercase()
                    } else {
                        '_'
                    }
                })
                .collect();
            if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
                s = format!("{prefix}{s}");
            }
            let base = s.clone();
            let mut k = 2;
            while !taken.insert(s.clone()) {
                s = format!("{base}-{k}");
                k += 1;
            }
            s
        })
        .collect()
}

/// The task of `goal` in `model` as PDDL.
pub fn export(model: &WorldModel, goal: &Goal, action_costs: bool) -> Result<PddlTask, String> {
    let mut taken = HashSet::new();
    let nodes = pddl_names(&model.levels[0].names, "n", &mut taken);
    let object_names: Vec<String> = model.object_list.iter().map(|(n, _)| n.clone()).collect();
    let objects = pddl_names(&object_names, "o", &mut taken);
    let names = Names {
        nodes,
        objects,
        object_names,
    };
    let goal_pddl = names.goal(model, goal)?;
    Ok(PddlTask {
        domain: domain_text(action_costs),
        problem: problem_text(model, goal, &names, &goal_pddl, action_costs),
    })
}

/// The PDDL names of the world's nodes and objects.
struct Names {
    nodes: Vec<String>,
    objects: Vec<String>,
    /// The objects' names in the world.
    object_names: Vec<String>,
}

impl Names {
    /// The goal as a PDDL formula.
    fn goal(&self, model: &WorldModel, goal: &Goal) -> Result<String, String> {
        let node_of = |n: &str| {
            model.levels[0]
                .find(n)
                .map(|i| self.nodes[i as usize].clone())
        };
        let object_of = |o: &str| {
            self.object_names
                .iter()
                .position(|x| x == o)
                .map(|i| self.objects[i].clone())
        };
        let mut literals = Vec::new();
        for (lit, text) in goal.literals.iter().zip(&goal.literal_texts) {
            let (name, arity) = lit.fluent.functor().ok_or("the goal is not a fluent")?;
            let args: Vec<String> = lit.fluent.args().iter().map(crate::goal::written).collect();
            let unknown = |what: &str| format!("goal `{text}`: unknown {what}");
            literals.push(match (lit.positive, name.as_str(), arity) {
                (true, "Reported", 1) => format!(
                    "(reported {})",
                    object_of(&args[0]).ok_or_else(|| unknown("object"))?
                ),
                (true, "Found", 1) => format!(
                    "(found {})",
                    object_of(&args[0]).ok_or_else(|| unknown("object"))?
                ),
                (true, "At", 1) => {
                    format!("(at {})", node_of(&args[0]).ok_or_else(|| unknown("node"))?)
                }
                (true, "Delivered", 2) => format!(
                    "(delivered {} {})",
                    object_of(&args[0]).ok_or_else(|| unknown("object"))?,
                    node_of(&args[1]).ok_or_else(|| unknown("node"))?
                ),
                _ => {
                    return Err(format!(
                        "goal `{text}`: PDDL export knows Reported(O), Found(O), At(N), Delivered(O, N)"
                    ));
                }
            });
        }
        Ok(match literals.as_slice() {
            [one] => one.clone(),
            many => format!("(and {})", many.join(" ")),
        })
    }
}

/// The domain: moves along edges (turns folded in), recognising, reporting, grasping and
/// releasing.
fn domain_text(action_costs: bool) -> String {
    let requirements = if action_costs {
        ":strips :typing :action-costs"
    } else {
        ":strips :typing"
    };
    let mut d = String::new();
    let _ = writeln!(
        d,
        ";; Exported by hipawo export-pddl: the HiPAWO task as flat STRIPS, turns folded into moves."
    );
    let _ = writeln!(d, "(define (domain hipawo)");
    let _ = writeln!(d, "  (:requirements {requirements})");
    let _ = writeln!(d, "  (:types node item)");
    let _ = writeln!(
        d,
        "  (:predicates (at ?n - node) (adjacent ?a ?b - node) (item-at ?o - item ?n - node) (home ?n - node)\n               (found ?o - item) (reported ?o - item) (holding ?o - item) (hand-empty) (delivered ?o - item ?n - node))"
    );
    if action_costs {
        let _ = writeln!(
            d,
            "  (:functions (total-cost) - number (road-length ?a ?b - node) - number)"
        );
    }
    let cost = if action_costs {
        " (increase (total-cost) (road-length ?a ?b))"
    } else {
        ""
    };
    let _ = writeln!(
        d,
        "  (:action move :parameters (?a ?b - node)\n    :precondition (and (at ?a) (adjacent ?a ?b))\n    :effect (and (at ?b) (not (at ?a)){cost}))"
    );
    let unit = if action_costs {
        " (increase (total-cost) 1)"
    } else {
        ""
    };
    let _ = writeln!(
        d,
        "  (:action recognise :parameters (?o - item ?n - node)\n    :precondition (and (at ?n) (item-at ?o ?n))\n    :effect (and (found ?o){unit}))"
    );
    let _ = writeln!(
        d,
        "  (:action speak :parameters (?o - item ?n - node)\n    :precondition (and (found ?o) (at ?n) (home ?n))\n    :effect (and (reported ?o){unit}))"
    );
    let _ = writeln!(
        d,
        "  (:action grasp :parameters (?o - item ?n - node)\n    :precondition (and (at ?n) (item-at ?o ?n) (hand-empty))\n    :effect (and (holding ?o) (not (hand-empty)) (not (item-at ?o ?n)){unit}))"
    );
    let _ = writeln!(
        d,
        "  (:action release :parameters (?o - item ?n - node)\n    :precondition (and (at ?n) (holding ?o))\n    :effect (and (delivered ?o ?n) (item-at ?o ?n) (hand-empty) (not (holding ?o)){unit})))"
    );

    d
}

/// The problem: the nodes and objects, the robot's start and home, the edges (with their
/// lengths, in centimetres, under action costs), the objects' places and the goal.
fn problem_text(
    model: &WorldModel,
    goal: &Goal,
    names: &Names,
    goal_pddl: &str,
    action_costs: bool,
) -> String {
    let (nodes, objects) = (&names.nodes, &names.objects);
    let mut p = String::new();
    let _ = writeln!(
        p,
        ";; Goal {} on a world of {} nodes.",
        goal.text,
        nodes.len()
    );
    let _ = writeln!(p, "(define (problem task) (:domain hipawo)");
    let _ = write!(p, "  (:objects");
    for (i, n) in nodes.iter().enumerate() {
        if i % 16 == 0 {
            p.push_str("\n   ");
        }
        let _ = write!(p, " {n}");
    }
    p.push_str(" - node");
    for o in objects {
        let _ = write!(p, "\n    {o}");
    }
    if !objects.is_empty() {
        p.push_str(" - item");
    }
    p.push_str(")\n  (:init\n");
    let _ = writeln!(
        p,
        "    (at {}) (home {}) (hand-empty)",
        nodes[model.start as usize], nodes[model.home as usize]
    );
    if action_costs {
        let _ = writeln!(p, "    (= (total-cost) 0)");
    }
    for (a, list) in model.edges.iter().enumerate() {
        for &(b, w) in list {
            let _ = write!(p, "    (adjacent {} {})", nodes[a], nodes[b as usize]);
            if action_costs {
                let _ = write!(
                    p,
                    " (= (road-length {} {}) {})",
                    nodes[a],
                    nodes[b as usize],
                    (w * 100.0).round() as i64
                );
            }
            p.push('\n');
        }
    }
    for (i, (_, n)) in model.object_list.iter().enumerate() {
        let _ = writeln!(p, "    (item-at {} {})", objects[i], nodes[*n as usize]);
    }
    let _ = writeln!(p, "  )\n  (:goal {goal_pddl})");
    if action_costs {
        let _ = writeln!(p, "  (:metric minimize (total-cost))");
    }
    p.push_str(")\n");
    p
}
