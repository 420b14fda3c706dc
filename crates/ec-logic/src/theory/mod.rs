//! Domain theories as data: declarations, effect axioms (Initiates / Terminates),
//! compound-action definitions (Definition 1 of the paper), initial fluents, and static
//! facts and rules.

use crate::bindings::{Bindings, Env};
use crate::statics::{StaticClause, StaticDb, StaticGoal};
use crate::symbol::Sym;
use crate::syntax::{
    self, AstClause, AstLiteral, AstLiteralKind, AstTerm, AstTermKind, CmpOp, Span,
};
use crate::term::{Term, TimePoint, Var};
use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};
use std::fmt;
use std::sync::Arc;

mod compile;

use compile::{Compiled, Compiler, RESERVED, err};

/// Whether an action is executable by the agent or defined by decomposition.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ActionKind {
    /// Executable: `Happens(A, T)`, an instant.
    Primitive,
    /// Compound: `Happens(A, T1, T2)`, an interval, defined by clauses
    /// `Happens(A, T1, T2) <- …`.
    Compound,
}

/// What a name is declared as.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum NameKind {
    /// A fluent: a property that holds over time.
    Fluent,
    /// An action.
    Action(ActionKind),
    /// A static predicate: true or false at every time.
    Static,
}

impl fmt::Display for NameKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NameKind::Fluent => "fluent",
            NameKind::Action(ActionKind::Primitive) => "primitive action",
            NameKind::Action(ActionKind::Compound) => "compound action",
            NameKind::Static => "static predicate",
        })
    }
}

/// A body literal, stored with the clause's local variables.
#[derive(Clone, Debug)]
pub enum Literal {
    /// `HoldsAt(F, T)` or `not HoldsAt(F, T)`.
    HoldsAt {
        /// The fluent.
        fluent: Term,
        /// The time point.
        time: Term,
        /// `false` for `not HoldsAt`.
        positive: bool,
    },
    /// `Happens(A, T)` (primitive: `start == end`) or `Happens(A, T1, T2)` (compound).
    Happens {
        /// The action.
        action: Term,
        /// Start time point.
        start: Term,
        /// End time point.
        end: Term,
    },
    /// `T1 < T2` between time points.
    Before {
        /// The earlier time point.
        earlier: Term,
        /// The later time point.
        later: Term,
    },
    /// `not Clipped(T1, F, T2)`: nothing terminates F strictly between T1 and T2.
    NotClipped {
        /// Start of the protected interval.
        from: Term,
        /// The protected fluent.
        fluent: Term,
        /// End of the protected interval.
        to: Term,
    },
    /// A static atom, possibly negated (negation as failure).
    Static {
        /// The atom.
        atom: Term,
        /// `false` for `not P(…)`.
        positive: bool,
    },
    /// A comparison of terms.
    Compare {
        /// The operator.
        op: CmpOp,
        /// Left operand.
        left: Term,
        /// Right operand.
        right: Term,
        /// `false` when negated.
        positive: bool,
    },
}

impl Literal {
    /// Whether the literal is positive: none of `not HoldsAt(…)`, `not P(…)` and
    /// `not Clipped(…)`.
    pub fn is_positive(&self) -> bool {
        match self {
            Literal::HoldsAt { positive, .. } | Literal::Static { positive, .. } => *positive,
            Literal::NotClipped { .. } => false,
            _ => true,
        }
    }

    /// The predicate of a static literal (`None` for any other literal).
    pub fn static_predicate(&self) -> Option<(Sym, usize)> {
        match self {
            Literal::Static { atom, .. } => atom.functor(),
            _ => None,
        }
    }

    /// The run-time static goal for a static or comparison literal.
    ///
    /// # Panics
    /// On an event-calculus literal; static rule bodies hold none (checked at load).
    pub fn to_static_goal(&self, b: &mut Bindings, env: &mut Env) -> StaticGoal {
        match self {
            Literal::Static { atom, positive } => {
                StaticGoal::Atom(b.instantiate(atom, env), *positive)
            }
            Literal::Compare {
                op,
                left,
                right,
                positive,
            } => StaticGoal::Compare(
                *op,
                b.instantiate(left, env),
                b.instantiate(right, env),
                *positive,
            ),
            other => panic!("not a static literal: {other:?}"),
        }
    }
}

