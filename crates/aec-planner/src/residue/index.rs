//! The residue's events by the ground fluents their known effects touch, and its links by
//! their fluents: the pairs a threat check or the search for an establisher has to look
//! at, found without scanning the whole residue. Kept exact as the residue grows and is
//! undone (every list is a stack: what is undone is what was added last).

use super::{ANY_NAME, EventId, GroundEffects, LinkId};

/// Lists of ids by ground-term number, as linked lists in one vector (no allocation per
/// term). Every list is added to and taken from in one order across all of them: the
/// last id added to any is the first taken.
#[derive(Clone, Debug, Default)]
struct ByTerm {
    /// Per term, its last node (`NONE`: none).
    heads: Vec<u32>,
    /// `(id, the term's node before it)`, in the order added.
    nodes: Vec<(u32, u32)>,
}

const NONE: u32 = u32::MAX;

impl ByTerm {
    fn push(&mut self, term: u32, id: u32) {
        let t = term as usize;
        if self.heads.len() <= t {
            self.heads.resize(t + 1, NONE);
        }
        self.nodes.push((id, self.heads[t]));
        self.heads[t] = (self.nodes.len() - 1) as u32;
    }

    fn pop(&mut self, term: u32, id: u32) {
        let (popped, previous) = self.nodes.pop().expect("a node");
        debug_assert_eq!(popped, id, "the index is undone in the order it grew");
        debug_assert_eq!(
            self.heads[term as usize] as usize,
            self.nodes.len(),
            "the index is undone in the order it grew"
        );
        self.heads[term as usize] = previous;
    }

    /// Appends the ids of `term`'s list (latest first).
    fn extend_for(&self, term: u32, out: &mut Vec<u32>) {
        let mut n = self.heads.get(term as usize).copied().unwrap_or(NONE);
        while n != NONE {
            let (id, previous) = self.nodes[n as usize];
            out.push(id);
            n = previous;
        }
    }

    fn clear(&mut self) {
        self.heads.clear();
        self.nodes.clear();
    }
}

/// Lists of ids by a name's bit ([`super::name_bit`]), and those for every name.
#[derive(Clone, Debug, Default)]
struct ByName {
    /// One list per bit, made at the first id (a small proof often has none).
    lists: Vec<Vec<u32>>,
    every: Vec<u32>,
}

impl ByName {
    /// Adds `id` under each bit of `names` (under every name when all are set).
    fn push(&mut self, names: u64, id: u32) {
        if names == ANY_NAME {
            self.every.push(id);
        } else {
            if self.lists.is_empty() {
                self.lists.resize_with(64, Vec::new);
            }
            for_each_bit(names, |b| self.lists[b].push(id));
        }
    }

    /// Undoes [`Self::push`].
    fn pop(&mut self, names: u64, id: u32) {
        if names == ANY_NAME {
            let popped = self.every.pop();
            debug_assert_eq!(popped, Some(id), "the index is undone in the order it grew");
        } else {
            for_each_bit(names, |b| {
                let popped = self.lists[b].pop();
                debug_assert_eq!(popped, Some(id), "the index is undone in the order it grew");
            });
        }
    }

    /// Appends the ids under the one bit of `name` and those under every name.
    fn extend_for(&self, name: u64, out: &mut Vec<u32>) {
        if let Some(list) = self.lists.get(name.trailing_zeros() as usize) {
            out.extend_from_slice(list);
        }
        out.extend_from_slice(&self.every);
    }

    /// Appends the ids under any bit of `names` (not every bit) and those under every name.
    fn extend_for_any(&self, names: u64, out: &mut Vec<u32>) {
        if !self.lists.is_empty() {
            for_each_bit(names, |b| out.extend_from_slice(&self.lists[b]));
        }
        out.extend_from_slice(&self.every);
    }

    fn clear(&mut self) {
        self.lists.iter_mut().for_each(Vec::clear);
        self.every.clear();
    }
}

fn for_each_bit(mut bits: u64, mut f: impl FnMut(usize)) {
    while bits != 0 {
        f(bits.trailing_zeros() as usize);
        bits &= bits - 1;
    }
}

/// A set of ids as bits.
#[derive(Clone, Debug, Default)]
struct IdSet {
    words: Vec<u64>,
}

impl IdSet {
    fn insert(&mut self, id: u32) {
        let w = id as usize / 64;
        if self.words.len() <= w {
            self.words.resize(w + 1, 0);
        }
        self.words[w] |= 1 << (id % 64);
    }

    fn remove(&mut self, id: u32) {
        if let Some(w) = self.words.get_mut(id as usize / 64) {
            *w &= !(1 << (id % 64));
        }
    }

    /// Removes every id from `n` on.
    fn truncate(&mut self, n: usize) {
        self.words.truncate(n.div_ceil(64));
        if let Some(last) = self.words.last_mut()
            && !n.is_multiple_of(64)
        {
            *last &= (1 << (n % 64)) - 1;
        }
    }

    fn extend_into(&self, out: &mut Vec<u32>) {
        for (k, &w) in self.words.iter().enumerate() {
            for_each_bit(w, |b| out.push((k * 64 + b) as u32));
        }
    }

