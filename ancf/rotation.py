"""Rotation-based interpolation of space curves, for the comparison with ANCF (one namespace).

Re-exports, by topic:

- :mod:`ancf.so3`: :func:`~ancf.so3.exp`, :func:`~ancf.so3.log`, :func:`~ancf.so3.hat`,
  :func:`rotation_angle`, :func:`as_frames` (matrices ``(n, 3, 3)`` or scalar-last quaternions
  ``(n, 4)``), track Euler angles :func:`euler_angles`, :func:`frames_from_euler`,
  :func:`euler_angular_velocity`;
- :mod:`ancf.rotation_field`: :class:`RotationField` (Euler-angle, rotation-vector, SLERP,
  Crisfield-Jelenić and SO(3)-Hermite interpolation of nodal frames; the curves C_R and C_r),
  :data:`METHODS`, :func:`rotation_field`;
- :mod:`ancf.reference_curves`: :class:`FramedCurve`, :func:`circular_arc`, :func:`helix`,
  :func:`clothoid`, :func:`bloss_spiral`, :class:`AlignmentCurve`;
- :mod:`ancf.rotation_study`: :func:`interpolation_errors`, :func:`objectivity`,
  :func:`ancf_mesh`, :data:`ANCF_METHODS`.

Examples
--------
>>> import numpy as np
>>> from ancf.rotation import RotationField, helix
>>> c = helix(1.0, 0.5, np.pi)
>>> x = np.linspace(0.0, c.length, 5)
>>> r, F, omega = c.nodes(x)
>>> s = np.linspace(0.0, c.length, 7)
>>> bool(np.abs(RotationField(x, r, F, "cj").centreline(s) - c.position(s)).max() < 1e-14)
True
"""

from ancf.reference_curves import (
    AlignmentCurve,
    FramedCurve,
    bloss_spiral,
    circular_arc,
    clothoid,
    helix,
)
from ancf.rotation_field import METHODS, RotationField, rotation_field
from ancf.rotation_study import ANCF_METHODS, ancf_mesh, interpolation_errors, objectivity
from ancf.so3 import (
    as_frames,
    euler_angles,
    euler_angular_velocity,
    exp,
    frames_from_euler,
    hat,
    log,
    rotation_angle,
)

__all__ = [
    "METHODS",
    "ANCF_METHODS",
    "RotationField",
    "rotation_field",
    "as_frames",
    "euler_angles",
    "frames_from_euler",
    "euler_angular_velocity",
    "exp",
    "log",
    "hat",
    "rotation_angle",
    "FramedCurve",
    "AlignmentCurve",
    "circular_arc",
    "helix",
    "clothoid",
    "bloss_spiral",
    "ancf_mesh",
    "interpolation_errors",
    "objectivity",
]
