//! Files written so that nothing is lost: every output of a command as one batch.
//!
//! [`write_all`] takes all the files a command produces (modules, pages, a report) and
//!
//! 1. refuses two outputs that name the same file, compared by their directory with symbolic
//!    links and `..` resolved plus their file name, so `out/a.rs` and `out/../out/a.rs` clash
//!    ([`KaneError::SameOutput`]);
//! 2. refuses, by name, a destination that exists and is not a regular file (a symbolic link,
//!    a directory, a FIFO, a socket, a device), before opening it: nothing is followed,
//!    replaced or read, so a planted link does not redirect the write and a FIFO or
//!    `/dev/stdout` does not block ([`KaneError::NotARegularFile`]). A regular file that
//!    already holds the new contents is left untouched (its modification time too, so Cargo
//!    rebuilds nothing);
//! 3. writes every changed file to a temporary created exclusively (`O_CREAT | O_EXCL`, an
//!    unpredictable name starting with `.kane-`) in its destination's directory, with the old
//!    file's permissions, and syncs it to disk. If one of these steps fails (disk full, a
//!    file-size limit, an I/O error), every temporary is removed, and so is every directory
//!    the batch created: no destination has changed;
//! 4. renames every temporary over its destination, then syncs the directories.
//!
//! During steps 3 and 4 the termination signals a user or a supervisor sends (SIGINT,
//! SIGTERM, SIGHUP, SIGQUIT) are held: they are noted by a handler and raised again once the
//! batch is complete or cleaned up, so the process still ends (or runs its own handler), but
//! without leaving a temporary behind. SIGXFSZ is ignored meanwhile, so that a file-size
//! limit is an error (`EFBIG`) instead of a death. Dispositions are per process (a signal
//! mask would cover only the calling thread, and a signal sent to the process may be handled
//! by any thread), so batches of one process take turns; a signal the process ignores stays
//! ignored.
//!
//! What is guaranteed: every destination holds its old contents or its new ones, each whole;
//! a failure before the renames (any error of steps 1–3, a panic, one of those signals)
//! changes no destination and leaves no temporary. What is not: the batch is not one atomic
//! step of the file system. A rename that fails part way (a destination replaced by a
//! directory meanwhile), SIGKILL or a power loss during step 4 can leave some destinations
//! new and the others old; SIGKILL or a power loss during step 3 can leave a `.kane-*.tmp`
//! file, which nothing reads and which may be deleted. Directories are synced on a best-effort
//! basis (not every file system can). A destination swapped for a link between the check and
//! the rename is replaced by the rename, never followed.

use crate::error::{KaneError, Result};
use std::fs::{self, File, Metadata};
use std::io::{ErrorKind, Read, Write};
use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
use std::path::{Component, Path, PathBuf};

/// Write every `(path, contents)` of `files` as one batch (see the module documentation);
/// returns, for each file in order, whether it changed. Nothing is written unless every
/// destination passed the checks, and nothing is replaced unless every file was written.
pub fn write_all<P: AsRef<Path>, C: AsRef<[u8]>>(files: &[(P, C)]) -> Result<Vec<bool>> {
    write_with(files, &mut || {})
}

/// The checks of [`write_all`] alone (steps 1 and 2: no two outputs name one file, none is
/// something other than a regular file), for a command to run before a long computation of
/// what it will write. Nothing is opened, read or written.
pub fn check<P: AsRef<Path>>(paths: &[P]) -> Result<()> {
    destinations(paths.iter().map(AsRef::as_ref)).map(drop)
}

