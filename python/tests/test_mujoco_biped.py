"""Any biped, not just ours: the robot description read from an MJCF.

A small synthetic biped the tests write themselves (2 ms timestep, no joint
ranges, a flipped knee axis, a two-box sole, optionally an ankle roll axis
off the pitch axis), and the two public models in ``../shared/robots`` (or
``$OMNICAP_SHARED_ROBOTS``) when present, skipped otherwise.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import omnicap  # noqa: E402
from omnicap.mujoco import derive, sim  # noqa: E402
from omnicap.mujoco.__main__ import main  # noqa: E402
from omnicap.mujoco.control import Walker  # noqa: E402
from omnicap.mujoco.description import ROLES, describe, model_hash, physics_substeps, servo_gain_variant  # noqa: E402
from omnicap.mujoco.robot import RobotModelError  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("OMNICAP_SHARED_ROBOTS") or REPO.parent / "shared" / "robots")
SHARED_SCENES = {"booster_t1": SHARED / "booster_t1" / "scene.xml", "berkeley_humanoid": SHARED / "berkeley_humanoid" / "scene.xml"}
RANGES = {"default_range_rad": [-2.5, 2.5]}


def synthetic_biped_xml(timestep: float = 0.002, flip_right_knee: bool = True, ranges: bool = False, roll_below_pitch_m: float = 0.0, kp: float = 80.0) -> str:
    """A 5.3 kg, 0.34 m-leg biped: six hinge joints per leg, feet of two boxes each."""
    rng = ' range="-2.5 2.5"' if ranges else ""

    def leg(s: str, y: float, knee_axis: str) -> str:
        return f"""
      <body name="{s}_hip" pos="0 {y} -0.05">
        <joint name="{s}_hy" axis="0 0 1"{rng}/>
        <inertial pos="0 0 0" mass="0.3" diaginertia="1e-4 1e-4 1e-4"/>
        <body name="{s}_hr">
          <joint name="{s}_hr" axis="1 0 0"{rng}/>
          <inertial pos="0 0 0" mass="0.2" diaginertia="1e-4 1e-4 1e-4"/>
          <body name="{s}_thigh">
            <joint name="{s}_hp" axis="0 1 0"{rng}/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.15" size="0.02" contype="0" conaffinity="0" mass="0.8"/>
            <body name="{s}_shank" pos="0 0 -0.15">
              <joint name="{s}_kn" axis="{knee_axis}"{rng}/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.15" size="0.018" contype="0" conaffinity="0" mass="0.6"/>
              <body name="{s}_ankle" pos="0 0 -0.15">
                <joint name="{s}_ap" axis="0 1 0"{rng}/>
                <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                <body name="{s}_foot" pos="0 0 {-roll_below_pitch_m}">
                  <joint name="{s}_ar" axis="1 0 0"{rng}/>
                  <geom name="{s}_toe" type="box" pos="0.04 0 {-0.03 + roll_below_pitch_m}" size="0.035 0.04 0.01" mass="0.15"/>
                  <geom name="{s}_heel" type="box" pos="-0.04 0 {-0.03 + roll_below_pitch_m}" size="0.035 0.04 0.01" mass="0.15"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>"""

    acts = "".join(f'<position name="{s}_{j}" joint="{s}_{j}" kp="{kp}" kv="1" forcerange="-12 12"/>' for s in ("l", "r") for j in ("hy", "hr", "hp", "kn", "ap", "ar"))
    return f"""<mujoco model="synthetic-biped">
  <compiler angle="radian"/>
  <option timestep="{timestep}"/>
  <default><joint limited="{'true' if ranges else 'false'}" damping="0.5" armature="0.01"/><geom friction="1 0.02 0.002" condim="4"/></default>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1"/>
    <body name="pelvis" pos="0 0 0.40">
      <freejoint/>
      <geom type="box" size="0.05 0.1 0.05" contype="0" conaffinity="0" mass="3"/>
      {leg("l", 0.07, "0 1 0")}
      {leg("r", -0.07, "0 -1 0" if flip_right_knee else "0 1 0")}
    </body>
  </worldbody>
  <actuator>{acts}</actuator>
