"""LandXML 1.2 / InfraModel alignments: :func:`read_landxml`, :func:`landxml_records`.

Element and attribute names follow the LandXML 1.2 schema
(http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd: ``CoordGeom``, ``Line``,
``Curve``, ``Spiral``, ``Profile``/``ProfAlign``, ``Cant``/``CantStation``, ``Units``).
Conventions, the spiral laws and what is checked: ``docs/track_io.md``.
"""

from __future__ import annotations

import dataclasses
import math
import os
import xml.etree.ElementTree as ET

import numpy as np

from track.errors import FormatError, SegmentError, UnitError, plain
from track.io.records import (
    anchor_to_file,
    build_alignment,
    check_tolerance,
    AlignmentRecord,
    HorizontalRecord,
    VerticalRecord,
    angle_factor,
    cant_pieces_to_records,
    length_factor,
)
from track.segments import real_number
from track.transitions import canonical_law

__all__ = ["read_landxml", "landxml_records", "SPIRAL_TYPES", "ROTATION_POINTS"]

#: LandXML spiType -> law of :class:`track.alignment.Spiral`.
SPIRAL_TYPES: dict[str, str] = {
    "clothoid": "clothoid",
    "bloss": "bloss",
    "cosine": "cosine",
    "sinusoid": "sine",
    "biquadratic": "helmert",
    "biquadraticparabola": "helmert",
    "cubicparabola": "cubic_parabola",
}

#: LandXML rotationPoint -> pivot of :func:`track.io.records.cant_elevations`.
ROTATION_POINTS: dict[str, str] = {
    "insiderail": "inner",
    "center": "centre",
    "centre": "centre",
    "left": "left",
    "right": "right",
}

#: coarsest rounding assumed for points and lengths (m) and for directions (rad, about
#: 1 mgon) when the tolerances are derived from how the file writes its numbers.
MAX_QUANTUM_LENGTH = 1e-3
MAX_QUANTUM_ANGLE = 2e-5

#: largest magnitude of a coordinate, station, elevation, direction or cant read from a file
#: (lengths and radii excepted: they meet the size limits and the element checks); float64
#: spacing there is 1e-4 m.
MAX_MAGNITUDE = 1e12

#: rail head distance minus gauge (UIC: 1.500 m for 1.435 m gauge).
HEAD_MINUS_GAUGE = 0.065


def _tag(el: ET.Element) -> str:
    return el.tag.rsplit("}", 1)[-1]


def _children(el: ET.Element, tag: str) -> list[ET.Element]:
    return [c for c in el if _tag(c) == tag]


def _child(el: ET.Element, tag: str) -> ET.Element | None:
    found = _children(el, tag)
    return found[0] if found else None


class _Units:
    """The file's ``<Units>``: required (LandXML 1.2 schema), with a ``<Metric>`` or
    ``<Imperial>`` child whose ``linearUnit`` is required; ``angularUnit`` and
    ``directionUnit`` default to radians as in the schema."""

    def __init__(self, root: ET.Element):
        units = _child(root, "Units")
        if units is None:
            raise FormatError("the file has no <Units> (required by LandXML 1.2): lengths and"
                              " angles cannot be read without them; add e.g. <Units><Metric"
                              ' linearUnit="meter" angularUnit="grads" directionUnit="grads"/>'
                              "</Units>")
        sub = _child(units, "Metric")
        if sub is None:
            sub = _child(units, "Imperial")
        if sub is None:
            raise FormatError("<Units> has neither <Metric> nor <Imperial>")
        linear = sub.get("linearUnit")
        if linear is None:
            raise FormatError(f"<Units><{_tag(sub)}> has no linearUnit (required by LandXML 1.2)")
        angular = sub.get("angularUnit", "radians")
        direction = sub.get("directionUnit", "radians")
        try:
            self.length = length_factor(linear)
            self._angle = self._angle_converter(angular)
            self._direction = self._angle_converter(direction)
        except UnitError as exc:
            raise FormatError(f"<Units>: {exc}") from exc
        self.names = (linear, angular, direction)

    @staticmethod
    def _angle_converter(unit: str):
        key = unit.strip().lower()
        if key == "decimal dd.mm.ss":

            def dms(v: float) -> float:
                sign = -1.0 if v < 0 else 1.0
                v = abs(v)
                d = math.floor(v + 1e-12)
                mm = math.floor((v - d) * 100.0 + 1e-9)
                ss = ((v - d) * 100.0 - mm) * 100.0
                return sign * math.radians(d + mm / 60.0 + ss / 3600.0)

            return dms
        f = angle_factor(key)
        return lambda v: v * f

    def angle(self, v: float) -> float:
        return self._angle(v)

    def direction(self, v: float) -> float:
        return self._direction(v)


