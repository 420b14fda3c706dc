//! Relaxed reachability: a proof, when there is one, that no plan exists.
//!
//! Every plan's primitives replay from the initial state to one where the goal holds
//! ([`ec_logic::narrative::replay`]). Relax that: forget what actions undo, so that a fluent
//! once made true stays reachable, and a fluent once made false (or false at the start)
//! may be false whenever a precondition asks. Starting from the initial fluents, every
//! primitive action whose preconditions the reachable fluents could satisfy adds its
//! effects, until nothing new is added. What is not reached then cannot hold after any
//! sequence of primitives: a goal literal outside the fixpoint proves the goal
//! unreachable, whatever a search would try.
//!
//! The relaxation only over-approximates: a precondition it cannot decide (a negated
//! literal with open variables, a comparison of unbound terms) counts as satisfiable, and
//! an action's instances that another axiom's precondition might not cover count as
//! executable. So the analysis proves nothing it should not; it proves less than a full
//! search could (a goal reachable only in the relaxation: one object wanted at two places
//! at once). Work is bounded: past the bound the answer is [`Reachability::Unknown`].

use ec_logic::statics::{Flow, StaticGoal, StaticLimits};
use ec_logic::theory::{EffectKind, Literal};
use ec_logic::{ActionKind, Bindings, Env, GoalLiteral, NameKind, Sym, Term, Theory};
use rustc_hash::{FxHashMap, FxHashSet};

/// The analysis' answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Reachability {
    /// This goal literal holds in no state any sequence of primitives reaches.
    Unreachable(GoalLiteral),
    /// Every goal literal is reachable in the relaxation (or the work bound ran out):
    /// nothing is proved.
    Unknown,
}

/// What the relaxation has reached.
#[derive(Default)]
struct Reached {
    /// Ground fluents that may hold, by functor, in the order reached.
    holds: FxHashMap<(Sym, usize), Vec<Term>>,
    /// The same fluents, each with the round of the fixpoint that first reached it.
    seen: FxHashMap<Term, u32>,
    /// Fluent patterns (with variables) every instance of which may hold, and the round
    /// that reached each.
    holds_open: Vec<Term>,
    open_rounds: Vec<u32>,
    /// The fixpoint's current round: 0 for the initial fluents.
    round: u32,
    /// Where the fluents the last round added begin, in each list of `holds` (a functor
    /// not listed: its whole list) and in `holds_open`.
    new_from: FxHashMap<(Sym, usize), usize>,
    open_new_from: usize,
    /// Fluents that hold at the start (closed world: every other one starts false).
    initial: FxHashSet<Term>,
    /// Ground fluents some reachable action terminates, and patterns of them.
    terminated: FxHashSet<Term>,
    terminated_open: Vec<Term>,
}

impl Reached {
    /// Whether an effect of `kind` on `fluent` is known already.
    fn has(&self, kind: EffectKind, fluent: &Term) -> bool {
        match kind {
            EffectKind::Initiates => {
                self.seen.contains_key(fluent) || self.holds_open.contains(fluent)
            }
            EffectKind::Terminates => {
                self.terminated.contains(fluent) || self.terminated_open.contains(fluent)
            }
        }
    }

    /// Whether `fluent` (ground) may be false at some point.
    fn may_be_false(&self, fluent: &Term, b: &mut Bindings) -> bool {
        !self.initial.contains(fluent)
            || self.terminated.contains(fluent)
            || self.terminated_open.iter().any(|p| {
                let p = rename(p, b);
                matches(&p, fluent, b)
            })
    }

