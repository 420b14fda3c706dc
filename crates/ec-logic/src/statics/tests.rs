//! The solver against plain proofs, the indexes against scans, the sources against
//! stored facts.

use super::*;

fn fact(f: &str, a: &str, b: &str) -> Term {
    Term::app(f, [Term::sym(a), Term::sym(b)])
}

/// The values of `X` in the solutions of `P(X, second)`, in the order given.
fn firsts(db: &StaticDb, second: &str) -> (Vec<String>, u64) {
    let mut b = Bindings::new();
    let x = b.fresh();
    let goal = [StaticGoal::Atom(
        Term::app("P", [x.clone(), Term::sym(second)]),
        true,
    )];
    let (mut out, mut steps) = (Vec::new(), 0);
    db.solve(
        &goal,
        &mut b,
        StaticLimits::default(),
        &mut steps,
        &mut |b| {
            out.push(b.resolve(&x).to_string());
            Flow::Continue
        },
    )
    .unwrap();
    (out, steps)
}

#[test]
fn second_argument_index_keeps_clause_order() {
    let mut db = StaticDb::default();
    for i in 0..20 {
        db.add_fact(fact(
            "P",
            &format!("a{i}"),
            if i % 3 == 0 { "x" } else { "y" },
        ));
    }
    // A rule whose second argument is a variable matches any value there.
    db.add(StaticClause {
        head: Term::app("P", [Term::sym("r"), Term::Var(Var(0))]),
        body: Vec::new(),
        nvars: 1,
    });
    db.add_fact(fact("P", "last", "x"));
    let (found, steps) = firsts(&db, "x");
    let want: Vec<String> = (0..20)
        .filter(|i| i % 3 == 0)
        .map(|i| format!("a{i}"))
        .chain(["r".to_string(), "last".to_string()])
        .collect();
    assert_eq!((found, steps), (want, 1));
    // The query went through the index, which a new clause drops.
    let pred = |db: &StaticDb| db.preds[&(Sym::new("P"), 2)].by_second.get().is_some();
    assert!(pred(&db));
    // A clause added after the index was built is found too.
    db.add_fact(fact("P", "later", "x"));
    assert!(!pred(&db));
    assert_eq!(firsts(&db, "x").0.last().map(String::as_str), Some("later"));
}

/// `P(aI, bJ)` for I in 0..4, J in 0..3, produced on demand; counts its calls.
struct Grid(std::sync::atomic::AtomicUsize);

impl FactSource for Grid {
    fn facts_with_first(&self, name: Sym, _: usize, first: &Term, out: &mut Vec<Term>) {
        self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut all = Vec::new();
        self.all_facts(name, 2, &mut all);
        out.extend(all.into_iter().filter(|f| f.args()[0] == *first));
    }
    fn all_facts(&self, _: Sym, _: usize, out: &mut Vec<Term>) {
        for j in 0..3 {
            for i in 0..4 {
                out.push(fact("P", &format!("a{i}"), &format!("b{j}")));
            }
        }
    }
}

/// The solutions of `P(first, second)` (a variable for `None`), as text, in order.
fn answers(db: &StaticDb, first: Option<&str>, second: Option<&str>) -> Vec<String> {
    let mut b = Bindings::new();
    let (x, y) = (b.fresh(), b.fresh());
    let arg = |v: Option<&str>, var: &Term| v.map_or(var.clone(), Term::sym);
    let atom = Term::app("P", [arg(first, &x), arg(second, &y)]);
    let goal = [StaticGoal::Atom(atom.clone(), true)];
    let mut out = Vec::new();
    db.solve(&goal, &mut b, StaticLimits::default(), &mut 0, &mut |b| {
        out.push(b.resolve(&atom).to_string());
        Flow::Continue
    })
    .unwrap();
    out
}

#[test]
fn facts_on_demand_answer_as_stored_facts_do() {
    let source = Arc::new(Grid(Default::default()));
    let mut lazy = StaticDb::default();
    let mut eager = StaticDb::default();
    // A stored clause of the same predicate comes first in both.
    for db in [&mut lazy, &mut eager] {
        db.add_fact(fact("P", "a1", "first"));
    }
    lazy.add_source(Sym::new("P"), 2, source.clone());
    let mut all = Vec::new();
    source.all_facts(Sym::new("P"), 2, &mut all);
    for f in all {
        eager.add_fact(f);
    }
    for first in [None, Some("a0"), Some("a1"), Some("a9")] {
        for second in [None, Some("b2"), Some("first")] {
            assert_eq!(
                answers(&lazy, first, second),
                answers(&eager, first, second),
                "P({first:?}, {second:?})"
            );
        }
    }
    assert_eq!(
        answers(&lazy, Some("a1"), None)[..2],
        ["P(a1, first)", "P(a1, b0)"]
    );
    // Each first argument asked of the source once (a0, a1, a9), then kept; the
    // whole list once.
    assert_eq!(source.0.load(std::sync::atomic::Ordering::Relaxed), 3);
    assert_eq!(lazy.produced_on_demand(), 3 + 3 + 12);
    assert_eq!(lazy.clone().produced_on_demand(), 18);
}

