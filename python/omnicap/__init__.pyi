"""Type stubs of the omnicap package (the extension module omnicap._omnicap).

Units are SI and in the names: metres (``_m``), seconds (``_s``), m/s
(``_mps``), m/s^2 (``_mps2``), degrees only where a name ends in ``_deg``,
radians otherwise. _Points are ``(x, y)`` in the world frame unless a name
says "support" (the support frame of model.md section 1: origin at the
support foot, x forward, y mirrored for left support so that the swing
foot is on +y).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any, Literal, Optional, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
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

_Point = Union[tuple[float, float], Sequence[float], npt.NDArray[np.floating[Any]]]
"""A point or vector (x, y): a tuple, list or 1-D array of two numbers."""
_Points = Union[npt.ArrayLike, _Point]
"""An (n, 2) array of points (float64 after conversion), or one (2,) point for every row."""
_Side = Literal["right", "left"]
_Lookup = Literal["exact", "nearest-grid"]
_Outcome = Literal["balanced", "step", "not-capturable", "invalid-input"]
_PathLike = Union[str, os.PathLike[str]]

@final
class RobotSection:
    """The ``[robot]`` table of a Config: a live, validated view."""

    foot_radius_m: float
    """w: radius of the disk that approximates each foot [m]."""
    com_height_m: float
    """z0: constant height of the centre of mass [m]."""
    gravity_mps2: float
    """g: gravitational acceleration [m/s^2]."""
    swing_speed_mps: float
    """v_max: swing foot speed; step duration tau = dist / v_max + dt_min (eq. 7) [m/s]."""
    min_step_duration_s: float
    """dt_min: minimum step duration [s]."""
    step_length_min_m: float
    """r_f,min: smallest landing distance from the support foot [m]."""
    step_length_max_m: float
    """r_f,max: largest landing distance from the support foot [m]."""
    theta_f_min_deg: float
    """theta_f,min: smallest landing direction, counter-clockwise from +x, support frame [deg]."""
    theta_f_max_deg: float
    """theta_f,max: largest landing direction [deg]."""
    double_support_s: float
    """T_ds: time both feet stay down after each touchdown, the CoP held at the point of the
    double-support hull nearest the ICP (extended model E2) [s]; 0 (the paper's model) or > 0,
    which needs ``analysis.zero_step == "capsule"``; at most 10."""
    @property
    def sole(self) -> Optional[SoleSection]:
        """The ``[robot.sole]`` table (each foot the rectangle length_m x width_m [m], instead
        of the disk of ``foot_radius_m``), or None for the disk foot. Assign ``(length_m,
        width_m)`` or a dict with those keys to give the foot a sole (``foot_radius_m`` becomes
        0, not given); None cannot be assigned."""
    @sole.setter
    def sole(self, value: Union[tuple[float, float], Sequence[float], dict[str, float]]) -> None: ...

@final
class AnalysisSection:
    """The ``[analysis]`` table of a Config: a live, validated view."""

    icp_max_m: float
    """r_cp,max: largest ICP distance from the support foot in the state domain (eq. 26) [m]."""
    grid: int
    """M: grid resolution, intervals per axis (eq. 27); (M+1)^4 states, (M+1)^2 inputs; 2..=127."""
    zero_step: Literal["disk", "capsule"]
    """The zero-step set P0: "disk" (eq. 21) or "capsule"."""
    @property
    def cop(self) -> CopSection:
        """The ``[analysis.cop]`` table (extended model E1): a live view; set its keys."""

@final
class SoleSection:
    """The ``[robot.sole]`` table of a Config: a live, validated view. Each foot is the
    rectangle ``|x| <= length_m / 2``, ``|y| <= width_m / 2`` about the foot position, its sides
    along the support frame's axes."""

    length_m: float
    """L: along the foot, x of the support frame [m], > 0."""
    width_m: float
    """W: across the foot, y of the support frame [m], > 0."""

@final
class CopSection:
    """The ``[analysis.cop]`` table of a Config (extended model E1): a live, validated view.

    During a step the CoP may be held at ``w (i / R) (cos, sin)(theta_cp + 2 pi j / K)`` in the
    support disk, i = 1..R, j = 0..K-1; R = K = 1 is the paper's CoP (the point of the foot
    nearest the ICP). R * K <= 256.
    """

    rings: int
    """R: CoP rings, >= 1."""
    directions: int
    """K: CoP directions per ring, >= 1."""

@final
class Config:
    """Robot and analysis configuration (model.md section 2).

    Attributes mirror the TOML keys and are settable; a value that would
    make the configuration invalid raises ``ValueError`` naming the field
    (``TypeError`` for a wrong type) and leaves the configuration unchanged.
    """

    name: Optional[str]
    @property
    def robot(self) -> RobotSection: ...
    @property
    def analysis(self) -> AnalysisSection: ...
    @staticmethod
    def preset(name: str) -> Config:
        """A built-in preset (``"nao-paper"``: the paper's Table I, M = 20); ``ValueError`` if unknown."""
    @staticmethod
    def from_toml(text: str) -> Config:
        """Parses and validates TOML text; ``ValueError`` naming the key when invalid."""
    @staticmethod
    def load(path: _PathLike) -> Config:
        """Reads a TOML file; ``OSError`` when unreadable, ``ValueError`` naming file and key when invalid."""
    def to_toml(self) -> str:
        """A commented TOML document; ``Config.from_toml(c.to_toml()) == c``."""
    def model(self) -> Model:
        """The LIPM model of this configuration (a snapshot: later changes do not change it)."""
    def copy(self) -> Config: ...
    def __copy__(self) -> Config: ...
    def __deepcopy__(self, _memo: Any) -> Config: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Database:
    """A solved analysis: configuration and (M+1)^4 level table N(x) (``.ocdb`` file)."""

    @staticmethod
    def load(path: _PathLike) -> Database:
        """Reads and checks a file: ``FileNotFoundError``/``OSError``, or a ``DatabaseError`` subclass."""
    def save(self, path: _PathLike) -> None:
        """Writes the file (through a temporary file and a rename)."""
    @property
    def config(self) -> Config:
        """The configuration the table was computed for (a copy)."""
    @property
    def grid(self) -> int:
        """M, intervals per axis."""
    @property
    def balanced(self) -> int:
        """The balanced grid states (level 0: the ICP inside the support sole, ``[robot.sole]``);
        0 for the disk foot."""
    @property
    def levels(self) -> npt.NDArray[np.uint8]:
        """N(x) as a new uint8 array of shape (M+1,)*4, axes (r_cp, theta_cp, r_sw, theta_sw); 255 = not capturable, 0 = balanced (a sole's ICP inside it)."""
    @property
    def axes(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """The grid axes (r_cp [m], theta_cp [rad], r_sw [m], theta_sw [rad]), M+1 values each."""
    @property
    def basin_sizes(self) -> list[int]:
        """|P_N| for N = 1, 2, ... up to convergence (cumulative grid-state counts)."""
    @property
    def new_states_per_level(self) -> list[int]:
        """|P_N \\ P_{N-1}| for N = 1, 2, ...."""

_SolveEvent = dict[str, Any]
"""A solve event: ``{"event": "level-started", "level", "pending"}``, ``{"event": "progress", "level",
"done", "total"}`` or ``{"event": "level-finished", "level", "new_states", "seconds"}``."""

def solve(
    config: Config,
    threads: Optional[int] = None,
    progress: Union[bool, Callable[[_SolveEvent], object], None] = False,
    max_memory_bytes: Optional[int] = None,
    cache: bool = False,
) -> Database:
    """Solves the basin recursion (Algorithm 1) without the GIL, on a copy of ``config``.

    ``cache``: True takes the database from the cache the ``omnicap`` CLI uses (``cache_path(config)``)
    when it holds an intact one for exactly this configuration, else solves and writes it there
    (a cache that cannot be written is a ``RuntimeWarning``).

    ``threads``: worker threads, 1 to 4 x the cores (None: all cores). ``max_memory_bytes``: refuse
    with ``MemoryError`` (naming the estimate) a solve whose estimated peak memory exceeds it
    (None: half of MemAvailable, else 4 GiB, at most half of ``ulimit -v``/``-d``; as the CLI's
    ``--max-memory``). ``progress``: True
    draws bars on stderr (where stderr is not a terminal, once the solve has run 2 s, a line per
    level and one every 10 s within a level); a callable gets one event dict per level start, progress (coalesced,
    about every 50 ms) and level end, on the calling thread; an exception it raises stops the
    solve. Ctrl-C (``KeyboardInterrupt``) stops the solve at the end of the current level."""

def cache_dir() -> Optional[os.PathLike[str]]:
    """The database cache shared with the ``omnicap`` CLI and the MuJoCo module: ``$OMNICAP_CACHE_DIR``,
    else ``$XDG_CACHE_HOME/omnicap``, else ``~/.cache/omnicap`` (None when none is set)."""

def cache_path(config: Config) -> Optional[os.PathLike[str]]:
    """The file ``solve(config, cache=True)`` and the CLI read and write for ``config``:
    ``<robot>-m<M>-<zero_step>-<hash>.ocdb`` in ``cache_dir()``, the hash over the configuration's
    TOML text, the version and the database format."""

@final
class Model:
    """The LIPM model of a configuration (``Config.model()``), support-frame points [m], times [s].

    The support frame: origin at the support foot's centre, x forward, y mirrored for left support
    so that the swing foot is on +y. A non-finite point or time raises ``ValueError``."""

    @property
    def omega0(self) -> float:
        """sqrt(g / z0) [1/s]."""
    @property
    def foot_radius_m(self) -> float:
        """w [m]; with a sole its inner radius min(length_m, width_m) / 2."""
    @property
    def sole_m(self) -> Optional[tuple[float, float]]:
        """(length_m, width_m) of the sole rectangle (``[robot.sole]``), None for a disk foot."""
    def foot_contains(self, icp: _Point) -> bool:
        """Whether icp (relative to the foot) lies strictly inside the support foot (P0, balanced)."""
    def nearest_cop(self, icp: _Point) -> tuple[float, float]:
        """The support foot's point nearest icp (relative to the foot): the paper's CoP [m]."""
    def hull_contains(self, p: _Point, other: _Point) -> bool:
        """Whether p lies strictly inside the hull of the foot at 0 and a copy at ``other`` (capsule P0)."""
    def hull_nearest(self, p: _Point, other: _Point) -> tuple[float, float]:
        """The point of that closed hull nearest p (p itself inside): the double-support CoP [m]."""
    @property
    def step_length_range_m(self) -> tuple[float, float]:
        """(r_f,min, r_f,max) [m]."""
    @property
    def step_angle_range_rad(self) -> tuple[float, float]:
        """(theta_f,min, theta_f,max) [rad]."""
    def icp(self, com: _Point, com_vel: _Point) -> tuple[float, float]:
        """eq. 2: com + com_vel / omega0 [m] (com [m], com_vel [m/s] relative to the same point)."""
    def step_duration_s(self, swing: _Point, landing: _Point) -> float:
        """eq. 7: |landing - swing| / v_max + dt_min [s]."""
    def touchdown_icp(self, icp: _Point, tau_s: float) -> tuple[float, float]:
        """eq. 10: the ICP after tau_s [s] with the CoP at the support foot's point nearest it [m]."""
    def is_admissible(self, p: _Point) -> bool:
        """Whether p lies in the landing fan (eq. 19)."""
    def nearest_admissible(self, p: _Point) -> tuple[float, float]:
        """The exact nearest point of the landing fan (eq. 19) to p [m]; p itself when admissible."""
    def one_step_landing(self, icp: _Point, swing: _Point) -> tuple[float, float]:
        """The LIPM simulator's one-step stepper: u = nearest_admissible(touchdown_icp(icp, T(u))) [m],
        T eq. 7's duration from ``swing``."""
    def conventional_landing(self, icp: _Point, swing: _Point, tau_s: float) -> tuple[float, float]:
        """The LIPM simulator's conventional stepper: the same fixed point, sought from the assumed
        step time tau_s [s] (finite, > 0) [m]."""

@final
class Decision:
    """One controller decision: field for field what ``omnicap query --json`` prints."""

    @property
    def outcome(self) -> _Outcome: ...
    @property
    def capturable(self) -> bool:
        """True for "step" and "balanced"."""
    @property
    def steps(self) -> Optional[int]:
        """Steps to capture N (0 when balanced); None when not capturable or invalid."""
    @property
    def landing(self) -> Optional[tuple[float, float]]:
        """Landing position of the swing foot, world xy [m]; None when balanced or invalid."""
    @property
    def landing_support_polar(self) -> Optional[tuple[float, float]]:
        """The landing in the support frame, polar (r [m], theta [rad])."""
    @property
    def step_duration_s(self) -> Optional[float]:
        """Step duration tau of eq. 7 [s]."""
    @property
    def cop(self) -> Optional[tuple[float, float]]:
        """The CoP to hold during the step (fixed for the step), world xy [m]; None when balanced
        or invalid."""
    @property
    def cop_choice(self) -> Optional[int]:
        """Index of the CoP choice held during the step (extended model E1; 0 = the paper's, the
        point of the support foot nearest the ICP); None when balanced or invalid."""
    @property
    def double_support_s(self) -> Optional[float]:
        """T_ds: time both feet stay down after the touchdown (extended model E2; 0 in the
        paper's model) [s]; None when balanced or invalid."""
    @property
    def icp(self) -> tuple[float, float]:
        """The instantaneous capture point com + com_vel / omega0 (eq. 2), world xy [m]."""
    @property
    def state(self) -> dict[str, float]:
        """The state x (eq. 5): r_cp_m, theta_cp_rad, r_sw_m, theta_sw_rad."""
    @property
    def input_level(self) -> int:
        """L(x, u) of the chosen landing (255 = not capturable)."""
    @property
    def lookup(self) -> _Lookup: ...
    @property
    def refine(self) -> int: ...
    @property
    def candidates(self) -> int:
        """Number of candidate landing positions."""
    @property
    def regions(self) -> Optional[dict[int, int]]:
        """Capture-region sizes: level N -> number of candidates; None when balanced or invalid."""
    def to_dict(self) -> dict[str, Any]:
        """The object ``json.loads(omnicap query --json)`` gives (lists for points, str keys in regions)."""

@final
class Controller:
    """The online fall-avoidance controller (paper Sec. V, model.md section 7)."""

    def __new__(cls, db: Database, lookup: _Lookup = "exact", refine: int = 1) -> Controller:
        """``lookup``: true state or nearest grid state (eq. 28); ``refine``: 1..=16 candidate refinement
        (an int; a bool or another type is a ``TypeError``)."""
    @property
    def lookup(self) -> _Lookup: ...
    @property
    def refine(self) -> int: ...
    @property
    def candidates(self) -> int: ...
    def decide(
        self,
        com: _Point,
        com_vel: _Point,
        support: _Side = "right",
        support_pos: _Point = (0.0, 0.0),
        swing: _Point = ...,
        reference: _Point = ...,
    ) -> Decision:
        """Decides the next step. World frame: com [m], com_vel [m/s], support_pos,
        swing, reference [m]; ``swing`` and ``reference`` are required.
        Non-finite input gives ``outcome == "invalid-input"``."""
    def decide_batch(
        self,
        com: _Points,
        com_vel: _Points,
        support_pos: _Points,
        swing: _Points,
        reference: _Points,
        support: Union[_Side, Sequence[str], npt.NDArray[Any]] = "right",
    ) -> dict[str, npt.NDArray[Any]]:
        """``decide`` for n rows in parallel without the GIL. Columns hold real numbers (an integer
        or float dtype; complex, datetime, bool and object arrays are a ``TypeError``); ``support``
        is one side or a sequence of n with a ``len()``. Returns ``steps`` (int16, -1 when not
        capturable), ``capturable`` (bool), ``landing`` ((n, 2) float64 [m], NaN when none),
        ``step_duration_s`` ((n,) [s], NaN when none), ``icp`` ((n, 2) [m]), ``input_level`` (uint8),
        ``cop`` ((n, 2) world xy [m], NaN when none), ``cop_choice`` (int16, -1 when none) and
        ``double_support_s`` ((n,) [s], NaN when none)."""
    def capture_region(
        self,
        com: _Point,
        com_vel: _Point,
        support: _Side = "right",
        support_pos: _Point = (0.0, 0.0),
        swing: _Point = ...,
        reference: _Point = ...,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.uint8]]:
        """Candidate landings (world xy [m], (k, 2)) and their levels L(x, u) ((k,), 255 = not
        capturable; all 255 when balanced or invalid), for plotting."""

    def _rust_decide_seconds(
        self,
        com: _Points,
        com_vel: _Points,
        support_pos: _Points,
        swing: _Points,
        reference: _Points,
        support: Union[_Side, Sequence[str], npt.NDArray[Any]] = "right",
        repeats: int = 1,
    ) -> float:
        """Benchmark support, not API: seconds one thread spends in the Rust decide for these rows."""

def conventional_radii(config: Config, tau_s: float, steps: int = 4) -> dict[str, Any]:
    """Eq. 29 for constant step duration tau_s [s]: r_0, radii r_1..r_steps (steps in 1..=1000),
    r_inf [m], decay, omega0 [1/s]."""

def simulate(
    scenario: str = "fig6",
    controller: Literal["exact", "nearest-grid", "conventional", "one-step"] = "exact",
    db: Optional[Database] = None,
    refine: int = 1,
    tau_s: float = 0.32,
) -> dict[str, Any]:
    """Push-recovery simulation (paper Fig. 6): what ``omnicap simulate --json`` prints.
    ``scenario``: a built-in name or scenario TOML text; ``db`` defaults to the nao-paper preset."""

class DatabaseError(Exception):
    """A database file could not be read (base class)."""

class NotOmnicapFileError(DatabaseError): ...
class DatabaseTooOldError(DatabaseError): ...
class DatabaseTooNewError(DatabaseError): ...
class DatabaseTruncatedError(DatabaseError): ...
class DatabaseChecksumError(DatabaseError): ...
class DatabaseCorruptError(DatabaseError): ...
class DatabaseMismatchError(DatabaseError): ...
