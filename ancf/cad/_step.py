"""STEP AP214 writer (ISO 10303-21 exchange structure, schema AUTOMOTIVE_DESIGN).

Geometry (ISO 10303-42): ``B_SPLINE_CURVE_WITH_KNOTS`` and ``B_SPLINE_SURFACE_WITH_KNOTS``
(distinct knots with multiplicities); rational curves and surfaces as complex instances with
``RATIONAL_B_SPLINE_CURVE`` / ``RATIONAL_B_SPLINE_SURFACE`` (partial entities in alphabetical
order, ISO 10303-21, 11.2.5.3). Every item is named (the ``name`` of its
``REPRESENTATION_ITEM``). Curves and surfaces go into one ``GEOMETRIC_SET`` of a
``GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION`` (only curves: a ``GEOMETRIC_CURVE_SET`` of
a ``GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION``) whose context carries the length
unit (``SI_UNIT``, ISO 10303-41) and the model resolution (``UNCERTAINTY_MEASURE_WITH_UNIT``).
"""

from __future__ import annotations

import datetime as _dt
import os
from pathlib import Path

import numpy as np

from ancf.cad._common import (CAD_TOL, CadError, CurveData, SurfaceData, atomic_write,
                              curve_records, real_tokens, surface_records, unit)

__all__ = ["write_step", "step_text"]

SCHEMA = "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }"


def _string(s: str) -> str:
    """An ISO 10303-21 string literal (7.3.3): quotes doubled, backslashes doubled,
    characters outside printable ASCII as ``\\X2\\hhhh\\X0\\``."""
    out = []
    for ch in s:
        o = ord(ch)
        if ch == "'":
            out.append("''")
        elif ch == "\\":
            out.append("\\\\")
        elif 32 <= o < 127:
            out.append(ch)
        elif o <= 0xFFFF:
            out.append(f"\\X2\\{o:04X}\\X0\\")
        else:
            out.append(f"\\X4\\{o:08X}\\X0\\")
    return "'" + "".join(out) + "'"


def _knots(t: np.ndarray) -> tuple[str, str]:
    """(multiplicities, distinct knots) of a full knot vector, as STEP lists."""
    u, m = np.unique(t, return_counts=True)
    return "(" + ",".join(map(str, m.tolist())) + ")", "(" + ",".join(real_tokens(u)) + ")"


def _logical(b: bool) -> str:
    return ".T." if b else ".F."


