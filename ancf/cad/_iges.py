"""IGES 5.3 writer: rational B-spline curves (entity 126) and surfaces (entity 128).

File layout (US PRO/IPO-100, *Initial Graphics Exchange Specification 5.3*, 1996, section 2):
80-column ASCII lines; Start (S), Global (G), Directory Entry (D, two lines per entity),
Parameter Data (P) and Terminate (T) sections, each numbered from 1 in columns 74-80.
Entity 126 is specified in 4.23, entity 128 in 4.24, the name property (406 form 15) in
4.98.15. Each curve or surface carries its name twice: the 8-character entity label of its
directory entry (2.2.4.4.18) and, in full, a Name property pointed to from its parameter data.
"""

from __future__ import annotations

import datetime as _dt
import os
from pathlib import Path

import numpy as np

from ancf.cad._common import (CAD_TOL, CadError, CurveData, SurfaceData, atomic_write,
                              curve_records, real_tokens, surface_records, unit)

__all__ = ["write_iges", "iges_text"]

#: IGES version flag of the Global section (parameter 23): 11 = IGES 5.3.
VERSION_FLAG = 11
_DATA_COLS = {"G": 72, "P": 64}
_MAX_SEQ = 9_999_999


def _hollerith(s: str) -> str:
    """An IGES string constant ``nHtext`` (2.2.2.4) of printable ASCII."""
    s = "".join(ch if 32 <= ord(ch) < 127 else "_" for ch in s)
    return f"{len(s)}H{s}"


def _pack(tokens: list[str], width: int) -> list[str]:
    """Pack delimited tokens into lines of at most ``width`` characters, never splitting a
    token except a string longer than a line, which continues on the next lines."""
    if any(len(t) > width for t in tokens):
        split: list[str] = []
        for t in tokens:
            split.extend([t] if len(t) <= width else
                         [t[i:i + width] for i in range(0, len(t), width)])
        tokens = split
    lines: list[str] = []
    cur: list[str] = []
    used = 0
    for t in tokens:  # greedy: string formatting, one pass over the tokens
        if used + len(t) > width and cur:
            lines.append("".join(cur))
            cur, used = [], 0
        cur.append(t)
        used += len(t)
    if cur:
        lines.append("".join(cur))
    return lines


def _entity_tokens(tokens: list[str]) -> list[str]:
    """Append the parameter delimiter ``,`` to every token and the record delimiter ``;`` to
    the last."""
    out = [t + "," for t in tokens]
    out[-1] = tokens[-1] + ";"
    return out


def _closed(a: np.ndarray, b: np.ndarray) -> int:
    return int(np.array_equal(a, b))


def _curve_params(c: CurveData, scale: float, resolution: float) -> list[str]:
    """Parameters of entity 126 (IGES 5.3, 4.23, Table 18)."""
    n = c.points.shape[0]
    pts = c.points * scale
    w = np.ones(n) if c.weights is None else c.weights
    # PROP1 planar: the control polygon lies in a plane (within the model resolution)
    if c.planar_2d or np.all(pts[:, 2] == pts[0, 2]):
        planar, normal = 1, np.array([0.0, 0.0, 1.0])
    else:
        centred = pts - pts.mean(axis=0)
        _, s, vt = np.linalg.svd(centred, full_matrices=False)
        planar = int(s.size == 3 and s[-1] <= resolution)
        normal = vt[-1] if planar else np.zeros(3)
    v0, v1 = c.domain
    head = [126, n - 1, c.degree, planar, _closed(pts[0], pts[-1]),
            int(c.weights is None), 0]
    return ([str(x) for x in head[1:]]
            + real_tokens(c.knots) + real_tokens(w) + real_tokens(pts)
            + real_tokens(np.array([v0, v1])) + real_tokens(normal))


def _surface_params(s: SurfaceData, scale: float) -> list[str]:
    """Parameters of entity 128 (IGES 5.3, 4.24, Table 19); weights and points with the
    first (u) index varying fastest."""
    nu, nv = s.points.shape[:2]
    pts = s.points * scale
    w = np.ones((nu, nv)) if s.weights is None else s.weights
    (u0, u1), (v0, v1) = s.domain
    head = [nu - 1, nv - 1, s.degree_u, s.degree_v, _closed(pts[0], pts[-1]),
            _closed(pts[:, 0], pts[:, -1]), int(s.weights is None), 0, 0]
    return ([str(x) for x in head] + real_tokens(s.knots_u) + real_tokens(s.knots_v)
            + real_tokens(w.T) + real_tokens(pts.transpose(1, 0, 2))
            + real_tokens(np.array([u0, u1, v0, v1])))


def _label(name: str) -> str:
    lab = "".join(ch if 33 <= ord(ch) < 127 else "_" for ch in name)
    return lab[:8]


def _date(now: _dt.datetime) -> str:
    return _hollerith(now.strftime("%Y%m%d.%H%M%S"))


