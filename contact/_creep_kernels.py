"""Numba kernels of the tangential contact modules (:mod:`contact.creep`).

Kernels are named ``_<what>``, take arrays and scalars only and are wrapped by a documented
public function that validates the input: :func:`contact.hertz.ellipse` and
:func:`contact.hertz.load_from_approach` (``_hertz``, ``_hertz_load``),
:func:`contact.kalker.coefficients` (``_kalker``), :func:`contact.creep.flexibilities`
(``_flex``) and :func:`contact.creep.fastsim` (``_fastsim_all``). They are checked against
slow references in the tests: scipy's ``elliprf``/``elliprd`` and a scalar elliptic-integral
solve (Hertz), Kalker's table (coefficients) and ``naive_fastsim`` (FASTSIM). The scalar
helpers ``_hertz_one``, ``_hertz_from_approach``, ``_combined_one``, ``_flex_one`` and
``_fastsim_one`` are also the Hertz and FASTSIM steps of the wheelset kernels in
:mod:`contact._kernels` (one implementation for both).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from contact._config import JIT, JIT_INNER


@nb.jit(**JIT)
def _fastsim_one(a, b, N, mu, xi, eta, phi, L1, L2, L3, nx, ny, elliptic):
    """FASTSIM (Kalker 1982) on one Hertz ellipse; returns ``(Fx, Fy, Mz)`` on the wheel.

    ``ny`` strips of width ``dy = 2b/ny`` at ``y_j = -b + (j + 1/2) dy``; each strip has ``nx``
    elements of length ``dx = 2 a(y_j) / nx`` from the leading edge ``x = a(y_j)``, traction at
    the element centres ``x_i = a(y_j) - (i - 1/2) dx``. Adhesion step
    ``p <- p - h (xi/L1 - phi y/L3, eta/L2 + phi x_m/L3)`` over the distance ``h`` from the
    previous centre (``x_m`` its midpoint), projection onto the bound ``mu p_n(x_i, y_j)``
    where exceeded; forces by the midpoint rule. ``elliptic`` selects the Hertz bound
    ``3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2)``, else the parabolic
    ``2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)``.
    """
    dy = 2.0 * b / ny
    if elliptic:
        p0 = 3.0 * N / (2.0 * math.pi * a * b)
    else:
        p0 = 2.0 * N / (math.pi * a * b)
    wx0 = xi / L1
    wy0 = eta / L2
    ws = phi / L3
    Fx = 0.0
    Fy = 0.0
    Mz = 0.0
    for j in range(ny):
        y = -b + (j + 0.5) * dy
        yb = y / b
        s = 1.0 - yb * yb
        aj = a * math.sqrt(s)
        dx = 2.0 * aj / nx
        wx = wx0 - ws * y
        px = 0.0
        py = 0.0
        sx = 0.0
        sy = 0.0
        sm = 0.0
        for i in range(nx):
            x = aj - (i + 0.5) * dx
            if i == 0:
                h = 0.5 * dx
            else:
                h = dx
            xm = x + 0.5 * h
            px = px - h * wx
            py = py - h * (wy0 + ws * xm)
            xa = x / a
            r = s - xa * xa
            if r < 0.0:
                r = 0.0
            if elliptic:
                g = mu * p0 * math.sqrt(r)
            else:
                g = mu * p0 * r
            q = math.sqrt(px * px + py * py)
            if q > g:
                f = g / q
                px *= f
                py *= f
            sx += px
            sy += py
            sm += x * py - y * px
        Fx += sx * dx
        Fy += sy * dx
        Mz += sm * dx
    return Fx * dy, Fy * dy, Mz * dy


# ------------------------------------------------------------------ Carlson's integrals
@nb.jit(**JIT)
def _rf(x, y, z):
    """Carlson's ``R_F(x, y, z)`` by duplication (Carlson 1995, Numer. Algorithms 10, §2)."""
    for _ in range(200):
        A = (x + y + z) / 3.0
        X = 1.0 - x / A
        Y = 1.0 - y / A
        Z = -(X + Y)
        if max(abs(X), abs(Y), abs(Z)) < 1e-3:
            break
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        x = 0.25 * (x + lam)
        y = 0.25 * (y + lam)
        z = 0.25 * (z + lam)
    A = (x + y + z) / 3.0
    X = 1.0 - x / A
    Y = 1.0 - y / A
    Z = -(X + Y)
    E2 = X * Y - Z * Z
    E3 = X * Y * Z
    return (1.0 - E2 / 10.0 + E3 / 14.0 + E2 * E2 / 24.0 - 3.0 * E2 * E3 / 44.0) / math.sqrt(A)


