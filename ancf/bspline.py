"""Exact conversion between ANCF cable meshes and B-splines, and C2 constraints.

A cubic (quintic) ANCF element is a cubic (quintic) Bezier segment with the same parameter
(Sanborn & Shabana 2009): for ``u = (x - x_e)/L``, ``P0 = r0``, ``P1 = r0 + L r0'/3``, ``P2 = r1 - L r1'/3``,
``P3 = r1``. A mesh is therefore a B-spline whose interior knots are the nodes, with
multiplicity ``p - c`` where ``c`` is the continuity order actually present at the node
(Piegl & Tiller, *The NURBS Book*, 2.5; Lan & Shabana 2010):

========== ===================== ======================
element    C0 joint / C1 / C2     ... C3 / C4 (quintic)
========== ===================== ======================
Cable3     3 / 2 / 1
Cable5     5 / 4 / 3              2 / 1
========== ===================== ======================

Multiplicities never drop below 1, so every node stays a knot. The conversion is exact to
rounding in both directions (:func:`to_bspline`, :func:`from_bspline`).

Rational curves (NURBS) travel as :class:`RationalBSpline`: a ``BSpline`` of homogeneous
points ``(w P, )`` and the weights ``w``. A polynomial ANCF mesh cannot hold them exactly;
:func:`from_bspline` interpolates them with ``Cable5`` elements, refining until a stated
tolerance is met, and reports the achieved error.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb, factorial
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sps
from numpy.typing import ArrayLike, NDArray

from ancf._config import TOL
from ancf.elements import cable_for_order
from ancf._validate import check_mesh, check_size, integer, option, real_array, real_number
from ancf.errors import BSplineError, ParameterError
from ancf.errors import plain as _plain
from ancf.mesh import CableMesh, _c1_nodes

if TYPE_CHECKING:  # scipy.interpolate is imported where it is used (import ancf stays light)
    from scipy.interpolate import BSpline

__all__ = [
    "to_bspline",
    "from_bspline",
    "RationalBSpline",
    "c2_constraints",
    "c2_basis",
    "knot_multiplicities",
]


# ------------------------------------------------------------------------ rational curves
@dataclass(frozen=True)
class RationalBSpline:
    """A rational B-spline (NURBS) curve in 3D.

    Attributes
    ----------
    spline : BSpline
        B-spline of the weighted (homogeneous) points ``w_i P_i``, ``c`` of shape (n, 3).
    weights : (n,) float
        Positive weights ``w_i``.
    """

    spline: BSpline
    weights: NDArray[np.float64]

    def __post_init__(self):
        from scipy.interpolate import BSpline
        if not isinstance(self.spline, BSpline):
            raise BSplineError(f"spline must be a scipy BSpline, got {type(self.spline).__name__}")
        w = real_array("weights", self.weights, BSplineError)
        c = np.asarray(self.spline.c)
        if w.ndim != 1 or w.size != c.shape[0]:
            raise BSplineError(f"weights must have shape ({c.shape[0]},), got {w.shape}")
        if (w <= 0).any():
            i = int(np.flatnonzero(w <= 0)[0])
            raise BSplineError(f"weights must be positive, got weights[{i}] = {_plain(w[i])!r}")
        object.__setattr__(self, "weights", w)

    @classmethod
    def from_points(cls, t: ArrayLike, points: ArrayLike, weights: ArrayLike, k: int) -> "RationalBSpline":
        """Build from control points ``P_i`` (n, 3) and weights ``w_i`` (n,)."""
        from scipy.interpolate import BSpline

        p = real_array("points", points, BSplineError)
        w = real_array("weights", weights, BSplineError)
        k = integer("k", k, 1, 5, BSplineError)
        t = real_array("t", t, BSplineError)
        if p.ndim != 2 or p.shape[1] != 3 or w.shape != (p.shape[0],):
            raise BSplineError(
                f"points must have shape (n, 3) and weights (n,), got {p.shape} and {w.shape}"
            )
        try:
            spl = BSpline(t, p * w[:, None], k)
        except ValueError as exc:
            raise BSplineError(f"knots t ({t.size} values) and {p.shape[0]} points of degree {k} "
                               f"do not form a B-spline: {exc}") from None
        return cls(spl, w)

    @property
    def k(self) -> int:
        return self.spline.k

    @property
    def t(self) -> NDArray[np.float64]:
        return self.spline.t

    @property
    def points(self) -> NDArray[np.float64]:
        """(n, 3) control points ``P_i``."""
        return self.spline.c / self.weights[:, None]

    def __call__(self, x: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """``nu``-th derivative of ``C(x) = A(x) / w(x)`` (Leibniz rule, Piegl & Tiller 4.8)."""
        from scipy.interpolate import BSpline

        x = real_array("x", x, BSplineError)
        nu = integer("nu", nu, 0, None, BSplineError)
        check_size("x", x.size, "max_points", x.shape)
        wspl = BSpline(self.spline.t, self.weights, self.spline.k)
        A = [self.spline(x, j) for j in range(nu + 1)]
        W = [wspl(x, j) for j in range(nu + 1)]
        C = []
        for j in range(nu + 1):
            v = A[j].copy()
            for i in range(1, j + 1):
                v -= comb(j, i) * W[i][..., None] * C[j - i]
            C.append(v / W[0][..., None])
        return C[nu]


# ------------------------------------------------------------------------ helpers
def _bezier_derivs(P: NDArray[np.float64], L: NDArray[np.float64], nvec: int):
    """End derivatives of Bezier segments ``P`` (ns, p+1, 3) over lengths ``L`` (ns,).

    Returns ``start, end`` of shape (ns, nvec, 3): derivatives 0..nvec-1 with respect to x.
    """
    p = P.shape[1] - 1
    start = np.empty((P.shape[0], nvec, 3))
    end = np.empty_like(start)
    fwd = P.copy()
    for j in range(nvec):
        scale = factorial(p) / factorial(p - j) / L[:, None] ** j
        start[:, j] = fwd[:, 0] * scale
        end[:, j] = fwd[:, -1] * scale
        fwd = np.diff(fwd, axis=1)
    return start, end


def _hermite_to_bezier(start, end, L, p):
    """Bezier points (ns, p+1, 3) of segments with end derivatives ``start``/``end``."""
    ns = start.shape[0]
    P = np.empty((ns, p + 1, 3))
    m = start.shape[1]
    # P_j from the derivatives at u = 0: d^j/du^j = p!/(p-j)! Delta^j P_0
    for j in range(m):
        dj = start[:, j] * (L[:, None] ** j) * factorial(p - j) / factorial(p)
        # Delta^j P_0 = sum_i (-1)^(j-i) C(j,i) P_i  ->  P_j = dj - sum_{i<j} ...
        acc = dj.copy()
        for i in range(j):
            acc -= (-1) ** (j - i) * comb(j, i) * P[:, i]
        P[:, j] = acc
    for j in range(m):
        dj = end[:, j] * (L[:, None] ** j) * factorial(p - j) / factorial(p)
        # nabla^j P_p = sum_i (-1)^i C(j,i) P_{p-i}; the coefficient of P_{p-j} is (-1)^j
        acc = dj.copy()
        for i in range(j):
            acc -= (-1) ** i * comb(j, i) * P[:, p - i]
        P[:, p - j] = acc * (-1) ** j
    return P


def _element_bezier(mesh: CableMesh) -> NDArray[np.float64]:
    """Bezier control points (ne, p+1, 3) of every element of the mesh."""
    if not mesh.element.is_curve():
        raise BSplineError(f"{mesh.element.name} elements are not Bezier segments of one curve")
    p = mesh.order
    nvec = mesh.element.vectors_per_node
    c = mesh._coords  # (ne, 2*nvec, 3)
    return _hermite_to_bezier(c[:, :nvec], c[:, nvec:], mesh.element_lengths, p)


def _derivative_jumps(left, right, P, L, rel):
    """Which end derivatives jump between consecutive Bezier segments.

    ``left``/``right`` (nb, m, 3): derivatives 0..m-1 at the end of segment ``s`` and the start
    of ``s + 1``; ``P`` (ns, p+1, 3) Bezier points; ``L`` (ns,) lengths. A jump counts when it
    exceeds ``rel`` times the local magnitude of that derivative plus its rounding floor
    ``64 eps |P|_local p!/(p-k)! 2^k / L_local^k`` (the error of a k-th difference of the
    control points), so tiny segments next to long ones are judged on their own scale.
    """
    p = P.shape[1] - 1
    m = left.shape[1]
    pmax = np.abs(P).max(axis=(1, 2))
    ploc = np.maximum(pmax[:-1], pmax[1:])
    lloc = np.minimum(L[:-1], L[1:])
    k = np.arange(m)
    fall = np.array([factorial(p) / factorial(p - j) * 2.0**j for j in k])
    floor = 64 * np.finfo(float).eps * ploc[:, None] * fall[None, :] / lloc[:, None] ** k[None, :]
    mag = np.maximum(np.abs(left).max(axis=2), np.abs(right).max(axis=2))
    diff = np.abs(left - right).max(axis=2)
    return diff > rel * mag + floor


def _end_derivatives(mesh: CableMesh, k: int):
    """``k``-th derivative at the end of each element and at the start of the next one, with
    a bound on their rounding error (``sum_i |N_i^(k) e_i|`` of both sums).

    Shape functions come from unit-length tables scaled per element,
    ``N_i^(k)(xi; L) = L^(k_i - k) N_i^(k)(xi; 1)`` with ``k_i`` the order of vector ``i``.
    """
    el = mesh.element
    nv = el.vectors_per_node
    c = mesh._coords
    # positions relative to the breakpoint, so that the rounding does not grow with the
    # distance from the origin (the derivatives k >= 1 are translation invariant)
    ref = c[:-1, nv][:, None, :]
    left = c[:-1].copy()
    right = c[1:].copy()
    left[:, [0, nv]] -= ref
    right[:, [0, nv]] -= ref
    ki = el.function_length_orders()
    scale = mesh.element_lengths[:, None] ** (ki[None, :] - k)
    end = (el.shape_functions([1.0], 1.0, k)[0] * scale[:-1])[:, :, None] * left
    start = (el.shape_functions([0.0], 1.0, k)[0] * scale[1:])[:, :, None] * right
    bound = np.abs(end).sum(axis=1) + np.abs(start).sum(axis=1)
    return end.sum(axis=1), start.sum(axis=1), bound


def _detected_continuity(mesh: CableMesh, rel: float) -> NDArray[np.int64]:
    """Continuity order at each interior breakpoint (between consecutive elements), detected
    from the jumps of the end derivatives.

    Derivative ``k`` counts as continuous where its jump is at most ``rel`` times its
    magnitude there (so tiny elements next to long ones are judged on their own scale) plus
    ``TOL.rounding_ulps`` times the rounding of the two evaluations, ``eps sum_i |N_i^(k)
    e_i|`` over both sums: the floor scales with the coordinates of the mesh, so a jump of a
    few ulps (a straight part whose ``r_xx`` is itself round-off) stays continuous, at any
    distance from the origin (positions are taken relative to the breakpoint).
    """
    p = mesh.order
    ne = mesh.n_elements
    if ne < 2:
        return np.zeros(0, dtype=np.int64)
    cont = np.full(ne - 1, p - 1, dtype=np.int64)
    done = np.zeros(ne - 1, dtype=bool)
    for k in range(p):
        left, right, bound = _end_derivatives(mesh, k)
        mag = np.maximum(np.abs(left), np.abs(right)).max(axis=1)
        tol = rel * mag + TOL.rounding_ulps * np.finfo(float).eps * bound.max(axis=1)
        jump = np.abs(left - right).max(axis=1) > tol
        cont[jump & ~done] = k - 1
        done |= jump
    return cont


def _continuity(mesh: CableMesh, rel: float) -> NDArray[np.int64]:
    """Continuity order at each interior breakpoint: the mesh's record
    (:attr:`CableMesh.continuity`) where the coordinates still honour it, else detected.

    A record is the builder's knowledge and is never raised by detection (round-off cannot
    make a node smoother or rougher than it was built); a breakpoint whose recorded
    derivatives jump by more than the detection tolerance (coordinates changed by
    :meth:`CableMesh.with_q` without keeping the smoothness, e.g. a deformed C1 mesh) falls
    back to the detected value, so the spline always equals the mesh.
    """
    rec = mesh.continuity
    if rec is None:
        return _detected_continuity(mesh, rel)
    det = _detected_continuity(mesh, rel)
    return np.where(det < rec, det, rec).astype(np.int64)


def knot_multiplicities(mesh: CableMesh, rel: float | None = None, reduce: bool = True) -> NDArray[np.int64]:
    """Multiplicity ``p - c`` (clamped to ``1..p``) of each interior breakpoint of the mesh.

    ``c`` is the continuity order at the breakpoint: the mesh's record
    (:attr:`CableMesh.continuity`, set by :func:`ancf.interpolate`, :func:`ancf.fit`,
    :func:`ancf.from_bspline`), or, for a mesh built from raw arrays, the one detected from
    derivative jumps with the tolerance ``rel`` relative to the mesh's scale of each
    derivative (see :func:`to_bspline`). With ``reduce=False`` the element's own continuity
    is assumed wherever it holds by construction (Cable3: 1, Cable5: 2) and only joints get
    more.

    Examples
    --------
    >>> import ancf
    >>> ancf.knot_multiplicities(ancf.CableMesh.straight(3.0, 3)).tolist()
    [1, 1]
    """
    check_mesh("mesh", mesh)
    rel = _check_rel(rel)
    if not isinstance(reduce, (bool, np.bool_)):
        raise BSplineError(f"reduce must be True or False, got {type(reduce).__name__} {_plain(reduce)!r}")
    p = mesh.order
    cont = _continuity(mesh, rel)
    if not reduce:
        cont = np.minimum(cont, mesh.element.continuity)
    return np.clip(p - cont, 1, p)


def _check_rel(rel) -> float:
    """The detection tolerance ``rel``: ``None`` (the default ``TOL.c2_rel``) or a finite
    number >= 0."""
    if rel is None:
        return TOL.c2_rel
    r = real_number("rel", rel, BSplineError)
    if r < 0:
        raise BSplineError(f"rel must be >= 0, got {r!r}")
    return r


# ------------------------------------------------------------------------ mesh -> spline
def to_bspline(mesh: CableMesh, rel: float | None = None, reduce: bool = True) -> BSpline:
    """The B-spline equal to the mesh, with knot multiplicities from its continuity.

    Parameters
    ----------
    mesh : CableMesh
        A cable mesh, or a :class:`ancf.BeamMesh` (then its centreline;
        :meth:`ancf.BeamMesh.to_bspline` gives the cross-section fields too).
    rel : float, optional
        Only where the continuity is not recorded (a mesh built from raw arrays; see
        :attr:`CableMesh.continuity`) or no longer holds: relative tolerance on derivative
        jumps (default ``TOL.c2_rel``). A derivative counts as continuous where its jump is
        at most ``rel`` times the largest value of that derivative at the mesh's breakpoints
        plus the rounding bound of its evaluation. On very fine meshes far from the origin a
        jump can be smaller than the rounding of the stored coordinates themselves; the node
        may then count as smoother, and the spline still equals the mesh to that rounding.
    reduce : bool
        ``False`` keeps the element's own multiplicity (Cable3: 2, Cable5: 3) even where the
        mesh happens to be smoother.

    Returns
    -------
    scipy.interpolate.BSpline
        Degree 3 (``Cable3``) or 5 (``Cable5``), clamped, ``c`` of shape (n_ctrl, 3), the same
        parameter as the mesh. The interior knot multiplicities are ``p - c`` with ``c`` the
        recorded continuity of each breakpoint (:func:`knot_multiplicities`), so a C2 cubic
        mesh has ``n_elements + 3`` control points plus one per C1 node and two per joint.

    Examples
    --------
    >>> import numpy as np
    >>> import ancf
    >>> x = np.linspace(0.0, 2.0, 5)
    >>> mesh = ancf.interpolate(x, np.c_[x, x**2, 0 * x], np.c_[1 + 0 * x, 2 * x, 0 * x], c2=True)
    >>> ancf.to_bspline(mesh).c.shape
    (7, 3)
    """
    from scipy.interpolate import BSpline, make_interp_spline

    if not isinstance(mesh, CableMesh):
        raise BSplineError(f"expected a CableMesh, got {type(mesh).__name__}")
    if mesh.element.section_vectors:  # a beam: its curve is the centreline
        mesh = mesh.centreline()
    check_size(f"a spline of a mesh of {mesh.n_nodes} nodes", 2 * mesh.n_nodes + 8, "max_nodes")
    p = mesh.order
    mult = knot_multiplicities(mesh, rel, reduce)
    xb = np.concatenate([mesh.element_starts, [mesh.x[-1]]])
    t = np.concatenate([[xb[0]] * (p + 1), np.repeat(xb[1:-1], mult), [xb[-1]] * (p + 1)])
    if np.all(mult == p):
        P = _element_bezier(mesh)
        c = np.concatenate([P[:1, 0], P[:, 1:].reshape(-1, 3)])
        return BSpline(t, c, p)
    # the mesh lies in the spline space of t: interpolation at the Greville abscissae
    # (Schoenberg-Whitney holds, banded collocation) reproduces it to rounding
    n = t.size - p - 1
    grev = np.lib.stride_tricks.sliding_window_view(t[1:-1], p)[:n].mean(axis=1)
    grev[0], grev[-1] = t[0], t[-1]
    ys = mesh.evaluate(grev)
    # the value at a joint is one point; interpolate relative to the first node so that the
    # rounding does not grow with the distance from the origin
    origin = mesh.r[0]
    c = make_interp_spline(grev, ys - origin, k=p, t=t).c + origin
    c[0] = mesh.r[0]
    c[-1] = mesh.r[-1]
    return BSpline(t, c, p)


# ------------------------------------------------------------------------ spline -> mesh
def _check_spline(spline) -> tuple[NDArray, NDArray, int]:
    from scipy.interpolate import BSpline
    if not isinstance(spline, BSpline):
        raise BSplineError(f"expected a scipy BSpline or RationalBSpline, got {type(spline).__name__}")
    t = real_array("knots", spline.t, BSplineError, finite=None)
    c = real_array("coefficients", spline.c, BSplineError, finite=None)
    k = integer("degree", spline.k, 1, 5, BSplineError)
    if t.ndim != 1:
        raise BSplineError(f"knots must be 1-D, got shape {t.shape}")
    check_size(f"a spline of {t.size} knots", t.size, "max_nodes")
    if c.ndim != 2 or c.shape[1] != 3:
        raise BSplineError(f"coefficients must have shape (n, 3), got {c.shape}")
    if getattr(spline, "extrapolate", True) == "periodic":
        raise BSplineError("periodic splines are not clamped; convert the curve on one period "
                           "as a clamped spline (extrapolate='periodic' given)")
    if getattr(spline, "axis", 0) != 0:
        raise BSplineError(f"spline axis must be 0, got {spline.axis}")
    n = t.size - k - 1
    if c.shape[0] < n:
        raise BSplineError(f"{c.shape[0]} coefficients for {n} basis functions")
    c = c[:n]
    if not np.isfinite(t).all():
        i = int(np.flatnonzero(~np.isfinite(t))[0])
        raise BSplineError(f"knot t[{i}] = {float(t[i])!r} is not finite (NaN or inf)")
    if not np.isfinite(c).all():
        i, j = (int(v) for v in np.argwhere(~np.isfinite(c))[0])
        raise BSplineError(f"coefficient c[{i}, {j}] = {float(c[i, j])!r} (control point {i}, "
                           f"component {'xyz'[j]}) is not finite (NaN or inf)")
    if (np.diff(t) < 0).any():
        i = int(np.flatnonzero(np.diff(t) < 0)[0])
        raise BSplineError(f"knots must be non-decreasing: t[{i + 1}] = {float(t[i + 1])!r} < "
                           f"t[{i}] = {float(t[i])!r}")
    # end knots repeated more than k + 1 times carry basis functions of zero width (scipy
    # evaluates them as zero on the domain): drop them with their coefficients
    lead = int(np.sum(t == t[0])) - (k + 1)
    trail = int(np.sum(t == t[-1])) - (k + 1)
    if t[0] != t[-1] and (lead > 0 or trail > 0):
        t = t[max(lead, 0) : t.size - max(trail, 0)]
        c = c[max(lead, 0) : c.shape[0] - max(trail, 0)]
    if not (np.all(t[: k + 1] == t[0]) and np.all(t[-k - 1 :] == t[-1])):
        raise BSplineError(
            f"knot vector is not clamped: the first and last {k + 1} knots must be equal, "
            f"got {t[: k + 1].tolist()} ... {t[-k - 1 :].tolist()}"
        )
    if t[-1] <= t[0]:
        raise BSplineError(f"empty parameter range [{t[0]}, {t[-1]}]")
    inner = t[k + 1 : -k - 1]
    vals, counts = np.unique(inner, return_counts=True)
    if (counts > k).any():
        raise BSplineError(
            f"interior knot {_plain(vals[counts > k][0])!r} has multiplicity {counts[counts > k][0]} > degree {k}: "
            "the curve is disconnected there"
        )
    return t, c, k


def bezier_segments(spline: BSpline) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Bezier form of a clamped spline: breakpoints (ns+1,) and control points (ns, k+1, 3)."""
    from ancf import _kernels

    t, c, k = _check_spline(spline)
    vals = np.unique(t[k + 1 : -k - 1])
    xb = np.concatenate([[t[0]], vals, [t[-1]]])
    ns = xb.size - 1
    P = np.zeros((ns, k + 1, 3))
    _kernels._bezier_decompose(np.ascontiguousarray(t), np.ascontiguousarray(c), k, ns, P)
    return xb, P


