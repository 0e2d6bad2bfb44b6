//! Ctrl-C (SIGINT) and SIGTERM while a command writes result files.
//!
//! Inside a [`Deferred`] section (the plans of `coop plan --out`, which stream their CSV files),
//! a first signal only sets a flag: every plan polls it once per instant through a
//! [`StopFlag`] and stops, its unfinished files are removed, and the command ends with
//! [`STATUS`] and a line on standard error ([`Interrupted`]). Outside such a section no file is
//! half written, so a signal ends the process at once, with the same status; so does a second
//! signal anywhere, so that a clean-up that hangs never holds the terminal.

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Context as _;
use coop::planner::StopFlag;

/// The exit status of an interrupted command: 128 + SIGINT, as a shell reports Ctrl-C. SIGTERM
/// gives the same, so that a script tests one number.
pub const STATUS: u8 = 130;

/// Set by the first SIGINT or SIGTERM.
static REQUESTED: AtomicBool = AtomicBool::new(false);
/// True while no result file is being written: a signal then ends the process at once.
static AT_ONCE: AtomicBool = AtomicBool::new(true);

/// Installs the handlers of SIGINT and SIGTERM (for the commands that write result files; the
/// others keep the system's default, which ends them at once).
pub fn install() -> anyhow::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    use signal_hook::flag::{register, register_conditional_shutdown};
    for signal in [SIGINT, SIGTERM] {
        // The actions run in the order of registration: both exits read the flags before this
        // signal sets REQUESTED, so a first signal inside a deferred section only sets it.
        (|| {
            register_conditional_shutdown(signal, STATUS.into(), &REQUESTED)?;
            register_conditional_shutdown(signal, STATUS.into(), &AT_ONCE)?;
            register(signal, &REQUESTED)
        })()
        .context("cannot install the handlers of Ctrl-C and SIGTERM")?;
    }
    Ok(())
}

/// A signal asked the command to stop.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// The visitor that stops a plan once a signal asked to (never, where no handler is installed).
pub fn stop_flag() -> StopFlag<'static> {
    StopFlag(&REQUESTED)
}

/// While it lives, a first signal is left to the plans' polling instead of ending the process.
#[must_use = "the section ends when the guard is dropped"]
pub struct Deferred(());

/// Starts a [`Deferred`] section.
pub fn defer() -> Deferred {
    // SeqCst, as the handler reads it: the store is seen before the files are created.
    AT_ONCE.store(false, Ordering::SeqCst);
    Deferred(())
}

impl Drop for Deferred {
    fn drop(&mut self) {
        AT_ONCE.store(true, Ordering::SeqCst);
    }
}

/// A command stopped by a signal, with what it left: `main` prints it and exits with
/// [`STATUS`].
#[derive(Debug)]
pub struct Interrupted(pub String);

impl fmt::Display for Interrupted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "interrupted: {}", self.0)
    }
}

impl std::error::Error for Interrupted {}
