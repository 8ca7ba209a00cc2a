r"""Interpolated rotation fields of rotation-based beam meshes, with the curves C_R and C_r.

A rotation-based (geometrically exact, Simo-Reissner) beam mesh carries nodal positions
:math:`r_k` (n, 3) and nodal rotations :math:`R_k` (n, 3, 3) (columns ``t, j, k``, tangent
first) at node parameters ``x`` (n,) and interpolates the two fields independently. In
element ``e`` (length :math:`L`, :math:`\xi \in [0, 1]`) the methods (:data:`METHODS`) are

- ``"euler"``: linear track Euler angles (:func:`ancf.so3.euler_angles`);
- ``"rotvec"``: linear, branch-unwrapped rotation vectors, :math:`R_h = \exp(\theta_h)`
  (total rotations, not objective; Simo & Vu-Quoc 1986, Comput. Methods Appl. Mech. Eng.
  58:79-116);
- ``"slerp"``: the geodesic :math:`R_h = R_1 \exp(\xi \log(R_1^T R_2))`;
- ``"cj"``: Crisfield & Jelenić (1999, Proc. R. Soc. Lond. A 455:1125-1147):
  :math:`R_h = R_r \exp(\sum_k N_k \Psi_k)`, :math:`\Psi_k = \log(R_r^T R_k)`,
  :math:`R_r = R_I \exp(\tfrac12 \log(R_I^T R_J))` from the middle node(s); 3-node
  quadratic elements with ``nodes_per_element=3``;
- ``"hermite"`` (alias ``"higher"``): cubic Hermite in exponential coordinates of the first
  node, :math:`R_h = R_1 \exp(p(\xi))`, :math:`p(0) = 0`, :math:`p(1) = \Phi`,
  :math:`p'(0) = L\omega_1`, :math:`p'(1) = J_r(\Phi)^{-1} L\omega_2` (Park & Ravani 1997,
  ACM Trans. Graph. 16:277-295), with nodal body curvatures :math:`[\omega] = R^T R'`.

The body curvature is :math:`\omega_h = J_r(p)\, p' / L`. :math:`C_R(x) = r_e + \int_{x_e}^{x}
R_h e_1\,ds` is the integrated director, :math:`C_r` the interpolated displacement (chord,
cubic Hermite, or SE(3) helicoidal); Shabana 2010 (J. Comput. Nonlinear Dyn. 5:044501) on the
non-uniqueness. Rationale and measurements: ``docs/rotation.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ancf._interpolate import interpolate
from ancf.errors import MeshError, ParameterError
from ancf.mesh import CableMesh
from ancf.so3 import (
    _euler_omega,
    _exp,
    _exp_e1,
    _jl,
    _jl_inv,
    _jr,
    _jr_inv,
    _log,
    as_frames,
    euler_angles,
    frames_from_euler,
)

__all__ = ["METHODS", "RotationField", "rotation_field"]

#: Rotation interpolations of :class:`RotationField`.
METHODS = ("euler", "rotvec", "slerp", "cj", "hermite")
_ALIASES = {"higher": "hermite"}

def _as_points(name: str, a: ArrayLike, n: int) -> NDArray[np.float64]:
    p = np.asarray(a, dtype=float)
    if p.shape != (n, 3):
        raise ParameterError(f"{name} must have shape ({n}, 3), got {p.shape}")
    if not np.isfinite(p).all():
        i = int(np.argmax(~np.isfinite(p).all(axis=1)))
        raise ParameterError(f"{name}[{i}] is not finite: {p[i].tolist()}")
    return p.copy()


def _as_nodes(x: ArrayLike) -> NDArray[np.float64]:
    xa = np.asarray(x, dtype=float)
    if xa.ndim != 1 or xa.size < 2:
        raise MeshError(f"x must be 1-D with at least 2 node parameters, got shape {xa.shape}")
    if not np.isfinite(xa).all():
        raise MeshError(f"node parameter {float(xa[~np.isfinite(xa)][0])!r} is not finite")
    d = np.diff(xa)
    if (d <= 0).any():
        i = int(np.argmax(d <= 0))
        raise MeshError(
            f"node parameters must be strictly increasing (element lengths > 0): "
            f"x[{i + 1}] = {float(xa[i + 1])!r} after x[{i}] = {float(xa[i])!r}"
        )
    return xa.copy()


def _lagrange(nodes: NDArray, xi: NDArray) -> tuple[NDArray, NDArray]:
    """Lagrange basis on element nodes ``nodes`` (m, p+1) at ``xi`` (m,): N, dN/dxi (m, p+1)."""
    m, k = nodes.shape
    N = np.ones((m, k))
    dN = np.zeros((m, k))
    for a in range(k):
        for b in range(k):
            if b == a:
                continue
            den = nodes[:, a] - nodes[:, b]
            N[:, a] *= (xi - nodes[:, b]) / den
        for c in range(k):  # derivative: sum over the factor differentiated
            if c == a:
                continue
            term = 1.0 / (nodes[:, a] - nodes[:, c])
            for b in range(k):
                if b not in (a, c):
                    term = term * (xi - nodes[:, b]) / (nodes[:, a] - nodes[:, b])
            dN[:, a] += term
    return N, dN


# ===================================================================== the field
class RotationField:
    r"""Interpolated rotation field of a rotation-based beam mesh, with :math:`C_R` and :math:`C_r`.

    Parameters
    ----------
    x : (n,) float
        Node parameters (reference arc length), strictly increasing.
    r : (n, 3) float
        Nodal positions.
    frames : (n, 3, 3) float or (n, 4) float
        Nodal rotations (frames with the tangent director first), or scalar-last unit
        quaternions.
    method : str
        One of :data:`METHODS` (``"higher"`` is an alias of ``"hermite"``).
    omega : (n, 3) float, optional
        Nodal body curvature vectors :math:`\omega_k`, :math:`[\omega] = R^T dR/dx`, used by
        ``"hermite"``; estimated from the nodal rotations when omitted.
    nodes_per_element : {2, 3}
        3 only for ``"cj"`` (quadratic Crisfield-Jelenic element over nodes ``2e, 2e+1,
        2e+2``; needs an odd number of nodes).

    Notes
    -----
    The relative rotation between the nodes of an element must stay below pi: SLERP,
    Crisfield-Jelenic and the Hermite take the principal logarithm (the shorter way round),
    the Euler angles and rotation vectors are unwrapped to the nearest branch.
    :math:`C_R` is integrated by Gauss-Legendre quadrature of :math:`R_h e_1` from each
    element's first node (``quadrature`` points on ``[x_e, x]``), vectorised over all
    stations. The closure gap of element ``e`` is :math:`|C_R(x_{e+1}^-) - r_{e+1}|`.

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.rotation import RotationField, circular_arc
    >>> arc = circular_arc(1.0, np.pi / 2)
    >>> x = np.linspace(0, arc.length, 3)
    >>> f = RotationField(x, arc.position(x), arc.frame(x), "slerp")
    >>> bool(f.closure_gap() < 1e-14)
    True
    """

    def __init__(
        self,
        x: ArrayLike,
        r: ArrayLike,
        frames: ArrayLike,
        method: str = "slerp",
        omega: ArrayLike | None = None,
        nodes_per_element: int = 2,
    ) -> None:
        method = _ALIASES.get(method, method)
        if method not in METHODS:
            raise ParameterError(
                f"unknown rotation interpolation {method!r}; expected one of {METHODS}"
            )
        self._x = _as_nodes(x)
        n = self._x.size
        self._r = _as_points("r", r, n)
        R = as_frames(frames)
        if R.shape[0] != n:
            raise ParameterError(f"frames must have {n} entries (one per node), got {R.shape[0]}")
        self._R = R
        if nodes_per_element not in (2, 3):
            raise ParameterError(f"nodes_per_element must be 2 or 3, got {nodes_per_element!r}")
        if nodes_per_element == 3 and method != "cj":
            raise ParameterError(
                f"nodes_per_element=3 is defined for method 'cj' only, not {method!r}"
            )
        if nodes_per_element == 3 and n % 2 == 0:
            raise MeshError(f"a mesh of 3-node elements needs an odd number of nodes, got {n}")
        self._method = method
        p = nodes_per_element - 1
        first = np.arange(0, n - 1, p)
        self._conn = first[:, None] + np.arange(p + 1)[None, :]
        self._x0 = self._x[first]
        self._len = self._x[self._conn[:, -1]] - self._x0
        self._omega = None
        if omega is not None:
            self._omega = _as_points("omega", omega, n)
        self._setup()

    # --------------------------------------------------------------- construction
    def _setup(self) -> None:
        R, c = self._R, self._conn
        m = self._method
        if m == "euler":
            self._ang = euler_angles(R, unwrap=True)
        elif m == "rotvec":
            th = _log(R)
            for k in range(1, th.shape[0]):  # branch unwrapping along the nodes (once, O(n))
                a = np.linalg.norm(th[k])
                if a < 1e-12:
                    continue
                axis = th[k] / a
                cand = th[k] + 2 * np.pi * np.arange(-2, 3)[:, None] * axis
                th[k] = cand[np.argmin(np.linalg.norm(cand - th[k - 1], axis=1))]
            self._theta = th
        elif m in ("slerp", "hermite"):
            Ri, Rj = R[c[:, 0]], R[c[:, -1]]
            self._base = Ri
            self._phi = _log(np.swapaxes(Ri, 1, 2) @ Rj)
            if m == "hermite":
                om = self._omega if self._omega is not None else self._estimate_omega()
                L = self._len[:, None]
                self._m0 = L * om[c[:, 0]]
                self._m1 = _jr_inv(self._phi, L * om[c[:, 1]])
        elif m == "cj":
            k = c.shape[1]
            I, J = c[:, (k - 1) // 2], c[:, k // 2]
            RI, RJ = R[I], R[J]
            half = 0.5 * _log(np.swapaxes(RI, 1, 2) @ RJ)
            self._base = RI @ _exp(half)
            bt = np.swapaxes(self._base, 1, 2)
            self._psi = np.stack([_log(bt @ R[c[:, a]]) for a in range(k)], axis=1)
            self._enodes = (self._x[c] - self._x0[:, None]) / self._len[:, None]

    def _estimate_omega(self) -> NDArray:
        """Nodal curvature vectors from neighbouring relative rotations (second order).

        With :math:`\\phi_k = \\log(R_k^T R_{k+1})/h_k` (the same components in both frames),
        interior :math:`\\omega_k = (h_{k-1}\\phi_k + h_k \\phi_{k-1})/(h_{k-1}+h_k)`; the
        ends use the one-sided three-point formula (linear extrapolation).
        """
        R, x = self._R, self._x
        h = np.diff(x)
        phi = _log(np.swapaxes(R[:-1], 1, 2) @ R[1:]) / h[:, None]
        if phi.shape[0] == 1:
            return np.repeat(phi, 2, axis=0)
        om = np.empty((x.size, 3))
        hl, hr = h[:-1, None], h[1:, None]
        om[1:-1] = (hl * phi[1:] + hr * phi[:-1]) / (hl + hr)
        om[0] = phi[0] + (phi[0] - phi[1]) * h[0] / (h[0] + h[1])
        om[-1] = phi[-1] + (phi[-1] - phi[-2]) * h[-1] / (h[-1] + h[-2])
        return om

    # --------------------------------------------------------------- properties
    @property
    def method(self) -> str:
        return self._method

    @property
    def x(self) -> NDArray[np.float64]:
        return self._x.copy()

    @property
    def r(self) -> NDArray[np.float64]:
        return self._r.copy()

    @property
    def frames(self) -> NDArray[np.float64]:
        return self._R.copy()

    @property
    def n_elements(self) -> int:
        return int(self._conn.shape[0])

    @property
    def element_nodes(self) -> NDArray[np.int64]:
        """(ne, nodes_per_element) node indices of each element."""
        return self._conn.copy()

    @property
    def element_lengths(self) -> NDArray[np.float64]:
        return self._len.copy()

    @property
    def element_starts(self) -> NDArray[np.float64]:
        return self._x0.copy()

    # --------------------------------------------------------------- element kernels
    def _coords(self, e: NDArray, xi: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """Base rotation B (m,3,3) or None, exponential coordinates p and dp/dxi (m, 3)."""
        m = self._method
        if m == "slerp":
            ph = self._phi[e]
            return self._base[e], xi[:, None] * ph, ph
        if m == "rotvec":
            a, b = self._theta[self._conn[e, 0]], self._theta[self._conn[e, 1]]
            return None, a + xi[:, None] * (b - a), b - a
        if m == "cj":
            N, dN = _lagrange(self._enodes[e], xi)
            ps = self._psi[e]
            return self._base[e], np.einsum("mk,mki->mi", N, ps), np.einsum("mk,mki->mi", dN, ps)
        # hermite
        t = xi[:, None]
        h01, h10, h11 = -2 * t**3 + 3 * t**2, t**3 - 2 * t**2 + t, t**3 - t**2
        d01, d10, d11 = -6 * t**2 + 6 * t, 3 * t**2 - 4 * t + 1, 3 * t**2 - 2 * t
        ph, m0, m1 = self._phi[e], self._m0[e], self._m1[e]
        return self._base[e], h01 * ph + h10 * m0 + h11 * m1, d01 * ph + d10 * m0 + d11 * m1

    def _euler_at(self, e: NDArray, xi: NDArray) -> tuple[NDArray, NDArray]:
        a, b = self._ang[self._conn[e, 0]], self._ang[self._conn[e, 1]]
        return a + xi[:, None] * (b - a), b - a

    def _rot(self, e: NDArray, xi: NDArray) -> NDArray:
        if self._method == "euler":
            ang, _ = self._euler_at(e, xi)
            return frames_from_euler(ang)
        B, p, _ = self._coords(e, xi)
        E = _exp(p)
        return E if B is None else B @ E

    def _tan(self, e: NDArray, xi: NDArray) -> NDArray:
        if self._method == "euler":
            ang, _ = self._euler_at(e, xi)
            ps, th = ang[:, 0], ang[:, 1]
            return np.stack([np.cos(th) * np.cos(ps), np.cos(th) * np.sin(ps), np.sin(th)], -1)
        B, p, _ = self._coords(e, xi)
        t = _exp_e1(p)
        return t if B is None else np.einsum("mij,mj->mi", B, t)

    def _om(self, e: NDArray, xi: NDArray) -> NDArray:
        L = self._len[e][:, None]
        if self._method == "euler":
            ang, da = self._euler_at(e, xi)
            return _euler_omega(ang, da / L)
        _, p, dp = self._coords(e, xi)
        return _jr(p, dp) / L

    def _locate(self, x: ArrayLike) -> tuple[NDArray, NDArray, tuple[int, ...]]:
        xa = np.asarray(x, dtype=float)
        shape = xa.shape
        flat = xa.ravel()
        if not np.isfinite(flat).all():
            raise ParameterError(f"parameter {float(flat[~np.isfinite(flat)][0])!r} is not finite")
        lo, hi = self._x[0], self._x[-1]
        tol = 1e-12 * (hi - lo)
        bad = (flat < lo - tol) | (flat > hi + tol)
        if bad.any():
            raise ParameterError(f"parameter {float(flat[bad][0])!r} outside the mesh [{float(lo)!r}, {float(hi)!r}]")
        e = np.clip(np.searchsorted(self._x0, flat, side="right") - 1, 0, self.n_elements - 1)
        xi = np.clip((flat - self._x0[e]) / self._len[e], 0.0, 1.0)
        return e, xi, shape

    def locate(self, x: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """Element index and local coordinate ``xi`` in ``[0, 1]`` of parameters ``x``."""
        e, xi, shape = self._locate(x)
        return e.reshape(shape), xi.reshape(shape)

    # --------------------------------------------------------------- public evaluation
    def rotation(self, x: ArrayLike) -> NDArray[np.float64]:
        """Interpolated rotation :math:`R_h(x)` (..., 3, 3)."""
        e, xi, shape = self._locate(x)
        return self._rot(e, xi).reshape(shape + (3, 3))

    def _element_args(self, e: ArrayLike, xi: ArrayLike):
        """Broadcast and check element indices and local coordinates; flat arrays + shape."""
        e = np.asarray(e, dtype=np.int64)
        xi = np.asarray(xi, dtype=float)
        e, xi = np.broadcast_arrays(e, xi)
        shape = xi.shape
        e, xi = e.ravel(), xi.ravel()
        if (
            ((e < 0) | (e >= self.n_elements)).any()
            or not np.isfinite(xi).all()
            or (xi < 0).any()
            or (xi > 1).any()
        ):
            raise ParameterError("element indices must be in range and xi in [0, 1]")
        return e, xi, shape

    def element_rotation(self, e: ArrayLike, xi: ArrayLike) -> NDArray[np.float64]:
        """:math:`R_h` inside elements ``e`` at local ``xi`` in ``[0, 1]`` (broadcast), (..., 3, 3);
        unlike :meth:`rotation`, an element's own end values are reachable at ``xi = 1``."""
        e, xi, shape = self._element_args(e, xi)
        return self._rot(e, xi).reshape(shape + (3, 3))

    def element_tangent(self, e: ArrayLike, xi: ArrayLike) -> NDArray[np.float64]:
        """Director :math:`R_h e_1` (..., 3) inside elements ``e`` at local ``xi`` (broadcast)."""
        e, xi, shape = self._element_args(e, xi)
        return self._tan(e, xi).reshape(shape + (3,))

    def element_angular_velocity(self, e: ArrayLike, xi: ArrayLike) -> NDArray[np.float64]:
        """Body curvature vector :math:`\\omega_h` (..., 3) inside elements ``e`` at local ``xi``;
        see :meth:`angular_velocity`."""
        e, xi, shape = self._element_args(e, xi)
        return self._om(e, xi).reshape(shape + (3,))

    def element_torsion(
        self, e: ArrayLike, xi: ArrayLike, step: float = 1e-4
    ) -> NDArray[np.float64]:
        """Frenet torsion of :math:`C_R` (...) inside elements ``e`` at local ``xi``; see
        :meth:`torsion`."""
        e, xi, shape = self._element_args(e, xi)
        return self._torsion(e, xi, step).reshape(shape)

    def tangent(self, x: ArrayLike) -> NDArray[np.float64]:
        """Director :math:`R_h(x) e_1` (..., 3), the tangent of :math:`C_R`."""
        e, xi, shape = self._locate(x)
        return self._tan(e, xi).reshape(shape + (3,))

    def angular_velocity(self, x: ArrayLike) -> NDArray[np.float64]:
        r"""Body curvature vector :math:`\omega_h`, :math:`[\omega_h] = R_h^T dR_h/dx` (..., 3).

        Analytic: :math:`J_r(p) p'/L` for exponential coordinates, the Euler-rate formula for
        ``"euler"``. Components: twist :math:`\omega_1`, bending :math:`\omega_2, \omega_3`.
        """
        e, xi, shape = self._locate(x)
        return self._om(e, xi).reshape(shape + (3,))

    def element_centreline(
        self, e: ArrayLike, xi: ArrayLike, quadrature: int = 20
    ) -> NDArray[np.float64]:
        r""":math:`C_R` inside elements ``e`` at local ``xi`` (broadcast), integrated from each
        element's first node: :math:`r_e + L_e \int_0^{\xi} R_h(\eta) e_1\, d\eta`."""
        e, xi, shape = self._element_args(e, xi)
        g, w = np.polynomial.legendre.leggauss(int(quadrature))
        eta = 0.5 * xi[:, None] * (1.0 + g[None, :])
        ee = np.broadcast_to(e[:, None], eta.shape).ravel()
        t = self._tan(ee, eta.ravel()).reshape(eta.shape + (3,))
        integral = np.einsum("mgi,g->mi", t, w) * (0.5 * xi * self._len[e])[:, None]
        return (self._r[self._conn[e, 0]] + integral).reshape(shape + (3,))

    def centreline(self, x: ArrayLike, quadrature: int = 20) -> NDArray[np.float64]:
        """The curve :math:`C_R(x)` (..., 3); see :meth:`element_centreline`."""
        e, xi, shape = self._locate(x)
        return self.element_centreline(e, xi, quadrature).reshape(shape + (3,))

    def element_displacement(
        self, e: ArrayLike, xi: ArrayLike, kind: str = "lagrange", der: int = 0
    ) -> NDArray[np.float64]:
        r"""Displacement interpolation :math:`C_r` inside elements (or its ``der``-th x-derivative).

        ``kind="lagrange"``: Lagrange polynomial through the element's nodal positions (the
        chord for two-node elements). ``kind="hermite"``: cubic Hermite between consecutive
        nodes with the unit directors :math:`R_k e_1` as slopes, i.e. the ANCF ``Cable3``
        curve of the same nodal data. ``kind="helicoidal"``: the position part of the SE(3)
        geodesic :math:`H_1 \exp(\xi \log(H_1^{-1} H_2))` between the nodal placements
        :math:`H_k = (R_k, r_k)` (Borri & Bottasso 1994; Sonneville, Cardona & Bruls 2014),
        :math:`r(\xi) = r_1 + R_1 J_l(\xi\Phi)\, \xi U` with
        :math:`U = J_l(\Phi)^{-1} R_1^T (r_2 - r_1)`; its rotation part is SLERP, and its
        tangent :math:`R_h U / L` is in general not :math:`R_h e_1` (a constant shear).
        """
        e = np.asarray(e, dtype=np.int64)
        xi = np.asarray(xi, dtype=float)
        e, xi = np.broadcast_arrays(e, xi)
        shape = xi.shape
        e, xi = e.ravel(), xi.ravel()
        if der not in (0, 1, 2):
            raise ParameterError(f"der must be 0, 1 or 2, got {der!r}")
        L = self._len[e][:, None]
        if kind == "lagrange":
            nodes = (self._x[self._conn[e]] - self._x0[e][:, None]) / L
            N, dN = _lagrange(nodes, xi)
            if der == 2:
                raise ParameterError("der=2 of the Lagrange interpolation is not provided")
            W = N if der == 0 else dN / L
            out = np.einsum("mk,mki->mi", W, self._r[self._conn[e]])
        elif kind == "hermite":
            xg = self._x0[e] + xi * self._len[e]
            out = self._hermite_mesh().evaluate(xg, der)
        elif kind == "helicoidal":
            if self._conn.shape[1] != 2:
                raise ParameterError(
                    "the helicoidal (SE(3)) interpolation is defined for 2-node elements"
                )
            if der == 2:
                raise ParameterError("der=2 of the helicoidal interpolation is not provided")
            Ri, phi, U = self._se3()
            Ri, phi, U = Ri[e], phi[e], U[e]
            p = xi[:, None] * phi
            if der == 0:
                out = self._r[self._conn[e, 0]] + np.einsum(
                    "mij,mj->mi", Ri, _jl(p, xi[:, None] * U)
                )
            else:
                out = np.einsum("mij,mj->mi", Ri @ _exp(p), U) / L
        else:
            raise ParameterError(
                f"kind must be 'lagrange', 'hermite' or 'helicoidal', got {kind!r}"
            )
        return out.reshape(shape + (3,))

    def displacement(
        self, x: ArrayLike, kind: str = "lagrange", der: int = 0
    ) -> NDArray[np.float64]:
        """:math:`C_r(x)` (..., 3); see :meth:`element_displacement`."""
        e, xi, shape = self._locate(x)
        return self.element_displacement(e, xi, kind, der).reshape(shape + (3,))

    def _se3(self) -> tuple[NDArray, NDArray, NDArray]:
        """Per element: R_1, Phi = log(R_1^T R_2), U = J_l(Phi)^{-1} R_1^T (r_2 - r_1)."""
        if not hasattr(self, "_se3_cache"):
            c = self._conn
            Ri = self._R[c[:, 0]]
            phi = _log(np.swapaxes(Ri, 1, 2) @ self._R[c[:, 1]])
            d = np.einsum("mji,mj->mi", Ri, self._r[c[:, 1]] - self._r[c[:, 0]])
            self._se3_cache = (Ri, phi, _jl_inv(phi, d))
        return self._se3_cache

    def _hermite_mesh(self) -> CableMesh:
        if not hasattr(self, "_hmesh"):
            self._hmesh = interpolate(self._x, self._r, self._R[:, :, 0])
        return self._hmesh

    def closure_gaps(self, quadrature: int = 20) -> NDArray[np.float64]:
        """Per element, :math:`|C_R(\\text{end}) - r_{\\text{last node}}|` (ne,)."""
        ne = self.n_elements
        end = self.element_centreline(np.arange(ne), np.ones(ne), quadrature)
        return np.linalg.norm(end - self._r[self._conn[:, -1]], axis=1)

    def closure_gap(self, quadrature: int = 20) -> float:
        """Largest closure gap over the elements."""
        return float(self.closure_gaps(quadrature).max())

    def mismatch(self, kind: str = "lagrange", samples: int = 33, quadrature: int = 20) -> float:
        """Largest distance between :math:`C_R` and :math:`C_r` at ``samples`` uniform
        stations per element (the non-uniqueness of the geometry)."""
        e, xi = _grid(self.n_elements, samples)
        a = self.element_centreline(e, xi, quadrature)
        b = self.element_displacement(e, xi, kind)
        return float(np.linalg.norm(a - b, axis=-1).max())

    def curvature(self, x: ArrayLike) -> NDArray[np.float64]:
        r"""Curvature of :math:`C_R` (unit speed): :math:`\sqrt{\omega_2^2 + \omega_3^2}`."""
        w = self.angular_velocity(x)
        return np.hypot(w[..., 1], w[..., 2])

    def torsion(self, x: ArrayLike, step: float = 1e-4) -> NDArray[np.float64]:
        r"""Frenet torsion of :math:`C_R`:
        :math:`\tau = \omega_1 + (\omega_2\omega_3' - \omega_3\omega_2')/(\omega_2^2 + \omega_3^2)`.

        :math:`\omega'` is the central difference (step ``step`` times the element length, in
        the element) of the analytic :math:`\omega_h`. Zero where the curvature vanishes.
        """
        e, xi, shape = self._locate(x)
        tau = self._torsion(e, xi, step)
        return tau.reshape(shape)

    def _torsion(self, e: NDArray, xi: NDArray, step: float = 1e-4) -> NDArray:
        w = self._om(e, xi)
        lo = np.clip(xi - step, 0, 1)
        hi = np.clip(xi + step, 0, 1)
        dw = (self._om(e, hi) - self._om(e, lo)) / ((hi - lo) * self._len[e])[:, None]
        k2 = w[:, 1] ** 2 + w[:, 2] ** 2
        small = k2 <= (1e-10 * np.abs(w).max(initial=0.0)) ** 2 + 1e-300
        return np.where(
            small,
            0.0,
            w[:, 0] + (w[:, 1] * dw[:, 2] - w[:, 2] * dw[:, 1]) / np.where(small, 1.0, k2),
        )


