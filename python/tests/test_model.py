"""``Config.model()``: the Rust model's exact nearest admissible landing and the LIPM
simulator's one-step and conventional steppers, against sampled searches."""

from __future__ import annotations

import math

import numpy as np
import pytest

import omnicap


@pytest.fixture(scope="module")
def model() -> omnicap.Model:
    return omnicap.Config.preset("nao-paper").model()


def fan_samples(model: omnicap.Model, nr: int = 200, nth: int = 721) -> np.ndarray:
    r0, r1 = model.step_length_range_m
    t0, t1 = model.step_angle_range_rad
    rs = np.linspace(r0, r1, nr)
    ths = np.linspace(t0, t1, nth)
    return np.stack([np.outer(rs, np.cos(ths)).ravel(), np.outer(rs, np.sin(ths)).ravel()], axis=1)


def test_the_model_is_the_configurations(model):
    rb = omnicap.Config.preset("nao-paper").robot
    assert model.omega0 == pytest.approx(math.sqrt(rb.gravity_mps2 / rb.com_height_m))
    assert model.foot_radius_m == rb.foot_radius_m
    assert model.step_length_range_m == (rb.step_length_min_m, rb.step_length_max_m)
    assert model.step_angle_range_rad == pytest.approx((math.radians(20), math.radians(160)))
    assert model.step_duration_s((0.0, 0.1), (0.0, 0.2)) == pytest.approx(0.1 / rb.swing_speed_mps + rb.min_step_duration_s)
    assert model.icp((0.01, 0.0), (model.omega0, 0.0)) == pytest.approx((1.01, 0.0))
    # a snapshot: later edits of the configuration do not move it
    c = omnicap.Config.preset("nao-paper")
    m = c.model()
    c.robot.step_length_max_m = 0.3
    assert m.step_length_range_m[1] == 0.22 and c.model().step_length_range_m[1] == 0.3


def test_nearest_admissible_is_exact_against_dense_samples(model):
    grid = fan_samples(model)
    rng = np.random.default_rng(3)
    for q in [*rng.uniform(-0.35, 0.35, size=(60, 2)), (0.0, 0.0), (0.0, -0.1), (-0.3, 0.01)]:
        got = np.array(model.nearest_admissible(q))
        d = math.hypot(*(got - q))
        sampled = float(np.min(np.hypot(*(grid - q).T)))
        # never farther than the best sample, and the samples approach it (1e-3 m spacing)
        assert d <= sampled + 1e-12
        assert sampled - d < 1.5e-3
        r, th = math.hypot(*got), math.atan2(got[1], got[0])
        (r0, r1), (t0, t1) = model.step_length_range_m, model.step_angle_range_rad
        assert r0 - 1e-9 <= r <= r1 + 1e-9 and t0 - 1e-9 <= th <= t1 + 1e-9
    inside = (0.0, 0.15)
    assert model.is_admissible(inside) and model.nearest_admissible(inside) == inside
    assert not model.is_admissible((0.0, 0.3)) and not model.is_admissible((0.0, -0.15))


def test_touchdown_icp_is_eq_10(model):
    w, om = model.foot_radius_m, model.omega0
    r = 0.07
    icp = (0.0, r)
    got = model.touchdown_icp(icp, 0.2)
    assert got == pytest.approx((0.0, (r - w) * math.exp(om * 0.2) + w), abs=1e-12)
    assert model.touchdown_icp((0.01, 0.01), 0.5) == (0.01, 0.01)  # inside the disk: it stays


def sampled_fixed_point(model, icp, swing) -> np.ndarray:
    """The landing u of the fan samples where |u - clip(icp(T(u)))| is least."""
    grid = fan_samples(model, 120, 361)
    best, miss = None, math.inf
    for u in grid:
        aim = np.array(model.nearest_admissible(model.touchdown_icp(icp, model.step_duration_s(swing, u))))
        m = math.hypot(*(aim - u))
        if m < miss:
            best, miss = u, m
    return best


