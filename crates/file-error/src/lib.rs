//! # file-error — where a file is wrong, and files read and written safely
//!
//! Every reader of the project (domain files, world files, maps, scenes, change sets,
//! plan files) reports a [`FileError`]: the file, and the 1-based line and column where
//! the format has them, printed `file:line:column: message` as compilers do.
//! [`location`] finds positions in a text (of a byte offset, of a quoted name, of a RON
//! error) and reads RON and JSON with them; [`plain_ron`] reads the plain part of RON
//! fast; [`reading`] reads files of a bounded size; [`writing`] writes a file whole or
//! not at all.
//!
//! ```
//! use file_error::{FileError, location, reading, writing};
//! use std::path::Path;
//!
//! #[derive(serde::Deserialize, Debug)]
//! struct Door {
//!     width: f64,
//! }
//!
//! let text = "(\n  width: \"wide\",\n)";
//! let e: FileError = location::parse_ron::<Door>(text, Path::new("door.ron")).unwrap_err();
//! assert_eq!((e.line, e.column), (2, 9));
//! assert!(e.to_string().starts_with("door.ron:2:9: "));
//!
//! let dir = std::env::temp_dir().join(format!("file-error-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("note.txt");
//! writing::write_atomically(&path, b"hello\n").unwrap();
//! assert_eq!(reading::read_capped(&path, 1024, "a note").unwrap(), "hello\n");
//! let big = reading::read_capped(&path, 3, "a note").unwrap_err();
//! assert_eq!(big.message, "6 bytes is more than a note may have (3)");
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

#![forbid(unsafe_code)]

pub mod location;
pub mod plain_ron;
pub mod reading;
pub mod writing;

use std::fmt;
use std::path::{Path, PathBuf};

/// An error in an input file: the file, and where in it when the format has positions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileError {
    /// The file concerned.
    pub file: PathBuf,
    /// 1-based line, 0 when the error concerns the whole file.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// What is wrong.
    pub message: String,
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

    /// An error at `(line, column)` of `file` (`(0, 0)`: the whole file).
    pub fn at(
        file: &Path,
        (line, column): (usize, usize),
        message: impl Into<String>,
    ) -> FileError {
        FileError {
            file: file.to_owned(),
            line,
            column,
            message: message.into(),
        }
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
