"""Kalker's creep coefficients and the linear theory of rolling contact.

The coefficients ``C11, C22, C23, C33`` of Kalker's linear theory (Kalker 1967, *On the
rolling contact of two elastic bodies in the presence of dry friction*, thesis, Delft;
Table E.3 of Kalker 1990, *Three-dimensional elastic bodies in rolling contact*, Kluwer) for
an elliptic contact with semi-axes ``a`` (rolling direction) and ``b`` (lateral) and equal
materials of Poisson ratio ``nu``. Inside the table (``0.1 <= a/b <= 10``) they are
interpolated linearly in ``g = min(a/b, b/a)`` and, for ``nu``, by the quadratic Lagrange
polynomial through ``nu = 0, 0.25, 0.5`` applied to ``1/C`` (the scheme of Vollebregt's
CONTACT, routine ``linrol``). Outside it Kalker's asymptotes are used, scaled to join the table
continuously at ``g = 0.1`` (see ``docs/contact_tangential.md``).

Linear theory (full adhesion, small creepages; forces on the wheel in the contact frame)::

    Fx = -G c^2 C11 xi
    Fy = -G c^2 (C22 eta + c C23 phi)
    Mz =  G c^3 (C23 eta - c C33 phi),     c = sqrt(a b)

with ``xi, eta`` the longitudinal and lateral creepages (-) and ``phi`` the spin (1/m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from contact._creep_kernels import _bcast, _c, _kalker
from contact.errors import CreepError, MaterialError

__all__ = ["CreepCoefficients", "coefficients", "linear_forces", "KALKER_TABLE"]

#: Kalker (1990), Table E.3: rows g = 0.1, 0.2, ..., 1.0; the first block has a/b = g (a <= b),
#: the second b/a = g (a >= b); columns C11, C22, C23, C33, each at nu = 0, 0.25, 0.5.
KALKER_TABLE = np.array([
    # a/b = g
    [[2.51, 3.31, 4.85], [2.51, 2.52, 2.53], [.334, .473, .731], [6.42, 8.28, 11.7]],
    [[2.59, 3.37, 4.81], [2.59, 2.63, 2.66], [.483, .603, .809], [3.46, 4.27, 5.66]],
    [[2.68, 3.44, 4.80], [2.68, 2.75, 2.81], [.607, .715, .889], [2.49, 2.96, 3.72]],
    [[2.78, 3.53, 4.82], [2.78, 2.88, 2.98], [.720, .823, .977], [2.02, 2.32, 2.77]],
    [[2.88, 3.62, 4.83], [2.88, 3.01, 3.14], [.827, .929, 1.07], [1.74, 1.93, 2.22]],
    [[2.98, 3.72, 4.91], [2.98, 3.14, 3.31], [.930, 1.03, 1.18], [1.56, 1.68, 1.86]],
    [[3.09, 3.81, 4.97], [3.09, 3.28, 3.48], [1.03, 1.14, 1.29], [1.43, 1.50, 1.60]],
    [[3.19, 3.91, 5.05], [3.19, 3.41, 3.65], [1.13, 1.25, 1.40], [1.34, 1.37, 1.42]],
    [[3.29, 4.01, 5.12], [3.29, 3.54, 3.82], [1.23, 1.36, 1.51], [1.27, 1.27, 1.27]],
    [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63], [1.21, 1.19, 1.16]],
    # b/a = g
    [[10.7, 11.7, 12.9], [10.7, 12.8, 16.0], [12.2, 14.6, 18.0], [.795, .526, .228]],
    [[6.96, 7.78, 8.82], [6.96, 8.14, 9.79], [5.72, 6.63, 7.89], [.828, .601, .341]],
    [[5.57, 6.34, 7.34], [5.57, 6.40, 7.51], [3.79, 4.32, 5.01], [.868, .674, .446]],
    [[4.84, 5.57, 6.57], [4.84, 5.48, 6.31], [2.88, 3.24, 3.70], [.912, .747, .549]],
    [[4.37, 5.10, 6.11], [4.37, 4.90, 5.56], [2.35, 2.62, 2.96], [.958, .819, .650]],
    [[4.06, 4.78, 5.80], [4.06, 4.50, 5.04], [2.01, 2.23, 2.50], [1.01, .892, .751]],
    [[3.82, 4.54, 5.58], [3.82, 4.21, 4.67], [1.76, 1.95, 2.18], [1.05, .965, .852]],
    [[3.65, 4.36, 5.42], [3.65, 3.99, 4.39], [1.58, 1.75, 1.94], [1.10, 1.04, .954]],
    [[3.51, 4.22, 5.30], [3.51, 3.81, 4.16], [1.44, 1.59, 1.77], [1.16, 1.11, 1.06]],
    [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63], [1.21, 1.19, 1.16]],
]).reshape(2, 10, 4, 3)



@dataclass(frozen=True)
class CreepCoefficients:
    """Kalker's dimensionless creep coefficients (arrays of one shape)."""

    C11: NDArray[np.float64]
    C22: NDArray[np.float64]
    C23: NDArray[np.float64]
    C33: NDArray[np.float64]


