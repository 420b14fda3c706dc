//! The clause syntax used inside domain files.
//!
//! One clause per string, in the paper's notation:
//!
//! ```text
//! Happens(GoToNode(N1, N2), T1, T2) <- HoldsAt(Rotation(LR, R), T1), Happens(Turn(N2, LR, R), T1),
//!                                      T1 < T2, HoldsAt(Dist(D), T2), Happens(Goto(N2, D), T2)
//! ```
//!
//! - A name followed by `(` is a functor; `Found()` is a functor with no argument.
//! - Otherwise a name starting with an upper-case letter or `_` is a variable, and a
//!   name starting with a lower-case letter is a constant. `'Any text'` is a constant too.
//! - `<-` (or `:-`, `←`) separates head and body; body literals are separated by `,`
//!   (or `∧`, `&`); `not` (or `¬`, `\+`) negates a literal, as negation by failure.
//! - Comparisons: `<` (between time points: ordering; between integers: less than),
//!   `<=`, `>`, `>=`, `=` (unification), `!=` (not unifiable).
//!
//! The parser reports the byte offset of the first error, which the loader turns into a
//! line and column of the domain file.

use std::fmt;

/// A byte range within the parsed text.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

/// A parsed term, with where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct AstTerm {
    /// What the term is.
    pub kind: AstTermKind,
    /// Where it was written.
    pub span: Span,
}

/// The kinds of parsed term.
#[derive(Clone, Debug, PartialEq)]
pub enum AstTermKind {
    /// A variable; `_` is anonymous.
    Var(String),
    /// A constant.
    Const(String),
    /// An integer.
    Int(i64),
    /// `name(args…)`.
    App(String, Vec<AstTerm>),
}

/// A comparison operator.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum CmpOp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `=`: unification.
    Eq,
    /// `!=`: not unifiable.
    Ne,
}

impl fmt::Display for CmpOp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "=",
            CmpOp::Ne => "!=",
        })
    }
}

/// A parsed literal.
#[derive(Clone, Debug, PartialEq)]
pub struct AstLiteral {
    /// Whether it was written with `not`.
    pub negated: bool,
    /// An atom, or a comparison.
    pub kind: AstLiteralKind,
    /// Where it was written.
    pub span: Span,
}

/// The kinds of parsed literal.
#[derive(Clone, Debug, PartialEq)]
pub enum AstLiteralKind {
    /// `P(args…)`, `HoldsAt(F, T)`, `Happens(A, T)`, …
    Atom(AstTerm),
    /// `X < Y` and the other comparisons.
    Compare(CmpOp, AstTerm, AstTerm),
}

/// A parsed clause `head <- body`.
#[derive(Clone, Debug, PartialEq)]
pub struct AstClause {
    /// The head.
    pub head: AstLiteral,
    /// The body, possibly empty.
    pub body: Vec<AstLiteral>,
}

/// A syntax error at a byte offset.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntaxError {
    /// Byte offset in the parsed text.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Name(String),
    Quoted(String),
    Int(i64),
    LParen,
    RParen,
    Comma,
    Arrow,
    Not,
    Slash,
    Cmp(CmpOp),
    End,
}

impl fmt::Display for Tok {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tok::Name(n) => write!(f, "`{n}`"),
            Tok::Quoted(n) => write!(f, "'{n}'"),
            Tok::Int(i) => write!(f, "`{i}`"),
            Tok::LParen => f.write_str("`(`"),
            Tok::RParen => f.write_str("`)`"),
            Tok::Comma => f.write_str("`,`"),
            Tok::Arrow => f.write_str("`<-`"),
            Tok::Not => f.write_str("`not`"),
            Tok::Slash => f.write_str("`/`"),
            Tok::Cmp(op) => write!(f, "`{op}`"),
            Tok::End => f.write_str("the end of the text"),
        }
    }
}

/// Nesting deeper than this is refused rather than risking the stack.
pub const MAX_NESTING: usize = 64;

struct Lexer<'a> {
    text: &'a str,
    pos: usize,
}

