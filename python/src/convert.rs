//! Every conversion between Python values and the Rust library's types:
//! scalar arguments (counts, numbers, choices), points, sides, controller
//! options, situations (Python arguments -> `Situation`, one or a batch),
//! decisions (`Decision` -> Python, one or a batch), and the arrays and
//! dicts the other results become (the level table and grid axes, a
//! capture region's landings, solve events, JSON reports). When the Rust
//! types change shape, this is the file to adapt.
//!
//! Arguments are converted here, by hand, rather than by PyO3's
//! extraction, so that every error names the argument and what it
//! accepts, bools are never taken as numbers and strings never as
//! sequences.

use std::ops::RangeInclusive;

use numpy::ndarray::{Array2, Array4};
use numpy::{PyArray1, PyArray2, PyArray4, PyUntypedArrayMethods};
use omnicap_control::{
    Controller, ControllerOptions, Decision, Lookup, OutcomeKind, Side, Situation,
};
use omnicap_core::{Grid, SolveEvent};
use pyo3::exceptions::{PyOverflowError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyByteArray, PyBytes, PyDict, PyString, PyTuple};

/// The `repr()` of a Python object, for error messages.
pub(crate) fn repr(obj: &Bound<'_, PyAny>) -> String {
    obj.repr().map(|r| r.to_string()).unwrap_or_default()
}

/// The type name of a Python object, for error messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// A Python int (anything with `__index__`, not a bool) in `range`:
/// `TypeError` for another type, `ValueError` naming the argument, the
/// range (`range_text`, e.g. `"1..=16"`) and the value when outside it
/// (also when it does not fit 128 bits).
pub(crate) fn int_in(
    name: &str,
    obj: &Bound<'_, PyAny>,
    range: RangeInclusive<i128>,
    range_text: &str,
) -> PyResult<i128> {
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "`{name}` must be an int, got a bool ({})",
            repr(obj)
        )));
    }
    let out_of_range = || {
        PyValueError::new_err(format!(
            "`{name}` must lie in {range_text}, got {}",
            repr(obj)
        ))
    };
    let py = obj.py();
    // operator.index: ints and anything with `__index__` (NumPy ints); an
    // exception `__index__` itself raises propagates
    let index = py
        .import("operator")?
        .call_method1("index", (obj,))
        .map_err(|e| {
            if e.is_instance_of::<PyTypeError>(py) {
                PyTypeError::new_err(format!(
                    "`{name}` must be an int, got {} ({})",
                    type_name(obj),
                    repr(obj)
                ))
            } else {
                e
            }
        })?;
    let v: i128 = index.extract::<i128>().map_err(|e: PyErr| {
        if e.is_instance_of::<PyOverflowError>(py) {
            out_of_range()
        } else {
            e
        }
    })?;
    if range.contains(&v) {
        Ok(v)
    } else {
        Err(out_of_range())
    }
}

/// [`int_in`] for a `u32` argument in `range`.
pub(crate) fn u32_in(
    name: &str,
    obj: &Bound<'_, PyAny>,
    range: RangeInclusive<u32>,
) -> PyResult<u32> {
    let text = format!("{}..={}", range.start(), range.end());
    let v = int_in(
        name,
        obj,
        i128::from(*range.start())..=i128::from(*range.end()),
        &text,
    )?;
    u32::try_from(v).map_err(|_| PyValueError::new_err(format!("`{name}` must lie in {text}")))
}

/// A Python number as `f64` (an int or float, or anything with
/// `__float__`; bools and strings are a `TypeError`). Non-finite values
/// pass: the caller's validation names them.
pub(crate) fn float_arg(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(format!(
            "`{name}` must be a number, got {} ({})",
            type_name(obj),
            repr(obj)
        )));
    }
    obj.extract::<f64>().map_err(|e| {
        // an exception `__float__` itself raises propagates
        if e.is_instance_of::<PyTypeError>(obj.py()) {
            PyTypeError::new_err(format!(
                "`{name}` must be a number, got {} ({})",
                type_name(obj),
                repr(obj)
            ))
        } else {
            e
        }
    })
}

