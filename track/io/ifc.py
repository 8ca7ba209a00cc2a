"""IFC 4.3 alignments through ifcopenshell: :func:`read_ifc`, :func:`ifc_records`.

Reads the business logic of ``IfcAlignment`` (IFC 4.3 ADD2, §5.4.3: the design parameters of
``IfcAlignmentHorizontalSegment``, ``IfcAlignmentVerticalSegment`` and
``IfcAlignmentCantSegment``). Supported segment types and checks: ``docs/track_io.md``.
"""

from __future__ import annotations

import math
import os
import re
from typing import Sequence

import numpy as np

from track.errors import FormatError, TrackError, plain
from track.io.records import (
    build_alignment,
    check_tolerance,
    AlignmentRecord,
    CantRecord,
    HorizontalRecord,
    VerticalRecord,
    build_segment,
)

#: IfcAlignmentHorizontalSegmentTypeEnum -> (kind, law)
HORIZONTAL_TYPES: dict[str, tuple[str, str]] = {
    "LINE": ("line", ""),
    "CIRCULARARC": ("arc", ""),
    "CLOTHOID": ("spiral", "clothoid"),
    "CUBIC": ("spiral", "cubic_parabola"),
    "HELMERTCURVE": ("spiral", "helmert"),
    "BLOSSCURVE": ("spiral", "bloss"),
    "COSINECURVE": ("spiral", "cosine"),
    "SINECURVE": ("spiral", "sine"),
    "VIENNESEBEND": ("spiral", "viennese"),
}
#: IfcAlignmentVerticalSegmentTypeEnum -> kind
VERTICAL_TYPES: dict[str, str] = {"CONSTANTGRADIENT": "grade", "PARABOLICARC": "curve"}
#: IfcAlignmentCantSegmentTypeEnum -> cant law
CANT_TYPES: dict[str, str] = {
    "CONSTANTCANT": "constant",
    "LINEARTRANSITION": "linear",
    "BLOSSCURVE": "bloss",
    "COSINECURVE": "cosine",
    "SINECURVE": "sine",
    "HELMERTCURVE": "helmert",
    "VIENNESEBEND": "viennese",
}
LAYOUTS = ("horizontal", "vertical", "cant")
#: default check tolerance (m, rad): IFC files store full doubles, so this allows for the
#: generators' own evaluation (ifcopenshell 0.9 drifts by up to 6.5e-7 m in spirals); a
#: larger ``Precision`` of the file's representation context is used instead.
DEFAULT_TOL = 1e-3


def _iterable(value, what: str) -> list:
    try:
        return list(value)
    except TypeError:
        raise FormatError(f"{what} must be a sequence, got {plain(value)}") from None

__all__ = ["read_ifc", "ifc_records", "open_file", "HORIZONTAL_TYPES", "VERTICAL_TYPES",
           "CANT_TYPES"]


def _ifcopenshell():
    try:
        import ifcopenshell
        import ifcopenshell.api.alignment
        import ifcopenshell.util.unit
    except ImportError as exc:
        raise TrackError(
            "reading IFC needs ifcopenshell: pip install 'ancf-rail[ifc]'"
        ) from exc
    return ifcopenshell


def _src(entity) -> str:
    return f"#{entity.id()}={entity.is_a()}"


def _num(v, what: str, src: str, default=None) -> float:
    if v is None:
        if default is None:
            raise FormatError(f"{src}: {what} is missing")
        return default
    x = float(getattr(v, "wrappedValue", v))
    if not math.isfinite(x):
        raise FormatError(f"{src}: {what} = {plain(x)} is not finite")
    return x


def _angle_scale(f, ios) -> float:
    unit = ios.util.unit.get_project_unit(f, "PLANEANGLEUNIT")
    if unit is None or unit.is_a("IfcSIUnit"):
        return 1.0 if unit is None or unit.Prefix is None else float(
            ios.util.unit.get_prefix_multiplier(unit.Prefix))
    if unit.is_a("IfcConversionBasedUnit"):
        cf = unit.ConversionFactor
        value = float(cf.ValueComponent.wrappedValue)
        inner = cf.UnitComponent
        if inner.is_a("IfcSIUnit") and inner.Name == "RADIAN":
            return value
    raise FormatError(f"{_src(unit)}: plane angle unit not understood")


