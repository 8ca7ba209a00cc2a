"""ancf.cad: IGES, STEP, DXF and mesh files checked by independent readers.

- OpenCascade (through gmsh) imports every IGES and STEP file: number of faces and edges,
  parameter ranges and points against scipy evaluation at 1e-9 relative (gmsh works in mm:
  every file, in m or mm, is read back in mm);
- the project's own IGES structure checker (``iges_check``), which is shown to fail on broken
  files;
- ezdxf reads and audits the DXF, control points, knots and weights round-trip, and its own
  NURBS evaluator agrees with scipy;
- trimesh reloads STL/PLY/OBJ/GLB meshes: watertight where closed, consistent winding,
  outward normals.
Analytic references too: rational quadratic circle arcs lie on their circle.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.interpolate import BSpline

import ancf
import ancf.cad as cad
from ancf.cad import CadError
from tests.ancf import iges_check

S2 = np.sqrt(0.5)


# ------------------------------------------------------------------------ geometry
@dataclass(frozen=True)
class Surf:
    """A duck-typed tensor-product surface (attributes as ancf.BSplineSurface)."""

    knots_u: np.ndarray
    knots_v: np.ndarray
    degree_u: int
    degree_v: int
    control: np.ndarray
    weights: np.ndarray | None = None


def _curves():
    rng = np.random.default_rng(14)
    t = np.array([0, 0, 0, 0, 0.4, 1, 1, 1, 1.0])
    P = np.array([[0, 0, 0], [1, 2, 0.5], [2, -1, 1], [3, 1, 0.2], [4, 0, 0]], float)
    w = np.array([1, 0.8, 1.3, 0.9, 1])
    tq = np.r_[[2.0] * 6, 3.0, 3.5, 3.5, [7.0] * 6]  # quintic, range [2, 7], double knot
    arc = ancf.RationalBSpline.from_points(  # quarter circle, radius 2, centre (1, 1, 0.5)
        [0, 0, 0, 1, 1, 1], [[3, 1, 0.5], [3, 3, 0.5], [1, 3, 0.5]], [1, S2, 1], 2)
    helix = ancf.fit(lambda x, nu=0: _helix(x, nu), np.linspace(0, 6, 7))
    return {
        "cubic": BSpline(t, P, 3),
        "rational_cubic": ancf.RationalBSpline.from_points(t, P + [0, 0, 1], w, 3),
        "quintic_with_a_long_name": BSpline(tq, rng.normal(size=(9, 3)), 5),
        "polyline": BSpline([0, 0, 1, 2.5, 4, 4], [[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]], 1),
        "planar_2d": BSpline([0, 0, 0, 0.5, 1, 1, 1], [[0, 0], [1, 1], [2, 0], [3, 1]], 2),
        "arc": arc,
        "helix_ancf": ancf.to_bspline(helix),
    }


def _helix(x, nu=0):
    x = np.asarray(x, dtype=float)
    R, c = 3.0, 0.4
    a = x / np.hypot(R, c)
    k = 1 / np.hypot(R, c)
    d = [(R * np.cos(a), R * np.sin(a), c * a),
         (-R * k * np.sin(a), R * k * np.cos(a), c * k + 0 * a),
         (-R * k**2 * np.cos(a), -R * k**2 * np.sin(a), 0 * a),
         (R * k**3 * np.sin(a), -R * k**3 * np.cos(a), 0 * a)][nu]
    return np.stack(d, axis=-1)


def _surfaces():
    # the package's own surface class where it exists; the other surfaces stay duck-typed
    _Surface = getattr(ancf, "BSplineSurface", Surf)
    rng = np.random.default_rng(41)
    tu = np.array([0, 0, 0, 0, 0.4, 1, 1, 1, 1.0])
    tv = np.array([0, 0, 0, 0, 2, 2, 2, 2.0])  # v in [0, 2]: catches parameter rescaling
    C = np.zeros((5, 4, 3))
    C[..., 0] = np.arange(5)[:, None]
    C[..., 1] = np.arange(4)[None, :]
    C[..., 2] = 0.3 * rng.normal(size=(5, 4))
    # polynomial, degrees (2, 3), u in [10, 25] with a double knot, v with an interior knot
    tu2 = np.r_[[10.0] * 3, 14.0, 18.0, 18.0, [25.0] * 3]
    tv2 = np.r_[[-1.0] * 4, 0.5, [3.0] * 4]
    D = np.zeros((6, 5, 3))
    D[..., 0] = np.linspace(0, 15, 6)[:, None]
    D[..., 1] = np.linspace(-2, 2, 5)[None, :]
    D[..., 2] = 5 + 0.5 * rng.normal(size=(6, 5))
    # quarter cylinder (radius 1.5, axis z, height 2): rational quadratic x linear
    ring = np.array([[1.5, 0, 0], [1.5, 1.5, 0], [0, 1.5, 0]])
    cyl = np.stack([ring, ring + [0, 0, 2]], axis=1)
    return {
        "rational_bicubic": Surf(tu, tv, 3, 3, C, rng.uniform(0.5, 1.5, (5, 4))),
        "polynomial_2x3": _Surface(tu2, tv2, 2, 3, D),
        "quarter_cylinder": Surf(np.r_[0, 0, 0, 1, 1, 1.0], np.r_[0, 0, 1, 1.0], 2, 1, cyl,
                                 np.array([[1, 1], [S2, S2], [1, 1]])),
    }


CURVES = _curves()
SURFACES = _surfaces()


def ref_curve(c, x):
    """scipy evaluation of a curve (rational via homogeneous coordinates), 3D."""
    x = np.asarray(x, dtype=float)
    if isinstance(c, ancf.RationalBSpline):
        out = c.spline(x) / BSpline(c.spline.t, c.weights, c.spline.k)(x)[:, None]
    else:
        out = c(x)
    return np.column_stack([out, np.zeros(len(x))]) if out.shape[1] == 2 else out


def ref_surface(s, u, v):
    """Pointwise evaluation with scipy design matrices (Piegl & Tiller eq. 4.15)."""
    Nu = BSpline.design_matrix(u, s.knots_u, s.degree_u).toarray()
    Nv = BSpline.design_matrix(v, s.knots_v, s.degree_v).toarray()
    w = np.ones(s.control.shape[:2]) if s.weights is None else s.weights
    num = np.einsum("mi,mj,ijk->mk", Nu, Nv, s.control * w[..., None])
    return num / np.einsum("mi,mj,ij->m", Nu, Nv, w)[:, None]


def curve_params(c):
    spl = c.spline if isinstance(c, ancf.RationalBSpline) else c
    t, k = spl.t, spl.k
    a, b = t[k], t[-k - 1]
    return np.unique(np.r_[np.linspace(a, b, 9), t[k:-k]])


def surface_params(s, rng, n=20):
    (a, b), (c, d) = ((s.knots_u[s.degree_u], s.knots_u[-s.degree_u - 1]),
                      (s.knots_v[s.degree_v], s.knots_v[-s.degree_v - 1]))
    u = np.r_[a, a, b, b, rng.uniform(a, b, n)]
    v = np.r_[c, d, c, d, rng.uniform(c, d, n)]
    return u, v


def size(pts):
    return float(np.ptp(pts, axis=0).max())


@pytest.fixture
def rng():
    return np.random.default_rng(20261217)


# ------------------------------------------------------------------------ OpenCascade (gmsh)
@pytest.fixture(scope="module")
def occ():
    gmsh = pytest.importorskip("gmsh")
    gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    yield gmsh
    gmsh.finalize()


def read_occ(gmsh, path):
    """Import with OpenCascade; returns (faces, edges, free edges), lengths in mm."""
    gmsh.clear()
    gmsh.model.occ.importShapes(str(path), highestDimOnly=False)
    gmsh.model.occ.synchronize()
    faces = [t for _, t in gmsh.model.getEntities(2)]
    edges = [t for _, t in gmsh.model.getEntities(1)]
    bound = {abs(t) for _, t in gmsh.model.getBoundary([(2, f) for f in faces], combined=False,
                                                       oriented=False)} if faces else set()
    return faces, edges, [e for e in edges if e not in bound]


def _match(gmsh, dim, tags, x, ref, label):
    """The entity among ``tags`` whose values at ``x`` are closest to ``ref`` (in mm)."""
    best = None
    for t in tags:
        lo, hi = gmsh.model.getParametrizationBounds(dim, t)
        val = np.array(gmsh.model.getValue(dim, t, x.ravel())).reshape(-1, 3)
        err = np.abs(val - ref).max() if val.shape == ref.shape else np.inf
        if best is None or err < best[0]:
            best = (err, t, np.r_[lo, hi])
    assert best is not None, f"no entity for {label}"
    return best


def c0_pieces(c):
    """Number of C1 pieces of a curve: OpenCascade's IGES reader splits B-spline curves at
    knots of multiplicity >= degree (its default ``read.iges.bspline.continuity = 1``)."""
    spl = c.spline if isinstance(c, ancf.RationalBSpline) else c
    u, m = np.unique(spl.t, return_counts=True)
    return 1 + int(np.sum(m[1:-1] >= spl.k))


def _curve_pieces(gmsh, free, c, name, taken=()):
    """The free edges (not in ``taken``) that make up curve ``c`` (one, or its C1 pieces),
    each checked against scipy at its own parameters; returns (tags, worst relative error).
    Of two edges over the same range (equal curves in one file) the first is taken."""
    spl = c.spline if isinstance(c, ancf.RationalBSpline) else c
    a, b = spl.t[spl.k], spl.t[-spl.k - 1]
    scale = size(ref_curve(c, np.linspace(a, b, 50)))
    pieces, worst = [], 0.0
    for tag in free:
        lo, hi = (float(v[0]) for v in gmsh.model.getParametrizationBounds(1, tag))
        if (tag in taken or lo < a - 1e-12 or hi > b + 1e-12
                or any(p[0] == lo and p[1] == hi for p in pieces)):
            continue
        x = np.unique(np.r_[np.linspace(lo, hi, 9), spl.t[(spl.t >= lo) & (spl.t <= hi)]])
        got = np.array(gmsh.model.getValue(1, tag, x)).reshape(-1, 3) / 1000.0  # OCC: mm
        err = np.abs(got - ref_curve(c, x)).max() / scale
        if err < 1e-6:
            pieces.append((lo, hi, tag))
            worst = max(worst, err)
    pieces.sort()
    assert pieces, f"curve {name} not found"
    # the pieces tile the curve's parameter range exactly (raw knots, no rescaling)
    ends = np.array([(lo, hi) for lo, hi, _ in pieces]).ravel()
    assert_allclose(ends, np.r_[a, np.repeat([p[1] for p in pieces[:-1]], 2), b], rtol=0,
                    atol=1e-12, err_msg=name)
    return [t for _, _, t in pieces], worst


@pytest.mark.parametrize("fmt", ["iges", "step"])
@pytest.mark.parametrize("units", ["m", "mm"])
def test_occ_reads_curves_and_surfaces(occ, tmp_path, rng, fmt, units):
    path = tmp_path / f"model.{'igs' if fmt == 'iges' else 'step'}"
    getattr(cad, f"write_{fmt}")(path, CURVES, SURFACES, units=units)
    faces, edges, free = read_occ(occ, path)
    # one face per surface with four boundary edges; one free edge per curve (IGES: per C1
    # piece of a curve)
    n_edges = sum(c0_pieces(c) for c in CURVES.values()) if fmt == "iges" else len(CURVES)
    assert len(faces) == len(SURFACES)
    assert len(free) == n_edges
    assert len(edges) == n_edges + 4 * len(SURFACES)
    worst = 0.0
    used = []
    for name, c in CURVES.items():
        tags, err = _curve_pieces(occ, free, c, name, taken=used)
        assert len(tags) == (c0_pieces(c) if fmt == "iges" else 1)
        used += tags
        worst = max(worst, err)
        if name == "arc":  # analytic: on the circle of radius 2 about (1, 1, 0.5)
            x = np.linspace(0, 1, 11)
            pts = np.array(occ.model.getValue(1, tags[0], x)).reshape(-1, 3) / 1000.0
            assert_allclose(np.hypot(pts[:, 0] - 1, pts[:, 1] - 1), 2.0, rtol=1e-12)
            assert_allclose(pts[:, 2], 0.5, rtol=1e-12)
    assert sorted(used) == sorted(free)
    for name, s in SURFACES.items():
        u, v = surface_params(s, rng)
        ref = ref_surface(s, u, v)
        err, tag, bounds = _match(occ, 2, faces, np.c_[u, v], 1000.0 * ref, name)
        assert_allclose(bounds, [u.min(), v.min(), u.max(), v.max()], rtol=0, atol=1e-12)
        worst = max(worst, err / 1000.0 / size(s.control.reshape(-1, 3)))
    assert worst < 1e-9


def test_occ_reads_metres_as_metres(occ, tmp_path, rng):
    """The unit written is honoured: with OCC's target unit M both the m and the mm STEP file
    read as the metre values, with MM (the default) both read as 1000 times them."""
    s = SURFACES["rational_bicubic"]
    u, v = surface_params(s, rng)
    ref = ref_surface(s, u, v)
    files = [cad.write_step(tmp_path / f"{units}.step", surfaces=[s], units=units)
             for units in ("m", "mm")]
    try:
        for target, scale in (("M", 1.0), ("MM", 1000.0)):
            occ.option.setString("Geometry.OCCTargetUnit", target)
            for p in files:
                faces, _, _ = read_occ(occ, p)
                val = np.array(occ.model.getValue(2, faces[0], np.c_[u, v].ravel()))
                assert_allclose(val.reshape(-1, 3), scale * ref, rtol=0,
                                atol=1e-12 * scale * size(ref), err_msg=f"{p.name} {target}")
    finally:  # leave OCC in mm for the other tests (the unit is a global OCC setting)
        occ.option.setString("Geometry.OCCTargetUnit", "MM")
        read_occ(occ, files[0])
        occ.option.setString("Geometry.OCCTargetUnit", "")


def test_occ_reads_iges_names(occ, tmp_path):
    path = cad.write_iges(tmp_path / "named.igs", CURVES, SURFACES)
    read_occ(occ, path)
    names = {occ.model.getEntityName(d, t).split("/")[-1]
             for d, t in occ.model.getEntities() if d >= 1}
    # a curve OCC splits into C1 pieces (c0_pieces > 1) loses its name on the pieces
    kept = {n for n, c in CURVES.items() if c0_pieces(c) == 1}
    assert kept and kept | set(SURFACES) <= names


# ------------------------------------------------------------------------ IGES structure
@pytest.fixture
def iges_file(tmp_path):
    return cad.write_iges(tmp_path / "s.igs", CURVES, SURFACES, units="mm")


@pytest.mark.parametrize("units, flag, name", [("m", 6, "M"), ("mm", 2, "MM")])
def test_iges_structure(tmp_path, units, flag, name):
    p = cad.write_iges(tmp_path / "s.igs", CURVES, SURFACES, units=units)
    f = iges_check.check(p)
    assert (f.units_flag, f.units_name, f.version) == (flag, name, 11)
    assert f.resolution == pytest.approx(1e-10 * (1000.0 if units == "mm" else 1.0), rel=1e-12)
    types = [e.type for e in f.entities.values()]
    assert types.count(126) == len(CURVES) and types.count(128) == len(SURFACES)
    assert list(f.names().values()) == list(CURVES) + list(SURFACES)
    assert f.counts["P"] > 0 and f.counts["D"] == 2 * len(types)


def test_iges_parameters_evaluate_as_the_input(iges_file):
    """Entity 126/128 data parsed back by the checker (not by the writer) and evaluated with
    scipy reproduce the input: full knot vectors, weights, Cartesian points, u fastest."""
    f = iges_check.check(iges_file)
    ents = [e for e in f.entities.values() if e.type in (126, 128)]
    for e, (name, c) in zip(ents[: len(CURVES)], CURVES.items()):
        v = [float(x) for x in e.params[1:]]
        K, M = int(v[0]), int(v[1])
        A = 1 + K + M
        t = np.array(v[6:7 + A])
        w = np.array(v[7 + A:8 + A + K])
        P = np.array(v[8 + A + K:11 + A + 4 * K]).reshape(-1, 3) / 1000.0
        x = curve_params(c)
        got = BSpline(t, P * w[:, None], M)(x) / BSpline(t, w, M)(x)[:, None]
        assert_allclose(got, ref_curve(c, x), rtol=0, atol=1e-14 * size(ref_curve(c, x)),
                        err_msg=name)
        assert_allclose(v[11 + A + 4 * K:13 + A + 4 * K], [x[0], x[-1]], rtol=0, atol=0)
    rng = np.random.default_rng(3)
    for e, (name, s) in zip(ents[len(CURVES):], SURFACES.items()):
        v = [float(x) for x in e.params[1:]]
        K1, K2, M1, M2 = (int(x) for x in v[:4])
        A, B, C = 1 + K1 + M1, 1 + K2 + M2, (K1 + 1) * (K2 + 1)
        tu, tv = np.array(v[9:10 + A]), np.array(v[10 + A:11 + A + B])
        w = np.array(v[11 + A + B:11 + A + B + C]).reshape(K2 + 1, K1 + 1).T
        P = np.array(v[11 + A + B + C:11 + A + B + 4 * C]).reshape(K2 + 1, K1 + 1, 3)
        got_s = Surf(tu, tv, M1, M2, P.transpose(1, 0, 2) / 1000.0, w)
        u, vv = surface_params(s, rng)
        assert_allclose(ref_surface(got_s, u, vv), ref_surface(s, u, vv), rtol=0,
                        atol=1e-14 * size(s.control.reshape(-1, 3)), err_msg=name)


def _break(path, how):
    lines = path.read_text().splitlines()
    d0 = next(i for i, ln in enumerate(lines) if ln[72] == "D")
    p0 = next(i for i, ln in enumerate(lines) if ln[72] == "P")
    if how == "short line":
        lines[p0] = lines[p0][:64] + lines[p0][66:]
    elif how == "P pointer":
        ln = lines[d0]
        lines[d0] = ln[:8] + f"{int(ln[8:16]) + 1:>8}" + ln[16:]
    elif how == "back pointer":
        ln = lines[p0 + 1]
        lines[p0 + 1] = ln[:65] + f"{int(ln[65:72]) + 2:>7}" + ln[72:]
    elif how == "terminate":
        ln = lines[-1]
        lines[-1] = ln[:25] + f"{int(ln[25:32]) - 1:>7}" + ln[32:]
    elif how == "sequence":
        ln = lines[p0 + 2]
        lines[p0 + 2] = ln[:73] + f"{int(ln[73:]) + 1:>7}"
    elif how == "units name":
        g = next(i for i, ln in enumerate(lines) if ln[72] == "G")
        lines[g + 1] = lines[g + 1].replace("2HMM", "2HIN")
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("how", ["short line", "P pointer", "back pointer", "terminate",
                                 "sequence", "units name"])
def test_iges_checker_catches_broken_files(iges_file, how):
    iges_check.check(iges_file)
    _break(iges_file, how)
    with pytest.raises(iges_check.IgesStructureError):
        iges_check.check(iges_file)


# ------------------------------------------------------------------------ STEP text
def test_step_text(tmp_path):
    p = cad.write_step(tmp_path / "a.stp", CURVES, SURFACES, units="mm", product="rails")
    text = p.read_text()
    assert "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));" in text
    assert "SI_UNIT(.MILLI.,.METRE.)" in text and "LENGTH_MEASURE(1.E-07)" in text
    for name in list(CURVES) + list(SURFACES):
        assert f"'{name}'" in text
    # rational items are complex instances, polynomial ones simple
    assert text.count("RATIONAL_B_SPLINE_CURVE(") == 2  # rational_cubic, arc
    assert text.count("RATIONAL_B_SPLINE_SURFACE(") == 2
    # multiplicities sum to n + p + 1 for every curve
    for m in re.finditer(r"B_SPLINE_CURVE_WITH_KNOTS\('[^']*',(\d+),\(([^)]*)\),[^,]+,[^,]+,"
                         r"[^,]+,\(([\d,]+)\)", text):
        p_, n = int(m.group(1)), len(m.group(2).split(","))
        assert sum(map(int, m.group(3).split(","))) == n + p_ + 1
    assert cad.write_step(tmp_path / "b.step", CURVES, units="m").read_text().count(
        "SI_UNIT($,.METRE.)") == 1


def test_step_names_are_escaped(occ, tmp_path):
    c = CURVES["cubic"]
    p = cad.write_step(tmp_path / "q.step", {"it's a \\ rail ü": c})
    assert "'it''s a \\\\ rail \\X2\\00FC\\X0\\'" in p.read_text()
    _, _, free = read_occ(occ, p)
    assert len(free) == 1


# ------------------------------------------------------------------------ DXF
@pytest.mark.parametrize("units, insunits, scale", [("m", 6, 1.0), ("mm", 4, 1000.0)])
def test_dxf_round_trip(tmp_path, units, insunits, scale):
    ezdxf = pytest.importorskip("ezdxf")
    p = cad.write_dxf(tmp_path / "c.dxf", CURVES, units=units)
    doc = ezdxf.readfile(p)
    audit = doc.audit()
    assert len(audit.errors) == 0 and len(audit.fixes) == 0
    assert doc.header["$INSUNITS"] == insunits
    splines = list(doc.modelspace().query("SPLINE"))
    assert [s.dxf.layer for s in splines] == list(CURVES)
    for s, (name, c) in zip(splines, CURVES.items()):
        spl = c.spline if isinstance(c, ancf.RationalBSpline) else c
        assert s.dxf.degree == spl.k
        assert_allclose(np.array(s.knots), spl.t, rtol=0, atol=0, err_msg=name)
        if isinstance(c, ancf.RationalBSpline):
            assert_allclose(np.array(s.weights), c.weights, rtol=1e-15)
            ctrl = c.points
        else:
            assert len(s.weights) == 0
            ctrl = np.asarray(c.c)
        ctrl = np.column_stack([ctrl, np.zeros(len(ctrl))]) if ctrl.shape[1] == 2 else ctrl
        assert_allclose(np.array(s.control_points), scale * ctrl, rtol=1e-15, atol=0)
        x = curve_params(c)
        tool = s.construction_tool()  # ezdxf's evaluator maps knots not starting at 0 to [0, 1]
        k0, k1 = tool.knots()[0], tool.knots()[-1]
        xn = k0 + (x - spl.t[0]) / (spl.t[-1] - spl.t[0]) * (k1 - k0)
        got = np.array([tool.point(float(t)) for t in xn]) / scale
        ref = ref_curve(c, x)
        assert_allclose(got, ref, rtol=0, atol=1e-9 * size(ref), err_msg=name)


def test_dxf_needs_ezdxf(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "ezdxf", None)
    with pytest.raises(ImportError, match="pip install"):
        cad.write_dxf(tmp_path / "c.dxf", CURVES)
    assert not (tmp_path / "c.dxf").exists()


# ------------------------------------------------------------------------ dispatch
@pytest.mark.parametrize("suffix", [".igs", ".IGES", ".stp", ".step", ".dxf"])
def test_write_dispatches_by_suffix(tmp_path, suffix):
    p = cad.write(tmp_path / f"x{suffix}", [("c", CURVES["cubic"])], units="mm")
    text = p.read_text()
    key = {".igs": "126,", ".iges": "126,", ".stp": "B_SPLINE_CURVE_WITH_KNOTS",
           ".step": "B_SPLINE_CURVE_WITH_KNOTS", ".dxf": "SPLINE"}[suffix.lower()]
    assert key in text


def test_inputs_as_list_pairs_and_single(tmp_path):
    c = CURVES["cubic"]
    for given, names in (([c, c], ["curve1", "curve2"]), ([("a", c), ("b", c)], ["a", "b"]),
                         (c, ["curve1"]), ({"x": c}, ["x"])):
        f = iges_check.check(cad.write_iges(tmp_path / "n.igs", given))
        assert list(f.names().values()) == names


# ------------------------------------------------------------------------ bad input
def _bad_cases():
    c = CURVES["cubic"]
    s = SURFACES["polynomial_2x3"]
    nan_c = BSpline(c.t, np.where(np.arange(15).reshape(5, 3) == 4, np.nan, c.c), 3)
    unclamped = BSpline(np.arange(9.0), c.c, 3)
    bad_w = type("R", (), {"spline": c, "weights": np.array([1, -0.5, 1, 1, 1.0])})()
    return [
        ("nan control point", dict(curves=[nan_c]), "nan"),
        ("wrong shape", dict(curves=[BSpline(c.t, np.zeros((5, 4)), 3)]), "(5, 4)"),
        ("unclamped", dict(curves=[unclamped]), "not clamped"),
        ("units", dict(curves=[c], units="cm"), "'cm'"),
        ("weights", dict(curves=[bad_w]), "-0.5"),
        ("2D surface", dict(surfaces=[Surf(s.knots_u, s.knots_v, 2, 3, s.control[..., :2])]),
         "(6, 5, 2)"),
        ("surface weights", dict(surfaces=[Surf(s.knots_u, s.knots_v, 2, 3, s.control,
                                                np.zeros((6, 5)))]), "0.0"),
        ("surface knots", dict(surfaces=[Surf(s.knots_u[::-1], s.knots_v, 2, 3, s.control)]),
         "decrease"),
        ("multiplicity", dict(curves=[BSpline([0, 0, 0, 0, .5, .5, .5, .5, 1, 1, 1, 1],
                                              np.zeros((8, 3)), 3)]), "multiplicity 4"),
        ("empty name", dict(curves={"": c}), "name ''"),
        ("not a curve", dict(curves=[np.zeros((4, 3))]), "ndarray"),
        ("nothing", dict(), "no curves"),
        ("knot count", dict(curves=[BSpline(c.t, c.c, 3)], surfaces=[Surf(
            s.knots_u[:-1], s.knots_v, 2, 3, s.control)]), "(8,)"),
    ]


@pytest.mark.parametrize("label, kwargs, text", _bad_cases(), ids=[c[0] for c in _bad_cases()])
@pytest.mark.parametrize("writer", ["iges", "step"])
def test_bad_input(tmp_path, writer, label, kwargs, text):
    target = tmp_path / "bad.out"
    with pytest.raises(CadError) as info:
        getattr(cad, f"write_{writer}")(target, **kwargs)
    assert text in str(info.value)
    assert isinstance(info.value, ancf.AncfError) and isinstance(info.value, ValueError)
    assert os.listdir(tmp_path) == []


def test_bad_input_dxf_and_dispatch(tmp_path):
    with pytest.raises(CadError, match="cannot hold surfaces"):
        cad.write(tmp_path / "a.dxf", surfaces=SURFACES)
    with pytest.raises(CadError, match="'.xyz'"):
        cad.write(tmp_path / "a.xyz", CURVES)
    with pytest.raises(CadError, match="'km'"):
        cad.write_dxf(tmp_path / "a.dxf", CURVES, units="km")
    with pytest.raises(CadError, match="does not exist"):
        cad.write_iges(tmp_path / "no" / "a.igs", CURVES)
    with pytest.raises(CadError, match="cannot hold curves"):
        cad.write(tmp_path / "a.stl", CURVES)


# ------------------------------------------------------------------------ atomic writes
@pytest.mark.parametrize("fmt", ["igs", "step", "dxf", "stl"])
def test_atomic_write_keeps_old_file(tmp_path, monkeypatch, fmt):
    target = tmp_path / f"keep.{fmt}"
    target.write_text("old content\n")

    def boom(src, dst):
        Path(src).write_text("half")  # the temporary file exists and is removed again
        raise OSError("disk full")

    monkeypatch.setattr("ancf.cad._common.os.replace", boom)
    with pytest.raises(OSError, match="disk full"):
        if fmt == "stl":
            cad.write(target, surfaces=SURFACES)
        else:
            cad.write(target, CURVES, units="mm")
    assert target.read_text() == "old content\n"
    assert sorted(os.listdir(tmp_path)) == [target.name]


def test_file_mode_follows_umask(tmp_path):
    old = os.umask(0o022)
    try:
        p = cad.write_step(tmp_path / "m.step", CURVES)
    finally:
        os.umask(old)
    assert p.stat().st_mode & 0o777 == 0o644


# ------------------------------------------------------------------------ meshes
def _torus(R=3.0, r=1.0):
    """Exact NURBS torus: rational biquadratic, 9 x 9 control points (Piegl & Tiller 8.5)."""
    cx = np.array([1, 1, 0, -1, -1, -1, 0, 1, 1.0])
    cy = np.array([0, 1, 1, 1, 0, -1, -1, -1, 0.0])
    wc = np.array([1, S2, 1, S2, 1, S2, 1, S2, 1])
    t = np.array([0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1])
    rho = R + r * cx[None, :]  # u: around the axis, v: around the tube
    P = np.stack([rho * cx[:, None], rho * cy[:, None], r * cy[None, :] + 0 * cx[:, None]],
                 axis=-1)
    return Surf(t, t, 2, 2, P, wc[:, None] * wc[None, :])  # S_u x S_v points outward


def test_tessellated_torus_is_a_closed_outward_volume():
    R, r = 3.0, 1.0
    vols = []
    for n in (2, 4, 8):
        m = cad.tessellate(_torus(R, r), per_span=n)
        assert m.is_watertight and m.is_winding_consistent and m.is_volume
        vols.append(m.volume)
        # vertices on the torus (analytic): distance r from the tube's centre circle
        d = np.hypot(np.hypot(m.vertices[:, 0], m.vertices[:, 1]) - R, m.vertices[:, 2])
        assert_allclose(d, r, rtol=1e-12)
    exact = 2 * np.pi**2 * R * r**2
    err = np.abs(np.array(vols) - exact)
    assert np.all(np.array(vols) > 0)  # outward: positive enclosed volume
    h = 1.0 / np.array([2, 4, 8])
    order = np.polyfit(np.log(h), np.log(err), 1)[0]
    assert 1.8 < order < 2.2  # inscribed polyhedron: volume error O(h^2)
    flipped = cad.tessellate(_torus(R, r), per_span=8, flip=True)
    assert flipped.volume == pytest.approx(-vols[-1], rel=1e-12)


@pytest.mark.parametrize("suffix", [".stl", ".ply", ".obj", ".glb"])
@pytest.mark.parametrize("units", ["m", "mm"])
def test_mesh_files_reload(tmp_path, suffix, units):
    trimesh = pytest.importorskip("trimesh")
    if suffix == ".glb" and units == "mm":
        with pytest.raises(CadError, match="metres"):
            cad.write_mesh(tmp_path / "t.glb", surfaces={"torus": _torus()}, units="mm")
        return
    ref = cad.tessellate(_torus(), per_span=4)
    p = cad.write(tmp_path / f"t{suffix}", surfaces={"torus": _torus()}, units=units,
                  per_span=4)
    got = trimesh.load(p, force="mesh", process=True)
    scale = 1000.0 if units == "mm" else 1.0
    assert len(got.faces) == len(ref.faces)
    assert got.is_watertight and got.is_winding_consistent
    assert got.volume == pytest.approx(scale**3 * ref.volume, rel=1e-6)
    assert_allclose(np.sort(got.vertices, axis=0), np.sort(scale * ref.vertices, axis=0),
                    rtol=1e-6, atol=1e-6 * scale)


def test_open_surface_normals_follow_su_cross_sv():
    s = SURFACES["quarter_cylinder"]  # S_u x S_v points away from the axis
    m = cad.tessellate(s)
    radial = m.triangles_center[:, :2] / np.linalg.norm(m.triangles_center[:, :2], axis=1)[:, None]
    assert np.all(np.einsum("ij,ij->i", m.face_normals[:, :2], radial) > 0.99)
    assert not m.is_watertight and m.is_winding_consistent
    assert np.all(np.einsum("ij,ij->i", cad.tessellate(s, flip=True).face_normals[:, :2],
                            radial) < -0.99)


# ------------------------------------------------------------------------ example
def test_example_cad_export(tmp_path):
    pytest.importorskip("gmsh")
    import importlib.util

    path = Path(__file__).resolve().parents[2] / "examples" / "cad_export.py"
    spec = importlib.util.spec_from_file_location("cad_export", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    res = mod.main(tmp_path, units="mm", element_length=20.0, surfaces=False)
    assert res["files"] == ["rails.igs", "rails.step", "rails.dxf"]
    # the rails read back by OpenCascade agree with scipy to far below 1e-9 of the 580 m track
    assert res["iges_deviation"] < 1e-9 * 580.0 and res["step_deviation"] < 1e-9 * 580.0
    assert res["dxf_audit_errors"] == 0


def test_iges_long_names_and_delimiters_in_names(occ, tmp_path):
    """A name longer than a parameter line continues on the next line; delimiters inside a
    Hollerith string are text. Both the checker and OpenCascade read the names back."""
    long = "a_rather_long_curve_name_" * 6 + "end"
    given = {long: CURVES["cubic"], "x;y,z": CURVES["arc"]}
    p = cad.write_iges(tmp_path / "long.igs", given, product="P" * 100)
    assert list(iges_check.check(p).names().values()) == list(given)
    read_occ(occ, p)
    names = [occ.model.getEntityName(1, t) for _, t in occ.model.getEntities(1)]
    assert sorted(n.split("/", 1)[1] for n in names if n) == sorted(given)


# ------------------------------------------------------------------------ random geometry
@st.composite
def random_curve(draw):
    k = draw(st.integers(1, 5))
    n = draw(st.integers(k + 1, k + 6))
    seed = draw(st.integers(0, 2**32 - 1))
    r = np.random.default_rng(seed)
    a = float(r.uniform(-50, 50))
    inner = np.sort(r.uniform(0, 1, n - k - 1))
    # repeat some interior knots (up to the degree) to get lower continuity
    mult = r.integers(1, k + 1, size=inner.size)
    inner = np.repeat(inner, mult)[: n - k - 1]
    L = float(r.uniform(0.5, 100.0))
    t = np.r_[[a] * (k + 1), a + L * inner, [a + L] * (k + 1)]
    P = r.normal(scale=r.uniform(0.01, 1000.0), size=(n, 3))
    if draw(st.booleans()):
        return ancf.RationalBSpline.from_points(t, P, r.uniform(0.2, 5.0, n), k)
    return BSpline(t, P, k)


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(curves=st.lists(random_curve(), min_size=1, max_size=3),
       units=st.sampled_from(["m", "mm"]), fmt=st.sampled_from(["iges", "step"]))
def test_random_curves_read_by_occ(occ, tmp_path, curves, units, fmt):
    named = {f"c{i}": c for i, c in enumerate(curves)}
    p = getattr(cad, f"write_{fmt}")(tmp_path / f"r.{fmt}", named, units=units)
    if fmt == "iges":
        iges_check.check(p)
    _, _, free = read_occ(occ, p)
    n = sum(c0_pieces(c) for c in curves) if fmt == "iges" else len(curves)
    assert len(free) == n
    used = []
    for name, c in named.items():
        tags, err = _curve_pieces(occ, free, c, name, taken=used)
        assert err < 1e-9
        used += tags
    assert sorted(used) == sorted(free)
