"""Tangential contact forces: FASTSIM, Shen-Hedrick-Elkins, Polach; frames, Y/Q and Nadal.

All functions return the force on the **wheel** in the contact frame (``x`` rolling direction,
``y`` lateral in the contact plane, ``z`` the contact normal), with the sign of Kalker's linear
theory: a positive creepage gives a negative force (``Fx = -G c^2 C11 xi`` for small ``xi``).
Creepages are ``xi = (v_wheel - v_rail)_x / V``, ``eta`` likewise laterally, and the spin
``phi = (omega_wheel - omega_rail)_z / V`` in 1/m (see :mod:`contact.creepage`).

Methods
-------
- :func:`fastsim` - Kalker's simplified theory (Kalker 1982, "A fast algorithm for the
  simplified theory of rolling contact", Vehicle System Dynamics 11, 1-13) on the Hertz
  ellipse, parabolic (original) or elliptic (Hertz) traction bound, numba kernel.
- :func:`shen_hedrick_elkins` - Kalker's linear theory saturated by Johnson-Vermeulen's cubic
  (Shen, Hedrick & Elkins 1983, "A comparison of alternative creep force models for rail vehicle
  dynamic analysis", VSD 12 suppl., 79-83).
- :func:`polach` - Polach (1999, "A fast wheel-rail forces calculation computer code", VSD 33
  suppl., 728-739; 2005, "Creep forces in simulations of traction vehicles running on adhesion
  limit", Wear 258, 992-1000) with the reduction factors ``kA``, ``kS`` and falling friction.

Frames and limits: :func:`to_track`, :func:`y_over_q`, :func:`nadal_limit` (Nadal 1908).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from contact._creep_kernels import _bcast, _c, _fastsim_all, _flex, _tangential
from contact.creepage import Creepages
from contact.errors import CreepError, LoadError, NoContactError
from contact.kalker import KALKER_TABLE, coefficients

__all__ = [
    "CreepForces",
    "flexibilities",
    "fastsim",
    "contact_creep",
    "shen_hedrick_elkins",
    "polach",
    "to_track",
    "y_over_q",
    "nadal_limit",
]

_BOUNDS = ("parabolic", "elliptic")
_FLEX = ("three", "weighted", "blended")  # kernel codes 0, 1, 2


@dataclass(frozen=True)
class CreepForces:
    """Creep forces (N) and spin moment (N m) on the wheel in the contact frame."""

    Fx: NDArray[np.float64]
    Fy: NDArray[np.float64]
    Mz: NDArray[np.float64]

    @property
    def resultant(self) -> NDArray[np.float64]:
        """``sqrt(Fx^2 + Fy^2)`` (N)."""
        return np.hypot(self.Fx, self.Fy)


def _finite(name: str, v: NDArray) -> None:
    bad = ~np.isfinite(v)
    if np.any(bad):
        raise CreepError(f"{name} must be finite, got {float(v[bad].ravel()[0])}")


def _prepare(xi, eta, phi, a, b, N, mu, G, nu):
    """Validate and broadcast the common inputs of the creep force laws."""
    arrs = _bcast(*(np.asarray(v, dtype=np.float64) for v in (xi, eta, phi, a, b, N, mu, G, nu)))
    S = np.stack([v.ravel() for v in arrs])
    if (np.isfinite(S).all() and (S[3:6] > 0.0).all() and (S[6] >= 0.0).all()
            and (S[7] > 0.0).all() and (S[8] >= 0.0).all() and (S[8] <= 0.5).all()):
        return arrs
    xi, eta, phi, a, b, N, mu, G, nu = arrs
    _finite("creepage xi", xi)
    _finite("creepage eta", eta)
    _finite("spin creepage phi", phi)
    for name, v in (("normal load N", N), ("friction coefficient mu", mu)):
        bad = ~np.isfinite(v) | (v < 0.0)
        if np.any(bad):
            raise LoadError(f"{name} must be finite and >= 0, got {float(v[bad].ravel()[0])}")
    if np.any(N == 0.0):
        raise NoContactError("creepages given for a contact without load (N = 0.0): no contact")
    for name, v in (("semi-axis a", a), ("semi-axis b", b)):
        bad = ~(v > 0.0) | ~np.isfinite(v)
        if np.any(bad):
            raise NoContactError(
                f"{name} must be finite and > 0 (a contact patch), got {float(v[bad].ravel()[0])} m"
            )
    bad = ~(G > 0.0) | ~np.isfinite(G)
    if np.any(bad):
        raise CreepError(f"shear modulus G must be finite and > 0, got {float(G[bad].ravel()[0])}")
    coefficients(a / b, nu)  # raises MaterialError for nu outside [0, 0.5]
    return arrs


def _fastsim_options(nx, ny, bound: str, flexibility: str, direction: float = 1.0
                     ) -> tuple[int, int, bool, int]:
    """Validated FASTSIM options: ``(nx, ny, elliptic, flexibility code)``."""
    if bound not in _BOUNDS:
        raise CreepError(f"unknown traction bound {bound!r}; expected one of {_BOUNDS}")
    if flexibility not in _FLEX:
        raise CreepError(f"unknown flexibility kind {flexibility!r}; expected one of {_FLEX}")
    ny = nx if ny is None else ny
    for name, k in (("nx", nx), ("ny", ny)):
        if isinstance(k, (bool, np.bool_)) or not isinstance(k, (int, np.integer)) or k < 1:
            raise CreepError(f"grid size {name} must be an integer >= 1, got {k!r}")
    if direction not in (1.0, -1.0):
        raise CreepError(f"direction must be +1 or -1, got {direction!r}")
    return int(nx), int(ny), bound == "elliptic", _FLEX.index(flexibility)


def flexibilities(
    a: ArrayLike, b: ArrayLike, G: ArrayLike = 8.2e10, nu: ArrayLike = 0.28,
    kind: str = "three", xi: ArrayLike = 0.0, eta: ArrayLike = 0.0, phi: ArrayLike = 0.0,
    N: ArrayLike = 1.0, mu: ArrayLike = 0.3,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Flexibilities ``L1, L2, L3`` (m/Pa) of Kalker's simplified theory.

    Parameters
    ----------
    a, b : float or array
        Semi-axes along the rolling direction and lateral (m).
    G, nu : float or array
        Shear modulus (Pa) and Poisson ratio.
    kind : {"three", "weighted", "blended"}
        ``"three"``: ``L1 = 8a/(3 C11 G)``, ``L2 = 8a/(3 C22 G)``,
        ``L3 = pi a sqrt(a/b) / (4 C23 G)`` (Kalker 1982), which make FASTSIM equal to the
        linear theory for ``Fx``, ``Fy`` at vanishing creepage. ``"weighted"``: the single
        ``L = (L1|xi| + L2|eta| + L3 c|phi|) / sqrt(xi^2 + eta^2 + c^2 phi^2)`` (Kalker 1982).
        ``"blended"``: the three values shifted towards the cross value
        ``L_x = (xi^2 + eta^2 + (f phi)^2) / (xi^2/L1 + eta^2/L2 + (f phi)^2/L3)``,
        ``f = 3 pi a/32``,
        with weight ``min(1, r/3)``, ``r`` the creepage relative to the saturation creepages
        ``mu N / (G c^2 C11)``, ``mu N / (G c^2 C22)``, ``mu N / (G c^3 C23)`` with the spin in
        1/mm (Vollebregt, CONTACT user guide, "FASTSIM"; as coded in its ``simpflex``).
    xi, eta, phi, N, mu
        Creepages, load and friction; used by ``"weighted"`` and ``"blended"`` only.

    Returns
    -------
    L1, L2, L3 : float arrays (m/Pa)

    Examples
    --------
    >>> L1, L2, L3 = flexibilities(8e-3, 4e-3, 8.2e10, 0.28)
    >>> round(float(L1) * 1e14, 4)  # 1e-5 mm^3/N
    4.9996
    """
    if kind not in _FLEX:
        raise CreepError(f"unknown flexibility kind {kind!r}; expected one of {_FLEX}")
    xi, eta, phi, a, b, N, mu, G, nu = _prepare(xi, eta, phi, a, b, N, mu, G, nu)
    shape = a.shape
    flat = [_c(v).ravel() for v in (xi, eta, phi, a, b, N, mu, G, nu)]
    out = _flex(KALKER_TABLE, *flat, _FLEX.index(kind), np.empty((flat[0].size, 3)))
    return out[:, 0].reshape(shape), out[:, 1].reshape(shape), out[:, 2].reshape(shape)


