//! [`Solve`], the driver (model.md section 6.2): level 1, then one level
//! sweep after another until a level adds nothing (the stopping rule
//! P_N = P_{N-1}), with progress reports and cancellation.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use super::basin::{Basin, count_levels};
use super::{PENDING, Sweeper};
use crate::error::{CoreError, Result};
use crate::level::{MAX_LEVEL, UNCAPTURABLE, is_valid_level};
use crate::problem::Problem;

/// How the solver runs. None of it changes the result.
///
/// There is no thread count here: the solver runs on the caller's rayon
/// pool (the global one unless the caller `install`s its own).
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Memory the solver may use to cache surrounding-set codes, bytes.
    pub cache_budget_bytes: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            cache_budget_bytes: 4 << 30,
        }
    }
}

/// Progress reports of a [`Solve`] to its observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveEvent {
    /// A level sweep begins over `pending` unassigned states.
    LevelStarted {
        /// Level N being computed.
        level: u8,
        /// States still without a level.
        pending: usize,
    },
    /// Part of the sweep is done (called from worker threads).
    Progress {
        /// Level N being computed.
        level: u8,
        /// States processed so far in this sweep.
        done: usize,
        /// States this sweep processes.
        total: usize,
    },
    /// A level sweep ended.
    LevelFinished {
        /// Level N computed.
        level: u8,
        /// States that got level N.
        new_states: usize,
        /// Wall time of the sweep, s.
        seconds: f64,
    },
}

/// One solve of the basin recursion, configured by builder methods and
/// started by [`Solve::run`] (the shape of argmin's executor):
///
/// ```
/// # use std::sync::atomic::AtomicBool;
/// # use omnicap_core::{Config, Problem, Solve, SolveEvent};
/// # let mut config = Config::nao_paper();
/// # config.analysis.grid = 4;
/// # let problem = Problem::new(&config).unwrap();
/// let stop = AtomicBool::new(false);
/// let show = |e: SolveEvent| {
///     if let SolveEvent::LevelFinished { level, new_states, .. } = e {
///         println!("level {level}: +{new_states}");
///     }
/// };
/// let basin = Solve::new(&problem).observe(&show).cancel(&stop).run().unwrap();
/// # assert_eq!(basin.levels().len(), problem.grid().state_count());
/// ```
///
/// Defaults: no observer, no cancellation, and [`SolveOptions::default`]
/// (a 4 GiB surrounding-set cache budget). None of the settings changes
/// the result.
#[derive(Clone, Copy)]
pub struct Solve<'a> {
    problem: &'a Problem,
    cache_budget_bytes: usize,
    observer: &'a (dyn Fn(SolveEvent) + Sync),
    cancel: Option<&'a AtomicBool>,
}

/// The observer of a [`Solve`] without [`Solve::observe`].
fn ignore_event(_: SolveEvent) {}

impl std::fmt::Debug for Solve<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solve")
            .field("grid", &self.problem.grid().m())
            .field("cache_budget_bytes", &self.cache_budget_bytes)
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}

impl<'a> Solve<'a> {
    /// A solve of `problem` with the defaults above.
    pub fn new(problem: &'a Problem) -> Self {
        Solve {
            problem,
            cache_budget_bytes: SolveOptions::default().cache_budget_bytes,
            observer: &ignore_event,
            cancel: None,
        }
    }

    /// Reports progress to `observer` (called from worker threads; default:
    /// nothing is reported).
    pub fn observe(self, observer: &'a (dyn Fn(SolveEvent) + Sync)) -> Self {
        Solve { observer, ..self }
    }

    /// Stops the solve with [`CoreError::Cancelled`] at the next level once
    /// `flag` is true (default: never cancelled).
    pub fn cancel(self, flag: &'a AtomicBool) -> Self {
        Solve {
            cancel: Some(flag),
            ..self
        }
    }

    /// Memory for the surrounding-set code cache, bytes (default 4 GiB,
    /// [`SolveOptions::cache_budget_bytes`]); past it later levels
    /// recompute the step map (slower, same table).
    pub fn cache_budget_bytes(self, bytes: usize) -> Self {
        Solve {
            cache_budget_bytes: bytes,
            ..self
        }
    }

    /// Takes every setting of `options` (as from
    /// [`crate::budget::estimate`]'s caller).
    pub fn options(self, options: &SolveOptions) -> Self {
        self.cache_budget_bytes(options.cache_budget_bytes)
    }

    /// Solves the basin recursion to its fixed point (Algorithm 1 with the
    /// stopping rule P_N = P_{N-1}).
    ///
    /// Runs on the caller's rayon pool: the global pool, or the one the
    /// caller entered with `ThreadPool::install`. The result does not
    /// depend on it.
    ///
    /// # Errors
    ///
    /// [`CoreError::Cancelled`] when the cancel flag was set,
    /// [`CoreError::LevelOverflow`] when the recursion passes [`MAX_LEVEL`].
    pub fn run(self) -> Result<Basin> {
        solve(
            self.problem,
            &SolveOptions {
                cache_budget_bytes: self.cache_budget_bytes,
            },
            self.observer,
            self.cancel,
        )
    }
}

