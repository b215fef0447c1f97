//! `omnicap.Controller` and `omnicap.Decision`: the fall-avoidance
//! controller of the paper's Section V (model.md section 7).

use std::sync::{Arc, OnceLock};

use numpy::{PyArray1, PyArray2};
use omnicap_control::{Decision as RustDecision, Lookup, Situation};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::convert::{self, BatchArgs, BatchRow, LookupArg, RefineArg, SituationArgs};
use crate::database::Database;
use crate::errors::control_error;

/// The fall-avoidance controller over a database's level table.
///
/// `lookup`: `"exact"` (L(x, u) at the true state, default) or
/// `"nearest-grid"` (the paper's eq. 28); `refine`: the candidate landing
/// grid refined this many times per axis, 1..=16 (1 = the input grid
/// U_grid, (M+1)^2 candidates).
#[pyclass(module = "omnicap", frozen)]
pub struct Controller {
    inner: Arc<omnicap_control::Controller>,
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (db, lookup=LookupArg(Lookup::Exact), refine=RefineArg(1)))]
    #[pyo3(text_signature = "(db, lookup='exact', refine=1)")]
    fn new(py: Python<'_>, db: &Database, lookup: LookupArg, refine: RefineArg) -> PyResult<Self> {
        let options = convert::controller_options(lookup, refine);
        let problem = db.problem.clone();
        let levels = db.inner.levels().to_vec();
        let ctl = py
            .detach(move || omnicap_control::Controller::new(problem, levels, options))
            .map_err(control_error)?;
        Ok(Controller {
            inner: Arc::new(ctl),
        })
    }

    /// `"exact"` or `"nearest-grid"`.
    #[getter]
    fn lookup(&self) -> &'static str {
        self.inner.options().lookup.as_str()
    }

    /// Candidate refinement per axis.
    #[getter]
    fn refine(&self) -> u32 {
        self.inner.options().refine
    }

    /// Number of candidate landing positions.
    #[getter]
    fn candidates(&self) -> usize {
        self.inner.candidates().len()
    }

    /// Decides the next step for one situation, all in world xy: CoM
    /// position `com` [m] and velocity `com_vel` [m/s], the support foot
    /// (`"right"` or `"left"`) and its centre `support_pos` [m], the swing
    /// foot `swing` [m] and the footstep planner's reference landing
    /// position `reference` [m] (`swing` and `reference` are required).
    /// Non-finite input gives `outcome == "invalid-input"`.
    #[pyo3(signature = (com, com_vel, support=None, support_pos=None, swing=None, reference=None))]
    #[pyo3(
        text_signature = "(self, com, com_vel, support='right', support_pos=(0.0, 0.0), swing=..., reference=...)"
    )]
    fn decide(
        &self,
        com: &Bound<'_, PyAny>,
        com_vel: &Bound<'_, PyAny>,
        support: Option<&Bound<'_, PyAny>>,
        support_pos: Option<&Bound<'_, PyAny>>,
        swing: Option<&Bound<'_, PyAny>>,
        reference: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Decision> {
        let s = self.situation(com, com_vel, support, support_pos, swing, reference)?;
        let d = self.inner.decide(&s);
        Ok(Decision {
            ctl: Arc::clone(&self.inner),
            situation: s,
            d,
            region: OnceLock::new(),
        })
    }

    /// The capture region of one situation (same arguments as `decide`),
    /// for plotting: `(landings, levels)`, the candidate landing positions
    /// in world xy [m] as a `float64` array of shape `(k, 2)` and their
    /// levels L(x, u) as `uint8` of shape `(k,)` (255 = not capturable).
    /// Balanced and invalid situations evaluate no region: every level is
    /// 255.
    #[pyo3(signature = (com, com_vel, support=None, support_pos=None, swing=None, reference=None))]
    #[pyo3(
        text_signature = "(self, com, com_vel, support='right', support_pos=(0.0, 0.0), swing=..., reference=...)"
    )]
    // The Python signature fixes the arguments.
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    fn capture_region<'py>(
        &self,
        py: Python<'py>,
        com: &Bound<'py, PyAny>,
        com_vel: &Bound<'py, PyAny>,
        support: Option<&Bound<'py, PyAny>>,
        support_pos: Option<&Bound<'py, PyAny>>,
        swing: Option<&Bound<'py, PyAny>>,
        reference: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<u8>>)> {
        let s = self.situation(com, com_vel, support, support_pos, swing, reference)?;
        let candidates = self.inner.candidates();
        let mut region = vec![omnicap_core::UNCAPTURABLE; candidates.len()];
        self.inner.decide_with_region(&s, &mut region);
        convert::region_arrays(py, &s, candidates, region)
    }

    /// `decide` for n situations at once, in parallel without the GIL.
    ///
    /// `com` [m], `com_vel` [m/s], `support_pos`, `swing`, `reference` [m]:
    /// world-frame `float64` arrays of shape `(n, 2)` (a single `(2,)` point
    /// is used for every row); `support`: `"right"`, `"left"` or a sequence
    /// of n of them. Returns a dict of arrays, row i equal to `decide` on
    /// row i: `steps` (`int16`, -1 when not capturable), `capturable`
    /// (`bool`), `landing` (`(n, 2)` `float64`, NaN when balanced or
    /// invalid), `step_duration_s` (`(n,)`, NaN likewise), `icp`
    /// (`(n, 2)`), `input_level` (`uint8`), `cop` (`(n, 2)` world xy, NaN
    /// when balanced or invalid), `cop_choice` (`int16`, -1 likewise),
    /// `double_support_s` (`(n,)`, NaN likewise).
    #[pyo3(signature = (com, com_vel, support_pos, swing, reference, support=None))]
    #[pyo3(text_signature = "(self, com, com_vel, support_pos, swing, reference, support='right')")]
    #[allow(clippy::too_many_arguments)] // the Python signature fixes them
    fn decide_batch<'py>(
        &self,
        py: Python<'py>,
        com: &Bound<'py, PyAny>,
        com_vel: &Bound<'py, PyAny>,
        support_pos: &Bound<'py, PyAny>,
        swing: &Bound<'py, PyAny>,
        reference: &Bound<'py, PyAny>,
        support: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let situations = convert::batch_situations(
            py,
            &BatchArgs {
                com,
                com_vel,
                support_pos,
                swing,
                reference,
                support,
            },
        )?;
        let ctl = Arc::clone(&self.inner);
        let rows: Vec<BatchRow> = py.detach(move || {
            situations
                .par_iter()
                .with_min_len(256)
                .map(|s| BatchRow::from(&ctl.decide(s)))
                .collect()
        });
        convert::batch_dict(py, &rows)
    }

    /// Benchmark support (not API): seconds one thread spends in the Rust
    /// `Controller::decide` for the rows of a `decide_batch` input, called
    /// `repeats` times in a row per row (GIL released).
    #[pyo3(signature = (com, com_vel, support_pos, swing, reference, support=None, repeats=None))]
    #[pyo3(
        text_signature = "(self, com, com_vel, support_pos, swing, reference, support='right', repeats=1)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn _rust_decide_seconds(
        &self,
        py: Python<'_>,
        com: &Bound<'_, PyAny>,
        com_vel: &Bound<'_, PyAny>,
        support_pos: &Bound<'_, PyAny>,
        swing: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
        support: Option<&Bound<'_, PyAny>>,
        repeats: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        let repeats = repeats.map_or(Ok(1), |r| {
            convert::int_in("repeats", r, 1..=i128::from(u32::MAX), "1..=2**32-1")
        })?;
        let situations = convert::batch_situations(
            py,
            &BatchArgs {
                com,
                com_vel,
                support_pos,
                swing,
                reference,
                support,
            },
        )?;
        let ctl = Arc::clone(&self.inner);
        Ok(py.detach(move || {
            let start = std::time::Instant::now();
            for s in &situations {
                for _ in 0..repeats {
                    std::hint::black_box(ctl.decide(std::hint::black_box(s)));
                }
            }
            start.elapsed().as_secs_f64()
        }))
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller(lookup={:?}, refine={}, candidates={})",
            self.lookup(),
            self.refine(),
            self.candidates()
        )
    }
}

