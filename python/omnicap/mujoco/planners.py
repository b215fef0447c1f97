"""Step planners: omnicap's controller and the baselines, on world-frame situations.

Support frame (model.md section 1): origin at the support sole, x forward,
y mirrored for left support so that the swing foot is on +y.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from .control import Plan
from .support import SupportShape

CONTROLLERS = ("exact", "nearest-grid", "one-step", "conventional", "none")
REFERENCES = ("capture-point", "nominal")


def _to_support(p, support: str, support_pos) -> np.ndarray:
    v = np.asarray(p, dtype=float) - np.asarray(support_pos, dtype=float)
    return np.array([v[0], -v[1] if support == "left" else v[1]])


def _to_world(p, support: str, support_pos) -> np.ndarray:
    v = np.array([p[0], -p[1] if support == "left" else p[1]])
    return v + np.asarray(support_pos, dtype=float)


class OmnicapPlanner:
    """omnicap's ``Controller.decide`` (``lookup`` exact or nearest-grid), with the
    decision's CoP (extended model E1) and double-support time (E2).

    The footstep planner's reference landing is, with ``reference="capture-point"``,
    the ICP the model predicts at the touchdown of a step onto it (u = xi_hat(tau(u)),
    eqs. 7, 10-11, clipped to the landing fan: ``OneStepPlanner``'s landing), so that among the inputs of the
    least level the decision takes the one nearest the capture point: the ICP
    then ends inside the new support disk with the largest margin the region
    allows. With ``reference="nominal"`` it is the nominal foothold (the
    paper's Fig. 6 rule, which puts a one-step landing on the region's edge).
    """

    def __init__(self, omnicap_mod, db, lookup: str, config=None, reference: str = "capture-point") -> None:
        if reference not in REFERENCES:
            raise ValueError(f"`reference`: expected one of {', '.join(REFERENCES)}, got {reference!r}")
        self.name = lookup
        self.ctl = omnicap_mod.Controller(db, lookup=lookup)
        self.reference = reference
        self.model = OneStepPlanner(config) if config is not None else None

    def plan(self, com, com_vel, support, support_pos, swing, reference) -> Plan:
        if self.reference == "capture-point" and self.model is not None:
            one = self.model.plan(com, com_vel, support, support_pos, swing, reference)
            if one.landing is not None:
                reference = one.landing
        d = self.ctl.decide(com, com_vel, support=support, support_pos=support_pos, swing=swing, reference=reference)
        if d.outcome in ("balanced", "invalid-input") or d.landing is None:
            return Plan(None, 0.0, d.steps)
        # extended model E1: a CoP choice other than the paper's (choice 0, the
        # disk's point nearest the ICP, which the balance layer's rule keeps)
        # is held for the step
        cop = np.array(d.cop) if d.cop is not None and d.cop_choice else None
        return Plan(np.array(d.landing), float(d.step_duration_s or 0.0), d.steps, cop=cop, double_support_s=float(d.double_support_s or 0.0))


class _ModelPlanner:
    """The LIPM model's pieces the baselines plan with, all omnicap's own
    (``Config.model()``, the Rust ``Model`` and the LIPM simulator's steppers):
    eq. 2's ICP, eq. 7's step duration, eq. 10's ICP at touchdown and eq. 19's
    exact nearest admissible landing, so that the multibody baselines step where
    the LIPM simulator's do."""

    def __init__(self, config) -> None:
        self.model = config.model()
        self.foot = SupportShape(self.model)
        self.omega = self.model.omega0
        self.r_min, self.r_max = self.model.step_length_range_m
        self.th_min, self.th_max = self.model.step_angle_range_rad

    def icp_predicted(self, icp, tau: float) -> np.ndarray:
        """ICP after tau with the CoP at the support foot's point nearest it (eqs. 10-11; a sole's in 2-D)."""
        return np.array(self.model.touchdown_icp(icp, tau))

    def clip_to_fan(self, p) -> np.ndarray:
        """The point of the landing fan (r in [r_min, r_max], theta in [th_min, th_max]) nearest p,
        exactly (``Model.nearest_admissible``)."""
        return np.array(self.model.nearest_admissible(p))

    def tau(self, swing, u) -> float:
        """T(u): eq. 7's duration of a step from ``swing`` onto u [s]."""
        return self.model.step_duration_s(swing, u)

    def support_parts(self, com, com_vel, support, support_pos, swing) -> tuple[np.ndarray, np.ndarray]:
        """The ICP (eq. 2, formed relative to the support foot) and the swing foot, support frame."""
        icp = _to_support(np.asarray(self.model.icp(np.asarray(com, dtype=float) - np.asarray(support_pos, dtype=float), com_vel)), support, (0.0, 0.0))
        return icp, _to_support(swing, support, support_pos)


class OneStepPlanner(_ModelPlanner):
    """Step onto the ICP predicted at touchdown, tau from eq. 7: u = clip(icp(tau(u)))
    (the LIPM simulator's ``one-step`` stepper, ``Model.one_step_landing``)."""

    name = "one-step"

    def plan(self, com, com_vel, support, support_pos, swing, reference) -> Plan:
        icp, sw = self.support_parts(com, com_vel, support, support_pos, swing)
        if self.foot.contains(icp, np.zeros(2)):
            return Plan(None, 0.0, None)
        u = self.model.one_step_landing(icp, sw)
        return Plan(_to_world(u, support, support_pos), self.tau(sw, u), None)


class ConventionalPlanner(_ModelPlanner):
    """Constant step time tau_s (Koolen et al., model.md section 8), made consistent
    with the step it actually takes: the LIPM simulator's ``ConventionalStepper``
    (``Model.conventional_landing``). Every step lasts eq. 7's time for its landing,
    T(u) = |u - s| / v_max + dt_min, so it aims at the ICP predicted for that
    touchdown, u* = clip(icp(tau*)) with tau* = T(u(tau*)), the fixed point sought
    from tau_s on the side the mismatch points to. Where the fixed point is unique
    this is the one-step planner's landing, whatever tau_s."""

    name = "conventional"

    def __init__(self, config, tau_s: float) -> None:
        super().__init__(config)
        if not (math.isfinite(tau_s) and tau_s > 0.0):
            raise ValueError(f"`tau_s`: must be finite and > 0, got {tau_s}")
        self.tau_s = tau_s

    def step_time(self, sw, u) -> float:
        """T(u): eq. 7's duration of a step onto u [s]."""
        return self.tau(sw, u)

    def plan(self, com, com_vel, support, support_pos, swing, reference) -> Plan:
        icp, sw = self.support_parts(com, com_vel, support, support_pos, swing)
        if self.foot.contains(icp, np.zeros(2)):
            return Plan(None, 0.0, None)
        u = self.model.conventional_landing(icp, sw, self.tau_s)
        return Plan(_to_world(u, support, support_pos), self.step_time(sw, u), None)


def make_planner(name: str, config, db, omnicap_mod, tau_s: float, reference: str = "capture-point") -> Optional[object]:
    if name in ("exact", "nearest-grid"):
        return OmnicapPlanner(omnicap_mod, db, name, config, reference)
    if name == "one-step":
        return OneStepPlanner(config)
    if name == "conventional":
        return ConventionalPlanner(config, tau_s)
    if name == "none":
        return None
    raise ValueError(f"`--controller`: expected one of {', '.join(CONTROLLERS)}, got {name!r}")
