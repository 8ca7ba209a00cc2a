"""Statics of the elastic-line cable against continuum references (elastica, end-moment arc).

The references are independent of ``ancf``: the converged values of Exudyn's ANCFcantileverTest.py,
ObjectANCFCable.py and ANCFtestHalfcircle.py, the shooting solutions of the extensible and inextensible elastica in
``tests/ancf/reference_solutions.py`` (Bisshopp & Drucker 1945), the end-moment arc and linear
cantilever theory.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from ancf.errors import ConvergenceError, ParameterError

from . import reference_solutions as ref

CASE1 = {"L": 2.0, "E": 2.07e11, "b": 0.1, "ux": -0.508537304326, "uy": -1.207239854550}


def _case1_section():
    b = CASE1["b"]
    return ancf.Section(E=CASE1["E"], A=b * b, I=b**4 / 12, rho=7800.0)


def _case1(n, order=3, **kw):
    s = _case1_section()
    L = CASE1["L"]
    mesh = ancf.CableMesh.straight(L, n, order=order)
    return ancf.Model(mesh, s, **kw).clamp(0).point_force(-1, (0.0, -3 * s.EI / L**2, 0.0))


def _tip_error(res, ux, uy):
    u = res.mesh.r[-1] - res.reference.r[-1]
    return np.hypot(u[0] - ux, u[1] - uy), u


def _order(ns, errs):
    return -np.polyfit(np.log(ns), np.log(errs), 1)[0]


def test_case1_cantilever_converges_with_order_four():
    """ANCFcantileverTest.py: converged (ux, uy) = (-0.508537304326, -1.207239854550)."""
    ns = np.array([4, 8, 16, 32])
    errs = []
    for n in ns:
        res = ancf.solve_static(_case1(n), steps=5, tol=1e-10)
        e, u = _tip_error(res, CASE1["ux"], CASE1["uy"])
        assert abs(u[2]) < 1e-14
        errs.append(e)
    p = _order(ns, errs)
    assert 3.6 < p < 5.0, (errs, p)
    assert errs[-1] < 2e-8
    # better than Exudyn's stored 4-element value (-0.50742871546, -1.20553370256), same file
    assert errs[0] < 0.2 * np.hypot(-0.50742871546 - CASE1["ux"], -1.20553370256 - CASE1["uy"])


def _locking_errors(ratios, **kw):
    """Tip error / L, PL^2/EI = 5, 4 elements, against the extensible elastica (shooting)."""
    L, EI = 2.0, 1e3
    P = 5 * EI / L**2
    out = []
    for r in ratios:
        EA = r * EI
        exact = ref.cantilever_elastica(L, EA, EI, tip_force=(0.0, -P))
        s = ancf.Section(E=EA, A=1.0, I=EI / EA)
        model = ancf.Model(ancf.CableMesh.straight(L, 4, order=kw.pop("order", 3)), s, **kw)
        model.clamp(0).point_force(-1, (0.0, -P, 0.0))
        res = ancf.solve_static(model, steps=10, tol=1e-10)
        out.append(_tip_error(res, exact.ux, exact.uy)[0] / L)
        kw = dict(kw, order=model.mesh.order)
    return np.array(out)


def test_no_membrane_locking_by_default():
    """Error at 4 elements does not grow with the slenderness EA/EI = 1e4 .. 1e10 (Exudyn's
    default cable grows 2.7e-3 -> 4.0e-2 from 1e4 to 1e8); the full 5-point Gauss
    rule for the axial term (Exudyn's default) shows the locking this test guards against."""
    ratios = [1e4, 1e6, 1e8, 1e10]
    ours = _locking_errors(ratios)
    assert ours.max() < 3e-4
    assert ours.max() / ours.min() < 1.5, ours
    full = _locking_errors(ratios, axial_quadrature=("gauss", 5))
    assert full[2] / full[0] > 5, full
    c5 = _locking_errors(ratios, order=5)
    assert c5.max() < 2e-6 and c5.max() / c5.min() < 4, c5
    c2_lobatto3 = _locking_errors(ratios, c2=True, axial_quadrature=("lobatto", 3), axial_blend=0.3)
    assert c2_lobatto3[2] / c2_lobatto3[0] > 5, c2_lobatto3  # 3 samples per element lock C2


def test_c2_spline_rule_does_not_lock():
    """c2=True, the n + 2 point spline rule (ancf.forces.c2_spline_rule): the 4-element tip
    error against the extensible elastica (Bisshopp & Drucker) is flat over EA/EI = 1e2 ... 1e10
    (measured 5.2e-4 throughout); full Gauss integration of the same C2 space locks (error
    x 40 from 1e2 to 1e6)."""
    ratios = [1e2, 1e4, 1e6, 1e8, 1e10]
    c2 = _locking_errors(ratios, c2=True)
    assert c2.max() < 8e-4 and c2.max() / c2.min() < 1.1, c2
    full = _locking_errors(ratios[:3], c2=True, axial_quadrature=("gauss", 5))
    assert full[2] / full[0] > 40, full


def test_heavy_cantilever_case3():
    """Exudyn ObjectANCFCable.py: L = 2, rho A = 78, EA = 1e6, EI = 833.33, g = 9.81 (-y), 32 el;
    continuum (ux, uy) = (-0.50130584705, -1.23251006317), Exudyn 32 el ux = -0.5013058140308919."""
    s = ancf.Section(E=1e6, A=1.0, I=833.3333333333333e-6, rho=78.0)
    model = ancf.Model(ancf.CableMesh.straight(2.0, 32), s).clamp(0).gravity((0.0, -9.81, 0.0))
    res = ancf.solve_static(model, steps=5, tol=1e-10)
    e, u = _tip_error(res, -0.50130584705, -1.23251006317)
    assert e < 1e-7
    assert abs(u[0] + 0.5013058140308919) < 1e-7  # Exudyn's stored value, same distance


@pytest.mark.parametrize("f,tols", [(0.25, (2e-6, 2e-6)), (0.5, (3e-5, 5e-5)), (1.0, (5e-4, 1e-3))])
def test_end_moment_circles(f, tols):
    """ANCFtestHalfcircle.py: M = f 2 pi EI / L bends the cantilever into a quarter, half, full
    circle (exact tip (sin kL, 1 - cos kL)/k); 16-element error at most Exudyn 1.13.6's and
    convergence of order about 4 over 8, 16, 32 elements."""
    b, L = 0.01, 2.0
    s = ancf.Section(E=2.07e11, A=b * b, I=b**4 / 12, rho=7800.0)
    M = f * 2 * np.pi * s.EI / L
    ux, uy, ang = ref.end_moment_arc(L, s.EI, M)
    ns = np.array([8, 16, 32])
    errs = []
    for n in ns:
        model = ancf.Model(ancf.CableMesh.straight(L, n), s).clamp(0).end_moment(-1, (0.0, 0.0, M))
        res = ancf.solve_static(model, steps=10, tol=1e-10)
        errs.append(_tip_error(res, ux, uy)[0])
        if n == 16:
            exudyn16 = {0.25: (-0.7267597954, 1.2732394259), 0.5: (-1.9999873235, 1.2732502364),
                        1.0: (-2.0002163503, 7.4e-8)}[f]
            assert errs[-1] <= 1.05 * np.hypot(exudyn16[0] - (ux + L), exudyn16[1] - uy)
            assert errs[-1] < tols[0]
            t = res.mesh.r_x[-1] / np.linalg.norm(res.mesh.r_x[-1])
            dang = np.angle(np.exp(1j * (np.arctan2(t[1], t[0]) - ang)))
            assert abs(dang) < tols[1]
    assert 3.5 < _order(ns, errs) < 4.6, errs


@pytest.mark.parametrize("alpha", [1.0, 3.0, 10.0])
def test_inextensible_limit_bisshopp_drucker(alpha):
    """EA L^2 / EI = 1e9: the tip matches the inextensible elastica (shooting,
    Bisshopp & Drucker 1945) to 1e-5 of L with 16 elements."""
    L, EI = 1.5, 2.0e3
    s = ancf.Section(E=1e9 * EI / L**2, A=1.0, I=L**2 / 1e9)
    P = alpha * EI / L**2
    model = ancf.Model(ancf.CableMesh.straight(L, 16), s).clamp(0).point_force(-1, (0.0, -P, 0.0))
    res = ancf.solve_static(model, steps=10, tol=1e-10)
    u = res.mesh.r[-1] - model.mesh.r[-1]
    sh, v, _ = ref.bisshopp_drucker(alpha, L)
    assert_allclose((-u[0], -u[1]), (sh, v), rtol=0, atol=1e-5 * L)
    table = {1.0: (0.056433, 0.301721), 3.0: (0.254420, 0.603253), 10.0: (0.554996, 0.810609)}
    assert_allclose((-u[0] / L, -u[1] / L), table[alpha], rtol=0, atol=2e-6)


@pytest.mark.filterwarnings("ignore::ancf.AnisotropicSectionWarning")  # isotropic cable: I = I_y
@pytest.mark.parametrize("n", [1, 3])
def test_small_deflection_tip_load(n):
    """P L^3 / (3 EI): exact for cubic Hermite elements at the nodes (linear theory)."""
    L = 2.3
    s = ancf.Section.rectangle(0.05, 0.08, E=2.1e11, nu=0.3, rho=7850.0)
    P = 1e-6 * s.EI / L**2
    model = ancf.Model(ancf.CableMesh.straight(L, n), s).clamp(0).point_force(-1, (0.0, -P, 0.0))
    res = ancf.solve_static(model, steps=1, tol=1e-12)
    assert_allclose(res.mesh.r[-1, 1], -P * L**3 / (3 * s.EI), rtol=1e-7)


def test_rotated_clamp_direction_gives_rotated_solution():
    """A clamp along an oblique direction (general linear elimination): the case-1 cantilever
    rotated by R reproduces the rotated case-1 tip."""
    c, s_ = np.cos(0.7), np.sin(0.7)
    R = np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1.0]]) @ np.array(
        [[1, 0, 0], [0, np.cos(0.4), -np.sin(0.4)], [0, np.sin(0.4), np.cos(0.4)]])
    sec = _case1_section()
    L = CASE1["L"]
    mesh = ancf.CableMesh.straight(L, 8, direction=R[:, 0], origin=(1.0, -2.0, 0.5))
    F = R @ np.array([0.0, -3 * sec.EI / L**2, 0.0])
    model = ancf.Model(mesh, sec).clamp(0).point_force(-1, F)
    res = ancf.solve_static(model, steps=5, tol=1e-10)
    ref8 = ancf.solve_static(_case1(8), steps=5, tol=1e-10)
    u_ref = ref8.mesh.r[-1] - ref8.reference.r[-1]
    assert_allclose(res.mesh.r[-1] - mesh.r[-1], R @ u_ref, rtol=0, atol=1e-10)