@nb.jit(**JIT)
def _rd(x, y, z):
    """Carlson's ``R_D(x, y, z)`` by duplication (Carlson 1995, §2)."""
    s = 0.0
    fac = 1.0
    for _ in range(200):
        A = (x + y + 3.0 * z) / 5.0
        X = 1.0 - x / A
        Y = 1.0 - y / A
        Z = 1.0 - z / A
        if max(abs(X), abs(Y), abs(Z)) < 1e-3:
            break
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        s += fac / (sz * (z + lam))
        fac *= 0.25
        x = 0.25 * (x + lam)
        y = 0.25 * (y + lam)
        z = 0.25 * (z + lam)
    A = (x + y + 3.0 * z) / 5.0
    X = 1.0 - x / A
    Y = 1.0 - y / A
    Z = -(X + Y) / 3.0
    XY = X * Y
    Z2 = Z * Z
    E2 = XY - 6.0 * Z2
    E3 = (3.0 * XY - 8.0 * Z2) * Z
    E4 = 3.0 * (XY - Z2) * Z2
    E5 = XY * Z2 * Z
    ser = (1.0 - 3.0 * E2 / 14.0 + E3 / 6.0 + 9.0 * E2 * E2 / 88.0 - 3.0 * E4 / 22.0
           - 9.0 * E2 * E3 / 52.0 + 3.0 * E5 / 26.0)
    return 3.0 * s + fac * ser / (A * math.sqrt(A))


# ------------------------------------------------------------------ Hertz
@nb.jit(**JIT_INNER)
def _log_ratio(t):
    """``log(B1/A1)`` of an ellipse with ``p = (minor/major)^2 = exp(t)``."""
    p = math.exp(t)
    rf = _rf(0.0, p, 1.0)
    rd = _rd(0.0, p, 1.0)
    return math.log((3.0 * rf - rd) / (p * rd))


@nb.jit(**JIT_INNER)
def _hertz_p(ratio):
    """``p = (minor/major)^2`` of the Hertz ellipse for the curvature ratio ``B1/A1 >= 1``.

    Newton on ``t = log p`` against ``log(B1/A1)``, kept inside a bracket (bisection when a step
    leaves it); start ``p = ratio^(-4/3)`` (Greenwood 1997).
    """
    if ratio <= 1.0:
        return 1.0
    target = math.log(ratio)
    lo = math.log(min(1.0, 1e-3 / (ratio * ratio)))
    hi = 0.0
    t = min(max(-4.0 / 3.0 * target, lo), hi)
    h = 1e-7
    for _ in range(100):
        f = _log_ratio(t) - target
        if f == 0.0:
            break
        if f > 0.0:
            lo = t
        else:
            hi = t
        df = (_log_ratio(t + h) - _log_ratio(t - h)) / (2.0 * h)
        tn = t - f / df if df != 0.0 else 0.5 * (lo + hi)
        if not (lo < tn < hi):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-14 * max(1.0, abs(t)):
            t = tn
            break
        t = tn
    return min(math.exp(t), 1.0)