/// One of `allowed` strings (`TypeError` naming the argument and the
/// allowed values for a non-string, `ValueError` for another string).
pub(crate) fn choice<'a>(
    name: &str,
    obj: &Bound<'_, PyAny>,
    allowed: &[&'a str],
) -> PyResult<&'a str> {
    let list = allowed
        .iter()
        .map(|a| format!("{a:?}"))
        .collect::<Vec<_>>()
        .join(", ");
    let s = obj.cast::<PyString>().map_err(|_| {
        PyTypeError::new_err(format!("`{name}` must be one of {list}, got {}", repr(obj)))
    })?;
    let s = s.to_cow()?;
    allowed
        .iter()
        .find(|a| **a == s)
        .copied()
        .ok_or_else(|| PyValueError::new_err(format!("`{name}` must be one of {list}, got {s:?}")))
}

/// A Python number or a pair's element (bools refused).
fn coordinate(obj: &Bound<'_, PyAny>) -> Option<f64> {
    if obj.is_instance_of::<PyBool>() {
        return None;
    }
    obj.extract::<f64>().ok()
}

/// A 2-D point or vector `(x, y)`: a tuple, list or 1-D array of two
/// numbers (not a string, bytes or bools). Non-finite values pass (the
/// controller answers `"invalid-input"` for them).
pub(crate) fn point(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    let wrong = || {
        PyTypeError::new_err(format!(
            "`{name}` must be a pair of numbers (x, y), got {}",
            repr(obj)
        ))
    };
    // bytes and str are sequences (of ints, of strings): never a point
    if obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyByteArray>()
        || obj.is_instance_of::<PyDict>()
    {
        return Err(wrong());
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        if t.len() != 2 {
            return Err(wrong());
        }
        return match (coordinate(&t.get_item(0)?), coordinate(&t.get_item(1)?)) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(wrong()),
        };
    }
    let items: Vec<Bound<'_, PyAny>> = match obj.len() {
        Ok(2) => (0..2)
            .map(|i| obj.get_item(i))
            .collect::<PyResult<_>>()
            .map_err(|_| wrong())?,
        _ => return Err(wrong()),
    };
    match (coordinate(&items[0]), coordinate(&items[1])) {
        (Some(x), Some(y)) => Ok([x, y]),
        _ => Err(wrong()),
    }
}

/// A point whose coordinates are finite (`ValueError` naming the argument
/// otherwise).
pub(crate) fn finite_point(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    let p = point(name, obj)?;
    if p.iter().all(|v| v.is_finite()) {
        Ok(p)
    } else {
        Err(PyValueError::new_err(format!(
            "`{name}` must be a finite point [m], got ({}, {})",
            p[0], p[1]
        )))
    }
}

