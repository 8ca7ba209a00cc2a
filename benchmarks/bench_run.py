"""Benchmark of contact.run and contact.sweeps: stations per second and sweep speed-up.

1. A kinematic run (both geometries, exact and shared, FASTSIM on every contact) along a
   2 km track (tangent, clothoid with cant ramp, arc, clothoid, tangent) every 0.5 m on the
   ANCF rail surfaces, on one core: stations per second of CPU time and of wall time, with the
   rails' ANCF meshes built beforehand ("prepared") and included ("full").  Side by side, the
   naive per-station reference: the contact layer's per-station API
   (:class:`contact.search.TrackSection` and :func:`contact.equilibrium.equilibrium` on the
   same rail surfaces) on a sample of stations, and the agreement of the normal forces and
   contact positions at those stations.
2. A sweep of cases through process pools of 1 .. ``--max-workers`` processes: wall time and
   speed-up against one process (target >= 0.8 x processes), with the machine's core count
   and load average.

Run ``python benchmarks/bench_run.py --help`` for the options.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def _track(length: float):
    from track.scenarios import default_track

    Lt = 0.25 * length
    Ls = 0.075 * length
    La = length - 2 * Lt - 2 * Ls
    return default_track(tangent_length=Lt, spiral_length=Ls, arc_length=La,
                         vertical_curve_start=0.4 * length, vertical_curve_length=100.0)


def bench_run(length: float, step: float, element_length: float, grid: int, naive: int,
              repeat: int) -> dict:
    from contact.equilibrium import equilibrium
    from contact.run import Vehicle, default_wheelset, run
    from contact.search import TrackSection
    from contact.wheels import WheelsetPose
    from track.rails import AncfRailSweep
    from track.surface import RailSurface

    sc = _track(length)
    u = np.arange(0.0, sc.alignment.length + 1e-9, step)
    run(sc, stations=u[:4], grid=grid)  # JIT warm-up (cached kernels)
    meshes = sc.rails.to_ancf(element_length=element_length)
    sweeps = {s: AncfRailSweep(meshes[s], sc.rails.rail(s)) for s in ("left", "right")}
    veh = Vehicle(wheel_load=80e3, cg_height=0.0)  # equal wheel loads, as the reference
    best = {}
    for label, kw in (("prepared", dict(sweeps=sweeps)),
                      ("full", dict(rails="ancf", element_length=element_length))):
        cpu, wall = [], []
        for _ in range(repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            res = run(sc, stations=u, grid=grid, vehicle=veh, **kw)
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        best[label] = (min(cpu), min(wall))
    n = len(res)
    T = res.table
    # naive per-station reference on a sample of stations
    ws = default_wheelset()
    surf = {s: RailSurface(sweeps[s], sc.profile) for s in ("left", "right")}
    idx = np.linspace(0, n - 1, naive).astype(int)
    c0, t0 = time.process_time(), time.perf_counter()
    dN, dY = [], []
    for i in idx:
        sec = TrackSection(surf, float(u[i]))
        eq = equilibrium(ws, sec, (80e3, 80e3),
                         pose=WheelsetPose(station=float(u[i])))
        for side in ("left", "right"):
            nc = eq[side]
            dN.append(abs(float(nc.vertical_force) - T[f"{side}_Q_exact"][i]
                          + T[f"{side}_Fz_exact"][i]) / 80e3)
            dN.append(abs(float(np.sum(nc.N)) - T[f"{side}_N_exact"][i]) / 80e3)
            k = int(np.argmax(nc.N))
            dY.append(abs(float(nc.contacts.rail_y[k]) - T[f"{side}_rail_y_exact"][i]))
    naive_cpu = (time.process_time() - c0) / naive
    naive_wall = (time.perf_counter() - t0) / naive
    return {"stations": n, "length": float(sc.alignment.length),
            "prepared_cpu": best["prepared"][0], "prepared_wall": best["prepared"][1],
            "full_cpu": best["full"][0], "full_wall": best["full"][1],
            "naive_cpu_per_station": naive_cpu, "naive_wall_per_station": naive_wall,
            "naive_max_rel_N": max(dN), "naive_max_rail_y": max(dY)}


def bench_sweep(cases: int, max_workers: int, step: float) -> list[tuple[int, float]]:
    from contact.sweeps import Case, sweep

    grid = {"speed": list(np.linspace(10.0, 30.0, cases))}
    base = Case(step=step, spiral_length=120.0, arc_length=100.0, tangent_length=40.0)
    sweep({"speed": [20.0]}, base, max_workers=1, progress=False)  # warm caches
    out = []
    ref = None
    for w in range(1, max_workers + 1):
        t0 = time.perf_counter()
        tab = sweep(grid, base, max_workers=w, progress=False)
        dt = time.perf_counter() - t0
        if ref is None:
            ref = tab
        else:
            np.testing.assert_array_equal(tab["max_abs_left_Fy_diff"],
                                          ref["max_abs_left_Fy_diff"])
        out.append((w, dt))
    return out


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--length", type=float, default=2000.0,
                    help="track length in m (default: %(default)s)")
    ap.add_argument("--step", type=float, default=0.5,
                    help="station spacing in m (default: %(default)s)")
    ap.add_argument("--element-length", type=float, default=5.0,
                    help="ANCF rail element length in m (default: %(default)s)")
    ap.add_argument("--grid", type=int, default=16,
                    help="FASTSIM elements per axis (default: %(default)s)")
    ap.add_argument("--naive", type=int, default=12,
                    help="stations of the naive per-station reference (default: %(default)s)")
    ap.add_argument("--repeat", type=int, default=3,
                    help="repetitions of the run, best kept (default: %(default)s)")
    ap.add_argument("--cases", type=int, default=8,
                    help="cases of the sweep benchmark (default: %(default)s)")
    ap.add_argument("--max-workers", type=int, default=os.cpu_count(),
                    help="largest process pool of the sweep benchmark (default: the core "
                         "count, %(default)s)")
    ap.add_argument("--sweep-step", type=float, default=0.5,
                    help="station spacing of the sweep cases in m (default: %(default)s)")
    ap.add_argument("--skip-sweep", action="store_true", help="only the run benchmark")
    args = ap.parse_args(argv)
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.1f}")
    r = bench_run(args.length, args.step, args.element_length, args.grid, args.naive,
                  args.repeat)
    n = r["stations"]
    print(f"kinematic run, {r['length']:.0f} m every {args.step} m: {n} stations, exact and "
          f"shared geometry, FASTSIM {args.grid}x{args.grid}")
    for label in ("prepared", "full"):
        print(f"  {label:9s}: {n / r[label + '_cpu']:8.0f} stations/s CPU "
              f"({r[label + '_cpu']:.3f} s), {n / r[label + '_wall']:8.0f} stations/s wall")
    print(f"  naive per-station API (TrackSection + equilibrium, one geometry): "
          f"{1e3 * r['naive_cpu_per_station']:.1f} ms CPU per station -> speed-up "
          f"{r['naive_cpu_per_station'] * n / r['prepared_cpu']:.0f}x (for two geometries "
          f"{2 * r['naive_cpu_per_station'] * n / r['prepared_cpu']:.0f}x)")
    print(f"  agreement at {args.naive} stations: normal force {r['naive_max_rel_N']:.2e} of "
          f"the load, contact position on the rail {1e6 * r['naive_max_rail_y']:.2f} um")
    if not args.skip_sweep:
        rows = bench_sweep(args.cases, args.max_workers, args.sweep_step)
        t1 = rows[0][1]
        print(f"sweep of {args.cases} cases (process pool):")
        for w, dt in rows:
            print(f"  {w} process(es): {dt:7.2f} s wall, speed-up {t1 / dt:4.2f} "
                  f"(target >= {0.8 * w:.1f})")
        r["sweep"] = rows
    return r


if __name__ == "__main__":
    main()
