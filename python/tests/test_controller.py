"""omnicap.Controller: decide, decide_batch, capture_region, errors."""

import math
import threading

import numpy as np
import pytest

import omnicap
from situations import random_situations, row

FIG6 = dict(com=(0.0, 0.0), com_vel=(-0.26, -0.14), support="right", support_pos=(0.0, 0.0),
            swing=(0.0, 0.10), reference=(0.0, 0.10))


def test_fig6_decision(preset_db):
    ctl = omnicap.Controller(preset_db)
    d = ctl.decide(**FIG6)
    assert d.outcome == "step" and d.capturable and d.steps == 2  # the paper: two steps
    assert isinstance(d.landing, tuple) and len(d.landing) == 2
    omega0 = math.sqrt(9.81 / 0.3)
    assert d.icp == pytest.approx((-0.26 / omega0, -0.14 / omega0), rel=1e-12)
    r, theta = d.landing_support_polar
    assert math.hypot(*d.landing) == pytest.approx(r)
    assert 0.09 - 1e-12 <= r <= 0.22 + 1e-12
    # eq. 7: tau = |landing - swing| / v_max + dt_min
    dist = math.hypot(d.landing[0] - 0.0, d.landing[1] - 0.10)
    assert d.step_duration_s == pytest.approx(dist / 1.0 + 0.1, rel=1e-12)
    assert d.regions and min(d.regions) == 2 and all(isinstance(k, int) for k in d.regions)
    assert d.input_level == 2 and d.lookup == "exact" and d.refine == 1 and d.candidates == 441
    assert set(d.state) == {"r_cp_m", "theta_cp_rad", "r_sw_m", "theta_sw_rad"}
    # positional call, defaults for support and support_pos
    same = ctl.decide((0.0, 0.0), (-0.26, -0.14), "right", (0.0, 0.0), (0.0, 0.10), (0.0, 0.10))
    assert same.to_dict() == d.to_dict()
    dflt = ctl.decide((0.0, 0.0), [-0.26, -0.14], swing=np.array([0.0, 0.10]), reference=(0.0, 0.10))
    assert dflt.to_dict() == d.to_dict()
    assert "steps=2" in repr(d)
    # the paper's model: its CoP (choice 0), the point of the support foot
    # nearest the ICP, and no double support
    assert d.cop_choice == 0 and d.double_support_s == 0.0
    assert math.hypot(*d.cop) == pytest.approx(0.04, rel=1e-12)
    assert d.cop == pytest.approx(tuple(0.04 * v / math.hypot(*d.icp) for v in d.icp), rel=1e-9)


def test_balanced_and_invalid(small_db):
    ctl = omnicap.Controller(small_db)
    d = ctl.decide((0.01, 0.0), (0.0, 0.0), swing=(0.0, 0.1), reference=(0.0, 0.1))
    assert (d.outcome, d.steps, d.capturable, d.landing, d.step_duration_s, d.regions) == (
        "balanced", 0, True, None, None, None)
    for bad in [dict(com=(math.nan, 0.0)), dict(swing=(0.0, math.inf)), dict(reference=(0.0, -math.inf))]:
        args = dict(com=(0.0, 0.0), com_vel=(0.3, 0.0), swing=(0.0, 0.1), reference=(0.0, 0.1))
        args.update(bad)
        d = ctl.decide(**args)
        assert d.outcome == "invalid-input" and not d.capturable and d.steps is None and d.landing is None


def test_not_capturable_is_a_best_effort(small_db):
    ctl = omnicap.Controller(small_db)
    d = ctl.decide((0.0, 0.0), (3.0, 0.0), swing=(0.0, 0.1), reference=(0.0, 0.1))
    assert d.outcome == "not-capturable" and not d.capturable and d.steps is None
    assert d.landing is not None and d.input_level == 255 and d.regions == {}


