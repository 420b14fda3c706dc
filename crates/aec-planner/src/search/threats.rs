//! Threats to protected links: whether an event may clip (or declip) a link's fluent
//! inside its interval, settled at once where ground terms and their numbers allow,
//! left for later where variables are open.

use super::*;

impl<'a> Search<'a> {
    /// Caches event `e`'s action in resolved form once it is ground.
    pub(super) fn ground_event(&mut self, e: EventId) -> bool {
        let ev = &self.residue.events[e as usize];
        if ev.ground {
            return true;
        }
        let Some(id) = self.term_ids.id(&ev.action, &self.bindings) else {
            return false;
        };
        let effects = match self.effects_memo.get(&id) {
            Some(fx) => fx.clone(),
            None => {
                let a = self.term_ids.terms[id as usize].clone();
                let fx = Rc::new(self.ground_effects(&a));
                self.effects_memo.insert(id, fx.clone());
                fx
            }
        };
        self.residue.set_ground_action(e, id, effects);
        true
    }

    /// The number of a ground, resolved term (the same for equal terms).
    pub(super) fn term_id(&mut self, t: &Term) -> u32 {
        self.term_ids.id(t, &self.bindings).expect("a ground term")
    }

    /// The fluents a ground action terminates and initiates, whatever the state: effect
    /// axioms whose static conditions hold (fluent conditions are assumed to hold, which
    /// errs on the side of seeing a threat).
    pub(super) fn ground_effects(&mut self, action: &Term) -> GroundEffects {
        let mut out = GroundEffects::default();
        let mut env = std::mem::take(&mut self.env);
        for &ax_id in self.theory.effects_of(action) {
            let ax = &self.theory.effects[ax_id];
            if !self.determined[ax_id] {
                out.open = true;
                out.open_functors.push(ax.fluent.functor());
                out.open_names |= name_bit(&ax.fluent);
                continue;
            }
            env.reset(ax.nvars);
            if !ec_logic::bindings::match_ground(&ax.action, &mut env, action) {
                continue;
            }
            let mark = self.bindings.mark();
            if self.statics_hold(&ax.body, &mut env) {
                let f = self.bindings.instantiate(&ax.fluent, &mut env);
                let f = self.bindings.resolve(&f);
                let id = self.term_id(&f);
                match ax.kind {
                    EffectKind::Terminates => {
                        out.terminates.push(f);
                        out.terminates_ids.push(id);
                    }
                    EffectKind::Initiates => {
                        out.initiates.push(f);
                        out.initiates_ids.push(id);
                    }
                }
            }
            self.bindings.undo(mark);
        }
        self.env = env;
        out.masks = [id_mask(&out.terminates_ids), id_mask(&out.initiates_ids)];
        let names = |fs: &[Term]| fs.iter().fold(0, |m, f| m | name_bit(f));
        out.names = [names(&out.terminates), names(&out.initiates)];
        out
    }

    /// Caches link `l`'s fluent in resolved form once it is ground.
    pub(super) fn ground_link(&mut self, l: LinkId) -> bool {
        let link = &self.residue.links[l as usize];
        if link.ground {
            return true;
        }
        let Some(id) = self.term_ids.id(&link.fluent, &self.bindings) else {
            return false;
        };
        self.residue.set_ground_fluent(l, id);
        true
    }

    /// [`Self::check_pair`] of event `e` with every link, in order (a new event); a pair
    /// of a ground event whose effects on the link's fluent are known and a ground link is
    /// decided here. With its effects known, only the links they may touch are visited
    /// ([`Residue::links_touched`]): every other pair is no threat.
    pub(super) fn check_event(&mut self, e: EventId) {
        let ev = &self.residue.events[e as usize];
        if ev.kind == ActionKind::Compound && self.residue.is_refined(e) {
            return;
        }
        let at = ev.end;
        // The event's effects once it is ground, found at the first link it could affect
        // (as the pair checks would: grounding it proves its effects' conditions).
        let links = &self.residue.links;
        let Some(first) = links.iter().position(|l| at != l.from && at != l.to) else {
            return;
        };
        let fx = if self.ground_event(e) {
            self.residue.events[e as usize].effects.clone()
        } else {
            None
        };
        let mut candidates = std::mem::take(&mut self.candidates);
        if let Some(fx) = &fx
            && self.residue.links_touched(fx, &mut candidates)
        {
            self.work += candidates.len() as u64;
            for &l in &candidates {
                self.check_event_link(e, at, Some(fx), l);
            }
        } else {
            self.work += (self.residue.links.len() - first) as u64;
            for l in first as LinkId..self.residue.links.len() as LinkId {
                self.check_event_link(e, at, fx.as_deref(), l);
            }
        }
        self.candidates = candidates;
    }

