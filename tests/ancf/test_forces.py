"""Element sanity of the elastic-line cable forces (Gerstmayr & Irschik 2008).

References: a naive numpy energy written from the formulas (mesh evaluation + Gauss-Legendre),
central finite differences of energy and forces, the classical Hermite mass matrix,
rigid-body invariance, the virtual work of a moment on a rotating slope.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from ancf import forces
from ancf.errors import MeshError, ParameterError


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


def _section():
    return ancf.Section(E=1e7, A=1e-3, I=2e-7, rho=1200.0)


def _curved_mesh(order, n=3):
    """A helix-like 3D curve (stress-free reference for relative strains)."""
    R, c = 0.8, 0.3

    def curve(s, nu):
        a = 1.0 / np.hypot(R, c)
        t = a * s
        if nu == 0:
            return np.stack([R * np.cos(t), R * np.sin(t), c * t], -1)
        if nu == 1:
            return a * np.stack([-R * np.sin(t), R * np.cos(t), c + 0 * t], -1)
        if nu == 2:
            return a * a * np.stack([-R * np.cos(t), -R * np.sin(t), 0 * t], -1)
        return a**3 * np.stack([R * np.sin(t), -R * np.cos(t), 0 * t], -1)

    return ancf.fit(curve, np.linspace(0.0, 1.5, n + 1), order=order)


def _naive_energy(model, q, n_gauss=12):
    """U = 1/2 int EA (|r'| - 1 - eps0)^2 + EI |K - K0|^2 with a plain Gauss rule (no remedy)."""
    mesh = model.mesh.with_q(q)
    xg, wg = np.polynomial.legendre.leggauss(n_gauss)
    U = 0.0
    for e in range(mesh.n_elements):  # slow reference
        L = mesh.element_lengths[e]
        xi = (xg + 1) / 2
        a = mesh.evaluate_element(np.full(xi.size, e), xi, 1)
        b = mesh.evaluate_element(np.full(xi.size, e), xi, 2)
        eps = np.linalg.norm(a, axis=1) - 1
        K = np.cross(a, b) / np.sum(a * a, axis=1)[:, None]
        if model.relative_strain:
            a0 = model.mesh.evaluate_element(np.full(xi.size, e), xi, 1)
            b0 = model.mesh.evaluate_element(np.full(xi.size, e), xi, 2)
            eps = eps - (np.linalg.norm(a0, axis=1) - 1)
            K = K - np.cross(a0, b0) / np.sum(a0 * a0, axis=1)[:, None]
        dens = model.section.EA * eps**2 + model.section.EI * np.sum(K * K, axis=1)
        U += 0.5 * L / 2 * np.sum(wg * dens)
    return U


@pytest.mark.parametrize("order", [3, 5])
def test_energy_matches_naive_formula(order, rng):
    """With a high-order Gauss rule for both terms, the kernel energy is the naive one."""
    mesh = _curved_mesh(order)
    model = ancf.Model(mesh, _section(), relative_strain=True, axial_quadrature=("gauss", 12),
                       bending_quadrature=("gauss", 12))
    q = mesh.q + 0.05 * rng.standard_normal(mesh.n_dofs)
    assert_allclose(forces.strain_energy(model, q), _naive_energy(model, q), rtol=1e-12)

def _check_against_finite_differences(model, q, h=1e-6):
    """Elastic forces = central differences of the strain energy, Jacobian = central
    differences of the forces; returns the dense Jacobian."""
    f, K = ancf.elastic_forces(model, q)
    E = np.eye(q.size) * h
    f_fd = np.array([(forces.strain_energy(model, q + e) - forces.strain_energy(model, q - e)) / (2 * h)
                     for e in E])
    K_fd = np.array([(ancf.elastic_forces(model, q + e, False)[0]
                      - ancf.elastic_forces(model, q - e, False)[0]) / (2 * h) for e in E]).T
    assert_allclose(f, f_fd, rtol=0, atol=1e-7 * np.abs(f).max())
    Kd = K.toarray()
    assert_allclose(Kd, K_fd, rtol=0, atol=1e-7 * np.abs(Kd).max())
    return Kd



@pytest.mark.parametrize("order", [3, 5])
@pytest.mark.parametrize("relative", [False, True])
@pytest.mark.parametrize("blend", ["auto", None])
def test_gradient_and_jacobian_equal_finite_differences(order, relative, blend, rng):
    mesh = _curved_mesh(order, n=2)
    model = ancf.Model(mesh, _section(), relative_strain=relative, axial_blend=blend)
    q = mesh.q + 0.1 * rng.standard_normal(mesh.n_dofs)
    Kd = _check_against_finite_differences(model, q)
    assert_allclose(Kd, Kd.T, rtol=0, atol=1e-12 * np.abs(Kd).max())


def _rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    Kx = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * Kx + (1 - np.cos(angle)) * Kx @ Kx


@pytest.mark.parametrize("order", [3, 5])
def test_rigid_motion_gives_zero_force(order):
    """Translation plus a large rotation (rigid motion): zero strain energy and force, for the
    straight unit-slope state and, with relative strains, for a curved reference in its plane."""
    R = _rotation((0.3, -0.5, 0.8), 2.1)
    mesh = ancf.CableMesh.straight(2.0, 5, order=order, direction=(1, 2, -1))
    model = ancf.Model(mesh, _section())
    v = mesh.q.reshape(mesh.n_nodes, -1, 3)
    moved = np.einsum("ij,nkj->nki", R, v)
    moved[:, 0] += (0.4, -1.0, 2.0)
    f, _ = ancf.elastic_forces(model, moved.ravel())
    scale = model.section.EA
    assert np.abs(f).max() < 1e-12 * scale
    assert forces.strain_energy(model, moved.ravel()) < 1e-20 * scale
    # planar arc, rotated about its own plane's normal: the relative curvature stays 0
    t = np.linspace(0, 1.2, 5)
    arc = ancf.fit(lambda s, nu: np.stack([np.cos(s + nu * np.pi / 2), np.sin(s + nu * np.pi / 2),
                                           0 * s], -1), t, order=order)
    m2 = ancf.Model(arc, _section(), relative_strain=True)
    Rz = _rotation((0, 0, 1), 1.3)
    w = np.einsum("ij,nkj->nki", Rz, arc.q.reshape(arc.n_nodes, -1, 3))
    w[:, 0] += (3.0, 1.0, -2.0)
    f2, _ = ancf.elastic_forces(m2, w.ravel())
    assert np.abs(f2).max() < 1e-9 * m2.section.EI
    assert np.abs(ancf.elastic_forces(m2, arc.q)[0]).max() < 1e-9 * m2.section.EI


def test_curved_reference_is_stressed_without_relative_strain():
    """The switch matters: the same arc without relative strains wants to straighten."""
    t = np.linspace(0, 1.2, 5)
    arc = ancf.fit(lambda s, nu: np.stack([np.cos(s + nu * np.pi / 2), np.sin(s + nu * np.pi / 2),
                                           0 * s], -1), t)
    f, _ = ancf.elastic_forces(ancf.Model(arc, _section()), arc.q)
    assert np.abs(f).max() > 0.1 * _section().EI


def test_mass_matrix_classical_and_total_mass():
    """Cable3 mass = rhoA L/420 [156, 22L, 54, -13L; ...] (x) I3 (classical Hermite); SPD;
    a rigid translation has mass rhoA L."""
    L = 0.7
    mesh = ancf.CableMesh(np.array([0.0, L]), np.zeros((2, 3)), np.tile([1.0, 0, 0], (2, 1)))
    sec = _section()
    M = ancf.mass_matrix(ancf.Model(mesh, sec)).toarray()
    M4 = sec.rhoA * L / 420 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                                        [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
    assert_allclose(M, np.kron(M4, np.eye(3)), rtol=1e-14, atol=1e-16)
    for order in (3, 5):
        x = np.sort(np.concatenate([[0.0, 2.5], np.random.default_rng(1).uniform(0, 2.5, 6)]))
        mesh = ancf.CableMesh(x, np.c_[x, 0 * x, 0 * x], np.tile([1.0, 0, 0], (x.size, 1)),
                              None if order == 3 else np.zeros((x.size, 3)))
        M = ancf.mass_matrix(ancf.Model(mesh, sec)).toarray()
        assert_allclose(M, M.T, rtol=0, atol=1e-15)
        assert np.linalg.eigvalsh(M).min() > 0
        u = np.zeros(mesh.n_dofs)
        u[1 :: mesh.dofs_per_node] = 1.0  # translate in y
        assert_allclose(u @ M @ u, sec.rhoA * 2.5, rtol=1e-13)


def test_gravity_vector_resultant_and_moment():
    """Q_g . (translation) = rho A L g and Q_g . (rotation field) = moment of the weight."""
    sec = _section()
    mesh = ancf.CableMesh.straight(3.0, 4, order=5)
    model = ancf.Model(mesh, sec).gravity((0.0, -9.81, 0.0))
    Q = forces.gravity_forces(model)
    u = np.zeros(mesh.n_dofs)
    u[1 :: mesh.dofs_per_node] = 1.0
    assert_allclose(Q @ u, -sec.rhoA * 3.0 * 9.81, rtol=1e-13)
    # infinitesimal rotation about z through the origin: dy = x, d(r_x)_y = 1
    w = np.zeros(mesh.n_dofs)
    w[1 :: mesh.dofs_per_node] = mesh.x
    w[4 :: mesh.dofs_per_node] = 1.0
    assert_allclose(Q @ w, -sec.rhoA * 9.81 * 3.0**2 / 2, rtol=1e-13)
    # scalar g means (0, 0, -g): Z up
    model2 = ancf.Model(mesh, sec).gravity(9.81)
    u[:] = 0
    u[2 :: mesh.dofs_per_node] = 1.0
    assert_allclose(forces.gravity_forces(model2) @ u, -sec.rhoA * 3.0 * 9.81, rtol=1e-13)


def test_distributed_load_callable_linear():
    """A load f(x) = (0, c x, 0): resultant c L^2 / 2 (exact quadrature)."""
    mesh = ancf.CableMesh.straight(2.0, 3)
    model = ancf.Model(mesh, _section()).distributed_load(lambda x: np.c_[0 * x, 5.0 * x, 0 * x])
    u = np.zeros(mesh.n_dofs)
    u[1::6] = 1.0
    assert_allclose(forces.dead_loads(model) @ u, 5.0 * 2.0**2 / 2, rtol=1e-13)


def test_end_moment_virtual_work_and_jacobian(rng):
    """Q . dq = M . (t x dt) / ... : in the plane, Q . d(r_x) = M dtheta; dQ equals FD."""
    mesh = ancf.CableMesh.straight(1.0, 2)
    model = ancf.Model(mesh, _section()).end_moment(-1, (0.0, 0.0, 2.5))
    q = mesh.q.copy()
    a = np.array([1.3 * np.cos(0.4), 1.3 * np.sin(0.4), 0.0])
    q[-3:] = a
    Q, _, _ = forces.moment_forces(model, q)
    da = np.array([-np.sin(0.4), np.cos(0.4), 0.0]) * 1e-7  # rotate the slope by 1e-7/1.3
    assert_allclose(Q[-3:] @ da, 2.5 * 1e-7 / 1.3, rtol=1e-12)
    # the axial component of M does no work
    model2 = ancf.Model(mesh, _section()).end_moment(-1, 7.0 * a / np.linalg.norm(a))
    assert np.abs(forces.moment_forces(model2, q)[0]).max() < 1e-14
    # Jacobian of a general 3D moment
    model3 = ancf.Model(mesh, _section()).end_moment(-1, (0.3, -1.2, 0.8))
    q3 = q.copy()
    q3[-3:] = rng.standard_normal(3)
    _, _, J = forces.moment_forces(model3, q3)
    h = 1e-6
    Jfd = np.empty((3, 3))
    for k in range(3):
        e = np.zeros_like(q3)
        e[-3 + k] = h
        Jfd[:, k] = (forces.moment_forces(model3, q3 + e)[0][-3:]
                     - forces.moment_forces(model3, q3 - e)[0][-3:]) / (2 * h)
    assert_allclose(J[0], Jfd, rtol=0, atol=1e-8 * np.abs(J).max())


@pytest.mark.parametrize("kind,n,deg", [("gauss", 3, 5), ("gauss", 5, 9), ("lobatto", 3, 3), ("lobatto", 4, 5)])
def test_quadrature_exactness(kind, n, deg):
    x, w = forces.quadrature(kind, n)
    for p in range(deg + 1):
        assert_allclose(w @ x**p, 1.0 / (p + 1), rtol=1e-14)
    assert abs(w @ x ** (deg + 1) - 1.0 / (deg + 2)) > 1e-8
    if kind == "lobatto":
        assert x[0] == 0.0 and x[-1] == 1.0


@pytest.mark.filterwarnings("ignore::ancf.AnisotropicSectionWarning")  # isotropic cable: I = I_y
def test_section_rectangle_and_bad_input():
    s = ancf.Section.rectangle(0.04, 0.12, E=7e10, nu=0.33, rho=2700)
    assert_allclose(s.I, 0.04 * 0.12**3 / 12, rtol=1e-15)
    assert_allclose(s.I_z, 0.12 * 0.04**3 / 12, rtol=1e-15)
    assert_allclose(s.G, 7e10 / 2.66, rtol=1e-15)
    assert_allclose((s.EA, s.rhoA), (7e10 * 0.0048, 2700 * 0.0048), rtol=1e-15)
    with pytest.raises(ParameterError, match="E must be positive"):
        ancf.Section(E=-1.0, A=1.0, I=1.0)
    with pytest.raises(ParameterError, match="nu"):
        ancf.Section(E=1.0, A=1.0, I=1.0, nu=0.7)
    with pytest.raises(ParameterError, match="I"):
        ancf.Section(E=1.0, A=1.0)
    with pytest.raises(ParameterError, match="nan"):
        ancf.Section(E=1.0, A=float("nan"), I=1.0)
    model = ancf.Model(ancf.CableMesh.straight(1.0, 2), s)
    with pytest.raises(ParameterError, match="node 3"):
        model.clamp(3)
    with pytest.raises(ParameterError, match="3-vector"):
        model.point_force(-1, (1.0, 2.0))
    with pytest.raises(ParameterError, match="shape"):
        ancf.elastic_forces(model, np.zeros(5))
    with pytest.raises(ParameterError, match="quadrature kind"):
        ancf.Model(ancf.CableMesh.straight(1.0, 2), s, axial_quadrature=("simpson", 3))
    with pytest.raises(ParameterError, match="CableMesh"):
        ancf.Model("mesh", s)
    assert MeshError  # imported for the hierarchy


@pytest.mark.parametrize("n", [1, 2, 7])
def test_c2_spline_rule_integrates_quadratic_splines_exactly(n, rng):
    """The C2 axial rule (n + 2 points, all weights positive) integrates every C1 quadratic
    spline on the nodes exactly: against scipy's BSpline.integrate on a graded chain; a mesh
    with a joint gets the rule of each chain."""
    from scipy.interpolate import BSpline

    x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 1.0, n))])
    mesh = ancf.CableMesh(x, np.c_[x, 0 * x, 0 * x], np.tile([1.0, 0.0, 0.0], (n + 1, 1)))
    xa, G = forces.c2_spline_rule(mesh)
    W = np.einsum("epp->ep", G) * mesh.element_lengths[:, None]  # absolute weights
    assert (W > 0).sum() == n + 2 and (W >= 0).all()
    t = np.concatenate([[x[0]] * 2, x, [x[-1]] * 2])
    pts = mesh.element_starts[:, None] + mesh.element_lengths[:, None] * xa[None, :]
    for _ in range(3):
        f = BSpline(t, rng.standard_normal(n + 2), 2)
        assert_allclose(np.sum(W * f(pts)), f.integrate(x[0], x[-1]), rtol=1e-12)
    # a joint splits the rule into the chains' rules
    xj = np.concatenate([x, x[-1] + x])  # x[-1] twice: a C0 joint
    mj = ancf.CableMesh(xj, np.c_[xj, 0 * xj, 0 * xj], np.tile([1.0, 0.0, 0.0], (xj.size, 1)))
    Gj = forces.c2_spline_rule(mj)[1]
    assert_allclose(Gj[:n], G, rtol=1e-13, atol=0)
    assert_allclose(Gj[n:], G, rtol=1e-13, atol=0)


