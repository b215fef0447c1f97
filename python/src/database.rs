//! `omnicap.Database` and `omnicap.solve`: the solved level table.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use numpy::PyArray4;
use omnicap_core::{Basin, Problem, Solve, SolveEvent};
use omnicap_io::cache;
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyRuntimeWarning, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyTuple};

use crate::config::Config;
use crate::convert;
use crate::errors::{core_error, io_error};

/// A solved analysis: the configuration and its (M+1)^4 level table N(x)
/// (model.md section 5), as written by `omnicap compute` (`.ocdb`).
#[pyclass(module = "omnicap", frozen)]
#[derive(Debug, Clone)]
pub struct Database {
    pub(crate) inner: Arc<omnicap_io::Database>,
    pub(crate) problem: Problem,
}

impl Database {
    pub(crate) fn from_rust(db: omnicap_io::Database) -> PyResult<Self> {
        let problem = db.problem().map_err(io_error)?;
        Ok(Database {
            inner: Arc::new(db),
            problem,
        })
    }
}

#[pymethods]
impl Database {
    /// Reads and checks a database file. Raises `FileNotFoundError` /
    /// `OSError` when it cannot be read, and a subclass of `DatabaseError`
    /// naming what is wrong: `NotOmnicapFileError`, `DatabaseTooOldError`,
    /// `DatabaseTooNewError`, `DatabaseTruncatedError`,
    /// `DatabaseChecksumError`, `DatabaseCorruptError`,
    /// `DatabaseMismatchError`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let db = py
            .detach(|| omnicap_io::Database::load(&path))
            .map_err(io_error)?;
        Database::from_rust(db)
    }

    /// Writes the database to `path` (through a temporary file and a
    /// rename, so a crash never leaves half a file).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let db = Arc::clone(&self.inner);
        py.detach(move || db.save(&path)).map_err(io_error)
    }

    /// The configuration the table was computed for (a copy).
    #[getter]
    fn config(&self) -> Config {
        Config::new(self.inner.config().clone())
    }

    /// Grid resolution M (intervals per axis).
    #[getter]
    fn grid(&self) -> u32 {
        self.problem.grid().m()
    }

    /// The level table N(x) as a new `uint8` array of shape
    /// `(M+1, M+1, M+1, M+1)`, axes `(r_cp, theta_cp, r_sw, theta_sw)`
    /// (the support frame of model.md section 1); 255 = not capturable.
    #[getter]
    fn levels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray4<u8>>> {
        convert::level_table(py, self.problem.grid(), self.inner.levels())
    }

    /// The four grid axes `(r_cp [m], theta_cp [rad], r_sw [m],
    /// theta_sw [rad])`, each a `float64` array of M+1 values (eq. 27).
    #[getter]
    fn axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        convert::grid_axes(py, self.problem.grid())
    }

    /// |P_N| for N = 1, 2, ...: the number of grid states capturable in
    /// at most N steps, up to the level where the recursion converged
    /// (with a sole's balanced states, level 0).
    #[getter]
    fn basin_sizes(&self) -> Vec<u64> {
        self.inner.basin().basin_sizes()
    }

    /// The balanced grid states (level 0: the ICP inside the support sole,
    /// `[robot.sole]`); 0 for the disk foot.
    #[getter]
    fn balanced(&self) -> u64 {
        self.inner.basin().balanced()
    }

    /// |P_N \ P_{N-1}| for N = 1, 2, ...: the grid states of level exactly N.
    #[getter]
    fn new_states_per_level(&self) -> Vec<u64> {
        self.inner.basin().new_states_per_level().to_vec()
    }

    fn __repr__(&self) -> String {
        format!(
            "Database(name={:?}, grid={}, capturable={} of {} states)",
            self.inner.config().name.as_deref().unwrap_or(""),
            self.problem.grid().m(),
            self.inner.basin().capturable(),
            self.problem.grid().state_count()
        )
    }
}

