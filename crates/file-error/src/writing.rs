//! Writing a file whole or not at all.

use crate::FileError;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file beside it, renamed into place: a
/// failure leaves neither a partial file nor the temporary one.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let tmp = path.with_file_name(format!(
        ".{}.tmp",
        path.file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned())
    ));
    let failed = |e: std::io::Error| FileError::whole(path, format!("cannot write: {e}"));
    std::fs::write(&tmp, bytes).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        failed(e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        failed(e)
    })
}
