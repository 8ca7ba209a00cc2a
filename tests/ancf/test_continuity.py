"""The continuity record of a mesh: set by its builder, used by to_bspline, c2_basis and
Model(c2=True) instead of numbers that carry round-off.

The test curve is a plane Line(40) - Arc(50, R = 250) - Line(30) in arc length, C1 at the two
tangent points (its curvature jumps from 0 to 1/250 and back), meshed with 8 m elements.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import BSpline

import ancf
from ancf import CableMesh, MeshError

R = 250.0
S1, S2, S3 = 40.0, 90.0, 120.0  # ends of the line, the arc and the second line


def line_arc_line(offset=0.0):
    """``curve(s, nu)`` of the plane Line(40) - Arc(50, R) - Line(30), exact derivatives
    (right-continuous at the tangent points), shifted by ``offset`` in x and y."""
    a1 = (S2 - S1) / R
    p1 = np.array([S1 + R * np.sin(a1), R * (1 - np.cos(a1)), 0.0])
    t1 = np.array([np.cos(a1), np.sin(a1), 0.0])

    def curve(s, nu=0):
        s = np.asarray(s, dtype=float)
        z = np.zeros_like(s)
        a = np.clip(s - S1, 0.0, S2 - S1) / R
        arc = [np.stack([S1 + R * np.sin(a), R * (1 - np.cos(a)), z], -1),
               np.stack([np.cos(a), np.sin(a), z], -1),
               np.stack([-np.sin(a) / R, np.cos(a) / R, z], -1),
               np.stack([-np.cos(a) / R**2, -np.sin(a) / R**2, z], -1)]
        first = [np.stack([s, z, z], -1), np.stack([1 + z, z, z], -1)]
        second = [p1 + (s - S2)[:, None] * t1, np.broadcast_to(t1, (s.size, 3))]
        on_first = (s < S1)[:, None]
        on_second = (s >= S2)[:, None]
        if nu >= 2:
            out = np.where(on_first | on_second, 0.0, arc[min(nu, 3)] if nu <= 3 else 0 * arc[0])
        else:
            out = np.where(on_first, first[nu], np.where(on_second, second[nu], arc[nu]))
        if nu == 0:
            out = out + np.array([offset, offset, 0.0])
        return out

    return curve


def exact_curvature(s):
    return np.where((s > S1) & (s < S2), 1.0 / R, 0.0)


def nodes(h=8.0):
    parts = [np.linspace(a, b, int(np.ceil((b - a) / h)) + 1) for a, b in ((0, S1), (S1, S2), (S2, S3))]
    return np.unique(np.concatenate(parts))


def rail_mesh(offset=0.0, c2=True):
    return ancf.fit(line_arc_line(offset), nodes(), order=3, c2=c2, c1_at=[S1, S2])


def inner_knot_multiplicities(spl):
    return np.unique(spl.t, return_counts=True)[1][1:-1]


@pytest.mark.parametrize("offset", [0.0, 1e5])
def test_knot_count_equals_the_curves_continuity(offset):
    """16 elements, C2 except at the two tangent points: 16 + 3 + 2 = 21 control points (a
    double knot at each tangent point, simple knots elsewhere), not 24 (the old guess put
    double knots at nodes of the last tangent whose r_xx jumps are round-off, 2e-15)."""
    mesh = rail_mesh(offset)
    assert mesh.n_elements == 16
    assert mesh.x[mesh.c1_nodes].tolist() == [S1, S2]
    spl = ancf.to_bspline(mesh)
    assert spl.c.shape == (21, 3)
    t_inner = np.unique(spl.t)[1:-1]
    mult = inner_knot_multiplicities(spl)
    assert_allclose(t_inner[mult == 2], [S1, S2], rtol=0, atol=0)
    assert set(mult[mult != 2].tolist()) == {1}
    xs = np.linspace(0.0, S3, 1201)
    assert_allclose(spl(xs), mesh.evaluate(xs), rtol=0, atol=1e-11 * max(offset, S3))
    # the same coordinates without a record (raw arrays): numerical detection with a
    # tolerance relative to the mesh's scale finds the same continuity
    raw = CableMesh(mesh.x, mesh.r, mesh.r_x)
    assert raw.continuity is None
    assert ancf.to_bspline(raw).c.shape == (21, 3)


def test_c2_model_keeps_the_recorded_breaks():
    """Model(mesh, section, c2=True) on the recorded mesh does not smooth across the tangent
    points: the nodes do not move and the curvature stays that of the interpolant (error
    against the exact 0 / 1/250 / 0 of the curve 1.4e-7 1/m inside the segments, asserted
    below 1e-6). The same coordinates without the record are projected across both breaks
    (the old result: nodes moved by 0.5 mm, curvature error 1.4e-3 1/m, a third of the
    curvature 4e-3 1/m)."""
    mesh = rail_mesh()
    sec = ancf.Section(E=2.1e11, A=7.7e-3, I=3.0e-5, rho=7850.0)
    model = ancf.Model(mesh, sec, c2=True)
    assert np.abs(model.mesh.r - mesh.r).max() < 1e-10
    assert np.abs(model.mesh.r_x - mesh.r_x).max() < 1e-12
    assert model.mesh.c1_nodes.tolist() == mesh.c1_nodes.tolist()
    # curvature at interior points of every element (away from the tangent points)
    xi = np.array([0.25, 0.5, 0.75])
    xs = (mesh.element_starts[:, None] + mesh.element_lengths[:, None] * xi).ravel()
    err = np.abs(model.mesh.curvature(xs) - exact_curvature(xs)).max()
    assert err < 1e-6, err
    # the record is what keeps it: the raw mesh is smoothed across the breaks
    smoothed = ancf.Model(CableMesh(mesh.x, mesh.r, mesh.r_x), sec, c2=True).mesh
    assert np.abs(smoothed.r - mesh.r).max() > 1e-4
    assert np.abs(smoothed.curvature(xs) - exact_curvature(xs)).max() > 1e-3
    # under load the C2 model stays C1 at the breaks and C2 elsewhere
    loaded = ancf.Model(mesh, sec, c2=True, relative_strain=True).clamp(0).clamp(-1)
    loaded.point_force(8, (0.0, 0.0, -1e2))
    res = ancf.solve_static(loaded, steps=2)
    assert abs(res.displacement(8)[2]) > 1e-3
    d = res.mesh
    e = np.arange(d.n_elements - 1)
    jumps = np.abs(d.evaluate_element(e, 1.0, 2) - d.evaluate_element(e + 1, 0.0, 2)).max(axis=1)
    at_break = np.isin(d.element_nodes[e, 1], mesh.c1_nodes)
    assert jumps[~at_break].max() < 1e-9 * jumps[at_break].max()
    assert jumps[at_break].min() > 0.5 / R


def test_with_q_keeps_the_record_and_to_bspline_checks_it():
    mesh = rail_mesh()
    moved = mesh.with_q(mesh.q + np.tile([1.0, 2.0, 3.0, 0.0, 0.0, 0.0], mesh.n_nodes))
    assert moved.continuity.tolist() == mesh.continuity.tolist()
    assert moved.c1_nodes.tolist() == mesh.c1_nodes.tolist()
    assert ancf.to_bspline(moved).c.shape == (21, 3)  # a translation keeps the smoothness
    # coordinates that break the recorded C2 (a perturbed slope) are detected, never trusted
    q = mesh.q.copy()
    q[6 * 3 + 4] += 1e-3  # r_x, y, of node 3 (inside the first line)
    bent = mesh.with_q(q)
    spl = ancf.to_bspline(bent)
    xs = np.linspace(0.0, S3, 1201)
    assert_allclose(spl(xs), bent.evaluate(xs), rtol=0, atol=1e-11 * S3)
    assert spl.c.shape[0] > 21


def test_recorded_continuity_of_each_builder():
    x = np.linspace(0.0, 4.0, 5)
    curve = line_arc_line()
    c1 = ancf.fit(curve, x * 30, order=3)
    assert c1.continuity.tolist() == [1, 1, 1] and c1.c1_nodes.size == 0
    c5 = ancf.fit(curve, x * 30, order=5)
    assert c5.continuity.tolist() == [2, 2, 2]
    assert CableMesh.straight(2.0, 4).continuity.tolist() == [2, 2, 2]
    assert CableMesh.straight(2.0, 4, order=5).continuity.tolist() == [4, 4, 4]
    # from_bspline: C^(k - m) at a knot of multiplicity m; a cubic with a double knot is C1
    t = np.r_[[0.0] * 4, 1.0, 2.0, 2.0, 3.0, [4.0] * 4]
    spl = BSpline(t, np.random.default_rng(1).normal(size=(t.size - 4, 3)), 3)
    m = ancf.from_bspline(spl)
    assert m.continuity.tolist() == [2, 1, 2]
    assert m.x[m.c1_nodes].tolist() == [2.0]
    assert inner_knot_multiplicities(ancf.to_bspline(m)).tolist() == [1, 2, 1]
    # a quintic from a degree-5 spline with a knot of multiplicity 4 is a C1 joint
    t5 = np.r_[[0.0] * 6, [1.0] * 4, [2.0] * 6]
    m5 = ancf.from_bspline(BSpline(t5, np.random.default_rng(2).normal(size=(t5.size - 6, 3)), 5))
    assert m5.joints.tolist() == [1] and m5.continuity.tolist() == [1]
    assert inner_knot_multiplicities(ancf.to_bspline(m5)).tolist() == [4]


def test_interpolate_c1_joint_and_bad_input():
    x = np.array([0.0, 1.0, 1.0, 2.0])
    r = np.c_[x, 0 * x, 0 * x]
    t = np.tile([1.0, 0.0, 0.0], (4, 1))
    rxx = np.zeros((4, 3))
    rxx[2] = [0.0, 0.5, 0.0]
    m = ancf.interpolate(x, r, t, rxx, c1_at=[1.0])
    assert m.continuity.tolist() == [1]
    assert ancf.interpolate(x, r, t, rxx).continuity.tolist() == [0]
    bent = t.copy()
    bent[2] = [0.0, 1.0, 0.0]
    with pytest.raises(MeshError, match="not C1"):
        ancf.interpolate(x, r, bent, c1_at=[1.0])
    with pytest.raises(MeshError, match="C2 by construction"):
        ancf.interpolate([0, 1, 2], np.zeros((3, 3)), np.ones((3, 3)), np.zeros((3, 3)), c1_at=[1.0])
    with pytest.raises(MeshError, match="c1_at value 0.5"):
        ancf.interpolate([0, 1, 2], np.zeros((3, 3)), np.ones((3, 3)), c1_at=[0.5])
    with pytest.raises(ancf.ParameterError, match="c2=True"):
        ancf.interpolate([0, 1, 2], np.zeros((3, 3)), np.ones((3, 3)), np.zeros((3, 3)), c2=True)
    with pytest.raises(MeshError, match="shape"):
        ancf.interpolate([0, 1, 2], np.zeros((2, 3)), np.ones((3, 3)))
    with pytest.raises(MeshError, match="continuity"):
        CableMesh([0, 1, 2], np.zeros((3, 3)), np.ones((3, 3)), continuity=[0])
    with pytest.raises(MeshError, match="c1_nodes"):
        CableMesh([0, 1, 2], np.zeros((3, 3)), np.ones((3, 3)), c1_nodes=[0])


def test_interpolate_far_from_the_origin_equals_the_shifted_mesh():
    """The C2 slopes are computed relative to the chain's first node: a mesh 1e5 m from the
    origin has the slopes of the same mesh at the origin to the rounding of the stored
    positions over an element (1e5 eps / h = 3e-12; measured 1.3e-12)."""
    near, far = rail_mesh(0.0), rail_mesh(1e5)
    assert_allclose(far.r_x, near.r_x, rtol=0, atol=1e5 * np.finfo(float).eps / 7.0)


def test_c2_axial_rule_restarts_at_recorded_c1_nodes():
    """A C1 node ends one C2 chain and starts the next, so the axial strain u' has a C0 break
    there and one more freedom; the spline rule samples each chain (n + 2 points per chain,
    22 here) and the clamped-clamped C2 rail has no spurious soft mode: its three lowest
    frequencies equal those of an independent quintic (Cable5, C1 joints at the tangent
    points) to 1e-4 (measured 5e-6 .. 5.3e-5 with 8 m elements; sampling the whole rail as
    one chain gave a spurious 0.196 rad/s below the true 0.502 rad/s)."""
    from ancf.forces import c2_spline_rule

    sec = ancf.Section(E=2.1e11, A=7.7e-3, I=3.0e-5, rho=7850.0)
    mesh = rail_mesh()
    _, G = c2_spline_rule(mesh)
    assert (G.diagonal(axis1=1, axis2=2) > 0).sum() == mesh.n_elements + 2 * 3
    w3, _ = ancf.eigen(ancf.Model(mesh, sec, c2=True, relative_strain=True).clamp(0).clamp(-1), 3)
    x5 = np.sort(np.concatenate([nodes(), [S1, S2]]))
    quintic = ancf.fit(line_arc_line(), x5, order=5, c1_at=[S1, S2])
    assert quintic.joints.size == 2 and quintic.continuity.tolist().count(1) == 2
    w5, _ = ancf.eigen(ancf.Model(quintic, sec, relative_strain=True).clamp(0).clamp(-1), 3)
    assert_allclose(w3, w5, rtol=1e-4)


@pytest.mark.parametrize("n_vectors", [2, 3])
def test_detection_on_graded_raw_meshes_keeps_the_spline_equal_to_the_mesh(n_vectors):
    """Without a record the continuity is detected. Random nodal vectors on randomly graded
    elements (lengths from 1e-6 to 5 m, genuine jumps everywhere): every jump is judged on the
    local scale of its derivative, so the spline equals the mesh (a tolerance from the largest
    derivative of the whole mesh, dominated by the shortest element, would call real jumps
    continuous elsewhere and break the equality)."""
    rng = np.random.default_rng(7)
    x = np.sort(np.concatenate([[0.0, 1000.0], rng.uniform(0.0, 1000.0, 199)]))
    x[50] = x[49] + 1e-6  # one very short element
    # r, r_x (Cable3) or r, r_x, r_xx (Cable5)
    mesh = CableMesh(x, *[rng.normal(size=(x.size, 3)) for _ in range(n_vectors)])
    assert mesh.continuity is None
    spl = ancf.to_bspline(mesh)
    xs = np.linspace(0.0, 1000.0, 20001)
    ref = mesh.evaluate(xs)
    assert_allclose(spl(xs), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
