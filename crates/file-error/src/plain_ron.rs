//! A fast reader of plain RON: the RON the project writes, and most that people write.
//!
//! The `ron` crate's reader spends most of a large world file's time between tokens
//! (about 150 instructions a byte on a 100,000-node world). This reader takes the part
//! of RON such files use — structs in parentheses without their name, lists, pairs,
//! strings without escapes, decimal numbers, `true` and `false`, `Some(…)` and `None`,
//! line and block comments, trailing commas — straight into serde's visitors, and gives
//! up (`None`) at anything else: an escape, a raw string, a struct's name, an enum, a
//! map, an attribute, a value a type does not take, a field it does not know, a syntax
//! error. [`crate::location::parse_ron`] then reads the text with `ron`, so what is read
//! and every error reported are `ron`'s: where this reader gives a value, it is the value
//! `ron` gives.

use serde::de::{self, DeserializeOwned, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// The value of `text`, when it is plain RON that `T` takes; `None` otherwise.
pub fn from_str<T: DeserializeOwned>(text: &str) -> Option<T> {
    let mut reader = Reader {
        src: text.as_bytes(),
        text,
        at: 0,
        depth: 0,
    };
    let value = T::deserialize(&mut reader).ok()?;
    reader.skip_space().ok()?;
    (reader.at == text.len()).then_some(value)
}

/// Why the reader gave up: never shown (the text is read again with `ron`).
#[derive(Debug)]
pub struct NotPlain;

impl fmt::Display for NotPlain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("not plain RON")
    }
}

impl std::error::Error for NotPlain {}

impl de::Error for NotPlain {
    fn custom<M: fmt::Display>(_: M) -> NotPlain {
        NotPlain
    }
}

type Result<T> = std::result::Result<T, NotPlain>;

struct Reader<'t> {
    src: &'t [u8],
    text: &'t str,
    at: usize,
    /// Lists, pairs, structs and options open around the reader; past [`MAX_DEPTH`] it
    /// gives up, so that it never reads a text `ron` refuses as nested too deeply.
    depth: usize,
}

/// Half `ron`'s default recursion limit (128): `ron` counts a list, pair or struct and
/// the element or field value inside it, two for each this reader counts.
const MAX_DEPTH: usize = 64;

impl<'t> Reader<'t> {
    fn peek(&self) -> Option<u8> {
        self.src.get(self.at).copied()
    }

    /// Skips spaces, tabs, line ends and comments (block comments nest, as in `ron`).
    fn skip_space(&mut self) -> Result<()> {
        loop {
            match self.peek() {
                Some(b' ' | b'\t' | b'\n' | b'\r') => self.at += 1,
                Some(b'/') => match self.src.get(self.at + 1) {
                    Some(b'/') => {
                        self.at = self.src[self.at..]
                            .iter()
                            .position(|&c| c == b'\n')
                            .map_or(self.src.len(), |i| self.at + i);
                    }
                    Some(b'*') => {
                        self.at += 2;
                        let mut depth = 1;
                        while depth > 0 {
                            match (self.peek(), self.src.get(self.at + 1)) {
                                (None, _) => return Err(NotPlain),
                                (Some(b'*'), Some(b'/')) => {
                                    depth -= 1;
                                    self.at += 2;
                                }
                                (Some(b'/'), Some(b'*')) => {
                                    depth += 1;
                                    self.at += 2;
                                }
                                _ => self.at += 1,
                            }
                        }
                    }
                    _ => return Err(NotPlain),
                },
                _ => return Ok(()),
            }
        }
    }

    /// Skips space, then `c` if it is next.
    fn eat(&mut self, c: u8) -> Result<bool> {
        self.skip_space()?;
        if self.peek() == Some(c) {
            self.at += 1;
            Ok(true)
        } else {
            Ok(false)
        }
    }

    fn expect(&mut self, c: u8) -> Result<()> {
        if self.eat(c)? { Ok(()) } else { Err(NotPlain) }
    }

    /// Opens a list, pair, struct or option with `c`.
    fn open(&mut self, c: u8) -> Result<()> {
        self.expect(c)?;
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(NotPlain);
        }
        Ok(())
    }

    /// Closes what [`Reader::open`] opened, with `c`.
    fn close(&mut self, c: u8) -> Result<()> {
        self.expect(c)?;
        self.depth -= 1;
        Ok(())
    }

    /// An identifier of ASCII letters, digits and `_` (not a raw one: `r#…`).
    fn identifier(&mut self) -> Result<&'t str> {
        self.skip_space()?;
        let start = self.at;
        match self.peek() {
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {}
            _ => return Err(NotPlain),
        }
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            self.at += 1;
        }
        // A letter beyond ASCII continues an identifier in `ron`.
        if self.peek().is_some_and(|c| !c.is_ascii()) {
            return Err(NotPlain);
        }
        Ok(&self.text[start..self.at])
    }

    /// A string in double quotes without escapes.
    fn string(&mut self) -> Result<&'t str> {
        self.skip_space()?;
        if self.peek() != Some(b'"') {
            return Err(NotPlain);
        }
        let start = self.at + 1;
        let len = self.src[start..]
            .iter()
            .position(|&c| c == b'"' || c == b'\\')
            .ok_or(NotPlain)?;
        if self.src[start + len] == b'\\' {
            return Err(NotPlain);
        }
        self.at = start + len + 1;
        Ok(&self.text[start..start + len])
    }

    /// The characters `ron` reads as a number's, from here (after space): decimal digits
    /// with a sign, a point and an exponent, nothing else (no `+`, `_`, base, suffix,
    /// `inf` or `NaN`).
    fn number(&mut self, fraction: bool) -> Result<&'t str> {
        self.skip_space()?;
        let start = self.at;
        let is_number_char =
            |c: u8| c.is_ascii_digit() || matches!(c, b'e' | b'E' | b'.' | b'+' | b'-' | b'_');
        let end = self.src[start..]
            .iter()
            .position(|&c| !is_number_char(c))
            .map_or(self.src.len(), |i| start + i);
        let token = &self.src[start..end];
        if !plain_number(token, fraction)
            || self.src.get(end).is_some_and(|c| c.is_ascii_alphabetic())
        {
            return Err(NotPlain);
        }
        self.at = end;
        Ok(&self.text[start..end])
    }

    /// After an element of a list, pair or struct: a comma, or the end `close` next.
    fn after_element(&mut self, close: u8) -> Result<()> {
        if self.eat(b',')? {
            return Ok(());
        }
        self.skip_space()?;
        if self.peek() == Some(close) {
            Ok(())
        } else {
            Err(NotPlain)
        }
    }
}

