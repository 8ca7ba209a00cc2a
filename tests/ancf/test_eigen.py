"""Natural frequencies of cables (Euler-Bernoulli and axial-bar frequency equations).

References: Euler-Bernoulli ``beta_n L`` roots and axial-bar frequencies
(``tests/ancf/reference_solutions.py``, solved by brentq); a naive Euler-Bernoulli Hermite finite
element model (the linearisation of the cable about a straight state must coincide with it);
the string-beam formula for a pre-tensioned pinned-pinned cable.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from numpy.testing import assert_allclose

import ancf
from ancf.errors import ParameterError

from . import reference_solutions as ref


def _split(omega, modes, mesh):
    """Bending (y or z dominant) and axial (x dominant) frequencies of an x-axis cable."""
    v = np.abs(modes.reshape(mesh.n_nodes, mesh.element.vectors_per_node, 3, -1)).sum(axis=(0, 1))
    frac = v / v.sum(axis=0)
    return omega[frac[0] < 1e-6], omega[frac[0] > 1 - 1e-6]


def _naive_eb(n, L, EI, rhoA, bc):
    """Plain Euler-Bernoulli Hermite FE (textbook element matrices), lowest 3 frequencies."""
    h = L / n
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    m = rhoA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    N = 2 * (n + 1)
    K = np.zeros((N, N))
    M = np.zeros((N, N))
    for e in range(n):
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += k
        M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += m
    fixed = (0, 1) if bc == "clamped-free" else (0, N - 2)
    free = np.setdiff1d(np.arange(N), fixed)
    return np.sqrt(sla.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)[:3])


@pytest.mark.parametrize("bc", ["clamped-free", "pinned-pinned"])
def test_bending_frequencies_converge_to_euler_bernoulli(bc):
    """Each bending mode appears twice (y, z); equals the naive EB Hermite model to 1e-9 and
    converges to the exact (beta_n L)^2 sqrt(EI / rhoA L^4) with order about 4."""
    L = 1.3
    s = ancf.Section.rectangle(0.02, 0.02, E=2.1e11, nu=0.3, rho=7850.0)
    exact = ref.bending_frequencies(bc, 3, L, s.EI, s.rhoA)
    ns = np.array([4, 8, 16])
    errs = []
    for n in ns:
        mesh = ancf.CableMesh.straight(L, n)
        model = ancf.Model(mesh, s)
        model.clamp(0) if bc == "clamped-free" else model.pin(0).pin(-1)
        omega, modes = ancf.eigen(model, 10)
        assert np.all(np.diff(omega) >= 0)
        bend, _ = _split(omega, modes, mesh)
        assert_allclose(bend[0:6:2], bend[1:6:2], rtol=1e-9)
        assert_allclose(bend[0:6:2], _naive_eb(n, L, s.EI, s.rhoA, bc), rtol=1e-9)
        errs.append(bend[0:6:2] / exact - 1)
    errs = np.array(errs)
    assert np.all(errs > 0)  # consistent mass: upper bounds
    for k in range(3):
        p = -np.polyfit(np.log(ns), np.log(errs[:, k]), 1)[0]
        assert 3.7 < p < 4.3, (k, errs[:, k])
    assert errs[-1, 0] < 2e-6


def test_axial_frequencies_fixed_free():
    """The clamp fixes the position, the slope length is free: an axial fixed-free bar,
    omega = (2k - 1) pi / (2L) sqrt(E / rho) (fixed-free bar), converging with order about 4."""
    L = 1.3
    s = ancf.Section.rectangle(0.02, 0.02, E=2.1e11, nu=0.3, rho=7850.0)
    exact = ref.axial_frequencies("fixed-free", 2, L, s.EA, s.rhoA)
    ns = np.array([4, 8, 16])
    errs = []
    for n in ns:
        mesh = ancf.CableMesh.straight(L, n)
        omega, modes = ancf.eigen(ancf.Model(mesh, s).clamp(0), 6 * n + 1)
        _, axial = _split(omega, modes, mesh)
        errs.append(np.abs(axial[:2] / exact - 1))
    errs = np.array(errs)
    for k in range(2):
        p = -np.polyfit(np.log(ns), np.log(errs[:, k]), 1)[0]
        assert 3.5 < p < 4.5, errs
    assert errs[-1].max() < 5e-6


def test_prestressed_string_beam():
    """Pinned-pinned cable stretched by eps (fixed end displacement, static solve), modes about
    the deformed state: rho A omega^2 = EI k^4 / (1+eps)^2 + N k^2 / (1+eps), N = EA eps,
    k = n pi / L (elastic-line model in reference length)."""
    L, eps = 2.0, 1e-3
    s = ancf.Section(E=1e9, A=1e-4, I=1e-10, rho=1000.0)
    k = np.pi * np.arange(1, 4) / L
    exact = np.sqrt((s.EI * k**4 / (1 + eps) ** 2 + s.EA * eps * k**2 / (1 + eps)) / s.rhoA)
    errs = []
    for n in (8, 16, 32):
        mesh = ancf.CableMesh.straight(L, n)
        model = ancf.Model(mesh, s).pin(0).fix([6 * n, 6 * n + 1, 6 * n + 2], [L * (1 + eps), 0, 0])
        res = ancf.solve_static(model)
        omega, _ = ancf.eigen(model, 6, q=res.q)
        errs.append(np.abs(omega[0::2] / exact - 1))
        unstressed, _ = ancf.eigen(model, 2)
        assert unstressed[0] < 0.1 * omega[0]  # the tension matters
    errs = np.array(errs)
    assert errs[-1].max() < 1e-5
    assert -np.polyfit(np.log([8, 16, 32]), np.log(errs[:, 2]), 1)[0] > 3.3


def test_sparse_shift_invert_matches_dense():
    s = ancf.Section(E=7e10, A=2e-4, I=4e-8, rho=2700.0)
    model = ancf.Model(ancf.CableMesh.straight(3.0, 30, order=5), s).pin(0).pin(-1)
    w_dense, m_dense = ancf.eigen(model, 6)
    w_sparse, m_sparse = ancf.eigen(model, 6, dense_limit=10)
    assert_allclose(w_sparse, w_dense, rtol=1e-9)
    M = ancf.mass_matrix(model)
    C = m_dense.T @ M @ m_sparse  # y/z pairs are degenerate: compare the pair subspaces
    for k in range(0, 6, 2):
        assert_allclose(np.sum(C[k:k + 2, k:k + 2] ** 2, axis=0), 1.0, rtol=1e-6)


def test_free_free_rigid_modes_and_bad_input():
    s = ancf.Section(E=7e10, A=2e-4, I=4e-8, rho=2700.0)
    model = ancf.Model(ancf.CableMesh.straight(1.0, 6), s)
    omega, _ = ancf.eigen(model, 8)
    # 3 translations + 2 rotations (no torsion dof) are rigid; first flexible mode at 4.730^2
    assert np.abs(omega[:5]).max() < 1e-4 * omega[5]
    exact = ref.bending_frequencies("free-free", 1, 1.0, s.EI, s.rhoA)[0]
    assert_allclose(omega[5], exact, rtol=5e-4)  # 6 elements
    with pytest.raises(ParameterError, match="density"):
        ancf.eigen(ancf.Model(ancf.CableMesh.straight(1.0, 2), ancf.Section(E=1.0, A=1.0, I=1.0)), 2)
    with pytest.raises(ParameterError, match="positive integer"):
        ancf.eigen(model, 0)
    with pytest.raises(ParameterError, match=r"q must have shape"):
        ancf.eigen(model, 2, q=np.zeros(3))
    with pytest.raises(ParameterError, match=r"q\[0\] = nan"):
        ancf.eigen(model, 2, q=np.full(model.mesh.n_dofs, np.nan))


@pytest.mark.parametrize("kind", ["c2", "cable5"])
def test_c2_and_cable5_clamped_free_frequencies(kind):
    """C2-constrained Cable3 (about half the coordinates) keeps order 4; Cable5 converges with
    order about 8 (exact beta_n L of cos(bL) cosh(bL) = -1)."""
    L = 1.3
    s = ancf.Section.rectangle(0.02, 0.02, E=2.1e11, nu=0.3, rho=7850.0)
    exact = ref.bending_frequencies("clamped-free", 3, L, s.EI, s.rhoA)
    ns = np.array([4, 8, 16])
    errs = []
    for n in ns:
        mesh = ancf.CableMesh.straight(L, n, order=5 if kind == "cable5" else 3)
        model = ancf.Model(mesh, s, c2=(kind == "c2")).clamp(0)
        omega, modes = ancf.eigen(model, 10)
        bend, _ = _split(omega, modes, mesh)
        errs.append(bend[0:6:2] / exact - 1)
    errs = np.abs(np.array(errs))
    p = -np.polyfit(np.log(ns), np.log(errs[:, 2]), 1)[0]
    if kind == "c2":
        assert 3.8 < p < 4.6 and errs[-1].max() < 5e-5, errs
    else:
        assert p > 7.0 and errs[-1].max() < 1e-9, errs


def _axial_c2(model, mesh):
    """All axial (x-dominant) frequencies of an x-axis C2 model (every mode computed)."""
    omega, modes = ancf.eigen(model, model.reduction().n_free)
    return _split(omega, modes, mesh)[1]


@pytest.mark.parametrize("bc", ["clamp", "pin"])
def test_c2_axial_frequencies_converge_without_hourglass(bc):
    """C2-constrained Cable3 (c2=True): the pinned or clamped (slope length free) cable is an
    axial fixed-free bar, omega_k = (2k - 1) pi / (2L) sqrt(E / rho). The
    spline rule's lowest axial frequencies converge to it with a fitted order about 3 (16,
    32, 64 elements) and none is near zero; the former nodal rule (2-point Lobatto, n + 1 samples for n + 2 axial
    freedoms) has an axial eigenvalue 0, and 56 % too low a fundamental when blended."""
    L = 1.3
    s = ancf.Section.rectangle(0.02, 0.02, E=2.1e11, nu=0.3, rho=7850.0)
    exact = ref.axial_frequencies("fixed-free", 2, L, s.EA, s.rhoA)
    ns = np.array([16, 32, 64])
    errs = []
    for n in ns:
        mesh = ancf.CableMesh.straight(L, n)
        model = ancf.Model(mesh, s, c2=True)
        model.clamp(0) if bc == "clamp" else model.pin(0)
        axial = _axial_c2(model, mesh)
        assert axial.size == n + 2  # the n + 2 axial freedoms of a C2 chain fixed at one end
        assert axial[0] > 0.99 * exact[0]  # no zero or soft (hourglass) axial mode
        errs.append(np.abs(axial[:2] / exact - 1))
    errs = np.array(errs)
    for k in range(2):
        p = -np.polyfit(np.log(ns), np.log(errs[:, k]), 1)[0]
        assert 2.5 < p < 3.5, (k, p, errs)  # measured 2.98 and 2.78
    assert errs[-1, 0] < 3e-7 and errs[-1, 1] < 3e-6, errs
    # the control: the nodal rule this replaces has the hourglass mode
    mesh = ancf.CableMesh.straight(L, 4)
    old = ancf.Model(mesh, s, c2=True, axial_quadrature=("lobatto", 2))
    old.clamp(0) if bc == "clamp" else old.pin(0)
    assert _axial_c2(old, mesh)[0] < 1e-6 * exact[0]
    blended = ancf.Model(mesh, s, c2=True, axial_quadrature=("lobatto", 2), axial_blend=0.03)
    blended.clamp(0) if bc == "clamp" else blended.pin(0)
    assert _axial_c2(blended, mesh)[0] < 0.5 * exact[0]
