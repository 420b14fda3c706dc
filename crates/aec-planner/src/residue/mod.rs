//! The residue of an abductive proof: abduced events, the ordering between their time
//! points, and the protected links (`not Clipped` / `not Declipped` goals already proved).
//!
//! Everything here only grows during a proof; [`Residue::undo`] returns to a
//! [`ResidueMark`] when the search backtracks. The orderings' transitive closure
//! (`closure`) answers [`Residue::precedes`] at one bit; an index (`index`) names the
//! links a ground event may threaten ([`Residue::links_touched`]) and the events that may
//! touch a ground fluent ([`Residue::events_touching`]), in order.

mod closure;
mod index;

use closure::Closure;
use ec_logic::{ActionKind, Term, TimePoint};
use index::Index;
use smallvec::SmallVec;
use std::rc::Rc;

/// Index of an event in the residue.
pub type EventId = u32;
/// Index of a link in the residue.
pub type LinkId = u32;

/// The final time point: every event happens before it, and goals are proved at it.
pub const END: TimePoint = TimePoint(1);

/// An abduced `Happens` atom.
#[derive(Clone, Debug)]
pub struct Event {
    /// The action (may still hold unbound variables during the proof).
    pub action: Term,
    /// Start time point; equal to `end` for a primitive action.
    pub start: TimePoint,
    /// End time point.
    pub end: TimePoint,
    /// Primitive or compound.
    pub kind: ActionKind,
    /// The compound event whose decomposition introduced this one.
    pub parent: Option<EventId>,
    /// Whether it was abduced by search to establish a fluent (these count against the
    /// depth bound), rather than introduced by a decomposition.
    pub abduced: bool,
    /// Whether `action` is known to be ground under the bindings (it is kept as it was
    /// abduced: its resolved form is the search's ground term `term_id`).
    pub ground: bool,
    /// Once ground: the action's number among the ground terms of the search (equal
    /// numbers, equal terms).
    pub term_id: u32,
    /// Once ground: the fluents it terminates and initiates, computed once.
    pub effects: Option<Rc<GroundEffects>>,
    /// Once ground: the [`id_mask`]s of the fluents it terminates and initiates (of the
    /// effects it knows: see `open_names`); else every bit set (any link may be
    /// threatened).
    pub masks: [u64; 2],
    /// Once ground: the [`name_bit`]s of the fluents whose effects it does not know (its
    /// [`GroundEffects::open_functors`]); else every bit set.
    pub open_names: u64,
    /// Once ground: the [`name_bit`]s of the fluents it terminates and of those it
    /// initiates (of the effects it knows); else every bit set.
    pub names: [u64; 2],
}

impl Event {
    /// An event of `action` from `start` to `end`, not yet known to be ground.
    pub fn new(
        action: Term,
        (start, end): (TimePoint, TimePoint),
        kind: ActionKind,
        parent: Option<EventId>,
        abduced: bool,
    ) -> Event {
        Event {
            action,
            start,
            end,
            kind,
            parent,
            abduced,
            ground: false,
            term_id: 0,
            effects: None,
            masks: ANY_FLUENT,
            open_names: ANY_NAME,
            names: ANY_FLUENT,
        }
    }

    /// Whether the event may initiate (`initiates`) or terminate a fluent whose
    /// [`name_bit`] is `name`: `false` only for a ground event none of whose known effects
    /// has that name and that is not open for fluents of that name.
    #[inline]
    pub fn may_touch_name(&self, initiates: bool, name: u64) -> bool {
        (self.names[initiates as usize] | self.open_names) & name != 0
    }

    /// Whether the event may initiate (`initiates`) or terminate the ground fluent numbered
    /// `id` whose [`name_bit`] is `name`: `false` only for a ground event whose known
    /// effects do not include it and that is not open for fluents of that name, which
    /// settles most threat checks at one test.
    #[inline]
    pub fn may_touch(&self, initiates: bool, id: u32, name: u64) -> bool {
        self.masks[initiates as usize] >> (id % 64) & 1 == 1 || self.open_names & name != 0
    }
}