def test_joint_with_tied_slopes_equals_smooth_mesh():
    """A C0 joint is tied in position automatically; tying its slopes too (``constrain``)
    gives the joint-free solution, leaving them free makes a hinge (zero moment there)."""
    sec = _case1_section()
    L = CASE1["L"]
    x = np.array([0.0, 0.5, 1.0, 1.0, 1.5, 2.0])
    r = np.c_[x, 0 * x, 0 * x]
    mesh = ancf.CableMesh(x, r, np.tile([1.0, 0, 0], (x.size, 1)))
    P = 3 * sec.EI / L**2
    m = ancf.Model(mesh, sec, joints="hinge").clamp(0).point_force(-1, (0.0, -P, 0.0))
    for c in range(3):
        m.constrain([2 * 6 + 3 + c, 3 * 6 + 3 + c], [1.0, -1.0])
    res = ancf.solve_static(m, steps=5, tol=1e-10)
    smooth = ancf.solve_static(_case1(4), steps=5, tol=1e-10)
    assert_allclose(res.mesh.r[-1], smooth.mesh.r[-1], rtol=0, atol=1e-10)
    assert_allclose(res.mesh.r[2], res.mesh.r[3], rtol=0, atol=1e-14)
    # hinge: a clamp-hinge-pin beam loaded on the inner span only; the hinge carries no
    # moment, so the unloaded outer span is a straight two-force member (linear regime)
    h = ancf.Model(mesh, sec, joints="hinge").clamp(0).pin(-1).point_force(1, (0.0, -1e-6 * sec.EI, 0.0))
    hres = ancf.solve_static(h, steps=1, tol=1e-12)
    k_clamp = hres.mesh.curvature(np.array([0.0]))[0]
    k_outer = hres.mesh.curvature(np.array([1.0 + 1e-9, 1.25, 1.75, 2.0 - 1e-9]))
    a, b = hres.mesh.evaluate_element(1, 1.0, 1), hres.mesh.evaluate_element(1, 1.0, 2)
    k_hinge_inner = np.linalg.norm(np.cross(a, b)) / (a @ a)
    assert k_clamp > 0
    assert k_outer.max() < 1e-6 * k_clamp
    assert k_hinge_inner < 1e-6 * k_clamp
    assert abs(hres.mesh.r[3, 1]) > 1e-3 * abs(hres.mesh.r[1, 1])  # the hinge does move