</mujoco>
"""


@pytest.fixture
def biped(tmp_path) -> Path:
    p = tmp_path / "biped.xml"
    p.write_text(synthetic_biped_xml())
    return p


def _preset_for(robot) -> "omnicap.Config":
    """The preset with this robot's foot radius and CoM height (for stand; no derivation)."""
    cfg = omnicap.Config.preset("nao-paper")
    cfg.robot.com_height_m = round(robot.desc.standing_com_height_m, 4)
    cfg.robot.foot_radius_m = round(min(robot.sole_half_size_m("right")), 4)
    return cfg


# -- physics substeps -----------------------------------------------------------


def test_physics_substeps_divide_the_control_period_or_fail():
    assert physics_substeps(0.0005, 0.001) == 2
    assert physics_substeps(0.002, 0.002) == 1
    assert physics_substeps(0.001, 0.004) == 4
    for ts, cp in ((0.002, 0.001), (0.0003, 0.001), (0.0, 0.001)):
        with pytest.raises(RobotModelError, match="timestep|control_period"):
            physics_substeps(ts, cp)


def test_two_ms_model_advances_the_physics_no_false_pass(biped):
    # the 1 ms tick over a 2 ms timestep was round(0.5) = 0 substeps: physics stood
    # still and stand reported "captured", drift 0; now the control period is 2 ms
    robot = sim.make_robot(biped, RANGES)
    assert robot.substeps >= 1 and robot.control_dt_s == pytest.approx(0.002)
    r = sim.stand(1.0, omnicap, model=biped, robot=RANGES, config=_preset_for(robot))
    assert r["simulated_s"] == pytest.approx(1.0)
    assert r["captured"] and r["fell_at_s"] is None
    assert r["max_com_drift_m"] > 0.0  # the physics moved


def test_control_period_the_timestep_does_not_divide_is_an_error(biped):
    with pytest.raises(RobotModelError, match="does not divide the control period"):
        describe(biped, {**RANGES, "control_period_s": 0.001})


def test_stand_that_falls_is_not_captured_and_names_the_fall_time(tmp_path):
    p = tmp_path / "soft.xml"
    p.write_text(synthetic_biped_xml(kp=0.5))  # servos far too soft to stand
    robot = sim.make_robot(p, RANGES)
    r = sim.stand(1.0, omnicap, model=p, robot=RANGES, config=_preset_for(robot))
    assert not r["captured"] and r["fell_at_s"] is not None and 0 < r["fell_at_s"] < 1.0


# -- the description: documented errors and warnings -----------------------------


def test_no_joint_ranges_is_an_error_naming_the_fix(biped):
    with pytest.raises(RobotModelError, match=r"no range.*default_range_rad"):
        describe(biped)


def test_synthetic_biped_description_and_its_warnings(biped):
    d = describe(biped, RANGES)
    w = "\n".join(d.warnings)
    assert "r_kn (right knee): axis points along -y" in w
    assert "using default_range_rad" in w
    assert "2 collision geom(s)" in w  # the two-box sole
    assert "does not divide the 1 ms control period" in w
    right = d.legs["right"]
    assert right.joints == ["r_hy", "r_hr", "r_hp", "r_kn", "r_ap", "r_ar"]
    assert right.axis_signs == [1, 1, 1, -1, 1, 1]
    assert right.sole_geoms == ["r_toe", "r_heel"]
    # the sole spans both boxes: 0.15 m x 0.08 m
    assert right.sole_half_size_m == pytest.approx((0.075, 0.04), abs=1e-6)
    # the flipped knee bends forward: its seed is the crouch with the sign applied
    assert d.ik_seed["right"][3] == pytest.approx(-0.8) and d.ik_seed["left"][3] == pytest.approx(0.8)
    assert d.leg_length_m == pytest.approx(0.34, abs=1e-6)
    assert d.root_height_m == pytest.approx(0.05 + 0.235 / 0.255 * 0.34, abs=1e-4)
    assert d.lift_m == pytest.approx(round(0.025 * 0.34 / 0.255, 4))


