"""omnicap.solve and omnicap.Database: arrays, files and every error kind."""

import _thread
import os
import struct
import threading
import time
import zlib

import numpy as np
import pytest

import omnicap


def test_levels_shape_dtype_and_counts(small_db, small_config):
    m = small_config.analysis.grid
    levels = small_db.levels
    assert levels.dtype == np.uint8
    assert levels.shape == (m + 1,) * 4
    assert small_db.grid == m
    capturable = levels != 255
    sizes = small_db.basin_sizes
    assert sizes == sorted(sizes) and sizes[-1] == int(capturable.sum()) > 0
    assert small_db.new_states_per_level == [int((levels == n).sum()) for n in range(1, len(sizes) + 1)]
    assert np.cumsum(small_db.new_states_per_level).tolist() == sizes
    assert levels.max(initial=0, where=capturable) == len(sizes)
    # levels is a copy: writing to it changes nothing
    levels[...] = 0
    assert (small_db.levels != 0).any()


def test_axes_in_metres_and_radians(small_db, small_config):
    axes = small_db.axes
    m = small_config.analysis.grid
    assert len(axes) == 4
    for a in axes:
        assert a.dtype == np.float64 and a.shape == (m + 1,)
        assert np.all(np.diff(a) > 0)
    r_cp, theta_cp, r_sw, theta_sw = axes
    assert r_cp[0] == pytest.approx(small_config.robot.foot_radius_m) and r_cp[-1] == pytest.approx(small_config.analysis.icp_max_m)
    assert theta_cp[-1] - theta_cp[0] <= 2 * np.pi + 1e-12
    r = small_config.robot
    assert r_sw[0] == pytest.approx(r.step_length_min_m) and r_sw[-1] == pytest.approx(r.step_length_max_m)
    assert theta_sw[0] == pytest.approx(np.radians(r.theta_f_min_deg))
    assert theta_sw[-1] == pytest.approx(np.radians(r.theta_f_max_deg))


def test_fig6_basin_sizes(preset_db):
    # the stored preset's |P_N|: P_1 is the states one step from rest
    assert len(preset_db.basin_sizes) >= 2
    assert preset_db.config == omnicap.Config.preset("nao-paper")


def test_solve_threads_and_progress(small_config, small_db):
    again = omnicap.solve(small_config, threads=1, progress=True)
    assert np.array_equal(again.levels, small_db.levels)
    with pytest.raises(ValueError, match="threads"):
        omnicap.solve(small_config, threads=0)


def test_save_load_round_trip(small_db, tmp_path):
    path = tmp_path / "small.ocdb"
    small_db.save(path)
    back = omnicap.Database.load(path)
    assert np.array_equal(back.levels, small_db.levels)
    assert back.config == small_db.config
    assert back.basin_sizes == small_db.basin_sizes


@pytest.fixture()
def db_bytes(small_db, tmp_path) -> bytes:
    path = tmp_path / "orig.ocdb"
    small_db.save(path)
    return path.read_bytes()


def sections(data: bytes) -> dict:
    """tag -> (header offset, payload offset, payload length)."""
    out, off = {}, 32
    while off < len(data):
        tag = data[off : off + 4].decode()
        (length,) = struct.unpack_from("<Q", data, off + 4)
        out[tag] = (off, off + 24, length)
        off += 24 + length
    return out


def with_header_crc(data: bytearray) -> bytes:
    struct.pack_into("<I", data, 28, zlib.crc32(bytes(data[:28])))
    return bytes(data)


def with_section_crc(data: bytearray, tag: str) -> bytes:
    head, payload, length = sections(bytes(data))[tag]
    struct.pack_into("<I", data, head + 12, zlib.crc32(bytes(data[payload : payload + length])))
    return bytes(data)


def not_ours(data: bytes) -> bytes:
    return b"PK\x03\x04" + data[4:]


def too_old(data: bytes) -> bytes:
    d = bytearray(data)
    struct.pack_into("<I", d, 8, 0)
    return with_header_crc(d)


def too_new(data: bytes) -> bytes:
    d = bytearray(data)
    struct.pack_into("<I", d, 8, 99)
    return with_header_crc(d)


def truncated(data: bytes) -> bytes:
    return data[: len(data) - 100]


