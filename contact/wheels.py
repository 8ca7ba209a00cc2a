r"""Wheel profiles and the wheelset: S1002 (EN 13715), profile files, conical wheels.

A wheel profile is a plane curve ``(y, z)`` in m in the wheel **profile frame**: ``y`` positive
towards the field side, ``z`` up, origin at the taping line (the nominal rolling circle), so
the flange hangs below the tread at negative ``y`` and the rolling radius of the profile point
at ``y`` is :math:`\rho(y) = r_0 - z(y)`.  :class:`WheelProfile` is a
:class:`track.profiles.PlaneProfile` with the material above the curve: its outward normal
points down towards the rail and its curvature is positive where the wheel is convex (the
flange tip) and negative in the flange root.  Unlike a rail (whose gauge face may be
undercut), a wheel profile must be a function of ``y``.

:class:`Wheelset` holds the left and right profiles, the back-to-back distance, the
flange-back offset and the nominal rolling radius of each wheel (*contract*), and a
:class:`WheelsetPose` relative to the track frame at a station.

References: EN 13715:2006+A1:2010, Annex C (S1002 profile sections A-H); the coefficient table
is the one published with the Manchester Contact Benchmark (Shackleton & Iwnicki, Vehicle
System Dynamics 46(1-2), 2008) profile generator credited to H. Netter (DLR).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from contact._config import TOL
from contact.errors import ProfileError, WheelsetError
from track.errors import TrackError
from track.profiles import PlaneProfile, read_columns, read_prr

__all__ = [
    "WheelProfile",
    "Wheelset",
    "WheelsetPose",
    "ProfileTable",
    "s1002_height",
    "S1002_JOINS",
]

PathLike = str | os.PathLike

# ---------------------------------------------------------------------- S1002 (EN 13715)
# Sections of F(s) [mm], s [mm] from the taping line, s > 0 to the field side, F the radius
# increase; EN 13715 Annex C, coefficients as in the module docstring.
_A = (1.364323640, 0.066666667)
_B = (0.0, 3.358537058e-2, 1.565681624e-3, 2.810427944e-5, 5.844240864e-8, 1.562379023e-8,
      5.309217349e-15, 5.957839843e-12, 2.646656573e-13)
_C = (4.320221063e3, 1.038384026e3, 1.065501873e2, 6.051367875, 2.054332446e-1,
      4.169739389e-3, 4.687195829e-5, 2.252755540e-7)
_D = (16.446, 13.0, 26.210665)
_E = (93.576667419, 2.747477419)
_F = (8.834924130, 20.0, 58.558326413)
_G = (16.0, 12.0, 55.0)
_H = (9.519259302, 20.5, 49.5)

#: section joins of the S1002 profile in mm from the taping line (EN 13715 Annex C), from the
#: flange back (-70) to the field-side end (+60): H|G|F|E|D|C|B|A
S1002_JOINS = np.array([-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071,
                        -35.0, -26.0, 32.15796, 60.0])


def _poly(coef: tuple[float, ...], s: NDArray, signs: NDArray, der: int) -> NDArray:
    """sum_k signs_k coef_k s^k, or its ``der``-th derivative."""
    out = np.zeros_like(s)
    for k, (c, sg) in enumerate(zip(coef, signs)):
        if k < der:
            continue
        f = 1.0
        for j in range(der):
            f *= k - j
        out += sg * c * f * s ** (k - der)
    return out


def _arc(s: NDArray, a: float, b: float, c: float, sign: float, der: int) -> NDArray:
    """a + sign sqrt(b^2 - (s + c)^2) and derivatives."""
    w = s + c
    q = np.sqrt(np.maximum(b * b - w * w, 0.0))
    if der == 0:
        return a + sign * q
    if der == 1:
        return -sign * w / q
    return -sign * b * b / q**3


def _section_values(k: int, s: NDArray, der: int) -> NDArray:
    if k == 0:  # H
        return _arc(s, _H[0], _H[1], _H[2], 1.0, der)
    if k == 1:  # G
        return _arc(s, _G[0], _G[1], _G[2], 1.0, der)
    if k == 2:  # F
        return _arc(s, _F[0], _F[1], _F[2], 1.0, der)
    if k == 3:  # E: -AE - BE s
        return [-_E[0] - _E[1] * s, -_E[1] + 0 * s, 0 * s][der]
    if k == 4:  # D
        return _arc(s, _D[0], _D[1], _D[2], -1.0, der)
    if k == 5:  # C: -sum C_k s^k
        return _poly(_C, s, -np.ones(len(_C)), der)
    if k == 6:  # B: alternating signs
        return _poly(_B, s, np.array([1.0, -1, 1, -1, 1, -1, 1, -1, 1]), der)
    return [_A[0] - _A[1] * s, -_A[1] + 0 * s, 0 * s][der]  # A


def s1002_height(y: ArrayLike, der: int = 0, section: ArrayLike | None = None
                 ) -> NDArray[np.float64]:
    r"""The analytic S1002 wheel profile ``z(y)`` of EN 13715 (m, up) or its derivatives.

    Parameters
    ----------
    y : (m,) float
        Lateral coordinate in m from the taping line, field side positive, in
        ``[-0.070, 0.060]``.
    der : {0, 1, 2}
        Derivative order with respect to ``y`` (``z``, ``dz/dy``, ``d2z/dy2`` in 1/m).
    section : (m,) int, optional
        Force the section index (0 = H at the flange back ... 7 = A at the field side) instead
        of choosing it from ``y``; used to check the joins from both sides.

    Returns
    -------
    (m,) float
        :math:`z = -F(s)/1000` with :math:`s = 1000 y` and :math:`F` the piecewise radius
        increase of EN 13715 Annex C (sections A-H).

    Examples
    --------
    >>> round(float(s1002_height(-0.055)) * 1e3, 4)  # flange tip: 28 mm below the taping line
    -28.0
    """
    yy = np.asarray(y, dtype=np.float64)
    if der not in (0, 1, 2):
        raise ProfileError(f"derivative order {der!r}: expected 0, 1 or 2")
    if not np.all(np.isfinite(yy)):
        raise ProfileError("S1002 lateral coordinate y is NaN or inf")
    s = yy * 1e3
    lo, hi = S1002_JOINS[0], S1002_JOINS[-1]
    if np.any(s < lo - 1e-9) or np.any(s > hi + 1e-9):
        bad = float(yy[(s < lo - 1e-9) | (s > hi + 1e-9)].ravel()[0])
        raise ProfileError(f"y={bad} m outside the S1002 profile [-0.070, 0.060] m")
    if section is None:
        k = np.clip(np.searchsorted(S1002_JOINS, s, side="right") - 1, 0, 7)
    else:
        k = np.broadcast_to(np.asarray(section, dtype=np.int64), s.shape)
    out = np.empty_like(s)
    for sec in range(8):
        m = k == sec
        if np.any(m):
            out[m] = _section_values(sec, s[m], der)
    return -out * 1e3 ** (der - 1)


# ---------------------------------------------------------------------- profiles
@dataclass(frozen=True)
class ProfileTable:
    """A profile sampled on a lateral grid for the numba kernels.

    Attributes
    ----------
    y, z, dz, ddz : (n,) float
        Increasing lateral coordinates (m), heights (m), slopes and second derivatives
        (1/m) of the graph ``z(y)``.
    """

    y: NDArray[np.float64]
    z: NDArray[np.float64]
    dz: NDArray[np.float64]
    ddz: NDArray[np.float64]


class WheelProfile(PlaneProfile):
    """A wheel profile in its profile frame (material above the curve).

    Parameters
    ----------
    points : (n, 2) float
        ``(y, z)`` in m: ``y`` from the taping line to the field side, ``z`` up (the flange
        at negative ``y`` and negative ``z``).  ``y`` must be strictly monotone (a wheel
        profile is a function of ``y``).
    name : str
    smoothing : float or None
        See :class:`track.profiles.PlaneProfile`.

    Raises
    ------
    ProfileError
        Wrong shape, NaN, fewer than 4 points, self-intersecting or not a function of ``y``
        (the message names the point).

    Examples
    --------
    >>> w = WheelProfile.s1002()
    >>> round(float(w.z(0.010)) * 1e3, 4)  # F(10 mm) = -0.2084 mm: 0.2084 mm up
    0.2084
    >>> round(float(w.z(-0.055)) * 1e3, 3)
    -28.0
    """

    material_below = False

    def __init__(self, points: ArrayLike, name: str = "", smoothing: float | None = None):
        try:
            pts = np.array(points, dtype=np.float64)
        except (TypeError, ValueError):
            raise ProfileError(f"wheel profile points are not numbers: {points!r:.80}") from None
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ProfileError(f"wheel profile points must have shape (n, 2), got {pts.shape}")
        if not np.all(np.isfinite(pts)):
            bad = int(np.argwhere(~np.isfinite(pts))[0, 0])
            raise ProfileError(f"wheel profile point {bad} is not finite: {pts[bad].tolist()}")
        keep = np.r_[True, np.any(np.diff(pts, axis=0) != 0.0, axis=1)]
        pts = pts[keep]
        if len(pts) >= 2 and pts[0, 0] > pts[-1, 0]:
            pts = pts[::-1]
        dy = np.diff(pts[:, 0])
        if np.any(dy <= 0.0):
            i = int(np.argmax(dy <= 0.0))
            cross = _first_crossing(pts)
            if cross is not None:
                raise ProfileError(
                    f"wheel profile {name!r} is self-intersecting: segments {cross[0]} and "
                    f"{cross[1]} cross near y={float(pts[cross[0], 0])} m"
                )
            raise ProfileError(
                f"wheel profile {name!r} is not a function of y: y goes back from "
                f"{float(pts[i, 0])} to {float(pts[i + 1, 0])} m at point {i + 1}"
            )
        try:
            super().__init__(pts, name=name, smoothing=smoothing)
        except TrackError as exc:
            raise ProfileError(f"wheel profile {name!r}: {exc}") from None
        self._table: dict[float, ProfileTable] = {}

    def _graph_anchor(self) -> int:
        return int(np.argmin(np.abs(self._points[:, 0])))

    # ------------------------------------------------------------------ evaluation in y
    def at(self, y: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """Point, outward unit normal and convex-positive curvature at lateral ``y``.

        Parameters
        ----------
        y : (m,) float
            Lateral coordinates in m inside :attr:`graph_range`.

        Returns
        -------
        point : (m, 2) float
        normal : (m, 2) float
            Pointing out of the wheel (down, towards the rail).
        curvature : (m,) float
            1/m, positive where the wheel is convex, :math:`z''/(1 + z'^2)^{3/2}`.
        """
        try:
            s = self.s_of_y(y)
        except TrackError as exc:
            raise ProfileError(str(exc)) from None
        return self.evaluate(s), self.normal(s), self.curvature(s)

    def radius(self, y: ArrayLike, nominal: float) -> NDArray[np.float64]:
        """Rolling radius :math:`\\rho = r_0 - z(y)` (m) of the circle through the point ``y``."""
        return float(nominal) - self.z(y)

    def table(self, step: float = TOL.wheel_step) -> ProfileTable:
        """The profile sampled every ``step`` m (both ends included) for the search kernels."""
        step = float(step)
        if not np.isfinite(step) or step <= 0.0:
            raise ProfileError(f"table step {step}: expected a positive length in m")
        if step not in self._table:
            lo, hi = self.graph_range
            n = max(4, int(np.ceil((hi - lo) / step)) + 1)
            y = np.linspace(lo, hi, n)
            s = self.s_of_y(y)
            d1 = self._d1(s)
            d2 = self._d2(s)
            dz = d1[:, 1] / d1[:, 0]
            ddz = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / d1[:, 0] ** 3
            self._table[step] = ProfileTable(y=np.ascontiguousarray(y),
                                             z=np.ascontiguousarray(self._spline(s)[:, 1]),
                                             dz=np.ascontiguousarray(dz),
                                             ddz=np.ascontiguousarray(ddz))
        return self._table[step]

    # ------------------------------------------------------------------ constructors
    @classmethod
    def s1002(cls, step: float = TOL.s1002_step) -> WheelProfile:
        """The S1002 wheel (EN 13715) sampled from its analytic definition.

        The sections of :func:`s1002_height` are sampled every ``step`` m or finer with
        their joins as samples and interpolated by the C2 chord-length spline of
        :class:`~track.profiles.PlaneProfile` (deviation from the analytic function below
        1e-7 m, largest next to the joins where the curvature jumps).
        """
        step = float(step)
        if not np.isfinite(step) or step <= 0.0 or step > 1e-3:
            raise ProfileError(f"S1002 sampling step {step}: expected 0 < step <= 0.001 m")
        joins = S1002_JOINS * 1e-3
        ys = [np.linspace(a, b, max(2, int(np.ceil((b - a) / step)) + 1))[:-1]
              for a, b in zip(joins[:-1], joins[1:])]
        y = np.concatenate(ys + [joins[-1:]])
        return cls(np.c_[y, s1002_height(y)], name="S1002 (EN 13715)")

    @classmethod
    def from_file(cls, path: PathLike, units: str = "mm", z_down: bool = False,
                  smoothing: float | None = None) -> WheelProfile:
        """Read a SIMPACK ``.prw`` file or a two-column ``y z`` file.

        Parameters
        ----------
        path : path-like
        units, z_down
            For two-column files (see :func:`track.profiles.read_columns`); the EN 15302
            files are in mm with ``z`` up (the defaults).  ``.prw`` files carry their units.
        smoothing : float or None

        Raises
        ------
        ProfileError
            Malformed or unreadable file, or a profile that is not a function of ``y``.
        """
        try:
            if Path(path).suffix.lower() in (".prw", ".prr"):
                return read_prr(path, smoothing=smoothing, profile_class=cls)
            return read_columns(path, units=units, z_down=z_down, smoothing=smoothing,
                                profile_class=cls)
        except TrackError as exc:
            raise ProfileError(str(exc)) from None

    @classmethod
    def builtin(cls, name: str) -> WheelProfile:
        """A profile shipped with the package: ``"S1002-MBench"`` (the Manchester benchmark
        ``.prw``) or ``"EN15302-A"``, ``"-B"``, ``"-H"``, ``"-I"`` (EN 15302 Annex D)."""
        files = {"S1002-MBench": "MBench_S1002_v3.prw", "EN15302-A": "RUIC519A.dat",
                 "EN15302-B": "RUIC519B.dat", "EN15302-H": "RUIC519H.dat",
                 "EN15302-I": "RUIC519I.dat"}
        if name not in files:
            raise ProfileError(f"wheel profile {name!r}: expected one of {sorted(files)}")
        ref = resources.files("contact").joinpath("data", files[name])
        with resources.as_file(ref) as path:
            prof = cls.from_file(path)
        prof.name = name
        return prof

    @classmethod
    def conical(cls, taper: float = 0.05, flange: bool = True, tread: tuple = (-0.030, 0.065),
                root_radius: float = 0.015, flange_angle: float = np.radians(70.0),
                flange_height: float = 0.028, tip_radius: float = 0.012,
                step: float = 5e-5) -> WheelProfile:
        r"""A conical wheel :math:`z = \tan\gamma\, y` (``taper`` = tan of the cone angle),
        optionally with a flange.

        Parameters
        ----------
        taper : float
            Cone slope (0.05 for 1:20), radius decreasing towards the field side.
        flange : bool
            Add a flange at the gauge-side end of the tread: a root arc of ``root_radius``
            tangent to the cone, a straight flank at ``flange_angle``, a tip arc of
            ``tip_radius`` whose lowest point is ``flange_height`` below the taping line, and
            the back of the tip down to the flange back.
        tread : (float, float)
            Lateral range of the exact cone (m); the flange starts at ``tread[0]``.

        Returns
        -------
        WheelProfile
        """
        vals = dict(taper=taper, root_radius=root_radius, flange_angle=flange_angle,
                    flange_height=flange_height, tip_radius=tip_radius, step=step)
        for k, v in vals.items():
            if not np.isfinite(v) or (k != "taper" and v <= 0.0) or abs(taper) >= 1.0:
                raise ProfileError(f"conical wheel {k}={float(v)} out of range")
        y0, y1 = (float(tread[0]), float(tread[1]))
        if not y0 < 0.0 < y1:
            raise ProfileError(f"conical tread {tread!r}: expected y0 < 0 < y1")
        n = max(4, int(np.ceil((y1 - y0) / step)) + 1)
        yt = np.linspace(y0, y1, n)
        pts = np.c_[yt, taper * yt]
        if flange:
            pts = np.vstack([_flange_points(y0, taper, root_radius, flange_angle,
                                            flange_height, tip_radius, step)[:-1][::-1], pts])
        name = f"conical 1:{1 / taper:g}" if taper else "cylindrical"
        return cls(pts, name=name + (" with flange" if flange else ""))


def _flange_points(y0, taper, r_root, angle, height, r_tip, step):
    """Points from the tread start ``(y0, taper*y0)`` leftwards over root arc, flank, tip and
    back, as a sequence of decreasing y."""
    a0 = np.arctan(taper)  # slope angle of the tread

    def arc(p, a_start, a_end, radius):
        # slope angle a (dz/dy = tan a) changing from a_start to a_end while moving to -y:
        # direction (-cos a, -sin a), da/dsigma = +-1/radius
        n = max(2, int(np.ceil(abs(a_end - a_start) * radius / step)) + 1)
        a = np.linspace(a_start, a_end, n)
        sgn = 1.0 if a_end > a_start else -1.0
        # integral of (-cos a, -sin a) dsigma with dsigma = sgn*radius da
        dy = -sgn * radius * (np.sin(a) - np.sin(a_start))
        dz = sgn * radius * (np.cos(a) - np.cos(a_start))
        return p + np.c_[dy, dz], a

    p0 = np.array([y0, taper * y0])
    root, _ = arc(p0, a0, angle, r_root)
    # tip arc from the flank angle down to the lowest point (a = 0) drops r_tip (1 - cos a)
    drop_tip = r_tip * (1.0 - np.cos(angle))
    z_flank_end = -height + drop_tip
    L = (root[-1, 1] - z_flank_end) / np.sin(angle)
    if L < 0.0:
        raise ProfileError(f"conical flange: height {height} m too small for the root radius")
    nl = max(2, int(np.ceil(L / step)) + 1)
    t = np.linspace(0.0, L, nl)
    flank = root[-1] + np.c_[-np.cos(angle) * t, -np.sin(angle) * t]
    tip, _ = arc(flank[-1], angle, -angle, r_tip)
    return np.vstack([root, flank[1:], tip[1:]])


def _first_crossing(pts: NDArray) -> tuple[int, int] | None:
    """First pair of non-adjacent polyline segments that cross (vectorised, O(n^2))."""
    a, b = pts[:-1], pts[1:]
    n = len(a)
    if n < 3 or n > 20000:
        return None
    d = b - a

    def orient(p, q, r):
        return ((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    i, j = np.triu_indices(n, k=2)
    o1 = orient(a[i], b[i], a[j])
    o2 = orient(a[i], b[i], b[j])
    o3 = orient(a[j], b[j], a[i])
    o4 = orient(a[j], b[j], b[i])
    hit = (o1 * o2 < 0) & (o3 * o4 < 0)
    del d
    if not np.any(hit):
        return None
    k = int(np.argmax(hit))
    return int(i[k]), int(j[k])


# ---------------------------------------------------------------------- wheelset
@dataclass(frozen=True)
class WheelsetPose:
    """Pose of a wheelset relative to the track frame at a station.

    Attributes
    ----------
    station : float
        Track station ``u`` in m (the track frame ``A(u) = [t, j, k]``, origin on the
        centreline).
    y : float
        Lateral shift of the axle centre along ``j`` (m, positive to the left).
    z : float
        Vertical position of the axle centre along ``k`` above its nominal height, the mean
        nominal rolling radius (m): ``z = 0`` puts the taping lines at the track plane.
    roll : float
        Rotation about ``t`` (rad, positive raises the left wheel).
    yaw : float
        Rotation about ``k`` (rad, positive turns the axle's left end backwards, i.e. the
        wheelset heads to the left).
    pitch : float
        Rotation about the axle (rad); it moves only the surface parameters of the wheels.

    Notes
    -----
    The wheelset frame is :math:`B = A(u) R_z(\\psi) R_x(\\phi) R_y(\\chi)` (yaw, roll, pitch),
    its origin :math:`R(u) + y\\, j + (\\bar r_0 + z)\\, k`.
    """

    station: float = 0.0
    y: float = 0.0
    z: float = 0.0
    roll: float = 0.0
    yaw: float = 0.0
    pitch: float = 0.0

    def __post_init__(self) -> None:
        for f in ("station", "y", "z", "roll", "yaw", "pitch"):
            v = getattr(self, f)
            try:
                fv = float(v)
            except (TypeError, ValueError):
                raise WheelsetError(f"pose {f}={v!r}: expected a number") from None
            if not np.isfinite(fv):
                raise WheelsetError(f"pose {f}={fv}: expected a finite number")
            object.__setattr__(self, f, fv)
        for f in ("roll", "yaw", "pitch"):
            if abs(getattr(self, f)) > 0.5 * np.pi:
                raise WheelsetError(f"pose {f}={getattr(self, f)} rad: expected |angle| < pi/2")

    def rotation(self) -> NDArray[np.float64]:
        """(3, 3) float: :math:`R_z(\\psi) R_x(\\phi) R_y(\\chi)` in track coordinates."""
        cz, sz = np.cos(self.yaw), np.sin(self.yaw)
        cx, sx = np.cos(self.roll), np.sin(self.roll)
        cy, sy = np.cos(self.pitch), np.sin(self.pitch)
        Rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
        Rx = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
        Ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
        return Rz @ Rx @ Ry


@dataclass(frozen=True)
class Wheelset:
    """A wheelset: two wheel profiles on a rigid axle (*contract*).

    Parameters
    ----------
    left, right : WheelProfile
        Wheel profiles, each in its own profile frame (``y`` to its field side).
    back_to_back : float
        Distance between the flange backs (inner faces) in m (1.360 for standard gauge).
    flange_back : float
        Lateral position of the flange back in the wheel profile frame (m, -0.070 for S1002
        and the EN 15302 profiles): the taping lines are at
        :math:`\\pm e = \\pm(\\tfrac12\\,\\text{back\\_to\\_back} - \\text{flange\\_back})`.
    radius : float or (float, float)
        Nominal rolling radius at the taping line (m), one value or ``(left, right)``.
    pose : WheelsetPose
        Pose relative to the track frame; change it with :meth:`with_pose`.

    Examples
    --------
    >>> ws = Wheelset(WheelProfile.s1002(), WheelProfile.s1002(), radius=0.46)
    >>> ws.taping_line_offset
    0.75
    >>> ws.with_pose(y=0.002).pose.y
    0.002
    """

    left: WheelProfile
    right: WheelProfile
    back_to_back: float = 1.360
    flange_back: float = -0.070
    radius: float | tuple[float, float] = 0.46
    pose: WheelsetPose = field(default_factory=WheelsetPose)

    def __post_init__(self) -> None:
        for side in ("left", "right"):
            p = getattr(self, side)
            if not isinstance(p, WheelProfile):
                raise WheelsetError(f"{side} wheel must be a WheelProfile, got "
                                    f"{type(p).__name__}")
        b2b, fb = _finite(self.back_to_back, "back_to_back"), _finite(self.flange_back,
                                                                        "flange_back")
        if not 0.5 < b2b < 3.0:
            raise WheelsetError(f"back_to_back {b2b} m: expected a distance in (0.5, 3) m")
        r = np.atleast_1d(np.asarray(self.radius, dtype=np.float64))
        if r.shape not in ((1,), (2,)) or not np.all(np.isfinite(r)) or np.any(r <= 0.0):
            raise WheelsetError(f"radius {self.radius!r}: expected one or two positive radii "
                                "in m")
        rl, rr = (float(r[0]), float(r[-1]))
        if not -0.2 < fb < 0.0:
            raise WheelsetError(f"flange_back {fb} m: expected the flange back at -0.2 ... 0 m "
                                "from the taping line")
        for side, prof in (("left", self.left), ("right", self.right)):
            if float(np.max(-prof.points[:, 1])) >= min(rl, rr):
                raise WheelsetError(f"radius {min(rl, rr)} m smaller than the {side} flange")
        if not isinstance(self.pose, WheelsetPose):
            raise WheelsetError(f"pose must be a WheelsetPose, got {type(self.pose).__name__}")
        object.__setattr__(self, "back_to_back", b2b)
        object.__setattr__(self, "flange_back", fb)
        object.__setattr__(self, "radius", (rl, rr) if r.size == 2 else rl)

    @property
    def radii(self) -> tuple[float, float]:
        """(left, right) nominal rolling radii in m."""
        r = self.radius
        return (r, r) if isinstance(r, float) else r

    @property
    def taping_line_offset(self) -> float:
        """float: lateral distance ``e`` of each taping line from the axle centre, m."""
        return 0.5 * self.back_to_back - self.flange_back

    def with_pose(self, pose: WheelsetPose | None = None, **changes: float) -> Wheelset:
        """The wheelset with another pose (a :class:`WheelsetPose` or changed fields)."""
        base = self.pose if pose is None else pose
        try:
            new = replace(base, **changes)
        except TypeError as exc:
            raise WheelsetError(str(exc)) from None
        return replace(self, pose=new)

    def profile(self, side: str) -> WheelProfile:
        """The ``"left"`` or ``"right"`` wheel profile."""
        if side not in ("left", "right"):
            raise WheelsetError(f"wheel side {side!r}: expected 'left' or 'right'")
        return self.left if side == "left" else self.right


def _finite(v: object, name: str) -> float:
    try:
        f = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise WheelsetError(f"{name}={v!r}: expected a number") from None
    if not np.isfinite(f):
        raise WheelsetError(f"{name}={f}: expected a finite number")
    return f
