"""Curvature continuity for Beam3243 meshes: Model(c2=True), the continuity record, B-splines.

References: the r_xx constraints of a cubic ANCF mesh and their B-spline basis (Lan & Shabana
2010; Piegl & Tiller, The NURBS Book, 2.5: multiplicity p - c at a C^c knot); beam theory for
the cantilever (Timoshenko & Gere, Mechanics of Materials, tip load P L^3 / 3EI plus the shear
term P L / kGA) and the clamped-free bending frequency (beta_1 L = 1.87510407).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.interpolate import BSpline

import ancf
from ancf.beam import BeamMesh
from ancf.elements import Beam3243
from ancf.errors import MeshError

SEC = ancf.Section.rectangle(0.1, 0.2, E=2.1e11, nu=0.3, rho=7850)


def _line_arc(R=20.0, a=10.0):
    """Line of length ``a`` along x, then an arc of radius ``R`` turning left, rising
    linearly in z: C1 at ``x = a`` (the curvature jumps from 0 to ~1/R)."""
    def c(x, nu=0):
        x = np.asarray(x, dtype=float)
        s = np.maximum(x - a, 0.0)
        th = s / R
        line = x <= a
        out = np.empty(x.shape + (3,))
        if nu == 0:
            out[:, 0] = np.where(line, x, a + R * np.sin(th))
            out[:, 1] = np.where(line, 0.0, R * (1 - np.cos(th)))
            out[:, 2] = 0.01 * x
        elif nu == 1:
            out[:, 0] = np.where(line, 1.0, np.cos(th))
            out[:, 1] = np.where(line, 0.0, np.sin(th))
            out[:, 2] = 0.01
        else:
            out[:, 0] = np.where(line, 0.0, -np.sin(th) / R)
            out[:, 1] = np.where(line, 0.0, np.cos(th) / R)
            out[:, 2] = 0.0
        return out
    return c


def _beam(h=2.5, c2=True, record=True):
    x = np.linspace(0.0, 30.0, round(30.0 / h) + 1)
    cable = ancf.fit(_line_arc(), x, c2=c2, c1_at=[10.0])
    beam = BeamMesh.from_curve(cable, up=(0.0, 0.0, 1.0))
    if not record:
        beam = BeamMesh(beam.x, beam.r, beam.r_x, beam.r_y, beam.r_z)
    return beam


def _rxx_jumps(mesh):
    """|r_xx(end of element e) - r_xx(start of e + 1)| at every interior node, from the
    element's own shape functions (independent of the constraint matrices)."""
    c = mesh.q[mesh.element_dofs].reshape(mesh.n_elements, 8, 3)
    L = mesh.element_lengths
    end = np.array([Beam3243.shape_functions([1.0], Le, 2)[0] for Le in L[:-1]])
    start = np.array([Beam3243.shape_functions([0.0], Le, 2)[0] for Le in L[1:]])
    return np.linalg.norm(np.einsum("ek,ekc->ec", end, c[:-1]) - np.einsum("ek,ekc->ec", start, c[1:]),
                          axis=1)


def test_record_is_carried_from_the_cable_and_kept_by_with_q():
    beam = _beam()
    i = int(np.flatnonzero(beam.x == 10.0)[0])
    assert beam.c1_nodes.tolist() == [i]
    assert beam.continuity.tolist() == [1 if n == i else 2 for n in range(1, beam.n_nodes - 1)]
    moved = beam.with_q(beam.q * 1.01)
    assert moved.c1_nodes.tolist() == [i]
    assert moved.continuity.tolist() == beam.continuity.tolist()
    assert beam.centreline().c1_nodes.tolist() == [i]


def test_c2_model_leaves_a_c2_input_in_place_and_keeps_the_recorded_break():
    beam = _beam()
    model = ancf.Model(beam, SEC, c2=True)
    # the input is C2 in each chain: nothing moves (< 1e-10 m), positions, slopes, sections
    assert np.abs(model.mesh.q - beam.q).max() < 1e-10
    jumps = _rxx_jumps(beam)
    i = beam.c1_nodes[0]
    assert jumps[i - 1] == pytest.approx(1 / 20.0, rel=0.05)  # the line-arc curvature jump
    # the same coordinates without the record: the projection smooths across the break
    blind = ancf.Model(_beam(record=False), SEC, c2=True)
    assert np.abs(blind.mesh.r - beam.r).max() > 1e-3