def checksum(data: bytes) -> bytes:
    d = bytearray(data)
    _, payload, length = sections(data)["LEVL"]
    d[payload + length // 2] ^= 0x01
    return bytes(d)


def corrupt(data: bytes) -> bytes:
    d = bytearray(data)
    d[20] = 1  # a reserved header byte
    return with_header_crc(d)


def mismatch(data: bytes) -> bytes:
    d = bytearray(data)
    _, payload, _ = sections(data)["STAT"]
    (first,) = struct.unpack_from("<Q", d, payload + 4)
    struct.pack_into("<Q", d, payload + 4, first + 1)  # |P_1| off by one
    return with_section_crc(d, "STAT")


@pytest.mark.parametrize(
    "damage, error, message",
    [
        (not_ours, omnicap.NotOmnicapFileError, "not an omnicap database"),
        (too_old, omnicap.DatabaseTooOldError, "too old"),
        (too_new, omnicap.DatabaseTooNewError, "newer"),
        (truncated, omnicap.DatabaseTruncatedError, "truncated"),
        (checksum, omnicap.DatabaseChecksumError, r'checksum of section "LEVL"'),
        (corrupt, omnicap.DatabaseCorruptError, "reserved"),
        (mismatch, omnicap.DatabaseMismatchError, "counts"),
    ],
)
def test_every_database_error_kind(db_bytes, tmp_path, damage, error, message):
    path = tmp_path / "damaged.ocdb"
    path.write_bytes(damage(db_bytes))
    with pytest.raises(error, match=message) as info:
        omnicap.Database.load(path)
    assert isinstance(info.value, omnicap.DatabaseError)
    assert issubclass(error, omnicap.DatabaseError) and error is not omnicap.DatabaseError


def test_errors_are_distinct_classes():
    kinds = {
        omnicap.NotOmnicapFileError,
        omnicap.DatabaseTooOldError,
        omnicap.DatabaseTooNewError,
        omnicap.DatabaseTruncatedError,
        omnicap.DatabaseChecksumError,
        omnicap.DatabaseCorruptError,
        omnicap.DatabaseMismatchError,
    }
    assert len(kinds) == 7
    for a in kinds:
        for b in kinds - {a}:
            assert not issubclass(a, b)


def test_file_errors_are_os_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.ocdb"):
        omnicap.Database.load(tmp_path / "missing.ocdb")
    with pytest.raises(IsADirectoryError, match="not a regular file"):
        omnicap.Database.load(tmp_path)  # a directory


# --- memory budget, threads cap, interruption, progress callback ---


def test_solve_over_the_memory_budget_raises_memory_error_at_once():
    # M = 127 is valid; its step-growth table alone is 2 GiB: it used to
    # abort the interpreter ("memory allocation of 2147483648 bytes failed")
    c = omnicap.Config.preset("nao-paper")
    c.analysis.grid = 127
    started = time.monotonic()
    with pytest.raises(MemoryError) as e:
        omnicap.solve(c, max_memory_bytes=1 << 30)
    msg = str(e.value)
    assert "M = 127" in msg and "step-growth table 2.00 GiB" in msg, msg
    assert "limit of 1.00 GiB (max_memory_bytes)" in msg, msg
    # refused from the table sizes: nothing sampled, nothing allocated
    assert time.monotonic() - started < 5.0


def test_the_default_memory_limit_keeps_within_ulimit(tmp_path):
    # with the default limit under `ulimit -v`, M = 127 used to abort the
    # interpreter (SIGABRT) at its first 2 GiB allocation
    import resource
    import subprocess
    import sys

    script = (
        "import omnicap\n"
        "c = omnicap.Config.preset('nao-paper')\n"
        "c.analysis.grid = 127\n"
        "try:\n"
        "    omnicap.solve(c)\n"
        "except MemoryError as e:\n"
        "    print('MemoryError:', e)\n"
    )

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (3 << 30, resource.RLIM_INFINITY))

    out = subprocess.run([sys.executable, "-c", script], preexec_fn=limit, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, (out.returncode, out.stderr[-2000:])
    assert "MemoryError: M = 127" in out.stdout, out.stdout
    assert "address-space or data-size limit" in out.stdout, out.stdout


def test_solve_memory_budget_shrinks_the_cache_or_refuses(small_config, small_db):
    # a limit the fixed tables fit (M = 10: 15 * 11^4 + 64 * 11^2 bytes) is
    # met by recomputing instead of caching: the same table
    fixed = 15 * 11**4 + 64 * 11**2
    tight = omnicap.solve(small_config, threads=2, max_memory_bytes=fixed + 1000)
    assert np.array_equal(tight.levels, small_db.levels)
    with pytest.raises(MemoryError, match="more than the limit of"):
        omnicap.solve(small_config, max_memory_bytes=fixed - 1)
    for bad, error in [(0, ValueError), (-1, ValueError), (True, TypeError), (1.5, TypeError),
                       ("1G", TypeError)]:
        with pytest.raises(error, match="max_memory_bytes"):
            omnicap.solve(small_config, max_memory_bytes=bad)


def test_solve_threads_are_capped_and_named(small_config):
    cap = 4 * os.cpu_count()
    for bad in (cap + 1, 3000, 2**63, 2**200):
        with pytest.raises(ValueError, match=rf"`threads` must lie in 1\.\.={cap} \(at most 4 x the"):
            omnicap.solve(small_config, threads=bad)
    for bad in (True, 2.0, "2"):
        with pytest.raises(TypeError, match="`threads` must be an int"):
            omnicap.solve(small_config, threads=bad)
    assert omnicap.solve(small_config, threads=cap).grid == 10


def _levels_of_a_full_solve(config):
    events = []
    omnicap.solve(config, threads=2, progress=events.append)
    return events


def test_progress_callback_sees_every_level(small_config, small_db):
    events = _levels_of_a_full_solve(small_config)
    started = [e["level"] for e in events if e["event"] == "level-started"]
    finished = [e for e in events if e["event"] == "level-finished"]
    # levels 1.. up to the one that added nothing (the recursion's end)
    assert started == list(range(1, len(small_db.basin_sizes) + 2))
    assert [e["new_states"] for e in finished][:-1] == small_db.new_states_per_level
    assert finished[-1]["new_states"] == 0
    for e in events:
        if e["event"] == "progress":
            assert 0 < e["done"] <= e["total"] == 11**4
    with pytest.raises(TypeError, match="`progress` must be a bool or a callable"):
        omnicap.solve(small_config, progress="yes")


def test_progress_callback_exception_stops_the_solve(small_config):
    seen = []

    def stop(e):
        seen.append(e)
        if e["event"] == "level-finished" and e["level"] == 1:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        omnicap.solve(small_config, threads=2, progress=stop)
    # the events after the exception are not delivered
    assert seen[-1]["event"] == "level-finished" and seen[-1]["level"] == 1


def test_solve_is_interrupted_from_a_timer_thread(small_config):
    # Ctrl-C (here interrupt_main from a timer thread, once level 1 runs)
    # stops the solve at the end of that level; it used to be delivered
    # only when the whole solve had ended. A memory limit just above the
    # fixed tables leaves no room for the code cache, so that every level
    # recomputes the step map: levels of equal cost.
    c = small_config.copy()
    c.analysis.grid = 16
    no_cache = 15 * 17**4 + 64 * 17**2 + 1000
    started_full = time.monotonic()
    full = []
    omnicap.solve(c, threads=1, max_memory_bytes=no_cache, progress=full.append)
    full_s = time.monotonic() - started_full
    full_levels = [e["level"] for e in full if e["event"] == "level-started"]
    assert len(full_levels) >= 5, full_levels
    level_one = threading.Event()
    started = []

    def progress(e):
        if e["event"] == "level-started":
            started.append(e["level"])
            if e["level"] == 1:
                level_one.set()

    def interrupt():
        if level_one.wait(120):
            _thread.interrupt_main()

    timer = threading.Thread(target=interrupt)
    timer.start()
    began = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            omnicap.solve(c, threads=1, max_memory_bytes=no_cache, progress=progress)
        interrupted_s = time.monotonic() - began
    finally:
        level_one.set()
        timer.join()
    assert 1 in started and max(started) < max(full_levels), (started, full_levels)
    # one or two of the >= 5 levels ran (a wide margin: a loaded machine)
    assert interrupted_s < 0.75 * full_s, (interrupted_s, full_s)


def test_solve_copies_the_config_before_releasing_the_gil(small_config):
    # assigning the config from another thread while solve runs used to
    # raise PanicException "Already borrowed" (a BaseException)
    c = small_config.copy()
    stop = threading.Event()
    errors = []
    assigned = []

    def assign():
        i = 0
        while not stop.is_set():
            try:
                c.analysis.icp_max_m = 0.2 + 0.01 * (i % 2)
                c.robot.foot_radius_m = 0.04 + 0.001 * (i % 2)
                assigned.append(i)
            except BaseException as e:  # noqa: BLE001 - PanicException is one
                errors.append(repr(e))
                return
            i += 1
            time.sleep(0.0005)

    t = threading.Thread(target=assign)
    t.start()
    try:
        db = omnicap.solve(c, threads=1)
    finally:
        stop.set()
        t.join()
    assert not errors, errors[:3]
    assert assigned and db.grid == 10
    # the database holds one configuration the thread made (or the first)
    assert db.config.analysis.icp_max_m in (small_config.analysis.icp_max_m, 0.2 + 0.0, 0.2 + 0.01)


def test_solve_solves_the_config_as_it_was_when_called(small_config):
    # the progress callback runs Python code during the solve: a change it
    # makes to the config does not reach the solve under way
    c = small_config.copy()
    before = c.copy()

    def edit(e):
        if e["event"] == "level-started":
            c.analysis.icp_max_m = before.analysis.icp_max_m + 0.01

    db = omnicap.solve(c, threads=2, progress=edit)
    assert db.config == before
    assert c.analysis.icp_max_m == before.analysis.icp_max_m + 0.01
