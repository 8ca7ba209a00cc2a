"""Tests of contact.hertz: closed forms, the classical m, n table and an independent solve."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from contact.errors import ConformalContactError, ContactError, LoadError, MaterialError
from contact.hertz import combined_curvatures, effective_modulus, ellipse, load_from_approach

STEEL = dict(E1=2.1e11, nu1=0.3)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261217)


def test_sphere_on_plane_closed_form():
    # Hertz 1882; Johnson 1985 §4.2: a^3 = 3NR/(4E*), p0 = 3N/(2 pi a^2), delta = a^2/R
    R, N = 0.05, np.array([10.0, 1e3, 5e4])
    Es = 1.0 / (2 * (1 - 0.3**2) / 2.1e11)
    a_ref = (3 * N * R / (4 * Es)) ** (1 / 3)
    h = ellipse(1 / (2 * R), 1 / (2 * R), N, **STEEL)
    assert_allclose(h.a, a_ref, rtol=1e-13)
    assert_allclose(h.b, a_ref, rtol=1e-13)
    assert_allclose(h.pmax, 3 * N / (2 * np.pi * a_ref**2), rtol=1e-12)
    assert_allclose(h.approach, a_ref**2 / R, rtol=1e-12)
    assert_allclose(h.m, 1.0, rtol=1e-12)
    assert_allclose(h.n, 1.0, rtol=1e-12)


def test_two_spheres_dissimilar_materials():
    # R = R1 R2 / (R1 + R2), 1/E* = sum (1 - nu_i^2) / E_i (Johnson 1985 §4.2)
    R1, R2, N = 0.02, 0.03, 200.0
    E1, nu1, E2, nu2 = 2.1e11, 0.3, 7.0e10, 0.33
    Es = 1 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)
    R = R1 * R2 / (R1 + R2)
    A, B = combined_curvatures([1 / R1, 1 / R1], [1 / R2, 1 / R2])
    h = ellipse(A, B, N, E1, nu1, E2, nu2)
    assert_allclose(h.a, (3 * N * R / (4 * Es)) ** (1 / 3), rtol=1e-13)
    assert_allclose(h.E_star, Es, rtol=1e-14)


# Hertz coefficients m, n against theta, cos(theta) = |B - A| / (A + B): the classical table of
# Hertz (1882), as reprinted in Timoshenko & Goodier (1951, §140) and Johnson (1985, §4.2).
MN_TABLE = [
    (10, 6.612, 0.3110), (20, 3.816, 0.4121), (30, 2.731, 0.4931), (40, 2.136, 0.5673),
    (50, 1.754, 0.6407), (60, 1.486, 0.7171), (70, 1.285, 0.7999), (80, 1.128, 0.8927),
    (90, 1.000, 1.000),
]


@pytest.mark.parametrize("theta, m, n", MN_TABLE)
def test_m_n_table(theta, m, n):
    c = np.cos(np.radians(theta))
    A, B = 0.5 * (1 - c), 0.5 * (1 + c)  # A + B = 1, A < B: a is the major semi-axis
    h = ellipse(A, B, 3.3e4, E1=2.0e11, nu1=0.25)
    assert_allclose(h.m, m, rtol=6e-4)
    assert_allclose(h.n, n, rtol=6e-4)


def _independent(A, B, N, Es):
    """Scalar reference with scipy's K(m), E(m) and brentq (Johnson 1985 §4.2)."""
    A1, B1 = min(A, B), max(A, B)

    def f(e2):
        K, E = ellipk(e2), ellipe(e2)
        return (E / (1 - e2) - K) / (K - E) - B1 / A1

    e2 = brentq(f, 1e-12, 1 - 1e-15, xtol=1e-16, rtol=1e-15, maxiter=500)
    K, E = ellipk(e2), ellipe(e2)
    major = (3 * N * (K - E) / (2 * np.pi * Es * e2 * A1)) ** (1 / 3)
    minor = major * np.sqrt(1 - e2)
    delta = 3 * N * K / (2 * np.pi * major * Es)
    return (major, minor, delta) if A <= B else (minor, major, delta)


