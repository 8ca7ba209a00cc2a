"""Beam3243: generated code, exact tangent, rigid motion, published benchmarks (Nachbagauer et
al. 2011/2013 via Exudyn's ANCFBeamTest.py / ANCFBeamEigTest.py, Chrono's 3243 textbook checks,
Obrezkov et al. 2022's ANSYS Princeton beam) and an independent Simo-Reissner shooting solution
(Reissner 1972, ZAMP 23:795) for both formulations."""

import itertools
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

import ancf
from ancf._symbolic import beam3243 as sym
from ancf.beam import BeamMesh, BeamOptions, beam_element_forces
from ancf.errors import MeshError, ParameterError

INCH = 0.0254
CONT = BeamOptions(formulation="continuum")
STRUCT = BeamOptions(formulation="structural")


def _cantilever(ne, F, opts=CONT, L=2.0, section="fixed"):
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    m = ancf.Model(BeamMesh.straight(L, ne), sec, beam=opts).clamp(0, section=section).point_force(-1, F)
    return m


def _reissner_tip(L, EA, GAk, EI, F, q=(0.0, 0.0), M=0.0):
    """Tip position of the planar Simo-Reissner cantilever (resultants N = EA eps, Q = GAk
    gamma, M = EI kappa; clamp at the origin along x) under a dead tip force ``F``, a dead
    load ``q`` per reference length and a tip moment ``M``, by shooting on the root moment:
    ``theta' = m / EI``, ``m' = -(r' x n)``, ``r' = (1 + eps) t + gamma d``, ``n(s) = F + q (L - s)``,
    ``eps = n . t / EA``, ``gamma = n . d / GAk``, ``m(L) = M``."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import newton

    F, q = np.asarray(F, float), np.asarray(q, float)

    def rhs(s, y):
        th, m = y[0], y[1]
        n = F + q * (L - s)
        t, d = np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])
        rp = (1 + n @ t / EA) * t + (n @ d / GAk) * d
        return [m / EI, -(rp[0] * n[1] - rp[1] * n[0]), rp[0], rp[1]]

    def end(m0):
        return solve_ivp(rhs, (0, L), [0.0, m0, 0.0, 0.0], rtol=1e-12, atol=1e-14 * L).y[:, -1]

    m_lin = F[1] * L + q[1] * L**2 / 2 + M
    scale = abs(F[1] * L) + abs(q[1] * L**2) + abs(M)
    m0 = newton(lambda m: end(m)[1] - M, m_lin, x1=1.01 * m_lin + 1e-3 * scale, tol=1e-12 * scale, maxiter=100)
    assert abs(end(m0)[1] - M) < 1e-9 * scale
    return end(m0)[2:]


def _tip(model, steps=1):
    res = ancf.solve_static(model, steps=steps)
    return res.mesh.r[-1] - model.mesh.r[-1], res


def test_generated_module_matches_derivation():
    from pathlib import Path

    text = (Path(ancf.__file__).parent / "_generated" / "beam3243.py").read_text()
    assert text == sym.render()


def _random_state(model, scale, seed=0):
    rng = np.random.default_rng(seed)
    return model.mesh.q + scale * rng.standard_normal(model.mesh.n_dofs)


@pytest.mark.parametrize("opts", [CONT, BeamOptions(formulation="continuum", poisson="none"),
                                  BeamOptions(formulation="continuum", shear="continuum"), STRUCT,
                                  BeamOptions(formulation="structural", structural_strains="plain"),
                                  BeamOptions(formulation="structural", structural_axial="gauss")])
def test_tangent_equals_finite_differences(opts):
    sec = ancf.Section.rectangle(0.3, 0.2, E=1e9, nu=0.3, rho=7800)
    curve = ancf.CableMesh(np.array([0.0, 0.7, 1.5]), np.array([[0, 0, 0], [0.7, 0.1, 0.0], [1.4, 0.3, 0.2]]),
                           np.array([[1.0, 0.1, 0], [1, 0.2, 0.1], [1.0, 0.3, 0.3]]))
    model = ancf.Model(BeamMesh.from_curve(curve), sec, beam=opts)
    q = _random_state(model, 0.05)
    f, k, _u = beam_element_forces(model, q)
    ed = model.system().edofs
    h = 1e-6
    for e in range(2):
        kfd = np.empty((24, 24))
        g = np.empty(24)
        for j in range(24):
            qp, qm = q.copy(), q.copy()
            qp[ed[e, j]] += h
            qm[ed[e, j]] -= h
            fp, _, up = beam_element_forces(model, qp, False)
            fm, _, um = beam_element_forces(model, qm, False)
            kfd[:, j] = (fp[e] - fm[e]) / (2 * h)
            g[j] = (up[e] - um[e]) / (2 * h)
        assert_allclose(k[e], kfd, rtol=0, atol=1e-7 * abs(k[e]).max())
        assert_allclose(f[e], g, rtol=0, atol=1e-7 * abs(f[e]).max())
        assert_allclose(k[e], k[e].T, rtol=0, atol=1e-12 * abs(k[e]).max())


def test_moment_tangent_equals_finite_differences():
    sec = ancf.Section.rectangle(0.3, 0.2, E=1e9, nu=0.3, rho=7800)
    model = ancf.Model(BeamMesh.straight(1.0, 2), sec).clamp(0).end_moment(-1, (3e3, -2e3, 5e3))
    S = model.system()
    d = S.project(_random_state(model, 0.03, seed=3))
    K = S.tangent(d).toarray()
    h = 1e-6
    Kfd = np.empty_like(K)
    for j in range(S.n):
        e = np.zeros(S.n)
        e[j] = h
        Kfd[:, j] = (S.residual(d + e) - S.residual(d - e)) / (2 * h)
    assert_allclose(K, Kfd, rtol=0, atol=1e-6 * abs(K).max())


@pytest.mark.parametrize("opts", [STRUCT, CONT], ids=["structural", "continuum"])
def test_system_residual_and_tangent_equal_a_naive_assembly(opts):
    """The beam's residual and band tangent from the cables' fused kernel equal a plain numpy
    assembly of the element forces (``beam_element_forces``), the dead loads and the moment
    work ``Q2 = M x e2 - beta (M . e1) e3``, ``Q3 = M x e3 + alpha (M . e1) e2`` (its tangent by
    finite differences), reduced by ``T``, with a clamp, a C0 joint and a load factor."""
    sec = ancf.Section.rectangle(0.3, 0.2, E=1e9, nu=0.3, rho=7800)
    x = np.array([0.0, 0.4, 0.4, 1.0, 1.5])
    t = np.array([[1.0, 0.0, 0.0]] * 2 + [[np.cos(0.3), np.sin(0.3), 0.0]] * 3)
    r = np.vstack([np.zeros(3), 0.4 * t[0], 0.4 * t[0], 0.4 * t[0] + 0.6 * t[2], 0.4 * t[0] + 1.1 * t[2]])
    mesh = BeamMesh.from_curve(ancf.CableMesh(x, r, t))
    M = np.array([3e3, -2e3, 5e3])
    model = (ancf.Model(mesh, sec, beam=opts).clamp(0).end_moment(-1, M).gravity((0, -9.81, 0))
             .point_force(3, (1e3, 2e3, -4e3)))
    S = model.system()
    lam = 0.7
    q = _random_state(model, 0.03, seed=11)
    d = S.project(q)
    q = S.expand(d)
    r_k, ab, U, _ = S.evaluate(d, lam, True)
    f_e, k_e, u_e = beam_element_forces(model, q)
    ed = mesh.element_dofs
    f = np.zeros(q.size)
    np.add.at(f, ed, f_e)
    K = np.zeros((q.size, q.size))
    np.add.at(K, (ed[:, :, None], ed[:, None, :]), k_e)
    # the moment on the last node's e2 = r_y, e3 = r_z (dofs 6..11 of the node)
    md = 12 * (mesh.n_nodes - 1) + 6 + np.arange(6)
    ip = sec.I_y + sec.I_z
    al, be = (0.5, 0.5) if opts.formulation == "structural" else (sec.I_z / ip, sec.I_y / ip)

    def work(qq):
        e2, e3 = qq[md[:3]], qq[md[3:]]
        m1 = M @ np.cross(e2, e3)
        return np.r_[np.cross(M, e2) - be * m1 * e3, np.cross(M, e3) + al * m1 * e2]

    f[md] -= lam * work(q)
    h = 1e-7
    for j, g in enumerate(md):
        qp, qm = q.copy(), q.copy()
        qp[g] += h
        qm[g] -= h
        K[md, g] -= lam * (work(qp) - work(qm)) / (2 * h)
    T = model.reduction().T
    # dead loads: the point force on node 3's position and gravity as the consistent mass
    # times the uniform translation field (positions g, gradients 0: S q_g = g everywhere)
    Mf = np.zeros((q.size, q.size))
    np.add.at(Mf, (ed[:, :, None], ed[:, None, :]), S.element_mass())
    q_g = np.zeros(q.size)
    for i in range(mesh.n_nodes):
        q_g[12 * i:12 * i + 3] = (0, -9.81, 0)
    F = Mf @ q_g
    F[36:39] += (1e3, 2e3, -4e3)
    r_ref = T.T @ (f - lam * F)
    K_ref = (T.T @ K @ T)
    assert_allclose(r_k, r_ref, rtol=0, atol=1e-12 * abs(r_ref).max())
    assert_allclose(S.band_to_sparse(ab).toarray(), K_ref, rtol=0, atol=1e-7 * abs(K_ref).max())
    assert_allclose(U, u_e.sum(), rtol=1e-13)


def test_rigid_motion_gives_zero_force():
    """A rigid rotation and translation of a straight and of a curved reference: no force."""
    sec = ancf.Section.rectangle(0.3, 0.2, E=2e11, nu=0.3, rho=7800)
    R = Rotation.from_rotvec([0.3, -1.2, 0.7]).as_matrix()
    arc = np.linspace(0, 1.2, 5)
    curve = ancf.CableMesh(arc, np.stack([3 * np.sin(arc / 3), 3 - 3 * np.cos(arc / 3), 0 * arc], 1),
                           np.stack([np.cos(arc / 3), np.sin(arc / 3), 0 * arc], 1))
    for mesh, opts in itertools.product((BeamMesh.straight(2.0, 3), BeamMesh.from_curve(curve, up=(0, 0.3, 1))),
                                        (CONT, STRUCT)):
        model = ancf.Model(mesh, sec, beam=opts)
        v = mesh.q.reshape(-1, 4, 3)
        w = v.copy()
        w[:, 0] = v[:, 0] @ R.T + [1.0, -2.0, 0.5]
        w[:, 1:] = v[:, 1:] @ R.T
        f, _, u = beam_element_forces(model, w.ravel(), False)
        scale = sec.E * sec.A
        assert abs(f).max() < 1e-12 * scale
        assert abs(u).max() < 1e-12 * scale


def test_linear_cantilever_nachbagauer():
    """Continuum: Nachbagauer et al. (2011) 1, 2, 4 elements; convergence to Timoshenko's
    8.099034e-4."""
    paper = {1: 6.16666566e-4, 2: 7.61594059e-4, 4: 7.97825954e-4}
    for ne, uy in paper.items():
        u, _ = _tip(_cantilever(ne, (0, 62500.0, 0)))
        assert_allclose(u[1], uy, rtol=1e-2)  # 3-point shear rule; 2 points: 3e-7
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    timo = 62500 * 8 / (3 * sec.E * sec.I_z) + 62500 * 2 / (sec.k_y * sec.G * sec.A)
    ns = np.array([4, 8, 16, 32])
    err = np.array([abs(_tip(_cantilever(n, (0, 62500.0, 0)))[0][1] - timo) for n in ns])
    order = np.polyfit(np.log(1.0 / ns), np.log(err), 1)[0]
    assert 1.6 < order < 2.2  # measured 1.78 (the clamp also fixes the section: a small offset)
    assert err[-1] / timo < 6e-4


def test_structural_linear_cantilever_is_exact():
    """Structural: the tip-load Timoshenko solution (cubic deflection, quadratic section
    rotation, constant shear) lies in the element's space: 1, 2, 4 elements give Timoshenko's
    P L^3 / (3 E I) + P L / (k G A) (8.099034e-4) with the clamp of beam theory."""
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    timo = 62500 * 8 / (3 * sec.E * sec.I_z) + 62500 * 2 / (sec.k_y * sec.G * sec.A)
    assert_allclose(timo, 8.099034e-4, rtol=1e-6)
    for ne in (1, 2, 4):
        u, _ = _tip(_cantilever(ne, (0, 62500.0, 0), STRUCT, section="free"))
        assert_allclose(u[1], timo, rtol=1e-6)


def test_structural_default_clamp_is_timoshenkos():
    """``clamp(0)`` on a structural beam is the clamp of beam theory (the section fixed, the
    beam free to shear at the wall): Timoshenko's tip deflection at 2 elements, while the clamp
    of every gradient (``section="fixed"``) forbids the wall's shear strain and is stiffer."""
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    timo = 62500 * 8 / (3 * sec.E * sec.I_z) + 62500 * 2 / (sec.k_y * sec.G * sec.A)
    u, _ = _tip(ancf.Model(BeamMesh.straight(2.0, 2), sec, beam=STRUCT).clamp(0)
                .point_force(-1, (0, 62500.0, 0)))
    assert_allclose(u[1], timo, rtol=1e-6)
    u_all, _ = _tip(ancf.Model(BeamMesh.straight(2.0, 2), sec, beam=STRUCT)
                    .clamp(0, section="fixed").point_force(-1, (0, 62500.0, 0)))
    assert u_all[1] < timo * (1 - 1e-3)


