"""Tests of contact.equilibrium: rigid contact, Hertz loads shared by penetration.

References: the Hertz approach of a single contact (contact.hertz, elliptic integrals) for the
load N = Q / cos(delta); force balance per wheel; symmetry of a centred symmetric wheelset;
the Manchester benchmark geometry (S1002 on UIC60 1:40) for two-point contact.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact import hertz
from contact.equilibrium import Material, equilibrium, normal_contact, rigid_contact
from contact.errors import LoadError, MaterialError
from contact.search import wheelset_contacts
from contact.wheels import WheelProfile, Wheelset, WheelsetPose
from tests.contact.test_search import STATION, TAPER, crown_rail, section_for


@pytest.fixture(scope="module")
def conical():
    ws = Wheelset(WheelProfile.conical(TAPER), WheelProfile.conical(TAPER), radius=0.46,
                  pose=WheelsetPose(station=STATION))
    return ws, section_for(crown_rail(half_width=0.035))


def test_rigid_contact_touches_both_wheels(conical):
    ws, sec = conical
    pose, cs = rigid_contact(ws, sec, WheelsetPose(station=STATION, y=0.003))
    for side in ("left", "right"):
        assert_allclose(cs[side].gap.min(), 0.0, atol=2e-9)
    # the left wheel rolls on the larger radius: the axle tilts up to the left by about
    # Delta r / (2 e)
    assert_allclose(pose.roll, (2 * TAPER * 0.003) / (2 * ws.taping_line_offset), rtol=0.1)


@pytest.mark.parametrize("y, Q", [(0.0, 1e4), (0.002, (8e3, 12e3))])
def test_single_contact_equilibrium_matches_hertz(conical, y, Q):
    ws, sec = conical
    loads = (Q, Q) if np.isscalar(Q) else Q
    mat = Material(E1=2.1e11, nu1=0.3, E2=2.1e11, nu2=0.3)
    eq = equilibrium(ws, sec, loads, WheelsetPose(station=STATION, y=y), mat)
    for side, q in zip(("left", "right"), loads):
        nc = eq[side]
        on = nc.N > 0
        assert on.sum() == 1
        assert_allclose(nc.vertical_force, q, rtol=2e-6)
        c = nc.contacts
        N = q / np.cos(c.contact_angle[on][0])
        # wheel: cone (1/r_roll cos delta, 0); rail: crown (0, 1/R)
        kw = [np.cos(np.arctan(TAPER)) / c.rolling_radius[on][0], 0.0]
        A, B = hertz.combined_curvatures(kw, [0.0, 1 / 0.3])
        ref = hertz.ellipse(A, B, N, 2.1e11, 0.3, 2.1e11, 0.3)
        assert_allclose(c.penetration[on][0], ref.approach, rtol=1e-5)
        assert_allclose(nc.a[on][0], ref.a, rtol=1e-5)
        assert_allclose(nc.pmax[on][0], ref.pmax, rtol=1e-5)
    if y == 0.0 and np.isscalar(Q):
        assert abs(eq.pose.roll) < 1e-9


@pytest.fixture(scope="module")
def manchester():
    from track.alignment import Alignment, Line
    from track.profiles import RailProfile
    from track.rails import RailPair
    from track.surface import rail_surfaces

    from contact.search import TrackSection

    rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 1.5)
    sec = TrackSection(rail_surfaces(RailPair(Alignment([Line(10.0)])), rail), STATION)
    w = WheelProfile.s1002()
    return Wheelset(w, w, radius=0.46, pose=WheelsetPose(station=STATION)), sec


def test_two_point_contact_shares_the_load(manchester):
    ws, sec = manchester
    mat = Material.from_shear(82e9, 0.28)
    eq = equilibrium(ws, sec, (1e4, 1e4), WheelsetPose(station=STATION, y=-0.005, yaw=-0.012),
                     mat)
    nc = eq["right"]
    on = nc.N > 0
    assert on.sum() == 2  # tread and flange root both carry load
    assert_allclose(nc.vertical_force, 1e4, rtol=2e-6)
    assert_allclose(eq["left"].vertical_force, 1e4, rtol=2e-6)
    c = nc.contacts
    # each contact's load is the Hertz load of its own penetration
    A, B = nc.A[on], nc.B[on]
    N = hertz.load_from_approach(A, B, c.penetration[on], mat.E1, mat.nu1, mat.E2, mat.nu2)
    assert_allclose(nc.N[on], N, rtol=1e-12)
    # the flange-root contact is steeper than the tread contact
    assert c.contact_angle[on][-1] > c.contact_angle[on][0] + np.radians(5.0)


def test_bad_loads_and_materials(conical):
    ws, sec = conical
    with pytest.raises(LoadError, match="-1"):
        equilibrium(ws, sec, (1e4, -1.0))
    with pytest.raises(LoadError):
        equilibrium(ws, sec, (np.nan, 1e4))
    with pytest.raises(MaterialError, match="0.6"):
        Material(nu1=0.6)
    with pytest.raises(MaterialError):
        Material(E2=0.0)
    with pytest.raises(MaterialError):
        Material.from_shear(82e9, -1.0)


def test_unloaded_contacts_have_zero_force(conical):
    ws, sec = conical
    cs = wheelset_contacts(ws, sec, WheelsetPose(station=STATION, z=0.01))  # lifted
    nc = normal_contact(cs["left"])
    assert np.all(nc.N == 0.0) and nc.vertical_force == 0.0


@pytest.mark.parametrize("y, yaw", [(-0.003, 0.0), (-0.005, -0.012), (0.0065, 0.0156)])
def test_contact_evaluator_equals_search_plus_hertz(manchester, y, yaw):
    from contact.equilibrium import ContactEvaluator

    ws, sec = manchester
    mat = Material.from_shear(82e9, 0.28)
    pose, _ = rigid_contact(ws, sec, WheelsetPose(station=STATION, y=y, yaw=yaw))
    pose = WheelsetPose(**{**pose.__dict__, "z": pose.z - 4e-5})
    rows, counts = ContactEvaluator(ws, sec, mat).evaluate(pose)
    C = ContactEvaluator.columns
    cs = wheelset_contacts(ws, sec, pose)
    for w, side in enumerate(("left", "right")):
        nc = normal_contact(cs[side], mat, yaw)
        r = rows[w, : counts[w]]
        r = r[np.argsort(-r[:, C["yw"]])]  # field side first, as ContactSet
        assert_allclose(r[:, C["yw"]], cs[side].wheel_y, atol=1e-15)
        assert_allclose(r[:, C["pen"]], cs[side].penetration, atol=1e-15)
        assert_allclose(r[:, C["n"]], nc.N, rtol=1e-10, atol=1e-9)
        assert_allclose(r[:, C["sa"]], nc.a, rtol=1e-10, atol=1e-15)
        assert_allclose(r[:, C["sb"]], nc.b, rtol=1e-10, atol=1e-15)
        assert_allclose(r[:, C["pmax"]], nc.pmax, rtol=1e-10, atol=1e-3)


# ---------------------------------------------------------------------- creep fast path
def _manchester_setup():
    from track.alignment import Alignment, Line
    from track.profiles import RailProfile
    from track.rails import RailPair
    from track.surface import rail_surfaces

    from contact.search import TrackSection
    from contact.wheels import WheelProfile, Wheelset, WheelsetPose

    rails = RailPair(Alignment([Line(10.0)]))
    rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 2 * rails.left.half_gauge)
    section = TrackSection(rail_surfaces(rails, rail), 5.0)
    wheel = WheelProfile.s1002()
    ws = Wheelset(wheel, wheel, back_to_back=1.360, flange_back=-0.070, radius=0.46,
                  pose=WheelsetPose(station=5.0))
    return ws, section


@pytest.mark.parametrize("shift, solve, direction", [(5e-3, True, -1.0), (2e-3, False, 1.0)])
def test_evaluate_creep_equals_step_by_step(shift, solve, direction):
    from contact.creep import fastsim, to_track
    from contact.creepage import contact_frames, creepages, solve_pitch_rate, wheelset_velocity
    from contact.equilibrium import ContactEvaluator, Material, equilibrium
    from contact.wheels import WheelsetPose

    ws, sec = _manchester_setup()
    mat = Material.from_shear(82e9, 0.28)
    pose = WheelsetPose(station=5.0, y=-shift, yaw=-2.4 * shift)
    eq = equilibrium(ws, sec, (1e4, 1e4), pose, mat)
    V, ydot, psidot, mu = 3.0, 0.01, 0.02, 0.3
    rate0 = None if solve else 1.01 * V / 0.46
    ev = ContactEvaluator(ws, sec, mat)
    r = ev.evaluate_creep(eq.pose, V, lateral_rate=ydot, yaw_rate=psidot, pitch_rate=rate0,
                          mu=mu, nx=16, ny=12, direction=direction)
    # step by step with the public functions, loaded contacts of both wheels
    P, n, R, a, b, N, idx = [], [], [], [], [], [], []
    for w, s in enumerate(("left", "right")):
        nc = eq[s]
        for k in range(len(nc.contacts)):
            if nc.N[k] > 0:
                P.append(nc.contacts.position[k])
                n.append(nc.contacts.normal[k])
                R.append(sec.rails[s].profile_frame)
                a.append(nc.a[k])
                b.append(nc.b[k])
                N.append(nc.N[k])
                # the evaluator's row of the same contact (rows are by gap, not by position)
                j = np.argmin(np.abs(r.rows[w, :r.counts[w], ev.columns["yw"]]
                                     - nc.contacts.wheel_y[k]))
                idx.append((w, j))
    P, n, a, b, N = map(np.array, (P, n, a, b, N))
    F = contact_frames(n, np.array(R), direction=direction)
    axle = sec.A @ eq.pose.rotation()[:, 1]
    c = sec.R + sec.A @ np.array([0.0, eq.pose.y, 0.46 + eq.pose.z])
    v, om = wheelset_velocity(sec.A, V, lateral_rate=ydot, yaw_rate=psidot)
    G, nu = mat.kalker_constants

    def forces(xi, eta, phi):
        f = fastsim(xi, eta, phi, a, b, N, mu, G, nu, nx=16, ny=12)
        return f.Fx, f.Fy, f.Mz

    if solve:
        rate, _ = solve_pitch_rate(P, F, c, v, om, axle, forces, V=V)
    else:
        rate = rate0
    cr = creepages(P, F, c, v, om + rate * axle, V)
    f = fastsim(cr.xi, cr.eta, cr.phi, a, b, N, mu, G, nu, nx=16, ny=12)
    force, moment = to_track(f, N, np.einsum("ji,mjk->mik", sec.A, F))
    assert_allclose(r.pitch_rate, rate, rtol=1e-10)
    w_, j_ = np.array(idx).T
    assert_allclose(r.N[w_, j_], N, rtol=1e-10)
    assert_allclose(r.points[w_, j_], P, atol=1e-12)
    assert_allclose(r.frames[w_, j_], F, atol=1e-12)
    for got, want in ((r.xi, cr.xi), (r.eta, cr.eta), (r.phi * 0.46, cr.phi * 0.46)):
        assert_allclose(got[w_, j_], want, atol=1e-11)
    for got, want in ((r.Fx, f.Fx), (r.Fy, f.Fy)):
        assert_allclose(got[w_, j_], want, rtol=1e-7, atol=1e-6)
    assert_allclose(r.Mz[w_, j_], f.Mz, rtol=1e-7, atol=1e-9)
    assert_allclose(r.force_track[w_, j_], force, rtol=1e-7, atol=1e-6)
    assert_allclose(r.moment_track[w_, j_], moment, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("kw", [dict(V=0.0), dict(V=np.nan), dict(mu=-0.1), dict(nx=0),
                                dict(bound="box"), dict(flexibility="x"), dict(direction=2.0),
                                dict(yaw_rate=np.inf)])
def test_evaluate_creep_bad_input(kw):
    from contact.equilibrium import ContactEvaluator
    from contact.errors import CreepError

    ws, sec = _manchester_setup()
    ev = ContactEvaluator(ws, sec)
    args = dict(V=2.0) | kw
    with pytest.raises(CreepError):
        ev.evaluate_creep(ws.pose, **args)


def test_evaluate_creep_without_load_needs_a_pitch_rate():
    """Lifted 1 mm off the rails: no contact carries load, so free rolling is undefined; with a
    given pitch rate the creepages are still reported and the forces are zero."""
    from dataclasses import replace

    from contact.equilibrium import ContactEvaluator, rigid_contact
    from contact.errors import NoContactError

    ws, sec = _manchester_setup()
    pose, _ = rigid_contact(ws, sec)
    lifted = replace(pose, z=pose.z + 1e-3)
    ev = ContactEvaluator(ws, sec)
    with pytest.raises(NoContactError):
        ev.evaluate_creep(lifted, 2.0)
    r = ev.evaluate_creep(lifted, 2.0, pitch_rate=2.0 / 0.46)
    for w in range(2):
        k = r.counts[w]
        assert k >= 1
        assert_allclose(r.N[w, :k], 0.0, atol=0.0)
        assert_allclose(r.Fx[w, :k], 0.0, atol=0.0)
        # creepage of the wheel at the rail point, rho + gap below the axle (rolling at
        # V / 0.46): xi = 1 - (rho + gap) / 0.46
        rho = r.rows[w, :k, ev.columns["rho"]]
        gap = r.rows[w, :k, ev.columns["gap"]]
        assert_allclose(r.xi[w, :k], 1.0 - (rho + gap) / 0.46, atol=2e-6)
