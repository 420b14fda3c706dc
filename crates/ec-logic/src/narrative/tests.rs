//! [`execute`] against [`effects`] then [`State::apply`], on every state of a small
//! theory whose `Terminates` axioms leave variables open, bind them from the state, or
//! read a negated literal.

use super::*;
use crate::domain_file;
use proptest::prelude::*;
use std::path::Path;

const THEORY: &str = r#"(
    fluents: ["At(room)", "Been(room)", "Lit(room)", "Heading(degrees)", "Holding(thing)"],
    primitives: ["Go(room)", "Turn(degrees)", "Drop(thing)", "Switch(room)"],
    statics: ["Next(a, b)", "Dark(room)", "Heavy(thing)"],
    axioms: [
        "Initiates(Go(Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
        "Terminates(Go(Y), At(X), T) <- Next(X, Y)",
        "Terminates(Go(Y), Lit(R), T) <- HoldsAt(At(R), T), not Dark(Y)",
        "Initiates(Go(Y), Been(Y), T)",
        "Initiates(Turn(D), Heading(D), T)",
        "Terminates(Turn(D), Heading(H), T) <- D != 0",
        "Terminates(Turn(D), Been(R), T) <- HoldsAt(Heading(H), T), H != D, Next(R, r2)",
        "Terminates(Drop(O), Holding(O), T) <- Heavy(O)",
        "Terminates(Drop(O), Holding(P), T) <- HoldsAt(Holding(O), T), Heavy(P)",
        "Initiates(Switch(R), Lit(R), T) <- HoldsAt(At(R), T)",
        "Terminates(Switch(R), Lit(S), T) <- Next(S, R)",
    ],
    facts: [
        "Next(r1, r2)", "Next(r2, r1)", "Next(r2, r3)", "Next(r3, r2)", "Next(r1, r3)",
        "Dark(r3)", "Heavy(box)", "Heavy(crate)",
    ],
)"#;

fn universe(theory: &Theory) -> Vec<Term> {
    let mut out = Vec::new();
    for r in ["r1", "r2", "r3"] {
        for f in ["At", "Been", "Lit"] {
            out.push(theory.parse_ground_term(&format!("{f}({r})")).unwrap());
        }
    }
    for d in [0, 90, 180] {
        out.push(theory.parse_ground_term(&format!("Heading({d})")).unwrap());
    }
    for o in ["box", "cup", "crate"] {
        out.push(theory.parse_ground_term(&format!("Holding({o})")).unwrap());
    }
    out
}

fn actions(theory: &Theory) -> Vec<Term> {
    let texts = [
        "Go(r1)",
        "Go(r2)",
        "Go(r3)",
        "Turn(0)",
        "Turn(90)",
        "Drop(box)",
        "Drop(cup)",
        "Switch(r1)",
        "Switch(r2)",
        "Switch(r3)",
    ];
    texts
        .iter()
        .map(|t| theory.parse_ground_term(t).unwrap())
        .collect()
}

proptest! {
    #[test]
    fn execute_ends_in_the_state_effects_then_apply_give(mask in 0u32..(1 << 15)) {
        let d = domain_file::load_str(THEORY, Path::new("t.ron"), "t").unwrap();
        let all = universe(&d.theory);
        let start = State::new(
            all.iter().enumerate().filter(|(i, _)| mask & (1 << i) != 0).map(|(_, f)| f.clone()),
        );
        for a in actions(&d.theory) {
            let mut by_effects = start.clone();
            let executable = match effects(&d.theory, &start, &a).unwrap() {
                Some(fx) => {
                    by_effects.apply(fx);
                    true
                }
                None => false,
            };
            let mut executed = start.clone();
            prop_assert_eq!(execute(&d.theory, &mut executed, &a).unwrap(), executable, "{}", a);
            prop_assert_eq!(executed.sorted(), by_effects.sorted(), "{}", a);
        }
    }
}

#[test]
fn execute_terminates_the_instances_that_hold() {
    let d = domain_file::load_str(THEORY, Path::new("t.ron"), "t").unwrap();
    let t = |s: &str| d.theory.parse_ground_term(s).unwrap();
    let mut state = State::new([
        t("At(r2)"),
        t("Heading(90)"),
        t("Lit(r2)"),
        t("Holding(box)"),
    ]);
    assert!(execute(&d.theory, &mut state, &t("Go(r3)")).unwrap());
    assert_eq!(
        state.sorted(),
        vec![
            t("At(r3)"),
            t("Been(r3)"),
            t("Heading(90)"),
            t("Holding(box)"),
            t("Lit(r2)")
        ]
    );
    assert!(execute(&d.theory, &mut state, &t("Drop(box)")).unwrap());
    assert!(!state.holds(&t("Holding(box)")));
    // Not executable: the state as it was.
    let before = state.clone();
    assert!(!execute(&d.theory, &mut state, &t("Go(r3)")).unwrap());
    assert_eq!(state, before);
}
