"""Rail exports read back by independent readers (OpenCascade through gmsh, ezdxf, trimesh)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from track import Alignment, Arc, Cant, Line, RailPair, Spiral
from track.errors import TrackError
from track.export import export_rails, rail_curves


@pytest.fixture(scope="module")
def rails():
    k = 1 / 300.0
    sup = lambda L, a, b: Cant.superelevation(L, a, b, side="right")  # noqa: E731
    al = Alignment([Line(20.0), Spiral(30.0, 0.0, k), Arc(20.0, k)],
                   cant=[sup(20.0, 0, 0), sup(30.0, 0, 0.1), sup(20.0, 0.1, 0.1)])
    return RailPair(al)


def test_curves_follow_the_rails_and_their_continuity(rails):
    curves = rail_curves(rails, element_length=5.0)
    for side in ("left", "right"):
        spl = curves[f"{side}_rail"]
        rail = getattr(rails, side)
        s = np.linspace(0.0, rail.length, 41)
        assert_allclose(spl(s), rail.position(rail.station(s)), rtol=0, atol=5e-6)  # ~h^4
        # interior knots: the cant-ramp ends are kinks of the rail (triple knots)
        _, mult = np.unique(spl.t, return_counts=True)
        assert mult.max(initial=0) <= 4 and 3 in mult[1:-1].tolist()


def test_export_read_by_occ_ezdxf_trimesh(rails, tmp_path):
    gmsh = pytest.importorskip("gmsh")
    ezdxf = pytest.importorskip("ezdxf")
    import trimesh

    files = export_rails(rails, tmp_path, ("iges", "step", "dxf", "stl", "ply"),
                         element_length=10.0, units="mm", surface_step=1.0)
    names = sorted(p.name for p in files)
    assert names == ["left_rail.ply", "left_rail.stl", "rails.dxf", "rails.igs", "rails.stp",
                     "right_rail.ply", "right_rail.stl"]
    ends = np.array([getattr(rails, s).position([0.0, 70.0]) for s in ("left", "right")])
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        for suffix in ("igs", "stp"):
            gmsh.clear()
            gmsh.model.occ.importShapes(str(tmp_path / f"rails.{suffix}"), highestDimOnly=False)
            gmsh.model.occ.synchronize()
            assert len(gmsh.model.getEntities(2)) == 2  # both head surfaces
            pts = []
            for _, t in gmsh.model.getEntities(1):
                lo, hi = gmsh.model.getParametrizationBounds(1, t)
                pts += np.reshape(gmsh.model.getValue(1, t, [lo[0], hi[0]]), (2, 3)).tolist()
            pts = np.array(pts)
            # every rail end point (file in mm) is an end of a curve of the model
            for p in ends.reshape(-1, 3) * 1e3:
                assert np.linalg.norm(pts - p, axis=1).min() < 1e-6
    finally:
        gmsh.finalize()
    doc = ezdxf.readfile(tmp_path / "rails.dxf")
    auditor = doc.audit()
    assert not auditor.has_errors
    assert len(doc.modelspace().query("SPLINE")) == 2
    for side in ("left", "right"):
        mesh = trimesh.load(tmp_path / f"{side}_rail.stl")
        assert mesh.is_winding_consistent
        crown = np.abs(mesh.triangles_center[:, 1] - getattr(rails, side).position(
            mesh.triangles_center[:, 0].clip(0, 70))[:, 1]) < 0.01
        # outward normals: on the crown of either rail they point up
        assert np.mean(mesh.face_normals[crown, 2] > 0.9) > 0.9


def test_bad_export_input(rails, tmp_path):
    with pytest.raises(TrackError, match="'pdf'"):
        export_rails(rails, tmp_path, ("pdf",))
    with pytest.raises(TrackError, match="'inch'"):
        export_rails(rails, tmp_path, ("iges",), units="inch")
    with pytest.raises(TrackError, match="-1"):
        rail_curves(rails, element_length=-1.0)
    with pytest.raises(TrackError, match="RailPair"):
        rail_curves("rails")
    assert not list(tmp_path.iterdir())