/// `"right"` or `"left"`.
pub(crate) fn side(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Side> {
    let s = obj.cast::<PyString>().map_err(|_| {
        PyTypeError::new_err(format!(
            "`{name}` must be \"right\" or \"left\", got {}",
            repr(obj)
        ))
    })?;
    s.to_cow()?
        .parse()
        .map_err(|e: String| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// The `lookup` argument: `"exact"` or `"nearest-grid"`.
pub(crate) fn lookup(obj: &Bound<'_, PyAny>) -> PyResult<Lookup> {
    let names = [Lookup::Exact.as_str(), Lookup::NearestGrid.as_str()];
    let s = choice("lookup", obj, &names)?;
    s.parse()
        .map_err(|e: String| PyValueError::new_err(format!("`lookup`: {e}")))
}

/// A keyword argument converted by a function of this module, so that a
/// `#[pyfunction]` can take it with a default (`lookup=LookupArg(..)`)
/// and its errors name it.
macro_rules! argument {
    ($(#[$doc:meta])* $ty:ident($inner:ty) = $convert:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq)]
        pub(crate) struct $ty(pub $inner);

        impl<'a, 'py> FromPyObject<'a, 'py> for $ty {
            type Error = PyErr;
            fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
                let convert: fn(&Bound<'py, PyAny>) -> PyResult<$inner> = $convert;
                convert(&obj).map($ty)
            }
        }
    };
}

argument!(
    /// The `lookup` argument, `"exact"` or `"nearest-grid"`.
    LookupArg(Lookup) = lookup
);
argument!(
    /// The `refine` argument, an int in `omnicap_control::REFINE_RANGE`.
    RefineArg(u32) = |o| u32_in("refine", o, omnicap_control::REFINE_RANGE)
);
argument!(
    /// The `steps` argument of `conventional_radii`: radii r_1..r_steps,
    /// `omnicap_core::conventional::SUMMARY_STEPS`.
    RadiiStepsArg(u32) = |o| u32_in("steps", o, omnicap_core::conventional::SUMMARY_STEPS)
);
argument!(
    /// The `tau_s` argument: a number (the analysis checks its range).
    TauArg(f64) = |o| float_arg("tau_s", o)
);

argument!(
    /// The `controller` argument of `simulate`.
    SimControllerArg(&'static str) = |o| choice(
        "controller",
        o,
        &["exact", "omnicap", "nearest-grid", "conventional", "one-step"]
    )
);
argument!(
    /// The `scenario` argument of `simulate`: a built-in name or scenario
    /// TOML text.
    ScenarioArg(String) = |o| {
        let s = o.cast::<PyString>().map_err(|_| {
            PyTypeError::new_err(format!(
                "`scenario` must be a built-in scenario name ({}) or the text of a scenario TOML file, got {}",
                omnicap_sim::BUILTIN_SCENARIOS.join(", "),
                repr(o)
            ))
        })?;
        Ok(s.to_cow()?.into_owned())
    }
);

/// Controller options from the `lookup` and `refine` arguments.
pub(crate) fn controller_options(lookup: LookupArg, refine: RefineArg) -> ControllerOptions {
    ControllerOptions {
        lookup: lookup.0,
        refine: refine.0,
    }
}

/// The most worker threads a call may ask for: 4 x the cores
/// (`std::thread::available_parallelism`). More only adds overhead (3,000
/// threads made a grid-4 solve take 116 s instead of 0.01 s) and can
/// exhaust the process table.
pub(crate) fn max_threads() -> (usize, usize) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores, cores)
}

/// The `threads` argument: `None` (all cores) or 1..=[`max_threads`].
pub(crate) fn threads(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let (cap, cores) = max_threads();
    let text = format!("1..={cap} (at most 4 x the {cores} cores; None for all cores)");
    let n = int_in("threads", obj, 1..=cap as i128, &text)?;
    Ok(Some(n as usize))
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

/// The state x in the support frame (eq. 5) as a dict: `r_cp_m`,
/// `theta_cp_rad`, `r_sw_m`, `theta_sw_rad`.
pub(crate) fn state_dict<'py>(
    py: Python<'py>,
    state: &omnicap_core::State,
) -> PyResult<Bound<'py, PyDict>> {
    let s = PyDict::new(py);
    s.set_item("r_cp_m", state.icp.r)?;
    s.set_item("theta_cp_rad", state.icp.theta)?;
    s.set_item("r_sw_m", state.swing.r)?;
    s.set_item("theta_sw_rad", state.swing.theta)?;
    Ok(s)
}

/// Capture-region sizes as a dict, level N -> candidates of level N (keys
/// as strings, as in JSON, when `string_keys`).
pub(crate) fn regions_dict<'py>(
    py: Python<'py>,
    region: &[u8],
    string_keys: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (n, count) in region_counts(region) {
        match string_keys {
            true => out.set_item(n.to_string(), count)?,
            false => out.set_item(n, count)?,
        }
    }
    Ok(out)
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
    out.set_item("state", state_dict(py, &d.state)?)?;
    out.set_item("input_level", d.input_level())?;
    out.set_item("lookup", ctl.options().lookup.as_str())?;
    out.set_item("refine", ctl.options().refine)?;
    out.set_item("candidates", ctl.candidates().len())?;
    match region {
        Some(r) => out.set_item("regions", regions_dict(py, r, true)?)?,
        None => out.set_item("regions", py.None())?,
    }
    Ok(out)
}

