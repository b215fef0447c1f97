//! The push-recovery simulator: the LIPM of eq. 1 in world xy with a
//! stepping controller in the loop.
//!
//! # The loop
//!
//! Time advances in control periods of `control_period_s` (default 1 ms).
//! At each control instant (every period boundary, and the instant of each
//! touchdown):
//!
//! 1. impulses whose time has come are applied as CoM velocity jumps
//!    (an impulse at time t takes effect at the first control instant >= t);
//! 2. the ICP is measured; farther than `fall_icp_m` from the support foot
//!    centre means the robot fell;
//! 3. the controller is consulted (see *re-planning* below);
//! 4. the plant is integrated exactly to the next control instant with the
//!    CoP held fixed over the interval: during a step, the CoP the plan
//!    asked for ([`crate::Plan::cop_world`], held for the whole step), or,
//!    for the paper's CoP, the point of the support disk nearest the ICP
//!    (which is exact: the ICP moves radially away from the foot, so the
//!    nearest point does not change); standing on one foot, the nearest
//!    disk point; in double support, the point of the capsule nearest the
//!    ICP ([`crate::dynamics::cop_in_capsule`], exact for the same reason).
//!    The CoM follows the closed-form LIPM solution and the ICP eq. 4; the
//!    swing foot follows its cubic. A touchdown or the end of a double
//!    support inside a period splits the period at that time.
//!
//! At touchdown the swing foot becomes the support foot. With the paper's
//! model the old support foot lifts at once (it is the new swing foot, at
//! rest where it stood). When the robot model's P0 is the capsule, or the
//! plan asked for a double support (`T_ds > 0`, model.md section 10, E2), both feet
//! stay down instead:
//!
//! * if the ICP lies in the capsule P0 (`Model::in_zero_step`, the
//!   analysis's test at touchdown), the robot rests in double support with
//!   the CoP on the ICP: it is captured;
//! * otherwise the CoP is held at the capsule point nearest the ICP for
//!   `T_ds`, then the old support foot lifts and the controller is asked
//!   at that lift-off instant ([`PlanReason::LiftOff`]) with the lift-off
//!   ICP, as the analysis's next state has it (`T_ds = 0`: at once).
//!
//! # Re-planning: when a step under way may change
//!
//! * **No step under way** (standing, or the instant of a touchdown): the
//!   controller is asked every control instant. A plan with a landing point
//!   starts a step at once: the swing foot leaves from where it is, at rest,
//!   and takes the duration of eq. 7 (`|swing - landing| / v_max + dt_min`).
//! * **A step under way**: the step is kept, and the controller is not
//!   asked, as long as the measured ICP agrees with the ICP the model
//!   predicted when the step was planned (eq. 4 from that instant with the
//!   CoP at the nearest disk point), to within `replan_tolerance_m`. Only a
//!   disturbance the prediction did not contain (an impulse) breaks that
//!   agreement. Then the controller re-plans **with the elapsed swing time
//!   kept consistent**: it is shown the step as if it had just lifted off,
//!   the swing foot at its lift-off point and the ICP moved back along its
//!   path to the lift-off instant (`cop + (icp - cop) e^{-omega0 t_e}`, the
//!   ICP that the model maps onto the measured one after the elapsed time
//!   `t_e`). Its new step duration `tau'` (eq. 7 from the lift-off point) then
//!   counts from the lift-off: the foot is sent from its current position
//!   and velocity to the new landing point along a cubic that ends at rest
//!   after `max(tau' - t_e, control_period_s)`. A re-plan that says
//!   "stand" cancels the step (the foot stops where it is, lifted).
//!
//! So an undisturbed run takes exactly the steps the controller plans at
//! each touchdown: the simulated ICP at touchdown equals the step map's
//! (model.md section 3) to rounding.
//!
//! # Success: captured means at rest
//!
//! The ICP is *in P0* when it lies inside the support foot (the disk P0:
//! distance to the foot centre < w) with no step under way, or, for a robot
//! model with the capsule P0, inside the capsule of the two feet in double
//! support (the same P0 as the analysis); `capture_time_s` is the instant
//! from which it stayed there.
//!
//! The robot is *at rest* at the end of the run (`SimResult::at_rest`) when,
//! at every control instant of the last [`REST_WINDOW_S`] (0.5 s) of the
//! run, no step was under way, the ICP was in P0 and the CoM speed
//! `|v|` was below [`REST_SPEED_FRACTION`] `sqrt(g z0)` (0.05 sqrt(g z0);
//! 0.0858 m/s for Table I). In the LIPM the CoP then sits on the ICP, which
//! stays put, and the CoM approaches it as `|v(t)| = |v(t_c)| e^{-omega0 (t
//! - t_c)}`, so a captured robot comes to rest about
//! `ln(|v(t_c)| / v_rest) / omega0 + 0.5` s after the capture.
//!
//! The run is **captured** (`SimResult::captured`) when it did not fail
//! (it did not fall, no landing left the admissible fan, it needed at most
//! `max_steps` steps: a controller asking for step `max_steps + 1` fails the
//! run with [`Failure::TooManySteps`]) and it ended at rest. A run not at
//! rest when the time ran out (still stepping, the ICP outside P0, or in
//! P0 with the CoM still moving) fails with [`Failure::NotCapturedInTime`].
//! The same criterion holds for every controller, in [`crate::push_sweep`]
//! and in [`crate::prediction_check`].
//!
//! **How long a run lasts.** Once every impulse has acted, the run stops at
//! the first control instant with no step under way at which the robot has
//! been at rest for the whole window and at least `settle_s` has passed
//! since the capture; until then it is extended, up to `duration_s` (the
//! cap, default 5 s, at most [`MAX_DURATION_S`]). A run that reaches the cap
//! without being at rest is not captured.
//!
//! # Re-planning with a held CoP
//!
//! For a step with a held CoP `c` (E1), the prediction above is eq. 4 with
//! `c`, and the ICP shown to the controller at a re-plan is moved back
//! along that path (`c + (icp - c) e^{-omega0 t_e}`); the new plan's CoP is
//! held for the rest of the step. A mid-step re-plan is the simulator's
//! approximation in either model: the controller plans a whole step from
//! the lift-off, of which only the remainder is executed.

