"""ANCF cable meshes: nodes, nodal vectors and vectorised evaluation.

A :class:`CableMesh` is a chain of two-node cable elements over a reference parameter ``x``
(arc length of the reference configuration). Nodes sit at non-decreasing parameters; a
parameter given twice is a **C0 joint**: the same position, but independent slopes (and
``r_xx``) on each side, the ANCF counterpart of a B-spline knot of full multiplicity (a kink).

A mesh may carry the **continuity record** of whoever built it (:func:`ancf.interpolate`,
:func:`ancf.fit`, :func:`ancf.from_bspline`, :meth:`CableMesh.straight`): the continuity order
at each breakpoint (:attr:`CableMesh.continuity`) and the nodes where the modelled curve itself
is only C1 (:attr:`CableMesh.c1_nodes`). :func:`ancf.to_bspline`, :func:`ancf.c2_basis` and
``Model(c2=True)`` use it instead of guessing continuity from jumps that carry round-off.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ancf import _kernels
from ancf._config import TOL
from ancf._validate import check_size, integer, real_array, real_number
from ancf.elements import Element, cable_for_order, cable_for_vectors
from ancf.errors import AncfError, MeshError
from ancf.errors import plain as _plain


def _real_array(name: str, a) -> NDArray[np.float64]:
    """``a`` as a float64 array by the type rule of :mod:`ancf.errors` (bools, ``None``,
    strings, complex numbers and ragged lists raise :class:`MeshError`); values unchecked."""
    return real_array(name, a, MeshError, finite=None)


def _as_points(name: str, a, n: int) -> NDArray[np.float64]:
    arr = _real_array(name, a)
    if arr.shape != (n, 3):
        raise MeshError(f"{name} must have shape ({n}, 3), got {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.argwhere(bad)[0, 0])
        raise MeshError(f"{name} of node {i} is not finite: {arr[i].tolist()}")
    big = np.abs(arr) > _MAX_ABS
    if big.any():
        i = int(np.argwhere(big)[0, 0])
        raise MeshError(f"{name} of node {i} = {arr[i].tolist()} exceeds {_MAX_ABS:g} in magnitude "
                        "(products of coordinates would overflow); give it in metres")
    return arr.copy()


def _check_params(x: NDArray[np.float64], lo: float, hi: float, what: str = "parameter"):
    bad = ~np.isfinite(x)
    if bad.any():
        raise MeshError(f"{what} {_plain(x[bad][0])!r} (index {int(np.flatnonzero(bad)[0])}) is not finite")
    span = hi - lo
    tol = 1e-12 * max(span, abs(lo), abs(hi), 1.0)
    out = (x < lo - tol) | (x > hi + tol)
    if out.any():
        raise MeshError(f"{what} {_plain(x[out][0])!r} outside the mesh range [{_plain(lo)!r}, {_plain(hi)!r}]")


def _check_der(der) -> None:
    integer("der", der, 0, 5, MeshError)


#: shortest element relative to the parameter span of the mesh: shorter elements carry only
#: a few significant bits of their length (``x`` is stored to ``eps |x|``) and their
#: derivatives ``1/L^d`` lose all digits. Also the absolute floor (m): ``L^5`` stays normal.
_MIN_LENGTH_REL = 1e-13
_MIN_LENGTH_ABS = 1e-60
#: largest magnitude of a node parameter or nodal vector component: products of two of them
#: (the strain ``r_x . r_x``, squared distances) stay finite floats.
_MAX_ABS = 1e150
#: the empty element list of :func:`ancf._kernels._cable_eval`: locate each parameter
_NO_ELEMENTS = np.zeros(0, dtype=np.int64)


def _check_output(out: NDArray[np.float64], x: NDArray[np.float64], der: int, what: str = "x") -> None:
    """Refuse an evaluation that overflowed (a derivative ``~ r / L^der`` of a very short
    element with large coordinates), naming the parameter."""
    if not np.isfinite(out).all():
        i = int(np.flatnonzero(~np.isfinite(out).all(axis=1))[0])
        raise MeshError(f"derivative {der} at {what} = {float(x[i])!r} overflows a float "
                        "(element too short for its coordinates)")


class CableMesh:
    """A mesh of ANCF cable elements (``Cable3`` or ``Cable5``) along a parameter ``x``.

    Parameters
    ----------
    x : (n,) float
        Reference parameters of the nodes, non-decreasing. A value given twice makes a C0
        joint (two nodes at the same place with their own slopes); three times is an error.
    r : (n, 3) float
        Nodal positions.
    r_x : (n, 3) float
        Nodal slopes ``dr/dx``.
    r_xx : (n, 3) float, optional
        Nodal second derivatives; given, the mesh is of quintic ``Cable5`` elements, otherwise
        of cubic ``Cable3`` elements.
    continuity : (n_elements - 1,) int, optional
        The continuity order the builder knows at each breakpoint between consecutive elements
        (see :attr:`continuity`): 0 .. p - 1 at a joint, the element's own order
        (``Cable3``: 1, ``Cable5``: 2) .. p - 1 elsewhere, ``p`` the element degree. Without
        it (a mesh from raw arrays) the continuity is detected numerically where needed.
    c1_nodes : (k,) int, optional
        Interior, non-joint nodes where the modelled curve is only C1 (its curvature jumps,
        e.g. a line meeting an arc); ``Cable3`` only (a ``Cable5`` node is C2 by
        construction: use a joint there). C2 conditions (:func:`ancf.c2_basis`,
        ``Model(c2=True)``) are never imposed at them.

    Notes
    -----
    The nodal coordinates form one flat vector :attr:`q`, node-major: ``[r, r_x]`` per node for
    ``Cable3`` (6 numbers), ``[r, r_x, r_xx]`` for ``Cable5`` (9). Inside element ``e`` with
    length ``L_e``, ``r(x) = sum_i N_i(xi) e_i`` with ``xi = (x - x_e)/L_e``. At a joint the
    mesh is evaluated from the right (as scipy's ``BSpline``), except at the last parameter.
    Nodal slopes are stored per unit ``x``: inside an element much shorter than its
    neighbours (``L_e`` below about ``1e-8`` of the mesh size) derivatives lose digits like
    ``eps / L_e``; merge such nodes rather than keep near-duplicate parameters.

    Examples
    --------
    >>> import numpy as np
    >>> from ancf import CableMesh
    >>> m = CableMesh.straight(2.0, 4)
    >>> m.evaluate([0.5, 1.5])[:, 0]
    array([0.5, 1.5])
    """

    def __init__(
        self,
        x: ArrayLike,
        r: ArrayLike,
        r_x: ArrayLike,
        r_xx: ArrayLike | None = None,
        *,
        continuity: ArrayLike | None = None,
        c1_nodes: ArrayLike | None = None,
    ):
        x = _real_array("x", x)
        if x.ndim != 1 or x.size < 2:
            raise MeshError(f"x must be a 1-D array of at least 2 node parameters, got shape {x.shape}")
        if not np.isfinite(x).all():
            raise MeshError(f"node parameter {_plain(x[~np.isfinite(x)][0])!r} is not finite")
        big = np.abs(x) > _MAX_ABS
        if big.any():
            i = int(np.flatnonzero(big)[0])
            raise MeshError(f"node parameter x[{i}] = {_plain(x[i])!r} exceeds {_MAX_ABS:g} in magnitude "
                            "(products of coordinates would overflow); scale the parameters")
        dx = np.diff(x)
        if (dx < 0).any():
            i = int(np.argmax(dx < 0))
            raise MeshError(
                f"node parameters must be non-decreasing: x[{i + 1}] = {_plain(x[i + 1])!r} < x[{i}] = {_plain(x[i])!r}"
            )
        n = x.size
        check_size("x", n, "max_nodes")
        span = float(x[-1] - x[0])
        if not np.isfinite(span) or not np.isfinite(dx).all():
            raise MeshError(
                f"the parameter span x[-1] - x[0] = {_plain(x[-1])!r} - {_plain(x[0])!r} overflows "
                "a float; shift or scale the parameters"
            )
        short = (dx > 0) & (dx < max(_MIN_LENGTH_REL * span, _MIN_LENGTH_ABS))
        if short.any():
            i = int(np.flatnonzero(short)[0])
            raise MeshError(
                f"element x[{i}] = {_plain(x[i])!r} .. x[{i + 1}] = {_plain(x[i + 1])!r} has the length "
                f"{float(dx[i])!r}, below {_MIN_LENGTH_REL:g} of the mesh span {span!r} (or "
                f"{_MIN_LENGTH_ABS:g}): merge the nodes or make them a joint (equal parameters)"
            )
        self._element: type[Element] = cable_for_vectors(("r", "r_x") if r_xx is None else ("r", "r_x", "r_xx"))
        self._r = _as_points("r", r, n)
        self._r_x = _as_points("r_x", r_x, n)
        self._r_xx = None if r_xx is None else _as_points("r_xx", r_xx, n)
        joint = dx == 0
        if joint[0] or joint[-1]:
            i = 0 if joint[0] else n - 1
            raise MeshError(f"the end parameter x = {_plain(x[i])!r} is repeated; a joint needs elements on both sides")
        if (joint[1:] & joint[:-1]).any():
            i = int(np.argmax(joint[1:] & joint[:-1]))
            raise MeshError(f"node parameter x = {_plain(x[i + 1])!r} is given three times; a joint joins two nodes")
        scale = max(float(np.ptp(self._r, axis=0).max()), float(x[-1] - x[0]))
        tol = TOL.joint_rel * scale + TOL.joint_abs
        for i in np.flatnonzero(joint):
            gap = float(np.linalg.norm(self._r[i + 1] - self._r[i]))
            if gap > tol:
                raise MeshError(
                    f"joint at x = {_plain(x[i])!r} (nodes {i}, {i + 1}) has two different positions "
                    f"{self._r[i].tolist()} and {self._r[i + 1].tolist()} (gap {gap:.3g} > {tol:.3g})"
                )
        self._x = x.copy()
        self._x.setflags(write=False)
        for a in (self._r, self._r_x, self._r_xx):
            if a is not None:
                a.setflags(write=False)
        starts = np.flatnonzero(~joint)
        self._elem_nodes = np.stack([starts, starts + 1], axis=1)
        self._x0 = np.ascontiguousarray(x[starts])
        self._lens = np.ascontiguousarray(dx[starts])
        self._coords = self._element_coords()
        self._continuity, self._c1_nodes = self._check_record(continuity, c1_nodes)
        self._length: float | None = None

    def _check_record(self, continuity, c1_nodes):
        """Validated, read-only continuity record (see :attr:`continuity`, :attr:`c1_nodes`)."""
        ne = self.n_elements
        en = self._elem_nodes
        at_joint = en[1:, 0] != en[:-1, 1]
        own = self._element.continuity
        p = self._element.degree
        cont = None
        if continuity is not None:
            c0 = np.asarray(continuity)
            if c0.shape != (ne - 1,) or (c0.size and c0.dtype.kind not in "iu"):
                raise MeshError(
                    f"continuity must be {ne - 1} integers (one per breakpoint), got "
                    f"shape {c0.shape} of dtype {c0.dtype}"
                )
            cont = c0.astype(np.int64)
            lo = np.where(at_joint, 0, own)
            bad = (cont < lo) | (cont > p - 1)
            if bad.any():
                b = int(np.flatnonzero(bad)[0])
                where = "joint" if at_joint[b] else "node"
                raise MeshError(
                    f"continuity {int(cont[b])} at the {where} x = {float(self._x0[b + 1])} "
                    f"(breakpoint {b}) outside {int(lo[b])}..{p - 1} for {self._element.name}"
                )
            cont.setflags(write=False)
        if c1_nodes is None:
            c1 = np.zeros(0, dtype=np.int64)
        else:
            c1a = np.atleast_1d(np.asarray(c1_nodes))
            if c1a.ndim != 1 or (c1a.size and c1a.dtype.kind not in "iu"):
                raise MeshError(f"c1_nodes must be node indices (integers), got {_plain(c1_nodes)!r}")
            c1 = np.unique(c1a.astype(np.int64))
            inner = en[1:, 0][~at_joint]  # interior non-joint nodes
            bad = ~np.isin(c1, inner)
            if bad.any():
                raise MeshError(
                    f"c1_nodes: node {int(c1[bad][0])} is not an interior node outside a joint"
                )
            if c1.size and own >= 2:
                raise MeshError(
                    f"c1_nodes {c1.tolist()}: {self._element.name} nodes are C2 by construction; "
                    "make the node a joint (a repeated parameter) where the curve is only C1"
                )
            if cont is not None:
                b = np.searchsorted(en[1:, 0], c1)  # breakpoint of each node
                wrong = cont[b] != 1
                if wrong.any():
                    raise MeshError(
                        f"c1 node {int(c1[wrong][0])} has recorded continuity "
                        f"{int(cont[b[wrong][0]])}, expected 1"
                    )
        c1.setflags(write=False)
        return cont, c1

    # ------------------------------------------------------------------ construction
    @classmethod
    def straight(
        cls,
        length: float,
        n_elements: int,
        order: int = 3,
        direction: ArrayLike = (1.0, 0.0, 0.0),
        origin: ArrayLike = (0.0, 0.0, 0.0),
    ) -> "CableMesh":
        """A straight mesh of ``n_elements`` equal elements, parameter = arc length from 0.

        ``direction`` is normalised; nodal slopes are the unit direction (stress-free).
        """
        length = real_number("length", length, MeshError)
        if length <= 0:
            raise MeshError(f"length must be positive and finite, got {_plain(length)!r}")
        try:
            n_elements = integer("n_elements", n_elements, 1, None, MeshError)
        except MeshError as exc:
            raise MeshError(str(exc).replace("an integer in 1..", "a positive integer")) from None
        check_size("n_elements", n_elements + 1, "max_nodes", n_elements)
        d = _real_array("direction", direction)
        nd = np.linalg.norm(d)
        if d.shape != (3,) or not np.isfinite(nd) or nd == 0:
            raise MeshError(f"direction must be a non-zero 3-vector, got {_plain(direction)!r}")
        d = d / nd
        o = _real_array("origin", origin)
        if o.shape != (3,) or not np.isfinite(o).all():
            raise MeshError(f"origin must be a finite 3-vector, got {_plain(origin)!r}")
        x = np.linspace(0.0, float(length), int(n_elements) + 1)
        r = o + x[:, None] * d
        r_x = np.tile(d, (x.size, 1))
        try:
            el = cable_for_order(order)
        except AncfError:
            raise MeshError(f"order must be 3 or 5, got {_plain(order)!r}") from None
        # a straight line is smooth everywhere: every breakpoint as smooth as a knot can be
        cont = np.full(int(n_elements) - 1, el.degree - 1, dtype=np.int64)
        higher = [np.zeros_like(r)] * (el.vectors_per_node - 2)  # r_xx, ... of a line
        return cls(x, r, r_x, *higher, continuity=cont)

    def _vectors(self) -> list[NDArray[np.float64]]:
        """The nodal vectors in the element's order (``element.vector_names``)."""
        return [self._r, self._r_x] + ([self._r_xx] if self._r_xx is not None else [])

    def _element_coords(self) -> NDArray[np.float64]:
        vecs = self._vectors()
        a, b = self._elem_nodes[:, 0], self._elem_nodes[:, 1]
        parts = [v[a] for v in vecs] + [v[b] for v in vecs]
        return np.ascontiguousarray(np.stack(parts, axis=1))

    # ------------------------------------------------------------------ properties
    @property
    def element(self) -> type[Element]:
        """The element type, :class:`~ancf.elements.Cable3` or :class:`~ancf.elements.Cable5`."""
        return self._element

    @property
    def order(self) -> int:
        """Polynomial degree of the elements (3 or 5)."""
        return self._element.degree

    @property
    def x(self) -> NDArray[np.float64]:
        """(n,) node parameters (read-only)."""
        return self._x

    @property
    def r(self) -> NDArray[np.float64]:
        """(n, 3) nodal positions (read-only)."""
        return self._r

    @property
    def r_x(self) -> NDArray[np.float64]:
        """(n, 3) nodal slopes (read-only)."""
        return self._r_x

    @property
    def r_xx(self) -> NDArray[np.float64] | None:
        """(n, 3) nodal second derivatives, ``None`` for ``Cable3``."""
        return self._r_xx

    @property
    def n_nodes(self) -> int:
        return self._x.size

    @property
    def n_elements(self) -> int:
        return self._lens.size

    @property
    def element_nodes(self) -> NDArray[np.int64]:
        """(ne, 2) node indices of each element."""
        return self._elem_nodes

    @property
    def element_lengths(self) -> NDArray[np.float64]:
        """(ne,) element lengths in the parameter ``x``."""
        return self._lens

    @property
    def element_starts(self) -> NDArray[np.float64]:
        """(ne,) parameter at the first node of each element."""
        return self._x0

    @property
    def joints(self) -> NDArray[np.int64]:
        """Indices ``i`` of C0 joints: nodes ``i`` and ``i + 1`` share the parameter."""
        return np.flatnonzero(np.diff(self._x) == 0)

    @property
    def continuity(self) -> NDArray[np.int64] | None:
        """(n_elements - 1,) int continuity order at each breakpoint, or ``None``.

        Entry ``b`` is the order ``c`` of the derivatives that agree between element ``b`` and
        element ``b + 1`` (``C^c``), as recorded by whoever built the mesh
        (:func:`ancf.interpolate`, :func:`ancf.fit`, :func:`ancf.from_bspline`,
        :meth:`straight`): 0 at a kink, 1 where only the slope is continuous, up to ``p - 1``
        (``p`` the degree; every node stays a knot). ``None`` for a mesh built from raw arrays;
        :func:`ancf.to_bspline` then detects it numerically. Kept by :meth:`with_q`.
        Read-only.
        """
        return self._continuity

    @property
    def c1_nodes(self) -> NDArray[np.int64]:
        """(k,) int interior nodes (not joints) where the modelled curve is only C1.

        There the curvature of the curve jumps (a line meeting an arc); C2 conditions
        (:func:`ancf.c2_constraints`, :func:`ancf.c2_basis`, ``Model(c2=True)``) are never
        imposed. Empty when none are recorded. Kept by :meth:`with_q`. Read-only.
        """
        return self._c1_nodes

    @property
    def dofs_per_node(self) -> int:
        return self._element.dofs_per_node()

    @property
    def n_dofs(self) -> int:
        return self.n_nodes * self.dofs_per_node

    @property
    def element_dofs(self) -> NDArray[np.int64]:
        """(ne, element dofs) global indices into :attr:`q` of each element's dofs."""
        k = self.dofs_per_node
        a = self._elem_nodes[:, :1] * k + np.arange(k)
        b = self._elem_nodes[:, 1:] * k + np.arange(k)
        return np.concatenate([a, b], axis=1)

    @property
    def q(self) -> NDArray[np.float64]:
        """Flat nodal coordinates, node-major: ``[r, r_x(, r_xx)]`` per node."""
        return np.concatenate(self._vectors(), axis=1).ravel()

    def with_q(self, q: ArrayLike) -> "CableMesh":
        """A mesh with the same parameters and element type and new coordinates ``q``."""
        q = _real_array("q", q)
        if q.shape != (self.n_dofs,):
            raise MeshError(f"q must have shape ({self.n_dofs},), got {q.shape}")
        v = q.reshape(self.n_nodes, self._element.vectors_per_node, 3)
        return CableMesh(self._x, *(v[:, k] for k in range(v.shape[1])),
                         continuity=self._continuity, c1_nodes=self._c1_nodes)

    def __repr__(self) -> str:
        return (
            f"CableMesh({self._element.name}, {self.n_elements} elements, "
            f"x in [{self._x[0]:g}, {self._x[-1]:g}], {self.joints.size} joints)"
        )

    # ------------------------------------------------------------------ evaluation
    def _params(self, x: ArrayLike) -> tuple[NDArray[np.float64], tuple[int, ...]]:
        xa = _real_array("parameter", x)
        check_size("parameter array", xa.size, "max_points", xa.shape)
        shape = xa.shape
        flat = np.ascontiguousarray(xa.ravel())
        if not flat.flags.writeable:  # a read-only array would compile the kernels again
            flat = flat.copy()
        _check_params(flat, self._x[0], self._x[-1])
        return flat, shape

    def evaluate(self, x: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Position (``der=0``) or its ``der``-th derivative with respect to ``x``.

        Parameters
        ----------
        x : float or (...) float
            Parameters within ``[x[0], x[-1]]``.
        der : int
            0..5 (derivatives above the element degree are zero).

        Returns
        -------
        (..., 3) float
        """
        _check_der(der)
        flat, shape = self._params(x)
        out = np.empty((flat.size, 3))
        _kernels._cable_eval(self._x0, self._lens, self._coords, self._element.kernel,
                             _NO_ELEMENTS, flat, der, out)
        _check_output(out, flat, der)
        return out.reshape(shape + (3,))

    def evaluate_element(self, elem: ArrayLike, xi: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Evaluate inside given elements at local coordinates ``xi`` in ``[0, 1]``.

        Useful at joints and element ends, where :meth:`evaluate` must pick one side.
        """
        _check_der(der)
        if elem is None or isinstance(elem, (str, bytes)):
            raise MeshError(f"element indices must be integers, got {type(elem).__name__} {_plain(elem)!r}")
        try:
            e0 = np.asarray(elem)
        except (TypeError, ValueError):
            raise MeshError("element indices must be a regular array of integers, got a ragged sequence") from None
        if e0.dtype.kind not in "iu":
            raise MeshError(f"element indices must be integers, got dtype {e0.dtype}: {_plain(e0)!r}")
        e = e0.astype(np.int64)
        xi = _real_array("xi", xi)
        try:
            bshape = np.broadcast_shapes(e.shape, xi.shape)
        except ValueError:
            raise MeshError(f"element indices of shape {e.shape} and xi of shape {xi.shape} do not broadcast") from None
        check_size("elem/xi", int(np.prod(bshape, dtype=float)), "max_points", bshape)
        e, xi = np.broadcast_arrays(e, xi)
        shape = xi.shape
        e = np.ascontiguousarray(e.ravel())
        xi = np.ascontiguousarray(xi.ravel())
        if ((e < 0) | (e >= self.n_elements)).any():
            raise MeshError(f"element index outside 0..{self.n_elements - 1}: {e[(e < 0) | (e >= self.n_elements)][0]}")
        bad = ~(np.isfinite(xi) & (xi >= 0) & (xi <= 1))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise MeshError(f"local coordinates xi must lie in [0, 1], got {float(xi[i])!r} (index {i})")
        out = np.empty((xi.size, 3))
        _kernels._cable_eval(self._x0, self._lens, self._coords, self._element.kernel, e, xi, der, out)
        _check_output(out, xi, der, "xi")
        return out.reshape(shape + (3,))

    # geometry (implemented in ancf.geometry) ----------------------------------------
    def curvature(self, x: ArrayLike) -> NDArray[np.float64]:
        """Curvature ``|r' x r''| / |r'|^3`` at ``x``; see :func:`ancf.geometry.curvature`."""
        from ancf.geometry import curvature

        return curvature(self, x)

    def torsion(self, x: ArrayLike) -> NDArray[np.float64]:
        """Torsion at ``x``; see :func:`ancf.geometry.torsion`."""
        from ancf.geometry import torsion

        return torsion(self, x)

    def frenet(self, x: ArrayLike) -> NDArray[np.float64]:
        """Frenet frames ``(..., 3, 3)`` with columns (t, n, b); see :func:`ancf.geometry.frenet`."""
        from ancf.geometry import frenet

        return frenet(self, x)

    @property
    def length(self) -> float:
        """Arc length [m] of the whole mesh (adaptive Gauss-Legendre quadrature, rtol 1e-12),
        a property as ``track.Alignment.length``.

        The value can still be called, ``mesh.length()``, for code written when this was a
        method (a ``DeprecationWarning`` says so); it is a plain ``float`` otherwise.
        """
        if self._length is None:
            from ancf.geometry import arc_length

            self._length = float(arc_length(self, self._x[-1]))
        return _Length(self._length)

    def arc_length(self, x: ArrayLike) -> NDArray[np.float64]:
        """Arc length from ``x[0]`` to ``x``; see :func:`ancf.geometry.arc_length`."""
        from ancf.geometry import arc_length

        return arc_length(self, x)

    def closest_point(self, points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Parameter and distance of the closest mesh point to each point; see
        :func:`ancf.geometry.closest_point`."""
        from ancf.geometry import closest_point

        return closest_point(self, points)



class _Length(float):
    """The mesh length, a float that can still be called as the former method."""

    def __call__(self) -> float:
        import warnings

        warnings.warn("CableMesh.length is a property now: write mesh.length, not mesh.length()",
                      DeprecationWarning, stacklevel=2)
        return float(self)


def _c1_nodes(x: NDArray[np.float64], c1_at) -> NDArray[np.int64]:
    """Indices of the interior, non-joint nodes at the parameters ``c1_at``."""
    if c1_at is None:
        return np.zeros(0, dtype=np.int64)
    c1_at = np.atleast_1d(_real_array("c1_at", c1_at))
    idx = []
    for v in c1_at:
        hit = np.flatnonzero(x == v)
        if hit.size != 1 or hit[0] in (0, x.size - 1):
            raise MeshError(
                f"c1_at value {_plain(v)!r} is not the parameter of exactly one interior node "
                "(joints and end nodes need no C1 mark)"
            )
        idx.append(int(hit[0]))
    return np.unique(np.array(idx, dtype=np.int64))
