//! `omnicap.conventional_radii` and `omnicap.simulate`: the conventional
//! analysis (eq. 29) and the push-recovery simulator (paper Fig. 6).

use std::sync::{Arc, OnceLock};

use omnicap_control::{Controller, ControllerOptions, Lookup};
use omnicap_core::conventional::Conventional;
use omnicap_core::{Problem, Solve};
use omnicap_sim::{ConventionalStepper, OmnicapStepper, OneStepStepper, Scenario, StepController};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::config::Config;
use crate::convert::{self, RadiiStepsArg, RefineArg, ScenarioArg, SimControllerArg, TauArg};
use crate::database::Database;
use crate::errors::{control_error, core_error, io_error, sim_error};

/// The conventional capturability analysis of eq. 29 for a constant step
/// duration `tau_s` [s]: a dict with `tau_s`, `omega0` [1/s],
/// `foot_radius_m`, `l_max_m` (largest step length), `decay`
/// (exp(-omega0 tau_s)), `r_0` [m], `radii` (r_1..r_steps [m]) and `r_inf`
/// [m], as `omnicap conventional --json` prints them.
#[pyfunction]
#[pyo3(signature = (config, tau_s, steps=RadiiStepsArg(4)))]
#[pyo3(text_signature = "(config, tau_s, steps=4)")]
pub(crate) fn conventional_radii<'py>(
    py: Python<'py>,
    config: &Bound<'py, Config>,
    tau_s: TauArg,
    steps: RadiiStepsArg,
) -> PyResult<Bound<'py, PyAny>> {
    // a copy: no borrow of the Config is held while Python code runs
    let config = Config::snapshot(config)?;
    let problem = Problem::new(&config).map_err(core_error)?;
    let model = problem.model();
    let conv = Conventional::new(model, tau_s.0).map_err(core_error)?;
    let summary = conv.summary(config.name.as_deref(), steps.0);
    let value = serde_json::to_value(&summary).map_err(|e| PyValueError::new_err(e.to_string()))?;
    convert::json_to_python(py, &value)
}

/// The preset's database: taken from the database cache shared with the
/// CLI (`omnicap_io::cache`, `$OMNICAP_CACHE_DIR`) or solved and cached
/// there, then kept for the rest of the process.
fn preset_database() -> PyResult<Arc<omnicap_io::Database>> {
    static PRESET: OnceLock<Arc<omnicap_io::Database>> = OnceLock::new();
    if let Some(db) = PRESET.get() {
        return Ok(Arc::clone(db));
    }
    let config = omnicap_core::Config::nao_paper();
    let (db, _) = omnicap_io::cache::load_or_solve(&config, || -> PyResult<_> {
        let problem = Problem::new(&config).map_err(core_error)?;
        let basin = Solve::new(&problem).run().map_err(core_error)?;
        omnicap_io::Database::new(config.clone(), basin).map_err(io_error)
    })?;
    Ok(Arc::clone(PRESET.get_or_init(|| Arc::new(db))))
}

/// A built-in scenario name or a scenario TOML document.
fn scenario(spec: &str) -> PyResult<Scenario> {
    if let Some(s) = Scenario::builtin(spec) {
        return Ok(s);
    }
    if !spec.contains('=') {
        return Err(PyValueError::new_err(format!(
            "no built-in scenario {spec:?} (built in: {}); pass a name or the text of a scenario TOML file",
            omnicap_sim::BUILTIN_SCENARIOS.join(", ")
        )));
    }
    Scenario::from_toml(spec).map_err(sim_error)
}

/// Simulates a push-recovery scenario with a controller in the loop and
/// returns what `omnicap simulate --json` prints, as a dict (`captured`,
/// `steps`, `support_exchanges_s`, `step_durations_s`, `landings` [m],
/// `predicted_steps`, ...).
///
/// `scenario`: a built-in name (`"fig6"`, `"fig6-mirrored"`) or the text of
/// a scenario TOML file. `controller`: `"exact"` or `"nearest-grid"` (omnicap
/// with that lookup), `"conventional"` (constant step time `tau_s` [s]) or
/// `"one-step"`. `db`: the database (default: the `nao-paper` preset from
/// the database cache shared with the CLI, `$OMNICAP_CACHE_DIR`, solved and
/// cached there the first time). `refine`: omnicap's candidate refinement.
/// Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (
    scenario=ScenarioArg("fig6".into()),
    controller=SimControllerArg("exact"),
    db=None,
    refine=RefineArg(1),
    tau_s=TauArg(0.32),
))]
#[pyo3(text_signature = "(scenario='fig6', controller='exact', db=None, refine=1, tau_s=0.32)")]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    scenario: ScenarioArg,
    controller: SimControllerArg,
    db: Option<&Database>,
    refine: RefineArg,
    tau_s: TauArg,
) -> PyResult<Bound<'py, PyAny>> {
    let tau_s = tau_s.0;
    let controller = controller.0;
    let mut scenario = self::scenario(&scenario.0)?;
    scenario.sim.record = true;
    let lookup = match controller {
        "exact" | "omnicap" => Some(Lookup::Exact),
        "nearest-grid" => Some(Lookup::NearestGrid),
        _ => None,
    };
    let options = ControllerOptions {
        lookup: lookup.unwrap_or_default(),
        refine: refine.0,
    };
    let db_arc = db.map(|d| Arc::clone(&d.inner));
    let controller = controller.to_string();
    let report = py.detach(move || -> PyResult<serde_json::Value> {
        let db = match db_arc {
            Some(db) => db,
            None => preset_database()?,
        };
        let problem = db.problem().map_err(io_error)?;
        let model = problem.model().clone();
        let ctl: Box<dyn StepController> = match controller.as_str() {
            "conventional" => {
                Box::new(ConventionalStepper::new(model.clone(), tau_s).map_err(sim_error)?)
            }
            "one-step" => Box::new(OneStepStepper::new(model.clone())),
            _ => Box::new(OmnicapStepper::new(
                Controller::new(problem.clone(), db.levels().to_vec(), options)
                    .map_err(control_error)?,
            )),
        };
        let warnings = scenario.initial.check(&model).map_err(sim_error)?;
        let r = omnicap_sim::simulate(
            ctl.as_ref(),
            &scenario.initial,
            &scenario.impulses,
            &scenario.sim,
        )
        .map_err(sim_error)?;
        let report = omnicap_sim::RunReport::new(&scenario, problem.grid().m(), &r, &warnings);
        serde_json::to_value(&report).map_err(|e| PyValueError::new_err(e.to_string()))
    })?;
    convert::json_to_python(py, &report)
}
