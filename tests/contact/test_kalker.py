"""Tests of contact.kalker: table entries, asymptotes, continuity and linear theory."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact.errors import CreepError, MaterialError
from contact.kalker import coefficients, linear_forces

# Entries of Kalker (1990), Table E.3, typed from the table: (a/b, nu, C11, C22, C23, C33)
TABLE_ENTRIES = [
    (0.1, 0.0, 2.51, 2.51, 0.334, 6.42),
    (0.5, 0.25, 3.62, 3.01, 0.929, 1.93),
    (1.0, 0.0, 3.40, 3.40, 1.33, 1.21),
    (1.0, 0.5, 5.20, 3.98, 1.63, 1.16),
    (1 / 0.6, 0.25, 4.78, 4.50, 2.23, 0.892),
    (1 / 0.3, 0.5, 7.34, 7.51, 5.01, 0.446),
    (10.0, 0.5, 12.9, 16.0, 18.0, 0.228),
    (10.0, 0.0, 10.7, 10.7, 12.2, 0.795),
]


@pytest.mark.parametrize("ratio, nu, c11, c22, c23, c33", TABLE_ENTRIES)
def test_table_entries(ratio, nu, c11, c22, c23, c33):
    k = coefficients(ratio, nu)
    assert_allclose([k.C11, k.C22, k.C23, k.C33], [c11, c22, c23, c33], rtol=1e-12)


def test_interpolated_case_of_the_reference():
    # a = 8 mm, b = 4 mm, nu = 0.28 (CONTACT's interpolation gives 5.204, 4.971, 2.657)
    k = coefficients(2.0, 0.28)
    assert_allclose([k.C11, k.C22, k.C23], [5.204, 4.971, 2.657], rtol=2e-4)


def test_nu_zero_gives_equal_c11_c22():
    # for nu = 0 longitudinal and lateral creep are the same elastic problem (Kalker 1990)
    g = np.geomspace(1e-4, 1e4, 301)
    k = coefficients(g, 0.0)
    assert_allclose(k.C11, k.C22, rtol=1e-12)


def test_interpolation_is_linear_between_rows():
    g = np.linspace(0.3, 0.4, 11)
    k = coefficients(g, 0.0)  # at nu = 0 the Lagrange form reproduces the nu = 0 column
    assert_allclose(k.C11, 2.68 + (g - 0.3) / 0.1 * (2.78 - 2.68), rtol=1e-12)


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.28, 0.5])
def test_asymptotes_a_much_smaller_than_b(nu):
    g = 1e-10
    k = coefficients(g, nu)
    c23 = np.pi * np.sqrt(g) / (3 * (1 - nu)) * (1 + nu * (np.log(16 / g) - 5))
    assert_allclose(k.C11, np.pi**2 / (4 * (1 - nu)), rtol=1e-9)
    assert_allclose(k.C22, np.pi**2 / 4, rtol=1e-9)
    assert_allclose(k.C23, c23, rtol=1e-8)
    assert_allclose(k.C33, np.pi**2 / (16 * (1 - nu) * g), rtol=1e-8)


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.28, 0.5])
def test_asymptotes_a_much_larger_than_b(nu):
    g = 1e-10
    k = coefficients(1 / g, nu)
    L = np.log(16 / g**2)
    q = 3 - np.log(4)
    assert_allclose(k.C11, 2 * np.pi / ((L - 2 * nu) * g) * (1 + q / (L - 2 * nu)), rtol=1e-8)
    d = (1 - nu) * L + 2 * nu
    assert_allclose(k.C22, 2 * np.pi / g * (1 + (1 - nu) * q / d) / d, rtol=1e-8)
    assert_allclose(k.C23, 2 * np.pi / (3 * g**1.5 * ((1 - nu) * L - 2 + 4 * nu)), rtol=1e-8)


def test_carter_strip_slope_equals_c11_asymptote():
    # Carter (1926) 2-D rolling: dF'/dxi = pi a G / (2 (1 - nu)) per unit width; integrated
    # over the strips of a narrow ellipse (a << b) it gives G a b C11 with the asymptote
    a, b, G, nu = 1e-4, 1.0, 8.2e10, 0.28
    y = np.linspace(-b, b, 200001)
    slope = np.trapezoid(np.pi * a * np.sqrt(1 - (y / b) ** 2) * G / (2 * (1 - nu)), y)
    assert_allclose(slope, G * a * b * coefficients(a / b, nu).C11, rtol=1e-3)


@pytest.mark.parametrize("nu", [0.0, 0.28, 0.5])
def test_continuous_at_table_edges(nu):
    for g0 in (0.1, 10.0):
        lo = coefficients(g0 * (1 - 1e-9), nu)
        hi = coefficients(g0 * (1 + 1e-9), nu)
        for f in ("C11", "C22", "C23", "C33"):
            assert_allclose(getattr(lo, f), getattr(hi, f), rtol=1e-6)


def test_positive_over_wide_range():
    g = np.geomspace(1e-3, 1e3, 201)[:, None]
    nu = np.linspace(0, 0.5, 6)[None, :]
    k = coefficients(g, nu)
    for f in ("C11", "C22", "C23", "C33"):
        v = getattr(k, f)
        assert v.shape == (201, 6)
        assert np.all(np.isfinite(v) & (v > 0))


def test_linear_forces_formula_and_signs():
    a, b, G, nu = 6e-3, 4e-3, 8.2e10, 0.28
    k = coefficients(a / b, nu)
    c = np.sqrt(a * b)
    Fx, Fy, Mz = linear_forces(1e-3, 2e-3, 0.5, a, b, G, nu)
    assert_allclose(Fx, -G * c**2 * k.C11 * 1e-3, rtol=1e-14)
    assert_allclose(Fy, -G * c**2 * (k.C22 * 2e-3 + c * k.C23 * 0.5), rtol=1e-14)
    assert_allclose(Mz, G * c**3 * (k.C23 * 2e-3 - c * k.C33 * 0.5), rtol=1e-14)
    # linear in the creepages
    F2 = linear_forces(2e-3, 4e-3, 1.0, a, b, G, nu)
    assert_allclose(F2, 2 * np.array([Fx, Fy, Mz]), rtol=1e-14)


def test_bad_input():
    with pytest.raises(MaterialError, match="0.6"):
        coefficients(1.0, 0.6)
    with pytest.raises(MaterialError, match="-0.1"):
        coefficients(1.0, -0.1)
    with pytest.raises(CreepError, match="-1.0"):
        coefficients(-1.0, 0.3)
    with pytest.raises(CreepError, match="nan"):
        coefficients(np.nan, 0.3)
    with pytest.raises(CreepError, match="eta"):
        linear_forces(0.0, np.nan, 0.0, 1e-3, 1e-3)
    with pytest.raises(CreepError, match="b must"):
        linear_forces(0.0, 0.0, 0.0, 1e-3, 0.0)