    /// One pair of [`Self::check_event`]: event `e` ending at `at`, with effects `fx` if
    /// known, and link `l`.
    fn check_event_link(
        &mut self,
        e: EventId,
        at: TimePoint,
        fx: Option<&GroundEffects>,
        l: LinkId,
    ) {
        let link = &self.residue.links[l as usize];
        if at == link.from || at == link.to {
            return;
        }
        // A ground link the event's known effects do not touch, of a fluent it is not
        // open for: settled by the masks and the name bits.
        if let Some(fx) = fx
            && link.ground
            && !fx.may_touch(!link.positive, link.term_id)
            && fx.open_names & name_bit(&link.fluent) == 0
        {
            return;
        }
        // (A pair whose name bit only collides with an open name is settled by
        // `closed_threat`'s own mask test.)
        if fx.is_none_or(|fx| fx.open_for_term(&link.fluent)) {
            self.check_pair(e, l);
            return;
        }
        if self.ground_link(l) {
            self.check_ground_pair(e, l);
        } else {
            self.check_pair(e, l);
        }
    }

    /// [`Self::check_pair`] of every event with link `l`, in order (a new link), as
    /// [`Self::check_event`] does; with the link ground, only the events that may touch
    /// its fluent are visited ([`Residue::events_touching`]).
    pub(super) fn check_link(&mut self, l: LinkId) {
        // The link's grounding does not change during the scan (a pair check undoes the
        // bindings it makes), so it is found once.
        let ground = self.ground_link(l);
        let link = &self.residue.links[l as usize];
        let (id, positive) = (link.term_id, link.positive);
        let name = name_bit(&link.fluent);
        let mut candidates = std::mem::take(&mut self.candidates);
        if ground
            && self
                .residue
                .events_touching(!positive, id, name, &mut candidates)
        {
            self.work += candidates.len() as u64;
            for &e in &candidates {
                self.check_link_event(l, ground, name, e);
            }
        } else {
            self.work += self.residue.events.len() as u64;
            for e in 0..self.residue.events.len() as EventId {
                self.check_link_event(l, ground, name, e);
            }
        }
        self.candidates = candidates;
    }

    /// One pair of [`Self::check_link`]: link `l` (`ground` or not, its fluent's name bit
    /// `name`) and event `e`.
    fn check_link_event(&mut self, l: LinkId, ground: bool, name: u64, e: EventId) {
        let link = &self.residue.links[l as usize];
        let (from, to, id, positive) = (link.from, link.to, link.term_id, link.positive);
        let ev = &self.residue.events[e as usize];
        // A ground event whose known effects do not touch the ground link, and that is
        // not open for its fluent: settled by the masks alone (most pairs).
        if ground && !ev.may_touch(!positive, id, name) {
            return;
        }
        if ev.end == from
            || ev.end == to
            || ev.kind == ActionKind::Compound && self.residue.is_refined(e)
        {
            return;
        }
        let fluent = &link.fluent;
        if ground
            && ev.ground
            && ev
                .effects
                .as_ref()
                .is_some_and(|fx| !fx.open_for_term(fluent))
        {
            self.check_ground_pair(e, l);
        } else {
            self.check_pair(e, l);
        }
    }

    /// [`Self::check_pair`] for a ground event whose effects on the link's fluent are known
    /// and a ground link (neither ending where the other begins or ends, the event not a
    /// refined compound).
    pub(super) fn check_ground_pair(&mut self, e: EventId, l: LinkId) {
        if self.closed_threat(e, l) == Threat::Yes {
            self.pending.push(Goal::Resolve(e, l));
        }
    }

    /// [`Self::threat`] of a ground event whose effects on the link's fluent are known and
    /// a ground link: a threat when the event terminates (initiates) the link's fluent and
    /// is not ordered outside its interval.
    pub(super) fn closed_threat(&self, e: EventId, l: LinkId) -> Threat {
        let ev = &self.residue.events[e as usize];
        let link = &self.residue.links[l as usize];
        let effects = ev.effects.as_ref().expect("known effects");
        if !effects.may_touch(!link.positive, link.term_id) {
            return Threat::No;
        }
        let list = if link.positive {
            &effects.terminates_ids
        } else {
            &effects.initiates_ids
        };
        let (at, from, to) = (ev.end, link.from, link.to);
        if list.contains(&link.term_id)
            && !(self.residue.precedes(at, from) || self.residue.precedes(to, at))
        {
            Threat::Yes
        } else {
            Threat::No
        }
    }

    /// Checks event `e` against link `l`: a threat is to be resolved next (a pending
    /// goal), a possible one, or one not settled, is left for when the plan is otherwise
    /// complete.
    pub(super) fn check_pair(&mut self, e: EventId, l: LinkId) {
        match self.threat(e, l) {
            Threat::Yes => self.pending.push(Goal::Resolve(e, l)),
            Threat::Maybe | Threat::Unsettled => self.undecided.push((l, e)),
            Threat::No => {}
        }
    }

