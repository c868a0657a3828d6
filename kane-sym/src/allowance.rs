//! Waiting for Symbolica's thread allowance instead of crashing.
//!
//! An unlicensed Symbolica allows one thread per user machine-wide: a second *process* that
//! touches it while another is alive aborts. Cargo runs build scripts in parallel and users
//! start several `kane-derive` runs at once, so every kane process takes an exclusive OS file
//! lock before its first Symbolica call and holds it until it exits. A second process blocks
//! here until the first is done, then proceeds.
//!
//! The lock only coordinates kane processes; another Symbolica program running at the same time
//! can still make one of them abort (Symbolica's rule, not kane's).

use crate::error::{KaneError, Result};
use std::fs::{File, OpenOptions};
use std::path::PathBuf;
use std::sync::OnceLock;

static LOCK: OnceLock<std::result::Result<File, KaneError>> = OnceLock::new();

/// The lock file: one per user, in the system's temporary directory.
pub fn lock_path() -> PathBuf {
    let user = std::env::var("USER").or_else(|_| std::env::var("LOGNAME")).unwrap_or_else(|_| "user".into());
    let user: String = user.chars().filter(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '-').collect();
    std::env::temp_dir().join(format!("kane-symbolica-{user}.lock"))
}

/// Block until this process holds the allowance (idempotent; held until the process exits).
pub fn acquire() -> Result<()> {
    let r = LOCK.get_or_init(|| {
        let path = lock_path();
        let file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(|e| KaneError::io("opening Symbolica's lock file", &path, e))?;
        file.lock().map_err(|e| KaneError::io("locking", &path, e))?;
        Ok(file)
    });
    r.as_ref().map(|_| ()).map_err(Clone::clone)
}
