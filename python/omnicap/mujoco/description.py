"""The robot description: what the controller needs to know about a biped MJCF,
read from the model, with explicit overrides (a small TOML the user writes once).

What is read (``describe``), and the override that replaces it:

- the root body: the body of the one free joint (``root_body``);
- the feet: per side the body whose collision geoms reach lowest in the
  standing pose, left being +y of the root (``[legs.left] foot_body``);
- the sole: ALL collision geoms of the foot body (``contype`` or
  ``conaffinity`` non-zero); contact and load are summed over them
  (``[legs.left] sole_geoms = [...]``). The sole rectangle is the bounding box,
  in the robot's heading frame, of the geoms' points within ``SOLE_BOTTOM_TOL_M`` of the
  lowest one; the sole site is placed at its centre on the bottom face (a
  model with sites ``{side}_sole`` keeps them);
- the six leg joints: the hinge joints on the chain from the foot body to the
  root that the two legs do not share, the six nearest the foot, classified
  by their world axis in the standing pose and their order on the chain
  (foot to root: ankle roll (x) and ankle pitch (y) in either order, knee (y),
  then the hip's yaw (z), roll (x) and pitch (y) in any order)
  (``[legs.left] joints = {hip_yaw = "...", ...}``, or
  ``[legs] patterns = {hip_yaw = "{side}_hip_yaw", ...}`` with
  ``[legs] side_names = {left = "left", right = "right"}``);
- axis signs: +1 where the joint's world axis points along +z (yaw), +x
  (roll) or +y (pitch), -1 against (a warning names each flipped axis; the
  controller accounts for it);
- joint anchors: MuJoCo's ``xanchor`` of each joint, each axis on its own line;
- joint ranges: the joint's ``range``; else its actuator's ``ctrlrange``; else
  ``default_range_rad = [lo, hi]`` (a warning); else an error;
- torque limits: the actuator's ``forcerange``; else the joint's
  ``actuatorfrcrange``; else, for a motor, ``gear`` x |ctrlrange|; else
  ``[torque_limits_nm] joint = value``; else an error;
- the standing pose: the keyframe ``standing_keyframe`` (default: the one
  named ``home``/``stand``, else the first), else the model's ``qpos0``; the
  non-leg joints hold it, the legs seed the IK; the root height is the root's
  above the hips plus ``CROUCH_HEIGHT_FRAC`` (0.92) of the leg length (the
  in-house humanoid's crouch), or the keyframe's where that is lower;
- the control period: ``control_period_s`` (default 1 ms, or the smallest
  multiple of the timestep above it, a warning) must be a whole multiple of
  the model's timestep; the physics takes that many substeps per tick.

Sizes are scaled by the leg length L (the topmost leg joint's anchor to the
sole site with the leg joints at 0) from the in-house humanoid's
(L_ref = 0.255 m): the lift height, the test swings, the start pose's lifted
sole; the start stance is the standing pose's lateral sole distance.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import mujoco
import numpy as np

ROLES = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ROLE_AXIS = {"hip_yaw": 2, "hip_roll": 0, "hip_pitch": 1, "knee": 1, "ankle_pitch": 1, "ankle_roll": 0}
SIDES = ("left", "right")
# the in-house humanoid's sizes, scaled to other robots by leg length
REF_LEG_LENGTH_M = 0.255
REF_ROOT_HEIGHT_M = 0.235  # torso (at the hips) above the floor, knees bent ~50 deg
REF_LIFT_M = 0.025  # swing lift height
REF_START_LIFT_M = 0.02  # the start pose's lifted sole height
REF_TEST_SWINGS_M = (0.0, 0.07, 0.14)  # derive's swing distances
REF_REACH_SEARCH_M = 0.4  # derive's reach bisection's upper end
CROUCH_HEIGHT_FRAC = REF_ROOT_HEIGHT_M / REF_LEG_LENGTH_M
REF_IK_SEED = (0.0, 0.0, -0.4, 0.8, -0.4, 0.0)  # the in-house humanoid's crouch (axes +)
SOLE_BOTTOM_TOL_M = 0.003
DEFAULT_CONTROL_PERIOD_S = 0.001
# the servos' static sag above which a warning is given [rad]
SAG_TOLERANCE_RAD = 0.05
KNOWN_KEYS = {"root_body", "legs", "default_range_rad", "torque_limits_nm", "standing_keyframe", "control_period_s", "ranges_rad", "gravity_feedforward"}
KNOWN_LEG_KEYS = {"patterns", "side_names", "left", "right"}
KNOWN_SIDE_KEYS = {"joints", "foot_body", "sole_geoms"}


class RobotModelError(ValueError):
    """The MJCF cannot be described (names what is missing and how to give it)."""


def _scaled(ref: float, leg_length_m: float) -> float:
    return round(ref * leg_length_m / REF_LEG_LENGTH_M, 4)


def physics_substeps(timestep_s: float, control_period_s: float) -> int:
    """Physics steps per control tick: control_period / timestep, a whole number >= 1,
    else ``RobotModelError`` (never 0: a 0 would leave the physics standing still)."""
    if not (math.isfinite(timestep_s) and timestep_s > 0):
        raise RobotModelError(f"the model's timestep must be > 0, got {timestep_s}")
    if not (math.isfinite(control_period_s) and control_period_s > 0):
        raise RobotModelError(f"`control_period_s` must be > 0, got {control_period_s}")
    n = round(control_period_s / timestep_s)
    if n < 1 or abs(n * timestep_s - control_period_s) > 1e-9 * max(1.0, control_period_s) + 1e-12:
        raise RobotModelError(
            f"the model's timestep {timestep_s:g} s does not divide the control period {control_period_s:g} s; "
            f"set `control_period_s` in the robot TOML to a whole multiple of the timestep (e.g. {max(1, math.ceil(control_period_s / timestep_s - 1e-9)) * timestep_s:g})"
        )
    return int(n)


@dataclass
class LegDescription:
    side: str
    foot_body: str
    sole_geoms: list
    sole_site: Optional[str]  # the model's own site, or None: placed by ``build_model``
    sole_site_pos: np.ndarray  # in the foot body's frame [m]
    sole_site_quat: np.ndarray  # wxyz, foot body frame
    sole_half_size_m: tuple
    joints: list  # names, by ROLES
    axis_signs: list  # +1 / -1 by ROLES
    ranges_rad: list  # [lo, hi] by ROLES
    range_sources: list
    torque_max_nm: list
    torque_sources: list
    length_m: float = 0.0
    # the sole rectangle's centre relative to the sole site, in the robot's
    # heading frame, xy [m]: 0 where the site is placed (at the centre); a
    # model's own site may sit elsewhere (``derive`` refuses the sole model then)
    sole_centre_offset_m: tuple = (0.0, 0.0)


@dataclass
class RobotDescription:
    model_path: str
    name: str
    root_body: str
    legs: dict
    timestep_s: float
    control_period_s: float
    substeps: int
    standing_source: str
    standing_qpos: np.ndarray
    root_height_m: float  # root body above the floor, standing [m]
    root_to_hip_z_m: float  # root body above the topmost leg joints' anchors, standing [m]
    leg_length_m: float
    stance_width_m: float  # lateral distance of the soles, standing [m]
    lift_m: float
    start_lift_m: float
    test_swings_m: tuple
    reach_search_m: float
    ik_seed: dict  # side -> 6 angles
    mass_kg: float = 0.0
    # the servos' static sag in the standing pose (half the weight on each sole):
    # per side and role, |J^T F| / kp [rad]
    servo_sag_rad: dict = field(default_factory=dict)
    # where that sag exceeds SAG_TOLERANCE_RAD the leg servo targets get the static
    # torques, the damping's and the swing leg's inertia as a feedforward
    # (``Walker._feedforward``)
    gravity_feedforward: bool = False
    # whether the ankle servos alone hold the standing robot: their stiffness
    # (both ankles' kp, pitch and roll each) above gravity's toppling stiffness
    # m g z_com; where not, the balance layer stays on while standing
    passive_stand_ok: bool = True
    standing_com_height_m: float = 0.0
    held_joints: list = field(default_factory=list)  # actuated non-leg joints, held at the standing pose
    warnings: list = field(default_factory=list)

    def summary(self) -> dict:
        """A printable dict (``check``)."""
        legs = {}
        for s, leg in self.legs.items():
            legs[s] = {
                "foot_body": leg.foot_body,
                "sole_geoms": leg.sole_geoms,
                "sole_half_size_m": [round(x, 4) for x in leg.sole_half_size_m],
                "sole_site": leg.sole_site or "(placed at the sole's bottom centre)",
                "joints": dict(zip(ROLES, leg.joints)),
                "axis_signs": dict(zip(ROLES, leg.axis_signs)),
                "ranges_rad": {r: [round(x, 4) for x in rng] + [src] for r, rng, src in zip(ROLES, leg.ranges_rad, leg.range_sources)},
                "torque_max_nm": {r: [round(x, 4), src] for r, x, src in zip(ROLES, leg.torque_max_nm, leg.torque_sources)},
                "length_m": round(leg.length_m, 4),
            }
        return {
            "model": self.model_path,
            "name": self.name,
            "mass_kg": round(self.mass_kg, 4),
            "root_body": self.root_body,
            "timestep_s": self.timestep_s,
            "control_period_s": self.control_period_s,
            "physics_substeps": self.substeps,
            "standing_pose": self.standing_source,
            "root_height_m": self.root_height_m,
            "leg_length_m": round(self.leg_length_m, 4),
            "stance_width_m": self.stance_width_m,
            "lift_m": self.lift_m,
            "test_swings_m": list(self.test_swings_m),
            "held_joints": self.held_joints,
            "servo_sag_rad": {s: {r: round(x, 4) for r, x in v.items()} for s, v in self.servo_sag_rad.items()},
            "standing_com_height_m": round(self.standing_com_height_m, 4),
            "gravity_feedforward": self.gravity_feedforward,
            "passive_stand_ok": self.passive_stand_ok,
            "legs": legs,
            "warnings": self.warnings,
        }


def load_overrides(path: "str | os.PathLike[str] | None") -> dict:
    """The robot TOML (``None``: no overrides); ``RobotModelError`` naming the file."""
    if path is None:
        return {}
    import tomllib

    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except OSError as e:
        raise RobotModelError(f"{path}: cannot read the robot description: {e.strerror or e}") from e
    except tomllib.TOMLDecodeError as e:
        raise RobotModelError(f"{path}: not valid TOML: {e}") from e
    check_overrides(data, str(path))
    return data


def check_overrides(data: dict, where: str = "robot description") -> None:
    bad = set(data) - KNOWN_KEYS
    if bad:
        raise RobotModelError(f"{where}: unknown key(s) {', '.join(sorted(bad))}; expected among {', '.join(sorted(KNOWN_KEYS))}")
    legs = data.get("legs", {})
    if not isinstance(legs, dict):
        raise RobotModelError(f"{where}: `legs` must be a table")
    bad = set(legs) - KNOWN_LEG_KEYS
    if bad:
        raise RobotModelError(f"{where}: unknown key(s) legs.{', legs.'.join(sorted(bad))}")
    for s in SIDES:
        if not isinstance(legs.get(s, {}), dict):
            raise RobotModelError(f"{where}: `legs.{s}` must be a table")
        bad = set(legs.get(s, {})) - KNOWN_SIDE_KEYS
        if bad:
            raise RobotModelError(f"{where}: unknown key(s) legs.{s}.{', '.join(sorted(bad))}; expected among {', '.join(sorted(KNOWN_SIDE_KEYS))}")
    rng = data.get("default_range_rad")
    if rng is not None and not (isinstance(rng, list) and len(rng) == 2 and all(isinstance(x, (int, float)) for x in rng) and rng[0] < rng[1]):
        raise RobotModelError(f"{where}: `default_range_rad` must be [lo, hi] with lo < hi, got {rng!r}")
    cp = data.get("control_period_s")
    if cp is not None and not (isinstance(cp, (int, float)) and cp > 0):
        raise RobotModelError(f"{where}: `control_period_s` must be a number > 0, got {cp!r}")
    for k, v in (data.get("ranges_rad") or {}).items():
        if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, (int, float)) for x in v) and v[0] < v[1]):
            raise RobotModelError(f"{where}: `ranges_rad.{k}` must be [lo, hi] with lo < hi, got {v!r}")
    for k, v in (data.get("torque_limits_nm") or {}).items():
        if not (isinstance(v, (int, float)) and v > 0):
            raise RobotModelError(f"{where}: `torque_limits_nm.{k}` must be a number > 0, got {v!r}")
    for s in SIDES:
        side = legs.get(s, {})
        if not isinstance(side, dict):
            raise RobotModelError(f"{where}: `legs.{s}` must be a table")
        if "joints" in side and not (isinstance(side["joints"], dict) and all(isinstance(x, str) for x in side["joints"].values())):
            raise RobotModelError(f"{where}: `legs.{s}.joints` must map roles to joint names")
        if "sole_geoms" in side and not (isinstance(side["sole_geoms"], list) and side["sole_geoms"] and all(isinstance(x, str) for x in side["sole_geoms"])):
            raise RobotModelError(f"{where}: `legs.{s}.sole_geoms` must be a non-empty list of geom names")
    for key in ("root_body", "standing_keyframe"):
        if key in data and not isinstance(data[key], str):
            raise RobotModelError(f"{where}: `{key}` must be a name (a string), got {data[key]!r}")


def _name(m: mujoco.MjModel, kind: mujoco.mjtObj, i: int) -> str:
    return mujoco.mj_id2name(m, kind, i) or f"#{i}"


def _collides(m: mujoco.MjModel, g: int) -> bool:
    return bool(m.geom_contype[g] or m.geom_conaffinity[g])


def _geom_points(m: mujoco.MjModel, d: mujoco.MjData, g: int) -> np.ndarray:
    """World points spanning a geom's surface (corners, rims, mesh vertices)."""
    t = m.geom_type[g]
    s = m.geom_size[g]
    pos, mat = d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3)
    G = mujoco.mjtGeom
    if t == G.mjGEOM_BOX:
        local = np.array([[x, y, z] for x in (-s[0], s[0]) for y in (-s[1], s[1]) for z in (-s[2], s[2])])
    elif t in (G.mjGEOM_CYLINDER, G.mjGEOM_CAPSULE):
        a = np.linspace(0, 2 * math.pi, 24, endpoint=False)
        rim = np.stack([s[0] * np.cos(a), s[0] * np.sin(a)], axis=1)
        local = np.concatenate([np.column_stack([rim, np.full(len(a), z)]) for z in (-s[1], s[1])])
        if t == G.mjGEOM_CAPSULE:  # the lowest point of the end spheres
            w = pos + mat @ np.array([0, 0, s[1]]), pos - mat @ np.array([0, 0, s[1]])
            return np.array([w[0] - [0, 0, s[0]], w[1] - [0, 0, s[0]]])
    elif t == G.mjGEOM_SPHERE:
        return np.array([pos - [0, 0, s[0]]])
    elif t == G.mjGEOM_ELLIPSOID:
        local = np.array([[x, 0, 0] for x in (-s[0], s[0])] + [[0, y, 0] for y in (-s[1], s[1])] + [[0, 0, z] for z in (-s[2], s[2])])
    elif t == G.mjGEOM_MESH:
        mid = int(m.geom_dataid[g])
        a, n = int(m.mesh_vertadr[mid]), int(m.mesh_vertnum[mid])
        local = np.array(m.mesh_vert[a : a + n], dtype=float)
    else:
        return np.array([pos])
    return pos + local @ mat.T