/// [`Event::masks`] of an event whose effects are not known.
pub const ANY_FLUENT: [u64; 2] = [!0, !0];

/// [`Event::open_names`] of an event whose effects are not known.
pub const ANY_NAME: u64 = !0;

/// A fluent's name (its functor's symbol) as one bit of a word (symbol number modulo
/// 64), every bit for a variable: two fluents whose bits differ have different names.
#[inline]
pub fn name_bit(fluent: &Term) -> u64 {
    match fluent {
        Term::App(f, _) | Term::Sym(f) => 1 << (f.index() % 64),
        _ => ANY_NAME,
    }
}

/// A set of ground-term numbers as the bits of one word (number modulo 64): a number
/// whose bit is clear is not in the set.
pub fn id_mask(ids: &[u32]) -> u64 {
    ids.iter().fold(0, |m, &id| m | 1 << (id % 64))
}

/// The fluents a ground event terminates and initiates, for threat checks (an action has
/// few: they are kept inline).
#[derive(Clone, Debug, Default)]
pub struct GroundEffects {
    /// Ground fluents it terminates.
    pub terminates: SmallVec<[Term; 2]>,
    /// Ground fluents it initiates.
    pub initiates: SmallVec<[Term; 2]>,
    /// Some effect axiom's fluent is not fixed by the action: check pairs of links of
    /// such a fluent (see [`GroundEffects::open_for`]) one by one.
    pub open: bool,
    /// The functors (with arities) of the fluents of the axioms that are not fixed by
    /// the action; `None` among them for a fluent that has none.
    pub open_functors: SmallVec<[Option<(ec_logic::Sym, usize)>; 1]>,
    /// The numbers of `terminates`, as ground terms of the search (see [`Event::term_id`]).
    pub terminates_ids: SmallVec<[u32; 2]>,
    /// The numbers of `initiates`.
    pub initiates_ids: SmallVec<[u32; 2]>,
    /// [`id_mask`] of `terminates_ids` and of `initiates_ids`, made once per action for
    /// [`Event::masks`].
    pub masks: [u64; 2],
    /// The [`name_bit`]s of `open_functors` (every bit for `None`), for
    /// [`Event::open_names`].
    pub open_names: u64,
    /// The [`name_bit`]s of `terminates` and of `initiates`, for [`Event::names`].
    pub names: [u64; 2],
}

impl GroundEffects {
    /// Whether the event's effects on fluents of this functor are not all known (an
    /// effect axiom about them leaves the fluent open): pairs with such links are checked
    /// one by one; for other fluents, the lists and masks are exact.
    pub fn open_for(&self, functor: Option<(ec_logic::Sym, usize)>) -> bool {
        self.open
            && (functor.is_none()
                || self
                    .open_functors
                    .iter()
                    .any(|f| f.is_none() || *f == functor))
    }

    /// [`Self::open_for`] the functor of `fluent`, comparing names before arities (an
    /// arity is behind the arguments' pointer; most fluents differ by name).
    #[inline]
    pub fn open_for_term(&self, fluent: &Term) -> bool {
        if !self.open {
            return false;
        }
        let name = match fluent {
            Term::App(f, _) | Term::Sym(f) => *f,
            _ => return true,
        };
        self.open_functors
            .iter()
            .any(|o| o.is_none_or(|(f, _)| f == name) && (o.is_none() || *o == fluent.functor()))
    }

    /// Whether the effects may initiate (`initiates`) or terminate the ground fluent
    /// numbered `id` (exact for a fluent they are not [open](Self::open_for) for, up to
    /// the masks' collisions).
    #[inline]
    pub fn may_touch(&self, initiates: bool, id: u32) -> bool {
        self.masks[initiates as usize] >> (id % 64) & 1 == 1
    }
}

