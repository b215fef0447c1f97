//! `omnicap.Config`: the robot and analysis configuration (model.md
//! section 2), with the TOML keys as attributes.
//!
//! A `Config` is always valid: every setter validates the whole
//! configuration and leaves it unchanged (raising `ValueError` naming the
//! field) when the new value would make it invalid.

use std::path::PathBuf;

use pyo3::exceptions::{PyAttributeError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

use omnicap_io::config::{ROBOT_FIELDS, SOLE_FIELDS};

use crate::convert;
use crate::errors::{core_error, io_error};

/// The `[robot]` keys in TOML order, from [`ROBOT_FIELDS`]: `omnicap_io`'s
/// one field table, which generates the TOML template too; then `sole`,
/// the `[robot.sole]` table.
fn robot_keys() -> Vec<&'static str> {
    ROBOT_FIELDS
        .iter()
        .map(|f| f.key)
        .chain(std::iter::once(SOLE_KEY))
        .collect()
}

/// The `[robot.sole]` table's attribute of `RobotSection`.
const SOLE_KEY: &str = "sole";

/// The `[robot.sole]` keys in TOML order, from [`SOLE_FIELDS`].
fn sole_keys() -> Vec<&'static str> {
    SOLE_FIELDS.iter().map(|f| f.key).collect()
}

/// The [`ROBOT_FIELDS`] entry of `name`.
fn robot_field(name: &str) -> PyResult<&'static omnicap_io::config::RobotField> {
    ROBOT_FIELDS
        .iter()
        .find(|f| f.key == name)
        .ok_or_else(|| no_key("robot", name, &robot_keys()))
}
/// Keys of the `[analysis]` table, in TOML order (`cop` is the
/// `[analysis.cop]` table).
const ANALYSIS_KEYS: [&str; 4] = ["icp_max_m", "grid", "zero_step", "cop"];
/// Keys of the `[analysis.cop]` table (extended model E1).
const COP_KEYS: [&str; 2] = ["rings", "directions"];

/// The robot and analysis configuration (model.md section 2; the paper's
/// Table I for the `nao-paper` preset).
///
/// Attributes mirror the TOML keys: `config.robot.foot_radius_m`,
/// `config.analysis.grid`, ... (units in the names: `_m` metres, `_s`
/// seconds, `_mps` m/s, `_mps2` m/s^2, `_deg` degrees). They are settable;
/// a value that makes the configuration invalid raises `ValueError` naming
/// the field and leaves the configuration unchanged.
#[pyclass(module = "omnicap", eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub(crate) inner: omnicap_core::Config,
}

impl Config {
    pub(crate) fn new(inner: omnicap_core::Config) -> Self {
        Config { inner }
    }

    /// A copy of the configuration, taken under a borrow that ends before
    /// this returns: callers that release the GIL or run Python code
    /// (callbacks, `json.loads`) hold no borrow of the `Config`, so other
    /// threads may assign its fields meanwhile.
    pub(crate) fn snapshot(obj: &Bound<'_, Config>) -> PyResult<omnicap_core::Config> {
        Ok(read(obj.as_unbound(), obj.py())?.inner.clone())
    }
}

/// A shared borrow of a `Config`. The only mutable borrows are taken by
/// the setters after their value is converted and run no Python code, so
/// under the GIL this cannot fail; should it, it is a `RuntimeError`,
/// never a panic.
fn read<'py>(c: &'py Py<Config>, py: Python<'py>) -> PyResult<PyRef<'py, Config>> {
    c.try_borrow(py)
        .map_err(|e| PyRuntimeError::new_err(format!("the Config is being changed: {e}")))
}

/// Validates `edit` of the configuration `c` (on a copy) and stores it.
/// The value is converted by the caller before: converting may run Python
/// code (`__float__`, `__index__`) that reads this `Config`, so no borrow
/// may be held meanwhile.
fn write(
    c: &Py<Config>,
    py: Python<'_>,
    edit: impl FnOnce(&mut omnicap_core::Config) -> PyResult<()>,
) -> PyResult<()> {
    let mut c = c
        .try_borrow_mut(py)
        .map_err(|e| PyRuntimeError::new_err(format!("the Config is in use: {e}")))?;
    edit_validated(&mut c.inner, edit)
}

/// Applies `edit` to a copy of `config`, validates it and stores it.
fn edit_validated(
    config: &mut omnicap_core::Config,
    edit: impl FnOnce(&mut omnicap_core::Config) -> PyResult<()>,
) -> PyResult<()> {
    let mut candidate = config.clone();
    edit(&mut candidate)?;
    // Problem::new is core's one validation entry point (the grid axes it
    // builds are cheap)
    omnicap_core::Problem::new(&candidate).map_err(core_error)?;
    *config = candidate;
    Ok(())
}