def test_large_deflection_cantilever_structural():
    """Nachbagauer et al. (2011), F = 62.5e6 N, 1024 elements: (0.15097103, 0.71056837), the
    Simo-Reissner solution of the same section resultants (shooting: 0.1509711, 0.7105686).
    Structural: converges to it at second order with an error constant ~100 times below
    Exudyn's ObjectANCFBeam (benchmarks/bench_exudyn_beam.py)."""
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    ref = _reissner_tip(2.0, sec.EA, sec.k_y * sec.G * sec.A, sec.E * sec.I_z, (0.0, 62.5e6))
    ref = np.array([2.0 - ref[0], ref[1]])
    assert_allclose(ref, [0.15097103, 0.71056837], rtol=2e-6)
    ns = np.array([4, 8, 16])
    err = []
    for n in ns:
        u = _tip(_cantilever(n, (0, 62.5e6, 0), STRUCT, section="free"), steps=10)[0]
        err.append(np.hypot(-u[0] - ref[0], u[1] - ref[1]))
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert 1.9 < order < 2.8  # measured 2.3 (4-16), 2.0 asymptotically
    assert err[1] < 6e-5  # Exudyn's ObjectANCFBeam at 8 elements: 4.2e-3
    # with every gradient clamped (Model.clamp(0)) the wall cannot shear: first order
    u = _tip(_cantilever(16, (0, 62.5e6, 0), STRUCT), steps=10)[0]
    assert np.hypot(-u[0] - ref[0], u[1] - ref[1]) < 1e-3


