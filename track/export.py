"""Rail exports: both rails as B-spline curves, their head surfaces as B-spline surfaces, meshes.

The curves are the exact B-splines of the rails' ANCF meshes (:meth:`RailPair.to_bspline`,
knots of the multiplicity the rail's recorded continuity asks for: simple where the rail is C2,
double at C1 joints, triple at kinks); the surfaces are :meth:`RailSurface.to_bspline` (exact
across the profile); the meshes are :meth:`RailSurface.to_trimesh` with outward normals. The
files are written by :mod:`ancf.cad` (IGES 5.3, STEP AP214, DXF) and trimesh (STL, PLY, OBJ,
GLB), each atomically.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

import numpy as np
from scipy.interpolate import BSpline

from ancf import cad
from ancf.bspline_surface import BSplineSurface
from track.errors import TrackError
from track.profiles import RailProfile
from track.rails import RailPair
from track.surface import RailSurface

__all__ = ["CAD_FORMATS", "MESH_FORMATS", "export_rails", "rail_curves", "rail_surface_splines"]

CAD_FORMATS = {"iges": ".igs", "step": ".stp", "dxf": ".dxf"}
MESH_FORMATS = {"stl": ".stl", "ply": ".ply", "obj": ".obj", "glb": ".glb"}


def _pair(rails: object) -> RailPair:
    if not isinstance(rails, RailPair):
        raise TrackError(f"rails must be a track.RailPair, got {type(rails).__name__}")
    return rails


def _length(value: object, what: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.floating,
                                                                      np.integer)):
        raise TrackError(f"{what} {value!r}: expected a length in m")
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise TrackError(f"{what} {v!r} m: expected a finite length > 0")
    return v


def rail_curves(rails: RailPair, element_length: float = 5.0, order: int = 3,
                c2: bool = True) -> dict[str, BSpline]:
    """Both rails as exact B-splines of their ANCF meshes.

    Parameters
    ----------
    rails : RailPair
    element_length : float
        ANCF element length along each rail, m.
    order : {3, 5}
        Cable3 (C2 by constraints with ``c2=True``) or Cable5.
    c2 : bool

    Returns
    -------
    dict
        ``{"left_rail": BSpline, "right_rail": BSpline}``, parameter the rail's arc length.

    Examples
    --------
    >>> from track import Alignment, Arc, Line, RailPair
    >>> curves = rail_curves(RailPair(Alignment([Line(20.0), Arc(30.0, 1 / 300)])), 10.0)
    >>> sorted(curves), curves["left_rail"].k
    (['left_rail', 'right_rail'], 3)
    """
    pair = _pair(rails)
    h = _length(element_length, "element_length")
    splines = pair.to_bspline(h, order=order, c2=c2 and order == 3)
    return {f"{side}_rail": splines[side] for side in ("left", "right")}


def rail_surface_splines(rails: RailPair, profile: RailProfile,
                         element_length: float = 5.0) -> dict[str, BSplineSurface]:
    """The rail head surfaces of both rails as B-spline surfaces.

    Parameters
    ----------
    rails : RailPair
    profile : RailProfile
        In the profile frame (``y`` to the field side), inclination included.
    element_length : float
        Node spacing along the rails, m.

    Returns
    -------
    dict
        ``{"left_rail_surface": BSplineSurface, "right_rail_surface": BSplineSurface}``.
    """
    pair = _pair(rails)
    h = _length(element_length, "element_length")
    return {f"{side}_rail_surface": RailSurface(getattr(pair, side), profile).to_bspline(h)
            for side in ("left", "right")}


def export_rails(rails: RailPair, out_dir: str | os.PathLike, formats: Iterable[str] = (
                 "iges", "step", "dxf", "stl"), profile: RailProfile | None = None,
                 element_length: float = 5.0, units: str = "m", surface_step: float = 2.0,
                 order: int = 3, c2: bool = True, stem: str = "rails",
                 curves: dict[str, BSpline] | None = None) -> list[Path]:
    """Write both rails of a track in the given formats.

    Parameters
    ----------
    rails : RailPair
    out_dir : path-like
        Output folder (created).
    formats : iterable of {"iges", "step", "dxf", "stl", "ply", "obj", "glb"}
        IGES and STEP hold both rail curves and both head surfaces, DXF the curves, the mesh
        formats one file per rail (``left_rail.stl``, ...).
    profile : RailProfile, optional
        Default 60E1 inclined 1:40.
    element_length : float
        ANCF element length of the curves and node spacing of the surfaces, m.
    units : {"m", "mm"}
        Units of the CAD files (meshes are written in m; GLB is m by definition).
    surface_step : float
        Station spacing of the surface meshes, m.
    order, c2
        The ANCF element of the curves (:func:`rail_curves`).
    stem : str
        File name stem of the CAD files.
    curves : dict, optional
        The rail curves when already built (:func:`rail_curves`), ``{"left_rail": BSpline,
        "right_rail": BSpline}``; built from ``element_length``, ``order``, ``c2`` otherwise.

    Returns
    -------
    list of Path
        The files written.
    """
    pair = _pair(rails)
    fmts = [str(f).lower() for f in formats]
    for f in fmts:
        if f not in CAD_FORMATS and f not in MESH_FORMATS:
            raise TrackError(f"export format {f!r}: expected some of "
                             f"{sorted(CAD_FORMATS) + sorted(MESH_FORMATS)}")
    if units not in ("m", "mm"):
        raise TrackError(f"units {units!r}: expected 'm' or 'mm'")
    step = _length(surface_step, "surface_step")
    prof = RailProfile.uic60(inclination="1:40") if profile is None else profile
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    cad_fmts = [f for f in fmts if f in CAD_FORMATS]
    if cad_fmts:
        if curves is None:
            curves = rail_curves(pair, element_length, order, c2)
        surfaces = (rail_surface_splines(pair, prof, element_length)
                    if {"iges", "step"} & set(cad_fmts) else {})
        for f in cad_fmts:
            path = out / f"{stem}{CAD_FORMATS[f]}"
            if f == "iges":
                written.append(cad.write_iges(path, curves=curves, surfaces=surfaces,
                                              units=units))
            elif f == "step":
                written.append(cad.write_step(path, curves=curves, surfaces=surfaces,
                                              units=units))
            else:
                written.append(cad.write_dxf(path, curves, units=units))
    mesh_fmts = [f for f in fmts if f in MESH_FORMATS]
    if mesh_fmts:
        al = pair.alignment
        n = max(2, int(np.ceil(al.length / step)) + 1)
        us = np.linspace(0.0, al.length, n)
        for side in ("left", "right"):
            tm = RailSurface(getattr(pair, side), prof).to_trimesh(us)
            for f in mesh_fmts:
                written.append(cad.write_mesh(out / f"{side}_rail{MESH_FORMATS[f]}", meshes=tm))
    return [Path(p) for p in written]
