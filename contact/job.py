"""The main job: track, both rails as ANCF meshes and B-splines, surfaces, exports, a report.

:func:`run_job` builds the alignment of a :class:`~contact.scenario.Scenario`, both rails as
their own space curves (:class:`track.RailPair`) and as ANCF meshes, checks each mesh
against its exact B-spline (:func:`ancf.to_bspline`) and against the exact rail, sweeps the
rail profile along both rails, and writes to the output folder:

``report.md``
    the scenario, the alignment's segments, the ANCF rail errors and the plots;
``results.csv``
    one row per station: rail positions, curvature, cant, relative rail pitch, and the
    wheelset run of :func:`contact.run.run` on the ANCF rail surfaces: creep forces and spin
    moments of both wheels in the track frame with exact and with shared rail geometry
    (``{left,right}_{Fx,Fy,Fz,Mz}_{exact,shared}`` and their ``_diff``), the angle between the
    two wheels' longitudinal creep forces (``longitudinal_angle_{exact,shared}``), normal
    forces, Y/Q, creepages and the wheelset's pose;
``*.png``
    plan view, curvature and cant against station, relative rail pitch, ANCF rail errors,
    creep forces exact/shared and their difference;
``rails.igs``, ``rails.stp``, ``rails.dxf``
    both rails as B-spline curves and the rail head surfaces as B-spline surfaces;
``left_rail.stl``, ``right_rail.glb``, ...
    the rail surfaces as triangle meshes (trimesh).

Every file is written to a temporary name and renamed, so an interrupted run leaves no
half-written file.
"""

from __future__ import annotations

import io
import os
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import ancf
import track
from contact.scenario import Scenario, ScenarioError

__all__ = ["build_track", "run_job", "write_atomic"]


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


class _Stages:
    """Progress of the job's stages on a stream: a line per stage with its wall time."""

    def __init__(self, stream=None, enabled: bool = True):
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.times: dict[str, float] = {}

    def __call__(self, name: str, fn: Callable, *args, **kwargs):
        if self.enabled:
            print(f"  {name} ...", end="", file=self.stream, flush=True)
        t0 = time.perf_counter()
        out = fn(*args, **kwargs)
        dt = time.perf_counter() - t0
        self.times[name] = dt
        if self.enabled:
            print(f" {dt:.2f} s", file=self.stream, flush=True)
        return out


def build_track(scen: Scenario) -> track.Alignment:
    """The alignment a scenario names (the built-in default, or read from its file)."""
    if scen.source == "default":
        from track.scenarios import default_alignment

        return default_alignment()
    src = scen.path(scen.source)
    suffix = src.suffix.lower()
    name = scen.name or None
    if suffix in (".csv", ".toml"):
        al = track.read_design_table(src)
    elif suffix == ".xml":
        al = track.read_landxml(src, name)
    else:
        al = track.read_ifc(src, name)
    if isinstance(al, list):
        names = [getattr(a, "name", "?") for a in al]
        raise ScenarioError(f"[track] source {str(src)!r} holds {len(al)} alignments "
                            f"({names}); name one with [track] name")
    return al


def _profile(scen: Scenario) -> track.RailProfile:
    incl = None if scen.inclination in ("none", "") else scen.inclination
    if scen.profile in ("60E1", "UIC60"):
        return track.RailProfile.uic60(inclination=incl)
    return track.RailProfile.from_file(scen.path(scen.profile)).inclined(incl)


def _segments_table(al: track.Alignment) -> list[list[str]]:
    rows = []
    u0 = 0.0
    for i, seg in enumerate(al.horizontal):
        L = float(seg.length)
        k0, k1 = float(seg.k_start), float(seg.k_end)
        rows.append([str(i), type(seg).__name__, f"{u0:.3f}", f"{L:.3f}",
                     _radius(k0), _radius(k1)])
        u0 += L
    return rows


