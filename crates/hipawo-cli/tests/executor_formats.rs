//! `hipawo plan --format bt-xml | nav2-poses | dot`: each parsed back by a parser of its
//! format and checked against the plan and the world; names with `&`, `<` and `"` kept
//! through every export and the SVG picture.

mod common;

use common::{hipawo, repo, stdout};

use serde::Deserialize;
use serde_json::Value;
use std::collections::BTreeMap;
use std::process::Command;

/// A world whose names need escaping in XML, YAML and DOT.
const AWKWARD: &str = r#"(
    rooms: ["r&1", "r2"],
    spaces: [(name: "s<1", room: "r&1"), (name: "s2", room: "r2")],
    nodes: [
        (name: "n\"1", space: "s<1", x: 0.0, y: 0.0),
        (name: "n&2", space: "s<1", x: 1.0, y: 0.5),
        (name: "n3", space: "s2", x: 2.0, y: 0.5),
    ],
    edges: [("n\"1", "n&2"), ("n&2", "n3")],
    objects: [(name: "cup", node: "n3"), (name: "b<k&", node: "n&2")],
    robot: (node: "n\"1", heading: 90.0),
)"#;

fn awkward_world() -> String {
    let p = std::env::temp_dir().join(format!("hipawo-exec-{}-awkward.ron", std::process::id()));
    std::fs::write(&p, AWKWARD).unwrap();
    p.to_string_lossy().into_owned()
}

/// The plan (JSON), each node's coordinates and the robot's start, for a world and goal.
fn plan_and_nodes(world: &str, goal: &str) -> (Value, BTreeMap<String, (f64, f64)>, String) {
    let plan: Value = serde_json::from_str(&stdout(&[
        "plan", "--world", world, "--goal", goal, "--format", "json",
    ]))
    .unwrap();
    let w: Value = serde_json::from_str(&stdout(&["world", "show", "--world", world])).unwrap();
    let nodes = w["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            (
                n["name"].as_str().unwrap().to_owned(),
                (n["x"].as_f64().unwrap(), n["y"].as_f64().unwrap()),
            )
        })
        .collect();
    (plan, nodes, w["robot"]["node"].as_str().unwrap().to_owned())
}

/// A primitive's text as the exports name it, a term of the domain language:
/// `Goto(n5, 150)`, a name that is not a plain lower-case word quoted (`Goto('n&2', 100)`).
fn text(p: &Value) -> String {
    let name = |s: &str| {
        let plain = s.chars().next().is_some_and(|c| c.is_ascii_lowercase())
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if plain {
            s.to_owned()
        } else {
            format!("'{s}'")
        }
    };
    let args: Vec<String> = p["args"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| match a {
            Value::String(s) => name(s),
            n => n.to_string(),
        })
        .collect();
    if args.is_empty() {
        p["action"].as_str().unwrap().to_owned()
    } else {
        format!("{}({})", p["action"].as_str().unwrap(), args.join(", "))
    }
}

