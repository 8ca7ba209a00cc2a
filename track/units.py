r"""Industry units at the edges of :mod:`track`; SI (m, rad, m/s) inside.

* :func:`convert` - linear conversions within one dimension (length, speed, angle, grade,
  curvature), ``convert(3.0, "in", "mm")``; unknown units or mixed dimensions raise
  :class:`~track.errors.UnitError`.
* Degree of curve (US practice, 100 ft station; AREMA Manual for Railway Engineering ch. 5 for the
  chord definition, AASHTO *A Policy on Geometric Design* for the arc definition):

  - chord definition (railroads): :math:`\sin(D/2) = (S/2)/R`, :math:`S` = 100 ft;
  - arc definition (highways): :math:`D = S/R` (rad), i.e. :math:`R = 5729.578/D` ft.

  :func:`degree_of_curve_to_radius`, :func:`radius_to_degree_of_curve`,
  :func:`degree_of_curve_to_curvature`, :func:`curvature_to_degree_of_curve`.
* Grades: :func:`grade_to_angle`, :func:`angle_to_grade` (:math:`g = \tan\theta`); percent and
  permille through :func:`convert` (units ``"ratio"``, ``"percent"``, ``"permille"``).
* Cant: :func:`bank_angle` (:math:`\sin\phi = h/b`), :func:`equilibrium_cant`,
  :func:`cant_deficiency`, :func:`unbalanced_acceleration`, :func:`max_speed`,
  :func:`arema_cant_coefficient`.
* Stationing: :func:`format_station`, :func:`parse_station` (``12+345.678`` in m,
  ``123+45.67`` in 100 ft stations).
* Rail inclination: :func:`inclination_angle` (1:20, 1:40).

Equilibrium cant: the resultant of gravity and the centripetal acceleration is normal to the
track plane when :math:`\tan\phi = v^2/(g R)`. The exact cant is therefore
:math:`h = b \sin(\arctan(v^2/(gR)))`; design practice (EN 13803, AREMA) uses the small-angle
form :math:`h = b v^2/(g R)` (e.g. :math:`h[\mathrm{mm}] \approx 11.8 V^2/R` for
:math:`b` = 1500 mm, V in km/h). :func:`equilibrium_cant` returns the small-angle form unless
``exact=True``.
"""

from __future__ import annotations

import math
import re

import numpy as np
from numpy.typing import ArrayLike, NDArray

from track.errors import CantError, UnitError, plain
from track.segments import real_array, real_number

__all__ = [
    "STANDARD_GRAVITY",
    "US_STATION",
    "UNITS",
    "convert",
    "unit_dimension",
    "degree_of_curve_to_radius",
    "radius_to_degree_of_curve",
    "degree_of_curve_to_curvature",
    "curvature_to_degree_of_curve",
    "grade_to_angle",
    "angle_to_grade",
    "bank_angle",
    "equilibrium_cant",
    "cant_deficiency",
    "unbalanced_acceleration",
    "max_speed",
    "arema_cant_coefficient",
    "inclination_angle",
    "format_station",
    "parse_station",
]

#: standard gravity in m/s^2 (CGPM 1901).
STANDARD_GRAVITY = 9.80665
#: US station length, 100 international feet, in m.
US_STATION = 30.48

_FT = 0.3048
_IN = 0.0254

