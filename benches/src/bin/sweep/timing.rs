//! Wall-time measurement: the median and the fastest of a row's repetitions, taken in rounds
//! over all rows and in windows of at least [`SAMPLE_WINDOW`].

use std::error::Error;
use std::time::{Duration, Instant};

/// How long one timed repetition of a cell lasts at least: a cell whose plan is shorter runs it
/// several times per repetition (see [`interleaved_timings`]).
pub const SAMPLE_WINDOW: Duration = Duration::from_millis(50);

/// The most plans in one repetition (a bound for plans far shorter than [`SAMPLE_WINDOW`]).
pub const MAX_PLANS_PER_SAMPLE: u32 = 10_000;

/// The wall times of a row's repetitions.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timing {
    /// The median.
    pub median: Duration,
    /// The fastest: what the plan costs when nothing else holds up this core; the least moved
    /// by the other tenants of the machine (see [`interleaved_timings`]).
    pub fastest: Duration,
}

impl Timing {
    /// The median and the fastest of `times` (zero for none).
    pub fn of(mut times: Vec<Duration>) -> Self {
        times.sort();
        Timing {
            median: times.get(times.len() / 2).copied().unwrap_or_default(),
            fastest: times.first().copied().unwrap_or_default(),
        }
    }
}

/// Time per arm-step (ns) of a plan of `steps` steps of `arms` arms that took `time`.
pub fn ns_per_arm_step(time: Duration, steps: usize, arms: usize) -> f64 {
    time.as_secs_f64() * 1e9 / (steps * arms) as f64
}

/// Largest over smallest of `values` (NaN for none).
pub fn spread(values: impl Iterator<Item = f64>) -> f64 {
    let (low, high) = values.fold((f64::INFINITY, 0.0_f64), |(low, high), x| {
        (low.min(x), high.max(x))
    });
    if low.is_finite() {
        high / low
    } else {
        f64::NAN
    }
}

/// The median and the fastest wall time of each cell's plans, measured in rounds: after one
/// untimed plan of every cell, each round times one repetition of every cell that still needs
/// repetitions, so the repetitions of a cell are spread over the whole measurement. The
/// machine's cores are shared and what else runs on them changes within seconds: timing a
/// cell's repetitions back to back would put such a change on one row of the table only.
///
/// A repetition lasts at least `window`: a cell whose untimed plan took less runs
/// `ceil(window / that time)` plans per repetition (at most [`MAX_PLANS_PER_SAMPLE`]) and
/// counts their mean. A short plan timed alone catches the host in one state, busy or not,
/// while a long one averages over both; with a window every row's repetition averages over
/// about as long a stretch of the host's load (a spell longer than the rounds still moves all
/// the rows it falls on). The fastest repetition is the cost with the core to itself over a
/// whole window.
pub fn interleaved_timings<C>(
    cells: &[C],
    repetitions: impl Fn(&C) -> usize,
    window: Duration,
    mut plan: impl FnMut(&C) -> Result<(), Box<dyn Error>>,
) -> Result<Vec<Timing>, Box<dyn Error>> {
    let mut plans_per_sample = Vec::with_capacity(cells.len());
    for cell in cells {
        let start = Instant::now();
        plan(cell)?;
        plans_per_sample.push(plans_per_window(start.elapsed(), window));
    }
    let rounds = cells.iter().map(&repetitions).max().unwrap_or(0);
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); cells.len()];
    for round in 0..rounds {
        for ((cell, cell_times), &plans) in cells.iter().zip(&mut times).zip(&plans_per_sample) {
            if round < repetitions(cell) {
                let start = Instant::now();
                for _ in 0..plans {
                    plan(cell)?;
                }
                cell_times.push(start.elapsed() / plans);
            }
        }
    }
    Ok(times.into_iter().map(Timing::of).collect())
}

/// Plans of `once` each that fill `window`: at least 1, at most [`MAX_PLANS_PER_SAMPLE`].
pub fn plans_per_window(once: Duration, window: Duration) -> u32 {
    if once >= window {
        return 1;
    }
    let plans = (window.as_secs_f64() / once.as_secs_f64()).ceil();
    if plans.is_finite() {
        (plans as u32).clamp(1, MAX_PLANS_PER_SAMPLE)
    } else {
        MAX_PLANS_PER_SAMPLE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_warm_every_cell_then_time_one_plan_of_each_cell_per_round() {
        let cells = [('a', 2), ('b', 3), ('c', 1)];
        let mut calls = Vec::new();
        let timings = interleaved_timings(
            &cells,
            |&(_, repetitions)| repetitions,
            Duration::ZERO,
            |&(name, _)| {
                calls.push(name);
                Ok(())
            },
        )
        .expect("no plan fails");
        // Warm-up a b c; round 0: a b c; round 1: a b; round 2: b.
        assert_eq!(calls, ['a', 'b', 'c', 'a', 'b', 'c', 'a', 'b', 'b']);
        assert_eq!(timings.len(), cells.len());
        assert!(timings.iter().all(|t| t.fastest <= t.median));
    }

    #[test]
    fn short_plans_run_several_times_per_repetition() {
        // An instant closure against an hour's window: every repetition runs the cap.
        let mut calls = 0u32;
        let timings = interleaved_timings(
            &[()],
            |_| 2,
            Duration::from_secs(3600),
            |_| {
                calls += 1;
                Ok(())
            },
        )
        .expect("no plan fails");
        assert_eq!(calls, 1 + 2 * MAX_PLANS_PER_SAMPLE);
        assert_eq!(timings.len(), 1);
        assert_eq!(
            plans_per_window(Duration::from_millis(60), SAMPLE_WINDOW),
            1
        );
        assert_eq!(
            plans_per_window(Duration::from_micros(300), SAMPLE_WINDOW),
            167
        );
        assert_eq!(
            plans_per_window(Duration::ZERO, SAMPLE_WINDOW),
            MAX_PLANS_PER_SAMPLE
        );
    }

    #[test]
    fn a_failing_plan_stops_the_rounds() {
        let mut calls = 0;
        let result = interleaved_timings(
            &[1, 2],
            |_| 3,
            Duration::ZERO,
            |&cell| {
                calls += 1;
                if cell == 2 && calls > 2 {
                    Err("no".into())
                } else {
                    Ok(())
                }
            },
        );
        assert!(result.is_err());
        assert_eq!(calls, 4);
    }

    #[test]
    fn spread_is_largest_over_smallest() {
        assert_eq!(spread([2.0, 4.0, 3.0].into_iter()), 2.0);
        assert_eq!(spread([5.0].into_iter()), 1.0);
        assert!(spread(std::iter::empty()).is_nan());
    }

    #[test]
    fn timing_of_takes_the_middle_and_the_least() {
        let ms = Duration::from_millis;
        let t = Timing::of(vec![ms(5), ms(1), ms(3)]);
        assert_eq!((t.median, t.fastest), (ms(3), ms(1)));
        let none = Timing::of(Vec::new());
        assert_eq!(
            (none.median, none.fastest),
            (Duration::ZERO, Duration::ZERO)
        );
    }
}