@nb.jit(**JIT_INNER)
def _hertz_one(A, B, N, Es):
    """Hertz ellipse of one contact: ``(a, b, pmax, approach, m, n)`` (``a`` along ``A``'s axis).

    ``major^3 = N R_D / (2 pi E* A1)``, ``minor = major sqrt(p)``, ``pmax = 3N/(2 pi a b)``,
    ``approach = 3 N R_F / (2 pi major E*)`` (Johnson 1985, §4.2; Carlson's ``R_F``, ``R_D`` at
    ``(0, p, 1)``); ``m, n`` the semi-axes over ``(3N / (4 E* (A + B)))^(1/3)``.
    """
    a_major = A <= B
    A1 = min(A, B)
    p = _hertz_p(max(A, B) / A1)
    rf = _rf(0.0, p, 1.0)
    rd = _rd(0.0, p, 1.0)
    major = (N * rd / (2.0 * math.pi * Es * A1)) ** (1.0 / 3.0)
    minor = major * math.sqrt(p)
    a = major if a_major else minor
    b = minor if a_major else major
    X = (3.0 * N / (4.0 * Es * (A + B))) ** (1.0 / 3.0)
    return (a, b, 3.0 * N / (2.0 * math.pi * major * minor),
            3.0 * N * rf / (2.0 * math.pi * major * Es), a / X, b / X)


@nb.jit(**JIT)
def _hertz_from_approach(A, B, d, Es):
    """Load and ellipse of one contact from its approach ``d``: ``(N, a, b, pmax)``.

    The inverse of :func:`_hertz_one`'s approach, ``N = (2 pi alpha E* d / (3 R_F))^(3/2)``
    with ``alpha = (R_D / (2 pi E* A1))^(1/3)`` the major semi-axis per ``N^(1/3)``; one
    eccentricity solve for both.
    """
    a_major = A <= B
    A1 = min(A, B)
    p = _hertz_p(max(A, B) / A1)
    rf = _rf(0.0, p, 1.0)
    rd = _rd(0.0, p, 1.0)
    alpha = (rd / (2.0 * math.pi * Es * A1)) ** (1.0 / 3.0)
    N = (2.0 * math.pi * alpha * Es * d / (3.0 * rf)) ** 1.5
    major = alpha * N ** (1.0 / 3.0)
    minor = major * math.sqrt(p)
    a = major if a_major else minor
    b = minor if a_major else major
    return N, a, b, 3.0 * N / (2.0 * math.pi * a * b)


@nb.jit(**JIT)
def _hertz(A, B, N, Es, out):
    """Hertz ellipses: ``out[k] = (a, b, pmax, approach, m, n)`` for 1-D inputs of equal length."""
    for k in range(A.size):
        r = _hertz_one(A[k], B[k], N[k], Es[k])
        for j in range(6):
            out[k, j] = r[j]
    return out


@nb.jit(**JIT)
def _hertz_load(A, B, d, Es, out):
    """Normal loads ``out[k]`` for the approaches ``d[k]`` (inverse of :func:`_hertz`)."""
    for k in range(A.size):
        out[k] = _hertz_from_approach(A[k], B[k], d[k], Es[k])[0]
    return out


# ------------------------------------------------------------------ Kalker's coefficients
@nb.jit(**JIT_INNER)
def _lagrange_inv(c0, c1, c2, nu):
    """Quadratic Lagrange in ``nu`` through 0, 0.25, 0.5 applied to ``1/C``."""
    inv = ((nu - 0.25) * (nu - 0.5) * 8.0 / c0 - (nu - 0.5) * nu * 16.0 / c1
           + nu * (nu - 0.25) * 8.0 / c2)
    return 1.0 / inv


@nb.jit(**JIT_INNER)
def _table_row(table, case, g, nu, j):
    """Coefficient ``j`` (0..3) from the table at ``g`` in [0.1, 1] (linear), ``nu`` (Lagrange)."""
    t = min(max(g, 0.1), 1.0) * 10.0 - 1.0
    i = int(math.floor(t))
    if i > 8:
        i = 8
    if i < 0:
        i = 0
    w = t - i
    c0 = (1.0 - w) * table[case, i, j, 0] + w * table[case, i + 1, j, 0]
    c1 = (1.0 - w) * table[case, i, j, 1] + w * table[case, i + 1, j, 1]
    c2 = (1.0 - w) * table[case, i, j, 2] + w * table[case, i + 1, j, 2]
    return _lagrange_inv(c0, c1, c2, nu)


