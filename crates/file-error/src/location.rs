//! Positions in a text: of a byte offset, of a quoted name, of a RON error.

use crate::FileError;
use std::path::Path;

/// 1-based line and column (in characters) of byte `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// Where each line of a text starts, for a reader that locates many offsets in it:
/// [`line_col`] by a search of the lines instead of a count from the text's start.
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The lines of `text`.
    pub fn new(text: &str) -> LineIndex {
        let ends = text.bytes().enumerate().filter(|&(_, c)| c == b'\n');
        LineIndex {
            starts: std::iter::once(0).chain(ends.map(|(i, _)| i + 1)).collect(),
        }
    }

    /// [`line_col`] of byte `offset` in `text`, the text indexed.
    pub fn line_col(&self, text: &str, offset: usize) -> (usize, usize) {
        let offset = offset.min(text.len());
        let line = self.starts.partition_point(|&start| start <= offset);
        let start = self.starts[line - 1];
        (line, text[start..offset].chars().count() + 1)
    }
}

/// 1-based line and column (in characters) of the `nth` (0-based) occurrence of
/// `"name"` (with its quotes) in `text`, counting from the field `section` when given and
/// found; `(0, 0)` when there is no such occurrence.
pub fn locate_quoted(text: &str, section: Option<&str>, name: &str, nth: usize) -> (usize, usize) {
    let start = section.map_or(0, |section| {
        [format!("{section}:"), format!("\"{section}\":")]
            .iter()
            .filter_map(|k| text.find(k.as_str()))
            .min()
            .unwrap_or(0)
    });
    let quoted = format!("\"{name}\"");
    match text[start..].match_indices(&quoted).nth(nth) {
        Some((i, _)) => line_col(text, start + i),
        None => (0, 0),
    }
}

/// Parses RON text into `T`; a syntax or type error gives the line and column in `path`.
/// Plain RON is read by [`crate::plain_ron`], the rest (and every error) by the `ron`
/// crate: the value is the same either way.
pub fn parse_ron<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<T, FileError> {
    if let Some(value) = crate::plain_ron::from_str(text) {
        return Ok(value);
    }
    ron::Options::default()
        .from_str(text)
        .map_err(|e| ron_error(e, path))
}

/// Parses JSON text into `T`; a syntax or type error gives the line and column in `path`.
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<T, FileError> {
    serde_json::from_str(text).map_err(|e| {
        let m = e.to_string();
        // serde_json ends its message with " at line L column C": the position is kept
        // apart.
        let message = m
            .rsplit_once(" at line ")
            .map_or(m.clone(), |(head, _)| head.to_owned());
        FileError::at(path, (e.line(), e.column()), message)
    })
}

/// A RON error of the file at `path`, at its position.
pub fn ron_error(e: ron::error::SpannedError, path: &Path) -> FileError {
    FileError::at(
        path,
        (e.span.start.line, e.span.start.col),
        e.code.to_string(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_index_finds_what_counting_from_the_start_does() {
        let text = "(\n  a: [\"Ö(x)\"],\n\n  // é\n  b: [\"ü ü\"],\n)\n";
        let index = LineIndex::new(text);
        for offset in (0..=text.len() + 2).filter(|&i| i > text.len() || text.is_char_boundary(i)) {
            assert_eq!(
                index.line_col(text, offset),
                line_col(text, offset),
                "{offset}"
            );
        }
    }

    #[test]
    fn positions_count_characters_from_one() {
        assert_eq!(line_col("ab\ncé d", 7), (2, 4));
        assert_eq!(line_col("ab", 99), (1, 3));
        let text = "(a: [\"x\"],\n b: [\"y\", \"x\", \"x\"])";
        assert_eq!(locate_quoted(text, Some("b"), "x", 0), (2, 11));
        assert_eq!(locate_quoted(text, Some("b"), "x", 1), (2, 16));
        assert_eq!(locate_quoted(text, None, "x", 0), (1, 6));
        assert_eq!(locate_quoted(text, None, "z", 0), (0, 0));
    }
}