def _segments(layout, ios, ls: float, length_attr: str, types, what: str):
    """The layout's segments in nest order as ``(design parameters, source, length, type)``,
    zero-length ones skipped; a missing, negative or non-finite length or an unsupported
    ``PredefinedType`` raises :class:`FormatError` naming the entity."""
    for seg in ios.api.alignment.get_layout_segments(layout):
        dp = seg.DesignParameters
        if dp is None:
            raise FormatError(f"{_src(seg)}: no DesignParameters")
        src = f"{_src(dp)} ({dp.PredefinedType})"
        L = _num(getattr(dp, length_attr), length_attr, src) * ls
        if L == 0.0:
            continue
        if L < 0.0:
            raise FormatError(f"{src}: {length_attr} {plain(L)} is negative")
        if dp.PredefinedType not in types:
            raise FormatError(f"{src}: {what} segment type {plain(dp.PredefinedType)} is not supported;"
                              f" supported: {sorted(types)}")
        yield dp, src, L, dp.PredefinedType


def _check_start(dp, src: str, ls: float, cursor: float, tol: float, what: str) -> None:
    """A vertical or cant segment must start where the previous one ended."""
    a = _num(dp.StartDistAlong, "StartDistAlong", src) * ls
    if abs(a - cursor) > tol:
        raise FormatError(f"{src}: StartDistAlong {plain(a)} m, expected {plain(cursor)} m (the {what}"
                          " layout must be contiguous from 0)")


def _horizontal(layout, ls: float, angs: float, ios):
    recs = []
    for dp, src, length, typ in _segments(layout, ios, ls, "SegmentLength", HORIZONTAL_TYPES,
                                          "horizontal"):
        kind, law = HORIZONTAL_TYPES[typ]
        r0 = _num(dp.StartRadiusOfCurvature, "StartRadiusOfCurvature", src) * ls
        r1 = _num(dp.EndRadiusOfCurvature, "EndRadiusOfCurvature", src) * ls
        k0 = 0.0 if r0 == 0.0 else 1.0 / r0
        k1 = 0.0 if r1 == 0.0 else 1.0 / r1
        if kind == "line":
            k0 = k1 = 0.0
        elif kind == "arc":
            if r0 == 0.0 or (r1 != 0.0 and abs(r1 - r0) > 1e-9 * abs(r0)):
                raise FormatError(f"{src}: a circular arc needs equal non-zero radii, got"
                                  f" {plain(r0)}, {plain(r1)}")
            k1 = k0
        pt = dp.StartPoint
        if pt is None:
            raise FormatError(f"{src}: StartPoint is missing")
        coords = getattr(pt, "Coordinates", None)
        if (not pt.is_a("IfcCartesianPoint") or coords is None or len(coords) < 2
                or not all(isinstance(c, (int, float)) and math.isfinite(c) and abs(c) <= 1e12
                           for c in coords[:2])):
            raise FormatError(f"{src}: StartPoint {_src(pt)} is not a 2D point of finite"
                              f" coordinates: {plain(coords)}")
        xy = tuple(float(c) * ls for c in coords[:2])
        heading = _num(dp.StartDirection, "StartDirection", src) * angs
        hcg = dp.GravityCenterLineHeight
        recs.append((HorizontalRecord(kind, length, k0, k1, law, xy, None, heading, None, src),
                     None if hcg is None else float(hcg) * ls))
    return recs


def _vertical(layout, ls: float, length: float, tol: float, ios):
    recs = []
    cursor = 0.0
    z = None
    z0 = 0.0
    for dp, src, L, typ in _segments(layout, ios, ls, "HorizontalLength", VERTICAL_TYPES,
                                     "vertical"):
        _check_start(dp, src, ls, cursor, tol, "vertical")
        zs = _num(dp.StartHeight, "StartHeight", src) * ls
        g0 = _num(dp.StartGradient, "StartGradient", src)
        g1 = _num(dp.EndGradient, "EndGradient", src)
        if z is None:
            z0 = z = zs
        elif abs(zs - z) > tol:
            raise FormatError(f"{src}: StartHeight {plain(zs)} m, but the segments before end at"
                              f" {plain(z)} m (tolerance {tol} m)")
        kind = VERTICAL_TYPES[typ]
        if kind == "grade" and abs(g1 - g0) > 1e-12:
            raise FormatError(f"{src}: CONSTANTGRADIENT with StartGradient {plain(g0)} and"
                              f" EndGradient {plain(g1)}")
        if cursor + L > length + tol:
            L2 = length - cursor
            if L2 <= 1e-9:
                break
            g1 = g0 + (g1 - g0) * L2 / L
            L = L2
        recs.append(VerticalRecord(kind, L, g0, g0 if kind == "grade" else g1, zs, src))
        z += L * (g0 + (g0 if kind == "grade" else g1)) / 2.0
        cursor += L
    return tuple(recs), z0


