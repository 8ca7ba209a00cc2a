"""Differential geometry of ANCF meshes and interpolation of parametric curves.

All functions are vectorised over parameters. Curvature and torsion follow the Frenet-Serret
formulas for a regular curve with any parameter:

.. math::

    \\kappa = \\frac{|r' \\times r''|}{|r'|^3}, \\qquad
    \\tau = \\frac{(r' \\times r'') \\cdot r'''}{|r' \\times r''|^2} .

:func:`fit` builds a mesh from any curve ``curve(x, nu)``; with ``c2=True`` a cubic mesh is made
curvature-continuous by solving for the nodal slopes (linear conditions on ``r_xx`` at the
interior nodes) without raising the order (Lan & Shabana 2010, Nonlinear Dyn. 61:193).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from ancf import _kernels
from ancf._config import TOL
from ancf.errors import AncfError, MeshError, ParameterError
from ancf.errors import plain as _plain
from ancf._validate import check_mesh, check_size, integer, real_array
from ancf.mesh import CableMesh, _real_array

__all__ = ["curvature", "torsion", "frenet", "arc_length", "closest_point", "fit"]

_GL = {n: np.polynomial.legendre.leggauss(n) for n in (10, 20)}


def curvature(mesh: CableMesh, x: ArrayLike) -> NDArray[np.float64]:
    """Curvature ``kappa(x) = |r' x r''| / |r'|^3`` of the mesh curve, shape of ``x``."""
    check_mesh("mesh", mesh)
    x = _real_array("x", x)
    d1 = mesh.evaluate(x, 1)
    d2 = mesh.evaluate(x, 2)
    sp = np.linalg.norm(d1, axis=-1)
    _check_regular(sp, x)
    return np.linalg.norm(np.cross(d1, d2), axis=-1) / sp**3


def _check_regular(speed, x):
    bad = speed <= 0
    if np.any(bad):
        xa = np.broadcast_to(np.asarray(x, dtype=float), np.shape(speed))
        raise MeshError(f"the curve is singular (r' = 0) at x = {_plain(xa[bad].ravel()[0])!r}")


def torsion(mesh: CableMesh, x: ArrayLike) -> NDArray[np.float64]:
    """Torsion ``tau(x)``; zero where the curvature vanishes (straight parts, by convention)."""
    check_mesh("mesh", mesh)
    x = _real_array("x", x)
    d1 = mesh.evaluate(x, 1)
    d2 = mesh.evaluate(x, 2)
    d3 = mesh.evaluate(x, 3)
    sp = np.linalg.norm(d1, axis=-1)
    _check_regular(sp, x)
    c = np.cross(d1, d2)
    c2 = np.einsum("...i,...i->...", c, c)
    num = np.einsum("...i,...i->...", c, d3)
    span = float(mesh.x[-1] - mesh.x[0])
    small = np.sqrt(c2) / sp**3 * span <= 1e-12  # curvature negligible on the mesh scale
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(small, 0.0, num / np.where(small, 1.0, c2))
    return tau


def frenet(mesh: CableMesh, x: ArrayLike) -> NDArray[np.float64]:
    """Frenet frames ``(..., 3, 3)``, columns tangent ``t``, normal ``n``, binormal ``b``.

    Raises
    ------
    MeshError
        Where the curvature vanishes (the normal is undefined), naming the parameter.
    """
    check_mesh("mesh", mesh)
    x = _real_array("x", x)
    d1 = mesh.evaluate(x, 1)
    d2 = mesh.evaluate(x, 2)
    sp = np.linalg.norm(d1, axis=-1)
    _check_regular(sp, x)
    t = d1 / sp[..., None]
    b = np.cross(d1, d2)
    nb = np.linalg.norm(b, axis=-1)
    bad = nb <= 1e-12 * sp * np.linalg.norm(d2, axis=-1).max(initial=0.0) + 1e-300
    if np.any(bad):
        xa = np.broadcast_to(np.asarray(x, dtype=float), sp.shape)
        raise MeshError(
            f"the Frenet frame is undefined where the curvature vanishes, e.g. x = {_plain(xa[bad].ravel()[0])!r}"
        )
    b = b / nb[..., None]
    n = np.cross(b, t)
    return np.stack([t, n, b], axis=-1)


def _integrate_speed(mesh: CableMesh, elem, lo, hi) -> NDArray[np.float64]:
    """Adaptive Gauss-Legendre integral of ``|r'|`` over local intervals ``[lo, hi]`` of elements."""
    elem = np.asarray(elem, dtype=np.int64)
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    result = np.zeros(elem.size)
    owner = np.arange(elem.size)
    lens = mesh.element_lengths
    for _ in range(40):
        if owner.size == 0:
            break
        vals = {}
        for n, (g, w) in _GL.items():
            half = 0.5 * (hi - lo)
            xi = 0.5 * (hi + lo)[:, None] + half[:, None] * g[None, :]
            e = np.broadcast_to(elem[:, None], xi.shape)
            sp = np.linalg.norm(mesh.evaluate_element(e, xi, 1), axis=-1)
            vals[n] = (sp * w).sum(axis=1) * half * lens[elem]
        coarse, fine = vals[10], vals[20]
        ok = np.abs(fine - coarse) <= TOL.arc_length_rel * np.abs(fine) + 1e-300
        np.add.at(result, owner[ok], fine[ok])
        keep = ~ok
        mid = 0.5 * (lo[keep] + hi[keep])
        elem = np.concatenate([elem[keep], elem[keep]])
        owner = np.concatenate([owner[keep], owner[keep]])
        lo, hi = np.concatenate([lo[keep], mid]), np.concatenate([mid, hi[keep]])
    else:
        raise AncfError("arc-length quadrature did not converge (singular curve?)")
    return result


