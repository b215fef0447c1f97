//! # omnicap-core
//!
//! The model and solver of omnicap: the linear-inverted-pendulum biped of
//! the paper *Omni-directional Fall Avoidance of Bipedal Robots with Variable
//! Stride Length and Step Duration*, its step map f (eqs. 7-17), the 4-D
//! state grid (eqs. 26-27) and the N-step capture basins of Algorithm 1,
//! exactly as `docs/model.md` in the repository describes them.
//!
//! This crate knows nothing of files or terminals: it takes a [`Config`],
//! validates it into a [`Problem`], and solves it into a [`Basin`] with
//! [`Solve`] (`Solve::new(&problem).observe(&f).cancel(&flag).run()`, on the
//! caller's rayon pool).
//!
//! ```
//! use omnicap_core::{Config, Problem, Solve};
//! let mut config = Config::nao_paper();
//! config.analysis.grid = 6;
//! let problem = Problem::new(&config).unwrap();
//! let basin = Solve::new(&problem).run().unwrap();
//! assert!(basin.capturable() > 0);
//! ```

// The modules form a one-way chain (each uses only those above it):
// numerics, simd, level (the level table's values; they use nothing) ->
// error -> foot (FootShape; uses numerics) -> config -> model -> grid ->
// problem -> candidates -> kernel ->
// {region, solver} -> budget; conventional uses numerics, error and model;
// compact (the controller's slot selection) only numerics and simd.
// `scripts/module_cycles.py` checks that no module chain has a circle.
// `simd` (private) holds the crate's only `unsafe`: the run-time choice of
// vector instructions for the row loops.
pub mod budget;
pub mod candidates;
// `compact` and `kernel` are the controller crate's share of the hot loops:
// public for it only, hidden from the documentation and not stable API
// (other crates use `Problem::input_level`, `input_levels_cop`,
// `capture_regions`).
#[doc(hidden)]
pub mod compact;
pub mod config;
pub mod conventional;
pub mod error;
pub mod foot;
pub mod grid;
#[doc(hidden)]
pub mod kernel;
pub mod level;
pub mod model;
pub mod numerics;
pub mod problem;
pub mod region;
mod simd;
pub mod solver;

pub use candidates::{Candidate, CandidateSet, candidates};
pub use config::{AnalysisConfig, Config, PRESET_NAMES, RobotConfig, SoleConfig, ZeroStep};
pub use error::{CoreError, Result};
pub use foot::FootShape;
pub use grid::{Axis, AxisSpan, Cell, Grid};
pub use level::{Level, MAX_LEVEL, UNCAPTURABLE};
pub use model::{Model, Polar, State, Step, TouchdownIcp, polar_distance};
pub use numerics::{exp, reduce_angle, wrap_angle};
pub use problem::{PRUNE_MARGIN, Problem, Successor, Warning};
pub use region::level_counts;
pub use solver::{Basin, Solve, SolveEvent, SolveOptions, Sweeper};
