"""omnicap.Config: preset, TOML, attributes and their validation."""

import pytest

import omnicap


def test_preset_attributes_mirror_toml_keys():
    c = omnicap.Config.preset("nao-paper")
    assert c.name == "nao-paper"
    assert c.robot.foot_radius_m == 0.04
    assert c.robot.com_height_m == 0.3
    assert c.robot.theta_f_max_deg == 160.0
    assert c.analysis.grid == 20
    assert isinstance(c.analysis.grid, int)
    assert c.analysis.icp_max_m == 0.2
    assert c.analysis.zero_step == "disk"
    assert set(dir(c.robot)) >= {"foot_radius_m", "step_length_max_m", "gravity_mps2"}
    assert set(dir(c.analysis)) == {"icp_max_m", "grid", "zero_step", "cop"}
    # the extended model's keys, at the paper's defaults
    assert (c.analysis.cop.rings, c.analysis.cop.directions) == (1, 1)
    assert isinstance(c.analysis.cop.rings, int)
    assert c.robot.double_support_s == 0.0
    assert set(dir(c.analysis.cop)) == {"rings", "directions"}


def test_unknown_preset():
    with pytest.raises(ValueError, match="unknown preset.*nao-paper"):
        omnicap.Config.preset("asimo")


def test_attributes_are_settable_and_live():
    c = omnicap.Config.preset("nao-paper")
    robot = c.robot
    robot.foot_radius_m = 0.05
    assert c.robot.foot_radius_m == 0.05
    c.analysis.grid = 12
    c.analysis.zero_step = "capsule"
    c.robot.theta_f_max_deg = 150  # ints are numbers
    assert (c.analysis.grid, c.analysis.zero_step, c.robot.theta_f_max_deg) == (12, "capsule", 150.0)
    c.name = None
    assert c.name is None
    text = c.to_toml()
    assert "foot_radius_m = 0.05" in text and "grid = 12" in text and 'zero_step = "capsule"' in text


@pytest.mark.parametrize(
    "table, key, value, field",
    [
        ("robot", "foot_radius_m", -0.01, "robot.foot_radius_m"),
        ("robot", "com_height_m", float("nan"), "robot.com_height_m"),
        ("robot", "step_length_min_m", 0.5, "robot.step_length_min_m"),
        ("robot", "theta_f_min_deg", 190.0, "robot.theta_f_min_deg"),
        ("robot", "min_step_duration_s", -1.0, "robot.min_step_duration_s"),
        ("analysis", "grid", 1, "analysis.grid"),
        ("analysis", "grid", 1000, "analysis.grid"),
        ("analysis", "grid", -3, "analysis.grid"),
        ("analysis", "icp_max_m", 0.01, "analysis.icp_max_m"),
        ("analysis", "zero_step", "square", "analysis.zero_step"),
        # T_ds > 0 needs the capsule P0 (the preset's is the disk)
        ("robot", "double_support_s", 0.05, "robot.double_support_s"),
        ("robot", "double_support_s", -0.01, "robot.double_support_s"),
        ("robot", "double_support_s", float("inf"), "robot.double_support_s"),
    ],
)
def test_invalid_value_names_the_field_and_changes_nothing(table, key, value, field):
    c = omnicap.Config.preset("nao-paper")
    before = c.to_toml()
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        setattr(getattr(c, table), key, value)
    assert c.to_toml() == before


@pytest.mark.parametrize(
    "table, key, value",
    [
        ("robot", "foot_radius_m", "wide"),
        ("robot", "foot_radius_m", True),
        ("analysis", "grid", 10.5),
        ("analysis", "zero_step", 3),
    ],
)
def test_wrong_type_is_a_type_error(table, key, value):
    c = omnicap.Config.preset("nao-paper")
    with pytest.raises(TypeError, match=key):
        setattr(getattr(c, table), key, value)


def test_unknown_key_is_an_attribute_error():
    c = omnicap.Config.preset("nao-paper")
    with pytest.raises(AttributeError, match="foot_radius"):
        c.robot.foot_radius = 0.05
    with pytest.raises(AttributeError, match="gird"):
        c.analysis.gird  # noqa: B018


def test_toml_round_trip(tmp_path):
    c = omnicap.Config.preset("nao-paper")
    c.robot.swing_speed_mps = 1.25
    assert omnicap.Config.from_toml(c.to_toml()) == c
    path = tmp_path / "robot.toml"
    path.write_text(c.to_toml())
    assert omnicap.Config.load(path) == c
    assert omnicap.Config.load(str(path)) == c
    assert omnicap.Config.from_toml(c.to_toml()) != omnicap.Config.preset("nao-paper")


def test_copy_is_independent():
    c = omnicap.Config.preset("nao-paper")
    d = c.copy()
    d.analysis.grid = 8
    assert c.analysis.grid == 20


def test_invalid_toml_names_the_key(tmp_path):
    text = omnicap.Config.preset("nao-paper").to_toml()
    with pytest.raises(ValueError, match="robot.step_length_min_m"):
        omnicap.Config.from_toml(text.replace("step_length_min_m = 0.09", "step_length_min_m = 0.5"))
    with pytest.raises(ValueError, match="foo"):
        omnicap.Config.from_toml(text.replace("grid = 20", "grid = 20\nfoo = 1"))
    with pytest.raises(ValueError, match="com_height_m"):
        omnicap.Config.from_toml(text.replace("com_height_m = 0.3\n", ""))
    path = tmp_path / "bad.toml"
    path.write_text(text.replace("grid = 20", "grid = 200"))
    with pytest.raises(ValueError, match=r"bad\.toml.*analysis\.grid"):
        omnicap.Config.load(path)