def fastsim(
    xi: ArrayLike, eta: ArrayLike, phi: ArrayLike, a: ArrayLike, b: ArrayLike, N: ArrayLike,
    mu: ArrayLike, G: ArrayLike = 8.2e10, nu: ArrayLike = 0.28, nx: int = 40,
    ny: int | None = None, bound: str = "parabolic", flexibility: str = "blended",
) -> CreepForces:
    """Kalker's FASTSIM on the Hertz ellipse: creep forces and spin moment on the wheel.

    Parameters
    ----------
    xi, eta : float or array
        Longitudinal and lateral creepage (-).
    phi : float or array
        Spin creepage (1/m).
    a, b : float or array
        Hertz semi-axes along the rolling direction and lateral (m).
    N : float or array
        Normal load (N), > 0.
    mu : float or array
        Coulomb friction coefficient, >= 0.
    G, nu : float or array
        Shear modulus (Pa) and Poisson ratio (for Kalker's coefficients).
    nx, ny : int
        Elements per strip and number of strips (``ny`` defaults to ``nx``), >= 1.
    bound : {"parabolic", "elliptic"}
        Traction bound ``mu p_n``: the parabolic pressure ``2N/(pi a b)(1 - x^2/a^2 - y^2/b^2)``
        of the original FASTSIM, or the Hertz pressure ``3N/(2 pi a b) sqrt(...)``.
    flexibility : {"blended", "three", "weighted"}
        See :func:`flexibilities`; ``"blended"`` (default, as CONTACT) equals ``"three"`` at
        small creepage and gives one flexibility (the force against the creepage) at full slip.

    Returns
    -------
    CreepForces
        ``Fx``, ``Fy`` (N) and ``Mz`` (N m, about the patch centre), broadcast shape.

    Notes
    -----
    In each strip ``y`` the traction is marched from the leading edge ``x = a(y)``,
    ``a(y) = a sqrt(1 - y^2/b^2)``: ``p <- p - dx (xi/L1 - phi y/L3, eta/L2 + phi x/L3)``
    (adhesion, ``u = L p``), and where ``|p| > mu p_n`` it is scaled back onto the bound
    (slip). Forces by the trapezoid rule in ``x`` and the midpoint rule in ``y``
    (Kalker 1982; Kalker 1990, §3.4).

    Examples
    --------
    >>> f = fastsim(0.0, -6.25e-4, 0.625, 8e-3, 4e-3, 8.2e4, 0.3, nx=40)
    >>> f.Fy.shape, round(float(f.Fy / (0.3 * 8.2e4)), 3)
    ((), -0.643)
    """
    nx, ny, elliptic, kind = _fastsim_options(nx, ny, bound, flexibility)
    xi, eta, phi, a, b, N, mu, G, nu = _prepare(xi, eta, phi, a, b, N, mu, G, nu)
    shape = xi.shape
    flat = [_c(v).ravel() for v in (xi, eta, phi, a, b, N, mu, G, nu)]
    out = _fastsim_all(KALKER_TABLE, *flat, kind, nx, ny, elliptic,
                       np.empty((flat[0].size, 3)))
    return CreepForces(Fx=out[:, 0].reshape(shape), Fy=out[:, 1].reshape(shape),
                       Mz=out[:, 2].reshape(shape))


