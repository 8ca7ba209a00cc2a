"""Nodal interpolation: an ANCF cable mesh from nodal values, with its continuity record.

:func:`interpolate` is the one place where nodal values become a mesh (:func:`ancf.fit`
samples a curve and calls it; rail and rotation-field code call it with their own samples).
With ``c2=True`` the interior slopes of a cubic mesh are solved so that ``r_xx`` is continuous
(the clamped cubic spline interpolant of the nodes, de Boor, *A Practical Guide to Splines*,
2001, ch. IV; the C2 cubic ANCF cable of Lan & Shabana 2010, Nonlinear Dyn. 61:193).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ancf._config import TOL
from ancf.errors import MeshError, ParameterError
from ancf._validate import check_size
from ancf.mesh import CableMesh, _real_array

__all__ = ["interpolate"]


def _node_params(x_nodes) -> NDArray[np.float64]:
    x = _real_array("x", x_nodes)
    if x.ndim != 1 or x.size < 2:
        raise MeshError(f"x must be 1-D with at least 2 node parameters, got shape {x.shape}")
    check_size("x", x.size, "max_nodes")
    if not np.isfinite(x).all():
        i = int(np.flatnonzero(~np.isfinite(x))[0])
        raise MeshError(f"node parameter x[{i}] = {float(x[i])} is not finite")
    dx = np.diff(x)
    if (dx < 0).any():
        i = int(np.argmax(dx < 0))
        raise MeshError(f"node parameters must be non-decreasing: {float(x[i + 1])} follows {float(x[i])}")
    return x


def _c1_marks(x: NDArray[np.float64], c1_at) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Node indices of the ``c1_at`` parameters: (interior non-joint nodes, joints ``i``)."""
    if c1_at is None:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    v = _real_array("c1_at", c1_at).ravel()
    nodes, joints = [], []
    for val in v.tolist():
        hit = np.flatnonzero(x == val)
        if hit.size == 1 and 0 < hit[0] < x.size - 1:
            nodes.append(int(hit[0]))
        elif hit.size == 2:
            joints.append(int(hit[0]))
        else:
            raise MeshError(
                f"c1_at value {val} is not the parameter of an interior node or joint "
                "(the mesh ends need no C1 mark)"
            )
    return np.unique(np.array(nodes, dtype=np.int64)), np.unique(np.array(joints, dtype=np.int64))


