r"""Wheelsets run along a track: creep forces with exact and with shared rail geometry.

:func:`run` moves a wheelset (or a rigid bogie of two) at speed ``V`` along an alignment, over
the rail surfaces swept along the rails' ANCF meshes (:meth:`track.RailPair.to_ancf` and
:class:`track.rails.AncfRailSweep`; the exact rails with ``rails="exact"``), and at every
station solves the contact twice:

``exact``
    each rail in its own profile frame :math:`P = [T, j_p, k_p]` at its own rail point: the
    frames of the two rails are pitched against each other by the relative pitch
    :math:`\Delta\beta \approx b\,(\phi' + \psi'\sin\theta)` in spirals (Marquis, Zaazaa,
    Sinokrot & Shabana, ASME J. Comput. Nonlinear Dyn. 5(1), 2010);
``shared``
    both rails in the centreline's track frame :math:`A(u)` (:class:`SharedFrameSweep`):
    parallel tangents, no relative pitch, the simplification the paper examines.

Per station and wheel: the rigid contact points (locus search of :mod:`contact.search`,
batched over all stations in :mod:`contact._run_kernels`), the wheelset's height and roll
from the contact constraint, the Hertz ellipses (:mod:`contact.hertz`) with the wheel load
shared between a wheel's contacts by their elastic approach, the creepages in each contact
frame (:mod:`contact.creepage`) with the pitch rate for zero rolling moment, FASTSIM
(:func:`contact.creep.fastsim`), and the forces in the track frame.

Modes
-----
``kinematic``
    lateral shift and yaw prescribed per station (numbers, arrays or callables of ``u``).
``quasistatic``
    lateral shift and yaw solved per station (steady curving, Elkins & Gostling, "A general
    quasi-static curving theory for railway vehicles", VSD 6, 1977): the lateral wheel-rail
    forces balance the cant-deficiency force :math:`m\,(V^2 \kappa\cos\phi + g \sin\phi)` of
    the mass the wheelset (bogie) carries, and the yaw moment of the wheel-rail forces
    balances the steering moment of a primary yaw stiffness (single wheelset) or vanishes
    about the bogie centre (rigid bogie).  The derivatives of shift and yaw along the track
    are neglected (steady state at each station).

See ``docs/runs.md`` for the model, its assumptions and measured results.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from contact import _run_kernels as RK
from contact import hertz
from contact._config import TOL
from contact._kernels import C_DDZR, C_DDZW, C_DZR, C_DZW, C_GAP, C_KLR, C_RHO, C_X, C_Y, C_YW, C_ZR
from contact.creep import fastsim
from contact.creepage import contact_frames, creepages
from contact.equilibrium import CURVATURE_FLOOR, Material
from contact.errors import ContactError, ConvergenceError, NoContactError
from contact.wheels import WheelProfile, Wheelset

__all__ = ["Vehicle", "RunResult", "SharedFrameSweep", "run", "rail_geometry", "GEOMETRIES",
           "MODES"]

GEOMETRIES = ("exact", "shared")
MODES = ("kinematic", "quasistatic")
SIDES = ("left", "right")
GRAVITY = 9.80665
#: most contact points kept per wheel
MAX_CONTACTS = 3
#: lateral scan step of the batched contact search (m); minima closer than twice merge
SCAN_STEP = 2e-3
#: golden-section refinement width of a gap minimum (m)
REFINE_ABS = 1e-9
#: gap tolerance of the rigid contact iteration (m)
GAP_ABS = 1e-10
#: pitch rate iteration: stop when the creepage changes by less than this
PITCH_ABS = 1e-9
#: station step of the central differences of the track frame (m)
FRAME_STEP = 1e-3


# ---------------------------------------------------------------------------- inputs
@dataclass(frozen=True)
class Vehicle:
    """The loads and suspension data a run needs.

    Attributes
    ----------
    wheel_load : float
        Static vertical load per wheel ``Q0`` (N).
    cg_height : float
        Height of the carried mass's centre of gravity above the rails (m); with the
        cant-deficiency force ``F`` it moves ``F h / (2 e0)`` of load to the outer wheel
        (``e0`` half the distance of the rail heads).
    yaw_stiffness : float
        Primary yaw stiffness of a single wheelset to a body that follows the track (N m/rad),
        quasi-static mode only.
    semi_wheelbase : float or None
        Half the axle spacing of a rigid two-axle bogie (m); ``None``: a single wheelset.
    """

    wheel_load: float = 80e3
    cg_height: float = 1.2
    yaw_stiffness: float = 5e6
    semi_wheelbase: float | None = None

    def __post_init__(self) -> None:
        for name in ("wheel_load", "cg_height", "yaw_stiffness"):
            v = float(getattr(self, name))
            if not math.isfinite(v) or v < 0.0 or (name == "wheel_load" and v == 0.0):
                raise ContactError(f"vehicle {name}={v}: expected a finite value "
                                   f"{'> 0' if name == 'wheel_load' else '>= 0'}")
            object.__setattr__(self, name, v)
        if self.semi_wheelbase is not None:
            a = float(self.semi_wheelbase)
            if not math.isfinite(a) or a <= 0.0:
                raise ContactError(f"vehicle semi_wheelbase={a} m: expected > 0 or None")
            object.__setattr__(self, "semi_wheelbase", a)

    @property
    def n_wheelsets(self) -> int:
        """1 for a single wheelset, 2 for a bogie."""
        return 1 if self.semi_wheelbase is None else 2

    @property
    def offsets(self) -> NDArray[np.float64]:
        """(n_wheelsets,) float: station offsets of the wheelsets from the run's station (m)."""
        if self.semi_wheelbase is None:
            return np.zeros(1)
        return np.array([self.semi_wheelbase, -self.semi_wheelbase])


