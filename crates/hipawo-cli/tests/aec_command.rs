//! `hipawo aec`: exit codes, JSON output, and error messages.

mod common;

use common::hipawo;

use std::path::PathBuf;

fn domain(name: &str) -> String {
    let p: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "..",
        "..",
        "domains",
        "aec",
        name,
    ]
    .iter()
    .collect();
    p.to_string_lossy().into_owned()
}

#[test]
fn default_domain_plans_without_files() {
    let out = hipawo(&["aec"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("GotoSpace(s1, s2)") && text.contains("Goto(n4, 100)"),
        "{text}"
    );
}

#[test]
fn json_has_the_documented_fields_and_deterministic_expansions() {
    let run = || {
        let out = hipawo(&["aec", &domain("shopping.ron"), "--format", "json"]);
        assert_eq!(out.status.code(), Some(0));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a["status"], "found");
    assert_eq!(
        a["primitives"][0],
        serde_json::json!({"action": "Go", "args": ["home", "supermarket"]})
    );
    assert!(a["tree"]["children"].is_array());
    // The partial order: five events, each after the start.
    assert_eq!(a["narrative"]["events"].as_array().unwrap().len(), 5);
    assert!(a["narrative"]["orderings"].as_array().unwrap().len() >= 4);
    assert_eq!(a["stats"]["expansions"], b["stats"]["expansions"]);
    assert!(a["stats"]["expansions"].as_u64().unwrap() > 0);
}

#[test]
fn budget_exhausted_exits_1_with_json() {
    let out = hipawo(&[
        "aec",
        &domain("rooms-chain.ron"),
        "--max-depth",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "budget_exhausted");
    assert_eq!(v["budget"], "depth");
}

#[test]
fn bad_inputs_exit_2_with_one_message() {
    let dir = std::env::temp_dir().join(format!("hipawo-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(
        &bad,
        "(\n  fluents: [\"At(room)\"],\n  axioms: [\"Initiates(Go(X), At(X), T)\"],\n)",
    )
    .unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["aec".into(), bad.to_string_lossy().into_owned()],
            "bad.ron:3:23: unknown action `Go/1`",
        ),
        (
            vec![
                "aec".into(),
                dir.join("none.ron").to_string_lossy().into_owned(),
            ],
            "none.ron: cannot read",
        ),
        (
            vec![
                "aec".into(),
                domain("ladder.ron"),
                "--goal".into(),
                "Painted(".into(),
            ],
            "--goal `Painted(`: column 9",
        ),
        (
            vec![
                "aec".into(),
                domain("ladder.ron"),
                "--goal".into(),
                "Wet(ladder)".into(),
            ],
            "unknown fluent `Wet/1`",
        ),
        (
            vec!["aec".into(), "--max-depth".into(), "many".into()],
            "invalid value 'many'",
        ),
        (vec!["frobnicate".into()], "unrecognized subcommand"),
    ];
    for (args, message) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = hipawo(&args);
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(message), "{args:?}: `{err}` lacks `{message}`");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert!(!err.contains("panicked"), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn world_show_prints_json_and_refuses_bad_files() {
    let dir = std::env::temp_dir().join(format!("hipawo-world-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("w.ron");
    std::fs::write(
        &good,
        r#"(rooms: ["r1"], spaces: [(name: "s1", room: "r1")],
  nodes: [(name: "n1", space: "s1", x: 0.0, y: 0.0), (name: "n2", space: "s1", x: 1.0, y: 0.0)],
  edges: [("n1", "n2")], objects: [(name: "cup", node: "n2")], robot: (node: "n1", heading: 90.0))"#,
    )
    .unwrap();
    let out = hipawo(&[
        "world",
        "show",
        "--world",
        good.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["robot"]["heading"], 90.0);
    assert_eq!(v["edges"][0], serde_json::json!(["n1", "n2"]));
    assert_eq!(v["objects"][0]["node"], "n2");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"rooms": ["r1"], "spaces": [], "nodes": [], "edges": [], "robot": {"node": "n5", "heading": 0}}"#).unwrap();
    let out = hipawo(&["world", "show", "--world", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("bad.json:1:") && err.contains("the robot starts at node `n5`"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn world_build_writes_a_loadable_world_and_nothing_on_error() {
    let dir = std::env::temp_dir().join(format!("hipawo-build-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "..",
        "..",
        "maps",
        "ipa_freiburg79",
        "map.yaml",
    ]
    .iter()
    .collect();
    let (out, svg, labels) = (dir.join("w.json"), dir.join("w.svg"), dir.join("w.png"));
    let run = hipawo(&[
        "world",
        "build",
        "--map",
        map.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--labels",
        labels.to_str().unwrap(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let shown = hipawo(&["world", "show", "--world", out.to_str().unwrap()]);
    assert_eq!(shown.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&shown.stdout).unwrap();
    assert!(
        v["rooms"].as_array().unwrap().len() > 10,
        "Freiburg 79 has about 20 rooms"
    );
    assert!(v["nodes"].as_array().unwrap().len() > 50);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let png = image::open(&labels).unwrap();
    assert_eq!((png.width(), png.height()), (800, 544));
    // A broken map: exit 2, one message, no output file.
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n").unwrap();
    let out2 = dir.join("w2.ron");
    let run = hipawo(&[
        "world",
        "build",
        "--map",
        bad.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8(run.stderr).unwrap();
    assert!(
        err.contains("missing.pgm: cannot read the map image"),
        "{err}"
    );
    assert!(!out2.exists());
    assert!(
        std::fs::read_dir(&dir).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .ends_with(".tmp"))
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_draws_a_world_and_a_plan_path() {
    let dir = std::env::temp_dir().join(format!("hipawo-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("w.ron");
    std::fs::write(
        &world,
        r#"(rooms: ["r1", "r2"], spaces: [(name: "a", room: "r1"), (name: "b", room: "r2")],
  nodes: [(name: "n1", space: "a", x: 0.0, y: 0.0), (name: "n2", space: "a", x: 1.0, y: 0.0), (name: "n3", space: "b", x: 1.0, y: 1.0)],
  edges: [("n1", "n2"), ("n2", "n3")], objects: [(name: "cup", node: "n3")], robot: (node: "n1", heading: 0.0))"#,
    )
    .unwrap();
    let plan = dir.join("p.json");
    std::fs::write(
        &plan,
        r#"{"status": "found", "primitives": [{"action": "Turn", "args": ["n2", "left", 0]}, {"action": "Goto", "args": ["n2", 100]}, {"action": "Turn", "args": ["n3", "left", 90]}, {"action": "Goto", "args": ["n3", 100]}]}"#,
    )
    .unwrap();
    let render = |args: &[&str]| {
        let mut all = vec!["render", "--world", world.to_str().unwrap()];
        all.extend_from_slice(args);
        hipawo(&all)
    };
    let out = dir.join("r.svg");
    let run = render(&[
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    let path = svg.split("class=\"plan\"").nth(1).expect("a plan path");
    let points = path
        .split("points=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(points.split(' ').count(), 3, "start, n2, n3: {points}");
    let picture = svg.split("class=\"legend\"").next().unwrap();
    assert_eq!(
        picture.matches("<circle").count(),
        4,
        "three nodes and the robot (the legend aside)"
    );
    // A plan that goes to a node the world does not have.
    std::fs::write(
        &plan,
        r#"{"primitives": [{"action": "Goto", "args": ["n9", 100]}]}"#,
    )
    .unwrap();
    let out2 = dir.join("r2.svg");
    let run = render(&[
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8(run.stderr).unwrap();
    assert!(
        err.contains("p.json: primitive 0: Goto to `n9`, which is not a node of the world"),
        "{err}"
    );
    assert!(!out2.exists());
    // Over a scene: the raster drawn under the world, placed by the scene's frame.
    let scene = dir.join("s.ron");
    std::fs::write(
        &scene,
        "(resolution: 0.1, origin: (-1.0, -1.0), size: (3.0, 3.0), obstacles: [Disc(centre: (0.0, 1.0), radius: 0.3)])",
    )
    .unwrap();
    let out3 = dir.join("r3.svg");
    let run = render(&[
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out3.to_str().unwrap(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let svg = std::fs::read_to_string(&out3).unwrap();
    assert_eq!(svg.matches("<image").count(), 1);
    // The scene (3 m) is wider than the nodes (1 m): the picture spans the scene.
    let number = |tag: &str, k: usize, name: &str| -> f64 {
        let element = svg.split(tag).nth(k).unwrap();
        let key = format!("{name}=\"");
        element
            .split(key.as_str())
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let width = number("<image", 1, "width");
    // Nodes n1 (0, 0) and n2 (1, 0), 1 m apart.
    let (x1, x2) = (number("<circle", 1, "cx"), number("<circle", 2, "cx"));
    assert!(
        (width / (x2 - x1).abs() - 3.0).abs() < 0.01,
        "{width} vs the 1 m between n1 and n2 {x1}..{x2}"
    );
    // A map that is not there: exit 2, no picture.
    let out4 = dir.join("r4.svg");
    let run = render(&[
        "--map",
        "/nonexistent/map.yaml",
        "--out",
        out4.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(!out4.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

const EXAMPLE_WORLD: &str = r#"(
    rooms: ["r1", "r2"],
    spaces: [(name: "kitchen", room: "r1"), (name: "living", room: "r1"), (name: "hall", room: "r2")],
    nodes: [
        (name: "n1", space: "kitchen", x: 0.0, y: 0.0),
        (name: "n2", space: "kitchen", x: 1.5, y: 0.0),
        (name: "n3", space: "living", x: 1.5, y: 2.0),
        (name: "n4", space: "hall", x: 4.0, y: 2.0),
    ],
    edges: [("n1", "n2"), ("n2", "n3"), ("n3", "n4")],
    objects: [(name: "cup", node: "n4")],
    robot: (node: "n1", heading: 0.0),
)"#;

/// Find the cup at n4, come back to n1, report: every heading computed from the last.
const FETCH_AND_REPORT: &str = r#"[
    ["Turn", "n2", "left", 0], ["Goto", "n2", 150], ["Turn", "n3", "left", 90], ["Goto", "n3", 200],
    ["Turn", "n4", "right", 90], ["Goto", "n4", 250], ["RecgObject", "cup"],
    ["Turn", "n3", "left", 180], ["Goto", "n3", 250], ["Turn", "n2", "left", 90], ["Goto", "n2", 200],
    ["Turn", "n1", "right", 90], ["Goto", "n1", 150], ["Speak", "cup"]
]"#;

fn plan_json(steps: &serde_json::Value, goal: &str) -> String {
    let primitives: Vec<serde_json::Value> = steps
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let s = s.as_array().unwrap();
            serde_json::json!({"action": s[0], "args": s[1..]})
        })
        .collect();
    serde_json::json!({"status": "found", "planner": "hipawo", "goal": goal, "primitives": primitives}).to_string()
}

#[test]
fn validate_replays_plans_by_the_motion_semantics() {
    let dir = std::env::temp_dir().join(format!("hipawo-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("w.ron");
    std::fs::write(&world, EXAMPLE_WORLD).unwrap();
    let plan = dir.join("p.json");
    let good: serde_json::Value = serde_json::from_str(FETCH_AND_REPORT).unwrap();
    let run = |steps: &serde_json::Value, goal: &str| {
        std::fs::write(&plan, plan_json(steps, goal)).unwrap();
        let out = hipawo(&[
            "validate",
            "--world",
            world.to_str().unwrap(),
            "--plan",
            plan.to_str().unwrap(),
        ]);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned()
                + &String::from_utf8_lossy(&out.stderr),
        )
    };
    let (code, text) = run(&good, "Reported(cup)");
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("12.00 m driven"), "{text}");
    // Each way to break it, and the message that names the problem.
    let edit = |i: usize, step: serde_json::Value| {
        let mut v = good.clone();
        v[i] = step;
        v
    };
    let cases = [
        (
            edit(1, serde_json::json!(["Goto", "n2", 160])),
            "the distance is 150.0 cm, not 160",
        ),
        (
            edit(2, serde_json::json!(["Turn", "n3", "right", 90])),
            "off the bearing to n3",
        ),
        (
            edit(3, serde_json::json!(["Goto", "n4", 200])),
            "n4 is not adjacent to n2",
        ),
        (
            edit(6, serde_json::json!(["RecgObject", "plate"])),
            "`RecgObject(plate)` is not executable here: its precondition at <shipped>/fetch-report/nodes.ron:",
        ),
        (
            edit(0, serde_json::json!(["Turn", "n2", "up", 0])),
            "`up` is not left or right",
        ),
        (
            edit(0, serde_json::json!(["Turn", "n2", "left", 190])),
            "whole degrees in 0..=180",
        ),
        (
            edit(0, serde_json::json!(["Fly", "n2"])),
            "`Fly(n2)` is not a primitive action of domain `fetch-report`'s L0 theory",
        ),
        (
            edit(1, serde_json::json!(["Goto", "n9", 150])),
            "`n9` is not a node of the world",
        ),
    ];
    for (steps, message) in cases {
        let (code, text) = run(&steps, "Reported(cup)");
        assert_eq!(code, Some(1), "{message}: {text}");
        assert!(text.contains(message), "`{text}` lacks `{message}`");
    }
    // Speaking before coming back, and a goal that does not hold.
    let mut early = good.as_array().unwrap()[..7].to_vec();
    early.push(serde_json::json!(["Speak", "cup"]));
    let (code, text) = run(&serde_json::Value::Array(early), "Reported(cup)");
    assert_eq!(code, Some(1));
    assert!(
        text.contains("primitive 7: `Speak(cup)` is not executable here"),
        "{text}"
    );
    let (code, text) = run(
        &serde_json::Value::Array(good.as_array().unwrap()[..7].to_vec()),
        "Reported(cup)",
    );
    assert_eq!(code, Some(1));
    assert!(
        text.contains(
            "primitive 7: the plan executes but `Reported(cup)` does not hold at its end"
        ),
        "{text}"
    );
    // Malformed plan files: exit 2 with the position.
    std::fs::write(
        &plan,
        "{\"primitives\": [\n  {\"action\": \"Goto\", \"args\": [\"n2\", 150],\n]}",
    )
    .unwrap();
    let out = hipawo(&[
        "validate",
        "--world",
        world.to_str().unwrap(),
        "--plan",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("p.json:3:1:"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(&plan, r#"{"primitives": [], "goal": "Happy(cup)"}"#).unwrap();
    let out = hipawo(&[
        "validate",
        "--world",
        world.to_str().unwrap(),
        "--plan",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("`Happy/1` is not a fluent of domain `fetch-report`'s L0 theory"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A failed plan's file is reported as holding no plan: exit 1.
    std::fs::write(
        &plan,
        r#"{"status": "no_plan", "reason": "no plan for `Reported(cup)`", "primitives": [], "goal": "Reported(cup)"}"#,
    )
    .unwrap();
    let out = hipawo(&[
        "validate",
        "--world",
        world.to_str().unwrap(),
        "--plan",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("holds no plan (no_plan: no plan for"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