/// Checks a BehaviorTree.CPP v4 file's structure against the plan: the root's format,
/// one tree (the one to execute), `Sequence`s above the leaves, one leaf per primitive in
/// order, every leaf's ID and ports declared in `TreeNodesModel`, each move's goal at its
/// node facing the way the robot arrives.
fn check_bt(xml: &str, plan: &Value, nodes: &BTreeMap<String, (f64, f64)>, start: &str) {
    let doc = roxmltree::Document::parse(xml).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "root");
    assert_eq!(root.attribute("BTCPP_format"), Some("4"));
    let trees: Vec<_> = root
        .children()
        .filter(|n| n.has_tag_name("BehaviorTree"))
        .collect();
    assert_eq!(trees.len(), 1, "one tree per file");
    assert_eq!(
        trees[0].attribute("ID"),
        root.attribute("main_tree_to_execute")
    );
    let model = root
        .children()
        .find(|n| n.has_tag_name("TreeNodesModel"))
        .expect("a model of the nodes");
    let declared: BTreeMap<&str, Vec<&str>> = model
        .children()
        .filter(|n| n.is_element())
        .map(|a| {
            assert_eq!(a.tag_name().name(), "Action");
            let ports = a
                .children()
                .filter(|p| p.has_tag_name("input_port"))
                .map(|p| p.attribute("name").unwrap())
                .collect();
            (a.attribute("ID").unwrap(), ports)
        })
        .collect();
    let leaves: Vec<_> = trees[0]
        .descendants()
        .filter(|n| n.is_element() && !n.has_children() && !n.has_tag_name("BehaviorTree"))
        .collect();
    for n in trees[0]
        .descendants()
        .filter(|n| n.is_element() && n.has_children())
    {
        if n != trees[0] {
            assert_eq!(n.tag_name().name(), "Sequence");
            assert!(n.attribute("name").is_some());
        }
    }
    let primitives = plan["primitives"].as_array().unwrap();
    assert_eq!(leaves.len(), primitives.len());
    // The estimated duration in a comment before each node of the tree.
    let estimate = |n: &roxmltree::Node| -> f64 {
        let c = n
            .prev_siblings()
            .skip(1)
            .find(|s| !s.is_text())
            .filter(|s| s.is_comment())
            .unwrap_or_else(|| panic!("no comment before `{:?}`", n.attribute("name")));
        let t = c.text().unwrap().trim();
        t.strip_prefix("estimated ")
            .and_then(|t| t.strip_suffix(" s"))
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("`{t}`"))
    };
    let mut at = nodes[start];
    let mut leaf_seconds = Vec::new();
    for (leaf, p) in leaves.iter().zip(primitives) {
        let expected = match p["action"].as_str().unwrap() {
            "Goto" => {
                let to = nodes[p["args"][0].as_str().unwrap()];
                (to.0 - at.0).hypot(to.1 - at.1) / 0.5
            }
            "Turn" => p["args"][2].as_f64().unwrap() / 90.0,
            _ => 0.0,
        };
        assert!((estimate(leaf) - expected).abs() < 0.051, "{p}");
        leaf_seconds.push((leaf.id(), expected));
        assert_eq!(leaf.attribute("name"), Some(text(p).as_str()));
        let id = leaf.tag_name().name();
        let ports = declared
            .get(id)
            .unwrap_or_else(|| panic!("`{id}` not declared"));
        for a in leaf.attributes().filter(|a| a.name() != "name") {
            assert!(
                ports.contains(&a.name()),
                "`{id}`: port `{}` not declared",
                a.name()
            );
        }
        match p["action"].as_str().unwrap() {
            "Goto" => {
                assert_eq!(id, "NavigateToPose");
                let to = nodes[p["args"][0].as_str().unwrap()];
                let f: Vec<&str> = leaf.attribute("goal").unwrap().split(';').collect();
                assert_eq!((f.len(), f[1]), (9, "map"), "stamp;frame;x;y;z;qx;qy;qz;qw");
                let num = |i: usize| f[i].parse::<f64>().unwrap();
                assert!((num(2) - to.0).abs() < 1e-3 && (num(3) - to.1).abs() < 1e-3);
                let yaw = 2.0 * num(7).atan2(num(8));
                let bearing = (to.1 - at.1).atan2(to.0 - at.0);
                assert!(angle(yaw - bearing) < 1e-4, "{yaw} against {bearing}");
                at = to;
            }
            "Turn" => {
                assert_eq!(id, "Spin");
                let r: f64 = leaf.attribute("spin_dist").unwrap().parse().unwrap();
                let deg = p["args"][2].as_f64().unwrap().to_radians();
                let sign = if p["args"][1] == "left" { 1.0 } else { -1.0 };
                assert!((r - sign * deg).abs() < 1e-5);
            }
            other => assert_eq!(id, other),
        }
    }
    // A sequence's estimate is its leaves' in all.
    for n in trees[0]
        .descendants()
        .filter(|n| n.is_element() && n.has_tag_name("Sequence"))
    {
        let sum: f64 = leaf_seconds
            .iter()
            .filter(|(id, _)| n.descendants().any(|d| d.id() == *id))
            .map(|l| l.1)
            .sum();
        assert!(
            (estimate(&n) - sum).abs() < 0.051,
            "{:?}",
            n.attribute("name")
        );
    }
}

