//! Reading a model file's text: only a regular file is opened.
//!
//! Opening a FIFO for reading blocks until a writer opens it, and reading a character device
//! such as `/dev/zero` never ends; either would hang `Model::from_file` (in Python, with the
//! GIL held, deaf to Ctrl-C). So the file's type is asked first (`metadata` follows symbolic
//! links, so a link to a regular file is read). A file swapped for a FIFO between the two
//! calls would still block; nothing short of a non-blocking open (not in `std`) closes that.

use std::fs;
use std::path::Path;

use crate::error::{Error, Result};

/// The text of the regular file at `path`; any other kind of file, a missing or unreadable
/// one, or one that is not UTF-8 is an [`Error::InvalidModel`] naming the path.
pub(super) fn read_model_file(path: &Path) -> Result<String> {
    let source_name = path.display().to_string();
    let invalid = |reason: String| Error::InvalidModel {
        source_name: source_name.clone(),
        path: String::new(),
        line: None,
        column: None,
        snippet: None,
        reason,
    };
    let kind = fs::metadata(path)
        .map_err(|e| invalid(format!("cannot read the file: {e}")))?
        .file_type();
    if !kind.is_file() {
        return Err(invalid(format!(
            "not a regular file ({}): a model file is read whole, from a file that ends",
            kind_name(&kind)
        )));
    }
    fs::read_to_string(path).map_err(|e| invalid(format!("cannot read the file: {e}")))
}

/// What a file that is not a regular one is, in words.
fn kind_name(kind: &fs::FileType) -> &'static str {
    if kind.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
    }
    "a special file"
}