impl Controller {
    fn situation(
        &self,
        com: &Bound<'_, PyAny>,
        com_vel: &Bound<'_, PyAny>,
        support: Option<&Bound<'_, PyAny>>,
        support_pos: Option<&Bound<'_, PyAny>>,
        swing: Option<&Bound<'_, PyAny>>,
        reference: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Situation> {
        convert::situation(&SituationArgs {
            com,
            com_vel,
            support,
            support_pos,
            swing,
            reference,
        })
    }
}

/// One decision of the controller (model.md section 7), field for field
/// what `omnicap query --json` prints; `to_dict()` gives that object.
#[pyclass(module = "omnicap", frozen)]
pub struct Decision {
    ctl: Arc<omnicap_control::Controller>,
    situation: Situation,
    d: RustDecision,
    /// L(x_lookup, u) of every candidate, computed on first access.
    region: OnceLock<Vec<u8>>,
}

impl Decision {
    /// L(x_lookup, u) of every candidate; `None` when balanced or invalid
    /// (no region is evaluated).
    fn region(&self) -> Option<&[u8]> {
        if !self.d.evaluates_region() {
            return None;
        }
        Some(self.region.get_or_init(|| {
            let mut r = vec![0u8; self.ctl.candidates().len()];
            self.ctl.decide_with_region(&self.situation, &mut r);
            r
        }))
    }
}

#[pymethods]
impl Decision {
    /// `"balanced"` (ICP inside the support foot, N = 0), `"step"`,
    /// `"not-capturable"` (the landing is a best effort) or
    /// `"invalid-input"` (some input was not finite).
    #[getter]
    fn outcome(&self) -> String {
        convert::outcome_name(self.d.outcome.kind())
    }
    /// True for `"step"` and `"balanced"`.
    #[getter]
    fn capturable(&self) -> bool {
        convert::capturable(&self.d)
    }
    /// Steps to capture N (0 when balanced); None when not capturable.
    #[getter]
    fn steps(&self) -> Option<u8> {
        self.d.steps()
    }
    /// Landing position of the swing foot, world xy [m]; None when
    /// balanced or invalid.
    #[getter]
    fn landing(&self) -> Option<(f64, f64)> {
        self.d.landing_world().map(|p| (p[0], p[1]))
    }
    /// The landing in the support frame, polar `(r [m], theta [rad])`.
    #[getter]
    fn landing_support_polar(&self) -> Option<(f64, f64)> {
        self.d.landing_support().map(|u| (u.r, u.theta))
    }
    /// Step duration tau of eq. 7 [s]; None when balanced or invalid.
    #[getter]
    fn step_duration_s(&self) -> Option<f64> {
        self.d.step_duration_s()
    }
    /// The CoP to hold during the step (fixed for the step), world xy [m];
    /// None when balanced or invalid.
    #[getter]
    fn cop(&self) -> Option<(f64, f64)> {
        self.d.cop_world().map(|p| (p[0], p[1]))
    }
    /// Index of the CoP choice held during the step (extended model E1; 0
    /// = the paper's, the point of the support foot nearest the ICP); None
    /// when balanced or invalid.
    #[getter]
    fn cop_choice(&self) -> Option<usize> {
        self.d.landing().map(|l| l.cop_choice)
    }
    /// T_ds: time both feet stay down after the touchdown (extended model
    /// E2; 0 in the paper's model) [s]; None when balanced or invalid.
    #[getter]
    fn double_support_s(&self) -> Option<f64> {
        self.d.double_support_s()
    }
    /// The instantaneous capture point (eq. 2), world xy [m].
    #[getter]
    fn icp(&self) -> (f64, f64) {
        let icp = self.d.icp_world.unwrap_or([f64::NAN; 2]);
        (icp[0], icp[1])
    }
    /// The state x in the support frame (eq. 5): `r_cp_m`, `theta_cp_rad`,
    /// `r_sw_m`, `theta_sw_rad`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::state_dict(py, &self.d.state)
    }
    /// Level L(x, u) of the chosen landing (255 = not capturable).
    #[getter]
    fn input_level(&self) -> u8 {
        self.d.input_level()
    }
    /// The controller's lookup mode.
    #[getter]
    fn lookup(&self) -> &'static str {
        self.ctl.options().lookup.as_str()
    }
    /// The controller's candidate refinement.
    #[getter]
    fn refine(&self) -> u32 {
        self.ctl.options().refine
    }
    /// Number of candidate landings.
    #[getter]
    fn candidates(&self) -> usize {
        self.ctl.candidates().len()
    }
    /// Capture-region sizes: level N -> number of candidate landings of
    /// level N; None when balanced or invalid (no region is evaluated).
    #[getter]
    fn regions<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.region()
            .map(|r| convert::regions_dict(py, r, false))
            .transpose()
    }
    /// The decision as `json.loads(omnicap query --json)` gives it (lists
    /// for points, string keys in `regions`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::decision_dict(py, &self.ctl, &self.d, self.region())
    }
    fn __repr__(&self) -> String {
        let opt = |v: Option<String>| v.unwrap_or_else(|| "None".into());
        format!(
            "Decision(outcome={:?}, steps={}, landing={}, step_duration_s={})",
            self.outcome(),
            opt(self.d.steps().map(|n| n.to_string())),
            opt(self
                .d
                .landing_world()
                .map(|p| format!("({}, {})", p[0], p[1]))),
            opt(self.d.step_duration_s().map(|t| t.to_string()))
        )
    }
}