/// The arguments of `Controller.decide_batch`: world-frame columns of
/// `(n, 2)` rows or one `(2,)` point for every row, and the support side
/// (`None`: `"right"`).
pub(crate) struct BatchArgs<'a, 'py> {
    pub com: &'a Bound<'py, PyAny>,
    pub com_vel: &'a Bound<'py, PyAny>,
    pub support_pos: &'a Bound<'py, PyAny>,
    pub swing: &'a Bound<'py, PyAny>,
    pub reference: &'a Bound<'py, PyAny>,
    pub support: Option<&'a Bound<'py, PyAny>>,
}

/// The situations of a `decide_batch` call, one per row.
pub(crate) fn batch_situations(py: Python<'_>, a: &BatchArgs<'_, '_>) -> PyResult<Vec<Situation>> {
    let columns = [
        ("com", batch_points(py, "com", a.com)?),
        ("com_vel", batch_points(py, "com_vel", a.com_vel)?),
        (
            "support_pos",
            batch_points(py, "support_pos", a.support_pos)?,
        ),
        ("swing", batch_points(py, "swing", a.swing)?),
        ("reference", batch_points(py, "reference", a.reference)?),
    ];
    let mut n: Option<(usize, &str)> = None;
    let mut agree = |rows: usize, name: &'static str| match n {
        Some((m, first)) if m != rows => Err(PyValueError::new_err(format!(
            "`{name}` has {rows} rows but `{first}` has {m}"
        ))),
        Some(_) => Ok(()),
        None => {
            n = Some((rows, name));
            Ok(())
        }
    };
    for (name, c) in &columns {
        if let Some(rows) = c.rows() {
            agree(rows, name)?;
        }
    }
    // the side column's length is checked before any of it is read
    let sides = batch_sides(a.support, &mut agree)?;
    let n = n.map_or(1, |(rows, _)| rows);
    let [com, com_vel, support_pos, swing, reference] = columns.map(|(_, c)| c);
    Ok((0..n)
        .map(|i| Situation {
            com_world: com.get(i).into(),
            com_vel_world: com_vel.get(i).into(),
            support_side: sides.get(i),
            support_world: support_pos.get(i).into(),
            swing_world: swing.get(i).into(),
            reference_world: reference.get(i).into(),
        })
        .collect())
}

/// One column of `decide_batch`: `(n, 2)` rows or one point for all.
enum Points {
    Rows(Vec<[f64; 2]>),
    One([f64; 2]),
}

impl Points {
    fn rows(&self) -> Option<usize> {
        match self {
            Points::Rows(v) => Some(v.len()),
            Points::One(_) => None,
        }
    }
    #[inline]
    fn get(&self, i: usize) -> [f64; 2] {
        match self {
            Points::Rows(v) => v.get(i).copied().unwrap_or([f64::NAN; 2]),
            Points::One(p) => *p,
        }
    }
}

/// A `decide_batch` column as `float64`, shape `(n, 2)` or `(2,)`. Only
/// real numbers are taken: integer and floating dtypes; bool, complex,
/// datetime, timedelta, string and object arrays (`None`, mixed types)
/// are a `TypeError` naming the column and its dtype.
fn batch_points(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Points> {
    let np = py.import("numpy")?;
    if obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyByteArray>()
    {
        return Err(PyTypeError::new_err(format!(
            "`{name}`: expected an array of numbers, got {}",
            repr(obj)
        )));
    }
    let raw = np
        .call_method1("asarray", (obj,))
        .map_err(|e| PyTypeError::new_err(format!("`{name}`: not an array of numbers: {e}")))?;
    let dtype = raw.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        return Err(PyTypeError::new_err(format!(
            "`{name}` must be an array of real numbers (an integer or float dtype), got dtype {}",
            repr(&dtype)
        )));
    }
    let arr = np.call_method1("ascontiguousarray", (raw, "float64"))?;
    if let Ok(a) = arr.extract::<numpy::PyReadonlyArray2<'_, f64>>() {
        let shape = a.shape();
        if shape[1] != 2 {
            return Err(PyValueError::new_err(format!(
                "`{name}` must have shape (n, 2), got {shape:?}"
            )));
        }
        let flat = a
            .as_slice()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        return Ok(Points::Rows(
            flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        ));
    }
    if let Ok(a) = arr.extract::<numpy::PyReadonlyArray1<'_, f64>>()
        && let Ok([x, y]) = <[f64; 2]>::try_from(
            a.as_slice()
                .map_err(|e| PyValueError::new_err(e.to_string()))?,
        )
    {
        return Ok(Points::One([x, y]));
    }
    let shape = arr
        .getattr("shape")
        .and_then(|s| s.repr())
        .map(|s| s.to_string())
        .unwrap_or_default();
    Err(PyValueError::new_err(format!(
        "`{name}` must have shape (n, 2) or (2,), got {shape}"
    )))
}

