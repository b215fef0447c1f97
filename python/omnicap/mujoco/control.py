"""The 1 kHz whole-body stepping controller of the multibody humanoid.

Each control tick (``Walker.tick``):

1. measure the CoM c and its velocity (``subtree_com``/``subtree_linvel`` of
   the root), the ICP xi = c + c_dot / omega0 (eq. 2, omega0 = sqrt(g / z0)),
   and the sole poses;
2. plan (``Planner``: omnicap's ``Controller.decide`` or a baseline) when the
   ICP leaves the support foot S (``SupportShape``: the configuration's foot,
   the sole rectangle |x| < L/2, |y| < W/2 about the sole's centre with
   ``[robot.sole]``, else the disk |xi - s| < w), and re-plan during a step only
   when the measured ICP leaves the prediction
   xi(t) = p + (xi_0 - p) exp(omega0 (t - t_0)) by more than ``replan_tol_m``
   (p: the CoP, the point of S nearest the ICP, eqs. 10-11; in 2-D for a
   sole, docs/model.md section 11). A
   re-plan keeps the elapsed swing time t_e, as omnicap's LIPM simulator does:
   the planner sees the lift-off (swing sole at its lift-off point, ICP
   p + (xi - p) e^(-omega0 t_e)); its duration tau' counts from the lift-off;
3. swing foot on a cubic in xy (a Hermite segment from the current target and
   velocity to the landing u, at rest after tau' - t_e; the paper's
   x_0 + (u - x_0)(3 s^2 - 2 s^3) without re-plans), with a lift
   z(S) = h 16 S^2 (1 - S)^2 - d S^4 over the step's phase S = (t - t_lift) / tau'
   that ends ``land_depth_m`` below the floor, so that the sole lands at the
   decided time; support exchange at the first sole-floor contact with S > 0.5;
4. joint targets by damped-least-squares IK (``Robot.leg_ik``): stance leg
   for an upright torso at the measured torso xy and the standing hip height
   (CoM height and attitude held, the horizontal CoM left to the pendulum
   dynamics), swing leg for the measured torso pose moved on by its velocity
   over ``torso_lead_s`` (the servos' lag), blended from S = ``blend_from``
   into the stance leg's torso pose so that the exchange makes no jump in
   the joint targets;
5. balance layer, single support: the stance ankle (pitch, roll) servos get
   the target q + dq_flat + tau / kp (dq_flat: the rotation that makes the
   sole flat, so a sole landed on an edge is flattened), which exerts the
   torque tau putting the CoP at p*: tau_j = -((p* - a) x F) . axis_j with
   F = (m omega0^2 (c - p), m g) and a the ankle. p is the decided CoP: the
   point of S nearest the ICP while the ICP is outside S (the model's CoP;
   with the extended model E1 the decision's CoP c held for the step,
   c + (1 + k_icp / omega0) (xi - xi_pred)), else the ICP feedback
   p = xi + k_xi / omega0 (xi - s), clipped to S: with the sole model
   anywhere on the sole's rectangle. The real sole's
   measured CoP p_m (the contact forces' centre) is fed back:
   p* = p + e, e_dot = k_cop (p - p_m) (|e| <= 2 cm), p* clipped to the sole's
   rectangle, so that the CoP the ground delivers is the decided one
   despite the model's force and the servos' lag;
6. after a touchdown: no further step once the ICP is in the configuration's
   P0 (model.md section 4; ``zero_step = "disk"``: inside the new support
   foot; ``"capsule"``: inside the hull of both feet), and from then
   on while it stays in that hull. The CoP
   p = xi + k_xi / omega0 (xi - m) (m: the new support's centre for "disk",
   the soles' midpoint for "capsule", or ``ds_ref``), clipped to the hull,
   is split over the soles by their measured normal forces lambda_i:
   p_i = s_i + (p - sum lambda_i s_i). A weight-distribution layer makes the
   load split follow p (foot-force difference control, as position-controlled
   humanoids use): the commanded split lambda_o = the position of p along the
   segment from the support sole to the other, and the legs' length
   difference dz (support sole target dz/2 lower, the other's dz/2 higher)
   dz_dot = k_fdc ((1 - 2 lambda_o) F - (F_s - F_o)) - dz / T_leak, with F the
   measured total, F_s, F_o the soles' measured loads. Once the CoM is slower
   than ``settle_speed_mps`` both legs hold the torso (as ``stand`` does) and
   the CoM is moved to m by an integrator. The hip is lowered where a
   grounded sole is out of reach at the standing height, for the other sole
   only down to ``min_hip_frac`` of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Protocol

import mujoco
import numpy as np

from .robot import UPRIGHT, Robot, cross3
from .support import SupportShape, segment_fraction

OTHER = {"left": "right", "right": "left"}


@dataclass
class Plan:
    landing: Optional[np.ndarray]  # world xy [m]; None: stand
    tau_s: float
    predicted_steps: Optional[int]
    # the CoP to hold during the step, world xy [m] (extended model E1); None:
    # the balance layer's own rule (the paper's point, the support foot's
    # nearest the ICP, while the ICP is outside the foot)
    cop: Optional[np.ndarray] = None
    # T_ds: both soles stay down this long after the touchdown (extended model E2) [s]
    double_support_s: float = 0.0


class Planner(Protocol):
    name: str

    def plan(self, com, com_vel, support: str, support_pos, swing, reference) -> Plan: ...


@dataclass
class Swing:
    """A step under way: the swing sole's current xy segment (a cubic Hermite from
    ``start`` with velocity ``v0`` to ``landing`` at rest, over ``tau_s`` from
    ``t0_s``), its lift-off (time, height, the step duration from lift-off) and
    the ICP prediction made at the latest (re)plan."""

    t0_s: float
    start: np.ndarray  # sole xyz at the segment's start [m]
    landing: np.ndarray  # xy [m]
    tau_s: float  # segment duration [s]
    icp0: np.ndarray  # ICP at the (re)plan, xy
    cop: np.ndarray  # CoP assumed by the prediction, xy
    com0: Optional[np.ndarray] = None  # CoM xy at the (re)plan [m]
    vel0: Optional[np.ndarray] = None  # CoM xy velocity at the (re)plan [m/s]
    v0: Optional[np.ndarray] = None  # sole xy velocity at the segment's start [m/s]; None: at rest
    t_lift_s: Optional[float] = None  # lift-off time; None: t0_s
    tau_total_s: Optional[float] = None  # step duration from lift-off; None: tau_s
    z_lift_m: Optional[float] = None  # sole height at lift-off; None: start[2]
    lift_xy_m: Optional[np.ndarray] = None  # sole xy at lift-off; None: start[:2]
    held: bool = False  # ``cop`` is the decided one (E1), held until the touchdown
    double_support_s: float = 0.0  # T_ds after this step's touchdown [s]

    def __post_init__(self) -> None:
        if self.v0 is None:
            self.v0 = np.zeros(2)
        if self.t_lift_s is None:
            self.t_lift_s = self.t0_s
        if self.tau_total_s is None:
            self.tau_total_s = self.tau_s
        if self.z_lift_m is None:
            self.z_lift_m = float(self.start[2])
        if self.lift_xy_m is None:
            self.lift_xy_m = np.array(self.start[:2], dtype=float)

    def phase(self, t: float) -> float:
        """Elapsed fraction of the step since lift-off (not clipped)."""
        return (t - self.t_lift_s) / self.tau_total_s

    def xy(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Sole xy target and its velocity at t: with s = (t - t0) / T,
        x(s) = (2s^3 - 3s^2 + 1) x0 + (s^3 - 2s^2 + s) T v0 + (3s^2 - 2s^3) u."""
        T = self.tau_s
        s = min(max((t - self.t0_s) / T, 0.0), 1.0)
        x0, u, v0 = self.start[:2], self.landing, self.v0
        pos = (2 * s**3 - 3 * s**2 + 1) * x0 + (s**3 - 2 * s**2 + s) * T * v0 + (3 * s**2 - 2 * s**3) * u
        if s >= 1.0:
            return pos, np.zeros(2)
        vel = ((6 * s**2 - 6 * s) * x0 + (3 * s**2 - 4 * s + 1) * T * v0 + (6 * s - 6 * s**2) * u) / T
        return pos, vel