def test_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.toml"):
        omnicap.Config.load(tmp_path / "nope.toml")


def test_extended_model_keys_are_settable_live_and_in_toml():
    c = omnicap.Config.preset("nao-paper")
    cop = c.analysis.cop
    cop.rings = 2
    c.analysis.cop.directions = 8
    assert (c.analysis.cop.rings, c.analysis.cop.directions) == (2, 8)
    c.analysis.zero_step = "capsule"
    c.robot.double_support_s = 0.05
    assert c.robot.double_support_s == 0.05
    text = c.to_toml()
    assert "[analysis.cop]" in text and "rings = 2" in text and "directions = 8" in text
    assert "double_support_s = 0.05" in text
    assert omnicap.Config.from_toml(text) == c
    assert "cop_rings=2" in repr(c) and "double_support_s=0.05" in repr(c)
    assert "rings=2" in repr(c.analysis.cop)
    # back to the paper's model: the keys leave the TOML
    c.robot.double_support_s = 0
    c.analysis.cop.rings = 1
    c.analysis.cop.directions = 1
    assert "[analysis.cop]" not in c.to_toml() and "double_support_s" not in c.to_toml()


@pytest.mark.parametrize(
    "key, value, error, match",
    [
        ("rings", 0, ValueError, r"analysis\.cop\.rings"),
        ("directions", 0, ValueError, r"analysis\.cop\.directions"),
        ("rings", -2, ValueError, r"analysis\.cop\.rings"),
        ("directions", 300, ValueError, r"analysis\.cop\.directions"),  # R K > 256
        ("rings", 2.5, TypeError, "rings"),
        ("rings", True, TypeError, "rings"),
        ("directions", "8", TypeError, "directions"),
    ],
)
def test_invalid_cop_value_names_the_field_and_changes_nothing(key, value, error, match):
    c = omnicap.Config.preset("nao-paper")
    before = c.to_toml()
    with pytest.raises(error, match=match):
        setattr(c.analysis.cop, key, value)
    assert c.to_toml() == before


def test_cop_table_has_only_its_keys():
    c = omnicap.Config.preset("nao-paper")
    with pytest.raises(AttributeError, match="rings, directions"):
        c.analysis.cop.radius = 2
    with pytest.raises(AttributeError, match="rings, directions"):
        _ = c.analysis.cop.radius
    with pytest.raises(AttributeError, match="analysis.cop.rings"):
        c.analysis.cop = 2


# --- no PanicException ("Already borrowed") when a section is shared ---


class _ReadsConfig:
    """A number whose conversion reads the Config being assigned."""

    def __init__(self, config, value):
        self.config, self.value = config, value

    def __float__(self):
        _ = self.config.analysis.icp_max_m, self.config.robot.foot_radius_m
        return float(self.value)

    def __index__(self):
        _ = self.config.analysis.grid, self.config.analysis.cop.rings
        return int(self.value)


@pytest.mark.parametrize(
    "table, key, value",
    [
        ("analysis", "icp_max_m", 0.25),
        ("robot", "foot_radius_m", 0.045),
        ("analysis", "grid", 12),
        ("analysis.cop", "rings", 2),
    ],
)
def test_a_value_whose_conversion_reads_the_config(table, key, value):
    # the value is converted before the config is borrowed; it used to
    # raise PanicException "Already mutably borrowed" (a BaseException)
    c = omnicap.Config.preset("nao-paper")
    view = c
    for part in table.split("."):
        view = getattr(view, part)
    setattr(view, key, _ReadsConfig(c, value))
    assert getattr(view, key) == value


def test_a_failing_conversion_changes_nothing():
    c = omnicap.Config.preset("nao-paper")
    before = c.to_toml()

    class Bad:
        def __float__(self):
            c.analysis.grid = 12  # a nested assignment is allowed
            raise ArithmeticError("no number")

    with pytest.raises(ArithmeticError):
        c.analysis.icp_max_m = Bad()
    # the nested assignment happened, the failed one did not
    assert c.analysis.grid == 12
    c.analysis.grid = 20
    assert c.to_toml() == before


@pytest.mark.parametrize(
    "key, value, match",
    [
        ("grid", 2**64, r"`analysis\.grid` must lie in 2\.\.=127, got 18446744073709551616"),
        ("grid", -3, r"`analysis\.grid` must lie in 2\.\.=127, got -3"),
    ],
)
def test_int_range_errors_name_the_field_and_range(key, value, match):
    c = omnicap.Config.preset("nao-paper")
    with pytest.raises(ValueError, match=match):
        setattr(c.analysis, key, value)


def test_cop_range_error_says_the_range():
    # it said "must lie in >= 1"
    c = omnicap.Config.preset("nao-paper")
    with pytest.raises(ValueError, match=r"`analysis\.cop\.rings` must lie in 1\.\.=256, got 0"):
        c.analysis.cop.rings = 0