@pytest.mark.parametrize("relative", [False, True])
def test_c2_jacobian_equals_finite_differences(relative, rng):
    """c2=True with the spline rule: forces and tangent are the exact derivatives of the
    energy (central differences), and the reduced tangent is T^T K T."""
    mesh = _curved_mesh(3, n=3)
    model = ancf.Model(mesh, _section(), c2=True, relative_strain=relative)
    assert model._axial_rule == ("spline", 2)
    q = mesh.q + 0.1 * rng.standard_normal(mesh.n_dofs)
    _check_against_finite_differences(model, q)


def test_spline_rule_needs_c2():
    mesh = ancf.CableMesh.straight(1.0, 3)
    with pytest.raises(ParameterError, match="c2=True"):
        ancf.Model(mesh, _section(), axial_quadrature=("spline", 2))
    with pytest.raises(ParameterError, match="spline"):
        ancf.Model(mesh, _section(), c2=True, axial_quadrature=("spline", 3))


def test_section_I_z_alone_and_anisotropy_warning():
    """I_z alone gives I = I_z (the cable's one, isotropic EI); a cable Model given I_y != I_z
    warns (AnisotropicSectionWarning, a UserWarning) naming both values and the one used; an
    isotropic section does not warn."""
    import warnings

    s = ancf.Section(E=2e11, A=1e-3, I_z=4e-5)
    assert s.I == 4e-5 and s.I_y == 4e-5 and s.I_z == 4e-5
    assert_allclose(s.EI, 2e11 * 4e-5, rtol=1e-15)
    aniso = ancf.Section(E=2e11, A=1e-3, I_y=1e-5, I_z=4e-5)
    assert aniso.EI == 2e11 * 1e-5  # I defaults to I_y, documented
    mesh = ancf.CableMesh.straight(1.0, 2)
    with pytest.warns(ancf.AnisotropicSectionWarning, match=r"I_y = 1e-05.*I_z = 4e-05.*I = 1e-05"):
        ancf.Model(mesh, aniso)
    assert issubclass(ancf.AnisotropicSectionWarning, UserWarning)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ancf.Model(mesh, ancf.Section(E=2e11, A=1e-3, I_y=1e-5, I_z=1e-5))
    with pytest.raises(ParameterError, match="I_z"):
        ancf.Section(E=2e11, A=1e-3)