def test_batch_equals_single(small_db, small_config):
    s = random_situations(small_config, 400, seed=11)
    for lookup, refine in [("exact", 1), ("nearest-grid", 1), ("exact", 2)]:
        ctl = omnicap.Controller(small_db, lookup=lookup, refine=refine)
        b = ctl.decide_batch(s["com"], s["com_vel"], s["support_pos"], s["swing"], s["reference"],
                             support=s["support"])
        outcomes = set()
        for i in range(400):
            d = ctl.decide(**row(s, i))
            outcomes.add(d.outcome)
            assert b["steps"][i] == (-1 if d.steps is None else d.steps)
            assert b["capturable"][i] == d.capturable
            assert b["input_level"][i] == d.input_level
            assert np.array_equal(b["icp"][i], d.icp, equal_nan=True)
            if d.landing is None:
                assert np.isnan(b["landing"][i]).all() and np.isnan(b["step_duration_s"][i])
                assert np.isnan(b["cop"][i]).all() and np.isnan(b["double_support_s"][i])
                assert b["cop_choice"][i] == -1 and d.cop is None and d.cop_choice is None
            else:
                assert tuple(b["landing"][i]) == d.landing
                assert b["step_duration_s"][i] == d.step_duration_s
                assert tuple(b["cop"][i]) == d.cop
                assert b["cop_choice"][i] == d.cop_choice
                assert b["double_support_s"][i] == d.double_support_s
        assert outcomes == {"balanced", "step", "not-capturable", "invalid-input"}


def test_batch_shapes_dtypes_and_broadcast(small_db, small_config):
    ctl = omnicap.Controller(small_db)
    n = 50
    s = random_situations(small_config, n, seed=3)
    b = ctl.decide_batch(s["com"], s["com_vel"], s["support_pos"], s["swing"], s["reference"])
    expect = {"steps": (np.int16, (n,)), "capturable": (np.bool_, (n,)), "landing": (np.float64, (n, 2)),
              "step_duration_s": (np.float64, (n,)), "icp": (np.float64, (n, 2)),
              "input_level": (np.uint8, (n,)), "cop": (np.float64, (n, 2)),
              "cop_choice": (np.int16, (n,)), "double_support_s": (np.float64, (n,))}
    assert set(b) == set(expect)
    for k, (dtype, shape) in expect.items():
        assert b[k].dtype == dtype and b[k].shape == shape, k
    # support defaults to "right" for every row; (2,) points broadcast; lists and float32 convert
    one = ctl.decide_batch(s["com"].astype(np.float32).tolist(), s["com_vel"], (0.0, 0.0),
                           [0.0, 0.1], np.array([0.0, 0.1]), support="left")
    for i in (0, 17, 49):
        d = ctl.decide(tuple(np.float64(np.float32(s["com"][i]))), tuple(s["com_vel"][i]), "left",
                       (0.0, 0.0), (0.0, 0.1), (0.0, 0.1))
        assert one["steps"][i] == (-1 if d.steps is None else d.steps)
    empty = ctl.decide_batch(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)),
                             np.zeros((0, 2)))
    assert empty["landing"].shape == (0, 2) and empty["steps"].shape == (0,)


def test_batch_input_errors(small_db):
    ctl = omnicap.Controller(small_db)
    z = np.zeros((5, 2))
    with pytest.raises(ValueError, match="`swing` has 4 rows but `com` has 5"):
        ctl.decide_batch(z, z, z, np.zeros((4, 2)), z)
    with pytest.raises(ValueError, match=r"`com_vel` must have shape \(n, 2\)"):
        ctl.decide_batch(z, np.zeros((5, 3)), z, z, z)
    with pytest.raises(ValueError, match="`reference` must have shape"):
        ctl.decide_batch(z, z, z, z, np.zeros((5, 2, 1)))
    with pytest.raises(TypeError, match="`com`"):
        ctl.decide_batch([["a", "b"]], z, z, z, z)
    with pytest.raises(ValueError, match=r"support\[2\]"):
        ctl.decide_batch(z, z, z, z, z, support=["right", "left", "up", "right", "left"])
    with pytest.raises(ValueError, match="`support` has 2 rows"):
        ctl.decide_batch(z, z, z, z, z, support=["right", "left"])
    with pytest.raises(TypeError, match="support"):
        ctl.decide_batch(z, z, z, z, z, support=3)


