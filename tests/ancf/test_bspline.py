"""Exact ANCF <-> B-spline conversion, knot multiplicities, C2 constraints and basis."""

import numpy as np
import pytest
import scipy.sparse as sps
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.interpolate import BSpline, make_interp_spline

import ancf
from ancf import BSplineError, CableMesh, RationalBSpline
from tests import reference
from tests.ancf.curves import Clothoid, Helix


def rel_err(a, b):
    return np.abs(a - b).max() / max(np.abs(b).max(), 1e-300)


@st.composite
def clamped_splines(draw):
    k = draw(st.integers(1, 5))
    n_int = draw(st.integers(0, 6))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.uniform(-5, 5)
    span = rng.uniform(0.1, 20)
    inner = np.sort(a + span * rng.uniform(0.02, 0.98, n_int))
    # random multiplicities 1..k (k keeps the curve connected)
    mult = rng.integers(1, k + 1, n_int)
    t = np.concatenate([[a] * (k + 1), np.repeat(inner, mult), [a + span] * (k + 1)])
    n = t.size - k - 1
    c = rng.normal(scale=rng.uniform(0.1, 100), size=(n, 3))
    return BSpline(t, c, k)


@settings(max_examples=60, deadline=None)
@given(clamped_splines())
def test_random_splines_to_mesh_evaluate_like_scipy(spl):
    """Any clamped spline of degree 1..5 -> mesh: evaluation equal to scipy's at 1e-12 relative."""
    mesh = ancf.from_bspline(spl)
    assert mesh.order == (3 if spl.k <= 3 else 5)
    xs = np.linspace(spl.t[0], spl.t[-1], 257)
    assert rel_err(mesh.evaluate(xs), spl(xs)) < 1e-12
    if spl.k >= 2:
        # derivatives agree inside the knot spans (away from where they jump)
        inner = np.setdiff1d(xs, spl.t)
        assert rel_err(mesh.evaluate(inner, 1), spl(inner, 1)) < 1e-10
    # and back: the spline of the mesh is the same curve
    back = ancf.to_bspline(mesh)
    assert rel_err(back(xs), spl(xs)) < 1e-12


@settings(max_examples=30, deadline=None)
@given(clamped_splines())
def test_order5_elevation(spl):
    """Every degree can be raised to quintic elements exactly."""
    mesh = ancf.from_bspline(spl, order=5)
    xs = np.linspace(spl.t[0], spl.t[-1], 101)
    assert rel_err(mesh.evaluate(xs), spl(xs)) < 1e-12


def meshes(order):
    x = np.linspace(0, 6, 9)
    if order == 3:
        return [ancf.fit(Clothoid(3.0), x), ancf.fit(Clothoid(3.0), x, c2=True)]
    return [ancf.fit(Helix(), x, order=5)]


@pytest.mark.parametrize("order", [3, 5])
def test_mesh_spline_mesh_roundtrip(order):
    for m in meshes(order):
        spl = ancf.to_bspline(m)
        xs = np.linspace(0, 6, 301)
        assert rel_err(spl(xs), m.evaluate(xs)) < 1e-13
        # an independent de Boor evaluation of the returned knots and coefficients
        assert rel_err(reference.de_boor(spl.t, spl.c, spl.k, xs), m.evaluate(xs)) < 1e-13
        back = ancf.from_bspline(spl)
        assert back.n_nodes == m.n_nodes
        assert rel_err(back.q, m.q) < 1e-12


def test_knot_multiplicities_follow_continuity():
    x = np.linspace(0, 6, 9)
    c1 = ancf.fit(Clothoid(3.0), x)
    c2 = ancf.fit(Clothoid(3.0), x, c2=True)
    q5 = ancf.fit(Helix(), x, order=5)

    def inner_mult(spl):
        vals, counts = np.unique(spl.t, return_counts=True)
        return counts[1:-1]

    assert inner_mult(ancf.to_bspline(c1)).tolist() == [2] * 7
    assert inner_mult(ancf.to_bspline(c2)).tolist() == [1] * 7
    assert inner_mult(ancf.to_bspline(q5)).tolist() == [3] * 7
    # a kink (C0 joint) keeps full multiplicity; quintic C1-only node -> 4
    kink = CableMesh([0, 1, 1, 2], [[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 1, 0]],
                     [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]])
    assert inner_mult(ancf.to_bspline(kink)).tolist() == [3]
    z = np.zeros((4, 3))
    r_xx = z.copy()
    r_xx[2] = [0, 0, 1.0]
    q = CableMesh([0, 1, 1, 2], [[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]], np.tile([1.0, 0, 0], (4, 1)), r_xx)
    assert inner_mult(ancf.to_bspline(q)).tolist() == [4]
    # straight cubic mesh: C-infinity, multiplicity stays 1 so every node is a knot
    assert inner_mult(ancf.to_bspline(CableMesh.straight(2.0, 4))).tolist() == [1] * 3
    # and a kinked spline becomes a joint again
    back = ancf.from_bspline(ancf.to_bspline(kink))
    assert back.joints.tolist() == [1]
    assert_allclose(back.q, kink.q, atol=1e-15)


