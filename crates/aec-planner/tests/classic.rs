//! Textbook event-calculus planning problems, solved and validated.

use aec_planner::{Config, Outcome, Plan, Planner, Stats};
use ec_logic::domain_file::{DomainFile, load_file, load_str};
use ec_logic::narrative::replay;
use std::path::{Path, PathBuf};

fn domain(name: &str) -> DomainFile {
    let path: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "..",
        "..",
        "domains",
        "aec",
        name,
    ]
    .iter()
    .collect();
    load_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn solve(d: &DomainFile) -> (Plan, Stats) {
    solve_with(d, Config::default())
}

fn solve_with(d: &DomainFile, config: Config) -> (Plan, Stats) {
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    match outcome {
        Outcome::Found(p) => {
            replay(
                &d.theory,
                &d.problem.initially,
                &p.primitives(),
                &d.problem.goal,
            )
            .expect("a plan found must replay valid");
            assert_eq!(
                stats.validation_failures, 0,
                "every complete candidate should already be valid"
            );
            (p, stats)
        }
        other => panic!("expected a plan, got {}", other.status()),
    }
}

fn texts(p: &Plan) -> Vec<String> {
    p.primitives().iter().map(|a| a.to_string()).collect()
}

#[test]
fn chain_of_rooms_flat() {
    let d = domain("rooms-chain.ron");
    let (p, stats) = solve(&d);
    let expected: Vec<String> = (1..10).map(|i| format!("Go(n{i}, n{})", i + 1)).collect();
    assert_eq!(texts(&p), expected);
    // Iterative deepening: the bound rises from 0 to the plan length.
    assert_eq!(stats.final_bound, 9);
    assert_eq!(stats.deepening_rounds, 10);
}

#[test]
fn chain_of_rooms_compound() {
    let d = domain("rooms-chain-compound.ron");
    let (p, stats) = solve(&d);
    let expected: Vec<String> = (1..10).map(|i| format!("Go(n{i}, n{})", i + 1)).collect();
    assert_eq!(texts(&p), expected);
    // One abduced GoTo(n10), decomposed recursively: the bound stays at 1.
    assert_eq!(stats.final_bound, 1);
    assert!(
        stats.loop_cuts > 0,
        "stepping back towards n1 is refused by the loop check"
    );
    // The tree: GoTo(n10) holds Go(n1, n2) and GoTo(n10) again, nine levels deep.
    let tree = p.tree_text();
    assert!(
        tree.starts_with("GoTo(n10)\n  Go(n1, n2)\n  GoTo(n10)\n    Go(n2, n3)\n"),
        "{tree}"
    );
    // The compound action guides the search: at ten rooms it already takes over three
    // times fewer steps than the flat planner searching as the paper's does, without
    // the reachability bound (the gap grows with the chain, see docs/performance.md).
    let (_, flat) = solve_with(&domain("rooms-chain.ron"), unbounded());
    assert!(
        stats.resolution_steps * 3 < flat.resolution_steps,
        "{} vs {}",
        stats.resolution_steps,
        flat.resolution_steps
    );
}

#[test]
fn step_counts_of_the_ten_room_chains() {
    // The counts docs/performance.md gives: a change to the search shows here.
    // Alternatives that could only fail at once are not listed, so not counted.
    let steps = |name: &str| solve(&domain(name)).1.resolution_steps;
    assert_eq!(steps("rooms-chain.ron"), STEPS_FLAT);
    assert_eq!(steps("rooms-chain-compound.ron"), 479);
    let unbounded = solve_with(&domain("rooms-chain.ron"), unbounded()).1;
    assert_eq!(unbounded.resolution_steps, 3_400);
}

/// The flat ten-room chain's resolution steps with the reachability bound: every round
/// below nine is cut at the goal, and the ninth regresses through ground fluents only.
const STEPS_FLAT: u64 = 65;

/// The default configuration without the reachability bound.
fn unbounded() -> Config {
    Config {
        reachability_bound: false,
        ..Config::default()
    }
}

