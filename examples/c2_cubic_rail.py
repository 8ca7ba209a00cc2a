"""Curvature-continuous cubic ANCF without raising the order.
==========================================================

A clothoid transition (curvature growing linearly with arc length, as in a railway spiral)
is interpolated on the same nodes three ways: cubic ANCF with nodal slopes from the curve
(C1), cubic ANCF whose slopes are solved for curvature continuity (C2, same coordinates per
node), and quintic ANCF with r_xx nodes (C2 by raising the order). Each mesh is converted to
a scipy BSpline exactly; the C2 cubic mesh becomes a cubic B-spline with simple knots.

Run ``python examples/c2_cubic_rail.py [--length 120] [--radius 600] [--elements 12]``;
``main()`` returns the key numbers.
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.special import fresnel

import ancf


def clothoid(A: float):
    """The clothoid of parameter A (curvature s / A^2) as a curve ``curve(s, nu)``: the call
    signature of ``scipy.interpolate.BSpline`` that :func:`ancf.fit` expects."""
    k = np.sqrt(np.pi) * A

    def curve(s, nu=0):
        s = np.asarray(s, dtype=float)
        th = s**2 / (2 * A**2)
        w = s / A**2
        z = np.zeros_like(s)
        if nu == 0:
            S, C = fresnel(s / k)
            return np.stack([k * C, k * S, z], -1)
        if nu == 1:
            return np.stack([np.cos(th), np.sin(th), z], -1)
        if nu == 2:
            return np.stack([-w * np.sin(th), w * np.cos(th), z], -1)
        return np.stack([-np.sin(th) / A**2 - w**2 * np.cos(th),
                         np.cos(th) / A**2 - w**2 * np.sin(th), z], -1)

    return curve


def main(length: float = 120.0, radius: float = 600.0, n_elements: int = 12) -> dict:
    """Fit a 120 m clothoid ending at R = 600 m; return errors, curvature jumps, dof counts."""
    A = np.sqrt(length * radius)
    curve = clothoid(A)
    x = np.linspace(0.0, length, n_elements + 1)
    xs = np.linspace(0.0, length, 20 * n_elements + 1)
    out = {}
    for name, kw in {"C1 cubic": dict(order=3), "C2 cubic": dict(order=3, c2=True),
                     "quintic": dict(order=5)}.items():
        mesh = ancf.fit(curve, x, **kw)
        e = np.arange(mesh.n_elements - 1)
        jump = np.abs(mesh.evaluate_element(e, 1.0, 2) - mesh.evaluate_element(e + 1, 0.0, 2)).max()
        spl = ancf.to_bspline(mesh)
        free = ancf.c2_basis(mesh).shape[1] if kw.get("c2") else mesh.n_dofs
        out[name] = dict(
            position_error=float(np.linalg.norm(mesh.evaluate(xs) - curve(xs), axis=1).max()),
            curvature_error=float(np.abs(mesh.curvature(xs) - xs / A**2).max()),
            curvature_jump=float(jump),
            spline_degree=spl.k,
            spline_controls=spl.c.shape[0],
            spline_vs_mesh=float(np.abs(spl(xs) - mesh.evaluate(xs)).max()),
            coordinates=free,
        )
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="C1 cubic, C2 cubic and quintic ANCF of a clothoid")
    ap.add_argument("--length", type=float, default=120.0,
                    help="clothoid length in m (default 120)")
    ap.add_argument("--radius", type=float, default=600.0,
                    help="radius at the end of the clothoid in m (default 600)")
    ap.add_argument("--elements", type=int, default=12, help="number of elements (default 12)")
    args = ap.parse_args()
    res = main(args.length, args.radius, args.elements)
    print(f"{'mesh':<10} {'pos err [m]':>11} {'kappa err [1/m]':>15} {'kappa jump':>10} "
          f"{'B-spline':>10} {'|spline-mesh|':>13} {'coords':>6}")
    for name, r in res.items():
        print(f"{name:<10} {r['position_error']:11.2e} {r['curvature_error']:15.2e} "
              f"{r['curvature_jump']:10.1e} {'p=%d n=%d' % (r['spline_degree'], r['spline_controls']):>10} "
              f"{r['spline_vs_mesh']:13.1e} {r['coordinates']:6d}")
