//! Trying one alternative of a goal: the bindings, events, orderings and links it adds,
//! and the goals it leaves to prove.

use super::*;

impl<'a> Search<'a> {
    /// Tries alternative `i` of the goal in `cell`. On success, the goals it adds are in
    /// `pending`, in order, and the list they go in front of is returned.
    pub(super) fn apply(&mut self, cell: &Cell, alts: &Alts, i: usize) -> Option<Goals> {
        let rest = cell.next;
        match (&cell.goal, alts) {
            (
                Goal::HoldsAt {
                    fluent,
                    time,
                    positive,
                },
                Alts::Holds { start, .. },
            ) => {
                let t = self.time(*time)?;
                let alt = self.holds_alts[*start as usize + i];
                self.holds_alt(fluent, t, *positive, alt, rest)
            }
            (
                Goal::Happens {
                    action,
                    start,
                    end,
                    parent,
                },
                _,
            ) => self
                .happens(action, (*start, *end), *parent)
                .then_some(rest),
            (Goal::Before(a, b), _) => {
                let (a, b) = (self.time(*a)?, self.time(*b)?);
                self.residue.add_before(a, b).then_some(rest)
            }
            (
                Goal::Protect {
                    from,
                    fluent,
                    to,
                    positive,
                },
                _,
            ) => {
                let (from, to) = (self.time(*from)?, self.time(*to)?);
                let l = self.residue.add_link(Link {
                    from,
                    fluent: fluent.clone(),
                    to,
                    positive: *positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::CheckLink(l));
                Some(rest)
            }
            (Goal::Static(g), alts) => self.static_goal(g, alts, i).then_some(rest),
            (Goal::Preconditions(e, skip), _) => {
                self.preconditions(*e, *skip);
                Some(rest)
            }
            (Goal::CheckEvent(e), _) => {
                self.check_event(*e);
                Some(rest)
            }
            (Goal::CheckLink(l), _) => {
                self.check_link(*l);
                Some(rest)
            }
            (Goal::Resolve(..), Alts::One) => Some(rest),
            (Goal::Resolve(e, l), &Alts::Orders { demote, .. }) => {
                let at = self.residue.events[*e as usize].end;
                let link = &self.residue.links[*l as usize];
                let (from, to) = (link.from, link.to);
                let ok = if demote && i == 0 {
                    self.residue.add_before(at, from)
                } else {
                    self.residue.add_before(to, at)
                };
                ok.then_some(rest)
            }
            (Goal::Refine(e), Alts::Axioms(ids)) => self.refine(*e, ids[i], rest),
            (Goal::LoopCheck(e, guards), _) => self.loop_check(*e, guards).then_some(rest),
            _ => None,
        }
    }

    /// `Happens(A, T1, T2)` of a definition: a new sub-event, a primitive one checked
    /// for its preconditions (or the primitive already at its time point, if it is the
    /// same), a compound one to be decomposed.
    fn happens(
        &mut self,
        action: &Term,
        (start, end): (TimeArg, TimeArg),
        parent: Option<EventId>,
    ) -> bool {
        let Some(s) = self.time(start) else {
            return false;
        };
        let Some(e) = self.time(end) else {
            return false;
        };
        let Some(kind) = self.theory.action_kind(self.bindings.deref(action)) else {
            return false;
        };
        if kind == ActionKind::Primitive {
            if let Some(existing) = self.residue.primitive_at(s) {
                let other = self.residue.events[existing as usize].action.clone();
                return self.bindings.unify(&other, action);
            }
            let Some(id) = self.add_event(action.clone(), s, s, kind, parent, false) else {
                return false;
            };
            self.pending.push(Goal::Preconditions(id, None));
            self.pending.push(Goal::CheckEvent(id));
        } else {
            if !self.residue.add_before(s, e) {
                return false;
            }
            let Some(id) = self.add_event(action.clone(), s, e, kind, parent, false) else {
                return false;
            };
            self.pending.push(Goal::CheckEvent(id));
            self.pending.push(Goal::Refine(id));
        }
        true
    }

    /// A static atom (solution `i` of `alts`), a negated one (not provable), or a
    /// comparison.
    fn static_goal(&mut self, g: &StaticGoal, alts: &Alts, i: usize) -> bool {
        match (g, alts) {
            (StaticGoal::Atom(_, true), &Alts::Solutions { start, vars, .. }) => {
                let (start, n) = (start as usize, vars as usize);
                let values = start + n + i * n;
                (0..n).all(|k| {
                    let (v, val) = (&self.solutions[start + k], &self.solutions[values + k]);
                    self.bindings.unify(v, val)
                })
            }
            (StaticGoal::Atom(atom, false), _) => {
                let mut steps = 0;
                let goal = [StaticGoal::Atom(atom.clone(), true)];
                let provable = self.theory.statics.provable(
                    &goal,
                    &mut self.bindings,
                    StaticLimits::default(),
                    &mut steps,
                );
                self.stats.resolution_steps += steps;
                provable == Ok(false)
            }
            (StaticGoal::Compare(op, l, r, positive), _) => {
                let mark = self.bindings.mark();
                let Ok(holds) = ec_logic::statics::compare(*op, l, r, &mut self.bindings) else {
                    return false;
                };
                if !*positive {
                    // `not X = Y` keeps no binding.
                    self.bindings.undo(mark);
                }
                holds == *positive
            }
            _ => false,
        }
    }

    /// The bodies of every `Initiates` axiom of event `e`'s action (but `skip`, the one
    /// already being proved), as goals at its time point.
    fn preconditions(&mut self, e: EventId, skip: Option<usize>) {
        let theory = self.theory;
        let start = self.residue.events[e as usize].start;
        for &ax_id in theory.effects_of(&self.residue.events[e as usize].action) {
            let ax = &theory.effects[ax_id];
            if ax.kind != EffectKind::Initiates || Some(ax_id) == skip {
                continue;
            }
            let mut env = Env::new(ax.nvars);
            env.set(ax.time, Term::Time(start));
            let mark = self.bindings.mark();
            let action = &self.residue.events[e as usize].action;
            if !self.bindings.unify_pattern(&ax.action, &mut env, action) {
                // The axiom is about other instances of the action.
                self.bindings.undo(mark);
                continue;
            }
            let fluent = self.bindings.instantiate(&ax.fluent, &mut env);
            self.residue.add_instance(e, ax_id, fluent);
            self.body_goals(&ax.body, &mut env, None);
        }
        self.residue.set_supported(e);
    }

    /// The loop check of compound event `e` with its `guards`: refused when an ancestor
    /// has the same action and guards; else its key is recorded.
    fn loop_check(&mut self, e: EventId, guards: &[Term]) -> bool {
        let ids = &mut self.term_ids;
        let ev = &self.residue.events[e as usize];
        let action = if ev.ground {
            KeyTerm::Ground(ev.term_id)
        } else {
            ids.key_term(&ev.action, &self.bindings)
        };
        let guards = guards
            .iter()
            .map(|g| ids.key_term(g, &self.bindings))
            .collect();
        let key = (action, guards);
        if self.residue.ancestor_has_loop_key(e, &key) {
            self.stats.loop_cuts += 1;
            return false;
        }
        self.residue.set_loop_key(e, key);
        true
    }

    pub(super) fn add_event(
        &mut self,
        action: Term,
        start: TimePoint,
        end: TimePoint,
        kind: ActionKind,
        parent: Option<EventId>,
        abduced: bool,
    ) -> Option<EventId> {
        if self.residue.events.len() >= self.config.max_events {
            self.hit_events = true;
            return None;
        }
        self.residue
            .add_event(Event::new(action, (start, end), kind, parent, abduced))
    }

    pub(super) fn holds_alt(
        &mut self,
        fluent: &Term,
        t: TimePoint,
        positive: bool,
        alt: HoldsAlt,
        rest: Goals,
    ) -> Option<Goals> {
        match alt {
            HoldsAlt::Initially(i) => {
                if positive && !self.bindings.unify(fluent, &self.initially[i]) {
                    return None;
                }
                if t == TimePoint::START {
                    return Some(rest);
                }
                let l = self.residue.add_link(Link {
                    from: TimePoint::START,
                    fluent: fluent.clone(),
                    to: t,
                    positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::CheckLink(l));
                Some(rest)
            }
            HoldsAlt::Reuse(e, ax_id) => {
                let ax = &self.theory.effects[ax_id];
                let ev = &self.residue.events[e as usize];
                let (ev_start, ev_end) = (ev.start, ev.end);
                let mut env = Env::new(ax.nvars);
                env.set(ax.time, Term::Time(ev_start));
                if !self
                    .bindings
                    .unify_pattern(&ax.action, &mut env, &ev.action)
                    || !self.bindings.unify_pattern(&ax.fluent, &mut env, fluent)
                {
                    return None;
                }
                if !self.residue.add_before(ev_end, t) {
                    return None;
                }
                // The event's preconditions for this axiom are proved (and protected)
                // already: do not prove them again. When the fluent's variables are not
                // all in the action (`Heading(H2)` of `Turn(N, LR, R)`), the proof bound
                // them: the fluent must be the instance it recorded.
                let proved = self.residue.supported(e)
                    && (self.determined[ax_id]
                        || match self.residue.instance(e, ax_id).cloned() {
                            Some(f) => {
                                if !self.bindings.unify(&f, fluent) {
                                    return None;
                                }
                                true
                            }
                            None => false,
                        });
                if !proved {
                    self.body_goals(&ax.body, &mut env, None);
                }
                let l = self.residue.add_link(Link {
                    from: ev_end,
                    fluent: fluent.clone(),
                    to: t,
                    positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::CheckLink(l));
                Some(rest)
            }
            HoldsAlt::New(ax_id) => {
                // Listed below the bound only (see `alternatives`), and tried in the state
                // they were listed in.
                debug_assert!(self.residue.abduced() < self.bound);
                let ax = &self.theory.effects[ax_id];
                let mut env = Env::new(ax.nvars);
                let action = self.bindings.instantiate(&ax.action, &mut env);
                if !self.bindings.unify_pattern(&ax.fluent, &mut env, fluent) {
                    return None;
                }
                let kind = self.theory.action_kind(&action)?;
                let start = self.residue.new_time();
                let end = match kind {
                    ActionKind::Primitive => start,
                    ActionKind::Compound => self.residue.new_time(),
                };
                if (kind == ActionKind::Compound && !self.residue.add_before(start, end))
                    || !self.residue.add_before(end, t)
                {
                    return None;
                }
                // The event keeps the instantiated action, whose variables the body binds.
                let e = self.add_event(action, start, end, kind, None, true)?;
                self.residue.set_supported(e);
                env.set(ax.time, Term::Time(start));
                self.body_goals(&ax.body, &mut env, None);
                let l = self.residue.add_link(Link {
                    from: end,
                    fluent: fluent.clone(),
                    to: t,
                    positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::Preconditions(e, Some(ax_id)));
                self.pending.push(Goal::CheckEvent(e));
                self.pending.push(Goal::CheckLink(l));
                self.stats.abduced_events += 1;
                Some(rest)
            }
        }
    }
}
