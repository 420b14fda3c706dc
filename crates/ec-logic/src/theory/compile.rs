//! Compiling a clause of the domain language into the theory's stored forms: an effect
//! axiom, a compound action's definition, an initial fluent, a static fact or rule —
//! with the checks that make a theory well formed (declared names, time points, a
//! definition's body within its interval).

use super::*;

pub(super) fn err<T>(span: Span, message: impl Into<String>) -> Result<T, ClauseError> {
    Err(ClauseError {
        offset: span.start,
        message: message.into(),
    })
}

pub(super) enum Compiled {
    Effect(EffectAxiom),
    Decomposition(Decomposition),
    Initially(Term),
    Static(StaticClause),
}

/// Checks that every time point of a definition's body lies within the definition's
/// interval: the body's orderings (`T1 < T2`, and each compound sub-action's start before
/// its end) lead from the start `interval.0` to it, and from it to the end `interval.1`.
/// A sub-action that could run past the end (or begin before the start) would make the
/// compound action's interval a lie about when its parts happen.
pub(super) fn within_interval(
    body: &[Literal],
    (start, end): (Var, Var),
    written: &[AstLiteral],
    names: &[String],
) -> Result<(), ClauseError> {
    let var_of = |t: &Term| match t {
        Term::Var(v) => Some(*v),
        _ => None,
    };
    let times = |l: &Literal| -> Vec<Var> {
        let ts: Vec<&Term> = match l {
            Literal::HoldsAt { time, .. } => vec![time],
            Literal::Happens { start, end, .. } => vec![start, end],
            Literal::Before { earlier, later } => vec![earlier, later],
            Literal::NotClipped { from, to, .. } => vec![from, to],
            Literal::Static { .. } | Literal::Compare { .. } => Vec::new(),
        };
        ts.into_iter().filter_map(var_of).collect()
    };
    let n = names.len();
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    after[start.0 as usize].push(end.0 as usize);
    for l in body {
        let edge = match l {
            Literal::Before { earlier, later } => var_of(earlier).zip(var_of(later)),
            Literal::Happens { start, end, .. } => var_of(start).zip(var_of(end)),
            _ => None,
        };
        if let Some((a, b)) = edge {
            after[a.0 as usize].push(b.0 as usize);
        }
    }
    let reach = |from: usize, next: &dyn Fn(usize) -> Vec<usize>| {
        let mut seen = vec![false; n];
        let mut stack = vec![from];
        seen[from] = true;
        while let Some(v) = stack.pop() {
            for w in next(v) {
                if !seen[w] {
                    seen[w] = true;
                    stack.push(w);
                }
            }
        }
        seen
    };
    let from_start = reach(start.0 as usize, &|v| after[v].clone());
    let to_end = reach(end.0 as usize, &|v| {
        (0..n).filter(|&u| after[u].contains(&v)).collect()
    });
    // The time points outside, with the literal each is first met in; the one reported is
    // where a chain of orderings stops (no time point before it, or none after it), else
    // the first.
    let mut outside: Vec<(usize, &AstLiteral, bool)> = Vec::new();
    for (l, ast) in body.iter().zip(written) {
        for v in times(l) {
            let i = v.0 as usize;
            if (!from_start[i] || !to_end[i]) && !outside.iter().any(|o| o.0 == i) {
                outside.push((i, ast, !from_start[i]));
            }
        }
    }
    let stops = |&(i, _, early): &(usize, &AstLiteral, bool)| {
        if early {
            !after.iter().any(|a| a.contains(&i))
        } else {
            after[i].is_empty()
        }
    };
    let Some(&(i, ast, early)) = outside.iter().find(|o| stops(o)).or(outside.first()) else {
        return Ok(());
    };
    let (side, bound) = if early {
        ("after its start", start)
    } else {
        ("before its end", end)
    };
    err(
        ast.span,
        format!(
            "time point `{}` is not ordered {side} `{}`: the body's orderings must place every sub-action and condition within the definition's interval",
            names[i], names[bound.0 as usize]
        ),
    )
}

pub(super) struct Compiler<'t> {
    pub(super) theory: &'t Theory,
    pub(super) vars: Vec<String>,
    pub(super) by_name: HashMap<String, Var>,
    pub(super) time_vars: HashSet<Var>,
}

