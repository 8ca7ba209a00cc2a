"""Checks at the public boundary of :mod:`ancf`: the type rule, size limits, options.

The type rule (as in :mod:`track`): numeric parameters are real numbers (``int``, ``float``,
numpy integer or floating scalars, 0-d real arrays) or regular arrays of them. ``bool``,
``None``, complex numbers, ragged lists and strings are refused, numeric strings (``"5"``)
included. Size limits (:data:`LIMITS`) bound every mesh, grid or parameter array that the
package would allocate from user numbers; they are checked before anything is allocated and
can be raised with :func:`set_limits`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from ancf.errors import AncfError, LimitError, ParameterError, plain

__all__ = ["LIMITS", "Limits", "set_limits", "real_number", "real_array", "integer", "option",
           "check_size", "check_model", "check_state", "check_mesh"]


@dataclass
class Limits:
    """Size limits checked before :mod:`ancf` allocates an array derived from user numbers.

    Adjust with :func:`set_limits`; exceeding one raises :class:`~ancf.errors.LimitError`
    naming the value and the limit.
    """

    #: most nodes of one mesh built from a count (:meth:`CableMesh.straight`) or by
    #: conversion (:func:`ancf.from_bspline`, :func:`ancf.fit`, :func:`ancf.interpolate`,
    #: :func:`ancf.to_bspline`). 10**6 nodes are 10**6 elements (a 1000 km rail at 1 m).
    max_nodes: int = 1_000_000
    #: most parameters of one evaluation call (:meth:`CableMesh.evaluate` and the geometry
    #: functions, :class:`~ancf.BSplineSurface` points and grids): 10**7 points are 240 MB of
    #: output per derivative.
    max_points: int = 10_000_000
    #: most time steps of one dynamic simulation (``t_end / dt``).
    max_steps: int = 10_000_000


#: the current limits of :mod:`ancf` (change them with :func:`set_limits`).
LIMITS = Limits()


def set_limits(**limits: int) -> dict[str, int]:
    """Change size limits of :data:`LIMITS`; returns the previous values (to restore them).

    Parameters
    ----------
    **limits : int
        ``max_nodes=...``, ``max_points=...``, ``max_steps=...`` (positive integers).

    Returns
    -------
    dict
        The previous values of the limits changed.

    Examples
    --------
    >>> import ancf
    >>> old = ancf.set_limits(max_nodes=10)
    >>> try:
    ...     ancf.CableMesh.straight(1.0, 20)
    ... except ancf.LimitError as exc:
    ...     print(exc)
    n_elements = 20 needs 21 nodes, more than the limit max_nodes = 10 (raise it with ancf.set_limits)
    >>> _ = ancf.set_limits(**old)
    """
    names = {f.name for f in fields(Limits)}
    for name, value in limits.items():
        if name not in names:
            raise ParameterError(f"unknown limit {plain(name)}; the limits are {sorted(names)}")
        integer(name, value, lo=1)
    old = {name: getattr(LIMITS, name) for name in limits}
    for name, value in limits.items():
        setattr(LIMITS, name, int(value))
    return old


def _show(v) -> str:
    """``v`` for a message: plain numbers (:func:`ancf.errors.plain`), at most 80 characters."""
    text = repr(plain(v))
    return text if len(text) <= 80 else text[:77] + "..."


def _is_real_scalar(v) -> bool:
    if isinstance(v, (bool, np.bool_)):
        return False
    if isinstance(v, numbers.Real):
        return True
    return isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iuf"


def real_number(name: str, value: object, error: type[AncfError] = ParameterError,
                finite: bool = True) -> float:
    """``value`` as a float if it is a real number (the type rule above); otherwise, or if it
    is NaN (or infinite with ``finite=True``), ``error`` naming ``name`` and the value."""
    if not _is_real_scalar(value):
        raise error(f"{name} must be a real number, got {type(value).__name__} {_show(value)}")
    try:
        f = float(value)  # type: ignore[arg-type]
    except OverflowError:
        raise error(f"{name} = {_show(value)} is too large for a float") from None
    if math.isnan(f) or (finite and math.isinf(f)):
        raise error(f"{name} must be {'finite' if finite else 'a number'}, got {f!r}")
    return f


def real_array(name: str, value: object, error: type[AncfError] = ParameterError,
               finite: bool | None = True) -> NDArray[np.float64]:
    """``value`` as a float64 array if it is a real number or a regular array of them (the
    type rule above per entry); NaN refused, infinities unless ``finite=False``; with
    ``finite=None`` values are not checked (the caller does, with its own words). The error
    names ``name``, the first offending value and its index."""
    if value is None or isinstance(value, (str, bytes)):
        raise error(f"{name} must be a real number or an array of them, got "
                    f"{type(value).__name__} {_show(value)}")
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf":
        raw = value
    else:
        try:
            raw = np.asarray(value)
        except (TypeError, ValueError) as exc:  # ragged sequences
            raise error(f"{name} must be a regular array of real numbers, got a ragged "
                        f"sequence ({exc})") from None
    if raw.dtype.kind in "iuf" and not isinstance(value, np.ndarray) and raw.ndim:
        # numpy turns a bool inside a list of numbers into 1 or 1.0: look at the entries
        flags = [isinstance(v, (bool, np.bool_)) for v in np.asarray(value, dtype=object).flat]
        if any(flags):
            i = flags.index(True)
            idx = np.unravel_index(i, raw.shape)
            raise error(f"{name} must be real numbers, got bool "
                        f"{bool(np.asarray(value, dtype=object).flat[i])} at index "
                        f"{idx[0] if len(idx) == 1 else tuple(int(j) for j in idx)}")
    if raw.dtype.kind not in "iuf":
        none = object()
        bad = none
        if raw.dtype.kind == "O" or (raw.dtype.kind in "USb" and not isinstance(value, np.ndarray)):
            obj = raw if raw.dtype.kind == "O" else np.asarray(value, dtype=object)
            bad = next((v for v in obj.flat if not _is_real_scalar(v)), none)
            if isinstance(bad, (list, tuple, np.ndarray)):
                raise error(f"{name} must be a regular array of real numbers, got a ragged "
                            f"sequence")
            if bad is not none:
                raise error(f"{name} must be real numbers, got {type(bad).__name__} {_show(bad)}"
                            f" in {_show(value)}")
        elif raw.size:
            bad = raw.flat[0].item() if raw.dtype.kind != "c" else complex(raw.flat[0])
            i = 0
            if raw.dtype.kind == "c":
                nz = np.flatnonzero(raw.reshape(-1).imag != 0)
                i = int(nz[0]) if nz.size else 0
                bad = complex(raw.reshape(-1)[i])
        else:
            bad = "empty"
        if bad is not none or raw.dtype.kind != "O":
            kind = "complex" if raw.dtype.kind == "c" else type(bad).__name__
            raise error(f"{name} must be real numbers, got {kind} {_show(bad)}"
                        + (f" (dtype {raw.dtype})" if raw.dtype.kind != "O" else ""))
    try:
        arr = np.asarray(raw, dtype=np.float64)
    except OverflowError:
        raise error(f"{name}: a value is too large for a float") from None
    if finite is None:
        return arr
    flat = arr.reshape(-1)
    bad = np.isnan(flat) if not finite else ~np.isfinite(flat)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        idx = np.unravel_index(i, arr.shape)
        where = f" at index {idx[0] if len(idx) == 1 else tuple(int(j) for j in idx)}" if arr.ndim else ""
        raise error(f"{name} is not finite: got {float(flat[i])!r}{where}")
    return arr


def integer(name: str, value: object, lo: int | None = None, hi: int | None = None,
            error: type[AncfError] = ParameterError) -> int:
    """``value`` as an int if it is an integer (a real number of integral value, not a bool)
    within ``[lo, hi]``; otherwise ``error`` naming ``name``, the value and the range."""
    if not _is_real_scalar(value):
        raise error(f"{name} must be an integer, got {type(value).__name__} {_show(value)}")
    if isinstance(value, numbers.Integral) or (isinstance(value, np.ndarray)
                                                 and value.dtype.kind in "iu"):
        i = int(value)  # type: ignore[arg-type]
    else:
        f = float(value)  # type: ignore[arg-type]
        if not math.isfinite(f) or f != math.floor(f):
            raise error(f"{name} must be an integer, got {_show(value)}")
        i = int(f)
    if (lo is not None and i < lo) or (hi is not None and i > hi):
        rng = f"{'' if lo is None else lo}..{'' if hi is None else hi}"
        raise error(f"{name} must be an integer in {rng}, got {_show(value)}")
    return i


def option(name: str, value: object, allowed, error: type[AncfError] = ParameterError):
    """``value`` if it is one of ``allowed`` (compared by equality, strings only to
    strings); otherwise ``error`` naming the value and the allowed ones."""
    allowed = tuple(allowed)
    for a in allowed:
        if type(value) is type(a) or (isinstance(a, str) is isinstance(value, str)
                                      and not isinstance(value, (bool, np.bool_))):
            try:
                if value == a:
                    return a
            except (TypeError, ValueError):
                pass
    raise error(f"{name} must be one of {', '.join(repr(a) for a in allowed)}; "
                f"got {_show(value)}")


def check_size(what: str, need: float, limit: str, value: object = None) -> int:
    """Refuse a size ``need`` (number of nodes, points or steps) above ``LIMITS.<limit>``,
    before allocation, naming ``what`` (and ``value`` it came from), the size and the
    limit; returns ``int(need)``."""
    cap = getattr(LIMITS, limit)
    if not need <= cap:  # also NaN
        src = f"{what} = {_show(value)}" if value is not None else what
        size = f"{int(need)}" if math.isfinite(need) and need < 1e18 else f"{float(need):.3g}"
        raise LimitError(f"{src} needs {size} {_unit(limit)}, more than the limit "
                         f"{limit} = {cap} (raise it with ancf.set_limits)")
    return int(need)


def _unit(limit: str) -> str:
    return {"max_nodes": "nodes", "max_points": "points", "max_steps": "steps"}.get(limit, "entries")


def check_mesh(name: str, mesh: object):
    """``mesh`` if it is a :class:`~ancf.CableMesh`; else :class:`~ancf.errors.ParameterError`
    naming the type and value."""
    from ancf.mesh import CableMesh

    if not isinstance(mesh, CableMesh):
        raise ParameterError(f"{name} must be a CableMesh, got {type(mesh).__name__} "
                             f"{_show(mesh)}")
    return mesh


def check_model(name: str, model: object):
    """``model`` if it is an :class:`~ancf.Model`; else :class:`~ancf.errors.ParameterError`
    naming the type (for ``solve_static``, ``solve_dynamic``, ``eigen``, forces)."""
    from ancf.model import Model

    if not isinstance(model, Model):
        text = repr(model)
        text = text if len(text) <= 60 else text[:57] + "..."
        raise ParameterError(f"{name} must be an ancf.Model, got {type(model).__name__} {text}")
    return model


def check_state(name: str, q: object, n: int) -> NDArray[np.float64]:
    """``q`` as a finite float64 vector of ``n`` coordinates (the type rule above; NaN and
    infinities refused naming the index), else :class:`~ancf.errors.ParameterError`."""
    arr = real_array(name, q)
    if arr.shape != (n,):
        raise ParameterError(f"{name} must have shape ({n},), got {arr.shape}")
    return arr