def test_c2_constrained_cable_stays_c2_and_converges():
    """c2=True (q = B d, ancf.c2_basis): r'' stays continuous at every node under load, the
    tip converges to case 1 with order about 4 (locking-free default rule) with about half the
    coordinates of Cable3."""
    ns = np.array([4, 8, 16, 32])
    errs = []
    for n in ns:
        model = _case1(n, c2=True)
        res = ancf.solve_static(model, steps=5, tol=1e-10)
        errs.append(_tip_error(res, CASE1["ux"], CASE1["uy"])[0])
        m = res.mesh
        left = m.evaluate_element(np.arange(n - 1), np.ones(n - 1), 2)
        right = m.evaluate_element(np.arange(1, n), np.zeros(n - 1), 2)
        assert_allclose(left, right, rtol=0, atol=1e-9 * np.abs(left).max())
        assert model.reduction().n_free == 3 * (n + 3) - 5
    assert 3.4 < _order(ns, errs) < 4.5, errs
    assert errs[0] < 8e-4 and errs[-1] < 4e-7, errs


def test_cable5_statics_converge_fast():
    """Cable5 on case 1: order well above 4 (observed about 8), 4 elements to 1e-7."""
    ns = np.array([2, 4, 8])
    errs = [_tip_error(ancf.solve_static(_case1(n, order=5), steps=5, tol=1e-12),
                       CASE1["ux"], CASE1["uy"])[0] for n in ns]
    assert _order(ns, errs) > 6.0, errs
    assert errs[1] < 1e-7


