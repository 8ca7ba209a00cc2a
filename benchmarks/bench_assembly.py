"""Assembly throughput: elastic forces and exact Jacobian of 10^4 cable elements.

Run by hand::

    python benchmarks/bench_assembly.py
    python benchmarks/bench_assembly.py --elements 100000 --repeat 10

For Cable3 and Cable5 meshes of ``--elements`` elements in a deformed state (a straight mesh
bent into a helix-like shape with stretched slopes, so that every term of the kernels is
non-trivial), it times

- ``ancf.forces.element_forces(model, q, jacobian=False)``: element force vectors (numba);
- ``ancf.forces.element_forces(model, q, jacobian=True)``: plus the element tangent
  stiffness matrices (exact analytic Jacobian);
- ``ancf.forces.elastic_forces(model, q)``: plus the assembly into a global
  ``scipy.sparse`` CSR matrix;
- the solvers' own path (``ancf.System(model).evaluate(d, 0.0, jac=...)``): the reduced
  residual alone, and with the tangent written straight into LAPACK band storage, clamped at
  node 0, as used in every Newton iteration of ``solve_static`` and ``solve_dynamic``;

and prints the wall time (best of ``--repeat``, after a warm-up call that also absorbs the
numba compile or cache load, reported separately) and the throughput in elements per second.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ancf
from ancf import forces


def deformed_model(n, order):
    """Straight cable of length 1 with ``n`` elements and a smooth, stretched deformation."""
    mesh = ancf.CableMesh.straight(1.0, n, order=order)
    section = ancf.Section(E=2.1e11, A=1e-4, I=1e-9, rho=7850.0)
    model = ancf.Model(mesh, section)
    x = mesh.x
    w = 2.0 * np.pi
    # r(x) = (1.01 x, a sin(w x), a (1 - cos(w x))) and its x-derivatives
    a = 0.05
    r = np.stack([1.01 * x, a * np.sin(w * x), a * (1.0 - np.cos(w * x))], axis=1)
    rx = np.stack([np.full_like(x, 1.01), a * w * np.cos(w * x), a * w * np.sin(w * x)], axis=1)
    rxx = np.stack([np.zeros_like(x), -a * w * w * np.sin(w * x), a * w * w * np.cos(w * x)],
                   axis=1)
    vecs = [r, rx] if order == 3 else [r, rx, rxx]
    q = np.concatenate(vecs, axis=1).ravel()
    return model, q


def best_time(fn, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, default=10_000,
                    help="number of elements of each mesh (default 10000)")
    ap.add_argument("--repeat", type=int, default=5,
                    help="timed repetitions, the best is reported (default 5)")
    args = ap.parse_args(argv)
    n = args.elements
    print(f"ancf-rail {ancf.__version__}: elastic forces and Jacobian, {n} elements, "
          f"best of {args.repeat}")
    hdr = f"{'element':>8} {'what':<34} {'time [ms]':>10} {'elements/s':>12}"
    print(hdr)
    print("-" * len(hdr))
    for order, name in ((3, "Cable3"), (5, "Cable5")):
        model, q = deformed_model(n, order)
        t0 = time.perf_counter()
        forces.elastic_forces(model, q)
        first = time.perf_counter() - t0
        cases = [
            ("forces (element vectors)",
             lambda m=model, q=q: forces.element_forces(m, q, jacobian=False)),
            ("forces + element Jacobians",
             lambda m=model, q=q: forces.element_forces(m, q, jacobian=True)),
            ("forces + Jacobian, global CSR", lambda m=model, q=q: forces.elastic_forces(m, q)),
        ]
        system = ancf.System(ancf.Model(model.mesh, model.section).clamp(0))
        d = system.project(q)  # free coordinates of q = q_p + T d
        system.evaluate(d, 0.0, jac=True)
        cases.append(("reduced residual only",
                      lambda s=system, d=d: s.evaluate(d, 0.0, jac=False)))
        cases.append(("reduced residual + band tangent",
                      lambda s=system, d=d: s.evaluate(d, 0.0, jac=True)))
        for what, fn in cases:
            t = best_time(fn, args.repeat)
            print(f"{name:>8} {what:<34} {1e3 * t:10.2f} {n / t:12.3e}")
        print(f"{name:>8} {'(first call: JIT/cache load)':<34} {1e3 * first:10.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
