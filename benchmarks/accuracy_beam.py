"""Convergence of the Beam3243 element on the published beam benchmarks, for both formulations
and with the locking remedies on and off.

Cases (SI units): linear and large-deflection shear-deformable cantilever (Nachbagauer,
Pechstein, Irschik & Gerstmayr 2011, Multibody Syst Dyn 26:245; reference: Timoshenko's formula
and the Simo-Reissner solution of the same section resultants, computed here by shooting), two
further large-deflection loads on another section against the same shooting solver (an oblique
tip force, a heavy distributed load), the end-moment circle, 3D bending and torsion
(Nachbagauer, Gruber & Gerstmayr 2013, J. Comput. Nonlinear Dyn. 8:021004, Table 4), thick
simply supported beam eigenfrequencies (same paper, Exudyn ANCFBeamEigTest.py), Chrono's 3243
textbook checks (utest_FEA_ANCFbeam_3243_Formulation.cpp) and the Princeton beam at 45 deg
(ANSYS values of Obrezkov et al. 2022, Nonlinear Dyn 109). For each case and variant: the
value per element count, the error against the reference and the convergence order
``-polyfit(log n, log err, 1)`` (against the exact reference where there is one, else against
the finest mesh). Run ``python benchmarks/accuracy_beam.py --help``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ancf
from ancf.beam import BeamMesh, BeamOptions

VARIANTS = {
    "structural": BeamOptions(),
    "structural plain strains": BeamOptions(structural_strains="plain"),
    "structural k = 1": BeamOptions(shear="continuum"),
    "continuum": BeamOptions(formulation="continuum"),
    "continuum poisson off": BeamOptions(formulation="continuum", poisson="none"),
    "continuum shear off": BeamOptions(formulation="continuum", shear="continuum"),
    "continuum plain 2-pt shear": BeamOptions(formulation="continuum", shear_blend=None),
}
CLAMP = {"section": "free", "all": "fixed"}


def reissner_tip(L, EA, GAk, EI, F, q=(0.0, 0.0), M=0.0):
    """Tip position (x, y) of the planar Simo-Reissner cantilever (``N = EA eps``,
    ``Q = GAk gamma``, ``M = EI kappa``; Reissner 1972, ZAMP 23:795) clamped at the origin along
    x, under a dead tip force ``F``, a dead load ``q`` per length and a tip moment ``M``:
    shooting on the root moment of ``theta' = m / EI``, ``m' = -(r' x n)``,
    ``r' = (1 + eps) t + gamma d``, ``n(s) = F + q (L - s)``, ``m(L) = M``."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import newton

    F, q = np.asarray(F, float), np.asarray(q, float)

    def rhs(s, y):
        th, m = y[0], y[1]
        n = F + q * (L - s)
        t, d = np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])
        rp = (1 + n @ t / EA) * t + (n @ d / GAk) * d
        return [m / EI, -(rp[0] * n[1] - rp[1] * n[0]), rp[0], rp[1]]

    def end(m0):
        return solve_ivp(rhs, (0, L), [0.0, m0, 0.0, 0.0], rtol=1e-12, atol=1e-14 * L).y[:, -1]

    m_lin = F[1] * L + q[1] * L**2 / 2 + M
    scale = abs(F[1] * L) + abs(q[1] * L**2) + abs(M)
    m0 = newton(lambda m: end(m)[1] - M, m_lin, x1=1.01 * m_lin + 1e-3 * scale, tol=1e-12 * scale)
    return end(m0)[2:]


def tip(model, steps):
    res = ancf.solve_static(model, steps=steps)
    return res.mesh.r[-1] - model.mesh.r[-1], res


def _nachbagauer_section():
    return ancf.Section.rectangle(0.5, 0.1, E=2.07e11, nu=0.3, rho=7800)


def _other_section():
    return ancf.Section.rectangle(0.06, 0.15, E=2.1e11, nu=0.29, rho=7800).replace(k_y=0.75)


def cantilever(ne, F, opts, steps, clamp):
    sec = _nachbagauer_section()
    m = ancf.Model(BeamMesh.straight(2.0, ne), sec, beam=opts).clamp(0, section=clamp).point_force(-1, (0, F, 0))
    return tip(m, steps)[0]


def other_loads(ne, opts, clamp):
    """Tip positions (x, y) under the oblique tip force and the distributed load."""
    L, sec = 1.5, _other_section()
    EI = sec.E * sec.I_z
    out = []
    F = 2.5 * EI / L**2 * np.array([-np.sin(0.5), np.cos(0.5), 0.0])
    m = ancf.Model(BeamMesh.straight(L, ne), sec, beam=opts).clamp(0, section=clamp).point_force(-1, F)
    out.append(ancf.solve_static(m, steps=10).mesh.r[-1, :2])
    m = ancf.Model(BeamMesh.straight(L, ne), sec, beam=opts).clamp(0, section=clamp)
    m.gravity((0.0, -4.0 * EI / L**3 / (sec.rho * sec.A), 0.0))
    out.append(ancf.solve_static(m, steps=10).mesh.r[-1, :2])
    return out