def test_convergence_error_carries_residual():
    model = _case1(4)
    with pytest.raises(ConvergenceError) as exc:
        ancf.solve_static(model, steps=1, max_iter=1, min_step=0.3)
    assert exc.value.residual is not None and exc.value.residual > 1e-10
    with pytest.raises(ParameterError):
        ancf.solve_static(model, steps=0)
    # adaptive halving: one nominal step for a large load still converges
    res = ancf.solve_static(_case1(4), steps=1, max_iter=6)
    assert res.rejected >= 1 and res.load_factors[-1] == 1.0


def test_conflicting_constraints_raise():
    model = ancf.Model(ancf.CableMesh.straight(1.0, 2), _case1_section()).pin(0)
    model.fix([0], [0.5])
    with pytest.raises(ParameterError, match="conflicting"):
        ancf.solve_static(model)


@pytest.mark.parametrize(
    "kw,match",
    [
        ({"q0": "nan"}, r"q0\[0\] = nan"),
        ({"q0": "short"}, r"q0 must have shape"),
        ({"max_iter": 0}, "max_iter"),
        ({"max_iter": -3}, "max_iter"),
        ({"steps": "a"}, "steps"),
        ({"steps": 2.5}, "steps"),
        ({"tol": float("nan")}, "tol"),
        ({"tol": "a"}, "tol"),
    ],
)
def test_static_bad_input_raises_parameter_error(kw, match):
    """Bad solver arguments are refused up front with the package's ParameterError naming the
    value (never a bare numpy error or a silent NaN result)."""
    model = _case1(2)
    if kw.get("q0") == "nan":
        q = model.mesh.q.copy()
        q[0] = np.nan
        kw = {"q0": q}
    elif kw.get("q0") == "short":
        kw = {"q0": np.zeros(3)}
    with pytest.raises(ParameterError, match=match):
        ancf.solve_static(model, **kw)


