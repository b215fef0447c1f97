"""Stand and push experiments on the multibody humanoid (what the commands print)."""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

from . import derive
from .control import Walker
from .planners import make_planner
from .robot import HUMANOID_XML, Robot, cross3
from .support import SupportShape

CONFIG_TOML = HUMANOID_XML.with_suffix(".toml")
PAPER_FORCE_N = (-650.0, -350.0)
PAPER_DURATION_S = 0.001
PAPER_MASS_KG = 2.498
PAPER_EXCHANGES_S = [0.16, 0.37]


def make_robot(model=None, robot=None) -> Robot:
    """The ``Robot`` of the MJCF ``model`` (default: the in-house humanoid) with the
    robot TOML ``robot`` (a path, a dict of overrides, or None)."""
    return Robot(HUMANOID_XML if model is None else model, robot)


def _is_default_model(model) -> bool:
    return model is None or Path(model).resolve() == HUMANOID_XML.resolve()


def config_cache_path(model, robot=None) -> Path:
    """Where the derived configuration of ``model`` is cached: the omnicap cache
    directory, keyed by the hash of the MJCF, its assets, the robot TOML and the
    deriving code."""
    extra = ""
    if isinstance(robot, dict):
        extra = repr(sorted(robot.items()))
    elif robot is not None:
        try:
            extra = Path(robot).read_text(encoding="utf-8")
        except OSError:
            extra = str(robot)
    from .description import model_hash

    # and the code that derives it (the description, the walker, derive): a
    # changed derivation derives anew
    here = Path(__file__).resolve().parent
    for name in ("description.py", "control.py", "derive.py", "robot.py"):
        try:
            extra += (here / name).read_text(encoding="utf-8")
        except OSError:
            pass
    return derive.cache_dir() / f"mujoco-config-{model_hash(model, extra)}.toml"


FEET = ("sole", "disk")


def with_foot(omnicap_mod, cfg, foot: Optional[str], robot_obj: Optional[Robot] = None):
    """``cfg`` with each foot modelled as ``foot``: ``"sole"``, the sole rectangle
    measured from the model (``derive.sole_m``; kept where the configuration has
    one); ``"disk"``, the disk inscribed in the configuration's sole, radius
    min(L, W) / 2 (a disk configuration is kept); None: as it is. Everything else
    stays: the sole-against-disk comparison changes the foot model only."""
    if foot is None:
        return cfg
    if foot not in FEET:
        raise ValueError(f"`foot`: expected one of {', '.join(FEET)}, got {foot!r}")
    sole = cfg.robot.sole
    if foot == "sole":
        if sole is not None:
            return cfg
        out = cfg.copy()
        out.robot.sole = derive.sole_m(robot_obj if robot_obj is not None else make_robot())
        return out
    if sole is None:
        return cfg
    w = round(0.5 * min(sole.length_m, sole.width_m), 6)
    text = cfg.to_toml()
    start = text.index("[robot.sole]")
    end = text.index("\n[", start + 1) + 1
    text = text[:start] + text[end:]
    text = text.replace("[robot]\n", f"[robot]\n# w: radius of the disk that approximates each foot [m]\nfoot_radius_m = {w!r}\n", 1)
    return omnicap_mod.Config.from_toml(text)


def foot_of(cfg) -> dict:
    """The configuration's foot model, for the JSON: the sole rectangle [m], or the disk's radius [m]."""
    s = cfg.robot.sole
    return {"sole_m": [s.length_m, s.width_m]} if s is not None else {"disk_radius_m": cfg.robot.foot_radius_m}


def load_config(omnicap_mod, path: Optional[Path] = None, model=None, robot=None, robot_obj: Optional[Robot] = None, foot: Optional[str] = None):
    """The configuration: the TOML at ``path`` when given; else the in-house
    humanoid's stored one (``model/humanoid.toml``, ``derive`` writes it) for the
    default model; else the one derived from ``model`` (``derive.derive``), cached
    per model file in the omnicap cache directory (``config_cache_path``).
    A ``Config`` given as ``path`` is returned as it is. ``foot``: the foot model
    (``with_foot``), else the configuration's."""
    if foot is not None:
        cfg = load_config(omnicap_mod, path, model, robot, robot_obj)
        return with_foot(omnicap_mod, cfg, foot, robot_obj if robot_obj is not None else make_robot(model, robot))
    if path is not None and not isinstance(path, (str, os.PathLike)):
        return path
    if path is not None:
        return omnicap_mod.Config.load(path)
    if _is_default_model(model) and robot is None:
        return omnicap_mod.Config.load(CONFIG_TOML)
    cache = config_cache_path(model, robot)
    if cache.exists():
        try:
            return omnicap_mod.Config.load(cache)
        except (OSError, ValueError):
            pass
    cfg, _ = derive.derive(robot_obj if robot_obj is not None else make_robot(model, robot), omnicap_mod)
    try:
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_text(cfg.to_toml(), encoding="utf-8")
    except OSError:
        pass  # a read-only cache only costs a re-derivation next time
    return cfg


def model_config(omnicap_mod, zero_step: Optional[str] = None, cop_rings: int = 1, cop_directions: int = 1, double_support_s: float = 0.0, model=None, robot=None, config: Optional[Path] = None, foot: Optional[str] = None):
    """The derived configuration (``load_config``) with the analysis' options: the
    foot model (``with_foot``), the zero-step set and the extended model's CoP
    choices (E1) and double-support time (E2, which needs ``zero_step="capsule"``);
    ``ValueError`` naming the field when invalid."""
    cfg = load_config(omnicap_mod, config, model, robot, foot=foot)
    if zero_step is not None:
        cfg.analysis.zero_step = zero_step
    cfg.analysis.cop.rings = cop_rings
    cfg.analysis.cop.directions = cop_directions
    cfg.robot.double_support_s = double_support_s
    return cfg


# "captured": upright over this last window of the run (torso height and tilt) [s]
SETTLE_WINDOW_S = 0.5


def _upright(robot: Robot, z_stand: float) -> tuple[bool, float, float]:
    h = float(robot.torso_pos()[2])
    tilt = math.degrees(robot.tilt_rad())
    return (h > 0.8 * z_stand and tilt < 30.0), h, tilt


