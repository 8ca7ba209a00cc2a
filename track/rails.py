r"""Rail space curves, rail profile frames, the rail sweep protocol, ANCF / B-spline rails.

The rails of an :class:`~track.alignment.Alignment` are :math:`r_{L,R}(u) = R(u) \pm
\tfrac{b}{2}\, j(u)` (centreline :math:`R`, lateral axis :math:`j` of the track frame
:math:`A = R_z(\psi) R_y(-\theta) R_x(\phi) = [t, j, k]`, rail head distance :math:`b`), with
exact station derivatives.  Each rail has a profile frame :math:`P = [T, j_p, k_p]`: the track
frame pitched about :math:`j` until its first axis is the rail's unit tangent (zero yaw), i.e.
:math:`j` orthonormalised against :math:`T` (:func:`zero_yaw_frame`).

:class:`RailSweep` is the public protocol a rail surface needs (rail point and profile frame
with two station derivatives per station); :class:`RailCurve` (exact), :class:`AncfRailSweep`
(a rail as an ANCF cable mesh) and :class:`BSplineRailSweep` (a rail as a B-spline) implement
it (and :class:`track.beam_rail.BeamRailSweep`, a rail as an ANCF beam, whose profile frame
comes from the beam's own section vectors through the :meth:`AncfRailSweep.lateral_axis`
hook).  :meth:`RailCurve.to_ancf` meshes a rail, never smoother than the rail at its
breakpoints, as cables or (``element="beam"``) as beams carrying the rail's profile frames.

References: Rathod & Shabana, ASME J. Comput. Nonlinear Dyn. 1(3) 264-268, 2006 (Euler-angle
rail geometry); Marquis, Zaazaa, Sinokrot & Shabana, ASME J. Comput. Nonlinear Dyn. 5(1), 2010
(rail profile frames with zero yaw, relative pitch in spirals); Berzeri, Sany & Shabana, Tech.
Rep. MBS00-4-UIC, University of Illinois at Chicago, 2000 (curved track with ANCF); IFC 4.3
``IfcAlignmentCant`` (rail head elevations).  Derivations, continuity at joints and
measurements: ``docs/rail_geometry.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import BSpline

import ancf
from track.alignment import Alignment, station_array
from track.errors import ContinuityError, GeometryError, StationError, TrackError
from track.transitions import KINKS

__all__ = ["RailCurve", "RailPair", "RailSweep", "SweepSample", "AncfRailSweep",
           "BSplineRailSweep", "zero_yaw_frame", "RailTolerances", "RAIL_TOL",
           "ancf_rail_errors"]

Side = Literal["left", "right"]
Parameter = Literal["arc_length", "station"]
Tear = Literal["raise", "close"]
ElementKind = Literal["cable", "beam"]

_GL = np.polynomial.legendre.leggauss(12)


@dataclass(frozen=True)
class RailTolerances:
    """Named tolerances of :mod:`track.rails`."""

    #: station offset (m) from a joint at which one-sided limits are probed (then corrected
    #: by a first-order Taylor step)
    joint_probe: float = 1e-6
    #: a position jump above ``gap + 16 eps |r|`` (m) at a joint is a tear (order -1): a grade
    #: jump under cant
    gap: float = 1e-9
    #: a unit-tangent jump above this (rad) at a joint is a kink (C0 joint)
    kink: float = 1e-9
    #: a curvature-vector jump above this (1/m) at a joint ends a C2 chain
    curvature_jump: float = 1e-9
    #: longest Gauss-Legendre panel (m) for the rail arc length
    arc_panel: float = 5.0
    #: Newton tolerance (m) for the station of a rail arc length
    station_abs: float = 1e-11
    #: Newton iterations for the station of a rail arc length
    station_iterations: int = 30
    #: station step (m) for the second derivative of the pitch and yaw angles (the only
    #: numerically differentiated quantities; they enter the surface curvature only)
    angle_step: float = 1e-3
    #: relative distance (to the alignment length) below which two breakpoints merge
    merge: float = 1e-9
    #: largest probe step (m) for one-sided limits at repeated mesh nodes
    one_sided_step: float = 1e-4
    #: relative mismatch (to the rail length) allowed between the parameter range of a mesh
    #: or B-spline and the rail's arc length (or station) range it stands for
    sweep_range: float = 1e-6
    #: longest panel (m) of the quintic Hermite station-to-arc-length map of the mesh and
    #: B-spline sweeps
    map_panel: float = 2.0


RAIL_TOL = RailTolerances()


def _plain(value: object) -> str:
    """``repr`` of a value with numpy scalars and arrays as plain Python numbers and lists."""
    if isinstance(value, (np.generic, np.ndarray)):
        value = value.tolist()
    return repr(value)


def _check_alignment(alignment: object) -> None:
    if not isinstance(alignment, Alignment):
        raise TrackError(
            f"rails need a track.alignment.Alignment, got {type(alignment).__name__} "
            f"{alignment!r:.80}"
        )


def _element_length(value: object) -> float:
    """A positive, finite element length as float, else :class:`GeometryError`."""
    if isinstance(value, (bool, np.bool_)):
        raise GeometryError(f"element_length {_plain(value)}: expected a positive length in m")
    try:
        h = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise GeometryError(
            f"element_length {_plain(value)}: expected a positive length in m"
        ) from None
    if not np.isfinite(h) or h <= 0.0:
        raise GeometryError(f"element_length {_plain(value)}: expected a positive length in m")
    return h


def _dot(a: NDArray, b: NDArray) -> NDArray:
    return np.einsum("...i,...i->...", a, b)


def _norm(a: NDArray) -> NDArray:
    return np.linalg.norm(a, axis=-1)


def _breakpoints(alignment) -> NDArray[np.float64]:
    """Alignment joints plus the kinks of piecewise laws (:data:`track.transitions.KINKS`,
    the midpoints of Helmert/Schramm spirals and cant segments); a kink within
    ``RAIL_TOL.merge`` of another break merges into it."""
    joints = np.asarray(alignment.joints, dtype=np.float64)
    pts = []
    starts = alignment.horizontal_starts[:, 0]
    for seg, u0 in zip(alignment.horizontal, starts):
        xi = KINKS.get(getattr(seg, "law", None), ())
        if xi:
            pts.append(u0 + np.asarray(xi) * seg.length)
    u0 = 0.0
    for seg in alignment.cant_segments:
        xi = KINKS.get(seg.law, ())
        if xi:
            pts.append(u0 + np.asarray(xi) * seg.length)
        u0 += seg.length
    tol = RAIL_TOL.merge * max(1.0, float(alignment.length))
    keep = np.r_[True, np.diff(joints) > tol]
    keep[-1] = True
    out = np.concatenate([joints[:-1][keep[:-1]], joints[-1:]])
    if out.size > 2 and out[-1] - out[-2] <= tol:
        out = np.delete(out, -2)
    for p in np.unique(np.concatenate(pts)) if pts else ():
        if np.min(np.abs(out - p)) > tol:
            out = np.sort(np.append(out, p))
    return out


# ----------------------------------------------------------------------------- sweep protocol
@dataclass(frozen=True)
class SweepSample:
    """A rail sweep at stations: rail point, profile frame and their station derivatives.

    Attributes
    ----------
    position : (..., 3) float
        Rail point :math:`r(u)` in m.
    position_u, position_uu : (..., 3) float or None
        :math:`r_u`, :math:`r_{uu}` (``None`` above the requested order).
    frame : (..., 3, 3) float
        Profile frame :math:`P = [T, j_p, k_p]` (columns): unit tangent, lateral (left), up.
    frame_u, frame_uu : (..., 3, 3) float or None
        :math:`P'`, :math:`P''` (``None`` above the requested order).
    """

    position: NDArray[np.float64]
    position_u: NDArray[np.float64] | None
    position_uu: NDArray[np.float64] | None
    frame: NDArray[np.float64]
    frame_u: NDArray[np.float64] | None
    frame_uu: NDArray[np.float64] | None

    @classmethod
    def from_flat(cls, shape: tuple[int, ...], r: tuple[NDArray, ...],
                  P: tuple[NDArray, ...]) -> "SweepSample":
        """From flat ``(m, 3)`` / ``(m, 3, 3)`` derivative tuples, reshaped to ``shape``."""
        rr = [a.reshape(shape + (3,)) for a in r] + [None] * (3 - len(r))
        PP = [a.reshape(shape + (3, 3)) for a in P] + [None] * (3 - len(P))
        return cls(rr[0], rr[1], rr[2], PP[0], PP[1], PP[2])


@runtime_checkable
class RailSweep(Protocol):
    """What a rail surface needs of a rail: the public sweep protocol.

    Implemented by the exact :class:`RailCurve`, by :class:`AncfRailSweep` (a rail given as an
    ANCF cable mesh) and by :class:`BSplineRailSweep` (a rail given as a B-spline); any object
    with these members serves :class:`track.surface.RailSurface`.

    Attributes
    ----------
    side : {"left", "right"}
    sign : float
        ``+1.0`` on the left rail, ``-1.0`` on the right: the profile's ``y`` (to the field
        side) runs along ``sign * j_p``.
    station_range : (float, float)
        Stations ``(u_start, u_end)`` in m over which :meth:`sweep` is defined.
    breakpoints : (n,) float
        Stations (both ends included, increasing) between which the sweep is smooth.
    breakpoint_continuity : (n,) int
        Continuity order of the rail point in the station at each breakpoint (-1 torn, 0
        kink, 1, 2; 2 at the two ends).  The profile frame follows the tangent and is one
        order less smooth.
    """

    side: str
    sign: float

    @property
    def station_range(self) -> tuple[float, float]: ...

    @property
    def breakpoints(self) -> NDArray[np.float64]: ...

    @property
    def breakpoint_continuity(self) -> NDArray[np.int64]: ...

    def sweep(self, u: ArrayLike, der: int = 2) -> SweepSample:
        """Rail point and profile frame with station derivatives up to ``der`` at ``u``."""
        ...


def _sweep_der(der: object) -> int:
    if isinstance(der, (bool, np.bool_)) or der not in (0, 1, 2):
        raise GeometryError(f"sweep derivative order {_plain(der)}: expected 0, 1 or 2")
    return int(der)  # type: ignore[arg-type]


def _unit(w: tuple[NDArray, ...]) -> tuple[NDArray, ...]:
    r"""Unit vector :math:`n = w/|w|` and its derivatives from those of :math:`w`.

    With :math:`\rho = |w|`: :math:`\rho' = n\cdot w'`, :math:`n' = (w' - \rho' n)/\rho`,
    :math:`\rho'' = n'\cdot w' + n\cdot w''`, :math:`n'' = (w'' - \rho'' n - 2\rho' n')/\rho`.
    """
    rho = _norm(w[0])[:, None]
    if np.any(rho == 0.0):
        raise GeometryError("degenerate rail sweep: zero tangent or lateral axis parallel to "
                            "the tangent")
    n = w[0] / rho
    out = [n]
    if len(w) > 1:
        rho1 = _dot(n, w[1])[:, None]
        n1 = (w[1] - rho1 * n) / rho
        out.append(n1)
        if len(w) > 2:
            rho2 = (_dot(n1, w[1]) + _dot(n, w[2]))[:, None]
            out.append((w[2] - rho2 * n - 2.0 * rho1 * n1) / rho)
    return tuple(out)


def zero_yaw_frame(T: tuple[NDArray, ...], j: tuple[NDArray, ...]) -> tuple[NDArray, ...]:
    r"""Profile frame with zero yaw from a unit tangent and the track frame's lateral axis.

    Parameters
    ----------
    T : tuple of (m, 3) float
        Unit rail tangent and its first ``d`` station derivatives (``d`` = 0, 1 or 2).
    j : tuple of (m, 3) float
        Lateral axis of the track frame and the same derivatives.

    Returns
    -------
    tuple of (m, 3, 3) float
        :math:`P = [T, j_p, k_p]` and its first ``d`` derivatives, with
        :math:`j_p = (j - (j\cdot T)T)/|j - (j\cdot T)T|` (Gram-Schmidt) and
        :math:`k_p = T\times j_p`.  For the exact rail this is the frame
        :math:`A R_y(-\beta) R_z(\gamma)` of :meth:`RailCurve.profile_frame`: the track frame
        pitched about :math:`j` until its first axis is the rail tangent (Marquis, Zaazaa,
        Sinokrot & Shabana, ASME J. Comput. Nonlinear Dyn. 5(1), 2010).
    """
    d = len(T) - 1
    c = [_dot(j[0], T[0])[:, None]]
    w = [j[0] - c[0] * T[0]]
    if d >= 1:
        c.append((_dot(j[1], T[0]) + _dot(j[0], T[1]))[:, None])
        w.append(j[1] - c[1] * T[0] - c[0] * T[1])
    if d >= 2:
        c2 = (_dot(j[2], T[0]) + 2.0 * _dot(j[1], T[1]) + _dot(j[0], T[2]))[:, None]
        w.append(j[2] - c2 * T[0] - 2.0 * c[1] * T[1] - c[0] * T[2])
    jp = _unit(tuple(w))
    kp = [np.cross(T[0], jp[0])]
    if d >= 1:
        kp.append(np.cross(T[1], jp[0]) + np.cross(T[0], jp[1]))
    if d >= 2:
        kp.append(np.cross(T[2], jp[0]) + 2.0 * np.cross(T[1], jp[1])
                  + np.cross(T[0], jp[2]))
    return tuple(np.stack([T[i], jp[i], kp[i]], axis=2) for i in range(d + 1))


class _StationMap:
    r"""The rail's arc length :math:`x(u)` as a piecewise quintic Hermite interpolant.

    On panels of at most ``RAIL_TOL.map_panel`` between the rail's breakpoints, from the exact
    :math:`x`, :math:`x' = |r_u|` and :math:`x'' = r_u\cdot r_{uu}/|r_u|` at both panel ends
    (one-sided at breakpoints): error :math:`O(h^6 x^{(6)})`, far below rounding on railway
    alignments, and the same nodal values as :meth:`RailCurve.arc_length` at every
    breakpoint.  A cheap map for the sweeps along meshes and splines (the quadrature of
    :meth:`RailCurve.arc_length` needs 12 rail evaluations per station).
    """

    # monomial coefficients (rows t^0..t^5) of the quintic Hermite basis for
    # (x0, h x0', h^2 x0'', x1, h x1', h^2 x1'')
    _M = np.array([[1, 0, 0, -10, 15, -6], [0, 1, 0, -6, 8, -3],
                   [0, 0, 0.5, -1.5, 1.5, -0.5], [0, 0, 0, 10, -15, 6],
                   [0, 0, 0, -4, 7, -3], [0, 0, 0, 0.5, -1, 0.5]], dtype=np.float64)

    def __init__(self, rail: "RailCurve"):
        bp = rail._breaks
        edges = [bp[:1]]
        for a, b in zip(bp[:-1], bp[1:]):
            n = max(1, int(np.ceil((b - a) / RAIL_TOL.map_panel)))
            edges.append(np.linspace(a, b, n + 1)[1:])
        e = np.concatenate(edges)
        a, b = e[:-1], e[1:]
        h = b - a

        def rates(kin):
            sig = _norm(kin["r1"])
            return sig, _dot(kin["r1"], kin["r2"]) / sig

        x = rail._arc(e)
        s0, s1 = rates(rail._kinematics(a))
        # left limits at the panel ends by quadratic extrapolation from inside the panel
        d = np.minimum(RAIL_TOL.one_sided_step, 0.01 * h)
        ks = [rates(rail._kinematics(b - k * d)) for k in (1, 2, 3)]
        e0 = 3 * ks[0][0] - 3 * ks[1][0] + ks[2][0]
        e1 = 3 * ks[0][1] - 3 * ks[1][1] + ks[2][1]
        data = np.stack([x[:-1], h * s0, h * h * s1, x[1:], h * e0, h * h * e1], axis=1)
        self._edges = e
        self._h = h
        self._coef = data @ self._M  # (panels, 6): coefficients of t^0..t^5

    def evaluate(self, uu: NDArray, der: int) -> tuple[NDArray, ...]:
        """``x``, and up to ``der`` of ``x'``, ``x''`` at validated stations."""
        e = self._edges
        p = np.clip(np.searchsorted(e, uu, side="right") - 1, 0, e.size - 2)
        h = self._h[p]
        t = (uu - e[p]) / h
        c = self._coef[p]
        x = c[:, 0] + t * (c[:, 1] + t * (c[:, 2] + t * (c[:, 3] + t * (c[:, 4] + t * c[:, 5]))))
        out = [x]
        if der >= 1:
            d1 = c[:, 1] + t * (2 * c[:, 2] + t * (3 * c[:, 3] + t * (4 * c[:, 4]
                                                                     + t * 5 * c[:, 5])))
            out.append(d1 / h)
        if der >= 2:
            d2 = 2 * c[:, 2] + t * (6 * c[:, 3] + t * (12 * c[:, 4] + t * 20 * c[:, 5]))
            out.append(d2 / (h * h))
        return tuple(out)


