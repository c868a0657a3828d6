//! Reading a robot's description file (URDF, MJCF): a regular file, bounded in length, read
//! before Symbolica's lock is taken.

use crate::error::{KaneError, Result};
use std::path::Path;

/// The largest robot description file read, in bytes (16 MiB: the largest robots of
/// example-robot-data and the MuJoCo Menagerie are under 1 MiB). A longer file, or a device
/// that never ends, is refused once this much is read.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// The text of the file at `path` (at most [`MAX_FILE_BYTES`]), and the name its errors give
/// it; `refuse(source_name, problem)` is the format's error for a file that is not one. Only a
/// regular file is read (opened without blocking, so a FIFO or a device is refused by name
/// instead of waiting).
pub(crate) fn read(path: &Path, refuse: impl Fn(String, String) -> KaneError) -> Result<(String, String)> {
    use std::io::Read;
    use std::os::unix::fs::OpenOptionsExt;
    let io = |e| KaneError::Io { path: path.to_path_buf(), action: "reading", source: std::sync::Arc::new(e) };
    let mut text = String::new();
    let file = std::fs::OpenOptions::new().read(true).custom_flags(libc::O_NONBLOCK).open(path).map_err(io)?;
    let source = path.display().to_string();
    if !file.metadata().map_err(io)?.is_file() {
        return Err(refuse(source, "is not a regular file (a directory, a FIFO or a device)".into()));
    }
    file.take(MAX_FILE_BYTES + 1).read_to_string(&mut text).map_err(io)?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(refuse(source, format!("is longer than {} MiB", MAX_FILE_BYTES >> 20)));
    }
    Ok((source, text))
}
