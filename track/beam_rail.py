"""A rail given as a fully parameterised ANCF beam (:class:`ancf.BeamMesh`), as a rail sweep.

:class:`BeamRailSweep` implements :class:`track.rails.RailSweep` with the profile frame taken
from the beam's **own** cross-section gradients: the tangent ``T = r_x / |r_x|`` of the
centreline and the lateral axis ``r_y`` orthonormalised against it
(:func:`track.rails.zero_yaw_frame`), so a rail that bends and twists under load carries its
profile with it (for the contact layer). Stations map to the beam's parameter as for
:class:`track.rails.AncfRailSweep`; the reference beam comes from
:meth:`track.rails.RailCurve.to_ancf` with ``element="beam"`` (section vectors = the rail's
profile frame at the nodes). Convergence and the twist check: ``docs/beam.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

import ancf
from track.errors import GeometryError
from track.rails import AncfRailSweep, Parameter, RailCurve, Tear

__all__ = ["BeamRailSweep"]


class BeamRailSweep(AncfRailSweep):
    """A rail given as an :class:`ancf.BeamMesh` (e.g. a deformed one, ``result.mesh``).

    Parameters
    ----------
    mesh : ancf.BeamMesh
        Parameter as :meth:`RailCurve.to_ancf` (the rail's arc length by default).
    rail : RailCurve
        The exact rail the beam stands for (station map, breakpoints).
    parameter : {"arc_length", "station"}

    Notes
    -----
    The lateral axis is the beam's ``r_y(x(u))``, linear in each element, so the profile
    frame is C0 at the nodes: :attr:`breakpoint_continuity` is at most 1 at interior
    breakpoints (the frame one order less smooth than the rail point), and the frame of
    the reference beam converges to the exact profile frame as ``h^2``.

    Examples
    --------
    >>> from track.alignment import Alignment, Arc
    >>> from track.rails import RailPair
    >>> rail = RailPair(Alignment([Arc(40.0, 1 / 200.0)])).left
    >>> sweep = BeamRailSweep.from_rail(rail, 5.0)
    >>> bool(np.abs(sweep.sweep(12.5).frame - rail.profile_frame(12.5)).max() < 1e-5)
    True
    """

    _what = "beam mesh"

    def __init__(self, mesh: ancf.BeamMesh, rail: RailCurve, parameter: Parameter = "arc_length"):
        if not isinstance(mesh, ancf.BeamMesh):
            raise GeometryError(f"mesh must be an ancf.BeamMesh, got {type(mesh).__name__}")
        super().__init__(mesh, rail, parameter)

    @classmethod
    def from_rail(cls, rail: RailCurve, element_length: float, c2: bool = False,
                  parameter: Parameter = "arc_length", tear: Tear = "raise") -> BeamRailSweep:
        """The sweep along the stress-free beam
        ``rail.to_ancf(element_length, 3, c2, parameter, tear, element="beam")``."""
        return cls(rail.to_ancf(element_length, 3, c2, parameter, tear, element="beam"), rail,
                   parameter)

    @property
    def breakpoint_continuity(self) -> NDArray[np.int64]:
        """(n,) int: as :attr:`AncfRailSweep.breakpoint_continuity`, at most 1 at interior
        breakpoints (the beam's section field, hence the frame, is C0 at its nodes)."""
        c = super().breakpoint_continuity
        c[1:-1] = np.minimum(c[1:-1], 1)
        return c

    def lateral_axis(self, u: NDArray, x: tuple[NDArray, ...], track: dict) -> tuple[NDArray, ...]:
        r"""The beam's section gradient :math:`j = r_y(x(u))` and its station derivatives
        :math:`j_u = r_y' x'`, :math:`j_{uu} = r_y' x''` (``r_y`` is linear in each element,
        :math:`r_y'' = 0`); ``track`` is not used. Shapes as
        :meth:`AncfRailSweep.lateral_axis`."""
        mesh = self.mesh
        j = [mesh.evaluate_gradient(x[0], "y")]
        if len(x) > 1:
            g1 = mesh.evaluate_gradient(x[0], "y", 1)
            j.append(g1 * x[1][:, None])
            if len(x) > 2:
                j.append(g1 * x[2][:, None])
        return tuple(j)
