"""Shared fixtures: databases solved once per test session.

The parity tests compare with the omnicap CLI; they need its binary in
``OMNICAP_BIN`` (``.ci/run`` sets it) and are skipped, saying so, only when
that variable is unset.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

import omnicap


@pytest.fixture(scope="session")
def small_config() -> omnicap.Config:
    """The preset at a coarse grid (M = 10), for fast tests."""
    c = omnicap.Config.preset("nao-paper")
    c.analysis.grid = 10
    return c


@pytest.fixture(scope="session")
def small_db(small_config: omnicap.Config) -> omnicap.Database:
    return omnicap.solve(small_config, threads=2)


@pytest.fixture(scope="session")
def preset_db() -> omnicap.Database:
    """The paper's preset (M = 20), for the Fig. 6 tests."""
    return omnicap.solve(omnicap.Config.preset("nao-paper"))


@pytest.fixture(scope="session")
def preset_db_path(preset_db: omnicap.Database, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("db") / "nao-paper-m20.ocdb"
    preset_db.save(path)
    return path


@pytest.fixture(scope="session")
def omnicap_bin():
    """Runs the CLI with the given arguments and returns its JSON output."""
    exe = os.environ.get("OMNICAP_BIN")
    if not exe:
        pytest.skip("OMNICAP_BIN is not set: the parity tests need the omnicap CLI binary")
    if not Path(exe).is_file():
        pytest.fail(f"OMNICAP_BIN={exe!r} is not a file")

    def run(*args: str):
        out = subprocess.run(
            [exe, *args, "--json"], check=True, capture_output=True, text=True
        )
        return json.loads(out.stdout)

    return run
