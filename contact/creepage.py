"""Creepages of wheel-rail contacts from the wheelset's rigid-body velocities.

For a contact point ``P`` on a wheel of a wheelset with centre ``c``, centre velocity ``v`` and
angular velocity ``omega`` (both in the global frame; the rail is at rest), the material
velocity of the wheel at ``P`` is ``v_P = v + omega x (P - c)`` and the creepages in the contact
frame ``[t, l, n]`` are (Kalker 1990, §1.5; Shabana, Zaazaa & Sugiyama 2008, *Railroad
Vehicle Dynamics*, §5)::

    xi  = v_P . t / V,     eta = v_P . l / V,     phi = omega . n / V   (1/m)

with ``V`` the forward (reference) speed. ``t`` is the rolling direction: the reference
frame's first axis (each rail's own tangent, :meth:`track.rails.RailCurve.profile_frame`, or the
centreline's for the shared-geometry comparison) projected onto the contact plane; ``n`` the
contact normal (from the rail towards the wheel); ``l = n x t``. A positive creepage means the
wheel surface slides forward/left over the rail; the creep force on the wheel opposes it
(:mod:`contact.creep`). Everything takes plain arrays so a contact search's output plugs in.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from contact._creep_kernels import _c, _contact_frames, _creepages
from contact.errors import ConvergenceError, CreepError

__all__ = [
    "Creepages",
    "contact_frames",
    "creepages",
    "wheelset_velocity",
    "rolling_moment",
    "solve_pitch_rate",
]

@dataclass(frozen=True)
class Creepages:
    """Longitudinal ``xi`` (-), lateral ``eta`` (-) and spin ``phi`` (1/m) creepages, ``(m,)``."""

    xi: NDArray[np.float64]
    eta: NDArray[np.float64]
    phi: NDArray[np.float64]


def _array(name: str, v: ArrayLike, shape_tail: tuple[int, ...]) -> NDArray[np.float64]:
    a = np.asarray(v, dtype=np.float64)
    if a.shape[a.ndim - len(shape_tail):] != shape_tail:
        raise CreepError(f"{name} must have trailing shape {shape_tail}, got {a.shape}")
    bad = ~np.isfinite(a)
    if np.any(bad):
        raise CreepError(f"{name} must be finite, got {float(a[bad].ravel()[0])}")
    return a


def contact_frames(
    normals: ArrayLike, reference_frames: ArrayLike, direction: float = 1.0
) -> NDArray[np.float64]:
    """Contact frames ``[t, l, n]`` from contact normals and reference (rail or track) frames.

    Parameters
    ----------
    normals : (m, 3) float
        Contact normals (normalised here), pointing from the rail into the wheel.
    reference_frames : (m, 3, 3) or (3, 3) float
        Frames with the rolling direction as first column: each rail's own profile frame
        ``RailCurve.profile_frame(u)`` (columns ``[T, j_p, k_p]``), or the centreline's track
        frame ``Alignment.frame(u)`` for the shared-geometry comparison.
    direction : float
        ``+1`` (default): ``t`` along the reference's first axis; ``-1``: against it (the frame
        turned by pi about ``n``, which flips ``xi``, ``eta`` and the forces ``Fx``, ``Fy``).

    Returns
    -------
    (m, 3, 3) float
        Columns ``t = d (T - (T.n) n) / |...|``, ``l = n x t``, ``n``.

    Examples
    --------
    >>> F = contact_frames([[0.0, 0.0, 1.0]], np.eye(3))
    >>> F[0].tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    n = _array("normals", normals, (3,))
    R = _array("reference_frames", reference_frames, (3, 3))
    if n.ndim == 1:
        n = n[None]
    if R.ndim == 2:
        R = np.broadcast_to(R, (n.shape[0], 3, 3))
    if n.ndim != 2 or R.shape != (n.shape[0], 3, 3):
        raise CreepError(f"normals (m, 3) and reference_frames (m, 3, 3) must match, got "
                         f"{n.shape} and {R.shape}")
    if direction not in (1.0, -1.0):
        raise CreepError(f"direction must be +1 or -1, got {direction!r}")
    out = np.empty((n.shape[0], 3, 3))
    i = _contact_frames(_c(n), _c(R), float(direction), out)
    if i >= 0:
        raise CreepError(f"contact {i}: the normal {n[i].tolist()} is zero or parallel to the "
                         "rolling direction (no contact plane)")
    return out