/// A 3 × 3 grid of rooms r<row><col>, doors between 4-neighbours.
fn grid(goal: &str) -> DomainFile {
    let mut facts = Vec::new();
    for r in 0..3 {
        for c in 0..3 {
            for (dr, dc) in [(0, 1), (1, 0), (0, -1), (-1, 0)] {
                let (r2, c2) = (r + dr, c + dc);
                if (0..3).contains(&r2) && (0..3).contains(&c2) {
                    facts.push(format!("\"Door(r{r}{c}, r{r2}{c2})\""));
                }
            }
        }
    }
    let text = format!(
        r#"(
    fluents: ["In(room)"],
    primitives: ["Pass(from, to)"],
    statics: ["Door(from, to)"],
    axioms: [
        "Initiates(Pass(X, Y), In(Y), T) <- HoldsAt(In(X), T), Door(X, Y)",
        "Terminates(Pass(X, Y), In(X), T)",
    ],
    facts: [{}],
    initially: ["In(r00)"],
    goal: ["{goal}"],
)"#,
        facts.join(", ")
    );
    load_str(&text, Path::new("grid.ron"), "grid").unwrap()
}

#[test]
fn grid_of_rooms() {
    let d = grid("In(r22)");
    let (p, stats) = solve(&d);
    // Four passes is the Manhattan distance; iterative deepening finds a shortest plan.
    assert_eq!(p.primitives().len(), 4);
    assert_eq!(stats.final_bound, 4);
    let d = grid("In(r11)");
    let (p, _) = solve(&d);
    assert_eq!(p.primitives().len(), 2);
}

#[test]
fn shopping_with_independent_goals() {
    let d = domain("shopping.ron");
    let (p, _) = solve(&d);
    let plan = texts(&p);
    // Go to the supermarket once for both milk and bread, then the hardware shop.
    assert_eq!(plan.len(), 5, "{plan:?}");
    for a in [
        "Buy(milk, supermarket)",
        "Buy(bread, supermarket)",
        "Buy(drill, hardware)",
    ] {
        assert!(plan.contains(&a.to_string()), "{plan:?} lacks {a}");
    }
}

#[test]
fn ladder_fluent_must_not_be_clipped() {
    let d = domain("ladder.ron");
    let (p, _) = solve(&d);
    assert_eq!(
        texts(&p),
        ["Climb()", "PaintCeiling()", "Descend()", "PaintLadder()"]
    );
    // Painting the ladder first would clip Dry(ladder) before the climb: not executable.
    let bad: Vec<_> = ["PaintLadder()", "Climb()", "PaintCeiling()"]
        .iter()
        .map(|a| d.theory.parse_ground_term(a).unwrap())
        .collect();
    assert!(replay(&d.theory, &d.problem.initially, &bad, &d.problem.goal).is_err());
}

#[test]
fn goal_already_true_needs_no_action() {
    let mut d = domain("rooms-chain.ron");
    d.problem.goal = vec![d.theory.parse_goal("At(n1)").unwrap().0];
    let (p, stats) = solve(&d);
    assert!(p.primitives().is_empty());
    assert_eq!(stats.deepening_rounds, 1);
}

#[test]
fn unreachable_goal_is_no_plan_or_depth_budget() {
    let mut d = domain("rooms-chain.ron");
    d.problem.goal = vec![d.theory.parse_goal("At(nowhere)").unwrap().0];
    let config = Config {
        max_depth: 6,
        ..unbounded()
    };
    let (outcome, _) = Planner::new(&d.theory, config.clone()).plan(&d.problem);
    // Go(X, nowhere) is abducible but its precondition Next(X, nowhere) never holds;
    // regression through At(X) only ends at the depth cap.
    assert!(matches!(
        outcome,
        Outcome::BudgetExhausted(aec_planner::Budget::Depth)
    ));
    // The reachability bound knows At(nowhere) is never reached: no plan, proved.
    let config = Config {
        reachability_bound: true,
        ..config
    };
    let (outcome, _) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(matches!(outcome, Outcome::NoPlan), "{}", outcome.status());
    // With no action that can initiate the fluent at all, the search proves there is none.
    let mut d = domain("ladder.ron");
    d.problem.goal = vec![d.theory.parse_goal("Dry(ceiling)").unwrap().0];
    let (outcome, _) = Planner::new(&d.theory, Config::default()).plan(&d.problem);
    assert!(matches!(outcome, Outcome::NoPlan), "{}", outcome.status());
}

#[test]
fn expansions_are_deterministic() {
    let d = domain("shopping.ron");
    let (a, sa) = solve(&d);
    let (b, sb) = solve(&d);
    assert_eq!(texts(&a), texts(&b));
    assert_eq!(sa.resolution_steps, sb.resolution_steps);
    assert_eq!(sa.backtracks, sb.backtracks);
}

