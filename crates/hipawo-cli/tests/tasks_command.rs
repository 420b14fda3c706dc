//! `hipawo plan` and `hipawo validate` on tasks beyond the paper's: several goals, fluents
//! that already hold, a start elsewhere, impossible tasks, world statements the domain
//! cannot take, change sets.

mod common;

use common::{fresh_dir, hipawo, json, repo};

use serde_json::Value;
use std::process::Output;

fn text(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr)
}

/// Plans with `args` (JSON), then validates the plan on `world` (with `extra` options).
fn plan_and_validate(world: &str, args: &[&str], extra: &[&str]) -> Value {
    let mut all = vec!["plan", "--world", world, "--format", "json"];
    all.extend_from_slice(args);
    let out = hipawo(&all);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let v = json(&out);
    // A folder per call: tests run at once.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = fresh_dir("tasks", &format!("validate-{call}")).join("plan.json");
    std::fs::write(&file, &out.stdout).unwrap();
    let mut check = vec![
        "validate",
        "--world",
        world,
        "--plan",
        file.to_str().unwrap(),
    ];
    check.extend_from_slice(extra);
    let out = hipawo(&check);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", text(&out));
    v
}

#[test]
fn several_goals_repeated_or_separated_by_commas() {
    let world = repo("domains/worlds/house.ron");
    for goal_args in [
        vec!["--goal", "Inspected(cup)", "--goal", "Inspected(book)"],
        vec!["--goal", "Inspected(cup), Inspected(book)"],
    ] {
        let mut args = vec!["--domain", "inspect"];
        args.extend(goal_args);
        let v = plan_and_validate(&world, &args, &[]);
        assert_eq!(v["goal"], "Inspected(cup), Inspected(book)");
        assert_eq!(
            v["goals"],
            serde_json::json!(["Inspected(cup)", "Inspected(book)"])
        );
        assert_eq!(v["domain"], "inspect");
    }
}

#[test]
fn fluents_that_hold_and_a_start_elsewhere() {
    let world = repo("domains/worlds/figure6.ron");
    // The cup was found already: only the way back and the report are left.
    let v = plan_and_validate(
        &world,
        &[
            "--goal",
            "Reported(cup)",
            "--holds",
            "Found(cup)",
            "--from",
            "n7:180",
        ],
        &[],
    );
    assert_eq!(v["holds"], serde_json::json!(["Found(cup)"]));
    assert_eq!(
        v["from"],
        serde_json::json!({"node": "n7", "heading": 180.0})
    );
    let actions: Vec<&str> = v["primitives"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["action"].as_str().unwrap())
        .collect();
    assert!(!actions.contains(&"RecgObject"), "{actions:?}");
    assert_eq!(actions.last(), Some(&"Speak"));
    // Facing n5 from n7 (heading 180): the first move needs no turn.
    assert_eq!(v["primitives"][0]["action"], "Goto");
    // A bad --from, a bad --holds: exit 2.
    for (option, value, message) in [
        ("--from", "n99", "`n99` is not a node of the world"),
        ("--from", "n7:east", "`east` is not a heading"),
        ("--holds", "Found(cup", "closing `)`"),
        ("--holds", "Flying(cup)", "declares a fluent `Flying/1`"),
    ] {
        let out = hipawo(&[
            "plan",
            "--world",
            &world,
            "--goal",
            "Reported(cup)",
            option,
            value,
        ]);
        assert_eq!(out.status.code(), Some(2), "{option} {value}");
        assert!(
            text(&out).contains(message),
            "{option} {value}: {}",
            text(&out)
        );
    }
}

