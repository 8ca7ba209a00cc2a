"""Numba kernels of :mod:`contact` (all in one file so that ``cache=True`` stays valid).

Each kernel takes arrays and scalars only, does no validation, and is paired with a public
function that validates its input:

* :func:`_search_poses` <-> :func:`contact.search.wheelset_contacts` and
  :func:`contact.search.wheel_contacts` (contact locus of a wheel on a rail cross-section);
* :func:`_hermite` <-> :class:`contact.search.RailSection` (table lookup);
* :func:`_evaluate_wheelset` <-> :meth:`contact.equilibrium.ContactEvaluator.evaluate` (search
  and Hertz of both wheels, with the Hertz solution of :mod:`contact._creep_kernels` shared
  with :mod:`contact.hertz`);
* :func:`_evaluate_creep` <-> :meth:`contact.equilibrium.ContactEvaluator.evaluate_creep`
  (plus contact frames, creepages, FASTSIM and the free-rolling pitch rate).

Output columns of :func:`_search_poses` are the ``C_*`` constants below, those of the creep
rows of :func:`_evaluate_creep` the ``K_*`` constants.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from contact._config import JIT, JIT_INNER
from contact._creep_kernels import _combined_one, _fastsim_one, _flex_one, _hertz_from_approach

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


@numba.jit(**JIT, inline="always")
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


@numba.jit(**JIT, inline="always")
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


@numba.jit(**JIT, inline="always")
def _linear(x, xs, f):
    k = _interval(x, xs)
    t = (x - xs[k]) / (xs[k + 1] - xs[k])
    return (1.0 - t) * f[k] + t * f[k + 1]


@numba.jit(**JIT, inline="always")
def _yaw_roll(yaw, roll, B):
    """``B = R_z(yaw) R_x(roll)`` (3, 3), the wheelset axes relative to the track frame."""
    cz, sz = math.cos(yaw), math.sin(yaw)
    cx, sx = math.cos(roll), math.sin(roll)
    B[0, 0], B[0, 1], B[0, 2] = cz, -sz * cx, sz * sx
    B[1, 0], B[1, 1], B[1, 2] = sz, cz * cx, -cz * sx
    B[2, 0], B[2, 1], B[2, 2] = 0.0, sx, cx


@numba.jit(**JIT, inline="always")
def _locus_constants(M):
    """``(cos alpha, sin alpha, t_y / R)`` of the contact locus for the placement ``M``:
    the rail axis in wheel coordinates is ``t = M[0]``, ``R = sqrt(t_x^2 + t_z^2)``,
    ``alpha = atan2(t_z, t_x)``."""
    tx = M[0, 0]
    ty = M[0, 1]
    tz = M[0, 2]
    R = math.sqrt(tx * tx + tz * tz)
    return tx / R, tz / R, ty / R


@numba.jit(**JIT, inline="always")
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


# not inline="always": the refinement calls it at nine places, and numba-level inlining
# copies it into each (the main job's first run took 108 s instead of 34 s)
@numba.jit(**JIT)
def _gap_at(yw, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, row):
    """Gap of the locus point of wheel coordinate ``yw``; fills ``row`` when given (length
    > 0).  ``rkl`` the rail's longitudinal curvature per sample (empty: a straight rail).
    Shared by the per-station search and the batched run kernels
    (:mod:`contact._run_kernels`)."""
    zw, dzw, ddzw = _hermite(yw, wy, wz, wdz, wddz)
    ca, sa, kty = _locus_constants(M)
    X, Y, Z, sth, cth, rho = _locus_point(yw, zw, dzw, rnom, e, M, o, ca, sa, kty)
    if Y < ry[0] or Y > ry[ry.shape[0] - 1]:
        return np.inf
    zr, dzr, ddzr = _hermite(Y, ry, rz, rdz, rddz)
    kl = _linear(Y, ry, rkl) if rkl.shape[0] > 0 else 0.0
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


#: bracket width (m) at which the golden-section refinement of a gap minimum hands over to
#: successive parabolic steps (:func:`_refine_minimum`)
PARABOLA_START = 2e-5


@numba.jit(**JIT)
def _refine_minimum(wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, a, b, xs, gs,
                    refine_abs, row):
    """Minimum of the gap on ``[a, b]``: golden section down to ``PARABOLA_START`` (m), then
    successive parabolic steps until a step is below ``refine_abs``; fills ``row`` and returns
    the gap.  ``xs``, ``gs``: the best sample, kept if the refinement does not improve on it
    (a flat gap)."""
    empty = row[:0]
    x1 = a + _GOLD * (b - a)
    x2 = b - _GOLD * (b - a)
    f1 = _gap_at(x1, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
    f2 = _gap_at(x2, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
    while b - a > max(PARABOLA_START, refine_abs):
        if f1 <= f2:
            b = x2
            x2 = x1
            f2 = f1
            x1 = a + _GOLD * (b - a)
            f1 = _gap_at(x1, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
        else:
            a = x1
            x1 = x2
            f1 = f2
            x2 = b - _GOLD * (b - a)
            f2 = _gap_at(x2, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
    if f1 <= f2:
        xm, fm = x1, f1
    else:
        xm, fm = x2, f2
    h = 0.5 * (b - a)
    for _ in range(4):
        fl = _gap_at(xm - h, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
        fr = _gap_at(xm + h, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
        den = fl - 2.0 * fm + fr
        if not (den > 0.0) or not np.isfinite(den):
            break
        step = 0.5 * h * (fl - fr) / den
        if abs(step) > h:
            step = h if step > 0.0 else -h
        xn = xm + step
        fn = _gap_at(xn, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, empty)
        if fn <= fm:
            xm, fm = xn, fn
        h = max(abs(step), refine_abs)
        if abs(step) < refine_abs:
            break
    if fm <= gs:
        return _gap_at(xm, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, row)
    return _gap_at(xs, wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, row)


@numba.jit(**JIT_INNER)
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
    # the lowest minima within the window, by increasing gap (an insertion sort of the few
    # minima; numba's sort would be compiled into every caller)
    for c in range(1, ns):
        m = stack[c]
        k = c
        while k > 0 and g[stack[k - 1]] > g[m]:
            stack[k] = stack[k - 1]
            k -= 1
        stack[k] = m
    count = 0
    maxc = out.shape[0]
    for q in range(ns):
        i = stack[q]
        if g[i] > gmin + window or count >= maxc:
            break
        # refinement on [y_{i-1}, y_{i+1}] (the shared golden-section and parabolic search)
        _refine_minimum(wy, wz, wdz, wddz, rnom, e, M, o, ry, rz, rdz, rddz, rkl, ys[i - 1],
                        ys[i + 1], ys[i], g[i], refine_abs, out[count])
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


@numba.jit(**JIT_INNER)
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
    cy, sy = math.cos(pitch), math.sin(pitch)
    # B = Rz(yaw) Rx(roll) Ry(pitch), written out (numba's matrix product and nested-list
    # arrays would be compiled into every caller); the wheelset centre (0, y, rbar + z)
    zx = np.empty((3, 3))
    _yaw_roll(yaw, roll, zx)
    B = np.empty((3, 3))
    for i in range(3):
        B[i, 0] = zx[i, 0] * cy - zx[i, 2] * sy
        B[i, 1] = zx[i, 1]
        B[i, 2] = zx[i, 0] * sy + zx[i, 2] * cy
    cen = rbar + z
    M = np.empty((3, 3))
    o = np.empty(3)
    for w in range(2):
        Qw = Q[w]
        for i in range(3):
            for j in range(3):
                M[i, j] = Qw[i, 0] * B[0, j] + Qw[i, 1] * B[1, j] + Qw[i, 2] * B[2, j]
            o[i] = Qw[i, 1] * y + Qw[i, 2] * cen + q0[w, i]
        if w == 1:
            for i in range(3):
                M[i, 1] = -M[i, 1]
        nw = nws[w]
        nr = nrs[w]
        cnt = _search_wheel(wys[w, :nw], wzs[w, :nw], wdzs[w, :nw], wddzs[w, :nw], r0s[w], e,
                            M, o, rys[w, :nr], rzs[w, :nr], rdzs[w, :nr], rddzs[w, :nr],
                            rkls[w, :nr], prominence, window, refine_abs, stride, out[w])
        counts[w] = cnt
        for k in range(cnt):
            _hertz_row(out[w, k], yaw, Es, floor)


# ---------------------------------------------------------------------- creep (hot path)
# columns of a creep row filled by :func:`_evaluate_creep` (vectors in global coordinates
# unless named track)
K_XI, K_ETA, K_PHI = 0, 1, 2  # creepages (-, -, 1/m)
K_FX, K_FY, K_MZ = 3, 4, 5  # creep forces (N) and spin moment (N m) on the wheel, contact frame
K_P = 6  # contact point (3)
K_T = 9  # contact frame: rolling direction t (3), lateral l (3), normal n (3)
K_L = 12
K_N = 15
K_FT = 18  # force Fx t + Fy l + N n on the wheel in the track frame (3)
K_MT = 21  # spin moment Mz n in the track frame (3)
N_CREEP = 24


@numba.jit(**JIT_INNER)
def _creep_forces(table, out, counts, creep, c, v, w0, axle, rate, V, mu, G, nu, kind, nx, ny,
                  elliptic):
    """Creepages and FASTSIM forces of every contact at the pitch rate ``rate``; returns the
    total rolling moment ``sum ((P - c) x (Fx t + Fy l) + Mz n) . axle`` of the loaded ones."""
    w_0 = w0[0] + rate * axle[0]  # angular velocity (scalars: this runs per root step)
    w_1 = w0[1] + rate * axle[1]
    w_2 = w0[2] + rate * axle[2]
    moment = 0.0
    for s in range(2):
        for k in range(counts[s]):
            cr = creep[s, k]
            r0 = cr[K_P] - c[0]
            r1 = cr[K_P + 1] - c[1]
            r2 = cr[K_P + 2] - c[2]
            u0 = v[0] + w_1 * r2 - w_2 * r1
            u1 = v[1] + w_2 * r0 - w_0 * r2
            u2 = v[2] + w_0 * r1 - w_1 * r0
            xi = (u0 * cr[K_T] + u1 * cr[K_T + 1] + u2 * cr[K_T + 2]) / V
            eta = (u0 * cr[K_L] + u1 * cr[K_L + 1] + u2 * cr[K_L + 2]) / V
            phi = (w_0 * cr[K_N] + w_1 * cr[K_N + 1] + w_2 * cr[K_N + 2]) / V
            cr[K_XI] = xi
            cr[K_ETA] = eta
            cr[K_PHI] = phi
            N = out[s, k, C_N]
            fx = 0.0
            fy = 0.0
            mz = 0.0
            if N > 0.0:
                a = out[s, k, C_SA]
                b = out[s, k, C_SB]
                L1, L2, L3 = _flex_one(table, xi, eta, phi, a, b, N, mu, G, nu, kind)
                fx, fy, mz = _fastsim_one(a, b, N, mu, xi, eta, phi, L1, L2, L3, nx, ny,
                                          elliptic)
                f0 = fx * cr[K_T] + fy * cr[K_L]
                f1 = fx * cr[K_T + 1] + fy * cr[K_L + 1]
                f2 = fx * cr[K_T + 2] + fy * cr[K_L + 2]
                moment += ((r1 * f2 - r2 * f1) * axle[0] + (r2 * f0 - r0 * f2) * axle[1]
                           + (r0 * f1 - r1 * f0) * axle[2])
                moment += mz * (cr[K_N] * axle[0] + cr[K_N + 1] * axle[1]
                                + cr[K_N + 2] * axle[2])
            cr[K_FX] = fx
            cr[K_FY] = fy
            cr[K_MZ] = mz
    return moment


@numba.jit(**JIT)
def _evaluate_creep(pose, rbar, e, Q, q0, wys, wzs, wdzs, wddzs, nws, r0s, rys, rzs, rdzs,
                    rddzs, rkls, nrs, Es, floor, prominence, window, refine_abs, stride,
                    origins, local_frames, profile_frames, A, R, rates, solve, xtol, table, mu,
                    G, nu, kind, nx, ny, elliptic, direction, out, counts, creep):
    """Search, Hertz, contact frames, creepages and FASTSIM of a wheelset at one pose.

    :func:`_evaluate_wheelset` fills ``out``/``counts``; per contact the point and the rail
    normal follow from the rail-local row (``origins (2, 3)``, ``local_frames (2, 3, 3)``), the
    contact frame from the rail's own ``profile_frames (2, 3, 3)`` (first axis projected onto
    the contact plane, times ``direction``). The wheelset centre is ``R + A (0, y, rbar + z)``,
    its velocity ``V t + v_y j + v_z k`` and angular velocity ``roll t + yaw k + rate axle``
    (``rates = (V, v_y, v_z, yaw, roll, rate)`` in the track frame ``A = [t, j, k]``). With
    ``solve`` the pitch rate is the root of the total rolling moment (Illinois regula falsi,
    bracket ``V / r_mean (1 -+ 1e-3)`` stepped out by doubling).
    ``creep (2, max_contacts, N_CREEP)``.

    Returns ``(rate, status)``: status 0 done, 1 no loaded contact, 2 no bracket found.
    """
    _evaluate_wheelset(pose, rbar, e, Q, q0, wys, wzs, wdzs, wddzs, nws, r0s, rys, rzs, rdzs,
                       rddzs, rkls, nrs, Es, floor, prominence, window, refine_abs, stride,
                       out, counts)
    y, z, roll, yaw = pose[0], pose[1], pose[2], pose[3]
    cz, sz = math.cos(yaw), math.sin(yaw)
    cx, sx = math.cos(roll), math.sin(roll)
    # axle direction B[:, 1] of B = Rz Rx Ry (pitch does not move the axle), the centre, its
    # velocity and the angular velocity without the pitch rate, in the global frame
    V = rates[0]
    axle = np.empty(3)
    c = np.empty(3)
    v = np.empty(3)
    w0 = np.empty(3)
    for i in range(3):
        axle[i] = -A[i, 0] * sz * cx + A[i, 1] * cz * cx + A[i, 2] * sx
        c[i] = R[i] + A[i, 1] * y + A[i, 2] * (rbar + z)
        v[i] = V * A[i, 0] + rates[1] * A[i, 1] + rates[2] * A[i, 2]
        w0[i] = rates[4] * A[i, 0] + rates[3] * A[i, 2]
    rsum = 0.0
    nload = 0
    for s in range(2):
        F = local_frames[s]
        T = profile_frames[s]
        for k in range(counts[s]):
            row = out[s, k]
            cr = creep[s, k]
            dzr = row[C_DZR]
            cc = 1.0 / math.sqrt(1.0 + dzr * dzr)
            X, Y, Zr = row[C_X], row[C_Y], row[C_ZR]
            nl1, nl2 = -dzr * cc, cc
            p = np.empty(3)
            n = np.empty(3)
            for i in range(3):
                p[i] = origins[s, i] + F[i, 0] * X + F[i, 1] * Y + F[i, 2] * Zr
                n[i] = F[i, 1] * nl1 + F[i, 2] * nl2
                cr[K_P + i] = p[i]
                cr[K_N + i] = n[i]
            d = T[0, 0] * n[0] + T[1, 0] * n[1] + T[2, 0] * n[2]
            t = np.empty(3)
            for i in range(3):
                t[i] = T[i, 0] - d * n[i]
            tn = math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2])
            for i in range(3):
                cr[K_T + i] = direction * t[i] / tn
            cr[K_L] = n[1] * cr[K_T + 2] - n[2] * cr[K_T + 1]
            cr[K_L + 1] = n[2] * cr[K_T] - n[0] * cr[K_T + 2]
            cr[K_L + 2] = n[0] * cr[K_T + 1] - n[1] * cr[K_T]
            if row[C_N] > 0.0:
                q0_, q1_, q2_ = p[0] - c[0], p[1] - c[1], p[2] - c[2]
                qa = q0_ * axle[0] + q1_ * axle[1] + q2_ * axle[2]
                rsum += math.sqrt(max(0.0, q0_ * q0_ + q1_ * q1_ + q2_ * q2_ - qa * qa))
                nload += 1
    rate = rates[5]
    if solve:
        if nload == 0:
            return rate, 1
        base = V / (rsum / nload)
        width = 1e-3 * base
        lo, hi = base - width, base + width
        mlo = _creep_forces(table, out, counts, creep, c, v, w0, axle, lo, V, mu, G, nu, kind,
                            nx, ny, elliptic)
        mhi = _creep_forces(table, out, counts, creep, c, v, w0, axle, hi, V, mu, G, nu, kind,
                            nx, ny, elliptic)
        found = mlo * mhi <= 0.0
        for _ in range(30):
            if found:
                break
            # step out on the side of the smaller moment (the root lies beyond it)
            width *= 2.0
            if abs(mhi) < abs(mlo):
                lo, mlo = hi, mhi
                hi = hi + width
                mhi = _creep_forces(table, out, counts, creep, c, v, w0, axle, hi, V, mu, G,
                                    nu, kind, nx, ny, elliptic)
            else:
                hi, mhi = lo, mlo
                lo = max(lo - width, 0.5 * lo)
                mlo = _creep_forces(table, out, counts, creep, c, v, w0, axle, lo, V, mu, G,
                                    nu, kind, nx, ny, elliptic)
            found = mlo * mhi <= 0.0
        if not found:
            return rate, 2
        # Illinois: regula falsi, the weight of an end kept twice halved (both ends converge)
        tol = xtol * base
        rate = hi
        prev = lo
        for _ in range(200):
            rate = (lo * mhi - hi * mlo) / (mhi - mlo)
            m = _creep_forces(table, out, counts, creep, c, v, w0, axle, rate, V, mu, G, nu,
                              kind, nx, ny, elliptic)
            if m * mhi < 0.0:
                lo, mlo = hi, mhi
            else:
                mlo *= 0.5
            hi, mhi = rate, m
            if m == 0.0 or abs(hi - lo) <= tol or abs(rate - prev) <= 1e-3 * tol:
                break
            prev = rate
    _creep_forces(table, out, counts, creep, c, v, w0, axle, rate, V, mu, G, nu, kind, nx, ny,
                  elliptic)
    # track-frame force and spin moment
    for s in range(2):
        for k in range(counts[s]):
            cr = creep[s, k]
            N = out[s, k, C_N]
            for i in range(3):
                ft = 0.0
                mt = 0.0
                for j in range(3):
                    g = cr[K_FX] * cr[K_T + j] + cr[K_FY] * cr[K_L + j] + N * cr[K_N + j]
                    ft += A[j, i] * g
                    mt += A[j, i] * cr[K_MZ] * cr[K_N + j]
                cr[K_FT + i] = ft
                cr[K_MT + i] = mt
    return rate, 0
