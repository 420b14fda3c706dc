//! Reading a file of bounded size: a file larger than its kind may be is refused before
//! it is read.

use crate::FileError;
use crate::location::line_col;
use std::path::Path;

/// Reads a text file of at most `limit` bytes; `what` names the kind of file in the
/// message about a larger one ("a scene file"). A file that is not UTF-8 is an error at
/// the first byte that is not.
pub fn read_capped(path: &Path, limit: u64, what: &str) -> Result<String, FileError> {
    let bytes = read_capped_bytes(path, limit, what)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let before = String::from_utf8_lossy(&e.as_bytes()[..valid]);
        FileError::at(
            path,
            line_col(&before, before.len()),
            "the file is not valid UTF-8",
        )
    })
}

/// [`read_capped`] for a binary file: its bytes.
pub fn read_capped_bytes(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, FileError> {
    let size = std::fs::metadata(path)
        .map_err(|e| cannot_read(path, e))?
        .len();
    if size > limit {
        return Err(FileError::whole(
            path,
            format!("{size} bytes is more than {what} may have ({limit})"),
        ));
    }
    std::fs::read(path).map_err(|e| cannot_read(path, e))
}

fn cannot_read(path: &Path, e: std::io::Error) -> FileError {
    FileError::whole(path, format!("cannot read: {e}"))
}
