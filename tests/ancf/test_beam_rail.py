"""A rail as a Beam3243 mesh: the rail sweep from the beam's own section gradients."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from track.alignment import Alignment, Arc, Line
from track.beam_rail import BeamRailSweep
from track.rails import RailPair, RailSweep


def _rail():
    return RailPair(Alignment([Arc(60.0, 1 / 150.0)])).left


def test_protocol_and_convergence_to_the_exact_rail():
    rail = _rail()
    u = np.linspace(0.5, 59.5, 41)
    errs = []
    hs = [8.0, 4.0, 2.0]
    for h in hs:
        sw = BeamRailSweep.from_rail(rail, h)
        assert isinstance(sw, RailSweep)
        got, ref = sw.sweep(u), rail.sweep(u)
        errs.append(np.abs(got.frame - ref.frame).max())
        assert np.abs(got.position - ref.position).max() < 1e-3 * h**4
    order = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert order > 1.8  # linear section field: second order frames


def test_frame_derivatives_match_finite_differences():
    sw = BeamRailSweep.from_rail(_rail(), 5.0)
    u = np.array([1.3, 7.7, 21.1])  # inside elements
    h = 1e-5
    s0, sp, sm = sw.sweep(u), sw.sweep(u + h), sw.sweep(u - h)
    assert_allclose(s0.frame_u, (sp.frame - sm.frame) / (2 * h), atol=1e-7)
    assert_allclose(s0.frame_uu, (sp.frame_u - sm.frame_u) / (2 * h), atol=1e-6)
    assert_allclose(s0.position_uu, (sp.position_u - sm.position_u) / (2 * h), atol=1e-7)


def test_twisted_beam_rotates_the_profile_frame():
    """A torque at the free end twists the rail: the profile frame turns about the tangent by
    the Saint-Venant angle T x / (G J) (small load, straight rail)."""
    rail = RailPair(Alignment([Line(30.0)])).left
    sw0 = BeamRailSweep.from_rail(rail, 3.0)
    sec = ancf.Section.rectangle(0.07, 0.15, E=2.1e11, nu=0.3, rho=7850)
    t0 = sw0.mesh.r_x[-1] / np.linalg.norm(sw0.mesh.r_x[-1])
    Mt = 50.0
    m = ancf.Model(sw0.mesh, sec).clamp(0).end_moment(-1, Mt * t0)
    sw = BeamRailSweep(ancf.solve_static(m, steps=1).mesh, rail)
    u = np.array([15.0, 30.0])
    F0, F = sw0.sweep(u, 0).frame, sw.sweep(u, 0).frame
    ang = np.arctan2(np.einsum("ij,ij->i", F[:, :, 1], F0[:, :, 2]),
                     np.einsum("ij,ij->i", F[:, :, 1], F0[:, :, 1]))
    x = sw0.mesh.arc_length(np.array([15.0, 30.0]))
    assert_allclose(ang, Mt * x / (sec.G * sec.J), rtol=1e-3)


# ----------------------------------------------------------------------------- spiral with cant
def _spiral_rail(side="left"):
    """Line - clothoid with a Bloss cant ramp - arc on a 1 % grade: C1 breakpoints at 20 and
    80 m (smooth cant law: no kinks), a rail that curves, pitches and rolls."""
    from track.alignment import Cant, Grade, Spiral

    al = Alignment([Line(20.0), Spiral(60.0, 0.0, 1 / 300.0, law="bloss"), Arc(40.0, 1 / 300.0)],
                   vertical=[Grade(120.0, 0.01)],
                   cant=[Cant(20.0, 0.0, 0.0, 0.0, 0.0),
                         Cant.superelevation(60.0, 0.0, 0.15, "right", law="bloss"),
                         Cant.superelevation(40.0, 0.15, 0.15, "right")])
    return RailPair(al).rail(side)


def test_spiral_with_cant_frame_from_the_beam_converges_to_the_exact_profile_frame():
    """The profile frame built from the beam's own gradients (c2 beam of to_ancf(element=
    "beam")) against the exact rail's profile frame (track frame with cant, pitched to the
    rail tangent): second order in the element length (r_y linear per element), tangent
    column third order (measured 1.89 and 2.91 over h = 8..1 m; 2.0e-5 at 1 m)."""
    rail = _spiral_rail()
    u = np.linspace(0.3, 119.7, 397)
    hs = [8.0, 4.0, 2.0, 1.0]
    e_frame, e_t, e_node = [], [], []
    for h in hs:
        mesh = rail.to_ancf(h, c2=True, element="beam")
        assert isinstance(mesh, ancf.BeamMesh)
        sw = BeamRailSweep(mesh, rail)
        got, ref = sw.sweep(u, 0).frame, rail.profile_frame(u)
        e_frame.append(np.abs(got - ref).max())
        e_t.append(np.abs(got[:, :, 0] - ref[:, :, 0]).max())
        un = rail.station(mesh.x)
        e_node.append(np.abs(sw.sweep(un, 0).frame - rail.profile_frame(un)).max())
    p_frame = np.polyfit(np.log(hs), np.log(e_frame), 1)[0]
    p_t = np.polyfit(np.log(hs), np.log(e_t), 1)[0]
    assert 1.8 < p_frame < 2.5
    assert p_t > 2.7
    assert e_frame[-1] < 3e-5
    # at the nodes only the tangent of the C2 fit differs from the rail's: fourth order
    assert np.polyfit(np.log(hs), np.log(e_node), 1)[0] > 3.5
    assert e_node[-1] < 3e-9


@pytest.mark.parametrize("c2", [False, True])
def test_bent_and_twisted_rail_frame_follows_the_beam(c2):
    """A straight rail clamped at 0 under a lateral tip force and a torque: the sweep's frame
    turns about the tangent by the Saint-Venant angle M x / (G J) and its tangent by the
    cantilever slope F x (2 L - x) / (2 E I_z); the rail point deflects by F L^3 / (3 E I_z) +
    F L / (k G A) (small loads: linear range)."""
    L = 30.0
    rail = RailPair(Alignment([Line(L)])).left
    sw0 = BeamRailSweep.from_rail(rail, 1.5, c2=c2)
    sec = ancf.Section.rectangle(0.07, 0.15, E=2.1e11, nu=0.3, rho=7850)
    mesh0 = sw0.mesh
    t0 = mesh0.r_x[-1] / np.linalg.norm(mesh0.r_x[-1])
    ey0 = mesh0.r_y[-1]
    Mt, F = 40.0, 0.5
    m = ancf.Model(mesh0, sec, c2=c2).clamp(0).end_moment(-1, Mt * t0).point_force(-1, F * ey0)
    sw = BeamRailSweep(ancf.solve_static(m, steps=1).mesh, rail)
    x = np.array([7.5, 15.0, 30.0])
    F0, F1 = sw0.sweep(x, 0).frame, sw.sweep(x, 0).frame
    twist = np.arctan2(np.einsum("ij,ij->i", F1[:, :, 1], F0[:, :, 2]),
                       np.einsum("ij,ij->i", F1[:, :, 1], F0[:, :, 1]))
    assert_allclose(twist, Mt * x / (sec.G * sec.J), rtol=1e-5)
    slope = np.einsum("ij,ij->i", F1[:, :, 0], F0[:, :, 1])
    EI = sec.E * sec.I_z
    assert_allclose(slope, F * x * (2 * L - x) / (2 * EI), rtol=2e-3)
    w = (sw.sweep(L, 0).position - sw0.sweep(L, 0).position) @ ey0
    assert w == pytest.approx(F * L**3 / (3 * EI) + F * L / (sec.k_y * sec.G * sec.A), rel=2e-3)