def _radius(k: float) -> str:
    return "inf" if k == 0.0 else f"{1.0 / k:.1f}"


def _md_table(head: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def _rails_and_meshes(scen: Scenario, al: track.Alignment) -> dict:
    pair = track.RailPair(al)
    meshes = pair.to_ancf(element_length=scen.element_length, order=scen.order,
                          c2=scen.c2 and scen.order == 3)
    splines = {side: ancf.to_bspline(m) for side, m in meshes.items()}
    checks = {}
    for side, rail in (("left", pair.left), ("right", pair.right)):
        m, spl = meshes[side], splines[side]
        xs = np.linspace(m.x[0], m.x[-1], 16 * m.n_elements + 1)
        err = rail.mesh_error(m)
        checks[side] = {
            "elements": int(m.n_elements),
            "control_points": int(spl.c.shape[0]),
            "spline_vs_mesh_m": float(np.abs(spl(xs) - m.evaluate(xs)).max()),
            "position_error_m": err["position"],
            "tangent_error_rad": err["tangent"],
            "curvature_error_per_m": err["curvature"],
        }
    return {"pair": pair, "meshes": meshes, "splines": splines, "checks": checks}


def _station_results(al: track.Alignment, pair: track.RailPair, step: float) -> dict:
    n = max(2, int(np.ceil(al.length / step)) + 1)
    u = np.linspace(0.0, al.length, n)
    cant = al.cant(u)
    return {
        "u": u,
        "left": pair.left.position(u),
        "right": pair.right.position(u),
        "curvature": al.curvature(u),
        "cant_left": cant[:, 0],
        "cant_right": cant[:, 1],
        "relative_pitch": pair.relative_pitch(u),
        "pitch_left": pair.left.pitch(u),
        "pitch_right": pair.right.pitch(u),
    }


_TRACK_COLUMNS = ["u", "left_x", "left_y", "left_z", "right_x", "right_y", "right_z",
                  "curvature", "cant_left", "cant_right", "pitch_left", "pitch_right",
                  "relative_pitch"]


def _results_csv(res: dict, wheelset: dict | None = None) -> str:
    cols = np.column_stack([res["u"], res["left"], res["right"], res["curvature"],
                            res["cant_left"], res["cant_right"], res["pitch_left"],
                            res["pitch_right"], res["relative_pitch"]])
    table = {name: cols[:, i] for i, name in enumerate(_TRACK_COLUMNS)}
    if wheelset is not None:
        for k, v in wheelset.items():
            if k not in table:
                table[k] = v
    from contact.run import table_to_csv

    return table_to_csv(table)


def _wheelset_run(scen: Scenario, al: track.Alignment, rails: dict, profile, u: np.ndarray
                  ) -> dict:
    """The wheelset study (:func:`contact.run.run`) at the stations of ``results.csv``."""
    from contact.run import Vehicle, run
    from track.rails import AncfRailSweep
    from track.scenarios import TrackScenario

    pair = rails["pair"]
    sc = TrackScenario(scen.title, al, pair, profile)
    veh = Vehicle(wheel_load=scen.wheel_load, semi_wheelbase=scen.semi_wheelbase or None)
    sweeps = None
    if scen.surfaces == "ancf":
        sweeps = {side: AncfRailSweep(rails["meshes"][side], pair.rail(side))
                  for side in ("left", "right")}
    lo, hi = float(veh.offsets.min()), float(veh.offsets.max())
    uu = u[(u + lo >= 0.0) & (u + hi <= al.length)]
    res = run(sc, speed=scen.speed, stations=uu, mode=scen.mode,
              lateral_shift=scen.lateral_shift, yaw=scen.yaw, vehicle=veh,
              rails=scen.surfaces, mu=scen.mu, grid=scen.creep_grid, sweeps=sweeps,
              strict=False)
    T = res.table
    if veh.n_wheelsets == 1 and len(uu) == len(u):
        return T
    # one row per station: the leading wheelset's columns, by station of the bogie centre
    lead = T["wheelset"] == 0
    out = {}
    for k, v in T.items():
        col = np.full(len(u), np.nan)
        col[np.isin(u, uu)] = np.asarray(v, dtype=float)[lead]
        out[k if k != "u" else "u_wheelset"] = col
    return out


def _plots(res: dict, al: track.Alignment, mesh_err: dict, out: Path,
           wheelset: dict | None = None) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    u = res["u"]
    written = []

    def save(fig, name):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
        plt.close(fig)
        written.append(write_atomic(out / name, buf.getvalue()))

    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(res["left"][:, 0], res["left"][:, 1], label="left rail")
    ax.plot(res["right"][:, 0], res["right"][:, 1], "--", label="right rail")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title("Plan view")
    ax.legend()
    ax.grid(True, alpha=0.3)
    save(fig, "plan.png")

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(u, 1e3 * res["curvature"], color="C0", label="curvature")
    ax.set_xlabel("station u [m]")
    ax.set_ylabel("horizontal curvature [1/km]", color="C0")
    tw = ax.twinx()
    tw.plot(u, 1e3 * res["cant_left"], color="C1", label="left rail elevation")
    tw.plot(u, 1e3 * res["cant_right"], color="C2", label="right rail elevation")
    tw.set_ylabel("rail head elevation (cant) [mm]")
    lines = ax.get_lines() + tw.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], loc="upper right")
    ax.set_title("Curvature and cant against station")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, "curvature_cant.png")

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(u, 1e3 * res["relative_pitch"], label="relative pitch (left vs right)")
    ax.plot(u, 1e3 * res["pitch_left"], ":", label="left rail pitch")
    ax.plot(u, 1e3 * res["pitch_right"], ":", label="right rail pitch")
    ax.set_xlabel("station u [m]")
    ax.set_ylabel("angle [mrad]")
    ax.set_title("Rail profile frames: pitch about the lateral axis")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, "relative_pitch.png")

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for side, style in (("left", "-"), ("right", "--")):
        e = mesh_err[side]
        ax.semilogy(e["u"], np.maximum(e["err"], 1e-16), style, marker=".", ms=3,
                    label=f"{side} rail")
    ax.set_xlabel("station u [m]")
    ax.set_ylabel("max |ANCF mesh - exact rail| per element [m]")
    ax.set_title("Position error of the ANCF rail meshes")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    save(fig, "ancf_rail_error.png")
    if wheelset is not None:
        save(creep_force_figure(wheelset), "creep_forces.png")
    return written