use omnicap_control::{Side, Situation, SupportFrame};
use omnicap_core::{Model, Polar, TouchdownIcp, ZeroStep};

use crate::controllers::{StepController, in_fan};
use crate::dynamics::{Lipm, SwingCubic, cop_in_capsule, cop_in_foot, icp_after};
use crate::{Result, SimError};

pub use crate::outcome::{Failure, PlanReason, PlanRecord, Sample, SimResult};

/// Times closer than this are one instant, s.
const EPS_T: f64 = 1e-12;

/// Shortest control period accepted, s.
pub const MIN_CONTROL_PERIOD_S: f64 = 1e-6;
/// Longest control period accepted, s.
pub const MAX_CONTROL_PERIOD_S: f64 = 0.1;
/// Longest simulated time accepted, s.
pub const MAX_DURATION_S: f64 = 3600.0;
/// Most control periods in one run (`duration_s / control_period_s`).
pub const MAX_CONTROL_PERIODS: f64 = 1e7;
/// The window at the end of a run over which the robot must have been at
/// rest for the run to count as captured, s (module docs, *Success*).
pub const REST_WINDOW_S: f64 = 0.5;
/// The CoM speed below which the robot is at rest, as a fraction of
/// `sqrt(g z0)` (module docs, *Success*).
pub const REST_SPEED_FRACTION: f64 = 0.05;
/// Most samples a recorded trace keeps: longer runs record every k-th
/// control instant (`SimResult::trace_every`), so memory stays bounded
/// (about 17 MB at most).
pub const MAX_TRACE_SAMPLES: usize = 100_000;

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimOptions {
    /// Control period, s (default 0.001).
    pub control_period_s: f64,
    /// Longest simulated time, s (default 5): the cap. A run ends earlier,
    /// once the robot is at rest (module docs, *Success*); one not at rest
    /// by then is not captured.
    pub duration_s: f64,
    /// Most steps allowed (default 10): a controller asking for one more
    /// fails the run ([`Failure::TooManySteps`]).
    pub max_steps: u32,
    /// Least time simulated after capture (with no impulse pending) before
    /// the run stops, s (default 0.3; 0: it stops as soon as the robot is
    /// at rest, [`REST_WINDOW_S`] after the CoM slowed down).
    pub settle_s: f64,
    /// ICP distance from the support foot centre at which the robot has
    /// fallen, m (default 0.5).
    pub fall_icp_m: f64,
    /// Disagreement between measured and predicted ICP that counts as an
    /// unforeseen disturbance and triggers a re-plan, m (default 1e-6).
    pub replan_tolerance_m: f64,
    /// Record a sample at every control instant (for plots).
    pub record: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            control_period_s: 1e-3,
            duration_s: 5.0,
            max_steps: 10,
            settle_s: 0.3,
            fall_icp_m: 0.5,
            replan_tolerance_m: 1e-6,
            record: false,
        }
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SimError::invalid(
            field,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

impl SimOptions {
    /// Checks every field; errors name the field.
    pub fn validate(&self) -> Result<()> {
        positive("sim.control_period_s", self.control_period_s)?;
        positive("sim.duration_s", self.duration_s)?;
        positive("sim.fall_icp_m", self.fall_icp_m)?;
        positive("sim.replan_tolerance_m", self.replan_tolerance_m)?;
        if !(self.settle_s.is_finite() && self.settle_s >= 0.0) {
            return Err(SimError::invalid(
                "sim.settle_s",
                format!("must be finite and >= 0, got {}", self.settle_s),
            ));
        }
        if !(MIN_CONTROL_PERIOD_S..=MAX_CONTROL_PERIOD_S).contains(&self.control_period_s) {
            return Err(SimError::invalid(
                "sim.control_period_s",
                format!(
                    "must lie in [{MIN_CONTROL_PERIOD_S}, {MAX_CONTROL_PERIOD_S}] s, got {}",
                    self.control_period_s
                ),
            ));
        }
        if self.duration_s > MAX_DURATION_S {
            return Err(SimError::invalid(
                "sim.duration_s",
                format!(
                    "must be at most {MAX_DURATION_S} s, got {}",
                    self.duration_s
                ),
            ));
        }
        let periods = self.duration_s / self.control_period_s;
        if periods > MAX_CONTROL_PERIODS {
            return Err(SimError::invalid(
                "sim.duration_s",
                format!(
                    "{} s at sim.control_period_s = {} s is {periods:.3e} control periods, more than {MAX_CONTROL_PERIODS:e}; shorten the run or lengthen the period",
                    self.duration_s, self.control_period_s
                ),
            ));
        }
        Ok(())
    }
}

/// The robot at t = 0, all in world xy (m, m/s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct InitialState {
    /// CoM position, m.
    pub com_world: [f64; 2],
    /// CoM velocity, m/s.
    pub com_vel_world: [f64; 2],
    /// Which foot supports.
    pub support_side: Side,
    /// Support foot centre, m.
    pub support_world: [f64; 2],
    /// Swing foot position (lifted, at rest), m.
    pub swing_world: [f64; 2],
    /// Nominal (reference) foothold of the left foot from the footstep
    /// planner, m: the reference landing point of every left step.
    pub nominal_left: [f64; 2],
    /// Nominal foothold of the right foot, m.
    pub nominal_right: [f64; 2],
}

