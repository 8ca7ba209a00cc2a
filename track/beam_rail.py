"""A rail given as a fully parameterised ANCF beam (:class:`ancf.BeamMesh`), as a rail sweep.

:class:`BeamRailSweep` implements :class:`track.rails.RailSweep` with the profile frame taken
from the beam's **own** cross-section gradients: the tangent ``T = r_x / |r_x|`` of the
centreline and the lateral axis ``r_y`` orthonormalised against it
(:func:`track.rails.zero_yaw_frame`), so a rail that bends and twists under load carries its
profile with it (for the contact layer). Stations map to the beam's parameter as for
:class:`track.rails.AncfRailSweep`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

import ancf
from track.errors import GeometryError
from track.rails import (AncfRailSweep, Parameter, RailCurve, SweepSample, _sweep_der, _unit,
                         zero_yaw_frame)

__all__ = ["BeamRailSweep"]


class BeamRailSweep(AncfRailSweep):
    """A rail given as an :class:`ancf.BeamMesh` (e.g. a deformed one, ``result.mesh``).

    Parameters
    ----------
    mesh : ancf.BeamMesh
        Parameter as :meth:`RailCurve.to_ancf` (the rail's arc length by default).
    rail : RailCurve
    parameter : {"arc_length", "station"}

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
                  parameter: Parameter = "arc_length", tear="raise") -> BeamRailSweep:
        """A stress-free beam along ``rail.to_ancf(element_length, 3, c2, ...)`` with the
        track frame's up axis at the nodes as the section's up direction (cant included)."""
        cable = rail.to_ancf(element_length, 3, c2, parameter, tear)
        x = cable.x
        uu = x if parameter == "station" else rail.station(np.clip(x, 0.0, rail.length))
        up = rail._frame_derivatives(np.asarray(uu, dtype=float), 0)[0][:, :, 2]
        return cls(ancf.BeamMesh.from_curve(cable, up=up), rail, parameter)

    def _nodes(self) -> tuple[NDArray, NDArray]:
        """Node parameters; the centreline is C1 at the nodes (2 at the ends)."""
        x = np.asarray(self.mesh.x, dtype=float)
        cont = np.full(x.size, 1, dtype=np.int64)
        cont[[0, -1]] = 2
        return x, cont

    def sweep(self, u: ArrayLike, der: int = 2) -> SweepSample:
        """The sweep at stations ``u``: ``r = c(x(u))`` and its station derivatives as
        :meth:`AncfRailSweep.sweep`; frame from ``T`` and the beam's ``r_y(x(u))``
        (``j_u = r_y' x'``, ``j_uu = r_y'' x'^2 + r_y' x''``) by ``zero_yaw_frame``."""
        der = _sweep_der(der)
        uu, shape = self.rail._stations(u)
        _, xs = self._map(uu, der)
        mesh = self.mesh
        c = [mesh.evaluate(xs[0], k) for k in range(der + 2)]
        g = [mesh.evaluate_gradient(xs[0], "y", k) for k in range(min(der, 1) + 1)]
        That = _unit(tuple(c[1:]))
        r, T, j = [c[0]], [That[0]], [g[0]]
        if der >= 1:
            x1 = xs[1][:, None]
            r.append(c[1] * x1)
            T.append(That[1] * x1)
            j.append(g[1] * x1)
        if der >= 2:
            x2 = xs[2][:, None]
            r.append(c[2] * x1**2 + c[1] * x2)
            T.append(That[2] * x1**2 + That[1] * x2)
            j.append(g[1] * x2)  # r_y is linear in each element: r_y'' = 0
        P = zero_yaw_frame(tuple(T), tuple(j))
        return SweepSample.from_flat(shape, tuple(r), P)
