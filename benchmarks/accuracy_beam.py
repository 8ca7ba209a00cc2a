"""Convergence of the Beam3243 element on the published beam benchmarks, with the locking
remedies on and off.

Cases (SI units): linear and large-deflection shear-deformable cantilever (Nachbagauer,
Pechstein, Irschik & Gerstmayr 2011, Multibody Syst Dyn 26:245), 3D bending and torsion
(Nachbagauer, Gruber & Gerstmayr 2013, J. Comput. Nonlinear Dyn. 8:021004, Table 4), thick
simply supported beam eigenfrequencies (same paper, Exudyn ANCFBeamEigTest.py), Chrono's 3243
textbook checks (utest_FEA_ANCFbeam_3243_Formulation.cpp). Run
``python benchmarks/accuracy_beam.py --help``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ancf  # noqa: E402
from ancf.beam import BeamMesh, BeamOptions  # noqa: E402

VARIANTS = {
    "default": BeamOptions(),
    "poisson off": BeamOptions(poisson="none"),
    "continuum shear": BeamOptions(shear="continuum"),
    "plain 2-pt shear": BeamOptions(shear_blend=None),
}


def tip(model, steps):
    res = ancf.solve_static(model, steps=steps)
    return res.mesh.r[-1] - model.mesh.r[-1], res


def cantilever(ne, F, opts, steps):
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    m = ancf.Model(BeamMesh.straight(2.0, ne), sec, beam=opts).clamp(0).point_force(-1, (0, F, 0))
    return tip(m, steps)[0]


def bending_torsion(ne, opts):
    s = ancf.Section.rectangle(0.2, 0.4, E=2.07e11, nu=0.3, rho=1.0)
    s = s.replace(J=0.5768 * (s.I_y + s.I_z), k_y=0.8331, k_z=0.7961)
    m = ancf.Model(BeamMesh.straight(2.0, ne), s, beam=opts).clamp(0).end_moment(-1, (0.5e6, 2e6, 0))
    return np.abs(tip(m, 2)[0])


def eigen_thick(ne, opts):
    s = ancf.Section.rectangle(0.4, 0.4, E=1e9, nu=0.3, rho=7850)
    s = s.replace(J=0.8436 * (s.I_y + s.I_z))
    mesh = BeamMesh.straight(2.0, ne)
    k, n = mesh.dofs_per_node, mesh.n_nodes
    m = ancf.Model(mesh, s, beam=opts).pin(0).fix([(n - 1) * k + 1, (n - 1) * k + 2])
    om = ancf.eigen(m, n=10)[0]
    return om[om > 1.0][:6]


def chrono(ne, opts):
    inch = 0.0254
    L, E, nu, rho = 20 * inch, 71.7e9, 0.33, 2810.0
    out = []
    s = ancf.Section.rectangle(0.5 * inch, 0.125 * inch, E=E, nu=nu, rho=rho)
    u = tip(ancf.Model(BeamMesh.straight(L, ne), s, beam=opts).clamp(0).point_force(-1, (10.0, 0, 0)), 1)[0]
    out.append(u[0] / (10 * L / (E * s.A)))
    u = tip(ancf.Model(BeamMesh.straight(L, ne), s, beam=opts).clamp(0).point_force(-1, (0, 10.0, 0)), 1)[0]
    out.append(u[1] / (10 * L**3 / (3 * E * s.I_z)))
    s = ancf.Section.rectangle(0.125 * inch, 0.5 * inch, E=E, nu=nu, rho=rho)
    u = tip(ancf.Model(BeamMesh.straight(L, ne), s, beam=opts).clamp(0).gravity((0, -9.80665, 0)), 1)[0]
    out.append(-u[1] / (rho * s.A * 9.80665 * L**4 / (8 * E * s.I_z)))
    a = 0.5 * inch
    s = ancf.Section.rectangle(a, a, E=E, nu=nu, rho=rho)
    res = tip(ancf.Model(BeamMesh.straight(L, ne), s, beam=opts).clamp(0).end_moment(-1, (10.0, 0, 0)), 1)[1]
    ry = res.mesh.r_y[-1]
    out.append(np.arctan2(ry[2], ry[1]) / (10 * L / (s.G * 2.25 * (a / 2) ** 4)))
    return np.array(out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, nargs="+", default=[2, 4, 8, 16, 32, 64],
                   help="element counts (default 2 4 8 16 32 64)")
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS),
                   help="formulation variants (default: all)")
    a = p.parse_args(argv)
    sec = ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)
    timo = 62500 * 8 / (3 * sec.E * sec.I_z) + 62500 * 2 / (sec.k_y * sec.G * sec.A)
    results = {}
    for name in a.variants:
        o = VARIANTS[name]
        print(f"\n=== {name}: {o}")
        rows = []
        for ne in a.elements:
            lin = cantilever(ne, 62500.0, o, 1)[1]
            try:
                big = cantilever(ne, 62.5e6, o, 10)[:2]
            except ancf.ConvergenceError:
                big = np.array([np.nan, np.nan])
            bt = bending_torsion(ne, o)
            om = eigen_thick(ne, o)
            ch = chrono(max(ne, 1), o)
            rows.append((ne, lin, big, bt, om, ch))
            print(f"ne {ne:4d} | linear uy/Timoshenko-1 {lin / timo - 1:+.3e} | large (ux, uy) "
                  f"({-big[0]:.6f}, {big[1]:.6f}) [paper 0.15097103, 0.71056837] | 3D |u| "
                  f"({bt[0]:.4e}, {bt[1]:.4e}, {bt[2]:.5e}) [1.0943e-4, 1.8625e-4, 1.8117e-2]")
            print(f"          eigen {np.round(om, 3)} [95.636 x2, 280.322, 319.347, 332.254 x2] | "
                  f"Chrono ratios axial/tip/gravity/torsion {np.round(ch, 4)}")
        results[name] = rows
    return results


if __name__ == "__main__":
    main()