fn angle(d: f64) -> f64 {
    let d = d.rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

#[derive(Deserialize)]
struct PoseFile {
    frame_id: String,
    segments: Vec<Segment>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Segment {
    Moves {
        primitives: (usize, usize),
        estimated_seconds: f64,
        poses: Vec<PoseStamped>,
    },
    Action {
        action: String,
        primitive: usize,
    },
}

#[derive(Deserialize)]
struct PoseStamped {
    header: Header,
    node: String,
    pose: Pose,
}

#[derive(Deserialize)]
struct Header {
    frame_id: String,
}

#[derive(Deserialize)]
struct Pose {
    position: Xyz,
    orientation: Quaternion,
}

#[derive(Deserialize)]
struct Xyz {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Deserialize)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

/// Checks the nav2 pose lists: every move's pose at its node facing the way it arrives,
/// the runs split at every other primitive, the durations from the speed and turn rate.
fn check_poses(yaml: &str, plan: &Value, nodes: &BTreeMap<String, (f64, f64)>, start: &str) {
    let f: PoseFile = serde_saphyr::from_str(yaml).expect("YAML of the documented shape");
    assert_eq!(f.frame_id, "map");
    let primitives = plan["primitives"].as_array().unwrap();
    let mut covered = 0;
    let mut at = nodes[start];
    for s in &f.segments {
        match s {
            Segment::Action { action, primitive } => {
                assert_eq!(*primitive, covered);
                assert_eq!(*action, text(&primitives[covered]));
                assert!(
                    !["Goto", "Turn"].contains(&primitives[covered]["action"].as_str().unwrap())
                );
                covered += 1;
            }
            Segment::Moves {
                primitives: (a, b),
                estimated_seconds,
                poses,
            } => {
                assert_eq!(*a, covered);
                let run = &primitives[*a..*b];
                let gotos: Vec<&Value> = run.iter().filter(|p| p["action"] == "Goto").collect();
                assert_eq!(poses.len(), gotos.len());
                let mut seconds = 0.0;
                for p in run {
                    if p["action"] == "Turn" {
                        seconds += p["args"][2].as_f64().unwrap() / 90.0;
                    }
                }
                for (pose, g) in poses.iter().zip(gotos) {
                    assert_eq!(pose.header.frame_id, "map");
                    assert_eq!(pose.node, g["args"][0].as_str().unwrap());
                    let to = nodes[&pose.node];
                    let (px, py) = (pose.pose.position.x, pose.pose.position.y);
                    assert!((px - to.0).abs() < 1e-3 && (py - to.1).abs() < 1e-3);
                    assert_eq!(pose.pose.position.z, 0.0);
                    let q = &pose.pose.orientation;
                    assert_eq!((q.x, q.y), (0.0, 0.0));
                    let yaw = 2.0 * q.z.atan2(q.w);
                    assert!(angle(yaw - (to.1 - at.1).atan2(to.0 - at.0)) < 1e-4);
                    seconds += (to.0 - at.0).hypot(to.1 - at.1) / 0.5;
                    at = to;
                }
                assert!(
                    (estimated_seconds - seconds).abs() < 0.01,
                    "{estimated_seconds} against {seconds}"
                );
                covered = *b;
            }
        }
    }
    assert_eq!(covered, primitives.len());
}

/// Checks a DOT file's shape: one statement a line, every edge between declared nodes,
/// a tree (one edge fewer than nodes, every node but the first a child once), labels
/// that unescape to the plan's steps.
fn check_dot(dot: &str, plan: &Value) -> Vec<String> {
    let lines: Vec<&str> = dot.lines().collect();
    assert_eq!(lines[0], "digraph plan {");
    assert_eq!(*lines.last().unwrap(), "}");
    let mut labels = BTreeMap::new();
    let mut children = BTreeMap::new();
    for l in &lines[1..lines.len() - 1] {
        let l = l.trim();
        if let Some((id, rest)) = l.split_once(" [label=\"") {
            let label = unescape(rest.rsplit_once('"').unwrap().0);
            labels.insert(id.to_owned(), label);
        } else if let Some((a, b)) = l.trim_end_matches(';').split_once(" -> ") {
            *children.entry(b.to_owned()).or_insert(0) += 1;
            assert!(labels.contains_key(a) && labels.contains_key(b), "{l}");
        } else {
            assert!(l.starts_with("rankdir") || l.starts_with("node ["), "{l}");
        }
    }
    assert_eq!(children.len(), labels.len() - 1);
    assert!(children.values().all(|&n| n == 1));
    let primitives = plan["primitives"].as_array().unwrap();
    for (i, p) in primitives.iter().enumerate() {
        let want = format!("{}. {}  (", i + 1, text(p));
        assert!(labels.values().any(|l| l.starts_with(&want)), "{want}");
    }
    graphviz_renders(dot);
    labels.into_values().collect()
}

/// Where Graphviz is installed (`.ci/run` installs it where it can), `dot -Tsvg` renders
/// the file without a complaint into well-formed SVG.
fn graphviz_renders(dot: &str) {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let Ok(mut child) = Command::new("dot")
        .arg("-Tsvg")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    else {
        eprintln!("Graphviz's `dot` is not installed: the DOT file is checked by its shape only");
        return;
    };
    child
        .stdin
        .take()
        .unwrap()
        .write_all(dot.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let complaint = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && complaint.trim().is_empty(),
        "dot: {complaint}"
    );
    let svg = String::from_utf8(out.stdout).unwrap();
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let doc = roxmltree::Document::parse_with_options(&svg, options)
        .expect("Graphviz writes well-formed SVG");
    // One drawn node per node of the file.
    let drawn = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("node"))
        .count();
    assert_eq!(drawn, dot.matches(" [label=\"").count());
}

fn unescape(s: &str) -> String {
    s.replace("\\\"", "\"").replace("\\\\", "\\")
}

fn all_formats(world: &str, goal: &str) -> Vec<String> {
    let (plan, nodes, start) = plan_and_nodes(world, goal);
    let start = start.as_str();
    let base = ["plan", "--world", world, "--goal", goal, "--format"];
    let xml = stdout(&[&base[..], &["bt-xml"]].concat());
    check_bt(&xml, &plan, &nodes, start);
    let yaml = stdout(&[&base[..], &["nav2-poses"]].concat());
    check_poses(&yaml, &plan, &nodes, start);
    let dot = stdout(&[&base[..], &["dot"]].concat());
    let labels = check_dot(&dot, &plan);
    if Command::new("dot").arg("-V").output().is_ok() {
        let mut child = Command::new("dot")
            .arg("-Tsvg")
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        use std::io::Write as _;
        child
            .stdin
            .take()
            .unwrap()
            .write_all(dot.as_bytes())
            .unwrap();
        assert!(child.wait().unwrap().success(), "Graphviz refuses the DOT");
    }
    labels
}

#[test]
fn the_shipped_plans_as_behaviour_trees_pose_lists_and_graphs() {
    all_formats(&repo("domains/worlds/figure6.ron"), "Reported(cup)");
    all_formats(&repo("domains/worlds/office.ron"), "Reported(cup)");
}

#[test]
fn names_that_need_escaping_survive_every_export_and_the_picture() {
    let world = awkward_world();
    let labels = all_formats(&world, "Reported(cup)");
    assert!(labels.iter().any(|l| l.contains("'r&1'")), "{labels:?}");
    assert!(labels.iter().any(|l| l.contains("'s<1'")), "{labels:?}");
    let xml = stdout(&[
        "plan",
        "--world",
        &world,
        "--goal",
        "Reported(cup)",
        "--format",
        "bt-xml",
    ]);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let names: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute("name"))
        .collect();
    assert!(names.iter().any(|n| n.contains("'n&2'")), "{names:?}");
    assert!(names.iter().any(|n| n.contains("'s<1'")), "{names:?}");
    // The picture.
    let svg = std::env::temp_dir().join(format!("hipawo-exec-{}-awkward.svg", std::process::id()));
    let svg_s = svg.to_string_lossy().into_owned();
    stdout(&["render", "--world", &world, "--out", &svg_s]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let shown: String = doc
        .descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect();
    // Nodes (with their spaces) and objects are named in the picture.
    for name in ["n\"1", "n&2", "s<1", "b<k&"] {
        assert!(shown.contains(name), "`{name}` not shown in the picture");
    }
}

#[test]
fn speeds_must_be_positive() {
    let out = hipawo(&[
        "plan",
        "--goal",
        "Reported(cup)",
        "--format",
        "dot",
        "--speed",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--speed"));
}

/// Checks a world's nav2 route graph: GeoJSON (a `FeatureCollection` of `Feature`s, each
/// with `properties` and a `Point` or `MultiLineString` geometry of coordinate pairs), one
/// point per node at its coordinates with its name, space and room, each edge both ways
/// with its length as cost, ids unique.
fn check_route_graph(world: &str) {
    let text = stdout(&[
        "world",
        "export",
        "--world",
        world,
        "--format",
        "nav2-route",
    ]);
    let geo: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(geo["type"], "FeatureCollection");
    let features = geo["features"].as_array().unwrap();
    let w: Value = serde_json::from_str(&stdout(&["world", "show", "--world", world])).unwrap();
    let (nodes, edges) = (
        w["nodes"].as_array().unwrap(),
        w["edges"].as_array().unwrap(),
    );
    assert_eq!(features.len(), nodes.len() + 2 * edges.len());
    let pair = |c: &Value| -> (f64, f64) {
        let c = c.as_array().expect("a position");
        assert_eq!(c.len(), 2);
        (c[0].as_f64().unwrap(), c[1].as_f64().unwrap())
    };
    let xy = |n: &Value| (n["x"].as_f64().unwrap(), n["y"].as_f64().unwrap());
    let mut ids = std::collections::BTreeSet::new();
    let mut directed = std::collections::BTreeSet::new();
    for f in features {
        assert_eq!(f["type"], "Feature");
        let p = f["properties"].as_object().expect("properties");
        assert!(ids.insert(p["id"].as_u64().unwrap()), "ids are unique");
        let g = &f["geometry"];
        match g["type"].as_str().unwrap() {
            "Point" => {
                let n = &nodes[p["id"].as_u64().unwrap() as usize];
                assert_eq!(pair(&g["coordinates"]), xy(n));
                assert_eq!(p["metadata"]["name"], n["name"]);
                assert_eq!(p["metadata"]["space"], n["space"]);
                assert_eq!(p["frame"], "map");
            }
            "MultiLineString" => {
                let (s, e) = (p["startid"].as_u64().unwrap(), p["endid"].as_u64().unwrap());
                let (a, b) = (&nodes[s as usize], &nodes[e as usize]);
                let ((ax, ay), (bx, by)) = (xy(a), xy(b));
                assert!((p["cost"].as_f64().unwrap() - (bx - ax).hypot(by - ay)).abs() < 1e-9);
                let line = g["coordinates"][0].as_array().unwrap();
                assert_eq!((pair(&line[0]), pair(&line[1])), (xy(a), xy(b)));
                directed.insert((
                    a["name"].as_str().unwrap().to_owned(),
                    b["name"].as_str().unwrap().to_owned(),
                ));
            }
            other => panic!("unexpected geometry {other}"),
        }
    }
    for e in edges {
        let (a, b) = (
            e[0].as_str().unwrap().to_owned(),
            e[1].as_str().unwrap().to_owned(),
        );
        assert!(directed.contains(&(a.clone(), b.clone())) && directed.contains(&(b, a)));
    }
}

#[test]
fn the_route_graph_for_nav2() {
    check_route_graph(&repo("domains/worlds/office.ron"));
    check_route_graph(&awkward_world());
}

/// Checks a world's rooms JSON against the world: every room and space with its nodes'
/// bounding box, a centre among its nodes, its entry nodes exactly those with an edge
/// leaving it; a door for every edge between two rooms.
fn check_rooms(world: &str) {
    let text = stdout(&[
        "world",
        "export",
        "--world",
        world,
        "--format",
        "rooms-json",
    ]);
    let r: Value = serde_json::from_str(&text).expect("JSON");
    let w: Value = serde_json::from_str(&stdout(&["world", "show", "--world", world])).unwrap();
    let nodes = w["nodes"].as_array().unwrap();
    let space_room: BTreeMap<&str, &str> = w["spaces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["name"].as_str().unwrap(), s["room"].as_str().unwrap()))
        .collect();
    let node = |n: &str| nodes.iter().find(|x| x["name"] == n).unwrap();
    let space = |n: &str| node(n)["space"].as_str().unwrap().to_owned();
    let room = |n: &str| space_room[space(n).as_str()].to_owned();
    let edges: Vec<(String, String)> = w["edges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e[0].as_str().unwrap().to_owned(),
                e[1].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    for (key, of) in [
        ("spaces", &space as &dyn Fn(&str) -> String),
        ("rooms", &room),
    ] {
        let listed = r[key].as_array().unwrap();
        assert_eq!(listed.len(), w[key].as_array().unwrap().len());
        for e in listed {
            let name = e["name"].as_str().unwrap();
            let members: Vec<&Value> = nodes
                .iter()
                .filter(|n| of(n["name"].as_str().unwrap()) == name)
                .collect();
            assert_eq!(e["nodes"], members.len());
            let (lo, hi) = (&e["bounding_box"]["min"], &e["bounding_box"]["max"]);
            for n in &members {
                let (x, y) = (n["x"].as_f64().unwrap(), n["y"].as_f64().unwrap());
                assert!(lo[0].as_f64().unwrap() <= x && x <= hi[0].as_f64().unwrap());
                assert!(lo[1].as_f64().unwrap() <= y && y <= hi[1].as_f64().unwrap());
            }
            assert!(members.iter().any(|n| n["name"] == e["centre"]));
            assert!(e["hull_area_m2"].as_f64().unwrap() >= 0.0);
            let mut want: Vec<&str> = members
                .iter()
                .map(|n| n["name"].as_str().unwrap())
                .filter(|n| {
                    edges
                        .iter()
                        .any(|(a, b)| (a == n && of(b) != name) || (b == n && of(a) != name))
                })
                .collect();
            let mut got: Vec<&str> = e["entry_nodes"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_str().unwrap())
                .collect();
            want.sort();
            got.sort();
            assert_eq!(got, want, "{key} {name}");
        }
    }
    let doors = r["doors"].as_array().unwrap();
    let between: Vec<&(String, String)> =
        edges.iter().filter(|(a, b)| room(a) != room(b)).collect();
    assert_eq!(doors.len(), between.len());
    for (d, (a, b)) in doors.iter().zip(between) {
        assert_eq!(d["nodes"], serde_json::json!([a, b]));
        assert_eq!(d["rooms"], serde_json::json!([room(a), room(b)]));
    }
}

#[test]
fn rooms_spaces_and_doors_as_json() {
    check_rooms(&repo("domains/worlds/house.ron"));
    check_rooms(&repo("domains/worlds/office.ron"));
    check_rooms(&awkward_world());
}

#[test]
fn without_a_plan_the_executor_formats_write_nothing_and_exit_1() {
    let changes = std::env::temp_dir().join(format!("hipawo-exec-{}-cut.json", std::process::id()));
    std::fs::write(&changes, r#"{"blocked_edges": [["n5", "n7"]]}"#).unwrap();
    for format in ["bt-xml", "nav2-poses", "dot"] {
        let out = hipawo(&[
            "plan",
            "--goal",
            "Reported(cup)",
            "--changes",
            changes.to_str().unwrap(),
            "--format",
            format,
        ]);
        assert_eq!(out.status.code(), Some(1), "{format}");
        assert!(out.stdout.is_empty(), "{format}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("no_plan"),
            "{format}"
        );
    }
}
