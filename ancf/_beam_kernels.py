"""Numba kernels of the fully parameterised ANCF beam (:mod:`ancf.beam`).

Kernels take arrays and scalars only and are wrapped by the validating functions and methods
of :mod:`ancf.beam` (``BeamMesh.evaluate``, ``beam_element_forces``, ``BeamSystem``).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ancf._config import JIT, JIT_INNER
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
            # np.int64: run-time integers (a literal argument compiles one copy of the callee
            # per value; so for _add_diag below)
            _axial(xi[i], L, np.int64(0), a)
            _axial(xi[i], L, np.int64(1), da)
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


@nb.njit(**JIT_INNER)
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


@nb.njit(**JIT_INNER)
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


@nb.njit(**JIT_INNER)
def _add_normal(Dv, mod, w, E, B, G, jac, f, K):
    """Energy ``w/2 sum_pr (Dv_pr + mod delta_pr) E_p E_r`` of the three normal strains
    ``E[:3]`` (gradients ``B[:3]``, Hessians ``G[:3]``): adds to ``f`` (24,) and ``K``
    (24, 24); returns the energy (:func:`_add_diag` for the coupled block)."""
    U = 0.0
    for p in range(3):
        for r in range(3):
            dd = Dv[p, r] + (mod if p == r else 0.0)
            if dd == 0.0:
                continue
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
    return U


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
                U += _add_normal(Dv, 0.0, w0, E0, B0, G0, jac, f, K)
            for j in range(ns):
                _kinematics(c, Hv[e, i, j], F, E, B, G)
                w = Wv[e, i, j]
                if poisson_split:
                    for comp in range(3):
                        U += _add_diag(comp, Emod, w, E[comp], B, G, jac, f, K)
                else:
                    U += _add_normal(Dv, Emod, w, E, B, G, jac, f, K)
                U += _add_diag(np.int64(3), Gmod, w, E[3], B, G, jac, f, K)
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
            U += _add_diag(np.int64(4), ks_z * Gmod, Wsz[e, i], E0[4], B0, G0, jac, f, K)
            U += _add_diag(np.int64(5), ks_y * Gmod, Ws[e, i], E0[5], B0, G0, jac, f, K)
        for i in range(24):
            f_out[e, i] = f[i]
            if jac:
                for j in range(24):
                    k_out[e, i, j] = K[i, j]
        u_out[e] = U


@nb.njit(**JIT_INNER)
def _cross(u, v, out):
    """``out = u x v`` (3,) (np.cross would allocate and link numba's shape-error code)."""
    out[0] = u[1] * v[2] - u[2] * v[1]
    out[1] = u[2] * v[0] - u[0] * v[2]
    out[2] = u[0] * v[1] - u[1] * v[0]


@nb.njit(**JIT)
def _section_moments(q, mdofs, moments, alpha, beta, lam, jac, f_out, k_out):
    """Moments on the cross-section vectors ``e2 = q[mdofs[m, :3]]``, ``e3 = q[mdofs[m, 3:]]``
    as residual forces ``f = -lam (Q2, Q3)`` with ``Q2 = M x e2 - beta (M . e1) e3``,
    ``Q3 = M x e3 + alpha (M . e1) e2``, ``e1 = e2 x e3``, and, when ``jac``, ``k = df/de``
    (6, 6) (``ancf.beam.BeamSystem``; ``alpha = I_z / I_p``, ``beta = I_y / I_p``)."""
    e2 = np.empty(3)
    e3 = np.empty(3)
    M = np.empty(3)
    e1 = np.empty(3)
    me2 = np.empty(3)  # M x e2, also d(M . e1)/de3
    me3 = np.empty(3)  # M x e3
    a = np.empty(3)  # e3 x M = d(M . e1)/de2
    for m in range(mdofs.shape[0]):
        for c in range(3):
            e2[c] = q[mdofs[m, c]]
            e3[c] = q[mdofs[m, 3 + c]]
            M[c] = moments[m, c]
        _cross(e2, e3, e1)
        _cross(M, e2, me2)
        _cross(M, e3, me3)
        me1 = M[0] * e1[0] + M[1] * e1[1] + M[2] * e1[2]
        for c in range(3):
            f_out[m, c] = -lam * (me2[c] - beta * me1 * e3[c])
            f_out[m, 3 + c] = -lam * (me3[c] + alpha * me1 * e2[c])
        if jac:
            _cross(e3, M, a)
            b = me2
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


# ---------------------------------------------------------------------- structural beam
#: input vectors of the structural strains at a point: 0 r_x, 1 r_l (linear interpolation of
#: the nodal slopes), 2 d2 = r_y, 3 d3 = r_z, 4 d2', 5 d3', 6 b = r_x - r_l, 7 b'
_N_IN = 8


@nb.njit(**JIT_INNER)
def _term(X, typ, u, v, w, gp):
    """Value ``P`` of one strain term, ``X_u . X_v`` (``typ`` 0) or ``X_u . (X_v x X_w)``
    (1), and its gradients with respect to ``X_u``, ``X_v``, ``X_w`` in ``gp`` (3, 3)."""
    if typ == 0:
        s = 0.0
        for a in range(3):
            s += X[u, a] * X[v, a]
            gp[0, a] = X[v, a]
            gp[1, a] = X[u, a]
            gp[2, a] = 0.0
        return s
    gp[0, 0] = X[v, 1] * X[w, 2] - X[v, 2] * X[w, 1]
    gp[0, 1] = X[v, 2] * X[w, 0] - X[v, 0] * X[w, 2]
    gp[0, 2] = X[v, 0] * X[w, 1] - X[v, 1] * X[w, 0]
    gp[1, 0] = X[w, 1] * X[u, 2] - X[w, 2] * X[u, 1]
    gp[1, 1] = X[w, 2] * X[u, 0] - X[w, 0] * X[u, 2]
    gp[1, 2] = X[w, 0] * X[u, 1] - X[w, 1] * X[u, 0]
    gp[2, 0] = X[u, 1] * X[v, 2] - X[u, 2] * X[v, 1]
    gp[2, 1] = X[u, 2] * X[v, 0] - X[u, 0] * X[v, 2]
    gp[2, 2] = X[u, 0] * X[v, 1] - X[u, 1] * X[v, 0]
    return X[u, 0] * gp[0, 0] + X[u, 1] * gp[0, 1] + X[u, 2] * gp[0, 2]


@nb.njit(**JIT_INNER)
def _norm_factor(X, i2, i3, al, be, gphi):
    """``phi = |X_i2|^-al |X_i3|^-be`` and its gradients ``gphi`` (2, 3) w.r.t. ``X_i2``,
    ``X_i3``; returns ``(phi, s2, s3)`` with ``s = X . X``."""
    s2 = X[i2, 0] ** 2 + X[i2, 1] ** 2 + X[i2, 2] ** 2
    s3 = X[i3, 0] ** 2 + X[i3, 1] ** 2 + X[i3, 2] ** 2
    phi = s2 ** (-0.5 * al) * s3 ** (-0.5 * be)
    for a in range(3):
        gphi[0, a] = -al * phi * X[i2, a] / s2
        gphi[1, a] = -be * phi * X[i3, a] / s3
    return phi, s2, s3


@nb.njit(**JIT_INNER)
def _strains_structural(X, ttype, tstr, tcoef, tscaled, tu, tv, tw, tal, tbe, inv_j, eps, g):
    """Strains ``eps`` (9,) and their gradients ``g`` (9, 8, 3) with respect to the input
    vectors ``X`` (8, 3): each strain is a sum of terms ``coef P phi``, ``P = X_u . X_v``
    (type 0) or ``X_u . (X_v x X_w)`` (type 1), ``phi = |d2|^-al |d3|^-be`` (inputs 2, 3), the
    coefficient times ``inv_j`` where scaled."""
    gp = np.empty((3, 3))
    gphi = np.empty((2, 3))
    for c in range(eps.size):
        eps[c] = 0.0
    for c in range(g.shape[0]):
        for v in range(_N_IN):
            for a in range(3):
                g[c, v, a] = 0.0
    for t in range(ttype.size):
        c = tstr[t]
        al = tcoef[t] * (inv_j if tscaled[t] else 1.0)
        P = _term(X, ttype[t], tu[t], tv[t], tw[t], gp)
        phi, _, _ = _norm_factor(X, 2, 3, tal[t], tbe[t], gphi)
        eps[c] += al * P * phi
        nslot = 2 if ttype[t] == 0 else 3
        for j in range(nslot):
            v = tu[t] if j == 0 else (tv[t] if j == 1 else tw[t])
            for a in range(3):
                g[c, v, a] += al * phi * gp[j, a]
        for j in range(2):
            for a in range(3):
                g[c, 2 + j, a] += al * P * gphi[j, a]


@nb.njit(**JIT)
def _structural_reference(coords, Nin, inv_j, ttype, tstr, tcoef, tscaled, tu, tv, tw, tal, tbe, eps0):
    """Strains ``eps0`` (ne, np, 9) of the configuration ``coords`` (ne, 8, 3) at the points
    of :func:`_beam_structural` (the reference strains of the structural beam)."""
    X = np.empty((_N_IN, 3))
    g = np.empty((eps0.shape[2], _N_IN, 3))
    for e in range(coords.shape[0]):
        for p in range(Nin.shape[1]):
            for v in range(_N_IN):
                for a in range(3):
                    s = 0.0
                    for k in range(8):
                        s += Nin[e, p, v, k] * coords[e, k, a]
                    X[v, a] = s
            _strains_structural(X, ttype, tstr, tcoef, tscaled, tu, tv, tw, tal, tbe, inv_j[e, p], eps0[e, p], g)


@nb.njit(**JIT_INNER)
def _add_skew(H, p, r, sgn, x):
    """``H[p, :, r, :] += sgn [x]_x`` (``[x]_x y = x cross y``)."""
    H[p, 0, r, 1] -= sgn * x[2]
    H[p, 0, r, 2] += sgn * x[1]
    H[p, 1, r, 0] += sgn * x[2]
    H[p, 1, r, 2] -= sgn * x[0]
    H[p, 2, r, 0] -= sgn * x[1]
    H[p, 2, r, 1] += sgn * x[0]


@nb.njit(**JIT_INNER)
def _term_hessian(X, typ, u, v, w, al, be, s, H):
    """``H += s d2(P phi)/dX2`` of one term (see :func:`_strains_structural`), ``H`` (8, 3, 8, 3)."""
    gp = np.empty((3, 3))
    gphi = np.empty((2, 3))
    P = _term(X, typ, u, v, w, gp)
    phi, s2, s3 = _norm_factor(X, 2, 3, al, be, gphi)
    sp_ = s * phi
    if typ == 0:
        for a in range(3):
            H[u, a, v, a] += sp_
            H[v, a, u, a] += sp_
    else:
        # d2/du dv = -[X_w]x, d2/dv dw = -[X_u]x, d2/du dw = [X_v]x (and transposes)
        _add_skew(H, u, v, -sp_, X[w])
        _add_skew(H, v, u, sp_, X[w])
        _add_skew(H, v, w, -sp_, X[u])
        _add_skew(H, w, v, sp_, X[u])
        _add_skew(H, u, w, sp_, X[v])
        _add_skew(H, w, u, -sp_, X[v])
    if al == 0.0 and be == 0.0:
        return
    nslot = 2 if typ == 0 else 3
    for j in range(nslot):  # gP (x) gphi + gphi (x) gP
        r = u if j == 0 else (v if j == 1 else w)
        for m in range(2):
            for a in range(3):
                for b in range(3):
                    x = s * gp[j, a] * gphi[m, b]
                    H[r, a, 2 + m, b] += x
                    H[2 + m, b, r, a] += x
    # P d2phi: phi [c_i c_j d_i d_j^T / (s_i s_j) - delta_ij e_i I / s_i], c = (al, be)
    ex = (al, be)
    sq = (s2, s3)
    sP = s * P * phi
    for m in range(2):
        for n in range(2):
            fac = ex[m] * ex[n] + (2.0 * ex[m] if m == n else 0.0)
            if fac == 0.0:
                continue
            for a in range(3):
                for b in range(3):
                    H[2 + m, a, 2 + n, b] += sP * fac * X[2 + m, a] * X[2 + n, b] / (sq[m] * sq[n])
        if ex[m] != 0.0:
            for a in range(3):
                H[2 + m, a, 2 + m, a] -= sP * ex[m] / sq[m]


@nb.njit(**JIT)
def _beam_structural(coords, Nin, inv_j, C, Wq, eps0, ttype, tstr, tcoef, tscaled, tu, tv, tw,
                     tal, tbe, jac, f_out, k_out, u_out):
    """Structural (Reissner-type) elastic forces of Beam3243 elements (see :mod:`ancf.beam`).

    ``coords`` (ne, 8, 3) nodal vectors; at the points ``p`` of element ``e`` the input vectors
    are ``X_v = sum_k Nin[e, p, v, k] coords[e, k]`` (8 inputs, see ``_N_IN``), ``inv_j``
    (ne, np) the inverse reference stretch ``1 / |r0_x|``; the strain term table ``t*``
    (:func:`_strains_structural`) gives the point strains ``eps[p, c]``. The energy uses the
    assumed strains ``e_kc = sum_p C[c, k, p] eps[p, c]`` at the samples ``k``:
    ``sum Wq[e, k, c] (e_kc - eps0[e, k, c])^2 / 2`` (``Wq`` weights times section
    stiffnesses, zero where unused). Force ``f_out`` (ne, 24), exact Hessian ``k_out``
    (ne, 24, 24) when ``jac``, energy ``u_out`` (ne,)."""
    ne = coords.shape[0]
    npt = Nin.shape[1]
    nk = C.shape[1]
    nc = Wq.shape[2]
    Xs = np.empty((npt, _N_IN, 3))
    eps = np.empty((npt, nc))
    g = np.empty((nc, _N_IN, 3))
    Bp = np.empty((npt, nc, 24))
    Bt = np.empty(24)
    Hin = np.empty((_N_IN, 3, _N_IN, 3))
    T1 = np.empty((_N_IN, 3, 8, 3))
    sig = np.empty((npt, nc))
    for e in range(ne):
        for i in range(24):
            f_out[e, i] = 0.0
            if jac:
                for j in range(24):
                    k_out[e, i, j] = 0.0
        U = 0.0
        for p in range(npt):
            N = Nin[e, p]
            for v in range(_N_IN):
                for a in range(3):
                    s = 0.0
                    for k in range(8):
                        s += N[v, k] * coords[e, k, a]
                    Xs[p, v, a] = s
            _strains_structural(Xs[p], ttype, tstr, tcoef, tscaled, tu, tv, tw, tal, tbe, inv_j[e, p],
                                eps[p], g)
            for c in range(nc):
                sig[p, c] = 0.0
                for k in range(8):
                    for a in range(3):
                        s = 0.0
                        for v in range(_N_IN):
                            s += N[v, k] * g[c, v, a]
                        Bp[p, c, 3 * k + a] = s
        for c in range(nc):
            for k in range(nk):
                w = Wq[e, k, c]
                if w == 0.0:
                    continue
                et = 0.0
                for i in range(24):
                    Bt[i] = 0.0
                for p in range(npt):
                    cp = C[c, k, p]
                    if cp != 0.0:
                        et += cp * eps[p, c]
                        for i in range(24):
                            Bt[i] += cp * Bp[p, c, i]
                de = et - eps0[e, k, c]
                st = w * de
                U += 0.5 * st * de
                for i in range(24):
                    f_out[e, i] += st * Bt[i]
                for p in range(npt):
                    sig[p, c] += st * C[c, k, p]
                if jac:
                    for i in range(24):
                        bi = w * Bt[i]
                        if bi != 0.0:
                            for j in range(24):
                                k_out[e, i, j] += bi * Bt[j]
        if not jac:
            u_out[e] = U
            continue
        for p in range(npt):
            N = Nin[e, p]
            X = Xs[p]
            # geometric part: Hessians of the terms in the input space, then mapped
            for v in range(_N_IN):
                for a in range(3):
                    for u in range(_N_IN):
                        for b in range(3):
                            Hin[v, a, u, b] = 0.0
            nz = False
            for t in range(ttype.size):
                s0 = sig[p, tstr[t]] * tcoef[t] * (inv_j[e, p] if tscaled[t] else 1.0)
                if s0 != 0.0:
                    nz = True
                    _term_hessian(X, ttype[t], tu[t], tv[t], tw[t], tal[t], tbe[t], s0, Hin)
            if not nz:
                continue
            for v in range(_N_IN):
                for a in range(3):
                    for l in range(8):
                        for b in range(3):
                            s = 0.0
                            for u in range(_N_IN):
                                s += Hin[v, a, u, b] * N[u, l]
                            T1[v, a, l, b] = s
            for k in range(8):
                for v in range(_N_IN):
                    nvk = N[v, k]
                    if nvk == 0.0:
                        continue
                    for a in range(3):
                        for l in range(8):
                            for b in range(3):
                                k_out[e, 3 * k + a, 3 * l + b] += nvk * T1[v, a, l, b]
        u_out[e] = U