def test_structural_plain_strains_converge_at_second_order():
    """Remedy off: without the assumed shear and the bubble-enhanced curvature the structural
    beam still converges to the Reissner solution (no locking), at second order with an error
    ~50 times larger (Exudyn's constant)."""
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    ref = _reissner_tip(2.0, sec.EA, sec.k_y * sec.G * sec.A, sec.E * sec.I_z, (0.0, 62.5e6))
    ns = np.array([4, 8, 16])
    err = {}
    for name, o in (("plain", BeamOptions(structural_strains="plain")), ("enhanced", STRUCT)):
        e = []
        for n in ns:
            r = ancf.solve_static(_cantilever(n, (0, 62.5e6, 0), o, section="free"), steps=10).mesh.r[-1]
            e.append(np.hypot(*(r[:2] - ref)))
        err[name] = np.array(e)
    assert_allclose(-np.polyfit(np.log(ns), np.log(err["plain"]), 1)[0], 2.0, atol=0.15)
    assert np.all(err["plain"][1:] > 20 * err["enhanced"][1:])


def test_slender_beam_membrane_locking_remedy():
    """L/h = 1000, tip load P L^2 / EI = 3 (the elastica regime, Bisshopp & Drucker 1945;
    reference: the Reissner shooting solution of the same section). The assumed axial strain
    (nodal values and element mean) removes the membrane locking of the 3-point rule."""
    h = 1e-3
    sec = ancf.Section.rectangle(h, h, E=2e11, nu=0.3, rho=7800)
    P = 3 * sec.E * sec.I_z
    ref = _reissner_tip(1.0, sec.EA, sec.k_y * sec.G * sec.A, sec.E * sec.I_z, (0.0, P))
    assert_allclose(ref, [1 - 0.254420, 0.603253], atol=2e-6)
    err = {}
    for ax in ("assumed", "gauss"):
        e = []
        for n in (4, 8, 16):
            m = ancf.Model(BeamMesh.straight(1.0, n), sec, beam=BeamOptions(structural_axial=ax))
            r = ancf.solve_static(m.clamp(0, section="free").point_force(-1, (0, P, 0)), steps=10).mesh.r[-1]
            e.append(np.hypot(*(r[:2] - ref)))
        err[ax] = np.array(e)
    assert err["assumed"][1] < 1e-4
    assert -np.polyfit(np.log([4, 8, 16]), np.log(err["assumed"]), 1)[0] > 3.0
    assert np.all(err["gauss"][1:] > 30 * err["assumed"][1:])  # measured 34, 87 at 8, 16