/// [`write_all`], calling `after_temporary` once each temporary is written and synced (the
/// tests raise a signal there).
fn write_with<P: AsRef<Path>, C: AsRef<[u8]>>(
    files: &[(P, C)],
    after_temporary: &mut dyn FnMut(),
) -> Result<Vec<bool>> {
    let destinations = destinations(files.iter().map(|(p, _)| p.as_ref()))?;
    let mut changed = Vec::with_capacity(files.len());
    for (d, (_, contents)) in destinations.iter().zip(files) {
        changed.push(!d.holds(contents.as_ref())?);
    }
    let todo: Vec<(&Destination<'_>, &[u8])> = destinations
        .iter()
        .zip(files)
        .zip(&changed)
        .filter(|(_, changed)| **changed)
        .map(|((d, (_, contents)), _)| (d, contents.as_ref()))
        .collect();
    if !todo.is_empty() {
        let _held = signals::Held::new();
        replace_all(&todo, after_temporary)?;
    }
    Ok(changed)
}

/// One output's destination, checked.
struct Destination<'a> {
    /// As given.
    path: &'a Path,
    /// Its directory as given (`.` for a bare file name).
    dir: &'a Path,
    /// The regular file there now, if any.
    old: Option<Metadata>,
}

/// Check every path (steps 1 and 2 of [`write_all`]).
fn destinations<'a>(paths: impl Iterator<Item = &'a Path>) -> Result<Vec<Destination<'a>>> {
    let mut seen: std::collections::HashMap<PathBuf, &Path> = std::collections::HashMap::new();
    let mut out = Vec::new();
    for path in paths {
        let name = path.file_name().ok_or_else(|| {
            KaneError::io("writing", path, std::io::Error::new(ErrorKind::InvalidInput, "the path names no file"))
        })?;
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if let Some(first) = seen.insert(resolved(dir)?.join(name), path) {
            return Err(KaneError::SameOutput { first: first.into(), second: path.into() });
        }
        out.push(Destination { path, dir, old: existing(path)? });
    }
    Ok(out)
}

/// `dir` with symbolic links and `..` resolved: its longest existing ancestor canonicalised,
/// then the components that do not exist yet (which hold no links) applied as written.
fn resolved(dir: &Path) -> Result<PathBuf> {
    let mut missing = Vec::new();
    let mut at = dir;
    loop {
        let probe = if at.as_os_str().is_empty() { Path::new(".") } else { at };
        match fs::canonicalize(probe) {
            Ok(mut base) => {
                for c in missing.iter().rev() {
                    match c {
                        Component::ParentDir => drop(base.pop()),
                        Component::Normal(n) => base.push(n),
                        _ => {}
                    }
                }
                return Ok(base);
            }
            Err(e) if e.kind() == ErrorKind::NotFound => match (at.components().next_back(), at.parent()) {
                (Some(last), Some(parent)) => {
                    missing.push(last);
                    at = parent;
                }
                _ => return Err(KaneError::io("resolving", dir, e)),
            },
            Err(e) => return Err(KaneError::io("resolving", dir, e)),
        }
    }
}

/// The regular file at `path`, if there is one; anything else that exists there is refused by
/// name, without following or opening it.
fn existing(path: &Path) -> Result<Option<Metadata>> {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(Some(m)),
        Ok(m) => Err(KaneError::NotARegularFile { path: path.into(), kind: kind(m.file_type()) }),
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(None),
        Err(e) => Err(KaneError::io("checking", path, e)),
    }
}

/// What a file that is not a regular one is, for the error.
fn kind(t: fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "FIFO";
        } else if t.is_socket() {
            return "socket";
        } else if t.is_char_device() {
            return "character device";
        } else if t.is_block_device() {
            return "block device";
        }
    }
    if t.is_symlink() {
        "symbolic link"
    } else if t.is_dir() {
        "directory"
    } else {
        "special file"
    }
}

impl Destination<'_> {
    /// Whether the destination holds `contents` already. Only a regular file of the right
    /// length is read, opened without following a link and without blocking (a FIFO swapped
    /// in since the check), and refused if it is no longer a regular file once open.
    fn holds(&self, contents: &[u8]) -> Result<bool> {
        let Some(old) = &self.old else { return Ok(false) };
        if old.len() != contents.len() as u64 {
            return Ok(false);
        }
        let reading = |e| KaneError::io("reading", self.path, e);
        let file = open_no_follow(self.path).map_err(reading)?;
        let meta = file.metadata().map_err(reading)?;
        if !meta.file_type().is_file() {
            return Err(KaneError::NotARegularFile { path: self.path.into(), kind: kind(meta.file_type()) });
        }
        // At most one byte more than `contents`: a file that grew since is not read whole.
        let mut bytes = Vec::with_capacity(contents.len() + 1);
        file.take(contents.len() as u64 + 1).read_to_end(&mut bytes).map_err(reading)?;
        Ok(bytes == contents)
    }
}

