//! Output files that are either complete or absent: written to a temporary file beside the
//! destination, then renamed over it.
//!
//! - [`check_output`] checks an output path before any work starts (a file name with the right
//!   extension, in a folder that exists and can be written, not a folder itself) and resolves a
//!   symbolic link to the file it names, so that the result replaces the link's target and the link
//!   stays.
//! - [`AtomicFile`] is the temporary file. It is removed on every exit path: when dropped without
//!   [`AtomicFile::commit`] (an error, a full disk), and on SIGINT, SIGTERM or SIGHUP, whose handler
//!   (installed by the first [`AtomicFile::create`]) removes every temporary still registered and
//!   exits with status 128 + the signal number.
//!
//! The solver core knows nothing of files; the command line and the renderer's PNG writer use this.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files that exist now (removed by the signal handler).
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn unregister(path: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.retain(|p| p != path);
    }
}

/// Set by [`signals_handled_by_caller`]: [`remove_on_signal`] then installs nothing.
static CALLER_HANDLES_SIGNALS: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// Says that the program handles SIGINT and SIGTERM itself and leaves by returning (the viewer:
/// it writes its statistics and autosave first), so that [`AtomicFile::create`] installs no
/// handler that would exit at once; its temporaries are then removed when they are dropped.
pub fn signals_handled_by_caller() {
    CALLER_HANDLES_SIGNALS.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Installs (once) the handler that removes the registered temporaries on SIGINT, SIGTERM and
/// SIGHUP and then exits with 128 + the signal number (nothing after
/// [`signals_handled_by_caller`]).
pub fn remove_on_signal() {
    if CALLER_HANDLES_SIGNALS.load(std::sync::atomic::Ordering::SeqCst) {
        return;
    }
    #[cfg(unix)]
    {
        static INSTALLED: std::sync::Once = std::sync::Once::new();
        INSTALLED.call_once(|| {
            use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
            let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            else {
                return;
            };
            let _ = std::thread::Builder::new()
                .name("cdpr-signals".into())
                .spawn(move || {
                    if let Some(sig) = signals.forever().next() {
                        // Hold the lock while removing, so no temporary is created in between.
                        if let Ok(list) = TEMPORARIES.lock() {
                            for p in list.iter() {
                                let _ = std::fs::remove_file(p);
                            }
                        }
                        std::process::exit(128 + sig);
                    }
                });
        });
    }
}

/// Follows symbolic links from `path` to the file they finally name (which need not exist).
pub fn resolve_links(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(target) if target.is_absolute() => p = target,
                Ok(target) => {
                    let dir = p.parent().map(Path::to_path_buf).unwrap_or_default();
                    p = dir.join(target);
                }
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Why an output file cannot be written; the message is one line, the I/O cause kept as the
/// source.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The name cannot take an output file (empty, a folder, a wrong extension, no folder).
    #[error("{0}")]
    Name(String),
    /// The folder does not take a new file (the probe's error).
    #[error("{what}: cannot write in '{}': {source}", .dir.display())]
    Probe {
        /// The flag and the path, as the user wrote them.
        what: String,
        /// The folder.
        dir: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Writing, syncing or renaming failed.
    #[error("cannot write '{}': {source}", .path.display())]
    Write {
        /// The destination.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A thread panicked while holding the list of temporaries.
    #[error("internal error: temporary file list poisoned")]
    Poisoned,
}

impl From<FileError> for String {
    fn from(e: FileError) -> String {
        e.to_string()
    }
}

/// Checks that `path` (named by `flag` in errors) can take an output file with one of
/// `extensions` (lower case, without the dot), before any work starts. Returns the path to write
/// (the target of a symbolic link). The error is one line.
pub fn check_output(flag: &str, path: &Path, extensions: &[&str]) -> Result<PathBuf, FileError> {
    let name = |message: String| FileError::Name(message);
    if path.as_os_str().is_empty() {
        return Err(name(format!("{flag}: an empty file name")));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !ext.as_deref().is_some_and(|e| extensions.contains(&e)) {
        let names: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
        let list = match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => names.join(""),
        };
        return Err(name(format!(
            "{flag} '{}': the file name must end in {list}",
            path.display()
        )));
    }
    let target = resolve_links(path);
    if target.file_name().is_none() {
        return Err(name(format!(
            "{flag} '{}': not a file name",
            path.display()
        )));
    }
    if target.is_dir() {
        return Err(name(format!(
            "{flag} '{}' is a folder, not a file",
            path.display()
        )));
    }
    let dir = folder_of(&target);
    if !dir.is_dir() {
        return Err(name(format!(
            "{flag} '{}': cannot write there, the folder '{}' does not exist",
            path.display(),
            dir.display()
        )));
    }
    // Can a file be created there? Try, and take it away again.
    let probe = temporary_name(&target, "probe");
    match OpenOptions::new().write(true).create_new(true).open(&probe) {
        Ok(f) => {
            drop(f);
            let _ = std::fs::remove_file(&probe);
        }
        Err(source) => {
            return Err(FileError::Probe {
                what: format!("{flag} '{}'", path.display()),
                dir,
                source,
            })
        }
    }
    Ok(target)
}

/// True when `a` and `b` name the same file (after links), whether or not it exists yet.
pub fn same_file(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| {
        let t = resolve_links(p);
        let dir = folder_of(&t);
        let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
        t.file_name().map(|n| dir.join(n))
    };
    match (canon(a), canon(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}

fn temporary_name(target: &Path, what: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    folder_of(target).join(format!(".{name}.{what}{}", std::process::id()))
}

/// A temporary file beside its destination, renamed onto it by [`AtomicFile::commit`] and removed
/// on every other way out (drop, signal).
#[derive(Debug)]
pub struct AtomicFile {
    tmp: PathBuf,
    path: PathBuf,
}

impl AtomicFile {
    /// Creates the temporary for `path` (after links) and a buffered writer on it.
    pub fn create(path: &Path) -> Result<(Self, BufWriter<File>), FileError> {
        remove_on_signal();
        let path = resolve_links(path);
        if path.file_name().is_none() {
            return Err(FileError::Name(format!(
                "'{}' is not a file name",
                path.display()
            )));
        }
        let tmp = temporary_name(&path, "tmp");
        // Registered before it exists, under the lock, so a signal in between still removes it.
        let file = {
            let mut list = TEMPORARIES.lock().map_err(|_| FileError::Poisoned)?;
            list.push(tmp.clone());
            File::create(&tmp)
        };
        let file = file.map_err(|source| {
            unregister(&tmp);
            FileError::Write {
                path: path.clone(),
                source,
            }
        })?;
        Ok((Self { tmp, path }, BufWriter::with_capacity(1 << 16, file)))
    }

    /// The temporary file's path.
    pub fn temporary(&self) -> &Path {
        &self.tmp
    }

    /// The destination.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and renames the temporary onto the destination.
    pub fn commit(self, writer: BufWriter<File>) -> Result<(), FileError> {
        let fail = |source: std::io::Error| FileError::Write {
            path: self.path.clone(),
            source,
        };
        let file = writer.into_inner().map_err(|e| fail(e.into_error()))?;
        file.sync_all().map_err(fail)?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path).map_err(fail)?;
        unregister(&self.tmp);
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
        unregister(&self.tmp);
    }
}

/// Writes `bytes` to `path` atomically (after links); nothing is left behind on failure.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let (file, mut w) = AtomicFile::create(path)?;
    w.write_all(bytes).map_err(|source| FileError::Write {
        path: file.path().to_path_buf(),
        source,
    })?;
    file.commit(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A failed write keeps its I/O cause as the error's source (#24 step 4), and says the path.
    #[test]
    fn a_failed_write_keeps_its_cause() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("no").join("such").join("out.png");
        let e = write_atomic(&path, b"x").expect_err("no folder");
        assert!(matches!(e, FileError::Write { .. }), "{e:?}");
        let source = std::error::Error::source(&e).expect("the I/O error");
        assert!(source.downcast_ref::<std::io::Error>().is_some());
        assert!(e.to_string().contains("out.png"), "{e}");
        let e = check_output("--out", &path, &["png"]).expect_err("no folder");
        assert!(e.to_string().contains("does not exist"), "{e}");
    }

    #[test]
    fn outputs_are_checked_and_links_followed() {
        let dir = tempfile::tempdir().ok();
        let Some(dir) = dir else { return };
        let target = dir.path().join("real.csv");
        let link = dir.path().join("link.csv");
        std::fs::write(&target, "old").ok();
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&target, &link).ok();
            assert_eq!(
                check_output("--out", &link, &["csv"]).ok(),
                Some(target.clone())
            );
            assert!(write_atomic(&link, b"new").is_ok());
            assert!(std::fs::symlink_metadata(&link)
                .map(|m| m.file_type().is_symlink())
                .unwrap_or(false));
            assert_eq!(
                std::fs::read_to_string(&target).ok().as_deref(),
                Some("new")
            );
            assert!(same_file(&link, &target));
        }
        assert!(check_output("--out", &dir.path().join("x.txt"), &["csv"]).is_err());
        assert!(check_output("--out", &dir.path().join("no/x.csv"), &["csv"]).is_err());
        assert!(check_output("--out", Path::new(""), &["csv"]).is_err());
        // Nothing but the two files is left in the folder.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .map(|r| r.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
            .unwrap_or_default();
        assert_eq!(names.len(), if cfg!(unix) { 2 } else { 1 }, "{names:?}");
    }
}