/// A Python number as `f64` (bools and strings are rejected).
fn float_field(field: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    convert::float_arg(field, value)
}

#[pymethods]
impl Config {
    /// A built-in preset by name (`"nao-paper"`: the paper's Table I, M = 20).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        omnicap_core::Config::preset(name)
            .map(Config::new)
            .map_err(core_error)
    }

    /// Parses and validates a TOML configuration (the format
    /// `omnicap config` prints). Unknown keys, missing keys and invalid
    /// values raise `ValueError` naming the key.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        omnicap_io::parse_config(text, "<toml>")
            .map(Config::new)
            .map_err(io_error)
    }

    /// Reads a TOML configuration file (`OSError` when it cannot be read,
    /// `ValueError` naming the file and key when it is invalid).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        omnicap_io::load_config(&path)
            .map(Config::new)
            .map_err(io_error)
    }

    /// The configuration as a commented TOML document;
    /// `Config.from_toml(c.to_toml()) == c`.
    fn to_toml(&self) -> String {
        omnicap_io::render_config(&self.inner)
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// The optional name (`"nao-paper"` for the preset).
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.name.clone()
    }

    #[setter]
    fn set_name(&mut self, name: Option<String>) {
        self.inner.name = name;
    }

    /// The LIPM model of this configuration (`omnicap.Model`: ICP, step
    /// duration, touchdown ICP, landing fan and the baseline steppers); a
    /// snapshot, later changes of the configuration do not change it.
    fn model(slf: &Bound<'_, Self>) -> PyResult<crate::model::Model> {
        crate::model::Model::of(&Config::snapshot(slf)?)
    }

    /// The `[robot]` table: a live view, `config.robot.foot_radius_m = 0.05`
    /// changes `config`.
    #[getter]
    fn robot(slf: Bound<'_, Self>) -> RobotSection {
        RobotSection {
            parent: slf.unbind(),
        }
    }

    /// The `[analysis]` table: a live view, `config.analysis.grid = 10`
    /// changes `config`.
    #[getter]
    fn analysis(slf: Bound<'_, Self>) -> AnalysisSection {
        AnalysisSection {
            parent: slf.unbind(),
        }
    }

    fn __repr__(&self) -> String {
        let r = &self.inner.robot;
        let a = &self.inner.analysis;
        format!(
            "Config(name={:?}, foot_radius_m={}, com_height_m={}, step_length_m=({}, {}), theta_f_deg=({}, {}), icp_max_m={}, grid={}, zero_step={:?}{})",
            self.inner.name.as_deref().unwrap_or(""),
            r.foot_radius_m,
            r.com_height_m,
            r.step_length_min_m,
            r.step_length_max_m,
            r.theta_f_min_deg,
            r.theta_f_max_deg,
            a.icp_max_m,
            a.grid,
            a.zero_step.as_str(),
            extended_repr(&self.inner)
        )
    }
}

/// The extended model's settings for `Config.__repr__` (empty for the
/// paper's model).
fn extended_repr(c: &omnicap_core::Config) -> String {
    let mut out = String::new();
    let cop = c.analysis.cop;
    if !cop.is_paper() {
        out.push_str(&format!(
            ", cop_rings={}, cop_directions={}",
            cop.rings, cop.directions
        ));
    }
    if c.robot.double_support_s != 0.0 {
        out.push_str(&format!(", double_support_s={}", c.robot.double_support_s));
    }
    if let Some(s) = c.robot.sole {
        out.push_str(&format!(", sole_m=({}, {})", s.length_m, s.width_m));
    }
    out
}

/// The `[robot]` table of a `Config` (a live view; see `Config`).
#[pyclass(module = "omnicap")]
pub struct RobotSection {
    parent: Py<Config>,
}