def other_references():
    L, sec = 1.5, _other_section()
    EI, GAk = sec.E * sec.I_z, sec.k_y * sec.G * sec.A
    F = 2.5 * EI / L**2 * np.array([-np.sin(0.5), np.cos(0.5)])
    return [reissner_tip(L, sec.EA, GAk, EI, F), reissner_tip(L, sec.EA, GAk, EI, (0, 0), (0.0, -4.0 * EI / L**3))]


def circle(ne, opts, clamp):
    sec = _nachbagauer_section()
    M = 0.25 * np.pi * sec.E * sec.I_z
    m = ancf.Model(BeamMesh.straight(2.0, ne), sec, beam=opts).clamp(0, section=clamp).end_moment(-1, (0, 0, M))
    return ancf.solve_static(m, steps=5).mesh.r[-1, :2]


def bending_torsion(ne, opts, clamp):
    s = ancf.Section.rectangle(0.2, 0.4, E=2.07e11, nu=0.3, rho=1.0)
    s = s.replace(J=0.5768 * (s.I_y + s.I_z), k_y=0.8331, k_z=0.7961)
    m = ancf.Model(BeamMesh.straight(2.0, ne), s, beam=opts).clamp(0, section=clamp).end_moment(-1, (0.5e6, 2e6, 0))
    return np.abs(tip(m, 2)[0])


def eigen_thick(ne, opts):
    s = ancf.Section.rectangle(0.4, 0.4, E=1e9, nu=0.3, rho=7850)
    s = s.replace(J=0.8436 * (s.I_y + s.I_z))
    mesh = BeamMesh.straight(2.0, ne)
    k, n = mesh.dofs_per_node, mesh.n_nodes
    m = ancf.Model(mesh, s, beam=opts).pin(0).fix([(n - 1) * k + 1, (n - 1) * k + 2])
    om = ancf.eigen(m, n=10)[0]
    return om[om > 1.0][:6]


def chrono(ne, opts, clamp):
    inch = 0.0254
    L, E, nu, rho = 20 * inch, 71.7e9, 0.33, 2810.0
    out = []

    def model(s):
        return ancf.Model(BeamMesh.straight(L, ne), s, beam=opts).clamp(0, section=clamp)

    s = ancf.Section.rectangle(0.5 * inch, 0.125 * inch, E=E, nu=nu, rho=rho)
    u = tip(model(s).point_force(-1, (10.0, 0, 0)), 1)[0]
    out.append(u[0] / (10 * L / (E * s.A)))
    u = tip(model(s).point_force(-1, (0, 10.0, 0)), 1)[0]
    out.append(u[1] / (10 * L**3 / (3 * E * s.I_z)))
    s = ancf.Section.rectangle(0.125 * inch, 0.5 * inch, E=E, nu=nu, rho=rho)
    u = tip(model(s).gravity((0, -9.80665, 0)), 1)[0]
    out.append(-u[1] / (rho * s.A * 9.80665 * L**4 / (8 * E * s.I_z)))
    a = 0.5 * inch
    s = ancf.Section.rectangle(a, a, E=E, nu=nu, rho=rho)
    res = tip(model(s).end_moment(-1, (10.0, 0, 0)), 1)[1]
    ry = res.mesh.r_y[-1]
    out.append(np.arctan2(ry[2], ry[1]) / (10 * L / (s.G * 2.25 * (a / 2) ** 4)))
    return np.array(out)


def princeton45(ne, opts, clamp):
    """Tip (|u_y|, u_z) of the Princeton beam, F = 8.896 N at 45 deg."""
    s = ancf.Section.rectangle(12.3777e-3, 3.2024e-3, E=71.7e9, nu=0.31, rho=2700)
    s = s.replace(J=0.198 * (s.I_y + s.I_z), k_y=1.0, k_z=1.0)
    b = np.radians(45.0)
    m = ancf.Model(BeamMesh.straight(0.508, ne), s, beam=opts).clamp(0, section=clamp)
    u = tip(m.point_force(-1, 8.896 * np.array([0.0, -np.cos(b), np.sin(b)])), 10)[0]
    return np.array([abs(u[1]), u[2]])


def safe(f, *args, size=2):
    """``f(*args)``, or NaNs when the static solver does not converge (reported, not hidden)."""
    try:
        return f(*args)
    except ancf.ConvergenceError:
        return np.full(size, np.nan)