def _float(el: ET.Element, attr: str, src: str, default=None) -> float | None:
    raw = el.get(attr)
    if raw is None:
        if default is not None:
            return default
        return None
    raw = raw.strip()
    if raw.upper() == "INF" and attr.startswith("radius"):
        return math.inf
    try:
        v = float(raw)
    except ValueError:
        raise FormatError(f"{src}: attribute {attr}={plain(raw)} is not a number") from None
    if math.isnan(v):
        raise FormatError(f"{src}: attribute {attr} is NaN")
    if attr != "length" and not attr.startswith("radius") and not abs(v) <= MAX_MAGNITUDE:
        raise FormatError(f"{src}: attribute {attr}={plain(raw)} is beyond {MAX_MAGNITUDE:g}"
                          " in magnitude")
    return v


def _required(el: ET.Element, attr: str, src: str) -> float:
    v = _float(el, attr, src)
    if v is None:
        raise FormatError(f"{src}: missing attribute {plain(attr)}")
    return v


def _numbers(text: str | None, src: str, what: str) -> list[float]:
    try:
        vals = [float(t) for t in (text or "").split()]
    except ValueError:
        raise FormatError(f"{src}: <{what}> text {plain(text)} is not a list of numbers") from None
    if any(not math.isfinite(v) for v in vals):
        raise FormatError(f"{src}: <{what}> has a non-finite value: {plain(text)}")
    if any(abs(v) > MAX_MAGNITUDE for v in vals):
        raise FormatError(f"{src}: <{what}> has a value beyond {MAX_MAGNITUDE:g} in magnitude:"
                          f" {plain(text)}")
    return vals


def _point(el: ET.Element, tag: str, src: str, scale: float, required=True):
    sub = _child(el, tag)
    if sub is None:
        if required:
            raise FormatError(f"{src}: missing <{tag}>")
        return None
    vals = _numbers(sub.text, src, tag)
    if len(vals) < 2:
        raise FormatError(f"{src}: <{tag}> needs 'northing easting', got {plain(sub.text)}")
    north, east = vals[0] * scale, vals[1] * scale
    return (east, north)