def test_model_bad_input_raises_parameter_error():
    """Model and Section arguments: bools are not node indices, dofs are range-checked (no
    wrap-around), Poisson's ratio is checked before use, loads must be numeric 3-vectors and a
    negative gravity magnitude is refused (the vector form gives other directions)."""
    mesh = ancf.CableMesh.straight(1.0, 2)
    model = ancf.Model(mesh, _case1_section())
    with pytest.raises(ParameterError, match="values"):
        model.fix([0, 1], "ab")
    with pytest.raises(ParameterError, match="dof 1000"):
        model.constrain([1000], [1.0])
    with pytest.raises(ParameterError, match="integer"):
        model.constrain([1.5], [1.0])
    with pytest.raises(ParameterError, match="bool"):
        model.clamp(True)
    with pytest.raises(ParameterError, match="bool"):
        model.pin(np.bool_(False))
    with pytest.raises(ParameterError, match="abc"):
        model.point_force(-1, "abc")
    with pytest.raises(ParameterError, match="abc"):
        model.distributed_load("abc")
    with pytest.raises(ParameterError, match=r"-9.81.*vector form"):
        model.gravity(-9.81)
    with pytest.raises(ParameterError, match="nan"):
        model.gravity(float("nan"))
    with pytest.raises(ParameterError, match="nu"):
        ancf.Section.circle(0.01, E=2e11, nu=-7 / 6, rho=7800)
    with pytest.raises(ParameterError, match="nu"):
        ancf.Section.rectangle(0.01, 0.02, E=2e11, nu="a", rho=7800)
    # the accepted forms still work: a positive magnitude is -z, the vector is taken as given
    ok = ancf.Model(mesh, _case1_section()).gravity(9.81).gravity((0.0, 1.0, 0.0))
    assert_allclose(ok.gravity_acceleration, [0.0, 1.0, -9.81])
    assert model.constrain([-1], [1.0]).constraints[-1][0][0] == mesh.n_dofs - 1


def test_converged_by_reports_round_off_acceptance():
    """A solve accepted at the round-off floor says so: a 1 mm steel wire, L = 7.3 m, 128
    elements, P L^2 / EI = 1e-9 has an absolute residual floor (~5e-9 N, from EA) far above
    tol * |P|; it is accepted on the Newton update (``converged_by == "update"``) with the
    relative residual far above tol, while the tip deflection equals P L^3 / (3 EI) (linear
    theory; cubic Hermite elements are exact for it). A normal solve (case 1) converges on the
    residual itself, below tol."""
    L = 7.3
    s = ancf.Section.circle(1e-3, E=2.1e11, nu=0.3, rho=7850.0)
    P = 1e-9 * s.EI / L**2
    model = ancf.Model(ancf.CableMesh.straight(L, 128), s).clamp(0).point_force(-1, (0.0, -P, 0.0))
    res = ancf.solve_static(model)
    assert res.converged_by in ("update", "round-off floor")
    assert res.residual > 1e3 * 1e-10  # the floor, far above tol: documented, not hidden
    assert_allclose(res.scale, P, rtol=1e-12)  # relative to the reduced load norm
    assert_allclose(res.displacement()[1], -P * L**3 / (3 * s.EI), rtol=1e-6)
    normal = ancf.solve_static(_case1(4), steps=5)
    assert normal.converged_by == "residual" and set(normal.accepted_by) == {"residual"}
    assert normal.residual <= 1e-10


def test_c2_relative_strain_on_non_c2_mesh_is_stress_free_at_rest():
    """A quarter arc (R = 3, 8 elements) with exact nodal positions and unit tangents is C1 but
    not C2 (r'' jumps at the nodes). With c2=True and relative_strain=True the model's reference
    is the C2 projection, so with no load the cable stays at rest: zero displacement, zero
    strain energy, and the projection is not the input (the input's second derivatives jump)."""
    R, n = 3.0, 8
    th = np.linspace(0.0, np.pi / 2, n + 1)
    mesh = ancf.CableMesh(R * th, R * np.c_[np.cos(th), np.sin(th), 0 * th],
                          np.c_[-np.sin(th), np.cos(th), 0 * th])
    s = ancf.Section(E=2.1e11, A=0.01, I=0.1**4 / 12, rho=7850.0)
    model = ancf.Model(mesh, s, c2=True, relative_strain=True).clamp(0)
    assert np.abs(model.mesh.q - mesh.q).max() > 1e-6  # projected: the input is not C2
    assert model.input_mesh is mesh
    res = ancf.solve_static(model)
    assert np.abs(res.q - model.mesh.q).max() <= 1e-12 * R
    assert abs(res.strain_energy) <= 1e-20 * s.EA


