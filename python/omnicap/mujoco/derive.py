"""The omnicap configuration of a biped, derived from its MJCF.

- the foot: the sole rectangle ``[robot.sole]`` (``foot="sole"``, the
  default; docs/model.md section 11): length_m x width_m of the bounding box
  of the sole's collision geoms in the robot's heading frame (``sole_m``),
  centred at the foot position (the sole site, placed at the box's centre;
  a model's own site off that centre by more than 1 mm is refused); or
  (``foot="disk"``, the paper's model) w, the inscribed disk of that box,
  min(half x, half y).
- z0 (CoM height): the whole-body CoM height of the standing pose (upright
  torso at the standing hip height, CoM above the support sole).
- r_f,min: the smallest centre distance at which the two sole boxes cannot
  collide for any landing direction in the fan,
  max over theta of min(2 a / |cos theta|, 2 b / |sin theta|) plus a 5 mm
  clearance (a, b: the sole half sizes); then raised by 5 mm steps where the
  swing's path from the start pose to such a landing touches the other leg
  with any geom the model lets collide (``swing_path_contacts``: ankle
  housings, shanks, knees; both shipped robots' fans are clear).
- theta_f,min: the smallest direction (5 degree grid) at which the swing
  sole centre at r_f,min stays outside the support sole's half width
  (r_f,min sin theta >= b, the legs never cross); theta_f,max = 180 - theta_f,min.
- r_f,max: the largest landing distance that the leg IK reaches in every fan
  direction with the torso upright at the standing hip height, midway
  between the feet (position residual < 1 mm, joints inside their limits),
  and that both legs hold there statically within their torque limits, the
  weight split by the CoM's place between the soles
  (``double_support_holds``: tau = g_leg(q) - J^T F per leg).
- v_max, dt_min: from what the swing controller achieves (``measure_swing``):
  the shortest step duration at which the swing sole, starting from the
  one-foot posture the pushes start from, lands within 1 cm of the target
  and within max(15 ms, 10 %) of the decided time with the torso tilted
  less than 5 degrees, for an in-place step and 0.07 m and 0.14 m ones,
  fitted as tau = dist / v_max + dt_min (eq. 7): the slope by least squares,
  dt_min so that the line lies on or above every measured duration; v_max at
  most the sole speed of the leg (hip to sole) turning at the leg servos'
  no-load speed, L omega_n (the fit's slope is within the bisection's
  resolution of flat when lift-off and landing dominate the step).
"""

from __future__ import annotations

import math
import os
import warnings
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

from .robot import UPRIGHT, Robot, RobotModelError
from .support import segment_fraction

from .description import REF_LEG_LENGTH_M, REF_ROOT_HEIGHT_M

# the in-house humanoid's sizes; another robot's come from its description
# (``Robot.desc``: scaled by leg length, or its standing keyframe)
HIP_HEIGHT_M = REF_ROOT_HEIGHT_M  # standing hip height of the humanoid (knees bent ~50 deg)


def sole_collision_r_min(a: float, b: float, th_min: float, th_max: float, clearance: float = 0.005) -> float:
    ths = np.linspace(th_min, th_max, 721)
    d = np.minimum(2 * a / np.maximum(np.abs(np.cos(ths)), 1e-12), 2 * b / np.maximum(np.abs(np.sin(ths)), 1e-12))
    return float(d.max()) + clearance