def stand(seconds: float, omnicap_mod, model=None, robot=None, config=None) -> dict:
    """Double support, no push: CoM drift from the start and whether it stayed upright
    (``captured``: upright at every tick of the last ``SETTLE_WINDOW_S``; ``fell_at_s``:
    the first tick it was not). ``model``/``robot``/``config``: the MJCF, the robot
    TOML and the configuration TOML (``load_config``)."""
    if not (math.isfinite(seconds) and 0.0 < seconds <= MAX_RUN_S):
        raise ValueError(f"`seconds`: must be finite, > 0 and at most {MAX_RUN_S:g} s, got {seconds}")
    robot_obj = make_robot(model, robot)
    cfg = load_config(omnicap_mod, config, model, robot, robot_obj)
    robot = robot_obj
    w = Walker(robot, cfg, None, robot.desc.root_height_m)
    half = 0.5 * robot.desc.stance_width_m
    feet = {"left": np.array([0.0, half, 0.0]), "right": np.array([0.0, -half, 0.0])}
    w.place([0.0, 0.0], feet, "right", True)
    m, d = robot.model, robot.data
    c0 = robot.com()
    z_stand = float(robot.torso_pos()[2])
    wall = time.perf_counter()
    cpu = time.process_time()
    dt = robot.control_dt_s
    n = max(1, int(round(seconds / dt)))
    substeps = robot.substeps  # never 0 (description.physics_substeps)
    t0 = float(d.time)
    window_from = n - int(round(SETTLE_WINDOW_S / dt))
    max_drift = 0.0
    fell_at = None
    up_in_window = True
    for i in range(n):
        w.tick(i * dt)
        mujoco.mj_step(m, d, substeps)
        max_drift = max(max_drift, float(np.hypot(*(robot.com()[:2] - c0[:2]))))
        up, _, _ = _upright(robot, z_stand)
        if not up:
            if fell_at is None:
                fell_at = (i + 1) * dt
            if i >= window_from:
                up_in_window = False
    wall = time.perf_counter() - wall
    cpu = time.process_time() - cpu
    return {
        "captured": bool(up_in_window and mujoco_warning(d) is None),
        "fell_at_s": fell_at,
        "simulated_s": round(float(d.time) - t0, 6),
        "steps": w.steps,
        "com_drift_m": float(np.hypot(*(robot.com()[:2] - c0[:2]))),
        "max_com_drift_m": max_drift,
        "seconds": seconds,
        "real_time_factor": seconds / wall,
        "real_time_factor_cpu": seconds / cpu,  # on this process's CPU time (one core), load-independent
        "leg_length_m": robot.desc.leg_length_m,
        "model": robot.desc.name,
    }


def lipm(omnicap_mod, db, dv, at_s: float, controller: str, mass_kg: float, tau_s: float, stance_m: float = 0.10) -> Optional[dict]:
    """omnicap's LIPM simulator on the same configuration and push."""
    if controller == "none":
        return None
    force = [dv[0] * mass_kg / PAPER_DURATION_S, dv[1] * mass_kg / PAPER_DURATION_S]
    toml = f"""name = "mujoco-push"
description = "the MuJoCo humanoid's push on its derived configuration"
[initial]
support = "right"
support_foot_m = [0.0, 0.0]
swing_foot_m = [0.0, {stance_m!r}]
[nominal]
left_m = [0.0, {stance_m!r}]
right_m = [0.0, 0.0]
[[impulse]]
time_s = {at_s!r}
force_n = [{force[0]!r}, {force[1]!r}]
duration_s = {PAPER_DURATION_S!r}
mass_kg = {mass_kg!r}
"""
    r = omnicap_mod.simulate(toml, controller=controller, db=db, tau_s=tau_s)
    return {
        "captured": r["captured"],
        "steps": r["steps"],
        "predicted_steps": r["predicted_steps"],
        "support_exchanges_s": r["support_exchanges_s"],
        "landings": r["landings"],
    }


# a run that has not come to rest by then is failed: it is extended past
# ``duration_s`` only this long [s]
REST_CAP_S = 4.0
# at rest: over the last REST_WINDOW_S of the run the CoM slower than
# REST_SPEED_FRAC sqrt(g z0) and the ICP in P0, at every tick
REST_WINDOW_S = 0.5
REST_SPEED_FRAC = 0.05
# the largest push accepted, |dv| [m/s]: 2 m/s is 5000 N for 1 ms on this
# 2.5 kg robot (200 g), over 2.5 times the largest push the LIPM captures with
# any step (0.76 m/s); beyond it the contact solver's impulses exceed what a
# 1 kHz controller can meet and MuJoCo's solver goes unstable
DV_MAX_MPS = 2.0
PUSH_POINTS = ("torso", "com")
MAX_STEPS = 10  # the walker's step limit: a run that needs more has failed
MAX_RUN_S = 3600.0  # the longest time argument accepted [s], as omnicap's LIPM simulator
# MuJoCo's warnings that make a run void (the state was reset or is garbage)
_FATAL_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADCTRL,
)


def mujoco_warning(data) -> Optional[str]:
    """The first of MuJoCo's instability warnings raised on ``data`` (``"bad QACC"``,
    ...), or None."""
    for w in _FATAL_WARNINGS:
        if data.warning[int(w)].number > 0:
            return {"mjWARN_BADQPOS": "bad QPOS (instability)", "mjWARN_BADQVEL": "bad QVEL (instability)", "mjWARN_BADQACC": "bad QACC (instability)", "mjWARN_BADCTRL": "bad CTRL"}[w.name]
    return None


def apply_push(robot: Robot, force, push_at: str, com) -> None:
    """The push's force on the torso body: through the torso body's CoM (``"torso"``,
    where MuJoCo's ``xfrc_applied`` acts), or through the whole-body CoM ``com``
    (``"com"``: the force's moment about the torso body's CoM added as a torque,
    so that the push gives no angular momentum about the whole-body CoM)."""
    d = robot.data
    d.xfrc_applied[robot.root, :3] = force
    d.xfrc_applied[robot.root, 3:] = cross3(np.asarray(com) - d.xipos[robot.root], force) if push_at == "com" else 0.0


