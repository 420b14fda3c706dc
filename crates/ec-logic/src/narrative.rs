//! Replaying a narrative of primitive actions: the validator every plan must pass.
//!
//! Semantics (the event calculus with a closed-world initial state, for a totally ordered
//! narrative):
//! - the state before the first action is the initial fluents;
//! - an action is **executable** in a state when the body of every one of its
//!   `Initiates` axioms (those whose action pattern matches it) holds there: the bodies
//!   are its preconditions (Definition 2 of the paper). An action with no `Initiates`
//!   axiom is always executable; its `Terminates` axioms are conditional effects;
//! - all effect axioms whose bodies hold in the state before the action fire together:
//!   terminated fluents are removed, then initiated ones added;
//! - the goal holds when every positive goal fluent is in the final state and no negative
//!   one is.

use crate::bindings::{Bindings, Env};
use crate::statics::{self, Flow, StaticGoal, StaticLimits};
use crate::term::Term;
use crate::theory::{ActionKind, EffectKind, GoalLiteral, Literal, Theory};
use rustc_hash::FxHashSet;
use std::fmt;

/// Why a narrative does not replay.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReplayError {
    /// Index of the offending action, or the narrative's length for the goal.
    pub step: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "step {}: {}", self.step, self.message)
    }
}

impl std::error::Error for ReplayError {}

/// A state: the set of fluents that hold.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct State {
    fluents: FxHashSet<Term>,
}

impl State {
    /// A state from a list of ground fluents.
    pub fn new(fluents: impl IntoIterator<Item = Term>) -> State {
        State {
            fluents: fluents.into_iter().collect(),
        }
    }

    /// Whether ground fluent `f` holds.
    pub fn holds(&self, f: &Term) -> bool {
        self.fluents.contains(f)
    }

    /// The fluents, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = &Term> {
        self.fluents.iter()
    }

    /// The fluents, in no particular order.
    pub fn into_fluents(self) -> Vec<Term> {
        self.fluents.into_iter().collect()
    }

    /// Applies an action's effects: the terminated fluents removed, then the initiated
    /// ones added.
    pub fn apply(&mut self, fx: Effects) {
        for d in fx.terminated {
            self.fluents.remove(&d);
        }
        self.fluents.extend(fx.initiated);
    }

    /// The first literal of `goal` that does not hold (a positive one no fluent is an
    /// instance of, a negated one some fluent is).
    pub fn unsatisfied<'g>(&self, goal: &'g [GoalLiteral]) -> Option<&'g GoalLiteral> {
        let mut b = Bindings::new();
        goal.iter().find(|g| {
            // A goal's variables (`At(X)`) are its own: any instance will do.
            let mut nvars = 0;
            g.fluent
                .for_each_var(&mut |v| nvars = nvars.max(v.0 as usize + 1));
            let fluent = b.instantiate(&g.fluent, &mut Env::new(nvars));
            let holds = self.fluents.iter().any(|s| {
                let m = b.mark();
                let u = b.unify(&fluent, s);
                b.undo(m);
                u
            });
            holds != g.positive
        })
    }

    /// The fluents, sorted by their text.
    pub fn sorted(&self) -> Vec<Term> {
        let mut v: Vec<Term> = self.fluents.iter().cloned().collect();
        v.sort_by_cached_key(|t| t.to_string());
        v
    }
}

/// What an executable action does: the fluents it initiates and terminates.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Effects {
    /// Fluents that hold afterwards.
    pub initiated: Vec<Term>,
    /// Fluents that no longer hold afterwards.
    pub terminated: Vec<Term>,
}

/// The effects of executing `action` in `state`: `None` if it is not executable.
pub fn effects(theory: &Theory, state: &State, action: &Term) -> Result<Option<Effects>, String> {
    effects_in(theory, state, action, false)
}

/// Executes `action` in `state`: applies its effects and returns `true` if it is
/// executable; returns `false`, the state as it was, if not. The state afterwards is that
/// of [`effects`] then [`State::apply`]. Only the fluents that hold are tried against a
/// `Terminates` axiom whose body has no negated literal (terminating a fluent that does
/// not hold changes nothing), so that its body is solved with the fluent known.
pub fn execute(theory: &Theory, state: &mut State, action: &Term) -> Result<bool, String> {
    Ok(match effects_in(theory, state, action, true)? {
        Some(fx) => {
            state.apply(fx);
            true
        }
        None => false,
    })
}

