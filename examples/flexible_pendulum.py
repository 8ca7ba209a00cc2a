"""The flexible pendulum of Berzeri & Shabana (2000, J. Sound Vib. 235:539-565).
=============================================================================

A very soft cable (L = 1.2 m, A = 0.0018 m^2, I = 1.215e-8 m^4, rho = 5540 kg/m^3,
E = 0.7 MPa) pinned at one end and released from the horizontal at rest swings under gravity
and stretches strongly. The published results are plots only, so the script reports what can
be checked: energy conservation of the generalised-alpha integrator with rho_inf = 1, the
largest axial stretch, and the tip path, for Cable3, C2-constrained Cable3 and Cable5.

``python examples/flexible_pendulum.py [--t-end 1.0] [--elements 8] [--dt 1e-3] [--png PATH]`` prints a
table and, with ``--png`` and matplotlib, plots the tip paths; ``main()`` returns the numbers.
"""

from __future__ import annotations

import argparse

import numpy as np

import ancf


def main(t_end: float = 1.0, n_elements: int = 8, dt: float = 1e-3) -> dict:
    section = ancf.Section(E=0.7e6, A=0.0018, I=1.215e-8, rho=5540.0)
    out = {}
    for name, kw in {"Cable3": {}, "C2 Cable3": {"c2": True}, "Cable5": {"order": 5}}.items():
        mesh = ancf.CableMesh.straight(1.2, n_elements, order=kw.get("order", 3))
        model = ancf.Model(mesh, section, c2=kw.get("c2", False)).pin(0).gravity((0.0, -9.81, 0.0))
        res = ancf.solve_dynamic(model, t_end, dt, rho_inf=1.0, stride=10)
        released = res.potential[0] - res.potential.min()
        xs = np.linspace(0.0, 1.2, 121)
        stretch = max(float(np.linalg.norm(res.mesh(i).evaluate(xs, 1), axis=1).max()) - 1.0
                      for i in range(res.t.size))
        tips = np.array([res.mesh(i).r[-1] for i in range(res.t.size)])
        out[name] = dict(
            energy_drift=float(np.abs(res.total - res.total[0]).max() / released),
            max_stretch=stretch,
            lowest_tip=float(tips[:, 1].min()),
            t=res.t,
            tip=tips,
        )
    return out


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        description="Flexible pendulum (Berzeri & Shabana 2000): energy drift, stretch, tip path"
    )
    ap.add_argument("--t-end", type=float, default=1.0, help="simulated time, s (default 1.0)")
    ap.add_argument("--elements", type=int, default=8, help="elements per mesh (default 8)")
    ap.add_argument("--dt", type=float, default=1e-3, help="time step, s (default 1e-3)")
    ap.add_argument("--png", help="plot the tip paths to this PNG file (needs matplotlib)")
    return ap


if __name__ == "__main__":
    args = _parser().parse_args()
    res = main(args.t_end, args.elements, args.dt)
    print(f"{'element':<10} {'energy drift':>12} {'max stretch':>11} {'lowest tip y [m]':>16}")
    for name, r in res.items():
        print(f"{name:<10} {r['energy_drift']:12.2e} {r['max_stretch']:11.3f} {r['lowest_tip']:16.4f}")
    if not args.png:
        raise SystemExit(0)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SystemExit("--png needs matplotlib (pip install 'ancf-rail[plot]'); no plot written")
    fig, ax = plt.subplots(figsize=(5, 5))
    for name, r in res.items():
        ax.plot(r["tip"][:, 0], r["tip"][:, 1], label=name)
    ax.set_aspect("equal")
    ax.set_xlabel("tip x [m]")
    ax.set_ylabel("tip y [m]")
    ax.set_title(f"tip path, {args.elements} elements, dt = {args.dt:g} s")
    ax.legend()
    fig.savefig(args.png, dpi=110)
    print("wrote", args.png)
