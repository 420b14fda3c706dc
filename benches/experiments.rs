//! Criterion benchmarks of the paper's experiments (§6): Figure 9 (small environment,
//! HiPAWO / HP / CA) and Figure 11 (large environment, HiPAWO / CA), at every point.
//! `cargo bench -p hipawo-benches --bench experiments`; HTML under target/criterion/.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hipawo_benches::experiments::{domain, points, run, world};
use hipawo_refine::{Limits, PlannerKind, Status};

fn figures(c: &mut Criterion) {
    let h = domain();
    let limits = Limits::default();
    for (figure, file, planners) in [
        (
            "fig9",
            "figure7.ron",
            &[PlannerKind::Hipawo, PlannerKind::Hp, PlannerKind::Ca][..],
        ),
        (
            "fig11",
            "figure10.ron",
            &[PlannerKind::Hipawo, PlannerKind::Ca][..],
        ),
    ] {
        let model = world(file);
        let mut group = c.benchmark_group(figure);
        group.sample_size(20);
        for p in points(&model) {
            for &planner in planners {
                assert_eq!(run(&h, &model, &p, planner, &limits).status, Status::Found);
                group.bench_with_input(BenchmarkId::new(planner.name(), p.nodes), &p, |b, p| {
                    b.iter(|| run(&h, &model, p, planner, &limits))
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, figures);
criterion_main!(benches);
