"""Write both rails of a 20 km alignment to IGES and STEP: ancf.cad against OpenCascade.

Run by hand: ``python benchmarks/bench_cad.py`` (``--help`` for the options). Prints timings
and ratios, asserts nothing.

Track: ``--length`` m of repeated reverse curves (tangent 700 m, clothoid 200 m to
R = 1500 m with a linear cant ramp to 100 mm, arc 700 m, clothoid back; alternating left and
right), grade +0.5 % and -0.5 % joined by a 200 m vertical curve. Both rails as exact
B-splines of their C2 cubic ANCF meshes, ``--element`` m elements
(``track.RailPair(...).to_bspline``).

Peer: the same curves built in OpenCascade through gmsh (``gmsh.model.occ.addBSpline`` with
the same knots and multiplicities) and written by OpenCascade's own IGES and STEP writers
(``gmsh.write``). Equal accuracy: with ``--check`` (default on) every file is read back by
OpenCascade and evaluated at the B-spline knots against scipy; the maximum deviation of each
file is printed.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

import ancf.cad as cad
from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve
from track.rails import RailPair


def alignment(length: float) -> Alignment:
    """Reverse curves repeated up to ``length`` (m), with cant ramps and a vertical curve."""
    pattern, h, R = (700.0, 200.0, 700.0, 200.0), 0.1, 1500.0
    segs, cant, u, i = [], [], 0.0, 0
    while u + sum(pattern) <= length:
        s = 1.0 if i % 2 == 0 else -1.0
        side = "right" if s > 0 else "left"
        segs += [Line(pattern[0]), Spiral(pattern[1], 0.0, s / R), Arc(pattern[2], s / R),
                 Spiral(pattern[3], s / R, 0.0)]
        cant += [Cant(pattern[0], 0, 0, 0, 0),
                 Cant.superelevation(pattern[1], 0.0, h, side=side),
                 Cant.superelevation(pattern[2], h, h, side=side),
                 Cant.superelevation(pattern[3], h, 0.0, side=side)]
        u += sum(pattern)
        i += 1
    if length - u > 0:
        segs.append(Line(length - u))
    half = (length - 200.0) / 2
    vertical = [Grade(half, 0.005), VerticalCurve(200.0, 0.005, -0.005), Grade(half, -0.005)]
    return Alignment(segs, vertical=vertical, cant=cant)


def best_of(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def occ_model(gmsh, curves: dict) -> None:
    """Build the curves in OpenCascade through gmsh (same poles, knots, multiplicities).
    OpenCascade takes the numbers as mm: the peer files hold the metre values labelled mm,
    the same number of digits to write as ancf.cad's mm files."""
    gmsh.clear()
    for c in curves.values():
        tags = [gmsh.model.occ.addPoint(*p) for p in np.asarray(c.c).tolist()]
        u, m = np.unique(c.t, return_counts=True)
        gmsh.model.occ.addBSpline(tags, degree=c.k, knots=u.tolist(),
                                  multiplicities=m.tolist())
    gmsh.model.occ.synchronize()


