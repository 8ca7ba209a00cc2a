r"""Exact reference curves with frames: circular arc, helix, clothoid, Bloss spiral, alignment.

A :class:`FramedCurve` is a unit-speed space curve :math:`p(s)`, :math:`s \in [0, S]` (arc
length), with a frame :math:`F(s) = [t, j, k]` (tangent first) and its body curvature (Darboux)
vector :math:`\omega`, :math:`[\omega] = F^T F'`. Points are ``(..., 3)``, frames
``(..., 3, 3)``. Closed forms: the arc and the helix (Frenet frame; :math:`\kappa = a/c^2`,
:math:`\tau = b/c^2`), the clothoid through the Fresnel integrals (Abramowitz & Stegun 1964,
7.3), the Bloss spiral :math:`\kappa = k_1(3u^2 - 2u^3)` (Bloss 1936, Organ Fortschr.
Eisenbahnwes. 91) by Gauss-Legendre quadrature of its quartic heading. :class:`AlignmentCurve`
re-parameterises a station-parameterised track alignment by its 3D arc length.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import fresnel

from ancf.errors import ParameterError
from ancf.so3 import _rz, euler_angular_velocity, frames_from_euler

__all__ = [
    "FramedCurve",
    "AlignmentCurve",
    "circular_arc",
    "helix",
    "clothoid",
    "bloss_spiral",
]

class FramedCurve:
    r"""Exact reference: a unit-speed space curve :math:`p(s)`, :math:`s \in [0, S]`, with a
    frame :math:`F(s) = [t, j, k]` whose first column is the tangent.

    Subclasses implement ``_derivative(s, nu)`` (nu 0..3, arc-length derivatives),
    ``_frame(s)`` and ``_darboux(s)`` (body curvature vector :math:`\omega`,
    :math:`[\omega] = F^T F'`) on 1-D arrays. Instances are callables ``curve(s, nu)`` as
    :func:`ancf.fit` expects.

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.reference_curves import helix
    >>> c = helix(radius=1.0, rise=0.5, angle=np.pi)
    >>> F = c.frame([0.3])[0]
    >>> bool(np.allclose(F[:, 0], c.derivative([0.3], 1)[0], rtol=0, atol=1e-15))
    True
    """

    length: float = 1.0
    name: str = "curve"

    def _derivative(self, s: NDArray, nu: int) -> NDArray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _frame(self, s: NDArray) -> NDArray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _darboux(self, s: NDArray) -> NDArray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _s(self, s: ArrayLike) -> tuple[NDArray, tuple[int, ...]]:
        sa = np.asarray(s, dtype=float)
        flat = sa.ravel()
        if not np.isfinite(flat).all():
            raise ParameterError(f"arc length {float(flat[~np.isfinite(flat)][0])!r} is not finite")
        tol = 1e-9 * self.length
        bad = (flat < -tol) | (flat > self.length + tol)
        if bad.any():
            raise ParameterError(f"arc length {float(flat[bad][0])!r} outside [0, {float(self.length)!r}]")
        return np.clip(flat, 0.0, self.length), sa.shape

    def __call__(self, s: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        return self.derivative(s, nu)

    def derivative(self, s: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """``nu``-th arc-length derivative (..., 3), nu in 0..3."""
        if nu not in (0, 1, 2, 3):
            raise ParameterError(f"derivative order must be 0..3, got {nu!r}")
        f, shape = self._s(s)
        return self._derivative(f, nu).reshape(shape + (3,))

    def position(self, s: ArrayLike) -> NDArray[np.float64]:
        return self.derivative(s, 0)

    def frame(self, s: ArrayLike) -> NDArray[np.float64]:
        """Frames (..., 3, 3), columns t, j, k."""
        f, shape = self._s(s)
        return self._frame(f).reshape(shape + (3, 3))

    def darboux(self, s: ArrayLike) -> NDArray[np.float64]:
        """Body curvature vector (..., 3): twist, and the bending components about j, k."""
        f, shape = self._s(s)
        return self._darboux(f).reshape(shape + (3,))

    def curvature(self, s: ArrayLike) -> NDArray[np.float64]:
        """:math:`\\kappa = |p''|` (unit speed)."""
        return np.linalg.norm(self.derivative(s, 2), axis=-1)

    def torsion(self, s: ArrayLike) -> NDArray[np.float64]:
        """:math:`\\tau = (p' \\times p'') \\cdot p''' / |p' \\times p''|^2`; 0 where straight."""
        d1, d2, d3 = (self.derivative(s, k) for k in (1, 2, 3))
        c = np.cross(d1, d2)
        c2 = np.einsum("...i,...i->...", c, c)
        small = c2 <= 1e-24
        return np.where(small, 0.0, np.einsum("...i,...i->...", c, d3) / np.where(small, 1.0, c2))

    def nodes(self, x: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """Nodal data ``(r (n,3), frames (n,3,3), omega (n,3))`` at arc lengths ``x``."""
        return self.position(x), self.frame(x), self.darboux(x)

    def project(
        self, points: ArrayLike, s0: ArrayLike, iterations: int = 30
    ) -> tuple[NDArray, NDArray]:
        """Closest points on the curve near starting arc lengths ``s0``: ``(s, distance)``.

        Newton's method on :math:`g(s) = (p(s) - y)\\cdot p'(s)`, steps clipped to 5 % of the
        length, the parameter kept in ``[0, S]`` (an end point is then the answer).
        """
        y = np.asarray(points, dtype=float).reshape(-1, 3)
        s = np.clip(np.asarray(s0, dtype=float).ravel(), 0.0, self.length)
        cap = 0.05 * self.length
        for _ in range(iterations):
            d = self._derivative(s, 0) - y
            d1, d2 = self._derivative(s, 1), self._derivative(s, 2)
            g = np.einsum("mi,mi->m", d, d1)
            dg = np.einsum("mi,mi->m", d1, d1) + np.einsum("mi,mi->m", d, d2)
            step = np.where(dg > 0, -g / np.where(dg > 0, dg, 1.0), -np.sign(g) * cap)
            step = np.clip(step, -cap, cap)
            s_new = np.clip(s + step, 0.0, self.length)
            done = np.abs(s_new - s) <= 1e-15 * max(self.length, 1.0)
            s = s_new
            if done.all():
                break
        return s, np.linalg.norm(self._derivative(s, 0) - y, axis=1)


class _Planar(FramedCurve):
    """Planar curve in the xy plane from heading psi(s); frame Rz(psi), omega = (0, 0, kappa)."""

    def _psi(self, s):  # heading and curvature, its first two derivatives
        raise NotImplementedError

    def _xy(self, s):
        raise NotImplementedError

    def _derivative(self, s, nu):
        psi, k, dk = self._psi(s)
        c, sn, z = np.cos(psi), np.sin(psi), np.zeros_like(s)
        if nu == 0:
            x, y = self._xy(s)
            return np.stack([x, y, z], -1)
        if nu == 1:
            return np.stack([c, sn, z], -1)
        if nu == 2:
            return np.stack([-k * sn, k * c, z], -1)
        return np.stack([-k * k * c - dk * sn, -k * k * sn + dk * c, z], -1)

    def _frame(self, s):
        return _rz(self._psi(s)[0])

    def _darboux(self, s):
        k = self._psi(s)[1]
        z = np.zeros_like(s)
        return np.stack([z, z, k], -1)


class _Arc(_Planar):
    def __init__(self, radius: float, angle: float):
        self.radius, self.angle = radius, angle
        self.length = radius * angle
        self.name = "arc"

    def _psi(self, s):
        k = np.full_like(s, 1.0 / self.radius)
        return s / self.radius, k, np.zeros_like(s)

    def _xy(self, s):
        a = s / self.radius
        return self.radius * np.sin(a), self.radius * (1 - np.cos(a))


class _Clothoid(_Planar):
    def __init__(self, length: float, k_end: float):
        self.length, self.k_end = length, k_end
        self.c = k_end / length
        self.name = "clothoid"

    def _psi(self, s):
        return 0.5 * self.c * s * s, self.c * s, np.full_like(s, self.c)

    def _xy(self, s):
        a = np.sqrt(np.pi / abs(self.c))
        S, C = fresnel(s / a)
        return a * C, np.sign(self.c) * a * S


class _Bloss(_Planar):
    _G = np.polynomial.legendre.leggauss(48)

    def __init__(self, length: float, k_end: float):
        self.length, self.k_end = length, k_end
        self.name = "bloss"

    def _psi(self, s):
        L, k1 = self.length, self.k_end
        u = s / L
        psi = k1 * L * (u**3 - 0.5 * u**4)
        k = k1 * (3 * u**2 - 2 * u**3)
        dk = k1 * (6 * u - 6 * u**2) / L
        return psi, k, dk

    def _xy(self, s):
        # Gauss-Legendre (48 points) of (cos psi, sin psi) on [0, s]; psi is a quartic, the
        # integrand entire: exact to rounding for the turning angles used here.
        g, w = self._G
        t = 0.5 * s[:, None] * (1 + g[None, :])
        psi = self._psi(t.ravel())[0].reshape(t.shape)
        return 0.5 * s * (np.cos(psi) @ w), 0.5 * s * (np.sin(psi) @ w)


class _Helix(FramedCurve):
    def __init__(self, radius: float, rise: float, angle: float):
        self.a, self.b, self.angle = radius, rise, angle
        self.cc = np.hypot(radius, rise)
        self.length = self.cc * angle
        self.name = "helix"

    def _derivative(self, s, nu):
        a, b, c = self.a, self.b, self.cc
        w = 1.0 / c
        t = s * w
        ct, st = np.cos(t), np.sin(t)
        if nu == 0:  # starts at the origin heading (0, a, b)/c direction rotated to +x
            return np.stack([a * st, a * (1 - ct), b * t], -1)
        if nu == 1:
            return np.stack([a * w * ct, a * w * st, np.full_like(s, b * w)], -1)
        if nu == 2:
            return np.stack([-a * w * w * st, a * w * w * ct, np.zeros_like(s)], -1)
        return np.stack([-a * w**3 * ct, -a * w**3 * st, np.zeros_like(s)], -1)

    def _frame(self, s):
        # track-type frame: heading psi = s/c, pitch theta = atan(b/a), no bank; here j is
        # the principal normal and k the binormal (Frenet frame).
        psi = s / self.cc
        theta = np.full_like(s, np.arctan2(self.b, self.a))
        return frames_from_euler(np.stack([psi, theta, np.zeros_like(s)], -1))

    def _darboux(self, s):
        c2 = self.cc**2
        z = np.zeros_like(s)
        return np.stack([z + self.b / c2, z, z + self.a / c2], -1)


def circular_arc(radius: float = 1.0, angle: float = np.pi / 2) -> FramedCurve:
    """Planar circular arc (left turn from the origin heading +X), curvature ``1/radius``.

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.reference_curves import circular_arc
    >>> arc = circular_arc(2.0, np.pi / 2)
    >>> arc.position(arc.length).round(12) + 0.0
    array([2., 2., 0.])
    """
    _positive(radius, "radius")
    _positive(angle, "angle")
    return _Arc(float(radius), float(angle))


def helix(radius: float = 1.0, rise: float = 0.5, angle: float = np.pi) -> FramedCurve:
    r"""Circular helix :math:`(a\sin t, a(1-\cos t), b t)`, :math:`t \in [0, \text{angle}]`,
    :math:`\kappa = a/c^2`, :math:`\tau = b/c^2`, :math:`c = \sqrt{a^2+b^2}`; Frenet frame
    (= track frame with constant pitch, no bank), :math:`\omega = (\tau, 0, \kappa)`.

    Examples
    --------
    >>> from ancf.reference_curves import helix
    >>> c = helix(radius=1.0, rise=1.0)
    >>> round(float(c.curvature(0.5)), 14), round(float(c.torsion(0.5)), 14)
    (0.5, 0.5)
    """
    _positive(radius, "radius")
    _positive(angle, "angle")
    if not np.isfinite(rise):
        raise ParameterError(f"rise must be finite, got {float(rise)!r}")
    return _Helix(float(radius), float(rise), float(angle))


def clothoid(length: float = 1.0, k_end: float = np.pi / 2) -> FramedCurve:
    """Planar clothoid from curvature 0 to ``k_end`` over ``length`` (Fresnel integrals).

    Examples
    --------
    >>> from ancf.reference_curves import clothoid
    >>> c = clothoid(length=100.0, k_end=1 / 300.0)
    >>> round(float(c.curvature(50.0)) * 600.0, 12)
    1.0
    """
    _positive(length, "length")
    if not np.isfinite(k_end) or k_end == 0:
        raise ParameterError(f"k_end must be finite and non-zero, got {float(k_end)!r}")
    return _Clothoid(float(length), float(k_end))


def bloss_spiral(length: float = 1.0, k_end: float = np.pi / 2) -> FramedCurve:
    r"""Planar Bloss spiral, :math:`\kappa = k_1 (3u^2 - 2u^3)`, :math:`u = s/L`; the
    position is integrated by Gauss-Legendre quadrature of the (quartic) heading.

    Examples
    --------
    >>> from ancf.reference_curves import bloss_spiral
    >>> c = bloss_spiral(length=1.0, k_end=2.0)
    >>> round(float(c.curvature(0.5)), 12), round(float(c.darboux(1.0)[2]), 12)
    (1.0, 2.0)
    """
    _positive(length, "length")
    if not np.isfinite(k_end):
        raise ParameterError(f"k_end must be finite, got {float(k_end)!r}")
    return _Bloss(float(length), float(k_end))


def _positive(v, name):
    if not np.isfinite(v) or v <= 0:
        raise ParameterError(f"{name} must be finite and > 0, got {float(v)!r}")


class AlignmentCurve(FramedCurve):
    r"""A station-parameterised curve with frames (e.g. :class:`track.Alignment`) as a unit-speed
    :class:`FramedCurve` in its 3D arc length ``s``.

    The alignment must offer ``length`` (stations ``u`` in ``[0, length]``),
    ``position(u, der)`` (der 0..3), ``frame(u)``, ``euler(u, der)`` (track Euler angles and
    their station derivatives) and ``arc_length(u)``. :math:`u(s)` is found by Newton's method;
    with :math:`a = R'`, :math:`b = R''`, :math:`c = R'''` (station derivatives) and
    :math:`\sigma = |a|`: :math:`p_s = a/\sigma`,
    :math:`p_{ss} = b/\sigma^2 - (a\cdot b)\, a/\sigma^4`,
    :math:`p_{sss} = c/\sigma^3 - 3(a\cdot b)\, b/\sigma^5 - (b\cdot b + a\cdot c)\, a/\sigma^5
    + 4 (a\cdot b)^2 a/\sigma^7`; the Darboux vector is the Euler-rate one
    (:func:`ancf.so3.euler_angular_velocity`) divided by :math:`\sigma`.

    Parameters
    ----------
    alignment : object
        The station-parameterised curve (protocol above).
    name : str
        Label used in reports.

    Examples
    --------
    >>> from track.alignment import Alignment, Arc, Spiral
    >>> from ancf.reference_curves import AlignmentCurve
    >>> c = AlignmentCurve(Alignment([Spiral(10.0, 0.0, 0.01), Arc(20.0, 0.01)]))
    >>> round(c.length, 9), round(float(c.curvature(25.0)), 12)
    (30.0, 0.01)
    """

    def __init__(self, alignment, name: str = "track"):
        for attr in ("length", "position", "frame", "euler", "arc_length"):
            if not hasattr(alignment, attr):
                raise ParameterError(
                    f"alignment {type(alignment).__name__} has no {attr!r}: expected "
                    "length, position(u, der), frame(u), euler(u, der), arc_length(u)"
                )
        self.alignment = alignment
        self.name = name
        self.station_length = float(alignment.length)
        _positive(self.station_length, "alignment length")
        self.length = float(alignment.arc_length(self.station_length))

    def arc_length_at(self, u: ArrayLike) -> NDArray[np.float64]:
        """3D arc length (...) at stations ``u`` (...)."""
        return np.asarray(self.alignment.arc_length(u), dtype=float)

    def stations(self, s: ArrayLike) -> NDArray[np.float64]:
        """Stations ``u`` (...) at 3D arc lengths ``s`` (...) (Newton's method, to rounding)."""
        f, shape = self._s(s)
        return self._u(f).reshape(shape)

    def _u(self, s: NDArray) -> NDArray:
        ul = self.station_length
        u = np.clip(s * (ul / self.length), 0.0, ul)
        for _ in range(8):  # Newton, quadratic: converged to rounding after 3-4 steps
            sig = np.linalg.norm(self.alignment.position(u, 1), axis=-1)
            du = (self.alignment.arc_length(u) - s) / sig
            u = np.clip(u - du, 0.0, ul)
            if np.abs(du).max(initial=0.0) <= 1e-15 * ul:
                break
        return u

    def _derivative(self, s, nu):
        u = self._u(s)
        al = self.alignment
        if nu == 0:
            return al.position(u, 0)
        a = al.position(u, 1)
        sig = np.linalg.norm(a, axis=-1)[:, None]
        if nu == 1:
            return a / sig
        b = al.position(u, 2)
        ab = np.einsum("mi,mi->m", a, b)[:, None]
        if nu == 2:
            return b / sig**2 - ab * a / sig**4
        c = al.position(u, 3)
        bb = np.einsum("mi,mi->m", b, b)[:, None]
        ac = np.einsum("mi,mi->m", a, c)[:, None]
        return c / sig**3 - 3 * ab * b / sig**5 - (bb + ac) * a / sig**5 + 4 * ab**2 * a / sig**7

    def _frame(self, s):
        return self.alignment.frame(self._u(s))

    def _darboux(self, s):
        u = self._u(s)
        al = self.alignment
        sig = np.linalg.norm(al.position(u, 1), axis=-1)[:, None]
        return euler_angular_velocity(al.euler(u), al.euler(u, 1)) / sig
