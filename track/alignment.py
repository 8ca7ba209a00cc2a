r"""Railway alignments: horizontal, vertical and cant layouts and the Euler-angle track frame.

An :class:`Alignment` chains three layouts along the *station* :math:`u`, the horizontal
(plan-projected) distance along the track, as in design practice, LandXML and IFC 4.3:

* horizontal: :class:`Line`, :class:`Arc`, :class:`Spiral` (transition laws of
  :mod:`track.transitions`, or the cubic parabola), signed curvatures, positive to the left;
* vertical: :class:`Grade`, :class:`VerticalCurve` (parabolic), giving the gradient-line height
  :math:`z_g(u)` and the grade :math:`g = dz_g/du = \tan\theta`;
* cant: :class:`Cant` segments of rail head elevations :math:`D_L(u), D_R(u)` relative to the
  gradient line (IFC ``IfcAlignmentCantSegment``).

Vertical and cant lists may be shorter than the horizontal one (the rest is level, without
cant) but never longer.

Geometry (Rathod & Shabana 2006, §2; IFC 4.3 ADD2 §5.4.3 IfcAlignment):

.. math::

    x'(u) = \cos\psi, \quad y'(u) = \sin\psi, \quad \psi'(u) = \kappa(u), \\
    R(u) = \bigl(x, y, z_g + (D_L + D_R)/2\bigr), \\
    A(u) = R_z(\psi) R_y(-\theta) R_x(\phi) = [t, j, k], \quad
    \theta = \arctan g, \quad \sin\phi = (D_L - D_R)/b,

with :math:`b` the rail head distance. The frame's :math:`t` is the unit tangent of the
gradient line; it is the unit tangent of :math:`R` wherever the mean rail elevation is
constant (always for cant pivoting about the centre). The heading :math:`\psi` is continuous
(not wrapped to :math:`(-\pi, \pi]`).

Evaluation: lines and arcs in closed form, clothoids with Fresnel integrals
(``scipy.special.fresnel``), other spirals with per-segment panels of Gauss-Legendre quadrature
precomputed at construction, the cubic parabola by Newton iteration on its arc length; all in
numba kernels (:mod:`track._kernels`) vectorised over stations. :meth:`Alignment.position`
(``der=0``), :meth:`Alignment.frame` and :meth:`Alignment.placement` run one fused kernel per
station (segment lookup of the three layouts through uniform cells bracketing the segment,
then horizontal state, gradient line, cant and frame), so stations in random order cost
little more than sorted ones.

At a joint the segment that starts there is used (right limit), except at the end of the
alignment. :meth:`Alignment.joint_continuity` reports the one-sided limits.

Continuity policy at joints (checked at construction):

* horizontal position and heading are continuous by construction (segments are chained);
* a curvature jump (Line -> Arc, compound or reverse curves, a spiral whose ``k_start`` or
  ``k_end`` is not its neighbour's, a cubic parabola whose actual end curvature is not the
  next arc's) is allowed, reported by :meth:`Alignment.joint_continuity`, and warned by a
  :class:`CurvatureJumpWarning` (a :class:`ContinuityWarning`) naming the joint, its station
  and both curvatures; ``check_curvature=False`` or
  ``warnings.filterwarnings("ignore", category=CurvatureJumpWarning)`` silences it;
* a grade jump between vertical segments (a kink of the profile, also where the vertical list
  ends on a non-zero grade and the level rest begins) emits a :class:`ContinuityWarning`;
  under cant it tears the rails apart (the banked lateral axis turns with the grade, each
  rail jumps by :math:`b |\sin\phi| |\sin(\Delta\theta/2)|`): a :class:`RailGapWarning`
  naming the station and the gap, order -1 in :meth:`Alignment.joint_continuity`;
* a jump of a rail head elevation between cant segments would tear the rails apart: it raises
  :class:`~track.errors.ContinuityError`.

References: Rathod & Shabana, "Rail geometry and Euler angles", ASME JCND 1(3), 2006; Ling &
Shabana, Acta Mech. 232, 2021; IFC 4.3 IfcAlignment; buildingSMART IFC alignment tutorial.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import fresnel

from track import _kernels as K
from track import transitions
from track._config import LIMITS, TOL
from track.errors import (
    CantError,
    ContinuityError,
    LimitError,
    SegmentError,
    StationError,
    plain,
)
from track.segments import (  # noqa: F401  (re-exported: importable from track.alignment)
    HORIZONTAL_SPIRAL_LAWS,
    MIN_LENGTH,
    Arc,
    Cant,
    Grade,
    Horizontal,
    Line,
    Spiral,
    Vertical,
    VerticalCurve,
    _finite,
    _positive,
)

__all__ = [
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
    "HORIZONTAL_SPIRAL_LAWS",
]


_GL_PANEL = np.polynomial.legendre.leggauss(10)
_GL_CUBIC = np.polynomial.legendre.leggauss(16)
_GL_ARC = np.polynomial.legendre.leggauss(16)
_ARC_PANEL = 100.0  # metres, longest arc-length quadrature panel


class ContinuityWarning(UserWarning):
    """A joint where the design data are not as smooth as the segment types suggest."""


class RailGapWarning(ContinuityWarning):
    """A joint where the rails are torn apart although the centreline joins: a grade jump
    under cant (the banked lateral axis :math:`j` turns with the grade). The message names the
    station and the gap; :meth:`track.rails.RailCurve.to_ancf` refuses to mesh across it."""


class CurvatureJumpWarning(ContinuityWarning):
    """A jump of the horizontal curvature at a joint (Line -> Arc, compound or reverse curves,
    a cubic parabola whose end curvature is not the next arc's).

    Normal practice in some countries, so a warning: silence it with
    ``warnings.filterwarnings("ignore", category=track.alignment.CurvatureJumpWarning)`` or
    ``Alignment(..., check_curvature=False)``; turn every continuity warning into an error with
    ``python -W error::track.alignment.ContinuityWarning``.
    """


# --------------------------------------------------------------------------- continuity


@dataclass(frozen=True)
class JointContinuity:
    r"""One-sided limits compared at a joint of an :class:`Alignment`.

    Attributes
    ----------
    station : float
        The joint station in m.
    jumps : dict of str to float
        Absolute jump (right limit minus left limit, magnitude) of: ``"position"`` (m, 3D),
        ``"heading"`` (rad), ``"curvature"`` (1/m), ``"curvature_rate"`` (1/m^2),
        ``"grade"``, ``"vertical_curvature"`` (dg/du, 1/m), ``"cant"`` (m, max of both rails),
        ``"cant_rate"`` (dD/du), ``"cant_acceleration"`` (d^2D/du^2, 1/m), ``"rail_left"``,
        ``"rail_right"`` (m, gap of each rail head curve :math:`R \pm \frac b2 j`: a grade
        jump :math:`\Delta\theta` under a bank angle :math:`\phi` turns :math:`j` and
        opens a gap :math:`b |\sin\phi| |\sin(\Delta\theta/2)|` along the track).
    continuous : dict of str to bool
        The same keys: whether the quantity is continuous within the tolerances of
        :mod:`track._config` (rail gaps: ``cant_abs``).

    Notes
    -----
    Orders: C0 (:attr:`c0`) means the centreline and both rails join (no gap); C1 also
    needs the track frame and the first derivatives (heading, grade, curvature,
    vertical curvature, cant rate) to be continuous, so a grade kink without cant is order 0
    and a grade kink under cant is order -1 (torn rails).
    """

    station: float
    jumps: dict[str, float] = field(default_factory=dict)
    continuous: dict[str, bool] = field(default_factory=dict)

    @property
    def c0(self) -> bool:
        """Centreline and both rails are continuous (no gap)."""
        c = self.continuous
        return c["position"] and c["cant"] and c["rail_left"] and c["rail_right"]

    @property
    def c1(self) -> bool:
        """Also the track frame and the first station derivatives are continuous (no kink)."""
        c = self.continuous
        return (self.c0 and c["heading"] and c["grade"] and c["curvature"]
                and c["vertical_curvature"] and c["cant_rate"])

    @property
    def c2(self) -> bool:
        """Also the second derivatives are continuous."""
        c = self.continuous
        return self.c1 and c["curvature_rate"] and c["cant_acceleration"]

    @property
    def order(self) -> int:
        """Highest k in 0..2 with C^k continuity of centreline and frame, -1 if torn."""
        return 2 if self.c2 else 1 if self.c1 else 0 if self.c0 else -1


# --------------------------------------------------------------------------- alignment


def _segment_list(kind: str, segs: object) -> list:
    if isinstance(segs, (Line, Arc, Spiral, Grade, VerticalCurve, Cant)):
        raise SegmentError(
            f"Alignment: {kind} must be a sequence of segments, got a single {plain(segs)} (wrap it "
            "in a list)"
        )
    if segs is None or isinstance(segs, (str, bytes)):
        raise SegmentError(f"Alignment: {kind} must be a sequence of segments, got {plain(segs)}")
    try:
        return list(segs)  # type: ignore[call-overload]
    except TypeError:
        raise SegmentError(
            f"Alignment: {kind} must be a sequence of segments, got {_describe(segs)}"
        ) from None


def _type_error(kind: str, i: int, seg: object, allowed: str) -> SegmentError:
    return SegmentError(f"{kind} segment {i}: expected {allowed}, got {type(seg).__name__}")


class Alignment:
    r"""A railway alignment: horizontal, vertical and cant layouts along the station.

    Parameters
    ----------
    horizontal : sequence of Line, Arc, Spiral
        Horizontal segments, at least one.
    vertical : sequence of Grade, VerticalCurve
        Vertical segments from station 0; their total length must not exceed the horizontal
        one; the rest is level (grade 0).
    cant : sequence of Cant
        Cant segments from station 0, total length not above the horizontal one; the rest
        has no cant (an elevation jump there raises :class:`~track.errors.ContinuityError`).
    start : (3,) float
        Start point (x, y, z) of the gradient line in m.
    heading : float
        Start heading in rad, counter-clockwise from +X.
    rail_head_distance : float
        :math:`b`, distance between the rail head centres (contact points) in m (1.5 for
        1435 mm gauge).
    check_curvature : bool
        Warn (:class:`CurvatureJumpWarning`) at every horizontal joint where the curvature
        jumps; ``False`` keeps them silent (they are still reported by
        :meth:`joint_continuity`).
    headings : sequence of (float or None), optional
        One per horizontal segment: its start heading (rad) where given, else (``None``, the
        default for all) it continues the chain. A given heading that differs from the chain's
        is a kink, warned as a :class:`ContinuityWarning` naming the joint and the angle (what a
        file reader does where a file states a direction that its previous element does not
        reach). Positions always chain (no gaps).

    Raises
    ------
    SegmentError
        Wrong segment types, layouts longer than the horizontal one, bad parameters.
    CantError
        A cant with :math:`|D_L - D_R| \ge b`.
    ContinuityError
        A rail head elevation jump between cant segments.
    LimitError
        A quadrature or arc-length table would exceed ``track._config.LIMITS.max_table``
        entries (a spiral of huge length times curvature, an alignment of more than about
        10**8 m); checked before allocation.

    Examples
    --------
    >>> a = Alignment([Line(100.0), Spiral(100.0, 0.0, 1 / 500), Arc(200.0, 1 / 500)],
    ...               vertical=[Grade(400.0, 0.01)])
    >>> a.length
    400.0
    >>> a.position(300.0).round(4)
    array([297.7434,  23.1648,   3.    ])
    """

    def __init__(
        self,
        horizontal: Sequence[Horizontal],
        vertical: Sequence[Vertical] = (),
        cant: Sequence[Cant] = (),
        start: ArrayLike = (0.0, 0.0, 0.0),
        heading: float = 0.0,
        rail_head_distance: float = 1.5,
        check_curvature: bool = True,
        headings: Sequence[float | None] | None = None,
    ) -> None:
        horizontal = _segment_list("horizontal", horizontal)
        vertical = _segment_list("vertical", vertical)
        cant = _segment_list("cant", cant)
        if not horizontal:
            raise SegmentError("Alignment needs at least one horizontal segment, got none")
        for i, s in enumerate(horizontal):
            if not isinstance(s, (Line, Arc, Spiral)):
                raise _type_error("horizontal", i, s, "Line, Arc or Spiral")
        for i, s in enumerate(vertical):
            if not isinstance(s, (Grade, VerticalCurve)):
                raise _type_error("vertical", i, s, "Grade or VerticalCurve")
        for i, s in enumerate(cant):
            if not isinstance(s, Cant):
                raise _type_error("cant", i, s, "Cant")
        start_arr = self._start_point(start)
        self._heading0 = _finite("heading", heading, "Alignment")
        self._b = _positive("rail_head_distance", rail_head_distance, "Alignment")
        if not 1e-3 <= self._b <= 1e3:
            raise SegmentError(f"Alignment: rail_head_distance {self._b!r} m is outside"
                               " [0.001, 1000] m")
        self._start = start_arr
        if not isinstance(check_curvature, (bool, np.bool_)):
            raise SegmentError(f"Alignment: check_curvature must be True or False, got"
                               f" {plain(check_curvature)}")
        self._check_curvature = bool(check_curvature)
        self._headings = self._heading_list(headings, len(horizontal))
        total = float(sum(s.length for s in horizontal))
        if not math.isfinite(total):
            raise SegmentError(f"Alignment: the horizontal lengths add up to {plain(total)} m")
        self._h_segments = tuple(horizontal)
        self._v_segments = tuple(vertical)
        self._c_segments = tuple(cant)

        self._build_horizontal()
        self._build_vertical()
        self._build_cant()
        self._build_arc_length()
        self._build_lookup()
        joints = np.concatenate([self._h_start, self._v_start, self._c_start, [self._length]])
        self._joints = self._merge_joints(np.unique(joints))
        self._check_joints()

    # ------------------------------------------------------------------ construction

    @staticmethod
    def _start_point(start: object) -> NDArray[np.float64]:
        if isinstance(start, (str, bytes)) or start is None:
            raise SegmentError(f"Alignment: start must be 3 finite numbers, got {plain(start)}")
        try:
            vals = [_finite(f"start[{i}]", v, "Alignment") for i, v in enumerate(start)]
        except TypeError:
            raise SegmentError(f"Alignment: start must be 3 finite numbers, got"
                               f" {plain(start)}") from None
        if len(vals) != 3:
            raise SegmentError(f"Alignment: start must be 3 finite numbers, got {plain(start)}")
        return np.array(vals, dtype=np.float64)

    @staticmethod
    def _heading_list(headings: object, n: int) -> tuple[float | None, ...] | None:
        if headings is None:
            return None
        if isinstance(headings, (str, bytes)):
            raise SegmentError(f"Alignment: headings must be a sequence, got {plain(headings)}")
        try:
            items = list(headings)  # type: ignore[call-overload]
        except TypeError:
            raise SegmentError(f"Alignment: headings must be a sequence of floats or None, got"
                               f" {plain(headings)}") from None
        if len(items) != n:
            raise SegmentError(f"Alignment: headings has {len(items)} entries for {n}"
                               " horizontal segments")
        return tuple(None if h is None else _finite(f"headings[{i}]", h, "Alignment")
                     for i, h in enumerate(items))

    def _build_horizontal(self) -> None:
        segs = self._h_segments
        n = len(segs)
        L = np.array([s.length for s in segs])
        self._h_length = L
        self._h_start = np.concatenate([[0.0], np.cumsum(L)[:-1]])
        self._length = float(np.sum(L))
        types = np.zeros(n, np.int64)
        law = np.zeros(n, np.int64)
        k0 = np.zeros(n)
        k1 = np.zeros(n)
        x0 = np.zeros(n)
        y0 = np.zeros(n)
        psi0 = np.zeros(n)
        xe = np.zeros(n)
        ye = np.zeros(n)
        psie = np.zeros(n)
        pan_ptr = np.zeros(n, np.int64)
        pan_n = np.ones(n, np.int64)
        pan_x: list[float] = []
        pan_y: list[float] = []
        ftab = np.zeros((n, 7))
        ftab[:, 0] = 1.0
        self._fresnel_table = ftab
        x, y, psi = float(self._start[0]), float(self._start[1]), self._heading0
        self._h_chain_psi = np.zeros(n)
        for g, s in enumerate(segs):
            self._check_turn(g, s)
            self._h_chain_psi[g] = psi
            if self._headings is not None and self._headings[g] is not None:
                psi = self._headings[g]
            x0[g], y0[g], psi0[g] = x, y, psi
            pan_ptr[g] = len(pan_x)
            if isinstance(s, Line):
                types[g] = K._T_LINE
                dx, dy, dpsi = s.length, 0.0, 0.0
            elif isinstance(s, Arc):
                types[g] = K._T_ARC
                k0[g] = k1[g] = s.curvature
                half = 0.5 * s.curvature * s.length
                chord = 2.0 * math.sin(half) / s.curvature
                dx, dy, dpsi = chord * math.cos(half), chord * math.sin(half), 2.0 * half
            else:
                k0[g], k1[g] = s.k_start, s.k_end
                if s.law == "cubic_parabola":
                    rev = s.k_end == 0.0
                    types[g] = K._T_CUBIC_REV if rev else K._T_CUBIC
                    a = (s.k_start if rev else s.k_end) / s.length
                    xc = K._cubic_abscissa(
                        a, s.length, _GL_CUBIC[0], _GL_CUBIC[1],
                        TOL.cubic_newton_abs, TOL.cubic_newton_maxiter,
                    )
                    yc, th = a * xc**3 / 6.0, math.atan(0.5 * a * xc * xc)
                    if rev:
                        # local frame at the start: the tangent point is at heading th; from
                        # it backwards by (xc, -yc) in its own backward frame
                        ce, se = math.cos(th), math.sin(th)
                        dx, dy, dpsi = xc * ce + yc * se, xc * se - yc * ce, th
                    else:
                        dx, dy, dpsi = xc, yc, th
                else:
                    law[g] = transitions.LAWS.index(s.law)
                    if s.law == "linear" and self._fresnel_ok(s):
                        types[g] = K._T_FRESNEL
                        ftab[g] = self._fresnel_params(s)
                        self._fresnel_table = ftab
                        dx, dy = self._fresnel_eval(np.array([g]), np.array([s.length]))
                        dx, dy = float(dx[0]), float(dy[0])
                    else:
                        types[g] = K._T_QUAD
                        self._check_panels(g, s)
                        px, py, dx, dy = self._panels_local(s, law[g])
                        pan_n[g] = px.size
                        c, sn = math.cos(psi), math.sin(psi)
                        pan_x.extend(x + c * px - sn * py)
                        pan_y.extend(y + sn * px + c * py)
                    dpsi = s.k_start * s.length + (s.k_end - s.k_start) * s.length * float(
                        transitions.blend_integral(s.law, 1.0)
                    )
            c, sn = math.cos(psi), math.sin(psi)
            x, y, psi = x + c * dx - sn * dy, y + sn * dx + c * dy, psi + dpsi
            xe[g], ye[g], psie[g] = x, y, psi
        self._h_end_state = (x, y, psi)
        self._h_arrays = dict(
            types=types, length=L, x0=x0, y0=y0, psi0=psi0, xe=xe, ye=ye, psie=psie,
            k0=k0, k1=k1, law=law,
            pan_ptr=pan_ptr, pan_n=pan_n,
            pan_x=np.array(pan_x, dtype=np.float64), pan_y=np.array(pan_y, dtype=np.float64),
        )

    @staticmethod
    def _fresnel_ok(s: Spiral) -> bool:
        c = (s.k_end - s.k_start) / s.length
        if c == 0.0:
            return False
        a = math.sqrt(abs(c) / math.pi)
        w0 = a * s.k_start / c
        w1 = a * (s.length + s.k_start / c)
        return max(abs(w0), abs(w1)) <= TOL.fresnel_max_parent

    @staticmethod
    def _fresnel_params(s: Spiral) -> tuple[float, ...]:
        """(a, k_start/c, sign c, S(w0), C(w0), cos psi_c, sin psi_c) of a clothoid."""
        k0 = s.k_start
        c = (s.k_end - k0) / s.length
        a = math.sqrt(abs(c) / math.pi)
        psic = -k0 * k0 / (2.0 * c)
        S0, C0 = fresnel(a * k0 / c)
        sgn = 1.0 if c > 0 else -1.0
        return a, k0 / c, sgn, float(S0), float(C0), math.cos(psic), math.sin(psic)

    def _fresnel_eval(
        self, g: NDArray[np.int64], t: NDArray[np.float64]
    ) -> tuple[NDArray, NDArray]:
        r"""Local plan position (segment start at the origin, heading 0) of clothoids.

        With :math:`c = (\kappa_e - \kappa_s)/L`, parent parameter
        :math:`\sigma = s + \kappa_s / c`, :math:`a = \sqrt{|c|/\pi}`, :math:`w = a\sigma`,
        :math:`\psi = \psi_c + \operatorname{sgn}(c)\,\pi w^2/2`,
        :math:`\psi_c = -\kappa_s^2/(2c)`:
        :math:`x = [\cos\psi_c \Delta C - \operatorname{sgn}(c) \sin\psi_c \Delta S]/a`,
        :math:`y = [\sin\psi_c \Delta C + \operatorname{sgn}(c) \cos\psi_c \Delta S]/a`
        (IFC 4.3 ``IfcClothoid`` with the parent shift ``A^2 kappa_s``; Abramowitz & Stegun 7.3; ``scipy.special.fresnel`` returns (S, C)).
        """
        P = self._fresnel_table[g]
        a, shift, sgn, S0, C0, cp, sp = P.T
        S, C = fresnel(a * (t + shift))
        dC, dS = C - C0, S - S0
        return (cp * dC - sgn * sp * dS) / a, (sp * dC + sgn * cp * dS) / a

    @staticmethod
    def _panel_count(s: Spiral) -> float:
        turn = s.length * max(abs(s.k_start), abs(s.k_end))  # may overflow to inf: refused
        return max(float(TOL.panel_min), turn / TOL.panel_angle) + _panel_multiple(s.law)

    @staticmethod
    def _check_turn(g: int, s: Horizontal) -> None:
        """A segment may turn by at most ``LIMITS.max_table * panel_angle`` rad (250,000 rad by
        default): beyond, a spiral's quadrature table would be too large, and the sine and
        cosine of an arc's turn lose their digits (or overflow)."""
        turn = s.length * max(abs(s.k_start), abs(s.k_end))
        limit = LIMITS.max_table * TOL.panel_angle
        if not turn <= limit:
            raise LimitError(
                f"horizontal segment {g} ({type(s).__name__}, length {s.length!r} m, "
                f"curvatures {s.k_start!r} -> {s.k_end!r} 1/m) turns by about {turn:.6g} rad, "
                f"above the limit {limit:.6g} rad (max_table {LIMITS.max_table} x panel angle "
                f"{TOL.panel_angle}; track.set_limits(max_table=...) raises it)"
            )

    def _check_panels(self, g: int, s: Spiral) -> None:
        n = self._panel_count(s)
        if n > LIMITS.max_table:
            raise LimitError(
                f"horizontal segment {g} (Spiral, law {plain(s.law)}, length {plain(s.length)} m, "
                f"curvatures {plain(s.k_start)} -> {plain(s.k_end)} 1/m) turns by about "
                f"{s.length * max(abs(s.k_start), abs(s.k_end)):.6g} rad and needs {n:.6g} "
                f"quadrature panels, above the limit {LIMITS.max_table} "
                "(track.set_limits(max_table=...) raises it)"
            )

    @staticmethod
    def _panels_local(s: Spiral, code: int) -> tuple[NDArray, NDArray, float, float]:
        """Panel start positions (local frame) of a quadrature spiral, and its end point."""
        kmax = max(abs(s.k_start), abs(s.k_end))
        n = max(TOL.panel_min, int(math.ceil(s.length * kmax / TOL.panel_angle)))
        # the (uniform) panels must have a boundary at every kink xi of the law (Helmert's
        # xi = 1/2): n becomes a multiple of the kinks' common denominator
        q = _panel_multiple(s.law)
        n = q * int(math.ceil(n / q))
        h = s.length / n
        xg, wg = _GL_ARC
        a = np.arange(n)[:, None] * h
        sq = a + 0.5 * h * (xg + 1.0)  # (n, q)
        F = transitions.blend_integral(s.law, np.clip(sq / s.length, 0.0, 1.0))
        psi = s.k_start * sq + (s.k_end - s.k_start) * s.length * F
        dx = 0.5 * h * (np.cos(psi) @ wg)
        dy = 0.5 * h * (np.sin(psi) @ wg)
        cx = np.concatenate([[0.0], np.cumsum(dx)])
        cy = np.concatenate([[0.0], np.cumsum(dy)])
        return cx[:-1], cy[:-1], float(cx[-1]), float(cy[-1])

    def _layout_total(self, kind: str, segs: Sequence) -> float:
        total = float(sum(s.length for s in segs))
        if total > self._length * (1.0 + TOL.layout_length_rel):
            raise SegmentError(
                f"{kind} layout is {plain(total)} m long, longer than the horizontal layout "
                f"({plain(self._length)} m)"
            )
        return total

    def _build_vertical(self) -> None:
        segs = list(self._v_segments)
        total = self._layout_total("vertical", segs)
        rest = self._length - total
        self._v_user = len(segs)
        if rest > max(TOL.layout_length_rel * self._length, MIN_LENGTH):
            segs.append(Grade(rest, 0.0))
        L = np.array([s.length for s in segs])
        g0 = np.array([s.grade_start for s in segs])
        g1 = np.array([s.grade_end for s in segs])
        c = (g1 - g0) / L
        z0 = float(self._start[2]) + np.concatenate(
            [[0.0], np.cumsum(g0 * L + 0.5 * c * L * L)[:-1]]
        )
        self._v_list = tuple(segs)
        self._v_start = np.concatenate([[0.0], np.cumsum(L)[:-1]])
        self._v = dict(length=L, z0=z0, g0=g0, c=c)

    def _build_cant(self) -> None:
        segs = list(self._c_segments)
        total = self._layout_total("cant", segs)
        rest = self._length - total
        self._c_user = len(segs)
        if rest > max(TOL.layout_length_rel * self._length, MIN_LENGTH) or not segs:
            segs.append(Cant(rest if segs else self._length, 0, 0, 0, 0, "constant"))
        b = self._b
        for i, s in enumerate(segs):
            for end in ("start", "end"):
                dl, dr = getattr(s, "left_" + end), getattr(s, "right_" + end)
                if abs(dl - dr) >= b:
                    raise CantError(
                        f"cant segment {i}: rail head elevations left {plain(dl)} m, right {plain(dr)} m "
                        f"at its {end} differ by {plain(abs(dl - dr))} m, not below the rail head "
                        f"distance {plain(b)} m"
                    )
        L = np.array([s.length for s in segs])
        self._c_list = tuple(segs)
        self._c_start = np.concatenate([[0.0], np.cumsum(L)[:-1]])
        self._c = dict(
            length=L,
            d0=np.array([[s.left_start, s.right_start] for s in segs]),
            d1=np.array([[s.left_end, s.right_end] for s in segs]),
            law=np.array([transitions.LAWS.index(s.law) for s in segs], np.int64),
        )
        for i in range(1, len(segs)):
            jump = np.abs(self._c["d0"][i] - self._c["d1"][i - 1])
            if np.max(jump) > TOL.cant_abs:
                raise ContinuityError(
                    f"rail head elevation jumps by {plain(float(np.max(jump)))} m at station "
                    f"{plain(float(self._c_start[i]))} (cant segment {i - 1} ends at left/right "
                    f"{self._c['d1'][i - 1].tolist()}, segment {i} starts at "
                    f"{self._c['d0'][i].tolist()}"
                    + ("; the cant list ends there and the rest has no cant)"
                       if i == self._c_user else ")")
                )

    def _build_arc_length(self) -> None:
        nbrk = self._v_start.size + self._c_start.size + 2 * len(self._c_list) + 1
        need = self._length / _ARC_PANEL + nbrk
        if need > LIMITS.max_table:
            raise LimitError(
                f"an alignment of length {plain(self._length)} m needs about {need:.6g} arc-length "
                f"panels of {_ARC_PANEL:g} m, above the limit {LIMITS.max_table} "
                "(track.set_limits(max_table=...) raises it)"
            )
        brk = [self._v_start, self._c_start, [self._length]]
        for u0, s in zip(self._c_start, self._c_list):
            brk.append([u0 + xi * s.length for xi in transitions.KINKS.get(s.law, ())])
        pts = np.unique(np.concatenate(brk))
        pieces = []
        for a, b in zip(pts[:-1], pts[1:]):
            n = max(1, int(math.ceil((b - a) / _ARC_PANEL)))
            pieces.append(a + (b - a) * np.arange(n) / n)
        starts = np.concatenate(pieces + [[self._length]])
        a, b = starts[:-1], starts[1:]
        self._arc_starts = a
        self._arc_v = self._piece_index(self._v_start, a)
        self._arc_c = self._piece_index(self._c_start, a)
        self._arc_cum = np.zeros(a.size)
        ds = self._arc_kernel(b, np.arange(a.size))
        self._arc_cum = np.concatenate([[0.0], np.cumsum(ds)])[:-1]
        self._arc_total = float(np.sum(ds))

    def _arc_kernel(self, u: NDArray[np.float64], piece: NDArray[np.int64]) -> NDArray:
        v, c = self._v, self._c
        out = np.empty(u.size)
        K._arc_length(
            u, piece, self._arc_starts, self._arc_cum, self._arc_v, self._arc_c,
            self._v_start, v["g0"], v["c"], self._c_start, c["length"], c["d0"], c["d1"],
            c["law"], _GL_ARC[0], _GL_ARC[1], out,
        )
        return out

    def _build_lookup(self) -> None:
        """Uniform-cell tables bracketing the segment of a station in each layout (for the
        fused kernel :func:`track._kernels._placement`): cell ``c`` of width ``length / n``
        (``n = 4 x`` the segment count) lies in segments ``lo[c] .. hi[c]``."""
        tabs, inv = [], []
        L = self._length
        for starts in (self._h_start, self._v_start, self._c_start):
            n = 4 * starts.size
            edges = np.arange(n + 1) * (L / n)
            margin = 1e-9 * max(1.0, L)
            lo = self._piece_index(starts, np.maximum(edges[:-1] - margin, 0.0))
            hi = self._piece_index(starts, edges[1:] + margin)
            tabs.append((starts, lo, hi))
            inv.append(n / L)
        self._lookup = tabs
        self._inv_cell = np.array(inv)

    def _fused(
        self, u: NDArray[np.float64], frame: NDArray | None, point: NDArray | None
    ) -> None:
        """Frames (m, 3, 3) and/or points (m, 3) at validated stations into the given arrays
        (views of a placement allowed) by one fused kernel, then the Fresnel plan positions
        of clothoid stations (scipy) into ``point``."""
        h, v, c = self._h_arrays, self._v, self._c
        (hs, hlo, hhi), (vs, vlo, vhi), (cs, clo, chi) = self._lookup
        m = u.size if point is not None else 0
        fi = np.empty(m, np.int64)
        fg = np.empty(m, np.int64)
        fs = np.empty(m)
        dummy3 = np.empty((1, 3, 3))
        dummy = np.empty((1, 3))
        # the kernel takes C-contiguous outputs (a strided view would compile it a second
        # time, for layout 'A'); a view is filled through a contiguous copy
        fr = frame if frame is None or frame.flags.c_contiguous else np.empty(frame.shape)
        pt = point if point is None or point.flags.c_contiguous else np.empty(point.shape)
        nf = K._placement(
            u, frame is not None, point is not None,
            hs, hlo, hhi, h["types"], h["length"], h["x0"], h["y0"], h["psi0"], h["xe"],
            h["ye"], h["psie"], h["k0"], h["k1"], h["law"], h["pan_ptr"], h["pan_n"],
            h["pan_x"], h["pan_y"], _GL_PANEL[0], _GL_PANEL[1], _GL_CUBIC[0], _GL_CUBIC[1],
            TOL.cubic_newton_abs, TOL.cubic_newton_maxiter,
            vs, vlo, vhi, v["z0"], v["g0"], v["c"],
            cs, clo, chi, c["length"], c["d0"], c["d1"], c["law"],
            self._inv_cell, 1.0 / self._b,
            dummy3 if fr is None else fr, dummy if pt is None else pt,
            fi, fg, fs,
        )
        if fr is not frame:
            frame[...] = fr
        if pt is not point:
            point[...] = pt
        if nf:
            i, g = fi[:nf], fg[:nf]
            lx, ly = self._fresnel_eval(g, fs[:nf])
            cp, sp = np.cos(h["psi0"][g]), np.sin(h["psi0"][g])
            point[i, 0] = h["x0"][g] + cp * lx - sp * ly
            point[i, 1] = h["y0"][g] + sp * lx + cp * ly

    def _merge_joints(self, j: NDArray[np.float64]) -> NDArray[np.float64]:
        """Drop joints closer than the joint tolerance to the previous one (float round-off of
        the layouts' cumulative lengths); 0 and the length are kept."""
        tol = TOL.joint_merge_rel * self._length + TOL.joint_merge_abs
        keep = [0.0]
        for x in j[1:]:
            if x - keep[-1] > tol:
                keep.append(float(x))
        if self._length - keep[-1] <= tol:
            keep[-1] = self._length
        else:  # pragma: no cover - the length is always among the joints
            keep.append(self._length)
        return np.array(keep)

    @staticmethod
    def _piece_index(starts: NDArray, u: NDArray) -> NDArray[np.int64]:
        return np.clip(np.searchsorted(starts, u, side="right") - 1, 0, starts.size - 1)

    def _check_joints(self) -> None:
        segs = self._h_segments
        for i in range(1, len(segs)):
            u = float(self._h_start[i])
            kink = float(self._h_arrays["psi0"][i] - self._h_chain_psi[i])
            if kink != 0.0:
                warnings.warn(
                    f"horizontal joint {i} at station {plain(u)}: the given start heading of "
                    f"{type(segs[i]).__name__} {i} kinks the alignment by {kink:+.6g} rad",
                    ContinuityWarning, stacklevel=3,
                )
            k_left = self._curv_end(i - 1)
            k_right = segs[i].k_start
            tol = TOL.curvature_abs + TOL.curvature_rel * max(abs(k_left), abs(k_right))
            if abs(k_right - k_left) <= tol or not self._check_curvature:
                continue
            left, right = segs[i - 1], segs[i]
            note = ""
            if isinstance(left, Spiral) and left.law == "cubic_parabola":
                note = (f"; the cubic parabola's end curvature is not its nominal k_end "
                        f"{plain(left.k_end)} 1/m")
            warnings.warn(
                f"horizontal joint {i} at station {plain(u)}: curvature jumps from {plain(k_left)} 1/m "
                f"(end of {type(left).__name__} {i - 1}) to {plain(k_right)} 1/m (start of "
                f"{type(right).__name__} {i}), by {k_right - k_left:+.6g} 1/m{note}",
                CurvatureJumpWarning, stacklevel=3,
            )
        v = self._v_list
        for i in range(1, len(v)):
            g_left, g_right = v[i - 1].grade_end, v[i].grade_start
            if abs(g_right - g_left) <= TOL.grade_abs:
                continue
            u = float(self._v_start[i])
            ends = ("; the vertical list ends there and the rest is level"
                    if i == self._v_user else "")
            gap = self._rail_gap_at_grade_jump(u, g_left, g_right)
            if gap > TOL.cant_abs:
                d = self._cant(np.array([u]))[0]
                warnings.warn(
                    f"vertical joint {i} at station {plain(u)}: grade jumps from {plain(g_left)} to "
                    f"{plain(g_right)} under cant (rail heads left {plain(float(d[0]))} m, right "
                    f"{plain(float(d[1]))} m): the track frame turns about a banked lateral axis and "
                    f"each rail is torn apart by a gap of {gap:.6g} m along the track{ends}; "
                    "give a vertical curve there (rails cannot be meshed across the gap)",
                    RailGapWarning, stacklevel=3,
                )
            else:
                warnings.warn(
                    f"vertical joint {i} at station {plain(u)}: grade jumps from {plain(g_left)} to "
                    f"{plain(g_right)} (a kink in the profile{ends})",
                    ContinuityWarning, stacklevel=3,
                )

    def _rail_gap_at_grade_jump(self, u: float, g_left: float, g_right: float) -> float:
        r"""Gap (m) that a grade jump at station ``u`` opens in each rail under the cant there.

        :math:`r_{L,R} = R \pm \frac b2 j` with :math:`j` of the track frame; at a grade jump
        :math:`\Delta\theta = \arctan g_+ - \arctan g_-` (cant continuous, :math:`\sin\phi =
        (D_L - D_R)/b`) the lateral axis turns by :math:`|\Delta j| = 2 |\sin\phi|
        |\sin(\Delta\theta/2)|`, so each rail jumps by
        :math:`b |\sin\phi| |\sin(\Delta\theta/2)|` along the track. Zero without cant.
        """
        d = self._cant(np.array([float(u)]))[0]
        sphi = (float(d[0]) - float(d[1])) / self._b
        dtheta = math.atan(g_right) - math.atan(g_left)
        return self._b * abs(sphi) * abs(math.sin(0.5 * dtheta))

    def _curv_end(self, g: int) -> float:
        s = self._h_segments[g]
        if isinstance(s, Spiral) and s.law == "cubic_parabola":
            _, _, _, k, _ = self._horizontal(
                np.array([self._h_start[g] + s.length]), np.array([g])
            )
            return float(k[0])
        return s.k_end

    # ------------------------------------------------------------------ internals

    def _stations(self, u: ArrayLike) -> tuple[NDArray[np.float64], tuple[int, ...]]:
        flat, shape = station_array(u)
        tol = TOL.station_rel * self._length + TOL.station_abs
        out = (flat < -tol) | (flat > self._length + tol)
        if np.any(out):
            raise StationError(
                f"station {plain(float(flat[out][0]))} m is outside the alignment "
                f"[0, {plain(self._length)}] m"
            )
        return np.clip(flat, 0.0, self._length), shape

    def _horizontal(
        self, u: NDArray[np.float64], seg: NDArray[np.int64] | None = None
    ) -> tuple[NDArray, ...]:
        """x, y, psi, kappa, dkappa/du at validated stations (segment indices optional)."""
        if seg is None:
            seg = self._piece_index(self._h_start, u)
        h = self._h_arrays
        s = u - self._h_start[seg]
        m = u.size
        x = np.empty(m)
        y = np.empty(m)
        psi = np.empty(m)
        k = np.empty(m)
        dk = np.empty(m)
        K._horizontal(
            s, seg, h["types"], h["length"], h["x0"], h["y0"], h["psi0"], h["xe"], h["ye"],
            h["psie"], h["k0"], h["k1"],
            h["law"], h["pan_ptr"], h["pan_n"], h["pan_x"], h["pan_y"],
            _GL_PANEL[0], _GL_PANEL[1], _GL_CUBIC[0], _GL_CUBIC[1],
            TOL.cubic_newton_abs, TOL.cubic_newton_maxiter, x, y, psi, k, dk,
        )
        sel = np.flatnonzero(h["types"][seg] == K._T_FRESNEL)
        if sel.size:
            g = seg[sel]
            lx, ly = self._fresnel_eval(g, s[sel])
            c, sn = np.cos(h["psi0"][g]), np.sin(h["psi0"][g])
            x[sel] = h["x0"][g] + c * lx - sn * ly
            y[sel] = h["y0"][g] + sn * lx + c * ly
        return x, y, psi, k, dk

    def _vertical(
        self, u: NDArray[np.float64], seg: NDArray[np.int64] | None = None
    ) -> tuple[NDArray, NDArray, NDArray]:
        """Gradient-line height z, grade g and dg/du."""
        if seg is None:
            seg = self._piece_index(self._v_start, u)
        v = self._v
        z = np.empty(u.size)
        g = np.empty(u.size)
        dg = np.empty(u.size)
        K._vertical(u, seg, self._v_start, v["z0"], v["g0"], v["c"], z, g, dg)
        return z, g, dg

    def _cant(
        self, u: NDArray[np.float64], der: int = 0, seg: NDArray[np.int64] | None = None
    ) -> NDArray[np.float64]:
        """Rail head elevations (m, 2) or their der-th station derivative."""
        if seg is None:
            seg = self._piece_index(self._c_start, u)
        c = self._c
        out = np.empty((u.size, 2))
        K._cant(u, seg, self._c_start, c["length"], c["d0"], c["d1"], c["law"], der, out)
        return out

    def _speed(
        self, u: NDArray[np.float64], seg_v: NDArray[np.int64] | None = None,
        seg_c: NDArray[np.int64] | None = None,
    ) -> NDArray[np.float64]:
        """|dR/du| of the centreline."""
        _, g, _ = self._vertical(u, seg_v)
        dm = self._cant(u, 1, seg_c).mean(axis=1)
        return np.sqrt(1.0 + (g + dm) ** 2)

    @staticmethod
    def _shape(a: NDArray, shape: tuple[int, ...], tail: tuple[int, ...]) -> NDArray:
        return a.reshape(shape + tail)

    # ------------------------------------------------------------------ public API

    @property
    def length(self) -> float:
        """Horizontal length (the last station) in m."""
        return self._length

    @property
    def rail_head_distance(self) -> float:
        """Rail head distance :math:`b` in m."""
        return self._b

    @property
    def horizontal(self) -> tuple[Horizontal, ...]:
        """The horizontal segments as given."""
        return self._h_segments

    @property
    def vertical(self) -> tuple[Vertical, ...]:
        """The vertical segments as given (without the level padding)."""
        return self._v_segments

    @property
    def cant_segments(self) -> tuple[Cant, ...]:
        """The cant segments as given (without the zero padding)."""
        return self._c_segments

    @property
    def start(self) -> NDArray[np.float64]:
        """Start point (3,) of the gradient line."""
        return self._start.copy()

    @property
    def heading(self) -> float:
        """Start heading in rad."""
        return self._heading0

    @property
    def joints(self) -> NDArray[np.float64]:
        """Sorted stations (n,) where any segment starts or ends, including 0 and the length."""
        return self._joints.copy()

    @property
    def horizontal_starts(self) -> NDArray[np.float64]:
        """(n, 4) station, x, y, heading at the start of every horizontal segment."""
        h = self._h_arrays
        return np.column_stack([self._h_start, h["x0"], h["y0"], h["psi0"]])

    def segments_at(self, u: ArrayLike) -> NDArray[np.int64]:
        """Indices of the horizontal, vertical and cant segments at stations.

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.

        Returns
        -------
        (m, 3) int
            Index in the given horizontal, vertical and cant lists; -1 where the vertical or
            cant list has ended (level, no cant).
        """
        uu, shape = self._stations(u)
        h = self._piece_index(self._h_start, uu)
        v = self._piece_index(self._v_start, uu)
        c = self._piece_index(self._c_start, uu)
        v = np.where(v >= self._v_user, -1, v)
        c = np.where(c >= self._c_user, -1, c)
        return self._shape(np.column_stack([h, v, c]), shape, (3,))

    def position(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        r"""Centreline point :math:`R(u)` or its station derivative :math:`d^k R / du^k`.

        Parameters
        ----------
        u : (m,) float or float
            Stations in m, in ``[0, length]``.
        der : int
            Derivative order 0..3.

        Returns
        -------
        (m, 3) float or (3,) float

        Notes
        -----
        :math:`R = (x, y, z_g + \bar D)` with :math:`\bar D = (D_L + D_R)/2`;
        :math:`R' = (\cos\psi, \sin\psi, g + \bar D')`,
        :math:`R'' = (-\kappa\sin\psi, \kappa\cos\psi, g' + \bar D'')`,
        :math:`R''' = (-\kappa^2\cos\psi - \kappa'\sin\psi, -\kappa^2\sin\psi + \kappa'\cos\psi,
        \bar D''')` (parabolic vertical curves have :math:`g'' = 0`).
        """
        if der not in (0, 1, 2, 3):
            raise StationError(f"position derivative order must be 0..3, got {plain(der)}")
        uu, shape = self._stations(u)
        out = np.empty((uu.size, 3))
        if der == 0:
            self._fused(uu, None, out)
            return self._shape(out, shape, (3,))
        x, y, psi, k, dk = self._horizontal(uu)
        z, g, dg = self._vertical(uu)
        dm = self._cant(uu, der).mean(axis=1)
        if der == 1:
            out[:, 0], out[:, 1], out[:, 2] = np.cos(psi), np.sin(psi), g + dm
        elif der == 2:
            out[:, 0], out[:, 1], out[:, 2] = -k * np.sin(psi), k * np.cos(psi), dg + dm
        else:
            c, s = np.cos(psi), np.sin(psi)
            out[:, 0] = -k * k * c - dk * s
            out[:, 1] = -k * k * s + dk * c
            out[:, 2] = dm
        return self._shape(out, shape, (3,))

    def euler(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        r"""Euler angles :math:`(\psi, \theta, \phi)` of the track frame or their derivatives.

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.
        der : int
            0 for the angles, 1 or 2 for their first or second derivative with respect to
            the station :math:`u`.

        Returns
        -------
        (m, 3) float or (3,) float

        Notes
        -----
        :math:`\psi' = \kappa`, :math:`\theta = \arctan g`, :math:`\theta' = g'/(1+g^2)`,
        :math:`\theta'' = g''/(1+g^2) - 2 g g'^2/(1+g^2)^2`; with :math:`\Delta = D_L - D_R`,
        :math:`\phi = \arcsin(\Delta/b)`, :math:`\phi' = \Delta'/\sqrt{b^2-\Delta^2}`,
        :math:`\phi'' = \Delta''/\sqrt{b^2-\Delta^2} + \Delta\Delta'^2/(b^2-\Delta^2)^{3/2}`.
        """
        if der not in (0, 1, 2):
            raise StationError(f"euler derivative order must be 0..2, got {plain(der)}")
        uu, shape = self._stations(u)
        _, _, psi, k, dk = self._horizontal(uu)
        _, g, dg = self._vertical(uu)
        c = self._cant(uu, 0)
        delta = c[:, 0] - c[:, 1]
        b = self._b
        out = np.empty((uu.size, 3))
        if der == 0:
            out[:, 0], out[:, 1], out[:, 2] = psi, np.arctan(g), np.arcsin(delta / b)
        else:
            d1 = self._cant(uu, 1)
            dd = d1[:, 0] - d1[:, 1]
            q = 1.0 + g * g
            r = b * b - delta * delta
            if der == 1:
                out[:, 0], out[:, 1], out[:, 2] = k, dg / q, dd / np.sqrt(r)
            else:
                d2 = self._cant(uu, 2)
                ddd = d2[:, 0] - d2[:, 1]
                out[:, 0] = dk
                out[:, 1] = -2.0 * g * dg * dg / (q * q)
                out[:, 2] = ddd / np.sqrt(r) + delta * dd * dd / r**1.5
        return self._shape(out, shape, (3,))

    def frame(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Track frames :math:`A = R_z(\psi) R_y(-\theta) R_x(\phi)`, columns (t, j, k).

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.

        Returns
        -------
        (m, 3, 3) float or (3, 3) float
            ``A[..., :, 0]`` tangent, ``A[..., :, 1]`` lateral (left), ``A[..., :, 2]`` up.
        """
        uu, shape = self._stations(u)
        out = np.empty((uu.size, 3, 3))
        self._fused(uu, out, None)
        return self._shape(out, shape, (3, 3))

    def placement(self, u: ArrayLike) -> NDArray[np.float64]:
        """Homogeneous placements (m, 4, 4): frame columns (t, j, k) and the point R.

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.

        Returns
        -------
        (m, 4, 4) float or (4, 4) float
        """
        uu, shape = self._stations(u)
        out = np.zeros((uu.size, 4, 4))
        self._fused(uu, out[:, :3, :3], out[:, :3, 3])
        out[:, 3, 3] = 1.0
        return self._shape(out, shape, (4, 4))

    def curvature(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        r"""Signed horizontal curvature :math:`\kappa = d\psi/du` (der 0) or
        :math:`d\kappa/du` (der 1), positive to the left; shape of ``u``."""
        if der not in (0, 1):
            raise StationError(f"curvature derivative order must be 0 or 1, got {plain(der)}")
        uu, shape = self._stations(u)
        _, _, _, k, dk = self._horizontal(uu)
        return (k if der == 0 else dk).reshape(shape)

    def grade(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""Grade :math:`g = dz_g/du = \tan\theta` of the gradient line; shape of ``u``."""
        uu, shape = self._stations(u)
        return self._vertical(uu)[1].reshape(shape)

    def height(self, u: ArrayLike) -> NDArray[np.float64]:
        """Height :math:`z_g(u)` of the gradient line in m (before any cant lift); shape of u."""
        uu, shape = self._stations(u)
        return self._vertical(uu)[0].reshape(shape)

    def cant(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Rail head elevations (left, right) over the gradient line, or station derivatives.

        Parameters
        ----------
        u : (m,) float or float
            Stations in m.
        der : int
            Derivative order 0..3.

        Returns
        -------
        (m, 2) float or (2,) float
        """
        if der not in (0, 1, 2, 3):
            raise StationError(f"cant derivative order must be 0..3, got {plain(der)}")
        uu, shape = self._stations(u)
        return self._shape(self._cant(uu, der), shape, (2,))

    def arc_length(self, u: ArrayLike) -> NDArray[np.float64]:
        r"""3D arc length :math:`s(u) = \int_0^u |R'(v)| dv` of the centreline; shape of ``u``.

        Gauss-Legendre (16 points) on panels of at most 100 m between the vertical and cant
        joints (where the integrand is smooth), precomputed at construction.
        """
        uu, shape = self._stations(u)
        p = self._piece_index(self._arc_starts, uu)
        return self._arc_kernel(uu, p).reshape(shape)

    @property
    def arc_length_total(self) -> float:
        """3D arc length of the whole centreline in m."""
        return self._arc_total

    def station_at(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""Station :math:`u` at a 3D centreline arc length :math:`s` (inverse of
        :meth:`arc_length`); shape of ``s``.

        Newton iteration :math:`u \leftarrow u - (s(u) - s)/|R'(u)|` from
        :math:`u = s L / S`, converged to 1e-12 m.

        Raises
        ------
        StationError
            ``s`` outside ``[0, arc_length_total]`` or NaN.
        """
        flat, shape = station_array(s, "arc length")
        tol = TOL.station_rel * self._arc_total + TOL.station_abs
        bad = ~((flat >= -tol) & (flat <= self._arc_total + tol))
        if np.any(bad):
            raise StationError(
                f"arc length {plain(float(flat[bad][0]))} m is outside [0, {plain(self._arc_total)}] m"
            )
        target = np.clip(flat, 0.0, self._arc_total)
        u = target * (self._length / self._arc_total)
        for _ in range(TOL.cubic_newton_maxiter):
            step = (self.arc_length(u) - target) / self._speed(u)
            u = np.clip(u - step, 0.0, self._length)
            if np.max(np.abs(step), initial=0.0) <= 1e-12 * max(1.0, self._length):
                break
        return u.reshape(shape)

    def joint_continuity(
        self, u_joint: float | None = None
    ) -> JointContinuity | tuple[JointContinuity, ...]:
        """Compare the one-sided limits of position, frame and derivatives at a joint.

        Parameters
        ----------
        u_joint : float, optional
            A station of :attr:`joints` (within the station tolerance); all joints if omitted.

        Returns
        -------
        JointContinuity or tuple of JointContinuity
            At the ends of the alignment both sides are the one segment there (continuous).

        Raises
        ------
        StationError
            If ``u_joint`` is not a joint.
        """
        if u_joint is None:
            return tuple(self.joint_continuity(float(u)) for u in self._joints)
        u = _finite_station(u_joint)
        i = int(np.argmin(np.abs(self._joints - u)))
        tol = max(
            TOL.joint_merge_rel * self._length + TOL.joint_merge_abs,
            TOL.station_rel * self._length + TOL.station_abs,
        )
        if abs(self._joints[i] - u) > tol:
            raise StationError(
                f"station {plain(u_joint)} m is not a joint; joints are {self._joints.tolist()}"
            )
        uj = np.array([self._joints[i]] * 2)
        sides = []
        for starts in (self._h_start, self._v_start, self._c_start):
            near = int(np.argmin(np.abs(starts - uj[0])))
            if abs(starts[near] - uj[0]) <= tol:
                sides.append(np.array([max(near - 1, 0), near]))
            else:
                sides.append(np.repeat(self._piece_index(starts, uj[:1]), 2))
        x, y, psi, k, dk = self._horizontal(uj, sides[0])
        z, g, dg = self._vertical(uj, sides[1])
        d0 = self._cant(uj, 0, sides[2])
        d1 = self._cant(uj, 1, sides[2])
        d2 = self._cant(uj, 2, sides[2])
        pos = np.column_stack([x, y, z + d0.mean(axis=1)])
        A = np.empty((2, 3, 3))
        K._frames(psi, g, (d0[:, 0] - d0[:, 1]) / self._b, A)
        rail_l = pos + 0.5 * self._b * A[:, :, 1]
        rail_r = pos - 0.5 * self._b * A[:, :, 1]
        jumps = {
            "position": float(np.linalg.norm(pos[1] - pos[0])),
            "heading": float(abs(psi[1] - psi[0])),
            "curvature": float(abs(k[1] - k[0])),
            "curvature_rate": float(abs(dk[1] - dk[0])),
            "grade": float(abs(g[1] - g[0])),
            "vertical_curvature": float(abs(dg[1] - dg[0])),
            "cant": float(np.max(np.abs(d0[1] - d0[0]))),
            "cant_rate": float(np.max(np.abs(d1[1] - d1[0]))),
            "cant_acceleration": float(np.max(np.abs(d2[1] - d2[0]))),
            "rail_left": float(np.linalg.norm(rail_l[1] - rail_l[0])),
            "rail_right": float(np.linalg.norm(rail_r[1] - rail_r[0])),
        }
        scale = {
            "position": max(1.0, float(np.max(np.abs(pos)))),
            "heading": max(1.0, float(np.max(np.abs(psi)))),
            "curvature": float(np.max(np.abs(k))),
            "curvature_rate": float(np.max(np.abs(dk))),
            "grade": float(np.max(np.abs(g))),
            "vertical_curvature": float(np.max(np.abs(dg))),
            "cant": float(np.max(np.abs(d0))),
            "cant_rate": float(np.max(np.abs(d1))),
            "cant_acceleration": float(np.max(np.abs(d2))),
        }
        cont = {
            key: jumps[key] <= TOL.derivative_abs + TOL.derivative_rel * scale[key]
            for key in scale
        }
        for key in ("rail_left", "rail_right"):
            cont[key] = jumps[key] <= TOL.cant_abs
        return JointContinuity(station=float(uj[0]), jumps=jumps, continuous=cont)

    def __repr__(self) -> str:
        return (
            f"Alignment(length={plain(self._length)}, horizontal={len(self._h_segments)} segments, "
            f"vertical={len(self._v_segments)}, cant={len(self._c_segments)}, "
            f"rail_head_distance={plain(self._b)})"
        )


def _panel_multiple(law: str) -> int:
    """Smallest panel count m such that every kink of ``law`` (:data:`track.transitions.KINKS`)
    lies on a boundary of m, 2m, ... uniform panels."""
    m = 1
    for xi in transitions.KINKS.get(law, ()):
        den = Fraction(xi).limit_denominator(1000)
        if abs(float(den) - xi) > 1e-15:
            raise SegmentError(f"kink {plain(xi)} of law {plain(law)} is not a simple fraction")
        m = math.lcm(m, den.denominator)
    return m


def _describe(u: object, limit: int = 80) -> str:
    text = repr(u)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def station_array(u: object, what: str = "station") -> tuple[NDArray[np.float64], tuple[int, ...]]:
    """Validate stations (or other real parameters): a flat float64 array and the input shape.

    Parameters
    ----------
    u : float or array_like of float
        Real numbers (int, float or numpy real scalars/arrays), finite.
    what : str
        Name used in the error message.

    Raises
    ------
    StationError
        ``None``, strings, booleans, complex numbers, ragged or non-numeric sequences, NaN or
        inf; the message names the first offending value.
    """
    if u is None:
        raise StationError(f"{what} must be a real number or an array of them, got None")
    try:
        raw = np.asarray(u)
    except (TypeError, ValueError) as exc:  # ragged sequences
        raise StationError(
            f"{what} must be a real number or a regular array of them, got {_describe(u)} "
            f"({exc})"
        ) from None
    kind = raw.dtype.kind
    if kind in "iuf":
        arr = raw.astype(np.float64, copy=False)
    else:
        found, bad, text = False, None, None
        for v in raw.flat:
            v = v.item() if isinstance(v, np.generic) else v
            if isinstance(v, (str, bytes)):
                try:
                    float(v)
                except ValueError:
                    found, bad = True, v
                    break
                text = v if text is None else text  # a number as text: still refused
            elif isinstance(v, bool) or not isinstance(v, (int, float)):
                found, bad = True, v
                break
        if not found and text is not None:
            found, bad = True, text
        if found or kind != "O":
            kind_name = type(bad).__name__
            raise StationError(
                f"{what} must be a real number, got {kind_name} {plain(bad)}"
                + (f" in {_describe(u)}" if raw.ndim else "")
            )
        arr = raw.astype(np.float64)
    flat = arr.reshape(-1)
    finite = np.isfinite(flat)
    if not np.all(finite):
        i = int(np.flatnonzero(~finite)[0])
        where = f" (index {i})" if arr.ndim else ""
        raise StationError(f"{what} must be finite, got {plain(float(flat[i]))}{where}")
    return flat, arr.shape


def _finite_station(u: object) -> float:
    try:
        v = float(u)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise StationError(f"station must be a real number, got {plain(u)}") from None
    if not math.isfinite(v):
        raise StationError(f"station must be finite, got {plain(u)}")
    return v
