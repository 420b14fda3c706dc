use aec_planner::{Config, Planner};
use ec_logic::domain_file::load_str;
use std::path::Path;
fn main() {
    let compound = std::env::args().nth(1).as_deref() == Some("compound");
    let sizes: Vec<usize> = match std::env::args().nth(2) {
        Some(n) => vec![n.parse().unwrap()],
        None => vec![10, 16, 40],
    };
    let reps: usize = std::env::args().nth(3).map_or(1, |r| r.parse().unwrap());
    for n in sizes {
        let mut facts = Vec::new();
        for i in 1..n { facts.push(format!("\"Next(n{i}, n{})\", \"Next(n{}, n{i})\"", i + 1, i + 1)); }
        let extra = if compound { r#""Initiates(GoTo(Y), At(Y), T)",
        "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
        "Happens(GoTo(Y), T1, T4) <- HoldsAt(At(X), T1), Next(X, Z), Happens(Go(X, Z), T2), T1 < T2, T2 < T3, Happens(GoTo(Y), T3, T4)","# } else { "" };
        let text = format!(r#"( fluents: ["At(room)"], primitives: ["Go(from, to)"], compounds: [{}], statics: ["Next(from, to)"],
    axioms: ["Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)", "Terminates(Go(X, Y), At(X), T)", {extra}],
    facts: [{}], initially: ["At(n1)"], goal: ["At(n{n})"])"#, if compound {"\"GoTo(room)\""} else {""}, facts.join(", "));
        let d = load_str(&text, Path::new("c.ron"), "c").unwrap();
        let cfg = Config { max_steps: Some(20_000_000), ..Config::default() };
        let mut result = None;
        for _ in 0..reps { result = Some(Planner::new(&d.theory, cfg.clone()).plan(&d.problem)); }
        let (o, s) = result.unwrap();
        println!("n={n} {} steps={} backtracks={} refinements={} loop_cuts={} vf={} rounds={} ms={:.2}", o.status(), s.resolution_steps, s.backtracks, s.refinements, s.loop_cuts, s.validation_failures, s.deepening_rounds, s.wall_ms);
    }
}
