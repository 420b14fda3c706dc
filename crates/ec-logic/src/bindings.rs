//! Substitutions with a trail, so that a depth-first search can undo bindings when it
//! backtracks, and unification of run-time terms with stored clauses.
//!
//! Clauses are stored with their own variables numbered `0..n` ("local" variables). A
//! clause is used through an [`Env`], which maps its local variables to run-time terms;
//! [`Bindings::unify_pattern`] matches a stored term against a run-time term without
//! copying the stored term, and [`Bindings::instantiate`] copies it only once it matched.

use crate::term::{Args, Term, Var};

/// A position in a [`Bindings`] store's history, to undo to.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Mark {
    vars: usize,
    trail: usize,
}

/// Matches a stored term `pat` against a ground, fully resolved term `t`, setting `env`;
/// needs no variable store and allocates nothing. `false` if `t` is not an instance.
pub fn match_ground(pat: &Term, env: &mut Env, t: &Term) -> bool {
    match pat {
        Term::Var(v) => match env.get(*v) {
            Some(val) => val == t,
            None => {
                env.set(*v, t.clone());
                true
            }
        },
        Term::App(f, pargs) => match t {
            Term::App(g, targs) => {
                f == g
                    && pargs.len() == targs.len()
                    && pargs
                        .iter()
                        .zip(targs.iter())
                        .all(|(p, a)| match_ground(p, env, a))
            }
            _ => false,
        },
        atomic => atomic == t,
    }
}

/// [`Bindings::hash_resolved`] of a term that is not compound: `false` for a variable.
fn hash_atomic(t: &Term, state: &mut impl std::hash::Hasher) -> bool {
    match t {
        Term::Var(_) => false,
        Term::Sym(s) => {
            state.write_u8(1);
            std::hash::Hash::hash(s, state);
            true
        }
        Term::Int(i) => {
            state.write_u8(2);
            state.write_i64(*i);
            true
        }
        Term::Time(tp) => {
            state.write_u8(3);
            state.write_u32(tp.0);
            true
        }
        Term::App(..) => unreachable!("a compound term is hashed by hash_resolved"),
    }
}

/// The variable store: every run-time variable and what it is bound to.
#[derive(Clone, Debug, Default)]
pub struct Bindings {
    slots: Vec<Option<Term>>,
    trail: Vec<u32>,
}

/// Local variables an [`Env`] holds without allocating: clauses of the shipped domains
/// have at most this many (the planner makes one environment per clause it tries).
const ENV_INLINE: usize = 8;

/// The run-time values of one stored clause's local variables.
#[derive(Clone, Debug, Default)]
pub struct Env {
    slots: smallvec::SmallVec<[Option<Term>; ENV_INLINE]>,
}

impl Env {
    /// An environment for a clause with `n` local variables, all unset.
    #[inline]
    pub fn new(n: usize) -> Env {
        if n <= ENV_INLINE {
            // Written as one block of unset slots, not one slot at a time.
            const UNSET: [Option<Term>; ENV_INLINE] = [const { None }; ENV_INLINE];
            return Env {
                slots: smallvec::SmallVec::from_buf_and_len(UNSET, n),
            };
        }
        Env {
            slots: smallvec::smallvec![None; n],
        }
    }

    /// Clears the environment for reuse with a clause of `n` local variables.
    pub fn reset(&mut self, n: usize) {
        *self = Env::new(n);
    }

    /// The run-time value of local variable `v`, if set.
    #[inline]
    pub fn get(&self, v: Var) -> Option<&Term> {
        self.slots.get(v.0 as usize).and_then(Option::as_ref)
    }

    /// Sets local variable `v`.
    #[inline]
    pub fn set(&mut self, v: Var, t: Term) {
        self.slots[v.0 as usize] = Some(t);
    }
}

impl Bindings {
    /// An empty store.
    pub fn new() -> Bindings {
        Bindings::default()
    }

    /// An empty store with room for `n` variables and bindings.
    pub fn with_capacity(n: usize) -> Bindings {
        Bindings {
            slots: Vec::with_capacity(n),
            trail: Vec::with_capacity(n),
        }
    }

    /// Forgets every variable, keeping the memory for reuse.
    pub fn clear(&mut self) {
        self.slots.clear();
        self.trail.clear();
    }

    /// A new unbound variable.
    #[inline]
    pub fn fresh(&mut self) -> Term {
        let id = u32::try_from(self.slots.len()).expect("more than 2^32 variables");
        self.slots.push(None);
        Term::Var(Var(id))
    }

    /// The number of variables made so far.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether no variable was made yet.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The current position, to [`undo`](Self::undo) to later.
    #[inline]
    pub fn mark(&self) -> Mark {
        Mark {
            vars: self.slots.len(),
            trail: self.trail.len(),
        }
    }

