"""FASTSIM on two classical cases: lateral creep with spin, and a pure longitudinal creep curve.
=============================================================================================

Case 1 (Kalker's FASTSIM example as shipped with Vollebregt's CONTACT, "fastsim"): Hertz
ellipse a = 8 mm (rolling direction), b = 4 mm, N = 82 kN, G = 82 GPa, nu = 0.28, mu = 0.3,
xi = 0, eta = -6.25e-4, spin phi = +0.625 1/m (6.25e-4 1/mm). Fy / (mu N) with the parabolic
and the elliptic traction bound, on 40 x 40 and 200 x 200 grids.

Case 2 (CONTACT example "tractcurv", Eurosprinter locomotive: N = 106.7 kN, a = 6.304 mm,
b = 12.61 mm, mu = 0.33): Fx / (mu N) against xi for FASTSIM (both bounds),
Shen-Hedrick-Elkins and Polach, printed beside the published FASTSIM (parabolic) curve of
that example.

Run ``python examples/fastsim_cases.py [--json PATH] [--plot PNG] [--flexibility KIND]``;
``main()`` returns the numbers.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile

import numpy as np

from contact.creep import fastsim, polach, shen_hedrick_elkins

G, NU = 82e9, 0.28

#: CONTACT "tractcurv" FASTSIM (parabolic bound) results, Fx / (mu N) (sign flipped)
TRACTCURV_XI_PERCENT = [0.001, 0.04, 0.08, 0.12, 0.16, 0.20, 0.24, 0.28, 0.32, 0.36, 0.40,
                        0.60, 1.0]
TRACTCURV_FASTSIM = [0.007126, 0.2577, 0.4653, 0.6281, 0.7521, 0.8433, 0.9075, 0.9505, 0.9770,
                     0.9915, 0.9978, 1.000, 1.000]


def lateral_spin_case(flexibility: str = "blended") -> dict[str, float]:
    """Fy / (mu N) of case 1 for both bounds on 40 x 40 and 200 x 200 elements."""
    a, b, N, mu = 8e-3, 4e-3, 82e3, 0.3
    out = {}
    for bound in ("parabolic", "elliptic"):
        for n in (40, 200):
            f = fastsim(0.0, -6.25e-4, 0.625, a, b, N, mu, G, NU, nx=n, ny=n, bound=bound,
                        flexibility=flexibility)
            out[f"{bound}_{n}"] = float(f.Fy / (mu * N))
    return out


def longitudinal_curve(n: int = 100, flexibility: str = "blended") -> dict[str, list[float]]:
    """Fx / (mu N) (sign flipped) of case 2 at the published creepages, per method."""
    a, b, N, mu = 6.304e-3, 12.61e-3, 106.7e3, 0.33
    xi = np.asarray(TRACTCURV_XI_PERCENT) / 100
    out = {"xi_percent": list(TRACTCURV_XI_PERCENT), "published_fastsim": TRACTCURV_FASTSIM}
    for bound in ("parabolic", "elliptic"):
        f = fastsim(xi, 0.0, 0.0, a, b, N, mu, G, NU, nx=n, bound=bound, flexibility=flexibility)
        out[f"fastsim_{bound}"] = (-f.Fx / (mu * N)).tolist()
    out["shen_hedrick_elkins"] = (-shen_hedrick_elkins(xi, 0, 0, a, b, N, mu, G, NU).Fx
                                  / (mu * N)).tolist()
    out["polach"] = (-polach(xi, 0, 0, a, b, N, mu, G, NU).Fx / (mu * N)).tolist()
    return out


def _write_json(path: str, data: dict) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(data, fh, indent=2)
    os.replace(tmp, path)


def _plot(curve: dict, path: str) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot written (pip install ancf-rail[plot])")
        return
    xi = np.asarray(curve["xi_percent"])
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(xi, curve["published_fastsim"], "ko", label="CONTACT FASTSIM (published)")
    for key, style in (("fastsim_parabolic", "-"), ("fastsim_elliptic", "--"),
                       ("shen_hedrick_elkins", "-."), ("polach", ":")):
        ax.plot(xi, curve[key], style, label=key.replace("_", " "))
    ax.set_xlabel("longitudinal creepage xi (%)")
    ax.set_ylabel("Fx / (mu N) (-)")
    ax.set_title("Pure longitudinal creep, N = 106.7 kN, a/b = 0.5, mu = 0.33")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(json_path: str | None = None, plot_path: str | None = None,
         flexibility: str = "blended") -> dict:
    """Run both cases, print tables, optionally write JSON and a plot; return the numbers."""
    cases = lateral_spin_case(flexibility)
    curve = longitudinal_curve(flexibility=flexibility)
    print("Case 1: lateral creep + spin, Fy / (mu N)")
    for k, v in cases.items():
        print(f"  {k:>15s}: {v:+.5f}")
    print("Case 2: pure longitudinal creep, Fx / (mu N)")
    print("  xi %    published  fastsim-par  fastsim-ell  SHE      Polach")
    for i, x in enumerate(curve["xi_percent"]):
        print(f"  {x:6.3f}  {curve['published_fastsim'][i]:.4f}     "
              f"{curve['fastsim_parabolic'][i]:.4f}       {curve['fastsim_elliptic'][i]:.4f}"
              f"       {curve['shen_hedrick_elkins'][i]:.4f}   {curve['polach'][i]:.4f}")
    if json_path:
        _write_json(json_path, cases)
    if plot_path:
        _plot(curve, plot_path)
    return {"cases": cases, "curve": curve}


def _cli() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--json", metavar="PATH", help="write case 1 as JSON {bound_grid: Fy/(mu N)}")
    p.add_argument("--plot", metavar="PNG", help="plot case 2 (needs matplotlib)")
    p.add_argument("--flexibility", default="blended", choices=("blended", "three", "weighted"),
                   help="FASTSIM flexibilities (default: blended, as CONTACT)")
    a = p.parse_args()
    main(a.json, a.plot, a.flexibility)


if __name__ == "__main__":
    _cli()