impl<'a> Lexer<'a> {
    fn err(&self, offset: usize, message: impl Into<String>) -> SyntaxError {
        SyntaxError {
            offset,
            message: message.into(),
        }
    }

    fn next(&mut self) -> Result<(Tok, Span), SyntaxError> {
        let bytes = self.text.as_bytes();
        while self.pos < bytes.len() {
            let c = self.text[self.pos..].chars().next().unwrap_or(' ');
            if c.is_whitespace() {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
        let start = self.pos;
        let rest = &self.text[self.pos..];
        let Some(c) = rest.chars().next() else {
            return Ok((Tok::End, Span { start, end: start }));
        };
        let two = |s: &str| rest.starts_with(s);
        let (tok, len) = if two("<-") || two(":-") {
            (Tok::Arrow, 2)
        } else if two("<=") || two("=<") {
            (Tok::Cmp(CmpOp::Le), 2)
        } else if two(">=") {
            (Tok::Cmp(CmpOp::Ge), 2)
        } else if two("!=") || two("\\=") {
            (Tok::Cmp(CmpOp::Ne), 2)
        } else if two("\\+") {
            (Tok::Not, 2)
        } else {
            match c {
                '(' => (Tok::LParen, 1),
                ')' => (Tok::RParen, 1),
                ',' | '&' => (Tok::Comma, 1),
                '∧' => (Tok::Comma, c.len_utf8()),
                '←' => (Tok::Arrow, c.len_utf8()),
                '¬' => (Tok::Not, c.len_utf8()),
                '≠' => (Tok::Cmp(CmpOp::Ne), c.len_utf8()),
                '/' => (Tok::Slash, 1),
                '<' => (Tok::Cmp(CmpOp::Lt), 1),
                '>' => (Tok::Cmp(CmpOp::Gt), 1),
                '=' => (Tok::Cmp(CmpOp::Eq), 1),
                '\'' => return self.quoted(start),
                '-' | '0'..='9' => return self.int(start),
                c if c.is_alphabetic() || c == '_' => {
                    let len = rest
                        .char_indices()
                        .find(|&(_, ch)| !(ch.is_alphanumeric() || ch == '_'))
                        .map_or(rest.len(), |(i, _)| i);
                    let name = &rest[..len];
                    self.pos += len;
                    let tok = if name == "not" {
                        Tok::Not
                    } else {
                        Tok::Name(name.to_owned())
                    };
                    return Ok((
                        tok,
                        Span {
                            start,
                            end: self.pos,
                        },
                    ));
                }
                other => return Err(self.err(start, format!("unexpected character `{other}`"))),
            }
        };
        self.pos += len;
        Ok((
            tok,
            Span {
                start,
                end: self.pos,
            },
        ))
    }

    fn int(&mut self, start: usize) -> Result<(Tok, Span), SyntaxError> {
        let rest = &self.text[start..];
        let mut len = usize::from(rest.starts_with('-'));
        len += rest[len..]
            .find(|c: char| !c.is_ascii_digit())
            .unwrap_or(rest.len() - len);
        let digits = &rest[..len];
        if digits == "-" {
            return Err(self.err(start, "expected a number after `-`"));
        }
        let value: i64 = digits
            .parse()
            .map_err(|_| self.err(start, format!("integer `{digits}` is out of range")))?;
        self.pos = start + len;
        if self.text[self.pos..]
            .chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_')
        {
            return Err(self.err(
                start,
                "a name must start with a letter; write a constant starting with a digit in quotes",
            ));
        }
        Ok((
            Tok::Int(value),
            Span {
                start,
                end: self.pos,
            },
        ))
    }

    fn quoted(&mut self, start: usize) -> Result<(Tok, Span), SyntaxError> {
        let mut out = String::new();
        let mut chars = self.text[start + 1..].char_indices();
        while let Some((i, c)) = chars.next() {
            match c {
                '\'' => {
                    self.pos = start + 1 + i + 1;
                    return Ok((
                        Tok::Quoted(out),
                        Span {
                            start,
                            end: self.pos,
                        },
                    ));
                }
                '\\' => match chars.next() {
                    Some((_, e)) => out.push(e),
                    None => break,
                },
                c => out.push(c),
            }
        }
        Err(self.err(start, "unterminated quoted name"))
    }
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    tok: Tok,
    span: Span,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Result<Parser<'a>, SyntaxError> {
        let mut lexer = Lexer { text, pos: 0 };
        let (tok, span) = lexer.next()?;
        Ok(Parser { lexer, tok, span })
    }

    fn bump(&mut self) -> Result<(Tok, Span), SyntaxError> {
        let (tok, span) = self.lexer.next()?;
        Ok((
            std::mem::replace(&mut self.tok, tok),
            std::mem::replace(&mut self.span, span),
        ))
    }

    fn unexpected(&self, wanted: &str) -> SyntaxError {
        SyntaxError {
            offset: self.span.start,
            message: format!("expected {wanted}, found {}", self.tok),
        }
    }

    fn expect_end(&self) -> Result<(), SyntaxError> {
        if self.tok == Tok::End {
            Ok(())
        } else {
            Err(self.unexpected("the end of the clause"))
        }
    }

    fn term(&mut self, depth: usize) -> Result<AstTerm, SyntaxError> {
        if depth > MAX_NESTING {
            return Err(SyntaxError {
                offset: self.span.start,
                message: format!("terms nested deeper than {MAX_NESTING} levels"),
            });
        }
        let (tok, span) = self.bump()?;
        let kind = match tok {
            Tok::Int(i) => AstTermKind::Int(i),
            Tok::Quoted(name) => AstTermKind::Const(name),
            Tok::Name(name) => {
                if self.tok == Tok::LParen {
                    self.bump()?;
                    let mut args = Vec::new();
                    if self.tok != Tok::RParen {
                        loop {
                            args.push(self.term(depth + 1)?);
                            if self.tok == Tok::Comma {
                                self.bump()?;
                            } else {
                                break;
                            }
                        }
                    }
                    if self.tok != Tok::RParen {
                        return Err(self.unexpected("`,` or `)`"));
                    }
                    let (_, close) = self.bump()?;
                    return Ok(AstTerm {
                        kind: AstTermKind::App(name, args),
                        span: Span {
                            start: span.start,
                            end: close.end,
                        },
                    });
                }
                let first = name.chars().next().unwrap_or('_');
                if first.is_uppercase() || first == '_' {
                    AstTermKind::Var(name)
                } else {
                    AstTermKind::Const(name)
                }
            }
            other => {
                return Err(SyntaxError {
                    offset: span.start,
                    message: format!("expected a term, found {other}"),
                });
            }
        };
        Ok(AstTerm { kind, span })
    }

    fn literal(&mut self) -> Result<AstLiteral, SyntaxError> {
        let start = self.span.start;
        let negated = if self.tok == Tok::Not {
            self.bump()?;
            true
        } else {
            false
        };
        let left = self.term(0)?;
        let (kind, end) = if let Tok::Cmp(op) = self.tok {
            self.bump()?;
            let right = self.term(0)?;
            let end = right.span.end;
            (AstLiteralKind::Compare(op, left, right), end)
        } else {
            let end = left.span.end;
            (AstLiteralKind::Atom(left), end)
        };
        Ok(AstLiteral {
            negated,
            kind,
            span: Span { start, end },
        })
    }
}

/// Parses one clause `head [<- body]`.
pub fn parse_clause(text: &str) -> Result<AstClause, SyntaxError> {
    let mut p = Parser::new(text)?;
    if p.tok == Tok::End {
        return Err(p.unexpected("a clause"));
    }
    let head = p.literal()?;
    let mut body = Vec::new();
    if p.tok == Tok::Arrow {
        p.bump()?;
        loop {
            body.push(p.literal()?);
            if p.tok == Tok::Comma {
                p.bump()?;
            } else {
                break;
            }
        }
        if p.tok != Tok::End {
            return Err(p.unexpected("`,` between literals, or the end of the clause"));
        }
    } else if p.tok != Tok::End {
        return Err(p.unexpected("`<-` or the end of the clause"));
    }
    Ok(AstClause { head, body })
}

/// Parses one term.
pub fn parse_term(text: &str) -> Result<AstTerm, SyntaxError> {
    let mut p = Parser::new(text)?;
    let t = p.term(0)?;
    p.expect_end()?;
    Ok(t)
}

/// Parses one literal, possibly negated (a goal such as `not DoorOpen(d1)`).
pub fn parse_literal(text: &str) -> Result<AstLiteral, SyntaxError> {
    let mut p = Parser::new(text)?;
    let l = p.literal()?;
    p.expect_end()?;
    Ok(l)
}

/// Parses a signature: `Name(a, b)` (argument names only document the arity), `Name()`
/// or `Name/2`. Returns the name and the arity.
pub fn parse_signature(text: &str) -> Result<(String, usize), SyntaxError> {
    let mut p = Parser::new(text)?;
    let (tok, span) = p.bump()?;
    let Tok::Name(name) = tok else {
        return Err(SyntaxError {
            offset: span.start,
            message: format!("expected a name, found {tok}"),
        });
    };
    let arity = match p.tok {
        Tok::Slash => {
            p.bump()?;
            match p.bump()? {
                (Tok::Int(n), _) if n >= 0 => n as usize,
                (t, s) => {
                    return Err(SyntaxError {
                        offset: s.start,
                        message: format!("expected an arity, found {t}"),
                    });
                }
            }
        }
        Tok::LParen => {
            p.bump()?;
            let mut n = 0;
            if p.tok != Tok::RParen {
                loop {
                    p.term(1)?;
                    n += 1;
                    if p.tok == Tok::Comma {
                        p.bump()?;
                    } else {
                        break;
                    }
                }
            }
            if p.tok != Tok::RParen {
                return Err(p.unexpected("`,` or `)`"));
            }
            p.bump()?;
            n
        }
        Tok::End => 0,
        _ => return Err(p.unexpected("`(` or `/`")),
    };
    p.expect_end()?;
    Ok((name, arity))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_formula_six() {
        let c = parse_clause(
            "Happens(GoToNode(N1, N2), T1, T2) <- HoldsAt(Rotation(LR, R), T1) ∧ \
             Happens(Turn(N2, LR, R), T1) ∧ T1 < T2 ∧ HoldsAt(Dist(D), T2) ∧ Happens(Goto(N2, D), T2)",
        )
        .unwrap();
        assert_eq!(c.body.len(), 5);
        assert!(matches!(
            c.body[2].kind,
            AstLiteralKind::Compare(CmpOp::Lt, _, _)
        ));
    }

    #[test]
    fn variables_constants_and_functors() {
        let t = parse_term("F(X, n1, Found(), 'Big Room', -3, _)").unwrap();
        let AstTermKind::App(name, args) = t.kind else {
            panic!()
        };
        assert_eq!(name, "F");
        let kinds: Vec<_> = args.into_iter().map(|a| a.kind).collect();
        assert_eq!(
            kinds,
            vec![
                AstTermKind::Var("X".into()),
                AstTermKind::Const("n1".into()),
                AstTermKind::App("Found".into(), vec![]),
                AstTermKind::Const("Big Room".into()),
                AstTermKind::Int(-3),
                AstTermKind::Var("_".into()),
            ]
        );
    }

    #[test]
    fn errors_carry_offsets() {
        let e = parse_clause("Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X) T)").unwrap_err();
        assert_eq!(e.offset, 47);
        assert!(e.message.contains("expected `,` or `)`"), "{}", e.message);
        let e = parse_clause("At(x) <-").unwrap_err();
        assert_eq!(e.offset, 8);
        let deep = format!("{}x{}", "f(".repeat(100), ")".repeat(100));
        assert!(
            parse_term(&deep)
                .unwrap_err()
                .message
                .contains("nested deeper")
        );
    }

    #[test]
    fn signatures() {
        assert_eq!(parse_signature("At(room)").unwrap(), ("At".into(), 1));
        assert_eq!(parse_signature("Go/2").unwrap(), ("Go".into(), 2));
        assert_eq!(parse_signature("Found()").unwrap(), ("Found".into(), 0));
        assert!(parse_signature("Go(").is_err());
    }
}
