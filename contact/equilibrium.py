r"""Wheelset position on the rails: rigid contact and elastic equilibrium under vertical loads.

Rigid contact (:func:`rigid_contact`): the axle height and roll at which each wheel touches
its rail (smallest gap zero on both wheels), for a prescribed lateral shift and yaw.

Elastic equilibrium (:func:`equilibrium`): the axle height and roll at which the vertical
components of the normal forces of each wheel carry its vertical load.  The surfaces are
rigid for the search; the overlap of each contact point is taken as its elastic Hertz approach
(the *rigid search plus Hertz approach* hypothesis of multi-Hertzian contact models,
Pascal & Sauvage, VSD 22 1993; Piotrowski & Chollet, VSD 43 2005, §3), so the load of a
wheel is shared between its contact points by their penetrations:

.. math:: N_i = N_H(A_i, B_i, \delta_i),\qquad \sum_i N_i \cos\delta_{c,i} = Q_w,

:math:`N_H` the load of :func:`contact.hertz.load_from_approach`, :math:`\delta_{c,i}` the
contact angle.  The unknowns are the vertical displacements of the two wheels
:math:`v_{L,R} = z \pm e\,\phi` (height ``z`` and roll ``phi`` of the axle), solved by
Newton's method on :math:`F^{2/3} - Q^{2/3}` (nearly linear in the approach).

Conformal contacts (flange root on the gauge corner) can have a lateral relative curvature
``B <= 0``, outside Hertz theory; the lateral curvature sum is then floored at
``CURVATURE_FLOOR`` (a stated approximation: such patches are non-Hertzian).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from contact import _kernels as K
from contact import hertz
from contact._config import TOL
from contact.creep import _fastsim_options
from contact.errors import ConvergenceError, CreepError, LoadError, MaterialError, NoContactError
from contact.kalker import KALKER_TABLE
from contact.search import SIDES, ContactSet, TrackSection, wheelset_contacts
from contact.wheels import Wheelset, WheelsetPose

__all__ = ["Material", "NormalContact", "Equilibrium", "ContactEvaluator", "WheelsetCreep",
           "normal_contact", "rigid_contact", "equilibrium", "CURVATURE_FLOOR"]

#: smallest lateral curvature sum k_wheel + k_rail (1/m) used for Hertz (conformal contacts)
CURVATURE_FLOOR = 2.0


@dataclass(frozen=True)
class Material:
    """Elastic constants of wheel (1) and rail (2): Young's moduli (Pa), Poisson ratios."""

    E1: float = 2.1e11
    nu1: float = 0.28
    E2: float = 2.1e11
    nu2: float = 0.28

    def __post_init__(self) -> None:
        for name in ("E1", "E2"):
            v = float(getattr(self, name))
            if not np.isfinite(v) or v <= 0.0:
                raise MaterialError(f"{name}={v} Pa: expected a positive Young's modulus")
        for name in ("nu1", "nu2"):
            v = float(getattr(self, name))
            if not np.isfinite(v) or not -1.0 < v < 0.5:
                raise MaterialError(f"{name}={v}: expected a Poisson ratio in (-1, 0.5)")

    @classmethod
    def from_shear(cls, G: float, nu: float) -> Material:
        """Both bodies with shear modulus ``G`` (Pa) and Poisson ratio ``nu``:
        ``E = 2 G (1 + nu)``."""
        m = cls(E1=1.0, nu1=nu, E2=1.0, nu2=nu)  # validates nu
        G = float(G)
        if not np.isfinite(G) or G <= 0.0:
            raise MaterialError(f"G={G} Pa: expected a positive shear modulus")
        E = 2.0 * G * (1.0 + float(nu))
        return replace(m, E1=E, E2=E)

    @property
    def kalker_constants(self) -> tuple[float, float]:
        """Combined shear modulus and Poisson ratio of Kalker's theory:
        ``2/G = 1/G1 + 1/G2``, ``nu = (G/2)(nu1/G1 + nu2/G2)`` (Kalker 1990, §1.6)."""
        G1 = self.E1 / (2.0 * (1.0 + self.nu1))
        G2 = self.E2 / (2.0 * (1.0 + self.nu2))
        G = 2.0 / (1.0 / G1 + 1.0 / G2)
        return float(G), float(0.5 * G * (self.nu1 / G1 + self.nu2 / G2))


