//! The same task as HDDL (the hierarchical language of IPC 2020's HTN track, Höller et
//! al. 2020), for HTN planners: the world's hierarchy of rooms, spaces and nodes as three
//! levels of compound tasks, decomposed as HiPAWO decomposes its abstract actions.
//!
//! - `(goto ?t - node)` → `(goto-room ?r)`, `(goto-space ?s)`, `(goto-node ?t)` for the
//!   room and space of `?t` (the task's highest level first);
//! - `(goto-room ?r)`: done when the robot is in room `?r`; otherwise reach a space of the
//!   current room that borders another room, its border node, cross the edge into the
//!   other room, and go on (HiPAWO's `GotoRoom` refined into `GotoSpace` steps);
//! - `(goto-space ?s)`: the same between the spaces of one room, through their entry
//!   nodes (`GotoSpace` refined into node moves);
//! - `(goto-node ?t)`: moves inside the current space (`GoToNode`, turns folded into moves
//!   as in the flat export).
//!
//! The goals of the flat export become the initial task network: `Reported(O)` →
//! `(fetch-report O)` (go to the object, recognise it, go home, speak), `Found(O)`,
//! `At(N)` → `(goto N)`, `Delivered(O, N)` → `(deliver O N)`. The problem also states the
//! goal, so a planner or validator can check the result against it. Primitive actions and
//! predicates are the flat export's, with the hierarchy's statics added.

use crate::goal::Goal;
use crate::pddl::{PddlTask, pddl_names};
use jah_domain::WorldModel;
use std::collections::HashSet;
use std::fmt::Write as _;

