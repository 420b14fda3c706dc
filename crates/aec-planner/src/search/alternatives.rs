//! The alternatives of a goal: for a `HoldsAt` goal the events that may establish it
//! (reused, initial, abduced), for a static atom its solutions, for a compound event its
//! definitions, for a threat the orderings that resolve it.

use super::*;
use smallvec::SmallVec;
use std::borrow::Cow;

/// Up to this many events, a `HoldsAt` goal's reuse alternatives are listed at once (see
/// [`Search::holds_alternatives`]).
const SCAN_AT_ONCE: usize = 64;

/// What the alternatives of one `HoldsAt` goal are listed for.
struct HoldsQuery<'q> {
    fluent: Cow<'q, Term>,
    positive: bool,
    /// The goal's time point, if it has one yet.
    time: Option<TimePoint>,
    functor: Functor,
    /// The fluent's number among the ground terms, when it is ground under the bindings.
    ground: Option<u32>,
}

impl<'a> Search<'a> {
    pub(super) fn alternatives(&mut self, goal: &Goal) -> Alts<'a> {
        match goal {
            Goal::HoldsAt {
                fluent,
                time,
                positive,
            } => self.holds_alternatives(fluent, *time, *positive),
            Goal::Static(static_goal @ StaticGoal::Atom(atom, true)) => {
                self.static_solutions(static_goal, atom)
            }
            Goal::Refine(e) => Alts::Axioms(
                self.theory
                    .decompositions_of(&self.residue.events[*e as usize].action),
            ),
            Goal::Resolve(e, l) => {
                if !self.threat(*e, *l).is_threat() {
                    Alts::One
                } else {
                    // An ordering that would make a cycle is not listed.
                    let at = self.residue.events[*e as usize].end;
                    let link = &self.residue.links[*l as usize];
                    Alts::Orders {
                        demote: self.residue.can_order(at, link.from),
                        promote: self.residue.can_order(link.to, at),
                    }
                }
            }
            _ => Alts::One,
        }
    }

    /// Whether the goal in `cell` has an alternative `i`, listing more of a `HoldsAt`
    /// goal's alternatives until it has or all are listed. (Listed before an
    /// alternative's mark is taken, they are kept when the search backtracks to it.)
    #[inline]
    pub(super) fn alt_exists(&mut self, cell: Goals, alts: &mut Alts, i: usize) -> bool {
        if let Alts::Holds { len, unscanned, .. } = alts
            && *len as usize <= i
            && *unscanned > 0
        {
            self.list_more(cell, alts, i);
        }
        i < alts.len()
    }

    /// [`Self::alt_exists`] when more alternatives are to be listed.
    #[inline(never)]
    fn list_more(&mut self, cell: Goals, alts: &mut Alts, i: usize) {
        let Alts::Holds {
            start,
            len,
            unscanned,
        } = alts
        else {
            return;
        };
        let cells = std::mem::take(&mut self.cells);
        if let Goal::HoldsAt {
            fluent,
            time,
            positive,
        } = &cells[cell as usize].goal
        {
            let want = *start as usize + i + 1;
            self.more_holds_alternatives(fluent, *time, *positive, want, unscanned);
        }
        self.cells = cells;
        *len = (self.holds_alts.len() - *start as usize) as u32;
    }

    /// A `HoldsAt` goal's alternatives, in order: the events already in the plan that may
    /// establish it (most recent first), the initial state, new events. Where every
    /// event is to be scanned for reuse (a fluent with open variables) and there are
    /// more than [`SCAN_AT_ONCE`], they are listed as far as the first one, the rest when
    /// the search asks for them ([`Self::more_holds_alternatives`]).
    fn holds_alternatives(&mut self, fluent: &Term, time: TimeArg, positive: bool) -> Alts<'a> {
        let first = self.holds_alts.len();
        let mut unscanned = 0;
        let goal_time = self.time_now(time);
        let (q, axioms) = self.holds_query(fluent, goal_time, positive);
        let mut alts = std::mem::take(&mut self.holds_alts);
        if !self.out_of_reach(&q) {
            if self.indexed_reuse(&q, &axioms, &mut alts) {
                self.initial_alternative(&q, &mut alts);
                self.new_events(&axioms, &mut alts);
            } else {
                // Whether new events are cut at the depth bound is known now, as if they
                // were listed (the round is to be tried again deeper even when the search
                // leaves before it lists them).
                let listed = alts.len();
                self.new_events(&axioms, &mut alts);
                alts.truncate(listed);
                unscanned = self.residue.events.len() as u32;
                // A small residue is scanned at once: listing on demand pays off only
                // where a scan is long.
                let want = if unscanned as usize <= SCAN_AT_ONCE {
                    usize::MAX
                } else {
                    listed + 1
                };
                self.scan_reuse(&q, &axioms, &mut alts, want, &mut unscanned);
            }
        }
        self.holds_alts = alts;
        Alts::Holds {
            start: first as u32,
            len: (self.holds_alts.len() - first) as u32,
            unscanned,
        }
    }

    /// Lists more of a `HoldsAt` goal's alternatives ([`Self::holds_alternatives`]),
    /// until `holds_alts` holds `want` entries or all are listed: the scan for reuse goes
    /// on from event `unscanned - 1` down. The search is where it was when the goal was
    /// listed (the goal's choice point undoes what came after), so the list is the one
    /// listing them all at once would make.
    pub(super) fn more_holds_alternatives(
        &mut self,
        fluent: &Term,
        time: TimeArg,
        positive: bool,
        want: usize,
        unscanned: &mut u32,
    ) {
        let goal_time = self.time_now(time);
        let (q, axioms) = self.holds_query(fluent, goal_time, positive);
        let mut alts = std::mem::take(&mut self.holds_alts);
        self.scan_reuse(&q, &axioms, &mut alts, want, unscanned);
        self.holds_alts = alts;
    }

    /// A `HoldsAt` goal's query, and the effect axioms that may establish it.
    fn holds_query<'q>(
        &mut self,
        fluent: &'q Term,
        goal_time: Option<TimePoint>,
        positive: bool,
    ) -> (HoldsQuery<'q>, Rc<[usize]>) {
        // The goal is not in `self` (see `round`): a bound variable's value, which lives
        // in the bindings, is copied out.
        let fluent = match fluent {
            Term::Var(_) => Cow::Owned(self.bindings.deref(fluent).clone()),
            f => Cow::Borrowed(f),
        };
        let axioms = if goal_time == Some(TimePoint::START) {
            Rc::from(Vec::new())
        } else {
            self.establishers(&fluent, positive)
        };
        let q = HoldsQuery {
            functor: fluent.functor(),
            ground: self.term_ids.id(&fluent, &self.bindings),
            fluent,
            positive,
            time: goal_time,
        };
        (q, axioms)
    }

    /// Whether no plan within the depth bound can make `q`'s fluent hold at its time
    /// ([`Config::reachability_bound`]): its layer counts the primitives it needs before
    /// that time, and the events ordered at or after the time are not among them. The
    /// round is cut there when a deeper bound could allow it.
    fn out_of_reach(&mut self, q: &HoldsQuery) -> bool {
        let (Some(layers), true, Some(id), Some(t)) = (&self.layers, q.positive, q.ground, q.time)
        else {
            return false;
        };
        let i = id as usize;
        if self.layer_of.len() <= i {
            self.layer_of.resize(i + 1, NOT_ASKED);
        }
        if self.layer_of[i] == NOT_ASKED {
            self.layer_of[i] = layers.of(&self.term_ids.terms[i]).unwrap_or(UNREACHED);
        }
        let layer = self.layer_of[i];
        if layer == UNREACHED {
            return true;
        }
        let events = &self.residue.events;
        let mut needed = layer as usize;
        if needed + events.len() > self.bound && t != END {
            self.work += events.len() as u64;
            needed += events
                .iter()
                .filter(|ev| ev.end == t || self.residue.precedes(t, ev.end))
                .count();
        }
        if needed > self.bound {
            self.hit_depth = true;
            return true;
        }
        false
    }

    /// The action each of `axioms` is about.
    fn by_action(&self, axioms: &[usize]) -> SmallVec<[(usize, Functor); 4]> {
        axioms
            .iter()
            .map(|&ax| (ax, self.theory.effects[ax].action.functor()))
            .collect()
    }

    /// The events of the plan that may establish `q`'s ground fluent by one of `axioms`,
    /// most recent first (it is the likeliest not to be clipped before the goal's time),
    /// found by the residue's index ([`Residue::events_touching`]); `false`, listing
    /// nothing, for a fluent with open variables or none. Reuse adds no event, so the
    /// order among these alternatives does not change a plan's length.
    fn indexed_reuse(
        &mut self,
        q: &HoldsQuery,
        axioms: &[usize],
        alts: &mut Vec<HoldsAlt>,
    ) -> bool {
        let name = name_bit(&q.fluent);
        let mut candidates = std::mem::take(&mut self.candidates);
        let indexed = q.ground.is_some_and(|id| {
            self.residue
                .events_touching(q.positive, id, name, &mut candidates)
        });
        if indexed {
            let by_action = self.by_action(axioms);
            self.work += candidates.len() as u64;
            for &e in candidates.iter().rev() {
                self.reusable_event(q, name, &by_action, e, alts);
            }
        }
        self.candidates = candidates;
        indexed
    }

    /// [`Self::indexed_reuse`] by a scan of the events, from event `unscanned - 1` down,
    /// until `alts` holds `want` alternatives; when the scan ends (`unscanned` 0), the
    /// initial state's and new events' alternatives follow.
    fn scan_reuse(
        &mut self,
        q: &HoldsQuery,
        axioms: &[usize],
        alts: &mut Vec<HoldsAlt>,
        want: usize,
        unscanned: &mut u32,
    ) {
        let name = name_bit(&q.fluent);
        let by_action = self.by_action(axioms);
        let from = *unscanned;
        while *unscanned > 0 && alts.len() < want {
            *unscanned -= 1;
            self.reusable_event(q, name, &by_action, *unscanned, alts);
        }
        self.work += u64::from(from - *unscanned);
        if *unscanned == 0 {
            self.initial_alternative(q, alts);
            self.new_events(axioms, alts);
        }
    }

    /// One event of the scan for reuse ([`Self::indexed_reuse`]): event `e`'s
    /// alternatives for `q`, whose fluent's name bit is `name`.
    fn reusable_event(
        &self,
        q: &HoldsQuery,
        name: u64,
        by_action: &[(usize, Functor)],
        e: EventId,
        alts: &mut Vec<HoldsAlt>,
    ) {
        let ev = &self.residue.events[e as usize];
        if !ev.may_touch_name(q.positive, name) {
            // A ground event with no effect on fluents of that name.
            return;
        }
        if let Some(id) = q.ground
            && !ev.may_touch(q.positive, id, name)
        {
            // A ground event whose effects do not include the fluent.
            return;
        }
        if let Some(t) = q.time {
            // An event ordered after the goal's time cannot be ordered before it (the
            // alternative would fail at its ordering, binding nothing).
            if t == ev.end || t == ev.start || self.residue.precedes(t, ev.end) {
                return;
            }
        }
        // A ground event's effects are known: skip it unless one may match.
        if let Some(fx) = ev.effects.as_ref().filter(|fx| !fx.open_for(q.functor)) {
            let (list, ids) = if q.positive {
                (&fx.initiates, &fx.initiates_ids)
            } else {
                (&fx.terminates, &fx.terminates_ids)
            };
            let may_match = match q.ground {
                Some(id) => ids.contains(&id),
                None => list.iter().any(|f| f.functor() == q.functor),
            };
            if !may_match {
                return;
            }
        }
        let action = self.bindings.deref(&ev.action).functor();
        for &(ax, about) in by_action {
            if about == action {
                alts.push(HoldsAlt::Reuse(e, ax));
            }
        }
    }

    /// The initial state's alternatives: each initial fluent that may be `q`'s fluent;
    /// for `not F`, the closed world's (no initial fluent unifies).
    fn initial_alternative(&mut self, q: &HoldsQuery, alts: &mut Vec<HoldsAlt>) {
        if q.positive {
            for (i, f) in self.initially.iter().enumerate() {
                // A ground fluent is only itself (initial fluents are ground as a rule; one
                // that is not is tried by unification).
                let may_be = if q.ground.is_some() && f.is_ground() {
                    self.bindings.is_resolved_form(f, &q.fluent)
                } else {
                    f.functor() == q.functor || matches!(*q.fluent, Term::Var(_))
                };
                if may_be {
                    alts.push(HoldsAlt::Initially(i));
                }
            }
        } else {
            let m = self.bindings.mark();
            let any = self.initially.iter().any(|f| {
                let u = self.bindings.unify(&q.fluent, f);
                self.bindings.undo(m);
                u
            });
            if !any {
                alts.push(HoldsAlt::Initially(usize::MAX));
            }
        }
    }

    /// A new event for each of `axioms` whose action the configuration lets the search
    /// abduce. At the depth bound no event can be abduced: the round is cut there (it is
    /// to be tried again deeper), and the alternatives are not listed.
    fn new_events(&mut self, axioms: &[usize], alts: &mut Vec<HoldsAlt>) {
        let wanted = match self.config.abduce {
            Abduce::Any => None,
            Abduce::Primitives => Some(ActionKind::Primitive),
            Abduce::Compounds => Some(ActionKind::Compound),
        };
        let at_bound = self.residue.abduced() >= self.bound;
        for &ax in axioms {
            let action = &self.theory.effects[ax].action;
            if wanted.is_none_or(|k| self.theory.action_kind(action) == Some(k)) {
                if at_bound {
                    self.hit_depth = true;
                } else {
                    alts.push(HoldsAlt::New(ax));
                }
            }
        }
    }

    /// A static atom's solutions: its open variables, then their values for each
    /// solution (the proof follows the atom's bindings).
    fn static_solutions(&mut self, static_goal: &StaticGoal, atom: &Term) -> Alts<'a> {
        let start = self.solutions.len();
        let mut out = std::mem::take(&mut self.solutions);
        self.bindings.for_each_unbound(atom, &mut |v| {
            let t = Term::Var(v);
            if !out[start..].contains(&t) {
                out.push(t);
            }
        });
        let vars = out.len() - start;
        if vars == 0
            && let Some(holds) = self
                .theory
                .statics
                .ground_on_demand_goal(atom, &self.bindings)
        {
            // A ground atom of a fact source: looked up, one step as its proof.
            self.solutions = out;
            self.stats.resolution_steps += 1;
            self.work += 1;
            return Alts::Solutions {
                start: start as u32,
                vars: 0,
                count: u32::from(holds),
            };
        }
        let mut count = 0u32;
        let mut steps = 0;
        let r = self.theory.statics.solve(
            std::slice::from_ref(static_goal),
            &mut self.bindings,
            StaticLimits::default(),
            &mut steps,
            &mut |b| {
                for k in start..start + vars {
                    let value = b.resolve(&out[k]);
                    out.push(value);
                }
                count += 1;
                Flow::Continue
            },
        );
        self.solutions = out;
        self.stats.resolution_steps += steps;
        self.work += steps;
        if r.is_err() {
            count = 0;
        }
        Alts::Solutions {
            start: start as u32,
            vars: vars as u32,
            count,
        }
    }
}
