"""Mechanical models of ANCF cables: cross-sections, boundary conditions, loads, constraints.

A :class:`Model` couples a :class:`~ancf.mesh.CableMesh` (the reference configuration) with a
:class:`Section` and collects boundary conditions and loads. Forces and stiffness are in
:mod:`ancf.forces`, the solvers in :mod:`ancf.solve`.

The element is the elastic-line cable of Gerstmayr & Irschik (2008, J. Sound Vib. 318:461),
in 3D as Exudyn's ``ObjectANCFCable`` (Gerstmayr & Irschik 2008): axial strain ``eps = |r'| - 1`` and the
curvature vector per reference length ``K = (r' x r'') / |r'|^2``. Nodes are indices into the
mesh's nodes, negative values counting from the end (``-1`` is the last node).

Boundary conditions and constraints are linear, ``G q = g``; they are eliminated exactly,
``q = q_p + T d`` with ``d`` the free coordinates (see :meth:`Model.reduction`).
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sps
from numpy.typing import ArrayLike, NDArray

from ancf._config import MECH
from ancf._validate import integer, option, real_array, real_number
from ancf.errors import ParameterError
from ancf.errors import plain as _plain
from ancf.mesh import CableMesh


class AnisotropicSectionWarning(UserWarning):
    """A section with ``I_y != I_z`` given to the cable, which bends isotropically with one
    ``E I`` (the message names both values and the one used)."""


def _poisson(nu) -> float:
    """Poisson's ratio checked to be a real number in ``(-1, 0.5]``."""
    try:
        f = real_number("Poisson's ratio nu", nu, ParameterError, finite=False)
    except ParameterError as exc:
        raise ParameterError(f"{exc} (Poisson's ratio nu must be a number in (-1, 0.5])") from None
    if not np.isfinite(f) or not -1.0 < f <= 0.5:
        raise ParameterError(f"Poisson's ratio nu must be in (-1, 0.5], got {_plain(nu)!r}")
    return f


def _positive(name: str, v, allow_zero: bool = False) -> float:
    f = real_number(name, v, ParameterError, finite=False)
    if not np.isfinite(f) or f < 0 or (f == 0 and not allow_zero):
        need = "non-negative" if allow_zero else "positive"
        raise ParameterError(f"{name} must be {need} and finite, got {_plain(v)!r}")
    return f


def _quadrature_rule(name: str, rule, kinds: tuple[str, ...]) -> tuple[str, int]:
    """``rule`` as a ``(kind, n)`` pair with ``kind`` in ``kinds`` and ``n`` an integer
    1..20; else :class:`ParameterError` naming the value and the allowed kinds."""
    if isinstance(rule, (str, bytes)) or not isinstance(rule, (tuple, list)) or len(rule) != 2:
        raise ParameterError(
            f"{name} must be a pair (kind, n) with kind one of {', '.join(map(repr, kinds))}, "
            f"got {type(rule).__name__} {_plain(rule)!r}"
        )
    kind = option(f"{name} kind", rule[0], kinds)
    n = integer(f"{name} number of points", rule[1], 1, 20)
    return kind, n


def _int_array(name: str, v) -> NDArray:
    """``v`` as a 1-D array of integers (bools, strings, ``None`` and floats refused)."""
    if v is None or isinstance(v, (str, bytes)):
        raise ParameterError(f"{name} must be a 1-D array of integer indices, got {type(v).__name__} {_plain(v)!r}")
    try:
        d = np.atleast_1d(np.asarray(v))
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a 1-D array of integer indices, got a ragged sequence") from None
    if d.dtype.kind not in "iu":
        raise ParameterError(f"{name} must be a 1-D array of integer indices, got {_plain(v)!r}")
    return d


