//! Every conversion between Python values and the Rust library's types:
//! points, sides, controller options, situations (Python arguments ->
//! `Situation`) and decisions (`Decision` -> Python). When the Rust types
//! change shape, this is the file to adapt.

use omnicap_control::{
    Controller, ControllerOptions, Decision, Lookup, OutcomeKind, Side, Situation,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};

/// A 2-D point or vector `(x, y)`: a tuple, list or 1-D array of two
/// numbers. Non-finite values pass (the controller answers
/// `"invalid-input"` for them).
pub(crate) fn point(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    if let Ok(t) = obj.cast::<PyTuple>()
        && t.len() == 2
        && let (Ok(x), Ok(y)) = (
            t.get_item(0)?.extract::<f64>(),
            t.get_item(1)?.extract::<f64>(),
        )
    {
        return Ok([x, y]);
    }
    obj.extract::<[f64; 2]>().map_err(|_| {
        PyTypeError::new_err(format!(
            "`{name}` must be a pair of numbers (x, y), got {}",
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })
}

/// `"right"` or `"left"`.
pub(crate) fn side(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Side> {
    let s = obj
        .cast::<PyString>()
        .map_err(|_| PyTypeError::new_err(format!("`{name}` must be \"right\" or \"left\"")))?;
    s.to_cow()?
        .parse()
        .map_err(|e: String| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// Controller options from the keyword arguments `lookup` and `refine`.
pub(crate) fn controller_options(lookup: &str, refine: i64) -> PyResult<ControllerOptions> {
    let lookup: Lookup = lookup
        .parse()
        .map_err(|e: String| PyValueError::new_err(format!("`lookup`: {e}")))?;
    let refine = u32::try_from(refine).map_err(|_| {
        PyValueError::new_err(format!(
            "invalid controller option `refine`: must lie in 1..=16, got {refine}"
        ))
    })?;
    Ok(ControllerOptions { lookup, refine })
}

/// The arguments of `Controller.decide` (world frame, metres and m/s).
pub(crate) struct SituationArgs<'a, 'py> {
    pub com: &'a Bound<'py, PyAny>,
    pub com_vel: &'a Bound<'py, PyAny>,
    /// Default `"right"`.
    pub support: Option<&'a Bound<'py, PyAny>>,
    /// Default `(0, 0)`.
    pub support_pos: Option<&'a Bound<'py, PyAny>>,
    pub swing: Option<&'a Bound<'py, PyAny>>,
    pub reference: Option<&'a Bound<'py, PyAny>>,
}

/// A `Situation` from the Python arguments of `decide`.
pub(crate) fn situation(a: &SituationArgs<'_, '_>) -> PyResult<Situation> {
    let required = |name: &str, v: Option<&Bound<'_, PyAny>>| {
        v.ok_or_else(|| PyTypeError::new_err(format!("missing required argument `{name}`")))
            .and_then(|v| point(name, v))
    };
    Ok(Situation {
        com_world: point("com", a.com)?.into(),
        com_vel_world: point("com_vel", a.com_vel)?.into(),
        support_side: a.support.map_or(Ok(Side::Right), |v| side("support", v))?,
        support_world: (a
            .support_pos
            .map_or(Ok([0.0, 0.0]), |v| point("support_pos", v))?)
        .into(),
        swing_world: required("swing", a.swing)?.into(),
        reference_world: required("reference", a.reference)?.into(),
    })
}

/// The outcome's name as `omnicap query --json` prints it
/// (`"balanced"`, `"step"`, `"not-capturable"`, `"invalid-input"`).
pub(crate) fn outcome_name(o: OutcomeKind) -> String {
    o.name().to_string()
}

/// Whether a decision captures the robot (a step with finite N, or
/// balanced), as `omnicap query --json` reports `capturable`.
pub(crate) fn capturable(d: &Decision) -> bool {
    d.is_capturable()
}

/// Capture-region sizes: level N -> number of candidates of level N
/// (N = 1..=254, only non-empty levels).
pub(crate) fn region_counts(region: &[u8]) -> Vec<(u8, u32)> {
    let counts = omnicap_core::level_counts(region.iter().copied());
    (1..=254u8)
        .filter(|&n| counts[n as usize] > 0)
        .map(|n| (n, counts[n as usize]))
        .collect()
}

/// The decision as the object `json.loads(omnicap query --json)` gives:
/// the same keys, lists for points, string keys in `regions`.
pub(crate) fn decision_dict<'py>(
    py: Python<'py>,
    ctl: &Controller,
    d: &Decision,
    region: Option<&[u8]>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("outcome", outcome_name(d.outcome.kind()))?;
    out.set_item("capturable", capturable(d))?;
    out.set_item("steps", d.steps())?;
    out.set_item("landing", d.landing_world().map(|p| p.to_vec()))?;
    out.set_item(
        "landing_support_polar",
        d.landing_support().map(|u| vec![u.r, u.theta]),
    )?;
    out.set_item("step_duration_s", d.step_duration_s())?;
    out.set_item("cop", d.cop_world().map(|p| p.to_vec()))?;
    out.set_item("cop_choice", d.landing().map(|l| l.cop_choice))?;
    out.set_item("double_support_s", d.double_support_s())?;
    out.set_item("icp", d.icp_world.unwrap_or([f64::NAN; 2]).to_vec())?;
    let state = PyDict::new(py);
    state.set_item("r_cp_m", d.state.icp.r)?;
    state.set_item("theta_cp_rad", d.state.icp.theta)?;
    state.set_item("r_sw_m", d.state.swing.r)?;
    state.set_item("theta_sw_rad", d.state.swing.theta)?;
    out.set_item("state", state)?;
    out.set_item("input_level", d.input_level())?;
    out.set_item("lookup", ctl.options().lookup.as_str())?;
    out.set_item("refine", ctl.options().refine)?;
    out.set_item("candidates", ctl.candidates().len())?;
    match region {
        Some(r) => {
            let regions = PyDict::new(py);
            for (n, count) in region_counts(r) {
                regions.set_item(n.to_string(), count)?;
            }
            out.set_item("regions", regions)?;
        }
        None => out.set_item("regions", py.None())?,
    }
    Ok(out)
}