/// Whether `token` is `-?d+(.d+)?([eE][+-]?d+)?` (with a fraction or exponent only
/// when `fraction`), d+ a run of digits (an integer's without a leading zero).
fn plain_number(token: &[u8], fraction: bool) -> bool {
    let digits = |s: &[u8]| s.iter().take_while(|c| c.is_ascii_digit()).count();
    let mut i = usize::from(token.first() == Some(&b'-'));
    let whole = digits(&token[i..]);
    if whole == 0 || !fraction && whole > 1 && token[i] == b'0' {
        return false;
    }
    i += whole;
    if fraction && token.get(i) == Some(&b'.') {
        let n = digits(&token[i + 1..]);
        if n == 0 {
            return false;
        }
        i += 1 + n;
    }
    if fraction && matches!(token.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(token.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let n = digits(&token[i..]);
        if n == 0 {
            return false;
        }
        i += n;
    }
    i == token.len()
}

impl<'de> de::Deserializer<'de> for &mut Reader<'de> {
    type Error = NotPlain;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value> {
        Err(NotPlain)
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        match self.identifier()? {
            "true" => visitor.visit_bool(true),
            "false" => visitor.visit_bool(false),
            _ => Err(NotPlain),
        }
    }

    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        let n: i64 = self.number(false)?.parse().map_err(|_| NotPlain)?;
        visitor.visit_i64(n)
    }

    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        let n: u64 = self.number(false)?.parse().map_err(|_| NotPlain)?;
        visitor.visit_u64(n)
    }

    fn deserialize_i8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_i64(visitor)
    }

    fn deserialize_i16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_i64(visitor)
    }

    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_i64(visitor)
    }

    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_u64(visitor)
    }

    fn deserialize_u16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_u64(visitor)
    }

    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_u64(visitor)
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        // `ron` parses the same characters with the same function.
        let x: f64 = self.number(true)?.parse().map_err(|_| NotPlain)?;
        visitor.visit_f64(x)
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        visitor.visit_borrowed_str(self.string()?)
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.deserialize_str(visitor)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        match self.identifier()? {
            "None" => visitor.visit_none(),
            "Some" => {
                self.open(b'(')?;
                let value = visitor.visit_some(&mut *self)?;
                self.eat(b',')?;
                self.close(b')')?;
                Ok(value)
            }
            _ => Err(NotPlain),
        }
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        self.open(b'[')?;
        let value = visitor.visit_seq(Elements {
            reader: self,
            close: b']',
        })?;
        self.close(b']')?;
        Ok(value)
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value> {
        self.open(b'(')?;
        let value = visitor.visit_seq(Elements {
            reader: self,
            close: b')',
        })?;
        self.close(b')')?;
        Ok(value)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value> {
        // `ron` reads the standard library's ranges in a syntax of their own.
        if name.starts_with("Range") {
            return Err(NotPlain);
        }
        self.open(b'(')?;
        let value = visitor.visit_map(Fields { reader: self })?;
        self.close(b')')?;
        Ok(value)
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        visitor.visit_borrowed_str(self.identifier()?)
    }

    serde::forward_to_deserialize_any! {
        i128 u128 f32 char bytes byte_buf unit unit_struct newtype_struct
        tuple_struct map enum ignored_any
    }
}

/// The elements of a list or a pair, up to `close`.
struct Elements<'r, 'de> {
    reader: &'r mut Reader<'de>,
    close: u8,
}

impl<'de> SeqAccess<'de> for Elements<'_, 'de> {
    type Error = NotPlain;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>> {
        self.reader.skip_space()?;
        if self.reader.peek() == Some(self.close) {
            return Ok(None);
        }
        let value = seed.deserialize(&mut *self.reader)?;
        self.reader.after_element(self.close)?;
        Ok(Some(value))
    }
}

/// The fields of a struct, up to its `)`.
struct Fields<'r, 'de> {
    reader: &'r mut Reader<'de>,
}

impl<'de> MapAccess<'de> for Fields<'_, 'de> {
    type Error = NotPlain;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>> {
        self.reader.skip_space()?;
        if self.reader.peek() == Some(b')') {
            return Ok(None);
        }
        seed.deserialize(&mut *self.reader).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value> {
        self.reader.expect(b':')?;
        let value = seed.deserialize(&mut *self.reader)?;
        self.reader.after_element(b')')?;
        Ok(value)
    }
}

#[cfg(test)]
mod tests;
