"""Numba kernels of :mod:`contact.run`: the rigid contact of a wheelset at many stations.

Each kernel takes arrays and scalars only, does no validation, and is paired with a public
function that validates its input:

* :func:`_rigid_stations` <-> :func:`contact.run.run` (height and roll of the
  wheelset at which both wheels touch their rails, for every station at once, with the
  contact points of the locus search of :func:`contact.search.wheelset_contacts`).

The gap along the contact locus and the refinement of its minima are those of the
per-station search, shared with it (:func:`contact._kernels._gap_at`,
:func:`contact._kernels._refine_minimum`); the tables are uniform
(the interval lookup is then direct) and the rail is straight in its profile frame (no
longitudinal curvature).  What is specific here: the scan with a linear-time merge of the gap
minima, the tracking of known minima between small steps, the height-and-roll iteration of
many stations at once and the cols of the minima, so that thousands of stations run in
milliseconds.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from contact import _kernels as K
from contact._config import JIT, JIT_INNER
from contact._kernels import C_GAP, C_YW, N_COLS, _yaw_roll

__all__ = ["_rigid_stations", "N_COLS"]


@numba.jit(**JIT)
def _placement(A, R, F, r, sign, yaw, roll, y, zc, M, o):
    """Wheel coordinates (mirrored for this wheel) -> the rail's local coordinates.

    ``A`` track frame, ``R`` centreline point, ``F`` the rail's profile frame (columns
    ``T, j_p, k_p``), ``r`` the rail point; the wheelset frame ``B = R_z(yaw) R_x(roll)``
    relative to ``A``, its centre ``c = (0, y, zc)`` in track coordinates.  As
    :meth:`contact.search.TrackSection.placements`: ``M = F_loc^T A B D_w``,
    ``o = F_loc^T (R + A c - r)`` with ``F_loc = F diag(1, sign, 1)``,
    ``D_w = diag(1, sign, 1)``.
    """
    B = np.empty((3, 3))
    _yaw_roll(yaw, roll, B)
    # G = A B D_w: the wheelset's (mirrored) axes in global coordinates
    G = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            s = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]
            G[i, j] = sign * s if j == 1 else s
    d0 = R[0] + A[0, 1] * y + A[0, 2] * zc - r[0]
    d1 = R[1] + A[1, 1] * y + A[1, 2] * zc - r[1]
    d2 = R[2] + A[2, 1] * y + A[2, 2] * zc - r[2]
    for i in range(3):
        fi = sign if i == 1 else 1.0
        for j in range(3):
            M[i, j] = fi * (F[0, i] * G[0, j] + F[1, i] * G[1, j] + F[2, i] * G[2, j])
        o[i] = fi * (F[0, i] * d0 + F[1, i] * d1 + F[2, i] * d2)


#: lift (m) of a wheelset whose start pose gives a wheel no gap minimum (flange inside)
RAISE = 0.04
#: largest height change (m) of a wheel in one step of the rigid contact iteration
STEP_MAX = 2e-3
#: height steps (m) above which the minima are searched again rather than tracked
TRACK_MAX = 1e-4


@numba.jit(**JIT, inline="always")
def _gap(yw, w, r0, e, M, o, r, row):
    """Gap of the contact-locus point of wheel coordinate ``yw``: the shared
    :func:`contact._kernels._gap_at` on the tables ``w = (y, z, dz, ddz)`` of the wheel and
    ``r = (y, z, dz, ddz, k_long)`` of the rail (``k_long`` empty: a straight rail); fills
    ``row`` unless it is empty."""
    return K._gap_at(yw, w[0], w[1], w[2], w[3], r0, e, M, o, r[0], r[1], r[2], r[3], r[4],
                     row)


@numba.jit(**JIT, inline="always")
def _refine(w, r0, e, M, o, r, a, b, xs, gs, refine_abs, row):
    """Minimum of the gap on ``[a, b]`` (the shared :func:`contact._kernels._refine_minimum`);
    fills ``row``, returns the gap."""
    return K._refine_minimum(w[0], w[1], w[2], w[3], r0, e, M, o, r[0], r[1], r[2], r[3],
                             r[4], a, b, xs, gs, refine_abs, row)


@numba.jit(**JIT_INNER)
def _wheel_minima(w, r0, e, M, o, r, ns, prominence, window, refine_abs, out, g, ys):
    """All gap minima of one wheel (``ns`` scan points); rows by increasing gap; count."""
    empty = out[0, :0]
    x0 = w[0][0]
    span = w[0][w[0].shape[0] - 1] - x0
    dy = span / (ns - 1)
    for i in range(ns):
        ys[i] = x0 + dy * i
        g[i] = _gap(ys[i], w, r0, e, M, o, r, empty)
    # discrete interior minima, merged when the hump between them is below ``prominence``
    maxc = out.shape[0]
    cand = np.empty(ns, dtype=np.int64)
    nc = 0
    hump = -np.inf
    for i in range(1, ns - 1):
        if g[i] > hump:
            hump = g[i]
        # a minimum next to the end of the rail section counts (a flange on a steep gauge
        # face); one outside the section on both sides does not
        if (g[i] < np.inf and g[i] < g[i - 1] and g[i] <= g[i + 1]
                and (g[i - 1] < np.inf or g[i + 1] < np.inf)):
            if nc > 0 and hump - max(g[cand[nc - 1]], g[i]) < prominence:
                if g[i] < g[cand[nc - 1]]:
                    cand[nc - 1] = i
            else:
                cand[nc] = i
                nc += 1
            hump = g[i]
    if nc == 0:
        return 0
    gmin = np.inf
    for c in range(nc):
        if g[cand[c]] < gmin:
            gmin = g[cand[c]]
    count = 0
    used = np.zeros(nc, dtype=np.bool_)
    while count < maxc:
        best = -1
        for c in range(nc):
            if not used[c] and (best < 0 or g[cand[c]] < g[cand[best]]):
                best = c
        if best < 0 or g[cand[best]] > gmin + window:
            break
        used[best] = True
        i = cand[best]
        _refine(w, r0, e, M, o, r, ys[i - 1], ys[i + 1], ys[i], g[i], refine_abs, out[count])
        count += 1
    # sort the rows by increasing gap (insertion sort, at most ``maxc`` rows)
    for p in range(1, count):
        q = p
        while q > 0 and out[q, C_GAP] < out[q - 1, C_GAP]:
            for c in range(out.shape[1]):
                tmp = out[q, c]
                out[q, c] = out[q - 1, c]
                out[q - 1, c] = tmp
            q -= 1
    return count


@numba.jit(**JIT_INNER)
def _track_minima(w, r0, e, M, o, r, count, half, refine_abs, out):
    """Re-refine ``count`` known minima (rows of ``out``) within ``+-half`` of their wheel
    coordinate after a small change of the placement; rows re-sorted by gap."""
    empty = out[0, :0]
    for c in range(count):
        yc = out[c, C_YW]
        gc = _gap(yc, w, r0, e, M, o, r, empty)
        _refine(w, r0, e, M, o, r, yc - half, yc + half, yc, gc, refine_abs, out[c])
    for p in range(1, count):
        q = p
        while q > 0 and out[q, C_GAP] < out[q - 1, C_GAP]:
            for k in range(out.shape[1]):
                tmp = out[q, k]
                out[q, k] = out[q - 1, k]
                out[q - 1, k] = tmp
            q -= 1
    return count


@numba.jit(**JIT_INNER)
def _cols(w, r0, e, M, o, r, count, step, out, col, parent):
    """Col of each gap minimum: the highest gap on the way to the nearest lower minimum.

    Rows ``out[:count]`` are sorted by increasing gap; ``col[0] = inf`` (the lowest minimum);
    for ``k >= 1`` the gap is sampled every ``step`` (m) of the wheel coordinate between minimum
    ``k`` and each lower minimum ``j < k``, its largest sample refined by a parabola through
    its neighbours, and ``col[k]`` is the smallest such maximum over ``j`` (the topographic
    col), ``parent[k]`` that ``j`` (``-1`` for the lowest and empty rows).  Continuous in the
    placement where the minima are."""
    empty = out[0, :0]
    col[0] = np.inf
    parent[0] = -1
    for k in range(1, count):
        best = np.inf
        parent[k] = 0
        yk = out[k, C_YW]
        for j in range(k):
            yj = out[j, C_YW]
            a = min(yk, yj)
            b = max(yk, yj)
            m = max(2, int(math.ceil((b - a) / step)))
            h = (b - a) / m
            gmax = -np.inf
            imax = 0
            for i in range(1, m):
                gi = _gap(a + h * i, w, r0, e, M, o, r, empty)
                if gi > gmax:
                    gmax = gi
                    imax = i
            if imax > 0 and np.isfinite(gmax):
                gl = _gap(a + h * (imax - 1), w, r0, e, M, o, r, empty)
                gr = _gap(a + h * (imax + 1), w, r0, e, M, o, r, empty)
                den = gl - 2.0 * gmax + gr
                if den < 0.0 and np.isfinite(den):
                    t = 0.5 * (gl - gr) / den
                    gmax = gmax - 0.25 * (gl - gr) * t
            if imax == 0:
                gmax = max(out[j, C_GAP], out[k, C_GAP])
            if gmax < best:
                best = gmax
                parent[k] = j
        col[k] = max(best, out[k, C_GAP])
    for k in range(count, col.shape[0]):
        col[k] = np.inf
        parent[k] = -1


@numba.jit(**JIT)
def _rigid_stations(wL, wR, r0L, r0R, e, rL_tab, rR_tab, A, R, FL, rL, FR, rR, y, yaw, ns,
                    prominence, window, refine_abs, gap_abs, max_iter, rescan, col_step, z,
                    roll, rows, counts, iters, cols, parents):
    """Rigid contact of a wheelset at ``n`` stations.

    ``wL``, ``wR``, ``rL_tab``, ``rR_tab``: uniform profile tables ``(x0 (1,), h (1,), f, df,
    ddf)`` of the wheels and rails.  Inputs per station ``i``: ``A[i]`` track frame, ``R[i]``
    centreline point, ``FL[i]``, ``rL[i]``, ``FR[i]``, ``rR[i]`` the rails' profile frames and
    points, ``y[i]`` lateral shift, ``yaw[i]``; ``z[i]``, ``roll[i]`` the start values,
    overwritten with the solution (a station starts from the previous one's solution).  The
    wheel heights ``v = z +- e sin(roll)`` are lowered by each wheel's smallest gap until both
    gaps are below ``gap_abs`` (as :func:`contact.equilibrium.rigid_contact`), by Broyden's
    method on the two gaps (rank-one updates of the 2 x 2 Jacobian from the identity, steps
    of at most ``STEP_MAX``).

    ``rescan``: each station starts from its own ``z[i]``, ``roll[i]`` (the result of a station
    then depends on no other station) and, once converged, both wheels are scanned again at
    the final pose and the iteration continues while that finds a lower minimum than the
    tracked ones.

    Outputs: ``rows (n, 2, max_contacts, N_COLS)`` the contact rows of each wheel (0 left,
    1 right) in the rail's local frame, ``counts (n, 2)``, ``iters (n,)`` (``-1``: a wheel
    without contact, ``max_iter + 1``: not converged), ``cols (n, 2, max_contacts)`` the col of
    each minimum at the final pose (:func:`_cols`, sampled every ``col_step``) and
    ``parents`` the lower minimum each col leads to.
    """
    n = A.shape[0]
    rbar = 0.5 * (r0L + r0R)
    M = np.empty((3, 3))
    o = np.empty(3)
    g = np.empty(ns)
    ys = np.empty(ns)
    z0 = z[0]
    roll0 = roll[0]
    zi = z0
    ri = roll0
    span_local = 2.0 * (wL[0][wL[0].shape[0] - 1] - wL[0][0]) / (ns - 1)
    for i in range(n):
        if rescan:  # independent stations: each from its own start values
            zi = z[i]
            ri = roll[i]
        vl = zi + e * math.sin(ri)
        vr = zi - e * math.sin(ri)
        it = 0
        raised = False
        pvl = vl
        pvr = vr
        pgl = 0.0
        pgr = 0.0
        scan = True
        J00 = 1.0
        J01 = 0.0
        J10 = 0.0
        J11 = 1.0
        while True:
            _placement(A[i], R[i], FL[i], rL[i], 1.0, yaw[i], ri, y[i], rbar + zi, M, o)
            if scan:
                cl = _wheel_minima(wL, r0L, e, M, o, rL_tab, ns, prominence, window,
                                   refine_abs, rows[i, 0], g, ys)
            else:
                cl = _track_minima(wL, r0L, e, M, o, rL_tab, counts[i, 0], span_local,
                                   refine_abs, rows[i, 0])
            _placement(A[i], R[i], FR[i], rR[i], -1.0, yaw[i], ri, y[i], rbar + zi, M, o)
            if scan:
                cr = _wheel_minima(wR, r0R, e, M, o, rR_tab, ns, prominence, window,
                                   refine_abs, rows[i, 1], g, ys)
            else:
                cr = _track_minima(wR, r0R, e, M, o, rR_tab, counts[i, 1], span_local,
                                   refine_abs, rows[i, 1])
            counts[i, 0] = cl
            counts[i, 1] = cr
            if (cl == 0 or cr == 0) and it == 0 and not raised:
                # started too low (a flange inside the rail): lift the wheelset clear, rescan
                raised = True
                zi += RAISE
                vl += RAISE
                vr += RAISE
                continue
            if cl == 0 or cr == 0:
                it = -1
                break
            gl = rows[i, 0, 0, C_GAP]
            gr = rows[i, 1, 0, C_GAP]
            if abs(gl) < gap_abs and abs(gr) < gap_abs:
                if rescan and not scan:
                    scan = True  # converged on tracked minima: check with a full scan
                    continue
                break
            scan = False
            it += 1
            if it > max_iter:
                break
            # both wheels' heights by Broyden's method on the two gaps (Jacobian estimate
            # from the identity: each wheel's gap follows its own height; at a flange contact
            # the roll couples the wheels, which the rank-one updates pick up)
            if it > 1:
                dvl = vl - pvl
                dvr = vr - pvr
                dd = dvl * dvl + dvr * dvr
                if dd > 0.0:
                    rl_ = (gl - pgl) - (J00 * dvl + J01 * dvr)
                    rr_ = (gr - pgr) - (J10 * dvl + J11 * dvr)
                    J00 += rl_ * dvl / dd
                    J01 += rl_ * dvr / dd
                    J10 += rr_ * dvl / dd
                    J11 += rr_ * dvr / dd
            det = J00 * J11 - J01 * J10
            if not (J00 > 0.05 and J11 > 0.05 and det > 1e-3 * J00 * J11):
                J00 = 1.0
                J01 = 0.0
                J10 = 0.0
                J11 = 1.0
                det = 1.0
            stl = (J11 * gl - J01 * gr) / det
            str_ = (-J10 * gl + J00 * gr) / det
            big = max(abs(stl), abs(str_))
            if big > STEP_MAX:
                stl *= STEP_MAX / big
                str_ *= STEP_MAX / big
            # a large step may carry a tracked minimum off its bracket: scan again
            scan = big > TRACK_MAX
            pvl = vl
            pvr = vr
            pgl = gl
            pgr = gr
            vl -= stl
            vr -= str_
            zi = 0.5 * (vl + vr)
            s = (vl - vr) / (2.0 * e)
            if s > 1.0:
                s = 1.0
            if s < -1.0:
                s = -1.0
            ri = math.asin(s)
        z[i] = zi
        roll[i] = ri
        iters[i] = it
        if it >= 0:
            _placement(A[i], R[i], FL[i], rL[i], 1.0, yaw[i], ri, y[i], rbar + zi, M, o)
            _cols(wL, r0L, e, M, o, rL_tab, counts[i, 0], col_step, rows[i, 0], cols[i, 0],
                  parents[i, 0])
            _placement(A[i], R[i], FR[i], rR[i], -1.0, yaw[i], ri, y[i], rbar + zi, M, o)
            _cols(wR, r0R, e, M, o, rR_tab, counts[i, 1], col_step, rows[i, 1], cols[i, 1],
                  parents[i, 1])
        if it < 0 or it > max_iter:  # the next station starts afresh
            zi = z0
            ri = roll0
