//! `omnicap.Model`: the robot model of a configuration (model.md sections
//! 1-4) and the simulator's two baseline steppers, in the support frame.
//!
//! The MuJoCo planners use these instead of their own copies of the step
//! timing, the ICP prediction, the nearest admissible landing and the
//! fixed-point search of the one-step and conventional steppers, so that
//! the LIPM simulator and the multibody one plan the same landings.

use omnicap_core::FootShape;
use omnicap_sim::{ConventionalStepper, OneStepStepper};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{TauArg, finite_point};
use crate::errors::{core_error, sim_error};

/// The LIPM model of a configuration (`Config.model()`): eq. 2's ICP,
/// eq. 7's step duration, eq. 10's ICP at touchdown, eq. 19's landing fan
/// and the simulator's one-step and conventional steppers.
///
/// Points are support-frame `(x, y)` [m] (model.md section 1: origin at
/// the support foot's centre, x forward, y mirrored for left support so
/// that the swing foot is on +y); times in seconds. A non-finite point or
/// time raises `ValueError` naming the argument.
#[pyclass(module = "omnicap", frozen)]
pub struct Model {
    inner: omnicap_core::Model,
}

impl Model {
    /// The model of a (valid) configuration.
    pub(crate) fn of(config: &omnicap_core::Config) -> PyResult<Self> {
        let problem = omnicap_core::Problem::new(config).map_err(core_error)?;
        Ok(Model {
            inner: problem.model().clone(),
        })
    }
}

fn finite_time(name: &str, t: f64) -> PyResult<f64> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(PyValueError::new_err(format!(
            "`{name}` must be a finite time [s], got {t}"
        )))
    }
}

#[pymethods]
impl Model {
    /// omega0 = sqrt(g / z0) [1/s].
    #[getter]
    fn omega0(&self) -> f64 {
        self.inner.omega0()
    }

    /// w: the disk foot's radius; with a sole, its inner radius
    /// min(length_m, width_m) / 2 (the grid's length scale, feet.md F1) [m].
    #[getter]
    fn foot_radius_m(&self) -> f64 {
        self.inner.foot_radius_m()
    }

    /// `(length_m, width_m)` of each foot's sole rectangle (`[robot.sole]`,
    /// feet.md F1: centred at the foot position, x along the foot), or
    /// `None` for a disk foot.
    #[getter]
    fn sole_m(&self) -> Option<(f64, f64)> {
        match *self.inner.foot() {
            FootShape::Sole { length_m, width_m } => Some((length_m, width_m)),
            _ => None,
        }
    }

    /// Whether the ICP `icp` (relative to the foot position) lies strictly
    /// inside the support foot: `|icp| < w` for a disk, `|x| < L/2` and
    /// `|y| < W/2` for a sole (P0 of eq. 21; a balanced ICP).
    fn foot_contains(&self, icp: &Bound<'_, PyAny>) -> PyResult<bool> {
        Ok(self.inner.foot().contains(finite_point("icp", icp)?))
    }

    /// The point of the support foot nearest `icp` (relative to the foot
    /// position): the paper's CoP during a step, `icp` itself inside the
    /// foot (disk: `w` towards the ICP; sole: the ICP clamped to the
    /// rectangle, feet.md F2).
    fn nearest_cop(&self, icp: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        let [x, y] = self.inner.foot().nearest_cop(finite_point("icp", icp)?);
        Ok((x, y))
    }