/// Open `path` for reading, refusing a symbolic link and never waiting for a writer.
fn open_no_follow(path: &Path) -> std::io::Result<File> {
    let mut options = fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    options.open(path)
}

/// Steps 3 and 4 of [`write_all`] for the files that change. Every temporary and every
/// directory created is removed on the way out of an error (by their guards' `Drop`).
fn replace_all(todo: &[(&Destination<'_>, &[u8])], after_temporary: &mut dyn FnMut()) -> Result<()> {
    let dirs = Created::dirs(todo.iter().map(|(d, _)| d.dir))?;
    let mut temporaries = Vec::with_capacity(todo.len());
    for (d, contents) in todo {
        temporaries.push(Temporary::write(d, contents)?);
        after_temporary();
    }
    for (t, (d, _)) in temporaries.iter_mut().zip(todo) {
        t.rename_onto(d.path)?;
    }
    dirs.keep();
    for dir in todo.iter().map(|(d, _)| d.dir).collect::<std::collections::BTreeSet<_>>() {
        sync_dir(dir);
    }
    Ok(())
}

/// The directories a batch created, removed again (deepest first, only if empty) unless the
/// batch completed.
struct Created(Vec<PathBuf>);

impl Created {
    /// Create every missing directory among `dirs`, noting each one made.
    fn dirs<'a>(dirs: impl Iterator<Item = &'a Path>) -> Result<Created> {
        let mut created = Created(Vec::new());
        for dir in dirs {
            let missing: Vec<&Path> =
                dir.ancestors().take_while(|a| !a.as_os_str().is_empty() && !a.exists()).collect();
            for a in missing.into_iter().rev() {
                match fs::create_dir(a) {
                    Ok(()) => created.0.push(a.to_path_buf()),
                    Err(e) if e.kind() == ErrorKind::AlreadyExists && a.is_dir() => {}
                    Err(e) => return Err(KaneError::io("creating", a, e)),
                }
            }
        }
        Ok(created)
    }

    /// The batch completed: keep the directories.
    fn keep(mut self) {
        self.0.clear();
    }
}

impl Drop for Created {
    fn drop(&mut self) {
        for dir in self.0.iter().rev() {
            let _ = fs::remove_dir(dir);
        }
    }
}

/// The process's file-mode creation mask, as Linux reports it (`Umask:` in
/// `/proc/self/status`; reading it by setting it would race with other threads creating
/// files), or the usual `022` where it is not reported.
fn umask() -> u32 {
    let status = fs::read_to_string("/proc/self/status").unwrap_or_default();
    let line = status.lines().find_map(|l| l.strip_prefix("Umask:"));
    line.and_then(|v| u32::from_str_radix(v.trim(), 8).ok()).unwrap_or(0o022)
}

/// A temporary file beside its destination, removed when dropped unless renamed onto it.
struct Temporary(Option<PathBuf>);

impl Temporary {
    /// Create a temporary for `d` exclusively, write `contents`, give it the old file's
    /// permissions, sync it. Errors name the destination; the temporary is removed.
    fn write(d: &Destination<'_>, contents: &[u8]) -> Result<Temporary> {
        let writing = |e| KaneError::io("writing", d.path, e);
        let (temporary, mut file) = Temporary::create(d).map_err(writing)?;
        file.write_all(contents).map_err(writing)?;
        // The old file's permissions, or what a new file gets (0666 less the umask).
        let permissions = match &d.old {
            Some(old) => old.permissions(),
            None => fs::Permissions::from_mode(0o666 & !umask()),
        };
        file.set_permissions(permissions).map_err(writing)?;
        file.sync_all().map_err(writing)?;
        Ok(temporary)
    }

    /// A new file `.kane-<name>.<random>.tmp` in `d`'s directory, created exclusively (never
    /// an existing file or link); a name taken already is tried again with another.
    fn create(d: &Destination<'_>) -> std::io::Result<(Temporary, File)> {
        // At most 64 bytes of the name (whole characters), so the temporary's name stays
        // within a file system's 255 bytes whatever script the destination's is in.
        let full = d.path.file_name().unwrap_or_default().to_string_lossy();
        let cut = full.char_indices().map(|(k, c)| k + c.len_utf8()).take_while(|&end| end <= 64).last().unwrap_or(0);
        let name = &full[..cut];
        let mut last = None;
        for _ in 0..32 {
            let path = d.dir.join(format!(".kane-{name}.{:016x}.tmp", random()));
            // Owner-only until written: the old file's permissions are given before the rename.
            match fs::OpenOptions::new().write(true).create_new(true).mode(0o600).open(&path) {
                Ok(file) => return Ok((Temporary(Some(path)), file)),
                Err(e) if e.kind() == ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => return Err(e),
            }
        }
        Err(last.unwrap_or_else(|| ErrorKind::AlreadyExists.into()))
    }

    /// Rename the temporary over `destination` (which replaces a link there, never follows it).
    fn rename_onto(&mut self, destination: &Path) -> Result<()> {
        let Some(path) = &self.0 else { return Ok(()) };
        fs::rename(path, destination).map_err(|e| KaneError::io("renaming onto", destination, e))?;
        self.0 = None;
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(path) = self.0.take() {
            let _ = fs::remove_file(path);
        }
    }
}

/// 64 unpredictable bits for a temporary's name: a counter hashed with the standard library's
/// randomly keyed SipHash.
fn random() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let mut h = std::hash::RandomState::new().build_hasher();
    h.write_u64(COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed));
    h.write_u32(std::process::id());
    h.finish()
}

