"""Large-deflection shear-deformable cantilevers: ancf Beam3243 against Exudyn's ObjectANCFBeam.

Cases (static, dead tip force, clamped at node 0):

- ``tip`` (Nachbagauer, Pechstein, Irschik & Gerstmayr 2011; Exudyn TestModels/ANCFBeamTest.py
  case 1): L = 2 m, section 0.5 m (load direction y) x 0.1 m, E = 2.07e11 Pa, nu = 0.3, Cowper
  shear factors, tip force 62.5e6 N along y; paper (1024 el) (0.15097103, 0.71056837);
- ``oblique``: L = 1.5 m, 0.06 m (y) x 0.15 m, E = 2.1e11, nu = 0.29, k_y = 0.75, a tip force
  2.5 E I_z / L^2 at 0.5 rad from y towards -x (a compressive axial part);
- ``slender``: L = 1 m, 1 mm square steel section (L/h = 1000), tip force 3 E I / L^2 (the
  elastica regime, where membrane and shear locking show);
- ``princeton``: the Princeton beam (Dowell & Traybar), L = 0.508, 12.3777 mm (y) x 3.2024 mm,
  Al, k = 1, J = 0.198 (I_y + I_z), F = 8.896 N at 45 deg out of the stiff plane (3D:
  bending about both axes and twist).

Reference: the planar cases against the Simo-Reissner solution of the same section resultants
(shooting, Reissner 1972, ZAMP 23:795), which both codes' structural strains converge to; the
3D case each code against its own ``--ref-elements`` solution (the difference of the two
converged values is printed). The continuum formulation (St. Venant-Kirchhoff) converges to
another model and is measured against its own converged solution. Error: Euclidean norm of the
tip displacement error. Run: ``python benchmarks/bench_exudyn_beam.py --help``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ancf
from ancf.beam import BeamMesh, BeamOptions

PAPER = np.array([0.15097103, 0.71056837])


def case_data(name):
    """Length, section (width along y, height along z), E, nu, shear factor k, torsion
    constant J (None: Saint-Venant's of the rectangle) and tip force (3,) of a case."""
    if name == "tip":
        return {"L": 2.0, "b": 0.5, "h": 0.1, "E": 2.07e11, "nu": 0.3, "k": None, "J": None, "F": np.array([0.0, 62.5e6, 0.0])}
    if name == "slender":
        h, E = 1e-3, 2e11
        return {"L": 1.0, "b": h, "h": h, "E": E, "nu": 0.3, "k": None, "J": None, "F": np.array([0.0, 3 * E * h**4 / 12, 0.0])}
    if name == "oblique":
        b, h, E = 0.06, 0.15, 2.1e11
        f = 2.5 * E * h * b**3 / 12 / 1.5**2
        return {"L": 1.5, "b": b, "h": h, "E": E, "nu": 0.29, "k": 0.75, "J": None, "F": f * np.array([-np.sin(0.5), np.cos(0.5), 0.0])}
    b, h = 12.3777e-3, 3.2024e-3
    beta = np.radians(45.0)
    return {"L": 0.508, "b": b, "h": h, "E": 71.7e9, "nu": 0.31, "k": 1.0, "J": 0.198 * (b * h**3 + h * b**3) / 12,
                "F": 8.896 * np.array([0.0, -np.cos(beta), np.sin(beta)])}


def section(c):
    sec = ancf.Section.rectangle(c["b"], c["h"], E=c["E"], nu=c["nu"], rho=7800)
    kw = {}
    if c["k"] is not None:
        kw.update(k_y=c["k"], k_z=c["k"])
    if c["J"] is not None:
        kw.update(J=c["J"])
    return sec.replace(**kw) if kw else sec


def ours(c, n, steps, formulation="structural", clamp="section"):
    """Beam3243: (tip displacement (3,), seconds of set-up plus solve, coordinates).

    ``clamp="section"``: ``r``, ``r_y``, ``r_z`` of node 0 fixed, ``r_x`` free (the clamp of
    beam theory: the section is fixed, the centreline may shear at the wall, as Exudyn's
    clamp of its r, r_y, r_z); ``"all"``: every gradient fixed (``Model.clamp(0)``)."""
    sec = section(c)
    t0 = time.perf_counter()
    m = ancf.Model(BeamMesh.straight(c["L"], n), sec, beam=BeamOptions(formulation=formulation))
    m = m.fix([0, 1, 2, 6, 7, 8, 9, 10, 11]) if clamp == "section" else m.clamp(0)
    m = m.point_force(-1, c["F"])
    res = ancf.solve_static(m, steps=steps)
    t = time.perf_counter() - t0
    return res.mesh.r[-1] - m.mesh.r[-1], t, m.mesh.n_dofs


def exudyn_beam(c, n, steps):
    """Exudyn ObjectANCFBeam (NodePointSlope23: r, r_y, r_z), all 9 coordinates of node 0
    fixed, tip force on the last node; section stiffness diag(EA, GA k_y, GA k_z, GJ, EI_y,
    EI_z) with the same data as ours (Exudyn TestModels/ANCFBeamTest.py); (tip displacement,
    seconds, coordinates)."""
    import exudyn as exu
    from exudyn.itemInterface import (
        CoordinateConstraint,
        Force,
        MarkerNodeCoordinate,
        MarkerNodePosition,
        NodePointGround,
        NodePointSlope23,
        ObjectANCFBeam,
    )

    sec = section(c)
    E, L, F = c["E"], c["L"], c["F"]
    A, Iz, Iy, G, J = sec.A, sec.I_z, sec.I_y, sec.G, sec.J
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    bs = exu.BeamSection()
    bs.stiffnessMatrix = np.diag([E * A, G * A * sec.k_y, G * A * sec.k_z, G * J, E * Iy, E * Iz])
    bs.inertia = np.diag([7800 * (Iy + Iz), 7800 * Iy, 7800 * Iz])
    bs.massPerLength = 7800 * A
    t0 = time.perf_counter()
    le = L / n
    nodes = [mbs.AddNode(NodePointSlope23(referenceCoordinates=[i * le, 0, 0, 0, 1, 0, 0, 0, 1]))
             for i in range(n + 1)]
    for i in range(n):
        mbs.AddObject(ObjectANCFBeam(nodeNumbers=[nodes[i], nodes[i + 1]], length=le,
                                     sectionData=bs, crossSectionPenaltyFactor=[1, 1, 1]))
    ground = mbs.AddNode(NodePointGround())
    m_ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for k in range(9):
        mc = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=k))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[m_ground, mc]))
    mt = mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[-1]))
    mbs.AddLoad(Force(markerNumber=mt, loadVector=list(F)))
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.show.statistics = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.staticSolver.numberOfLoadSteps = steps
    s.staticSolver.verboseMode = 0
    s.staticSolver.newton.relativeTolerance = 1e-10
    # relative to the load, floored above the round-off of the stiffness (thin sections)
    s.staticSolver.newton.absoluteTolerance = 1e-10 * max(float(np.linalg.norm(F)), 1e-4 * E * A)
    mbs.SolveStatic(s)
    t = time.perf_counter() - t0
    u = np.asarray(mbs.GetNodeOutput(nodes[-1], exu.OutputVariableType.Displacement))
    return u, t, len(mbs.systemData.GetODE2Coordinates())