    /// Adds what an action's effect makes reachable; whether it is new.
    fn add(&mut self, kind: EffectKind, fluent: Term) -> bool {
        match (kind, fluent.is_ground()) {
            (EffectKind::Initiates, true) => {
                if self.seen.contains_key(&fluent) {
                    return false;
                }
                self.seen.insert(fluent.clone(), self.round);
                let key = fluent.functor().expect("a fluent has a functor");
                self.holds.entry(key).or_default().push(fluent);
                true
            }
            (EffectKind::Initiates, false) => {
                let new = push_new(&mut self.holds_open, fluent);
                if new {
                    self.open_rounds.push(self.round);
                }
                new
            }
            (EffectKind::Terminates, true) => self.terminated.insert(fluent),
            (EffectKind::Terminates, false) => push_new(&mut self.terminated_open, fluent),
        }
    }
}

fn push_new(list: &mut Vec<Term>, t: Term) -> bool {
    if list.contains(&t) {
        false
    } else {
        list.push(t);
        true
    }
}

/// Whether `ground` is an instance of `pattern` (whose variables are its own).
fn matches(pattern: &Term, ground: &Term, b: &mut Bindings) -> bool {
    let mark = b.mark();
    let ok = b.unify(pattern, ground);
    b.undo(mark);
    ok
}

/// A precondition or effect condition as a run-time goal.
#[derive(Clone)]
enum Goal {
    Holds(Term),
    NotHolds(Term),
    Static(StaticGoal),
}

/// How much a relaxed-reachability analysis may spend.
#[derive(Copy, Clone, Debug)]
pub struct Effort {
    /// Units of work: candidate fluents tried and static proof steps.
    pub work: u64,
    /// A time after which the analysis gives up.
    pub deadline: Option<std::time::Instant>,
}

/// Decides whether `goal` can be reached from `initially` by `theory`'s primitive
/// actions, within `effort`.
pub fn relaxed_reachability(
    theory: &Theory,
    initially: &[Term],
    goal: &[GoalLiteral],
    effort: Effort,
) -> Reachability {
    let Some(reached) = fixpoint(theory, initially, effort, true) else {
        return Reachability::Unknown;
    };
    let mut b = Bindings::new();
    for g in goal {
        let holds = if g.positive {
            may_hold(&reached, &g.fluent, &mut b)
        } else {
            !g.fluent.is_ground() || reached.may_be_false(&g.fluent, &mut b)
        };
        if !holds {
            return Reachability::Unreachable(g.clone());
        }
    }
    Reachability::Unknown
}

/// The relaxation's rounds: in round k every action executable on what rounds before k
/// reached adds its effects, so a fluent first reached in round k needs at least k
/// primitives before it holds, in any plan (the layers of a relaxed planning graph).
pub(crate) struct Layers {
    ground: FxHashMap<Term, u32>,
    open: Vec<(Term, u32)>,
}

impl Layers {
    /// The fewest primitives any sequence from the initial state executes before ground
    /// `fluent` holds, as far as the relaxation tells; `None` when no sequence makes it
    /// hold.
    pub(crate) fn of(&self, fluent: &Term) -> Option<u32> {
        let mut b = Bindings::new();
        let open = self
            .open
            .iter()
            .filter(|(p, _)| {
                let p = rename(p, &mut b);
                matches(&p, fluent, &mut b)
            })
            .map(|&(_, round)| round);
        self.ground
            .get(fluent)
            .copied()
            .into_iter()
            .chain(open)
            .min()
    }
}

/// The relaxation's rounds from `initially`, or `None` when `effort` runs out first.
pub(crate) fn relaxed_layers(
    theory: &Theory,
    initially: &[Term],
    effort: Effort,
) -> Option<Layers> {
    let reached = fixpoint(theory, initially, effort, true)?;
    Some(Layers {
        ground: reached.seen,
        open: reached
            .holds_open
            .into_iter()
            .zip(reached.open_rounds)
            .collect(),
    })
}