impl Theory {
    pub(super) fn compile_clause(
        &self,
        ast: &AstClause,
        origin: Origin,
    ) -> Result<Compiled, ClauseError> {
        let mut c = Compiler::new(self);
        c.collect_times(ast)?;
        let head = &ast.head;
        if head.negated {
            return err(head.span, "a clause head cannot be negated");
        }
        let AstLiteralKind::Atom(h) = &head.kind else {
            return err(head.span, "a clause head must be an atom, not a comparison");
        };
        let AstTermKind::App(name, args) = &h.kind else {
            // A static fact of no arguments may be written bare (`powered`).
            if let AstTermKind::Const(name) = &h.kind
                && self.kind_of(Sym::new(name), 0) == Some(NameKind::Static)
            {
                return c.static_clause(h, &ast.body).map(Compiled::Static);
            }
            return err(
                h.span,
                "a clause head must be an atom such as `Initiates(A, F, T)`",
            );
        };
        match (name.as_str(), args.len()) {
            ("Initiates" | "Terminates", 3) => {
                let kind = if name == "Initiates" {
                    EffectKind::Initiates
                } else {
                    EffectKind::Terminates
                };
                c.effect_axiom(kind, args, &ast.body, origin)
                    .map(Compiled::Effect)
            }
            ("Happens", 3) => c
                .definition(args, &ast.body, origin)
                .map(Compiled::Decomposition),
            ("Initially", 1) => {
                if !ast.body.is_empty() {
                    return err(ast.body[0].span, "`Initially(F)` takes no body");
                }
                let f = c.fluent(&args[0])?;
                if !f.is_ground() {
                    return err(args[0].span, "an initial fluent must be ground");
                }
                Ok(Compiled::Initially(f))
            }
            (n, _) if RESERVED.contains(&n) => err(
                h.span,
                format!("`{n}` cannot head a clause with {} arguments", args.len()),
            ),
            _ => c.static_clause(h, &ast.body).map(Compiled::Static),
        }
    }
}

pub(super) const RESERVED: &[&str] = &[
    "HoldsAt",
    "Happens",
    "Initiates",
    "Terminates",
    "Initially",
    "Clipped",
    "Declipped",
];

impl<'t> Compiler<'t> {
    pub(super) fn new(theory: &'t Theory) -> Self {
        Compiler {
            theory,
            vars: Vec::new(),
            by_name: HashMap::default(),
            time_vars: HashSet::default(),
        }
    }

    pub(super) fn var(&mut self, name: &str) -> Var {
        if name != "_"
            && let Some(v) = self.by_name.get(name)
        {
            return *v;
        }
        let v = Var(self.vars.len() as u32);
        self.vars.push(name.to_owned());
        if name != "_" {
            self.by_name.insert(name.to_owned(), v);
        }
        v
    }

    /// First pass: which variable names are time points (arguments in time positions).
    pub(super) fn collect_times(&mut self, ast: &AstClause) -> Result<(), ClauseError> {
        let mut names = HashSet::default();
        for lit in std::iter::once(&ast.head).chain(&ast.body) {
            if let AstLiteralKind::Atom(t) = &lit.kind
                && let AstTermKind::App(name, args) = &t.kind
            {
                let positions: &[usize] = match (name.as_str(), args.len()) {
                    ("HoldsAt", 2) => &[1],
                    ("Happens", 2) => &[1],
                    ("Happens", 3) => &[1, 2],
                    ("Initiates" | "Terminates", 3) => &[2],
                    ("Clipped" | "Declipped", 3) => &[0, 2],
                    _ => &[],
                };
                for &p in positions {
                    if let AstTermKind::Var(v) = &args[p].kind {
                        names.insert(v.clone());
                    }
                }
            }
        }
        for n in names {
            let v = self.var(&n);
            self.time_vars.insert(v);
        }
        Ok(())
    }

    pub(super) fn time_var(&mut self, t: &AstTerm) -> Result<Var, ClauseError> {
        match &t.kind {
            AstTermKind::Var(name) if name != "_" => Ok(self.var(name)),
            _ => err(t.span, "expected a time-point variable such as `T`"),
        }
    }

    pub(super) fn time(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        match &t.kind {
            AstTermKind::Int(0) => Ok(Term::Time(TimePoint::START)),
            AstTermKind::Var(name) if name != "_" => Ok(Term::Var(self.var(name))),
            _ => err(
                t.span,
                "expected a time point: a variable, or `0` for the initial time",
            ),
        }
    }

    pub(super) fn term(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        Ok(match &t.kind {
            AstTermKind::Var(name) => {
                let v = self.var(name);
                if self.time_vars.contains(&v) {
                    return err(
                        t.span,
                        format!(
                            "`{name}` is a time point here and cannot also be used as an ordinary term"
                        ),
                    );
                }
                Term::Var(v)
            }
            AstTermKind::Const(c) => Term::Sym(Sym::new(c)),
            AstTermKind::Int(i) => Term::Int(*i),
            AstTermKind::App(f, args) => {
                let args = args
                    .iter()
                    .map(|a| self.term(a))
                    .collect::<Result<Vec<_>, _>>()?;
                Term::App(Sym::new(f), args.into())
            }
        })
    }

