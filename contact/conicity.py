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
of :math:`\Delta r` from its interpolated zero :math:`y_0`; the period integral uses
:math:`\int_a^b dy/\psi = (b-a)\,2/(\psi_a + \psi_b)`, exact for
:math:`\psi \propto \sqrt{y - y_1}` at the turning points, on a fine grid between the exact
turning points.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from contact import _kernels as K
from contact._config import TOL
from contact.errors import ContactError, NoContactError
from contact.search import SIDES, TrackSection, _search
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
    poses = [replace(base, y=float(v), z=0.0) for v in yy]
    raw = _search(wheelset, section, poses, tol)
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
                        resample: float = 1e-5, n_period: int = 4000) -> NDArray[np.float64]:
    """Equivalent conicity :math:`\\tan\\gamma_e(\\hat y)` by EN 15302 Annex B.

    Parameters
    ----------
    y : (n,) float
        Increasing lateral shifts (m), at most 1 mm apart.
    delta_r : (n,) float
        Rolling radius difference at ``y`` (m), increasing through one zero (``y`` and
        :math:`\\Delta r` in the same sign convention: positive ``y`` towards the side whose
        radius grows).
    amplitudes : (m,) float
        Amplitudes :math:`\\hat y` (m, > 0).
    resample : float
        Step (m) of the cubic resampling of :math:`S(y)` (0.01 mm, as the standard).
    n_period : int
        Intervals of the period integral between the turning points.

    Returns
    -------
    (m,) float
        Equivalent conicity; NaN where the amplitude does not fit into ``y``'s range.

    Examples
    --------
    >>> y = np.linspace(-0.01, 0.01, 201)
    >>> lam = equivalent_conicity(y, 2 * 0.05 * y, [0.002, 0.006])
    >>> np.round(lam, 6).tolist()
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
    S0 = trap[i0] + 0.5 * (dr[i0] + 0.0) * (y0 - yy[i0])
    S = trap - S0
    fine = np.arange(yy[0], yy[-1], resample)
    Sf = CubicSpline(yy, S)(fine)
    j0 = int(np.argmin(Sf))
    left_y, left_S = fine[: j0 + 1][::-1], Sf[: j0 + 1][::-1]  # increasing S outwards
    right_y, right_S = fine[j0:], Sf[j0:]
    # S must increase outwards on both sides (monotone envelope)
    left_S = np.maximum.accumulate(left_S)
    right_S = np.maximum.accumulate(right_S)
    Smin = Sf[j0]
    Cmax = min(left_S[-1], right_S[-1])

    def turning(C):
        y1 = np.interp(C, left_S, left_y)
        y2 = np.interp(C, right_S, right_y)
        return y1, y2

    out = np.full(amp.size, np.nan)
    for k, a in enumerate(amp):
        lo, hi = Smin, Cmax
        y1, y2 = turning(hi)
        if 0.5 * (y2 - y1) < a:
            continue
        for _ in range(80):
            C = 0.5 * (lo + hi)
            y1, y2 = turning(C)
            if 0.5 * (y2 - y1) < a:
                lo = C
            else:
                hi = C
        C = 0.5 * (lo + hi)
        y1, y2 = turning(C)
        yg = np.linspace(y1, y2, n_period + 1)
        psi = np.sqrt(np.maximum(C - np.interp(yg, fine, Sf), 0.0))  # times 1/sqrt(e0 r0)
        psi[0] = psi[-1] = 0.0
        half = np.sum(2.0 * np.diff(yg) / (psi[1:] + psi[:-1]))  # times sqrt(e0 r0)
        # lambda = 2 half sqrt(e0 r0); tan g = 4 pi^2 e0 r0 / lambda^2 = pi^2 / half^2
        out[k] = (np.pi / half) ** 2
    return out
