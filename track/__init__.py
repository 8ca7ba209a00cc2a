"""Track geometry from industry inputs: alignments, Euler-angle track frames, rails.

Conventions
-----------
Units
    SI inside (m, rad, m/s); industry units (degree of curve, inches, feet, mm, percent and
    permille grade, mph, km/h) only at the edges, through :mod:`track.units`.
Global frame
    Right-handed, Z up; an alignment starts at a given point and heading (default origin,
    heading +X).
Stations
    The track parameter ``u`` is the station: the horizontal (plan-projected) distance along
    the alignment, as in design practice, LandXML and IFC 4.3. The 3D centreline arc length
    is ``Alignment.arc_length(u)``; the two are never mixed silently.
Track frame
    ``A(u) = Rz(psi) Ry(-theta) Rx(phi)``, columns ``t`` (tangent), ``j`` (lateral, left),
    ``k`` (up). ``psi`` heading counter-clockwise from +X (continuous, not wrapped);
    curvature ``kappa = dpsi/du > 0`` to the left; ``theta = atan(grade)``, positive
    uphill; ``phi`` bank, positive raises the left rail, ``sin(phi) = (D_left - D_right)/b``
    with ``b`` the rail head distance (default 1.5 m).
Cant
    Rail head elevations (left, right) relative to the gradient line, per segment (IFC);
    the centreline point is the gradient-line point raised by ``(D_left + D_right)/2``.
Arrays
    Points ``(m, 3)``, frames ``(m, 3, 3)`` with the axes as columns, placements
    ``(m, 4, 4)``; scalar in gives the trailing shape only.

Alignment (:mod:`track.alignment`)
----------------------------------
Line, Arc, Spiral -- horizontal segments
Grade, VerticalCurve -- vertical segments
Cant -- cant segments (``Cant.superelevation`` from an outer-rail superelevation)
Alignment -- the chained layouts: position, frame, euler, curvature, grade, cant, arc_length,
    placement, joints, joint_continuity
JointContinuity, ContinuityWarning (CurvatureJumpWarning, RailGapWarning) -- what joins how

Rails, profiles, surfaces (:mod:`track.rails`, :mod:`track.profiles`, :mod:`track.surface`)
--------------------------------------------------------------------------------------------
RailPair -- left/right rail curves of an alignment: position, tangent, profile_frame (zero
    yaw), pitch, relative_pitch, to_ancf, to_bspline
RailCurve -- one rail; ancf_rail_errors -- ANCF rail error against element length
RailSweep, SweepSample -- the public sweep protocol (rail point and profile frame with two
    station derivatives) that RailCurve, AncfRailSweep (a rail as an ANCF mesh) and
    BSplineRailSweep (a rail as a B-spline) implement
RailProfile -- rail profiles (60E1 from data, .prr and two-column readers, inclination)
RailSurface, BSplineSurface, rail_surfaces -- swept rail surfaces over any RailSweep: normals,
    principal curvatures, locate (the inverse), B-spline surface, trimesh

Scenarios (:mod:`track.scenarios`)
----------------------------------
default_alignment, default_track, TrackScenario -- the built-in default track of the main job

Exports (:mod:`track.export`)
-----------------------------
export_rails -- both rails as IGES/STEP/DXF curves and surfaces, STL/PLY/OBJ/GLB meshes
rail_curves, rail_surface_splines -- the rails' B-spline curves and head surfaces

Input files (:mod:`track.io`)
-----------------------------
read_design_table, design_table_from_rows -- industry design tables (CSV, TOML, rows)
read_landxml -- LandXML 1.2 alignments with Profile and Cant
read_ifc -- IFC 4.3 alignments through ifcopenshell (optional extra ``ifc``)

Transition laws (:mod:`track.transitions`)
------------------------------------------
blend, blend_integral, canonical_law, LAWS

Units (:mod:`track.units`)
--------------------------
convert, degree_of_curve_to_radius, radius_to_degree_of_curve, degree_of_curve_to_curvature,
curvature_to_degree_of_curve, bank_angle, equilibrium_cant, cant_deficiency, max_speed, ...

Errors and limits (:mod:`track.errors`, :mod:`track._config`)
--------------------------------------------------------------
TrackError and its subclasses SegmentError, ContinuityError, StationError, CantError,
UnitError, FormatError, ProfileFormatError, GeometryError, LimitError; set_limits -- the
size limits checked before tables are allocated.
"""

from track.alignment import (
    Alignment,
    Arc,
    Cant,
    ContinuityWarning,
    CurvatureJumpWarning,
    Grade,
    JointContinuity,
    Line,
    RailGapWarning,
    Spiral,
    VerticalCurve,
)
from track.errors import (
    CantError,
    ContinuityError,
    FormatError,
    GeometryError,
    LimitError,
    ProfileFormatError,
    SegmentError,
    StationError,
    TrackError,
    UnitError,
)
from track.profiles import RailProfile
from track.rails import (
    AncfRailSweep,
    BSplineRailSweep,
    RailCurve,
    RailPair,
    RailSweep,
    SweepSample,
    ancf_rail_errors,
)
from track.surface import BSplineSurface, RailSurface, rail_surfaces
from track.scenarios import TrackScenario, default_alignment, default_track
from track.export import export_rails, rail_curves, rail_surface_splines
from track.io import design_table_from_rows, read_design_table, read_ifc, read_landxml
from track.transitions import LAWS, blend, blend_integral, canonical_law
from track.units import convert
from track._config import set_limits

__all__ = [
    # alignment
    "Line",
    "Arc",
    "Spiral",
    "Grade",
    "VerticalCurve",
    "Cant",
    "Alignment",
    "JointContinuity",
    "ContinuityWarning",
    "CurvatureJumpWarning",
    "RailGapWarning",
    # rails, profiles, surfaces
    "RailPair",
    "RailCurve",
    "ancf_rail_errors",
    "RailSweep",
    "SweepSample",
    "AncfRailSweep",
    "BSplineRailSweep",
    "RailProfile",
    "RailSurface",
    "BSplineSurface",
    "rail_surfaces",
    # scenarios
    "default_alignment",
    "default_track",
    "TrackScenario",
    # exports
    "export_rails",
    "rail_curves",
    "rail_surface_splines",
    # input files
    "read_design_table",
    "design_table_from_rows",
    "read_landxml",
    "read_ifc",
    # transitions
    "LAWS",
    "blend",
    "blend_integral",
    "canonical_law",
    # units
    "convert",
    # errors
    "TrackError",
    "SegmentError",
    "ContinuityError",
    "StationError",
    "CantError",
    "UnitError",
    "FormatError",
    "ProfileFormatError",
    "GeometryError",
    "LimitError",
    "set_limits",
]