@dataclass(frozen=True)
class NormalContact:
    """Normal contact of one wheel: its contact points and their Hertz ellipses.

    Attributes
    ----------
    contacts : ContactSet
    N : (k,) float
        Normal force per contact (N), 0 where the contact does not penetrate.
    a, b, pmax : (k,) float
        Hertz semi-axes (m, ``a`` rolling direction) and peak pressure (Pa); 0 when unloaded.
    A, B : (k,) float
        Relative curvatures used (1/m).
    """

    contacts: ContactSet
    N: NDArray[np.float64]
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    pmax: NDArray[np.float64]
    A: NDArray[np.float64]
    B: NDArray[np.float64]

    @property
    def vertical_force(self) -> float:
        """Sum of the vertical components ``N cos(delta)`` (N)."""
        return float(np.sum(self.N * np.cos(self.contacts.contact_angle)))

    @property
    def lateral_force(self) -> float:
        """Sum of ``N sin(delta)`` on the wheel (N), positive towards the track centre."""
        return float(np.sum(self.N * np.sin(self.contacts.contact_angle)))


def _relative_curvatures(cs: ContactSet, yaw: float) -> tuple[NDArray, NDArray]:
    kw = cs.wheel_curvatures.copy()
    kr = cs.rail_curvatures.copy()
    lat = kw[:, 1] + kr[:, 1]
    kr[:, 1] = np.where(lat < CURVATURE_FLOOR, CURVATURE_FLOOR - kw[:, 1], kr[:, 1])
    return hertz.combined_curvatures(kw, kr, angle=abs(float(yaw)))


def normal_contact(contacts: ContactSet, material: Material = Material(), yaw: float = 0.0
                   ) -> NormalContact:
    """Hertz normal forces and ellipses of the penetrating contacts of one wheel.

    Parameters
    ----------
    contacts : ContactSet
    material : Material
    yaw : float
        Wheelset yaw (rad), the angle between the wheel's and the rail's principal axes.

    Returns
    -------
    NormalContact
    """
    k = len(contacts)
    A, B = (np.zeros(0), np.zeros(0)) if k == 0 else _relative_curvatures(contacts, yaw)
    N = np.zeros(k)
    a = np.zeros(k)
    b = np.zeros(k)
    p = np.zeros(k)
    pen = contacts.penetration
    on = pen > 0.0
    if np.any(on):
        m = material
        N[on] = hertz.load_from_approach(A[on], B[on], pen[on], m.E1, m.nu1, m.E2, m.nu2)
        el = hertz.ellipse(A[on], B[on], N[on], m.E1, m.nu1, m.E2, m.nu2)
        a[on], b[on], p[on] = el.a, el.b, el.pmax
    return NormalContact(contacts=contacts, N=N, a=a, b=b, pmax=p, A=A, B=B)


def _moved(pose: WheelsetPose, vl: float, vr: float, e: float) -> WheelsetPose:
    return replace(pose, z=0.5 * (vl + vr), roll=float(np.arcsin((vl - vr) / (2.0 * e))))


def _v(pose: WheelsetPose, e: float) -> tuple[float, float]:
    d = e * np.sin(pose.roll)
    return pose.z + d, pose.z - d


def rigid_contact(wheelset: Wheelset, section: TrackSection, pose: WheelsetPose | None = None,
                  roll: bool = True, tol=TOL) -> tuple[WheelsetPose, dict[str, ContactSet]]:
    """Height (and roll) of the wheelset at which both wheels just touch their rails.

    Parameters
    ----------
    wheelset : Wheelset
    section : TrackSection
    pose : WheelsetPose, optional
        Lateral shift, yaw, pitch and station (height and roll are solved for).
    roll : bool
        ``True``: solve the roll so both wheels touch; ``False``: keep the given roll and
        lower each wheel to its own contact (the EN 15302 procedure, returns the left wheel's
        height).

    Returns
    -------
    pose : WheelsetPose
    contacts : dict
        ``{"left": ContactSet, "right": ContactSet}`` at that pose.
    """
    pose = wheelset.pose if pose is None else pose
    e = wheelset.taping_line_offset
    vl, vr = _v(pose, e)
    cs = wheelset_contacts(wheelset, section, pose)
    for _ in range(tol.equilibrium_iterations):
        gl = float(cs["left"].gap.min())
        gr = float(cs["right"].gap.min())
        if not roll:
            pose = replace(pose, z=pose.z - gl)
            return pose, wheelset_contacts(wheelset, section, pose)
        if max(abs(gl), abs(gr)) < tol.rigid_abs:
            return pose, cs
        vl -= gl
        vr -= gr
        pose = _moved(pose, vl, vr, e)
        cs = wheelset_contacts(wheelset, section, pose)
    raise ConvergenceError(f"rigid contact did not converge: gaps {gl}, {gr} m",
                           residual=max(abs(gl), abs(gr)))