class _Writer:
    """Numbers instances ``#1, #2, ...`` in order of creation."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def add(self, text: str) -> int:
        self.lines.append(text)
        return len(self.lines)

    def points(self, pts: np.ndarray) -> np.ndarray:
        """CARTESIAN_POINT instances for (n, 3) points; returns their ids (n,)."""
        tok = real_tokens(pts)
        first = len(self.lines) + 1
        self.lines.extend(f"CARTESIAN_POINT('',({a},{b},{c}))"
                          for a, b, c in zip(tok[0::3], tok[1::3], tok[2::3]))
        return np.arange(first, first + pts.shape[0])


def _refs(ids: np.ndarray) -> str:
    return "(" + ",".join(f"#{i}" for i in ids.tolist()) + ")"


def _curve(w: _Writer, c: CurveData, scale: float) -> int:
    pts = c.points * scale
    ids = w.points(pts)
    mult, knots = _knots(c.knots)
    closed = _logical(np.array_equal(pts[0], pts[-1]))
    name = _string(c.name)
    if c.weights is None:
        return w.add(f"B_SPLINE_CURVE_WITH_KNOTS({name},{c.degree},{_refs(ids)},.UNSPECIFIED.,"
                     f"{closed},.F.,{mult},{knots},.UNSPECIFIED.)")
    weights = "(" + ",".join(real_tokens(c.weights)) + ")"
    return w.add(f"(BOUNDED_CURVE()B_SPLINE_CURVE({c.degree},{_refs(ids)},.UNSPECIFIED.,"
                 f"{closed},.F.)B_SPLINE_CURVE_WITH_KNOTS({mult},{knots},.UNSPECIFIED.)CURVE()"
                 f"GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_CURVE({weights})"
                 f"REPRESENTATION_ITEM({name}))")


def _surface(w: _Writer, s: SurfaceData, scale: float) -> int:
    pts = s.points * scale
    nu, nv = pts.shape[:2]
    ids = w.points(pts.reshape(-1, 3)).reshape(nu, nv)
    grid = "(" + ",".join(_refs(row) for row in ids) + ")"
    um, uk = _knots(s.knots_u)
    vm, vk = _knots(s.knots_v)
    uc = _logical(np.array_equal(pts[0], pts[-1]))
    vc = _logical(np.array_equal(pts[:, 0], pts[:, -1]))
    name = _string(s.name)
    if s.weights is None:
        return w.add(f"B_SPLINE_SURFACE_WITH_KNOTS({name},{s.degree_u},{s.degree_v},{grid},"
                     f".UNSPECIFIED.,{uc},{vc},.F.,{um},{vm},{uk},{vk},.UNSPECIFIED.)")
    tok = real_tokens(s.weights)
    weights = "(" + ",".join("(" + ",".join(tok[i * nv:(i + 1) * nv]) + ")"
                             for i in range(nu)) + ")"
    return w.add(f"(BOUNDED_SURFACE()B_SPLINE_SURFACE({s.degree_u},{s.degree_v},{grid},"
                 f".UNSPECIFIED.,{uc},{vc},.F.)B_SPLINE_SURFACE_WITH_KNOTS({um},{vm},{uk},{vk},"
                 f".UNSPECIFIED.)GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_SURFACE("
                 f"{weights})REPRESENTATION_ITEM({name})SURFACE())")


def step_text(curves: list[CurveData], surfaces: list[SurfaceData], units: str = "m", *,
              file_name: str = "model.step", product: str = "ancf-rail", author: str = "",
              organization: str = "", resolution: float | None = None,
              now: _dt.datetime | None = None) -> str:
    """The STEP AP214 file for validated records (see :func:`write_step`) as one string."""
    u = unit(units)
    res_m = CAD_TOL.resolution if resolution is None else resolution
    if not (np.isfinite(res_m) and res_m > 0):
        raise CadError(f"tolerance {float(res_m)}: expected a positive length in m")
    now = now or _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0)
    from ancf import __version__

    w = _Writer()
    app = w.add("APPLICATION_CONTEXT('core data for automotive mechanical design processes')")
    w.add(f"APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,"
          f"#{app})")
    pc = w.add(f"PRODUCT_CONTEXT('',#{app},'mechanical')")
    prod = w.add(f"PRODUCT({_string(product)},{_string(product)},'',(#{pc}))")
    w.add(f"PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{prod}))")
    pdf = w.add(f"PRODUCT_DEFINITION_FORMATION('','',#{prod})")
    pdc = w.add(f"PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')")
    pd = w.add(f"PRODUCT_DEFINITION('design','',#{pdf},#{pdc})")
    pds = w.add(f"PRODUCT_DEFINITION_SHAPE('','',#{pd})")
    length = w.add(f"(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT({u.step_prefix},.METRE.))")
    angle = w.add("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))")
    solid = w.add("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())")
    res = real_tokens(np.array([float(f"{res_m * u.scale:.12g}")]))[0]
    unc = w.add(f"UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({res}),#{length},"
                "'distance_accuracy_value','confusion accuracy')")
    ctx = w.add(f"(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{unc}))"
                f"GLOBAL_UNIT_ASSIGNED_CONTEXT((#{length},#{angle},#{solid}))"
                "REPRESENTATION_CONTEXT('',''))")
    items = [_curve(w, c, u.scale) for c in curves] + [_surface(w, s, u.scale) for s in surfaces]
    refs = "(" + ",".join(f"#{i}" for i in items) + ")"
    if surfaces:
        gset = w.add(f"GEOMETRIC_SET('',{refs})")
        rep = w.add(f"GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION({_string(product)},"
                    f"(#{gset}),#{ctx})")
    else:
        gset = w.add(f"GEOMETRIC_CURVE_SET('',{refs})")
        rep = w.add(f"GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION({_string(product)},"
                    f"(#{gset}),#{ctx})")
    w.add(f"SHAPE_DEFINITION_REPRESENTATION(#{pds},#{rep})")

    stamp = now.strftime("%Y-%m-%dT%H:%M:%S")
    header = [
        "ISO-10303-21;",
        "HEADER;",
        f"FILE_DESCRIPTION(({_string(f'B-spline curves and surfaces, units {u.key}')}),'2;1');",
        f"FILE_NAME({_string(file_name)},'{stamp}',({_string(author)}),"
        f"({_string(organization)}),{_string(f'ancf-rail {__version__}')},'ancf-rail','');",
        f"FILE_SCHEMA(('{SCHEMA}'));",
        "ENDSEC;",
        "DATA;",
    ]
    body = [f"#{i}={line};" for i, line in enumerate(w.lines, start=1)]
    return "\n".join(header + body + ["ENDSEC;", "END-ISO-10303-21;"]) + "\n"


def write_step(path: str | os.PathLike, curves: object = (), surfaces: object = (),
               units: str = "m", *, tolerance: float | None = None, product: str | None = None,
               author: str = "", organization: str = "") -> Path:
    """Write B-spline curves and surfaces to a STEP AP214 file.

    Parameters
    ----------
    path : str or os.PathLike
        Output file (``.step``/``.stp``), written atomically.
    curves, surfaces, units, tolerance, product, author, organization
        As :func:`ancf.cad.write_iges`.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    ISO 10303-21 exchange structure with schema ``AUTOMOTIVE_DESIGN`` (ISO 10303-214);
    entities of ISO 10303-42 (``b_spline_curve_with_knots``, ``b_spline_surface_with_knots``,
    ``rational_b_spline_curve`` / ``_surface`` as complex instances), control points Cartesian,
    the surface control net as a list of ``u`` rows; units per ISO 10303-41
    (``SI_UNIT($, .METRE.)`` or ``SI_UNIT(.MILLI., .METRE.)``).

    Examples
    --------
    >>> import os, tempfile
    >>> from scipy.interpolate import BSpline
    >>> from ancf.cad import write_step
    >>> c = BSpline([0, 0, 0, 1, 1, 1], [[0, 0, 0], [1, 1, 0], [2, 0, 1]], 2)
    >>> p = write_step(os.path.join(tempfile.mkdtemp(), "arc.step"), {"arc": c})
    >>> [l for l in p.read_text().splitlines() if "B_SPLINE" in l][0][4:]
    "B_SPLINE_CURVE_WITH_KNOTS('arc',2,(#15,#16,#17),.UNSPECIFIED.,.F.,.F.,(3,3),(0.0,1.0),.UNSPECIFIED.);"
    """
    cs, ss = curve_records(curves), surface_records(surfaces)
    if not cs and not ss:
        raise CadError("write_step: no curves and no surfaces to write")
    p = Path(path)
    text = step_text(cs, ss, units, file_name=p.name,
                     product=product if product is not None else p.stem, author=author,
                     organization=organization, resolution=tolerance)
    return atomic_write(p, text)