def reissner_tip(c):
    """Tip displacement (3,) of the planar Simo-Reissner cantilever with the case's section
    resultants (``N = EA eps``, ``Q = k G A gamma``, ``M = E I_z kappa``) under the dead tip
    force: shooting on the root moment of ``theta' = m / EI``, ``m' = -(r' x F)``,
    ``r' = (1 + eps) t + gamma d``, ``eps = F . t / EA``, ``gamma = F . d / (k G A)``,
    ``m(L) = 0`` (Reissner 1972; Simo 1985)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import newton

    sec = section(c)
    L, F = c["L"], c["F"][:2]
    EA, GAk, EI = sec.EA, sec.k_y * sec.G * sec.A, sec.E * sec.I_z

    def rhs(x, y):
        th = y[0]
        t, d = np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])
        rp = (1 + F @ t / EA) * t + (F @ d / GAk) * d
        return [y[1] / EI, -(rp[0] * F[1] - rp[1] * F[0]), rp[0], rp[1]]

    def end(m0):
        return solve_ivp(rhs, (0, L), [0, m0, 0, 0], rtol=1e-12, atol=1e-14 * L).y[:, -1]

    m0 = newton(lambda m: end(m)[1], F[1] * L, x1=1.01 * F[1] * L, tol=1e-12 * abs(F[1] * L))
    y = end(m0)
    return np.array([y[2] - L, y[3], 0.0])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", choices=["tip", "oblique", "slender", "princeton"], default="tip",
                   help="load case (default tip, the paper's)")
    p.add_argument("--elements", type=int, nargs="+", default=[8, 32, 128],
                   help="element counts to compare (default 8 32 128)")
    p.add_argument("--ref-elements", type=int, default=256,
                   help="element count of a code's own converged solution where there is no "
                        "Reissner solution (3D case, continuum formulation) (default 256)")
    p.add_argument("--steps", type=int, default=10, help="load steps, both codes (default 10)")
    p.add_argument("--formulation", choices=["structural", "continuum"], default="structural",
                   help="ancf beam formulation (default structural)")
    p.add_argument("--clamp", choices=["section", "all"], default="section",
                   help="ancf clamp: section = r, r_y, r_z fixed (beam theory, as Exudyn's); "
                        "all = every gradient fixed, Model.clamp(0) (default section)")
    a = p.parse_args(argv)
    try:
        import exudyn
    except ImportError:
        print("exudyn is not installed: pip install exudyn to run this benchmark")
        return {}
    c = case_data(a.case)

    def run(n):
        return ours(c, n, a.steps, a.formulation, a.clamp)

    run(2)  # numba compilation outside the timing
    planar = a.case != "princeton"
    exact = reissner_tip(c) if planar else None
    ref_o = exact if (planar and a.formulation == "structural") else run(a.ref_elements)[0]
    if planar:
        ref_x = exact
    else:
        try:
            ref_x = exudyn_beam(c, a.ref_elements, a.steps)[0]
        except exudyn.SolverError:
            print(f"Exudyn's static solver fails at {a.ref_elements} elements: its error is taken "
                  "against ancf's converged solution")
            ref_x = ref_o
    print(f"case {a.case}: reference tip displacement ancf ({a.formulation}, clamp {a.clamp}) {ref_o}, "
          f"Exudyn {ref_x}" + (f" (Simo-Reissner; paper 1024 el: ux {-PAPER[0]}, uy {PAPER[1]})"
                               if a.case == "tip" else ""))
    if not planar:
        print(f"difference of the two converged solutions: {np.linalg.norm(ref_o - ref_x):.3e}")
    out = {}
    print(f"{'ne':>5} {'coords a/x':>11} {'err ancf':>10} {'err exu':>10} {'err ancf@=coords':>22} "
          f"{'t ancf [s]':>10} {'t exu [s]':>10} {'ratio':>6} {'ratio@=coords':>13}")
    for n in a.elements:
        uo, to, no = run(n)
        try:
            ux, tx, nx = exudyn_beam(c, n, a.steps)
        except exudyn.SolverError:
            print(f"{n:5d} Exudyn's static solver fails")
            continue
        n_eq = max(1, round((nx / 12) - 1))  # ancf elements with about Exudyn's coordinates
        ue, te, _ = run(n_eq)
        eo = float(np.linalg.norm(uo - ref_o))
        ex = float(np.linalg.norm(ux - ref_x))
        ee = float(np.linalg.norm(ue - ref_o))
        print(f"{n:5d} {no:5d}/{nx:5d} {eo:10.3e} {ex:10.3e} {ee:10.3e} ({n_eq:4d} el) "
              f"{to:10.4f} {tx:10.4f} {to / tx:6.2f} {te / tx:13.2f}")
        out[n] = {"err_ancf": eo, "err_exudyn": ex, "err_ancf_equal_coords": ee, "t_ancf": to, "t_exudyn": tx,
                      "t_ancf_equal_coords": te}
    return out


if __name__ == "__main__":
    main()