@dataclass(frozen=True)
class Equilibrium:
    """Wheelset in vertical equilibrium: its pose and the normal contact of each wheel."""

    pose: WheelsetPose
    left: NormalContact
    right: NormalContact
    iterations: int
    residual: float

    def __getitem__(self, side: str) -> NormalContact:
        return self.left if side == "left" else self.right


def equilibrium(wheelset: Wheelset, section: TrackSection, loads: tuple[float, float],
                pose: WheelsetPose | None = None, material: Material = Material(),
                tol=TOL) -> Equilibrium:
    """Axle height and roll for given vertical wheel loads (elastic contact points).

    Parameters
    ----------
    wheelset : Wheelset
    section : TrackSection
    loads : (float, float)
        Vertical load of the left and right wheel (N, > 0).
    pose : WheelsetPose, optional
        Lateral shift, yaw, pitch and station (height and roll are solved for).
    material : Material

    Returns
    -------
    Equilibrium

    Raises
    ------
    LoadError
        A load that is not positive and finite.
    ConvergenceError
        No equilibrium within ``TOL.equilibrium_iterations`` Newton steps.
    """
    Q = np.array([float(x) for x in loads])
    if Q.shape != (2,) or not np.all(np.isfinite(Q)) or np.any(Q <= 0.0):
        raise LoadError(f"loads {list(map(float, np.ravel(loads)))}: expected two positive "
                        "vertical wheel loads in N")
    pose, _ = rigid_contact(wheelset, section, pose, roll=True, tol=tol)
    e = wheelset.taping_line_offset
    yaw = pose.yaw
    q23 = Q ** (2.0 / 3.0)

    def residual(v):
        p = _moved(pose, v[0], v[1], e)
        cs = wheelset_contacts(wheelset, section, p)
        nc = [normal_contact(cs[s], material, yaw) for s in SIDES]
        F = np.array([n.vertical_force for n in nc])
        return np.maximum(F, 0.0) ** (2.0 / 3.0) - q23, nc, p

    # start: lower both wheels by the Hertz approach of a single contact of the wheel
    v = np.array(_v(pose, e))
    cs0 = wheelset_contacts(wheelset, section, pose)
    for i, s in enumerate(SIDES):
        c = cs0[s]
        k = c.lowest
        A, B = _relative_curvatures(c, yaw)
        m = material
        d0 = float(hertz.ellipse(A[k], B[k], Q[i], m.E1, m.nu1, m.E2, m.nu2).approach)
        v[i] -= d0 * np.cos(c.contact_angle[k])
    r, nc, p = residual(v)
    h = 1e-7
    for it in range(1, tol.equilibrium_iterations + 1):
        if np.all(np.abs(r) <= tol.equilibrium_rel * q23):
            return Equilibrium(pose=p, left=nc[0], right=nc[1], iterations=it,
                               residual=float(np.max(np.abs(r) / q23)))
        J = np.empty((2, 2))
        for j in range(2):
            dv = np.zeros(2)
            dv[j] = h
            J[:, j] = (residual(v - dv)[0] - r) / h  # lowering increases the force
        try:
            step = np.linalg.solve(J, r)
        except np.linalg.LinAlgError:
            step = np.zeros(2)
        if not np.all(np.isfinite(step)) or np.any(np.diag(J) <= 0.0):
            step = np.where(r < 0.0, -2e-5, 1e-5)  # a wheel without force: lower it
        step = np.clip(step, -1e-4, 1e-4)
        # damped update (v decreases when lowering)
        for damp in (1.0, 0.5, 0.25, 0.125):
            v_new = v + damp * step
            r_new, nc_new, p_new = residual(v_new)
            if np.max(np.abs(r_new)) < np.max(np.abs(r)) or damp == 0.125:
                break
        v, r, nc, p = v_new, r_new, nc_new, p_new
    raise ConvergenceError(
        f"wheelset equilibrium did not converge: relative residual "
        f"{float(np.max(np.abs(r) / q23))}", residual=float(np.max(np.abs(r) / q23)))