def contact_creep(
    points: ArrayLike, normals: ArrayLike, reference_frames: ArrayLike, centre: ArrayLike,
    velocity: ArrayLike, omega: ArrayLike, a: ArrayLike, b: ArrayLike, N: ArrayLike,
    mu: ArrayLike, G: ArrayLike = 8.2e10, nu: ArrayLike = 0.28, V: float | None = None,
    nx: int = 20, ny: int | None = None, bound: str = "parabolic", flexibility: str = "blended",
    direction: float = 1.0,
) -> tuple[NDArray[np.float64], Creepages, CreepForces]:
    """Contact frames, creepages and FASTSIM forces of ``m`` contacts in one kernel call.

    The same as :func:`contact.creepage.contact_frames`, :func:`contact.creepage.creepages`
    and :func:`fastsim` in turn (tested to rounding), validated once: the hot path of a
    multibody step.

    Parameters
    ----------
    points, normals : (m, 3) float
        Contact points and normals (rail towards wheel), global frame.
    reference_frames : (m, 3, 3) or (3, 3) float
        Each rail's profile frame (or the track frame), see
        :func:`contact.creepage.contact_frames`.
    centre, velocity, omega : (3,) float
        Wheelset centre, centre velocity and angular velocity.
    a, b, N : (m,) float
        Hertz semi-axes (m) and normal loads (N).
    mu, G, nu, nx, ny, bound, flexibility
        As in :func:`fastsim` (``nx`` defaults to 20 here).
    V : float, optional
        Reference speed; default ``|velocity|``.
    direction : float
        As in :func:`contact.creepage.contact_frames`.

    Returns
    -------
    frames : (m, 3, 3) float
        Contact frames ``[t, l, n]``.
    creepages : Creepages
    forces : CreepForces
        On the wheels, in the contact frames.

    Examples
    --------
    >>> fr, cr, f = contact_creep([[0, 0.75, 0.0]], [[0, 0, 1.0]], np.eye(3), [0, 0.75, 0.46],
    ...                           [10.0, 0, 0], [0, 10 / 0.461, 0], [6e-3], [5e-3], [5e4], 0.3)
    >>> round(float(cr.xi[0]), 5), bool(f.Fx[0] < 0)
    (0.00217, True)
    """
    nx, ny, elliptic, kind = _fastsim_options(nx, ny, bound, flexibility, direction)
    P = _c(points)
    n = _c(normals)
    R = _c(reference_frames)
    if P.ndim != 2 or P.shape[1] != 3 or n.shape != P.shape:
        raise CreepError(f"points and normals must both be (m, 3), got {P.shape} and {n.shape}")
    m = P.shape[0]
    if R.shape == (3, 3):
        R = np.broadcast_to(R, (m, 3, 3)).copy()
    if R.shape != (m, 3, 3):
        raise CreepError(f"reference_frames must be (3, 3) or ({m}, 3, 3), got {R.shape}")
    try:
        cvw = np.stack([_c(centre), _c(velocity), _c(omega)])
    except ValueError:
        cvw = np.empty(0)
    if cvw.shape != (3, 3):
        raise CreepError("centre, velocity and omega must each have shape (3,)")
    for name, arr in (("points", P), ("normals", n), ("reference_frames", R),
                      ("centre/velocity/omega", cvw)):
        if not np.isfinite(arr).all():
            raise CreepError(f"{name} must be finite, got {float(arr[~np.isfinite(arr)][0])}")
    V = float(np.linalg.norm(cvw[1])) if V is None else float(V)
    if not (V > 0.0) or not np.isfinite(V):
        raise CreepError(f"reference speed V must be finite and > 0, got {V}")
    z = np.zeros(m)
    _, _, _, a, b, N, mu, G, nu = _prepare(z, z, z, a, b, N, mu, G, nu)
    if a.shape != (m,):
        raise CreepError(f"a, b, N must broadcast to ({m},), got {a.shape}")
    cc = np.broadcast_to(cvw[0], (m, 3)).copy()
    vv = np.broadcast_to(cvw[1], (m, 3)).copy()
    ww = np.broadcast_to(cvw[2], (m, 3)).copy()
    frames = np.empty((m, 3, 3))
    out = np.empty((m, 6))
    bad = _tangential(KALKER_TABLE, n, R, float(direction), P, cc, vv, ww, V, _c(a), _c(b),
                      _c(N), _c(mu), _c(G), _c(nu), kind, nx, ny, elliptic, frames, out)
    if bad >= 0:
        raise CreepError(f"contact {bad}: the normal {n[bad].tolist()} is zero or parallel to "
                         "the rolling direction (no contact plane)")
    return (frames, Creepages(xi=out[:, 0], eta=out[:, 1], phi=out[:, 2]),
            CreepForces(Fx=out[:, 3], Fy=out[:, 4], Mz=out[:, 5]))


