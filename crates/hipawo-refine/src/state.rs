//! The robot's task state and its abstraction (StateAbstractionChains).
//!
//! The refinement keeps the robot's L0 state — its node, its heading, and the task
//! fluents that hold (`Found(cup)`, `Holding(box)`, `Locked(study)`) — and threads it from
//! one sub-plan to the next. A level's initial state is that state abstracted, for the
//! fluents the level declares: the robot's node becomes its space, room or floor; every
//! task fluent holds as it does at L0 (an object's place, where a domain moves objects,
//! is the node it lies at, at every level).

use ec_logic::{NameKind, Sym, Term, Theory};
use jah_domain::{Hierarchy, Roles, WorldLevel, WorldModel};

/// Where the robot is, which way it faces, and what else holds.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TaskState {
    /// The robot's node.
    pub node: u32,
    /// Its heading, whole degrees counter-clockwise from the model's heading
    /// ([`WorldModel::heading`]), in `0..360`.
    pub heading: i64,
    /// The task fluents that hold (every fluent but the robot's pose), sorted.
    pub fluents: Vec<Term>,
}

impl TaskState {
    /// The state at the start of a plan from `model`'s start: the robot where the model
    /// puts it, facing the model's heading, with `fluents` holding (sorted here).
    pub fn at_start(model: &WorldModel, mut fluents: Vec<Term>) -> TaskState {
        fluents.sort_by_cached_key(|t| t.to_string());
        fluents.dedup();
        TaskState {
            node: model.start,
            heading: 0,
            fluents,
        }
    }

    /// The state a replayed L0 plan ends in: its final fluents (an L0 theory's), the pose
    /// read from them; the fluents of `before` that L0 does not declare carry over.
    pub(crate) fn after(
        before: &TaskState,
        final_state: &[Term],
        roles: &Roles,
        model: &WorldModel,
        l0: &Theory,
    ) -> TaskState {
        let mut next = TaskState {
            node: before.node,
            heading: before.heading,
            fluents: Vec::new(),
        };
        for f in final_state {
            let Some((name, arity)) = f.functor() else {
                continue;
            };
            let n = name.as_str();
            if n == roles.node && arity == 1 {
                if let Some(node) = f.args()[0]
                    .as_sym()
                    .and_then(|s| model.levels[0].find_sym(s))
                {
                    next.node = node;
                }
            } else if n == roles.heading && arity == 1 {
                if let Some(h) = f.args()[0].as_int() {
                    next.heading = h;
                }
            } else if !roles.is_pose(n) {
                next.fluents.push(f.clone());
            }
        }
        for f in &before.fluents {
            if f.functor()
                .is_some_and(|(n, a)| l0.kind_of(n, a) != Some(NameKind::Fluent))
            {
                next.fluents.push(f.clone());
            }
        }
        next.fluents.sort_by_cached_key(|t| t.to_string());
        next.fluents.dedup();
        next
    }
}

/// StateAbstractionChains: `state` as level `level` of `h` sees it.
pub fn abstract_state(
    h: &Hierarchy,
    model: &WorldModel,
    level: usize,
    state: &TaskState,
) -> Vec<Term> {
    let t = &h.levels[level].theory;
    let roles = &h.roles;
    let world = h.levels[level].world;
    let declared = |name: &str, arity: usize| {
        Sym::lookup(name).is_some_and(|s| t.kind_of(s, arity) == Some(NameKind::Fluent))
    };
    let mut s = Vec::new();
    let node = state.node;
    if declared(&roles.node, 1) {
        s.push(Term::app(
            &roles.node,
            [model.levels[0].terms[node as usize].clone()],
        ));
    }
    if declared(&roles.heading, 1) {
        s.push(Term::app(&roles.heading, [Term::Int(state.heading)]));
    }
    for lv in [WorldLevel::Spaces, WorldLevel::Rooms, WorldLevel::Floors] {
        let name = roles.element(lv);
        if declared(name, 1) {
            let e = model.element_of(lv.index(), node);
            s.push(Term::app(
                name,
                [model.levels[lv.index()].terms[e as usize].clone()],
            ));
        }
    }
    if world == WorldLevel::Nodes && declared(&roles.at, 1) {
        s.push(Term::app(
            &roles.at,
            [model.levels[0].terms[node as usize].clone()],
        ));
    }
    for f in &state.fluents {
        if f.functor()
            .is_some_and(|(n, a)| t.kind_of(n, a) == Some(NameKind::Fluent))
        {
            s.push(f.clone());
        }
    }
    s
}

/// The fluents that place the world's objects, when `h`'s L0 theory makes the object
/// predicate a fluent (objects the domain moves): `ObjectAt(O, N)` for each object O at
/// its node N.
pub fn object_places(h: &Hierarchy, model: &WorldModel) -> Vec<Term> {
    let Some(name) = Sym::lookup(&h.roles.object) else {
        return Vec::new();
    };
    if h.levels[0].theory.kind_of(name, 2) != Some(NameKind::Fluent) {
        return Vec::new();
    }
    model
        .object_list
        .iter()
        .map(|(o, n)| {
            Term::app(
                name.as_str(),
                [Term::sym(o), model.levels[0].terms[*n as usize].clone()],
            )
        })
        .collect()
}