    /// Undoes every binding and variable made since `mark`.
    #[inline]
    pub fn undo(&mut self, mark: Mark) {
        for &v in &self.trail[mark.trail..] {
            if let Some(slot) = self.slots.get_mut(v as usize) {
                *slot = None;
            }
        }
        self.trail.truncate(mark.trail);
        self.slots.truncate(mark.vars);
    }

    /// Follows variable bindings until an unbound variable or a non-variable.
    #[inline]
    pub fn deref<'a>(&'a self, mut t: &'a Term) -> &'a Term {
        while let Term::Var(v) = t {
            match &self.slots[v.0 as usize] {
                Some(next) => t = next,
                None => return t,
            }
        }
        t
    }

    #[inline]
    fn bind(&mut self, v: Var, t: Term) {
        self.slots[v.0 as usize] = Some(t);
        self.trail.push(v.0);
    }

    /// `t` followed through the bindings, as a term that stays valid while the store
    /// changes: `t` itself unless it is a variable, whose value is copied out into `slot`
    /// (for a compound term: one reference count). Only a variable's value lives in the
    /// store, so only it needs copying.
    #[inline]
    fn outside<'t>(&self, t: &'t Term, slot: &'t mut Option<Term>) -> &'t Term {
        match t {
            Term::Var(_) => slot.insert(self.deref(t).clone()),
            _ => t,
        }
    }

    /// Whether variable `v` occurs in `t` (under the current bindings).
    fn occurs(&self, v: Var, t: &Term) -> bool {
        match self.deref(t) {
            Term::Var(w) => *w == v,
            Term::App(_, args) => args.iter().any(|a| self.occurs(v, a)),
            _ => false,
        }
    }

    /// Unifies two run-time terms, with occurs check. On failure some bindings may have
    /// been made: undo to a mark taken before.
    pub fn unify(&mut self, a: &Term, b: &Term) -> bool {
        let (mut a_value, mut b_value) = (None, None);
        let a = self.outside(a, &mut a_value);
        let b = self.outside(b, &mut b_value);
        match (a, b) {
            (Term::Var(x), Term::Var(y)) if x == y => true,
            (Term::Var(x), other) | (other, Term::Var(x)) => {
                if self.occurs(*x, other) {
                    return false;
                }
                self.bind(*x, other.clone());
                true
            }
            (Term::App(f, xs), Term::App(g, ys)) => {
                f == g
                    && xs.len() == ys.len()
                    && xs.iter().zip(ys.iter()).all(|(x, y)| self.unify(x, y))
            }
            _ => a == b,
        }
    }

    /// Unifies a stored term `pat` (local variables, values in `env`) with the run-time
    /// term `t`, setting `env` and binding run-time variables as needed.
    pub fn unify_pattern(&mut self, pat: &Term, env: &mut Env, t: &Term) -> bool {
        match pat {
            Term::Var(v) => match env.get(*v) {
                Some(val) => self.unify(val, t),
                None => {
                    env.set(*v, t.clone());
                    true
                }
            },
            Term::App(f, pargs) => {
                let mut t_value = None;
                match self.outside(t, &mut t_value) {
                    Term::App(g, targs) => {
                        f == g
                            && pargs.len() == targs.len()
                            && pargs
                                .iter()
                                .zip(targs.iter())
                                .all(|(p, a)| self.unify_pattern(p, env, a))
                    }
                    Term::Var(x) => {
                        let inst = self.instantiate(pat, env);
                        if self.occurs(*x, &inst) {
                            return false;
                        }
                        self.bind(*x, inst);
                        true
                    }
                    _ => false,
                }
            }
            atomic => self.unify_atomic(atomic, t),
        }
    }

    /// [`Bindings::unify_pattern`] for a ground `pat` (a stored fact): no environment,
    /// and constant arguments matched in place rather than by a call each.
    pub fn unify_ground(&mut self, pat: &Term, t: &Term) -> bool {
        match pat {
            Term::App(f, pargs) => {
                let mut t_value = None;
                match self.outside(t, &mut t_value) {
                    Term::App(g, targs) => {
                        f == g
                            && pargs.len() == targs.len()
                            && pargs.iter().zip(targs.iter()).all(|(p, a)| match p {
                                Term::App(..) => self.unify_ground(p, a),
                                atomic => self.unify_atomic(atomic, a),
                            })
                    }
                    Term::Var(x) => {
                        // A ground term: no occurs check needed.
                        let x = *x;
                        self.bind(x, pat.clone());
                        true
                    }
                    _ => false,
                }
            }
            atomic => self.unify_atomic(atomic, t),
        }
    }