@nb.jit(**JIT_INNER)
def _asymptote(case, g, nu, j):
    """Kalker's asymptote of coefficient ``j`` for ``g -> 0`` (case 0: a << b, 1: a >> b)."""
    pi = math.pi
    if case == 0:
        if j == 0:
            return pi * pi / (4.0 * (1.0 - nu))
        if j == 1:
            return pi * pi / 4.0
        if j == 2:
            return pi * math.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
        return pi * pi / (16.0 * (1.0 - nu) * g)
    L = math.log(16.0 / (g * g))
    q = 3.0 - math.log(4.0)
    if j == 0:
        return 2.0 * pi / ((L - 2.0 * nu) * g) * (1.0 + q / (L - 2.0 * nu))
    if j == 1:
        d = (1.0 - nu) * L + 2.0 * nu
        return 2.0 * pi / g * (1.0 + (1.0 - nu) * q / d) / d
    if j == 2:
        return 2.0 * pi / (3.0 * g**1.5 * ((1.0 - nu) * L - 2.0 + 4.0 * nu))
    return 1.0


@nb.jit(**JIT_INNER)
def _kalker_one(table, ratio, nu, j):
    """Kalker's coefficient ``j`` (0: C11, 1: C22, 2: C23, 3: C33) at ``a/b = ratio``."""
    case = 1 if ratio > 1.0 else 0
    g = 1.0 / ratio if ratio > 1.0 else ratio
    if g >= 0.1:
        return _table_row(table, case, g, nu, j)
    edge = _table_row(table, case, 0.1, nu, j)
    if case == 1 and j == 3:
        # no asymptote available for C33 when a >> b: linear extrapolation of the last rows
        row2 = _table_row(table, case, 0.2, nu, j)
        return max(edge + (g - 0.1) * (row2 - edge) / 0.1, 0.25 * edge)
    w = g / 0.1
    return _asymptote(case, g, nu, j) * (1.0 + (edge / _asymptote(case, 0.1, nu, j) - 1.0) * w)


@nb.jit(**JIT)
def _kalker(table, ratio, nu, out):
    """``out[k] = (C11, C22, C23, C33)`` for 1-D ``ratio``, ``nu`` of equal length."""
    for k in range(ratio.size):
        for j in range(4):
            out[k, j] = _kalker_one(table, ratio[k], nu[k], j)
    return out


# ------------------------------------------------------------------ FASTSIM with its inputs
@nb.jit(**JIT)
def _flex_one(table, xi, eta, phi, a, b, N, mu, G, nu, kind):
    """Flexibilities ``(L1, L2, L3)``; ``kind`` 0 three, 1 weighted mean, 2 blended."""
    # np.int64: run-time integers (a literal argument compiles one copy of the callee per value)
    c11 = _kalker_one(table, a / b, nu, np.int64(0))
    c22 = _kalker_one(table, a / b, nu, np.int64(1))
    c23 = _kalker_one(table, a / b, nu, np.int64(2))
    L1 = 8.0 * a / (3.0 * c11 * G)
    L2 = 8.0 * a / (3.0 * c22 * G)
    L3 = math.pi * a * math.sqrt(a / b) / (4.0 * c23 * G)
    if kind == 0:
        return L1, L2, L3
    c = math.sqrt(a * b)
    if kind == 1:
        norm = math.sqrt(xi * xi + eta * eta + (c * phi) ** 2)
        if norm > 0.0:
            L = (L1 * abs(xi) + L2 * abs(eta) + L3 * c * abs(phi)) / norm
        else:
            L = (L1 + L2 + L3) / 3.0
        return L, L, L
    f = (math.pi * a * a / 4.0) / (8.0 * a / 3.0)
    num = xi * xi + eta * eta + (phi * f) ** 2
    den = xi * xi / L1 + eta * eta / L2 + (phi * f) ** 2 / L3
    Lx = num / den if den > 0.0 else L1
    ch1 = mu * N / (c * c * G * c11)
    ch2 = mu * N / (c * c * G * c22)
    ch3 = mu * N / (c * c * c * G * c23) * 1e-3  # spin measured in 1/mm (CONTACT)
    chn = ch1 * ch1 + ch2 * ch2 + ch3 * ch3
    w = 0.0
    if chn > 0.0:
        w = min(1.0, math.sqrt((xi * xi + eta * eta + (phi * 1e-3) ** 2) / chn) / 3.0)
    return (1.0 - w) * L1 + w * Lx, (1.0 - w) * L2 + w * Lx, (1.0 - w) * L3 + w * Lx


