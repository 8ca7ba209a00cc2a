r"""Segments of the three layouts of an alignment: horizontal :class:`Line`, :class:`Arc`,
:class:`Spiral`; vertical :class:`Grade`, :class:`VerticalCurve`; :class:`Cant`.

Plain validated records (frozen dataclasses, SI units); :class:`track.alignment.Alignment`
chains them. Horizontal segments follow IFC 4.3 ``IfcAlignmentHorizontalSegment`` (signed
curvature, positive to the left), vertical ones ``IfcAlignmentVerticalSegment`` (grade over the
horizontal distance), cant ones ``IfcAlignmentCantSegment`` (rail head elevations).

Examples
--------
>>> from track.segments import Arc, Line, Spiral
>>> Spiral(100.0, 0.0, 1 / 300, law="bloss").law
'bloss'
>>> Arc(50.0, -1 / 250).k_end
-0.004
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Union

import numpy as np

from track import transitions
from track.errors import CantError, SegmentError, plain

__all__ = [
    "real_number",
    "real_array",
    "Line",
    "Arc",
    "Spiral",
    "Grade",
    "VerticalCurve",
    "Cant",
    "Horizontal",
    "Vertical",
    "HORIZONTAL_SPIRAL_LAWS",
]

#: laws accepted by :class:`Spiral` (canonical names; aliases of :mod:`track.transitions` work).
HORIZONTAL_SPIRAL_LAWS: tuple[str, ...] = transitions.HORIZONTAL_LAWS + ("cubic_parabola",)


# --------------------------------------------------------------------------- validation


def real_number(name: str, value: object, where: str, error: type = SegmentError) -> float:
    """``value`` as a float if it is a real number (int, float, numpy integer or floating
    scalar, 0-d real array); ``bool``, ``None``, strings (numeric ones too) and complex numbers
    raise ``error`` naming ``name`` and the value (the type rule of :mod:`track.errors`)."""
    ok = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
    if not ok and isinstance(value, np.ndarray) and value.ndim == 0:
        ok = value.dtype.kind in "iuf"
    if not ok:
        raise error(f"{where}: {name} must be a real number, got {type(value).__name__}"
                    f" {plain(value)}")
    try:
        return float(value)  # type: ignore[arg-type]
    except OverflowError:
        raise error(f"{where}: {name} = {plain(value)} is too large for a float") from None


def real_array(name: str, value: object, error: type = SegmentError,
               finite: bool = True) -> np.ndarray:
    """``value`` as a float64 array if it is a real number or a regular array of them; the
    type rule of :func:`real_number` per entry (``bool``, ``None``, strings, complex numbers,
    ragged lists refused), NaN always refused, infinities unless ``finite=False``; the error
    names ``name``, the first offending value and its index."""
    if value is None or isinstance(value, (str, bytes)):
        raise error(f"{name} must be a real number or an array of them, got"
                    f" {type(value).__name__} {plain(value)}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged sequences
        raise error(f"{name} must be a real number or a regular array of them, got"
                    f" {plain(value)} ({exc})") from None
    if raw.dtype.kind not in "iuf":
        bad = next((v for v in raw.flat if isinstance(v, (bool, np.bool_, str, bytes, complex,
                                                           np.complexfloating))
                    or v is None or not isinstance(v, numbers.Real)), None)
        if bad is not None or raw.dtype.kind != "O":
            if bad is None and raw.size:
                bad = raw.flat[0]
            raise error(f"{name} must be real numbers, got {type(bad).__name__} {plain(bad)}"
                        + (f" in {plain(value)}" if raw.ndim else ""))
    try:
        arr = raw.astype(np.float64)
    except OverflowError:
        raise error(f"{name}: {plain(value)} is too large for a float") from None
    flat = arr.reshape(-1)
    bad = np.isnan(flat) if not finite else ~np.isfinite(flat)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        where = f" (index {i})" if arr.ndim else ""
        raise error(f"{name} must be {'finite' if finite else 'a number, not NaN'}, got"
                    f" {float(flat[i])!r}{where}")
    return arr


def _finite(name: str, value: object, where: str) -> float:
    v = real_number(name, value, where)
    if not math.isfinite(v):
        raise SegmentError(f"{where}: {name} must be finite, got {plain(v)}")
    return v


def _positive(name: str, value: object, where: str) -> float:
    v = _finite(name, value, where)
    if v <= 0.0:
        raise SegmentError(f"{where}: {name} must be > 0, got {plain(v)}")
    return v


#: shortest segment (m): shorter ones (subnormal lengths included) would overflow the
#: per-length rates of change (grade rate, cant rate, curvature rate).
MIN_LENGTH = 1e-9
#: steepest grade (rise over run, about 84 degrees) a vertical segment may state.
MAX_GRADE = 10.0


def _length(value: object, where: str) -> float:
    v = _positive("length", value, where)
    if v < MIN_LENGTH:
        raise SegmentError(f"{where}: length {v!r} m is shorter than {MIN_LENGTH:g} m")
    return v


def _grade(name: str, value: object, where: str) -> float:
    v = _finite(name, value, where)
    if abs(v) > MAX_GRADE:
        raise SegmentError(f"{where}: {name} {v!r} is steeper than {MAX_GRADE:g} (rise over"
                           " run)")
    return v


# --------------------------------------------------------------------------- horizontal


@dataclass(frozen=True)
class Line:
    """Straight horizontal segment (tangent track).

    Parameters
    ----------
    length : float
        Horizontal length in m, > 0.
    """

    length: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _length(self.length, "Line"))

    @property
    def k_start(self) -> float:
        """Curvature at the start (0)."""
        return 0.0

    @property
    def k_end(self) -> float:
        """Curvature at the end (0)."""
        return 0.0


@dataclass(frozen=True)
class Arc:
    """Circular arc of constant signed curvature.

    Parameters
    ----------
    length : float
        Arc length in m, > 0.
    curvature : float
        Signed curvature 1/R in 1/m, positive for a left-hand (counter-clockwise) curve, != 0.
    """

    length: float
    curvature: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _length(self.length, "Arc"))
        k = _finite("curvature", self.curvature, "Arc")
        if k == 0.0:
            raise SegmentError("Arc: curvature must be != 0 (use Line for tangent track), got 0")
        object.__setattr__(self, "curvature", k)

    @property
    def k_start(self) -> float:
        """Curvature at the start."""
        return self.curvature

    @property
    def k_end(self) -> float:
        """Curvature at the end."""
        return self.curvature


@dataclass(frozen=True)
class Spiral:
    r"""Transition curve from curvature ``k_start`` to ``k_end``.

    Parameters
    ----------
    length : float
        Arc length in m, > 0.
    k_start, k_end : float
        Signed curvatures (1/m, positive to the left) at the start and the end.
    law : str
        A law of :mod:`track.transitions` (``"clothoid"``/``"linear"``, ``"bloss"``,
        ``"cosine"``, ``"sine"``, ``"helmert"``/``"biquadratic"``, ``"viennese"``):
        :math:`\kappa(s) = \kappa_s + (\kappa_e - \kappa_s) f(s/L)`; or ``"cubic_parabola"``.

    Notes
    -----
    The cubic parabola is the curve :math:`y = x^3 / (6 R L)` in the local tangent frame at
    its tangent point (IFC 4.3 ``IfcAlignmentHorizontalSegmentTypeEnum.CUBIC``, ``IfcPolynomialCurve``) with :math:`L` =
    ``length``, cut at arc length :math:`L`. Entering a curve (``k_start == 0``) the tangent
    point is the start and :math:`1/R` = ``k_end``; leaving one (``k_end == 0``) it is the
    mirror image, measured backwards from the tangent point at the end, with :math:`1/R` =
    ``k_start``. Its curvature is not linear in :math:`s`, and at the curved end it is not
    exactly :math:`1/R` (about 4 % less for R = 300 m, L = 100 m).
    """

    length: float
    k_start: float
    k_end: float
    law: str = "clothoid"

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _length(self.length, "Spiral"))
        object.__setattr__(self, "k_start", _finite("k_start", self.k_start, "Spiral"))
        object.__setattr__(self, "k_end", _finite("k_end", self.k_end, "Spiral"))
        name = self.law
        if isinstance(name, str) and name.strip().lower().replace("-", "_").replace(
            " ", "_"
        ) in ("cubic_parabola", "cubicparabola", "cubic"):
            if (self.k_start == 0.0) == (self.k_end == 0.0):
                raise SegmentError(
                    "Spiral(law='cubic_parabola') needs exactly one of k_start, k_end to be 0 "
                    "(it starts or ends on tangent track), got "
                    f"k_start={plain(self.k_start)}, k_end={plain(self.k_end)}"
                )
            object.__setattr__(self, "law", "cubic_parabola")
            return
        object.__setattr__(
            self, "law", transitions.canonical_law(name, transitions.HORIZONTAL_LAWS)
        )


Horizontal = Union[Line, Arc, Spiral]


# --------------------------------------------------------------------------- vertical


@dataclass(frozen=True)
class Grade:
    """Constant grade (rise over horizontal run, dimensionless; 0.01 is 1 %).

    Parameters
    ----------
    length : float
        Horizontal length in m, > 0.
    grade : float
        :math:`\\tan\\theta`, positive uphill.
    """

    length: float
    grade: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _length(self.length, "Grade"))
        object.__setattr__(self, "grade", _grade("grade", self.grade, "Grade"))

    @property
    def grade_start(self) -> float:
        """Grade at the start."""
        return self.grade

    @property
    def grade_end(self) -> float:
        """Grade at the end."""
        return self.grade


@dataclass(frozen=True)
class VerticalCurve:
    r"""Parabolic vertical curve, grade linear in the horizontal distance.

    :math:`z(x) = z_0 + g_1 x + (g_2 - g_1) x^2 / (2 L_v)`; vertical radius
    :math:`R_v \approx L_v / |g_2 - g_1|` (IFC 4.3 ``IfcAlignmentVerticalSegmentTypeEnum.PARABOLICARC``).

    Parameters
    ----------
    length : float
        Horizontal length :math:`L_v` in m, > 0.
    grade_start, grade_end : float
        Grades :math:`g_1, g_2` (dimensionless).
    """

    length: float
    grade_start: float
    grade_end: float

    def __post_init__(self) -> None:
        w = "VerticalCurve"
        object.__setattr__(self, "length", _length(self.length, w))
        object.__setattr__(self, "grade_start", _grade("grade_start", self.grade_start, w))
        object.__setattr__(self, "grade_end", _grade("grade_end", self.grade_end, w))


Vertical = Union[Grade, VerticalCurve]


# --------------------------------------------------------------------------- cant


@dataclass(frozen=True)
class Cant:
    r"""Cant segment: rail head elevations relative to the gradient line (IFC convention).

    :math:`D(u) = D_s + (D_e - D_s) f((u - u_0)/L)` for each rail, with the blend :math:`f`
    of ``law`` (:mod:`track.transitions`).

    Parameters
    ----------
    length : float
        Horizontal length in m, > 0.
    left_start, left_end, right_start, right_end : float
        Elevations in m of the left and right rail heads.
    law : str
        ``"constant"``, ``"linear"``, ``"bloss"``, ``"cosine"``, ``"sine"``, ``"helmert"``
        (or ``"viennese"``); aliases as in :mod:`track.transitions`. ``"constant"`` needs equal
        start and end values.

    Notes
    -----
    Every law blends the elevations :math:`D` themselves. For VIENNESEBEND, IFC 4.3 is read
    by some (the ``ifc-alignment`` crate) as blending the bank angle
    :math:`\phi = \arcsin(\Delta D/b)` instead; for a 160 mm cant on :math:`b` = 1.5 m the two
    readings differ by at most 0.12 mm in :math:`\Delta D`.
    """

    length: float
    left_start: float
    left_end: float
    right_start: float
    right_end: float
    law: str = "linear"

    def __post_init__(self) -> None:
        w = "Cant"
        object.__setattr__(self, "length", _length(self.length, w))
        for name in ("left_start", "left_end", "right_start", "right_end"):
            object.__setattr__(self, name, _finite(name, getattr(self, name), w))
        law = transitions.canonical_law(self.law, transitions.CANT_LAWS)
        if law == "constant" and (
            self.left_start != self.left_end or self.right_start != self.right_end
        ):
            raise SegmentError(
                "Cant(law='constant') needs equal start and end elevations, got left "
                f"{plain(self.left_start)}->{plain(self.left_end)}, right {plain(self.right_start)}->"
                f"{plain(self.right_end)}"
            )
        object.__setattr__(self, "law", law)

    @classmethod
    def superelevation(
        cls,
        length: float,
        h_start: float,
        h_end: float,
        side: str,
        pivot: str = "centre",
        law: str = "linear",
    ) -> Cant:
        """Cant segment from a superelevation of the outer rail.

        Parameters
        ----------
        length : float
            Horizontal length in m.
        h_start, h_end : float
            Superelevation (height of the outer rail head over the inner one) in m, >= 0.
        side : {"left", "right"}
            The outer (raised) rail: ``"right"`` in a left-hand curve.
        pivot : {"centre", "inner"}
            ``"centre"``: outer rail +h/2, inner -h/2 (the gradient line stays on the
            centreline); ``"inner"``: inner rail stays, outer rises by h (LandXML
            ``insideRail``; the centreline rises by h/2).
        law : str
            Transition law.

        Returns
        -------
        Cant
        """
        h0 = _finite("h_start", h_start, "Cant.superelevation")
        h1 = _finite("h_end", h_end, "Cant.superelevation")
        if h0 < 0 or h1 < 0:
            raise CantError(
                f"Cant.superelevation: superelevation must be >= 0 (give the raised rail by "
                f"'side'), got h_start={plain(h0)}, h_end={plain(h1)}"
            )
        if side not in ("left", "right"):
            raise CantError(f"Cant.superelevation: side must be 'left' or 'right', got {plain(side)}")
        if pivot in ("centre", "center"):
            outer, inner = (h0 / 2, h1 / 2), (-h0 / 2, -h1 / 2)
        elif pivot in ("inner", "inside", "inside_rail", "insideRail"):
            outer, inner = (h0, h1), (0.0, 0.0)
        else:
            raise CantError(
                f"Cant.superelevation: pivot must be 'centre' or 'inner', got {plain(pivot)}"
            )
        left, right = (outer, inner) if side == "left" else (inner, outer)
        return cls(length, left[0], left[1], right[0], right[1], law=law)
