//! The world file of docs/file-formats.md: its example, RON and JSON, and
//! malformed files.

use std::path::{Path, PathBuf};
use world_model::world::{Format, check_world, decode_world, load_world, parse_world, save_world};
use world_model::world_binary;

const EXAMPLE: &str = r#"(
    rooms: ["r1", "r2"],
    spaces: [
        (name: "kitchen", room: "r1"),
        (name: "living", room: "r1"),
        (name: "hall", room: "r2"),
    ],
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

fn ron(text: &str) -> Result<world_model::world::CheckedWorld, world_model::world::WorldError> {
    parse_world(text, Format::Ron, Path::new("w.ron"))
}

#[test]
fn the_documented_example_loads_with_entry_nodes() {
    let w = ron(EXAMPLE).unwrap();
    assert_eq!(w.world().nodes.len(), 4);
    let entries: Vec<&str> = w
        .entry_nodes()
        .iter()
        .map(|&i| w.world().nodes[i].name.as_str())
        .collect();
    // n2 (kitchen) neighbours n3 (living); n3 neighbours n4 (hall).
    assert_eq!(entries, ["n2", "n3", "n4"]);
    assert!(!w.is_entry(w.node("n1").unwrap()));
}

#[test]
fn ron_and_json_round_trip() {
    let w = ron(EXAMPLE).unwrap().into_world();
    let dir = std::env::temp_dir().join(format!("wa-world-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["w.ron", "w.json", "w.hwb"] {
        let p: PathBuf = dir.join(name);
        save_world(&w, &p).unwrap();
        let back = load_world(&p).unwrap().into_world();
        assert_eq!(back, w, "{name}");
    }
    assert!(
        std::fs::read_dir(&dir).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .ends_with(".tmp"))
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[track_caller]
fn expect(from: &str, to: &str, line: usize, column: usize, message: &str) {
    assert!(EXAMPLE.contains(from), "{from}");
    let e = ron(&EXAMPLE.replacen(from, to, 1)).expect_err("should fail");
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(
        e.message.contains(message),
        "`{}` lacks `{message}`",
        e.message
    );
}

#[test]
fn malformed_worlds() {
    expect(
        "(\"n3\", \"n4\")",
        "(\"n3\", \"n9\")",
        14,
        48,
        "names node `n9`, which is not in `nodes`",
    );
    expect(
        "space: \"hall\"",
        "space: \"hal\"",
        12,
        29,
        "space `hal`, which is not in `spaces`",
    );
    expect(
        "room: \"r2\"",
        "room: \"r3\"",
        6,
        30,
        "room `r3`, which is not in `rooms`",
    );
    expect(
        "(name: \"n2\", space",
        "(name: \"n1\", space",
        10,
        16,
        "node `n1` is defined twice",
    );
    expect(
        "node: \"n4\")]",
        "node: \"n7\")]",
        15,
        35,
        "object `cup` is at node `n7`",
    );
    expect(
        "robot: (node: \"n1\"",
        "robot: (node: \"n0\"",
        16,
        19,
        "the robot starts at node `n0`",
    );
    expect(
        "(\"n1\", \"n2\")",
        "(\"n1\", \"n1\")",
        14,
        14,
        "joins a node to itself",
    );
    expect(
        "robot: (node: \"n1\", heading: 0.0),",
        "robot: (node: \"n1\", heading: 0.0),\n    facts: [\"KeyOf(key1, r2\"],",
        17,
        13,
        "`KeyOf(key1, r2` in `facts`: expected `Name(argument, ...)`",
    );
    expect(
        "robot: (node: \"n1\", heading: 0.0),",
        "robot: (node: \"n1\", heading: 0.0),\n    initially: [\"Locked(r2)\", \"2nd\"],",
        17,
        31,
        "`2nd` in `initially`: expected an atom",
    );
    expect("x: 4.0", "x: four", 12, 39, "Expected float");
    expect("robot: (node: \"n1\", heading: 0.0),", "", 17, 1, "robot");
}

#[test]
fn json_errors_have_positions() {
    let e = parse_world(
        "{\n  \"rooms\": [\"r1\",\n}",
        Format::Json,
        Path::new("w.json"),
    )
    .unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(!e.message.contains(" at line "), "{e}");
    let e = load_world(Path::new("world.yaml")).unwrap_err();
    assert!(e.message.contains(".ron, .json or .hwb"), "{e}");
}

/// The documented example with what the text forms may leave out: a clearance, floors,
/// initial task fluents and facts.
fn full_world() -> world_model::world::World {
    let mut w = ron(EXAMPLE).unwrap().into_world();
    w.nodes[1].clearance = Some(0.75);
    w.floors = vec![world_model::world::Floor {
        name: "ground".into(),
        rooms: vec!["r1".into(), "r2".into()],
    }];
    w.initially = vec!["Locked(r2)".into()];
    w.facts = vec!["KeyOf(key1, r2)".into(), "Charger(n1)".into()];
    w
}

#[test]
fn binary_form_round_trips_every_field() {
    let w = full_world();
    let bytes = world_binary::encode(&w).unwrap();
    assert!(bytes.starts_with(world_binary::MAGIC));
    let back = decode_world(&bytes, Path::new("w.hwb"))
        .unwrap()
        .into_world();
    assert_eq!(back, w);
    // Smaller than the JSON form.
    assert!(bytes.len() < serde_json::to_string(&w).unwrap().len());
}

#[test]
fn malformed_binary_worlds() {
    let bytes = world_binary::encode(&full_world()).unwrap();
    let err = |b: &[u8]| decode_world(b, Path::new("w.hwb")).unwrap_err();
    // Every truncation is an error, never a panic, and names the file.
    for n in 0..bytes.len() {
        let e = err(&bytes[..n]);
        assert_eq!((e.file.as_path(), e.line), (Path::new("w.hwb"), 0), "{e}");
    }
    let e = err(b"(rooms: [])");
    assert!(e.message.contains("not a binary world file"), "{e}");
    let mut other = bytes.clone();
    other[8] = 7;
    let e = err(&other);
    assert!(e.message.contains("version 7"), "{e}");
    let mut longer = bytes.clone();
    longer.push(0);
    let e = err(&longer);
    assert!(e.message.contains("1 byte after the world"), "{e}");
    // An index past its list (in a world without `initially` and `facts`, the last floor's
    // last room's index is the last byte before the two empty lists).
    let mut plain = full_world();
    plain.initially.clear();
    plain.facts.clear();
    let mut bad = world_binary::encode(&plain).unwrap();
    let at = bad.len() - 3;
    bad[at] = 9;
    let e = err(&bad);
    assert!(
        e.message.contains("room 9 does not exist (there are 2)"),
        "{e}"
    );
    // A world whose references do not resolve has no binary form.
    let mut w = full_world();
    w.edges.push(("n4".into(), "n9".into()));
    let e = world_binary::encode(&w).unwrap_err();
    assert!(e.contains("node `n9`"), "{e}");
    // A binary world is checked like a text one: version 1 names its references, and a
    // version-2 world can break the rules its indices cannot (a name given twice).
    let e = err(&world_binary::encode_v1(&w).unwrap());
    assert!(e.message.contains("n9"), "{e}");
    let mut w = full_world();
    let twice = w.objects[0].clone();
    w.objects.push(twice);
    let e = err(&world_binary::encode(&w).unwrap());
    assert!(e.message.contains("defined twice"), "{e}");
}

#[test]
fn versions_1_and_2_binary_worlds_are_still_read() {
    // Those versions have no `initially` and `facts`.
    let mut w = full_world();
    w.initially.clear();
    w.facts.clear();
    let v1 = world_binary::encode_v1(&w).unwrap();
    assert_eq!(v1[8], 1);
    let v2 = world_binary::encode_v2(&w).unwrap();
    assert_eq!(v2[8], 2);
    let v3 = world_binary::encode(&w).unwrap();
    assert_eq!(v3[8], world_binary::VERSION);
    assert!(v2.len() < v1.len());
    for bytes in [v1, v2, v3] {
        let back = decode_world(&bytes, Path::new("w.hwb")).unwrap();
        assert_eq!(back.world(), &w);
        assert_eq!(
            back.adjacency,
            check_world(w.clone(), "w").unwrap().adjacency
        );
    }
}

#[test]
fn shipped_ron_worlds_and_change_sets_are_plain_ron_read_as_ron_reads_them() {
    // The fast reader gives every shipped world and change set, and the value `ron`
    // gives: the same world in both forms.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let files = |dir: &str| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        v.sort();
        v
    };
    let worlds: Vec<PathBuf> = files("domains/worlds")
        .into_iter()
        .chain(files("fuzz/corpus/world_file"))
        .collect();
    assert!(worlds.len() >= 5, "{worlds:?}");
    for path in &worlds {
        let text = std::fs::read_to_string(path).unwrap();
        let plain = file_error::plain_ron::from_str::<world_model::world::World>(&text);
        let by_ron = ron::Options::default().from_str::<world_model::world::World>(&text);
        let json = |w: &world_model::world::World| serde_json::to_string(w).unwrap();
        assert!(plain.is_some(), "{}", path.display());
        assert_eq!(
            plain.as_ref().map(json),
            by_ron.ok().as_ref().map(json),
            "{}",
            path.display()
        );
    }
    for path in files("fuzz/corpus/changes") {
        let text = std::fs::read_to_string(&path).unwrap();
        type Changes = world_model::changes::ChangeSet;
        let plain = file_error::plain_ron::from_str::<Changes>(&text);
        let by_ron = ron::Options::default().from_str::<Changes>(&text).ok();
        if plain.is_some() {
            assert_eq!(plain, by_ron, "{}", path.display());
        }
    }
}