def reach_m(robot: Robot, theta: float, hip_height_m: float, r_hi: float = 0.4, r_lo: float = 0.0) -> float:
    """Largest r such that support (right) at 0 and swing (left) at r(cos, sin) theta are both
    reachable (the IK seeded by the description's standing legs): a bisection on
    [``r_lo``, ``r_hi``] (it assumes ``r_lo`` reachable; ``reach_ok``)."""

    def ok(r: float) -> bool:
        return reach_ok(robot, theta, hip_height_m, r)

    lo, hi = r_lo, r_hi
    for _ in range(14):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def reach_ok(robot: Robot, theta: float, hip_height_m: float, r: float) -> bool:
    """Whether support (right) at 0 and swing (left) at r (cos, sin) theta are both reached
    (position residual < 1 mm, joints off their limits) with the torso upright midway."""
    feet = {"right": np.zeros(3), "left": np.array([r * math.cos(theta), r * math.sin(theta), 0.0])}
    mid = 0.5 * (feet["right"] + feet["left"])
    tp = np.array([mid[0], mid[1], hip_height_m])
    for s, f in feet.items():
        leg = robot.legs[s]
        q, err = robot.leg_ik(s, tp, UPRIGHT, f, 0.0, robot.desc.ik_seed[s], iters=40, residual=True)
        if err > 1e-3 or np.any(q <= leg.lower + 1e-3) or np.any(q >= leg.upper - 1e-3):
            return False
    return True


def double_support_torques(robot: Robot, theta: float, hip_height_m: float, r: float) -> Optional[dict]:
    """The static leg joint torques of the double-support pose ``reach_ok`` checks
    (support (right) sole at 0, the other at r (cos, sin) theta, the torso upright
    midway at ``hip_height_m``), the CoM's weight split by its place between the
    soles (midway: half each, vertical): per side tau = g_leg(q) - J^T F (MuJoCo's
    qfrc_bias of the leg's dofs; J the sole site's Jacobian), and each as a
    fraction of its servo's torque limit, ``{"left": (tau, frac), "right": ...}``;
    None where the pose is not reached."""
    feet = {"right": np.zeros(3), "left": np.array([r * math.cos(theta), r * math.sin(theta), 0.0])}
    mid = 0.5 * (feet["right"] + feet["left"])
    tp = np.array([mid[0], mid[1], hip_height_m])
    m, d = robot.model, robot.ik
    d.qpos[:] = robot.standing_qpos  # the non-leg joints as held, before the IK too
    qs = {}
    for s, f in feet.items():
        q, err = robot.leg_ik(s, tp, UPRIGHT, f, 0.0, robot.desc.ik_seed[s], iters=40, residual=True)
        if err > 1e-3:
            return None
        qs[s] = q
    d.qpos[:] = robot.standing_qpos
    d.qpos[robot.root_qpos : robot.root_qpos + 3] = tp
    d.qpos[robot.root_qpos + 3 : robot.root_qpos + 7] = UPRIGHT
    for s, q in qs.items():
        d.qpos[robot.legs[s].qpos] = q
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    com = d.subtree_com[robot.root].copy()
    lam_left = segment_fraction(com[:2], feet["right"][:2], feet["left"][:2])
    weight = robot.mass_kg * float(-m.opt.gravity[2])
    jac = np.zeros((3, m.nv))
    out = {}
    for s, lam in (("left", lam_left), ("right", 1.0 - lam_left)):
        leg = robot.legs[s]
        mujoco.mj_jacSite(m, d, jac, None, leg.site)
        tau = d.qfrc_bias[leg.dof] - jac[:, leg.dof].T @ np.array([0.0, 0.0, lam * weight])
        # the servos' torque limits (not kp times the ctrlrange: a joint near its
        # stop carries the torque in the stop's sense; ``check`` names clamped servos)
        lim = robot.force_max[leg.act]
        frac = np.abs(tau) / np.maximum(lim, 1e-12)
        out[s] = (tau, frac)
    return out


def double_support_holds(robot: Robot, theta: float, hip_height_m: float, r: float) -> bool:
    """Whether both legs hold the double-support landing pose statically within
    their torque limits (``double_support_torques``)."""
    t = double_support_torques(robot, theta, hip_height_m, r)
    return t is not None and all(float(np.max(frac)) <= 1.0 for _, frac in t.values())


