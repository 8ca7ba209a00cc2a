r"""Records shared by the readers of :mod:`track.io`, and what turns them into alignments.

Every reader turns its file into plain SI records (:class:`HorizontalRecord`,
:class:`VerticalRecord`, :class:`CantRecord` in an :class:`AlignmentRecord`) that keep what the
file states about each element (its own end points and directions, name, tag);
:func:`build_alignment` makes a :class:`track.alignment.Alignment` of them. The format modules
(:mod:`track.io.landxml`, :mod:`track.io.ifc`, :mod:`track.io.table`) import only this module,
never each other. Rationale and format notes: ``docs/track_io.md``.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from track import alignment as al
from track._config import LIMITS
from track.segments import real_number
from track import units
from track.errors import FormatError, LimitError, TrackError, UnitError, plain

__all__ = [
    "HorizontalRecord",
    "VerticalRecord",
    "CantRecord",
    "AlignmentRecord",
    "build_alignment",
    "build_segment",
    "element_misfits",
    "UNIT_ALIASES",
    "length_factor",
    "angle_factor",
    "grade_factor",
    "curvature_factor",
    "degree_of_curve_to_curvature",
    "cant_elevations",
    "cant_pieces_to_records",
    "replace",
    "MisfitWarning",
    "UNAMBIGUOUS",
    "anchor_to_file",
    "check_tolerance",
    "end_state",
]


# ----------------------------------------------------------------------------------- records
@dataclass(frozen=True)
class HorizontalRecord:
    """One horizontal element as a file states it (SI).

    Attributes
    ----------
    kind : {"line", "arc", "spiral"}
    length : float
        Horizontal length (m).
    k_start, k_end : float
        Signed curvatures at start and end (1/m, + left); equal for lines (0) and arcs.
    law : str
        Spiral law name (``track.transitions`` name or ``"cubic_parabola"``; empty otherwise).
    start, end : (2,) float or None
        Plan points (x east, y north) the file gives for the element's ends.
    heading, heading_end : float or None
        Headings (rad, counter-clockwise from +x) the file gives or implies at the ends.
    source : str
        Where the element came from (tag, name, index), for error messages.
    tol, heading_tol : float or None
        How far (m, rad) the element built from its stated start may miss its stated end: the
        file's precision (see :func:`anchor_to_file`).
    """

    kind: str
    length: float
    k_start: float = 0.0
    k_end: float = 0.0
    law: str = ""
    start: tuple[float, float] | None = None
    end: tuple[float, float] | None = None
    heading: float | None = None
    heading_end: float | None = None
    source: str = ""
    tol: float | None = None
    heading_tol: float | None = None


@dataclass(frozen=True)
class VerticalRecord:
    """One vertical element: a constant grade or a parabolic vertical curve (SI).

    ``grade_start == grade_end`` for ``kind="grade"``. ``start_height`` is the height the file
    states at the element's start (m), if any.
    """

    kind: str
    length: float
    grade_start: float
    grade_end: float
    start_height: float | None = None
    source: str = ""


@dataclass(frozen=True)
class CantRecord:
    """One cant element: rail head elevations (m) relative to the gradient line at its ends."""

    length: float
    left_start: float
    left_end: float
    right_start: float
    right_end: float
    law: str = "linear"
    source: str = ""


@dataclass(frozen=True)
class AlignmentRecord:
    """A whole alignment as plain records; :func:`build_alignment` makes it an Alignment.

    Attributes
    ----------
    name : str
    horizontal, vertical, cant : tuple of records
        In order of station; vertical and cant may be empty or shorter than the horizontal.
    start : (3,) float
        Start point (x, y, z) in m.
    heading : float
        Start heading (rad).
    rail_head_distance : float
        b in m.
    start_station : float
        The station value of ``u = 0`` in the file.
    """

    name: str
    horizontal: tuple[HorizontalRecord, ...]
    vertical: tuple[VerticalRecord, ...] = ()
    cant: tuple[CantRecord, ...] = ()
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    heading: float = 0.0
    rail_head_distance: float = 1.5
    start_station: float = 0.0
    meta: dict = field(default_factory=dict, compare=False)

    @property
    def length(self) -> float:
        """Sum of the horizontal element lengths (m)."""
        return float(sum(r.length for r in self.horizontal))


def build_segment(rec: HorizontalRecord):
    """The :mod:`track.alignment` horizontal segment of one record.

    Raises
    ------
    FormatError
        If the segment constructor rejects the record; the message names ``rec.source``.
    """
    try:
        if rec.kind == "line":
            return al.Line(rec.length)
        if rec.kind == "arc":
            return al.Arc(rec.length, rec.k_start)
        if rec.kind == "spiral":
            return al.Spiral(rec.length, rec.k_start, rec.k_end, law=rec.law)
    except LimitError as exc:
        raise LimitError(f"{rec.source}: {exc}") from exc
    except TrackError as exc:
        raise FormatError(f"{rec.source}: {exc}") from exc
    raise FormatError(f"{rec.source}: unknown horizontal kind {plain(rec.kind)}")


def build_alignment(record: AlignmentRecord):
    """Make a :class:`track.alignment.Alignment` of an :class:`AlignmentRecord`.

    Parameters
    ----------
    record : AlignmentRecord

    Returns
    -------
    track.alignment.Alignment

    Raises
    ------
    FormatError
        If a segment is rejected; the message names the element it came from.
    """
    horizontal = [build_segment(r) for r in record.horizontal]
    vertical = []
    for r in record.vertical:
        try:
            if r.kind == "grade":
                vertical.append(al.Grade(r.length, r.grade_start))
            else:
                vertical.append(al.VerticalCurve(r.length, r.grade_start, r.grade_end))
        except TrackError as exc:
            raise FormatError(f"{r.source}: {exc}") from exc
    cant = []
    for r in record.cant:
        try:
            cant.append(
                al.Cant(r.length, r.left_start, r.left_end, r.right_start, r.right_end, law=r.law)
            )
        except TrackError as exc:
            raise FormatError(f"{r.source}: {exc}") from exc
    try:
        return al.Alignment(
            horizontal,
            vertical=vertical,
            cant=cant,
            start=record.start,
            heading=record.heading,
            rail_head_distance=record.rail_head_distance,
        )
    except LimitError as exc:
        raise LimitError(f"alignment {plain(record.name)}: {exc}") from exc
    except TrackError as exc:
        raise FormatError(f"alignment {plain(record.name)}: {exc}") from exc


def element_misfits(record: AlignmentRecord) -> list[dict[str, Any]]:
    """How well each element, built alone, reproduces the end the file states for it.

    Every horizontal record with a stated start point and heading is built as a one-segment
    alignment from them and evaluated at its length.

    Parameters
    ----------
    record : AlignmentRecord
        From :func:`~track.io.landxml.landxml_records` or :func:`~track.io.ifc.ifc_records`.

    Returns
    -------
    list of dict
        Per element: ``index``, ``source``, ``kind``, ``law``, ``end_miss`` (m, distance to the
        stated end point, NaN if none), ``heading_miss`` (rad, wrapped difference to the
        stated or implied end direction, NaN if none).
    """
    out = []
    for i, r in enumerate(record.horizontal):
        if r.start is None or r.heading is None:
            continue
        end, psi = end_state(r, r.start, r.heading)
        miss = math.nan if r.end is None else math.hypot(end[0] - r.end[0], end[1] - r.end[1])
        dpsi = math.nan if r.heading_end is None else abs(_wrap(psi - r.heading_end))
        out.append(dict(index=i, source=r.source, kind=r.kind, law=r.law, end_miss=miss,
                        heading_miss=dpsi))
    return out


# ------------------------------------------------------------------------- stated geometry
class MisfitWarning(UserWarning):
    """An element of a file whose law the file does not state exactly (a spiral other than the
    clothoid) misses the end the file states for it; the alignment is anchored to the file's
    points and the message names the element and the miss."""


#: horizontal records whose geometry the stated parameters fix: a line, an arc, a clothoid
#: (linear curvature). Other spiral types name a family whose formula a file does not state
#: (LandXML 1.2 ``spiType``), so their stated ends are the reference.
UNAMBIGUOUS = ("line", "arc", "clothoid")

#: a spiral of unstated formula fitted to its stated end may change its end curvatures by at
#: most this (relative to the larger); beyond it the file's numbers contradict each other, not
#: a law's ambiguity.
FIT_LIMIT = 0.05


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _unambiguous(r: HorizontalRecord) -> bool:
    return r.kind in ("line", "arc") or (r.kind == "spiral" and r.law in ("linear", "clothoid"))


def check_tolerance(value: object, name: str = "check_tol") -> float | None:
    """A reader's tolerance argument: ``None`` (derive from the file) or a finite number >= 0.

    Raises
    ------
    FormatError
        NaN, negative, infinite, or not a real number (a bool or a string included).
    """
    if value is None:
        return None
    v = real_number(name, value, "reader", FormatError)
    if not (math.isfinite(v) and v >= 0.0):
        raise FormatError(f"{name} must be a finite number >= 0 (or None: from the file's"
                          f" precision), got {plain(v)}")
    return v


def end_state(r: HorizontalRecord, start: Sequence[float], heading: float
              ) -> tuple[tuple[float, float], float]:
    """Plan end point and end heading of one element started at ``start`` with ``heading``.

    Parameters
    ----------
    r : HorizontalRecord
    start : (2,) float
        Plan start point (m).
    heading : float
        Start heading (rad).

    Returns
    -------
    ((x, y), psi)
    """
    seg = build_segment(r)
    x0, y0, h0 = float(start[0]), float(start[1]), float(heading)
    if r.kind in ("line", "arc") and seg.length <= 100.0 * LIMITS.max_table:
        # closed forms (those of the alignment); longer ones raise the alignment's LimitError
        k = 0.0 if r.kind == "line" else seg.curvature
        half = 0.5 * k * seg.length
        chord = seg.length if k == 0.0 else 2.0 * math.sin(half) / k
        end = (x0 + chord * math.cos(h0 + half), y0 + chord * math.sin(h0 + half))
        if all(map(math.isfinite, end)):
            return end, h0 + 2.0 * half
    try:
        a = al.Alignment([seg], start=(float(start[0]), float(start[1]), 0.0),
                         heading=float(heading), check_curvature=False)
    except LimitError as exc:
        raise LimitError(f"{r.source}: {exc}") from exc
    except TrackError as exc:
        raise FormatError(f"{r.source}: {exc}") from exc
    p = a.position(a.length)
    return (float(p[0]), float(p[1])), float(a.euler(a.length)[0])


def _fit_curvatures(r: HorizontalRecord, xy: tuple[float, float], psi: float
                    ) -> HorizontalRecord:
    """The spiral ``r`` started at ``xy``, ``psi`` with end curvatures changed so that its end
    lies on the line through the stated end across the chord and, where stated, its end
    direction is the stated one (Newton on finite differences; the length is kept)."""
    ex, ey = r.end[0] - xy[0], r.end[1] - xy[1]
    chord = math.hypot(ex, ey)
    nx, ny = -ey / chord, ex / chord  # unit normal of the stated chord
    cubic = r.law == "cubic_parabola"
    free = ("k_end",) if cubic and r.k_start == 0.0 else ("k_start",) if cubic else (
        ("k_start", "k_end") if r.heading_end is not None else ("scale",))

    def with_params(p):
        if free == ("scale",):
            return dataclasses.replace(r, k_start=r.k_start * p[0], k_end=r.k_end * p[0])
        return dataclasses.replace(r, **dict(zip(free, p)))

    def residual(p):
        (x, y), pe = end_state(with_params(p), xy, psi)
        res = [(x - xy[0]) * nx + (y - xy[1]) * ny]
        if len(free) == 2 or (cubic and r.heading_end is not None):
            res.append(_wrap(pe - r.heading_end))
        return np.array(res)

    p = np.array([1.0] if free == ("scale",) else [getattr(r, f) for f in free])
    kscale = max(abs(r.k_start), abs(r.k_end), 1.0 / max(r.length, 1.0) ** 2)
    f = residual(p)
    for _ in range(8):
        J = np.empty((f.size, p.size))
        for j in range(p.size):
            h = 1e-6 * (1.0 if free == ("scale",) else kscale)
            dp = p.copy()
            dp[j] += h
            J[:, j] = (residual(dp) - f) / h
        step = np.linalg.lstsq(J, -f, rcond=None)[0]
        p = p + step
        f = residual(p)
        if np.all(np.abs(f) < 1e-9):
            break
    fitted = with_params(p)
    change = max(abs(fitted.k_start - r.k_start), abs(fitted.k_end - r.k_end)) / kscale
    if not (np.all(np.abs(f) < 1e-6) and change <= FIT_LIMIT):
        raise FormatError(
            f"{r.source}: no {r.law} spiral of the stated length {r.length:.6g} m with end"
            f" curvatures within {FIT_LIMIT:g} (relative) of the stated ones reaches the stated"
            f" end (residual {float(np.max(np.abs(f))):.3g}, curvature change {change:.3g}):"
            " the file's numbers contradict each other")
    return fitted


def anchor_to_file(record: AlignmentRecord, check_tol: float | None = None,
                   warn: bool = True) -> AlignmentRecord:
    r"""Check each element against its own stated end and keep the chain on the file's points.

    For each horizontal record with a stated start, heading and end:

    1. *Own check.* Built from its stated start point and heading, a line, an arc or a clothoid
       (:data:`UNAMBIGUOUS`) must reach its stated end within ``tol`` (m) and its stated end
       direction within ``heading_tol`` (rad); otherwise :class:`~track.errors.FormatError`
       names the element and the miss.
    2. *Anchoring.* Chained (from the end of the elements before), a spiral of another law,
       whose formula the file does not state (LandXML names the spiral family, not its
       equation), that misses its stated end by more than ``tol`` or its stated end direction
       by more than ``heading_tol`` gets its end curvatures fitted (Newton on the lateral miss
       across the stated chord and the end-direction miss; the length and so the file's
       stations, which the profile and cant use, are kept), and a :class:`MisfitWarning`
       names the element, both misses and the curvatures. The alignment stays C1 (no gaps or
       kinks, which would tear offset rails); the end curvatures may jump (warned by the
       alignment). A fit that needs a curvature change above :data:`FIT_LIMIT` (relative) is
       refused: the file's numbers contradict each other. What is left is the along-track
       miss and the rounding that the chain accumulates (5.4 mm over the 19 km geoviite
       sample, whose biquadratic spirals otherwise miss their ends by up to 0.106 m and the
       chain drifts 3.47 m).

    Parameters
    ----------
    record : AlignmentRecord
        With stated points (e.g. from :func:`~track.io.landxml.landxml_records`).
    check_tol : float, optional
        One tolerance (m, and rad for directions) for every element instead of the records'
        own ``tol``/``heading_tol`` (1e-3 where a record has none).
    warn : bool
        Emit :class:`MisfitWarning`.

    Returns
    -------
    AlignmentRecord
        The records to build (fitted end curvatures where a spiral was anchored).

    Raises
    ------
    FormatError
        An unambiguous element that misses its stated end, or a misfit beyond any law.
    """
    check_tol = check_tolerance(check_tol)
    out = []
    xy = (float(record.start[0]), float(record.start[1]))
    psi = float(record.heading)
    for r in record.horizontal:
        tol = check_tol if check_tol is not None else (r.tol if r.tol is not None else 1e-3)
        htol = (check_tol if check_tol is not None
                else (r.heading_tol if r.heading_tol is not None else 1e-3))
        if r.start is None or r.heading is None or r.end is None:
            out.append(r)
            xy, psi = end_state(r, xy, psi)
            continue
        if _unambiguous(r):
            end, psi_end = end_state(r, r.start, r.heading)
            miss = math.hypot(end[0] - r.end[0], end[1] - r.end[1])
            if miss > tol:
                raise FormatError(f"{r.source}: built from its stated start and direction, the"
                                  f" {r.law or r.kind} misses its stated end by {miss:.6g} m"
                                  f" (tolerance {tol:.3g} m from the file's precision)")
            if r.heading_end is not None and abs(_wrap(psi_end - r.heading_end)) > htol:
                raise FormatError(f"{r.source}: built from its stated start and direction, the"
                                  f" {r.law or r.kind} misses its stated end direction by"
                                  f" {abs(_wrap(psi_end - r.heading_end)):.6g} rad (tolerance"
                                  f" {htol:.3g} rad)")
            out.append(r)
            xy, psi = end_state(r, xy, psi)
            continue
        end, psi_end = end_state(r, xy, psi)
        miss = math.hypot(end[0] - r.end[0], end[1] - r.end[1])
        hmiss = 0.0 if r.heading_end is None else abs(_wrap(psi_end - r.heading_end))
        if miss > tol or hmiss > htol:
            fitted = _fit_curvatures(r, xy, psi)
            if warn:
                warnings.warn(
                    f"{r.source}: the {r.law} spiral (its formula is not stated by the file),"
                    f" built from the previous element's end, misses its stated end by"
                    f" {miss:.6g} m and {hmiss:.3g} rad (tolerance {tol:.3g} m,"
                    f" {htol:.3g} rad); its end curvatures are fitted to reach the stated end"
                    f" ({r.k_start:.9g} -> {fitted.k_start:.9g}, {r.k_end:.9g} ->"
                    f" {fitted.k_end:.9g} 1/m)", MisfitWarning, stacklevel=3)
            r = fitted
        out.append(r)
        xy, psi = end_state(r, xy, psi)
    return dataclasses.replace(record, horizontal=tuple(out))


# ------------------------------------------------------------------------------------- units
#: spellings met in files and tables -> unit names of :mod:`track.units`.
UNIT_ALIASES: dict[str, str] = {
    "meter": "m", "metre": "m", "meters": "m", "metres": "m",
    "millimeter": "mm", "millimetre": "mm", "centimeter": "cm", "centimetre": "cm",
    "kilometer": "km", "kilometre": "km",
    "foot": "ft", "feet": "ft", "intlfoot": "ft", "internationalfoot": "ft",
    "us_ft": "us_survey_ft", "ussurveyfoot": "us_survey_ft", "usfoot": "us_survey_ft",
    "inch": "in", "inches": "in", "mile": "mi",
    "radian": "rad", "radians": "rad",
    "degree": "deg", "degrees": "deg", "decimal degrees": "deg", "decimaldegrees": "deg",
    "grads": "grad", "gons": "gon",
    "-": "ratio", "": "ratio", "1": "ratio", "m/m": "ratio",
    "mm/m": "permille", "per mille": "permille",
}


def _si_factor(unit: str, dimension: str) -> float:
    if not isinstance(unit, str):
        raise UnitError(f"unknown {dimension} unit {plain(unit)}")
    key = unit.strip()
    key = UNIT_ALIASES.get(key.lower(), key)
    si = {"length": "m", "angle": "rad", "grade": "ratio", "curvature": "1/m"}[dimension]
    if units.UNITS.get(key, ("",))[0] != dimension:
        known = sorted(n for n, (d, _) in units.UNITS.items() if d == dimension)
        raise UnitError(f"unknown {dimension} unit {plain(unit)}; expected one of {known}")
    return float(units.convert(1.0, key, si))


def length_factor(unit: str) -> float:
    """Metres per ``unit`` (:mod:`track.units` names and file spellings such as ``meter``)."""
    return _si_factor(unit, "length")


def angle_factor(unit: str) -> float:
    """Radians per ``unit`` (rad, deg, grad/gon and spellings such as ``grads``)."""
    return _si_factor(unit, "angle")


def grade_factor(unit: str) -> float:
    """Rise/run per ``unit`` (``ratio``/``-``, ``%``, ``permille``)."""
    return _si_factor(unit, "grade")


def curvature_factor(unit: str) -> float:
    """(1/m) per ``unit`` (``1/m``, ``1/km``, ``1/ft``)."""
    return _si_factor(unit.replace(" ", ""), "curvature")


def degree_of_curve_to_curvature(degree: float, definition: str = "chord") -> float:
    r"""Signed curvature (1/m) of a signed degree of curve (degrees per 100 ft).

    Chord definition (US railroads): :math:`\sin(D/2) = 50\,\mathrm{ft}/R`; arc definition
    (highways): :math:`D = 100\,\mathrm{ft} \cdot 180/(\pi R)` (AREMA Manual for Railway Engineering ch. 5; AASHTO Green Book), through
    :func:`track.units.degree_of_curve_to_curvature`.
    """
    return float(units.degree_of_curve_to_curvature(degree, definition))


def replace(record, **changes):
    """``dataclasses.replace`` for records (convenience)."""
    return dataclasses.replace(record, **changes)


def _finite(value: float, what: str) -> float:
    v = float(value)
    if not np.isfinite(v):
        raise FormatError(f"{what} is not finite: {plain(value)}")
    return v


def cant_elevations(c: float, pivot: str) -> tuple[float, float]:
    r"""Rail head elevations (left, right) of a signed cant :math:`c = D_l - D_r` (m).

    ``pivot``: ``"centre"`` (:math:`\pm c/2`), ``"inner"`` (the lower rail stays at 0),
    ``"left"`` / ``"right"`` (that rail stays at 0).
    """
    if pivot == "centre":
        return 0.5 * c + 0.0, -0.5 * c + 0.0
    if pivot == "inner":
        return max(c, 0.0) + 0.0, max(-c, 0.0) + 0.0
    if pivot == "left":
        return 0.0, -c + 0.0
    if pivot == "right":
        return c, 0.0
    raise FormatError(f"unknown cant pivot {plain(pivot)}; expected 'centre', 'inner', 'left', 'right'")


def cant_pieces_to_records(
    pieces: Sequence[tuple[float, float, float, float, str, str]], pivot: str, length: float
) -> tuple[CantRecord, ...]:
    r"""Cant records from pieces of signed cant :math:`c = D_l - D_r`.

    Parameters
    ----------
    pieces : sequence of (u_a, u_b, c_a, c_b, law, source)
        Consecutive stretches in station order; ``c`` ramps from ``c_a`` to ``c_b`` by ``law``.
    pivot : str
        See :func:`cant_elevations`.
    length : float
        Horizontal length: pieces are cut to ``[0, length]`` (only linear or constant ones may
        be cut inside).

    Returns
    -------
    tuple of CantRecord

    Notes
    -----
    About the inner rail, a ramp whose cant changes side is split at its zero (exact for a
    linear ramp; other laws raise :class:`~track.errors.FormatError`).
    """
    split = []
    for ua, ub, ca, cb, law, src in pieces:
        if pivot == "inner" and ca * cb < 0:
            if law != "linear":
                raise FormatError(
                    f"{src}: a {law} cant ramp from {ca:+.4f} to {cb:+.4f} m changes side about"
                    " the inner rail; only a linear ramp can (put a zero-cant point between)"
                )
            um = ua + (ub - ua) * ca / (ca - cb)
            split += [(ua, um, ca, 0.0, law, src), (um, ub, 0.0, cb, law, src)]
        else:
            split.append((ua, ub, ca, cb, law, src))
    records = []
    for ua, ub, ca, cb, law, src in split:
        a2, b2 = max(ua, 0.0), min(ub, length)
        if b2 - a2 <= 1e-9:
            continue
        if (a2 > ua or b2 < ub) and law not in ("linear", "constant"):
            raise FormatError(f"{src}: the {law} cant ramp is cut by the horizontal geometry")

        def c_at(x: float) -> float:
            return ca + (cb - ca) * (x - ua) / (ub - ua)

        (l0, r0), (l1, r1) = cant_elevations(c_at(a2), pivot), cant_elevations(c_at(b2), pivot)
        records.append(CantRecord(b2 - a2, l0, l1, r0, r1, law, src))
    return tuple(records)
