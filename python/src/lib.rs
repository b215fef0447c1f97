//! # omnicap (Python bindings)
//!
//! The `omnicap._omnicap` extension module behind the `omnicap` Python
//! package: PyO3 classes over the omnicap Rust crates. The package's
//! `__init__.py` re-exports everything; `omnicap/__init__.pyi` holds the
//! type stubs.
//!
//! Every conversion between Rust and Python values lives in [`convert`]
//! (situations from Python arguments, one or a batch; decisions to Python
//! objects, one or a batch; option parsing; the level table, axes, capture
//! regions, solve events and JSON reports as arrays and dicts), so that a
//! change of the Rust types is adapted in one place; errors are in
//! [`errors`].

mod config;
mod controller;
mod convert;
mod database;
mod errors;
mod model;
mod sim;

use pyo3::prelude::*;

/// The extension module `omnicap._omnicap`.
#[pymodule]
fn _omnicap(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<config::Config>()?;
    m.add_class::<config::RobotSection>()?;
    m.add_class::<config::AnalysisSection>()?;
    m.add_class::<config::CopSection>()?;
    m.add_class::<config::SoleSection>()?;
    m.add_class::<database::Database>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<controller::Decision>()?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(database::solve, m)?)?;
    m.add_function(wrap_pyfunction!(database::cache_dir, m)?)?;
    m.add_function(wrap_pyfunction!(database::cache_path, m)?)?;
    m.add_function(wrap_pyfunction!(sim::conventional_radii, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    errors::register(py, m)?;
    Ok(())
}