    /// Whether event `e` may clip (or declip) link `l` inside its interval.
    pub(super) fn threat(&mut self, e: EventId, l: LinkId) -> Threat {
        let ev = &self.residue.events[e as usize];
        if ev.kind == ActionKind::Compound && self.residue.is_refined(e) {
            return Threat::No;
        }
        let (at, from, to) = (
            ev.end,
            self.residue.links[l as usize].from,
            self.residue.links[l as usize].to,
        );
        if at == from || at == to {
            return Threat::No;
        }
        if self.ground_event(e) && self.ground_link(l) {
            return self.ground_threat(e, l);
        }
        self.general_threat(e, l)
    }

    /// [`Self::threat`] when both the action and the fluent are ground: one-sided matching,
    /// no allocation.
    pub(super) fn ground_threat(&mut self, e: EventId, l: LinkId) -> Threat {
        let ev = &self.residue.events[e as usize];
        let link = &self.residue.links[l as usize];
        if ev
            .effects
            .as_ref()
            .is_some_and(|fx| !fx.open_for_term(&link.fluent))
        {
            return self.closed_threat(e, l);
        }
        let key = (ev.term_id, link.term_id, link.positive);
        let (at, from, to) = (ev.end, link.from, link.to);
        let affects = match self.affects_memo.get(&key) {
            Some(&a) => a,
            None => {
                let terms = &self.term_ids.terms;
                let (action, fluent) = (
                    terms[ev.term_id as usize].clone(),
                    terms[link.term_id as usize].clone(),
                );
                let a = self.may_affect(&action, &fluent, link.positive);
                self.affects_memo.insert(key, a);
                a
            }
        };
        if affects && !(self.residue.precedes(at, from) || self.residue.precedes(to, at)) {
            Threat::Yes
        } else {
            Threat::No
        }
    }

    /// Whether the ground `action` may terminate (`positive`) or initiate the ground
    /// `fluent`: some effect axiom matches both and its static conditions hold.
    pub(super) fn may_affect(&mut self, action: &Term, fluent: &Term, positive: bool) -> bool {
        let wanted = if positive {
            EffectKind::Terminates
        } else {
            EffectKind::Initiates
        };
        let mut env = std::mem::take(&mut self.env);
        let mut result = false;
        for &ax_id in self.theory.effects_of(action) {
            let ax = &self.theory.effects[ax_id];
            if ax.kind != wanted
                || ax
                    .fluent
                    .functor()
                    .is_some_and(|f| Some(f) != fluent.functor())
            {
                continue;
            }
            env.reset(ax.nvars);
            if !(ec_logic::bindings::match_ground(&ax.action, &mut env, action)
                && ec_logic::bindings::match_ground(&ax.fluent, &mut env, fluent))
            {
                continue;
            }
            let mark = self.bindings.mark();
            let ok = self.statics_hold(&ax.body, &mut env);
            self.bindings.undo(mark);
            if ok {
                result = true;
                break;
            }
        }
        self.env = env;
        result
    }

    /// [`Self::threat`] with variables still unbound: a match that needs a binding is a
    /// possible threat (`Maybe`), decided later.
    pub(super) fn general_threat(&mut self, e: EventId, l: LinkId) -> Threat {
        // The event and the link are borrowed from the residue while the bindings change.
        let Search {
            theory,
            residue: r,
            bindings: b,
            env,
            stats,
            ..
        } = self;
        let (ev, link) = (&r.events[e as usize], &r.links[l as usize]);
        let (at, from, to) = (ev.end, link.from, link.to);
        if at == from || at == to {
            return Threat::No;
        }
        // An event ordered outside the interval is no threat whatever it does: that test
        // first, before matching its effects (the orderings only grow, the matching may
        // bind variables).
        if r.precedes(at, from) || r.precedes(to, at) {
            return Threat::No;
        }
        let (ev, link) = (&r.events[e as usize], &r.links[l as usize]);
        let wanted = if link.positive {
            EffectKind::Terminates
        } else {
            EffectKind::Initiates
        };
        let mut result = Threat::No;
        for &ax_id in theory.effects_of(&ev.action) {
            let ax = &theory.effects[ax_id];
            if ax.kind != wanted {
                continue;
            }
            let mark = b.mark();
            env.reset(ax.nvars);
            let matched = b.unify_pattern(&ax.action, env, &ev.action)
                && b.unify_pattern(&ax.fluent, env, &link.fluent);
            let bound_runtime = b.mark() != mark;
            let verdict = if !matched {
                Threat::No
            } else {
                match (statics_hold(theory, b, stats, &ax.body, env), bound_runtime) {
                    // Under the open variables: it may hold once they are bound.
                    (false, _) => Threat::Unsettled,
                    (true, true) => Threat::Maybe,
                    (true, false) => Threat::Yes,
                }
            };
            b.undo(mark);
            if verdict == Threat::Yes {
                result = Threat::Yes;
                break;
            }
            if verdict == Threat::Maybe || verdict == Threat::Unsettled && result == Threat::No {
                result = verdict;
            }
        }
        result
    }
}