def in_p0(walker: Walker, robot: Robot, icp) -> bool:
    """The ICP in the configuration's zero-step set P0 for the soles on the floor:
    ``disk``, inside a grounded foot (within w of its centre, or inside its sole
    rectangle); ``capsule``, inside the hull of both (both down), else inside the
    support foot."""
    foot = walker.foot
    if walker.swing is not None or walker.hold is not None:
        return foot.contains(icp, walker.support_pos)
    a, b = robot.sole_pos("right")[:2], robot.sole_pos("left")[:2]
    if walker.zero_step == "capsule":
        return foot.hull_contains(icp, a, b)
    return foot.contains(icp, a) or foot.contains(icp, b)


def push(dv, omnicap_mod, controller: str = "exact", at_s: float = 0.0, duration_s: float = 3.0, tau_s: float = 0.32, settle_s: float = 0.5, render_dir: Optional[Path] = None, reference: str = "capture-point", config=None, push_at: str = "torso", rest_cap_s: float = REST_CAP_S, max_steps: int = MAX_STEPS, model=None, robot=None) -> dict:
    """Standing on the right foot (left lifted at (0, 0.10)), pushed so that the CoM
    velocity changes by ``dv`` [m/s] (force dv m / 1 ms for 1 ms), at the torso
    (``push_at="torso"``: the force through the torso body's CoM, as real pushes
    land, which also gives the robot angular momentum) or at the whole-body CoM
    (``"com"``: the LIPM's push, no angular momentum about the CoM). ``config``:
    the analysis (``model_config``; default the derived configuration, the paper's model).

    Recovered (``captured``) means upright and at rest: over the last 0.5 s of
    the run the CoM slower than 0.05 sqrt(g z0) and the ICP in P0 at every tick.
    The run lasts ``duration_s`` after the push and is extended until at rest,
    up to ``rest_cap_s`` more; the walker's step limit (10) is a failure, as are
    MuJoCo's instability warnings (``failure`` names the reason)."""
    if push_at not in PUSH_POINTS:
        raise ValueError(f"`push_at`: expected one of {', '.join(PUSH_POINTS)}, got {push_at!r}")
    if not all(math.isfinite(x) for x in dv) or math.hypot(*dv) > DV_MAX_MPS:
        raise ValueError(f"`dv`: |dv| must be finite and at most {DV_MAX_MPS} m/s, got {list(dv)}")
    for name, x, lo_ok in (("at_s", at_s, True), ("duration_s", duration_s, False), ("tau_s", tau_s, False), ("settle_s", settle_s, True), ("rest_cap_s", rest_cap_s, True)):
        if not (math.isfinite(x) and (x >= 0.0 if lo_ok else x > 0.0) and x <= MAX_RUN_S):
            raise ValueError(f"`{name}`: must be finite, {'>=' if lo_ok else '>'} 0 and at most {MAX_RUN_S:g} s, got {x}")
    robot_obj = make_robot(model, robot)
    cfg = load_config(omnicap_mod, config, model, robot, robot_obj)
    robot = robot_obj
    db = derive.database(cfg, omnicap_mod)
    planner = make_planner(controller, cfg, db, omnicap_mod, tau_s, reference)
    desc = robot.desc
    w = Walker(robot, cfg, planner, desc.root_height_m, lift_m=desc.lift_m, max_steps=max_steps)
    feet = {"right": np.zeros(3), "left": np.array([0.0, desc.stance_width_m, desc.start_lift_m])}
    w.place([0.0, 0.0], feet, "right", False)
    m, d = robot.model, robot.data
    substeps = robot.substeps  # never 0 (description.physics_substeps)
    dt = robot.control_dt_s  # the control period [s]
    z_stand = float(robot.torso_pos()[2])
    rest_speed = REST_SPEED_FRAC * math.sqrt(cfg.robot.gravity_mps2 * cfg.robot.com_height_m)
    # settle on one foot (no planner), then t = 0
    planner_saved, w.planner = w.planner, None
    for i in range(int(round(settle_s / dt))):
        w.tick(i * dt - settle_s)
        mujoco.mj_step(m, d, substeps)
    w.planner = planner_saved
    # the push lasts 1 ms, or one control tick where that is longer (the force is
    # applied per tick): the impulse is m dv either way
    push_s = max(PAPER_DURATION_S, dt)
    force = np.array([dv[0], dv[1], 0.0]) * robot.mass_kg / push_s
    n_min = int(round((at_s + duration_s) / dt))
    n_max = n_min + int(round(rest_cap_s / dt))
    n_window = int(round(REST_WINDOW_S / dt))
    leg_dofs = np.concatenate([robot.legs[s].dof for s in ("left", "right")])
    omega_n = derive.leg_no_load_speed_radps(robot)
    overspeed = 0
    max_leg_speed = 0.0
    fell_at = None
    failure = None
    max_tilt = 0.0
    predicted_at_push = None
    rest_ticks = 0  # consecutive ticks at rest (CoM slow, ICP in P0)
    rec = None
    if render_dir is not None:
        from .render import Recorder

        rec = Recorder(robot, Path(render_dir))
    failure = None if mujoco_warning(d) is None else f"MuJoCo: {mujoco_warning(d)} while settling"
    wall = time.perf_counter()
    cpu = time.process_time()
    i = -1
    for i in range(n_max if failure is None else 0):
        t = i * dt
        w.tick(t)
        vel = w.last_vel
        if rec is not None:
            rec.frame(t, w.last_icp, w.rec.landings)
        if at_s <= t < at_s + push_s - 1e-9:
            apply_push(robot, force, push_at, w.last_com)
        else:
            d.xfrc_applied[robot.root, :] = 0.0
        if t > at_s and float(np.linalg.norm(vel)) < rest_speed and in_p0(w, robot, w.last_icp):
            rest_ticks += 1
        else:
            rest_ticks = 0
        mujoco.mj_step(m, d, substeps)
        qd = np.abs(d.qvel[leg_dofs])
        overspeed += int(np.count_nonzero(qd > omega_n))
        max_leg_speed = max(max_leg_speed, float(qd.max()))
        warn = mujoco_warning(d)
        if warn is not None:
            failure = f"MuJoCo: {warn} at {t + dt:.3f} s"
            break
        if predicted_at_push is None and t > at_s and w.rec.plans:
            predicted_at_push = w.rec.first_plan_steps
        up, h, tilt = _upright(robot, z_stand)
        max_tilt = max(max_tilt, tilt)
        if not up and fell_at is None:
            fell_at = t + dt
            failure = "fell"
            break
        if w.rec.step_limit:
            failure = f"step limit ({w.max_steps} steps)"
            break
        if i + 1 >= n_min and rest_ticks >= n_window:
            break
    wall = time.perf_counter() - wall
    cpu = time.process_time() - cpu
    if w.planner is not None and w.rec.plans == 0:
        # the ICP never left the support disk: omnicap's N is 0 (P0)
        predicted_at_push = 0
    sim_s = (i + 1) * dt
    up, _, _ = _upright(robot, z_stand)
    at_rest = failure is None and rest_ticks >= n_window
    if failure is None and not at_rest:
        failure = f"not at rest {rest_cap_s:g} s after the run's end"
    rendered = rec.finish() if rec is not None else None
    com_speed = float(np.linalg.norm(robot.com_vel()))
    return {
        "rendered": rendered,
        "controller": controller,
        "reference": reference if controller in ("exact", "nearest-grid") else None,
        "dv_mps": [float(dv[0]), float(dv[1])],
        "at_s": at_s,
        "push_at": push_at,
        "captured": bool(up and at_rest and failure is None),
        "at_rest": bool(at_rest),
        "final_com_speed_mps": com_speed,
        "failure": failure,
        "fell_at_s": fell_at,
        "simulated_s": round(sim_s, 4),
        "steps": w.steps,
        "predicted_steps": predicted_at_push,
        "support_exchanges_s": [round(x - at_s, 4) for x in w.rec.support_exchanges_s],
        "landings": w.rec.landings,
        "lift_offs_s": [round(x - at_s, 4) for x in w.rec.lift_offs_s],
        "held_cops": w.rec.held_cops,
        "plans": w.rec.plans,
        "replans": w.rec.replans,
        "max_tilt_deg": max_tilt,
        "max_leg_joint_speed_radps": max_leg_speed,
        "leg_no_load_speed_radps": omega_n,
        "leg_overspeed_fraction": overspeed / max(1, (i + 1) * len(leg_dofs)),
        "real_time_factor": sim_s / wall,
        "real_time_factor_cpu": sim_s / cpu,  # on this process's CPU time (one core), load-independent
        "lipm": lipm(omnicap_mod, db, dv, at_s, controller, robot.mass_kg, tau_s, desc.stance_width_m),
        "config": cfg.name,
        "model": {
            "zero_step": str(cfg.analysis.zero_step),
            "cop_rings": cfg.analysis.cop.rings,
            "cop_directions": cfg.analysis.cop.directions,
            "double_support_s": cfg.robot.double_support_s,
            "foot": foot_of(cfg),
        },
    }


