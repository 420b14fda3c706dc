//! Relaxed reachability on a small building of locked rooms.

use super::*;
use ec_logic::domain_file::load_str;
use std::path::Path;

/// Rooms joined by doors; a locked room is entered only once unlocked, by the key
/// that opens it, which the robot picks up where it lies.
const DOORS: &str = r#"(
    fluents: ["At(room)", "Locked(room)", "Has(key)", "Seen(thing)"],
    primitives: ["Go(from, to)", "Take(key)", "Unlock(room)", "Look(thing)"],
    statics: ["Next(from, to)", "KeyOf(key, room)", "KeyIn(key, room)", "ThingIn(thing, room)"],
    axioms: [
        "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y), not HoldsAt(Locked(Y), T)",
        "Terminates(Go(X, Y), At(X), T)",
        "Initiates(Take(K), Has(K), T) <- HoldsAt(At(R), T), KeyIn(K, R)",
        "Initiates(Unlock(R), At(R0), T) <- HoldsAt(At(R0), T), Next(R0, R), KeyOf(K, R), HoldsAt(Has(K), T)",
        "Terminates(Unlock(R), Locked(R), T)",
        "Initiates(Look(O), Seen(O), T) <- HoldsAt(At(R), T), ThingIn(O, R)",
    ],
    facts: ["Next(r1, r2)", "Next(r2, r1)", "Next(r2, r3)", "Next(r3, r2)", "Next(r1, r4)", "Next(r4, r1)",
            "KeyOf(k3, r3)", "KeyOf(k4, r4)", "ThingIn(cup, r3)", "ThingIn(box, r5)"],
    initially: ["At(r1)", "Locked(r3)", "Locked(r4)"],
)"#;

fn answer(extra_facts: &[&str], goal: &str) -> Reachability {
    let mut text = DOORS.to_owned();
    let facts: String = extra_facts.iter().map(|f| format!("\"{f}\", ")).collect();
    text = text.replace("facts: [", &format!("facts: [{facts}"));
    let mut d = load_str(&text, Path::new("doors.ron"), "doors").unwrap();
    let (goal, _) = d.theory.parse_goal(goal).unwrap();
    d.problem.goal = vec![goal];
    relaxed_reachability(
        &d.theory,
        &d.problem.initially,
        &d.problem.goal,
        Effort {
            work: 1_000_000,
            deadline: None,
        },
    )
}

#[test]
fn a_key_where_the_robot_can_reach_it_proves_nothing() {
    // k3 lies in r2, open: r3 can be unlocked, the cup seen.
    assert_eq!(
        answer(&["KeyIn(k3, r2)"], "Seen(cup)"),
        Reachability::Unknown
    );
    // A negated goal that can become true: r3 unlocked.
    assert_eq!(
        answer(&["KeyIn(k3, r2)"], "not Locked(r3)"),
        Reachability::Unknown
    );
}

#[test]
fn a_key_behind_its_own_door_is_proved_unreachable() {
    let Reachability::Unreachable(g) = answer(&["KeyIn(k3, r3)"], "Seen(cup)") else {
        panic!("not proved");
    };
    assert_eq!(g.fluent.to_string(), "Seen(cup)");
    // Locked behind each other: k3 in r4, k4 in r3.
    assert!(matches!(
        answer(&["KeyIn(k3, r4)", "KeyIn(k4, r3)"], "Seen(cup)"),
        Reachability::Unreachable(_)
    ));
    assert!(matches!(
        answer(&["KeyIn(k3, r3)"], "not Locked(r3)"),
        Reachability::Unreachable(_)
    ));
}

#[test]
fn a_room_no_door_leads_to_is_proved_unreachable() {
    // The box is in r5, which no `Next` fact joins.
    assert!(matches!(
        answer(&["KeyIn(k3, r2)"], "Seen(box)"),
        Reachability::Unreachable(_)
    ));
    // And the work bound gives up rather than answer.
    let mut d = load_str(DOORS, Path::new("doors.ron"), "doors").unwrap();
    d.problem.goal = vec![d.theory.parse_goal("Seen(box)").unwrap().0];
    assert_eq!(
        relaxed_reachability(
            &d.theory,
            &d.problem.initially,
            &d.problem.goal,
            Effort {
                work: 3,
                deadline: None
            }
        ),
        Reachability::Unknown
    );
}

#[test]
fn rounds_count_the_primitives_before_a_fluent_holds() {
    let d = load_str(
        &DOORS.replace("facts: [", "facts: [\"KeyIn(k3, r2)\", "),
        Path::new("doors.ron"),
        "doors",
    )
    .unwrap();
    let start = &d.problem.initially;
    let effort = Effort {
        work: 1_000_000,
        deadline: None,
    };
    let full = fixpoint(&d.theory, start, effort, false).unwrap().seen;
    let layers = relaxed_layers(&d.theory, start, effort).unwrap();
    // Semi-naive enumeration (Take, Unlock, Look; not Go, whose condition is negated)
    // reaches the same fluents in the same rounds.
    assert_eq!(layers.ground, full);
    let layer = |f: &str| layers.of(&d.theory.parse_ground_term(f).unwrap());
    // Go to r2, take k3, unlock r3 (Locked(r3) may be false from then on), go in, look.
    assert_eq!(layer("At(r1)"), Some(0));
    assert_eq!(layer("At(r2)"), Some(1));
    assert_eq!(layer("Has(k3)"), Some(2));
    assert_eq!(layer("At(r3)"), Some(4));
    assert_eq!(layer("Seen(cup)"), Some(5));
    // r4's key lies nowhere.
    assert_eq!(layer("At(r4)"), None);
}
