//! Golden tests: the paper's walk-throughs give exactly the expected plan trees.
//!
//! - Figure 4 (§5): At(n8) from n1, three levels. L2: [GotoRoom(r1, r2), GotoGoalSpace];
//!   L1: GotoRoom(r1, r2) → GotoSpace(s1, s2), GotoGoalSpace → GotoSpace(s2, s3),
//!   GotoGoalNode; L0: GotoSpace(s1, s2) → GoToNode n1→n2, n2→n4, n4→n6, GotoSpace(s2,
//!   s3) → n6→n7, n7→n8, each a Turn and a Goto; GotoGoalNode refines to nothing.
//! - Figure 6 (§6): Reported(cup) from n4, two levels. L1: [GotoSpace(s2, s3),
//!   FindObject(cup), GotoSpace(s3, s2), Report(cup)]; the robot visits n4, n5, n7, n5, n4.
//!
//! The trees keep every decomposition the planner made; a recursive decomposition is
//! shown flat (the steps of `GotoEntryNode` as one list under it). They are golden files
//! under `tests/snapshots/`; `INSTA_UPDATE=always cargo test` rewrites them.

use hipawo_refine::{Limits, PlanReport, PlannerKind, Status, parse_goal, plan};
use jah_domain::{WorldModel, load_hierarchy};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run(domain: &str, levels: Option<usize>, world: &str, goal: &str) -> PlanReport {
    let mut h = load_hierarchy(&root().join("domains").join(domain)).unwrap();
    if let Some(n) = levels {
        h = h.lowest(n).unwrap();
    }
    let w = world_model::world::load_world(&root().join("domains/worlds").join(world)).unwrap();
    let model = WorldModel::new(w);
    let goal = parse_goal(goal, &model).unwrap();
    let r = plan(&h, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
    assert_eq!(r.status, Status::Found, "{:?}", r.reason);
    r
}

/// The level-`level` steps of a tree, in order.
fn steps_at(
    t: &hipawo_refine::TreeNode,
    level: usize,
    primitive_names: &[&str],
    out: &mut Vec<String>,
) {
    for c in &t.children {
        let name = c.action.functor().unwrap().0.as_str().to_owned();
        if c.level == level && primitive_names.contains(&name.as_str()) {
            out.push(c.action.to_string());
        } else {
            steps_at(c, level, primitive_names, out);
        }
    }
}

fn visited(r: &PlanReport, start: &str) -> Vec<String> {
    let mut v = vec![start.to_owned()];
    for p in &r.primitives {
        if p.functor().unwrap().0.as_str() == "Goto" {
            v.push(p.args()[0].to_string());
        }
    }
    v
}

#[test]
fn figure_4_walk_through() {
    let r = run("navigation", None, "figure4.ron", "At(n8)");
    let tree = r.tree.as_ref().unwrap();
    let mut l2 = Vec::new();
    steps_at(tree, 2, &["GotoRoom", "GotoGoalSpace"], &mut l2);
    assert_eq!(l2, ["GotoRoom(r1, r2)", "GotoGoalSpace(n8)"]);
    let mut l1 = Vec::new();
    steps_at(tree, 1, &["GotoSpace", "GotoGoalNode"], &mut l1);
    assert_eq!(
        l1,
        ["GotoSpace(s1, s2)", "GotoSpace(s2, s3)", "GotoGoalNode(n8)"]
    );
    assert_eq!(visited(&r, "n1"), ["n1", "n2", "n4", "n6", "n7", "n8"]);
    insta::assert_snapshot!("figure_4_tree", tree.text());
}

#[test]
fn figure_6_plan() {
    let r = run("fetch-report", Some(2), "figure6.ron", "Reported(cup)");
    let tree = r.tree.as_ref().unwrap();
    assert_eq!(tree.action.to_string(), "FindObjandReport(cup)");
    assert_eq!(tree.level, 1);
    let mut l1 = Vec::new();
    steps_at(tree, 1, &["GotoSpace", "FindObject", "Report"], &mut l1);
    assert_eq!(
        l1,
        [
            "GotoSpace(s2, s3)",
            "FindObject(cup)",
            "GotoSpace(s3, s2)",
            "Report(cup)"
        ]
    );
    assert_eq!(visited(&r, "n4"), ["n4", "n5", "n7", "n5", "n4"]);
    insta::assert_snapshot!("figure_6_tree", tree.text());
}

#[test]
fn figure_6_with_rooms_above_gives_the_same_primitives() {
    let two = run("fetch-report", Some(2), "figure6.ron", "Reported(cup)");
    let three = run("fetch-report", None, "figure6.ron", "Reported(cup)");
    assert_eq!(two.primitives, three.primitives);
    assert_eq!(three.tree.as_ref().unwrap().level, 2);
}

#[test]
fn expansions_are_deterministic() {
    let a = run("fetch-report", None, "figure6.ron", "Reported(cup)");
    let b = run("fetch-report", None, "figure6.ron", "Reported(cup)");
    assert_eq!(a.stats.expansions, b.stats.expansions);
    assert_eq!(a.primitives, b.primitives);
}

/// The plans of the new domains on the shipped house, as golden trees: several goals in
/// the order the planner chose (tidy, inspect) and the detour through two locked rooms
/// (doors).
#[test]
fn plans_of_the_task_domains() {
    for (name, domain, world, goal) in [
        (
            "tidy_tree",
            "tidy",
            "house.ron",
            "ObjectAt(cup, h1), ObjectAt(book, k1)",
        ),
        (
            "inspect_tree",
            "inspect",
            "house.ron",
            "Inspected(cup), Inspected(book), Inspected(plate)",
        ),
        ("doors_tree", "doors", "locked-house.ron", "Reported(cup)"),
    ] {
        let r = run(domain, None, world, goal);
        insta::assert_snapshot!(name, r.tree.as_ref().unwrap().text());
    }
}

/// The tree's leaves are the primitives, in execution order, whatever the plan's shape.
#[test]
fn tree_leaves_are_the_primitives_in_order() {
    fn leaves(t: &hipawo_refine::TreeNode, out: &mut Vec<String>) {
        if t.primitive {
            out.push(t.action.to_string());
        }
        for c in &t.children {
            leaves(c, out);
        }
    }
    for (domain, world, goal) in [
        ("fetch-report", "figure6.ron", "Reported(cup)"),
        ("doors", "locked-house.ron", "Reported(cup)"),
        (
            "inspect",
            "house.ron",
            "Inspected(cup), Inspected(book), Inspected(plate)",
        ),
        ("tidy", "house.ron", "ObjectAt(cup, h1), ObjectAt(book, k1)"),
    ] {
        let r = run(domain, None, world, goal);
        let mut got = Vec::new();
        leaves(r.tree.as_ref().unwrap(), &mut got);
        let want: Vec<String> = r.primitives.iter().map(|p| p.to_string()).collect();
        assert_eq!(got, want, "{domain}");
    }
}

/// The deterministic work of each planner on the paper's worlds, as a golden table:
/// status, resolution steps, AEC calls, facts generated and primitives (a budget of
/// steps, not of time, so that the table is the same on every machine).
#[test]
fn step_counts_of_the_paper_worlds() {
    let limits = Limits {
        timeout: None,
        max_steps: Some(300_000),
        ..Limits::default()
    };
    let mut table = String::from(
        "world | domain | goal | planner | levels | status | steps | calls | facts | primitives\n",
    );
    for (world, domain, goal) in [
        ("figure4.ron", "navigation", "At(n8)"),
        ("figure6.ron", "fetch-report", "Reported(cup)"),
        ("figure7.ron", "fetch-report", "Reported(p11)"),
        ("figure10.ron", "fetch-report", "Reported(p21)"),
    ] {
        let h = load_hierarchy(&root().join("domains").join(domain)).unwrap();
        let w = world_model::world::load_world(&root().join("domains/worlds").join(world)).unwrap();
        let model = WorldModel::new(w);
        let g = parse_goal(goal, &model).unwrap();
        for planner in [
            PlannerKind::Hipawo,
            PlannerKind::Hp,
            PlannerKind::Ca,
            PlannerKind::Flat,
        ] {
            for levels in [None, Some(2)] {
                let h = match levels {
                    Some(n) => h.lowest(n).unwrap(),
                    None => h.clone(),
                };
                let r = plan(&h, &model, &g, planner, &limits).unwrap();
                table += &format!(
                    "{world} | {domain} | {goal} | {} | {} | {} | {} | {} | {} | {}\n",
                    planner.name(),
                    h.levels.len(),
                    r.status.as_str(),
                    r.stats.expansions,
                    r.stats.subproblems,
                    r.stats.facts,
                    r.primitives.len()
                );
            }
        }
    }
    insta::assert_snapshot!("step_counts", table);
}
