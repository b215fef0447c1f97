"""omnicap: capturability basins and online fall avoidance for LIPM bipeds.

Python bindings of the omnicap Rust library (see the repository README):

* :class:`Config` -- robot and analysis configuration (TOML keys as attributes);
* :func:`solve` -- the offline basin solver (the paper's Algorithm 1) -> :class:`Database`
  (``cache=True``: through the database cache shared with the ``omnicap`` CLI,
  :func:`cache_path`, ``$OMNICAP_CACHE_DIR``);
* :class:`Database` -- the solved level table (``levels``, ``axes``, ``basin_sizes``);
* :class:`Controller` -- the online fall-avoidance controller (``decide``,
  ``decide_batch``, ``capture_region``) -> :class:`Decision`;
* :func:`conventional_radii` -- the conventional analysis of eq. 29;
* :func:`simulate` -- the push-recovery simulator (paper Fig. 6);
* :class:`Model` -- the LIPM model of a configuration (``Config.model()``: ICP,
  step duration, touchdown ICP, the exact nearest admissible landing, the
  one-step and conventional steppers).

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
    Model,
    NotOmnicapFileError,
    RobotSection,
    SoleSection,
    __version__,
    cache_dir,
    cache_path,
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
    "Model",
    "NotOmnicapFileError",
    "RobotSection",
    "SoleSection",
    "__version__",
    "cache_dir",
    "cache_path",
    "conventional_radii",
    "simulate",
    "solve",
]
