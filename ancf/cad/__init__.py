"""CAD exchange: B-spline curves and surfaces to IGES, STEP and DXF; triangle meshes.

Inputs (SI, metres):

- curves: ``scipy.interpolate.BSpline`` with ``c`` of shape (n, 3) or (n, 2), clamped knots,
  degree 1..25, or :class:`ancf.RationalBSpline`;
- surfaces: tensor-product B-spline surfaces, any object with ``knots_u, knots_v, degree_u,
  degree_v, control (nu, nv, 3)`` and optional ``weights (nu, nv)`` (``BSplineSurface``);
- either given as one object, a sequence of objects or ``(name, object)`` pairs, or a dict
  ``name -> object``; unnamed items are called ``curve1, curve2, ...``.

Units: ``units="m"`` or ``"mm"`` scales the control points (never the knots) and states the
unit in the file. Every file is written atomically (a temporary file beside the target, then
``os.replace``): a failure leaves the target as it was. Bad input raises :class:`CadError`
(an :class:`ancf.AncfError`) naming the value.

Writers
-------
write_iges  -- IGES 5.3, entities 126 (curves) and 128 (surfaces), named (406 form 15)
write_step  -- STEP AP214, B_SPLINE_CURVE/SURFACE_WITH_KNOTS, rational complex instances
write_dxf   -- DXF SPLINE entities through ezdxf (optional dependency, curves only)
write_mesh  -- STL, PLY, OBJ, GLB through trimesh (meshes and tessellated surfaces)
write       -- any of the above, chosen by the file suffix (:data:`WRITERS`)

Meshes
------
tessellate  -- trimesh.Trimesh of a B-spline surface, welded seams, consistent winding

Errors
------
CadError
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ancf.cad._common import CAD_TOL, CadError, CadTolerances
from ancf.cad._dxf import write_dxf
from ancf.cad._iges import write_iges
from ancf.cad._mesh import MESH_FORMATS, tessellate, write_mesh
from ancf.cad._step import write_step

__all__ = ["write_iges", "write_step", "write_dxf", "write_mesh", "write", "tessellate",
           "WRITERS", "Writer", "CadError", "CadTolerances", "CAD_TOL"]


@dataclass(frozen=True)
class Writer:
    """A registered file format: its name, writer function and what it can hold."""

    name: str
    function: Callable[..., Path]
    curves: bool
    surfaces: bool
    meshes: bool = False


_IGES = Writer("IGES 5.3", write_iges, curves=True, surfaces=True)
_STEP = Writer("STEP AP214", write_step, curves=True, surfaces=True)
_DXF = Writer("DXF", write_dxf, curves=True, surfaces=False)

#: file suffix (lower case) -> :class:`Writer`
WRITERS: dict[str, Writer] = {
    ".igs": _IGES, ".iges": _IGES, ".stp": _STEP, ".step": _STEP, ".dxf": _DXF,
    **{s: Writer(f"mesh ({t.upper()})", write_mesh, curves=False, surfaces=True, meshes=True)
       for s, t in MESH_FORMATS.items()},
}


def write(path: str | os.PathLike, curves: object = (), surfaces: object = (),
          meshes: object = (), units: str = "m", **options) -> Path:
    """Write curves, surfaces or meshes to ``path`` in the format of its suffix.

    Parameters
    ----------
    path : str or os.PathLike
        Suffix one of :data:`WRITERS` (``.igs .iges .stp .step .dxf .stl .ply .obj .glb``).
    curves, surfaces, meshes
        As the format's writer takes them; what a format cannot hold (surfaces in DXF,
        curves in a mesh file) raises :class:`CadError`.
    units : {"m", "mm"}
    **options
        Passed on to the writer (``tolerance``, ``product``, ``per_span``, ...).

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import os, tempfile
    >>> from scipy.interpolate import BSpline
    >>> from ancf.cad import write
    >>> c = BSpline([0, 0, 1, 1], [[0, 0, 0], [1, 0, 0]], 1)
    >>> write(os.path.join(tempfile.mkdtemp(), "line.STEP"), [c]).suffix
    '.STEP'
    """
    suffix = Path(path).suffix.lower()
    if suffix not in WRITERS:
        raise CadError(f"file suffix {suffix!r} of {str(path)!r}: expected one of "
                       f"{sorted(WRITERS)}")
    w = WRITERS[suffix]
    given = {"curves": curves, "surfaces": surfaces, "meshes": meshes}
    for kind, value in given.items():
        if not getattr(w, kind) and value is not None and not _empty(value):
            raise CadError(f"{w.name} files ({suffix}) cannot hold {kind}")
    if w.meshes:
        return w.function(path, meshes, surfaces, units, **options)
    if w.surfaces:
        return w.function(path, curves, surfaces, units, **options)
    return w.function(path, curves, units, **options)


def _empty(value: object) -> bool:
    try:
        return len(value) == 0  # type: ignore[arg-type]
    except TypeError:
        return False
