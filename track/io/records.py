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
import os
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from track import alignment as al
from track import units
from track.errors import FormatError, TrackError, UnitError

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
    except TrackError as exc:
        raise FormatError(f"{rec.source}: {exc}") from exc
    raise FormatError(f"{rec.source}: unknown horizontal kind {rec.kind!r}")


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
    except TrackError as exc:
        raise FormatError(f"alignment {record.name!r}: {exc}") from exc


def element_misfits(record: AlignmentRecord) -> list[dict[str, Any]]:
    """How well each element, built alone, reproduces the end the file states for it.

    Every horizontal record with a stated start point and heading is built as a one-segment
    alignment from them and evaluated at its length.

    Parameters
    ----------
    record : AlignmentRecord
        From :func:`landxml_records` or :func:`ifc_records`.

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
        a = al.Alignment([build_segment(r)], start=(r.start[0], r.start[1], 0.0),
                         heading=r.heading)
        end = a.position(a.length)
        psi = float(a.euler(a.length)[0])
        miss = math.nan if r.end is None else math.hypot(end[0] - r.end[0], end[1] - r.end[1])
        dpsi = (math.nan if r.heading_end is None
                else abs((psi - r.heading_end + math.pi) % (2.0 * math.pi) - math.pi))
        out.append(dict(index=i, source=r.source, kind=r.kind, law=r.law, end_miss=miss,
                        heading_miss=dpsi))
    return out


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
        raise UnitError(f"unknown {dimension} unit {unit!r}")
    key = unit.strip()
    key = UNIT_ALIASES.get(key.lower(), key)
    si = {"length": "m", "angle": "rad", "grade": "ratio", "curvature": "1/m"}[dimension]
    if units.UNITS.get(key, ("",))[0] != dimension:
        known = sorted(n for n, (d, _) in units.UNITS.items() if d == dimension)
        raise UnitError(f"unknown {dimension} unit {unit!r}; expected one of {known}")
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
        raise FormatError(f"{what} is not finite: {value!r}")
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
    raise FormatError(f"unknown cant pivot {pivot!r}; expected 'centre', 'inner', 'left', 'right'")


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
