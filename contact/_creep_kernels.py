"""Numba kernels of the tangential contact modules (:mod:`contact.creep`).

Kernels are named ``_<what>``, take arrays and scalars only and are wrapped by a documented
public function that validates the input (:func:`contact.creep.fastsim`). They are checked
against the slow reference ``tests/contact/test_creep.py::naive_fastsim``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ancf._config import JIT


@nb.njit(**JIT)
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


@nb.njit(**JIT)
def _fastsim(a, b, N, mu, xi, eta, phi, L1, L2, L3, nx, ny, elliptic, out):
    """FASTSIM for many contacts: 1-D arrays of equal length, ``out`` ``(m, 3)``."""
    for k in range(a.size):
        fx, fy, mz = _fastsim_one(a[k], b[k], N[k], mu[k], xi[k], eta[k], phi[k], L1[k],
                                  L2[k], L3[k], nx, ny, elliptic)
        out[k, 0] = fx
        out[k, 1] = fy
        out[k, 2] = mz
    return out

