"""Wheel-rail contact on ANCF rail surfaces: wheel profiles, contact search, normal and
tangential contact.

Conventions
-----------
Units
    SI inside (m, N, Pa, rad; the spin creepage in 1/m); profile files in mm are converted on
    load.
Profiles
    ``(n, 2)`` arrays of ``(y, z)`` in the rail or wheel profile frame, ``y`` towards the
    field side, ``z`` up; wheel origin at the taping line (rolling radius ``r0 - z``).
Track and wheelset
    Poses are relative to the track frame ``A(u) = [t, j, k]`` at the station ``u``
    (``j`` to the left, ``k`` up); each rail is searched in its own profile frame.
Curvatures
    Principal curvatures are convex positive; index 0 the rolling direction, 1 lateral.
Forces
    On the wheel, in the contact frame ``[t, l, n]``, with the sign of Kalker's linear theory
    (``Fx = -G c^2 C11 xi``).

Wheels (:mod:`contact.wheels`)
------------------------------
WheelProfile -- S1002 (EN 13715, analytic), ``.prw`` and two-column files, conical wheels
Wheelset, WheelsetPose -- two profiles on an axle, back-to-back, radii, pose (*contract*)
s1002_height -- the analytic S1002 profile

Contact search (:mod:`contact.search`)
--------------------------------------
TrackSection, RailSection -- the rail cross-sections and track frame at a station
wheelset_contacts -- every gap minimum of both wheels (contact locus; planar at zero yaw)
search_3d -- full 3D common-normal solution on the rail surfaces
ContactSet -- contact points of one wheel

Normal contact and equilibrium (:mod:`contact.hertz`, :mod:`contact.equilibrium`)
--------------------------------------------------------------------------------
HertzEllipse, combined_curvatures, effective_modulus, ellipse, load_from_approach -- Hertz
Material, normal_contact, rigid_contact, equilibrium -- Hertz loads shared by penetration
ContactEvaluator, WheelsetCreep -- search and Hertz (``evaluate``), and with creepages and
    FASTSIM on every contact (``evaluate_creep``), of a wheelset in one numba kernel

Tables (:mod:`contact.conicity`)
--------------------------------
rolling_radius_table -- Delta r, contact angles and positions over lateral shift
equivalent_conicity -- EN 15302 Annex B

Tangential contact (:mod:`contact.kalker`, :mod:`contact.creep`, :mod:`contact.creepage`)
----------------------------------------------------------------------------------------
CreepCoefficients, coefficients, linear_forces -- Kalker's creep coefficients, linear theory
CreepForces, contact_creep, fastsim, flexibilities, shen_hedrick_elkins, polach, to_track,
    y_over_q, nadal_limit -- creep force laws, frames, derailment
Creepages, contact_frames, creepages, wheelset_velocity, rolling_moment, solve_pitch_rate --
    creepages from the wheelset's velocities

Runs along a track (:mod:`contact.run`, :mod:`contact.sweeps`)
--------------------------------------------------------------
Vehicle, RunResult -- a wheelset or bogie along an alignment (:func:`contact.run.run`), exact
    against shared rail geometry
sweep, Case -- scenario grids through any ``concurrent.futures`` executor

Errors (:mod:`contact.errors`)
------------------------------
ContactError and its subclasses ProfileError, WheelsetError, NoContactError, MaterialError,
LoadError, CreepError, ConvergenceError, ConformalContactError
"""

from contact.conicity import RollingRadiusTable, equivalent_conicity, rolling_radius_table
from contact.creep import (
    CreepForces, contact_creep, fastsim, flexibilities, nadal_limit, polach, shen_hedrick_elkins,
    to_track, y_over_q,
)
from contact.creepage import (
    Creepages, contact_frames, creepages, rolling_moment, solve_pitch_rate, wheelset_velocity,
)
from contact.equilibrium import (
    ContactEvaluator, Equilibrium, Material, NormalContact, WheelsetCreep, equilibrium,
    normal_contact,
    rigid_contact,
)
from contact.errors import (
    ConformalContactError, ContactError, ConvergenceError, CreepError, LoadError, MaterialError,
    NoContactError, ProfileError, WheelsetError,
)
from contact.hertz import (
    HertzEllipse, combined_curvatures, effective_modulus, ellipse, load_from_approach,
)
from contact.kalker import CreepCoefficients, coefficients, linear_forces
from contact.run import RunResult, Vehicle
from contact.search import ContactSet, RailSection, TrackSection, search_3d, wheelset_contacts
from contact.sweeps import Case, sweep
from contact.wheels import WheelProfile, Wheelset, WheelsetPose, s1002_height

__all__: list[str] = [
    # wheels
    "WheelProfile", "Wheelset", "WheelsetPose", "s1002_height",
    # contact search
    "TrackSection", "RailSection", "ContactSet", "wheelset_contacts", "search_3d",
    # normal contact (Hertz) and equilibrium
    "HertzEllipse", "combined_curvatures", "effective_modulus", "ellipse", "load_from_approach",
    "Material", "NormalContact", "Equilibrium", "ContactEvaluator", "WheelsetCreep", "normal_contact",
    "rigid_contact", "equilibrium",
    # tables
    "RollingRadiusTable", "rolling_radius_table", "equivalent_conicity",
    # Kalker's linear theory
    "CreepCoefficients", "coefficients", "linear_forces",
    # creep force laws, frames, derailment
    "CreepForces", "contact_creep", "fastsim", "flexibilities", "shen_hedrick_elkins", "polach",
    "to_track", "y_over_q", "nadal_limit",
    # creepages
    "Creepages", "contact_frames", "creepages", "wheelset_velocity", "rolling_moment",
    "solve_pitch_rate",
    # runs along a track (the function is contact.run.run)
    "Vehicle", "RunResult", "sweep", "Case",
    # errors
    "ContactError", "ProfileError", "WheelsetError", "NoContactError", "MaterialError",
    "LoadError", "CreepError", "ConvergenceError", "ConformalContactError",
]
