//! Malformed domain files: one clear error naming the file, line and column; never a
//! panic.

use ec_logic::FileError;
use ec_logic::domain_file::{load_file, load_str};
use std::path::Path;

const GOOD: &str = r#"(
    fluents: ["At(room)"],
    primitives: ["Go(from, to)"],
    compounds: ["GoTo(room)"],
    statics: ["Next(from, to)"],
    axioms: [
        "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
        "Terminates(Go(X, Y), At(X), T)",
        "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
        "Happens(GoTo(Y), T1, T3) <- HoldsAt(At(X), T1), Next(X, Z), Happens(Go(X, Z), T1), T1 < T2, Happens(GoTo(Y), T2, T3)",
    ],
    facts: ["Next(r1, r2)"],
    initially: ["At(r1)"],
    goal: ["At(r2)"],
)"#;

fn load(text: &str) -> Result<(), FileError> {
    load_str(text, Path::new("domain.ron"), "domain").map(|_| ())
}

/// Replaces `from` by `to` in the good file and expects an error at `line:column`
/// whose message contains `message`.
#[track_caller]
fn expect(from: &str, to: &str, line: usize, column: usize, message: &str) {
    assert!(GOOD.contains(from), "{from}");
    let e = load(&GOOD.replacen(from, to, 1)).expect_err("should not load");
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(
        e.message.contains(message),
        "message `{}` lacks `{message}`",
        e.message
    );
    assert!(
        e.to_string()
            .starts_with(&format!("domain.ron:{line}:{column}: ")),
        "{e}"
    );
}

#[test]
fn good_file_loads() {
    load(GOOD).unwrap();
}

#[test]
fn ron_syntax_error() {
    expect(
        "goal: [\"At(r2)\"],",
        "goal: [\"At(r2)\"",
        15,
        1,
        "Expected comma",
    );
    expect("facts:", "facts", 12, 10, "Expected colon");
}

#[test]
fn unknown_field() {
    expect("facts:", "fact:", 12, 5, "fact");
}

#[test]
fn clause_syntax_error() {
    expect(
        "HoldsAt(At(X), T), Next",
        "HoldsAt(At(X), T) Next",
        7,
        61,
        "expected `,` between literals",
    );
    expect(
        "\"Terminates(Go(X, Y), At(X), T)\"",
        "\"Terminates(Go(X, Y), At(X), T) <-\"",
        8,
        43,
        "expected a term",
    );
    expect("Next(r1, r2)", "Next(r1, r2", 12, 25, "expected `,` or `)`");
}

#[test]
fn wrong_arity() {
    expect(
        "Next(X, Y)\",",
        "Next(X)\",",
        7,
        62,
        "`Next` takes 2 arguments, not 1",
    );
    expect(
        "HoldsAt(At(X), T),",
        "HoldsAt(At(X, X), T),",
        7,
        51,
        "`At` takes 1 argument, not 2",
    );
    expect(
        "Initiates(Go(X, Y)",
        "Initiates(Go(X)",
        7,
        20,
        "`Go` takes 2 arguments, not 1",
    );
}

#[test]
fn undefined_action_in_compound_body() {
    expect(
        "Happens(Go(X, Z), T1)",
        "Happens(Walk(X, Z), T1)",
        10,
        78,
        "unknown action `Walk/2`",
    );
}

#[test]
fn undeclared_fluent_and_static() {
    expect(
        "HoldsAt(At(X), T), Next",
        "HoldsAt(Inside(X), T), Next",
        7,
        51,
        "unknown fluent `Inside/1`",
    );
    expect(
        "Next(r1, r2)",
        "Nxt(r1, r2)",
        12,
        14,
        "unknown static predicate `Nxt/2`",
    );
}

#[test]
fn compound_without_base_case() {
    expect(
        "\"Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)\",",
        "",
        4,
        18,
        "compound action `GoTo/1` has no base case",
    );
}

#[test]
fn compound_without_definition() {
    let text = GOOD.replace(
        "compounds: [\"GoTo(room)\"]",
        "compounds: [\"GoTo(room)\", \"Fly(room)\"]",
    );
    let e = load(&text).unwrap_err();
    assert!(e.message.contains("`Fly/1` has no definition"), "{e}");
    assert_eq!((e.line, e.column), (4, 32));
}

