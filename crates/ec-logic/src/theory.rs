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

fn err<T>(span: Span, message: impl Into<String>) -> Result<T, ClauseError> {
    Err(ClauseError {
        offset: span.start,
        message: message.into(),
    })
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

enum Compiled {
    Effect(EffectAxiom),
    Decomposition(Decomposition),
    Initially(Term),
    Static(StaticClause),
}

/// Checks that every time point of a definition's body lies within the definition's
/// interval: the body's orderings (`T1 < T2`, and each compound sub-action's start before
/// its end) lead from the start `interval.0` to it, and from it to the end `interval.1`.
/// A sub-action that could run past the end (or begin before the start) would make the
/// compound action's interval a lie about when its parts happen.
fn within_interval(
    body: &[Literal],
    (start, end): (Var, Var),
    written: &[AstLiteral],
    names: &[String],
) -> Result<(), ClauseError> {
    let var_of = |t: &Term| match t {
        Term::Var(v) => Some(*v),
        _ => None,
    };
    let times = |l: &Literal| -> Vec<Var> {
        let ts: Vec<&Term> = match l {
            Literal::HoldsAt { time, .. } => vec![time],
            Literal::Happens { start, end, .. } => vec![start, end],
            Literal::Before { earlier, later } => vec![earlier, later],
            Literal::NotClipped { from, to, .. } => vec![from, to],
            Literal::Static { .. } | Literal::Compare { .. } => Vec::new(),
        };
        ts.into_iter().filter_map(var_of).collect()
    };
    let n = names.len();
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    after[start.0 as usize].push(end.0 as usize);
    for l in body {
        let edge = match l {
            Literal::Before { earlier, later } => var_of(earlier).zip(var_of(later)),
            Literal::Happens { start, end, .. } => var_of(start).zip(var_of(end)),
            _ => None,
        };
        if let Some((a, b)) = edge {
            after[a.0 as usize].push(b.0 as usize);
        }
    }
    let reach = |from: usize, next: &dyn Fn(usize) -> Vec<usize>| {
        let mut seen = vec![false; n];
        let mut stack = vec![from];
        seen[from] = true;
        while let Some(v) = stack.pop() {
            for w in next(v) {
                if !seen[w] {
                    seen[w] = true;
                    stack.push(w);
                }
            }
        }
        seen
    };
    let from_start = reach(start.0 as usize, &|v| after[v].clone());
    let to_end = reach(end.0 as usize, &|v| {
        (0..n).filter(|&u| after[u].contains(&v)).collect()
    });
    // The time points outside, with the literal each is first met in; the one reported is
    // where a chain of orderings stops (no time point before it, or none after it), else
    // the first.
    let mut outside: Vec<(usize, &AstLiteral, bool)> = Vec::new();
    for (l, ast) in body.iter().zip(written) {
        for v in times(l) {
            let i = v.0 as usize;
            if (!from_start[i] || !to_end[i]) && !outside.iter().any(|o| o.0 == i) {
                outside.push((i, ast, !from_start[i]));
            }
        }
    }
    let stops = |&(i, _, early): &(usize, &AstLiteral, bool)| {
        if early {
            !after.iter().any(|a| a.contains(&i))
        } else {
            after[i].is_empty()
        }
    };
    let Some(&(i, ast, early)) = outside.iter().find(|o| stops(o)).or(outside.first()) else {
        return Ok(());
    };
    let (side, bound) = if early {
        ("after its start", start)
    } else {
        ("before its end", end)
    };
    err(
        ast.span,
        format!(
            "time point `{}` is not ordered {side} `{}`: the body's orderings must place every sub-action and condition within the definition's interval",
            names[i], names[bound.0 as usize]
        ),
    )
}

struct Compiler<'t> {
    theory: &'t Theory,
    vars: Vec<String>,
    by_name: HashMap<String, Var>,
    time_vars: HashSet<Var>,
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

    fn compile_clause(&self, ast: &AstClause, origin: Origin) -> Result<Compiled, ClauseError> {
        let mut c = Compiler::new(self);
        c.collect_times(ast)?;
        let head = &ast.head;
        if head.negated {
            return err(head.span, "a clause head cannot be negated");
        }
        let AstLiteralKind::Atom(h) = &head.kind else {
            return err(head.span, "a clause head must be an atom, not a comparison");
        };
        let AstTermKind::App(name, args) = &h.kind else {
            return err(
                h.span,
                "a clause head must be an atom such as `Initiates(A, F, T)`",
            );
        };
        match (name.as_str(), args.len()) {
            ("Initiates" | "Terminates", 3) => {
                let kind = if name == "Initiates" {
                    EffectKind::Initiates
                } else {
                    EffectKind::Terminates
                };
                let action = c.action(&args[0])?;
                let fluent = c.fluent(&args[1])?;
                let time = c.time_var(&args[2])?;
                let mut body = Vec::new();
                for lit in &ast.body {
                    let l = c.literal(lit)?;
                    match &l {
                        Literal::HoldsAt { time: t, .. } if *t == Term::Var(time) => {}
                        Literal::HoldsAt { .. } => {
                            return err(
                                lit.span,
                                format!(
                                    "a precondition must hold at the event's time `{}`",
                                    c.vars[time.0 as usize]
                                ),
                            );
                        }
                        Literal::Static { .. } | Literal::Compare { .. } => {}
                        _ => {
                            return err(
                                lit.span,
                                "the body of an effect axiom holds only HoldsAt, static and comparison literals",
                            );
                        }
                    }
                    body.push(l);
                }
                Ok(Compiled::Effect(EffectAxiom {
                    kind,
                    action,
                    fluent,
                    time,
                    body,
                    nvars: c.vars.len(),
                    origin,
                }))
            }
            ("Happens", 3) => {
                let action = c.action(&args[0])?;
                if self.action_kind(&action) != Some(ActionKind::Compound) {
                    return err(
                        args[0].span,
                        format!(
                            "only a compound action is defined by `Happens(A, T1, T2) <- …`; `{}` is primitive",
                            action
                                .functor()
                                .map_or(String::new(), |(f, n)| format!("{f}/{n}"))
                        ),
                    );
                }
                let start = c.time_var(&args[1])?;
                let end = c.time_var(&args[2])?;
                if start == end {
                    return err(
                        args[2].span,
                        "a compound action's start and end must be different variables",
                    );
                }
                let body = ast
                    .body
                    .iter()
                    .map(|l| c.literal(l))
                    .collect::<Result<Vec<_>, _>>()?;
                within_interval(&body, (start, end), &ast.body, &c.vars)?;
                Ok(Compiled::Decomposition(Decomposition {
                    action,
                    start,
                    end,
                    body,
                    nvars: c.vars.len(),
                    var_names: c.vars.clone(),
                    origin,
                }))
            }
            ("Initially", 1) => {
                if !ast.body.is_empty() {
                    return err(ast.body[0].span, "`Initially(F)` takes no body");
                }
                let f = c.fluent(&args[0])?;
                if !f.is_ground() {
                    return err(args[0].span, "an initial fluent must be ground");
                }
                Ok(Compiled::Initially(f))
            }
            (n, _) if RESERVED.contains(&n) => err(
                h.span,
                format!("`{n}` cannot head a clause with {} arguments", args.len()),
            ),
            _ => {
                let atom = c.static_atom(h)?;
                let mut body = Vec::new();
                for lit in &ast.body {
                    let l = c.literal(lit)?;
                    if !matches!(l, Literal::Static { .. } | Literal::Compare { .. }) {
                        return err(
                            lit.span,
                            "a static rule's body holds only static atoms and comparisons",
                        );
                    }
                    body.push(l);
                }
                Ok(Compiled::Static(StaticClause {
                    head: atom,
                    body,
                    nvars: c.vars.len(),
                }))
            }
        }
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

const RESERVED: &[&str] = &[
    "HoldsAt",
    "Happens",
    "Initiates",
    "Terminates",
    "Initially",
    "Clipped",
    "Declipped",
];

impl<'t> Compiler<'t> {
    fn new(theory: &'t Theory) -> Self {
        Compiler {
            theory,
            vars: Vec::new(),
            by_name: HashMap::default(),
            time_vars: HashSet::default(),
        }
    }

    fn var(&mut self, name: &str) -> Var {
        if name != "_"
            && let Some(v) = self.by_name.get(name)
        {
            return *v;
        }
        let v = Var(self.vars.len() as u32);
        self.vars.push(name.to_owned());
        if name != "_" {
            self.by_name.insert(name.to_owned(), v);
        }
        v
    }

    /// First pass: which variable names are time points (arguments in time positions).
    fn collect_times(&mut self, ast: &AstClause) -> Result<(), ClauseError> {
        let mut names = HashSet::default();
        for lit in std::iter::once(&ast.head).chain(&ast.body) {
            if let AstLiteralKind::Atom(t) = &lit.kind
                && let AstTermKind::App(name, args) = &t.kind
            {
                let positions: &[usize] = match (name.as_str(), args.len()) {
                    ("HoldsAt", 2) => &[1],
                    ("Happens", 2) => &[1],
                    ("Happens", 3) => &[1, 2],
                    ("Initiates" | "Terminates", 3) => &[2],
                    ("Clipped" | "Declipped", 3) => &[0, 2],
                    _ => &[],
                };
                for &p in positions {
                    if let AstTermKind::Var(v) = &args[p].kind {
                        names.insert(v.clone());
                    }
                }
            }
        }
        for n in names {
            let v = self.var(&n);
            self.time_vars.insert(v);
        }
        Ok(())
    }

    fn time_var(&mut self, t: &AstTerm) -> Result<Var, ClauseError> {
        match &t.kind {
            AstTermKind::Var(name) if name != "_" => Ok(self.var(name)),
            _ => err(t.span, "expected a time-point variable such as `T`"),
        }
    }

    fn time(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        match &t.kind {
            AstTermKind::Int(0) => Ok(Term::Time(TimePoint::START)),
            AstTermKind::Var(name) if name != "_" => Ok(Term::Var(self.var(name))),
            _ => err(
                t.span,
                "expected a time point: a variable, or `0` for the initial time",
            ),
        }
    }

    fn term(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        Ok(match &t.kind {
            AstTermKind::Var(name) => {
                let v = self.var(name);
                if self.time_vars.contains(&v) {
                    return err(
                        t.span,
                        format!(
                            "`{name}` is a time point here and cannot also be used as an ordinary term"
                        ),
                    );
                }
                Term::Var(v)
            }
            AstTermKind::Const(c) => Term::Sym(Sym::new(c)),
            AstTermKind::Int(i) => Term::Int(*i),
            AstTermKind::App(f, args) => {
                let args = args
                    .iter()
                    .map(|a| self.term(a))
                    .collect::<Result<Vec<_>, _>>()?;
                Term::App(Sym::new(f), args.into())
            }
        })
    }

    fn named(&mut self, t: &AstTerm, want: &[NameKind], what: &str) -> Result<Term, ClauseError> {
        let (name, arity) = match &t.kind {
            AstTermKind::App(f, a) => (f.as_str(), a.len()),
            AstTermKind::Const(c) => (c.as_str(), 0),
            AstTermKind::Var(_) => return self.term(t),
            AstTermKind::Int(_) => {
                return err(t.span, format!("expected {what}, found an integer"));
            }
        };
        let sym = Sym::new(name);
        match self.theory.kind_of(sym, arity) {
            Some(k) if want.contains(&k) => self.term(t),
            Some(k) => err(
                t.span,
                format!("expected {what}, but `{name}/{arity}` is a {k}"),
            ),
            None => match self.theory.names_any_arity.get(&sym) {
                Some(arities) => err(
                    t.span,
                    format!(
                        "`{name}` takes {} argument{}, not {arity}",
                        arities
                            .iter()
                            .map(|a| a.to_string())
                            .collect::<Vec<_>>()
                            .join(" or "),
                        if arities == &[1] { "" } else { "s" }
                    ),
                ),
                None => err(
                    t.span,
                    format!(
                        "unknown {} `{name}/{arity}`: declare it first",
                        what.trim_start_matches("an ").trim_start_matches("a ")
                    ),
                ),
            },
        }
    }

    fn action(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        if matches!(t.kind, AstTermKind::Var(_)) {
            return err(
                t.span,
                "the action of an axiom must be written out, not a variable",
            );
        }
        self.named(
            t,
            &[
                NameKind::Action(ActionKind::Primitive),
                NameKind::Action(ActionKind::Compound),
            ],
            "an action",
        )
    }

    fn fluent(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        self.named(t, &[NameKind::Fluent], "a fluent")
    }

    fn static_atom(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        if matches!(t.kind, AstTermKind::Var(_)) {
            return err(t.span, "expected a literal, found a variable");
        }
        self.named(t, &[NameKind::Static], "a static predicate")
    }

    fn literal(&mut self, lit: &AstLiteral) -> Result<Literal, ClauseError> {
        match &lit.kind {
            AstLiteralKind::Compare(op, l, r) => {
                let lt = matches!(&l.kind, AstTermKind::Var(n) if self.by_name.get(n).is_some_and(|v| self.time_vars.contains(v)));
                let rt = matches!(&r.kind, AstTermKind::Var(n) if self.by_name.get(n).is_some_and(|v| self.time_vars.contains(v)));
                if lt || rt {
                    if !(lt && rt) {
                        return err(
                            lit.span,
                            "a time point can only be compared with another time point",
                        );
                    }
                    if *op != CmpOp::Lt && *op != CmpOp::Gt {
                        return err(lit.span, "time points are ordered with `<` only");
                    }
                    if lit.negated {
                        return err(
                            lit.span,
                            "an ordering cannot be negated; write the opposite ordering",
                        );
                    }
                    let (a, b) = (self.time(l)?, self.time(r)?);
                    let (earlier, later) = if *op == CmpOp::Lt { (a, b) } else { (b, a) };
                    return Ok(Literal::Before { earlier, later });
                }
                Ok(Literal::Compare {
                    op: *op,
                    left: self.term(l)?,
                    right: self.term(r)?,
                    positive: !lit.negated,
                })
            }
            AstLiteralKind::Atom(t) => {
                if let AstTermKind::App(name, args) = &t.kind {
                    match (name.as_str(), args.len()) {
                        ("HoldsAt", 2) => {
                            return Ok(Literal::HoldsAt {
                                fluent: self.fluent(&args[0])?,
                                time: self.time(&args[1])?,
                                positive: !lit.negated,
                            });
                        }
                        ("Happens", 2 | 3) => {
                            if lit.negated {
                                return err(lit.span, "`not Happens(…)` is not supported");
                            }
                            let action = self.action(&args[0])?;
                            let kind = self.theory.action_kind(&action);
                            let start = self.time(&args[1])?;
                            let end = if args.len() == 3 {
                                self.time(&args[2])?
                            } else {
                                start.clone()
                            };
                            match (kind, args.len()) {
                                (Some(ActionKind::Primitive), 3) => {
                                    return err(
                                        lit.span,
                                        "a primitive action happens at one instant: write `Happens(A, T)`",
                                    );
                                }
                                (Some(ActionKind::Compound), 2) => {
                                    return err(
                                        lit.span,
                                        "a compound action happens over an interval: write `Happens(A, T1, T2)`",
                                    );
                                }
                                _ => {}
                            }
                            return Ok(Literal::Happens { action, start, end });
                        }
                        ("Clipped", 3) => {
                            if !lit.negated {
                                return err(
                                    lit.span,
                                    "only `not Clipped(T1, F, T2)` may appear in a body",
                                );
                            }
                            return Ok(Literal::NotClipped {
                                from: self.time(&args[0])?,
                                fluent: self.fluent(&args[1])?,
                                to: self.time(&args[2])?,
                            });
                        }
                        (n, k) if RESERVED.contains(&n) => {
                            return err(
                                t.span,
                                format!("`{n}` with {k} arguments cannot appear in a body"),
                            );
                        }
                        _ => {}
                    }
                }
                Ok(Literal::Static {
                    atom: self.static_atom(t)?,
                    positive: !lit.negated,
                })
            }
        }
    }
}