/// The `support` column: one side for all rows, or one per row.
enum Sides {
    Rows(Vec<Side>),
    One(Side),
}

impl Sides {
    #[inline]
    fn get(&self, i: usize) -> Side {
        match self {
            Sides::Rows(v) => v.get(i).copied().unwrap_or(Side::Right),
            Sides::One(s) => *s,
        }
    }
}

/// The `support` column: a string for every row, or a sequence of them
/// with a length (`len()` is taken, and checked by `agree` against the
/// other columns, before any element is read: an endless iterator is a
/// `TypeError`, never a hang).
fn batch_sides(
    support: Option<&Bound<'_, PyAny>>,
    agree: &mut impl FnMut(usize, &'static str) -> PyResult<()>,
) -> PyResult<Sides> {
    let Some(obj) = support else {
        return Ok(Sides::One(Side::Right));
    };
    if obj.is_instance_of::<PyString>() {
        return side("support", obj).map(Sides::One);
    }
    let not_a_sequence = || {
        PyTypeError::new_err(format!(
            "`support` must be \"right\", \"left\" or a sequence of them with a length (a list, tuple or array), got {}",
            repr(obj)
        ))
    };
    let len = obj.len().map_err(|_| not_a_sequence())?;
    agree(len, "support")?;
    let mut rows = Vec::with_capacity(len);
    for (i, item) in obj.try_iter().map_err(|_| not_a_sequence())?.enumerate() {
        if i == len {
            return Err(PyValueError::new_err(format!(
                "`support` yields more than its len() = {len} items"
            )));
        }
        rows.push(side(&format!("support[{i}]"), &item?)?);
    }
    if rows.len() != len {
        return Err(PyValueError::new_err(format!(
            "`support` yields {} items but its len() is {len}",
            rows.len()
        )));
    }
    Ok(Sides::Rows(rows))
}

/// The per-row results `decide_batch` returns.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BatchRow {
    steps: i16,
    capturable: bool,
    landing: [f64; 2],
    step_duration_s: f64,
    icp: [f64; 2],
    input_level: u8,
    cop: [f64; 2],
    cop_choice: i16,
    double_support_s: f64,
}

impl From<&Decision> for BatchRow {
    fn from(d: &Decision) -> Self {
        BatchRow {
            steps: d.steps().map_or(-1, i16::from),
            capturable: capturable(d),
            landing: d.landing_world().unwrap_or([f64::NAN; 2]),
            step_duration_s: d.step_duration_s().unwrap_or(f64::NAN),
            icp: d.icp_world.unwrap_or([f64::NAN; 2]),
            input_level: d.input_level(),
            cop: d.cop_world().unwrap_or([f64::NAN; 2]),
            cop_choice: d
                .landing()
                .and_then(|l| i16::try_from(l.cop_choice).ok())
                .unwrap_or(-1),
            double_support_s: d.double_support_s().unwrap_or(f64::NAN),
        }
    }
}

