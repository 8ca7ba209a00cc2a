"""Triangle meshes of B-spline surfaces and their export through trimesh (STL, PLY, OBJ, GLB).

A surface is sampled on a grid that contains every distinct knot (so C0 breaks are mesh
edges) and is split into triangles wound so that face normals follow
:math:`S_u \\times S_v` (or the opposite with ``flip=True``). Coincident grid points (a closed
seam, a collapsed pole) are welded, so a closed surface gives a watertight mesh.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import BSpline

from ancf.cad._common import (CAD_TOL, CadError, SurfaceData, atomic_write, surface_records,
                              unit, _named)

__all__ = ["tessellate", "write_mesh", "surface_grid", "MESH_FORMATS"]

#: suffix -> trimesh file type
MESH_FORMATS = {".stl": "stl", ".ply": "ply", ".obj": "obj", ".glb": "glb"}


def _params(t: NDArray, p: int, per_span: int) -> NDArray[np.float64]:
    """``per_span`` intervals in every non-empty knot span, the knots included."""
    u = np.unique(t[p:-p])
    s = np.linspace(0.0, 1.0, per_span + 1)[:-1]
    out = (u[:-1, None] + (u[1:] - u[:-1])[:, None] * s[None, :]).ravel()
    return np.append(out, u[-1])


def _basis(t: NDArray, p: int, x: NDArray):
    """Sparse (m, n) B-spline collocation matrix at ``x`` (inside the domain)."""
    return BSpline.design_matrix(np.clip(x, t[p], t[-p - 1]), t, p)


def surface_grid(s: SurfaceData, u: NDArray, v: NDArray) -> NDArray[np.float64]:
    """Points (mu, mv, 3) of a surface record on the grid ``u x v`` (Piegl & Tiller,
    *The NURBS Book*, eq. 4.15), by two sparse products (cost ~ (mu nv + mu mv) p)."""
    Nu, Nv = _basis(s.knots_u, s.degree_u, u), _basis(s.knots_v, s.degree_v, v)
    nu, nv = s.points.shape[:2]
    w = np.ones((nu, nv)) if s.weights is None else s.weights
    H = np.concatenate([s.points * w[..., None], w[..., None]], axis=-1)  # homogeneous
    A = (Nu @ H.reshape(nu, nv * 4)).reshape(u.size, nv, 4)  # (mu, nv, 4)
    B = (Nv @ A.transpose(1, 0, 2).reshape(nv, u.size * 4)).reshape(v.size, u.size, 4)
    B = B.transpose(1, 0, 2)
    return B[..., :3] / B[..., 3:]


def _tessellate(s: SurfaceData, per_span: int, flip: bool):
    import trimesh

    u = _params(s.knots_u, s.degree_u, per_span)
    v = _params(s.knots_v, s.degree_v, per_span)
    P = surface_grid(s, u, v)
    mu, mv = P.shape[:2]
    idx = np.arange(mu * mv).reshape(mu, mv)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    faces = np.concatenate([np.c_[a, b, c], np.c_[a, c, d]])  # normal along S_u x S_v
    if flip:
        faces = faces[:, ::-1]
    V = P.reshape(-1, 3)
    # weld coincident points (closed seams, poles)
    scale = max(1.0, float(np.abs(V).max()))
    key = np.round(V / (CAD_TOL.weld_rel * scale)).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    faces = first[inverse.reshape(-1)][faces]
    keep = ((faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2])
            & (faces[:, 0] != faces[:, 2]))
    mesh = trimesh.Trimesh(V, faces[keep], process=False)
    mesh.remove_unreferenced_vertices()
    return mesh


def tessellate(surface: object, per_span: int = 8, flip: bool = False):
    """A ``trimesh.Trimesh`` of a B-spline surface.

    Parameters
    ----------
    surface : BSplineSurface-like
        As the ``surfaces`` of :func:`ancf.cad.write_iges` (one surface).
    per_span : int
        Grid intervals per knot span in each direction (every knot is a grid line).
    flip : bool
        Wind faces so that normals point along :math:`-S_u \\times S_v` instead of
        :math:`S_u \\times S_v`.

    Returns
    -------
    trimesh.Trimesh
        Vertices in metres, coincident grid points welded, degenerate triangles dropped.

    Examples
    --------
    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> from ancf.cad import tessellate
    >>> P = np.zeros((2, 2, 3)); P[1, :, 0] = 1.0; P[:, 1, 1] = 1.0
    >>> sq = SimpleNamespace(knots_u=[0, 0, 1, 1], knots_v=[0, 0, 1, 1], degree_u=1,
    ...                      degree_v=1, control=P)
    >>> m = tessellate(sq, per_span=2)
    >>> len(m.faces), round(float(m.area), 12), m.face_normals[0].tolist()
    (8, 1.0, [0.0, 0.0, 1.0])
    """
    (rec,) = surface_records([surface])
    if isinstance(per_span, bool) or int(per_span) != per_span or per_span < 1:
        raise CadError(f"per_span {per_span!r}: expected a positive integer")
    return _tessellate(rec, int(per_span), bool(flip))


def _is_mesh(obj: object) -> bool:
    return hasattr(obj, "vertices") and hasattr(obj, "faces")


def write_mesh(path: str | os.PathLike, meshes: object = (), surfaces: object = (),
               units: str = "m", *, per_span: int = 8, flip: bool = False) -> Path:
    """Write triangle meshes (and tessellated B-spline surfaces) as STL, PLY, OBJ or GLB.

    Parameters
    ----------
    path : str or os.PathLike
        Output file; the suffix picks the format (:data:`MESH_FORMATS`). Written atomically.
    meshes : trimesh.Trimesh, sequence, pairs or dict name -> mesh
        Meshes with vertices in m.
    surfaces : surface, sequence, pairs or dict
        B-spline surfaces, tessellated with :func:`tessellate` (``per_span``, ``flip``).
    units : {"m", "mm"}
        Vertex unit of the file; GLB is metres by definition (glTF 2.0, 3.4) and refuses mm.

    Returns
    -------
    pathlib.Path
        Several items go to one file: GLB and OBJ keep them as named objects, STL and PLY
        hold their union.

    Examples
    --------
    >>> import os, tempfile, trimesh
    >>> from ancf.cad import write_mesh
    >>> p = write_mesh(os.path.join(tempfile.mkdtemp(), "box.stl"),
    ...                {"box": trimesh.creation.box()}, units="mm")
    >>> trimesh.load(p).extents.tolist()
    [1000.0, 1000.0, 1000.0]
    """
    import trimesh

    u = unit(units)
    suffix = Path(path).suffix.lower()
    if suffix not in MESH_FORMATS:
        raise CadError(f"mesh format {suffix!r}: expected one of {sorted(MESH_FORMATS)}")
    if suffix == ".glb" and u.key != "m":
        raise CadError(f"units {units!r}: glTF (GLB) lengths are metres by definition")
    items = [(n, m.copy()) for n, m in _named(meshes, "mesh", _is_mesh)]
    items += [(s.name, _tessellate(s, int(per_span), bool(flip)))
              for s in surface_records(surfaces)]
    if not items:
        raise CadError("write_mesh: no meshes and no surfaces to write")
    for name, m in items:
        if not np.all(np.isfinite(m.vertices)):
            raise CadError(f"mesh {name!r}: vertices contain NaN or inf")
        if u.scale != 1.0:
            m.apply_scale(u.scale)
    if len(items) == 1:
        data = items[0][1].export(file_type=MESH_FORMATS[suffix])
    elif suffix in (".glb", ".obj"):
        scene = trimesh.Scene()
        for name, m in items:
            scene.add_geometry(m, node_name=name, geom_name=name)
        data = scene.export(file_type=MESH_FORMATS[suffix])
    else:
        data = trimesh.util.concatenate([m for _, m in items]).export(
            file_type=MESH_FORMATS[suffix])
    return atomic_write(path, data if isinstance(data, bytes) else data.encode("utf-8"))
