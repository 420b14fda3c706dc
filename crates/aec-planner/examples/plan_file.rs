//! Plans the problem of a domain file: `cargo run --example plan_file -- FILE [MAX_STEPS]`.
use aec_planner::{Config, Planner};
fn main() {
    let path = std::env::args().nth(1).expect("a domain file");
    let max_steps = std::env::args().nth(2).map(|s| s.parse().unwrap());
    let d = ec_logic::domain_file::load_file(path.as_ref()).unwrap_or_else(|e| panic!("{e}"));
    let (o, s) = Planner::new(&d.theory, Config { max_steps, ..Config::default() }).plan(&d.problem);
    println!("{} {s:?}", o.status());
    if let Some(p) = o.plan() {
        print!("{}", p.tree_text());
    }
}
