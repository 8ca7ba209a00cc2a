"""Hertz normal contact of two elastic bodies: combined curvatures, contact ellipse, approach.

The undeformed gap near the initial contact point is ``h = A x^2 + B y^2`` with ``x`` the
rolling direction and ``y`` lateral (Hertz 1882; Johnson 1985, *Contact Mechanics*, §4.1).
For a load ``N`` the contact area is an ellipse with semi-axes ``a`` (along ``x``) and ``b``
(along ``y``), the pressure is ``p = pmax sqrt(1 - x^2/a^2 - y^2/b^2)`` and the bodies
approach by ``delta``. The eccentricity follows from the curvature ratio through the complete
elliptic integrals (Johnson 1985, §4.2), solved here by a bracketed Newton iteration
in ``log (b/a)^2`` on Carlson's symmetric integrals ``R_F``, ``R_D`` (Carlson 1995; numba
kernels in :mod:`contact._creep_kernels`, no curve fit).

Everything is vectorised: the arguments broadcast to one leading shape. SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from contact._creep_kernels import _bcast, _c, _combined, _hertz, _hertz_load
from contact.errors import ConformalContactError, LoadError, MaterialError

__all__ = [
    "HertzEllipse",
    "combined_curvatures",
    "effective_modulus",
    "ellipse",
    "load_from_approach",
]

def _first_bad(mask: NDArray, values: NDArray) -> float:
    return float(np.asarray(values)[mask].ravel()[0])


def _check_material(E: ArrayLike, nu: ArrayLike, which: str) -> tuple[NDArray, NDArray]:
    E = np.asarray(E, dtype=np.float64)
    nu = np.asarray(nu, dtype=np.float64)
    bad = ~(E > 0.0) | ~np.isfinite(E)
    if np.any(bad):
        raise MaterialError(
            f"Young's modulus {which} must be finite and > 0, got {_first_bad(bad, E)}"
        )
    bad = ~((nu > -1.0) & (nu < 0.5))
    if np.any(bad):
        raise MaterialError(
            f"Poisson ratio {which} must lie in (-1, 0.5), got {_first_bad(bad, nu)}"
        )
    return E, nu


def effective_modulus(
    E1: ArrayLike = 2.1e11, nu1: ArrayLike = 0.28, E2: ArrayLike | None = None,
    nu2: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """Contact modulus ``E*`` with ``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2`` (Johnson 1985, §4.2).

    Parameters
    ----------
    E1, nu1 : float or array
        Young's modulus (Pa) and Poisson ratio of body 1.
    E2, nu2 : float or array, optional
        Body 2; default equal to body 1.

    Returns
    -------
    E_star : float array, Pa

    Examples
    --------
    >>> float(effective_modulus(2.1e11, 0.3)) / 1e9
    115.3846...
    """
    E2 = E1 if E2 is None else E2
    nu2 = nu1 if nu2 is None else nu2
    E1, nu1 = _check_material(E1, nu1, "E1/nu1")
    E2, nu2 = _check_material(E2, nu2, "E2/nu2")
    return 1.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)


def combined_curvatures(
    k_wheel: ArrayLike, k_rail: ArrayLike, angle: ArrayLike = 0.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Relative curvatures ``(A, B)`` of the gap ``h = A x^2 + B y^2`` between two bodies.

    Parameters
    ----------
    k_wheel, k_rail : (..., 2) float
        Principal curvatures (1/m) of each body, convex positive (a concave flange root has a
        negative lateral curvature); index 0 along the rolling direction ``x``, 1 lateral ``y``.
        For the wheel, index 0 is ``1/r`` of the rolling circle, for the rail it is usually 0.
    angle : float or (...) float
        Angle (rad) between the principal axes of the two bodies (rail axes rotated by
        ``angle`` from the wheel's).

    Returns
    -------
    A, B : (...) float
        Half the principal curvatures of the gap (1/m); ``A`` belongs to the principal
        direction nearer the rolling direction. For ``angle = 0``
        ``A = (k_wheel[..., 0] + k_rail[..., 0]) / 2`` and
        ``B = (k_wheel[..., 1] + k_rail[..., 1]) / 2``.

    Raises
    ------
    ConformalContactError
        If ``A + B <= 0`` or either of ``A``, ``B`` is not positive (conformal or receding
        surfaces: no Hertz contact), or NaN input.

    Notes
    -----
    With ``k_1 = k_wheel``, ``k_2 = k_rail`` and ``psi = angle`` (Johnson 1985, §4.1;
    Timoshenko & Goodier 1951, §140)

    .. math::

        A + B = \\tfrac12 (k_{1x} + k_{1y} + k_{2x} + k_{2y}),\\quad
        |B - A| = \\tfrac12 \\sqrt{(k_{1x}-k_{1y})^2 + (k_{2x}-k_{2y})^2
                  + 2 (k_{1x}-k_{1y})(k_{2x}-k_{2y}) \\cos 2\\psi}.

    Examples
    --------
    >>> A, B = combined_curvatures([1 / 0.46, 0.0], [0.0, 1 / 0.3])
    >>> round(float(A), 6), round(float(B), 6)
    (1.086957, 1.666667)
    """
    kw = np.asarray(k_wheel, dtype=np.float64)
    kr = np.asarray(k_rail, dtype=np.float64)
    if kw.shape[-1:] != (2,) or kr.shape[-1:] != (2,):
        raise ConformalContactError(
            f"principal curvatures must have a last axis of length 2, got shapes {kw.shape} "
            f"and {kr.shape}"
        )
    psi = np.asarray(angle, dtype=np.float64)
    if not (np.isfinite(kw).all() and np.isfinite(kr).all() and np.isfinite(psi).all()):
        raise ConformalContactError("curvatures and angle must be finite (got NaN or inf)")
    kw, kr, psi = np.broadcast_arrays(kw, kr, psi[..., None])
    shape = kw.shape[:-1]
    out = _combined(_c(kw).reshape(-1, 2), _c(kr).reshape(-1, 2),
                    _c(psi[..., 0]).ravel(), np.empty((int(np.prod(shape)), 2)))
    A = out[:, 0].reshape(shape)
    B = out[:, 1].reshape(shape)
    if not ((out > 0.0).all()):
        bad = ~((A > 0.0) & (B > 0.0))
        i = np.flatnonzero(bad.ravel())[0]
        a_i, b_i = float(np.ravel(A)[i]), float(np.ravel(B)[i])
        raise ConformalContactError(
            f"no Hertz contact: relative curvatures A = {a_i} 1/m, B = {b_i} 1/m "
            f"(A + B = {a_i + b_i}); both must be > 0 (conformal or receding surfaces)"
        )
    return A, B


