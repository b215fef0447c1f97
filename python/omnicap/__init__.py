"""omnicap: capturability basins and online fall avoidance for LIPM bipeds.

Python bindings of the omnicap Rust library (see the repository README):

* :class:`Config` -- robot and analysis configuration (TOML keys as attributes);
* :func:`solve` -- the offline basin solver (the paper's Algorithm 1) -> :class:`Database`;
* :class:`Database` -- the solved level table (``levels``, ``axes``, ``basin_sizes``);
* :class:`Controller` -- the online fall-avoidance controller (``decide``,
  ``decide_batch``, ``capture_region``) -> :class:`Decision`;
* :func:`conventional_radii` -- the conventional analysis of eq. 29;
* :func:`simulate` -- the push-recovery simulator (paper Fig. 6).

Units are SI and in the names: metres (``_m``), seconds (``_s``), radians
for angles unless a name ends in ``_deg``. Points are world-frame ``(x, y)``.
"""

from ._omnicap import (
    AnalysisSection,
    Config,
    Controller,
    CopSection,
    Database,
    DatabaseChecksumError,
    DatabaseCorruptError,
    DatabaseError,
    DatabaseMismatchError,
    DatabaseTooNewError,
    DatabaseTooOldError,
    DatabaseTruncatedError,
    Decision,
    NotOmnicapFileError,
    RobotSection,
    __version__,
    conventional_radii,
    simulate,
    solve,
)

__all__ = [
    "AnalysisSection",
    "Config",
    "Controller",
    "CopSection",
    "Database",
    "DatabaseChecksumError",
    "DatabaseCorruptError",
    "DatabaseError",
    "DatabaseMismatchError",
    "DatabaseTooNewError",
    "DatabaseTooOldError",
    "DatabaseTruncatedError",
    "Decision",
    "NotOmnicapFileError",
    "RobotSection",
    "__version__",
    "conventional_radii",
    "simulate",
    "solve",
]