def _cant(layout, ls: float, length: float, tol: float, ios):
    recs = []
    cursor = 0.0
    for dp, src, L, typ in _segments(layout, ios, ls, "HorizontalLength", CANT_TYPES, "cant"):
        _check_start(dp, src, ls, cursor, tol, "cant")
        ls0 = _num(dp.StartCantLeft, "StartCantLeft", src) * ls
        le0 = _num(dp.EndCantLeft, "EndCantLeft", src, default=ls0 / ls) * ls
        rs0 = _num(dp.StartCantRight, "StartCantRight", src) * ls
        re0 = _num(dp.EndCantRight, "EndCantRight", src, default=rs0 / ls) * ls
        law = CANT_TYPES[typ]
        if law == "constant" and (le0 != ls0 or re0 != rs0):
            raise FormatError(f"{src}: CONSTANTCANT segment with different start and end cant"
                              f" (left {plain(ls0)} -> {plain(le0)}, right {plain(rs0)} -> {plain(re0)} m)")
        if cursor + L > length + tol:
            L2 = length - cursor
            if L2 <= 1e-9:
                break
            if law not in ("linear", "constant"):
                raise FormatError(f"{src}: the {law} cant segment runs past the horizontal"
                                  " layout")
            le0 = ls0 + (le0 - ls0) * L2 / L
            re0 = rs0 + (re0 - rs0) * L2 / L
            L = L2
        recs.append(CantRecord(L, ls0, le0, rs0, re0, law, src))
        cursor += L
    return tuple(recs)


_SCHEMA_4X3 = re.compile(rb"FILE_SCHEMA\s*\(\s*\(\s*'IFC4X3'\s*\)\s*\)", re.IGNORECASE)


_ENTITY = re.compile(rb"^\s*#(\d+)\s*=", re.MULTILINE)
_REFERENCE = re.compile(rb"#(\d+)")
_STRING = re.compile(rb"'(?:[^']|'')*'")


def check_complete(data: bytes, where: str = "IFC file") -> None:
    """Refuse a STEP file (ISO 10303-21) that is cut short or refers to missing entities.

    A file must end with ``END-ISO-10303-21;`` after its ``DATA`` section's ``ENDSEC;``
    (ISO 10303-21 §5), and every ``#id`` it refers to must be defined: a file truncated before
    a referenced cant layout would otherwise be read without it.

    Raises
    ------
    FormatError
        Naming the missing terminator, or the first missing entity and the one referring to it.
    """
    body = data.rstrip()
    if not body.lstrip(b"\xef\xbb\xbf \t\r\n").startswith(b"ISO-10303-21;"):
        head = body[:40].decode("utf-8", "replace")
        raise FormatError(f"{where} is not a readable IFC file: a STEP file starts with"
                          f" ISO-10303-21;, this one with {plain(head)}")
    if not body.endswith(b"END-ISO-10303-21;"):
        tail = body[-60:].decode("utf-8", "replace")
        raise FormatError(f"{where}: the file is truncated (it does not end with"
                          f" END-ISO-10303-21;, it ends with {plain(tail)})")
    data = _STRING.sub(b"''", data)  # text may hold '#' and ';'
    defined = {int(m.group(1)) for m in _ENTITY.finditer(data)}
    for line in data.split(b";"):
        m = _ENTITY.match(line)
        if not m:
            continue
        for ref in _REFERENCE.findall(line[m.end():]):
            if int(ref) not in defined:
                raise FormatError(f"{where}: #{m.group(1).decode()} refers to #{ref.decode()},"
                                  " which the file does not define (a truncated or edited file)")


