//! Malformed inputs of every format the CLI reads — world files (RON, JSON), domain
//! folders (manifest and theories), goal strings, map YAML and images, obstacle scenes,
//! semantics files,
//! plan JSON, arguments — each with the exit status docs/cli.md gives and a message that
//! names the file (line:column where the format has them) and the problem.

use std::path::{Path, PathBuf};
use std::process::Command;

fn hipawo(args: &[String]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hipawo"))
        .args(args)
        .output()
        .expect("runs")
}

fn repo(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
        .to_string_lossy()
        .into_owned()
}

const WORLD: &str = r#"(
    rooms: ["r1"],
    spaces: [(name: "s1", room: "r1")],
    nodes: [
        (name: "n1", space: "s1", x: 0.0, y: 0.0),
        (name: "n2", space: "s1", x: 1.0, y: 0.0),
    ],
    edges: [("n1", "n2")],
    objects: [(name: "cup", node: "n2")],
    robot: (node: "n1", heading: 0.0),
)"#;

const MANIFEST: &str = r#"(
    name: "t",
    levels: [
        (world: spaces, theories: ["nav/spaces.ron", "fr/spaces.ron"]),
        (world: nodes, theories: ["nav/nodes.ron", "fr/nodes.ron"]),
    ],
)"#;

/// A plan of the navigation domain on [`WORLD`]: turn toward n2, drive there.
const GOTO_N2: &str = r#"{"goal": "At(n2)", "planner": "hipawo", "primitives": [
    {"action": "Turn", "args": ["n2", "left", 0]}, {"action": "Goto", "args": ["n2", 100]}]}"#;

/// One malformed input: files to write (`{dir}` in contents and arguments is the test's
/// folder, `NAV` / `FR` the shipped navigation / fetch-report folders; a domain folder
/// `d/` also reaches them as `nav/` and `fr/`, so that its columns do not depend on where
/// the repository lies), the arguments,
/// the exit status, and fragments the message must hold.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, String)>,
    args: Vec<String>,
    code: i32,
    expect: Vec<String>,
}

