//! `hipawo repair` and `hipawo simulate` on the shipped office world: the executed part
//! kept, the changed parts refined again, a task with no way left answered `no_plan`
//! (exit 1), and every repaired plan and simulated trace valid under `hipawo validate`.

mod common;

use common::{fresh_dir, hipawo, json, repo};

use serde_json::Value;
use std::path::Path;
use std::process::Output;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// The plan of Reported(cup) on the office world, as a file in `dir`.
fn office_plan(dir: &Path) -> (String, Value) {
    let world = repo("domains/worlds/office.ron");
    let out = hipawo(&[
        "plan",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--format",
        "json",
    ]);
    assert!(out.status.success());
    let plan = json(&out);
    (write(dir, "plan.json", &plan.to_string()), plan)
}

fn validate(world: &str, plan: &str) -> Output {
    hipawo(&["validate", "--world", world, "--plan", plan])
}

#[test]
fn repair_keeps_the_done_part_refines_what_the_change_breaks_and_validates() {
    let dir = fresh_dir("acting", "repair");
    let world = repo("domains/worlds/office.ron");
    let (plan_path, plan) = office_plan(&dir);
    // The robot has driven three edges; the next space's way is blocked ahead of it.
    let changes = write(&dir, "c.json", r#"{"blocked_edges": [["n90", "n95"]]}"#);
    let out = hipawo(&[
        "repair",
        "--world",
        &world,
        "--plan",
        &plan_path,
        "--done",
        "6",
        "--changes",
        &changes,
        "--format",
        "json",
        "--compare-full",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let repaired = json(&out);
    assert_eq!(repaired["done"], 6);
    assert_eq!(repaired["status"], "found");
    let (old, new) = (
        plan["primitives"].as_array().unwrap(),
        repaired["primitives"].as_array().unwrap(),
    );
    assert_eq!(old[..6], new[..6], "the executed primitives are kept");
    assert_ne!(old, new);
    let repair = &repaired["repaired"][0];
    assert_eq!(repair["after"], 6);
    let subtrees = repair["subtrees"].as_array().unwrap();
    assert!(!subtrees.is_empty());
    for s in subtrees {
        assert_eq!(s["level"], 1, "refined again at L0: {s}");
        assert_eq!(s["whole"], false);
    }
    // Against a full replan from the same state.
    let full = &repair["full_replan"];
    assert_eq!(full["status"], "found");
    assert!(
        full["subproblems"].as_u64().unwrap() > repair["subproblems"].as_u64().unwrap(),
        "{repair}"
    );
    assert_eq!(
        repaired["events"][0]["changes"]["blocked_edges"][0],
        serde_json::json!(["n90", "n95"])
    );
    // Valid: the first 6 on the world as it was, the rest on the world as changed.
    let out_path = write(&dir, "repaired.json", &repaired.to_string());
    let v = validate(&world, &out_path);
    assert!(v.status.success(), "{}", String::from_utf8_lossy(&v.stdout));
    // The original plan is not, on the changed world.
    let v = hipawo(&[
        "validate",
        "--world",
        &world,
        "--plan",
        &plan_path,
        "--changes",
        &changes,
    ]);
    assert_eq!(v.status.code(), Some(1));
    // The text form says what was refined again.
    let text = hipawo(&[
        "repair",
        "--world",
        &world,
        "--plan",
        &plan_path,
        "--done",
        "6",
        "--changes",
        &changes,
    ]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.starts_with("after 6 primitives: `GotoSpace("),
        "{text}"
    );
    assert!(text.contains(" *  6. "), "the executed part marked: {text}");
}

#[test]
fn a_repair_with_no_way_left_exits_1() {
    let dir = fresh_dir("acting", "no-way");
    let world = repo("domains/worlds/figure6.ron");
    let out = hipawo(&[
        "plan",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--format",
        "json",
    ]);
    let plan = write(&dir, "plan.json", &String::from_utf8_lossy(&out.stdout));
    // n5–n7 is the only edge between the robot's space and the cup's.
    let changes = write(&dir, "c.json", r#"{"blocked_edges": [["n5", "n7"]]}"#);
    let out = hipawo(&[
        "repair",
        "--world",
        &world,
        "--plan",
        &plan,
        "--done",
        "1",
        "--changes",
        &changes,
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let r = json(&out);
    assert_eq!(r["status"], "no_plan");
    assert_eq!(r["primitives"].as_array().unwrap().len(), 0);
    let path = write(&dir, "r.json", &r.to_string());
    assert_eq!(validate(&world, &path).status.code(), Some(1));
}

#[test]
fn the_shipped_simulation_repairs_twice_and_its_trace_validates() {
    let dir = fresh_dir("acting", "simulate");
    let world = repo("domains/worlds/office.ron");
    let events = repo("domains/worlds/office-events.json");
    let args = [
        "simulate",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--events",
        &events,
    ];
    let out = hipawo(&args);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("\nafter 6: `GotoSpace("), "{text}");
    assert!(text.contains("\nafter 20: "), "{text}");
    assert!(
        text.contains("the trace executes on the changing world"),
        "{text}"
    );
    let out = hipawo(&[&args[..], &["--format", "json"]].concat());
    let trace = json(&out);
    assert_eq!(trace["events"].as_array().unwrap().len(), 2);
    assert_eq!(trace["repaired"].as_array().unwrap().len(), 2);
    assert!(trace.get("done").is_none());
    let path = write(&dir, "trace.json", &trace.to_string());
    let v = validate(&world, &path);
    assert!(v.status.success(), "{}", String::from_utf8_lossy(&v.stdout));
    // Without its events the trace does not execute: the cup was moved.
    let mut bare = trace.clone();
    bare["events"] = serde_json::json!([]);
    let path = write(&dir, "bare.json", &bare.to_string());
    assert_eq!(validate(&world, &path).status.code(), Some(1));
}

#[test]
fn a_simulation_whose_change_leaves_no_way_stops_with_exit_1() {
    let dir = fresh_dir("acting", "stop");
    let world = repo("domains/worlds/figure6.ron");
    let events = write(
        &dir,
        "e.json",
        r#"[{"after": 1, "changes": {"blocked_edges": [["n5", "n7"]]}}]"#,
    );
    let out = hipawo(&[
        "simulate",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--events",
        &events,
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let trace = json(&out);
    assert_eq!(trace["status"], "no_plan");
    assert_eq!(
        trace["primitives"].as_array().unwrap().len(),
        1,
        "stopped after one"
    );
}
