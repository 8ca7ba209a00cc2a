"""Elastic forces, exact tangent stiffness, mass and load vectors of ANCF cables.

Elastic-line cable (Gerstmayr & Irschik 2008, J. Sound Vib. 318:461-487), per unit
reference length ``x``:

.. math::

    \\varepsilon = |r'| - 1, \\qquad K = \\frac{r' \\times r''}{|r'|^2}, \\qquad
    U = \\frac12 \\int EA (\\varepsilon - \\varepsilon_0)^2 + EI |K - K_0|^2 \\, dx .

A constant end moment gives the exact circle ``K = M / EI`` with ``N = 0`` (exact here).
The generalised elastic force is ``f = dU/dq``; the tangent stiffness ``d2U/dq2`` is exact and
analytic (gradient and Hessian of both densities in ``a = r'``, ``b = r''``):

- axial: ``dU/da = N t``, ``d2U/da2 = EA t t^T + N (I - t t^T) / |a|``, ``t = a / |a|``,
  ``N = EA (eps - eps0)``;
- bending, with ``s = a.a``, ``c = a x b``, ``d = K - K0``: ``J_a = dK/da = -[b]x / s - 2 c a^T
  / s^2``, ``J_b = dK/db = [a]x / s``; ``dU/da = EI J_a^T d``, ``dU/db = EI J_b^T d``; the
  Hessian adds to ``EI J^T J`` the curvature terms ``EI sum_j d_j d2K_j``.

**Membrane locking.** Integrating ``eps`` with the same (or a higher) rule as ``K`` makes thin
cables too stiff: the discrete inextensibility constraints outnumber the axial freedom, and the
error grows with the slenderness ``EA L^2 / EI`` (Exudyn's default cable, 5 Gauss points for
``eps``: 2.7e-3, 8.1e-3 and 4.0e-2 tip error at EA/EI = 1e4, 1e6, 1e8, Exudyn 1.13.6). The remedy
used by default for Cable3 is a **slenderness-blended axial rule**:

.. math::

    U_a = \\frac{EA}{2} L_e \\Big[(1 - \\theta_e) \\sum_{p \\in \\text{Lobatto-3}} w_p d_p^2
          + \\theta_e \\sum_{p \\in \\text{Gauss-5}} w_p d_p^2\\Big], \\qquad
    \\theta_e = \\frac{1}{1 + c\\, EA L_e^2 / EI},

``d_p = eps(x_p) - eps0(x_p)``, ``c = ancf._config.MECH.axial_blend`` (0.3). The 3-point
Lobatto rule samples ``eps`` at the nodes and element midpoints only: ``2 n + 1`` samples for the
``2 n + 1`` axial freedoms of a clamped ``n``-element cable, so the constraints never outnumber
the freedom (no locking) and the axial stiffness keeps full rank (no hourglass mode, unlike
2-point Gauss, or Exudyn's 3 Lobatto / 2 Gauss option, whose 2-point bending rule under-integrates
curvature). The full 5-point Gauss share ``theta_e`` vanishes for slender elements (at most
``EI / (c L_e^2)`` of axial stiffness, a bending-scale quantity, so no locking for any EA) and
takes over for stocky ones (``L_e`` below about the section depth), where full integration is
more accurate (h^5 instead of h^4 for the tip of a gravity-loaded cantilever). Measured at 4
elements, PL^2/EI = 5, tip error / L: 1.6e-4 for EA/EI = 1e2 ... 1e10 (constant); Exudyn's
default 2.7e-3, 8.1e-3, 4.0e-2 at 1e4, 1e6, 1e8. Cable5 uses 4-point Gauss for ``eps`` (its
``3 n + 2`` axial freedoms; 4-point Lobatto would leave one hourglass mode): 4-element error
3e-7 ... 9.5e-7 over the same range. A C2-constrained Cable3 (``c2=True``) has only ``n + 2``
axial freedoms per pinned chain (``u'`` is a C1 quadratic spline), so it samples ``eps`` at
``n + 2`` points (:func:`c2_spline_rule`: element midpoints, 2-point Radau in the end
elements, weights exact on the quadratic splines, no blend). The points are unisolvent for
the quadratic splines, so the axial stiffness has no zero-energy mode (the earlier nodal rule,
``n + 1`` samples, had one: axial eigenvalue 0 unblended, and the flexible pendulum of Berzeri
& Shabana 2000 showed ``|r'|`` oscillating between 0.1 and 3.8), and the constraints never outnumber the
freedoms, so no locking: 4-element error 5.2e-4, constant for EA/EI = 1e2 ... 1e10 (3 Gauss
or Lobatto samples per element lock C2: 3.4e-3 at EA/EI = 1e4, 2.9e-2 at 1e8). Sampling the
chain ends matters for a free end: with 2-point Gauss in the end elements the pendulum's tip
strain spikes to 2.3; with the Greville points (ends and midpoints) the end weight is small
(0.12 of an interior one) and the last element wiggles; assumed-strain projections onto the
quadratic splines (local quasi-interpolant or L2) are locking-free too but leave the strain
outside that space free, and the pendulum's ``|r'|`` oscillated (0.005 ... 1.86). A blend can
be asked for (``Model(c2=True, axial_blend=0.1)``: case-1 error at 32 elements 5.3e-8 instead
of 2.5e-7, but the slender-limit 4-element error 4.2e-4 is then 1.4 times the stocky one).
Any rule can be chosen per model
(``Model(axial_quadrature=..., axial_blend=...)``).

All element quantities come from numba kernels (:mod:`ancf._kernels`) over all elements at
once. The functions here work in the full coordinates ``q`` (scipy sparse matrices) and take a
Model or its :class:`ancf.System`, whose cached reference strains, loads and element data they
use; the solvers assemble in the reduced coordinates ``d`` (``q = q_p + T d``) through
:meth:`ancf.System.evaluate`.
"""

