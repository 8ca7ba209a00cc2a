"""Static cantilever and membrane-locking sweep, ancf-rail next to Exudyn in one process.

Run by hand::

    python benchmarks/bench_exudyn_static.py                 # full tables
    python benchmarks/bench_exudyn_static.py --sizes 8 32    # quicker

Part 1, timing (Exudyn ``ANCFcantileverTest.py``, 3D cable): L = 2, E = 2.07e11, b = h = 0.1,
tip dead load 3 EI / L^2 in -y, clamp (position and slope direction, slope length free),
8, 32, 128 and 512 elements, the same number of equal load steps and the same relative
residual tolerance in both codes (default 1e-6: Exudyn's Newton stalls at its round-off
floor, relative residual ~1e-8 at 128 elements and ~1e-7 at 512, so 1e-6 is the tightest
tolerance both reach at every size). ancf-rail: full Newton; Exudyn: full and modified
Newton (``newton.useModifiedNewton``), the faster converged one is compared (named in the
last column); sparse LU in both (Exudyn ``EigenSparse``). Wall time of the static solve only (model building excluded),
best of ``--repeat``; the first ancf-rail solve in the process (numba JIT or cache load) is
reported separately as the cold start.

Part 2, membrane locking: 4 elements, L = 1, EI = 1, P L^2 / EI = 5, EA / EI = 1e4, 1e6,
1e8 (the setting of the issue); tip deflection error |uy - uy_ref| / L against the extensible
elastica (``tests/ancf/reference_solutions.py``), Exudyn's default cable
(``useReducedOrderIntegration=0``) and its locking-free option (``=2``) next to ancf-rail.

Prints tables; exits 0 with a message when Exudyn is not installed.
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
from tests.ancf.reference_solutions import cantilever_elastica

# case 1 of Exudyn Examples/ANCFcantileverTest.py
L1, E1, B1, RHO1 = 2.0, 2.07e11, 0.1, 7800.0
A1, I1 = B1 * B1, B1**4 / 12.0
EA1, EI1 = E1 * A1, E1 * I1
P1 = 3.0 * EI1 / L1**2
UX1, UY1 = -0.508537304326, -1.207239854550


# Exudyn's quadrature rules (useReducedOrderIntegration 0 and 2), ObjectANCFCable.rst
EXUDYN_RULES = {0: (("gauss", 5), ("gauss", 3)), 2: (("lobatto", 3), ("gauss", 2))}


def ancf_cantilever(n, length, E, A, I, rho, force, *, order=3, rules=None):
    """ancf-rail model: straight cable along +x, clamp at node 0, dead force at the tip.

    ``rules``: ``(axial, bending)`` quadrature, default ancf-rail's own."""
    mesh = ancf.CableMesh.straight(length, n, order=order)
    kw = {} if rules is None else {"axial_quadrature": rules[0], "bending_quadrature": rules[1]}
    model = ancf.Model(mesh, ancf.Section(E=E, A=A, I=I, rho=rho), **kw)
    model.clamp(0)
    model.point_force(-1, force)
    return model


def ancf_tip(result):
    """Tip displacement (3,) of a static result."""
    mesh = result.mesh
    return np.asarray(mesh.r[-1]) - np.array([mesh.x[-1], 0.0, 0.0])


def time_ancf(n, steps, tol, repeat):
    best, res = np.inf, None
    for _ in range(repeat):
        model = ancf_cantilever(n, L1, E1, A1, I1, RHO1, (0.0, -P1, 0.0))
        t0 = xm.CLOCK()
        res = ancf.solve_static(model, steps=steps, tol=tol)
        best = min(best, xm.CLOCK() - t0)
    return best, res


def time_exudyn(n, steps, tol, repeat, modified_newton=False):
    best, model, ok, its = np.inf, None, True, -1
    for _ in range(repeat):
        model = xm.build_cable(n, L1, EA1, EI1, RHO1 * A1, tip_force=(0.0, -P1, 0.0))
        try:
            t, ok, its = xm.solve_static(model, steps, tol, force_scale=P1,
                                         modified_newton=modified_newton)
        except xm.load_exudyn().SolverError:  # Newton failed
            t, ok = np.nan, False
        best = min(best, t if ok else np.inf)
    return (best if np.isfinite(best) else np.nan), model, ok, its


def time_exudyn_best(n, steps, tol, repeat):
    """Exudyn with full and with modified Newton; the faster converged one (seconds, model,
    ok, iterations, which)."""
    full = time_exudyn(n, steps, tol, repeat, False)
    mod = time_exudyn(n, steps, tol, repeat, True)
    if mod[2] and mod[0] < full[0]:
        return mod + ("modified",)
    return full + ("full",)


