//! A domain file (RON with clauses in the paper's notation): loads or fails with an
//! error, never panics. A domain that loads is planned with a small step budget.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = std::path::Path::new("fuzz.ron");
    if let Ok(d) = ec_logic::domain_file::load_str(text, path, "fuzz")
        && !d.problem.goal.is_empty()
    {
        let config = aec_planner::Config {
            max_steps: Some(2_000),
            max_depth: 4,
            ..aec_planner::Config::default()
        };
        let _ = aec_planner::Planner::new(&d.theory, config).plan(&d.problem);
    }
});
