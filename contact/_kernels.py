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
def _locus_point(yw, zw, dzw, rnom, e, M, o):
    """Point of the wheel circle through profile point ``yw`` whose wheel normal is
    perpendicular to the rail's local X axis (the contact locus), in rail-local coordinates.

    Wheel body coordinates (mirrored so that y runs to this wheel's field side):
    ``p = (rho sin th, e + yw, -rho cos th)``, ``rho = rnom - zw``; local ``L = M p + o``.
    """
    tx = M[0, 0]
    ty = M[0, 1]
    tz = M[0, 2]
    R = math.sqrt(tx * tx + tz * tz)
    alpha = math.atan2(tz, tx)
    arg = -dzw * ty / R
    if arg > 1.0:
        arg = 1.0
    if arg < -1.0:
        arg = -1.0
    th = alpha + math.asin(arg)
    rho = rnom - zw
    px = rho * math.sin(th)
    py = e + yw
    pz = -rho * math.cos(th)
    X = M[0, 0] * px + M[0, 1] * py + M[0, 2] * pz + o[0]
    Y = M[1, 0] * px + M[1, 1] * py + M[1, 2] * pz + o[1]
    Z = M[2, 0] * px + M[2, 1] * py + M[2, 2] * pz + o[2]
    return X, Y, Z, th, rho


@numba.jit(**JIT)
def _gap_at(yw, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, row):
    """Gap of the locus point of wheel coordinate ``yw``; fills ``row`` when given."""
    zw, dzw, ddzw = _hermite(yw, wy, wz, wdz, wddz)
    X, Y, Z, th, rho = _locus_point(yw, zw, dzw, rnom, e, M, o)
    if Y < ry[0] or Y > ry[ry.shape[0] - 1]:
        return np.inf
    zr, dzr, ddzr = _hermite(Y, ry, rz, rdz, rddz)
    kl = _linear(Y, ry, rkl)
    g = Z - (zr - 0.5 * kl * X * X)
    if row.shape[0] > 0:
        row[C_YW] = yw
        row[C_THETA] = th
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
    for i in range(n):
        iw = i * stride
        ys[i] = wy[iw]
        zw = wz[iw]
        dzw = wdz[iw]
        X, Y, Z, th, rho = _locus_point(wy[iw], zw, dzw, rnom, e, M, o)
        if Y < ry[0] or Y > ry[ry.shape[0] - 1]:
            g[i] = np.inf
        else:
            zr, dzr, ddzr = _hermite(Y, ry, rz, rdz, rddz)
            kl = _linear(Y, ry, rkl)
            g[i] = Z - (zr - 0.5 * kl * X * X)
    # discrete local minima (interior samples)
    cand = np.empty(n, dtype=np.int64)
    nc = 0
    for i in range(1, n - 1):
        # (a minimum next to the end of the rail section is the section's edge, not a contact)
        if g[i] < g[i - 1] and g[i] <= g[i + 1] and g[i - 1] < np.inf and g[i + 1] < np.inf:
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
