"""CableMesh: evaluation against the naive reference, joints, geometry, bad input."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from ancf import CableMesh, MeshError
from tests import reference
from tests.ancf.curves import Helix


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_mesh(rng, n=6, order=3, joint=None):
    x = np.cumsum(rng.uniform(0.2, 1.5, n)) - 0.7
    r = rng.normal(size=(n, 3))
    if joint is not None:
        x = np.insert(x, joint, x[joint])
        r = np.insert(r, joint, r[joint], axis=0)
        n += 1
    args = [x, r, rng.normal(size=(n, 3))]
    if order == 5:
        args.append(rng.normal(size=(n, 3)))
    return CableMesh(*args)


@pytest.mark.parametrize("order", [3, 5])
@pytest.mark.parametrize("der", [0, 1, 2, 3])
@pytest.mark.parametrize("joint", [None, 3])
def test_kernel_matches_naive_reference(rng, order, der, joint):
    m = random_mesh(rng, order=order, joint=joint)
    xs = np.concatenate([rng.uniform(m.x[0], m.x[-1], 40), m.x])
    assert_allclose(m.evaluate(xs, der), reference.mesh_evaluate(m, xs, der), rtol=1e-12, atol=1e-12)


def test_vectorised_shapes(rng):
    m = random_mesh(rng)
    assert m.evaluate(m.x[1]).shape == (3,)
    assert m.evaluate(np.full((4, 5), m.x[2]), 1).shape == (4, 5, 3)


@pytest.mark.parametrize("order", [3, 5])
def test_q_roundtrip_and_layout(rng, order):
    m = random_mesh(rng, order=order, joint=2)
    q = m.q
    assert q.size == m.n_nodes * (6 if order == 3 else 9)
    assert_allclose(q[: 3], m.r[0])
    assert_allclose(q[3:6], m.r_x[0])
    m2 = m.with_q(q * 2.0)
    assert_allclose(m2.evaluate(m.x[1:4]), 2 * m.evaluate(m.x[1:4]), rtol=1e-14)
    # element dofs address the element's nodal vectors in shape-function order
    e = 1
    a, b = m.element_nodes[e]
    k = m.dofs_per_node
    assert_allclose(q[m.element_dofs[e]], np.concatenate([q[a * k:(a + 1) * k], q[b * k:(b + 1) * k]]))


def test_joint_is_kink_and_right_continuous(rng):
    x = np.array([0.0, 1.0, 1.0, 2.0])
    r = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 1, 0.0]])
    r_x = np.array([[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0.0]])
    m = CableMesh(x, r, r_x)
    assert m.n_elements == 2 and m.joints.tolist() == [1]
    assert_allclose(m.evaluate(1.0, 1), [0, 1, 0])  # from the right
    assert_allclose(m.evaluate_element(0, 1.0, 1), [1, 0, 0])  # left side
    assert_allclose(m.evaluate([0.5, 1.5]), [[0.5, 0, 0], [1, 0.5, 0]], atol=1e-15)
    assert_allclose(m.length, 2.0, rtol=1e-13)


def test_length_is_a_property_still_callable_with_a_warning():
    m = CableMesh.straight(3.0, 6)
    assert isinstance(m.length, float)
    assert_allclose(m.length, 3.0, rtol=1e-14)
    with pytest.warns(DeprecationWarning, match="property"):
        assert_allclose(m.length(), 3.0, rtol=1e-14)


def test_messages_print_plain_numbers():
    """Numbers in error messages are plain (5.0), not numpy reprs (np.float64(5.0))."""
    m = CableMesh.straight(1.0, 2)
    with pytest.raises(MeshError) as exc:
        m.evaluate(np.float64(1.5))
    assert "1.5" in str(exc.value) and "np." not in str(exc.value)
    with pytest.raises(MeshError) as exc:
        CableMesh.straight(np.float64(-2.0), 2)
    assert "-2.0" in str(exc.value) and "np." not in str(exc.value)


def test_straight():
    m = CableMesh.straight(3.0, 6, order=5, direction=(0, 3, 4))
    assert m.n_elements == 6 and m.order == 5
    assert_allclose(m.evaluate(1.5), [0, 0.9, 1.2], atol=1e-15)
    assert_allclose(m.curvature(np.linspace(0, 3, 7)), 0.0, atol=1e-14)
    assert_allclose(m.length, 3.0, rtol=1e-14)


def test_helix_geometry_closed_forms():
    """Curvature, torsion and Frenet frames of a fine quintic helix mesh vs the closed forms."""
    h = Helix(2.0, 0.5)
    m = ancf.fit(h, np.linspace(0, 20, 81), order=5)
    xs = np.linspace(0, 20, 301)
    assert_allclose(m.curvature(xs), h.kappa, rtol=1e-6)
    assert_allclose(m.torsion(xs), h.tau, rtol=1e-4)
    F = m.frenet(xs)
    t = h(xs, 1)
    n = h(xs, 2) / np.linalg.norm(h(xs, 2), axis=1, keepdims=True)
    assert_allclose(F[:, :, 0], t, atol=1e-8)
    assert_allclose(F[:, :, 1], n, atol=1e-5)
    assert_allclose(np.einsum("mij,mik->mjk", F, F), np.broadcast_to(np.eye(3), F.shape), atol=1e-13)
    assert_allclose(m.length, 20.0, rtol=1e-9)
    assert_allclose(m.arc_length([5.0, 12.5]), [5.0, 12.5], rtol=1e-9)


def test_frenet_undefined_on_a_straight_mesh():
    with pytest.raises(MeshError, match="curvature vanishes"):
        CableMesh.straight(1.0, 2).frenet(0.5)


def test_closest_point_against_brute_force(rng):
    h = Helix(1.0, 0.3)
    m = ancf.fit(h, np.linspace(0, 12, 25), order=3)
    pts = rng.uniform(-1.5, 1.5, (200, 3)) + [0, 0, 2.0]
    x, d = m.closest_point(pts)
    xs = np.linspace(0, 12, 200001)
    P = m.evaluate(xs)
    dd = np.linalg.norm(P[None, :, :] - pts[:50, None, :], axis=2)
    assert_allclose(d[:50], dd.min(axis=1), rtol=0, atol=1e-8)
    assert_allclose(np.linalg.norm(m.evaluate(x) - pts, axis=1), d, rtol=1e-12)
    # the residual (r - p).r' vanishes at interior minima
    inner = (x > 1e-9) & (x < 12 - 1e-9)
    res = np.einsum("ij,ij->i", m.evaluate(x[inner]) - pts[inner], m.evaluate(x[inner], 1))
    assert_allclose(res, 0.0, atol=1e-10)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(x=[0, 2, 1], r=np.zeros((3, 3)), r_x=np.ones((3, 3))), "non-decreasing"),
        (dict(x=[0, 1, np.nan], r=np.zeros((3, 3)), r_x=np.ones((3, 3))), "not finite"),
        (dict(x=[0, 1, 2], r=np.zeros((3, 2)), r_x=np.ones((3, 3))), "shape"),
        (dict(x=[0, 1, 2], r=np.zeros((3, 3)), r_x=np.full((3, 3), np.inf)), "not finite"),
        (dict(x=[0, 1, 1, 2], r=[[0, 0, 0], [1, 0, 0], [1, 0.5, 0], [2, 0, 0]], r_x=np.ones((4, 3))),
         "different positions"),
        (dict(x=[0, 1, 1, 1, 2], r=np.zeros((5, 3)), r_x=np.ones((5, 3))), "three times"),
        (dict(x=[0, 0, 1], r=np.zeros((3, 3)), r_x=np.ones((3, 3))), "end parameter"),
        (dict(x=[1.0], r=np.zeros((1, 3)), r_x=np.ones((1, 3))), "at least 2"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises(MeshError, match=match):
        CableMesh(**kwargs)


def test_bad_parameters():
    m = CableMesh.straight(1.0, 2)
    with pytest.raises(MeshError, match="outside"):
        m.evaluate(1.5)
    with pytest.raises(MeshError, match="not finite"):
        m.evaluate([0.2, np.nan])
    with pytest.raises(MeshError, match="der"):
        m.evaluate(0.5, 6)
    with pytest.raises(MeshError, match="shape"):
        m.with_q(np.zeros(5))
    with pytest.raises(MeshError):
        CableMesh.straight(0.0, 2)
    assert issubclass(MeshError, ValueError)


def test_closest_point_at_a_kink_and_beyond_the_ends():
    """An L-shaped polyline: points in the corner's outer region project onto the joint."""
    from scipy.interpolate import BSpline

    m = ancf.from_bspline(BSpline([0, 0, 1, 2, 2.0], [[0, 0, 0], [1, 0, 0], [1, 1, 0.0]], 1))
    assert m.joints.size == 1
    x, d = m.closest_point([[1.5, -0.5, 0], [2, -3, 0], [-1, -1, 0], [1.2, 3, 0]])
    assert_allclose(x, [1.0, 1.0, 0.0, 2.0], atol=1e-12)
    assert_allclose(d, [np.sqrt(0.5), np.sqrt(10), np.sqrt(2), np.hypot(0.2, 2)], rtol=1e-12)


def test_closest_point_is_the_global_minimum_on_random_splines(rng):
    """Random clamped splines of degree 1..5 with repeated knots: never worse than a dense
    brute-force search of the same curve (a local minimum would be)."""
    from scipy.interpolate import BSpline

    for _ in range(40):
        k = int(rng.integers(1, 6))
        n_int = int(rng.integers(2, 15))
        inner = np.sort(rng.uniform(0, 1, n_int))
        t = np.r_[[0.0] * (k + 1), np.repeat(inner, rng.integers(1, k + 1, n_int)), [1.0] * (k + 1)]
        spl = BSpline(t, rng.normal(size=(t.size - k - 1, 3)), k)
        m = ancf.from_bspline(spl)
        pts = rng.normal(size=(15, 3))
        x, d = m.closest_point(pts)
        xs = np.linspace(0, 1, 20001)
        brute = np.linalg.norm(spl(xs)[None] - pts[:, None], axis=2).min(axis=1)
        assert np.all(d <= brute + 1e-9)
        assert_allclose(np.linalg.norm(spl(x) - pts, axis=1), d, rtol=1e-9, atol=1e-12)
