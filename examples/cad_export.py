"""Rails to CAD: both rails and their 60E1 head surfaces as IGES, STEP, DXF and STL, read back.
============================================================================================

A short curve (tangent, clothoid with a linear cant ramp, arc R 600 m, clothoid, tangent) is
built with :mod:`track`; both rails become exact B-splines of their C2 cubic ANCF meshes
(``RailPair.to_bspline``: knots where the rail is less smooth, at the cant-ramp kinks), the
rail surfaces cubic B-spline surfaces (``RailSurface.to_bspline``). :mod:`ancf.cad` writes

- ``rails.igs`` and ``rails.step``: both rail curves and both rail surfaces, named;
- ``rails.dxf``: the rail curves as SPLINE entities (DXF has no B-spline surfaces; needs ezdxf);
- ``rails.stl``: the tessellated rail surfaces.

Then OpenCascade (through gmsh, if installed) reads the IGES and STEP files back and the
largest distance between its evaluation and the package's own is reported per file, ezdxf
audits the DXF, trimesh reloads the STL.

``python examples/cad_export.py [--out DIR] [--units mm]``; ``main()`` returns the key
numbers (files written, deviations in m).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

import ancf.cad as cad
from track import Alignment, Arc, Cant, Grade, Line, RailPair, RailProfile, Spiral, VerticalCurve
from track.surface import rail_surfaces


def alignment() -> Alignment:
    """Tangent - clothoid - arc (R 600 m, 120 mm cant) - clothoid - tangent on a grade."""
    k = 1.0 / 600.0
    sup = lambda L, h0, h1: Cant.superelevation(L, h0, h1, side="right")  # noqa: E731
    return Alignment(
        [Line(100.0), Spiral(90.0, 0.0, k), Arc(200.0, k), Spiral(90.0, k, 0.0), Line(100.0)],
        [Grade(250.0, 0.005), VerticalCurve(100.0, 0.005, -0.003), Grade(230.0, -0.003)],
        [sup(100.0, 0, 0), sup(90.0, 0, 0.12), sup(200.0, 0.12, 0.12), sup(90.0, 0.12, 0),
         sup(100.0, 0, 0)])


def _occ_deviation(path: Path, curves: dict, surfaces: dict) -> float | None:
    """Largest distance (m) between OpenCascade's reading of ``path`` and the package's
    evaluation: curves at their knots and midpoints, surfaces on a grid; ``None`` without
    gmsh."""
    try:
        import gmsh
    except ImportError:
        print("gmsh is not installed: no OpenCascade read-back (pip install gmsh)")
        return None
    own = not gmsh.isInitialized()  # reuse a session the caller has open
    if own:
        gmsh.initialize(interruptible=False)
        gmsh.option.setNumber("General.Terminal", 0)
    try:
        gmsh.clear()
        gmsh.model.occ.importShapes(str(path), highestDimOnly=False)
        gmsh.model.occ.synchronize()
        worst = 0.0
        edges = [t for _, t in gmsh.model.getEntities(1)]
        for c in curves.values():
            best = np.inf
            for e in edges:
                lo, hi = (float(v[0]) for v in gmsh.model.getParametrizationBounds(1, e))
                x = np.unique(c.t[(c.t >= lo) & (c.t <= hi)])
                x = np.unique(np.r_[x, 0.5 * (x[1:] + x[:-1])])
                got = np.array(gmsh.model.getValue(1, e, x)).reshape(-1, 3) / 1000.0  # mm
                best = min(best, float(np.abs(got - c(x)).max()))
            worst = max(worst, best)
        faces = [t for _, t in gmsh.model.getEntities(2)]
        for s in surfaces.values():
            (u0, u1), (v0, v1) = s.domain
            u, v = np.meshgrid(np.linspace(u0, u1, 41), np.linspace(v0, v1, 9), indexing="ij")
            ref = s(u.ravel(), v.ravel())
            best = np.inf
            for f in faces:
                got = np.array(gmsh.model.getValue(2, f, np.c_[u.ravel(), v.ravel()].ravel()))
                best = min(best, float(np.abs(got.reshape(-1, 3) / 1000.0 - ref).max()))
            worst = max(worst, best)
        return worst
    finally:
        if own:
            gmsh.finalize()
        else:
            gmsh.clear()


def _crown_up(mesh) -> float:
    """Share of the near-horizontal crown faces (normal within 18 deg of vertical, centre
    within 2 mm of the highest face centre in its 1 m slice of x) whose normal points up."""
    c, nz = mesh.triangles_center, mesh.face_normals[:, 2]
    flat = np.abs(nz) > 0.95
    # local top per 1 m of x (the track is on a grade)
    bins = np.floor((c[:, 0] - c[:, 0].min()) / 1.0).astype(int)
    top = np.full(bins.max() + 1, -np.inf)
    np.maximum.at(top, bins, c[:, 2])
    crown = flat & (c[:, 2] > top[bins] - 0.002)
    return float(np.mean(nz[crown] > 0))


def main(out: str | Path | None = None, units: str = "mm", element_length: float = 5.0,
         surfaces: bool = True) -> dict:
    """Write the rails of the example track and read them back (without ``surfaces`` only
    the rail curves, no STL).

    Returns
    -------
    dict
        ``files`` (names written), ``control_points`` (both rail curves), ``iges_deviation``
        and ``step_deviation`` (m, OpenCascade against the package, ``None`` without gmsh),
        ``dxf_audit_errors``, ``stl_faces``, ``stl_winding_consistent``, ``crown_normals_up``
        (share of crown faces whose normal points up, 1.0 when the meshes face outward).
    """
    pair = RailPair(alignment())
    curves = {f"{side}_rail": c for side, c in pair.to_bspline(element_length).items()}
    surfs = ({f"{side}_rail_head": s.to_bspline(element_length)
              for side, s in rail_surfaces(pair, RailProfile.uic60()).items()}
             if surfaces else {})
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory()
        out = tmp.name
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        written = [cad.write(out / "rails.igs", curves, surfs, units=units),
                   cad.write(out / "rails.step", curves, surfs, units=units)]
        res: dict = {"control_points": sum(c.c.shape[0] for c in curves.values())}
        if surfs:
            import trimesh

            # S_u x S_s points out of the left rail and into the right one (track.surface):
            # flip the right rail's triangles so that both meshes have outward normals
            meshes = {n: cad.tessellate(s, per_span=2, flip=n.startswith("right"))
                      for n, s in surfs.items()}
            res["crown_normals_up"] = min(_crown_up(m) for m in meshes.values())
            stl = trimesh.load(cad.write(out / "rails.stl", meshes=meshes, units=units),
                               process=True)
            res["stl_faces"] = len(stl.faces)
            res["stl_winding_consistent"] = bool(stl.is_winding_consistent)
            written.append(out / "rails.stl")
        try:
            import ezdxf

            written.append(cad.write_dxf(out / "rails.dxf", curves, units=units))
            res["dxf_audit_errors"] = len(ezdxf.readfile(written[-1]).audit().errors)
        except ImportError:
            print("ezdxf is not installed: no DXF written (pip install 'ancf-rail[cad]')")
        res["iges_deviation"] = _occ_deviation(written[0], curves, surfs)
        res["step_deviation"] = _occ_deviation(written[1], curves, surfs)
        res["files"] = [p.name for p in written]
    finally:
        if tmp is not None:
            tmp.cleanup()
    return res


def _cli() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--out", default="ancf-rail-cad", help="output folder")
    ap.add_argument("--units", choices=["m", "mm"], default="mm", help="file length unit")
    ap.add_argument("--element", type=float, default=5.0, help="ANCF element length, m")
    ap.add_argument("--no-surfaces", action="store_true",
                    help="rail curves only (no head surfaces, no STL)")
    a = ap.parse_args()
    res = main(a.out, a.units, a.element, surfaces=not a.no_surfaces)
    print(f"wrote {', '.join(res['files'])} to {a.out}/ ({res['control_points']} rail control "
          f"points)")
    for k in ("iges_deviation", "step_deviation"):
        if res[k] is not None:
            print(f"{k.split('_')[0].upper()} read back by OpenCascade: max deviation "
                  f"{res[k]:.2e} m")
    if "dxf_audit_errors" in res:
        print(f"DXF audit errors (ezdxf): {res['dxf_audit_errors']}")
    if "stl_faces" in res:
        print(f"STL: {res['stl_faces']} faces, winding consistent: "
              f"{res['stl_winding_consistent']}, crown normals up: "
              f"{100 * res['crown_normals_up']:.0f} %")


if __name__ == "__main__":
    _cli()
