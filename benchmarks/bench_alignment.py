"""Throughput of :class:`track.alignment.Alignment` on a 20 km alignment, against a naive
reference at equal accuracy.

Run by hand: ``python benchmarks/bench_alignment.py [--stations N] [--law LAW]
[--naive-stations M]``. Prints stations per second for positions, frames, both
(``placement``), Euler angles and arc length, on one core (numba kernels are serial), for
sorted stations and the same stations in random order (the first call, JIT / cache load, is
excluded); then the naive reference, the plan position by ``scipy.integrate.quad`` of
:math:`(\cos\psi, \sin\psi)` with the heading :math:`\psi(s) = \psi_0 + \kappa_s s +
(\kappa_e - \kappa_s) L F(s/L)` of each segment, per station, at ``M`` stations: its rate, the
largest position difference and the ratio of rates.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import quad

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from track import transitions  # noqa: E402
from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve  # noqa: E402


def build(law: str = "clothoid", length: float = 20_000.0) -> Alignment:
    """Tangents, spirals (``law``), arcs of alternating hand; grades with vertical curves and
    cant ramps over the spirals; total horizontal length ``length``."""
    horizontal, vertical, cant = [], [], []
    used = 0.0
    side = 1.0
    grade = 0.0
    while used < length - 2000.0:
        k = side / 800.0
        h = 0.12
        outer = "right" if side > 0 else "left"
        horizontal += [Line(400.0), Spiral(120.0, 0.0, k, law), Arc(500.0, k),
                       Spiral(120.0, k, 0.0, law)]
        cant += [Cant(400.0, 0, 0, 0, 0, "constant"),
                 Cant.superelevation(120.0, 0.0, h, outer),
                 Cant.superelevation(500.0, h, h, outer, law="linear"),
                 Cant.superelevation(120.0, h, 0.0, outer)]
        g_new = 0.008 if grade <= 0 else -0.006
        vertical += [Grade(940.0, grade), VerticalCurve(200.0, grade, g_new)]
        grade = g_new
        used += 1140.0
        side = -side
    horizontal.append(Line(length - used))
    vertical.append(VerticalCurve(200.0, grade, 0.0))
    return Alignment(horizontal, vertical, cant)


def rate(fn, u, repeat: int = 3) -> float:
    fn(u[:10])
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(u)
        best = min(best, time.perf_counter() - t0)
    return u.size / best


def naive_plan_positions(a: Alignment, u: np.ndarray) -> np.ndarray:
    """Plan positions (m, 2) by adaptive quadrature of the heading, station by station."""
    segs = a.horizontal
    starts = np.concatenate([[0.0], np.cumsum([s.length for s in segs])])

    def heading(s, L, k0, k1, law, psi0):
        F = float(transitions.blend_integral(law, min(max(s / L, 0.0), 1.0))) if law else (
            s / L) ** 2 / 2.0
        return psi0 + k0 * s + (k1 - k0) * L * F

    state = [(float(a.start[0]), float(a.start[1]), a.heading)]
    params = []
    for seg in segs:
        law = getattr(seg, "law", "")
        k0, k1 = seg.k_start, seg.k_end
        x, y, psi0 = state[-1]
        args = (seg.length, k0, k1, law, psi0)
        dx = quad(lambda s: np.cos(heading(s, *args)), 0, seg.length, epsabs=1e-11, limit=200)[0]
        dy = quad(lambda s: np.sin(heading(s, *args)), 0, seg.length, epsabs=1e-11, limit=200)[0]
        params.append(args)
        state.append((x + dx, y + dy, heading(seg.length, *args)))
    out = np.empty((u.size, 2))
    for i, ui in enumerate(u):
        g = min(int(np.searchsorted(starts, ui, side="right")) - 1, len(segs) - 1)
        x, y, _ = state[g]
        args = params[g]
        s = ui - starts[g]
        out[i, 0] = x + quad(lambda t: np.cos(heading(t, *args)), 0, s, epsabs=1e-11)[0]
        out[i, 1] = y + quad(lambda t: np.sin(heading(t, *args)), 0, s, epsabs=1e-11)[0]
    return out


def main(n: int = 1_000_000, law: str = "clothoid",
         n_naive: int = 300) -> dict[str, dict[str, float]]:
    a = build(law)
    sorted_u = np.linspace(0.0, a.length, n)
    random_u = np.random.default_rng(20261212).permutation(sorted_u)
    print(f"alignment {a.length:.0f} m, {len(a.horizontal)} horizontal segments, law {law!r}, "
          f"{n} stations")
    results = {}
    for order, u in (("sorted", sorted_u), ("random", random_u)):
        out = {
            "position": rate(a.position, u),
            "frame": rate(a.frame, u),
            "position+frame": rate(lambda v: (a.position(v), a.frame(v)), u),
            "placement": rate(a.placement, u),
            "euler": rate(a.euler, u),
            "arc_length": rate(a.arc_length, u, repeat=1),
        }
        print(f" {order} stations")
        for key, val in out.items():
            print(f"  {key:16s} {val:12.3e} stations/s")
        results[order] = out
    un = np.random.default_rng(7).uniform(0.0, a.length, n_naive)
    t0 = time.perf_counter()
    ref = naive_plan_positions(a, un)
    t_naive = time.perf_counter() - t0
    diff = float(np.abs(a.position(un)[:, :2] - ref).max())
    naive_rate = n_naive / t_naive
    results["naive"] = {"quad_position": naive_rate, "max_difference_m": diff,
                        "ratio_position": results["random"]["position"] / naive_rate}
    print(f" naive scipy.quad plan position: {naive_rate:12.3e} stations/s ({n_naive} random"
          f" stations), max |difference| {diff:.2e} m; ratio (random-order position) "
          f"{results['naive']['ratio_position']:.3g}x")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stations", type=int, default=1_000_000,
                    help="stations per timed call (count, default 1000000)")
    ap.add_argument("--law", default="clothoid",
                    help="transition law of the spirals (a track.transitions name, default"
                         " clothoid)")
    ap.add_argument("--naive-stations", type=int, default=300,
                    help="stations of the naive quadrature reference (count, default 300)")
    args = ap.parse_args()
    main(args.stations, args.law, args.naive_stations)
