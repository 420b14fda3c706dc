//! Plans `Reported(cup)` on a generated building a number of times, for profilers
//! (`perf record`): the world model built once, deterministic work, no timing harness.
//!
//! `cargo run --release -p hipawo-benches --example family -- FAMILY NODES [REPS]`

use hipawo_refine::{Limits, PlannerKind, parse_goal, plan};
use jah_domain::{WorldModel, load_hierarchy};
use std::process::ExitCode;
use world_model::synthetic::{Family, family_building};
use world_model::world::check_world;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: family lattice|patches|corridors|halls|floors NODES [REPS]";
    let (Some(family), Some(nodes)) = (
        args.first().and_then(|a| a.parse::<Family>().ok()),
        args.get(1).and_then(|a| a.parse::<usize>().ok()),
    ) else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let reps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1);
    let h = load_hierarchy(&hipawo_benches::experiments::repo().join("domains/fetch-report"))
        .expect("shipped domain");
    let world = check_world(family_building(family, nodes, 3), "generated").expect("checks");
    let model = WorldModel::new(world);
    let goal = parse_goal("Reported(cup)", &model).expect("the cup");
    let started = std::time::Instant::now();
    let mut expansions = 0;
    for _ in 0..reps {
        let report = plan(&h, &model, &goal, PlannerKind::Hipawo, &Limits::default())
            .expect("a request the world makes");
        expansions += report.stats.expansions;
    }
    println!(
        "{family} {nodes}: {reps} plans, {expansions} expansions, {:.2} ms a plan",
        started.elapsed().as_secs_f64() * 1e3 / reps as f64
    );
    ExitCode::SUCCESS
}
