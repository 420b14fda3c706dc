//! The PDDL and HDDL exports: the HiPAWO plan of a task, read as moves, is a plan of the
//! exported flat problem (each move between `adjacent` nodes, the object recognised where
//! the problem puts it, spoken at home); the HDDL problem places every node in exactly
//! one space and every space in one room, and its domain uses only tasks and actions it
//! declares.

use hipawo_refine::{Limits, PlannerKind, Status, hddl, parse_goal, pddl, plan};
use jah_domain::{WorldModel, load_hierarchy};
use std::collections::{HashMap, HashSet};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn model(world: &str) -> WorldModel {
    WorldModel::new(
        world_model::world::load_world(&root().join("domains/worlds").join(world)).unwrap(),
    )
}

/// The ground atoms `(name a b …)` of a problem's `:init`.
fn init_atoms(problem: &str) -> HashSet<Vec<String>> {
    let init = &problem[problem.find("(:init").unwrap() + 6..problem.find("(:goal").unwrap()];
    init.split('(')
        .filter_map(|a| {
            let a = a.split(')').next()?.trim();
            (!a.is_empty()).then(|| a.split_whitespace().map(str::to_owned).collect())
        })
        .collect()
}

fn atom(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|s| s.to_string()).collect()
}

#[test]
fn the_hipawo_plan_solves_the_exported_flat_problem() {
    for (world, goal, object) in [
        ("figure6.ron", "Reported(cup)", "cup"),
        ("figure7.ron", "Reported(p13)", "p13"),
        ("figure10.ron", "Reported(p41)", "p41"),
    ] {
        let m = model(world);
        let g = parse_goal(goal, &m).unwrap();
        let task = pddl::export(&m, &g, false).unwrap();
        assert!(
            task.problem
                .contains(&format!("(:goal (reported {object}))"))
        );
        let init = init_atoms(&task.problem);
        let h = load_hierarchy(&root().join("domains/fetch-report")).unwrap();
        let r = plan(&h, &m, &g, PlannerKind::Hipawo, &Limits::default()).unwrap();
        assert_eq!(r.status, Status::Found);
        let home = m.levels[0].names[m.start as usize].to_owned();
        assert!(init.contains(&atom(&["at", &home])) && init.contains(&atom(&["home", &home])));
        let (mut at, mut found) = (home.clone(), false);
        for p in &r.primitives {
            let (name, _) = p.functor().unwrap();
            let args: Vec<String> = p.args().iter().map(|a| a.to_string()).collect();
            match name.as_str() {
                "Goto" => {
                    assert!(
                        init.contains(&atom(&["adjacent", &at, &args[0]])),
                        "{world}: no (adjacent {at} {})",
                        args[0]
                    );
                    at = args[0].clone();
                }
                "RecgObject" => {
                    assert!(
                        init.contains(&atom(&["item-at", object, &at])),
                        "{world}: {object} not at {at}"
                    );
                    found = true;
                }
                "Speak" => assert!(found && at == home, "{world}: spoke at {at}"),
                _ => {}
            }
        }
        assert!(found && at == home, "{world}");
    }
}

#[test]
fn the_hddl_export_states_the_hierarchy_and_declares_what_it_uses() {
    for world in ["figure4.ron", "figure6.ron", "figure10.ron"] {
        let m = model(world);
        let goal = if world == "figure4.ron" {
            "At(n8)"
        } else {
            "Reported(cup)"
        };
        let goal = if world == "figure10.ron" {
            "Reported(p41)"
        } else {
            goal
        };
        let g = parse_goal(goal, &m).unwrap();
        let task = hddl::export(&m, &g).unwrap();
        let init = init_atoms(&task.problem);
        // Every node in exactly one space, every space in exactly one room, as the model has it.
        let mut space_of: HashMap<String, Vec<String>> = HashMap::new();
        let mut room_of: HashMap<String, Vec<String>> = HashMap::new();
        for a in &init {
            match a[0].as_str() {
                "node-in" => space_of.entry(a[1].clone()).or_default().push(a[2].clone()),
                "space-in" => room_of.entry(a[1].clone()).or_default().push(a[2].clone()),
                _ => {}
            }
        }
        let [l0, l1, l2, _] = &*m.levels;
        assert_eq!(space_of.len(), l0.len(), "{world}");
        assert_eq!(room_of.len(), l1.len(), "{world}");
        for (n, name) in l0.names.iter().enumerate() {
            let s = l1.names[l1.of_node[n] as usize];
            assert_eq!(space_of[*name], vec![s.to_owned()], "{world}: {name}");
            let r = l2.names[l1.parent[l1.of_node[n] as usize] as usize];
            assert_eq!(room_of[s], vec![r.to_owned()], "{world}: {s}");
        }
        // The initial task network names a declared task.
        let htn = &task.problem[task.problem.find("(:htn").unwrap()..];
        let first = htn
            .split("(task0 (")
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap();
        let tasks: HashSet<&str> = task
            .domain
            .match_indices("(:task ")
            .map(|(i, _)| task.domain[i + 7..].split_whitespace().next().unwrap())
            .collect();
        let actions: HashSet<&str> = task
            .domain
            .match_indices("(:action ")
            .map(|(i, _)| task.domain[i + 9..].split_whitespace().next().unwrap())
            .collect();
        assert!(tasks.contains(first), "{world}: {first}");
        // Every method decomposes a declared task into declared tasks and actions.
        let mut methods = 0;
        for (i, _) in task.domain.match_indices("(:method ") {
            methods += 1;
            let body = &task.domain[i..];
            let body = &body[..body[1..].find("(:").map_or(body.len(), |j| j + 1)];
            let of = body
                .split(":task (")
                .nth(1)
                .unwrap()
                .split_whitespace()
                .next()
                .unwrap();
            assert!(tasks.contains(of), "method of undeclared task {of}");
            for sub in body.split("(t").skip(1) {
                let Some(rest) = sub.split_once(" (") else {
                    continue;
                };
                if !rest.0.chars().all(|c| c.is_ascii_digit()) {
                    continue;
                }
                let name = rest.1.split_whitespace().next().unwrap();
                assert!(
                    tasks.contains(name) || actions.contains(name),
                    "subtask {name} undeclared"
                );
            }
        }
        assert!(methods >= 9, "{methods} methods");
    }
}