#: unit name -> (dimension, factor to the SI unit of that dimension).
UNITS: dict[str, tuple[str, float]] = {
    # length (SI: m)
    "m": ("length", 1.0),
    "mm": ("length", 1e-3),
    "cm": ("length", 1e-2),
    "km": ("length", 1e3),
    "in": ("length", _IN),
    "ft": ("length", _FT),
    "us_survey_ft": ("length", 1200.0 / 3937.0),
    "yd": ("length", 0.9144),
    "mi": ("length", 1609.344),
    "station_ft": ("length", US_STATION),
    # speed (SI: m/s)
    "m/s": ("speed", 1.0),
    "km/h": ("speed", 1.0 / 3.6),
    "mph": ("speed", 0.44704),
    "ft/s": ("speed", _FT),
    # angle (SI: rad)
    "rad": ("angle", 1.0),
    "mrad": ("angle", 1e-3),
    "deg": ("angle", math.pi / 180.0),
    "grad": ("angle", math.pi / 200.0),
    "gon": ("angle", math.pi / 200.0),
    # grade, rise over horizontal run (SI: ratio tan(theta))
    "ratio": ("grade", 1.0),
    "percent": ("grade", 1e-2),
    "%": ("grade", 1e-2),
    "permille": ("grade", 1e-3),
    "‰": ("grade", 1e-3),
    # curvature (SI: 1/m)
    "1/m": ("curvature", 1.0),
    "1/km": ("curvature", 1e-3),
    "1/ft": ("curvature", 1.0 / _FT),
    # acceleration (SI: m/s^2)
    "m/s^2": ("acceleration", 1.0),
    "g": ("acceleration", STANDARD_GRAVITY),
    "ft/s^2": ("acceleration", _FT),
}


def _unit(name: str) -> tuple[str, float]:
    if not isinstance(name, str) or name.strip() not in UNITS:
        raise UnitError(f"unknown unit {plain(name)}; known units are {sorted(UNITS)}")
    return UNITS[name.strip()]


def unit_dimension(name: str) -> str:
    """Dimension (``"length"``, ``"speed"``, ``"angle"``, ``"grade"``, ``"curvature"``,
    ``"acceleration"``) of a unit name; :class:`~track.errors.UnitError` if unknown."""
    return _unit(name)[0]


def _array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    return real_array(name, value, UnitError, finite=False)


def _out(a: NDArray[np.float64], source: NDArray[np.float64] | None = None,
         what: str = "result") -> NDArray[np.float64] | float:
    """``a`` as a float (0-d) or array; with ``source`` given, a non-finite entry of ``a``
    from a finite entry of ``source`` (an overflow) raises :class:`UnitError`."""
    if source is not None:
        over = ~np.isfinite(a) & np.isfinite(np.broadcast_to(source, a.shape))
        if np.any(over):
            i = int(np.flatnonzero(over.ravel())[0])
            raise UnitError(f"{what} of {float(np.broadcast_to(source, a.shape).ravel()[i])!r}"
                            " overflows the float range")
    return float(a) if a.ndim == 0 else a


def convert(value: ArrayLike, from_unit: str, to_unit: str) -> NDArray[np.float64] | float:
    """Convert a value between two units of the same dimension.

    Parameters
    ----------
    value : float or array_like
        The value(s) in ``from_unit``.
    from_unit, to_unit : str
        Unit names of :data:`UNITS` (``"mm"``, ``"in"``, ``"ft"``, ``"km/h"``, ``"mph"``,
        ``"deg"``, ``"grad"``, ``"percent"``, ``"permille"``, ``"1/km"`` ...).

    Returns
    -------
    float or ndarray
        The value(s) in ``to_unit``, same shape as ``value``.

    Raises
    ------
    UnitError
        Unknown unit, units of different dimensions, or NaN input.

    Examples
    --------
    >>> convert(60.0, "in", "mm")
    1524.0
    >>> round(convert(100.0, "km/h", "m/s"), 6)
    27.777778
    """
    d_from, f_from = _unit(from_unit)
    d_to, f_to = _unit(to_unit)
    if d_from != d_to:
        raise UnitError(
            f"cannot convert {plain(from_unit)} ({d_from}) to {plain(to_unit)} ({d_to})"
        )
    a = _array("value", value)
    return _out(a * (f_from / f_to), a, f"{from_unit} -> {to_unit} of")


def _definition(definition: str) -> str:
    if definition not in ("chord", "arc"):
        raise UnitError(f"degree-of-curve definition must be 'chord' or 'arc', got {plain(definition)}")
    return definition


