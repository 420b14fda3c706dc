//! `hipawo plan` and `hipawo validate` as docs/cli.md and docs/file-formats.md say: the JSON
//! fields, exit codes, every planner's plan replaying valid, budgets, errors.

mod common;

use common::{fresh_dir, hipawo, json, repo};

use serde_json::Value;
use std::path::Path;
use std::process::Output;
use world_model::synthetic::{BuildingParams, building};
use world_model::world::save_world;

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Writes a plan's JSON to `file` and asserts `hipawo validate` accepts it on `world`.
fn assert_validates(world: &str, plan_json: &[u8], file: &Path, context: &str) {
    std::fs::write(file, plan_json).unwrap();
    let check = hipawo(&[
        "validate",
        "--world",
        world,
        "--plan",
        file.to_str().unwrap(),
    ]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{context}: {}",
        String::from_utf8_lossy(&check.stdout)
    );
}

/// `hipawo world build` of the shipped map `map` into `dir`: the world file's path, its
/// JSON, and what the build said on stderr.
fn built_world(map: &str, dir: &Path) -> (std::path::PathBuf, Value, String) {
    let world = dir.join("world.json");
    let built = hipawo(&[
        "world",
        "build",
        "--map",
        &repo(map),
        "--out",
        world.to_str().unwrap(),
    ]);
    assert_eq!(built.status.code(), Some(0), "{}", stderr(&built));
    let w: Value = serde_json::from_str(&std::fs::read_to_string(&world).unwrap()).unwrap();
    (world, w, stderr(&built))
}

