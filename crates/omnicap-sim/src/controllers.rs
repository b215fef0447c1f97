//! Stepping controllers the simulator runs in its loop: the omnicap
//! controller (either lookup mode) and two baselines.
//!
//! All controllers see the same [`Situation`] (world xy) and answer with a
//! [`Plan`]: stand, or land the swing foot at a point, with the CoP to hold
//! during the step and the double-support time after it. The simulator
//! derives the step duration from eq. 7 for every controller alike (the
//! swing foot cannot move faster).
//!
//! The omnicap controller executes its decision (model.md section 10, E3/E4): the CoP
//! of the chosen CoP choice (`Landing::cop_world`, held for the step; the
//! paper's choice is the support-disk point nearest the ICP) and the
//! decision's T_ds. The baselines plan only a landing point: they use the
//! paper's CoP (nearest disk point) and the double support of the robot
//! model they are given (`Model::double_support_s`, 0 for the paper's
//! model), so on an E2 robot every controller's steps include the same
//! double-support phase.

use std::f64::consts::PI;

use omnicap_control::{Controller, Lookup, Outcome, Situation, WorldVector};
use omnicap_core::{Model, Polar};

use crate::dynamics::cop_in_foot;

/// What a controller wants the swing foot to do.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Plan {
    /// Landing position of the swing foot in world xy, m; `None` = stand.
    pub landing_world: Option<[f64; 2]>,
    /// Steps to capture the controller predicts (counting this one), when it
    /// predicts any.
    pub predicted_steps: Option<u8>,
    /// The CoP to hold during the step, world xy, m (model.md section 10, E1; inside
    /// the support disk). `None`: the paper's CoP, the point of the support
    /// disk nearest the ICP at every instant (which stays the same point
    /// along an undisturbed step).
    pub cop_world: Option<[f64; 2]>,
    /// T_ds: after the touchdown both feet stay down this long, s, with the
    /// CoP at the capsule point nearest the ICP, before the old support foot
    /// lifts (model.md section 10, E2; 0: it lifts at the touchdown).
    pub double_support_s: f64,
}

impl Plan {
    /// Stand still: no step.
    pub const STAND: Plan = Plan {
        landing_world: None,
        predicted_steps: None,
        cop_world: None,
        double_support_s: 0.0,
    };

    /// A step to `landing_world` with the paper's CoP and the double support
    /// of `model` (what the baselines plan).
    pub fn step_to(model: &Model, landing_world: [f64; 2]) -> Plan {
        Plan {
            landing_world: Some(landing_world),
            predicted_steps: None,
            cop_world: None,
            double_support_s: model.double_support_s(),
        }
    }
}

/// A stepping controller the simulator can run in its loop.
///
/// `plan` is called at the control instants the simulator's re-planning rule
/// allows (see [`crate::sim`]); it must be deterministic.
pub trait StepController: Sync {
    /// A short name for reports, e.g. `omnicap-exact`.
    fn name(&self) -> String;
    /// The robot model the controller assumes.
    fn model(&self) -> &Model;
    /// The plan for a situation.
    fn plan(&self, s: &Situation) -> Plan;
}

/// The omnicap fall-avoidance controller (model.md section 7).
#[derive(Debug, Clone)]
pub struct OmnicapStepper {
    controller: Controller,
    name: Option<String>,
}

impl OmnicapStepper {
    /// Wraps a controller.
    pub fn new(controller: Controller) -> Self {
        OmnicapStepper {
            controller,
            name: None,
        }
    }
    /// The same, reporting `name` (default: `omnicap-exact` or
    /// `omnicap-nearest-grid`), e.g. the model it was built on.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }
    /// The wrapped controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }
}

