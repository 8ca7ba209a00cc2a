"""Wheel-rail contact on ANCF rail surfaces.

Conventions: SI units (m, N, kg, s, rad); profiles are ``(n, 2)`` arrays of ``(y, z)`` in
the rail or wheel profile frame, ``y`` towards the field side, ``z`` up.

Normal and tangential contact
-----------------------------
- :mod:`contact.hertz` - ``combined_curvatures``, ``ellipse`` (:class:`HertzEllipse`),
  ``load_from_approach``, ``effective_modulus``.
- :mod:`contact.kalker` - Kalker's creep coefficients ``coefficients`` and ``linear_forces``.
- :mod:`contact.creep` - ``fastsim``, ``contact_creep`` (frames, creepages and FASTSIM in one
  call), ``shen_hedrick_elkins``, ``polach``, ``flexibilities``,
  ``to_track``, ``y_over_q``, ``nadal_limit``.
- :mod:`contact.creepage` - ``contact_frames``, ``creepages``, ``wheelset_velocity``,
  ``rolling_moment``, ``solve_pitch_rate``.

Forces are on the wheel, in the contact frame ``[t, l, n]``, with the sign of Kalker's linear
theory (``Fx = -G c^2 C11 xi``).
"""

from contact.creep import (
    CreepForces, contact_creep, fastsim, flexibilities, nadal_limit, polach, shen_hedrick_elkins,
    to_track, y_over_q,
)
from contact.creepage import (
    Creepages, contact_frames, creepages, rolling_moment, solve_pitch_rate, wheelset_velocity,
)
from contact.hertz import (
    HertzEllipse, combined_curvatures, effective_modulus, ellipse, load_from_approach,
)
from contact.kalker import CreepCoefficients, coefficients, linear_forces

__all__: list[str] = [
    # normal contact (Hertz)
    "HertzEllipse", "combined_curvatures", "effective_modulus", "ellipse", "load_from_approach",
    # Kalker's linear theory
    "CreepCoefficients", "coefficients", "linear_forces",
    # creep force laws, frames, derailment
    "CreepForces", "contact_creep", "fastsim", "flexibilities", "shen_hedrick_elkins", "polach",
    "to_track", "y_over_q", "nadal_limit",
    # creepages
    "Creepages", "contact_frames", "creepages", "wheelset_velocity", "rolling_moment",
    "solve_pitch_rate",
]