def test_flipped_knee_stands_bent_forward(biped):
    robot = sim.make_robot(biped, RANGES)
    w = Walker(robot, _preset_for(robot), None, robot.desc.root_height_m)
    half = 0.5 * robot.desc.stance_width_m
    w.place([0.0, 0.0], {"left": np.array([0.0, half, 0.0]), "right": np.array([0.0, -half, 0.0])}, "right", True)
    # both knees forward of the hip-ankle line: the knee body ahead in x
    for s in ("left", "right"):
        knee = robot.data.xanchor[mujoco.mj_name2id(robot.model, mujoco.mjtObj.mjOBJ_JOINT, f"{s[0]}_kn")]
        assert knee[0] > robot.sole_pos(s)[0] + 0.02, s


def test_two_box_sole_carries_the_load_on_both_boxes(biped):
    robot = sim.make_robot(biped, RANGES)
    w = Walker(robot, _preset_for(robot), None, robot.desc.root_height_m)
    half = 0.5 * robot.desc.stance_width_m
    w.place([0.0, 0.0], {"left": np.array([0.0, half, 0.0]), "right": np.array([0.0, -half, 0.0])}, "right", True)
    m, d = robot.model, robot.data
    for i in range(250):
        w.tick(i * robot.control_dt_s)
        mujoco.mj_step(m, d, robot.substeps)
    total = robot.sole_normal_force_n("left") + robot.sole_normal_force_n("right")
    assert total == pytest.approx(robot.mass_kg * 9.81, rel=0.1)
    # one box alone carries part of it: the summed load is more than the first box's
    toe = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "l_toe")
    f6 = np.zeros(6)
    toe_only = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        if toe in (c.geom1, c.geom2):
            mujoco.mj_contactForce(m, d, i, f6)
            toe_only += f6[0]
    assert 0.2 * robot.sole_normal_force_n("left") < toe_only < 0.8 * robot.sole_normal_force_n("left")


def test_ankle_torques_about_each_axis_own_line(tmp_path):
    p = tmp_path / "offset.xml"
    p.write_text(synthetic_biped_xml(roll_below_pitch_m=0.019))
    robot = sim.make_robot(p, RANGES)
    w = Walker(robot, _preset_for(robot), None, robot.desc.root_height_m)
    w.place([0.0, 0.0], {"right": np.zeros(3), "left": np.array([0.0, robot.desc.stance_width_m, 0.02])}, "right", False)
    m, d = robot.model, robot.data
    leg = robot.legs["right"]
    cop = np.array([0.01, -0.015])
    force = np.array([3.0, -2.0, robot.mass_kg * 9.81])
    w._ankle("right", cop, force)
    p3 = np.array([cop[0], cop[1], 0.0])
    for k in (4, 5):
        j = int(m.actuator_trnid[leg.act[k]][0])
        tau = -float(np.cross(p3 - d.xanchor[j], force) @ d.xaxis[j])
        tau = max(-robot.force_max[leg.act[k]], min(robot.force_max[leg.act[k]], tau))
        offset = d.ctrl[leg.act[k]] - d.qpos[leg.qpos[k]]
        # the flat-sole correction is 0 in this flat pose
        assert offset == pytest.approx(tau / robot.kp[leg.act[k]], abs=1e-9), k
    # and the roll axis' own line differs from the pitch anchor's by 19 mm:
    # about the pitch anchor the roll torque would differ by F_y * 0.019
    j_roll = int(m.actuator_trnid[leg.act[5]][0])
    j_pitch = int(m.actuator_trnid[leg.act[4]][0])
    assert float(np.linalg.norm(d.xanchor[j_roll] - d.xanchor[j_pitch])) == pytest.approx(0.019, abs=1e-6)


def test_check_prints_the_description_and_warnings(biped, tmp_path, capsys):
    toml = tmp_path / "robot.toml"
    toml.write_text("default_range_rad = [-2.5, 2.5]\n")
    assert main(["check", "--model", str(biped), "--robot", str(toml)]) == 0
    out = capsys.readouterr().out
    assert "physics_substeps: 1" in out and "axis points along -y" in out and "r_toe" in out
    # without the default range: the documented error, status 2, no traceback
    assert main(["check", "--model", str(biped)]) == 2
    err = capsys.readouterr().err
    assert "default_range_rad" in err and "Traceback" not in err


