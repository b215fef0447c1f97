"""Parity with the omnicap CLI's JSON (needs OMNICAP_BIN; see conftest.py)."""

import pytest

import omnicap
from situations import random_situations, row


def xy(p) -> str:
    return f"{float(p[0])!r},{float(p[1])!r}"


def cli_query(omnicap_bin, db_path, s: dict, *extra: str) -> dict:
    return omnicap_bin(
        "query", "--db", str(db_path),
        f"--com={xy(s['com'])}", f"--com-vel={xy(s['com_vel'])}",
        "--support", s["support"], f"--support-pos={xy(s['support_pos'])}",
        f"--swing={xy(s['swing'])}", f"--reference={xy(s['reference'])}",
        *extra,
    )


def test_fig6_query_parity(omnicap_bin, preset_db, preset_db_path):
    fig6 = dict(com=(0.0, 0.0), com_vel=(-0.26, -0.14), support="right", support_pos=(0.0, 0.0),
                swing=(0.0, 0.10), reference=(0.0, 0.10))
    for lookup, refine in [("exact", 1), ("nearest-grid", 1), ("exact", 2)]:
        ctl = omnicap.Controller(preset_db, lookup=lookup, refine=refine)
        expected = cli_query(omnicap_bin, preset_db_path, fig6, "--lookup", lookup, "--refine", str(refine))
        assert ctl.decide(**fig6).to_dict() == expected
    assert expected["steps"] == 2


def test_random_query_parity(omnicap_bin, preset_db, preset_db_path):
    s = random_situations(preset_db.config, 300, seed=5)
    ctl = omnicap.Controller(preset_db)
    outcomes = set()
    checked = 0
    for i in range(300):
        args = row(s, i)
        if not all(abs(v) < float("inf") for k, p in args.items() if k != "support" for v in p):
            continue  # the CLI rejects non-finite coordinates at parse time
        expected = cli_query(omnicap_bin, preset_db_path, args)
        got = ctl.decide(**args).to_dict()
        assert got == expected, (i, args)
        outcomes.add(got["outcome"])
        checked += 1
    assert checked >= 290
    assert outcomes == {"balanced", "step", "not-capturable"}


def test_extended_model_query_parity(omnicap_bin, tmp_path):
    """The new keys (cop, cop_choice, double_support_s) on a database of the
    extended model (E1 CoP choices and E2 double support, small grid)."""
    c = omnicap.Config.preset("nao-paper")
    c.analysis.grid = 6
    c.analysis.zero_step = "capsule"
    c.analysis.cop.rings = 2
    c.analysis.cop.directions = 4
    c.robot.double_support_s = 0.05
    db = omnicap.solve(c, threads=2)
    path = tmp_path / "extended-m6.ocdb"
    db.save(path)
    ctl = omnicap.Controller(db)
    s = random_situations(c, 120, seed=3)
    steps, other_cop = 0, 0
    for i in range(120):
        args = row(s, i)
        if not all(abs(v) < float("inf") for k, p in args.items() if k != "support" for v in p):
            continue  # the CLI rejects non-finite coordinates at parse time
        expected = cli_query(omnicap_bin, path, args)
        got = ctl.decide(**args).to_dict()
        assert got == expected, (i, args)
        assert {"cop", "cop_choice", "double_support_s"} <= set(got)
        if got["outcome"] == "step":
            steps += 1
            assert got["double_support_s"] == 0.05
            other_cop += got["cop_choice"] > 0
    assert steps > 0 and other_cop > 0, (steps, other_cop)


def test_conventional_parity(omnicap_bin):
    for tau_s, steps in [(0.1, 4), (0.32, 6)]:
        expected = omnicap_bin("conventional", "--tau-s", repr(tau_s), "--steps", str(steps))
        assert omnicap.conventional_radii(omnicap.Config.preset("nao-paper"), tau_s, steps=steps) == expected


@pytest.mark.parametrize("controller, cli", [
    ("exact", ["--controller", "omnicap"]),
    ("nearest-grid", ["--controller", "omnicap", "--lookup", "nearest-grid"]),
    ("conventional", ["--controller", "conventional"]),
    ("one-step", ["--controller", "one-step"]),
])
def test_simulate_parity(omnicap_bin, preset_db, preset_db_path, controller, cli):
    expected = omnicap_bin("simulate", "--scenario", "fig6", "--db", str(preset_db_path), *cli)
    expected.pop("plots")
    assert omnicap.simulate("fig6", controller=controller, db=preset_db) == expected
