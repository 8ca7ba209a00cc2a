"""Design tables (CSV, TOML or row dicts): :func:`read_design_table`,
:func:`design_table_from_rows`.

The format (columns, units, settings, an example): ``docs/track_io.md``.
"""

from __future__ import annotations

import csv
import io as _io
import math
import os
import re
from typing import Any, Sequence

from track.errors import FormatError, SegmentError, UnitError, plain
from track import units
from track.io.records import (
    build_alignment,
    UNIT_ALIASES,
    AlignmentRecord,
    HorizontalRecord,
    VerticalRecord,
    cant_pieces_to_records,
    curvature_factor,
    degree_of_curve_to_curvature,
    grade_factor,
    length_factor,
)
from track.segments import real_number
from track.transitions import HORIZONTAL_LAWS, canonical_law

__all__ = ["read_design_table", "design_table_from_rows", "COLUMNS"]

#: column -> (kind, default unit)
COLUMNS: dict[str, tuple[str, str]] = {
    "station": ("length", "m"),
    "curvature": ("curvature", "1/m"),
    "radius": ("length", "m"),
    "degree": ("degree", "deg_chord"),
    "superelevation": ("length", "mm"),
    "grade": ("grade", "permille"),
    "transition": ("text", ""),
    "transition_length": ("length", "m"),
    "vertical_curve_length": ("length", "m"),
}
ALIASES = {"cant": "superelevation", "chainage": "station", "law": "transition",
           "spiral_length": "transition_length", "degree_of_curve": "degree"}
SETTINGS = ("name", "start", "heading", "heading_rad", "rail_head_distance", "pivot")
_CUBIC = ("cubic_parabola", "cubicparabola", "cubic")
#: horizontal law -> cant law of the same transition.
CANT_LAW_OF = {"linear": "linear", "cubic_parabola": "linear", "bloss": "bloss",
               "cosine": "cosine", "sine": "sine", "helmert": "helmert", "viennese": "viennese"}
_HEADER = re.compile(r"^\s*([A-Za-z_ ]+?)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")


def _split_header(key: str, where: str) -> tuple[str, str | None]:
    m = _HEADER.match(str(key))
    if not m:
        raise FormatError(f"{where}: cannot read column name {plain(key)} (use name or name[unit])")
    name = m.group(1).strip().lower().replace(" ", "_")
    name = ALIASES.get(name, name)
    if name not in COLUMNS:
        raise FormatError(f"{where}: unknown column {plain(key)}; expected one of {sorted(COLUMNS)}")
    return name, m.group(2)


def _factor(col: str, unit: str, where: str) -> float | str:
    kind = COLUMNS[col][0]
    try:
        if kind == "length":
            return length_factor(unit)
        if kind == "grade":
            return grade_factor(unit)
        if kind == "curvature":
            return curvature_factor(unit)
        if kind == "degree":
            u = unit.strip().lower()
            u = {"chord": "deg_chord", "arc": "deg_arc"}.get(u, u)
            if u not in ("deg_chord", "deg_arc"):
                raise UnitError(f"degree-of-curve unit {plain(unit)}; expected deg_chord or deg_arc")
            return u
    except UnitError as exc:
        raise FormatError(f"{where}, column {plain(col)}: {exc}") from exc
    return 1.0


def _empty(v: Any) -> bool:
    return v is None or (isinstance(v, str) and v.strip() == "")


def _number(v: Any, where: str, col: str) -> float:
    if isinstance(v, bool):
        raise FormatError(f"{where}, column {plain(col)}: {plain(v)} is not a number")
    if isinstance(v, (int, float)):
        x = float(v)
    else:
        text = str(v).strip()
        if text.lower() in ("inf", "+inf", "infinity", "-inf", "-infinity"):
            x = float(text)
        else:
            try:
                x = float(text)
            except ValueError:
                raise FormatError(f"{where}, column {plain(col)}: {plain(v)} is not a number") from None
    if math.isnan(x):
        raise FormatError(f"{where}, column {plain(col)}: NaN")
    return x


def _station(v: Any, factor: float, unit: str, where: str) -> float:
    if isinstance(v, str) and "+" in v.strip()[1:]:
        key = UNIT_ALIASES.get(unit.strip().lower(), unit.strip())
        if key not in ("m", "ft"):
            raise FormatError(f"{where}, column 'station': chainage {plain(v)} needs station unit"
                              " m (km+m) or ft (100-ft stations)")
        try:
            return units.parse_station(v, key)
        except UnitError as exc:
            raise FormatError(f"{where}, column 'station': {exc}") from exc
    x = _number(v, where, "station")
    if not math.isfinite(x):
        raise FormatError(f"{where}, column 'station': {plain(v)} is not finite")
    return x * factor