def test_c2_projection_is_the_least_squares_c2_mesh():
    """A C1 (plain cubic) input is replaced by its projection: C2 at every node except the
    recorded one, and no other C2 mesh is closer (the normal equations hold)."""
    beam = _beam(c2=False)
    assert _rxx_jumps(beam)[np.arange(beam.n_nodes - 2) != beam.c1_nodes[0] - 1].max() > 1e-6
    model = ancf.Model(beam, SEC, c2=True)
    j = _rxx_jumps(model.mesh)
    keep = np.arange(j.size) == beam.c1_nodes[0] - 1
    assert j[~keep].max() < 1e-12 * np.abs(beam.r).max()
    assert j[keep][0] > 1e-2
    B = model.c2_basis
    assert np.abs(B.T @ (model.mesh.q - beam.q)).max() < 1e-9 * np.abs(beam.q).max()
    assert_allclose(model.mesh.r_y, beam.r_y, atol=0)  # the section vectors are free


def test_c2_basis_and_constraints_of_a_beam():
    beam = _beam()
    n = beam.n_elements
    B = ancf.c2_basis(beam)
    C = ancf.c2_constraints(beam)
    # 3 (n + 3) centreline coordinates, 3 more for the double knot, 6 per node of section
    assert B.shape == (beam.n_dofs, 3 * (n + 3) + 3 + 6 * beam.n_nodes)
    assert C.shape == (3 * (beam.n_nodes - 3), beam.n_dofs)
    assert np.abs((C @ B).toarray()).max() < 1e-12
    rank = np.linalg.matrix_rank(B.toarray())
    assert rank == B.shape[1]
    assert rank == beam.n_dofs - C.shape[0]  # B spans exactly the null space of C


def test_loaded_c2_beam_stays_c2_except_at_the_recorded_node():
    beam = _beam()
    i = beam.c1_nodes[0]
    model = ancf.Model(beam, SEC, c2=True).clamp(0).point_force(-1, (0.0, 2e2, -3e2))
    model.end_moment(-1, 1e3 * beam.r_x[-1] / np.linalg.norm(beam.r_x[-1]))
    res = ancf.solve_static(model, steps=2)
    assert np.abs(res.mesh.r[-1] - beam.r[-1]).max() > 1e-3  # it did deform
    j = _rxx_jumps(res.mesh)
    other = np.arange(j.size) != i - 1
    assert j[other].max() < 1e-11
    assert j[i - 1] > 0.2 * _rxx_jumps(beam)[i - 1]  # not smoothed: the curvature still jumps
    assert res.mesh.c1_nodes.tolist() == [i]


def _loaded_tip(h, c2):
    beam = _beam(h)
    m = ancf.Model(beam, SEC, c2=c2).clamp(0).point_force(-1, (0.0, 2e2, -3e2))
    m.end_moment(-1, 1e3 * beam.r_x[-1] / np.linalg.norm(beam.r_x[-1]))
    return ancf.solve_static(m, steps=2).mesh.r[-1]


def test_c2_curved_beam_converges_to_the_free_beam_solution():
    """The C2 beam (line-arc with its recorded C1 node, bending both ways plus torsion)
    converges under refinement to the unconstrained beam's fine-mesh solution."""
    ref = _loaded_tip(0.3125, False)
    hs = [2.5, 1.25, 0.625]
    err = [np.linalg.norm(_loaded_tip(h, True) - ref) for h in hs]
    order = np.polyfit(np.log(hs), np.log(err), 1)[0]
    assert order > 2.0
    assert err[-1] < 2e-3