def shen_hedrick_elkins(
    xi: ArrayLike, eta: ArrayLike, phi: ArrayLike, a: ArrayLike, b: ArrayLike, N: ArrayLike,
    mu: ArrayLike, G: ArrayLike = 8.2e10, nu: ArrayLike = 0.28,
) -> CreepForces:
    """Shen-Hedrick-Elkins: Kalker's linear forces saturated by Johnson-Vermeulen's cubic.

    Parameters
    ----------
    xi, eta, phi, a, b, N, mu, G, nu
        As in :func:`fastsim`.

    Returns
    -------
    CreepForces
        ``F = eps F_lin`` for ``Fx``, ``Fy`` and ``Mz`` with ``F' = |F_lin|``,
        ``beta = F'/(mu N)`` and ``eps = (mu N / F') (beta - beta^2/3 + beta^3/27)`` for
        ``beta <= 3``, ``eps = mu N / F'`` beyond (Shen, Hedrick & Elkins 1983, eq. 5); the
        resultant is exactly ``mu N`` for ``beta >= 3``.

    Examples
    --------
    >>> f = shen_hedrick_elkins(0.05, 0.0, 0.0, 6e-3, 5e-3, 1e5, 0.3)
    >>> round(float(-f.Fx), 6)
    30000.0
    """
    xi, eta, phi, a, b, N, mu, G, nu = _prepare(xi, eta, phi, a, b, N, mu, G, nu)
    k = coefficients(a / b, nu)
    c = np.sqrt(a * b)
    Fx = -G * c**2 * k.C11 * xi
    Fy = -G * c**2 * (k.C22 * eta + c * k.C23 * phi)
    Mz = G * c**3 * (k.C23 * eta - c * k.C33 * phi)
    F = np.hypot(Fx, Fy)
    muN = mu * N
    with np.errstate(invalid="ignore", divide="ignore"):
        beta = F / muN
        sat = np.where(beta <= 3.0, muN * (beta - beta**2 / 3.0 + beta**3 / 27.0), muN)
        eps = np.where(F > 0.0, sat / F, 1.0)
    eps = np.where(muN > 0.0, eps, 0.0)
    return CreepForces(Fx=np.asarray(eps * Fx), Fy=np.asarray(eps * Fy), Mz=np.asarray(eps * Mz))


