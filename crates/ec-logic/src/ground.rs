//! Ground atoms written with a world's names: goals (`Delivered(cup, n9)`), fluents that
//! already hold (`Locked(Study)`), facts about a world's elements (`KeyOf(key1, study)`).
//!
//! Unlike inside clauses, where an upper-case name is a variable, every name here is a
//! constant whatever its case, as a world's rooms and objects may be called anything:
//! `Name` or `Name(arg, …)`, each argument an integer, a name (letters, digits, `_`, `#`,
//! `-`, `.`, starting with a letter or `_`), a quoted `'any text'`, or such an atom.

use crate::term::Term;
use crate::theory::ClauseError;

/// Parses `text` as one ground atom. An atom of no arguments is the same whether written
/// `Charged` or `Charged()`: a functor applied to nothing, as a theory's clauses have a
/// fluent, action or predicate of no arguments.
pub fn parse_ground_atom(text: &str) -> Result<Term, ClauseError> {
    let mut p = Parser { text, at: 0 };
    p.blank();
    let t = p.atom(0)?;
    p.blank();
    if p.at < text.len() {
        return Err(p.error("expected the end of the atom"));
    }
    Ok(match t {
        Term::Sym(name) => Term::App(name, crate::Args::from_exact(std::iter::empty())),
        t => t,
    })
}

/// Splits `text` at its top-level commas (those outside parentheses and quotes), with
/// each part's byte offset: a conjunction `A(x), B(y)` into `A(x)` and `B(y)`.
pub fn split_top_level(text: &str) -> Vec<(usize, &str)> {
    let mut parts = Vec::new();
    let (mut depth, mut quoted, mut start) = (0usize, false, 0);
    for (i, c) in text.char_indices() {
        match c {
            '\'' => quoted = !quoted,
            '(' if !quoted => depth += 1,
            ')' if !quoted => depth = depth.saturating_sub(1),
            ',' if !quoted && depth == 0 => {
                parts.push((start, &text[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push((start, &text[start..]));
    parts
}

/// Nesting deeper than this is refused.
const MAX_DEPTH: usize = 64;

struct Parser<'a> {
    text: &'a str,
    at: usize,
}

impl<'a> Parser<'a> {
    fn error(&self, message: &str) -> ClauseError {
        ClauseError {
            offset: self.at,
            message: message.to_owned(),
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.at..].chars().next()
    }

    fn blank(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.at += self.peek().map_or(0, char::len_utf8);
        }
    }

    fn name(&mut self) -> Result<&'a str, ClauseError> {
        if self.peek() == Some('\'') {
            let start = self.at + 1;
            let Some(len) = self.text[start..].find('\'') else {
                return Err(self.error("unterminated quoted name"));
            };
            self.at = start + len + 1;
            return Ok(&self.text[start..start + len]);
        }
        let start = self.at;
        if !self.peek().is_some_and(|c| c.is_alphabetic() || c == '_') {
            return Err(self.error("expected a name"));
        }
        while self
            .peek()
            .is_some_and(|c| c.is_alphanumeric() || matches!(c, '_' | '#' | '-' | '.'))
        {
            self.at += self.peek().map_or(0, char::len_utf8);
        }
        Ok(&self.text[start..self.at])
    }

    fn atom(&mut self, depth: usize) -> Result<Term, ClauseError> {
        if depth > MAX_DEPTH {
            return Err(self.error("nested deeper than 64 levels"));
        }
        let name = self.name()?;
        self.blank();
        if self.peek() != Some('(') {
            return Ok(Term::sym(name));
        }
        self.at += 1;
        let mut args = Vec::new();
        self.blank();
        if self.peek() == Some(')') {
            self.at += 1;
            return Ok(Term::app(name, args));
        }
        loop {
            self.blank();
            args.push(self.argument(depth)?);
            self.blank();
            match self.peek() {
                Some(',') => self.at += 1,
                Some(')') => {
                    self.at += 1;
                    return Ok(Term::app(name, args));
                }
                None => return Err(self.error("expected `,` or a closing `)`")),
                Some(c) => {
                    return Err(self.error(&format!(
                        "`{c}` cannot be part of a name: expected `,` or `)`"
                    )));
                }
            }
        }
    }

    fn argument(&mut self, depth: usize) -> Result<Term, ClauseError> {
        let rest = &self.text[self.at..];
        let digits = rest
            .char_indices()
            .take_while(|&(i, c)| c.is_ascii_digit() || (i == 0 && c == '-'))
            .count();
        if digits > 0 && rest[..digits].chars().any(|c| c.is_ascii_digit()) {
            let next = rest[digits..].chars().next();
            if next.is_none_or(|c| !(c.is_alphanumeric() || c == '_')) {
                let value = rest[..digits]
                    .parse::<i64>()
                    .map_err(|_| self.error("integer out of range"))?;
                self.at += digits;
                return Ok(Term::Int(value));
            }
            return Err(self.error("a name starts with a letter or `_`"));
        }
        self.atom(depth + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_any_case_are_constants() {
        let t = parse_ground_atom(" Delivered( Cup , n9 ) ").unwrap();
        assert_eq!(t.to_string(), "Delivered('Cup', n9)");
        assert!(t.is_ground());
        let t = parse_ground_atom("At(s3#2, 'Big Room', -4, K(x.1))").unwrap();
        assert_eq!(t.args().len(), 4);
        assert_eq!(t.args()[2], Term::Int(-4));
        // An atom of no arguments is one term, with or without its parentheses.
        assert_eq!(parse_ground_atom("Done").unwrap(), Term::app("Done", []));
        assert_eq!(parse_ground_atom("Done()").unwrap().to_string(), "Done()");
        assert_eq!(parse_ground_atom("done").unwrap().to_string(), "done()");
    }

    #[test]
    fn malformed_atoms_say_where() {
        for (text, offset, message) in [
            ("Delivered(cup, ", 15, "expected a name"),
            ("Delivered(cup n9)", 14, "`n` cannot be part of a name"),
            ("Delivered(cup, n9", 17, "closing `)`"),
            ("At(2nd)", 3, "starts with a letter"),
            ("At(n1) x", 7, "end of the atom"),
            ("At('n1)", 3, "unterminated"),
            ("", 0, "expected a name"),
        ] {
            let e = parse_ground_atom(text).unwrap_err();
            assert_eq!(e.offset, offset, "{text}: {}", e.message);
            assert!(e.message.contains(message), "{text}: {}", e.message);
        }
        let deep = format!("{}x{}", "F(".repeat(70), ")".repeat(70));
        assert!(parse_ground_atom(&deep).is_err());
    }

    #[test]
    fn conjunctions_split_at_top_level_commas() {
        let parts: Vec<&str> = split_top_level("A(x, y), not B('a,b'), C")
            .into_iter()
            .map(|p| p.1.trim())
            .collect();
        assert_eq!(parts, ["A(x, y)", "not B('a,b')", "C"]);
    }
}