def test_c2_cantilever_converges_to_timoshenko_as_the_free_beam():
    """Tip load (linear range): the C2 beam converges under refinement (Cauchy differences of
    the tip deflection, at least first order; second with the continuum formulation), lies
    within 3e-4 of Timoshenko's tip deflection at 32 elements, and costs at most 15 % more
    error than the unconstrained beam on the same mesh (or 1e-6 of the deflection)."""
    L, P = 2.0, 10.0
    sec = ancf.Section.rectangle(0.05, 0.05, E=2.1e11, nu=0.3, rho=7850)
    ref = P * L**3 / (3 * sec.E * sec.I_y) + P * L / (sec.k_z * sec.G * sec.A)
    ns, w_c2 = (8, 16, 32, 64), []
    for ne in ns:
        w = []
        for c2 in (True, False):
            m = ancf.Model(BeamMesh.straight(L, ne), sec, c2=c2).clamp(0).point_force(-1, (0.0, 0.0, -P))
            w.append(-ancf.solve_static(m, steps=1).mesh.r[-1, 2])
        w_c2.append(w[0])
        assert abs(w[0] - w[1]) <= 0.15 * abs(w[1] - ref) + 1e-6 * ref
    cauchy = np.abs(np.diff(w_c2))
    hs = L / np.array(ns[:-1])
    assert np.polyfit(np.log(hs), np.log(cauchy), 1)[0] > 0.9
    assert abs(w_c2[2] / ref - 1) < 3e-4


def test_c2_eigen_and_dynamics():
    L = 2.0
    sec = ancf.Section.rectangle(0.04, 0.04, E=2.1e11, nu=0.3, rho=7850)
    m = ancf.Model(BeamMesh.straight(L, 12), sec, c2=True).clamp(0)
    om, _ = ancf.eigen(m, 2)
    ref = 1.87510407**2 * np.sqrt(sec.E * sec.I_y / (sec.rho * sec.A * L**4))
    assert om[0] == pytest.approx(ref, rel=5e-3)  # the two bending directions (square section)
    assert om[1] == pytest.approx(ref, rel=5e-3)
    m.point_force(-1, (0.0, 0.0, -200.0))
    out = ancf.solve_dynamic(m, 2e-3, 2e-4)
    C = ancf.c2_constraints(m.mesh)
    assert np.abs(C @ out.q.T).max() < 1e-10
    assert np.abs(out.q[-1] - m.mesh.q).max() > 1e-7


def test_to_bspline_exact_with_the_recorded_knots():
    beam = _beam()
    res = ancf.solve_static(ancf.Model(beam, SEC, c2=True).clamp(0).point_force(-1, (0.0, 0.0, -5e4)),
                            steps=1)
    xs = np.linspace(0.0, 30.0, 601)
    for mesh in (beam, res.mesh):
        sp = mesh.to_bspline()
        r = sp["r"]
        # knots: simple at C2 nodes, double at the C1 node (n + 3 + 1 control points)
        inner, counts = np.unique(r.t[4:-4], return_counts=True)
        assert_allclose(inner, mesh.x[1:-1], atol=0)
        assert counts.tolist() == [2 if n == mesh.c1_nodes[0] else 1 for n in range(1, mesh.n_nodes - 1)]
        assert r.c.shape == (mesh.n_elements + 4, 3)
        for key, field, ders in (("r", mesh.evaluate, (0, 1, 2)),
                                 ("r_y", lambda x, d, m=mesh: m.evaluate_gradient(x, "y", d), (0, 1)),
                                 ("r_z", lambda x, d, m=mesh: m.evaluate_gradient(x, "z", d), (0, 1))):
            s = sp[key]
            # an independent scipy BSpline on the same data, and the mesh's own evaluation
            ref = BSpline(np.asarray(s.t), np.asarray(s.c), s.k)
            for d in ders:
                inside = xs[(xs % 2.5) != 0] if d else xs  # derivatives: inside elements
                assert_allclose(s(inside, d), field(inside, d), atol=1e-12 * max(1.0, 30.0 ** (1 - d)))
                assert_allclose(ref(inside, d), s(inside, d), atol=1e-13)
        assert sp["r_y"].k == 1 and np.unique(sp["r_y"].t[2:-2]).size == mesh.n_nodes - 2
    assert ancf.to_bspline(beam).c.shape == beam.to_bspline()["r"].c.shape