/// A term of a loop-check key: a ground term by its number among the search's ground
/// terms (equal numbers, equal terms), or the resolved form of a term with unbound
/// variables (never equal to a ground one).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum KeyTerm {
    /// A ground term's number.
    Ground(u32),
    /// A term with unbound variables, resolved.
    Open(Term),
}

/// The loop-check key of a decomposed compound event: its action and its guards.
pub type LoopKey = (KeyTerm, SmallVec<[KeyTerm; 2]>);

/// A protected interval: `not Clipped(from, F, to)` when `positive`, else
/// `not Declipped(from, F, to)`.
#[derive(Clone, Debug)]
pub struct Link {
    /// Where the fluent is established.
    pub from: TimePoint,
    /// The fluent.
    pub fluent: Term,
    /// Where it is used.
    pub to: TimePoint,
    /// Whether the fluent must keep holding (else: keep not holding).
    pub positive: bool,
    /// Whether `fluent` is known to be ground under the bindings (its resolved form is
    /// the search's ground term `term_id`).
    pub ground: bool,
    /// Once ground: the fluent's number among the ground terms of the search.
    pub term_id: u32,
}

/// Where the residue was, to undo to.
#[derive(Copy, Clone, Debug)]
pub struct ResidueMark {
    events: usize,
    links: usize,
    times: usize,
    log: usize,
    abduced: usize,
}

const NONE: u32 = u32::MAX;

#[derive(Clone, Debug)]
enum Change {
    Edge(TimePoint),
    Refined(EventId),
    Primitive(TimePoint),
    LoopKey(EventId),
    Support(EventId),
    Instance,
    Ground(EventId),
    GroundFluent(LinkId),
    /// The last this many words saved by [`Closure::add`].
    Reach(usize),
}

/// Events, links and orderings of one proof.
#[derive(Clone, Debug, Default)]
pub struct Residue {
    /// The events, in the order abduced.
    pub events: Vec<Event>,
    /// The protected links, in the order proved.
    pub links: Vec<Link>,
    /// Orderings as linked lists in one vector: `head[t]` is the last edge out of `t`
    /// (`NONE` if none), each edge `(later, next edge out of the same point)`.
    head: Vec<u32>,
    edges: Vec<(TimePoint, u32)>,
    /// The primitive event at each time point, if any.
    primitive_at: Vec<Option<EventId>>,
    refined: Vec<bool>,
    loop_keys: Vec<Option<LoopKey>>,
    /// The events of each loop-check key recorded, in the order recorded: an event's
    /// ancestors with its key are found without walking every ancestor.
    loop_index: rustc_hash::FxHashMap<LoopKey, SmallVec<[EventId; 1]>>,
    /// Each event's depth in the decomposition tree (0: no parent).
    depth: Vec<u32>,
    support: Vec<bool>,
    /// For events whose preconditions are proved: the fluent each of their `Initiates`
    /// axioms establishes, as instantiated when the preconditions were proved (its
    /// variables bound by that proof); `(event, axiom, fluent)` in the order recorded.
    instances: Vec<(EventId, usize, Term)>,
    log: Vec<Change>,
    abduced: usize,
    closure: Closure,
    index: Index,
}

impl Residue {
    /// An empty residue with the start and end time points.
    pub fn new() -> Residue {
        // Room for a small proof (some tens of events) without regrowing.
        const EVENTS: usize = 32;
        const TIMES: usize = 64;
        const LOG: usize = 256;
        let mut r = Residue {
            events: Vec::with_capacity(EVENTS),
            links: Vec::with_capacity(EVENTS),
            head: Vec::with_capacity(TIMES),
            edges: Vec::with_capacity(TIMES),
            primitive_at: Vec::with_capacity(TIMES),
            refined: Vec::with_capacity(EVENTS),
            loop_keys: Vec::with_capacity(EVENTS),
            loop_index: rustc_hash::FxHashMap::default(),
            depth: Vec::with_capacity(EVENTS),
            support: Vec::with_capacity(EVENTS),
            instances: Vec::with_capacity(EVENTS),
            log: Vec::with_capacity(LOG),
            abduced: 0,
            closure: Closure::with_capacity(TIMES, LOG),
            index: Index::default(),
        };
        r.reset();
        r
    }

