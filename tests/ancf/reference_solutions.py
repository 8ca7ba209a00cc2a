"""Independent reference solutions for the cable mechanics tests.

Nothing here imports ``ancf``: these are continuum solutions of the planar elastica written
directly from the equilibrium equations (shooting with ``scipy.integrate.solve_ivp`` and a
scalar root finder), closed forms for the end-moment arc, and the classical Euler-Bernoulli
and axial-bar frequency equations solved with ``scipy.optimize.brentq``.

References:

- the elastic-line cable of Gerstmayr & Irschik (2008), axial strain
  ``eps = |r'| - 1`` and curvature per reference length ``K = theta'``;
- the cantilever elastica with a tip dead load (Bisshopp & Drucker 1945), in its
  inextensible form ``EI theta'' = P cos(theta)`` and the extensible form
  ``EI theta'' = (1 + eps) P cos(theta)``, ``eps = -P sin(theta) / EA``;
- the end-moment arc ``kappa = M / EI``; Euler-Bernoulli ``beta_n L`` roots and axial frequencies;
- Exudyn Examples/ANCFcantileverTest.py, MiniExamples/ObjectANCFCable.py, ANCFtestHalfcircle.py.

The planar model (plane ``x, y``, reference axis along ``+x``, clamp at ``s = 0``): with
``s`` the reference arc length, ``theta`` the tangent angle, ``n(s)`` the internal force
transmitted across the section at ``s`` from the distal part (``n = F_tip + int_s^L q ds``
for dead loads), axial force ``N = n . t``, ``eps = N / EA``, ``r' = (1 + eps) t``, and
bending moment ``m = EI theta'``, moment balance reads ``m' = -(r' x n)_z``. Boundary
conditions: ``theta(0) = 0``, ``r(0) = 0``, ``m(L) = M_tip``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, root_scalar


@dataclass(frozen=True)
class ElasticaTip:
    """Tip of a planar cantilever elastica.

    Attributes
    ----------
    ux, uy : float
        Tip displacement (tip position minus ``(L, 0)``).
    angle : float
        Tip tangent angle [rad], counter-clockwise from ``+x``.
    clamp_curvature : float
        ``theta'(0)``, the shooting unknown (clamp moment over EI).
    """

    ux: float
    uy: float
    angle: float
    clamp_curvature: float


def _integrate(kappa0, L, EA, EI, force, moment, load, rtol):
    """Integrate the elastica from the clamp with ``theta'(0) = kappa0``.

    State ``y = (theta, kappa, x, y)``; returns the ``solve_ivp`` solution at ``s = L``.
    """
    fx, fy = force
    qx, qy = load
    inv_ea = 0.0 if np.isinf(EA) else 1.0 / EA

    def rhs(s, z):
        theta, kappa = z[0], z[1]
        c, sn = np.cos(theta), np.sin(theta)
        nx = fx + qx * (L - s)
        ny = fy + qy * (L - s)
        eps = (nx * c + ny * sn) * inv_ea
        # m' = -(r' x n)_z with r' = (1 + eps)(c, s)
        dm = -(1.0 + eps) * (c * ny - sn * nx)
        return [kappa, dm / EI, (1.0 + eps) * c, (1.0 + eps) * sn]

    sol = solve_ivp(rhs, (0.0, L), [0.0, kappa0, 0.0, 0.0], method="DOP853",
                    rtol=rtol, atol=rtol * 1e-2 * max(L, 1.0))
    if not sol.success:
        raise RuntimeError(f"elastica integration failed: {sol.message}")
    return sol.y[:, -1]


def cantilever_elastica(length, EA, EI, tip_force=(0.0, 0.0), tip_moment=0.0,
                        distributed=(0.0, 0.0), n_continuation=8, rtol=1e-12):
    """Planar clamped-free elastica under dead loads, by shooting on ``theta'(0)``.

    Parameters
    ----------
    length : float
        Reference length L [m]; the reference axis runs from ``(0, 0)`` to ``(L, 0)``.
    EA : float
        Axial stiffness [N]; ``numpy.inf`` gives the inextensible elastica.
    EI : float
        Bending stiffness [N m^2].
    tip_force : (2,) float
        Dead force at the tip [N].
    tip_moment : float
        Moment about ``+z`` at the tip [N m].
    distributed : (2,) float
        Dead load per unit reference length [N/m] (``rho A g`` for gravity).
    n_continuation : int
        Load steps of the continuation that follows the branch from the unloaded state.
    rtol : float
        Relative tolerance of the ODE integration.

    Returns
    -------
    ElasticaTip

    Notes
    -----
    Elastic-line model (Gerstmayr & Irschik 2008): ``N = EA (|r'| - 1)``, ``M = EI theta'``
    with ``theta'`` per reference length. The root ``theta'(L) = M_tip / EI`` is followed by
    continuation in the load factor (secant iteration from the previous step's root), which
    selects the stable branch connected to the straight configuration.
    """
    L = float(length)
    kappa = 0.0
    for lam in np.linspace(0.0, 1.0, n_continuation + 1)[1:]:
        f = (lam * tip_force[0], lam * tip_force[1])
        q = (lam * distributed[0], lam * distributed[1])
        m = lam * tip_moment

        def residual(k0, f=f, q=q, m=m):
            return _integrate(k0, L, EA, EI, f, m, q, rtol)[1] - m / EI

        # linear estimate of the clamp curvature, scale of the secant start
        scale = (abs(f[0]) + abs(f[1])) * L + 0.5 * (abs(q[0]) + abs(q[1])) * L * L + abs(m)
        guess = kappa if kappa != 0.0 else (-f[1] * L - 0.5 * q[1] * L * L + m) / EI
        dk = 1e-3 * scale / EI + 1e-12
        res = root_scalar(residual, x0=guess, x1=guess + dk, method="secant",
                          xtol=1e-15 * max(1.0, abs(guess)), rtol=1e-14, maxiter=100)
        if not res.converged:
            raise RuntimeError(f"elastica shooting did not converge at load factor {lam}")
        kappa = res.root
    theta, _, x, y = _integrate(kappa, L, EA, EI, tip_force, tip_moment, distributed, rtol)
    return ElasticaTip(ux=x - L, uy=y, angle=theta, clamp_curvature=kappa)


def bisshopp_drucker(alpha, length=1.0):
    """Inextensible cantilever with a tip load perpendicular to its axis (section 5.1).

    Parameters
    ----------
    alpha : float
        Load parameter ``P L^2 / EI``.
    length : float
        L [m].

    Returns
    -------
    shortening, deflection, tip_angle : float
        Axial shortening ``u_h`` and deflection ``v`` (both positive, in m) and the tip angle
        in degrees, as tabulated by Bisshopp & Drucker (1945).
    """
    tip = cantilever_elastica(length, np.inf, 1.0, tip_force=(0.0, -alpha / length**2))
    return -tip.ux, -tip.uy, -np.degrees(tip.angle)


def end_moment_arc(length, EI, moment):
    """Tip displacement of a straight cantilever bent by a tip moment into an arc (section 5.2).

    Parameters
    ----------
    length, EI, moment : float
        L [m], EI [N m^2], moment about ``+z`` [N m].

    Returns
    -------
    ux, uy, angle : float
        Tip displacement from ``(L, 0)`` and tip angle ``kappa L``, ``kappa = M / EI``; the arc
        is an exact solution of the elastic-line model with ``N = 0``.
    """
    L = float(length)
    k = moment / EI
    if k == 0.0:
        return 0.0, 0.0, 0.0
    return np.sin(k * L) / k - L, (1.0 - np.cos(k * L)) / k, k * L


def _cos_cosh_plus(b):
    # cos(b) cosh(b) + 1 = 0, divided by cosh(b) to stay bounded
    return np.cos(b) + 1.0 / np.cosh(b)


def _cos_cosh_minus(b):
    # cos(b) cosh(b) - 1 = 0, divided by cosh(b)
    return np.cos(b) - 1.0 / np.cosh(b)


def _tan_tanh(b):
    # tan(b) = tanh(b), multiplied by cos(b): sin(b) - cos(b) tanh(b) = 0
    return np.sin(b) - np.cos(b) * np.tanh(b)


#: end conditions -> (bounded frequency function, k-th root lies near (k + shift) pi)
_FREQUENCY_EQUATIONS = {
    "clamped-free": (_cos_cosh_plus, -0.5),
    "clamped-clamped": (_cos_cosh_minus, 0.5),
    "free-free": (_cos_cosh_minus, 0.5),
    "clamped-pinned": (_tan_tanh, 0.25),
    "pinned-pinned": (np.sin, 0.0),
}


def beta_l(bc, n):
    """First ``n`` roots ``beta_k L`` of the Euler-Bernoulli frequency equation (section 5.3).

    Parameters
    ----------
    bc : {"clamped-free", "clamped-clamped", "free-free", "clamped-pinned", "pinned-pinned"}
        End conditions (free-free without its two rigid modes).
    n : int
        Number of roots.

    Returns
    -------
    (n,) float
        ``omega_k = (beta_k L)^2 sqrt(EI / (rho A L^4))``.

    Notes
    -----
    Equations ``cos cosh = -1`` (clamped-free), ``cos cosh = 1`` (clamped-clamped, free-free),
    ``tan = tanh`` (clamped-pinned), ``sin = 0`` (pinned-pinned), scaled to stay bounded. The
    ``k``-th root lies within ``0.2 pi`` of ``(k - 1/2) pi``, ``(k + 1/2) pi``,
    ``(k + 1/4) pi`` and ``k pi`` respectively (exactly so for large ``k``); each is bracketed
    there and refined with ``brentq``.
    """
    if bc not in _FREQUENCY_EQUATIONS:
        raise ValueError(f"unknown end conditions {bc!r}")
    f, shift = _FREQUENCY_EQUATIONS[bc]
    centres = (np.arange(1, n + 1) + shift) * np.pi
    return np.array([brentq(f, c - 0.2 * np.pi, c + 0.2 * np.pi, xtol=1e-15) for c in centres])


def bending_frequencies(bc, n, length, EI, rhoA):
    """Euler-Bernoulli bending frequencies ``omega_k`` [rad/s], ascending (section 5.3)."""
    return beta_l(bc, n) ** 2 * np.sqrt(EI / (rhoA * length**4))


def axial_frequencies(bc, n, length, EA, rhoA):
    """Axial bar frequencies ``omega_k`` [rad/s] (section 5.3).

    ``"fixed-free"``: ``(2k - 1) pi / (2L) sqrt(EA / rhoA)``; ``"fixed-fixed"``:
    ``k pi / L sqrt(EA / rhoA)``.
    """
    k = np.arange(1, n + 1)
    c = np.sqrt(EA / rhoA)
    if bc == "fixed-free":
        return (2 * k - 1) * np.pi / (2 * length) * c
    if bc == "fixed-fixed":
        return k * np.pi / length * c
    raise ValueError(f"unknown end conditions {bc!r}")
