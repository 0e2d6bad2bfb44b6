//! `--threads`: at most one worker per CPU this process may use.

/// The pool size for `--threads K`: K, or the number of CPUs if K is more, with a note on
/// standard error (more workers than CPUs only share them, and pinning is then off).
pub fn capped(threads: Option<u16>) -> Option<usize> {
    let requested = usize::from(threads?);
    let cpus = std::thread::available_parallelism().map_or(requested, usize::from);
    if requested > cpus {
        eprintln!(
            "note: --threads {requested} is more than the {cpus} CPUs this process may use; running {cpus} threads"
        );
        Some(cpus)
    } else {
        Some(requested)
    }
}
