//! Runs the chain benchmark's planning problem a number of times, for profilers
//! (`perf record`, `valgrind --tool=callgrind`) and for `benches/peers/aec-prolog.sh`:
//! deterministic work; each plan timed, the minimum and median printed.
//!
//! `cargo run --release -p hipawo-benches --example chain -- N flat|compound [REPS]`

use aec_planner::{Config, Outcome, Planner};
use hipawo_benches::rooms_chain;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(n), Some(kind)) = (args.first().and_then(|a| a.parse().ok()), args.get(1)) else {
        eprintln!("usage: chain N flat|compound [REPS]");
        return ExitCode::from(2);
    };
    let compound = match kind.as_str() {
        "flat" => false,
        "compound" => true,
        other => {
            eprintln!("chain: `{other}`: expected flat or compound");
            return ExitCode::from(2);
        }
    };
    let reps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1);
    let d = rooms_chain(n, compound);
    let planner = Planner::new(&d.theory, Config::default());
    let mut steps = 0;
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let started = std::time::Instant::now();
        let (outcome, stats) = planner.plan(&d.problem);
        times.push(started.elapsed().as_secs_f64() * 1e6);
        if !matches!(outcome, Outcome::Found(_)) {
            eprintln!("chain: no plan for N = {n}");
            return ExitCode::from(1);
        }
        steps = stats.resolution_steps;
    }
    times.sort_by(f64::total_cmp);
    println!(
        "N = {n} {kind}: {steps} resolution steps per plan, {reps} plans, min {:.1} us, median {:.1} us",
        times[0],
        times[times.len() / 2]
    );
    ExitCode::SUCCESS
}
