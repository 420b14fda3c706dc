//! World abstraction on the shared real maps: distance transform alone, and the whole
//! map → GVD → node graph pipeline. Target (issue 3): under 50 ms per map on one core.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use world_abstraction::distance::DistanceField;
use world_abstraction::gvd::GvdParams;
use world_abstraction::occupancy::load_map;
use world_abstraction::topology::node_graph;

const MAPS: [&str; 4] = [
    "ipa_lab_ipa",
    "ipa_lab_intel",
    "ipa_freiburg79",
    "aws_small_house",
];

fn maps(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps");
    let mut dt = c.benchmark_group("distance_transform");
    for name in MAPS {
        let grid = load_map(&root.join(name).join("map.yaml")).expect("shipped map");
        dt.bench_with_input(BenchmarkId::from_parameter(name), &grid, |b, g| {
            b.iter(|| black_box(DistanceField::of_free_space(g)))
        });
    }
    dt.finish();
    let mut graph = c.benchmark_group("gvd_node_graph");
    for name in MAPS {
        let grid = load_map(&root.join(name).join("map.yaml")).expect("shipped map");
        let params = GvdParams::default();
        graph.bench_with_input(BenchmarkId::from_parameter(name), &grid, |b, g| {
            b.iter(|| black_box(node_graph(g, &params)))
        });
    }
    graph.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = maps
}
criterion_main!(benches);