from __future__ import annotations

import functools
import itertools

import numpy as np
import scipy.sparse as sps
from numpy.typing import ArrayLike, NDArray

from ancf import _kernels
from ancf.errors import ParameterError
from ancf.errors import plain as _plain

__all__ = [
    "c2_spline_rule",
    "elastic_forces",
    "element_forces",
    "external_forces",
    "gravity_forces",
    "mass_matrix",
    "quadrature",
    "strain_energy",
    "strains",
]


def quadrature(kind: str, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Quadrature points and weights on ``[0, 1]``.

    Parameters
    ----------
    kind : {"gauss", "lobatto"}
        Gauss-Legendre (exact to degree ``2n - 1``) or Gauss-Lobatto (end points included,
        exact to degree ``2n - 3``).
    n : int
        Number of points (Gauss >= 1, Lobatto >= 2).

    Returns
    -------
    x, w : (n,) float
    """
    if kind not in ("gauss", "lobatto", "assumed"):
        raise ParameterError(f"quadrature kind must be 'gauss' or 'lobatto', got {_plain(kind)!r}")
    if int(n) != n or n < (1 if kind == "gauss" else 2) or n > 20:
        raise ParameterError(f"number of {kind} points must be an integer in range, got {_plain(n)!r}")
    x, w = _rule(kind if kind != "assumed" else "lobatto", int(n))
    return x.copy(), w.copy()


@functools.lru_cache(maxsize=64)
def _rule(kind: str, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if kind == "gauss":
        x, w = np.polynomial.legendre.leggauss(n)
    else:
        P = np.polynomial.legendre.Legendre.basis(n - 1)
        inner = np.sort(P.deriv().roots().real) if n > 2 else np.zeros(0)
        x = np.concatenate([[-1.0], inner, [1.0]])
        w = 2.0 / (n * (n - 1) * P(x) ** 2)
    return (x + 1.0) / 2.0, w / 2.0


def strain_gram(kind: str, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Sample points and Gram matrix ``G`` of an axial-strain rule on ``[0, 1]``.

    ``U_a = 1/2 EA L sum_pq G_pq d_p d_q`` with ``d_p`` the strain at the samples. For
    ``"gauss"`` and ``"lobatto"`` ``G = diag(w)`` (plain quadrature); for ``"assumed"`` the
    strain is replaced by its Lagrange interpolant through the ``n`` Lobatto points (nodes and
    interior points) and ``G_pq = int_0^1 l_p l_q dxi`` exactly (assumed-strain field).
    """
    if kind == "assumed":
        x, _ = quadrature("lobatto", n)
        xg, wg = quadrature("gauss", n + 1)
        V = np.vander(x, n, increasing=True)
        C = np.linalg.inv(V)  # columns: monomial coefficients of each Lagrange basis
        Lg = np.vander(xg, n, increasing=True) @ C  # (m, n) l_p(xg)
        return x, (Lg * wg[:, None]).T @ Lg
    x, w = quadrature(kind, n)
    return x, np.diag(w)


#: local coordinates of the C2 spline rule (:func:`c2_spline_rule`): end node, 2-point Radau
#: point of an end element, midpoint
_SPLINE_POINTS = np.array([0.0, 1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0])


def c2_spline_rule(mesh) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axial-strain rule of a C2-constrained cubic cable: ``n + 2`` points per chain, exact on
    the C1 quadratic splines.

    A chain of ``n`` elements kept C2 (``q = B d``; chains end at joints and at the mesh's
    recorded C1 nodes, :attr:`ancf.CableMesh.c1_nodes`) has axial displacements in the
    C2 cubic splines, so ``u'`` lies in the space ``S2`` of C1 quadratic splines (simple knots
    at the nodes, triple end knots; ``n + 2`` functions), and a pinned or clamped chain has
    ``n + 2`` axial freedoms. The rule samples ``eps`` at ``n + 2`` points: the midpoint of
    every interior element and the 2-point Radau points of the end elements (the chain end
    and the point at a third of the element from the other end; ``n = 1``: 3-point Lobatto).
    The points satisfy the Schoenberg-Whitney condition for ``S2`` (every ``u'`` in ``S2``
    that vanishes at all of them is zero), so the sampled axial stiffness is definite on the
    axial freedoms: no hourglass mode. The weights are the unique ones that integrate every
    function of ``S2`` exactly (``sum_p w_p N_j(x_p) = int N_j dx``). As many samples as
    axial freedoms: the discrete inextensibility constraints never outnumber them, so no
    membrane locking (the argument of the 3-point Lobatto rule of Cable3, whose ``2 n + 1``
    samples match its C0-quadratic ``u'``). Sampling the chain ends keeps a free end's
    strain under control.

    Returns
    -------
    x : (5,) float
        Local sample coordinates ``[0, 1/3, 1/2, 2/3, 1]`` shared by all elements.
    G : (ne, 5, 5) float
        Diagonal per-element Gram matrices: ``w_p / L_e`` at the points an element uses,
        zero elsewhere (``U_a = 1/2 EA L_e sum_p G_pp d_p^2``).

    Raises
    ------
    ParameterError
        If a weight is not positive (an extremely graded chain); choose ``axial_quadrature``
        explicitly then.
    """
    from scipy.interpolate import BSpline
    from scipy.sparse.linalg import spsolve

    x = mesh.x
    en = mesh.element_nodes
    ne = mesh.n_elements
    G = np.zeros((ne, _SPLINE_POINTS.size, _SPLINE_POINTS.size))
    xg, wg = quadrature("gauss", 3)
    # chains [a, b) of nodes: split at joints, and at recorded C1 nodes (u' has a C0 break
    # there, one more freedom; the node ends one chain and starts the next, sampled by both)
    bounds = np.concatenate([[0], np.asarray(mesh.joints, dtype=np.int64) + 1, [mesh.n_nodes]])
    chains = []
    for a, b in itertools.pairwise(bounds):
        cuts = [int(c) for c in mesh.c1_nodes if a < c < b - 1]
        starts = [a] + cuts
        ends = [c + 1 for c in cuts] + [b]
        chains += list(zip(starts, ends))
    for a, b in chains:  # setup only
        ce = np.flatnonzero((en[:, 0] >= a) & (en[:, 1] < b))
        n = ce.size
        if n == 0:
            continue
        knots = x[a:b]
        h = np.diff(knots)
        t = np.concatenate([[knots[0]] * 2, knots, [knots[-1]] * 2])
        use = np.zeros((n, _SPLINE_POINTS.size), dtype=bool)
        if n == 1:
            use[0, [0, 2, 4]] = True
        else:
            use[:, 2] = True
            use[0] = [True, False, False, True, False]
            use[-1] = [False, True, False, False, True]
        xs = (knots[:-1, None] + h[:, None] * _SPLINE_POINTS[None, :])[use]
        V = BSpline.design_matrix(xs, t, 2).tocsc()  # (n + 2, n + 2), 3 per row
        xq = (knots[:-1, None] + h[:, None] * xg[None, :]).ravel()
        wq = (h[:, None] * wg[None, :]).ravel()
        exact = BSpline.design_matrix(xq, t, 2).T @ wq  # int N_j dx
        w = np.atleast_1d(spsolve(V.T.tocsc(), exact))
        if not np.all(w > 0):
            raise ParameterError(
                f"the C2 axial rule has a non-positive weight {w.min():.3g} on the chain of nodes "
                f"{a}..{b - 1} (element lengths {h.min():.3g}..{h.max():.3g}); give axial_quadrature"
            )
        Wd = np.zeros((n, _SPLINE_POINTS.size))
        Wd[use] = w
        idx = np.arange(_SPLINE_POINTS.size)
        G[ce[:, None], idx[None, :], idx[None, :]] = Wd / h[:, None]
    return _SPLINE_POINTS.copy(), G


def _system(model):
    from ancf.system import as_system

    return as_system(model)


def _coords_of(edofs, q: NDArray[np.float64]) -> NDArray[np.float64]:
    return q[edofs].reshape(edofs.shape[0], edofs.shape[1] // 3, 3)


def _full(name: str, q, n: int) -> NDArray[np.float64]:
    """``q`` as a finite float64 vector of ``n`` coordinates (the package's type rule; NaN
    and infinities refused naming the index)."""
    from ancf._validate import check_state

    return check_state(name, q, n)


def _strains_of(model, edofs, q):
    c = _coords_of(edofs, q)
    xa = model.axial_points
    xb, _ = model.bending_quadrature
    eps = np.empty((c.shape[0], xa.size))
    kap = np.empty((c.shape[0], xb.size, 3))
    _kernels._cable_strains(c, model.mesh.element_lengths, model.mesh.element.kernel, xa, xb, eps, kap)
    return eps, kap


def strains(model, q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axial strain at the axial quadrature points and curvature vectors at the bending ones.

    Parameters
    ----------
    model : Model or System
    q : (n_dofs,) float

    Returns
    -------
    eps : (ne, na) float
        ``|r'| - 1``.
    K : (ne, nb, 3) float
        ``(r' x r'') / |r'|^2`` per unit reference length.
    """
    sys_ = _system(model)
    return _strains_of(sys_.model, sys_.edofs, _full("q", q, sys_.mesh.n_dofs))


def element_forces(model, q: ArrayLike, jacobian: bool = True):
    """Element elastic forces, tangent stiffness and strain energy for all elements.

    Parameters
    ----------
    model : Model or System
    q : (n_dofs,) float
        Nodal coordinates.
    jacobian : bool
        Also compute the element stiffness matrices.

    Returns
    -------
    f_e : (ne, nd) float
        ``dU_e / dq_e`` in element dof order (``model.mesh.element_dofs``).
    k_e : (ne, nd, nd) float or None
        ``d2U_e / dq_e2`` (symmetric).
    u_e : (ne,) float
        Strain energy of each element.
    """
    sys_ = _system(model)
    from ancf.beam import BeamSystem, beam_element_forces

    if isinstance(sys_, BeamSystem):  # a fully parameterised beam
        return beam_element_forces(sys_, q, jacobian)
    c = _coords_of(sys_.edofs, _full("q", q, sys_.mesh.n_dofs))
    ne, nf, _ = c.shape
    nd = 3 * nf
    e = sys_.elastic
    f = np.empty((ne, nd))
    k = np.empty((ne, nd, nd)) if jacobian else np.empty((1, 1, 1))
    u = np.empty(ne)
    gram = None if e.diagonal else True  # None prunes the general-Gram branch
    _kernels._cable_elastic(c, sys_.lens, e.kernel, e.lorders, e.tables, e.xa, e.Ga, gram, e.xb,
                            e.wb, e.EA, e.EI, e.eps0, e.kap0, jacobian, f, k, u)
    return f, (k if jacobian else None), u


def _assemble_sparse(n: int, dofs: NDArray[np.int64], k_e) -> sps.csr_matrix:
    """``sum_e`` of element matrices ``k_e`` (m, k, k) on the dofs ``dofs`` (m, k)."""
    nd = dofs.shape[1]
    rows = np.repeat(dofs, nd, axis=1).ravel()
    cols = np.tile(dofs, (1, nd)).ravel()
    return sps.csr_matrix((np.asarray(k_e).ravel(), (rows, cols)), shape=(n, n))


def elastic_forces(model, q: ArrayLike, jacobian: bool = True):
    """Global elastic force vector ``f = dU/dq`` and tangent stiffness ``K = d2U/dq2``
    (elements and rigid kink joints).

    Parameters
    ----------
    model : Model or System
    q : (n_dofs,) float

    Returns
    -------
    f : (n_dofs,) float
    K : scipy.sparse.csr_matrix (n_dofs, n_dofs) or None
    """
    sys_ = _system(model)
    f_e, k_e, _ = element_forces(sys_, q, jacobian)
    ed = sys_.edofs
    n = sys_.mesh.n_dofs
    f = np.bincount(ed.ravel(), weights=f_e.ravel(), minlength=n)
    K = _assemble_sparse(n, ed, k_e) if jacobian else None
    jf, jk, _ = joint_forces(sys_, q, jacobian)
    jd = sys_.joints.dofs
    if jd.shape[0]:
        f += np.bincount(jd.ravel(), weights=jf.ravel(), minlength=n)
        if jacobian:
            K = K + _assemble_sparse(n, jd, jk)
    return f, K


def joint_forces(model, q: ArrayLike, jacobian: bool = True):
    """Forces, stiffness and energy of the rigid kink joints (see ``ancf.Model``, ``joints``).

    Returns
    -------
    f_j : (m, 6) float
        ``dU_j / d[a, b]`` on the two slopes of each kink joint (dofs
        ``model.kink_joints.dofs``).
    k_j : (m, 6, 6) float or None
    U : float
        ``sum_j k_j / 2 |w_j - R0_j u_j|^2``.
    """
    sys_ = _system(model)
    q = np.ascontiguousarray(_full("q", q, sys_.mesh.n_dofs))
    j = sys_.joints
    f = np.empty((len(j), 6))
    k = np.empty((len(j), 6, 6))
    U = _kernels._kink_joints(q, j.dofs, j.rotations, j.stiffness, jacobian, f, k) if len(j) else 0.0
    return f, (k if jacobian else None), float(U)


def strain_energy(model, q: ArrayLike) -> float:
    """Elastic strain energy ``U(q)`` [J] (elements and rigid kink joints)."""
    _, _, u = element_forces(model, q, jacobian=False)
    return float(u.sum()) + joint_forces(model, q, False)[2]


def mass_matrix(model) -> sps.csr_matrix:
    """Consistent mass matrix ``rho A sum_e int N^T N dx`` (exact), sparse ``(n_dofs, n_dofs)``.

    Uses ``element.mass_integrals`` at unit length scaled by ``L^(1 + k_i + k_j)`` (``k`` the
    length order of each nodal vector, ``Element.length_orders``), exact for shape functions
    that scale so.
    """
    sys_ = _system(model)
    return _assemble_sparse(sys_.mesh.n_dofs, sys_.edofs, sys_.element_mass())


def _line_load_vector(mesh, f_of_x) -> NDArray[np.float64]:
    """Consistent nodal load ``sum_e int N^T f(x) dx`` of a load per length ``f``."""
    L = mesh.element_lengths
    xg, wg = quadrature("gauss", 8)
    nf = mesh.element.n_functions()
    N1 = mesh.element.shape_functions(xg, 1.0)  # (m, nf) at unit length
    k = mesh.element.function_length_orders()
    x = mesh.element_starts[:, None] + L[:, None] * xg[None, :]  # (ne, m)
    if callable(f_of_x):
        fv = np.asarray(f_of_x(x.ravel()), dtype=float)
        if fv.shape != (x.size, 3) or not np.isfinite(fv).all():
            raise ParameterError(f"a distributed load f(x) must return finite (m, 3), got {fv.shape}")
        fv = fv.reshape(x.shape + (3,))
    else:
        fv = np.broadcast_to(np.asarray(f_of_x, dtype=float), x.shape + (3,))
    # N_i(xi; L) = L^k_i N_i(xi; 1)
    Fe = np.einsum("m,mi,emc->eic", wg, N1, fv) * (L[:, None] ** (1.0 + k[None, :]))[:, :, None]
    Fe = Fe.reshape(L.size, 3 * nf)
    return np.bincount(mesh.element_dofs.ravel(), weights=Fe.ravel(), minlength=mesh.n_dofs)


def gravity_forces(model) -> NDArray[np.float64]:
    """Generalised gravity force ``rho A int N^T g dx`` (exact), ``(n_dofs,)``."""
    m = _system(model).model
    return _line_load_vector(m.mesh, m.section.rhoA * m.gravity_acceleration)


def _dead_loads(model) -> NDArray[np.float64]:
    mesh = model.mesh
    F = np.zeros(mesh.n_dofs)
    pos = 3 * mesh.element.vector_index("r")
    for i, Fv in model.point_forces:
        F[i * mesh.dofs_per_node + pos : i * mesh.dofs_per_node + pos + 3] += Fv
    g = model.gravity_acceleration
    if np.any(g != 0) and model.section.rhoA > 0:
        F += _line_load_vector(mesh, model.section.rhoA * g)
    for f in model.distributed_loads:
        F += _line_load_vector(mesh, f)
    return F


def dead_loads(model) -> NDArray[np.float64]:
    """Sum of the configuration-independent loads: point forces, gravity, distributed,
    ``(n_dofs,)``."""
    return _system(model).dead.F.copy()


def moment_forces(model, q: ArrayLike, jacobian: bool = True):
    """End-moment generalised forces ``Q = (M x r_x) / |r_x|^2`` on the slope dofs.

    Returns
    -------
    Q : (n_dofs,) float
    dofs : (m, 3) int
        Slope dofs of each loaded node.
    dQ : (m, 3, 3) float or None
        ``dQ / dr_x = [M]x / s - 2 (M x r_x) r_x^T / s^2`` with ``s = |r_x|^2``.
    """
    sys_ = _system(model)
    q = np.ascontiguousarray(_full("q", q, sys_.mesh.n_dofs))
    m = sys_.moments
    f = np.empty((len(m), 3))
    k = np.empty((len(m), 3, 3))
    _kernels._end_moments(q, m.dofs, m.moments, 1.0, jacobian, f, k)  # f = -Q, k = -dQ
    Q = np.zeros(sys_.mesh.n_dofs)
    np.add.at(Q, m.dofs.ravel(), -f.ravel())
    return Q, m.dofs.copy(), (-k if jacobian else None)


def external_forces(model, q: ArrayLike) -> NDArray[np.float64]:
    """All applied generalised forces at ``q`` (dead loads plus end moments), ``(n_dofs,)``."""
    F = dead_loads(model)
    if len(_system(model).moments):
        F += moment_forces(model, q, jacobian=False)[0]
    return F
