//! Randomly mutated world and semantics files: the loaders answer Ok or Err, never panic.

use proptest::prelude::*;
use std::path::Path;
use world_abstraction::semantics::parse_semantics;
use world_model::world::{Format, parse_world};

const WORLD: &str = r#"(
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

const SEMANTICS: &str = r#"(
    regions: [(name: "kitchen", polygon: [(0.0, 0.0), (3.2, 0.0), (3.2, 3.5), (0.0, 3.5)])],
    objects: [(name: "cup", x: 1.0, y: 1.5)],
    robot: Some((x: 8.0, y: 1.75, heading: 180.0)),
)"#;

const ALPHABET: &[char] = &[
    '(', ')', '[', ']', '{', '}', ',', '"', ':', '-', '.', 'e', '1', ' ', '\n', 'n', 'N', 'é',
];

fn mutate(text: &str, edits: &[(usize, u8, usize)]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for &(pos, kind, c) in edits {
        if chars.is_empty() {
            break;
        }
        let pos = pos % chars.len();
        let c = ALPHABET[c % ALPHABET.len()];
        match kind % 3 {
            0 => {
                chars.remove(pos);
            }
            1 => chars.insert(pos, c),
            _ => chars[pos] = c,
        }
    }
    chars.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_worlds_never_panic(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..8)) {
        let ron_text = mutate(WORLD, &edits);
        if let Ok(w) = parse_world(&ron_text, Format::Ron, Path::new("w.ron")) {
            // Whatever loads is consistent: every entry node has a neighbour in another space.
            for i in w.entry_nodes() {
                prop_assert!(w.adjacency[i].iter().any(|&j| w.world().nodes[j].space != w.world().nodes[i].space));
            }
        }
        let json = serde_json::to_string(&parse_world(WORLD, Format::Ron, Path::new("w.ron")).unwrap().into_world()).unwrap();
        let _ = parse_world(&mutate(&json, &edits), Format::Json, Path::new("w.json"));
    }

    #[test]
    fn mutated_semantics_never_panic(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..8)) {
        let _ = parse_semantics(&mutate(SEMANTICS, &edits), Path::new("s.ron"));
    }
}

const MAP_YAML: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, ..ProptestConfig::default() })]

    #[test]
    fn mutated_maps_never_panic(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..6),
        bytes in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..6),
        case in any::<u32>(),
    ) {
        let dir = std::env::temp_dir().join(format!("wa-nopanic-{}-{case}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut pgm = b"P5\n8 4\n255\n".to_vec();
        pgm.extend((0..32u8).map(|i| if i % 3 == 0 { 0 } else { 254 }));
        for (pos, b) in bytes {
            let pos = pos % pgm.len();
            pgm[pos] = b;
        }
        std::fs::write(dir.join("m.pgm"), &pgm).unwrap();
        let yaml = dir.join("m.yaml");
        std::fs::write(&yaml, mutate(MAP_YAML, &edits)).unwrap();
        let _ = world_abstraction::occupancy::load_map(&yaml);
        std::fs::write(&yaml, MAP_YAML).unwrap();
        if let Ok(grid) = world_abstraction::occupancy::load_map(&yaml) {
            // Whatever loads builds a graph without panicking.
            let _ = world_abstraction::topology::node_graph(&grid, &world_abstraction::gvd::GvdParams::default());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
