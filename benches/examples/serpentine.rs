//! Plans the far point of the large environment's serpentine continued (the
//! experiments' "Past the paper" sweep) a number of times, for profilers and side-by-side
//! timing: the world model built once, deterministic work, no timing harness.
//!
//! `cargo run --release -p hipawo-benches --example serpentine -- HOPS [REPS] [untimed]`:
//! the object HOPS edges from the start (2 × HOPS + 1 nodes navigated), `route` ordering,
//! HiPAWO on the fetch-report domain's two lowest levels. `untimed` lifts the planner's
//! time budget (for a profiler, under which the default budget ends a long plan early).

use hipawo_benches::experiments::{domain, points, run, serpentine};
use hipawo_refine::{Limits, PlannerKind};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(hops) = args.first().and_then(|a| a.parse::<usize>().ok()) else {
        eprintln!("usage: serpentine HOPS [REPS] [untimed]");
        return ExitCode::from(2);
    };
    let reps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let limits = if args.get(2).is_some_and(|a| a == "untimed") {
        Limits {
            timeout: None,
            ..Limits::default()
        }
    } else {
        Limits::default()
    };
    let h = domain();
    let world = serpentine(hops / 5 + 2, &[hops]);
    let Some(point) = points(&world).pop() else {
        eprintln!("serpentine: no point");
        return ExitCode::from(2);
    };
    let started = std::time::Instant::now();
    let mut expansions = 0;
    for _ in 0..reps {
        let report = run(&h, &world, &point, PlannerKind::Hipawo, &limits);
        expansions += report.stats.expansions;
    }
    println!(
        "{} nodes navigated: {reps} plans, {expansions} expansions, {:.1} ms a plan",
        point.nodes,
        started.elapsed().as_secs_f64() * 1e3 / reps as f64
    );
    ExitCode::SUCCESS
}
