"""The multibody humanoid in MuJoCo (skipped when mujoco is not importable)."""

import math

import pytest

mujoco = pytest.importorskip("mujoco")

import omnicap  # noqa: E402
from omnicap.mujoco import derive, sim  # noqa: E402
from omnicap.mujoco.__main__ import main  # noqa: E402
from omnicap.mujoco.robot import Robot, RobotModelError  # noqa: E402


def test_model_matches_the_issue():
    r = Robot()
    assert r.mass_kg == pytest.approx(2.5, abs=0.01)
    assert r.model.opt.timestep <= 0.001
    assert 20 <= r.model.nu <= 24
    a, b = r.sole_half_size_m("left")
    assert min(a, b) == pytest.approx(0.04)
    assert r.model.nmocap == 0 and r.model.neq == 0  # honest physics: no mocap bodies, no welds


def test_stored_config_is_the_derived_one():
    cfg = sim.load_config(omnicap)
    rb = cfg.robot
    r = Robot()
    a, b = r.sole_half_size_m("right")
    # the sole model (docs/model.md section 11): the sole geoms' box, centred at the foot
    assert rb.sole is not None and (rb.sole.length_m, rb.sole.width_m) == (round(2 * a, 4), round(2 * b, 4)) == (0.1, 0.08)
    assert cfg.model().foot_radius_m == pytest.approx(min(a, b))
    assert rb.step_length_min_m == pytest.approx(derive.sole_collision_r_min(a, b, math.radians(rb.theta_f_min_deg), math.radians(rb.theta_f_max_deg)), abs=1e-4)
    reach = derive.reach_m(r, math.radians(rb.theta_f_min_deg), derive.HIP_HEIGHT_M)
    assert rb.step_length_max_m == pytest.approx(math.floor(reach * 1000) / 1000, abs=2e-3)


def test_sole_collision_r_min_lateral_only():
    # a fan of exactly 90 degrees: the boxes touch at twice the half width
    assert derive.sole_collision_r_min(0.05, 0.04, math.pi / 2, math.pi / 2, clearance=0.0) == pytest.approx(0.08)


def test_bad_model_path_is_a_clear_error(tmp_path):
    bad = tmp_path / "x.xml"
    bad.write_text("<mujoco><worldbody/></mujoco>")
    with pytest.raises(RobotModelError, match="free joint"):
        Robot(bad)


def test_stand_five_seconds():
    r = sim.stand(5.0, omnicap)
    assert r["captured"] and r["steps"] == 0
    assert r["com_drift_m"] < 0.005


# a push this robot recovers in the one step omnicap predicts (to the left, the swing
# foot's side; the paper's Fig. 6 push is beyond it, see below)
ONE_STEP_DV = (0.0, 0.35)


def test_fig6_push_is_beyond_this_robot():
    # with the servos' torque-speed line enforced the steps take 0.155 s + d / 0.7 m/s
    # (derived); the paper's push (-0.26, -0.14) m/s, back and outward over the support
    # sole, then has no capture region: omnicap predicts no N, the LIPM falls, and so
    # does the humanoid (the ankles alone hold 0.2 m/s in that direction). With the
    # disk model (the paper's): with the sole the LIPM recovers it (docs/mujoco)
    r = sim.push(sim.fig6_dv(Robot().mass_kg), omnicap, controller="exact", duration_s=2.0, config=sim.load_config(omnicap, foot="disk"))
    assert r["predicted_steps"] is None
    assert not r["lipm"]["captured"]
    assert not r["captured"] and r["failure"] == "fell"
    # the sole model: the ICP the push gives, (-4.4, -2.4) cm, lies inside the 10 x 8 cm
    # sole: balanced, N = 0; through the CoM (the LIPM's push) the ankles hold it with no
    # step, as the LIPM does
    r = sim.push(sim.fig6_dv(Robot().mass_kg), omnicap, controller="exact", duration_s=1.5, push_at="com")
    assert r["lipm"]["captured"] and r["lipm"]["steps"] == 0
    assert r["captured"] and r["steps"] == 0 and r["predicted_steps"] == 0


def test_one_step_push_recovered_at_rest_in_the_predicted_step():
    r = sim.push(ONE_STEP_DV, omnicap, controller="exact", duration_s=2.0)
    assert r["predicted_steps"] == 1
    assert r["captured"] and r["at_rest"] and r["failure"] is None and r["fell_at_s"] is None
    assert r["final_com_speed_mps"] < 0.05 * math.sqrt(9.81 * sim.load_config(omnicap).robot.com_height_m)
    assert r["steps"] == r["predicted_steps"] and len(r["support_exchanges_s"]) == 1
    assert r["lipm"]["captured"] and r["lipm"]["steps"] == 1
    # each support exchange within 20 ms of the LIPM simulator's for the same push
    for got, lipm_s in zip(r["support_exchanges_s"], r["lipm"]["support_exchanges_s"]):
        assert abs(got - lipm_s) < 0.02


def test_one_step_push_baselines_recover_as_their_lipm_runs_do():
    for controller in ("nearest-grid", "one-step"):
        r = sim.push(ONE_STEP_DV, omnicap, controller=controller, duration_s=1.5)
        assert r["captured"] and r["steps"] == 1, controller
        assert r["lipm"]["captured"], controller


def test_leg_servo_never_exceeds_its_no_load_speed():
    # XM430-W210 at 14.8 V (datasheet): 3.7 N m stall, 95 rpm no-load; a leg joint driven
    # at full command (target far beyond its range), the torso held, gravity off: the
    # speed approaches the no-load speed and never exceeds it (back-EMF as joint damping,
    # outside the drive's force clamp)
    import mujoco
    import numpy as np

    omega_n = 95 * 2 * math.pi / 60
    r = Robot()
    m, d = r.model, r.data
    m.opt.gravity[:] = 0.0
    for joint in ("left_knee", "left_hip_yaw", "right_ankle_pitch"):
        mujoco.mj_resetData(m, d)
        d.qpos[r.root_qpos + 2] = 1.0
        a = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, joint)
        j = m.actuator_trnid[a][0]
        dof, qa = m.jnt_dofadr[j], m.jnt_qposadr[j]
        lo, hi = m.jnt_range[j]
        d.qpos[qa] = lo + 0.01
        mujoco.mj_forward(m, d)
        root = d.qpos[r.root_qpos : r.root_qpos + 7].copy()
        d.ctrl[:] = d.qpos[r.act_qpos]
        d.ctrl[a] = hi + 100.0
        assert m.actuator_forcerange[a][1] == pytest.approx(3.7)
        speeds = []
        while d.qpos[qa] < hi - 0.05 and len(speeds) < 4000:
            mujoco.mj_step(m, d)
            d.qpos[r.root_qpos : r.root_qpos + 7] = root
            d.qvel[r.root_dof : r.root_dof + 6] = 0.0
            speeds.append(float(d.qvel[dof]))
        assert max(speeds) <= omega_n, joint
        assert max(speeds) > 0.95 * omega_n, joint  # saturated: the line's end, not a slow servo


