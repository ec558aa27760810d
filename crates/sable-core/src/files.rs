//! Output files that are never seen half-written under their final name, and that two runs
//! never write at once.
//!
//! - A whole file (a restart file, a data file, one snapshot of a `dump ... file.*`) is written
//!   to `NAME.part`, synced to the disk and renamed to `NAME` when complete ([`write_atomic`]);
//!   if writing fails (a full disk) the `.part` file is removed, which also gives its space back
//!   to the log. (The sync comes before the rename: a file renamed before its data reached the
//!   disk can be empty under its final name after a power loss. The folder is not synced: after
//!   a power loss `NAME` may still be the file before, never a cut one.)
//! - A file of many frames (a `dump` without `*`) is written to `NAME.part` for as long as the
//!   dump is open, one whole frame at a time, and synced and renamed at its close (`undump`, the
//!   end of the deck, an error, a signal): see the root crate's `io::frames`.
//! - Devices and pipes (`/dev/stdout`, `/dev/full`, a FIFO) are written in place: they cannot be
//!   renamed.
//! - Every output a run declares (the log, each dump, the `restart` files, the files of output
//!   fixes) is locked for the run
//!   with a lock file beside it, `.NAME.lock`, holding the pid, deck and folder of the run
//!   ([`lock_output`]). The lock is an advisory `flock`, which the system lets go when the
//!   process ends, however it ends: a lock file left by a killed run is taken over.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary name of `path` while it is written.
pub fn part_name(path: &str) -> String {
    format!("{path}.part")
}

/// Is `path` something other than a regular file or nothing (a device, a FIFO, a socket)?
/// Those are written in place.
pub fn is_special(path: &str) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Write a whole file: through `path.part`, synced to the disk and renamed to `path` when
/// complete. On an error the `.part` file is removed and `path` is left as it was.
pub fn write_atomic(
    path: &str,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    if is_special(path) {
        let mut w = BufWriter::new(OpenOptions::new().write(true).open(path)?);
        write(&mut w)?;
        return w.flush();
    }
    let tmp = part_name(path);
    let r = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        write(&mut w)?;
        // on the disk before it gets its name: after a power loss a file renamed before its
        // data reached the disk can be empty under its final name
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r
}

/// Do two paths as written in decks name the same file, relative to one folder (`./dump/x`
/// and `dump/x` do)?
pub fn same_path(a: &str, b: &str) -> bool {
    fn norm(p: &str) -> Vec<std::path::Component<'_>> {
        Path::new(p)
            .components()
            .filter(|c| !matches!(c, std::path::Component::CurDir))
            .collect()
    }
    norm(a) == norm(b)
}

/// What is written in a lock file, and who writes it.
static OWNER: Mutex<String> = Mutex::new(String::new());

/// The deck this process runs, named in its lock files (set by the command line).
pub fn set_owner(deck: &str) {
    *OWNER.lock().unwrap_or_else(|e| e.into_inner()) = deck.to_string();
}

struct Held {
    lock: PathBuf,
    _file: File,
}

static HELD: Mutex<Vec<Held>> = Mutex::new(Vec::new());

/// The lock file of an output: `.NAME.lock` in the output's folder (a pattern with `*` keeps
/// its `*`: one lock for the whole series).
pub fn lock_name(path: &str) -> PathBuf {
    let p = Path::new(path);
    let dir = p
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| path.to_string());
    dir.join(format!(".{name}.lock"))
}

/// The same lock file, whatever spelling of its folder: the folder made absolute.
fn lock_key(lock: &Path) -> PathBuf {
    match (lock.parent(), lock.file_name()) {
        (Some(d), Some(n)) => std::fs::canonicalize(if d.as_os_str().is_empty() {
            Path::new(".")
        } else {
            d
        })
        .map(|d| d.join(n))
        .unwrap_or_else(|_| lock.to_path_buf()),
        _ => lock.to_path_buf(),
    }
}

