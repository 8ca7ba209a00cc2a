"""Tests of track.rails: rail curves, zero-yaw profile frames, relative pitch, ANCF rails.

References: the rail curves and pitch formulas derived in docs/rail_geometry.md (Euler-angle
track frame of Rathod & Shabana, ASME JCND 1(3) 2006; zero-yaw profile frames and relative pitch
of Marquis, Zaazaa, Sinokrot & Shabana, ASME JCND 5(1) 2010), the clothoid with a linear cant
ramp in closed form (Fresnel integrals, scipy.special.fresnel) and tabulated from it,
finite differences, the IFC 4.3 rail-head definition r = R +- (b/2) j.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.special import fresnel

import ancf
from track.alignment import (
    Alignment,
    Arc,
    Cant,
    Grade,
    Line,
    RailGapWarning,
    Spiral,
    VerticalCurve,
)
from track.errors import ContinuityError, GeometryError, StationError, TrackError
from track.rails import RailCurve, RailPair, ancf_rail_errors

B = 1.5
R_CURVE = 300.0
L_S = 100.0
H1 = 0.150


def clothoid_ramp(h1=H1, radius=R_CURVE, ls=L_S, b=B):
    """Clothoid from the tangent to R over L_s, linear cant ramp, zero grade."""
    return Alignment([Spiral(ls, 0.0, 1.0 / radius)],
                     cant=[Cant.superelevation(ls, 0.0, h1, side="right")],
                     rail_head_distance=b)


def closed_form_rails(s, h1=H1, radius=R_CURVE, ls=L_S, b=B):
    """Rails, tangents and pitches of the clothoid ramp in closed form, from Fresnel integrals."""
    s = np.asarray(s, dtype=float)
    a2 = radius * ls
    scale = np.sqrt(a2 * np.pi)
    S, C = fresnel(s / scale)
    R = np.c_[scale * C, scale * S, 0 * s]
    psi = s**2 / (2 * a2)
    kappa = s / a2
    h = h1 * s / ls
    phi = -np.arcsin(h / b)
    dphi = -(h1 / ls) / np.sqrt(b**2 - h**2)
    t = np.c_[np.cos(psi), np.sin(psi), 0 * s]
    j = np.c_[-np.cos(phi) * np.sin(psi), np.cos(phi) * np.cos(psi), np.sin(phi)]
    k = np.c_[np.sin(phi) * np.sin(psi), -np.sin(phi) * np.cos(psi), np.cos(phi)]
    out = {}
    for side, sg in (("left", 1.0), ("right", -1.0)):
        tan = ((1 - sg * (b / 2) * kappa * np.cos(phi))[:, None] * t
               + (sg * (b / 2) * dphi)[:, None] * k)
        out[side] = {
            "r": R + sg * (b / 2) * j,
            "t": tan / np.linalg.norm(tan, axis=1)[:, None],
            "beta": np.arctan2(sg * (b / 2) * dphi, 1 - sg * (b / 2) * kappa * np.cos(phi)),
        }
    return out


def general_alignment(pivot="centre", cant_law="bloss"):
    """Graded, vertically curved track with spirals and a non-linear cant ramp."""
    return Alignment(
        [Line(40.0), Spiral(120.0, 0.0, 1 / 400.0, law="clothoid"), Arc(80.0, 1 / 400.0),
         Spiral(90.0, 1 / 400.0, -1 / 600.0, law="bloss"), Arc(30.0, -1 / 600.0)],
        vertical=[Grade(100.0, 0.012), VerticalCurve(150.0, 0.012, -0.008), Grade(110.0, -0.008)],
        cant=[Cant(40.0, 0, 0, 0, 0),
              Cant.superelevation(120.0, 0.0, 0.12, side="right", pivot=pivot, law=cant_law),
              Cant.superelevation(80.0, 0.12, 0.12, side="right", pivot=pivot),
              Cant.superelevation(90.0, 0.12, 0.0, side="right", pivot=pivot, law=cant_law)],
        start=(10.0, -5.0, 2.0), heading=0.3,
    )


@pytest.fixture(scope="module")
def ramp_rails():
    return RailPair(clothoid_ramp())


@pytest.fixture(scope="module")
def general_rails():
    return RailPair(general_alignment())


# ------------------------------------------------------------------ closed form
def test_clothoid_ramp_rails_match_closed_form(ramp_rails):
    s = np.linspace(0.0, L_S, 21)
    ref = closed_form_rails(s)
    for rail in ramp_rails:
        assert_allclose(rail.position(s), ref[rail.side]["r"], atol=1e-9)
        assert_allclose(rail.tangent(s), ref[rail.side]["t"], atol=1e-12)
        assert_allclose(rail.pitch(s), ref[rail.side]["beta"], atol=1e-13)


@pytest.mark.parametrize(
    "s, r_left, r_right, beta_l, beta_r, angle",
    [(0.0, (0, 0.75, 0), (0, -0.75, 0), -0.750000, 0.750000, 1.500000),
     (50.0, (49.960118, 1.442770, -0.0375), (50.022522, -0.054053, 0.0375),
      -0.751878, 0.750003, 1.501881),
     (100.0, (99.598781, 6.280442, -0.075), (99.846378, 4.808642, 0.075),
      -0.755658, 0.751908, 1.507566)],
)
def test_clothoid_ramp_table(ramp_rails, s, r_left, r_right, beta_l, beta_r, angle):
    # the closed form tabulated to 6 decimals (independent of the Fresnel code above)
    rails = ramp_rails
    assert_allclose(rails.left.position(s), r_left, atol=6e-7)
    assert_allclose(rails.right.position(s), r_right, atol=6e-7)
    assert_allclose(rails.left.pitch(s) * 1e3, beta_l, atol=6e-7)
    assert_allclose(rails.right.pitch(s) * 1e3, beta_r, atol=6e-7)
    assert_allclose(rails.tangent_angle(s) * 1e3, angle, atol=6e-7)
    assert_allclose(abs(rails.relative_pitch(s)) * 1e3, angle, atol=6e-7)


def test_small_bank_limit_relative_pitch_is_the_cant_gradient():
    # small-bank limit (Marquis et al. 2010): delta beta ~ d(D_L - D_R)/ds within ~0.5 %; the
    # deviation vanishes like h^2 + (b kappa)^2 as the bank and curvature go to zero
    s = np.linspace(0.0, L_S, 11)
    gradient = -H1 / L_S
    dev = []
    for scale in (1.0, 0.5, 0.25):
        rails = RailPair(clothoid_ramp(h1=H1 * scale, radius=R_CURVE / scale))
        ratio = rails.relative_pitch(s) / (gradient * scale)
        assert_allclose(ratio, 1.0, atol=5.1e-3)  # table end value 1.507566/1.5
        dev.append(np.abs(ratio - 1).max())
    slope = np.polyfit(np.log([1.0, 0.5, 0.25]), np.log(dev), 1)[0]
    assert 1.8 < slope < 2.2


# ------------------------------------------------------------------ frame properties
def test_zero_yaw_in_the_track_frame(general_rails, rng):
    # centre pivot: both rail tangents lie in the (t, k) plane
    u = rng.uniform(0.0, general_rails.alignment.length, 300)
    A = general_rails.alignment.frame(u)
    for rail in general_rails:
        assert_allclose(np.einsum("ni,ni->n", rail.tangent(u), A[:, :, 1]), 0.0, atol=2e-16)
        assert_allclose(rail.yaw(u), 0.0, atol=2e-16)
        P = rail.profile_frame(u)
        assert_allclose(P[:, :, 0], rail.tangent(u), atol=1e-15)
        assert_allclose(P[:, :, 1], A[:, :, 1], atol=1e-15)  # pure pitch about j
        assert_allclose(np.einsum("nji,njk->nik", P, P), np.broadcast_to(np.eye(3), P.shape),
                        atol=1e-15)
        assert_allclose(np.linalg.det(P), 1.0, atol=1e-14)


def test_pitch_equals_the_general_formula(general_rails, rng):
    # the pitch formula of docs/rail_geometry.md, written per station u (d/ds = cos(theta) d/du)
    al = general_rails.alignment
    u = rng.uniform(0.0, al.length, 300)
    _, theta, phi = al.euler(u).T
    dpsi, dtheta, dphi = al.euler(u, 1).T
    c = np.cos(theta)
    for rail, sg in ((general_rails.left, 1.0), (general_rails.right, -1.0)):
        beta = np.arctan2(sg * (B / 2) * c * (dphi + dpsi * np.sin(theta)),
                          1 - sg * (B / 2) * c * (dpsi * c * np.cos(phi) + dtheta * np.sin(phi)))
        assert_allclose(rail.pitch(u), beta, atol=1e-15)
    # first order: delta beta ~ b (phi' + psi' sin theta) per 3D arc length
    first = B * c * (dphi + dpsi * np.sin(theta))
    assert_allclose(general_rails.relative_pitch(u), first, atol=2e-3 * np.abs(first).max())


def test_inner_pivot_yaw_is_kept_and_matches_closed_form(rng):
    # with the inner-rail pivot the mean elevation rises with the cant: the rail tangent
    # leaves the (t, k) plane by e = Dbar' cos(theta) sin(phi) (module notes)
    al = general_alignment(pivot="inner")
    rails = RailPair(al)
    u = rng.uniform(40.0, 160.0, 100)  # the ramp
    dbar = al.cant(u, 1).mean(axis=1)
    theta, phi = al.euler(u)[:, 1], al.euler(u)[:, 2]
    for rail in rails:
        e = dbar * np.cos(theta) * np.sin(phi)
        assert_allclose(rail.yaw(u), np.arcsin(e / rail.speed(u)), atol=1e-15)
        assert np.abs(rail.yaw(u)).max() > 1e-6
        P = rail.profile_frame(u)
        assert_allclose(P[:, :, 0], rail.tangent(u), atol=1e-15)


def test_tangents_parallel_on_circular_curve_with_constant_cant():
    # constant cant on a circular curve at zero grade: parallel tangents
    al = Alignment([Arc(200.0, 1 / 500.0)],
                   cant=[Cant.superelevation(200.0, 0.1, 0.1, side="right")])
    rails = RailPair(al)
    u = np.linspace(0, 200, 41)
    assert_allclose(rails.tangent_angle(u), 0.0, atol=1e-15)
    assert_allclose(rails.relative_pitch(u), 0.0, atol=1e-15)
    # rail radii (R -+ (b/2) cos phi) in closed form
    phi = np.arcsin(0.1 / B)
    assert_allclose(rails.left.curvature(u), 1 / (500 - 0.75 * np.cos(phi)), rtol=1e-12)
    assert_allclose(rails.right.length, 200 * (500 + 0.75 * np.cos(phi)) / 500, rtol=1e-13)
    assert_allclose(rails.left.length, 200 * (500 - 0.75 * np.cos(phi)) / 500, rtol=1e-13)


def test_tangents_not_parallel_in_spirals(ramp_rails):
    u = np.linspace(0, L_S, 11)
    assert np.all(ramp_rails.tangent_angle(u) > 1.4e-3)


@pytest.mark.parametrize("cant", [0.0, 0.1])
def test_graded_curve_caveat(cant):
    # graded curve with constant cant: helix R = 500 m, 1 % grade, constant cant:
    # angle 0.029997 mrad ~ b kappa sin(theta) cos(theta)
    al = Alignment([Arc(300.0, 1 / 500.0)], vertical=[Grade(300.0, 0.01)],
                   cant=[Cant.superelevation(300.0, cant, cant, side="right")])
    rails = RailPair(al)
    u = np.linspace(0, 300, 7)
    theta = np.arctan(0.01)
    assert_allclose(rails.tangent_angle(u) * 1e3, 0.029997, atol=2e-6)
    assert_allclose(np.abs(rails.relative_pitch(u)),
                    B * np.cos(theta) * np.sin(theta) / 500.0, rtol=1e-3)


# ------------------------------------------------------------------ exact derivatives
def test_derivatives_against_finite_differences(general_rails, rng):
    al = general_rails.alignment
    joints = al.joints
    u = rng.uniform(1.0, al.length - 1.0, 200)
    u = u[np.min(np.abs(u[:, None] - joints[None, :]), axis=1) > 0.01]
    h = 1e-4
    for rail in general_rails:
        fd1 = (rail.position(u + h) - rail.position(u - h)) / (2 * h)
        assert_allclose(rail.position(u, 1), fd1, atol=2e-9)
        fd_t = fd1 / np.linalg.norm(fd1, axis=1)[:, None]
        assert_allclose(rail.tangent(u), fd_t, atol=2e-9)
        fd2 = (rail.position(u + h, 1) - rail.position(u - h, 1)) / (2 * h)
        assert_allclose(rail.position(u, 2), fd2, atol=1e-9)
        P, P1, P2 = rail.profile_frame_derivatives(u)
        fdp = (rail.profile_frame(u + h) - rail.profile_frame(u - h)) / (2 * h)
        assert_allclose(P1, fdp, atol=1e-9)
        fdp2 = (rail.profile_frame(u + h) - 2 * P + rail.profile_frame(u - h)) / h**2
        assert_allclose(P2, fdp2, atol=2e-7)


def test_arc_length_and_station(general_rails, rng):
    rail = general_rails.right
    u = np.sort(rng.uniform(0, general_rails.alignment.length, 50))
    x = rail.arc_length(u)
    assert_allclose(rail.station(x), u, atol=1e-10)
    # against a dense polyline (chord error ~ kappa^2 h^2 / 24 per length)
    uu = np.linspace(0, general_rails.alignment.length, 200001)
    chords = np.linalg.norm(np.diff(rail.position(uu), axis=0), axis=1)
    assert_allclose(rail.length, chords.sum(), rtol=1e-10)
    assert_allclose(np.linalg.norm(rail.evaluate(x, 1), axis=1), 1.0, atol=1e-15)


# ------------------------------------------------------------------ joints, ANCF
@pytest.mark.filterwarnings("ignore::track.alignment.CurvatureJumpWarning")  # on purpose
def test_joint_continuity_classification():
    al = Alignment([Line(50.0), Arc(50.0, 1 / 300.0), Spiral(50.0, 1 / 300.0, 0.0), Line(50.0)],
                   cant=[Cant(100.0, 0, 0, 0, 0), Cant.superelevation(50.0, 0.0, 0.1, "right"),
                         Cant.superelevation(50.0, 0.1, 0.1, "right")])
    rails = RailPair(al)
    for rail in rails:
        jumps = rail.joint_jumps(al.joints[1:-1])
        # Line/Arc (50): curvature jump only (C1); Arc/Spiral (100): kink (cant ramp starts);
        # Spiral/Line (150): kink (cant ramp ends)
        assert rail.joint_continuity().tolist() == [2, 1, 0, 0, 2]
        assert rail.joint_continuity("station").tolist() == [2, 1, 0, 0, 2]
        # the curvature vector jumps by the rail curvature 1/(R -+ b/2) (no cant there)
        assert_allclose(jumps["curvature"][0], 1 / (300.0 - rail.sign * 0.75), rtol=1e-6)
        # kink at the ramp start: |dT| = |delta beta| (2 sin(x/2) = x to 4e-8), beta from
        # the pitch formula with phi = 0, phi' = -(h/L)/b, kappa = 1/300
        dphi = -(0.1 / 50.0) / B
        beta = np.arctan2(rail.sign * 0.75 * dphi, 1 - rail.sign * 0.75 / 300.0)
        assert_allclose(jumps["tangent"][1], abs(beta), rtol=1e-6)


def test_spiral_end_rails_c2_in_arc_length_c1_in_station():
    # psi'' jumps at a spiral end: r_uu jumps by (b/2) psi'' t (tangential), the rail
    # curvature 1/(R -+ b/2) stays continuous (module notes)
    al = Alignment([Spiral(60.0, 0.0, 1 / 300.0), Arc(60.0, 1 / 300.0)])
    for rail in RailPair(al):
        assert rail.joint_continuity("arc_length").tolist() == [2, 2, 2]
        assert rail.joint_continuity("station").tolist() == [2, 1, 2]
        jumps = rail.joint_jumps([60.0])
        assert_allclose(jumps["second"][0], 0.75 / (300.0 * 60.0), rtol=1e-6)
        assert jumps["curvature"][0] < 1e-10
        spl = rail.to_bspline(10.0, parameter="station")
        assert int(np.sum(np.abs(spl.t - 60.0) < 1e-9)) == 2
        spl = rail.to_bspline(10.0, parameter="arc_length")
        assert int(np.sum(np.abs(spl.t - rail.arc_length(60.0)) < 1e-9)) == 1


def test_helmert_midpoints_are_rail_joints():
    # Helmert (Schramm) laws have a second-derivative jump at mid-length (the law is piecewise):
    # a cant Helmert ramp (D'' jumps) makes the rails C1 there; in a horizontal Helmert spiral
    # kappa' stays continuous (only kappa'' jumps), so the rails stay C2 at its midpoint
    al = Alignment([Line(20.0), Spiral(80.0, 0.0, 1 / 300.0, law="helmert"), Arc(40.0, 1 / 300.0)],
                   cant=[Cant(20.0, 0, 0, 0, 0),
                         Cant.superelevation(60.0, 0.0, 0.12, side="right", law="helmert"),
                         Cant.superelevation(60.0, 0.12, 0.12, side="right")])
    rail = RailPair(al).left
    assert_allclose(rail.joints, [0.0, 20.0, 50.0, 60.0, 80.0, 100.0, 140.0])
    cont_x = dict(zip(rail.joints.tolist(), rail.joint_continuity("arc_length").tolist()))
    cont_u = dict(zip(rail.joints.tolist(), rail.joint_continuity("station").tolist()))
    assert cont_x[50.0] == 1 and cont_u[50.0] == 1  # cant Helmert midpoint
    assert cont_x[60.0] == 2 and cont_u[60.0] == 2  # horizontal Helmert midpoint
    # with the midpoints as nodes the cubic mesh converges at its full orders
    res = ancf_rail_errors(RailPair(al), [10.0, 5.0, 2.5])["left"]
    assert 3.6 < res["order"]["position"] < 4.4
    assert 2.6 < res["order"]["tangent"] < 3.4


def test_landxml_track_rails():
    # the 18.9 km Finnish InfraModel sample (LandXML 1.2; inner-rail cant pivot, Helmert
    # cant ramps): no degenerate elements from near-coincident breaks, the inner-pivot yaw is
    # small, cubic rails at 10 m are accurate to a few micrometres
    from pathlib import Path

    from track.io import read_landxml

    path = Path(__file__).parents[1] / "data" / "testfile_clothoid_and_parabola.xml"
    rails = RailPair(read_landxml(path))
    assert np.diff(rails.left.joints).min() > 1.0
    u = np.linspace(0.0, rails.alignment.length, 20001)
    assert 0.0 < np.abs(rails.left.yaw(u)).max() < 1e-4
    for side in ("left", "right"):
        rail = rails.rail(side)
        err = rail.mesh_error(rail.to_ancf(10.0))
        assert err["position"] < 1e-5 and err["curvature"] < 1e-5


@pytest.fixture(scope="module")
def mesh_alignment():
    return Alignment(
        [Line(50.0), Spiral(100.0, 0.0, 1 / 300.0), Arc(100.0, 1 / 300.0),
         Spiral(100.0, 1 / 300.0, 0.0), Line(50.0)],
        vertical=[Grade(150.0, 0.01), VerticalCurve(100.0, 0.01, -0.01), Grade(150.0, -0.01)],
        cant=[Cant(50.0, 0, 0, 0, 0), Cant.superelevation(100.0, 0.0, 0.15, side="right"),
              Cant.superelevation(100.0, 0.15, 0.15, side="right"),
              Cant.superelevation(100.0, 0.15, 0.0, side="right")],
    )


@pytest.mark.parametrize(
    "order, c2, parameter, bands",
    [(3, True, "arc_length", ((3.7, 4.3), (2.7, 3.3), (1.8, 2.2))),
     (3, False, "arc_length", ((3.7, 4.3), (2.7, 3.3), (1.8, 2.2))),
     (3, True, "station", ((3.7, 4.3), (2.7, 3.3), (1.8, 2.2))),
     (5, False, "arc_length", ((5.5, 6.5), (4.5, 5.5), (3.5, 4.5)))],
)
def test_ancf_rail_convergence(mesh_alignment, order, c2, parameter, bands):
    rails = RailPair(mesh_alignment)
    hs = [40.0, 20.0, 10.0, 5.0]
    res = ancf_rail_errors(rails, hs, order=order, c2=c2, parameter=parameter)
    for side in ("left", "right"):
        r = res[side]
        for key, (lo, hi) in zip(("position", "tangent", "curvature"), bands):
            slope = np.polyfit(np.log(r["h"]), np.log(r[key]), 1)[0]
            assert lo < slope < hi, (side, key, slope)
            assert_allclose(r["order"][key], slope, rtol=1e-12)
    if order == 3:
        # magnitude at a typical element length (5 m): sub-micrometre position
        assert res["left"]["position"][-1] < 1e-6


def test_kinks_preserved_at_linear_cant_ramp_ends(mesh_alignment):
    rails = RailPair(mesh_alignment)
    for rail in rails:
        mesh = rail.to_ancf(10.0)
        xj = rail.arc_length(mesh_alignment.joints[1:-1])
        assert_allclose(mesh.x[mesh.joints], xj, atol=1e-9)  # a C0 joint at every ramp end
        spl = ancf.to_bspline(mesh)
        mult = {round(v, 6): int(np.sum(np.abs(spl.t - v) < 1e-9)) for v in xj}
        assert set(mult.values()) == {3}
        # the mesh's kink angle equals the rail's
        for x, u in zip(xj, mesh_alignment.joints[1:-1]):
            tm = mesh.evaluate(np.array([x - 1e-7, x + 1e-7]), 1)
            jump = rail.joint_jumps([u])["tangent"][0]
            assert_allclose(np.linalg.norm(tm[1] / np.linalg.norm(tm[1]) - tm[0]
                                           / np.linalg.norm(tm[0])), jump, rtol=1e-3)


@pytest.mark.filterwarnings("ignore::track.alignment.CurvatureJumpWarning")  # on purpose
def test_no_c2_constraint_across_a_curvature_jump():
    al = Alignment([Line(60.0), Arc(60.0, 1 / 200.0)])
    rail = RailPair(al).left
    mesh = rail.to_ancf(10.0, c2=True)
    spl = rail.to_bspline(10.0, c2=True)
    xj = rail.arc_length(60.0)
    assert int(np.sum(np.abs(spl.t - xj) < 1e-9)) == 2  # C1, not C2
    inner = spl.t[(spl.t > 1e-9) & (spl.t < rail.length - 1e-9)]
    k = mesh.evaluate(np.array([xj - 1e-7, xj + 1e-7]), 2)
    # the second derivative jumps by about the rail's curvature 1/(R - b/2)
    assert_allclose(np.linalg.norm(k[1] - k[0]), 1 / (200.0 - 0.75), rtol=2e-2)
    # elsewhere C2 (knots of multiplicity 1)
    _, counts = np.unique(np.round(inner, 9), return_counts=True)
    assert counts.tolist().count(2) == 1 and set(counts.tolist()) <= {1, 2}


def test_bspline_equals_mesh(mesh_alignment, rng):
    rail = RailPair(mesh_alignment).right
    mesh = rail.to_ancf(12.5)
    spl = ancf.to_bspline(mesh)
    x = rng.uniform(0, rail.length, 500)
    assert_allclose(spl(x), mesh.evaluate(x), atol=1e-9)
    pair = RailPair(mesh_alignment).to_bspline(12.5)
    assert_allclose(pair["right"](x), spl(x), atol=1e-12)


def test_arc_length_parameter_gives_unit_slopes(mesh_alignment):
    rail = RailPair(mesh_alignment).left
    mesh = rail.to_ancf(10.0, c2=False)
    assert_allclose(np.linalg.norm(mesh.r_x, axis=1), 1.0, atol=1e-14)
    # |r_x| - 1 inside elements ~ h^3 (the reference is stress-free to that order)
    x = np.linspace(0, rail.length, 4001)
    assert np.abs(np.linalg.norm(mesh.evaluate(x, 1), axis=1) - 1).max() < 5e-6


# ------------------------------------------------------------------ bad input
def test_bad_input(ramp_rails):
    rail = ramp_rails.left
    with pytest.raises(StationError):
        rail.position(np.nan)
    with pytest.raises(StationError, match="outside"):
        rail.position(101.0)
    with pytest.raises(StationError):
        rail.station(rail.length + 1.0)
    with pytest.raises(GeometryError, match="element_length"):
        rail.to_ancf(0.0)
    with pytest.raises(GeometryError, match="element_length"):
        rail.to_ancf(-5.0)
    with pytest.raises(GeometryError, match="order"):
        rail.to_ancf(10.0, order=4)
    with pytest.raises(TrackError, match="parameter"):
        rail.to_ancf(10.0, parameter="chainage")
    with pytest.raises(TrackError, match="side"):
        RailCurve(ramp_rails.alignment, "middle")
    with pytest.raises(GeometryError):
        rail.evaluate([1.0], 3)
    with pytest.raises(GeometryError):
        ancf_rail_errors(ramp_rails, [])


@pytest.mark.parametrize("bad", [None, "x", 3.0])
def test_rail_pair_needs_an_alignment(bad):
    with pytest.raises(TrackError, match="Alignment, got"):
        RailPair(bad)
    with pytest.raises(TrackError, match="Alignment, got"):
        RailCurve(bad, "left")


def test_bad_rail_values_named(ramp_rails):
    """Bad values raise TrackError subclasses that name the value (not TypeError/ValueError,
    not 'contain NaN or inf')."""
    rail = ramp_rails.left
    with pytest.raises(GeometryError, match="element_length 'a'"):
        rail.to_ancf(element_length="a")
    with pytest.raises(GeometryError, match="element_length None"):
        ramp_rails.to_ancf(element_length=None)
    with pytest.raises(GeometryError, match="element_lengths"):
        ancf_rail_errors(ramp_rails, ["a"])
    with pytest.raises(StationError, match=r"rail station must be finite, got nan \(index 1\)"):
        rail.position([1.0, np.nan])
    with pytest.raises(StationError, match="rail station must be finite, got inf"):
        rail.tangent(np.inf)
    with pytest.raises(StationError, match="str 'q'"):
        rail.position("q")
    with pytest.raises(StationError, match="rail arc length must be finite, got -inf"):
        rail.station(-np.inf)
    with pytest.raises(StationError, match="complex"):
        rail.evaluate(1 + 2j, 0, "station")


def test_scalar_and_array_shapes(ramp_rails):
    r = ramp_rails.left
    assert r.position(10.0).shape == (3,)
    assert r.profile_frame(10.0).shape == (3, 3)
    assert r.pitch(10.0).shape == ()
    assert r.profile_frame(np.array([1.0, 2.0])).shape == (2, 3, 3)
    assert ramp_rails.relative_pitch(np.zeros((2, 2))).shape == (2, 2)


# ------------------------------------------------------------------ properties (hypothesis)


@settings(max_examples=25, deadline=None)
@given(
    k_end=st.floats(-1 / 150.0, 1 / 150.0).filter(lambda k: abs(k) > 1e-5),
    length=st.floats(20.0, 200.0),
    grade=st.floats(-0.04, 0.04),
    h_end=st.floats(0.0, 0.18),
    law=st.sampled_from(["linear", "bloss", "cosine", "sine", "helmert"]),
    b=st.floats(1.0, 1.7),
)
def test_property_zero_yaw_and_pitch_formula(k_end, length, grade, h_end, law, b):
    # zero yaw and the pitch formula for random graded spirals with any cant law (centre pivot)
    side = "right" if k_end > 0 else "left"
    al = Alignment([Spiral(length, 0.0, k_end)], vertical=[Grade(length, grade)],
                   cant=[Cant.superelevation(length, 0.0, h_end, side=side, law=law)],
                   rail_head_distance=b)
    rails = RailPair(al)
    u = np.linspace(0.0, length, 9)
    A = al.frame(u)
    _, theta, phi = al.euler(u).T
    dpsi, dtheta, dphi = al.euler(u, 1).T
    c = np.cos(theta)
    for rail, sg in ((rails.left, 1.0), (rails.right, -1.0)):
        assert_allclose(np.einsum("ni,ni->n", rail.tangent(u), A[:, :, 1]), 0.0, atol=1e-15)
        beta = np.arctan2(sg * (b / 2) * c * (dphi + dpsi * np.sin(theta)),
                          1 - sg * (b / 2) * c * (dpsi * c * np.cos(phi) + dtheta * np.sin(phi)))
        assert_allclose(rail.pitch(u), beta, atol=1e-15)
    # the relative pitch is the angle between the two tangents (both in the (t, k) plane)
    assert_allclose(np.abs(rails.relative_pitch(u)), rails.tangent_angle(u), atol=1e-14)


@pytest.mark.filterwarnings("ignore::track.alignment.CurvatureJumpWarning")  # on purpose
def test_c2_mesh_equals_ancf_fit_with_c1_nodes():
    # an independent implementation of the same construction: ancf.fit(c2=True, c1_at=...)
    # (clamped cubic spline per chain, the curve's slopes at C1 nodes) on a kink-free track
    al = Alignment([Line(40.0), Arc(50.0, 1 / 250.0), Spiral(60.0, 1 / 250.0, 0.0), Line(30.0)],
                   vertical=[Grade(90.0, 0.0), VerticalCurve(90.0, 0.0, -0.01)])
    for rail in RailPair(al):
        x, breaks = rail.node_parameters(8.0)
        assert breaks.size >= 2 and np.all(np.diff(x) > 0)
        ref = ancf.fit(rail.evaluate, x, order=3, c2=True,
                       c1_at=x[breaks])
        mesh = rail.to_ancf(8.0)
        assert_allclose(mesh.x, ref.x, atol=0)
        assert_allclose(mesh.r, ref.r, atol=1e-12)
        assert_allclose(mesh.r_x, ref.r_x, atol=1e-12)


@pytest.mark.filterwarnings("ignore::track.alignment.CurvatureJumpWarning")  # on purpose
@pytest.mark.parametrize("side, sign", [("left", 1.0), ("right", -1.0)])
def test_line_arc_joint_on_a_grade_is_a_kink(side, sign):
    # on a grade the rails pitch by ~ +-(b/2) kappa sin(theta) relative to the
    # track frame, so where the curvature jumps (Line -> Arc) each rail has a kink of that size
    grade, kappa = 0.01, 1 / 250.0
    al = Alignment([Line(40.0), Arc(50.0, kappa)], vertical=[Grade(90.0, grade)])
    rail = RailPair(al).rail(side)
    theta = np.arctan(grade)
    c = np.cos(theta)
    beta = np.arctan2(sign * 0.75 * c * kappa * np.sin(theta), 1 - sign * 0.75 * c * c * kappa)
    assert_allclose(rail.joint_jumps([40.0])["tangent"][0], abs(beta), rtol=1e-6)
    assert rail.joint_continuity().tolist() == [2, 0, 2]
    # without grade the same joint is C1 only (curvature jump, no kink)
    flat = RailPair(Alignment([Line(40.0), Arc(50.0, kappa)])).rail(side)
    assert flat.joint_continuity().tolist() == [2, 1, 2]


@pytest.fixture
def torn_rails():
    """2 % -> -1 % grade jump at 100 m under 150 mm constant cant (the rails tear)."""
    with pytest.warns(RailGapWarning, match="station 100.0"):
        al = Alignment([Arc(200.0, 1 / 400)], vertical=[Grade(100.0, 0.02), Grade(100.0, -0.01)],
                       cant=[Cant.superelevation(200.0, 0.15, 0.15, "right", law="constant")])
    return RailPair(al)


def test_torn_rail_is_order_minus_one_and_not_meshed(torn_rails):
    """Closed form of the gap b |sin phi| |sin(dtheta/2)| (IFC 4.3 rail heads: r = R +- (b/2) j)
    against the one-sided rail positions; to_ancf refuses with the station and the gap; the
    error study raises instead of stalling silently."""
    gap = 1.5 * 0.1 * abs(np.sin(0.5 * (np.arctan(-0.01) - np.arctan(0.02))))
    assert_allclose(gap, 2.25e-3, rtol=1e-3)
    for rail in torn_rails:
        assert rail.joint_continuity().tolist() == [2, -1, 2]
        assert rail.joint_continuity("station").tolist() == [2, -1, 2]
        u, g = rail.tears()
        assert_allclose(u, [100.0], atol=0)
        assert_allclose(g, [gap], rtol=1e-7)
        d = 1e-3  # independent: extrapolate the rail linearly from each side
        lo = 2 * rail.position(100.0 - d) - rail.position(100.0 - 2 * d)
        hi = 2 * rail.position(100.0 + d) - rail.position(100.0 + 2 * d)
        assert_allclose(np.linalg.norm(hi - lo), gap, rtol=1e-4)
        with pytest.raises(ContinuityError, match=rf"{rail.side} rail is torn at station 100\.0 m "
                           rf"\(gap {gap:.6g} m\)"):
            rail.to_ancf(10.0)
        with pytest.raises(ContinuityError, match="torn"):
            rail.to_bspline(10.0)
    with pytest.raises(ContinuityError, match="torn"):
        ancf_rail_errors(torn_rails, [20.0, 10.0, 5.0])
    with pytest.raises(TrackError, match="tear"):
        torn_rails.left.to_ancf(10.0, tear="ignore")


def test_torn_rail_closed_at_the_midpoint_reports_the_gap(torn_rails):
    """tear='close': a C0 joint at the gap's midpoint; the position error then stalls at half
    the gap (documented), and the study reports the gap."""
    gap = float(torn_rails.left.tears()[1][0])
    res = ancf_rail_errors(torn_rails, [20.0, 10.0, 5.0], tear="close")
    for side in ("left", "right"):
        assert_allclose(res[side]["gap"], gap, rtol=1e-9)
        assert_allclose(res[side]["position"], 0.5 * gap, rtol=2e-2)
    mesh = torn_rails.left.to_ancf(10.0, tear="close")
    x = torn_rails.left.arc_length(100.0)
    mid = 0.5 * (torn_rails.left.evaluate([x - 1e-9])[0] + torn_rails.left.evaluate([x])[0])
    assert_allclose(mesh.evaluate([x])[0], mid, atol=1e-8)


def test_untorn_rails_report_no_gap(ramp_rails):
    res = ancf_rail_errors(ramp_rails, [20.0, 10.0])
    assert res["left"]["gap"] == 0.0 and res["right"]["gap"] == 0.0
    assert np.all(ramp_rails.left.joint_continuity() >= 0)


def test_ancf_rail_records_its_continuity_and_the_bspline_has_the_real_knots():
    # Line(40) - Arc(50, R 250) - Line(30), left rail, 8 m elements: C1 at the two curvature
    # jumps, C2 elsewhere; the C2 cubic mesh is a cubic B-spline with simple knots except a
    # double knot at each C1 node: n_elements + 3 + 2 control points
    from track.alignment import CurvatureJumpWarning

    with pytest.warns(CurvatureJumpWarning):
        al = Alignment([Line(40.0), Arc(50.0, 1 / 250.0), Line(30.0)])
    rail = RailPair(al).left
    mesh = rail.to_ancf(8.0)
    xj = rail.arc_length([40.0, 90.0])
    assert_allclose(mesh.x[mesh.c1_nodes], xj, atol=0)
    assert mesh.n_elements == 5 + 7 + 4
    expected = np.full(mesh.n_elements - 1, 2)
    expected[np.isin(mesh.x[1:-1], xj)] = 1
    assert mesh.continuity.tolist() == expected.tolist()
    spl = rail.to_bspline(8.0)
    assert spl.c.shape[0] == mesh.n_elements + 3 + 2 == 21
    x = np.linspace(0.0, rail.length, 997)
    assert_allclose(spl(x), mesh.evaluate(x), atol=1e-9)
    # a quintic mesh: C1 joints (repeated nodes with one slope) recorded as C1
    m5 = rail.to_ancf(8.0, order=5)
    assert_allclose(m5.x[m5.joints], xj, atol=0)
    assert sorted(set(m5.continuity.tolist())) == [1, 2]


# ----------------------------------------------------------------------------- beam rails
def _smooth_cant_pair():
    """Line - clothoid with a Bloss cant ramp - arc, on a grade: C1 breakpoints, no kinks."""
    al = Alignment([Line(20.0), Spiral(60.0, 0.0, 1 / 300.0, law="bloss"), Arc(40.0, 1 / 300.0)],
                   vertical=[Grade(120.0, 0.01)],
                   cant=[Cant(20.0, 0.0, 0.0, 0.0, 0.0),
                         Cant.superelevation(60.0, 0.0, 0.15, "right", law="bloss"),
                         Cant.superelevation(40.0, 0.15, 0.15, "right")],
                   start=(1000.0, 2000.0, 50.0))
    return RailPair(al)


def test_to_ancf_beam_b_splines_evaluate_like_the_mesh():
    pair = _smooth_cant_pair()
    meshes = pair.to_ancf(4.0, element="beam")
    for side, mesh in meshes.items():
        assert isinstance(mesh, ancf.BeamMesh)
        rail = pair.rail(side)
        cable = rail.to_ancf(4.0)
        assert_allclose(mesh.x, cable.x, atol=0)
        assert_allclose(mesh.r, cable.r, atol=0)
        assert_allclose(mesh.r_x, cable.r_x, atol=0)
        # the recorded C1 breakpoints (20 and 80 m) are double knots of the centreline
        c1x = rail.arc_length(np.array([20.0, 80.0]))
        assert_allclose(mesh.x[mesh.c1_nodes], c1x, atol=1e-9)
        sp = mesh.to_bspline()
        inner, counts = np.unique(sp["r"].t[4:-4], return_counts=True)
        assert_allclose(inner, mesh.x[1:-1], atol=0)
        assert (counts == 2).sum() == 2 and (counts[np.isin(inner, mesh.x[mesh.c1_nodes])] == 2).all()
        x = np.linspace(0.0, mesh.x[-1], 977)
        scale = np.abs(mesh.r).max()
        assert_allclose(sp["r"](x), mesh.evaluate(x), atol=1e-12 * scale, rtol=0)
        assert_allclose(sp["r"](x, 1), mesh.evaluate(x, 1), atol=1e-10, rtol=0)
        for k in ("y", "z"):
            assert_allclose(sp[f"r_{k}"](x), mesh.evaluate_gradient(x, k), atol=1e-13, rtol=0)
        # ancf.to_bspline of the beam is its centreline, equal to the cable rail's spline
        assert_allclose(ancf.to_bspline(mesh).c, ancf.to_bspline(cable).c, atol=1e-12 * scale)


def test_to_ancf_beam_section_frame_is_the_profile_frame():
    """Without c2 the nodal slopes are the rail's exact ones, so the section vectors at the
    nodes are the exact profile frame's j_p, k_p (track frame with cant, pitched)."""
    pair = _smooth_cant_pair()
    for rail in pair:
        for parameter in ("arc_length", "station"):
            mesh = rail.to_ancf(5.0, c2=False, parameter=parameter, element="beam")
            u = mesh.x if parameter == "station" else rail.station(mesh.x)
            P = rail.profile_frame(u)
            assert_allclose(mesh.r_y, P[:, :, 1], atol=1e-12)
            assert_allclose(mesh.r_z, P[:, :, 2], atol=1e-12)
            assert_allclose(np.cross(mesh.r_y, mesh.r_z), mesh.r_x / np.linalg.norm(mesh.r_x, axis=1)[:, None],
                            atol=1e-12)


