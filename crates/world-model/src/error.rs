//! The error of every input this crate reads: the file, and the line and column where the
//! format has them.

use std::fmt;
use std::path::{Path, PathBuf};

/// An error in an input file (map YAML, map image, world file).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileError {
    /// The file concerned.
    pub file: PathBuf,
    /// 1-based line, 0 when not applicable.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// Reads a text file of at most `limit` bytes; `what` names the kind of file in the
/// message about a larger one ("a scene file").
pub fn read_capped(path: &Path, limit: u64, what: &str) -> Result<String, FileError> {
    check_size(path, limit, what)?;
    std::fs::read_to_string(path).map_err(|e| cannot_read(path, e))
}

/// [`read_capped`] for a binary file: its bytes.
pub fn read_capped_bytes(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, FileError> {
    check_size(path, limit, what)?;
    std::fs::read(path).map_err(|e| cannot_read(path, e))
}

fn cannot_read(path: &Path, e: std::io::Error) -> FileError {
    FileError::whole(path, format!("cannot read: {e}"))
}

fn check_size(path: &Path, limit: u64, what: &str) -> Result<(), FileError> {
    let size = std::fs::metadata(path)
        .map_err(|e| cannot_read(path, e))?
        .len();
    if size > limit {
        return Err(FileError::whole(
            path,
            format!("{size} bytes is more than {what} may have ({limit})"),
        ));
    }
    Ok(())
}

/// Parses RON text into `T`; a syntax or type error gives the line and column in `path`.
pub fn parse_ron<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<T, FileError> {
    ron::Options::default()
        .from_str(text)
        .map_err(|e| FileError {
            file: path.to_owned(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
}

impl FileError {
    /// An error about the whole file (no position).
    pub fn whole(file: &Path, message: impl Into<String>) -> FileError {
        FileError {
            file: file.to_owned(),
            line: 0,
            column: 0,
            message: message.into(),
        }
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
        Some((i, _)) => {
            let before = &text[..start + i];
            let line = before.matches('\n').count() + 1;
            let column = before[before.rfind('\n').map_or(0, |k| k + 1)..]
                .chars()
                .count()
                + 1;
            (line, column)
        }
        None => (0, 0),
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file.display(), self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file.display(),
                self.line,
                self.column,
                self.message
            )
        }
    }
}

impl std::error::Error for FileError {}