def order(ns, err):
    ns, err = np.asarray(ns, float), np.asarray(err, float)
    ok = np.isfinite(err) & (err > 0)
    if ok.sum() < 3:
        return float("nan")
    return float(-np.polyfit(np.log(ns[ok]), np.log(err[ok]), 1)[0])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, nargs="+", default=[2, 4, 8, 16, 32, 64],
                   help="element counts, increasing (default 2 4 8 16 32 64)")
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS),
                   help="formulation variants (default: all)")
    p.add_argument("--clamp", choices=list(CLAMP), default="section",
                   help="clamp of node 0: section = r and the section rotation fixed, the slope "
                        "free (beam theory, Model.clamp(0, section='free')); all = every gradient "
                        "fixed (Model.clamp(0)) (default section)")
    a = p.parse_args(argv)
    clamp = CLAMP[a.clamp]
    ns = a.elements
    sec = _nachbagauer_section()
    EI, GAk = sec.E * sec.I_z, sec.k_y * sec.G * sec.A
    timo = 62500 * 8 / (3 * EI) + 62500 * 2 / GAk
    big = reissner_tip(2.0, sec.EA, GAk, EI, (0.0, 62.5e6))
    big = np.array([2.0 - big[0], big[1]])
    refs = other_references()
    kc = 0.25 * np.pi  # M = pi E I / 4 on L = 2: a quarter circle
    circ = np.array([np.sin(2 * kc) / kc, (1 - np.cos(2 * kc)) / kc])
    print(f"references: Timoshenko {timo:.7e}; Simo-Reissner large deflection (ux, uy) {big} "
          f"[paper 0.15097103, 0.71056837]; oblique {refs[0]}; distributed {refs[1]}; circle {circ}")
    results = {}
    for name in a.variants:
        o = VARIANTS[name]
        print(f"\n=== {name} (clamp {a.clamp}): {o}")
        rows = []
        for ne in ns:
            lin = cantilever(ne, 62500.0, o, 1, clamp)[1]
            u = safe(cantilever, ne, 62.5e6, o, 10, clamp, size=3)
            lg = np.array([-u[0], u[1]])
            ob, di = safe(other_loads, ne, o, clamp, size=(2, 2))
            row = {"ne": ne, "linear": lin, "large": lg, "oblique": ob, "distributed": di, "circle": safe(circle, ne, o, clamp),
                       "bt": safe(bending_torsion, ne, o, clamp, size=3), "eigen": eigen_thick(ne, o),
                       "chrono": safe(chrono, ne, o, clamp, size=4), "princeton": safe(princeton45, ne, o, clamp)}
            rows.append(row)
            print(f"ne {ne:4d} | linear uy/Timoshenko-1 {lin / timo - 1:+.3e} | large (ux, uy) ({lg[0]:.7f}, "
                  f"{lg[1]:.7f}) err {np.linalg.norm(lg - big):.2e} | oblique err {np.linalg.norm(ob - refs[0]):.2e}"
                  f" | distributed err {np.linalg.norm(di - refs[1]):.2e} | circle err "
                  f"{np.linalg.norm(row['circle'] - circ):.2e}")
            bt = row["bt"]
            print(f"          3D |u| ({bt[0]:.5e}, {bt[1]:.5e}, {bt[2]:.6e}) [SMF 1.0943e-4, 1.8625e-4, 1.8117e-2]"
                  f" | Princeton 45 deg / ANSYS {np.round(row['princeton'] / [8.837226e-3, 0.1089879], 4)}")
            print(f"          eigen {np.round(row['eigen'], 3)} [95.636 x2, 280.322, 319.347, 332.254 x2] | "
                  f"Chrono ratios axial/tip/gravity/torsion {np.round(row['chrono'], 5)}")
        exact = {"linear": lambda r: abs(r["linear"] - timo), "large": lambda r: np.linalg.norm(r["large"] - big),
                 "oblique": lambda r: np.linalg.norm(r["oblique"] - refs[0]),
                 "distributed": lambda r: np.linalg.norm(r["distributed"] - refs[1]),
                 "circle": lambda r: np.linalg.norm(r["circle"] - circ)}
        orders = {k: order(ns, [f(r) for r in rows]) for k, f in exact.items()}
        for k in ("bt", "eigen", "princeton", "large"):  # against the finest mesh
            fin = rows[-1][k]
            orders[k + " (vs finest)"] = order(ns[:-1], [np.linalg.norm(r[k] - fin) for r in rows[:-1]])
        print("orders: " + ", ".join(f"{k} {v:.2f}" for k, v in orders.items()))
        results[name] = {"rows": rows, "orders": orders}
    return results


if __name__ == "__main__":
    main()
