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
3. Quasi-static curving of a rigid freight bogie (22.5 t axle, 1.8 m wheelbase, S1002 on
   UIC60 1:40) through a spiral and an arc: stations converged, largest residual, contact
   evaluations and CPU time per station of :func:`contact.run.run`; side by side, the naive
   reference ``scipy.optimize.root(method="hybr")`` (MINPACK's Powell hybrid method with a
   finite-difference Jacobian) on the same two balances per station from the same start.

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
    # warm-up: the per-station kernels compile on their first call (not counted)
    equilibrium(ws, TrackSection(surf, float(u[idx[0]])), (80e3, 80e3),
                pose=WheelsetPose(station=float(u[idx[0]])))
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


def bench_quasistatic(radius: float, cant: float, speed: float, step: float, naive: int,
                      tol: float, hand: float = 1.0, bogie: bool = True) -> dict:
    import scipy.optimize

    from contact import run as CR
    from contact.sweeps import Case

    case = Case(speed=speed, cant=cant, spiral_length=100.0, radius=radius,
                tangent_length=30.0, arc_length=60.0, rails="exact", hand=hand)
    sc = case.track()
    veh = CR.Vehicle(wheel_load=110.3e3, cg_height=1.8, semi_wheelbase=0.9 if bogie else None)
    kw = dict(speed=speed, vehicle=veh, rails="exact", grid=16, geometries=("exact",))
    CR.run(sc, stations=[60.0], mode="quasistatic", strict=False, **kw)  # JIT warm-up
    c0 = time.process_time()
    res = CR.run(sc, step=step, mode="quasistatic", tol=tol, strict=False, **kw)
    cpu = time.process_time() - c0
    sol = res.solver["exact"]
    n = sol["residual"].size
    ub = res.table["u"].reshape(n, veh.n_wheelsets).mean(axis=1)
    # naive reference: MINPACK hybr per station on (y_b, psi_b), the same residuals
    st, al, _, u, _, _ = CR._prepare(sc, None, speed, ub, step, veh, "exact", 5.0, 3, 0.3,
                                     8.2e10, 0.28, 16, ("exact",), None)
    from dataclasses import replace

    st = replace(st, scan_step=CR.SCAN_STEP_QUASISTATIC, rescan=True, gap_abs=CR.QS_GAP_ABS)
    kb = al.curvature(u) if bogie else np.zeros(u.size)
    idx = np.unique(np.linspace(0, n - 1, naive).astype(int))
    ok_n, nfev, res_n = 0, [], []
    c0 = time.process_time()
    for i in idx:
        si = CR._subset(st, np.array([i]))

        def fun(x, si=si, i=i):
            r1, r2 = CR._balance(si, "exact", veh, kb[i:i + 1], x[0:1], x[1:2])
            r = np.array([r1[0], r2[0]])
            return np.where(np.isfinite(r), r, 1e3)

        out = scipy.optimize.root(fun, np.zeros(2), method="hybr",
                                  options=dict(xtol=1e-13, maxfev=200))
        r = float(np.abs(fun(out.x)).max())
        res_n.append(r)
        nfev.append(out.nfev)
        ok_n += r <= tol
    cpu_n = time.process_time() - c0
    return {"stations": n, "converged": int(np.sum(sol["residual"] <= tol)),
            "max_residual": float(sol["residual"].max()),
            "evals_mean": float(sol["evaluations"].mean()),
            "evals_max": int(sol["evaluations"].max()), "cpu_per_station": cpu / n,
            "naive_stations": int(idx.size), "naive_converged": int(ok_n),
            "naive_max_residual": float(max(res_n)), "naive_nfev_mean": float(np.mean(nfev)),
            "naive_cpu_per_station": cpu_n / idx.size,
            "naive_failed_at": [float(ub[i]) for i, r in zip(idx, res_n) if r > tol]}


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
    ap.add_argument("--cases", type=int, default=48,
                    help="cases of the sweep benchmark (default: %(default)s)")
    ap.add_argument("--max-workers", type=int, default=os.cpu_count(),
                    help="largest process pool of the sweep benchmark (default: the core "
                         "count, %(default)s)")
    ap.add_argument("--sweep-step", type=float, default=0.5,
                    help="station spacing of the sweep cases in m (default: %(default)s)")
    ap.add_argument("--skip-sweep", action="store_true", help="no sweep benchmark")
    ap.add_argument("--skip-kinematic", action="store_true", help="no kinematic run benchmark")
    ap.add_argument("--quasistatic", action="store_true",
                    help="also the quasi-static curving benchmark of a rigid bogie")
    ap.add_argument("--qs-radius", type=float, default=600.0,
                    help="quasi-static: arc radius in m (default: %(default)s)")
    ap.add_argument("--qs-cant", type=float, default=0.150,
                    help="quasi-static: cant of the arc in m (default: %(default)s)")
    ap.add_argument("--qs-speed", type=float, default=80 / 3.6,
                    help="quasi-static: speed in m/s (default: 80 km/h = %(default).3f)")
    ap.add_argument("--qs-step", type=float, default=5.0,
                    help="quasi-static: station spacing in m (default: %(default)s)")
    ap.add_argument("--qs-naive", type=int, default=12,
                    help="quasi-static: stations of the scipy hybr reference "
                         "(default: %(default)s)")
    ap.add_argument("--qs-right-hand", action="store_true",
                    help="quasi-static: a right-hand curve (default: left-hand)")
    ap.add_argument("--qs-wheelset", action="store_true",
                    help="quasi-static: a single wheelset (primary yaw stiffness 5 MN m/rad) "
                         "instead of the bogie")
    ap.add_argument("--qs-tol", type=float, default=1e-5,
                    help="quasi-static: residual tolerance relative to the wheel load "
                         "(default: %(default)s)")
    args = ap.parse_args(argv)
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.1f}")
    r = {}
    if args.quasistatic:
        q = bench_quasistatic(args.qs_radius, args.qs_cant, args.qs_speed, args.qs_step,
                              args.qs_naive, args.qs_tol, -1.0 if args.qs_right_hand else 1.0,
                              not args.qs_wheelset)
        what = "freight wheelset" if args.qs_wheelset else "rigid freight bogie"
        print(f"quasi-static curving, {what}, "
              f"{'right' if args.qs_right_hand else 'left'}-hand, R = {args.qs_radius:.0f} m, cant "
              f"{1e3 * args.qs_cant:.0f} mm, {3.6 * args.qs_speed:.0f} km/h, every "
              f"{args.qs_step} m (exact rails, FASTSIM 16x16, tolerance {args.qs_tol:g}):")
        print(f"  contact.run : {q['converged']}/{q['stations']} stations converged, largest "
              f"residual {q['max_residual']:.2e}, {q['evals_mean']:.0f} contact evaluations "
              f"per station (max {q['evals_max']}), {q['cpu_per_station']:.3f} s CPU per "
              f"station")
        print(f"  scipy hybr  : {q['naive_converged']}/{q['naive_stations']} stations "
              f"converged, largest residual {q['naive_max_residual']:.2e}, "
              f"{q['naive_nfev_mean']:.0f} evaluations per station, "
              f"{q['naive_cpu_per_station']:.3f} s CPU per station; failed at "
              f"{q['naive_failed_at']} m")
        r["quasistatic"] = q
    if not args.skip_kinematic:
        r.update(bench_run(args.length, args.step, args.element_length, args.grid, args.naive,
                           args.repeat))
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
