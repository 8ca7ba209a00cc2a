"""Creep forces in a spiral with exact against shared rail geometry: a freight wagon wheelset.
===========================================================================================

The study of Marquis, Zaazaa, Sinokrot & Shabana (ASME J. Comput. Nonlinear Dyn. 5(1), 2010):
how much the creep forces change when the left and right rails of a spiral are given one
shared geometry (both in the centreline's track frame, parallel tangents) instead of each its
own profile frame, pitched against the other by the cant gradient.

Vehicle (a loaded two-axle-bogie freight wagon):

- axle load 22.5 t (EN 15528 line category D), i.e. 110.3 kN per wheel;
- wheels 920 mm (r0 = 0.46 m, the usual freight wheel diameter), S1002 profile (EN 13715),
  back-to-back 1360 mm;
- centre of gravity 1.8 m above the rails (loaded wagon, assumed) for the load transfer;
- UIC60 (60E1, EN 13674-1) rails at 1:40, 1435 mm gauge, rail heads 1.5 m apart;
- steel, G = 82 GPa, nu = 0.28, mu = 0.3; FASTSIM 16 x 16.

Track: tangent, clothoid with a linear cant ramp to R = 600 m and 150 mm cant over 100 m
(cant gradient 1.5 mm/m), arc; zero grade.  The wheelset runs centred and radial (kinematic
mode: zero lateral shift and yaw relative to the track) at 80 km/h.

With ``--quasistatic`` the wagon's rigid two-axle bogie (1.8 m wheelbase, Y25-like) also
curves quasi-statically through the same track with both geometries: lateral shift and yaw of
the bogie solved at every station so that the wheel-rail forces balance the cant deficiency
(here a cant excess of 24 mm) and the yaw moment vanishes; ``spiral_bogie.png`` shows the
wheelsets' lateral shifts and the wheels' lateral forces Y, exact and shared.

Run::

    python examples/spiral_creep_study.py --out spiral_out
    python examples/spiral_creep_study.py --quick --json spiral.json
    python examples/spiral_creep_study.py --quick --quasistatic --no-plots

It writes ``spiral_creep.png`` (relative pitch; longitudinal and lateral creep forces both ways;
their relative difference), ``spiral_scaling.png`` (the difference against cant gradient, speed
and spiral length) and ``spiral_ancf.png`` (the error of the ANCF rail surfaces in the creep
forces against element length, next to the exact-shared difference), and the tables as CSV.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from contact.run import Vehicle, run
from contact.sweeps import Case, sweep, write_table

FREIGHT = Case(speed=80 / 3.6, cant=0.150, spiral_length=100.0, radius=600.0,
               tangent_length=30.0, arc_length=60.0, wheel_load=110.3e3, cg_height=1.8,
               mu=0.3, grid=16, step=0.5, rails="ancf", element_length=5.0)


def _run(case: Case, rails: str, element_length: float | None = None):
    veh = Vehicle(wheel_load=case.wheel_load, cg_height=case.cg_height)
    return run(case.track(), speed=case.speed, step=case.step, vehicle=veh, rails=rails,
               element_length=element_length or case.element_length, mu=case.mu,
               grid=case.grid).table


def _bogie(case: Case) -> tuple[dict, dict]:
    """Quasi-static curving of the wagon's rigid bogie (semi-wheelbase 0.9 m), both
    geometries, exact rails: the table and the key numbers."""
    veh = Vehicle(wheel_load=case.wheel_load, cg_height=case.cg_height, semi_wheelbase=0.9)
    res = run(case.track(), speed=case.speed, step=case.step, vehicle=veh, rails="exact",
              mu=case.mu, grid=case.grid, mode="quasistatic")
    T = res.table
    lead = T["wheelset"] == 0
    key = {"bogie_stations": int(lead.sum()),
           "bogie_max_residual": max(float(res.solver[g]["residual"].max())
                                     for g in ("exact", "shared")),
           "bogie_evaluations_per_station": float(np.mean(
               [res.solver[g]["evaluations"].mean() for g in ("exact", "shared")])),
           "bogie_lead_outer_Y_kN": 1e-3 * float(T["right_Y_exact"][lead].max()),
           "bogie_lead_outer_YQ": float(T["right_YQ_exact"][lead].max()),
           "bogie_lead_outer_contact_angle_deg": float(np.degrees(
               T["right_contact_angle_exact"][lead].max())),
           "bogie_Y_exact_minus_shared_max_N": float(max(
               np.abs(T[f"{s}_Y_exact"] - T[f"{s}_Y_shared"]).max() for s in ("left", "right")))}
    return T, key


def _plot_bogie(T: dict, out: Path, plt) -> Path:
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for w, ls in ((0, "-"), (1, "--")):
        m = T["wheelset"] == w
        name = "leading" if w == 0 else "trailing"
        for g, c in (("exact", "C0"), ("shared", "C1")):
            ax[0].plot(T["u"][m], 1e3 * T[f"y_{g}"][m], ls, color=c, label=f"{name}, {g}")
            for side, c2 in (("left", "C2"), ("right", "C3")):
                if g == "exact":
                    ax[1].plot(T["u"][m], 1e-3 * T[f"{side}_Y_{g}"][m], ls, color=c2,
                               label=f"{name} {side}, exact")
                else:
                    ax[1].plot(T["u"][m], 1e-3 * T[f"{side}_Y_{g}"][m], ":", color="k",
                               lw=0.8, label="shared geometry (each wheel)" if side == "left"
                               and w == 0 else None)
    ax[0].set_ylabel("lateral shift y [mm]")
    ax[1].set_ylabel("lateral wheel-rail force Y [kN]")
    ax[1].set_xlabel("station u [m]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, ncol=2)
    ax[0].set_title("Rigid freight bogie (1.8 m wheelbase), quasi-static curving:\n100 m "
                    "spiral to R = 600 m, 150 mm cant, 80 km/h")
    fig.tight_layout()
    p = out / "spiral_bogie.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def _plot_main(T: dict, out: Path, plt) -> Path:
    u = T["u"]
    fig, ax = plt.subplots(4, 1, figsize=(9, 12), sharex=True)
    ax[0].plot(u, 1e3 * T["relative_pitch"], label="relative pitch of the rail frames")
    ax[0].plot(u, 1e3 * T["longitudinal_angle_exact"], "--",
               label="angle between left/right longitudinal creep forces, exact")
    ax[0].plot(u, 1e3 * T["longitudinal_angle_shared"], ":",
               label="the same, shared geometry")
    ax[0].set_ylabel("angle [mrad]")
    for k, comp, name in ((1, "Fx", "longitudinal"), (2, "Fy", "lateral")):
        for side, c in (("left", "C0"), ("right", "C3")):
            ax[k].plot(u, 1e-3 * T[f"{side}_{comp}_exact"], color=c, label=f"{side}, exact")
            ax[k].plot(u, 1e-3 * T[f"{side}_{comp}_shared"], "--", color=c,
                       label=f"{side}, shared")
        ax[k].set_ylabel(f"{name} creep force {comp} [kN]")
    for side, c in (("left", "C0"), ("right", "C3")):
        for comp, ls in (("Fx", "-"), ("Fy", ":")):
            ref = np.abs(T[f"{side}_{comp}_exact"]).max()
            ax[3].plot(u, 100 * T[f"{side}_{comp}_diff"] / ref, ls, color=c,
                       label=f"{side} {comp}: (exact - shared) / max|exact|")
    ax[3].set_ylabel("relative difference [%]")
    ax[3].set_xlabel("station u [m]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8, ncol=2)
    ax[0].set_title("Freight wheelset, 22.5 t axle, S1002 on UIC60 1:40:\n100 m spiral to "
                    "R = 600 m, 150 mm cant, 80 km/h")
    fig.tight_layout()
    p = out / "spiral_creep.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="spiral_creep_out",
                    help="output folder for PNGs and CSV tables (default: %(default)s)")
    ap.add_argument("--json", default=None, help="write the key numbers to this JSON file")
    ap.add_argument("--quick", action="store_true",
                    help="coarser stations (2 m) and fewer sweep points")
    ap.add_argument("--workers", type=int, default=None,
                    help="processes of the sweeps (default: the number of cores)")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNGs")
    ap.add_argument("--quasistatic", action="store_true",
                    help="also the quasi-static curving of the wagon's rigid bogie")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = replace(FREIGHT, step=2.0 if args.quick else FREIGHT.step)

    # 1. the study on the ANCF rail surfaces (5 m elements) and on the exact rails
    T = _run(base, "ancf")
    Tx = _run(base, "exact")
    write_table(T, out / "spiral_creep.csv")
    sp = (T["u"] > base.tangent_length) & (T["u"] < base.tangent_length + base.spiral_length)
    key = {"max_relative_pitch_mrad": 1e3 * float(np.abs(T["relative_pitch"]).max()),
           "max_longitudinal_angle_mrad": 1e3 * float(np.abs(T["longitudinal_angle_exact"]).max())}
    for side in ("left", "right"):
        for comp in ("Fx", "Fy"):
            ref = float(np.abs(T[f"{side}_{comp}_exact"]).max())
            d = float(np.abs(T[f"{side}_{comp}_diff"][sp]).max())
            key[f"{side}_{comp}_max_N"] = ref
            key[f"{side}_{comp}_diff_N"] = d
            key[f"{side}_{comp}_diff_rel"] = d / ref
    print("exact against shared geometry in the spiral (ANCF rail surfaces, 5 m elements):")
    for k, v in key.items():
        print(f"  {k:32s} {v:12.5g}")

    # 2. scaling with cant gradient, speed and spiral length (sweeps through a process pool)
    q = args.quick
    grids = {
        "cant_gradient": {"cant_gradient": [0.5e-3, 1e-3, 1.5e-3, 2e-3] if q else
                          [0.5e-3, 1e-3, 1.5e-3, 2e-3, 2.5e-3]},
        "speed": {"speed": [10.0, 20.0, 30.0] if q else [5.0, 10.0, 15.0, 20.0, 25.0, 30.0]},
        "spiral_length": {"spiral_length": [50.0, 100.0, 200.0] if q else
                          [50.0, 75.0, 100.0, 150.0, 200.0]},
    }
    scal = {}
    sbase = replace(base, step=2.0 if q else 1.0)
    for name, grid in grids.items():
        tab = sweep(grid, sbase, max_workers=args.workers, progress=False)
        write_table(tab, out / f"scaling_{name}.csv")
        scal[name] = tab
        print(f"scaling with {name}:")
        for i in range(len(tab["case"])):
            x = tab[name][i]
            rp = 1e3 * tab["max_relative_pitch"][i]
            print(f"  {name} = {x:<8.4g} max relative pitch {rp:.4f} mrad, max |dFy| left "
                  f"{tab['max_abs_left_Fy_diff'][i]:8.2f} N, right "
                  f"{tab['max_abs_right_Fy_diff'][i]:8.2f} N, max |dFx| left "
                  f"{tab['max_abs_left_Fx_diff'][i]:8.3f} N")
    key["dFy_per_cant_gradient_slope"] = float(np.polyfit(
        np.log(scal["cant_gradient"]["cant_gradient"]),
        np.log(scal["cant_gradient"]["max_abs_left_Fy_diff"]), 1)[0])

    # 3. the error of the ANCF rail surfaces in the creep forces, against element length
    hs = [20.0, 10.0, 5.0, 2.5] if not q else [20.0, 10.0, 5.0]
    ancf_err = []
    for h in hs:
        Th = _run(base, "ancf", h)
        ancf_err.append(max(float(np.abs(Th[f"{s}_{c}_exact"] - Tx[f"{s}_{c}_exact"]).max())
                            for s in ("left", "right") for c in ("Fx", "Fy")))
    order = float(np.polyfit(np.log(hs), np.log(ancf_err), 1)[0])
    geo = max(key[f"{s}_Fy_diff_N"] for s in ("left", "right"))
    key["ancf_element_lengths_m"] = hs
    key["ancf_creep_force_error_N"] = ancf_err
    key["ancf_error_order"] = order
    print("ANCF rail surfaces against the exact rails (largest creep force error):")
    for h, e in zip(hs, ancf_err):
        print(f"  element {h:5.1f} m: {e:10.3e} N   (exact - shared: {geo:.1f} N)")
    print(f"  fitted order {order:.2f}")

    TB = None
    if args.quasistatic:
        TB, kb = _bogie(base)
        write_table(TB, out / "spiral_bogie.csv")
        key.update(kb)
        print("quasi-static curving of the rigid bogie (exact rails, both geometries):")
        for k, v in kb.items():
            print(f"  {k:36s} {v:12.5g}")

    if not args.no_plots:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no plots written", file=sys.stderr)
        else:
            _plot_main(T, out, plt)
            if TB is not None:
                _plot_bogie(TB, out, plt)
            fig, ax = plt.subplots(1, 3, figsize=(13, 4))
            for a, (name, unit, f) in zip(ax, (("cant_gradient", "mm/m", 1e3),
                                               ("speed", "m/s", 1.0),
                                               ("spiral_length", "m", 1.0))):
                tab = scal[name]
                for side, c in (("left", "C0"), ("right", "C3")):
                    a.plot(f * tab[name], tab[f"max_abs_{side}_Fy_diff"], "o-", color=c,
                           label=f"{side} |Fy exact - shared|")
                    a.plot(f * tab[name], tab[f"max_abs_{side}_Fx_diff"], "s--", color=c,
                           label=f"{side} |Fx exact - shared|")
                a.set_xlabel(f"{name.replace('_', ' ')} [{unit}]")
                a.set_ylabel("largest difference in the spiral [N]")
                a.grid(True, alpha=0.3)
                a.legend(fontsize=7)
            fig.suptitle("Exact against shared geometry: scaling (freight wheelset)")
            fig.tight_layout()
            fig.savefig(out / "spiral_scaling.png", dpi=110)
            plt.close(fig)
            fig, a = plt.subplots(figsize=(6.5, 4.5))
            a.loglog(hs, ancf_err, "o-", label=f"ANCF rail surfaces vs exact (order {order:.1f})")
            a.axhline(geo, color="C3", ls="--", label="exact vs shared geometry (spiral)")
            a.set_xlabel("ANCF element length [m]")
            a.set_ylabel("largest creep force difference [N]")
            a.grid(True, which="both", alpha=0.3)
            a.legend(fontsize=8)
            a.set_title("Which is larger: ANCF surface error or the shared-geometry error")
            fig.tight_layout()
            fig.savefig(out / "spiral_ancf.png", dpi=110)
            plt.close(fig)
    if args.json:
        Path(args.json).write_text(json.dumps(key, indent=1))
    return key


if __name__ == "__main__":
    main()