def degree_of_curve_to_radius(
    degree: ArrayLike, definition: str = "chord", station: float = US_STATION
) -> NDArray[np.float64] | float:
    r"""Radius in m of a curve given by its degree of curve.

    Parameters
    ----------
    degree : float or array_like
        Degree of curve :math:`D` in degrees, > 0 (and < 180 for the chord definition).
    definition : {"chord", "arc"}
        ``"chord"``: :math:`R = (S/2)/\sin(D/2)` (US railroads); ``"arc"``: :math:`R = S/D`.
    station : float
        Station length :math:`S` in m (100 ft = 30.48 m).

    Returns
    -------
    float or ndarray
        Radius in m.

    Raises
    ------
    UnitError
        D outside its domain, unknown definition.

    Examples
    --------
    >>> round(degree_of_curve_to_radius(1.0) / 0.3048, 3)
    5729.651
    """
    _definition(definition)
    d = _array("degree of curve", degree)
    lim = 180.0 if definition == "chord" else np.inf
    if np.any(~((d > 0) & (d < lim))):
        raise UnitError(
            f"degree of curve must lie in (0, {lim}) degrees for the {definition} definition,"
            f" got {plain(d[~((d > 0) & (d < lim))].ravel()[0])}"
        )
    station = _positive("station", station)
    r = np.radians(d)
    if definition == "chord":
        return _out(0.5 * station / np.sin(0.5 * r), d, "the radius of degree of curve")
    return _out(station / r, d, "the radius of degree of curve")


def radius_to_degree_of_curve(
    radius: ArrayLike, definition: str = "chord", station: float = US_STATION
) -> NDArray[np.float64] | float:
    r"""Degree of curve in degrees of a radius in m (inverse of
    :func:`degree_of_curve_to_radius`); the chord definition needs :math:`R > S/2`."""
    _definition(definition)
    rr = _array("radius", radius)
    station = _positive("station", station)
    lim = 0.5 * station if definition == "chord" else 0.0
    if np.any(~(rr > lim)):
        raise UnitError(
            f"radius must be > {lim} m for the {definition} definition, got "
            f"{plain(rr[~(rr > lim)].ravel()[0])}"
        )
    if definition == "chord":
        return _out(np.degrees(2.0 * np.arcsin(0.5 * station / rr)), rr, "the degree of radius")
    return _out(np.degrees(station / rr), rr, "the degree of radius")


def degree_of_curve_to_curvature(
    degree: ArrayLike, definition: str = "chord", station: float = US_STATION
) -> NDArray[np.float64] | float:
    """Signed curvature 1/R in 1/m from a signed degree of curve (0 gives 0: tangent)."""
    d = _array("degree of curve", degree)
    mag = np.abs(d)
    out = np.zeros_like(d)
    nz = mag != 0
    if np.any(nz):
        out[nz] = np.sign(d[nz]) / np.asarray(
            degree_of_curve_to_radius(mag[nz], definition, station)
        )
    return _out(out)


def curvature_to_degree_of_curve(
    curvature: ArrayLike, definition: str = "chord", station: float = US_STATION
) -> NDArray[np.float64] | float:
    """Signed degree of curve in degrees from a signed curvature in 1/m (0 gives 0)."""
    k = _array("curvature", curvature)
    out = np.zeros_like(k)
    nz = k != 0
    if np.any(nz):
        out[nz] = np.sign(k[nz]) * np.asarray(
            radius_to_degree_of_curve(1.0 / np.abs(k[nz]), definition, station)
        )
    return _out(out)


def grade_to_angle(grade: ArrayLike) -> NDArray[np.float64] | float:
    r"""Inclination :math:`\theta = \arctan g` in rad of a grade (rise over run)."""
    return _out(np.arctan(_array("grade", grade)))


def angle_to_grade(angle: ArrayLike) -> NDArray[np.float64] | float:
    r"""Grade :math:`g = \tan\theta` of an inclination in rad, :math:`|\theta| < \pi/2`."""
    a = _array("angle", angle)
    if np.any(np.abs(a) >= 0.5 * math.pi):
        raise UnitError(f"inclination must be below pi/2 in magnitude, got {plain(angle)}")
    return _out(np.tan(a))