@dataclass(frozen=True)
class WheelsetCreep:
    """Normal and tangential contact of both wheels from :meth:`ContactEvaluator.evaluate_creep`.

    Arrays are ``(2, max_contacts, ...)`` (wheel 0 left, 1 right); row ``k`` of wheel ``w`` is
    a contact for ``k < counts[w]`` (by increasing gap, as :meth:`ContactEvaluator.evaluate`);
    rows with ``N == 0`` (gap minima that do not penetrate) carry creepages but no forces.
    Views of the evaluator's buffers: copy to keep them past the next evaluation.

    Attributes
    ----------
    counts : (2,) int
    rows : (2, max_contacts, n_columns) float
        The search and Hertz rows (:attr:`ContactEvaluator.columns`).
    N, a, b : (2, max_contacts) float
        Normal force (N) and Hertz semi-axes (m, ``a`` rolling direction).
    xi, eta, phi : (2, max_contacts) float
        Creepages (-, -, 1/m) in the contact frames.
    Fx, Fy, Mz : (2, max_contacts) float
        Creep forces (N) and spin moment (N m) on the wheel in the contact frames.
    points : (2, max_contacts, 3) float
        Contact points on the rails (global).
    frames : (2, max_contacts, 3, 3) float
        Contact frames, columns ``[t, l, n]`` (global).
    force_track, moment_track : (2, max_contacts, 3) float
        ``Fx t + Fy l + N n`` (N) and ``Mz n`` (N m) on the wheel in the track frame
        ``[t, j, k]`` at the station.
    pitch_rate : float
        Rotation rate about the axle used (rad/s; solved when not given).
    """

    counts: NDArray[np.int64]
    rows: NDArray[np.float64]
    N: NDArray[np.float64]
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    xi: NDArray[np.float64]
    eta: NDArray[np.float64]
    phi: NDArray[np.float64]
    Fx: NDArray[np.float64]
    Fy: NDArray[np.float64]
    Mz: NDArray[np.float64]
    points: NDArray[np.float64]
    frames: NDArray[np.float64]
    force_track: NDArray[np.float64]
    moment_track: NDArray[np.float64]
    pitch_rate: float


