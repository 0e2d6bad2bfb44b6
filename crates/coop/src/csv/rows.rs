//! The text of the rows: both files' headers, and each instant of a batch as its rows.

use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

use coop_planner::Mode;

use super::Batch;
use crate::files::{AtomicFile, FileError};
use crate::shortest::push_f64;
use crate::task::Task;

/// The two files (none when the thread writing them was lost) and the text of their rows.
#[derive(Debug)]
pub(super) struct Rows {
    files: Option<(AtomicFile, AtomicFile)>,
    names: Vec<String>,
    /// The q columns of the trajectory file: the most joints of any arm.
    dof: usize,
    /// One instant's rows, built here and handed to the file's buffer whole.
    line: Vec<u8>,
    /// `step,t,` of the instant.
    prefix: Vec<u8>,
    /// The first write that failed, and its file.
    failure: Option<(PathBuf, io::Error)>,
}

impl Rows {
    /// Creates both files and writes their headers; on failure both are removed.
    pub(super) fn create(dir: &Path, task: &Task, n: usize, mode: Mode) -> Result<Self, FileError> {
        let names: Vec<String> = task.arms.iter().map(|a| a.name.clone()).collect();
        let mut trajectory = AtomicFile::create(dir, &super::trajectory_name(mode, n))?;
        let mut errors = match AtomicFile::create(dir, &super::errors_name(mode, n)) {
            Ok(file) => file,
            Err(e) => {
                trajectory.discard();
                return Err(e);
            }
        };
        // As many q columns as the arm with the most joints has, the cells past an arm's own
        // joints left empty.
        let dof = task
            .system
            .arms()
            .iter()
            .map(|a| a.model.dof())
            .max()
            .unwrap_or(6);
        let joints: Vec<String> = (1..=dof).map(|j| format!("q{j}")).collect();
        let sigmas: Vec<String> = names.iter().map(|a| format!("sigma_min_{a}")).collect();
        let headers = writeln!(trajectory.writer(), "step,t,arm,{}", joints.join(","))
            .map_err(|e| (trajectory.temporary().to_owned(), e))
            .and_then(|()| {
                writeln!(
                    errors.writer(),
                    "step,t,eps_p_m,eps_o_rad,master_position_error_m,\
                     master_orientation_error_rad,{}",
                    sigmas.join(",")
                )
                .map_err(|e| (errors.temporary().to_owned(), e))
            });
        if let Err((path, source)) = headers {
            trajectory.discard();
            errors.discard();
            return Err(FileError::Write { path, source });
        }
        Ok(Self {
            files: Some((trajectory, errors)),
            names,
            dof,
            line: Vec::with_capacity(1024),
            prefix: Vec::with_capacity(32),
            failure: None,
        })
    }

    /// Rows without files, which fail to commit naming `path`: the writing thread was lost.
    pub(super) fn lost(path: PathBuf) -> Self {
        let source = io::Error::other("the thread writing the CSV files stopped");
        Self {
            files: None,
            names: Vec::new(),
            dof: 0,
            line: Vec::new(),
            prefix: Vec::new(),
            failure: Some((path, source)),
        }
    }

    /// The temporary files' paths, trajectory first.
    pub(super) fn temporaries(&self) -> [PathBuf; 2] {
        match &self.files {
            Some((t, e)) => [t.temporary().to_owned(), e.temporary().to_owned()],
            None => [PathBuf::new(), PathBuf::new()],
        }
    }

    /// Every instant of `batch`, unless a write failed before.
    pub(super) fn write(&mut self, batch: &Batch) {
        if self.failure.is_some() {
            return;
        }
        let scalars_per_instant = 5 + self.names.len();
        let (mut joints, mut q) = (batch.joints.iter(), batch.q.as_slice());
        for (&step, scalars) in batch
            .steps
            .iter()
            .zip(batch.scalars.chunks(scalars_per_instant))
        {
            if let Err(failure) = self.instant(step, scalars, &mut joints, &mut q) {
                self.failure = Some(failure);
                return;
            }
        }
    }

    /// The rows of one instant, its joint values taken off the front of `q`: formatted into
    /// one buffer, then one write per file.
    fn instant(
        &mut self,
        step: usize,
        scalars: &[f64],
        joints: &mut std::slice::Iter<'_, u8>,
        q: &mut &[f64],
    ) -> Result<(), (PathBuf, io::Error)> {
        let Some((trajectory, errors)) = &mut self.files else {
            return Ok(());
        };
        let (line, prefix) = (&mut self.line, &mut self.prefix);
        prefix.clear();
        prefix.extend_from_slice(itoa::Buffer::new().format(step).as_bytes());
        prefix.push(b',');
        push_f64(prefix, scalars[0]);
        prefix.push(b',');
        line.clear();
        for name in &self.names {
            let count = joints.next().map_or(0, |&n| usize::from(n)).min(q.len());
            let (values, rest) = q.split_at(count);
            *q = rest;
            line.extend_from_slice(prefix);
            line.extend_from_slice(name.as_bytes());
            for &v in values {
                line.push(b',');
                push_f64(line, v);
            }
            line.resize(line.len() + self.dof.saturating_sub(count), b',');
            line.push(b'\n');
        }
        write_to(trajectory, line)?;
        line.clear();
        line.extend_from_slice(prefix);
        for (i, &v) in scalars[1..].iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            push_f64(line, v);
        }
        line.push(b'\n');
        write_to(errors, line)
    }

    /// Renames both files into place, or removes them if a write failed.
    pub(super) fn commit(self) -> Result<(), FileError> {
        let files = self.files;
        if let Some((path, source)) = self.failure {
            if let Some((trajectory, errors)) = files {
                trajectory.discard();
                errors.discard();
            }
            return Err(FileError::Write { path, source });
        }
        match files {
            Some((trajectory, errors)) => {
                trajectory.commit()?;
                errors.commit()
            }
            None => Ok(()),
        }
    }

    /// Removes both files.
    pub(super) fn discard(self) {
        if let Some((trajectory, errors)) = self.files {
            trajectory.discard();
            errors.discard();
        }
    }
}

/// `bytes` into `file`'s buffer; the error names the file.
fn write_to(file: &mut AtomicFile, bytes: &[u8]) -> Result<(), (PathBuf, io::Error)> {
    file.writer()
        .write_all(bytes)
        .map_err(|e| (file.temporary().to_owned(), e))
}
