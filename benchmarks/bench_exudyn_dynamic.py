"""Pinned cable swinging under gravity for 1 s, ancf-rail next to Exudyn in one process.

Run by hand::

    python benchmarks/bench_exudyn_dynamic.py
    python benchmarks/bench_exudyn_dynamic.py --sizes 8 32 --dt 2e-3

Model (the stiff flexible pendulum of Exudyn ``Examples/flexiblePendulumANCF.py``,
Berzeri & Shabana 2000): L = 1, b = h = 0.05, E = 2.1e10, rho A = 10 kg/m, released at rest
from the horizontal, pinned at node 0 (position fixed, slope free), g = 9.81 in -y.

Both codes: generalised-alpha (Chung-Hulbert) with the same spectral radius (default 0.9,
Exudyn's default), the same fixed step, end time and element count. Newton tolerance
``--tol`` (default 1e-6): Exudyn stops on the residual (relative 1e-6, absolute 1e-6 times
the weight rho A L g; it cannot reach 1e-8 from 32 elements), ancf-rail on the update
(below ``tol * L``). Both codes run with full Newton (a new Jacobian every iteration) and
with modified Newton (the iteration matrix kept while Newton contracts; Exudyn's default for
time integration, ancf-rail's ``newton="modified"``); Exudyn uses EigenSparse. Wall time of
the time integration only, best of ``--repeat``; ancf-rail keeps only the first and last
states (``stride``). The first ancf-rail run (numba JIT or cache load) is reported as the
cold start. The tip positions at ``t_end`` are printed to show that both codes compute
the same motion.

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

LEN, B, E, RHOA, G = 1.0, 0.05, 2.1e10, 10.0, 9.81
A, I = B * B, B**4 / 12.0
RHO = RHOA / A
WEIGHT = RHOA * LEN * G


def ancf_pendulum(n):
    mesh = ancf.CableMesh.straight(LEN, n)
    model = ancf.Model(mesh, ancf.Section(E=E, A=A, I=I, rho=RHO))
    model.pin(0)
    model.gravity((0.0, -G, 0.0))
    return model


def ancf_run(n, t_end, dt, rho_inf, tol, newton="full"):
    """One ancf-rail run; returns (seconds, tip (3,), result). ``newton`` is passed only when
    it is not the default, so older versions without the option still run."""
    model = ancf_pendulum(n)
    n_steps = round(t_end / dt)
    # stride = n_steps: keep the first and the last state only (Exudyn writes no output either)
    kw = {} if newton == "full" else {"newton": newton}
    t0 = time.perf_counter()
    res = ancf.solve_dynamic(model, t_end, dt, rho_inf=rho_inf, tol=tol, stride=n_steps, **kw)
    seconds = time.perf_counter() - t0
    tip = np.asarray(res.q[-1])[-6:-3]
    return seconds, tip, res


def has_modified_newton():
    try:
        ancf_run(2, 2e-3, 1e-3, 0.9, 1e-6, newton="modified")
    except TypeError:
        return False
    return True


def exudyn_run(n, t_end, dt, rho_inf, tol, modified_newton):
    model = xm.build_cable(n, LEN, E * A, E * I, RHOA, gravity=(0.0, -G, 0.0),
                           constraints0=(1, 1, 1, 0, 0, 0))
    try:
        seconds, ok, its, jacs = xm.solve_dynamic(model, t_end, dt, WEIGHT,
                                                  spectral_radius=rho_inf, tol=tol,
                                                  modified_newton=modified_newton)
    except xm.load_exudyn().SolverError:  # a step failed
        return np.nan, None, -1, -1
    tip = model.node_positions()[-1]
    return seconds, (tip if ok else None), its, jacs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 32, 128])
    ap.add_argument("--t-end", type=float, default=1.0)
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument("--rho-inf", type=float, default=0.9, help="spectral radius (both codes)")
    ap.add_argument("--tol", type=float, default=1e-6, help="relative Newton tolerance")
    ap.add_argument("--repeat", type=int, default=2)
    xm.add_fast_option(ap)
    args = ap.parse_args(argv)
    exudyn, variant = xm.start(args.exudyn_fast)
    if exudyn is None:
        return 0
    print(f"ancf-rail {ancf.__version__}, exudyn {exudyn.__version__} ({variant})")
    print(f"Pinned cable under gravity: t_end = {args.t_end} s, dt = {args.dt:g} s "
          f"({round(args.t_end / args.dt)} steps), generalised-alpha rho_inf = "
          f"{args.rho_inf}, Newton tol {args.tol:g}")
    t0 = time.perf_counter()
    ancf_run(4, 10 * args.dt, args.dt, args.rho_inf, args.tol)
    print(f"ancf-rail cold start (first run, 4 elements, 10 steps, incl. numba JIT/cache "
          f"load): {time.perf_counter() - t0:.3f} s")
    modified = has_modified_newton()
    ns = round(args.t_end / args.dt)
    print("Wall time [s] (Newton iterations per step; Jacobian evaluations of the run)")
    hdr = (f"{'n_el':>5} {'dofs':>5} | {'ancf full':>17} {'exudyn full':>17} {'ratio':>5} | "
           f"{'ancf modified':>21} {'exudyn modified':>21} {'ratio':>5} | "
           f"{'tip (x, y) ancf':>20} {'exudyn':>20}")
    print(hdr)
    print("-" * len(hdr))
    for n in args.sizes:
        t = dict.fromkeys(("af", "am", "xf", "xm"), np.inf)
        res_m, its_m, jac_m = None, -1, -1
        for _ in range(args.repeat):
            s, tip_a, res_f = ancf_run(n, args.t_end, args.dt, args.rho_inf, args.tol)
            t["af"] = min(t["af"], s)
            if modified:
                s, _, res_m = ancf_run(n, args.t_end, args.dt, args.rho_inf, args.tol,
                                       newton="modified")
                t["am"] = min(t["am"], s)
            s, tip_x, its_m, jac_m = exudyn_run(n, args.t_end, args.dt, args.rho_inf,
                                                args.tol, True)
            t["xm"] = min(t["xm"], s)
            s, _, its_f, _ = exudyn_run(n, args.t_end, args.dt, args.rho_inf, args.tol, False)
            t["xf"] = min(t["xf"], s)
        if res_m is not None:
            jac_a = getattr(res_m, "jacobians", -1)
            am = f"{t['am']:7.3f} ({res_m.iterations.mean():4.2f}; {jac_a:4d})"
            ratio_m = f"{t['am'] / t['xm']:5.2f}"
        else:
            am, ratio_m = f"{'n/a':>21}", f"{'':>5}"
        af = f"{t['af']:7.3f} ({res_f.iterations.mean():4.2f})"
        xf = f"{t['xf']:7.3f} ({its_f / ns:4.2f})"
        xmod = f"{t['xm']:7.3f} ({its_m / ns:4.2f}; {jac_m:4d})"
        xs = "failed" if tip_x is None else f"({tip_x[0]:.6f}, {tip_x[1]:.6f})"
        print(f"{n:5d} {6 * (n + 1):5d} | {af:>17} {xf:>17} {t['af'] / t['xf']:5.2f} | "
              f"{am:>21} {xmod:>21} {ratio_m} | ({tip_a[0]:.6f}, {tip_a[1]:.6f}) {xs:>20}",
              flush=True)
    print("(ratio = ancf-rail / Exudyn wall time; full: a new Jacobian every Newton iteration; "
          "modified: the iteration matrix is kept while Newton contracts, Exudyn's default)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