def _elevate(P: NDArray[np.float64], p: int) -> NDArray[np.float64]:
    """Degree elevation of Bezier segments (ns, k+1, 3) to degree ``p`` (exact)."""
    while P.shape[1] - 1 < p:
        k = P.shape[1] - 1
        Q = np.empty((P.shape[0], k + 2, 3))
        Q[:, 0] = P[:, 0]
        Q[:, -1] = P[:, -1]
        i = np.arange(1, k + 1)
        a = (i / (k + 1))[None, :, None]
        Q[:, 1:-1] = a * P[:, i - 1] + (1 - a) * P[:, i]
        P = Q
    return P


def from_bspline(spline, order: int | None = None, tol: float = 1e-10) -> CableMesh:
    """The ANCF cable mesh equal to a clamped B-spline.

    Parameters
    ----------
    spline : BSpline or RationalBSpline
        Clamped, degree 1..5, coefficients (n, 3).
    order : {3, 5}, optional
        Element order; default 3 for degree <= 3 and 5 for degree 4 or 5. A degree-``k``
        piece is raised to ``order`` exactly (degree elevation).
    tol : float
        Only for rational curves: relative position tolerance of the interpolating mesh.

    Returns
    -------
    CableMesh
        Nodes at the distinct knots. Where the spline is less smooth than the element's
        own continuity (e.g. a cubic knot of multiplicity 3, a quintic one of multiplicity
        >= 4), the node becomes a C0 joint (repeated parameter) carrying both sides. The
        continuity of the spline, ``C^(k - m)`` at a knot of multiplicity ``m``, is recorded
        (:attr:`CableMesh.continuity`; C1-only nodes of a cubic mesh in
        :attr:`CableMesh.c1_nodes`), so :func:`to_bspline` gives the same knots back.
    """
    from scipy.interpolate import BSpline

    if order is not None:
        order = option("order", order, (3, 5), BSplineError)
    tol = real_number("tol", tol, BSplineError)
    if tol <= 0:
        raise BSplineError(f"tol must be positive, got {tol!r}")
    if isinstance(spline, RationalBSpline):
        return _from_rational(spline, order, tol)
    t, c, k = _check_spline(spline)
    if order is None:  # the lowest-degree cable element that holds degree k exactly
        from ancf.elements import ELEMENTS

        order = min((e.degree for e in ELEMENTS if e.is_curve() and e.degree >= k), default=k)
    p = order
    try:
        el = cable_for_order(p)
    except ParameterError:
        raise BSplineError(f"order must be 3 or 5, got {_plain(order)!r}") from None
    if k > p:
        raise BSplineError(f"cannot represent degree {k} exactly with order-{p} elements")
    nvec = el.vectors_per_node
    xb, P = bezier_segments(BSpline(t, c, k))
    vals, counts = np.unique(t[k + 1 : -k - 1], return_counts=True)
    L = np.diff(xb)
    start, end = _bezier_derivs(_elevate(P, p), L, nvec)
    # continuity at a knot of multiplicity m is C^(k-m): the element's own (C^(nvec-1)) holds
    # where k - m >= nvec - 1, otherwise the node is a C0 joint carrying both sides
    smooth = k - counts >= el.continuity
    left, right = end[:-1], start[1:]
    # smooth nodes: values agree to rounding; take the side of the longer piece (derivatives
    # of a short piece carry more rounding, like 1/L^d)
    inner = np.where((L[:-1] >= L[1:])[:, None, None], left, right)
    pos = 0.5 * (left[:, 0] + right[:, 0])
    left = left.copy()
    right = right.copy()
    left[:, 0] = right[:, 0] = pos
    reps = np.where(smooth, 1, 2)
    node_x = np.concatenate([[xb[0]], np.repeat(vals, reps), [xb[-1]]])
    pair = np.stack([left, right], axis=1)  # (nb, 2, nvec, 3)
    pair[smooth, 0] = inner[smooth]
    inner_nodes = pair.reshape(-1, nvec, 3)[
        np.flatnonzero(np.repeat(np.ones(smooth.size, bool), 2) & np.tile([True, False], smooth.size)
                       | np.repeat(~smooth, 2) & np.tile([False, True], smooth.size))
    ]
    V = np.concatenate([start[:1], inner_nodes, end[-1:]])
    # the record: C^(k - m) at a knot of multiplicity m (as smooth as a knot can be: p - 1)
    cont = np.minimum(k - counts, p - 1).astype(np.int64)
    node_after = np.cumsum(np.concatenate([[1], reps[:-1]])) + (reps - 1)  # node index per knot
    c1 = node_after[smooth & (cont == 1)]
    return CableMesh(node_x, *(V[:, j] for j in range(nvec)),
                     continuity=cont, c1_nodes=c1)


