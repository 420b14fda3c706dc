//! Tasks a domain states beyond the paper's: several goals (tidy, inspect), an initial
//! state and world facts (doors: locked rooms, keys elsewhere), detours found by
//! abduction, impossible variants answered honestly, validation of any domain's plans.

use hipawo_refine::{
    Limits, PlanFile, PlanReport, PlannerKind, Status, Validated, Worlds, parse_goal, plan,
    validate,
};
use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
use std::path::{Path, PathBuf};
use std::time::Duration;
use world_model::world::{CheckedWorld, World, check_world, load_world};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn domain(name: &str, levels: Option<usize>) -> Hierarchy {
    let h = load_hierarchy(&root().join("domains").join(name)).unwrap();
    match levels {
        Some(n) => h.lowest(n).unwrap(),
        None => h,
    }
}

fn world(name: &str) -> CheckedWorld {
    load_world(&root().join("domains/worlds").join(name)).unwrap()
}

/// The locked house with one lock only: the study, opened by key1 from the kitchen.
fn one_lock() -> CheckedWorld {
    let mut w: World = world("locked-house.ron").into_world();
    w.initially = vec!["Locked(study)".into()];
    w.facts = vec!["KeyOf(key1, study)".into()];
    check_world(w, "one-lock").unwrap()
}

fn run(
    h: &Hierarchy,
    w: &CheckedWorld,
    goal: &str,
    planner: PlannerKind,
    timeout: Duration,
) -> (PlanReport, WorldModel) {
    let model = WorldModel::new(w.clone());
    let goal = parse_goal(goal, &model).unwrap();
    let limits = Limits {
        timeout: Some(timeout),
        ..Limits::default()
    };
    (plan(h, &model, &goal, planner, &limits).unwrap(), model)
}

/// `r`'s plan checked as `hipawo validate` checks it.
fn check(h: &Hierarchy, model: &WorldModel, r: &PlanReport) -> Result<Validated, String> {
    let file = PlanFile::of_report(r, &h.name);
    let worlds = Worlds {
        first: model,
        then: Vec::new(),
    };
    validate(h, &worlds, &file)
        .map_err(|e| e.to_string())?
        .map_err(|e| e.to_string())
}

const TASKS: [(&str, &str, &str); 4] = [
    ("tidy", "house.ron", "ObjectAt(cup, h1), ObjectAt(book, k1)"),
    (
        "inspect",
        "house.ron",
        "Inspected(cup), Inspected(book), Inspected(plate)",
    ),
    ("doors", "locked-house.ron", "Reported(cup)"),
    ("doors", "one-lock", "Reported(cup)"),
];

fn task_world(name: &str) -> CheckedWorld {
    if name == "one-lock" {
        one_lock()
    } else {
        world(name)
    }
}

#[test]
fn new_domains_plan_and_validate_with_hipawo_and_hp() {
    for (d, w, goal) in TASKS {
        for levels in [None, Some(2)] {
            // The chain of two locks is a detour of a dozen steps over spaces: beyond
            // the budget when spaces are the highest level (noted in docs/hipawo.md).
            if w == "locked-house.ron" && levels == Some(2) {
                continue;
            }
            let h = domain(d, levels);
            for planner in [PlannerKind::Hipawo, PlannerKind::Hp] {
                let (r, model) = run(&h, &task_world(w), goal, planner, Duration::from_secs(20));
                let context = format!("{d} on {w}, levels {levels:?}, {}", planner.name());
                assert_eq!(r.status, Status::Found, "{context}: {:?}", r.reason);
                let v = check(&h, &model, &r).unwrap_or_else(|e| panic!("{context}: {e}"));
                assert!(v.primitives > 5 && v.distance > 0.0, "{context}");
            }
        }
    }
}

#[test]
fn the_baselines_plans_validate_where_their_budget_allows() {
    let mut found = 0;
    for (d, w, goal) in TASKS {
        let h = domain(d, None);
        for planner in [PlannerKind::Ca, PlannerKind::Flat] {
            let (r, model) = run(&h, &task_world(w), goal, planner, Duration::from_secs(2));
            match r.status {
                Status::Found => {
                    found += 1;
                    check(&h, &model, &r).unwrap_or_else(|e| panic!("{d} {w} {planner:?}: {e}"));
                }
                status => assert_eq!(status, Status::BudgetExhausted, "{d} {w} {planner:?}"),
            }
        }
    }
    // CA plans tidy and inspect (one search over every node).
    assert!(found >= 2, "{found}");
}