def test_to_ancf_element_keyword_and_refusals():
    pair = _smooth_cant_pair()
    rail = pair.left
    cable = rail.to_ancf(5.0)
    assert not isinstance(cable, ancf.BeamMesh)
    assert_allclose(rail.to_ancf(5.0, element="cable").q, cable.q, atol=0)
    with pytest.raises(TrackError, match="element 'shell'"):
        rail.to_ancf(5.0, element="shell")
    with pytest.raises(GeometryError, match="order 5"):
        rail.to_ancf(5.0, order=5, element="beam")


def test_to_ancf_beam_at_kinks_has_joints_with_the_one_sided_profile_frames():
    """The ends of a linear cant ramp are kinks of the rails: the beam has a joint there
    whose two nodes carry the exact one-sided tangents and profile frames."""
    kinked = RailPair(Alignment([Line(20.0), Spiral(40.0, 0.0, 1 / 300.0), Arc(20.0, 1 / 300.0)],
                                cant=[Cant(20.0, 0.0, 0.0, 0.0, 0.0),
                                      Cant.superelevation(40.0, 0.0, 0.1, "right"),
                                      Cant.superelevation(20.0, 0.1, 0.1, "right")]))
    for rail in kinked:
        mesh = rail.to_ancf(5.0, c2=False, element="beam")
        assert_allclose(rail.station(mesh.x[mesh.joints]), [20.0, 60.0], atol=1e-9)
        assert mesh.continuity[mesh.continuity == 0].size == 2
        for i in mesh.joints:
            u = float(rail.station(mesh.x[i]))
            for node, side in ((i, -1.0), (i + 1, 1.0)):
                P = rail.profile_frame(u + side * 1e-7)  # the one-sided exact frame
                assert_allclose(mesh.r_y[node], P[:, 1], atol=1e-6)
                assert_allclose(mesh.r_z[node], P[:, 2], atol=1e-6)
            # a real kink of the frame (here of the tangent and up axis: the rail's rise
            # rate jumps), not round-off
            assert np.linalg.norm(mesh.r_z[i + 1] - mesh.r_z[i]) > 1e-5
        # the rigid joints carry the rail across the kinks: clamped at both ends under a small
        # gravity it sags as the clamped-clamped beam q x^2 (L - x)^2 / (24 EI) (straight-beam
        # theory; the rail's plan curvature, (40 / 300)^2, explains the remaining ~1 %)
        sec = ancf.Section.rectangle(0.07, 0.15, E=2.1e11, nu=0.3, rho=7850)
        g = 9.81e-4
        res = ancf.solve_static(ancf.Model(mesh, sec).clamp(0).clamp(-1).gravity(g), steps=1)
        L = mesh.x[-1]
        ref = sec.rho * sec.A * g * mesh.x**2 * (L - mesh.x) ** 2 / (24 * sec.E * sec.I_y)
        assert np.abs(res.mesh.r[:, 2] - mesh.r[:, 2] + ref).max() < 2e-2 * ref.max()
        # the c2 beam of the rail: a C2 model leaves it in place (chains end at the joints)
        c2 = rail.to_ancf(5.0, element="beam")
        assert np.abs(ancf.Model(c2, sec, c2=True).mesh.q - c2.q).max() < 1e-10