def _from_rational(curve: RationalBSpline, order, tol):
    from ancf.geometry import fit

    t, _, k = _check_spline(curve.spline)
    p = 5 if order is None else order
    vals, counts = np.unique(t[k + 1 : -k - 1], return_counts=True)
    xb = np.concatenate([[t[0]], vals, [t[-1]]])
    kinks = vals[counts >= k]
    size = float(np.ptp(curve.points, axis=0).max()) or 1.0
    for _ in range(12):
        check_size("rational curve refinement (tol)", 2 * (xb.size + kinks.size), "max_nodes", tol)
        x = np.sort(np.concatenate([xb, kinks]))
        mesh = fit(curve, x, order=p)
        xs = np.linspace(xb[0], xb[-1], 16 * mesh.n_elements + 1)
        err = float(np.linalg.norm(mesh.evaluate(xs) - curve(xs), axis=1).max())
        if err <= tol * size:
            return mesh
        xb = np.sort(np.concatenate([xb, 0.5 * (xb[1:] + xb[:-1])]))
    raise BSplineError(f"rational curve not reached to tol {tol} (error {err / size:.3g})")


# ------------------------------------------------------------------------ C2 constraints
def _chains(mesh: CableMesh) -> list[tuple[int, int]]:
    """Node index ranges ``[a, b)`` of joint-free chains."""
    j = mesh.joints
    bounds = np.concatenate([[0], j + 1, [mesh.n_nodes]])
    return [(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:])]


