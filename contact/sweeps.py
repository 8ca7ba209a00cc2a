"""Scenario grids of wheelset runs through any :class:`concurrent.futures.Executor`.

:func:`sweep` expands a grid of parameters (speeds, cant gradients, spiral lengths, lateral
shifts, element lengths, ...) into :class:`Case` objects, runs each with :func:`run_case`
(:func:`contact.run.run` on a track built from the case) through an executor, and gathers a
tidy table: one row per case (``summary=True``) or per case and station, with the case's
parameters as columns.

The executor is a process pool by default; a Dask cluster's executor runs the same code
unchanged::

    from distributed import Client
    with Client("scheduler:8786") as client:
        table = sweep(grid, executor=client.get_executor())

(install the ``dask`` extra: ``pip install ancf-rail[dask]``).  A progress bar (``tqdm``
where installed, otherwise a plain text bar) is shown on standard error for long sweeps.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import time
from collections.abc import Iterable, Mapping
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from contact.errors import ContactError
from contact.run import Vehicle, run, table_to_csv, table_to_parquet

__all__ = ["Case", "cases", "run_case", "summarise", "sweep", "write_table", "PARAMETERS"]


@dataclass(frozen=True)
class Case:
    """One scenario of a sweep: a track (tangent, clothoid with a linear cant ramp, arc) and a
    run on it.  All lengths in m, speeds in m/s, angles in rad.

    Attributes
    ----------
    speed : float
    cant_gradient : float or None
        Cant rise per m along the spiral (-); sets ``cant = cant_gradient * spiral_length``
        when given.
    cant : float
        Superelevation of the outer rail in the arc (m).
    spiral_length, radius, tangent_length, arc_length : float
    hand : float
        ``+1`` left-hand curve (right rail raised), ``-1`` right-hand.
    lateral_shift, yaw : float
        Kinematic mode: constant shift and yaw of the wheelset.
    element_length : float
        ANCF rail elements (``rails="ancf"``).
    rails : {"ancf", "exact"}
    mode : {"kinematic", "quasistatic"}
    step : float
        Station spacing.
    wheel_load, cg_height, yaw_stiffness : float
        :class:`contact.run.Vehicle`.
    semi_wheelbase : float
        Half the axle spacing of a rigid bogie; 0 for a single wheelset.
    mu, grid : float, int
        Friction and FASTSIM grid.
    """

    speed: float = 20.0
    cant_gradient: float | None = None
    cant: float = 0.12
    spiral_length: float = 90.0
    radius: float = 600.0
    tangent_length: float = 20.0
    arc_length: float = 40.0
    hand: float = 1.0
    lateral_shift: float = 0.0
    yaw: float = 0.0
    element_length: float = 5.0
    rails: str = "ancf"
    mode: str = "kinematic"
    step: float = 1.0
    wheel_load: float = 80e3
    cg_height: float = 1.2
    yaw_stiffness: float = 5e6
    semi_wheelbase: float = 0.0
    mu: float = 0.3
    grid: int = 16

    @property
    def superelevation(self) -> float:
        """The arc's cant (m): ``cant_gradient * spiral_length`` or ``cant``."""
        if self.cant_gradient is not None:
            return float(self.cant_gradient) * float(self.spiral_length)
        return float(self.cant)

    def track(self):
        """The case's :class:`track.scenarios.TrackScenario` (zero grade, centre pivot)."""
        from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral
        from track.profiles import RailProfile
        from track.rails import RailPair
        from track.scenarios import TrackScenario

        h = self.superelevation
        if not 0.0 <= h < 1.5:
            raise ContactError(f"case cant {h} m: expected 0 <= cant < 1.5 m")
        k = float(np.sign(self.hand) or 1.0) / float(self.radius)
        side = "right" if k > 0 else "left"
        Lt, Ls, La = float(self.tangent_length), float(self.spiral_length), float(self.arc_length)
        sup = lambda L, a, b: Cant.superelevation(L, a, b, side=side)  # noqa: E731
        al = Alignment([Line(Lt), Spiral(Ls, 0.0, k), Arc(La, k)],
                       [Grade(Lt + Ls + La, 0.0)],
                       [sup(Lt, 0.0, 0.0), sup(Ls, 0.0, h), sup(La, h, h)],
                       rail_head_distance=1.5)
        return TrackScenario("case", al, RailPair(al), RailProfile.uic60(inclination="1:40"))


#: the parameters a grid may vary (the fields of :class:`Case`)
PARAMETERS = tuple(f.name for f in fields(Case))


def cases(grid: Mapping[str, Iterable], base: Case | None = None) -> list[Case]:
    """The Cartesian product of ``grid`` (parameter -> values) applied to ``base``.

    Examples
    --------
    >>> [c.speed for c in cases({"speed": [10.0, 20.0]})]
    [10.0, 20.0]
    """
    base = Case() if base is None else base
    names = list(grid)
    for n in names:
        if n not in PARAMETERS:
            raise ContactError(f"sweep parameter {n!r}: expected some of {list(PARAMETERS)}")
    values = [list(grid[n]) for n in names]
    for n, v in zip(names, values):
        if not v:
            raise ContactError(f"sweep parameter {n!r}: no values")
    return [replace(base, **dict(zip(names, combo))) for combo in itertools.product(*values)]


def run_case(case: Case, summary: bool = True) -> dict[str, NDArray]:
    """Run one case; its summary row (``summary=True``) or its per-station table."""
    veh = Vehicle(wheel_load=case.wheel_load, cg_height=case.cg_height,
                  yaw_stiffness=case.yaw_stiffness,
                  semi_wheelbase=case.semi_wheelbase or None)
    res = run(case.track(), speed=case.speed, step=case.step, mode=case.mode,
              lateral_shift=case.lateral_shift, yaw=case.yaw, vehicle=veh, rails=case.rails,
              element_length=case.element_length, mu=case.mu, grid=case.grid)
    return summarise(res.table) if summary else res.table