def creep_force_figure(T: dict):
    """Figure of the creep forces of both wheels, exact and shared geometry, and their
    difference against station (from a :func:`contact.run.run` table)."""
    import matplotlib.pyplot as plt

    u = T["u"] if "u_wheelset" not in T else T["u_wheelset"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9.5), sharex=True)
    for comp, ax, title in (("Fx", axes[0], "longitudinal"), ("Fy", axes[1], "lateral")):
        for side, c in (("left", "C0"), ("right", "C3")):
            ax.plot(u, 1e-3 * T[f"{side}_{comp}_exact"], color=c, label=f"{side}, exact")
            ax.plot(u, 1e-3 * T[f"{side}_{comp}_shared"], "--", color=c,
                    label=f"{side}, shared")
        ax.set_ylabel(f"{title} creep force {comp} [kN]")
        ax.legend(ncol=2, fontsize=8)
        ax.grid(True, alpha=0.3)
    ax = axes[2]
    for side, c in (("left", "C0"), ("right", "C3")):
        ax.plot(u, T[f"{side}_Fx_diff"], color=c, label=f"{side} Fx exact - shared")
        ax.plot(u, T[f"{side}_Fy_diff"], ":", color=c, label=f"{side} Fy exact - shared")
    ax.set_ylabel("difference [N]")
    ax.set_xlabel("station u [m]")
    ax.legend(ncol=2, fontsize=8)
    ax.grid(True, alpha=0.3)
    axes[0].set_title("Creep forces on the wheels (track frame): exact against shared rail "
                      "geometry")
    fig.tight_layout()
    return fig