#[pymethods]
impl RobotSection {
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        if name == SOLE_KEY {
            // None for the disk foot, else a live view of [robot.sole]
            let has_sole = read(&self.parent, py)?.inner.robot.sole.is_some();
            return Ok(match has_sole {
                true => Bound::new(
                    py,
                    SoleSection {
                        parent: self.parent.clone_ref(py),
                    },
                )?
                .into_any(),
                false => py.None().into_bound(py),
            });
        }
        let field = robot_field(name)?;
        let c = read(&self.parent, py)?;
        Ok((field.get)(&c.inner.robot).into_pyobject(py)?.into_any())
    }

    fn __setattr__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        if name == SOLE_KEY {
            return set_sole(&self.parent, py, value);
        }
        let field = robot_field(name)?;
        // converted before the borrow: `__float__` may read this Config
        let v = float_field(&format!("robot.{name}"), value)?;
        write(&self.parent, py, |c| {
            *(field.slot)(&mut c.robot) = v;
            Ok(())
        })
    }

    fn __dir__(&self) -> Vec<&'static str> {
        robot_keys()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let parts = robot_keys()
            .into_iter()
            .map(|k| Ok(format!("{k}={}", self.__getattr__(py, k)?.repr()?)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(format!("RobotSection({})", parts.join(", ")))
    }
}

/// `config.robot.sole = (length_m, width_m)` (or a mapping with those
/// keys): the sole replaces the disk (`foot_radius_m` becomes 0, not
/// given), validated as a whole. `None` is refused: a disk needs its
/// radius, which the sole does not know.
fn set_sole(parent: &Py<Config>, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
    if value.is_none() {
        return Err(PyValueError::new_err(
            "invalid configuration: `robot.sole` cannot be unset to None (a disk foot needs its \
             radius): build the disk's Config from a preset or TOML with robot.foot_radius_m",
        ));
    }
    let pair = |v: &Bound<'_, PyAny>, key: &str| -> PyResult<f64> {
        float_field(&format!("robot.sole.{key}"), v)
    };
    // converted before the borrow: `__float__` may read this Config
    let (length_m, width_m) = if let Ok(d) = value.cast::<pyo3::types::PyDict>() {
        let get = |key: &str| -> PyResult<f64> {
            let v = d.get_item(key)?.ok_or_else(|| {
                PyValueError::new_err(format!(
                    "invalid configuration: `robot.sole.{key}` is missing (keys: {})",
                    sole_keys().join(", ")
                ))
            })?;
            pair(&v, key)
        };
        if let Some(k) = d
            .keys()
            .iter()
            .map(|k| k.extract::<String>().unwrap_or_default())
            .find(|k| !sole_keys().contains(&k.as_str()))
        {
            return Err(no_key("robot.sole", &k, &sole_keys()));
        }
        (get("length_m")?, get("width_m")?)
    } else {
        let items: Vec<Bound<'_, PyAny>> = value
            .try_iter()
            .and_then(|it| it.collect::<PyResult<Vec<_>>>())
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "`robot.sole` must be (length_m, width_m) or a dict with those keys, got {}",
                    convert::repr(value)
                ))
            })?;
        let [l, w] = items.as_slice() else {
            return Err(PyTypeError::new_err(format!(
                "`robot.sole` must be two numbers (length_m, width_m), got {}",
                convert::repr(value)
            )));
        };
        (pair(l, "length_m")?, pair(w, "width_m")?)
    };
    write(parent, py, |c| {
        c.robot.set_sole(length_m, width_m);
        Ok(())
    })
}

/// The `[robot.sole]` table of a `Config` (feet.md F1: each foot the
/// rectangle `length_m` x `width_m`; a live view, see `Config`).
#[pyclass(module = "omnicap")]
pub struct SoleSection {
    parent: Py<Config>,
}

#[pymethods]
impl SoleSection {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<f64> {
        let field = SOLE_FIELDS
            .iter()
            .find(|f| f.key == name)
            .ok_or_else(|| no_key("robot.sole", name, &sole_keys()))?;
        let c = read(&self.parent, py)?;
        match &c.inner.robot.sole {
            Some(s) => Ok((field.get)(s)),
            None => Err(PyAttributeError::new_err(
                "the configuration no longer has [robot.sole]",
            )),
        }
    }

    fn __setattr__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        if !sole_keys().contains(&name) {
            return Err(no_key("robot.sole", name, &sole_keys()));
        }
        // converted before the borrow: `__float__` may read this Config
        let v = float_field(&format!("robot.sole.{name}"), value)?;
        write(&self.parent, py, |c| {
            let Some(s) = c.robot.sole.as_mut() else {
                return Err(PyAttributeError::new_err(
                    "the configuration no longer has [robot.sole]",
                ));
            };
            match name {
                "length_m" => s.length_m = v,
                _ => s.width_m = v,
            }
            Ok(())
        })
    }

    fn __dir__(&self) -> Vec<&'static str> {
        sole_keys()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "SoleSection(length_m={}, width_m={})",
            self.__getattr__(py, "length_m")?,
            self.__getattr__(py, "width_m")?
        ))
    }
}