    fn clear(&mut self) {
        self.words.clear();
    }
}

/// The residue's index: which events may touch a ground fluent, which links a ground
/// event's known effects may threaten.
#[derive(Clone, Debug, Default)]
pub(super) struct Index {
    /// Ground events by the fluents their known effects terminate (`[0]`) and initiate
    /// (`[1]`).
    events_by_effect: [ByTerm; 2],
    /// Ground events by the names of the fluents whose effects they leave open
    /// ([`super::Event::open_names`]).
    events_open: ByName,
    /// Events whose action is not known to be ground.
    unground_events: IdSet,
    /// Ground links by their fluent, not holding (`[0]`) or holding (`[1]`).
    links_by_fluent: [ByTerm; 2],
    /// Every link by its fluent's name (as written: a variable is every name).
    links_by_name: ByName,
    /// Links whose fluent is not known to be ground.
    unground_links: IdSet,
}

impl Index {
    pub(super) fn clear(&mut self) {
        let Index {
            events_by_effect,
            events_open,
            unground_events,
            links_by_fluent,
            links_by_name,
            unground_links,
        } = self;
        events_by_effect.iter_mut().for_each(ByTerm::clear);
        events_open.clear();
        unground_events.clear();
        links_by_fluent.iter_mut().for_each(ByTerm::clear);
        links_by_name.clear();
        unground_links.clear();
    }

    pub(super) fn add_event(&mut self, e: EventId) {
        self.unground_events.insert(e);
    }

    /// Event `e` ground with known effects `fx`.
    pub(super) fn ground_event(&mut self, e: EventId, fx: &GroundEffects) {
        self.unground_events.remove(e);
        for &t in &fx.terminates_ids {
            self.events_by_effect[0].push(t, e);
        }
        for &t in &fx.initiates_ids {
            self.events_by_effect[1].push(t, e);
        }
        if fx.open_names != 0 {
            self.events_open.push(fx.open_names, e);
        }
    }

    /// Undoes [`Self::ground_event`].
    pub(super) fn unground_event(&mut self, e: EventId, fx: &GroundEffects) {
        if fx.open_names != 0 {
            self.events_open.pop(fx.open_names, e);
        }
        for &t in fx.initiates_ids.iter().rev() {
            self.events_by_effect[1].pop(t, e);
        }
        for &t in fx.terminates_ids.iter().rev() {
            self.events_by_effect[0].pop(t, e);
        }
        self.unground_events.insert(e);
    }

    /// Forgets the events from `n` on (each already ungrounded).
    pub(super) fn truncate_events(&mut self, n: usize) {
        self.unground_events.truncate(n);
    }

    /// Link `l`, whose fluent's name bit is `name`.
    pub(super) fn add_link(&mut self, l: LinkId, name: u64) {
        self.unground_links.insert(l);
        self.links_by_name.push(name, l);
    }

    /// Undoes [`Self::add_link`] of the last link.
    pub(super) fn remove_link(&mut self, l: LinkId, name: u64) {
        self.links_by_name.pop(name, l);
        self.unground_links.remove(l);
    }

    /// Link `l` ground: its fluent is the ground term `term`.
    pub(super) fn ground_link(&mut self, l: LinkId, positive: bool, term: u32) {
        self.unground_links.remove(l);
        self.links_by_fluent[positive as usize].push(term, l);
    }

    /// Undoes [`Self::ground_link`].
    pub(super) fn unground_link(&mut self, l: LinkId, positive: bool, term: u32) {
        self.links_by_fluent[positive as usize].pop(term, l);
        self.unground_links.insert(l);
    }

    /// Appends, unsorted and perhaps repeated, every link an event with known effects `fx`
    /// may threaten: the ground links of the fluents it terminates (holding) or initiates
    /// (not holding), the links of names it is open for, the links not known to be
    /// ground. `false`, appending nothing, when it is open for every name.
    pub(super) fn links_touched(&self, fx: &GroundEffects, out: &mut Vec<LinkId>) -> bool {
        if fx.open_names == ANY_NAME {
            return false;
        }
        for &t in &fx.terminates_ids {
            self.links_by_fluent[1].extend_for(t, out);
        }
        for &t in &fx.initiates_ids {
            self.links_by_fluent[0].extend_for(t, out);
        }
        if fx.open_names != 0 {
            self.links_by_name.extend_for_any(fx.open_names, out);
        }
        self.unground_links.extend_into(out);
        true
    }

    /// Appends, unsorted and perhaps repeated, every event that may initiate (`initiates`)
    /// or terminate the ground fluent numbered `term` whose name bit is `name`: the ground
    /// events whose known effects do, those open for the name, those not known to be
    /// ground. `false`, appending nothing, for a fluent without a name.
    pub(super) fn events_touching(
        &self,
        initiates: bool,
        term: u32,
        name: u64,
        out: &mut Vec<EventId>,
    ) -> bool {
        if name == ANY_NAME {
            return false;
        }
        self.events_by_effect[initiates as usize].extend_for(term, out);
        self.events_open.extend_for(name, out);
        self.unground_events.extend_into(out);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Event, Link, Residue, name_bit};
    use super::*;
    use ec_logic::{ActionKind, Term, Var};
    use std::rc::Rc;

