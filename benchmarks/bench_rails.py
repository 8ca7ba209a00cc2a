"""Rails, rail surfaces and ANCF rail meshes: accuracy against element length, relative pitch,
the convergence of the rail surface swept along the ANCF rail, and timings (run by hand:
``python benchmarks/bench_rails.py [--section ...]``; prints numbers, asserts nothing).

Track: tangent 50 m, clothoid 100 m (0 -> 1/300) with a linear cant ramp 0 -> 150 mm on the
outer (right) rail, circular curve 100 m, clothoid back with the ramp down, tangent 50 m;
grade +1 %, a 100 m parabolic vertical curve to -1 %.  The same kinks (cant-ramp ends) and
curvature jumps as the package's default scenario.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve
from track.profiles import RailProfile
from track.rails import RailPair, ancf_rail_errors
from scipy.optimize import least_squares

from track.surface import RailSurface, ancf_surface_errors


def alignment() -> Alignment:
    return Alignment(
        [Line(50.0), Spiral(100.0, 0.0, 1 / 300.0), Arc(100.0, 1 / 300.0),
         Spiral(100.0, 1 / 300.0, 0.0), Line(50.0)],
        vertical=[Grade(150.0, 0.01), VerticalCurve(100.0, 0.01, -0.01), Grade(150.0, -0.01)],
        cant=[Cant(50.0, 0, 0, 0, 0), Cant.superelevation(100.0, 0.0, 0.15, side="right"),
              Cant.superelevation(100.0, 0.15, 0.15, side="right"),
              Cant.superelevation(100.0, 0.15, 0.0, side="right")],
    )


def timed(fn, *args, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn(*args)
        best = min(best, time.perf_counter() - t)
    return best, out


def surface_convergence(rails: RailPair, samples: int) -> dict:
    """Max errors of the surface swept along the ANCF rail against the exact surface."""
    prof = RailProfile.uic60(inclination="1:40")
    out = {}
    print("== rail surface swept along the ANCF rail vs the exact surface "
          f"(max over {samples} random (u, s), UIC60 1:40)")
    for label, order, hs in (("Cable3 C2", 3, [10.0, 5.0, 2.5, 1.25, 0.625]),
                             ("Cable5", 5, [40.0, 20.0, 10.0, 5.0])):
        for rail in rails:
            r = ancf_surface_errors(rail, prof, hs, order=order, c2=True, n_samples=samples)
            o = r["order"]
            print(f"  {label:9} {rail.side:5}: orders position {o['position']:.2f}, normal "
                  f"{o['normal']:.2f}, curvature long. {o['curvature_long']:.2f}, trans. "
                  f"{o['curvature_trans']:.2f}")
            for i, h in enumerate(r["h"]):
                print(f"      h = {h:6.3f} m   position {r['position'][i]:.2e} m   normal "
                      f"{r['normal'][i]:.2e}   curvature {r['curvature_long'][i]:.2e} / "
                      f"{r['curvature_trans'][i]:.2e} 1/m")
            out[(label, rail.side)] = r
    return out


def locate_timing(rails: RailPair, n: int, n_naive: int) -> None:
    """RailSurface.locate against a naive per-point scipy least-squares inversion."""
    prof = RailProfile.uic60(inclination="1:40")
    rng = np.random.default_rng(3)
    print(f"== RailSurface.locate: {n} points on the surface (right rail)")
    from track.rails import AncfRailSweep

    for label, sweep in (("exact", rails.right),
                         ("ANCF 5 m", AncfRailSweep.from_rail(rails.right, 5.0))):
        surf = RailSurface(sweep, prof)
        u = rng.uniform(0.0, rails.alignment.length, n)
        s = rng.uniform(0.0, prof.length, n)
        p = surf.point(u, s)
        t, (ul, sl) = timed(surf.locate, p)
        err = np.linalg.norm(surf.point(ul, sl) - p, axis=1).max()
        # naive reference: scipy least_squares on S(u, s) - p, one point at a time, seeded
        # 0.5 m and 2 mm away, to the same accuracy
        t0 = time.perf_counter()
        errs = []
        for i in range(n_naive):
            res = least_squares(lambda x: surf.point(x[0], x[1]) - p[i],
                                np.clip([u[i] + 0.5, s[i] + 0.002], 0.0,
                                        [rails.alignment.length, prof.length]), xtol=1e-15, ftol=1e-15, gtol=1e-15,
                                bounds=([0.0, 0.0], [rails.alignment.length, prof.length]))
            errs.append(np.linalg.norm(surf.point(*res.x) - p[i]))
        tn = (time.perf_counter() - t0) / n_naive
        print(f"  {label:9}: {t / n * 1e6:.1f} us/point (max |S(locate(p)) - p| {err:.1e} m); "
              f"naive least_squares {tn * 1e6:.0f} us/point (max {max(errs):.1e} m); "
              f"ratio {tn / (t / n):.0f}x")


def main(sections: tuple[str, ...] = ("pitch", "ancf", "surface", "locate", "timings"),
         samples: int = 2000, locate_points: int = 5000, naive_points: int = 50) -> dict:
    al = alignment()
    rails = RailPair(al)
    out: dict = {}
    if "surface" in sections:
        out["surface"] = surface_convergence(rails, samples)
    if "locate" in sections:
        locate_timing(rails, locate_points, naive_points)
    if "pitch" in sections:
        _pitch(al, rails, out)
    if "ancf" in sections:
        _ancf(rails, out)
    if "timings" in sections:
        _timings(al, rails)
    return out


def _pitch(al: Alignment, rails: RailPair, out: dict) -> None:
    print("== relative pitch (mrad) and joint continuity")
    u = np.array([25.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 375.0])
    rp = rails.relative_pitch(u) * 1e3
    d1 = al.cant(u, 1)
    gradient = (d1[:, 0] - d1[:, 1]) * 1e3  # d(D_L - D_R)/du, the small-bank limit
    grade = al.grade(u)
    first = rails.alignment.rail_head_distance * np.cos(np.arctan(grade)) * (
        al.euler(u, 1)[:, 2] + al.curvature(u) * np.sin(np.arctan(grade))) * 1e3
    for ui, v, g, f in zip(u, rp, gradient, first):
        print(f"  u = {ui:6.1f} m  delta beta = {v:+.6f} mrad   cant gradient {g:+.4f} mrad   "
              f"b(phi' + psi' sin theta) {f:+.6f} mrad")
    print("  joints", al.joints.tolist())
    print("  continuity left (arc length)", rails.left.joint_continuity().tolist(),
          " station", rails.left.joint_continuity("station").tolist())
    out["relative_pitch_mrad"] = rp


def _ancf(rails: RailPair, out: dict) -> None:
    print("== ANCF rail error against element length (max over 8 samples per element)")
    hs = [40.0, 20.0, 10.0, 5.0, 2.5]
    for order, c2 in ((3, True), (3, False), (5, False)):
        res = ancf_rail_errors(rails, hs, order=order, c2=c2)
        for side in ("left", "right"):
            r = res[side]
            print(f"  order {order} c2={c2!s:5} {side:5}: orders position "
                  f"{r['order']['position']:.2f}, tangent {r['order']['tangent']:.2f}, "
                  f"curvature {r['order']['curvature']:.2f}")
            for h, p, t, k in zip(r["h"], r["position"], r["tangent"], r["curvature"]):
                print(f"      h = {h:6.2f} m   position {p:.2e} m   tangent {t:.2e} rad   "
                      f"curvature {k:.2e} 1/m")
        out[f"order{order}_c2{c2}"] = res


def _timings(al: Alignment, rails: RailPair) -> None:
    print("== timings")
    uu = np.linspace(0.0, al.length, 100_000)
    t, _ = timed(rails.left.position, uu)
    print(f"  rail position, 1e5 stations: {t * 1e3:.1f} ms")
    t, _ = timed(rails.left.profile_frame, uu)
    print(f"  rail profile frames, 1e5 stations: {t * 1e3:.1f} ms")
    t, _ = timed(rails.relative_pitch, uu)
    print(f"  relative pitch, 1e5 stations: {t * 1e3:.1f} ms")
    t, mesh = timed(rails.left.to_ancf, 5.0)
    print(f"  to_ancf(5 m, cubic C2): {t * 1e3:.1f} ms, {mesh.n_elements} elements")
    prof = RailProfile.uic60(inclination="1:40")
    surf = RailSurface(rails.right, prof)
    ss = np.random.default_rng(1).uniform(0.0, prof.length, uu.size)
    t, _ = timed(surf.evaluate, uu, ss)
    print(f"  surface point+normal+curvatures, 1e5 points: {t * 1e3:.1f} ms")
    t, bs = timed(surf.to_bspline, 5.0)
    print(f"  surface to_bspline(5 m): {t * 1e3:.1f} ms, control net {bs.shape}")
    us = np.random.default_rng(2).uniform(0.0, al.length, 20000)
    err = np.linalg.norm(bs(us, ss[:20000]) - surf.point(us, ss[:20000]), axis=1)
    print(f"  B-spline surface error: median {np.median(err):.2e} m, max {err.max():.2e} m "
          "(max at the cant-ramp kinks, where the swept profile frame steps)")
    t, tm = timed(surf.to_trimesh, np.linspace(0, al.length, 401))
    print(f"  trimesh 401 x 60: {t * 1e3:.1f} ms, {len(tm.faces)} faces, area {tm.area:.4f} m^2")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--section", nargs="+", default=["pitch", "ancf", "surface", "locate",
                                                     "timings"],
                    choices=["pitch", "ancf", "surface", "locate", "timings"],
                    help="what to run (default: all)")
    ap.add_argument("--samples", type=int, default=2000,
                    help="random (u, s) pairs of the surface convergence study (default 2000)")
    ap.add_argument("--locate-points", type=int, default=5000,
                    help="points located at once by RailSurface.locate (default 5000)")
    ap.add_argument("--naive-points", type=int, default=50,
                    help="points of the naive scipy least_squares reference (default 50)")
    args = ap.parse_args()
    main(tuple(args.section), args.samples, args.locate_points, args.naive_points)
