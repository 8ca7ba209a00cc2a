"""ANCF cable geometry: elements, meshes, curve fitting and exact B-spline conversion.

Conventions (SI units, float64 throughout):

- points are rows ``(n, 3)``; frames ``(n, 3, 3)`` with the axes as columns;
- nodal coordinates form one flat vector ``q``, node-major: ``[r, r_x]`` per node for the
  cubic cable ``Cable3``, ``[r, r_x, r_xx]`` for the quintic ``Cable5``;
- ``x`` is the reference parameter (arc length of the reference configuration); inside an
  element ``xi = (x - x_e) / L_e`` in ``[0, 1]``; a repeated node parameter is a C0 joint;
- B-splines are ``scipy.interpolate.BSpline`` with ``c`` of shape ``(n_ctrl, 3)``, clamped
  knots and the same parameter ``x`` as the mesh.

Elements
--------
Cable3, Cable5 -- two-node Hermite cable elements (``ancf.elements``)
Beam3243       -- fully parameterised two-node beam ``[r, r_x, r_y, r_z]`` (``ancf.beam``)

Meshes and geometry
-------------------
CableMesh      -- mesh of cable elements; evaluation, curvature, torsion, frames, length;
                  its continuity record (``continuity``, ``c1_nodes``)
BeamMesh       -- mesh of Beam3243 elements (``straight``, ``from_curve``,
                  ``evaluate_gradient``); BeamOptions (locking remedies), BeamSystem
interpolate    -- a mesh through nodal values (C1, C2-constrained cubic, or quintic),
                  recording its continuity
fit            -- sample a parametric curve and interpolate it
curvature, torsion, frenet, arc_length, closest_point

B-splines
---------
to_bspline, from_bspline -- exact conversion both ways
RationalBSpline          -- NURBS curves as (homogeneous BSpline, weights)
c2_constraints, c2_basis -- C2 as linear constraints ``C q = 0`` or ``q = B d``
BSplineSurface           -- tensor-product (optionally rational) B-spline surface

Mechanics
---------
Section        -- cross-section and material (``Section.rectangle``, ``Section.circle``)
Model          -- mesh + section + boundary conditions (clamp, pin, fix), loads (point_force,
                  end_moment, gravity, distributed_load), C2 elimination (``c2=True``),
                  mesh joints rigid (default) or hinges (``joints=``)
System         -- the assembled model the solvers share: q = q_p + T d, residual, tangent,
                  mass, force contributions (``ancf.system``)
solve_static   -- Newton-Raphson with adaptive load stepping -> StaticResult (.q, .mesh)
solve_dynamic  -- generalised-alpha (Chung-Hulbert) time integration -> DynamicResult
eigen          -- natural frequencies (rad/s, ascending) and modes
elastic_forces, strain_energy, mass_matrix -- elastic-line cable forces (ancf.forces)
AnisotropicSectionWarning -- a section with I_y != I_z given to the isotropic cable

Rotation fields
---------------
RotationField        -- rotation-based beam geometry: Euler-angle, rotation-vector, SLERP,
                        Crisfield-Jelenic and SO(3)-Hermite interpolation of nodal frames; the
                        integrated centreline C_R, displacement curve C_r, closure gap
interpolation_errors -- errors of a rotation field or an ANCF mesh against an exact framed curve
objectivity          -- defect of an interpolation under a rigid rotation of the nodal data
(SO(3) maps and Euler angles: ``ancf.so3``; reference curves: ``ancf.reference_curves``;
all of them: ``ancf.rotation``)

CAD exchange (``import ancf.cad``)
----------------------------------
write_iges, write_step, write_dxf, write_mesh, write -- IGES 5.3, STEP AP214, DXF SPLINE and
                                                      STL/PLY/OBJ/GLB files (``ancf.cad``)

Errors
------
AncfError, MeshError, ParameterError, BSplineError, ConvergenceError, LimitError;
set_limits -- the size limits checked before allocation (``ancf._validate.LIMITS``)
"""

from ancf.bspline import (
    RationalBSpline,
    c2_basis,
    c2_constraints,
    from_bspline,
    knot_multiplicities,
    to_bspline,
)
from ancf.bspline_surface import BSplineSurface
from ancf.elements import Beam3243, Cable3, Cable5
from ancf.beam import BeamMesh, BeamOptions, BeamSystem
from ancf.errors import AncfError, BSplineError, ConvergenceError, LimitError, MeshError, ParameterError
from ancf._validate import set_limits
from ancf.forces import elastic_forces, mass_matrix, strain_energy
from ancf.geometry import arc_length, closest_point, curvature, fit, frenet, torsion
from ancf._interpolate import interpolate
from ancf.mesh import CableMesh
from ancf.model import AnisotropicSectionWarning, Model, Section
from ancf.rotation import RotationField, interpolation_errors, objectivity
from ancf.solve import DynamicResult, StaticResult, eigen, solve_dynamic, solve_static
from ancf.system import System

__version__ = "0.1.0"

__all__ = [
    # elements
    "Cable3",
    "Cable5",
    "Beam3243",
    "BeamMesh",
    "BeamOptions",
    "BeamSystem",
    # meshes and geometry
    "CableMesh",
    "interpolate",
    "fit",
    "curvature",
    "torsion",
    "frenet",
    "arc_length",
    "closest_point",
    # B-splines
    "to_bspline",
    "from_bspline",
    "RationalBSpline",
    "c2_constraints",
    "c2_basis",
    "knot_multiplicities",
    "BSplineSurface",
    # mechanics
    "Section",
    "Model",
    "System",
    "solve_static",
    "solve_dynamic",
    "eigen",
    "StaticResult",
    "DynamicResult",
    "elastic_forces",
    "strain_energy",
    "mass_matrix",
    "AnisotropicSectionWarning",
    # rotation fields
    "RotationField",
    "interpolation_errors",
    "objectivity",
    # errors
    "AncfError",
    "MeshError",
    "ParameterError",
    "BSplineError",
    "ConvergenceError",
    "LimitError",
    "set_limits",
]