def creepages(
    points: ArrayLike, frames: ArrayLike, centre: ArrayLike, velocity: ArrayLike,
    omega: ArrayLike, V: float | None = None,
) -> Creepages:
    """Creepages ``(xi, eta, phi)`` of ``m`` contact points of a rigid wheelset.

    Parameters
    ----------
    points : (m, 3) float
        Contact points (m), global frame.
    frames : (m, 3, 3) float
        Contact frames ``[t, l, n]`` (:func:`contact_frames`), global frame.
    centre : (3,) or (m, 3) float
        Wheelset centre (m).
    velocity : (3,) or (m, 3) float
        Velocity of the wheelset centre (m/s).
    omega : (3,) or (m, 3) float
        Angular velocity of the wheelset (rad/s), including the rotation about the axle
        (:func:`wheelset_velocity` builds it from yaw, roll and pitch rates).
    V : float, optional
        Reference forward speed (m/s), > 0; default ``|velocity|``.

    Returns
    -------
    Creepages
        ``xi = v_P.t/V``, ``eta = v_P.l/V``, ``phi = omega.n/V`` with
        ``v_P = velocity + omega x (P - centre)``.

    Examples
    --------
    Pure rolling of a 0.46 m wheel at 10 m/s touching at r = 0.47 m:

    >>> F = contact_frames([[0.0, 0.0, 1.0]], np.eye(3))
    >>> c = creepages([[0.0, 0.75, 0.0]], F, [0.0, 0.75, 0.47], [10.0, 0, 0], [0, 10 / 0.46, 0])
    >>> round(float(c.xi[0]), 6), float(c.eta[0]), float(c.phi[0])
    (-0.021739, 0.0, 0.0)
    """
    P = _array("points", points, (3,))
    if P.ndim != 2:
        raise CreepError(f"points must have shape (m, 3), got {P.shape}")
    m = P.shape[0]
    F = _array("frames", frames, (3, 3))
    if F.shape != (m, 3, 3):
        raise CreepError(f"frames must have shape ({m}, 3, 3), got {F.shape}")
    c = np.broadcast_to(_array("centre", centre, (3,)), (m, 3))
    v = np.broadcast_to(_array("velocity", velocity, (3,)), (m, 3))
    w = np.broadcast_to(_array("omega", omega, (3,)), (m, 3))
    if V is None:
        V = float(np.linalg.norm(v[0])) if m else 1.0
    V = float(V)
    if not (V > 0.0) or not np.isfinite(V):
        raise CreepError(f"reference speed V must be finite and > 0, got {V}")
    out = _creepages(_c(P), _c(F), _c(c),
                     _c(v), _c(w), V, np.empty((m, 3)))
    return Creepages(xi=out[:, 0], eta=out[:, 1], phi=out[:, 2])