/// Every fluent the relaxation reaches from `initially`, round by round, enumerating the
/// actions that allow it semi-naively when `semi_naive`; `None` when `effort` runs out
/// first.
fn fixpoint(
    theory: &Theory,
    initially: &[Term],
    effort: Effort,
    semi_naive: bool,
) -> Option<Reached> {
    let mut reached = Reached::default();
    for f in theory.initially.iter().chain(initially) {
        reached.initial.insert(f.clone());
        reached.add(EffectKind::Initiates, f.clone());
    }
    // Each primitive action as a pattern of fresh variables, and whether its instances
    // are enumerated semi-naively.
    let actions: Vec<(Term, bool)> = theory
        .declarations()
        .filter(|d| d.2 == NameKind::Action(ActionKind::Primitive))
        .map(|d| {
            let mut b = Bindings::new();
            let args: Vec<Term> = (0..d.1).map(|_| b.fresh()).collect();
            let action = Term::app(d.0.as_str(), args);
            let semi = semi_naive && enumerable_semi_naively(theory, &action);
            (action, semi)
        })
        .collect();
    let mut work = 0u64;
    loop {
        let mut found: Vec<(EffectKind, Term)> = Vec::new();
        for (action, semi) in &actions {
            let mut b = Bindings::new();
            for _ in 0..action.args().len() {
                b.fresh();
            }
            let mut effect_work = 0u64;
            let mut ctx = Ctx {
                theory,
                reached: &reached,
                work: &mut work,
                max_work: effort.work,
                deadline: effort.deadline,
                out_of_work: false,
                semi_naive: *semi && reached.round > 0,
                used_new: false,
            };
            let ok = instances(&mut ctx, action, &mut b, &mut |b, generated| {
                // The generating axiom's fluent, as this solution of its body makes it;
                // the other effect axioms by their own bodies.
                if let Some((_, fluent)) = generated {
                    let f = b.resolve(fluent);
                    if !reached.has(EffectKind::Initiates, &f) {
                        found.push((EffectKind::Initiates, f));
                    }
                }
                let skip = generated.map(|(g, _)| g);
                effect_work += effects(theory, &reached, action, skip, b, &mut found);
            });
            work += effect_work;
            if !ok
                || work > effort.work
                || effort
                    .deadline
                    .is_some_and(|d| std::time::Instant::now() >= d)
            {
                return None;
            }
        }
        reached.round += 1;
        reached.new_from = reached.holds.iter().map(|(k, l)| (*k, l.len())).collect();
        reached.open_new_from = reached.holds_open.len();
        let mut grew = false;
        for (kind, f) in found {
            grew |= reached.add(kind, f);
        }
        if !grew {
            return Some(reached);
        }
    }
}

/// Whether some instance of `fluent` may hold.
fn may_hold(reached: &Reached, fluent: &Term, b: &mut Bindings) -> bool {
    let Some(key) = fluent.functor() else {
        return true;
    };
    let fluent = &rename(fluent, b);
    reached
        .holds
        .get(&key)
        .is_some_and(|l| l.iter().any(|f| matches(fluent, f, b)))
        || reached.holds_open.iter().any(|p| {
            let mark = b.mark();
            let p = rename(p, b);
            let ok = b.unify(&p, fluent);
            b.undo(mark);
            ok
        })
}

/// `t` with fresh variables for its own.
fn rename(t: &Term, b: &mut Bindings) -> Term {
    let mut vars = Vec::new();
    t.for_each_var(&mut |v| {
        if !vars.contains(&v) {
            vars.push(v);
        }
    });
    let mut env = Env::new(vars.iter().map(|v| v.0 as usize + 1).max().unwrap_or(0));
    b.instantiate(t, &mut env)
}

/// What [`instances`] calls for each instance: its bindings, and the Initiates axiom whose
/// body gave it, with that axiom's fluent.
type OnInstance<'k> = dyn FnMut(&mut Bindings, Option<(usize, &Term)>) + 'k;