def _check(ratio: NDArray, nu: NDArray) -> None:
    bad = ~(ratio > 0.0) | ~np.isfinite(ratio)
    if np.any(bad):
        raise CreepError(
            f"semi-axis ratio a/b must be finite and > 0, got {float(ratio[bad].ravel()[0])}"
        )
    bad = ~((nu >= 0.0) & (nu <= 0.5))
    if np.any(bad):
        raise MaterialError(
            "Kalker's coefficients are tabulated for Poisson ratios in [0, 0.5], got "
            f"{float(nu[bad].ravel()[0])}"
        )


def coefficients(a_over_b: ArrayLike, nu: ArrayLike = 0.28) -> CreepCoefficients:
    """Kalker's creep coefficients for an ellipse of axis ratio ``a/b`` and Poisson ratio ``nu``.

    Parameters
    ----------
    a_over_b : float or array
        Ratio of the semi-axis in the rolling direction to the lateral one, > 0.
    nu : float or array
        Poisson ratio of both bodies, in [0, 0.5].

    Returns
    -------
    CreepCoefficients
        ``C11, C22, C23, C33`` broadcast to the shape of the arguments.

    Notes
    -----
    Table E.3 of Kalker (1990) for ``0.1 <= g <= 1`` (``g = min(a/b, b/a)``). For ``g < 0.1``
    the asymptote ``C_as(g)`` of Kalker (1990, App. E) is blended into the table as
    ``C = C_as(g) [1 + (C_tab(0.1)/C_as(0.1) - 1) g / 0.1]`` (continuous at 0.1, exact
    asymptote as ``g -> 0``). ``a << b``: ``C11 = pi^2 / (4 (1 - nu))``, ``C22 = pi^2 / 4``,
    ``C23 = pi sqrt(g) / (3 (1 - nu)) (1 + nu (ln(16/g) - 5))`` and, from Kalker's strip theory
    (Kalker 1967), ``C33 = pi^2 / (16 (1 - nu) g)``. ``a >> b`` with ``L = ln(16/g^2)``:
    ``C11 = 2 pi / ((L - 2 nu) g) (1 + (3 - ln 4) / (L - 2 nu))``,
    ``C22 = 2 pi / g (1 + (1 - nu)(3 - ln 4)/((1 - nu) L + 2 nu)) / ((1 - nu) L + 2 nu)``,
    ``C23 = 2 pi / (3 g^1.5 ((1 - nu) L - 2 + 4 nu))``; ``C33`` is extrapolated linearly in ``g``
    from the last two rows (no asymptote available).

    Examples
    --------
    >>> c = coefficients(0.5, 0.25)
    >>> [round(float(v), 6) for v in (c.C11, c.C22, c.C23, c.C33)]
    [3.62, 3.01, 0.929, 1.93]
    """
    r = np.asarray(a_over_b, dtype=np.float64)
    nu = np.asarray(nu, dtype=np.float64)
    _check(r, nu)
    r, nu = _bcast(r, nu)
    out = _kalker(KALKER_TABLE, _c(r).ravel(), _c(nu).ravel(),
                  np.empty((r.size, 4)))
    out = out.reshape(r.shape + (4,))
    return CreepCoefficients(C11=out[..., 0], C22=out[..., 1], C23=out[..., 2], C33=out[..., 3])


def linear_forces(
    xi: ArrayLike, eta: ArrayLike, phi: ArrayLike, a: ArrayLike, b: ArrayLike,
    G: ArrayLike = 8.2e10, nu: ArrayLike = 0.28,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Creep forces and spin moment of Kalker's linear theory (on the wheel, contact frame).

    Parameters
    ----------
    xi, eta : float or array
        Longitudinal and lateral creepage (-).
    phi : float or array
        Spin creepage (1/m).
    a, b : float or array
        Semi-axes along the rolling direction and lateral (m), > 0.
    G : float or array
        Combined shear modulus (Pa).
    nu : float or array
        Poisson ratio in [0, 0.5].

    Returns
    -------
    Fx, Fy, Mz : float arrays
        ``Fx = -G c^2 C11 xi``, ``Fy = -G c^2 (C22 eta + c C23 phi)``,
        ``Mz = G c^3 (C23 eta - c C33 phi)``, ``c = sqrt(a b)`` (N, N, N m).

    Examples
    --------
    >>> Fx, Fy, Mz = linear_forces(1e-4, 0.0, 0.0, 4e-3, 8e-3, 8.2e10, 0.25)
    >>> round(float(Fx), 2)
    -949.89
    """
    xi, eta, phi, a, b, G, nu = (np.asarray(v, dtype=np.float64)
                                 for v in (xi, eta, phi, a, b, G, nu))
    for name, v in (("xi", xi), ("eta", eta), ("phi", phi)):
        if not np.all(np.isfinite(v)):
            raise CreepError(f"creepage {name} must be finite, got {float(v[~np.isfinite(v)][0])}")
    for name, v in (("a", a), ("b", b), ("G", G)):
        bad = ~(v > 0.0) | ~np.isfinite(v)
        if np.any(bad):
            raise CreepError(f"{name} must be finite and > 0, got {float(v[bad].ravel()[0])}")
    k = coefficients(a / b, nu)
    c = np.sqrt(a * b)
    Fx = -G * c**2 * k.C11 * xi
    Fy = -G * c**2 * (k.C22 * eta + c * k.C23 * phi)
    Mz = G * c**3 * (k.C23 * eta - c * k.C33 * phi)
    return Fx, Fy, Mz