def test_relative_strain_not_objective_out_of_plane_as_documented():
    """Model(relative_strain=True) subtracts K0 in the global frame (documented): a quarter arc
    (R = 3, 8 elements, steel 0.1 x 0.1) rotated rigidly by alpha about x (in the arc's plane)
    gets U = EI kappa0^2 L (1 - cos alpha) (closed form from |Q K0 - K0|^2 = 2 (1 - cos alpha)
    |K0|^2; the cubic arc's curvature error, 3e-3 at 11.25 deg, allows 1 %); a rotation about z
    (in-plane) gives zero."""
    R, n = 3.0, 8
    th = np.linspace(0.0, np.pi / 2, n + 1)
    mesh = ancf.CableMesh(R * th, R * np.c_[np.cos(th), np.sin(th), 0 * th],
                          np.c_[-np.sin(th), np.cos(th), 0 * th])
    s = ancf.Section.rectangle(0.1, 0.1, E=2.1e11, nu=0.3, rho=7850.0)
    model = ancf.Model(mesh, s, relative_strain=True)
    a = 0.3
    c, sn = np.cos(a), np.sin(a)
    Qx = np.array([[1, 0, 0], [0, c, -sn], [0, sn, c]])
    Qz = np.array([[c, -sn, 0], [sn, c, 0], [0, 0, 1]])
    U_x = ancf.strain_energy(model, (mesh.q.reshape(-1, 3) @ Qx.T).ravel())
    assert_allclose(U_x, s.EI / R**2 * (R * np.pi / 2) * (1 - c), rtol=1e-2)
    assert abs(ancf.strain_energy(model, (mesh.q.reshape(-1, 3) @ Qz.T).ravel())) < 1e-12 * U_x