def push_table(omnicap_mod, model=None, robot=None, config=None, fractions=(0.1, 0.2, 0.3), directions: int = 8, controllers=("exact", "none", "one-step"), duration_s: float = 2.0, push_at: str = "torso") -> dict:
    """The push sequence of a robot: ``directions`` directions x |dv| = f sqrt(g z0)
    for f in ``fractions``, each controller: per push whether it was recovered,
    the steps taken against omnicap's predicted N, and the LIPM's prediction (the
    push's ``lipm``); and the pushes the ankles alone (``none``) hold that a
    stepping controller lets fall."""
    robot_obj = make_robot(model, robot)
    cfg = load_config(omnicap_mod, config, model, robot, robot_obj)
    scale = math.sqrt(cfg.robot.gravity_mps2 * cfg.robot.com_height_m)
    rows = []
    for k in range(directions):
        th = 2 * math.pi * k / directions
        for f in fractions:
            mag = f * scale
            dv = (mag * math.cos(th), mag * math.sin(th))
            row = {"direction_deg": round(math.degrees(th), 3), "fraction": f, "dv_mps": [dv[0], dv[1]], "runs": {}}
            for c in controllers:
                r = push(dv, omnicap_mod, controller=c, duration_s=duration_s, config=cfg, push_at=push_at, model=model, robot=robot)
                lp = r["lipm"]
                row["runs"][c] = {
                    "captured": r["captured"], "failure": r["failure"], "fell_at_s": r["fell_at_s"], "steps": r["steps"], "predicted_steps": r["predicted_steps"],
                    "lipm_captured": None if lp is None else lp["captured"], "lipm_steps": None if lp is None else lp["steps"], "lipm_predicted_steps": None if lp is None else lp["predicted_steps"],
                }
            rows.append(row)
    summary = {c: {"recovered": sum(1 for r in rows if r["runs"][c]["captured"]), "pushes": len(rows)} for c in controllers}
    for c in controllers:
        if c != "none":
            rec = [r["runs"][c] for r in rows if r["runs"][c]["captured"]]
            summary[c]["steps_equal_predicted"] = sum(1 for x in rec if x["predicted_steps"] == x["steps"] or (x["predicted_steps"] is None and x["steps"] == 0))
            summary[c]["lipm_recovered"] = sum(1 for r in rows if r["runs"][c]["lipm_captured"])
            if "none" in controllers:
                summary[c]["none_holds_it_falls"] = [[r["direction_deg"], r["fraction"]] for r in rows if r["runs"]["none"]["captured"] and not r["runs"][c]["captured"]]
    return {"model": robot_obj.desc.name, "scale_mps": scale, "fractions": list(fractions), "directions": directions, "controllers": list(controllers), "rows": rows, "summary": summary, "config": cfg.to_toml()}