@dataclass
class Record:
    support_exchanges_s: list = field(default_factory=list)
    landings: list = field(default_factory=list)
    plans: int = 0
    replans: int = 0
    predicted_steps: Optional[int] = None
    first_plan_steps: Optional[int] = None
    captured_at_s: Optional[float] = None
    lift_offs_s: list = field(default_factory=list)  # each step's lift-off (not its re-plans)
    held_cops: list = field(default_factory=list)  # per (re)plan with a decided CoP (E1): world xy
    step_limit: bool = False  # a step was needed after ``max_steps``: the run failed


class Walker:
    """Stepping controller for a ``Robot`` and an omnicap configuration."""

    def __init__(
        self,
        robot: Robot,
        config,
        planner: Optional[Planner],
        hip_height_m: float,
        lift_m: float = 0.025,
        lead_s: float = 0.0,  # swing target previewed this far ahead [s]
        replan_tol_m: float = 0.03,
        k_icp: float = 4.0,
        nominal: Optional[dict] = None,
        max_steps: int = 10,
    ) -> None:
        self.r = robot
        rb = config.robot
        # each foot's support region: the disk of radius w or the sole rectangle
        # (``[robot.sole]``), as the configuration's model has it
        self.foot = SupportShape(config.model())
        self.w = self.foot.w
        self.omega = math.sqrt(rb.gravity_mps2 / rb.com_height_m)
        self.g = rb.gravity_mps2
        self.planner = planner
        self.zero_step = str(config.analysis.zero_step)
        self.ds_captured = False  # double support: the ICP entered P0 since the touchdown
        self.ds_until_s: Optional[float] = None  # E2: both soles stay down until then
        self.ds_hold = False  # E2: in that double-support phase at this tick
        self.t_s = 0.0  # the time of the tick under way [s]
        self.hip_height_m = hip_height_m
        self.lift_m = lift_m
        self.lead_s = lead_s
        self.replan_tol_m = replan_tol_m
        self.k_icp = k_icp
        self.nominal = nominal or {"left": np.array([0.0, robot.desc.stance_width_m]), "right": np.array([0.0, 0.0])}
        # the control period [s]: the integrators below step by it
        self.dt_s = robot.control_dt_s
        # IK iterations per tick: one per millisecond of the control period
        self.ik_iters = max(1, int(round(self.dt_s / 0.001)))
        self.max_steps = max_steps
        # the IK's seed: the standing pose's legs (or the crouch, with the axis signs)
        self.q = {s: np.array(robot.desc.ik_seed[s], dtype=float) for s in robot.legs}
        self.support = "right"
        self.support_pos = np.zeros(2)
        self.double = False  # both feet on the floor, held by position
        self.hold: Optional[np.ndarray] = None  # swing sole held at this xyz
        self.swing: Optional[Swing] = None
        self.torso_hold: Optional[np.ndarray] = None  # double support: torso xy target
        self.rec = Record()
        self.icp_ref: Optional[np.ndarray] = None
        # integral corrections against servo sag: torso attitude (roll, pitch) [rad]
        # and, in double support, the CoM position held [m]
        self.lean = np.zeros(2)
        self.com_ref: Optional[np.ndarray] = None
        self.k_lean = 5.0
        self.k_com = 1.0
        self.c_z = 0.02  # [s]
        self.settle_speed_mps = 0.05
        self.steps = 0
        self.replan_until = 0.6  # re-plans only before this fraction of the step
        self.torso_lead_s = 0.03  # swing IK: torso pose predicted this far ahead [s]
        self.land_depth_m = 0.002  # the lift profile ends this far below the floor [m]
        self.blend_from = 0.6  # swing IK torso pose blends into the stance one from this phase
        # the attitude too, unless the servos are soft (``desc.gravity_feedforward``):
        # there the torso tilts under the swing by more than the blend may assume away
        # (a degree is a centimetre at the sole of a 0.6 m leg)
        self.blend_attitude = not robot.desc.gravity_feedforward
        self.min_hip_frac = 0.95  # the other sole lowers the hip at most to this fraction
        # double support, weight distribution (foot-force difference control):
        # dz_dot = k_fdc (dF_ref - dF) - dz / fdc_leak_s, dF = F_support - F_other
        # the point where double support holds the ICP (world xy); None: P0's rule
        # (the new support's centre for "disk", the soles' midpoint for "capsule")
        self.ds_ref: Optional[np.ndarray] = None
        self.fdc_dz_m = 0.0  # support leg lengthened by dz/2, the other shortened by dz/2 [m]
        # [m / (N s)]: 0.01 for the 2.5 kg in-house humanoid, scaled by 2.5 kg / m so
        # that the loop's gain on the load fraction is the same on any robot
        self.k_fdc = 0.01 * round(2.5 / robot.mass_kg, 6)
        self.ff_lam_o = 0.5  # the commanded load fraction on the other sole (feedforward)
        self.fdc_leak_s = 1.0  # [s]
        self.fdc_max_m = 0.02  # |dz| at most [m]
        self.fdc_active = False  # this tick's double support controls the load split
        # static torque feedforward on the leg servos where the model's
        # servos sag under the load (``desc.gravity_feedforward``)
        self.gravity_ff = bool(robot.desc.gravity_feedforward)
        self._jff = np.zeros((3, robot.model.nv))
        self._q_prev: dict = {}  # the previous tick's IK targets (the velocity feedforward)
        self._mvec = np.zeros(robot.model.nv)
        self._mres = np.zeros(robot.model.nv)
        # single support: integral feedback of the measured CoP
        self.cop_int = np.zeros(2)  # [m]
        self.k_cop = 20.0  # [1/s]
        self.cop_int_max_m = 0.02

    # -- set-up ------------------------------------------------------------
    def pose(self, torso_xy, feet: dict[str, np.ndarray]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Joint angles for an upright torso at (torso_xy, hip height) and soles at ``feet``."""
        tp = np.array([torso_xy[0], torso_xy[1], self.hip_height_m])
        out = {}
        for s, f in feet.items():
            q, _ = self.r.leg_ik(s, tp, UPRIGHT, f, 0.0, self.q[s], iters=30)
            self.q[s] = q
            out[s] = q
        return tp, out

    def balanced_pose(self, com_xy, feet) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Torso position and legs putting the whole-body CoM above ``com_xy``."""
        txy = np.array(com_xy, dtype=float)
        for _ in range(8):
            tp, qs = self.pose(txy, feet)
            self.q.update(qs)
            c = self.r.com_of_pose(tp, UPRIGHT, qs)
            txy = txy + (np.asarray(com_xy) - c[:2])
        return self.pose(txy, feet)

    def place(self, com_xy, feet, support: str, double: bool) -> None:
        """Puts the robot at rest in a balanced pose; the support sole on the floor.
        ``double``: both soles down, held by position (``stand``), or, for a robot
        whose ankle servos cannot hold it alone (``desc.passive_stand_ok`` false),
        by the balance layer driving the ICP to the soles' midpoint."""
        tp, qs = self.balanced_pose(com_xy, feet)
        self.q.update(qs)
        d = self.r.data
        d.qpos[:] = self.r.standing_qpos
        d.qvel[:] = 0.0
        d.qpos[self.r.root_qpos : self.r.root_qpos + 3] = tp
        d.qpos[self.r.root_qpos + 3 : self.r.root_qpos + 7] = UPRIGHT
        for s, q in qs.items():
            d.qpos[self.r.legs[s].qpos] = q
        mujoco.mj_forward(self.r.model, d)
        d.ctrl[:] = d.qpos[self.r.act_qpos]
        self.support = support
        self.support_pos = np.array(feet[support][:2])
        self.double = double
        self.torso_hold = tp[:2].copy() if double else None
        self.other_pos = np.array(feet[OTHER[support]][:2], dtype=float) if double else None
        self.com_ref = np.array(com_xy, dtype=float) if double else None
        self.hold = None if double else np.array(feet[OTHER[support]], dtype=float)
        if double and not self.r.desc.passive_stand_ok:
            self.torso_hold = None
            self.com_ref = None
            self.ds_captured = True
            self.ds_ref = 0.5 * (self.support_pos + self.other_pos)

    # -- helpers -----------------------------------------------------------
    def _cop(self, icp: np.ndarray) -> np.ndarray:
        sw = self.swing
        if sw is not None and sw.held:
            # E1: the decided CoP c (inside the support foot), held for the step,
            # with the ICP's deviation from its prediction c + (icp0 - c) e^(omega0 t)
            # fed back, c + (1 + k_icp / omega0) (icp - pred), so that the deviation
            # decays as e^(-k_icp t); clipped to the foot
            pred = sw.cop + (sw.icp0 - sw.cop) * math.exp(self.omega * (self.t_s - sw.t0_s))
            p = sw.cop + (1.0 + self.k_icp / self.omega) * (icp - pred)
            return self.foot.nearest(p, self.support_pos)
        return self._feedback_cop(icp)

    def _feedback_cop(self, icp: np.ndarray) -> np.ndarray:
        """The CoP of the balance layer's own rule (no decided CoP held)."""
        if self.ds_hold and self.other_pos is not None:
            # E2: the point of the two soles' hull nearest the ICP (the capsule of
            # two disks)
            return self.foot.hull_nearest(icp, self.support_pos, self.other_pos)
        if self.icp_ref is not None and self.other_pos is not None:
            # double support: ICP feedback towards icp_ref, CoP in the hull of both feet
            p = icp + self.k_icp / self.omega * (icp - self.icp_ref)
            return self.foot.hull_nearest(p, self.support_pos, self.other_pos)
        if not self.foot.contains(icp, self.support_pos):
            # the ICP outside the support foot: the foot's point nearest it
            return self.foot.nearest(icp, self.support_pos)
        # inside: ICP feedback towards the sole's centre, clipped to the foot
        rel = icp - self.support_pos
        return self.foot.nearest(self.support_pos + rel + self.k_icp / self.omega * rel, self.support_pos)

    def _swing_target(self, t: float) -> np.ndarray:
        sw = self.swing
        assert sw is not None
        xy, _ = sw.xy(t)
        S = min(max(sw.phase(t), 0.0), 1.0)
        b = 3 * S * S - 2 * S**3
        z = sw.z_lift_m * (1 - b) + self.lift_m * 16 * S * S * (1 - S) ** 2 - self.land_depth_m * S**4
        late = t - sw.t_lift_s - sw.tau_total_s
        if late > 0:  # late: keep pressing down
            z -= 0.02 * late / 0.05
        return np.array([xy[0], xy[1], z])

    def _plan(self, t: float, com, vel, icp) -> None:
        if self.planner is None:
            return
        if self.steps >= self.max_steps:
            # the step limit: another step is needed and refused (a failure)
            self.rec.step_limit = True
            return
        sw_side = OTHER[self.support]
        swing_xyz = self.r.sole_pos(sw_side)
        p = self.planner.plan(com[:2], vel[:2], self.support, self.support_pos, swing_xyz[:2], self.nominal[sw_side])
        self.rec.plans += 1
        if self.rec.first_plan_steps is None:
            self.rec.first_plan_steps = p.predicted_steps
        self.rec.predicted_steps = p.predicted_steps
        if p.landing is None:
            return
        held = p.cop is not None
        cop = np.asarray(p.cop, dtype=float) if held else self._cop(icp)
        if held:
            self.rec.held_cops.append([float(cop[0]), float(cop[1])])
        self.rec.lift_offs_s.append(t)
        self.swing = Swing(
            t, swing_xyz, np.asarray(p.landing, dtype=float), p.tau_s, icp.copy(), cop, com[:2].copy(), vel[:2].copy(),
            held=held, double_support_s=p.double_support_s,
        )
        self.other_pos = None
        self.double = False
        self.hold = None

    def _replan(self, t: float, com, vel, icp) -> None:
        """Re-plan a step under way with its elapsed time kept consistent (as
        omnicap's LIPM simulator does): the planner sees the step as if it had
        just lifted off, the swing sole at its lift-off point and the ICP moved
        back along its path to the lift-off, cop + (icp - cop) e^(-omega0 t_e);
        its step duration tau' counts from the lift-off, and the sole goes from
        its current target and velocity to the new landing in max(tau' - t_e, 1 ms)."""
        sw = self.swing
        assert sw is not None
        self.rec.replans += 1
        self.rec.plans += 1
        t_e = t - sw.t_lift_s
        cop = self._cop(icp)
        icp_lo = cop + (icp - cop) * math.exp(-self.omega * t_e)
        p = self.planner.plan(icp_lo, np.zeros(2), self.support, self.support_pos, sw.lift_xy_m, self.nominal[OTHER[self.support]])
        self.rec.predicted_steps = p.predicted_steps
        pos, v = sw.xy(t)
        z = self._swing_target(t)[2]
        if p.landing is None:  # stand: the foot stops where it is, lifted
            self.swing = None
            self.hold = np.array([pos[0], pos[1], z])
            return
        remaining = max(p.tau_s - t_e, 0.001)
        held = p.cop is not None
        if held:
            cop = np.asarray(p.cop, dtype=float)
            self.rec.held_cops.append([float(cop[0]), float(cop[1])])
        elif sw.held:
            cop = self._feedback_cop(icp)
        self.swing = Swing(
            t, np.array([pos[0], pos[1], z]), np.asarray(p.landing, dtype=float), remaining, icp.copy(), cop, com[:2].copy(), vel[:2].copy(),
            v0=v, t_lift_s=sw.t_lift_s, tau_total_s=t_e + remaining, z_lift_m=sw.z_lift_m, lift_xy_m=sw.lift_xy_m,
            held=held, double_support_s=p.double_support_s,
        )

    # -- the control tick ----------------------------------------------------
    def tick(self, t: float) -> None:
        self.t_s = t
        r, d = self.r, self.r.data
        com = r.com()
        vel = r.com_vel()
        icp = com[:2] + vel[:2] / self.omega
        # this tick's measurement, for the caller (CoM [m], its velocity [m/s], ICP xy [m])
        self.last_com, self.last_vel, self.last_icp = com, vel, icp

        if self.swing is not None:
            sw = self.swing
            s = sw.phase(t)
            sw_side = OTHER[self.support]
            if s > 0.5 and r.foot_on_floor(sw_side):
                # support exchange at touchdown
                self.rec.support_exchanges_s.append(t)
                landed = r.sole_pos(sw_side)[:2]
                self.rec.landings.append([float(landed[0]), float(landed[1])])
                self.steps += 1
                self.other_pos = self.support_pos.copy()  # the old support stays put
                self.support = sw_side
                self.cop_int = np.zeros(2)
                self.ds_captured = False
                self.support_pos = landed
                self.ds_until_s = t + sw.double_support_s if sw.double_support_s > 0 else None
                self.swing = None
                self.double = True
                self.torso_hold = None
                self.com_ref = None
            elif s < self.replan_until and self.planner is not None:
                pred = sw.cop + (sw.icp0 - sw.cop) * math.exp(self.omega * (t - sw.t0_s))
                if float(np.hypot(*(icp - pred))) > self.replan_tol_m:
                    self._replan(t, com, vel, icp)
        self.icp_ref = None
        if self.swing is None and self.double and self.torso_hold is None:
            # both soles down after a step: while the double-support hull (the
            # capsule of model.md section 4) holds the ICP, no step; the balance
            # layer drives the ICP to the midpoint between the soles
            a = self.support_pos
            b = self.other_pos if self.other_pos is not None else r.sole_pos(OTHER[self.support])[:2]
            ab = b - a
            # P0 as the configuration's analysis has it (model.md section 4,
            # docs/model.md section 11 for a sole): "disk", the ICP inside the new
            # support foot; "capsule", inside the hull of both feet, at the touchdown; once inside, both soles hold it in their hull
            disk = self.zero_step == "disk" and not self.ds_captured
            if self.foot.contains(icp, a) if disk else self.foot.hull_contains(icp, a, b):
                self.ds_captured = True
                # the ICP is held where P0 caught it: the new support's centre
                # ("disk"), or the midpoint between the soles ("capsule")
                self.icp_ref = a.copy() if self.zero_step == "disk" else a + 0.5 * ab
                if self.ds_ref is not None:
                    self.icp_ref = np.array(self.ds_ref, dtype=float)
                if self.rec.captured_at_s is None:
                    self.rec.captured_at_s = t
                if self.r.desc.passive_stand_ok and float(np.hypot(*vel[:2])) < self.settle_speed_mps:
                    # come to rest: stand on both soles as `stand` does, the torso
                    # servoed where it is and the CoM moved slowly to the midpoint
                    self.torso_hold = r.torso_pos()[:2]
                    self.com_ref = self.icp_ref.copy()
                    self.icp_ref = None
        # E2: after a touchdown both soles stay down for T_ds, the CoP at the
        # capsule point nearest the ICP, unless P0 caught the ICP before
        self.ds_hold = self.swing is None and self.ds_until_s is not None and t < self.ds_until_s and self.icp_ref is None and self.torso_hold is None
        if self.swing is None and not self.foot.contains(icp, self.support_pos) and self.torso_hold is None and self.icp_ref is None and not self.ds_hold:
            self._plan(t, com, vel, icp)

        cop = self._cop(icp)
        self.last_cop = cop  # the CoP commanded this tick (world xy) [m]
        rm = r.torso_mat()
        if self.torso_hold is None:
            self.lean += self.dt_s * self.k_lean * np.array([math.atan2(rm[2, 1], rm[2, 2]), -math.atan2(rm[2, 0], rm[2, 2])])
        self.lean = np.clip(self.lean, -0.2, 0.2)
        tquat = np.zeros(4)
        mujoco.mju_euler2Quat(tquat, np.array([-self.lean[0], -self.lean[1], 0.0]), "xyz")
        if self.torso_hold is not None and self.com_ref is not None:
            self.torso_hold = self.torso_hold + self.dt_s * self.k_com * (self.com_ref - com[:2])
        ctrl = d.ctrl
        ctrl[:] = r.standing_ctrl  # the non-leg joints hold the standing pose
        tpos_meas = r.torso_pos()
        txy = self.torso_hold if self.torso_hold is not None else tpos_meas[:2]
        # hip height held, with a virtual damper on the CoM's vertical velocity
        # (the servo target lowered by c_z * z_dot) against the legs' bounce
        t_des = np.array([txy[0], txy[1], self.hip_height_m - self.c_z * float(vel[2])])
        sup = self.support
        # lower the hip where a sole on the floor is out of reach at the standing
        # height (both soles in double support, so that neither is lifted)
        grounded = [(sup, self.support_pos)]
        if self.swing is None and self.hold is None:
            other_xy = self.other_pos if self.other_pos is not None else r.sole_pos(OTHER[sup])[:2]
            grounded.append((OTHER[sup], other_xy))
        for side, xy in grounded:
            hip = d.xanchor[r.hip_joint[side]]
            horiz = float(np.hypot(*(hip[:2] - xy)))
            reach = 0.97 * r.legs[side].length_m
            if horiz < reach:
                # (the root body sits root_to_hip_z_m above the hip joints)
                z_reach = math.sqrt(reach * reach - horiz * horiz) + r.desc.root_to_hip_z_m
                if side != sup:
                    # the other sole is not lowered for below min_hip_frac of the
                    # standing height: beyond, it is left to lift (the support
                    # sole holds the ICP)
                    z_reach = max(z_reach, self.min_hip_frac * self.hip_height_m)
                t_des[2] = min(t_des[2], z_reach)
        # weight distribution in double support (the CoP commanded, both soles down):
        # the load split lambda_other = the commanded CoP's position along the
        # segment from the support sole to the other, followed by changing the
        # legs' lengths (foot-force difference control, Kajita et al. 2010)
        self.fdc_active = self.torso_hold is None and (self.icp_ref is not None or self.ds_hold) and self.other_pos is not None
        if self.fdc_active:
            lam_o = segment_fraction(cop, self.support_pos, self.other_pos)
            self.ff_lam_o = lam_o
            f_sup, f_oth = r.sole_normal_force_n(sup), r.sole_normal_force_n(OTHER[sup])
            total = f_sup + f_oth
            d_ref = (1.0 - 2.0 * lam_o) * total
            self.fdc_dz_m += self.dt_s * (self.k_fdc * (d_ref - (f_sup - f_oth)) - self.fdc_dz_m / self.fdc_leak_s)
            self.fdc_dz_m = float(np.clip(self.fdc_dz_m, -self.fdc_max_m, self.fdc_max_m))
        else:
            self.fdc_dz_m *= 1.0 - self.dt_s / 0.05  # released over ~50 ms
        dz = self.fdc_dz_m
        sup_target = np.array([self.support_pos[0], self.support_pos[1], -0.5 * dz])
        self.q[sup], _ = r.leg_ik(sup, t_des, tquat, sup_target, 0.0, self.q[sup], iters=self.ik_iters)
        other = OTHER[sup]
        if self.swing is not None or self.hold is not None:
            # the swing target is previewed by lead_s: a lead against the servos' lag
            target = self._swing_target(t + self.lead_s) if self.swing is not None else self.hold
            tq = np.zeros(4)
            mujoco.mju_mat2Quat(tq, d.xmat[r.root])
            # for the torso pose the servos will meet: the measured one moved on
            # by its velocity over torso_lead_s (the servos' lag)
            tpos_pred = tpos_meas + d.qvel[r.root_dof : r.root_dof + 3] * self.torso_lead_s
            if self.swing is not None and self.blend_from < 1.0:
                # towards touchdown the torso pose assumed for the swing leg blends
                # into the one the support leg is servoed to (t_des, tquat), so that
                # the support exchange makes no jump in the joint targets
                bl = min(max((self.swing.phase(t) - self.blend_from) / (1.0 - self.blend_from), 0.0), 1.0)
                # (xy and attitude only: the height stays the measured one, so that
                # the stance leg's sag under the robot's weight does not lower the
                # swing sole and land it early)
                tpos_pred = np.array([(1 - bl) * tpos_pred[0] + bl * t_des[0], (1 - bl) * tpos_pred[1] + bl * t_des[1], tpos_pred[2]])
                if self.blend_attitude:
                    tq = (1 - bl) * tq + bl * tquat * (1.0 if float(tq @ tquat) >= 0 else -1.0)
                    tq /= float(np.linalg.norm(tq))
            self.q[other], _ = r.leg_ik(other, tpos_pred, tq, target, 0.0, self.q[other], iters=self.ik_iters)
        else:
            fo = self.other_pos if self.other_pos is not None else r.sole_pos(other)[:2]
            self.q[other], _ = r.leg_ik(other, t_des, tquat, np.array([fo[0], fo[1], 0.5 * dz]), 0.0, self.q[other], iters=self.ik_iters)
        for s in (sup, other):
            ctrl[r.legs[s].act] = self.q[s]
        # the ground force that puts the CoP at cop: F = (m omega0^2 (c - p), m g)
        f = np.array([r.mass_kg * self.omega**2 * (com[0] - cop[0]), r.mass_kg * self.omega**2 * (com[1] - cop[1]), r.mass_kg * self.g])
        if self.gravity_ff:
            self._feedforward(com, cop, sup, other, f)
        if self.torso_hold is None:
            # balance layer: stance ankle torques for the CoP
            if (self.icp_ref is not None or self.ds_hold) and self.other_pos is not None:
                # double support: the measured sole loads lambda_i split the force; the
                # soles' CoPs p_i = s_i + delta with delta = p - sum lambda_i s_i
                # (clipped to each foot) give sum lambda_i p_i = p
                fz = np.array([r.sole_normal_force_n(sup), r.sole_normal_force_n(other)])
                lam = fz / fz.sum() if fz.sum() > 1e-6 else np.array([0.5, 0.5])
                centres = (self.support_pos, self.other_pos)
                delta = self.foot.clip_offset(cop - (lam[0] * centres[0] + lam[1] * centres[1]))
                for side, c, l in zip((sup, other), centres, lam):
                    self._ankle(side, c + delta, l * f)
            else:
                # single support: the CoP tracked on the real sole, with the measured
                # CoP fed back by an integrator, p* = p + e, e_dot = k_cop (p - p_meas)
                # (clipped to the sole's rectangle), against the model error of the
                # force and of the servos
                fz, p_meas = r.sole_cop(sup)
                if p_meas is not None and fz > 0.3 * r.mass_kg * self.g:
                    self.cop_int += self.dt_s * self.k_cop * (cop - p_meas)
                    self.cop_int = np.clip(self.cop_int, -self.cop_int_max_m, self.cop_int_max_m)
                target = cop + self.cop_int
                hx, hy = r.sole_half_size_m(sup)
                rel = target - self.support_pos
                target = self.support_pos + np.array([min(max(rel[0], -hx), hx), min(max(rel[1], -hy), hy)])
                self._ankle(sup, target, f)

    def _feedforward(self, com, cop, sup: str, other: str, f) -> None:
        """Leg servo targets offset by tau_ff / kp (the stance ankles' are then set by
        the ankle law), tau_ff the static torques
        that carry the ground force: tau_ff = g_leg(q) - J(p)^T F (MuJoCo's qfrc_bias
        of the leg's dofs; J the sole point's Jacobian), with F = (m omega0^2 (c - p),
        m g) at the commanded CoP p on the support sole, split between the soles by
        their measured loads when both are down; plus kv q_dot* (q_dot* the targets'
        speed), the servo damping's share; for the swing leg M q_ddot*, q_ddot* =
        J^+ a* from the planned sole acceleration a* (the swing profile's second
        difference: planned, not measured, so that it does not feed back)."""
        r, m, d = self.r, self.r.model, self.r.data
        loads = {}
        if self.swing is not None or self.hold is not None:
            loads[sup] = (np.array([cop[0], cop[1], 0.0]), f)
        else:
            # not the measured split: on soft servos it feeds back positively (more
            # load on a leg, more push from its feedforward, more load); the
            # weight-distribution layer's commanded lambda_o where it runs, else the
            # static split of the measured CoM (its position along the segment
            # between the soles)
            if self.fdc_active:
                lam_o = self.ff_lam_o
            else:
                lam_o = segment_fraction(com[:2], r.sole_pos(sup)[:2], r.sole_pos(other)[:2])
            lam = np.array([1.0 - lam_o, lam_o])
            for side, l in zip((sup, other), lam):
                p = r.sole_pos(side)
                loads[side] = (np.array([p[0], p[1], 0.0]), l * np.array([0.0, 0.0, r.mass_kg * self.g]))
        for side in (sup, other):
            leg = r.legs[side]
            dofs = leg.dof
            tau = d.qfrc_bias[dofs].copy()
            # the servo's damping acts on the joint speed, kv q_dot: its share at the
            # targets' speed (finite difference of the IK targets) is fed forward
            qp = self._q_prev.get(side)
            self._q_prev[side] = self.q[side].copy()
            if qp is not None:
                qd_des = (self.q[side] - qp) / self.dt_s
                tau += r.kv[leg.act] * qd_des
            if side in loads:
                p, fs = loads[side]
                mujoco.mj_jac(m, d, self._jff, None, p, leg.body)
                tau -= self._jff[:, dofs].T @ fs
            elif self.swing is not None:
                # the swing leg's inertia at the planned sole acceleration (the swing
                # profile's second difference), q_ddot* = J^+ a*, M q_ddot*
                h = self.dt_s
                acc = (self._swing_target(self.t_s + h) - 2 * self._swing_target(self.t_s) + self._swing_target(self.t_s - h)) / (h * h)
                mujoco.mj_jacSite(m, d, self._jff, None, leg.site)
                jl = self._jff[:, dofs]
                qdd = jl.T @ np.linalg.solve(jl @ jl.T + 1e-6 * np.eye(3), acc)
                self._mvec[:] = 0.0
                self._mvec[dofs] = qdd
                mujoco.mj_mulM(m, d, self._mres, self._mvec)
                tau += self._mres[dofs]
            tau = np.clip(tau, -r.force_max[leg.act], r.force_max[leg.act])
            d.ctrl[leg.act] += tau / r.kp[leg.act]

    def _ankle(self, side: str, cop: np.ndarray, force: np.ndarray) -> None:
        """Ankle servo targets of ``side`` that exert the torques putting its CoP at
        ``cop`` under the ground force ``force`` (world): each axis' torque about
        that axis' own line, tau_j = -((p - a_j) x F) . e_j with a_j its anchor
        and e_j its axis (the two ankle axes need not meet)."""
        r, d = self.r, self.r.data
        leg = r.legs[side]
        m = r.model
        ja = [int(m.actuator_trnid[leg.act[4]][0]), int(m.actuator_trnid[leg.act[5]][0])]
        p = np.array([cop[0], cop[1], 0.0])
        # the ankle angles that would make the sole flat (pitch about +y, roll about
        # +x), from its tilt, times each axis' sign
        fm = r.sole_mat(side)
        flat = (-math.atan2(fm[0, 2], fm[2, 2]) * leg.axis_signs[4], math.atan2(fm[1, 2], fm[2, 2]) * leg.axis_signs[5])
        for k, j, dq in zip((4, 5), ja, flat):
            tau = -float(cross3(p - d.xanchor[j], force) @ d.xaxis[j])
            ai = leg.act[k]
            q = d.qpos[leg.qpos[k]]
            tau = max(-r.force_max[ai], min(r.force_max[ai], tau))
            # servo target: flat-sole angle plus the offset that exerts tau
            d.ctrl[ai] = q + dq + tau / r.kp[ai]