@pytest.mark.parametrize("case", ["oblique", "distributed", "moment"])
def test_structural_against_reissner_shooting(case):
    """Other loads and a different section, against the independent Simo-Reissner solution:
    an oblique tip force with a compressive axial part, a heavy distributed load, a tip force
    with a counter moment; second-order convergence, 8 elements within 1e-4 L."""
    L = 1.5
    sec = ancf.Section.rectangle(0.06, 0.15, E=2.1e11, nu=0.29, rho=7800)
    sec = sec.replace(k_y=0.75)
    EI, GAk = sec.E * sec.I_z, sec.k_y * sec.G * sec.A
    F, q, M = np.zeros(2), np.zeros(2), 0.0
    if case == "oblique":
        F = 2.5 * EI / L**2 * np.array([-np.sin(0.5), np.cos(0.5)])
    elif case == "distributed":
        q = np.array([0.0, -4.0 * EI / L**3])
    else:
        F, M = np.array([0.0, 3.0 * EI / L**2]), -1.2 * EI / L
    ref = _reissner_tip(L, sec.EA, GAk, EI, F, q, M)
    err = []
    ns = np.array([4, 8, 16])
    for n in ns:
        m = ancf.Model(BeamMesh.straight(L, n), sec, beam=STRUCT).clamp(0, section="free")
        m.point_force(-1, (F[0], F[1], 0.0))
        if case == "distributed":
            m.gravity((0.0, q[1] / (sec.rho * sec.A), 0.0))
        if M:
            m.end_moment(-1, (0.0, 0.0, M))
        r = ancf.solve_static(m, steps=10).mesh.r[-1]
        err.append(np.hypot(*(r[:2] - ref)))
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert order > 1.8
    assert err[1] < 1e-4 * L


