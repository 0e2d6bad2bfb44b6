//! The parallel batch: serial against 2-thread runs of a batch of plans, pinned and unpinned,
//! beside a control of pure arithmetic through the same pool.

use std::error::Error;
use std::time::{Duration, Instant};

use coop::task::Task;
use coop_bench::paper;
use coop_planner::{Mode, RunSummary};

use crate::config::{BATCH_PLANS, BATCH_REPETITIONS, BATCH_THREADS};
use crate::tables::format_duration;
use crate::timing::Timing;

/// Multiply-adds in one work unit of the batch's control: as long as the batch's mean plan
/// (about 1.4 ms on this machine class), so that the control and the batch last alike.
const CONTROL_UNIT: u64 = 3 << 19;

/// The batch: the paper example at N = 1000 in each mode in turn, `BATCH_PLANS` plans.
fn batch_plans() -> Vec<(usize, Mode)> {
    (0..BATCH_PLANS)
        .map(|k| (1000, Mode::ALL[k % Mode::ALL.len()]))
        .collect()
}

/// One work unit of the control: four independent chains of multiplications and additions (not
/// `mul_add`, a libm call without the FMA target feature), no memory, no allocation; only the
/// core it runs on can hold it up.
fn control_unit(seed: u64) -> f64 {
    let mut x = [seed as f64, 1.0, 2.0, 3.0];
    for _ in 0..CONTROL_UNIT / 4 {
        for xi in &mut x {
            *xi = std::hint::black_box(*xi) * 0.999_999 + 1e-9;
        }
    }
    x.iter().sum()
}

/// The batch's serial and parallel times, and those of its control. A "cold" parallel run
/// follows a serial one, during which the pool's second worker slept; a "warm" one follows the
/// cold one at once.
pub struct BatchTimings {
    serial: Timing,
    parallel_cold: Timing,
    parallel_warm: Timing,
    /// On an unpinned pool (`--no-pin`), right after a serial run.
    parallel_unpinned: Timing,
    control_serial: Timing,
    control_parallel_cold: Timing,
    control_parallel_warm: Timing,
}

/// Serial and parallel time of the batch (on the pool, the costliest plans first:
/// `coop::batch`), after checking that both give the same summaries; and the same for a
/// control of `BATCH_PLANS` equal units of pure arithmetic ([`control_unit`]) through the same
/// pool and scheduler. The control's speed-up is what the machine gives any two-thread job at
/// the time (its two vCPUs are shared with other tenants): the batch can do no better.
pub fn measure(task: &Task) -> Result<BatchTimings, Box<dyn Error>> {
    let plans = batch_plans();
    let run_serial = || -> Result<Vec<RunSummary>, Box<dyn Error>> {
        Ok(plans
            .iter()
            .map(|&(n, mode)| paper::plan_once(task, n, mode))
            .collect::<Result<_, _>>()?)
    };
    // Pinned, as `coop plan --threads` pins its pool (see `coop::batch::thread_pool`).
    let pool = coop::batch::thread_pool(Some(BATCH_THREADS), true)?;
    let unpinned = coop::batch::thread_pool(Some(BATCH_THREADS), false)?;
    let run_parallel_on = |pool: &rayon::ThreadPool| -> Result<Vec<RunSummary>, Box<dyn Error>> {
        Ok(pool.install(|| {
            coop::batch::map_costliest_first(
                &plans,
                |&(n, mode)| coop::batch::plan_cost(n, mode),
                |&(n, mode)| paper::plan_once(task, n, mode),
            )
            .into_iter()
            .collect::<Result<_, _>>()
        })?)
    };
    let run_parallel = || run_parallel_on(&pool);
    let serial = run_serial()?;
    if serial != run_parallel()? || serial != run_parallel_on(&unpinned)? {
        return Err("a parallel batch differs from the serial one".into());
    }
    let units: Vec<u64> = (0..BATCH_PLANS as u64).collect();
    let control_serial = || units.iter().map(|&u| control_unit(u)).collect::<Vec<_>>();
    let control_parallel =
        || pool.install(|| coop::batch::map_costliest_first(&units, |_| 1.0, |&u| control_unit(u)));
    if control_serial() != control_parallel() {
        return Err("the parallel control differs from the serial one".into());
    }
    // The runs alternate, so that a change in what else the machine runs falls on all their
    // medians alike. Each parallel run is timed twice in a row: the first starts after a
    // serial run of about 20 ms, in which the second worker slept, and an unpinned pool may
    // wake that worker on the busy CPU (docs/performance.md, "Parallel batches"); the pair
    // shows whether any such cost is left, and an unpinned run after a serial one of its own
    // shows what the pinning changes.
    let mut times: [Vec<Duration>; 7] = Default::default();
    let mut time = |k: usize, run: &mut dyn FnMut() -> Result<(), Box<dyn Error>>| {
        let start = Instant::now();
        let result = run();
        times[k].push(start.elapsed());
        result
    };
    for _ in 0..BATCH_REPETITIONS {
        for k in [0, 3, 0, 1, 2] {
            time(k, &mut || match k {
                0 => run_serial().map(|r| drop(std::hint::black_box(r))),
                3 => run_parallel_on(&unpinned).map(|r| drop(std::hint::black_box(r))),
                _ => run_parallel().map(|r| drop(std::hint::black_box(r))),
            })?;
        }
        time(4, &mut || {
            std::hint::black_box(control_serial());
            Ok(())
        })?;
        for k in [5, 6] {
            time(k, &mut || {
                std::hint::black_box(control_parallel());
                Ok(())
            })?;
        }
    }
    // The fields in the order of the indices above.
    let mut timings = times.into_iter().map(Timing::of);
    let mut next = || timings.next().unwrap_or_default();
    Ok(BatchTimings {
        serial: next(),
        parallel_cold: next(),
        parallel_warm: next(),
        parallel_unpinned: next(),
        control_serial: next(),
        control_parallel_cold: next(),
        control_parallel_warm: next(),
    })
}

