r"""Rotations: the exponential and logarithm of SO(3), its Jacobians, track Euler angles.

Rotation vectors ``v`` are ``(..., 3)``, rotation matrices and frames ``(..., 3, 3)`` with the
axes as columns, quaternions ``(n, 4)`` scalar-last (as :class:`scipy.spatial.transform.Rotation`).

- :func:`exp` (Rodrigues), :math:`\exp[v] = I + \frac{\sin a}{a}[v] + \frac{1-\cos a}{a^2}[v]^2`,
  :math:`a = |v|`, and :func:`log` (principal branch, angle :math:`\le \pi`);
- the right Jacobian :math:`J_r(v) = I - \frac{1-\cos a}{a^2}[v] + \frac{a-\sin a}{a^3}[v]^2`
  and its inverse :math:`J_r^{-1}(v) = I + \tfrac12[v] + (\frac{1}{a^2} -
  \frac{1+\cos a}{2a\sin a})[v]^2`, with :math:`J_l(v) = J_r(-v)` (Simo & Vu-Quoc 1986,
  Comput. Methods Appl. Mech. Eng. 58:79-116; Sola, Deray & Atchuthan 2018, "A micro Lie theory
  for state estimation in robotics", arXiv:1812.01537, eqs. 143-146);
- the track Euler angles :math:`(\psi, \theta, \phi)` (heading, pitch positive uphill, bank) of
  :math:`A = R_z(\psi) R_y(-\theta) R_x(\phi)`, the frame convention of :class:`track.Alignment`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from ancf._config import TOL
from ancf.errors import ParameterError

__all__ = [
    "hat",
    "exp",
    "log",
    "rotation_angle",
    "as_frames",
    "frames_from_euler",
    "euler_angles",
    "euler_angular_velocity",
]

E1 = np.array([1.0, 0.0, 0.0])
_SMALL = 1e-4  # angle below which the series of the Rodrigues coefficients are used


# =============================================================================== SO(3)
def hat(v: ArrayLike) -> NDArray[np.float64]:
    """Skew matrices ``[v]`` (..., 3, 3) of vectors ``v`` (..., 3), ``[v] w = v x w``.

    Examples
    --------
    >>> from ancf.so3 import hat
    >>> hat([1.0, 2.0, 3.0]) @ [0.0, 0.0, 1.0]
    array([ 2., -1.,  0.])
    """
    return _hat(_as_vectors(v, "v"))


def _hat(v: NDArray) -> NDArray:
    z = np.zeros(v.shape[:-1])
    x, y, w = v[..., 0], v[..., 1], v[..., 2]
    return np.stack(
        [np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2
    )


def _coeffs(v: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Rodrigues and Jacobian coefficients of rotation vectors ``v`` (..., 3).

    ``A = sin a / a``, ``B = (1 - cos a)/a^2``, ``C = (a - sin a)/a^3`` and
    ``D = 1/a^2 - (1 + cos a)/(2 a sin a)``, by their series below :data:`_SMALL`.
    """
    a2 = np.einsum("...i,...i->...", v, v)
    a = np.sqrt(a2)
    small = a < _SMALL
    sa = np.where(small, 1.0, a)
    s, c = np.sin(sa), np.cos(sa)
    A = np.where(small, 1 - a2 / 6 + a2 * a2 / 120, s / sa)
    B = np.where(small, 0.5 - a2 / 24 + a2 * a2 / 720, (1 - c) / sa**2)
    C = np.where(small, 1 / 6 - a2 / 120 + a2 * a2 / 5040, (sa - s) / sa**3)
    with np.errstate(divide="ignore", invalid="ignore"):
        Dl = 1 / sa**2 - (1 + c) / (2 * sa * s)
    D = np.where(small, 1 / 12 + a2 / 720 + a2 * a2 / 30240, Dl)
    return A, B, C, D


