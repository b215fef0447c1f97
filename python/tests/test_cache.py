"""The one database cache: the CLI, ``omnicap.solve(..., cache=True)``, ``simulate()``
and the MuJoCo module read and write the same file (``omnicap.cache_path``)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import omnicap


def small(grid: int = 6) -> omnicap.Config:
    c = omnicap.Config.preset("nao-paper")
    c.analysis.grid = grid
    return c


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    d = tmp_path / "cache"
    monkeypatch.setenv("OMNICAP_CACHE_DIR", str(d))
    monkeypatch.delenv("OMNICAP_CACHE", raising=False)
    return d


def events_of(config: omnicap.Config) -> tuple[omnicap.Database, list]:
    seen: list = []
    db = omnicap.solve(config, cache=True, progress=seen.append, threads=2)
    return db, seen


def test_one_variable_then_xdg_then_home(tmp_path, monkeypatch):
    monkeypatch.setenv("OMNICAP_CACHE_DIR", str(tmp_path / "a"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "x"))
    assert Path(omnicap.cache_dir()) == tmp_path / "a"
    monkeypatch.delenv("OMNICAP_CACHE_DIR")
    assert Path(omnicap.cache_dir()) == tmp_path / "x" / "omnicap"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "h"))
    assert Path(omnicap.cache_dir()) == tmp_path / "h" / ".cache" / "omnicap"
    c = small()
    p = Path(omnicap.cache_path(c))
    assert p.parent == tmp_path / "h" / ".cache" / "omnicap"
    assert p.name.startswith("nao-paper-m6-disk-") and p.suffix == ".ocdb"
    c.robot.swing_speed_mps = 0.9
    assert Path(omnicap.cache_path(c)) != p  # keyed by the whole configuration


def test_python_solves_once_then_loads(cache):
    c = small()
    db, seen = events_of(c)
    assert seen, "the first call solves"
    path = Path(omnicap.cache_path(c))
    assert sorted(cache.iterdir()) == [path]
    again, seen = events_of(c)
    assert seen == [], "the second call loads the cached file"
    assert (again.levels == db.levels).all() and again.config == c
    # another configuration: another file, solved
    other, seen = events_of(small(5))
    assert seen and len(list(cache.iterdir())) == 2
    # cache=False never reads or writes it
    os.remove(path)
    omnicap.solve(c, threads=2)
    assert not path.exists()


def test_a_corrupt_cache_file_is_solved_again_and_replaced(cache):
    c = small()
    path = Path(omnicap.cache_path(c))
    path.parent.mkdir(parents=True)
    path.write_bytes(b"not a database")
    db, seen = events_of(c)
    assert seen
    assert (omnicap.Database.load(path).levels == db.levels).all()


def test_an_unwritable_cache_is_a_warning_not_an_error(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache directory would be")
    monkeypatch.setenv("OMNICAP_CACHE_DIR", str(blocker))
    with pytest.warns(RuntimeWarning, match="could not cache the database"):
        db = omnicap.solve(small(), cache=True, threads=2)
    assert db.grid == 6


def cli(omnicap_bin_path: str, cache: Path, *args: str) -> None:
    env = dict(os.environ, OMNICAP_CACHE_DIR=str(cache))
    subprocess.run([omnicap_bin_path, *args, "--json"], check=True, capture_output=True, env=env)


@pytest.fixture
def omnicap_exe(omnicap_bin) -> str:
    return os.environ["OMNICAP_BIN"]


QUERY = ("query", "--grid", "6", "--com=0,0", "--com-vel=0.1,0.3", "--support", "right", "--support-pos=0,0",
         "--swing=0,0.1", "--reference=0,0.1")


def test_the_cli_and_python_hit_the_same_file(cache, omnicap_exe):
    c = small()
    path = Path(omnicap.cache_path(c))
    # the CLI solves and caches ...
    cli(omnicap_exe, cache, *QUERY)
    assert sorted(cache.iterdir()) == [path]
    # ... and Python loads that file without solving
    db, seen = events_of(c)
    assert seen == []
    assert (db.levels == omnicap.solve(c, threads=2).levels).all()
    # Python's file is what the CLI reads: it is not rewritten
    os.remove(path)
    events_of(c)
    before = path.stat()
    cli(omnicap_exe, cache, *QUERY)
    after = path.stat()
    assert (after.st_ino, after.st_mtime_ns) == (before.st_ino, before.st_mtime_ns)
    assert sorted(cache.iterdir()) == [path]


def test_simulate_takes_the_preset_from_the_cache(cache):
    # a fresh process: the preset is kept per process once loaded
    env = dict(os.environ, OMNICAP_CACHE_DIR=str(cache))
    code = "import omnicap; r = omnicap.simulate(); assert r['captured'], r"
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    path = Path(omnicap.cache_path(omnicap.Config.preset("nao-paper")))
    assert sorted(cache.iterdir()) == [path]
    # the next process loads it: the file stays as it is
    before = path.stat()
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    after = path.stat()
    assert (after.st_ino, after.st_mtime_ns) == (before.st_ino, before.st_mtime_ns)


def test_the_mujoco_module_uses_the_one_cache(cache, monkeypatch):
    pytest.importorskip("mujoco")
    from omnicap.mujoco import derive

    assert derive.cache_dir() == cache
    c = small()
    derive.database(c, omnicap)
    assert sorted(cache.iterdir()) == [Path(omnicap.cache_path(c))]
    # the old variable is not read, and saying so
    monkeypatch.delenv("OMNICAP_CACHE_DIR")
    monkeypatch.setenv("OMNICAP_CACHE", str(cache))
    with pytest.warns(UserWarning, match="OMNICAP_CACHE_DIR"):
        derive.cache_dir()
