//! Batches of independent runs on rayon's threads, the costliest first.
//!
//! A batch of plans mixes cheap and costly runs (an open-loop plan at N = 1000 takes between a
//! quarter and a third of the time of an RK4 one). Rayon's `par_iter` splits the list in halves
//! and each thread works through its half in order, so a costly run can start last and leave
//! the other threads idle while it finishes (on the sweep's batch of 16 mixed plans on two
//! threads, for up to an RK4 plan's time, a fifth of the batch's). Handing the runs out one at a
//! time from a list sorted by decreasing cost (Graham's "longest processing time first" list
//! scheduling, whose makespan is within 4/3 of the optimum; R. L. Graham, "Bounds on
//! multiprocessing timing anomalies", SIAM J. Appl. Math. 17, 1969) keeps every thread busy
//! until the last, short, runs.
//!
//! The pools of `coop plan --threads` and `coop layout` ([`thread_pool`]) pin each worker to a
//! CPU of its own: left to itself, Linux may wake the second worker on the first one's CPU and
//! keep it there while the other CPU idles, which on a 2-vCPU machine makes a batch's time vary
//! by more than a third from one run to the next (docs/performance.md, "Parallel batches").

use coop_planner::Mode;
use rayon::prelude::*;

/// `f` of every item, run on the current rayon pool (`ThreadPool::install` chooses it), started
/// in decreasing order of `cost` and handed to the threads one at a time; the results come back
/// in the order of `items`. Each item runs once, whatever the number of threads, so a
/// deterministic `f` gives the same results as a serial loop.
pub fn map_costliest_first<T, R, C, F>(items: &[T], cost: C, f: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    C: Fn(&T) -> f64,
    F: Fn(&T) -> R + Sync + Send,
{
    let mut order: Vec<usize> = (0..items.len()).collect();
    // Stable, and total on NaN: equal costs keep the items' order.
    order.sort_by(|&a, &b| cost(&items[b]).total_cmp(&cost(&items[a])));
    let mut done: Vec<(usize, R)> = order
        .into_iter()
        .par_bridge()
        .map(|index| (index, f(&items[index])))
        .collect();
    done.sort_unstable_by_key(|&(index, _)| index);
    done.into_iter().map(|(_, result)| result).collect()
}

/// A rayon pool of `threads` workers (`None`: rayon's default, `RAYON_NUM_THREADS` or one per
/// logical CPU). With `pin`, and when this thread may run on at least as many CPUs as the pool
/// has workers (its affinity mask: `taskset` and cgroups narrow it), worker `k` is pinned to
/// the `k`-th of those CPUs, so that no two workers share one while another idles; a pool of
/// one worker, or more workers than CPUs, is left to the scheduler. Pinning is best effort: a
/// worker the system refuses to pin runs unpinned (on macOS the pin is only a hint).
///
/// # Errors
///
/// rayon's, when it cannot start the threads.
pub fn thread_pool(
    threads: Option<usize>,
    pin: bool,
) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    let builder = rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0));
    match core_affinity::get_core_ids() {
        Some(cpus) if pin => builder
            .start_handler(move |k| {
                // The handler runs on the new worker, so this is the pool's size (rayon's
                // default when `threads` is `None`).
                let workers = rayon::current_num_threads();
                if workers >= 2 && workers <= cpus.len() {
                    // Best effort (see above): the pool works either way.
                    let _pinned = core_affinity::set_for_current(cpus[k]);
                }
            })
            .build(),
        _ => builder.build(),
    }
}