def interpolate(
    x: ArrayLike,
    r: ArrayLike,
    r_x: ArrayLike,
    r_xx: ArrayLike | None = None,
    c2: bool = False,
    c1_at: ArrayLike | None = None,
) -> CableMesh:
    """An ANCF cable mesh through nodal values, recording the continuity it knows.

    Parameters
    ----------
    x : (n,) float
        Node parameters, non-decreasing; a value given twice is a C0 joint whose two nodes
        carry the one-sided values (their positions must agree).
    r, r_x : (n, 3) float
        Nodal positions and slopes ``dr/dx``.
    r_xx : (n, 3) float, optional
        Nodal second derivatives: a quintic ``Cable5`` mesh (C2 at every node that is not a
        joint). Without it a cubic ``Cable3`` mesh.
    c2 : bool
        Cubic only: keep ``r`` and the slopes at the ends of every chain (the mesh ends,
        joints and ``c1_at`` nodes bound the chains) and solve the interior slopes so that
        ``r_xx`` is continuous there: the clamped cubic spline interpolant of the nodes of each
        chain. It is computed relative to the chain's first node and parameter, so positions
        far from the origin (railway coordinates of 1e5 m) lose no digits to the slopes.
    c1_at : (k,) float, optional
        Parameters where the interpolated curve is only C1 (its curvature jumps):

        - an interior node (cubic only; a quintic node is C2 by construction): recorded in
          :attr:`CableMesh.c1_nodes`; with ``c2=True`` its slope is the given one and no
          curvature condition is imposed, so the mesh is never smoother than the curve;
        - a joint: the curve is C1 there (equal slopes, e.g. a quintic rail at a curvature
          jump): the two slopes must agree to ``TOL.c1_rel`` of their size and are recorded as
          continuous (:attr:`CableMesh.continuity` 1).

    Returns
    -------
    CableMesh
        With :attr:`~CableMesh.continuity` recorded: 0 at a joint (1 at a ``c1_at`` joint),
        1 at ``c1_at`` nodes, and elsewhere 2 for ``c2=True`` or ``Cable5``, 1 for a plain
        cubic (``Cable3``'s own C1: its ``r_xx`` jumps in general).

    Raises
    ------
    MeshError
        Bad shapes, non-finite values, decreasing parameters, two different positions at a
        joint, a ``c1_at`` value that is not a node.
    ParameterError
        ``c2=True`` with ``r_xx`` given.

    Examples
    --------
    >>> import numpy as np
    >>> import ancf
    >>> x = np.linspace(0.0, np.pi, 5)
    >>> r = np.c_[np.cos(x), np.sin(x), 0 * x]
    >>> r_x = np.c_[-np.sin(x), np.cos(x), 0 * x]
    >>> mesh = ancf.interpolate(x, r, r_x, c2=True)
    >>> mesh.continuity.tolist()
    [2, 2, 2]
    >>> bool(abs(mesh.evaluate(np.pi / 2)[1] - 1.0) < 1e-14)
    True
    """
    if not isinstance(c2, (bool, np.bool_)):
        raise ParameterError(f"c2 must be True or False, got {type(c2).__name__} {c2!r}")
    xv = _node_params(x)
    n = xv.size
    quintic = r_xx is not None
    if c2 and quintic:
        raise ParameterError("c2=True applies to cubic meshes only (a quintic mesh with r_xx is C2 by construction)")
    vecs = [_real_array(name, v) for name, v in (("r", r), ("r_x", r_x))]
    if quintic:
        vecs.append(_real_array("r_xx", r_xx))
    for name, v in zip(("r", "r_x", "r_xx"), vecs):
        if v.shape != (n, 3):
            raise MeshError(f"{name} must have shape ({n}, 3), got {v.shape}")
        bad = ~np.isfinite(v)
        if bad.any():
            i = int(np.argwhere(bad)[0, 0])
            raise MeshError(f"{name} of node {i} is not finite: {v[i].tolist()}")
    vecs = [v.copy() for v in vecs]
    joint = np.flatnonzero(np.diff(xv) == 0)
    c1, c1_joint = _c1_marks(xv, c1_at)
    if quintic and c1.size:
        raise MeshError(
            f"c1_at {xv[c1].tolist()}: a quintic node is C2 by construction; repeat the "
            "parameter (a joint) where the curve is only C1 and mark the joint with c1_at"
        )
    for i in c1_joint.tolist():  # a C1 joint: one slope on both sides
        a, b = vecs[1][i], vecs[1][i + 1]
        size = max(float(np.linalg.norm(a)), float(np.linalg.norm(b)))
        gap = float(np.linalg.norm(a - b))
        if gap > TOL.c1_rel * size:
            raise MeshError(
                f"c1_at joint x = {float(xv[i])}: the slopes {a.tolist()} and {b.tolist()} "
                f"differ by {gap:.3g} (more than {TOL.c1_rel:g} of their size): not C1"
            )
        vecs[1][i] = vecs[1][i + 1] = 0.5 * (a + b)
    if c2:
        bounds = np.unique(np.concatenate([[0], joint + 1, c1, [n]]))
        for a, b in zip(bounds[:-1], bounds[1:]):
            b_end = b + 1 if b in c1 else b  # a C1 node ends one chain and starts the next
            if b_end - a < 3:
                continue
            xc = xv[a:b_end]
            # relative to the first node and its parameter: the slopes then carry no rounding
            # from large coordinates (railway positions are often 1e5 m from the origin)
            from scipy.interpolate import make_interp_spline

            spl = make_interp_spline(
                xc - xc[0], vecs[0][a:b_end] - vecs[0][a], k=3,
                bc_type=([(1, vecs[1][a])], [(1, vecs[1][b_end - 1])]),
            )
            vecs[1][a + 1 : b_end - 1] = spl(xc[1:-1] - xc[0], 1)
    # the continuity record, one entry per breakpoint (interior nodes, a joint counted once)
    starts = np.flatnonzero(np.diff(xv) > 0)  # first node of each element
    brk = starts[1:]  # first node of elements 1..: the node after each breakpoint
    cont = np.full(brk.size, 2 if (c2 or quintic) else 1, dtype=np.int64)
    cont[np.isin(brk, c1)] = 1
    at_joint = np.isin(brk - 1, joint)
    cont[at_joint] = np.where(np.isin(brk[at_joint] - 1, c1_joint), 1, 0)
    return CableMesh(xv, *vecs, continuity=cont, c1_nodes=c1)