@nb.jit(**JIT)
def _flex(table, xi, eta, phi, a, b, N, mu, G, nu, kind, out):
    """``out[k] = (L1, L2, L3)`` for 1-D inputs of equal length."""
    for k in range(a.size):
        L1, L2, L3 = _flex_one(table, xi[k], eta[k], phi[k], a[k], b[k], N[k], mu[k], G[k], nu[k],
                               kind)
        out[k, 0] = L1
        out[k, 1] = L2
        out[k, 2] = L3
    return out


@nb.jit(**JIT)
def _fastsim_all(table, xi, eta, phi, a, b, N, mu, G, nu, kind, nx, ny, elliptic, out):
    """FASTSIM with Kalker's flexibilities for many contacts (1-D inputs), ``out`` ``(m, 3)``."""
    for k in range(a.size):
        L1, L2, L3 = _flex_one(table, xi[k], eta[k], phi[k], a[k], b[k], N[k], mu[k], G[k], nu[k],
                               kind)
        fx, fy, mz = _fastsim_one(a[k], b[k], N[k], mu[k], xi[k], eta[k], phi[k], L1, L2, L3,
                                  nx, ny, elliptic)
        out[k, 0] = fx
        out[k, 1] = fy
        out[k, 2] = mz
    return out


# ------------------------------------------------------------------ kinematics
@nb.jit(**JIT)
def _contact_frames(n, R, direction, out):
    """Contact frames ``[t, l, n]``: ``n`` normalised, ``t`` the projection of ``R[:, :, 0]``.

    Returns the index of the first contact whose normal is parallel to the rolling direction
    (or has zero length), ``-1`` when all are fine.
    """
    for k in range(n.shape[0]):
        nn = math.sqrt(n[k, 0] ** 2 + n[k, 1] ** 2 + n[k, 2] ** 2)
        if nn == 0.0:
            return k
        n0, n1, n2 = n[k, 0] / nn, n[k, 1] / nn, n[k, 2] / nn
        T0, T1, T2 = R[k, 0, 0], R[k, 1, 0], R[k, 2, 0]
        d = T0 * n0 + T1 * n1 + T2 * n2
        t0, t1, t2 = T0 - d * n0, T1 - d * n1, T2 - d * n2
        tn = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        if tn <= 1e-9 * math.sqrt(T0 * T0 + T1 * T1 + T2 * T2):
            return k
        t0, t1, t2 = direction * t0 / tn, direction * t1 / tn, direction * t2 / tn
        out[k, 0, 0], out[k, 1, 0], out[k, 2, 0] = t0, t1, t2
        out[k, 0, 1] = n1 * t2 - n2 * t1
        out[k, 1, 1] = n2 * t0 - n0 * t2
        out[k, 2, 1] = n0 * t1 - n1 * t0
        out[k, 0, 2], out[k, 1, 2], out[k, 2, 2] = n0, n1, n2
    return -1