#[test]
fn impossible_tasks_end_with_exit_1_and_no_plan() {
    let dir = fresh_dir("tasks", "impossible");
    // The key to the study lies in the study.
    let locked = std::fs::read_to_string(repo("domains/worlds/locked-house.ron"))
        .unwrap()
        .replace(
            "(name: \"key2\", node: \"t2\")",
            "(name: \"key2\", node: \"s1\")",
        );
    let world = dir.join("behind.ron");
    std::fs::write(&world, locked).unwrap();
    let out = hipawo(&[
        "plan",
        "--world",
        world.to_str().unwrap(),
        "--domain",
        "doors",
        "--goal",
        "Reported(cup)",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let v = json(&out);
    assert_eq!(v["status"], "no_plan");
    assert_eq!(v["primitives"], serde_json::json!([]));
    // A fluent and its negation: no state has both, whichever planner (at once, not when
    // a budget runs out).
    for planner in ["hipawo", "hp", "ca", "flat"] {
        let out = hipawo(&[
            "plan",
            "--world",
            &repo("domains/worlds/house.ron"),
            "--domain",
            "inspect",
            "--goal",
            "Inspected(cup), not Inspected(book), not Inspected(cup)",
            "--planner",
            planner,
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(1), "{planner}: {}", text(&out));
        let v = json(&out);
        assert_eq!(v["status"], "no_plan", "{planner}: {v}");
        assert_eq!(v["stats"]["expansions"], 0, "{planner}: {v}");
        assert!(
            v["reason"]
                .as_str()
                .unwrap()
                .contains("`Inspected(cup)` and `not Inspected(cup)`"),
            "{planner}: {v}"
        );
    }
    // One object wanted at two places: the budget ends it.
    let out = hipawo(&[
        "plan",
        "--world",
        &repo("domains/worlds/house.ron"),
        "--domain",
        "tidy",
        "--goal",
        "ObjectAt(cup, h1), ObjectAt(cup, k1)",
        "--timeout-ms",
        "500",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let v = json(&out);
    assert_eq!(v["status"], "budget_exhausted");
    assert_eq!(v["budget"], "time");
    assert!(v["reason"].as_str().unwrap().contains("at level L"), "{v}");
}

#[test]
fn world_statements_the_domain_cannot_take_are_refused() {
    // Locked rooms for a domain without locks: its plan would walk through them.
    let out = hipawo(&[
        "plan",
        "--world",
        &repo("domains/worlds/locked-house.ron"),
        "--goal",
        "Reported(cup)",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let t = text(&out);
    assert!(t.contains("locked-house.ron:51:17: `Locked(store)`"), "{t}");
    assert!(
        t.contains("no level of domain `fetch-report` declares a fluent `Locked/1`"),
        "{t}"
    );
}

#[test]
fn change_sets_apply_to_the_world_as_it_is_read() {
    let dir = fresh_dir("tasks", "changes");
    let changes = dir.join("c.json");
    // The hall is cut between its two spaces; the cup moved to the kitchen.
    std::fs::write(
        &changes,
        r#"{"blocked_edges": [["h3", "h4"]], "moved_objects": {"book": "k3"}}"#,
    )
    .unwrap();
    let world = repo("domains/worlds/house.ron");
    let changed = dir.join("w2.json");
    let out = hipawo(&[
        "world",
        "apply",
        "--world",
        &world,
        "--changes",
        changes.to_str().unwrap(),
        "--out",
        changed.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let w: Value = serde_json::from_str(&std::fs::read_to_string(&changed).unwrap()).unwrap();
    let edges = w["edges"].as_array().unwrap();
    assert!(!edges.contains(&serde_json::json!(["h3", "h4"])));
    assert!(
        w["objects"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!({"name": "book", "node": "k3"}))
    );
    // The same through --changes: the book found in the kitchen, validated on the
    // changed world.
    let v = plan_and_validate(
        &world,
        &[
            "--domain",
            "inspect",
            "--goal",
            "Inspected(book)",
            "--changes",
            changes.to_str().unwrap(),
        ],
        &["--changes", changes.to_str().unwrap()],
    );
    let gotos: Vec<&str> = v["primitives"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["action"] == "Goto")
        .map(|p| p["args"][0].as_str().unwrap())
        .collect();
    assert_eq!(gotos.last(), Some(&"k3"));
    // Names the world does not have: exit 2 at the change set's line and column.
    std::fs::write(&changes, "{\"blocked_edges\": [[\"h3\", \"h9\"]]}").unwrap();
    let out = hipawo(&[
        "world",
        "show",
        "--world",
        &world,
        "--changes",
        changes.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("c.json:1:27: `h9` is not a node of the world"),
        "{}",
        text(&out)
    );
}

#[test]
fn a_domain_is_a_folder_or_its_manifest() {
    let out = hipawo(&[
        "plan",
        "--goal",
        "Reported(cup)",
        "--domain",
        &repo("domains/fetch-report/rooms.ron"),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("a domain is a folder holding `hierarchy.ron`"),
        "{}",
        text(&out)
    );
    let out = hipawo(&[
        "plan",
        "--goal",
        "Reported(cup)",
        "--domain",
        &repo("domains/fetch-report/hierarchy.ron"),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
}

#[test]
fn every_command_that_reads_a_world_applies_a_change_set() {
    let dir = fresh_dir("tasks", "changes-everywhere");
    let changes = dir.join("c.json");
    std::fs::write(&changes, r#"{"blocked_edges": [["n5", "n7"]]}"#).unwrap();
    let c = changes.to_str().unwrap();
    let world = repo("domains/worlds/figure6.ron");
    let d = dir.to_str().unwrap();
    let events = dir.join("e.json");
    std::fs::write(&events, "[]").unwrap();
    // With n5–n7 blocked the cup cannot be reached: each command sees the changed world.
    let plan = hipawo(&[
        "plan",
        "--world",
        &world,
        "--changes",
        c,
        "--goal",
        "Reported(cup)",
    ]);
    assert_eq!(plan.status.code(), Some(1), "{}", text(&plan));
    let sim = hipawo(&[
        "simulate",
        "--world",
        &world,
        "--changes",
        c,
        "--goal",
        "Reported(cup)",
        "--events",
        events.to_str().unwrap(),
    ]);
    assert_eq!(sim.status.code(), Some(1), "{}", text(&sim));
    // The files the others write differ from those of the world unchanged.
    let (w, g, p) = (
        format!("{d}/w.json"),
        format!("{d}/g.json"),
        format!("{d}/pddl"),
    );
    for (args, file) in [
        (vec!["world", "convert", "--out", w.as_str()], "w.json"),
        (
            vec![
                "world",
                "export",
                "--format",
                "nav2-route",
                "--out",
                g.as_str(),
            ],
            "g.json",
        ),
        (
            vec!["export-pddl", "--goal", "At(n9)", "--out", p.as_str()],
            "pddl/problem.pddl",
        ),
    ] {
        let mut written = Vec::new();
        for extra in [&["--changes", c][..], &[]] {
            let mut all = args.clone();
            all.extend(["--world", world.as_str()]);
            all.extend(extra);
            let out = hipawo(&all);
            assert_eq!(out.status.code(), Some(0), "{all:?}: {}", text(&out));
            written.push(std::fs::read_to_string(dir.join(file)).unwrap());
        }
        assert_ne!(written[0], written[1], "{file}");
        if file.ends_with(".pddl") {
            assert!(
                !written[0].contains("(adjacent n5 n7)") && written[1].contains("(adjacent n5 n7)")
            );
        }
    }
}

/// A user's domain whose goal takes no arguments: go to a charger and dock. Each level
/// writes its fluents of no arguments its own way (`Charged()`, `docked`, `docked()`).
fn charging_domain(dir: &std::path::Path) {
    let nav = |level: &str| repo(&format!("domains/navigation/{level}.ron"));
    let files = [
        (
            "hierarchy.ron",
            format!(
                r#"(name: "charge", description: "Dock at a charger: Charged.",
    levels: [
        (world: rooms, theories: ["{}", "rooms.ron"]),
        (world: spaces, theories: ["{}", "spaces.ron"]),
        (world: nodes, theories: ["{}", "nodes.ron"]),
    ],
    goals: ["Charged"])"#,
                nav("rooms"),
                nav("spaces"),
                nav("nodes")
            ),
        ),
        (
            "rooms.ron",
            r#"(name: "charge-L2", description: "", fluents: ["Charged"],
    primitives: ["DockInRoom(room)"], compounds: ["Charge"], statics: ["ChargerRoom(room)"],
    axioms: [
        "Happens(Charge(), T1, T3) <- ChargerRoom(R), Happens(TravelRooms(R), T1, T2), T2 < T3, Happens(DockInRoom(R), T3)",
        "Initiates(Charge(), Charged(), T)",
        "Initiates(DockInRoom(R), Charged(), T) <- HoldsAt(AtRoom(R), T), ChargerRoom(R)",
    ])"#
            .into(),
        ),
        (
            "spaces.ron",
            r#"(name: "charge-L1", description: "", fluents: ["Charged"],
    primitives: ["DockInSpace(space)"], compounds: ["DockInRoom(room)"],
    statics: ["ChargerSpace(space)", "InRoom(space, room)"],
    axioms: [
        "Happens(DockInRoom(R), T1, T3) <- ChargerSpace(S), InRoom(S, R), Happens(TravelSpaces(S), T1, T2), T2 < T3, Happens(DockInSpace(S), T3)",
        "Initiates(DockInSpace(S), Charged(), T) <- HoldsAt(AtSpace(S), T), ChargerSpace(S)",
    ])"#
            .into(),
        ),
        (
            "nodes.ron",
            r#"(name: "charge-L0", description: "", fluents: ["Charged", "docked"],
    primitives: ["Dock", "Charge2"], compounds: ["DockInSpace(space)"],
    statics: ["Charger(node)", "InSpace(node, space)"],
    axioms: [
        "Happens(DockInSpace(S), T1, T4) <- Charger(N), InSpace(N, S), Happens(TravelTo(N), T1, T2), T2 < T3, Happens(Dock(), T3), T3 < T4, Happens(Charge2(), T4)",
        "Initiates(Dock(), docked, T) <- HoldsAt(AtNode(N), T), Charger(N)",
        "Initiates(Charge2(), Charged(), T) <- HoldsAt(docked(), T)",
    ])"#
            .into(),
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
}

#[test]
fn a_fluent_of_no_arguments_is_one_fluent_however_written() {
    let dir = fresh_dir("tasks", "charging");
    charging_domain(&dir);
    let house = std::fs::read_to_string(repo("domains/worlds/house.ron")).unwrap();
    let world = dir.join("house.ron");
    std::fs::write(
        &world,
        house.replace(
            "    robot: (node: \"h3\", heading: 0.0),",
            "    robot: (node: \"h3\", heading: 0.0),\n    facts: [\"Charger(l4)\", \"ChargerSpace(living-east)\", \"ChargerRoom(living)\"],",
        ),
    )
    .unwrap();
    let (world, domain) = (world.to_str().unwrap(), dir.to_str().unwrap());
    let mut plans = Vec::new();
    for goal in ["Charged", "Charged()"] {
        let v = plan_and_validate(world, &["--domain", domain, "--goal", goal], &[]);
        assert_eq!(v["status"], "found", "{goal}: {v}");
        let actions: Vec<String> = v["primitives"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["action"].as_str().unwrap().to_owned())
            .collect();
        // To l4 in the living room's east space, then dock and charge there.
        assert_eq!(
            actions[actions.len() - 2..],
            ["Dock".to_owned(), "Charge2".to_owned()],
            "{goal}: {v}"
        );
        plans.push(v["primitives"].clone());
    }
    assert_eq!(plans[0], plans[1]);
    // Already charged: nothing to do, whichever way the fluent is written.
    for holds in ["Charged", "Charged()"] {
        let v = plan_and_validate(
            world,
            &["--domain", domain, "--goal", "Charged", "--holds", holds],
            &[],
        );
        assert_eq!(v["primitives"], serde_json::json!([]), "{holds}: {v}");
    }
}