def _jointed_straight(kink_deg=0.0):
    """The reviewer's mesh x = [0, 1, 2, 2, 3, 4]: straight, a C0 joint at x = 2 (optionally
    the outer half turned by ``kink_deg`` in the xy plane)."""
    x = np.array([0.0, 1.0, 2.0, 2.0, 3.0, 4.0])
    t = np.tile([1.0, 0.0, 0.0], (6, 1))
    r = np.c_[x, 0 * x, 0 * x]
    if kink_deg:
        a = np.radians(kink_deg)
        t[3:] = [np.cos(a), np.sin(a), 0.0]
        r[3:] = r[2] + (x[3:, None] - 2.0) * t[3:]
    return ancf.CableMesh(x, r, t)


def test_rigid_joint_equals_jointless_beam_hinge_is_a_mechanism():
    """Model(joints="rigid") (default) transmits the moment at a collinear C0 joint: the
    cantilever with a joint at x = 2 under a tip load equals the jointless 4-element beam
    (statics and frequencies). joints="hinge" ties positions only: two extra zero-frequency
    modes (the outer half swings freely about the hinge)."""
    sec = ancf.Section(E=2.07e11, A=0.01, I=0.1**4 / 12, rho=7800.0)
    L = 4.0
    P = 3 * sec.EI / L**2
    rigid = ancf.Model(_jointed_straight(), sec).clamp(0).point_force(-1, (0.0, -P, 0.0))
    smooth = ancf.Model(ancf.CableMesh.straight(L, 4), sec).clamp(0).point_force(-1, (0.0, -P, 0.0))
    r_rigid, r_smooth = ancf.solve_static(rigid, steps=5), ancf.solve_static(smooth, steps=5)
    assert_allclose(r_rigid.mesh.r[-1], r_smooth.mesh.r[-1], rtol=0, atol=1e-10)
    assert_allclose(r_rigid.mesh.r_x[2], r_rigid.mesh.r_x[3], rtol=0, atol=1e-12)
    w_rigid, _ = ancf.eigen(rigid, 6)
    w_smooth, _ = ancf.eigen(smooth, 6)
    assert_allclose(w_rigid, w_smooth, rtol=1e-9)
    hinge = ancf.Model(_jointed_straight(), sec, joints="hinge").clamp(0)
    w_hinge, _ = ancf.eigen(hinge, 6)
    assert np.sum(w_hinge == 0.0) == 2 and np.all(w_rigid > 0)
    kinked = ancf.Model(_jointed_straight(10.0), sec, joints="hinge")
    assert kinked.joints == "hinge"
    with pytest.raises(ParameterError, match="joints"):
        ancf.Model(_jointed_straight(), sec, joints="welded")


def _frame_tip_flexibility(alpha, L1, L2, EI, EA):
    """Linear frame theory (unit-load method, independent of ancf): tip displacement of a
    clamped two-bar frame (bar 1 along x, bar 2 turned by alpha in the xy plane, rigid joint)
    under a unit tip load along -y: (u_x, u_y) = sum over bars of int (m m_k / EI + n n_k / EA)
    ds, m, n the bending moment and axial force of the unit loads (-y and +x)."""
    t1 = np.array([1.0, 0.0])
    t2 = np.array([np.cos(alpha), np.sin(alpha)])
    tip = L1 * t1 + L2 * t2
    xg, wg = np.polynomial.legendre.leggauss(8)
    out = np.zeros(2)
    for start, t, Lb in ((np.zeros(2), t1, L1), (L1 * t1, t2, L2)):
        s = 0.5 * Lb * (xg + 1)
        p = start + s[:, None] * t
        arm = tip - p
        F = np.array([0.0, -1.0])
        m = arm[:, 0] * F[1] - arm[:, 1] * F[0]
        n = np.full(s.size, F @ t)
        for k, G in enumerate((np.array([1.0, 0.0]), np.array([0.0, -1.0]))):
            mk = arm[:, 0] * G[1] - arm[:, 1] * G[0]
            nk = np.full(s.size, G @ t)
            out[k] += 0.5 * Lb * np.sum(wg * (m * mk / EI + n * nk / EA))
    return out[0], -out[1]