def _chain(m: mujoco.MjModel, body: int, root: int) -> list:
    """Hinge joints from ``body`` up to (not including) ``root``, foot first."""
    out = []
    b = body
    while b != root and b > 0:
        for j in range(int(m.body_jntadr[b]) + int(m.body_jntnum[b]) - 1, int(m.body_jntadr[b]) - 1, -1):
            if j >= 0 and m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
                out.append(j)
        b = int(m.body_parentid[b])
    return out


def _classify(m, d, chain: list, side: str) -> dict:
    """Role -> joint id from the chain (foot first) by world axes."""
    hint = f"give [legs.{side}] joints = {{hip_yaw = \"...\", hip_roll = ..., hip_pitch = ..., knee = ..., ankle_pitch = ..., ankle_roll = ...}} in the robot TOML"
    if len(chain) < 6:
        raise RobotModelError(f"the {side} leg has {len(chain)} hinge joints between the foot and the root, 6 needed (hip yaw, roll, pitch, knee, ankle pitch, roll); {hint}")
    six = chain[:6]
    dom = [int(np.argmax(np.abs(d.xaxis[j]))) for j in six]
    names = [_name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in six]
    out = {}
    ankle = {dom[0]: six[0], dom[1]: six[1]}
    if set(ankle) != {0, 1}:
        raise RobotModelError(f"the {side} leg's two joints nearest the foot ({names[0]}, {names[1]}) are not an ankle roll (x) and pitch (y) pair; {hint}")
    out["ankle_roll"], out["ankle_pitch"] = ankle[0], ankle[1]
    if dom[2] != 1:
        raise RobotModelError(f"the {side} leg's third joint from the foot ({names[2]}) is not a knee (axis along y); {hint}")
    out["knee"] = six[2]
    hip = {dom[k]: six[k] for k in (3, 4, 5)}
    if set(hip) != {0, 1, 2}:
        raise RobotModelError(f"the {side} leg's hip joints ({names[3]}, {names[4]}, {names[5]}) are not one yaw (z), one roll (x) and one pitch (y) axis; {hint}")
    out["hip_yaw"], out["hip_roll"], out["hip_pitch"] = hip[2], hip[0], hip[1]
    return out