def test_decide_argument_errors(small_db):
    ctl = omnicap.Controller(small_db)
    ok = dict(com=(0.0, 0.0), com_vel=(0.3, 0.0), swing=(0.0, 0.1), reference=(0.0, 0.1))
    with pytest.raises(ValueError, match="support"):
        ctl.decide(**{**ok, "support": "middle"})
    with pytest.raises(TypeError, match="support"):
        ctl.decide(**{**ok, "support": 1})
    with pytest.raises(TypeError, match="`com_vel` must be a pair"):
        ctl.decide(**{**ok, "com_vel": (1.0, 2.0, 3.0)})
    with pytest.raises(TypeError, match="`com` must be a pair"):
        ctl.decide(**{**ok, "com": "xy"})
    with pytest.raises(TypeError, match="missing required argument `swing`"):
        ctl.decide((0.0, 0.0), (0.3, 0.0), reference=(0.0, 0.1))
    with pytest.raises(TypeError, match="missing required argument `reference`"):
        ctl.decide((0.0, 0.0), (0.3, 0.0), swing=(0.0, 0.1))


def test_controller_option_errors(small_db):
    with pytest.raises(ValueError, match="lookup"):
        omnicap.Controller(small_db, lookup="nearest")
    for refine in (0, 17, -1):
        with pytest.raises(ValueError, match="refine"):
            omnicap.Controller(small_db, refine=refine)
    ctl = omnicap.Controller(small_db, lookup="nearest-grid", refine=3)
    assert (ctl.lookup, ctl.refine) == ("nearest-grid", 3)
    assert ctl.candidates > (small_db.grid + 1) ** 2


def test_capture_region(preset_db):
    ctl = omnicap.Controller(preset_db)
    landings, levels = ctl.capture_region(**FIG6)
    assert landings.dtype == np.float64 and landings.shape == (441, 2)
    assert levels.dtype == np.uint8 and levels.shape == (441,)
    d = ctl.decide(**FIG6)
    counts = {int(n): int((levels == n).sum()) for n in np.unique(levels) if n != 255}
    assert counts == d.regions
    # the decision lands on a candidate of the region, in world xy
    assert np.isclose(landings, d.landing, rtol=0, atol=1e-12).all(axis=1).any()
    # mirrored for left support: same levels, y reflected about the support foot
    left = dict(FIG6, support="left", com_vel=(-0.26, 0.14), swing=(0.5, 0.10), reference=(0.5, 0.10),
                support_pos=(0.5, 0.2), com=(0.5, 0.2))
    l2, lv2 = ctl.capture_region(**left)
    assert np.array_equal(lv2, levels)
    assert np.allclose(l2 - (0.5, 0.2), landings * (1, -1), atol=1e-12)
    _, balanced = ctl.capture_region((0.0, 0.0), (0.0, 0.0), swing=(0.0, 0.1), reference=(0.0, 0.1))
    assert (balanced == 255).all()


def test_decide_batch_releases_the_gil(preset_db, preset_db_path):
    # another Python thread keeps running while a long batch is decided
    ctl = omnicap.Controller(preset_db)
    n = 200_000
    z = np.zeros((n, 2))
    vel = np.tile([-0.26, -0.14], (n, 1))
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        ctl.decide_batch(z, vel, z, np.tile([0.0, 0.1], (n, 1)), np.tile([0.0, 0.1], (n, 1)))
    finally:
        done.set()
        t.join()
    assert len(ticks) >= 3


# --- invalid decisions report no region; argument types ---


@pytest.mark.parametrize("field, value", [("reference", (2e6, 0.1)), ("reference", (0.0, 1e6 + 0.5)),
                                          ("swing", (-3e6, 0.0)), ("com", (0.0, math.nan))])