/// The `[analysis]` table of a `Config` (a live view; see `Config`).
#[pyclass(module = "omnicap")]
pub struct AnalysisSection {
    parent: Py<Config>,
}

#[pymethods]
impl AnalysisSection {
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let c = read(&self.parent, py)?;
        let a = &c.inner.analysis;
        Ok(match name {
            "icp_max_m" => a.icp_max_m.into_pyobject(py)?.into_any(),
            "grid" => a.grid.into_pyobject(py)?.into_any(),
            "zero_step" => a.zero_step.as_str().into_pyobject(py)?.into_any(),
            "cop" => Bound::new(
                py,
                CopSection {
                    parent: self.parent.clone_ref(py),
                },
            )?
            .into_any(),
            _ => return Err(no_key("analysis", name, &ANALYSIS_KEYS)),
        })
    }

    fn __setattr__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let field = format!("analysis.{name}");
        // each value is converted before the borrow: `__float__` and
        // `__index__` may read this Config
        match name {
            "icp_max_m" => {
                let v = float_field(&field, value)?;
                write(&self.parent, py, |c| {
                    c.analysis.icp_max_m = v;
                    Ok(())
                })
            }
            "grid" => {
                let v = u32_field(&field, value, 2..=omnicap_core::config::MAX_GRID)?;
                write(&self.parent, py, |c| {
                    c.analysis.grid = v;
                    Ok(())
                })
            }
            "zero_step" => {
                let s: String = value.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "`analysis.zero_step` must be \"disk\" or \"capsule\", got {}",
                        convert::repr(value)
                    ))
                })?;
                let z: omnicap_core::ZeroStep = s.parse().map_err(core_error)?;
                write(&self.parent, py, |c| {
                    c.analysis.zero_step = z;
                    Ok(())
                })
            }
            "cop" => Err(PyAttributeError::new_err(
                "[analysis.cop] is a table: set its keys, `analysis.cop.rings` and `analysis.cop.directions`",
            )),
            _ => Err(no_key("analysis", name, &ANALYSIS_KEYS)),
        }
    }

    fn __dir__(&self) -> Vec<&'static str> {
        ANALYSIS_KEYS.to_vec()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let parts = ANALYSIS_KEYS
            .iter()
            .map(|k| Ok(format!("{k}={}", self.__getattr__(py, k)?.repr()?)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(format!("AnalysisSection({})", parts.join(", ")))
    }
}

/// The `[analysis.cop]` table of a `Config` (extended model E1: the CoP
/// choices during a step; a live view, see `Config`).
#[pyclass(module = "omnicap")]
pub struct CopSection {
    parent: Py<Config>,
}

#[pymethods]
impl CopSection {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<u32> {
        let c = read(&self.parent, py)?;
        let cop = &c.inner.analysis.cop;
        Ok(match name {
            "rings" => cop.rings,
            "directions" => cop.directions,
            _ => return Err(no_key("analysis.cop", name, &COP_KEYS)),
        })
    }

    fn __setattr__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        if !COP_KEYS.contains(&name) {
            return Err(no_key("analysis.cop", name, &COP_KEYS));
        }
        let field = format!("analysis.cop.{name}");
        // converted before the borrow: `__index__` may read this Config
        let v = u32_field(&field, value, 1..=omnicap_core::config::MAX_COP_CHOICES)?;
        write(&self.parent, py, |c| {
            let cop = &mut c.analysis.cop;
            match name {
                "rings" => cop.rings = v,
                _ => cop.directions = v,
            }
            Ok(())
        })
    }

    fn __dir__(&self) -> Vec<&'static str> {
        COP_KEYS.to_vec()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "CopSection(rings={}, directions={})",
            self.__getattr__(py, "rings")?,
            self.__getattr__(py, "directions")?
        ))
    }
}

/// A Python int in `range` as `u32` (bools and floats are a `TypeError`;
/// a value outside `range` a `ValueError` naming the field and the range).
fn u32_field(
    field: &str,
    value: &Bound<'_, PyAny>,
    range: std::ops::RangeInclusive<u32>,
) -> PyResult<u32> {
    convert::u32_in(field, value, range).map_err(|e| {
        match e.is_instance_of::<PyValueError>(value.py()) {
            true => {
                PyValueError::new_err(format!("invalid configuration: {}", e.value(value.py())))
            }
            false => e,
        }
    })
}

fn no_key(table: &str, name: &str, keys: &[&str]) -> PyErr {
    PyAttributeError::new_err(format!(
        "[{table}] has no key {name:?} (keys: {})",
        keys.join(", ")
    ))
}