#[test]
fn paper_compound_actions_four_to_six() {
    let d = domain("paper-navigation.ron");
    let (p, stats) = solve(&d);
    assert_eq!(
        texts(&p),
        [
            "Turn(n2, left, 0)",
            "Goto(n2, 100)",
            "Turn(n3, left, 90)",
            "Goto(n3, 100)",
            "Turn(n4, right, 90)",
            "Goto(n4, 100)",
        ]
    );
    // One abduced abstract action; everything else comes from decomposition.
    assert_eq!(stats.final_bound, 1);
    let expected = "\
GotoSpace(s1, s2)
  GoNearestNode(n1)
  GotoEntryNode(s1, n4, s2)
    GoToNode(n1, n2)
      Turn(n2, left, 0)
      Goto(n2, 100)
    GotoEntryNode(s1, n4, s2)
      GoToNode(n2, n3)
        Turn(n3, left, 90)
        Goto(n3, 100)
      GotoEntryNode(s1, n4, s2)
        GoToNode(n3, n4)
          Turn(n4, right, 90)
          Goto(n4, 100)
        GotoEntryNode(s1, n4, s2)
";
    assert_eq!(p.tree_text(), expected);
}

#[test]
fn a_task_is_decomposed_without_a_goal() {
    // Refinement in HiPAWO: the problem is an action to perform, not a fluent to reach.
    let mut d = domain("paper-navigation.ron");
    d.problem.goal.clear();
    d.problem.tasks = vec![d.theory.parse_ground_term("GotoSpace(s1, s2)").unwrap()];
    let (outcome, stats) = Planner::new(&d.theory, Config::default()).plan(&d.problem);
    let plan = outcome.plan().expect("a plan");
    assert_eq!(
        texts(plan),
        [
            "Turn(n2, left, 0)",
            "Goto(n2, 100)",
            "Turn(n3, left, 90)",
            "Goto(n3, 100)",
            "Turn(n4, right, 90)",
            "Goto(n4, 100)"
        ]
    );
    // The task is the plan's one root; nothing was abduced to establish a fluent.
    assert_eq!(plan.roots().len(), 1);
    assert_eq!(stats.abduced_events, 0);
    // An impossible task: there is no space s3 to go to, so no decomposition applies.
    // Abducing compound actions only (as HiPAWO does), the search is finite and proves
    // it; abducing primitives too, it would deepen until its budget.
    d.problem.tasks = vec![d.theory.parse_ground_term("GotoSpace(s1, s3)").unwrap()];
    let config = Config {
        abduce: aec_planner::Abduce::Compounds,
        ..Config::default()
    };
    let (outcome, _) = Planner::new(&d.theory, config).plan(&d.problem);
    assert_eq!(outcome.status(), "no_plan");
}

#[test]
fn abduction_restricted_to_compounds_or_primitives() {
    use aec_planner::Abduce;
    let d = domain("paper-navigation.ron");
    // Compounds only: GotoSpace is abduced by its abstract effect and decomposed.
    let config = Config {
        abduce: Abduce::Compounds,
        ..Config::default()
    };
    let (outcome, _) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(texts(outcome.plan().expect("a plan")).len() == 6);
    // Primitives only: the same goal by regression over Turn and Goto.
    let config = Config {
        abduce: Abduce::Primitives,
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    let plan = outcome.plan().expect("a plan");
    assert!(
        plan.events
            .iter()
            .all(|e| e.kind == ec_logic::ActionKind::Primitive)
    );
    assert!(stats.abduced_events > 0);
}

#[test]
fn a_goal_with_a_variable_is_any_instance() {
    // Found by fuzzing: a goal's variables were used as run-time variables without being
    // allocated (an index out of bounds). `At(X)` holds initially, for X = n1.
    let mut d = domain("rooms-chain.ron");
    d.problem.goal = vec![d.theory.parse_goal("At(X)").unwrap().0];
    let (plan, _) = solve(&d);
    assert!(plan.primitives().is_empty());
    assert_eq!(plan.goal[0].fluent.to_string(), "At(n1)");
    // `not At(X)` means, by negation as failure, that the robot is nowhere at the end:
    // no plan does that (every Go puts it somewhere), and none is returned.
    d.problem.goal = vec![d.theory.parse_goal("not At(X)").unwrap().0];
    let config = Config {
        max_depth: 3,
        ..Config::default()
    };
    let (outcome, _) = Planner::new(&d.theory, config).plan(&d.problem);
    assert!(outcome.plan().is_none(), "{}", outcome.status());
}

/// `Use(X)` spends `P(X)`; the goal wants `P(a)` kept, something used, and the used
/// thing `Ok`. When `Use(X)` is abduced its argument is still open, so its threat to the
/// protected `P(a)` is only possible (it is one if X = a); `Ok(X)` then binds X = a first
/// (the initial state's order), which makes it a real threat that no ordering can resolve.
const SPEND: &str = r#"(
    fluents: ["P(thing)", "Used(thing)", "Ok(thing)"],
    primitives: ["Use(thing)"],
    axioms: [
        "Initiates(Use(X), Used(X), T)",
        "Terminates(Use(X), P(X), T)",
    ],
    initially: ["P(a)", "Ok(a)", "Ok(b)"],
    goal: ["P(a)", "Used(X)", "Ok(X)"],
)"#;