def polach(
    xi: ArrayLike, eta: ArrayLike, phi: ArrayLike, a: ArrayLike, b: ArrayLike, N: ArrayLike,
    mu: ArrayLike, G: ArrayLike = 8.2e10, nu: ArrayLike = 0.28, kA: float = 1.0,
    kS: float = 1.0, A: float = 1.0, B: float = 0.0, V: float = 0.0,
) -> CreepForces:
    """Polach's creep force model with spin (Polach 1999, 2005).

    Parameters
    ----------
    xi, eta, phi, a, b, N, G, nu
        As in :func:`fastsim`.
    mu : float or array
        Static friction coefficient ``mu0``.
    kA, kS : float
        Reduction factors of the initial slope in the adhesion and slip areas,
        ``0 < kS <= kA <= 1`` (Polach 2005; 1, 1 is the 2000 model).
    A, B, V : float
        Falling friction ``mu = mu0 ((1 - A) exp(-B w) + A)`` with ``w = s_C V`` the slip
        speed (m/s); ``A = 1`` (default) is constant friction. ``B`` in s/m, ``V`` in m/s.

    Returns
    -------
    CreepForces
        ``Fx = -F xi/s_C``, ``Fy = -F eta/s_C + F_yS`` with
        ``F = (2 N mu / pi) (kA e/(1 + (kA e)^2) + arctan(kS e))``,
        ``e = pi G a b C_j s_C / (4 N mu)``, ``C_j = sqrt((C11 xi/s)^2 + (C22 eta/s)^2)``,
        ``s = |(xi, eta)|``, ``s_C = |(xi, eta_C)|`` with ``eta_C = eta + phi a`` where
        ``|eta + phi a| > |eta|`` (else ``eta``), and the spin force
        ``F_yS = -(9/16) a N mu K_M k_s phi / s_C``, ``k_s = 1 + 6.3 (1 - exp(-a/b))``,
        ``K_M = |e_M| (delta^2/2 - delta^3/3 - 1/6) + (1 - delta^2)^(3/2)/3``,
        ``delta = (e_M^2 - 1)/(e_M^2 + 1)``, ``e_M = 8 G b c C23 s_C / (3 k_s N mu)``
        (Polach 1999, eqs. 12-19). Polach gives no spin moment: ``Mz`` is Kalker's linear
        moment scaled by ``|F| / |F_lin|`` of the creep part.

    Examples
    --------
    >>> f = polach(1.0, 0.0, 0.0, 6e-3, 5e-3, 1e5, 0.3)
    >>> round(float(-f.Fx) / 3e4, 4)
    1.0
    """
    xi, eta, phi, a, b, N, mu, G, nu = _prepare(xi, eta, phi, a, b, N, mu, G, nu)
    if not (0.0 < kS <= kA <= 1.0):
        raise CreepError(f"Polach reduction factors need 0 < kS <= kA <= 1, got kA = {float(kA)}, "
                         f"kS = {float(kS)}")
    if not (0.0 <= A <= 1.0) or B < 0.0 or V < 0.0:
        raise CreepError(f"falling friction needs 0 <= A <= 1, B >= 0, V >= 0, got A = {float(A)}, "
                         f"B = {float(B)}, V = {float(V)}")
    k = coefficients(a / b, nu)
    c = np.sqrt(a * b)
    s = np.hypot(xi, eta)
    eta_c = np.where(np.abs(eta + phi * a) > np.abs(eta), eta + phi * a, eta)
    sC = np.hypot(xi, eta_c)
    mu_eff = mu * ((1.0 - A) * np.exp(-B * sC * V) + A)
    muN = mu_eff * N
    with np.errstate(invalid="ignore", divide="ignore"):
        Cj = np.where(s > 0.0, np.hypot(k.C11 * xi / s, k.C22 * eta / s), 0.0)
        e = np.pi * G * a * b * Cj * sC / (4.0 * muN)
        F = 2.0 * muN / np.pi * (kA * e / (1.0 + (kA * e) ** 2) + np.arctan(kS * e))
        ks = 1.0 + 6.3 * (1.0 - np.exp(-a / b))
        eM = 8.0 * G * b * c * k.C23 * sC / (3.0 * ks * muN)
        d = (eM**2 - 1.0) / (eM**2 + 1.0)
        KM = np.abs(eM) * (d**2 / 2.0 - d**3 / 3.0 - 1.0 / 6.0) + (1.0 - d**2) ** 1.5 / 3.0
        Fx = np.where(sC > 0.0, -F * xi / sC, 0.0)
        FyS = np.where(sC > 0.0, -(9.0 / 16.0) * a * muN * KM * ks * phi / sC, 0.0)
        Fy = np.where(sC > 0.0, -F * eta / sC, 0.0) + FyS
        Fx_l = -G * c**2 * k.C11 * xi
        Fy_l = -G * c**2 * (k.C22 * eta + c * k.C23 * phi)
        Fl = np.hypot(Fx_l, Fy_l)
        scale = np.where(Fl > 0.0, np.hypot(Fx, Fy) / Fl, 1.0)
    Mz = scale * G * c**3 * (k.C23 * eta - c * k.C33 * phi)
    free = muN <= 0.0  # no friction: no creep force
    return CreepForces(Fx=np.asarray(np.where(free, 0.0, Fx)),
                       Fy=np.asarray(np.where(free, 0.0, Fy)),
                       Mz=np.asarray(np.where(free, 0.0, Mz)))


