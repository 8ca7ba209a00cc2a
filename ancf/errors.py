"""Exception hierarchy of :mod:`ancf`.

Every error caused by bad input derives from :class:`AncfError`, itself a ``ValueError``, and
its message names the offending value and what was expected.
"""

from __future__ import annotations

import numpy as np


def plain(v):
    """``v`` for a message: numpy scalars as plain numbers (``5.0``, not ``np.float64(5.0)``),
    arrays, lists and tuples as lists of them; anything else unchanged."""
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (list, tuple)):
        return type(v)(plain(x) for x in v)
    return v


class AncfError(ValueError):
    """Base class of all errors raised by :mod:`ancf` for bad input or failed computations."""


class MeshError(AncfError):
    """Invalid mesh definition: parameters, nodal vectors, shapes, joints."""


class ParameterError(AncfError):
    """A parameter outside its admissible range (NaN, negative length, unknown option...)."""


class BSplineError(AncfError):
    """A spline that cannot be converted: wrong degree, unclamped knots, bad coefficients."""


class ConvergenceError(AncfError):
    """An iterative solver did not converge; carries the last residual norm."""

    def __init__(self, message: str, residual: float | None = None, history=None):
        super().__init__(message)
        self.residual = residual
        self.history = history