fn dir_of(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hipawo-malformed-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fill(s: &str, dir: &Path) -> String {
    s.replace("{dir}", &dir.to_string_lossy())
        .replace("NAV", &repo("domains/navigation"))
        .replace("FR", &repo("domains/fetch-report"))
}

/// `nav` and `fr` in a test's domain folder: the shipped navigation and fetch-report
/// folders.
fn link_shipped_folders(domain: &Path) {
    for (link, shipped) in [
        ("nav", "domains/navigation"),
        ("fr", "domains/fetch-report"),
    ] {
        let at = domain.join(link);
        if !at.exists() {
            std::os::unix::fs::symlink(repo(shipped), at).unwrap();
        }
    }
}

fn world_with(from: &str, to: &str) -> String {
    assert!(WORLD.contains(from), "{from}");
    WORLD.replacen(from, to, 1)
}

fn plan_args(world: &str, goal: &str, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["plan", "--world", world, "--goal", goal]
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn s(v: &[&str]) -> Vec<String> {
    v.iter().map(|x| x.to_string()).collect()
}

/// A map YAML with `line` appended (or replacing the defaults' key).
fn scene_case(name: &'static str, scene: &str, expect: &[&str]) -> Case {
    Case {
        name,
        files: vec![("s.ron", scene.to_string())],
        args: [
            "world",
            "build",
            "--scene",
            "{dir}/s.ron",
            "--out",
            "{dir}/out.ron",
        ]
        .iter()
        .map(|a| a.to_string())
        .collect(),
        code: 2,
        expect: expect.iter().map(|e| e.to_string()).collect(),
    }
}

fn map_yaml(extra: &str) -> String {
    let mut y = String::from(
        "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    );
    for line in extra.lines() {
        let key = line.split(':').next().unwrap();
        y = y
            .lines()
            .filter(|l| !l.starts_with(&format!("{key}:")))
            .map(|l| format!("{l}\n"))
            .collect();
        y.push_str(line);
        y.push('\n');
    }
    y
}

fn pgm(w: usize, h: usize, value: u8) -> String {
    // Only ASCII-safe bytes are written through `String`: plain PGM (P2).
    let px: Vec<String> = (0..w * h).map(|_| value.to_string()).collect();
    format!("P2\n{w} {h}\n255\n{}\n", px.join(" "))
}

fn cases() -> Vec<Case> {
    let w = "{dir}/w.ron";
    let wj = "{dir}/w.json";
    let world_case = |name, from: &str, to: &str, expect: &[&str]| Case {
        name,
        files: vec![("w.ron", world_with(from, to))],
        args: plan_args(w, "Reported(cup)", &[]),
        code: 2,
        expect: expect.iter().map(|e| e.to_string()).collect(),
    };
    let domain_case =
        |name, manifest: String, extra: Vec<(&'static str, String)>, expect: &[&str]| {
            let mut files = vec![("w.ron", WORLD.to_string()), ("d/hierarchy.ron", manifest)];
            files.extend(extra);
            Case {
                name,
                files,
                args: plan_args(w, "Reported(cup)", &["--domain", "{dir}/d"]),
                code: 2,
                expect: expect.iter().map(|e| e.to_string()).collect(),
            }
        };
    let goal_case = |name, goal: &'static str, expect: &[&str]| Case {
        name,
        files: vec![("w.ron", WORLD.to_string())],
        args: plan_args(w, goal, &[]),
        code: 2,
        expect: expect.iter().map(|e| e.to_string()).collect(),
    };
    let map_case = |name, yaml: String, image: Option<String>, expect: &[&str]| {
        let mut files = vec![("m.yaml", yaml)];
        if let Some(i) = image {
            files.push(("m.pgm", i));
        }
        Case {
            name,
            files,
            args: s(&[
                "world",
                "build",
                "--map",
                "{dir}/m.yaml",
                "--out",
                "{dir}/out.ron",
            ]),
            code: 2,
            expect: expect.iter().map(|e| e.to_string()).collect(),
        }
    };
    let plan_case = |name, json: &str, code, expect: &[&str]| Case {
        name,
        files: vec![("w.ron", WORLD.to_string()), ("p.json", json.to_string())],
        args: s(&["validate", "--world", w, "--plan", "{dir}/p.json"]),
        code,
        expect: expect.iter().map(|e| e.to_string()).collect(),
    };
    let room = pgm(40, 30, 254).replacen("254", "0", 0);
    vec![
        // World files, RON.
        world_case("world: RON syntax", "edges: [(\"n1\", \"n2\")],", "edges: [(\"n1\" \"n2\")],", &["w.ron:8:"]),
        world_case("world: heading not a number", "heading: 0.0", "heading: north", &["w.ron:10:"]),
        world_case("world: duplicate node", "(name: \"n2\", space", "(name: \"n1\", space", &["w.ron:6:", "defined twice"]),
        world_case("world: edge to no node", "(\"n1\", \"n2\")", "(\"n1\", \"n9\")", &["w.ron:8:", "n9", "not in `nodes`"]),
        world_case("world: floor with an unknown room", "robot: (node: \"n1\", heading: 0.0),", "robot: (node: \"n1\", heading: 0.0),\n    floors: [(name: \"f1\", rooms: [\"r1\", \"r9\"])],", &["w.ron:11:", "r9", "not in `rooms`"]),
        world_case("world: room on two floors", "robot: (node: \"n1\", heading: 0.0),", "robot: (node: \"n1\", heading: 0.0),\n    floors: [(name: \"f1\", rooms: [\"r1\"]), (name: \"f2\", rooms: [\"r1\"])],", &["w.ron:11:", "on floor `f1` and on floor `f2`"]),
        world_case("world: room on no floor", "robot: (node: \"n1\", heading: 0.0),", "robot: (node: \"n1\", heading: 0.0),\n    floors: [(name: \"f1\", rooms: [])],", &["w.ron:2:", "`r1` is on no floor"]),
        world_case("world: node in no space", "space: \"s1\", x: 1.0", "space: \"s7\", x: 1.0", &["w.ron:6:", "s7", "not in `spaces`"]),
        world_case("world: space in no room", "room: \"r1\"", "room: \"r5\"", &["w.ron:3:", "r5"]),
        world_case("world: object at no node", "node: \"n2\")]", "node: \"n3\")]", &["w.ron:9:", "n3"]),
        world_case("world: robot at no node", "robot: (node: \"n1\"", "robot: (node: \"n0\"", &["w.ron:10:", "n0"]),
        world_case("world: number expected", "x: 1.0, y: 0.0", "x: one, y: 0.0", &["w.ron:6:", "Expected float"]),
        Case {
            name: "world: not .ron, .json or .hwb",
            files: vec![("w.txt", WORLD.to_string())],
            args: plan_args("{dir}/w.txt", "Reported(cup)", &[]),
            code: 2,
            expect: s(&["w.txt", ".ron, .json or .hwb"]),
        },
        Case {
            name: "world: missing file",
            files: vec![],
            args: plan_args("{dir}/none.ron", "Reported(cup)", &[]),
            code: 2,
            expect: s(&["none.ron", "cannot read"]),
        },
        // World files, JSON.
        Case {
            name: "world: JSON syntax",
            files: vec![("w.json", "{\n  \"rooms\": [\"r1\",,]\n}".into())],
            args: plan_args(wj, "Reported(cup)", &[]),
            code: 2,
            expect: s(&["w.json:2:"]),
        },
        Case {
            name: "world: JSON wrong type",
            files: vec![("w.json", "{\n  \"rooms\": 7\n}".into())],
            args: plan_args(wj, "Reported(cup)", &[]),
            code: 2,
            expect: s(&["w.json:2:", "sequence"]),
        },
        // World files, binary.
        Case {
            name: "world: binary without its header",
            files: vec![("w.hwb", WORLD.to_string())],
            args: plan_args("{dir}/w.hwb", "Reported(cup)", &[]),
            code: 2,
            expect: s(&["w.hwb", "not a binary world file"]),
        },
        Case {
            name: "world: binary truncated",
            files: vec![("w.hwb", "HIPAWO-W\u{1}\u{3}\u{2}r1".into())],
            args: plan_args("{dir}/w.hwb", "Reported(cup)", &[]),
            code: 2,
            expect: s(&["w.hwb", "truncated"]),
        },
        Case {
            name: "world convert: output not a world file",
            files: vec![("w.ron", WORLD.to_string())],
            args: s(&["world", "convert", "--world", "{dir}/w.ron", "--out", "{dir}/w.txt"]),
            code: 2,
            expect: s(&["w.txt", ".ron, .json or .hwb"]),
        },
        // Domain folders.
        domain_case("domain: manifest syntax", MANIFEST.replace("levels: [", "levels: [[").to_string(), vec![], &["hierarchy.ron:3:"]),
        domain_case("domain: no levels", "(name: \"t\", levels: [])".into(), vec![], &["hierarchy.ron", "levels"]),
        domain_case(
            "domain: levels out of order",
            MANIFEST.replace("world: spaces", "world: rooms"),
            vec![],
            &["hierarchy.ron:4:", "highest first"],
        ),
        domain_case(
            "domain: missing theory file",
            MANIFEST.replace("fr/nodes.ron", "fr/nodez.ron"),
            vec![],
            &["hierarchy.ron:5:", "nodez.ron"],
        ),
        domain_case(
            "domain: unknown manifest field",
            MANIFEST.replace("name: \"t\",", "name: \"t\", colour: 1,"),
            vec![],
            &["hierarchy.ron:2:", "colour"],
        ),
        domain_case(
            "domain: clause syntax in a theory",
            MANIFEST.replace("fr/nodes.ron", "{dir}/d/bad.ron"),
            vec![(
                "d/bad.ron",
                "(\n    fluents: [\"Found(object)\"],\n    axioms: [\"Initiates(X, Found(O) T)\"],\n)".into(),
            )],
            &["bad.ron:3:"],
        ),
        domain_case(
            "domain: JAH violated",
            MANIFEST.replace(", \"fr/nodes.ron\"", ""),
            vec![],
            &["spaces.ron:", "JAH", "FindObject/1"],
        ),
        domain_case(
            "domain: leg rule for no action",
            MANIFEST.replace("name: \"t\",", "name: \"t\", legs: [(action: \"Fly\", target: Home)],"),
            vec![],
            &["hierarchy.ron:2:", "Fly"],
        ),
        // Goals.
        goal_case("goal: unknown object", "Reported(teapot)", &["teapot", "not an object"]),
        goal_case("goal: unbalanced", "Reported(cup", &["closing `)`"]),
        goal_case("goal: unknown fluent", "Flying(cup)", &["Flying/1", "not a fluent"]),
        goal_case("goal: not a name", "Reported(c!p)", &["c!p", "column 11", "`!` cannot be part of a name"]),
        goal_case("goal: empty", "", &["expected a literal"]),
        goal_case("goal: empty literal", "Reported(cup), ", &["column 16", "expected a literal"]),
        goal_case("goal: unknown name", "Reported(cup), Reported(mug)", &["column 16", "`mug` is not an object"]),
        // Map YAML and images.
        map_case("map: YAML syntax", "image: m.pgm\nresolution: [0.05\n".into(), None, &["m.yaml:"]),
        map_case("map: negative resolution", map_yaml("resolution: -1"), Some(room.clone()), &["m.yaml:6:", "resolution must be a positive number"]),
        map_case("map: bad mode", map_yaml("mode: fancy"), Some(room.clone()), &["m.yaml:7:", "mode"]),
        map_case("map: missing image", map_yaml(""), None, &["m.pgm", "cannot read"]),
        map_case("map: image not an image", map_yaml(""), Some("hello".into()), &["m.pgm", "PGM or PNG"]),
        map_case("map: no free cell", map_yaml(""), Some(pgm(8, 8, 0)), &["m.pgm", "no free cell"]),
        // Semantics.
        Case {
            name: "semantics: RON syntax",
            files: vec![("m.yaml", map_yaml("")), ("m.pgm", room.clone()), ("s.ron", "(\n  regions: [(name: \"a\" polygon: [])],\n)".into())],
            args: s(&["world", "build", "--map", "{dir}/m.yaml", "--semantics", "{dir}/s.ron", "--out", "{dir}/out.ron"]),
            code: 2,
            expect: s(&["s.ron:2:"]),
        },
        // Obstacle scenes.
        scene_case("scene: RON syntax", "(\n  resolution: 0.05,\n  size: (2.0, 1.0),\n  obstacles: [Circle(r: 1.0)],\n)", &["s.ron:4:"]),
        scene_case("scene: negative radius", "(\n  resolution: 0.05,\n  size: (2.0, 1.0),\n  obstacles: [\n    Disc(centre: (1.0, 0.5), radius: -1.0),\n  ],\n)", &["s.ron:5:5:", "obstacle 1 (Disc)", "radius must be positive"]),
        scene_case("scene: polygon of two corners", "(resolution: 0.05, size: (2.0, 1.0), obstacles: [Polygon([(0.0, 0.0), (1.0, 1.0)])])", &["s.ron:1:", "at least 3 corners"]),
        scene_case("scene: too many cells", "(resolution: 0.0001, size: (100000.0, 100000.0))", &["s.ron", "cells"]),
        scene_case("scene: zero resolution", "(resolution: 0.0, size: (2.0, 1.0))", &["s.ron", "resolution"]),
        scene_case("scene: no free cell", "(resolution: 0.1, size: (1.0, 1.0), obstacles: [Box(centre: (0.5, 0.5), size: (2.0, 2.0))])", &["s.ron", "no free cell"]),
        // Plan JSON.
        plan_case("plan: JSON syntax", "{\n  \"goal\": \"At(n2)\",\n  \"primitives\": [,]\n}", 2, &["p.json:3:"]),
        plan_case("plan: no primitives", "{\"goal\": \"At(n2)\"}", 2, &["p.json", "primitives"]),
        plan_case(
            "plan: argument neither name nor number",
            "{\"goal\": \"At(n2)\", \"primitives\": [{\"action\": \"Goto\", \"args\": [true, 100]}]}",
            2,
            &["p.json:1:66:", "invalid type: boolean `true`, expected an argument: a name or a number"],
        ),
        plan_case("plan: no goal", "{\"primitives\": []}", 2, &["p.json", "goal"]),
        plan_case(
            "plan: unknown goal form",
            "{\"goal\": \"Happy(n2)\", \"primitives\": []}",
            2,
            &["p.json", "Happy"],
        ),
        plan_case(
            "plan: not executable",
            "{\"goal\": \"At(n2)\", \"primitives\": [{\"action\": \"Goto\", \"args\": [\"n2\", 100]}, {\"action\": \"Fly\", \"args\": []}]}",
            1,
            &["primitive 1", "Fly"],
        ),
        // Repair and simulate: plans, how much was done, events.
        Case {
            name: "repair: more primitives done than the plan has",
            files: vec![("w.ron", WORLD.to_string()), ("p.json", GOTO_N2.into()), ("c.json", "{}".into())],
            args: s(&["repair", "--world", "{dir}/w.ron", "--plan", "{dir}/p.json", "--done", "5", "--changes", "{dir}/c.json", "--domain", "navigation"]),
            code: 2,
            expect: s(&["5 primitives done", "the plan has 2"]),
        },
        Case {
            name: "repair: a plan that is not one",
            files: vec![("w.ron", WORLD.to_string()), ("p.json", "{\"goal\": \"At(n2)\", \"primitives\": [], \"status\": \"no_plan\"}".into()), ("c.json", "{}".into())],
            args: s(&["repair", "--world", "{dir}/w.ron", "--plan", "{dir}/p.json", "--done", "0", "--changes", "{dir}/c.json"]),
            code: 2,
            expect: s(&["p.json", "holds no plan"]),
        },
        Case {
            name: "repair: the done part does not execute",
            files: vec![("w.ron", WORLD.to_string()), ("p.json", GOTO_N2.replace("\"n2\", 100", "\"n1\", 100")), ("c.json", "{}".into())],
            args: s(&["repair", "--world", "{dir}/w.ron", "--plan", "{dir}/p.json", "--done", "2", "--changes", "{dir}/c.json", "--domain", "navigation"]),
            code: 2,
            expect: s(&["the 2 primitives done do not execute", "primitive 1"]),
        },
        Case {
            name: "repair: a change naming no node",
            files: vec![("w.ron", WORLD.to_string()), ("p.json", GOTO_N2.into()), ("c.json", "{\"closed_nodes\": [\"n7\"]}".into())],
            args: s(&["repair", "--world", "{dir}/w.ron", "--plan", "{dir}/p.json", "--done", "0", "--changes", "{dir}/c.json", "--domain", "navigation"]),
            code: 2,
            expect: s(&["c.json:1:", "n7"]),
        },
        Case {
            name: "simulate: events syntax",
            files: vec![("w.ron", WORLD.to_string()), ("e.json", "[\n  {\"after\": 1, \"changes\": {}},\n  {\"after\": }\n]".into())],
            args: s(&["simulate", "--world", "{dir}/w.ron", "--goal", "Reported(cup)", "--events", "{dir}/e.json"]),
            code: 2,
            expect: s(&["e.json:3:"]),
        },
        Case {
            name: "simulate: unknown event field",
            files: vec![("w.ron", WORLD.to_string()), ("e.ron", "[(after: 1, changes: (), when: 2)]".into())],
            args: s(&["simulate", "--world", "{dir}/w.ron", "--goal", "Reported(cup)", "--events", "{dir}/e.ron"]),
            code: 2,
            expect: s(&["e.ron:1:", "when"]),
        },
        Case {
            name: "simulate: events file of another kind",
            files: vec![("w.ron", WORLD.to_string()), ("e.txt", "after 1".into())],
            args: s(&["simulate", "--world", "{dir}/w.ron", "--goal", "Reported(cup)", "--events", "{dir}/e.txt"]),
            code: 2,
            expect: s(&["e.txt", ".json or .ron"]),
        },
        // Arguments.
        Case {
            name: "args: --levels 0",
            files: vec![("w.ron", WORLD.to_string())],
            args: plan_args(w, "Reported(cup)", &["--levels", "0"]),
            code: 2,
            expect: s(&["--levels 0"]),
        },
        Case {
            name: "args: unknown planner",
            files: vec![("w.ron", WORLD.to_string())],
            args: plan_args(w, "Reported(cup)", &["--planner", "magic"]),
            code: 2,
            expect: s(&["magic", "hipawo"]),
        },
    ]
}

#[test]
fn every_malformed_input_is_refused_with_a_clear_message() {
    let all = cases();
    assert!(all.len() >= 30, "{} cases", all.len());
    let mut failures = Vec::new();
    // Every message, as the user reads it (the test's folder written `{dir}`, the
    // repository `{repo}`): a golden file, `tests/snapshots/`.
    let mut messages = String::new();
    for (i, c) in all.iter().enumerate() {
        let dir = dir_of(&i.to_string());
        for (rel, content) in &c.files {
            let p = dir.join(rel);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(&p, fill(content, &dir)).unwrap();
            if rel.ends_with("hierarchy.ron") {
                link_shipped_folders(p.parent().unwrap());
            }
        }
        let args: Vec<String> = c.args.iter().map(|a| fill(a, &dir)).collect();
        let out = hipawo(&args);
        let text = if c.code == 2 {
            String::from_utf8_lossy(&out.stderr).into_owned()
        } else {
            String::from_utf8_lossy(&out.stdout).into_owned()
        };
        let root = Path::new(&repo("")).canonicalize().unwrap();
        let shown = text
            .trim_end()
            .replace(&*dir.to_string_lossy(), "{dir}")
            .replace(&*root.to_string_lossy(), "{repo}")
            .replace(&repo(""), "{repo}/");
        messages += &format!("{}\n    {shown}\n", c.name);
        let mut problems = Vec::new();
        if out.status.code() != Some(c.code) {
            problems.push(format!("exit {:?}, not {}", out.status.code(), c.code));
        }
        for e in &c.expect {
            let e = fill(e, &dir);
            if !text.contains(&e) {
                problems.push(format!("message lacks `{e}`"));
            }
        }
        if c.code == 2 && !c.name.starts_with("args: unknown") {
            if !out.stdout.is_empty() {
                problems.push("something on stdout".into());
            }
            if text.trim_end().lines().count() != 1 {
                problems.push("not one line".into());
            }
        }
        if c.args.iter().any(|a| a.contains("out.ron")) && dir.join("out.ron").exists() {
            problems.push("an output file was written".into());
        }
        if !problems.is_empty() {
            failures.push(format!(
                "{}: {}\n    {}",
                c.name,
                problems.join("; "),
                text.trim_end()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
    insta::assert_snapshot!("messages", messages);
}