const DOMAIN: &str = r#";; Exported by hipawo export-pddl: the HiPAWO task as HDDL, rooms > spaces > nodes.
(define (domain hipawo-htn)
  (:requirements :hierarchy :typing :negative-preconditions)
  (:types node space room item)
  (:predicates (at ?n - node) (adjacent ?a ?b - node) (node-in ?n - node ?s - space)
               (space-in ?s - space ?r - room) (item-at ?o - item ?n - node) (home ?n - node)
               (found ?o - item) (reported ?o - item) (holding ?o - item) (hand-empty)
               (delivered ?o - item ?n - node))
  (:task goto :parameters (?t - node))
  (:task goto-room :parameters (?r - room))
  (:task goto-space :parameters (?s - space))
  (:task goto-node :parameters (?t - node))
  (:task fetch-report :parameters (?o - item))
  (:task find :parameters (?o - item))
  (:task deliver :parameters (?o - item ?d - node))

  (:method m-goto :parameters (?t - node ?s - space ?r - room)
    :task (goto ?t)
    :precondition (and (node-in ?t ?s) (space-in ?s ?r))
    :ordered-subtasks (and (t1 (goto-room ?r)) (t2 (goto-space ?s)) (t3 (goto-node ?t))))

  (:method m-room-here :parameters (?r - room ?n - node ?s - space)
    :task (goto-room ?r)
    :precondition (and (at ?n) (node-in ?n ?s) (space-in ?s ?r)))
  (:method m-room-cross
    :parameters (?r - room ?n - node ?s - space ?here - room ?e1 - node ?s1 - space
                 ?e2 - node ?s2 - space ?next - room)
    :task (goto-room ?r)
    :precondition (and (at ?n) (node-in ?n ?s) (space-in ?s ?here) (not (space-in ?s ?r))
                       (node-in ?e1 ?s1) (space-in ?s1 ?here) (adjacent ?e1 ?e2)
                       (node-in ?e2 ?s2) (space-in ?s2 ?next) (not (space-in ?s2 ?here)))
    :ordered-subtasks (and (t1 (goto-space ?s1)) (t2 (goto-node ?e1)) (t3 (move ?e1 ?e2))
                           (t4 (goto-room ?r))))

  (:method m-space-here :parameters (?s - space ?n - node)
    :task (goto-space ?s)
    :precondition (and (at ?n) (node-in ?n ?s)))
  (:method m-space-cross
    :parameters (?s - space ?n - node ?here - space ?r - room ?e1 - node ?e2 - node
                 ?next - space)
    :task (goto-space ?s)
    :precondition (and (at ?n) (node-in ?n ?here) (not (node-in ?n ?s)) (space-in ?here ?r)
                       (space-in ?s ?r) (node-in ?e1 ?here) (adjacent ?e1 ?e2)
                       (node-in ?e2 ?next) (space-in ?next ?r) (not (node-in ?e2 ?here)))
    :ordered-subtasks (and (t1 (goto-node ?e1)) (t2 (move ?e1 ?e2)) (t3 (goto-space ?s))))

  (:method m-node-here :parameters (?t - node)
    :task (goto-node ?t)
    :precondition (at ?t))
  (:method m-node-step :parameters (?t - node ?a - node ?b - node ?s - space)
    :task (goto-node ?t)
    :precondition (and (at ?a) (not (at ?t)) (adjacent ?a ?b) (node-in ?a ?s) (node-in ?b ?s)
                       (node-in ?t ?s))
    :ordered-subtasks (and (t1 (move ?a ?b)) (t2 (goto-node ?t))))

  (:method m-find :parameters (?o - item ?n - node)
    :task (find ?o)
    :precondition (item-at ?o ?n)
    :ordered-subtasks (and (t1 (goto ?n)) (t2 (recognise ?o ?n))))
  (:method m-fetch-report :parameters (?o - item ?h - node)
    :task (fetch-report ?o)
    :precondition (home ?h)
    :ordered-subtasks (and (t1 (find ?o)) (t2 (goto ?h)) (t3 (speak ?o ?h))))
  (:method m-deliver :parameters (?o - item ?d - node ?n - node)
    :task (deliver ?o ?d)
    :precondition (item-at ?o ?n)
    :ordered-subtasks (and (t1 (goto ?n)) (t2 (grasp ?o ?n)) (t3 (goto ?d)) (t4 (release ?o ?d))))

  (:action move :parameters (?a ?b - node)
    :precondition (and (at ?a) (adjacent ?a ?b))
    :effect (and (at ?b) (not (at ?a))))
  (:action recognise :parameters (?o - item ?n - node)
    :precondition (and (at ?n) (item-at ?o ?n))
    :effect (found ?o))
  (:action speak :parameters (?o - item ?n - node)
    :precondition (and (found ?o) (at ?n) (home ?n))
    :effect (reported ?o))
  (:action grasp :parameters (?o - item ?n - node)
    :precondition (and (at ?n) (item-at ?o ?n) (hand-empty))
    :effect (and (holding ?o) (not (hand-empty)) (not (item-at ?o ?n))))
  (:action release :parameters (?o - item ?n - node)
    :precondition (and (at ?n) (holding ?o))
    :effect (and (delivered ?o ?n) (item-at ?o ?n) (hand-empty) (not (holding ?o)))))
"#;

