"""The package ships its type stubs and marker, and they cover the API."""

import ast
from pathlib import Path

import pytest

import omnicap


def test_stubs_and_py_typed_are_installed():
    pkg = Path(omnicap.__file__).parent
    assert (pkg / "py.typed").is_file()
    stub = ast.parse((pkg / "__init__.pyi").read_text())
    defined = {n.name for n in stub.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    defined |= {t.id for n in stub.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    missing = set(omnicap.__all__) - defined - {"__version__"}
    assert not missing, f"not in __init__.pyi: {missing}"
    for name in omnicap.__all__:
        assert hasattr(omnicap, name)


def test_docstrings_carry_units():
    assert "[m/s]" in omnicap.Controller.decide.__doc__
    assert "[s]" in omnicap.Decision.step_duration_s.__doc__
    assert "metres and radians" in omnicap.Database.axes.__doc__ or "[rad]" in omnicap.Database.axes.__doc__


def _stub_class(name: str) -> ast.ClassDef:
    stub = ast.parse((Path(omnicap.__file__).parent / "__init__.pyi").read_text())
    return next(n for n in stub.body if isinstance(n, ast.ClassDef) and n.name == name)


def _stub_members(name: str) -> set:
    body = _stub_class(name).body
    out = {n.name for n in body if isinstance(n, ast.FunctionDef)}
    return out | {n.target.id for n in body if isinstance(n, ast.AnnAssign)}


def test_stubs_cover_decision_and_config_tables():
    public = {k for k in dir(omnicap.Decision) if not k.startswith("_")}
    assert public >= {"cop", "cop_choice", "double_support_s"}
    assert public <= _stub_members("Decision"), public - _stub_members("Decision")
    c = omnicap.Config.preset("nao-paper")
    for cls, view in [("RobotSection", c.robot), ("AnalysisSection", c.analysis),
                      ("CopSection", c.analysis.cop)]:
        keys = set(dir(view))
        assert keys <= _stub_members(cls), (cls, keys - _stub_members(cls))


def _stub_annotated(name: str) -> list:
    return [n.target.id for n in _stub_class(name).body if isinstance(n, ast.AnnAssign)]


def test_robot_keys_are_one_table_in_the_stubs_and_the_toml():
    # the [robot] keys come from one Rust field table (omnicap_io::config::ROBOT_FIELDS): the
    # attributes (dir, get, set), the TOML template and the stubs list the same keys, in order
    tomllib = pytest.importorskip("tomllib")
    c = omnicap.Config.preset("nao-paper")
    c.analysis.zero_step = "capsule"
    c.robot.double_support_s = 0.05  # the optional key is written only when set
    # in table order (dir() sorts); `sole` is the [robot.sole] table, written only when set
    table = [k for k in c.robot.__dir__() if k != "sole"]
    assert list(c.robot.__dir__())[-1] == "sole"
    assert _stub_annotated("RobotSection") == table
    assert list(tomllib.loads(c.to_toml())["robot"]) == table
    for key in table:
        value = getattr(c.robot, key)
        assert value == tomllib.loads(c.to_toml())["robot"][key]
        setattr(c.robot, key, value)  # every key of the table is settable
    assert _stub_members("Model") >= {k for k in dir(omnicap.Model) if not k.startswith("_")}