/// [`effects`]; with `holding_only`, the terminated fluents those of [`execute`]: the
/// fluents of `state` that a `Terminates` axiom with a body of positive literals ends.
fn effects_in(
    theory: &Theory,
    state: &State,
    action: &Term,
    holding_only: bool,
) -> Result<Option<Effects>, String> {
    let mut b = Bindings::new();
    let mut out = Effects::default();
    let mut executable = true;
    for &id in theory.effects_of(action) {
        let ax = &theory.effects[id];
        let mut env = Env::new(ax.nvars);
        let mark = b.mark();
        if b.unify_pattern(&ax.action, &mut env, action) {
            if holding_only
                && ax.kind == EffectKind::Terminates
                && ax.fluent.functor().is_some()
                && ax.body.iter().all(Literal::is_positive)
            {
                terminated_holding(theory, state, ax, &mut b, &env, &mut out.terminated)?;
                b.undo(mark);
                continue;
            }
            let mut err = None;
            let kind = ax.kind;
            let results = match kind {
                EffectKind::Initiates => &mut out.initiated,
                EffectKind::Terminates => &mut out.terminated,
            };
            let before = results.len();
            eval_body(theory, state, &ax.body, &mut b, &mut env, &mut |b, env| {
                let f = b.ground_instance(&ax.fluent, env).unwrap_or_else(|| {
                    let f = b.instantiate(&ax.fluent, &mut env.clone());
                    b.resolve(&f)
                });
                if f.is_ground() {
                    results.push(f);
                } else if kind == EffectKind::Terminates {
                    // A variable left free terminates every instance: `Heading(H)`.
                    let mut matching: Vec<Term> = state
                        .fluents
                        .iter()
                        .filter(|s| {
                            let m = b.mark();
                            let u = b.unify(&f, s);
                            b.undo(m);
                            u
                        })
                        .cloned()
                        .collect();
                    if matching.len() > 1 {
                        matching.sort_by_cached_key(|t| t.to_string());
                    }
                    results.extend(matching);
                } else {
                    err = Some(format!("effect `{f}` of `{action}` is not ground"));
                    return Flow::Stop;
                }
                Flow::Continue
            })?;
            if let Some(e) = err {
                return Err(e);
            }
            if kind == EffectKind::Initiates && results.len() == before {
                executable = false;
            }
        }
        b.undo(mark);
    }
    Ok(executable.then_some(out))
}

/// The fluents of `state` that `Terminates` axiom `ax` (its action matched: `env`) ends:
/// each that its fluent matches and for which its body holds, in the state's order.
fn terminated_holding(
    theory: &Theory,
    state: &State,
    ax: &crate::theory::EffectAxiom,
    b: &mut Bindings,
    env: &Env,
    out: &mut Vec<Term>,
) -> Result<(), String> {
    let functor = ax.fluent.functor();
    for s in state.fluents.iter().filter(|s| s.functor() == functor) {
        let mark = b.mark();
        let mut env = env.clone();
        if b.unify_pattern(&ax.fluent, &mut env, s) {
            let mut holds = false;
            eval_body(theory, state, &ax.body, b, &mut env, &mut |_, _| {
                holds = true;
                Flow::Stop
            })?;
            if holds {
                out.push(s.clone());
            }
        }
        b.undo(mark);
    }
    Ok(())
}

/// Where the first precondition of `action` that does not hold in `state` was written: the
/// origin of an `Initiates` axiom about it whose body has no solution there.
pub fn unmet_precondition<'t>(
    theory: &'t Theory,
    state: &State,
    action: &Term,
) -> Option<&'t crate::theory::Origin> {
    let mut b = Bindings::new();
    for &id in theory.effects_of(action) {
        let ax = &theory.effects[id];
        if ax.kind != EffectKind::Initiates {
            continue;
        }
        let mut env = Env::new(ax.nvars);
        let mark = b.mark();
        if b.unify_pattern(&ax.action, &mut env, action) {
            let mut holds = false;
            let r = eval_body(theory, state, &ax.body, &mut b, &mut env, &mut |_, _| {
                holds = true;
                Flow::Stop
            });
            if r.is_ok() && !holds {
                return Some(&ax.origin);
            }
        }
        b.undo(mark);
    }
    None
}

