"""Numba kernels of the fully parameterised ANCF beam (:mod:`ancf.beam`).

Kernels take arrays and scalars only and are wrapped by the validating functions and methods
of :mod:`ancf.beam` (``BeamMesh.evaluate``, ``beam_element_forces``, ``BeamSystem``).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ancf._config import JIT
from ancf._generated import beam3243 as _gb

_axial = nb.njit(**JIT)(_gb.beam3243_axial)
_MONO = np.array(_gb.MONOMIAL, dtype=np.int64)

#: Voigt component order [xx, yy, zz, yz, xz, xy] as index pairs (engineering shear strains)
_VI = np.array([0, 1, 2, 1, 0, 0], dtype=np.int64)
_VJ = np.array([0, 1, 2, 2, 2, 1], dtype=np.int64)


@nb.njit(**JIT)
def _locate(x0, xp):
    lo = 0
    hi = x0.size - 1
    while lo < hi:
        mid = (lo + hi + 1) >> 1
        if x0[mid] <= xp:
            lo = mid
        else:
            hi = mid - 1
    return lo


@nb.njit(**JIT)
def _beam_eval(x0, lens, coords, x, der, field, out):
    """``der``-th x-derivative of a nodal field at the parameters ``x`` (m,): ``field`` 0 the
    centreline ``r``, 1 the gradient field ``r_y``, 2 ``r_z``; ``coords`` (ne, 8, 3)."""
    mono = _MONO
    buf = np.empty(8)
    for p in range(x.size):
        e = _locate(x0, x[p])
        L = lens[e]
        _axial((x[p] - x0[e]) / L, L, der, buf)
        for c in range(3):
            s = 0.0
            for k in range(8):
                if mono[k] == field:
                    s += buf[k] * coords[e, k, c]
            out[p, c] = s


@nb.njit(**JIT)
def _point_gradients(lens, ref, xi, ys, zs, H, detJ):
    """Material gradients ``h_k = J0^-T g_k`` of the 8 shape functions at the points
    ``(xi[i], ys[j], zs[j])`` of every element, with ``g_k = (a_k' m_k, a_k dm_k/dy,
    a_k dm_k/dz)`` and ``J0 = sum_k e0_k g_k^T`` the reference Jacobian; ``H`` (ne, ni, nj,
    8, 3), ``detJ`` (ne, ni, nj). Raises ZeroDivisionError on a degenerate reference."""
    mono = _MONO
    a = np.empty(8)
    da = np.empty(8)
    g = np.empty((8, 3))
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    for e in range(lens.size):
        L = lens[e]
        for i in range(xi.size):
            _axial(xi[i], L, 0, a)
            _axial(xi[i], L, 1, da)
            for j in range(ys.size):
                y = ys[j]
                z = zs[j]
                for k in range(8):
                    m = 1.0
                    if mono[k] == 1:
                        m = y
                    elif mono[k] == 2:
                        m = z
                    g[k, 0] = da[k] * m
                    g[k, 1] = a[k] if mono[k] == 1 else 0.0
                    g[k, 2] = a[k] if mono[k] == 2 else 0.0
                for r in range(3):
                    for s in range(3):
                        v = 0.0
                        for k in range(8):
                            v += ref[e, k, r] * g[k, s]
                        J[r, s] = v
                det = (J[0, 0] * (J[1, 1] * J[2, 2] - J[1, 2] * J[2, 1])
                       - J[0, 1] * (J[1, 0] * J[2, 2] - J[1, 2] * J[2, 0])
                       + J[0, 2] * (J[1, 0] * J[2, 1] - J[1, 1] * J[2, 0]))
                if det <= 0.0:
                    raise ZeroDivisionError("degenerate reference Jacobian")
                Ji[0, 0] = (J[1, 1] * J[2, 2] - J[1, 2] * J[2, 1]) / det
                Ji[0, 1] = (J[0, 2] * J[2, 1] - J[0, 1] * J[2, 2]) / det
                Ji[0, 2] = (J[0, 1] * J[1, 2] - J[0, 2] * J[1, 1]) / det
                Ji[1, 0] = (J[1, 2] * J[2, 0] - J[1, 0] * J[2, 2]) / det
                Ji[1, 1] = (J[0, 0] * J[2, 2] - J[0, 2] * J[2, 0]) / det
                Ji[1, 2] = (J[0, 2] * J[1, 0] - J[0, 0] * J[1, 2]) / det
                Ji[2, 0] = (J[1, 0] * J[2, 1] - J[1, 1] * J[2, 0]) / det
                Ji[2, 1] = (J[0, 1] * J[2, 0] - J[0, 0] * J[2, 1]) / det
                Ji[2, 2] = (J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]) / det
                detJ[e, i, j] = det
                # h_k = J0^-T g_k: h_k[I] = sum_s Ji[s, I] g_k[s]
                for k in range(8):
                    for I in range(3):
                        v = 0.0
                        for s in range(3):
                            v += Ji[s, I] * g[k, s]
                        H[e, i, j, k, I] = v


@nb.njit(**JIT)
def _kinematics(c, h, F, E, B, G):
    """Deformation gradient ``F = sum_k e_k h_k^T``, Green-Lagrange strain ``E`` (6,) in
    Voigt order with engineering shears, ``B = dE/dq`` (6, 24) and the constant second
    derivatives ``G[c]`` (6, 8, 8) with ``d2E_c / de_ka de_lb = G[c, k, l] delta_ab``."""
    for a in range(3):
        for I in range(3):
            v = 0.0
            for k in range(8):
                v += c[k, a] * h[k, I]
            F[a, I] = v
    for comp in range(6):
        I = _VI[comp]
        J = _VJ[comp]
        v = 0.0
        for a in range(3):
            v += F[a, I] * F[a, J]
        if comp < 3:
            E[comp] = 0.5 * (v - 1.0)
            for k in range(8):
                for a in range(3):
                    B[comp, 3 * k + a] = F[a, I] * h[k, I]
                for l in range(8):
                    G[comp, k, l] = h[k, I] * h[l, I]
        else:
            E[comp] = v
            for k in range(8):
                for a in range(3):
                    B[comp, 3 * k + a] = F[a, I] * h[k, J] + F[a, J] * h[k, I]
                for l in range(8):
                    G[comp, k, l] = h[k, I] * h[l, J] + h[k, J] * h[l, I]


@nb.njit(**JIT)
def _add_diag(comp, mod, w, eps, B, G, jac, f, K):
    """Energy ``w mod eps^2 / 2`` of one strain component ``eps`` with gradient ``B[comp]``
    and Hessian ``G[comp]``: adds to ``f`` (24,) and ``K`` (24, 24); returns the energy."""
    s = w * mod * eps
    for i in range(24):
        f[i] += s * B[comp, i]
    if jac:
        wm = w * mod
        for i in range(24):
            bi = wm * B[comp, i]
            if bi != 0.0:
                for j in range(24):
                    K[i, j] += bi * B[comp, j]
        for k in range(8):
            for l in range(8):
                v = s * G[comp, k, l]
                if v != 0.0:
                    for a in range(3):
                        K[3 * k + a, 3 * l + a] += v
    return 0.5 * w * mod * eps * eps


@nb.njit(**JIT)
def _beam_elastic(coords, Hv, Wv, Hc, Wc, Hs, Ws, Wsz, Emod, Gmod, Dv, ks_y, ks_z, k_t, poisson_split,
                  jac, f_out, k_out, u_out):
    """St. Venant-Kirchhoff elastic forces of Beam3243 elements (see :mod:`ancf.beam`).

    ``coords`` (ne, 8, 3) nodal vectors; volume points ``Hv`` (ne, na, ns, 8, 3) with
    weights ``Wv`` (ne, na, ns); their centreline points ``Hc`` (ne, na, 8, 3), weights ``Wc``
    (ne, na) (``w L det J0 A``); transverse-shear points ``Hs`` (ne, nq, 8, 3), weights
    ``Ws`` (ne, nq) of ``gamma_xy`` and ``Wsz`` of ``gamma_xz``. ``Dv`` (3, 3) the Poisson part of the normal block. With ``poisson_split`` the
    normal strains carry ``E`` at the volume points and ``Dv`` on the centreline; otherwise
    the full isotropic normal block ``diag(E) + Dv`` at the volume points. Transverse shear
    ``k G`` at the centreline shear points, its deviation over the section ``k_t G`` at the
    volume points, section shear ``yz`` ``G`` at the volume points. Outputs ``f_out``
    (ne, 24), ``k_out`` (ne, 24, 24) when ``jac``, ``u_out`` (ne,)."""
    ne = coords.shape[0]
    na = Hv.shape[1]
    ns = Hv.shape[2]
    nq = Hs.shape[1]
    F = np.empty((3, 3))
    E = np.empty(6)
    B = np.empty((6, 24))
    G = np.empty((6, 8, 8))
    F0 = np.empty((3, 3))
    E0 = np.empty(6)
    B0 = np.empty((6, 24))
    G0 = np.empty((6, 8, 8))
    Bd = np.empty((6, 24))
    Gd = np.empty((6, 8, 8))
    f = np.empty(24)
    K = np.empty((24, 24))
    for e in range(ne):
        c = coords[e]
        for i in range(24):
            f[i] = 0.0
            if jac:
                for j in range(24):
                    K[i, j] = 0.0
        U = 0.0
        for i in range(na):
            _kinematics(c, Hc[e, i], F0, E0, B0, G0)
            w0 = Wc[e, i]
            if poisson_split:  # the Poisson coupling on the centreline only
                for p in range(3):
                    for r in range(3):
                        dv = Dv[p, r]
                        if dv == 0.0:
                            continue
                        s = w0 * dv * E0[r]
                        U += 0.5 * w0 * dv * E0[p] * E0[r]
                        for m in range(24):
                            f[m] += s * B0[p, m]
                        if jac:
                            for m in range(24):
                                bm = w0 * dv * B0[p, m]
                                if bm != 0.0:
                                    for n in range(24):
                                        K[m, n] += bm * B0[r, n]
                            for k in range(8):
                                for l in range(8):
                                    v = s * G0[p, k, l]
                                    if v != 0.0:
                                        for a in range(3):
                                            K[3 * k + a, 3 * l + a] += v
            for j in range(ns):
                _kinematics(c, Hv[e, i, j], F, E, B, G)
                w = Wv[e, i, j]
                if poisson_split:
                    for comp in range(3):
                        U += _add_diag(comp, Emod, w, E[comp], B, G, jac, f, K)
                else:
                    for p in range(3):
                        for r in range(3):
                            dd = Dv[p, r] + (Emod if p == r else 0.0)
                            s = w * dd * E[r]
                            U += 0.5 * w * dd * E[p] * E[r]
                            for m in range(24):
                                f[m] += s * B[p, m]
                            if jac:
                                for m in range(24):
                                    bm = w * dd * B[p, m]
                                    if bm != 0.0:
                                        for n in range(24):
                                            K[m, n] += bm * B[r, n]
                                for k in range(8):
                                    for l in range(8):
                                        v = s * G[p, k, l]
                                        if v != 0.0:
                                            for a in range(3):
                                                K[3 * k + a, 3 * l + a] += v
                U += _add_diag(3, Gmod, w, E[3], B, G, jac, f, K)
                # deviation of the transverse shear from its centreline value (torsion)
                for comp in (4, 5):
                    for m in range(24):
                        Bd[comp, m] = B[comp, m] - B0[comp, m]
                    for k in range(8):
                        for l in range(8):
                            Gd[comp, k, l] = G[comp, k, l] - G0[comp, k, l]
                    U += _add_diag(comp, k_t * Gmod, w, E[comp] - E0[comp], Bd, Gd, jac, f, K)
        for i in range(nq):
            _kinematics(c, Hs[e, i], F0, E0, B0, G0)
            U += _add_diag(4, ks_z * Gmod, Wsz[e, i], E0[4], B0, G0, jac, f, K)
            U += _add_diag(5, ks_y * Gmod, Ws[e, i], E0[5], B0, G0, jac, f, K)
        for i in range(24):
            f_out[e, i] = f[i]
            if jac:
                for j in range(24):
                    k_out[e, i, j] = K[i, j]
        u_out[e] = U


@nb.njit(**JIT)
def _section_moments(q, mdofs, moments, alpha, beta, lam, jac, f_out, k_out):
    """Moments on the cross-section vectors ``e2 = q[mdofs[m, :3]]``, ``e3 = q[mdofs[m, 3:]]``
    as residual forces ``f = -lam (Q2, Q3)`` with ``Q2 = M x e2 - beta (M . e1) e3``,
    ``Q3 = M x e3 + alpha (M . e1) e2``, ``e1 = e2 x e3``, and, when ``jac``, ``k = df/de``
    (6, 6) (``ancf.beam.BeamSystem``; ``alpha = I_z / I_p``, ``beta = I_y / I_p``)."""
    e2 = np.empty(3)
    e3 = np.empty(3)
    M = np.empty(3)
    for m in range(mdofs.shape[0]):
        for c in range(3):
            e2[c] = q[mdofs[m, c]]
            e3[c] = q[mdofs[m, 3 + c]]
            M[c] = moments[m, c]
        e1 = np.cross(e2, e3)
        me1 = M[0] * e1[0] + M[1] * e1[1] + M[2] * e1[2]
        Q2 = np.cross(M, e2) - beta * me1 * e3
        Q3 = np.cross(M, e3) + alpha * me1 * e2
        for c in range(3):
            f_out[m, c] = -lam * Q2[c]
            f_out[m, 3 + c] = -lam * Q3[c]
        if jac:
            a = np.cross(e3, M)  # d(M . e1)/de2
            b = np.cross(M, e2)  # d(M . e1)/de3
            for i in range(3):
                for j in range(3):
                    mx = 0.0  # [M]x[i, j]
                    if i == 0 and j == 1:
                        mx = -M[2]
                    elif i == 0 and j == 2:
                        mx = M[1]
                    elif i == 1 and j == 0:
                        mx = M[2]
                    elif i == 1 and j == 2:
                        mx = -M[0]
                    elif i == 2 and j == 0:
                        mx = -M[1]
                    elif i == 2 and j == 1:
                        mx = M[0]
                    eye = 1.0 if i == j else 0.0
                    k_out[m, i, j] = -lam * (mx - beta * e3[i] * a[j])
                    k_out[m, i, 3 + j] = -lam * (-beta * e3[i] * b[j] - beta * me1 * eye)
                    k_out[m, 3 + i, j] = -lam * (alpha * e2[i] * a[j] + alpha * me1 * eye)
                    k_out[m, 3 + i, 3 + j] = -lam * (mx + alpha * e2[i] * b[j])


@nb.njit(**JIT)
def _banded_matvec(ab, kl, ku, x, out):
    """``out = A x`` for ``A`` in LAPACK ``gbtrf`` storage (see ``ancf._kernels._reduce_banded``)."""
    n = x.size
    off = kl + ku
    for i in range(n):
        out[i] = 0.0
    for j in range(n):
        xj = x[j]
        lo = max(0, j - ku)
        hi = min(n, j + kl + 1)
        for i in range(lo, hi):
            out[i] += ab[off + i - j, j] * xj
