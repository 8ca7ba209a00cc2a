r"""Rolling radius difference, contact positions over lateral shift, equivalent conicity.

:func:`rolling_radius_table` runs the rigid contact search (:mod:`contact.search`) for many
lateral shifts at once (one kernel call per wheel) and tabulates the rolling radius difference
:math:`\Delta r(y) = r_L - r_R`, the contact angles and the contact positions on wheel and rail
of the rigid contact point (smallest gap) of each wheel.  With ``y`` positive to the left
(track frame ``j``), :math:`\Delta r` grows with ``y`` for a wheelset with positive conicity.

:func:`equivalent_conicity` is EN 15302:2008+A1:2010 **Annex B**: the integration of the
nonlinear kinematic equation of the wheelset,

.. math:: \ddot y = -\frac{\Delta r(y)}{2 e_0 r_0}\ \text{(per distance travelled)},\qquad
          \tfrac12 y'^2 + \frac{S(y)}{2 e_0 r_0} = \text{const},\qquad
          S(y) = \int_{y_0}^{y} \Delta r\, dy,

for each amplitude :math:`\hat y` the turning points :math:`y_1 < y_0 < y_2` with
:math:`S(y_1) = S(y_2) = C` and :math:`(y_2 - y_1)/2 = \hat y`, the half wavelength
:math:`\lambda/2 = \int_{y_1}^{y_2} dy / \sqrt{(C - S(y))/(e_0 r_0)}` and the Klingel
relation :math:`\tan\gamma_e = 4\pi^2 e_0 r_0 / \lambda^2` (independent of :math:`e_0 r_0`).
Annex B was chosen over the harmonic linearisation (Annex C regression) because it uses the
nonlinear :math:`\Delta r` function itself, without a fitted linear law, and is the method
of the standard's reference results (Annex E cases).  :math:`S` is the trapezoidal integral
of :math:`\Delta r` from its interpolated zero :math:`y_0` (as the standard's step b), its
cubic spline replaces the standard's resampling to 0.01 mm, the turning points are roots of
that spline, and the period integral is taken in the angle :math:`t` of
:math:`y = \bar y - \hat y \cos t`, where its integrand is smooth (midpoint rule; exact for
a linear :math:`\Delta r`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from contact import _kernels as K
from contact._config import TOL
from contact.errors import ContactError, NoContactError
from contact.search import SIDES, TrackSection
from contact.wheels import Wheelset, WheelsetPose

__all__ = ["RollingRadiusTable", "rolling_radius_table", "equivalent_conicity"]


@dataclass(frozen=True)
class RollingRadiusTable:
    """Rigid contact quantities over lateral shift (``y`` positive to the left).

    Attributes
    ----------
    y : (n,) float
        Lateral shifts (m).
    delta_r : (n,) float
        :math:`r_L - r_R` (m).
    rolling_radius : (n, 2) float
        Left and right rolling radius of the rigid contact point (m).
    contact_angle : (n, 2) float
        Left and right contact angle (rad).
    wheel_y, rail_y : (n, 2) float
        Lateral contact positions on the wheel and rail profiles (m, field side positive).
    """

    y: NDArray[np.float64]
    delta_r: NDArray[np.float64]
    rolling_radius: NDArray[np.float64]
    contact_angle: NDArray[np.float64]
    wheel_y: NDArray[np.float64]
    rail_y: NDArray[np.float64]


def rolling_radius_table(wheelset: Wheelset, section: TrackSection, y: ArrayLike,
                         pose: WheelsetPose | None = None, tol=TOL) -> RollingRadiusTable:
    """Rigid contact of both wheels for many lateral shifts, roll and yaw held.

    Each wheel is lowered onto its rail independently (the rigid contact point is the
    smallest gap of the wheel), the procedure of EN 15302 (roll held at the pose's roll,
    zero by default).

    Parameters
    ----------
    wheelset : Wheelset
    section : TrackSection
    y : (n,) float
        Lateral shifts in m (positive to the left).
    pose : WheelsetPose, optional
        Roll, yaw, pitch (default ``wheelset.pose``); its ``y`` and ``z`` are replaced.

    Returns
    -------
    RollingRadiusTable

    Examples
    --------
    See ``examples/en15302_conicity.py``.
    """
    yy = np.asarray(y, dtype=np.float64).reshape(-1)
    if yy.size == 0 or not np.all(np.isfinite(yy)):
        raise ContactError("lateral shifts must be a non-empty array of finite numbers")
    base = wheelset.pose if pose is None else pose
    # one rotation for all shifts; the axle centre moves along j only
    B = base.rotation()
    rbar = 0.5 * sum(wheelset.radii)
    c = np.zeros((yy.size, 3))
    c[:, 1] = yy
    c[:, 2] = rbar
    raw = {}
    e = wheelset.taping_line_offset
    stride = max(1, int(round(tol.scan_step / tol.wheel_step)))
    for side, r0 in zip(SIDES, wheelset.radii):
        Dw = np.diag([1.0, 1.0 if side == "left" else -1.0, 1.0])
        Q = section._Q[side]
        M = np.ascontiguousarray(np.broadcast_to(Q @ B @ Dw, (yy.size, 3, 3)))
        o = np.ascontiguousarray(c @ Q.T + section._q0[side])
        w = wheelset.profile(side).table(tol.wheel_step)
        rail = section.rails[side]
        rows = np.zeros((yy.size, tol.max_contacts, K.N_COLS))
        counts = np.zeros(yy.size, dtype=np.int64)
        # only the lowest minimum matters: refine the minima whose sampled gap is within
        # ``tol.table_window`` of the lowest (the sampling error of a minimum's gap is smaller)
        K._search_poses(w.y, w.z, w.dz, w.ddz, r0, e, M, o, rail.y, rail.z, rail.dz,
                        rail.ddz, rail.k_long, tol.prominence, tol.table_window,
                        tol.refine_abs, stride, rows, counts)
        raw[side] = (rows, counts)
    cols = {}
    for side in SIDES:
        rows, counts = raw[side]
        if np.any(counts == 0):
            bad = float(yy[np.argmax(counts == 0)])
            raise NoContactError(f"the {side} wheel does not reach its rail at y={bad} m")
        k = np.argmin(np.where(np.arange(rows.shape[1])[None, :] < counts[:, None],
                               rows[:, :, K.C_GAP], np.inf), axis=1)
        cols[side] = rows[np.arange(yy.size), k]
    L, R = cols["left"], cols["right"]
    rho = np.stack([L[:, K.C_RHO], R[:, K.C_RHO]], axis=1)
    return RollingRadiusTable(
        y=yy, delta_r=rho[:, 0] - rho[:, 1], rolling_radius=rho,
        contact_angle=np.arctan(np.stack([L[:, K.C_DZR], R[:, K.C_DZR]], axis=1)),
        wheel_y=np.stack([L[:, K.C_YW], R[:, K.C_YW]], axis=1),
        rail_y=np.stack([L[:, K.C_Y], R[:, K.C_Y]], axis=1))


def equivalent_conicity(y: ArrayLike, delta_r: ArrayLike, amplitudes: ArrayLike,
                        resample: float = 1e-5, n_period: int = 256) -> NDArray[np.float64]:
    """Equivalent conicity :math:`\\tan\\gamma_e(\\hat y)` by EN 15302 Annex B.

    Parameters
    ----------
    y : (n,) float
        Increasing lateral shifts (m).
    delta_r : (n,) float
        Rolling radius difference at ``y`` (m), increasing through one zero (``y`` and
        :math:`\\Delta r` in the same sign convention: positive ``y`` towards the side whose
        radius grows).
    amplitudes : (m,) float
        Amplitudes :math:`\\hat y` (m, > 0).
    resample : float
        Step (m) at which the cubic spline of :math:`S(y)` is sampled to bracket the turning
        points (0.01 mm, as the standard resamples); the turning points are then roots of
        the spline itself.
    n_period : int
        Midpoint-rule nodes of the period integral in the angle :math:`t` of
        :math:`y = \\bar y - \\hat y\\cos t` (the integrand is smooth there; exact for a
        linear :math:`\\Delta r`).

    Returns
    -------
    (m,) float
        Equivalent conicity; NaN where the amplitude does not fit into ``y``'s range.

    Examples
    --------
    >>> y = np.linspace(-0.01, 0.01, 201)
    >>> lam = equivalent_conicity(y, 2 * 0.05 * y, [0.002, 0.006])
    >>> np.round(lam, 9).tolist()
    [0.05, 0.05]
    """
    from scipy.interpolate import CubicSpline

    yy = np.asarray(y, dtype=np.float64).reshape(-1)
    dr = np.asarray(delta_r, dtype=np.float64).reshape(-1)
    amp = np.asarray(amplitudes, dtype=np.float64).reshape(-1)
    if yy.shape != dr.shape or yy.size < 4:
        raise ContactError(f"y and delta_r must have the same length >= 4, got {yy.size} and "
                           f"{dr.size}")
    if not (np.all(np.isfinite(yy)) and np.all(np.isfinite(dr)) and np.all(np.isfinite(amp))):
        raise ContactError("y, delta_r and amplitudes must be finite (got NaN or inf)")
    if np.any(np.diff(yy) <= 0.0):
        i = int(np.argmax(np.diff(yy) <= 0.0))
        raise ContactError(f"y must increase: y[{i + 1}]={float(yy[i + 1])} after "
                           f"{float(yy[i])} m")
    if np.any(amp <= 0.0):
        raise ContactError(f"amplitude {float(amp[amp <= 0][0])} m: expected > 0")
    # zero of delta_r (interpolated) and the trapezoidal integral S from it
    sign_change = np.flatnonzero((dr[:-1] <= 0.0) & (dr[1:] > 0.0))
    if sign_change.size == 0:
        raise ContactError("delta_r has no zero crossing from negative to positive: the "
                           "wheelset has no centred rolling position in this range")
    i0 = int(sign_change[np.argmin(np.abs(yy[sign_change]))])
    t = -dr[i0] / (dr[i0 + 1] - dr[i0])
    y0 = yy[i0] + t * (yy[i0 + 1] - yy[i0])
    trap = np.r_[0.0, np.cumsum(0.5 * (dr[1:] + dr[:-1]) * np.diff(yy))]
    S = trap - (trap[i0] + 0.5 * dr[i0] * (y0 - yy[i0]))
    spline = CubicSpline(yy, S)
    fine = np.arange(yy[0], yy[-1], resample)
    Sf = spline(fine)
    j0 = int(np.argmin(Sf))
    # S rising outwards on each side (running maximum: the first crossing of a level counts)
    left_y, left_S = fine[: j0 + 1][::-1], np.maximum.accumulate(Sf[: j0 + 1][::-1])
    right_y, right_S = fine[j0:], np.maximum.accumulate(Sf[j0:])
    Smin, Cmax = Sf[j0], min(left_S[-1], right_S[-1])
    fits = 0.5 * (np.interp(Cmax, right_S, right_y) - np.interp(Cmax, left_S, left_y)) >= amp
    out = np.full(amp.size, np.nan)
    if not np.any(fits):
        return out
    a = amp[fits]
    # level C of each amplitude: vectorised bisection on the sampled S
    lo = np.full(a.size, Smin)
    hi = np.full(a.size, Cmax)
    for _ in range(60):
        C = 0.5 * (lo + hi)
        half = 0.5 * (np.interp(C, right_S, right_y) - np.interp(C, left_S, left_y))
        small = half < a
        lo = np.where(small, C, lo)
        hi = np.where(small, hi, C)
    C = 0.5 * (lo + hi)
    # turning points: roots of the spline S(y) = C, Newton from the sampled ones
    dS = spline.derivative()
    y1 = np.interp(C, left_S, left_y)
    y2 = np.interp(C, right_S, right_y)
    for _ in range(8):
        y1 = y1 - (spline(y1) - C) / dS(y1)
        y2 = y2 - (spline(y2) - C) / dS(y2)
    half_amp, mid = 0.5 * (y2 - y1), 0.5 * (y1 + y2)
    tt = (np.arange(n_period) + 0.5) * np.pi / n_period
    yg = mid[:, None] - half_amp[:, None] * np.cos(tt)[None, :]
    psi = np.sqrt(np.maximum(C[:, None] - spline(yg), 1e-300))  # times 1/sqrt(e0 r0)
    half = np.sum(half_amp[:, None] * np.sin(tt)[None, :] / psi, axis=1) * np.pi / n_period
    # lambda = 2 half sqrt(e0 r0); tan g = 4 pi^2 e0 r0 / lambda^2 = pi^2 / half^2
    out[fits] = (np.pi / half) ** 2
    return out