def test_end_moment_circle_structural():
    """A tip moment bends the beam into a circular arc (Reissner: no shear, no axial force),
    tip (sin(kL)/k, (1 - cos kL)/k): fourth-order convergence (the bubble-enhanced curvature
    is linear per element, as the cubic cable's)."""
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    M = 0.25 * np.pi * sec.E * sec.I_z
    k = M / (sec.E * sec.I_z)
    exact = np.array([np.sin(2 * k) / k, (1 - np.cos(2 * k)) / k])
    ns = np.array([4, 8, 16])
    err = []
    for n in ns:
        m = ancf.Model(BeamMesh.straight(2.0, n), sec, beam=STRUCT).clamp(0, section="free")
        err.append(np.hypot(*(ancf.solve_static(m.end_moment(-1, (0, 0, M)), steps=5).mesh.r[-1, :2] - exact)))
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert order > 3.6
    assert err[-1] < 5e-6


def test_large_deflection_cantilever():
    """Continuum, F = 62.5e6 N: the St. Venant-Kirchhoff continuum converges to uy within
    0.6 % of Nachbagauer et al.'s (0.15097103, 0.71056837) but ux 4.5 % off (a different
    material law at 15 % bending strain); mesh convergence is second order."""
    us = []
    ns = [4, 8, 16, 32]
    for n in ns:
        us.append(_tip(_cantilever(n, (0, 62.5e6, 0)), steps=10)[0])
    us = np.array(us)
    assert_allclose(us[-1, 1], 0.71056837, rtol=6e-3)
    assert_allclose(-us[-1, 0], 0.15097103, rtol=5e-2)
    err = np.abs(us[:-1, 1] - us[-1, 1])  # against the finest mesh
    ratio = err[:-1] / err[1:]
    assert np.all(ratio > 3.0)


def test_bending_and_torsion_3d():
    """Nachbagauer-Gruber-Gerstmayr (2013) Table 4: tip moments Mx, My, 32 elements."""
    s = ancf.Section.rectangle(0.2, 0.4, E=2.07e11, nu=0.3, rho=1.0)
    s = s.replace(J=0.5768 * (s.I_y + s.I_z), k_y=0.8331, k_z=0.7961)
    for opts, tol in ((CONT, 4e-2), (STRUCT, 3e-3)):
        m = ancf.Model(BeamMesh.straight(2.0, 32), s, beam=opts).clamp(0).end_moment(-1, (0.5e6, 2e6, 0.0))
        u, _res = _tip(m, steps=2)
        assert_allclose(abs(u[2]), 1.8117e-2, rtol=2e-4)
        assert_allclose(abs(u[1]), 1.8625e-4, rtol=tol)
        assert_allclose(abs(u[0]), 1.0943e-4, rtol=tol)
        # the twist is Saint-Venant's M L / (G J) (small torque: linear)
        m = ancf.Model(BeamMesh.straight(2.0, 8), s, beam=opts).clamp(0).end_moment(-1, (500.0, 0, 0))
        ry = ancf.solve_static(m, steps=1).mesh.r_y[-1]
        assert_allclose(np.arctan2(ry[2], ry[1]), 500 * 2 / (s.G * s.J), rtol=1e-6)


def test_poisson_locking_remedy():
    """Without the split the tip rotation of a pure bending moment is locked (too small)."""
    s = ancf.Section.rectangle(0.2, 0.4, E=2.07e11, nu=0.3, rho=1.0)
    exact = 2e6 * 4 / (2 * s.E * s.I_y)
    out = {}
    for p in ("split", "none"):
        m = ancf.Model(BeamMesh.straight(2.0, 8), s, beam=BeamOptions(formulation="continuum", poisson=p)).clamp(0)
        out[p] = abs(_tip(m.end_moment(-1, (0, 2e6, 0)))[0][2])
    assert_allclose(out["split"], exact, rtol=1e-3)
    assert out["none"] < 0.8 * exact