#[test]
fn a_threat_undecided_when_found_is_resolved_before_the_plan_is_accepted() {
    let d = load_str(SPEND, Path::new("spend.ron"), "spend").unwrap();
    // `solve` replays the plan and asserts that no complete candidate failed its replay:
    // the threat of Use(a) to P(a), possible when Use was abduced and real once Ok(X)
    // chose X = a, is found by the search itself, which then tries X = b.
    let (plan, _) = solve(&d);
    assert_eq!(texts(&plan), ["Use(b)"]);
}

/// As [`SPEND`], but whether `Use(X)` spends `P(a)` is a static condition, `X != b`: it
/// fails while X is open (an open X equals b), so the threat check first answers no —
/// an answer that is not final, because the condition holds once X = a.
const SPEND_UNLESS_B: &str = r#"(
    fluents: ["P(thing)", "Used(thing)", "Ok(thing)"],
    primitives: ["Use(thing)"],
    axioms: [
        "Initiates(Use(X), Used(X), T)",
        "Terminates(Use(X), P(a), T) <- X != b",
    ],
    initially: ["P(a)", "Ok(a)", "Ok(b)"],
    goal: ["P(a)", "Used(X)", "Ok(X)"],
)"#;

#[test]
fn a_no_threat_answer_under_open_variables_is_checked_again() {
    let d = load_str(SPEND_UNLESS_B, Path::new("spend.ron"), "spend").unwrap();
    let (plan, _) = solve(&d);
    assert_eq!(texts(&plan), ["Use(b)"]);
}

/// Two ways round a square of rooms, r1 to r4 through r2 or r3 (the compound `GoTo` with
/// its loop check; compounds only, so the search space is finite).
const SQUARE: &str = r#"(
    fluents: ["At(room)"],
    primitives: ["Go(from, to)"],
    compounds: ["GoTo(room)"],
    statics: ["Next(from, to)"],
    axioms: [
        "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
        "Terminates(Go(X, Y), At(X), T)",
        "Initiates(GoTo(Y), At(Y), T)",
        "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
        "Happens(GoTo(Y), T1, T3) <- HoldsAt(At(X), T1), Next(X, Z), Happens(Go(X, Z), T1), T1 < T2, Happens(GoTo(Y), T2, T3)",
    ],
    facts: ["Next(r1, r2)", "Next(r1, r3)", "Next(r2, r4)", "Next(r3, r4)", "Next(r2, r1)", "Next(r3, r1)"],
    initially: ["At(r1)"],
    goal: ["At(r4)"],
)"#;

/// Every plan `planner` gives for `problem`, each asked for by refusing those before it,
/// until the search says there is none (or `most` are found).
fn every_plan(
    planner: &Planner,
    problem: &ec_logic::Problem,
    most: usize,
) -> (Vec<Vec<String>>, Outcome) {
    let mut seen: Vec<Vec<String>> = Vec::new();
    loop {
        let (outcome, stats) = planner.plan_with(problem, &mut |p| !seen.contains(&texts(p)));
        match outcome {
            Outcome::Found(p) if seen.len() < most => {
                assert!(stats.refused_plans as usize >= seen.len());
                seen.push(texts(&p));
            }
            other => return (seen, other),
        }
    }
}