# ----------------------------------------------------------------------------- rail curve
class RailCurve:
    r"""One rail of an alignment: position, exact derivatives, tangent, profile frame.

    Parameters
    ----------
    alignment : track.alignment.Alignment
    side : {"left", "right"}

    Notes
    -----
    All methods take stations ``u`` (m, horizontal distance along the alignment) as a float
    or an ``(m,)`` array and return the matching leading shape.  The rail's own arc length
    :math:`x(u) = \int_0^u |r_u| du` is :meth:`arc_length`, its inverse :meth:`station`.
    """

    def __init__(self, alignment, side: Side):
        _check_alignment(alignment)
        if side not in ("left", "right"):
            raise TrackError(f"rail side {side!r}: expected 'left' or 'right'")
        self.alignment = alignment
        self.side: Side = side
        self.sign = 1.0 if side == "left" else -1.0
        self.half_gauge = 0.5 * float(alignment.rail_head_distance)
        self._breaks = _breakpoints(alignment)
        self._build_arc_length()
        self._continuity: dict[str, NDArray[np.int64]] | None = None
        self._map_cache: _StationMap | None = None

    def __repr__(self) -> str:
        return f"RailCurve({self.side}, length={self.length:.6f} m)"

    # ------------------------------------------------------------------ stations
    def _station_map(self) -> _StationMap:
        """The cached quintic Hermite interpolant of :meth:`arc_length` (:class:`_StationMap`)."""
        if self._map_cache is None:
            self._map_cache = _StationMap(self)
        return self._map_cache

    def _stations(self, u: ArrayLike) -> tuple[NDArray[np.float64], tuple[int, ...]]:
        uu, shape = station_array(u, "rail station")
        L = float(self.alignment.length)
        eps = 1e-12 * max(1.0, L)
        if np.any(uu < -eps) or np.any(uu > L + eps):
            bad = uu[(uu < -eps) | (uu > L + eps)][0]
            raise StationError(f"station {float(bad)!r} m outside the alignment [0, {L!r}]")
        return np.clip(uu, 0.0, L), shape

    # ------------------------------------------------------------------ kinematics
    def _frame_derivatives(self, uu: NDArray, order: int = 2, omega: bool = False
                           ) -> tuple[NDArray, ...]:
        r"""A and its station derivatives up to ``order`` (each (m, 3, 3)); with ``omega``
        (and ``order=2``) also :math:`\omega` and :math:`\omega'` (each (m, 3)).

        With the angular velocity per station of the Euler-angle frame (Rathod & Shabana
        2006)
        :math:`\omega = \psi' e_Z - \theta' R_z(\psi) e_y + \phi' t`, each column
        :math:`c` of A has :math:`c' = \omega\times c` and
        :math:`c'' = \omega'\times c + \omega\times(\omega\times c)`, where
        :math:`\omega' = \psi'' e_Z - \theta'' R_z e_y - \theta'\psi' e_Z\times R_z e_y
        + \phi'' t + \phi'\,\omega\times t`.
        """
        al = self.alignment
        psi, theta, phi = al.euler(uu, 0).reshape(-1, 3).T
        cp, sp = np.cos(psi), np.sin(psi)
        ct, st = np.cos(theta), np.sin(theta)
        cf, sf = np.cos(phi), np.sin(phi)
        t = np.stack([ct * cp, ct * sp, st], axis=1)
        j = np.stack([-st * sf * cp - cf * sp, -st * sf * sp + cf * cp, ct * sf], axis=1)
        k = np.cross(t, j)
        cols = (t, j, k)
        A = np.stack(cols, axis=2)
        if order == 0:
            return (A,)
        d1 = al.euler(uu, 1).reshape(-1, 3)
        z = np.zeros_like(psi)
        ez = np.stack([z, z, z + 1.0], axis=1)
        ey = np.stack([-sp, cp, z], axis=1)  # R_z(psi) e_y
        w = d1[:, :1] * ez - d1[:, 1:2] * ey + d1[:, 2:3] * t
        c1 = tuple(np.cross(w, c) for c in cols)
        A1 = np.stack(c1, axis=2)
        if order == 1:
            return A, A1
        d2 = al.euler(uu, 2).reshape(-1, 3)
        ezxey = np.stack([-cp, -sp, z], axis=1)
        w1 = (d2[:, :1] * ez - d2[:, 1:2] * ey - (d1[:, 1] * d1[:, 0])[:, None] * ezxey
              + d2[:, 2:3] * t + d1[:, 2:3] * c1[0])
        A2 = np.stack([np.cross(w1, c) + np.cross(w, dc) for c, dc in zip(cols, c1)], axis=2)
        return (A, A1, A2, w, w1) if omega else (A, A1, A2)

    def _kinematics(self, uu: NDArray, order: int = 2) -> dict[str, NDArray]:
        """Track frame, its derivatives and the rail's station derivatives up to ``order``."""
        frames = self._frame_derivatives(uu, order, omega=order == 2)
        al = self.alignment
        sb = self.sign * self.half_gauge
        kin: dict[str, NDArray] = {}
        if order == 2:
            kin["w"], kin["w1"] = frames[3], frames[4]
        for k in range(order + 1):
            kin[f"A{k}" if k else "A"] = frames[k]
            kin[f"r{k}"] = al.position(uu, k).reshape(-1, 3) + sb * frames[k][:, :, 1]
        return kin

    def position(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        r"""Rail point :math:`r(u)` or its station derivatives :math:`r_u`, :math:`r_{uu}`.

        Parameters
        ----------
        u : (m,) float or float
        der : {0, 1, 2}

        Returns
        -------
        (m, 3) float or (3,) float
        """
        if der not in (0, 1, 2):
            raise TrackError(f"rail derivative order {_plain(der)}: expected 0, 1 or 2")
        uu, shape = self._stations(u)
        kin = self._kinematics(uu, der)
        return kin[f"r{der}"].reshape(shape + (3,))

    def speed(self, u: ArrayLike) -> NDArray[np.float64]:
        """Rail arc length per station, :math:`|r_u|`; shape of ``u``."""
        uu, shape = self._stations(u)
        return _norm(self._kinematics(uu, 1)["r1"]).reshape(shape)

    def tangent(self, u: ArrayLike) -> NDArray[np.float64]:
        """Unit tangent :math:`T = r_u/|r_u|`, shape ``(m, 3)``."""
        uu, shape = self._stations(u)
        d = self._kinematics(uu, 1)["r1"]
        return (d / _norm(d)[:, None]).reshape(shape + (3,))

    def curvature(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Curvature :math:`|r_u \times r_{uu}| / |r_u|^3` of the rail (1/m); shape of ``u``."""
        uu, shape = self._stations(u)
        k = self._kinematics(uu)
        return (_norm(np.cross(k["r1"], k["r2"])) / _norm(k["r1"]) ** 3).reshape(shape)

    def _angles(self, kin: dict[str, NDArray]) -> dict[str, NDArray]:
        """Pitch, yaw and (when ``kin`` has second derivatives) their station rates, exact."""
        A = kin["A"]
        d = kin["r1"]
        t, j, k = A[:, :, 0], A[:, :, 1], A[:, :, 2]
        a, e, c = _dot(d, t), _dot(d, j), _dot(d, k)
        sigma = _norm(d)
        ratio = e / sigma
        out = {"beta": np.arctan2(c, a), "gamma": np.arcsin(ratio)}
        if "r2" in kin:
            A1, d1 = kin["A1"], kin["r2"]
            t1, j1, k1 = A1[:, :, 0], A1[:, :, 1], A1[:, :, 2]
            a1 = _dot(d1, t) + _dot(d, t1)
            e1 = _dot(d1, j) + _dot(d, j1)
            c1 = _dot(d1, k) + _dot(d, k1)
            sigma1 = _dot(d, d1) / sigma
            out["beta1"] = (a * c1 - c * a1) / (a * a + c * c)
            out["gamma1"] = (e1 / sigma - e * sigma1 / sigma**2) / np.sqrt(1.0 - ratio * ratio)
        return out

    def pitch(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Pitch :math:`\beta = \operatorname{atan2}(r_u\cdot k, r_u\cdot t)` of the rail
        tangent relative to the track frame (rad, positive nose up); shape of ``u``.

        Notes
        -----
        Derived in ``docs/rail_geometry.md``:
        :math:`\beta_{L,R} = \operatorname{atan2}(\pm\frac b2(\phi' +
        \psi'\sin\theta), 1 \mp \frac b2(\psi'\cos\theta\cos\phi + \theta'\sin\phi))`
        (per unit 3D arc length of the centreline; the same angle per station).
        """
        uu, shape = self._stations(u)
        return self._angles(self._kinematics(uu, 1))["beta"].reshape(shape)

    def yaw(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Yaw :math:`\gamma = \arcsin(T\cdot j)` of the rail tangent out of the track
        frame's :math:`(t, k)` plane (rad); zero for cant pivoting about the centre."""
        uu, shape = self._stations(u)
        return self._angles(self._kinematics(uu, 1))["gamma"].reshape(shape)

    @staticmethod
    def _pitched(A: NDArray, beta: NDArray, gamma: NDArray) -> NDArray:
        r"""Columns of :math:`A R_y(-\beta) R_z(\gamma)`."""
        t, j, k = A[:, :, 0], A[:, :, 1], A[:, :, 2]
        cb, sb = np.cos(beta)[:, None], np.sin(beta)[:, None]
        cg, sg = np.cos(gamma)[:, None], np.sin(gamma)[:, None]
        tb = cb * t + sb * k
        kb = -sb * t + cb * k
        return np.stack([cg * tb + sg * j, -sg * tb + cg * j, kb], axis=2)

    def profile_frame(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Rail profile frames :math:`P = A R_y(-\beta) R_z(\gamma) = [T, j_p, k_p]`.

        Parameters
        ----------
        u : (m,) float or float

        Returns
        -------
        (m, 3, 3) float or (3, 3) float
            Columns: the rail's unit tangent, the lateral axis (left, :math:`= j` when the yaw
            is zero), the profile's up axis.
        """
        uu, shape = self._stations(u)
        kin = self._kinematics(uu, 1)
        ang = self._angles(kin)
        return self._pitched(kin["A"], ang["beta"], ang["gamma"]).reshape(shape + (3, 3))

    def profile_frame_derivatives(self, u: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        r"""The profile frame and its first two station derivatives, each ``(m, 3, 3)``.

        :math:`P' ` is exact; :math:`P''` is exact except for the terms in
        :math:`\beta''` and :math:`\gamma''`, which need the third station derivatives of the
        alignment (not in its API) and are taken by a central difference of the exact
        :math:`\beta'`, :math:`\gamma'` (step ``RAIL_TOL.angle_step``, one-sided near joints).
        They multiply terms of the order of the surface's ``z`` times its small tangent
        tilt; in the surface curvature they are below 1e-10 1/m on realistic track.
        """
        uu, shape = self._stations(u)
        _, P = self._sweep(uu)
        s = shape + (3, 3)
        return P[0].reshape(s), P[1].reshape(s), P[2].reshape(s)

    def _sweep(self, uu: NDArray, der: int = 2
               ) -> tuple[tuple[NDArray, ...], tuple[NDArray, ...]]:
        r"""(r, r_u, r_uu) and (P, P', P'') up to ``der`` at validated 1-D stations.

        :math:`P = A R_y(-\beta) R_z(\gamma)` turns with
        :math:`\Omega = \omega - \beta' j + \gamma' k_\beta` (:math:`k_\beta` the pitched up
        axis), so each column :math:`p` has :math:`p' = \Omega\times p`,
        :math:`p'' = \Omega'\times p + \Omega\times(\Omega\times p)` with
        :math:`\Omega' = \omega' - \beta'' j - \beta'\,\omega\times j + \gamma'' k_\beta
        + \gamma' (\omega - \beta' j)\times k_\beta`.
        """
        kin = self._kinematics(uu, 1 if der == 0 else 2)
        ang = self._angles(kin)
        P0 = self._pitched(kin["A"], ang["beta"], ang["gamma"])
        r = (kin["r0"], kin["r1"], kin["r2"]) if der else (kin["r0"],)
        if der == 0:
            return r[:1], (P0,)
        w, w1 = kin["w"], kin["w1"]
        j = kin["A"][:, :, 1]
        kb = P0[:, :, 2]
        cols = (P0[:, :, 0], P0[:, :, 1], kb)
        b1, g1 = ang["beta1"][:, None], ang["gamma1"][:, None]
        W = w - b1 * j + g1 * kb
        d1 = tuple(np.cross(W, c) for c in cols)
        P1 = np.stack(d1, axis=2)
        if der == 1:
            return r[:2], (P0, P1)
        b2, g2 = self._angle_second_derivatives(uu)
        W1 = (w1 - b2[:, None] * j - b1 * np.cross(w, j) + g2[:, None] * kb
              + g1 * np.cross(w - b1 * j, kb))
        d2 = tuple(np.cross(W1, c) + np.cross(W, dc) for c, dc in zip(cols, d1))
        return r, (P0, P1, np.stack(d2, axis=2))

    # ------------------------------------------------------------------ sweep protocol
    @property
    def station_range(self) -> tuple[float, float]:
        """(float, float): the stations ``(0, length of the alignment)`` in m."""
        return 0.0, float(self.alignment.length)

    def sweep(self, u: ArrayLike, der: int = 2) -> SweepSample:
        """The rail sweep at stations ``u``: :class:`RailSweep` protocol, exact.

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.
        der : {0, 1, 2}
            Highest station derivative returned.

        Returns
        -------
        SweepSample
            Rail point, profile frame (:meth:`profile_frame`) and their station derivatives
            (:meth:`profile_frame_derivatives` for the accuracy of :math:`P''`).
        """
        der = _sweep_der(der)
        uu, shape = self._stations(u)
        r, P = self._sweep(uu, der)
        return SweepSample.from_flat(shape, r, P)

    def _angle_second_derivatives(self, uu: NDArray) -> tuple[NDArray, NDArray]:
        h = RAIL_TOL.angle_step
        joints = self._breaks
        k = np.clip(np.searchsorted(joints, uu, side="right") - 1, 0, len(joints) - 2)
        lo, hi = joints[k], joints[k + 1]
        # stencil inside the joint interval containing u (the angles are smooth there)
        # (the alignment takes the right limit at a joint: keep the stencil off its end)
        h_eff = np.minimum(h, 0.25 * (hi - lo))
        lo_in, hi_in = lo + 1e-3 * h_eff, hi - 1e-3 * h_eff
        um = np.maximum(uu - h_eff, lo_in)
        up = np.minimum(um + 2.0 * h_eff, hi_in)
        um = up - 2.0 * h_eff
        both = np.concatenate([um, up])
        ang = self._angles(self._kinematics(both))
        n = uu.size
        b2 = (ang["beta1"][n:] - ang["beta1"][:n]) / (up - um)
        g2 = (ang["gamma1"][n:] - ang["gamma1"][:n]) / (up - um)
        return b2, g2

    # ------------------------------------------------------------------ arc length
    def _build_arc_length(self) -> None:
        joints = self._breaks
        edges = [joints[:1]]
        for a, b in zip(joints[:-1], joints[1:]):
            n = max(1, int(np.ceil((b - a) / RAIL_TOL.arc_panel)))
            edges.append(np.linspace(a, b, n + 1)[1:])
        self._arc_edges = np.concatenate(edges)
        a, b = self._arc_edges[:-1], self._arc_edges[1:]
        xg, wg = _GL
        nodes = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * xg
        f = self.speed(nodes.ravel()).reshape(nodes.shape)
        self._arc_cum = np.concatenate([[0.0], np.cumsum(0.5 * (b - a) * (f @ wg))])

    @property
    def length(self) -> float:
        """float: total rail arc length in m."""
        return float(self._arc_cum[-1])

    def arc_length(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Rail arc length :math:`x(u) = \int_0^u |r_u| du` (m), Gauss-Legendre (12 points)
        on panels of at most ``RAIL_TOL.arc_panel`` between joints; shape of ``u``."""
        uu, shape = self._stations(u)
        return self._arc(uu).reshape(shape)

    def _arc(self, uu: NDArray) -> NDArray:
        e = self._arc_edges
        p = np.clip(np.searchsorted(e, uu, side="right") - 1, 0, len(e) - 2)
        a = e[p]
        xg, wg = _GL
        nodes = a[:, None] + 0.5 * (uu - a)[:, None] * (xg + 1.0)
        f = self.speed(nodes.ravel()).reshape(nodes.shape)
        return self._arc_cum[p] + 0.5 * (uu - a) * (f @ wg)

    def station(self, x: ArrayLike) -> NDArray[np.float64]:
        """Station ``u`` (m) of the rail arc length ``x`` (Newton iteration); shape of ``x``."""
        xx, shape = station_array(x, "rail arc length")
        eps = 1e-12 * max(1.0, self.length)
        if np.any(xx < -eps) or np.any(xx > self.length + eps):
            bad = xx[(xx < -eps) | (xx > self.length + eps)][0]
            raise StationError(f"rail arc length {float(bad)!r} m outside [0, {self.length!r}]")
        xx = np.clip(xx, 0.0, self.length)
        u = np.interp(xx, self._arc_cum, self._arc_edges)
        L = float(self.alignment.length)
        for _ in range(RAIL_TOL.station_iterations):
            f = self._arc(u) - xx
            if np.all(np.abs(f) <= RAIL_TOL.station_abs):
                return u.reshape(shape)
            u = np.clip(u - f / self.speed(u), 0.0, L)
        raise StationError(f"station of rail arc length did not converge ({np.abs(f).max():.3e} m)")

    # ------------------------------------------------------------------ parametric evaluation
    def evaluate(self, x: ArrayLike, der: int = 0,
                 parameter: Parameter = "arc_length") -> NDArray[np.float64]:
        r"""The ``der``-th derivative of the rail with respect to a mesh parameter.

        Parameters
        ----------
        x : (m,) float
            Rail arc length (``parameter="arc_length"``) or station (``"station"``).
        der : {0, 1, 2}
        parameter : {"arc_length", "station"}

        Returns
        -------
        (m, 3) float
            With :math:`\sigma = |r_u|`, :math:`T = r_u/\sigma`:
            :math:`r_x = T`, :math:`r_{xx} = (r_{uu} - (r_{uu}\cdot T)T)/\sigma^2`.

        Raises
        ------
        GeometryError
            ``der`` above 2 (the alignment has exact derivatives up to order 2 only).
        """
        if isinstance(der, (bool, np.bool_)) or der not in (0, 1, 2):
            raise GeometryError(f"rail derivative order {_plain(der)}: available 0, 1, 2")
        if parameter == "station":
            return self.position(station_array(x, "rail station")[0], der)
        if parameter != "arc_length":
            raise TrackError(f"mesh parameter {parameter!r}: expected 'arc_length' or 'station'")
        uu = self.station(station_array(x, "rail arc length")[0])
        kin = self._kinematics(uu, der)
        if der == 0:
            return kin["r0"]
        d = kin["r1"]
        sigma = _norm(d)[:, None]
        T = d / sigma
        if der == 1:
            return T
        dd = kin["r2"]
        return (dd - _dot(dd, T)[:, None] * T) / sigma**2

    def __call__(self, x: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """The rail as a curve in its arc length, with scipy's curve protocol.

        ``rail(x, nu)`` is ``evaluate(x, der=nu, parameter="arc_length")``; the keyword is
        ``nu`` here only because this is the call signature of
        ``scipy.interpolate.BSpline.__call__(x, nu)``, which :func:`ancf.fit` expects of a
        curve.  Everywhere else the derivative order is ``der``.

        Examples
        --------
        >>> from track.alignment import Alignment, Line
        >>> rail = RailPair(Alignment([Line(10.0)])).left
        >>> rail(2.0, 1).tolist()
        [1.0, 0.0, 0.0]
        """
        return self.evaluate(x, nu, "arc_length").reshape(np.shape(x) + (3,))

    # ------------------------------------------------------------------ joints
    @property
    def breakpoints(self) -> NDArray[np.float64]:
        """(n,) float: design stations where the rail may lose smoothness (0 and the end
        included): every joint of the alignment (horizontal, vertical, cant) plus the interior
        break of each piecewise transition law (the midpoint of a Helmert / Schramm segment,
        where the law's second derivative jumps).  Between two breakpoints the rail is smooth.

        Not to be confused with :attr:`ancf.CableMesh.joints`, the indices of the C0 nodes of a
        mesh; :attr:`joints` is the former name of this property and stays as an alias.
        """
        return self._breaks.copy()

    @property
    def joints(self) -> NDArray[np.float64]:
        """(n,) float: alias of :attr:`breakpoints` (design stations, not mesh nodes)."""
        return self.breakpoints

    @property
    def breakpoint_continuity(self) -> NDArray[np.int64]:
        """(n,) int: continuity order of the rail point in the station at each breakpoint
        (:meth:`joint_continuity` with ``parameter="station"``; :class:`RailSweep` protocol)."""
        return self.joint_continuity("station")

    def joint_continuity(self, parameter: Parameter = "arc_length") -> NDArray[np.int64]:
        r"""Continuity order (-1, 0, 1 or 2) of this rail at each joint (2 at the two ends).

        Measured from one-sided limits of the exact derivatives (:meth:`joint_jumps`):
        -1 (torn) if the rail position jumps by more than ``RAIL_TOL.gap`` (plus round-off of
        the coordinates): a grade jump under cant, where the banked lateral axis :math:`j`
        turns with the grade and the rail jumps by :math:`b|\sin\phi||\sin(\Delta\theta/2)|`;
        0 if the unit tangent jumps by more than ``RAIL_TOL.kink``; 1 if the second
        derivative in the mesh ``parameter`` jumps by more than ``RAIL_TOL.curvature_jump``
        (the curvature vector :math:`d^2r/dx^2` for the arc length, :math:`r_{uu}` for the
        station); else 2.
        """
        if parameter not in ("arc_length", "station"):
            raise TrackError(f"mesh parameter {parameter!r}: expected 'arc_length' or 'station'")
        if self._continuity is None:
            j = self.breakpoints
            self._continuity = {}
            jumps = self.joint_jumps(j[1:-1]) if j.size > 2 else None
            for par, key in (("arc_length", "curvature"), ("station", "second")):
                out = np.full(j.size, 2, dtype=np.int64)
                if jumps is not None:
                    out[1:-1] = np.where(jumps[key] > RAIL_TOL.curvature_jump, 1, 2)
                    out[1:-1][jumps["tangent"] > RAIL_TOL.kink] = 0
                    out[1:-1][jumps["position"] > self._gap_tolerance(j[1:-1])] = -1
                self._continuity[par] = out
        return self._continuity[parameter].copy()

    def joint_jumps(self, u_joint: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Jumps at stations ``u_joint`` from one-sided limits.

        Returns
        -------
        dict
            ``"position"``: of the rail point (m; a tear, see :meth:`joint_continuity`);
            ``"tangent"``: of the unit tangent (rad, to first order the kink angle);
            ``"curvature"``: of the curvature vector :math:`d^2 r/dx^2` (1/m);
            ``"second"``: of :math:`r_{uu}` (1/m).
        """
        uj = np.asarray(u_joint, dtype=np.float64).reshape(-1)
        h = RAIL_TOL.joint_probe
        um, up = self._kinematics(uj - h), self._kinematics(uj + h)
        # first-order Taylor correction to the joint: r_u(u_j -+) = r_u(u_j -+ h) +- h r_uu
        dm = um["r1"] + h * um["r2"]
        dp = up["r1"] - h * up["r2"]
        Tm, Tp = dm / _norm(dm)[:, None], dp / _norm(dp)[:, None]

        def kvec(d, dd):
            s = _norm(d)[:, None]
            T = d / s
            return (dd - _dot(dd, T)[:, None] * T) / s**2

        # second-order Taylor steps back to the joint for the position
        rm = um["r0"] + h * um["r1"] + 0.5 * h * h * um["r2"]
        rp = up["r0"] - h * up["r1"] + 0.5 * h * h * up["r2"]
        return {"position": _norm(rp - rm),
                "tangent": _norm(Tp - Tm),
                "curvature": _norm(kvec(dp, up["r2"]) - kvec(dm, um["r2"])),
                "second": _norm(up["r2"] - um["r2"])}

    def _gap_tolerance(self, u: NDArray) -> NDArray:
        r = self.position(u).reshape(-1, 3)
        return RAIL_TOL.gap + 16.0 * np.finfo(float).eps * np.max(np.abs(r), axis=1)

    def tears(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Stations (k,) where this rail is torn (:meth:`joint_continuity` -1) and the gaps
        (k,) in m there."""
        j = self.breakpoints
        torn = np.flatnonzero(self.joint_continuity() == -1)
        if torn.size == 0:
            return np.zeros(0), np.zeros(0)
        return j[torn], self.joint_jumps(j[torn])["position"]

    def node_parameters(self, element_length: float, parameter: Parameter = "arc_length",
                        order: int = 3, c2: bool = True) -> tuple[NDArray, NDArray]:
        """Node parameters of an ANCF mesh and the indices of the C2-chain breaks.

        Every joint of the alignment is a node; each joint interval is divided into
        ``ceil(length / element_length)`` equal elements (in the mesh parameter).

        Returns
        -------
        x_nodes : (n,) float
            Non-decreasing; torn and C0 joints (and, for ``order=5``, C1 joints) repeated.
        breaks : (k,) int
            Indices into ``x_nodes`` of C1 joints where a ``c2=True`` cubic chain ends.
        """
        element_length = _element_length(element_length)
        j = self.breakpoints
        xj = self.arc_length(j) if parameter == "arc_length" else j.copy()
        if parameter not in ("arc_length", "station"):
            raise TrackError(f"mesh parameter {parameter!r}: expected 'arc_length' or 'station'")
        cont = self.joint_continuity(parameter)
        nodes: list[float] = [float(xj[0])]
        breaks: list[int] = []
        for i in range(1, len(xj)):
            a, b = xj[i - 1], xj[i]
            n = max(1, int(np.ceil((b - a) / element_length - 1e-9)))
            nodes.extend(np.linspace(a, b, n + 1)[1:].tolist())
            if i < len(xj) - 1:
                if cont[i] <= 0 or (cont[i] == 1 and order == 5):
                    nodes.append(float(b))
                elif cont[i] == 1 and c2:
                    breaks.append(len(nodes) - 1)
        return np.asarray(nodes), np.asarray(breaks, dtype=np.int64)

    # ------------------------------------------------------------------ ANCF, B-spline
    def to_ancf(self, element_length: float, order: int = 3, c2: bool = True,
                parameter: Parameter = "arc_length", tear: Tear = "raise",
                element: ElementKind = "cable") -> ancf.CableMesh:
        """ANCF cable (or beam) mesh interpolating the rail (see the module notes on continuity).

        Parameters
        ----------
        element_length : float
            Target element length in m (of the mesh parameter); joint intervals are divided
            evenly, so elements are at most this long.
        order : {3, 5}
            Cubic ``Cable3`` or quintic ``Cable5`` elements.
        c2 : bool
            Cubic only: C2 within each chain between C1 / C0 joints (:func:`ancf.interpolate`).
        parameter : {"arc_length", "station"}
            Mesh parameter: the rail's arc length (default; :math:`|r_x| = 1`, stress-free
            reference) or the station ``u``.
        tear : {"raise", "close"}
            Where the rail is torn (:meth:`tears`: a grade jump under cant), ``"raise"``
            (default) raises :class:`~track.errors.ContinuityError` naming the station and the
            gap; ``"close"`` meshes it as a C0 joint whose two nodes both sit at the midpoint
            of the gap, so the mesh deviates from the rail by up to half the gap next to the
            joint and its position error stops converging at that level.
        element : {"cable", "beam"}
            ``"cable"`` (default): the cable mesh. ``"beam"``: a fully parameterised
            :class:`ancf.BeamMesh` (``Beam3243``, ``order=3`` only) whose centreline is that
            cubic cable mesh and whose cross-section vectors at each node are the rail's
            profile frame there: ``r_y = j_p``, the track frame's lateral axis :math:`j` (with
            cant) orthonormalised against the mesh's unit tangent ``T``, and ``r_z = k_p = T
            \times j_p`` (:func:`zero_yaw_frame`; unit vectors, so the reference is
            stress-free). At a kink (a linear cant ramp's end, a grade kink under cant) the
            two joint nodes carry the one-sided tangents and frames; ``ancf.Model`` holds
            them together rigidly (``[r_x, r_y, r_z]`` tied linearly, torsion included).

        Returns
        -------
        ancf.CableMesh
            Built by :func:`ancf.interpolate`, so it records its continuity
            (:attr:`ancf.CableMesh.continuity`, :attr:`~ancf.CableMesh.c1_nodes`): C0 at kinks
            and tears, C1 at the rail's C1 breakpoints, C2 elsewhere (``c2=True`` or
            ``order=5``). With ``element="beam"`` an :class:`ancf.BeamMesh` with the same
            nodes and record.

        Raises
        ------
        ContinuityError
            The rail is torn and ``tear="raise"``.

        Examples
        --------
        >>> from track.alignment import Alignment, Arc
        >>> rail = RailPair(Alignment([Arc(40.0, 1 / 200.0)])).left
        >>> beam = rail.to_ancf(10.0, element="beam")
        >>> bool(np.abs(beam.r_y[2] - rail.profile_frame(rail.station(beam.x[2]))[:, 1]).max() < 1e-12)
        True
        """
        if element not in ("cable", "beam"):
            raise TrackError(f"element {_plain(element)}: expected 'cable' or 'beam'")
        if element == "beam":
            return self._beam_mesh(element_length, order, c2, parameter, tear)
        if order not in (3, 5):
            raise GeometryError(f"order {_plain(order)}: expected 3 or 5")
        if tear not in ("raise", "close"):
            raise TrackError(f"tear {tear!r}: expected 'raise' or 'close'")
        element_length = _element_length(element_length)
        if tear == "raise":
            u_torn, gaps = self.tears()
            if u_torn.size:
                where = ", ".join(f"station {u!r} m (gap {g:.6g} m)"
                                  for u, g in zip(u_torn.tolist(), gaps.tolist()))
                raise ContinuityError(
                    f"the {self.side} rail is torn at {where}: a grade jump under cant turns the "
                    "banked lateral axis, so the rail has no C0 mesh there; give a vertical "
                    "curve at the grade change, or to_ancf(..., tear='close') to close each gap "
                    "at its midpoint"
                )
        c2 = bool(c2) and order == 3
        x, breaks = self.node_parameters(element_length, parameter, order, c2)
        nvec = 3 if order == 5 else 2
        vals = [self.evaluate(x, der, parameter) for der in range(nvec)]
        rep = np.flatnonzero(np.diff(x) == 0.0)
        if rep.size:
            # one-sided limits at repeated nodes by quadratic extrapolation from inside each
            # element (error O(delta^3 d^3 f)); ancf.fit's Taylor step would need derivatives
            # of order 3..5, which the alignment does not provide
            h = np.diff(x)
            hl = h[rep - 1]
            hr = h[rep + 1]
            for der in range(nvec):
                left = self._one_sided(x[rep], -np.minimum(RAIL_TOL.one_sided_step, 0.01 * hl),
                                       der, parameter)
                right = self._one_sided(x[rep], np.minimum(RAIL_TOL.one_sided_step, 0.01 * hr),
                                        der, parameter)
                if der == 0:  # equal at kinks; the midpoint of a gap with tear="close"
                    left = right = 0.5 * (left + right)
                vals[der][rep] = left
                vals[der][rep + 1] = right
        # the rail's C1 breakpoints, recorded in the mesh (a C1 node of the cubic, where a
        # c2=True chain ends; a C1 joint of the quintic); kinks and tears are joints
        j = self.breakpoints
        xj = self.arc_length(j) if parameter == "arc_length" else j.copy()
        cont = self.joint_continuity(parameter)
        c1 = xj[1:-1][cont[1:-1] == 1]
        return ancf.interpolate(x, *vals, c2=c2, c1_at=c1 if c1.size else None)

    def _beam_mesh(self, element_length: float, order: int, c2: bool, parameter: Parameter,
                   tear: Tear) -> ancf.BeamMesh:
        """:meth:`to_ancf` with ``element="beam"``: the cubic cable mesh with the rail's
        profile frames (zero yaw against the mesh's own tangent) as section vectors."""
        if order != 3:
            raise GeometryError(f"order {_plain(order)}: a beam mesh (Beam3243) has a cubic "
                                "centreline, expected order=3")
        cable = self.to_ancf(element_length, 3, c2, parameter, tear)
        x = cable.x
        uu = x if parameter == "station" else self.station(np.clip(x, 0.0, self.length))
        j = self.alignment.frame(np.clip(uu, 0.0, self.alignment.length))[:, :, 1]
        T = cable.r_x / _norm(cable.r_x)[:, None]
        P = zero_yaw_frame((T,), (j,))[0]
        return ancf.BeamMesh(x, cable.r, cable.r_x, P[:, :, 1], P[:, :, 2],
                             continuity=cable.continuity, c1_nodes=cable.c1_nodes)

    def _one_sided(self, xj: NDArray, step: NDArray, der: int, parameter: Parameter
                   ) -> NDArray[np.float64]:
        """Limit of the ``der``-th derivative at ``xj`` from the side of ``sign(step)``:
        quadratic extrapolation ``3 f(x+d) - 3 f(x+2d) + f(x+3d)``."""
        f = [self.evaluate(xj + k * step, der, parameter) for k in (1, 2, 3)]
        return 3.0 * f[0] - 3.0 * f[1] + f[2]

    def to_bspline(self, element_length: float, order: int = 3, c2: bool = True,
                   parameter: Parameter = "arc_length", tear: Tear = "raise") -> BSpline:
        """The :meth:`to_ancf` mesh as an exact ``scipy.interpolate.BSpline``
        (:func:`ancf.to_bspline`; knot multiplicities from the mesh's continuity)."""
        return ancf.to_bspline(self.to_ancf(element_length, order, c2, parameter, tear))

    def mesh_error(self, mesh: ancf.CableMesh, parameter: Parameter = "arc_length",
                   samples_per_element: int = 8) -> dict[str, float]:
        """Geometric error of a mesh of this rail against the exact rail curve.

        Samples ``samples_per_element`` interior points per element (Chebyshev-like
        spacing) at the same parameter on mesh and rail.

        Returns
        -------
        dict
            ``"position"`` (m), ``"tangent"`` (norm of the unit tangent difference, rad),
            ``"curvature"`` (1/m): maxima over the samples; ``"h"`` the longest element.
        """
        n = int(samples_per_element)
        if n < 1:
            raise GeometryError(f"samples_per_element {_plain(samples_per_element)}: expected >= 1")
        xi = 0.5 - 0.5 * np.cos(np.pi * (np.arange(n) + 0.5) / n)
        xs = (mesh.element_starts[:, None] + mesh.element_lengths[:, None] * xi).ravel()
        uu = self.station(xs) if parameter == "arc_length" else xs
        kin = self._kinematics(uu)
        r_h = mesh.evaluate(xs, 0)
        d_h = mesh.evaluate(xs, 1)
        dd_h = mesh.evaluate(xs, 2)
        T = kin["r1"] / _norm(kin["r1"])[:, None]
        kap = _norm(np.cross(kin["r1"], kin["r2"])) / _norm(kin["r1"]) ** 3
        kap_h = _norm(np.cross(d_h, dd_h)) / _norm(d_h) ** 3
        return {
            "h": float(mesh.element_lengths.max()),
            "position": float(_norm(r_h - kin["r0"]).max()),
            "tangent": float(_norm(d_h / _norm(d_h)[:, None] - T).max()),
            "curvature": float(np.abs(kap_h - kap).max()),
        }


# ----------------------------------------------------------------------------- pair
class RailPair:
    r"""The left and right rails of an alignment (*contract*).

    Parameters
    ----------
    alignment : track.alignment.Alignment

    Attributes
    ----------
    left, right : RailCurve

    Examples
    --------
    >>> from track.alignment import Alignment, Line, Spiral, Arc, Cant
    >>> a = Alignment([Spiral(100.0, 0.0, 1 / 300)],
    ...               cant=[Cant.superelevation(100.0, 0.0, 0.15, side="right")])
    >>> rails = RailPair(a)
    >>> round(float(rails.relative_pitch(50.0)) * 1e3, 4)  # mrad, about the cant gradient
    -1.5019
    """

    def __init__(self, alignment):
        _check_alignment(alignment)
        self.alignment = alignment
        self.left = RailCurve(alignment, "left")
        self.right = RailCurve(alignment, "right")

    def __repr__(self) -> str:
        return f"RailPair(left={self.left.length:.6f} m, right={self.right.length:.6f} m)"

    def __iter__(self):
        return iter((self.left, self.right))

    def rail(self, side: Side) -> RailCurve:
        """The rail on ``side`` (``"left"`` or ``"right"``)."""
        if side not in ("left", "right"):
            raise TrackError(f"rail side {side!r}: expected 'left' or 'right'")
        return self.left if side == "left" else self.right

    def relative_pitch(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Relative pitch :math:`\Delta\beta = \beta_L - \beta_R` of the two rail profile
        frames (rad); shape of ``u``.

        Notes
        -----
        Marquis et al. 2010; ``docs/rail_geometry.md``:
        :math:`\Delta\beta \approx b(\phi' + \psi'\sin\theta)`, in the
        small-bank limit the cant gradient; zero on tangents and circular curves with
        constant cant at zero grade, :math:`\approx b\kappa\cos\theta\sin\theta` on a graded
        curve with constant cant.
        """
        return self.left.pitch(u) - self.right.pitch(u)

    def tangent_angle(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Angle between the two rail unit tangents, :math:`\arccos(T_L\cdot T_R)` computed
        as ``atan2(|T_L x T_R|, T_L . T_R)`` (rad); shape of ``u``."""
        tl, tr = self.left.tangent(u), self.right.tangent(u)
        return np.arctan2(_norm(np.cross(tl, tr)), _dot(tl, tr))

    def to_ancf(self, element_length: float, order: int = 3, c2: bool = True,
                parameter: Parameter = "arc_length", tear: Tear = "raise",
                element: ElementKind = "cable") -> dict[str, ancf.CableMesh]:
        """ANCF meshes ``{"left": ..., "right": ...}`` (:meth:`RailCurve.to_ancf`; with
        ``element="beam"`` :class:`ancf.BeamMesh` meshes whose cross-section frames are the rails'
        profile frames)."""
        return {r.side: r.to_ancf(element_length, order, c2, parameter, tear, element)
                for r in self}

    def to_bspline(self, element_length: float, order: int = 3, c2: bool = True,
                   parameter: Parameter = "arc_length", tear: Tear = "raise"
                   ) -> dict[str, BSpline]:
        """B-splines ``{"left": ..., "right": ...}`` (:meth:`RailCurve.to_bspline`)."""
        return {r.side: r.to_bspline(element_length, order, c2, parameter, tear) for r in self}


# ----------------------------------------------------------------------------- curve sweeps
class _CurveSweep:
    r"""A :class:`RailSweep` along a curve ``c(x)`` that represents a rail of an alignment.

    The curve's parameter ``x`` is the rail's arc length or the station, as
    :meth:`RailCurve.to_ancf` parameterises, so station ``u`` maps to ``x(u)`` of the exact
    rail (its arc length :math:`x(u) = \int_0^u |r_u|\,du`, :math:`x' = |r_u|`,
    :math:`x'' = r_u\cdot r_{uu}/|r_u|`, or :math:`x = u`).  The tangent is the curve's own;
    the lateral axis is the track frame's :math:`j(u)`, orthonormalised against it
    (:func:`zero_yaw_frame`).
    """

    _what = "curve"

    def __init__(self, rail: RailCurve, parameter: Parameter, x_range: tuple[float, float]):
        if not isinstance(rail, RailCurve):
            raise GeometryError(f"rail must be a RailCurve, got {type(rail).__name__}")
        if parameter not in ("arc_length", "station"):
            raise TrackError(f"mesh parameter {parameter!r}: expected 'arc_length' or 'station'")
        self.rail = rail
        self.side: Side = rail.side
        self.sign = rail.sign
        self.parameter: Parameter = parameter
        hi = rail.length if parameter == "arc_length" else float(rail.alignment.length)
        x0, x1 = float(x_range[0]), float(x_range[1])
        tol = RAIL_TOL.sweep_range * max(1.0, hi)
        if abs(x0) > tol or abs(x1 - hi) > tol:
            raise GeometryError(
                f"the {self._what} spans the parameter range [{x0!r}, {x1!r}] m, but the "
                f"{rail.side} rail's {parameter.replace('_', ' ')} runs over [0.0, {hi!r}] m"
            )
        self._x_range = (x0, x1)
        self._break_cache: tuple[NDArray, NDArray] | None = None

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.side}, parameter={self.parameter!r})"

    def _curve(self, x: NDArray, der: int) -> NDArray:  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def station_range(self) -> tuple[float, float]:
        """(float, float): the stations ``(0, length of the alignment)`` in m."""
        return self.rail.station_range

    def _nodes(self) -> tuple[NDArray, NDArray]:  # pragma: no cover - abstract
        raise NotImplementedError

    def _breaks(self) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """Breakpoints and continuity: the curve's nodes merged with the rail's breakpoints."""
        if self._break_cache is None:
            x, cx = self._nodes()
            rail = self.rail
            ux = x if self.parameter == "station" else rail.station(np.clip(x, 0.0,
                                                                           rail.length))
            ux = np.clip(ux, *self.station_range)
            # the track frame (and the station map) lose smoothness at the rail's breakpoints,
            # so the sweep is at most as smooth as the exact rail there
            ub, cb = rail.breakpoints, rail.breakpoint_continuity
            tol = RAIL_TOL.sweep_range * max(1.0, float(rail.alignment.length))
            u = list(ux)
            c = list(cx)
            for ui, ci in zip(ub.tolist(), cb.tolist()):
                k = int(np.argmin(np.abs(ux - ui)))
                if abs(ux[k] - ui) <= tol:
                    u[k], c[k] = ui, min(c[k], ci)
                else:
                    u.append(ui)
                    c.append(ci)
            order = np.argsort(u, kind="stable")
            self._break_cache = (np.asarray(u)[order], np.asarray(c, dtype=np.int64)[order])
        return self._break_cache

    @property
    def breakpoints(self) -> NDArray[np.float64]:
        """(n,) float: stations of the curve's distinct nodes (knots) and of the rail's
        breakpoints, ends included."""
        return self._breaks()[0].copy()

    @property
    def breakpoint_continuity(self) -> NDArray[np.int64]:
        """(n,) int: continuity of the sweep's rail point at each breakpoint: the lower of the
        curve's (recorded by the mesh, or the element's own) and the exact rail's (2 at the
        ends)."""
        return self._breaks()[1].copy()

    def _map(self, uu: NDArray, der: int) -> tuple[dict, list[NDArray]]:
        """Track frame derivatives at ``uu`` and ``x, x', x''`` (up to ``der``)."""
        rail = self.rail
        A = rail._frame_derivatives(uu, der)
        kin = {f"A{k}" if k else "A": A[k] for k in range(der + 1)}
        if self.parameter == "station":
            xs = [uu, np.ones_like(uu), np.zeros_like(uu)]
        else:
            xs = list(rail._station_map().evaluate(uu, der))
        xs[0] = np.clip(xs[0], *self._x_range)
        return kin, xs[: der + 1]

    def sweep(self, u: ArrayLike, der: int = 2) -> SweepSample:
        """The sweep at stations ``u`` (:class:`RailSweep` protocol).

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.
        der : {0, 1, 2}

        Returns
        -------
        SweepSample
            :math:`r(u) = c(x(u))`, :math:`r_u = c_x x'`, :math:`r_{uu} = c_{xx} x'^2 + c_x x''`;
            tangent :math:`T = c_x/|c_x|` with :math:`T_u = T_x x'`,
            :math:`T_{uu} = T_{xx} x'^2 + T_x x''`; frame by :func:`zero_yaw_frame` from
            :math:`T` and the track frame's :math:`j` with their derivatives.
        """
        der = _sweep_der(der)
        uu, shape = self.rail._stations(u)
        kin, xs = self._map(uu, der)
        c = [self._curve(xs[0], k) for k in range(der + 2)]
        That = _unit(tuple(c[1:]))
        r = [c[0]]
        T = [That[0]]
        if der >= 1:
            x1 = xs[1][:, None]
            r.append(c[1] * x1)
            T.append(That[1] * x1)
        if der >= 2:
            x2 = xs[2][:, None]
            r.append(c[2] * x1**2 + c[1] * x2)
            T.append(That[2] * x1**2 + That[1] * x2)
        j = self.lateral_axis(uu, tuple(xs), kin)
        P = zero_yaw_frame(tuple(T), tuple(j))
        return SweepSample.from_flat(shape, tuple(r), P)

    def lateral_axis(self, u: NDArray, x: tuple[NDArray, ...], track: dict
                     ) -> tuple[NDArray, ...]:
        r"""The lateral axis :math:`j` that :meth:`sweep` orthonormalises against the tangent,
        with its station derivatives: the track frame's :math:`j(u)` (a subclass for a rail
        that carries its own section, e.g. :class:`track.beam_rail.BeamRailSweep`, overrides
        this).

        Parameters
        ----------
        u : (m,) float
            Validated stations in m.
        x : tuple of (m,) float
            The curve parameter :math:`x(u)` and its first ``d`` station derivatives
            (``d = len(x) - 1``, the requested sweep order).
        track : dict
            The track frame ``"A"`` and its station derivatives ``"A1"``, ``"A2"`` up to
            order ``d``, each (m, 3, 3).

        Returns
        -------
        tuple of (m, 3) float
            :math:`j`, :math:`j_u`, :math:`j_{uu}` up to order ``d``.
        """
        return tuple(track[f"A{k}" if k else "A"][:, :, 1] for k in range(len(x)))

    def position(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Rail point (``der=0``) or its station derivatives, shape ``u.shape + (3,)``."""
        smp = self.sweep(u, _sweep_der(der))
        return (smp.position, smp.position_u, smp.position_uu)[der]

    def profile_frame(self, u: ArrayLike) -> NDArray[np.float64]:
        """Profile frames ``[T, j_p, k_p]`` (zero yaw), shape ``u.shape + (3, 3)``."""
        return self.sweep(u, 0).frame


class AncfRailSweep(_CurveSweep):
    """A rail given as an ANCF cable mesh, as a :class:`RailSweep`.

    Parameters
    ----------
    mesh : ancf.CableMesh
        The rail (reference or deformed), parameterised as :meth:`RailCurve.to_ancf` does:
        its ``x`` runs over the rail's arc length ``[0, rail.length]`` (default) or over the
        stations ``[0, alignment.length]``.
    rail : RailCurve
        The exact rail the mesh stands for: its alignment gives the track frame (lateral axis
        :math:`j`) and its arc length the map from station ``u`` to ``x``.
    parameter : {"arc_length", "station"}

    Notes
    -----
    The profile frame has the mesh's own unit tangent and the lateral axis of the track frame
    orthonormalised against it (zero yaw relative to the track frame), as for rail profile
    frames on ANCF track (Marquis, Zaazaa, Sinokrot & Shabana, ASME J. Comput. Nonlinear
    Dyn. 5(1), 2010).  Derivatives are exact (mesh derivatives up to ``r_xxx``).

    Examples
    --------
    >>> from track.alignment import Alignment, Arc
    >>> rail = RailPair(Alignment([Arc(40.0, 1 / 200.0)])).left
    >>> sweep = AncfRailSweep(rail.to_ancf(5.0), rail)
    >>> exact, approx = rail.sweep(12.5), sweep.sweep(12.5)
    >>> bool(np.abs(approx.position - exact.position).max() < 1e-6)
    True
    """

    _what = "mesh"

    def __init__(self, mesh: ancf.CableMesh, rail: RailCurve,
                 parameter: Parameter = "arc_length"):
        if not isinstance(mesh, ancf.CableMesh):
            raise GeometryError(f"mesh must be an ancf.CableMesh, got {type(mesh).__name__}")
        self.mesh = mesh
        super().__init__(rail, parameter, (float(mesh.x[0]), float(mesh.x[-1])))

    @classmethod
    def from_rail(cls, rail: RailCurve, element_length: float, order: int = 3,
                  c2: bool = True, parameter: Parameter = "arc_length",
                  tear: Tear = "raise") -> "AncfRailSweep":
        """The sweep along ``rail.to_ancf(element_length, order, c2, parameter, tear)``."""
        return cls(rail.to_ancf(element_length, order, c2, parameter, tear), rail, parameter)

    def _curve(self, x: NDArray, der: int) -> NDArray:
        return self.mesh.evaluate(x, der)

    def _nodes(self) -> tuple[NDArray, NDArray]:
        """Distinct node parameters and the mesh's continuity there: its record
        (:attr:`ancf.CableMesh.continuity`) or, without one, the element's own (C1 for
        ``Cable3``, C2 for ``Cable5``, C0 at joints)."""
        x = self.mesh.x
        xu = np.unique(x)
        cont = np.full(xu.size, 2, dtype=np.int64)
        rec = self.mesh.continuity
        if rec is not None:
            cont[1:-1] = np.minimum(np.asarray(rec, dtype=np.int64), 2)
        else:
            cont[1:-1] = 2 if self.mesh.order == 5 else 1
            cont[np.isin(xu, x[self.mesh.joints])] = 0
        cont[[0, -1]] = 2
        return xu, cont


class BSplineRailSweep(_CurveSweep):
    """A rail given as a ``scipy.interpolate.BSpline`` (``c`` of shape ``(n, 3)``), as a
    :class:`RailSweep`.

    Parameters
    ----------
    spline : scipy.interpolate.BSpline
        Degree >= 2, parameter as :meth:`RailCurve.to_bspline` (the rail's arc length by
        default, or the station).
    rail : RailCurve
    parameter : {"arc_length", "station"}

    Notes
    -----
    The same frame rule as :class:`AncfRailSweep`; breakpoints are the distinct knots, with
    continuity ``degree - multiplicity`` (at most 2).

    Examples
    --------
    >>> from track.alignment import Alignment, Arc
    >>> rail = RailPair(Alignment([Arc(40.0, 1 / 200.0)])).right
    >>> sweep = BSplineRailSweep(rail.to_bspline(5.0), rail)
    >>> bool(np.abs(sweep.sweep(7.0).frame - rail.profile_frame(7.0)).max() < 1e-6)
    True
    """

    _what = "B-spline"

    def __init__(self, spline: BSpline, rail: RailCurve, parameter: Parameter = "arc_length"):
        if not isinstance(spline, BSpline):
            raise GeometryError(f"spline must be a scipy.interpolate.BSpline, got "
                                f"{type(spline).__name__}")
        c = np.asarray(spline.c)
        if c.ndim != 2 or c.shape[1] != 3 or spline.k < 2:
            raise GeometryError(f"spline must be a space curve (c of shape (n, 3)) of degree "
                                f">= 2, got c of shape {c.shape} and degree {int(spline.k)}")
        self.spline = spline
        t, k = spline.t, spline.k
        super().__init__(rail, parameter, (float(t[k]), float(t[-k - 1])))

    @classmethod
    def from_rail(cls, rail: RailCurve, element_length: float, order: int = 3,
                  c2: bool = True, parameter: Parameter = "arc_length",
                  tear: Tear = "raise") -> "BSplineRailSweep":
        """The sweep along ``rail.to_bspline(element_length, order, c2, parameter, tear)``."""
        return cls(rail.to_bspline(element_length, order, c2, parameter, tear), rail, parameter)

    def _curve(self, x: NDArray, der: int) -> NDArray:
        if der > self.spline.k:
            return np.zeros((x.size, 3))
        return self.spline(x, nu=der)

    def _nodes(self) -> tuple[NDArray, NDArray]:
        t, k = self.spline.t, self.spline.k
        inner = t[k : t.size - k]
        xu, mult = np.unique(inner, return_counts=True)
        cont = np.minimum(k - mult, 2).astype(np.int64)
        cont[[0, -1]] = 2
        return xu, cont


def ancf_rail_errors(rails: RailPair, element_lengths: ArrayLike, order: int = 3,
                     c2: bool = True, parameter: Parameter = "arc_length",
                     samples_per_element: int = 8, tear: Tear = "raise"
                     ) -> dict[str, dict[str, NDArray[np.float64]]]:
    """Geometric error of ANCF rail meshes against the exact rails, against element length.

    Parameters
    ----------
    rails : RailPair
    element_lengths : (n,) float
        Target element lengths in m.
    order, c2, parameter, tear
        As :meth:`RailCurve.to_ancf`: a torn rail raises
        :class:`~track.errors.ContinuityError` unless ``tear="close"``, with which the
        position error stalls at about half the largest gap (reported as ``"gap"``).
    samples_per_element : int

    Returns
    -------
    dict
        ``{"left": {...}, "right": {...}}``, each with arrays ``"h"`` (longest element),
        ``"position"``, ``"tangent"``, ``"curvature"`` (maximum errors, see
        :meth:`RailCurve.mesh_error`) and ``"order"``: the fitted slopes of
        ``log(error)`` against ``log(h)`` (``np.polyfit``), keys as the errors (NaN if
        fewer than two lengths), and ``"gap"``: the largest gap (m) of a torn rail (0 if none).
    """
    try:
        hs = np.asarray(element_lengths, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise GeometryError(
            f"element_lengths {_plain(element_lengths)}: expected positive lengths"
        ) from None
    if hs.size == 0 or not np.all(np.isfinite(hs)) or np.any(hs <= 0):
        raise GeometryError(f"element_lengths {_plain(element_lengths)}: expected positive lengths")
    out: dict[str, dict] = {}
    for rail in rails:
        rows = [rail.mesh_error(rail.to_ancf(h, order, c2, parameter, tear), parameter,
                                samples_per_element) for h in hs]
        res = {k: np.array([r[k] for r in rows]) for k in ("h", "position", "tangent",
                                                           "curvature")}
        slopes = {}
        for k in ("position", "tangent", "curvature"):
            ok = res[k] > 0
            slopes[k] = (float(np.polyfit(np.log(res["h"][ok]), np.log(res[k][ok]), 1)[0])
                         if ok.sum() >= 2 else float("nan"))
        res["order"] = slopes
        gaps = rail.tears()[1]
        res["gap"] = float(gaps.max()) if gaps.size else 0.0
        out[rail.side] = res
    return out