def _c2_centreline(element) -> bool:
    """Whether C2 is imposed on the element's centreline by linear constraints (q = B d): a
    cubic Hermite centreline ``r``, ``r_x`` whose own continuity is C1 (``Cable3``; the
    centreline of ``Beam3243``, whose cross-section vectors follow as further nodal vectors)."""
    return bool(element.c2_reducible or (
        element.section_vectors and element.degree == 3 and element.continuity == 1
        and tuple(element.vector_names[:2]) == ("r", "r_x")))


def c2_constraints(mesh: CableMesh, c1_at: ArrayLike | None = None) -> sps.csr_matrix:
    """Linear constraints ``C q = 0`` that make a cubic mesh C2 at every interior node.

    Rows: per interior node (not a joint) the three components of
    ``r_xx(end of element e) - r_xx(start of element e + 1)``; per joint the three
    components of ``r_i - r_{i+1}`` (the two nodes of a joint share their position, slopes
    stay free: C0). The mesh's recorded C1 nodes (:attr:`CableMesh.c1_nodes`) and the nodes
    at the parameters ``c1_at`` (where the modelled curve is only C1) get no row. For ``Cable5`` meshes only the joint rows remain (C2 by construction).
    For a :class:`ancf.BeamMesh` the rows are those of its centreline (the same ``r_xx``
    jumps, over the ``r``, ``r_x`` dofs of its 12-dof nodes); the cross-section vectors get no
    row (they are linear in each element: C0, see :func:`c2_basis`).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (n_constraints, n_dofs)

    Examples
    --------
    >>> import ancf
    >>> ancf.c2_constraints(ancf.BeamMesh.straight(3.0, 3)).shape  # 2 interior nodes x 3
    (6, 48)
    """
    check_mesh("mesh", mesh)
    nd = mesh.n_dofs
    k = mesh.dofs_per_node
    rows, cols, vals = [], [], []
    nrow = 0
    el = mesh.element
    if _c2_centreline(el):
        dofs = mesh.element_dofs
        lens = mesh.element_lengths
        en = mesh.element_nodes
        inner = np.flatnonzero(en[:-1, 1] == en[1:, 0])  # element e ends where e+1 starts
        skip = np.union1d(mesh.c1_nodes, _c1_nodes(mesh.x, c1_at))
        inner = inner[~np.isin(en[inner, 1], skip)]
        for e in inner:  # per interior node: 24 entries (element loop is in setup, not hot)
            bl = el.shape_functions([1.0], lens[e], 2)[0]
            br = el.shape_functions([0.0], lens[e + 1], 2)[0]
            nf = el.n_functions()
            for c in range(3):
                rows += [nrow + c] * (2 * nf)
                cols += list(dofs[e, c::3][:nf]) + list(dofs[e + 1, c::3][:nf])
                vals += list(bl) + list(-br)
            nrow += 3
    for i in mesh.joints:
        for c in range(3):
            rows += [nrow + c, nrow + c]
            cols += [i * k + c, (i + 1) * k + c]
            vals += [1.0, -1.0]
        nrow += 3
    return sps.csr_matrix((vals, (rows, cols)), shape=(nrow, nd))