@dataclass(frozen=True)
class HertzEllipse:
    """Hertz contact ellipse (arrays of one common shape; SI units).

    Attributes
    ----------
    a : semi-axis along the rolling direction (m).
    b : lateral semi-axis (m).
    pmax : peak pressure ``3N / (2 pi a b)`` (Pa).
    approach : mutual approach of distant points of the two bodies (m).
    N : normal load (N).
    A, B : relative curvatures of the gap (1/m), as given.
    m, n : Hertz coefficients, ``a = m X``, ``b = n X`` with
        ``X = (3 N / (4 E* (A + B)))^(1/3)`` (so ``m > n`` when ``A < B``).
    E_star : contact modulus (Pa).
    """

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    pmax: NDArray[np.float64]
    approach: NDArray[np.float64]
    N: NDArray[np.float64]
    A: NDArray[np.float64]
    B: NDArray[np.float64]
    m: NDArray[np.float64]
    n: NDArray[np.float64]
    E_star: NDArray[np.float64]

    @property
    def c(self) -> NDArray[np.float64]:
        """Geometric mean semi-axis ``sqrt(a b)`` (m)."""
        return np.sqrt(self.a * self.b)

    @property
    def area(self) -> NDArray[np.float64]:
        """Contact area ``pi a b`` (m^2)."""
        return np.pi * self.a * self.b


def _check_curvatures(A: ArrayLike, B: ArrayLike) -> tuple[NDArray, NDArray]:
    A = np.asarray(A, dtype=np.float64)
    B = np.asarray(B, dtype=np.float64)
    bad = ~((A > 0.0) & (B > 0.0) & np.isfinite(A) & np.isfinite(B))
    if np.any(bad):
        A_b, B_b = np.broadcast_arrays(A, B)
        i = np.flatnonzero(np.broadcast_to(bad, A_b.shape).ravel())[0]
        raise ConformalContactError(
            f"relative curvatures must be finite and > 0, got A = {float(A_b.ravel()[i])} 1/m, "
            f"B = {float(B_b.ravel()[i])} 1/m"
        )
    return A, B


