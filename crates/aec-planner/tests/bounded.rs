//! Domains that could make the search run forever end within their budgets.

use aec_planner::{Budget, Config, Outcome, Planner};
use ec_logic::domain_file::load_str;
use std::path::Path;
use std::time::Duration;

/// `Wander` recurses with a base case that never applies: a bounded search must end.
const WANDER: &str = r#"(
    fluents: ["At(room)", "Found()"],
    primitives: ["Step()", "Look()"],
    compounds: ["Wander()"],
    axioms: [
        "Initiates(Look(), Found(), T) <- HoldsAt(At(treasure), T)",
        "Initiates(Wander(), Found(), T)",
        "Happens(Wander(), T1, T2) <- HoldsAt(At(treasure), T1), Happens(Look(), T1)",
        "Happens(Wander(), T1, T3) <- Happens(Step(), T1), T1 < T2, Happens(Wander(), T2, T3)",
    ],
    initially: ["At(home)"],
    goal: ["Found()"],
)"#;

#[test]
fn recursion_without_reachable_base_case_is_cut_by_the_loop_check() {
    let d = load_str(WANDER, Path::new("wander.ron"), "wander").unwrap();
    let config = Config {
        max_depth: 3,
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(outcome.plan().is_none(), "{}", outcome.status());
    assert!(stats.loop_cuts > 0);
}

#[test]
fn recursion_without_loop_check_hits_the_event_cap() {
    let d = load_str(WANDER, Path::new("wander.ron"), "wander").unwrap();
    let config = Config {
        max_depth: 3,
        loop_check: false,
        max_events: 500,
        ..Config::default()
    };
    let (outcome, _) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(
        matches!(outcome, Outcome::BudgetExhausted(Budget::Events)),
        "{}",
        outcome.status()
    );
}

fn long_flat_chain() -> ec_logic::DomainFile {
    let facts: Vec<String> = (1..40)
        .map(|i| format!("\"Next(n{i}, n{})\", \"Next(n{}, n{i})\"", i + 1, i + 1))
        .collect();
    let text = format!(
        r#"( fluents: ["At(room)"], primitives: ["Go(from, to)"], statics: ["Next(from, to)"],
        axioms: ["Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)", "Terminates(Go(X, Y), At(X), T)"],
        facts: [{}], initially: ["At(n1)"], goal: ["At(n40)"] )"#,
        facts.join(", ")
    );
    load_str(&text, Path::new("chain40.ron"), "chain40").unwrap()
}

#[test]
fn step_budget_is_exact() {
    let d = long_flat_chain();
    // Without the reachability bound, which would make the chain a short search.
    let config = Config {
        max_steps: Some(10_000),
        reachability_bound: false,
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(matches!(outcome, Outcome::BudgetExhausted(Budget::Steps)));
    assert!(
        stats.resolution_steps <= 10_001 + 64,
        "{}",
        stats.resolution_steps
    );
}

#[test]
fn time_budget_stops_an_exponential_search() {
    // 39 flat steps: far beyond what iterative deepening alone can finish.
    let d = long_flat_chain();
    let config = Config {
        timeout: Some(Duration::from_millis(30)),
        reachability_bound: false,
        ..Config::default()
    };
    let (outcome, _) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(
        matches!(outcome, Outcome::BudgetExhausted(Budget::Time)),
        "{}",
        outcome.status()
    );
}

#[test]
fn depth_cap_is_reported() {
    let d = long_flat_chain();
    let config = Config {
        max_depth: 5,
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(matches!(outcome, Outcome::BudgetExhausted(Budget::Depth)));
    assert_eq!(stats.deepening_rounds, 6);
}

#[test]
fn the_reachability_bound_makes_the_long_chain_a_short_search() {
    let d = long_flat_chain();
    let config = Config {
        max_steps: Some(10_000),
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    let Outcome::Found(plan) = outcome else {
        panic!("{}", outcome.status())
    };
    assert_eq!(plan.primitives().len(), 39);
    assert_eq!(stats.final_bound, 39);
    // Every round below 39 is cut at the goal: its fluent is 39 rounds from the start.
    assert_eq!(stats.abduced_events, 39, "{stats:?}");
}
