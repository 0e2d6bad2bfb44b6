//! The directory of `coop plan --out`: the result files coop writes there, refused or removed
//! before a run so that the directory never mixes two runs, and what an interrupt leaves.

use std::io;
use std::path::Path;

use anyhow::{Context as _, bail};
use coop::files::remove_stale_temporaries;

use crate::interrupt::{self, Interrupted};
use crate::plan_files::{TASK_JSON, is_result_file};

/// The result files of coop in `dir`, sorted (none if `dir` does not exist).
pub fn result_files(dir: &Path) -> io::Result<Vec<String>> {
    let entries = match std::fs::read_dir(dir) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        entries => entries?,
    };
    let mut names = Vec::new();
    for entry in entries {
        let entry = entry?;
        if let Some(name) = entry.file_name().to_str()
            && is_result_file(name)
            && entry.file_type()?.is_file()
        {
            names.push(name.to_owned());
        }
    }
    names.sort();
    Ok(names)
}

/// Readies the --out directory before anything runs: refuses coop's earlier results there
/// (without `force`) or removes them all, other N and modes included (with it); creates the
/// directory and removes the temporary files that killed runs left.
pub fn prepare(dir: &Path, force: bool) -> anyhow::Result<()> {
    let shown = dir.display();
    let earlier =
        result_files(dir).with_context(|| format!("--out {shown}: cannot read the directory"))?;
    if !force && !earlier.is_empty() {
        bail!(
            "--out {shown}: {} already there ({}); pass --force to replace the results",
            if earlier.len() == 1 {
                "a result file is"
            } else {
                "result files are"
            },
            earlier.join(", ")
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--out {shown}: cannot create the directory"))?;
    remove_stale_temporaries(dir);
    // Only the names matched above: a file of the user's is never touched.
    for name in &earlier {
        std::fs::remove_file(dir.join(name))
            .with_context(|| format!("--force: cannot remove the earlier result {shown}/{name}"))?;
    }
    Ok(())
}

/// Fails with [`Interrupted`] if a signal asked to stop, saying what `dir` (the --out
/// directory, if any) holds: nothing unfinished, and the runs finished before it.
pub fn stop_if_interrupted(dir: Option<&Path>) -> anyhow::Result<()> {
    if !interrupt::requested() {
        return Ok(());
    }
    let Some(dir) = dir else {
        return Err(Interrupted("no file written".into()).into());
    };
    let shown = dir.display();
    let kept = result_files(dir).unwrap_or_default();
    let message = if kept.iter().any(|n| n == TASK_JSON) {
        format!("the results in {shown} were complete")
    } else if kept.is_empty() {
        format!("removed the unfinished files in {shown}")
    } else {
        format!(
            "removed the unfinished files in {shown}; kept the finished runs' {} (no {TASK_JSON}: \
             not every run is there)",
            kept.join(", ")
        )
    };
    Err(Interrupted(message).into())
}