fn eval_body(
    theory: &Theory,
    state: &State,
    body: &[Literal],
    b: &mut Bindings,
    env: &mut Env,
    on_solution: &mut dyn FnMut(&mut Bindings, &mut Env) -> Flow,
) -> Result<Flow, String> {
    let Some((lit, rest)) = body.split_first() else {
        return Ok(on_solution(b, env));
    };
    match lit {
        Literal::HoldsAt {
            fluent, positive, ..
        } => {
            let f = b.instantiate(fluent, env);
            if b.is_ground(&f) {
                // A ground condition is one look-up in the state.
                let f = b.resolve(&f);
                return if state.fluents.contains(&f) == *positive {
                    eval_body(theory, state, rest, b, env, on_solution)
                } else {
                    Ok(Flow::Continue)
                };
            }
            if *positive {
                let mut candidates: Vec<&Term> = state
                    .fluents
                    .iter()
                    .filter(|s| {
                        s.functor() == b.deref(&f).functor() || matches!(b.deref(&f), Term::Var(_))
                    })
                    .collect();
                if candidates.len() > 1 {
                    // The state is a hash set: try its fluents in a fixed order.
                    candidates.sort_by_cached_key(|t| t.to_string());
                }
                for s in candidates {
                    let mark = b.mark();
                    if b.unify(&f, s) {
                        let mut env2 = env.clone();
                        if eval_body(theory, state, rest, b, &mut env2, on_solution)? == Flow::Stop
                        {
                            b.undo(mark);
                            return Ok(Flow::Stop);
                        }
                    }
                    b.undo(mark);
                }
                Ok(Flow::Continue)
            } else {
                let f = b.resolve(&f);
                let any = state.fluents.iter().any(|s| {
                    let m = b.mark();
                    let u = b.unify(&f, s);
                    b.undo(m);
                    u
                });
                if any {
                    Ok(Flow::Continue)
                } else {
                    eval_body(theory, state, rest, b, env, on_solution)
                }
            }
        }
        Literal::Static { atom, positive } => {
            if let Some(fact) = theory
                .statics
                .ground_fact(atom, env, b)
                .or_else(|| theory.statics.ground_on_demand(atom, env, b))
            {
                // A ground atom of a fact table or of a source: one look-up, no binding.
                return if fact == *positive {
                    eval_body(theory, state, rest, b, env, on_solution)
                } else {
                    Ok(Flow::Continue)
                };
            }
            if *positive && let Some(facts) = theory.statics.on_demand_candidates(atom, env, b) {
                // The source's candidate facts, each unified with the atom in turn: the
                // solutions of proving it, in the proof's order.
                for fact in facts.iter() {
                    let mark = b.mark();
                    let mut env2 = env.clone();
                    if b.unify_pattern(atom, &mut env2, fact)
                        && eval_body(theory, state, rest, b, &mut env2, on_solution)? == Flow::Stop
                    {
                        b.undo(mark);
                        return Ok(Flow::Stop);
                    }
                    b.undo(mark);
                }
                return Ok(Flow::Continue);
            }
            eval_static(theory, state, lit, rest, b, env, on_solution)
        }
        Literal::Compare { .. } => eval_static(theory, state, lit, rest, b, env, on_solution),
        other => Err(format!("literal {other:?} cannot be evaluated in a state")),
    }
}

/// [`eval_body`] of a static literal `lit` by proving it, then the `rest`.
fn eval_static(
    theory: &Theory,
    state: &State,
    lit: &Literal,
    rest: &[Literal],
    b: &mut Bindings,
    env: &mut Env,
    on_solution: &mut dyn FnMut(&mut Bindings, &mut Env) -> Flow,
) -> Result<Flow, String> {
    let goal: StaticGoal = lit.to_static_goal(b, env);
    let mut steps = 0;
    let mut inner_err = None;
    let mut stop = false;
    theory
        .statics
        .solve(&[goal], b, StaticLimits::default(), &mut steps, &mut |b| {
            let mut env2 = env.clone();
            match eval_body(theory, state, rest, b, &mut env2, on_solution) {
                Ok(Flow::Stop) => {
                    stop = true;
                    Flow::Stop
                }
                Ok(Flow::Continue) => Flow::Continue,
                Err(e) => {
                    inner_err = Some(e);
                    Flow::Stop
                }
            }
        })
        .map_err(|e| e.to_string())?;
    if let Some(e) = inner_err {
        return Err(e);
    }
    Ok(if stop { Flow::Stop } else { Flow::Continue })
}

/// Replays `actions` from `initially`; checks that each is a primitive action, ground and
/// executable, and that `goal` holds at the end. Returns the final state.
pub fn replay(
    theory: &Theory,
    initially: &[Term],
    actions: &[Term],
    goal: &[GoalLiteral],
) -> Result<State, ReplayError> {
    let mut state = State::new(initially.iter().cloned());
    for (i, a) in actions.iter().enumerate() {
        let fail = |message: String| ReplayError { step: i, message };
        if !a.is_ground() {
            return Err(fail(format!("action `{a}` is not ground")));
        }
        match theory.action_kind(a) {
            Some(ActionKind::Primitive) => {}
            Some(ActionKind::Compound) => {
                return Err(fail(format!("`{a}` is a compound action, not executable")));
            }
            None => return Err(fail(format!("`{a}` is not a declared action"))),
        }
        if !execute(theory, &mut state, a).map_err(fail)? {
            return Err(fail(format!(
                "`{a}` is not executable: its preconditions do not hold"
            )));
        }
    }
    if let Some(g) = state.unsatisfied(goal) {
        return Err(ReplayError {
            step: actions.len(),
            message: format!("goal `{g}` does not hold at the end"),
        });
    }
    Ok(state)
}

/// Evaluates a comparison between ground terms (re-exported for the planner).
pub use statics::compare;

#[cfg(test)]
mod tests;
