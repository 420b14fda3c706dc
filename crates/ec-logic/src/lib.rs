//! # ec-logic — the event-calculus language
//!
//! Terms, unification, fluents and time points; the predicates `Happens` (an instant for
//! primitive actions, an interval for compound ones), `HoldsAt`, `Initiates`,
//! `Terminates`, `Initially`, `Clipped`, ordering `<`; static facts and Horn clauses with
//! negation as failure; domain theories as data (RON files); and the replay validator
//! that defines when a narrative of primitive actions achieves a goal.
//!
//! This crate knows nothing of planning, robots, maps or levels: it is the language the
//! planner (the `aec-planner` crate) proves things in.
//!
//! ```
//! use ec_logic::{domain_file, narrative};
//! use std::path::Path;
//!
//! let text = r#"(
//!     fluents: ["At(room)"],
//!     primitives: ["Go(from, to)"],
//!     statics: ["Next(from, to)"],
//!     axioms: [
//!         "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
//!         "Terminates(Go(X, Y), At(X), T)",
//!     ],
//!     facts: ["Next(r1, r2)", "Next(r2, r3)"],
//!     initially: ["At(r1)"],
//!     goal: ["At(r3)"],
//! )"#;
//! let d = domain_file::load_str(text, Path::new("rooms.ron"), "rooms").unwrap();
//! let go = |a, b| d.theory.parse_ground_term(&format!("Go({a}, {b})")).unwrap();
//! let plan = [go("r1", "r2"), go("r2", "r3")];
//! assert!(narrative::replay(&d.theory, &d.problem.initially, &plan, &d.problem.goal).is_ok());
//! // Skipping a step is caught:
//! assert!(narrative::replay(&d.theory, &d.problem.initially, &plan[1..], &d.problem.goal).is_err());
//! ```

#![forbid(unsafe_code)]

pub mod bindings;
pub mod domain_file;
pub mod domain_text;
pub mod ground;
pub mod narrative;
pub mod statics;
pub mod symbol;
pub mod syntax;
pub mod term;
pub mod theory;

pub use bindings::{Bindings, Env, Mark};
pub use domain_file::DomainFile;
pub use file_error::FileError;
pub use symbol::Sym;
pub use term::{Args, Term, TimePoint, Var};
pub use theory::{
    ActionKind, Decomposition, EffectAxiom, EffectKind, GoalLiteral, Literal, NameKind, Problem,
    Theory,
};