impl StepController for OmnicapStepper {
    fn name(&self) -> String {
        if let Some(name) = &self.name {
            return name.clone();
        }
        match self.controller.options().lookup {
            Lookup::Exact => "omnicap-exact".into(),
            Lookup::NearestGrid => "omnicap-nearest-grid".into(),
        }
    }
    fn model(&self) -> &Model {
        self.controller.problem().model()
    }
    fn plan(&self, s: &Situation) -> Plan {
        let d = self.controller.decide(s);
        match d.outcome {
            Outcome::Balanced => Plan::STAND,
            Outcome::InvalidInput { field } => {
                tracing::warn!(?s, field, "controller rejected the situation; standing");
                Plan::STAND
            }
            Outcome::Step { landing, .. }
            | Outcome::NotCapturable {
                best_effort: landing,
            } => {
                Plan {
                    landing_world: landing.world,
                    predicted_steps: d.steps(),
                    // the paper's choice is the nearest disk point, which
                    // the simulator forms itself (bit for bit the paper's
                    // runs); other choices are held where decided
                    cop_world: if landing.cop_choice == 0 {
                        None
                    } else {
                        landing.cop_world
                    },
                    double_support_s: landing.double_support_s,
                }
            }
        }
    }
}

/// The point of the admissible landing fan (eq. 19, support frame) nearest
/// to `p` (support-frame xy).
pub fn clip_to_fan(model: &Model, p: [f64; 2]) -> [f64; 2] {
    if model.is_admissible(Polar::from_xy(p[0], p[1])) {
        return p;
    }
    model.nearest_admissible(p).to_xy()
}

/// ICP (support frame) after `tau` with the CoP at the nearest point of the
/// support disk (eq. 10 in Cartesian form).
pub fn icp_predicted(model: &Model, icp: [f64; 2], tau: f64) -> [f64; 2] {
    let cop = cop_in_foot(icp, [0.0, 0.0], model.foot());
    crate::dynamics::icp_after(icp, cop, model.omega0(), tau)
}

fn support_frame_parts(model: &Model, s: &Situation) -> ([f64; 2], [f64; 2]) {
    let f = s.frame();
    // relative to the support foot first, then the ICP: world values far
    // from the origin would round the offset away
    let com_offset = s.com_world.offset_from(s.support_world);
    let icp_offset = WorldVector(model.icp_xy(com_offset.0, s.com_vel_world.0));
    (
        f.vector_to_support(icp_offset).0,
        f.point_to_support(s.swing_world).0,
    )
}

/// The conventional capture stepper (Koolen et al., model.md section 8),
/// made consistent with the step it actually takes.
///
/// The conventional analysis assumes every step takes `tau_s`. In the
/// simulator every step takes eq. 7's time for its landing, `T(u) = |u -
/// s| / v_max + dt_min` (`s` the swing foot), so aiming at the ICP `tau_s`
/// ahead overshoots (or undershoots) whenever `T(u) != tau_s`. This stepper
/// aims at the ICP predicted for the touchdown of the step it takes: with
/// the ICP `xi` and the CoP `p` at the support-disk point nearest it,
///
/// ```text
/// c(tau) = p + (xi - p) e^(omega0 tau)          (eq. 10, the ICP at touchdown)
/// u(tau) = clip_F(c(tau))                       (nearest point of the fan, eq. 19)
/// tau*   = T(u(tau*)),   landing u* = u(tau*)   (eq. 7: the step's real time)
/// ```
///
/// `tau_s` is the assumption the search starts from: with `g(tau) =
/// T(u(tau)) - tau`, a step planned for `tau_s` that would take longer
/// (`g(tau_s) > 0`) is sought in `[tau_s, tau_hi]`, one that would be
/// quicker in `[dt_min, tau_s]`, by bisection on the sign of `g` (80
/// halvings). `g(dt_min) >= 0` always (a step takes at least `dt_min`) and
/// `g(tau_hi) < 0` for `tau_hi = dt_min + (|s| + r_f,max) / v_max + 1 ms`
/// (no fan point is farther from the swing foot than `|s| + r_f,max`), so
/// each bracket holds a sign change: the fixed point next to `tau_s` on the
/// side the mismatch points to. The landing therefore equals the ICP at its
/// own touchdown (clipped to the fan), to the bisection's resolution.
///
/// Where `g` has a single root this is the landing of [`OneStepStepper`]
/// too, whatever `tau_s`: made consistent, the constant-step-time stepper
/// becomes the one-step capture-point stepper, and the two differ only
/// where the ICP outruns the swing foot (`|dc/dtau| > v_max`) and `g` has
/// several roots, of which each takes the one its own bracket holds.
#[derive(Debug, Clone)]
pub struct ConventionalStepper {
    model: Model,
    tau_s: f64,
}

