//! Property tests on random small graphs: a plan is found exactly when the goal is
//! reachable within the depth cap, and every plan found replays valid.

use aec_planner::{Budget, Config, Outcome, Planner};
use ec_logic::Term;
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

/// A random building of rooms, some of whose passages need a key: `Pass(X, Y)` with the
/// key in hand (written with positive conditions only), or, `gated`, `Go(X, Y)` once the
/// passage is no longer `Shut` (a negated condition, and a door opened by its key).
fn keys_domain(
    edges: &[(usize, usize)],
    doors: &[bool],
    keys: &[usize],
    goal: usize,
    want_key: bool,
    gated: bool,
) -> DomainFile {
    let mut facts = Vec::new();
    let mut initially = vec!["\"At(v0)\"".to_string()];
    for (i, &(a, b)) in edges.iter().enumerate() {
        let key = i % keys.len();
        if doors[i % doors.len()] {
            facts.push(format!("\"Door(v{a}, v{b}, k{key})\""));
            if gated {
                facts.push(format!("\"Next(v{a}, v{b})\""));
                initially.push(format!("\"Shut(v{a}, v{b})\""));
            }
        } else {
            facts.push(format!("\"Next(v{a}, v{b})\""));
        }
    }
    for (k, &at) in keys.iter().enumerate() {
        facts.push(format!("\"KeyAt(k{k}, v{at})\""));
    }
    let axioms = if gated {
        r#""Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y), not HoldsAt(Shut(X, Y), T)",
        "Terminates(Go(X, Y), At(X), T)",
        "Initiates(Open(X, Y), Opened(X, Y), T) <- HoldsAt(At(X), T), Door(X, Y, K), HoldsAt(Has(K), T)",
        "Terminates(Open(X, Y), Shut(X, Y), T)","#
    } else {
        r#""Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
        "Terminates(Go(X, Y), At(X), T)",
        "Initiates(Pass(X, Y), At(Y), T) <- HoldsAt(At(X), T), Door(X, Y, K), HoldsAt(Has(K), T)",
        "Terminates(Pass(X, Y), At(X), T)",
        "Initiates(Open(X, Y), Opened(X, Y), T) <- HoldsAt(At(X), T), Door(X, Y, K)","#
    };
    let goal = if want_key {
        format!("\"At(v{goal})\", \"Has(k0)\"")
    } else {
        format!("\"At(v{goal})\"")
    };
    let text = format!(
        r#"(
    fluents: ["At(node)", "Has(key)", "Shut(from, to)", "Opened(from, to)"],
    primitives: ["Go(from, to)", "Pass(from, to)", "Open(from, to)", "Take(key)"],
    statics: ["Next(from, to)", "Door(from, to, key)", "KeyAt(key, node)"],
    axioms: [
        {axioms}
        "Initiates(Take(K), Has(K), T) <- HoldsAt(At(X), T), KeyAt(K, X)",
    ],
    facts: [{}],
    initially: [{}],
    goal: [{goal}],
)"#,
        facts.join(", "),
        initially.join(", ")
    );
    load_str(&text, Path::new("keys.ron"), "keys").unwrap()
}

/// The fewest primitives that reach `d`'s goal, by breadth-first search over states, up
/// to `limit` of them (`usize::MAX`: every reachable state).
fn shortest(d: &DomainFile, nodes: usize, keys: usize, limit: usize) -> Option<usize> {
    use ec_logic::narrative::{State, effects};
    let t = |s: &str| d.theory.parse_ground_term(s).unwrap();
    let mut actions: Vec<Term> = (0..keys).map(|k| t(&format!("Take(k{k})"))).collect();
    for a in 0..nodes {
        for b in 0..nodes {
            for name in ["Go", "Pass", "Open"] {
                actions.push(t(&format!("{name}(v{a}, v{b})")));
            }
        }
    }
    // `Opened` is no condition of anything: leaving it out keeps the states few.
    let key = |s: &State| -> Vec<String> {
        let mut v: Vec<String> = s
            .iter()
            .map(|f| f.to_string())
            .filter(|f| !f.starts_with("Opened"))
            .collect();
        v.sort();
        v
    };
    let start = State::new(
        d.theory
            .initially
            .iter()
            .chain(&d.problem.initially)
            .cloned(),
    );
    let mut seen = std::collections::HashSet::from([key(&start)]);
    let mut layer = vec![start];
    for depth in 0.. {
        if layer
            .iter()
            .any(|s| s.unsatisfied(&d.problem.goal).is_none())
        {
            return Some(depth);
        }
        if depth == limit || layer.is_empty() {
            return None;
        }
        let mut next = Vec::new();
        for s in &layer {
            for a in &actions {
                if let Some(fx) = effects(&d.theory, s, a).unwrap() {
                    let mut s2 = s.clone();
                    s2.apply(fx);
                    if seen.insert(key(&s2)) {
                        next.push(s2);
                    }
                }
            }
        }
        layer = next;
    }
    unreachable!()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// The reachability bound only cuts branches that cannot succeed within the depth
    /// bound: with it and without it the search ends the same way, with plans equally
    /// short, each valid.
    #[test]
    fn the_reachability_bound_loses_no_plan(
        (n, edges, goal) in graph(),
        doors in proptest::collection::vec(any::<bool>(), 1..4),
        keys in proptest::collection::vec(0usize..7, 1..3),
        want_key in any::<bool>(),
        gated in any::<bool>(),
    ) {
        let keys: Vec<usize> = keys.into_iter().map(|k| k % n).collect();
        let d = keys_domain(&edges, &doors, &keys, goal, want_key, gated);
        let run = |bound: bool| {
            let config = Config {
                max_depth: 5,
                max_steps: Some(2_000_000),
                reachability_bound: bound,
                ..Config::default()
            };
            Planner::new(&d.theory, config).plan(&d.problem)
        };
        let (with, with_stats) = run(true);
        // The fewest primitives of any plan, by breadth-first search of the states.
        let fewest = shortest(&d, n, keys.len(), 5);
        match &with {
            Outcome::Found(p) => prop_assert_eq!(Some(p.primitives().len()), fewest),
            _ => prop_assert_eq!(fewest, None),
        }
        let (without, _) = run(false);
        prop_assume!(!matches!(without, Outcome::BudgetExhausted(Budget::Steps)));
        prop_assert_eq!(with_stats.validation_failures, 0);
        match (&with, &without) {
            (Outcome::Found(a), Outcome::Found(b)) => {
                prop_assert_eq!(a.primitives().len(), b.primitives().len());
                prop_assert!(replay(&d.theory, &d.problem.initially, &a.primitives(), &d.problem.goal).is_ok());
            }
            // Where the search without the bound runs out of depth, the bound (whose body
            // order binds static conditions first) may end the search: there is then no
            // plan at all.
            (Outcome::NoPlan, Outcome::BudgetExhausted(Budget::Depth)) => {
                prop_assert_eq!(shortest(&d, n, keys.len(), usize::MAX), None);
            }
            (a, b) => prop_assert_eq!(a.status(), b.status()),
        }
    }
}