/// Outputs are locked by the `sable` program only (a library user, a test driving decks in its
/// own process, decides for itself).
static LOCKING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Lock the outputs of this process from now on (the command-line program).
pub fn enable_locks() {
    LOCKING.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Lock the output `path` of a deck for its run ([`lock_output`]), as an error naming the file
/// and the live run that writes it. `sable check` (`check_mode`) writes nothing, so locks
/// nothing.
pub fn lock_for_run(check_mode: bool, path: &str) -> crate::error::Result<()> {
    if check_mode {
        return Ok(());
    }
    lock_output(path)
        .map(|_| ())
        .map_err(|m| crate::error::Diag::new(m).word(path))
}

/// Lock the output `path` for this process, or say which live run writes it. Ok(false): the
/// folder takes no lock (read-only, or a file system without `flock`), or locks are off; the
/// run goes on.
pub fn lock_output(path: &str) -> Result<bool, String> {
    if !LOCKING.load(std::sync::atomic::Ordering::Relaxed) {
        return Ok(false);
    }
    if is_special(path) {
        return Ok(true);
    }
    let lock = lock_name(path);
    let key = lock_key(&lock);
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    if held.iter().any(|h| h.lock == key) {
        return Ok(true);
    }
    // a run that ends removes its lock file; one that opened it just before may then hold a
    // lock on a removed file: it checks that the name still leads to the file it locked
    for _ in 0..5 {
        let mut f = match OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock)
        {
            Ok(f) => f,
            Err(_) => return Ok(false),
        };
        match f.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut who = String::new();
                let _ = f.read_to_string(&mut who);
                return Err(format!(
                    "another sable run is writing {path}: {} (its lock file is {}); wait for it to end, stop it, or write elsewhere",
                    describe(&who),
                    lock.display()
                ));
            }
            Err(std::fs::TryLockError::Error(_)) => return Ok(false),
        }
        if !same_file(&f, &lock) {
            continue;
        }
        let owner = OWNER.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let cwd = std::env::current_dir()
            .map(|d| d.display().to_string())
            .unwrap_or_default();
        let since = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0);
        let text = format!(
            "pid {}\ndeck {}\nfolder {cwd}\nfile {path}\nsince {since}\n",
            std::process::id(),
            if owner.is_empty() { "<stdin>" } else { &owner }
        );
        let _ = f.set_len(0);
        let _ = f.rewind();
        let _ = f.write_all(text.as_bytes());
        let _ = f.flush();
        // kept by its absolute name: `shell cd` may change the folder before the end
        held.push(Held {
            lock: key,
            _file: f,
        });
        return Ok(true);
    }
    Ok(false)
}

fn same_file(f: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (f.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
        _ => false,
    }
}

/// "pid 1234 (deck in.vibrate, in /home/x/run, since 12:03:04 UTC)" from a lock file's text.
fn describe(text: &str) -> String {
    let get = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(k).map(|v| v.trim().to_string()))
            .unwrap_or_default()
    };
    let since = get("since ").parse::<u64>().ok().map(|t| {
        let age = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs().saturating_sub(t))
            .unwrap_or(0);
        format!(", started {} ago", hms(age))
    });
    format!(
        "pid {} (deck {}, in {}{})",
        get("pid "),
        get("deck "),
        get("folder "),
        since.unwrap_or_default()
    )
}

/// Seconds as `H:MM:SS`.
pub fn hms(s: u64) -> String {
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

/// Remove the lock files of this process (at its end; a killed process leaves them, unlocked).
pub fn release_locks() {
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    for h in held.drain(..) {
        let _ = std::fs::remove_file(&h.lock);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("sable-files-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A write that fails half-way (an injected error, as a full disk gives) leaves neither a
    /// `.part` file nor a changed target.
    #[test]
    fn a_failed_write_leaves_no_part_file_and_the_old_file() {
        let d = tmp("atomic");
        let p = d.join("x.restart");
        let ps = p.to_str().unwrap();
        std::fs::write(&p, b"old").unwrap();
        let r = write_atomic(ps, |w| {
            w.write_all(&[7u8; 100_000])?;
            Err(io::Error::new(io::ErrorKind::StorageFull, "injected"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert!(!Path::new(&part_name(ps)).exists());
        write_atomic(ps, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert!(!Path::new(&part_name(ps)).exists());
    }

    /// A device (as /dev/full) is written in place: no `.part` beside it, the device left a
    /// device, and its error comes back. A device node of the test's own where `mknod` is
    /// allowed (root), so that a wrong rename never replaces /dev/full itself.
    #[test]
    fn a_device_is_written_in_place_and_its_error_returned() {
        use std::os::unix::fs::FileTypeExt;
        let d = tmp("device");
        let local = d.join("full");
        let made = std::process::Command::new("mknod")
            .args([local.to_str().unwrap(), "c", "1", "7"])
            .status()
            .is_ok_and(|s| s.success());
        let full = if made {
            local.to_string_lossy().to_string()
        } else {
            "/dev/full".to_string()
        };
        let e = write_atomic(&full, |w| w.write_all(&[1u8; 100_000])).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
        assert!(!Path::new(&part_name(&full)).exists());
        assert!(std::fs::metadata(&full)
            .unwrap()
            .file_type()
            .is_char_device());
    }
}
