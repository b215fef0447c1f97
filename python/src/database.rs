//! `omnicap.Database` and `omnicap.solve`: the solved level table.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use numpy::ndarray::Array4;
use numpy::{PyArray1, PyArray4};
use omnicap_core::{Problem, Solve, SolveEvent};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::config::Config;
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
        let side = self.problem.grid().side();
        let table = Array4::from_shape_vec((side, side, side, side), self.inner.levels().to_vec())
            .map_err(|e| PyValueError::new_err(format!("level table: {e}")))?;
        Ok(PyArray4::from_owned_array(py, table))
    }

    /// The four grid axes `(r_cp [m], theta_cp [rad], r_sw [m],
    /// theta_sw [rad])`, each a `float64` array of M+1 values (eq. 27).
    #[getter]
    fn axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let grid = self.problem.grid();
        let arrays = grid.axes().iter().map(|axis| {
            let values: Vec<f64> = (0..=grid.m()).map(|i| axis.value(i)).collect();
            PyArray1::from_vec(py, values)
        });
        PyTuple::new(py, arrays)
    }

    /// |P_N| for N = 1, 2, ...: the number of grid states capturable in
    /// at most N steps, up to the level where the recursion converged.
    #[getter]
    fn basin_sizes(&self) -> Vec<u64> {
        self.inner.basin().basin_sizes()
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
/// returns the database. Runs without the GIL on `threads` worker threads
/// (default: all cores); `progress=True` draws one bar per level on stderr.
#[pyfunction]
#[pyo3(signature = (config, threads=None, progress=false))]
pub(crate) fn solve(
    py: Python<'_>,
    config: &Config,
    threads: Option<i64>,
    progress: bool,
) -> PyResult<Database> {
    let threads = match threads {
        None => None,
        Some(t) if t >= 1 => usize::try_from(t).ok(),
        Some(t) => {
            return Err(PyValueError::new_err(format!(
                "`threads` must be >= 1 (or None for all cores), got {t}"
            )));
        }
    };
    let config = config.inner.clone();
    let db = py.detach(move || -> Result<omnicap_io::Database, PyErr> {
        let problem = Problem::new(&config).map_err(core_error)?;
        let bar = ProgressBars::new(progress, problem.grid().state_count() as u64);
        let observe = |e| bar.on_event(e);
        let run = || Solve::new(&problem).observe(&observe).run();
        // the library runs on the caller's pool: `threads=` is a pool built here
        let basin = match threads {
            None => run(),
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| {
                    PyRuntimeError::new_err(format!("building a pool of {n} worker threads: {e}"))
                })?
                .install(run),
        }
        .map_err(core_error)?;
        omnicap_io::Database::new(config, basin).map_err(io_error)
    })?;
    Database::from_rust(db)
}

/// One progress bar per level on stderr (as `omnicap compute` draws them).
struct ProgressBars {
    enabled: bool,
    states: u64,
    style: ProgressStyle,
    current: Mutex<Option<ProgressBar>>,
}

impl ProgressBars {
    fn new(enabled: bool, states: u64) -> Self {
        let style = ProgressStyle::with_template(
            "{prefix:>9} [{bar:32}] {pos:>9}/{len} states {msg} ({elapsed})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        ProgressBars {
            enabled,
            states,
            style,
            current: Mutex::new(None),
        }
    }

    fn on_event(&self, e: SolveEvent) {
        if !self.enabled {
            return;
        }
        let Ok(mut slot) = self.current.lock() else {
            return;
        };
        match e {
            SolveEvent::LevelStarted { level, pending } => {
                let pb =
                    ProgressBar::with_draw_target(Some(self.states), ProgressDrawTarget::stderr());
                pb.set_style(self.style.clone());
                pb.set_prefix(format!("level {level}"));
                pb.set_message(format!("({pending} pending)"));
                *slot = Some(pb);
            }
            SolveEvent::Progress { done, .. } => {
                if let Some(pb) = slot.as_ref() {
                    pb.set_position(done as u64);
                }
            }
            SolveEvent::LevelFinished { new_states, .. } => {
                if let Some(pb) = slot.take() {
                    pb.finish_with_message(format!("+{new_states} new"));
                }
            }
        }
    }
}