def arc_length(mesh: CableMesh, x: ArrayLike) -> NDArray[np.float64]:
    """Arc length from the first node to ``x`` (adaptive Gauss-Legendre, rtol 1e-12)."""
    check_mesh("mesh", mesh)
    xa = _real_array("x", x)
    flat = xa.ravel()
    if flat.size:
        mesh.evaluate(flat)  # validates type, size and range
    ne = mesh.n_elements
    per_elem = _integrate_speed(mesh, np.arange(ne), np.zeros(ne), np.ones(ne))
    cum = np.concatenate([[0.0], np.cumsum(per_elem)])
    e = np.clip(np.searchsorted(mesh.element_starts, flat, side="right") - 1, 0, ne - 1)
    xi = np.clip((flat - mesh.element_starts[e]) / mesh.element_lengths[e], 0.0, 1.0)
    part = _integrate_speed(mesh, e, np.zeros_like(xi), xi) if flat.size else np.zeros(0)
    return (cum[e] + part).reshape(xa.shape)


def closest_point(
    mesh: CableMesh, points: ArrayLike, samples_per_element: int = 8, candidates: int = 4
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Closest point on the mesh curve to each of ``points`` (global minimum).

    1. A k-d tree over ``samples_per_element + 1`` samples per element (ends included) gives
       ``candidates`` starting points per point; Newton iterations on
       ``(r(x) - p) . r'(x) = 0``, clipped to each element, refine them.
    2. Every element whose Bezier control points (the element lies in their convex hull)
       come closer than the best distance found is then searched: 17 samples, Newton from
       each discrete local minimum. So the result is the global minimum, joints (kinks) and
       the mesh ends included, not a local one.

    Parameters
    ----------
    points : (m, 3) or (3,) float

    Returns
    -------
    x : (m,) float
        Parameters of the closest points.
    distance : (m,) float
    """
    from ancf.bspline import _element_bezier

    check_mesh("mesh", mesh)
    samples_per_element = integer("samples_per_element", samples_per_element, 1, None)
    candidates = integer("candidates", candidates, 1, None)
    p = _real_array("points", points)
    check_size("points", p.size // 3 if p.ndim else 1, "max_points", p.shape)
    check_size("samples_per_element", mesh.n_elements * (samples_per_element + 1), "max_points",
               samples_per_element)
    check_size("candidates", (p.size // 3 + 1) * candidates, "max_points", candidates)
    single = p.ndim == 1
    p = np.atleast_2d(p)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ParameterError(f"points must have shape (m, 3), got {np.shape(points)}")
    if not np.isfinite(p).all():
        i = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
        raise ParameterError(f"points contain NaN or inf: point {i} is {p[i].tolist()}")
    pts = np.ascontiguousarray(p)
    m = pts.shape[0]
    ne = mesh.n_elements
    lens, coords, deg = mesh.element_lengths, mesh._coords, mesh.element.kernel

    def newton(pidx, elem, xi0):
        xo = np.empty(elem.size)
        do = np.empty(elem.size)
        _kernels._closest_newton(lens, coords, deg, pts, pidx, elem, np.ascontiguousarray(xi0),
                                 TOL.closest_point_abs, 60, xo, do)
        return xo, do

    best_d = np.full(m, np.inf)
    best_e = np.zeros(m, dtype=np.int64)
    best_xi = np.zeros(m)

    def keep(pidx, elem, xo, do):
        order = np.lexsort((do, pidx))  # per point, smallest distance first
        pidx, elem, xo, do = pidx[order], elem[order], xo[order], do[order]
        first = np.ones(pidx.size, dtype=bool)
        first[1:] = pidx[1:] != pidx[:-1]
        pidx, elem, xo, do = pidx[first], elem[first], xo[first], do[first]
        better = do < best_d[pidx]
        best_d[pidx[better]] = do[better]
        best_e[pidx[better]] = elem[better]
        best_xi[pidx[better]] = xo[better]

    # 1. starting points from the nearest samples
    s = max(int(samples_per_element), 1)
    xi_s = np.linspace(0.0, 1.0, s + 1)
    es = np.repeat(np.arange(ne), s + 1)
    xs = np.tile(xi_s, ne)
    tree = cKDTree(mesh.evaluate_element(es, xs))
    k = min(int(candidates), es.size)
    _, idx = tree.query(pts, k=k)
    idx = idx.reshape(m, k)
    pidx = np.repeat(np.arange(m), k)
    keep(pidx, es[idx.ravel()], *newton(pidx, es[idx.ravel()], xs[idx.ravel()]))
    # 2. every element that may hold a closer point (Bezier convex-hull bound)
    P = _element_bezier(mesh)
    centre = P.mean(axis=1)
    radius = np.linalg.norm(P - centre[:, None, :], axis=2).max(axis=1)
    ctree = cKDTree(centre)
    lists = ctree.query_ball_point(pts, best_d + radius.max())
    counts = np.fromiter((len(v) for v in lists), dtype=np.int64, count=m)
    if counts.sum():
        pidx = np.repeat(np.arange(m), counts)
        elem = np.fromiter((e for v in lists for e in v), dtype=np.int64, count=int(counts.sum()))
        lower = np.linalg.norm(pts[pidx] - centre[elem], axis=1) - radius[elem]
        near = lower < best_d[pidx] * (1 + 1e-12) + 1e-300
        pidx, elem = pidx[near], elem[near]
        if pidx.size:
            g = np.linspace(0.0, 1.0, 17)
            d = np.linalg.norm(
                mesh.evaluate_element(np.repeat(elem, g.size), np.tile(g, elem.size)).reshape(-1, g.size, 3)
                - pts[pidx][:, None, :], axis=2)
            lo = np.ones(d.shape, dtype=bool)
            lo[:, 1:] &= d[:, 1:] <= d[:, :-1]
            lo[:, :-1] &= d[:, :-1] <= d[:, 1:]
            r, c = np.nonzero(lo)
            keep(pidx[r], elem[r], *newton(pidx[r], elem[r], g[c]))
    x = mesh.element_starts[best_e] + best_xi * lens[best_e]
    x = np.minimum(x, mesh.x[-1])
    if single:
        return x[0], best_d[0]
    return x, best_d


# ---------------------------------------------------------------------------- fitting
def _eval_curve(curve, x, nu):
    v = real_array(f"curve(x, {nu})", curve(x, nu), ParameterError, finite=None)
    if v.shape != (x.size, 3):
        raise ParameterError(f"curve(x, {nu}) must return shape ({x.size}, 3), got {v.shape}")
    if not np.isfinite(v).all():
        raise ParameterError(f"curve(x, {nu}) returned NaN or inf at x = {_plain(x[~np.isfinite(v).all(axis=1)][0])!r}")
    return v


def _one_sided(curve, x, nu, side, h):
    """``nu``-th derivative limit from one side (-1 left, +1 right) by a Taylor expansion from
    ``x + side * delta`` using derivatives ``nu .. nu + 3`` (exact for polynomial pieces)."""
    delta = 1e-7 * h
    xs = x + side * delta
    total = np.zeros((x.size, 3))
    fact = 1.0
    for k in range(4):
        try:
            d = _eval_curve(curve, xs, nu + k)
        except AncfError:
            raise
        except Exception:  # the callable has no derivative of that order: truncate
            break
        total += d * (-side * delta[:, None]) ** k / fact
        fact *= k + 1
    return total


def fit(
    curve: Callable[[NDArray[np.float64], int], ArrayLike],
    x_nodes: ArrayLike,
    order: int = 3,
    c2: bool = False,
    c1_at: ArrayLike | None = None,
) -> CableMesh:
    """Interpolate a parametric curve by an ANCF cable mesh: sample, then :func:`ancf.interpolate`.

    Parameters
    ----------
    curve : callable
        ``curve(x, nu)`` returns the ``nu``-th derivative at the parameters ``x`` (m,) with
        shape (m, 3): scipy's ``BSpline.__call__(x, nu)`` protocol (hence ``nu`` here, where
        the package's own methods say ``der``), so a 3-D ``scipy.interpolate.BSpline`` is such
        a callable.
    x_nodes : (n,) float
        Node parameters, non-decreasing; a repeated value makes a C0 joint whose two nodes
        take the one-sided derivatives of the curve (Taylor expansion from a point at
        ``1e-7`` of the adjacent element length, exact on polynomial pieces).
    order : {3, 5}
        3: ``Cable3`` with nodal ``r`` and ``r_x`` of the curve (C1 mesh). 5: ``Cable5`` with
        ``r``, ``r_x`` and ``r_xx`` (C2 by construction).
    c2 : bool
        With ``order=3``: nodal ``r`` from the curve, nodal slopes solved so that ``r_xx`` is
        continuous at every interior node (not at joints), end slopes of each joint-free chain
        from the curve. This is curvature continuity without raising the order or adding
        coordinates: the mesh equals the clamped cubic spline interpolant of the nodes.
    c1_at : (k,) float, optional
        Parameters where the curve itself is only C1 (its curvature jumps, e.g. a line
        meeting an arc): recorded on the mesh (:attr:`CableMesh.c1_nodes`); with ``c2=True``
        no curvature condition is imposed there and the nodal slope is the curve's, so the
        mesh is never smoother than the curve. See :func:`ancf.interpolate`.

    Returns
    -------
    CableMesh
        With its continuity record (:attr:`CableMesh.continuity`).

    Examples
    --------
    >>> import numpy as np
    >>> import ancf
    >>> helix = lambda x, nu: np.stack([np.cos(x + nu * np.pi / 2), np.sin(x + nu * np.pi / 2),
    ...                                 (nu == 0) * x + (nu == 1) * np.ones_like(x)], -1)
    >>> mesh = ancf.fit(helix, np.linspace(0.0, 6.0, 13), c2=True)
    >>> mesh.n_elements, int(mesh.continuity.min())
    (12, 2)
    """
    from ancf._interpolate import _node_params, interpolate

    if not callable(curve):
        raise ParameterError(f"curve must be a callable curve(x, nu), got {type(curve).__name__}")
    if not isinstance(c2, (bool, np.bool_)):
        raise ParameterError(f"c2 must be True or False, got {type(c2).__name__} {_plain(c2)!r}")
    x = _node_params(x_nodes)
    from ancf.elements import cable_for_order

    el = cable_for_order(order)  # ParameterError for anything but 3 or 5
    if c2 and not el.c2_reducible:
        raise ParameterError(f"c2=True applies to order=3 only (order={el.degree} is C{el.continuity} by construction)")
    nvec = el.vectors_per_node
    vals = [_eval_curve(curve, x, nu) for nu in range(nvec)]
    joint = np.flatnonzero(np.diff(x) == 0)
    if joint.size:
        dx = np.diff(x)
        pos = dx[dx > 0]
        h = np.full(joint.size, pos.min() if pos.size else 1.0)
        left, right = joint, joint + 1
        hl = np.where(left > 0, x[left] - x[np.maximum(left - 1, 0)], h)
        hr = np.where(right < x.size - 1, x[np.minimum(right + 1, x.size - 1)] - x[right], h)
        for nu in range(nvec):
            vals[nu][left] = _one_sided(curve, x[left], nu, -1, np.where(hl > 0, hl, h))
            vals[nu][right] = _one_sided(curve, x[right], nu, +1, np.where(hr > 0, hr, h))
        # the position is continuous at a joint: take one value for both nodes
        vals[0][right] = vals[0][left]
    return interpolate(x, vals[0], vals[1], vals[2] if nvec == 3 else None, c2=c2, c1_at=c1_at)
