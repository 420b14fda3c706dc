//! The facts produced on demand against those stored up front, and both against the
//! first version's, which stored them all.

use super::*;
use crate::FactOrder;
use world_model::synthetic::{BuildingParams, building};
use world_model::world::check_world;

/// Every solution of `name(first, X, …)` (or with the first argument open), as text.
fn answers(theory: &Theory, name: &str, arity: usize, first: Option<Term>) -> Vec<String> {
    answers_at(theory, name, arity, first.map(|f| (0, f)).as_slice())
}

/// The answers to `name(X1, …)` with the arguments `at` gives (`(i, value)`).
fn answers_at(theory: &Theory, name: &str, arity: usize, at: &[(usize, Term)]) -> Vec<String> {
    use ec_logic::statics::{Flow, StaticGoal, StaticLimits};
    let mut b = ec_logic::Bindings::new();
    let mut args: Vec<Term> = (0..arity).map(|_| b.fresh()).collect();
    for (i, v) in at {
        args[*i] = v.clone();
    }
    let atom = Term::app(name, args);
    let mut out = Vec::new();
    let goal = [StaticGoal::Atom(atom.clone(), true)];
    let limits = StaticLimits::default();
    theory
        .statics
        .solve(&goal, &mut b, limits, &mut 0, &mut |b| {
            out.push(b.resolve(&atom).to_string());
            Flow::Continue
        })
        .unwrap();
    out
}