impl ConventionalStepper {
    /// A stepper whose search starts at the assumed step time `tau_s` (s,
    /// finite and > 0).
    pub fn new(model: Model, tau_s: f64) -> crate::Result<Self> {
        if !(tau_s.is_finite() && tau_s > 0.0) {
            return Err(crate::SimError::invalid(
                "tau_s",
                format!("must be finite and > 0, got {tau_s}"),
            ));
        }
        Ok(ConventionalStepper { model, tau_s })
    }
    /// The assumed step time the search starts from, s.
    pub fn tau_s(&self) -> f64 {
        self.tau_s
    }

    /// The landing point (support frame) for an ICP and swing foot
    /// (support frame): `u(tau*)` of the type's docs.
    pub fn landing_support(&self, icp: [f64; 2], swing: [f64; 2]) -> [f64; 2] {
        touchdown_fixed_point(&self.model, icp, swing, self.tau_s)
    }
}

impl StepController for ConventionalStepper {
    fn name(&self) -> String {
        format!("conventional-tau{:.2}", self.tau_s)
    }
    fn model(&self) -> &Model {
        &self.model
    }
    fn plan(&self, s: &Situation) -> Plan {
        let (icp, swing) = support_frame_parts(&self.model, s);
        if self.model.foot().contains(icp) {
            return Plan::STAND;
        }
        let u = self.landing_support(icp, swing);
        Plan::step_to(&self.model, s.frame().world_from_support(u))
    }
}

/// A one-step heuristic: step onto the ICP predicted at touchdown with the
/// real step duration of eq. 7 (clipped to the fan). The landing point `u`
/// solves `u = clip(icp(tau(u)))`, found by bisection on tau.
#[derive(Debug, Clone)]
pub struct OneStepStepper {
    model: Model,
}

impl OneStepStepper {
    /// A heuristic for a model.
    pub fn new(model: Model) -> Self {
        OneStepStepper { model }
    }

    /// The landing point (support frame) for an ICP and swing foot (support frame).
    pub fn landing_support(&self, icp: [f64; 2], swing: [f64; 2]) -> [f64; 2] {
        // from the top of the bracket: the whole of [dt_min, tau_hi]
        touchdown_fixed_point(&self.model, icp, swing, f64::INFINITY)
    }
}

/// The landing `u(tau*)` with `tau* = T(u(tau*))` (the steppers' docs): the
/// ICP predicted for the touchdown of the step onto it, clipped to the fan,
/// with `T` eq. 7's duration. The search starts at `tau_start` (clamped to
/// `[dt_min, tau_hi]`) and bisects, 80 halvings, the bracket on the side
/// that `g(tau) = T(u(tau)) - tau` points to: `[tau_start, tau_hi]` when
/// the step would take longer, `[dt_min, tau_start]` when quicker
/// (`g(dt_min) >= 0` and `g(tau_hi) < 0`, so each holds a root).
fn touchdown_fixed_point(m: &Model, icp: [f64; 2], swing: [f64; 2], tau_start: f64) -> [f64; 2] {
    let target = |tau: f64| clip_to_fan(m, icp_predicted(m, icp, tau));
    let excess = |tau: f64| m.step_duration_xy(swing, target(tau)) - tau;
    let (_, r_max) = m.step_length_range_m();
    let dt_min = m.min_step_duration_s();
    // no fan point is farther from the swing foot than |swing| + r_max
    let tau_hi = dt_min + (swing[0].hypot(swing[1]) + r_max) / m.swing_speed_mps() + 1e-3;
    let tau0 = tau_start.clamp(dt_min, tau_hi);
    let g0 = excess(tau0);
    if g0 == 0.0 {
        return target(tau0);
    }
    // the bracket: excess > 0 at lo, <= 0 at hi
    let (mut lo, mut hi) = if g0 > 0.0 {
        (tau0, tau_hi)
    } else {
        if excess(dt_min) <= 0.0 {
            return target(dt_min);
        }
        (dt_min, tau0)
    };
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    target(hi)
}