def iges_text(curves: list[CurveData], surfaces: list[SurfaceData], units: str = "m", *,
              file_name: str = "model.igs", product: str = "ancf-rail",
              author: str = "", organization: str = "",
              resolution: float | None = None, now: _dt.datetime | None = None) -> str:
    """The IGES 5.3 file for validated records (see :func:`write_iges`) as one string."""
    u = unit(units)
    res_m = CAD_TOL.resolution if resolution is None else resolution
    if not (np.isfinite(res_m) and res_m > 0):
        raise CadError(f"tolerance {float(res_m)}: expected a positive length in m")
    res = float(f"{res_m * u.scale:.12g}")  # 1e-10 m -> 1e-07 mm, not 1.0000000000000001e-07
    now = now or _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0)
    from ancf import __version__

    # ---------------------------------------------------------------- entities
    # each curve / surface: (type, form, label, params) followed by its 406-15 name
    entities: list[tuple[int, int, str, list[str]]] = []
    for rec, params, etype in ([(c, _curve_params(c, u.scale, res), 126) for c in curves]
                               + [(s, _surface_params(s, u.scale), 128) for s in surfaces]):
        de_name = 2 * (len(entities) + 1) + 1  # DE pointer of the name property to follow
        entities.append((etype, 0, _label(rec.name), params + ["0", "1", str(de_name)]))
        entities.append((406, 15, "", ["1", _hollerith(rec.name)]))
    maxcoord = max([float(np.abs(r.points).max()) * u.scale for r in [*curves, *surfaces]]
                   + [0.0])

    # ---------------------------------------------------------------- sections
    start = [f"ancf-rail {__version__}: B-spline curves and surfaces, units {u.key}"]
    glob = [_hollerith(","), _hollerith(";"), _hollerith(product[:200]),
            _hollerith(file_name[-200:]), _hollerith("ancf-rail"),
            _hollerith(f"ancf-rail {__version__}"), "32", "38", "6", "308", "15",
            _hollerith(product[:200]), "1.0", str(u.iges_flag), _hollerith(u.iges_name),
            "1", real_tokens(np.array([1e-3 * u.scale]))[0], _date(now),
            real_tokens(np.array([res]))[0], real_tokens(np.array([maxcoord]))[0],
            _hollerith(author[:200]), _hollerith(organization[:200]), str(VERSION_FLAG), "0",
            _date(now)]
    g_lines = _pack(_entity_tokens(glob), 72)

    d_lines: list[str] = []
    p_lines: list[str] = []
    for i, (etype, form, label, params) in enumerate(entities):
        de = 2 * i + 1
        chunk = _pack(_entity_tokens([str(etype)] + params), 64)
        p_start = len(p_lines) + 1
        p_lines.extend(f"{line:<64} {de:>7}" for line in chunk)
        status = "00000000"
        d_lines.append(f"{etype:>8}{p_start:>8}{0:>8}{0:>8}{0:>8}{0:>8}{0:>8}{0:>8}{status:>8}")
        d_lines.append(f"{etype:>8}{0:>8}{0:>8}{len(chunk):>8}{form:>8}{'':>8}{'':>8}"
                       f"{label:>8}{0:>8}")

    counts = {"S": len(start), "G": len(g_lines), "D": len(d_lines), "P": len(p_lines)}
    if max(counts.values()) > _MAX_SEQ:
        raise CadError(f"IGES section of {max(counts.values())} lines exceeds the 7-digit "
                       "sequence numbers: write fewer or smaller entities per file")
    out = []
    for letter, lines in (("S", start), ("G", g_lines), ("D", d_lines), ("P", p_lines)):
        out.extend(f"{line:<72}{letter}{k:>7}" for k, line in enumerate(lines, start=1))
    term = "".join(f"{k}{v:>7}" for k, v in counts.items())
    out.append(f"{term:<72}T{1:>7}")
    return "\n".join(out) + "\n"


def write_iges(path: str | os.PathLike, curves: object = (), surfaces: object = (),
               units: str = "m", *, tolerance: float | None = None, product: str | None = None,
               author: str = "", organization: str = "") -> Path:
    """Write B-spline curves and surfaces to an IGES 5.3 file.

    Parameters
    ----------
    path : str or os.PathLike
        Output file (``.igs``/``.iges``), written atomically.
    curves : curve, sequence, (name, curve) pairs or dict name -> curve
        ``scipy.interpolate.BSpline`` (``c`` of shape (n, 3) or (n, 2), clamped knots) or
        :class:`ancf.RationalBSpline`; written as entity 126 (form 0).
    surfaces : surface, sequence, pairs or dict
        Tensor-product surfaces (:class:`ancf.BSplineSurface` or any object with ``knots_u,
        knots_v, degree_u, degree_v, control (nu, nv, 3)``, optional ``weights (nu, nv)``);
        entity 128 (form 0).
    units : {"m", "mm"}
        File length unit: control points (given in m) are scaled, knots are kept.
    tolerance : float, optional
        Model resolution in m (Global parameter 19), default 1e-10 m.
    product, author, organization : str, optional
        Global section strings; ``product`` defaults to the file's stem.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    IGES 5.3 (US PRO/IPO-100, 1996): Global section 2.2.4.3 (units flag 6 = m, 2 = mm,
    version flag 11), entity 126 (4.23) with the full knot vector ``T(-M) .. T(N+M)``, entity
    128 (4.24) with ``u`` varying fastest, each named by a Name property (406 form 15).

    Examples
    --------
    >>> import os, tempfile
    >>> from scipy.interpolate import BSpline
    >>> from ancf.cad import write_iges
    >>> c = BSpline([0, 0, 0, 1, 1, 1], [[0, 0, 0], [1, 1, 0], [2, 0, 1]], 2)
    >>> p = write_iges(os.path.join(tempfile.mkdtemp(), "arc.igs"), {"arc": c}, units="mm")
    >>> lines = p.read_text().splitlines()
    >>> {len(line) for line in lines}, lines[-1][72:]
    ({80}, 'T      1')
    """
    cs, ss = curve_records(curves), surface_records(surfaces)
    if not cs and not ss:
        raise CadError("write_iges: no curves and no surfaces to write")
    p = Path(path)
    text = iges_text(cs, ss, units, file_name=p.name,
                     product=product if product is not None else p.stem, author=author,
                     organization=organization, resolution=tolerance)
    return atomic_write(p, text)