def test_rail_surface_over_a_beam_rail_converges_to_the_exact_surface():
    from track.beam_rail import BeamRailSweep
    from track.profiles import RailProfile
    from track.surface import RailSurface

    pair = _smooth_cant_pair()
    rail = pair.right
    prof = RailProfile.uic60()
    exact = RailSurface(rail, prof)
    u = np.repeat(np.linspace(1.0, 119.0, 61), 3)
    s = np.tile(np.array([0.2, 0.5, 0.8]) * prof.length, 61)
    hs, err = [4.0, 2.0, 1.0], []
    for h in hs:
        surf = RailSurface(BeamRailSweep.from_rail(rail, h, c2=True), prof)
        err.append(np.abs(surf.point(u, s) - exact.point(u, s)).max())
    assert np.polyfit(np.log(hs), np.log(err), 1)[0] > 1.8
    assert err[-1] < 1e-5


def test_beam_rails_of_the_default_track():
    """The built-in default track (linear cant ramps: four kinks per rail, two C1
    breakpoints): beam rails with joints whose profile frames, surfaces and B-splines follow
    the exact rail."""
    from track.beam_rail import BeamRailSweep
    from track.profiles import RailProfile
    from track.scenarios import default_alignment
    from track.surface import RailSurface

    pair = RailPair(default_alignment())
    prof = RailProfile.uic60()
    u = np.linspace(1.0, 579.0, 800)
    s = np.full(u.size, 0.03)
    for rail in pair:
        mesh = rail.to_ancf(10.0, element="beam")
        assert mesh.joints.size == 4 and mesh.c1_nodes.size == 2
        sw = BeamRailSweep(mesh, rail)
        assert np.abs(sw.sweep(u, 0).frame - rail.profile_frame(u)).max() < 5e-6
        surf, exact = RailSurface(sw, prof), RailSurface(rail, prof)
        assert np.abs(surf.point(u, s) - exact.point(u, s)).max() < 5e-6
        sp = mesh.to_bspline()
        x = np.linspace(0.0, mesh.x[-1], 3001)
        assert np.abs(sp["r"](x) - mesh.evaluate(x)).max() < 1e-12 * np.abs(mesh.r).max()
        assert np.abs(sp["r_z"](x) - mesh.evaluate_gradient(x, "z")).max() < 1e-14
        inner, counts = np.unique(sp["r"].t[4:-4], return_counts=True)
        assert (counts == 3).sum() == 4 and (counts == 2).sum() == 2