@pytest.mark.parametrize("ratio", [1.01, 1.7, 5.0, 40.0, 1e3])
def test_against_independent_elliptic_integral_solve(ratio):
    A, B, N = 0.7, 0.7 * ratio, 1.2e5
    h = ellipse(A, B, N, **STEEL)
    a, b, d = _independent(A, B, N, float(effective_modulus(**STEEL)))
    assert_allclose([h.a, h.b, h.approach], [a, b, d], rtol=1e-9)


def test_extreme_ratio_satisfies_eccentricity_equation():
    for A, B in [(1.0, 1e6), (1e6, 1.0), (1.0, 1.0 + 1e-10)]:
        h = ellipse(A, B, 1e4)
        major, minor = max(h.a, h.b), min(h.a, h.b)
        e2 = 1 - (minor / major) ** 2
        if e2 > 1e-6:
            K, E = ellipk(e2), ellipe(e2)
            assert_allclose((E / (1 - e2) - K) / (K - E), max(A, B) / min(A, B), rtol=1e-9)
        else:
            assert_allclose(minor / major, 1.0, atol=1e-4)


def test_published_eurosprinter_case():
    # Vollebregt's CONTACT example "tractcurv": A = 0.8, B = 0.2814 1/m, N = 106.7 kN,
    # G = 82 GPa, nu = 0.28 -> a = 6.304 mm, b = 12.61 mm, approach 0.07651 mm (its pmax
    # 640.7 MPa comes from the discretised solution; the analytic 3N/(2 pi a b) is 641.05)
    G, nu = 82e9, 0.28
    h = ellipse(0.8, 0.2814, 106.7e3, E1=2 * G * (1 + nu), nu1=nu)
    assert_allclose([h.a, h.b], [6.304e-3, 12.61e-3], rtol=4e-4)
    assert_allclose(h.approach, 0.07651e-3, rtol=3e-4)
    assert_allclose(h.pmax, 641.05e6, rtol=2e-4)


def test_orientation_swaps_with_curvatures():
    # A < B: the ellipse is long in the rolling direction; A > B: long laterally
    h1 = ellipse(1.0, 3.0, 1e4)
    h2 = ellipse(3.0, 1.0, 1e4)
    assert h1.a > h1.b and h2.a < h2.b
    assert_allclose([h1.a, h1.b], [h2.b, h2.a], rtol=1e-14)
    assert_allclose(h1.approach, h2.approach, rtol=1e-14)
    assert_allclose([h1.m, h1.n], [h2.n, h2.m], rtol=1e-14)


def test_wheel_on_rail_crown():
    # cylinder R 460 mm (rolling) on a crown R 300 mm (lateral), 10 kN and 100 kN, E 210 GPa,
    # nu 0.3: the same case through the independent scalar solve
    A, B = combined_curvatures([1 / 0.46, 0.0], [0.0, 1 / 0.3])
    assert_allclose([A, B], [0.5 / 0.46, 0.5 / 0.3], rtol=1e-15)
    Es = float(effective_modulus(**STEEL))
    for N in (1e4, 1e5):
        h = ellipse(A, B, N, **STEEL)
        a, b, d = _independent(float(A), float(B), N, Es)
        assert_allclose([h.a, h.b, h.approach], [a, b, d], rtol=1e-9)
        assert_allclose(h.pmax, 3 * N / (2 * np.pi * a * b), rtol=1e-9)


def test_load_approach_round_trip(rng):
    A = rng.uniform(0.1, 5.0, 50)
    B = rng.uniform(0.1, 5.0, 50)
    N = rng.uniform(1e2, 2e5, 50)
    h = ellipse(A, B, N, E1=2.0e11, nu1=0.29, E2=1.9e11, nu2=0.27)
    N2 = load_from_approach(A, B, h.approach, E1=2.0e11, nu1=0.29, E2=1.9e11, nu2=0.27)
    assert_allclose(N2, N, rtol=1e-12)
    # delta ~ N^(2/3)
    h8 = ellipse(A, B, 8 * N, E1=2.0e11, nu1=0.29, E2=1.9e11, nu2=0.27)
    assert_allclose(h8.approach, 4 * h.approach, rtol=1e-12)