/// Calls `k` once for every executable instance of `action` in the relaxation (its run-time
/// variables bound as far as the preconditions bind them), with `ctx`'s work bound and
/// enumeration, and the Initiates axiom whose body gave the instance, with its fluent
/// (`None`: an action without preconditions). `false` if the work bound ran out.
fn instances(ctx: &mut Ctx, action: &Term, b: &mut Bindings, k: &mut OnInstance) -> bool {
    let theory = ctx.theory;
    let initiates: Vec<usize> = theory
        .effects_of(action)
        .iter()
        .copied()
        .filter(|&i| theory.effects[i].kind == EffectKind::Initiates)
        .collect();
    if initiates.is_empty() {
        // No precondition: always executable.
        k(b, None);
        return true;
    }
    // An axiom whose action pattern is general (distinct variables) is a precondition
    // of every instance: its body enumerates them all. Without one, each axiom
    // enumerates those it covers.
    let general = initiates
        .iter()
        .copied()
        .find(|&i| is_general(&theory.effects[i].action));
    let generators = general.map_or_else(|| initiates.clone(), |g| vec![g]);
    for g in generators {
        let mut env = Env::new(theory.effects[g].nvars);
        let mark = b.mark();
        if b.unify_pattern(&theory.effects[g].action, &mut env, action) {
            let fluent = b.instantiate(&theory.effects[g].fluent, &mut env);
            let goals = goals_of(&theory.effects[g].body, &mut env, b);
            ctx.solve(&goals, b, &mut |ctx, b| {
                // The other preconditions that certainly apply to this instance.
                ctx.rest_hold(action, &initiates, g, 0, b, &mut |b| {
                    k(b, Some((g, &fluent)))
                });
            });
        }
        b.undo(mark);
        if ctx.out_of_work {
            return false;
        }
    }
    true
}

/// Whether the instances of `action` may be enumerated semi-naively: in a round after
/// the first, only those whose preconditions use a fluent the last round added, the
/// others having been found (with all their effects) before. So when what makes an
/// instance executable, and what it does, changes only by new fluents that hold: one
/// Initiates axiom (its body the preconditions) with no negated fluent condition, and no
/// Terminates axiom with a fluent condition (a fluent that newly may be false could make
/// a negated condition hold, or a conditional effect apply, for an old instance).
fn enumerable_semi_naively(theory: &Theory, action: &Term) -> bool {
    let mut initiates = 0;
    theory.effects_of(action).iter().all(|&i| {
        let ax = &theory.effects[i];
        let negated = ax.body.iter().any(|lit| {
            matches!(
                lit,
                Literal::HoldsAt {
                    positive: false,
                    ..
                }
            )
        });
        let conditional = ax
            .body
            .iter()
            .any(|lit| matches!(lit, Literal::HoldsAt { .. }));
        match ax.kind {
            EffectKind::Initiates => {
                initiates += 1;
                initiates == 1 && !negated
            }
            EffectKind::Terminates => !conditional,
        }
    })
}

/// Whether `pattern`'s arguments are distinct variables.
fn is_general(pattern: &Term) -> bool {
    let mut seen = Vec::new();
    pattern.args().iter().all(|a| match a {
        Term::Var(v) if !seen.contains(v) => {
            seen.push(*v);
            true
        }
        _ => false,
    })
}

/// Run-time goals for an axiom body, under `env`.
fn goals_of(body: &[Literal], env: &mut Env, b: &mut Bindings) -> Vec<Goal> {
    body.iter()
        .map(|lit| match lit {
            Literal::HoldsAt {
                fluent, positive, ..
            } => {
                let f = b.instantiate(fluent, env);
                if *positive {
                    Goal::Holds(f)
                } else {
                    Goal::NotHolds(f)
                }
            }
            _ => Goal::Static(lit.to_static_goal(b, env)),
        })
        .collect()
}

