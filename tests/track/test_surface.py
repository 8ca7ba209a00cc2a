"""Tests of track.surface: swept rail surfaces, normals, principal curvatures, B-spline surface,
trimesh.

References: closed forms (straight rail: the profile itself; circular track: a surface of
revolution, do Carmo §3-3 Example 4), finite differences, scipy's bisplev.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import bisplev

from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve
from ancf.errors import BSplineError
from track.errors import GeometryError
from track.profiles import RailProfile
from track.rails import RailPair
from track.surface import BSplineSurface, RailSurface, rail_surfaces

RHO = 0.3


@pytest.fixture(scope="module")
def uic60():
    return RailProfile.uic60(inclination="1:40")


@pytest.fixture(scope="module")
def crown():
    a = np.linspace(-0.15, 0.15, 301)
    return RailProfile(np.c_[RHO * np.sin(a), RHO * (np.cos(a) - 1.0)])


@pytest.fixture(scope="module")
def general():
    al = Alignment(
        [Line(30.0), Spiral(80.0, 0.0, 1 / 250.0), Arc(60.0, 1 / 250.0)],
        vertical=[Grade(60.0, 0.015), VerticalCurve(110.0, 0.015, -0.01)],
        cant=[Cant(30.0, 0, 0, 0, 0),
              Cant.superelevation(80.0, 0.0, 0.14, side="right", law="bloss"),
              Cant.superelevation(60.0, 0.14, 0.14, side="right")],
        start=(3.0, 4.0, 1.0), heading=-0.4)
    return RailPair(al)


# ------------------------------------------------------------------ closed forms
@pytest.mark.parametrize("side, sign", [("left", 1.0), ("right", -1.0)])
def test_straight_rail_is_the_profile(uic60, side, sign):
    rail = RailPair(Alignment([Line(20.0)], heading=0.0)).rail(side)
    surf = RailSurface(rail, uic60)
    y = np.linspace(-0.03, 0.03, 25)
    u = np.linspace(0.0, 20.0, 25)
    s = uic60.s_of_y(y)
    ev = surf.evaluate(u, s)
    assert_allclose(ev.point, np.c_[u, sign * (0.75 + y), uic60.z(y)], atol=1e-14)
    n2 = uic60.normal(s)
    assert_allclose(ev.normal, np.c_[0 * u, sign * n2[:, 0], n2[:, 1]], atol=1e-14)
    assert_allclose(ev.curvatures[:, 0], 0.0, atol=1e-14)
    assert_allclose(ev.curvatures[:, 1], uic60.curvature(s), rtol=1e-12)
    assert_allclose(np.abs(ev.directions[:, 0, 0]), 1.0, atol=1e-14)


@pytest.mark.parametrize("side", ["left", "right"])
def test_circular_track_is_a_surface_of_revolution(crown, side):
    # left curve of radius R, no cant, no grade: a torus-like surface of revolution about the
    # vertical axis through the curve centre. Meridian curvature 1/rho; parallel curvature
    # -(e_axis . n)/d with d the distance from the axis (convex positive).
    R = 50.0
    rail = RailPair(Alignment([Arc(40.0, 1 / R)])).rail(side)
    surf = RailSurface(rail, crown)
    a = np.linspace(-0.1, 0.1, 21)
    y = RHO * np.sin(a)
    u = np.linspace(0.0, 40.0, 21)
    ev = surf.evaluate_y(u, y)
    if side == "left":  # inner rail, field side (+y) towards the axis
        d = R - 0.75 - y
        k_par = -np.sin(a) / d
    else:  # outer rail, field side away from the axis
        d = R + 0.75 + y
        k_par = np.sin(a) / d
    centre = np.array([0.0, R, 0.0])
    assert_allclose(np.linalg.norm((ev.point - centre)[:, :2], axis=1), d, atol=1e-12)
    assert_allclose(ev.curvatures[:, 0], k_par, atol=1e-10)
    assert_allclose(ev.curvatures[:, 1], 1 / RHO, rtol=1e-6)


# ------------------------------------------------------------------ finite differences
def fd_forms(surf, u, s, hu=1e-2, hs=5e-5):
    """First and second partial derivatives of the surface by central differences of points.

    s-differences are taken on ``S - r(u)`` (r does not depend on s) with the stencil inside
    one cubic piece of the profile spline: the second difference is then exact for the
    cubic and the first difference is Richardson-extrapolated (exact for a cubic as well).
    """
    rail = surf.rail

    def P(uu, ss):
        return surf.point(uu, ss)

    def Q(uu, ss):
        return surf.point(uu, ss) - rail.position(uu)

    def ds(f, uu, ss):
        d1 = (f(uu, ss + hs) - f(uu, ss - hs)) / (2 * hs)
        d2 = (f(uu, ss + 2 * hs) - f(uu, ss - 2 * hs)) / (4 * hs)
        return (4 * d1 - d2) / 3

    Su = (P(u + hu, s) - P(u - hu, s)) / (2 * hu)
    Ss = ds(Q, u, s)
    Suu = (P(u + hu, s) - 2 * P(u, s) + P(u - hu, s)) / hu**2
    Sss = (Q(u, s + 2 * hs) - 2 * Q(u, s) + Q(u, s - 2 * hs)) / (2 * hs) ** 2
    Sus = (ds(P, u + hu, s) - ds(P, u - hu, s)) / (2 * hu)
    return Su, Ss, Suu, Sus, Sss


@pytest.mark.parametrize("side", ["left", "right"])
def test_normals_and_curvatures_against_finite_differences(general, uic60, side, rng):
    surf = RailSurface(general.rail(side), uic60)
    al = general.alignment
    u = rng.uniform(1.0, al.length - 1.0, 60)
    u = u[np.min(np.abs(u[:, None] - al.joints[None, :]), axis=1) > 0.05]
    # midpoints of profile spline pieces longer than 0.25 mm: the s-stencil (+-1e-4) stays
    # inside one cubic piece; on the curved head (profile curvature > 1/m: crown, corners),
    # where the FD second differences (rounding ~1e-6 1/m) do not swamp the small
    # longitudinal curvature through the nearly developable flanks
    knots = uic60.s_nodes
    mid = 0.5 * (knots[:-1] + knots[1:])
    wide = np.flatnonzero((np.diff(knots) > 2.5e-4) & (uic60.curvature(mid) > 1.0))
    k = rng.choice(wide, u.size)
    s = 0.5 * (knots[k] + knots[k + 1])
    ev = surf.evaluate(u, s)
    Su, Ss, Suu, Sus, Sss = fd_forms(surf, u, s)
    assert_allclose(ev.s_u, Su, atol=1e-9)
    assert_allclose(ev.s_s, Ss, atol=1e-9)
    n = surf.rail.sign * np.cross(Su, Ss)
    n /= np.linalg.norm(n, axis=1)[:, None]
    assert_allclose(ev.normal, n, atol=1e-9)
    E, F, G = (np.einsum("ni,ni->n", a, b) for a, b in ((Su, Su), (Su, Ss), (Ss, Ss)))
    L, M, N = (np.einsum("ni,ni->n", a, n) for a in (Suu, Sus, Sss))
    # normal curvature (convex positive) along each analytic principal direction, from the
    # finite-difference fundamental forms: equals the analytic principal curvature
    basis = np.stack([Su, Ss], axis=2)  # (m, 3, 2)
    for i, atol in ((0, 2e-9), (1, 1e-4)):
        ab = np.stack([np.linalg.lstsq(basis[m], ev.directions[m, i], rcond=None)[0]
                       for m in range(u.size)])
        a, b = ab[:, 0], ab[:, 1]
        kn = -(L * a * a + 2 * M * a * b + N * b * b) / (E * a * a + 2 * F * a * b + G * b * b)
        assert_allclose(ev.curvatures[:, i], kn, atol=atol, rtol=1e-5)
    # Gaussian curvature from the FD forms
    assert_allclose(ev.curvatures.prod(axis=1), (L * N - M * M) / (E * G - F * F),
                    atol=1e-7, rtol=1e-5)
    # principal directions are orthogonal unit tangent vectors of the surface
    d = ev.directions
    assert_allclose(np.einsum("ni,ni->n", d[:, 0], d[:, 1]), 0.0, atol=1e-9)
    assert_allclose(np.einsum("nki,ni->nk", d, ev.normal), 0.0, atol=1e-12)


def test_longitudinal_normal_curvature_is_meusnier(general, rng):
    # on the rail curve itself (profile origin, upright profile) the normal curvature of the
    # surface along the rail tangent is -kappa_vec . n (Meusnier); from the principal data it
    # is k0 cos^2 + k1 sin^2 of the angle between T and principal direction 0 (Euler)
    prof = RailProfile.uic60()
    rail = general.right
    surf = RailSurface(rail, prof)
    u = np.linspace(35.0, 105.0, 15)
    ev = surf.evaluate(u, np.full_like(u, prof.s_of_y(0.0)))
    r1, r2 = rail.position(u, 1), rail.position(u, 2)
    sig = np.linalg.norm(r1, axis=1)
    T = r1 / sig[:, None]
    kvec = (r2 - np.einsum("ni,ni->n", r2, T)[:, None] * T) / sig[:, None] ** 2
    assert_allclose(ev.point, rail.position(u), atol=1e-14)
    c = np.einsum("ni,ni->n", ev.directions[:, 0], T)
    euler = ev.curvatures[:, 0] * c**2 + ev.curvatures[:, 1] * (1 - c**2)
    assert_allclose(euler, -np.einsum("ni,ni->n", kvec, ev.normal), atol=1e-12)
    assert np.abs(ev.curvatures[:, 0]).max() > 1e-5  # a real (canted, curved) case


# ------------------------------------------------------------------ B-spline surface
def test_bspline_surface_against_bisplev(rng):
    nu, nv, ku, kv = 7, 6, 3, 2
    tu = np.r_[[0.0] * 4, 0.3, 0.5, 0.8, [1.0] * 4]
    tv = np.r_[[0.0] * 3, 0.2, 0.6, 0.7, [1.0] * 3]
    c = rng.normal(size=(nu, nv, 3))
    surf = BSplineSurface(tu, tv, ku, kv, c)
    u, v = rng.uniform(0, 1, 50), rng.uniform(0, 1, 50)
    for du, dv in ((0, 0), (1, 0), (0, 1), (1, 1), (2, 0)):
        got = surf(u, v, du, dv)
        for i in range(3):
            ref = np.array([bisplev(a, b, [tu, tv, c[:, :, i].ravel(), ku, kv], dx=du, dy=dv)
                            for a, b in zip(u, v)])
            assert_allclose(got[:, i], ref, atol=1e-12)
    g = surf.grid(u[:5], v[:4])
    assert_allclose(g[2, 3], surf(u[2], v[3]), atol=1e-14)
    # rational with unit weights is the polynomial surface
    rat = BSplineSurface(tu, tv, ku, kv, c, weights=np.ones((nu, nv)))
    assert_allclose(rat(u, v), surf(u, v), atol=1e-14)


def test_rail_bspline_surface_exact_on_straight_track(uic60, rng):
    surf = RailSurface(RailPair(Alignment([Line(30.0)])).right, uic60)
    bs = surf.to_bspline(7.0)
    u, s = rng.uniform(0, 30, 400), rng.uniform(0, uic60.length, 400)
    assert_allclose(bs(u, s), surf.point(u, s), atol=1e-13)


def test_rail_bspline_surface_converges_h4_away_from_kinks(general, uic60, rng):
    surf = RailSurface(general.left, uic60)
    joints = general.alignment.joints
    hs = np.array([20.0, 10.0, 5.0, 2.5])
    errs = []
    u = rng.uniform(0, general.alignment.length, 4000)
    s = rng.uniform(0, uic60.length, 4000)
    kinks = joints[general.left.joint_continuity("station") == 0]
    for h in hs:
        bs = surf.to_bspline(h)
        # the spans within two node intervals after a kink carry the frame step (see below)
        far = np.all((u[:, None] < kinks) | (u[:, None] > kinks + 2 * h), axis=1)
        errs.append(np.linalg.norm(bs(u[far], s[far]) - surf.point(u[far], s[far]),
                                   axis=1).max())
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert 3.5 < slope < 4.5, (slope, errs)


def test_rail_bspline_surface_at_a_kink_stays_within_the_frame_step(uic60):
    # at a kink (linear cant ramp start) the profile frame turns by the kink angle: the swept
    # surface steps by up to |z| x angle; the C0 B-spline surface stays within that step
    al = Alignment([Line(30.0), Spiral(80.0, 0.0, 1 / 250.0)],
                   cant=[Cant(30.0, 0, 0, 0, 0),
                         Cant.superelevation(80.0, 0.0, 0.14, side="right")])
    rail = RailPair(al).left
    surf = RailSurface(rail, uic60)
    bs = surf.to_bspline(2.5)
    angle = rail.joint_jumps([30.0])["tangent"][0]
    assert angle > 1e-4
    uu = np.linspace(30.0, 35.0, 200)
    for s in (0.1 * uic60.length, 0.5 * uic60.length, 0.95 * uic60.length):
        ss = np.full_like(uu, s)
        z = abs(uic60.evaluate(s)[1])
        step = np.linalg.norm(surf.point(30.0 - 1e-9, s) - surf.point(30.0, s))
        assert_allclose(step, z * angle, rtol=0.05, atol=1e-9)
        err = np.linalg.norm(bs(uu, ss) - surf.point(uu, ss), axis=1).max()
        assert err < 1.1 * step + 1e-7  # plus the h^4 interpolation error (~4e-8 at 2.5 m)


def test_bspline_surface_bad_input():
    tu = np.r_[[0.0] * 4, [1.0] * 4]
    c = np.zeros((4, 4, 3))
    with pytest.raises(BSplineError, match="knots_u has 7 values"):
        BSplineSurface(tu[:-1], tu, 3, 3, c)
    with pytest.raises(BSplineError, match="shape"):
        BSplineSurface(tu, tu, 3, 3, np.zeros((4, 4)))
    with pytest.raises(BSplineError, match="weights"):
        BSplineSurface(tu, tu, 3, 3, c, weights=-np.ones((4, 4)))
    with pytest.raises(BSplineError, match="non-decreasing"):
        BSplineSurface(tu[::-1], tu, 3, 3, c)
    with pytest.raises(BSplineError, match="NaN"):
        BSplineSurface(tu, tu, 3, 3, c * np.nan)
    with pytest.raises(BSplineError, match="degree_v 2.5"):
        BSplineSurface(tu, tu, 3, 2.5, c)
    with pytest.raises(BSplineError, match=r"u parameter 2\.0 outside"):
        BSplineSurface(tu, tu, 3, 3, c)(2.0, 0.5)


def test_bspline_surface_lives_in_ancf_and_track_reexports_it():
    import ancf
    import track
    from ancf.bspline_surface import BSplineSurface as in_ancf

    assert ancf.BSplineSurface is in_ancf
    assert track.BSplineSurface is in_ancf and BSplineSurface is in_ancf


# ------------------------------------------------------------------ trimesh
@pytest.mark.parametrize("side", ["left", "right"])
def test_trimesh_normals_outward_and_area(general, uic60, side):
    surf = RailSurface(general.rail(side), uic60)
    u = np.linspace(0.0, general.alignment.length, 171)
    mesh = surf.to_trimesh(u, n_profile=80)
    assert mesh.faces.shape == (2 * 170 * 79, 3)
    centroids = mesh.triangles_center
    # analytic normal at the triangle's (u, s) centre, from the grid indices
    U, S = np.meshgrid(u, np.linspace(0, uic60.length, 80), indexing="ij")
    ev = surf.evaluate(U[:-1, :-1].ravel() + 0.5 * (u[1] - u[0]),
                       S[:-1, :-1].ravel() + 0.5 * uic60.length / 79, curvatures=False)
    n_an = np.concatenate([ev.normal, ev.normal])
    assert np.min(np.einsum("ni,ni->n", mesh.face_normals, n_an)) > 0.9
    assert np.all(np.isfinite(centroids))


def test_trimesh_area_straight_rail(uic60):
    surf = RailSurface(RailPair(Alignment([Line(12.0)])).left, uic60)
    s = np.linspace(0, uic60.length, 2001)
    mesh = surf.to_trimesh(np.linspace(0, 12.0, 5), s)
    pts = uic60.evaluate(s)
    arc = np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()
    assert_allclose(mesh.area, 12.0 * arc, rtol=1e-12)
    dense = uic60.evaluate(np.linspace(0, uic60.length, 200001))
    true_arc = np.linalg.norm(np.diff(dense, axis=0), axis=1).sum()
    assert_allclose(mesh.area, 12.0 * true_arc, rtol=1e-6)


def test_surface_bad_input(general, uic60):
    surf = RailSurface(general.left, uic60)
    with pytest.raises(GeometryError):
        RailSurface(general.left, uic60.points)
    with pytest.raises(GeometryError):
        RailSurface("left", uic60)
    with pytest.raises(GeometryError, match="increasing"):
        surf.to_trimesh([0.0, 0.0, 1.0])
    with pytest.raises(GeometryError, match="element_length"):
        surf.to_bspline(0.0)
    with pytest.raises(GeometryError):
        surf.evaluate(10.0, -1.0)
    with pytest.raises(GeometryError):
        surf.evaluate_y(10.0, 1.0)


def test_rail_surfaces_mirror_on_straight_track(uic60, rng):
    # one profile (y to the field side) for both rails: on straight, level track the two
    # surfaces are mirror images about the centreline plane y = 0
    surfs = rail_surfaces(RailPair(Alignment([Line(15.0)])), uic60)
    u, s = rng.uniform(0, 15, 50), rng.uniform(0, uic60.length, 50)
    left, right = surfs["left"].evaluate(u, s), surfs["right"].evaluate(u, s)
    flip = np.array([1.0, -1.0, 1.0])
    assert_allclose(right.point, left.point * flip, atol=1e-14)
    assert_allclose(right.normal, left.normal * flip, atol=1e-14)
    assert_allclose(right.curvatures, left.curvatures, atol=1e-12)
    with pytest.raises(GeometryError):
        rail_surfaces("rails", uic60)


# ------------------------------------------------------------------ locate
def _tracks():
    straight = Alignment([Line(40.0)], start=(100.0, -20.0, 5.0), heading=0.3)
    curved = Alignment([Arc(60.0, 1 / 150.0)], cant=[Cant.superelevation(60.0, 0.15, 0.15,
                                                                           side="right")])
    spiral = Alignment(
        [Line(20.0), Spiral(60.0, 0.0, 1 / 200.0), Arc(20.0, 1 / 200.0)],
        vertical=[Grade(100.0, 0.012)],
        cant=[Cant(20.0, 0, 0, 0, 0), Cant.superelevation(60.0, 0.0, 0.15, side="right"),
              Cant.superelevation(20.0, 0.15, 0.15, side="right")],
        start=(2e3, 1e3, 50.0))
    return {"straight": straight, "curved": curved, "spiral": spiral}


TRACKS = _tracks()


def _sweep(rail, kind):
    from track.rails import AncfRailSweep, BSplineRailSweep

    return {"exact": lambda: rail,
            "ancf3": lambda: AncfRailSweep.from_rail(rail, 4.0),
            "ancf5": lambda: AncfRailSweep.from_rail(rail, 4.0, order=5),
            "bspline": lambda: BSplineRailSweep.from_rail(rail, 4.0)}[kind]()


@pytest.mark.parametrize("track", list(TRACKS))
@pytest.mark.parametrize("kind", ["exact", "ancf3", "ancf5", "bspline"])
@pytest.mark.parametrize("side", ["left", "right"])
def test_locate_inverts_evaluate(uic60, track, kind, side, rng):
    al = TRACKS[track]
    rail = RailPair(al).rail(side)
    surf = RailSurface(_sweep(rail, kind), uic60)
    n = 300
    u = np.r_[rng.uniform(0.0, al.length, n), rail.breakpoints]
    s = np.r_[rng.uniform(0.0, uic60.length, n), rng.uniform(0, uic60.length, rail.breakpoints.size)]
    # the profile ends and the station ends themselves
    u = np.r_[u, 0.0, al.length, 0.3 * al.length, 0.6 * al.length]
    s = np.r_[s, 0.5 * uic60.length, 0.2 * uic60.length, 0.0, uic60.length]
    p = surf.point(u, s)
    ul, sl = surf.locate(p)
    assert_allclose(surf.point(ul, sl), p, rtol=0, atol=1e-10)
    # the parameters themselves, away from the kinks (where the C0 sweep folds and a point
    # lies on both pieces)
    kinks = surf.rail.breakpoints[surf.rail.breakpoint_continuity <= 0]
    far = np.all(np.abs(u[:, None] - kinks[None, :]) > 1e-3, axis=1) if kinks.size else u == u
    assert_allclose(ul[far], u[far], rtol=0, atol=1e-10)
    assert_allclose(sl[far], s[far], rtol=0, atol=1e-10)


@pytest.mark.parametrize("kind", ["exact", "ancf3"])
def test_locate_projects_points_off_the_surface_along_the_normal(uic60, kind, rng):
    # a point at distance d along the outward normal (d below the radii of curvature) has
    # its foot at the original parameters
    rail = RailPair(TRACKS["spiral"]).left
    surf = RailSurface(_sweep(rail, kind), uic60)
    u = rng.uniform(1.0, 99.0, 200)
    knots = uic60.s_nodes
    s = rng.uniform(knots[2], knots[-3], 200)
    ev = surf.evaluate(u, s)
    radius = 1.0 / np.maximum(np.abs(ev.curvatures).max(axis=1), 1e-9)
    d = rng.uniform(-0.3, 0.3, 200) * np.minimum(radius, 0.01)
    ul, sl = surf.locate(ev.point + d[:, None] * ev.normal)
    assert_allclose(ul, u, atol=1e-9)
    assert_allclose(sl, s, atol=1e-9)


def test_locate_shapes_and_bad_input(uic60):
    rail = RailPair(TRACKS["curved"]).right
    surf = RailSurface(rail, uic60)
    p = surf.point(np.full((2, 3), 10.0), np.full((2, 3), 0.02))
    u, s = surf.locate(p)
    assert u.shape == (2, 3) and s.shape == (2, 3)
    u1, s1 = surf.locate(p[0, 0])
    assert u1.shape == () and float(u1) == pytest.approx(10.0, abs=1e-10)
    ev = surf.evaluate(0.0, 0.05)
    t = rail.tangent(0.0)
    with pytest.raises(GeometryError, match=r"off the right rail surface.*station 0\.0"):
        surf.locate(ev.point - 0.5 * t)  # before the start of the track
    end = surf.evaluate(rail.alignment.length, 0.05)
    with pytest.raises(GeometryError, match="beyond the station"):
        surf.locate(end.point + 0.5 * rail.tangent(rail.alignment.length))
    foot = surf.evaluate(30.0, uic60.length)  # beyond the profile's end
    with pytest.raises(GeometryError, match="profile end"):
        surf.locate(foot.point + 0.01 * foot.s_s / np.linalg.norm(foot.s_s))
    with pytest.raises(GeometryError, match="max_distance"):
        surf.locate(surf.point(30.0, 0.05) + 0.01 * surf.normal(30.0, 0.05), max_distance=1e-3)
    with pytest.raises(GeometryError, match="not finite"):
        surf.locate([[0.0, np.nan, 0.0]])
    with pytest.raises(GeometryError, match="shape"):
        surf.locate([1.0, 2.0])
    with pytest.raises(GeometryError):
        surf.locate("points")


@pytest.mark.parametrize("kind", ["exact", "ancf3"])
def test_rail_bspline_surface_knots_follow_the_sweep_continuity(uic60, kind, rng):
    # interior knots: simple inside the pieces, double where the sweep is C2 (the frame C1),
    # triple where it is C1 or a kink (the frame's slope or value jumps)
    al = TRACKS["spiral"]
    rail = RailPair(al).right
    surf = RailSurface(_sweep(rail, kind), uic60)
    bs = surf.to_bspline(2.0)
    t = bs.knots_u[4:-4]
    knots, mult = np.unique(t, return_counts=True)
    bp, cont = surf.rail.breakpoints[1:-1], surf.rail.breakpoint_continuity[1:-1]
    for b, c in zip(bp, cont):
        k = np.flatnonzero(np.abs(knots - b) < 1e-9)
        assert k.size == 1
        assert mult[k[0]] == (2 if c == 2 else 3), (b, c)
    # the C2 chains end one node before and after each kink (a double knot), which keeps the
    # surface step there local; every other knot is simple
    kinks = bp[cont <= 0]
    at_bp = np.min(np.abs(knots[:, None] - bp[None, :]), axis=1) < 1e-9
    ik = np.flatnonzero(np.min(np.abs(knots[:, None] - kinks[None, :]), axis=1) < 1e-9)
    near = np.zeros(knots.size, dtype=bool)
    near[np.r_[ik - 1, ik + 1]] = True
    near &= ~at_bp
    assert np.all(mult[near] == 2)
    assert np.all(mult[~at_bp & ~near] == 1)
    # and the surface is close to the swept one beyond the two elements next to the kinks
    u = rng.uniform(0.0, al.length, 500)
    u = u[np.min(np.abs(u[:, None] - kinks), axis=1) > 2.0]
    s = rng.uniform(0.0, uic60.length, u.size)
    assert np.linalg.norm(bs(u, s) - surf.point(u, s), axis=1).max() < 1e-7


@settings(max_examples=12, deadline=None)
@given(length=st.floats(20.0, 120.0), k_end=st.floats(-1 / 150.0, 1 / 150.0),
       grade=st.floats(-0.03, 0.03), h_end=st.floats(0.0, 0.18),
       side=st.sampled_from(["left", "right"]), ancf_rail=st.booleans(),
       seed=st.integers(0, 2**31 - 1))
def test_locate_inverts_evaluate_on_random_spirals(length, k_end, grade, h_end, side,
                                                   ancf_rail, seed):
    from track.rails import AncfRailSweep

    al = Alignment([Spiral(length, 0.0, k_end)], vertical=[Grade(length, grade)],
                   cant=[Cant.superelevation(length, 0.0, h_end, side="right")])
    rail = RailPair(al).rail(side)
    prof = RailProfile.uic60(inclination="1:20")
    surf = RailSurface(AncfRailSweep.from_rail(rail, 6.0) if ancf_rail else rail, prof)
    rng = np.random.default_rng(seed)
    u, s = rng.uniform(0.0, length, 60), rng.uniform(0.0, prof.length, 60)
    p = surf.point(u, s)
    ul, sl = surf.locate(p)
    assert_allclose(surf.point(ul, sl), p, rtol=0, atol=1e-10)
    assert_allclose(ul, u, rtol=0, atol=1e-9)
    assert_allclose(sl, s, rtol=0, atol=1e-9)