class SharedFrameSweep:
    r"""A rail point with the centreline's track frame: the shared-geometry rail sweep.

    The rail point is that of ``sweep`` (exact rail or ANCF mesh); the frame is the track
    frame :math:`A(u)` of the alignment, so both rails have parallel tangents and no
    relative pitch.  Implements :class:`track.rails.RailSweep` (frame derivatives by central
    differences with step ``FRAME_STEP``).

    Parameters
    ----------
    sweep : track.rails.RailSweep
    alignment : track.Alignment

    Examples
    --------
    >>> from track.scenarios import default_track
    >>> sc = default_track()
    >>> sh = SharedFrameSweep(sc.rails.left, sc.alignment)
    >>> bool(np.allclose(sh.sweep(150.0, 0).frame, sc.alignment.frame(150.0)))
    True
    """

    def __init__(self, sweep, alignment):
        self.base = sweep
        self.alignment = alignment
        self.side = sweep.side
        self.sign = float(sweep.sign)

    @property
    def station_range(self) -> tuple[float, float]:
        return self.base.station_range

    @property
    def breakpoints(self) -> NDArray[np.float64]:
        return self.base.breakpoints

    @property
    def breakpoint_continuity(self) -> NDArray[np.int64]:
        return self.base.breakpoint_continuity

    def _frames(self, u: NDArray, der: int) -> list:
        lo, hi = self.station_range
        A = self.alignment.frame(u)
        out = [A]
        if der >= 1:
            h = FRAME_STEP
            up = self.alignment.frame(np.clip(u + h, lo, hi))
            um = self.alignment.frame(np.clip(u - h, lo, hi))
            dh = (np.clip(u + h, lo, hi) - np.clip(u - h, lo, hi))[..., None, None]
            out.append((up - um) / dh)
            if der >= 2:
                out.append((up - 2 * A + um) / (0.5 * dh) ** 2)
        return out

    def sweep(self, u: ArrayLike, der: int = 2):
        """The base sweep's rail point with the track frame (``RailSweep`` protocol)."""
        from track.rails import SweepSample

        s = self.base.sweep(u, der)
        uu = np.asarray(u, dtype=np.float64)
        P = self._frames(uu, der) + [None] * (2 - der)
        return SweepSample(s.position, s.position_u, s.position_uu, P[0], P[1], P[2])

    def position(self, u: ArrayLike, der: int = 0) -> NDArray[np.float64]:
        """Rail point (``der=0``) or its station derivatives."""
        return self.base.position(u, der)

    def profile_frame(self, u: ArrayLike) -> NDArray[np.float64]:
        """The track frames ``A(u)``."""
        return self.alignment.frame(np.asarray(u, dtype=np.float64))


def rail_geometry(rails_pair, rails: str = "ancf", element_length: float = 5.0,
                  order: int = 3, c2: bool = True) -> dict[str, dict]:
    """The rail sweeps of both geometries: ``{"exact": {side: sweep}, "shared": {...}}``.

    Parameters
    ----------
    rails_pair : track.RailPair
    rails : {"ancf", "exact"}
        Rails swept along their ANCF meshes (:class:`track.rails.AncfRailSweep` of
        :meth:`RailPair.to_ancf`) or the exact rail curves.
    element_length, order, c2
        ANCF meshes (``rails="ancf"``).

    Returns
    -------
    dict
        ``"exact"``: each rail its own profile frame; ``"shared"``: the same rail points in
        the track frame (:class:`SharedFrameSweep`).
    """
    from track.rails import AncfRailSweep

    if rails not in ("ancf", "exact"):
        raise ContactError(f"rails {rails!r}: expected 'ancf' or 'exact'")
    if rails == "ancf":
        meshes = rails_pair.to_ancf(element_length=float(element_length), order=int(order),
                                    c2=bool(c2) and int(order) == 3)
        exact = {s: AncfRailSweep(meshes[s], rails_pair.rail(s)) for s in SIDES}
    else:
        exact = {s: rails_pair.rail(s) for s in SIDES}
    al = rails_pair.alignment
    return {"exact": exact, "shared": {s: SharedFrameSweep(exact[s], al) for s in SIDES}}


# ---------------------------------------------------------------------------- result
@dataclass
class RunResult:
    """Per-station results of :func:`run`: a tidy table and the raw per-contact arrays.

    Attributes
    ----------
    table : dict[str, (rows,) array]
        One row per station and wheelset; columns listed in ``docs/runs.md`` (``u``,
        ``wheelset``, ``relative_pitch``, ``{left,right}_{Fx,Fy,Fz,Mz}_{exact,shared}``,
        ``longitudinal_angle_{exact,shared}``, normal forces, Y/Q, creepages, poses, ...).
    contacts : dict[str, dict[str, ndarray]]
        Per geometry: arrays ``(stations, wheelsets, 2 wheels, MAX_CONTACTS, ...)`` of the
        contact points (``position``, ``normal``, ``frame``, ``N``, ``a``, ``b``, ``xi``,
        ``eta``, ``phi``, ``Fx``, ``Fy``, ``Mz``; ``N = 0`` where a slot is empty).
    settings : dict
        The run's parameters.
    """

    table: dict[str, NDArray]
    contacts: dict[str, dict[str, NDArray]] = field(default_factory=dict)
    settings: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return int(next(iter(self.table.values())).shape[0])

    @property
    def columns(self) -> list[str]:
        """Column names in order."""
        return list(self.table)

    def to_csv(self, path: str | Path | None = None) -> str:
        """The table as CSV text (``%.12g``); written atomically to ``path`` when given."""
        return table_to_csv(self.table, path)

    def to_parquet(self, path: str | Path) -> Path:
        """Write the table as Parquet (needs pyarrow)."""
        return table_to_parquet(self.table, path)


def table_to_csv(table: dict[str, NDArray], path: str | Path | None = None) -> str:
    """A column table as CSV text; written atomically to ``path`` when given."""
    cols = list(table)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    arrs = [np.asarray(table[c]) for c in cols]
    for i in range(arrs[0].shape[0] if arrs else 0):
        w.writerow([_cell(a[i]) for a in arrs])
    text = buf.getvalue()
    if path is not None:
        from contact.job import write_atomic

        write_atomic(Path(path), text)
    return text


