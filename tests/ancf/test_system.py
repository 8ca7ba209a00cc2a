"""ancf.System: one assembled system for every solver, checked against independent paths
(full-space sparse assembly of ancf.forces, dense linear algebra)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from ancf import _kernels, forces
from ancf.system import DeadLoads, ElasticCable, EndMoments, KinkJoints


@pytest.fixture
def rng():
    return np.random.default_rng(2024)


def _kinked_model():
    """A clamped cable with a 25 deg rigid kink at x = 1, a tip force, gravity and a tip
    moment: every force contribution present."""
    x = np.array([0.0, 0.5, 1.0, 1.0, 1.5, 2.0])
    a = np.radians(25.0)
    t = np.tile([1.0, 0.0, 0.0], (6, 1))
    t[3:] = [np.cos(a), np.sin(a), 0.0]
    r = np.c_[x, 0 * x, 0 * x]
    r[3:] = r[2] + (x[3:, None] - 1.0) * t[3:]
    sec = ancf.Section(E=1e7, A=1e-3, I=1e-7, rho=2000.0)
    model = ancf.Model(ancf.CableMesh(x, r, t), sec).clamp(0)
    return model.point_force(-1, (0.0, -0.3, 0.1)).gravity(9.81).end_moment(-1, (0.05, 0.0, 0.2))


def test_contributions_and_residual_equal_the_full_space_assembly(rng):
    """T^T (f_el + f_joint - lam (F + Q)) from ancf.forces (scipy sparse, full coordinates)
    equals the fused reduced residual of the System, and the band tangent equals T^T (K -
    lam dQ/dq) T, at a perturbed state."""
    model = _kinked_model()
    sys_ = model.system()
    kinds = [type(c) for c in sys_.contributions]
    assert kinds == [ElasticCable, KinkJoints, DeadLoads, EndMoments]
    assert len(sys_.joints) == 1 and len(sys_.moments) == 1
    d = sys_.project(model.mesh.q) + 1e-3 * rng.normal(size=sys_.n)
    q = sys_.expand(d)
    lam = 0.7
    f, K = forces.elastic_forces(model, q)
    Q, mdofs, dQ = forces.moment_forces(model, q)
    T = sys_.reduction.T
    r_ref = T.T @ (f - lam * (forces.dead_loads(model) + Q))
    assert_allclose(sys_.residual(d, lam), r_ref, rtol=1e-12, atol=1e-12 * np.abs(r_ref).max())
    Kq = K.toarray()
    for k in range(mdofs.shape[0]):
        Kq[np.ix_(mdofs[k], mdofs[k])] -= lam * dQ[k]
    K_ref = (T.T @ Kq @ T)
    K_sys = sys_.tangent(d, lam).toarray()
    assert_allclose(K_sys, K_ref, rtol=0, atol=1e-10 * np.abs(K_ref).max())


def test_solvers_take_a_model_or_its_system():
    model = _kinked_model()
    a = ancf.solve_static(model, steps=4)
    b = ancf.solve_static(ancf.System(model), steps=4)
    assert_allclose(a.q, b.q, rtol=0, atol=0)
    assert a.reference is model.mesh
    w1, _ = ancf.eigen(model, 3)
    w2, _ = ancf.eigen(model.system(), 3)
    assert_allclose(w1, w2, rtol=1e-13)
    d1 = ancf.solve_dynamic(model, 0.01, 1e-3)
    d2 = ancf.solve_dynamic(model.system(), 0.01, 1e-3)
    assert_allclose(d1.q, d2.q, rtol=0, atol=0)
    with pytest.raises(ancf.ParameterError, match="Model"):
        ancf.solve_static("model")


def test_a_changed_model_gets_a_new_system():
    model = ancf.Model(ancf.CableMesh.straight(1.0, 4), ancf.Section(E=1e7, A=1e-3, I=1e-7))
    s1 = model.system()
    assert model.system() is s1
    model.clamp(0)
    s2 = model.system()
    assert s2 is not s1 and s2.n == s1.n - 5
    model.point_force(-1, (0.0, -1.0, 0.0))
    assert model.system() is not s2
    assert_allclose(model.system().dead.F[-6:-3], [0.0, -1.0, 0.0])


def test_mass_band_equals_the_full_mass_matrix_reduced():
    model = _kinked_model()
    sys_ = model.system()
    T = sys_.reduction.T
    M_ref = (T.T @ forces.mass_matrix(model) @ T).toarray()
    assert_allclose(sys_.mass().toarray(), M_ref, rtol=0, atol=1e-14 * np.abs(M_ref).max())


@pytest.mark.parametrize("n, kl, ku", [(1, 0, 0), (7, 1, 2), (40, 5, 3), (60, 11, 11)])
def test_banded_lu_with_pivoting_against_dense_solve(rng, n, kl, ku):
    """The numba banded LU with partial pivoting (LAPACK dgbtf2's algorithm) solves random
    non-symmetric band systems, including ones whose diagonal is zero (pivoting needed), as
    numpy's dense solve does; a singular matrix reports its zero pivot."""
    A = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - kl), min(n, i + ku + 1)):
            A[i, j] = rng.normal()
    if kl > 0:
        np.fill_diagonal(A, 0.0)  # forces row interchanges
    if n == 1:
        A[0, 0] = 2.0
    ab = np.zeros((2 * kl + ku + 1, n), order="F")
    for i in range(n):
        for j in range(max(0, i - kl), min(n, i + ku + 1)):
            ab[kl + ku + i - j, j] = A[i, j]
    b = rng.normal(size=n)
    ipiv = np.empty(n, dtype=np.int64)
    assert _kernels._band_lu(ab, kl, ku, ipiv) == 0
    x = b.copy()
    _kernels._band_lu_solve(ab, kl, ku, ipiv, x)
    assert_allclose(x, np.linalg.solve(A, b), rtol=1e-9, atol=1e-9 * np.abs(x).max())
    sing = np.zeros((2 * kl + ku + 1, n), order="F")
    assert _kernels._band_lu(sing, kl, ku, ipiv) == 1