def _mesh_error_profile(pair: track.RailPair, meshes: dict, n_per: int = 8) -> dict:
    out = {}
    for side, rail in (("left", pair.left), ("right", pair.right)):
        m = meshes[side]
        xi = (np.arange(n_per) + 0.5) / n_per
        xs = (m.element_starts[:, None] + m.element_lengths[:, None] * xi).ravel()
        uu = rail.station(xs)
        err = np.linalg.norm(m.evaluate(xs) - rail.position(uu), axis=1)
        # one value per element: its largest sampled error, at the element's mid-station
        out[side] = {"u": uu.reshape(-1, n_per).mean(axis=1),
                     "err": err.reshape(-1, n_per).max(axis=1)}
    return out


def _exports(scen: Scenario, rails: dict, profile, out: Path) -> list[Path]:
    curves = {f"{side}_rail": spl for side, spl in rails["splines"].items()}
    return track.export_rails(rails["pair"], out, scen.exports, profile=profile,
                              element_length=max(scen.element_length, 1.0), units=scen.units,
                              surface_step=scen.surface_step, curves=curves)


def run_job(scen: Scenario | None = None, out_dir: str | Path = "ancf-rail-out",
            progress: bool = True, plots: bool = True) -> dict:
    """Run the main job of a scenario and write its outputs to ``out_dir``.

    Parameters
    ----------
    scen : Scenario, optional
        Default: the built-in default track (:func:`contact.scenario.load_scenario`).
    out_dir : path-like
        Output folder (created).
    progress : bool
        Print each stage and its wall time on standard error.
    plots : bool
        Write the PNG plots (needs matplotlib, a base dependency).

    Returns
    -------
    dict
        ``"length"`` (m), ``"checks"`` (per rail: elements, control points, spline-mesh and
        mesh-rail errors), ``"max_relative_pitch"`` (rad), ``"files"`` (paths written),
        ``"times"`` (s per stage).
    """
    scen = Scenario() if scen is None else scen
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stage = _Stages(enabled=progress)
    al = stage("alignment", build_track, scen)
    rails = stage("rails as ANCF meshes and B-splines", _rails_and_meshes, scen, al)
    pair = rails["pair"]
    profile = _profile(scen)
    res = stage("stations", _station_results, al, pair, scen.station_step)
    ws = None
    if scen.run:
        ws = stage("wheelset run (exact and shared geometry)", _wheelset_run, scen, al, rails,
                   profile, res["u"])
    files = [write_atomic(out / "results.csv", _results_csv(res, ws))]
    errs = stage("mesh error profile", _mesh_error_profile, pair, rails["meshes"])
    if plots:
        files += stage("plots", _plots, res, al, errs, out, ws)
    files += stage("exports", _exports, scen, rails, profile, out)
    summary = {
        "length": float(al.length),
        "checks": rails["checks"],
        "max_relative_pitch": float(np.abs(res["relative_pitch"]).max()),
        "times": stage.times,
    }
    if ws is not None:
        summary["wheelset"] = _wheelset_summary(ws)
    report = _report(scen, al, summary, [p.name for p in files])
    files.append(write_atomic(out / "report.md", report))
    summary["files"] = files
    return summary


def _wheelset_summary(T: dict) -> dict:
    forces = {}
    for side in ("left", "right"):
        for c in ("Fx", "Fy", "Fz", "Mz"):
            ex = float(np.nanmax(np.abs(T[f"{side}_{c}_exact"])))
            d = float(np.nanmax(np.abs(T[f"{side}_{c}_diff"])))
            forces[f"{side}_{c}"] = {"max_exact": ex, "max_diff": d,
                                     "rel": d / ex if ex > 0 else float("nan")}
    return {"forces": forces,
            "max_angle_exact": float(np.nanmax(np.abs(T["longitudinal_angle_exact"]))),
            "max_angle_shared": float(np.nanmax(np.abs(T["longitudinal_angle_shared"])))}