def _spline_node_maps(x: NDArray[np.float64], double=()):
    """Matrices mapping cubic B-spline control points (simple knots at ``x``, double knots at
    the interior node indices ``double``) to the values and first derivatives at ``x``."""
    from scipy.interpolate import BSpline

    mult = np.ones(x.size - 2, dtype=np.int64)
    mult[np.asarray(double, dtype=np.int64) - 1] = 2
    t = np.concatenate([[x[0]] * 4, np.repeat(x[1:-1], mult), [x[-1]] * 4])
    n = t.size - 4
    V = BSpline.design_matrix(x, t, 3).tocsr()
    # derivative: degree-2 spline on t[1:-1] with coefficients 3 (d_{j+1} - d_j) / (t_{j+4} - t_{j+1})
    D2 = BSpline.design_matrix(x, t[1:-1], 2).tocsr()  # n - 1 quadratic functions
    j = np.arange(n - 1)
    w = 3.0 / (t[j + 4] - t[j + 1])
    W = sps.csr_matrix(
        (np.concatenate([-w, w]), (np.concatenate([j, j]), np.concatenate([j, j + 1]))),
        shape=(n - 1, n),
    )
    return V, (D2 @ W).tocsr(), t


def c2_basis(mesh: CableMesh, c1_at: ArrayLike | None = None) -> sps.csr_matrix:
    """Basis ``B`` of the C2 subspace: ``q = B d`` satisfies :func:`c2_constraints`.

    For ``Cable3`` the free coordinates ``d`` are the control points of the C2 cubic B-spline
    of each joint-free chain (simple knots at the nodes, the "B-spline element" of Lan &
    Shabana), point-major ``[d0x, d0y, d0z, d1x, ...]``; at a joint the end control point of
    one chain and the start control point of the next are one shared point (C0). A mesh of
    ``n`` elements without joints has ``3 (n + 3)`` free coordinates. At the node parameters
    ``c1_at`` the knot is double (C1 there, 3 more coordinates each). For ``Cable5`` the basis
    only merges the positions of joint nodes.

    For a :class:`ancf.BeamMesh` the centreline ``r``, ``r_x`` is the C2 cubic B-spline as
    above and the cross-section vectors ``r_y``, ``r_z`` keep their nodal values as free
    coordinates (6 per node; the columns are ordered along the beam so that the reduced
    tangent stays banded). They are linear in each element, so C0 is all they can have at a
    node without being one straight field over the whole chain (``docs/beam.md``).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (n_dofs, n_free)
    """
    check_mesh("mesh", mesh)
    k = mesh.dofs_per_node
    if not _c2_centreline(mesh.element):
        keep = np.ones(mesh.n_dofs, dtype=bool)
        rows = np.arange(mesh.n_dofs)
        for i in mesh.joints:  # position of node i+1 := position of node i
            keep[(i + 1) * k : (i + 1) * k + 3] = False
        cols = np.cumsum(keep) - 1
        for i in mesh.joints:
            cols[(i + 1) * k : (i + 1) * k + 3] = cols[i * k : i * k + 3]
        return sps.csr_matrix((np.ones(mesh.n_dofs), (rows, cols)), shape=(mesh.n_dofs, int(keep.sum())))
    offset = 0
    row_idx, col_idx, vals = [], [], []
    keys = []  # a node position per control point, to order the columns along the mesh
    c1 = np.union1d(mesh.c1_nodes, _c1_nodes(mesh.x, c1_at))
    for a, b in _chains(mesh):
        dbl = c1[(c1 > a) & (c1 < b - 1)] - a
        V, D, t = _spline_node_maps(mesh.x[a:b], dbl)
        nc = V.shape[1]
        for vec, M in ((0, V), (1, D)):
            M = M.tocoo()
            for c in range(3):
                row_idx.append((a + M.row) * k + 3 * vec + c)
                col_idx.append((offset + M.col) * 3 + c)
                vals.append(M.data)
        # Greville abscissa of each control point, as a fractional node index
        grev = np.lib.stride_tricks.sliding_window_view(t[1:-1], 3)[:nc].mean(axis=1)
        pos = a + np.interp(grev, mesh.x[a:b], np.arange(b - a, dtype=float))
        keys.append(pos if not keys else pos[1:])
        offset += nc - 1  # last control point shared with the next chain
    n_cp = offset + 1
    n_free = 3 * n_cp
    key = np.repeat(np.concatenate(keys), 3)
    sec = mesh.element.section_vectors
    if sec:  # cross-section vectors of a beam: their own coordinates (C0, linear per element)
        first = 3 * mesh.element.vector_index(sec[0])
        nodes = np.arange(mesh.n_nodes)
        sdofs = (nodes[:, None] * k + first + np.arange(3 * len(sec))[None, :]).ravel()
        row_idx.append(sdofs)
        col_idx.append(n_free + np.arange(sdofs.size))
        vals.append(np.ones(sdofs.size))
        key = np.concatenate([key, np.repeat(nodes.astype(float), 3 * len(sec))])
        n_free += sdofs.size
        # columns ordered along the mesh, so that T^T K T stays banded
        perm = np.empty(n_free, dtype=np.int64)
        perm[np.argsort(key, kind="stable")] = np.arange(n_free)
    else:  # a cable: the control points in order
        perm = np.arange(n_free)
    B = sps.csr_matrix(
        (np.concatenate(vals), (np.concatenate(row_idx), perm[np.concatenate(col_idx)])),
        shape=(mesh.n_dofs, n_free),
    )
    B.sum_duplicates()
    B.eliminate_zeros()
    return B
