//! Waiting for Symbolica's thread allowance instead of crashing.
//!
//! An unlicensed Symbolica allows one thread per user machine-wide: a second *process* of the
//! same user that touches it while another is alive aborts (SIGABRT), whatever its environment
//! says. Cargo runs build scripts in parallel and users start several `kane derive` runs at
//! once, so every kane entry point that can reach Symbolica ([`System::new`](crate::System::new),
//! [`number`](crate::number), [`Number::to_atom`](crate::Number::to_atom), a tree's dense
//! form, the zoo through them) calls [`acquire`] first: an exclusive OS file lock, held until the
//! process exits. A second process blocks there, says once on stderr what it waits for, and
//! proceeds when the first is done.
//!
//! The lock covers the processes Symbolica's rule covers: its file is keyed on the **user id**
//! (not `$USER`, `$HOME` or `$TMPDIR`, which differ between processes of one user: a build
//! script, a shell, a CI step) and lives at a fixed path, `/tmp/kane-symbolica-<uid>.lock`.
//! The file must be a regular file owned by that user: a symlink, a FIFO or another user's
//! file there is passed over (opened without following links or blocking), and the same name
//! in `/var/tmp`, then `/dev/shm`, is used instead, so another user can neither hold nor
//! block a user's derivations; when no directory has a usable file, the error names the
//! first.
//!
//! The lock only coordinates kane processes; another Symbolica program running at the same time
//! can still make one of them abort (Symbolica's rule, not kane's). A program that calls
//! Symbolica directly (an [`Atom`](crate::Atom) built before any kane call) should call
//! [`acquire`] first.

use crate::error::{KaneError, Result};
use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static LOCK: OnceLock<std::result::Result<File, KaneError>> = OnceLock::new();

/// The directories the lock file may live in, in the order they are tried: fixed paths, never
/// the environment's temporary directory, so every process of a user finds the same file.
const DIRECTORIES: [&str; 3] = ["/tmp", "/var/tmp", "/dev/shm"];

/// This process's user id (the real one: the one Symbolica's per-user rule counts).
fn user_id() -> u32 {
    // SAFETY: getuid has no preconditions and cannot fail.
    unsafe { libc::getuid() }
}

/// The lock file of this user in `dir`: `kane-symbolica-<uid>.lock`.
fn lock_in(dir: &str) -> PathBuf {
    Path::new(dir).join(format!("kane-symbolica-{}.lock", user_id()))
}

/// The lock file this process would use first: `kane-symbolica-<uid>.lock` in `/tmp`.
pub fn lock_path() -> PathBuf {
    lock_in(DIRECTORIES[0])
}

/// Block until this process holds the allowance (idempotent; held until the process exits).
/// A process that has to wait says so once on stderr, naming the lock file.
pub fn acquire() -> Result<()> {
    let r = LOCK.get_or_init(|| {
        let (path, file) = first_usable()?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                eprintln!(
                    "kane: waiting for another kane process of this user to finish with Symbolica \
                     (one process at a time, Symbolica's licence rule; lock {})",
                    path.display()
                );
                file.lock().map_err(|e| KaneError::io("locking", &path, e))?;
            }
            Err(TryLockError::Error(e)) => return Err(KaneError::io("locking", &path, e)),
        }
        Ok(file)
    });
    r.as_ref().map(|_| ()).map_err(Clone::clone)
}

/// The lock file in the first of [`DIRECTORIES`] where it is (or can be made) this user's own
/// regular file. Another user who plants a file of that name in `/tmp` (sticky: the victim
/// cannot remove it) moves every process of the victim to the next directory alike, since
/// each sees the same planted file; only a file planted between two of the victim's
/// processes starting could split them.
fn first_usable() -> Result<(PathBuf, File)> {
    let mut refused = None;
    for dir in DIRECTORIES {
        let path = lock_in(dir);
        match open(&path) {
            Ok(file) => return Ok((path, file)),
            Err(e) => {
                refused.get_or_insert(e);
            }
        }
    }
    Err(refused.expect("at least one directory"))
}

/// [`acquire`] for the infallible entry points ([`Number::to_atom`](crate::Number::to_atom)):
/// a failure to take the lock is said once on stderr, and the process goes on unprotected.
pub fn acquire_or_warn() {
    static WARNED: std::sync::Once = std::sync::Once::new();
    if let Err(e) = acquire() {
        WARNED.call_once(|| eprintln!("kane: {e}; a concurrent kane process may make this one abort"));
    }
}

/// Open (creating it if need be) the lock file, refusing a symlink and a file that is not this
/// user's own regular file.
fn open(path: &Path) -> Result<File> {
    use std::os::unix::fs::{MetadataExt, OpenOptionsExt};
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .mode(0o600)
        // No following a planted symlink; no blocking on a planted FIFO before its type is seen.
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC | libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| KaneError::io("opening Symbolica's lock file", path, e))?;
    let meta = file.metadata().map_err(|e| KaneError::io("inspecting Symbolica's lock file", path, e))?;
    if !meta.file_type().is_file() || meta.uid() != user_id() {
        let e = std::io::Error::other(format!(
            "the lock file is not a regular file owned by user {} (owner {}); remove it",
            user_id(),
            meta.uid()
        ));
        return Err(KaneError::io("opening Symbolica's lock file", path, e));
    }
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lock_path_ignores_the_environment() {
        let before = lock_path();
        let saved: Vec<_> = ["TMPDIR", "USER", "HOME"].map(|k| (k, std::env::var_os(k))).into();
        // SAFETY: this test binary's tests run one at a time (RUST_TEST_THREADS=1), and the
        // variables are restored before the test ends.
        unsafe {
            std::env::set_var("TMPDIR", "/nonexistent-kane-tmp");
            std::env::set_var("USER", "someone-else");
            std::env::set_var("HOME", "/nonexistent-kane-home");
        }
        let during = lock_path();
        for (k, v) in saved {
            // SAFETY: as above.
            unsafe {
                match v {
                    Some(v) => std::env::set_var(k, v),
                    None => std::env::remove_var(k),
                }
            }
        }
        assert_eq!(during, before);
        assert!(before.to_string_lossy().ends_with(&format!("kane-symbolica-{}.lock", user_id())));
    }

    #[test]
    fn a_fifo_is_refused_as_the_lock_file_without_blocking() {
        let dir = std::env::temp_dir().join(format!("kane-lock-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("fifo.lock");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        // Opening it for writing without O_NONBLOCK would wait for a reader for ever.
        let err = open(&fifo).unwrap_err().to_string();
        assert!(err.contains("lock file"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_symlink_is_refused_as_the_lock_file() {
        let dir = std::env::temp_dir().join(format!("kane-lock-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (target, link) = (dir.join("target"), dir.join("link.lock"));
        std::fs::write(&target, "keep").unwrap();
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let err = open(&link).unwrap_err().to_string();
        assert!(err.contains("lock file"), "{err}");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
