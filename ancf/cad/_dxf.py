"""DXF writer: B-spline curves as SPLINE entities, through ezdxf (optional dependency).

DXF reference (Autodesk, *DXF Reference*, SPLINE group codes): flag 70 bit 4 rational, 71
degree, 40 the full knot vector, 41 the weights, 10/20/30 the Cartesian control points; header
``$INSUNITS`` 6 = m, 4 = mm. DXF has no B-spline surface entity, so only curves are written.
Each curve goes on a layer named after it (characters DXF forbids in layer names replaced by
``_``); the file is DXF R2013 (AC1027).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ancf.cad._common import CadError, atomic_path, curve_records, unit

__all__ = ["write_dxf"]

_LAYER_BAD = re.compile(r'[<>/\\":;?*|=`\x00-\x1f]')


def _ezdxf():
    try:
        import ezdxf
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("ancf.cad.write_dxf needs the optional package ezdxf: "
                          "pip install 'ancf-rail[cad]' (or pip install ezdxf)") from exc
    return ezdxf


def _layer(name: str, used: set[str]) -> str:
    base = _LAYER_BAD.sub("_", name).strip() or "curve"
    lay, k = base, 1
    while lay.upper() in used:  # layer names are case-insensitive
        k += 1
        lay = f"{base}_{k}"
    used.add(lay.upper())
    return lay


def write_dxf(path: str | os.PathLike, curves: object, units: str = "m") -> Path:
    """Write B-spline curves to a DXF file as SPLINE entities (needs ``ezdxf``).

    Parameters
    ----------
    path : str or os.PathLike
        Output file (``.dxf``), written atomically.
    curves : curve, sequence, (name, curve) pairs or dict name -> curve
        As :func:`ancf.cad.write_iges`; 2D curves get ``z = 0``.
    units : {"m", "mm"}
        Control points scaled to the unit (knots kept), stated in ``$INSUNITS``.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ImportError
        ezdxf is not installed.
    CadError
        Bad curves, units or path.

    Examples
    --------
    >>> import os, tempfile
    >>> import ezdxf
    >>> from scipy.interpolate import BSpline
    >>> from ancf.cad import write_dxf
    >>> c = BSpline([0, 0, 0, 1, 1, 1], [[0, 0, 0], [1, 1, 0], [2, 0, 1]], 2)
    >>> p = write_dxf(os.path.join(tempfile.mkdtemp(), "arc.dxf"), {"arc": c}, units="mm")
    >>> s = ezdxf.readfile(p).modelspace().query("SPLINE")[0]
    >>> s.dxf.layer, s.dxf.degree, s.control_points[1].tolist()
    ('arc', 2, [1000.0, 1000.0, 0.0])
    """
    u = unit(units)
    cs = curve_records(curves)
    if not cs:
        raise CadError("write_dxf: no curves to write")
    ezdxf = _ezdxf()
    doc = ezdxf.new("R2013", setup=False)
    doc.header["$INSUNITS"] = u.dxf_insunits
    doc.header["$MEASUREMENT"] = 1  # metric
    msp = doc.modelspace()
    used: set[str] = {"0"}
    for c in cs:
        layer = _layer(c.name, used)
        doc.layers.add(layer)
        pts = (c.points * u.scale).tolist()
        knots = c.knots.tolist()
        attribs = {"layer": layer}
        if c.weights is None:
            e = msp.add_open_spline(pts, degree=c.degree, knots=knots, dxfattribs=attribs)
        else:
            e = msp.add_rational_spline(pts, c.weights.tolist(), degree=c.degree, knots=knots,
                                        dxfattribs=attribs)
        if c.planar_2d:
            e.dxf.flags = e.dxf.flags | 8  # planar, normal +Z
    with atomic_path(path) as tmp:
        doc.saveas(tmp)
    return Path(path)
