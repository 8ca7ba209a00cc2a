"""Tests of the public rail sweep protocol (track.rails.RailSweep) and its three
implementations: the exact RailCurve, AncfRailSweep (a rail as an ANCF cable mesh) and
BSplineRailSweep (a rail as a scipy B-spline).

References: the exact rail (its closed-form derivatives), central finite differences of each
sweep, Gram-Schmidt of the track frame against the tangent written out by hand.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve
from track.errors import GeometryError, StationError
from track.profiles import RailProfile
from track.rails import AncfRailSweep, BSplineRailSweep, RailPair, RailSweep, zero_yaw_frame
from track.surface import RailSurface

FIELDS = ("position", "position_u", "position_uu", "frame", "frame_u", "frame_uu")


@pytest.fixture(scope="module")
def general():
    al = Alignment(
        [Line(30.0), Spiral(80.0, 0.0, 1 / 250.0), Arc(60.0, 1 / 250.0)],
        vertical=[Grade(60.0, 0.015), VerticalCurve(110.0, 0.015, -0.01)],
        cant=[Cant(30.0, 0, 0, 0, 0), Cant.superelevation(80.0, 0.0, 0.14, side="right"),
              Cant.superelevation(60.0, 0.14, 0.14, side="right")],
        start=(3.0, 4.0, 1.0), heading=-0.4)
    return RailPair(al)


def sweeps(rail, h=5.0):
    return {"ancf3": AncfRailSweep.from_rail(rail, h),
            "ancf5": AncfRailSweep.from_rail(rail, h, order=5),
            "ancf3-station": AncfRailSweep.from_rail(rail, h, parameter="station"),
            "bspline": BSplineRailSweep.from_rail(rail, h)}


def test_all_three_follow_the_protocol(general):
    rail = general.left
    assert isinstance(rail, RailSweep)
    for sw in sweeps(rail).values():
        assert isinstance(sw, RailSweep)
        assert sw.side == "left" and sw.sign == 1.0
        assert sw.station_range == rail.station_range
        assert sw.breakpoints[0] == 0.0
        assert_allclose(sw.breakpoints[-1], rail.alignment.length, rtol=1e-12)
        assert np.all(np.diff(sw.breakpoints) > 0)
        # every C0 joint of the mesh is a kink of the exact rail
        kinks = sw.breakpoints[sw.breakpoint_continuity == 0]
        exact_kinks = rail.breakpoints[rail.breakpoint_continuity == 0]
        assert_allclose(kinks, exact_kinks, atol=1e-8)


@pytest.mark.parametrize("side", ["left", "right"])
def test_exact_frame_is_the_zero_yaw_gram_schmidt_frame(general, side, rng):
    # the exact profile frame A Ry(-beta) Rz(gamma) equals j orthonormalised against the
    # exact unit tangent, with derivatives (one rule for every sweep)
    rail = general.rail(side)
    u = rng.uniform(0.5, 169.5, 40)
    u = u[np.min(np.abs(u[:, None] - rail.breakpoints), axis=1) > 0.01]
    smp = rail.sweep(u)
    r1, r2 = smp.position_u, smp.position_uu
    sig = np.linalg.norm(r1, axis=1)[:, None]
    T = r1 / sig
    T1 = (r2 - np.einsum("ni,ni->n", r2, T)[:, None] * T) / sig
    h = 1e-4
    Tp, Tm = (rail.sweep(u + h, 1).frame[:, :, 0], rail.sweep(u - h, 1).frame[:, :, 0])
    T2 = (Tp - 2 * T + Tm) / h**2
    A = rail._frame_derivatives(u, 2)
    P = zero_yaw_frame((T, T1, T2), tuple(a[:, :, 1] for a in A))
    assert_allclose(P[0], smp.frame, atol=1e-14)
    assert_allclose(P[1], smp.frame_u, atol=1e-11)
    assert_allclose(P[2], smp.frame_uu, atol=1e-6)


def test_inner_pivot_yaw_frame_is_gram_schmidt():
    # with the inner rail as pivot the rail tangent yaws out of the (t, k) plane; the profile
    # frame is still j orthonormalised against the tangent
    al = Alignment([Spiral(60.0, 0.0, 1 / 200.0)],
                   cant=[Cant.superelevation(60.0, 0.0, 0.15, side="right", pivot="inner")])
    rail = RailPair(al).right
    u = np.linspace(5.0, 55.0, 11)
    assert np.abs(rail.yaw(u)).max() > 1e-4
    T = rail.tangent(u)
    j = al.frame(u)[:, :, 1]
    jp = j - np.einsum("ni,ni->n", j, T)[:, None] * T
    jp /= np.linalg.norm(jp, axis=1)[:, None]
    assert_allclose(rail.profile_frame(u)[:, :, 1], jp, atol=1e-14)
    assert_allclose(rail.profile_frame(u)[:, :, 2], np.cross(T, jp), atol=1e-14)


@pytest.mark.parametrize("name", ["ancf3", "ancf5", "ancf3-station", "bspline"])
def test_curve_sweep_derivatives_against_finite_differences(general, name, rng):
    sw = sweeps(general.right)[name]
    bp = sw.breakpoints
    u = rng.uniform(1.0, 169.0, 30)
    u = u[np.min(np.abs(u[:, None] - bp), axis=1) > 0.05]
    h = 1e-3
    a, p, m = sw.sweep(u), sw.sweep(u + h), sw.sweep(u - h)
    pp, mm = sw.sweep(u + 2 * h), sw.sweep(u - 2 * h)
    for f0, f1, f2 in (("position", "position_u", "position_uu"), ("frame", "frame_u", "frame_uu")):
        X = lambda s: getattr(s, f0)  # noqa: E731
        d1 = (8 * (X(p) - X(m)) - (X(pp) - X(mm))) / (12 * h)
        d2 = (16 * (X(p) + X(m)) - (X(pp) + X(mm)) - 30 * X(a)) / (12 * h * h)
        assert_allclose(getattr(a, f1), d1, atol=1e-9)
        assert_allclose(getattr(a, f2), d2, atol=2e-5)
    # orthonormal frames whose first axis is the unit tangent of the curve
    P = a.frame
    assert_allclose(np.einsum("nji,njk->nik", P, P), np.broadcast_to(np.eye(3), P.shape),
                    atol=1e-14)
    assert_allclose(np.linalg.det(P), 1.0, atol=1e-14)
    T = a.position_u / np.linalg.norm(a.position_u, axis=1)[:, None]
    assert_allclose(P[:, :, 0], T, atol=1e-14)


@pytest.mark.parametrize("name, atol", [("ancf3", 2e-6), ("ancf5", 1e-9),
                                        ("ancf3-station", 2e-6), ("bspline", 2e-6)])
def test_curve_sweeps_follow_the_exact_rail(general, name, atol, rng):
    # the station map u -> x is the one RailCurve.to_ancf uses, so the same station gives the
    # same rail point up to the interpolation error of the mesh
    rail = general.left
    sw = sweeps(rail, 2.5)[name]
    u = rng.uniform(0.0, 170.0, 200)
    e, a = rail.sweep(u), sw.sweep(u)
    for f in FIELDS:
        assert_allclose(getattr(a, f), getattr(e, f), atol=atol * (1e3 if f == "frame_uu" else 30),
                        err_msg=f)
    assert_allclose(a.position, e.position, atol=atol)


def test_ancf_sweep_of_a_deformed_mesh_uses_its_own_tangent(general):
    # a mesh rotated rigidly about the vertical through its start: the sweep's tangent is
    # the rotated mesh's, the lateral axis still comes from the (unrotated) track frame
    rail = general.left
    mesh = rail.to_ancf(5.0)
    c, s = np.cos(1e-3), np.sin(1e-3)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    r0 = mesh.r[0]
    moved = ancf.CableMesh(mesh.x, (mesh.r - r0) @ R.T + r0, mesh.r_x @ R.T)
    sw = AncfRailSweep(moved, rail)
    u = np.linspace(1.0, 169.0, 13)
    smp = sw.sweep(u, 0)
    x = rail.arc_length(u)
    T = moved.evaluate(x, 1)
    T /= np.linalg.norm(T, axis=1)[:, None]
    assert_allclose(smp.frame[:, :, 0], T, atol=1e-14)
    j = rail.alignment.frame(u)[:, :, 1]
    assert_allclose(np.einsum("ni,ni->n", smp.frame[:, :, 1], T), 0.0, atol=1e-14)
    # zero yaw: the lateral axis stays in the plane of j and T
    assert_allclose(np.einsum("ni,ni->n", np.cross(j, T), smp.frame[:, :, 1]), 0.0, atol=1e-14)


def test_sweep_bad_input(general):
    rail = general.left
    mesh = rail.to_ancf(10.0)
    with pytest.raises(GeometryError, match="parameter range"):
        AncfRailSweep(ancf.CableMesh.straight(50.0, 5), rail)
    with pytest.raises(GeometryError, match="CableMesh"):
        AncfRailSweep(rail.to_bspline(10.0), rail)
    with pytest.raises(GeometryError, match="RailCurve"):
        AncfRailSweep(mesh, "left")
    with pytest.raises(GeometryError, match="BSpline"):
        BSplineRailSweep(mesh, rail)
    sw = AncfRailSweep(mesh, rail)
    with pytest.raises(GeometryError, match="derivative order 3"):
        sw.sweep(1.0, 3)
    # plain numbers in messages, not numpy reprs
    with pytest.raises(GeometryError, match=r"sweep derivative order 4: expected"):
        sw.sweep(1.0, np.int64(4))
    with pytest.raises(GeometryError, match=r"^element_length -1\.0: expected"):
        rail.to_ancf(np.float64(-1.0))
    with pytest.raises(StationError, match="outside"):
        sw.sweep(500.0)
    with pytest.raises(StationError):
        sw.sweep(np.nan)
    prof = RailProfile.uic60()
    with pytest.raises(GeometryError, match="AncfRailSweep"):
        RailSurface(mesh, prof)
    with pytest.raises(GeometryError, match="BSplineRailSweep"):
        RailSurface(rail.to_bspline(10.0), prof)


def test_scalar_and_array_shapes(general):
    sw = AncfRailSweep.from_rail(general.right, 10.0)
    one = sw.sweep(12.0)
    assert one.position.shape == (3,) and one.frame_uu.shape == (3, 3)
    grid = sw.sweep(np.full((2, 4), 12.0), 1)
    assert grid.position_u.shape == (2, 4, 3) and grid.frame_u.shape == (2, 4, 3, 3)
    assert grid.position_uu is None and grid.frame_uu is None
    assert_allclose(grid.frame[1, 3], one.frame, atol=0)


# ------------------------------------------------------------------ convergence study
def _ramp_track():
    return Alignment([Line(20.0), Spiral(60.0, 0.0, 1 / 200.0), Arc(20.0, 1 / 200.0)],
                     vertical=[Grade(100.0, 0.012)],
                     cant=[Cant(20.0, 0, 0, 0, 0),
                           Cant.superelevation(60.0, 0.0, 0.15, side="right"),
                           Cant.superelevation(20.0, 0.15, 0.15, side="right")])


def _surface_errors(rail, prof, hs, order, rng):
    # errors of the surface swept along rail.to_ancf(h) against the exact surface, written
    # out here (independent of track.surface.ancf_surface_errors)
    u = rng.uniform(0.0, rail.alignment.length, 1500)
    s = rng.uniform(0.0, prof.length, 1500)
    ex = RailSurface(rail, prof).evaluate(u, s)
    h_used, errs = [], []
    for h in hs:
        mesh = rail.to_ancf(h, order=order, c2=True)
        h_used.append(mesh.element_lengths.max())
        ev = RailSurface(AncfRailSweep(mesh, rail), prof).evaluate(u, s)
        errs.append([np.linalg.norm(ev.point - ex.point, axis=1).max(),
                     np.linalg.norm(ev.normal - ex.normal, axis=1).max(),
                     np.abs(ev.curvatures - ex.curvatures).max()])
    errs = np.array(errs)
    return [np.polyfit(np.log(h_used), np.log(errs[:, i]), 1)[0] for i in range(3)], errs


# Orders from interpolation theory: a cubic (Cable3, C2 spline) mesh has r, r_x, r_xx, r_xxx
# errors O(h^4, h^3, h^2, h); the surface point needs r and the tangent (times the profile
# height z), the normal r_x and the frame rate (T', times z), the curvatures r_xx and T''.
# The z-terms carry a small factor (z <= 0.17 m): observed 4, 3, 2 for h = 10 .. 1.25 m.
# A quintic (Cable5) mesh has O(h^6, h^5, h^4, h^3): observed about 5, 4.3, 3.4 (the
# z-terms dominate) for h = 40 .. 5 m.
@pytest.mark.parametrize("side", ["right", pytest.param("left", marks=pytest.mark.slow)])
@pytest.mark.parametrize("order, hs, bands", [
    (3, [10.0, 5.0, 2.5, 1.25], [(3.5, 4.4), (2.6, 3.3), (1.6, 2.3)]),
    (5, [40.0, 20.0, 10.0, 5.0], [(4.7, 6.2), (3.8, 5.2), (3.0, 4.3)]),
])
def test_ancf_surface_converges_to_the_exact_surface(side, order, hs, bands, rng):
    rail = RailPair(_ramp_track()).rail(side)
    prof = RailProfile.uic60(inclination="1:40")
    slopes, errs = _surface_errors(rail, prof, hs, order, rng)
    for name, slope, (lo, hi) in zip(("position", "normal", "curvature"), slopes, bands):
        assert lo < slope < hi, (name, slope, errs)
