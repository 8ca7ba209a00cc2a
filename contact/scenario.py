"""Scenario files of the main job: a TOML file naming a track, rails, exports and a wheelset run.

A scenario is a small TOML document; every table and key is optional and falls back to the
built-in default track (:func:`track.scenarios.default_alignment`)::

    [track]
    source = "default"        # or a design table (.csv/.toml), LandXML (.xml) or IFC (.ifc)
    name = ""                 # alignment name inside a LandXML/IFC file with several

    [rails]
    element_length = 5.0      # m, ANCF element length along each rail
    order = 3                 # 3: Cable3 (C2 by constraints), 5: Cable5
    c2 = true                 # curvature-continuous cubic mesh (order 3 only)
    profile = "60E1"          # or a SIMPACK .prr / two-column profile file (mm)
    inclination = "1:40"      # rail inclination ("1:20", "1:40", "none" or an angle in rad)

    [output]
    station_step = 1.0        # m, spacing of the stations in results.csv and the plots
    exports = ["iges", "step", "dxf", "stl", "glb"]
    units = "m"               # units of the CAD files: "m" or "mm"
    surface_step = 2.0        # m, station spacing of the rail surface meshes

    [wheelset]
    run = true                # run a wheelset along the track (exact vs shared geometry)
    mode = "kinematic"        # or "quasistatic" (shift and yaw from the force balances)
    speed = 20.0              # m/s
    lateral_shift = 0.0       # m, kinematic mode (left positive)
    yaw = 0.0                 # rad, kinematic mode
    wheel_load = 80000.0      # N, static vertical load per wheel
    mu = 0.3                  # friction coefficient
    creep_grid = 16           # FASTSIM elements per axis
    semi_wheelbase = 0.0      # m, half the axle spacing of a rigid bogie (0: one wheelset)
    surfaces = "ancf"         # rail surfaces swept along the ANCF meshes, or "exact"

Relative paths are taken relative to the scenario file. A bad key or value raises
:class:`ScenarioError` naming the key and the line of the file.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from contact.errors import ContactError

__all__ = ["EXPORT_FORMATS", "Scenario", "ScenarioError", "load_scenario"]

EXPORT_FORMATS = ("iges", "step", "dxf", "stl", "ply", "obj", "glb")
TRACK_SUFFIXES = (".csv", ".toml", ".xml", ".ifc")


class ScenarioError(ContactError):
    """A scenario file that cannot be used: syntax, unknown key, value out of range."""


@dataclass(frozen=True)
class Scenario:
    """Settings of one main-job run (see the module docstring for the keys and units)."""

    source: str = "default"
    name: str = ""
    element_length: float = 5.0
    order: int = 3
    c2: bool = True
    profile: str = "60E1"
    inclination: str | float = "1:40"
    station_step: float = 1.0
    exports: tuple[str, ...] = ("iges", "step", "dxf", "stl", "glb")
    units: str = "m"
    surface_step: float = 2.0
    run: bool = True
    mode: str = "kinematic"
    speed: float = 20.0
    lateral_shift: float = 0.0
    yaw: float = 0.0
    wheel_load: float = 80e3
    mu: float = 0.3
    creep_grid: int = 16
    semi_wheelbase: float = 0.0
    surfaces: str = "ancf"
    base: Path = field(default_factory=Path.cwd)

    @property
    def title(self) -> str:
        return "built-in default track" if self.source == "default" else self.source

    def path(self, value: str) -> Path:
        """A file named by the scenario, relative to the scenario file."""
        p = Path(value).expanduser()
        return p if p.is_absolute() else self.base / p


_SCHEMA: dict[str, dict[str, type | tuple[type, ...]]] = {
    "track": {"source": str, "name": str},
    "rails": {"element_length": (int, float), "order": int, "c2": bool, "profile": str,
              "inclination": (str, int, float)},
    "output": {"station_step": (int, float), "exports": list, "units": str,
               "surface_step": (int, float)},
    "wheelset": {"run": bool, "mode": str, "speed": (int, float),
                 "lateral_shift": (int, float), "yaw": (int, float),
                 "wheel_load": (int, float), "mu": (int, float), "creep_grid": int,
                 "semi_wheelbase": (int, float), "surfaces": str},
}


def _line_of(text: str, table: str, key: str | None) -> int:
    """1-based line of ``[table]`` / ``key =`` in the file, 0 when not found."""
    lines = text.splitlines()
    in_table = False
    for i, line in enumerate(lines, 1):
        stripped = line.strip()
        if re.match(r"^\[\s*" + re.escape(table) + r"\s*\]", stripped):
            if key is None:
                return i
            in_table = True
        elif stripped.startswith("["):
            in_table = False
        elif in_table and key is not None and re.match(r"^" + re.escape(key) + r"\s*=",
                                                       stripped):
            return i
    return 0


def _fail(where: str, text: str, table: str, key: str | None, why: str) -> ScenarioError:
    line = _line_of(text, table, key)
    name = f"[{table}]" if key is None else f"[{table}] {key}"
    at = f"{where}, line {line}" if line else where
    return ScenarioError(f"{at}: {name}: {why}")


def load_scenario(path: str | Path | None = None) -> Scenario:
    """Read a scenario file, or the built-in default with ``path=None``.

    Parameters
    ----------
    path : path-like, optional
        A TOML scenario file.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        Unreadable file, TOML syntax error, unknown table or key, wrong type or value; the
        message names the key and its line.

    Examples
    --------
    >>> load_scenario().element_length
    5.0
    """
    if path is None:
        return Scenario()
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read scenario {str(p)!r}: {exc}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{p}: {exc}") from None
    where = str(p)
    values: dict[str, object] = {}
    for table, body in doc.items():
        if table not in _SCHEMA:
            raise _fail(where, text, table, None,
                        f"unknown table; expected one of {sorted(_SCHEMA)}")
        if not isinstance(body, dict):
            raise _fail(where, text, table, None, "expected a table")
        for key, value in body.items():
            if key not in _SCHEMA[table]:
                raise _fail(where, text, table, key,
                            f"unknown key; expected one of {sorted(_SCHEMA[table])}")
            kind = _SCHEMA[table][key]
            if isinstance(value, bool) and kind is not bool and bool not in (
                    kind if isinstance(kind, tuple) else (kind,)):
                raise _fail(where, text, table, key, f"{value!r} is not a {_kind(kind)}")
            if not isinstance(value, kind):
                raise _fail(where, text, table, key, f"{value!r} is not a {_kind(kind)}")
            values[key] = value
            try:
                _check(key, value)
            except ValueError as exc:
                raise _fail(where, text, table, key, str(exc)) from None
    if "exports" in values:
        values["exports"] = tuple(str(v).lower() for v in values["exports"])  # type: ignore
    for key in ("element_length", "station_step", "surface_step", "speed", "lateral_shift",
                "yaw", "wheel_load", "mu", "semi_wheelbase"):
        if key in values:
            values[key] = float(values[key])  # type: ignore[arg-type]
    scen = Scenario(**values, base=p.resolve().parent)  # type: ignore[arg-type]
    if scen.source != "default":
        src = scen.path(scen.source)
        if not src.is_file():
            raise _fail(where, text, "track", "source", f"no file {str(src)!r}")
        if src.suffix.lower() not in TRACK_SUFFIXES:
            raise _fail(where, text, "track", "source",
                        f"suffix {src.suffix!r}; expected one of {list(TRACK_SUFFIXES)}")
    if scen.profile not in ("60E1", "UIC60") and not scen.path(scen.profile).is_file():
        raise _fail(where, text, "rails", "profile",
                    f"{scen.profile!r} is neither 60E1/UIC60 nor a profile file")
    return scen


def _kind(kind: type | tuple[type, ...]) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    names = {int: "number", float: "number", str: "string", bool: "boolean", list: "list"}
    return " or ".join(sorted({names[k] for k in kinds}))


def _check(key: str, value: object) -> None:
    if key in ("element_length", "station_step", "surface_step"):
        v = float(value)  # type: ignore[arg-type]
        if not math.isfinite(v) or v <= 0.0:
            raise ValueError(f"{v!r} m: expected a finite length > 0")
    elif key == "order" and value not in (3, 5):
        raise ValueError(f"{value!r}: expected 3 (Cable3) or 5 (Cable5)")
    elif key == "units" and value not in ("m", "mm"):
        raise ValueError(f"{value!r}: expected 'm' or 'mm'")
    elif key == "exports":
        for v in value:  # type: ignore[union-attr]
            if not isinstance(v, str) or v.lower() not in EXPORT_FORMATS:
                raise ValueError(f"format {v!r}: expected some of {list(EXPORT_FORMATS)}")
    elif key in ("speed", "wheel_load"):
        v = float(value)  # type: ignore[arg-type]
        if not math.isfinite(v) or v <= 0.0:
            raise ValueError(f"{v!r}: expected a finite value > 0")
    elif key in ("lateral_shift", "yaw", "mu", "semi_wheelbase"):
        v = float(value)  # type: ignore[arg-type]
        if not math.isfinite(v) or (key != "lateral_shift" and key != "yaw" and v < 0.0):
            raise ValueError(f"{v!r}: expected a finite value"
                             f"{'' if key in ('lateral_shift', 'yaw') else ' >= 0'}")
    elif key == "creep_grid" and not 1 <= int(value) <= 200:  # type: ignore[call-overload]
        raise ValueError(f"{value!r}: expected 1 ... 200 elements per axis")
    elif key == "mode" and value not in ("kinematic", "quasistatic"):
        raise ValueError(f"{value!r}: expected 'kinematic' or 'quasistatic'")
    elif key == "surfaces" and value not in ("ancf", "exact"):
        raise ValueError(f"{value!r}: expected 'ancf' or 'exact'")
    elif key == "source" and not str(value).strip():
        raise ValueError("empty source; expected 'default' or a file")