/// Make the renames in `dir` durable (best effort: not every platform or file system can
/// sync a directory).
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// Holding the termination signals and ignoring SIGXFSZ while a batch writes.
#[cfg(unix)]
mod signals {
    use std::sync::atomic::{AtomicU32, Ordering};
    use std::sync::{Mutex, MutexGuard, PoisonError};

    /// The signals held during a batch.
    const HELD: [libc::c_int; 4] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP, libc::SIGQUIT];

    /// Batches of one process take turns: the dispositions are the process's.
    static TURN: Mutex<()> = Mutex::new(());

    /// The held signals that arrived, one bit per signal number.
    static ARRIVED: AtomicU32 = AtomicU32::new(0);

    /// The handler while a batch writes: note the signal (async-signal-safe: one atomic).
    extern "C" fn note(signal: libc::c_int) {
        ARRIVED.fetch_or(1 << signal, Ordering::SeqCst);
    }

    /// While alive: the held signals are noted instead of acted on, SIGXFSZ is ignored.
    /// Dropping it restores the dispositions and raises what arrived.
    pub(super) struct Held {
        saved: Vec<(libc::c_int, libc::sigaction)>,
        turn: Option<MutexGuard<'static, ()>>,
    }

    impl Held {
        pub(super) fn new() -> Held {
            let turn = TURN.lock().unwrap_or_else(PoisonError::into_inner);
            let mut saved = Vec::new();
            for signal in HELD {
                saved.extend(replace(signal, note as extern "C" fn(libc::c_int) as libc::sighandler_t, true));
            }
            saved.extend(replace(libc::SIGXFSZ, libc::SIG_IGN, false));
            Held { saved, turn: Some(turn) }
        }
    }

    /// Set `signal`'s handler, returning the old disposition to restore; a signal the process
    /// ignores is left ignored when `unless_ignored`.
    fn replace(
        signal: libc::c_int,
        handler: libc::sighandler_t,
        unless_ignored: bool,
    ) -> Option<(libc::c_int, libc::sigaction)> {
        // SAFETY: sigaction with a zeroed (valid) struct, a handler that only touches an
        // atomic or SIG_IGN, and pointers to locals.
        unsafe {
            let mut old: libc::sigaction = std::mem::zeroed();
            if libc::sigaction(signal, std::ptr::null(), &mut old) != 0
                || (unless_ignored && old.sa_sigaction == libc::SIG_IGN)
            {
                return None;
            }
            let mut new: libc::sigaction = std::mem::zeroed();
            new.sa_sigaction = handler;
            new.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut new.sa_mask);
            (libc::sigaction(signal, &new, std::ptr::null_mut()) == 0).then_some((signal, old))
        }
    }

    impl Drop for Held {
        fn drop(&mut self) {
            for (signal, old) in self.saved.drain(..).rev() {
                // SAFETY: restoring a disposition sigaction returned.
                unsafe { libc::sigaction(signal, &old, std::ptr::null_mut()) };
            }
            let arrived = ARRIVED.swap(0, Ordering::SeqCst);
            drop(self.turn.take());
            for signal in HELD.into_iter().filter(|s| arrived & (1 << s) != 0) {
                // SAFETY: raising a signal under the process's own disposition.
                unsafe { libc::raise(signal) };
            }
        }
    }
}