def test_robot_toml_unknown_key_is_an_error_naming_it(biped, tmp_path):
    toml = tmp_path / "robot.toml"
    toml.write_text("default_rang_rad = [-1, 1]\n")
    assert main(["check", "--model", str(biped), "--robot", str(toml)]) == 2


def test_explicit_joints_override_the_classification(biped):
    names = {"hip_yaw": "{s}_hy", "hip_roll": "{s}_hr", "hip_pitch": "{s}_hp", "knee": "{s}_kn", "ankle_pitch": "{s}_ap", "ankle_roll": "{s}_ar"}
    d = describe(biped, {**RANGES, "legs": {"patterns": {r: p.replace("{s}", "{side}") for r, p in names.items()}, "side_names": {"left": "l", "right": "r"}}})
    assert d.legs["left"].joints == ["l_hy", "l_hr", "l_hp", "l_kn", "l_ap", "l_ar"]
    with pytest.raises(RobotModelError, match="no such joint"):
        describe(biped, {**RANGES, "legs": {"left": {"joints": {r: "nope" for r in names}}}})


def test_help_lists_every_command_without_markup(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for c in ("check", "stand", "push", "fig6", "sweep", "compare-feet", "derive", "--model", "--foot"):
        assert c in out
    assert "``" not in out


def test_config_is_derived_once_and_cached_per_model_file(biped, tmp_path, monkeypatch):
    monkeypatch.setattr(derive, "cache_dir", lambda: tmp_path / "cache")
    calls = []
    preset = omnicap.Config.preset("nao-paper")
    monkeypatch.setattr(derive, "derive", lambda robot, mod: (calls.append(1), (preset, {}))[1])
    a = sim.load_config(omnicap, None, biped, RANGES)
    b = sim.load_config(omnicap, None, biped, RANGES)
    assert a == b == preset and len(calls) == 1
    # another model file (or robot TOML) is another key
    h = model_hash(biped)
    biped.write_text(synthetic_biped_xml(kp=90.0))
    assert model_hash(biped) != h
    sim.load_config(omnicap, None, biped, RANGES)
    assert len(calls) == 2
    # the in-house humanoid keeps its stored configuration
    assert sim.load_config(omnicap) == omnicap.Config.load(sim.CONFIG_TOML)


# -- the public robots in ../shared/robots -----------------------------------------


def _shared(name: str) -> Path:
    p = SHARED_SCENES[name]
    if not p.exists():
        pytest.skip(f"{p} is not present (the public test robots live in ../shared/robots or $OMNICAP_SHARED_ROBOTS)")
    return p


@pytest.mark.parametrize("name", sorted(SHARED_SCENES))
def test_shared_robot_check_passes(name, capsys):
    p = _shared(name)
    assert main(["check", "--model", str(p)]) == 0
    d = describe(p)
    assert d.substeps == 1 and d.control_period_s == pytest.approx(0.002)
    if name == "booster_t1":
        # torque limits from the joints' actuatorfrcrange, not 0
        assert d.legs["left"].torque_max_nm[5] == pytest.approx(15.0)
        assert d.legs["left"].torque_sources[5] == "joint actuatorfrcrange"
        assert d.legs["left"].joints[0] == "Left_Hip_Yaw" and len(d.held_joints) == 11  # arms, head, waist
        assert d.legs["left"].sole_half_size_m == pytest.approx((0.1115, 0.05), abs=1e-4)
        # leg length from the hip pitch (the topmost leg joint), not the hip yaw below it
        assert d.leg_length_m > 0.5
    else:
        assert d.legs["left"].joints == ["LL_HR", "LL_HAA", "LL_HFE", "LL_KFE", "LL_FFE", "LL_FAA"]
        assert len(d.legs["left"].sole_geoms) == 2  # the box and the cylinder of the foot body
        assert d.legs["left"].sole_half_size_m == pytest.approx((0.08, 0.0275), abs=5e-4)
        assert not d.passive_stand_ok


def test_shared_robot_without_floor_is_an_error_naming_the_scene():
    p = _shared("booster_t1").with_name("t1.xml")
    with pytest.raises(RobotModelError, match="no floor"):
        describe(p)


def test_booster_t1_geometry_and_fan():
    # derive's geometric part (sole, CoM height, r_f,min, reach) without the swing timing
    p = _shared("booster_t1")
    robot = sim.make_robot(p)
    a, b = robot.sole_half_size_m("right")
    assert min(a, b) == pytest.approx(0.05, abs=1e-4)
    r_min = derive.sole_collision_r_min(a, b, math.radians(20), math.radians(160))
    th = math.radians(90)
    assert derive.reach_ok(robot, th, robot.desc.root_height_m, r_min)


def test_booster_t1_stands_with_its_arms_in_the_keyframe_pose():
    p = _shared("booster_t1")
    robot = sim.make_robot(p)
    r = sim.stand(5.0, omnicap, model=p, config=_preset_for(robot))
    assert r["captured"] and r["steps"] == 0 and r["fell_at_s"] is None
    assert r["com_drift_m"] < 0.01 * robot.desc.leg_length_m
    # a second robot built the same way: the held joints' targets are the keyframe's
    m = robot.model
    key = m.key_qpos[0]
    for name in ("Left_Shoulder_Roll", "Right_Shoulder_Roll", "Left_Elbow_Pitch"):
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
        a = next(a for a in range(m.nu) if int(m.actuator_trnid[a][0]) == j)
        assert robot.standing_ctrl[a] == pytest.approx(key[m.jnt_qposadr[j]])
    assert abs(robot.standing_ctrl[[a for a in range(m.nu) if int(m.actuator_trnid[a][0]) == mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "Left_Shoulder_Roll")][0]]) > 1.0  # arms down, not a T-pose