def _standing_key(m: mujoco.MjModel, want: Optional[str]) -> Optional[int]:
    if m.nkey == 0:
        if want is not None:
            raise RobotModelError(f"`standing_keyframe = {want!r}`: the model has no keyframes")
        return None
    names = [_name(m, mujoco.mjtObj.mjOBJ_KEY, k) for k in range(m.nkey)]
    if want is not None:
        if want not in names:
            raise RobotModelError(f"`standing_keyframe = {want!r}`: the model's keyframes are {', '.join(names)}")
        return names.index(want)
    for pref in ("home", "stand", "standing"):
        if pref in names:
            return names.index(pref)
    return 0


def describe(xml_path: "str | os.PathLike[str]", overrides: Optional[dict] = None, model: Optional[mujoco.MjModel] = None) -> RobotDescription:
    """The description of the biped in ``xml_path`` (see the module docstring);
    ``RobotModelError`` naming what is missing and how to give it."""
    ov = dict(overrides or {})
    check_overrides(ov)
    if model is None:
        try:
            model = mujoco.MjModel.from_xml_path(str(xml_path))
        except ValueError as e:
            raise RobotModelError(f"{xml_path}: {e}") from e
    m = model
    warnings: list = []
    J, B, G, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM, mujoco.mjtObj.mjOBJ_ACTUATOR
    free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    if "root_body" in ov:
        root = mujoco.mj_name2id(m, B, ov["root_body"])
        if root < 0:
            raise RobotModelError(f"`root_body = {ov['root_body']!r}`: the model has no such body")
        if not any(int(m.jnt_bodyid[j]) == root for j in free):
            raise RobotModelError(f"`root_body = {ov['root_body']!r}` has no free joint")
    else:
        if len(free) != 1:
            raise RobotModelError(f"{xml_path}: expected one free joint, found {len(free)}; the root body must float (give `root_body` when there are several)")
        root = int(m.jnt_bodyid[free[0]])
    if not any(m.geom_bodyid[g] == 0 and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE for g in range(m.ngeom)):
        raise RobotModelError(f"{xml_path}: the model has no floor (a plane geom on the world body); load the scene file that includes the robot (Menagerie's scene.xml)")
    # standing pose
    key = _standing_key(m, ov.get("standing_keyframe"))
    d = mujoco.MjData(m)
    if key is not None:
        d.qpos[:] = m.key_qpos[key]
        standing_source = f"keyframe {_name(m, mujoco.mjtObj.mjOBJ_KEY, key)!r}"
    else:
        d.qpos[:] = m.qpos0
        standing_source = "qpos0, legs bent to a crouch"
    mujoco.mj_kinematics(m, d)
    root_pos, root_mat = d.xpos[root].copy(), d.xmat[root].reshape(3, 3).copy()
    legs_ov = ov.get("legs", {})
    patterns = legs_ov.get("patterns")
    side_names = legs_ov.get("side_names", {"left": "left", "right": "right"})
    # the feet: per side, the body whose collision geoms reach lowest
    low = {}
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b == 0 or not _collides(m, g):
            continue
        z = float(_geom_points(m, d, g)[:, 2].min())
        low[b] = min(low.get(b, math.inf), z)
    legs: dict = {}
    chains: dict = {}
    for side in SIDES:
        sov = legs_ov.get(side, {})
        if "foot_body" in sov:
            foot = mujoco.mj_name2id(m, B, sov["foot_body"])
            if foot < 0:
                raise RobotModelError(f"`legs.{side}.foot_body = {sov['foot_body']!r}`: the model has no such body")
        else:
            sign = 1.0 if side == "left" else -1.0
            cand = [b for b in low if sign * float((root_mat.T @ (d.xpos[b] - root_pos))[1]) > 1e-4]
            if not cand:
                raise RobotModelError(f"no {side} foot found (no body with collision geoms on the {side} of the root); give [legs.{side}] foot_body = \"...\" in the robot TOML")
            foot = min(cand, key=lambda b: low[b])
        chains[side] = (foot, _chain(m, foot, root))
    shared = set(chains["left"][1]) & set(chains["right"][1])
    for side in SIDES:
        sov = legs_ov.get(side, {})
        foot, chain = chains[side]
        chain = [j for j in chain if j not in shared]
        if "joints" in sov or patterns is not None:
            roles = {}
            given = sov.get("joints", {})
            for r in ROLES:
                if r in given:
                    name = given[r]
                elif patterns is not None and r in patterns:
                    name = None
                    rx = re.compile(patterns[r].replace("{side}", re.escape(side_names.get(side, side))))
                    hits = [j for j in range(m.njnt) if rx.fullmatch(_name(m, J, j))]
                    if len(hits) != 1:
                        raise RobotModelError(f"`legs.patterns.{r} = {patterns[r]!r}` matches {len(hits)} joints for the {side} leg, expected 1")
                    roles[r] = hits[0]
                    continue
                else:
                    raise RobotModelError(f"the {side} leg's `{r}` joint is not given (legs.{side}.joints or legs.patterns)")
                j = mujoco.mj_name2id(m, J, name)
                if j < 0:
                    raise RobotModelError(f"`legs.{side}.joints.{r} = {name!r}`: the model has no such joint")
                roles[r] = j
        else:
            roles = _classify(m, d, chain, side)
        jids = [roles[r] for r in ROLES]
        # sole geoms: all colliding geoms of the foot body, or the given ones
        if "sole_geoms" in sov:
            geoms = []
            for n in sov["sole_geoms"]:
                g = mujoco.mj_name2id(m, G, n)
                if g < 0:
                    raise RobotModelError(f"`legs.{side}.sole_geoms`: the model has no geom named {n!r}")
                geoms.append(g)
        else:
            geoms = [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) == foot and _collides(m, g)]
            if not geoms:
                raise RobotModelError(f"the {side} foot body {_name(m, B, foot)!r} has no collision geoms; give [legs.{side}] sole_geoms = [...]")
            unnamed = [g for g in geoms if not mujoco.mj_id2name(m, G, g)]
            if len(geoms) > 1 or unnamed:
                warnings.append(f"{side} sole: {len(geoms)} collision geom(s) of body {_name(m, B, foot)!r} taken as the sole (contact and load summed over them); give [legs.{side}] sole_geoms to choose")
        # the sole rectangle in the robot's frame (the root's heading, flat)
        pts = np.concatenate([_geom_points(m, d, g) for g in geoms])
        zmin = float(pts[:, 2].min())
        bottom = pts[pts[:, 2] <= zmin + SOLE_BOTTOM_TOL_M]
        fmat = d.xmat[foot].reshape(3, 3)
        yaw = math.atan2(root_mat[1, 0], root_mat[0, 0])  # the robot's heading
        cy, sy = math.cos(yaw), math.sin(yaw)
        ryaw = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1.0]])
        loc = (bottom - d.xpos[foot]) @ ryaw  # in the yaw frame at the foot body
        lo, hi = loc[:, :2].min(axis=0), loc[:, :2].max(axis=0)
        half = (float(hi[0] - lo[0]) / 2, float(hi[1] - lo[1]) / 2)
        centre_w = d.xpos[foot] + ryaw @ np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, zmin - d.xpos[foot][2]])
        site_name = f"{side}_sole"
        sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, site_name)
        centre_off = (0.0, 0.0)
        if sid >= 0 and int(m.site_bodyid[sid]) == foot:
            site_pos, site_quat, own = m.site_pos[sid].copy(), m.site_quat[sid].copy(), site_name
            off = ryaw.T @ (centre_w - (d.xpos[foot] + fmat @ site_pos))
            centre_off = (float(off[0]), float(off[1]))
        else:
            own = None
            site_pos = fmat.T @ (centre_w - d.xpos[foot])
            q_rel = np.zeros(4)
            mujoco.mju_mat2Quat(q_rel, (fmat.T @ ryaw).flatten())
            site_quat = q_rel
        if min(half) < 1e-3:
            raise RobotModelError(f"the {side} sole is degenerate ({half[0] * 2:.4f} x {half[1] * 2:.4f} m): give [legs.{side}] sole_geoms = [...] naming the geoms the foot stands on")
        # axes, ranges, torques
        signs, ranges, rsrc, tmax, tsrc = [], [], [], [], []
        for r, j in zip(ROLES, jids):
            jn = _name(m, J, j)
            if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
                raise RobotModelError(f"leg joint {jn!r} ({side} {r}) is not a hinge")
            ax = d.xaxis[j]
            comp = float(ax[ROLE_AXIS[r]])
            if abs(comp) < 0.7:
                warnings.append(f"{jn} ({side} {r}): its axis {np.round(ax, 3).tolist()} is far from world {'xyz'[ROLE_AXIS[r]]} in the standing pose")
            sgn = 1 if comp >= 0 else -1
            if sgn < 0:
                warnings.append(f"{jn} ({side} {r}): axis points along -{'xyz'[ROLE_AXIS[r]]} (sign -1; the knee seed, flat-sole correction and swing use it)")
            signs.append(sgn)
            acts = [a for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a][0]) == j]
            if len(acts) != 1:
                raise RobotModelError(f"leg joint {jn!r} ({side} {r}) has {len(acts)} joint actuators, 1 position servo needed")
            a = acts[0]
            if not (m.actuator_gaintype[a] == mujoco.mjtGain.mjGAIN_FIXED and m.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_AFFINE and m.actuator_gainprm[a][0] > 0 and abs(m.actuator_biasprm[a][1] + m.actuator_gainprm[a][0]) < 1e-9 * m.actuator_gainprm[a][0]):
                raise RobotModelError(f"leg joint {jn!r}'s actuator {_name(m, A, a)!r} is not a position servo (MJCF <position kp=...>)")
            if m.jnt_limited[j]:
                ranges.append([float(m.jnt_range[j][0]), float(m.jnt_range[j][1])])
                rsrc.append("joint range")
            elif m.actuator_ctrllimited[a]:
                ranges.append([float(m.actuator_ctrlrange[a][0]), float(m.actuator_ctrlrange[a][1])])
                rsrc.append("actuator ctrlrange")
            elif jn in ov.get("ranges_rad", {}):
                ranges.append([float(x) for x in ov["ranges_rad"][jn]])
                rsrc.append("given")
            elif "default_range_rad" in ov:
                ranges.append([float(x) for x in ov["default_range_rad"]])
                rsrc.append("default_range_rad")
                warnings.append(f"{jn} ({side} {r}): no joint range nor actuator ctrlrange; using default_range_rad {ov['default_range_rad']}")
            else:
                raise RobotModelError(f"leg joint {jn!r} ({side} {r}) has no range (neither the joint's `range` nor its actuator's `ctrlrange`); give `default_range_rad = [lo, hi]` or `[ranges_rad] {jn} = [lo, hi]` in the robot TOML")
            gear = abs(float(m.actuator_gear[a][0]))
            if m.actuator_forcelimited[a]:
                tmax.append(float(min(abs(m.actuator_forcerange[a][0]), abs(m.actuator_forcerange[a][1]))) * gear)
                tsrc.append("actuator forcerange")
            elif m.jnt_actfrclimited[j]:
                tmax.append(float(min(abs(m.jnt_actfrcrange[j][0]), abs(m.jnt_actfrcrange[j][1]))))
                tsrc.append("joint actuatorfrcrange")
            elif jn in ov.get("torque_limits_nm", {}):
                tmax.append(float(ov["torque_limits_nm"][jn]))
                tsrc.append("given")
            else:
                raise RobotModelError(f"leg joint {jn!r} ({side} {r}) has no torque limit (neither its actuator's `forcerange` nor the joint's `actuatorfrcrange`); give `[torque_limits_nm] {jn} = N_m` in the robot TOML")
        legs[side] = LegDescription(side, _name(m, B, foot), [_name(m, G, g) for g in geoms], own, np.asarray(site_pos, float), np.asarray(site_quat, float), half, [_name(m, J, j) for j in jids], signs, ranges, rsrc, tmax, tsrc, sole_centre_offset_m=centre_off)
    # timestep and control period
    cp = ov.get("control_period_s")
    ts = float(m.opt.timestep)
    if cp is None:
        cp = DEFAULT_CONTROL_PERIOD_S
        n = DEFAULT_CONTROL_PERIOD_S / ts
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            cp = math.ceil(n - 1e-9) * ts
            warnings.append(f"timestep {ts:g} s does not divide the 1 ms control period: the controller runs every {cp:g} s ({1 / cp:.0f} Hz); set `control_period_s` to choose")
    substeps = physics_substeps(ts, float(cp))
    # leg length with the leg joints at 0, from the topmost leg joint to the sole point
    d0 = mujoco.MjData(m)
    d0.qpos[:] = d.qpos
    for leg in legs.values():
        for jn in leg.joints:
            d0.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, J, jn)]] = 0.0
    mujoco.mj_kinematics(m, d0)
    for leg in legs.values():
        jids = [mujoco.mj_name2id(m, J, jn) for jn in leg.joints]
        top = topmost_joint(m, jids)
        fb = mujoco.mj_name2id(m, B, leg.foot_body)
        sole = d0.xpos[fb] + d0.xmat[fb].reshape(3, 3) @ leg.sole_site_pos
        leg.length_m = float(np.linalg.norm(sole - d0.xanchor[top]))
    L = min(leg.length_m for leg in legs.values())
    # standing sizes
    sole_w = {}
    for s, leg in legs.items():
        fb = mujoco.mj_name2id(m, B, leg.foot_body)
        sole_w[s] = d.xpos[fb] + d.xmat[fb].reshape(3, 3) @ leg.sole_site_pos
    top_anchor = {}
    for s, leg in legs.items():
        jids = [mujoco.mj_name2id(m, J, jn) for jn in leg.joints]
        top = topmost_joint(m, jids)
        top_anchor[s] = d.xanchor[top].copy()
    root_to_hip = round(float(root_pos[2] - 0.5 * (top_anchor["left"][2] + top_anchor["right"][2])), 4)
    stance = round(float(abs((root_mat.T @ (sole_w["left"] - sole_w["right"]))[1])), 4)
    # the root height: the in-house humanoid's crouch (knees bent ~50 deg) scaled
    # by leg length, or the standing keyframe's where that is lower (a nearly
    # straight leg has no reach left for a step)
    root_height = round(root_to_hip + CROUCH_HEIGHT_FRAC * L, 4)
    if key is not None:
        root_height = min(root_height, round(float(root_pos[2] - 0.5 * (sole_w["left"][2] + sole_w["right"][2])), 4))
    seeds = {}
    for s, leg in legs.items():
        if key is not None:
            seeds[s] = np.array([float(m.key_qpos[key][m.jnt_qposadr[mujoco.mj_name2id(m, J, jn)]]) for jn in leg.joints])
        else:
            seeds[s] = np.array(REF_IK_SEED) * np.array(leg.axis_signs)
        seeds[s] = np.clip(seeds[s], [r[0] for r in leg.ranges_rad], [r[1] for r in leg.ranges_rad])
    leg_j = {mujoco.mj_name2id(m, J, jn) for leg in legs.values() for jn in leg.joints}
    held = [_name(m, J, int(m.actuator_trnid[a][0])) for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a][0]) not in leg_j]
    name = _model_name(m)
    desc = RobotDescription(
        model_path=str(xml_path), name=name, root_body=_name(m, B, root), legs=legs, timestep_s=ts, control_period_s=float(cp), substeps=substeps,
        standing_source=standing_source, standing_qpos=d.qpos.copy(), root_height_m=root_height, root_to_hip_z_m=root_to_hip, leg_length_m=L,
        stance_width_m=stance, lift_m=_scaled(REF_LIFT_M, L), start_lift_m=_scaled(REF_START_LIFT_M, L),
        test_swings_m=tuple(_scaled(x, L) for x in REF_TEST_SWINGS_M), reach_search_m=_scaled(REF_REACH_SEARCH_M, L), ik_seed=seeds,
        mass_kg=float(m.body_subtreemass[root]), held_joints=held, warnings=warnings,
    )
    # the servos' sag under the standing load (half the weight on each sole)
    mujoco.mj_comPos(m, d)
    jacp = np.zeros((3, m.nv))
    weight = desc.mass_kg * float(-m.opt.gravity[2]) / 2
    for s, leg in legs.items():
        fb = mujoco.mj_name2id(m, B, leg.foot_body)
        mujoco.mj_jac(m, d, jacp, None, sole_w[s], fb)
        desc.servo_sag_rad[s] = {}
        for r, jn in zip(ROLES, leg.joints):
            j = mujoco.mj_name2id(m, J, jn)
            a = next(a for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a][0]) == j)
            desc.servo_sag_rad[s][r] = abs(float(jacp[2, m.jnt_dofadr[j]]) * weight) / float(m.actuator_gainprm[a][0])
    sag = max(desc.servo_sag_rad[s][r] for s in SIDES for r in ("hip_roll", "hip_pitch", "knee"))
    if "gravity_feedforward" in ov:
        desc.gravity_feedforward = bool(ov["gravity_feedforward"])
    elif sag > SAG_TOLERANCE_RAD:
        desc.gravity_feedforward = True
        warnings.append(f"the leg servos sag up to {sag:.3f} rad under the standing weight (kp soft for the load): the leg servo targets get the static torques, the damping's and the swing leg's inertia as a feedforward (set `gravity_feedforward` to choose)")
    # passive standing: the ankle servos' stiffness against gravity's m g z_com
    mujoco.mj_comPos(m, d)
    desc.standing_com_height_m = float(d.subtree_com[root][2] - 0.5 * (sole_w["left"][2] + sole_w["right"][2]))
    topple = desc.mass_kg * float(-m.opt.gravity[2]) * desc.standing_com_height_m
    for r in ("ankle_pitch", "ankle_roll"):
        kp_sum = 0.0
        for leg in legs.values():
            j = mujoco.mj_name2id(m, J, leg.joints[ROLES.index(r)])
            a = next(a for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a][0]) == j)
            kp_sum += float(m.actuator_gainprm[a][0])
        if kp_sum <= topple:
            desc.passive_stand_ok = False
            warnings.append(f"the {r} servos' stiffness ({kp_sum:.4g} N m/rad, both legs) is below gravity's toppling stiffness m g z_com = {topple:.4g} N m/rad: the robot cannot stand on position servos alone; the balance layer (ICP feedback through the ankle torques) stays on while standing")
    for s, leg in legs.items():
        for r, jn, (lo, hi) in zip(ROLES, leg.joints, leg.ranges_rad):
            j = mujoco.mj_name2id(m, J, jn)
            a = next(a for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a][0]) == j)
            kp = float(m.actuator_gainprm[a][0])
            # the most kp (q* - q) can be with q* clamped to the ctrlrange and q in the joint range
            clo, chi = (float(x) for x in m.actuator_ctrlrange[a])
            reach = kp * max(chi - lo, hi - clo)
            if m.actuator_ctrllimited[a] and leg.torque_max_nm[ROLES.index(r)] > reach:
                warnings.append(f"{jn} ({s} {r}): kp {kp:g} N m/rad over its ctrlrange can exert at most {reach:.3g} N m of its {leg.torque_max_nm[ROLES.index(r)]:g} N m (the servo cannot reach its torque limit)")
    if stance < 2 * max(legs["left"].sole_half_size_m[1], legs["right"].sole_half_size_m[1]):
        warnings.append(f"the standing pose's soles are {stance:.3f} m apart laterally, less than the sole width: they may overlap")
    return desc


