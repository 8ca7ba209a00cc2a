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
``quasistatic`` (also spelt ``quasi-static``)
    lateral shift and yaw solved per station (steady curving, Elkins & Gostling, "A general
    quasi-static curving theory for railway vehicles", VSD 6, 1977; Wickens, *Fundamentals of
    Rail Vehicle Dynamics*, 2003): the lateral wheel-rail forces balance the cant-deficiency
    force :math:`m\,(V^2 \kappa\cos\phi - g \sin\phi)` of the mass the wheelset (bogie)
    carries, and the yaw moment of the wheel-rail forces balances the steering moment of a
    primary yaw stiffness (single wheelset) or vanishes about the bogie centre (rigid bogie,
    wheelsets at ``+-a``).  The derivatives of shift and yaw along the track are neglected
    (steady state at each station).  Solved by nested, safeguarded bracketing (the lateral
    balance in the shift, inside the yaw balance in the yaw) that needs no derivatives and
    copes with the stiff, piecewise-smooth forces of flange contact; where the balance falls
    on a jump of the contact forces (the rigid contact point leaving the flange root for the
    flange) the station is the two-point contact that balances the forces.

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
#: scan step of the quasi-static mode (m): fine enough that a shallow second tread or flange
#: minimum is not missed between iterations
SCAN_STEP_QUASISTATIC = 2.5e-4
#: two gap minima of the batched search are distinct contacts if the gap rises between them by
#: more than this (m); a minimum's load counts only its depth below the col (``_share_load``),
#: so a newly separated minimum starts unloaded and a small value keeps the loads continuous
PROMINENCE = 1e-9
#: sampling step of the col between two gap minima (m), refined by a parabola
COL_STEP = 1e-4
#: golden-section refinement width of a gap minimum (m)
REFINE_ABS = 1e-9
#: gap tolerance of the rigid contact iteration (m)
GAP_ABS = 1e-10
#: pitch rate iteration: stop when the creepage changes by less than this
PITCH_ABS = 1e-9
#: pitch rate iteration: most steps, and the largest relative change of a step before the
#: rolling moment changes sign
PITCH_ITERATIONS = 60
PITCH_STEP = 0.02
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
        Per geometry: arrays ``(stations, wheelsets, 2 wheels, slots, ...)`` of the contact
        points (``MAX_CONTACTS`` slots; in quasi-static mode a multiple of it where a station
        combines contact states, whose loads and forces are then weighted) (``position``, ``normal``, ``frame``, ``N``, ``a``, ``b``, ``xi``,
        ``eta``, ``phi``, ``Fx``, ``Fy``, ``Mz``; ``N = 0`` where a slot is empty).
    settings : dict
        The run's parameters.
    solver : dict
        Quasi-static mode, per geometry: ``evaluations`` (contact evaluations per station,
        ``(stations,)`` int) and ``residual`` (relative, ``(stations,)``).
    """

    table: dict[str, NDArray]
    contacts: dict[str, dict[str, NDArray]] = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    solver: dict = field(default_factory=dict)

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
    """A profile table for the kernels: ``(y, z, dz, ddz)`` on uniformly spaced ``y`` (the
    table lookup of :func:`contact._kernels._hermite` is then a direct index)."""
    h = (y[-1] - y[0]) / (y.size - 1)
    if not np.allclose(np.diff(y), h, rtol=1e-9, atol=1e-15):
        raise ContactError("profile table: expected uniformly spaced lateral coordinates")
    c = np.ascontiguousarray
    return (c(y, dtype=np.float64), c(z, dtype=np.float64), c(dz, dtype=np.float64),
            c(ddz, dtype=np.float64))


def _rail_table(profile):
    """The rail's table ``(y, z, dz, ddz, k_long)``; ``k_long`` empty (a straight rail in its
    profile frame, see ``docs/runs.md``)."""
    lo, hi = profile.graph_range
    n = max(8, int(np.ceil((hi - lo) / TOL.rail_step)) + 1)
    y = np.linspace(lo, hi, n)
    return _uniform(y, profile.z(y), profile.z(y, der=1), profile.z(y, der=2)) + (np.zeros(0),)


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
    scan_step: float = SCAN_STEP
    rescan: bool = False
    gap_abs: float = GAP_ABS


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
def _search(st: _Setup, geom: str, y: NDArray, yaw: NDArray, missing_ok: bool = False):
    """Rigid contact at all stations: ``z, roll (n, W)``, rows ``(n, W, 2, K, N_COLS)``,
    counts ``(n, W, 2)``, cols ``(n, W, 2, K)`` (the col of each gap minimum, ``inf`` for a
    wheel's lowest); ``missing_ok``: a wheelset with a wheel without contact gets counts 0
    instead of raising."""
    n, W = st.u.shape
    m = n * W
    z = np.zeros(m)
    roll = np.zeros(m)
    rows = np.zeros((m, 2, MAX_CONTACTS, RK.N_COLS))
    counts = np.zeros((m, 2), dtype=np.int64)
    iters = np.zeros(m, dtype=np.int64)
    cols = np.full((m, 2, MAX_CONTACTS), np.inf)
    parents = np.full((m, 2, MAX_CONTACTS), -1, dtype=np.int64)
    wL, wR = st.wheels
    rl, rr = st.rails_tab
    span = max(wL[0][-1] - wL[0][0], wR[0][-1] - wR[0][0])
    ns = max(16, int(np.ceil(span / st.scan_step)) + 1)
    r0L, r0R = st.wheelset.radii
    f = lambda a: np.ascontiguousarray(a.reshape((m,) + a.shape[2:]))  # noqa: E731
    RK._rigid_stations(wL, wR, r0L, r0R, st.wheelset.taping_line_offset, rl, rr, f(st.A),
                       f(st.R), f(st.F[geom]["left"]), f(st.r[geom]["left"]),
                       f(st.F[geom]["right"]), f(st.r[geom]["right"]),
                       np.ascontiguousarray(y.ravel(), dtype=np.float64),
                       np.ascontiguousarray(yaw.ravel(), dtype=np.float64), ns,
                       PROMINENCE, TOL.report_window, REFINE_ABS, st.gap_abs,
                       TOL.equilibrium_iterations, bool(st.rescan), COL_STEP, z, roll, rows,
                       counts, iters, cols, parents)
    bad = iters < 0
    if missing_ok:  # no contact, or no rigid contact found: reported as counts 0
        counts[bad | (iters > TOL.equilibrium_iterations)] = 0
        iters[iters > TOL.equilibrium_iterations] = 0
    elif np.any(bad):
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
        counts.reshape(sh + (2,)), (cols.reshape(sh + cols.shape[1:]),
                                    parents.reshape(sh + cols.shape[1:]))


def _evaluate(st: _Setup, geom: str, y: NDArray, yaw: NDArray, y_u: NDArray | None = None,
              yaw_u: NDArray | None = None, strict: bool = True) -> dict:
    """Contacts, normal loads, creepages and creep forces at all stations for one geometry."""
    n, W = st.u.shape
    K = MAX_CONTACTS
    z, roll, rows, counts, cols = _search(st, geom, y, yaw)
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
    N = _share_load(gap, np.where(valid, cols[0], np.inf), np.where(valid, cols[1], -1), cr,
                    e1.approach, st.loads)
    Q = st.loads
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

    # pitch rate for zero rolling moment: secant steps (at most PITCH_STEP relative) until the
    # moment changes sign, then the Illinois variant of regula falsi on the bracket; FASTSIM
    # only on the wheelsets not converged
    rho_m = np.bincount(wsid, rho[idx] * Nm, minlength=nws) / np.maximum(
        np.bincount(wsid, Nm, minlength=nws), 1e-300)
    Om0 = st.V / np.where(rho_m > 0.0, rho_m, r0)  # rolling at the loaded mean radius
    f0 = moment(forces(Om0))
    Om1 = Om0 * (1.0 + 1e-6)
    fx = forces(Om1)
    f1 = moment(fx)
    Fx_c, Fy_c, Mz_c = fx.Fx.copy(), fx.Fy.copy(), fx.Mz.copy()
    todo = np.ones(nws, dtype=bool)
    brk = np.sign(f0) * np.sign(f1) < 0.0  # (Om0, f0) and (Om1, f1) bracket the root
    for _ in range(PITCH_ITERATIONS):
        den = f1 - f0
        with np.errstate(divide="ignore", invalid="ignore"):
            Om2 = Om1 - f1 * (Om1 - Om0) / den
        cap = PITCH_STEP * np.abs(Om1)
        last = Om1 - Om0
        free = ~brk
        Om2 = np.where(free & ~np.isfinite(Om2), Om1 + 2.0 * last, Om2)
        Om2 = np.where(free, Om1 + np.clip(Om2 - Om1, -cap, cap), Om2)
        lo, hi = np.minimum(Om0, Om1), np.maximum(Om0, Om1)
        Om2 = np.where(brk & ~((Om2 > lo) & (Om2 < hi)), 0.5 * (Om0 + Om1), Om2)
        todo = todo & (np.abs(Om2 - Om1) * r0 > PITCH_ABS * st.V) & (f1 != 0.0)
        if not todo.any():
            break
        sel = np.flatnonzero(np.isin(wsid, np.flatnonzero(todo)))
        fsel = forces(np.where(todo, Om2, Om1), sel)
        f2 = np.where(todo, moment(fsel, sel), f1)
        Fx_c[sel], Fy_c[sel], Mz_c[sel] = fsel.Fx, fsel.Fy, fsel.Mz
        change = np.sign(f2) * np.sign(f1) < 0.0
        keep = brk & ~change  # Illinois: the end kept again gets half its moment
        f0 = np.where(todo, np.where(change | ~brk, f1, 0.5 * f0), f0)
        Om0 = np.where(todo & (change | ~brk), Om1, Om0)
        del keep
        brk = np.where(todo, brk | change, brk)
        Om1, f1 = np.where(todo, Om2, Om1), f2
    else:
        if strict:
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
        "pitch_failed": todo.reshape(n, W),
    }
    return res


def _share_load(gap: NDArray, col: NDArray, parent: NDArray, cr: NDArray, ap1: NDArray,
                Q: NDArray) -> NDArray:
    r"""Normal forces of a wheel's contacts carrying its vertical load ``Q``.

    The wheel sinks by ``d`` below its rigid contact.  Contact ``k`` (gap ``g_k``) is a gap
    minimum separated from a lower one ``p`` (its parent) by a col of height ``c_k``; while
    ``d < c_k`` the two interpenetration lobes are apart and each penetrates by ``d - g``; past
    the col they join, and the joined depth ``(d - c_k)^+`` is split between them in the ratio
    of their own lobes' depths ``c_k - g_k : c_k - g_p``:

    .. math:: p_k = \min(d, c_k) - g_k + w_k (d - c_k)^+, \qquad
              p_p = d - g_p - \sum_{k \to p} w_k (d - c_k)^+, \qquad
              w_k = \frac{c_k - g_k}{(c_k - g_k) + (c_k - g_p)},

    (times ``cos(delta)`` along the normal), ``N = (p / delta_1)^{3/2}`` (Hertz, ``delta_1`` the
    approach at 1 N) and ``sum N cos(delta) = Q`` solved for ``d`` by Newton's method.  The
    rule does not depend on which of two minima is the lower one, and a minimum that separates
    (``c_k = g_k``) starts unloaded, so the loads are continuous in the pose where the set of
    gap minima changes (a stated approximation of the joined, non-Hertzian patch; with lobes
    apart it is the usual multi-Hertzian sharing, Piotrowski & Chollet, VSD 43, 2005).

    Parameters
    ----------
    gap, col, cr, ap1 : (..., K) float
        Gaps (``inf`` for empty slots), cols (``inf`` for the lowest), ``cos(delta)`` and the
        Hertz approach at 1 N.
    parent : (..., K) int
        Parent slot of each contact (``-1``: none).
    Q : (...) float

    Returns
    -------
    (..., K) float
    """
    K = gap.shape[-1]
    g0 = np.min(gap, axis=-1)
    k0 = np.argmin(gap, axis=-1)
    take = lambda a: np.take_along_axis(a, k0[..., None], axis=-1)[..., 0]  # noqa: E731
    child = np.isfinite(col) & (parent >= 0)
    cc = np.where(child, col, 0.0)
    gp = np.take_along_axis(np.where(np.isfinite(gap), gap, 0.0), np.maximum(parent, 0), -1)
    own, par = np.maximum(cc - gap, 0.0), np.maximum(cc - gp, 0.0)
    w = np.where(child, own / np.maximum(own + par, 1e-300), 0.0)

    def penetration(d):
        dd = d[..., None]
        join = np.where(child, np.maximum(dd - cc, 0.0), 0.0)
        pen = np.where(child, np.minimum(dd, cc), dd) - gap + w * join
        dpen = np.where(child, np.where(dd < cc, 1.0, w), 1.0)
        for j in range(K):  # the parents give up the joined depth they share
            to_j = child & (parent == j)
            pen[..., j] -= np.sum(np.where(to_j, w * join, 0.0), axis=-1)
            dpen[..., j] -= np.sum(np.where(to_j & (dd >= cc), w, 0.0), axis=-1)
        on = np.isfinite(gap) & (pen > 0.0)
        return np.where(on, pen, 0.0) * cr, np.where(on, dpen, 0.0) * cr

    d = g0 + take(ap1) * Q ** (2.0 / 3.0) / take(cr)
    for _ in range(50):
        pen, dpen = penetration(d)
        x = pen / ap1
        f = np.sum(x**1.5 * cr, axis=-1) - Q
        df = np.sum(1.5 * np.sqrt(x) * dpen * cr / ap1, axis=-1)
        d = d - f / np.maximum(df, 1e-300)
        if np.all(np.abs(f) <= 1e-10 * Q):
            break
    pen, _ = penetration(d)
    return (pen / ap1) ** 1.5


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


def _prepare(track, wheelset, speed, stations, step, vehicle, rails, element_length, order,
             mu, G, nu, grid, geometries, sweeps):
    """Validated inputs of :func:`run` and the station setup: ``(setup, alignment, rail pair,
    stations, wheelset offsets, rails label)``."""
    al, pair, profile = _track_parts(track)
    wheelset = default_wheelset() if wheelset is None else wheelset
    if not isinstance(wheelset, Wheelset):
        raise ContactError(f"wheelset must be a Wheelset, got {type(wheelset).__name__}")
    vehicle = Vehicle() if vehicle is None else vehicle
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
    return st, al, pair, u, offs, rails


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
        Quasi-static mode: residual of the force balances relative to the wheel load ``Q0``
        (lateral force) and to ``Q0 * 0.75 m`` (yaw moment); the FASTSIM grid and the
        pitch-rate iteration leave a noise of about 1e-7.
    max_iterations : int
        Quasi-static mode: evaluations of the yaw balance per station and search (each with
        the lateral balance solved, in at most 80 evaluations); where the search fails and
        ``max_iterations >= 3``, a sampling of the yaw balance (at most 80 more values) and a
        second search follow.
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
        In quasi-static mode ``RunResult.solver[geometry]`` holds ``evaluations`` (contact
        evaluations per station) and ``residual``.

    Notes
    -----
    Quasi-static curving, per station (``contact.run._quasistatic``; ``docs/runs.md``):
    unknowns the shift ``y_b`` and yaw ``psi_b`` of the wheelset, or of the rigid bogie frame
    with its wheelsets at ``+-a`` (``y_i = y_b +- a psi_b - kappa a^2/2``,
    ``psi_i = psi_b -+ kappa a``); the vertical position and roll of each wheelset from the
    rigid contact, the normal loads from the wheel loads (elastic approach, contacts joined
    past their col share the joint depth); residuals
    ``r1 = sum_i (Y_i - F_i) / Q0`` and
    ``r2 = sum_i (M_i + a_i (Y_i - F_i)) / (Q0 e0)`` (bogie) or
    ``(M - k_psi psi) / (Q0 e0)`` (wheelset), ``F_i`` the cant-deficiency force,
    ``Y_i``/``M_i`` the lateral force and yaw moment of the wheel-rail forces on wheelset ``i``.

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
    mode = "quasistatic" if mode == "quasi-static" else mode
    if mode not in MODES:
        raise ContactError(f"mode {mode!r}: expected one of {MODES}")
    vehicle = Vehicle() if vehicle is None else vehicle
    st, al, pair, u, offs, rails = _prepare(track, wheelset, speed, stations, step, vehicle,
                                            rails, element_length, order, mu, G, nu, grid,
                                            geometries, sweeps)
    V, mu = st.V, st.mu
    evs, tots, poses, solver = {}, {}, {}, {}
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
            solver[g] = {"evaluations": ev["evaluations"][:, 0].copy(),
                         "residual": res_g.copy()}
        evs[g], tots[g], poses[g] = ev, _totals(st, ev), (y, ya)
    table = _table(st, u, offs, pair, evs, tots, poses, vehicle)
    settings = dict(mode=mode, speed=V, rails=rails, element_length=float(element_length),
                    order=int(order), mu=mu, G=float(G), nu=float(nu), grid=int(grid),
                    wheel_load=vehicle.wheel_load, semi_wheelbase=vehicle.semi_wheelbase)
    contacts = {g: {k: evs[g][k] for k in ("position", "normal", "frame", "N", "a", "b", "xi",
                                            "eta", "phi", "Fx", "Fy", "Mz")}
                for g in geometries}
    return RunResult(table=table, contacts=contacts, settings=settings, solver=solver)


def default_wheelset() -> Wheelset:
    """S1002 wheels (EN 13715), back-to-back 1.360 m, nominal radius 0.46 m."""
    w = WheelProfile.s1002()
    return Wheelset(w, w, back_to_back=1.360, flange_back=-0.070, radius=0.46)


def _subset(st: _Setup, idx: NDArray) -> _Setup:
    """The setup of the stations ``idx`` only."""
    from dataclasses import replace

    arrays = {k: getattr(st, k)[idx] for k in ("u", "A", "R", "omega_A", "R_u", "A_u",
                                                "loads", "F_req")}
    arrays["F"] = {g: {s: v[idx] for s, v in d.items()} for g, d in st.F.items()}
    arrays["r"] = {g: {s: v[idx] for s, v in d.items()} for g, d in st.r.items()}
    return replace(st, **arrays)


def _balance(st: _Setup, g: str, vehicle: Vehicle, kb: NDArray, xb: NDArray, psib: NDArray,
             full: bool = False):
    """Force and moment balances of the wheelset (bogie) poses ``xb, psib (m,)``.

    Returns ``(r1, r2)`` (lateral and yaw residuals relative to ``Q0`` and ``Q0 e0``; NaN where a
    wheel finds no contact) and, with ``full``, the evaluation, its totals and the poses."""
    m, W = st.u.shape
    y, ya = _poses(vehicle, kb, xb, psib)
    counts = _search(st, g, y, ya, missing_ok=True)[3]
    ok = np.all(counts > 0, axis=(1, 2))
    r1 = np.full(m, np.nan)
    r2 = np.full(m, np.nan)
    if not ok.any():
        return (r1, r2) if not full else (r1, r2, None, None, (y, ya))
    sub = st if ok.all() else _subset(st, np.flatnonzero(ok))
    ev = _evaluate(sub, g, y[ok], ya[ok], strict=False)
    t = _totals(sub, ev)
    Q0 = vehicle.wheel_load
    e0 = QS_ARM
    Fj = t["force"][..., 1].sum(axis=2)  # (m, W) lateral wheel-rail force on the wheelsets
    Mz = t["moment"][..., 2]
    G = Fj - sub.F_req
    r1[ok] = G.sum(axis=1) / Q0
    if W == 1:
        r2[ok] = (Mz[:, 0] - vehicle.yaw_stiffness * ya[ok, 0]) / (Q0 * e0)
    else:
        r2[ok] = (Mz + vehicle.offsets[None, :] * G).sum(axis=1) / (Q0 * e0)
    failed = np.zeros(m, dtype=bool)
    failed[ok] = ev["pitch_failed"].any(axis=1)
    r1[failed] = np.nan
    r2[failed] = np.nan
    if full:
        return r1, r2, ev, t, (y, ya)
    return r1, r2


def _poses(vehicle: Vehicle, kb: NDArray, xb: NDArray, psib: NDArray):
    """Shift and yaw of each wheelset relative to its own track frame, ``(m, W)``, from the
    bogie's (or single wheelset's) shift ``xb`` and yaw ``psib`` relative to the track frame at
    the bogie centre (curvature ``kb``): ``y_i = y_b + a_i psi_b - kb a_i^2 / 2``,
    ``psi_i = psi_b - kb a_i`` (the track's chord offset and heading change at ``a_i``)."""
    a = vehicle.offsets[None, :]
    return (xb[:, None] + a * psib[:, None] - 0.5 * kb[:, None] * a**2,
            psib[:, None] - kb[:, None] * a)


def _bracket_solve(fun, x0: NDArray, step: NDArray, lim: float, ftol: float, xtol: float,
                   max_evals: int, direction: NDArray | None = None, n_aux: int = 1,
                   max_step: float = np.inf):
    r"""Roots of ``m`` independent scalar equations ``f_i(x_i) = 0``, vectorised.

    A safeguarded bracketing method for continuous, possibly very steep or jumping functions:
    from ``x0`` a first step of size ``step`` (towards the root as the sign of the slope
    ``direction`` says, always so when given; +1 first, then as the secant says, when not
    given), then secant steps, at least the last step and at
    most four times it and ``max_step``, until the sign of ``f`` changes (never beyond
    ``|x| <= lim``; where
    ``f`` is NaN the step is halved back), then the Illinois variant of regula falsi (Dowell &
    Jarratt, BIT 11, 1971) on the bracket, with a bisection step whenever the bracket has not
    halved in three steps.  Stops where ``|f| <= ftol`` or the bracket is narrower than
    ``xtol``: then ``f`` jumps across the bracket, and the root is the convex combination of
    its ends with weight ``lam = f_a / (f_a - f_b)`` on ``b`` (a set-valued completion of the
    jump, see :func:`_quasistatic`).

    ``fun(x, idx)`` returns ``(f, aux)`` at ``x`` for the problems ``idx``, ``aux (k, n_aux)``
    any values to carry along.  Returns a dict: ``a``, ``b``, ``lam``, ``aux_a``, ``aux_b``
    (the ends, equal where a root was hit), ``f`` (the residual of the combination), ``evals``
    and ``ok`` (``|f| <= ftol`` or a bracketed jump).
    """
    m = x0.size
    x = x0.astype(np.float64).copy()
    f, aux = fun(x, np.arange(m))
    f = np.asarray(f, dtype=np.float64).copy()
    aux = np.asarray(aux, dtype=np.float64).reshape(m, n_aux).copy()
    nev = np.ones(m, dtype=np.int64)
    a, fa, fa0, aux_a = x.copy(), f.copy(), f.copy(), aux.copy()
    b, fb, fb0, aux_b = x.copy(), f.copy(), f.copy(), aux.copy()
    bracketed = np.zeros(m, dtype=bool)
    jump = np.zeros(m, dtype=bool)
    active = ~(np.abs(f) <= ftol) & np.isfinite(f)
    sgn = np.ones(m) if direction is None else np.where(np.asarray(direction) < 0, -1.0, 1.0)
    dx = np.where(f > 0, -1.0, 1.0) * sgn * step
    prev_x, prev_f = np.full(m, np.nan), np.full(m, np.nan)
    side = np.zeros(m, dtype=np.int64)
    width0 = np.full(m, np.inf)
    since = np.zeros(m, dtype=np.int64)
    while True:
        idx = np.flatnonzero(active & (nev < max_evals))
        if idx.size == 0:
            break
        # ---- trial points: regula falsi (Illinois) inside a bracket, secant steps outside
        ai, bi, fai, fbi = a[idx], b[idx], fa[idx], fb[idx]
        br = bracketed[idx]
        mid = 0.5 * (ai + bi)
        w = np.abs(bi - ai)
        den = fbi - fai
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(den != 0.0, (ai * fbi - bi * fai) / den, mid)
        bis = br & (since[idx] >= 3) & (w > 0.5 * width0[idx])  # bisection safeguard
        t = np.where(bis, mid, t)
        width0[idx[bis]] = w[bis]
        since[idx[bis]] = 0
        t = np.where((t > np.minimum(ai, bi)) & (t < np.maximum(ai, bi)), t, mid)
        xi, fi, d = x[idx], f[idx], dx[idx]
        px, pf = prev_x[idx], prev_f[idx]
        has = np.isfinite(pf) & (pf != fi)
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = np.where(has, -fi * (xi - px) / (fi - pf), d)
        if direction is not None:  # the slope's sign is known: keep the way to the root
            sec = np.copysign(sec, -fi * sgn[idx])
        ad = np.abs(d)
        d = np.where(has, np.copysign(np.minimum(np.minimum(np.maximum(np.abs(sec), ad),
                                                            4.0 * ad), max_step), sec),
                     np.where(np.isfinite(pf), np.copysign(np.minimum(2.0 * ad, max_step), d),
                              d))
        xfree = np.clip(xi + d, -lim, lim)
        xt = np.where(br, t, xfree)
        dx[idx] = np.where(br, dx[idx], xfree - xi)
        ft, at = fun(xt, idx)
        ft = np.asarray(ft, dtype=np.float64)
        at = np.asarray(at, dtype=np.float64).reshape(idx.size, n_aux)
        nev[idx] += 1
        # ---- bookkeeping
        fin = np.isfinite(ft)
        nan_free = ~fin & ~br  # no contact there: step back halfway
        g = idx[nan_free]
        dx[g] = 0.5 * (xt[nan_free] - x[g])
        prev_x[g] = np.nan
        active[g[np.abs(dx[g]) < xtol]] = False
        active[idx[~fin & br]] = False
        hit = fin & (np.abs(ft) <= ftol)
        inb = fin & ~hit & br
        newb = fin & ~hit & ~br & (np.sign(ft) != np.sign(fi))
        same = fin & ~hit & ~br & ~newb
        for m in (hit, same):  # the trial point is the new iterate (and both ends)
            g = idx[m]
            if m is same:
                prev_x[g], prev_f[g] = x[g], f[g]
            x[g], f[g], aux[g] = xt[m], ft[m], at[m]
            a[g] = b[g] = xt[m]
            fa0[g] = fb0[g] = ft[m]
            aux_a[g] = aux_b[g] = at[m]
        active[idx[hit]] = False
        bracketed[idx[hit]] = False
        active[idx[same & (np.abs(xt) >= lim)]] = False
        g = idx[newb]  # a sign change: bracket between the iterate and the trial point
        bracketed[g] = True
        a[g], fa[g], fa0[g], aux_a[g] = x[g], f[g], f[g], aux[g]
        b[g], fb[g], fb0[g], aux_b[g] = xt[newb], ft[newb], ft[newb], at[newb]
        width0[g], since[g] = np.abs(xt[newb] - x[g]), 0
        x[g], f[g] = xt[newb], ft[newb]
        g = idx[inb]
        since[g] += 1
        onb = np.sign(ft[inb]) == np.sign(fb[g])
        gb, ga = g[onb], g[~onb]
        b[gb], fb[gb], fb0[gb], aux_b[gb] = xt[inb][onb], ft[inb][onb], ft[inb][onb], \
            at[inb][onb]
        side[gb] = np.where(side[gb] > 0, side[gb] + 1, 1)
        fa[gb] = np.where(side[gb] >= 2, 0.5 * fa[gb], fa[gb])  # Illinois: the end kept
        a[ga], fa[ga], fa0[ga], aux_a[ga] = xt[inb][~onb], ft[inb][~onb], ft[inb][~onb], \
            at[inb][~onb]
        side[ga] = np.where(side[ga] < 0, side[ga] - 1, -1)
        fb[ga] = np.where(side[ga] <= -2, 0.5 * fb[ga], fb[ga])  # twice gets half its value
        x[g], f[g] = xt[inb], ft[inb]
        jmp = g[np.abs(b[g] - a[g]) <= xtol]
        jump[jmp] = True
        active[jmp] = False
    # unfinished brackets and jumps: the convex combination of the ends with zero residual
    br = bracketed
    lam = np.where(br, fa0 / np.where(br, fa0 - fb0, 1.0), 0.0)
    lam = np.clip(np.where(np.isfinite(lam), lam, 0.0), 0.0, 1.0)
    fres = np.where(br, (1.0 - lam) * fa0 + lam * fb0, fa0)
    ok = (np.abs(f) <= ftol) | (br & jump)
    fres = np.where(br & ~jump, np.minimum(np.abs(fa0), np.abs(fb0)), fres)
    lam = np.where(br & ~jump, (np.abs(fb0) < np.abs(fa0)).astype(float), lam)
    return dict(a=a, b=b, lam=lam, aux_a=aux_a, aux_b=aux_b, f=fres, evals=nev, ok=ok)


#: lever arm scaling the yaw-moment residual (m): half the rail head distance of 1.5 m
QS_ARM = 0.75
#: lateral shift (m) and yaw (rad) beyond which the quasi-static solver does not search
QS_SHIFT_LIMIT = 0.010
QS_YAW_LIMIT = 0.03
#: largest steps of the bracketing searches (m, rad): a flange is not stepped over
QS_SHIFT_MAX_STEP = 5e-4
QS_YAW_MAX_STEP = 5e-4
#: first steps of the bracketing searches (m, rad)
QS_SHIFT_STEP = 2e-4
QS_YAW_STEP = 2e-4
#: gap tolerance of the rigid contact in the quasi-static mode (m)
QS_GAP_ABS = 1e-11
#: evaluations of the inner (lateral) bracketing solve per outer step
QS_INNER_EVALS = 80
#: bracket width (m, rad) below which a sign change of a balance is a jump of the forces
QS_XTOL = 1e-12
#: every this many stations are solved first; the others start from them
QS_COARSE = 8
#: sampling of the yaw balance where the secant search fails (rad, rings each side)
QS_SCAN_STEP = 1e-4
QS_SCAN_RINGS = 40


def _quasistatic(st: _Setup, g: str, vehicle: Vehicle, al, u: NDArray, tol: float,
                 max_iterations: int, strict: bool = True):
    """Quasi-static curving at all stations by nested bracketing (model in :func:`run`).

    Inner: the lateral force balance ``r1`` in the shift ``y_b`` at a given yaw ``psi_b``
    (monotone in ``y_b``: every wheel's lateral force grows towards its flange).  Outer: the
    yaw-moment balance ``r2`` in ``psi_b``, each value with the inner balance solved.  Both by
    :func:`_bracket_solve`; a station whose balance falls on a jump of the contact forces (the
    contact point leaving the tread for the flange at a conformal flange root) is the convex
    combination of the two contact states on either side, i.e. two-point contact with the load
    split that balances the forces, the lateral shift held at the jump as at a stop.  Stations
    first on a coarse subset, the others started from their neighbours' interpolated solutions.

    Returns the poses, the evaluation (the states combined, contact slots concatenated), the
    residual ``max(|r1|, |r2|)`` and the evaluations per station."""
    from dataclasses import replace

    n, W = st.u.shape
    st = replace(st, scan_step=SCAN_STEP_QUASISTATIC, rescan=True, gap_abs=QS_GAP_ABS)
    kb = al.curvature(u) if W > 1 else np.zeros(n)
    ftol_in = 0.25 * tol
    A = np.zeros((n, 2))  # outer ends: psi_a, psi_b
    MU = np.zeros(n)
    AUX = np.zeros((n, 2, 4))  # per outer end: y_a, y_b, lam, inner residual
    evals = np.zeros(n, dtype=np.int64)

    def make_outer(sub, kbs, ycur, count, scale):
        """The yaw-moment residual with the lateral balance solved (warm started at ``ycur``)."""

        def outer(psi, j):
            ss = sub if j.size == ycur.size else _subset(sub, j)
            kj = kbs[j]

            def inner(y, k):
                s2 = ss if k.size == j.size else _subset(ss, k)
                r1, r2 = _balance(s2, g, vehicle, kj[k], y, psi[k])
                return r1, r2[:, None]

            r = _bracket_solve(inner, ycur[j], np.full(j.size, QS_SHIFT_STEP * scale),
                               QS_SHIFT_LIMIT, ftol_in, QS_XTOL, QS_INNER_EVALS,
                               direction=-np.ones(j.size), max_step=QS_SHIFT_MAX_STEP)
            lam = r["lam"]
            ycur[j] = (1.0 - lam) * r["a"] + lam * r["b"]
            count[j] += r["evals"]
            r2 = (1.0 - lam) * r["aux_a"][:, 0] + lam * r["aux_b"][:, 0]
            r2 = np.where(r["ok"], r2, np.nan)
            return r2, np.stack([r["a"], r["b"], lam, r["f"]], axis=1)

        return outer

    def solve(idx, y0, psi0, scale, step=None, direction=None):
        ycur = y0.copy()
        count = np.zeros(idx.size, dtype=np.int64)
        outer = make_outer(_subset(st, idx), kb[idx], ycur, count, scale)
        step = np.full(idx.size, QS_YAW_STEP * scale) if step is None else step
        r = _bracket_solve(outer, psi0, step, QS_YAW_LIMIT, tol, QS_XTOL, max_iterations,
                           direction=direction, n_aux=4, max_step=QS_YAW_MAX_STEP)
        return r, count

    def scan(idx):
        """Brackets of the yaw balance by sampling ``psi_b`` outwards from zero in rings of
        ``QS_SCAN_STEP`` (the stations where the secant search failed: an irregular balance)."""
        m = idx.size
        both = np.concatenate([idx, idx])
        ycur = np.zeros(2 * m)
        count = np.zeros(2 * m, dtype=np.int64)
        outer = make_outer(_subset(st, both), kb[both], ycur, count, 1.0)
        f_prev, _ = outer(np.zeros(2 * m), np.arange(2 * m))
        p_prev = np.zeros(2 * m)
        y_prev = ycur.copy()
        found = np.zeros(m, dtype=bool)
        lo, ylo, dirn = np.zeros(m), np.zeros(m), np.ones(m)
        sgn = np.concatenate([np.ones(m), -np.ones(m)])
        for k in range(1, QS_SCAN_RINGS + 1):
            act = np.flatnonzero(~np.concatenate([found, found]))
            if act.size == 0:
                break
            p = sgn[act] * k * QS_SCAN_STEP
            f, _ = outer(p, act)
            change = np.isfinite(f) & np.isfinite(f_prev[act]) & (np.sign(f) != np.sign(
                f_prev[act]))
            q = np.flatnonzero(change)  # the nearest sign change of each station
            i_, first = np.unique(act[q] % m, return_index=True)
            q = q[first]
            a_ = act[q]
            found[i_] = True
            lo[i_], ylo[i_] = p_prev[a_], y_prev[a_]
            dirn[i_] = np.sign((f[q] - f_prev[a_]) / (p[q] - p_prev[a_]))
            f_prev[act], p_prev[act], y_prev[act] = f, p, ycur[act]
        return found, lo, ylo, dirn, count[:m] + count[m:]

    coarse = np.arange(0, n, QS_COARSE)
    if coarse[-1] != n - 1:
        coarse = np.append(coarse, n - 1)
    rest = np.setdiff1d(np.arange(n), coarse)
    for idx, scale in ((coarse, 1.0), (rest, 0.25)):
        if idx.size == 0:
            continue
        if scale == 1.0:
            y0, p0 = np.zeros(idx.size), np.zeros(idx.size)
        else:  # continuation: start from the neighbours' solutions
            ysol = (1 - MU[coarse]) * ((1 - AUX[coarse, 0, 2]) * AUX[coarse, 0, 0]
                                       + AUX[coarse, 0, 2] * AUX[coarse, 0, 1]) + MU[coarse] * (
                (1 - AUX[coarse, 1, 2]) * AUX[coarse, 1, 0] + AUX[coarse, 1, 2] * AUX[coarse, 1, 1])
            psol = (1 - MU[coarse]) * A[coarse, 0] + MU[coarse] * A[coarse, 1]
            y0, p0 = np.interp(u[idx], u[coarse], ysol), np.interp(u[idx], u[coarse], psol)
        r, count = solve(idx, y0, p0, scale)
        if not np.all(r["ok"]) and max_iterations >= 3:  # irregular: bracket by sampling
            again = np.flatnonzero(~r["ok"])
            found, lo, ylo, dirn, c1 = scan(idx[again])
            count[again] += c1
            if found.any():
                f_ = again[found]
                r2_, c2 = solve(idx[f_], ylo[found], lo[found], 1.0,
                                step=np.full(f_.size, QS_SCAN_STEP), direction=dirn[found])
                better = r2_["ok"] | (np.abs(r2_["f"]) < np.abs(r["f"][f_]))
                for key in r:
                    r[key][f_[better]] = r2_[key][better]
                count[f_] += c2
        A[idx, 0], A[idx, 1], MU[idx] = r["a"], r["b"], r["lam"]
        AUX[idx, 0], AUX[idx, 1] = r["aux_a"], r["aux_b"]
        evals[idx] = count
    # the (up to) four contact states of each station and their weights
    states = []
    for e, wpsi in ((0, 1.0 - MU), (1, MU)):
        lam = AUX[:, e, 2]
        for yk, wy in ((0, 1.0 - lam), (1, lam)):
            states.append((AUX[:, e, yk], A[:, e], wpsi * wy))
    used = [k for k, (_, _, w) in enumerate(states) if k == 0 or np.any(w > 0.0)]
    r1 = np.zeros(n)
    r2 = np.zeros(n)
    parts = []
    for k in used:
        yb, pb, w = states[k]
        q1, q2, ev, _, pose = _balance(st, g, vehicle, kb, yb, pb, full=True)
        if ev is None or not np.all(np.isfinite(q1)):
            bad = int(np.flatnonzero(~np.isfinite(q1))[0])
            raise NoContactError(f"quasi-static curving ({g} geometry): no contact at station "
                                 f"{float(u[bad])} m at the solver's shift {float(yb[bad])} m")
        r1 += w * q1
        r2 += w * q2
        parts.append((w, ev, pose))
    ev, (y, ya) = _mix(parts)
    res = np.maximum(np.abs(r1), np.abs(r2))
    bad = ~(res <= tol)
    if strict and bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ConvergenceError(f"quasi-static curving ({g} geometry) did not converge at "
                               f"station {float(u[i])} m (strict=False keeps the iterate and "
                               f"reports the residual): relative residual {float(res[i])} "
                               f"(tolerance {tol}) after {int(evals[i])} evaluations",
                               residual=float(res[i]))
    ev["evaluations"] = np.repeat(evals[:, None], W, 1)
    return y, ya, ev, res


#: per-contact keys of an evaluation scaled by a state's weight when states are combined
_SCALED = ("N", "Fx", "Fy", "Mz")
#: per-contact keys concatenated as they are
_PER_CONTACT = ("position", "normal", "frame", "a", "b", "xi", "eta", "phi", "rail_y",
                "wheel_y", "contact_angle")
#: per-wheelset keys averaged with the weights
_AVERAGED = ("z", "roll", "pitch_rate", "centre")


def _mix(parts):
    """Convex combination of contact states ``[(weight (n,), ev, (y, yaw)), ...]``: forces and
    normal loads scaled by the weights, contact slots concatenated, poses averaged."""
    if len(parts) == 1:
        return parts[0][1], parts[0][2]
    out = {}
    for key in _SCALED:
        out[key] = np.concatenate([w[:, None, None, None] * ev[key] for w, ev, _ in parts],
                                  axis=3)
    for key in _PER_CONTACT:
        out[key] = np.concatenate([ev[key] for _, ev, _ in parts], axis=3)
    for key in _AVERAGED:
        out[key] = sum(w.reshape((-1,) + (1,) * (ev[key].ndim - 1)) * ev[key]
                       for w, ev, _ in parts)
    out["counts"] = sum(np.where(w[:, None, None] > 0, ev["counts"], 0) for w, ev, _ in parts)
    y = sum(w[:, None] * p[0] for w, _, p in parts)
    ya = sum(w[:, None] * p[1] for w, _, p in parts)
    return out, (y, ya)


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