def wheelset_velocity(
    frame: ArrayLike, V: float, lateral_rate: float = 0.0, vertical_rate: float = 0.0,
    yaw_rate: float = 0.0, roll_rate: float = 0.0, pitch_rate: float = 0.0,
    axle: ArrayLike | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Centre velocity and angular velocity of a wheelset from rates in a reference frame.

    Parameters
    ----------
    frame : (3, 3) float
        Reference frame ``[t, j, k]`` (the track frame at the wheelset's station), global.
    V : float
        Forward speed along ``t`` (m/s).
    lateral_rate, vertical_rate : float
        Velocities along ``j`` and ``k`` (m/s).
    yaw_rate, roll_rate : float
        Angular rates about ``k`` and ``t`` (rad/s); on a curve the yaw rate includes the
        track's ``V kappa``.
    pitch_rate : float
        Rotation rate about the axle (rad/s); pure rolling at radius ``r0`` is ``V / r0``.
    axle : (3,) float, optional
        Unit axle direction (pointing left); default ``j``.

    Returns
    -------
    velocity, omega : (3,) float
        ``V t + lateral_rate j + vertical_rate k`` and
        ``roll_rate t + yaw_rate k + pitch_rate axle``.

    Examples
    --------
    >>> v, w = wheelset_velocity(np.eye(3), 10.0, pitch_rate=10 / 0.46)
    >>> v.tolist(), round(float(w[1]), 4)
    ([10.0, 0.0, 0.0], 21.7391)
    """
    A = _array("frame", frame, (3, 3))
    if A.shape != (3, 3):
        raise CreepError(f"frame must have shape (3, 3), got {A.shape}")
    rates = np.array([V, lateral_rate, vertical_rate, yaw_rate, roll_rate, pitch_rate], float)
    if not np.all(np.isfinite(rates)):
        raise CreepError(f"wheelset rates must be finite, got {rates.tolist()}")
    ax = A[:, 1] if axle is None else _array("axle", axle, (3,))
    ax = ax / np.linalg.norm(ax)
    vel = V * A[:, 0] + lateral_rate * A[:, 1] + vertical_rate * A[:, 2]
    om = roll_rate * A[:, 0] + yaw_rate * A[:, 2] + pitch_rate * ax
    return vel, om


def rolling_moment(
    points: ArrayLike, frames: ArrayLike, centre: ArrayLike, axle: ArrayLike,
    Fx: ArrayLike, Fy: ArrayLike, Mz: ArrayLike | None = None,
) -> float:
    """Total moment of the creep forces about the axle, ``sum ((P - c) x F + Mz n) . axle``.

    Parameters
    ----------
    points, frames, centre
        As in :func:`creepages`.
    axle : (3,) float
        Axle direction.
    Fx, Fy : (m,) float
        Creep forces on the wheel in the contact frames (N).
    Mz : (m,) float, optional
        Spin moments (N m).

    Returns
    -------
    float
        N m.

    Examples
    --------
    A braking force of 1 kN at 0.46 m below the centre:

    >>> F = contact_frames([[0.0, 0.0, 1.0]], np.eye(3))
    >>> rolling_moment([[0.0, 0.75, 0.0]], F, [0.0, 0.75, 0.46], [0, 1.0, 0], [-1e3], [0.0])
    460.0
    """
    P = _array("points", points, (3,))
    F = _array("frames", frames, (3, 3))
    ax = _array("axle", axle, (3,))
    ax = ax / np.linalg.norm(ax)
    c = np.broadcast_to(_array("centre", centre, (3,)), P.shape)
    Fx = np.asarray(Fx, float)
    Fy = np.asarray(Fy, float)
    force = F[:, :, 0] * Fx[:, None] + F[:, :, 1] * Fy[:, None]
    M = np.cross(P - c, force)
    if Mz is not None:
        M = M + F[:, :, 2] * np.asarray(Mz, float)[:, None]
    return float(np.sum(M @ ax))


def solve_pitch_rate(
    points: ArrayLike, frames: ArrayLike, centre: ArrayLike, velocity: ArrayLike,
    omega: ArrayLike, axle: ArrayLike,
    forces: Callable[[NDArray, NDArray, NDArray], tuple[NDArray, NDArray, NDArray]],
    V: float | None = None, xtol: float = 1e-12,
) -> tuple[float, Creepages]:
    """Pitch rate about the axle for which the creep forces' total rolling moment vanishes.

    Parameters
    ----------
    points, frames, centre, velocity, V
        As in :func:`creepages`.
    omega : (3,) float
        Angular velocity without the rotation about the axle (yaw, roll).
    axle : (3,) float
        Axle direction (pointing left, so forward rolling has a positive rate).
    forces : callable
        ``forces(xi, eta, phi) -> (Fx, Fy, Mz)`` for the ``m`` contacts, e.g. a closure over
        :func:`contact.creep.fastsim` with the contacts' ellipses and loads.
    xtol : float
        Relative tolerance on the rate.

    Returns
    -------
    pitch_rate : float
        rad/s.
    creepages : Creepages
        At that rate.

    Notes
    -----
    Brent's method on ``M(w) = rolling_moment(...)`` with the rate bracketed around
    ``V / r_mean`` (``r_mean`` the mean distance of the contacts from the axle), widened
    until the moment changes sign (as the Manchester benchmark prescribes the pitch rate:
    Shackleton & Iwnicki 2008).

    Examples
    --------
    Two contacts at rolling radii 0.463 and 0.455 m with linear theory:

    >>> from contact.kalker import linear_forces
    >>> F = contact_frames([[0, 0, 1.0], [0, 0, 1.0]], np.eye(3))
    >>> P = [[0, 0.75, -0.003], [0, -0.75, 0.005]]
    >>> rate, cr = solve_pitch_rate(P, F, [0, 0, 0.46], [10.0, 0, 0], [0, 0, 0], [0, 1.0, 0],
    ...                             lambda xi, eta, phi: linear_forces(xi, eta, phi, 6e-3, 5e-3))
    >>> round(rate, 4), round(10.0 * (0.463 + 0.455) / (0.463**2 + 0.455**2), 4)
    (21.7848, 21.7848)
    """
    P = _array("points", points, (3,))
    ax = _array("axle", axle, (3,))
    ax = ax / np.linalg.norm(ax)
    c = np.broadcast_to(_array("centre", centre, (3,)), P.shape)
    v = _array("velocity", velocity, (3,))
    w0 = _array("omega", omega, (3,))
    if V is None:
        V = float(np.linalg.norm(v))
    d = P - c
    r = np.linalg.norm(d - (d @ ax)[:, None] * ax, axis=1)
    r_mean = float(np.mean(r))
    if not r_mean > 0.0:
        raise CreepError("contact points lie on the axle (zero rolling radius)")

    def moment(rate: float) -> float:
        cr = creepages(P, frames, c, v, w0 + rate * ax, V)
        Fx, Fy, Mz = forces(cr.xi, cr.eta, cr.phi)
        return rolling_moment(P, frames, c, ax, Fx, Fy, Mz)

    base = V / r_mean
    lo, hi = base * 0.98, base * 1.02
    mlo, mhi = moment(lo), moment(hi)
    for _ in range(12):
        if mlo * mhi <= 0.0:
            break
        lo, hi = base - 2.0 * (base - lo), base + 2.0 * (hi - base)
        mlo, mhi = moment(lo), moment(hi)
    else:
        raise ConvergenceError(
            f"no sign change of the rolling moment for pitch rates in [{lo}, {hi}] rad/s",
            residual=min(abs(mlo), abs(mhi)),
        )
    rate = brentq(moment, lo, hi, xtol=xtol * base, rtol=4 * np.finfo(float).eps)
    return float(rate), creepages(P, frames, c, v, w0 + rate * ax, V)
