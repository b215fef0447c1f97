"""omnicap on a multibody humanoid in MuJoCo (``pip install './python[mujoco]'``).

``python -m omnicap.mujoco`` (also ``omnicap-mujoco``): ``check``, ``stand``, ``push``,
``sweep``, ``fig6``, ``derive``, each with ``--model PATH.xml [--robot PATH.toml]
[--config PATH.toml]``. The humanoid (``model/humanoid.xml``) and its derived
configuration (``model/humanoid.toml``) are the default; any biped MJCF is
described by ``description.describe`` (with a robot TOML's overrides).
"""

from .description import RobotDescription, describe
from .robot import HUMANOID_XML, Robot, RobotModelError

__all__ = ["HUMANOID_XML", "Robot", "RobotDescription", "RobotModelError", "describe"]