def exp(v: ArrayLike) -> NDArray[np.float64]:
    r"""Rotation matrices :math:`\exp[v]` (..., 3, 3) of rotation vectors ``v`` (..., 3).

    Rodrigues' formula; the coefficients switch to their Taylor series below an angle of 1e-4
    (accurate to rounding at every angle).

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.so3 import exp
    >>> np.round(exp([0.0, 0.0, np.pi / 2]) @ [1.0, 0.0, 0.0], 15) + 0.0
    array([0., 1., 0.])
    """
    return _exp(_as_vectors(v, "v"))


def _exp(v: NDArray) -> NDArray:
    A, B, _, _ = _coeffs(v)
    K = _hat(v)
    return np.eye(3) + A[..., None, None] * K + B[..., None, None] * (K @ K)


def _exp_e1(v: NDArray) -> NDArray:
    """First column ``exp([v]) e1`` (..., 3), cheaper than the full matrix."""
    A, B, _, _ = _coeffs(v)
    ve = np.cross(v, E1)
    return E1 + A[..., None] * ve + B[..., None] * np.cross(v, ve)


def _jr(v: NDArray, w: NDArray) -> NDArray:
    """Right Jacobian applied to ``w``: ``J_r(v) w`` (..., 3)."""
    _, B, C, _ = _coeffs(v)
    vw = np.cross(v, w)
    return w - B[..., None] * vw + C[..., None] * np.cross(v, vw)


def _jr_inv(v: NDArray, w: NDArray) -> NDArray:
    """Inverse right Jacobian applied to ``w``: ``J_r(v)^{-1} w`` (..., 3)."""
    _, _, _, D = _coeffs(v)
    vw = np.cross(v, w)
    return w + 0.5 * vw + D[..., None] * np.cross(v, vw)


def _jl(v: NDArray, w: NDArray) -> NDArray:
    """Left Jacobian applied to ``w``: ``J_l(v) w = J_r(-v) w`` (..., 3)."""
    _, B, C, _ = _coeffs(v)
    vw = np.cross(v, w)
    return w + B[..., None] * vw + C[..., None] * np.cross(v, vw)


def _jl_inv(v: NDArray, w: NDArray) -> NDArray:
    """Inverse left Jacobian applied to ``w`` (..., 3)."""
    _, _, _, D = _coeffs(v)
    vw = np.cross(v, w)
    return w - 0.5 * vw + D[..., None] * np.cross(v, vw)


def log(R: ArrayLike) -> NDArray[np.float64]:
    r"""Rotation vectors (..., 3) of rotation matrices ``R`` (..., 3, 3), angle in
    :math:`[0, \pi]` (principal branch).

    Raises
    ------
    ParameterError
        If a matrix is not a proper rotation (see :func:`as_frames`).

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.so3 import exp, log
    >>> v = np.array([0.3, -0.2, 1.1])
    >>> bool(np.allclose(log(exp(v)), v, rtol=0, atol=1e-15))
    True
    """
    Ra = np.asarray(R, dtype=float)
    if Ra.ndim < 2 or Ra.shape[-2:] != (3, 3):
        raise ParameterError(f"R must have shape (..., 3, 3), got {Ra.shape}")
    as_frames(Ra.reshape(-1, 3, 3))
    return _log(Ra)


def _log(R: NDArray) -> NDArray:
    shape = R.shape[:-2]
    return Rotation.from_matrix(R.reshape(-1, 3, 3)).as_rotvec().reshape(shape + (3,))


def rotation_angle(Ra: ArrayLike, Rb: ArrayLike) -> NDArray[np.float64]:
    r"""Geodesic angle between rotations, :math:`|\log(R_a^T R_b)|`, shape (...).

    ``Ra``, ``Rb`` : (..., 3, 3) float, broadcast. Computed as
    :math:`\operatorname{atan2}(|\operatorname{axial}(M - M^T)|/2, (\operatorname{tr} M - 1)/2)`
    with :math:`M = R_a^T R_b`, accurate for small angles.

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.so3 import exp, rotation_angle
    >>> float(rotation_angle(np.eye(3), exp([0.0, 0.3, 0.4])))
    0.5
    """
    M = np.swapaxes(np.asarray(Ra, float), -1, -2) @ np.asarray(Rb, float)
    s = 0.5 * np.sqrt(
        (M[..., 2, 1] - M[..., 1, 2]) ** 2
        + (M[..., 0, 2] - M[..., 2, 0]) ** 2
        + (M[..., 1, 0] - M[..., 0, 1]) ** 2
    )
    c = 0.5 * (np.trace(M, axis1=-2, axis2=-1) - 1.0)
    return np.arctan2(s, c)