def open_file(p: str, ios=None):
    """Open an IFC file; a file declaring the schema 'IFC4X3' is read as IFC4X3_ADD2.

    ifcopenshell 0.9 knows IFC4X3_ADD2 but not the bare 'IFC4X3' identifier that some
    generators (e.g. the buildingSMART Railway Room test set) write for the same alignment
    entities.

    Parameters
    ----------
    p : str
        Path of the IFC (STEP) file.
    ios : module, optional
        The ifcopenshell module (imported when not given).

    Returns
    -------
    ifcopenshell.file
    """
    if ios is None:
        ios = _ifcopenshell()
    try:
        with open(p, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise FormatError(f"cannot read {plain(p)}: {exc}") from exc
    check_complete(data, p)
    try:
        return ios.open(p)
    except Exception as exc:  # ifcopenshell raises its own error types
        first = exc
    if _SCHEMA_4X3.search(data):
        fixed = _SCHEMA_4X3.sub(b"FILE_SCHEMA(('IFC4X3_ADD2'))", data, count=1)
        try:
            return ios.file.from_string(fixed.decode("utf-8", errors="strict"))
        except Exception as exc:
            raise FormatError(f"{plain(p)} is not a readable IFC file: {exc}") from exc
    raise FormatError(f"{plain(p)} is not a readable IFC file: {first}") from first


def _blend(law: str, t: float) -> float:
    from track.transitions import blend

    return float(blend(law, t))


def _cant_alpha(cant: tuple[CantRecord, ...], u: float) -> float:
    """(D_R - D_L) at station u from cant records (0 outside)."""
    a = 0.0
    for r in cant:
        if u <= a + r.length + 1e-9:
            t = min(max((u - a) / r.length, 0.0), 1.0)
            f = 0.0 if r.law == "constant" else _blend(r.law, t)
            dl = r.left_start + (r.left_end - r.left_start) * f
            dr = r.right_start + (r.right_end - r.right_start) * f
            return dr - dl
        a += r.length
    return 0.0


def _check_horizontal(recs: list[HorizontalRecord], tol: float) -> None:
    """Compare each segment's stated start with the chain of the segments before it."""
    if len(recs) < 2:
        return
    from track import alignment as al

    first = recs[0]
    a = al.Alignment([build_segment(r) for r in recs], start=(*first.start, 0.0),
                     heading=first.heading)
    u = np.cumsum([0.0] + [r.length for r in recs[:-1]])
    p = a.position(u)
    psi = a.euler(u)[:, 0]
    for i, r in enumerate(recs):
        gap = math.hypot(p[i, 0] - r.start[0], p[i, 1] - r.start[1])
        dpsi = abs((psi[i] - r.heading + math.pi) % (2.0 * math.pi) - math.pi)
        if gap > tol or dpsi > tol:
            raise FormatError(f"{r.source}: StartPoint/StartDirection differ from the end of the"
                              f" segments before by {gap:.3e} m / {dpsi:.3e} rad (tolerance"
                              f" {tol})")


def _precision(f, ls: float) -> float:
    """The largest ``Precision`` (m) of the file's geometric representation contexts, 0 if
    none is stated (IFC 4.3 ``IfcGeometricRepresentationContext.Precision``)."""
    best = 0.0
    for ctx in f.by_type("IfcGeometricRepresentationContext"):
        v = getattr(ctx, "Precision", None)
        if isinstance(v, (int, float)) and math.isfinite(v) and v > 0:
            best = max(best, float(v) * ls)
    return best


def read_records(path_or_file, name=None, *, layouts=LAYOUTS, check_tol=None):
    """Parse the IfcAlignments of an IFC 4.3 file into :class:`~track.io.records.AlignmentRecord`."""
    ios = _ifcopenshell()
    if name is not None and not isinstance(name, str):
        raise FormatError(f"name must be a string or None, got {plain(name)}")
    if isinstance(layouts, (str, bytes)) or not all(isinstance(x, str) for x in
                                                     _iterable(layouts, "layouts")):
        raise FormatError(f"layouts must be a sequence of layout names among {LAYOUTS}, got"
                          f" {plain(layouts)}")
    bad = set(layouts) - set(LAYOUTS)
    if bad or "horizontal" not in layouts:
        raise FormatError(f"layouts must include 'horizontal' and be among {LAYOUTS}, got"
                          f" {plain(layouts)}")
    check_tol = check_tolerance(check_tol)
    if isinstance(path_or_file, (str, os.PathLike)):
        p = os.fspath(path_or_file)
        if not os.path.isfile(p):
            raise FormatError(f"no such IFC file {plain(p)}")
        f = open_file(p, ios)
    elif isinstance(path_or_file, ios.file):
        f = path_or_file
    else:
        raise FormatError(f"expected a path or an ifcopenshell.file, got"
                          f" {type(path_or_file).__name__} {plain(path_or_file)}")
    try:
        ls = float(ios.util.unit.calculate_unit_scale(f))
    except Exception as exc:
        raise FormatError(f"cannot read the length unit: {exc}") from exc
    angs = _angle_scale(f, ios)
    if check_tol is None:
        check_tol = max(DEFAULT_TOL, _precision(f, ls))
    api = ios.api.alignment
    out, names = [], []
    for align in f.by_type("IfcAlignment"):
        aname = align.Name or f"#{align.id()}"
        h = api.get_horizontal_layout(align)
        if h is None:
            continue
        names.append(aname)
        if name is not None and aname != name:
            continue
        hrecs = _horizontal(h, ls, angs, ios)
        if not hrecs:
            raise FormatError(f"{_src(align)} {plain(aname)}: the horizontal layout has no segments")
        horizontal = [r for r, _ in hrecs]
        _check_horizontal(horizontal, check_tol)
        length = float(sum(r.length for r in horizontal))
        vertical, z0 = (), 0.0
        v = api.get_vertical_layout(align) if "vertical" in layouts else None
        if v is not None:
            vertical, z0 = _vertical(v, ls, length, check_tol, ios)
        cant, b = (), 1.5
        c = api.get_cant_layout(align) if "cant" in layouts else None
        if c is not None:
            b = _num(c.RailHeadDistance, "RailHeadDistance", _src(c)) * ls
            cant = _cant(c, ls, length, check_tol, ios)
        u = 0.0
        for r, hcg in hrecs:
            if r.law == "viennese" and hcg:
                da = abs(_cant_alpha(cant, u + r.length) - _cant_alpha(cant, u))
                if da > 0.0:
                    raise FormatError(f"{r.source}: a Viennese bend with GravityCenterLineHeight"
                                      f" {plain(hcg)} m over a cant change has IFC's cant-coupled"
                                      " term, which is not supported")
            u += r.length
        first = horizontal[0]
        try:
            station0 = float(api.get_alignment_start_station(f, align) or 0.0) * ls
        except Exception:  # no or unusual stationing referent: stations from 0
            station0 = 0.0
        out.append(AlignmentRecord(
            name=aname, horizontal=tuple(horizontal), vertical=vertical, cant=cant,
            start=(first.start[0], first.start[1], z0), heading=first.heading,
            rail_head_distance=b, start_station=station0,
            meta={"length_scale": ls, "angle_scale": angs, "entity": align.id()},
        ))
    if not out:
        if name is not None:
            raise FormatError(f"no IfcAlignment named {plain(name)} with a horizontal layout;"
                              f" found {names}")
        raise FormatError("no IfcAlignment with a horizontal layout in the file")
    return out


def ifc_records(
    path_or_file,
    name: str | None = None,
    *,
    layouts: Sequence[str] = ("horizontal", "vertical", "cant"),
    check_tol: float | None = None,
) -> list[AlignmentRecord]:
    """The :class:`AlignmentRecord` of every ``IfcAlignment`` (see :func:`read_ifc`)."""
    return read_records(path_or_file, name, layouts=tuple(layouts), check_tol=check_tol)


def read_ifc(
    path_or_file,
    name: str | None = None,
    *,
    layouts: Sequence[str] = ("horizontal", "vertical", "cant"),
    check_tol: float | None = None,
):
    """Read IFC 4.3 alignments through ifcopenshell (optional extra ``ifc``).

    Parameters
    ----------
    path_or_file : path-like or ifcopenshell.file
    name : str, optional
        ``Name`` of the IfcAlignment to read; without it one alignment gives that Alignment and
        several a list.
    layouts : sequence of {"horizontal", "vertical", "cant"}
        Layouts to read (the horizontal one always); e.g. leave out a faulty cant layout.
    check_tol : float, optional
        Largest mismatch (m, and rad for directions) between a segment's stated start and the
        geometry of the segments before it (every IFC 4.3 segment type has a stated formula,
        so a mismatch is refused). Default: 1 mm, or the file's ``Precision`` if larger.

    Returns
    -------
    track.alignment.Alignment or list of them

    Raises
    ------
    FormatError
        Unsupported or inconsistent segments; the message names the entity (``#id``, type).
        A file cut short (no ``END-ISO-10303-21;``) or referring to an entity it does not
        define (e.g. a cant layout lost by truncation).
    TrackError
        If ifcopenshell is not installed.
    """
    recs = ifc_records(path_or_file, name, layouts=layouts, check_tol=check_tol)
    alignments = [build_alignment(r) for r in recs]
    if name is not None or len(alignments) == 1:
        return alignments[0]
    return alignments