/// Adds the effects of the instance `action` (bound in `b`) not yet known to `found`,
/// but those of axiom `skip`; the work it took.
fn effects(
    theory: &Theory,
    reached: &Reached,
    action: &Term,
    skip: Option<usize>,
    b: &mut Bindings,
    found: &mut Vec<(EffectKind, Term)>,
) -> u64 {
    let mut work = 0;
    let mut ctx = Ctx {
        theory,
        reached,
        work: &mut work,
        max_work: u64::MAX,
        deadline: None,
        out_of_work: false,
        semi_naive: false,
        used_new: false,
    };
    for &i in theory.effects_of(action) {
        if Some(i) == skip {
            continue;
        }
        let ax = &theory.effects[i];
        let mut env = Env::new(ax.nvars);
        let mark = b.mark();
        if b.unify_pattern(&ax.action, &mut env, action) {
            let fluent = b.instantiate(&ax.fluent, &mut env);
            let goals = goals_of(&ax.body, &mut env, b);
            ctx.solve(&goals, b, &mut |_, b| {
                let f = b.resolve(&fluent);
                if !reached.has(ax.kind, &f) {
                    found.push((ax.kind, f));
                }
            });
        }
        b.undo(mark);
    }
    work
}

struct Ctx<'a, 'w> {
    theory: &'a Theory,
    reached: &'a Reached,
    work: &'w mut u64,
    max_work: u64,
    deadline: Option<std::time::Instant>,
    out_of_work: bool,
    /// Enumerate only the instances that use a fluent the last round added (the others
    /// were found in an earlier round): see [`enumerable_semi_naively`].
    semi_naive: bool,
    /// Whether the solution being built uses such a fluent.
    used_new: bool,
}

impl Ctx<'_, '_> {
    fn spend(&mut self, n: u64) -> bool {
        let before = *self.work;
        *self.work += n;
        if *self.work > self.max_work {
            self.out_of_work = true;
        }
        // The clock, every 4,096 units.
        if before >> 12 != *self.work >> 12
            && self
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
        {
            self.out_of_work = true;
        }
        !self.out_of_work
    }

    /// The Initiates axioms of `action` from position `from` of `axioms` on (but
    /// `generator`), each whose pattern covers the instance as bound: their bodies must
    /// hold too.
    fn rest_hold(
        &mut self,
        action: &Term,
        axioms: &[usize],
        generator: usize,
        from: usize,
        b: &mut Bindings,
        k: &mut dyn FnMut(&mut Bindings),
    ) {
        let Some(&ax_id) = axioms.get(from) else {
            k(b);
            return;
        };
        if ax_id == generator {
            return self.rest_hold(action, axioms, generator, from + 1, b, k);
        }
        let ax = &self.theory.effects[ax_id];
        let mut env = Env::new(ax.nvars);
        let mark = b.mark();
        let before = b.len();
        let unified = b.unify_pattern(&ax.action, &mut env, action);
        // It covers the instance when unifying bound none of the instance's variables
        // (only the axiom's own).
        let covers = unified && b.len() == before;
        if !covers {
            b.undo(mark);
            return self.rest_hold(action, axioms, generator, from + 1, b, k);
        }
        let goals = goals_of(&ax.body, &mut env, b);
        self.solve(&goals, b, &mut |ctx, b| {
            ctx.rest_hold(action, axioms, generator, from + 1, b, k);
        });
        b.undo(mark);
    }