@pytest.mark.parametrize("opts", [CONT, STRUCT])
def test_thick_beam_eigenfrequencies(opts):
    """Exudyn ANCFBeamEigTest (Nachbagauer et al. 2013): 256-element reference."""
    s = ancf.Section.rectangle(0.4, 0.4, E=1e9, nu=0.3, rho=7850)
    s = s.replace(J=0.8436 * (s.I_y + s.I_z))
    mesh = BeamMesh.straight(2.0, 32)
    k, n = mesh.dofs_per_node, mesh.n_nodes
    m = ancf.Model(mesh, s, beam=opts).pin(0).fix([(n - 1) * k + 1, (n - 1) * k + 2])
    om = ancf.eigen(m, n=10)[0]
    om = om[om > 1.0]
    assert_allclose(om[:6], [95.635645, 95.635645, 280.322475, 319.346597, 332.254249, 332.254249],
                    rtol=2e-3)


@pytest.mark.parametrize("opts", [CONT, STRUCT])
@pytest.mark.parametrize("case", ["axial", "tip", "gravity", "torsion"])
def test_chrono_textbook_checks(case, opts):
    """Chrono utest_FEA_ANCFbeam_3243_Formulation: 20 elements, L = 20 in, Al 7075, < 2 %."""
    L = 20 * INCH
    E, nu, rho = 71.7e9, 0.33, 2810.0
    if case == "torsion":
        s = ancf.Section.rectangle(0.5 * INCH, 0.5 * INCH, E=E, nu=nu, rho=rho)
    elif case == "gravity":  # bending across the 0.125 in side
        s = ancf.Section.rectangle(0.125 * INCH, 0.5 * INCH, E=E, nu=nu, rho=rho)
    else:
        s = ancf.Section.rectangle(0.5 * INCH, 0.125 * INCH, E=E, nu=nu, rho=rho)
    m = ancf.Model(BeamMesh.straight(L, 20), s, beam=opts).clamp(0)
    if case == "axial":
        u, _ = _tip(m.point_force(-1, (10.0, 0, 0)))
        assert_allclose(u[0], 10 * L / (E * s.A), rtol=0.02)
    elif case == "tip":
        u, _ = _tip(m.point_force(-1, (0, 10.0, 0)))
        assert_allclose(u[1], 10 * L**3 / (3 * E * s.I_z), rtol=0.02)
        assert_allclose(u[1], 1.124546e-2, rtol=0.02)
    elif case == "gravity":
        u, _ = _tip(m.gravity((0, -9.80665, 0)))
        assert_allclose(-u[1], rho * s.A * 9.80665 * L**4 / (8 * E * s.I_z), rtol=0.02)
        assert_allclose(-u[1], 3.808610e-3, rtol=0.02)
    else:
        a = 0.5 * INCH
        _, res = _tip(m.end_moment(-1, (10.0, 0, 0)))
        ry = res.mesh.r_y[-1]
        G = E / (2 * (1 + nu))
        assert_allclose(np.arctan2(ry[2], ry[1]), 10 * L / (G * 2.25 * (a / 2) ** 4), rtol=0.02)


def test_mass_and_gravity_exact():
    """Total mass, rotary inertia and gravity resultant of the consistent matrices."""
    s = ancf.Section.rectangle(0.3, 0.2, E=1e9, nu=0.3, rho=7800)
    mesh = BeamMesh.straight(2.0, 5)
    m = ancf.Model(mesh, s).gravity(9.81)
    S = m.system()
    Me = S.element_mass()
    # translation u = (1, 0, 0): kinetic 1/2 m |u|^2; rotation about x (omega = 1): 1/2 rho Ip L
    q = mesh.q.reshape(-1, 4, 3)
    ut = np.zeros_like(q)
    ut[:, 0, 0] = 1.0
    ur = np.zeros_like(q)
    ur[:, 0] = np.cross([1.0, 0, 0], q[:, 0])
    ur[:, 2] = np.cross([1.0, 0, 0], q[:, 2])
    ur[:, 3] = np.cross([1.0, 0, 0], q[:, 3])
    ed = S.edofs
    for u, expect in ((ut, s.rho * s.A * 2.0), (ur, s.rho * (s.I_y + s.I_z) * 2.0)):
        uf = u.ravel()
        T = sum(uf[ed[e]] @ Me[e] @ uf[ed[e]] for e in range(ed.shape[0]))
        assert_allclose(T, expect, rtol=1e-12)
    assert_allclose(S.dead.F.reshape(-1, 4, 3)[:, 0, 2].sum(), -s.rho * s.A * 2.0 * 9.81, rtol=1e-12)
    # the public full-space functions agree with the System
    q = _random_state(m, 0.02, seed=7)
    f, _K = ancf.elastic_forces(m, q)
    r = S.residual(S.project(q), 0.0)
    assert_allclose(S.reduce(f), r, rtol=0, atol=1e-9 * abs(r).max())
    assert_allclose(ancf.strain_energy(m, q), S.strain_energy(S.project(q)), rtol=1e-12)
    Mfull = ancf.mass_matrix(m)
    assert_allclose(Mfull.sum(), sum(Me[e].sum() for e in range(ed.shape[0])), rtol=1e-12)