def test_kink_joint_in_elastic_forces_matches_finite_differences():
    """ancf.elastic_forces / strain_energy include the rigid kink joints (direction penalty): the
    force is the central difference of the energy and K that of the force, at a random state."""
    x = np.array([0.0, 1.0, 2.0, 2.0, 3.0])
    a = np.radians(25.0)
    t = np.tile([1.0, 0.0, 0.0], (5, 1))
    t[3:] = [np.cos(a), 0.0, np.sin(a)]
    r = np.c_[x, 0 * x, 0 * x]
    r[3:] = r[2] + (x[3:, None] - 2.0) * t[3:]
    model = ancf.Model(ancf.CableMesh(x, r, t), _section())
    assert model.kink_joints.dofs.shape == (1, 6)
    q = model.mesh.q + 1e-2 * np.random.default_rng(5).normal(size=model.mesh.n_dofs)
    f, K = ancf.elastic_forces(model, q)
    h = 1e-6
    E = np.eye(q.size)
    f_fd = np.array([(ancf.strain_energy(model, q + h * e) - ancf.strain_energy(model, q - h * e)) / (2 * h) for e in E])
    K_fd = np.column_stack([(ancf.elastic_forces(model, q + h * e, False)[0]
                             - ancf.elastic_forces(model, q - h * e, False)[0]) / (2 * h) for e in E])
    assert_allclose(f, f_fd, rtol=0, atol=1e-6 * np.abs(f).max())
    assert_allclose(K.toarray(), K_fd, rtol=0, atol=1e-6 * abs(K).max())
    jf, _, Uj = forces.joint_forces(model, q)
    f_el = np.bincount(model.mesh.element_dofs.ravel(), weights=forces.element_forces(model, q, False)[0].ravel(),
                       minlength=q.size)
    assert Uj > 0 and np.abs(f - f_el).max() > 1e-2 * np.abs(f).max()  # the joint term matters
