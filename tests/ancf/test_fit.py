"""Interpolation of curves: convergence orders (fitted), C2 constraints, cubic arc errors."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from ancf import MeshError, ParameterError
from tests.ancf.curves import Clothoid, Helix

HELIX = Helix(2.0, 0.5)
CLOTHOID = Clothoid(A=3.0)
XMAX = {"helix": 4 * np.pi * HELIX.c / 2, "clothoid": 6.0}
CURVES = {"helix": HELIX, "clothoid": CLOTHOID}


def exact_kappa(name, x):
    return np.full_like(x, HELIX.kappa) if name == "helix" else CLOTHOID.curvature(x)


def errors(name, order, c2, n):
    curve = CURVES[name]
    L = XMAX[name]
    m = ancf.fit(curve, np.linspace(0, L, n + 1), order=order, c2=c2)
    xs = np.linspace(0, L, 40 * n + 1)
    pos = np.linalg.norm(m.evaluate(xs) - curve(xs), axis=1).max()
    kap = np.abs(m.curvature(xs) - exact_kappa(name, xs)).max()
    length = abs(m.length - L)
    return pos, kap, length


def observed_order(h, e):
    return np.polyfit(np.log(h), np.log(e), 1)[0]


@pytest.mark.parametrize("name", ["helix", "clothoid"])
@pytest.mark.parametrize(
    "order, c2, p_pos, p_kap",
    [(3, False, 4, 2), (3, True, 4, 2), (5, False, 6, 4)],
)
def test_convergence_orders(name, order, c2, p_pos, p_kap):
    ns = np.array([4, 8, 16, 32])
    E = np.array([errors(name, order, c2, n) for n in ns])
    h = 1.0 / ns
    assert abs(observed_order(h, E[:, 0]) - p_pos) < 0.35
    assert abs(observed_order(h, E[:, 1]) - p_kap) < 0.35
    # arc length converges at least as fast as the position
    assert observed_order(h, E[:, 2]) > p_pos - 0.5


def test_c2_mesh_is_curvature_continuous_and_c1_is_not():
    x = np.linspace(0, 6, 9)
    c1 = ancf.fit(CLOTHOID, x, order=3)
    c2 = ancf.fit(CLOTHOID, x, order=3, c2=True)
    e = np.arange(c2.n_elements - 1)
    jump = lambda m: np.abs(m.evaluate_element(e, 1.0, 2) - m.evaluate_element(e + 1, 0.0, 2)).max()
    assert jump(c2) < 1e-12
    assert jump(c1) > 1e-3
    # same nodal positions and end slopes as the curve, interior slopes differ
    assert_allclose(c2.r, CLOTHOID(x), atol=1e-14)
    assert_allclose(c2.r_x[[0, -1]], CLOTHOID(x[[0, -1]], 1), atol=1e-14)
    C = ancf.c2_constraints(c2)
    assert_allclose(C @ c2.q, 0.0, atol=1e-12)
    assert np.abs(C @ c1.q).max() > 1e-3


@pytest.mark.parametrize(
    "phi_deg, radial, kappa, strain",
    [(90, 1.52e-2, 1.53e-1, 1.22e-2), (45, 9.81e-4, 4.51e-2, 8.23e-4),
     (22.5, 6.18e-5, 1.17e-2, 5.25e-5), (11.25, 3.87e-6, 2.97e-3, 3.30e-6)],
)
def test_circular_arc_accuracy_reference(phi_deg, radial, kappa, strain):
    """Recomputed by sampling: unit-slope cubic nodes on a circle, one element per angle phi."""
    R = 250.0
    phi = np.radians(phi_deg)

    def circle(s, nu=0):
        a = np.asarray(s) / R + nu * np.pi / 2
        return np.stack([np.cos(a), np.sin(a), 0 * a], -1) * R ** (1 - nu)

    L = R * phi
    m = ancf.fit(circle, np.array([0.0, L]), order=3)
    xs = np.linspace(0, L, 4001)
    P = m.evaluate(xs)
    assert_allclose(np.abs(np.linalg.norm(P[:, :2], axis=1) - R).max() / R, radial, rtol=0.01)
    # The tabulated curvature column is a few per cent below the true maximum, which sits at the
    # element ends; check the maximum against the closed form at the end instead, from the end
    # cubic Hermite: r''(0) = (-6 r0 - 4 L r0' + 6 r1 - 2 L r1') / L^2, kappa = r0' x r''(0).
    r0, r1 = np.array([1.0, 0.0]), np.array([np.cos(phi), np.sin(phi)])
    t0, t1 = np.array([0.0, 1.0]), np.array([-np.sin(phi), np.cos(phi)])
    d2 = (-6 * r0 - 4 * phi * t0 + 6 * r1 - 2 * phi * t1) / phi**2
    kappa_end = t0[0] * d2[1] - t0[1] * d2[0] - 1.0
    assert_allclose(np.abs(m.curvature(xs) * R - 1).max(), kappa_end, rtol=1e-9)
    assert_allclose(kappa_end, phi**2 / 12 - phi**4 / 120, rtol=0.05)
    assert np.abs(m.curvature(xs) * R - 1).max() == pytest.approx(kappa, rel=0.09)
    assert_allclose(np.abs(np.linalg.norm(m.evaluate(xs, 1), axis=1) - 1).max(), strain, rtol=0.01)


def test_joint_takes_one_sided_derivatives():
    """A polyline-like curve with a kink at x = 1: the joint keeps both slopes exactly."""

    def kinked(x, nu=0):
        x = np.asarray(x, dtype=float)
        left = x < 1.0
        p = np.where(left[:, None], np.stack([x, x**2, 0 * x], -1), np.stack([x, 2 - x, 0 * x], -1))
        d1 = np.where(left[:, None], np.stack([1 + 0 * x, 2 * x, 0 * x], -1),
                      np.stack([1 + 0 * x, -1 + 0 * x, 0 * x], -1))
        d2 = np.where(left[:, None], np.stack([0 * x, 2 + 0 * x, 0 * x], -1), 0 * d1)
        return [p, d1, d2][nu] if nu < 3 else 0 * p

    for order in (3, 5):
        m = ancf.fit(kinked, [0, 0.5, 1, 1, 1.5, 2], order=order)
        assert m.joints.tolist() == [2]
        assert_allclose(m.r_x[2], [1, 2, 0], atol=1e-9)
        assert_allclose(m.r_x[3], [1, -1, 0], atol=1e-9)
        xs = np.linspace(0, 2, 41)
        assert_allclose(m.evaluate(xs), kinked(xs), atol=1e-9)
    m = ancf.fit(kinked, [0, 0.5, 1, 1, 1.5, 2], c2=True)
    assert_allclose(m.evaluate(np.linspace(0, 2, 41)), kinked(np.linspace(0, 2, 41)), atol=1e-9)


def test_fit_bad_input():
    with pytest.raises(MeshError, match="non-decreasing"):
        ancf.fit(HELIX, [0, 2, 1])
    with pytest.raises(ParameterError, match="order"):
        ancf.fit(HELIX, [0, 1], order=4)
    with pytest.raises(ParameterError, match="shape"):
        ancf.fit(lambda x, nu: np.zeros((len(x), 2)), [0, 1])
    with pytest.raises(ParameterError, match="NaN"):
        ancf.fit(lambda x, nu: np.full((len(x), 3), np.nan), [0, 1])
    with pytest.raises(ParameterError, match="c2"):
        ancf.fit(HELIX, [0, 1, 2], order=5, c2=True)


def test_c1_nodes_keep_the_curvature_jump_of_the_curve():
    """A line meeting an arc (curvature jump at x = 2): C2 elsewhere, C1 kept at the joint."""
    R = 5.0

    def line_arc(x, nu=0):
        x = np.asarray(x, dtype=float)
        a = np.clip(x - 2.0, 0, None) / R
        on_arc = (x > 2.0)[:, None]
        line = [np.stack([x, 0 * x, 0 * x], -1), np.stack([1 + 0 * x, 0 * x, 0 * x], -1)]
        arc = [np.stack([2 + R * np.sin(a), R * (1 - np.cos(a)), 0 * x], -1),
               np.stack([np.cos(a), np.sin(a), 0 * x], -1),
               np.stack([-np.sin(a) / R, np.cos(a) / R, 0 * x], -1),
               np.stack([-np.cos(a) / R**2, -np.sin(a) / R**2, 0 * x], -1)]
        if nu >= 2:
            return np.where(on_arc, arc[nu], 0.0)
        return np.where(on_arc, arc[nu], line[nu])

    x = np.linspace(0, 6, 13)
    m = ancf.fit(line_arc, x, c2=True, c1_at=[2.0])
    e = np.arange(m.n_elements - 1)
    jumps = np.abs(m.evaluate_element(e, 1.0, 2) - m.evaluate_element(e + 1, 0.0, 2)).max(axis=1)
    at = e == 3  # node 4 is x = 2
    assert jumps[~at].max() < 1e-12
    assert jumps[at].max() > 0.1 / R  # the jump of the curve is kept (not smoothed)
    assert_allclose(m.r_x[4], [1, 0, 0], atol=1e-15)
    # the constraints and the basis leave that node free
    C = ancf.c2_constraints(m, c1_at=[2.0])
    B = ancf.c2_basis(m, c1_at=[2.0])
    assert C.shape[0] == 3 * (m.n_nodes - 3)
    assert B.shape[1] == 3 * (m.n_elements + 3 + 1)
    assert np.abs(C @ m.q).max() < 1e-12
    assert np.abs((C @ B).toarray()).max() < 1e-12
    d, *_ = np.linalg.lstsq(B.toarray(), m.q, rcond=None)
    assert_allclose(B @ d, m.q, atol=1e-12)  # the mesh lies in the range of B
    # the smoothed alternative (C2 everywhere) is worse next to the joint
    smooth = ancf.fit(line_arc, x, c2=True)
    xs = np.linspace(0, 6, 601)
    err = lambda mm: np.linalg.norm(mm.evaluate(xs) - line_arc(xs), axis=1).max()
    assert err(m) < 0.2 * err(smooth)
    with pytest.raises(MeshError, match="c1_at"):
        ancf.fit(line_arc, x, c2=True, c1_at=[2.1])