#[test]
fn on_demand_candidates_give_the_solutions_of_a_proof_in_its_order() {
    let mut db = StaticDb::default();
    db.add_source(Sym::new("P"), 2, Arc::new(Grid(Default::default())));
    // The stored atoms P(X, Y) and P(X, X), X and Y set to constants, to a bound
    // run-time variable, or not at all.
    let mut b = Bindings::new();
    let v = b.fresh();
    assert!(b.unify(&v, &Term::sym("b1")));
    let values = [
        None,
        Some(Term::sym("a2")),
        Some(Term::sym("a9")),
        Some(v.clone()),
    ];
    let pats = [
        Term::app("P", [Term::Var(Var(0)), Term::Var(Var(1))]),
        Term::app("P", [Term::Var(Var(0)), Term::Var(Var(0))]),
        Term::app("P", [Term::sym("a3"), Term::Var(Var(1))]),
    ];
    for pat in &pats {
        for x in &values {
            for y in &values {
                let mut env = Env::new(2);
                if let Some(x) = x {
                    env.set(Var(0), x.clone());
                }
                if let Some(y) = y {
                    env.set(Var(1), y.clone());
                }
                let mut by_candidates = Vec::new();
                let facts = db.on_demand_candidates(pat, &env, &b).expect("a source's");
                for f in facts.iter() {
                    let (mark, mut env2) = (b.mark(), env.clone());
                    if b.unify_pattern(pat, &mut env2, f) {
                        let solution = b.instantiate(pat, &mut env2);
                        by_candidates.push(b.resolve(&solution).to_string());
                    }
                    b.undo(mark);
                }
                let mut env3 = env.clone();
                let atom = b.instantiate(pat, &mut env3);
                let mut proved = Vec::new();
                db.solve(
                    &[StaticGoal::Atom(atom.clone(), true)],
                    &mut b,
                    StaticLimits::default(),
                    &mut 0,
                    &mut |b| {
                        proved.push(b.resolve(&atom).to_string());
                        Flow::Continue
                    },
                )
                .unwrap();
                assert_eq!(by_candidates, proved, "{pat} with {x:?}, {y:?}");
            }
        }
    }
    // A predicate with stored clauses, or without a source, is not answered so.
    db.add_fact(fact("P", "a1", "first"));
    assert!(
        db.on_demand_candidates(&pats[0], &Env::new(2), &b)
            .is_none()
    );
    assert!(
        db.on_demand_candidates(&Term::app("Q", [Term::Var(Var(0))]), &Env::new(1), &b)
            .is_none()
    );
}

#[test]
fn ground_fact_answers_as_a_proof_does_and_only_for_fact_tables() {
    let mut db = StaticDb::default();
    for (a, b) in [("n1", "n2"), ("n2", "n3"), ("n2", "n1")] {
        db.add_fact(fact("Next", a, b));
    }
    // A compound first argument is not indexed: the fact is found by a scan.
    db.add_fact(Term::app(
        "In",
        [Term::app("box", [Term::sym("a")]), Term::sym("r1")],
    ));
    db.add(StaticClause {
        head: Term::app("Near", [Term::Var(Var(0)), Term::Var(Var(1))]),
        body: vec![Literal::Static {
            atom: Term::app("Next", [Term::Var(Var(0)), Term::Var(Var(1))]),
            positive: true,
        }],
        nvars: 2,
    });
    // The stored atom `P(X, Y)`, X and Y set to run-time terms: one a bound variable.
    let mut b = Bindings::new();
    let v = b.fresh();
    let pat = |p: &str| Term::app(p, [Term::Var(Var(0)), Term::Var(Var(1))]);
    let env_of = |b: &mut Bindings, x: Term, y: &str| {
        let mut env = Env::new(2);
        assert!(b.unify(&v, &x));
        env.set(Var(0), v.clone());
        env.set(Var(1), Term::sym(y));
        env
    };
    let proved = |db: &StaticDb, b: &mut Bindings, atom: Term| {
        db.provable(
            &[StaticGoal::Atom(atom, true)],
            b,
            StaticLimits::default(),
            &mut 0,
        )
        .unwrap()
    };
    for (x, y) in [("n1", "n2"), ("n2", "n1"), ("n1", "n3"), ("n9", "n2")] {
        let m = b.mark();
        let env = env_of(&mut b, Term::sym(x), y);
        let want = proved(&db, &mut b, fact("Next", x, y));
        assert_eq!(
            db.ground_fact(&pat("Next"), &env, &b),
            Some(want),
            "{x} {y}"
        );
        // A rule's predicate is proved, not looked up.
        assert_eq!(db.ground_fact(&pat("Near"), &env, &b), None);
        // An undeclared predicate has no fact.
        assert_eq!(db.ground_fact(&pat("Far"), &env, &b), Some(false));
        b.undo(m);
    }
    let boxed = Term::app("box", [Term::sym("a")]);
    let env = env_of(&mut b, boxed, "r1");
    assert_eq!(db.ground_fact(&pat("In"), &env, &b), Some(true));
    // Not ground: an unset or unbound variable.
    let mut open = Env::new(2);
    open.set(Var(0), b.fresh());
    open.set(Var(1), Term::sym("n2"));
    assert_eq!(db.ground_fact(&pat("Next"), &open, &b), None);
    assert_eq!(db.ground_fact(&pat("Next"), &Env::new(2), &b), None);
    // The first argument ground, the second not: some facts are about it, none
    // matches, and still it is not a fact's look-up.
    for second in [Some(b.fresh()), None] {
        let mut half = Env::new(2);
        half.set(Var(0), Term::sym("n2"));
        if let Some(t) = second {
            half.set(Var(1), t);
        }
        assert_eq!(db.ground_fact(&pat("Next"), &half, &b), None);
    }
    // A predicate with a source is asked of it.
    db.add_source(
        Sym::new("Next"),
        2,
        Arc::new(Grid(std::sync::atomic::AtomicUsize::new(0))),
    );
    let mut env = Env::new(2);
    env.set(Var(0), Term::sym("n1"));
    env.set(Var(1), Term::sym("n2"));
    assert_eq!(db.ground_fact(&pat("Next"), &env, &b), None);
}