def test_push_report_names_the_servo_speeds():
    r = sim.push((-0.10, -0.05), omnicap, controller="exact", duration_s=1.0)
    assert r["leg_no_load_speed_radps"] == pytest.approx(95 * 2 * math.pi / 60, rel=1e-3)
    assert 0.0 <= r["leg_overspeed_fraction"] < 0.05


def test_upright_but_moving_is_not_recovered():
    # the run ends 0.3 s after the push, mid-recovery, with no extension: upright,
    # but not at rest, hence not captured
    r = sim.push(ONE_STEP_DV, omnicap, controller="exact", duration_s=0.3, rest_cap_s=0.0)
    assert r["fell_at_s"] is None and not r["at_rest"] and not r["captured"]
    assert r["final_com_speed_mps"] > 0.1 and "not at rest" in r["failure"]


def test_run_is_extended_until_at_rest():
    # 0.3 s is too short, the extension (up to REST_CAP_S) lets it come to rest
    r = sim.push(ONE_STEP_DV, omnicap, controller="exact", duration_s=0.3)
    assert r["captured"] and r["at_rest"] and 0.3 + 0.5 <= r["simulated_s"] < 0.3 + sim.REST_CAP_S


def test_step_limit_is_a_failure():
    r = sim.push(ONE_STEP_DV, omnicap, controller="exact", duration_s=2.0, max_steps=0)
    assert not r["captured"] and r["failure"].startswith("step limit") and r["steps"] == 0


def test_p0_membership_follows_the_configuration():
    import numpy as np

    from omnicap.mujoco.control import Walker

    cfg = sim.load_config(omnicap, foot="disk")
    robot = Robot()
    w = Walker(robot, cfg, None, derive.HIP_HEIGHT_M)
    w.place([0.0, 0.0], {"left": np.array([0.0, 0.05, 0.0]), "right": np.array([0.0, -0.05, 0.0])}, "right", True)
    mid = np.array([0.0, 0.0])  # 5 cm from each sole: outside both disks (w = 4 cm), in the capsule
    w.zero_step = "disk"
    assert not sim.in_p0(w, robot, mid) and sim.in_p0(w, robot, np.array([0.0, 0.02]))
    w.zero_step = "capsule"
    assert sim.in_p0(w, robot, mid) and not sim.in_p0(w, robot, np.array([0.045, 0.0]))
    w.hold = np.array([0.0, 0.05, 0.02])  # one sole lifted: its disk only
    assert not sim.in_p0(w, robot, mid)


def test_swing_segment_is_continuous_at_a_replan():
    import numpy as np

    from omnicap.mujoco.control import Swing

    sw = Swing(0.0, np.array([0.0, 0.1, 0.02]), np.array([-0.12, 0.05]), 0.15, np.zeros(2), np.zeros(2))
    p, v = sw.xy(0.06)
    nxt = Swing(0.06, np.array([p[0], p[1], 0.03]), np.array([-0.10, 0.02]), 0.09, np.zeros(2), np.zeros(2), v0=v, t_lift_s=0.0, tau_total_s=0.15)
    p2, v2 = nxt.xy(0.06)
    assert p2 == pytest.approx(p) and v2 == pytest.approx(v)
    end, v_end = nxt.xy(0.15)
    assert end == pytest.approx([-0.10, 0.02]) and v_end == pytest.approx([0.0, 0.0])
    assert nxt.phase(0.15) == pytest.approx(1.0)  # the step still ends at lift-off + tau


def test_replan_keeps_the_lift_off_and_the_elapsed_time():
    import numpy as np

    from omnicap.mujoco import derive
    from omnicap.mujoco.control import Plan, Swing, Walker

    seen = []

    class Fixed:
        name = "fixed"

        def plan(self, com, com_vel, support, support_pos, swing, reference):
            seen.append((np.array(com), np.array(com_vel), np.array(swing)))
            return Plan(np.array([-0.11, 0.04]), 0.16, 1)

    cfg = sim.load_config(omnicap)
    w = Walker(Robot(), cfg, Fixed(), derive.HIP_HEIGHT_M)
    w.place([0.0, 0.0], {"right": np.zeros(3), "left": np.array([0.0, 0.10, 0.02])}, "right", False)
    cop = np.array([-0.035, -0.019])
    w.swing = Swing(0.0, np.array([0.0, 0.10, 0.02]), np.array([-0.12, 0.05]), 0.15, np.zeros(2), cop)
    icp = np.array([-0.07, -0.038])
    w._replan(0.05, np.zeros(3), np.zeros(3), icp)
    com, vel, swing = seen[-1]
    # the planner sees the lift-off: the swing sole where it lifted off, the ICP moved back by e^(-omega t_e)
    assert swing == pytest.approx([0.0, 0.10]) and vel == pytest.approx([0.0, 0.0])
    assert com == pytest.approx(w._cop(icp) + (icp - w._cop(icp)) * np.exp(-w.omega * 0.05))
    assert w.swing.t_lift_s == 0.0 and w.swing.tau_total_s == pytest.approx(0.16)
    assert w.swing.tau_s == pytest.approx(0.11) and w.rec.replans == 1


