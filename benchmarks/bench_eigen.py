"""Natural frequencies: ``ancf.eigen`` against the LAPACK floor on the same matrices.

Run by hand::

    python benchmarks/bench_eigen.py
    python benchmarks/bench_eigen.py --sizes 8 64 --modes 10 --repeat 5

Model: a steel rail, 60E1 section of EN 13674-1 (A = 76.70 cm^2, I_y = 3038.3 cm^4),
E = 2.1e11 Pa, rho = 7850 kg/m^3, 20 m, pinned at both ends (positions fixed, slopes free),
straight, ``--sizes`` Cable3 elements (6 coordinates per node). For each size:

- ``ancf.eigen``: the whole call (tangent and mass assembly in the free coordinates, the
  eigensolver, mass normalisation, the expansion of the modes to all coordinates);
- ``assembly``: ``System.evaluate`` (tangent) and ``System.mass_band`` alone;
- the floor, on the SAME assembled reduced matrices ``K``, ``M`` (dense): ``scipy.linalg.eigh(K,
  M, subset_by_index=(0, modes - 1))`` with the mode shapes (LAPACK ``dsygvx``: the work of a
  dense generalised symmetric eigenproblem) and, for the sizes it applies to, ``scipy.sparse.linalg.eigsh``
  in shift-invert mode on the sparse ``K``, ``M`` (ARPACK with a sparse LU; the faster of the two is
  the floor).

Accuracy: the largest relative difference of the ``--modes`` frequencies between
``ancf.eigen`` and the dense ``eigh`` (the stiff axial modes make ``K`` badly conditioned,
so ``eigh(K, M)`` itself carries round-off of ``cond(K) eps`` relative to the largest
eigenvalue; both are printed against the analytic pinned-pinned bending frequencies
``omega_k = (k pi / L)^2 sqrt(EI / rho A)`` too). Wall time, best of ``--repeat``. Both
sides call the same LAPACK: on a shared machine run with ``OPENBLAS_NUM_THREADS=1`` (a
multithreaded dense solve on busy cores is erratic).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ancf

L, E, A, I, RHO = 20.0, 2.1e11, 76.70e-4, 3038.3e-8, 7850.0


def model_of(n):
    model = ancf.Model(ancf.CableMesh.straight(L, n), ancf.Section(E=E, A=A, I=I, rho=RHO))
    return model.pin(0).pin(n)


def best(f, repeat):
    t = np.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - t0)
    return t, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 16, 32, 64, 128, 512],
                    help="element counts (default 8 16 32 64 128 512)")
    ap.add_argument("--modes", type=int, default=6, help="number of lowest modes (default 6)")
    ap.add_argument("--repeat", type=int, default=3,
                    help="timed repetitions, the best is reported (default 3)")
    ap.add_argument("--dense-max", type=int, default=1600,
                    help="largest number of free coordinates timed with the dense eigh "
                         "floor (default 1600)")
    args = ap.parse_args(argv)
    k = args.modes
    model_of(4)
    ancf.eigen(model_of(4), 2)  # numba JIT or cache load outside the timings
    exact = (np.arange(1, 2 * k + 1) * np.pi / L) ** 2 * np.sqrt(E * I / (RHO * A))
    print(f"60E1 rail, 20 m, pinned-pinned, {k} lowest modes; wall time [ms], best of {args.repeat}")
    hdr = (f"{'n_el':>5} {'n_free':>6} | {'ancf.eigen':>10} {'assembly':>9} | {'eigh':>9} "
           f"{'eigsh':>9} | {'ratio':>5} | {'max rel diff':>12} {'err ancf':>9} {'err eigh':>9}")
    print(hdr)
    print("-" * len(hdr))
    for n in args.sizes:
        model = model_of(n)
        system = model.system()
        t_a, (omega, _) = best(lambda: ancf.eigen(system, k), args.repeat)

        def assemble():
            d = system.project(model.mesh.q)
            _, Kb, _, _ = system.evaluate(d, 0.0, jac=True)
            return Kb, system.mass_band()

        t_asm, (Kb, Mb) = best(assemble, args.repeat)
        Ks = system.band_to_sparse(Kb)
        Ks = (0.5 * (Ks + Ks.T)).tocsc()
        Ms = system.band_to_sparse(Mb).tocsc()
        t_eigh = np.nan
        w_eigh = None
        if system.n <= args.dense_max:
            Kd, Md = Ks.toarray(), Ms.toarray()
            t_eigh, (lam, _) = best(lambda: sla.eigh(Kd, Md, subset_by_index=(0, k - 1)),
                                    args.repeat)
            w_eigh = np.sqrt(np.abs(lam))
        sigma = -1e-12 * abs(Ks.diagonal()).max() / abs(Ms.diagonal()).max()
        t_eigsh, (lam_s, _) = best(lambda: spla.eigsh(Ks, k=k, M=Ms, sigma=sigma, which="LM"),
                                   args.repeat)
        w_s = np.sort(np.sqrt(np.abs(lam_s)))
        floor = np.nanmin([t_eigh, t_eigsh])
        w_cmp = w_eigh if w_eigh is not None else w_s
        diff = np.abs(omega / w_cmp - 1).max()
        # the exact pinned-pinned bending frequencies: every mode is a bending pair (y and z)
        ex = np.repeat(exact, 2)[:k]
        err_a = np.abs(omega / ex - 1).max()
        err_f = np.abs(w_cmp / ex - 1).max()
        print(f"{n:5d} {system.n:6d} | {1e3 * t_a:10.3f} {1e3 * t_asm:9.3f} | "
              f"{1e3 * t_eigh:9.3f} {1e3 * t_eigsh:9.3f} | {t_a / floor:5.2f} | {diff:12.2e} "
              f"{err_a:9.2e} {err_f:9.2e}", flush=True)
    print("(ratio = ancf.eigen, assembly included, / the faster floor solver alone on the same "
          "matrices; err = max relative error of the frequencies against the analytic ones)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
