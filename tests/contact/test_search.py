"""Tests of contact.search: locus (planar) search, full 3D search, multiple contact points.

References: the conical wheel on a circular rail head (closed form: the rail contact point is
where the rail slope equals the cone slope, Delta r = 2 tan(gamma) y); a brute-force numpy
minimum of the gap on a fine grid; mirror symmetry of a symmetric wheelset on straight track.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact.errors import NoContactError
from contact.search import TrackSection, search_3d, wheelset_contacts
from contact.wheels import WheelProfile, Wheelset, WheelsetPose
from track.alignment import Alignment, Arc, Line
from track.profiles import RailProfile
from track.rails import RailPair
from track.surface import rail_surfaces

R_HEAD = 0.3
TAPER = 0.05
STATION = 5.0


def crown_rail(radius=R_HEAD, half_width=0.03, n=601):
    """A circular rail head through the origin (the closed-form reference)."""
    y = np.linspace(-half_width, half_width, n)
    return RailProfile(np.c_[y, np.sqrt(radius**2 - y**2) - radius], name="crown arc")


def section_for(rail, horizontal=None, station=STATION):
    al = Alignment(horizontal or [Line(10.0)])
    return TrackSection(rail_surfaces(RailPair(al), rail), station)


@pytest.fixture(scope="module")
def conical_case():
    ws = Wheelset(WheelProfile.conical(TAPER), WheelProfile.conical(TAPER), radius=0.46,
                  pose=WheelsetPose(station=STATION))
    return ws, section_for(crown_rail())


@pytest.fixture(scope="module")
def s1002_case():
    rails = RailPair(Alignment([Line(10.0)]))
    rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 1.5)
    w = WheelProfile.s1002()
    ws = Wheelset(w, w, radius=0.46, pose=WheelsetPose(station=STATION))
    return ws, TrackSection(rail_surfaces(rails, rail), STATION), rail


@pytest.mark.parametrize("y", [-0.004, -0.001, 0.0, 0.0025, 0.004])
def test_conical_wheel_on_crown_closed_form(conical_case, y):
    ws, sec = conical_case
    cs = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, y=y))
    # rail slope equals the cone slope, on the gauge side of the crown; the position of a
    # gap minimum is defined to ~sqrt(eps * R) (the gap is quadratic there)
    y_star = -R_HEAD * np.sin(np.arctan(TAPER))
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        c = cs[side]
        assert len(c) == 1
        assert_allclose(c.rail_y, y_star, atol=2e-8)
        assert_allclose(c.wheel_y, y_star - sgn * y, atol=2e-8)
        assert_allclose(c.contact_angle, np.arctan(TAPER), atol=5e-8)
        assert_allclose(c.rolling_radius, 0.46 - TAPER * (y_star - sgn * y), atol=1e-9)
        # gap: wheel height at the contact minus the rail height there (z = 0 pose)
        z_w = TAPER * (y_star - sgn * y)
        z_r = np.sqrt(R_HEAD**2 - y_star**2) - R_HEAD
        assert_allclose(c.gap, z_w - z_r, atol=1e-11)
        assert_allclose(c.rail_curvatures[0], [0.0, 1.0 / R_HEAD], rtol=1e-6, atol=1e-9)
        assert_allclose(c.wheel_curvatures[0, 0], np.cos(np.arctan(TAPER)) / c.rolling_radius[0],
                        rtol=1e-12)
        assert_allclose(c.wheel_curvatures[0, 1], 0.0, atol=1e-6)
    dr = cs["left"].rolling_radius[0] - cs["right"].rolling_radius[0]
    assert_allclose(dr, 2 * TAPER * y, atol=2e-9)


def naive_planar_gap(ws, rail, y_shift, side, dy=2e-7):
    """Brute force: the lowest vertical gap over the wheel points (zero roll), on a 10 um grid
    over the whole profile, then on a ``dy`` grid around the best coarse point."""
    w = ws.profile(side)
    lo, hi = w.graph_range
    sgn = 1.0 if side == "left" else -1.0
    rlo, rhi = rail.graph_range

    def lowest(yw):
        Y = yw + sgn * y_shift
        m = (Y > rlo) & (Y < rhi)
        g = w.z(yw[m]) - rail.z(Y[m])
        k = int(np.argmin(g))
        return yw[m][k], g[k]

    y0, _ = lowest(np.arange(lo, hi, 1e-5))
    return lowest(np.arange(max(lo, y0 - 2e-5), min(hi, y0 + 2e-5), dy))


@pytest.mark.parametrize("y", [-0.003, 0.0015])
def test_planar_search_matches_brute_force(s1002_case, y):
    ws, sec, rail = s1002_case
    cs = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, y=y))
    for side in ("left", "right"):
        c = cs[side]
        k = c.lowest
        yw_ref, g_ref = naive_planar_gap(ws, rail, y, side)
        assert_allclose(c.gap[k], g_ref, atol=1e-9)
        # position: the gap is flat near its minimum; compare where it is well defined
        if abs(c.contact_angle[k]) > 0.03:
            assert_allclose(c.wheel_y[k], yw_ref, atol=2e-5)


def test_results_mirror_for_mirrored_shift(s1002_case):
    ws, sec, _ = s1002_case
    a = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, y=0.004, yaw=0.002))
    b = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, y=-0.004, yaw=-0.002))
    for f in ("wheel_y", "rail_y", "contact_angle", "rolling_radius", "gap"):
        assert_allclose(getattr(a["left"], f), getattr(b["right"], f), atol=1e-10)
        assert_allclose(getattr(a["right"], f), getattr(b["left"], f), atol=1e-10)


@pytest.mark.parametrize("y, yaw", [(0.002, 0.0), (-0.003, 0.0), (0.002, 0.01),
                                    (-0.003, -0.02)])
def test_locus_and_3d_search_agree_on_straight_track(conical_case, y, yaw):
    ws, sec = conical_case
    # 1 um rigid overlap: the 3D common normal joins a wheel and a rail point that are
    # delta sin(contact angle) apart laterally, the locus reports the vertical overlap
    pose = touching(ws, sec, WheelsetPose(station=STATION, y=y, yaw=yaw), -1e-6)
    loc = wheelset_contacts(ws, sec, pose)
    full = search_3d(ws, sec, pose, loc)
    for side in ("left", "right"):
        assert_allclose(full[side].wheel_y, loc[side].wheel_y, atol=1e-7)
        assert_allclose(full[side].theta, loc[side].theta, atol=1e-8)
        assert_allclose(full[side].longitudinal, loc[side].longitudinal, atol=1e-7)
        assert_allclose(full[side].penetration, loc[side].penetration, atol=1e-11)
        assert_allclose(full[side].contact_angle, loc[side].contact_angle, atol=1e-7)
        assert_allclose(full[side].position, loc[side].position, atol=1e-7)


def touching(ws, sec, pose, gap):
    """Height and roll at which both wheels touch (rigid), then lowered by ``-gap``."""
    from contact.equilibrium import rigid_contact

    p, _ = rigid_contact(ws, sec, pose, roll=True)
    return WheelsetPose(**{**p.__dict__, "z": p.z + gap})


def test_yaw_moves_the_contact_along_the_rail(conical_case):
    ws, sec = conical_case
    psi = 0.01
    c = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, yaw=psi))
    e = ws.taping_line_offset
    # the wheel point (rho sin th, +-(e + y_w), -rho cos th) of the body frame yawed by psi;
    # on the wheel the locus point sits at theta = asin(z_w' tan psi) from the bottom (wheel
    # normal perpendicular to the rail)
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        cs = c[side]
        th = np.arcsin(TAPER * np.tan(psi))
        assert_allclose(cs.theta, sgn * th, rtol=1e-6)
        expect = (cs.rolling_radius * np.sin(sgn * th) * np.cos(psi)
                  - sgn * (e + cs.wheel_y) * np.sin(psi))
        assert_allclose(cs.longitudinal, expect, rtol=1e-9, atol=1e-12)


def test_two_contact_points_at_the_flange_root(s1002_case):
    ws, sec, _ = s1002_case
    # shifting towards the right rail, the flange root comes down onto the gauge corner: the
    # right wheel gets a second gap minimum (tread and flange root) before the contact jumps
    found = None
    for ym in np.arange(4.0, 6.5, 0.1):
        cs = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, y=-ym * 1e-3))
        c = cs["right"]
        if len(c) >= 2:
            found = (ym, c)
            break
    assert found is not None
    ym, c = found
    ang = np.degrees(c.contact_angle)
    assert ang[0] < 10.0 < ang[-1]  # tread first (field side), flange root last
    assert c.wheel_y[0] > c.wheel_y[-1]
    assert 4.0 <= ym <= 6.0


def test_curved_track_planar_and_3d_agree(conical_case):
    ws, _ = conical_case
    sec = section_for(crown_rail(), [Arc(40.0, 1 / 300.0)], station=20.0)
    pose = touching(ws, sec, WheelsetPose(station=20.0, y=0.001), -1e-6)
    loc = wheelset_contacts(ws, sec, pose)
    full = search_3d(ws, sec, pose, loc)
    for side in ("left", "right"):
        # on a 300 m curve the rail cross-section is locally straight to ~1e-7 m
        assert_allclose(full[side].wheel_y, loc[side].wheel_y, atol=2e-6)
        assert_allclose(full[side].penetration, loc[side].penetration, atol=1e-8)


def test_no_contact_raises(conical_case):
    ws, sec = conical_case
    with pytest.raises(NoContactError, match="does not reach"):
        wheelset_contacts(ws, sec, WheelsetPose(station=STATION, y=0.2))


def test_search_on_ancf_rail_surface_converges_to_exact():
    from track.rails import AncfRailSweep
    from track.surface import RailSurface

    from track.alignment import Spiral

    rails = RailPair(Alignment([Spiral(60.0, 0.0, 1 / 250.0), Arc(40.0, 1 / 250.0)]))
    rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 1.5)
    w = WheelProfile.s1002()
    ws = Wheelset(w, w, radius=0.46)
    u = 37.3
    pose = WheelsetPose(station=u, y=-0.003, yaw=0.002, z=-5e-5)

    def contacts(sweeps):
        sec = TrackSection({s: RailSurface(sweeps[s], rail) for s in ("left", "right")}, u)
        return wheelset_contacts(ws, sec, pose)

    exact = contacts({"left": rails.left, "right": rails.right})
    hs, err = [20.0, 10.0, 5.0, 2.5], []
    for h in hs:
        c = contacts({s: AncfRailSweep.from_rail(getattr(rails, s), h) for s in
                      ("left", "right")})
        err.append(max(np.abs(c[s].penetration - exact[s].penetration).max()
                       for s in ("left", "right")))
    order = np.polyfit(np.log(hs), np.log(err), 1)[0]
    assert order > 3.0  # C2 cubic rail mesh: surface error ~h^4
    assert err[-1] < 1e-9
