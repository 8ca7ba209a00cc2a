"""Benchmark: frames and positions along a ~20 km IFC 4.3 alignment, ancf-rail vs ifcopenshell.

Builds an alignment of repeated LINE / CLOTHOID / CIRCULARARC / CLOTHOID groups (radii 800 to
2000 m, both hands) with a grade / parabolic-curve profile and a cant layout (constant, linear
ramps over the spirals, about the low rail) using ifcopenshell's alignment API, reads it back
with :func:`track.io.read_ifc`, then times

* ancf-rail: ``Alignment.position(u)``, ``Alignment.frame(u)`` and ``Alignment.placement(u)``
  (position and frame together) at ``N`` stations (default 10^6), vectorised;
* ifcopenshell 0.9: ``function_item_evaluator.evaluate(u)`` of the alignment's
  IfcSegmentedReferenceCurve (one 4x4 placement per call, Python loop) at ``N_IFC`` stations
  (default also 10^6, the same stations; with fewer, per-station rates are compared),

and prints stations/s and the ratio, plus the agreement of the positions on the common
stations (ifcopenshell's frames inside cant transitions are known to be off in ifcopenshell 0.9, so
only positions are compared).

Run: ``python benchmarks/bench_ifc.py [--stations N] [--ifc-stations N_IFC]``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def build(target_length: float = 20_000.0):
    import ifcopenshell
    import ifcopenshell.api
    import ifcopenshell.api.alignment as ifc_al

    f = ifcopenshell.file(schema="IFC4X3_ADD2")
    ifcopenshell.api.run("root.create_entity", f, ifc_class="IfcProject", name="bench")
    lu = ifcopenshell.api.run("unit.add_si_unit", f, unit_type="LENGTHUNIT")
    au = ifcopenshell.api.run("unit.add_si_unit", f, unit_type="PLANEANGLEUNIT")
    ifcopenshell.api.run("unit.assign_unit", f, units=[lu, au])
    ctx = ifcopenshell.api.run("context.add_context", f, context_type="Model")
    ifcopenshell.api.run("context.add_context", f, context_type="Model",
                         context_identifier="Axis", target_view="MODEL_VIEW", parent=ctx)
    align = ifc_al.create(f, "bench", include_vertical=True, include_cant=True)
    hor, ver, cant = (ifc_al.get_horizontal_layout(align), ifc_al.get_vertical_layout(align),
                      ifc_al.get_cant_layout(align))
    cant.RailHeadDistance = 1.5

    plan, cants = [], []
    radii = [800.0, -1200.0, 2000.0, -900.0, 1500.0]
    i = 0
    total = 0.0
    while total < target_length - 1500.0:
        R = radii[i % len(radii)]
        h = min(0.15, 11.8 * 120.0**2 / abs(R) / 1000.0)  # equilibrium cant at 120 km/h, mm->m
        # about the low rail: the outer rail rises (right rail in a left-hand curve)
        dl, dr = (0.0, h) if R > 0 else (h, 0.0)
        plan += [("LINE", 0.0, 0.0, 400.0), ("CLOTHOID", 0.0, R, 120.0),
                 ("CIRCULARARC", R, R, 300.0), ("CLOTHOID", R, 0.0, 120.0)]
        cants += [("CONSTANTCANT", 400.0, 0, 0, 0, 0), ("LINEARTRANSITION", 120.0, 0, dl, 0, dr),
                  ("CONSTANTCANT", 300.0, dl, dl, dr, dr),
                  ("LINEARTRANSITION", 120.0, dl, 0, dr, 0)]
        total += 940.0
        i += 1
    plan.append(("LINE", 0.0, 0.0, 500.0))
    cants.append(("CONSTANTCANT", 500.0, 0, 0, 0, 0))
    total += 500.0

    d = 0.0
    for typ, L, l0, l1, r0, r1 in cants:
        ifc_al.create_layout_segment(f, cant, f.createIfcAlignmentCantSegment(
            StartDistAlong=d, HorizontalLength=L, StartCantLeft=float(l0), EndCantLeft=float(l1),
            StartCantRight=float(r0), EndCantRight=float(r1), PredefinedType=typ))
        d += L
    # profile: grades alternating +-0.8 % joined by 400 m parabolas
    d, z, g = 0.0, 100.0, 0.008
    while d < total - 1e-9:
        L = min(1600.0, total - d)
        ifc_al.create_layout_segment(f, ver, f.createIfcAlignmentVerticalSegment(
            StartDistAlong=d, HorizontalLength=L, StartHeight=z, StartGradient=g, EndGradient=g,
            PredefinedType="CONSTANTGRADIENT"))
        d, z = d + L, z + g * L
        if d >= total - 1e-9:
            break
        L = min(400.0, total - d)
        g2 = -g
        g_end = g + (g2 - g) * L / 400.0
        ifc_al.create_layout_segment(f, ver, f.createIfcAlignmentVerticalSegment(
            StartDistAlong=d, HorizontalLength=L, StartHeight=z, StartGradient=g,
            EndGradient=g_end, RadiusOfCurvature=400.0 / (g2 - g), PredefinedType="PARABOLICARC"))
        d, z, g = d + L, z + L * (g + g_end) / 2, g_end
    x, y, psi = 0.0, 0.0, 0.3
    for typ, r0, r1, L in plan:
        end = ifc_al.create_layout_segment(f, hor, f.createIfcAlignmentHorizontalSegment(
            StartPoint=f.createIfcCartesianPoint((x, y)), StartDirection=psi,
            StartRadiusOfCurvature=r0, EndRadiusOfCurvature=r1, SegmentLength=L,
            PredefinedType=typ))
        x, y, psi = float(end[0, 3]), float(end[1, 3]), math.atan2(end[1, 0], end[0, 0])
    return f, align, total


def main(n: int = 1_000_000, n_ifc: int = 1_000_000) -> dict[str, float]:
    import ifcopenshell.api.alignment as ifc_al
    import ifcopenshell.geom
    from ifcopenshell import ifcopenshell_wrapper as ifc_w

    from track.io import read_ifc

    t0 = time.perf_counter()
    f, align, total = build()
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = read_ifc(f)
    t_read = time.perf_counter() - t0
    print(f"alignment: {a.length:.1f} m, {len(a.horizontal)} horizontal / {len(a.vertical)} "
          f"vertical / {len(a.cant_segments)} cant segments; built with ifcopenshell in "
          f"{t_build:.2f} s, read_ifc in {t_read:.3f} s")

    u = np.linspace(0.0, a.length * (1 - 1e-12), n)
    a.placement(u[:1000])  # warm the kernels (numba compile / cache load)
    res: dict[str, float] = {}
    for name, fn in [("position", a.position), ("frame", a.frame), ("placement", a.placement)]:
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            fn(u)
            best = min(best, time.perf_counter() - t0)
        res[f"ancf_{name}"] = n / best
        print(f"ancf-rail {name:9s}: {n:8d} stations in {best:.3f} s = {n / best:12.0f} stations/s")

    settings = ifcopenshell.geom.settings()
    curve = ifc_al.get_curve(align)
    t0 = time.perf_counter()
    ev = ifc_w.function_item_evaluator(settings, ifc_w.map_shape(settings, curve))
    t_map = time.perf_counter() - t0
    ui = np.linspace(0.0, a.length * (1 - 1e-12), n_ifc)
    t0 = time.perf_counter()
    m = np.array([np.asarray(ev.evaluate(float(x))) for x in ui])
    t_ifc = time.perf_counter() - t0
    res["ifcopenshell"] = n_ifc / t_ifc
    print(f"ifcopenshell placement: {n_ifc:8d} stations in {t_ifc:.3f} s = "
          f"{n_ifc / t_ifc:12.0f} stations/s (map_shape {t_map:.3f} s, not counted)")
    for name in ("position", "frame", "placement"):
        print(f"ratio ancf-rail {name} / ifcopenshell placement: "
              f"{res[f'ancf_{name}'] / res['ifcopenshell']:8.1f}x")
    dp = np.abs(a.position(ui) - m[:, :3, 3]).max()
    res["max_position_difference"] = float(dp)
    print(f"max |position difference| on the {n_ifc} common stations: {dp:.2e} m")
    return res


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stations", type=int, default=1_000_000,
                    help="stations of the ancf-rail evaluation (count, default 1000000)")
    ap.add_argument("--ifc-stations", type=int, default=1_000_000,
                    help="stations of the ifcopenshell evaluation (count, default 1000000)")
    args = ap.parse_args()
    main(args.stations, args.ifc_stations)
