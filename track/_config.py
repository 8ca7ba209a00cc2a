"""Numba options and the named tolerances of :mod:`track`, in one place."""

from __future__ import annotations

from dataclasses import dataclass

import ancf._config  # noqa: F401  (numba's typing registries loaded before any kernel compiles)

#: Options for every numba kernel of :mod:`track` (``fastmath`` stays off, results are cached).
JIT = dict(nopython=True, cache=True, nogil=True, fastmath=False)
#: kernels called only from other kernels: no CPython or C wrapper is generated (unboxing
#: their arguments would cost compile time for nothing)
JIT_INNER = dict(JIT, no_cpython_wrapper=True, no_cfunc_wrapper=True)
#: the same for small helpers called per station from other kernels, inlined at the numba IR
#: level (a call passing many arrays would otherwise dominate their cost).
JIT_INLINE = dict(JIT, inline="always")


@dataclass(frozen=True)
class Tolerances:
    """Named tolerances used by library code of :mod:`track`."""

    #: a station may exceed ``[0, length]`` by ``station_rel * length + station_abs`` (metres)
    #: and is then clipped; beyond that it is a :class:`~track.errors.StationError`.
    station_rel: float = 1e-12
    station_abs: float = 1e-12
    #: joints of the three layouts closer than ``joint_merge_rel * length + joint_merge_abs``
    #: (metres) count as one joint in :attr:`Alignment.joints`.
    joint_merge_rel: float = 1e-12
    joint_merge_abs: float = 1e-9
    #: lengths of the vertical / cant lists may exceed the horizontal length by this (relative).
    layout_length_rel: float = 1e-9
    #: curvature values (1/m) on both sides of a joint count as equal within
    #: ``curvature_abs + curvature_rel * max(|k_left|, |k_right|)``.
    curvature_abs: float = 1e-10
    curvature_rel: float = 1e-8
    #: grades (dimensionless) on both sides of a joint count as equal within this.
    grade_abs: float = 1e-10
    #: rail head elevations (m) on both sides of a joint count as equal within this.
    cant_abs: float = 1e-9
    #: any other one-sided derivative compared by :meth:`Alignment.joint_continuity`
    #: counts as continuous within ``derivative_abs + derivative_rel * scale``.
    derivative_abs: float = 1e-10
    derivative_rel: float = 1e-8
    #: largest horizontal angle change (rad) of one Gauss-Legendre panel of a spiral.
    panel_angle: float = 0.25
    #: fewest panels per quadrature spiral (resolves the shape of the law).
    panel_min: int = 4
    #: a clothoid is evaluated with Fresnel integrals while the normalised parent parameter
    #: ``|w| = |s + k_start / c| sqrt(|c| / pi)`` stays below this; beyond it (near-circular
    #: spirals, where the Fresnel difference cancels) by Gauss-Legendre quadrature.
    fresnel_max_parent: float = 50.0
    #: Newton iteration for the abscissa of a cubic parabola at a given arc length (metres).
    cubic_newton_abs: float = 1e-13
    cubic_newton_maxiter: int = 30


TOL = Tolerances()


@dataclass
class Limits:
    """Size limits checked before :mod:`track` allocates a table derived from user numbers.

    Adjust with :func:`set_limits`; exceeding one raises :class:`~track.errors.LimitError`
    naming the value and the limit.
    """

    #: most entries of one internal table of an :class:`~track.alignment.Alignment`: the
    #: Gauss-Legendre panels of one spiral (about ``L max|kappa| / panel_angle``) and the
    #: arc-length panels of the alignment (about ``length / 100 m``). 10**6 is 100,000 km of
    #: track, or a spiral turning 250,000 rad.
    max_table: int = 1_000_000


LIMITS = Limits()


def set_limits(**limits: int) -> dict[str, int]:
    """Change size limits of :data:`LIMITS`; returns the previous values (to restore them).

    Parameters
    ----------
    **limits : int
        ``max_table=...`` (positive integer).

    Examples
    --------
    >>> from track._config import set_limits
    >>> old = set_limits(max_table=2_000_000)
    >>> set_limits(**old)
    {'max_table': 2000000}
    """
    from track.errors import TrackError

    old = {}
    for name, value in limits.items():
        if not hasattr(LIMITS, name):
            raise TrackError(f"unknown limit {name!r}; known: {sorted(vars(LIMITS))}")
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise TrackError(f"limit {name} must be a positive integer, got {value!r}")
        old[name] = getattr(LIMITS, name)
    for name, value in limits.items():
        setattr(LIMITS, name, int(value))
    return old
