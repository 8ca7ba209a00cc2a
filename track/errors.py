"""Exception hierarchy of :mod:`track`.

Every error caused by bad input derives from :class:`TrackError`, itself a ``ValueError``; the
message names the offending value (segment index, station, file element) and what was
expected, with numbers printed plainly (:func:`plain`).

Type rule at the public boundary: numeric parameters are real numbers (``int``, ``float``,
numpy integer or floating scalars, real arrays where arrays are meant). ``bool``, ``None``,
complex numbers and strings are refused, numeric strings (``"5"``) included: text is read as
numbers only by the file readers, where it is the file's content.
"""

from __future__ import annotations


class TrackError(ValueError):
    """Base class of all errors raised by :mod:`track`."""


class SegmentError(TrackError):
    """A segment with an invalid definition (length <= 0, NaN, unknown law...)."""


class ContinuityError(TrackError):
    """Adjacent segments do not join (position, heading or curvature jump beyond tolerance)."""


class StationError(TrackError):
    """A station outside the alignment, NaN, or stations that are not monotonic where required."""


class CantError(TrackError):
    """Cant that is impossible (larger than the rail head distance) or badly specified."""


class UnitError(TrackError):
    """Unknown unit or a conversion outside its domain."""


class FormatError(TrackError):
    """A malformed input file (design table, LandXML, IFC); the message names the element."""


class ProfileFormatError(FormatError):
    """A malformed rail profile file."""


class GeometryError(TrackError):
    """A geometric construction that is undefined (degenerate frame, self-intersection...)."""


class LimitError(TrackError):
    """An internal table, grid or step count derived from the input would exceed a size limit
    of :data:`track._config.LIMITS` (checked before anything is allocated); the message names
    the value, the size it needs and the limit (raise it with :func:`track.set_limits`)."""


def plain(value: object) -> str:
    """``value`` for a message: numbers as plain Python numbers (``5.0``, not
    ``np.float64(5.0)``), arrays as lists, anything else by ``repr``.

    Examples
    --------
    >>> import numpy as np
    >>> plain(np.float64(5.0)), plain(np.array([1.0, 2.5])), plain("x")
    ('5.0', '[1.0, 2.5]', "'x'")
    """
    import numbers

    import numpy as np

    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, numbers.Integral):
        return repr(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, np.ndarray):
        text = repr(value.tolist())
        return text if len(text) <= 80 else text[:77] + "..."
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."
