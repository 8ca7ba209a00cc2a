"""Rotation-field interpolation against ANCF displacement interpolation of space curves.

For each test curve (``arc``, ``helix``, ``clothoid``, ``bloss``, ``track``) and element
count 1, 2, 4, ..., 256 the nodal positions, frames and curvature vectors are taken from the
exact curve, and each interpolation is measured against the exact curve:

- rotation fields (:mod:`ancf.rotation`): ``euler``, ``rotvec``, ``slerp``, ``cj``,
  ``higher`` (cubic Hermite on SO(3) with nodal curvatures), and ``cj3`` (quadratic
  Crisfield-Jelenic with a mid node; extra, kept out of ``--json`` unless ``--json-all``).
  Their centreline is C_R, integrated from each element's first node;
- ANCF meshes on the same nodes: ``ancf3`` (``ancf.fit(curve, x, order=3)``), ``ancf3_c2``
  (``c2=True``), ``ancf5`` (``order=5``).

Measured (see :func:`ancf.rotation.interpolation_errors`): position error (distance to the
exact curve), tangent angle, curvature, torsion, frame and twist errors, closure gap,
C_R - C_r mismatch (C_r: chord; also the Hermite and the SE(3) helicoidal displacement
curves of the same nodes), and the evaluation cost (build the interpolation from nodal data and
evaluate the centreline at 33 stations per element, best of 3: ``seconds``; the rotation
field alone without the C_R quadrature: ``seconds_field``). Observed orders are fitted
by ``polyfit(log n, log err, 1)``. The objectivity study rotates all nodal data by a rigid
rotation and reports how far each interpolation is from commuting with it.

Run::

    python benchmarks/rotation_vs_displacement.py --json out.json --csv out.csv --png-dir plots

The track curve is a graded, canted alignment from :mod:`track` (tangent, clothoid spiral
with a linear cant ramp, circular arc, spiral out; grade, parabolic vertical curve, grade);
its frames are the track frames including bank, and the node parameter is the 3D arc length
at equally spaced stations.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import tempfile
import time

import numpy as np
from scipy.spatial.transform import Rotation

from ancf import rotation as rot
from ancf.rotation import AlignmentCurve

ROTATION_METHODS = ("euler", "rotvec", "slerp", "cj", "higher")
ANCF_METHODS = ("ancf3", "ancf3_c2", "ancf5")
CONTRACT_METHODS = ROTATION_METHODS + ANCF_METHODS
EXTRA_METHODS = ("cj3",)
CURVES = ("arc", "helix", "clothoid", "bloss", "track")
#: extra curve (kept out of --json unless --json-all): the track with C2 design transitions
EXTRA_CURVES = ("track_smooth",)
#: element counts over which the observed orders are fitted (errors above the noise floor)
FIT_RANGE = (8, 128)
#: fixed rigid rotation of the objectivity study (axis-angle), and a pure yaw
Q_GENERAL = Rotation.from_rotvec([0.3, -0.7, 0.4]).as_matrix()
Q_YAW = Rotation.from_rotvec([0.0, 0.0, 0.8]).as_matrix()


# ------------------------------------------------------------------------ track curve
def track_alignment():
    """The graded, canted test alignment (400 m; joints at dyadic fractions of the length).

    Horizontal: Line 50, clothoid 100 (0 -> 1/300), Arc 150 (R 300), clothoid 100 (-> 0).
    Vertical: Grade 100 (+1 %), parabolic VerticalCurve 100 (+1 % -> -0.5 %), Grade 200.
    Cant (right rail outer, centre pivot): 0 over the line, linear ramp to 120 mm over the
    spiral, 120 mm over the arc, ramp down.
    """
    from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve

    k = 1.0 / 300.0
    return Alignment(
        [
            Line(50.0),
            Spiral(100.0, 0.0, k, law="clothoid"),
            Arc(150.0, k),
            Spiral(100.0, k, 0.0, law="clothoid"),
        ],
        vertical=[Grade(100.0, 0.01), VerticalCurve(100.0, 0.01, -0.005), Grade(200.0, -0.005)],
        cant=[
            Cant.superelevation(50.0, 0.0, 0.0, side="right"),
            Cant.superelevation(100.0, 0.0, 0.12, side="right"),
            Cant.superelevation(150.0, 0.12, 0.12, side="right", law="constant"),
            Cant.superelevation(100.0, 0.12, 0.0, side="right"),
        ],
    )


def track_alignment_smooth():
    """The test alignment with curvature-continuous design: Bloss spirals, Bloss cant ramps,
    one constant grade (no vertical curve). Curvature, grade rate and cant rate are then
    continuous at every joint (their derivatives still jump)."""
    from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral

    k = 1.0 / 300.0
    return Alignment(
        [
            Line(50.0),
            Spiral(100.0, 0.0, k, law="bloss"),
            Arc(150.0, k),
            Spiral(100.0, k, 0.0, law="bloss"),
        ],
        vertical=[Grade(400.0, 0.01)],
        cant=[
            Cant.superelevation(50.0, 0.0, 0.0, side="right"),
            Cant.superelevation(100.0, 0.0, 0.12, side="right", law="bloss"),
            Cant.superelevation(150.0, 0.12, 0.12, side="right", law="constant"),
            Cant.superelevation(100.0, 0.12, 0.0, side="right", law="bloss"),
        ],
    )


def make_curves(names=CURVES):
    out = {}
    for name in names:
        if name == "arc":
            out[name] = rot.circular_arc(1.0, math.pi / 2)
        elif name == "helix":
            out[name] = rot.helix(1.0, 0.5, math.pi)
        elif name == "clothoid":
            out[name] = rot.clothoid(1.0, math.pi / 2)
        elif name == "bloss":
            out[name] = rot.bloss_spiral(1.0, math.pi / 2)
        elif name == "track":
            out[name] = AlignmentCurve(track_alignment())
        elif name == "track_smooth":
            out[name] = AlignmentCurve(track_alignment_smooth(), name)
        else:
            raise SystemExit(f"unknown curve {name!r}; expected one of {CURVES + EXTRA_CURVES}")
    return out


def node_parameters(curve, n_elements, nodes_per_element=2):
    """Node arc lengths: uniform in arc length, or at uniform stations for a track."""
    m = n_elements * (nodes_per_element - 1) + 1
    if isinstance(curve, AlignmentCurve):
        return curve.arc_length_at(np.linspace(0.0, curve.station_length, m))
    return np.linspace(0.0, curve.length, m)


# ------------------------------------------------------------------------ measurements
def cost(curve, x, method, repeats=3, samples=33):
    """Seconds (best of ``repeats``) to build the interpolation from nodal data and evaluate it
    at ``samples`` stations per element: ``(centreline, field)``.

    ``centreline``: rotation methods evaluate C_R (``quadrature`` tangent evaluations per
    station) and R_h; ANCF meshes evaluate r and r_x. ``field``: rotation methods evaluate
    R_h only (what a rotation-based element needs at its Gauss points); ANCF as before.
    """
    r, F, om = curve.nodes(x)
    npe = 3 if method == "cj3" else 2
    best_c = best_f = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        if method in ANCF_METHODS:
            mesh = rot.ancf_mesh(x, r, F, method, om)
            e = np.repeat(np.arange(mesh.n_elements), samples)
            xi = np.tile(np.linspace(0, 1, samples), mesh.n_elements)
            mesh.evaluate_element(e, xi)
            mesh.evaluate_element(e, xi, 1)
            dt = time.perf_counter() - t0
            best_c, best_f = min(best_c, dt), min(best_f, dt)
            continue
        name = "cj" if method == "cj3" else method
        f = rot.RotationField(x, r, F, name, om, nodes_per_element=npe)
        e = np.repeat(np.arange(f.n_elements), samples)
        xi = np.tile(np.linspace(0, 1, samples), f.n_elements)
        f.element_rotation(e, xi)
        best_f = min(best_f, time.perf_counter() - t0)
        t0 = time.perf_counter()
        f = rot.RotationField(x, r, F, name, om, nodes_per_element=npe)
        f.element_centreline(e, xi)
        f.element_rotation(e, xi)
        best_c = min(best_c, time.perf_counter() - t0)
    return best_c, best_f


def run(curves, max_elements=256, methods=CONTRACT_METHODS + EXTRA_METHODS, log=print):
    records = []
    counts = [2**k for k in range(int(math.log2(max_elements)) + 1)]
    for cname, curve in curves.items():
        for method in methods:
            for n in counts:
                npe = 3 if method == "cj3" else 2
                x = node_parameters(curve, n, npe)
                name = "cj" if method == "cj3" else method
                err = rot.interpolation_errors(curve, x, name, nodes_per_element=npe)
                rec = {"curve": cname, "method": method, "n_elements": n}
                rec.update(
                    {
                        k: err[k]
                        for k in (
                            "position_error",
                            "tangent_error",
                            "curvature_error",
                            "closure_gap",
                            "mismatch",
                        )
                    }
                )
                rec["seconds"], seconds_field = cost(curve, x, method)
                for k in (
                    "position_error_param",
                    "curvature_error_abs",
                    "frame_error",
                    "twist_error",
                    "torsion_error",
                    "mismatch_hermite",
                    "mismatch_helicoidal",
                    "helicoidal_error",
                ):
                    rec[k] = err[k]
                rec["seconds_field"] = seconds_field
                rec["n_nodes"] = int(x.size)
                records.append(rec)
            log(f"  {cname:9s} {method:9s} done")
    return records


def _table_rows(records, curves, methods):
    """``(curve, method, val(n, key), order(key))`` for each curve/method with records:
    formatted value at ``n`` elements and fitted observed order of ``key``."""
    for cname, curve in curves.items():
        fl = noise_floor(curve)
        for m in methods:
            rs = {r["n_elements"]: r for r in records if r["curve"] == cname and r["method"] == m}
            if not rs:
                continue

            def val(n, key, rs=rs):
                v = rs.get(n, {}).get(key)
                return "      -  " if v is None else f"{v:9.2e}"

            def order(key, cname=cname, m=m, fl=fl):
                o = observed_order(records, cname, m, key, fl)
                return "    -" if o is None else f"{o:5.2f}"

            yield cname, m, val, order


def observed_order(records, curve, method, key, floor):
    pts = [
        (r["n_elements"], r[key])
        for r in records
        if r["curve"] == curve
        and r["method"] == method
        and r[key] is not None
        and FIT_RANGE[0] <= r["n_elements"] <= FIT_RANGE[1]
        and r[key] > floor
    ]
    if len(pts) < 3:
        return None
    n, e = np.array(pts, dtype=float).T
    return float(-np.polyfit(np.log(n), np.log(e), 1)[0])


def noise_floor(curve):
    """Errors below this are rounding: 1e-13 times the curve size (at least 1)."""
    return 1e-13 * max(
        1.0, float(np.ptp(curve.position(np.linspace(0, curve.length, 64)), axis=0).max())
    )


def objectivity_table(curves, n_elements=(8, 32), methods=CONTRACT_METHODS + EXTRA_METHODS):
    rows = []
    for cname, curve in curves.items():
        for n in n_elements:
            for method in methods:
                npe = 3 if method == "cj3" else 2
                x = node_parameters(curve, n, npe)
                r, F, om = curve.nodes(x)
                name = "cj" if method == "cj3" else ("hermite" if method == "higher" else method)
                for qname, Q in (("general", Q_GENERAL), ("yaw", Q_YAW)):
                    o = rot.objectivity(x, r, F, name, Q, omega=om, nodes_per_element=npe)
                    rows.append(
                        {
                            "curve": cname,
                            "method": method,
                            "n_elements": n,
                            "rotation": qname,
                            "frame": o["frame"],
                            "position": o["position"],
                            "relative": o["relative"],
                        }
                    )
    return rows


# ------------------------------------------------------------------------ output
def _atomic_write(path, write):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp-", suffix=os.path.basename(path))
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json(path, records):
    _atomic_write(path, lambda fh: json.dump(records, fh, indent=1))


def write_csv(path, records):
    keys = list(records[0].keys())

    def w(fh):
        wr = csv.DictWriter(fh, fieldnames=keys)
        wr.writeheader()
        for r in records:
            wr.writerow({k: ("" if r[k] is None else r[k]) for k in keys})

    _atomic_write(path, w)


def write_png(directory, records, curves, methods):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(directory, exist_ok=True)
    keys = (
        "position_error",
        "tangent_error",
        "curvature_error",
        "closure_gap",
        "mismatch",
        "frame_error",
    )
    colour = {m: plt.cm.tab10(i % 10) for i, m in enumerate(methods)}
    for cname in curves:
        fig, axes = plt.subplots(2, 3, figsize=(14, 8))
        for ax, key in zip(axes.ravel(), keys):
            for m in methods:
                pts = [
                    (r["n_elements"], r[key])
                    for r in records
                    if r["curve"] == cname
                    and r["method"] == m
                    and r[key] is not None
                    and r[key] > 0
                ]
                if pts:
                    n, e = np.array(pts).T
                    ax.loglog(
                        n, e, "o-" if m in ANCF_METHODS else "s--", label=m, ms=3, color=colour[m]
                    )
            ax.set_title(f"{cname}: {key}")
            ax.set_xlabel("elements")
            ax.grid(True, which="both", alpha=0.3)
        axes[0, 0].legend(fontsize=7)
        fig.tight_layout()
        path = os.path.join(directory, f"rotation_vs_displacement_{cname}.png")
        tmp = path + ".tmp.png"
        fig.savefig(tmp, dpi=90)
        os.replace(tmp, path)
        plt.close(fig)


def summary(records, curves, methods, show=(4, 16, 64)):
    lines = []
    head = (
        f"{'curve':12s} {'method':9s} "
        + " ".join(f"pos@{n:<4d}" for n in show)
        + "  p_pos  p_tan  p_kap  p_gap  p_mis   gap@16    mis@16    t@64[s]  tR@64[s]"
    )
    lines.append(head)
    lines.append("-" * len(head))
    for cname, m, val, order in _table_rows(records, curves, methods):
        lines.append(
            f"{cname:12s} {m:9s} "
            + " ".join(val(n, "position_error") for n in show)
            + "  "
            + " ".join(
                order(k)
                for k in (
                    "position_error",
                    "tangent_error",
                    "curvature_error",
                    "closure_gap",
                    "mismatch",
                )
            )
            + f" {val(16, 'closure_gap')} {val(16, 'mismatch')} {val(64, 'seconds')} "
            + val(64, "seconds_field")
        )
    lines += [
        "",
        "Frames, twist and torsion (rotation fields carry a frame; ANCF cables do not):",
        "",
    ]
    head = (
        f"{'curve':12s} {'method':9s}  frame@16  p_frame  twist@16  p_twist  torsion@16  p_tors  "
        "pos_param@16  mis_herm@16  mis_se3@16  se3_err@16  p_se3"
    )
    lines += [head, "-" * len(head)]
    for cname, m, val, o in _table_rows(records, curves, methods):

        def v(key, n=16, val=val):
            return val(n, key)

        lines.append(
            f"{cname:12s} {m:9s} {v('frame_error')}   {o('frame_error')}  {v('twist_error')}   "
            f"{o('twist_error')}  {v('torsion_error')}    {o('torsion_error')}     "
            f"{v('position_error_param')}    {v('mismatch_hermite')}   "
            f"{v('mismatch_helicoidal')}  "
            f"{v('helicoidal_error')}  {o('helicoidal_error')}"
        )
    return "\n".join(lines)


def objectivity_summary(rows):
    lines = [
        f"{'curve':12s} {'method':9s} {'n':>4s}  {'Q general: frame / position':>30s}  "
        f"{'Q yaw: frame / position':>26s}"
    ]
    keyed = {(r["curve"], r["method"], r["n_elements"], r["rotation"]): r for r in rows}
    for (c, m, n, q), r in keyed.items():
        if q != "general":
            continue
        y = keyed[(c, m, n, "yaw")]
        lines.append(
            f"{c:12s} {m:9s} {n:4d}  {r['frame']:13.2e} / {r['position']:9.2e}  "
            f"{y['frame']:13.2e} / {y['position']:9.2e}"
        )
    return "\n".join(lines)


def _fmt(v):
    return "-" if v is None else f"{v:.2e}"


def markdown_tables(records, obj, curves, methods):
    """Markdown tables of errors, observed orders, costs and objectivity (for docs/rotation.md)."""
    out = []
    orders = (
        "position_error",
        "tangent_error",
        "curvature_error",
        "closure_gap",
        "mismatch",
        "frame_error",
        "helicoidal_error",
    )
    out.append(
        "| curve | method | pos n=4 | pos n=16 | pos n=64 | p pos | p tan | p curv | p gap "
        "| p mismatch "
        "| p frame | gap n=16 | mismatch n=16 | frame n=16 | twist n=16 |"
    )
    out.append("|" + "---|" * 15)
    for c, curve in curves.items():
        fl = noise_floor(curve)
        for m in methods:
            rs = {r["n_elements"]: r for r in records if r["curve"] == c and r["method"] == m}
            if not rs:
                continue
            od = {k: observed_order(records, c, m, k, fl) for k in orders}
            of = ["-" if od[k] is None else f"{od[k]:.2f}" for k in orders[:6]]
            g = lambda n, k, rs=rs: _fmt(rs.get(n, {}).get(k))
            out.append(
                f"| {c} | {m} | {g(4, 'position_error')} | {g(16, 'position_error')} | "
                f"{g(64, 'position_error')} | " + " | ".join(of) + f" | {g(16, 'closure_gap')} | "
                f"{g(16, 'mismatch')} | {g(16, 'frame_error')} | {g(16, 'twist_error')} |"
            )
    out.append("")
    out.append(
        "| curve | method | n | Q general: frame [rad] | Q general: position [m] "
        "| yaw: frame [rad] "
        "| yaw: position [m] |"
    )
    out.append("|" + "---|" * 7)
    keyed = {(r["curve"], r["method"], r["n_elements"], r["rotation"]): r for r in obj}
    for (c, m, n, q), r in keyed.items():
        if q == "general":
            y = keyed[(c, m, n, "yaw")]
            out.append(
                f"| {c} | {m} | {n} | {_fmt(r['frame'])} | {_fmt(r['position'])} "
                f"| {_fmt(y['frame'])} "
                f"| {_fmt(y['position'])} |"
            )
    out.append("")
    out.append("| method | " + " | ".join(f"{c}: s (field only) n=64" for c in curves) + " |")
    out.append("|" + "---|" * (len(curves) + 1))
    for m in methods:
        cells = []
        for c in curves:
            r = next(
                (
                    r
                    for r in records
                    if r["curve"] == c and r["method"] == m and r["n_elements"] == 64
                ),
                None,
            )
            cells.append("-" if r is None else f"{r['seconds']:.2e} ({r['seconds_field']:.2e})")
        out.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", metavar="PATH", help="write the records (contract methods) as JSON")
    ap.add_argument(
        "--json-all",
        action="store_true",
        help="include the extra method cj3 and the extra curve track_smooth in --json",
    )
    ap.add_argument("--csv", metavar="PATH", help="write all records as CSV")
    ap.add_argument("--png-dir", metavar="DIR", help="write log-log plots of the errors")
    ap.add_argument(
        "--objectivity-json", metavar="PATH", help="write the objectivity study as JSON"
    )
    ap.add_argument("--markdown", metavar="PATH", help="write the summary tables as Markdown")
    ap.add_argument(
        "--max-elements",
        type=int,
        default=256,
        help="largest element count per curve, a power of 2 (default 256)",
    )
    ap.add_argument(
        "--curves",
        default=",".join(CURVES + EXTRA_CURVES),
        help="comma-separated subset of " + ",".join(CURVES + EXTRA_CURVES) + " (default all)",
    )
    args = ap.parse_args(argv)
    if args.max_elements < 1:
        raise SystemExit("--max-elements must be >= 1")
    curves = make_curves([c for c in args.curves.split(",") if c])
    methods = CONTRACT_METHODS + EXTRA_METHODS
    t0 = time.perf_counter()
    records = run(curves, args.max_elements, methods)
    print(
        f"\n{len(records)} records in {time.perf_counter() - t0:.1f} s; "
        f"orders fitted over n = {FIT_RANGE[0]}..{FIT_RANGE[1]} (errors above 1e-13 x curve size)\n"
    )
    print(summary(records, curves, methods))
    obj = objectivity_table(curves, methods=methods)
    print("\nObjectivity: largest difference between interp(Q data) and Q interp(data)\n")
    print(objectivity_summary(obj))
    if args.json:
        write_json(
            args.json,
            records
            if args.json_all
            else [r for r in records if r["method"] in CONTRACT_METHODS and r["curve"] in CURVES],
        )
    if args.csv:
        write_csv(args.csv, records)
    if args.objectivity_json:
        write_json(args.objectivity_json, obj)
    if args.markdown:
        text = markdown_tables(records, obj, curves, methods)
        _atomic_write(args.markdown, lambda fh: fh.write(text))
    if args.png_dir:
        write_png(args.png_dir, records, curves, methods)
    return records, obj


if __name__ == "__main__":
    main()