def test_shared_robots_derive():
    t1 = sim.make_robot(_shared("booster_t1"))
    cfg, how = derive.derive(t1, omnicap)
    rb = cfg.robot
    # the sole model: the sole geoms' box, 0.223 x 0.100 m (its inscribed disk, 5 cm)
    assert (rb.sole.length_m, rb.sole.width_m) == pytest.approx((0.223, 0.1), abs=1e-4)
    assert cfg.model().foot_radius_m == pytest.approx(0.05, abs=1e-4)
    assert how["foot"] == {"sole_m": [rb.sole.length_m, rb.sole.width_m]}
    # z0 at the crouch: within 5 % of the keyframe's standing CoM height
    assert rb.com_height_m == pytest.approx(t1.desc.standing_com_height_m, rel=0.05)
    assert rb.step_length_min_m < rb.step_length_max_m  # long feet: set in a valid order
    assert rb.theta_f_min_deg < 90 < rb.theta_f_max_deg
    assert how["leg_length_m"] > 0.5 and how["physics_substeps"] == 1
    assert 0.0 not in how["swing_failed_m"]  # the in-place swing lands
    berkeley = sim.make_robot(_shared("berkeley_humanoid"))
    # its knee and ankle servos (kp 1 N m/rad) cannot carry it: no swing lands
    with pytest.raises(RobotModelError, match="no test swing"):
        derive.derive(berkeley, omnicap)


def test_sweep_workers_get_the_model(tmp_path):
    # the work item carries the model, robot TOML and config paths to a worker
    # process (a monkeypatch does not reach spawned workers): a missing model is
    # named by the worker's error
    missing = tmp_path / "missing.xml"
    cfg = tmp_path / "cfg.toml"
    cfg.write_text(omnicap.Config.preset("nao-paper").to_toml())
    with pytest.raises(RobotModelError, match="missing.xml"):
        sim._sweep_direction((0, 8, ("none",), ("torso",), 0, 0.1, 0.5, 0.32, str(missing), None, str(cfg), None))


@pytest.mark.parametrize(
    "text, names",
    [
        ("ranges_rad = { l_kn = [1, 0] }", "ranges_rad.l_kn"),
        ("torque_limits_nm = { l_kn = -3 }", "torque_limits_nm.l_kn"),
        ("control_period_s = 0", "control_period_s"),
        ("[legs.left]\nsole_geoms = []", "legs.left.sole_geoms"),
        ("root_body = 3", "root_body"),
        ("default_range_rad = [1]", "default_range_rad"),
        ("not toml = = 1", "not valid TOML"),
    ],
)
def test_bad_robot_toml_is_an_error_naming_the_field(biped, tmp_path, capsys, text, names):
    toml = tmp_path / "robot.toml"
    toml.write_text(text + "\n")
    assert main(["check", "--model", str(biped), "--robot", str(toml)]) == 2
    err = capsys.readouterr().err
    assert names in err and "Traceback" not in err