#[test]
fn the_detour_through_two_locked_rooms_is_found_by_abduction() {
    let h = domain("doors", None);
    let (r, model) = run(
        &h,
        &world("locked-house.ron"),
        "Reported(cup)",
        PlannerKind::Hipawo,
        Duration::from_secs(20),
    );
    assert_eq!(r.status, Status::Found, "{:?}", r.reason);
    check(&h, &model, &r).unwrap();
    let names: Vec<String> = r.primitives.iter().map(|p| p.to_string()).collect();
    let at = |p: &str| {
        names
            .iter()
            .position(|n| n == p)
            .unwrap_or_else(|| panic!("{p} not in {names:?}"))
    };
    // key1 from the kitchen opens the store, where key2 opens the study with the cup.
    assert!(at("PickUp(key1)") < at("OpenLock(store)"));
    assert!(at("OpenLock(store)") < at("PickUp(key2)"));
    assert!(at("PickUp(key2)") < at("OpenLock(study)"));
    assert!(at("OpenLock(study)") < at("RecgObject(cup)"));
    // The domain has no method that fetches a key: the highest level abduced the steps.
    let tree = r.tree.as_ref().unwrap();
    let top: Vec<String> = tree.children.iter().map(|c| c.action.to_string()).collect();
    assert!(top.contains(&"UnlockRoom(store)".to_owned()), "{top:?}");
    assert!(top.contains(&"TakeInRoom(key2)".to_owned()), "{top:?}");
}

#[test]
fn impossible_variants_answer_with_no_plan() {
    // A key behind its own door: key2 opens the study and lies in it.
    let mut w = world("locked-house.ron").into_world();
    w.objects
        .iter_mut()
        .find(|o| o.name == "key2")
        .unwrap()
        .node = "s1".into();
    let behind = check_world(w, "behind").unwrap();
    let h = domain("doors", None);
    let (r, _) = run(
        &h,
        &behind,
        "Reported(cup)",
        PlannerKind::Hipawo,
        Duration::from_secs(10),
    );
    assert_eq!(r.status, Status::NoPlan, "{:?}", r.reason);
    assert!(
        r.reason
            .as_deref()
            .unwrap()
            .contains("relaxed reachability"),
        "{:?}",
        r.reason
    );
    // An object in a room no door leads to.
    let mut w = world("house.ron").into_world();
    w.rooms.push("attic".into());
    w.spaces.push(world_model::world::Space {
        name: "attic".into(),
        room: "attic".into(),
    });
    w.nodes.push(world_model::world::Node {
        name: "a1".into(),
        space: "attic".into(),
        x: 10.0,
        y: 10.0,
        clearance: None,
    });
    w.objects.push(world_model::world::Object {
        name: "box".into(),
        node: "a1".into(),
    });
    let attic = check_world(w, "attic").unwrap();
    for d in ["inspect", "tidy"] {
        let goal = if d == "inspect" {
            "Inspected(cup), Inspected(box)"
        } else {
            "ObjectAt(box, h1)"
        };
        let (r, _) = run(
            &domain(d, None),
            &attic,
            goal,
            PlannerKind::Hipawo,
            Duration::from_secs(10),
        );
        assert_eq!(r.status, Status::NoPlan, "{d}: {:?}", r.reason);
    }
    // The robot in the attic, for every planner: the flat search, abducing primitives on
    // the L0 world, runs into its depth bound (no move leaves the attic); the proof after
    // it answers.
    let mut w = attic.into_world();
    w.robot.node = "a1".into();
    let shut_in = check_world(w, "shut-in").unwrap();
    for planner in [
        PlannerKind::Hipawo,
        PlannerKind::Hp,
        PlannerKind::Ca,
        PlannerKind::Flat,
    ] {
        let (r, _) = run(
            &domain("navigation", None),
            &shut_in,
            "At(h1)",
            planner,
            Duration::from_secs(10),
        );
        assert_eq!(r.status, Status::NoPlan, "{planner:?}: {:?}", r.reason);
        assert!(r.primitives.is_empty());
        // The answer says why: the robot's node has no edge.
        let reason = r.reason.as_deref().unwrap_or_default();
        assert!(reason.contains("`a1` has no edge"), "{planner:?}: {reason}");
    }
    // One object wanted at two places: nothing proves it impossible short of searching
    // every plan, so the budget ends it — without a plan.
    let (r, _) = run(
        &domain("tidy", None),
        &world("house.ron"),
        "ObjectAt(cup, h1), ObjectAt(cup, k1)",
        PlannerKind::Hipawo,
        Duration::from_millis(800),
    );
    assert_eq!(r.status, Status::BudgetExhausted, "{:?}", r.reason);
    assert!(r.primitives.is_empty());
    assert_eq!(r.stats.budget.as_deref(), Some("time"));
}

