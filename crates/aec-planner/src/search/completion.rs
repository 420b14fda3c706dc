//! A complete proof made a plan: the linearization of its time points, the primitives
//! in that order, and the replay that validates them.

use super::*;

impl<'a> Search<'a> {
    /// The plan, if its primitives replay from the initial state to the goal.
    pub(super) fn finish(&mut self) -> Option<Plan> {
        let order = self.residue.linearize();
        let mut rank = vec![0usize; order.len()];
        for (i, t) in order.iter().enumerate() {
            rank[t.0 as usize] = i;
        }
        let events: Vec<PlanEvent> = self
            .residue
            .events
            .iter()
            .map(|e| PlanEvent {
                action: self.bindings.resolve(&e.action),
                start: e.start,
                end: e.end,
                kind: e.kind,
                parent: e.parent,
                abduced: e.abduced,
            })
            .collect();
        let mut primitives: Vec<usize> = (0..events.len())
            .filter(|&i| events[i].kind == ActionKind::Primitive)
            .collect();
        primitives.sort_by_key(|&i| rank[events[i].start.0 as usize]);
        let actions: Vec<Term> = primitives
            .iter()
            .map(|&i| events[i].action.clone())
            .collect();
        let goal: Vec<GoalLiteral> = self
            .goal
            .iter()
            .map(|g| GoalLiteral {
                fluent: self.bindings.resolve(&g.fluent),
                positive: g.positive,
            })
            .collect();
        // The goal as given: a negated goal's variables are checked by negation as
        // failure (no instance holds), whatever the search bound them to.
        let end =
            ec_logic::narrative::replay(self.theory, &self.initially, &actions, &self.problem_goal)
                .ok()?;
        Some(Plan {
            events,
            orderings: self.residue.orderings(),
            order: primitives,
            time_rank: rank,
            goal,
            final_state: end.into_fluents(),
        })
    }
}
