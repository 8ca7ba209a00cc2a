"""Numba options and the named tolerances of :mod:`contact`, in one place."""

from __future__ import annotations

from dataclasses import dataclass

import ancf._config  # noqa: F401  (numba's typing registries loaded before any kernel compiles)

#: Options for every numba kernel of :mod:`contact` (``fastmath`` stays off, results cached).
JIT = dict(nopython=True, cache=True, nogil=True, fastmath=False)
#: kernels called only from other kernels: no CPython or C wrapper is generated (unboxing
#: their arguments would cost compile time for nothing)
JIT_INNER = dict(JIT, no_cpython_wrapper=True, no_cfunc_wrapper=True)


@dataclass(frozen=True)
class Tolerances:
    """Named tolerances and sampling steps of :mod:`contact` (lengths in m)."""

    #: lateral step of the wheel profile table the contact search scans
    wheel_step: float = 1e-4
    #: lateral step at which the search scans the gap for its minima (a multiple of
    #: ``wheel_step``); minima closer than about twice this merge
    scan_step: float = 5e-4
    #: lateral step of the rail cross-section table (the rail is evaluated there)
    rail_step: float = 1e-4
    #: sampling step of the analytic S1002 profile between its section joins
    s1002_step: float = 5e-5
    #: two gap minima are distinct contacts only if the gap rises between them by more than
    #: this above the higher of the two
    prominence: float = 1e-6
    #: gap minima more than this above the lowest one of the wheel are not reported
    report_window: float = 2e-3
    #: rigid-contact tables (Delta r): refine only the minima within this of the lowest one
    #: (above the sampling error of a minimum's gap at ``scan_step``, about 2e-6 m)
    table_window: float = 2e-5
    #: most contact points reported per wheel
    max_contacts: int = 6
    #: refinement of a gap minimum (golden section, then parabolic steps): it stops at a
    #: parabolic step below this (m)
    refine_abs: float = 1e-11
    #: Newton iteration of the full 3D search: tolerance on the parameters (m or rad)
    newton_abs: float = 1e-11
    newton_iterations: int = 30
    #: wheelset equilibrium: force residual relative to the load
    equilibrium_rel: float = 1e-6
    equilibrium_iterations: int = 60
    #: rigid contact (zero gap) of both wheels: tolerance on the gap
    rigid_abs: float = 1e-9


TOL = Tolerances()