def _law(v: Any, where: str) -> str:
    if _empty(v):
        return "linear"
    text = str(v).strip().lower().replace("-", "_").replace(" ", "_")
    if text in _CUBIC:
        return "cubic_parabola"
    if text == "spiral":
        return "linear"
    try:
        return canonical_law(text, HORIZONTAL_LAWS)
    except SegmentError as exc:
        raise FormatError(f"{where}, column 'transition': {exc} (or 'cubic_parabola')") from exc


def rows_to_records(rows: Sequence[dict[str, Any]], *, units: dict[str, str], name: str,
                    start: Sequence[float], heading: float, rail_head_distance: float,
                    pivot: str, where=lambda i: f"row {i + 1}") -> AlignmentRecord:
    """Turn design-table rows (dicts) into an :class:`~track.io.records.AlignmentRecord`."""
    if isinstance(rows, (str, bytes, dict)) or not hasattr(rows, "__len__"):
        raise FormatError(f"rows must be a list of dicts, got {type(rows).__name__}"
                          f" {plain(rows)}")
    if not isinstance(name, str):
        raise FormatError(f"name must be a string, got {plain(name)}")
    heading = real_number("heading", heading, "design table", FormatError)
    rail_head_distance = real_number("rail_head_distance", rail_head_distance, "design table",
                                     FormatError)
    if not math.isfinite(heading):
        raise FormatError(f"heading must be finite, got {plain(heading)}")
    if not (math.isfinite(rail_head_distance) and rail_head_distance > 0):
        raise FormatError(f"rail_head_distance must be > 0 and finite, got"
                          f" {plain(rail_head_distance)}")
    if isinstance(start, (str, bytes)) or not hasattr(start, "__len__") or len(start) != 3:
        raise FormatError(f"start must be 3 finite numbers (x, y, z), got {plain(start)}")
    start = tuple(real_number(f"start[{i}]", v, "design table", FormatError)
                  for i, v in enumerate(start))
    if not isinstance(units, dict):
        raise FormatError(f"units must be a dict of column -> unit, got {plain(units)}")
    if not isinstance(pivot, str) or pivot not in ("centre", "center", "inner"):
        raise FormatError(f"pivot must be 'centre' or 'inner', got {plain(pivot)}")
    pivot = "centre" if pivot == "center" else pivot
    if len(rows) < 2:
        raise FormatError(
            f"a design table needs at least two rows (start and end), got {len(rows)}"
        )
    # column units: header units override the units table
    unit_of = {}
    for col, u in (units or {}).items():
        c, hu = _split_header(col, "units")
        unit_of[c] = u if hu is None else hu
    parsed = []
    curvature_cols: set[str] = set()
    for i, row in enumerate(rows):
        w = where(i)
        if not isinstance(row, dict):
            raise FormatError(f"{w}: expected a table of column values, got {plain(row)}")
        vals: dict[str, Any] = {}
        for key, raw in row.items():
            col, hunit = _split_header(key, w)
            unit = hunit if hunit is not None else unit_of.get(col, COLUMNS[col][1])
            if col in vals:
                raise FormatError(f"{w}: column {plain(col)} given twice")
            if _empty(raw):
                continue
            if col in ("curvature", "radius", "degree"):
                curvature_cols.add(col)
            fac = _factor(col, unit, w)
            if col == "station":
                vals[col] = _station(raw, fac, unit, w)
            elif col == "transition":
                vals[col] = _law(raw, w)
            elif col == "radius":
                r = _number(raw, w, col)
                if r == 0:
                    raise FormatError(f"{w}, column 'radius': 0 is not a radius; write 'inf' for"
                                      " a straight")
                vals["k"] = 0.0 if math.isinf(r) else 1.0 / (r * fac)
            elif col == "curvature":
                k = _number(raw, w, col)
                if not math.isfinite(k):
                    raise FormatError(f"{w}, column 'curvature': {plain(raw)} is not finite")
                vals["k"] = k * fac
            elif col == "degree":
                d = _number(raw, w, col)
                try:
                    vals["k"] = degree_of_curve_to_curvature(d, fac[4:])
                except UnitError as exc:
                    raise FormatError(f"{w}, column 'degree': {exc}") from exc
            else:
                x = _number(raw, w, col)
                if not math.isfinite(x):
                    raise FormatError(f"{w}, column {plain(col)}: {plain(raw)} is not finite")
                if col in ("transition_length", "vertical_curve_length") and x < 0:
                    raise FormatError(f"{w}, column {plain(col)}: {plain(raw)} is negative")
                vals[col] = x * fac
        if "station" not in vals:
            raise FormatError(f"{w}, column 'station': missing")
        parsed.append(vals)
    if len(curvature_cols) > 1:
        raise FormatError(f"give one of the columns curvature, radius, degree; got"
                          f" {sorted(curvature_cols)}")
    if not curvature_cols:
        raise FormatError("the table has no curvature, radius or degree values (exactly one of"
                          " these columns is required; write radius 'inf' for a straight)")
    # fill defaults and carry values forward
    k, h, g = 0.0, 0.0, 0.0
    st = []
    for i, vals in enumerate(parsed):
        w = where(i)
        if i > 0 and not vals["station"] > st[-1]["s"]:
            raise FormatError(f"{w}, column 'station': {plain(vals['station'])} m does not increase"
                              f" (previous row {plain(st[-1]['s'])} m)")
        k = vals.get("k", k)
        h = vals.get("superelevation", h)
        g = vals.get("grade", g)
        T = vals.get("transition_length", 0.0)
        V = vals.get("vertical_curve_length", 0.0)
        if i == 0 and (T > 0 or V > 0):
            raise FormatError(f"{w}: the first row gives the start values; its transition_length"
                              " and vertical_curve_length must be 0")
        st.append(dict(s=vals["station"], k=k, h=h, g=g, T=T, V=V,
                       law=vals.get("transition", "linear"), w=w))
    end = st[-1]
    prev = st[-2]
    if (end["T"] > 0 or end["V"] > 0 or end["k"] != prev["k"] or end["h"] != prev["h"]
            or end["g"] != prev["g"]):
        raise FormatError(f"{end['w']}: the last row only marks the end station; its values must"
                          " be empty or repeat the previous row (add a row to change them)")
    s0 = st[0]["s"]
    length = end["s"] - s0
    # signed cant c = D_l - D_r per row: +h in a right-hand curve, -h in a left-hand one
    for i, r in enumerate(st):
        if r["k"] != 0.0:
            # c = -sign(k) h: keeps the sign of h (negative h = adverse cant)
            r["c"] = -math.copysign(1.0, r["k"]) * r["h"]
            continue
        if r["h"] == 0.0:
            r["c"] = 0.0
            continue
        nxt = [q["k"] for q in st[i + 1:-1] if q["k"] != 0.0]
        prv = [q["k"] for q in st[:i] if q["k"] != 0.0]
        ref = nxt[0] if nxt else (prv[-1] if prv else 0.0)
        if ref == 0.0:
            raise FormatError(f"{r['w']}, column 'superelevation': {plain(r['h'])} m on a straight"
                              " with no curve in the table to give its sense")
        r["c"] = -math.copysign(1.0, ref) * r["h"]
    horizontal, cant_pieces = [], []
    for i in range(len(st) - 1):
        r, nxt = st[i], st[i + 1]
        a, b = r["s"] - s0, nxt["s"] - s0
        T = r["T"]
        if i > 0:
            p = st[i - 1]
            if a + T > b + 1e-9:
                raise FormatError(f"{r['w']}, column 'transition_length': {plain(T)} m runs past the"
                                  f" next row's station ({plain(nxt['s'])} m)")
            if T == 0 and r["c"] != p["c"]:
                raise FormatError(f"{r['w']}, column 'superelevation': the cant changes from"
                                  f" {p['c']:+.4f} to {r['c']:+.4f} m with transition_length 0")
            if T > 0:
                src = f"{r['w']} (transition at station {plain(r['s'])} m)"
                if r["k"] != p["k"]:
                    if r["law"] == "cubic_parabola" and p["k"] != 0.0:
                        raise FormatError(f"{r['w']}, column 'transition': a cubic parabola"
                                          " must start from a straight")
                    horizontal.append(HorizontalRecord("spiral", T, p["k"], r["k"], r["law"],
                                                       source=src))
                else:
                    horizontal.append(HorizontalRecord("line" if r["k"] == 0 else "arc", T,
                                                       r["k"], r["k"], source=src))
                law = "constant" if r["c"] == p["c"] else CANT_LAW_OF[r["law"]]
                cant_pieces.append((a, a + T, p["c"], r["c"], law, src))
                a += T
        if b - a > 1e-9:
            src = f"{r['w']} (station {plain(r['s'])} m)"
            horizontal.append(HorizontalRecord("line" if r["k"] == 0 else "arc", b - a,
                                               r["k"], r["k"], source=src))
            cant_pieces.append((a, b, r["c"], r["c"], "constant", src))
    cant = cant_pieces_to_records(cant_pieces, pivot, length)
    if all(c.left_start == c.left_end == c.right_start == c.right_end == 0 for c in cant):
        cant = ()
    # vertical: grade events
    vertical = []
    cursor, grade = 0.0, st[0]["g"]
    z = float(start[2])
    for i in range(1, len(st) - 1):
        r = st[i]
        if r["g"] == grade and r["V"] == 0:
            continue
        a = r["s"] - s0
        if a < cursor - 1e-9:
            raise FormatError(f"{r['w']}, column 'grade': the grade changes at {plain(r['s'])} m,"
                              " inside the previous vertical curve")
        if a - cursor > 1e-9:
            vertical.append(VerticalRecord("grade", a - cursor, grade, grade, z,
                                           f"{r['w']} (grade line before)"))
            z += (a - cursor) * grade
        if r["V"] > 0:
            if a + r["V"] > length + 1e-9:
                raise FormatError(f"{r['w']}, column 'vertical_curve_length': {plain(r['V'])} m runs"
                                  " past the end of the table")
            vertical.append(VerticalRecord("curve", r["V"], grade, r["g"], z,
                                           f"{r['w']} (vertical curve)"))
            z += r["V"] * (grade + r["g"]) / 2.0
            cursor = a + r["V"]
        else:
            cursor = a
        grade = r["g"]
    if length - cursor > 1e-9 and (vertical or grade != 0.0):
        vertical.append(VerticalRecord("grade", length - cursor, grade, grade, z,
                                       f"{end['w']} (last grade line)"))
    start3 = tuple(float(v) for v in start)
    if len(start3) != 3 or not all(math.isfinite(v) for v in start3):
        raise FormatError(f"start must be 3 finite numbers (x, y, z), got {plain(start)}")
    return AlignmentRecord(name=name, horizontal=tuple(horizontal), vertical=tuple(vertical),
                           cant=cant, start=start3, heading=float(heading),
                           rail_head_distance=float(rail_head_distance), start_station=s0)