def test_from_bspline_curve_records_its_knots():
    t = np.array([0, 0, 0, 0, 1, 2, 2, 3, 4, 4, 4, 4], dtype=float)
    c = np.array([[0, 0, 0], [1, 0, 0], [2, 0.3, 0], [3, 1, 0.1], [4, 1.2, 0.3], [5, 1.1, 0.4],
                  [6, 1.5, 0.4], [7, 2, 0.5]], dtype=float)
    spl = BSpline(t, c, 3)
    beam = BeamMesh.from_curve(spl)
    assert beam.x.tolist() == [0, 1, 2, 3, 4]
    assert beam.continuity.tolist() == [2, 1, 2]
    assert beam.c1_nodes.tolist() == [2]
    xs = np.linspace(0, 4, 81)
    assert_allclose(beam.evaluate(xs), spl(xs), atol=1e-13)
    assert_allclose(beam.to_bspline()["r"](xs), spl(xs), atol=1e-13)
    # a triple knot is a kink: a beam joint there (through ancf.from_bspline), exact
    kink = BSpline(np.array([0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2], dtype=float), c[:7], 3)
    kb = BeamMesh.from_curve(kink)
    assert kb.x.tolist() == [0, 1, 1, 2] and kb.joints.tolist() == [1]
    assert kb.continuity.tolist() == [0]
    xs = np.array([0.0, 0.3, 0.99, 1.01, 1.7, 2.0])
    assert_allclose(kb.evaluate(xs), kink(xs), atol=1e-13)
    with pytest.raises(MeshError, match="kink"):  # sampled at given nodes: no joint possible
        BeamMesh.from_curve(kink, x=[0.0, 1.0, 2.0])


def test_bad_records_and_options():
    beam = _beam()
    with pytest.raises(MeshError, match="continuity"):
        BeamMesh(beam.x, beam.r, beam.r_x, beam.r_y, beam.r_z, continuity=[2, 2])
    with pytest.raises(MeshError, match="c1_nodes"):
        BeamMesh(beam.x, beam.r, beam.r_x, beam.r_y, beam.r_z, c1_nodes=[0])
    q5 = ancf.CableMesh.straight(1.0, 2, order=5)
    with pytest.raises(ancf.errors.ParameterError, match="c2=True"):
        ancf.Model(q5, SEC, c2=True)


@settings(max_examples=25, deadline=None)
@given(st.integers(3, 9), st.integers(0, 10_000), st.booleans())
def test_random_c2_spline_beam_round_trip(n_knots, seed, double):
    """A random cubic B-spline (simple knots, optionally one double knot) as a beam: the record
    matches its knots, Model(c2=True) leaves it in place and to_bspline gives the spline back."""
    rng = np.random.default_rng(seed)
    inner = np.sort(rng.uniform(0.5, 9.5, n_knots))
    inner = inner[np.concatenate([[True], np.diff(inner) > 0.3])]
    dbl = inner[rng.integers(inner.size)] if double else None
    knots = np.sort(np.concatenate([inner, [dbl] if double else []]))
    t = np.concatenate([[0.0] * 4, knots, [10.0] * 4])
    nc = t.size - 4
    c = np.c_[np.linspace(0.0, 10.0, nc), rng.normal(0, 0.5, (nc, 2))]
    spl = BSpline(t, c, 3)
    beam = BeamMesh.from_curve(spl)
    expect = [1 if double and xn == dbl else 2 for xn in beam.x[1:-1]]
    assert beam.continuity.tolist() == expect
    model = ancf.Model(beam, SEC, c2=True)
    assert np.abs(model.mesh.q - beam.q).max() < 1e-10
    back = beam.to_bspline()["r"]
    assert_allclose(back.t, t, atol=1e-12)
    assert_allclose(back.c, c, atol=1e-10)


