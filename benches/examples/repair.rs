//! Repairs the plan of `benches/repair_case.rs` a number of times, for profilers
//! (`perf record`, `valgrind --tool=callgrind`): the worlds and the plan made once,
//! deterministic work; prints the repair, and the minimum and median time of a call.
//!
//! `cargo run --release -p hipawo-benches --example repair -- ROOMS [REPS]` (ROOMS × ROOMS
//! rooms of 100 nodes: 4 for 1,600 nodes, 10 for 10,000, 32 for 102,400)

use hipawo_benches::repair_case::repair_case;
use hipawo_refine::{Limits, Worlds, repair};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(rooms) = args.first().and_then(|a| a.parse::<usize>().ok()) else {
        eprintln!("usage: repair ROOMS [REPS]");
        return ExitCode::from(2);
    };
    let reps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1).max(1);
    let case = repair_case((rooms, rooms));
    let worlds = Worlds {
        first: &case.before,
        then: Vec::new(),
    };
    let limits = Limits::default();
    let mut times = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps {
        let started = std::time::Instant::now();
        let report = repair(
            &case.h,
            (&worlds, &case.after),
            &case.plan,
            case.done,
            &limits,
        )
        .expect("a request the plan makes");
        times.push(started.elapsed().as_secs_f64() * 1e3);
        last = Some(report);
    }
    let report = last.expect("one repair at least");
    times.sort_by(f64::total_cmp);
    let repaired: Vec<String> = report
        .repaired
        .iter()
        .map(|r| format!("L{} {}..{}", r.level, r.primitives.0, r.primitives.1))
        .collect();
    println!(
        "{} nodes: {:?}, {} primitives ({} done), repaired {}; {reps} repairs, {:.3} ms minimum, {:.3} ms median",
        case.before.node_count(),
        report.status,
        report.primitives.len(),
        case.done,
        repaired.join(", "),
        times[0],
        times[times.len() / 2],
    );
    ExitCode::SUCCESS
}