def test_capture_point_reference_leaves_margin_in_the_new_support_disk():
    import numpy as np

    from omnicap.mujoco.planners import OmnicapPlanner, OneStepPlanner

    cfg = sim.load_config(omnicap, foot="disk")
    db = derive.database(cfg, omnicap)
    model = OneStepPlanner(cfg)
    for vel in ((0.2, 0.3), (-0.2, 0.3)):  # ICP to the left of the right sole: one step
        margins = {}
        for ref in ("nominal", "capture-point"):
            p = OmnicapPlanner(omnicap, db, "exact", cfg, reference=ref).plan((0.0, 0.0), vel, "right", (0.0, 0.0), (0.0, 0.10), (0.0, 0.10))
            assert p.predicted_steps == 1
            icp = np.asarray(vel) / model.omega
            r_cp_after = float(np.hypot(*(model.icp_predicted(icp, p.tau_s) - p.landing)))
            margins[ref] = cfg.robot.foot_radius_m - r_cp_after
        # nearest the nominal foothold lands on the region's edge (to the grid): the ICP ends at r ~ w
        # (pushes of 0.36 m/s: the (0.2, 0.5) and (-0.3, 0.4) m/s used before have no
        # capture region with the honest step timing, 0.155 s + d / 0.7 m/s)
        assert 0.0 < margins["nominal"] < 0.01 < 0.03 < margins["capture-point"]


@pytest.mark.parametrize("zero_step, plans", [("disk", 1), ("capsule", 0)])
def test_stop_rule_after_a_touchdown_is_the_configurations_p0(zero_step, plans):
    import numpy as np

    from omnicap.mujoco import derive
    from omnicap.mujoco.control import Plan, Walker

    calls = []

    class Rec:
        name = "rec"

        def plan(self, *args):
            calls.append(args)
            return Plan(None, 0.0, None)

    cfg = sim.load_config(omnicap)
    w = Walker(Robot(), cfg, Rec(), derive.HIP_HEIGHT_M)
    w.zero_step = zero_step
    w.place([0.0, 0.0], {"left": np.array([0.0, 0.05, 0.0]), "right": np.array([0.0, -0.05, 0.0])}, "right", True)
    w.torso_hold = None  # as right after a touchdown on the right sole
    w.com_ref = None
    w.tick(0.0)
    # the ICP (the CoM at rest, midway) is 0.05 m from the right sole: outside its disk,
    # inside the two soles' capsule
    assert len(calls) == plans


E2_DV = (0.25, 0.0)  # forward: two steps on the humanoid


def test_double_support_lifts_off_t_ds_after_each_touchdown():
    # extended model E2 (capsule P0, T_ds = 0.05 s): both soles stay down T_ds after a
    # touchdown before the next lift-off. E2 predicts 1 step (the LIPM takes 1); the
    # humanoid takes 2 (its ICP after the first touchdown lies 1-2 cm off the model's)
    cfg = sim.model_config(omnicap, zero_step="capsule", double_support_s=0.05, foot="disk")
    r = sim.push(E2_DV, omnicap, controller="exact", duration_s=1.5, config=cfg)
    assert r["model"]["double_support_s"] == 0.05 and r["model"]["zero_step"] == "capsule"
    assert r["captured"] and r["predicted_steps"] == 1 and r["steps"] == 2
    assert r["lipm"]["captured"] and r["lipm"]["steps"] == 1
    assert len(r["lift_offs_s"]) == 2
    for touchdown, lift_off in zip(r["support_exchanges_s"], r["lift_offs_s"][1:]):
        assert 0.05 - 1e-9 <= lift_off - touchdown <= 0.05 + 0.0015  # to the 1 ms control tick
    # the paper's model lifts off at the touchdown's tick
    p = sim.push(E2_DV, omnicap, controller="exact", duration_s=1.5, config=sim.load_config(omnicap, foot="disk"))
    assert p["lift_offs_s"][1] - p["support_exchanges_s"][0] < 0.0015


def test_cop_push_holds_the_decided_cop_and_recovers():
    # extended model E1 (R = 2, K = 8): a push whose decisions hold CoPs other than the paper's
    cfg = sim.model_config(omnicap, cop_rings=2, cop_directions=8, foot="disk")
    r = sim.push((0.212, 0.212), omnicap, controller="exact", duration_s=1.5, config=cfg)
    assert r["held_cops"] and r["captured"]
    # the first step's CoP lies in the right sole's disk, not at the paper's point
    # (the disk's point nearest the ICP, w along the ICP's direction, up and to the left)
    c = r["held_cops"][0]
    w = cfg.robot.foot_radius_m
    assert math.hypot(*c) <= w + 1e-9
    assert math.hypot(c[0] - w / math.sqrt(2), c[1] - w / math.sqrt(2)) > 0.01
    assert r["lipm"]["captured"] and r["lipm"]["steps"] == r["predicted_steps"]


def test_extended_model_runs_on_the_sole():
    # E1 and E2 with the sole (docs/model.md section 11.5): the held CoP is a choice on
    # the sole's rectangle, (i / R) b(phi), not the paper's point (the ICP clamped to the
    # sole); E2's push is recovered in the one step predicted
    cfg = sim.model_config(omnicap, cop_rings=2, cop_directions=8)
    assert cfg.robot.sole is not None
    r = sim.push((0.212, 0.212), omnicap, controller="exact", duration_s=1.5, config=cfg)
    assert r["captured"] and r["held_cops"] and r["model"]["foot"] == {"sole_m": [0.1, 0.08]}
    c = r["held_cops"][0]
    assert abs(c[0]) <= 0.05 + 1e-9 and abs(c[1]) <= 0.04 + 1e-9  # on the right sole (at the origin)
    # ring 1 of 2: half way to where its ray leaves the rectangle, here its top edge
    assert c[1] == pytest.approx(0.02, abs=1e-9)
    e2 = sim.model_config(omnicap, zero_step="capsule", double_support_s=0.05)
    r = sim.push(E2_DV, omnicap, controller="exact", duration_s=1.5, config=e2)
    assert r["captured"] and r["predicted_steps"] == 1 and r["steps"] == 1