    pub(super) fn named(
        &mut self,
        t: &AstTerm,
        want: &[NameKind],
        what: &str,
    ) -> Result<Term, ClauseError> {
        let (name, arity) = match &t.kind {
            AstTermKind::App(f, a) => (f.as_str(), a.len()),
            AstTermKind::Const(c) => (c.as_str(), 0),
            AstTermKind::Var(_) => return self.term(t),
            AstTermKind::Int(_) => {
                return err(t.span, format!("expected {what}, found an integer"));
            }
        };
        let sym = Sym::new(name);
        match self.theory.kind_of(sym, arity) {
            // A fluent, action or predicate of no arguments is one term however written
            // (`found`, `Found()`): a functor applied to nothing.
            Some(k) if want.contains(&k) && arity == 0 => {
                Ok(Term::App(sym, crate::Args::from_exact(std::iter::empty())))
            }
            Some(k) if want.contains(&k) => self.term(t),
            Some(k) => err(
                t.span,
                format!("expected {what}, but `{name}/{arity}` is a {k}"),
            ),
            None => match self.theory.names_any_arity.get(&sym) {
                Some(arities) => err(
                    t.span,
                    format!(
                        "`{name}` takes {} argument{}, not {arity}",
                        arities
                            .iter()
                            .map(|a| a.to_string())
                            .collect::<Vec<_>>()
                            .join(" or "),
                        if arities == &[1] { "" } else { "s" }
                    ),
                ),
                None => err(
                    t.span,
                    format!(
                        "unknown {} `{name}/{arity}`: declare it first",
                        what.trim_start_matches("an ").trim_start_matches("a ")
                    ),
                ),
            },
        }
    }

    pub(super) fn action(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        if matches!(t.kind, AstTermKind::Var(_)) {
            return err(
                t.span,
                "the action of an axiom must be written out, not a variable",
            );
        }
        self.named(
            t,
            &[
                NameKind::Action(ActionKind::Primitive),
                NameKind::Action(ActionKind::Compound),
            ],
            "an action",
        )
    }

    pub(super) fn fluent(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        self.named(t, &[NameKind::Fluent], "a fluent")
    }

    pub(super) fn static_atom(&mut self, t: &AstTerm) -> Result<Term, ClauseError> {
        if matches!(t.kind, AstTermKind::Var(_)) {
            return err(t.span, "expected a literal, found a variable");
        }
        self.named(t, &[NameKind::Static], "a static predicate")
    }

    pub(super) fn literal(&mut self, lit: &AstLiteral) -> Result<Literal, ClauseError> {
        match &lit.kind {
            AstLiteralKind::Compare(op, l, r) => {
                let lt = matches!(&l.kind, AstTermKind::Var(n) if self.by_name.get(n).is_some_and(|v| self.time_vars.contains(v)));
                let rt = matches!(&r.kind, AstTermKind::Var(n) if self.by_name.get(n).is_some_and(|v| self.time_vars.contains(v)));
                if lt || rt {
                    if !(lt && rt) {
                        return err(
                            lit.span,
                            "a time point can only be compared with another time point",
                        );
                    }
                    if *op != CmpOp::Lt && *op != CmpOp::Gt {
                        return err(lit.span, "time points are ordered with `<` only");
                    }
                    if lit.negated {
                        return err(
                            lit.span,
                            "an ordering cannot be negated; write the opposite ordering",
                        );
                    }
                    let (a, b) = (self.time(l)?, self.time(r)?);
                    let (earlier, later) = if *op == CmpOp::Lt { (a, b) } else { (b, a) };
                    return Ok(Literal::Before { earlier, later });
                }
                Ok(Literal::Compare {
                    op: *op,
                    left: self.term(l)?,
                    right: self.term(r)?,
                    positive: !lit.negated,
                })
            }
            AstLiteralKind::Atom(t) => {
                if let AstTermKind::App(name, args) = &t.kind {
                    match (name.as_str(), args.len()) {
                        ("HoldsAt", 2) => {
                            return Ok(Literal::HoldsAt {
                                fluent: self.fluent(&args[0])?,
                                time: self.time(&args[1])?,
                                positive: !lit.negated,
                            });
                        }
                        ("Happens", 2 | 3) => {
                            if lit.negated {
                                return err(lit.span, "`not Happens(…)` is not supported");
                            }
                            let action = self.action(&args[0])?;
                            let kind = self.theory.action_kind(&action);
                            let start = self.time(&args[1])?;
                            let end = if args.len() == 3 {
                                self.time(&args[2])?
                            } else {
                                start.clone()
                            };
                            match (kind, args.len()) {
                                (Some(ActionKind::Primitive), 3) => {
                                    return err(
                                        lit.span,
                                        "a primitive action happens at one instant: write `Happens(A, T)`",
                                    );
                                }
                                (Some(ActionKind::Compound), 2) => {
                                    return err(
                                        lit.span,
                                        "a compound action happens over an interval: write `Happens(A, T1, T2)`",
                                    );
                                }
                                _ => {}
                            }
                            return Ok(Literal::Happens { action, start, end });
                        }
                        ("Clipped", 3) => {
                            if !lit.negated {
                                return err(
                                    lit.span,
                                    "only `not Clipped(T1, F, T2)` may appear in a body",
                                );
                            }
                            return Ok(Literal::NotClipped {
                                from: self.time(&args[0])?,
                                fluent: self.fluent(&args[1])?,
                                to: self.time(&args[2])?,
                            });
                        }
                        (n, k) if RESERVED.contains(&n) => {
                            return err(
                                t.span,
                                format!("`{n}` with {k} arguments cannot appear in a body"),
                            );
                        }
                        _ => {}
                    }
                }
                Ok(Literal::Static {
                    atom: self.static_atom(t)?,
                    positive: !lit.negated,
                })
            }
        }
    }