def test_c2_cubic_mesh_equals_c2_bspline_with_3n_plus_9_coordinates():
    """Lan & Shabana 2010: n elements, 6(n+1) - 3(n-1) = 3(n+3) free coordinates, q = B d."""
    n = 8
    x = np.sort(np.concatenate([[0, 6], np.random.default_rng(3).uniform(0, 6, n - 1)]))
    m = ancf.fit(Clothoid(3.0), x, c2=True)
    B = ancf.c2_basis(m)
    C = ancf.c2_constraints(m)
    assert B.shape == (6 * (n + 1), 3 * (n + 3))
    assert C.shape == (3 * (n - 1), 6 * (n + 1))
    assert np.linalg.matrix_rank(B.toarray()) == 3 * (n + 3)
    assert np.abs((C @ B).toarray()).max() < 1e-10
    # null space of C has exactly the dimension of B's range
    assert 6 * (n + 1) - np.linalg.matrix_rank(C.toarray()) == 3 * (n + 3)
    # the mesh's coordinates are B applied to the control points of its C2 spline
    spl = ancf.to_bspline(m)
    assert spl.c.shape == (n + 3, 3)
    assert_allclose(B @ spl.c.ravel(), m.q, rtol=0, atol=1e-12)
    # and a scipy C2 interpolating spline through the same nodes maps to a C2 mesh
    s2 = make_interp_spline(x, Clothoid(3.0)(x), k=3, bc_type="natural")
    mesh2 = m.with_q(B @ s2.c.ravel())
    xs = np.linspace(0, 6, 97)
    assert rel_err(mesh2.evaluate(xs), s2(xs)) < 1e-13


def test_c2_basis_with_joint():
    x = [0, 1, 2, 2, 3, 4]
    r = [[0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 0, 0], [2, 1, 0], [2, 2, 0]]
    r_x = [[1, 0, 0]] * 3 + [[0, 1, 0]] * 3
    m = CableMesh(x, r, r_x)
    B = ancf.c2_basis(m)
    C = ancf.c2_constraints(m)
    # two chains of 2 elements: 5 + 5 control points, one shared at the joint
    assert B.shape[1] == 3 * 9
    assert np.abs((C @ B).toarray()).max() < 1e-12
    assert np.linalg.matrix_rank(B.toarray()) == 27
    assert m.n_dofs - np.linalg.matrix_rank(C.toarray()) == 27
    assert np.abs(C @ m.q).max() < 1e-12  # straight pieces are C2, joint positions agree
    assert sps.issparse(B) and sps.issparse(C)


def test_quintic_c2_basis_and_constraints():
    m = ancf.fit(Helix(), np.linspace(0, 5, 6), order=5)
    assert ancf.c2_constraints(m).shape == (0, m.n_dofs)
    B = ancf.c2_basis(m)
    assert B.shape == (m.n_dofs, m.n_dofs)


def test_rational_circle():
    """A quarter circle as a quadratic NURBS: interpolated by Cable5 to the stated tolerance."""
    w = np.array([1.0, np.sqrt(0.5), 1.0])
    P = np.array([[1.0, 0, 0], [1, 1, 0], [0, 1, 0]])
    nurbs = RationalBSpline.from_points([0, 0, 0, 1, 1, 1], P, w, 2)
    xs = np.linspace(0, 1, 101)
    assert_allclose(np.linalg.norm(nurbs(xs), axis=1), 1.0, rtol=1e-14)
    # derivatives of the rational curve by finite differences
    h = 1e-6
    assert_allclose(nurbs(xs[1:-1], 1), (nurbs(xs[1:-1] + h) - nurbs(xs[1:-1] - h)) / (2 * h), atol=1e-7)
    mesh = ancf.from_bspline(nurbs, tol=1e-11)
    assert np.abs(np.linalg.norm(mesh.evaluate(xs), axis=1) - 1).max() < 1e-10


@pytest.mark.parametrize(
    "spl, match",
    [
        (BSpline(np.r_[[0] * 7, [1] * 7], np.zeros((7, 3)), 6), "degree"),
        (BSpline(np.r_[[0] * 4, [1] * 4], np.zeros((4, 2)), 3), "shape"),
        (BSpline(np.arange(8.0), np.zeros((4, 3)), 3), "clamped"),
        (BSpline(np.r_[[0] * 4, [0.5] * 4, [1] * 4], np.zeros((8, 3)), 3), "multiplicity"),
        (BSpline(np.r_[[0] * 4, [1] * 4], np.full((4, 3), np.nan), 3), "NaN"),
        (BSpline(np.r_[[0] * 4, [1] * 4], np.ones((4, 3)), 3, extrapolate="periodic"), "periodic"),
    ],
)
def test_bad_splines(spl, match):
    with pytest.raises(BSplineError, match=match):
        ancf.from_bspline(spl)