def ellipse(
    A: ArrayLike, B: ArrayLike, N: ArrayLike, E1: ArrayLike = 2.1e11, nu1: ArrayLike = 0.28,
    E2: ArrayLike | None = None, nu2: ArrayLike | None = None,
) -> HertzEllipse:
    """Hertz contact ellipse for relative curvatures ``A``, ``B`` and normal load ``N``.

    Parameters
    ----------
    A, B : float or array
        Relative curvatures of the gap ``h = A x^2 + B y^2`` (1/m), ``x`` rolling direction
        (see :func:`combined_curvatures`).
    N : float or array
        Normal load (N), > 0.
    E1, nu1 : float or array
        Young's modulus (Pa) and Poisson ratio of body 1 (default steel, 210 GPa, 0.28).
    E2, nu2 : float or array, optional
        Body 2; default equal to body 1.

    Returns
    -------
    HertzEllipse
        All fields broadcast to the common shape of the arguments.

    Raises
    ------
    LoadError
        ``N <= 0`` or NaN.
    MaterialError
        ``E <= 0`` or Poisson ratio outside (-1, 0.5).
    ConformalContactError
        ``A`` or ``B`` not positive.

    Notes
    -----
    With ``a_1 >= b_1`` the major and minor semi-axes, ``e^2 = 1 - (b_1/a_1)^2``, ``K``, ``E``
    the complete elliptic integrals of parameter ``e^2`` and ``A_1 <= B_1`` the curvatures
    along them (Johnson 1985, §4.2; Carlson 1995 for the integrals)

    .. math::

        \\frac{B_1}{A_1} = \\frac{E/(1-e^2) - K}{K - E},\\quad
        a_1^3 = \\frac{3 N (K - E)}{2 \\pi E^* e^2 A_1},\\quad
        p_{max} = \\frac{3N}{2\\pi a b},\\quad
        \\delta = \\frac{3 N K}{2 \\pi a_1 E^*}.

    Examples
    --------
    Sphere of radius 0.1 m on a plane, 1 kN, steel:

    >>> h = ellipse(5.0, 5.0, 1e3, E1=2.1e11, nu1=0.3)
    >>> round(float(h.a) * 1e3, 4), round(float(h.pmax) / 1e6, 1)
    (0.8662, 636.3)
    """
    E2 = E1 if E2 is None else E2
    nu2 = nu1 if nu2 is None else nu2
    A, B, N, E1, nu1, E2, nu2 = _bcast(
        *(np.asarray(v, dtype=np.float64) for v in (A, B, N, E1, nu1, E2, nu2)))
    S = np.stack([v.ravel() for v in (A, B, N, E1, E2, nu1, nu2)])
    if not (np.isfinite(S).all() and (S[:5] > 0.0).all() and (S[5:] > -1.0).all()
            and (S[5:] < 0.5).all()):
        _check_curvatures(A, B)
        bad = ~(N > 0.0) | ~np.isfinite(N)
        if np.any(bad):
            raise LoadError(f"normal load must be finite and > 0, got {_first_bad(bad, N)} N")
        effective_modulus(E1, nu1, E2, nu2)
    Es = 1.0 / ((1.0 - S[5] ** 2) / S[3] + (1.0 - S[6] ** 2) / S[4])
    out = _hertz(S[0], S[1], S[2], Es, np.empty((S.shape[1], 6))).reshape(A.shape + (6,))
    return HertzEllipse(
        a=out[..., 0], b=out[..., 1], pmax=out[..., 2], approach=out[..., 3],
        N=S[2].reshape(A.shape),
        A=S[0].reshape(A.shape), B=S[1].reshape(A.shape), m=out[..., 4], n=out[..., 5],
        E_star=Es.reshape(A.shape),
    )


def load_from_approach(
    A: ArrayLike, B: ArrayLike, approach: ArrayLike, E1: ArrayLike = 2.1e11,
    nu1: ArrayLike = 0.28, E2: ArrayLike | None = None, nu2: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """Normal load (N) for a given Hertz approach (penetration), the inverse of :func:`ellipse`.

    Parameters
    ----------
    A, B : float or array
        Relative curvatures (1/m).
    approach : float or array
        Approach ``delta`` (m), > 0.
    E1, nu1, E2, nu2
        As in :func:`ellipse`.

    Returns
    -------
    N : float array
        ``N = (2 pi E* delta alpha / (3 K))^(3/2)`` with ``a_1 = alpha N^(1/3)``, the major
        semi-axis law of :func:`ellipse`; so ``N ~ delta^(3/2)``.

    Examples
    --------
    >>> h = ellipse(1.0, 2.0, 1e4)
    >>> float(load_from_approach(1.0, 2.0, h.approach)) / 1e4
    1.0...
    """
    A, B = _check_curvatures(A, B)
    d = np.asarray(approach, dtype=np.float64)
    bad = ~(d > 0.0) | ~np.isfinite(d)
    if np.any(bad):
        raise LoadError(f"approach must be finite and > 0, got {_first_bad(bad, d)} m")
    Es = effective_modulus(E1, nu1, E2, nu2)
    A, B, d, Es = np.broadcast_arrays(A, B, d, Es)
    flat = [_c(v).ravel() for v in (A, B, d, Es)]
    return _hertz_load(*flat, np.empty(flat[0].size)).reshape(A.shape)
