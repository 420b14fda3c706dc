//! Property tests on random small graphs: a plan is found exactly when the goal is
//! reachable within the depth cap, and every plan found replays valid.

use aec_planner::{Budget, Config, Outcome, Planner};
use ec_logic::domain_file::{DomainFile, load_str};
use ec_logic::narrative::replay;
use proptest::prelude::*;
use std::collections::VecDeque;
use std::path::Path;

/// A random directed graph on `n` nodes.
fn graph() -> impl Strategy<Value = (usize, Vec<(usize, usize)>, usize)> {
    (2usize..=7).prop_flat_map(|n| {
        (
            Just(n),
            proptest::collection::vec((0..n, 0..n), 0..=2 * n),
            0..n,
        )
    })
}

fn distance(n: usize, edges: &[(usize, usize)], from: usize, to: usize) -> Option<usize> {
    let mut dist = vec![None; n];
    dist[from] = Some(0);
    let mut queue = VecDeque::from([from]);
    while let Some(a) = queue.pop_front() {
        for &(x, y) in edges {
            if x == a && dist[y].is_none() {
                dist[y] = Some(dist[a].unwrap() + 1);
                queue.push_back(y);
            }
        }
    }
    dist[to]
}

fn domain(edges: &[(usize, usize)], goal: usize, compound: bool) -> DomainFile {
    let facts: Vec<String> = edges
        .iter()
        .map(|(a, b)| format!("\"Next(v{a}, v{b})\""))
        .collect();
    let (decl, rules) = if compound {
        (
            r#""GoTo(node)""#,
            r#""Initiates(GoTo(Y), At(Y), T)",
        "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
        "Happens(GoTo(Y), T1, T4) <- HoldsAt(At(X), T1), Next(X, Z), Happens(Go(X, Z), T2), T1 < T2, T2 < T3, Happens(GoTo(Y), T3, T4)","#,
        )
    } else {
        ("", "")
    };
    let text = format!(
        r#"(
    fluents: ["At(node)"],
    primitives: ["Go(from, to)"],
    compounds: [{decl}],
    statics: ["Next(from, to)"],
    axioms: [
        "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
        "Terminates(Go(X, Y), At(X), T)",
        {rules}
    ],
    facts: [{}],
    initially: ["At(v0)"],
    goal: ["At(v{goal})"],
)"#,
        facts.join(", ")
    );
    load_str(&text, Path::new("random.ron"), "random").unwrap()
}

const CAP: usize = 4;

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn flat_plan_found_iff_reachable_within_cap((n, edges, goal) in graph()) {
        let d = domain(&edges, goal, false);
        let config = Config { max_depth: CAP, max_steps: Some(5_000_000), ..Config::default() };
        let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
        // Every threat is found and ordered away during the search: no complete candidate
        // fails the replay (a missed threat would show here first).
        prop_assert_eq!(stats.validation_failures, 0);
        let dist = distance(n, &edges, 0, goal);
        match (&outcome, dist) {
            (Outcome::Found(p), Some(k)) if k <= CAP => {
                // Iterative deepening finds a shortest plan.
                prop_assert_eq!(p.primitives().len(), k);
                prop_assert!(replay(&d.theory, &d.problem.initially, &p.primitives(), &d.problem.goal).is_ok());
            }
            (Outcome::Found(p), _) => prop_assert!(false, "plan {:?} but distance {:?}", p.primitives(), dist),
            (Outcome::BudgetExhausted(Budget::Depth) | Outcome::NoPlan, Some(k)) => prop_assert!(k > CAP, "distance {} but {}", k, outcome.status()),
            (Outcome::BudgetExhausted(Budget::Depth) | Outcome::NoPlan, None) => {}
            (other, _) => prop_assert!(false, "unexpected {}", other.status()),
        }
    }

    #[test]
    fn compound_plan_found_iff_reachable((n, edges, goal) in graph()) {
        let d = domain(&edges, goal, true);
        let config = Config { max_depth: 2, max_steps: Some(5_000_000), ..Config::default() };
        let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
        prop_assert_eq!(stats.validation_failures, 0);
        let dist = distance(n, &edges, 0, goal);
        match (&outcome, dist) {
            (Outcome::Found(p), Some(_)) => {
                // The decomposition walks a simple path (the loop check forbids revisits),
                // not necessarily a shortest one.
                prop_assert!(p.primitives().len() < n);
                prop_assert!(replay(&d.theory, &d.problem.initially, &p.primitives(), &d.problem.goal).is_ok());
            }
            (Outcome::Found(p), None) => prop_assert!(false, "plan {:?} for an unreachable goal", p.primitives()),
            (other, Some(k)) => prop_assert!(false, "reachable at distance {} but {}", k, other.status()),
            (_, None) => {}
        }
    }
}
