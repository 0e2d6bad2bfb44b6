//! Result files written whole or not at all: each is written under a hidden temporary name in
//! its directory and renamed into place when complete, so a run killed mid-write never leaves a
//! half file under a final name.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Bytes an [`AtomicFile`] gathers before each write to the system: a CSV file of
/// `coop plan --out` at N = 10^5 is tens of megabytes, and std's 8 KiB buffer made that
/// thousands of system calls.
const WRITE_BUFFER: usize = 1 << 16;

/// A result file that could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The temporary file cannot be created.
    #[error("cannot create {}", .path.display())]
    Create {
        /// The temporary file.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
    /// Writing to the temporary file failed.
    #[error("cannot write {}", .path.display())]
    Write {
        /// The temporary file.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
    /// The complete file cannot be renamed to its final name.
    #[error("cannot rename {} to {}", .from.display(), .to.display())]
    Rename {
        /// The temporary file.
        from: PathBuf,
        /// The final name.
        to: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
}

/// Writes `bytes` to `dir/name` through an [`AtomicFile`].
///
/// # Errors
///
/// [`FileError`], naming the file.
pub fn write_atomically(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), FileError> {
    let mut file = AtomicFile::create(dir, name)?;
    if let Err(source) = file.writer().write_all(bytes) {
        let path = file.temporary().to_owned();
        return Err(FileError::Write { path, source });
    }
    file.commit()
}

/// A file written under the temporary name `.<name>.<pid>.<serial>.tmp` in its directory and
/// renamed to `name` by [`AtomicFile::commit`]. Dropped without a commit (an error returned
/// early, a plan interrupted, a panic), it removes its temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    // Before `temporary`: fields drop in order, and the file is closed before it is removed.
    writer: BufWriter<File>,
    temporary: Temporary,
}

impl AtomicFile {
    /// Creates the temporary file for `dir/name`.
    ///
    /// # Errors
    ///
    /// [`FileError::Create`].
    pub fn create(dir: &Path, name: &str) -> Result<Self, FileError> {
        let path = dir.join(name);
        // Unique per file in this process: a batch may run the same (N, mode) twice, in
        // parallel; each writes its own temporary file and the renames replace one another.
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let serial = NEXT.fetch_add(1, Ordering::Relaxed);
        let temporary = dir.join(format!(".{name}.{}.{serial}.tmp", std::process::id()));
        let file = File::create(&temporary).map_err(|source| FileError::Create {
            path: temporary.clone(),
            source,
        })?;
        Ok(Self {
            path,
            writer: BufWriter::with_capacity(WRITE_BUFFER, file),
            temporary: Temporary(Some(temporary)),
        })
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// The temporary file's path.
    pub fn temporary(&self) -> &Path {
        self.temporary.0.as_deref().unwrap_or(Path::new(""))
    }

    /// Flushes the file and renames it to its final name. On an error the temporary file is
    /// removed.
    ///
    /// # Errors
    ///
    /// [`FileError::Write`] or [`FileError::Rename`].
    pub fn commit(self) -> Result<(), FileError> {
        let Self {
            path,
            writer,
            mut temporary,
        } = self;
        let from = temporary.0.clone().unwrap_or_default();
        let file = writer.into_inner().map_err(|e| FileError::Write {
            path: from.clone(),
            source: e.into_error(),
        })?;
        // Closed before the rename: some systems refuse to rename an open file.
        drop(file);
        std::fs::rename(&from, &path).map_err(|source| FileError::Rename {
            from: from.clone(),
            to: path,
            source,
        })?;
        // Renamed: there is no temporary file left to remove.
        temporary.0 = None;
        Ok(())
    }

    /// Removes the temporary file (as dropping it does; this says so where it is meant).
    pub fn discard(self) {
        drop(self);
    }
}

/// The path of a temporary file that is removed on drop unless taken (renamed into place).
#[derive(Debug)]
struct Temporary(Option<PathBuf>);

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(path) = self.0.take() {
            // Best effort: a leftover temporary file is harmless, and the next run into the
            // directory removes it (`remove_stale_temporaries`).
            let _ = std::fs::remove_file(path);
        }
    }
}

/// Removes the temporary files (`.<name>.<pid>.<serial>.tmp`) that runs killed mid-write left in
/// `dir`: those whose process is gone. A process is known to be alive only where `/proc` tells
/// (Linux); elsewhere nothing is removed, so a concurrent run's files are never touched.
pub fn remove_stale_temporaries(dir: &Path) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
            continue;
        };
        // `<result name>.<pid>.<serial>`: the pid is the second field from the end.
        let mut fields = stem.rsplit('.');
        let (Some(serial), Some(pid)) = (fields.next(), fields.next()) else {
            continue;
        };
        if serial.parse::<usize>().is_err() {
            continue;
        }
        if let Ok(pid) = pid.parse::<u32>()
            && pid != std::process::id()
            && !proc.join(pid.to_string()).exists()
        {
            // Best effort: a file that cannot be removed only stays where it was.
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly on purpose

    use std::io::Write as _;
    use std::path::{Path, PathBuf};

    use super::AtomicFile;

    /// A fresh, empty directory under the system's temporary directory.
    fn fresh(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("coop-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_file_dropped_or_discarded_before_its_commit_leaves_nothing() {
        let dir = fresh("dropped");
        let mut dropped = AtomicFile::create(&dir, "a.csv").unwrap();
        writeln!(dropped.writer(), "half a file").unwrap();
        let mut discarded = AtomicFile::create(&dir, "b.csv").unwrap();
        writeln!(discarded.writer(), "half a file").unwrap();
        assert_eq!(names(&dir).len(), 2, "{:?}", names(&dir));
        drop(dropped);
        discarded.discard();
        assert_eq!(names(&dir), Vec::<String>::new());
        let mut committed = AtomicFile::create(&dir, "c.csv").unwrap();
        writeln!(committed.writer(), "whole").unwrap();
        committed.commit().unwrap();
        assert_eq!(names(&dir), ["c.csv"]);
        assert_eq!(
            std::fs::read_to_string(dir.join("c.csv")).unwrap(),
            "whole\n"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_rename_removes_the_temporary_file() {
        let dir = fresh("rename");
        // A directory under the final name: the rename fails.
        std::fs::create_dir(dir.join("d.csv")).unwrap();
        std::fs::write(dir.join("d.csv").join("inside"), "x").unwrap();
        let mut file = AtomicFile::create(&dir, "d.csv").unwrap();
        writeln!(file.writer(), "whole").unwrap();
        assert!(file.commit().is_err());
        assert_eq!(names(&dir), ["d.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