def _cell(v) -> str:
    if isinstance(v, (str, np.str_)):
        return str(v)
    if isinstance(v, (np.integer, int)) and not isinstance(v, bool):
        return str(int(v))
    return f"{float(v):.12g}"


def table_to_parquet(table: dict[str, NDArray], path: str | Path) -> Path:
    """Write a column table as Parquet (atomically; needs pyarrow)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:  # pragma: no cover - depends on the environment
        raise ContactError("Parquet output needs pyarrow (pip install pyarrow)") from None
    from contact.job import write_atomic

    sink = pa.BufferOutputStream()
    pq.write_table(pa.table({k: np.asarray(v) for k, v in table.items()}), sink)
    return write_atomic(Path(path), sink.getvalue().to_pybytes())


# ---------------------------------------------------------------------------- geometry
def _uniform(y, z, dz, ddz):
    """A profile table for the kernels: ``(x0 (1,), h (1,), z, dz, ddz)`` on uniform ``y``."""
    h = (y[-1] - y[0]) / (y.size - 1)
    if not np.allclose(np.diff(y), h, rtol=1e-9, atol=1e-15):
        raise ContactError("profile table: expected uniformly spaced lateral coordinates")
    c = np.ascontiguousarray
    return (np.array([y[0]]), np.array([h]), c(z, dtype=np.float64), c(dz, dtype=np.float64),
            c(ddz, dtype=np.float64))


def _rail_table(profile):
    lo, hi = profile.graph_range
    n = max(8, int(np.ceil((hi - lo) / TOL.rail_step)) + 1)
    y = np.linspace(lo, hi, n)
    return _uniform(y, profile.z(y), profile.z(y, der=1), profile.z(y, der=2))


def _wheel_table(profile: WheelProfile):
    t = profile.table(TOL.wheel_step)
    return _uniform(t.y, t.z, t.dz, t.ddz)


@dataclass
class _Setup:
    """Everything a station evaluation needs that does not change with the pose."""

    wheelset: Wheelset
    wheels: tuple
    rails_tab: tuple
    u: NDArray  # (n, W) stations of each wheelset
    A: NDArray  # (n, W, 3, 3)
    R: NDArray  # (n, W, 3)
    omega_A: NDArray  # (n, W, 3) track frame angular velocity per unit station (global)
    R_u: NDArray  # (n, W, 3)
    A_u: NDArray  # (n, W, 3, 3)
    F: dict  # geometry -> side -> (n, W, 3, 3)
    r: dict  # geometry -> side -> (n, W, 3)
    V: float
    mu: float
    material: Material
    G: float
    nu: float
    grid: int
    loads: NDArray  # (n, W, 2) vertical wheel loads
    F_req: NDArray  # (n, W) required lateral force (along j) on each wheelset
    geometries: tuple


def _axial(S: NDArray) -> NDArray:
    return 0.5 * np.stack([S[..., 2, 1] - S[..., 1, 2], S[..., 0, 2] - S[..., 2, 0],
                           S[..., 1, 0] - S[..., 0, 1]], axis=-1)


def _track_kinematics(al, u: NDArray):
    """Track frame, centreline point and their station derivatives (central differences of
    step ``FRAME_STEP``, centred at least one step inside the track at its ends)."""
    lo, hi = 0.0, float(al.length)
    h = FRAME_STEP
    uc = np.clip(u, lo + h, hi - h)
    up, um = uc + h, uc - h
    A = al.frame(u)
    A_u = (al.frame(up) - al.frame(um)) / (2.0 * h)
    R = al.position(u)
    Rc, Rp, Rm = al.position(uc), al.position(up), al.position(um)
    R_u = (Rp - Rm) / (2.0 * h)
    R_uu = (Rp - 2 * Rc + Rm) / h**2
    omega = _axial(A_u @ np.swapaxes(A, -1, -2))
    return A, A_u, R, R_u, R_uu, omega


# ---------------------------------------------------------------------------- evaluation
def _search(st: _Setup, geom: str, y: NDArray, yaw: NDArray):
    """Rigid contact at all stations: ``z, roll (n, W)``, rows ``(n, W, 2, K, N_COLS)``."""
    n, W = st.u.shape
    m = n * W
    z = np.zeros(m)
    roll = np.zeros(m)
    rows = np.zeros((m, 2, MAX_CONTACTS, RK.N_COLS))
    counts = np.zeros((m, 2), dtype=np.int64)
    iters = np.zeros(m, dtype=np.int64)
    wL, wR = st.wheels
    rl, rr = st.rails_tab
    span = max(wL[1][0] * (wL[2].size - 1), wR[1][0] * (wR[2].size - 1))
    ns = max(16, int(np.ceil(span / SCAN_STEP)) + 1)
    r0L, r0R = st.wheelset.radii
    f = lambda a: np.ascontiguousarray(a.reshape((m,) + a.shape[2:]))  # noqa: E731
    RK._rigid_stations(wL, wR, r0L, r0R, st.wheelset.taping_line_offset, rl, rr, f(st.A),
                       f(st.R), f(st.F[geom]["left"]), f(st.r[geom]["left"]),
                       f(st.F[geom]["right"]), f(st.r[geom]["right"]),
                       np.ascontiguousarray(y.ravel(), dtype=np.float64),
                       np.ascontiguousarray(yaw.ravel(), dtype=np.float64), ns,
                       TOL.prominence, TOL.report_window, REFINE_ABS, GAP_ABS,
                       TOL.equilibrium_iterations, z, roll, rows, counts, iters)
    bad = iters < 0
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise NoContactError(
            f"{geom} geometry: a wheel has no gap minimum over its rail's profile at station "
            f"{float(st.u.ravel()[i])} m (lateral shift {float(y.ravel()[i])} m, yaw "
            f"{float(yaw.ravel()[i])} rad): it misses the rail, or its flange reaches past "
            f"the profile's graph range on the gauge face")
    if np.any(iters > TOL.equilibrium_iterations):
        i = int(np.flatnonzero(iters > TOL.equilibrium_iterations)[0])
        raise ConvergenceError(f"rigid contact did not converge at station "
                               f"{float(st.u.ravel()[i])} m", residual=float("nan"))
    sh = (n, W)
    return z.reshape(sh), roll.reshape(sh), rows.reshape(sh + rows.shape[1:]), \
        counts.reshape(sh + (2,))


def _evaluate(st: _Setup, geom: str, y: NDArray, yaw: NDArray, y_u: NDArray | None = None,
              yaw_u: NDArray | None = None) -> dict:
    """Contacts, normal loads, creepages and creep forces at all stations for one geometry."""
    n, W = st.u.shape
    K = MAX_CONTACTS
    z, roll, rows, counts = _search(st, geom, y, yaw)
    valid = np.arange(K)[None, None, None, :] < counts[..., None]  # (n, W, 2, K)
    # ---- local -> global: rail frame with the field side to +Y
    Floc = np.stack([st.F[geom][s] * np.array([1.0, 1.0 if s == "left" else -1.0, 1.0])
                     for s in SIDES], axis=2)  # (n, W, 2, 3, 3)
    rpt = np.stack([st.r[geom][s] for s in SIDES], axis=2)  # (n, W, 2, 3)
    dzr = rows[..., C_DZR]
    cr = 1.0 / np.sqrt(1.0 + dzr**2)
    loc = np.stack([rows[..., C_X], rows[..., C_Y], rows[..., C_ZR]], axis=-1)
    nloc = np.stack([np.zeros_like(dzr), -dzr * cr, cr], axis=-1)
    P = rpt[:, :, :, None, :] + np.einsum("nwsij,nwskj->nwski", Floc, loc)
    nrm = np.einsum("nwsij,nwskj->nwski", Floc, nloc)
    # ---- curvatures and Hertz at unit load
    dzw = rows[..., C_DZW]
    cw = 1.0 / np.sqrt(1.0 + dzw**2)
    rho = np.where(valid, rows[..., C_RHO], 1.0)
    kw = np.stack([cw / rho, rows[..., C_DDZW] * cw**3], axis=-1)
    kr = np.stack([rows[..., C_KLR], -rows[..., C_DDZR] * cr**3], axis=-1)
    lat = kw[..., 1] + kr[..., 1]
    kr[..., 1] = np.where(lat < CURVATURE_FLOOR, CURVATURE_FLOOR - kw[..., 1], kr[..., 1])
    kw = np.where(valid[..., None], kw, 1.0)
    kr = np.where(valid[..., None], kr, 1.0)
    Ah, Bh = hertz.combined_curvatures(kw, kr, angle=np.abs(yaw)[:, :, None, None])
    m = st.material
    e1 = hertz.ellipse(Ah, Bh, 1.0, m.E1, m.nu1, m.E2, m.nu2)
    # ---- the wheel load shared by the elastic approach (vertical force balance)
    gap = np.where(valid, rows[..., C_GAP], np.inf)
    ap1 = e1.approach
    Q = st.loads  # (n, W, 2)
    k0 = np.argmin(gap, axis=-1)
    take = lambda a: np.take_along_axis(a, k0[..., None], axis=-1)[..., 0]  # noqa: E731
    d = take(gap) + take(ap1) * Q ** (2.0 / 3.0) / take(cr)
    for _ in range(30):
        pen = np.maximum(d[..., None] - gap, 0.0) * cr
        x = pen / ap1
        f = np.sum(x**1.5 * cr, axis=-1) - Q
        df = np.sum(1.5 * np.sqrt(x) * cr * cr / ap1, axis=-1)
        step = f / df
        d = d - step
        if np.all(np.abs(f) <= 1e-10 * Q):
            break
    pen = np.maximum(d[..., None] - gap, 0.0) * cr
    N = (pen / ap1) ** 1.5
    act = valid & (N > 1e-9 * Q[..., None])
    N = np.where(act, N, 0.0)
    scale = np.cbrt(np.where(act, N, 1.0))
    a_ax, b_ax = e1.a * scale, e1.b * scale
    # ---- kinematics of the wheelset (global)
    r0 = 0.5 * sum(st.wheelset.radii)
    hgt = r0 + z
    cz, sz, cx, sx = np.cos(yaw), np.sin(yaw), np.cos(roll), np.sin(roll)
    zero = np.zeros_like(yaw)
    B = np.stack([np.stack([cz, -sz * cx, sz * sx], -1), np.stack([sz, cz * cx, -cz * sx], -1),
                  np.stack([zero, sx, cx], -1)], axis=-2)
    Gm = st.A @ B
    axle = Gm[..., :, 1]
    cvec = np.stack([zero, y, hgt], axis=-1)
    centre = st.R + np.einsum("nwij,nwj->nwi", st.A, cvec)
    yu = np.zeros_like(y) if y_u is None else y_u
    yawu = np.zeros_like(yaw) if yaw_u is None else yaw_u
    c_u = st.R_u + np.einsum("nwij,nwj->nwi", st.A_u, cvec) + st.A[..., :, 1] * yu[..., None]
    vel = st.V * c_u
    om_rel = np.stack([zero, zero, yawu], axis=-1)
    omega0 = st.V * (st.omega_A + np.einsum("nwij,nwj->nwi", st.A, om_rel))
    # ---- contact frames: the reference rolling direction of each geometry
    Tref = Floc[..., :, 0]  # (n, W, 2, 3): rail tangent (exact) or track tangent (shared)
    idx = np.nonzero(act)
    Pm = P[idx]
    nm = nrm[idx]
    ref = np.zeros((Pm.shape[0], 3, 3))
    ref[:, :, 0] = Tref[idx[0], idx[1], idx[2]]
    frames = contact_frames(nm, ref)
    cen = centre[idx[0], idx[1]]
    c0 = creepages(Pm, frames, cen, vel[idx[0], idx[1]], omega0[idx[0], idx[1]], st.V)
    ax = axle[idx[0], idx[1]]
    c1 = creepages(Pm, frames, cen, np.zeros_like(cen), ax, st.V)
    Nm, am, bm = N[idx], a_ax[idx], b_ax[idx]
    wsid = idx[0] * W + idx[1]
    nws = n * W

    def forces(Om, sel=slice(None)):
        o = Om[wsid[sel]]
        return fastsim(c0.xi[sel] + o * c1.xi[sel], c0.eta[sel] + o * c1.eta[sel],
                       c0.phi[sel] + o * c1.phi[sel], am[sel], bm[sel], Nm[sel], st.mu, st.G,
                       st.nu, nx=st.grid)

    def moment(fx, sel=slice(None)):
        fr_ = frames[sel]
        force = fr_[:, :, 0] * fx.Fx[:, None] + fr_[:, :, 1] * fx.Fy[:, None]
        Mv = np.cross(Pm[sel] - cen[sel], force) + fr_[:, :, 2] * fx.Mz[:, None]
        return np.bincount(wsid[sel], np.sum(Mv * ax[sel], axis=1), minlength=nws)

    # pitch rate for zero rolling moment: secant steps, FASTSIM only where not converged
    rho_m = np.bincount(wsid, rho[idx] * Nm, minlength=nws) / np.maximum(
        np.bincount(wsid, Nm, minlength=nws), 1e-300)
    Om0 = st.V / np.where(rho_m > 0.0, rho_m, r0)  # rolling at the loaded mean radius
    f0 = moment(forces(Om0))
    Om1 = Om0 * (1.0 + 1e-6)
    fx = forces(Om1)
    f1 = moment(fx)
    Fx_c, Fy_c, Mz_c = fx.Fx.copy(), fx.Fy.copy(), fx.Mz.copy()
    todo = np.ones(nws, dtype=bool)
    for _ in range(30):
        den = f1 - f0
        with np.errstate(divide="ignore", invalid="ignore"):
            Om2 = np.where(todo & (den != 0.0), Om1 - f1 * (Om1 - Om0) / den, Om1)
        todo = todo & (np.abs(Om2 - Om1) * r0 > PITCH_ABS * st.V)
        Om2 = np.where(todo, Om2, Om1)  # converged: keep the rate the forces belong to
        Om0, f0 = np.where(todo, Om1, Om0), np.where(todo, f1, f0)
        Om1 = Om2
        sel = np.flatnonzero(np.isin(wsid, np.flatnonzero(todo))) if todo.any() else None
        if sel is None:
            break
        fsel = forces(Om1, sel)
        f1 = np.where(todo, moment(fsel, sel), f1)
        Fx_c[sel], Fy_c[sel], Mz_c[sel] = fsel.Fx, fsel.Fy, fsel.Mz
    else:
        raise ConvergenceError("pitch rate for zero rolling moment did not converge",
                               residual=float(np.abs(f1).max()))
    fx = type(fx)(Fx=Fx_c, Fy=Fy_c, Mz=Mz_c)
    o = Om1[wsid]
    xi, eta, phi = c0.xi + o * c1.xi, c0.eta + o * c1.eta, c0.phi + o * c1.phi
    # ---- back to (n, W, 2, K)
    def full(v, tail=()):
        out = np.zeros((n, W, 2, K) + tail)
        out[idx] = v
        return out

    fr = full(frames, (3, 3))
    res = {
        "z": z, "roll": roll, "counts": counts, "position": P, "normal": nrm, "frame": fr,
        "N": N, "a": a_ax, "b": b_ax, "xi": full(xi), "eta": full(eta), "phi": full(phi),
        "Fx": full(fx.Fx), "Fy": full(fx.Fy), "Mz": full(fx.Mz),
        "pitch_rate": Om1.reshape(n, W), "rail_y": rows[..., C_Y], "wheel_y": rows[..., C_YW],
        "contact_angle": np.arctan(dzr), "centre": centre,
    }
    return res


def _totals(st: _Setup, ev: dict) -> dict:
    """Per wheel and wheelset totals in the track frame."""
    A = st.A  # (n, W, 3, 3)
    fr, N = ev["frame"], ev["N"]
    creep = fr[..., :, 0] * ev["Fx"][..., None] + fr[..., :, 1] * ev["Fy"][..., None]
    normal = fr[..., :, 2] * N[..., None]
    spin = fr[..., :, 2] * ev["Mz"][..., None]
    At = np.swapaxes(A, -1, -2)[:, :, None, None]  # (n, W, 1, 1, 3, 3)
    def loc(v):
        return np.einsum("nwskij,nwskj->nwski", np.broadcast_to(At, v.shape[:4] + (3, 3)), v)

    creep_t, normal_t, spin_t = loc(creep), loc(normal), loc(spin)
    total_t = creep_t + normal_t
    # moment of all wheel-rail forces about the wheelset centre, track frame
    arm = ev["position"] - ev["centre"][:, :, None, None, :]
    Mg = np.cross(arm, creep + normal) + spin
    M_t = loc(Mg).sum(axis=(2, 3))
    # longitudinal creep force direction per wheel: N-weighted rolling direction
    t = np.sum(fr[..., :, 0] * N[..., None], axis=3)  # (n, W, 2, 3)
    t_loc = np.einsum("nwij,nwsj->nwsi", np.swapaxes(A, -1, -2), t)
    pitch = np.arctan2(t_loc[..., 2], t_loc[..., 0])
    return {"creep": creep_t.sum(axis=3), "spin": spin_t.sum(axis=3),
            "force": total_t.sum(axis=3), "moment": M_t, "dir_pitch": pitch}


# ---------------------------------------------------------------------------- run
def _profile_of(value, u: NDArray, name: str) -> NDArray:
    if callable(value):
        v = np.asarray(value(u), dtype=np.float64)
    else:
        v = np.asarray(value, dtype=np.float64)
    if v.ndim == 0:
        v = np.full(u.shape, float(v))
    if v.shape != u.shape:
        raise ContactError(f"{name}: expected a number, a callable of u or an array of shape "
                           f"{u.shape}, got shape {v.shape}")
    bad = ~np.isfinite(v)
    if np.any(bad):
        raise ContactError(f"{name}: non-finite value {float(v[bad][0])}")
    return v


def _stations(al, stations, step: float, offsets: NDArray) -> NDArray:
    L = float(al.length)
    lo, hi = float(max(0.0, -offsets.min())), float(L - max(0.0, offsets.max()))
    if stations is None:
        step = float(step)
        if not math.isfinite(step) or step <= 0.0:
            raise ContactError(f"station step {step} m: expected a finite length > 0")
        if hi <= lo:
            raise ContactError(f"track of {L} m shorter than the bogie's wheelbase")
        nst = int(math.floor((hi - lo) / step + 1e-9)) + 1
        return lo + step * np.arange(nst)
    u = np.atleast_1d(np.asarray(stations, dtype=np.float64))
    if u.ndim != 1 or u.size == 0:
        raise ContactError(f"stations: expected a non-empty 1-D array, got shape {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ContactError(f"stations: non-finite value {float(u[~np.isfinite(u)][0])}")
    if np.any(np.diff(u) <= 0.0):
        i = int(np.flatnonzero(np.diff(u) <= 0.0)[0])
        raise ContactError(f"stations must increase: u[{i + 1}]={float(u[i + 1])} m after "
                           f"u[{i}]={float(u[i])} m")
    if u[0] < lo - 1e-9 or u[-1] > hi + 1e-9:
        bad = u[(u < lo - 1e-9) | (u > hi + 1e-9)][0]
        raise ContactError(f"station {float(bad)} m outside [{lo}, {hi}] m (track and wheelbase)")
    return u


def _track_parts(track):
    import track as trk
    from track.scenarios import TrackScenario

    if isinstance(track, TrackScenario):
        return track.alignment, track.rails, track.profile
    if isinstance(track, trk.Alignment):
        return track, trk.RailPair(track), trk.RailProfile.uic60(inclination="1:40")
    raise ContactError(f"track must be a track.scenarios.TrackScenario or a track.Alignment, "
                       f"got {type(track).__name__}")


def run(track, wheelset: Wheelset | None = None, *, speed: float = 20.0,
        stations: ArrayLike | None = None, step: float = 0.5, mode: str = "kinematic",
        lateral_shift: float | ArrayLike | Callable = 0.0,
        yaw: float | ArrayLike | Callable = 0.0, vehicle: Vehicle | None = None,
        rails: str = "ancf", element_length: float = 5.0, order: int = 3, mu: float = 0.3,
        G: float = 8.2e10, nu: float = 0.28, grid: int = 20,
        geometries: tuple[str, ...] = GEOMETRIES, tol: float = 1e-5,
        max_iterations: int = 40, sweeps: dict | None = None,
        strict: bool = True) -> RunResult:
    r"""Run a wheelset (or a rigid bogie) along a track with exact and shared rail geometry.

    Parameters
    ----------
    track : track.scenarios.TrackScenario or track.Alignment
        Alignment, rails and rail profile (an Alignment gets UIC60 at 1:40).
    wheelset : Wheelset, optional
        Default S1002 wheels, back-to-back 1.360 m, radius 0.46 m.
    speed : float
        Forward speed ``V`` (m/s), > 0.
    stations : (n,) float, optional
        Stations of the wheelset (of the bogie centre); default every ``step`` m.
    step : float
        Station spacing (m) when ``stations`` is not given.
    mode : {"kinematic", "quasistatic"}
    lateral_shift, yaw : float, (n,) float or callable
        Kinematic mode: the wheelset's lateral shift (m, left positive) and yaw (rad) relative
        to the track frame per station (a callable is called with the stations).
    vehicle : Vehicle, optional
        Loads, centre of gravity, yaw stiffness, bogie (``semi_wheelbase``).
    rails : {"ancf", "exact"}
        Rail surfaces swept along the ANCF meshes (default) or the exact rails.
    element_length, order : float, int
        ANCF rail meshes (m; 3 Cable3 with C2 constraints, 5 Cable5).
    mu, G, nu : float
        Friction coefficient, shear modulus (Pa) and Poisson ratio of both bodies.
    grid : int
        FASTSIM elements per axis.
    geometries : tuple of {"exact", "shared"}
    tol : float
        Quasi-static mode: residual of the force balances relative to the wheel load (the
        FASTSIM grid and the pitch-rate iteration leave a noise of about 1e-6).
    max_iterations : int
        Quasi-static mode: Newton iterations.
    sweeps : dict, optional
        ``{"left": RailSweep, "right": RailSweep}``: rails already swept (e.g. the
        :class:`track.rails.AncfRailSweep` of meshes at hand); overrides ``rails``.
    strict : bool
        Quasi-static mode: raise :class:`~contact.errors.ConvergenceError` when a station does
        not converge (default); ``False`` keeps the last iterate and reports the residual in
        the column ``residual_{geometry}`` (relative to the wheel load).

    Returns
    -------
    RunResult

    Examples
    --------
    >>> from track.scenarios import default_track
    >>> res = run(default_track(), stations=[50.0, 150.0], rails="exact", grid=8)
    >>> res.table["relative_pitch"].round(6).tolist()
    [0.0, -0.001328]
    >>> T = res.table  # exact: the longitudinal creep forces pitch with the rails
    >>> bool(abs(T["longitudinal_angle_exact"][1] - T["relative_pitch"][1]) < 1e-12)
    True
    """
    al, pair, profile = _track_parts(track)
    wheelset = default_wheelset() if wheelset is None else wheelset
    if not isinstance(wheelset, Wheelset):
        raise ContactError(f"wheelset must be a Wheelset, got {type(wheelset).__name__}")
    vehicle = Vehicle() if vehicle is None else vehicle
    if mode not in MODES:
        raise ContactError(f"mode {mode!r}: expected one of {MODES}")
    V = float(speed)
    if not math.isfinite(V) or V <= 0.0:
        raise ContactError(f"speed {V} m/s: expected a finite speed > 0")
    for g in geometries:
        if g not in GEOMETRIES:
            raise ContactError(f"geometry {g!r}: expected some of {GEOMETRIES}")
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or grid < 1:
        raise ContactError(f"grid {grid!r}: expected an integer >= 1")
    mu = float(mu)
    if not math.isfinite(mu) or mu < 0.0:
        raise ContactError(f"friction coefficient mu={mu}: expected a finite value >= 0")
    material = Material.from_shear(G, nu)
    offs = vehicle.offsets
    u = _stations(al, stations, step, offs)
    uw = u[:, None] + offs[None, :]  # (n, W)
    if sweeps is not None:
        if not isinstance(sweeps, dict) or set(sweeps) != set(SIDES):
            raise ContactError("sweeps must be a dict with keys 'left' and 'right'")
        geo = {"exact": dict(sweeps)}
        rails = "given"
    else:
        geo = rail_geometry(pair, rails, element_length, order)
    A, A_u, R, R_u, R_uu, omA = _track_kinematics(al, uw)
    F, r = {}, {}
    for s in SIDES:
        smp = geo["exact"][s].sweep(uw.ravel(), 0)
        for g in geometries:
            F.setdefault(g, {})
            r.setdefault(g, {})
            F[g][s] = smp.frame.reshape(uw.shape + (3, 3)) if g == "exact" else A
            r[g][s] = smp.position.reshape(uw.shape + (3,))
    # cant-deficiency force along j and the load transfer to the outer wheel
    gvec = np.array([0.0, 0.0, -GRAVITY])
    a_j = V**2 * np.einsum("nwi,nwi->nw", R_uu, A[..., :, 1])
    g_j = np.einsum("i,nwi->nw", gvec, A[..., :, 1])
    mass = 2.0 * vehicle.wheel_load / GRAVITY
    F_req = mass * (a_j - g_j)
    e0 = 0.5 * float(al.rail_head_distance) if hasattr(al, "rail_head_distance") else 0.75
    dQ = F_req * vehicle.cg_height / (2.0 * e0)
    loads = np.stack([vehicle.wheel_load - dQ, vehicle.wheel_load + dQ], axis=-1)
    if np.any(loads <= 0.0):
        i = int(np.flatnonzero((loads <= 0.0).any(axis=-1).ravel())[0])
        raise ContactError(f"wheel unloaded by the cant deficiency at station "
                           f"{float(uw.ravel()[i])} m (load transfer {float(dQ.ravel()[i])} N)")
    st = _Setup(wheelset=wheelset, wheels=(_wheel_table(wheelset.left),
                                           _wheel_table(wheelset.right)),
                rails_tab=(_rail_table(profile), _rail_table(profile)), u=uw, A=A, R=R,
                omega_A=omA, R_u=R_u, A_u=A_u, F=F, r=r, V=V, mu=mu, material=material,
                G=float(G), nu=float(nu), grid=int(grid), loads=loads, F_req=F_req,
                geometries=tuple(geometries))
    evs, tots, poses = {}, {}, {}
    for g in geometries:
        if mode == "kinematic":
            y = np.repeat(_profile_of(lateral_shift, u, "lateral_shift")[:, None], len(offs), 1)
            ya = np.repeat(_profile_of(yaw, u, "yaw")[:, None], len(offs), 1)
            y_u = np.gradient(y, u, axis=0) if u.size > 1 else np.zeros_like(y)
            ya_u = np.gradient(ya, u, axis=0) if u.size > 1 else np.zeros_like(ya)
            ev = _evaluate(st, g, y, ya, y_u, ya_u)
        else:
            y, ya, ev, res_g = _quasistatic(st, g, vehicle, al, u, tol, max_iterations,
                                            strict)
            ev["residual"] = np.repeat(res_g[:, None], len(offs), 1)
        evs[g], tots[g], poses[g] = ev, _totals(st, ev), (y, ya)
    table = _table(st, u, offs, pair, evs, tots, poses, vehicle)
    settings = dict(mode=mode, speed=V, rails=rails, element_length=float(element_length),
                    order=int(order), mu=mu, G=float(G), nu=float(nu), grid=int(grid),
                    wheel_load=vehicle.wheel_load, semi_wheelbase=vehicle.semi_wheelbase)
    contacts = {g: {k: evs[g][k] for k in ("position", "normal", "frame", "N", "a", "b", "xi",
                                            "eta", "phi", "Fx", "Fy", "Mz")}
                for g in geometries}
    return RunResult(table=table, contacts=contacts, settings=settings)


def default_wheelset() -> Wheelset:
    """S1002 wheels (EN 13715), back-to-back 1.360 m, nominal radius 0.46 m."""
    w = WheelProfile.s1002()
    return Wheelset(w, w, back_to_back=1.360, flange_back=-0.070, radius=0.46)


def _quasistatic(st: _Setup, g: str, vehicle: Vehicle, al, u: NDArray, tol: float,
                 max_iterations: int, strict: bool = True):
    """Newton on the shift and yaw (of the wheelset, or of the bogie) at all stations."""
    n, W = st.u.shape
    kappa = al.curvature(st.u)  # (n, W)
    offs = vehicle.offsets
    Q0 = vehicle.wheel_load

    def poses(x):
        yb, psib = x[:, 0:1], x[:, 1:2]
        if W == 1:
            return np.repeat(yb, 1, 1), np.repeat(psib, 1, 1)
        a = offs[None, :]
        kb = al.curvature(u)[:, None]
        return yb + a * psib - 0.5 * kb * a**2, psib - kb * a

    def resid(x):
        y, ya = poses(x)
        ev = _evaluate(st, g, y, ya)
        t = _totals(st, ev)
        Fj = t["force"][..., 1].sum(axis=2)  # (n, W) lateral wheel-rail force on wheelsets
        Mz = t["moment"][..., 2]  # (n, W)
        r1 = (Fj - st.F_req).sum(axis=1) / Q0
        if W == 1:
            r2 = (Mz[:, 0] - vehicle.yaw_stiffness * ya[:, 0]) / (Q0 * 0.75)
        else:
            r2 = (Mz + offs[None, :] * (Fj - st.F_req)).sum(axis=1) / (Q0 * 0.75)
        return np.stack([r1, r2], axis=1), ev

    del kappa
    x = np.zeros((n, 2))
    h = np.array([1e-5, 1e-5])
    lim = np.array([1e-3, 1e-3])
    for it in range(max_iterations):
        r, ev = resid(x)
        if np.all(np.abs(r) <= tol):
            y, ya = poses(x)
            return y, ya, ev, np.abs(r).max(axis=1)
        J = np.empty((n, 2, 2))
        for j in range(2):
            xp = x.copy()
            xp[:, j] += h[j]
            J[:, :, j] = (resid(xp)[0] - r) / h[j]
        det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
        det = np.where(det == 0.0, 1e-30, det)
        dx0 = (J[:, 1, 1] * r[:, 0] - J[:, 0, 1] * r[:, 1]) / det
        dx1 = (-J[:, 1, 0] * r[:, 0] + J[:, 0, 0] * r[:, 1]) / det
        dx = -np.stack([dx0, dx1], axis=1)
        dx = np.where(np.isfinite(dx), dx, 0.0)
        # scale the step into the trust box (keeps its direction)
        sc = np.max(np.abs(dx) / lim, axis=1)
        dx = dx / np.maximum(sc, 1.0)[:, None]
        done = np.all(np.abs(r) <= tol, axis=1)
        dx[done] = 0.0
        # backtracking: halve the step where the residual norm grows
        nr = np.linalg.norm(r, axis=1)
        lam = np.ones(n)
        for _ in range(5):
            xt = x + lam[:, None] * dx
            rt = resid(xt)[0]
            worse = (np.linalg.norm(rt, axis=1) > nr) & ~done
            if not worse.any():
                break
            lam = np.where(worse, 0.5 * lam, lam)
        x = x + lam[:, None] * dx
    r, ev = resid(x)
    if not strict:
        y, ya = poses(x)
        return y, ya, ev, np.abs(r).max(axis=1)
    bad = int(np.argmax(np.abs(r).max(axis=1)))
    raise ConvergenceError(f"quasi-static curving ({g} geometry) did not converge in "
                           f"{max_iterations} iterations at station {float(u[bad])} m "
                           f"(strict=False keeps the iterate and reports the residual): "
                           f"largest relative residual {float(np.abs(r).max())}",
                           residual=float(np.abs(r).max()))


def _table(st: _Setup, u, offs, pair, evs, tots, poses, vehicle) -> dict:
    n, W = st.u.shape
    T: dict[str, NDArray] = {}
    T["u"] = st.u.ravel()
    T["wheelset"] = np.repeat(np.arange(W)[None, :], n, 0).ravel()
    T["relative_pitch"] = pair.relative_pitch(st.u.ravel())
    T["curvature"] = pair.alignment.curvature(st.u.ravel())
    T["cant_deficiency_force"] = st.F_req.ravel()
    for g in evs:
        y, ya = poses[g]
        T[f"y_{g}"] = y.ravel()
        T[f"yaw_{g}"] = ya.ravel()
        T[f"z_{g}"] = evs[g]["z"].ravel()
        T[f"roll_{g}"] = evs[g]["roll"].ravel()
        T[f"pitch_rate_{g}"] = evs[g]["pitch_rate"].ravel()
        if "residual" in evs[g]:
            T[f"residual_{g}"] = evs[g]["residual"].ravel()
    for si, s in enumerate(SIDES):
        for comp, key, k in (("Fx", "creep", 0), ("Fy", "creep", 1), ("Fz", "creep", 2),
                             ("Mz", "spin", 2)):
            for g in evs:
                T[f"{s}_{comp}_{g}"] = tots[g][key][:, :, si, k].ravel()
            if len(evs) == 2:
                T[f"{s}_{comp}_diff"] = T[f"{s}_{comp}_exact"] - T[f"{s}_{comp}_shared"]
        for g in evs:
            ev, t = evs[g], tots[g]
            T[f"{s}_N_{g}"] = ev["N"][:, :, si].sum(axis=-1).ravel()
            T[f"{s}_Y_{g}"] = t["force"][:, :, si, 1].ravel()
            T[f"{s}_Q_{g}"] = t["force"][:, :, si, 2].ravel()
            T[f"{s}_YQ_{g}"] = (t["force"][:, :, si, 1] / t["force"][:, :, si, 2]).ravel()
            Nw = ev["N"][:, :, si]
            k = np.argmax(Nw, axis=-1)[..., None]
            def pick(a, k=k, si=si):
                return np.take_along_axis(a[:, :, si], k, axis=-1)[..., 0].ravel()

            T[f"{s}_contacts_{g}"] = (Nw > 0).sum(axis=-1).ravel()
            T[f"{s}_xi_{g}"] = pick(ev["xi"])
            T[f"{s}_eta_{g}"] = pick(ev["eta"])
            T[f"{s}_phi_{g}"] = pick(ev["phi"])
            T[f"{s}_contact_angle_{g}"] = pick(ev["contact_angle"])
            T[f"{s}_rail_y_{g}"] = pick(ev["rail_y"])
    for g in evs:
        p = tots[g]["dir_pitch"]
        T[f"longitudinal_angle_{g}"] = (p[:, :, 0] - p[:, :, 1]).ravel()
    return T