impl InitialState {
    /// The paper's Fig. 6 posture (model.md section 9): right foot at the
    /// origin, CoM at rest above it, left foot lifted at (0, 0.10) m, which
    /// is also its reference landing point.
    pub fn fig6() -> Self {
        InitialState {
            com_world: [0.0, 0.0],
            com_vel_world: [0.0, 0.0],
            support_side: Side::Right,
            support_world: [0.0, 0.0],
            swing_world: [0.0, 0.10],
            nominal_left: [0.0, 0.10],
            nominal_right: [0.0, 0.0],
        }
    }

    /// The mirror image in the x axis (y -> -y, left <-> right).
    pub fn mirrored(&self) -> Self {
        let m = |p: [f64; 2]| [p[0], -p[1]];
        InitialState {
            com_world: m(self.com_world),
            com_vel_world: m(self.com_vel_world),
            support_side: self.support_side.other(),
            support_world: m(self.support_world),
            swing_world: m(self.swing_world),
            nominal_left: m(self.nominal_right),
            nominal_right: m(self.nominal_left),
        }
    }

    /// The nominal foothold of a foot.
    pub fn nominal(&self, foot: Side) -> [f64; 2] {
        match foot {
            Side::Left => self.nominal_left,
            Side::Right => self.nominal_right,
        }
    }

