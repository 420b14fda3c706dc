//! Problems shared by the criterion benchmarks and `cargo xtask` reports.

use ec_logic::DomainFile;
use ec_logic::domain_file::load_str;
use std::path::Path;

/// A robot in a chain of `n` rooms n1 – … – nN, at n1, goal `At(nN)`: the flat problem
/// (primitive `Go` only), or with the recursive compound `GoTo` of
/// `domains/aec/rooms-chain-compound.ron`.
pub fn rooms_chain(n: usize, compound: bool) -> DomainFile {
    let facts: Vec<String> = (1..n)
        .map(|i| format!("\"Next(n{i}, n{})\", \"Next(n{}, n{i})\"", i + 1, i + 1))
        .collect();
    let (decl, rules) = if compound {
        (
            r#""GoTo(room)""#,
            r#""Initiates(GoTo(Y), At(Y), T)",
            "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
            "Happens(GoTo(Y), T1, T4) <- HoldsAt(At(X), T1), Next(X, Z), Happens(Go(X, Z), T2), T1 < T2, T2 < T3, Happens(GoTo(Y), T3, T4)","#,
        )
    } else {
        ("", "")
    };
    let text = format!(
        r#"(
        fluents: ["At(room)"],
        primitives: ["Go(from, to)"],
        compounds: [{decl}],
        statics: ["Next(from, to)"],
        axioms: [
            "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
            "Terminates(Go(X, Y), At(X), T)",
            {rules}
        ],
        facts: [{}],
        initially: ["At(n1)"],
        goal: ["At(n{n})"],
    )"#,
        facts.join(", ")
    );
    load_str(&text, Path::new("rooms-chain.ron"), "rooms-chain").expect("generated domain loads")
}