#[test]
fn misused_time_points() {
    expect(
        "HoldsAt(At(X), T), Next(X, Y)",
        "HoldsAt(At(X), T), Next(X, T)",
        7,
        70,
        "`T` is a time point",
    );
    expect(
        "T1 < T2, Happens(GoTo",
        "T1 < Z, Happens(GoTo",
        10,
        93,
        "time point can only be compared with another time point",
    );
    expect(
        "HoldsAt(At(X), T), Next",
        "HoldsAt(At(X), T2), Next",
        7,
        43,
        "must hold at the event's time `T`",
    );
}

#[test]
fn definition_body_outside_its_interval() {
    // A sub-action that ends at `T4`, which nothing orders before the head's end `T3`.
    expect(
        "Happens(GoTo(Y), T2, T3)\",",
        "Happens(GoTo(Y), T2, T4)\",",
        10,
        102,
        "time point `T4` is not ordered before its end `T3`",
    );
    // A sub-action at `T0`, which nothing orders after the head's start `T1`.
    expect(
        "Happens(Go(X, Z), T1), T1 < T2",
        "Happens(Go(X, Z), T0), T0 < T2",
        10,
        70,
        "time point `T0` is not ordered after its start `T1`",
    );
}

#[test]
fn primitive_defined_as_compound() {
    expect(
        "\"Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)\",",
        "\"Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)\", \"Happens(Go(X, Y), T1, T2)\",",
        9,
        68,
        "only a compound action is defined",
    );
}

#[test]
fn wrong_happens_form() {
    expect(
        "Happens(Go(X, Z), T1)",
        "Happens(Go(X, Z), T1, T2)",
        10,
        70,
        "a primitive action happens at one instant",
    );
}

#[test]
fn non_ground_initial_fluent_and_bad_goal() {
    expect(
        "initially: [\"At(r1)\"]",
        "initially: [\"At(R)\"]",
        13,
        18,
        "must be ground",
    );
    expect(
        "goal: [\"At(r2)\"]",
        "goal: [\"r2 < r3\"]",
        14,
        13,
        "a goal is a fluent",
    );
}

#[test]
fn duplicate_declaration_of_another_kind() {
    expect(
        "statics: [\"Next(from, to)\"]",
        "statics: [\"Next(from, to)\", \"At(room)\"]",
        5,
        34,
        "already declared as a fluent",
    );
}

#[test]
fn reserved_names_and_deep_nesting() {
    expect(
        "fluents: [\"At(room)\"]",
        "fluents: [\"At(room)\", \"HoldsAt(f, t)\"]",
        2,
        28,
        "built-in",
    );
    let deep = format!("\"At({}r1{})\"", "f(".repeat(200), ")".repeat(200));
    let e = load(&GOOD.replace("\"At(r1)\"", &deep)).unwrap_err();
    assert!(e.message.contains("nested deeper"), "{e}");
}

#[test]
fn empty_and_binary_files() {
    let e = load("").unwrap_err();
    assert_eq!(e.line, 1, "{e}");
    let dir = std::env::temp_dir().join(format!("ec-logic-malformed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = dir.join("bin.ron");
    std::fs::write(&bin, b"(fluents: [\"At(\xff)\"])").unwrap();
    let e = load_file(&bin).unwrap_err();
    assert!(e.message.contains("UTF-8"), "{e}");
    assert_eq!((e.line, e.column), (1, 16));
    let e = load_file(&dir.join("missing.ron")).unwrap_err();
    assert!(e.to_string().contains("missing.ron: cannot read"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_task_must_be_a_ground_declared_action() {
    let tasks = "goal: [\"At(r2)\"],\n    tasks: [\"GoTo(r2)\", \"Fly(r2)\"],";
    expect(
        "goal: [\"At(r2)\"],",
        tasks,
        15,
        26,
        "task `Fly(r2)` is not a declared action",
    );
    let tasks = "goal: [\"At(r2)\"],\n    tasks: [\"GoTo(R)\"],";
    expect("goal: [\"At(r2)\"],", tasks, 15, 14, "ground");
    let ok = GOOD.replacen("goal: [\"At(r2)\"],", "tasks: [\"GoTo(r2)\"],", 1);
    let d = load_str(&ok, Path::new("domain.ron"), "domain").unwrap();
    assert_eq!(d.problem.tasks.len(), 1);
    assert!(d.problem.goal.is_empty());
}

#[test]
fn a_goal_that_is_a_variable_is_refused() {
    // Upper-case and bare, `Arrived` is a variable: as a goal it would ask for any fluent.
    expect(
        "goal: [\"At(r2)\"]",
        "goal: [\"Arrived\"]",
        14,
        13,
        "not the variable `Arrived` (a fluent of no arguments is written `Arrived()`)",
    );
}
