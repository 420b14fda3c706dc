//! Criterion benchmark of local repair against planning the rest afresh, after one
//! blocked edge ahead of the robot, at 1,600, 10,000 and 102,400 nodes (in-library: the
//! worlds are built first). `cargo bench -p hipawo-benches --bench repair`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hipawo_benches::repair_case::repair_case;
use hipawo_refine::{Limits, Status, Worlds, parse_goal, plan_from, repair};

fn repair_against_replan(c: &mut Criterion) {
    let limits = Limits::default();
    let mut group = c.benchmark_group("repair");
    group.sample_size(20);
    for (rooms, nodes) in [((4, 4), 1_600), ((10, 10), 10_000), ((32, 32), 102_400)] {
        let case = repair_case(rooms);
        let worlds = Worlds {
            first: &case.before,
            then: Vec::new(),
        };
        let run = || {
            repair(
                &case.h,
                (&worlds, &case.after),
                &case.plan,
                case.done,
                &limits,
            )
            .expect("a request the plan makes")
        };
        let r = run();
        assert_eq!(r.status, Status::Found, "{:?}", r.reason);
        let goal = parse_goal("Reported(cup)", &case.after).expect("the cup");
        let fresh = || {
            plan_from(&case.h, &case.after, &goal, r.planner, &limits, &r.now)
                .expect("a request the world makes")
        };
        assert_eq!(fresh().status, Status::Found);
        group.bench_function(BenchmarkId::new("local repair", nodes), |b| b.iter(run));
        group.bench_function(BenchmarkId::new("full replan", nodes), |b| b.iter(fresh));
    }
    group.finish();
}

criterion_group!(benches, repair_against_replan);
criterion_main!(benches);
