"""Element sanity: nodality, partition of unity, derivatives, exact integrals, generated code."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ancf import Cable3, Cable5
from ancf._symbolic import hermite
from ancf.elements import ELEMENTS
from tests import reference

#: independent textbook formulas, by element name (every registered element needs one)
REF = {"Cable3": reference.hermite_cubic, "Cable5": reference.hermite_quintic}


@pytest.mark.parametrize("el", ELEMENTS)
@pytest.mark.parametrize("L", [0.3, 1.0, 7.5])
def test_nodality(el, L):
    """N_i and its x-derivatives take unit values on their own nodal vector, zero elsewhere."""
    m = el.vectors_per_node
    for node, xi in enumerate((0.0, 1.0)):
        for d in range(m):
            vals = el.shape_functions([xi], L, d)[0]
            expect = np.zeros(2 * m)
            expect[node * m + d] = 1.0
            assert_allclose(vals, expect, atol=1e-12 / L**d)


@pytest.mark.parametrize("el", ELEMENTS)
def test_partition_of_unity_and_rigid_translation(el):
    """The position functions sum to one; derivatives of the sum vanish."""
    xi = np.linspace(0, 1, 11)
    m = el.vectors_per_node
    N = el.shape_functions(xi, 2.0, 0)
    assert_allclose(N[:, 0] + N[:, m], 1.0, rtol=0, atol=1e-14)
    for d in (1, 2, 3):
        Nd = el.shape_functions(xi, 2.0, d)
        assert_allclose(Nd[:, 0] + Nd[:, m], 0.0, atol=1e-12)


@pytest.mark.parametrize("el", ELEMENTS)
def test_reproduces_line(el):
    """A straight line r = a + b x is interpolated exactly (slope b, r_xx = 0)."""
    L = 1.7
    xi = np.linspace(0, 1, 7)
    a, b = 0.4, -2.3
    m = el.vectors_per_node
    e = np.zeros(2 * m)
    e[0], e[1], e[m], e[m + 1] = a, b, a + b * L, b
    N = el.shape_functions(xi, L, 0)
    assert_allclose(N @ e, a + b * xi * L, atol=1e-13)


@pytest.mark.parametrize("el", ELEMENTS)
@pytest.mark.parametrize("der", [0, 1, 2, 3])
def test_against_textbook_formulas(el, der):
    """Generated shape functions equal the independent formulas of tests/reference.py."""
    L = 1.3
    xi = np.linspace(0, 1, 9)
    got = el.shape_functions(xi, L, der)
    want = np.array([REF[el.name](v, L, der) for v in xi])
    assert_allclose(got, want, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("el", ELEMENTS)
@pytest.mark.parametrize("der", [0, 1, 2])
def test_derivatives_by_finite_differences(el, der):
    L, h = 0.8, 1e-6
    xi = np.linspace(0.1, 0.9, 5)
    fd = (el.shape_functions(xi + h / L, L, der) - el.shape_functions(xi - h / L, L, der)) / (2 * h)
    assert_allclose(el.shape_functions(xi, L, der + 1), fd, rtol=1e-6, atol=1e-6 / L ** (der + 1))


@pytest.mark.parametrize("el", ELEMENTS)
def test_mass_and_load_integrals(el):
    """Exact integrals against 8-point Gauss quadrature; Cable3 mass: the classical Hermite one."""
    L = 2.5
    g, w = np.polynomial.legendre.leggauss(8)
    xi = 0.5 * (g + 1)
    N = el.shape_functions(xi, L, 0)
    M = L * 0.5 * (N.T * w) @ N
    assert_allclose(el.mass_integrals(L), M, rtol=1e-13, atol=1e-13)
    assert_allclose(el.load_integrals(L), L * 0.5 * (N.T @ w), rtol=1e-13)
    m = el.vectors_per_node
    total = el.mass_integrals(L)[np.ix_([0, m], [0, m])].sum()
    assert_allclose(total, L, rtol=1e-14)  # sum over position entries = rho A L
    if el is Cable3:
        ref = L / 420 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                                  [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L**2, -22 * L, 4 * L**2]])
        assert_allclose(el.mass_integrals(L), ref, rtol=1e-14)
        assert_allclose(el.load_integrals(L), [L / 2, L**2 / 12, L / 2, -L**2 / 12], rtol=1e-14)


@pytest.mark.parametrize("el", ELEMENTS)
@pytest.mark.parametrize("der", [0, 1, 2, 3])
def test_length_orders_scale_the_shape_functions(el, der):
    """N_i^(m)(xi; L) = L^(k_i - m) N_i^(m)(xi; 1) with k_i from ``Element.length_orders``,
    the scaling every kernel and the mass and load integrals rely on."""
    L = 2.7
    xi = np.linspace(0, 1, 7)
    k = el.function_length_orders()
    assert k.size == el.n_functions() and len(el.length_orders) == el.vectors_per_node
    assert_allclose(el.shape_functions(xi, L, der),
                    el.shape_functions(xi, 1.0, der) * L ** (k - der), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("el", ELEMENTS)
def test_default_rules_and_kernel_ids(el):
    """Each element names its rules and a distinct shape-function kernel; the kernel id
    evaluates the element's own shape functions (the dispatch of every numba path)."""
    from ancf import _kernels
    from ancf.forces import quadrature

    for rule in (el.axial_quadrature, el.bending_quadrature, el.axial_full_quadrature):
        quadrature(*rule)
    assert len({e.kernel for e in ELEMENTS}) == len(ELEMENTS)
    out = np.empty(el.n_functions())
    _kernels._shape(el.kernel, 0.3, 1.7, 1, out)
    assert_allclose(out, el.shape_functions([0.3], 1.7, 1)[0], rtol=1e-14)
    assert el.dof_names()[0] == "r0_x" and len(el.dof_names()) == el.dofs()