def _heading_of(vec) -> float:
    return math.atan2(vec[1], vec[0])


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class _Parser:
    def __init__(self, units: _Units, direction: str):
        if direction not in ("azimuth", "math"):
            raise FormatError(f"direction must be 'azimuth' or 'math', got {plain(direction)}")
        self.u = units
        self.direction = direction

    def heading(self, el: ET.Element, attr: str, src: str) -> float | None:
        v = _float(el, attr, src)
        if v is None:
            return None
        a = self.u.direction(v)
        return math.pi / 2.0 - a if self.direction == "azimuth" else a

    def rot(self, el: ET.Element, src: str) -> float:
        rot = (el.get("rot") or "").strip().lower()
        if rot not in ("cw", "ccw"):
            raise FormatError(f"{src}: attribute rot={plain(el.get('rot'))}; expected 'cw' or 'ccw'")
        return -1.0 if rot == "cw" else 1.0

    def element(self, el: ET.Element, src: str) -> HorizontalRecord:
        tag = _tag(el)
        ls = self.u.length
        start = _point(el, "Start", src, ls)
        end = _point(el, "End", src, ls)
        length = _float(el, "length", src)
        if tag == "Line":
            chord = (end[0] - start[0], end[1] - start[1])
            if length is None:
                length = math.hypot(*chord)
            else:
                length *= ls
            h = self.heading(el, "dir", src)
            if h is None:
                h = _heading_of(chord)
            return HorizontalRecord("line", length, 0.0, 0.0, "", start, end, h, h, src)
        if tag == "Curve":
            sign = self.rot(el, src)
            radius = _required(el, "radius", src) * ls
            if not 0.0 < radius < math.inf:
                raise FormatError(f"{src}: radius {plain(radius)} must be positive and finite")
            k = sign / radius
            center = _point(el, "Center", src, ls, required=False)
            if center is not None:
                rs = (start[0] - center[0], start[1] - center[1])
                re = (end[0] - center[0], end[1] - center[1])
                h0 = _heading_of(rs) + sign * math.pi / 2.0
                h1 = _heading_of(re) + sign * math.pi / 2.0
            else:
                h0 = self.heading(el, "dirStart", src)
                h1 = self.heading(el, "dirEnd", src)
                if h0 is None:
                    raise FormatError(f"{src}: <Curve> needs <Center> or dirStart")
            if length is None:
                if h1 is None:
                    raise FormatError(f"{src}: <Curve> needs a length or an end direction")
                length = abs(_wrap(h1 - h0)) * radius
            else:
                length *= ls
            return HorizontalRecord("arc", length, k, k, "", start, end, h0, h1, src)
        if tag == "Spiral":
            sign = self.rot(el, src)
            spi = (el.get("spiType") or "clothoid").strip()
            law = SPIRAL_TYPES.get(spi.lower())
            if law is None:
                raise FormatError(
                    f"{src}: spiType {plain(spi)} is not supported; supported: {sorted(SPIRAL_TYPES)}"
                )
            r0 = _required(el, "radiusStart", src)
            r1 = _required(el, "radiusEnd", src)
            if r0 <= 0 or r1 <= 0:
                raise FormatError(f"{src}: radii must be positive or INF, got {plain(r0)}, {plain(r1)}")
            k0 = 0.0 if math.isinf(r0) else sign / (r0 * ls)
            k1 = 0.0 if math.isinf(r1) else sign / (r1 * ls)
            if length is None:
                raise FormatError(f"{src}: missing attribute 'length'")
            length *= ls
            pi = _point(el, "PI", src, ls, required=False)
            h0 = self.heading(el, "dirStart", src)
            h1 = self.heading(el, "dirEnd", src)
            if h0 is None and pi is not None:
                h0 = _heading_of((pi[0] - start[0], pi[1] - start[1]))
            if h1 is None and pi is not None:
                h1 = _heading_of((end[0] - pi[0], end[1] - pi[1]))
            if h0 is None:
                raise FormatError(f"{src}: <Spiral> needs dirStart or <PI>")
            return HorizontalRecord("spiral", length, k0, k1, law, start, end, h0, h1, src)
        raise FormatError(f"{src}: unsupported <CoordGeom> element <{tag}>")