def reach_held_in_double_support(robot: Robot, thetas, reach: list, r_min: float, hip_height_m: float) -> tuple[list, dict]:
    """The reach per direction cut to what the legs hold in double support: where
    the landing pose at ``reach[k]`` is not held (``double_support_holds``), r is
    bisected on [``r_min``, reach] (14 steps) to the largest held. Returns the new
    reach list and {direction in degrees: the cut reach}."""
    out = list(reach)
    cut = {}
    for k, t in enumerate(thetas):
        at_reach = double_support_torques(robot, float(t), hip_height_m, out[k])
        # (a pose the IK does not reach is ``reach_ok``'s to judge, not this)
        if out[k] > r_min and at_reach is not None and any(float(np.max(f)) > 1.0 for _, f in at_reach.values()):
            lo, hi = r_min, out[k]
            for _ in range(14):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if double_support_holds(robot, float(t), hip_height_m, mid) else (lo, mid)
            cut[f"{math.degrees(t):.1f}"] = lo
            out[k] = lo
    return out, cut


def _leg_bodies(robot: Robot, side: str) -> set:
    """The bodies of a leg: the topmost leg joint's body and its subtree."""
    m = robot.model
    top = int(m.jnt_bodyid[robot.hip_joint[side]])
    out = set()
    for body in range(m.nbody):
        x = body
        while x > 0 and x != top:
            x = int(m.body_parentid[x])
        if x == top:
            out.add(body)
    return out


def swing_path_contacts(robot: Robot, theta: float, r: float, samples: int = 12) -> list:
    """Contacts between the two legs (the model's own collision filters: soles,
    ankle housings, knees, whatever collides) along the swing from the start pose
    (left sole at (0, stance width), lifted) to a landing at r (cos, sin) theta
    from the right (support) sole: the walker's profile, xy by 3 S^2 - 2 S^3 and
    the lift z(S) = z_0 (1 - 3 S^2 + 2 S^3) + h 16 S^2 (1 - S)^2, at ``samples`` + 1
    phases, both legs by the IK with the torso upright at the root height,
    moving with the same blend from above the support sole to midway between
    the soles at the landing (``reach_m``'s pose). Each contact: (phase S, body, body, distance [m] (< 0:
    penetration)). The landing pose alone (S = 1) is what ``sole_collision_r_min``
    checks; the path can collide where the landing does not."""
    desc, m, d = robot.desc, robot.model, robot.ik
    left, right = _leg_bodies(robot, "left"), _leg_bodies(robot, "right")
    start = np.array([0.0, desc.stance_width_m, desc.start_lift_m])
    land = np.array([r * math.cos(theta), r * math.sin(theta)])
    q = {s: np.array(desc.ik_seed[s], dtype=float) for s in ("left", "right")}
    out = []
    for k in range(samples + 1):
        S = k / samples
        blend = 3 * S * S - 2 * S**3
        xy = start[:2] * (1 - blend) + land * blend
        z = start[2] * (1 - blend) + desc.lift_m * 16 * S * S * (1 - S) ** 2
        # the torso from above the support sole to midway between the soles at the
        # landing (as ``reach_m`` poses it)
        tp = np.array([0.5 * blend * land[0], 0.5 * blend * land[1], desc.root_height_m])
        for side, f in (("right", np.zeros(3)), ("left", np.array([xy[0], xy[1], z]))):
            q[side], _ = robot.leg_ik(side, tp, UPRIGHT, f, 0.0, q[side], iters=30)
        d.qpos[:] = robot.standing_qpos
        d.qpos[robot.root_qpos : robot.root_qpos + 3] = tp
        d.qpos[robot.root_qpos + 3 : robot.root_qpos + 7] = UPRIGHT
        for side, qs in q.items():
            d.qpos[robot.legs[side].qpos] = qs
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        for i in range(d.ncon):
            c = d.contact[i]
            b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
            if (b1 in left and b2 in right) or (b1 in right and b2 in left):
                out.append((round(S, 4), mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b1), mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b2), float(c.dist)))
    return out