    /// Empties the residue.
    pub fn reset(&mut self) {
        self.events.clear();
        self.links.clear();
        self.head.clear();
        self.edges.clear();
        self.primitive_at.clear();
        self.refined.clear();
        self.loop_keys.clear();
        self.loop_index.clear();
        self.depth.clear();
        self.support.clear();
        self.instances.clear();
        self.log.clear();
        self.abduced = 0;
        self.head.resize(2, NONE);
        self.primitive_at.resize(2, None);
        self.closure.clear();
        self.index.clear();
        self.closure.push_row();
        self.closure.push_row();
    }

    /// The current position.
    pub fn mark(&self) -> ResidueMark {
        ResidueMark {
            events: self.events.len(),
            links: self.links.len(),
            times: self.head.len(),
            log: self.log.len(),
            abduced: self.abduced,
        }
    }

    /// Undoes everything since `m`.
    pub fn undo(&mut self, m: ResidueMark) {
        while self.log.len() > m.log {
            match self.log.pop().expect("log entry") {
                Change::Edge(from) => {
                    let e = self.head[from.0 as usize];
                    self.head[from.0 as usize] = self.edges[e as usize].1;
                    self.edges.pop();
                }
                Change::Refined(e) => self.refined[e as usize] = false,
                Change::Primitive(t) => self.primitive_at[t.0 as usize] = None,
                Change::LoopKey(e) => {
                    if let Some(key) = self.loop_keys[e as usize].take()
                        && let Some(events) = self.loop_index.get_mut(&key)
                    {
                        let popped = events.pop();
                        debug_assert_eq!(popped, Some(e), "loop keys are undone in order");
                    }
                }
                Change::Support(e) => self.support[e as usize] = false,
                Change::Instance => {
                    self.instances.pop();
                }
                Change::Ground(e) => {
                    if let Some(ev) = self.events.get_mut(e as usize) {
                        ev.ground = false;
                        if let Some(fx) = ev.effects.take() {
                            self.index.unground_event(e, &fx);
                        }
                        ev.masks = ANY_FLUENT;
                        ev.open_names = ANY_NAME;
                        ev.names = ANY_FLUENT;
                    }
                }
                Change::GroundFluent(l) => {
                    if let Some(link) = self.links.get_mut(l as usize) {
                        link.ground = false;
                        self.index.unground_link(l, link.positive, link.term_id);
                    }
                }
                Change::Reach(count) => self.closure.undo(count),
            }
        }
        self.events.truncate(m.events);
        self.index.truncate_events(m.events);
        self.refined.truncate(m.events);
        self.loop_keys.truncate(m.events);
        self.depth.truncate(m.events);
        self.support.truncate(m.events);
        for l in (m.links..self.links.len()).rev() {
            self.index
                .remove_link(l as LinkId, name_bit(&self.links[l].fluent));
        }
        self.links.truncate(m.links);
        self.head.truncate(m.times);
        self.primitive_at.truncate(m.times);
        self.closure.truncate(m.times);
        self.abduced = m.abduced;
    }

    /// Number of time points, `START` and `END` included.
    #[cfg(test)]
    pub fn time_count(&self) -> usize {
        self.head.len()
    }

    /// A new time point, after `START` and before `END`.
    pub fn new_time(&mut self) -> TimePoint {
        let t = TimePoint(self.head.len() as u32);
        self.head.push(NONE);
        self.primitive_at.push(None);
        self.closure.push_row();
        t
    }

    /// Number of events abduced by search (not by decomposition).
    pub fn abduced(&self) -> usize {
        self.abduced
    }