#[test]
fn refused_plans_give_the_next_ones_until_none_is_left() {
    let d = load_str(SQUARE, Path::new("square.ron"), "square").unwrap();
    let config = Config {
        abduce: aec_planner::Abduce::Compounds,
        ..Config::default()
    };
    let planner = Planner::new(&d.theory, config.clone());
    // The task GoTo(r4), decomposed, in a theory where no compound action can be abduced
    // for a guard (GoTo has no effect axiom of its own): both ways round, the first the
    // facts' order tries first; no route repeats a room from the same state (the loop
    // check), so there are no more, and the search says so.
    let blind = load_str(
        &SQUARE.replace("\"Initiates(GoTo(Y), At(Y), T)\",", ""),
        Path::new("square.ron"),
        "square",
    )
    .unwrap();
    let task = ec_logic::Problem {
        initially: d.problem.initially.clone(),
        goal: Vec::new(),
        tasks: vec![ec_logic::Term::app("GoTo", [ec_logic::Term::sym("r4")])],
    };
    let (plans, end) = every_plan(&Planner::new(&blind.theory, config), &task, 10);
    assert_eq!(
        plans,
        [
            vec!["Go(r1, r2)", "Go(r2, r4)"],
            vec!["Go(r1, r3)", "Go(r3, r4)"],
        ]
    );
    assert!(matches!(end, Outcome::NoPlan));
    // The goal At(r4) instead: GoTo may also be abduced to establish a guard, so there
    // are plans of every length, found shortest first, each valid and none twice.
    let (plans, _) = every_plan(&planner, &d.problem, 6);
    assert_eq!(plans.len(), 6);
    assert_eq!(
        &plans[..2],
        &[
            vec!["Go(r1, r2)", "Go(r2, r4)"],
            vec!["Go(r1, r3)", "Go(r3, r4)"]
        ]
    );
    for (i, p) in plans.iter().enumerate() {
        assert!(!plans[..i].contains(p), "{p:?} twice");
        assert!(i < 2 || p.len() > 2, "{p:?}");
        let actions: Vec<ec_logic::Term> = p
            .iter()
            .map(|a| d.theory.parse_ground_term(a).unwrap())
            .collect();
        replay(&d.theory, &d.problem.initially, &actions, &d.problem.goal).expect("valid");
    }
}

#[test]
fn names_of_no_arguments_are_one_term_however_written() {
    // `lit` and `lit()`, `powered` and `powered()`: each one fluent, one fact; a bare
    // static fact of no arguments heads its own clause.
    let d = load_str(
        r#"(
    fluents: ["lit", "Warm()"],
    primitives: ["flip", "Heat()"],
    statics: ["powered"],
    axioms: [
        "powered",
        "Initiates(flip(), lit, T) <- powered()",
        "Initiates(Heat(), Warm(), T) <- HoldsAt(lit(), T), powered",
    ],
    goal: ["Warm()", "lit"],
)"#,
        Path::new("zero.ron"),
        "zero",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let (plan, _) = solve(&d);
    let names: Vec<String> = plan.primitives().iter().map(|a| a.to_string()).collect();
    assert_eq!(names, ["flip()", "Heat()"]);
}

#[test]
fn an_effect_on_fluents_the_action_does_not_name_is_a_threat_to_each_of_them() {
    // `Throw(B)` puts out every lamp wired to B: fluents the action does not name, given
    // by a static relation, so that each link is checked against the relation. Throwing
    // b1 must come before lighting l1; b2's lamps are not in the goal.
    for lamps in [2, 80] {
        let wired: Vec<String> = (1..=lamps)
            .map(|i| format!("\"Wired(b1, l{i})\", \"Wired(b2, m{i})\""))
            .collect();
        let text = format!(
            r#"(
            fluents: ["Lit(lamp)", "Done(board)"],
            primitives: ["Light(lamp)", "Throw(board)"],
            statics: ["Wired(board, lamp)"],
            axioms: [
                "Initiates(Light(L), Lit(L), T)",
                "Initiates(Throw(B), Done(B), T)",
                "Terminates(Throw(B), Lit(L), T) <- Wired(B, L)",
            ],
            facts: [{}],
            initially: [],
            goal: ["Lit(l1)", "Lit(m1)", "Done(b1)"],
        )"#,
            wired.join(", ")
        );
        let d = load_str(&text, Path::new("lamps.ron"), "lamps").unwrap();
        let (plan, _) = solve(&d);
        let steps = texts(&plan);
        let at = |s: &str| steps.iter().position(|a| a == s).unwrap();
        assert!(
            at("Throw(b1)") < at("Light(l1)"),
            "{lamps} lamps: {steps:?}"
        );
        assert_eq!(steps.len(), 3, "{steps:?}");
    }
}
