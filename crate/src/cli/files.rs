//! Reading and writing files for the subcommands, with messages that name the file.

use planlab::io::{self, LoadError};
use std::path::Path;

/// The file's text; the error names the file and says what went wrong.
pub fn read_text(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    io::decode(&bytes)
        .map(str::to_owned)
        .map_err(|e| located(path, e))
}

/// A load error prefixed with the file it is about.
pub fn located(path: &Path, e: LoadError) -> String {
    format!("{}: {e}", path.display())
}

/// Writes `text` to `path`, or to standard output when the path is `-`.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    if path == Path::new("-") {
        print!("{text}");
        return Ok(());
    }
    std::fs::write(path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))
}
