"""Numba kernels of :mod:`contact` (all in one file so that ``cache=True`` stays valid).

Each kernel takes arrays and scalars only, does no validation, and is paired with a public
function that validates its input:

* :func:`_search_poses` <-> :func:`contact.search.wheelset_contacts` and
  :func:`contact.search.wheel_contacts` (contact locus of a wheel on a rail cross-section);
* :func:`_hermite` <-> :class:`contact.search.RailSection` (table lookup).

Output columns of :func:`_search_poses` are the ``C_*`` constants below.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from contact._config import JIT
from contact._creep_kernels import _combined_one, _hertz_from_approach

# columns of one contact row
C_YW = 0  # wheel profile lateral coordinate (m)
C_THETA = 1  # angle of the contact point on the wheel circle (rad, 0 at the bottom)
C_X = 2  # contact point in the rail's local frame: along the rail (m)
C_Y = 3  # lateral, field side positive (m)
C_Z = 4  # height of the wheel point (m)
C_GAP = 5  # vertical gap wheel - rail (m), negative when penetrating
C_ZR = 6  # rail height at C_Y
C_DZR = 7  # rail slope dz/dY
C_DDZR = 8  # rail d2z/dY2 (1/m)
C_KLR = 9  # rail longitudinal principal curvature (1/m, convex positive)
C_ZW = 10  # wheel profile height z_w(y_w)
C_DZW = 11  # wheel profile slope
C_DDZW = 12  # wheel profile second derivative (1/m)
C_RHO = 13  # rolling radius (m)
N_COLS = 14

_GOLD = 0.5 * (3.0 - math.sqrt(5.0))


@numba.jit(**JIT)
def _interval(x, xs):
    """Index k with xs[k] <= x < xs[k+1] (clipped to the table).

    The tables are nearly uniform: start from the uniform guess and walk.
    """
    n = xs.shape[0]
    k = int((x - xs[0]) / (xs[n - 1] - xs[0]) * (n - 1))
    if k < 0:
        k = 0
    if k > n - 2:
        k = n - 2
    while k > 0 and xs[k] > x:
        k -= 1
    while k < n - 2 and xs[k + 1] <= x:
        k += 1
    return k


@numba.jit(**JIT)
def _hermite(x, xs, f, df, ddf):
    """Cubic Hermite value and slope from (f, df) and linear second derivative at ``x``."""
    k = _interval(x, xs)
    h = xs[k + 1] - xs[k]
    t = (x - xs[k]) / h
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    v = h00 * f[k] + h10 * h * df[k] + h01 * f[k + 1] + h11 * h * df[k + 1]
    d00 = (6.0 * t2 - 6.0 * t) / h
    d10 = 3.0 * t2 - 4.0 * t + 1.0
    d01 = (-6.0 * t2 + 6.0 * t) / h
    d11 = 3.0 * t2 - 2.0 * t
    d = d00 * f[k] + d10 * df[k] + d01 * f[k + 1] + d11 * df[k + 1]
    dd = (1.0 - t) * ddf[k] + t * ddf[k + 1]
    return v, d, dd


@numba.jit(**JIT)
def _linear(x, xs, f):
    k = _interval(x, xs)
    t = (x - xs[k]) / (xs[k + 1] - xs[k])
    return (1.0 - t) * f[k] + t * f[k + 1]


@numba.jit(**JIT)
def _locus_constants(M):
    """``(cos alpha, sin alpha, t_y / R)`` of the contact locus for the placement ``M``:
    the rail axis in wheel coordinates is ``t = M[0]``, ``R = sqrt(t_x^2 + t_z^2)``,
    ``alpha = atan2(t_z, t_x)``."""
    tx = M[0, 0]
    ty = M[0, 1]
    tz = M[0, 2]
    R = math.sqrt(tx * tx + tz * tz)
    return tx / R, tz / R, ty / R


@numba.jit(**JIT)
def _locus_point(yw, zw, dzw, rnom, e, M, o, ca, sa, kty):
    """Point of the wheel circle through profile point ``yw`` whose wheel normal is
    perpendicular to the rail's local X axis (the contact locus), in rail-local coordinates.

    Wheel body coordinates (mirrored so that y runs to this wheel's field side):
    ``p = (rho sin th, e + yw, -rho cos th)``, ``rho = rnom - zw``; local ``L = M p + o``.
    The locus condition :math:`t_x \\sin\\theta - t_z \\cos\\theta = -z_w' t_y` gives
    :math:`\\theta = \\alpha + \\beta`, :math:`\\sin\\beta = -z_w' t_y / R` (no trigonometric
    call per point); returns ``(X, Y, Z, sin th, cos th, rho)``.
    """
    sb = -dzw * kty
    if sb > 1.0:
        sb = 1.0
    if sb < -1.0:
        sb = -1.0
    cb = math.sqrt(1.0 - sb * sb)
    sth = sa * cb + ca * sb
    cth = ca * cb - sa * sb
    rho = rnom - zw
    px = rho * sth
    py = e + yw
    pz = -rho * cth
    X = M[0, 0] * px + M[0, 1] * py + M[0, 2] * pz + o[0]
    Y = M[1, 0] * px + M[1, 1] * py + M[1, 2] * pz + o[1]
    Z = M[2, 0] * px + M[2, 1] * py + M[2, 2] * pz + o[2]
    return X, Y, Z, sth, cth, rho


@numba.jit(**JIT)
def _gap_at(yw, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, row):
    """Gap of the locus point of wheel coordinate ``yw``; fills ``row`` when given."""
    zw, dzw, ddzw = _hermite(yw, wy, wz, wdz, wddz)
    ca, sa, kty = _locus_constants(M)
    X, Y, Z, sth, cth, rho = _locus_point(yw, zw, dzw, rnom, e, M, o, ca, sa, kty)
    if Y < ry[0] or Y > ry[ry.shape[0] - 1]:
        return np.inf
    zr, dzr, ddzr = _hermite(Y, ry, rz, rdz, rddz)
    kl = _linear(Y, ry, rkl)
    g = Z - (zr - 0.5 * kl * X * X)
    if row.shape[0] > 0:
        row[C_YW] = yw
        row[C_THETA] = math.atan2(sth, cth)
        row[C_X] = X
        row[C_Y] = Y
        row[C_Z] = Z
        row[C_GAP] = g
        row[C_ZR] = zr - 0.5 * kl * X * X
        row[C_DZR] = dzr
        row[C_DDZR] = ddzr
        row[C_KLR] = kl
        row[C_ZW] = zw
        row[C_DZW] = dzw
        row[C_DDZW] = ddzw
        row[C_RHO] = rho
    return g


@numba.jit(**JIT)
def _search_wheel(wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl,
                  prominence, window, refine_abs, stride, out):
    """All gap minima of one wheel on one rail cross-section; returns their number.

    The gap is scanned at every ``stride``-th wheel sample; ``out`` is
    ``(max_contacts, N_COLS)``; rows are sorted by increasing gap.
    """
    nw = wy.shape[0]
    n = (nw - 1) // stride + 1
    g = np.empty(n)
    ys = np.empty(n)
    empty = np.empty(0)
    ca, sa, kty = _locus_constants(M)
    # wheel samples whose lateral position can fall on the rail section (Y is e + y_w
    # times M[1, 1] plus terms of the order of the radius times small angles)
    span = 0.2 * rnom * (abs(M[1, 0]) + abs(M[1, 2])) + 1e-3
    for i in range(n):
        iw = i * stride
        ys[i] = wy[iw]
        ylin = M[1, 1] * (e + wy[iw]) + o[1]
        if ylin < ry[0] - span or ylin > ry[ry.shape[0] - 1] + span:
            g[i] = np.inf
            continue
        zw = wz[iw]
        dzw = wdz[iw]
        X, Y, Z, sth, cth, rho = _locus_point(wy[iw], zw, dzw, rnom, e, M, o, ca, sa, kty)
        if Y < ry[0] or Y > ry[ry.shape[0] - 1]:
            g[i] = np.inf
        else:
            zr, dzr, ddzr = _hermite(Y, ry, rz, rdz, rddz)
            kl = _linear(Y, ry, rkl)
            g[i] = Z - (zr - 0.5 * kl * X * X)
    # discrete local minima (interior samples)
    cand = np.empty(n, dtype=np.int64)
    nc = 0
    # a minimum next to an end of the rail section is the section's edge, not a contact,
    # except at a steep gauge-side end (slope above 45 deg: a flange on the gauge face below
    # the last point of the profile)
    gauge_edge = rdz[0] > 1.0
    for i in range(1, n - 1):
        if (g[i] < g[i - 1] and g[i] <= g[i + 1] and g[i + 1] < np.inf
                and (g[i - 1] < np.inf or gauge_edge)):
            cand[nc] = i
            nc += 1
    if nc == 0:
        return 0
    # merge minima not separated by a hump higher than ``prominence`` (stack sweep)
    stack = np.empty(nc, dtype=np.int64)
    ns = 0
    for c in range(nc):
        m = cand[c]
        keep = True
        while ns > 0:
            top = stack[ns - 1]
            hump = g[top]
            for k in range(top, m + 1):
                if g[k] > hump:
                    hump = g[k]
            if hump - max(g[top], g[m]) >= prominence:
                break
            if g[m] < g[top]:
                ns -= 1
            else:
                keep = False
                break
        if keep:
            stack[ns] = m
            ns += 1
    gmin = np.inf
    for c in range(ns):
        if g[stack[c]] < gmin:
            gmin = g[stack[c]]
    # the lowest minima within the window, by increasing gap
    order = np.argsort(np.array([g[stack[c]] for c in range(ns)]))
    count = 0
    maxc = out.shape[0]
    for q in range(ns):
        i = stack[order[q]]
        if g[i] > gmin + window or count >= maxc:
            break
        # golden-section refinement on [y_{i-1}, y_{i+1}]
        a = ys[i - 1]
        b = ys[i + 1]
        x1 = a + _GOLD * (b - a)
        x2 = b - _GOLD * (b - a)
        f1 = _gap_at(x1, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
        f2 = _gap_at(x2, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
        while b - a > refine_abs:
            if f1 <= f2:
                b = x2
                x2 = x1
                f2 = f1
                x1 = a + _GOLD * (b - a)
                f1 = _gap_at(x1, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl,
                             empty)
            else:
                a = x1
                x1 = x2
                f1 = f2
                x2 = b - _GOLD * (b - a)
                f2 = _gap_at(x2, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl,
                             empty)
        xm = 0.5 * (a + b)
        gm = _gap_at(xm, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, out[count])
        if gm > g[i]:  # refinement left the sample minimum (flat gap): keep the sample
            _gap_at(ys[i], wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl,
                    out[count])
        count += 1
    return count


@numba.jit(**JIT)
def _search_poses(wy, wz, wdz, wddz, rnom, e, Ms, os, ry, rz, rdz, rddz, rkl,
                  prominence, window, refine_abs, stride, out, counts):
    """:func:`_search_wheel` for ``P`` placements ``Ms (P, 3, 3)``, ``os (P, 3)``;
    ``out (P, max_contacts, N_COLS)``, ``counts (P,)``."""
    for p in range(Ms.shape[0]):
        counts[p] = _search_wheel(wy, wz, wdz, wddz, rnom, e, Ms[p], os[p], ry, rz, rdz,
                                  rddz, rkl, prominence, window, refine_abs, stride,
                                  out[p])


# ---------------------------------------------------------------------- Hertz (hot path)
# columns appended to a contact row by :func:`_evaluate_wheelset`
C_DELTA = N_COLS  # contact angle (rad)
C_PEN = N_COLS + 1  # normal penetration (m)
C_KW0 = N_COLS + 2  # wheel curvatures (rolling, lateral)
C_KW1 = N_COLS + 3
C_KR0 = N_COLS + 4  # rail curvatures (rolling, lateral; lateral floored for Hertz)
C_KR1 = N_COLS + 5
C_A = N_COLS + 6  # relative curvatures
C_B = N_COLS + 7
C_N = N_COLS + 8  # normal force (N)
C_SA = N_COLS + 9  # semi-axes a (rolling), b (lateral) (m)
C_SB = N_COLS + 10
C_PMAX = N_COLS + 11  # peak pressure (Pa)
N_COLS_HERTZ = N_COLS + 12


@numba.jit(**JIT)
def _hertz_row(row, yaw, Es, floor):
    """Relative curvatures, load from the penetration and the ellipse of one contact row."""
    dzr = row[C_DZR]
    dzw = row[C_DZW]
    cr = 1.0 / math.sqrt(1.0 + dzr * dzr)
    cw = 1.0 / math.sqrt(1.0 + dzw * dzw)
    rho = row[C_RHO]
    row[C_DELTA] = math.atan(dzr)
    row[C_PEN] = -row[C_GAP] * cr
    kw0 = cw / rho
    kw1 = row[C_DDZW] * cw * cw * cw
    kr0 = row[C_KLR]
    kr1 = -row[C_DDZR] * cr * cr * cr
    row[C_KW0] = kw0
    row[C_KW1] = kw1
    row[C_KR0] = kr0
    row[C_KR1] = kr1
    if kw1 + kr1 < floor:
        kr1 = floor - kw1
    A, B = _combined_one(kw0, kw1, kr0, kr1, yaw)
    row[C_A] = A
    row[C_B] = B
    row[C_N] = 0.0
    row[C_SA] = 0.0
    row[C_SB] = 0.0
    row[C_PMAX] = 0.0
    d = row[C_PEN]
    if d <= 0.0 or A <= 0.0 or B <= 0.0:
        return
    N, a, b, pmax = _hertz_from_approach(A, B, d, Es)
    row[C_N] = N
    row[C_SA] = a
    row[C_SB] = b
    row[C_PMAX] = pmax


@numba.jit(**JIT)
def _evaluate_wheelset(pose, rbar, e, Q, q0, wys, wzs, wdzs, wddzs, nws, r0s, rys, rzs,
                       rdzs, rddzs, rkls, nrs, Es, floor, prominence, window, refine_abs,
                       stride, out, counts):
    """Search and Hertz of both wheels for one pose ``(y, z, roll, yaw, pitch)``.

    Wheel ``w`` (0 left, 1 right) uses table rows ``[:nws[w]]`` of ``wys[w]`` etc., the rail
    rows ``[:nrs[w]]``; ``Q (2, 3, 3)``, ``q0 (2, 3)`` map track to rail-local coordinates;
    ``out (2, max_contacts, N_COLS_HERTZ)``.
    """
    y, z, roll, yaw, pitch = pose[0], pose[1], pose[2], pose[3], pose[4]
    cz, sz = math.cos(yaw), math.sin(yaw)
    cx, sx = math.cos(roll), math.sin(roll)
    cy, sy = math.cos(pitch), math.sin(pitch)
    Rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    Ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    B = Rz @ Rx @ Ry
    c = np.array([0.0, y, rbar + z])
    for w in range(2):
        M = Q[w] @ B
        if w == 1:
            for i in range(3):
                M[i, 1] = -M[i, 1]
        o = Q[w] @ c + q0[w]
        nw = nws[w]
        nr = nrs[w]
        cnt = _search_wheel(wys[w, :nw], wzs[w, :nw], wdzs[w, :nw], wddzs[w, :nw], r0s[w], e,
                            M, o, rys[w, :nr], rzs[w, :nr], rdzs[w, :nr], rddzs[w, :nr],
                            rkls[w, :nr], prominence, window, refine_abs, stride, out[w])
        counts[w] = cnt
        for k in range(cnt):
            _hertz_row(out[w, k], yaw, Es, floor)