    /// [`Ctx::solve`] with a positive fluent condition `f` first: each reached fluent
    /// (and pattern) it unifies with.
    fn solve_holds(
        &mut self,
        f: &Term,
        rest: &[Goal],
        b: &mut Bindings,
        k: &mut dyn FnMut(&mut Self, &mut Bindings),
    ) {
        let f = b.resolve(f);
        let Some(key) = f.functor() else { return };
        let reached = self.reached;
        let candidates = reached.holds.get(&key).map_or(&[][..], |l| l);
        // Under semi-naive enumeration, the fluents from `new` on are the last
        // round's; a solution that has used none by its last fluent condition
        // takes only those there.
        let (new, open_new) = if self.semi_naive {
            (
                reached.new_from.get(&key).copied().unwrap_or(0),
                reached.open_new_from,
            )
        } else {
            (0, 0)
        };
        let only_new =
            self.semi_naive && !self.used_new && !rest.iter().any(|g| matches!(g, Goal::Holds(_)));
        let (from, open_from) = if only_new { (new, open_new) } else { (0, 0) };
        if !self.spend((candidates.len() - from.min(candidates.len())) as u64 + 1) {
            return;
        }
        let used_new = self.used_new;
        for (i, c) in candidates.iter().enumerate().skip(from) {
            let mark = b.mark();
            if b.unify(&f, c) {
                self.used_new = used_new || (self.semi_naive && i >= new);
                self.solve(rest, b, k);
            }
            b.undo(mark);
        }
        for (i, p) in reached.holds_open.iter().enumerate().skip(open_from) {
            let mark = b.mark();
            let p = rename(p, b);
            if b.unify(&f, &p) {
                self.used_new = used_new || (self.semi_naive && i >= open_new);
                self.solve(rest, b, k);
            }
            b.undo(mark);
        }
        self.used_new = used_new;
    }

    /// Calls `k` for each way the relaxed state satisfies `goals`.
    fn solve(
        &mut self,
        goals: &[Goal],
        b: &mut Bindings,
        k: &mut dyn FnMut(&mut Self, &mut Bindings),
    ) {
        let Some((first, rest)) = goals.split_first() else {
            if self.semi_naive && !self.used_new {
                return;
            }
            return k(self, b);
        };
        if self.out_of_work {
            return;
        }
        match first {
            Goal::Holds(f) => self.solve_holds(f, rest, b, k),
            Goal::NotHolds(f) => {
                let f = b.resolve(f);
                // An open one cannot be decided here: it may hold.
                if !f.is_ground() || self.reached.may_be_false(&f, b) {
                    self.solve(rest, b, k);
                }
            }
            Goal::Static(g) => {
                let g = match g {
                    StaticGoal::Atom(a, p) => StaticGoal::Atom(b.resolve(a), *p),
                    StaticGoal::Compare(op, l, r, p) => {
                        StaticGoal::Compare(*op, b.resolve(l), b.resolve(r), *p)
                    }
                };
                let open = match &g {
                    StaticGoal::Atom(a, false) => !a.is_ground(),
                    StaticGoal::Compare(_, l, r, _) => !(l.is_ground() && r.is_ground()),
                    StaticGoal::Atom(_, true) => false,
                };
                if open {
                    // Negation or comparison of unbound terms: undecided, so satisfiable
                    // (a `=` binds, as the planner's would).
                    if let StaticGoal::Compare(ec_logic::syntax::CmpOp::Eq, l, r, true) = &g {
                        let mark = b.mark();
                        if b.unify(l, r) {
                            self.solve(rest, b, k);
                        }
                        b.undo(mark);
                        return;
                    }
                    return self.solve(rest, b, k);
                }
                let mut steps = 0;
                let statics = &self.theory.statics;
                let mut solutions: Vec<Vec<(ec_logic::Var, Term)>> = Vec::new();
                let mut vars = Vec::new();
                if let StaticGoal::Atom(a, _) = &g {
                    a.for_each_var(&mut |v| {
                        if !vars.contains(&v) {
                            vars.push(v);
                        }
                    });
                }
                let r = statics.solve(
                    std::slice::from_ref(&g),
                    b,
                    StaticLimits::default(),
                    &mut steps,
                    &mut |b| {
                        solutions.push(
                            vars.iter()
                                .map(|&v| (v, b.resolve(&Term::Var(v))))
                                .collect(),
                        );
                        Flow::Continue
                    },
                );
                if !self.spend(steps + 1) {
                    return;
                }
                if r.is_err() {
                    // A proof the solver could not finish: undecided, so satisfiable.
                    return self.solve(rest, b, k);
                }
                for s in solutions {
                    let mark = b.mark();
                    if s.iter().all(|(v, t)| b.unify(&Term::Var(*v), t)) {
                        self.solve(rest, b, k);
                    }
                    b.undo(mark);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
