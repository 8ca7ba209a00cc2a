"""Tests of ancf.rotation: rotation-field interpolation against ANCF displacement interpolation.

References: naive Bernstein-form cubic Bezier curves (the Cable3 element with unit nodal
slopes is the Bezier with inner control points ``P + (L/3) t``), closed forms (circle, helix,
the integrated linear heading of a clothoid), scipy (Rotation, quad, Fresnel integrals) and the
theory of each interpolation (orders, objectivity; Crisfield & Jelenic 1999, Proc. R. Soc.
Lond. A 455:1125-1147).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.special import fresnel
from scipy.spatial.transform import Rotation

from ancf import CableMesh, fit, so3
from ancf.errors import AncfError, MeshError, ParameterError
from ancf.rotation import (
    METHODS,
    AlignmentCurve,
    RotationField,
    ancf_mesh,
    as_frames,
    bloss_spiral,
    circular_arc,
    clothoid,
    euler_angles,
    euler_angular_velocity,
    frames_from_euler,
    helix,
    interpolation_errors,
    objectivity,
    rotation_angle,
)

LINEAR = ("euler", "rotvec", "slerp", "cj")


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


def _rotated_nodes(curve, n, Q):
    x = np.linspace(0.0, curve.length, n + 1)
    r, F, om = curve.nodes(x)
    return x, r @ Q.T, Q[None] @ F, om


def _order(ns, errs):
    return -np.polyfit(np.log(ns), np.log(errs), 1)[0]


Q0 = Rotation.from_rotvec([0.4, -0.9, 0.25]).as_matrix()


# ------------------------------------------------------------------ nodal reproduction
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    "curve", [helix(1.3, 0.4, 2.5), bloss_spiral(2.0, 1.2)], ids=["helix", "bloss"]
)
def test_nodal_rotations_reproduced(method, curve):
    x, r, F, om = _rotated_nodes(curve, 5, Q0)
    f = RotationField(x, r, F, method, om)
    ne = f.n_elements
    start = f.element_rotation(np.arange(ne), 0.0)
    end = f.element_rotation(np.arange(ne), 1.0)
    assert rotation_angle(start, F[:-1]).max() < 1e-13
    assert rotation_angle(end, F[1:]).max() < 1e-13
    assert rotation_angle(f.rotation(x), F).max() < 1e-13


def test_quadratic_cj_reproduces_all_three_nodes():
    x, r, F, _ = _rotated_nodes(helix(1.0, 0.7, 3.0), 6, Q0)
    f = RotationField(x, r, F, "cj", nodes_per_element=3)
    assert f.n_elements == 3
    assert rotation_angle(f.rotation(x), F).max() < 1e-13
    assert rotation_angle(f.element_rotation(np.arange(3), 1.0), F[2::2]).max() < 1e-13


def test_quaternion_input_equals_matrix_input():
    x, r, F, om = _rotated_nodes(clothoid(1.0, 2.0), 4, Q0)
    qu = Rotation.from_matrix(F).as_quat()  # scalar-last
    s = np.linspace(0, x[-1], 41)
    for m in METHODS:
        a = RotationField(x, r, F, m, om).rotation(s)
        b = RotationField(x, r, qu, m, om).rotation(s)
        assert_allclose(a, b, rtol=0, atol=1e-14)


# ------------------------------------------------------------------ exact on a circle
@pytest.mark.parametrize("method", LINEAR + ("hermite",))
@pytest.mark.parametrize("n", [1, 3, 7])
def test_linear_rotation_interpolation_exact_on_circle(method, n):
    R, angle = 2.5, 2 * np.pi / 3
    s = np.linspace(0, R * angle, n + 1)
    a = s / R
    r = np.stack([R * np.sin(a), R * (1 - np.cos(a)), np.zeros_like(a)], -1)
    F = Rotation.from_rotvec(a[:, None] * [0, 0, 1]).as_matrix()  # closed-form frames
    f = RotationField(s, r, F, method, omega=np.tile([0, 0, 1 / R], (n + 1, 1)))
    assert f.closure_gap() < 1e-14 * R
    ss = np.linspace(0, s[-1], 301)
    exact = np.stack([R * np.sin(ss / R), R * (1 - np.cos(ss / R)), 0 * ss], -1)
    assert_allclose(f.centreline(ss), exact, rtol=0, atol=2e-14 * R)
    assert_allclose(f.curvature(ss), 1 / R, rtol=1e-13)


@pytest.mark.parametrize("method", METHODS)
def test_branch_unwrapping_on_a_circle_beyond_pi(method):
    # 315 deg of arc: the heading and the rotation vector pass +-pi between nodes
    arc = circular_arc(1.0, 1.75 * np.pi)
    x = np.linspace(0, arc.length, 8)
    r, F, om = arc.nodes(x)
    f = RotationField(x, r, F, method, om)
    assert f.closure_gap() < 1e-14
    s = np.linspace(0, arc.length, 141)
    exact = np.stack([np.sin(s), 1 - np.cos(s), 0 * s], -1)
    assert_allclose(f.centreline(s), exact, rtol=0, atol=1e-14)


def test_exact_on_helix_except_rotation_vector():
    # constant body curvature: SLERP, CJ, Hermite exact; the helix's track angles are linear
    # (psi) and constant (theta), so Euler interpolation is exact too; rotation vectors are not
    a, b = 0.8, 0.3
    c = helix(a, b, 4.0)
    x = np.linspace(0, c.length, 6)
    r, F, om = c.nodes(x)
    s = np.linspace(0, c.length, 151)
    t = s / np.hypot(a, b)
    exact = np.stack([a * np.sin(t), a * (1 - np.cos(t)), b * t], -1)
    for m in METHODS:
        err = np.abs(RotationField(x, r, F, m, om).centreline(s) - exact).max()
        if m == "rotvec":
            assert err > 1e-4
        else:
            assert err < 1e-14


def test_rotvec_and_euler_not_exact_on_a_tilted_circle():
    # the same circle rotated out of the horizontal plane: SLERP/CJ stay exact, the
    # coordinate-based interpolations do not (they are not objective)
    arc = circular_arc(1.0, np.pi / 2)
    x, r, F, om = _rotated_nodes(arc, 4, Q0)
    gaps = {m: RotationField(x, r, F, m, om).closure_gap() for m in METHODS}
    for m in ("slerp", "cj", "hermite"):
        assert gaps[m] < 1e-14
    for m in ("euler", "rotvec"):
        assert gaps[m] > 1e-5


# ------------------------------------------------------------------ ANCF on the circle
def _bezier(p0, t0, p1, t1, L, xi):
    """Naive Bernstein form of the cubic with end points p and unit end slopes t, length L."""
    P = [p0, p0 + L / 3 * t0, p1 - L / 3 * t1, p1]
    xi = np.asarray(xi)[:, None]
    return sum(
        c * xi**k * (1 - xi) ** (3 - k) * Pk for k, (c, Pk) in enumerate(zip((1, 3, 3, 1), P))
    )


@pytest.mark.parametrize("deg, approx", [(45.0, 9.81e-4), (22.5, 6.18e-5), (11.25, 3.87e-6)])
def test_ancf_cubic_circle_radial_error_against_bezier(deg, approx):
    # nodal r and unit tangents of the exact arc, one element per angle
    R = 7.0
    phi = np.radians(deg)
    a = np.array([0.0, phi])
    r = np.stack([R * np.cos(a), R * np.sin(a), 0 * a], -1)
    t = np.stack([-np.sin(a), np.cos(a), 0 * a], -1)
    mesh = CableMesh(R * a, r, t)
    xi = np.linspace(0, 1, 4001)
    p = mesh.evaluate(R * phi * xi)
    err = np.abs(np.linalg.norm(p[:, :2], axis=1) - R).max() / R
    ref = np.abs(np.linalg.norm(_bezier(r[0], t[0], r[1], t[1], R * phi, xi)[:, :2], axis=1) - R)
    assert_allclose(err, ref.max() / R, rtol=1e-9)
    assert_allclose(err, approx, rtol=6e-3)  # h^4: 16x smaller per halving
    # the Hermite displacement curve C_r of the same rotation-based nodes is that mesh
    F = Rotation.from_rotvec((a + np.pi / 2)[:, None] * [0, 0, 1]).as_matrix()
    f = RotationField(R * a, r, F, "slerp")
    assert_allclose(
        f.displacement(np.linspace(0, R * phi, 101), "hermite"),
        mesh.evaluate(np.linspace(0, R * phi, 101)),
        rtol=0,
        atol=1e-13 * R,
    )


def test_interpolation_errors_ancf3_circle_against_bezier():
    arc = circular_arc(1.0, np.pi / 2)
    xi = np.linspace(0, 1, 20001)
    for n in (2, 4, 8):
        phi = arc.angle / n
        a = np.array([0.0, phi])
        r = np.stack([np.sin(a), 1 - np.cos(a), 0 * a], -1)
        t = np.stack([np.cos(a), np.sin(a), 0 * a], -1)
        b = _bezier(r[0], t[0], r[1], t[1], phi, xi)
        ref = np.abs(np.hypot(b[:, 0], b[:, 1] - 1) - 1).max()  # radial error about (0, 1)
        got = interpolation_errors(arc, np.linspace(0, arc.length, n + 1), "ancf3")
        assert_allclose(got["position_error"], ref, rtol=1e-6)


# ------------------------------------------------------------------ one-element clothoid
def test_one_element_clothoid_against_closed_forms():
    c = clothoid(1.0, np.pi / 2)  # curvature linear in s, turning 45 deg over length 1
    x = np.array([0.0, 1.0])
    # exact curve by the Fresnel integrals, dense
    sd = np.linspace(0, 1, 4001)
    aa = np.sqrt(np.pi / (np.pi / 2))
    S, C = fresnel(sd / aa)
    exact = np.stack([aa * C, aa * S, 0 * sd], -1)
    # linear rotation: the heading psi_1 s is integrated to an arc of radius 1/psi_1
    psi1 = np.pi / 4
    end = np.array([np.sin(psi1), 1 - np.cos(psi1), 0.0]) / psi1
    gap = np.linalg.norm(end - exact[-1])
    lin = interpolation_errors(c, x, "slerp", samples=401)
    assert_allclose(lin["closure_gap"], gap, rtol=1e-12)
    assert_allclose(lin["position_error"], gap, rtol=1e-3)  # the largest error is at the end
    assert_allclose(gap, 1.29e-1, rtol=5e-3)
    # cubic ANCF (Bezier with the unit end tangents) at equal parameter
    t0, t1 = np.array([1.0, 0, 0]), np.array([np.cos(psi1), np.sin(psi1), 0])
    bez = _bezier(exact[0], t0, exact[-1], t1, 1.0, sd)
    her = interpolation_errors(c, x, "ancf3", samples=401)
    assert_allclose(
        her["position_error_param"], np.linalg.norm(bez - exact, axis=1).max(), rtol=1e-4
    )
    # the chord of a two-node Reissner element: distance to the dense exact curve
    r, F, _ = c.nodes(x)
    f = RotationField(x, r, F, "slerp")
    s = np.linspace(0, 1, 2001)
    _, d = c.project(f.displacement(s, "lagrange"), s)
    chord = exact[0] + sd[::4, None] * (exact[-1] - exact[0])
    dref = np.linalg.norm(chord[:, None, :] - exact[None, ::2, :], axis=2).min(axis=1).max()
    assert_allclose(d.max(), dref, rtol=1e-4)


# ------------------------------------------------------------------ reference curves
@pytest.mark.parametrize(
    "curve", [clothoid(1.7, 2.2), bloss_spiral(1.3, -1.9)], ids=["clothoid", "bloss"]
)
def test_planar_curve_positions_against_quad(curve):
    # p(s) = int_0^s (cos psi, sin psi); the heading comes from the closed-form frame
    s = np.array([0.0, 0.3, 0.77, 1.0]) * curve.length
    cos_psi = lambda w: float(curve.frame(w)[0, 0])
    sin_psi = lambda w: float(curve.frame(w)[1, 0])
    ex = [
        [
            quad(cos_psi, 0, v, epsabs=1e-15, epsrel=1e-13, limit=200)[0],
            quad(sin_psi, 0, v, epsabs=1e-15, epsrel=1e-13, limit=200)[0],
        ]
        for v in s
    ]
    assert_allclose(curve.position(s)[:, :2], np.array(ex), rtol=0, atol=1e-13)


def test_clothoid_heading_closed_form():
    c = clothoid(2.0, 1.5)
    s = np.linspace(0, 2, 9)
    t = c.derivative(s, 1)
    assert_allclose(np.arctan2(t[:, 1], t[:, 0]), 0.5 * (1.5 / 2.0) * s**2, atol=1e-15)


@pytest.mark.parametrize(
    "curve",
    [helix(1.2, 0.35, 4.0), clothoid(1.0, 1.8), bloss_spiral(1.0, 1.4)],
    ids=["helix", "clothoid", "bloss"],
)
def test_curve_derivatives_and_darboux_against_finite_differences(curve):
    s = np.linspace(0.1, 0.9, 7) * curve.length
    h = 1e-5 * curve.length
    for nu in (1, 2, 3):
        fd = (curve.derivative(s + h, nu - 1) - curve.derivative(s - h, nu - 1)) / (2 * h)
        assert_allclose(curve.derivative(s, nu), fd, rtol=0, atol=1e-8)
    F = curve.frame(s)
    assert_allclose(np.swapaxes(F, 1, 2) @ F, np.broadcast_to(np.eye(3), F.shape), atol=1e-14)
    assert_allclose(F[:, :, 0], curve.derivative(s, 1), atol=1e-14)
    dF = (curve.frame(s + h) - curve.frame(s - h)) / (2 * h)
    W = np.swapaxes(F, 1, 2) @ dF
    w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], -1)
    assert_allclose(curve.darboux(s), w, rtol=0, atol=1e-8)


def test_helix_curvature_and_torsion_closed_form():
    a, b = 1.2, 0.35
    c = helix(a, b, 4.0)
    s = np.linspace(0, c.length, 11)
    assert_allclose(c.curvature(s), a / (a * a + b * b), rtol=1e-14)
    assert_allclose(c.torsion(s), b / (a * a + b * b), rtol=1e-13)


# ------------------------------------------------------------------ Euler angles
def test_euler_angles_against_scipy(rng):
    ang = np.column_stack(
        [rng.uniform(-3, 3, 50), rng.uniform(-1.4, 1.4, 50), rng.uniform(-3, 3, 50)]
    )
    ref = Rotation.from_euler(
        "ZYX", np.column_stack([ang[:, 0], -ang[:, 1], ang[:, 2]])
    ).as_matrix()
    A = frames_from_euler(ang)
    assert_allclose(A, ref, atol=1e-15)
    assert_allclose(euler_angles(A, unwrap=False), ang, atol=1e-13)


def test_euler_angular_velocity_against_finite_differences(rng):
    a0, da = rng.normal(size=(20, 3)) * [2, 0.5, 0.3], rng.normal(size=(20, 3))
    h = 1e-6
    dA = (frames_from_euler(a0 + h * da) - frames_from_euler(a0 - h * da)) / (2 * h)
    W = np.swapaxes(frames_from_euler(a0), 1, 2) @ dA
    w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], -1)
    assert_allclose(euler_angular_velocity(a0, da), w, atol=1e-8)


# ------------------------------------------------------------------ field derivatives
@pytest.mark.parametrize("method", METHODS)
def test_angular_velocity_and_centreline_tangent_against_finite_differences(method):
    curve = bloss_spiral(1.0, 1.5)
    x, r, F, om = _rotated_nodes(curve, 4, Q0)
    f = RotationField(x, r, F, method, om)
    s = (x[:-1, None] + 0.25 * np.linspace(0.05, 0.95, 9)[None, :]).ravel()  # inside elements
    h = 1e-6
    R = f.rotation(s)
    W = np.swapaxes(R, 1, 2) @ (f.rotation(s + h) - f.rotation(s - h)) / (2 * h)
    w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], -1)
    assert_allclose(f.angular_velocity(s), w, rtol=0, atol=1e-8)
    dC = (f.centreline(s + h) - f.centreline(s - h)) / (2 * h)
    assert_allclose(dC, f.tangent(s), rtol=0, atol=1e-8)
    assert_allclose(f.tangent(s), R[:, :, 0], atol=1e-15)


def test_two_node_crisfield_jelenic_equals_slerp():
    # Psi_{1,2} = -/+ Phi/2 about R_r = R_1 exp(Phi/2): R_h = R_1 exp(xi Phi)
    # (Crisfield & Jelenic 1999)
    x, r, F, _ = _rotated_nodes(helix(1.0, 0.9, 5.0), 3, Q0)
    s = np.linspace(0, x[-1], 97)
    a, b = RotationField(x, r, F, "cj"), RotationField(x, r, F, "slerp")
    assert rotation_angle(a.rotation(s), b.rotation(s)).max() < 1e-14
    # the quadratic element differs where the curvature varies (both are exact on the helix)
    x, r, F, _ = _rotated_nodes(bloss_spiral(1.0, 2.0), 2, Q0)
    c = RotationField(x, r, F, "cj", nodes_per_element=3)
    s = np.linspace(0, 1, 33)
    assert rotation_angle(c.rotation(s), RotationField(x, r, F, "slerp").rotation(s)).max() > 1e-3


def test_torsion_of_centreline_on_helix():
    c = helix(1.0, 0.6, 3.0)
    x = np.linspace(0, c.length, 5)
    r, F, _ = c.nodes(x)
    f = RotationField(x, r, F, "slerp")
    s = np.linspace(0.01, 0.99, 23) * c.length
    assert_allclose(f.torsion(s), 0.6 / 1.36, rtol=1e-7)


# ------------------------------------------------------------------ convergence orders
BANDS = {  # (position, closure gap, tangent, curvature) expected orders; band +-0.25
    "slerp": (3, 3, 2, 1),
    "euler": (3, 3, 2, 1),
    "rotvec": (3, 3, 2, 1),
    "cj": (3, 3, 2, 1),
    "hermite": (5, 5, 4, 3),
}


@pytest.mark.parametrize("method", sorted(BANDS))
def test_rotation_orders_on_rotated_bloss_spiral(method):
    curve = bloss_spiral(1.0, 2.0)
    ns = np.array([4, 8, 16, 32])
    errs = []
    for n in ns:
        x, r, F, om = _rotated_nodes(curve, n, Q0)
        f = RotationField(x, r, F, method, om)
        ss = np.linspace(0, curve.length, 40 * n + 1)
        C = f.centreline(ss)
        Fq = Q0[None] @ curve.frame(ss)
        pos = np.linalg.norm(C - curve.position(ss) @ Q0.T, axis=1).max()
        tan = np.arccos(np.clip(np.einsum("mi,mi->m", f.tangent(ss), Fq[:, :, 0]), -1, 1)).max()
        kap = np.abs(f.curvature(ss[1:-1]) - curve.curvature(ss[1:-1])).max()
        errs.append((pos, f.closure_gap(), tan, kap))
    errs = np.array(errs)
    got = [_order(ns, errs[:, k]) for k in range(4)]
    assert_allclose(got, BANDS[method], atol=0.25)


@pytest.mark.parametrize(
    "method, band", [("ancf3", (4, 3, 2)), ("ancf3_c2", (4, 3, 2)), ("ancf5", (6, 5, 4))]
)
def test_ancf_orders_on_bloss_spiral(method, band):
    curve = bloss_spiral(1.0, 2.0)
    ns = np.array([4, 8, 16, 32])
    e = [interpolation_errors(curve, np.linspace(0, 1, n + 1), method) for n in ns]
    got = [
        _order(ns, [d[k] for d in e])
        for k in ("position_error", "tangent_error", "curvature_error")
    ]
    assert_allclose(got, band, atol=0.3)
    # one geometry: integrating the mesh's own slope reproduces the mesh
    assert max(d["mismatch"] for d in e) < 1e-13
    assert max(d["closure_gap"] for d in e) < 1e-13


def test_quadratic_cj_order_and_hermite_with_estimated_curvature():
    curve = bloss_spiral(1.0, 2.0)
    ns = np.array([4, 8, 16, 32])
    q = [
        interpolation_errors(curve, np.linspace(0, 1, 2 * n + 1), "cj", nodes_per_element=3)[
            "position_error"
        ]
        for n in ns
    ]
    assert_allclose(_order(ns, q), 4.0, atol=0.25)
    h = [
        interpolation_errors(curve, np.linspace(0, 1, n + 1), "hermite", nodal_omega=False)[
            "position_error"
        ]
        for n in ns
    ]
    assert 3.6 < _order(ns, h) < 4.4  # O(h^2) slopes inside the cubic: one order lost
    lin = [
        interpolation_errors(curve, np.linspace(0, 1, n + 1), "slerp")["position_error"] for n in ns
    ]
    assert all(a < b for a, b in zip(h, lin))


def test_mismatch_orders():
    # C_R vs the chord is the sagitta, O(h^2); vs the Hermite C_r it is C_R's own error, O(h^3)
    curve = clothoid(1.0, 2.0)
    ns = np.array([4, 8, 16, 32])
    e = [interpolation_errors(curve, np.linspace(0, 1, n + 1), "slerp") for n in ns]
    assert_allclose(_order(ns, [d["mismatch"] for d in e]), 2.0, atol=0.15)
    assert_allclose(_order(ns, [d["mismatch_hermite"] for d in e]), 3.0, atol=0.2)


def test_helicoidal_displacement_exact_on_helix_and_third_order():
    # SE(3) geodesic between nodal placements: a helix through both (Borri & Bottasso 1994)
    a, b = 1.1, 0.45
    c = helix(a, b, 3.0)
    x, r, F, _ = _rotated_nodes(c, 4, Q0)
    f = RotationField(x, r, F, "slerp")
    s = np.linspace(0, c.length, 121)
    t = s / np.hypot(a, b)
    exact = np.stack([a * np.sin(t), a * (1 - np.cos(t)), b * t], -1) @ Q0.T
    assert_allclose(f.displacement(s, "helicoidal"), exact, rtol=0, atol=1e-14)
    h = 1e-6
    fd = (f.displacement(s[1:-1] + h, "helicoidal") - f.displacement(s[1:-1] - h, "helicoidal")) / (
        2 * h
    )
    assert_allclose(f.displacement(s[1:-1], "helicoidal", der=1), fd, rtol=0, atol=1e-8)
    ns = np.array([4, 8, 16, 32])
    e = [
        interpolation_errors(bloss_spiral(1.0, 2.0), np.linspace(0, 1, n + 1), "slerp") for n in ns
    ]
    assert_allclose(_order(ns, [d["helicoidal_error"] for d in e]), 3.0, atol=0.2)
    assert_allclose(_order(ns, [d["mismatch_helicoidal"] for d in e]), 3.0, atol=0.2)


# ------------------------------------------------------------------ objectivity
@pytest.mark.parametrize("method", ["slerp", "cj", "hermite", "ancf3", "ancf3_c2", "ancf5"])
def test_objective_interpolations_commute_with_rigid_rotation(method, rng):
    curve = helix(1.0, 0.5, 3.0)
    x = np.linspace(0, curve.length, 9)
    r, F, om = curve.nodes(x)
    for _ in range(3):
        Q = Rotation.random(random_state=rng).as_matrix()
        o = objectivity(x, r, F, method, Q, omega=om)
        assert o["frame"] < 1e-13
        assert o["relative"] < 1e-13


@pytest.mark.parametrize("method", ["euler", "rotvec"])
def test_coordinate_interpolations_are_not_objective(method, rng):
    curve = helix(1.0, 0.5, 3.0)
    x = np.linspace(0, curve.length, 9)
    r, F, _ = curve.nodes(x)
    worst = [
        objectivity(x, r, F, method, Rotation.random(random_state=rng).as_matrix())["relative"]
        for _ in range(3)
    ]
    assert min(worst) > 1e-5
    # and the defect converges with the mesh like the interpolation error (third order)
    Q = Q0
    d = [
        objectivity(
            np.linspace(0, curve.length, n + 1),
            *curve.nodes(np.linspace(0, curve.length, n + 1))[:2],
            method,
            Q,
        )["position"]
        for n in (8, 16, 32)
    ]
    assert_allclose(_order([8, 16, 32], d), 3.0, atol=0.25)


@settings(max_examples=25, deadline=None)
@given(
    q=arrays(np.float64, 3, elements=st.floats(-3.0, 3.0)),
    steps=arrays(np.float64, (5, 3), elements=st.floats(-0.6, 0.6)),
    lengths=arrays(np.float64, 5, elements=st.floats(0.2, 2.0)),
)
def test_objectivity_property(q, steps, lengths):
    # arbitrary nodal frames (random relative rotations), positions and element lengths
    x = np.concatenate([[0.0], np.cumsum(lengths)])
    F = [np.eye(3)]
    for d in steps:
        F.append(F[-1] @ Rotation.from_rotvec(d).as_matrix())
    F = np.array(F)
    r = np.cumsum(np.vstack([[0, 0, 0], F[:-1, :, 0] * lengths[:, None]]), axis=0)
    Q = Rotation.from_rotvec(q).as_matrix()
    scale = float(np.ptp(r, axis=0).max()) + 1.0
    for m in ("slerp", "cj", "hermite", "ancf3", "ancf3_c2"):
        o = objectivity(x, r, F, m, Q)
        assert o["frame"] < 1e-12
        assert o["position"] < 1e-12 * scale


def test_euler_commutes_with_yaw_only_rotvec_with_yaw_of_planar_data():
    Qz = Rotation.from_rotvec([0, 0, 0.7]).as_matrix()
    hx = helix(1.0, 0.5, 3.0)
    x = np.linspace(0, hx.length, 9)
    r, F, _ = hx.nodes(x)
    assert objectivity(x, r, F, "euler", Qz)["position"] < 1e-13  # heading shift only
    assert objectivity(x, r, F, "rotvec", Qz)["position"] > 1e-6
    arc = circular_arc(1.0, 2.0)
    xa = np.linspace(0, arc.length, 5)
    ra, Fa, _ = arc.nodes(xa)
    assert objectivity(xa, ra, Fa, "rotvec", Qz)["position"] < 1e-13  # all vectors along z


# ------------------------------------------------------------------ validation
def test_input_validation():
    arc = circular_arc()
    x = np.linspace(0, arc.length, 4)
    r, F, _ = arc.nodes(x)
    with pytest.raises(ParameterError, match="unknown rotation interpolation"):
        RotationField(x, r, F, "lerp")
    with pytest.raises(ParameterError, match="shape"):
        RotationField(x, r[:, :2], F)
    bad = r.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ParameterError, match=r"r\[2\]"):
        RotationField(x, bad, F)
    G = F.copy()
    G[1] *= 1.01
    with pytest.raises(ParameterError, match="frame 1 is not orthonormal"):
        RotationField(x, r, G)
    G = F.copy()
    G[3, :, 2] *= -1
    with pytest.raises(ParameterError, match="reflection"):
        RotationField(x, r, G)
    G = F.copy()
    G[0, 0, 0] = np.inf
    with pytest.raises(ParameterError, match="frame 0"):
        as_frames(G)
    with pytest.raises(ParameterError, match="norm"):
        as_frames(np.array([[0.0, 0.0, 0.0, 1.1]]))
    with pytest.raises(ParameterError, match=r"\(n, 3, 3\)"):
        as_frames(np.zeros((3, 3)))
    with pytest.raises(MeshError, match="strictly increasing"):
        RotationField(x[::-1], r, F)
    with pytest.raises(MeshError, match="strictly increasing"):
        RotationField(np.array([0.0, 1.0, 1.0, 2.0]), r, F)
    with pytest.raises(ParameterError, match="frames must have 4"):
        RotationField(x, r, F[:3])
    with pytest.raises(MeshError, match="odd number"):
        RotationField(x, r, F, "cj", nodes_per_element=3)
    with pytest.raises(ParameterError, match="'cj' only"):
        RotationField(x[:3], r[:3], F[:3], "slerp", nodes_per_element=3)
    f = RotationField(x, r, F)
    with pytest.raises(ParameterError, match="outside the mesh"):
        f.rotation(arc.length * 1.1)
    with pytest.raises(ParameterError, match="kind"):
        f.displacement(0.1, kind="spline")
    with pytest.raises(ParameterError, match="gimbal"):
        euler_angles(Rotation.from_euler("y", -np.pi / 2).as_matrix()[None])
    with pytest.raises(ParameterError, match="omega"):
        ancf_mesh(x, r, F, "ancf5")
    with pytest.raises(ParameterError, match="outside"):
        interpolation_errors(arc, np.linspace(0, 2 * arc.length, 3), "slerp")
    with pytest.raises(ParameterError):
        clothoid(-1.0)
    assert issubclass(ParameterError, AncfError)


def test_ancf_mesh_matches_fit_of_the_curve():
    c = bloss_spiral(1.0, 1.7)
    x = np.linspace(0, 1, 6)
    r, F, om = c.nodes(x)
    s = np.linspace(0, 1, 51)
    for method, kw in (("ancf3", {}), ("ancf3_c2", {"c2": True}), ("ancf5", {"order": 5})):
        assert_allclose(
            ancf_mesh(x, r, F, method, om).evaluate(s), fit(c, x, **kw).evaluate(s), atol=1e-14
        )


# ------------------------------------------------------------------ the track curve
def _track_alignment():
    """400 m graded, canted alignment, joints at multiples of 50 m: Line 50, clothoid 100 to
    R 300, Arc 150, clothoid 100 back; grade +1 %, parabolic vertical curve to -0.5 %, grade;
    120 mm cant on the right rail with linear ramps over the spirals."""
    from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve

    k = 1.0 / 300.0
    sup = lambda L, h0, h1, **kw: Cant.superelevation(L, h0, h1, side="right", **kw)
    return Alignment(
        [
            Line(50.0),
            Spiral(100.0, 0.0, k, law="clothoid"),
            Arc(150.0, k),
            Spiral(100.0, k, 0.0, law="clothoid"),
        ],
        vertical=[Grade(100.0, 0.01), VerticalCurve(100.0, 0.01, -0.005), Grade(200.0, -0.005)],
        cant=[
            sup(50.0, 0.0, 0.0),
            sup(100.0, 0.0, 0.12),
            sup(150.0, 0.12, 0.12, law="constant"),
            sup(100.0, 0.12, 0.0),
        ],
    )


@pytest.fixture(scope="module")
def track_curve():
    pytest.importorskip("track.alignment")
    return AlignmentCurve(_track_alignment())


def _track_nodes(curve, n):
    """Node arc lengths at n + 1 equally spaced stations."""
    return curve.arc_length_at(np.linspace(0.0, curve.station_length, n + 1))


def test_track_curve_is_unit_speed_with_consistent_derivatives(track_curve):
    c = track_curve
    s = np.array([20.0, 75.3, 140.0, 222.2, 333.3, 390.0])  # away from the joints
    h = 1e-3
    assert_allclose(np.linalg.norm(c.derivative(s, 1), axis=1), 1.0, atol=1e-14)
    for nu in (1, 2, 3):
        fd = (c.derivative(s + h, nu - 1) - c.derivative(s - h, nu - 1)) / (2 * h)
        assert_allclose(c.derivative(s, nu), fd, rtol=0, atol=1e-8)
    F = c.frame(s)
    assert_allclose(F[:, :, 0], c.derivative(s, 1), atol=1e-13)
    W = np.swapaxes(F, 1, 2) @ ((c.frame(s + h) - c.frame(s - h)) / (2 * h))
    w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], -1)
    assert_allclose(c.darboux(s), w, rtol=0, atol=1e-9)
    assert np.abs(c.darboux(s)[:, 0]).max() > 1e-5  # the cant ramp twists the frame


def test_track_orders(track_curve):
    ns = np.array([8, 16, 32])
    got = {}
    for m in ("slerp", "ancf3"):
        got[m] = [
            interpolation_errors(track_curve, _track_nodes(track_curve, n), m)[
                "position_error"
            ]
            for n in ns
        ]
    assert_allclose(_order(ns, got["slerp"]), 3.0, atol=0.2)
    assert_allclose(_order(ns, got["ancf3"]), 4.0, atol=0.2)


# ------------------------------------------------------------------ SO(3) maps, per-element API
def test_exp_log_hat_against_scipy(rng):
    v = rng.normal(size=(40, 3)) * np.r_[np.full(20, 1.0), np.full(20, 1e-6)][:, None]
    assert_allclose(so3.exp(v), Rotation.from_rotvec(v).as_matrix(), rtol=0, atol=1e-15)
    assert_allclose(so3.log(so3.exp(v)), v, rtol=1e-12, atol=1e-18)
    w = rng.normal(size=(40, 3))
    assert_allclose(np.einsum("mij,mj->mi", so3.hat(v), w), np.cross(v, w), rtol=1e-15)
    with pytest.raises(ParameterError, match="shape"):
        so3.exp(np.zeros(2))
    with pytest.raises(ParameterError, match="not orthonormal"):
        so3.log(2 * np.eye(3))


def test_element_evaluation_equals_evaluation_by_parameter():
    curve = bloss_spiral(1.0, 1.5)
    x, r, F, om = _rotated_nodes(curve, 4, Q0)
    for m in METHODS:
        f = RotationField(x, r, F, m, om)
        s = np.linspace(0.01, 0.99, 13)
        e, xi = f.locate(s)
        assert_allclose(f.element_tangent(e, xi), f.tangent(s), rtol=0, atol=1e-15)
        assert_allclose(f.element_tangent(e, xi), f.element_rotation(e, xi)[:, :, 0], atol=1e-15)
        assert_allclose(
            f.element_angular_velocity(e, xi), f.angular_velocity(s), rtol=0, atol=1e-14
        )
        assert_allclose(f.element_torsion(e, xi), f.torsion(s), rtol=0, atol=1e-12)