def test_held_cop_feeds_back_the_icp_deviation_from_its_prediction():
    import numpy as np

    from omnicap.mujoco import derive
    from omnicap.mujoco.control import Swing, Walker

    cfg = sim.load_config(omnicap, foot="disk")
    w = Walker(Robot(), cfg, None, derive.HIP_HEIGHT_M)
    w.place([0.0, 0.0], {"right": np.zeros(3), "left": np.array([0.0, 0.10, 0.02])}, "right", False)
    cop, icp0 = np.array([-0.01, -0.03]), np.array([-0.05, -0.02])
    w.swing = Swing(0.0, np.array([0.0, 0.10, 0.02]), np.array([-0.12, 0.05]), 0.15, icp0, cop, held=True)
    w.t_s = 0.04
    pred = cop + (icp0 - cop) * math.exp(w.omega * 0.04)
    assert w._cop(pred) == pytest.approx(cop)  # on its prediction: the decided CoP
    dev = np.array([0.002, -0.001])
    assert w._cop(pred + dev) == pytest.approx(cop + (1.0 + w.k_icp / w.omega) * dev)
    far = w._cop(pred + np.array([0.3, 0.0]))  # clipped to the support disk
    assert math.hypot(*far) == pytest.approx(cfg.robot.foot_radius_m)
    # not held (the paper's CoP): the balance layer's own rule
    w.swing = Swing(0.0, np.array([0.0, 0.10, 0.02]), np.array([-0.12, 0.05]), 0.15, icp0, cop)
    assert w._cop(pred) == pytest.approx(w._feedback_cop(pred))


def test_cli_double_support_needs_the_capsule(capsys):
    with pytest.raises(SystemExit):
        main(["fig6", "--double-support", "0.05"])
    err = capsys.readouterr().err
    assert "robot.double_support_s" in err and "zero_step" in err


def test_two_step_push_without_stepping_falls():
    r = sim.push(ONE_STEP_DV, omnicap, controller="none", duration_s=2.0)
    assert not r["captured"] and r["fell_at_s"] is not None and r["steps"] == 0


def test_small_push_absorbed_by_the_ankles():
    r = sim.push((-0.10, -0.05), omnicap, controller="exact", duration_s=1.5)
    assert r["captured"] and r["steps"] == 0


def test_cli_rejects_bad_dv(capsys):
    with pytest.raises(SystemExit):
        main(["push", "--dv", "1;2"])
    assert "--dv" in capsys.readouterr().err


def test_png_encoder_round_trip(tmp_path):
    import struct
    import zlib

    import numpy as np

    from omnicap.mujoco.render import write_png

    img = (np.arange(4 * 3 * 3).reshape(4, 3, 3) * 7 % 256).astype(np.uint8)
    p = tmp_path / "x.png"
    write_png(p, img)
    data = p.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    assert (w, h) == (3, 4)
    idat_len = struct.unpack(">I", data[33:37])[0]
    raw = zlib.decompress(data[41 : 41 + idat_len])
    rows = [raw[i * (1 + 9) + 1 : (i + 1) * (1 + 9)] for i in range(4)]
    assert np.array_equal(np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(4, 3, 3), img)


def test_derive_reproduces_the_stored_toml():
    # the configuration next to the model is what `derive` computes from the MJCF
    cfg, how = derive.derive(Robot(), omnicap)
    assert cfg == sim.load_config(omnicap)
    assert how["sole_half_size_m"] == pytest.approx([0.05, 0.04])


def test_conventional_planner_aims_at_the_icp_of_the_step_time_it_takes():
    # as the LIPM simulator's ConventionalStepper: every step lasts eq. 7's time for
    # its landing, and the landing is the ICP predicted for that touchdown, for every
    # assumed tau_s (before: the ICP tau_s ahead, 0.32 s, while the step took 0.15-0.3 s)
    from omnicap.mujoco.planners import ConventionalPlanner, OneStepPlanner

    cfg = sim.load_config(omnicap, foot="disk")
    rb = cfg.robot
    omega = math.sqrt(rb.gravity_mps2 / rb.com_height_m)
    one = OneStepPlanner(cfg)
    for icp_y in (0.05, 0.06, 0.08):
        situation = ((0.0, icp_y), (0.0, 0.0), "right", (0.0, 0.0), (0.0, 0.10), (0.0, 0.10))
        for tau_s in (0.05, 0.2, 0.32, 0.5, 2.0):
            plan = ConventionalPlanner(cfg, tau_s=tau_s).plan(*situation)
            u = plan.landing
            # the step lasts eq. 7's time for u ...
            eq7 = math.hypot(u[0] - 0.0, u[1] - 0.10) / rb.swing_speed_mps + rb.min_step_duration_s
            assert plan.tau_s == pytest.approx(eq7, abs=1e-9)
            # ... and it aims at the ICP predicted for that time (by hand: ICP icp_y to
            # the left, r_hat = (icp_y - w) e^(omega T) + w, clipped to the fan's lengths)
            r_hat = (icp_y - rb.foot_radius_m) * math.exp(omega * plan.tau_s) + rb.foot_radius_m
            expect = min(max(r_hat, rb.step_length_min_m), rb.step_length_max_m)
            assert u == pytest.approx([0.0, expect], abs=1e-6), (icp_y, tau_s)
            # a single fixed point here: the one-step planner's landing
            assert u == pytest.approx(one.plan(*situation).landing, abs=1e-6)
    # left support: the support frame mirrors y
    plan = ConventionalPlanner(cfg, tau_s=0.5).plan((0.0, 0.04), (0.0, 0.0), "left", (0.0, 0.10), (0.0, 0.0), (0.0, 0.0))
    r_hat = (0.06 - rb.foot_radius_m) * math.exp(omega * plan.tau_s) + rb.foot_radius_m
    assert plan.landing == pytest.approx([0.0, 0.10 - min(max(r_hat, rb.step_length_min_m), rb.step_length_max_m)], abs=1e-6)
    # inside the support disk: stand
    assert ConventionalPlanner(cfg, tau_s=0.32).plan((0.0, 0.01), (0.0, 0.0), "right", (0.0, 0.0), (0.0, 0.10), (0.0, 0.10)).landing is None