    /// `Initiates(A, F, T) <- body` or `Terminates(…)`: the body's `HoldsAt` literals at
    /// the event's time `T`, its other literals static ones and comparisons.
    pub(super) fn effect_axiom(
        &mut self,
        kind: EffectKind,
        args: &[AstTerm],
        written: &[AstLiteral],
        origin: Origin,
    ) -> Result<EffectAxiom, ClauseError> {
        let action = self.action(&args[0])?;
        let fluent = self.fluent(&args[1])?;
        let time = self.time_var(&args[2])?;
        let mut body = Vec::new();
        for lit in written {
            let l = self.literal(lit)?;
            match &l {
                Literal::HoldsAt { time: t, .. } if *t == Term::Var(time) => {}
                Literal::HoldsAt { .. } => {
                    return err(
                        lit.span,
                        format!(
                            "a precondition must hold at the event's time `{}`",
                            self.vars[time.0 as usize]
                        ),
                    );
                }
                Literal::Static { .. } | Literal::Compare { .. } => {}
                _ => {
                    return err(
                        lit.span,
                        "the body of an effect axiom holds only HoldsAt, static and comparison literals",
                    );
                }
            }
            body.push(l);
        }
        Ok(EffectAxiom {
            kind,
            action,
            fluent,
            time,
            body,
            nvars: self.vars.len(),
            origin,
        })
    }

    /// `Happens(A, T1, T2) <- body`: a compound action's definition, its body within its
    /// interval.
    pub(super) fn definition(
        &mut self,
        args: &[AstTerm],
        written: &[AstLiteral],
        origin: Origin,
    ) -> Result<Decomposition, ClauseError> {
        let action = self.action(&args[0])?;
        if self.theory.action_kind(&action) != Some(ActionKind::Compound) {
            return err(
                args[0].span,
                format!(
                    "only a compound action is defined by `Happens(A, T1, T2) <- …`; `{}` is primitive",
                    action
                        .functor()
                        .map_or(String::new(), |(f, n)| format!("{f}/{n}"))
                ),
            );
        }
        let start = self.time_var(&args[1])?;
        let end = self.time_var(&args[2])?;
        if start == end {
            return err(
                args[2].span,
                "a compound action's start and end must be different variables",
            );
        }
        let body = written
            .iter()
            .map(|l| self.literal(l))
            .collect::<Result<Vec<_>, _>>()?;
        within_interval(&body, (start, end), written, &self.vars)?;
        Ok(Decomposition {
            action,
            start,
            end,
            body,
            nvars: self.vars.len(),
            var_names: self.vars.clone(),
            origin,
        })
    }

    /// A static fact or rule, its body static atoms and comparisons.
    pub(super) fn static_clause(
        &mut self,
        head: &AstTerm,
        written: &[AstLiteral],
    ) -> Result<StaticClause, ClauseError> {
        let atom = self.static_atom(head)?;
        let mut body = Vec::new();
        for lit in written {
            let l = self.literal(lit)?;
            if !matches!(l, Literal::Static { .. } | Literal::Compare { .. }) {
                return err(
                    lit.span,
                    "a static rule's body holds only static atoms and comparisons",
                );
            }
            body.push(l);
        }
        Ok(StaticClause {
            head: atom,
            body,
            nvars: self.vars.len(),
        })
    }
}
