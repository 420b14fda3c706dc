//! Criterion benchmark of HiPAWO on every family of generated buildings
//! (`world_model::synthetic::Family`) at 1,600 and 10,000 nodes: `Reported(cup)` with the
//! fetch-and-report domain, in-library (the world model built once, before), and the
//! world model built from the checked world. `cargo bench -p hipawo-benches --bench families`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hipawo_refine::{Limits, PlannerKind, Status, parse_goal, plan};
use jah_domain::{WorldModel, load_hierarchy};
use world_model::synthetic::{Family, family_building};
use world_model::world::check_world;

fn families(c: &mut Criterion) {
    let h = load_hierarchy(&hipawo_benches::experiments::repo().join("domains/fetch-report"))
        .expect("shipped domain");
    let limits = Limits::default();
    let mut group = c.benchmark_group("families");
    group.sample_size(20);
    for family in Family::ALL {
        for nodes in [1_600, 10_000] {
            let world = check_world(family_building(family, nodes, 3), "generated")
                .expect("a generated world checks");
            let model = WorldModel::new(world.clone());
            let goal = parse_goal("Reported(cup)", &model).expect("the cup");
            let run = || {
                plan(&h, &model, &goal, PlannerKind::Hipawo, &limits)
                    .expect("a request the world makes")
            };
            assert_eq!(run().status, Status::Found, "{family} at {nodes}");
            let id = format!("{family} {nodes}");
            group.bench_function(BenchmarkId::new("plan", &id), |b| b.iter(run));
            group.bench_function(BenchmarkId::new("world model", &id), |b| {
                b.iter(|| WorldModel::new(world.clone()))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, families);
criterion_main!(benches);
