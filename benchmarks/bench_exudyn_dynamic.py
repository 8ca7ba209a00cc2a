"""Cables under gravity, ancf-rail next to Exudyn in one process, each at its best settings.

Run by hand::

    python benchmarks/bench_exudyn_dynamic.py
    python benchmarks/bench_exudyn_dynamic.py --cases flexible rail --sizes 8 32 --dt 2e-3

Cases (``--cases``, default all three), each released at rest from the straight reference
under g = 9.81 m/s^2 in -y:

- ``stiff``: the pendulum of Exudyn ``Examples/flexiblePendulumANCF.py``: L = 1 m,
  b = h = 0.05 m, E = 2.1e10 Pa, rho A = 10 kg/m, pinned at node 0 (position fixed, slope
  free), probe: the tip;
- ``flexible``: the flexible pendulum of Berzeri & Shabana (2000), the data of
  ``examples/flexible_pendulum.py``: L = 1.2 m, A = 0.0018 m^2, I = 1.215e-8 m^4,
  E = 0.7 MPa, rho = 5540 kg/m^3, pinned at node 0, probe: the tip;
- ``rail``: a steel rail, 60E1 section of EN 13674-1 (A = 76.70 cm^2, I_y = 3038.3 cm^4),
  E = 2.1e11 Pa, rho = 7850 kg/m^3, 20 m, pinned at both ends (positions fixed, slopes
  free), probe: the midspan node (even ``--sizes``; else the node left of midspan).

Both codes: generalised-alpha (Chung-Hulbert) with the same spectral radius (default 0.9,
Exudyn's default), the same fixed step, end time and element count. Each code runs with full
Newton (a new Jacobian every iteration) and with modified Newton (the iteration matrix kept
while Newton contracts; Exudyn's default for time integration and ancf-rail's default);
Exudyn uses EigenSparse. Newton tolerance ``--tol`` (default 1e-6): Exudyn stops on the
residual (relative ``tol``, absolute ``tol`` times the weight rho A L g), ancf-rail on the
update (``|du|_inf <= tol * L``). The ratio reported is ancf-rail's default (modified)
against the FASTER of Exudyn's two settings. Accuracy: the probe's position at ``t_end``
against each code's converged reference of the same discretisation (the same elements and
step; ancf-rail: full Newton, Newton tolerance ``--ref-tol``, default 1e-12; Exudyn: full
Newton, ``--exudyn-ref-tol``, default 1e-10; where it fails, modified Newton, then both
at tenfold larger tolerances): with equal steps this is the error of the
Newton stopping rule alone. (The two codes' element formulations differ, Exudyn's axial
strain on 5 Gauss points, ancf-rail's blended rule, ``ancf.forces``; the difference of their
references is printed as ``model diff`` and is not an error of either.) With
``--match-accuracy`` ancf-rail's tolerance starts at ``--ancf-tol`` and is lowered tenfold
until its error is at most Exudyn's; the tolerance used is printed. Wall time of the time
integration only, best of ``--repeat``; ancf-rail keeps only the first and last states
(``stride``). The first ancf-rail run (numba JIT or cache load) is reported as the cold start.

Prints a table; exits 0 with a message when Exudyn is not installed.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import _exudyn_models as xm

import ancf

G = 9.81
#: name -> (L [m], E [Pa], A [m^2], I [m^4], rho [kg/m^3], pinned at both ends)
CASES = {
    "stiff": (1.0, 2.1e10, 0.05**2, 0.05**4 / 12.0, 10.0 / 0.05**2, False),
    "flexible": (1.2, 0.7e6, 0.0018, 1.215e-8, 5540.0, False),
    "rail": (20.0, 2.1e11, 76.70e-4, 3038.3e-8, 7850.0, True),
}


def probe_node(case, n):
    """Node whose position is compared: the tip of a pendulum, midspan of the rail."""
    return n // 2 if CASES[case][5] else n


def ancf_model(case, n):
    L, E, A, I, rho, both = CASES[case]
    model = ancf.Model(ancf.CableMesh.straight(L, n), ancf.Section(E=E, A=A, I=I, rho=rho))
    model.pin(0)
    if both:
        model.pin(n)
    model.gravity((0.0, -G, 0.0))
    return model


def ancf_run(case, n, t_end, dt, rho_inf, tol, newton=None):
    """One ancf-rail run; returns (seconds, probe position (3,), result). ``newton=None``
    runs the package default."""
    model = ancf_model(case, n)
    n_steps = round(t_end / dt)
    # stride = n_steps: keep the first and the last state only (Exudyn writes no output either)
    kw = {} if newton is None else {"newton": newton}
    t0 = xm.CLOCK()
    res = ancf.solve_dynamic(model, t_end, dt, rho_inf=rho_inf, tol=tol, stride=n_steps, **kw)
    seconds = xm.CLOCK() - t0
    k = probe_node(case, n)
    probe = np.asarray(res.q[-1])[6 * k:6 * k + 3]
    return seconds, probe, res


def exudyn_run(case, n, t_end, dt, rho_inf, tol, modified_newton):
    L, E, A, I, rho, both = CASES[case]
    pin = (1, 1, 1, 0, 0, 0)
    model = xm.build_cable(n, L, E * A, E * I, rho * A, gravity=(0.0, -G, 0.0),
                           constraints0=pin, constraints1=pin if both else None)
    try:
        seconds, ok, its, jacs = xm.solve_dynamic(model, t_end, dt, rho * A * L * G,
                                                  spectral_radius=rho_inf, tol=tol,
                                                  modified_newton=modified_newton)
    except xm.load_exudyn().SolverError:  # a step failed
        return np.nan, None, -1, -1
    probe = model.node_positions()[probe_node(case, n)]
    return seconds, (probe if ok else None), its, jacs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", nargs="+", choices=sorted(CASES), default=list(CASES),
                    help="models to run (default: all)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 16, 32, 128],
                    help="element counts (default 8 16 32 128)")
    ap.add_argument("--t-end", type=float, default=1.0, help="end time [s] (default 1)")
    ap.add_argument("--dt", type=float, default=1e-3, help="time step [s] (default 1e-3)")
    ap.add_argument("--rho-inf", type=float, default=0.9,
                    help="spectral radius, both codes (default 0.9)")
    ap.add_argument("--tol", type=float, default=1e-6,
                    help="relative Newton tolerance, both codes (default 1e-6)")
    ap.add_argument("--ancf-tol", type=float, default=None,
                    help="ancf-rail's Newton tolerance on the update relative to L "
                         "(default: --tol); lower it to reach Exudyn's accuracy")
    ap.add_argument("--ref-tol", type=float, default=1e-12,
                    help="Newton tolerance of the ancf-rail reference run (default 1e-12)")
    ap.add_argument("--exudyn-ref-tol", type=float, default=1e-10,
                    help="Newton tolerance of the Exudyn reference run, full Newton "
                         "(default 1e-10)")
    ap.add_argument("--match-accuracy", action="store_true",
                    help="lower ancf-rail's tolerance tenfold from --ancf-tol until its error "
                         "is at most Exudyn's (default off)")
    ap.add_argument("--no-full", action="store_true",
                    help="skip the full-Newton timings of both codes (default: run them)")
    ap.add_argument("--repeat", type=int, default=2,
                    help="timed repetitions, the best is reported (default 2)")
    xm.add_fast_option(ap)
    xm.add_clock_option(ap)
    args = ap.parse_args(argv)
    atol = args.tol if args.ancf_tol is None else args.ancf_tol
    xm.set_clock(args.clock)
    exudyn, variant = xm.start(args.exudyn_fast)
    if exudyn is None:
        return 0
    print(f"ancf-rail {ancf.__version__}, exudyn {exudyn.__version__} ({variant})")
    ns = round(args.t_end / args.dt)
    print(f"t_end = {args.t_end} s, dt = {args.dt:g} s ({ns} steps), generalised-alpha "
          f"rho_inf = {args.rho_inf}, Newton tol {args.tol:g} (ancf-rail {atol:g}); reference: ancf-rail full "
          f"Newton, tol {args.ref_tol:g}")
    t0 = time.perf_counter()
    ancf_run("stiff", 4, 10 * args.dt, args.dt, args.rho_inf, args.tol)
    print(f"ancf-rail cold start (first run, 4 elements, 10 steps, incl. numba JIT/cache "
          f"load): {time.perf_counter() - t0:.3f} s")
    print(f"{'Wall' if args.clock == 'wall' else 'CPU'} time [s] (Newton iterations per step; Jacobian evaluations of the run); "
          "err = |probe - own converged reference| [m] at t_end")
    hdr = (f"{'case':>8} {'n_el':>5} {'ancf tol':>8} | {'ancf modified':>21} {'ancf full':>13} | "
           f"{'exudyn modified':>21} {'exudyn full':>13} | {'ratio':>5} | "
           f"{'err ancf':>9} {'err exudyn':>10} {'model diff':>10}")
    print(hdr)
    print("-" * len(hdr))
    for case in args.cases:
        for n in args.sizes:
            _, p_ref, _ = ancf_run(case, n, args.t_end, args.dt, args.rho_inf, args.ref_tol,
                                   newton="full")
            p_xref, xtol = None, args.exudyn_ref_tol
            while p_xref is None and xtol < args.tol:  # Exudyn's Newton may stall
                for modified in (False, True):
                    if p_xref is None:
                        _, p_xref, _, _ = exudyn_run(case, n, args.t_end, args.dt,
                                                     args.rho_inf, xtol, modified)
                xtol *= 10.0
            if p_xref is None:
                print(f"(no converged Exudyn reference for {case} {n}: full Newton failed "
                      f"and modified Newton from tol {args.exudyn_ref_tol:g} to {args.tol:g})")
            elif xtol > 10.0 * args.exudyn_ref_tol:
                print(f"(Exudyn reference for {case} {n} at tol {xtol / 10.0:g})")
            t = dict.fromkeys(("am", "af", "xm", "xf"), np.inf)
            p_x = p_xf = None
            its_m = jac_m = its_f = -1
            for _ in range(args.repeat):
                s, p_x, its_m, jac_m = exudyn_run(case, n, args.t_end, args.dt, args.rho_inf,
                                                  args.tol, True)
                t["xm"] = min(t["xm"], s)
                if not args.no_full:
                    s, p_xf, its_f, _ = exudyn_run(case, n, args.t_end, args.dt, args.rho_inf,
                                                   args.tol, False)
                    t["xf"] = min(t["xf"], s)
            # Exudyn's faster setting and its accuracy
            fast_m = t["xm"] <= t["xf"]
            p_fast = p_x if fast_m else p_xf
            best = min(t["xm"], t["xf"])
            err_x = (np.nan if p_fast is None or p_xref is None
                     else np.linalg.norm(p_fast - p_xref))
            tol_a = atol
            while True:
                for _ in range(args.repeat):
                    s, p_a, res_m = ancf_run(case, n, args.t_end, args.dt, args.rho_inf, tol_a)
                    t["am"] = min(t["am"], s)
                err_a = np.linalg.norm(p_a - p_ref)
                if not args.match_accuracy or not err_a > err_x or tol_a < 1e3 * args.ref_tol:
                    break
                tol_a /= 10.0
                t["am"] = np.inf
            if not args.no_full:
                for _ in range(args.repeat):
                    s, _, res_f = ancf_run(case, n, args.t_end, args.dt, args.rho_inf, tol_a,
                                           newton="full")
                    t["af"] = min(t["af"], s)
            diff = np.nan if p_xref is None else np.linalg.norm(p_ref - p_xref)
            am = f"{t['am']:7.3f} ({res_m.iterations.mean():4.2f}; {res_m.jacobians:5d})"
            af = "-" if args.no_full else f"{t['af']:7.3f} ({res_f.iterations.mean():4.2f})"
            xmod = f"{t['xm']:7.3f} ({its_m / ns:4.2f}; {jac_m:5d})"
            xf = "-" if args.no_full else f"{t['xf']:7.3f} ({its_f / ns:4.2f})"
            print(f"{case:>8} {n:5d} {tol_a:8.0e} | {am:>21} {af:>13} | {xmod:>21} {xf:>13} | "
                  f"{t['am'] / best:5.2f} | {err_a:9.2e} {err_x:10.2e} {diff:10.2e}", flush=True)
    print("(ratio = ancf-rail default (modified Newton) / the faster of Exudyn's full and "
          "modified Newton; err of Exudyn at that faster setting)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