    /// Adds an event. A primitive event claims its time point: fails (returns `None`) if
    /// another primitive event is there already.
    pub fn add_event(&mut self, event: Event) -> Option<EventId> {
        let id = self.events.len() as EventId;
        if event.kind == ActionKind::Primitive {
            let slot = event.start.0 as usize;
            if self.primitive_at[slot].is_some() {
                return None;
            }
            self.primitive_at[slot] = Some(id);
            self.log.push(Change::Primitive(event.start));
        }
        if event.abduced {
            self.abduced += 1;
        }
        debug_assert!(!event.ground, "an event is grounded by `set_ground_action`");
        self.index.add_event(id);
        let depth = event.parent.map_or(0, |p| self.depth[p as usize] + 1);
        self.depth.push(depth);
        self.events.push(event);
        self.refined.push(false);
        self.loop_keys.push(None);
        self.support.push(false);
        Some(id)
    }

    /// The primitive event at time point `t`.
    pub fn primitive_at(&self, t: TimePoint) -> Option<EventId> {
        self.primitive_at[t.0 as usize]
    }

    /// Adds a link.
    pub fn add_link(&mut self, link: Link) -> LinkId {
        debug_assert!(!link.ground, "a link is grounded by `set_ground_fluent`");
        let l = self.links.len() as LinkId;
        self.index.add_link(l, name_bit(&link.fluent));
        self.links.push(link);
        l
    }

    /// Sets `out` to every link a ground event with known effects `fx` may threaten, in
    /// order, each once (a superset of those it does: each is still to be checked);
    /// `false`, leaving it empty, when any link may be.
    pub fn links_touched(&self, fx: &GroundEffects, out: &mut Vec<LinkId>) -> bool {
        out.clear();
        let named = self.index.links_touched(fx, out);
        out.sort_unstable();
        out.dedup();
        named
    }

    /// Sets `out` to every event that may initiate (`initiates`) or terminate the ground
    /// fluent numbered `term` whose [`name_bit`] is `name`, in order, each once (a
    /// superset of those that do: each is still to be checked); `false`, leaving it
    /// empty, when any event may.
    pub fn events_touching(
        &self,
        initiates: bool,
        term: u32,
        name: u64,
        out: &mut Vec<EventId>,
    ) -> bool {
        out.clear();
        let named = self.index.events_touching(initiates, term, name, out);
        out.sort_unstable();
        out.dedup();
        named
    }

    /// Whether compound event `e` has been decomposed.
    pub fn is_refined(&self, e: EventId) -> bool {
        self.refined[e as usize]
    }

    /// Marks compound event `e` decomposed.
    pub fn set_refined(&mut self, e: EventId) {
        self.refined[e as usize] = true;
        self.log.push(Change::Refined(e));
    }

    /// Whether event `e`'s preconditions are proved (or queued to be, before the plan
    /// can be complete).
    pub fn supported(&self, e: EventId) -> bool {
        self.support[e as usize]
    }

    /// Records the fluent that event `e`'s effect axiom `ax` establishes, once its
    /// preconditions are proved or queued.
    pub fn add_instance(&mut self, e: EventId, ax: usize, fluent: Term) {
        self.instances.push((e, ax, fluent));
        self.log.push(Change::Instance);
    }

    /// The fluent event `e`'s effect axiom `ax` establishes, if recorded.
    pub fn instance(&self, e: EventId, ax: usize) -> Option<&Term> {
        self.instances
            .iter()
            .find(|(x, a, _)| (*x, *a) == (e, ax))
            .map(|(_, _, f)| f)
    }

    /// Records that event `e`'s preconditions are proved or queued.
    pub fn set_supported(&mut self, e: EventId) {
        self.support[e as usize] = true;
        self.log.push(Change::Support(e));
    }

    /// Records that event `e`'s action is ground: the search's ground term `term_id`,
    /// with these effects (undone on backtracking).
    pub fn set_ground_action(&mut self, e: EventId, term_id: u32, effects: Rc<GroundEffects>) {
        let ev = &mut self.events[e as usize];
        ev.ground = true;
        ev.term_id = term_id;
        ev.masks = effects.masks;
        ev.open_names = effects.open_names;
        ev.names = effects.names;
        self.index.ground_event(e, &effects);
        ev.effects = Some(effects);
        self.log.push(Change::Ground(e));
    }