def test_an_invalid_decision_reports_no_region(preset_db, field, value):
    # beyond 1e6 m the outcome was "invalid-input" but `regions` was
    # {1: 9, 2: 1, 3: 1} and capture_region returned 11 finite levels
    ctl = omnicap.Controller(preset_db)
    args = dict(FIG6, **{field: value})
    d = ctl.decide(**args)
    assert d.outcome == "invalid-input"
    assert d.regions is None and d.to_dict()["regions"] is None
    _, levels = ctl.capture_region(**args)
    assert (levels == 255).all()


def test_points_are_pairs_of_numbers_not_strings_or_bools(small_db):
    ctl = omnicap.Controller(small_db)
    ok = dict(com=(0.0, 0.0), com_vel=(0.3, 0.0), swing=(0.0, 0.1), reference=(0.0, 0.1))
    # b'ab' used to be the point (97, 98)
    for bad in (b"ab", bytearray(b"ab"), "ab", (True, 0.0), [0.0, False], {0: 0.0, 1: 0.1}, (0.0,),
                (0.0, 0.1, 0.2)):
        with pytest.raises(TypeError, match="`swing` must be a pair of numbers"):
            ctl.decide(**{**ok, "swing": bad})
    # numbers of any kind still are
    d = ctl.decide(**{**ok, "com": (np.float32(0.0), 0), "swing": [0, np.float64(0.1)]})
    assert d.to_dict() == ctl.decide(**ok).to_dict()
    assert ctl.decide(**{**ok, "swing": np.array([0.0, 0.1])}).to_dict() == ctl.decide(**ok).to_dict()


@pytest.mark.parametrize("bad", [
    np.array([[1 + 2j, 0.0]]),
    np.array([["2020-01-01", "2020-01-02"]], dtype="datetime64[D]"),
    np.array([[1, 2]], dtype="timedelta64[s]"),
    np.array([[None, None]]),
    [[None, 0.0]],
    np.array([[True, False]]),
    "ab",
    b"ab",
])
def test_batch_columns_must_be_real_numbers(small_db, bad):
    # complex, datetime64 and None arrays used to be accepted (imaginary
    # parts dropped, dates as day numbers, None as NaN)
    ctl = omnicap.Controller(small_db)
    z = np.zeros((1, 2))
    with pytest.raises(TypeError, match="`swing`"):
        ctl.decide_batch(z, z, z, bad, z)


def test_batch_support_needs_a_length(small_db):
    # itertools.repeat('right') used to be read until memory ran out
    import itertools

    ctl = omnicap.Controller(small_db)
    z = np.zeros((3, 2))
    with pytest.raises(TypeError, match="`support` must be .* with a length"):
        ctl.decide_batch(z, z, z, z, z, support=itertools.repeat("right"))
    with pytest.raises(TypeError, match="with a length"):
        ctl.decide_batch(z, z, z, z, z, support=(s for s in ["right"] * 3))
    # the length is checked against the rows before an element is read
    class Endless:
        def __len__(self):
            return 2

        def __iter__(self):
            raise AssertionError("read before its length was checked")

    with pytest.raises(ValueError, match="`support` has 2 rows but `com` has 3"):
        ctl.decide_batch(z, z, z, z, z, support=Endless())
    out = ctl.decide_batch(z, z, z, z, z, support=np.array(["left", "right", "left"]))
    assert out["steps"].shape == (3,)


def test_option_arguments_name_themselves_and_their_values(small_db):
    # lookup=None said "'None' is not an instance of 'str'"
    with pytest.raises(TypeError, match=r'`lookup` must be one of "exact", "nearest-grid", got None'):
        omnicap.Controller(small_db, lookup=None)
    with pytest.raises(ValueError, match=r'`lookup` must be one of "exact", "nearest-grid", got "near"'):
        omnicap.Controller(small_db, lookup="near")
    # refine=True used to be refine 1
    for bad in (True, False, 1.0, "1", None):
        with pytest.raises(TypeError, match="`refine` must be an int"):
            omnicap.Controller(small_db, refine=bad)
    for bad in (0, 17, 2**63, -(2**70)):
        with pytest.raises(ValueError, match=r"`refine` must lie in 1\.\.=16"):
            omnicap.Controller(small_db, refine=bad)
    assert omnicap.Controller(small_db, refine=np.int64(2)).refine == 2