def leg_no_load_speed_radps(robot: Robot) -> float:
    """The leg servos' no-load speed omega_n = tau_stall / b (the torque limit over the
    joint's back-EMF damping), the slowest of the 12 [rad/s]; infinite where the
    model gives its joints no damping (no torque-speed line to respect)."""
    m = robot.model
    speeds = []
    for leg in robot.legs.values():
        for a in leg.act:
            b = float(m.dof_damping[robot.act_dof[a]])
            speeds.append(float(robot.force_max[a]) / b if b > 0 else math.inf)
    return min(speeds)


def swing_ok(robot: Robot, provisional, dist: float, tau: float, settle_s: float = 0.3, max_tilt_deg: float = 5.0) -> bool:
    """Whether a swing of ``dist`` [m] decided to last ``tau`` [s], from the posture the
    pushes start from (on the right sole, the left one held 2 cm up, settled for
    ``settle_s``; sizes scaled by leg length), lands within 1 cm (scaled) of the target and within max(15 ms, 10 %) of
    the decided time, the torso tilted less than ``max_tilt_deg``."""
    from .control import Swing, Walker

    desc = robot.desc
    w = Walker(robot, provisional, None, desc.root_height_m, lift_m=desc.lift_m)
    y = desc.stance_width_m
    start = np.array([-dist / 2, y, desc.start_lift_m])
    w.place([0.0, 0.0], {"right": np.zeros(3), "left": start}, "right", False)
    landing = np.array([dist / 2, y])
    m, d = robot.model, robot.data
    dt, n_sub = robot.control_dt_s, robot.substeps
    # 1 cm on the in-house humanoid, scaled by leg length
    landing_tol_m = 0.01 * desc.leg_length_m / REF_LEG_LENGTH_M
    for i in range(int(round(settle_s / dt))):
        w.tick(i * dt - settle_s)
        mujoco.mj_step(m, d, n_sub)
    w.swing = Swing(0.0, robot.sole_pos("left"), landing, tau, np.zeros(2), np.zeros(2))
    w.hold = None
    good = False
    touchdown_s = None
    max_tilt = 0.0
    for i in range(int((tau + 0.2) / dt)):
        t = i * dt
        w.tick(t)
        mujoco.mj_step(m, d, n_sub)
        max_tilt = max(max_tilt, math.degrees(robot.tilt_rad()))
        if touchdown_s is None and w.rec.support_exchanges_s:
            touchdown_s = w.rec.support_exchanges_s[0]
            err = float(np.hypot(*(np.array(w.rec.landings[0]) - landing)))
            good = err < landing_tol_m and abs(touchdown_s - tau) <= max(0.015, 0.1 * tau)
        if touchdown_s is not None and t >= touchdown_s + 0.1:
            break
    return good and max_tilt < max_tilt_deg


