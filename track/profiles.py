"""Rail profiles: readers, the 60E1 (UIC60) profile, inclination, smooth evaluation.

A rail profile is a plane curve ``(y, z)`` in metres in the rail **profile frame**:
``y`` positive towards the field side, ``z`` up, origin at the top of the head centre *before*
inclination.  Points are stored ordered from the gauge side (small ``y``) to the field side, so
that the outward normal ``(-z', y') / |(y', z')|`` points out of the rail (up on the crown).

Evaluation goes through a parametric C2 spline ``(y(s), z(s))`` in the chord-length parameter
``s`` of the points (metres; close to, but not exactly, arc length), interpolating by default or
smoothing (:func:`scipy.interpolate.make_smoothing_spline`) for measured profiles.  The gauge face
of a rail is nearly vertical, so ``z(y)`` is ill-conditioned there: use the parametric form for
surfaces and :meth:`RailProfile.z` only where the profile is a graph.

Sign conventions
----------------
* Inclination ``1:n`` rotates the profile by ``alpha = atan(1/n)`` about the pivot (default the
  origin, the top of the head centre), head leaning towards the track centre (gauge side,
  ``-y``): a counter-clockwise rotation in the ``(y, z)`` plane,
  ``(y, z) -> (y cos a - z sin a, y sin a + z cos a)``.  The crown's highest point then moves
  towards the field side by about ``R_crown * alpha`` (7.5 mm for R300 at 1:40).
* Curvature is positive where the profile is convex (the crown, R300: +3.33 1/m).
* :meth:`RailProfile.mirrored` negates ``y`` (a left-hand description of a right-hand rail, or a
  profile given with ``y`` to the gauge side).

Sources: the 60E1 points are the Manchester Contact Benchmark file ``MBench_UIC60_v3.prr``
(eve70a/CONTACT, see ``track/data/README.md``); SIMPACK ``.prr`` keys as documented in that file's
header; head radii R300 - R80 - R13 of EN 13674-1 (inclinations
atan(1/20) = 2.8624 deg, atan(1/40) = 1.4321 deg).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import BSpline, make_interp_spline, make_smoothing_spline
from scipy.optimize import minimize_scalar

from track.errors import GeometryError, ProfileFormatError, UnitError

__all__ = [
    "PlaneProfile",
    "RailProfile",
    "ProfileTolerances",
    "PROFILE_TOL",
    "inclination_angle",
    "read_prr",
    "read_columns",
]

PathLike = str | os.PathLike

#: length units accepted by the readers, metres per unit
_LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "in": 0.0254, "inch": 0.0254}


def _real_array(x: ArrayLike, what: str) -> NDArray[np.float64]:
    """Finite real array of the shape of ``x``, else :class:`GeometryError` naming the value."""
    from track.alignment import station_array
    from track.errors import StationError

    try:
        flat, shape = station_array(x, what)
    except StationError as exc:
        raise GeometryError(str(exc)) from None
    return flat.reshape(shape)


@dataclass(frozen=True)

class ProfileTolerances:
    """Named tolerances of :mod:`track.profiles`."""

    #: Newton iteration for ``s(y)``: absolute tolerance on ``y`` in m
    s_of_y_abs: float = 1e-12
    #: maximum Newton iterations for ``s(y)``
    s_of_y_iterations: int = 60
    #: minimum number of points of a profile
    min_points: int = 4
    #: half-width of the symmetry window used to find the head centre of the 60E1 file, m
    symmetry_half_width: float = 0.025


PROFILE_TOL = ProfileTolerances()


def inclination_angle(inclination: float | str | None) -> float:
    """Rail inclination as an angle in rad.

    Parameters
    ----------
    inclination : float, str or None
        ``"1:40"``, ``"1/20"`` (ratios), a float taken as the ratio ``tan(alpha)`` (0.025 for
        1:40), or ``None`` / 0 for an upright rail.

    Returns
    -------
    alpha : float
        ``atan(ratio)``; 1:20 -> 0.049958 rad (2.8624 deg), 1:40 -> 0.024995 rad (1.4321 deg)
        (``atan(1/20)``, ``atan(1/40)``).
    """
    if inclination is None:
        return 0.0
    if isinstance(inclination, str):
        m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*[:/]\s*([0-9.eE+-]+)\s*", inclination)
        if m is None:
            raise GeometryError(f"inclination {inclination!r}: expected '1:n', '1/n' or a ratio")
        num, den = float(m.group(1)), float(m.group(2))
        if not (np.isfinite(num) and np.isfinite(den)) or den <= 0.0:
            raise GeometryError(f"inclination {inclination!r}: denominator must be > 0")
        ratio = num / den
    else:
        ratio = float(inclination)
    if not np.isfinite(ratio) or abs(ratio) > 1.0:
        raise GeometryError(f"inclination ratio {ratio!r}: expected a finite |ratio| <= 1")
    return float(np.arctan(ratio))


def _rotation(alpha: float) -> NDArray[np.float64]:
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[c, -s], [s, c]])


class PlaneProfile:
    """A plane profile curve ``(y, z)`` with a smooth parametric evaluation (rail or wheel).

    The common machinery of :class:`RailProfile` and of the wheel profiles of
    :mod:`contact.wheels`: validation, a C2 spline in chord length (interpolating or
    smoothing), outward normal, convex-positive curvature, the ``y <-> s`` map and the graph
    ``z(y)``.  Which side of the curve holds the material is a class attribute: below the
    curve for a rail (:attr:`material_below` ``= True``, outward normal up on the crown), above
    it for a wheel (outward normal towards the rail).

    Parameters
    ----------
    points : (n, 2) float
        ``(y, z)`` in m, ``y`` to the field side, ``z`` up.  Ordered either way (stored from
        small to large ``y``); exact consecutive duplicates are dropped.
    name : str
        Label.
    smoothing : float or None
        ``None`` interpolates the points with a C2 cubic spline in chord length; a float is the
        ``lam`` of :func:`scipy.interpolate.make_smoothing_spline` (chord length in m) for
        measured, noisy profiles.

    Notes
    -----
    With ``P(s) = (y(s), z(s))`` the spline in chord length ``s`` and ``m = +1`` when the
    material lies below the curve (``-1`` above), the outward unit normal and the
    convex-positive curvature are

    .. math:: n = m\\,\\frac{(-z', y')}{|P'|},\\qquad
              \\kappa = -m\\,\\frac{y' z'' - z' y''}{|P'|^3}.
    """

    #: the material lies below the curve (rail); ``False`` for a wheel
    material_below: bool = True

    def __init__(self, points: ArrayLike, name: str = "", smoothing: float | None = None):
        pts = np.array(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise GeometryError(f"profile points must have shape (n, 2), got {pts.shape}")
        if not np.all(np.isfinite(pts)):
            bad = int(np.argwhere(~np.isfinite(pts))[0, 0])
            raise GeometryError(f"profile point {bad} is not finite: {pts[bad]}")
        keep = np.r_[True, np.any(np.diff(pts, axis=0) != 0.0, axis=1)]
        pts = pts[keep]
        if len(pts) < PROFILE_TOL.min_points:
            raise GeometryError(
                f"a profile needs at least {PROFILE_TOL.min_points} distinct points, got {len(pts)}"
            )
        if pts[0, 0] > pts[-1, 0]:
            pts = pts[::-1].copy()
        if smoothing is not None and (not np.isfinite(smoothing) or smoothing < 0.0):
            raise GeometryError(f"smoothing {smoothing!r}: expected None or a finite value >= 0")
        self._points = pts
        self._points.setflags(write=False)
        self.name = str(name)
        self.smoothing = smoothing
        s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
        self._s = s
        if smoothing is None:
            self._spline: BSpline = make_interp_spline(s, pts, k=3, bc_type="natural")
        else:
            self._spline = make_smoothing_spline(s, pts, lam=smoothing)
        self._d1 = self._spline.derivative(1)
        self._d2 = self._spline.derivative(2)
        self._d3 = self._spline.derivative(3)

    # ------------------------------------------------------------------ basic data
    @property
    def points(self) -> NDArray[np.float64]:
        """(n, 2) float: the profile points ``(y, z)`` in m, from gauge to field side."""
        return self._points

    @property
    def length(self) -> float:
        """float: end of the chord-length parameter range ``[0, length]`` in m."""
        return float(self._s[-1])

    @property
    def s_nodes(self) -> NDArray[np.float64]:
        """(n,) float: chord-length parameter of each point."""
        return self._s

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(name={self.name!r}, n={len(self._points)}, "
            f"y=[{self._points[:, 0].min():.6f}, {self._points[:, 0].max():.6f}] m)"
        )

    # ------------------------------------------------------------------ evaluation
    def _check_s(self, s: ArrayLike) -> NDArray[np.float64]:
        s = _real_array(s, "profile parameter s")
        eps = 1e-12 * max(self.length, 1.0)
        if np.any(s < -eps) or np.any(s > self.length + eps):
            bad = s[(s < -eps) | (s > self.length + eps)].ravel()[0]
            raise GeometryError(f"profile parameter s={bad!r} outside [0, {self.length!r}]")
        return np.clip(s, 0.0, self.length)

    def evaluate(self, s: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Profile point or its ``der``-th derivative with respect to ``s``.

        Parameters
        ----------
        s : (m,) float or float
            Chord-length parameter in ``[0, length]``.
        der : int
            0..3.

        Returns
        -------
        (m, 2) float
            ``(y, z)`` or derivatives ``d^der (y, z) / ds^der``.
        """
        if der not in (0, 1, 2, 3):
            raise GeometryError(f"derivative order {der!r}: expected 0, 1, 2 or 3")
        s = self._check_s(s)
        spl = (self._spline, self._d1, self._d2, self._d3)[der]
        return spl(s)

    @property
    def _side(self) -> float:
        return 1.0 if self.material_below else -1.0

    def normal(self, s: ArrayLike) -> NDArray[np.float64]:
        """Outward unit normal ``m (-z', y') / |P'|`` at ``s``, shape ``(m, 2)`` (up on a
        rail's crown, down on a wheel's tread)."""
        d1 = self.evaluate(s, 1)
        n = self._side * np.stack([-d1[..., 1], d1[..., 0]], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def curvature(self, s: ArrayLike) -> NDArray[np.float64]:
        """Curvature at ``s``, positive where convex (a rail's crown, a wheel's flange tip),
        shape ``(m,)``, 1/m."""
        d1 = self.evaluate(s, 1)
        d2 = self.evaluate(s, 2)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        return -self._side * cross / np.linalg.norm(d1, axis=-1) ** 3

    def _graph_anchor(self) -> int:
        """Index of the point whose monotone run of ``y`` is the graph: the highest point."""
        return int(np.argmax(self._points[:, 1]))

    def _graph_run(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The strictly increasing run of point ``y`` containing :meth:`_graph_anchor`."""
        y = self._points[:, 0]
        top = self._graph_anchor()
        inc = np.diff(y) > 0.0
        lo = top
        while lo > 0 and inc[lo - 1]:
            lo -= 1
        hi = top
        while hi < len(y) - 1 and inc[hi]:
            hi += 1
        return y[lo : hi + 1], self._s[lo : hi + 1]

    @property
    def graph_range(self) -> tuple[float, float]:
        """(float, float): the ``y`` interval in m over which the profile is a graph ``z(y)``."""
        y_run, _ = self._graph_run()
        return float(y_run[0]), float(y_run[-1])

    def s_of_y(self, y: ArrayLike) -> NDArray[np.float64]:
        """Parameter ``s`` of the profile point with lateral coordinate ``y``.

        Solves ``y(s) = y`` by safeguarded Newton iteration on the monotone run of points that
        contains the highest point (see :attr:`graph_range`).

        Raises
        ------
        GeometryError
            ``y`` outside :attr:`graph_range`, or no convergence.
        """
        y = _real_array(y, "lateral coordinate y")
        y_run, s_run = self._graph_run()
        if np.any(y < y_run[0]) or np.any(y > y_run[-1]):
            bad = y[(y < y_run[0]) | (y > y_run[-1])].ravel()[0]
            raise GeometryError(
                f"y={bad!r} m outside the graph range [{y_run[0]!r}, {y_run[-1]!r}] of the profile"
            )
        k = np.clip(np.searchsorted(y_run, y, side="right") - 1, 0, len(y_run) - 2)
        a, b = s_run[k], s_run[k + 1]
        s = np.interp(y, y_run, s_run)
        for _ in range(PROFILE_TOL.s_of_y_iterations):
            f = self._spline(s)[..., 0] - y
            if np.all(np.abs(f) <= PROFILE_TOL.s_of_y_abs):
                return s
            # keep the bracket [a, b] around the root (y(s) is increasing on the run)
            a = np.where(f < 0.0, s, a)
            b = np.where(f > 0.0, s, b)
            dy = self._d1(s)[..., 0]
            with np.errstate(divide="ignore", invalid="ignore"):
                step = s - f / dy
            bad = ~np.isfinite(step) | (step <= a) | (step >= b)
            s = np.where(bad, 0.5 * (a + b), step)
        f = self._spline(s)[..., 0] - y
        if np.all(np.abs(f) <= 10 * PROFILE_TOL.s_of_y_abs):
            return s
        raise GeometryError(f"s(y) did not converge: residual {np.abs(f).max():.3e} m")

    def z(self, y: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Height ``z(y)`` of the profile as a graph, or its first or second derivative.

        .. math:: z_y = z'/y',\\qquad z_{yy} = (y' z'' - z' y'')/y'^3

        Parameters
        ----------
        y : (m,) float or float
            Lateral coordinates in :attr:`graph_range`.
        der : int
            0, 1 or 2.

        Returns
        -------
        (m,) float
        """
        if der not in (0, 1, 2):
            raise GeometryError(f"derivative order {der!r}: expected 0, 1 or 2")
        s = self.s_of_y(y)
        if der == 0:
            return self._spline(s)[..., 1]
        d1 = self._d1(s)
        if der == 1:
            return d1[..., 1] / d1[..., 0]
        d2 = self._d2(s)
        return (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / d1[..., 0] ** 3

    # ------------------------------------------------------------------ transformations
    def _new(self, points: NDArray[np.float64], name: str | None = None):
        return type(self)(points, name=self.name if name is None else name,
                          smoothing=self.smoothing)

    def mirrored(self):
        """The profile with ``y`` negated (points re-ordered from small to large ``y``)."""
        return self._new(self._points * np.array([-1.0, 1.0]))

    def translated(self, dy: float, dz: float):
        """The profile shifted by ``(dy, dz)`` in m."""
        if not (np.isfinite(dy) and np.isfinite(dz)):
            raise GeometryError(f"shift ({dy!r}, {dz!r}) must be finite")
        return self._new(self._points + np.array([dy, dz]))

    def with_smoothing(self, smoothing: float | None):
        """The same points with another spline (see the ``smoothing`` parameter)."""
        return type(self)(self._points, name=self.name, smoothing=smoothing)


class RailProfile(PlaneProfile):
    """A rail profile in its profile frame, with a smooth parametric evaluation.

    A :class:`PlaneProfile` with the material below the curve, plus rail inclination, the
    head's symmetry axis and the 60E1 profile.

    Parameters
    ----------
    points : (n, 2) float
        ``(y, z)`` in m, ``y`` to the field side, ``z`` up.  Ordered either way (stored from
        small to large ``y``); exact consecutive duplicates are dropped.
    name : str
        Label.
    smoothing : float or None
        ``None`` interpolates the points with a C2 cubic spline in chord length; a float is the
        ``lam`` of :func:`scipy.interpolate.make_smoothing_spline` (chord length in m) for
        measured, noisy profiles.

    Notes
    -----
    With ``P(s) = (y(s), z(s))`` the spline in chord length ``s``, the outward unit normal and
    the convex-positive curvature are

    .. math:: n = \\frac{(-z', y')}{|P'|},\\qquad
              \\kappa = -\\frac{y' z'' - z' y''}{|P'|^3}.

    Examples
    --------
    >>> p = RailProfile.uic60()
    >>> round(float(p.curvature(p.s_of_y(0.0))), 2)  # crown R300
    3.33
    """

    def inclined(self, inclination: float | str | None,
                 pivot: ArrayLike = (0.0, 0.0)) -> RailProfile:
        """The profile rotated by a rail inclination.

        Parameters
        ----------
        inclination : float, str or None
            ``"1:40"``, ``"1:20"``, a ratio (``1/40``); negative undoes an inclination.
            See :func:`inclination_angle`.
        pivot : (2,) float
            Centre of rotation in the profile frame, default the origin (top of the head
            centre), so the origin stays put.

        Returns
        -------
        RailProfile
            Points ``pivot + Rot(alpha) (p - pivot)``, head leaning towards the gauge side
            (``-y``) for a positive inclination.
        """
        alpha = inclination_angle(inclination)
        c = np.asarray(pivot, dtype=np.float64)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise GeometryError(f"pivot must be two finite numbers, got {pivot!r}")
        pts = c + (self._points - c) @ _rotation(alpha).T
        return self._new(pts)

    def symmetry_axis(self, half_width: float = PROFILE_TOL.symmetry_half_width
                      ) -> tuple[float, float]:
        """Lateral position of the best mirror axis of the head and the rms asymmetry.

        Minimises the rms of ``z(y_c + d) - z(y_c - d)`` over ``d`` in ``[0, half_width]``
        (the crown and the rounded corners) with a bounded scalar search.

        Returns
        -------
        y_c : float
            Axis position in m.
        rms : float
            Remaining rms asymmetry in m (0.04 nm for the de-inclined 60E1 file).
        """
        lo, hi = self.graph_range
        d = np.linspace(0.0, half_width, 101)
        top = float(self._points[np.argmax(self._points[:, 1]), 0])
        span = min(top - lo, hi - top) - half_width
        if span <= 0.0:
            raise GeometryError(
                f"symmetry window +-{half_width} m does not fit the graph range [{lo}, {hi}]"
            )

        def asym(yc: float) -> float:
            return float(np.sqrt(np.mean((self.z(yc + d) - self.z(yc - d)) ** 2)))

        res = minimize_scalar(asym, bounds=(top - span, top + span), method="bounded",
                              options={"xatol": 1e-10})
        return float(res.x), float(res.fun)

    def highest_point(self) -> NDArray[np.float64]:
        """(2,) float: the highest point ``(y, z)`` of the profile (m), from the spline."""
        lo, hi = self.graph_range
        i = int(np.argmax(self._points[:, 1]))
        s0 = self._s[max(i - 1, 0)]
        s1 = self._s[min(i + 1, len(self._s) - 1)]
        res = minimize_scalar(lambda s: -float(self._spline(s)[1]), bounds=(s0, s1),
                              method="bounded", options={"xatol": 1e-12})
        return self._spline(res.x)

    def gauge_point(self, depth: float = 0.014) -> NDArray[np.float64]:
        """(2,) float: the gauge-side point ``depth`` m below the highest point (EN 13848-1
        measures the track gauge between these points, 14 mm below the running surface)."""
        depth = float(depth)
        if not np.isfinite(depth) or depth <= 0.0:
            raise GeometryError(f"gauge depth {depth!r}: expected a positive length in m")
        top = self.highest_point()
        z_target = top[1] - depth
        s_top = float(self.s_of_y(top[0]))
        s = np.linspace(0.0, s_top, 4001)
        z = self._spline(s)[:, 1] - z_target
        above = np.flatnonzero((z[:-1] < 0.0) & (z[1:] >= 0.0))
        if above.size == 0:
            raise GeometryError(f"the profile does not reach {depth} m below its top on the "
                                "gauge side")
        k = int(above[-1])
        from scipy.optimize import brentq

        sg = brentq(lambda t: float(self._spline(t)[1]) - z_target, s[k], s[k + 1],
                    xtol=1e-14)
        return self._spline(sg)

    def placed_for_gauge(self, gauge: float = 1.435, rail_head_distance: float = 1.5,
                         depth: float = 0.014) -> RailProfile:
        """The profile translated so that its highest point is at ``z = 0`` and its gauge
        point (:meth:`gauge_point`) at ``y = (gauge - rail_head_distance) / 2``: mounted on a
        rail curve of a :class:`~track.rails.RailPair` with that rail head distance, the two
        rails' gauge points are ``gauge`` apart."""
        g = float(self.gauge_point(depth)[0])
        top = self.highest_point()
        y_target = 0.5 * (float(gauge) - float(rail_head_distance))
        return self.translated(y_target - g, -float(top[1]))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_file(cls, path: PathLike, **kwargs) -> RailProfile:
        """Read a ``.prr`` file (:func:`read_prr`) or a two-column file (:func:`read_columns`)."""
        if Path(path).suffix.lower() in (".prr", ".prw"):
            return read_prr(path, **kwargs)
        return read_columns(path, **kwargs)

    @classmethod
    def uic60(cls, inclination: float | str | None = None, smoothing: float | None = None
              ) -> RailProfile:
        """The 60E1 (UIC60, EN 13674-1) rail profile from the Manchester benchmark file.

        The shipped file ``MBench_UIC60_v3.prr`` is *already inclined 1:40* with its origin at
        the highest point of the inclined profile.  This constructor undoes the file's
        inclination (rotation by ``-atan(1/40)``), places the origin at the top of the head
        centre (the head's mirror axis, found by :meth:`symmetry_axis`; the de-inclined head is
        symmetric to ~4e-8 mm rms), then applies ``inclination`` about that origin.

        Parameters
        ----------
        inclination : float, str or None
            ``None`` (default): upright profile, the profile frame above.  ``"1:40"``
            keeps the file's inclination (same points as the file up to a translation);
            ``"1:20"`` etc. for other track standards.
        smoothing : float or None
            See :class:`RailProfile`.

        Returns
        -------
        RailProfile
        """
        ref = resources.files("track").joinpath("data", "MBench_UIC60_v3.prr")
        with resources.as_file(ref) as path:
            raw = read_prr(path, smoothing=smoothing)
        upright = raw.inclined(-1.0 / 40.0)
        yc, _ = upright.symmetry_axis()
        zc = float(upright.z(yc))
        prof = upright.translated(-yc, -zc)
        prof.name = "60E1 (UIC60), MBench_UIC60_v3"
        if inclination_angle(inclination) != 0.0:
            prof = prof.inclined(inclination)
            prof.name += f", inclined {inclination}"
        return prof

    @classmethod
    def rail_60e1(cls, inclination: float | str | None = None,
                  smoothing: float | None = None) -> RailProfile:
        """Alias of :meth:`uic60`."""
        return cls.uic60(inclination=inclination, smoothing=smoothing)


# ---------------------------------------------------------------------- readers
def _profile_class(cls: type | None) -> type:
    if cls is None:
        return RailProfile
    if not (isinstance(cls, type) and issubclass(cls, PlaneProfile)):
        raise GeometryError(f"profile_class {cls!r}: expected a PlaneProfile subclass")
    return cls


def _fail(path: PathLike, lineno: int, line: str, why: str) -> ProfileFormatError:
    return ProfileFormatError(f"{Path(path).name}, line {lineno}: {why}: {line.strip()!r}")


def _read_lines(path: PathLike) -> list[str]:
    try:
        with open(path, encoding="utf-8", errors="strict") as fh:
            return fh.read().splitlines()
    except UnicodeDecodeError as exc:
        raise ProfileFormatError(f"{Path(path).name}: not a text file ({exc})") from exc
    except OSError as exc:
        raise ProfileFormatError(f"{path}: cannot read ({exc})") from exc


def _parse_row(path: PathLike, lineno: int, line: str, ncols: tuple[int, ...]) -> list[float]:
    fields = [f for f in re.split(r"[\s,;]+", line.strip()) if f]
    if len(fields) not in ncols:
        raise _fail(path, lineno, line, f"expected {' or '.join(map(str, ncols))} numbers")
    try:
        vals = [float(f) for f in fields]
    except ValueError:
        raise _fail(path, lineno, line, "not a number") from None
    if not all(np.isfinite(vals)):
        raise _fail(path, lineno, line, "NaN or inf")
    return vals


def read_prr(path: PathLike, smoothing: float | None = None,
             profile_class: type[PlaneProfile] | None = None) -> RailProfile:
    """Read a SIMPACK rail profile (``.prr``) or wheel profile (``.prw``).

    Parsed keys (inside ``spline.begin ... spline.end``): ``units.len.f`` (file length units
    per metre: 1000 for mm, the default when absent), ``shift.y``, ``shift.z`` (in file
    units), ``bound.y.min/max`` and ``bound.z.min/max`` (clip, active when min < max),
    ``mirror.y``, ``mirror.z``, ``inversion`` (order only), and the points between
    ``point.begin`` and ``point.end`` (``y z`` or ``y z weight``; weights are ignored).
    Comments start with ``!``, ``%`` or ``#``.

    The file's ``z`` is taken positive **downwards** (SIMPACK profile convention, the
    Manchester 60E1 file) and returned up-positive; the file's ``y`` is taken to the field
    side (checked on the 60E1 file: undoing its 1:40 inclination in that sense makes the head
    symmetric).  A nonzero ``rotate`` key is refused (its sign convention is not documented in
    the sources at hand; use :meth:`RailProfile.inclined`).

    The optional ``profile_class`` (a :class:`PlaneProfile` subclass, default
    :class:`RailProfile`) is the type returned, e.g. a wheel profile class of
    :mod:`contact.wheels`; a SIMPACK ``.prw`` wheel file uses the same axes (``z`` down, so the
    flange hangs below the taping line in the returned up-positive ``z``).

    Raises
    ------
    ProfileFormatError
        Malformed line (the message names the line number), missing point block, unknown
        key value, too few points.
    """
    profile_class = _profile_class(profile_class)
    lines = _read_lines(path)
    keys: dict[str, tuple[float, int, str]] = {}
    pts: list[list[float]] = []
    in_points = False
    seen_begin = seen_end = False
    for lineno, raw in enumerate(lines, start=1):
        line = re.split(r"[!%#]", raw, maxsplit=1)[0].strip()
        if not line:
            continue
        low = line.lower()
        if low == "point.begin":
            if seen_begin:
                raise _fail(path, lineno, raw, "second point.begin")
            in_points, seen_begin = True, True
            continue
        if low == "point.end":
            if not in_points:
                raise _fail(path, lineno, raw, "point.end without point.begin")
            in_points, seen_end = False, True
            continue
        if in_points and low.endswith((".begin", ".end")):
            raise _fail(path, lineno, raw, "point block not closed by point.end before")
        if in_points:
            pts.append(_parse_row(path, lineno, raw.split("!")[0], (2, 3))[:2])
            continue
        if low.endswith((".begin", ".end")):
            continue
        if "=" in line:
            key, val = (p.strip() for p in line.split("=", 1))
            if val.startswith(("'", '"')):
                continue  # strings: file names, comments, unit names
            try:
                keys[key.lower()] = (float(val), lineno, raw)
            except ValueError:
                raise _fail(path, lineno, raw, f"value of {key!r} is not a number") from None
            continue
        raise _fail(path, lineno, raw, "neither a key = value line nor a block marker")
    if not seen_begin:
        raise ProfileFormatError(f"{Path(path).name}: no point.begin ... point.end block")
    if not seen_end:
        raise ProfileFormatError(f"{Path(path).name}: point block not closed by point.end")
    if len(pts) < PROFILE_TOL.min_points:
        raise ProfileFormatError(
            f"{Path(path).name}: {len(pts)} points, at least {PROFILE_TOL.min_points} needed"
        )

    def key(name: str, default: float) -> float:
        return keys[name][0] if name in keys else default

    def flag(name: str) -> bool:
        v = key(name, 0.0)
        if v not in (0.0, 1.0):
            _, ln, raw = keys[name]
            raise _fail(path, ln, raw, f"{name} must be 0 or 1")
        return v == 1.0

    p = np.array(pts, dtype=np.float64)
    if key("rotate", 0.0) != 0.0:
        _, ln, raw = keys["rotate"]
        raise _fail(path, ln, raw, "nonzero 'rotate' is not supported (use RailProfile.inclined)")
    p += np.array([key("shift.y", 0.0), key("shift.z", 0.0)])
    for ax, name in ((0, "y"), (1, "z")):
        lo, hi = key(f"bound.{name}.min", 1.0), key(f"bound.{name}.max", 0.0)
        if lo < hi:
            p = p[(p[:, ax] >= lo) & (p[:, ax] <= hi)]
    if flag("mirror.y"):
        p[:, 0] *= -1.0
    if flag("mirror.z"):
        p[:, 1] *= -1.0
    if flag("inversion"):
        p = p[::-1]
    factor = key("units.len.f", 1000.0)
    if not np.isfinite(factor) or factor <= 0.0:
        _, ln, raw = keys["units.len.f"]
        raise _fail(path, ln, raw, "units.len.f must be > 0")
    if len(p) < PROFILE_TOL.min_points:
        raise ProfileFormatError(f"{Path(path).name}: fewer than {PROFILE_TOL.min_points} "
                                 "points left inside the bounds")
    yz = np.column_stack([p[:, 0], -p[:, 1]]) / factor
    return profile_class(yz, name=Path(path).stem, smoothing=smoothing)


def read_columns(path: PathLike, units: str = "mm", z_down: bool = False,
                 smoothing: float | None = None,
                 profile_class: type[PlaneProfile] | None = None) -> RailProfile:
    """Read a plain two-column profile file ``y z`` (whitespace, comma or semicolon separated).

    Parameters
    ----------
    path : path-like
    units : str
        Length unit of the file: ``"mm"`` (default), ``"cm"``, ``"m"``, ``"in"``.
    z_down : bool
        ``True`` if the file's ``z`` points downwards (it is negated).
    smoothing : float or None
        See :class:`RailProfile`.
    profile_class : type, optional
        The :class:`PlaneProfile` subclass returned (default :class:`RailProfile`).

    Notes
    -----
    Blank lines and lines starting with ``#``, ``!`` or ``%`` are skipped; one leading line
    that is not numeric is taken as a column header.

    Raises
    ------
    ProfileFormatError
        A row that is not exactly two finite numbers (the message names the line), too few
        points.
    UnitError
        Unknown ``units``.
    """
    profile_class = _profile_class(profile_class)
    if units not in _LENGTH_UNITS:
        raise UnitError(f"profile units {units!r}: expected one of {sorted(_LENGTH_UNITS)}")
    rows: list[list[float]] = []
    header_allowed = True
    for lineno, raw in enumerate(_read_lines(path), start=1):
        line = raw.strip()
        if not line or line[0] in "#!%":
            continue
        try:
            rows.append(_parse_row(path, lineno, line, (2,)))
        except ProfileFormatError:
            if header_allowed and re.search(r"[A-Za-z_]{2,}", line):
                header_allowed = False
                continue
            raise
        header_allowed = False
    if len(rows) < PROFILE_TOL.min_points:
        raise ProfileFormatError(
            f"{Path(path).name}: {len(rows)} points, at least {PROFILE_TOL.min_points} needed"
        )
    p = np.array(rows) * _LENGTH_UNITS[units]
    if z_down:
        p[:, 1] *= -1.0
    return profile_class(p, name=Path(path).stem, smoothing=smoothing)