    /// Records that link `l`'s fluent is ground: the search's ground term `term_id`
    /// (undone on backtracking).
    pub fn set_ground_fluent(&mut self, l: LinkId, term_id: u32) {
        let link = &mut self.links[l as usize];
        link.ground = true;
        link.term_id = term_id;
        self.index.ground_link(l, link.positive, term_id);
        self.log.push(Change::GroundFluent(l));
    }

    /// Records the loop-check key of a decomposed compound event.
    pub fn set_loop_key(&mut self, e: EventId, key: LoopKey) {
        self.loop_index.entry(key.clone()).or_default().push(e);
        self.loop_keys[e as usize] = Some(key);
        self.log.push(Change::LoopKey(e));
    }

    /// Whether an ancestor of event `e` in the decomposition tree has loop-check key
    /// `key`.
    pub fn ancestor_has_loop_key(&self, e: EventId, key: &LoopKey) -> bool {
        let Some(events) = self.loop_index.get(key) else {
            return false;
        };
        let d = self.depth[e as usize];
        events.iter().any(|&p| {
            let dp = self.depth[p as usize];
            if dp >= d {
                return false;
            }
            // `e`'s ancestor at `p`'s depth.
            let mut up = e;
            for _ in dp..d {
                up = self.events[up as usize]
                    .parent
                    .expect("a parent above depth 0");
            }
            up == p
        })
    }

    /// The first compound event not yet decomposed, earliest in the ordering.
    pub fn first_unrefined(&mut self) -> Option<EventId> {
        let mut candidates = (0..self.events.len() as EventId).filter(|&e| {
            self.events[e as usize].kind == ActionKind::Compound && !self.refined[e as usize]
        });
        let mut best = candidates.next()?;
        for c in candidates {
            if self.precedes(
                self.events[c as usize].end,
                self.events[best as usize].start,
            ) || self.precedes(
                self.events[c as usize].start,
                self.events[best as usize].start,
            ) {
                best = c;
            }
        }
        Some(best)
    }

    /// Whether `a` is before `b` in the transitive closure of the orderings.
    pub fn precedes(&self, a: TimePoint, b: TimePoint) -> bool {
        if a == b || b == ec_logic::TimePoint::START || a == END {
            return false;
        }
        if a == ec_logic::TimePoint::START || b == END {
            return true;
        }
        self.closure.get(a, b)
    }

    /// Whether `a < b` can be added ([`Residue::add_before`] would succeed).
    pub fn can_order(&self, a: TimePoint, b: TimePoint) -> bool {
        if a == b || b == ec_logic::TimePoint::START || a == END {
            return false;
        }
        a == ec_logic::TimePoint::START || b == END || !self.precedes(b, a)
    }

    /// Adds `a < b`; false if that would make a cycle.
    pub fn add_before(&mut self, a: TimePoint, b: TimePoint) -> bool {
        if a == b || b == ec_logic::TimePoint::START || a == END {
            return false;
        }
        if a == ec_logic::TimePoint::START || b == END || self.precedes(a, b) {
            return true;
        }
        if self.precedes(b, a) {
            return false;
        }
        // No ordering out of `b`: no point is after it.
        let b_is_last = self.head[b.0 as usize] == NONE;
        let next = self.head[a.0 as usize];
        self.head[a.0 as usize] = self.edges.len() as u32;
        self.edges.push((b, next));
        self.log.push(Change::Edge(a));
        let saved = self.closure.add(a, b, b_is_last);
        if saved > 0 {
            self.log.push(Change::Reach(saved));
        }
        true
    }

    /// Every explicit ordering `a < b`.
    pub fn orderings(&self) -> Vec<(TimePoint, TimePoint)> {
        let mut v = Vec::with_capacity(self.edges.len());
        for a in 0..self.head.len() {
            let a = TimePoint(a as u32);
            let first = v.len();
            v.extend(self.successors(a).map(|b| (a, b)));
            // Oldest ordering first.
            v[first..].reverse();
        }
        v
    }

