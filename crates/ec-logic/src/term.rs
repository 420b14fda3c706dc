//! Terms of the event-calculus language: constants, integers, variables, time points
//! and compound terms.

use crate::symbol::Sym;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::ops::Deref;

/// A variable: an index into a [`Bindings`](crate::Bindings) store at run time, or into a
/// clause's own variables while the clause is stored in a theory.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(pub u32);

/// A time point of a narrative. [`TimePoint::START`] is the initial time (the time of
/// `Initially`); the planner makes the others as it abduces events.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TimePoint(pub u32);

impl TimePoint {
    /// The initial time point, written `0` in domain files.
    pub const START: TimePoint = TimePoint(0);
}

/// A term.
#[derive(Clone, PartialEq, Eq, Hash)]
pub enum Term {
    /// A logic variable.
    Var(Var),
    /// A constant such as `n1`, `left` or `cup`.
    Sym(Sym),
    /// An integer such as `150`.
    Int(i64),
    /// A time point.
    Time(TimePoint),
    /// A compound term `f(t1, …, tn)`; also fluents and actions such as `AtNode(n1)`.
    App(Sym, Args),
}

/// The arguments of a compound term: shared and immutable, behind one pointer (their
/// number is stored with them), so that a [`Term`] is two words, not three. Cloning
/// counts a reference; equal pointers are equal arguments without a look at them.
#[derive(Clone)]
pub struct Args(triomphe::ThinArc<(), Term>);

impl Args {
    /// Arguments from an iterator that knows its length.
    pub fn from_exact(items: impl ExactSizeIterator<Item = Term>) -> Args {
        Args(triomphe::ThinArc::from_header_and_iter((), items))
    }
}

impl Deref for Args {
    type Target = [Term];

    #[inline]
    fn deref(&self) -> &[Term] {
        &self.0.slice
    }
}

impl PartialEq for Args {
    #[inline]
    fn eq(&self, other: &Args) -> bool {
        std::ptr::eq(self.as_ptr(), other.as_ptr()) || self[..] == other[..]
    }
}

impl Eq for Args {}

impl Hash for Args {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self[..].hash(state);
    }
}

impl FromIterator<Term> for Args {
    fn from_iter<I: IntoIterator<Item = Term>>(items: I) -> Args {
        let items = items.into_iter();
        match items.size_hint() {
            // Mapped slices and vectors say their length: written in place.
            (low, Some(high)) if low == high => Args::from_exact(Exact { items, left: low }),
            _ => {
                let items: smallvec::SmallVec<[Term; 8]> = items.collect();
                Args::from_exact(items.into_iter())
            }
        }
    }
}

/// An iterator whose size hint is exact, as an [`ExactSizeIterator`].
struct Exact<I> {
    items: I,
    left: usize,
}

impl<I: Iterator<Item = Term>> Iterator for Exact<I> {
    type Item = Term;

    #[inline]
    fn next(&mut self) -> Option<Term> {
        let t = self.items.next()?;
        self.left -= 1;
        Some(t)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.left, Some(self.left))
    }
}

impl<I: Iterator<Item = Term>> ExactSizeIterator for Exact<I> {}

impl From<Vec<Term>> for Args {
    fn from(items: Vec<Term>) -> Args {
        Args::from_exact(items.into_iter())
    }
}

impl From<&[Term]> for Args {
    fn from(items: &[Term]) -> Args {
        Args::from_exact(items.iter().cloned())
    }
}

impl fmt::Debug for Args {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl Term {
    /// A constant.
    pub fn sym(name: &str) -> Term {
        Term::Sym(Sym::new(name))
    }

    /// A compound term `functor(args…)`.
    pub fn app(functor: &str, args: impl IntoIterator<Item = Term>) -> Term {
        Term::App(Sym::new(functor), args.into_iter().collect())
    }

    /// The functor and arity of a compound term or constant, used to index clauses.
    #[inline]
    pub fn functor(&self) -> Option<(Sym, usize)> {
        match self {
            Term::App(f, args) => Some((*f, args.len())),
            Term::Sym(s) => Some((*s, 0)),
            _ => None,
        }
    }

    /// The arguments of a compound term (empty for anything else).
    pub fn args(&self) -> &[Term] {
        match self {
            Term::App(_, args) => args,
            _ => &[],
        }
    }

    /// Whether the term contains no variable.
    pub fn is_ground(&self) -> bool {
        match self {
            Term::Var(_) => false,
            Term::App(_, args) => args.iter().all(Term::is_ground),
            _ => true,
        }
    }

    /// Calls `f` on every variable of the term.
    pub fn for_each_var(&self, f: &mut impl FnMut(Var)) {
        match self {
            Term::Var(v) => f(*v),
            Term::App(_, args) => args.iter().for_each(|a| a.for_each_var(f)),
            _ => {}
        }
    }

    /// The integer, if this term is one.
    pub fn as_int(&self) -> Option<i64> {
        match self {
            Term::Int(i) => Some(*i),
            _ => None,
        }
    }

    /// The constant's name, if this term is a constant.
    pub fn as_sym(&self) -> Option<Sym> {
        match self {
            Term::Sym(s) => Some(*s),
            _ => None,
        }
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Term::Var(v) => write!(f, "_G{}", v.0),
            Term::Sym(s) => {
                let name = s.as_str();
                if needs_quotes(name) {
                    write!(f, "'{}'", name.replace('\\', "\\\\").replace('\'', "\\'"))
                } else {
                    f.write_str(name)
                }
            }
            Term::Int(i) => write!(f, "{i}"),
            Term::Time(t) => write!(f, "t{}", t.0),
            Term::App(s, args) => {
                write!(f, "{s}(")?;
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{a}")?;
                }
                f.write_str(")")
            }
        }
    }
}

impl fmt::Debug for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// Whether a constant must be written quoted to read back as the same constant.
fn needs_quotes(name: &str) -> bool {
    let mut chars = name.chars();
    match chars.next() {
        Some(c) if c.is_ascii_lowercase() => {}
        _ => return true,
    }
    !chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::BuildHasher;

    #[test]
    fn arguments_are_the_same_however_they_are_collected() {
        let items = [Term::sym("n1"), Term::Int(3), Term::Var(Var(0))];
        let exact: Args = items.iter().cloned().collect();
        // A filter does not know its length: the arguments are gathered first.
        let counted: Args = items.iter().filter(|_| true).cloned().collect();
        let from_slice = Args::from(&items[..]);
        assert_eq!(&exact[..], &items[..]);
        assert_eq!(exact, counted);
        assert_eq!(exact, from_slice);
        let state = std::collections::hash_map::RandomState::new();
        assert_eq!(state.hash_one(&exact), state.hash_one(&counted));
        let shorter: Args = items[..2].iter().filter(|_| true).cloned().collect();
        assert_ne!(exact, shorter);
        assert_eq!(shorter.len(), 2);
    }
}
