r"""Accuracy and objectivity of rotation-field and ANCF interpolations of framed curves.

:func:`interpolation_errors` samples an exact :class:`~ancf.reference_curves.FramedCurve` at
the nodes, interpolates it (a :class:`~ancf.rotation_field.RotationField` method, or an ANCF
mesh: ``"ancf3"`` Cable3 with the unit tangents as slopes, ``"ancf3_c2"`` C2 slopes,
``"ancf5"`` Cable5 with :math:`r'' = R(\omega \times e_1)`) and measures position, tangent,
curvature, torsion, frame and twist errors, the closure gap and the :math:`C_R - C_r`
mismatch. :func:`objectivity` measures :math:`|I[Q d] - Q I[d]|` for a rigid rotation
:math:`Q` of the nodal data (Crisfield & Jelenić 1999, Proc. R. Soc. Lond. A 455:1125-1147;
Romero 2004, Comput. Mech. 34:121-133). The study and its results: ``docs/rotation.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ancf._interpolate import interpolate
from ancf.errors import ParameterError
from ancf.geometry import fit
from ancf.mesh import CableMesh
from ancf.reference_curves import FramedCurve
from ancf.rotation_field import RotationField, _as_nodes, _as_points, _grid, _inward
from ancf.so3 import E1, _vec_angle, as_frames, rotation_angle

__all__ = ["ANCF_METHODS", "ancf_mesh", "interpolation_errors", "objectivity"]

#: Displacement (ANCF) interpolations accepted by :func:`interpolation_errors`.
ANCF_METHODS = ("ancf3", "ancf3_c2", "ancf5")

def ancf_mesh(
    x: ArrayLike,
    r: ArrayLike,
    frames: ArrayLike,
    method: str = "ancf3",
    omega: ArrayLike | None = None,
) -> CableMesh:
    r"""The ANCF mesh of the nodal data of a rotation-based mesh (same nodes).

    ``"ancf3"``: ``Cable3`` with slopes :math:`r'_k = R_k e_1` (unit, the directors);
    ``"ancf3_c2"``: the same nodes with the interior slopes solved for C2
    (:func:`ancf.interpolate` with ``c2=True``; end slopes are the directors); ``"ancf5"``:
    ``Cable5`` with :math:`r''_k = R_k(\omega_k \times e_1)`, the curvature vector of a
    unit-speed curve whose frame has body curvature :math:`\omega_k` (needs ``omega``).

    Parameters
    ----------
    x : (n,) float
        Node parameters, strictly increasing.
    r : (n, 3) float
        Nodal positions.
    frames : (n, 3, 3) or (n, 4) float
        Nodal frames (tangent first) or scalar-last quaternions.
    method : {"ancf3", "ancf3_c2", "ancf5"}
    omega : (n, 3) float, optional
        Nodal body curvature vectors (``"ancf5"`` only).

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.reference_curves import helix
    >>> from ancf.rotation_study import ancf_mesh
    >>> c = helix()
    >>> x = np.linspace(0.0, c.length, 9)
    >>> r, F, om = c.nodes(x)
    >>> m = ancf_mesh(x, r, F, "ancf5", om)
    >>> bool(np.abs(m.evaluate(x[:3] + 0.1) - c.position(x[:3] + 0.1)).max() < 1e-6)
    True
    """
    if method not in ANCF_METHODS:
        raise ParameterError(f"unknown ANCF method {method!r}; expected one of {ANCF_METHODS}")
    xa = _as_nodes(x)
    n = xa.size
    rr = _as_points("r", r, n)
    F = as_frames(frames)
    if F.shape[0] != n:
        raise ParameterError(f"frames must have {n} entries (one per node), got {F.shape[0]}")
    r_xx = None
    if method == "ancf5":
        if omega is None:
            raise ParameterError("method 'ancf5' needs the nodal curvature vectors omega")
        om = _as_points("omega", omega, n)
        r_xx = np.einsum("nij,nj->ni", F, np.cross(om, E1))
    return interpolate(xa, rr, F[:, :, 0], r_xx, c2=(method == "ancf3_c2"))


def interpolation_errors(
    curve: FramedCurve,
    x_nodes: ArrayLike,
    method: str,
    samples: int = 33,
    quadrature: int = 20,
    nodal_omega: bool = True,
    nodes_per_element: int = 2,
) -> dict[str, float | None]:
    r"""Errors of one interpolation of ``curve`` on the nodes ``x_nodes`` (arc lengths).

    Parameters
    ----------
    curve : FramedCurve
        Exact reference.
    x_nodes : (n,) float
        Node arc lengths, strictly increasing, within ``[0, curve.length]``.
    method : str
        A rotation interpolation (:data:`METHODS`, ``"higher"``) or an ANCF mesh
        (``"ancf3"``: ``fit(curve, x, order=3)``, ``"ancf3_c2"``: ``c2=True``, ``"ancf5"``:
        ``order=5``).
    samples : int
        Uniform stations per element (ends included) where the errors are taken.
    quadrature : int
        Gauss points of the :math:`C_R` integration.
    nodal_omega : bool
        Give ``"hermite"`` the exact nodal curvature vectors (else they are estimated).
    nodes_per_element : int
        For ``"cj"``: 3 gives the quadratic element (the nodes must then be odd in number).

    Returns
    -------
    dict
        ``position_error`` (largest distance of :math:`C_R` or of the mesh to the exact
        curve, by projection), ``position_error_param`` (largest :math:`|C(x) - p(x)|` at
        equal parameter), ``tangent_error`` (largest angle between the interpolated and the
        exact tangent at equal parameter, rad), ``curvature_error`` (largest
        :math:`|\kappa_h - \kappa|`, divided by the largest exact curvature;
        ``curvature_error_abs`` undivided, in 1/m),
        ``torsion_error`` (largest difference of the Frenet torsions :math:`|\tau_h - \tau|`
        in 1/m where the exact curvature is at least 0.1 of its maximum), ``frame_error`` (largest geodesic angle to the exact
        frame, rad; None for ANCF cables, which carry no frame), ``twist_error`` (largest
        :math:`|\omega_h - \omega|` over the largest :math:`|\omega|`; None for ANCF),
        ``closure_gap``, ``mismatch`` (:math:`C_R` against the Lagrange :math:`C_r`),
        ``mismatch_hermite`` (against the Hermite :math:`C_r`), ``mismatch_helicoidal``
        (against the SE(3) helicoidal :math:`C_r`) and ``helicoidal_error`` (distance of that
        SE(3) position curve to the exact curve; both None for 3-node elements). For ANCF meshes
        :math:`C_R` is the integral of the mesh's own ``r_x`` from each element's first node
        (so gap and mismatch measure quadrature only: the geometry is unique) and
        the ``mismatch_*`` of other curves are None.

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.reference_curves import clothoid
    >>> from ancf.rotation_study import interpolation_errors
    >>> c = clothoid(1.0, np.pi / 2)
    >>> e = [interpolation_errors(c, np.linspace(0, 1, n + 1), "slerp")["position_error"]
    ...      for n in (8, 16)]
    >>> round(float(np.log2(e[0] / e[1])), 1)                # third order
    3.0
    """
    x = _as_nodes(x_nodes)
    if x[0] < -1e-12 * curve.length or x[-1] > curve.length * (1 + 1e-12):
        raise ParameterError(
            f"node arc lengths outside [0, {float(curve.length)!r}]: "
            f"from {float(x[0])!r} to {float(x[-1])!r}"
        )
    kmax = float(np.abs(curve.curvature(np.linspace(0, curve.length, 2001))).max())
    out: dict[str, float | None] = {}
    if method in ANCF_METHODS:
        mesh = fit(curve, x, order=5 if method == "ancf5" else 3, c2=(method == "ancf3_c2"))
        ne = mesh.n_elements
        e, xi = _grid(ne, samples)
        xi = _inward(xi)
        xs = mesh.element_starts[e] + xi * mesh.element_lengths[e]
        pos = mesh.evaluate_element(e, xi, 0)
        d1 = mesh.evaluate_element(e, xi, 1)
        d2 = mesh.evaluate_element(e, xi, 2)
        d3 = mesh.evaluate_element(e, xi, 3)
        sp = np.linalg.norm(d1, axis=1)
        c = np.cross(d1, d2)
        kap = np.linalg.norm(c, axis=1) / sp**3
        cn = np.einsum("mi,mi->m", c, c)
        tau = np.where(
            cn > 1e-24 * sp**6, np.einsum("mi,mi->m", c, d3) / np.where(cn > 0, cn, 1.0), 0.0
        )
        tan = d1 / sp[:, None]
        # C_R of the mesh: integrate its own slope r_x from each element's first node
        g, w = np.polynomial.legendre.leggauss(int(quadrature))

        def integrated(ee, xx):
            eta = 0.5 * xx[:, None] * (1 + g[None, :])
            sl = mesh.evaluate_element(np.broadcast_to(ee[:, None], eta.shape), eta, 1)
            return (
                mesh.r[mesh.element_nodes[ee, 0]]
                + np.einsum("mgi,g->mi", sl, w) * (0.5 * xx * mesh.element_lengths[ee])[:, None]
            )

        ends = integrated(np.arange(ne), np.ones(ne))
        out["closure_gap"] = float(
            np.linalg.norm(ends - mesh.r[mesh.element_nodes[:, 1]], axis=1).max()
        )
        out["mismatch"] = float(np.linalg.norm(integrated(e, xi) - pos, axis=1).max())
        out["mismatch_hermite"] = None
        out["mismatch_helicoidal"] = out["helicoidal_error"] = None
        out["frame_error"] = None
        out["twist_error"] = None
    else:
        r, F, om = curve.nodes(x)
        field = RotationField(x, r, F, method, om if nodal_omega else None, nodes_per_element)
        ne = field.n_elements
        e, xi = _grid(ne, samples)
        xi = _inward(xi)
        xs = field.element_starts[e] + xi * field.element_lengths[e]
        pos = field.element_centreline(e, xi, quadrature)
        tan = field.element_tangent(e, xi)
        w = field.element_angular_velocity(e, xi)
        kap = np.hypot(w[:, 1], w[:, 2])
        tau = field.element_torsion(e, xi)
        Rh = field.element_rotation(e, xi)
        out["frame_error"] = float(rotation_angle(Rh, curve.frame(xs)).max())
        wex = curve.darboux(xs)
        wscale = max(float(np.linalg.norm(wex, axis=1).max()), 1e-300)
        out["twist_error"] = float(np.linalg.norm(w - wex, axis=1).max() / wscale)
        out["closure_gap"] = field.closure_gap(quadrature)
        lag = field.element_displacement(e, xi, "lagrange")
        her = field.element_displacement(e, xi, "hermite")
        out["mismatch"] = float(np.linalg.norm(pos - lag, axis=1).max())
        out["mismatch_hermite"] = float(np.linalg.norm(pos - her, axis=1).max())
        if nodes_per_element == 2:
            hel = field.element_displacement(e, xi, "helicoidal")
            out["mismatch_helicoidal"] = float(np.linalg.norm(pos - hel, axis=1).max())
            out["helicoidal_error"] = float(curve.project(hel, xs)[1].max())
        else:
            out["mismatch_helicoidal"] = out["helicoidal_error"] = None
    _, dist = curve.project(pos, xs)
    out["position_error"] = float(dist.max())
    out["position_error_param"] = float(np.linalg.norm(pos - curve.position(xs), axis=1).max())
    out["tangent_error"] = float(_vec_angle(tan, curve.derivative(xs, 1)).max())
    kex = curve.curvature(xs)
    out["curvature_error_abs"] = float(np.abs(kap - kex).max())
    out["curvature_error"] = out["curvature_error_abs"] / max(kmax, 1e-300)
    mask = kex >= 0.1 * kmax  # torsion is ill-conditioned where the curve is nearly straight
    out["torsion_error"] = float(np.abs(tau - curve.torsion(xs))[mask].max()) if mask.any() else 0.0
    return out


def objectivity(
    x: ArrayLike,
    r: ArrayLike,
    frames: ArrayLike,
    method: str,
    Q: ArrayLike,
    omega: ArrayLike | None = None,
    samples: int = 33,
    quadrature: int = 20,
    nodes_per_element: int = 2,
) -> dict[str, float]:
    r"""How far an interpolation is from commuting with a rigid rotation ``Q``.

    Interpolates the rotated nodal data :math:`(Q r_k, Q R_k, \omega_k)` and compares with the
    rotated interpolation of the original data, at ``samples`` stations per element.

    Parameters
    ----------
    x, r, frames, omega
        Nodal data as for :class:`RotationField` (``omega`` is frame-invariant: body
        components).
    method : str
        A rotation interpolation (:data:`METHODS`), or ``"ancf3"`` (Cable3 with the
        directors as slopes), ``"ancf3_c2"`` (C2 cubic through the nodes, end directors),
        ``"ancf5"`` (Cable5 with :math:`r'' = R(\omega\times e_1)`; needs ``omega``).
    Q : (3, 3) float
        Proper rotation.
    nodes_per_element : int
        As for :class:`RotationField` (3: quadratic Crisfield-Jelenic).

    Returns
    -------
    dict
        ``frame``: largest geodesic angle between :math:`R_h[QR]` and :math:`Q R_h[R]` (rad;
        0 for ANCF, which has no frame field), ``position``: largest distance between the
        centrelines (:math:`C_R` for rotation methods, the mesh for ANCF), ``relative``:
        ``position`` over the extent of the nodes.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.spatial.transform import Rotation
    >>> from ancf.reference_curves import helix
    >>> from ancf.rotation_study import objectivity
    >>> c = helix()
    >>> x = np.linspace(0.0, c.length, 5)
    >>> r, F, om = c.nodes(x)
    >>> Q = Rotation.from_rotvec([0.3, -0.7, 0.4]).as_matrix()
    >>> bool(objectivity(x, r, F, "cj", Q)["relative"] < 1e-13)     # objective
    True
    >>> bool(objectivity(x, r, F, "rotvec", Q)["relative"] > 1e-5)  # not objective
    True
    """
    Qm = as_frames(np.asarray(Q, dtype=float)[None])[0]
    xa = _as_nodes(x)
    n = xa.size
    ra = _as_points("r", r, n)
    F = as_frames(frames)
    rq = ra @ Qm.T
    Fq = Qm[None] @ F
    scale = float(np.ptp(ra, axis=0).max()) or 1.0
    if method in ANCF_METHODS:
        m0 = ancf_mesh(xa, ra, F, method, omega)
        m1 = ancf_mesh(xa, rq, Fq, method, omega)
        e, xi = _grid(m0.n_elements, samples)
        a = m1.evaluate_element(e, xi) - m0.evaluate_element(e, xi) @ Qm.T
        pos = float(np.linalg.norm(a, axis=1).max())
        return {"frame": 0.0, "position": pos, "relative": pos / scale}
    f0 = RotationField(xa, ra, F, method, omega, nodes_per_element)
    f1 = RotationField(xa, rq, Fq, method, omega, nodes_per_element)
    e, xi = _grid(f0.n_elements, samples)
    ang = float(rotation_angle(f1.element_rotation(e, xi), Qm[None] @ f0.element_rotation(e, xi)).max())
    d = f1.element_centreline(e, xi, quadrature) - f0.element_centreline(e, xi, quadrature) @ Qm.T
    pos = float(np.linalg.norm(d, axis=1).max())
    return {"frame": ang, "position": pos, "relative": pos / scale}
