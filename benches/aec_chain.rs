//! The abductive planner on a chain of N rooms (robot at n1, goal At(nN)), flat (with the
//! reachability bound, and without it as the paper's AEC searches) and with the recursive
//! compound GoTo. Reference figures and step counts: docs/performance.md.

use aec_planner::{Config, Planner};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hipawo_benches::rooms_chain;
use std::hint::black_box;

fn chain(c: &mut Criterion) {
    let mut flat = c.benchmark_group("aec_chain_flat");
    for n in [4, 6, 8, 10, 12, 14, 16] {
        let d = rooms_chain(n, false);
        let planner = Planner::new(&d.theory, Config::default());
        flat.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(planner.plan(&d.problem)))
        });
    }
    flat.finish();
    let mut unbounded = c.benchmark_group("aec_chain_flat_unbounded");
    for n in [10, 16] {
        let d = rooms_chain(n, false);
        let config = Config {
            reachability_bound: false,
            ..Config::default()
        };
        let planner = Planner::new(&d.theory, config);
        unbounded.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(planner.plan(&d.problem)))
        });
    }
    unbounded.finish();
    let mut compound = c.benchmark_group("aec_chain_compound");
    for n in [4, 8, 10, 16, 24, 32, 40] {
        let d = rooms_chain(n, true);
        let planner = Planner::new(&d.theory, Config::default());
        compound.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(planner.plan(&d.problem)))
        });
    }
    compound.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = chain
}
criterion_main!(benches);