def _profile(align: ET.Element, units: _Units, sta0: float, length: float, aname: str):
    """Vertical records and the start height of an alignment's first <ProfAlign>."""
    prof = _child(align, "Profile")
    if prof is None:
        return (), 0.0
    pa = _child(prof, "ProfAlign")
    if pa is None:
        return (), 0.0
    ls = units.length
    pts = []  # (u, z, kind, params, src)
    for i, el in enumerate(c for c in pa if _tag(c) in ("PVI", "ParaCurve", "UnsymParaCurve",
                                                          "CircCurve")):
        tag = _tag(el)
        src = f"<{tag}> #{i} desc={plain(el.get('desc'))} of <ProfAlign {plain(pa.get('name'))}> ({aname})"
        vals = _numbers(el.text, src, tag)
        if len(vals) < 2:
            raise FormatError(f"{src}: needs 'station elevation', got {plain(el.text)}")
        u, z = vals[0] * ls - sta0, vals[1] * ls
        if tag == "PVI":
            params = ()
        elif tag in ("ParaCurve", "CircCurve"):
            L = _required(el, "length", src) * ls
            if not L > 0:
                raise FormatError(f"{src}: length {plain(L)} must be positive")
            params = (L / 2.0, L / 2.0)
        else:
            params = (_required(el, "lengthIn", src) * ls, _required(el, "lengthOut", src) * ls)
            if not (params[0] > 0 and params[1] > 0):
                raise FormatError(f"{src}: lengthIn/lengthOut {plain(params)} must be positive")
        if pts and not u > pts[-1][0]:
            raise FormatError(
                f"{src}: station {plain(vals[0])} does not increase (previous {plain(pts[-1][0] + sta0)})"
            )
        pts.append((u, z, tag, params, src))
    if len(pts) < 2:
        raise FormatError(f"<ProfAlign {plain(pa.get('name'))}> ({aname}) needs at least two PVIs")
    if pts[0][3] or pts[-1][3]:
        raise FormatError(f"{pts[0][4] if pts[0][3] else pts[-1][4]}: a vertical curve cannot"
                          " sit on the first or last PVI")
    grades = [(b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(pts[:-1], pts[1:])]
    # pieces (u_a, u_b, g_a, g_b, src) covering [u_first, u_last]
    pieces = []
    cursor = pts[0][0]
    for i in range(1, len(pts) - 1):
        u, _, tag, params, src = pts[i]
        if not params:
            continue
        g1, g2 = grades[i - 1], grades[i]
        l_in, l_out = params
        if u - l_in < cursor - 1e-9:
            raise FormatError(f"{src}: the curve starts at station {u - l_in + sta0:.6f}, before"
                              f" the previous element ends ({cursor + sta0:.6f})")
        if u + l_out > pts[i + 1][0] + 1e-9:
            raise FormatError(f"{src}: the curve ends after the next PVI")
        pieces.append((cursor, u - l_in, g1, g1, src))
        if tag == "UnsymParaCurve":
            gm = (g1 * l_in + g2 * l_out) / (l_in + l_out)
            pieces.append((u - l_in, u, g1, gm, src))
            pieces.append((u, u + l_out, gm, g2, src))
        else:
            pieces.append((u - l_in, u + l_out, g1, g2, src))
        cursor = u + l_out
    pieces.append((cursor, pts[-1][0], grades[-1], grades[-1], pts[-1][4]))
    # extend to [0, length] with the end grades
    if pieces[0][0] > 0:
        pieces.insert(0, (0.0, pieces[0][0], grades[0], grades[0], pts[0][4]))
    if pieces[-1][1] < length:
        pieces.append((pieces[-1][1], length, grades[-1], grades[-1], pts[-1][4]))
    # height at u = 0 from the first PVI
    z0 = pts[0][1] - grades[0] * pts[0][0]
    if pts[0][0] < 0:  # the profile starts before the alignment: integrate to u = 0
        z0 = pts[0][1]
        for a, b, ga, gb, _ in pieces:
            if a >= 0:
                break
            bb = min(b, 0.0)
            z0 += (bb - a) * ga + (gb - ga) * (bb - a) ** 2 / (2.0 * (b - a))
    records = []
    z = z0
    for a, b, ga, gb, src in pieces:
        a2, b2 = max(a, 0.0), min(b, length)
        if b2 - a2 <= 1e-9:
            continue
        g_at = lambda x: ga + (gb - ga) * (x - a) / (b - a)  # noqa: E731
        g_s, g_e = g_at(a2), g_at(b2)
        kind = "grade" if ga == gb else "curve"
        records.append(VerticalRecord(kind, b2 - a2, g_s, g_e, z, src))
        z += (b2 - a2) * (g_s + g_e) / 2.0
    return tuple(records), z0


def _cant(align: ET.Element, units: _Units, sta0: float, length: float, aname: str,
          rail_head_distance: float | None):
    cant = _child(align, "Cant")
    if cant is None:
        return (), (rail_head_distance or 1.5)
    csrc = f"<Cant {plain(cant.get('name'))}> ({aname})"
    ls = units.length
    gauge = _float(cant, "gauge", csrc)
    b = rail_head_distance
    if b is None:
        b = gauge * ls + HEAD_MINUS_GAUGE if gauge is not None else 1.5
    rp = (cant.get("rotationPoint") or "center").strip().lower()
    if rp not in ROTATION_POINTS:
        raise FormatError(f"{csrc}: rotationPoint {plain(cant.get('rotationPoint'))}; expected one of"
                          f" insideRail, center, left, right")
    pivot = ROTATION_POINTS[rp]
    stations = []  # (u, c, law_from_here, src)
    for i, el in enumerate(_children(cant, "CantStation")):
        src = f"<CantStation> #{i} station={plain(el.get('station'))} of {csrc}"
        u = _required(el, "station", src) * ls - sta0
        h = _required(el, "appliedCant", src) * ls
        curv = (el.get("curvature") or "").strip().lower()
        if curv not in ("cw", "ccw"):
            if h != 0.0:
                raise FormatError(f"{src}: curvature={plain(el.get('curvature'))}; expected cw/ccw")
            curv = "ccw"
        c = h if curv == "cw" else -h
        tt = el.get("transitionType")
        try:
            law = canonical_law(tt) if tt else "linear"
        except SegmentError as exc:
            raise FormatError(f"{src}: transitionType: {exc}") from exc
        if stations and not u > stations[-1][0]:
            raise FormatError(f"{src}: station does not increase (previous"
                              f" {stations[-1][0] + sta0:.6f})")
        stations.append((u, c, law, src))
    if not stations:
        return (), b
    # pieces (u_a, u_b, c_a, c_b, law, src)
    pieces = []
    if stations[0][0] > 0:
        pieces.append((0.0, stations[0][0], 0.0, 0.0, "constant", stations[0][3]))
    for (ua, ca, law, src), (ub, cb, _, _) in zip(stations[:-1], stations[1:]):
        pieces.append((ua, ub, ca, cb, "constant" if ca == cb else law, src))
    if stations[-1][1] != 0.0 and stations[-1][0] < length:
        pieces.append((stations[-1][0], length, stations[-1][1], stations[-1][1], "constant",
                       stations[-1][3]))
    return cant_pieces_to_records(pieces, pivot, length), b


def _decimals(token: str) -> int | None:
    """Decimal places of a number as written (trailing zeros dropped; exponent counted)."""
    t = token.strip().lower()
    mant, _, exp = t.partition("e")
    try:
        e = int(exp) if exp else 0
        float(mant)
    except ValueError:
        return None
    frac = mant.partition(".")[2].rstrip("0")
    return len(frac) - e


def _quantum(values: list[str]) -> float:
    """10**-d for the most common number of decimals d among ``values`` (1 if none)."""
    counts: dict[int, int] = {}
    for v in values:
        for tok in v.split():
            d = _decimals(tok)
            if d is not None:
                counts[d] = counts.get(d, 0) + 1
    if not counts:
        return 1.0
    d = max(counts, key=lambda k: (counts[k], -k))
    return 10.0 ** (-d)


class _Precision:
    """The file's rounding, from how its numbers are written (the most common number of
    decimals of points, lengths and directions; robust to a few odd values). Radii are design
    values (a stated R = 802 m is exact), so they add nothing."""

    def __init__(self, cg_list: list[ET.Element], units: _Units):
        pts, lens, dirs = [], [], []
        for cg in cg_list:
            for el in cg:
                if not isinstance(el.tag, str):
                    continue
                pts += [c.text or "" for c in el if isinstance(c.tag, str)
                        and _tag(c) in ("Start", "End", "Center", "PI")]
                lens += [el.get("length")] if el.get("length") else []
                dirs += [el.get(a) for a in ("dir", "dirStart", "dirEnd") if el.get(a)]
        ls = units.length
        # a file writing whole metres or degrees is taken to be exact to the caps (a coarser
        # rounding is not plausible for alignment data; hand-written files do this)
        self.xy = min(_quantum(pts) * ls, MAX_QUANTUM_LENGTH)
        self.length = min(_quantum(lens) * ls, MAX_QUANTUM_LENGTH)
        self.direction = min(abs(units.direction(_quantum(dirs))) if dirs else 0.0,
                             MAX_QUANTUM_ANGLE)

    def tolerances(self, rec: HorizontalRecord) -> tuple[float, float]:
        """(position, heading) tolerance of one element: the end point of an element built
        from a rounded start, direction and length, against a rounded end (twice the
        half-quantum bounds); directions implied by rounded points add their angle."""
        L = rec.length
        kmax = max(abs(rec.k_start), abs(rec.k_end))
        pos = 2.0 * math.sqrt(2.0) * self.xy + self.length + L * self.direction
        scale = min(L, 1.0 / kmax) if kmax > 0 else L
        head = 2.0 * self.direction + 2.0 * math.sqrt(2.0) * self.xy / scale
        return pos, head


def read_records(path: str | os.PathLike, name: str | None = None, *, direction="azimuth",
                 rail_head_distance=None, check_tol=None) -> list[AlignmentRecord]:
    """Parse a LandXML file into :class:`~track.io.records.AlignmentRecord` objects (the
    file's statements, with each element's tolerances from the file's precision)."""
    if not isinstance(path, (str, os.PathLike)):
        raise FormatError(f"path must be a file path, got {type(path).__name__} {plain(path)}")
    if name is not None and not isinstance(name, str):
        raise FormatError(f"name must be a string or None, got {plain(name)}")
    if not isinstance(direction, str):
        raise FormatError(f"direction must be 'azimuth' or 'math', got {plain(direction)}")
    check_tol = check_tolerance(check_tol)
    if rail_head_distance is not None:
        rail_head_distance = real_number("rail_head_distance", rail_head_distance,
                                         "read_landxml", FormatError)
        if not (math.isfinite(rail_head_distance) and rail_head_distance > 0):
            raise FormatError(f"rail_head_distance must be > 0 and finite, got"
                              f" {plain(rail_head_distance)}")
    try:
        tree = ET.parse(os.fspath(path))
    except (ET.ParseError, LookupError, ValueError) as exc:  # LookupError: unknown encoding
        raise FormatError(f"{plain(os.fspath(path))} is not well-formed XML: {exc}") from exc
    except OSError as exc:
        raise FormatError(f"cannot read LandXML file {plain(os.fspath(path))}: {exc}") from exc
    root = tree.getroot()
    if _tag(root) != "LandXML":
        raise FormatError(f"{plain(os.fspath(path))}: root element is <{_tag(root)}>, not <LandXML>")
    units = _Units(root)
    parser = _Parser(units, direction)
    precision = _Precision([cg for grp in _children(root, "Alignments")
                            for a in _children(grp, "Alignment")
                            for cg in _children(a, "CoordGeom")], units)
    out = []
    all_names = []
    for group in _children(root, "Alignments"):
        for ai, align in enumerate(_children(group, "Alignment")):
            aname = (align.get("name") or f"#{ai}").strip()
            all_names.append(aname)
            if name is not None and aname != name.strip():
                continue
            asrc = f"<Alignment {plain(aname)}>"
            sta0 = (_float(align, "staStart", asrc) or 0.0) * units.length
            cg = _child(align, "CoordGeom")
            if cg is None:
                raise FormatError(f"{asrc}: no <CoordGeom>")
            horizontal = []
            for i, el in enumerate(cg):
                if not isinstance(el.tag, str):
                    continue
                tag = _tag(el)
                if tag == "Feature":
                    continue
                src = f"<{tag}> #{i} name={plain(el.get('name'))} ({asrc})"
                rec = parser.element(el, src)
                if not (rec.length > 0 and math.isfinite(rec.length)):
                    raise FormatError(f"{src}: length {plain(rec.length)} must be positive")
                tol, htol = precision.tolerances(rec)
                rec = dataclasses.replace(rec, tol=tol, heading_tol=htol)
                if horizontal:
                    prev = horizontal[-1]
                    gap = math.hypot(rec.start[0] - prev.end[0], rec.start[1] - prev.end[1])
                    gap_tol = check_tol if check_tol is not None else 2.0 * math.sqrt(2.0) * (
                        precision.xy)
                    if gap > gap_tol:
                        raise FormatError(f"{src}: <Start> is {gap:.6g} m from the previous"
                                          f" element's <End> (tolerance {gap_tol:.3g} m)")
                horizontal.append(rec)
            if not horizontal:
                raise FormatError(f"{asrc}: <CoordGeom> holds no elements")
            length = float(sum(r.length for r in horizontal))
            vertical, z0 = _profile(align, units, sta0, length, asrc)
            cant, b = _cant(align, units, sta0, length, asrc, rail_head_distance)
            first = horizontal[0]
            out.append(AlignmentRecord(
                name=aname,
                horizontal=tuple(horizontal),
                vertical=vertical,
                cant=cant,
                start=(first.start[0], first.start[1], z0),
                heading=first.heading,
                rail_head_distance=float(b),
                start_station=sta0,
                meta={"units": units.names, "stated_length":
                      (_float(align, "length", asrc) or np.nan) * units.length},
            ))
    if not out:
        if name is not None:
            raise FormatError(f"{plain(os.fspath(path))}: no <Alignment> named {plain(name)};"
                              f" found {all_names}")
        raise FormatError(f"{plain(os.fspath(path))}: no <Alignment> element")
    return out


def landxml_records(
    path: str | os.PathLike,
    name: str | None = None,
    *,
    direction: str = "azimuth",
    rail_head_distance: float | None = None,
    check_tol: float | None = None,
) -> list[AlignmentRecord]:
    """The :class:`AlignmentRecord` of every ``<Alignment>`` in a LandXML file.

    See :func:`read_landxml` for the parameters.
    """
    return read_records(
        path, name, direction=direction, rail_head_distance=rail_head_distance, check_tol=check_tol
    )


def read_landxml(
    path: str | os.PathLike,
    name: str | None = None,
    *,
    direction: str = "azimuth",
    rail_head_distance: float | None = None,
    check_tol: float | None = None,
):
    r"""Read LandXML 1.2 alignments (horizontal, profile, cant), checked against the file.

    Parameters
    ----------
    path : path-like
        A LandXML 1.2 (or InfraModel) file.
    name : str, optional
        Name of the ``<Alignment>`` to read (compared after stripping blanks). Without it a file
        with one alignment gives that Alignment and a file with several a list.
    direction : {"azimuth", "math"}
        How ``dir``/``dirStart``/``dirEnd`` are measured: clockwise from north (InfraModel) or
        counter-clockwise from east.
    rail_head_distance : float, optional
        b (m); default ``gauge + 0.065`` from the ``<Cant>`` element, else 1.5.
    check_tol : float, optional
        One tolerance (m, and rad for directions) for all checks. Default: per element from
        the file's precision (the usual number of decimals of its points, lengths, radii and
        directions): an element built from its stated start and direction may miss its stated
        end by what the rounding of those numbers allows (0.4 to 3.9 mm for the mm-rounded
        geoviite sample), an element's ``<Start>`` the previous ``<End>`` by
        :math:`2\sqrt2` coordinate quanta.

    Returns
    -------
    track.alignment.Alignment or list of them
        Every element passes its stated end point (:func:`track.io.records.anchor_to_file`).

    Raises
    ------
    FormatError
        Malformed file; a line, arc or clothoid that misses its own stated end (or end
        direction); no ``<Units>``; the message names the element (tag, name, index) and the
        miss.
    LimitError
        An element too long to tabulate (:class:`~track.errors.LimitError`).

    Warns
    -----
    MisfitWarning
        A spiral of a law whose formula the file does not state (e.g. ``biquadraticParabola``)
        misses its stated end; it is anchored to the stated points.

    Examples
    --------
    >>> from pathlib import Path
    >>> import warnings
    >>> import track
    >>> path = Path(track.__file__).parents[1] / "tests" / "data" / "testfile_simple.xml"
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     a = read_landxml(path, name="T1")
    >>> round(a.length, 3) > 0
    True
    """
    recs = landxml_records(
        path, name, direction=direction, rail_head_distance=rail_head_distance, check_tol=check_tol
    )
    alignments = [build_alignment(anchor_to_file(r, check_tol)) for r in recs]
    if name is not None or len(alignments) == 1:
        return alignments[0]
    return alignments
