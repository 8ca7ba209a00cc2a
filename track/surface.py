r"""Rail surfaces: the rail profile swept along any rail in its profile frame.

For a rail sweep (:class:`track.rails.RailSweep`: rail point :math:`r(u)` and profile frame
:math:`P(u) = [T, j_p, k_p]`) and a profile :math:`(y(s), z(s))` (:mod:`track.profiles`, ``y``
to the field side, ``z`` up, chord-length parameter ``s``) the rail surface is

.. math:: S(u, s) = r(u) + Y(s)\, j_p(u) + z(s)\, k_p(u), \qquad Y = \pm y

(``+`` on the left rail, ``-`` on the right), with analytic derivatives, the outward unit
normal :math:`n = \pm S_u \times S_s / |S_u \times S_s|` and the principal curvatures from the
fundamental forms (do Carmo, *Differential Geometry of Curves and Surfaces*, 1976, §3-3),
**positive where the surface is convex** (the sign of Hertz theory); index 0 longitudinal,
1 transverse.  :meth:`RailSurface.locate` inverts it (Piegl & Tiller, *The NURBS Book*, 2nd
ed., §6.1); :meth:`RailSurface.to_bspline` gives an :class:`ancf.BSplineSurface` (re-exported
here), :meth:`RailSurface.to_trimesh` a triangle mesh.  Derivations, the behaviour at kinks
and measured accuracy: ``docs/rail_geometry.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

import ancf
from ancf.bspline_surface import BSplineSurface
from track.alignment import station_array
from track.errors import GeometryError
from track.profiles import RailProfile
from track.rails import AncfRailSweep, RailCurve, RailPair, RailSweep


@dataclass(frozen=True)
class SurfaceTolerances:
    """Named tolerances of :mod:`track.surface`."""

    #: station spacing (m) of the centreline samples that seed :meth:`RailSurface.locate`
    seed_step: float = 0.5
    #: number of profile samples that seed :meth:`RailSurface.locate`
    seed_profile: int = 2001
    #: projections of a point on the rail tangent that refine the seed station
    seed_projections: int = 2
    #: Newton iterations of :meth:`RailSurface.locate`
    newton_iterations: int = 40
    #: a Newton step shorter than this, relative to max(1 m, |p|), ends the iteration
    newton_step: float = 1e-15
    #: tangential offset (relative to max(1 m, |p|)) of a closest point at a parameter bound
    #: above which the point is off the surface
    off_surface: float = 1e-11
    #: distance (m, station) from a kink of the sweep within which :meth:`RailSurface.locate`
    #: also tries the piece on the other side (the sweep folds there by |z| x kink angle)
    kink_band: float = 0.01
    #: relative distance (to max(1 m, |u|)) an interior piece end is kept inside the piece by
    #: the Newton iteration of :meth:`RailSurface.locate` (the sweep is evaluated from the
    #: right at a breakpoint)
    piece_end: float = 1e-12
    #: largest probe step (m) for one-sided limits of the sweep at C0 nodes of
    #: :meth:`RailSurface.to_bspline`
    one_sided_step: float = 1e-4
    #: a jump (of the unit frame axes) above this at a C0 node is a step of the swept
    #: surface, kept local by :meth:`RailSurface.to_bspline`
    frame_step: float = 1e-12


SURFACE_TOL = SurfaceTolerances()

__all__ = ["BSplineSurface", "RailSurface", "SurfacePoint", "rail_surfaces",
           "ancf_surface_errors", "SurfaceTolerances", "SURFACE_TOL"]


# ------------------------------------------------------------------------------ rail surface
@dataclass(frozen=True)
class SurfacePoint:
    """Evaluation of a rail surface at parameter pairs ``(u, s)``.

    Attributes
    ----------
    point : (m, 3) float
    normal : (m, 3) float
        Outward unit normal.
    s_u, s_s : (m, 3) float
        Partial derivatives :math:`S_u`, :math:`S_s`.
    curvatures : (m, 2) float
        Principal curvatures (1/m), convex positive; index 0 longitudinal, 1 transverse.
    directions : (m, 2, 3) float
        Unit principal directions (rows match ``curvatures``).
    """

    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    s_u: NDArray[np.float64]
    s_s: NDArray[np.float64]
    curvatures: NDArray[np.float64]
    directions: NDArray[np.float64]


def _dot(a: NDArray, b: NDArray) -> NDArray:
    return np.einsum("...i,...i->...", a, b)


class RailSurface:
    """The surface of one rail: a profile swept along a rail in its profile frame.

    Parameters
    ----------
    rail : RailSweep
        Any object with the public sweep protocol (:class:`track.rails.RailSweep`): the exact
        :class:`~track.rails.RailCurve`, an :class:`~track.rails.AncfRailSweep` (the rail as
        an ANCF mesh) or a :class:`~track.rails.BSplineRailSweep`.
    profile : track.profiles.RailProfile
        In the profile frame (``y`` to the field side); include any rail inclination
        (:meth:`RailProfile.inclined`).

    Examples
    --------
    >>> from track.alignment import Alignment, Line
    >>> from track.rails import RailPair
    >>> from track.profiles import RailProfile
    >>> prof = RailProfile.uic60()
    >>> surf = RailSurface(RailPair(Alignment([Line(10.0)])).left, prof)
    >>> ev = surf.evaluate_y(5.0, 0.0)
    >>> ev.curvatures.round(3).tolist()
    [0.0, 3.333]
    """

    def __init__(self, rail: RailSweep, profile: RailProfile):
        if isinstance(rail, ancf.CableMesh):
            raise GeometryError("a CableMesh alone has no track frame: wrap it as "
                                "track.rails.AncfRailSweep(mesh, rail_curve)")
        if isinstance(rail, BSpline):
            raise GeometryError("a BSpline alone has no track frame: wrap it as "
                                "track.rails.BSplineRailSweep(spline, rail_curve)")
        if not isinstance(rail, RailSweep):
            raise GeometryError(f"rail must offer the rail sweep protocol (track.rails.RailSweep:"
                                f" a RailCurve, AncfRailSweep, ...), got {type(rail).__name__}")
        if not isinstance(profile, RailProfile):
            raise GeometryError(f"profile must be a RailProfile, got {type(profile).__name__}")
        self.rail = rail
        self.profile = profile
        self.sign = float(rail.sign)
        self._locate_cache: dict = {}

    def __repr__(self) -> str:
        return f"RailSurface({self.rail.side}, {self.profile.name!r})"

    def _pairs(self, u: ArrayLike, s: ArrayLike) -> tuple[NDArray, NDArray, tuple[int, ...]]:
        (u1, us), (s1, sh) = station_array(u, "rail station"), station_array(s, "profile s")
        try:
            uu, ss = np.broadcast_arrays(u1.reshape(us), s1.reshape(sh))
        except ValueError:
            raise GeometryError(f"stations of shape {us} and profile parameters of shape {sh}"
                                " do not broadcast") from None
        return uu.reshape(-1), ss.reshape(-1), uu.shape

    def _profile(self, ss: NDArray, der: int) -> tuple[NDArray, NDArray]:
        p = self.profile.evaluate(ss, der)
        return self.sign * p[:, 0], p[:, 1]

    def point(self, u: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        """Surface points :math:`S(u, s)`, shape ``(m, 3)`` (``u``, ``s`` broadcast)."""
        uu, ss, shape = self._pairs(u, s)
        return self._forms(uu, ss, 0)[0].reshape(shape + (3,))

    def normal(self, u: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        """Outward unit normals, shape ``(m, 3)``."""
        return self.evaluate(u, s, curvatures=False).normal

    def _forms(self, uu: NDArray, ss: NDArray, order: int) -> tuple[NDArray, ...]:
        """``S`` and its partial derivatives up to ``order`` (0, 1 or 2) at flat pairs:
        ``(S,)``, ``(S, S_u, S_s)`` or ``(S, S_u, S_s, S_uu, S_us, S_ss, r_u)``."""
        smp = self.rail.sweep(uu, order)
        P0 = smp.frame.reshape(-1, 3, 3)
        Y0, Z0 = self._profile(ss, 0)
        j0, k0 = P0[:, :, 1], P0[:, :, 2]
        S = smp.position.reshape(-1, 3) + Y0[:, None] * j0 + Z0[:, None] * k0
        if order == 0:
            return (S,)
        P1 = smp.frame_u.reshape(-1, 3, 3)
        r1 = smp.position_u.reshape(-1, 3)
        Y1, Z1 = self._profile(ss, 1)
        j1, k1 = P1[:, :, 1], P1[:, :, 2]
        Su = r1 + Y0[:, None] * j1 + Z0[:, None] * k1
        Ss = Y1[:, None] * j0 + Z1[:, None] * k0
        if order == 1:
            return S, Su, Ss
        P2 = smp.frame_uu.reshape(-1, 3, 3)
        Y2, Z2 = self._profile(ss, 2)
        j2, k2 = P2[:, :, 1], P2[:, :, 2]
        Suu = smp.position_uu.reshape(-1, 3) + Y0[:, None] * j2 + Z0[:, None] * k2
        Sus = Y1[:, None] * j1 + Z1[:, None] * k1
        Sss = Y2[:, None] * j0 + Z2[:, None] * k0
        return S, Su, Ss, Suu, Sus, Sss, r1

    def evaluate(self, u: ArrayLike, s: ArrayLike, curvatures: bool = True) -> SurfacePoint:
        """Point, outward normal, tangents and principal curvatures at ``(u, s)``.

        Parameters
        ----------
        u : (m,) float
            Stations in m.
        s : (m,) float
            Profile parameters (chord length of the profile, ``profile.s_of_y(y)``).
        curvatures : bool
            Compute curvatures and directions (else they are zeros of the shape).

        Returns
        -------
        SurfacePoint
            Arrays with the broadcast shape of ``u`` and ``s`` in front.
        """
        uu, ss, shape = self._pairs(u, s)
        f = self._forms(uu, ss, 2 if curvatures else 1)
        point, Su, Ss = f[:3]
        cr = self.sign * np.cross(Su, Ss)
        area = np.linalg.norm(cr, axis=1)
        if np.any(area == 0.0):
            raise GeometryError("degenerate surface point (S_u parallel to S_s)")
        n = cr / area[:, None]
        m = uu.size
        kap = np.zeros((m, 2))
        dirs = np.zeros((m, 2, 3))
        if curvatures:
            Suu, Sus, Sss, r1 = f[3:]
            kap, dirs = _principal(Su, Ss, Suu, Sus, Sss, n, r1)
        out = SurfacePoint(point=point, normal=n, s_u=Su, s_s=Ss, curvatures=kap,
                           directions=dirs)
        return SurfacePoint(*(getattr(out, f).reshape(shape + getattr(out, f).shape[1:])
                              for f in ("point", "normal", "s_u", "s_s", "curvatures",
                                        "directions")))

    def evaluate_y(self, u: ArrayLike, y: ArrayLike, curvatures: bool = True) -> SurfacePoint:
        """:meth:`evaluate` at profile lateral coordinates ``y`` (m, field side positive,
        inside ``profile.graph_range``)."""
        return self.evaluate(u, self.profile.s_of_y(y), curvatures)

    # -------------------------------------------------------------- inverse
    def _seeds(self) -> tuple:
        """Centreline samples and profile samples (with KD-trees) for :meth:`locate`."""
        if not self._locate_cache:
            lo, hi = self.rail.station_range
            bp = np.asarray(self.rail.breakpoints, dtype=np.float64)
            parts = [np.linspace(a, b, max(2, int(np.ceil((b - a) / SURFACE_TOL.seed_step)) + 1))
                     for a, b in zip(bp[:-1], bp[1:]) if b > a]
            ug = np.unique(np.clip(np.concatenate(parts), lo, hi))
            rg = self.rail.sweep(ug, 0).position.reshape(-1, 3)
            sg = np.linspace(0.0, self.profile.length, SURFACE_TOL.seed_profile)
            pg = self.profile.evaluate(sg) * np.array([self.sign, 1.0])
            self._locate_cache.update(u=ug, tree_u=cKDTree(rg), s=sg, tree_s=cKDTree(pg))
        c = self._locate_cache
        return c["u"], c["tree_u"], c["s"], c["tree_s"]

    def _newton(self, p: NDArray, u: NDArray, s: NDArray, k: NDArray, bp: NDArray,
                scale: float, switch: bool) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Closest-point Newton iteration of :meth:`locate` inside the sweep's smooth pieces.

        Each point iterates inside its piece ``[bp[k], bp[k + 1])`` (the sweep takes the right
        limit at a breakpoint, so an interior right end is kept ``SURFACE_TOL.piece_end``
        inside); with ``switch`` a point whose iterate stops at a piece end moving outwards
        continues in the neighbouring piece, unless it came from there (its closest point is
        on the crease between the two).  Returns ``u, s, k`` and a convergence mask;
        non-converged points raise with ``switch``.
        """
        tol = SURFACE_TOL
        L = self.profile.length
        npc = bp.size - 1
        m = p.shape[0]
        prev = np.full(m, -1)
        done = np.zeros(m, dtype=bool)
        for _ in range(tol.newton_iterations):
            act = np.flatnonzero(~done)
            if act.size == 0:
                break
            ua, sa, pa, ka = u[act], s[act], p[act], k[act]
            S, Su, Ss, Suu, Sus, Sss, _r1 = self._forms(ua, sa, 2)
            d = S - pa
            g0, g1 = _dot(Su, d), _dot(Ss, d)
            E, F, G = _dot(Su, Su), _dot(Su, Ss), _dot(Ss, Ss)
            h11, h12, h22 = E + _dot(Suu, d), F + _dot(Sus, d), G + _dot(Sss, d)
            det = h11 * h22 - h12 * h12
            gn = (det <= 1e-3 * (E * G - F * F)) | (h11 <= 0) | (h22 <= 0)
            h11, h12, h22 = np.where(gn, E, h11), np.where(gn, F, h12), np.where(gn, G, h22)
            det = h11 * h22 - h12 * h12
            du = -(h22 * g0 - h12 * g1) / det
            ds = -(h11 * g1 - h12 * g0) / det
            a_k, b_k = bp[ka], bp[ka + 1]
            b_k = np.where(ka < npc - 1, b_k - tol.piece_end * np.maximum(1.0, np.abs(b_k)), b_k)
            un = np.clip(ua + du, a_k, b_k)
            sn = np.clip(sa + ds, 0.0, L)
            moved = np.abs(un - ua) * np.sqrt(E) + np.abs(sn - sa) * np.sqrt(G)
            conv = moved <= tol.newton_step * scale
            step = np.zeros(act.size, dtype=np.int64)
            if switch:
                step[conv & (un <= a_k) & (du < 0) & (ka > 0)] = -1
                step[conv & (un >= b_k) & (du > 0) & (ka < npc - 1)] = 1
                step[(step != 0) & (ka + step == prev[act])] = 0
                prev[act] = np.where(step != 0, ka, prev[act])
            k[act] = ka + step
            u[act], s[act] = un, sn
            done[act] = conv & (step == 0)
        else:
            act = np.flatnonzero(~done)
            if act.size and switch:
                raise GeometryError(f"locate did not converge for point {int(act[0])} "
                                    f"{p[act[0]].tolist()} after {tol.newton_iterations} "
                                    "Newton iterations")
        return u, s, k, done

    def locate(self, points: ArrayLike, max_distance: float | None = None
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        r"""Surface parameters ``(u, s)`` of the closest surface point to each point (*contract*).

        The inverse of :meth:`point` for points on the surface, the orthogonal projection for
        points near it.

        Parameters
        ----------
        points : (m, 3) float or (3,) float
            Points in m.
        max_distance : float, optional
            Largest accepted distance (m) of a point from the surface.

        Returns
        -------
        u : (m,) float
            Stations in m (shape of the leading axes of ``points``).
        s : (m,) float
            Profile parameters.

        Raises
        ------
        GeometryError
            A point whose closest point lies beyond the station range or the profile's ends
            (off the surface), farther than ``max_distance``, non-finite points, or no
            convergence.

        Notes
        -----
        Seeds: the station of the nearest centreline sample (spacing
        ``SURFACE_TOL.seed_step``), refined by projecting on the rail's tangent, and the
        nearest profile sample to the point's ``(y, z)`` in that station's profile frame.
        Then Newton's method on the closest-point conditions
        :math:`S_u\cdot(S - p) = S_s\cdot(S - p) = 0` with the Hessian
        :math:`[[S_u\cdot S_u + S_{uu}\cdot d, S_u\cdot S_s + S_{us}\cdot d],
        [\cdot, S_s\cdot S_s + S_{ss}\cdot d]]`, :math:`d = S - p` (Gauss-Newton where it is
        not positive definite), steps kept inside the parameter box, all points at once
        (Piegl & Tiller, *The NURBS Book*, 2nd ed., §6.1, point inversion).

        Examples
        --------
        >>> from track.alignment import Alignment, Arc
        >>> from track.rails import RailPair
        >>> from track.profiles import RailProfile
        >>> surf = RailSurface(RailPair(Alignment([Arc(30.0, 1 / 300)])).right,
        ...                    RailProfile.uic60())
        >>> u, s = surf.locate(surf.point([3.0, 17.5], [0.01, 0.05]))
        >>> u.round(12).tolist(), s.round(12).tolist()
        ([3.0, 17.5], [0.01, 0.05])
        """
        try:
            p = np.array(points, dtype=np.float64)
        except (TypeError, ValueError):
            raise GeometryError(f"points {points!r:.80}: expected an (m, 3) array of floats"
                                ) from None
        if p.ndim == 0 or p.shape[-1] != 3:
            raise GeometryError(f"points must have shape (m, 3), got {p.shape}")
        shape = p.shape[:-1]
        p = p.reshape(-1, 3)
        if not np.all(np.isfinite(p)):
            bad = int(np.argwhere(~np.isfinite(p))[0, 0])
            raise GeometryError(f"point {bad} is not finite: {p[bad].tolist()}")
        if max_distance is not None:
            max_distance = float(max_distance)
            if not max_distance > 0.0:
                raise GeometryError(f"max_distance {max_distance}: expected a positive length")
        m = p.shape[0]
        lo, hi = self.rail.station_range
        L = self.profile.length
        tol = SURFACE_TOL
        ug, tree_u, sg, tree_s = self._seeds()
        u = ug[tree_u.query(p)[1]] if m else np.zeros(0)
        for _ in range(tol.seed_projections):  # project on the rail curve
            smp = self.rail.sweep(u, 1)
            r1 = smp.position_u
            u = np.clip(u + _dot(p - smp.position, r1) / _dot(r1, r1), lo, hi)
        smp = self.rail.sweep(u, 0)
        d = p - smp.position
        yz = np.stack([_dot(d, smp.frame[:, :, 1]), _dot(d, smp.frame[:, :, 2])], axis=1)
        s = sg[tree_s.query(yz)[1]] if m else np.zeros(0)

        scale = max(1.0, float(np.abs(p).max()) if m else 1.0)
        bp = np.asarray(self.rail.breakpoints, dtype=np.float64)
        k = np.clip(np.searchsorted(bp, u, side="right") - 1, 0, bp.size - 2)
        u, s, k, _ = self._newton(p, u, s, k, bp, scale, switch=True)
        # at a kink the sweep folds: the pieces on both sides overlap by |z| times the kink
        # angle, so a point there may lie on either; keep the closer of the two solutions
        kinks = bp[1:-1][np.asarray(self.rail.breakpoint_continuity)[1:-1] <= 0]
        if kinks.size and m:
            near = np.abs(u[:, None] - kinks[None, :]).min(axis=1) <= tol.kink_band
            i = np.flatnonzero(near)
            if i.size:
                kj = kinks[np.abs(u[i, None] - kinks[None, :]).argmin(axis=1)]
                k2 = np.where(u[i] < kj, k[i] + 1, k[i] - 1)
                k2 = np.clip(k2, 0, bp.size - 2)
                u2 = np.clip(u[i], bp[k2], bp[k2 + 1])
                u2, s2, k2, ok = self._newton(p[i], u2, s[i].copy(), k2, bp, scale,
                                              switch=False)
                d1 = np.linalg.norm(self._forms(u[i], s[i], 0)[0] - p[i], axis=1)
                d2 = np.linalg.norm(self._forms(u2, s2, 0)[0] - p[i], axis=1)
                better = ok & (d2 < d1)
                u[i[better]], s[i[better]] = u2[better], s2[better]
        if m == 0:
            return u.reshape(shape), s.reshape(shape)
        S, Su, Ss = self._forms(u, s, 1)
        d = S - p
        dist = np.linalg.norm(d, axis=1)
        # at an end of the parameter box the closest-point condition fails: off the surface
        gu = np.abs(_dot(Su, d)) / np.linalg.norm(Su, axis=1)
        gs = np.abs(_dot(Ss, d)) / np.linalg.norm(Ss, axis=1)
        lim = tol.off_surface * scale
        off_u = (gu > lim) & ((u <= lo) | (u >= hi))
        off_s = (gs > lim) & ((s <= 0.0) | (s >= L))
        if np.any(off_u | off_s):
            i = int(np.flatnonzero(off_u | off_s)[0])
            where = (f"station {float(u[i])} m at the end of the range [{lo}, {hi}] m"
                     if off_u[i] else f"profile end s = {float(s[i])} m of [0, {L}] m")
            raise GeometryError(
                f"point {i} {p[i].tolist()} is off the {self.rail.side} rail surface: its "
                f"closest surface point lies beyond the {where} ({float(max(gu[i], gs[i]))} m "
                "tangential offset)")
        if max_distance is not None and np.any(dist > max_distance):
            i = int(np.argmax(dist > max_distance))
            raise GeometryError(f"point {i} {p[i].tolist()} is {float(dist[i])} m from the "
                                f"surface, more than max_distance {max_distance} m")
        return u.reshape(shape), s.reshape(shape)

    # -------------------------------------------------------------- representations
    def to_bspline(self, element_length: float = 5.0) -> BSplineSurface:
        """A cubic tensor-product B-spline surface of the rail surface.

        Parameters
        ----------
        element_length : float
            Node spacing along the rail (station, m); every breakpoint of the sweep
            (:attr:`RailSweep.breakpoints`: design joints of an exact rail, nodes of a mesh)
            is a node.

        Returns
        -------
        ancf.BSplineSurface
            First parameter the station ``u``, second the profile parameter ``s``.  Exact
            across the profile (the profile spline's own basis and control points
            :math:`(Y_j, z_j)`: :math:`S = \\sum_j B_j(s)\\,[r + Y_j j_p + z_j k_p]`).  Along
            the rail the curves :math:`r`, :math:`j_p`, :math:`k_p` are interpolated by
            :func:`ancf.interpolate` (nodal values and exact station derivatives, ``c2=True``)
            and converted by :func:`ancf.to_bspline`, with the continuity the surface has:
            C2 between breakpoints, C1 where the sweep is C2 (its frame, which follows the
            tangent, is then C1), C0 where it is C1 or less (a double, triple knot).  At a
            kink the exact surface steps by :math:`|z|` times the kink angle; the B-spline
            takes the midpoint of the step there, and its C2 chains end one node before and
            after (double knots), so the step stays in the two elements next to the kink.
            Error ~ h^4 elsewhere.
        """
        try:
            h = float(element_length)
        except (TypeError, ValueError):
            raise GeometryError(f"element_length {element_length!r}: expected a positive "
                                "length in m") from None
        if not np.isfinite(h) or h <= 0.0:
            raise GeometryError(f"element_length {h}: expected a positive length in m")
        bp = np.asarray(self.rail.breakpoints, dtype=np.float64)
        cont = np.asarray(self.rail.breakpoint_continuity, dtype=np.int64)
        nodes: list[NDArray] = [bp[:1]]
        joint_at: list[float] = []
        c1_at: list[float] = []
        for i in range(1, bp.size):
            a, b = bp[i - 1], bp[i]
            n = max(1, int(np.ceil((b - a) / h - 1e-9)))
            nodes.append(np.linspace(a, b, n + 1)[1:])
            if i < bp.size - 1:
                if cont[i] <= 1:  # the frame jumps in its slope (or value): a C0 joint
                    nodes.append(bp[i : i + 1])
                    joint_at.append(float(b))
                else:
                    c1_at.append(float(b))
        x = np.concatenate(nodes)
        smp = self.rail.sweep(x, 1)
        curves = [[smp.position.copy(), smp.position_u.copy()],
                  [smp.frame[:, :, 1].copy(), smp.frame_u[:, :, 1].copy()],
                  [smp.frame[:, :, 2].copy(), smp.frame_u[:, :, 2].copy()]]
        rep = np.flatnonzero(np.diff(x) == 0.0)
        if rep.size:
            # left limits at joints (the sweep is evaluated from the right): quadratic
            # extrapolation 3 f(x-d) - 3 f(x-2d) + f(x-3d) from inside the element before
            dl = np.minimum(SURFACE_TOL.one_sided_step, 0.01 * (x[rep] - x[rep - 1]))
            lim = [self.rail.sweep(x[rep] - k * dl, 1) for k in (1, 2, 3)]

            def left(get):
                return 3.0 * get(lim[0]) - 3.0 * get(lim[1]) + get(lim[2])

            getters = [(lambda q: q.position, lambda q: q.position_u),
                       (lambda q: q.frame[:, :, 1], lambda q: q.frame_u[:, :, 1]),
                       (lambda q: q.frame[:, :, 2], lambda q: q.frame_u[:, :, 2])]
            step = np.zeros(rep.size)
            for (val, der), (gv, gd) in zip(curves, getters):
                lv = left(gv)
                step = np.maximum(step, np.linalg.norm(lv - val[rep + 1], axis=1))
                val[rep] = val[rep + 1] = 0.5 * (lv + val[rep + 1])  # the midpoint of a step
                der[rep] = left(gd)
            # where the sweep steps (a kink of the frame), the nodal values at the joint
            # miss both sides: end the C2 chains one node away so the miss stays in the two
            # elements next to the joint
            jumped = rep[step > SURFACE_TOL.frame_step]
            for i in np.concatenate([jumped - 1, jumped + 2]).tolist():
                if 0 < i < x.size - 1 and x[i - 1] < x[i] < x[i + 1]:
                    c1_at.append(float(x[i]))
        c1 = np.unique(c1_at) if c1_at else None
        splines = [ancf.to_bspline(ancf.interpolate(x, v, d, c2=True, c1_at=c1))
                   for v, d in curves]
        t = splines[0].t
        if any(sp.t.shape != t.shape or np.any(sp.t != t) for sp in splines[1:]):
            raise GeometryError("the rail and frame curves of the surface got different knot "
                                "vectors")
        prof = self.profile._spline
        cy = self.sign * prof.c[:, 0]
        cz = prof.c[:, 1]
        cr, cj, ck = (sp.c for sp in splines)
        control = (cr[:, None, :] + cy[None, :, None] * cj[:, None, :]
                   + cz[None, :, None] * ck[:, None, :])
        return BSplineSurface(knots_u=t, knots_v=prof.t.copy(), degree_u=3,
                              degree_v=prof.k, control=control)

    def to_trimesh(self, u: ArrayLike, s: ArrayLike | None = None, n_profile: int = 60):
        """A ``trimesh.Trimesh`` of the surface on the grid ``u x s``.

        Parameters
        ----------
        u : (mu,) float
            Increasing stations.
        s : (ms,) float, optional
            Increasing profile parameters; default ``n_profile`` values spread evenly over
            the profile.
        n_profile : int

        Returns
        -------
        trimesh.Trimesh
            ``mu * ms`` vertices, ``2 (mu - 1)(ms - 1)`` triangles wound so that face normals
            point out of the rail (away from the rail's interior).
        """
        import trimesh

        uu = np.asarray(u, dtype=np.float64).reshape(-1)
        ss = (np.linspace(0.0, self.profile.length, int(n_profile)) if s is None
              else np.asarray(s, dtype=np.float64).reshape(-1))
        for name, a in (("u", uu), ("s", ss)):
            if a.size < 2 or np.any(np.diff(a) <= 0):
                raise GeometryError(f"{name} must be increasing with at least 2 values")
        U, S = np.meshgrid(uu, ss, indexing="ij")
        V = self.point(U.ravel(), S.ravel())
        mu, ms = uu.size, ss.size
        idx = np.arange(mu * ms).reshape(mu, ms)
        a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        if self.sign > 0:
            faces = np.concatenate([np.c_[a, b, c], np.c_[a, c, d]])
        else:
            faces = np.concatenate([np.c_[a, c, b], np.c_[a, d, c]])
        return trimesh.Trimesh(vertices=V, faces=faces, process=False)


def rail_surfaces(rails: RailPair, profile: RailProfile,
                  right_profile: RailProfile | None = None) -> dict[str, RailSurface]:
    """Surfaces of both rails of a :class:`~track.rails.RailPair`.

    Parameters
    ----------
    rails : RailPair
    profile : RailProfile
        Profile of the left rail, and of the right rail unless ``right_profile`` is given
        (``y`` to the field side on both, so one profile serves both rails).
    right_profile : RailProfile, optional

    Returns
    -------
    dict
        ``{"left": RailSurface, "right": RailSurface}``.
    """
    if not isinstance(rails, RailPair):
        raise GeometryError(f"rails must be a RailPair, got {type(rails).__name__}")
    return {"left": RailSurface(rails.left, profile),
            "right": RailSurface(rails.right, profile if right_profile is None
                                 else right_profile)}


def ancf_surface_errors(rail: RailCurve, profile: RailProfile, element_lengths: ArrayLike,
                        order: int = 3, c2: bool = True, n_samples: int = 2000,
                        seed: int = 0) -> dict[str, NDArray[np.float64] | dict[str, float]]:
    """How the surface swept along the rail's ANCF mesh converges to the exact surface.

    Parameters
    ----------
    rail : RailCurve
        The exact rail; its meshes are ``rail.to_ancf(h, order, c2)`` (arc-length parameter).
    profile : RailProfile
    element_lengths : (n,) float
        Target element lengths in m.
    order, c2
        As :meth:`RailCurve.to_ancf`.
    n_samples : int
        Random ``(u, s)`` pairs, uniform over the stations and the profile parameter.
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    dict
        Arrays over ``element_lengths``: ``"h"`` (longest element, m), ``"position"`` (m),
        ``"normal"`` (norm of the unit-normal difference), ``"curvature_long"`` and
        ``"curvature_trans"`` (principal curvatures, 1/m), each the maximum over the samples
        of the surface swept along the mesh (:class:`~track.rails.AncfRailSweep`) against the
        exact surface at the same ``(u, s)``; ``"order"``: the slopes of ``log(error)``
        against ``log(h)`` (``np.polyfit``), keys as the errors.
    """
    hs = np.asarray(element_lengths, dtype=np.float64).reshape(-1)
    if hs.size == 0 or not np.all(np.isfinite(hs)) or np.any(hs <= 0):
        raise GeometryError(f"element_lengths {hs.tolist()}: expected positive lengths")
    rng = np.random.default_rng(seed)
    lo, hi = rail.station_range
    u = rng.uniform(lo, hi, int(n_samples))
    s = rng.uniform(0.0, profile.length, int(n_samples))
    exact = RailSurface(rail, profile).evaluate(u, s)
    keys = ("position", "normal", "curvature_long", "curvature_trans")
    rows = []
    h_max = []
    for h in hs:
        sweep = AncfRailSweep.from_rail(rail, float(h), order=order, c2=c2)
        h_max.append(float(sweep.mesh.element_lengths.max()))
        ev = RailSurface(sweep, profile).evaluate(u, s)
        dk = np.abs(ev.curvatures - exact.curvatures).max(axis=0)
        rows.append([np.linalg.norm(ev.point - exact.point, axis=1).max(),
                     np.linalg.norm(ev.normal - exact.normal, axis=1).max(), dk[0], dk[1]])
    err = np.array(rows)
    out: dict = {"h": np.array(h_max)}
    out.update({k: err[:, i] for i, k in enumerate(keys)})
    out["order"] = {k: (float(np.polyfit(np.log(out["h"]), np.log(err[:, i]), 1)[0])
                        if hs.size >= 2 and np.all(err[:, i] > 0) else float("nan"))
                    for i, k in enumerate(keys)}
    return out


def _principal(Su, Ss, Suu, Sus, Sss, n, r1):
    """Principal curvatures (convex positive) and directions from the fundamental forms."""
    E, F, G = _dot(Su, Su), _dot(Su, Ss), _dot(Ss, Ss)
    L, M, N = _dot(Suu, n), _dot(Sus, n), _dot(Sss, n)
    det_i = E * G - F * F
    H = (E * N + G * L - 2 * F * M) / (2 * det_i)  # mean curvature (w.r.t. n)
    K = (L * N - M * M) / det_i
    disc = np.sqrt(np.maximum(H * H - K, 0.0))
    k_pair = np.stack([H + disc, H - disc], axis=1)
    # direction (a, b) in the (S_u, S_s) basis: (L - k E) a + (M - k F) b = 0, or the
    # second row when the first vanishes
    dirs = np.empty(k_pair.shape + (3,))
    for i in range(2):
        k = k_pair[:, i]
        r1a, r1b = L - k * E, M - k * F
        r2a, r2b = M - k * F, N - k * G
        use1 = np.abs(r1a) + np.abs(r1b) >= np.abs(r2a) + np.abs(r2b)
        a = np.where(use1, -r1b, -r2b)
        b = np.where(use1, r1a, r2a)
        umb = (np.abs(a) + np.abs(b)) == 0.0  # umbilic: any direction, take S_u (and S_s)
        a = np.where(umb, 1.0 if i == 0 else 0.0, a)
        b = np.where(umb, 0.0 if i == 0 else 1.0, b)
        d = a[:, None] * Su + b[:, None] * Ss
        dirs[:, i] = d / np.linalg.norm(d, axis=1)[:, None]
    # order: index 0 the direction closer to the rail tangent
    T = r1 / np.linalg.norm(r1, axis=1)[:, None]
    swap = np.abs(_dot(dirs[:, 1], T)) > np.abs(_dot(dirs[:, 0], T))
    k_pair[swap] = k_pair[swap][:, ::-1]
    dirs[swap] = dirs[swap][:, ::-1]
    return 0.0 - k_pair, dirs
