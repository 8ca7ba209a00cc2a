"""Numba options and library-wide tolerances, in one place."""

from __future__ import annotations

from dataclasses import dataclass

from numba.core.registry import cpu_target as _cpu_target

# Numba's typing registries are loaded here, before the first kernel compiles. Numba types
# ``a[i]`` and ``a[i] = x`` by trying the templates of ``getitem`` / ``setitem`` in the order
# they were installed until one accepts; the first compile of a process with ``cache=True``
# installs the ``@overload`` templates of str, bytes, list, tuple and the typed dict and list
# ahead of the array template, and every array index of every kernel was then typed through
# all seven (twice: with and without literal arguments). Loaded in the typing context's own
# order, the array template is tried first (tests/test_numba_setup.py; what it saves:
# docs/mechanics.md, "First use"). track._config and contact._config import this module
# first, for a process that imports only those.
_cpu_target.typing_context.refresh()

#: Options for every numba kernel of the package (``fastmath`` stays off).
JIT = dict(cache=True, nogil=True, fastmath=False)
#: kernels called only from other kernels: no CPython or C wrapper is generated (their
#: argument unboxing costs compile time, most of all for long argument lists)
JIT_INNER = dict(JIT, no_cpython_wrapper=True, no_cfunc_wrapper=True)


@dataclass(frozen=True)
class Tolerances:
    """Named tolerances used by library code (relative unless stated)."""

    #: two positions of a C0 joint (repeated parameter) must agree to this, relative to the
    #: mesh size, absolute floor ``joint_abs``.
    joint_rel: float = 1e-9
    joint_abs: float = 1e-12
    #: second derivatives on both sides of a node agree to this (relative to their scale) for the
    #: node to count as C2 in :func:`ancf.to_bspline`.
    c2_rel: float = 1e-9
    #: first derivatives on both sides agree to this for a node to count as C1.
    c1_rel: float = 1e-9
    #: a derivative jump below this many ulps of the rounding of its two evaluations is
    #: round-off (continuity detection of meshes without a record, :func:`ancf.to_bspline`).
    rounding_ulps: float = 64.0
    #: adaptive quadrature for arc length.
    arc_length_rel: float = 1e-12
    #: closest-point Newton iteration.
    closest_point_abs: float = 1e-13
    #: nodal frames given to :mod:`ancf.rotation` must satisfy ``|A^T A - I| <=`` this
    #: (and unit quaternions ``| |q| - 1 | <=`` this).
    frame_orthonormal: float = 1e-9
    #: track Euler angles are refused where ``cos(theta)`` falls below this (vertical tangent).
    gimbal_lock: float = 1e-8


TOL = Tolerances()


# ---------------------------------------------------------------- mechanics (ancf.solve)
@dataclass(frozen=True)
class MechanicsTolerances:
    """Named tolerances of the mechanics solvers."""

    #: static Newton: an update below ``newton_step * L`` counts as converged (round-off floor
    #: of very stiff axial terms; reported as ``StaticResult.converged_by == "update"``).
    newton_step: float = 1e-12
    #: static Newton: a stalled residual (no halving in two iterations) with an update below
    #: ``newton_stall * L`` counts as converged (round-off floor; ``converged_by ==
    #: "round-off floor"``).
    newton_stall: float = 1e-9
    #: Cable3 axial term: share ``theta = 1 / (1 + c EA L_e^2 / EI)`` of the full Gauss rule
    #: blended with the locking-free Lobatto rule (``c``; see ancf.forces).
    axial_blend: float = 0.3
    #: a C0 joint of the mesh counts as collinear (a rigid joint is then the exact linear slope
    #: tie of :class:`ancf.Model`) when the sine of the angle between its two reference slopes
    #: is at most this.
    joint_collinear: float = 1e-9
    #: rigid kink joint of :class:`ancf.Model`: penalty ``k/2 |w - R0 u|^2`` on the two unit
    #: slopes with ``k = joint_stiffness * EI / l`` (``l`` the shorter adjacent element): the
    #: joint's rotational compliance is ``1 / joint_stiffness`` of an element's.
    joint_stiffness: float = 1e4


MECH = MechanicsTolerances()
