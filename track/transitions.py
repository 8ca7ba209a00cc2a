r"""Transition laws on the unit interval: curvature and cant blends.

A transition of length :math:`L` from a start value :math:`v_s` to an end value :math:`v_e`
(horizontal curvature, or a rail head elevation of the cant) follows

.. math:: v(\xi) = v_s + (v_e - v_s)\, f(\xi), \qquad \xi = s / L \in [0, 1],

with a *blend* :math:`f` such that :math:`f(0) = 0`, :math:`f(1) = 1`. This module gives every
blend with its derivatives :math:`f', f'', f'''` (with respect to :math:`\xi`) and its integral
:math:`F(\xi) = \int_0^\xi f`, which gives the heading of a spiral:

.. math:: \psi(s) = \psi_0 + \kappa_s s + (\kappa_e - \kappa_s) L F(s / L).

Laws (IFC 4.3 ``IfcAlignmentHorizontalSegmentTypeEnum`` / ``IfcAlignmentCantSegmentTypeEnum``;
formulas as in the buildingSMART IFC alignment tutorial, "Section 2 - Horizontal Alignment",
IFC 4.3 ``IfcClothoid``, ``IfcSecondOrderPolynomialSpiral``, ``IfcThirdOrderPolynomialSpiral``,
``IfcCosineSpiral``, ``IfcSineSpiral``, ``IfcSeventhOrderPolynomialSpiral``):

============ ================================================ ==========================
name         :math:`f(\xi)`                                   IFC
============ ================================================ ==========================
constant     :math:`0` (cant only: the value stays)           CONSTANTCANT
linear       :math:`\xi` (alias ``clothoid``)                 CLOTHOID, LINEARTRANSITION
bloss        :math:`3\xi^2 - 2\xi^3`                          BLOSSCURVE
cosine       :math:`(1 - \cos \pi\xi)/2`                      COSINECURVE
sine         :math:`\xi - \sin(2\pi\xi)/(2\pi)`               SINECURVE
helmert      :math:`2\xi^2` for :math:`\xi \le 1/2`,          HELMERTCURVE
             :math:`1 - 2(1-\xi)^2` after (alias
             ``biquadratic``, ``schramm``)
viennese     :math:`35\xi^4 - 84\xi^5 + 70\xi^6 - 20\xi^7`    VIENNESEBEND
============ ================================================ ==========================

The Viennese bend is given without IFC's cant-coupled term
:math:`c_f (\xi^2 - 4\xi^3 + 5\xi^4 - 2\xi^5)`, which needs the height of the centre of
gravity and the cant segment; it is the pure seventh-order blend here.

The cubic parabola (IFC CUBIC, :math:`y = x^3 / (6 R L)`) is not a blend of the arc length: its
curvature is not a function of :math:`s/L` alone, so :mod:`track.alignment` handles it as a
geometry of its own (``Spiral(..., law="cubic_parabola")``).

All blends here are monotone on :math:`[0, 1]`, so a blended value stays between its end values.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from track.errors import SegmentError, StationError, plain

__all__ = [
    "LAWS",
    "ALIASES",
    "HORIZONTAL_LAWS",
    "KINKS",
    "CANT_LAWS",
    "canonical_law",
    "law_code",
    "blend",
    "blend_integral",
]

#: canonical law names, in the order of their integer codes used by the kernels.
LAWS: tuple[str, ...] = ("constant", "linear", "bloss", "cosine", "sine", "helmert", "viennese")

#: accepted alternative names (lower case) and the canonical law they stand for.
ALIASES: dict[str, str] = {
    "clothoid": "linear",
    "lineartransition": "linear",
    "constantcant": "constant",
    "blosscurve": "bloss",
    "cosinecurve": "cosine",
    "sinecurve": "sine",
    "sinusoid": "sine",
    "biquadratic": "helmert",
    "biquadraticparabola": "helmert",
    "schramm": "helmert",
    "helmertcurve": "helmert",
    "viennesebend": "viennese",
    "weinerbogen": "viennese",
}

#: laws a horizontal :class:`~track.alignment.Spiral` accepts (plus the cubic parabola).
HORIZONTAL_LAWS: tuple[str, ...] = ("linear", "bloss", "cosine", "sine", "helmert", "viennese")
#: laws a :class:`~track.alignment.Cant` segment accepts.
CANT_LAWS: tuple[str, ...] = LAWS
#: interior points :math:`\xi` of :math:`(0, 1)` where a blend is only piecewise smooth (its
#: second derivative jumps), per law; quadrature panels of :mod:`track.alignment` and the rail
#: breakpoints of :mod:`track.rails` put a boundary at each (laws not listed are analytic).
KINKS: dict[str, tuple[float, ...]] = {"helmert": (0.5,)}


def canonical_law(name: str, allowed: tuple[str, ...] = LAWS) -> str:
    """Canonical name of a transition law.

    Parameters
    ----------
    name : str
        A law name or alias, case and ``_``/``-``/space insensitive.
    allowed : tuple of str
        Canonical names accepted in this context.

    Returns
    -------
    str
        The canonical name, one of :data:`LAWS`.

    Raises
    ------
    SegmentError
        If the name is not a known law, or not one of ``allowed``.
    """
    if not isinstance(name, str):
        raise SegmentError(f"transition law must be a string, got {plain(name)}")
    key = name.strip().lower().replace("_", "").replace("-", "").replace(" ", "")
    key = ALIASES.get(key, key)
    if key not in allowed:
        raise SegmentError(
            f"unknown transition law {plain(name)}; expected one of {sorted(allowed)}"
            f" or an alias {sorted(a for a, c in ALIASES.items() if c in allowed)}"
        )
    return key


def law_code(name: str, allowed: tuple[str, ...] = LAWS) -> int:
    """Integer code of a law (its index in :data:`LAWS`), as used by :mod:`track._kernels`."""
    return LAWS.index(canonical_law(name, allowed))


def _check_t(t: ArrayLike) -> NDArray[np.float64]:
    from track.segments import real_array

    t = real_array("normalised parameter", t, StationError)
    bad = ~((t >= 0.0) & (t <= 1.0))
    if np.any(bad):
        raise StationError(
            f"normalised parameter must lie in [0, 1], got {plain(t[bad].ravel()[0])}"
        )
    return t


def blend(law: str, t: ArrayLike, der: int = 0) -> NDArray[np.float64]:
    r"""Blend :math:`f(\xi)` of a law or its derivative.

    Parameters
    ----------
    law : str
        Law name or alias (see the module docstring).
    t : (m,) float or float
        Normalised parameter :math:`\xi \in [0, 1]`.
    der : int
        0 for :math:`f`, 1..3 for :math:`d^k f / d\xi^k`, -1 for the integral
        :math:`F(\xi) = \int_0^\xi f(\tau)\, d\tau`.

    Returns
    -------
    (m,) float or float
        Same shape as ``t``.

    Raises
    ------
    SegmentError
        Unknown law or ``der`` outside ``-1..3``.
    StationError
        ``t`` outside ``[0, 1]`` or NaN.

    Examples
    --------
    >>> float(blend("bloss", 0.5))
    0.5
    >>> float(blend("helmert", 1.0, der=-1))
    0.5
    """
    name = canonical_law(law)
    if der not in (-1, 0, 1, 2, 3):
        raise SegmentError(f"blend derivative order must be -1..3, got {plain(der)}")
    x = _check_t(t)
    zero = np.zeros_like(x)
    pi = np.pi
    if name == "constant":
        return zero
    if name == "linear":
        return {-1: 0.5 * x * x, 0: x, 1: zero + 1.0, 2: zero, 3: zero}[der]
    if name == "bloss":
        if der == -1:
            return x**3 - 0.5 * x**4
        return {0: 3 * x**2 - 2 * x**3, 1: 6 * x - 6 * x**2, 2: 6 - 12 * x, 3: zero - 12.0}[der]
    if name == "cosine":
        if der == -1:
            return 0.5 * x - np.sin(pi * x) / (2 * pi)
        if der == 0:
            return 0.5 * (1 - np.cos(pi * x))
        # d^k/dx^k of -cos(pi x)/2 = -(pi^k/2) cos(pi x + k pi/2)
        return -0.5 * pi**der * np.cos(pi * x + der * pi / 2)
    if name == "sine":
        w = 2 * pi
        if der == -1:
            return 0.5 * x * x + (np.cos(w * x) - 1) / (w * w)
        if der == 0:
            return x - np.sin(w * x) / w
        # derivatives of -sin(w x)/w: -w^(k-1) sin(w x + k pi/2)
        return (1.0 if der == 1 else 0.0) - w ** (der - 1) * np.sin(w * x + der * pi / 2)
    if name == "helmert":
        lo = x <= 0.5
        r = 1 - x
        if der == -1:
            return np.where(lo, 2 * x**3 / 3, 1 / 12 + (x - 0.5) + (2 / 3) * (r**3 - 0.125))
        if der == 0:
            return np.where(lo, 2 * x * x, 1 - 2 * r * r)
        if der == 1:
            return np.where(lo, 4 * x, 4 * r)
        if der == 2:
            return np.where(lo, 4.0, -4.0)
        return zero
    # viennese
    c = {
        -1: (0, 0, 0, 0, 0, 7, -14, 10, -2.5),
        0: (0, 0, 0, 0, 35, -84, 70, -20),
        1: (0, 0, 0, 140, -420, 420, -140),
        2: (0, 0, 420, -1680, 2100, -840),
        3: (0, 840, -5040, 8400, -4200),
    }[der]
    return np.polynomial.polynomial.polyval(x, c)


def blend_integral(law: str, t: ArrayLike) -> NDArray[np.float64]:
    r"""Integral :math:`F(\xi) = \int_0^\xi f(\tau) d\tau` of a blend (``blend(law, t, -1)``)."""
    return blend(law, t, der=-1)
