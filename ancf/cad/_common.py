"""Shared pieces of the CAD writers: the error class, input records, validation, units, names,
number formatting and the atomic file write.

Every writer turns its input into :class:`CurveData` / :class:`SurfaceData` records through
:func:`curve_records` / :func:`surface_records` (validated, Cartesian control points in metres,
full clamped knot vectors) and scales them to the file unit itself with :func:`unit`.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ancf.errors import AncfError

__all__ = ["CadError", "CadTolerances", "CAD_TOL", "Unit", "UNITS", "unit", "CurveData",
           "SurfaceData", "curve_records", "surface_records", "atomic_path", "atomic_write",
           "real_tokens"]


class CadError(AncfError):
    """Input that cannot be written to a CAD file: bad geometry, units, names or paths."""


@dataclass(frozen=True)
class CadTolerances:
    """Named tolerances of :mod:`ancf.cad` (lengths in metres)."""

    #: model resolution written to the files (IGES global parameter 19, the STEP
    #: ``distance_accuracy_value``): 1e-10 m = 1e-7 mm, OpenCascade's ``Precision::Confusion``.
    resolution: float = 1e-10
    #: two distinct knots closer than this, relative to the parameter range, are refused:
    #: CAD kernels reject (nearly) coincident distinct knots.
    knot_gap_rel: float = 1e-13
    #: mesh vertices closer than this, relative to the largest coordinate, are welded
    #: (closed seams and poles of tessellated surfaces).
    weld_rel: float = 1e-9
    #: highest degree accepted (OpenCascade's ``Geom_BSplineCurve::MaxDegree``).
    max_degree: int = 25


CAD_TOL = CadTolerances()


# ------------------------------------------------------------------------------ units
@dataclass(frozen=True)
class Unit:
    """A file length unit: IGES units flag and name (IGES 5.3, 2.2.4.3 parameters 14-15),
    STEP SI prefix (ISO 10303-41 ``si_prefix``), DXF ``$INSUNITS`` code, and the factor that
    turns metres into file units."""

    key: str
    iges_flag: int
    iges_name: str
    step_prefix: str
    dxf_insunits: int
    scale: float


UNITS = {
    "m": Unit("m", 6, "M", "$", 6, 1.0),
    "mm": Unit("mm", 2, "MM", ".MILLI.", 4, 1000.0),
}


def unit(units: object) -> Unit:
    """The :class:`Unit` named ``units`` (``"m"`` or ``"mm"``); :class:`CadError` otherwise."""
    if not isinstance(units, str) or units not in UNITS:
        raise CadError(f"units {units!r}: expected one of {sorted(UNITS)}")
    return UNITS[units]


# ------------------------------------------------------------------------------ records
@dataclass(frozen=True)
class CurveData:
    """A validated B-spline curve ready to be written.

    Attributes
    ----------
    name : str
    degree : int
    knots : (n + degree + 1,) float
        Full clamped knot vector.
    points : (n, 3) float
        Cartesian control points in metres (2D curves get ``z = 0``).
    weights : (n,) float or None
        Positive weights; ``None`` for a polynomial curve (or equal weights).
    planar_2d : bool
        The input was 2D.
    """

    name: str
    degree: int
    knots: NDArray[np.float64]
    points: NDArray[np.float64]
    weights: NDArray[np.float64] | None
    planar_2d: bool = False

    @property
    def domain(self) -> tuple[float, float]:
        p = self.degree
        return float(self.knots[p]), float(self.knots[-p - 1])


@dataclass(frozen=True)
class SurfaceData:
    """A validated tensor-product B-spline surface ready to be written.

    Attributes
    ----------
    name : str
    degree_u, degree_v : int
    knots_u, knots_v : float arrays
        Full clamped knot vectors.
    points : (nu, nv, 3) float
        Cartesian control net in metres, first index ``u``.
    weights : (nu, nv) float or None
    """

    name: str
    degree_u: int
    degree_v: int
    knots_u: NDArray[np.float64]
    knots_v: NDArray[np.float64]
    points: NDArray[np.float64]
    weights: NDArray[np.float64] | None

    @property
    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        pu, pv = self.degree_u, self.degree_v
        return ((float(self.knots_u[pu]), float(self.knots_u[-pu - 1])),
                (float(self.knots_v[pv]), float(self.knots_v[-pv - 1])))


def _is_curve(obj: object) -> bool:
    return (hasattr(obj, "t") and hasattr(obj, "c") and hasattr(obj, "k")) or (
        hasattr(obj, "spline") and hasattr(obj, "weights"))


def _is_surface(obj: object) -> bool:
    return all(hasattr(obj, a) for a in ("knots_u", "knots_v", "degree_u", "degree_v",
                                          "control"))


def _named(items: object, kind: str, test) -> list[tuple[str, object]]:
    """``[(name, object)]`` from a single object, a mapping, or a sequence of objects and
    ``(name, object)`` pairs; unnamed items are called ``f"{kind}{i}"`` (1-based)."""
    if items is None:
        return []
    if test(items):
        pairs = [(None, items)]
    elif isinstance(items, Mapping):
        pairs = list(items.items())
    elif isinstance(items, (str, bytes)) or not hasattr(items, "__iter__"):
        raise CadError(f"{kind}s: expected a {kind}, a list of {kind}s, (name, {kind}) pairs "
                       f"or a dict name -> {kind}, got {type(items).__name__}")
    else:
        pairs = []
        for it in items:
            if (isinstance(it, tuple) and len(it) == 2 and isinstance(it[0], str)
                    and not test(it)):
                pairs.append(it)
            else:
                pairs.append((None, it))
    out = []
    for i, (name, obj) in enumerate(pairs, start=1):
        if name is None:
            name = f"{kind}{i}"
        if not isinstance(name, str) or not name.strip():
            raise CadError(f"{kind} {i}: name {name!r} must be a non-empty string")
        if not test(obj):
            raise CadError(f"{kind} {name!r}: expected a {kind} object, got "
                           f"{type(obj).__name__}")
        out.append((name, obj))
    return out


def _knots(name: str, t: object, degree: object, n: int, what: str = "knots"
           ) -> tuple[NDArray[np.float64], int]:
    """Validate a clamped knot vector for ``n`` control points of degree ``degree``."""
    if isinstance(degree, bool) or int(degree) != degree:
        raise CadError(f"{name}: degree {degree!r} must be an integer")
    p = int(degree)
    if not 1 <= p <= CAD_TOL.max_degree:
        raise CadError(f"{name}: degree {p} outside 1..{CAD_TOL.max_degree}")
    t = np.asarray(t, dtype=np.float64)
    if t.ndim != 1 or t.size != n + p + 1:
        raise CadError(f"{name}: {what} have shape {t.shape}, expected ({n + p + 1},) for "
                       f"{n} control points of degree {p}")
    if n < p + 1:
        raise CadError(f"{name}: {n} control points, degree {p} needs at least {p + 1}")
    if not np.all(np.isfinite(t)):
        bad = t[~np.isfinite(t)][0]
        raise CadError(f"{name}: {what} contain the non-finite value {float(bad)}")
    d = np.diff(t)
    if np.any(d < 0):
        i = int(np.argmax(d < 0))
        raise CadError(f"{name}: {what} decrease at index {i + 1}: {float(t[i])} -> "
                       f"{float(t[i + 1])}")
    if np.any(t[: p + 1] != t[0]) or np.any(t[-p - 1:] != t[-1]):
        raise CadError(f"{name}: {what} are not clamped: the first {p + 1} values "
                       f"{t[: p + 1].tolist()} and the last {p + 1} values "
                       f"{t[-p - 1:].tolist()} must each be equal")
    span = t[-1] - t[0]
    if not span > 0:
        raise CadError(f"{name}: {what} span an empty parameter range [{float(t[0])}, "
                       f"{float(t[-1])}]")
    u, mult = np.unique(t, return_counts=True)
    if np.any(mult[1:-1] > p):
        j = int(np.argmax(mult[1:-1] > p)) + 1
        raise CadError(f"{name}: interior knot {float(u[j])} has multiplicity {int(mult[j])} "
                       f"> degree {p} (the curve would be discontinuous)")
    gap = np.diff(u)
    if np.any(gap <= CAD_TOL.knot_gap_rel * span):
        j = int(np.argmax(gap <= CAD_TOL.knot_gap_rel * span))
        raise CadError(f"{name}: distinct knots {float(u[j])} and {float(u[j + 1])} are closer "
                       f"than {CAD_TOL.knot_gap_rel} of the range: merge them")
    return t, p


def _weights(name: str, w: object, shape: tuple[int, ...]) -> NDArray[np.float64] | None:
    if w is None:
        return None
    w = np.asarray(w, dtype=np.float64)
    if w.shape != shape:
        raise CadError(f"{name}: weights have shape {w.shape}, expected {shape}")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        bad = w[~(np.isfinite(w) & (w > 0))].ravel()[0]
        raise CadError(f"{name}: weights must be positive and finite, got {float(bad)}")
    if np.all(w == w.ravel()[0]):
        return None  # equal weights: the polynomial curve
    return w


def _points(name: str, c: NDArray, what: str) -> NDArray[np.float64]:
    if not np.all(np.isfinite(c)):
        idx = tuple(int(i) for i in np.argwhere(~np.isfinite(c))[0])
        raise CadError(f"{name}: {what} {idx} is {float(c[idx])}: expected finite coordinates")
    return c


def _curve(name: str, obj: object) -> CurveData:
    if hasattr(obj, "spline") and hasattr(obj, "weights"):  # ancf.RationalBSpline
        spl = obj.spline
        homog = np.asarray(spl.c, dtype=np.float64)
        w_in = np.asarray(obj.weights, dtype=np.float64)
        if homog.ndim != 2 or w_in.shape != (homog.shape[0],):
            raise CadError(f"curve {name!r}: homogeneous points of shape {homog.shape} and "
                           f"weights of shape {w_in.shape}: expected (n, 3) and (n,)")
        w = _weights(f"curve {name!r}", w_in, (homog.shape[0],))
        wc = w_in if w is None else w
        c = homog / wc[:, None]
        t, k = spl.t, spl.k
    else:
        c = np.asarray(obj.c, dtype=np.float64)
        t, k, w = obj.t, obj.k, None
    if c.ndim != 2 or c.shape[1] not in (2, 3):
        raise CadError(f"curve {name!r}: control points of shape {c.shape}, expected (n, 3) "
                       "or (n, 2)")
    t, p = _knots(f"curve {name!r}", t, k, c.shape[0])
    _points(f"curve {name!r}", c, "control point")
    planar = c.shape[1] == 2
    if planar:
        c = np.column_stack([c, np.zeros(c.shape[0])])
    return CurveData(name, p, t, np.ascontiguousarray(c), w, planar)


def _surface(name: str, obj: object) -> SurfaceData:
    c = np.asarray(obj.control, dtype=np.float64)
    if c.ndim != 3 or c.shape[2] != 3:
        raise CadError(f"surface {name!r}: control net of shape {c.shape}, expected "
                       "(nu, nv, 3)")
    tu, pu = _knots(f"surface {name!r}", obj.knots_u, obj.degree_u, c.shape[0], "knots_u")
    tv, pv = _knots(f"surface {name!r}", obj.knots_v, obj.degree_v, c.shape[1], "knots_v")
    _points(f"surface {name!r}", c, "control point")
    w = _weights(f"surface {name!r}", getattr(obj, "weights", None), c.shape[:2])
    return SurfaceData(name, pu, pv, tu, tv, np.ascontiguousarray(c), w)


def curve_records(curves: object) -> list[CurveData]:
    """Validated :class:`CurveData` from the ``curves`` argument of the writers.

    ``curves`` is a curve, a sequence of curves or ``(name, curve)`` pairs, or a mapping
    ``name -> curve``. A curve is a ``scipy.interpolate.BSpline`` with ``c`` of shape (n, 3)
    or (n, 2) and clamped knots, or an :class:`ancf.RationalBSpline`.
    """
    return [_curve(n, o) for n, o in _named(curves, "curve", _is_curve)]


def surface_records(surfaces: object) -> list[SurfaceData]:
    """Validated :class:`SurfaceData` from the ``surfaces`` argument of the writers: objects
    with ``knots_u, knots_v, degree_u, degree_v, control (nu, nv, 3)`` and optional
    ``weights (nu, nv)`` (as :class:`ancf.BSplineSurface`), given as for
    :func:`curve_records`."""
    return [_surface(n, o) for n, o in _named(surfaces, "surface", _is_surface)]


# ------------------------------------------------------------------------------ numbers
def real_tokens(a: NDArray[np.float64]) -> list[str]:
    """Shortest round-trip decimal strings of ``a`` (flattened), always with a decimal point
    and an upper-case exponent (``1.E-07``), as IGES (5.3, 2.2.2.3) and ISO 10303-21 (6.4.2)
    want for reals."""
    out = [repr(x) for x in np.asarray(a, dtype=np.float64).ravel().tolist()]
    for i, s in enumerate(out):
        if "e" in s:
            m, e = s.split("e")
            out[i] = (m if "." in m else m + ".") + "E" + e
    return out


# ------------------------------------------------------------------------------ files
def _check_path(path: object) -> Path:
    try:
        p = Path(os.fspath(path))
    except TypeError:
        raise CadError(f"path {path!r}: expected a file path") from None
    if p.is_dir():
        raise CadError(f"path {str(p)!r} is a directory")
    if not p.parent.is_dir():
        raise CadError(f"path {str(p)!r}: the folder {str(p.parent)!r} does not exist")
    return p


@contextlib.contextmanager
def atomic_path(path: object) -> Iterator[Path]:
    """Context manager giving a temporary path beside ``path``; on success it replaces
    ``path`` (``os.replace``, atomic on one file system), on any error it is removed and
    ``path`` is left as it was."""
    p = _check_path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    os.close(fd)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600; give the file the usual mode
    try:
        yield Path(tmp)
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write(path: object, data: str | bytes) -> Path:
    """Write ``data`` (text as ASCII) to ``path`` atomically; returns the path."""
    blob = data.encode("ascii") if isinstance(data, str) else data
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(blob)
            f.flush()
            os.fsync(f.fileno())
    return Path(os.fspath(path))