@dataclass(frozen=True)
class Section:
    """Cross-section and material of a cable or beam (SI units).

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    A : float
        Area [m^2].
    I : float, optional
        Second moment of area used for the cable's bending stiffness ``EI`` [m^4]. Defaults to
        ``I_y``, or to ``I_z`` when only ``I_z`` is given (one of ``I``, ``I_y``, ``I_z`` is
        required).
    rho : float
        Density [kg/m^3] (0 for a massless static model).
    I_y, I_z : float, optional
        Second moments about the section axes; each defaults to ``I``.
    G : float, optional
        Shear modulus; defaults to ``E / (2 (1 + nu))`` when ``nu`` is given.
    nu : float, optional
        Poisson's ratio, in ``(-1, 0.5]``.
    J : float, optional
        Torsion constant (not used by the cable, which has no torsion).
    k_y, k_z : float
        Shear correction factors (for shear-deformable beams; not used by the cable).
    damping_axial : float
        Axial damping ``d_eps`` [N s]: a force ``d_eps * d(eps)/dt`` (Exudyn's ``axialDamping``).
    damping_bending : float
        Bending damping ``d_K`` [N m^2 s]: a moment ``d_K * dK/dt`` (Exudyn's ``bendingDamping``).

    Notes
    -----
    The gradient-deficient cable has a single, isotropic bending stiffness ``E I`` (the
    curvature vector has no section frame to split it); ``I_y != I_z`` is kept for beams. A
    cable :class:`Model` given such a section uses ``I`` (by default ``I_y``) in every
    direction and emits an :class:`AnisotropicSectionWarning` naming both values.

    Examples
    --------
    >>> s = Section.rectangle(0.1, 0.1, E=2.07e11, nu=0.3, rho=7800)
    >>> round(s.EI, 3), round(s.EA, 3)
    (1725000.0, 2070000000.0)
    """

    E: float
    A: float
    I: float | None = None
    rho: float = 0.0
    I_y: float | None = None
    I_z: float | None = None
    G: float | None = None
    nu: float | None = None
    J: float | None = None
    k_y: float = 1.0
    k_z: float = 1.0
    damping_axial: float = 0.0
    damping_bending: float = 0.0

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)
        set_("E", _positive("E", self.E))
        set_("A", _positive("A", self.A))
        set_("rho", _positive("rho", self.rho, allow_zero=True))
        if self.I is None and self.I_y is None and self.I_z is None:
            raise ParameterError("give the bending inertia I (or I_y, I_z)")
        I = self.I if self.I is not None else (self.I_y if self.I_y is not None else self.I_z)
        set_("I", _positive("I", I))
        set_("I_y", _positive("I_y", self.I_y) if self.I_y is not None else self.I)
        set_("I_z", _positive("I_z", self.I_z) if self.I_z is not None else self.I)
        if self.nu is not None:
            nu = _poisson(self.nu)
            set_("nu", nu)
            if self.G is None:
                set_("G", self.E / (2.0 * (1.0 + nu)))
        if self.G is not None:
            set_("G", _positive("G", self.G))
        if self.J is not None:
            set_("J", _positive("J", self.J))
        for k in ("k_y", "k_z"):
            set_(k, _positive(k, getattr(self, k)))
        for k in ("damping_axial", "damping_bending"):
            set_(k, _positive(k, getattr(self, k), allow_zero=True))
        for name, a, b in (("E A", self.E, self.A), ("E I", self.E, self.I), ("rho A", self.rho, self.A)):
            prod = a * b
            if not np.isfinite(prod) or (prod == 0 and name != "rho A"):
                raise ParameterError(
                    f"{name} = {a!r} * {b!r} = {prod!r} is not a positive finite number: give the "
                    "section in SI units (Pa, m^2, m^4, kg/m^3)"
                )

    @classmethod
    def rectangle(cls, width: float, height: float, E: float, nu: float, rho: float, **kw) -> Section:
        """Solid rectangle ``width x height``.

        ``I = I_y = width height^3 / 12`` (bending with the deflection along ``height``, as a
        planar cable ``b x h``), ``I_z = height width^3 / 12``, ``J`` from the Saint-Venant
        series (Roark, Table 10.7, accurate to about 0.1 %), shear factors
        ``10 (1 + nu) / (12 + 11 nu)`` (Cowper 1966).
        """
        w = _positive("width", width)
        h = _positive("height", height)
        nu = _poisson(nu)
        a, b = max(w, h), min(w, h)
        J = a * b**3 * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - (b / a) ** 4 / 12.0))
        ks = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
        kw.setdefault("k_y", ks)
        kw.setdefault("k_z", ks)
        return cls(E=E, A=w * h, I=w * h**3 / 12.0, rho=rho, I_y=w * h**3 / 12.0,
                   I_z=h * w**3 / 12.0, nu=nu, J=J, **kw)

    @classmethod
    def circle(cls, diameter: float, E: float, nu: float, rho: float, **kw) -> Section:
        """Solid circle: ``I = pi d^4 / 64``, ``J = pi d^4 / 32``, shear factor ``6(1+nu)/(7+6nu)``."""
        d = _positive("diameter", diameter)
        nu = _poisson(nu)
        I = np.pi * d**4 / 64.0
        ks = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
        kw.setdefault("k_y", ks)
        kw.setdefault("k_z", ks)
        return cls(E=E, A=np.pi * d**2 / 4.0, I=I, rho=rho, nu=nu, J=2 * I, **kw)

    @property
    def EA(self) -> float:
        """Axial stiffness ``E A`` [N]."""
        return self.E * self.A

    @property
    def EI(self) -> float:
        """Bending stiffness ``E I`` [N m^2] of the cable."""
        return self.E * self.I

    @property
    def rhoA(self) -> float:
        """Mass per unit reference length [kg/m]."""
        return self.rho * self.A

    def replace(self, **changes) -> Section:
        """A copy with some fields changed (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)


@dataclass
class Reduction:
    """Exact elimination of the linear constraints: ``q = q_p + T d``.

    Attributes
    ----------
    T : scipy.sparse.csr_matrix, (n_dofs, n_free)
    q_p : (n_dofs,) float
        Particular solution carrying the prescribed values.
    kl, ku : int
        Lower and upper bandwidths of ``T^T K T`` for element-local ``K``.
    """

    T: sps.csr_matrix
    q_p: NDArray[np.float64]
    kl: int
    ku: int
    _normal: object = field(default=None, repr=False)

    @property
    def n_free(self) -> int:
        return self.T.shape[1]

    def expand(self, d: ArrayLike) -> NDArray[np.float64]:
        """Full coordinates ``q = q_p + T d``."""
        return self.q_p + self.T @ np.asarray(d, dtype=float)

    def project(self, q: ArrayLike) -> NDArray[np.float64]:
        """Free coordinates ``d`` nearest to ``q`` (least squares, exact when ``q`` satisfies the
        constraints)."""
        from scipy.sparse.linalg import splu

        if self._normal is None:
            self._normal = splu((self.T.T @ self.T).tocsc())
        return self._normal.solve(self.T.T @ (np.asarray(q, dtype=float) - self.q_p))


class Model:
    """An ANCF cable model: mesh, section, boundary conditions, loads and constraints.

    Parameters
    ----------
    mesh : CableMesh
        Reference configuration (stress-free if ``relative_strain``), also the initial state.
        Its parameter ``x`` should be the reference arc length, since ``eps = |r'| - 1``.
        With ``c2=True`` a mesh that is not C2 is replaced by its least-squares C2 projection
        (``model.mesh``; the given one is ``model.input_mesh``): reference strains, boundary
        values, the initial state and displacements all refer to the projection, so the
        projected reference is stress-free with ``relative_strain``.
    section : Section
    relative_strain : bool
        Measure strains relative to the reference mesh: ``eps - eps0`` and ``K - K0`` with
        ``eps0``, ``K0`` of the reference (a curved rail is stress-free). The difference of
        curvature vectors ``K - K0`` is taken in the **global frame**, so the bending energy is
        **not objective** for a curved reference rotated rigidly out of its plane: a rigid
        rotation ``Q`` by ``alpha`` about an axis in the plane of a planar arc gives
        ``|Q K0 - K0|^2 = 2 (1 - cos alpha) |K0|^2``, i.e. a spurious strain energy
        ``U = EI kappa0^2 L (1 - cos alpha)`` (measured: quarter arc R = 3, 8 elements, steel
        0.1 x 0.1, alpha = 0.3 rad about x: U = 4.09e4 J, 1.6e-3 of the energy ``EI kappa0^2
        L / 2 = 4.6e5 J`` of straightening it; 4.6e3 J at 0.1 rad, 46 J at 0.01 rad). Rotations
        about the arc's normal (in-plane) and any rigid motion of a straight reference are
        exact (U at round-off, 1e-21 J). Use it for curved references that stay near their
        orientation (rails on a track bed); large out-of-plane rigid rotations of a curved
        cable need an objective (e.g. corotated) curvature difference, not implemented.
        Default False (as Exudyn: the straight, unit-slope state is stress-free).
    c2 : bool
        Keep a ``Cable3`` mesh C2 under load by eliminating coordinates through ``q = B d`` with
        ``B = ancf.c2_basis(mesh)`` (cubic B-spline control points). The mesh should itself be
        C2 (e.g. from ``ancf.fit(..., c2=True)``); otherwise ``model.mesh`` is its projection
        onto that space (see ``mesh``). For a :class:`ancf.BeamMesh` the centreline is kept C2
        the same way and the cross-section vectors keep their own coordinates
        (:func:`ancf.c2_basis`). Nodes the mesh records as C1 only
        (:attr:`~ancf.CableMesh.c1_nodes`) and joints are never smoothed.
    axial_quadrature, bending_quadrature : (str, int), optional
        ``("gauss" | "lobatto" | "assumed", n_points)`` for the axial and the bending term
        (``"assumed"``: the strain interpolated through ``n`` Lobatto points and integrated
        exactly), or, for the axial term with ``c2=True``, ``("spline", 2)``
        (:func:`ancf.forces.c2_spline_rule`: ``n + 2`` points per chain, element midpoints
        and 2-point Radau in the end elements, exact on the C1 quadratic splines of ``u'``).
        Defaults: Cable3 axial 3-point Lobatto (blended, see ``axial_blend``), bending
        3-point Gauss; with ``c2=True`` axial ``("spline", 2)`` (as many samples as the
        ``n + 2`` axial freedoms of a pinned C2 chain: no locking, and unisolvent on them: no
        hourglass mode; unblended); Cable5 axial 4-point Gauss, bending 5-point Gauss.
    axial_blend : float, None or "auto"
        Locking remedy (see :mod:`ancf.forces`): the axial term is
        ``(1 - theta_e)`` times the chosen rule plus ``theta_e`` times full Gauss integration
        (5 points for Cable3, 6 for Cable5), ``theta_e = 1 / (1 + c EA L_e^2 / EI)`` with
        ``c = axial_blend``. ``"auto"``: ``MECH.axial_blend`` (0.3) for Cable3 with the default
        rule, no blend otherwise (also not for the C2 spline rule); ``None``: the plain rule
        (e.g. Exudyn's ``("gauss", 5)``).
    joints : {"rigid", "hinge"}
        Mechanics of the mesh's C0 joints (``mesh.joints``: a repeated node parameter, two
        nodes sharing a position with separate slopes ``a = r_x`` left and ``b = r_x`` right).
        Their positions are always tied. ``"rigid"`` (default) also transmits the moment:

        - a **collinear** joint (reference slopes parallel, ``|a0 x b0| <= MECH.joint_collinear
          |a0| |b0|``): the slopes are tied linearly, ``b = (|b0| / |a0|) a``, exact and
          objective (any rigid rotation keeps it); the joint equals the jointless Cable3 beam
          (for Cable5 the two ``r_xx`` stay separate, as at a C1 node);
        - a **kink** (angle ``theta0`` between ``a0`` and ``b0``, as at rail cant-ramp ends and
          grade kinks): the penalty energy ``U_j = k/2 |w - R0 u|^2`` on the unit slopes ``u =
          a/|a|``, ``w = b/|b|``, ``R0`` the reference rotation taking ``u0`` to ``w0`` (by
          ``theta0`` about ``n0 = u0 x w0 / |u0 x w0|``), with the exact Hessian
          (:func:`ancf._kernels._kink_joints`) and ``k = joint_stiffness * EI / l``, ``l`` the
          shorter adjacent element (rotational compliance ``1/joint_stiffness`` of an
          element's; default ``MECH.joint_stiffness = 1e4``: measured tip error of a 30 deg
          kinked cantilever against linear frame theory 1.7e-5, falling as
          ``1/joint_stiffness``, 1.7e-3 at 1e2). It transmits the moment in and out of the
          kink's plane and acts in statics, eigen and both dynamics paths. Like
          ``relative_strain`` it compares directions in the **global frame**: exact (zero
          energy) for rigid motions that rotate about ``n0`` (the kink's own plane) and for
          translations, not objective for rigid rotations ``Q`` out of that plane: the
          mismatch ``|Q R0 u0 - R0 Q u0|`` is of order ``theta0 * alpha`` and gives a spurious
          energy (measured, ``k = 1e4 EI / l``: a 30 deg kink rotated rigidly 0.1 rad about an
          axis in its plane: ``U = 1.25e-3 k``, 2.2e7 J for steel 0.1 x 0.1 with 1 m elements;
          a 1e-3 rad kink: ``U = 5.0e-9 k``, 86 J). Use it for kinks that stay near their
          orientation (rails); large out-of-plane rotations of sharply kinked cables need
          ``joints="hinge"`` plus a user model of the joint. The objective
          alternative, a penalty on the angle ``theta`` alone, cannot keep the kink's plane:
          the torsion-free cable cannot tell a lateral relative rotation from a twist, so such a
          joint is a hinge for moments out of its plane (only moments along ``u x w`` pass a
          kink of a cable with GJ = 0); an objective rigid kink needs a torsion (material
          frame) coordinate, which this element does not have. A cusp (``theta0 = pi``) is
          refused.

        For a :class:`ancf.BeamMesh`, ``"rigid"`` ties all three gradients linearly,
        ``[r_x, r_y, r_z]_right = [r_x, r_y, r_z]_left C`` with ``C`` from the reference:
        exact, objective for any rigid motion and transmitting torsion, at kinks and collinear
        joints alike (no penalty).

        ``"hinge"``: positions only, no moment is transmitted (a spherical hinge), so a
        cantilever with a hinge is a mechanism and ``eigen`` shows two extra zero modes per
        free hinge.
    joint_stiffness : float
        Penalty factor of the rigid kink joints (see ``joints``).

    Notes
    -----
    Boundary conditions: :meth:`clamp`, :meth:`pin`, :meth:`fix`; loads: :meth:`point_force`,
    :meth:`end_moment`, :meth:`gravity`, :meth:`distributed_load`. Each returns the model, so
    calls chain. The two nodes of a C0 joint of the mesh are tied in position automatically
    (and in slope for a rigid collinear joint, see ``joints``).

    Examples
    --------
    >>> import ancf
    >>> mesh = ancf.CableMesh.straight(2.0, 8)
    >>> sec = ancf.Section(E=2.07e11, A=0.01, I=0.1**4 / 12, rho=7800)
    >>> model = ancf.Model(mesh, sec).clamp(0).point_force(-1, (0.0, -1.29375e6, 0.0))
    >>> res = ancf.solve_static(model, steps=5)
    >>> res.mesh.r[-1] - mesh.r[-1]  # doctest: +SKIP
    array([-0.5085..., -1.2071..., 0.])
    """

    def __init__(
        self,
        mesh: CableMesh,
        section: Section,
        *,
        relative_strain: bool = False,
        c2: bool = False,
        axial_quadrature: tuple[str, int] | None = None,
        bending_quadrature: tuple[str, int] | None = None,
        axial_blend: float | None | str = "auto",
        joints: str = "rigid",
        joint_stiffness: float = MECH.joint_stiffness,
        beam=None,
    ):
        if not isinstance(mesh, CableMesh):
            raise ParameterError(f"mesh must be a CableMesh, got {type(mesh).__name__}")
        if not isinstance(section, Section):
            raise ParameterError(f"section must be a Section, got {type(section).__name__}")
        for flag, value in (("relative_strain", relative_strain), ("c2", c2)):
            if not isinstance(value, (bool, np.bool_)):
                raise ParameterError(f"{flag} must be True or False, got {type(value).__name__} {_plain(value)!r}")
        if axial_quadrature is not None:
            axial_quadrature = _quadrature_rule("axial_quadrature", axial_quadrature,
                                                ("gauss", "lobatto", "assumed", "spline"))
        if bending_quadrature is not None:
            bending_quadrature = _quadrature_rule("bending_quadrature", bending_quadrature,
                                                  ("gauss", "lobatto"))
        from ancf.bspline import _c2_centreline

        if c2 and not _c2_centreline(mesh.element):
            raise ParameterError(
                f"c2=True applies to Cable3 and BeamMesh meshes ({mesh.element.name} is "
                f"C{mesh.element.continuity} by construction)"
            )
        self.section = section
        self.relative_strain = bool(relative_strain)
        self.c2 = bool(c2)
        #: the mesh as given (``mesh`` is its C2 projection when ``c2=True``)
        self.input_mesh = mesh
        self._c2_basis = None
        if c2:
            mesh = self._c2_projection(mesh)
        self.mesh = mesh
        #: formulation options of a fully parameterised beam mesh (``ancf.beam.BeamOptions``)
        self.beam_options = None
        if mesh.element.section_vectors:
            from ancf.beam import BeamOptions

            if beam is not None and not isinstance(beam, BeamOptions):
                raise ParameterError(f"beam must be an ancf.BeamOptions, got {type(beam).__name__}")
            self.beam_options = beam if beam is not None else BeamOptions()
        elif beam is not None:
            raise ParameterError("beam options apply to a BeamMesh only")
        if not mesh.element.section_vectors and not np.isclose(section.I_y, section.I_z, rtol=1e-12, atol=0.0):
            warnings.warn(
                AnisotropicSectionWarning(
                    f"section I_y = {section.I_y:.6g} m^4 != I_z = {section.I_z:.6g} m^4: the cable "
                    f"bends isotropically with EI = E * I, I = {section.I:.6g} m^4 in every "
                    "direction (the gradient-deficient cable has no section frame for two)"
                ),
                stacklevel=2,
            )
        from ancf import forces

        el = mesh.element
        # the C2 spline rule belongs to the cable's axial strain (a beam has its own rules)
        default_a = ("spline", 2) if c2 and el.c2_reducible else el.axial_quadrature
        default_b = el.bending_quadrature
        self._axial_rule = tuple(axial_quadrature or default_a)
        self._bending_rule = tuple(bending_quadrature or default_b)
        spline = self._axial_rule[0] == "spline"
        if spline and (not c2 or not el.c2_reducible or self._axial_rule != ("spline", 2)):
            raise ParameterError(
                f"axial_quadrature {_plain(self._axial_rule)!r}: the spline rule is ('spline', 2) (exact on "
                "the C1 quadratic splines of a C2 cubic) and needs c2=True"
            )
        if isinstance(axial_blend, str):
            if axial_blend != "auto":
                raise ParameterError(f"axial_blend must be a number, None or 'auto', got {_plain(axial_blend)!r}")
            if axial_quadrature is None and el.blend_by_default and not c2:
                axial_blend = MECH.axial_blend
            else:
                axial_blend = None
        if axial_blend is not None:
            axial_blend = real_number("axial_blend", axial_blend, ParameterError, finite=False)
        if axial_blend is not None and (not np.isfinite(axial_blend) or axial_blend <= 0):
            raise ParameterError(f"axial_blend must be positive, got {_plain(axial_blend)!r}")
        self.axial_blend = axial_blend
        ne = mesh.n_elements
        if spline:  # per-element weights (the chain's end elements differ)
            xa, Gs = forces.c2_spline_rule(mesh)
        else:
            xa, Ga = forces.strain_gram(*self._axial_rule)
            # a writable copy per element (a broadcast view of one element is read-only, and
            # numba compiles its kernels again for a read-only array)
            Gs = np.repeat(Ga[None], ne, axis=0)
        if axial_blend is None:
            self.axial_points = xa
            self.axial_gram = np.ascontiguousarray(Gs)
        else:
            xf, wf = forces.quadrature(*el.axial_full_quadrature)
            lam = section.EA * mesh.element_lengths**2 / section.EI
            theta = 1.0 / (1.0 + axial_blend * lam)
            na = xa.size + xf.size
            G = np.zeros((ne, na, na))
            G[:, : xa.size, : xa.size] = (1.0 - theta)[:, None, None] * Gs
            G[:, xa.size :, xa.size :] = theta[:, None, None] * np.diag(wf)
            self.axial_points = np.concatenate([xa, xf])
            self.axial_gram = G
        self.bending_quadrature = forces.quadrature(*self._bending_rule)
        G = self.axial_gram
        self.axial_diagonal = bool(np.all(G == np.einsum("eii->ei", G)[:, :, None] * np.eye(G.shape[1])))
        # constraints: list of (dofs (k,), coefficients (k,), value) rows
        self._rows: list[tuple[NDArray[np.int64], NDArray[np.float64], float]] = []
        self._bc: list[tuple[str, int]] = []
        self._forces: list[tuple[int, NDArray[np.float64]]] = []
        self._moments: list[tuple[int, NDArray[np.float64]]] = []
        self._gravity = np.zeros(3)
        self._distributed: list = []
        self._system = None
        joints = option("joints", joints, ("rigid", "hinge"))
        self.joints = joints
        self.joint_stiffness = _positive("joint_stiffness", joint_stiffness)
        from ancf.system import KinkJoints

        self._kinks = KinkJoints(np.zeros((0, 6), dtype=np.int64), np.zeros((0, 3, 3)), np.zeros(0))
        if joints == "rigid":
            self._rigid_joint_rows()

    # ------------------------------------------------------------------ helpers
    def _rigid_joint_rows(self):
        """Linear slope ties ``b - (|b0| / |a0|) a = 0`` of the collinear joints; direction
        penalties (:func:`ancf._kernels._kink_joints`) at the kinks."""
        mesh = self.mesh
        if mesh.element.section_vectors:
            self._beam_joint_rows()
            return
        sl = mesh.element.vector_index("r_x")
        kd, kt, kk = [], [], []
        lens = mesh.element_lengths
        starts = mesh.element_starts
        for i in np.asarray(mesh.joints, dtype=int).tolist():
            a0, b0 = mesh.r_x[i], mesh.r_x[i + 1]
            na, nb = float(np.linalg.norm(a0)), float(np.linalg.norm(b0))
            if na == 0.0 or nb == 0.0:
                raise ParameterError(f"joint at x = {mesh.x[i]:.12g}: a reference slope is zero")
            sin = float(np.linalg.norm(np.cross(a0, b0))) / (na * nb)
            if sin > MECH.joint_collinear or a0 @ b0 <= 0.0:
                ang = float(np.arctan2(sin, (a0 @ b0) / (na * nb)))
                if ang > np.pi - 1e-6:
                    raise ParameterError(
                        f"joint at x = {mesh.x[i]:.12g} (nodes {i}, {i + 1}) is a cusp (slopes "
                        "opposite): no rigid joint; use joints='hinge'"
                    )
                near = np.minimum(np.abs(starts - mesh.x[i]), np.abs(starts + lens - mesh.x[i]))
                l_j = float(lens[np.argsort(near)[:2]].min())
                kd.append([self._dof(i, sl, c) for c in range(3)] + [self._dof(i + 1, sl, c) for c in range(3)])
                nv = np.cross(a0, b0)
                nv /= np.linalg.norm(nv)
                nx = np.array([[0.0, -nv[2], nv[1]], [nv[2], 0.0, -nv[0]], [-nv[1], nv[0], 0.0]])
                kt.append(np.cos(ang) * np.eye(3) + np.sin(ang) * nx + (1 - np.cos(ang)) * np.outer(nv, nv))
                kk.append(self.joint_stiffness * self.section.EI / l_j)
                continue
            c = nb / na
            for k in range(3):
                dofs = np.array([self._dof(i + 1, sl, k), self._dof(i, sl, k)])
                self._rows.append((dofs, np.array([1.0, -c]), 0.0))
        if kd:
            from ancf.system import KinkJoints

            self._kinks = KinkJoints(np.array(kd, dtype=np.int64), np.array(kt), np.array(kk))

    def _beam_joint_rows(self):
        """Rigid joints of a beam mesh: with ``G = [r_x, r_y, r_z]`` (3 x 3, the nodal
        gradients as columns) of the two nodes of a joint, ``G_right = G_left C`` with the
        reference ``C = G_left0^-1 G_right0``: 9 linear rows per joint, exact in the
        reference and for every rigid motion (``Q G_left0 C = Q G_right0``), so the kink
        transmits forces and moments about every axis, torsion included (the positions are
        tied by :meth:`base_basis`)."""
        mesh = self.mesh
        el = mesh.element
        vecs = [el.vector_index(v) for v in ("r_x",) + tuple(el.section_vectors)]
        for i in np.asarray(mesh.joints, dtype=int).tolist():
            GL = np.stack([mesh.q[i * mesh.dofs_per_node + 3 * v: i * mesh.dofs_per_node + 3 * v + 3]
                           for v in vecs], axis=1)
            GR = np.stack([mesh.q[(i + 1) * mesh.dofs_per_node + 3 * v:
                                  (i + 1) * mesh.dofs_per_node + 3 * v + 3] for v in vecs], axis=1)
            sv = np.linalg.svd(GL, compute_uv=False)
            if sv[-1] <= 1e-10 * sv[0]:
                raise ParameterError(f"joint at x = {float(mesh.x[i]):.12g}: the reference gradients "
                                     "r_x, r_y, r_z of its first node are not independent")
            C = np.linalg.solve(GL, GR)
            for m, vm in enumerate(vecs):
                for c in range(3):
                    dofs = np.array([self._dof(i + 1, vm, c)] + [self._dof(i, vl, c) for vl in vecs])
                    self._rows.append((dofs, np.concatenate([[1.0], -C[:, m]]), 0.0))

    def _c2_projection(self, mesh: CableMesh) -> CableMesh:
        """The least-squares projection ``B (B^T B)^-1 B^T q`` of the mesh onto the C2 space
        (``B = ancf.c2_basis(mesh)``); the mesh itself when it is C2 already."""
        from scipy.sparse.linalg import splu

        from ancf.bspline import c2_basis

        B = sps.csr_matrix(c2_basis(mesh))
        self._c2_basis = B
        q = mesh.q
        d = splu((B.T @ B).tocsc()).solve(B.T @ q)
        qc = np.asarray(B @ d).ravel()
        size = max(float(np.ptp(mesh.r, axis=0).max()), float(mesh.x[-1] - mesh.x[0]))
        gap = np.abs(qc - q)
        if gap.max() <= 1e-13 * max(size, 1.0) + 1e-15:
            return mesh
        return mesh.with_q(qc)

    def node(self, node: int) -> int:
        """Normalise a node index (negative counts from the end); raises on out of range."""
        n = self.mesh.n_nodes
        if isinstance(node, (bool, np.bool_)):
            raise ParameterError(f"node must be an integer index, got the bool {_plain(node)!r}")
        if not isinstance(node, (int, np.integer)):
            raise ParameterError(f"node must be an integer index, got {type(node).__name__} {_plain(node)!r}")
        i = int(node)
        if not -n <= i < n:
            raise ParameterError(f"node {_plain(node)!r} outside the mesh's nodes 0..{n - 1} (or -{n}..-1)")
        return i % n

    def _dof(self, node: int, vector: int, comp: int) -> int:
        return node * self.mesh.dofs_per_node + 3 * vector + comp

    @staticmethod
    def _vec3(name: str, v) -> NDArray[np.float64]:
        try:
            a = real_array(name, v, ParameterError, finite=None)
        except ParameterError as exc:
            raise ParameterError(f"{name} must be a finite 3-vector of numbers: {exc}") from None
        if a.shape != (3,) or not np.isfinite(a).all():
            raise ParameterError(f"{name} must be a finite 3-vector, got {_plain(v)!r}")
        return a

    def _changed(self):
        self._system = None

    # ------------------------------------------------------------------ boundary conditions
    def clamp(self, node: int, section: str | None = None) -> Model:
        """Clamp a node: position and slope **direction** fixed at their reference values.

        The length of the slope ``|r_x|`` stays free (the axial strain at the clamp is not
        prescribed), as Exudyn's cable clamp ``[1, 1, 0, 1]`` (ANCFcantileverTest.py). For a reference
        slope ``t0`` the constraints are ``r = r_ref`` and ``n_k . r_x = 0`` for two unit
        vectors ``n_1, n_2`` normal to ``t0``. For ``Cable5``, ``r_xx`` stays free
        (``section`` does not apply to cables).

        For a beam (:class:`ancf.BeamMesh`) ``section="fixed"`` fixes all gradients ``r_x``,
        ``r_y``, ``r_z``; ``section="free"`` fixes ``r`` and the rotation of the cross-section
        only, leaving the section's stretches and in-plane shear free (no Poisson restraint)
        and, for the continuum formulation, the direction of ``r_x`` fixed, for the
        structural formulation ``r_x`` free: the beam shears at the wall, Timoshenko's clamp
        (see :func:`ancf.beam._clamp_rows`). The default (``None``) is ``"free"`` for the
        structural formulation (fixing ``r_x`` there forbids the shear strain at the wall and
        costs an order of convergence: a tip-loaded cantilever converges as ``h`` instead of
        ``h^2``) and ``"fixed"`` for the continuum one.
        """
        i = self.node(node)
        if section is None:
            structural = getattr(self.beam_options, "formulation", None) == "structural"
            section = "free" if self.mesh.element.section_vectors and structural else "fixed"
        if self.mesh.element.section_vectors and section == "free":  # a beam (ancf.beam)
            from ancf.beam import _clamp_rows

            self._rows.extend(_clamp_rows(self, i))
            self._bc.append(("clamp", i))
            self._changed()
            return self
        if section not in ("fixed", "free"):
            raise ParameterError(f"section must be 'fixed' or 'free', got {section!r}")
        self._pin_rows(i)
        if self.mesh.element.section_vectors:  # a beam: every gradient fixed (ancf.beam)
            for name in self.mesh.element.vector_names[1:]:
                v = self.mesh.element.vector_index(name)
                for c in range(3):
                    d = self._dof(i, v, c)
                    self._rows.append((np.array([d]), np.array([1.0]), float(self.mesh.q[d])))
            self._bc.append(("clamp", i))
            self._changed()
            return self
        t0 = self.mesh.r_x[i]
        slope = self.mesh.element.vector_index("r_x")
        nt = np.linalg.norm(t0)
        if nt == 0:
            raise ParameterError(f"node {node}: the reference slope is zero, the clamp direction is undefined")
        t0 = t0 / nt
        # two normals of t0 (Householder-free construction)
        helper = np.eye(3)[int(np.argmin(np.abs(t0)))]
        n1 = np.cross(t0, helper)
        n1 /= np.linalg.norm(n1)
        n2 = np.cross(t0, n1)
        dofs = np.array([self._dof(i, slope, c) for c in range(3)])
        for nv in (n1, n2):
            nv = np.where(np.abs(nv) < 1e-15, 0.0, nv)
            self._rows.append((dofs, nv, 0.0))
        self._bc.append(("clamp", i))
        self._changed()
        return self

    def _pin_rows(self, i: int):
        for c in range(3):
            d = self._dof(i, self.mesh.element.vector_index("r"), c)
            self._rows.append((np.array([d]), np.array([1.0]), float(self.mesh.q[d])))

    def pin(self, node: int) -> Model:
        """Pin (spherical joint): the position of ``node`` is fixed at its reference value."""
        i = self.node(node)
        self._pin_rows(i)
        self._bc.append(("pin", i))
        self._changed()
        return self

    def fix(self, dofs: ArrayLike, values: ArrayLike | None = None) -> Model:
        """Fix global coordinates ``q[dofs]`` at ``values`` (default: their reference values).

        ``dofs`` index the flat vector ``q`` (node-major ``[r, r_x(, r_xx)]`` per node; e.g.
        ``6 * node + 4`` is ``r_x``'s y-component of a Cable3 node).
        """
        d = _int_array("dofs", dofs)
        if d.dtype.kind not in "iu" or d.ndim != 1 or d.size == 0:
            raise ParameterError(f"dofs must be a 1-D array of integer indices, got {_plain(dofs)!r}")
        n = self.mesh.n_dofs
        if ((d < -n) | (d >= n)).any():
            raise ParameterError(f"dof {d[(d < -n) | (d >= n)][0]} outside 0..{n - 1}")
        d = d % n
        if values is None:
            v = self.mesh.q[d]
        else:
            try:
                v = np.broadcast_to(real_array("values", values, ParameterError, finite=None), d.shape)
            except (ParameterError, ValueError) as exc:
                raise ParameterError(
                    f"values must be numbers broadcastable to the {d.size} dofs, got {_plain(values)!r} ({exc})"
                ) from None
            if not np.isfinite(v).all():
                raise ParameterError(f"values must be finite, got {_plain(values)!r}")
        for k, val in zip(d, v):
            self._rows.append((np.array([int(k)]), np.array([1.0]), float(val)))
        self._changed()
        return self

    def constrain(self, dofs: ArrayLike, coefficients: ArrayLike, value: float = 0.0) -> Model:
        """A general linear constraint ``sum_k c_k q[dofs_k] = value``."""
        d = _int_array("constrain: dofs", dofs)
        if d.dtype.kind not in "iu" or d.ndim != 1 or d.size == 0:
            raise ParameterError(f"constrain: dofs must be a 1-D array of integer indices, got {_plain(dofs)!r}")
        n = self.mesh.n_dofs
        if ((d < -n) | (d >= n)).any():
            raise ParameterError(f"constrain: dof {d[(d < -n) | (d >= n)][0]} outside 0..{n - 1} (or -{n}..-1)")
        try:
            c = np.atleast_1d(real_array("coefficients", coefficients, ParameterError, finite=None))
            val = real_number("value", value, ParameterError, finite=False)
        except ParameterError as exc:
            raise ParameterError(
                f"constrain: coefficients and value must be numbers, got {_plain(coefficients)!r}, "
                f"{_plain(value)!r} ({exc})"
            ) from None
        if d.shape != c.shape or not np.isfinite(c).all() or not np.isfinite(val):
            raise ParameterError(
                f"constrain needs matching 1-D dofs and finite coefficients, got dofs {_plain(dofs)!r}, "
                f"coefficients {_plain(coefficients)!r}, value {_plain(value)!r}"
            )
        self._rows.append((d.astype(np.int64) % n, c, val))
        self._changed()
        return self

    # ------------------------------------------------------------------ loads
    def point_force(self, node: int, F: ArrayLike) -> Model:
        """A dead force ``F`` (3,) [N] at the position of ``node`` (added to earlier ones)."""
        self._forces.append((self.node(node), self._vec3("F", F)))
        self._changed()
        return self

    def end_moment(self, node: int, M: ArrayLike) -> Model:
        """A moment ``M`` (3,) [N m] acting on the slope direction of ``node``.

        Notes
        -----
        The cable has no rotation coordinates; the moment works on the rotation of the unit
        tangent ``t = r_x / |r_x|``. Its variation is ``dt = dtheta x t`` with
        ``dtheta = (r_x x d r_x) / |r_x|^2``, so the virtual work and generalised force are

        .. math:: \\delta W = M \\cdot \\frac{r_x \\times \\delta r_x}{|r_x|^2}, \\qquad
                  Q_{r_x} = \\frac{M \\times r_x}{|r_x|^2}

        (on the slope coordinates of the node; its derivative, ``[M]_x/|r_x|^2 - 2 (M x r_x)
        r_x^T / |r_x|^4``, enters the tangent stiffness). The component of ``M`` along the
        cable's own axis ``t`` does no work on this element (``t x r_x = 0``): the cable has no
        torsion. In a plane containing ``r_x`` with ``M`` normal to it, ``Q`` is the
        variation of ``M theta``, a conservative load; a constant moment gives an exact circle
        (``K = M / EI``, ``N = 0``).
        """
        self._moments.append((self.node(node), self._vec3("M", M)))
        self._changed()
        return self

    def gravity(self, g: ArrayLike | float = 9.81) -> Model:
        """Gravity: a body force ``rho A g`` per length. ``g`` is a 3-vector [m/s^2], or a
        non-negative scalar **magnitude** meaning ``(0, 0, -g)`` (Z up, the project's global
        frame). A negative scalar is refused (ParameterError): give the vector form, e.g.
        ``(0, 0, 9.81)``, for gravity along +z."""
        if isinstance(g, (bool, np.bool_)):
            raise ParameterError(f"g must be a magnitude or a 3-vector, got bool {_plain(g)!r}")
        if g is None or isinstance(g, (str, bytes)) or not isinstance(g, (list, tuple, np.ndarray)):
            try:
                mag = real_number("g", g, ParameterError, finite=False)
            except ParameterError:
                raise ParameterError(f"g must be a magnitude or a 3-vector, got {type(g).__name__} {_plain(g)!r}") from None
            if not np.isfinite(mag):
                raise ParameterError(f"g must be finite, got {_plain(g)!r}")
            if mag < 0:
                raise ParameterError(
                    f"g = {_plain(g)!r}: a scalar g is the magnitude of gravity along -z and must be "
                    "non-negative; give the vector form, e.g. (0, 0, 9.81), for another direction"
                )
            a = np.array([0.0, 0.0, -mag])
        else:
            a = self._vec3("g", g)
        self._gravity = self._gravity + self._vec3("g", a)
        self._changed()
        return self

    def distributed_load(self, f) -> Model:
        """A dead load per unit reference length: a constant 3-vector [N/m] or a callable
        ``f(x) -> (m, 3)`` of the reference parameter (integrated by 8-point Gauss quadrature
        per element, exact for polynomial loads up to degree 15 - degree of the element)."""
        if callable(f):
            self._distributed.append(f)
        elif isinstance(f, str):
            raise ParameterError(f"f must be a finite 3-vector or a callable, got {_plain(f)!r}")
        else:
            self._distributed.append(self._vec3("f", f))
        self._changed()
        return self

    #: alias of :meth:`distributed_load`
    distributed = distributed_load

    # ------------------------------------------------------------------ reduction
    def reduction(self) -> Reduction:
        """The exact elimination ``q = q_p + T d`` of joints, C2 links and constraints
        (``self.system().reduction``).

        The base basis ``B0`` (:meth:`base_basis`) ties the positions of joint nodes (or is
        ``ancf.c2_basis`` with ``c2=True``). The constraint rows ``G q = g`` become
        ``(G B0) d0 = g``; each connected group of them is solved with an SVD (particular
        solution and null space), so ``T`` stays banded.
        """
        return self.system().reduction

    def system(self):
        """The :class:`ancf.System` of the model (built on first use and again after any
        change of the model: a boundary condition, load or constraint)."""
        if self._system is None:
            from ancf.system import System

            if self.mesh.element.section_vectors:  # a fully parameterised beam
                from ancf.beam import BeamSystem as System
            self._system = System(self)
        return self._system

    def base_basis(self) -> sps.csr_matrix:
        """``B0`` (n_dofs, n0): the coordinates before the constraints, ``q = B0 d0``.

        The identity with the position of each joint's second node tied to the first, or
        the C2 basis ``ancf.c2_basis(mesh)`` with ``c2=True``.
        """
        mesh = self.mesh
        if self.c2:
            return self._c2_basis
        k = mesh.dofs_per_node
        n = mesh.n_dofs
        pos = 3 * mesh.element.vector_index("r")
        keep = np.ones(n, dtype=bool)
        for i in mesh.joints:
            keep[(i + 1) * k + pos : (i + 1) * k + pos + 3] = False
        cols = np.cumsum(keep) - 1
        for i in mesh.joints:
            cols[(i + 1) * k + pos : (i + 1) * k + pos + 3] = cols[i * k + pos : i * k + pos + 3]
        return sps.csr_matrix((np.ones(n), (np.arange(n), cols)), shape=(n, int(keep.sum())))

    # ------------------------------------------------------------------ summaries
    @property
    def boundary_conditions(self) -> list[tuple[str, int]]:
        """``[(kind, node), ...]`` in the order given."""
        return list(self._bc)

    @property
    def has_moments(self) -> bool:
        return bool(self._moments)

    @property
    def constraints(self) -> list[tuple[NDArray[np.int64], NDArray[np.float64], float]]:
        """The linear constraint rows ``(dofs, coefficients, value)``, meaning
        ``sum_k c_k q[dofs_k] = value``, in the order given (boundary conditions, rigid joint
        ties, :meth:`fix`, :meth:`constrain`)."""
        return list(self._rows)

    @property
    def point_forces(self) -> list[tuple[int, NDArray[np.float64]]]:
        """``[(node, F), ...]`` dead point forces [N]."""
        return list(self._forces)

    @property
    def end_moments(self) -> list[tuple[int, NDArray[np.float64]]]:
        """``[(node, M), ...]`` end moments [N m] on the slope directions."""
        return list(self._moments)

    @property
    def gravity_acceleration(self) -> NDArray[np.float64]:
        """(3,) the summed gravity of :meth:`gravity` [m/s^2]."""
        return self._gravity.copy()

    @property
    def distributed_loads(self) -> list:
        """Loads per unit length of :meth:`distributed_load` (3-vectors or callables)."""
        return list(self._distributed)

    @property
    def kink_joints(self):
        """The rigid kink joints (:class:`ancf.system.KinkJoints`: slope dofs (m, 6),
        reference rotations (m, 3, 3), penalty factors (m,)); empty for ``joints="hinge"``
        or a mesh without kinks."""
        return self._kinks

    @property
    def c2_basis(self) -> sps.csr_matrix | None:
        """``B`` of ``q = B d`` with ``c2=True`` (``ancf.c2_basis(model.input_mesh)``), else None."""
        return self._c2_basis

    def __repr__(self) -> str:
        return (
            f"Model({self.mesh!r}, EA={self.section.EA:.4g}, EI={self.section.EI:.4g}, "
            f"{len(self._bc)} BCs, {len(self._forces)} forces, {len(self._moments)} moments)"
        )
