//! The bounded depth-first solver of static goals: stored clauses in order, then the
//! facts of a predicate's source; negation as failure; fact tables looked up or
//! enumerated from their index.

use super::*;

struct Cont<'a> {
    goals: &'a [StaticGoal],
    next: Option<&'a Cont<'a>>,
}

impl StaticDb {
    /// Proves the conjunction `goals`, calling `on_solution` with the bindings of each
    /// solution in clause order. Bindings made are undone before returning. Returns
    /// [`Flow::Stop`] if `on_solution` asked to stop. `steps` counts resolution steps.
    pub fn solve(
        &self,
        goals: &[StaticGoal],
        b: &mut Bindings,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Result<Flow, StaticError> {
        if let [StaticGoal::Atom(atom, true)] = goals
            && let Some(flow) = self.solve_facts(atom, b, limits, steps, on_solution)
        {
            return flow;
        }
        let cont = Cont { goals, next: None };
        let mark = b.mark();
        let r = self.solve_cont(&cont, b, 0, limits, steps, on_solution);
        b.undo(mark);
        r
    }

    /// [`StaticDb::solve`] of one atom whose predicate has ground facts only (no rule, no
    /// [`FactSource`]): its matching facts in clause order, each unified in turn; `None`
    /// for any other predicate. The same solutions and steps as the general proof.
    fn solve_facts(
        &self,
        atom: &Term,
        b: &mut Bindings,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Option<Result<Flow, StaticError>> {
        let atom = b.deref(atom);
        let key = atom.functor()?;
        let pred = self.preds.get(&key)?;
        if pred.rules || self.on_demand.contains_key(&key) {
            return None;
        }
        *steps += 1;
        if *steps > limits.max_steps {
            return Some(Err(StaticError::TooManySteps));
        }
        let atom = atom.clone();
        let mut try_fact = |id: u32, b: &mut Bindings| {
            let mark = b.mark();
            let flow = if b.unify_ground(&pred.clauses[id as usize].head, &atom) {
                on_solution(b)
            } else {
                Flow::Continue
            };
            b.undo(mark);
            flow
        };
        let first = index_key(atom.args().first(), b);
        Some(match first {
            Some(k) => merged(pred.by_first.hits(&k), &pred.by_first.open, |id| {
                Ok(try_fact(id, b))
            }),
            None => {
                let all = 0..pred.clauses.len() as u32;
                let stopped = all.into_iter().any(|id| try_fact(id, b) == Flow::Stop);
                Ok(if stopped { Flow::Stop } else { Flow::Continue })
            }
        })
    }

    /// Whether the stored atom `pat`, its local variables set in `env`, is a fact — when
    /// that can be answered by looking it up: the atom is ground under `b` and its
    /// predicate has ground facts only (no rule, no [`FactSource`]). `None` otherwise:
    /// ask [`StaticDb::solve`]. One look-up is one resolution step of `solve`'s; the
    /// caller counts it.
    pub fn ground_fact(&self, pat: &Term, env: &Env, b: &Bindings) -> Option<bool> {
        /// Whether the ground `fact` is `pat` under `env` and `b` (`false` where `pat` is
        /// not ground there: a fact is ground).
        fn is_instance(fact: &Term, pat: &Term, env: &Env, b: &Bindings) -> bool {
            match pat {
                Term::Var(v) => env.get(*v).is_some_and(|t| match fact {
                    Term::App(..) => b.is_resolved_form(fact, t),
                    atomic => b.deref(t) == atomic,
                }),
                Term::App(f, pargs) => match fact {
                    Term::App(g, fargs) => {
                        f == g
                            && pargs.len() == fargs.len()
                            && fargs
                                .iter()
                                .zip(pargs.iter())
                                .all(|(x, p)| is_instance(x, p, env, b))
                    }
                    _ => false,
                },
                atomic => fact == atomic,
            }
        }
        let key = pat.functor()?;
        if !self.on_demand.is_empty() && self.on_demand.contains_key(&key) {
            return None;
        }
        let Some(pred) = self.preds.get(&key) else {
            return b.is_ground_instance(pat, env).then_some(false);
        };
        if pred.rules {
            return None;
        }
        let first = match pat.args().first() {
            Some(Term::Var(v)) => env.get(*v).and_then(|t| index_key(Some(t), b)),
            stored => index_key(stored, b),
        };
        let holds = |id: &u32| is_instance(&pred.clauses[*id as usize].head, pat, env, b);
        match first {
            // A fact that matches makes the atom ground; none that does, and the atom is
            // a fact only if it is ground (else it is for `solve` to enumerate).
            Some(k) => {
                if pred.by_first.hits(&k).iter().any(holds) || pred.by_first.open.iter().any(holds)
                {
                    Some(true)
                } else {
                    b.is_ground_instance(pat, env).then_some(false)
                }
            }
            None if !b.is_ground_instance(pat, env) => None,
            None => Some(
                pred.clauses
                    .iter()
                    .any(|c| is_instance(&c.head, pat, env, b)),
            ),
        }
    }

    /// Whether the stored atom `pat`, its local variables set in `env`, is a fact of a
    /// predicate produced on demand (a [`FactSource`]'s, with no stored clause) — when it
    /// is ground under `b`: the source's own answer ([`FactSource::contains`]) when its
    /// arguments are constants or integers and it gives one, else one look-up of the
    /// source's facts by the most selective index it keeps. `None` otherwise: ask
    /// [`StaticDb::solve`], whose proof of such an atom is one resolution step.
    pub fn ground_on_demand(&self, pat: &Term, env: &Env, b: &Bindings) -> Option<bool> {
        let arg = |a: &Term| stored_arg(a, env, b);
        self.on_demand_fact(pat, arg, || b.ground_instance(pat, env), b)
    }

    /// [`StaticDb::ground_on_demand`] of an atom whose variables are run-time ones (a
    /// goal's, under `b`).
    pub fn ground_on_demand_goal(&self, atom: &Term, b: &Bindings) -> Option<bool> {
        let arg = |a: &Term| Some(b.deref(a).clone());
        self.on_demand_fact(atom, arg, || b.is_ground(atom).then(|| b.resolve(atom)), b)
    }

    /// [`StaticDb::ground_on_demand`] of `pat`, each argument's value given by `arg`
    /// (`None`: a variable not set), its ground instance by `ground` (`None`: not ground).
    fn on_demand_fact(
        &self,
        pat: &Term,
        arg: impl Fn(&Term) -> Option<Term>,
        ground: impl FnOnce() -> Option<Term>,
        b: &Bindings,
    ) -> Option<bool> {
        let (key, on_demand) = self.source_only(pat)?;
        // Arguments that are constants or integers (set or bound so): the source may
        // answer without producing its facts.
        let args: Option<smallvec::SmallVec<[Term; 6]>> = pat
            .args()
            .iter()
            .map(|a| arg(a).filter(|a| matches!(a, Term::Sym(_) | Term::Int(_))))
            .collect();
        if let Some(args) = args
            && let Some(holds) = on_demand.contains(key.0, &args)
        {
            return Some(holds);
        }
        let atom = ground()?;
        let first = atom.args().first().cloned();
        let first_key = index_key(first.as_ref(), b);
        let facts = on_demand_facts(on_demand, key, &atom, b, (first_key, first));
        Some(facts.contains(&atom))
    }

    /// The facts that [`StaticDb::solve`] tries, in its order, for the stored atom `pat`
    /// (its local variables set in `env`, under `b`) of a predicate produced on demand (a
    /// [`FactSource`]'s, with no stored clause): those of the source's most selective
    /// index for the arguments bound. Each solution of the atom is one of them that
    /// unifies with it. `None` for another predicate.
    pub fn on_demand_candidates(&self, pat: &Term, env: &Env, b: &Bindings) -> Option<Arc<[Term]>> {
        let (key, on_demand) = self.source_only(pat)?;
        // An argument past the arity, or a variable not set, is no key.
        let arg = |i: usize| stored_arg(pat.args().get(i)?, env, b);
        let first = arg(0);
        let first_key = index_key(first.as_ref(), b);
        Some(facts_by_arguments(
            on_demand,
            key,
            b,
            (first_key, first),
            arg(1),
            arg(2),
        ))
    }

    /// The predicate of atom `pat` and its source, when a [`FactSource`] alone produces its
    /// facts (no stored clause).
    fn source_only(&self, pat: &Term) -> Option<((Sym, usize), &OnDemand)> {
        let key = pat.functor()?;
        let on_demand = self.on_demand.get(&key)?;
        (!self.preds.contains_key(&key)).then_some((key, on_demand))
    }

    /// Whether the conjunction has a solution. Bindings are undone.
    pub fn provable(
        &self,
        goals: &[StaticGoal],
        b: &mut Bindings,
        limits: StaticLimits,
        steps: &mut u64,
    ) -> Result<bool, StaticError> {
        let mut found = false;
        self.solve(goals, b, limits, steps, &mut |_| {
            found = true;
            Flow::Stop
        })?;
        Ok(found)
    }

    fn solve_cont(
        &self,
        cont: &Cont<'_>,
        b: &mut Bindings,
        depth: usize,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Result<Flow, StaticError> {
        let Some((goal, rest)) = cont.goals.split_first() else {
            return match cont.next {
                Some(next) => self.solve_cont(next, b, depth, limits, steps, on_solution),
                None => Ok(on_solution(b)),
            };
        };
        let rest = Cont {
            goals: rest,
            next: cont.next,
        };
        *steps += 1;
        if *steps > limits.max_steps {
            return Err(StaticError::TooManySteps);
        }
        match goal {
            StaticGoal::Compare(op, l, r, positive) => {
                let mark = b.mark();
                let holds = compare(*op, l, r, b)?;
                let ok = holds == *positive;
                if !*positive || *op != CmpOp::Eq {
                    b.undo(mark);
                }
                let flow = if ok {
                    self.solve_cont(&rest, b, depth, limits, steps, on_solution)
                } else {
                    Ok(Flow::Continue)
                };
                b.undo(mark);
                flow
            }
            StaticGoal::Atom(atom, false) => {
                let one = [StaticGoal::Atom(atom.clone(), true)];
                if self.provable_at(&one, b, depth + 1, limits, steps)? {
                    Ok(Flow::Continue)
                } else {
                    self.solve_cont(&rest, b, depth, limits, steps, on_solution)
                }
            }
            StaticGoal::Atom(atom, true) => {
                if depth > limits.max_depth {
                    return Err(StaticError::TooDeep(b.resolve(atom).to_string()));
                }
                let atom = b.deref(atom).clone();
                let Some((f, n)) = atom.functor() else {
                    return Ok(Flow::Continue);
                };
                let pred = self.preds.get(&(f, n));
                let on_demand = self.on_demand.get(&(f, n));
                if pred.is_none() && on_demand.is_none() {
                    return Ok(Flow::Continue);
                }
                let first = atom.args().first().map(|a| b.deref(a).clone());
                let first_key = index_key(first.as_ref(), b);
                if let Some(pred) = pred {
                    let flow = self.try_stored(
                        pred,
                        &atom,
                        first_key,
                        &rest,
                        b,
                        depth,
                        limits,
                        steps,
                        on_solution,
                    )?;
                    if flow == Flow::Stop {
                        return Ok(Flow::Stop);
                    }
                }
                let Some(on_demand) = on_demand else {
                    return Ok(Flow::Continue);
                };
                let facts = on_demand_facts(on_demand, (f, n), &atom, b, (first_key, first));
                for fact in facts.iter() {
                    let mark = b.mark();
                    if b.unify_ground(fact, &atom) {
                        let flow = self.solve_cont(&rest, b, depth, limits, steps, on_solution);
                        b.undo(mark);
                        if flow? == Flow::Stop {
                            return Ok(Flow::Stop);
                        }
                    } else {
                        b.undo(mark);
                    }
                }
                Ok(Flow::Continue)
            }
        }
    }

    /// Tries the stored clauses of `pred` on `atom` (its first argument's key
    /// `first_key`), in clause order, each solution continued with `rest`.
    #[allow(clippy::too_many_arguments)]
    fn try_stored(
        &self,
        pred: &Predicate,
        atom: &Term,
        first_key: Option<Key>,
        rest: &Cont<'_>,
        b: &mut Bindings,
        depth: usize,
        limits: StaticLimits,
        steps: &mut u64,
        on_solution: &mut dyn FnMut(&mut Bindings) -> Flow,
    ) -> Result<Flow, StaticError> {
        let mut env = Env::default();
        let mut try_clause = |id: u32, b: &mut Bindings, steps: &mut u64| {
            let clause = &pred.clauses[id as usize];
            let mark = b.mark();
            let unified = if clause.nvars == 0 {
                b.unify_ground(&clause.head, atom)
            } else {
                env.reset(clause.nvars);
                b.unify_pattern(&clause.head, &mut env, atom)
            };
            if !unified {
                b.undo(mark);
                return Ok(Flow::Continue);
            }
            let flow = if clause.body.is_empty() {
                self.solve_cont(rest, b, depth, limits, steps, on_solution)
            } else {
                let body: Vec<StaticGoal> = clause
                    .body
                    .iter()
                    .map(|l| l.to_static_goal(b, &mut env))
                    .collect();
                let inner = Cont {
                    goals: &body,
                    next: Some(rest),
                };
                self.solve_cont(&inner, b, depth + 1, limits, steps, on_solution)
            };
            b.undo(mark);
            flow
        };
        let second_key = match first_key {
            None if pred.clauses.len() > 8 => index_key(atom.args().get(1), b),
            _ => None,
        };
        let index = match (first_key, second_key) {
            (Some(k), _) => Some((&pred.by_first, k)),
            (None, Some(k)) => Some((pred.second_index(), k)),
            (None, None) => None,
        };
        if let Some((index, k)) = index {
            merged(index.hits(&k), &index.open, |id| try_clause(id, b, steps))
        } else {
            for id in 0..pred.clauses.len() as u32 {
                if try_clause(id, b, steps)? == Flow::Stop {
                    return Ok(Flow::Stop);
                }
            }
            Ok(Flow::Continue)
        }
    }

    fn provable_at(
        &self,
        goals: &[StaticGoal],
        b: &mut Bindings,
        depth: usize,
        limits: StaticLimits,
        steps: &mut u64,
    ) -> Result<bool, StaticError> {
        let mark = b.mark();
        let mut found = false;
        let cont = Cont { goals, next: None };
        let r = self.solve_cont(&cont, b, depth, limits, steps, &mut |_| {
            found = true;
            Flow::Stop
        });
        b.undo(mark);
        r.map(|_| found)
    }
}

/// The facts of the on-demand predicate `predicate` that may match `atom` (under `b`),
/// by the most selective index its source keeps: the first two arguments, the first and
/// the third, the second, the first, or none.
fn on_demand_facts(
    on_demand: &OnDemand,
    predicate: (Sym, usize),
    atom: &Term,
    b: &Bindings,
    (first_key, first): (Option<Key>, Option<Term>),
) -> Arc<[Term]> {
    let second = atom.args().get(1).map(|a| b.deref(a).clone());
    let third = atom.args().get(2).map(|a| b.deref(a).clone());
    facts_by_arguments(on_demand, predicate, b, (first_key, first), second, third)
}

/// Argument `a` of a stored atom, its local variables set in `env`, under `b`: `None` for
/// a variable not set.
fn stored_arg(a: &Term, env: &Env, b: &Bindings) -> Option<Term> {
    match a {
        Term::Var(v) => env.get(*v).map(|t| b.deref(t).clone()),
        other => Some(other.clone()),
    }
}

/// [`on_demand_facts`] of an atom whose first three arguments are `first` (with its key),
/// `second` and `third` (`None` past its arity).
fn facts_by_arguments(
    on_demand: &OnDemand,
    predicate: (Sym, usize),
    b: &Bindings,
    (first_key, first): (Option<Key>, Option<Term>),
    second: Option<Term>,
    third: Option<Term>,
) -> Arc<[Term]> {
    let second_key = index_key(second.as_ref(), b);
    let third_key = index_key(third.as_ref(), b);
    match (first_key, second_key, &first, &second) {
        (Some(k1), Some(k2), Some(first), Some(second)) => {
            on_demand.facts_by_first_two(predicate, (k1, k2), (first, second))
        }
        (Some(k1), None, Some(first_t), _)
            if let (Some(k3), Some(third)) = (third_key, &third)
                && let Some(facts) =
                    on_demand.facts_by_first_third(predicate, (k1, k3), (first_t, third)) =>
        {
            facts
        }
        (None, Some(k2), _, _) => second
            .as_ref()
            .and_then(|second| on_demand.facts_by_second(predicate, (k2, second)))
            .unwrap_or_else(|| on_demand.facts(predicate, None)),
        _ => on_demand.facts(predicate, first_key.zip(first.as_ref())),
    }
}
