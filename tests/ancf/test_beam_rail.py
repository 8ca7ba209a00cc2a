"""A rail as a Beam3243 mesh: the rail sweep from the beam's own section gradients."""

import numpy as np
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