@nb.jit(**JIT)
def _creepages(P, F, c, v, w, V, out):
    """``out[k] = (xi, eta, phi)``, ``v_P = v + w x (P - c)``; ``F`` ``(m, 3, 3)``."""
    for k in range(P.shape[0]):
        r0, r1, r2 = P[k, 0] - c[k, 0], P[k, 1] - c[k, 1], P[k, 2] - c[k, 2]
        w0, w1, w2 = w[k, 0], w[k, 1], w[k, 2]
        u0 = v[k, 0] + w1 * r2 - w2 * r1
        u1 = v[k, 1] + w2 * r0 - w0 * r2
        u2 = v[k, 2] + w0 * r1 - w1 * r0
        out[k, 0] = (u0 * F[k, 0, 0] + u1 * F[k, 1, 0] + u2 * F[k, 2, 0]) / V
        out[k, 1] = (u0 * F[k, 0, 1] + u1 * F[k, 1, 1] + u2 * F[k, 2, 1]) / V
        out[k, 2] = (w0 * F[k, 0, 2] + w1 * F[k, 1, 2] + w2 * F[k, 2, 2]) / V
    return out


@nb.jit(**JIT)
def _combined_one(kw0, kw1, kr0, kr1, psi):
    """``(A, B)``: eigenvalues of ``(K_w + R(psi) K_r R(psi)^T)/2``, ``A`` nearer ``x``."""
    c = math.cos(psi)
    s = math.sin(psi)
    hxx = 0.5 * (kw0 + kr0 * c * c + kr1 * s * s)
    hyy = 0.5 * (kw1 + kr0 * s * s + kr1 * c * c)
    hxy = 0.5 * (kr0 - kr1) * s * c
    mean = 0.5 * (hxx + hyy)
    rad = math.hypot(0.5 * (hxx - hyy), hxy)
    sign = 1.0 if hxx >= hyy else -1.0
    return mean + sign * rad, mean - sign * rad


@nb.jit(**JIT)
def _combined(kw, kr, psi, out):
    """``out[k] = (A, B)`` of :func:`_combined_one` for ``kw``, ``kr`` ``(m, 2)``."""
    for k in range(kw.shape[0]):
        out[k, 0], out[k, 1] = _combined_one(kw[k, 0], kw[k, 1], kr[k, 0], kr[k, 1], psi[k])
    return out


def _c(a) -> np.ndarray:
    """A writeable C-contiguous float64 copy of ``a`` (broadcast views are read-only)."""
    return np.array(a, dtype=np.float64, order="C")


@nb.jit(**JIT)
def _tangential(table, n, R, direction, P, c, v, w, V, a, b, N, mu, G, nu, kind, nx, ny,
                elliptic, frames, out):
    """Contact frames, creepages and FASTSIM of ``m`` contacts in one pass.

    ``frames`` ``(m, 3, 3)`` and ``out`` ``(m, 6)`` = ``(xi, eta, phi, Fx, Fy, Mz)`` are filled;
    returns the index of a contact without a contact plane, else ``-1``.
    """
    bad = _contact_frames(n, R, direction, frames)
    if bad >= 0:
        return bad
    cr = np.empty((P.shape[0], 3))  # C-contiguous, as from Python: one _creepages
    _creepages(P, frames, c, v, w, V, cr)
    for k in range(P.shape[0]):  # (a slice assignment would link numba's shape-error code)
        for j in range(3):
            out[k, j] = cr[k, j]
    for k in range(P.shape[0]):
        xi, eta, phi = out[k, 0], out[k, 1], out[k, 2]
        L1, L2, L3 = _flex_one(table, xi, eta, phi, a[k], b[k], N[k], mu[k], G[k], nu[k], kind)
        fx, fy, mz = _fastsim_one(a[k], b[k], N[k], mu[k], xi, eta, phi, L1, L2, L3, nx, ny,
                                  elliptic)
        out[k, 3] = fx
        out[k, 4] = fy
        out[k, 5] = mz
    return -1


def _bcast(*arrays: np.ndarray) -> list[np.ndarray]:
    """``np.broadcast_arrays`` with a fast path when the non-scalar arrays share one shape."""
    shapes = {a.shape for a in arrays if a.ndim}
    if len(shapes) <= 1:
        shape = shapes.pop() if shapes else ()
        return [a if a.shape == shape else np.full(shape, a) for a in arrays]
    return list(np.broadcast_arrays(*arrays))