def test_bad_order():
    spl = BSpline(np.r_[[0] * 6, [1] * 6], np.zeros((6, 3)), 5)
    with pytest.raises(BSplineError, match="order-3"):
        ancf.from_bspline(spl, order=3)
    with pytest.raises(BSplineError, match="weights"):
        RationalBSpline.from_points([0, 0, 1, 1], np.zeros((2, 3)), [1.0, -1.0], 1)


@pytest.mark.parametrize("offset", [0.0, 1e3, 1e5])
def test_multiplicities_do_not_depend_on_position_or_mesh_size(offset):
    """Railway coordinates are large and meshes fine: the detected continuity must be the
    mesh's own (C1 cubic -> 2, quintic -> 3), not a rounding artefact."""
    R = 300.0

    def arc(s, nu=0):
        a = np.asarray(s) / R + nu * np.pi / 2
        pts = np.stack([np.cos(a), np.sin(a), 0 * a], -1) * R ** (1 - nu)
        return pts + ([offset, -offset, 0.0] if nu == 0 else 0.0)

    for n in ((40, 400) if offset < 1e4 else (40,)):
        x = np.linspace(0, 400, n + 1)
        assert set(ancf.knot_multiplicities(ancf.fit(arc, x, order=3))) == {2}
        assert set(ancf.knot_multiplicities(ancf.fit(arc, x, order=5))) == {3}
        assert set(ancf.knot_multiplicities(ancf.fit(arc, x, c2=True))) == {1}
    # reduce=False keeps the element's own multiplicity even where the mesh is smoother
    straight = CableMesh.straight(2.0, 4, order=5)
    assert set(ancf.knot_multiplicities(straight)) == {1}
    assert set(ancf.knot_multiplicities(straight, reduce=False)) == {3}
    assert np.unique(ancf.to_bspline(straight, reduce=False).t, return_counts=True)[1][1:-1].tolist() == [3] * 3


def test_zero_width_end_basis_functions_are_dropped():
    """scipy accepts end knots repeated k + 2 times (a zero-width basis function)."""
    rng = np.random.default_rng(4)
    for t in ([0, 0, 0, 0, 0, .5, 1, 1, 1, 1], [0, 0, 0, 0, .5, 1, 1, 1, 1, 1]):
        t = np.array(t, dtype=float)
        spl = BSpline(t, rng.normal(size=(t.size - 4, 3)), 3)
        mesh = ancf.from_bspline(spl)
        xs = np.linspace(0, 1, 101)[1:-1]  # scipy is degenerate at an end with a zero-width function
        assert rel_err(mesh.evaluate(xs), spl(xs)) < 1e-13


def test_bad_types_raise_package_errors():
    with pytest.raises(ancf.MeshError, match="real numbers"):
        CableMesh(["a"] * 3, np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(ancf.MeshError, match="origin"):
        CableMesh.straight(1.0, 2, origin=(0, 0))
    with pytest.raises(ancf.MeshError, match="complex"):
        CableMesh.straight(1.0, 2).evaluate(0.5 + 1j)
    with pytest.raises(ancf.MeshError, match="integers"):
        CableMesh.straight(1.0, 2).evaluate_element(0.5, 0.5)
    with pytest.raises(ancf.MeshError, match="der"):
        CableMesh.straight(1.0, 2).evaluate_element(0, 0.5, der=-1)
    with pytest.raises(ancf.ParameterError, match="callable"):
        ancf.fit(3, [0, 1])
    with pytest.raises(BSplineError, match="CableMesh"):
        ancf.to_bspline(3)
    with pytest.raises(BSplineError, match="complex"):
        ancf.from_bspline(BSpline(np.r_[[0.0] * 4, [1.0] * 4], np.ones((4, 3)) * (1 + 1j), 3))
    with pytest.raises(BSplineError, match="weights"):
        RationalBSpline.from_points([0, 0, 1, 1], np.zeros((2, 3)), [1.0, 1.0, 1.0], 1)


def test_quintic_derivatives_up_to_five():
    """Generated shape functions reach the fifth derivative (constant on a quintic)."""
    m = ancf.fit(Helix(), np.linspace(0, 5, 6), order=5)
    xs = np.array([0.3, 1.7, 4.2])
    h = 1e-4
    fd = (m.evaluate(xs + h, 3) - 2 * m.evaluate(xs, 3) + m.evaluate(xs - h, 3)) / h**2
    assert_allclose(m.evaluate(xs, 5), fd, rtol=0, atol=1e-4 * np.abs(fd).max() + 1e-6)
    assert np.abs(CableMesh.straight(1.0, 2).evaluate(0.3, 4)).max() == 0.0
