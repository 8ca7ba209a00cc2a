"""Achieved floating-point rate of the time-integration kernels against their arithmetic.

Run by hand::

    python benchmarks/bench_flops.py
    python benchmarks/bench_flops.py --sizes 8 128 --case rail --calls 20000

For cables of ``--sizes`` Cable3 elements (the models of ``bench_exudyn_dynamic.py``), each
kernel is called ``--calls`` times (scaled down with the size) from a numba loop, so the time
per call excludes Python dispatch, and its floating-point operations are counted
analytically from the code (a square root or a division counted as one operation, a fused
multiply-add as two):

- residual (``ancf._kernels._cable_residual``, the modified-Newton iterations of
  ``solve_dynamic``): per element ``na (13 nf + 11) + nb (24 nf + 59)`` for the axial
  (``na`` samples) and bending (``nb`` points) terms, ``nf`` nodal vectors, plus 2 per
  nonzero of the constraint matrix ``T`` in the gather ``q = q_p + T d`` and in the scatter
  ``T^T f``;
- tangent (``ancf._kernels._system_eval`` with the tangent): the residual, plus per axial
  sample ``30 + 19 nf (nf + 1) / 2`` (the 3x3 block ``h`` and the upper block triangle) and per
  bending point ``~400 + 67 nf (nf + 1) / 2`` (the 3x3 Hessian blocks and the block
  triangle), plus ``3 nd^2`` for the band assembly of an element's ``nd x nd`` tangent;
- band LU (``_band_lu``, partial pivoting, no interchange in these models): ``n kl (2 ku +
  1)``; band Cholesky (``_band_chol``, the time loop's factorisation of the symmetric
  iteration matrix): ``n (ku^2 + ku + 1)``; band solve (``_band_lu_solve_cols``): ``2 n (kl + ku)``; mass product ``2 nnz(M)``
  over the nonzeros of the reduced mass (``_band_nonzeros``: the three directions do not
  couple, a third of the band).

A modified-Newton iteration is residual + mass product + solve; a full one adds the tangent
and the Cholesky factorisation (the time loop's; the pivoted LU is printed for comparison). The counts are of the code as written (they include the blended axial rule's 8
samples: 5 Gauss and 3 Lobatto points). Prints the time per call, the operation count and
the rate in GFlop/s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numba as nb
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import ancf
from ancf import _kernels as K

CASES = {  # the models of bench_exudyn_dynamic.py: L [m], E [Pa], A [m^2], I [m^4], rho, pinned both
    "stiff": (1.0, 2.1e10, 0.05**2, 0.05**4 / 12.0, 10.0 / 0.05**2, False),
    "flexible": (1.2, 0.7e6, 0.0018, 1.215e-8, 5540.0, False),
    "rail": (20.0, 2.1e11, 76.70e-4, 3038.3e-8, 7850.0, True),
}


@nb.njit(cache=False)
def _loop_residual(N, d, q_p, indptr, indices, data, edofs, A1, B1, B2, wa, wbl, EA, EI, eps0,
                   kap0, F_r, q, r, f):
    for _ in range(N):
        K._cable_residual(d, q_p, indptr, indices, data, edofs, A1, B1, B2, wa, wbl, EA, EI,
                          eps0, kap0, F_r, q, r, f)


@nb.njit(cache=False)
def _loop_tangent(N, d, args, kl, ku, q, r, ab, vd):
    nohist = np.empty(0)
    noinfo = np.zeros(2, dtype=np.int64)
    for _ in range(N):
        K._system_eval(d, 1.0, *args, N > 0, kl, ku, q, r, ab, vd, 0.0, 0.0, 0.0, 0, 0.0, 0.0,
                       0.0, nohist, noinfo, None, None)


@nb.njit(cache=False)
def _loop_lu(N, ab0, ab, kl, ku, ipiv):
    for _ in range(N):
        for j in range(ab.shape[1]):
            for i in range(ab.shape[0]):
                ab[i, j] = ab0[i, j]
        K._band_lu(ab, kl, ku, ipiv)


@nb.njit(cache=False)
def _loop_chol(N, ab0, ab, kl, ku):
    for _ in range(N):
        for j in range(ab.shape[1]):
            for i in range(ab.shape[0]):
                ab[i, j] = ab0[i, j]
        K._band_chol(ab, kl, ku)


@nb.njit(cache=False)
def _loop_copy(N, ab0, ab):
    for _ in range(N):
        for j in range(ab.shape[1]):
            for i in range(ab.shape[0]):
                ab[i, j] = ab0[i, j]


@nb.njit(cache=False)
def _loop_solve(N, ab, kl, ku, ipiv, b):
    for _ in range(N):
        K._band_lu_solve_cols(ab, kl, ku, ipiv, 0, b)


@nb.njit(cache=False)
def _loop_mass(N, start, rows, vals, x, out):
    n = x.size
    for _ in range(N):
        for j in range(n):
            xj = x[j]
            for p in range(start[j], start[j + 1]):
                out[rows[p]] += vals[p] * xj


def timed(f, N, *args):
    f(2, *args)  # compile / warm
    t0 = time.perf_counter()
    f(N, *args)
    return (time.perf_counter() - t0) / N


def model_of(case, n):
    L, E, A, I, rho, both = CASES[case]
    model = ancf.Model(ancf.CableMesh.straight(L, n), ancf.Section(E=E, A=A, I=I, rho=rho))
    model.pin(0)
    if both:
        model.pin(n)
    return model.gravity((0.0, -9.81, 0.0))


def counts(s, nnz_m):
    """Analytic operation counts (residual, tangent, LU, solve, mass product) of System s
    with ``nnz_m`` mass nonzeros."""
    e = s.elastic
    nf, na, nb = e.lorders.size, e.xa.size, e.xb.size
    ne, nd = s.edofs.shape
    nnz = s.data.size
    res = ne * (na * (13 * nf + 11) + nb * (24 * nf + 59)) + 2 * nnz + 2 * ne * nd
    blocks = nf * (nf + 1) // 2
    tan = res + ne * (na * (30 + 19 * blocks) + nb * (400 + 67 * blocks) + 3 * nd * nd)
    n, kl, ku = s.n, s.kl, s.ku
    return res, tan, n * kl * (2 * ku + 1), 2 * n * (kl + ku), 2 * nnz_m


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 32, 128, 512],
                    help="element counts (default 8 32 128 512)")
    ap.add_argument("--case", choices=sorted(CASES), default="flexible",
                    help="model (default flexible)")
    ap.add_argument("--calls", type=int, default=40000,
                    help="kernel calls at 8 elements, scaled by 8 / n_el (default 40000)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    print(f"{args.case} cable; time per call [us], operations [kflop], rate [GFlop/s]")
    hdr = (f"{'n_el':>5} {'n':>5} | {'residual':>20} | {'tangent':>20} | {'band LU':>20} | "
           f"{'band Cholesky':>20} | "
           f"{'solve':>20} | {'modified it':>20} | {'full it':>20}")
    print(hdr)
    print("-" * len(hdr))
    for n in args.sizes:
        model = model_of(args.case, n)
        s = ancf.System(model)
        e = s.elastic
        N = max(10, args.calls * 8 // n)
        d = s.project(model.mesh.q) + 1e-3 * rng.standard_normal(s.n)
        ne, nf = s.edofs.shape[0], e.lorders.size
        A1, B1 = np.empty((ne, e.xa.size, nf)), np.empty((ne, e.xb.size, nf))
        B2, wa, wbl = np.empty_like(B1), np.empty((ne, e.xa.size)), np.empty((ne, e.xb.size))
        K._cable_rule_tables(e.kernel, s.lens, e.xa, e.Ga, e.xb, e.wb, A1, B1, B2, wa, wbl)
        q, r, fw = np.empty(s.q_p.size), np.empty(s.n), np.empty((nf, 3))
        t_res = timed(_loop_residual, N, d, s.q_p, s.indptr, s.indices, s.data, s.edofs, A1, B1,
                      B2, wa, wbl, e.EA, e.EI, e.eps0, e.kap0, s.F_dead_r, q, r, fw)
        ab = s.band()
        t_tan = timed(_loop_tangent, N, d, s._args(), s.kl, s.ku, q, r, ab, np.zeros(0))
        # the iteration matrix (1 - am)/(beta dt^2) M + (1 - af) K of solve_dynamic at the
        # unstressed reference (definite), dt = 1e-3, rho_inf = 0.9
        _, Kb, _, _ = s.evaluate(s.project(model.mesh.q), 1.0, True)
        am, af = 0.8 / 1.9, 0.9 / 1.9
        beta = 0.25 * (1.0 - am + af) ** 2
        S = np.asfortranarray((1.0 - af) * Kb + (1.0 - am) / (beta * 1e-6) * s.mass_band())
        assert K._band_chol(S.copy(order="F"), s.kl, s.ku) == 0
        ab2 = s.band()
        ipiv = np.zeros(s.n, dtype=np.int64)
        t_copy = timed(_loop_copy, N, S, ab2)
        t_ch = timed(_loop_chol, N, S, ab2, s.kl, s.ku) - t_copy
        t_lu = timed(_loop_lu, N, S, ab2, s.kl, s.ku, ipiv) - t_copy
        b = rng.standard_normal(s.n)
        t_so = timed(_loop_solve, N, ab2, s.kl, s.ku, ipiv, b)
        start, rows, vals = K._band_nonzeros(s.mass_band(), s.kl, s.ku)
        t_m = timed(_loop_mass, N, start, rows, vals, b, np.zeros(s.n))
        c_res, c_tan, c_lu, c_so, c_m = counts(s, vals.size)
        t_mod = t_res + t_m + t_so
        c_ch = s.n * (s.ku * s.ku + s.ku + 1)
        t_full = t_tan + t_ch + t_m + t_so
        c_mod = c_res + c_m + c_so
        c_full = c_tan + c_ch + c_m + c_so

        def cell(t, c):
            return f"{1e6 * t:7.2f} {c / 1e3:6.1f} {c / t / 1e9:5.2f}"

        print(f"{n:5d} {s.n:5d} | {cell(t_res, c_res)} | {cell(t_tan, c_tan)} | "
              f"{cell(t_lu, c_lu)} | {cell(t_ch, c_ch)} | {cell(t_so, c_so)} | {cell(t_mod, c_mod)} | "
              f"{cell(t_full, c_full)}", flush=True)
    print("(each cell: microseconds per call, kflop per call, GFlop/s; an iteration adds the "
          "mass product)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