def part_timing(sizes, steps, tol, repeat):
    print(f"Case 1 cantilever (3D cable, FL^2/EI = 3), {steps} load steps, relative residual "
          f"tolerance {tol:g} in both codes")
    # cold start: first solve in this process (numba JIT compile or cache load)
    model = ancf_cantilever(4, L1, E1, A1, I1, RHO1, (0.0, -P1, 0.0))
    t0 = time.perf_counter()
    ancf.solve_static(model, steps=steps, tol=tol)
    cold = time.perf_counter() - t0
    print(f"ancf-rail cold start (first solve, 4 elements, incl. numba JIT/cache load): "
          f"{cold:.3f} s")
    hdr = (f"{'n_el':>5} {'dofs':>6} {'ancf [s]':>10} {'exudyn [s]':>11} {'ratio':>7} "
           f"{'it ancf':>8} {'it exu':>7} {'ancf |err|':>11} {'exudyn |err|':>12} {'exu newton':>9}")
    print(hdr)
    print("-" * len(hdr))
    rows = []
    for n in sizes:
        ta, res = time_ancf(n, steps, tol, repeat)
        tx, xmodel, ok, its, which = time_exudyn_best(n, steps, tol, repeat)
        ua = ancf_tip(res)
        ea = np.hypot(ua[0] - UX1, ua[1] - UY1)
        if ok:
            ux = xmodel.tip_displacement()
            ex = f"{np.hypot(ux[0] - UX1, ux[1] - UY1):12.2e}"
        else:
            ex = f"{'failed':>12}"
        print(f"{n:5d} {6 * (n + 1):6d} {ta:10.4f} {tx:11.4f} {ta / tx:7.2f} "
              f"{int(res.iterations.sum()):8d} {its:7d} {ea:11.2e} {ex} {which:>9}", flush=True)
        rows.append((n, ta, tx))
    print("(|err| = distance of the tip from the converged (ux, uy) = "
          f"({UX1}, {UY1}); ratio = ancf-rail / the faster of Exudyn's full and modified Newton)")
    # same element, same quadrature: the two codes must agree to the solver tolerance
    for n in (4, 16):
        model = ancf_cantilever(n, L1, E1, A1, I1, RHO1, (0.0, -P1, 0.0), rules=EXUDYN_RULES[0])
        ua = ancf_tip(ancf.solve_static(model, steps=steps, tol=1e-10))
        xmodel = xm.build_cable(n, L1, EA1, EI1, RHO1 * A1, tip_force=(0.0, -P1, 0.0))
        xm.solve_static(xmodel, steps, 1e-10, force_scale=P1)
        ux = xmodel.tip_displacement()
        print(f"cross-check, {n} elements, ancf-rail with Exudyn's quadrature (5 Gauss axial, "
              f"3 Gauss bending): |u_ancf - u_exudyn| = {np.linalg.norm(ua - ux):.2e}")
    return rows


def part_locking(n_el, steps, tol):
    print()
    print(f"Membrane locking: {n_el} elements, L = 1, EI = 1, PL^2/EI = 5; "
          "|uy - uy_ref| / L against the extensible elastica")
    hdr = (f"{'EA/EI':>8} {'ancf-rail':>10} {'exudyn 0':>10} {'exudyn 2':>10} "
           f"{'ancf rule0':>10} {'ancf rule2':>10} {'uy_ref':>14}")
    print(hdr)
    print("-" * len(hdr))
    L, EI, P = 1.0, 1.0, 5.0
    for ratio in (1e4, 1e6, 1e8):
        EA = ratio * EI
        ref = cantilever_elastica(L, EA, EI, tip_force=(0.0, -P))
        model = ancf_cantilever(n_el, L, E=EA, A=1.0, I=EI / EA, rho=1.0, force=(0.0, -P, 0.0))
        res = ancf.solve_static(model, steps=steps, tol=tol)
        cols = [abs(ancf_tip(res)[1] - ref.uy) / L]
        for red in (0, 2):
            xmodel = xm.build_cable(n_el, L, EA, EI, 1.0, tip_force=(0.0, -P, 0.0),
                                    reduced_integration=red)
            try:
                _, ok, _ = xm.solve_static(xmodel, steps, tol, force_scale=P)
            except xm.load_exudyn().SolverError:
                ok = False
            cols.append(abs(xmodel.tip_displacement()[1] - ref.uy) / L if ok else np.nan)
        for red in (0, 2):
            model = ancf_cantilever(n_el, L, E=EA, A=1.0, I=EI / EA, rho=1.0,
                                    force=(0.0, -P, 0.0), rules=EXUDYN_RULES[red])
            res = ancf.solve_static(model, steps=steps, tol=tol)
            cols.append(abs(ancf_tip(res)[1] - ref.uy) / L)
        print(f"{ratio:8.0e} " + " ".join(f"{c:10.2e}" for c in cols) + f" {ref.uy:14.10f}")
    print("(exudyn 0: default cable, 5 Gauss points axial / 3 bending; exudyn 2: "
          "useReducedOrderIntegration=2, 3 Lobatto axial / 2 Gauss bending; ancf rule0/rule2: "
          "ancf-rail with those two quadrature rules; ancf-rail: its default rules)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 32, 128, 512])
    ap.add_argument("--steps", type=int, default=10, help="load steps (both codes)")
    ap.add_argument("--tol", type=float, default=1e-6, help="relative residual tolerance")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many solves")
    ap.add_argument("--no-locking", action="store_true", help="skip the locking sweep")
    xm.add_fast_option(ap)
    xm.add_clock_option(ap)
    args = ap.parse_args(argv)
    xm.set_clock(args.clock)
    exudyn, variant = xm.start(args.exudyn_fast)
    if exudyn is None:
        return 0
    print(f"ancf-rail {ancf.__version__}, exudyn {exudyn.__version__} ({variant}), "
          f"numpy {np.__version__}")
    part_timing(args.sizes, args.steps, args.tol, args.repeat)
    if not args.no_locking:
        part_locking(4, args.steps, 1e-8)
    return 0


if __name__ == "__main__":
    sys.exit(main())
