r"""Contact search: every gap minimum of a wheel on its rail surface.

For a wheel (a surface of revolution about the axle) over a rail surface swept along the rail
(:class:`track.surface.RailSurface`, exact, ANCF or B-spline rail), a contact point is a local
minimum of the gap between the two surfaces.  The search works in the rail's own **profile
frame** at the wheelset's station ``u`` (origin the rail curve point, axes the rail tangent
``T``, the lateral ``j_p`` and the up axis ``k_p``; local ``Y`` positive to the rail's field
side):

1. the rail cross-section ``Z = z_r(Y)`` at ``u`` and its longitudinal curvature are sampled
   from the surface's public ``evaluate`` (:class:`RailSection`);
2. on every wheel circle, the **contact locus** point is the one whose wheel normal is
   perpendicular to ``T`` (Vollebregt, VSD 60(4) 2022, planar contact approach; for zero yaw
   it is the lowest point of the circle, the planar search).  For the profile point ``y_w``
   with slope ``z_w'`` and the rail axis ``t`` in wheel coordinates,
   :math:`t_x \sin\theta - t_z \cos\theta = -z_w' t_y`, solved in closed form;
3. the vertical gap :math:`g = Z_w - (z_r(Y_w) - \tfrac12 \kappa_{r,x} X_w^2)` along the locus
   is scanned, its local minima separated by a hump higher than ``TOL.prominence`` are the
   contact points (tread and flange), each refined by golden-section search and then
   successive parabolic steps (``contact._kernels._refine_minimum``, shared with the batched
   runs of :mod:`contact.run`);
4. per contact: position, rail normal, contact angle :math:`\delta = \arctan z_r'(Y)`,
   rolling radius :math:`\rho = r_0 - z_w(y_w)`, principal curvatures of wheel
   (:math:`\cos(\arctan z_w')/\rho`, :math:`z_w''/(1+z_w'^2)^{3/2}`) and rail, and the normal
   penetration :math:`-g\cos\delta` (the two profiles are parallel at a gap minimum).

:func:`search_3d` solves the full three-dimensional common-normal problem on the rail surface
itself (four equations in the wheel's ``(y_w, \theta)`` and the rail's ``(u, s)``, Newton)
from the locus points; the two agree at zero yaw on straight track
(Shabana, Zaazaa, Sugiyama, *Railroad Vehicle Dynamics*, CRC 2008, ch. 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from contact import _kernels as K
from contact._config import TOL
from contact.errors import ContactError, ConvergenceError, NoContactError, WheelsetError
from contact.wheels import Wheelset, WheelsetPose

__all__ = ["RailSection", "TrackSection", "ContactSet", "wheelset_contacts", "search_3d",
           "SIDES"]

SIDES = ("left", "right")


# ---------------------------------------------------------------------- rail sections
@dataclass(frozen=True)
class RailSection:
    """The cross-section of one rail surface at a station, in the rail's profile frame.

    Attributes
    ----------
    side : str
    station : float
    y, z, dz, ddz : (n,) float
        Lateral ``Y`` (field side positive, increasing), height, slope and second derivative
        of the cross-section ``Z = z_r(Y)``.
    k_long : (n,) float
        Longitudinal principal curvature of the surface (1/m, convex positive).
    origin : (3,) float
        Rail curve point ``r(u)`` (global).
    frame : (3, 3) float
        Local axes as columns in global coordinates: ``T``, ``sign * j_p``, ``k_p`` (the
        local ``Y`` runs to this rail's field side).
    profile_frame : (3, 3) float
        The rail's profile frame ``[T, j_p, k_p]`` itself (``j_p`` to the left on both rails),
        the reference frame of :func:`contact.creepage.contact_frames`.
    """

    side: str
    station: float
    y: NDArray[np.float64]
    z: NDArray[np.float64]
    dz: NDArray[np.float64]
    ddz: NDArray[np.float64]
    k_long: NDArray[np.float64]
    origin: NDArray[np.float64]
    frame: NDArray[np.float64]
    profile_frame: NDArray[np.float64]

    @classmethod
    def from_surface(cls, surface, station: float, step: float = TOL.rail_step
                     ) -> RailSection:
        """Sample ``surface`` (a :class:`track.surface.RailSurface`) at ``station``.

        The profile's graph range is sampled every ``step`` m with the surface's public
        ``evaluate(u, s)``; points and tangents are projected on the rail's profile frame at
        the rail point (``surface.rail.sweep(u)``, the rail sweep protocol of
        :mod:`track.rails`: exact, ANCF or B-spline rail); the second
        derivative follows from the transverse principal curvature,
        :math:`z'' = -\\kappa_t (1 + z'^2)^{3/2}`.
        """
        u = float(station)
        if not np.isfinite(u):
            raise ContactError(f"station {u}: expected a finite number")
        prof = surface.profile
        lo, hi = prof.graph_range
        n = max(8, int(np.ceil((hi - lo) / step)) + 1)
        yp = np.linspace(lo, hi, n)
        s = prof.s_of_y(yp)
        try:
            ev = surface.evaluate(np.full(n, u), s)
            sw = surface.rail.sweep(u, der=0)
            r = np.asarray(sw.position, dtype=np.float64).reshape(3)
            F = np.asarray(sw.frame, dtype=np.float64).reshape(3, 3)
        except ValueError as exc:  # track errors are ValueErrors
            raise ContactError(f"rail surface at station {u}: {exc}") from None
        sign = float(surface.sign)
        D = np.diag([1.0, sign, 1.0])
        F_loc = F @ D
        L = (ev.point - r) @ F_loc
        dL = ev.s_s @ F_loc
        # contiguous columns: the kernels are compiled once, for C-contiguous arrays
        Y, Z = np.ascontiguousarray(L[:, 1]), np.ascontiguousarray(L[:, 2])
        if np.any(np.diff(Y) <= 0.0):
            raise ContactError(f"the {surface.rail.side} rail cross-section at u={u} is not a "
                               "graph over its lateral coordinate")
        dz = dL[:, 2] / dL[:, 1]
        ddz = -ev.curvatures[:, 1] * (1.0 + dz * dz) ** 1.5
        side = "left" if sign > 0 else "right"
        return cls(side=side, station=u, y=Y, z=Z, dz=dz, ddz=ddz,
                   k_long=np.ascontiguousarray(ev.curvatures[:, 0]), origin=r, frame=F_loc,
                   profile_frame=F)


class TrackSection:
    """Both rail cross-sections and the track frame at one station.

    Parameters
    ----------
    surfaces : dict
        ``{"left": RailSurface, "right": RailSurface}`` (:func:`track.surface.rail_surfaces`).
    station : float
        Track station ``u`` in m.
    step : float
        Lateral sampling step of the rail sections in m.

    Notes
    -----
    The track frame ``A(u)`` and centreline point ``R(u)`` come from the rails' alignment;
    each rail keeps its own profile frame (pitched against the track frame in a spiral).
    """

    def __init__(self, surfaces: dict, station: float, step: float = TOL.rail_step):
        if not isinstance(surfaces, dict) or set(surfaces) != set(SIDES):
            raise ContactError("surfaces must be a dict with keys 'left' and 'right'")
        self.station = float(station)
        self.surfaces = surfaces
        self.rails = {side: RailSection.from_surface(surfaces[side], station, step)
                      for side in SIDES}
        al = _alignment(surfaces["left"].rail)
        self.A = np.asarray(al.frame(self.station), dtype=np.float64).reshape(3, 3)
        self.R = np.asarray(al.position(self.station), dtype=np.float64).reshape(3)
        self._Q = {}
        self._q0 = {}
        for side in SIDES:
            rs = self.rails[side]
            self._Q[side] = rs.frame.T @ self.A
            self._q0[side] = rs.frame.T @ (self.R - rs.origin)

    def placement(self, wheelset: Wheelset, pose: WheelsetPose | None = None
                  ) -> dict[str, tuple[NDArray, NDArray]]:
        """Per wheel ``(M, o)``: mirrored wheel coordinates -> the rail's local coordinates."""
        return self.placements(wheelset, [wheelset.pose if pose is None else pose])

    def placements(self, wheelset: Wheelset, poses) -> dict[str, tuple[NDArray, NDArray]]:
        """``(M (P, 3, 3), o (P, 3))`` per wheel for a sequence of poses."""
        rl, rr = wheelset.radii
        rbar = 0.5 * (rl + rr)
        B = np.stack([p.rotation() for p in poses])
        c = np.array([[0.0, p.y, rbar + p.z] for p in poses])
        out = {}
        for side in SIDES:
            Dw = np.diag([1.0, 1.0 if side == "left" else -1.0, 1.0])
            Q = self._Q[side]
            M = np.einsum("ij,pjk,kl->pil", Q, B, Dw)
            o = c @ Q.T + self._q0[side]
            out[side] = (np.ascontiguousarray(M), np.ascontiguousarray(o))
        return out


def _alignment(sweep):
    """The alignment behind a rail sweep (the exact rail's, or the one the mesh stands for)."""
    for obj in (sweep, getattr(sweep, "rail", None)):
        al = getattr(obj, "alignment", None)
        if al is not None:
            return al
    raise ContactError(f"rail sweep {type(sweep).__name__} has no alignment (track frame)")


# ---------------------------------------------------------------------- results
@dataclass(frozen=True)
class ContactSet:
    """Contact points of one wheel, ordered from the field side (tread first).

    Attributes
    ----------
    side : str
    wheel_y : (k,) float
        Lateral coordinate of the contact on the wheel profile (m, from the taping line,
        field side positive).
    rail_y : (k,) float
        Lateral coordinate on the rail cross-section (m, rail profile frame, field side
        positive).
    longitudinal : (k,) float
        Position along the rail from the axle's plane (m, non-zero under yaw).
    theta : (k,) float
        Angle of the contact point on the wheel circle from its lowest point (rad).
    position : (k, 3) float
        Contact point on the rail (global coordinates).
    normal : (k, 3) float
        Outward unit normal of the rail (global).
    contact_angle : (k,) float
        :math:`\\delta = \\arctan z_r'` (rad) in the rail profile frame, positive when the
        normal leans towards the track centre (flange contact: up to 70 deg for S1002).
    rolling_radius : (k,) float
    wheel_curvatures, rail_curvatures : (k, 2) float
        Principal curvatures (1/m, convex positive), index 0 rolling direction, 1 lateral.
    gap : (k,) float
        Vertical gap (m), negative when penetrating.
    penetration : (k,) float
        Normal rigid overlap :math:`-g \\cos\\delta` (m, positive when penetrating).
    """

    side: str
    wheel_y: NDArray[np.float64]
    rail_y: NDArray[np.float64]
    longitudinal: NDArray[np.float64]
    theta: NDArray[np.float64]
    position: NDArray[np.float64]
    normal: NDArray[np.float64]
    contact_angle: NDArray[np.float64]
    rolling_radius: NDArray[np.float64]
    wheel_curvatures: NDArray[np.float64]
    rail_curvatures: NDArray[np.float64]
    gap: NDArray[np.float64]
    penetration: NDArray[np.float64]

    def __len__(self) -> int:
        return int(self.wheel_y.size)

    @property
    def lowest(self) -> int:
        """Index of the contact with the smallest gap (the rigid contact point)."""
        if len(self) == 0:
            raise NoContactError(f"the {self.side} wheel has no contact point")
        return int(np.argmin(self.gap))


def _contact_set(side: str, rows: NDArray, rail: RailSection) -> ContactSet:
    rows = rows[np.argsort(-rows[:, K.C_YW])]  # field side first
    dzr, dzw = rows[:, K.C_DZR], rows[:, K.C_DZW]
    delta = np.arctan(dzr)
    cr, cw = 1.0 / np.sqrt(1.0 + dzr**2), 1.0 / np.sqrt(1.0 + dzw**2)
    rho = rows[:, K.C_RHO]
    loc = np.stack([rows[:, K.C_X], rows[:, K.C_Y], rows[:, K.C_ZR]], axis=1)
    n_loc = np.stack([np.zeros_like(dzr), -dzr * cr, cr], axis=1)
    return ContactSet(
        side=side, wheel_y=rows[:, K.C_YW].copy(), rail_y=rows[:, K.C_Y].copy(),
        longitudinal=rows[:, K.C_X].copy(), theta=rows[:, K.C_THETA].copy(),
        position=rail.origin + loc @ rail.frame.T, normal=n_loc @ rail.frame.T,
        contact_angle=delta, rolling_radius=rho.copy(),
        wheel_curvatures=np.stack([cw / rho, rows[:, K.C_DDZW] * cw**3], axis=1),
        rail_curvatures=np.stack([rows[:, K.C_KLR], -rows[:, K.C_DDZR] * cr**3], axis=1),
        gap=rows[:, K.C_GAP].copy(), penetration=-rows[:, K.C_GAP] * cr,
    )


def _search(wheelset: Wheelset, section: TrackSection, poses, tol=TOL):
    """Raw kernel output per wheel: ``(rows (P, max, N_COLS), counts (P,))``."""
    place = section.placements(wheelset, poses)
    e = wheelset.taping_line_offset
    out = {}
    for side, r0 in zip(SIDES, wheelset.radii):
        w = wheelset.profile(side).table(tol.wheel_step)
        rail = section.rails[side]
        M, o = place[side]
        rows = np.zeros((M.shape[0], tol.max_contacts, K.N_COLS))
        counts = np.zeros(M.shape[0], dtype=np.int64)
        K._search_poses(w.y, w.z, w.dz, w.ddz, r0, e, M, o, rail.y, rail.z, rail.dz,
                        rail.ddz, rail.k_long, tol.prominence, tol.report_window,
                        tol.refine_abs, max(1, int(round(tol.scan_step / tol.wheel_step))),
                        rows, counts)
        out[side] = (rows, counts)
    return out


def wheelset_contacts(wheelset: Wheelset, section: TrackSection,
                      pose: WheelsetPose | None = None) -> dict[str, ContactSet]:
    """All contact points of both wheels of a wheelset (rigid surfaces, locus search).

    Parameters
    ----------
    wheelset : Wheelset
    section : TrackSection
        The rails at the wheelset's station.
    pose : WheelsetPose, optional
        Default ``wheelset.pose``; its station should be ``section.station``.

    Returns
    -------
    dict
        ``{"left": ContactSet, "right": ContactSet}``: every gap minimum within
        ``TOL.report_window`` of the wheel's lowest one (penetrating or not).

    Raises
    ------
    NoContactError
        A wheel has no gap minimum over its rail (it does not reach the rail laterally).
    """
    if not isinstance(wheelset, Wheelset):
        raise WheelsetError(f"expected a Wheelset, got {type(wheelset).__name__}")
    if not isinstance(section, TrackSection):
        raise ContactError(f"expected a TrackSection, got {type(section).__name__}")
    pose = wheelset.pose if pose is None else pose
    raw = _search(wheelset, section, [pose])
    out = {}
    for side in SIDES:
        rows, counts = raw[side]
        if counts[0] == 0:
            raise NoContactError(
                f"the {side} wheel does not reach the {side} rail at lateral shift "
                f"y={pose.y} m, yaw={pose.yaw} rad (no gap minimum over the rail)")
        out[side] = _contact_set(side, rows[0, :counts[0]], section.rails[side])
    return out


# ---------------------------------------------------------------------- full 3D search
def _wheel_point(wheelset, side, yw, th, B, c, A, R):
    """Wheel surface point, its tangents d/dyw, d/dth and outward normal (global)."""
    prof = wheelset.profile(side)
    r0 = wheelset.radii[0 if side == "left" else 1]
    sgn = 1.0 if side == "left" else -1.0
    e = wheelset.taping_line_offset
    z = float(prof.z(yw))
    dz = float(prof.z(yw, der=1))
    rho = r0 - z
    er = np.array([np.sin(th), 0.0, -np.cos(th)])
    et = np.array([np.cos(th), 0.0, np.sin(th)])
    ey = np.array([0.0, sgn, 0.0])
    p = rho * er + (e + yw) * ey
    p_y = -dz * er + ey
    p_t = rho * et
    n = (dz * ey + er) / np.sqrt(1.0 + dz * dz)
    G = A @ B
    return R + A @ c + G @ p, G @ p_y, G @ p_t, G @ n


def search_3d(wheelset: Wheelset, section: TrackSection, pose: WheelsetPose | None = None,
              contacts: dict[str, ContactSet] | None = None, tol=TOL
              ) -> dict[str, ContactSet]:
    r"""Contact points from the full 3D common-normal conditions on the rail surfaces.

    For each contact of the locus search (the start values), Newton's method solves for the
    wheel surface parameters :math:`(y_w, \theta)` and the rail surface parameters
    :math:`(u, s)` with

    .. math:: (W - S)\cdot S_u = 0,\quad (W - S)\cdot S_s = 0,\quad
              n_w\cdot S_u = 0,\quad n_w\cdot S_s = 0,

    :math:`W` the wheel point, :math:`S` the rail surface point (``surface.evaluate``),
    :math:`n_w` the wheel's outward normal (the distance vector and both normals are then
    parallel).  The gap is :math:`(W - S)\cdot n_r`.  The Jacobian is taken by central
    differences (the surfaces are C2).

    Returns
    -------
    dict
        ``{"left": ContactSet, "right": ContactSet}`` with the 3D results (``rail_y`` the
        lateral coordinate of the rail point in the rail profile frame at the contact's own
        station, ``longitudinal`` its station offset along the rail).
    """
    pose = wheelset.pose if pose is None else pose
    if contacts is None:
        contacts = wheelset_contacts(wheelset, section, pose)
    B = pose.rotation()
    rbar = 0.5 * sum(wheelset.radii)
    c = np.array([0.0, pose.y, rbar + pose.z])
    A, R = section.A, section.R
    out = {}
    for side in SIDES:
        cs = contacts[side]
        surf = section.surfaces[side]
        prof = surf.profile
        r0 = wheelset.radii[0 if side == "left" else 1]
        rows = []
        for k in range(len(cs)):
            x = np.array([cs.wheel_y[k], cs.theta[k], section.station + cs.longitudinal[k],
                          float(prof.s_of_y(cs.rail_y[k]))])

            def resid(x):
                W, _, _, nw = _wheel_point(wheelset, side, x[0], x[1], B, c, A, R)
                ev = surf.evaluate(x[2], x[3], curvatures=False)
                d = W - ev.point
                return np.array([d @ ev.s_u, d @ ev.s_s, nw @ ev.s_u, nw @ ev.s_s])

            scale = np.array([1.0, r0, 1.0, 1.0])
            for _ in range(tol.newton_iterations + 1):
                if _ == tol.newton_iterations:
                    raise ConvergenceError(f"3D search on the {side} wheel did not converge "
                                           f"from y_w={float(cs.wheel_y[k])} m")
                f = resid(x)
                J = np.empty((4, 4))
                for j in range(4):
                    h = 1e-7 / scale[j]
                    dx = np.zeros(4)
                    dx[j] = h
                    J[:, j] = (resid(x + dx) - resid(x - dx)) / (2 * h)
                try:
                    step = np.linalg.solve(J, f)
                except np.linalg.LinAlgError:
                    raise ContactError(f"3D search: singular Jacobian on the {side} wheel at "
                                       f"y_w={float(x[0])} m") from None
                x = x - step
                if np.max(np.abs(step) * scale) < tol.newton_abs:
                    break
            W, _, _, nw = _wheel_point(wheelset, side, x[0], x[1], B, c, A, R)
            ev = surf.evaluate(x[2], x[3])
            nr = ev.normal
            gap_n = float((W - ev.point) @ nr)
            F = np.asarray(surf.rail.sweep(x[2], der=0).frame).reshape(3, 3)
            nl = F.T @ nr
            delta = float(np.arctan2(-surf.sign * nl[1], nl[2]))
            z = float(wheelset.profile(side).z(x[0]))
            dzw = float(wheelset.profile(side).z(x[0], der=1))
            ddzw = float(wheelset.profile(side).z(x[0], der=2))
            rho = r0 - z
            cw = 1.0 / np.sqrt(1.0 + dzw * dzw)
            rows.append(dict(wheel_y=x[0], theta=x[1], u=x[2],
                             rail_y=float(prof.evaluate(x[3])[0]),
                             position=ev.point, normal=nr, delta=delta, rho=rho,
                             kw=(cw / rho, ddzw * cw**3), kr=tuple(ev.curvatures),
                             gap=gap_n / np.cos(delta), pen=-gap_n))
        rows.sort(key=lambda r: -r["wheel_y"])
        out[side] = ContactSet(
            side=side, wheel_y=np.array([r["wheel_y"] for r in rows]),
            rail_y=np.array([r["rail_y"] for r in rows]),
            longitudinal=np.array([r["u"] - section.station for r in rows]),
            theta=np.array([r["theta"] for r in rows]),
            position=np.array([r["position"] for r in rows]).reshape(-1, 3),
            normal=np.array([r["normal"] for r in rows]).reshape(-1, 3),
            contact_angle=np.array([r["delta"] for r in rows]),
            rolling_radius=np.array([r["rho"] for r in rows]),
            wheel_curvatures=np.array([r["kw"] for r in rows]).reshape(-1, 2),
            rail_curvatures=np.array([r["kr"] for r in rows]).reshape(-1, 2),
            gap=np.array([r["gap"] for r in rows]),
            penetration=np.array([r["pen"] for r in rows]))
    return out