impl StepController for OneStepStepper {
    fn name(&self) -> String {
        "one-step".into()
    }
    fn model(&self) -> &Model {
        &self.model
    }
    fn plan(&self, s: &Situation) -> Plan {
        let (icp, swing) = support_frame_parts(&self.model, s);
        if self.model.foot().contains(icp) {
            return Plan::STAND;
        }
        let u = self.landing_support(icp, swing);
        Plan::step_to(&self.model, s.frame().world_from_support(u))
    }
}

/// True when a support-frame landing point lies in the admissible fan, with
/// a tolerance of `1e-9` m / rad for points produced by clipping.
pub fn in_fan(model: &Model, u: [f64; 2]) -> bool {
    let p = Polar::from_xy(u[0], u[1]);
    let (r_min, r_max) = model.step_length_range_m();
    let (t_min, t_max) = model.step_angle_range_rad();
    let theta = if p.theta > PI + 1.0 {
        p.theta - 2.0 * PI
    } else {
        p.theta
    };
    let eps = 1e-9;
    p.r >= r_min - eps && p.r <= r_max + eps && theta >= t_min - eps && theta <= t_max + eps
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn model() -> Model {
        omnicap_core::Problem::new(&omnicap_core::Config::nao_paper())
            .unwrap()
            .model()
            .clone()
    }

    #[test]
    fn fan_clipping() {
        let m = model();
        // inside: unchanged
        let p = [0.0, 0.15];
        assert_eq!(clip_to_fan(&m, p), p);
        // too far along +y: radius clamped
        let q = clip_to_fan(&m, [0.0, 0.5]);
        assert!((q[1] - 0.22).abs() < 1e-12 && q[0].abs() < 1e-12);
        // behind (-y): onto an edge ray
        let q = clip_to_fan(&m, [-0.1, -0.1]);
        assert!(in_fan(&m, q));
        let t = q[1].atan2(q[0]);
        assert!((t - 160f64.to_radians()).abs() < 1e-9, "{q:?}");
        // the origin: an edge point at r_min
        let q = clip_to_fan(&m, [0.0, 0.0]);
        assert!((q[0].hypot(q[1]) - 0.09).abs() < 1e-12);
    }

    #[test]
    fn one_step_hits_the_touchdown_icp() {
        let m = model();
        let h = OneStepStepper::new(m.clone());
        let swing = [0.0, 0.1];
        // clipped: u = clip(icp(tau(u)))
        let icp = [0.02, 0.09];
        let u = h.landing_support(icp, swing);
        let tau = m.step_duration_xy(swing, u);
        let icp_td = clip_to_fan(&m, icp_predicted(&m, icp, tau));
        assert!(
            (icp_td[0] - u[0]).hypot(icp_td[1] - u[1]) < 1e-9,
            "{u:?} {icp_td:?}"
        );
        // unclipped: the landing point is the touchdown ICP itself
        let icp = [0.0, 0.075];
        let u = h.landing_support(icp, swing);
        let tau = m.step_duration_xy(swing, u);
        let icp_td = icp_predicted(&m, icp, tau);
        assert!(in_fan(&m, icp_td), "{icp_td:?}");
        assert!(
            (icp_td[0] - u[0]).hypot(icp_td[1] - u[1]) < 1e-9,
            "{u:?} {icp_td:?}"
        );
    }

    /// The conventional stepper aims at the ICP at the touchdown of the step
    /// it takes (eq. 7's duration for its own landing), for every assumed
    /// `tau_s`: unclipped, the landing is that ICP; clipped, its nearest fan
    /// point. Before the fix it aimed at the ICP `tau_s` ahead, 0.32 s,
    /// while the step took about 0.1-0.2 s.
    #[test]
    fn conventional_aims_at_the_icp_of_its_own_touchdown() {
        let m = model();
        let w = m.foot_radius_m();
        let cases = [
            // (icp, swing): unclipped forward, sideways toward the swing
            // foot, behind (clipped to the fan's edge), far (clipped to r_max)
            ([0.0, 0.075], [0.0, 0.1]),
            ([0.05, 0.03], [0.0, 0.1]),
            ([-0.045, -0.024], [0.0, 0.1]),
            ([0.03, 0.12], [0.05, 0.12]),
            ([0.0, 0.2], [0.0, 0.1]),
        ];
        let mut unclipped = 0;
        for tau_s in [0.05, 0.1, 0.32, 0.52, 2.0] {
            let c = ConventionalStepper::new(m.clone(), tau_s).unwrap();
            for (icp, swing) in cases {
                let s = Situation {
                    com_world: [0.0, 0.0].into(),
                    com_vel_world: [icp[0] * m.omega0(), icp[1] * m.omega0()].into(),
                    support_side: omnicap_control::Side::Right,
                    support_world: [0.0, 0.0].into(),
                    swing_world: swing.into(),
                    reference_world: swing.into(),
                };
                let u = c.plan(&s).landing_world.unwrap();
                assert!(in_fan(&m, u), "{u:?}");
                let tau = m.step_duration_xy(swing, u);
                let icp_td = icp_predicted(&m, icp, tau);
                let aim = clip_to_fan(&m, icp_td);
                let miss = (aim[0] - u[0]).hypot(aim[1] - u[1]);
                assert!(miss < 1e-9, "tau_s {tau_s} icp {icp:?}: {u:?} vs {aim:?}");
                if in_fan(&m, icp_td) {
                    unclipped += 1;
                    // the ICP lands on the new foot's centre
                    assert!((icp_td[0] - u[0]).hypot(icp_td[1] - u[1]) < 1e-9);
                }
                // the step is eq. 7's and at least dt_min
                assert!(tau >= m.min_step_duration_s());
                assert!(icp[0].hypot(icp[1]) > w);
            }
        }
        assert!(unclipped >= 10, "{unclipped}");
    }

    /// The conventional stepper is the one-step heuristic where the fixed
    /// point is unique (module docs), and stands with the ICP in the foot.
    #[test]
    fn conventional_matches_one_step_where_the_fixed_point_is_unique() {
        let m = model();
        let c = ConventionalStepper::new(m.clone(), 0.32).unwrap();
        let h = OneStepStepper::new(m.clone());
        for (icp, swing) in [([0.0, 0.075], [0.0, 0.1]), ([0.05, 0.03], [0.0, 0.1])] {
            let a = c.landing_support(icp, swing);
            let b = h.landing_support(icp, swing);
            assert!((a[0] - b[0]).hypot(a[1] - b[1]) < 1e-9, "{a:?} {b:?}");
        }
        let s = Situation {
            com_world: [0.0, 0.0].into(),
            com_vel_world: [0.1, 0.0].into(),
            support_side: omnicap_control::Side::Right,
            support_world: [0.0, 0.0].into(),
            swing_world: [0.0, 0.1].into(),
            reference_world: [0.0, 0.1].into(),
        };
        assert_eq!(c.plan(&s), Plan::STAND);
    }

    /// Far from the origin the ICP offset from the support foot keeps its
    /// precision: it is formed from the CoM's offset, not from world values
    /// whose ulp (1.2e-4 m at 1e12 m) would swallow it.
    #[test]
    fn icp_offset_is_formed_relative_to_the_support_foot() {
        let m = model();
        // offsets that are exact at 1e12 m (multiples of its ulp, 2^-13 m)
        let far = 1e12;
        let s = Situation {
            com_world: [far + 0.0078125, -far].into(),
            com_vel_world: [0.26, -0.14].into(),
            support_side: omnicap_control::Side::Right,
            support_world: [far, -far].into(),
            swing_world: [far, -far + 0.125].into(),
            reference_world: [far, -far + 0.125].into(),
        };
        let (icp, swing) = support_frame_parts(&m, &s);
        let expected = [0.0078125 + 0.26 / m.omega0(), -0.14 / m.omega0()];
        assert!((icp[0] - expected[0]).abs() < 1e-15, "{icp:?}");
        assert!((icp[1] - expected[1]).abs() < 1e-15, "{icp:?}");
        assert_eq!(swing, [0.0, 0.125]);
    }
}