def measure_swing(robot: Robot, provisional, distances=None, tau_max_s: Optional[float] = None, coarse_s: float = 0.02, fine_s: float = 0.005, failed: Optional[list] = None) -> tuple[float, float, list]:
    """Shortest swing duration, per distance, such that it and every longer one tried
    succeed (``swing_ok``): a scan down from ``tau_max_s`` by ``coarse_s`` to the
    first failure, then by ``fine_s`` below the last success (success is not
    monotone in the duration: a bisection can land in a lucky pocket); fit
    tau = d / v + dt_min (eq. 7): 1 / v the least-squares slope, v at most
    L omega_n (``leg_no_load_speed_radps``, L the leg's hip-to-sole length),
    dt_min the smallest value with every measured duration at most the line's.
    A distance that fails even at ``tau_max_s`` counts as ``tau_max_s`` (and is
    appended to ``failed`` when given). Defaults: the
    description's test swings (0, 0.07, 0.14 m scaled by leg length) and
    0.4 s scaled by sqrt(leg length) (the pendulum's time scale)."""
    if distances is None:
        distances = robot.desc.test_swings_m
    if tau_max_s is None:
        tau_max_s = round(0.4 * math.sqrt(robot.desc.leg_length_m / REF_LEG_LENGTH_M), 2)
    rows = []
    for dist in distances:
        best = tau_max_s
        tau = tau_max_s
        landed = False
        while tau > coarse_s and swing_ok(robot, provisional, dist, tau):
            best = tau
            landed = True
            tau = round(tau - coarse_s, 6)
        tau = round(best - fine_s, 6)
        while tau > best - coarse_s + 1e-9 and tau > 0 and swing_ok(robot, provisional, dist, tau):
            best = tau
            landed = True
            tau = round(tau - fine_s, 6)
        rows.append((dist, best))
        if not landed and failed is not None:
            failed.append(dist)
    leg_m = robot.desc.leg_length_m
    # without back-EMF damping in the model no torque-speed line bounds the sole's
    # speed: 10 leg lengths per second then caps the fit (a flat fit)
    v_cap = leg_m * leg_no_load_speed_radps(robot)
    if not math.isfinite(v_cap):
        v_cap = 10.0 * leg_m
    ds = np.array([r[0] for r in rows])
    ts = np.array([r[1] for r in rows])
    slope = float(np.sum((ds - ds.mean()) * (ts - ts.mean())) / np.sum((ds - ds.mean()) ** 2))
    slope = max(slope, 1.0 / v_cap)
    v = 1.0 / slope
    # the line through the slowest of them: the model never promises a step
    # faster than the swing made it
    dt_min = float(np.max(ts - slope * ds))
    return v, dt_min, rows


# the largest distance of a model's own sole site from the sole box's centre that
# the sole model accepts as "centred at the foot position" (feet.md F1)
SOLE_CENTRE_TOL_M = 1e-3
FEET = ("sole", "disk")


def sole_m(robot: Robot) -> tuple:
    """(length_m, width_m): the sole rectangle, the bounding box of the sole's
    collision geoms in the robot's heading frame (both feet: they must agree
    within 1 mm), rounded to 0.1 mm. ``RobotModelError`` where the feet differ or
    a model's own sole site lies off the box's centre (the sole model centres
    the rectangle at the foot position): the error says which."""
    sizes = {}
    for side in ("right", "left"):
        leg = robot.desc.legs[side]
        off = float(np.hypot(*leg.sole_centre_offset_m))
        if off > SOLE_CENTRE_TOL_M:
            raise RobotModelError(
                f"{robot.desc.model_path}: the model's own site {leg.sole_site!r} lies {off * 1000:.1f} mm from the centre of the {side} sole's "
                f"collision geoms; the sole model centres the rectangle at the foot position: move the site to the sole's centre, or remove it "
                "(the site is then placed there), or derive the disk model (`--foot disk`)"
            )
        a, b = robot.sole_half_size_m(side)
        sizes[side] = (2.0 * a, 2.0 * b)
    (lr, wr), (ll, wl) = sizes["right"], sizes["left"]
    if abs(lr - ll) > SOLE_CENTRE_TOL_M or abs(wr - wl) > SOLE_CENTRE_TOL_M:
        raise RobotModelError(
            f"{robot.desc.model_path}: the soles differ ({lr:.4f} x {wr:.4f} m right, {ll:.4f} x {wl:.4f} m left); "
            "the model gives both feet one sole: give [legs.left] / [legs.right] sole_geoms naming matching geoms, or derive the disk model (`--foot disk`)"
        )
    return (round(lr, 4), round(wr, 4))