def _settings(raw: dict[str, Any], where: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, v in raw.items():
        k = key.strip().lower()
        if k not in SETTINGS:
            raise FormatError(f"{where}: unknown setting {plain(key)}; expected one of {list(SETTINGS)}")
        try:
            if k == "start":
                vals = v if isinstance(v, (list, tuple)) else str(v).split(",")
                out["start"] = tuple(float(x) for x in vals)
                if len(out["start"]) != 3:
                    raise ValueError
            elif k == "heading":
                out["heading"] = math.radians(float(v))
            elif k == "heading_rad":
                out["heading"] = float(v)
            elif k == "rail_head_distance":
                out[k] = float(v)
            else:
                out[k] = str(v).strip().strip('"')
        except (TypeError, ValueError):
            raise FormatError(f"{where}: setting {plain(key)} = {plain(v)} cannot be read") from None
    return out


def _read_csv(text: str, where: str):
    settings: dict[str, Any] = {}
    lines = text.splitlines()
    body = []
    header_seen = False
    line_no = []
    for n, line in enumerate(lines, start=1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            if not header_seen and "=" in s:
                key, _, val = s[1:].partition("=")
                settings.update(_settings({key.strip(): val.strip()}, f"{where}, line {n}"))
            continue
        header_seen = True
        body.append(line)
        line_no.append(n)
    reader = list(csv.reader(_io.StringIO("\n".join(body))))
    if not reader:
        raise FormatError(f"{where}: no header row")
    header = [h.strip() for h in reader[0]]
    rows = []
    for cells, n in zip(reader[1:], line_no[1:]):
        if len(cells) > len(header):
            raise FormatError(f"{where}, line {n}: {len(cells)} cells for {len(header)} columns")
        rows.append(dict(zip(header, cells)))
    return settings, rows, line_no


def _document(doc: Any, where: str):
    """Settings, units, rows and the row namer of a TOML-shaped document (a dict)."""
    if not isinstance(doc, dict):
        raise FormatError(f"{where}: expected a table with [alignment], [units], [[row]]")
    unknown = set(doc) - {"alignment", "units", "row"}
    if unknown:
        raise FormatError(f"{where}: unknown top-level keys {sorted(unknown)}; expected"
                          " [alignment], [units], [[row]]")
    settings = _settings(doc.get("alignment", {}), f"{where} [alignment]")
    units = {str(k): str(v) for k, v in doc.get("units", {}).items()}
    rows = doc.get("row", [])
    if not isinstance(rows, list):
        raise FormatError(f"{where}: 'row' must be an array of tables ([[row]])")

    def w(i):
        return f"{where}, [[row]] {i + 1}"

    return settings, units, rows, w


def _options(settings, where, **overrides):
    opts = dict(name=where, start=(0.0, 0.0, 0.0), heading=0.0, rail_head_distance=1.5,
                pivot="centre")
    opts.update(settings)
    for key, val in overrides.items():
        if val is not None:
            opts[key] = val
    return opts


def read_table_records(path, *, name=None, start=None, heading=None, rail_head_distance=None,
                       pivot=None) -> AlignmentRecord:
    """Read a design table (a file, or a TOML-shaped dict) into an
    :class:`~track.io.records.AlignmentRecord`."""
    over = dict(name=name, start=start, heading=heading, rail_head_distance=rail_head_distance,
                pivot=pivot)
    if not isinstance(path, (str, os.PathLike, dict)):
        raise FormatError(f"a design table is a path or a TOML-shaped dict, got"
                          f" {type(path).__name__} {plain(path)}")
    if isinstance(path, dict):
        settings, units, rows, w = _document(path, "design table")
        return rows_to_records(rows, units=units, where=w,
                               **_options(settings, "design table", **over))
    p = os.fspath(path)
    where = os.path.basename(p)
    units: dict[str, str] = {}
    try:
        with open(p, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise FormatError(f"cannot read design table {plain(p)}: {exc}") from exc
    if p.lower().endswith(".toml"):
        import tomllib

        try:
            doc = tomllib.loads(data.decode("utf-8-sig"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise FormatError(f"{where}: not valid TOML: {exc}") from exc
        settings, units, rows, w = _document(doc, where)
    else:
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise FormatError(f"{where}: not UTF-8 text: {exc}") from exc
        settings, rows, line_no = _read_csv(text, where)

        def w(i):
            return f"{where}, row {i + 1} (line {line_no[i + 1]})"
    opts = _options(settings, os.path.splitext(where)[0], **over)
    return rows_to_records(rows, units=units, where=w, **opts)


def read_design_table(
    path: str | os.PathLike | dict,
    *,
    name: str | None = None,
    start: Sequence[float] | None = None,
    heading: float | None = None,
    rail_head_distance: float | None = None,
    pivot: str | None = None,
    records: bool = False,
):
    """Read a CSV or TOML design table (format in ``docs/track_io.md``).

    Parameters
    ----------
    path : path-like or dict
        ``.csv`` (or any other suffix) is read as CSV, ``.toml`` as TOML; a dict is taken as
        an already parsed TOML document (keys ``alignment``, ``units``, ``row``).
    name, start, heading, rail_head_distance, pivot
        Override the table's settings; ``heading`` in radians.
    records : bool
        Return the :class:`AlignmentRecord` instead of the Alignment.

    Returns
    -------
    track.alignment.Alignment or AlignmentRecord

    Raises
    ------
    FormatError
        Malformed table; the message names the row and column.
    """
    rec = read_table_records(
        path,
        name=name,
        start=start,
        heading=heading,
        rail_head_distance=rail_head_distance,
        pivot=pivot,
    )
    return rec if records else build_alignment(rec)


def design_table_from_rows(
    rows: Sequence[dict[str, Any]],
    *,
    units: dict[str, str] | None = None,
    name: str = "design table",
    start: Sequence[float] = (0.0, 0.0, 0.0),
    heading: float = 0.0,
    rail_head_distance: float = 1.5,
    pivot: str = "centre",
    records: bool = False,
):
    """Build an alignment from design-table rows given as dicts.

    Parameters
    ----------
    rows : sequence of dict
        One dict per row with the column names of ``docs/track_io.md`` (``"radius"``,
        ``"station"``, ...; a key may carry its unit, ``"radius[ft]"``). Values are numbers,
        ``"inf"``, chainage strings or ``None``/``""`` (keep the previous value).
    units : dict, optional
        Units per column (``{"station": "ft", "superelevation": "in"}``).
    name, start, heading, rail_head_distance, pivot
        Table-wide settings (``heading`` in radians).
    records : bool
        Return the :class:`AlignmentRecord` instead of the Alignment.

    Returns
    -------
    track.alignment.Alignment or AlignmentRecord

    Examples
    --------
    >>> rows = [dict(station=0, radius="inf", superelevation=0, grade=0),
    ...         dict(station=100, radius=600, superelevation=110, transition="clothoid",
    ...              transition_length=90),
    ...         dict(station=400)]
    >>> design_table_from_rows(rows, records=True).length
    400.0
    """
    rec = rows_to_records(
        rows,
        units=units or {},
        name=name,
        start=start,
        heading=heading,
        rail_head_distance=rail_head_distance,
        pivot=pivot,
    )
    return rec if records else build_alignment(rec)
