//! `cargo xtask`: the project's tasks that cargo does not do.
//!
//! - `cargo xtask aec-chain [--reps N]`: the abductive planner on chains of rooms, flat
//!   and compound; prints a Markdown table of deterministic resolution steps beside the
//!   median wall time, and the growth per room compared with formula (8).

use aec_planner::{Config, Outcome, Planner};
use hipawo_benches::rooms_chain;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("aec-chain") => {
            let reps = args
                .iter()
                .position(|a| a == "--reps")
                .and_then(|i| args.get(i + 1))
                .and_then(|r| r.parse().ok())
                .unwrap_or(15);
            aec_chain(reps);
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("usage: cargo xtask aec-chain [--reps N]");
            ExitCode::from(2)
        }
    }
}

/// Median wall time (ms) over `reps` runs, and the deterministic step count.
fn measure(n: usize, compound: bool, reps: usize) -> (u64, usize, f64) {
    let d = rooms_chain(n, compound);
    let planner = Planner::new(&d.theory, Config::default());
    let mut times = Vec::new();
    let mut steps = 0;
    let mut len = 0;
    for _ in 0..reps {
        let t = Instant::now();
        let (outcome, stats) = planner.plan(&d.problem);
        times.push(t.elapsed().as_secs_f64() * 1000.0);
        steps = stats.resolution_steps;
        len = match outcome {
            Outcome::Found(p) => p.primitives().len(),
            other => panic!("chain {n}: {}", other.status()),
        };
    }
    times.sort_by(f64::total_cmp);
    (steps, len, times[times.len() / 2])
}

fn aec_chain(reps: usize) {
    for (compound, sizes) in [
        (false, vec![4, 6, 8, 10, 12, 14, 16]),
        (true, vec![4, 8, 10, 16, 24, 32, 40]),
    ] {
        println!(
            "\n### {} (median of {reps} runs)\n",
            if compound {
                "With the recursive compound GoTo"
            } else {
                "Flat (primitive Go only)"
            }
        );
        println!(
            "| N | plan length | resolution steps | steps ratio to previous row | median ms |"
        );
        println!("|---:|---:|---:|---:|---:|");
        let mut prev: Option<(usize, u64)> = None;
        for n in sizes {
            let (steps, len, ms) = measure(n, compound, reps);
            let ratio = prev.map_or(String::from("–"), |(pn, ps)| {
                // Per-room growth factor between the two rows.
                let per_room = (steps as f64 / ps as f64).powf(1.0 / (n - pn) as f64);
                format!("×{per_room:.2} per room")
            });
            println!("| {n} | {len} | {steps} | {ratio} | {ms:.3} |");
            prev = Some((n, steps));
        }
    }
}