@pytest.mark.parametrize("icp, swing", [
    ((0.0, 0.075), (0.0, 0.1)),   # forward of the swing foot, unclipped
    ((0.05, 0.03), (0.0, 0.1)),   # forward and sideways
    ((0.03, 0.12), (0.05, 0.12)), # clipped to r_max
    ((-0.045, -0.024), (0.0, 0.1)),  # behind: onto the fan's edge
])
def test_one_step_landing_is_the_fixed_point_of_the_sampled_search(model, icp, swing):
    u = np.array(model.one_step_landing(icp, swing))
    tau = model.step_duration_s(swing, u)
    aim = np.array(model.nearest_admissible(model.touchdown_icp(icp, tau)))
    assert math.hypot(*(aim - u)) < 1e-9  # the exact fixed point
    near = sampled_fixed_point(model, icp, swing)
    assert math.hypot(*(near - u)) < 5e-3  # the samples' best lies next to it
    # unique fixed point: the conventional stepper agrees whatever tau_s
    for tau_s in (0.05, 0.32, 2.0):
        assert model.conventional_landing(icp, swing, tau_s) == pytest.approx(tuple(u), abs=1e-9)


def test_bad_arguments_name_themselves(model):
    with pytest.raises(ValueError, match="`p`"):
        model.nearest_admissible((math.nan, 0.0))
    with pytest.raises(ValueError, match="`swing`"):
        model.one_step_landing((0.0, 0.1), (0.0, math.inf))
    with pytest.raises(ValueError, match="tau_s"):
        model.conventional_landing((0.0, 0.1), (0.0, 0.1), 0.0)
    with pytest.raises(ValueError, match="tau_s"):
        model.touchdown_icp((0.0, 0.1), math.nan)
    with pytest.raises(TypeError, match="`icp`"):
        model.touchdown_icp("ab", 0.1)


def test_the_mujoco_baselines_plan_with_the_model():
    pytest.importorskip("mujoco")
    from omnicap.mujoco.planners import ConventionalPlanner, OneStepPlanner

    cfg = omnicap.Config.preset("nao-paper")
    m = cfg.model()
    situation = ((0.0, 0.0), (0.2, 0.3), "left", (0.0, 0.1), (0.0, 0.0), (0.0, 0.0))
    icp = m.icp((0.0, -0.1), (0.2, 0.3))
    icp_support = (icp[0], -icp[1])  # left support: y mirrored
    swing_support = (0.0, 0.1)
    want = m.one_step_landing(icp_support, swing_support)
    for plan in (OneStepPlanner(cfg).plan(*situation), ConventionalPlanner(cfg, 0.32).plan(*situation)):
        assert plan.landing == pytest.approx([want[0], 0.1 - want[1]], abs=1e-12)
        assert plan.tau_s == pytest.approx(m.step_duration_s(swing_support, want), abs=1e-12)


def test_the_mujoco_baselines_delegate_to_the_model():
    # no copy of the step map left in planners.py: the landing is the Model's answer
    pytest.importorskip("mujoco")
    from omnicap.mujoco.planners import ConventionalPlanner, OneStepPlanner

    cfg = omnicap.Config.preset("nao-paper")

    class Spy:
        def __init__(self, model):
            self.model, self.calls = model, []

        def __getattr__(self, name):
            self.calls.append(name)
            return getattr(self.model, name)

    situation = ((0.0, 0.0), (0.2, 0.3), "right", (0.0, 0.0), (0.0, 0.1), (0.0, 0.1))
    for planner, method in ((OneStepPlanner(cfg), "one_step_landing"), (ConventionalPlanner(cfg, 0.32), "conventional_landing")):
        spy = Spy(planner.model)
        planner.model = spy
        planner.plan(*situation)
        assert method in spy.calls and "icp" in spy.calls and "step_duration_s" in spy.calls
        assert "nearest_admissible" in dir(spy.model)
    assert OneStepPlanner(cfg).clip_to_fan((0.0, 0.5)) == pytest.approx([0.0, 0.22])
