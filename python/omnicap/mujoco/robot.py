"""The multibody robot: its description, state measurement and leg IK.

Any biped MJCF with one free joint and position-servoed legs: what the
controller needs (the root body, the six leg joints per side, the sole
geoms, axis signs, ranges, torque limits, the standing pose, sizes) is read
from the model by ``description.describe``, with the overrides of a robot
TOML (``docs/mujoco/README.md``). The in-house humanoid (``model/humanoid.xml``)
needs none. Actuated non-leg joints hold the standing pose.

Frames: world x forward, y left, z up; units SI (m, s, rad, N, N m).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

SIDES = ("left", "right")
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
MODEL_DIR = Path(__file__).resolve().parent / "model"
HUMANOID_XML = MODEL_DIR / "humanoid.xml"


def cross3(a, b) -> np.ndarray:
    """a x b for 3-vectors (numpy's ``cross`` costs ~15 us a call, this ~1 us)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


# damped-least-squares weights of the leg IK: height first, so that an
# out-of-reach target still lands the sole
_IK_WEIGHTS = np.array([1.0, 1.0, 3.0, 0.3, 0.3, 0.3])
_IK_DAMPING = 1e-6 * np.eye(6)


from .description import RobotDescription, RobotModelError, build_model, describe, load_overrides, topmost_joint  # noqa: E402


@dataclass
class Leg:
    side: str
    site: int
    geom: int  # the first sole geom
    body: int  # the foot body (the sole geoms' body)
    qpos: np.ndarray  # qpos addresses of the 6 leg joints
    dof: np.ndarray  # dof addresses
    act: np.ndarray  # actuator ids
    lower: np.ndarray  # joint limits [rad]
    upper: np.ndarray
    hip_joint: int = 0  # the topmost leg joint (its anchor: the hip)
    length_m: float = 0.0  # topmost leg joint to sole site, leg straight [m]
    geoms: tuple = ()  # every sole geom: contact and load are summed over them
    axis_signs: np.ndarray = None  # +1 / -1 per joint (description.ROLES)
    joints: tuple = ()  # joint ids, per role (description.ROLES)


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise RobotModelError(f"the model has no {kind.name[6:].lower()} named {name!r}")
    return i


class Robot:
    """A biped MJCF with its simulation data and a scratch copy for IK."""

    def __init__(self, xml_path: "str | os.PathLike[str]" = HUMANOID_XML, robot: "dict | str | os.PathLike[str] | None" = None, description: Optional[RobotDescription] = None) -> None:
        """``robot``: the robot TOML's overrides (a path or a dict; ``description``)."""
        if description is None:
            overrides = robot if isinstance(robot, dict) else load_overrides(robot)
            description = describe(xml_path, overrides)
        self.desc = description
        try:
            self.model = build_model(xml_path, description)
        except ValueError as e:  # mujoco raises ValueError for unreadable/invalid XML
            raise RobotModelError(f"{xml_path}: {e}") from e
        m = self.model
        self.xml_path = Path(xml_path)
        self.data = mujoco.MjData(m)
        self.ik = mujoco.MjData(m)
        root = _id(m, mujoco.mjtObj.mjOBJ_BODY, description.root_body)
        free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE and int(m.jnt_bodyid[j]) == root]
        self.root = root
        self.root_qpos = int(m.jnt_qposadr[free[0]])
        self.root_dof = int(m.jnt_dofadr[free[0]])  # qvel[root_dof:+3]: linear velocity (world) [m/s]
        self.mass_kg = float(m.body_subtreemass[self.root])
        # the control period and the physics steps per control tick (never 0)
        self.control_dt_s = description.control_period_s
        self.substeps = description.substeps
        self.standing_qpos = description.standing_qpos.copy()
        self.legs: dict[str, Leg] = {}
        for side in SIDES:
            ld = description.legs[side]
            site = _id(m, mujoco.mjtObj.mjOBJ_SITE, ld.sole_site)
            geoms = tuple(_id(m, mujoco.mjtObj.mjOBJ_GEOM, g) if not g.startswith("#") else int(g[1:]) for g in ld.sole_geoms)
            joints = [_id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in ld.joints]
            acts = [next(a for a in range(m.nu) if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a][0]) == j) for j in joints]
            self.legs[side] = Leg(
                side=side,
                site=site,
                geom=geoms[0],
                body=_id(m, mujoco.mjtObj.mjOBJ_BODY, ld.foot_body),
                qpos=np.array([m.jnt_qposadr[j] for j in joints]),
                dof=np.array([m.jnt_dofadr[j] for j in joints]),
                act=np.array(acts),
                lower=np.array([r[0] for r in ld.ranges_rad]),
                upper=np.array([r[1] for r in ld.ranges_rad]),
                hip_joint=topmost_joint(m, joints),
                length_m=ld.length_m,
                geoms=geoms,
                axis_signs=np.array(ld.axis_signs, dtype=float),
                joints=tuple(joints),
            )
        self.hip_joint = {s: leg.hip_joint for s, leg in self.legs.items()}
        self.floor_geoms = {
            g for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE
        }
        self.sole_geoms = {s: frozenset(leg.geoms) for s, leg in self.legs.items()}
        # actuator -> joint qpos address, for holding the other joints
        self.act_qpos = np.array([m.jnt_qposadr[m.actuator_trnid[a][0]] for a in range(m.nu)])
        self.act_dof = np.array([m.jnt_dofadr[m.actuator_trnid[a][0]] for a in range(m.nu)])
        # the standing pose's servo targets: the actuated non-leg joints hold them
        self.standing_ctrl = self.standing_qpos[self.act_qpos].copy()
        self.kp = np.array([m.actuator_gainprm[a][0] for a in range(m.nu)])
        self.kv = np.array([-m.actuator_biasprm[a][2] for a in range(m.nu)])
        # torque limits: the description's for the legs; the others' forcerange,
        # joint actuatorfrcrange, else unlimited
        fm = []
        for a in range(m.nu):
            j = int(m.actuator_trnid[a][0])
            if m.actuator_forcelimited[a]:
                fm.append(float(m.actuator_forcerange[a][1]))
            elif m.jnt_actfrclimited[j]:
                fm.append(float(m.jnt_actfrcrange[j][1]))
            else:
                fm.append(math.inf)
        self.force_max = np.array(fm)
        for ld, leg in ((description.legs[s], self.legs[s]) for s in SIDES):
            self.force_max[leg.act] = ld.torque_max_nm
        self._f6 = np.zeros(6)  # contact force scratch
        self._jp = np.zeros((3, m.nv))  # IK scratch: site Jacobians
        self._jr = np.zeros((3, m.nv))
        # back-EMF b = tau_stall / omega_noload: the joint's damping (outside the drive's clamp)
        self.back_emf = np.array([m.dof_damping[d] for d in self.act_dof])

    # -- geometry -------------------------------------------------------------
    def sole_half_size_m(self, side: str) -> tuple[float, float]:
        """Half length and half width of the sole rectangle (the description's) [m]."""
        a, b = self.desc.legs[side].sole_half_size_m
        return float(a), float(b)

    # -- measurement ----------------------------------------------------------
    def com(self, data: "mujoco.MjData | None" = None) -> np.ndarray:
        d = self.data if data is None else data
        return d.subtree_com[self.root].copy()

    def com_vel(self) -> np.ndarray:
        mujoco.mj_subtreeVel(self.model, self.data)
        return self.data.subtree_linvel[self.root].copy()

    def sole_pos(self, side: str, data: "mujoco.MjData | None" = None) -> np.ndarray:
        d = self.data if data is None else data
        return d.site_xpos[self.legs[side].site].copy()

    def sole_mat(self, side: str, data: "mujoco.MjData | None" = None) -> np.ndarray:
        d = self.data if data is None else data
        return d.site_xmat[self.legs[side].site].reshape(3, 3).copy()

    def torso_pos(self) -> np.ndarray:
        return self.data.xpos[self.root].copy()

    def torso_mat(self) -> np.ndarray:
        return self.data.xmat[self.root].reshape(3, 3).copy()

    def tilt_rad(self) -> float:
        """Angle between the torso's z axis and the world's z axis."""
        return float(np.arccos(np.clip(self.torso_mat()[2, 2], -1.0, 1.0)))

    def foot_on_floor(self, side: str) -> bool:
        gs = self.sole_geoms[side]
        d = self.data
        for i in range(d.ncon):
            c = d.contact[i]
            if (c.geom1 in gs and c.geom2 in self.floor_geoms) or (c.geom2 in gs and c.geom1 in self.floor_geoms):
                return True
        return False

    def sole_normal_force_n(self, side: str) -> float:
        """Total normal contact force on a sole [N] (a foot force sensor), summed over its geoms."""
        gs = self.sole_geoms[side]
        d = self.data
        total = 0.0
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom1 in gs or c.geom2 in gs:
                mujoco.mj_contactForce(self.model, d, i, f6)
                total += float(f6[0])
        return total

    def sole_cop(self, side: str) -> tuple[float, "np.ndarray | None"]:
        """The sole's measured normal load [N] and centre of pressure (world xy [m];
        None without contact): the contact points weighted by their normal forces
        (a force-sensing sole), over all its geoms."""
        gs = self.sole_geoms[side]
        d = self.data
        f6 = self._f6
        total = 0.0
        mx = my = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom1 in gs or c.geom2 in gs:
                mujoco.mj_contactForce(self.model, d, i, f6)
                fz = float(f6[0]) * abs(float(c.frame[2]))  # the normal force's vertical part
                total += fz
                mx += fz * float(c.pos[0])
                my += fz * float(c.pos[1])
        if total <= 1e-9:
            return 0.0, None
        return total, np.array([mx / total, my / total])

    # -- inverse kinematics ---------------------------------------------------
    def leg_ik(
        self,
        side: str,
        torso_pos: np.ndarray,
        torso_quat: np.ndarray,
        sole_target: np.ndarray,
        sole_yaw_rad: float,
        q0: np.ndarray,
        iters: int = 1,
        data: "mujoco.MjData | None" = None,
        residual: bool = False,
    ) -> tuple[np.ndarray, float]:
        """Joint angles placing the sole site at ``sole_target`` (world) flat with yaw
        ``sole_yaw_rad`` for a root pose (``torso_pos``, ``torso_quat`` wxyz).

        Damped least squares on MuJoCo's site Jacobian, q <- q + J^T (J J^T + l^2 I)^-1 e
        with e = (position error, orientation error 0.5 sum_i x_i cross x_i,des),
        clipped to the joint limits; ``iters`` iterations from ``q0`` (one suffices
        at 1 kHz for a warm start). Returns (q, position error [m] before the
        last update, or after it when ``residual``).
        """
        m = self.model
        d = self.ik if data is None else data
        leg = self.legs[side]
        d.qpos[self.root_qpos : self.root_qpos + 3] = torso_pos
        d.qpos[self.root_qpos + 3 : self.root_qpos + 7] = torso_quat
        q = np.clip(np.array(q0, dtype=float), leg.lower, leg.upper)
        cy, sy = np.cos(sole_yaw_rad), np.sin(sole_yaw_rad)
        r_des = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        jp, jr = self._jp, self._jr
        err = 0.0
        for it in range(iters + (1 if residual else 0)):
            d.qpos[leg.qpos] = q
            mujoco.mj_kinematics(m, d)
            pos = d.site_xpos[leg.site]
            rot = d.site_xmat[leg.site].reshape(3, 3)
            e_p = sole_target - pos
            e_r = 0.5 * (cross3(rot[:, 0], r_des[:, 0]) + cross3(rot[:, 1], r_des[:, 1]) + cross3(rot[:, 2], r_des[:, 2]))
            err = math.sqrt(float(e_p @ e_p))
            if it == iters:
                break
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, jp, jr, leg.site)
            j = _IK_WEIGHTS[:, None] * np.vstack([jp[:, leg.dof], jr[:, leg.dof]])
            e = _IK_WEIGHTS * np.concatenate([e_p, e_r])
            dq = j.T @ np.linalg.solve(j @ j.T + _IK_DAMPING, e)
            q = np.clip(q + dq, leg.lower, leg.upper)
        return q, err

    def com_of_pose(self, torso_pos: np.ndarray, torso_quat: np.ndarray, legs_q: dict[str, np.ndarray]) -> np.ndarray:
        """Whole-body CoM of a pose (the other joints at the standing pose) [m, world]."""
        d = self.ik
        d.qpos[:] = self.standing_qpos
        d.qpos[self.root_qpos : self.root_qpos + 3] = torso_pos
        d.qpos[self.root_qpos + 3 : self.root_qpos + 7] = torso_quat
        for side, q in legs_q.items():
            d.qpos[self.legs[side].qpos] = q
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)
        return d.subtree_com[self.root].copy()


UPRIGHT = np.array([1.0, 0.0, 0.0, 0.0])