def read_back(gmsh, path: Path, curves: dict, to_m: float) -> float:
    """Max deviation (m) between the file read by OpenCascade (in mm, times ``to_m``) and
    scipy, at knots and midpoints of every curve (each curve matched to its nearest edge)."""
    gmsh.clear()
    gmsh.option.setString("Geometry.OCCTargetUnit", "")
    gmsh.model.occ.importShapes(str(path), highestDimOnly=False)
    gmsh.model.occ.synchronize()
    worst = 0.0
    edges = [t for _, t in gmsh.model.getEntities(1)]
    for c in curves.values():
        best = np.inf
        for e in edges:
            lo, hi = (float(v[0]) for v in gmsh.model.getParametrizationBounds(1, e))
            x = np.unique(c.t[(c.t >= lo) & (c.t <= hi)])
            x = np.unique(np.r_[x, 0.5 * (x[1:] + x[:-1])])
            got = np.array(gmsh.model.getValue(1, e, x)).reshape(-1, 3) * to_m
            best = min(best, float(np.abs(got - c(x)).max()))
        worst = max(worst, best)
    return worst


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--length", type=float, default=20000.0, help="alignment length, m")
    ap.add_argument("--element", type=float, default=5.0, help="ANCF element length, m")
    ap.add_argument("--units", choices=["m", "mm"], default="mm",
                    help="file length unit of the ancf.cad files")
    ap.add_argument("--repeat", type=int, default=3, help="timing repetitions (best of)")
    ap.add_argument("--no-peer", action="store_true", help="skip the OpenCascade writers")
    ap.add_argument("--no-check", action="store_true",
                    help="skip reading the files back through OpenCascade")
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    rails = RailPair(alignment(args.length)).to_bspline(args.element)
    t_build = time.perf_counter() - t0
    n_ctrl = sum(c.c.shape[0] for c in rails.values())
    print(f"rails: {args.length / 1000:g} km, {args.element:g} m elements, "
          f"{n_ctrl} control points in 2 curves (built in {t_build:.2f} s)")

    out: dict = {"control_points": n_ctrl}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        files = {"iges": tmp / "rails.igs", "step": tmp / "rails.step"}
        for fmt, path in files.items():
            w = getattr(cad, f"write_{fmt}")
            out[f"{fmt}_s"] = best_of(lambda: w(path, rails, units=args.units), args.repeat)
            out[f"{fmt}_bytes"] = path.stat().st_size
        out["total_s"] = out["iges_s"] + out["step_s"]
        gmsh = None
        if not (args.no_peer and args.no_check):
            try:
                import gmsh
            except ImportError:
                print("gmsh is not installed: no OpenCascade peer and no read-back "
                      "(pip install gmsh)")
        if gmsh is not None:
            gmsh.initialize(interruptible=False)
            gmsh.option.setNumber("General.Terminal", 0)
            gmsh.option.setNumber("General.Verbosity", 0)
            try:
                if not args.no_peer:
                    t = time.perf_counter()
                    occ_model(gmsh, rails)
                    out["occ_build_s"] = time.perf_counter() - t
                    gmsh.option.setString("Geometry.OCCTargetUnit", "MM")
                    for fmt in ("iges", "step"):
                        p = tmp / f"occ.{'igs' if fmt == 'iges' else 'step'}"
                        out[f"occ_{fmt}_s"] = best_of(lambda: gmsh.write(str(p)), args.repeat)
                        out[f"occ_{fmt}_bytes"] = p.stat().st_size
                        files[f"occ_{fmt}"] = p
                if not args.no_check:
                    for key, p in list(files.items()):
                        # OCC holds the peer model's numbers as mm: compare them as they are
                        to_m = 1.0 if key.startswith("occ") else 1e-3
                        out[f"{key}_deviation_m"] = read_back(gmsh, p, rails, to_m)
            finally:
                gmsh.finalize()

    print(f"\n{'file':<10}{'ancf.cad [s]':>14}{'OCC [s]':>10}{'ratio':>8}{'size [MB]':>11}"
          f"{'read-back dev. [m]':>20}")
    for fmt in ("iges", "step"):
        occ_t = out.get(f"occ_{fmt}_s")
        ratio = f"{occ_t / out[f'{fmt}_s']:8.1f}" if occ_t else f"{'-':>8}"
        occ_s = f"{occ_t:10.3f}" if occ_t else f"{'-':>10}"
        dev = out.get(f"{fmt}_deviation_m")
        print(f"{fmt.upper():<10}{out[f'{fmt}_s']:14.3f}{occ_s}{ratio}"
              f"{out[f'{fmt}_bytes'] / 1e6:11.2f}{(f'{dev:20.2e}' if dev is not None else '')}")
        if f"occ_{fmt}_deviation_m" in out:
            print(f"{'  OCC ' + fmt:<10}{'':>14}{'':>10}{'':>8}"
                  f"{out[f'occ_{fmt}_bytes'] / 1e6:11.2f}{out[f'occ_{fmt}_deviation_m']:20.2e}")
    print(f"\nIGES + STEP with ancf.cad: {out['total_s']:.3f} s (target <= 2 s); ratio > 1: "
          "ancf.cad faster than OpenCascade's writer (model building not counted for OCC)")
    return out


if __name__ == "__main__":
    main()