    /// A generator of small pseudo-random numbers.
    struct Draw(u64);

    impl Draw {
        fn next(&mut self, n: usize) -> usize {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 33) as usize % n
        }

        fn ids(&mut self) -> smallvec::SmallVec<[u32; 2]> {
            (0..self.next(3)).map(|_| self.next(40) as u32).collect()
        }

        /// No open name, one name's bit, or every name.
        fn open_names(&mut self, names: &[u64]) -> u64 {
            match self.next(6) {
                0 => names[self.next(names.len())],
                1 => ANY_NAME,
                _ => 0,
            }
        }

        fn effects(&mut self, names: &[u64]) -> GroundEffects {
            GroundEffects {
                terminates_ids: self.ids(),
                initiates_ids: self.ids(),
                open_names: self.open_names(names),
                ..GroundEffects::default()
            }
        }
    }

    #[test]
    fn the_index_names_the_pairs_a_scan_of_the_residue_would_through_growth_and_undo() {
        let fluents = [
            Term::app("AtNode", [Term::sym("n1")]),
            Term::app("Holding", [Term::sym("cup")]),
            Term::app("Open", [Term::sym("d1")]),
            Term::Var(Var(0)),
        ];
        let names: Vec<u64> = fluents[..3].iter().map(name_bit).collect();
        let mut d = Draw(11);
        let mut r = Residue::new();
        let mut marks = Vec::new();
        let (mut links_checked, mut events_checked) = (0, 0);
        for step in 0..4000 {
            match d.next(12) {
                0..=2 => {
                    let t = r.new_time();
                    let a = Term::sym("a");
                    r.add_event(Event::new(a, (t, t), ActionKind::Primitive, None, true));
                }
                3..=4 => {
                    let (from, to) = (r.new_time(), r.new_time());
                    r.add_link(Link {
                        from,
                        fluent: fluents[d.next(fluents.len())].clone(),
                        to,
                        positive: d.next(2) == 0,
                        ground: false,
                        term_id: 0,
                    });
                }
                5..=6 if !r.events.is_empty() => {
                    let e = d.next(r.events.len()) as EventId;
                    if !r.events[e as usize].ground {
                        let fx = Rc::new(d.effects(&names));
                        r.set_ground_action(e, d.next(100) as u32, fx);
                    }
                }
                7..=8 if !r.links.is_empty() => {
                    let l = d.next(r.links.len()) as LinkId;
                    if !r.links[l as usize].ground {
                        r.set_ground_fluent(l, d.next(40) as u32);
                    }
                }
                9 => marks.push(r.mark()),
                10 if !marks.is_empty() && step % 2 == 0 => {
                    // Back to any mark still held, the later ones dropped.
                    marks.truncate(d.next(marks.len()) + 1);
                    let m = marks.pop().expect("a mark");
                    r.undo(m);
                }
                _ => {}
            }
            // The links a ground event may threaten.
            let fx = d.effects(&names);
            let mut got = Vec::new();
            if r.links_touched(&fx, &mut got) {
                got.sort_unstable();
                got.dedup();
                let want: Vec<LinkId> = (0..r.links.len() as LinkId)
                    .filter(|&l| {
                        let link = &r.links[l as usize];
                        let list = if link.positive {
                            &fx.terminates_ids
                        } else {
                            &fx.initiates_ids
                        };
                        !link.ground
                            || list.contains(&link.term_id)
                            || fx.open_names & name_bit(&link.fluent) != 0
                    })
                    .collect();
                assert_eq!(got, want, "links, step {step}");
                links_checked += want.len();
            }
            // The events that may touch a ground fluent.
            let (initiates, term, name) = (d.next(2) == 1, d.next(40) as u32, names[d.next(3)]);
            let mut got = Vec::new();
            assert!(r.events_touching(initiates, term, name, &mut got));
            got.sort_unstable();
            got.dedup();
            let want: Vec<EventId> = (0..r.events.len() as EventId)
                .filter(|&e| {
                    let ev = &r.events[e as usize];
                    ev.effects.as_ref().is_none_or(|fx| {
                        let list = if initiates {
                            &fx.initiates_ids
                        } else {
                            &fx.terminates_ids
                        };
                        list.contains(&term) || fx.open_names & name != 0
                    })
                })
                .collect();
            assert_eq!(got, want, "events, step {step}");
            events_checked += want.len();
        }
        assert!(
            links_checked > 10_000 && events_checked > 10_000,
            "{links_checked} links and {events_checked} events named"
        );
    }

    #[test]
    fn an_id_set_forgets_what_is_truncated() {
        let mut s = IdSet::default();
        for i in [0, 5, 63, 64, 70, 130] {
            s.insert(i);
        }
        s.remove(5);
        s.truncate(70);
        let mut out = Vec::new();
        s.extend_into(&mut out);
        assert_eq!(out, [0, 63, 64]);
        s.insert(69);
        s.truncate(64);
        out.clear();
        s.extend_into(&mut out);
        assert_eq!(out, [0, 63]);
    }
}
