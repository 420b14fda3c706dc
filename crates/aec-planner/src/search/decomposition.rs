//! Decomposing a compound event by one of its definitions, the goals a clause body
//! becomes, and the effect axioms that may establish a fluent.

use super::*;

impl<'a> Search<'a> {
    pub(super) fn refine(
        &mut self,
        e: EventId,
        decomposition: usize,
        rest: Goals,
    ) -> Option<Goals> {
        let d = &self.theory.decompositions[decomposition];
        let ev = &self.residue.events[e as usize];
        let ev_start = ev.start;
        let mut env = Env::new(d.nvars);
        env.set(d.start, Term::Time(ev.start));
        env.set(d.end, Term::Time(ev.end));
        if !self.bindings.unify_pattern(&d.action, &mut env, &ev.action) {
            return None;
        }
        self.residue.set_refined(e);
        self.stats.refinements += 1;
        let first = self.pending.len();
        self.body_goals(&d.body, &mut env, Some(e));
        if self.config.loop_check {
            // The key is the action and its guards (HoldsAt at the start); check it as
            // soon as the guards are proved, before any sub-action is decomposed.
            let goals = &self.pending[first..];
            let guards: Vec<Term> = goals
                .iter()
                .filter_map(|g| match g {
                    Goal::HoldsAt { fluent, time, .. } if *time == TimeArg::Point(ev_start) => {
                        Some(fluent.clone())
                    }
                    _ => None,
                })
                .collect();
            let at = goals
                .iter()
                .position(|g| matches!(g, Goal::Happens { .. }))
                .unwrap_or(goals.len());
            self.pending.insert(first + at, Goal::LoopCheck(e, guards));
        }
        Some(rest)
    }

    /// A clause's time argument in run-time form.
    pub(super) fn time_arg(&mut self, t: &Term, env: &mut Env) -> TimeArg {
        TimeArg::of(&self.bindings.instantiate(t, env))
    }

    /// Adds to `pending` the run-time goals for a clause body; `parent` is the compound
    /// event being decomposed.
    ///
    /// Under [`Config::reachability_bound`] the body's static atoms that have an argument
    /// bound already come first (in the order written, the rest after them as written):
    /// their solutions bind the fluents of the conditions after them, which the bound can
    /// then judge, so the search regresses from the goal through ground fluents instead of
    /// walking forward from the initial state through open ones.
    pub(super) fn body_goals(&mut self, body: &[Literal], env: &mut Env, parent: Option<EventId>) {
        let first = self.pending.len();
        for lit in body {
            let g = match lit {
                Literal::HoldsAt {
                    fluent,
                    time,
                    positive,
                } => Goal::HoldsAt {
                    fluent: self.bindings.instantiate(fluent, env),
                    time: self.time_arg(time, env),
                    positive: *positive,
                },
                Literal::Happens { action, start, end } => Goal::Happens {
                    action: self.bindings.instantiate(action, env),
                    start: self.time_arg(start, env),
                    end: self.time_arg(end, env),
                    parent,
                },
                Literal::Before { earlier, later } => {
                    Goal::Before(self.time_arg(earlier, env), self.time_arg(later, env))
                }
                Literal::NotClipped { from, fluent, to } => Goal::Protect {
                    from: self.time_arg(from, env),
                    fluent: self.bindings.instantiate(fluent, env),
                    to: self.time_arg(to, env),
                    positive: true,
                },
                Literal::Static { .. } | Literal::Compare { .. } => {
                    Goal::Static(lit.to_static_goal(&mut self.bindings, env))
                }
            };
            self.pending.push(g);
        }
        if self.layers.is_some() {
            let b = &self.bindings;
            let generator = |g: &Goal| match g {
                Goal::Static(StaticGoal::Atom(atom, true)) => atom
                    .args()
                    .iter()
                    .any(|a| !matches!(b.deref(a), Term::Var(_))),
                _ => false,
            };
            // A stable sort: each part keeps the order written.
            self.pending[first..].sort_by_key(|g| !generator(g));
        }
    }

    /// The effect axioms that may initiate (`positive`) or terminate a fluent like
    /// `fluent`, in clause order; computed once per fluent functor.
    pub(super) fn establishers(&mut self, fluent: &Term, positive: bool) -> Rc<[usize]> {
        let key = (fluent.functor(), positive);
        if let Some(list) = self.establishers.get(&key) {
            return list.clone();
        }
        let list = if positive {
            self.theory.initiators_of(fluent)
        } else {
            self.theory.terminators_of(fluent)
        };
        let list: Rc<[usize]> = list.into();
        self.establishers.insert(key, list.clone());
        list
    }

    /// Whether the static and comparison literals of an effect axiom's body hold under
    /// `env`. Its fluent conditions are not looked at, and a failed proof counts as
    /// holding: both err on the side of seeing an effect (a threat). Callers undo the
    /// bindings.
    pub(super) fn statics_hold(&mut self, body: &[Literal], env: &mut Env) -> bool {
        statics_hold(self.theory, &mut self.bindings, &mut self.stats, body, env)
    }
}