def _vec_angle(a: NDArray, b: NDArray) -> NDArray:
    """Angle between vectors (..., 3), accurate for small angles."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...i,...i->...", a, b))


def _as_vectors(v: ArrayLike, name: str) -> NDArray[np.float64]:
    a = np.asarray(v, dtype=float)
    if a.shape[-1:] != (3,):
        raise ParameterError(f"{name} must have shape (..., 3), got {a.shape}")
    if not np.isfinite(a).all():
        raise ParameterError(f"{name} contains NaN or inf")
    return a


# ============================================================================ inputs
def as_frames(frames: ArrayLike) -> NDArray[np.float64]:
    """Validate frames (n, 3, 3) or scalar-last unit quaternions (n, 4); return matrices (n, 3, 3).

    Raises
    ------
    ParameterError
        Wrong shape, NaN/inf, non-unit quaternions, matrices that are not proper
        orthonormal (``|A^T A - I| > TOL.frame_orthonormal`` or ``det A < 0``).

    Examples
    --------
    >>> from ancf.so3 import as_frames
    >>> as_frames([[0.0, 0.0, 0.0, 1.0]])[0]   # the identity quaternion
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    F = np.asarray(frames, dtype=float)
    if F.ndim == 2 and F.shape[1] == 4:
        if not np.isfinite(F).all():
            i = int(np.argmax(~np.isfinite(F).all(axis=1)))
            raise ParameterError(f"quaternion {i} is not finite: {F[i].tolist()}")
        nq = np.linalg.norm(F, axis=1)
        bad = np.abs(nq - 1) > TOL.frame_orthonormal
        if bad.any():
            i = int(np.argmax(bad))
            raise ParameterError(
                f"quaternion {i} has norm {float(nq[i])!r}, expected 1 "
                "(scalar-last unit quaternions)"
            )
        return Rotation.from_quat(F).as_matrix()
    if F.ndim != 3 or F.shape[1:] != (3, 3):
        raise ParameterError(
            f"frames must be rotation matrices (n, 3, 3) or quaternions (n, 4), got shape {F.shape}"
        )
    if not np.isfinite(F).all():
        i = int(np.argmax(~np.isfinite(F).reshape(F.shape[0], -1).all(axis=1)))
        raise ParameterError(f"frame {i} contains NaN or inf")
    dev = np.abs(np.swapaxes(F, 1, 2) @ F - np.eye(3)).max(axis=(1, 2))
    bad = dev > TOL.frame_orthonormal
    if bad.any():
        i = int(np.argmax(bad))
        raise ParameterError(
            f"frame {i} is not orthonormal: max |A^T A - I| = {dev[i]:.3g} "
            f"> {TOL.frame_orthonormal:g}"
        )
    det = np.linalg.det(F)
    if (det < 0).any():
        i = int(np.argmax(det < 0))
        raise ParameterError(
            f"frame {i} is a reflection (det = {det[i]:.3g}); a right-handed frame is needed"
        )
    return F.copy()