/// A rough cost of one plan of `steps` steps in `mode`, in units of one open-loop step of the
/// same task, for ordering batches: the ratios of the plans' times at N = 1000 on the paper
/// example in the sweep of `docs/performance.md` (`cargo run --release -p coop-bench --bin
/// sweep`, 2026-12-15), rounded. Closed loop adds a residual to the open loop's step; RK2 takes
/// two Jacobian solves a step and RK4 four; Newton takes one iteration from its predictor and a
/// second forward kinematics to see that it converged. Only the order matters; RK2 and Newton
/// are within 5 % of each other.
pub fn plan_cost(steps: usize, mode: Mode) -> f64 {
    let per_step = match mode {
        Mode::OpenLoop => 1.0,
        Mode::ClosedLoop => 1.2,
        Mode::OpenLoopRk2 => 2.2,
        Mode::Newton => 2.3,
        Mode::OpenLoopRk4 => 4.0,
    };
    (steps as f64 + 1.0) * per_step
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;

    #[test]
    fn results_come_back_in_item_order_on_any_thread_count() {
        let items: Vec<u64> = (0..40).map(|k| (k * 7919) % 101).collect();
        let expected: Vec<u64> = items.iter().map(|x| x * x + 1).collect();
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            let got = pool.install(|| map_costliest_first(&items, |&x| x as f64, |x| x * x + 1));
            assert_eq!(got, expected, "{threads} threads");
        }
    }

    #[test]
    fn one_thread_starts_the_costliest_first_and_equal_costs_in_item_order() {
        let items = [
            (1.0, 'a'),
            (5.0, 'b'),
            (3.0, 'c'),
            (5.0, 'd'),
            (f64::NAN, 'e'),
        ];
        let started = Mutex::new(Vec::new());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            map_costliest_first(
                &items,
                |&(cost, _)| cost,
                |&(_, name)| started.lock().expect("not poisoned").push(name),
            )
        });
        // NaN sorts above every number in total_cmp, so it goes first.
        assert_eq!(
            started.into_inner().expect("not poisoned"),
            ['e', 'b', 'd', 'c', 'a']
        );
    }

    /// The CPUs worker threads of `pool` may run on, one list per worker.
    fn worker_cpus(pool: &rayon::ThreadPool) -> Vec<Vec<usize>> {
        let n = pool.current_num_threads();
        let cpus = Mutex::new(vec![Vec::new(); n]);
        pool.broadcast(|ctx| {
            let allowed: Vec<usize> = core_affinity::get_core_ids()
                .unwrap_or_default()
                .iter()
                .map(|c| c.id)
                .collect();
            cpus.lock().expect("not poisoned")[ctx.index()] = allowed;
        });
        cpus.into_inner().expect("not poisoned")
    }

    #[test]
    fn a_pinned_pool_gives_each_worker_its_own_cpu_when_there_are_enough() {
        let mine: Vec<usize> = core_affinity::get_core_ids()
            .expect("the affinity mask")
            .iter()
            .map(|c| c.id)
            .collect();
        // rayon's default count, one worker, two, and (on a small machine) one more than there
        // are CPUs.
        let mut counts = vec![None, Some(1), Some(2)];
        if mine.len() <= 16 {
            counts.push(Some(mine.len() + 1));
        }
        for threads in counts {
            let pinned = worker_cpus(&thread_pool(threads, true).expect("a pool"));
            let free = worker_cpus(&thread_pool(threads, false).expect("a pool"));
            let workers = pinned.len();
            assert!(free.iter().all(|cpus| *cpus == mine), "{free:?}");
            // Elsewhere a pin need not show in the affinity mask (macOS takes it as a hint).
            if cfg!(target_os = "linux") && workers >= 2 && workers <= mine.len() {
                let expected: Vec<Vec<usize>> = mine[..workers].iter().map(|&c| vec![c]).collect();
                assert_eq!(pinned, expected);
            } else if workers < 2 || workers > mine.len() {
                assert!(pinned.iter().all(|cpus| *cpus == mine), "{pinned:?}");
            }
        }
    }

    #[test]
    fn pinned_and_unpinned_pools_give_the_serial_results() {
        let items: Vec<u64> = (0..40).map(|k| (k * 7919) % 101).collect();
        let expected: Vec<u64> = items.iter().map(|x| x * x + 1).collect();
        for pin in [true, false] {
            let pool = thread_pool(Some(2), pin).expect("a pool");
            let got = pool.install(|| map_costliest_first(&items, |&x| x as f64, |x| x * x + 1));
            assert_eq!(got, expected, "pin {pin}");
        }
    }

    #[test]
    fn plan_cost_orders_modes_as_the_sweep_measures_them() {
        let order = [
            Mode::OpenLoopRk4,
            Mode::Newton,
            Mode::OpenLoopRk2,
            Mode::ClosedLoop,
            Mode::OpenLoop,
        ];
        for pair in order.windows(2) {
            assert!(
                plan_cost(1000, pair[0]) > plan_cost(1000, pair[1]),
                "{pair:?}"
            );
        }
        assert!(plan_cost(10_000, Mode::OpenLoop) > plan_cost(1000, Mode::OpenLoopRk4));
    }
}