def test_mesh_helpers_and_bad_input():
    m = BeamMesh.straight(2.0, 4, up=(0, 1, 1), direction=(1, 1, 0))
    t = np.array([1, 1, 0]) / np.sqrt(2)
    ey, ez = m.evaluate_gradient([0.3], "y")[0], m.evaluate_gradient([0.3], "z")[0]
    assert_allclose([ey @ t, ez @ t, ey @ ez, np.cross(t, ey) @ ez], [0, 0, 0, 1], atol=1e-14)
    assert_allclose(m.evaluate([1.0])[0], t, atol=1e-14)
    with pytest.raises(MeshError, match="which"):
        m.evaluate_gradient([0.3], "x")
    with pytest.raises(MeshError, match="parallel"):
        BeamMesh.straight(1.0, 2, up=(1, 0, 0))
    with pytest.raises(MeshError, match="strictly increasing"):
        BeamMesh(np.array([0.0, 1.0, 1.0]), *(np.zeros((3, 3)),) * 4)
    with pytest.raises(ParameterError, match="poisson"):
        BeamOptions(poisson="maybe")
    with pytest.raises(ParameterError, match="structural_axial"):
        BeamOptions(structural_axial="reduced")
    with pytest.raises(ParameterError, match="formulation"):
        BeamOptions(formulation="shell")
    with pytest.raises(ParameterError, match="-1.0"):
        BeamOptions(section_penalty=-1.0)
    sec = ancf.Section(E=1e9, A=0.01, I=1e-5)
    with pytest.raises(ParameterError, match="Poisson"):
        ancf.Model(BeamMesh.straight(1.0, 2), sec).system()
    damped = ancf.Section.rectangle(0.1, 0.1, E=1e9, nu=0.3, rho=1.0, damping_axial=2.5)
    with pytest.raises(ParameterError, match="damping_axial = 2.5"):
        ancf.Model(BeamMesh.straight(1.0, 2), damped).system()


def test_dynamics_suddenly_applied_gravity():
    """A suddenly applied load: the tip swings to twice the static deflection and back in one
    period of the first mode (eigen), and the energy is conserved with rho_inf = 1."""
    s = ancf.Section.rectangle(0.05, 0.05, E=2e11, nu=0.3, rho=7800)
    m = ancf.Model(BeamMesh.straight(1.0, 8), s).clamp(0).gravity((0, -9.81, 0))
    om = ancf.eigen(ancf.Model(BeamMesh.straight(1.0, 8), s).clamp(0), n=1)[0][0]
    # Euler-Bernoulli clamped-free beta L = 1.875104 (slender: shear below 0.2 %)
    assert_allclose(om, 1.875104**2 * np.sqrt(s.E * s.I_z / (s.rho * s.A)), rtol=3e-3)
    T = 2 * np.pi / om
    res = ancf.solve_dynamic(m, t_end=T, dt=T / 100, rho_inf=1.0)
    static = ancf.solve_static(m).mesh.r[-1, 1]
    tip = res.q[:, 12 * 8 + 1]
    assert_allclose(tip.min(), 2 * static, rtol=2e-2)
    assert abs(tip[-1]) < 2e-2 * abs(static)
    E = res.kinetic + res.strain + res.potential
    assert np.ptp(E) < 1e-6 * res.strain.max()


def test_dynamics_modified_newton_iterates_on_the_beam_residual():
    """The default modified Newton of a beam evaluates the beam's own residual between matrix
    refreshes (not the cable's residual kernel, which would miss the beam's elastic force and
    leave every step to the full-Newton retry): the same states as full Newton, in a few
    iterations per step."""
    s = ancf.Section.rectangle(0.05, 0.05, E=2e11, nu=0.3, rho=7800)
    m = ancf.Model(BeamMesh.straight(1.0, 8), s).clamp(0).gravity((0, -9.81, 0))
    dt = 2e-4  # about 1/100 of the first period
    full = ancf.solve_dynamic(m, t_end=40 * dt, dt=dt, rho_inf=1.0, newton="full")
    mod = ancf.solve_dynamic(m, t_end=40 * dt, dt=dt, rho_inf=1.0)
    assert_allclose(mod.q, full.q, rtol=0, atol=1e-9)
    assert mod.iterations.max() <= 6  # (the retry after max_iter = 20 failed ones: 22)


