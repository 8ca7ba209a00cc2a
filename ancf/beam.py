"""Fully parameterised ANCF beams: ``Beam3243`` meshes, their structural and continuum elastic forces.

A :class:`BeamMesh` is a chain of two-node :class:`~ancf.elements.Beam3243` elements with the
nodal vectors ``r``, ``r_x``, ``r_y``, ``r_z`` (24 coordinates per element). The position of a
material point ``(x, y, z)`` of the reference volume is

.. math:: r(x, y, z) = \\sum_k a_k(\\xi)\\, m_k(y, z)\\, e_k ,

cubic Hermite ``a_k`` for ``r``, ``r_x``, linear for ``r_y``, ``r_z``, with ``m_k = 1, 1, y,
z`` (Gerstmayr & Shabana, ECCOMAS Multibody Dynamics 2005; Chrono's
``ChElementBeamANCF_3243``). The same :class:`ancf.Model` interface as for cables applies
(clamp = all gradients, pin, point forces, moments about any axis, gravity); the model's
:meth:`~ancf.Model.system` is then a :class:`BeamSystem`, and ``solve_static``,
``solve_dynamic`` and ``eigen`` take it unchanged.

Two elastic forces, chosen by :class:`BeamOptions` ``formulation`` (numbers in
``docs/beam.md``):

**Structural (default, ``formulation="structural"``)**: a Simo-Reissner-type beam on the 3243
kinematics (Reissner 1972, ZAMP 23:795; Simo 1985, CMAME 49:55; with ANCF section vectors as
in Nachbagauer, Gruber & Gerstmayr 2013, J. Comput. Nonlinear Dyn. 8:021004), integrated along
the axis only (no section quadrature, no Poisson locking: a beam has no transverse stress).
With the section directors ``a = r_y / |r_y|``, ``c = r_z / |r_z|``, ``n = a x c`` and the
reference stretch ``j = |r0_x|``, the strains per reference arc length are

- axial ``Gamma_1 = r_x . n / j`` and shear ``Gamma_2 = r_l . a / j``, ``Gamma_3 = r_l . c / j``,
  ``r_l`` the linear interpolation of the nodal slopes (an assumed shear strain);
- torsion ``K_1 = (c . a' - a . c') / (2 j)`` and bending
  ``K_2 = (n . c' - (b . c)') / j``, ``K_3 = (-n . a' + (b . a)') / j``, the section
  curvature plus the rotation of the centreline's slope bubble ``b = r_x - r_l``;
- section stretches ``(|r_y|^2 - 1) / 2``, ``(|r_z|^2 - 1) / 2`` and shear ``r_y . r_z`` at
  the nodes, a penalty ``section_penalty`` times ``E A``, ``E A``, ``G A``;

energy ``1/2 int (EA G1^2 + k_y GA G2^2 + k_z GA G3^2 + GJ K1^2 + EI_y K2^2 + EI_z K3^2) ds``
relative to the reference (a curved reference is stress-free), 3-point Gauss rule, with the
axial strain replaced by the quadratic through its nodal values and its element mean (an
assumed strain: one axial constraint per node and per element, free of membrane locking;
``structural_axial="gauss"``: the strain at the Gauss points, which locks for slender
elements). The
enhancement makes the section rotation ``theta_lin + (phi - phi_lin)`` (``phi`` the
centreline's slope angle): the tip-load Timoshenko solution (cubic deflection, quadratic
rotation, constant shear) is exact with one element, the thin limit is the cubic Euler-Bernoulli
element (curvature linear per element, the end-moment circle converges at fourth order), and
large deflections converge at second order with an error about 100 times below Exudyn's
``ObjectANCFBeam``. The clamp of beam theory fixes ``r``, ``r_y``, ``r_z`` and leaves the slope
``r_x`` free (``Model.clamp(i, section="free")``): with every gradient fixed the beam cannot
shear at the wall (first-order convergence). ``structural_strains="plain"``: the shear from
``r_x`` and the curvature from the section vectors only (Exudyn-like, second order with the
larger constant). Exact tangent from :func:`ancf._beam_kernels._beam_structural`.

**Continuum (``formulation="continuum"``)**: general continuum mechanics, St. Venant-Kirchhoff
(Shabana, *Computational Continuum Mechanics*, 2008, ch. 7): ``F = (dr/dX)(dr0/dX)^-1``,
``E = (F^T F - I) / 2``, ``U = int_V E : D : E / 2 dV`` with the isotropic ``D``; force
``dU/dq`` and exact tangent ``d2U/dq2`` (material plus geometric part) from
:func:`ancf._beam_kernels._beam_elastic`. At finite strain this is a different model from a
Reissner beam (the large-deflection cantilever: ux 4.5 % above the Reissner value). Locking
remedies (see ``docs/beam.md`` for numbers):

- **Poisson locking** (``poisson="split"``, default): the linear cross-section field cannot
  show the thickness change of bending, so the full ``D`` makes bending too stiff by up to
  ``(1 - nu) / ((1 + nu)(1 - 2 nu))`` (1.35 at ``nu = 0.3``; measured: tip deflection
  0.75 of beam theory at any element count). The normal block of ``D`` is split into ``diag(E)``,
  integrated over the volume, and the Poisson part ``D_v = D_nn - diag(E)``, integrated on
  the centreline only (the split of Chrono's 3243 and 3333, after Nachbagauer, Gruber &
  Gerstmayr 2013). ``poisson="none"``: full ``D``.
- **Shear and cross-section locking / torsion** (``shear="timoshenko"``, default): the
  transverse shear strains ``gamma_xy``, ``gamma_xz`` are split into their centreline value,
  integrated on the centreline (reduced 2-point Gauss rule along the axis, stabilised by a
  slenderness blend with the 3-point rule, see :class:`BeamOptions`) with the shear factors
  ``k_y G A``, ``k_z G A`` (Timoshenko, Cowper 1966), and their deviation over the section
  (torsion), scaled by ``k_t = J / (I_y + I_z)`` so that the torsional stiffness is the
  Saint-Venant ``G J`` instead of the warping-free ``G I_p``. ``shear="continuum"``: plain
  continuum shear (``k = k_t = 1``, full axial rule).

Continuum sections: the volume integral uses ``n x n`` Gauss points over the equivalent rectangle of the
section (``b_y = sqrt(12 I_z / A)``, ``b_z = sqrt(12 I_y / A)``, so ``A``, ``I_y``, ``I_z``
are exact; exact for a rectangle). ``I_y = int z^2 dA``, ``I_z = int y^2 dA``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ancf import _beam_kernels, _kernels
from ancf._config import TOL
from ancf._generated import beam3243 as _gb
from ancf.elements import Beam3243
from ancf.errors import MeshError, ParameterError
from ancf.mesh import CableMesh, _as_points, _real_array
from ancf.system import DeadLoads, EndMoments, System

__all__ = ["BeamMesh", "BeamOptions", "BeamSystem", "beam_element_forces"]


def _unit(name: str, v) -> NDArray[np.float64]:
    a = _real_array(name, v)
    n = float(np.linalg.norm(a)) if a.shape == (3,) else 0.0
    if a.shape != (3,) or not np.isfinite(n) or n == 0.0:
        raise MeshError(f"{name} must be a finite non-zero 3-vector, got {v!r}")
    return a / n


def section_frame(tangents: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)) -> tuple[NDArray, NDArray]:
    """Cross-section directions ``(e_y, e_z)`` of tangents ``t`` (n, 3) and up (3,) or (n, 3).

    ``e_z = (up - (up . t) t) / |...|`` (the up direction made normal to ``t``),
    ``e_y = e_z x t``, so ``(t, e_y, e_z)`` is right-handed and orthonormal.

    Raises
    ------
    MeshError
        Where ``t`` is parallel to ``up`` (the frame is undefined).
    """
    t = np.asarray(tangents, dtype=float)
    t = t / np.linalg.norm(t, axis=1, keepdims=True)
    ua = _real_array("up", up)
    if ua.shape == t.shape:
        if not np.isfinite(ua).all():
            raise MeshError("up vectors must be finite")
        u = ua
    else:
        u = np.broadcast_to(_unit("up", up), t.shape)
    ez = u - np.einsum("ij,ij->i", t, u)[:, None] * t
    n = np.linalg.norm(ez, axis=1)
    if (n < 1e-9).any():
        i = int(np.argmax(n < 1e-9))
        raise MeshError(f"the tangent {t[i].tolist()} of node {i} is parallel to up = {u[i].tolist()}")
    ez /= n[:, None]
    return np.cross(ez, t), ez


class BeamMesh(CableMesh):
    """A mesh of fully parameterised :class:`~ancf.elements.Beam3243` elements.

    Parameters
    ----------
    x : (n,) float
        Reference parameters of the nodes, non-decreasing; a parameter given twice is a
        **joint** (a kink): two nodes with one position and their own ``r_x``, ``r_y``,
        ``r_z``, held together rigidly by ``ancf.Model`` (``joints`` there).
    r, r_x, r_y, r_z : (n, 3) float
        Nodal position, axial slope and cross-section gradients. The reference volume is
        ``r(x) + y r_y(x) + z r_z(x)``; for a stress-free straight or curved beam give unit,
        orthonormal ``r_y``, ``r_z`` normal to ``r_x``.
    continuity : (n_elements - 1,) int, optional
        The centreline's continuity order at each breakpoint, as recorded by whoever built
        the mesh (2 where ``r_xx`` is continuous, 1 where only the slope is, 0 at a joint), as
        :attr:`ancf.CableMesh.continuity`; ``None``: not known (detected numerically where
        needed). The cross-section fields are linear in each element, C0 at every node.
    c1_nodes : (k,) int, optional
        Interior nodes where the modelled centreline is only C1 (its curvature jumps):
        ``Model(c2=True)`` never imposes C2 there (:attr:`ancf.CableMesh.c1_nodes`).

    Notes
    -----
    ``q`` is node-major ``[r, r_x, r_y, r_z]`` (12 per node). Curve geometry (curvature,
    length, closest points) is that of the centreline, :meth:`centreline`.

    Examples
    --------
    >>> m = BeamMesh.straight(2.0, 4)
    >>> m.evaluate_gradient([0.3], "y").round(12).tolist()
    [[0.0, 1.0, 0.0]]
    """

    def __init__(self, x: ArrayLike, r: ArrayLike, r_x: ArrayLike, r_y: ArrayLike, r_z: ArrayLike,
                 *, continuity: ArrayLike | None = None, c1_nodes: ArrayLike | None = None):
        x = _real_array("x", x)
        if x.ndim != 1 or x.size < 2 or not np.isfinite(x).all():
            raise MeshError(f"x must be a finite 1-D array of at least 2 node parameters, got {x!r}")
        dx = np.diff(x)
        if (dx < 0).any():
            i = int(np.argmax(dx < 0))
            raise MeshError(
                f"beam node parameters must be non-decreasing: x[{i + 1}] = {float(x[i + 1])} "
                f"< x[{i}] = {float(x[i])}"
            )
        joint = dx == 0
        if joint[0] or joint[-1]:
            i = 0 if joint[0] else x.size - 1
            raise MeshError(f"beam node parameters must be strictly increasing at the ends: "
                            f"x = {float(x[i])} is repeated there (a joint needs elements on both "
                            "sides)")
        if (joint[1:] & joint[:-1]).any():
            i = int(np.argmax(joint[1:] & joint[:-1]))
            raise MeshError(f"node parameter x = {float(x[i + 1])} is given three times; a joint "
                            "joins two nodes")
        n = x.size
        self._element = Beam3243
        self._r = _as_points("r", r, n)
        self._r_x = _as_points("r_x", r_x, n)
        self._r_y = _as_points("r_y", r_y, n)
        self._r_z = _as_points("r_z", r_z, n)
        self._r_xx = None
        scale = max(float(np.ptp(self._r, axis=0).max()), float(x[-1] - x[0]))
        tol = TOL.joint_rel * scale + TOL.joint_abs
        for i in np.flatnonzero(joint):
            gap = float(np.linalg.norm(self._r[i + 1] - self._r[i]))
            if gap > tol:
                raise MeshError(f"joint at x = {float(x[i])} (nodes {i}, {i + 1}) has two different "
                                f"positions (gap {gap:.3g} m > {tol:.3g} m)")
        self._x = x.copy()
        for a in (self._x, self._r, self._r_x, self._r_y, self._r_z):
            a.setflags(write=False)
        starts = np.flatnonzero(~joint)
        self._elem_nodes = np.stack([starts, starts + 1], axis=1)
        self._x0 = np.ascontiguousarray(x[starts])
        self._lens = np.ascontiguousarray(dx[starts])
        self._coords = self._element_coords()
        self._continuity, self._c1_nodes = self._check_record(continuity, c1_nodes)
        self._length = None

    @classmethod
    def straight(
        cls,
        length: float,
        n_elements: int,
        up: ArrayLike = (0.0, 0.0, 1.0),
        direction: ArrayLike = (1.0, 0.0, 0.0),
        origin: ArrayLike = (0.0, 0.0, 0.0),
    ) -> BeamMesh:
        """A straight, stress-free beam of ``n_elements`` equal elements along ``direction``.

        ``r_x`` is the unit direction ``t``, ``r_z`` the unit ``up`` made normal to ``t`` and
        ``r_y = r_z x t`` (:func:`section_frame`); the parameter is the arc length from 0.
        """
        from ancf._validate import check_size, real_number

        length = real_number("length", length, MeshError)
        if length <= 0:
            raise MeshError(f"length must be positive and finite, got {length!r}")
        n_elements = real_number("n_elements", n_elements, MeshError)
        if int(n_elements) != n_elements or n_elements < 1:
            raise MeshError(f"n_elements must be a positive integer, got {n_elements!r}")
        check_size("n_elements", n_elements + 1, "max_nodes", n_elements)
        t = _unit("direction", direction)
        o = _real_array("origin", origin)
        if o.shape != (3,) or not np.isfinite(o).all():
            raise MeshError(f"origin must be a finite 3-vector, got {origin!r}")
        x = np.linspace(0.0, float(length), int(n_elements) + 1)
        T = np.tile(t, (x.size, 1))
        ey, ez = section_frame(T, up)
        # a straight centreline is smooth everywhere: C2 (as smooth as a cubic knot can be)
        return cls(x, o + x[:, None] * t, T, ey, ez, continuity=np.full(x.size - 2, 2, dtype=np.int64))

    @classmethod
    def from_curve(cls, curve, up: ArrayLike = (0.0, 0.0, 1.0), x: ArrayLike | None = None) -> BeamMesh:
        """A beam along a curve, its cross-section frame from the tangent and ``up``.

        Parameters
        ----------
        curve : CableMesh or scipy.interpolate.BSpline
            An ANCF cable mesh (its nodes and slopes are used; a joint becomes a beam joint
            with a section frame on each side) or a 3D B-spline ``c(x)``.
        up : (3,) or (n, 3) float
            Up direction (one, or one per node, e.g. a track frame's up axis under cant);
            ``r_z`` is ``up`` made normal to the tangent, ``r_y = r_z x t``.
        x : (n,) float, optional
            Node parameters for a B-spline. Default: its distinct knots, through the exact
            :func:`ancf.from_bspline` for degree <= 3 (a joint at each kink).

        Notes
        -----
        ``r_y``, ``r_z`` are unit vectors and ``r_x`` is the curve's own derivative, so the
        reference is stress-free whatever the parametrisation. The centreline's continuity
        record (:attr:`continuity`, :attr:`c1_nodes`) is carried over from a ``Cable3`` mesh,
        and from a B-spline of degree <= 3 (``C^(k - m)`` at a knot of multiplicity ``m``);
        with ``x`` given, only when the knots are among the nodes (the centreline is then the
        spline exactly) and the spline has no kink there.
        """
        cont = c1 = None
        is_spline = not isinstance(curve, CableMesh) and hasattr(curve, "derivative") and callable(curve)
        if is_spline and x is None and int(getattr(curve, "k", 99)) <= 3:
            from ancf.bspline import from_bspline

            curve = from_bspline(curve, order=3)  # exact, joints at kinks, the record
            is_spline = False
        if isinstance(curve, CableMesh):
            if isinstance(curve, BeamMesh):
                return curve
            xs, r, rx = curve.x, curve.r, curve.r_x
            if curve.element.vector_names == ("r", "r_x"):  # the same cubic Hermite centreline
                cont, c1 = curve.continuity, curve.c1_nodes
        elif is_spline:
            t = np.asarray(curve.t, dtype=float)
            k = int(curve.k)
            if x is None:
                x = np.unique(t[k : t.size - k])
            xs = _real_array("x", x)
            r = np.asarray(curve(xs), dtype=float)
            rx = np.asarray(curve.derivative()(xs), dtype=float)
            if r.shape != (xs.size, 3):
                raise MeshError(f"the curve must be 3D, got values of shape {r.shape}")
            knots, mult = np.unique(t[k + 1 : t.size - k - 1], return_counts=True)
            kinks = knots[mult >= k]
            if kinks.size:
                raise MeshError(f"the B-spline has a kink at x = {float(kinks[0])}: give x=None "
                                "(a beam joint there, through ancf.from_bspline)")
            if k <= 3 and np.isin(knots, xs).all() and xs.size > 2:
                inner = xs[1:-1]
                hit = np.isin(inner, knots)
                cont = np.full(inner.size, 2, dtype=np.int64)  # not a knot: smooth there
                cont[hit] = np.minimum(k - mult[np.searchsorted(knots, inner[hit])], 2)
                c1 = np.flatnonzero(cont == 1) + 1
        else:
            raise MeshError(f"curve must be a CableMesh or a scipy BSpline, got {type(curve).__name__}")
        ey, ez = section_frame(rx, up)
        return cls(xs, r, rx, ey, ez, continuity=cont, c1_nodes=c1)

    # ------------------------------------------------------------------ data
    def _vectors(self) -> list[NDArray[np.float64]]:
        return [self._r, self._r_x, self._r_y, self._r_z]

    @property
    def r_y(self) -> NDArray[np.float64]:
        """(n, 3) nodal cross-section gradients ``dr/dy`` (read-only)."""
        return self._r_y

    @property
    def r_z(self) -> NDArray[np.float64]:
        """(n, 3) nodal cross-section gradients ``dr/dz`` (read-only)."""
        return self._r_z

    def with_q(self, q: ArrayLike) -> BeamMesh:
        """A beam mesh with the same parameters and new coordinates ``q`` (12 n,)."""
        q = _real_array("q", q)
        if q.shape != (self.n_dofs,):
            raise MeshError(f"q must have shape ({self.n_dofs},), got {q.shape}")
        v = q.reshape(self.n_nodes, 4, 3)
        return BeamMesh(self._x, v[:, 0], v[:, 1], v[:, 2], v[:, 3],
                        continuity=self._continuity, c1_nodes=self._c1_nodes)

    def centreline(self) -> CableMesh:
        """The centreline as a cubic cable mesh (same nodes, ``r`` and ``r_x``, and the
        mesh's continuity record)."""
        return CableMesh(self._x, self._r, self._r_x, continuity=self._continuity,
                         c1_nodes=self._c1_nodes)

    def __repr__(self) -> str:
        return f"BeamMesh(Beam3243, {self.n_elements} elements, x in [{self._x[0]:g}, {self._x[-1]:g}])"

    # ------------------------------------------------------------------ evaluation
    def _eval(self, x, der: int, field: int) -> NDArray[np.float64]:
        if isinstance(der, bool) or der not in range(4):
            raise MeshError(f"der must be an integer 0..3, got {der!r}")
        flat, shape = self._params(x)
        out = np.empty((flat.size, 3))
        _beam_kernels._beam_eval(self._x0, self._lens, self._coords, flat, int(der), field, out)
        return out.reshape(shape + (3,))

    def evaluate(self, x: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Centreline position (or its ``der``-th x-derivative, 0..3) at ``x`` (...,) -> (..., 3)."""
        return self._eval(x, der, 0)

    def evaluate_gradient(self, x: ArrayLike, which: str, der: int = 0) -> NDArray[np.float64]:
        """Cross-section gradient field ``r_y(x)`` (``which="y"``) or ``r_z(x)`` (``"z"``).

        Linear interpolation of the nodal vectors within each element (or its x-derivative,
        ``der`` 0 or 1); shape ``(..., 3)``.
        """
        if which not in ("y", "z"):
            raise MeshError(f"which must be 'y' or 'z', got {which!r}")
        return self._eval(x, der, 1 if which == "y" else 2)

    def evaluate_point(self, x: ArrayLike, y: ArrayLike, z: ArrayLike) -> NDArray[np.float64]:
        """Position ``r(x) + y r_y(x) + z r_z(x)`` of material points (broadcast) -> (..., 3)."""
        x, y, z = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, z)))
        return self.evaluate(x) + y[..., None] * self.evaluate_gradient(x, "y") + z[..., None] * \
            self.evaluate_gradient(x, "z")

    def evaluate_element(self, elem, xi, der: int = 0):
        """Centreline inside elements ``elem`` at local ``xi`` in ``[0, 1]`` (each element's
        own polynomial, also at its ends: the one-sided values at nodes and joints), as
        :meth:`ancf.CableMesh.evaluate_element` of :meth:`centreline`."""
        return self.centreline().evaluate_element(elem, xi, der)

    def to_bspline(self) -> dict:
        """Exact B-splines of the beam's fields, with the mesh's parameter ``x``.

        Returns
        -------
        dict
            ``"r"``: the centreline, cubic (:func:`ancf.to_bspline` of :meth:`centreline`):
            interior knots at the nodes with multiplicity ``3 - c``, ``c`` the centreline's
            recorded continuity (:attr:`continuity`; simple knots where it is C2, as after
            ``Model(c2=True)``, double at :attr:`c1_nodes`). ``"r_y"``, ``"r_z"``: the
            cross-section vector fields, degree 1 with a simple knot at every interior node
            (they are linear in each element and C0 at the nodes), control points the nodal
            vectors. All ``scipy.interpolate.BSpline`` with ``c`` of shape ``(n_ctrl, 3)``;
            evaluating a spline and the mesh at the same ``x`` gives the same vector.

        Examples
        --------
        >>> b = BeamMesh.straight(1.0, 2).to_bspline()
        >>> b["r_z"](0.3).round(12).tolist(), b["r"].k, b["r"].t.tolist()
        ([0.0, 0.0, 1.0], 3, [0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0])
        """
        from scipy.interpolate import BSpline

        from ancf.bspline import to_bspline

        t = np.concatenate([[self._x[0]], self._x, [self._x[-1]]])
        return {"r": to_bspline(self.centreline()), "r_y": BSpline(t, self._r_y.copy(), 1),
                "r_z": BSpline(t, self._r_z.copy(), 1)}

    def curvature(self, x):
        """Centreline curvature (:meth:`CableMesh.curvature` of :meth:`centreline`)."""
        return self.centreline().curvature(x)

    def torsion(self, x):
        """Centreline torsion (of :meth:`centreline`)."""
        return self.centreline().torsion(x)

    def frenet(self, x):
        """Centreline Frenet frames (of :meth:`centreline`)."""
        return self.centreline().frenet(x)

    def length(self) -> float:
        """Centreline length [m]."""
        return self.centreline().length()

    def arc_length(self, x):
        """Centreline arc length from ``x[0]`` [m]."""
        return self.centreline().arc_length(x)

    def closest_point(self, points):
        """Closest centreline points (of :meth:`centreline`)."""
        return self.centreline().closest_point(points)


def _clamp_rows(model, i: int) -> list:
    """Constraint rows ``(dofs, coefficients, value)`` of the beam-theory clamp of node ``i``
    (``Model.clamp(i, section="free")``): ``r`` fixed; ``n_k . r_x = 0`` for the two
    normals ``n_k`` of the reference slope ``t0``; the section rotation fixed by
    ``t0 . r_y = t0 . r_y0``, ``t0 . r_z = t0 . r_z0`` (bending) and
    ``e_z0 . r_y - e_y0 . r_z = e_z0 . r_y0 - e_y0 . r_z0`` (twist), ``e_y0``, ``e_z0`` the
    unit reference section vectors. Free: ``|r_x|`` and the section's stretches and in-plane
    shear, so the clamp does not restrain the Poisson contraction (with every gradient fixed
    the axial pull of Chrono's check converges only as ``1/n``: 0.957, 0.978, 0.989 of
    ``F L / (E A)`` at 4, 8, 16 elements). For the structural formulation the slope rows are
    left out: ``r_x`` is free, so the beam can shear at the wall (Timoshenko's clamp)."""
    mesh = model.mesh
    k = mesh.dofs_per_node
    q = mesh.q
    rows = []
    for c in range(3):
        rows.append((np.array([i * k + c]), np.array([1.0]), float(q[i * k + c])))
    t0 = mesh.r_x[i] / np.linalg.norm(mesh.r_x[i])
    ey = mesh.r_y[i] / np.linalg.norm(mesh.r_y[i])
    ez = mesh.r_z[i] / np.linalg.norm(mesh.r_z[i])
    n1 = np.cross(t0, ez)
    n1 /= np.linalg.norm(n1)
    n2 = np.cross(t0, n1)
    dx, dy, dz = (np.arange(3) + i * k + 3 * v for v in (1, 2, 3))
    structural = getattr(model.beam_options, "formulation", "continuum") == "structural"
    for nv in (n1, n2) if not structural else ():  # a structural beam shears at the clamp
        rows.append((dx, nv, 0.0))
    rows.append((dy, t0, float(t0 @ mesh.r_y[i])))
    rows.append((dz, t0, float(t0 @ mesh.r_z[i])))
    rows.append((np.concatenate([dy, dz]), np.concatenate([ez, -ey]),
                 float(ez @ mesh.r_y[i] - ey @ mesh.r_z[i])))
    return rows


# ---------------------------------------------------------------------- options and system
@dataclass(frozen=True)
class BeamOptions:
    """Formulation options of a beam :class:`ancf.Model` (``Model(..., beam=BeamOptions())``).

    The default is the structural formulation; ``BeamOptions(formulation="continuum")`` is
    the St. Venant-Kirchhoff continuum.

    Parameters
    ----------
    formulation : {"structural", "continuum"}
        Elastic force (see :mod:`ancf.beam`): the Simo-Reissner-type structural beam
        (default: a beam model, converges to Reissner's solution, ~100 times more accurate
        per coordinate than Exudyn's ObjectANCFBeam on the large-deflection cantilever), or
        the St. Venant-Kirchhoff continuum with the locking remedies below.
    structural_strains : {"enhanced", "plain"}
        Structural only: the assumed shear from the nodal slopes and the bending curvature
        enhanced by the slope bubble (default), or shear from ``r_x`` and curvature from
        the section vectors alone.
    structural_axial : {"assumed", "gauss"}
        Structural only: the axial strain as the quadratic through its nodal values and its
        element mean (default, no membrane locking), or at the Gauss points.
    section_penalty : float
        Structural only: stiffness factor of the section's stretches (``E A``) and shear
        (``G A``) at the nodes (default 1; the strains do not depend on them to first order).
    poisson : {"split", "none"}
        Continuum only: Poisson-locking remedy, the elasticity split, or none.
    shear : {"timoshenko", "continuum"}
        Shear factors ``k_y``, ``k_z`` and the Saint-Venant torsion constant ``J`` of the
        section, or ``k = 1`` and ``G I_p`` (continuum: also plain continuum shear at the
        volume points instead of the centreline shear with the torsion factor
        ``k_t = J / (I_y + I_z)``).
    axial_points : int
        Gauss points along the axis for the volume terms (default 3).
    shear_points : int
        Gauss points along the axis for the transverse shear (default 2, reduced: the
        constraints of a thin beam match the linear section rotation, no shear locking).
    shear_blend : float or None
        Stabilisation of the reduced shear rule (default 0.3): the share
        ``theta = 1 / (1 + c k G A L_e^2 / (E I))`` (``c = shear_blend``) of the full
        ``shear_points + 1`` rule, per element and bending direction. The plain 2-point rule
        leaves a zero-energy mode (a transverse slope bubble ``xi^2 - xi + 1/6`` with the
        nodal positions fixed); ``theta`` gives it a bending-scale stiffness (no locking for
        slender elements) and turns to the full rule for stocky ones. ``None``: the plain rule.
    section_points : int
        Continuum: Gauss points per direction over the equivalent rectangle (default 3: exact).

    Notes
    -----
    ``axial_points`` applies to both formulations; ``shear_points``, ``shear_blend``,
    ``section_points`` and ``poisson`` to the continuum only.

    Examples
    --------
    >>> import ancf
    >>> sec = ancf.Section.rectangle(0.2, 0.4, E=2.07e11, nu=0.3, rho=1.0)
    >>> tips = []
    >>> for opts in (BeamOptions(), BeamOptions(formulation="continuum"),
    ...              BeamOptions(formulation="continuum", poisson="none")):
    ...     m = ancf.Model(BeamMesh.straight(2.0, 8), sec, beam=opts).clamp(0)
    ...     res = ancf.solve_static(m.end_moment(-1, (0.0, 2e6, 0.0)), steps=1)
    ...     tips.append(round(float(-res.mesh.r[-1, 2] / (2e6 * 4 / (2 * sec.E * sec.I_y))), 3))
    >>> tips  # tip deflection / beam theory: Poisson locking of the continuum without the split
    [1.0, 1.0, 0.743]
    """

    poisson: str = "split"
    shear: str = "timoshenko"
    axial_points: int = 3
    shear_points: int = 2
    shear_blend: float | None = 0.3
    section_points: int = 3
    formulation: str = "structural"
    structural_strains: str = "enhanced"
    structural_axial: str = "assumed"
    section_penalty: float = 1.0

    def __post_init__(self):
        if self.structural_axial not in ("assumed", "gauss"):
            raise ParameterError(f"structural_axial must be 'assumed' or 'gauss', got {self.structural_axial!r}")
        if self.structural_strains not in ("enhanced", "plain"):
            raise ParameterError(f"structural_strains must be 'enhanced' or 'plain', got {self.structural_strains!r}")
        if self.formulation not in ("continuum", "structural"):
            raise ParameterError(f"formulation must be 'continuum' or 'structural', got {self.formulation!r}")
        if (isinstance(self.section_penalty, bool) or not isinstance(self.section_penalty, (int, float))
                or not np.isfinite(self.section_penalty) or self.section_penalty <= 0):
            raise ParameterError(f"section_penalty must be a positive number, got {self.section_penalty!r}")
        if self.poisson not in ("split", "none"):
            raise ParameterError(f"poisson must be 'split' or 'none', got {self.poisson!r}")
        if self.shear not in ("timoshenko", "continuum"):
            raise ParameterError(f"shear must be 'timoshenko' or 'continuum', got {self.shear!r}")
        if self.shear_blend is not None and (isinstance(self.shear_blend, bool) or not np.isfinite(
                self.shear_blend) or self.shear_blend <= 0):
            raise ParameterError(f"shear_blend must be positive or None, got {self.shear_blend!r}")
        for k in ("axial_points", "shear_points", "section_points"):
            v = getattr(self, k)
            if isinstance(v, bool) or int(v) != v or not 1 <= v <= 10:
                raise ParameterError(f"{k} must be an integer 1..10, got {v!r}")


@dataclass(frozen=True)
class ElasticBeam:
    """Element data of the beam's elastic force (:func:`ancf._beam_kernels._beam_elastic`)."""

    Hv: NDArray[np.float64]
    Wv: NDArray[np.float64]
    Hc: NDArray[np.float64]
    Wc: NDArray[np.float64]
    Hs: NDArray[np.float64]
    Ws: NDArray[np.float64]
    Wsz: NDArray[np.float64]
    E: float
    G: float
    Dv: NDArray[np.float64]
    k_y: float
    k_z: float
    k_t: float
    split: bool
    damping_axial: float = 0.0
    damping_bending: float = 0.0


@dataclass(frozen=True)
class StructuralBeam:
    """Element data of the structural (Reissner-type) elastic force
    (:func:`ancf._beam_kernels._beam_structural`): input-vector coefficients ``Nin``
    (ne, np, 8, 8), inverse reference stretches ``inv_j`` and weights ``W`` (ne, np),
    reference strains ``eps0`` (ne, np, 9), section stiffnesses ``kmod`` (9,) and the strain
    term table ``terms`` (see :func:`_structural_terms`)."""

    Nin: NDArray[np.float64]
    inv_j: NDArray[np.float64]
    C: NDArray[np.float64]
    W: NDArray[np.float64]
    eps0: NDArray[np.float64]
    kmod: NDArray[np.float64]
    terms: tuple
    damping_axial: float = 0.0
    damping_bending: float = 0.0


# input vectors of the structural strains (ancf._beam_kernels._N_IN)
_RX, _RL, _D2, _D3, _D2P, _D3P, _B, _BP = range(8)


def _structural_terms(assumed_shear: bool, enhanced: bool) -> tuple:
    """Term table ``(type, strain, coef, scaled, u, v, w)`` of the 9 structural strains:
    type 0 ``coef X_u . X_v``, type 1 ``coef X_u . (X_v x X_w)``; ``scaled`` terms carry one
    ``x`` derivative and are divided by the reference stretch ``|r0_x|``. Strains (up to
    constants, which cancel against the reference): 0 axial, 1-2 shear, 3 torsion, 4-5
    bending, 6-8 section stretches and section shear (see :mod:`ancf.beam`)."""
    # (type, strain, coef, scaled, u, v, w, power of 1/|d2|, power of 1/|d3|)
    t = [(1, 0, 1.0, 1, _RX, _D2, _D3, 1, 1)]
    rs = _RL if assumed_shear else _RX
    t += [(0, 1, 1.0, 1, rs, _D2, 0, 1, 0), (0, 2, 1.0, 1, rs, _D3, 0, 0, 1)]
    t += [(0, 3, 0.5, 1, _D3, _D2P, 0, 1, 1), (0, 3, -0.5, 1, _D2, _D3P, 0, 1, 1)]
    t += [(1, 4, 1.0, 1, _D2, _D3, _D3P, 1, 2), (1, 5, -1.0, 1, _D2, _D3, _D2P, 2, 1)]
    if enhanced:
        t += [(0, 4, -1.0, 1, _BP, _D3, 0, 0, 1), (0, 4, -1.0, 1, _B, _D3P, 0, 0, 1),
              (0, 5, 1.0, 1, _BP, _D2, 0, 1, 0), (0, 5, 1.0, 1, _B, _D2P, 0, 1, 0)]
    t += [(0, 6, 0.5, 0, _D2, _D2, 0, 0, 0), (0, 7, 0.5, 0, _D3, _D3, 0, 0, 0),
          (0, 8, 1.0, 0, _D2, _D3, 0, 0, 0)]
    cols = list(zip(*t))
    return (np.array(cols[0], dtype=np.int64), np.array(cols[1], dtype=np.int64),
            np.array(cols[2], dtype=float), np.array(cols[3], dtype=np.bool_),
            np.array(cols[4], dtype=np.int64), np.array(cols[5], dtype=np.int64),
            np.array(cols[6], dtype=np.int64), np.array(cols[7], dtype=float),
            np.array(cols[8], dtype=float))


def _structural_data(model, opts: BeamOptions) -> StructuralBeam:
    mesh = model.mesh
    sec = model.section
    E = sec.E
    if sec.G is None and sec.nu is None:
        raise ParameterError("a beam section needs Poisson's ratio nu (or G)")
    G = sec.G if sec.G is not None else E / (2.0 * (1.0 + sec.nu))
    A, Iy, Iz = sec.A, sec.I_y, sec.I_z
    timo = opts.shear == "timoshenko"
    ky, kz = (sec.k_y, sec.k_z) if timo else (1.0, 1.0)
    J = sec.J if (timo and sec.J is not None) else Iy + Iz
    p = float(opts.section_penalty)
    kmod = np.array([E * A, ky * G * A, kz * G * A, G * J, E * Iy, E * Iz, p * E * A, p * E * A, p * G * A])
    enh = opts.structural_strains == "enhanced"
    terms = _structural_terms(assumed_shear=enh, enhanced=enh)
    L = mesh.element_lengths
    ne = L.size
    xg, wg = _gauss01(opts.axial_points)
    # the bending/shear/axial strains at the Gauss points, the section strains at the nodes
    xs = np.concatenate([xg, [0.0, 1.0]])
    npt = xs.size
    Nin = np.zeros((ne, npt, 8, 8))
    a1 = np.empty(8)
    a2 = np.empty(8)
    Lu, inv = np.unique(L, return_inverse=True)
    Nu = np.zeros((Lu.size, npt, 8, 8))
    for u, Le in enumerate(Lu):  # set-up only, once per distinct element length
        for i, x in enumerate(xs):
            _gb.beam3243_axial(float(x), float(Le), 1, a1)
            _gb.beam3243_axial(float(x), float(Le), 2, a2)
            N = Nu[u, i]
            for k in (0, 1, 4, 5):
                N[_RX, k] = a1[k]
            N[_RL, 1], N[_RL, 5] = 1.0 - x, x
            N[_D2, 2], N[_D2, 6] = 1.0 - x, x
            N[_D3, 3], N[_D3, 7] = 1.0 - x, x
            N[_D2P, 2], N[_D2P, 6] = -1.0 / Le, 1.0 / Le
            N[_D3P, 3], N[_D3P, 7] = -1.0 / Le, 1.0 / Le
            N[_B] = N[_RX] - N[_RL]
            for k in (0, 1, 4, 5):
                N[_BP, k] = a2[k]
            N[_BP, 1] += 1.0 / Le
            N[_BP, 5] -= 1.0 / Le
    Nin[:] = Nu[inv.ravel()]
    rx0 = np.einsum("epk,eka->epa", Nin[:, :, _RX], mesh._coords)
    j0 = np.linalg.norm(rx0, axis=2)
    if not (j0 > 0).all():
        raise MeshError("the beam's reference slope r_x vanishes at a quadrature point")
    inv_j = 1.0 / j0
    ng = xg.size
    # assumed strains at the samples k (0..ng-1 the Gauss points, ng, ng + 1 the nodes) from
    # the point strains: C[c, k, p]; the section strains at the nodes, the others at the Gauss
    # points; the axial strain (``axial="assumed"``) is the quadratic through its nodal values
    # with the element mean of the Gauss rule
    C = np.zeros((9, npt, npt))
    for c in range(9):
        C[c] = np.eye(npt)
    if opts.structural_axial == "assumed":
        Ca = np.zeros((npt, npt))
        for k, x in enumerate(xg):
            bub = 6.0 * x * (1.0 - x)
            Ca[k, ng] = (1.0 - x) - 0.5 * bub
            Ca[k, ng + 1] = x - 0.5 * bub
            Ca[k, :ng] = bub * wg
        C[0] = Ca
    W = np.zeros((ne, npt, 9))
    W[:, :ng, :6] = (wg[None, :] * L[:, None] * j0[:, :ng])[:, :, None] * kmod[None, None, :6]
    W[:, ng:, 6:] = (0.5 * L[:, None] * j0[:, ng:])[:, :, None] * kmod[None, None, 6:]
    eps_p = np.zeros((ne, npt, 9))
    # point strains of the reference, then its assumed strains (a curved reference is stress-free)
    _beam_kernels._structural_reference(np.ascontiguousarray(mesh._coords), Nin, np.ascontiguousarray(inv_j),
                                        *terms, eps_p)
    eps0 = np.einsum("ckp,epc->ekc", C, eps_p)
    el = StructuralBeam(np.ascontiguousarray(Nin), np.ascontiguousarray(inv_j), np.ascontiguousarray(C),
                        np.ascontiguousarray(W), np.ascontiguousarray(eps0), kmod, terms)
    return el


def _gauss01(n: int):
    x, w = np.polynomial.legendre.leggauss(int(n))
    return (x + 1.0) / 2.0, w / 2.0


def _elastic_data(model, opts: BeamOptions) -> ElasticBeam:
    mesh = model.mesh
    sec = model.section
    if sec.nu is None and sec.G is None:
        raise ParameterError("a beam section needs Poisson's ratio nu (or G)")
    E = sec.E
    G = sec.G
    nu = sec.nu if sec.nu is not None else E / (2.0 * G) - 1.0
    if not -1.0 < nu < 0.5:
        raise ParameterError(f"the beam's St. Venant-Kirchhoff material needs nu in (-1, 0.5), got {nu}")
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    Dn = lam * np.ones((3, 3)) + 2.0 * mu * np.eye(3)
    Dv = Dn - E * np.eye(3)
    A, Iy, Iz = sec.A, sec.I_y, sec.I_z
    by, bz = np.sqrt(12.0 * Iz / A), np.sqrt(12.0 * Iy / A)
    gs, gw = np.polynomial.legendre.leggauss(opts.section_points)
    ys = np.repeat(gs * by / 2.0, gs.size)
    zs = np.tile(gs * bz / 2.0, gs.size)
    ws = np.outer(gw, gw).ravel() * A / 4.0
    ref = mesh._coords
    L = mesh.element_lengths
    ne = L.size
    xa, wa = _gauss01(opts.axial_points)
    Hv = np.empty((ne, xa.size, ys.size, 8, 3))
    dv = np.empty((ne, xa.size, ys.size))
    Hc = np.empty((ne, xa.size, 1, 8, 3))
    dc = np.empty((ne, xa.size, 1))
    zero = np.zeros(1)
    try:
        _beam_kernels._point_gradients(L, ref, xa, ys, zs, Hv, dv)
        _beam_kernels._point_gradients(L, ref, xa, zero, zero, Hc, dc)
        blend = opts.shear == "timoshenko" and opts.shear_blend is not None
        if opts.shear == "timoshenko":
            xs, wsx = _gauss01(opts.shear_points)
            if blend:
                xf, wf = _gauss01(opts.shear_points + 1)
                xs = np.concatenate([xs, xf])
        else:
            xs, wsx = xa, wa
        Hs = np.empty((ne, xs.size, 1, 8, 3))
        dsh = np.empty((ne, xs.size, 1))
        _beam_kernels._point_gradients(L, ref, xs, zero, zero, Hs, dsh)
    except ZeroDivisionError:
        raise MeshError("the beam's reference configuration is degenerate (det dr0/dX <= 0 at a "
                        "quadrature point): give independent r_x, r_y, r_z") from None
    Wv = wa[None, :, None] * L[:, None, None] * ws[None, None, :] * dv
    Wc = wa[None, :] * L[:, None] * A * dc[:, :, 0]
    if opts.shear == "timoshenko":
        ky, kz = sec.k_y, sec.k_z
        kt = sec.J / (Iy + Iz) if sec.J is not None else 1.0
    else:
        ky = kz = kt = 1.0
    if blend:  # theta of the full rule per element and direction (docs/beam.md)
        ws_dir = []
        for k_s, I_b in ((ky, Iz), (kz, Iy)):
            theta = 1.0 / (1.0 + opts.shear_blend * k_s * G * A * L**2 / (E * I_b))
            w = np.concatenate([(1.0 - theta)[:, None] * wsx[None, :], theta[:, None] * wf[None, :]], 1)
            ws_dir.append(w * L[:, None] * A * dsh[:, :, 0])
        Ws, Wsz = ws_dir
    else:
        Ws = wsx[None, :] * L[:, None] * A * dsh[:, :, 0]
        Wsz = Ws
    return ElasticBeam(np.ascontiguousarray(Hv), np.ascontiguousarray(Wv),
                       np.ascontiguousarray(Hc[:, :, 0]), np.ascontiguousarray(Wc),
                       np.ascontiguousarray(Hs[:, :, 0]), np.ascontiguousarray(Ws),
                       np.ascontiguousarray(Wsz), float(E), float(G), Dv, float(ky), float(kz), float(kt), opts.poisson == "split")


def _element_forces(el, coords, jac: bool):
    ne = coords.shape[0]
    f = np.empty((ne, 24))
    k = np.empty((ne, 24, 24)) if jac else np.empty((1, 24, 24))
    u = np.empty(ne)
    if isinstance(el, StructuralBeam):
        _beam_kernels._beam_structural(np.ascontiguousarray(coords), el.Nin, el.inv_j, el.C, el.W, el.eps0,
                                       *el.terms, bool(jac), f, k, u)
        return f, (k if jac else None), u
    _beam_kernels._beam_elastic(np.ascontiguousarray(coords), el.Hv, el.Wv, el.Hc, el.Wc, el.Hs,
                                el.Ws, el.Wsz, el.E, el.G, el.Dv, el.k_y, el.k_z, el.k_t, el.split, bool(jac),
                                f, k, u)
    return f, (k if jac else None), u


class BeamSystem(System):
    """The :class:`ancf.System` of a beam model: the same reduction ``q = q_p + T d``,
    residual, band tangent and consistent mass, with the beam's elastic force. The residual,
    tangent, static Newton iterations and generalised-alpha loop are the cables' numba kernels
    (:func:`ancf._kernels._system_eval`, :func:`ancf._kernels._ga_run`) with the beam's
    element data as their optional beam arguments ``bs``, ``bc``.

    Contributions: :class:`ElasticBeam`, the dead loads (point forces, gravity ``rho A g``,
    distributed) and the moments. A moment ``M`` (global, dead) at a node works on the
    cross-section ``e2 = r_y``, ``e3 = r_z`` (the end face on which the tractions act, not
    the centreline slope, which differs by the shear angle), as the linear end-face traction
    of beam theory: bending ``sigma_xx`` linear in ``y``, ``z`` and the warping-free torsion
    shear ``tau = c (-z, y)``. Its virtual work ``int t . (y delta e2 + z delta e3) dA``
    gives, with ``e1 = e2 x e3``,

    ``Q2 = M x e2 - beta (M . e1) e3``, ``Q3 = M x e3 + alpha (M . e1) e2``,
    ``alpha = I_z / (I_y + I_z)``, ``beta = I_y / (I_y + I_z)``,

    whose work for a rigid rotation ``delta theta`` of an orthonormal section is exactly
    ``M . delta theta``. The torque is shared between ``e2`` and ``e3`` in the proportion of
    the section's own torsional stresses, so it does not distort the section (an equal split
    does, and a 0.2 x 0.4 section then twists 1 % too much at 32 elements). Exact derivative
    in the tangent (:func:`ancf._beam_kernels._section_moments`).

    Examples
    --------
    >>> import ancf
    >>> from ancf.beam import BeamMesh
    >>> sec = ancf.Section.rectangle(0.1, 0.1, E=2e11, nu=0.3, rho=7800)
    >>> model = ancf.Model(BeamMesh.straight(1.0, 4), sec).clamp(0)
    >>> s = model.system()
    >>> s.n, bool(abs(s.residual(s.project(model.mesh.q))).max() < 1e-12 * sec.EA)
    (54, True)
    """

    def __init__(self, model):
        from ancf import forces
        from ancf.model import Model

        if not isinstance(model, Model) or not isinstance(model.mesh, BeamMesh):
            raise ParameterError("BeamSystem needs an ancf.Model of a BeamMesh")
        self._set_reduction(model)
        mesh = model.mesh
        sec = model.section
        if sec.damping_axial or sec.damping_bending:
            raise ParameterError(
                f"the beam has no strain-rate damping: damping_axial = {sec.damping_axial:g}, "
                f"damping_bending = {sec.damping_bending:g} (use a cable, or Rayleigh damping "
                "outside the element)")
        self.options = model.beam_options
        structural = self.options.formulation == "structural"
        self.elastic = (_structural_data(model, self.options) if structural
                        else _elastic_data(model, self.options))
        self.joints = model.kink_joints
        self.dead = DeadLoads(forces._dead_loads(model))
        k = mesh.dofs_per_node
        md = [[i * k + 6 + c for c in range(6)] for i, _ in model.end_moments]
        mM = [np.asarray(M, dtype=float) for _, M in model.end_moments]
        self.moments = EndMoments(np.array(md, dtype=np.int64).reshape(-1, 6),
                                  np.array(mM, dtype=float).reshape(-1, 3))
        self.contributions = [self.elastic, self.dead, self.moments]
        self.F_dead_r = self.reduce(self.dead.F)
        self._mass_e = None
        self._mass_band = None
        # the share of the torque between e2 and e3 (see above); a structural beam carries it
        # by the rotation of its directors alone: an equal share, no work on the section shear
        ip = sec.I_y + sec.I_z
        share = (0.5, 0.5) if structural else (sec.I_z / ip, sec.I_y / ip)
        el = self.elastic
        if structural:
            self._beam = (share + (el.Nin, el.inv_j, el.C, el.W, el.eps0) + tuple(el.terms), None)
        else:
            self._beam = (None, share + (el.Hv, el.Wv, el.Hc, el.Wc, el.Hs, el.Ws, el.Wsz, el.E,
                                         el.G, el.Dv, el.k_y, el.k_z, el.k_t, el.split))
        # the cable arguments of the kernels, unused; the shape tables None, which prunes the
        # cable code from the beam's kernels before typing (see ancf._kernels._system_eval)
        ne = mesh.n_elements
        self._cable_none = (0, np.zeros(0), None, np.zeros(0), np.zeros((ne, 0, 0)),
                            None, np.zeros(0),
                            np.zeros(0), 0.0, 0.0, np.zeros((ne, 0)), np.zeros((ne, 0, 3)),
                            None, np.zeros((0, 3, 3)), np.zeros(0))  # ... and no kink joints

    def _plain(self, prune: bool) -> bool:
        return False  # never: one beam specialisation per formulation, static or dynamic

    def _args(self, prune: bool = True):
        # the moments always as an array (empty without moments): one beam specialisation
        # of the kernels per formulation, with or without moments
        m = self.moments
        return (self.q_p, self.indptr, self.indices, self.data, self.edofs, self.lens,
                *self._cable_none, m.dofs, m.moments, self.F_dead_r)

    def _beam_args(self):
        return self._beam

    def element_mass(self) -> NDArray[np.float64]:
        """Consistent element mass ``rho int_V S^T S dV`` (ne, 24, 24), exact for the
        straight section: axial factors ``L int a_k a_l dxi`` times ``A``, ``I_z`` or ``I_y``
        for the ``1``, ``y``, ``z`` monomials (rotary inertia of the section included)."""
        if self._mass_e is None:
            sec = self.model.section
            L = self.mesh.element_lengths
            mono = np.array(_gb.MONOMIAL)
            fac = np.array([sec.A, sec.I_z, sec.I_y])[mono]
            same = mono[:, None] == mono[None, :]
            sf = np.where(same, fac[:, None], 0.0)
            buf = np.empty((8, 8))
            Me = np.empty((L.size, 8, 8))
            for e, Le in enumerate(L):  # set-up only, once per model
                _gb.beam3243_axial_mass(float(Le), buf)
                Me[e] = buf * sf
            Me *= sec.rho
            self._mass_e = np.ascontiguousarray(
                np.einsum("eij,ab->eiajb", Me, np.eye(3)).reshape(L.size, 24, 24))
        return self._mass_e

    def __repr__(self) -> str:
        return f"BeamSystem({self.n} free coordinates, band {self.kl}/{self.ku}, {len(self.moments)} moments)"


def beam_element_forces(model, q: ArrayLike, jacobian: bool = True):
    """Elastic forces ``dU_e/dq_e`` (ne, 24), stiffness ``d2U_e/dq_e^2`` (ne, 24, 24) or None,
    and strain energies (ne,) of all elements of a beam model at full coordinates ``q``.

    Examples
    --------
    >>> import ancf
    >>> sec = ancf.Section.rectangle(0.1, 0.2, E=1e9, nu=0.3, rho=1.0)
    >>> model = ancf.Model(BeamMesh.straight(1.0, 2), sec)
    >>> f, k, u = beam_element_forces(model, model.mesh.q)
    >>> bool(abs(f).max() < 1e-12 * sec.EA), k.shape
    (True, (2, 24, 24))
    """
    sys_ = model.system() if not isinstance(model, BeamSystem) else model
    if not isinstance(sys_, BeamSystem):
        raise ParameterError("beam_element_forces needs a beam model")
    q = _real_array("q", q)
    if q.shape != (sys_.mesh.n_dofs,) or not np.isfinite(q).all():
        raise ParameterError(f"q must be a finite array of shape ({sys_.mesh.n_dofs},), got {q.shape}")
    coords = q[sys_.edofs].reshape(-1, 8, 3)
    return _element_forces(sys_.elastic, coords, jacobian)