def summarise(T: Mapping[str, NDArray]) -> dict[str, NDArray]:
    """One row of key figures of a run's table (maxima over the stations).

    Columns: ``max_relative_pitch`` (rad), ``max_longitudinal_angle`` (rad), and per wheel
    and component ``max_abs_{side}_{F}`` (largest exact force, N or N m),
    ``max_abs_{side}_{F}_diff`` (largest exact - shared difference) and
    ``rel_{side}_{F}_diff`` (their ratio).
    """
    row: dict[str, float] = {
        "stations": float(len(T["u"])),
        "max_relative_pitch": float(np.abs(T["relative_pitch"]).max()),
        "max_longitudinal_angle": float(np.abs(T["longitudinal_angle_exact"]).max()),
    }
    for s in ("left", "right"):
        for c in ("Fx", "Fy", "Fz", "Mz"):
            ex = float(np.abs(T[f"{s}_{c}_exact"]).max())
            d = float(np.abs(T[f"{s}_{c}_diff"]).max()) if f"{s}_{c}_diff" in T else math.nan
            row[f"max_abs_{s}_{c}"] = ex
            row[f"max_abs_{s}_{c}_diff"] = d
            row[f"rel_{s}_{c}_diff"] = d / ex if ex > 0 else math.nan
    return {k: np.array([v]) for k, v in row.items()}


class _Progress:
    """A progress bar on standard error: tqdm where installed, else a text bar."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.n, self.enabled = total, 0, enabled
        self.t0 = time.perf_counter()
        self._tqdm = None
        if enabled:
            try:
                from tqdm import tqdm

                self._tqdm = tqdm(total=total, desc="sweep", unit="case", file=sys.stderr)
            except ImportError:
                pass

    def update(self) -> None:
        self.n += 1
        if not self.enabled:
            return
        if self._tqdm is not None:
            self._tqdm.update(1)
            return
        width = 30
        done = int(width * self.n / self.total)
        dt = time.perf_counter() - self.t0
        eta = dt / self.n * (self.total - self.n)
        print(f"\rsweep [{'#' * done}{'.' * (width - done)}] {self.n}/{self.total} "
              f"{dt:.0f} s, {eta:.0f} s left", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self._tqdm is not None:
            self._tqdm.close()
        elif self.enabled:
            print(file=sys.stderr)


def sweep(grid: Mapping[str, Iterable] | Iterable[Case], base: Case | None = None,
          executor: Executor | None = None, summary: bool = True,
          progress: bool | None = None, max_workers: int | None = None
          ) -> dict[str, NDArray]:
    """Run a grid of cases through an executor and gather a tidy table.

    Parameters
    ----------
    grid : mapping or iterable of Case
        Parameter -> values (:func:`cases`, Cartesian product over ``base``), or the cases.
    base : Case, optional
    executor : concurrent.futures.Executor, optional
        Any executor (a Dask cluster's ``client.get_executor()`` included).  Default: a
        :class:`~concurrent.futures.ProcessPoolExecutor` with ``max_workers`` processes
        (default ``os.cpu_count()``), closed afterwards.
    summary : bool
        One row per case (:func:`summarise`) or one row per case and station.
    progress : bool, optional
        Progress bar on standard error; default on for more than 4 cases.
    max_workers : int, optional

    Returns
    -------
    dict[str, (rows,) array]
        Column ``case`` (index into the case list), the case parameters, then the results;
        rows ordered by case (and station).
    """
    todo = list(grid) if not isinstance(grid, Mapping) else cases(grid, base)
    if not todo or not all(isinstance(c, Case) for c in todo):
        raise ContactError("sweep: expected a parameter grid or a non-empty list of Case")
    progress = len(todo) > 4 if progress is None else bool(progress)
    own = executor is None
    if own:
        executor = ProcessPoolExecutor(max_workers=max_workers or os.cpu_count())
    bar = _Progress(len(todo), progress)
    results: list[dict | None] = [None] * len(todo)
    try:
        futs = {executor.submit(run_case, c, summary): i for i, c in enumerate(todo)}
        for f in as_completed(futs):
            results[futs[f]] = f.result()
            bar.update()
    finally:
        bar.close()
        if own:
            executor.shutdown()
    return _concat(todo, results)


def _concat(todo: list[Case], results: list) -> dict[str, NDArray]:
    cols: dict[str, list] = {"case": []}
    params = [p for p in PARAMETERS]
    for p in params:
        cols[p] = []
    for i, (c, r) in enumerate(zip(todo, results)):
        n = len(next(iter(r.values())))
        cols["case"].append(np.full(n, i))
        d = asdict(c)
        for p in params:
            v = d[p]
            v = math.nan if v is None else v
            cols[p].append(np.full(n, v, dtype=object if isinstance(v, str) else None))
        for k, v in r.items():
            cols.setdefault(k, []).append(np.asarray(v))
    return {k: np.concatenate(v) for k, v in cols.items()}


def write_table(table: Mapping[str, NDArray], path: str | Path) -> Path:
    """Write a table as CSV (``.csv``) or Parquet (``.parquet``, needs pyarrow), atomically."""
    p = Path(path)
    if p.suffix.lower() == ".parquet":
        return table_to_parquet(dict(table), p)
    if p.suffix.lower() != ".csv":
        raise ContactError(f"table file {str(p)!r}: expected a .csv or .parquet suffix")
    table_to_csv(dict(table), p)
    return p
