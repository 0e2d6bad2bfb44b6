//! What the sweep measures: its step counts, arm counts, tolerances, batch and repetitions.

use coop_bench::{paper, ring};
use coop_planner::Mode;

/// The command this binary is run with (written next to the table).
pub const COMMAND: &str = "cargo run --release -p coop-bench --bin sweep";
/// Smallest eps_p drawn (the log axis would otherwise run down to exact zeros).
pub const EPS_FLOOR: f64 = 1e-16;

/// Step counts and repetitions per plan (the median and the fastest are reported).
pub const SWEEP: [(usize, usize); 5] = [
    (40, 7),
    (400, 7),
    (1000, 7),
    (10_000, 7),
    (paper::SWEEP_LARGEST, 5),
];

/// Arm counts, step count and modes of the ring sweep (`coop_bench::ring`), and its repetitions.
pub const RING_ARMS: [usize; 6] = ring::ARMS;
/// The ring sweep's step count.
pub const RING_STEPS: usize = ring::STEPS;
/// The ring sweep's modes.
pub const RING_MODES: [Mode; 2] = ring::MODES;
/// The ring sweep's repetitions per row.
pub const RING_REPETITIONS: usize = 5;
/// The smallest N of the spread of time per arm-step over N.
pub const SPREAD_FROM: usize = 400;

/// The open loop's spread over N against `sigma_tolerance` (see `tolerance::table`): besides
/// the task's own (the default), a looser one, and one so loose that a plan needs almost no
/// certificate.
pub const LOOSER_TOLERANCES: [f64; 2] = [0.05, 0.9];
/// The step counts of that table: the ends of the spread over N.
pub const TOLERANCE_STEPS: [usize; 2] = [SPREAD_FROM, paper::SWEEP_LARGEST];
/// That table's repetitions per row.
pub const TOLERANCE_REPETITIONS: usize = 5;

/// Plans in the parallel-batch measurement.
pub const BATCH_PLANS: usize = 16;
/// Threads of the parallel batch.
pub const BATCH_THREADS: usize = 2;
/// Repetitions of the batch (its serial run is timed twice per repetition).
pub const BATCH_REPETITIONS: usize = 15;

/// The command's path (`cli::table`): its step counts (the paper example's smallest N of the
/// spread and the largest), modes (the cheapest step and the dearest but RK4) and repetitions.
pub const CLI_STEPS: [usize; 2] = [1000, paper::SWEEP_LARGEST];
/// See [`CLI_STEPS`].
pub const CLI_MODES: [Mode; 2] = [Mode::OpenLoop, Mode::Newton];
/// See [`CLI_STEPS`].
pub const CLI_REPETITIONS: usize = 5;