/// A building of 2 × 2 rooms of 4 × 3 nodes, 2 spaces each (`diagonals` the share of
/// the rooms' diagonal edges kept), and the fetch-report domain.
fn small_building(diagonals: f64) -> (world_model::world::World, crate::Hierarchy) {
    let params = BuildingParams {
        rooms: (2, 2),
        room_nodes: (4, 3),
        spaces_per_room: 2,
        diagonals,
        ..BuildingParams::default()
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/fetch-report");
    (building(&params), crate::load_hierarchy(&dir).unwrap())
}

/// [`small_building`]'s world model, and the domain.
fn small_building_model(diagonals: f64) -> (WorldModel, crate::Hierarchy) {
    let (world, h) = small_building(diagonals);
    (WorldModel::new(check_world(world, "generated").unwrap()), h)
}

/// The nodes of two adjacent spaces of `model` (ascending), a node outside them, and an L0
/// scope over them: the robot at the first node facing 30°, two targets (one of them
/// outside: no facts for it), one with a source elsewhere.
fn two_spaces(model: &WorldModel) -> (Vec<u32>, u32, Scope) {
    let lv = &model.levels[1];
    let (s0, s1) = (0, lv.neighbours[0][0]);
    let mut elements: Vec<u32> = [s0, s1]
        .iter()
        .flat_map(|&s| lv.members[s as usize].to_vec())
        .collect();
    elements.sort_unstable();
    let outside = (0..model.node_count() as u32)
        .find(|n| !elements.contains(n))
        .unwrap();
    let scope = Scope {
        level: WorldLevel::Nodes,
        node: elements[0],
        heading: 30,
        leg: None,
        targets: vec![elements[elements.len() - 1], outside, elements[2]],
        goal_nodes: Vec::new(),
        goal_spaces: Vec::new(),
        sources: vec![(elements[2], elements[1])],
        task_nodes: Vec::new(),
        deadline: None,
        elements: elements.clone(),
        object: Sym::new("ObjectAt"),
        only: None,
    };
    (elements, outside, scope)
}

#[test]
fn node_facts_on_demand_answer_as_stored_ones() {
    // With diagonals: nodes of several degrees and headings.
    let (model, h) = small_building_model(0.5);
    let base = &h.levels[0].theory;
    let (elements, outside, scope) = two_spaces(&model);
    let (lazy, generated) = update_domain_theory(base, &model, &scope).unwrap();
    let mut eager = base.clone();
    let all = facts(base, &model, &scope).unwrap();
    assert!(all.len() > 3 * generated.facts, "most facts are on demand");
    for f in all {
        eager.statics.add_fact(f);
    }
    let mut asked = 0;
    for (name, arity) in [
        ("NextNode", 2),
        ("InSpace", 2),
        ("Dist", 3),
        ("Bearing", 3),
        ("Rotation", 5),
        ("NextNodeToward", 3),
    ] {
        for n in elements.iter().chain([&outside]) {
            let first = Some(model.levels[0].terms[*n as usize].clone());
            let want = answers(&eager, name, arity, first.clone());
            asked += want.len();
            assert_eq!(
                answers(&lazy, name, arity, first),
                want,
                "{name} at node {n}"
            );
        }
        assert_eq!(
            answers(&lazy, name, arity, None),
            answers(&eager, name, arity, None)
        );
    }
    // `NextNode(M, n)`, its first argument open: the facts by their second.
    let node = |n: u32| model.levels[0].terms[n as usize].clone();
    for &n in elements.iter().chain([&outside]) {
        let second = [(1, node(n))];
        let want = answers_at(&eager, "NextNode", 2, &second);
        asked += want.len();
        assert_eq!(
            answers_at(&lazy, "NextNode", 2, &second),
            want,
            "NextNode(_, {n})"
        );
    }
    // With the first two arguments given: a node and each node (NextNode, Dist,
    // Bearing), a node and each heading 0..360 (Rotation).
    let mut pairs = 0;
    for &a in elements.iter().take(6).chain([&outside]) {
        let seconds: [(&str, usize, Vec<Term>); 4] = [
            ("NextNode", 2, elements.iter().map(|&m| node(m)).collect()),
            ("Dist", 3, elements.iter().map(|&m| node(m)).collect()),
            ("Bearing", 3, elements.iter().map(|&m| node(m)).collect()),
            ("Rotation", 5, (0..360).map(Term::Int).collect()),
        ];
        for (name, arity, values) in seconds {
            for v in values {
                let at = [(0, node(a)), (1, v)];
                let want = answers_at(&eager, name, arity, &at);
                pairs += want.len();
                assert_eq!(answers_at(&lazy, name, arity, &at), want, "{name}{at:?}");
            }
        }
    }
    assert!(pairs > 50, "{pairs} answers with two arguments compared");
    // With the first and third given, toward a target of the task or any other node:
    // the moves the list by the first argument has toward it, in its order.
    let mut toward = 0;
    for &a in elements.iter().take(5) {
        for &t in &elements {
            let at = [(0, node(a)), (2, node(t))];
            let want = answers_at(&eager, "NextNodeToward", 3, &at);
            toward += want.len();
            assert_eq!(answers_at(&lazy, "NextNodeToward", 3, &at), want, "{at:?}");
        }
    }
    assert!(toward > 20, "{toward} moves toward a node compared");
    assert!(asked > 100, "{asked} answers compared");
    // And the facts are those of the first version, which stored them all (its code,
    // as the reference): per predicate, the same list in the same order.
    let all = facts(base, &model, &scope).unwrap();
    let of = |name: &str, list: &[Term]| -> Vec<String> {
        list.iter()
            .filter(|f| f.functor().is_some_and(|(s, _)| s.as_str() == name))
            .map(Term::to_string)
            .collect()
    };
    let want = reference_node_facts(&model, &scope);
    for name in [
        "NextNode",
        "InSpace",
        "Dist",
        "Bearing",
        "Rotation",
        "NextNodeToward",
    ] {
        assert!(!of(name, &want).is_empty(), "{name}");
        let (all, want) = (of(name, &all), of(name, &want));
        if name != "NextNodeToward" {
            assert_eq!(all, want, "{name}");
            continue;
        }
        // The task's targets first, as the first version had them; then toward every
        // other node of the region (any node can be travelled to).
        assert_eq!(all[..want.len()], want[..], "{name}");
        let targets_after: std::collections::BTreeSet<String> = all[want.len()..]
            .iter()
            .map(|f| {
                f.rsplit_once(", ")
                    .unwrap()
                    .1
                    .trim_end_matches(')')
                    .to_owned()
            })
            .collect();
        let known = scope.targets.iter().filter(|t| elements.contains(t));
        assert_eq!(
            targets_after.len(),
            elements.len() - known.count(),
            "{targets_after:?}"
        );
    }
}

#[test]
fn ground_node_facts_are_answered_as_the_stored_facts_say() {
    // `NextNode(a, b)`, `Dist(a, b, d)`, … asked ground (as executing an action asks
    // them): the source's direct answer against membership in the facts stored up front,
    // for every fact and for each with one argument changed.
    let (model, h) = small_building_model(0.5);
    let base = &h.levels[0].theory;
    let (elements, outside, scope) = two_spaces(&model);
    let (lazy, _) = update_domain_theory(base, &model, &scope).unwrap();
    let stored: FxHashSet<Term> = facts(base, &model, &scope)
        .unwrap()
        .into_iter()
        .filter(|f| {
            f.functor().is_some_and(|(s, _)| {
                ["NextNode", "InSpace", "Dist", "Bearing", "Rotation"].contains(&s.as_str())
            })
        })
        .collect();
    let node = |n: u32| model.levels[0].terms[n as usize].clone();
    let others = [
        node(elements[1]),
        node(outside),
        Term::sym("left"),
        Term::Int(7),
    ];
    let mut asked = vec![];
    for f in &stored {
        asked.push(f.clone());
        for (i, a) in f.args().iter().enumerate() {
            let mut variants: Vec<Term> = others.to_vec();
            match a {
                Term::Int(k) => variants.extend([Term::Int(k + 1), Term::Int(k - 1)]),
                _ => variants.push(Term::sym("right")),
            }
            for v in variants {
                let mut args = f.args().to_vec();
                args[i] = v;
                asked.push(Term::app(f.functor().unwrap().0.as_str(), args));
            }
        }
    }
    // Every heading at a few nodes, toward each neighbour, both ways of turning.
    for &a in elements.iter().take(4) {
        for &b in &model.levels[0].neighbours[a as usize] {
            for h in 0..360 {
                for lr in ["left", "right"] {
                    let (_, r) = crate::model::turn_between(h, model.heading_toward(a, b));
                    let args = [node(a), Term::Int(h), node(b), Term::sym(lr), Term::Int(r)];
                    asked.push(Term::app("Rotation", args));
                }
            }
        }
    }
    let b = ec_logic::Bindings::new();
    let env = ec_logic::Env::new(0);
    let mut held = 0;
    for atom in &asked {
        let answer = lazy.statics.ground_on_demand(atom, &env, &b);
        assert_eq!(answer, Some(stored.contains(atom)), "{atom}");
        held += usize::from(answer == Some(true));
    }
    assert!(
        held >= stored.len() && asked.len() > 5 * held,
        "{held} of {}",
        asked.len()
    );
}

/// The L0 facts as the first version generated them, up front (no leg, no late
/// check).
fn reference_node_facts(model: &WorldModel, scope: &Scope) -> Vec<Term> {
    use crate::model::turn_between;
    let lv = &model.levels[0];
    let term = |e: u32| lv.terms[e as usize].clone();
    let region = Region::new(model, 0, &scope.elements);
    let in_scope: FxHashSet<u32> = scope.elements.iter().copied().collect();
    let mut out = Vec::new();
    for &t in &scope.targets {
        if !in_scope.contains(&t) {
            continue;
        }
        let dt = region.dijkstra_seeded(&[(t, 0.0)]);
        let source = scope
            .sources
            .iter()
            .find(|s| s.0 == t)
            .map_or(scope.node, |s| s.1);
        let ds = region.dijkstra_seeded(&[(source, 0.0)]);
        for &a in &scope.elements {
            if a == t {
                continue;
            }
            let mut choices: Vec<(f64, u32)> = Vec::new();
            for &(b, w) in &model.edges[a as usize] {
                if in_scope.contains(&b) {
                    let best = region.get(&ds, a) + w + region.get(&dt, b);
                    if best.is_finite() {
                        choices.push((best, b));
                    }
                }
            }
            choices.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
            for (_, b) in choices {
                out.push(Term::app("NextNodeToward", [term(a), term(b), term(t)]));
            }
        }
    }
    for &a in &scope.elements {
        for &b in &lv.neighbours[a as usize] {
            if in_scope.contains(&b) {
                out.push(Term::app("NextNode", [term(a), term(b)]));
            }
        }
        let space = lv.parent[a as usize];
        out.push(Term::app(
            "InSpace",
            [term(a), model.levels[1].terms[space as usize].clone()],
        ));
        for &(b, w) in &model.edges[a as usize] {
            if in_scope.contains(&b) {
                let cm = (w * 100.0).round() as i64;
                out.push(Term::app("Dist", [term(a), term(b), Term::Int(cm)]));
                let h = model.heading_toward(a, b);
                out.push(Term::app("Bearing", [term(a), term(b), Term::Int(h)]));
            }
        }
        let mut headings: Vec<i64> = model.edges[a as usize]
            .iter()
            .map(|&(p, _)| model.heading_toward(p, a))
            .collect();
        if a == scope.node {
            headings.push(scope.heading);
        }
        headings.sort_unstable();
        headings.dedup();
        for h in headings {
            for &(b, _) in &model.edges[a as usize] {
                if in_scope.contains(&b) {
                    let (lr, r) = turn_between(h, model.heading_toward(a, b));
                    out.push(Term::app(
                        "Rotation",
                        [term(a), Term::Int(h), term(b), Term::sym(lr), Term::Int(r)],
                    ));
                }
            }
        }
    }
    out
}

#[test]
fn an_order_changes_the_order_of_the_choices_and_nothing_else() {
    let (world, h) = small_building(0.5);
    // The L0 theory (NextNodeToward, EntryNode) over every node, toward the last node.
    let choices = |order: FactOrder| {
        let model =
            WorldModel::new(check_world(world.clone(), "generated").unwrap()).with_order(order);
        let mut scope = Scope::whole_level(&model, WorldLevel::Nodes);
        let last = model.node_count() as u32 - 1;
        scope.targets = vec![last];
        let (theory, _) = update_domain_theory(&h.levels[0].theory, &model, &scope).unwrap();
        let toward: Vec<Vec<String>> = (0..model.node_count())
            .map(|a| {
                answers_at(
                    &theory,
                    "NextNodeToward",
                    3,
                    &[
                        (0, model.levels[0].terms[a].clone()),
                        (2, model.levels[0].terms[last as usize].clone()),
                    ],
                )
            })
            .collect();
        (toward, answers(&theory, "EntryNode", 3, None), model)
    };
    let (route, route_entries, _) = choices(FactOrder::Route);
    let (listed, listed_entries, model) = choices(FactOrder::World);
    let (one, one_entries, _) = choices(FactOrder::Shuffled(1));
    let (again, again_entries, _) = choices(FactOrder::Shuffled(1));
    let (two, _, _) = choices(FactOrder::Shuffled(2));
    let sorted = |v: &[String]| {
        let mut v = v.to_vec();
        v.sort();
        v
    };
    for a in 0..route.len() {
        // The same facts, in another order.
        for other in [&listed, &one, &two] {
            assert_eq!(sorted(&other[a]), sorted(&route[a]), "node {a}");
        }
        // Under `world`, a node's neighbours as the file's edges list them.
        let name = |n: usize| model.levels[0].terms[n].to_string();
        let expected: Vec<String> = model.world.adjacency[a]
            .iter()
            .map(|&b| name(b))
            .filter(|b| {
                route[a]
                    .iter()
                    .any(|f| f.contains(&format!("({}, {b},", name(a))))
            })
            .collect();
        let got: Vec<String> = listed[a]
            .iter()
            .map(|f| f.split(", ").nth(1).unwrap().to_owned())
            .collect();
        assert_eq!(got, expected, "node {a}");
    }
    assert_eq!(sorted(&listed_entries), sorted(&route_entries));
    assert_eq!(sorted(&one_entries), sorted(&route_entries));
    // Orders that differ somewhere, and a seed that draws the same order each time.
    assert_ne!(listed, route);
    assert_ne!(listed_entries, route_entries);
    assert_ne!(one, two);
    assert_eq!((one, one_entries), (again, again_entries));
}

#[test]
fn a_scope_limited_to_some_statics_gets_their_facts_only_and_the_same_ones() {
    let (model, h) = small_building_model(BuildingParams::default().diagonals);
    let base = &h.levels[0].theory;
    let whole = Scope::whole_level(&model, WorldLevel::Nodes);
    let wanted = [(Sym::new("NextNode"), 2), (Sym::new("ObjectAt"), 2)];
    let only = Scope {
        only: Some(wanted.to_vec()),
        ..whole.clone()
    };
    let (all, _) = update_domain_theory(base, &model, &whole).unwrap();
    let (some, _) = update_domain_theory(base, &model, &only).unwrap();
    let n0 = Some(model.levels[0].terms[0].clone());
    for (name, arity) in [("NextNode", 2), ("ObjectAt", 2)] {
        let everyone = answers(&all, name, arity, None);
        assert!(!everyone.is_empty(), "{name}");
        assert_eq!(answers(&some, name, arity, None), everyone, "{name}");
    }
    assert_eq!(
        answers(&some, "NextNode", 2, n0.clone()),
        answers(&all, "NextNode", 2, n0.clone())
    );
    for (name, arity) in [("Dist", 3), ("InSpace", 2), ("EntryNode", 3), ("Home", 1)] {
        assert!(!answers(&all, name, arity, None).is_empty(), "{name}");
        assert!(answers(&some, name, arity, None).is_empty(), "{name}");
    }
}
