//! World abstraction on the shared real maps: the distance transform alone, map → GVD →
//! node graph, and map → GVD → room segmentation, on one core
//! (`cargo bench -p hipawo-benches --bench gvd_maps`; figures in docs/performance.md).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use world_abstraction::distance::DistanceField;
use world_abstraction::gvd::{self, GvdParams};
use world_abstraction::occupancy::load_map;
use world_abstraction::segmentation::{SegmentationParams, segment_rooms};
use world_abstraction::topology::node_graph;
use world_abstraction::topology::pruned_skeleton;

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
    let mut rooms = c.benchmark_group("gvd_and_segmentation");
    for name in MAPS {
        let grid = load_map(&root.join(name).join("map.yaml")).expect("shipped map");
        let params = GvdParams::default();
        rooms.bench_with_input(BenchmarkId::from_parameter(name), &grid, |b, g| {
            b.iter(|| {
                let field = DistanceField::of_free_space(g);
                let skeleton = pruned_skeleton(
                    &gvd::skeleton(&field, g.resolution, &params),
                    &field,
                    &params,
                );
                black_box(segment_rooms(
                    g,
                    &field,
                    &skeleton,
                    &SegmentationParams::default(),
                ))
            })
        });
    }
    rooms.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = maps
}
criterion_main!(benches);