/// The dict of arrays `decide_batch` returns, row i from `rows[i]`.
pub(crate) fn batch_dict<'py>(py: Python<'py>, rows: &[BatchRow]) -> PyResult<Bound<'py, PyDict>> {
    let n = rows.len();
    let pairs = |f: fn(&BatchRow) -> [f64; 2]| -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = rows.iter().flat_map(f).collect();
        let a = Array2::from_shape_vec((n, 2), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyArray2::from_owned_array(py, a))
    };
    let out = PyDict::new(py);
    out.set_item(
        "steps",
        PyArray1::from_vec(py, rows.iter().map(|r| r.steps).collect()),
    )?;
    out.set_item(
        "capturable",
        PyArray1::from_vec(py, rows.iter().map(|r| r.capturable).collect()),
    )?;
    out.set_item("landing", pairs(|r| r.landing)?)?;
    out.set_item(
        "step_duration_s",
        PyArray1::from_vec(py, rows.iter().map(|r| r.step_duration_s).collect()),
    )?;
    out.set_item("icp", pairs(|r| r.icp)?)?;
    out.set_item(
        "input_level",
        PyArray1::from_vec(py, rows.iter().map(|r| r.input_level).collect()),
    )?;
    out.set_item("cop", pairs(|r| r.cop)?)?;
    out.set_item(
        "cop_choice",
        PyArray1::from_vec(py, rows.iter().map(|r| r.cop_choice).collect()),
    )?;
    out.set_item(
        "double_support_s",
        PyArray1::from_vec(py, rows.iter().map(|r| r.double_support_s).collect()),
    )?;
    Ok(out)
}

/// The level table as a new `uint8` array of shape `(M+1, M+1, M+1, M+1)`.
pub(crate) fn level_table<'py>(
    py: Python<'py>,
    grid: &Grid,
    levels: &[u8],
) -> PyResult<Bound<'py, PyArray4<u8>>> {
    let side = grid.side();
    let table = Array4::from_shape_vec((side, side, side, side), levels.to_vec())
        .map_err(|e| PyValueError::new_err(format!("level table: {e}")))?;
    Ok(PyArray4::from_owned_array(py, table))
}

/// The four grid axes as a tuple of `float64` arrays of M+1 values.
pub(crate) fn grid_axes<'py>(py: Python<'py>, grid: &Grid) -> PyResult<Bound<'py, PyTuple>> {
    let arrays = grid.axes().iter().map(|axis| {
        let values: Vec<f64> = (0..=grid.m()).map(|i| axis.value(i)).collect();
        PyArray1::from_vec(py, values)
    });
    PyTuple::new(py, arrays)
}

/// A capture region for `Controller.capture_region`: the candidates'
/// landings in world xy as `(k, 2)` `float64`, and their levels as `(k,)`
/// `uint8`.
#[allow(clippy::type_complexity)]
pub(crate) fn region_arrays<'py>(
    py: Python<'py>,
    situation: &Situation,
    candidates: &[omnicap_core::Candidate],
    region: Vec<u8>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<u8>>)> {
    let frame = situation.frame();
    let flat: Vec<f64> = candidates
        .iter()
        .flat_map(|c| frame.world_from_support(c.input_xy))
        .collect();
    let landings = Array2::from_shape_vec((candidates.len(), 2), flat)
        .map_err(|e| PyValueError::new_err(format!("candidates: {e}")))?;
    Ok((
        PyArray2::from_owned_array(py, landings),
        PyArray1::from_vec(py, region),
    ))
}

/// A solve event as the dict the `progress` callback of `solve` receives.
pub(crate) fn event_dict(py: Python<'_>, e: SolveEvent) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    match e {
        SolveEvent::LevelStarted { level, pending } => {
            d.set_item("event", "level-started")?;
            d.set_item("level", level)?;
            d.set_item("pending", pending)?;
        }
        SolveEvent::Progress { level, done, total } => {
            d.set_item("event", "progress")?;
            d.set_item("level", level)?;
            d.set_item("done", done)?;
            d.set_item("total", total)?;
        }
        SolveEvent::LevelFinished {
            level,
            new_states,
            seconds,
        } => {
            d.set_item("event", "level-finished")?;
            d.set_item("level", level)?;
            d.set_item("new_states", new_states)?;
            d.set_item("seconds", seconds)?;
        }
    }
    Ok(d)
}

/// A JSON value (a CLI report) as the Python object `json.loads` makes of
/// it.
pub(crate) fn json_to_python<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