#[test]
fn a_fact_table_is_enumerated_as_the_general_proof_enumerates_it() {
    let mut db = StaticDb::default();
    for (a, b) in [("n1", "n2"), ("n2", "n3"), ("n2", "n1"), ("n3", "n2")] {
        db.add_fact(fact("Next", a, b));
    }
    db.add_fact(Term::app(
        "Next",
        [Term::app("box", [Term::sym("a")]), Term::sym("n1")],
    ));
    // Each pattern alone (the fact-table path) and followed by `1 = 1` (the general
    // proof, which counts one more step per solution for the comparison).
    let run = |first: Option<Term>, second: Option<&str>, general: bool| {
        let mut b = Bindings::new();
        let (x, y) = (b.fresh(), b.fresh());
        let atom = Term::app("Next", [first.unwrap_or(x), second.map_or(y, Term::sym)]);
        let mut goals = vec![StaticGoal::Atom(atom.clone(), true)];
        if general {
            goals.push(StaticGoal::Compare(
                CmpOp::Eq,
                Term::Int(1),
                Term::Int(1),
                true,
            ));
        }
        let (mut out, mut steps) = (Vec::new(), 0);
        db.solve(
            &goals,
            &mut b,
            StaticLimits::default(),
            &mut steps,
            &mut |b| {
                out.push(b.resolve(&atom).to_string());
                Flow::Continue
            },
        )
        .unwrap();
        assert_eq!(b.len(), 2, "bindings undone");
        (out, steps)
    };
    let boxed = Term::app("box", [Term::sym("a")]);
    for first in [
        None,
        Some(Term::sym("n2")),
        Some(Term::sym("n9")),
        Some(boxed),
    ] {
        for second in [None, Some("n1")] {
            let (fast, fast_steps) = run(first.clone(), second, false);
            let (slow, slow_steps) = run(first.clone(), second, true);
            assert_eq!(fast, slow, "Next({first:?}, {second:?})");
            assert_eq!(fast_steps + slow.len() as u64, slow_steps);
        }
    }
    assert_eq!(
        run(Some(Term::sym("n2")), None, false).0,
        ["Next(n2, n3)", "Next(n2, n1)"]
    );
}

#[test]
fn ground_on_demand_answers_as_a_proof_does_and_only_for_sources_alone() {
    let source = Arc::new(Grid(Default::default()));
    let mut db = StaticDb::default();
    db.add_source(Sym::new("P"), 2, source.clone());
    let pat = Term::app("P", [Term::Var(Var(0)), Term::Var(Var(1))]);
    let mut b = Bindings::new();
    for (x, y) in [("a0", "b0"), ("a3", "b2"), ("a1", "b9"), ("a9", "b1")] {
        let mut env = Env::new(2);
        env.set(Var(0), Term::sym(x));
        env.set(Var(1), Term::sym(y));
        let atom = Term::app("P", [Term::sym(x), Term::sym(y)]);
        let proved = db
            .provable(
                &[StaticGoal::Atom(atom, true)],
                &mut b,
                StaticLimits::default(),
                &mut 0,
            )
            .unwrap();
        assert_eq!(
            db.ground_on_demand(&pat, &env, &b),
            Some(proved),
            "P({x}, {y})"
        );
    }
    // Not ground: for the solver to enumerate.
    let mut open = Env::new(2);
    open.set(Var(0), Term::sym("a0"));
    assert_eq!(db.ground_on_demand(&pat, &open, &b), None);
    // A stored clause of the predicate as well: for the solver.
    let mut env = Env::new(2);
    env.set(Var(0), Term::sym("a0"));
    env.set(Var(1), Term::sym("b0"));
    db.add_fact(fact("P", "a1", "first"));
    assert_eq!(db.ground_on_demand(&pat, &env, &b), None);
    // A predicate with no source: not this look-up's.
    let q = Term::app("Q", [Term::Var(Var(0)), Term::Var(Var(1))]);
    assert_eq!(db.ground_on_demand(&q, &env, &b), None);
}
