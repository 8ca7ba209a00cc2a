"""Tests of contact.creepage: rigid wheelset kinematics against closed forms and track geometry."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact.creepage import (
    contact_frames, creepages, rolling_moment, solve_pitch_rate, wheelset_velocity,
)
from contact.errors import CreepError
from contact.kalker import linear_forces
from track.alignment import Alignment, Arc, Cant, Spiral
from track.rails import RailPair

R0, E0, V = 0.46, 0.75, 12.0


def _conical_contacts(gamma_l, gamma_r, r_l, r_r):
    """Contacts straight below the wheel centres of a wheelset at the origin (track = global)."""
    c = np.array([0.0, 0.0, R0])
    P = np.array([[0.0, E0, R0 - r_l], [0.0, -E0, R0 - r_r]])
    # normals tilted towards the track centre by the contact angle (wheel flanges inside)
    n = np.array([[0.0, -np.sin(gamma_l), np.cos(gamma_l)],
                  [0.0, np.sin(gamma_r), np.cos(gamma_r)]])
    return c, P, contact_frames(n, np.eye(3))


def test_frames_are_orthonormal_and_right_handed(rng=np.random.default_rng(3)):
    n = rng.normal(size=(20, 3))
    n[:, 2] = np.abs(n[:, 2]) + 0.5
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    F = contact_frames(n, q)
    for f, ni in zip(F, n):
        assert_allclose(f.T @ f, np.eye(3), atol=1e-14)
        assert_allclose(np.linalg.det(f), 1.0, rtol=1e-14)
        assert_allclose(f[:, 2], ni / np.linalg.norm(ni), rtol=1e-14)
        assert f[:, 0] @ q[:, 0] > 0
    Fm = contact_frames(n, q, direction=-1.0)
    assert_allclose(Fm[:, :, :2], -F[:, :, :2], atol=1e-15)
    assert_allclose(Fm[:, :, 2], F[:, :, 2], atol=1e-15)


def test_straight_track_only_rolling_radius_terms():
    # zero yaw and lateral velocity, pitch rate V / R0: eta = 0, xi = 1 - r / R0, and the
    # spin of the inclined contact phi = -sin(gamma) / R0 on the left (n tilted to -j)
    gl, gr, rl, rr = 0.05, 0.03, 0.462, 0.457
    c, P, F = _conical_contacts(gl, gr, rl, rr)
    v, w = wheelset_velocity(np.eye(3), V, pitch_rate=V / R0)
    cr = creepages(P, F, c, v, w)
    assert_allclose(cr.eta, 0.0, atol=1e-15)
    assert_allclose(cr.xi, [1 - rl / R0, 1 - rr / R0], rtol=1e-13)
    assert_allclose(cr.phi, [-np.sin(gl) / R0, np.sin(gr) / R0], rtol=1e-13)
    # flat contacts at the nominal radius: everything vanishes
    c, P, F = _conical_contacts(0.0, 0.0, R0, R0)
    cr = creepages(P, F, c, v, w)
    assert_allclose([cr.xi, cr.eta, cr.phi], 0.0, atol=1e-15)


def test_lateral_velocity_and_yaw_rate():
    c, P, F = _conical_contacts(0.0, 0.0, R0, R0)
    ydot, psidot = 0.05, 0.02
    v, w = wheelset_velocity(np.eye(3), V, lateral_rate=ydot, yaw_rate=psidot, pitch_rate=V / R0)
    cr = creepages(P, F, c, v, w, V=V)  # default V = |velocity| includes the lateral rate
    assert_allclose(cr.xi, [-psidot * E0 / V, psidot * E0 / V], rtol=1e-13)
    assert_allclose(cr.eta, ydot / V, rtol=1e-13)
    assert_allclose(cr.phi, psidot / V, rtol=1e-13)


def test_yaw_angle_gives_lateral_creepage():
    psi = 3e-3
    axle = np.array([-np.sin(psi), np.cos(psi), 0.0])
    c = np.array([0.0, 0.0, R0])
    P = c + np.array([[-np.sin(psi) * E0, np.cos(psi) * E0, -R0],
                      [np.sin(psi) * E0, -np.cos(psi) * E0, -R0]])
    F = contact_frames([[0, 0, 1.0]] * 2, np.eye(3))
    v, w = wheelset_velocity(np.eye(3), V, pitch_rate=V / R0, axle=axle)
    cr = creepages(P, F, c, v, w)
    assert_allclose(cr.xi, 1 - np.cos(psi), atol=1e-15)
    assert_allclose(cr.eta, -np.sin(psi), rtol=1e-13)


def _curve_case(alignment, u):
    """One wheelset state on both rails: exact profile frames and the shared track frame."""
    rails = RailPair(alignment)
    A = alignment.frame(u)
    kappa = float(alignment.curvature(u))
    P = np.stack([rails.left.position(u), rails.right.position(u)])
    c = 0.5 * (P[0] + P[1]) + R0 * A[:, 2]
    # the wheelset follows the track: yaw rate V kappa, roll rate V dphi/du
    dphi = alignment.euler(u, der=1)[2]
    v, w = wheelset_velocity(A, V, yaw_rate=V * kappa, roll_rate=V * float(dphi),
                             pitch_rate=V / R0)
    Pf = np.stack([rails.left.profile_frame(u), rails.right.profile_frame(u)])
    exact = creepages(P, contact_frames(Pf[:, :, 2], Pf), c, v, w)
    shared = creepages(P, contact_frames(np.stack([A[:, 2]] * 2), A), c, v, w)
    return rails, Pf, A, w, exact, shared


def test_circular_curve_exact_equals_shared_geometry():
    a = Alignment([Arc(300.0, 1 / 500)],
                  cant=[Cant.superelevation(300.0, 0.12, 0.12, side="right")])
    for u in (20.0, 150.0, 280.0):
        *_, exact, shared = _curve_case(a, u)
        for f in ("xi", "eta", "phi"):
            assert_allclose(getattr(exact, f), getattr(shared, f), atol=1e-14)


def test_spiral_exact_differs_from_shared_geometry():
    a = Alignment([Spiral(100.0, 0.0, 1 / 300)],
                  cant=[Cant.superelevation(100.0, 0.0, 0.15, side="right")])
    rails, Pf, A, w, exact, shared = _curve_case(a, 50.0)
    # the spin sees the pitched normal k_p = -sin(beta) t + cos(beta) k of each rail
    beta = np.array([rails.left.pitch(50.0), rails.right.pitch(50.0)])
    assert np.all(np.abs(beta) > 1e-4)
    dphi = (-np.sin(beta) * (w @ A[:, 0]) + (np.cos(beta) - 1) * (w @ A[:, 2])) / V
    assert_allclose(exact.phi - shared.phi, dphi, rtol=1e-6, atol=1e-15)
    assert np.all(np.abs(exact.phi - shared.phi) > 1e-7)


def test_pitch_rate_for_zero_rolling_moment_linear_theory():
    # linear theory, equal ellipses: sum r_i (V - w r_i) = 0 -> w = V sum r / sum r^2
    rl, rr = 0.463, 0.455
    c, P, F = _conical_contacts(0.0, 0.0, rl, rr)
    v, w = wheelset_velocity(np.eye(3), V)

    def forces(xi, eta, phi):
        return linear_forces(xi, eta, phi, 6e-3, 5e-3)

    rate, cr = solve_pitch_rate(P, F, c, v, w, [0, 1.0, 0], forces)
    assert_allclose(rate, V * (rl + rr) / (rl**2 + rr**2), rtol=1e-10)
    Fx, Fy, Mz = forces(cr.xi, cr.eta, cr.phi)
    assert abs(rolling_moment(P, F, c, [0, 1.0, 0], Fx, Fy, Mz)) < 1e-6 * np.abs(Fx).max()
    assert cr.xi[0] < 0 < cr.xi[1]


def test_bad_input():
    F = contact_frames([[0, 0, 1.0]], np.eye(3))
    with pytest.raises(CreepError, match="nan"):
        creepages([[0, 0, np.nan]], F, [0, 0, 0.46], [10.0, 0, 0], [0, 20, 0])
    with pytest.raises(CreepError, match="nan"):
        wheelset_velocity(np.eye(3), 10.0, yaw_rate=np.nan)
    with pytest.raises(CreepError, match="V must"):
        creepages([[0, 0, 0.0]], F, [0, 0, 0.46], [0.0, 0, 0], [0, 0, 0])
    with pytest.raises(CreepError, match="parallel"):
        contact_frames([[1.0, 0, 0]], np.eye(3))
    with pytest.raises(CreepError, match="shape"):
        creepages([[0, 0, 0.0]], np.eye(3), [0, 0, 0.46], [10.0, 0, 0], [0, 0, 0])
    with pytest.raises(CreepError, match="direction"):
        contact_frames([[0, 0, 1.0]], np.eye(3), direction=2.0)