def test_to_bspline_reproduces_the_fields():
    """The B-splines equal the mesh's centreline and section fields (a bent, twisted state)."""
    sec = ancf.Section.rectangle(0.3, 0.2, E=1e9, nu=0.3, rho=7800)
    m = ancf.Model(BeamMesh.straight(2.0, 4), sec)
    mesh = m.mesh.with_q(_random_state(m, 0.05, seed=5))
    b = mesh.to_bspline()
    x = np.linspace(0, 2, 37)
    assert_allclose(b["r"](x), mesh.evaluate(x), atol=1e-13)
    assert_allclose(b["r"].derivative()(x), mesh.evaluate(x, 1), atol=1e-12)
    assert_allclose(b["r_y"](x), mesh.evaluate_gradient(x, "y"), atol=1e-14)
    assert_allclose(b["r_z"](x), mesh.evaluate_gradient(x, "z"), atol=1e-14)


def test_beam_theory_clamp_leaves_the_section_free():
    """clamp(section="free"): the axial pull is exact at any element count (the full clamp
    restrains the Poisson contraction: 1/n convergence), and the section rotation is held."""
    inch = 0.0254
    L, E = 20 * inch, 71.7e9
    s = ancf.Section.rectangle(0.5 * inch, 0.125 * inch, E=E, nu=0.33, rho=2810)
    ratios = {}
    for sec_ in ("fixed", "free"):
        r = []
        for ne in (4, 8, 16):
            m = ancf.Model(BeamMesh.straight(L, ne), s, beam=CONT).clamp(0, section=sec_).point_force(-1, (10.0, 0, 0))
            r.append((ancf.solve_static(m, steps=1).mesh.r[-1, 0] - L) / (10 * L / (E * s.A)))
        ratios[sec_] = np.array(r)
    assert_allclose(ratios["free"], 1.0, rtol=1e-4)
    err = 1.0 - ratios["fixed"]
    assert_allclose(np.polyfit(np.log([4, 8, 16]), np.log(err), 1)[0], -1.0, atol=0.1)
    for opts in (CONT, STRUCT):
        m = ancf.Model(BeamMesh.straight(L, 4), s, beam=opts).clamp(0, section="free")
        res = ancf.solve_static(m.end_moment(-1, (0.5, 0.2, 0.3)), steps=1).mesh
        assert abs(res.r_y[0][0]) < 1e-12 and abs(res.r_z[0][0]) < 1e-12  # normal to t0 = e_x
        assert abs(res.r_y[0][2] - res.r_z[0][1]) < 1e-12  # no twist
    with pytest.raises(ParameterError, match="section"):
        ancf.Model(BeamMesh.straight(L, 4), s).clamp(0, section="loose")


@pytest.mark.parametrize("opts", [CONT, STRUCT])
def test_princeton_beam_against_ansys(opts):
    """Princeton beam (Dowell & Traybar), F = 8.896 N at beta = 0, 45, 90 deg against the
    ANSYS beam values of Obrezkov et al. (2022, Nonlinear Dyn 109), 32 elements."""
    s = ancf.Section.rectangle(12.3777e-3, 3.2024e-3, E=71.7e9, nu=0.31, rho=2700)
    s = s.replace(J=0.198 * (s.I_y + s.I_z), k_y=1.0, k_z=1.0)
    ref = {0: (1.071418e-2, 0.0), 45: (8.837226e-3, 0.1089879), 90: (0.0, 0.1462460)}
    for deg, (uy, uz) in ref.items():
        b = np.radians(deg)
        m = ancf.Model(BeamMesh.straight(0.508, 32), s, beam=opts).clamp(0)
        m.point_force(-1, 8.896 * np.array([0.0, -np.cos(b), np.sin(b)]))
        u = _tip(m, steps=10)[0]
        assert_allclose(abs(u[1]), uy, rtol=2e-2, atol=1e-9)
        assert_allclose(u[2], uz, rtol=5e-3, atol=1e-9)


@pytest.mark.parametrize("args, error, text", [
    ((2.0, 10**10), "LimitError", "max_nodes"),
    (("2", 3), "MeshError", "'2'"),
    ((True, 3), "MeshError", "True"),
    ((2.0, 2.5), "MeshError", "2.5"),
    ((-1.0, 3), "MeshError", "-1.0"),
])
def test_straight_beam_refuses_bad_input_before_allocating(args, error, text):
    with pytest.raises(getattr(ancf, error), match=re.escape(text)):
        BeamMesh.straight(*args)