def _depth(m: mujoco.MjModel, b: int) -> int:
    n = 0
    while b > 0:
        b = int(m.body_parentid[b])
        n += 1
    return n


def topmost_joint(m: mujoco.MjModel, joints) -> int:
    """The joint of ``joints`` nearest the tree's root (the least body depth;
    ties by joint id): a leg's first joint below the trunk."""
    return min(joints, key=lambda j: (_depth(m, int(m.jnt_bodyid[j])), j))


def _model_name(m: mujoco.MjModel) -> str:
    raw = bytes(m.names)
    return raw[: raw.index(b"\0")].decode() if raw and b"\0" in raw else "biped"


def build_model(xml_path: "str | os.PathLike[str]", desc: RobotDescription) -> mujoco.MjModel:
    """The model with the sole sites the description places (massless sites: the
    physics is the author's); the model itself when it has them."""
    if all(leg.sole_site is not None for leg in desc.legs.values()):
        return mujoco.MjModel.from_xml_path(str(xml_path))
    if hasattr(mujoco.MjSpec, "from_file"):
        spec = mujoco.MjSpec.from_file(str(xml_path))
    else:  # mujoco 3.2.0-3.2.1
        spec = mujoco.MjSpec()
        spec.from_file(str(xml_path))
    for side, leg in desc.legs.items():
        if leg.sole_site is None:
            body = spec.body(leg.foot_body) if hasattr(spec, "body") else spec.find_body(leg.foot_body)
            site = body.add_site()
            site.name = f"omnicap_{side}_sole"
            site.pos = leg.sole_site_pos.tolist()
            site.quat = leg.sole_site_quat.tolist()
            site.size = [0.005, 0.005, 0.005]
            site.group = 5
            leg.sole_site = site.name
    return spec.compile()