#[test]
fn a_goal_of_one_object_already_in_place_needs_no_step() {
    let h = domain("tidy", None);
    let (r, model) = run(
        &h,
        &world("house.ron"),
        "ObjectAt(cup, s3)",
        PlannerKind::Hipawo,
        Duration::from_secs(5),
    );
    assert_eq!(r.status, Status::Found, "{:?}", r.reason);
    assert!(r.primitives.is_empty());
    check(&h, &model, &r).unwrap();
}

/// Validation refuses a plan whose step's precondition does not hold, and one that
/// misses a literal of its goal.
#[test]
fn validation_refuses_broken_plans_of_any_domain() {
    for (d, w, goal) in TASKS {
        let h = domain(d, None);
        let (r, model) = run(
            &h,
            &task_world(w),
            goal,
            PlannerKind::Hipawo,
            Duration::from_secs(20),
        );
        let mut file = PlanFile::of_report(&r, d);
        let worlds = Worlds {
            first: &model,
            then: Vec::new(),
        };
        assert!(validate(&h, &worlds, &file).unwrap().is_ok(), "{d}");
        // Each non-motion step swapped with the step before it.
        let roles = &h.roles;
        let mut refused = 0;
        for i in 1..file.primitives.len() {
            if roles.is_motion(&file.primitives[i].action) {
                continue;
            }
            let mut swapped = file.clone();
            swapped.primitives.swap(i - 1, i);
            if swapped.primitives[i - 1] == swapped.primitives[i] {
                continue;
            }
            // Refused: a precondition fails there, or the goal does not hold at the end.
            let e = validate(&h, &worlds, &swapped)
                .unwrap()
                .expect_err(&format!("{d}: swapping steps {} and {i}", i - 1));
            assert!(
                e.step <= i || e.step == swapped.primitives.len(),
                "{d}: {e}"
            );
            refused += 1;
        }
        assert!(refused >= 2, "{d}: {refused} swaps tried");
        // A goal literal the plan does not achieve.
        let extra = match d {
            "tidy" => "ObjectAt(plate, h2)",
            "inspect" => "Inspected(vase)",
            _ => "Reported(book)",
        };
        file.goal = format!("{goal}, {extra}");
        let e = validate(&h, &worlds, &file).unwrap().unwrap_err();
        assert_eq!(e.step, file.primitives.len(), "{d}: {e}");
        assert!(e.message.contains(extra), "{d}: {e}");
    }
}

/// Every shipped domain's plans validate, whichever planner made them.
#[test]
fn every_shipped_domain_and_planner_gives_plans_that_validate() {
    let floors = {
        let p = world_model::synthetic::BuildingParams {
            rooms: (2, 2),
            room_nodes: (3, 3),
            floors: 2,
            seed: 5,
            ..Default::default()
        };
        check_world(world_model::synthetic::building(&p), "floors").unwrap()
    };
    let cases: [(&str, CheckedWorld, &str); 7] = [
        ("navigation", world("figure4.ron"), "At(n8)"),
        ("fetch-report", world("figure6.ron"), "Reported(cup)"),
        ("deliver", world("figure6.ron"), "Delivered(book, n9)"),
        ("fetch-report-floors", floors, "Reported(cup)"),
        ("tidy", world("house.ron"), "ObjectAt(plate, h2)"),
        (
            "inspect",
            world("house.ron"),
            "Inspected(vase), Inspected(plate)",
        ),
        ("doors", one_lock(), "Reported(cup)"),
    ];
    let mut found = 0;
    for (d, w, goal) in cases {
        let h = domain(d, None);
        for planner in [
            PlannerKind::Hipawo,
            PlannerKind::Hp,
            PlannerKind::Ca,
            PlannerKind::Flat,
        ] {
            let (r, model) = run(&h, &w, goal, planner, Duration::from_secs(2));
            if matches!(planner, PlannerKind::Hipawo | PlannerKind::Hp) {
                assert_eq!(r.status, Status::Found, "{d} {planner:?}: {:?}", r.reason);
            }
            if r.status == Status::Found {
                found += 1;
                check(&h, &model, &r).unwrap_or_else(|e| panic!("{d} {planner:?}: {e}"));
            }
        }
    }
    assert!(found >= 20, "{found} plans");
}