/// The driver behind [`Solve::run`]: reports progress through `on_event`
/// and stops early when `cancel` becomes true.
fn solve(
    problem: &Problem,
    options: &SolveOptions,
    on_event: &(dyn Fn(SolveEvent) + Sync),
    cancel: Option<&AtomicBool>,
) -> Result<Basin> {
    let is_cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let sweeper = Sweeper::new(problem);
    let n = problem.grid().state_count();
    let mut counts = Vec::new();

    let started = Instant::now();
    on_event(SolveEvent::LevelStarted {
        level: 1,
        pending: n,
    });
    let done = AtomicUsize::new(0);
    let report = |level: u8, total: usize| {
        let done = &done;
        move |k: usize| {
            let d = done.fetch_add(k, Ordering::Relaxed) + k;
            on_event(SolveEvent::Progress {
                level,
                done: d,
                total,
            });
        }
    };
    let (mut table, mut cache) = sweeper.first_level(options.cache_budget_bytes / 2, &report(1, n));
    let added = table.iter().filter(|&&l| l == 1).count();
    // a sole's balanced grid states hold level 0 from the start (feet.md F3)
    let balanced = table.iter().filter(|&&l| l == 0).count();
    tracing::debug!(
        level = 1,
        added,
        cached_words = cache
            .as_ref()
            .map(|c| c.iter().map(|cc| cc.codes.len()).sum::<usize>()),
        "level finished"
    );
    on_event(SolveEvent::LevelFinished {
        level: 1,
        new_states: added,
        seconds: started.elapsed().as_secs_f64(),
    });
    if cache.is_none() {
        tracing::info!(
            "surrounding-set cache exceeds its budget; recomputing the step map per level"
        );
    }
    let mut pending = n - added - balanced;
    if added > 0 {
        counts.push(added as u64);
    }
    let mut level = 1u8;
    while added_last(&counts, level) {
        if is_cancelled() {
            return Err(CoreError::Cancelled);
        }
        if level >= MAX_LEVEL {
            return Err(CoreError::LevelOverflow(MAX_LEVEL));
        }
        level += 1;
        let started = Instant::now();
        on_event(SolveEvent::LevelStarted { level, pending });
        done.store(0, Ordering::Relaxed);
        let next = match cache.as_mut() {
            Some(c) => sweeper.sweep_cached(&table, level, c, &report(level, n)),
            None => sweeper.sweep_streaming(&table, level, &report(level, n)),
        };
        let added = next.iter().filter(|&&l| l == level).count();
        table = next;
        pending -= added;
        tracing::debug!(level, added, "level finished");
        on_event(SolveEvent::LevelFinished {
            level,
            new_states: added,
            seconds: started.elapsed().as_secs_f64(),
        });
        if added > 0 {
            counts.push(added as u64);
        }
    }
    for l in &mut table {
        if *l == PENDING {
            *l = UNCAPTURABLE;
        }
    }
    debug_assert!(table.iter().all(|&l| l == 0 || is_valid_level(l)));
    debug_assert_eq!(count_levels(&table), (balanced as u64, counts.clone()));
    let basin = Basin {
        levels: table,
        new_states_per_level: counts,
        balanced: balanced as u64,
    };
    let on_face = basin.capturable_on_outer_face(problem.grid());
    if on_face > 0 {
        tracing::info!(
            on_face,
            "capturable states on the r_cp = r_cp,max face: analysis.icp_max_m may be too small to contain the basin"
        );
    }
    Ok(basin)
}

/// True when level `level` added states (so level + 1 must be computed).
fn added_last(counts: &[u64], level: u8) -> bool {
    counts.len() == level as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;

    /// The builder's settings reach the driver: the observer sees every
    /// level, a set cancel flag stops the solve, and the defaults are
    /// those of [`SolveOptions::default`].
    #[test]
    fn solve_builder_observes_cancels_and_keeps_the_defaults() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        let p = Problem::new(&c).unwrap();
        let plain = Solve::new(&p);
        assert_eq!(
            plain.cache_budget_bytes,
            SolveOptions::default().cache_budget_bytes
        );
        assert!(plain.cancel.is_none());
        let finished = AtomicUsize::new(0);
        let count = |e: SolveEvent| {
            if let SolveEvent::LevelFinished { .. } = e {
                finished.fetch_add(1, Ordering::Relaxed);
            }
        };
        let basin = plain.observe(&count).run().unwrap();
        // every level that added states, and the last one that did not
        assert!(basin.converged_at() >= 2);
        assert_eq!(finished.into_inner(), basin.converged_at() + 1);
        let stop = AtomicBool::new(true);
        assert_eq!(
            Solve::new(&p).cancel(&stop).run(),
            Err(CoreError::Cancelled)
        );
        let streaming = Solve::new(&p)
            .options(&SolveOptions {
                cache_budget_bytes: 0,
            })
            .run()
            .unwrap();
        assert_eq!(streaming, basin);
        // the budget's setters reach the settings the driver runs with
        let budget = |s: Solve<'_>| s.cache_budget_bytes;
        assert_eq!(budget(Solve::new(&p).cache_budget_bytes(123)), 123);
        let seven = SolveOptions {
            cache_budget_bytes: 7,
        };
        assert_eq!(budget(Solve::new(&p).options(&seven)), 7);
    }

    /// Each level starts with the states still without a level: all of
    /// them at level 1, then those the earlier levels left.
    #[test]
    fn levels_start_with_the_states_still_pending() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        let p = Problem::new(&c).unwrap();
        let started = std::sync::Mutex::new(Vec::new());
        let record = |e: SolveEvent| {
            if let SolveEvent::LevelStarted { level, pending } = e {
                started.lock().unwrap().push((level, pending));
            }
        };
        let basin = Solve::new(&p).observe(&record).run().unwrap();
        let n = p.grid().state_count();
        let started = started.into_inner().unwrap();
        assert_eq!(started.len(), basin.converged_at() + 1);
        for (k, &(level, pending)) in started.iter().enumerate() {
            assert_eq!(usize::from(level), k + 1);
            let assigned = basin.levels().iter().filter(|&&l| l < level).count();
            assert_eq!(pending, n - assigned, "level {level}");
        }
    }
}