def _positive(name: str, value: float) -> float:
    v = real_number(name, value, "track.units", UnitError)
    if not (math.isfinite(v) and v > 0):
        raise UnitError(f"{name} must be finite and > 0, got {v!r}")
    return v


def bank_angle(
    superelevation: ArrayLike, rail_head_distance: float = 1.5
) -> NDArray[np.float64] | float:
    r"""Bank angle :math:`\phi = \arcsin(h/b)` in rad of a superelevation h (m).

    Raises
    ------
    CantError
        :math:`|h| \ge b`.
    """
    b = _positive("rail_head_distance", rail_head_distance)
    h = _array("superelevation", superelevation)
    if np.any(np.abs(h) >= b):
        raise CantError(
            f"superelevation {plain(h[np.abs(h) >= b].ravel()[0])} m is not below the rail head "
            f"distance {plain(b)} m"
        )
    return _out(np.arcsin(h / b))


def equilibrium_cant(
    speed: ArrayLike,
    radius: ArrayLike,
    rail_head_distance: float = 1.5,
    gravity: float = STANDARD_GRAVITY,
    exact: bool = False,
) -> NDArray[np.float64] | float:
    r"""Equilibrium cant (superelevation) in m.

    Parameters
    ----------
    speed : float or array_like
        Speed in m/s.
    radius : float or array_like
        Curve radius in m, > 0.
    rail_head_distance : float
        :math:`b` in m.
    gravity : float
        :math:`g` in m/s^2.
    exact : bool
        False (default): small-angle design form :math:`h = b v^2/(g R)`; True: the exact
        :math:`h = b \sin\phi` with :math:`\tan\phi = v^2/(gR)`.

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> round(equilibrium_cant(100 / 3.6, 1000.0) * 1000, 1)
    118.0
    """
    b = _positive("rail_head_distance", rail_head_distance)
    g = _positive("gravity", gravity)
    v = _array("speed", speed)
    r = _array("radius", radius)
    if np.any(~(r > 0)):
        raise UnitError(f"radius must be > 0, got {plain(radius)}")
    a = v * v / (g * r)
    return _out(b * a / np.sqrt(1.0 + a * a) if exact else b * a)


def cant_deficiency(
    speed: ArrayLike,
    radius: ArrayLike,
    applied_cant: ArrayLike,
    rail_head_distance: float = 1.5,
    gravity: float = STANDARD_GRAVITY,
) -> NDArray[np.float64] | float:
    r"""Cant deficiency :math:`h_d = h_{eq} - h_a` in m (small-angle :math:`h_{eq}`); negative
    values are a cant excess."""
    h_eq = np.asarray(equilibrium_cant(speed, radius, rail_head_distance, gravity))
    return _out(h_eq - _array("applied_cant", applied_cant))


def unbalanced_acceleration(
    speed: ArrayLike,
    radius: ArrayLike,
    applied_cant: ArrayLike,
    rail_head_distance: float = 1.5,
    gravity: float = STANDARD_GRAVITY,
) -> NDArray[np.float64] | float:
    r"""Unbalanced lateral acceleration :math:`a_q = v^2/R - g h_a/b` in m/s^2 (small-angle),
    equal to :math:`g h_d / b`."""
    b = _positive("rail_head_distance", rail_head_distance)
    g = _positive("gravity", gravity)
    v = _array("speed", speed)
    r = _array("radius", radius)
    return _out(v * v / r - g * _array("applied_cant", applied_cant) / b)


def max_speed(
    radius: ArrayLike,
    applied_cant: ArrayLike,
    cant_deficiency: ArrayLike,
    rail_head_distance: float = 1.5,
    gravity: float = STANDARD_GRAVITY,
) -> NDArray[np.float64] | float:
    r"""Largest speed in m/s for an applied cant and an allowed deficiency,
    :math:`v = \sqrt{g R (h_a + h_d)/b}` (small-angle; the FRA rule
    :math:`V = \sqrt{(E_a + E_u)/(0.0007 D)}` in US units)."""
    b = _positive("rail_head_distance", rail_head_distance)
    g = _positive("gravity", gravity)
    total = _array("applied_cant", applied_cant) + _array("cant_deficiency", cant_deficiency)
    r = _array("radius", radius)
    if np.any(total < 0) or np.any(~(r > 0)):
        raise UnitError(
            f"need radius > 0 and applied cant + deficiency >= 0, got radius {plain(radius)}, "
            f"total {plain(total)}"
        )
    return _out(np.sqrt(g * r * total / b))