/// Elsewhere a batch holds no signals.
#[cfg(not(unix))]
mod signals {
    pub(super) struct Held;

    impl Held {
        pub(super) fn new() -> Held {
            Held
        }
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
    use std::os::unix::process::{CommandExt, ExitStatusExt};
    use std::process::Command;

    /// A fresh, empty directory for one test.
    fn scratch(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("kane-write-{test}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Every `.kane-*` file under `dir`, at any depth.
    fn temporaries(dir: &Path) -> Vec<PathBuf> {
        let mut found = Vec::new();
        for entry in fs::read_dir(dir).unwrap().map(std::io::Result::unwrap) {
            if entry.file_name().to_string_lossy().starts_with(".kane-") {
                found.push(entry.path());
            } else if entry.file_type().unwrap().is_dir() {
                found.extend(temporaries(&entry.path()));
            }
        }
        found
    }

    fn read(path: &Path) -> String {
        fs::read_to_string(path).unwrap()
    }

    #[test]
    fn writes_new_files_and_leaves_unchanged_ones_untouched() {
        let dir = scratch("unchanged");
        let (a, b) = (dir.join("a.rs"), dir.join("new/sub/b.md"));
        assert_eq!(write_all(&[(&a, "one"), (&b, "two")]).unwrap(), [true, true]);
        assert_eq!((read(&a), read(&b)), ("one".into(), "two".into()));
        let before = fs::metadata(&a).unwrap();
        // Same length, other bytes: rewritten; same bytes: left alone (same inode, same mtime).
        assert_eq!(write_all(&[(&a, "one"), (&b, "TWO")]).unwrap(), [false, true]);
        let after = fs::metadata(&a).unwrap();
        assert_eq!((before.ino(), before.mtime_nsec()), (after.ino(), after.mtime_nsec()));
        assert_eq!(read(&b), "TWO");
        assert!(temporaries(&dir).is_empty());
    }

    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        let dir = scratch("permissions");
        let a = dir.join("a.rs");
        fs::write(&a, "old").unwrap();
        fs::set_permissions(&a, fs::Permissions::from_mode(0o750)).unwrap();
        assert_eq!(write_all(&[(&a, "new contents")]).unwrap(), [true]);
        assert_eq!(fs::metadata(&a).unwrap().permissions().mode() & 0o777, 0o750);
        assert_eq!(read(&a), "new contents");
    }

    /// `write_all(files)` fails with [`KaneError::NotARegularFile`] naming `path` and `kind`.
    fn refused_as(files: &[(&Path, &str)], path: &Path, expected: &str) {
        match write_all(files) {
            Err(KaneError::NotARegularFile { path: p, kind }) => {
                assert_eq!((p.as_path(), kind), (path, expected));
                let shown = KaneError::NotARegularFile { path: p, kind }.to_string();
                assert!(shown.contains(&path.display().to_string()) && shown.contains(expected), "{shown}");
            }
            other => panic!("{} was not refused as a {expected}: {other:?}", path.display()),
        }
    }

    #[test]
    fn a_symbolic_link_is_refused_and_its_target_untouched() {
        let dir = scratch("symlink");
        let (target, link, dangling) = (dir.join("target"), dir.join("link.rs"), dir.join("dangling.rs"));
        fs::write(&target, "keep").unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
        let first = dir.join("first.rs");
        refused_as(&[(&first, "x"), (&link, "keep")], &link, "symbolic link");
        refused_as(&[(&dangling, "x")], &dangling, "symbolic link");
        assert_eq!(read(&target), "keep");
        assert!(!dir.join("nowhere").exists() && !first.exists());
        assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert!(temporaries(&dir).is_empty());
    }

    #[test]
    fn a_directory_is_refused() {
        let dir = scratch("directory");
        let sub = dir.join("a.rs");
        fs::create_dir(&sub).unwrap();
        refused_as(&[(&sub, "x")], &sub, "directory");
        assert!(fs::read_dir(&sub).unwrap().next().is_none());
    }

    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = scratch("fifo");
        let fifo = dir.join("page.md");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: a valid C string and mode.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
        // Opening the FIFO (to read it, or to write) would wait for a peer for ever.
        let (tx, rx) = std::sync::mpsc::channel();
        let path = fifo.clone();
        std::thread::spawn(move || tx.send(write_all(&[(&path, "x")]).map_err(|e| e.to_string())));
        let result = rx.recv_timeout(std::time::Duration::from_secs(30)).expect("write_all blocked on a FIFO");
        let e = result.unwrap_err();
        assert!(e.contains("FIFO") && e.contains("page.md"), "{e}");
        assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        assert!(temporaries(&dir).is_empty());
    }

