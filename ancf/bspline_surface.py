"""Tensor-product B-spline surfaces (optionally rational), the form CAD exchange writes.

.. math:: S(u, v) = \\frac{\\sum_{ij} N_i(u) M_j(v)\\, w_{ij} P_{ij}}
                         {\\sum_{ij} N_i(u) M_j(v)\\, w_{ij}}

with B-spline bases :math:`N_i` of degree ``degree_u`` on ``knots_u`` and :math:`M_j` of
degree ``degree_v`` on ``knots_v``, control points :math:`P_{ij}` and weights
:math:`w_{ij}` (all 1 for a polynomial surface): Piegl & Tiller, *The NURBS Book*, 2nd ed.,
1997, eq. (3.11) and (4.15).  The bases are those of ``scipy.interpolate.BSpline``, so a
surface of one control row is that scipy curve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ancf._validate import check_size, integer, real_array
from ancf.errors import BSplineError, plain

__all__ = ["BSplineSurface"]


@dataclass(frozen=True)
class BSplineSurface:
    """A tensor-product B-spline surface (optionally rational).

    Parameters
    ----------
    knots_u : (nu + degree_u + 1,) float
        Clamped, non-decreasing knot vector in the first parameter.
    knots_v : (nv + degree_v + 1,) float
        The same in the second parameter.
    degree_u, degree_v : int
    control : (nu, nv, 3) float
        Control net (Cartesian points; for a rational surface the *Cartesian* control
        points, the weights apart).
    weights : (nu, nv) float or None
        Positive weights of a NURBS surface; ``None`` for a polynomial surface.

    Raises
    ------
    ancf.BSplineError
        Wrong shapes, knot counts or degrees, decreasing or non-finite knots, NaN control
        points, non-positive weights.

    Notes
    -----
    :math:`S(u, v) = \\sum_{ij} N_i(u) M_j(v) w_{ij} P_{ij} / \\sum_{ij} N_i(u) M_j(v) w_{ij}`
    (Piegl & Tiller, *The NURBS Book*, eq. 4.15), ``w = 1`` without weights.

    Examples
    --------
    A bilinear patch, the unit square lifted at one corner:

    >>> import numpy as np
    >>> t = [0.0, 0.0, 1.0, 1.0]
    >>> net = np.array([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1.0]]])
    >>> surf = BSplineSurface(t, t, 1, 1, net)
    >>> surf(0.5, 0.5).tolist()
    [0.5, 0.5, 0.25]
    """

    knots_u: NDArray[np.float64]
    knots_v: NDArray[np.float64]
    degree_u: int
    degree_v: int
    control: NDArray[np.float64]
    weights: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        tu = real_array("knots_u", self.knots_u, BSplineError, finite=None)
        tv = real_array("knots_v", self.knots_v, BSplineError, finite=None)
        c = real_array("control", self.control, BSplineError, finite=None)
        if c.ndim != 3 or c.shape[2] != 3:
            raise BSplineError(f"control net must have shape (nu, nv, 3), got {c.shape}")
        degrees = []
        for name, t, k, n in (("u", tu, self.degree_u, c.shape[0]),
                              ("v", tv, self.degree_v, c.shape[1])):
            if isinstance(k, (bool, np.bool_)) or not isinstance(k, (int, np.integer)) or k < 1:
                raise BSplineError(f"degree_{name} {plain(k)!r}: expected a positive integer")
            k = int(k)
            degrees.append(k)
            if t.ndim != 1 or t.size != n + k + 1:
                raise BSplineError(
                    f"knots_{name} has {t.size} values, expected n + degree + 1 = {n + k + 1}")
            if not np.all(np.isfinite(t)):
                i = int(np.flatnonzero(~np.isfinite(t))[0])
                raise BSplineError(f"knots_{name}[{i}] = {float(t[i])!r} is not finite (NaN or inf)")
            if np.any(np.diff(t) < 0):
                i = int(np.flatnonzero(np.diff(t) < 0)[0])
                raise BSplineError(f"knots_{name} must be non-decreasing: knots_{name}[{i + 1}] = "
                                   f"{float(t[i + 1])!r} < knots_{name}[{i}] = {float(t[i])!r}")
            if t[-k - 1] <= t[k]:
                raise BSplineError(f"knots_{name} span an empty domain [{float(t[k])!r}, "
                                   f"{float(t[-k - 1])!r}]")
        if not np.all(np.isfinite(c)):
            i, j, m = (int(a) for a in np.argwhere(~np.isfinite(c))[0])
            raise BSplineError(f"control[{i}, {j}, {m}] = {float(c[i, j, m])!r} is not finite (NaN or inf)")
        w = None
        if self.weights is not None:
            w = real_array("weights", self.weights, BSplineError)
            if w.shape != c.shape[:2]:
                raise BSplineError(f"weights must have shape {c.shape[:2]}, got {w.shape}")
            if np.any(w <= 0):
                i, j = (int(a) for a in np.argwhere(w <= 0)[0])
                raise BSplineError(f"weights must be positive, got weights[{i}, {j}] = {float(w[i, j])!r}")
        object.__setattr__(self, "knots_u", tu)
        object.__setattr__(self, "knots_v", tv)
        object.__setattr__(self, "degree_u", degrees[0])
        object.__setattr__(self, "degree_v", degrees[1])
        object.__setattr__(self, "control", c)
        object.__setattr__(self, "weights", w)

    @property
    def shape(self) -> tuple[int, int]:
        """(int, int): size ``(nu, nv)`` of the control net."""
        return self.control.shape[:2]

    @property
    def rational(self) -> bool:
        """bool: whether the surface has weights (NURBS)."""
        return self.weights is not None

    @property
    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Parameter ranges ``((u0, u1), (v0, v1))``."""
        ku, kv = self.degree_u, self.degree_v
        return ((float(self.knots_u[ku]), float(self.knots_u[-ku - 1])),
                (float(self.knots_v[kv]), float(self.knots_v[-kv - 1])))

    def _basis(self, which: str, x: NDArray, der: int) -> NDArray:
        t, k, n = ((self.knots_u, self.degree_u, self.shape[0]) if which == "u"
                   else (self.knots_v, self.degree_v, self.shape[1]))
        (lo, hi) = self.domain[0 if which == "u" else 1]
        if not np.all(np.isfinite(x)):
            i = int(np.flatnonzero(~np.isfinite(x))[0])
            raise BSplineError(f"{which} parameter {float(x[i])!r} (index {i}) is not finite")
        eps = 1e-12 * max(1.0, abs(hi - lo))
        bad = (x < lo - eps) | (x > hi + eps)
        if np.any(bad):
            raise BSplineError(f"{which} parameter {float(x[bad][0])} outside the surface "
                               f"domain [{lo}, {hi}]")
        from scipy.interpolate import BSpline

        return BSpline(t, np.eye(n), k, extrapolate=False)(np.clip(x, lo, hi), nu=der)

    def __call__(self, u: ArrayLike, v: ArrayLike, du: int = 0, dv: int = 0
                 ) -> NDArray[np.float64]:
        """Points (or partial derivatives, polynomial surfaces only) at pairs ``(u, v)``.

        Parameters
        ----------
        u, v : (m,) float
            Parameter pairs (broadcast together).
        du, dv : int
            Derivative orders.

        Returns
        -------
        (m, 3) float
        """
        du = integer("du", du, 0, None, BSplineError)
        dv = integer("dv", dv, 0, None, BSplineError)
        ua = real_array("u", u, BSplineError, finite=None)
        va = real_array("v", v, BSplineError, finite=None)
        try:
            bshape = np.broadcast_shapes(ua.shape, va.shape)
        except ValueError:
            raise BSplineError(f"u of shape {ua.shape} and v of shape {va.shape} do not broadcast") from None
        check_size("u, v", float(np.prod(bshape, dtype=float)), "max_points", bshape)
        uu, vv = np.broadcast_arrays(ua, va)
        shape = uu.shape
        uu, vv = uu.reshape(-1), vv.reshape(-1)
        Nu = self._basis("u", uu, du)
        Nv = self._basis("v", vv, dv)
        if self.weights is None:
            out = np.einsum("mi,mj,ijk->mk", Nu, Nv, self.control)
        else:
            if du or dv:
                raise BSplineError("derivatives of rational surfaces are not implemented")
            w = self.weights
            num = np.einsum("mi,mj,ijk->mk", Nu, Nv, self.control * w[..., None])
            out = num / np.einsum("mi,mj,ij->m", Nu, Nv, w)[:, None]
        return out.reshape(shape + (3,))

    def grid(self, u: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
        """Points on the grid ``u x v``, shape ``(mu, mv, 3)``."""
        uu = real_array("u", u, BSplineError, finite=None).reshape(-1)
        vv = real_array("v", v, BSplineError, finite=None).reshape(-1)
        check_size("grid u x v", float(uu.size) * float(vv.size), "max_points", (uu.size, vv.size))
        Nu, Nv = self._basis("u", uu, 0), self._basis("v", vv, 0)
        if self.weights is None:
            return np.einsum("ai,bj,ijk->abk", Nu, Nv, self.control)
        w = self.weights
        num = np.einsum("ai,bj,ijk->abk", Nu, Nv, self.control * w[..., None])
        return num / np.einsum("ai,bj,ij->ab", Nu, Nv, w)[..., None]