def test_metadata():
    assert Cable3.dofs() == 12 and Cable5.dofs() == 18
    assert Cable3.dof_names()[:4] == ("r0_x", "r0_y", "r0_z", "r_x0_x")
    assert len(set(Cable5.dof_names())) == 18


@pytest.mark.parametrize("name", sorted(hermite.ELEMENTS))
def test_generated_code_matches_regeneration(name):
    """The checked-in generated module equals a fresh sympy derivation (except the version line)."""
    from pathlib import Path

    import ancf._generated as gen

    on_disk = (Path(gen.__file__).parent / f"{name}.py").read_text()
    fresh = hermite.render(name)
    strip = lambda s: "\n".join(l for l in s.splitlines() if not l.startswith("sympy: "))
    assert strip(on_disk) == strip(fresh)
    assert "derivation sha256: " in on_disk


@pytest.mark.parametrize("el", ELEMENTS)
def test_table_kernel_equals_generated_expressions(el):
    """The numba leaf (monomial table ``SHAPE_TABLE``, ``ancf._kernels``) equals the generated
    expressions at random points, every derivative order and element lengths 1e-3..1e3, to
    rounding of each function's scale ``L**(k_i - der) sum_j |SHAPE_TABLE[der][i][j]|``."""
    import importlib

    from ancf import _kernels

    table = np.array(importlib.import_module(f"ancf._generated.{el.name.lower()}").SHAPE_TABLE)
    rng = np.random.default_rng(7)
    k = np.asarray(el.function_length_orders(), dtype=float)
    out = np.empty(el.n_functions())
    worst = 0.0
    for _ in range(500):
        xi, L, der = rng.uniform(0.0, 1.0), 10.0 ** rng.uniform(-3, 3), int(rng.integers(0, 6))
        _kernels._shape(el.kernel, xi, L, der, out)
        ref = el.shape_functions([xi], L, der)[0]
        scale = L ** (k - der) * np.maximum(np.abs(table[der]).sum(axis=1), 1.0)
        worst = max(worst, float(np.max(np.abs(out - ref) / scale)))
    assert worst < 1e-13