    /// The time points directly after `t`, most recent ordering first.
    fn successors(&self, t: TimePoint) -> impl Iterator<Item = TimePoint> + '_ {
        let mut e = self.head[t.0 as usize];
        std::iter::from_fn(move || {
            let (later, next) = *self.edges.get(e as usize)?;
            e = next;
            Some(later)
        })
    }

    /// The time points in an order consistent with the orderings, `START` first and `END`
    /// last; among unordered points, the one made first comes first.
    pub fn linearize(&self) -> Vec<TimePoint> {
        let n = self.head.len();
        let mut indegree = vec![0usize; n];
        for &(b, _) in &self.edges {
            indegree[b.0 as usize] += 1;
        }
        let mut ready: std::collections::BinaryHeap<std::cmp::Reverse<u32>> = (2..n as u32)
            .filter(|&t| indegree[t as usize] == 0)
            .map(std::cmp::Reverse)
            .collect();
        let mut order = vec![ec_logic::TimePoint::START];
        while let Some(std::cmp::Reverse(t)) = ready.pop() {
            order.push(TimePoint(t));
            // The ready points are taken smallest first, whatever order they came in.
            for b in self.successors(TimePoint(t)) {
                indegree[b.0 as usize] -= 1;
                if indegree[b.0 as usize] == 0 && b.0 >= 2 {
                    ready.push(std::cmp::Reverse(b.0));
                }
            }
        }
        order.push(END);
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The points after `a` by a search of the explicit orderings (the closure's
    /// reference).
    fn after(r: &Residue, a: TimePoint) -> Vec<bool> {
        let mut seen = vec![false; r.time_count()];
        let mut stack = vec![a];
        while let Some(t) = stack.pop() {
            for y in r.successors(t) {
                if !seen[y.0 as usize] {
                    seen[y.0 as usize] = true;
                    stack.push(y);
                }
            }
        }
        seen
    }

    #[test]
    fn the_closure_answers_as_a_search_of_the_orderings_through_growth_and_undo() {
        let mut r = Residue::new();
        let mut seed = 7u64;
        let mut next = |n: usize| {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 33) as usize % n
        };
        let mut marks = Vec::new();
        let mut checked = 0;
        // Up to 200 time points: rows of one, two and four words.
        for step in 0..3000 {
            match next(10) {
                0..=2 if r.time_count() < 200 => {
                    r.new_time();
                }
                3 => marks.push(r.mark()),
                4 if !marks.is_empty() && step % 3 == 0 => {
                    let m = marks.pop().expect("a mark");
                    r.undo(m);
                }
                _ => {
                    let n = r.time_count();
                    if n > 3 {
                        let (a, b) = (2 + next(n - 2), 2 + next(n - 2));
                        let (a, b) = (TimePoint(a as u32), TimePoint(b as u32));
                        let can = r.can_order(a, b);
                        assert_eq!(r.add_before(a, b), can, "{a:?} < {b:?}: can_order");
                    }
                }
            }
            if step % 50 == 0 {
                let n = r.time_count() as u32;
                for a in 2..n {
                    let want = after(&r, TimePoint(a));
                    for b in 2..n {
                        let got = r.precedes(TimePoint(a), TimePoint(b));
                        assert_eq!(got, want[b as usize] && a != b, "{a} < {b}, step {step}");
                        checked += 1;
                    }
                }
            }
        }
        assert!(
            r.closure.words() >= 4,
            "rows grew to {} words",
            r.closure.words()
        );
        assert!(checked > 100_000, "{checked} pairs checked");
        let (start, t) = (ec_logic::TimePoint::START, TimePoint(2));
        for (a, b, can) in [(start, t, true), (t, END, true), (t, start, false)] {
            assert_eq!(r.can_order(a, b), can, "{a:?} < {b:?}");
        }
        assert!(!r.can_order(END, t) && !r.can_order(t, t));
    }
}