class ContactEvaluator:
    """Fast evaluation of a wheelset's contact (search and Hertz) at one station.

    The tables of both wheels and rails and the track-to-rail maps are packed once; each
    :meth:`evaluate` is one numba kernel call (``contact._kernels._evaluate_wheelset``): the
    locus search of both wheels, then per contact the penetration, curvatures, relative
    curvatures (yaw as the angle between the principal axes, lateral sum floored at
    :data:`CURVATURE_FLOOR`), the Hertz load from the penetration and the ellipse.  The
    results equal :func:`wheelset_contacts` followed by :func:`normal_contact`.

    Parameters
    ----------
    wheelset : Wheelset
    section : TrackSection
    material : Material

    Examples
    --------
    See ``benchmarks/bench_contact.py``.
    """

    #: column indices of the rows returned by :meth:`evaluate`
    columns = {name.lower()[2:]: getattr(K, name) for name in dir(K)
               if name.startswith("C_")}

    def __init__(self, wheelset: Wheelset, section: TrackSection,
                 material: Material = Material(), tol=TOL):
        self.wheelset = wheelset
        self.section = section
        self.tol = tol
        wt = [wheelset.profile(s).table(tol.wheel_step) for s in SIDES]
        rs = [section.rails[s] for s in SIDES]
        nw = max(t.y.size for t in wt)
        nr = max(r.y.size for r in rs)

        def pack(arrs, n):
            out = np.zeros((2, n))
            for i, a in enumerate(arrs):
                out[i, :a.size] = a
            return out

        self._w = tuple(pack([getattr(t, f) for t in wt], nw) for f in ("y", "z", "dz", "ddz"))
        self._nw = np.array([t.y.size for t in wt], dtype=np.int64)
        self._r = tuple(pack([getattr(r, f) for r in rs], nr)
                        for f in ("y", "z", "dz", "ddz", "k_long"))
        self._nr = np.array([r.y.size for r in rs], dtype=np.int64)
        self._Q = np.ascontiguousarray(np.stack([section._Q[s] for s in SIDES]))
        self._q0 = np.ascontiguousarray(np.stack([section._q0[s] for s in SIDES]))
        self._r0 = np.array(wheelset.radii, dtype=np.float64)
        self._rbar = float(np.mean(self._r0))
        self._e = wheelset.taping_line_offset
        self._Es = float(hertz.effective_modulus(material.E1, material.nu1, material.E2,
                                                 material.nu2))
        self._stride = max(1, int(round(tol.scan_step / tol.wheel_step)))
        self._out = np.zeros((2, tol.max_contacts, K.N_COLS_HERTZ))
        self._counts = np.zeros(2, dtype=np.int64)
        # tangential contact (:meth:`evaluate_creep`)
        self._origins = np.ascontiguousarray(np.stack([r.origin for r in rs]))
        self._frames = np.ascontiguousarray(np.stack([r.frame for r in rs]))
        self._pframes = np.ascontiguousarray(np.stack([r.profile_frame for r in rs]))
        self._A = np.ascontiguousarray(section.A, dtype=np.float64)
        self._R = np.ascontiguousarray(section.R, dtype=np.float64)
        self._kalker = material.kalker_constants
        self._creep = np.zeros((2, tol.max_contacts, K.N_CREEP))
        o, c = self._out, self._creep
        st = c.strides
        self._creep_views = WheelsetCreep(
            counts=self._counts, rows=o, N=o[:, :, K.C_N], a=o[:, :, K.C_SA],
            b=o[:, :, K.C_SB], xi=c[:, :, K.K_XI], eta=c[:, :, K.K_ETA], phi=c[:, :, K.K_PHI],
            Fx=c[:, :, K.K_FX], Fy=c[:, :, K.K_FY], Mz=c[:, :, K.K_MZ],
            points=c[:, :, K.K_P:K.K_P + 3],
            # columns t, l, n stored one after the other: frames[w, k, i, j] = c[w, k, K_T + 3j + i]
            frames=np.lib.stride_tricks.as_strided(
                c[:, :, K.K_T:], shape=(2, tol.max_contacts, 3, 3),
                strides=(st[0], st[1], st[2], 3 * st[2]), writeable=False),
            force_track=c[:, :, K.K_FT:K.K_FT + 3], moment_track=c[:, :, K.K_MT:K.K_MT + 3],
            pitch_rate=0.0)

    def evaluate(self, pose: WheelsetPose) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """Contacts of both wheels at ``pose``.

        Returns
        -------
        rows : (2, max_contacts, n_columns) float
            Row ``rows[w, k]`` (``w`` 0 left, 1 right; ``k < counts[w]``, by increasing gap)
            with the columns of :attr:`columns` (``"yw"``, ``"pen"``, ``"n"``, ``"sa"``,
            ``"sb"``, ``"pmax"``, ...).  A view of an internal buffer: copy to keep it.
        counts : (2,) int
        """
        p = np.array([pose.y, pose.z, pose.roll, pose.yaw, pose.pitch])
        t = self.tol
        K._evaluate_wheelset(p, self._rbar, self._e, self._Q, self._q0, *self._w, self._nw,
                             self._r0, *self._r, self._nr, self._Es, CURVATURE_FLOOR,
                             t.prominence, t.report_window, t.refine_abs, self._stride,
                             self._out, self._counts)
        return self._out, self._counts

    def evaluate_creep(self, pose: WheelsetPose, V: float, lateral_rate: float = 0.0,
                        vertical_rate: float = 0.0, yaw_rate: float = 0.0, roll_rate: float = 0.0,
                        pitch_rate: float | None = None, mu: float = 0.3, nx: int = 20,
                        ny: int | None = None, bound: str = "parabolic",
                        flexibility: str = "blended", direction: float = 1.0,
                        xtol: float = 1e-12) -> WheelsetCreep:
        """Search, Hertz, creepages and FASTSIM of both wheels at ``pose`` in one kernel call.

        The contact points and normals of :meth:`evaluate`; contact frames from each rail's own
        profile frame (:func:`contact.creepage.contact_frames`); the creepages of the wheelset's
        rigid motion (:func:`contact.creepage.creepages`, reference speed ``V``); FASTSIM with
        Kalker's flexibilities on every loaded contact (:func:`contact.creep.fastsim`), G and nu
        from :attr:`Material.kalker_constants`.  Equal to those public functions applied in turn
        (tested).

        Parameters
        ----------
        pose : WheelsetPose
        V : float
            Forward speed along the track tangent (m/s, > 0), the creepages' reference speed.
        lateral_rate, vertical_rate : float
            Centre velocity along the track's ``j`` and ``k`` (m/s).
        yaw_rate, roll_rate : float
            Angular rates about ``k`` and ``t`` (rad/s).
        pitch_rate : float, optional
            Rotation rate about the axle (rad/s).  ``None``: the rate at which the total rolling
            moment of the creep forces vanishes (free rolling, as the Manchester benchmark;
            Illinois regula falsi to ``xtol`` relative).
        mu : float
            Coulomb friction coefficient (>= 0).
        nx, ny, bound, flexibility
            As in :func:`contact.creep.fastsim` (``nx`` 20 here).
        direction : float
            ``+1`` or ``-1``, as in :func:`contact.creepage.contact_frames`.

        Returns
        -------
        WheelsetCreep

        Raises
        ------
        CreepError
            Non-finite or non-positive speed, non-finite rates, ``mu < 0``, bad grid or options.
        NoContactError
            ``pitch_rate=None`` and no loaded contact; ConvergenceError when no rate brackets the
            zero moment.

        Examples
        --------
        S1002 on UIC60 1:40, 3 mm shift and 7.2 mrad yaw (nose to the right), 50 um below the
        rigid contact, free rolling at 2 m/s: the yaw gives ``eta = sin(7.2 mrad)``.

        >>> from dataclasses import replace
        >>> from track.alignment import Alignment, Line
        >>> from track.profiles import RailProfile
        >>> from track.rails import RailPair
        >>> from track.surface import rail_surfaces
        >>> from contact import TrackSection, WheelProfile, Wheelset, WheelsetPose
        >>> rails = RailPair(Alignment([Line(10.0)]))
        >>> rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 1.5)
        >>> sec = TrackSection(rail_surfaces(rails, rail), 5.0)
        >>> w = WheelProfile.s1002()
        >>> ws = Wheelset(w, w, radius=0.46, pose=WheelsetPose(station=5.0, y=-3e-3, yaw=-7.2e-3))
        >>> pose, _ = rigid_contact(ws, sec)
        >>> r = ContactEvaluator(ws, sec).evaluate_creep(replace(pose, z=pose.z - 5e-5), V=2.0)
        >>> r.counts.tolist(), round(r.pitch_rate * 0.46 / 2.0, 3), r.eta[:, 0].round(4).tolist()
        ([1, 1], 1.0, [0.0072, 0.0072])
        """
        vals = [V, lateral_rate, vertical_rate, yaw_rate, roll_rate,
                0.0 if pitch_rate is None else pitch_rate, mu, xtol]
        try:
            vals = [float(x) for x in vals]
        except (TypeError, ValueError):
            raise CreepError(f"speed, rates, mu and xtol must be numbers, got {vals!r}") from None
        for name, x in zip(("V", "lateral_rate", "vertical_rate", "yaw_rate", "roll_rate",
                            "pitch_rate", "mu", "xtol"), vals):
            if not math.isfinite(x):
                raise CreepError(f"{name}={x}: expected a finite number")
        if not vals[0] > 0.0:
            raise CreepError(f"V={vals[0]} m/s: expected a positive forward speed")
        if vals[6] < 0.0:
            raise CreepError(f"mu={vals[6]}: expected a friction coefficient >= 0")
        if not vals[7] > 0.0:
            raise CreepError(f"xtol={vals[7]}: expected a positive tolerance")
        nx, ny, elliptic, kind = _fastsim_options(nx, ny, bound, flexibility, direction)
        p = np.array([pose.y, pose.z, pose.roll, pose.yaw, pose.pitch])
        t = self.tol
        G, nu = self._kalker
        rate, status = K._evaluate_creep(
            p, self._rbar, self._e, self._Q, self._q0, *self._w, self._nw, self._r0, *self._r,
            self._nr, self._Es, CURVATURE_FLOOR, t.prominence, t.report_window, t.refine_abs,
            self._stride, self._origins, self._frames, self._pframes, self._A, self._R,
            np.array(vals[:6]), pitch_rate is None, vals[7], KALKER_TABLE, vals[6], G, nu,
            kind, nx, ny, elliptic, float(direction),
            self._out, self._counts, self._creep)
        if status == 1:
            raise NoContactError(f"no loaded contact at lateral shift y={pose.y} m: the pitch rate "
                                 "of zero rolling moment is undefined")
        if status == 2:
            raise ConvergenceError("no pitch rate found with a sign change of the rolling moment "
                                   f"around V/r = {vals[0] / self._rbar} rad/s", residual=np.nan)
        return replace(self._creep_views, pitch_rate=float(rate))
