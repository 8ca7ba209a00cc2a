"""The ``ancf-rail`` command.

``ancf-rail run [SCENARIO.toml] [--out DIR]``
    Run the main job (:func:`contact.job.run_job`) on a scenario, or on the built-in default
    track without one.
``ancf-rail export SOURCE [--format iges step ...] [--out DIR]``
    Write the rails of a scenario file, a design table, a LandXML or an IFC file (or
    ``default``) as CAD splines and meshes.

Exit codes: 0 success, 2 bad input (a scenario, file or option the package refuses; the
message names the key or value), 1 any other failure.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from ancf.errors import AncfError
from contact.errors import ContactError
from contact.scenario import EXPORT_FORMATS, Scenario, ScenarioError, load_scenario
from track.errors import TrackError

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="ancf-rail",
        description="ANCF rails on a railway track: the main job and CAD export.")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser(
        "run", help="run the main job on a scenario (default: the built-in default track)",
        description="Build the track, both rails as ANCF meshes and B-splines, the rail "
                    "surfaces; write report.md, results.csv, plots and exports to --out.")
    run.add_argument("scenario", nargs="?", default=None,
                     help="scenario TOML file (default: the built-in default track)")
    _common(run)
    run.add_argument("--no-plots", action="store_true",
                     help="do not write the PNG plots (default: write them)")

    exp = sub.add_parser(
        "export", help="write the rails of a track as CAD splines and meshes",
        description="Write both rails of a track as B-spline curves (IGES/STEP/DXF), the rail "
                    "head surfaces as B-spline surfaces (IGES/STEP) and surface meshes "
                    "(STL/PLY/OBJ/GLB).")
    exp.add_argument("source",
                     help="'default', a scenario (.toml with [track]/[rails]/[output]), a "
                          "design table (.csv/.toml), LandXML (.xml) or IFC (.ifc) file")
    _common(exp)
    exp.add_argument("--format", nargs="+", choices=EXPORT_FORMATS, default=None,
                     help="formats to write (default: the scenario's, else iges step dxf stl)")
    exp.add_argument("--name", default="",
                     help="alignment name inside a file holding several (default: the only one)")
    return ap


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="ancf-rail-out", help="output folder (default: %(default)s)")
    p.add_argument("--element-length", type=float, default=None,
                   help="ANCF element length along the rails, m (default: 5.0 or the "
                        "scenario's)")
    p.add_argument("--units", choices=("m", "mm"), default=None,
                   help="units of the CAD files (default: m or the scenario's)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on standard error")


def _scenario_for_export(source: str) -> Scenario:
    p = Path(source)
    if source == "default":
        return Scenario(exports=("iges", "step", "dxf", "stl"))
    if p.suffix.lower() == ".toml" and _is_scenario(p):
        return load_scenario(p)
    if not p.is_file():
        raise ScenarioError(f"no file {source!r}")
    return Scenario(source=str(p.resolve()), exports=("iges", "step", "dxf", "stl"))


def _is_scenario(p: Path) -> bool:
    import tomllib

    try:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return True  # let load_scenario report it
    return bool(set(doc) & {"track", "rails", "output"}) and "row" not in doc


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``ancf-rail`` console script; returns the exit code."""
    args = _parser().parse_args(argv)
    from contact.job import run_job

    try:
        if args.command == "run":
            scen = load_scenario(args.scenario)
        else:
            scen = _scenario_for_export(args.source)
            if args.name:
                scen = replace(scen, name=args.name)
            if args.format:
                scen = replace(scen, exports=tuple(args.format))
        if args.element_length is not None:
            if not args.element_length > 0:
                raise ScenarioError(f"--element-length {args.element_length!r}: expected > 0 m")
            scen = replace(scen, element_length=float(args.element_length))
        if args.units is not None:
            scen = replace(scen, units=args.units)
        if not args.quiet:
            print(f"ancf-rail {args.command}: {scen.title} -> {args.out}", file=sys.stderr)
        summary = run_job(scen, args.out, progress=not args.quiet,
                          plots=args.command == "run" and not args.no_plots)
    except (AncfError, TrackError, ContactError) as exc:  # bad input, named by the package
        print(f"ancf-rail: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ancf-rail: interrupted", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - the command reports, then fails with 1
        print(f"ancf-rail: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    _summary(summary)
    return 0


def _summary(s: dict) -> None:
    print(f"track length {s['length']:.3f} m; largest relative rail pitch "
          f"{1e3 * s['max_relative_pitch']:.4f} mrad")
    for side in ("left", "right"):
        c = s["checks"][side]
        print(f"{side:>5} rail: {c['elements']} elements, {c['control_points']} B-spline "
              f"control points, position error {c['position_error_m']:.2e} m, "
              f"|spline - mesh| {c['spline_vs_mesh_m']:.1e} m")
    print(f"wrote {len(s['files'])} files to {Path(s['files'][-1]).parent}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
