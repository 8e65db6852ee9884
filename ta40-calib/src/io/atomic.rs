//! All-or-nothing outputs: a file or a folder is written under a temporary name beside its
//! target and renamed into place only when it is complete.
//!
//! * A file `out.csv` is written as `.out.csv.XXXXXX.partial` in the same folder, flushed and
//!   synced, then renamed to `out.csv` (refusing an existing `out.csv` unless
//!   [`Overwrite::Allow`]). A failure at any point (full disk, `ulimit -f`, a read-only folder)
//!   removes the temporary file: the target is either complete or absent.
//! * A folder `cal/` is filled as `.cal.XXXXXX.partial/` beside it ([`StagingDir`]) and renamed
//!   to `cal/` by [`StagingDir::commit`] in one `rename`, which the kernel makes atomic: it
//!   replaces a missing or empty `cal/` and refuses one with anything in it, so concurrent runs
//!   never mix their files and a kill leaves `cal/` absent (or empty) or complete. Only the
//!   current directory is filled in place (under a claim file). Dropping an uncommitted staging
//!   folder removes it with everything in it, and the parent folders it created.
//!
//! Temporary names start with a dot and end in `.partial`; permissions are the usual ones
//! (`0666`/`0777` less the umask), not the private ones of temporary files.

use crate::Error;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

const SUFFIX: &str = ".partial";

/// Whether a writer may replace an existing file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Overwrite {
    /// Fail with [`Error::OutputExists`] when the path exists (the default).
    #[default]
    Never,
    /// Replace an existing file.
    Allow,
}

/// The folder a path is in (`.` for a bare file name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// `.NAME.` for the temporary name of `path`.
fn prefix_of(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    // Keep temporary names short even for a long target name.
    let name: String = name.chars().take(64).collect();
    format!(".{name}.")
}

fn builder<'a>(prefix: &'a str, mode: u32) -> tempfile::Builder<'a, 'a> {
    let mut b = tempfile::Builder::new();
    b.prefix(prefix).suffix(SUFFIX);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(mode));
    }
    #[cfg(not(unix))]
    let _ = mode;
    b
}

