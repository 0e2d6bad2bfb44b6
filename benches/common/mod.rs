//! What every criterion bench of this crate shares (included by each bench file as `mod common`).

use std::time::Duration;

use criterion::Criterion;

/// One second of warm-up and `measurement_secs` of measurement: short enough for `just bench-all`
/// on 2 cores, long enough for stable medians of sub-microsecond steps.
pub fn config(measurement_secs: u64) -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(measurement_secs))
}