/// `hipawo plan` of `goal` on `world` finds a plan, and `hipawo validate` accepts it.
fn plans_and_validates(world: &Path, goal: &str, dir: &Path) {
    let world = world.to_str().unwrap();
    let out = hipawo(&["plan", "--world", world, "--goal", goal, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_validates(world, &out.stdout, &dir.join("plan.json"), goal);
}

/// Edges from the robot's start to each node it reaches in world `w`.
fn hops_from_start(w: &Value) -> std::collections::HashMap<&str, usize> {
    let mut adj: std::collections::HashMap<&str, Vec<&str>> = Default::default();
    for e in w["edges"].as_array().unwrap() {
        let (a, b) = (e[0].as_str().unwrap(), e[1].as_str().unwrap());
        adj.entry(a).or_default().push(b);
        adj.entry(b).or_default().push(a);
    }
    let start = w["robot"]["node"].as_str().unwrap();
    let mut hops = std::collections::HashMap::from([(start, 0usize)]);
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(x) = queue.pop_front() {
        for &y in adj.get(x).map(Vec::as_slice).unwrap_or(&[]) {
            if !hops.contains_key(y) {
                hops.insert(y, hops[x] + 1);
                queue.push_back(y);
            }
        }
    }
    hops
}

/// Writes a generated building; returns its path.
fn generated(name: &str, p: &BuildingParams) -> String {
    let path = fresh_dir("plan", name).join("world.ron");
    save_world(&building(p), &path).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn default_plan_needs_no_files() {
    let out = hipawo(&["plan", "--goal", "Reported(cup)"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    // The tree is printed indented, the L0 primitives numbered.
    assert!(text.contains("FindObjandReport(cup)"), "{text}");
    assert!(text.contains("\n      TravelSpaces(s3)"), "{text}");
    assert!(text.contains("7. Speak(cup)"), "{text}");
}

#[test]
fn json_has_the_documented_fields() {
    let out = hipawo(&["plan", "--goal", "Reported(cup)", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["status"], "found");
    assert_eq!(v["planner"], "hipawo");
    assert_eq!(v["goal"], "Reported(cup)");
    let prims = v["primitives"].as_array().unwrap();
    // The robot faces n5 at the start: no turn before the first move.
    assert_eq!(prims[0]["action"], "Goto");
    assert_eq!(prims[0]["args"], serde_json::json!(["n5", 150]));
    assert_eq!(prims[3]["args"], serde_json::json!(["n5", "left", 180]));
    assert!(
        prims
            .iter()
            .all(|p| p["action"] != "Turn" || p["args"][2] != 0),
        "no turn of 0 degrees: {v}"
    );
    assert_eq!(prims.last().unwrap()["action"], "Speak");
    assert_eq!(v["tree"]["action"], "FindObjandReport(cup)");
    assert_eq!(v["tree"]["level"], 2);
    assert!(v["tree"]["children"].as_array().unwrap().len() >= 4);
    assert!(v["stats"]["wall_ms"].as_f64().unwrap() >= 0.0);
    assert!(v["stats"]["expansions"].as_u64().unwrap() > 0);
}

#[test]
fn same_input_same_json_but_wall_time() {
    let run = || {
        let mut v = json(&hipawo(&[
            "plan",
            "--goal",
            "Reported(cup)",
            "--format",
            "json",
            "--planner",
            "ca",
        ]));
        v["stats"]["wall_ms"] = Value::Null;
        serde_json::to_string(&v).unwrap()
    };
    assert_eq!(run(), run());
}

#[test]
fn every_planner_gives_a_plan_validate_accepts() {
    let world = repo("domains/worlds/figure6.ron");
    let dir = fresh_dir("plan", "planners");
    for (domain, goal) in [
        ("fetch-report", "Reported(cup)"),
        ("deliver", "Delivered(book, n9)"),
    ] {
        for planner in ["hipawo", "hp", "ca", "flat"] {
            // Delivery takes 14 primitives: beyond flat iterative deepening in 300 ms.
            let beyond = planner == "flat" && domain == "deliver";
            let timeout = if beyond { "300" } else { "20000" };
            let out = hipawo(&[
                "plan",
                "--world",
                &world,
                "--domain",
                domain,
                "--goal",
                goal,
                "--planner",
                planner,
                "--format",
                "json",
                "--timeout-ms",
                timeout,
            ]);
            let v = json(&out);
            assert_eq!(v["planner"], planner);
            if beyond {
                assert_eq!(v["status"], "budget_exhausted");
                continue;
            }
            assert_eq!(out.status.code(), Some(0), "{planner} {goal}: {v}");
            let file = dir.join(format!("{domain}-{planner}.json"));
            assert_validates(&world, &out.stdout, &file, &format!("{planner} {goal}"));
        }
    }
}

#[test]
fn budgets_end_in_budget_exhausted_with_exit_1() {
    // A building of 600 nodes: HiPAWO plans it, flat's iterative deepening cannot.
    let world = generated(
        "budget",
        &BuildingParams {
            rooms: (5, 4),
            room_nodes: (6, 5),
            seed: 7,
            ..BuildingParams::default()
        },
    );
    let ok = hipawo(&[
        "plan",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--format",
        "json",
    ]);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    for (planner, budget, value) in [
        ("flat", "--timeout-ms", "300"),
        ("flat", "--max-depth", "4"),
        ("hp", "--max-depth", "3"),
    ] {
        let out = hipawo(&[
            "plan",
            "--world",
            &world,
            "--goal",
            "Reported(cup)",
            "--planner",
            planner,
            budget,
            value,
            "--format",
            "json",
        ]);
        let v = json(&out);
        assert_eq!(out.status.code(), Some(1), "{planner} {budget}: {v}");
        assert_eq!(v["status"], "budget_exhausted", "{planner} {budget}");
        assert_eq!(v["primitives"], serde_json::json!([]));
        assert!(v["stats"]["expansions"].as_u64().unwrap() > 0);
    }
}

#[test]
fn unreachable_object_is_no_plan_with_exit_1() {
    let dir = fresh_dir("plan", "unreachable");
    let path = dir.join("world.ron");
    std::fs::write(
        &path,
        r#"(rooms: ["r1", "r2"],
            spaces: [(name: "a", room: "r1"), (name: "b", room: "r2")],
            nodes: [(name: "n1", space: "a", x: 0.0, y: 0.0), (name: "n2", space: "a", x: 1.0, y: 0.0),
                    (name: "n3", space: "b", x: 5.0, y: 0.0)],
            edges: [("n1", "n2")],
            objects: [(name: "cup", node: "n3")],
            robot: (node: "n1", heading: 0.0))"#,
    )
    .unwrap();
    let out = hipawo(&[
        "plan",
        "--world",
        path.to_str().unwrap(),
        "--goal",
        "Reported(cup)",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    assert_eq!(v["status"], "no_plan");
    assert_eq!(v["tree"], Value::Null);
}

#[test]
fn bad_requests_exit_2_with_one_message() {
    let world = repo("domains/worlds/figure6.ron");
    let dir = fresh_dir("plan", "bad");
    let broken = dir.join("broken.ron");
    std::fs::write(&broken, "(rooms: [\"r1\"],\n spaces: [(name: \"s\", room: \"r9\")], nodes: [], edges: [], robot: (node: \"n1\", heading: 0.0))").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--goal", "Reported(teapot)"],
            "`teapot` is not an object, node, space, room or floor",
        ),
        (vec!["--goal", "Reported(cup"], "closing `)`"),
        (vec!["--goal", "Flying(cup)"], "`Flying/1` is not a fluent"),
        (
            vec!["--goal", "Reported(cup)", "--world", "/nonexistent/w.ron"],
            "/nonexistent/w.ron",
        ),
        (
            vec![
                "--goal",
                "Reported(cup)",
                "--world",
                broken.to_str().unwrap(),
            ],
            "broken.ron:2:",
        ),
        (
            vec!["--goal", "Reported(cup)", "--domain", "/nonexistent-domain"],
            "no such domain",
        ),
        (
            vec!["--goal", "Reported(cup)", "--levels", "4"],
            "--levels 4",
        ),
    ];
    for (args, expect) in cases {
        let mut all = vec!["plan"];
        if !args.contains(&"--world") {
            all.extend(["--world", world.as_str()]);
        }
        all.extend(args.iter().copied());
        let out = hipawo(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        assert!(out.stdout.is_empty(), "{all:?}");
        let e = stderr(&out);
        assert!(e.contains(expect), "{all:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{all:?}: {e}");
    }
}

#[test]
fn from_a_real_map_to_a_valid_plan() {
    // A ROS map_server map → world file → plan to the reachable node farthest from the
    // start → validate.
    let dir = fresh_dir("plan", "real-map");
    let (world, w, _) = built_world("maps/ipa_freiburg79/map.yaml", &dir);
    let hops = hops_from_start(&w);
    assert!(
        hops.len() * 2 > w["nodes"].as_array().unwrap().len(),
        "the start is in the main piece"
    );
    let (&far, &k) = hops
        .iter()
        .max_by_key(|(n, h)| (**h, std::cmp::Reverse(**n)))
        .unwrap();
    assert!(k >= 10);
    plans_and_validates(&world, &format!("At({far})"), &dir);
}

#[test]
fn nodes_beyond_a_gap_the_gvd_leaves_out_are_bridged_and_planned_to() {
    // Round aws_small_house's dining table the robot fits between the legs, but the GVD's
    // margin leaves its nodes in pieces of their own: the bridges join them, world build
    // says so, every node is reachable from the start, and a plan leads there.
    let dir = fresh_dir("plan", "bridged-map");
    let (world, w, said) = built_world("maps/aws_small_house/map.yaml", &dir);
    assert!(said.contains("bridges laid where the robot fits"), "{said}");
    assert!(!said.contains("cannot be reached"), "{said}");
    assert_eq!(
        hops_from_start(&w).len(),
        w["nodes"].as_array().unwrap().len()
    );
    // n19 stands by the table.
    plans_and_validates(&world, "At(n19)", &dir);
}

#[test]
fn one_level_and_goals_without_a_compound_root() {
    // `--levels 1` plans on L0 alone; `Found(cup)` has no compound action that
    // establishes it, so HiPAWO and CA abduce primitives for it too. Each plan validates.
    let world = repo("domains/worlds/figure6.ron");
    let dir = fresh_dir("plan", "one-level");
    for (goal, extra) in [
        ("Reported(cup)", vec!["--levels", "1"]),
        ("Found(cup)", vec![]),
        ("Found(cup)", vec!["--planner", "ca"]),
        ("At(n9)", vec!["--levels", "2"]),
    ] {
        let mut args = vec![
            "plan", "--world", &world, "--goal", goal, "--format", "json",
        ];
        args.extend(extra.iter().copied());
        let out = hipawo(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{goal} {extra:?}: {}",
            stderr(&out)
        );
        let v = json(&out);
        assert!(
            !v["primitives"].as_array().unwrap().is_empty(),
            "{goal} {extra:?}"
        );
        assert_validates(
            &world,
            &out.stdout,
            &dir.join("p.json"),
            &format!("{goal} {extra:?}"),
        );
    }
}

#[test]
fn export_pddl_writes_the_flat_and_the_hierarchical_task() {
    let dir = fresh_dir("plan", "export");
    let out = dir.join("task");
    let world = repo("domains/worlds/figure6.ron");
    let run = hipawo(&[
        "export-pddl",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let read = |f: &str| std::fs::read_to_string(out.join(f)).unwrap();
    assert!(read("domain.pddl").contains("(:action move"));
    assert!(read("problem.pddl").contains("(:goal (reported cup))"));
    assert!(read("domain.hddl").contains("(:method m-fetch-report"));
    let htn = read("problem.hddl");
    assert!(htn.contains("(task0 (fetch-report cup))"), "{htn}");
    assert!(htn.contains("(node-in n7 s3)"), "{htn}");
    // A goal the export does not know: exit 2, one line, no files.
    let other = dir.join("other");
    let run = hipawo(&[
        "export-pddl",
        "--world",
        &world,
        "--goal",
        "Reported(teapot)",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert_eq!(
        stderr(&run).trim_end().lines().count(),
        1,
        "{}",
        stderr(&run)
    );
    assert!(!other.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_world_converted_to_the_binary_form_plans_the_same() {
    let dir = fresh_dir("plan", "convert");
    let ron = generated("convert-source", &BuildingParams::default());
    let (hwb, json_world) = (dir.join("w.hwb"), dir.join("w.json"));
    for (from, to) in [(ron.as_str(), &hwb), (hwb.to_str().unwrap(), &json_world)] {
        let out = hipawo(&[
            "world",
            "convert",
            "--world",
            from,
            "--out",
            to.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    }
    // RON → binary → JSON is the same world as the RON file shown as JSON.
    let show = |w: &str| hipawo(&["world", "show", "--world", w]).stdout;
    assert_eq!(show(&ron), show(json_world.to_str().unwrap()));
    let plan = |w: &str| {
        let mut v = json(&hipawo(&[
            "plan",
            "--world",
            w,
            "--goal",
            "Reported(cup)",
            "--format",
            "json",
        ]));
        v["stats"]["wall_ms"] = Value::Null;
        v
    };
    assert_eq!(plan(&ron), plan(hwb.to_str().unwrap()));
}

#[test]
fn every_ordering_gives_plans_validate_accepts() {
    let dir = fresh_dir("plan", "orderings");
    let building = generated(
        "orderings-building",
        &BuildingParams {
            rooms: (3, 2),
            room_nodes: (4, 4),
            spaces_per_room: 2,
            diagonals: 0.3,
            ..BuildingParams::default()
        },
    );
    let figure6 = repo("domains/worlds/figure6.ron");
    let mut expansions = std::collections::BTreeSet::new();
    for (world, planners) in [
        (&figure6, &["hipawo", "hp", "ca", "flat"][..]),
        // CA's one search of the whole building can run for minutes under an order
        // that sends it round the rooms first: HiPAWO's searches stay in one space.
        (&building, &["hipawo"][..]),
    ] {
        for planner in planners {
            for ordering in ["route", "world", "shuffled:7", "shuffled:8"] {
                let out = hipawo(&[
                    "plan",
                    "--world",
                    world,
                    "--goal",
                    "Reported(cup)",
                    "--planner",
                    planner,
                    "--ordering",
                    ordering,
                    "--format",
                    "json",
                    "--timeout-ms",
                    "20000",
                ]);
                let context = format!("{world} {planner} {ordering}");
                assert_eq!(out.status.code(), Some(0), "{context}: {}", stderr(&out));
                let v = json(&out);
                expansions.insert((
                    world.clone(),
                    *planner,
                    v["stats"]["expansions"].clone().to_string(),
                ));
                let file = dir.join(format!("{planner}-{}.json", ordering.replace(':', "-")));
                assert_validates(world, &out.stdout, &file, &context);
            }
        }
    }
    // The orderings change the searches: on the generated building, HiPAWO's four runs
    // take more than one count of expansions between them.
    let hipawo_counts = expansions
        .iter()
        .filter(|(w, p, _)| *w == building && *p == "hipawo")
        .count();
    assert!(hipawo_counts > 1, "{expansions:?}");
    for bad in ["shuffled", "shuffled:x", "nearest"] {
        let out = hipawo(&["plan", "--goal", "Reported(cup)", "--ordering", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(out.stdout.is_empty());
        assert!(
            stderr(&out).contains("--ordering"),
            "{bad}: {}",
            stderr(&out)
        );
    }
}