/// Whether something (a file, a folder, a dangling link) is at `path`.
fn occupied(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// Writes `path` through a temporary file beside it: `write` fills a buffered writer, which is
/// flushed and synced, and the file is then renamed into place (see the module documentation).
/// With [`Overwrite::Never`] an existing `path` is an [`Error::OutputExists`], checked before
/// any work and again, atomically, at the rename.
pub fn write_file(
    path: &Path,
    overwrite: Overwrite,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> Result<(), Error> {
    if overwrite == Overwrite::Never && occupied(path) {
        return Err(Error::OutputExists(path.to_path_buf()));
    }
    let dir = parent_of(path);
    let prefix = prefix_of(path);
    let tmp = builder(&prefix, 0o666)
        .tempfile_in(dir)
        .map_err(|e| Error::io(path, e))?;
    let file = tmp.as_file().try_clone().map_err(|e| Error::io(path, e))?;
    let mut w = BufWriter::new(file);
    write(&mut w)
        .and_then(|_| w.flush())
        .map_err(|e| Error::io(path, e))?;
    let file = w
        .into_inner()
        .map_err(|e| Error::io(path, e.into_error()))?;
    file.sync_all().map_err(|e| Error::io(path, e))?;
    drop(file);
    let persisted = match overwrite {
        Overwrite::Never => tmp.persist_noclobber(path),
        Overwrite::Allow => tmp.persist(path),
    };
    // On failure the PersistError still owns the temporary file, which its drop removes.
    persisted.map(|_| ()).map_err(|e| {
        if e.error.kind() == io::ErrorKind::AlreadyExists {
            Error::OutputExists(path.to_path_buf())
        } else {
            Error::io(path, e.error)
        }
    })
}

/// Whether `dir` is a folder with nothing in it.
fn is_empty_dir(dir: &Path) -> io::Result<bool> {
    Ok(std::fs::read_dir(dir)?.next().is_none())
}

/// Where a [`StagingDir`] goes when it is committed.
#[derive(Debug, Clone)]
enum Target {
    /// This folder (new or empty).
    Fixed(PathBuf),
    /// `BASE`, or `BASE-2`, `BASE-3`, … for the first name that is free at the commit.
    Unique(PathBuf),
}

/// An output folder filled under a temporary name and renamed into place at the end (see the
/// module documentation). Write into [`StagingDir::path`]; [`StagingDir::commit`] makes it the
/// target; dropping it without a commit removes everything it wrote.
#[derive(Debug)]
pub struct StagingDir {
    tmp: Option<tempfile::TempDir>,
    target: Target,
    /// Parent folders created for the target (outermost first), removed again on failure.
    created: Vec<PathBuf>,
}

/// Refuses an output folder that is a file or already has something in it.
pub fn check_out_dir(dir: &Path) -> Result<(), Error> {
    match std::fs::symlink_metadata(dir) {
        Err(_) => Ok(()),
        Ok(m) if !m.is_dir() => Err(Error::invalid(
            "output folder",
            format!("{}: exists and is not a folder", dir.display()),
        )),
        Ok(_) => {
            if is_empty_dir(dir).map_err(|e| Error::io(dir, e))? {
                Ok(())
            } else {
                Err(Error::OutputDirNotEmpty(dir.to_path_buf()))
            }
        }
    }
}

impl StagingDir {
    /// Stages the folder `target`, which must not exist or be empty; missing parent folders are
    /// created (and removed again if nothing is committed).
    pub fn new(target: &Path) -> Result<Self, Error> {
        check_out_dir(target)?;
        Self::staged(Target::Fixed(target.to_path_buf()))
    }

    /// Stages a new folder `base` in the current directory, or `base-2`, `base-3`, … if that
    /// exists when it is committed.
    pub fn new_unique(base: &Path) -> Result<Self, Error> {
        Self::staged(Target::Unique(base.to_path_buf()))
    }

    fn staged(target: Target) -> Result<Self, Error> {
        let path = match &target {
            Target::Fixed(p) | Target::Unique(p) => p.clone(),
        };
        // An existing (empty) folder such as `.`: stage beside its real path, not inside it.
        let real = match &target {
            Target::Fixed(p) if occupied(p) => {
                std::fs::canonicalize(p).map_err(|e| Error::io(p, e))?
            }
            _ => path.clone(),
        };
        let parent = parent_of(&real).to_path_buf();
        // The missing ancestors, innermost last.
        let mut created = Vec::new();
        let mut a = parent.as_path();
        while !a.as_os_str().is_empty() && !occupied(a) {
            created.push(a.to_path_buf());
            match a.parent() {
                Some(p) => a = p,
                None => break,
            }
        }
        created.reverse();
        let mut s = StagingDir {
            tmp: None,
            target,
            created,
        };
        std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
        let prefix = prefix_of(&real);
        let tmp = builder(&prefix, 0o777)
            .tempdir_in(&parent)
            .map_err(|e| Error::io(&path, e))?;
        s.tmp = Some(tmp);
        Ok(s)
    }

    /// The temporary folder to write into.
    pub fn path(&self) -> &Path {
        self.tmp.as_ref().expect("staged until committed").path()
    }

    /// `e` with paths inside the staging folder shown as the paths they will have in the target
    /// (`cal/report.html`, not `.cal.Xy12ab.partial/report.html`).
    pub fn relabel(&self, e: Error) -> Error {
        let shown = match &self.target {
            Target::Fixed(p) | Target::Unique(p) => p,
        };
        let map = |p: PathBuf| match p.strip_prefix(self.path()) {
            Ok(rel) => shown.join(rel),
            Err(_) => p,
        };
        match e {
            Error::Io { path, source } => Error::Io {
                path: map(path),
                source,
            },
            Error::OutputExists(p) => Error::OutputExists(map(p)),
            e => e,
        }
    }

    /// Renames the staging folder to its target and returns the target's path. On failure the
    /// staging folder is removed and nothing is left behind.
    pub fn commit(mut self) -> Result<PathBuf, Error> {
        let tmp = self.tmp.take().expect("staged until committed");
        let staged = tmp.keep();
        let result = self.claim_and_rename(&staged);
        if result.is_err() {
            let _ = std::fs::remove_dir_all(&staged);
        } else {
            self.created.clear();
        }
        result
    }

    /// Publishes the staging folder by one `rename`: onto a missing target or an empty folder
    /// (whose permissions it takes) it succeeds, onto a folder with anything in it the kernel
    /// refuses it, so two runs never share a folder and a kill leaves the target absent or
    /// complete. Only the process's current directory is filled entry by entry (renaming over
    /// it would leave the shell in a deleted folder), under a claim file ([`fill_in_place`]).
    fn claim_and_rename(&self, staged: &Path) -> Result<PathBuf, Error> {
        test_delay();
        match &self.target {
            Target::Fixed(p) => {
                if is_current_dir(p) {
                    check_out_dir(p)?;
                    return fill_in_place(staged, p).map(|()| p.clone());
                }
                // An existing folder by its real path (`out/.` cannot be renamed onto).
                let mut real = p.clone();
                if let Ok(m) = std::fs::metadata(p) {
                    if m.is_dir() {
                        let _ = std::fs::set_permissions(staged, m.permissions());
                        real = std::fs::canonicalize(p).map_err(|e| Error::io(p, e))?;
                    }
                }
                publish(staged, &real).map_err(|e| match e {
                    Error::OutputDirNotEmpty(_) => Error::OutputDirNotEmpty(p.clone()),
                    e => e,
                })?;
                Ok(p.clone())
            }
            Target::Unique(base) => {
                for i in 1u64.. {
                    let p = if i == 1 {
                        base.clone()
                    } else {
                        let mut s = base.as_os_str().to_owned();
                        s.push(format!("-{i}"));
                        PathBuf::from(s)
                    };
                    match publish(staged, &p) {
                        Ok(()) => return Ok(p),
                        Err(Error::OutputDirNotEmpty(_)) => {}
                        Err(e) => return Err(e),
                    }
                }
                unreachable!("u64 names are not exhausted")
            }
        }
    }
}

/// Sleeps for `TA40_CALIB_TEST_COMMIT_DELAY_MS` milliseconds (at most 60 s) before an output
/// folder is published and between simulate's two files: the fault tests widen those windows
/// with it.
pub fn test_delay() {
    if let Some(ms) = std::env::var("TA40_CALIB_TEST_COMMIT_DELAY_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        std::thread::sleep(std::time::Duration::from_millis(ms.min(60_000)));
    }
}

/// Whether `p` is the process's current directory.
fn is_current_dir(p: &Path) -> bool {
    match (std::fs::canonicalize(p), std::env::current_dir()) {
        (Ok(a), Ok(b)) => std::fs::canonicalize(b).map(|b| a == b).unwrap_or(false),
        _ => false,
    }
}

/// `rename(staged, target)`: a missing target or an empty folder is replaced atomically, a
/// folder with something in it (or anything else at `target`) is refused.
fn publish(staged: &Path, target: &Path) -> Result<(), Error> {
    let renamed = std::fs::rename(staged, target).or_else(|e| {
        // Where rename does not replace an empty folder (not POSIX), remove it first.
        if !cfg!(unix) && is_empty_dir(target).unwrap_or(false) {
            std::fs::remove_dir(target).and_then(|_| std::fs::rename(staged, target))
        } else {
            Err(e)
        }
    });
    renamed.map_err(|e| match e.kind() {
        io::ErrorKind::DirectoryNotEmpty | io::ErrorKind::AlreadyExists => {
            Error::OutputDirNotEmpty(target.to_path_buf())
        }
        io::ErrorKind::NotADirectory => Error::invalid(
            "output folder",
            format!("{}: exists and is not a folder", target.display()),
        ),
        _ => Error::io(target, e),
    })
}

/// Name of the claim file `fill_in_place` holds while it moves entries into a folder.
pub const CLAIM: &str = ".ta40-calib.incomplete";

/// Fills the empty folder `target` with the entries of `staged`: first the claim file
/// [`CLAIM`] (created exclusively: a second run is refused before it moves anything), then
/// each entry by a hard link that refuses an existing name (never replacing a file), then the
/// claim removed. On failure the entries linked are removed again; a kill leaves the claim
/// file, which marks the folder as incomplete.
fn fill_in_place(staged: &Path, target: &Path) -> Result<(), Error> {
    let claim = target.join(CLAIM);
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&claim)
        .map_err(|e| match e.kind() {
            io::ErrorKind::AlreadyExists => Error::OutputDirNotEmpty(target.to_path_buf()),
            _ => Error::io(&claim, e),
        })?;
    let names: Vec<std::ffi::OsString> = match std::fs::read_dir(staged)
        .and_then(|d| d.map(|e| e.map(|e| e.file_name())).collect())
    {
        Ok(n) => n,
        Err(e) => {
            let _ = std::fs::remove_file(&claim);
            return Err(Error::io(staged, e));
        }
    };
    // Anything besides the claim: another writer got here first.
    let others = std::fs::read_dir(target)
        .map(|d| d.filter_map(|e| e.ok()).any(|e| e.file_name() != CLAIM))
        .unwrap_or(true);
    if others {
        let _ = std::fs::remove_file(&claim);
        return Err(Error::OutputDirNotEmpty(target.to_path_buf()));
    }
    for (k, n) in names.iter().enumerate() {
        let to = target.join(n);
        let from = staged.join(n);
        // Files by a link that refuses an existing name; folders (the claim keeps other runs
        // out) by a rename onto a free name.
        let moved = if from.is_dir() {
            if occupied(&to) {
                Err(io::Error::from(io::ErrorKind::AlreadyExists))
            } else {
                std::fs::rename(&from, &to)
            }
        } else {
            std::fs::hard_link(&from, &to)
        };
        if let Err(e) = moved {
            for n in &names[..k] {
                let t = target.join(n);
                let _ = std::fs::remove_file(&t).or_else(|_| std::fs::remove_dir_all(&t));
            }
            let _ = std::fs::remove_file(&claim);
            return Err(if e.kind() == io::ErrorKind::AlreadyExists {
                Error::OutputDirNotEmpty(target.to_path_buf())
            } else {
                Error::io(&to, e)
            });
        }
    }
    std::fs::remove_file(&claim).map_err(|e| Error::io(&claim, e))?;
    std::fs::remove_dir_all(staged).map_err(|e| Error::io(staged, e))
}

impl Drop for StagingDir {
    fn drop(&mut self) {
        // Not committed: the TempDir removes the staging folder; then the parents it created.
        drop(self.tmp.take());
        for d in self.created.iter().rev() {
            if std::fs::remove_dir(d).is_err() {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn files_appear_complete_or_not_at_all() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.csv");
        let e = write_file(&p, Overwrite::Never, |w| {
            w.write_all(b"half a ro")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("disk full"), "{e}");
        assert!(names(d.path()).is_empty(), "{:?}", names(d.path()));
        write_file(&p, Overwrite::Never, |w| w.write_all(b"x\n")).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"x\n");
        let e = write_file(&p, Overwrite::Never, |w| w.write_all(b"y\n")).unwrap_err();
        assert!(matches!(e, Error::OutputExists(_)), "{e}");
        write_file(&p, Overwrite::Allow, |w| w.write_all(b"z\n")).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"z\n");
        assert_eq!(names(d.path()), ["a.csv"]);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&p).unwrap().permissions().mode();
            assert_ne!(mode & 0o044, 0, "not the private mode of a temporary file");
        }
    }

    #[test]
    fn folders_are_committed_or_removed() {
        let d = tempfile::tempdir().unwrap();
        let target = d.path().join("x/y/out");
        {
            let s = StagingDir::new(&target).unwrap();
            std::fs::write(s.path().join("f"), b"1").unwrap();
            assert!(!target.exists());
        }
        // Dropped: no staging folder, no parents left.
        assert!(names(d.path()).is_empty(), "{:?}", names(d.path()));
        let s = StagingDir::new(&target).unwrap();
        std::fs::write(s.path().join("f"), b"1").unwrap();
        assert_eq!(s.commit().unwrap(), target);
        assert_eq!(names(&target), ["f"]);
        assert_eq!(names(target.parent().unwrap()), ["out"]);
        // Not empty now: refused at once.
        assert!(matches!(
            StagingDir::new(&target),
            Err(Error::OutputDirNotEmpty(_))
        ));
        // An empty folder is replaced.
        let empty = d.path().join("e");
        std::fs::create_dir(&empty).unwrap();
        let s = StagingDir::new(&empty).unwrap();
        std::fs::write(s.path().join("g"), b"2").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&empty), ["g"]);
        // The current directory, empty: staged beside it, the files moved in.
        let cwd_like = d.path().join("c");
        std::fs::create_dir(&cwd_like).unwrap();
        let dot = cwd_like.join(".");
        let s = StagingDir::new(&dot).unwrap();
        assert!(!s.path().starts_with(&cwd_like));
        std::fs::write(s.path().join("k"), b"4").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&cwd_like), ["k"]);
        // Unique names.
        let base = d.path().join("u");
        for _ in 0..2 {
            let s = StagingDir::new_unique(&base).unwrap();
            std::fs::write(s.path().join("h"), b"3").unwrap();
            s.commit().unwrap();
        }
        assert!(d.path().join("u").is_dir() && d.path().join("u-2").is_dir());
    }
}