/// The batch's line of the report: its speed-ups, cold and warm, and its control's.
pub fn line(b: &BatchTimings) -> String {
    let ratio = |a: Duration, b: Duration| a.as_secs_f64() / b.as_secs_f64();
    let speed_ups = |serial: &Timing, parallel: &Timing| {
        format!(
            "{:.2}x (fastest {:.2}x)",
            ratio(serial.median, parallel.median),
            ratio(serial.fastest, parallel.fastest)
        )
    };
    format!(
        "Batch: {BATCH_PLANS} independent plans (the paper example, N = 1000, every mode in \
         turn), serially {} (fastest {}) and on {BATCH_THREADS} rayon threads {} (fastest {}) \
         right after the serial run and {} (fastest {}) right after that (medians of \
         {BATCH_REPETITIONS}, {} serial; same summaries checked): speed-up {} cold and {} warm. \
         Unpinned (`--no-pin`), right after a serial run: {} (fastest {}), speed-up {}. Control, \
         alternating with the batch: {BATCH_PLANS} equal units of pure arithmetic (no memory) on \
         the same pool, serially {} and on {BATCH_THREADS} threads {} cold and {} warm: {} cold \
         and {} warm. The control's figures are what this machine's shared vCPUs gave any \
         two-thread job during the measurement.",
        format_duration(b.serial.median),
        format_duration(b.serial.fastest),
        format_duration(b.parallel_cold.median),
        format_duration(b.parallel_cold.fastest),
        format_duration(b.parallel_warm.median),
        format_duration(b.parallel_warm.fastest),
        2 * BATCH_REPETITIONS,
        speed_ups(&b.serial, &b.parallel_cold),
        speed_ups(&b.serial, &b.parallel_warm),
        format_duration(b.parallel_unpinned.median),
        format_duration(b.parallel_unpinned.fastest),
        speed_ups(&b.serial, &b.parallel_unpinned),
        format_duration(b.control_serial.median),
        format_duration(b.control_parallel_cold.median),
        format_duration(b.control_parallel_warm.median),
        speed_ups(&b.control_serial, &b.control_parallel_cold),
        speed_ups(&b.control_serial, &b.control_parallel_warm),
    )
}