/// The task of `goal` in `model` as HDDL: `domain` is `domain.hddl`, `problem` is
/// `problem.hddl`.
pub fn export(model: &WorldModel, goal: &Goal) -> Result<PddlTask, String> {
    let mut taken = HashSet::new();
    let [l0, l1, l2, _] = &*model.levels;
    let nodes = pddl_names(&l0.names, "n", &mut taken);
    let spaces = pddl_names(&l1.names, "s", &mut taken);
    let rooms = pddl_names(&l2.names, "r", &mut taken);
    let object_names: Vec<String> = model.object_list.iter().map(|(n, _)| n.clone()).collect();
    let objects = pddl_names(&object_names, "o", &mut taken);
    let node_of = |n: &str| l0.find(n).map(|i| nodes[i as usize].clone());
    let object_of = |o: &str| {
        object_names
            .iter()
            .position(|x| x == o)
            .map(|i| objects[i].clone())
    };
    let (mut tasks, mut goals) = (Vec::new(), Vec::new());
    for (lit, text) in goal.literals.iter().zip(&goal.literal_texts) {
        let (name, arity) = lit.fluent.functor().ok_or("the goal is not a fluent")?;
        let args: Vec<String> = lit.fluent.args().iter().map(crate::goal::written).collect();
        let unknown_object = || format!("goal `{text}`: unknown object");
        let unknown_node = || format!("goal `{text}`: unknown node");
        let (task, goal_hddl) = match (lit.positive, name.as_str(), arity) {
            (true, "Reported", 1) => {
                let o = object_of(&args[0]).ok_or_else(unknown_object)?;
                (format!("(fetch-report {o})"), format!("(reported {o})"))
            }
            (true, "Found", 1) => {
                let o = object_of(&args[0]).ok_or_else(unknown_object)?;
                (format!("(find {o})"), format!("(found {o})"))
            }
            (true, "At", 1) => {
                let n = node_of(&args[0]).ok_or_else(unknown_node)?;
                (format!("(goto {n})"), format!("(at {n})"))
            }
            (true, "Delivered", 2) => {
                let o = object_of(&args[0]).ok_or_else(unknown_object)?;
                let n = node_of(&args[1]).ok_or_else(unknown_node)?;
                (format!("(deliver {o} {n})"), format!("(delivered {o} {n})"))
            }
            _ => {
                return Err(format!(
                    "goal `{text}`: HDDL export knows Reported(O), Found(O), At(N), Delivered(O, N)"
                ));
            }
        };
        tasks.push(task);
        goals.push(goal_hddl);
    }
    let subtasks: Vec<String> = tasks
        .iter()
        .enumerate()
        .map(|(i, t)| format!("(task{i} {t})"))
        .collect();
    let goal_hddl = match goals.as_slice() {
        [one] => one.clone(),
        many => format!("(and {})", many.join(" ")),
    };
    let mut p = String::new();
    let _ = writeln!(
        p,
        ";; Goal {} on a world of {} rooms, {} spaces, {} nodes.",
        goal.text,
        rooms.len(),
        spaces.len(),
        nodes.len()
    );
    let _ = writeln!(p, "(define (problem task) (:domain hipawo-htn)");
    p.push_str("  (:objects");
    for (list, ty) in [
        (&nodes, "node"),
        (&spaces, "space"),
        (&rooms, "room"),
        (&objects, "item"),
    ] {
        if list.is_empty() {
            continue;
        }
        for (i, n) in list.iter().enumerate() {
            if i % 16 == 0 {
                p.push_str("\n   ");
            }
            let _ = write!(p, " {n}");
        }
        let _ = write!(p, " - {ty}");
    }
    p.push_str(")\n");
    let _ = writeln!(
        p,
        "  (:htn :parameters () :ordered-subtasks (and {}))",
        subtasks.join(" ")
    );
    p.push_str("  (:init\n");
    let (start, home) = (&nodes[model.start as usize], &nodes[model.home as usize]);
    let _ = writeln!(p, "    (at {start}) (home {home}) (hand-empty)");
    for (a, list) in model.edges.iter().enumerate() {
        for &(b, _) in list {
            let _ = writeln!(p, "    (adjacent {} {})", nodes[a], nodes[b as usize]);
        }
    }
    for (n, &s) in l1.of_node.iter().enumerate() {
        let _ = writeln!(p, "    (node-in {} {})", nodes[n], spaces[s as usize]);
    }
    for (s, &r) in l1.parent.iter().enumerate() {
        let _ = writeln!(p, "    (space-in {} {})", spaces[s], rooms[r as usize]);
    }
    for (i, (_, n)) in model.object_list.iter().enumerate() {
        let _ = writeln!(p, "    (item-at {} {})", objects[i], nodes[*n as usize]);
    }
    let _ = writeln!(p, "  )\n  (:goal {goal_hddl}))");
    Ok(PddlTask {
        domain: DOMAIN.to_string(),
        problem: p,
    })
}