    /// Checks the posture against the robot: feet closer than two foot
    /// radii overlap (an error); a swing foot farther from the support foot
    /// than the longest step `r_f,max` lies outside every grid state (a
    /// warning, returned). Errors and warnings name the fields.
    pub fn check(&self, model: &Model) -> Result<Vec<String>> {
        self.validate()?;
        // feet nearer than twice the inner radius surely overlap
        let w = model.foot().inner_radius_m();
        let d = dist(self.support_world, self.swing_world);
        if d < 2.0 * w {
            return Err(SimError::invalid(
                "initial.swing_foot_m",
                format!(
                    "the feet overlap: the swing foot is {d:.4} m from the support foot centre, two feet of radius {w} m need at least {:.4} m",
                    2.0 * w
                ),
            ));
        }
        let mut warnings = Vec::new();
        let (_, r_max) = model.step_length_range_m();
        if d > r_max {
            warnings.push(format!(
                "initial.swing_foot_m is {d:.3} m from the support foot, farther than the longest step r_f,max = {r_max} m: no grid state has such a swing foot, the controller decides from outside its table"
            ));
        }
        Ok(warnings)
    }

    fn validate(&self) -> Result<()> {
        let fields = [
            ("initial.com_m", self.com_world),
            ("initial.com_velocity_mps", self.com_vel_world),
            ("initial.support_foot_m", self.support_world),
            ("initial.swing_foot_m", self.swing_world),
            ("nominal.left_m", self.nominal_left),
            ("nominal.right_m", self.nominal_right),
        ];
        for (f, v) in fields {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(SimError::invalid(f, format!("must be finite, got {v:?}")));
            }
        }
        Ok(())
    }
}

/// An impulse: a CoM velocity change at a set time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Impulse {
    /// When it acts, s (>= 0).
    pub time_s: f64,
    /// CoM velocity change, m/s (a force F for a duration d on a mass m
    /// gives F d / m).
    pub delta_velocity_mps: [f64; 2],
}

impl Impulse {
    /// An impulse from a force (N) acting for `duration_s` on `mass_kg`.
    pub fn from_force(time_s: f64, force_n: [f64; 2], duration_s: f64, mass_kg: f64) -> Self {
        Impulse {
            time_s,
            delta_velocity_mps: [
                force_n[0] * duration_s / mass_kg,
                force_n[1] * duration_s / mass_kg,
            ],
        }
    }