def to_track(
    forces: CreepForces, N: ArrayLike, frames: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Contact forces and spin moments on the wheel as vectors in the frame of ``frames``.

    Parameters
    ----------
    forces : CreepForces
        Creep forces of ``m`` contacts (shape ``(m,)`` or scalar).
    N : (m,) float
        Normal loads (N), along the contact normal (on the wheel, pushing it off the rail).
    frames : (m, 3, 3) float
        Contact frames, columns ``[t, l, n]`` (rolling direction, lateral, normal) expressed in
        the target frame (the track frame or global), e.g. from
        :func:`contact.creepage.contact_frames`.

    Returns
    -------
    force : (m, 3) float
        ``Fx t + Fy l + N n`` (N).
    moment : (m, 3) float
        ``Mz n`` (N m), about each contact point.

    Examples
    --------
    >>> f = CreepForces(np.array([1.0]), np.array([2.0]), np.array([0.5]))
    >>> F, M = to_track(f, [10.0], np.eye(3)[None])
    >>> F.tolist(), M.tolist()
    ([[1.0, 2.0, 10.0]], [[0.0, 0.0, 0.5]])
    """
    R = np.asarray(frames, dtype=np.float64)
    if R.ndim != 3 or R.shape[1:] != (3, 3):
        raise CreepError(f"frames must have shape (m, 3, 3), got {R.shape}")
    m = R.shape[0]
    Fx, Fy, Mz = (np.broadcast_to(np.asarray(v, dtype=np.float64), (m,))
                  for v in (forces.Fx, forces.Fy, forces.Mz))
    N = np.broadcast_to(np.asarray(N, dtype=np.float64), (m,))
    for name, v in (("Fx", Fx), ("Fy", Fy), ("Mz", Mz), ("N", N)):
        _finite(name, v)
    local = np.stack([Fx, Fy, N], axis=-1)
    force = np.einsum("mij,mj->mi", R, local)
    moment = R[:, :, 2] * Mz[:, None]
    return force, moment


def y_over_q(force: ArrayLike, wheel: ArrayLike | None = None) -> NDArray[np.float64]:
    """Ratio Y/Q of lateral to vertical wheel force, summed over each wheel's contacts.

    Parameters
    ----------
    force : (m, 3) float
        Contact forces on the wheel in the track frame (``t``, ``j`` lateral left, ``k`` up),
        e.g. from :func:`to_track`.
    wheel : (m,) int, optional
        Wheel index of each contact (e.g. 0 right, 1 left); default all one wheel.

    Returns
    -------
    (n_wheels,) float
        ``sum F_j / sum F_k`` per wheel index ``0 .. max(wheel)`` (signed: positive when the
        lateral force on the wheel points left).

    Examples
    --------
    >>> y_over_q([[0.0, 3.0, 10.0], [0.0, 1.0, 10.0]], [0, 0]).tolist()
    [0.2]
    """
    F = np.asarray(force, dtype=np.float64)
    if F.ndim != 2 or F.shape[1] != 3:
        raise CreepError(f"force must have shape (m, 3), got {F.shape}")
    _finite("force", F)
    w = np.zeros(F.shape[0], dtype=np.intp) if wheel is None else np.asarray(wheel)
    if w.shape != (F.shape[0],) or (w.size and w.min() < 0):
        raise CreepError(f"wheel must be (m,) non-negative integers, got shape {w.shape}")
    n = int(w.max()) + 1 if w.size else 0
    Y = np.bincount(w, F[:, 1], minlength=n)
    Q = np.bincount(w, F[:, 2], minlength=n)
    if np.any(Q <= 0.0):
        i = int(np.flatnonzero(Q <= 0.0)[0])
        raise LoadError(f"wheel {i} has no vertical load (Q = {float(Q[i])} N)")
    return Y / Q


def nadal_limit(gamma: ArrayLike, mu: ArrayLike) -> NDArray[np.float64]:
    """Nadal's flange-climb limit ``Y/Q = (tan gamma - mu) / (1 + mu tan gamma)`` (Nadal 1908).

    Parameters
    ----------
    gamma : float or array
        Flange contact angle (rad), in (0, pi/2).
    mu : float or array
        Friction coefficient, >= 0.

    Examples
    --------
    >>> round(float(nadal_limit(np.radians(70.0), 0.3)), 4)
    1.3416
    """
    g = np.asarray(gamma, dtype=np.float64)
    m = np.asarray(mu, dtype=np.float64)
    bad = ~((g > 0.0) & (g < np.pi / 2))
    if np.any(bad):
        raise CreepError(f"contact angle must lie in (0, pi/2) rad, got {float(g[bad].ravel()[0])}")
    bad = ~(m >= 0.0) | ~np.isfinite(m)
    if np.any(bad):
        raise LoadError(
            f"friction coefficient must be finite and >= 0, got {float(m[bad].ravel()[0])}")
    t = np.tan(g)
    return (t - m) / (1.0 + m * t)