def test_to_bspline_of_a_loaded_unconstrained_beam_has_the_c1_knots_it_needs():
    """Without c2 the loaded centreline is only C1 at the nodes (its r_xx jumps): the record
    is not trusted over the coordinates, every knot is double and the spline is exact."""
    beam = _beam()
    res = ancf.solve_static(ancf.Model(beam, SEC).clamp(0).point_force(-1, (0.0, 0.0, -5e4)), steps=1)
    assert _rxx_jumps(res.mesh).min() > 1e-6
    r = res.mesh.to_bspline()["r"]
    assert (np.unique(r.t[4:-4], return_counts=True)[1] == 2).all()
    x = np.linspace(0.0, 30.0, 601)
    assert_allclose(r(x), res.mesh.evaluate(x), atol=1e-12 * 30.0, rtol=0)


# ----------------------------------------------------------------------------- joints (kinks)
def _l_frame(a=2.0, b=1.5, ne=16):
    """An L-frame: arm 1 along x (length a), arm 2 along y (length b), a joint at the corner."""
    x1, x2 = np.linspace(0.0, a, ne + 1), np.linspace(a, a + b, ne + 1)
    x = np.concatenate([x1, x2])
    r = np.concatenate([np.c_[x1, 0 * x1, 0 * x1], np.c_[a + 0 * x2, x2 - a, 0 * x2]])
    rx = np.concatenate([np.tile([1.0, 0.0, 0.0], (ne + 1, 1)), np.tile([0.0, 1.0, 0.0], (ne + 1, 1))])
    return BeamMesh.from_curve(ancf.CableMesh(x, r, rx))


def test_rigid_beam_joint_carries_bending_into_torsion():
    """Out-of-plane tip force on a clamped L-frame (linear frame theory, e.g. Timoshenko &
    Gere): w = F b^3 / 3EI + F a^3 / 3EI + F a b^2 / GJ + F (a + b) / kGA; the corner turns
    arm 2's bending moment into arm 1's torque, which a cable's kink cannot carry. The
    corner is as rigid as the sections next to it (the tie carries the whole gradient, strains
    included; docs/beam.md): 8 elements per arm, elements longer than the section depth."""
    a, b = 2.0, 1.5
    sec = ancf.Section.rectangle(0.05, 0.08, E=2.1e11, nu=0.3, rho=7850)
    beam = _l_frame(a, b, ne=8)
    assert beam.joints.tolist() == [8]
    F = 100.0
    res = ancf.solve_static(ancf.Model(beam, sec).clamp(0).point_force(-1, (0.0, 0.0, -F)), steps=1)
    w = beam.r[-1, 2] - res.mesh.r[-1, 2]
    EI = sec.E * sec.I_y
    ref = F * b**3 / (3 * EI) + F * a**3 / (3 * EI) + F * a * b**2 / (sec.G * sec.J) \
        + F * (a + b) / (sec.k_z * sec.G * sec.A)
    assert w == pytest.approx(ref, rel=2e-3)
    torsion = F * a * b**2 / (sec.G * sec.J)
    assert torsion > 0.7 * ref  # the torsion part dominates: a corner without torsion would fail


def test_rigid_beam_joint_is_objective():
    """The joint rows hold for every rigid motion of the kinked reference, and such a motion
    stores no energy (a rotation out of the kink's plane included)."""
    from scipy.spatial.transform import Rotation

    from ancf.beam import beam_element_forces

    sec = ancf.Section.rectangle(0.05, 0.08, E=2.1e11, nu=0.3, rho=7850)
    beam = _l_frame(ne=4)
    model = ancf.Model(beam, sec)
    Q = Rotation.from_rotvec([0.9, -0.4, 0.3]).as_matrix()
    v = beam.q.reshape(-1, 4, 3)
    vr = v @ Q.T
    vr[:, 0] += (1.0, -2.0, 0.5)
    q = vr.ravel()
    res = [abs(c @ q[d] - g) for d, c, g in model.constraints]
    assert len(res) == 9 and max(res) < 1e-13
    _, _, u = beam_element_forces(model, q, False)
    assert abs(u).max() < 1e-12 * sec.E * sec.A
    # a deformed state that breaks the corner's angle violates them
    bent = beam.q.copy()
    j = (int(beam.joints[0]) + 1) * 12
    bent[j + 3 : j + 6] = (0.1, 1.0, 0.0)  # r_x right of the joint turned
    assert max(abs(c @ bent[d] - g) for d, c, g in model.constraints) > 0.05