def model_files(xml_path: "str | os.PathLike[str]") -> list:
    """The MJCF and every file it references (includes, meshes, textures, ...)."""
    out: list = []
    seen: set = set()

    def visit(path: Path, meshdir: Optional[Path], texdir: Optional[Path]) -> None:
        if path in seen:
            return
        seen.add(path)
        out.append(path)
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError):
            return
        for c in root.iter("compiler"):
            base = path.parent
            if c.get("assetdir"):
                meshdir = texdir = base / c.get("assetdir")
            if c.get("meshdir"):
                meshdir = base / c.get("meshdir")
            if c.get("texturedir"):
                texdir = base / c.get("texturedir")
        for el in root.iter():
            f = el.get("file")
            if f is None:
                continue
            if el.tag == "include":
                visit(path.parent / f, meshdir, texdir)
            elif el.tag in ("mesh", "hfield", "skin"):
                out.append((meshdir or path.parent) / f)
            elif el.tag == "texture":
                out.append((texdir or path.parent) / f)
            else:
                out.append(path.parent / f)

    visit(Path(xml_path).resolve(), None, None)
    return out


def model_hash(xml_path: "str | os.PathLike[str]", extra: str = "") -> str:
    """SHA-256 (16 hex digits) of the MJCF, its assets and ``extra`` (the robot TOML's text)."""
    h = hashlib.sha256()
    for p in model_files(xml_path):
        h.update(str(p.name).encode())
        try:
            h.update(p.read_bytes())
        except OSError:
            h.update(b"<missing>")
    h.update(extra.encode())
    return h.hexdigest()[:16]


