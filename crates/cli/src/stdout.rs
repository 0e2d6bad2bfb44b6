//! The command's one way to standard output.

use std::io::{self, Write as _};

use anyhow::Context as _;

/// Writes to stdout; a closed pipe (`coop ... | head`) ends the output quietly.
pub fn print(text: &str) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(e).context("cannot write to stdout"),
        _ => Ok(()),
    }
}