def test_swing_path_is_checked_not_only_the_landing():
    # a cross-over step (landing 0.2 m to the right of the right support sole): the
    # landing pose is clear of the support sole (the landing-only rule), but the
    # swinging foot passes through the support leg's shank on the way
    from omnicap.mujoco.robot import Robot

    robot = Robot()
    theta = math.radians(-90.0)
    assert 0.2 > derive.sole_collision_r_min(0.05, 0.04, theta, theta, clearance=0.0)
    c = derive.swing_path_contacts(robot, theta, 0.2)
    assert c and max(s for s, *_ in c) < 1.0
    assert {(b1, b2) for _, b1, b2, _ in c} == {("right_shank", "left_foot")}
    # the derived fan's swings are clear at r_f,min and r_f,max (reported by derive)
    cfg = sim.load_config(omnicap)
    for deg in np.linspace(cfg.robot.theta_f_min_deg, cfg.robot.theta_f_max_deg, 8):
        for r in (cfg.robot.step_length_min_m, cfg.robot.step_length_max_m):
            assert not derive.swing_path_contacts(robot, math.radians(deg), r), (deg, r)


def test_servo_variant_refuses_unknown_roles_bad_gains_and_its_own_input(biped, tmp_path):
    with pytest.raises(RobotModelError, match="unknown joint role.*'kneee'"):
        servo_gain_variant(biped, tmp_path / "v.xml", {"kneee": 10.0}, robot=RANGES)
    with pytest.raises(RobotModelError, match="kp for 'knee' must be"):
        servo_gain_variant(biped, tmp_path / "v.xml", {"knee": -1.0}, robot=RANGES)
    with pytest.raises(RobotModelError, match="is the input model"):
        servo_gain_variant(biped, biped, {"knee": 10.0}, robot=RANGES)
    with pytest.raises(RobotModelError, match="unknown joint role.*in widen_ctrlrange"):
        servo_gain_variant(biped, tmp_path / "v.xml", {}, robot=RANGES, widen_ctrlrange=("elbow",))


# the Berkeley Humanoid's documented variant (docs/mujoco/README.md): the knee and
# ankle servos' kp raised to the hips' (hip pitch 15, hip roll/yaw 10 N m/rad) and
# every leg servo's control range widened by tau_max / kp
BERKELEY_KP = {"knee": 15.0, "ankle_pitch": 10.0, "ankle_roll": 10.0}


