"""Numba kernels of :mod:`track` (all in one file so that ``cache=True`` stays valid).

Each kernel takes arrays and scalars only, does no validation, and is paired with a public
function or method that validates its input:

* :func:`_blend`, :func:`_blend_integral` <-> :func:`track.transitions.blend`;
* :func:`_horizontal` <-> :meth:`track.alignment.Alignment.position` and friends.

Segment type codes of :func:`_horizontal` are the ``_T_*`` constants below.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from track._config import JIT, JIT_INLINE, JIT_INNER

_T_LINE = 0
_T_ARC = 1
_T_FRESNEL = 2  # clothoid: heading and curvature here, plan position by scipy Fresnel integrals
_T_QUAD = 3  # blend spiral: plan position by panels of Gauss-Legendre quadrature
_T_CUBIC = 4  # cubic parabola y = a x^3 / 6 in the local tangent frame at the start
_T_CUBIC_REV = 5  # the same, measured backwards from the tangent point at the segment end

_PI = math.pi
#: the ``der`` arguments of :func:`_blend` as run-time integers: a literal argument would
#: compile one copy of the callee per value
_V = np.int64(0)
_D = np.int64(1)


@numba.jit(**JIT_INNER)
def _blend(code, t, der):
    """Blend of law ``code`` (index in :data:`track.transitions.LAWS`), derivative ``der``."""
    if code == 0:  # constant
        return 0.0
    if code == 1:  # linear
        if der == 0:
            return t
        return 1.0 if der == 1 else 0.0
    if code == 2:  # bloss
        if der == 0:
            return t * t * (3.0 - 2.0 * t)
        if der == 1:
            return 6.0 * t * (1.0 - t)
        if der == 2:
            return 6.0 - 12.0 * t
        return -12.0
    if code == 3:  # cosine
        if der == 0:
            return 0.5 * (1.0 - math.cos(_PI * t))
        return -0.5 * _PI**der * math.cos(_PI * t + der * _PI / 2.0)
    if code == 4:  # sine
        w = 2.0 * _PI
        if der == 0:
            return t - math.sin(w * t) / w
        base = 1.0 if der == 1 else 0.0
        return base - w ** (der - 1) * math.sin(w * t + der * _PI / 2.0)
    if code == 5:  # helmert
        lo = t <= 0.5
        r = 1.0 - t
        if der == 0:
            return 2.0 * t * t if lo else 1.0 - 2.0 * r * r
        if der == 1:
            return 4.0 * t if lo else 4.0 * r
        if der == 2:
            return 4.0 if lo else -4.0
        return 0.0
    # viennese
    t2 = t * t
    if der == 0:
        return t2 * t2 * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t)))
    if der == 1:
        return t2 * t * (140.0 + t * (-420.0 + t * (420.0 - 140.0 * t)))
    if der == 2:
        return t2 * (420.0 + t * (-1680.0 + t * (2100.0 - 840.0 * t)))
    return t * (840.0 + t * (-5040.0 + t * (8400.0 - 4200.0 * t)))


@numba.jit(**JIT_INNER)
def _blend_integral(code, t):
    """Integral from 0 to ``t`` of the blend of law ``code``."""
    if code == 0:
        return 0.0
    if code == 1:
        return 0.5 * t * t
    if code == 2:
        return t * t * t * (1.0 - 0.5 * t)
    if code == 3:
        return 0.5 * t - math.sin(_PI * t) / (2.0 * _PI)
    if code == 4:
        w = 2.0 * _PI
        return 0.5 * t * t + (math.cos(w * t) - 1.0) / (w * w)
    if code == 5:
        if t <= 0.5:
            return 2.0 * t * t * t / 3.0
        r = 1.0 - t
        return 1.0 / 12.0 + (t - 0.5) + (2.0 / 3.0) * (r * r * r - 0.125)
    t4 = t * t * t * t
    return t4 * t * (7.0 + t * (-14.0 + t * (10.0 - 2.5 * t)))


@numba.jit(**JIT)
def _blend_vec(code, t, der, out):
    """Vectorised :func:`_blend` (der >= 0) or :func:`_blend_integral` (der == -1)."""
    for i in range(t.shape[0]):
        if der < 0:
            out[i] = _blend_integral(code, t[i])
        else:
            out[i] = _blend(code, t[i], der)


@numba.jit(**JIT_INNER)
def _quad_heading(psi0, k0, dk, length, code, s):
    """Heading of a blend spiral at local arc length ``s``."""
    return psi0 + k0 * s + dk * length * _blend_integral(code, s / length)


@numba.jit(**JIT_INNER)
def _cubic_arc_length(a, x, gl_x, gl_w):
    """Arc length from 0 to ``x`` of y = a x^3 / 6 (Gauss-Legendre on [0, x])."""
    acc = 0.0
    for q in range(gl_x.shape[0]):
        tau = 0.5 * x * (gl_x[q] + 1.0)
        p = 0.5 * a * tau * tau
        acc += gl_w[q] * math.sqrt(1.0 + p * p)
    return 0.5 * x * acc


@numba.jit(**JIT)
def _cubic_abscissa(a, s, gl_x, gl_w, tol, maxiter):
    """Abscissa x >= 0 of the cubic parabola at arc length s (Newton on S(x) = s)."""
    x = s
    for _ in range(maxiter):
        p = 0.5 * a * x * x
        step = (_cubic_arc_length(a, x, gl_x, gl_w) - s) / math.sqrt(1.0 + p * p)
        x -= step
        if abs(step) <= tol:
            break
    return x


@numba.jit(**JIT_INNER)
def _h_point(
    g, si, types, length, x0, y0, psi0, xe, ye, psie, k0, k1, law,
    pan_ptr, pan_n, pan_x, pan_y, gl_x, gl_w, gc_x, gc_w, tol, maxiter,
):
    """(x, y, psi, kappa, dkappa/du) at local arc length ``si`` of horizontal segment ``g``,
    as one station of :func:`_horizontal` (used by :func:`_placement` for the quadrature
    spirals and cubic parabolas; lines, arcs and clothoids are evaluated in place there).

    ``_T_FRESNEL`` segments return x = y = 0 (the caller adds the Fresnel-integral plan
    position); all other types are complete.
    """
    typ = types[g]
    L = length[g]
    c0 = math.cos(psi0[g])
    s0 = math.sin(psi0[g])
    if typ == _T_LINE:
        return x0[g] + si * c0, y0[g] + si * s0, psi0[g], 0.0, 0.0
    if typ == _T_ARC:
        k = k0[g]
        half = 0.5 * k * si
        chord = si * (math.sin(half) / half if half != 0.0 else 1.0)
        mid = psi0[g] + half
        return (x0[g] + chord * math.cos(mid), y0[g] + chord * math.sin(mid),
                psi0[g] + k * si, k, 0.0)
    if typ == _T_FRESNEL:
        c = (k1[g] - k0[g]) / L
        return 0.0, 0.0, psi0[g] + k0[g] * si + 0.5 * c * si * si, k0[g] + c * si, c
    if typ == _T_QUAD:
        code = law[g]
        dk = k1[g] - k0[g]
        n = pan_n[g]
        h = L / n
        p = min(int(si / h), n - 1)
        a = p * h
        half = 0.5 * (si - a)
        ax = 0.0
        ay = 0.0
        for q in range(gl_x.shape[0]):
            sq = a + half * (gl_x[q] + 1.0)
            ps = _quad_heading(psi0[g], k0[g], dk, L, code, sq)
            ax += gl_w[q] * math.cos(ps)
            ay += gl_w[q] * math.sin(ps)
        t = si / L
        return (pan_x[pan_ptr[g] + p] + half * ax, pan_y[pan_ptr[g] + p] + half * ay,
                _quad_heading(psi0[g], k0[g], dk, L, code, si),
                k0[g] + dk * _blend(code, t, _V), dk * _blend(code, t, _D) / L)
    if typ == _T_CUBIC:  # y = a x^3 / 6 with a = k_end / L
        a = k1[g] / L
        x = _cubic_abscissa(a, si, gc_x, gc_w, tol, maxiter)
        y = a * x * x * x / 6.0
        p = 0.5 * a * x * x
        qq = 1.0 + p * p
        dkdx = a / qq**1.5 - 3.0 * a * a * x * x * p / qq**2.5
        return (x0[g] + x * c0 - y * s0, y0[g] + x * s0 + y * c0, psi0[g] + math.atan(p),
                a * x / qq**1.5, dkdx / math.sqrt(qq))
    # _T_CUBIC_REV: backwards from the end tangent point, a = k_start / L
    a = k0[g] / L
    x = _cubic_abscissa(a, L - si, gc_x, gc_w, tol, maxiter)
    yb = -a * x * x * x / 6.0
    p = 0.5 * a * x * x
    qq = 1.0 + p * p
    ce = math.cos(psie[g])
    se = math.sin(psie[g])
    dkdx = a / qq**1.5 - 3.0 * a * a * x * x * p / qq**2.5
    # backward axis d = -(ce, se), its left normal n = (se, -ce)
    return (xe[g] - x * ce + yb * se, ye[g] - x * se - yb * ce, psie[g] - math.atan(p),
            a * x / qq**1.5, -dkdx / math.sqrt(qq))


@numba.jit(**JIT)
def _horizontal(
    s, seg, types, length, x0, y0, psi0, xe, ye, psie, k0, k1, law,
    pan_ptr, pan_n, pan_x, pan_y, gl_x, gl_w, gc_x, gc_w, tol, maxiter,
    out_x, out_y, out_psi, out_k, out_dk,
):
    """Plan position, heading, curvature and its station derivative at local stations.

    ``s[i]`` is the local arc length in horizontal segment ``seg[i]``. Plan positions of
    ``_T_FRESNEL`` segments are left untouched (computed by the caller). ``xe, ye, psie`` are
    the end points and headings (used by ``_T_CUBIC_REV``). ``gl_x, gl_w`` are
    the Gauss-Legendre rule of the spiral panels, ``gc_x, gc_w`` that of the cubic parabola's
    arc length.
    """
    nq = gl_x.shape[0]
    for i in range(s.shape[0]):
        g = seg[i]
        si = s[i]
        typ = types[g]
        L = length[g]
        c0 = math.cos(psi0[g])
        s0 = math.sin(psi0[g])
        if typ == _T_LINE:
            out_x[i] = x0[g] + si * c0
            out_y[i] = y0[g] + si * s0
            out_psi[i] = psi0[g]
            out_k[i] = 0.0
            out_dk[i] = 0.0
        elif typ == _T_ARC:
            k = k0[g]
            half = 0.5 * k * si
            chord = si * (math.sin(half) / half if half != 0.0 else 1.0)
            mid = psi0[g] + half
            out_x[i] = x0[g] + chord * math.cos(mid)
            out_y[i] = y0[g] + chord * math.sin(mid)
            out_psi[i] = psi0[g] + k * si
            out_k[i] = k
            out_dk[i] = 0.0
        elif typ == _T_FRESNEL:
            c = (k1[g] - k0[g]) / L
            out_psi[i] = psi0[g] + k0[g] * si + 0.5 * c * si * si
            out_k[i] = k0[g] + c * si
            out_dk[i] = c
        elif typ == _T_QUAD:
            code = law[g]
            dk = k1[g] - k0[g]
            n = pan_n[g]
            h = L / n
            p = min(int(si / h), n - 1)
            a = p * h
            half = 0.5 * (si - a)
            ax = 0.0
            ay = 0.0
            for q in range(nq):
                sq = a + half * (gl_x[q] + 1.0)
                ps = _quad_heading(psi0[g], k0[g], dk, L, code, sq)
                ax += gl_w[q] * math.cos(ps)
                ay += gl_w[q] * math.sin(ps)
            out_x[i] = pan_x[pan_ptr[g] + p] + half * ax
            out_y[i] = pan_y[pan_ptr[g] + p] + half * ay
            t = si / L
            out_psi[i] = _quad_heading(psi0[g], k0[g], dk, L, code, si)
            out_k[i] = k0[g] + dk * _blend(code, t, _V)
            out_dk[i] = dk * _blend(code, t, _D) / L
        elif typ == _T_CUBIC:  # y = a x^3 / 6 with a = k_end / L
            a = k1[g] / L
            x = _cubic_abscissa(a, si, gc_x, gc_w, tol, maxiter)
            y = a * x * x * x / 6.0
            p = 0.5 * a * x * x
            qq = 1.0 + p * p
            out_x[i] = x0[g] + x * c0 - y * s0
            out_y[i] = y0[g] + x * s0 + y * c0
            out_psi[i] = psi0[g] + math.atan(p)
            out_k[i] = a * x / qq**1.5
            dkdx = a / qq**1.5 - 3.0 * a * a * x * x * p / qq**2.5
            out_dk[i] = dkdx / math.sqrt(qq)
        else:  # _T_CUBIC_REV: backwards from the end tangent point, a = k_start / L
            a = k0[g] / L
            x = _cubic_abscissa(a, L - si, gc_x, gc_w, tol, maxiter)
            yb = -a * x * x * x / 6.0
            p = 0.5 * a * x * x
            qq = 1.0 + p * p
            ce = math.cos(psie[g])
            se = math.sin(psie[g])
            # backward axis d = -(ce, se), its left normal n = (se, -ce)
            out_x[i] = xe[g] - x * ce + yb * se
            out_y[i] = ye[g] - x * se - yb * ce
            out_psi[i] = psie[g] - math.atan(p)
            out_k[i] = a * x / qq**1.5
            dkdx = a / qq**1.5 - 3.0 * a * a * x * x * p / qq**2.5
            out_dk[i] = -dkdx / math.sqrt(qq)


@numba.jit(**JIT_INLINE)
def _locate(ui, starts, lo_tab, hi_tab, inv_cell):
    """Index of the last ``starts`` entry <= ``ui`` (clipped to the first), as
    ``searchsorted(starts, ui, "right") - 1``: a bisection between the bracketing entries
    ``lo_tab[c] .. hi_tab[c]`` of the uniform cell ``c`` of ``ui``."""
    c = int(ui * inv_cell)
    last = lo_tab.shape[0] - 1
    if c > last:
        c = last
    elif c < 0:
        c = 0
    lo = lo_tab[c]
    hi = hi_tab[c]
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if starts[mid] <= ui:
            lo = mid
        else:
            hi = mid - 1
    return lo


@numba.jit(**JIT)
def _placement(
    u, do_frame, do_point,
    h_start, h_lo, h_hi, types, length, x0, y0, psi0, xe, ye, psie, k0, k1, law,
    pan_ptr, pan_n, pan_x, pan_y, gl_x, gl_w, gc_x, gc_w, tol, maxiter,
    v_start, v_lo, v_hi, z0, g0, vc,
    c_start, c_lo, c_hi, c_length, d0, d1, c_law,
    inv_cell, inv_b, out_frame, out_point, fres_i, fres_g, fres_s,
):
    r"""Track frames and/or centreline points at validated stations, fused in one pass.

    Per station: segment lookup of the three layouts (:func:`_locate`), horizontal state
    (:func:`_h_point`), gradient line, cant; with ``do_frame`` the frame
    :math:`A = R_z(\psi) R_y(-\theta) R_x(\phi)` into ``out_frame[i]`` (m, 3, 3), with
    ``do_point`` the centreline point :math:`R` into ``out_point[i]`` (m, 3) (either may be
    a view of a placement array). Points in ``_T_FRESNEL`` segments get x = y = 0; their
    index, segment and local arc length are listed in ``fres_i, fres_g, fres_s`` (count
    returned) for the caller's Fresnel integrals.
    """
    nf = 0
    for i in range(u.shape[0]):
        ui = u[i]
        g = _locate(ui, h_start, h_lo, h_hi, inv_cell[0])
        si = ui - h_start[g]
        typ = types[g]
        if typ == _T_LINE:
            psi = psi0[g]
            x = x0[g] + si * math.cos(psi)
            y = y0[g] + si * math.sin(psi)
        elif typ == _T_ARC:
            half = 0.5 * k0[g] * si
            chord = si * (math.sin(half) / half if half != 0.0 else 1.0)
            mid = psi0[g] + half
            x = x0[g] + chord * math.cos(mid)
            y = y0[g] + chord * math.sin(mid)
            psi = psi0[g] + k0[g] * si
        elif typ == _T_FRESNEL:
            x = 0.0
            y = 0.0
            c = (k1[g] - k0[g]) / length[g]
            psi = psi0[g] + k0[g] * si + 0.5 * c * si * si
        else:
            x, y, psi, _, _ = _h_point(
                g, si, types, length, x0, y0, psi0, xe, ye, psie, k0, k1, law,
                pan_ptr, pan_n, pan_x, pan_y, gl_x, gl_w, gc_x, gc_w, tol, maxiter,
            )
        kv = _locate(ui, v_start, v_lo, v_hi, inv_cell[1])
        sv = ui - v_start[kv]
        grade = g0[kv] + vc[kv] * sv
        kc = _locate(ui, c_start, c_lo, c_hi, inv_cell[2])
        L = c_length[kc]
        t = min(max((ui - c_start[kc]) / L, 0.0), 1.0)
        f = _blend(c_law[kc], t, _V)
        dl = d0[kc, 0] + (d1[kc, 0] - d0[kc, 0]) * f
        dr = d0[kc, 1] + (d1[kc, 1] - d0[kc, 1]) * f
        if do_frame:
            cp = math.cos(psi)
            sp = math.sin(psi)
            ct = 1.0 / math.sqrt(1.0 + grade * grade)
            st = grade * ct
            sf = (dl - dr) * inv_b
            cf = math.sqrt(1.0 - sf * sf)
            out_frame[i, 0, 0] = ct * cp
            out_frame[i, 1, 0] = ct * sp
            out_frame[i, 2, 0] = st
            out_frame[i, 0, 1] = -st * sf * cp - cf * sp
            out_frame[i, 1, 1] = -st * sf * sp + cf * cp
            out_frame[i, 2, 1] = ct * sf
            out_frame[i, 0, 2] = -st * cf * cp + sf * sp
            out_frame[i, 1, 2] = -st * cf * sp - sf * cp
            out_frame[i, 2, 2] = ct * cf
        if do_point:
            out_point[i, 0] = x
            out_point[i, 1] = y
            out_point[i, 2] = z0[kv] + sv * (g0[kv] + 0.5 * vc[kv] * sv) + 0.5 * (dl + dr)
            if typ == _T_FRESNEL:
                fres_i[nf] = i
                fres_g[nf] = g
                fres_s[nf] = si
                nf += 1
    return nf


@numba.jit(**JIT)
def _frames(psi, grade, sphi, out):
    """Track frames A = Rz(psi) Ry(-theta) Rx(phi), columns (t, j, k), into out (m, 3, 3),
    from the heading, the grade tan(theta) and sin(phi)."""
    for i in range(psi.shape[0]):
        cp = math.cos(psi[i])
        sp = math.sin(psi[i])
        ct = 1.0 / math.sqrt(1.0 + grade[i] * grade[i])
        st = grade[i] * ct
        sf = sphi[i]
        cf = math.sqrt(1.0 - sf * sf)
        # t
        out[i, 0, 0] = ct * cp
        out[i, 1, 0] = ct * sp
        out[i, 2, 0] = st
        # j
        out[i, 0, 1] = -st * sf * cp - cf * sp
        out[i, 1, 1] = -st * sf * sp + cf * cp
        out[i, 2, 1] = ct * sf
        # k = t x j
        out[i, 0, 2] = -st * cf * cp + sf * sp
        out[i, 1, 2] = -st * cf * sp - sf * cp
        out[i, 2, 2] = ct * cf


@numba.jit(**JIT)
def _cant(u, seg, start, length, d0, d1, law, der, out):
    """Rail head elevations (der 0) or their der-th station derivative into out (m, 2)."""
    for i in range(u.shape[0]):
        g = seg[i]
        L = length[g]
        t = (u[i] - start[g]) / L
        t = min(max(t, 0.0), 1.0)
        f = _blend(law[g], t, der)
        if der == 0:
            out[i, 0] = d0[g, 0] + (d1[g, 0] - d0[g, 0]) * f
            out[i, 1] = d0[g, 1] + (d1[g, 1] - d0[g, 1]) * f
        else:
            sc = f / L**der
            out[i, 0] = (d1[g, 0] - d0[g, 0]) * sc
            out[i, 1] = (d1[g, 1] - d0[g, 1]) * sc


@numba.jit(**JIT)
def _vertical(u, seg, start, z0, g0, c, out_z, out_g, out_dg):
    """Gradient-line height, grade and dg/du of parabolic vertical segments."""
    for i in range(u.shape[0]):
        k = seg[i]
        s = u[i] - start[k]
        out_z[i] = z0[k] + s * (g0[k] + 0.5 * c[k] * s)
        out_g[i] = g0[k] + c[k] * s
        out_dg[i] = c[k]


@numba.jit(**JIT)
def _arc_length(
    u, piece, p_start, p_cum, p_v, p_c, v_start, g0, c, c_start, c_length, d0, d1, law,
    gl_x, gl_w, out,
):
    """3D centreline arc length: ``p_cum[p]`` plus Gauss-Legendre from the piece start to u.

    Piece ``p`` starts at ``p_start[p]`` and lies in vertical segment ``p_v[p]`` and cant
    segment ``p_c[p]``; the integrand is ``sqrt(1 + (g + (D_L' + D_R')/2)^2)``.
    """
    for i in range(u.shape[0]):
        p = piece[i]
        a = p_start[p]
        kv = p_v[p]
        kc = p_c[p]
        L = c_length[kc]
        dmean = 0.5 * ((d1[kc, 0] - d0[kc, 0]) + (d1[kc, 1] - d0[kc, 1])) / L
        half = 0.5 * (u[i] - a)
        acc = 0.0
        for q in range(gl_x.shape[0]):
            x = a + half * (gl_x[q] + 1.0)
            g = g0[kv] + c[kv] * (x - v_start[kv])
            t = min(max((x - c_start[kc]) / L, 0.0), 1.0)
            dz = g + dmean * _blend(law[kc], t, _D)
            acc += gl_w[q] * math.sqrt(1.0 + dz * dz)
        out[i] = p_cum[p] + half * acc