def arema_cant_coefficient(
    base: float = 60.0, definition: str = "chord", gravity: float = STANDARD_GRAVITY
) -> float:
    r"""Coefficient :math:`C` of the US rule :math:`E[\mathrm{in}] = C\,D\,V^2` (V in mph, D in
    degrees), from :math:`E = b v^2/(g R)` with the radius of a 1 degree curve.

    Parameters
    ----------
    base : float
        Rail head distance :math:`b` in inches (60 in US practice).
    definition : {"chord", "arc"}
        Degree-of-curve definition.
    gravity : float
        m/s^2.

    Returns
    -------
    float
        About 0.0007 (0.0007001 for 60 in and the chord definition, E = 60 V^2/(g R), V in mph, R in ft).
    """
    b = _positive("base", base)
    r1 = float(degree_of_curve_to_radius(1.0, definition))
    v1 = UNITS["mph"][1]
    return b * v1 * v1 / (_positive("gravity", gravity) * r1)


def inclination_angle(denominator: ArrayLike) -> NDArray[np.float64] | float:
    """Angle in rad of a rail inclination 1:n (``inclination_angle(20)`` for 1:20)."""
    n = _array("inclination denominator", denominator)
    if np.any(~(n > 0)):
        raise UnitError(f"inclination 1:n needs n > 0, got {plain(denominator)}")
    return _out(np.arctan(1.0 / n))


_STATION_RE = re.compile(r"^\s*([+-]?)(\d+)\+(\d+(?:\.\d*)?)\s*$")


def format_station(station: float, unit: str = "m", decimals: int = 3) -> str:
    """Chainage text: ``12+345.678`` (unit ``"m"``: km + m) or ``123+45.67``
    (unit ``"ft"``: 100 ft stations + ft) of a station given in m."""
    s = real_number("station", station, "format_station", UnitError)
    if not math.isfinite(s):
        raise UnitError(f"station must be finite, got {plain(station)}")
    if unit == "m":
        big, width = 1000.0, 3
        val = s
    elif unit == "ft":
        big, width = 100.0, 2
        val = s / _FT
    else:
        raise UnitError(f"station unit must be 'm' or 'ft', got {plain(unit)}")
    sign = "-" if val < 0 else ""
    val = round(abs(val), decimals)
    whole = int(val // big)
    rest = val - whole * big
    w = width + (decimals + 1 if decimals > 0 else 0)
    return f"{sign}{whole}+{rest:0{w}.{decimals}f}"


def parse_station(text: str, unit: str = "m") -> float:
    """Station in m of a chainage text ``12+345.678`` (unit ``"m"``) or ``123+45.67``
    (unit ``"ft"``); :class:`~track.errors.UnitError` if malformed."""
    mt = _STATION_RE.match(text) if isinstance(text, str) else None
    if mt is None:
        raise UnitError(f"malformed station {plain(text)}; expected e.g. '12+345.678'")
    sign = -1.0 if mt.group(1) == "-" else 1.0
    whole, rest = float(mt.group(2)), float(mt.group(3))
    if unit == "m":
        if rest >= 1000.0:
            raise UnitError(f"station {plain(text)}: metres part must be below 1000")
        return sign * (whole * 1000.0 + rest)
    if unit == "ft":
        if rest >= 100.0:
            raise UnitError(f"station {plain(text)}: feet part must be below 100")
        return sign * (whole * 100.0 + rest) * _FT
    raise UnitError(f"station unit must be 'm' or 'ft', got {plain(unit)}")