/// Initiates or Terminates.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum EffectKind {
    /// `Initiates(A, F, T)`: F holds after A.
    Initiates,
    /// `Terminates(A, F, T)`: F does not hold after A.
    Terminates,
}

/// Where a clause was written, for messages.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Origin(pub String);

/// `Initiates(A, F, T) <- body` or `Terminates(A, F, T) <- body` (Definition 2): the body's
/// `HoldsAt` literals are the action's preconditions, evaluated at the event's time (for
/// a compound action: at its start), the effect holds from the event on (for a compound
/// action: from its end).
#[derive(Clone, Debug)]
pub struct EffectAxiom {
    /// Initiates or Terminates.
    pub kind: EffectKind,
    /// The action pattern.
    pub action: Term,
    /// The fluent pattern.
    pub fluent: Term,
    /// The local variable for the event's time.
    pub time: Var,
    /// The body.
    pub body: Vec<Literal>,
    /// Number of local variables.
    pub nvars: usize,
    /// Where it was written.
    pub origin: Origin,
}

/// `Happens(A, T1, T2) <- body`: one definition of compound action A (Definition 1).
#[derive(Clone, Debug)]
pub struct Decomposition {
    /// The compound action pattern.
    pub action: Term,
    /// The local variable for the start time point.
    pub start: Var,
    /// The local variable for the end time point.
    pub end: Var,
    /// Sub-actions, guards, orderings and static conditions.
    pub body: Vec<Literal>,
    /// Number of local variables.
    pub nvars: usize,
    /// Names of the local variables, for messages.
    pub var_names: Vec<String>,
    /// Where it was written.
    pub origin: Origin,
}

/// An error in one clause or declaration, at a byte offset in its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClauseError {
    /// Byte offset in the clause text.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
}

impl From<syntax::SyntaxError> for ClauseError {
    fn from(e: syntax::SyntaxError) -> Self {
        ClauseError {
            offset: e.offset,
            message: e.message,
        }
    }
}

/// A problem in a whole theory, found by [`Theory::check`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TheoryError {
    /// The name concerned.
    pub name: String,
    /// What is wrong.
    pub message: String,
}

/// A goal literal: a fluent that must hold (or not hold) at the end.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct GoalLiteral {
    /// The fluent.
    pub fluent: Term,
    /// `false` for `not F`.
    pub positive: bool,
}

impl fmt::Display for GoalLiteral {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.positive {
            write!(f, "{}", self.fluent)
        } else {
            write!(f, "not {}", self.fluent)
        }
    }
}

/// A planning problem in a theory: initial fluents and goal.
#[derive(Clone, Debug, Default)]
pub struct Problem {
    /// Fluents that hold initially (closed world: nothing else does).
    pub initially: Vec<Term>,
    /// The goal conjunction, to hold at the end of the narrative.
    pub goal: Vec<GoalLiteral>,
    /// Actions that must happen, in this order (an HTN-style task list): each is added
    /// to the plan as given and, when compound, decomposed. Refinement of an abstract
    /// step in HiPAWO is such a task: the step's compound action one level down.
    pub tasks: Vec<Term>,
}

/// A domain theory.
#[derive(Clone, Debug, Default)]
pub struct Theory {
    // The axioms and their indexes are shared (`Arc`) between a theory and its clones,
    // and copied only when one of them is changed: a planner makes a clone per
    // sub-problem to add its static facts.
    names: Arc<HashMap<(Sym, usize), NameKind>>,
    names_any_arity: Arc<HashMap<Sym, Vec<usize>>>,
    /// Effect axioms, in the order written.
    pub effects: Arc<Vec<EffectAxiom>>,
    initiates_by_fluent: Arc<HashMap<(Sym, usize), Vec<usize>>>,
    initiates_open: Arc<Vec<usize>>,
    effects_by_action: Arc<HashMap<(Sym, usize), Vec<usize>>>,
    /// Compound-action definitions, in the order written.
    pub decompositions: Arc<Vec<Decomposition>>,
    decompositions_by_action: Arc<HashMap<(Sym, usize), Vec<usize>>>,
    /// `Initially(F)` clauses.
    pub initially: Vec<Term>,
    /// Static facts and rules.
    pub statics: StaticDb,
    declaration_order: Arc<Vec<(Sym, usize)>>,
}

