"""EN 15302 reference cases E1-E9: equivalent conicity of the Annex D profiles.
============================================================================

Wheel profiles A, B, H, I (EN 15302 Annex D) on rail profile A, combined as in Annex E:
E1-E4 the same profile left and right (A, B, H, I) with 920 mm wheels, E5-E8 the same with a
918 mm left wheel, E9 wheel A right and B left.  The profile files share one lateral axis and
origin per side (the rail file is already inclined 1:20 and placed under the taping line of the
centred wheel), so the rails are mounted on a straight track at the wheels' taping-line
distance (flange back at -70 mm, back-to-back 1360 mm).

The rolling radius difference is computed by the rigid contact search with the wheelset's
roll held at zero (each wheel lowered onto its rail), on -9 ... +9 mm in 0.1 mm steps, and the
equivalent conicity by EN 15302 Annex B (:func:`contact.conicity.equivalent_conicity`).
Lateral shift positive towards the right rail, Delta r = r_right - r_left.

Run ``python examples/en15302_conicity.py [--json PATH] [--plot PNG]``; ``main()`` returns
``{"E1": {"amplitude_mm": [...], "conicity": [...]}, ...}``.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile

import numpy as np

from contact.conicity import equivalent_conicity, rolling_radius_table
from contact.search import TrackSection
from contact.wheels import WheelProfile, Wheelset, WheelsetPose
from track.alignment import Alignment, Line
from track.profiles import RailProfile
from track.rails import RailPair
from track.surface import rail_surfaces

#: case: (right wheel, left wheel, right diameter, left diameter) in mm (EN 15302 Annex E)
CASES = {"E1": ("A", "A", 920, 920), "E2": ("B", "B", 920, 920), "E3": ("H", "H", 920, 920),
         "E4": ("I", "I", 920, 920), "E5": ("A", "A", 920, 918), "E6": ("B", "B", 920, 918),
         "E7": ("H", "H", 920, 918), "E8": ("I", "I", 920, 918), "E9": ("A", "B", 920, 920)}
STATION = 5.0


def rail_profile() -> RailProfile:
    """EN 15302 rail profile A as shipped (two columns, mm, already inclined 1:20)."""
    from importlib import resources

    from track.profiles import read_columns

    ref = resources.files("contact").joinpath("data", "SUIC519A.dat")
    with resources.as_file(ref) as path:
        return read_columns(path)


def main(amplitudes_mm=np.arange(1.0, 7.01, 0.5), y_max_mm: float = 9.0,
         step_mm: float = 0.1, cases=tuple(CASES)) -> dict:
    """Conicity per case for the amplitudes; also the Delta r tables under ``"_dr"``."""
    # the rail profile origin sits under the taping line: rail head distance = 2 x 0.750 m
    rails = RailPair(Alignment([Line(10.0)], rail_head_distance=1.5))
    section = TrackSection(rail_surfaces(rails, rail_profile()), STATION)
    y_b = np.arange(-y_max_mm, y_max_mm + 1e-9, step_mm) * 1e-3
    amps = np.asarray(amplitudes_mm, dtype=float) * 1e-3
    out: dict = {}
    dr_tables = {}
    for name in cases:
        right, left, d_r, d_l = CASES[name]
        ws = Wheelset(WheelProfile.builtin("EN15302-" + left),
                      WheelProfile.builtin("EN15302-" + right), back_to_back=1.360,
                      flange_back=-0.070, radius=(d_l / 2000.0, d_r / 2000.0),
                      pose=WheelsetPose(station=STATION))
        tab = rolling_radius_table(ws, section, -y_b)  # track y is positive to the left
        dr = -tab.delta_r  # r_right - r_left
        lam = equivalent_conicity(y_b, dr, amps)
        out[name] = {"amplitude_mm": [float(a) for a in amps * 1e3],
                     "conicity": [None if not np.isfinite(v) else float(v) for v in lam]}
        dr_tables[name] = (y_b * 1e3, dr * 1e3)
    out["_dr"] = dr_tables
    return out


def _write_json(path: str, res: dict) -> None:
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump({k: v for k, v in res.items() if not k.startswith("_")}, fh, indent=1)
    os.replace(tmp, path)


def _plot(res: dict, path: str) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (pip install ancf-rail[plot])")
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, (y, dr) in res["_dr"].items():
        ax[0].plot(y, dr, label=name)
        ax[1].plot(res[name]["amplitude_mm"], res[name]["conicity"], "o-", ms=3, label=name)
    ax[0].set_xlabel("lateral shift y [mm] (towards the right rail)")
    ax[0].set_ylabel("rolling radius difference r_R - r_L [mm]")
    ax[1].set_xlabel("amplitude [mm]")
    ax[1].set_ylabel("equivalent conicity tan(gamma_e) [-]")
    for a in ax:
        a.grid(True)
        a.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", metavar="PATH", help="write the conicity tables as JSON to PATH")
    ap.add_argument("--plot", metavar="PNG", help="plot Delta r and conicity to PNG")
    ap.add_argument("--y-max", type=float, default=9.0,
                    help="largest lateral shift of the Delta r table, mm (default 9)")
    args = ap.parse_args()
    res = main(y_max_mm=args.y_max)
    amps = res["E1"]["amplitude_mm"]
    print("amplitude [mm] " + " ".join(f"{a:6.1f}" for a in amps))
    for name in CASES:
        print(f"{name:14s} " + " ".join("   nan" if v is None else f"{v:6.3f}"
                                        for v in res[name]["conicity"]))
    if args.json:
        _write_json(args.json, res)
    if args.plot:
        _plot(res, args.plot)