def test_broadcasting_matches_scalar_calls():
    A = np.array([[0.5], [1.0], [2.0]])
    N = np.array([1e3, 1e4, 1e5, 2e5])
    h = ellipse(A, 1.3, N)
    assert h.a.shape == (3, 4)
    for i in range(3):
        for j in range(4):
            hs = ellipse(float(A[i, 0]), 1.3, float(N[j]))
            assert_allclose([h.a[i, j], h.b[i, j], h.pmax[i, j]], [hs.a, hs.b, hs.pmax],
                            rtol=1e-13)


def test_combined_curvatures_general_angle(rng):
    kw = rng.uniform(0.5, 3.0, (20, 2))
    kr = rng.uniform(0.0, 4.0, (20, 2))
    psi = rng.uniform(-np.pi, np.pi, 20)
    A, B = combined_curvatures(kw, kr, psi)
    # Johnson 1985 §4.1: A + B and |B - A|
    d1, d2 = kw[:, 0] - kw[:, 1], kr[:, 0] - kr[:, 1]
    assert_allclose(A + B, 0.5 * kw.sum(1) + 0.5 * kr.sum(1), rtol=1e-13)
    assert_allclose(np.abs(B - A), 0.5 * np.sqrt(d1**2 + d2**2 + 2 * d1 * d2 * np.cos(2 * psi)),
                    rtol=1e-10, atol=1e-13)
    # eigenvalues of the summed curvature tensors
    for i in range(20):
        c, s = np.cos(psi[i]), np.sin(psi[i])
        Rm = np.array([[c, -s], [s, c]])
        H = 0.5 * (np.diag(kw[i]) + Rm @ np.diag(kr[i]) @ Rm.T)
        assert_allclose(np.sort([A[i], B[i]]), np.linalg.eigvalsh(H), rtol=1e-12)
    # a right angle swaps the rail's axes
    A90, B90 = combined_curvatures(kw, kr, np.pi / 2)
    A0, B0 = combined_curvatures(kw, kr[:, ::-1])
    assert_allclose([A90, B90], [A0, B0], rtol=1e-12)


def test_concave_flange_root_and_conformal_raise():
    # concave rail curvature beating the wheel's convex one: no Hertz contact
    with pytest.raises(ConformalContactError, match="B = -0.5"):
        combined_curvatures([2.0, 1.0], [0.0, -2.0])
    with pytest.raises(ContactError):
        ellipse(1.0, 0.0, 1e4)
    # a concave root that still leaves B > 0 is fine
    A, B = combined_curvatures([2.0, 1.0 / 0.015], [0.0, -1.0 / 0.02])
    assert_allclose(B, 0.5 * (1 / 0.015 - 1 / 0.02), rtol=1e-14)


@pytest.mark.parametrize("N", [0.0, -5.0, np.nan])
def test_bad_load(N):
    with pytest.raises(LoadError, match="normal load"):
        ellipse(1.0, 2.0, N)
    with pytest.raises(LoadError, match="approach"):
        load_from_approach(1.0, 2.0, N)


@pytest.mark.parametrize("kw, text", [
    (dict(nu1=0.5), "0.5"), (dict(nu1=-1.0), "-1.0"), (dict(nu2=0.7), "0.7"),
    (dict(E1=0.0), "0.0"), (dict(E2=-2e11), "-2"), (dict(E1=np.nan), "nan"),
])
def test_bad_material(kw, text):
    with pytest.raises(MaterialError, match=text):
        ellipse(1.0, 2.0, 1e4, **kw)


def test_carlson_kernels_match_scipy(rng):
    from scipy.special import elliprd, elliprf

    from contact._creep_kernels import _rd, _rf

    p = np.concatenate([np.geomspace(1e-12, 1.0, 40), rng.uniform(0, 1, 20)])
    args = [(0.0, pi, 1.0) for pi in p] + [tuple(rng.uniform(0.01, 5, 3)) for _ in range(20)]
    for x, y, z in args:
        assert_allclose(_rf(x, y, z), elliprf(x, y, z), rtol=2e-15)
        assert_allclose(_rd(x, y, z), elliprd(x, y, z), rtol=4e-15)
