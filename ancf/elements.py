"""ANCF element types and their metadata.

Each element is a small class whose class attributes describe it: nodes, nodal vectors and
the power of the element length each one scales with, dof names, degree, continuity, default
quadrature rules and the id of its shape-function kernel in :mod:`ancf._kernels`. Every
element-dependent branch of the package asks the element (never its degree or vector count),
and the tests loop over :data:`ELEMENTS` (the scikit-fem pattern,
``skfem/element/element.py``). A new element is one class here plus one shape-function kernel.
Shape functions come from :mod:`ancf._generated`, derived by :mod:`ancf._symbolic`.

References: cubic Hermite cable, Gerstmayr & Irschik (2008, J. Sound Vib. 318:461), Shabana,
*Computational Continuum Mechanics* (2008), ch. 6; quintic Hermite cable with ``r_xx`` nodes
(Hermite interpolation of order 5, de Boor, *A Practical Guide to Splines*, 2001, ch. II).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ancf._generated import cable3 as _g3
from ancf._generated import beam3243 as _gb
from ancf._generated import cable5 as _g5
from ancf.errors import ParameterError
from ancf.errors import plain as _plain


class Element:
    """Base class of ANCF elements (metadata only)."""

    name: ClassVar[str] = ""
    #: nodes per element
    n_nodes: ClassVar[int] = 2
    #: nodal vectors per node (r, r_x, ...)
    vectors_per_node: ClassVar[int] = 0
    #: names of the nodal vectors, in the order they appear in q
    vector_names: ClassVar[tuple[str, ...]] = ()
    #: power of the element length ``L`` each nodal vector's shape function scales with,
    #: ``N_i(xi; L) = L^k_i N_i(xi; 1)``: 0 for ``r``, 1 for ``r_x``, 2 for ``r_xx``, 0 for
    #: the cross-section gradients ``r_y``, ``r_z`` of a beam
    length_orders: ClassVar[tuple[int, ...]] = ()
    #: spatial dimension of each vector
    dim: ClassVar[int] = 3
    #: polynomial degree along the axis
    degree: ClassVar[int] = 0
    #: continuity between elements that share a node
    continuity: ClassVar[int] = 0
    #: id of the element's shape-function kernel (``ancf._kernels._shape``)
    kernel: ClassVar[int] = -1
    #: default quadrature of the axial and the bending term, ``(kind, points)``
    axial_quadrature: ClassVar[tuple[str, int]] = ("gauss", 1)
    bending_quadrature: ClassVar[tuple[str, int]] = ("gauss", 1)
    #: full Gauss rule of the slenderness-blended axial term (``ancf.forces``)
    axial_full_quadrature: ClassVar[tuple[str, int]] = ("gauss", 1)
    #: whether ``Model(axial_blend="auto")`` blends the default axial rule
    blend_by_default: ClassVar[bool] = False
    #: whether C2 can be imposed by elimination, ``q = B d`` (``ancf.c2_basis``,
    #: ``Model(c2=True)``): a cubic whose own continuity is C1
    c2_reducible: ClassVar[bool] = False
    #: cross-section gradient vectors of a fully parameterised beam (``ancf.beam``), e.g.
    #: ``("r_y", "r_z")``; empty for a cable. Their shape functions are the axial factor times
    #: ``y`` or ``z``, so :meth:`shape_functions` (the centreline, ``y = z = 0``) is zero for them.
    section_vectors: ClassVar[tuple[str, ...]] = ()
    _shape = staticmethod(lambda xi, L, der, out: None)
    _mass = staticmethod(lambda L, out: None)
    _load = staticmethod(lambda L, out: None)

    @classmethod
    def dofs_per_node(cls) -> int:
        return cls.vectors_per_node * cls.dim

    @classmethod
    def dofs(cls) -> int:
        """Degrees of freedom of one element."""
        return cls.n_nodes * cls.dofs_per_node()

    @classmethod
    def n_functions(cls) -> int:
        """Scalar shape functions of one element (``n_nodes * vectors_per_node``)."""
        return cls.n_nodes * cls.vectors_per_node

    @classmethod
    def function_length_orders(cls) -> NDArray[np.float64]:
        """(n_functions,) power of ``L`` of each scalar shape function, node-major."""
        return np.tile(np.asarray(cls.length_orders, dtype=float), cls.n_nodes)

    @classmethod
    def vector_index(cls, name: str) -> int:
        """Position of the nodal vector ``name`` (e.g. ``"r_x"``) within a node."""
        if name not in cls.vector_names:
            raise ParameterError(f"{cls.name} has no nodal vector {_plain(name)!r} (it has {cls.vector_names})")
        return cls.vector_names.index(name)

    @classmethod
    def is_curve(cls) -> bool:
        """Whether the nodal vectors are the successive x-derivatives ``r, r_x, r_xx, ...``
        of one curve (a cable; its elements are Bezier segments, ``ancf.bspline``)."""
        return tuple(cls.length_orders) == tuple(range(cls.vectors_per_node))

    @classmethod
    def dof_names(cls) -> tuple[str, ...]:
        """Names of the element dofs in order, e.g. ``('r0_x', 'r0_y', ...)``."""
        comps = "xyz"[: cls.dim]
        return tuple(
            f"{v}{n}_{c}" for n in range(cls.n_nodes) for v in cls.vector_names for c in comps
        )

    @classmethod
    def shape_functions(cls, xi: ArrayLike, length: float, der: int = 0) -> NDArray[np.float64]:
        """Scalar shape functions (or their ``der``-th x-derivative) at ``xi``.

        Parameters
        ----------
        xi : (m,) float
            Local coordinates in ``[0, 1]``.
        length : float
            Element length ``L``.
        der : int
            Derivative order with respect to the reference coordinate ``x = L xi``, 0..5.

        Returns
        -------
        (m, 2 * vectors_per_node) float
            ``N_i``; the position is ``r = sum_i N_i e_i`` over the nodal vectors ``e_i``.
        """
        from ancf._validate import check_size, integer, real_array

        xi = np.atleast_1d(real_array("xi", xi))
        check_size("xi", xi.size, "max_points", xi.shape)
        bad = (xi < 0) | (xi > 1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ParameterError(f"local coordinates xi must lie in [0, 1], got {float(xi.ravel()[i])!r} (index {i})")
        der = integer("derivative order der", der, 0, 5)
        length = _element_length(length)
        n = cls.n_nodes * cls.vectors_per_node
        out = np.empty((xi.size, n))
        buf = np.empty(n)
        for k, v in enumerate(xi):  # metadata helper, not a hot path
            cls._shape(v, float(length), der, buf)
            out[k] = buf
        return out

    @classmethod
    def mass_integrals(cls, length: float) -> NDArray[np.float64]:
        """``L int_0^1 N_i N_j dxi`` (multiply by ``rho A`` and the 3x3 identity)."""
        length = _element_length(length)
        n = cls.n_nodes * cls.vectors_per_node
        out = np.empty((n, n))
        cls._mass(float(length), out)
        return out

    @classmethod
    def load_integrals(cls, length: float) -> NDArray[np.float64]:
        """``L int_0^1 N_i dxi``, the consistent nodal load of a unit uniform line load."""
        length = _element_length(length)
        n = cls.n_nodes * cls.vectors_per_node
        out = np.empty(n)
        cls._load(float(length), out)
        return out


class Cable3(Element):
    """Gradient-deficient cubic cable: ``r`` and ``r_x`` per node, 12 dofs in 3D, C1."""

    name = "Cable3"
    vectors_per_node = 2
    vector_names = ("r", "r_x")
    length_orders = (0, 1)
    degree = 3
    continuity = 1
    kernel = 0
    axial_quadrature = ("lobatto", 3)
    bending_quadrature = ("gauss", 3)
    axial_full_quadrature = ("gauss", 5)
    blend_by_default = True
    c2_reducible = True
    _shape = staticmethod(_g3.cable3_shape)
    _mass = staticmethod(_g3.cable3_mass)
    _load = staticmethod(_g3.cable3_load)


class Cable5(Element):
    """Quintic cable: ``r``, ``r_x`` and ``r_xx`` per node, 18 dofs in 3D, C2."""

    name = "Cable5"
    vectors_per_node = 3
    vector_names = ("r", "r_x", "r_xx")
    length_orders = (0, 1, 2)
    degree = 5
    continuity = 2
    kernel = 1
    axial_quadrature = ("gauss", 4)
    bending_quadrature = ("gauss", 5)
    axial_full_quadrature = ("gauss", 6)
    _shape = staticmethod(_g5.cable5_shape)
    _mass = staticmethod(_g5.cable5_mass)
    _load = staticmethod(_g5.cable5_load)


class Beam3243(Element):
    """Fully parameterised two-node beam: ``r``, ``r_x``, ``r_y``, ``r_z`` per node, 24 dofs.

    Cubic Hermite in ``x`` for ``r`` and ``r_x``, linear in ``x`` times ``y`` or ``z`` for the
    cross-section gradients (Gerstmayr & Shabana, ECCOMAS Multibody Dynamics 2005; Chrono's
    ``ChElementBeamANCF_3243``). Mechanics in :mod:`ancf.beam`.
    """

    name = "Beam3243"
    vectors_per_node = 4
    vector_names = ("r", "r_x", "r_y", "r_z")
    length_orders = (0, 1, 0, 0)
    section_vectors = ("r_y", "r_z")
    degree = 3
    continuity = 1
    kernel = 2
    #: default axial Gauss rules of the volume terms and of the transverse shear (ancf.beam)
    axial_quadrature = ("gauss", 3)
    bending_quadrature = ("gauss", 2)
    axial_full_quadrature = ("gauss", 3)
    _shape = staticmethod(_gb.beam3243_shape)
    _mass = staticmethod(_gb.beam3243_mass)
    _load = staticmethod(_gb.beam3243_load)


#: every cable element type, the registry that generic cable code and tests loop over
ELEMENTS: tuple[type[Element], ...] = (Cable3, Cable5)

#: fully parameterised beam elements (``Element.section_vectors`` non-empty; ``ancf.beam``)
BEAM_ELEMENTS: tuple[type[Element], ...] = (Beam3243,)


def _element_length(length) -> float:
    """``length`` checked to be a real number in ``[1e-60, 1e60]`` (its fifth power, in the
    shape functions' derivatives, stays a normal float); :class:`ParameterError` otherwise."""
    from ancf._validate import real_number

    L = real_number("element length", length, ParameterError, finite=False)
    if not (1e-60 <= L <= 1e60):
        raise ParameterError(f"element length must be positive and finite (1e-60 .. 1e60), got {L!r}")
    return L


def cable_for_order(order: int) -> type[Element]:
    """The cable element of polynomial ``order`` 3 (:class:`Cable3`) or 5 (:class:`Cable5`)
    (the ``order`` argument of :meth:`ancf.CableMesh.straight`, :func:`ancf.fit`)."""
    for e in ELEMENTS:
        if e.is_curve() and e.degree == order and not isinstance(order, bool):
            return e
    raise ParameterError(f"order must be 3 (Cable3) or 5 (Cable5), got {_plain(order)!r}")


def cable_for_vectors(names: tuple[str, ...]) -> type[Element]:
    """The cable element whose nodal vectors are ``names`` (``("r", "r_x")``: Cable3)."""
    for e in ELEMENTS:
        if e.is_curve() and e.vector_names == tuple(names):
            return e
    raise ParameterError(f"no cable element has the nodal vectors {tuple(names)}")


#: kept for existing callers
element_for_order = cable_for_order