def load(xml_path, robot_toml=None) -> RobotDescription:
    """``describe`` with the overrides read from ``robot_toml`` (a path, a dict or None)."""
    ov: Any = robot_toml if isinstance(robot_toml, dict) else load_overrides(robot_toml)
    return describe(xml_path, ov)


def servo_gain_variant(xml_path: "str | os.PathLike[str]", out_path: "str | os.PathLike[str]", kp_nm_per_rad: dict, robot: Optional[dict] = None, widen_ctrlrange: tuple = ()) -> Path:
    """A physics change kept apart from the author's model: a copy of the MJCF at
    ``xml_path`` (includes flattened, mesh/texture paths made absolute) written to
    ``out_path``, where the position servos of the leg joints of each role in
    ``kp_nm_per_rad`` (``{"knee": 15.0, "ankle_pitch": 10.0, ...}``, both legs)
    have that stiffness kp [N m/rad] (gain and bias, kp (q* - q)), and the servos of
    the roles in ``widen_ctrlrange`` a control range of the joint range widened by
    tau_max / kp on each side (the servo can then exert its torque limit anywhere
    in the joint's range, not only the part kp times the range allows); everything else,
    kv, ctrlrange, force ranges, masses, contacts, timestep, is the author's.
    The input file is never written. ``robot``: the robot TOML's overrides (how
    the leg joints are found). Returns ``out_path``."""
    bad = sorted(set(kp_nm_per_rad) - set(ROLES))
    if bad:
        raise RobotModelError(f"servo_gain_variant: unknown joint role(s) {bad}; the roles are {list(ROLES)}")
    for role, kp in kp_nm_per_rad.items():
        if not (isinstance(kp, (int, float)) and math.isfinite(kp) and kp > 0):
            raise RobotModelError(f"servo_gain_variant: kp for {role!r} must be a finite number > 0, got {kp!r}")
    src = Path(xml_path).resolve()
    out = Path(out_path).resolve()
    if out == src:
        raise RobotModelError(f"servo_gain_variant: {out} is the input model; the variant is written beside it, never over it")
    desc = describe(src, robot)
    spec = mujoco.MjSpec.from_file(str(src))
    for attr in ("meshdir", "texturedir"):
        v = getattr(spec, attr, "")
        if not Path(v).is_absolute():
            setattr(spec, attr, str((src.parent / v).resolve()))
    bad = sorted(set(widen_ctrlrange) - set(ROLES))
    if bad:
        raise RobotModelError(f"servo_gain_variant: unknown joint role(s) {bad} in widen_ctrlrange; the roles are {list(ROLES)}")
    targets = {}
    widen = {}
    for leg in desc.legs.values():
        for role, joint, rng, tau in zip(ROLES, leg.joints, leg.ranges_rad, leg.torque_max_nm):
            if role in kp_nm_per_rad or role in widen_ctrlrange:
                targets[joint] = float(kp_nm_per_rad[role]) if role in kp_nm_per_rad else None
            if role in widen_ctrlrange:
                widen[joint] = (rng, tau)
    found = set()
    for act in spec.actuators:
        if act.target in targets and act.biastype == mujoco.mjtBias.mjBIAS_AFFINE and act.gaintype == mujoco.mjtGain.mjGAIN_FIXED:
            kp = targets[act.target]
            if kp is not None:
                act.gainprm[0] = kp
                act.biasprm[1] = -kp
            if act.target in widen:
                (lo, hi), tau = widen[act.target]
                k = float(act.gainprm[0])
                if hasattr(act, "inheritrange"):
                    act.inheritrange = 0
                act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
                act.ctrlrange = [lo - tau / k, hi + tau / k]
            found.add(act.target)
    missing = sorted(set(targets) - found)
    if missing:
        raise RobotModelError(f"servo_gain_variant: no position servo (fixed gain, affine bias) drives {missing}")
    spec.compile()
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(spec.to_xml())
    return out
