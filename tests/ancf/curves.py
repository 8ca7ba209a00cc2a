"""Test curves with exact derivatives: helix, clothoid (Fresnel integrals), circle."""

from __future__ import annotations

import numpy as np
from scipy.special import fresnel


class Helix:
    """r(x) = (R cos(x/c), R sin(x/c), p x / c) with c = sqrt(R^2 + p^2): x is arc length."""

    def __init__(self, R=2.0, p=0.5):
        self.R, self.p = R, p
        self.c = np.hypot(R, p)
        self.kappa = R / self.c**2
        self.tau = p / self.c**2

    def __call__(self, x, nu=0):
        x = np.asarray(x, dtype=float)
        a = x / self.c
        R, p, c = self.R, self.p, self.c
        f = 1.0 / c**nu
        ph = a + nu * np.pi / 2
        z = p * x / c if nu == 0 else (np.full_like(x, p / c) if nu == 1 else np.zeros_like(x))
        return np.stack([R * f * np.cos(ph), R * f * np.sin(ph), z], axis=-1)


class Clothoid:
    """Planar clothoid, curvature kappa = s / A^2, parameter = arc length s (Fresnel integrals)."""

    def __init__(self, A=1.0):
        self.A = A

    def __call__(self, s, nu=0):
        s = np.asarray(s, dtype=float)
        A = self.A
        k = np.sqrt(np.pi) * A
        th = s**2 / (2 * A**2)
        z = np.zeros_like(s)
        if nu == 0:
            S, C = fresnel(s / k)
            return np.stack([k * C, k * S, z], axis=-1)
        if nu == 1:
            return np.stack([np.cos(th), np.sin(th), z], axis=-1)
        w = s / A**2  # dtheta/ds
        if nu == 2:
            return np.stack([-w * np.sin(th), w * np.cos(th), z], axis=-1)
        if nu == 3:
            return np.stack([-np.sin(th) / A**2 - w**2 * np.cos(th),
                             np.cos(th) / A**2 - w**2 * np.sin(th), z], axis=-1)
        raise ValueError(nu)

    def curvature(self, s):
        return np.asarray(s) / self.A**2