    #[test]
    fn a_device_is_refused() {
        let null = Path::new("/dev/null");
        refused_as(&[(null, "x")], null, "character device");
        assert!(fs::metadata(null).unwrap().file_type().is_char_device());
        let full = Path::new("/dev/full");
        if full.exists() {
            refused_as(&[(full, "")], full, "character device");
        }
    }

    #[test]
    fn two_outputs_naming_one_file_are_refused_before_anything_is_written() {
        let dir = scratch("same");
        let out = dir.join("out");
        let clash = |a: &Path, b: &Path| match write_all(&[(a, "1"), (b, "2")]) {
            Err(KaneError::SameOutput { first, second }) => assert_eq!((first.as_path(), second.as_path()), (a, b)),
            other => panic!("{} and {} were not refused: {other:?}", a.display(), b.display()),
        };
        // The directory does not exist yet: `..` is resolved as written.
        clash(&out.join("a.rs"), &dir.join("out/../out/a.rs"));
        clash(&out.join("a.rs"), &out.join("a.rs"));
        assert!(!out.exists(), "a refused batch created its directory");
        // Through a link to the directory.
        fs::create_dir(&out).unwrap();
        std::os::unix::fs::symlink(&out, dir.join("link")).unwrap();
        clash(&dir.join("link/a.rs"), &out.join("./a.rs"));
        assert!(fs::read_dir(&out).unwrap().next().is_none());
        // Other names in one directory are fine.
        assert_eq!(write_all(&[(out.join("a.rs"), "1"), (out.join("b.rs"), "2")]).unwrap(), [true, true]);
        assert!(check(&[dir.join("link/a.rs"), out.join("b.rs")]).is_ok());
        assert!(matches!(check(&[dir.join("link/a.rs"), out.join("a.rs")]), Err(KaneError::SameOutput { .. })));
    }