def test_rigid_kink_joint_against_linear_frame_theory():
    """A clamped frame with a 30 deg kink at x = 2 (rigid joint: direction penalty, ancf.Model
    joints docs) under a small in-plane tip load equals linear frame theory (unit-load method,
    cubic Hermite elements are exact for it; penalty compliance 1e-4 of an element's and
    geometric nonlinearity 1e-6 allow rtol 2e-4). The joint's tangent stiffness matches finite
    differences of the reduced residual; eigen: no zero mode (the joint is rigid in and out of
    its plane) against two for the hinge; a rigid rotation about the kink's normal gives zero
    energy, one out of its plane the documented spurious energy (order (theta0 alpha)^2)."""
    sec = ancf.Section(E=2.07e11, A=0.01, I=0.1**4 / 12, rho=7800.0)
    alpha = np.radians(30.0)
    P = 1e-6 * sec.EI / 16
    mesh = _jointed_straight(30.0)
    model = ancf.Model(mesh, sec).clamp(0).point_force(-1, (0.0, -P, 0.0))
    res = ancf.solve_static(model, steps=1)
    ux, uy = _frame_tip_flexibility(alpha, 2.0, 2.0, sec.EI, sec.EA)
    assert_allclose(res.displacement()[:2], [P * ux, P * uy], rtol=2e-4)
    hinge = ancf.Model(mesh, sec, joints="hinge").clamp(0).pin(-1).point_force(-1, (0.0, -P, 0.0))
    assert abs(ancf.solve_static(hinge, steps=1).displacement()[1]) < 1e-3 * abs(P * uy)
    # exact tangent of the joint term (a perturbed, non-equilibrium state)
    system = ancf.System(ancf.Model(mesh, sec).clamp(0))
    rng = np.random.default_rng(3)
    d = system.project(mesh.q) + 1e-3 * rng.normal(size=system.n)
    K = system.tangent(d, 0.0).toarray()
    h = 1e-7
    Kfd = np.column_stack([
        (system.residual(d + h * e, 0.0) - system.residual(d - h * e, 0.0)) / (2 * h)
        for e in np.eye(system.n)
    ])
    assert np.abs(K - Kfd).max() < 1e-6 * np.abs(K).max()
    w_rigid, _ = ancf.eigen(ancf.Model(mesh, sec).clamp(0), 4)
    w_hinge, _ = ancf.eigen(ancf.Model(mesh, sec, joints="hinge").clamp(0), 4)
    assert np.all(w_rigid > 0) and np.sum(w_hinge == 0.0) == 2
    free = ancf.Model(mesh, sec)
    k = free.kink_joints.stiffness[0]
    assert_allclose(k, 1e4 * sec.EI / 1.0, rtol=1e-15)
    c, s_ = np.cos(0.7), np.sin(0.7)
    for Q, exact in ((np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1]]), True),
                     (np.array([[1, 0, 0], [0, c, -s_], [0, s_, c]]), False)):
        q_rot = ancf.CableMesh(mesh.x, mesh.r @ Q.T, mesh.r_x @ Q.T).q
        U_rot = free.system().strain_energy(free.system().project(q_rot))
        # closed form k/2 |Q R0 u0 - R0 Q u0|^2 with R0 the 30 deg rotation about z
        R0 = np.array([[np.cos(alpha), -np.sin(alpha), 0], [np.sin(alpha), np.cos(alpha), 0], [0, 0, 1]])
        u0 = np.array([1.0, 0.0, 0.0])
        U_ref = 0.5 * k * np.sum((Q @ R0 @ u0 - R0 @ Q @ u0) ** 2)
        if exact:
            assert abs(U_rot) < 1e-20 * k
        else:
            assert_allclose(U_rot, U_ref, rtol=1e-10)


def test_kink_joint_cusp_and_bad_stiffness_refused():
    sec = ancf.Section(E=2.07e11, A=0.01, I=0.1**4 / 12, rho=7800.0)
    with pytest.raises(ParameterError, match="cusp"):
        ancf.Model(_jointed_straight(180.0), sec)
    with pytest.raises(ParameterError, match="joint_stiffness"):
        ancf.Model(_jointed_straight(10.0), sec, joint_stiffness=-1.0)