def push_table_text(t: dict) -> str:
    """``push_table`` as a markdown table: per push, each controller's outcome as
    R (recovered) or F, steps taken / predicted, and the LIPM's outcome."""
    cs = t["controllers"]
    head = "| dir (deg) | dv/sqrt(g z0) | |dv| (m/s) | " + " | ".join(f"{c}: recovered, steps/predicted, LIPM" for c in cs) + " |"
    lines = [head, "|" + "---|" * (3 + len(cs))]
    for r in t["rows"]:
        cells = []
        for c in cs:
            x = r["runs"][c]
            lip = "" if x["lipm_captured"] is None else f", LIPM {'R' if x['lipm_captured'] else 'F'} {x['lipm_steps']}"
            cells.append(f"{'R' if x['captured'] else 'F'}, {x['steps']}/{x['predicted_steps']}{lip}")
        lines.append(f"| {r['direction_deg']:.0f} | {r['fraction']:.1f} | {math.hypot(*r['dv_mps']):.3f} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def fig6_dv(mass_kg: float) -> tuple[float, float]:
    """The paper's push (-650, -350) N for 1 ms on a 2.498 kg robot, scaled to ``mass_kg``:
    the same force per mass, hence the same dv = F dt / m_paper = (-0.260, -0.140) m/s."""
    f = np.array(PAPER_FORCE_N) * (mass_kg / PAPER_MASS_KG)
    dv = f * PAPER_DURATION_S / mass_kg
    return float(dv[0]), float(dv[1])


# the fixed push grid of the sweep's report: |dv| from GRID_MIN_MPS to
# GRID_MAX_MPS by SCAN_STEP_MPS in every direction (a subset of the coarse scan)
SCAN_STEP_MPS = 0.05
GRID_MIN_MPS = 0.1
GRID_MAX_MPS = 0.6


def scan_bisect(ok, dv_max_mps: float, scan_step_mps: float, iters: int) -> dict:
    """The largest |dv| recovered below the first failure, found as the Rust sweep
    finds it: a coarse scan of every |dv| = k ``scan_step_mps`` up to ``dv_max_mps``
    (which also detects a non-monotone direction, a success above the first
    failure), then ``iters`` bisection steps between the last success below the
    first failure and that failure. ``ok(|dv|)``: recovered."""
    n = int(round(dv_max_mps / scan_step_mps))
    mags = [round(k * scan_step_mps, 10) for k in range(1, n + 1)]
    first_failure = None
    largest_success = 0.0
    for mag in mags:
        if ok(mag):
            largest_success = mag
        elif first_failure is None:
            first_failure = mag
    out = {"first_failure_mps": first_failure, "largest_success_mps": largest_success, "monotonic": first_failure is None or largest_success < first_failure}
    if first_failure is None:
        return {"max_dv_mps": mags[-1] if mags else 0.0, "saturated": True, **out}
    lo, hi = first_failure - scan_step_mps, first_failure
    if lo < 1e-12:
        lo = 0.0
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return {"max_dv_mps": lo, "saturated": False, **out}


def _sweep_direction(args) -> dict:
    """One direction of ``sweep``: per push point and controller the scan and
    bisection with every humanoid run's outcome, and the LIPM's."""
    k, directions, controllers, push_points, iters, dv_max_mps, duration_s, tau_s, *rest = args
    model, robot, config, foot = rest if rest else (None, None, None, None)
    import omnicap as omnicap_mod

    cpu0 = time.process_time()
    cfg = load_config(omnicap_mod, config, model, robot, foot=foot)
    db = derive.database(cfg, omnicap_mod)
    robot_obj = make_robot(model, robot)
    mass = robot_obj.mass_kg
    stance = robot_obj.desc.stance_width_m
    th = 2 * math.pi * k / directions
    u = (math.cos(th), math.sin(th))
    row: dict = {"direction_deg": math.degrees(th), "humanoid": {}, "lipm": {}, "runs": {}}
    for at in push_points:
        row["humanoid"][at], row["runs"][at] = {}, {}
        for c in controllers:
            runs: list = []

            def ok(mag: float, c=c, at=at, runs=runs) -> bool:
                r = push((mag * u[0], mag * u[1]), omnicap_mod, controller=c, duration_s=duration_s, tau_s=tau_s, push_at=at, model=model, robot=robot, config=cfg)
                runs.append({"dv_mps": mag, "captured": r["captured"], "steps": r["steps"], "predicted_steps": r["predicted_steps"], "failure": r["failure"]})
                return bool(r["captured"])

            row["humanoid"][at][c] = scan_bisect(ok, dv_max_mps, SCAN_STEP_MPS, iters)
            row["runs"][at][c] = runs
    for c in controllers:
        if c != "none":
            row["lipm"][c] = scan_bisect(lambda mag, c=c: bool(lipm(omnicap_mod, db, (mag * u[0], mag * u[1]), 0.0, c, mass, tau_s, stance)["captured"]), dv_max_mps, SCAN_STEP_MPS, iters + 4)
    row["cpu_s"] = time.process_time() - cpu0
    return row


def _on_grid(mag: float) -> bool:
    return GRID_MIN_MPS - 1e-9 <= mag <= GRID_MAX_MPS + 1e-9 and abs(mag / SCAN_STEP_MPS - round(mag / SCAN_STEP_MPS)) < 1e-6


def predicted_n(run: dict, ankle_limit_mps: float) -> Optional[int]:
    """omnicap's N for a sweep run: the decision's, or 0 where the push leaves the
    ICP inside the support foot (|dv| below the ankles' limit in its direction,
    ``SupportShape.ankle_limit_mps``: w omega0 for the disk; no decision is needed)."""
    if run["predicted_steps"] is None and run["steps"] == 0 and run["dv_mps"] < ankle_limit_mps:
        return 0
    return run["predicted_steps"]


def summarize(rows: list, controllers, push_points, omega0: Optional[float] = None, w: Optional[float] = None, foot: Optional[SupportShape] = None) -> dict:
    """The sweep's figures per push point: mean largest recoverable |dv| per
    controller, the humanoid/LIPM ratio for exact, exact against the baselines,
    and on the fixed grid how often omnicap's predicted N equals the steps taken,
    and whether a push the ankles alone hold makes omnicap fall. With ``omega0``
    a push that leaves the ICP in the support foot predicts N = 0: the foot is
    ``foot`` (its ankle limit per direction), else the disk of radius ``w``."""

    def n_of(x, direction_deg: float) -> Optional[int]:
        if not omega0:
            return x["predicted_steps"]
        lim = foot.ankle_limit_mps(omega0, math.radians(direction_deg)) if foot is not None else (w or 0.0) * omega0
        return predicted_n(x, lim)

    out: dict = {}
    lipm_exact = [r["lipm"]["exact"]["max_dv_mps"] for r in rows] if "exact" in controllers else []
    for at in push_points:
        s: dict = {"mean_max_dv_mps": {c: sum(r["humanoid"][at][c]["max_dv_mps"] for r in rows) / len(rows) for c in controllers}}
        s["non_monotone_directions"] = {c: sum(1 for r in rows if not r["humanoid"][at][c]["monotonic"]) for c in controllers}
        if "exact" in controllers:
            hum = [r["humanoid"][at]["exact"]["max_dv_mps"] for r in rows]
            ratios = [h / l for h, l in zip(hum, lipm_exact) if l > 0]
            s["mean_ratio_humanoid_over_lipm_exact"] = sum(ratios) / len(ratios) if ratios else None
            s["ratio_of_means_humanoid_over_lipm_exact"] = (sum(hum) / sum(lipm_exact)) if sum(lipm_exact) > 0 else None
            for base in ("one-step", "conventional", "nearest-grid"):
                if base in controllers:
                    s[f"exact_at_least_{base}_directions"] = sum(1 for r in rows if r["humanoid"][at]["exact"]["max_dv_mps"] >= r["humanoid"][at][base]["max_dv_mps"] - 1e-9)
            grid = [(x, r["direction_deg"]) for r in rows for x in r["runs"][at]["exact"] if _on_grid(x["dv_mps"])]
            rec = [(x, d) for x, d in grid if x["captured"]]
            s["grid_exact"] = {"pushes": len(grid), "recovered": len(rec), "predicted_equals_taken": sum(1 for x, d in rec if n_of(x, d) == x["steps"])}
            s["grid_exact"]["by_steps_taken"] = {str(n): [sum(1 for x, _ in rec if x["steps"] == n), sum(1 for x, d in rec if x["steps"] == n and n_of(x, d) == n)] for n in sorted({x["steps"] for x, _ in rec})}
            if "none" in controllers:
                bad = []
                for r in rows:
                    held = {x["dv_mps"] for x in r["runs"][at]["none"] if x["captured"] and _on_grid(x["dv_mps"])}
                    bad += [[r["direction_deg"], x["dv_mps"]] for x in r["runs"][at]["exact"] if _on_grid(x["dv_mps"]) and x["dv_mps"] in held and not x["captured"]]
                s["none_holds_exact_falls"] = bad
        out[at] = s
    if lipm_exact:
        out["lipm_mean_max_dv_mps"] = {c: sum(r["lipm"][c]["max_dv_mps"] for r in rows) / len(rows) for c in controllers if c != "none"}
    return out


def _foot_shape(omnicap_mod, foot: dict, base_cfg) -> SupportShape:
    """The SupportShape of a sweep's ``foot`` entry (``foot_of``) on ``base_cfg``."""
    cfg = base_cfg.copy()
    if "sole_m" in foot:
        cfg.robot.sole = tuple(foot["sole_m"])
        return SupportShape(cfg.model())
    return SupportShape(with_foot(omnicap_mod, cfg, "disk").model())


def compare_feet(omnicap_mod, sole: dict, disk: dict) -> dict:
    """The sole model against the disk on the same pushes: two ``sweep`` results
    (the same directions and push points; ``exact`` and ``none`` in both), per
    push point and direction the largest push exact recovers with each foot, the
    ankles' (``none``) and the LIPM's, and on the fixed push grid per foot how
    often the predicted N equals the steps taken, and, of the grid pushes the
    ankles alone hold, how many exact steps on and how many it lets fall.
    ``ValueError`` naming what differs when the sweeps do not match."""
    for name, r in (("sole", sole), ("disk", disk)):
        for key in ("directions", "push_points", "controllers", "rows", "foot"):
            if not isinstance(r, dict) or key not in r:
                raise ValueError(f"the {name} file is not a sweep's JSON: no `{key}`")
    for key in ("directions", "push_points", "grid_mps", "duration_s", "iterations"):
        if sole.get(key) != disk.get(key):
            raise ValueError(f"the sweeps differ in `{key}`: {sole.get(key)!r} (sole) against {disk.get(key)!r} (disk)")
    for name, r in (("sole", sole), ("disk", disk)):
        missing = [c for c in ("exact", "none") if c not in r["controllers"]]
        if missing:
            raise ValueError(f"the {name} sweep has no {', '.join(missing)} runs (give `--controllers exact,none`)")
    if "sole_m" not in sole.get("foot", {}) or "disk_radius_m" not in disk.get("foot", {}):
        raise ValueError(f"expected a sole sweep and a disk sweep, got feet {sole.get('foot')!r} and {disk.get('foot')!r}")
    base = omnicap_mod.Config.load(CONFIG_TOML)
    rb = base.robot
    omega0 = math.sqrt(rb.gravity_mps2 / rb.com_height_m)
    shapes = {"sole": _foot_shape(omnicap_mod, sole["foot"], base), "disk": _foot_shape(omnicap_mod, disk["foot"], base)}
    out: dict = {"foot": {"sole": sole["foot"], "disk": disk["foot"]}, "push_points": list(sole["push_points"]), "directions": []}
    for rs, rd in zip(sole["rows"], disk["rows"]):
        d = {"direction_deg": rs["direction_deg"], "lipm_exact_mps": {"sole": rs["lipm"]["exact"]["max_dv_mps"], "disk": rd["lipm"]["exact"]["max_dv_mps"]}}
        for at in sole["push_points"]:
            # (the ankles' balance layer keeps its CoP on the foot model too: the disk's
            # ankles hold less than the sole's)
            d[at] = {r: {"sole": rs["humanoid"][at][c]["max_dv_mps"], "disk": rd["humanoid"][at][c]["max_dv_mps"]} for r, c in (("exact_mps", "exact"), ("none_mps", "none"))}
        out["directions"].append(d)
    summary: dict = {}
    for at in sole["push_points"]:
        summary[at] = {}
        for name, r in (("sole", sole), ("disk", disk)):
            shape = shapes[name]
            grid = held = stepped = fell = match = rec = 0
            stepped_at: list = []
            for row in r["rows"]:
                lim = shape.ankle_limit_mps(omega0, math.radians(row["direction_deg"]))
                ankles = {x["dv_mps"] for x in row["runs"][at]["none"] if x["captured"] and _on_grid(x["dv_mps"])}
                for x in row["runs"][at]["exact"]:
                    if not _on_grid(x["dv_mps"]):
                        continue
                    grid += 1
                    if x["captured"]:
                        rec += 1
                        match += predicted_n(x, lim) == x["steps"]
                    if x["dv_mps"] in ankles:
                        held += 1
                        if x["steps"] > 0:
                            stepped += 1
                            stepped_at.append([row["direction_deg"], x["dv_mps"]])
                        if not x["captured"]:
                            fell += 1
            summary[at][name] = {
                "mean_exact_mps": sum(d[at]["exact_mps"][name] for d in out["directions"]) / len(out["directions"]),
                "grid_pushes": grid,
                "grid_recovered": rec,
                "predicted_equals_taken": match,
                "ankles_hold": held,
                "ankles_hold_exact_steps": stepped,
                "ankles_hold_exact_steps_at": stepped_at,
                "ankles_hold_exact_falls": fell,
            }
        for name in ("sole", "disk"):
            summary[at][name]["mean_none_mps"] = sum(d[at]["none_mps"][name] for d in out["directions"]) / len(out["directions"])
        # what the disk throws away: the grid pushes the real sole's ankles hold (the
        # sole sweep's ``none``) on which the disk model steps, and lets fall
        held_by_sole = steps = falls = 0
        for rs, rd in zip(sole["rows"], disk["rows"]):
            ankles = {x["dv_mps"] for x in rs["runs"][at]["none"] if x["captured"] and _on_grid(x["dv_mps"])}
            for x in rd["runs"][at]["exact"]:
                if _on_grid(x["dv_mps"]) and x["dv_mps"] in ankles:
                    held_by_sole += 1
                    steps += x["steps"] > 0
                    falls += not x["captured"]
        summary[at]["sole_ankles_hold"] = {"pushes": held_by_sole, "disk_exact_steps": steps, "disk_exact_falls": falls}
    summary["lipm_mean_exact_mps"] = {name: sum(d["lipm_exact_mps"][name] for d in out["directions"]) / len(out["directions"]) for name in ("sole", "disk")}
    out["summary"] = summary
    return out


def compare_feet_markdown(c: dict) -> str:
    """``compare_feet``'s tables, as docs/mujoco/README.md shows them."""
    lines = []
    pts = c["push_points"]
    head = "| direction (deg) | " + " | ".join(f"{at}: exact, sole | {at}: exact, disk | {at}: ankles, sole | {at}: ankles, disk" for at in pts) + " | LIPM exact, sole | LIPM exact, disk |"
    lines += [head, "|---" * (1 + 4 * len(pts) + 2) + "|"]
    for d in c["directions"]:
        cells = [f"{d[at]['exact_mps']['sole']:.3f} | {d[at]['exact_mps']['disk']:.3f} | {d[at]['none_mps']['sole']:.3f} | {d[at]['none_mps']['disk']:.3f}" for at in pts]
        lines.append(f"| {d['direction_deg']:.0f} | " + " | ".join(cells) + f" | {d['lipm_exact_mps']['sole']:.3f} | {d['lipm_exact_mps']['disk']:.3f} |")
    s = c["summary"]
    cells = [f"**{s[at]['sole']['mean_exact_mps']:.3f}** | **{s[at]['disk']['mean_exact_mps']:.3f}** | {s[at]['sole']['mean_none_mps']:.3f} | {s[at]['disk']['mean_none_mps']:.3f}" for at in pts]
    lines.append("| mean | " + " | ".join(cells) + f" | {s['lipm_mean_exact_mps']['sole']:.3f} | {s['lipm_mean_exact_mps']['disk']:.3f} |")
    lines += ["", "| push at | foot | grid pushes recovered | predicted N = steps taken | grid pushes the ankles hold | of those, exact steps | of those, exact falls |", "|---|---|---|---|---|---|---|"]
    for at in pts:
        for name in ("sole", "disk"):
            x = s[at][name]
            pct = f" ({100.0 * x['predicted_equals_taken'] / x['grid_recovered']:.0f} %)" if x["grid_recovered"] else ""
            lines.append(f"| {at} | {name} | {x['grid_recovered']} of {x['grid_pushes']} | {x['predicted_equals_taken']} of {x['grid_recovered']}{pct} | {x['ankles_hold']} | {x['ankles_hold_exact_steps']} | {x['ankles_hold_exact_falls']} |")
    lines += ["", "| push at | grid pushes the sole's ankles hold | the disk model steps on | and lets fall |", "|---|---|---|---|"]
    for at in pts:
        x = s[at]["sole_ankles_hold"]
        lines.append(f"| {at} | {x['pushes']} | {x['disk_exact_steps']} | {x['disk_exact_falls']} |")
    return "\n".join(lines)


def sweep_jobs(jobs: int, directions: int) -> int:
    """Worker processes used: min(jobs, directions, the machine's cores)."""
    return max(1, min(jobs, directions, os.cpu_count() or 1))


def sweep(directions: int, omnicap_mod, controllers=("exact", "nearest-grid", "one-step", "conventional", "none"), iters: int = 3, dv_max_mps: float = 0.8, duration_s: float = 1.0, tau_s: float = 0.32, jobs: int = 1, push_points=PUSH_POINTS, progress=None, model=None, robot=None, config=None, foot: Optional[str] = None) -> dict:
    """Per push direction (CoM velocity change at angle 2 pi k / directions from +x),
    the largest recoverable |dv| [m/s] for each controller on the humanoid, for
    each push point, and omnicap's LIPM simulator's for the same configuration
    (``scan_bisect``: a coarse scan by 0.05 m/s, then ``iters`` bisection steps).
    Every run lasts ``duration_s`` after the push, extended until at rest (up to
    ``REST_CAP_S``). Deterministic: every run is, and the worker processes
    (``sweep_jobs``) only split the directions. ``progress(done, total, row)``
    is called as each direction finishes. ``model``/``robot``/``config``: paths of the
    MJCF, the robot TOML and the configuration TOML (they reach the workers);
    ``foot``: the foot model (``with_foot``: ``"sole"`` or ``"disk"``), else the
    configuration's."""
    wall = time.perf_counter()
    cfg = load_config(omnicap_mod, config, model, robot, foot=foot)  # derived and cached once, before the workers
    derive.database(cfg, omnicap_mod)  # solved and cached once, before the workers load it
    # the eight directions at multiples of 45 degrees first (where the count allows),
    # so that a sweep cut short still covers the compass
    stride = directions // 8 if directions % 8 == 0 and directions >= 8 else 1
    order = sorted(range(directions), key=lambda k: (k % stride != 0, k))
    paths = tuple(None if x is None else (x if isinstance(x, dict) else str(x)) for x in (model, robot, config))
    work = [(k, directions, tuple(controllers), tuple(push_points), iters, dv_max_mps, duration_s, tau_s, *paths, foot) for k in order]
    n_jobs = sweep_jobs(jobs, directions)
    rows: list = [None] * directions
    done = 0
    if n_jobs > 1:
        import multiprocessing

        with multiprocessing.get_context("spawn").Pool(n_jobs) as pool:
            for row in pool.imap_unordered(_sweep_direction, work, chunksize=1):
                k = int(round(row["direction_deg"] * directions / 360.0))
                rows[k] = row
                done += 1
                if progress is not None:
                    progress(done, directions, row)
    else:
        for w in work:
            rows[w[0]] = _sweep_direction(w)
            done += 1
            if progress is not None:
                progress(done, directions, rows[w[0]])
    return {
        "directions": directions,
        "iterations": iters,
        "scan_step_mps": SCAN_STEP_MPS,
        "grid_mps": [GRID_MIN_MPS, GRID_MAX_MPS, SCAN_STEP_MPS],
        "dv_max_mps": dv_max_mps,
        "duration_s": duration_s,
        "rest_cap_s": REST_CAP_S,
        "tau_s": tau_s,
        "push_points": list(push_points),
        "controllers": list(controllers),
        "rows": rows,
        "summary": summarize(rows, controllers, push_points, math.sqrt(cfg.robot.gravity_mps2 / cfg.robot.com_height_m), foot=SupportShape(cfg.model())),
        "config": cfg.name,
        "foot": foot_of(cfg),
        "jobs": n_jobs,
        "elapsed_s": time.perf_counter() - wall,
        "cpu_s": sum(r["cpu_s"] for r in rows),
    }


def polar_svg(result: dict, size: int = 520) -> str:
    """A polar plot of the sweep: per push direction (the CoM velocity change's
    angle from world +x, counter-clockwise, +y left), the largest recoverable
    |dv| [m/s] of each controller on the humanoid (solid: pushed at the torso;
    dotted: at the whole-body CoM), and omnicap's LIPM simulator's for the exact
    controller (black, dashed)."""
    n_entries = len(result.get("controllers", [])) * len(result.get("push_points", [])) + 1
    pad_top, pad_side, legend_h = 34, 70, 20 + 18 * ((n_entries + 1) // 2)
    width = size + 2 * pad_side
    cx, cy = width / 2, pad_top + size / 2
    rmax = result["dv_max_mps"]
    scale = (size / 2 - 46) / rmax
    colors = {"exact": "#1f77b4", "nearest-grid": "#2ca02c", "one-step": "#ff7f0e", "conventional": "#9467bd", "none": "#7f7f7f"}
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{pad_top + size + legend_h}" font-family="sans-serif" font-size="11">',
        '<rect width="100%" height="100%" fill="white"/>',
        f'<text x="{width / 2}" y="18" text-anchor="middle" font-size="13">largest recoverable push |dv| (m/s) per push direction, humanoid vs LIPM</text>',
    ]
    ring_labels: list = []
    for frac in (0.25, 0.5, 0.75, 1.0):
        out.append(f'<circle cx="{cx}" cy="{cy}" r="{frac * rmax * scale:.1f}" fill="none" stroke="#ccc"/>')
        # drawn over the curves (below), haloed so that they stay readable
        # a white halo drawn as its own text under the label (``paint-order`` is not
        # honoured by every SVG renderer: some then paint the white stroke over the text)
        at = f'x="{cx + 3}" y="{cy + frac * rmax * scale - 3:.1f}"'
        ring_labels.append(f'<text {at} fill="white" stroke="white" stroke-width="3">{frac * rmax:.2f} m/s</text>')
        ring_labels.append(f'<text {at} fill="#555">{frac * rmax:.2f} m/s</text>')
    for deg in range(0, 360, 45):
        th = math.radians(deg)
        x, y = cx + rmax * scale * math.cos(th), cy - rmax * scale * math.sin(th)
        out.append(f'<line x1="{cx}" y1="{cy}" x2="{x:.1f}" y2="{y:.1f}" stroke="#ddd"/>')
        lx, ly = cx + (rmax * scale + 18) * math.cos(th), cy - (rmax * scale + 18) * math.sin(th) + 4
        name = {0: "0 deg (+x)", 90: "90 deg (+y, left)", 180: "180 deg (-x)", 270: "270 deg (right)"}.get(deg, f"{deg} deg")
        out.append(f'<text x="{lx:.1f}" y="{ly:.1f}" text-anchor="middle" fill="#555">{name}</text>')

    def curve(values, color, dash="", stroke_w=1.8):
        pts = []
        for row, v in zip(result["rows"], values):
            th = math.radians(row["direction_deg"])
            pts.append(f"{cx + v * scale * math.cos(th):.1f},{cy - v * scale * math.sin(th):.1f}")
        return f'<polygon points="{" ".join(pts)}" fill="none" stroke="{color}" stroke-width="{stroke_w}" {dash}/>'

    names = list(result.get("controllers", []))
    dashes = {"torso": "", "com": 'stroke-dasharray="2,3"'}
    entries = []
    for at in result.get("push_points", []):
        values = {c: [r["humanoid"][at][c]["max_dv_mps"] for r in result["rows"]] for c in names}
        # a curve equal to an earlier one is drawn on top of it, and the earlier one
        # wider underneath, so that both stay visible; the legend says they coincide
        same_as = {c: next((d for d in names[: names.index(c)] if values[d] == values[c]), None) for c in names}
        for c in names:
            below = sum(1 for d in names if same_as[d] == c)
            stroke_w = 1.8 + 2.6 * below
            out.append(curve(values[c], colors.get(c, "black"), dashes.get(at, ""), stroke_w))
            label = f"humanoid {c}, push at {at}" + (f" (= {same_as[c]})" if same_as[c] else "")
            entries.append((label, colors.get(c, "black"), dashes.get(at, "")))
    if result["rows"] and "exact" in result["rows"][0]["lipm"]:
        out.append(curve([r["lipm"]["exact"]["max_dv_mps"] for r in result["rows"]], "black", 'stroke-dasharray="8,4"'))
        entries.append(("LIPM exact", "black", 'stroke-dasharray="8,4"'))
    out += ring_labels
    y0 = pad_top + size + 12
    for i, (label, color, dash) in enumerate(entries):
        x = 20 + (i % 2) * (width - 20) / 2
        y = y0 + (i // 2) * 18
        out.append(f'<line x1="{x:.0f}" y1="{y - 4}" x2="{x + 24:.0f}" y2="{y - 4}" stroke="{color}" stroke-width="2" {dash}/>')
        out.append(f'<text x="{x + 30:.0f}" y="{y}">{label}</text>')
    out.append("</svg>")
    return "\n".join(out)