def test_berkeley_humanoid_falls_as_authored_and_its_servo_variant_stands(tmp_path):
    # the unmodified model: its knee servo (kp 1 N m/rad, the control range the
    # joint range, `inheritrange`) can exert 2.1 of its 30 N m, and it falls
    p = _shared("berkeley_humanoid")
    before = model_hash(p)
    robot = sim.make_robot(p)
    assert any(w.startswith("LL_KFE (left knee): kp 1 N m/rad over its ctrlrange can exert at most 2.09 N m of its 30 N m") for w in robot.desc.warnings)
    r = sim.stand(1.0, omnicap, model=p, config=_preset_for(robot))
    assert not r["captured"] and r["fell_at_s"] < 0.5
    # the variant, written beside (never over) the author's file; masses,
    # torque limits, kv, contacts, timestep the author's
    v = servo_gain_variant(p, tmp_path / "berkeley_servo_variant.xml", BERKELEY_KP, widen_ctrlrange=ROLES)
    assert model_hash(p) == before
    m0, m1 = mujoco.MjModel.from_xml_path(str(p)), mujoco.MjModel.from_xml_path(str(v))
    for f in ("body_mass", "body_inertia", "jnt_actfrcrange", "jnt_range", "dof_armature", "dof_frictionloss", "geom_friction", "geom_size"):
        assert np.array_equal(getattr(m0, f), getattr(m1, f)), f
    assert m1.opt.timestep == m0.opt.timestep
    assert np.array_equal(m0.actuator_biasprm[:, 2], m1.actuator_biasprm[:, 2])  # kv
    for name, kp0, kp1, ctrl0, ctrl1 in (("LL_KFE", 1.0, 15.0, (0.0, 2.0944), (-2.0, 4.0944)), ("LL_HAA", 10.0, 10.0, (-0.610865, 0.610865), (-2.610865, 2.610865))):
        a = mujoco.mj_name2id(m1, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        assert (m0.actuator_gainprm[a][0], m1.actuator_gainprm[a][0]) == (kp0, kp1)
        assert m1.actuator_biasprm[a][1] == -kp1
        assert m0.actuator_ctrlrange[a] == pytest.approx(ctrl0, abs=1e-5) and m1.actuator_ctrlrange[a] == pytest.approx(ctrl1, abs=1e-5)
    vr = sim.make_robot(v)
    assert not any("can exert at most" in w for w in vr.desc.warnings)
    r = sim.stand(5.0, omnicap, model=v, config=_preset_for(vr))
    assert r["captured"] and r["steps"] == 0 and r["fell_at_s"] is None
    assert r["max_com_drift_m"] < 0.01 * vr.desc.leg_length_m


def test_soft_servo_feedforward_splits_double_support_by_the_com_not_the_measured_loads(tmp_path):
    # on soft servos a feedforward split by the measured sole loads feeds back
    # positively at touchdown (more load, more push, more load): the Berkeley
    # variant's in-place swing landed, then rolled the torso 9.9 degrees and
    # lifted the new support sole; split by the CoM's place between the soles it
    # lands level (derive's test: within 1 cm scaled, on time, tilt < 5 degrees)
    p = _shared("berkeley_humanoid")
    v = servo_gain_variant(p, tmp_path / "berkeley_servo_variant.xml", BERKELEY_KP, widen_ctrlrange=ROLES)
    robot = sim.make_robot(v)
    provisional = omnicap.Config.preset("nao-paper")
    assert derive.swing_ok(robot, provisional, 0.0, 0.4)


def test_r_max_is_what_the_legs_hold_in_double_support():
    # the static torques of derive's landing pose (torso midway, the weight split
    # by the CoM between the soles): within the in-house humanoid's limits at its
    # fan's r_f,max; the hip roll carries the lateral lever of half the weight, so
    # with its limit cut between the narrow and the wide pose's need, the wide
    # pose no longer holds and the narrow one does
    from omnicap.mujoco.robot import Robot

    robot = Robot()
    cfg = sim.load_config(omnicap)
    th, h = math.radians(90.0), robot.desc.root_height_m
    r_max, r_min = cfg.robot.step_length_max_m, cfg.robot.step_length_min_m
    wide = derive.double_support_torques(robot, th, h, r_max)
    narrow = derive.double_support_torques(robot, th, h, r_min)
    assert derive.double_support_holds(robot, th, h, r_max)
    assert 0.05 < max(float(f.max()) for _, f in wide.values()) < 1.0
    roll = 1  # ROLES.index("hip_roll")
    # symmetric, opposite senses on the two legs; larger for the wider stance
    assert wide["left"][0][roll] == pytest.approx(-wide["right"][0][roll], rel=1e-3)
    assert abs(wide["left"][0][roll]) > 2 * abs(narrow["left"][0][roll]) > 0.1
    cut = 0.5 * (abs(wide["left"][0][roll]) + abs(narrow["left"][0][roll]))
    for leg in robot.legs.values():
        robot.force_max[leg.act[roll]] = cut
    assert not derive.double_support_holds(robot, th, h, r_max)
    assert derive.double_support_holds(robot, th, h, r_min)
    # derive's cut: that direction's reach bisected down to the held stance,
    # within 1 mm of where the hip roll's need crosses the cut limit
    reach, cut_by = derive.reach_held_in_double_support(robot, [th], [r_max], r_min, h)
    assert list(cut_by) == ["90.0"] and r_min < reach[0] < r_max
    tau = derive.double_support_torques(robot, th, h, reach[0])["left"][0][roll]
    assert abs(tau) <= cut and abs(derive.double_support_torques(robot, th, h, reach[0] + 0.001)["left"][0][roll]) > cut
