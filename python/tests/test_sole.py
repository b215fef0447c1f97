"""Config.robot.sole: the [robot.sole] table as a live, validated view, its TOML
round trip, and a sole solve with feet.md F5's reference counts at M = 10."""

import numpy as np
import pytest

import omnicap


def _sole_config(length_m=0.10, width_m=0.08, grid=10):
    c = omnicap.Config.preset("nao-paper")
    c.analysis.grid = grid
    c.robot.sole = (length_m, width_m)
    return c


def test_sole_is_none_for_the_disk_and_a_view_once_set():
    c = omnicap.Config.preset("nao-paper")
    assert c.robot.sole is None
    assert "sole" in dir(c.robot)
    c.robot.sole = (0.10, 0.08)
    assert c.robot.foot_radius_m == 0.0
    assert isinstance(c.robot.sole, omnicap.SoleSection)
    assert (c.robot.sole.length_m, c.robot.sole.width_m) == (0.10, 0.08)
    c.robot.sole.length_m = 0.127
    assert c.robot.sole.length_m == 0.127
    assert sorted(dir(c.robot.sole)) == ["length_m", "width_m"]
    c.robot.sole = {"length_m": 0.2, "width_m": 0.1}
    assert (c.robot.sole.length_m, c.robot.sole.width_m) == (0.2, 0.1)
    assert "sole_m=(0.2, 0.1)" in repr(c)


def test_bad_soles_are_refused_by_name_and_leave_the_config():
    c = _sole_config()
    with pytest.raises(ValueError, match="robot.sole.width_m"):
        c.robot.sole.width_m = -0.1
    with pytest.raises(ValueError, match="robot.sole.length_m"):
        c.robot.sole = (0.0, 0.08)
    assert (c.robot.sole.length_m, c.robot.sole.width_m) == (0.10, 0.08)
    with pytest.raises(AttributeError, match="height_m"):
        c.robot.sole.height_m = 0.1
    with pytest.raises(AttributeError, match="height_m"):
        c.robot.sole = {"length_m": 0.1, "width_m": 0.08, "height_m": 0.1}
    with pytest.raises(TypeError):
        c.robot.sole = 0.1
    with pytest.raises(TypeError):
        c.robot.sole = (0.1, 0.08, 0.05)
    with pytest.raises(ValueError, match="robot.sole"):
        c.robot.sole = None
    # the sole and the disk radius both: both named
    with pytest.raises(ValueError, match="robot.foot_radius_m"):
        c.robot.foot_radius_m = 0.04
    # E1's choices work with a sole (model.md section 11.5)
    c.analysis.cop.rings = 2
    assert c.analysis.cop.rings == 2


def test_sole_toml_round_trip():
    c = _sole_config(0.127, 0.078)
    text = c.to_toml()
    assert "[robot.sole]" in text and "foot_radius_m =" not in text
    back = omnicap.Config.from_toml(text)
    assert back == c
    assert (back.robot.sole.length_m, back.robot.sole.width_m) == (0.127, 0.078)


def test_sole_solve_gives_the_reference_counts():
    db = omnicap.solve(_sole_config())
    levels = np.asarray(db.levels)
    balanced = int((levels == 0).sum())
    sizes = [int((levels <= n).sum()) for n in range(1, 5)]
    assert [balanced, *sizes] == [1815, 4084, 4292, 4292, 4292]
    assert db.balanced == 1815
    assert db.basin_sizes == [4084, 4292]
    disk = omnicap.Config.preset("nao-paper")
    disk.analysis.grid = 6
    assert omnicap.solve(disk).balanced == 0


def test_model_foot_tests_are_the_rectangles():
    """Config.model()'s foot tests with a sole (feet.md F1-F3), by hand: a
    0.10 x 0.08 m sole, half extents (0.05, 0.04)."""
    m = _sole_config().model()
    assert m.sole_m == (0.10, 0.08)
    assert m.foot_radius_m == pytest.approx(0.04)  # the inner radius w_in
    # strict inside (P0 is open): on an edge is outside
    assert m.foot_contains((0.049, 0.039)) and m.foot_contains((-0.049, -0.039))
    assert not m.foot_contains((0.05, 0.0)) and not m.foot_contains((0.0, -0.04))
    # inside the rectangle but outside the 4 cm inscribed disk: the disk would step
    assert m.foot_contains((0.045, 0.0)) and not omnicap.Config.preset("nao-paper").model().foot_contains((0.045, 0.0))
    # the nearest point: the ICP itself inside, clamped beside a side, the corner beyond it
    assert m.nearest_cop((0.01, -0.02)) == (0.01, -0.02)
    assert m.nearest_cop((0.08, 0.01)) == (0.05, 0.01)
    assert m.nearest_cop((-0.2, -0.3)) == (-0.05, -0.04)
    # the hull of the sole at 0 and a copy at (0, 0.1): x in (-0.05, 0.05), y in (-0.04, 0.14)
    u = (0.0, 0.10)
    assert m.hull_contains((0.049, 0.05), u) and m.hull_contains((0.0, 0.139), u)
    assert not m.hull_contains((0.05, 0.05), u) and not m.hull_contains((0.0, 0.14), u)
    assert m.hull_nearest((0.0, 0.05), u) == (0.0, 0.05)  # between the soles: itself
    assert m.hull_nearest((0.09, 0.05), u) == pytest.approx((0.05, 0.05))  # beside the bridge
    assert m.hull_nearest((0.09, 0.2), u) == pytest.approx((0.05, 0.14))  # beyond the far corner
    # a diagonal placement: the hull's slanted edge joins the corners (0.05, -0.04) and
    # (0.15, 0.06); the point (0.15, -0.04) projects onto its midpoint (0.1, 0.01)
    assert m.hull_nearest((0.15, -0.04), (0.10, 0.10)) == pytest.approx((0.10, 0.01))
    # a disk configuration has none of it
    d = omnicap.Config.preset("nao-paper").model()
    assert d.sole_m is None and d.foot_contains((0.039, 0.0)) and d.nearest_cop((0.08, 0.0)) == pytest.approx((0.04, 0.0))
    with pytest.raises(ValueError, match="icp"):
        m.foot_contains((float("nan"), 0.0))