def _report(scen: Scenario, al: track.Alignment, summary: dict, names: list[str]) -> str:
    c = summary["checks"]
    rows = [[side, str(c[side]["elements"]), str(c[side]["control_points"]),
             f"{c[side]['position_error_m']:.2e}", f"{c[side]['tangent_error_rad']:.2e}",
             f"{c[side]['curvature_error_per_m']:.2e}", f"{c[side]['spline_vs_mesh_m']:.1e}"]
            for side in ("left", "right")]
    element = "Cable5" if scen.order == 5 else ("Cable3, C2 by constraints" if scen.c2
                                                else "Cable3")
    parts = [
        "# ancf-rail run", "",
        f"Track: {scen.title}, {al.length:.3f} m; rails as {element} meshes of "
        f"{scen.element_length:g} m elements; profile {scen.profile} at inclination "
        f"{scen.inclination}.", "",
        "## Alignment (horizontal segments)", "",
        _md_table(["#", "type", "start u [m]", "length [m]", "R start [m]", "R end [m]"],
                  _segments_table(al)), "",
        "## ANCF rail meshes against the exact rails", "",
        "Maxima over 8 samples per element; `|spline - mesh|` is the exact B-spline of each "
        "mesh (scipy `BSpline`) against the mesh itself.", "",
        _md_table(["rail", "elements", "B-spline control points", "position [m]",
                   "tangent [rad]", "curvature [1/m]", "|spline - mesh| [m]"], rows), "",
        "## Rail profile frames", "",
        f"Largest relative pitch between the left and right profile frames: "
        f"{1e3 * summary['max_relative_pitch']:.4f} mrad (non-zero only where curvature or "
        "cant change: the rail tangents are parallel only where both are constant).", "",
    ]
    w = summary.get("wheelset")
    if w is not None:
        rows = [[k, f"{v['max_exact']:.1f}", f"{v['max_diff']:.2f}", f"{v['rel']:.2e}"]
                for k, v in w["forces"].items()]
        parts += [
            "## Wheelset run: exact against shared rail geometry", "",
            f"Mode {scen.mode}, V = {scen.speed:g} m/s, wheel load {scen.wheel_load:g} N, "
            f"mu = {scen.mu:g}, FASTSIM {scen.creep_grid}x{scen.creep_grid}, rail surfaces "
            f"{scen.surfaces}. Creep forces on the wheels in the track frame; `shared` puts "
            "both rails in the centreline's track frame (parallel tangents).", "",
            _md_table(["force", "max |exact| [N, N m]", "max |exact - shared|",
                       "relative"], rows), "",
            f"Largest angle between the left and right longitudinal creep forces: exact "
            f"{1e3 * w['max_angle_exact']:.4f} mrad, shared "
            f"{1e3 * w['max_angle_shared']:.1e} mrad.", "",
        ]
    for png, title in (("plan.png", "Plan view"), ("curvature_cant.png", "Curvature and cant"),
                       ("relative_pitch.png", "Relative rail pitch"),
                       ("ancf_rail_error.png", "ANCF rail error"),
                       ("creep_forces.png", "Creep forces, exact and shared geometry")):
        if png in names:
            parts += [f"![{title}]({png})", ""]
    parts += ["## Files", ""] + [f"- `{n}`" for n in names + ["report.md"]] + [""]
    t = summary["times"]
    parts += ["## Wall time per stage", "",
              _md_table(["stage", "s"], [[k, f"{v:.2f}"] for k, v in t.items()]), ""]
    return "\n".join(parts)