    /// Run this test binary's test `name` alone in a child process, with `CHILD` set to
    /// `dir` and `RLIMIT_FSIZE` at `limit` bytes.
    fn in_child(name: &str, dir: &Path, limit: Option<u64>) -> std::process::Output {
        let mut command = Command::new(std::env::current_exe().unwrap());
        command.args([name, "--exact", "--test-threads=1", "--nocapture"]).env(CHILD, dir);
        if let Some(limit) = limit {
            // SAFETY: setrlimit is async-signal-safe and touches only the child.
            unsafe {
                command.pre_exec(move || {
                    let r = libc::rlimit { rlim_cur: limit, rlim_max: limit };
                    if libc::setrlimit(libc::RLIMIT_FSIZE, &r) != 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                    Ok(())
                });
            }
        }
        command.output().unwrap()
    }

    /// Set in the child process [`in_child`] starts: the scratch directory.
    const CHILD: &str = "KANE_WRITE_TEST_CHILD";

    /// The files of the child tests: `a` exists with old contents and fits the file-size
    /// limit; `b`, in a directory the batch creates, holds 64 KiB, which does not.
    fn child_files(dir: &Path) -> [(PathBuf, String); 2] {
        [(dir.join("a.rs"), "new".to_string()), (dir.join("made/b.rs"), "x".repeat(1 << 16))]
    }

    #[test]
    fn a_file_size_limit_is_an_error_that_changes_nothing() {
        if let Some(dir) = std::env::var_os(CHILD) {
            let e = write_all(&child_files(Path::new(&dir))).unwrap_err();
            let KaneError::Io { path, source, .. } = &e else { panic!("{e:?}") };
            assert_eq!(
                (path.as_path(), source.raw_os_error()),
                (child_files(Path::new(&dir))[1].0.as_path(), Some(libc::EFBIG))
            );
            return;
        }
        let dir = scratch("fsize");
        fs::write(dir.join("a.rs"), "old").unwrap();
        let child = in_child("write::tests::a_file_size_limit_is_an_error_that_changes_nothing", &dir, Some(4096));
        let log = String::from_utf8_lossy(&child.stdout).into_owned() + &*String::from_utf8_lossy(&child.stderr);
        assert!(child.status.success(), "the child failed or was killed: {:?}\n{log}", child.status);
        assert_eq!(read(&dir.join("a.rs")), "old");
        assert!(!dir.join("made").exists(), "the directory the batch created is left");
        assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    }

    #[test]
    fn an_interrupt_waits_until_the_batch_is_written() {
        if let Some(dir) = std::env::var_os(CHILD) {
            let _ = write_with(&child_files(Path::new(&dir)), &mut || {
                // SAFETY: raising a signal, which the batch holds.
                unsafe { libc::raise(libc::SIGTERM) };
            });
            unreachable!("SIGTERM, held during the batch, was not raised after it");
        }
        let dir = scratch("interrupt");
        fs::write(dir.join("a.rs"), "old").unwrap();
        let child = in_child("write::tests::an_interrupt_waits_until_the_batch_is_written", &dir, None);
        assert_eq!(child.status.signal(), Some(libc::SIGTERM), "{child:?}");
        let [(a, new_a), (b, new_b)] = child_files(&dir);
        assert_eq!((read(&a), read(&b)), (new_a, new_b));
        assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    }

    #[test]
    fn an_interrupt_during_a_failing_batch_leaves_nothing_behind() {
        if let Some(dir) = std::env::var_os(CHILD) {
            let _ = write_with(&child_files(Path::new(&dir)), &mut || {
                // SAFETY: raising a signal, which the batch holds.
                unsafe { libc::raise(libc::SIGTERM) };
            });
            unreachable!("SIGTERM, held during the batch, was not raised after it");
        }
        let dir = scratch("interrupt-fsize");
        fs::write(dir.join("a.rs"), "old").unwrap();
        let name = "write::tests::an_interrupt_during_a_failing_batch_leaves_nothing_behind";
        let child = in_child(name, &dir, Some(4096));
        assert_eq!(child.status.signal(), Some(libc::SIGTERM), "{child:?}");
        assert_eq!(read(&dir.join("a.rs")), "old");
        assert!(!dir.join("made").exists());
        assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    }
}
