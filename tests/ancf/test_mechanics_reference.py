"""Cable mechanics against independent references (elastica, Exudyn examples).

- The reference solvers of ``tests/ancf/reference_solutions.py`` (shooting on the elastica
  ODE, closed forms, frequency equations; they never import ``ancf``) against the published
  numbers of sections 4.1, 5.1, 5.3 and 7.
- Combined loads (oblique tip force, tip moment, distributed load) in two planes against the
  extensible elastica; pinned-pinned axial frequencies (section 5.3).
- Exudyn's own stored results (sections 4.1 and 7, and its membrane-locking figures): with
  Exudyn's quadrature rules the ancf-rail cable is Exudyn's element, so they must come out to
  their printed digits. This pins the element definition (strain measures, clamp, end-moment
  load, gravity) to an independent implementation.

Cases 1, 3, 4, the inextensible limit, small deflections, Cable5/C2 statics and the
clamped-free frequencies are tested in ``test_statics.py`` and ``test_eigen.py``.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from tests.ancf import reference_solutions as ref

# ------------------------------------------------------------------------------------ helpers


def cantilever(n, length, section, *, order=3):
    """Straight cable along +x, clamped at node 0."""
    mesh = ancf.CableMesh.straight(length, n, order=order)
    return ancf.Model(mesh, section).clamp(0)


def tip_displacement(result):
    mesh = result.mesh
    return np.asarray(mesh.r[-1]) - np.array([mesh.x[-1], 0.0, 0.0])


def fitted_order(h, err):
    return np.polyfit(np.log(h), np.log(err), 1)[0]


# case 1 (Exudyn ANCFcantileverTest.py): L = 2, E = 2.07e11, b = h = 0.1, tip load 3 EI / L^2
CASE1 = {"L": 2.0, "E": 2.07e11, "b": 0.1, "rho": 7800.0}
CASE1_U = (-0.508537304326, -1.207239854550)  # converged (Exudyn, extensible elastica)


def case1_section():
    b = CASE1["b"]
    return ancf.Section(E=CASE1["E"], A=b * b, I=b**4 / 12.0, rho=CASE1["rho"])


# --------------------------------------------------------------- the references themselves


def test_reference_elastica_reproduces_published_case1():
    """Shooting solution of the extensible and inextensible elastica (Bisshopp & Drucker 1945)."""
    s = case1_section()
    P = 3.0 * s.EI / CASE1["L"] ** 2
    ext = ref.cantilever_elastica(CASE1["L"], s.EA, s.EI, tip_force=(0.0, -P))
    assert_allclose((ext.ux, ext.uy), CASE1_U, rtol=0, atol=2e-12)
    inext = ref.cantilever_elastica(CASE1["L"], np.inf, s.EI, tip_force=(0.0, -P))
    assert_allclose((inext.ux, inext.uy), (-0.508840369128, -1.206506882260), rtol=0, atol=2e-12)


def test_reference_elastica_reproduces_heavy_cantilever():
    """Case 3 (Exudyn MiniExamples/ObjectANCFCable.py) continuum values."""
    tip = ref.cantilever_elastica(2.0, 1e6, 833.3333333333333, distributed=(0.0, -78 * 9.81))
    assert_allclose((tip.ux, tip.uy), (-0.50130584705, -1.23251006317), rtol=0, atol=1e-10)
    assert_allclose(tip.angle, -0.896124, rtol=0, atol=1e-6)


@pytest.mark.parametrize(
    "alpha, u, v, angle",
    [(0.25, 0.004118, 0.082746, 7.1214), (1.0, 0.056433, 0.301721, 26.4335),
     (3.0, 0.254420, 0.603253, 56.4946), (10.0, 0.554996, 0.810609, 81.9493)],
)
def test_reference_bisshopp_drucker_table(alpha, u, v, angle):
    """Inextensible elastica against Bisshopp & Drucker 1945, recomputed (6 digits)."""
    got = ref.bisshopp_drucker(alpha)
    assert_allclose(got[:2], (u, v), rtol=0, atol=6e-7)
    assert_allclose(got[2], angle, rtol=0, atol=6e-5)


def test_reference_beta_l_roots():
    """Frequency-equation roots against the classical beta_n L values."""
    assert_allclose(ref.beta_l("clamped-free", 4), [1.875104, 4.694091, 7.854757, 10.995541],
                    rtol=0, atol=6e-7)
    assert_allclose(ref.beta_l("free-free", 4), [4.730041, 7.853205, 10.995608, 14.137165],
                    rtol=0, atol=6e-7)
    assert_allclose(ref.beta_l("clamped-pinned", 2), [3.926602, 7.068583], rtol=0, atol=6e-7)
    assert_allclose(ref.beta_l("pinned-pinned", 3), np.pi * np.arange(1, 4), rtol=1e-14)


# ------------------------------------------------------------------------------------ statics
# (case 1, 3, 4, the Bisshopp-Drucker limit, small deflections, Cable5 and C2 are in
# test_statics.py; the frequencies of clamped-free cables in test_eigen.py)


@pytest.mark.filterwarnings("ignore::ancf.AnisotropicSectionWarning")  # isotropic cable: I = I_y
@pytest.mark.parametrize("plane", ["xy", "xz"])
def test_combined_loads_against_extensible_elastica(plane):
    """Oblique tip force, tip moment and a distributed load at once, in the x-y and in the
    x-z plane, against the extensible elastica (shooting, Gerstmayr & Irschik 2008): the tip
    position converges with order about 4 and the tip angle with it."""
    L = 1.7
    s = ancf.Section.rectangle(0.03, 0.05, E=1.1e11, nu=0.34, rho=8900.0)
    F = np.array([0.6, -2.0]) * s.EI / L**2
    M = 0.5 * s.EI / L
    q = -1.0 * s.EI / L**3
    exact = ref.cantilever_elastica(L, s.EA, s.EI, tip_force=F, tip_moment=M,
                                    distributed=(0.0, q))
    # planar (x, y) -> 3D: x-y plane as is; x-z plane: y -> z and a moment about +z -> -y
    lift = (lambda a, b: (a, b, 0.0)) if plane == "xy" else (lambda a, b: (a, 0.0, b))
    moment = (0.0, 0.0, M) if plane == "xy" else (0.0, -M, 0.0)
    k = 1 if plane == "xy" else 2
    ns = [4, 8, 16]
    errs, angle_errs = [], []
    for n in ns:
        model = (cantilever(n, L, s).point_force(-1, lift(*F)).end_moment(-1, moment)
                 .distributed_load(lift(0.0, q)))
        res = ancf.solve_static(model, steps=5, tol=1e-10)
        u = tip_displacement(res)
        assert abs(u[3 - k]) < 1e-14  # stays in its plane
        errs.append(np.hypot(u[0] - exact.ux, u[k] - exact.uy))
        rx = res.mesh.r_x[-1]
        angle_errs.append(abs(np.arctan2(rx[k], rx[0]) - exact.angle))
    errs = np.array(errs)
    # measured: 7.8e-5, 5.1e-6, 3.1e-7 (order 4.0); tip angle 9e-8 at 16
    assert errs[-1] < 1e-6 and angle_errs[-1] < 3e-7, (errs, angle_errs)
    assert 3.5 < fitted_order(L / np.array(ns), errs) < 4.6, errs


# -------------------------------------------------------------------------------------- eigen


def bending_and_axial(omega, modes, mesh):
    """Split eigenpairs of a straight x-axis cable into bending (y or z) and axial (x)."""
    V = np.asarray(modes)
    k = mesh.dofs_per_node
    comp = np.arange(mesh.n_dofs) % k % 3  # 0: x, 1: y, 2: z of every nodal vector
    axial_share = (V[comp == 0] ** 2).sum(axis=0) / (V**2).sum(axis=0)
    return omega[axial_share < 1e-6], omega[axial_share > 1.0 - 1e-6]


def test_pinned_pinned_axial_frequencies():
    """Both ends pinned: the axial modes are those of a fixed-fixed bar,
    ``k pi / L sqrt(EA / rho A)`` (classical), converging fast (C1 cubic on a second-order
    operator: towards h^6), between the bending modes ``(k pi)^2 sqrt(EI / rho A L^4)``."""
    L = 2.4
    # stocky section so that the first axial modes fall among the first bending modes
    s = ancf.Section(E=2.0e11, A=1e-3, I=5e-5, rho=7800.0)
    exact_b = ref.bending_frequencies("pinned-pinned", 3, L, s.EI, s.rhoA)
    exact_a = ref.axial_frequencies("fixed-fixed", 2, L, s.EA, s.rhoA)
    ns = [4, 8, 16]
    errs_b, errs_a = [], []
    for n in ns:
        model = ancf.Model(ancf.CableMesh.straight(L, n), s).pin(0).pin(-1)
        omega, modes = ancf.eigen(model, 12)
        bend, axial = bending_and_axial(omega, modes, model.mesh)
        assert bend.size == 8 and axial.size == 4
        errs_b.append(np.abs(bend[0:6:2] / exact_b - 1.0))
        errs_a.append(np.abs(axial[:2] / exact_a - 1.0))
    errs_b, errs_a = np.array(errs_b), np.array(errs_a)
    # measured at 16 elements: bending 1.0e-6, 1.6e-5, 8.3e-5; axial 1.6e-7, 2.5e-6
    assert errs_b[-1, 0] < 2e-6 and errs_b[-1].max() < 2e-4, errs_b
    assert errs_a[-1].max() < 1e-5, errs_a
    h = L / np.array(ns)
    assert 3.5 < fitted_order(h, errs_b[:, 1]) < 4.5
    assert 4.5 < fitted_order(h, errs_a[:, 1]) < 6.5


# ------------------------------------------------- Exudyn's own numbers with Exudyn's rules

#: Exudyn's ObjectANCFCable(2D) quadrature (useReducedOrderIntegration = 0): 5 Gauss points for
#: the axial strain, 3 for the curvature (ObjectANCFCable.rst). With these rules ancf-rail's element
#: is Exudyn's element, so Exudyn's stored results must come out to their printed digits.
EXUDYN_RULES = {"axial_quadrature": ("gauss", 5), "bending_quadrature": ("gauss", 3)}


@pytest.mark.parametrize(
    "n, u",
    [(1, (-0.362244729890, -0.994144758725)), (2, (-0.488926308341, -1.175222865055)),
     (4, (-0.507428715119, -1.205533702234)), (8, (-0.508509236497, -1.207197756020))],
)
def test_exudyn_rules_reproduce_exudyn_case1(n, u):
    """Case 1 per element count, Exudyn Examples/ANCFcantileverTest.py."""
    s = case1_section()
    P = 3.0 * s.EI / CASE1["L"] ** 2
    mesh = ancf.CableMesh.straight(CASE1["L"], n)
    model = ancf.Model(mesh, s, **EXUDYN_RULES).clamp(0).point_force(-1, (0.0, -P, 0.0))
    d = tip_displacement(ancf.solve_static(model, steps=5, tol=1e-10))
    assert_allclose(d[:2], u, rtol=0, atol=3e-12)


def test_exudyn_rules_reproduce_exudyn_heavy_cantilever():
    """Case 3, Exudyn 3D cable, 32 elements: ux = -0.5013058140308919 (ObjectANCFCable.py)."""
    s = ancf.Section(E=1e6, A=1.0, I=833.3333333333333e-6, rho=78.0)
    mesh = ancf.CableMesh.straight(2.0, 32)
    model = ancf.Model(mesh, s, **EXUDYN_RULES).clamp(0).gravity((0.0, -9.81, 0.0))
    d = tip_displacement(ancf.solve_static(model, steps=5, tol=1e-10))
    assert_allclose(d[0], -0.5013058140308919, rtol=0, atol=3e-12)


@pytest.mark.parametrize(
    "fraction, n, u",
    [(0.25, 4, (-0.7263994791, 1.2730988333)), (0.25, 16, (-0.7267597954, 1.2732394259)),
     (0.5, 4, (-1.9797507950, 1.2864376215)), (0.5, 16, (-1.9999873235, 1.2732502364)),
     (1.0, 4, (-2.3212025688, 0.1766091650)), (1.0, 16, (-2.0002163503, 7.4e-8))],
)
def test_exudyn_rules_reproduce_exudyn_end_moments(fraction, n, u):
    """Case 4, ANCFtestHalfcircle.py recomputed here with Exudyn 1.13.6 (10 digits)."""
    L, b = 2.0, 0.01
    s = ancf.Section(E=2.07e11, A=b * b, I=b**4 / 12.0, rho=7800.0)
    M = fraction * 2.0 * np.pi * s.EI / L
    mesh = ancf.CableMesh.straight(L, n)
    model = ancf.Model(mesh, s, **EXUDYN_RULES).clamp(0).end_moment(-1, (0.0, 0.0, M))
    d = tip_displacement(ancf.solve_static(model, steps=10, tol=1e-10))
    assert_allclose(d[:2], u, rtol=0, atol=1e-9)


def test_exudyn_rules_reproduce_exudyn_membrane_locking():
    """Exudyn's default cable, 4 elements, PL^2/EI = 5: tip errors 2.7e-3, 8.1e-3,
    4.0e-2 at EA/EI = 1e4, 1e6, 1e8 (two digits given)."""
    L, EI, P = 1.0, 1.0, 5.0
    errs = []
    for ratio in (1e4, 1e6, 1e8):
        exact = ref.cantilever_elastica(L, ratio * EI, EI, tip_force=(0.0, -P))
        sec = ancf.Section(E=ratio, A=1.0, I=1.0 / ratio, rho=1.0)
        model = ancf.Model(ancf.CableMesh.straight(L, 4), sec, **EXUDYN_RULES)
        model.clamp(0).point_force(-1, (0.0, -P, 0.0))
        u = tip_displacement(ancf.solve_static(model, steps=10, tol=1e-10))
        errs.append(abs(u[1] - exact.uy) / L)
    assert_allclose(errs, [2.7e-3, 8.1e-3, 4.0e-2], rtol=0.02)