/// Solves the basin recursion (the paper's Algorithm 1) for `config` and
/// returns the database.
///
/// Runs without the GIL on `threads` worker threads (default: all cores;
/// at most 4 x the cores). The configuration is copied first, so other
/// threads may change `config` meanwhile.
///
/// `max_memory_bytes`: the solve is refused with `MemoryError`, naming the
/// estimate, when its estimated peak memory exceeds this (default, as the
/// CLI's `--max-memory`: half of the available memory, `MemAvailable` in
/// /proc/meminfo, else 4 GiB, and at most half of the process's
/// `ulimit -v` / `ulimit -d`). The fixed tables are checked first, so a grid
/// far too large is refused at once.
///
/// `progress`: `True` draws one bar per level on stderr (where stderr is
/// not a terminal, once the solve has run 2 s, a line per level and one
/// every 10 s within a level: `omnicap_progress::SolveBars`); a callable is
/// called on the calling thread with one dict per event: `{"event":
/// "level-started", "level", "pending"}`, `{"event": "progress", "level",
/// "done", "total"}` (coalesced: at most one per check, about every 50
/// ms) and `{"event": "level-finished", "level", "new_states",
/// "seconds"}`. An exception it raises stops the solve and is re-raised.
///
/// Signals are checked about every 50 ms while the solve runs: Ctrl-C
/// (`KeyboardInterrupt`, or whatever a signal handler raises) stops the
/// solve at the end of the level being computed and is re-raised.
///
/// `cache`: `True` takes the database from the cache the `omnicap` CLI
/// uses (`cache_path(config)`: `$OMNICAP_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/omnicap`, else `~/.cache/omnicap`; one file per
/// configuration text and version) when it holds an intact one for exactly
/// this configuration, and otherwise solves and writes it there (a cache
/// that cannot be written is a `RuntimeWarning`, not an error).
#[pyfunction]
#[pyo3(signature = (config, threads=None, progress=None, max_memory_bytes=None, cache=false))]
pub(crate) fn solve(
    py: Python<'_>,
    config: &Bound<'_, Config>,
    threads: Option<&Bound<'_, PyAny>>,
    progress: Option<&Bound<'_, PyAny>>,
    max_memory_bytes: Option<&Bound<'_, PyAny>>,
    cache: bool,
) -> PyResult<Database> {
    // a copy, and no borrow held while the GIL is released
    let config = Config::snapshot(config)?;
    let threads = convert::threads(threads)?;
    let limit = match max_memory_bytes.filter(|m| !m.is_none()) {
        None => omnicap_io::default_memory_limit(),
        Some(m) => omnicap_io::MemoryLimit {
            bytes: convert::int_in(
                "max_memory_bytes",
                m,
                1..=i128::from(u64::MAX),
                "1..=2**64-1 (bytes)",
            )? as u64,
            origin: "max_memory_bytes",
        },
    };
    let (bars, callback) = match progress.filter(|p| !p.is_none()) {
        None => (false, None),
        Some(p) if p.is_instance_of::<PyBool>() => (p.is_truthy()?, None),
        Some(p) if p.is_callable() => (false, Some(p)),
        Some(p) => {
            return Err(PyTypeError::new_err(format!(
                "`progress` must be a bool or a callable taking one dict per event, got {}",
                convert::repr(p)
            )));
        }
    };
    let problem = Problem::new(&config).map_err(core_error)?;
    let path = match cache {
        true => cache::path_for(&config),
        false => None,
    };
    if let Some(p) = &path
        && let Some(db) = py.detach(|| cache::load_at(p, &config))
    {
        return Database::from_rust(db);
    }
    let pool = match threads {
        None => None,
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| {
                    PyRuntimeError::new_err(format!("building a pool of {n} worker threads: {e}"))
                })?,
        ),
    };
    let bars = omnicap_progress::SolveBars::new(bars, problem.grid().state_count() as u64);
    let events = EventQueue::new(callback.is_some());
    let cancel = AtomicBool::new(false);
    let observe = |e: SolveEvent| {
        bars.on_event(e);
        events.push(e);
    };
    let (outcome, raised) = std::thread::scope(|scope| {
        let solver = scope.spawn(|| {
            let _done = events.closer();
            let run = || -> Result<Basin, SolveError> {
                // the estimate runs on the pool it estimates for
                let (options, _) = omnicap_core::budget::plan(&problem, limit.bytes)
                    .map_err(SolveError::OverBudget)?;
                Solve::new(&problem)
                    .options(&options)
                    .observe(&observe)
                    .cancel(&cancel)
                    .run()
                    .map_err(SolveError::Core)
            };
            match &pool {
                Some(p) => p.install(run),
                None => run(),
            }
        });
        // this thread waits without the GIL, and takes it about every
        // 50 ms to run the callback and the signal handlers
        let mut raised: Option<PyErr> = None;
        loop {
            let (batch, finished) = py.detach(|| events.wait(Duration::from_millis(50)));
            if raised.is_none() {
                let step = || -> PyResult<()> {
                    if let Some(f) = callback {
                        for e in batch {
                            f.call1((convert::event_dict(py, e)?,))?;
                        }
                    }
                    py.check_signals()
                };
                if let Err(e) = step() {
                    cancel.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
            if finished {
                break;
            }
        }
        (solver.join(), raised)
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let basin = match outcome {
        Ok(Ok(basin)) => basin,
        Ok(Err(SolveError::OverBudget(e))) => {
            return Err(PyMemoryError::new_err(format!(
                "{e} ({}); use a smaller grid or raise max_memory_bytes",
                limit.origin
            )));
        }
        Ok(Err(SolveError::Core(e))) => return Err(core_error(e)),
        Err(_) => return Err(PyRuntimeError::new_err("the solver thread panicked")),
    };
    let db = omnicap_io::Database::new(config, basin).map_err(io_error)?;
    if let Some(p) = &path
        && let Err(e) = py.detach(|| cache::save_at(p, &db))
    {
        PyErr::warn(
            py,
            &py.get_type::<PyRuntimeWarning>(),
            &std::ffi::CString::new(format!("could not cache the database: {e}"))
                .unwrap_or_default(),
            1,
        )?;
    }
    Database::from_rust(db)
}

/// The database cache's directory, shared with the `omnicap` CLI and the
/// MuJoCo module: `$OMNICAP_CACHE_DIR`, else `$XDG_CACHE_HOME/omnicap`, else
/// `~/.cache/omnicap` (`None` when none of them is set).
#[pyfunction]
pub(crate) fn cache_dir() -> Option<PathBuf> {
    cache::dir()
}

/// The file `solve(config, cache=True)` (and the CLI, for the same
/// configuration) reads and writes: `<robot>-m<M>-<zero_step>-<hash>.ocdb`
/// in `cache_dir()`, the hash over the configuration's TOML text, the
/// version and the database format (`None` without a cache directory).
#[pyfunction]
pub(crate) fn cache_path(config: &Bound<'_, Config>) -> PyResult<Option<PathBuf>> {
    Ok(cache::path_for(&Config::snapshot(config)?))
}

/// Why a solve failed.
enum SolveError {
    OverBudget(omnicap_core::budget::OverBudget),
    Core(omnicap_core::CoreError),
}

/// The events of a solve for a Python callback: queued by the solver's
/// threads, taken by the calling thread. Consecutive `Progress` events of
/// a level are coalesced into the latest, so the queue stays short however
/// often the workers report.
struct EventQueue {
    enabled: bool,
    state: Mutex<(Vec<SolveEvent>, bool)>,
    wake: Condvar,
}

impl EventQueue {
    fn new(enabled: bool) -> Self {
        EventQueue {
            enabled,
            state: Mutex::new((Vec::new(), false)),
            wake: Condvar::new(),
        }
    }

    fn push(&self, e: SolveEvent) {
        if !self.enabled {
            return;
        }
        let Ok(mut st) = self.state.lock() else {
            return;
        };
        let queue = &mut st.0;
        if let (SolveEvent::Progress { level, .. }, Some(SolveEvent::Progress { level: last, .. })) =
            (e, queue.last())
            && level == *last
            && let Some(slot) = queue.last_mut()
        {
            *slot = e;
            return;
        }
        queue.push(e);
    }

    /// Marks the solve finished when dropped (also when the solver
    /// panics), waking the waiting thread.
    fn closer(&self) -> impl Drop + '_ {
        struct Closer<'a>(&'a EventQueue);
        impl Drop for Closer<'_> {
            fn drop(&mut self) {
                if let Ok(mut st) = self.0.state.lock() {
                    st.1 = true;
                }
                self.0.wake.notify_all();
            }
        }
        Closer(self)
    }

    /// The queued events and whether the solve has finished, after at most
    /// `timeout` (at once when it finishes).
    fn wait(&self, timeout: Duration) -> (Vec<SolveEvent>, bool) {
        let Ok(st) = self.state.lock() else {
            return (Vec::new(), true);
        };
        let mut st = match self.wake.wait_timeout_while(st, timeout, |st| !st.1) {
            Ok((st, _)) => st,
            Err(_) => return (Vec::new(), true),
        };
        (std::mem::take(&mut st.0), st.1)
    }
}