def derive(robot: Robot, omnicap_mod, grid: int = 20, foot: str = "sole") -> tuple[object, dict]:
    """The omnicap Config of ``robot`` and a dict of how each value came about;
    ``foot``: ``"sole"`` (the sole rectangle, ``[robot.sole]``) or ``"disk"``
    (its inscribed disk, ``robot.foot_radius_m``)."""
    from .control import Walker

    if foot not in FEET:
        raise ValueError(f"`foot`: expected one of {', '.join(FEET)}, got {foot!r}")
    a, b = robot.sole_half_size_m("right")
    w = min(a, b)
    sole = sole_m(robot) if foot == "sole" else None
    provisional = omnicap_mod.Config.preset("nao-paper")
    desc = robot.desc
    walker = Walker(robot, provisional, None, desc.root_height_m)
    tp, qs = walker.balanced_pose([0.0, 0.0], {"right": np.zeros(3), "left": np.array([0.0, desc.stance_width_m, desc.start_lift_m])})
    z0 = float(robot.com_of_pose(tp, UPRIGHT, qs)[2])
    th_min = math.radians(20.0)
    r_min = sole_collision_r_min(a, b, th_min, math.pi - th_min)
    for deg in range(5, 90, 5):
        if r_min * math.sin(math.radians(deg)) >= b:
            th_min = math.radians(deg)
            break
    def fan(th: float) -> tuple[float, np.ndarray, list]:
        """r_f,min, the directions and the reach in each for a fan [th, 180 - th]."""
        rmin = sole_collision_r_min(a, b, th, math.pi - th)
        ths = np.linspace(th, math.pi - th, 15)
        out = []
        for t in ths:
            r = reach_m(robot, float(t), desc.root_height_m, desc.reach_search_m)
            if r < rmin and reach_ok(robot, float(t), desc.root_height_m, rmin):
                # unreachable near the support sole (a hip range that keeps the feet
                # apart) but reachable at r_f,min: the bisection starts there
                r = reach_m(robot, float(t), desc.root_height_m, desc.reach_search_m, r_lo=rmin)
            out.append(r)
        return rmin, ths, out

    r_min, thetas, reach = fan(th_min)
    # a narrow fan (r_f,max - r_f,min below a quarter of r_f,min: long feet, or
    # legs that reach little at the fan's ends) is narrowed in direction instead,
    # 5 degrees at a time up to 60, to the largest area (pi - 2 theta_min)
    # (r_max^2 - r_min^2) / 2 (the in-house humanoid's fan is not narrow)
    fan_search = None
    if math.floor(min(reach) * 1000) / 1000 - r_min < 0.25 * r_min:
        best = None
        fan_search = {}
        for deg in range(int(round(math.degrees(th_min))), 61, 5):
            th = math.radians(deg)
            rmin, ths, rs = fan(th)
            rmax = math.floor(min(rs) * 1000) / 1000
            area = (math.pi - 2 * th) * max(rmax * rmax - rmin * rmin, 0.0) / 2
            fan_search[str(deg)] = {"r_min_m": rmin, "r_max_m": rmax, "area_m2": area}
            if best is None or area > best[0] + 1e-12:
                best = (area, th, rmin, ths, rs)
        _, th_min, r_min, thetas, reach = best
    # r_f,max: also what the legs hold in double support. Where the static torques
    # of the landing pose at the reach exceed a joint's limit
    # (``double_support_holds``), that direction's r is bisected down to what they hold
    reach, held_by_torque = reach_held_in_double_support(robot, thetas, reach, r_min, desc.root_height_m)
    r_max = float(math.floor(min(reach) * 1000) / 1000)
    # the swing path, not only the landing: r_f,min raised by 5 mm steps (up to
    # r_f,max) in any fan direction whose swing from the start pose touches the
    # other leg (``swing_path_contacts``)
    r_min_landing = r_min
    path_raised = {}
    for t in thetas:
        r = r_min
        while r < r_max and swing_path_contacts(robot, float(t), r):
            r = round(r + 0.005, 4)
        if r > r_min:
            path_raised[f"{math.degrees(t):.1f}"] = r
    if path_raised:
        r_min = max(path_raised.values())
    if not r_max > r_min:
        raise RobotModelError(
            f"{desc.model_path}: the landing fan is empty: the legs reach {r_max:.4f} m at most (standing root height {desc.root_height_m} m) "
            f"but the soles need {r_min:.4f} m apart not to collide; check the joint ranges (they limit the reach) and the sole geoms"
        )
    cfg = provisional.copy()
    cfg.name = desc.name
    rb = cfg.robot
    if sole is not None:
        rb.sole = sole
    else:
        rb.foot_radius_m = round(w, 6)
    rb.com_height_m = round(z0, 4)
    # set in the order that keeps min < max at every assignment (each setter checks it)
    if round(r_min, 4) >= rb.step_length_max_m:
        rb.step_length_max_m = r_max
        rb.step_length_min_m = round(r_min, 4)
    else:
        rb.step_length_min_m = round(r_min, 4)
        rb.step_length_max_m = r_max
    rb.theta_f_min_deg = round(math.degrees(th_min), 3)
    rb.theta_f_max_deg = round(180.0 - math.degrees(th_min), 3)
    failed: list = []
    v, dt_min, rows = measure_swing(robot, cfg, failed=failed)
    if len(failed) == len(rows):
        raise RobotModelError(
            f"{desc.model_path}: no test swing ({', '.join(f'{d:.3f}' for d in failed)} m) landed within tolerance at any duration up to "
            f"{rows[0][1]:.2f} s: the swing controller cannot step this robot, so no step timing can be derived "
            "(check the leg servos' gains and torque limits: `check` names soft ones)"
        )
    rb.swing_speed_mps = round(v, 3)
    rb.min_step_duration_s = round(max(dt_min, 0.0), 3)
    cfg.analysis.icp_max_m = round(max(0.2, r_max + 0.02), 3)
    cfg.analysis.grid = grid
    how = {
        "model": desc.model_path,
        "leg_length_m": desc.leg_length_m,
        "root_height_m": desc.root_height_m,
        "physics_substeps": desc.substeps,
        "control_period_s": desc.control_period_s,
        "sole_half_size_m": [a, b],
        "foot": {"sole_m": list(sole)} if sole is not None else {"disk_radius_m": round(w, 6)},
        "standing_com_height_m": z0,
        "reach_m_by_theta_deg": {f"{math.degrees(t):.1f}": r for t, r in zip(thetas, reach)},
        "swing_fastest_s_by_distance_m": {f"{d:.3f}": t for d, t in rows},
        # swings that did not land at any duration tried (counted as the longest)
        "swing_failed_m": failed,
        "fan_search_by_theta_min_deg": fan_search,
        "r_min_landing_m": r_min_landing,
        "r_min_raised_for_swing_path_by_theta_deg": path_raised,
        # directions whose reach the legs' static double-support torques cut down
        "reach_cut_by_double_support_torque_by_theta_deg": held_by_torque,
        # the largest joint torque of the double-support landing pose at r_f,max,
        # as a fraction of its limit, over the fan directions
        "double_support_torque_frac_at_r_max": max(
            (float(np.max(f)) for t in thetas for x in [double_support_torques(robot, float(t), desc.root_height_m, r_max)] if x is not None for _, f in x.values()), default=None
        ),
    }
    return cfg, how


def _warn_old_variable() -> None:
    """The MuJoCo module's own cache variable, before the one cache, is not read: say so."""
    if os.environ.get("OMNICAP_CACHE") and not os.environ.get("OMNICAP_CACHE_DIR"):
        warnings.warn("OMNICAP_CACHE is no longer read: the one cache variable is OMNICAP_CACHE_DIR", UserWarning, stacklevel=3)


def cache_dir() -> Path:
    """The database cache shared with the ``omnicap`` CLI and ``omnicap.solve(..., cache=True)``:
    ``$OMNICAP_CACHE_DIR``, else ``$XDG_CACHE_HOME/omnicap``, else ``~/.cache/omnicap``."""
    import omnicap

    _warn_old_variable()
    d = omnicap.cache_dir()
    return Path(d) if d is not None else Path.cwd()


def database(config, omnicap_mod):
    """The database of ``config`` from the one database cache (``cache_dir()``, the file
    ``omnicap.cache_path(config)``, the CLI's too), else solved and cached there."""
    _warn_old_variable()
    return omnicap_mod.solve(config, cache=True)