    /// Whether `p` lies strictly inside the convex hull of the foot at the
    /// origin and a copy at `other` (both relative to the first foot): the
    /// capsule P0 of both feet (model.md section 4; feet.md F3).
    fn hull_contains(&self, p: &Bound<'_, PyAny>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        Ok(self
            .inner
            .foot()
            .hull_contains(finite_point("p", p)?, finite_point("other", other)?))
    }

    /// The point of that closed hull nearest `p` (`p` itself inside): the
    /// double-support CoP (feet.md F3).
    fn hull_nearest(&self, p: &Bound<'_, PyAny>, other: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        let [x, y] = self
            .inner
            .foot()
            .hull_nearest(finite_point("p", p)?, finite_point("other", other)?);
        Ok((x, y))
    }

    /// (r_f,min, r_f,max): the landing distances [m].
    #[getter]
    fn step_length_range_m(&self) -> (f64, f64) {
        self.inner.step_length_range_m()
    }

    /// (theta_f,min, theta_f,max): the landing directions [rad].
    #[getter]
    fn step_angle_range_rad(&self) -> (f64, f64) {
        self.inner.step_angle_range_rad()
    }

    /// The ICP `com + com_vel / omega0` (eq. 2) [m]; `com` [m] and `com_vel`
    /// [m/s] relative to the same point (the result is relative to it).
    fn icp(&self, com: &Bound<'_, PyAny>, com_vel: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        let [x, y] = self
            .inner
            .icp_xy(finite_point("com", com)?, finite_point("com_vel", com_vel)?);
        Ok((x, y))
    }

    /// eq. 7: the duration [s] of a step of the swing foot at `swing` onto
    /// `landing`, |landing - swing| / v_max + dt_min.
    fn step_duration_s(
        &self,
        swing: &Bound<'_, PyAny>,
        landing: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        Ok(self.inner.step_duration_xy(
            finite_point("swing", swing)?,
            finite_point("landing", landing)?,
        ))
    }

    /// eq. 10: the ICP after `tau_s` [s] of single support with the CoP at
    /// the point of the support foot nearest the ICP (the ICP itself inside
    /// the foot, where it stays; with a sole in 2-D, feet.md F2).
    fn touchdown_icp(&self, icp: &Bound<'_, PyAny>, tau_s: TauArg) -> PyResult<(f64, f64)> {
        let tau = finite_time("tau_s", tau_s.0)?;
        let [x, y] =
            omnicap_sim::controllers::icp_predicted(&self.inner, finite_point("icp", icp)?, tau);
        Ok((x, y))
    }

    /// Whether `p` lies in the landing fan (eq. 19).
    fn is_admissible(&self, p: &Bound<'_, PyAny>) -> PyResult<bool> {
        let [x, y] = finite_point("p", p)?;
        Ok(self.inner.is_admissible(omnicap_core::Polar::from_xy(x, y)))
    }

    /// The point of the landing fan (eq. 19) nearest `p`, exactly (the
    /// closed form of `Model::nearest_admissible`); `p` itself when it is
    /// admissible.
    fn nearest_admissible(&self, p: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        let [x, y] = omnicap_sim::clip_to_fan(&self.inner, finite_point("p", p)?);
        Ok((x, y))
    }

    /// The one-step stepper's landing (the LIPM simulator's `one-step`
    /// controller): the ICP predicted for the touchdown of the step onto it,
    /// clipped to the fan, `u = clip(touchdown_icp(icp, T(u)))` with `T`
    /// eq. 7's duration from `swing`, by bisection on the time over the
    /// whole bracket.
    fn one_step_landing(
        &self,
        icp: &Bound<'_, PyAny>,
        swing: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, f64)> {
        let stepper = OneStepStepper::new(self.inner.clone());
        let [x, y] =
            stepper.landing_support(finite_point("icp", icp)?, finite_point("swing", swing)?);
        Ok((x, y))
    }

    /// The conventional stepper's landing (the LIPM simulator's
    /// `conventional` controller): the same fixed point, sought from the
    /// assumed step time `tau_s` [s] (finite, > 0) on the side the mismatch
    /// points to; equal to `one_step_landing` where the fixed point is
    /// unique.
    fn conventional_landing(
        &self,
        icp: &Bound<'_, PyAny>,
        swing: &Bound<'_, PyAny>,
        tau_s: TauArg,
    ) -> PyResult<(f64, f64)> {
        let stepper = ConventionalStepper::new(self.inner.clone(), tau_s.0).map_err(sim_error)?;
        let [x, y] =
            stepper.landing_support(finite_point("icp", icp)?, finite_point("swing", swing)?);
        Ok((x, y))
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        let (r0, r1) = m.step_length_range_m();
        let (t0, t1) = m.step_angle_range_rad();
        format!(
            "Model(omega0={}, foot_radius_m={}, step_length_range_m=({r0}, {r1}), step_angle_range_rad=({t0}, {t1}))",
            m.omega0(),
            m.foot_radius_m()
        )
    }
}
