"""omnicap.solve and omnicap.Database: arrays, files and every error kind."""

import struct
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