impl Theory {
    /// An empty theory.
    pub fn new() -> Theory {
        Theory::default()
    }

    /// Declares `name/arity` as `kind`.
    pub fn declare(&mut self, name: &str, arity: usize, kind: NameKind) -> Result<(), String> {
        if RESERVED.contains(&name) {
            return Err(format!("`{name}` is a built-in event-calculus predicate"));
        }
        let sym = Sym::new(name);
        if let Some(old) = self.names.get(&(sym, arity)) {
            if *old == kind {
                return Ok(());
            }
            return Err(format!("`{name}/{arity}` is already declared as a {old}"));
        }
        Arc::make_mut(&mut self.names).insert((sym, arity), kind);
        Arc::make_mut(&mut self.names_any_arity)
            .entry(sym)
            .or_default()
            .push(arity);
        Arc::make_mut(&mut self.declaration_order).push((sym, arity));
        Ok(())
    }

    /// Declares from a signature string such as `At(room)` or `Go/2`.
    pub fn declare_signature(
        &mut self,
        signature: &str,
        kind: NameKind,
    ) -> Result<(), ClauseError> {
        let (name, arity) = syntax::parse_signature(signature)?;
        self.declare(&name, arity, kind)
            .map_err(|message| ClauseError { offset: 0, message })
    }

    /// What `name/arity` is declared as.
    #[inline]
    pub fn kind_of(&self, name: Sym, arity: usize) -> Option<NameKind> {
        self.names.get(&(name, arity)).copied()
    }

    /// The kind of action term `a` (`None` if it is not a declared action).
    #[inline]
    pub fn action_kind(&self, a: &Term) -> Option<ActionKind> {
        let (f, n) = a.functor()?;
        match self.kind_of(f, n)? {
            NameKind::Action(k) => Some(k),
            _ => None,
        }
    }