    /// Unifies a constant, integer or time point with the run-time term `t`.
    #[inline]
    fn unify_atomic(&mut self, atomic: &Term, t: &Term) -> bool {
        match self.deref(t) {
            Term::Var(x) => {
                let x = *x;
                self.bind(x, atomic.clone());
                true
            }
            other => other == atomic,
        }
    }

    /// Copies the stored term `pat` into run-time form, making a fresh variable for each
    /// local variable not yet set in `env`.
    pub fn instantiate(&mut self, pat: &Term, env: &mut Env) -> Term {
        match pat {
            Term::Var(v) => match env.get(*v) {
                Some(t) => t.clone(),
                None => {
                    let fresh = self.fresh();
                    env.set(*v, fresh.clone());
                    fresh
                }
            },
            Term::App(f, args) => {
                if pat.is_ground() {
                    return pat.clone();
                }
                let args: Args = args.iter().map(|a| self.instantiate(a, env)).collect();
                Term::App(*f, args)
            }
            atomic => atomic.clone(),
        }
    }

    /// The stored term `pat` with `env`'s values, resolved — if that is ground (every
    /// local variable set to a term that is ground under these bindings); allocates only
    /// the compound terms it builds.
    pub fn ground_instance(&self, pat: &Term, env: &Env) -> Option<Term> {
        fn build(b: &Bindings, pat: &Term, env: &Env) -> Term {
            match pat {
                Term::Var(v) => b.resolve(env.get(*v).expect("a set variable")),
                Term::App(f, args) if !pat.is_ground() => {
                    Term::App(*f, args.iter().map(|a| build(b, a, env)).collect())
                }
                other => other.clone(),
            }
        }
        self.is_ground_instance(pat, env)
            .then(|| build(self, pat, env))
    }

    /// Whether the stored term `pat` with `env`'s values is ground under these bindings
    /// (every local variable set, to a term ground here).
    pub fn is_ground_instance(&self, pat: &Term, env: &Env) -> bool {
        match pat {
            Term::Var(v) => env.get(*v).is_some_and(|t| self.is_ground(t)),
            Term::App(_, args) => args.iter().all(|a| self.is_ground_instance(a, env)),
            _ => true,
        }
    }

    /// Calls `f` on every variable of `t` left unbound under these bindings (once per
    /// occurrence), without resolving `t`.
    pub fn for_each_unbound(&self, t: &Term, f: &mut impl FnMut(Var)) {
        match self.deref(t) {
            Term::Var(v) => f(*v),
            Term::App(_, args) => args.iter().for_each(|a| self.for_each_unbound(a, f)),
            _ => {}
        }
    }

    /// The term with every bound variable replaced by its value.
    pub fn resolve(&self, t: &Term) -> Term {
        match self.deref(t) {
            Term::App(f, args) => {
                if args
                    .iter()
                    .all(|a| matches!(a, Term::Sym(_) | Term::Int(_) | Term::Time(_)))
                {
                    return Term::App(*f, args.clone());
                }
                Term::App(*f, args.iter().map(|a| self.resolve(a)).collect())
            }
            other => other.clone(),
        }
    }

    /// Whether `t` is ground under the current bindings.
    pub fn is_ground(&self, t: &Term) -> bool {
        match self.deref(t) {
            Term::Var(_) => false,
            Term::App(_, args) => args.iter().all(|a| self.is_ground(a)),
            _ => true,
        }
    }

    /// Feeds `t` as resolved under these bindings to `state` — the same input for a term
    /// and for its [`Bindings::resolve`]d form — without resolving it; `false` (and
    /// something fed) if it has an unbound variable.
    pub fn hash_resolved(&self, t: &Term, state: &mut impl std::hash::Hasher) -> bool {
        match self.deref(t) {
            Term::App(f, args) => {
                state.write_u8(4);
                std::hash::Hash::hash(f, state);
                state.write_usize(args.len());
                // Constant arguments in place, compound ones by a call.
                args.iter().all(|a| match self.deref(a) {
                    Term::App(..) => self.hash_resolved(a, state),
                    other => hash_atomic(other, state),
                })
            }
            other => hash_atomic(other, state),
        }
    }

    /// Whether the variable-free term `resolved` is `t` resolved under these bindings.
    pub fn is_resolved_form(&self, resolved: &Term, t: &Term) -> bool {
        match (resolved, self.deref(t)) {
            (Term::App(f, xs), Term::App(g, ys)) => {
                f == g
                    && xs.len() == ys.len()
                    && xs.iter().zip(ys.iter()).all(|(x, y)| match x {
                        Term::App(..) => self.is_resolved_form(x, y),
                        Term::Var(_) => false,
                        atomic => self.deref(y) == atomic,
                    })
            }
            (Term::Var(_), _) => false,
            (x, y) => x == y,
        }
    }
}