def test_clip_to_fan_matches_a_dense_search():
    # the closed form against a brute-force search over the fan's boundary and interior
    import numpy as np

    from omnicap.mujoco.planners import OneStepPlanner

    p = OneStepPlanner(sim.load_config(omnicap))
    rs = np.linspace(p.r_min, p.r_max, 120)
    ths = np.linspace(p.th_min, p.th_max, 721)
    grid = np.stack([np.outer(rs, np.cos(ths)).ravel(), np.outer(rs, np.sin(ths)).ravel()], axis=1)
    rng = np.random.default_rng(7)
    for q in rng.uniform(-0.35, 0.35, size=(200, 2)):
        got = p.clip_to_fan(q)
        naive = float(np.min(np.hypot(*(grid - q).T)))
        assert math.hypot(*(got - q)) <= naive + 1e-9
        r, th = math.hypot(*got), math.atan2(got[1], got[0])
        assert p.r_min - 1e-9 <= r <= p.r_max + 1e-9 and p.th_min - 1e-9 <= th <= p.th_max + 1e-9


@pytest.mark.parametrize(
    "argv, names",
    [
        (["push", "--dv", "nan,0"], "--dv"),
        (["push", "--dv", "inf,0"], "--dv"),
        (["push", "--dv", "1e4,0"], "--dv"),
        (["push", "--dv", "0.1,0", "--seconds", "nan"], "--seconds"),
        (["push", "--dv", "0.1,0", "--seconds", "3601"], "--seconds"),
        (["push", "--dv", "0.1,0", "--at", "-1"], "--at"),
        (["push", "--dv", "0.1,0", "--at", "1e9"], "--at"),
        (["push", "--dv", "0.1,0", "--tau", "nan"], "--tau"),
        (["push", "--dv", "0.1,0", "--tau", "0"], "--tau"),
        (["push", "--dv", "0.1,0", "--tau", "-1"], "--tau"),
        (["push", "--dv", "0.1,0", "--render", ""], "--render"),
        (["stand", "--seconds", "-1"], "--seconds"),
        (["sweep", "--controllers", ""], "--controllers"),
        (["sweep", "--controllers", "exact,exact"], "--controllers"),
        (["sweep", "--push-at", "knee"], "--push-at"),
        (["sweep", "--directions", "0"], "--directions"),
    ],
)
def test_cli_rejects_bad_arguments_before_running(argv, names, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert names in err and "Traceback" not in err


def test_cli_render_and_out_must_be_writable_directories(tmp_path, capsys, monkeypatch):
    f = tmp_path / "a-file"
    f.write_text("x")
    ran = []
    monkeypatch.setattr(sim, "push", lambda *a, **k: ran.append(1))
    monkeypatch.setattr(sim, "sweep", lambda *a, **k: ran.append(1))
    for argv in (["push", "--dv", "0.1,0", "--render", str(f)], ["push", "--dv", "0.1,0", "--render", str(f / "sub")], ["sweep", "--out", str(f)], ["sweep", "--out", str(f / "sub")], ["derive", "--out", str(f / "x.toml")], ["derive", "--out", str(tmp_path)]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 2, argv
        assert "--out" in capsys.readouterr().err or "--render" in argv
    assert not ran  # refused before running


def test_cli_accepts_negative_values(monkeypatch, capsys):
    seen = {}

    def fake_push(dv, *a, **k):
        seen["dv"] = dv
        return {"captured": True}

    monkeypatch.setattr(sim, "push", fake_push)
    assert main(["push", "--dv", "-0.2,0.1"]) == 0
    assert seen["dv"] == (-0.2, 0.1)
    assert main(["push", "--dv", "-0.2,-0.1", "--at", "0.5"]) == 0
    assert seen["dv"] == (-0.2, -0.1)


def test_sweep_jobs_are_bounded_by_directions_and_cores():
    import os

    assert sim.sweep_jobs(12, 1) == 1
    assert sim.sweep_jobs(12, 24) == min(12, os.cpu_count() or 1)
    assert sim.sweep_jobs(1, 24) == 1


def test_push_refuses_a_push_beyond_the_physical_bound():
    with pytest.raises(ValueError, match="dv"):
        sim.push((1e4, 0.0), omnicap)
    with pytest.raises(ValueError, match="dv"):
        sim.push((float("nan"), 0.0), omnicap)
    for kw in ({"duration_s": float("nan")}, {"at_s": -1.0}, {"tau_s": 0.0}, {"duration_s": 1e9}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            sim.push((0.1, 0.0), omnicap, **kw)


def test_mujoco_instability_is_a_failed_run(monkeypatch):
    # MuJoCo resets an unstable state and only warns; the run must report it
    import mujoco as mj

    real_step = mj.mj_step
    calls = [0]

    def step(m, d, n=1):
        real_step(m, d, n)
        calls[0] += 1
        if calls[0] == 700:  # during the run, after the 500-tick settle
            d.warning[int(mj.mjtWarning.mjWARN_BADQACC)].number += 1

    monkeypatch.setattr(sim.mujoco, "mj_step", step)
    r = sim.push((0.1, 0.0), omnicap, controller="exact", duration_s=1.0)
    assert not r["captured"] and "bad QACC" in r["failure"]


def _ds_cop_sweep(k_fdc: float) -> list:
    """Both soles down (y = -/+ 0.05), the double-support reference moved from one
    sole's centre to the other's; per point (commanded CoP, measured CoP, CoM speed)
    after 1.5 s."""
    import mujoco as mj
    import numpy as np

    from omnicap.mujoco.control import Walker

    cfg = sim.load_config(omnicap)
    out = []
    for frac in (0.0, 0.25, 0.5, 0.75, 1.0):
        robot = Robot()
        w = Walker(robot, cfg, None, derive.HIP_HEIGHT_M)
        w.zero_step = "capsule"
        w.k_fdc = k_fdc
        w.settle_speed_mps = 0.0  # stay in the CoP-controlled double support
        right, left = np.array([0.0, -0.05, 0.0]), np.array([0.0, 0.05, 0.0])
        w.place([0.0, 0.0], {"left": left, "right": right}, "right", True)
        w.torso_hold = None  # as after a touchdown on the right sole
        w.com_ref = None
        w.ds_ref = right[:2] + frac * (left[:2] - right[:2])
        m, d = robot.model, robot.data
        for i in range(1500):
            w.tick(i * 0.001)
            mj.mj_step(m, d, 2)
        (fr, pr), (fl, pl) = robot.sole_cop("right"), robot.sole_cop("left")
        measured = (fr * (pr if pr is not None else 0.0) + fl * (pl if pl is not None else 0.0)) / (fr + fl)
        out.append((np.array(w.last_cop), measured, float(np.linalg.norm(robot.com_vel()))))
    return out


def test_double_support_delivers_the_commanded_cop_from_one_sole_to_the_other():
    # the weight-distribution layer (foot-force difference control) makes the ground
    # push where the balance layer commands, with the CoP anywhere between the soles'
    # centres, at rest: measured CoP within 1 cm of the command
    for cmd, measured, speed in _ds_cop_sweep(k_fdc=0.01):
        assert math.hypot(*(measured - cmd)) < 0.01, (cmd, measured)
        assert speed < 0.05 * math.sqrt(9.81 * sim.load_config(omnicap).robot.com_height_m)


def test_scan_before_bisecting_finds_a_non_monotone_direction():
    # recovered below 0.22 and again in 0.40..0.52 (a band above a failure, as the
    # conventional baseline's was): the scan sees the band, the bisection stays below
    # the first failure and says so
    def ok(mag):
        return mag < 0.22 or 0.40 <= mag <= 0.52

    r = sim.scan_bisect(ok, 0.8, 0.05, 6)
    assert not r["monotonic"] and r["first_failure_mps"] == pytest.approx(0.25)
    assert r["largest_success_mps"] == pytest.approx(0.5)
    assert 0.2 <= r["max_dv_mps"] < 0.22 and not r["saturated"]
    # a monotone one: the bisection's result to 0.05 / 2^6
    m = sim.scan_bisect(lambda mag: mag < 0.333, 0.8, 0.05, 6)
    assert m["monotonic"] and abs(m["max_dv_mps"] - 0.333) < 0.05 / 64
    assert sim.scan_bisect(lambda mag: True, 0.8, 0.05, 6)["saturated"]


def test_sweep_summary_counts_the_grid_and_the_targets():
    def res(v):
        return {"max_dv_mps": v, "largest_success_mps": v, "first_failure_mps": v + 0.05, "monotonic": True, "saturated": False}

    runs_exact = [
        {"dv_mps": 0.1, "captured": True, "steps": 0, "predicted_steps": None, "failure": None},  # in the disk: N = 0
        {"dv_mps": 0.3, "captured": True, "steps": 1, "predicted_steps": 1, "failure": None},
        {"dv_mps": 0.35, "captured": True, "steps": 2, "predicted_steps": 1, "failure": None},
        {"dv_mps": 0.2, "captured": False, "steps": 0, "predicted_steps": None, "failure": "fell"},
    ]
    runs_none = [{"dv_mps": 0.2, "captured": True, "steps": 0, "predicted_steps": None, "failure": None}]
    row = {"direction_deg": 0.0, "humanoid": {"com": {"exact": res(0.35), "one-step": res(0.3), "none": res(0.2)}}, "lipm": {"exact": res(0.4), "one-step": res(0.3)}, "runs": {"com": {"exact": runs_exact, "one-step": [], "none": runs_none}}}
    s = sim.summarize([row], ("exact", "one-step", "none"), ("com",), omega0=5.94, w=0.04)["com"]
    assert s["grid_exact"]["pushes"] == 4 and s["grid_exact"]["recovered"] == 3
    assert s["grid_exact"]["predicted_equals_taken"] == 2
    assert s["none_holds_exact_falls"] == [[0.0, 0.2]]
    assert s["mean_ratio_humanoid_over_lipm_exact"] == pytest.approx(0.35 / 0.4)
    assert s["exact_at_least_one-step_directions"] == 1


def test_sweep_plot_draws_every_controller_on_both_push_points():
    def res(v):
        return {"max_dv_mps": v, "largest_success_mps": v, "first_failure_mps": None, "monotonic": True, "saturated": False}

    rows = [{"direction_deg": d, "humanoid": {at: {"exact": res(0.3), "none": res(0.2)} for at in ("torso", "com")}, "lipm": {"exact": res(0.35)}} for d in (0.0, 120.0, 240.0)]
    svg = sim.polar_svg({"controllers": ["exact", "none"], "push_points": ["torso", "com"], "rows": rows, "dv_max_mps": 0.8})
    assert svg.count("<polygon") == 2 * 2 + 1
    for label in ("humanoid exact, push at torso", "humanoid none, push at com", "LIPM exact", "m/s"):
        assert label in svg


@pytest.mark.parametrize("push_at", ["torso", "com"])
def test_push_at_the_com_gives_no_angular_momentum(push_at):
    # the robot in the air, gravity off, servos holding: a 1 ms push at the torso body
    # spins the robot about its CoM (the torso's CoM lies above the whole-body CoM);
    # the same force through the whole-body CoM does not; both change the CoM
    # velocity by F dt / m
    import mujoco as mj
    import numpy as np

    r = Robot()
    m, d = r.model, r.data
    m.opt.gravity[:] = 0.0
    d.qpos[r.root_qpos + 2] = 1.0
    mj.mj_forward(m, d)
    d.ctrl[:] = d.qpos[r.act_qpos]
    force = np.array([0.3, 0.0, 0.0]) * r.mass_kg / 0.001
    for _ in range(2):  # 2 x 0.5 ms
        sim.apply_push(r, force, push_at, r.com())
        mj.mj_step(m, d)
    d.xfrc_applied[:] = 0.0
    mj.mj_forward(m, d)  # the derived quantities of the state after the push
    mj.mj_subtreeVel(m, d)
    ang = np.linalg.norm(d.subtree_angmom[r.root])
    assert d.subtree_linvel[r.root][0] == pytest.approx(0.3, rel=0.02)
    if push_at == "com":
        assert ang < 1e-4
    else:
        assert ang > 0.01  # about 2.5 kg x 0.3 m/s x the torso CoM's height above the CoM


def test_polar_plot_shows_coinciding_curves():
    # two controllers with equal results (the consistent conventional stepper lands where
    # one-step does): the earlier is drawn wider underneath, the later says so in the legend
    rows = [{"direction_deg": d, "humanoid": {"torso": {"one-step": {"max_dv_mps": 0.3}, "conventional": {"max_dv_mps": 0.3}, "exact": {"max_dv_mps": 0.35 + 0.01 * k}}}, "lipm": {}} for k, d in enumerate((0.0, 90.0, 180.0, 270.0))]
    svg = sim.polar_svg({"controllers": ["exact", "one-step", "conventional"], "push_points": ["torso"], "rows": rows, "dv_max_mps": 0.8})
    assert "humanoid conventional, push at torso (= one-step)" in svg
    assert "humanoid exact, push at torso (=" not in svg
    assert svg.count('stroke-width="4.4"') == 1 and 'stroke="#ff7f0e" stroke-width="4.4"' in svg


# -- the sole model (docs/model.md section 11) ---------------------------------


def test_support_shape_is_the_configurations_foot():
    import numpy as np

    from omnicap.mujoco.support import SupportShape

    sole = SupportShape(sim.load_config(omnicap).model())
    disk = SupportShape(sim.load_config(omnicap, foot="disk").model())
    assert sole.sole_m == (0.1, 0.08) and disk.sole_m is None and disk.w == pytest.approx(0.04)
    s = np.array([0.3, -0.2])  # a sole centre in the world
    # 4.5 cm ahead of the centre: in the 10 cm sole, outside the 4 cm disk
    ahead = s + np.array([0.045, 0.0])
    assert sole.contains(ahead, s) and not disk.contains(ahead, s)
    assert sole.nearest(s + np.array([0.08, 0.06]), s) == pytest.approx(s + np.array([0.05, 0.04]))
    assert disk.nearest(s + np.array([0.08, 0.06]), s) == pytest.approx(s + np.array([0.032, 0.024]))
    # the hull of two soles side by side 0.1 m apart: the bridge between them is in it
    b = s + np.array([0.0, 0.1])
    assert sole.hull_contains(s + np.array([0.049, 0.05]), s, b) and not disk.hull_contains(s + np.array([0.049, 0.05]), s, b)
    assert sole.hull_nearest(s + np.array([0.07, 0.05]), s, b) == pytest.approx(s + np.array([0.05, 0.05]))
    # the ankles' limit in the LIPM: w omega0 for the disk, the sole's edge distance otherwise
    assert disk.ankle_limit_mps(6.0, 0.7) == pytest.approx(0.24)
    assert sole.ankle_limit_mps(6.0, 0.0) == pytest.approx(0.30) and sole.ankle_limit_mps(6.0, math.pi / 2) == pytest.approx(0.24)
    assert sole.ankle_limit_mps(6.0, math.atan2(0.04, 0.05)) == pytest.approx(6.0 * math.hypot(0.05, 0.04))


def test_with_foot_changes_the_foot_model_only():
    sole = sim.load_config(omnicap)
    disk = sim.load_config(omnicap, foot="disk")
    assert disk.robot.sole is None and disk.robot.foot_radius_m == 0.04
    assert sim.load_config(omnicap, foot="sole") == sole
    # the disk's and back: the same configuration
    assert sim.with_foot(omnicap, disk, "sole", Robot()) == sole
    assert sim.foot_of(sole) == {"sole_m": [0.1, 0.08]} and sim.foot_of(disk) == {"disk_radius_m": 0.04}
    for key in ("com_height_m", "swing_speed_mps", "min_step_duration_s", "step_length_min_m", "step_length_max_m", "theta_f_min_deg"):
        assert getattr(disk.robot, key) == getattr(sole.robot, key), key
    assert disk.analysis.icp_max_m == sole.analysis.icp_max_m and disk.analysis.grid == sole.analysis.grid
    with pytest.raises(ValueError, match="foot"):
        sim.with_foot(omnicap, sole, "ellipse")


def test_p0_membership_with_the_sole():
    import numpy as np

    from omnicap.mujoco.control import Walker

    cfg = sim.load_config(omnicap)
    robot = Robot()
    w = Walker(robot, cfg, None, derive.HIP_HEIGHT_M)
    w.place([0.0, 0.0], {"left": np.array([0.0, 0.05, 0.0]), "right": np.array([0.0, -0.05, 0.0])}, "right", True)
    a = robot.sole_pos("right")[:2]
    w.zero_step = "disk"
    # 4.5 cm ahead of a sole: in its rectangle (the disk model's P0 misses it)
    assert sim.in_p0(w, robot, a + np.array([0.045, 0.0]))
    assert not sim.in_p0(w, robot, a + np.array([0.055, 0.0]))
    w.zero_step = "capsule"
    # beside the bridge between the soles, 4.5 cm ahead: in the hull of both rectangles
    assert sim.in_p0(w, robot, np.array([a[0] + 0.045, 0.0])) and not sim.in_p0(w, robot, np.array([a[0] + 0.055, 0.0]))


def test_held_cop_is_clipped_to_the_sole():
    import numpy as np

    from omnicap.mujoco.control import Swing, Walker

    w = Walker(Robot(), sim.load_config(omnicap), None, derive.HIP_HEIGHT_M)
    w.place([0.0, 0.0], {"right": np.zeros(3), "left": np.array([0.0, 0.10, 0.02])}, "right", False)
    cop, icp0 = np.array([-0.01, -0.03]), np.array([-0.05, -0.02])
    w.swing = Swing(0.0, np.array([0.0, 0.10, 0.02]), np.array([-0.12, 0.05]), 0.15, icp0, cop, held=True)
    w.t_s = 0.04
    pred = cop + (icp0 - cop) * math.exp(w.omega * 0.04)
    far = w._cop(pred + np.array([0.3, 0.3])) - w.support_pos  # past the sole's corner
    assert far == pytest.approx([0.05, 0.04])
    # the balance layer's own rule: the sole's point nearest an ICP outside it
    w.swing = None
    assert w._feedback_cop(w.support_pos + np.array([0.08, 0.01])) - w.support_pos == pytest.approx([0.05, 0.01])


def test_a_push_the_ankles_hold_takes_no_step_with_the_sole():
    # 0.27 m/s backward through the CoM: the ICP 4.5 cm behind the sole's centre, inside
    # the 10 cm sole but outside the 4 cm disk; the ankles alone hold it. The disk model
    # steps (and falls, measured: 5 steps); the sole model calls it balanced and takes
    # no step
    dv = (-0.27, 0.0)
    none = sim.push(dv, omnicap, controller="none", duration_s=1.5, push_at="com")
    sole = sim.push(dv, omnicap, controller="exact", duration_s=1.5, push_at="com")
    disk = sim.push(dv, omnicap, controller="exact", duration_s=1.5, push_at="com", config=sim.load_config(omnicap, foot="disk"))
    assert none["captured"] and none["steps"] == 0
    assert sole["captured"] and sole["steps"] == 0 and sole["model"]["foot"] == {"sole_m": [0.1, 0.08]}
    assert disk["steps"] >= 1 and disk["model"]["foot"] == {"disk_radius_m": 0.04}


def test_derive_refuses_a_sole_site_off_the_sole_centre(tmp_path):
    text = (sim.HUMANOID_XML).read_text(encoding="utf-8")
    import re

    # move the right sole's own site 5 mm forward
    m = re.search(r'<site name="right_sole"[^>]*pos="([^"]+)"', text)
    assert m is not None
    x, y, z = (float(v) for v in m.group(1).split())
    moved = text[: m.start(1)] + f"{x + 0.005} {y} {z}" + text[m.end(1) :]
    p = tmp_path / "humanoid.xml"
    p.write_text(moved, encoding="utf-8")
    for asset in sim.HUMANOID_XML.parent.iterdir():
        if asset.name != "humanoid.xml" and asset.is_file():
            (tmp_path / asset.name).write_bytes(asset.read_bytes())
    robot = Robot(p)
    with pytest.raises(RobotModelError, match="right_sole.*5.0 mm.*--foot disk"):
        derive.sole_m(robot)
    assert derive.sole_m(Robot()) == (0.1, 0.08)


def _fake_sweep(foot: dict, exact_runs: list, none_runs: list, exact_max: float) -> dict:
    """A one-direction (0 deg), one-push-point sweep result of the given runs."""
    def hum(mx):
        return {"max_dv_mps": mx, "monotonic": True}

    return {
        "directions": 1, "push_points": ["com"], "grid_mps": [0.1, 0.6, 0.05], "duration_s": 1.0, "iterations": 3,
        "controllers": ["exact", "none"], "foot": foot,
        "rows": [{"direction_deg": 0.0, "humanoid": {"com": {"exact": hum(exact_max), "none": hum(0.25)}}, "lipm": {"exact": {"max_dv_mps": exact_max + 0.1}}, "runs": {"com": {"exact": exact_runs, "none": none_runs}}}],
    }


def test_compare_feet_counts_the_grid_by_hand(tmp_path, capsys):
    import json

    def run(mag, captured, steps, predicted):
        return {"dv_mps": mag, "captured": captured, "steps": steps, "predicted_steps": predicted, "failure": None if captured else "fell"}

    # the ankles hold 0.1-0.25 m/s; omega0 = 5.94/s: the disk's limit 0.238 m/s, the
    # sole's at 0 deg 0.05 * 5.94 = 0.297 m/s
    none = [run(m, m <= 0.25 + 1e-9, 0, None) for m in (0.1, 0.15, 0.2, 0.25, 0.3)]
    # sole: no step up to 0.25 (N = 0 by the sole's limit), 0.3 in 1 step predicted 1
    sole = [run(0.1, True, 0, None), run(0.15, True, 0, None), run(0.2, True, 0, None), run(0.25, True, 0, None), run(0.3, True, 1, 1), run(0.31, True, 1, 1)]
    # disk: 0.25 is outside its limit: it steps there (predicted 1, took 2) and falls at 0.3
    disk = [run(0.1, True, 0, None), run(0.15, True, 0, None), run(0.2, True, 0, None), run(0.25, True, 2, 1), run(0.3, False, 3, 2)]
    s = _fake_sweep({"sole_m": [0.1, 0.08]}, sole, none, 0.3)
    d = _fake_sweep({"disk_radius_m": 0.04}, disk, none, 0.25)
    c = sim.compare_feet(omnicap, s, d)["summary"]["com"]
    # 0.31 is off the 0.05 m/s grid: not counted
    assert c["sole"] == {"mean_exact_mps": 0.3, "mean_none_mps": 0.25, "grid_pushes": 5, "grid_recovered": 5, "predicted_equals_taken": 5, "ankles_hold": 4, "ankles_hold_exact_steps": 0, "ankles_hold_exact_steps_at": [], "ankles_hold_exact_falls": 0}
    assert c["disk"] == {"mean_exact_mps": 0.25, "mean_none_mps": 0.25, "grid_pushes": 5, "grid_recovered": 4, "predicted_equals_taken": 3, "ankles_hold": 4, "ankles_hold_exact_steps": 1, "ankles_hold_exact_steps_at": [[0.0, 0.25]], "ankles_hold_exact_falls": 0}
    # of the 4 grid pushes the sole's ankles hold the disk model steps on one (0.25) and
    # lets none fall
    assert sim.compare_feet(omnicap, s, d)["summary"]["com"]["sole_ankles_hold"] == {"pushes": 4, "disk_exact_steps": 1, "disk_exact_falls": 0}
    with pytest.raises(ValueError, match="directions"):
        sim.compare_feet(omnicap, s, {**d, "directions": 2})
    with pytest.raises(ValueError, match="none"):
        sim.compare_feet(omnicap, s, {**d, "controllers": ["exact"]})
    with pytest.raises(ValueError, match="a sole sweep and a disk sweep"):
        sim.compare_feet(omnicap, d, s)
    # the command: markdown, or JSON
    (tmp_path / "s.json").write_text(json.dumps(s))
    (tmp_path / "d.json").write_text(json.dumps(d))
    assert main(["compare-feet", str(tmp_path / "s.json"), str(tmp_path / "d.json")]) == 0
    out = capsys.readouterr().out
    assert "| com | sole | 5 of 5 | 5 of 5 (100 %) | 4 | 0 | 0 |" in out and "| 0 | 0.300 | 0.250 | 0.250 | 0.250 | 0.400 | 0.350 |" in out
    (tmp_path / "bad.json").write_text("{}")
    with pytest.raises(SystemExit):
        main(["compare-feet", str(tmp_path / "bad.json"), str(tmp_path / "d.json")])
    assert "not a sweep" in capsys.readouterr().err