    /// Every declared name, in declaration order.
    pub fn declarations(&self) -> impl Iterator<Item = (Sym, usize, NameKind)> + '_ {
        self.declaration_order
            .iter()
            .map(|&(s, n)| (s, n, self.names[&(s, n)]))
    }

    /// Parses and adds one clause in the syntax of [`crate::syntax`].
    pub fn add_clause(&mut self, text: &str, origin: Origin) -> Result<(), ClauseError> {
        let ast = syntax::parse_clause(text)?;
        self.add_ast_clause(&ast, origin)
    }

    /// Adds a ground static fact, e.g. `NextNode(n1, n2)` built by a world model.
    pub fn add_fact(&mut self, atom: Term) -> Result<(), String> {
        self.check_fact(&atom)?;
        self.statics.add_fact(atom);
        Ok(())
    }

    /// Whether `atom` may be added as a fact: a ground atom of a declared static
    /// predicate.
    pub fn check_fact(&self, atom: &Term) -> Result<(), String> {
        let Some((f, n)) = atom.functor() else {
            return Err(format!("`{atom}` is not an atom"));
        };
        match self.kind_of(f, n) {
            Some(NameKind::Static) => {}
            Some(k) => {
                return Err(format!(
                    "a fact must be a static predicate, but `{f}/{n}` is a {k}"
                ));
            }
            None => {
                return Err(format!(
                    "unknown static predicate `{f}/{n}`: declare it under `statics`"
                ));
            }
        }
        if !atom.is_ground() {
            return Err(format!("fact `{atom}` is not ground"));
        }
        Ok(())
    }

    /// Parses a term written in clause syntax (variables are refused).
    pub fn parse_ground_term(&self, text: &str) -> Result<Term, ClauseError> {
        let ast = syntax::parse_term(text)?;
        let mut c = Compiler::new(self);
        let t = c.term(&ast)?;
        if !t.is_ground() {
            return err(ast.span, "expected a ground term (no variables)");
        }
        Ok(t)
    }

    /// Parses a fluent written in clause syntax, checked against the declarations.
    pub fn parse_fluent(&self, text: &str) -> Result<Term, ClauseError> {
        let ast = syntax::parse_term(text)?;
        let mut c = Compiler::new(self);
        let t = c.fluent(&ast)?;
        if !t.is_ground() {
            return err(ast.span, "an initial fluent must be ground");
        }
        Ok(t)
    }

    /// Parses a goal literal: a fluent, possibly preceded by `not`; variables are allowed
    /// (the goal is then existential).
    pub fn parse_goal(&self, text: &str) -> Result<(GoalLiteral, usize), ClauseError> {
        let ast = syntax::parse_literal(text)?;
        let AstLiteralKind::Atom(t) = &ast.kind else {
            return err(
                ast.span,
                "a goal is a fluent such as `At(n4)` or `not DoorOpen(d1)`",
            );
        };
        // Accept `HoldsAt(F, T)` too.
        let fluent_ast = match &t.kind {
            AstTermKind::App(name, args) if name == "HoldsAt" && args.len() == 2 => &args[0],
            _ => t,
        };
        if let AstTermKind::Var(name) = &fluent_ast.kind {
            return err(
                fluent_ast.span,
                format!(
                    "a goal is a fluent, not the variable `{name}` (a fluent of no arguments is written `{name}()`)"
                ),
            );
        }
        let mut c = Compiler::new(self);
        let fluent = c.fluent(fluent_ast)?;
        Ok((
            GoalLiteral {
                fluent,
                positive: !ast.negated,
            },
            c.vars.len(),
        ))
    }

    fn add_ast_clause(&mut self, ast: &AstClause, origin: Origin) -> Result<(), ClauseError> {
        match self.compile_clause(ast, origin)? {
            Compiled::Effect(ax) => {
                let id = self.effects.len();
                let key = ax.action.functor().expect("checked action");
                Arc::make_mut(&mut self.effects_by_action)
                    .entry(key)
                    .or_default()
                    .push(id);
                if ax.kind == EffectKind::Initiates {
                    match ax.fluent.functor() {
                        Some(k) => Arc::make_mut(&mut self.initiates_by_fluent)
                            .entry(k)
                            .or_default()
                            .push(id),
                        None => Arc::make_mut(&mut self.initiates_open).push(id),
                    }
                }
                Arc::make_mut(&mut self.effects).push(ax);
            }
            Compiled::Decomposition(d) => {
                let key = d.action.functor().expect("checked action");
                let id = self.decompositions.len();
                Arc::make_mut(&mut self.decompositions_by_action)
                    .entry(key)
                    .or_default()
                    .push(id);
                Arc::make_mut(&mut self.decompositions).push(d);
            }
            Compiled::Initially(f) => self.initially.push(f),
            Compiled::Static(c) => self.statics.add(c),
        }
        Ok(())
    }

    /// The static predicates the bodies of the effect axioms read, directly or through
    /// static rules: all that [`crate::narrative::effects`] may look up besides the state.
    pub fn statics_read_by_effects(&self) -> Vec<(Sym, usize)> {
        self.statics.read_from(
            self.effects
                .iter()
                .flat_map(|ax| ax.body.iter().filter_map(Literal::static_predicate)),
        )
    }

    /// Effect axioms whose action has `action`'s functor.
    #[inline]
    pub fn effects_of(&self, action: &Term) -> &[usize] {
        action
            .functor()
            .and_then(|k| self.effects_by_action.get(&k))
            .map_or(&[], |v| &v[..])
    }

    /// Initiates axioms that may initiate a fluent with this functor, in clause order.
    pub fn initiators_of(&self, fluent: &Term) -> Vec<usize> {
        let mut ids: Vec<usize> = fluent
            .functor()
            .and_then(|k| self.initiates_by_fluent.get(&k))
            .cloned()
            .unwrap_or_default();
        ids.extend(self.initiates_open.iter());
        ids.sort_unstable();
        ids
    }

    /// Terminates axioms that may terminate a fluent with this functor, in clause order.
    pub fn terminators_of(&self, fluent: &Term) -> Vec<usize> {
        self.effects
            .iter()
            .enumerate()
            .filter(|(_, e)| {
                e.kind == EffectKind::Terminates
                    && (e.fluent.functor().is_none() || e.fluent.functor() == fluent.functor())
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// The definitions of compound action `action`.
    #[inline]
    pub fn decompositions_of(&self, action: &Term) -> &[usize] {
        action
            .functor()
            .and_then(|k| self.decompositions_by_action.get(&k))
            .map_or(&[], |v| &v[..])
    }

    /// Checks the theory as a whole: every compound action has a definition, and at least
    /// one definition that does not recurse (a base case) — otherwise decomposing it
    /// could never end.
    pub fn check(&self) -> Result<(), Vec<TheoryError>> {
        let mut errors = Vec::new();
        let compounds: Vec<(Sym, usize)> = self
            .declarations()
            .filter(|(_, _, k)| *k == NameKind::Action(ActionKind::Compound))
            .map(|(s, n, _)| (s, n))
            .collect();
        for &(s, n) in &compounds {
            if !self.decompositions_by_action.contains_key(&(s, n)) {
                errors.push(TheoryError {
                    name: format!("{s}/{n}"),
                    message: format!(
                        "compound action `{s}/{n}` has no definition `Happens({s}(…), T1, T2) <- …`"
                    ),
                });
            }
        }
        // Grounded compounds: those with a definition whose compound sub-actions are all
        // grounded (least fixpoint).
        let mut grounded: HashSet<(Sym, usize)> = HashSet::default();
        loop {
            let before = grounded.len();
            for d in self.decompositions.iter() {
                let key = d.action.functor().expect("checked");
                if grounded.contains(&key) {
                    continue;
                }
                let ok = d.body.iter().all(|l| match l {
                    Literal::Happens { action, .. } => match self.action_kind(action) {
                        Some(ActionKind::Compound) => {
                            grounded.contains(&action.functor().expect("checked"))
                        }
                        _ => true,
                    },
                    _ => true,
                });
                if ok {
                    grounded.insert(key);
                }
            }
            if grounded.len() == before {
                break;
            }
        }
        for &(s, n) in &compounds {
            if self.decompositions_by_action.contains_key(&(s, n)) && !grounded.contains(&(s, n)) {
                errors.push(TheoryError {
                    name: format!("{s}/{n}"),
                    message: format!(
                        "compound action `{s}/{n}` has no base case: every definition leads back to a compound action that never bottoms out in primitives"
                    ),
                });
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::domain_file::load_str;
    use std::path::Path;

    #[test]
    fn the_statics_effects_read_are_those_of_their_bodies_and_of_the_rules_behind_them() {
        let text = r#"(
            fluents: ["At(room)"],
            primitives: ["Go(from, to)"],
            statics: ["Open(from, to)", "Next(from, to)", "Locked(from, to)", "Far(from, to)", "Label(room)"],
            axioms: [
                "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Open(X, Y)",
                "Terminates(Go(X, Y), At(X), T)",
                "Open(X, Y) <- Next(X, Y), not Locked(X, Y)",
                "Far(X, Y) <- Next(X, Z), Next(Z, Y)",
            ],
            facts: ["Next(r1, r2)", "Label(r1)"],
        )"#;
        let d = load_str(text, Path::new("t.ron"), "t").unwrap();
        let mut read: Vec<String> = d
            .theory
            .statics_read_by_effects()
            .iter()
            .map(|(name, arity)| format!("{}/{arity}", name.as_str()))
            .collect();
        read.sort();
        // `Far` and `Label` are statics no effect reads.
        assert_eq!(read, ["Locked/2", "Next/2", "Open/2"]);
    }
}
