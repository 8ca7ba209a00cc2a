"""Slow, obvious references for the numba kernels and the spline conversions.

Each function here is written for clarity, not speed, straight from the textbook formula, so
that the fast code can be checked against something independent.
"""

from __future__ import annotations

import numpy as np


def hermite_cubic(xi, L, der=0):
    """Cubic Hermite shape functions (Exudyn ObjectANCFCable2D.rst), x-derivatives."""
    x = xi * L
    # S1..S4 as functions of x on [0, L], differentiated by hand
    if der == 0:
        return np.array([1 - 3 * x**2 / L**2 + 2 * x**3 / L**3, x - 2 * x**2 / L + x**3 / L**2,
                         3 * x**2 / L**2 - 2 * x**3 / L**3, -x**2 / L + x**3 / L**2])
    if der == 1:
        return np.array([-6 * x / L**2 + 6 * x**2 / L**3, 1 - 4 * x / L + 3 * x**2 / L**2,
                         6 * x / L**2 - 6 * x**2 / L**3, -2 * x / L + 3 * x**2 / L**2])
    if der == 2:
        return np.array([-6 / L**2 + 12 * x / L**3, -4 / L + 6 * x / L**2,
                         6 / L**2 - 12 * x / L**3, -2 / L + 6 * x / L**2])
    if der == 3:
        return np.array([12 / L**3, 6 / L**2, -12 / L**3, 6 / L**2])
    raise ValueError(der)


def hermite_quintic(xi, L, der=0):
    """Quintic Hermite basis H1..H6 (unit r, r_x, r_xx at 0, L), derivatives by numpy."""
    P = np.polynomial.Polynomial
    t = P([0, 1])
    H = [1 - 10 * t**3 + 15 * t**4 - 6 * t**5,
         L * (t - 6 * t**3 + 8 * t**4 - 3 * t**5),
         L**2 / 2 * (t**2 - 3 * t**3 + 3 * t**4 - t**5),
         10 * t**3 - 15 * t**4 + 6 * t**5,
         L * (-4 * t**3 + 7 * t**4 - 3 * t**5),
         L**2 / 2 * (t**3 - 2 * t**4 + t**5)]
    # reorder to node-major [r0, r_x0, r_xx0, r1, r_x1, r_xx1]
    order = [0, 1, 2, 3, 4, 5]
    return np.array([H[i].deriv(der)(xi) / L**der if der else H[i](xi) for i in order])


def mesh_evaluate(mesh, x, der=0):
    """Evaluate a mesh point by point: find the element by a linear scan, sum N_i e_i."""
    out = []
    nv = mesh.element.vectors_per_node
    vecs = [mesh.r, mesh.r_x] + ([mesh.r_xx] if nv == 3 else [])
    for xp in np.atleast_1d(x):
        e = None
        for k, (a, b) in enumerate(mesh.element_nodes):
            if mesh.x[a] <= xp <= mesh.x[b]:
                e = k
                if xp < mesh.x[b]:
                    break
        a, b = mesh.element_nodes[e]
        L = mesh.x[b] - mesh.x[a]
        xi = (xp - mesh.x[a]) / L
        N = hermite_cubic(xi, L, der) if nv == 2 else hermite_quintic(xi, L, der)
        E = [v[a] for v in vecs] + [v[b] for v in vecs]
        out.append(sum(n * e for n, e in zip(N, E)))
    return np.array(out)


def de_boor(t, c, k, x):
    """Cox-de Boor recursion evaluated point by point (right-continuous, last point closed)."""
    t = np.asarray(t, float)
    c = np.asarray(c, float)
    n = len(t) - k - 1
    out = []
    for xp in np.atleast_1d(x):
        if xp >= t[n]:
            j = n - 1
            while t[j] == t[j + 1]:
                j -= 1
        else:
            j = int(np.searchsorted(t, xp, side="right")) - 1
        d = [c[j - k + i].copy() for i in range(k + 1)]
        for r in range(1, k + 1):
            for i in range(k, r - 1, -1):
                a = (xp - t[i + j - k]) / (t[i + 1 + j - r] - t[i + j - k])
                d[i] = (1 - a) * d[i - 1] + a * d[i]
        out.append(d[k])
    return np.array(out)
