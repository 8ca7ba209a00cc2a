"""Every numba kernel of :mod:`ancf` (one file, so ``cache=True`` stays valid).

Kernels are named ``_<what>``, take arrays and scalars only, and are wrapped by a documented
public function or method that validates the input. Each is checked against a slow, obvious
reference in ``tests/reference.py``.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ancf import _beam_kernels as _bk
from ancf._config import JIT, JIT_INNER
from ancf._generated import cable3 as _g3
from ancf._generated import cable5 as _g5

# Leaf kernels called from many kernels get one explicit signature: without it numba compiles
# one specialisation per literal ``der`` a caller passes (0, 1, 2 and a variable: 4 copies).
# They evaluate the generated monomial tables (``SHAPE_TABLE``, ``LENGTH_ORDERS``): a short
# loop over the functions compiles faster than the generated expressions and agrees with them
# to rounding (tests/ancf/test_elements.py).
_SHAPE_SIG = "void(float64, float64, int64, float64[::1])"
_TABLE3 = np.array(_g3.SHAPE_TABLE)
_ORDERS3 = np.array(_g3.LENGTH_ORDERS, dtype=np.int64)
_TABLE5 = np.array(_g5.SHAPE_TABLE)
_ORDERS5 = np.array(_g5.LENGTH_ORDERS, dtype=np.int64)


@nb.njit(_SHAPE_SIG, **JIT_INNER)
def _shape3(xi, L, der, out):
    """Cable3 shape functions (``der`` = 0) or their ``der``-th x-derivative at ``xi``:
    ``L**(k_i - der) sum_j SHAPE_TABLE[der][i][j] xi**j``."""
    if der >= 4:
        for i in range(4):
            out[i] = 0.0
        return
    inv = 1.0
    for t in range(der):
        inv /= L
    x2 = xi * xi
    x3 = x2 * xi
    for i in range(4):
        k = _ORDERS3[i]
        out[i] = ((_TABLE3[der, i, 0] + xi * _TABLE3[der, i, 1] + x2 * _TABLE3[der, i, 2]
                   + x3 * _TABLE3[der, i, 3]) * inv * (1.0 if k == 0 else L))


@nb.njit(_SHAPE_SIG, **JIT_INNER)
def _shape5(xi, L, der, out):
    """Cable5 shape functions (``der`` = 0) or their ``der``-th x-derivative at ``xi``:
    ``L**(k_i - der) sum_j SHAPE_TABLE[der][i][j] xi**j``."""
    if der >= 6:
        for i in range(6):
            out[i] = 0.0
        return
    inv = 1.0
    for t in range(der):
        inv /= L
    x2 = xi * xi
    x3 = x2 * xi
    x4 = x2 * x2
    x5 = x4 * xi
    for i in range(6):
        k = _ORDERS5[i]
        out[i] = ((_TABLE5[der, i, 0] + xi * _TABLE5[der, i, 1] + x2 * _TABLE5[der, i, 2]
                   + x3 * _TABLE5[der, i, 3] + x4 * _TABLE5[der, i, 4] + x5 * _TABLE5[der, i, 5])
                  * inv * (1.0 if k == 0 else (L if k == 1 else L * L)))


@nb.njit("void(int64, float64, float64, int64, float64[::1])", **JIT)
def _shape(kernel, xi, length, der, out):
    """Shape functions of the element with kernel id ``kernel`` (``Element.kernel``): 0
    Cable3, 1 Cable5. A new element adds its generated kernel here."""
    if kernel == 0:
        _shape3(xi, length, der, out)
    elif kernel == 1:
        _shape5(xi, length, der, out)


@nb.njit(**JIT)
def _cable_eval(x0, lens, coords, kernel, elem, xi, der, out):
    """Evaluate the ``der``-th derivative of a cable mesh, ``out`` (m, 3).

    ``lens`` (ne,) element lengths, ``coords`` (ne, nf, 3) element nodal vectors in
    shape-function order. With ``elem`` (m,) given (``x0`` unused), at the local coordinates
    ``xi`` of those elements; with ``elem`` empty, at the parameters ``xi`` (m,), each in the
    element whose start ``x0[e] <= x`` is largest (the element after a joint; ``x0`` (ne,)
    element start parameters). One kernel for both: each kernel costs its compile time on
    first use.
    """
    nf = coords.shape[1]
    buf = np.empty(nf)
    locate = elem.size == 0
    for p in range(xi.size):
        if locate:
            xp = xi[p]
            lo = 0
            hi = x0.size - 1
            while lo < hi:  # bisection for the largest start <= xp (clipped to 0)
                mid = (lo + hi + 1) >> 1
                if x0[mid] <= xp:
                    lo = mid
                else:
                    hi = mid - 1
            e = lo
            L = lens[e]
            t = (xp - x0[e]) / L
        else:
            e = elem[p]
            L = lens[e]
            t = xi[p]
        _shape(kernel, t, L, der, buf)
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        for i in range(nf):
            w = buf[i]
            s0 += w * coords[e, i, 0]
            s1 += w * coords[e, i, 1]
            s2 += w * coords[e, i, 2]
        out[p, 0] = s0
        out[p, 1] = s1
        out[p, 2] = s2


@nb.njit(**JIT)
def _bezier_decompose(t, c, k, ns, out):
    """Bezier segments of a clamped spline (Piegl & Tiller, *The NURBS Book*, A5.6).

    ``t`` knots (m + 1,), ``c`` control points (n + 1, 3), degree ``k``; writes the ``ns``
    segments' control points into ``out`` (ns, k + 1, 3). Local knot insertion, O(n k^2).
    """
    m = t.size - 1
    a = k
    b = k + 1
    nb = 0
    alphas = np.empty(k + 1)
    for i in range(k + 1):
        for d in range(3):
            out[0, i, d] = c[i, d]
    while b < m:
        i = b
        while b < m and t[b + 1] == t[b]:
            b += 1
        mult = b - i + 1
        if mult < k:
            numer = t[b] - t[a]
            for j in range(k, mult, -1):
                alphas[j - mult - 1] = numer / (t[a + j] - t[a])
            r = k - mult
            for j in range(1, r + 1):
                save = r - j
                s = mult + j
                for q in range(k, s - 1, -1):
                    alpha = alphas[q - s]
                    for d in range(3):
                        out[nb, q, d] = alpha * out[nb, q, d] + (1.0 - alpha) * out[nb, q - 1, d]
                if b < m and nb + 1 < ns:
                    for d in range(3):
                        out[nb + 1, save, d] = out[nb, k, d]
        nb += 1
        if b < m and nb < ns:
            for q in range(k - mult, k + 1):
                for d in range(3):
                    out[nb, q, d] = c[b - k + q, d]
            a = b
            b += 1


@nb.njit(**JIT)
def _closest_newton(lens, coords, kernel, points, pidx, elem, xi0, tol, maxit, xi_out, d_out):
    """Newton iterations on ``f(x) = (r(x) - p) . r'(x) = 0`` inside one element each.

    Start ``k`` refines point ``points[pidx[k]]`` in element ``elem[k]`` from the local
    coordinate ``xi0[k]``; steps are clipped to the element, so a minimum at its end (a joint,
    a mesh end) is found there. Where ``f' <= 0`` (not locally convex) a quarter-element step
    downhill is taken. Writes the local coordinate ``xi_out`` and the distance ``d_out``.
    """
    nf = coords.shape[1]
    b0 = np.empty(nf)
    b1 = np.empty(nf)
    b2 = np.empty(nf)
    for k in range(elem.size):
        e = elem[k]
        p = pidx[k]
        L = lens[e]
        xc = xi0[k]
        for it in range(maxit):
            _shape(kernel, xc, L, 0, b0)
            _shape(kernel, xc, L, 1, b1)
            _shape(kernel, xc, L, 2, b2)
            f = 0.0
            df = 0.0
            for c in range(3):
                r = 0.0
                r1 = 0.0
                r2 = 0.0
                for i in range(nf):
                    r += b0[i] * coords[e, i, c]
                    r1 += b1[i] * coords[e, i, c]
                    r2 += b2[i] * coords[e, i, c]
                dlt = r - points[p, c]
                f += dlt * r1
                df += r1 * r1 + dlt * r2
            if df > 0.0:
                step = -f / df / L
            elif f > 0.0:
                step = -0.25
            else:
                step = 0.25
            xn = min(max(xc + step, 0.0), 1.0)
            done = abs(xn - xc) <= tol
            xc = xn
            if done:
                break
        _shape(kernel, xc, L, 0, b0)
        d2 = 0.0
        for c in range(3):
            r = 0.0
            for i in range(nf):
                r += b0[i] * coords[e, i, c]
            d2 += (r - points[p, c]) ** 2
        xi_out[k] = xc
        d_out[k] = np.sqrt(d2)


@nb.njit(**JIT)
def _cable_strains(coords, lens, kernel, xa, xb, eps_out, kap_out):
    """Axial strain ``|r'| - 1`` at the axial points ``xa`` and curvature vectors
    ``(r' x r'') / |r'|^2`` at the bending points ``xb`` of every element.

    ``coords`` (ne, nf, 3), ``lens`` (ne,), ``xa`` (na,), ``xb`` (nb,) local coordinates in
    [0, 1]; writes ``eps_out`` (ne, na) and ``kap_out`` (ne, nb, 3).
    """
    ne = coords.shape[0]
    nf = coords.shape[1]
    n1 = np.empty(nf)
    n2 = np.empty(nf)
    a = np.empty(3)
    b = np.empty(3)
    for e in range(ne):
        L = lens[e]
        for p in range(xa.size):
            _shape(kernel, xa[p], L, 1, n1)
            for c in range(3):
                s = 0.0
                for i in range(nf):
                    s += n1[i] * coords[e, i, c]
                a[c] = s
            eps_out[e, p] = np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) - 1.0
        for p in range(xb.size):
            _shape(kernel, xb[p], L, 1, n1)
            _shape(kernel, xb[p], L, 2, n2)
            for c in range(3):
                s1 = 0.0
                s2 = 0.0
                for i in range(nf):
                    s1 += n1[i] * coords[e, i, c]
                    s2 += n2[i] * coords[e, i, c]
                a[c] = s1
                b[c] = s2
            ss = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
            kap_out[e, p, 0] = (a[1] * b[2] - a[2] * b[1]) / ss
            kap_out[e, p, 1] = (a[2] * b[0] - a[0] * b[2]) / ss
            kap_out[e, p, 2] = (a[0] * b[1] - a[1] * b[0]) / ss


@nb.njit(**JIT_INNER)
def _cable_element(ce, L, kernel, xa, Ga, gram, xb, wb, EA, EI, eps0, kap0, jac, f, k,
                   n1, n2, dstr, nrms, Np, N1a, gvec, hvec, tvec, m33, tabs, sc):
    """Elastic force ``f`` (nd,), tangent ``k`` (nd, nd) and strain energy of one element.

    ``ce`` (nf, 3) nodal vectors, ``L`` length, axial samples ``xa`` with Gram matrix ``Ga``
    (na, na; ``gram`` None when it is diagonal, i.e. a plain quadrature: the general-Gram
    branch is then pruned before typing; any other value selects it), bending rule ``xb``,
    ``wb``; ``eps0`` (na,), ``kap0`` (nb, 3) reference strains; ``tabs`` the unit-length
    shape-function derivative tables (``N'`` at ``xa`` (na, nf); ``N'``, ``N''`` at ``xb``
    (nb, nf); ``ancf.system.ElasticCable.tables``). The remaining arguments are work arrays
    (:func:`_cable_work`). Energy ``1/2 EA L sum_pq Ga_pq d_p d_q + 1/2 EI int |K - K0|^2 dx`` with
    ``d_p = |r'(xa_p)| - 1 - eps0_p`` and ``K = (r' x r'') / |r'|^2``.
    """
    nf = ce.shape[0]
    nd = 3 * nf
    na = xa.size
    energy = 0.0
    # shape functions from unit-length tables: N_i^(m)(xi; L) = L^(k_i - m) N_i^(m)(xi; 1),
    # k_i the length order of function i (Element.length_orders, in sc[2])
    Ta1, Tb1, Tb2 = tabs
    for i in range(nf):
        ki = sc[2, i]
        sc[0, i] = L ** (ki - 1.0)
        sc[1, i] = L ** (ki - 2.0)
    for i in range(nd):
        f[i] = 0.0
    if jac:
        for i in range(nd):
            for j in range(nd):
                k[i, j] = 0.0
    a0 = 0.0
    a1 = 0.0
    a2 = 0.0
    # ------------------------------------------------------------------ axial term
    for p in range(na):
        for i in range(nf):
            n1[i] = Ta1[p, i] * sc[0, i]
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        for i in range(nf):
            a0 += n1[i] * ce[i, 0]
            a1 += n1[i] * ce[i, 1]
            a2 += n1[i] * ce[i, 2]
        nrm = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        dstr[p] = nrm - 1.0 - eps0[p]
        nrms[p] = nrm
        tvec[p, 0] = a0 / nrm
        tvec[p, 1] = a1 / nrm
        tvec[p, 2] = a2 / nrm
        for i in range(nf):
            N1a[p, i] = n1[i]
    if gram is None:
        for p in range(na):
            w = Ga[p, p] * L
            N = EA * dstr[p]
            energy += 0.5 * w * N * dstr[p]
            t0 = tvec[p, 0]
            t1 = tvec[p, 1]
            t2 = tvec[p, 2]
            for i in range(nf):
                s = w * N * N1a[p, i]
                f[3 * i] += s * t0
                f[3 * i + 1] += s * t1
                f[3 * i + 2] += s * t2
            if jac:
                g = N / nrms[p]
                h00 = w * (EA * t0 * t0 + g * (1.0 - t0 * t0))
                h11 = w * (EA * t1 * t1 + g * (1.0 - t1 * t1))
                h22 = w * (EA * t2 * t2 + g * (1.0 - t2 * t2))
                h01 = w * (EA - g) * t0 * t1
                h02 = w * (EA - g) * t0 * t2
                h12 = w * (EA - g) * t1 * t2
                for i in range(nf):
                    ni = N1a[p, i]
                    if ni == 0.0:
                        continue
                    for j in range(i, nf):  # upper block triangle, mirrored at the end
                        s = ni * N1a[p, j]
                        if s == 0.0:
                            continue
                        bi = 3 * i
                        bj = 3 * j
                        k[bi, bj] += s * h00
                        k[bi, bj + 1] += s * h01
                        k[bi, bj + 2] += s * h02
                        k[bi + 1, bj] += s * h01
                        k[bi + 1, bj + 1] += s * h11
                        k[bi + 1, bj + 2] += s * h12
                        k[bi + 2, bj] += s * h02
                        k[bi + 2, bj + 1] += s * h12
                        k[bi + 2, bj + 2] += s * h22
    else:
        for p in range(na):
            for i in range(nf):
                for c in range(3):
                    gvec[p, 3 * i + c] = N1a[p, i] * tvec[p, c]
        for p in range(na):
            s = 0.0
            for r in range(na):
                s += Ga[p, r] * dstr[r]
            Np[p] = EA * L * s
            energy += 0.5 * Np[p] * dstr[p]
            for i in range(nd):
                f[i] += Np[p] * gvec[p, i]
        if jac:
            for p in range(na):
                for i in range(nd):
                    s = 0.0
                    for r in range(na):
                        s += Ga[p, r] * gvec[r, i]
                    hvec[p, i] = EA * L * s
            for p in range(na):
                for i in range(nd):
                    gi = gvec[p, i]
                    if gi == 0.0:
                        continue
                    for j in range(nd):
                        k[i, j] += gi * hvec[p, j]
            for p in range(na):
                g = Np[p] / nrms[p]
                for i in range(nf):
                    for j in range(nf):
                        s = g * N1a[p, i] * N1a[p, j]
                        if s == 0.0:
                            continue
                        for c in range(3):
                            for m in range(3):
                                k[3 * i + c, 3 * j + m] += s * ((1.0 if c == m else 0.0) - tvec[p, c] * tvec[p, m])
    # ---------------------------------------------------------------- bending term
    for p in range(xb.size):
        w = wb[p] * L
        for i in range(nf):
            n1[i] = Tb1[p, i] * sc[0, i]
            n2[i] = Tb2[p, i] * sc[1, i]
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        b0 = 0.0
        b1 = 0.0
        b2 = 0.0
        for i in range(nf):
            a0 += n1[i] * ce[i, 0]
            a1 += n1[i] * ce[i, 1]
            a2 += n1[i] * ce[i, 2]
            b0 += n2[i] * ce[i, 0]
            b1 += n2[i] * ce[i, 1]
            b2 += n2[i] * ce[i, 2]
        ss = a0 * a0 + a1 * a1 + a2 * a2
        s2 = ss * ss
        c0 = a1 * b2 - a2 * b1
        c1 = a2 * b0 - a0 * b2
        c2 = a0 * b1 - a1 * b0
        d0 = c0 / ss - kap0[p, 0]
        d1 = c1 / ss - kap0[p, 1]
        d2 = c2 / ss - kap0[p, 2]
        energy += 0.5 * w * EI * (d0 * d0 + d1 * d1 + d2 * d2)
        cd = c0 * d0 + c1 * d1 + c2 * d2
        # dU/da = EI [(b x d)/s - 2 (c.d) a / s^2], dU/db = EI (d x a)/s
        ga0 = w * EI * ((b1 * d2 - b2 * d1) / ss - 2.0 * cd * a0 / s2)
        ga1 = w * EI * ((b2 * d0 - b0 * d2) / ss - 2.0 * cd * a1 / s2)
        ga2 = w * EI * ((b0 * d1 - b1 * d0) / ss - 2.0 * cd * a2 / s2)
        gb0 = w * EI * (d1 * a2 - d2 * a1) / ss
        gb1 = w * EI * (d2 * a0 - d0 * a2) / ss
        gb2 = w * EI * (d0 * a1 - d1 * a0) / ss
        for i in range(nf):
            f[3 * i] += n1[i] * ga0 + n2[i] * gb0
            f[3 * i + 1] += n1[i] * ga1 + n2[i] * gb1
            f[3 * i + 2] += n1[i] * ga2 + n2[i] * gb2
        if not jac:
            continue
        a = (a0, a1, a2)
        cc = (c0, c1, c2)
        dd = (d0, d1, d2)
        # J_a = dK/da = -[b]x / s - 2 c a^T / s^2 ; J_b = dK/db = [a]x / s
        Ja = m33[0]
        Jb = m33[1]
        Jb[0, 0] = 0.0
        Jb[0, 1] = -a2 / ss
        Jb[0, 2] = a1 / ss
        Jb[1, 0] = a2 / ss
        Jb[1, 1] = 0.0
        Jb[1, 2] = -a0 / ss
        Jb[2, 0] = -a1 / ss
        Jb[2, 1] = a0 / ss
        Jb[2, 2] = 0.0
        Ja[0, 0] = 0.0
        Ja[0, 1] = b2 / ss
        Ja[0, 2] = -b1 / ss
        Ja[1, 0] = -b2 / ss
        Ja[1, 1] = 0.0
        Ja[1, 2] = b0 / ss
        Ja[2, 0] = b1 / ss
        Ja[2, 1] = -b0 / ss
        Ja[2, 2] = 0.0
        for j in range(3):
            for m in range(3):
                Ja[j, m] -= 2.0 * cc[j] * a[m] / s2
        wv = (d1 * b2 - d2 * b1, d2 * b0 - d0 * b2, d0 * b1 - d1 * b0)  # d x b
        vv = (d1 * a2 - d2 * a1, d2 * a0 - d0 * a2, d0 * a1 - d1 * a0)  # d x a
        haa = m33[2]
        hab = m33[3]
        hbb = m33[4]
        for q in range(3):
            for m in range(3):
                saa = 0.0
                sab = 0.0
                sbb = 0.0
                for j in range(3):
                    saa += Ja[j, q] * Ja[j, m]
                    sab += Ja[j, q] * Jb[j, m]
                    sbb += Jb[j, q] * Jb[j, m]
                saa += 2.0 * (wv[q] * a[m] + a[q] * wv[m]) / s2 + 8.0 * cd * a[q] * a[m] / (s2 * ss)
                if q == m:
                    saa -= 2.0 * cd / s2
                # -[d]x_{qm} / s - 2 a_q (d x a)_m / s^2
                lc = 0.0
                if q == 0 and m == 1:
                    lc = -dd[2]
                elif q == 1 and m == 0:
                    lc = dd[2]
                elif q == 0 and m == 2:
                    lc = dd[1]
                elif q == 2 and m == 0:
                    lc = -dd[1]
                elif q == 1 and m == 2:
                    lc = -dd[0]
                elif q == 2 and m == 1:
                    lc = dd[0]
                sab += -lc / ss - 2.0 * a[q] * vv[m] / s2
                haa[q, m] = w * EI * saa
                hab[q, m] = w * EI * sab
                hbb[q, m] = w * EI * sbb
        for i in range(nf):
            for j in range(i, nf):  # upper block triangle, mirrored below
                s11 = n1[i] * n1[j]
                s12 = n1[i] * n2[j]
                s21 = n2[i] * n1[j]
                s22 = n2[i] * n2[j]
                for c in range(3):
                    for m in range(3):
                        k[3 * i + c, 3 * j + m] += (s11 * haa[c, m] + s12 * hab[c, m]
                                                    + s21 * hab[m, c] + s22 * hbb[c, m])
    if jac:
        # bending (and the diagonal-rule axial part) filled the upper block triangle only;
        # the element tangent is symmetric (a general-Gram axial part, filled everywhere, is
        # symmetric too, so copying the upper triangle is exact)
        for i in range(nf):
            for j in range(i + 1, nf):
                for c in range(3):
                    for m in range(3):
                        k[3 * j + m, 3 * i + c] = k[3 * i + c, 3 * j + m]
    return energy


@nb.njit(**JIT_INNER)
def _cable_damping(ce, ve, L, kernel, xa, Ga, xb, wb, da, db, cfac, f, k, n1, n2, m33):
    """Add the strain-rate damping force of one element to ``f`` and ``cfac * C`` to ``k``.

    Virtual work ``int d_eps eps_dot d(eps) + d_K K_dot . dK dx`` (Exudyn's axial and bending
    damping): ``f_d = C(q) v`` with ``C = int d_eps g g^T + d_K J^T J dx``, ``g = d eps / dq``,
    ``J = dK / dq``; the axial rule uses the diagonal of ``Ga`` as weights. ``ve`` (nf, 3)
    nodal velocities; ``cfac`` scales ``C`` into the iteration matrix (the dependence of ``C``
    on ``q`` is left out of the tangent).
    """
    nf = ce.shape[0]
    if da > 0.0:
        for p in range(xa.size):
            w = Ga[p, p] * L
            _shape(kernel, xa[p], L, 1, n1)
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            v0 = 0.0
            v1 = 0.0
            v2 = 0.0
            for i in range(nf):
                a0 += n1[i] * ce[i, 0]
                a1 += n1[i] * ce[i, 1]
                a2 += n1[i] * ce[i, 2]
                v0 += n1[i] * ve[i, 0]
                v1 += n1[i] * ve[i, 1]
                v2 += n1[i] * ve[i, 2]
            nrm = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            t = (a0 / nrm, a1 / nrm, a2 / nrm)
            rate = t[0] * v0 + t[1] * v1 + t[2] * v2
            for i in range(nf):
                for c in range(3):
                    f[3 * i + c] += w * da * rate * n1[i] * t[c]
            if cfac != 0.0:
                for i in range(nf):
                    for j in range(nf):
                        s = cfac * w * da * n1[i] * n1[j]
                        if s == 0.0:
                            continue
                        for c in range(3):
                            for m in range(3):
                                k[3 * i + c, 3 * j + m] += s * t[c] * t[m]
    if db > 0.0:
        # explicit 3x3 loops (see _kink_joints); m33 is free after _cable_element
        Ja = m33[0]
        Jb = m33[1]
        A = m33[2]
        B = m33[3]
        Cm = m33[4]
        v3 = np.empty((8, 3))
        a = v3[0]
        b = v3[1]
        va = v3[2]
        vb = v3[3]
        cc = v3[4]
        kd = v3[5]
        fa = v3[6]
        fb = v3[7]
        for p in range(xb.size):
            w = wb[p] * L
            _shape(kernel, xb[p], L, 1, n1)
            _shape(kernel, xb[p], L, 2, n2)
            for c in range(3):
                a[c] = 0.0
                b[c] = 0.0
                va[c] = 0.0
                vb[c] = 0.0
            for i in range(nf):
                for c in range(3):
                    a[c] += n1[i] * ce[i, c]
                    b[c] += n2[i] * ce[i, c]
                    va[c] += n1[i] * ve[i, c]
                    vb[c] += n2[i] * ve[i, c]
            ss = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
            cc[0] = a[1] * b[2] - a[2] * b[1]
            cc[1] = a[2] * b[0] - a[0] * b[2]
            cc[2] = a[0] * b[1] - a[1] * b[0]
            # J_a = -[b]x / s - 2 c a^T / s^2 ; J_b = [a]x / s
            Ja[0, 0] = 0.0
            Ja[0, 1] = b[2] / ss
            Ja[0, 2] = -b[1] / ss
            Ja[1, 0] = -b[2] / ss
            Ja[1, 1] = 0.0
            Ja[1, 2] = b[0] / ss
            Ja[2, 0] = b[1] / ss
            Ja[2, 1] = -b[0] / ss
            Ja[2, 2] = 0.0
            for j in range(3):
                for m in range(3):
                    Ja[j, m] -= 2.0 * cc[j] * a[m] / (ss * ss)
            Jb[0, 0] = 0.0
            Jb[0, 1] = -a[2] / ss
            Jb[0, 2] = a[1] / ss
            Jb[1, 0] = a[2] / ss
            Jb[1, 1] = 0.0
            Jb[1, 2] = -a[0] / ss
            Jb[2, 0] = -a[1] / ss
            Jb[2, 1] = a[0] / ss
            Jb[2, 2] = 0.0
            for j in range(3):  # K_dot = J_a va + J_b vb
                s = 0.0
                for m in range(3):
                    s += Ja[j, m] * va[m] + Jb[j, m] * vb[m]
                kd[j] = s
            for m in range(3):  # J_a^T K_dot, J_b^T K_dot
                sa = 0.0
                sb = 0.0
                for j in range(3):
                    sa += Ja[j, m] * kd[j]
                    sb += Jb[j, m] * kd[j]
                fa[m] = sa
                fb[m] = sb
            for i in range(nf):
                for c in range(3):
                    f[3 * i + c] += w * db * (n1[i] * fa[c] + n2[i] * fb[c])
            if cfac != 0.0:
                for c in range(3):  # J_a^T J_a, J_a^T J_b, J_b^T J_b
                    for m in range(3):
                        sA = 0.0
                        sB = 0.0
                        sC = 0.0
                        for j in range(3):
                            sA += Ja[j, c] * Ja[j, m]
                            sB += Ja[j, c] * Jb[j, m]
                            sC += Jb[j, c] * Jb[j, m]
                        A[c, m] = sA
                        B[c, m] = sB
                        Cm[c, m] = sC
                for i in range(nf):
                    for j in range(nf):
                        s = cfac * w * db
                        for c in range(3):
                            for m in range(3):
                                k[3 * i + c, 3 * j + m] += s * (n1[i] * n1[j] * A[c, m] + n1[i] * n2[j] * B[c, m]
                                                                + n2[i] * n1[j] * B[m, c] + n2[i] * n2[j] * Cm[c, m])


@nb.njit(**JIT_INNER)
def _cable_work(nf, na, lorders):
    """Work arrays of :func:`_cable_element` for ``nf`` functions and ``na`` axial samples,
    and its (3, nf) scale buffer whose last row holds the length orders ``lorders`` (nf,)."""
    sc = np.empty((3, nf))
    for i in range(nf):
        sc[2, i] = lorders[i]
    return (np.empty(nf), np.empty(nf), np.empty(na), np.empty(na), np.empty(na),
            np.empty((na, nf)), np.empty((na, 3 * nf)), np.empty((na, 3 * nf)), np.empty((na, 3)),
            np.empty((5, 3, 3)), sc)


@nb.njit(**JIT)
def _cable_elastic(coords, lens, kernel, lorders, tabs, xa, Ga, gram, xb, wb, EA, EI, eps0, kap0, jac, f_out,
                   k_out, u_out):
    """Elastic forces, exact tangent stiffness and strain energy of every cable element.

    ``coords`` (ne, nf, 3), ``tabs`` the unit-length tables, ``Ga`` (ne, na, na), ``eps0``
    (ne, na), ``kap0`` (ne, nb, 3); writes ``f_out`` (ne, nd) = dU/dq_e, ``k_out`` (ne, nd, nd) = d2U/dq_e2 when ``jac`` is
    true (otherwise it may be a dummy), ``u_out`` (ne,). See :func:`_cable_element`.
    """
    ne = coords.shape[0]
    nf = coords.shape[1]
    n1, n2, dstr, nrms, Np, N1a, gvec, hvec, tvec, m33, sc = _cable_work(nf, xa.size, lorders)
    kbuf = np.empty((3 * nf, 3 * nf))
    for e in range(ne):
        kk = k_out[e] if jac else kbuf
        u_out[e] = _cable_element(coords[e], lens[e], kernel, xa, Ga[e], gram, xb, wb, EA, EI,
                                  eps0[e], kap0[e], jac, f_out[e], kk,
                                  n1, n2, dstr, nrms, Np, N1a, gvec, hvec, tvec, m33, tabs, sc)


@nb.njit(**JIT_INNER)
def _reduce_vector(f_e, edofs, indptr, indices, data, out):
    """``out += T^T f`` for element vectors ``f_e`` (ne, nd) with element dofs ``edofs``;
    ``T`` (n_dofs, n_free) in CSR arrays (``q = q_p + T d``)."""
    for e in range(f_e.shape[0]):
        for i in range(f_e.shape[1]):
            g = edofs[e, i]
            v = f_e[e, i]
            for p in range(indptr[g], indptr[g + 1]):
                out[indices[p]] += data[p] * v


@nb.njit(**JIT)
def _reduce_banded(k_e, edofs, indptr, indices, data, kl, ku, ab):
    """``ab += band(T^T K T)`` for element matrices ``k_e`` (ne, nd, nd).

    ``ab`` is LAPACK ``gbtrf`` storage, shape ``(2 kl + ku + 1, n_free)``: entry ``A[i, j]``
    at ``ab[kl + ku + i - j, j]``.
    """
    off = kl + ku
    nd = k_e.shape[1]
    for e in range(k_e.shape[0]):
        for i in range(nd):
            gi = edofs[e, i]
            for j in range(nd):
                v = k_e[e, i, j]
                if v == 0.0:
                    continue
                gj = edofs[e, j]
                for p in range(indptr[gi], indptr[gi + 1]):
                    ri = indices[p]
                    vi = data[p] * v
                    for s in range(indptr[gj], indptr[gj + 1]):
                        rj = indices[s]
                        ab[off + ri - rj, rj] += vi * data[s]


@nb.njit(**JIT)
def _band_lu(ab, kl, ku, ipiv):
    """Banded LU with partial pivoting, in place in LAPACK ``gbtrf`` storage (the algorithm of
    LAPACK ``dgbtf2``; Golub & Van Loan, *Matrix Computations*, 4th ed., 4.3.5).

    ``ab`` (2 kl + ku + 1, n): entry ``A[i, j]`` at ``ab[kl + ku + i - j, j]``, the first
    ``kl`` rows zero on entry (room for the fill-in of the row interchanges). Writes the pivot
    rows into ``ipiv`` (n,); returns 0, or ``k + 1`` for a zero pivot in column ``k``.
    """
    n = ab.shape[1]
    kv = kl + ku
    m = 0  # largest pivot offset so far: U's rows reach at most ku + m past the diagonal
    for k in range(n):
        iend = min(n, k + kl + 1)
        p = k
        big = abs(ab[kv, k])
        for i in range(k + 1, iend):
            v = abs(ab[kv + i - k, k])
            if v > big:
                big = v
                p = i
        ipiv[k] = p
        if big == 0.0:
            return k + 1
        m = max(m, p - k)
        jend = min(n, k + ku + m + 1)
        if p != k:
            for j in range(k, jend):
                t = ab[kv + k - j, j]
                ab[kv + k - j, j] = ab[kv + p - j, j]
                ab[kv + p - j, j] = t
        piv = ab[kv, k]
        for i in range(k + 1, iend):
            ab[kv + i - k, k] /= piv
        for j in range(k + 1, jend):
            akj = ab[kv + k - j, j]
            if akj == 0.0:
                continue
            for i in range(k + 1, iend):
                ab[kv + i - j, j] -= ab[kv + i - k, k] * akj
    return 0


@nb.njit(**JIT)
def _band_lu_solve(ab, kl, ku, ipiv, b):
    """Solve ``A x = b`` with the factors of :func:`_band_lu`; ``b`` (n,) becomes ``x``.

    The rows of ``U`` reach at most ``ku + m`` past the diagonal, ``m`` the largest pivot
    offset ``ipiv[k] - k`` (``ku`` without row interchanges)."""
    n = b.size
    kv = kl + ku
    m = 0
    for k in range(n):
        m = max(m, ipiv[k] - k)
    for k in range(n):
        p = ipiv[k]
        if p != k:
            t = b[k]
            b[k] = b[p]
            b[p] = t
        bk = b[k]
        if bk != 0.0:
            for i in range(k + 1, min(n, k + kl + 1)):
                b[i] -= ab[kv + i - k, k] * bk
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, min(n, k + ku + m + 1)):
            s -= ab[kv + k - j, j] * b[j]
        b[k] = s / ab[kv, k]


@nb.njit(**JIT)
def _end_moments(q, mdofs, moments, lam, jac, f_out, k_out):
    """End moments as forces on the slopes ``a = q[mdofs[m]]``: ``f = -lam (M x a) / |a|^2``
    (the residual convention, internal minus applied) and, when ``jac``, its derivative
    ``-lam ([M]x / s - 2 (M x a) a^T / s^2)``, ``s = |a|^2`` (``ancf.Model.end_moment``)."""
    for m in range(mdofs.shape[0]):
        a0 = q[mdofs[m, 0]]
        a1 = q[mdofs[m, 1]]
        a2 = q[mdofs[m, 2]]
        M0 = moments[m, 0]
        M1 = moments[m, 1]
        M2 = moments[m, 2]
        s = a0 * a0 + a1 * a1 + a2 * a2
        c0 = M1 * a2 - M2 * a1
        c1 = M2 * a0 - M0 * a2
        c2 = M0 * a1 - M1 * a0
        f_out[m, 0] = -lam * c0 / s
        f_out[m, 1] = -lam * c1 / s
        f_out[m, 2] = -lam * c2 / s
        if jac:
            g = -lam / s
            h = 2.0 * lam / (s * s)
            k_out[m, 0, 0] = h * c0 * a0
            k_out[m, 0, 1] = g * -M2 + h * c0 * a1
            k_out[m, 0, 2] = g * M1 + h * c0 * a2
            k_out[m, 1, 0] = g * M2 + h * c1 * a0
            k_out[m, 1, 1] = h * c1 * a1
            k_out[m, 1, 2] = g * -M0 + h * c1 * a2
            k_out[m, 2, 0] = g * -M1 + h * c2 * a0
            k_out[m, 2, 1] = g * M0 + h * c2 * a1
            k_out[m, 2, 2] = h * c2 * a2


@nb.njit(**JIT)
def _system_eval(d, lam, q_p, indptr, indices, data, edofs, lens, kernel, lorders, tabs, xa, Ga, gram,
                 xb, wb, EA, EI, eps0, kap0, jd, jR0, jk, md, mM, F_r, jac, kl, ku,
                 q_out, r_out, ab_out, vd, da, db, cfac,
                 max_iter, tol_abs, step_abs, stall_abs, hist, info, bs, bc):
    """Reduced residual ``T^T (f_int(q) + C(q) v - lam F - lam Q(q))`` at ``q = q_p + T d`` and,
    when ``jac``, its band tangent ``T^T (K + cfac C - lam dQ/dq) T`` written into ``ab_out``
    (zeroed here); returns the strain energy (elements and kink joints). With ``max_iter`` > 0,
    Newton iterations on that residual instead (``ancf.solve_static``).

    The force contributions of :class:`ancf.System`: the elastic cable (:func:`_cable_element`
    per element, unit-length shape tables ``tabs``, with strain-rate damping :func:`_cable_damping` ``da``, ``db`` at free
    velocities ``vd``; ``vd is None`` prunes it), the rigid kink joints
    ``jd``, ``jR0``, ``jk`` (:func:`_kink_joints`), the end moments on the slope dofs ``md``
    (m, 3) with moments ``mM`` (m, 3) (:func:`_end_moments`) and the reduced dead loads
    ``F_r`` (n_free,), all scaled by the load factor ``lam`` except the elastic forces.

    Newton (``max_iter`` > 0, ``jac`` true): ``d`` (n_free,) is the start and becomes the last
    iterate; ``r_out`` and ``ab_out`` are work arrays. Converged when ``|r| <= tol_abs``
    (``info[0]`` = 1), when an update is at most ``step_abs`` (2, the round-off floor of stiff
    axial terms) or when the residual stalled (no halving in two iterations) with an update at
    most ``stall_abs`` (3); 0 is a failure (no convergence in ``max_iter``, divergence, a
    singular tangent or a non-finite value). The residual norms go to ``hist`` (max_iter + 2,),
    their number to ``info[1]``.

    The fully parameterised beam (``ancf.beam.BeamSystem``) takes the same path with its
    element data in ``bs`` (structural formulation) or ``bc`` (continuum formulation), tuples
    ``(alpha, beta, kernel arrays in the order of the element kernel)``
    (:func:`ancf._beam_kernels._beam_structural`, :func:`ancf._beam_kernels._beam_elastic`,
    the other one None); the cable arguments are
    then unused, the shape tables ``tabs`` None, and ``md`` (m, 6) holds the cross-section
    dofs ``r_y``, ``r_z`` of the moments (:func:`ancf._beam_kernels._section_moments` with
    ``alpha``, ``beta``). For a cable both are None. Numba prunes a branch on ``x is None``
    before typing only where ``x`` is None (for any other type the test is a run-time one),
    so the beam code is left out of a cable's specialisation, and ``tabs is None`` leaves
    the cable code (element, damping, end moments, the time loop's residual kernel) out of a
    beam's.

    One function for evaluation and iteration, with the cable's element loop written out here
    rather than called: numba re-optimises and re-emits a callee's code in every caller it is
    linked into, so each level of calls above the element kernel costs its compile time again.
    """
    n = d.size
    newton = max_iter > 0
    ipiv = np.empty(n if newton else 0, dtype=np.int64)
    dd = np.empty(n if newton else 0)
    use_jac = jac
    closing = False  # the last, residual-only evaluation after a round-off-level update
    small = False
    nh = 0
    status = 0
    it = 0
    U = 0.0
    # work arrays and unit-length shape tables, once for all iterations
    ne = edofs.shape[0]
    nd = edofs.shape[1]
    nf = nd // 3
    n1, n2, dstr, nrms, Np, N1a, gvec, hvec, tvec, m33, sc = _cable_work(nf, xa.size, lorders)
    ce = np.empty((nf, 3))
    fe = np.empty(nd)
    ke = np.empty((nd, nd))
    ve = np.empty((nf, 3))
    off = kl + ku
    nb_ = ne if (bs is not None or bc is not None) else 0  # beam element arrays
    bcoords = np.empty((nb_, 8, 3))
    bf = np.empty((nb_, 24))
    bk = np.empty((nb_ if jac else min(nb_, 1), 24, 24))
    bu = np.empty(nb_)
    while True:
        if use_jac:
            for j in range(ab_out.shape[1]):
                for i in range(ab_out.shape[0]):
                    ab_out[i, j] = 0.0
        # ---- the elastic cable, fused: q = q_p + T d, then element by element T^T f_e and
        # T^T K_e T straight into the band (no element arrays stored).
        # ``vd is None`` (the static path) is pruned before typing: the damping kernel is then
        # neither compiled nor linked into the caller
        damped = False
        qd = np.zeros(0)
        if vd is not None:
            damped = (da > 0.0 or db > 0.0) and vd.size > 0
            if damped:
                qd = np.zeros(q_p.size)
                for i in range(q_p.size):
                    s = 0.0
                    for p in range(indptr[i], indptr[i + 1]):
                        s += data[p] * vd[indices[p]]
                    qd[i] = s
        for i in range(q_p.size):
            s = q_p[i]
            for p in range(indptr[i], indptr[i + 1]):
                s += data[p] * d[indices[p]]
            q_out[i] = s
        for j in range(r_out.size):
            r_out[j] = 0.0
        energy = 0.0
        # numba prunes a branch on ``x is None`` only where ``x`` is None (for any other type
        # the test stays a run-time one): the cable code is therefore under ``tabs is not
        # None`` (None for a beam), the beam's under ``bs`` / ``bc`` (both None for a cable).
        # The beam's element loop is written out here, not called: a level of calls between
        # this kernel and the element kernels would optimise and emit their code once more
        if bs is not None or bc is not None:
            for e in range(ne):
                for i in range(8):
                    for c in range(3):
                        bcoords[e, i, c] = q_out[edofs[e, 3 * i + c]]
            if bs is not None:
                _bk._beam_structural(bcoords, bs[2], bs[3], bs[4], bs[5], bs[6], bs[7], bs[8],
                                     bs[9], bs[10], bs[11], bs[12], bs[13], bs[14], bs[15],
                                     use_jac, bf, bk, bu)
            if bc is not None:
                _bk._beam_elastic(bcoords, bc[2], bc[3], bc[4], bc[5], bc[6], bc[7], bc[8],
                                  bc[9], bc[10], bc[11], bc[12], bc[13], bc[14], bc[15], use_jac,
                                  bf, bk, bu)
            _reduce_vector(bf, edofs, indptr, indices, data, r_out)
            if use_jac:
                _reduce_banded(bk, edofs, indptr, indices, data, kl, ku, ab_out)
            for e in range(ne):
                energy += bu[e]
        if tabs is not None:
            for e in range(ne):
                for i in range(nf):
                    for c in range(3):
                        ce[i, c] = q_out[edofs[e, 3 * i + c]]
                energy += _cable_element(ce, lens[e], kernel, xa, Ga[e], gram, xb, wb, EA, EI, eps0[e],
                                         kap0[e], use_jac, fe, ke, n1, n2, dstr, nrms, Np, N1a, gvec, hvec, tvec, m33, tabs, sc)
                if vd is not None:
                    if damped:
                        for i in range(nf):
                            for c in range(3):
                                ve[i, c] = qd[edofs[e, 3 * i + c]]
                        _cable_damping(ce, ve, lens[e], kernel, xa, Ga[e], xb, wb, da, db,
                                       cfac if use_jac else 0.0, fe, ke, n1, n2, m33)
                for i in range(nd):
                    g = edofs[e, i]
                    for p in range(indptr[g], indptr[g + 1]):
                        r_out[indices[p]] += data[p] * fe[i]
                if use_jac:
                    for i in range(nd):
                        gi = edofs[e, i]
                        for j in range(nd):
                            v = ke[i, j]
                            if v == 0.0:
                                continue
                            gj = edofs[e, j]
                            for p in range(indptr[gi], indptr[gi + 1]):
                                ri = indices[p]
                                vi = data[p] * v
                                for s in range(indptr[gj], indptr[gj + 1]):
                                    rj = indices[s]
                                    ab_out[off + ri - rj, rj] += vi * data[s]
        U = energy
        # ``jd is None`` (no kink joints) and ``md is None`` (no end moments) prune those
        # contributions before typing, as ``vd is None`` prunes the damping
        if jd is not None:
            nj = jd.shape[0]
            fj = np.empty((nj, 6))
            kj = np.empty((nj, 6, 6))
            U += _kink_joints(q_out, jd, jR0, jk, use_jac, fj, kj)
            _reduce_vector(fj, jd, indptr, indices, data, r_out)
            if use_jac:
                _reduce_banded(kj, jd, indptr, indices, data, kl, ku, ab_out)
        if md is not None:
            if lam != 0.0:
                nm = md.shape[0]
                fm = np.empty((nm, md.shape[1]))
                km = np.empty((nm, md.shape[1], md.shape[1]))
                if bs is not None:
                    _bk._section_moments(q_out, md, mM, bs[0], bs[1], lam, use_jac, fm, km)
                if bc is not None:
                    _bk._section_moments(q_out, md, mM, bc[0], bc[1], lam, use_jac, fm, km)
                if tabs is not None:
                    _end_moments(q_out, md, mM, lam, use_jac, fm, km)
                _reduce_vector(fm, md, indptr, indices, data, r_out)
                if use_jac:
                    _reduce_banded(km, md, indptr, indices, data, kl, ku, ab_out)
        if lam != 0.0:
            for i in range(r_out.size):
                r_out[i] -= lam * F_r[i]
        if not newton:
            break
        # ---- Newton: check the residual, then solve and update
        res = 0.0
        for i in range(n):
            res += r_out[i] * r_out[i]
            dd[i] = -r_out[i]
        res = np.sqrt(res)
        hist[nh] = res
        nh += 1
        if closing:
            # the update (the error estimate of quadratic convergence) was at round-off level
            status = 1 if res <= tol_abs else (2 if small else 3)
            break
        if not np.isfinite(res):
            break
        if res <= tol_abs:
            status = 1
            break
        if it == max_iter:
            break
        if _band_lu(ab_out, kl, ku, ipiv) != 0:
            break
        _band_lu_solve(ab_out, kl, ku, ipiv, dd)
        step = 0.0
        finite = True
        for i in range(n):  # (a failed iteration's d is discarded by the caller)
            if not np.isfinite(dd[i]):
                finite = False
            step = max(step, abs(dd[i]))
            d[i] += dd[i]
        if not finite:
            break
        stalled = nh >= 3 and hist[nh - 1] > 0.5 * hist[nh - 2] and hist[nh - 2] > 0.5 * hist[nh - 3]
        small = step <= step_abs
        if small or (stalled and step <= stall_abs):
            closing = True
            use_jac = not jac  # false, as a run-time flag (a literal would specialise)
        elif it > 3 and res > 1e6 * hist[0]:
            break
        it += 1
    if newton:
        info[0] = status
        info[1] = nh
    return U


@nb.njit(**JIT)
def _ga_run(d, v, a, Mb, kl, ku, q_p, indptr, indices, data, edofs, lens, kernel, lorders, tabs, xa, Ga,
            gram, xb, wb, EA, EI, eps0, kap0, jd, jR0, jk, md, mM, F_r, n_steps, dt, am, af, beta,
            gamma, tol_abs, max_iter, stride, D_out, V_out, U_out, it_out, da, db, modified,
            jac_cost, ab, ipiv, state, s0, n_total, hist_out, bs, bc):
    """Generalised-alpha time loop (Chung & Hulbert 1993) with Newton iterations per step.

    Free coordinates ``d``, velocities ``v`` and accelerations ``a`` (n_free,) are advanced in
    place over ``n_steps`` steps of ``dt`` (global steps ``s0 ... s0 + n_steps - 1`` of a run
    of ``n_total``, so that a run can be advanced in pieces); the balance ``M a_{n+1-am} +
    r(q_{n+1-af}, v_{n+1-af}) = 0`` with ``r`` the full residual of :func:`_system_eval`
    (elastic, damping, kink joints, end moments, dead loads at full value) is solved with the
    iteration matrix ``S = (1 - am)/(beta dt^2) M + (1 - af) (K + gamma/(beta dt) C)``
    factorised by :func:`_band_lu` (partial pivoting: the end-moment stiffness is not
    symmetric) into ``ab`` (2 kl + ku + 1, n_free; Fortran order) and ``ipiv`` (n_free,).
    A step converges when the update ``|du|_inf <= tol_abs``; with ``modified`` a step that
    does not converge in ``max_iter`` is retried once from the predictor with full Newton.

    ``modified`` false: a new ``S`` at every iteration. ``modified`` true: ``S`` is kept across
    iterations and steps and formed anew at the next iterate when

    - within a step, the contraction rate ``theta = |du_k|_inf / |du_{k-1}|_inf`` predicts
      more iterations to reach ``tol_abs``, ``log(tol_abs / |du_k|) / log(theta)``, than
      ``jac_cost + 1`` (the cost of a refresh in residual iterations plus one iteration with
      it) or than the iterations left before ``max_iter``, or ``theta >= 1``;
    - between steps, the iterations spent beyond those of the step that formed ``S``
      (``it_ref``), summed over the steps since, reach ``jac_cost`` (pay for a refresh once
      the extra iterations have cost as much as one: the rent-or-buy rule).

    Without end moments ``S`` is symmetric and factorised by :func:`_band_chol` while it is
    positive definite (``ipiv`` then unused), by the pivoted LU from the first ``S`` that is
    not. ``state`` (6,) float carries across calls: a factorisation in ``ab`` exists (0/1),
    ``it_ref`` (-1: not measured yet; for ``S`` formed mid-step it is the next step's
    count), the summed extra iterations, the number of ``S`` evaluations, the next output
    row, the factorisation kind (1 Cholesky, 0 LU, -1 LU for the rest of the run). States
    after every ``stride``-th global step (and the last of the run) go to
    ``D_out``, ``V_out`` at that row with the strain energy in ``U_out``; ``it_out``
    (n_total,) gets the iterations per step; ``hist_out`` (max_iter,) the residual norms
    ``|M a + r|`` of the iterations of the last step (NaN after the last iteration done).
    Returns 0, ``-(step + 1)`` for a global step that did not converge, or ``step + 1`` for a
    singular iteration matrix. ``bs``, ``bc``: the beam element data of :func:`_system_eval`
    (None for a cable).
    """
    n = d.size
    nq = q_p.size
    off = kl + ku
    q = np.empty(nq)
    r = np.empty(n)
    d_pred = np.empty(n)
    dn = np.empty(n)
    d_mid = np.empty(n)
    acc = np.empty(n)
    res = np.empty(n)
    v_mid = np.empty(n)
    bdt2 = beta * dt * dt
    c_m = (1.0 - am) / bdt2
    cfac = gamma / (beta * dt)
    have_lu = state[0] != 0.0
    it_ref = state[1]
    excess = state[2]
    njac = int(state[3])
    row = int(state[4])
    no_jac = n_steps < 0  # a run-time flag, not a literal (see _system_eval)
    nohist = np.empty(0)  # _system_eval evaluates only (no Newton history, no status)
    noinfo = np.zeros(2, dtype=np.int64)
    izero = stride * 0  # no Newton iterations, as a run-time zero (a literal would specialise)
    log_tol = np.log(tol_abs) if tol_abs > 0.0 else -np.inf
    # a cable with a diagonal axial rule and no other force: the iterations between tangent
    # evaluations take the set-up-free residual kernel (tables computed once here)
    no_joints = True  # jd / md None (pruned before typing, see _system_eval) or empty
    if jd is not None:
        no_joints = jd.shape[0] == 0
    no_moments = True
    if md is not None:
        no_moments = md.shape[0] == 0
    fast = False
    if tabs is not None:  # a cable (a beam, tabs None, prunes the cable's residual kernel)
        fast = gram is None and not (da > 0.0 or db > 0.0) and no_joints and no_moments
    ne = edofs.shape[0] if fast else 0
    nf = lorders.size
    A1 = np.empty((ne, xa.size, nf))
    B1 = np.empty((ne, xb.size, nf))
    B2 = np.empty((ne, xb.size, nf))
    wa = np.empty((ne, xa.size))
    wbl = np.empty((ne, xb.size))
    fw = np.empty((nf, 3))
    if tabs is not None:
        if fast:
            _cable_rule_tables(kernel, lens, xa, Ga, xb, wb, A1, B1, B2, wa, wbl)
    m_start, m_rows, m_vals = _band_nonzeros(Mb, kl, ku)
    # the iteration matrix is symmetric without end moments: Cholesky while it is definite
    # (the mass term dominates), the pivoted LU from the first matrix that is not
    use_chol = no_moments and kl == ku and state[5] >= 0.0
    is_chol = state[5] > 0.0  # the factorisation in ab is a Cholesky factor
    diag_copy = np.empty(n)
    # largest pivot offset of the factorisation in ab (np.int64: a literal 0 would make a
    # second specialisation of _band_lu_solve_cols)
    mpiv = np.int64(0)
    for i in range(n):
        mpiv = max(mpiv, ipiv[i] - i)
    status = 0
    for ls in range(n_steps):
        step = s0 + ls
        for i in range(n):
            d_pred[i] = d[i] + dt * v[i] + dt * dt * (0.5 - beta) * a[i]
            dn[i] = d_pred[i] + bdt2 * a[i]
        ok = False
        used = 0  # iterations of the step (both attempts)
        fresh_at = -1  # iteration of this step that formed S (-1: kept from an earlier step)
        # a step the kept matrix does not bring to convergence is retried from the predictor
        # with full Newton (a new matrix at every iteration) before the run gives up
        for attempt in range(2 if modified else 1):
            exact = (not modified) or attempt == 1
            if attempt == 1:
                for i in range(n):
                    dn[i] = d_pred[i] + bdt2 * a[i]
            prev = 0.0
            for i in range(max_iter):
                hist_out[i] = np.nan
            for it in range(max_iter):
                for i in range(n):
                    a_new = (dn[i] - d_pred[i]) / bdt2
                    d_mid[i] = (1.0 - af) * dn[i] + af * d[i]
                    acc[i] = (1.0 - am) * a_new + am * a[i]
                    v_mid[i] = (1.0 - af) * (v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a_new)) + af * v[i]
                refresh = exact or (not have_lu)
                done = False
                if tabs is not None:
                    if fast and not refresh:
                        _cable_residual(d_mid, q_p, indptr, indices, data, edofs, A1, B1, B2, wa,
                                        wbl, EA, EI, eps0, kap0, F_r, q, r, fw)
                        done = True
                if not done:
                    _system_eval(d_mid, 1.0, q_p, indptr, indices, data, edofs, lens, kernel, lorders,
                                 tabs, xa, Ga, gram, xb, wb, EA, EI, eps0, kap0, jd, jR0, jk, md, mM, F_r,
                                 refresh, kl, ku, q, r, ab, v_mid, da, db, cfac, izero, 0.0, 0.0, 0.0,
                                 nohist, noinfo, bs, bc)
                # res = M acc + r ; S = c_m M + (1 - af) K
                for i in range(n):
                    res[i] = r[i]
                for j in range(n):
                    aj = acc[j]
                    for p in range(m_start[j], m_start[j + 1]):
                        res[m_rows[p]] += m_vals[p] * aj
                if refresh:
                    for j in range(n):
                        lo = max(0, j - ku)
                        hi = min(n, j + kl + 1)
                        for i in range(lo, hi):
                            ab[off + i - j, j] = (1.0 - af) * ab[off + i - j, j] + c_m * Mb[off + i - j, j]
                    njac += 1
                    have_lu = False
                    is_chol = False
                    if use_chol:
                        for j in range(n):
                            diag_copy[j] = ab[off, j]
                        if _band_chol(ab, kl, ku) == 0:
                            is_chol = True
                        else:  # not definite: S restored for the LU, for good
                            use_chol = False
                            _band_sym_restore(ab, kl, ku, diag_copy)
                    if not is_chol and _band_lu(ab, kl, ku, ipiv) != 0:
                        status = step + 1
                        break
                    have_lu = True
                    fresh_at = it
                    mpiv = np.int64(0)
                    for i in range(n):
                        mpiv = max(mpiv, ipiv[i] - i)
                rn = 0.0
                for i in range(n):
                    rn += res[i] * res[i]
                    res[i] = -res[i]
                hist_out[it] = np.sqrt(rn)
                if is_chol:
                    _band_chol_solve(ab, kl, ku, res)
                else:
                    _band_lu_solve_cols(ab, kl, ku, ipiv, mpiv, res)
                dmax = 0.0
                for i in range(n):
                    dn[i] += res[i]
                    dmax = max(dmax, abs(res[i]))
                if not np.isfinite(dmax):
                    break
                if dmax <= tol_abs:
                    ok = True
                    break
                if not exact and it > 0 and it > fresh_at:
                    # the rate of this matrix: refresh when finishing with it is predicted to
                    # cost more than a refresh and one iteration, or not to finish in max_iter
                    theta = dmax / prev
                    if theta >= 1.0:
                        have_lu = False
                    else:
                        more = (log_tol - np.log(dmax)) / np.log(theta)
                        if more > jac_cost + 1.0 or it + 1 + more > max_iter:
                            have_lu = False
                prev = dmax
            used += it + 1
            if ok or status != 0:
                break
        if status != 0:
            break
        if not ok:
            status = -(step + 1)
            break
        nit = it + 1
        it_out[step] = used
        if modified:
            if attempt == 1:  # retried with full Newton: measure the reference anew
                it_ref = -1.0
                excess = 0.0
            elif fresh_at == 0:
                it_ref = nit
                excess = 0.0
            elif fresh_at > 0:  # formed mid-step: the next step measures the reference
                it_ref = -1.0
                excess = 0.0
            elif it_ref < 0.0:
                it_ref = nit
            else:
                excess += max(0.0, nit - it_ref)
                if excess >= jac_cost:
                    have_lu = False
        for i in range(n):
            an = (dn[i] - d_pred[i]) / bdt2
            v[i] += dt * ((1.0 - gamma) * a[i] + gamma * an)
            a[i] = an
            d[i] = dn[i]
        if (step + 1) % stride == 0 or step == n_total - 1:
            for i in range(n):
                D_out[row, i] = d[i]
                V_out[row, i] = v[i]
            U_out[row] = _system_eval(d, 0.0, q_p, indptr, indices, data, edofs, lens, kernel,
                                      lorders, tabs, xa, Ga, gram, xb, wb, EA, EI, eps0, kap0, jd, jR0,
                                      jk, md, mM, F_r, no_jac, kl, ku, q, r, ab, v_mid[:0], 0.0,
                                      0.0, 0.0, izero, 0.0, 0.0, 0.0, nohist, noinfo, bs, bc)
            row += 1
    state[0] = 1.0 if have_lu else 0.0
    state[1] = it_ref
    state[2] = excess
    state[5] = (1.0 if is_chol else 0.0) if use_chol else -1.0
    state[3] = njac
    state[4] = row
    return status


@nb.njit(**JIT)
def _kink_joints(q, jd, R0, kj, jac, f_out, k_out):
    """Rigid kink joints: ``U = sum_j kj/2 |w - R0_j u|^2``.

    ``u = a/|a|``, ``w = b/|b|`` are the unit slopes ``a = q[jd[j, :3]]``, ``b = q[jd[j, 3:]]``
    of the two nodes of joint ``j``; ``R0_j`` (3, 3) the reference rotation taking ``u0`` to
    ``w0`` (about their common normal). With ``e = w - R0 u``, ``P_u = I - u u^T``:
    ``dU/da = P_u g_a / |a|``, ``g_a = -k R0^T e``; ``dU/db = P_w g_b / |b|``, ``g_b = k e``;
    ``d2U/da2 = (k P_u P_u - (u . g_a) P_u - u (P_u g_a)^T - (P_u g_a) u^T) / |a|^2`` (same
    for ``b`` with ``w``, ``g_b``), ``d2U/da db = -k P_u R0^T P_w / (|a| |b|)``. Writes forces
    ``f_out`` (m, 6) and, when ``jac``, the exact stiffness ``k_out`` (m, 6, 6); returns U.
    """
    # explicit 3x3 loops (no np.outer / @ on small arrays: their generic implementations
    # dominated the compile time of this kernel and allocated inside the loop)
    U = 0.0
    u = np.empty(3)
    w = np.empty(3)
    e = np.empty(3)
    ga = np.empty(3)
    gb = np.empty(3)
    pga = np.empty(3)
    pgb = np.empty(3)
    Pu = np.empty((3, 3))
    Pw = np.empty((3, 3))
    for j in range(jd.shape[0]):
        na = 0.0
        nb_ = 0.0
        for c_ in range(3):
            na += q[jd[j, c_]] ** 2
            nb_ += q[jd[j, 3 + c_]] ** 2
        na = np.sqrt(na)
        nb_ = np.sqrt(nb_)
        for c_ in range(3):
            u[c_] = q[jd[j, c_]] / na
            w[c_] = q[jd[j, 3 + c_]] / nb_
        R = R0[j]
        k = kj[j]
        ee = 0.0
        for r_ in range(3):
            s = w[r_]
            for c_ in range(3):
                s -= R[r_, c_] * u[c_]
            e[r_] = s
            ee += s * s
        U += 0.5 * k * ee
        for c_ in range(3):
            s = 0.0
            for r_ in range(3):
                s += R[r_, c_] * e[r_]
            ga[c_] = -k * s  # -k R0^T e
            gb[c_] = k * e[c_]
        for r_ in range(3):
            for c_ in range(3):
                dl = 1.0 if r_ == c_ else 0.0
                Pu[r_, c_] = dl - u[r_] * u[c_]
                Pw[r_, c_] = dl - w[r_] * w[c_]
        uga = 0.0
        wgb = 0.0
        for r_ in range(3):
            s1 = 0.0
            s2 = 0.0
            for c_ in range(3):
                s1 += Pu[r_, c_] * ga[c_]
                s2 += Pw[r_, c_] * gb[c_]
            pga[r_] = s1
            pgb[r_] = s2
            uga += u[r_] * ga[r_]
            wgb += w[r_] * gb[r_]
        for c_ in range(3):
            f_out[j, c_] = pga[c_] / na
            f_out[j, 3 + c_] = pgb[c_] / nb_
        if jac:
            for r_ in range(3):
                for c_ in range(3):
                    puu = 0.0
                    pww = 0.0
                    hab = 0.0
                    for m_ in range(3):
                        puu += Pu[r_, m_] * Pu[m_, c_]
                        pww += Pw[r_, m_] * Pw[m_, c_]
                        for l_ in range(3):
                            hab += Pu[r_, m_] * R[l_, m_] * Pw[l_, c_]  # (P_u R0^T P_w)
                    haa = (k * puu - uga * Pu[r_, c_] - u[r_] * pga[c_] - pga[r_] * u[c_]) / (na * na)
                    hbb = (k * pww - wgb * Pw[r_, c_] - w[r_] * pgb[c_] - pgb[r_] * w[c_]) / (nb_ * nb_)
                    hab = -k * hab / (na * nb_)
                    k_out[j, r_, c_] = haa
                    k_out[j, 3 + r_, 3 + c_] = hbb
                    k_out[j, r_, 3 + c_] = hab
                    k_out[j, 3 + c_, r_] = hab
    return U


# --------------------------------------------------------------- time-loop residual kernels
@nb.njit(**JIT)
def _cable_rule_tables(kernel, lens, xa, Ga, xb, wb, A1, B1, B2, wa, wbl):
    """Shape-function derivative tables of every element at its own length, for
    :func:`_cable_residual`: ``A1`` (ne, na, nf) ``N'`` at the axial samples ``xa``, ``B1``,
    ``B2`` (ne, nb, nf) ``N'``, ``N''`` at the bending points ``xb``; weights ``wa`` (ne, na)
    ``= Ga[e, p, p] L_e`` (a diagonal axial rule) and ``wbl`` (ne, nb) ``= wb L_e``."""
    nf = A1.shape[2]
    buf = np.empty(nf)
    for e in range(lens.size):
        L = lens[e]
        for p in range(xa.size):
            _shape(kernel, xa[p], L, 1, buf)
            for i in range(nf):
                A1[e, p, i] = buf[i]
            wa[e, p] = Ga[e, p, p] * L
        for p in range(xb.size):
            _shape(kernel, xb[p], L, 1, buf)
            for i in range(nf):
                B1[e, p, i] = buf[i]
            _shape(kernel, xb[p], L, 2, buf)
            for i in range(nf):
                B2[e, p, i] = buf[i]
            wbl[e, p] = wb[p] * L


@nb.njit(**JIT)
def _cable_residual(d, q_p, indptr, indices, data, edofs, A1, B1, B2, wa, wbl, EA, EI, eps0,
                    kap0, F_r, q_out, r_out, f):
    """Reduced residual ``T^T f_int(q) - F_r`` at ``q = q_p + T d`` for a cable with a
    diagonal axial rule and no other force contribution: the residual of
    :func:`_system_eval` (``lam = 1``, no tangent) without its per-call set-up (tables from
    :func:`_cable_rule_tables`, no allocation, no energy).

    The element forces are those of :func:`_cable_element`: axial ``sum_p wa_p EA d_p
    N'_p^T t_p`` with ``d_p = |r'_p| - 1 - eps0_p``, ``t_p = r'_p / |r'_p|``; bending
    ``sum_p wbl_p EI (N'^T dK/da + N''^T dK/db)^T (K - K0)`` with ``K = (a x b) / |a|^2``,
    ``a = r'``, ``b = r''``: ``dU/da = EI [(b x e)/s - 2 (c . e) a / s^2]``, ``dU/db = EI (e x
    a)/s``, ``c = a x b``, ``s = |a|^2``, ``e = K - K0``. ``f`` (nf, 3) is a work array.
    Arithmetic per element: ``na (13 nf + 11) + nb (24 nf + 59)`` floating-point operations
    (a square root or a division counted as one) plus ``2`` per nonzero of ``T`` in the
    gather and the scatter (benchmarks/bench_flops.py).
    """
    for i in range(q_p.size):
        s = q_p[i]
        for p in range(indptr[i], indptr[i + 1]):
            s += data[p] * d[indices[p]]
        q_out[i] = s
    for j in range(r_out.size):
        r_out[j] = -F_r[j]
    ne, na, nf = A1.shape
    nb = B1.shape[1]
    for e in range(ne):
        for i in range(nf):
            f[i, 0] = 0.0
            f[i, 1] = 0.0
            f[i, 2] = 0.0
        for p in range(na):
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            for i in range(nf):
                n = A1[e, p, i]
                g = 3 * i
                a0 += n * q_out[edofs[e, g]]
                a1 += n * q_out[edofs[e, g + 1]]
                a2 += n * q_out[edofs[e, g + 2]]
            nrm = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            s = wa[e, p] * EA * (nrm - 1.0 - eps0[e, p]) / nrm
            for i in range(nf):
                t = s * A1[e, p, i]
                f[i, 0] += t * a0
                f[i, 1] += t * a1
                f[i, 2] += t * a2
        for p in range(nb):
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            b0 = 0.0
            b1 = 0.0
            b2 = 0.0
            for i in range(nf):
                n1 = B1[e, p, i]
                n2 = B2[e, p, i]
                g = 3 * i
                x0 = q_out[edofs[e, g]]
                x1 = q_out[edofs[e, g + 1]]
                x2 = q_out[edofs[e, g + 2]]
                a0 += n1 * x0
                a1 += n1 * x1
                a2 += n1 * x2
                b0 += n2 * x0
                b1 += n2 * x1
                b2 += n2 * x2
            ss = a0 * a0 + a1 * a1 + a2 * a2
            c0 = a1 * b2 - a2 * b1
            c1 = a2 * b0 - a0 * b2
            c2 = a0 * b1 - a1 * b0
            d0 = c0 / ss - kap0[e, p, 0]
            d1 = c1 / ss - kap0[e, p, 1]
            d2 = c2 / ss - kap0[e, p, 2]
            cd = c0 * d0 + c1 * d1 + c2 * d2
            wk = wbl[e, p] * EI / ss
            wc = 2.0 * cd / ss
            ga0 = wk * ((b1 * d2 - b2 * d1) - wc * a0)
            ga1 = wk * ((b2 * d0 - b0 * d2) - wc * a1)
            ga2 = wk * ((b0 * d1 - b1 * d0) - wc * a2)
            gb0 = wk * (d1 * a2 - d2 * a1)
            gb1 = wk * (d2 * a0 - d0 * a2)
            gb2 = wk * (d0 * a1 - d1 * a0)
            for i in range(nf):
                n1 = B1[e, p, i]
                n2 = B2[e, p, i]
                f[i, 0] += n1 * ga0 + n2 * gb0
                f[i, 1] += n1 * ga1 + n2 * gb1
                f[i, 2] += n1 * ga2 + n2 * gb2
        for i in range(nf):
            for c in range(3):
                g = edofs[e, 3 * i + c]
                v = f[i, c]
                for p in range(indptr[g], indptr[g + 1]):
                    r_out[indices[p]] += data[p] * v


@nb.njit(**JIT)
def _band_lu_solve_cols(ab, kl, ku, ipiv, m, b):
    """Solve ``A x = b`` with the factors of :func:`_band_lu`, ``b`` (n,) becoming ``x``: the
    same operations as :func:`_band_lu_solve`, ordered by columns in both sweeps (the band
    storage is Fortran-ordered: a column of ``L`` or ``U`` is contiguous), with ``m`` the
    largest pivot offset ``max(ipiv[k] - k)`` computed once per factorisation."""
    n = b.size
    kv = kl + ku
    for k in range(n):
        p = ipiv[k]
        if p != k:
            t = b[k]
            b[k] = b[p]
            b[p] = t
        bk = b[k]
        if bk != 0.0:
            for i in range(k + 1, min(n, k + kl + 1)):
                b[i] -= ab[kv + i - k, k] * bk
    for k in range(n - 1, -1, -1):
        bk = b[k] / ab[kv, k]
        b[k] = bk
        if bk != 0.0:
            for i in range(max(0, k - ku - m), k):
                b[i] -= ab[kv + i - k, k] * bk


@nb.njit(**JIT)
def _band_nonzeros(ab, kl, ku):
    """The nonzeros of the band matrix ``ab`` (LAPACK storage) by columns: ``(start (n + 1,),
    rows (nnz,), values (nnz,))`` (a consistent mass matrix ``M_1 (x) I_3`` has a third of its
    band nonzero: the three directions do not couple)."""
    n = ab.shape[1]
    off = kl + ku
    nnz = 0
    for j in range(n):
        for i in range(max(0, j - ku), min(n, j + kl + 1)):
            if ab[off + i - j, j] != 0.0:
                nnz += 1
    start = np.empty(n + 1, dtype=np.int64)
    rows = np.empty(nnz, dtype=np.int64)
    vals = np.empty(nnz)
    p = 0
    for j in range(n):
        start[j] = p
        for i in range(max(0, j - ku), min(n, j + kl + 1)):
            v = ab[off + i - j, j]
            if v != 0.0:
                rows[p] = i
                vals[p] = v
                p += 1
    start[n] = p
    return start, rows, vals


@nb.njit(**JIT)
def _band_half_quadratic(ab, kl, ku, X, out):
    """``out[r] = 1/2 X[r] . A X[r]`` for the rows of ``X`` (m, n) and a band matrix ``ab``
    (LAPACK storage): the kinetic energies of stored velocities."""
    n = ab.shape[1]
    off = kl + ku
    for r in range(X.shape[0]):
        s = 0.0
        for j in range(n):
            xj = X[r, j]
            if xj == 0.0:
                continue
            t = 0.0
            for i in range(max(0, j - ku), min(n, j + kl + 1)):
                t += ab[off + i - j, j] * X[r, i]
            s += t * xj
        out[r] = 0.5 * s


@nb.njit(**JIT)
def _band_chol(ab, kl, ku):
    """Cholesky factorisation ``A = U^T U`` of a symmetric band matrix (``kl == ku``), in
    place in the upper band of LAPACK ``gbtrf`` storage (``U[i, j]`` at ``ab[kl + ku + i - j,
    j]``, ``i <= j``; the lower band is left as it was). Right-looking (LAPACK ``dpbtf2``
    ordering; Golub & Van Loan, *Matrix Computations*, 4th ed., 4.3.6): row ``k`` of ``U``
    is copied to a contiguous buffer and the trailing band updated column by column, so the
    inner loop is a contiguous ``axpy``. ``n (ku^2 + ku + 1)`` operations against ``n kl (2
    ku + 1)`` for :func:`_band_lu`. Returns 0, or ``k + 1`` when the pivot of column ``k`` is
    not positive (``A`` not positive definite; the diagonal from ``k`` on and the upper band
    of the columns after ``k`` then hold partial updates, see :func:`_band_sym_restore`)."""
    n = ab.shape[1]
    kv = kl + ku
    u = np.empty(ku + 1)
    for k in range(n):
        p = ab[kv, k]
        if not p > 0.0:
            return k + 1
        p = np.sqrt(p)
        ab[kv, k] = p
        m = min(ku, n - 1 - k)
        for t in range(1, m + 1):  # row k of U: U[k, k + t] = A[k, k + t] / U[k, k]
            v = ab[kv - t, k + t] / p
            ab[kv - t, k + t] = v
            u[t] = v
        for t in range(1, m + 1):  # A[i, j] -= U[k, i] U[k, j], k < i <= j = k + t
            j = k + t
            w = u[t]
            if w == 0.0:
                continue
            base = kv - j
            for s in range(1, t + 1):
                ab[base + k + s, j] -= u[s] * w
    return 0


@nb.njit(**JIT)
def _band_chol_solve(ab, kl, ku, b):
    """Solve ``A x = b`` with the factor ``U`` of :func:`_band_chol`; ``b`` (n,) becomes ``x``
    (``U^T y = b`` by column dot products, ``U x = y`` by column updates)."""
    n = b.size
    kv = kl + ku
    for j in range(n):
        s = b[j]
        for k in range(max(0, j - ku), j):
            s -= ab[kv + k - j, j] * b[k]
        b[j] = s / ab[kv, j]
    for j in range(n - 1, -1, -1):
        xj = b[j] / ab[kv, j]
        b[j] = xj
        if xj != 0.0:
            for k in range(max(0, j - ku), j):
                b[k] -= ab[kv + k - j, j] * xj


@nb.njit(**JIT)
def _band_sym_restore(ab, kl, ku, diag):
    """Undo a failed :func:`_band_chol` of a symmetric band matrix: the diagonal from its copy
    ``diag`` (n,), the upper band from the untouched lower band."""
    n = ab.shape[1]
    kv = kl + ku
    for j in range(n):
        ab[kv, j] = diag[j]
        for i in range(max(0, j - ku), j):
            ab[kv + i - j, j] = ab[kv + j - i, i]