# ======================================================================= Euler angles
def _rz(a):
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack(
        [np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def _ry(a):
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack(
        [np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2
    )


def _rx(a):
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack(
        [np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2
    )


def frames_from_euler(angles: ArrayLike) -> NDArray[np.float64]:
    r"""Track frames :math:`A = R_z(\psi) R_y(-\theta) R_x(\phi)` (..., 3, 3).

    Parameters
    ----------
    angles : (..., 3) float
        :math:`(\psi, \theta, \phi)`: heading, pitch (positive uphill), bank, rad.

    Returns
    -------
    (..., 3, 3) float
        Columns ``t`` (tangent), ``j`` (left), ``k`` (up).

    Examples
    --------
    >>> import numpy as np
    >>> from ancf.so3 import frames_from_euler
    >>> t = frames_from_euler([0.0, np.arcsin(0.01), 0.0])[:, 0]   # 1 % uphill
    >>> round(float(t[2]), 12)
    0.01
    """
    a = np.asarray(angles, dtype=float)
    if a.shape[-1:] != (3,):
        raise ParameterError(f"angles must have shape (..., 3), got {a.shape}")
    if not np.isfinite(a).all():
        raise ParameterError("angles contain NaN or inf")
    return _rz(a[..., 0]) @ _ry(-a[..., 1]) @ _rx(a[..., 2])


def euler_angles(frames: ArrayLike, unwrap: bool = True) -> NDArray[np.float64]:
    r"""Track Euler angles :math:`(\psi, \theta, \phi)` (n, 3) of frames (n, 3, 3).

    :math:`\sin\theta = A_{20}`, :math:`\psi = \operatorname{atan2}(A_{10}, A_{00})`,
    :math:`\phi = \operatorname{atan2}(A_{21}, A_{22})`; with ``unwrap`` the heading and bank
    are made continuous along the sequence (``numpy.unwrap``).

    Raises
    ------
    ParameterError
        At gimbal lock (:math:`\cos\theta \approx 0`, vertical tangent), naming the index.

    Examples
    --------
    >>> from ancf.so3 import euler_angles, frames_from_euler
    >>> euler_angles(frames_from_euler([[0.5, 0.02, -0.1]])).round(12)
    array([[ 0.5 ,  0.02, -0.1 ]])
    """
    A = as_frames(frames)
    ch = np.hypot(A[:, 0, 0], A[:, 1, 0])
    bad = ch < TOL.gimbal_lock
    if bad.any():
        i = int(np.argmax(bad))
        raise ParameterError(
            f"frame {i} has a vertical tangent {A[i, :, 0].tolist()}: the track Euler angles "
            "are singular there (gimbal lock)"
        )
    psi = np.arctan2(A[:, 1, 0], A[:, 0, 0])
    theta = np.arctan2(A[:, 2, 0], ch)
    phi = np.arctan2(A[:, 2, 1], A[:, 2, 2])
    if unwrap:
        psi, phi = np.unwrap(psi), np.unwrap(phi)
    return np.stack([psi, theta, phi], axis=-1)


def euler_angular_velocity(angles: ArrayLike, rates: ArrayLike) -> NDArray[np.float64]:
    r"""Body angular velocity (..., 3) of the track frame for Euler angle rates.

    For :math:`A = R_z(\psi) R_y(-\theta) R_x(\phi)`, :math:`[\omega] = A^T A'` with
    :math:`\omega = (R_y R_x)^T \psi' e_z - R_x^T \theta' e_y + \phi' e_x`.

    Parameters
    ----------
    angles, rates : (..., 3) float
        :math:`(\psi, \theta, \phi)` and their derivatives (per unit of the parameter).

    Examples
    --------
    >>> from ancf.so3 import euler_angular_velocity
    >>> euler_angular_velocity([0.0, 0.0, 0.0], [0.2, 0.0, 0.0])   # pure yaw rate
    array([0. , 0. , 0.2])
    """
    a = np.asarray(angles, dtype=float)
    da = np.asarray(rates, dtype=float)
    if a.shape[-1:] != (3,) or da.shape != a.shape:
        raise ParameterError(
            f"angles and rates must have the same shape (..., 3), got {a.shape}, {da.shape}"
        )
    if not (np.isfinite(a).all() and np.isfinite(da).all()):
        raise ParameterError("angles or rates contain NaN or inf")
    return _euler_omega(a, da)


def _euler_omega(a: NDArray, da: NDArray) -> NDArray:
    Ry, Rx = _ry(-a[..., 1]), _rx(a[..., 2])
    ez = np.broadcast_to([0.0, 0.0, 1.0], a.shape)
    ey = np.broadcast_to([0.0, 1.0, 0.0], a.shape)
    RyRx = Ry @ Rx
    w = np.einsum("...ji,...j->...i", RyRx, ez) * da[..., 0:1]
    w -= np.einsum("...ji,...j->...i", Rx, ey) * da[..., 1:2]
    w[..., 0] += da[..., 2]
    return w