    /// The mirror image in the x axis.
    pub fn mirrored(&self) -> Self {
        Impulse {
            time_s: self.time_s,
            delta_velocity_mps: [self.delta_velocity_mps[0], -self.delta_velocity_mps[1]],
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Prediction {
    t0: f64,
    icp0: [f64; 2],
    cop: [f64; 2],
}

#[derive(Debug, Clone, Copy)]
struct ActiveStep {
    lift_time: f64,
    lift_pos: [f64; 2],
    cubic: SwingCubic,
    prediction: Prediction,
    /// The CoP held during the step (`None`: the nearest disk point).
    cop_held: Option<[f64; 2]>,
    /// Double support after its touchdown, s.
    double_support_s: f64,
}

/// Both feet down after a touchdown (model.md section 10, E2).
#[derive(Debug, Clone, Copy)]
struct DoubleSupport {
    /// Its length, s.
    duration_s: f64,
    /// When the old support foot lifts, s; `None` while resting in the
    /// capsule P0 (the clock starts when the ICP leaves it).
    end_s: Option<f64>,
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Runs one simulation.
pub fn simulate(
    ctl: &dyn StepController,
    init: &InitialState,
    impulses: &[Impulse],
    opts: &SimOptions,
) -> Result<SimResult> {
    opts.validate()?;
    for w in init.check(ctl.model())? {
        tracing::debug!("{w}");
    }
    for (i, imp) in impulses.iter().enumerate() {
        if !(imp.time_s.is_finite() && imp.time_s >= 0.0) {
            return Err(SimError::invalid(
                format!("impulse[{i}].time_s"),
                format!("must be finite and >= 0, got {}", imp.time_s),
            ));
        }
        if !imp.delta_velocity_mps.iter().all(|v| v.is_finite()) {
            return Err(SimError::invalid(
                format!("impulse[{i}].delta_velocity_mps"),
                "must be finite",
            ));
        }
    }
    let mut imps = impulses.to_vec();
    imps.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    Ok(Run::new(ctl, init, opts).run(&imps))
}

struct Run<'a> {
    ctl: &'a dyn StepController,
    model: &'a Model,
    init: &'a InitialState,
    opts: &'a SimOptions,
    omega0: f64,
    /// The support foot's shape.
    foot: omnicap_core::FootShape,
    lipm: Lipm,
    support_side: Side,
    support: [f64; 2],
    swing: [f64; 2],
    swing_vel: [f64; 2],
    step: Option<ActiveStep>,
    /// Both feet down (the swing foot is the old support foot, on the ground).
    double: Option<DoubleSupport>,
    /// The model's P0 is the capsule: a touchdown starts a double support.
    capsule: bool,
    res: SimResult,
    /// Control instants seen by `record`.
    instants: usize,
    /// The CoM speed below which the robot is at rest, m/s.
    rest_speed_mps: f64,
    /// Since when every control instant found the robot resting (no step,
    /// the ICP in P0, the CoM slower than `rest_speed_mps`), s.
    resting_since: Option<f64>,
}

/// Decimation of the trace: control instants per kept sample. A run has at
/// most `duration_s / control_period_s` period boundaries plus one
/// touchdown instant per step (and one per re-plan cancellation).
fn trace_every(opts: &SimOptions) -> usize {
    let instants = opts.duration_s / opts.control_period_s + 2.0 * f64::from(opts.max_steps) + 2.0;
    ((instants / MAX_TRACE_SAMPLES as f64).ceil() as usize).max(1)
}

impl<'a> Run<'a> {
    fn new(ctl: &'a dyn StepController, init: &'a InitialState, opts: &'a SimOptions) -> Self {
        let model = ctl.model();
        let lipm = Lipm {
            com: init.com_world,
            vel: init.com_vel_world,
        };
        Run {
            ctl,
            model,
            init,
            opts,
            omega0: model.omega0(),
            foot: *model.foot(),
            lipm,
            support_side: init.support_side,
            support: init.support_world,
            swing: init.swing_world,
            swing_vel: [0.0, 0.0],
            step: None,
            double: None,
            capsule: model.zero_step() == ZeroStep::Capsule,
            res: SimResult {
                controller: ctl.name(),
                captured: false,
                at_rest: false,
                final_com_speed_mps: lipm.vel[0].hypot(lipm.vel[1]),
                failure: None,
                steps: 0,
                support_exchanges_s: Vec::new(),
                landings: Vec::new(),
                landing_feet: Vec::new(),
                step_durations_s: Vec::new(),
                predicted_steps: None,
                plans: Vec::new(),
                replans: 0,
                capture_time_s: None,
                end_time_s: 0.0,
                final_state: lipm,
                final_icp: lipm.icp(model),
                final_support: (init.support_side, init.support_world),
                trace: Vec::new(),
                trace_every: trace_every(opts),
            },
            instants: 0,
            rest_speed_mps: REST_SPEED_FRACTION
                * (model.gravity_mps2() * model.com_height_m()).sqrt(),
            resting_since: None,
        }
    }

    /// Updates the at-rest clock at control instant `t`, after the
    /// controller acted there: resting means no step under way, the ICP in
    /// P0 (`capture_time_s` is set exactly then) and the CoM slower than
    /// `rest_speed_mps`.
    fn update_rest(&mut self, t: f64) {
        let v = self.lipm.vel;
        let resting = self.step.is_none()
            && self.res.capture_time_s.is_some()
            && v[0].hypot(v[1]) < self.rest_speed_mps;
        if !resting {
            self.resting_since = None;
        } else if self.resting_since.is_none() {
            self.resting_since = Some(t);
        }
    }

    /// At rest over the whole window ending at `t`.
    fn at_rest(&self, t: f64) -> bool {
        self.resting_since
            .is_some_and(|s| t - s >= REST_WINDOW_S - EPS_T)
    }

    fn swing_side(&self) -> Side {
        self.support_side.other()
    }

    fn situation(&self, icp: [f64; 2], swing: [f64; 2]) -> Situation {
        let com = self.lipm.com;
        Situation {
            com_world: com.into(),
            com_vel_world: [
                (icp[0] - com[0]) * self.omega0,
                (icp[1] - com[1]) * self.omega0,
            ]
            .into(),
            support_side: self.support_side,
            support_world: self.support.into(),
            swing_world: swing.into(),
            reference_world: self.init.nominal(self.swing_side()).into(),
        }
    }

    fn prediction(&self, t: f64, icp: [f64; 2], cop_held: Option<[f64; 2]>) -> Prediction {
        Prediction {
            t0: t,
            icp0: icp,
            cop: cop_held.unwrap_or_else(|| cop_in_foot(icp, self.support, &self.foot)),
        }
    }

    /// The CoP the plant holds from now to the next control instant (see
    /// the module docs, step 4).
    fn cop_now(&self, icp: [f64; 2]) -> [f64; 2] {
        match (&self.step, &self.double) {
            (
                Some(ActiveStep {
                    cop_held: Some(c), ..
                }),
                _,
            ) => *c,
            (None, Some(_)) => cop_in_capsule(icp, self.swing, self.support, &self.foot),
            _ => cop_in_foot(icp, self.support, &self.foot),
        }
    }

    /// In double support: the ICP lies in the capsule P0 of the model, the
    /// analysis's test at touchdown (`Model::in_zero_step` in the old
    /// support frame, whose origin is the foot still down behind).
    fn in_capsule_p0(&self, icp: [f64; 2]) -> bool {
        let old = SupportFrame {
            origin_world: self.swing,
            side: self.support_side.other(),
        };
        let new = SupportFrame {
            origin_world: self.support,
            side: self.support_side,
        };
        let td = old.support_from_world(icp);
        self.model.in_zero_step(
            new.support_from_world(icp),
            TouchdownIcp::from_polar(Polar::from_xy(td[0], td[1])),
            old.support_from_world(self.support),
        )
    }

    fn record(&mut self, t: f64) {
        if !self.opts.record {
            return;
        }
        let keep = self.instants.is_multiple_of(self.res.trace_every);
        self.instants += 1;
        if !keep || self.res.trace.len() >= MAX_TRACE_SAMPLES {
            return;
        }
        let icp = self.lipm.icp(self.model);
        let cop = self.cop_now(icp);
        let (left, right) = match self.support_side {
            Side::Right => (self.swing, self.support),
            Side::Left => (self.support, self.swing),
        };
        self.res.trace.push(Sample {
            t,
            com: self.lipm.com,
            com_vel: self.lipm.vel,
            icp,
            cop,
            support: self.support_side,
            left,
            right,
        });
    }

    /// The sample of instant `t` was recorded before the controller acted
    /// there: give it the CoP actually held from `t` on.
    fn record_cop(&mut self, t: f64, icp: [f64; 2]) {
        let cop = self.cop_now(icp);
        if let Some(last) = self.res.trace.last_mut().filter(|s| s.t == t) {
            last.cop = cop;
        }
    }

    /// Checks a landing point; returns the step duration from `from` (eq. 7).
    fn check_landing(&mut self, landing: [f64; 2], from: [f64; 2]) -> Option<f64> {
        let frame = omnicap_control::SupportFrame {
            origin_world: self.support,
            side: self.support_side,
        };
        let u = frame.support_from_world(landing);
        if !landing.iter().all(|v| v.is_finite()) || !in_fan(self.model, u) {
            tracing::debug!(?landing, "landing outside the admissible fan");
            self.res.failure = Some(Failure::LeftFan);
            return None;
        }
        let tau = self
            .model
            .step_duration_xy(frame.support_from_world(from), u);
        Some(tau)
    }

    /// Control in double support: rest while the ICP lies in the capsule
    /// P0; otherwise hold the capsule CoP until the double support ends,
    /// then lift the old support foot and plan. Returns false when the run
    /// failed.
    fn control_double(
        &mut self,
        t: f64,
        icp: [f64; 2],
        ds: DoubleSupport,
        at_touchdown: bool,
    ) -> bool {
        if self.capsule && self.in_capsule_p0(icp) {
            self.double = Some(DoubleSupport { end_s: None, ..ds });
            if self.res.capture_time_s.is_none() {
                self.res.capture_time_s = Some(t);
            }
            return true;
        }
        self.res.capture_time_s = None;
        let end = ds.end_s.unwrap_or(t + ds.duration_s);
        if t < end - EPS_T {
            self.double = Some(DoubleSupport {
                end_s: Some(end),
                ..ds
            });
            return true;
        }
        self.double = None;
        let reason = if at_touchdown {
            PlanReason::Touchdown
        } else if ds.duration_s > 0.0 {
            PlanReason::LiftOff
        } else {
            PlanReason::Standing
        };
        self.control_idle(t, icp, reason)
    }

    /// Control with no step under way. Returns false when the run failed.
    fn control_idle(&mut self, t: f64, icp: [f64; 2], reason: PlanReason) -> bool {
        let plan = self.ctl.plan(&self.situation(icp, self.swing));
        let Some(landing) = plan.landing_world else {
            if self
                .foot
                .contains([icp[0] - self.support[0], icp[1] - self.support[1]])
            {
                if self.res.capture_time_s.is_none() {
                    self.res.capture_time_s = Some(t);
                }
            } else {
                self.res.capture_time_s = None;
            }
            return true;
        };
        self.res.capture_time_s = None;
        if self.res.steps >= self.opts.max_steps as usize {
            self.res.failure = Some(Failure::TooManySteps);
            return false;
        }
        let Some(tau) = self.check_landing(landing, self.swing) else {
            return false;
        };
        if self.res.predicted_steps.is_none()
            && !self.res.plans.iter().any(|p| p.landing_world.is_some())
        {
            self.res.predicted_steps = plan.predicted_steps;
        }
        self.res.plans.push(PlanRecord {
            time_s: t,
            reason,
            foot: self.swing_side(),
            nominal_world: self.init.nominal(self.swing_side()),
            landing_world: Some(landing),
            step_duration_s: Some(tau),
            predicted_steps: plan.predicted_steps,
            cop_world: plan.cop_world,
            double_support_s: plan.double_support_s,
        });
        self.step = Some(ActiveStep {
            lift_time: t,
            lift_pos: self.swing,
            cubic: SwingCubic {
                t0: t,
                duration: tau,
                from: self.swing,
                from_vel: [0.0, 0.0],
                to: landing,
            },
            prediction: self.prediction(t, icp, plan.cop_world),
            cop_held: plan.cop_world,
            double_support_s: plan.double_support_s,
        });
        true
    }

    /// Control during a step. Returns false when the run failed.
    fn control_swing(&mut self, t: f64, icp: [f64; 2], st: ActiveStep) -> bool {
        let p = st.prediction;
        let predicted = icp_after(p.icp0, p.cop, self.omega0, t - p.t0);
        if dist(icp, predicted) <= self.opts.replan_tolerance_m {
            return true;
        }
        self.res.replans += 1;
        let elapsed = t - st.lift_time;
        let icp_virtual = match st.cop_held {
            Some(cop) => icp_after(icp, cop, self.omega0, -elapsed),
            // outside the foot: back along the ray from the nearest CoP
            None => match cop_in_foot(icp, self.support, &self.foot) {
                cop if cop == icp => icp,
                cop => icp_after(icp, cop, self.omega0, -elapsed),
            },
        };
        let plan = self.ctl.plan(&self.situation(icp_virtual, st.lift_pos));
        tracing::debug!(
            t,
            ?icp,
            ?predicted,
            ?plan,
            "disturbance during a step: re-plan"
        );
        let Some(landing) = plan.landing_world else {
            self.res.plans.push(PlanRecord {
                time_s: t,
                reason: PlanReason::Disturbance,
                foot: self.swing_side(),
                nominal_world: self.init.nominal(self.swing_side()),
                landing_world: None,
                step_duration_s: None,
                predicted_steps: plan.predicted_steps,
                cop_world: None,
                double_support_s: 0.0,
            });
            self.step = None;
            self.swing_vel = [0.0, 0.0];
            return true;
        };
        let Some(tau) = self.check_landing(landing, st.lift_pos) else {
            return false;
        };
        let remaining = (tau - elapsed).max(self.opts.control_period_s);
        self.res.plans.push(PlanRecord {
            time_s: t,
            reason: PlanReason::Disturbance,
            foot: self.swing_side(),
            nominal_world: self.init.nominal(self.swing_side()),
            landing_world: Some(landing),
            step_duration_s: Some(elapsed + remaining),
            predicted_steps: plan.predicted_steps,
            cop_world: plan.cop_world,
            double_support_s: plan.double_support_s,
        });
        self.step = Some(ActiveStep {
            lift_time: st.lift_time,
            lift_pos: st.lift_pos,
            cubic: SwingCubic {
                t0: t,
                duration: remaining,
                from: self.swing,
                from_vel: self.swing_vel,
                to: landing,
            },
            prediction: self.prediction(t, icp, plan.cop_world),
            cop_held: plan.cop_world,
            double_support_s: plan.double_support_s,
        });
        true
    }

    fn run(mut self, imps: &[Impulse]) -> SimResult {
        let h = self.opts.control_period_s;
        let mut t = 0.0f64;
        let mut k: u64 = 0;
        let mut next_imp = 0usize;
        let mut at_touchdown = false;
        self.record(t);
        loop {
            while let Some(imp) = imps.get(next_imp).filter(|i| i.time_s <= t + EPS_T) {
                self.lipm.vel[0] += imp.delta_velocity_mps[0];
                self.lipm.vel[1] += imp.delta_velocity_mps[1];
                next_imp += 1;
            }
            let icp = self.lipm.icp(self.model);
            if dist(icp, self.support) > self.opts.fall_icp_m {
                self.res.failure = Some(Failure::Fell);
                break;
            }
            let ok = match (self.step, self.double) {
                (Some(st), _) => self.control_swing(t, icp, st),
                (None, Some(ds)) => self.control_double(t, icp, ds, at_touchdown),
                (None, None) if at_touchdown => self.control_idle(t, icp, PlanReason::Touchdown),
                (None, None) => self.control_idle(t, icp, PlanReason::Standing),
            };
            at_touchdown = false;
            self.record_cop(t, icp);
            if !ok {
                break;
            }
            self.update_rest(t);
            if self.step.is_none()
                && next_imp == imps.len()
                && self
                    .res
                    .capture_time_s
                    .is_some_and(|c| t - c >= self.opts.settle_s - EPS_T)
                && self.at_rest(t)
            {
                break;
            }
            if t >= self.opts.duration_s - EPS_T {
                break;
            }
            // Integrate to the next control instant.
            let t_b = (k + 1) as f64 * h;
            let touchdown = self
                .step
                .map(|s| s.cubic.t_end())
                .filter(|&te| te <= t_b + EPS_T);
            let lift_off = self
                .double
                .and_then(|d| d.end_s)
                .filter(|&te| te <= t_b + EPS_T);
            let t_end = match touchdown.or(lift_off) {
                Some(te) if te < t_b - EPS_T => te.max(t),
                _ => t_b,
            };
            let cop = self.cop_now(icp);
            self.lipm = self.lipm.advance(cop, self.omega0, t_end - t);
            if let Some(st) = &self.step {
                self.swing = st.cubic.position(t_end);
                self.swing_vel = st.cubic.velocity(t_end);
            }
            if touchdown.is_some()
                && let Some(st) = self.step.take()
            {
                let landing = st.cubic.to;
                self.swing = self.support;
                self.swing_vel = [0.0, 0.0];
                self.support = landing;
                self.support_side = self.support_side.other();
                self.res.steps += 1;
                self.res.support_exchanges_s.push(t_end);
                self.res.landings.push(landing);
                self.res.landing_feet.push(self.support_side);
                self.res.step_durations_s.push(t_end - st.lift_time);
                if self.capsule || st.double_support_s > 0.0 {
                    self.double = Some(DoubleSupport {
                        duration_s: st.double_support_s,
                        end_s: None,
                    });
                }
                at_touchdown = true;
            }
            if t_end >= t_b - EPS_T {
                k += 1;
                t = t_b;
            } else {
                t = t_end;
            }
            self.record(t);
        }
        let icp = self.lipm.icp(self.model);
        self.res.end_time_s = t;
        self.res.final_state = self.lipm;
        self.res.final_icp = icp;
        self.res.final_support = (self.support_side, self.support);
        self.res.final_com_speed_mps = self.lipm.vel[0].hypot(self.lipm.vel[1]);
        self.res.at_rest = self.res.failure.is_none() && self.at_rest(t);
        if self.res.failure.is_none()
            && (self.step.is_some() || self.res.capture_time_s.is_none() || !self.res.at_rest)
        {
            self.res.failure = Some(Failure::NotCapturedInTime);
        }
        if self.res.failure.is_some() {
            self.res.capture_time_s = None;
        }
        self.res.captured = self.res.failure.is_none();
        self.res
    }
}