def rotation_field(
    x: ArrayLike,
    r: ArrayLike,
    frames: ArrayLike,
    method: str = "slerp",
    omega: ArrayLike | None = None,
    nodes_per_element: int = 2,
) -> RotationField:
    """Build a :class:`RotationField` (same parameters).

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.rotation_field import rotation_field
    >>> x = np.array([0.0, np.pi / 2])                     # a quarter circle, radius 1
    >>> r = [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]
    >>> F = [np.eye(3), [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]]
    >>> f = rotation_field(x, r, F, "slerp")
    >>> p = f.centreline(np.pi / 4)                        # on the circle: exact
    >>> bool(np.allclose(p, [np.sqrt(0.5), 1 - np.sqrt(0.5), 0.0], rtol=0, atol=1e-15))
    True
    """
    return RotationField(x, r, frames, method, omega, nodes_per_element)


def _inward(xi: NDArray) -> NDArray:
    """Sample coordinates moved 1e-11 inside the element (interpolation and exact curve are
    both evaluated there): at a node that is also a joint of a piecewise curve (e.g. a track
    alignment) the exact curve then gives the one-sided value belonging to the element."""
    return np.clip(xi, 1e-11, 1.0 - 1e-11)


def _grid(ne: int, samples: int) -> tuple[NDArray, NDArray]:
    if samples < 2:
        raise ParameterError(f"samples per element must be >= 2, got {samples!r}")
    xi = np.linspace(0.0, 1.0, samples)
    e = np.repeat(np.arange(ne), samples)
    return e, np.tile(xi, ne)
