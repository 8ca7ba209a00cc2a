"""Large-deflection shear-deformable cantilever: ancf Beam3243 against Exudyn's ObjectANCFBeam.

Case (Nachbagauer, Pechstein, Irschik & Gerstmayr 2011; Exudyn TestModels/ANCFBeamTest.py case
1): L = 2 m, section 0.5 m (load direction) x 0.1 m, E = 2.07e11 Pa, nu = 0.3, Cowper shear
factors, tip force 62.5e6 N, static. Each code's error is taken against its own converged
solution (``--ref-elements``), since the two solve different continuum models (St.
Venant-Kirchhoff continuum versus Exudyn's structural-mechanics strains); the paper's
1024-element value (0.15097103, 0.71056837) is printed for both. Run:
``python benchmarks/bench_exudyn_beam.py --help``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ancf  # noqa: E402
from ancf.beam import BeamMesh, BeamOptions  # noqa: E402

L, H, W, E, NU, F = 2.0, 0.5, 0.1, 2.07e11, 0.3, 62.5e6
PAPER = np.array([0.15097103, 0.71056837])


def ours(n, steps, formulation="structural", clamp="section"):
    """Beam3243; ((ux, uy) shortening positive, seconds of set-up plus solve, coordinates).

    ``clamp="section"``: ``r``, ``r_y``, ``r_z`` of node 0 fixed, ``r_x`` free (the clamp of
    beam theory: the section is fixed, the centreline may shear at the wall, as Exudyn's
    clamp of its r, r_y, r_z); ``"all"``: every gradient fixed (``Model.clamp(0)``)."""
    sec = ancf.Section.rectangle(H, W, E=E, nu=NU, rho=7800)
    t0 = time.perf_counter()
    m = ancf.Model(BeamMesh.straight(L, n), sec, beam=BeamOptions(formulation=formulation))
    m = m.fix([0, 1, 2, 6, 7, 8, 9, 10, 11]) if clamp == "section" else m.clamp(0)
    m = m.point_force(-1, (0, F, 0))
    res = ancf.solve_static(m, steps=steps)
    t = time.perf_counter() - t0
    u = res.mesh.r[-1] - m.mesh.r[-1]
    return np.array([-u[0], u[1]]), t, m.mesh.n_dofs


def exudyn_beam(n, steps):
    """Exudyn ObjectANCFBeam (NodePointSlope23: r, r_y, r_z), all 9 coordinates of node 0
    fixed, tip force on the last node; section stiffness diag(EA, GA ks, GA ks, GJ, EI_y,
    EI_z) with J = I_y + I_z (Exudyn TestModels/ANCFBeamTest.py)."""
    import exudyn as exu
    from exudyn.itemInterface import (CoordinateConstraint, Force, MarkerNodeCoordinate,
                                      MarkerNodePosition, NodePointGround, NodePointSlope23,
                                      ObjectANCFBeam)

    A, Iz, Iy = H * W, W * H**3 / 12, H * W**3 / 12
    G = E / (2 * (1 + NU))
    ks = 10 * (1 + NU) / (12 + 11 * NU)
    J = Iy + Iz
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    sec = exu.BeamSection()
    sec.stiffnessMatrix = np.diag([E * A, G * A * ks, G * A * ks, G * J, E * Iy, E * Iz])
    sec.inertia = np.diag([7800 * J, 7800 * Iy, 7800 * Iz])
    sec.massPerLength = 7800 * A
    t0 = time.perf_counter()
    le = L / n
    nodes = [mbs.AddNode(NodePointSlope23(referenceCoordinates=[i * le, 0, 0, 0, 1, 0, 0, 0, 1]))
             for i in range(n + 1)]
    for i in range(n):
        mbs.AddObject(ObjectANCFBeam(nodeNumbers=[nodes[i], nodes[i + 1]], length=le,
                                     sectionData=sec, crossSectionPenaltyFactor=[1, 1, 1]))
    ground = mbs.AddNode(NodePointGround())
    m_ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for c in range(9):
        mc = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[m_ground, mc]))
    mt = mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[-1]))
    mbs.AddLoad(Force(markerNumber=mt, loadVector=[0, F, 0]))
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.show.statistics = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.staticSolver.numberOfLoadSteps = steps
    s.staticSolver.verboseMode = 0
    s.staticSolver.newton.relativeTolerance = 1e-10
    s.staticSolver.newton.absoluteTolerance = 1e-10 * F
    mbs.SolveStatic(s)
    t = time.perf_counter() - t0
    u = np.asarray(mbs.GetNodeOutput(nodes[-1], exu.OutputVariableType.Displacement))
    return np.array([-u[0], u[1]]), t, len(mbs.systemData.GetODE2Coordinates())


def reissner_tip(steps=None):
    """Tip (ux shortening, uy) of the planar geometrically exact (Simo-Reissner) cantilever with
    the same section resultants (``N = EA eps``, ``Q = k G A gamma``, ``M = E I kappa``) under
    the dead tip load: shooting on ``theta'(0)`` with ``EI theta'' = -F [(1 + eps) cos theta -
    gamma sin theta]``, ``eps = F sin(theta) / EA``, ``gamma = F cos(theta) / (k G A)``,
    ``theta'(L) = 0`` (Reissner 1972, ZAMP 23:795; Simo 1985)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    A, I = H * W, W * H**3 / 12
    G = E / (2 * (1 + NU))
    ks = 10 * (1 + NU) / (12 + 11 * NU)

    def rhs(x, y):
        th, m = y[0], y[1]
        eps, gam = F * np.sin(th) / (E * A), F * np.cos(th) / (ks * G * A)
        rx = (1 + eps) * np.cos(th) - gam * np.sin(th)
        ry = (1 + eps) * np.sin(th) + gam * np.cos(th)
        return [m / (E * I), -F * rx, rx, ry]

    def end(m0):
        return solve_ivp(rhs, (0, L), [0, m0, 0, 0], rtol=1e-12, atol=1e-14).y[:, -1]

    m0 = brentq(lambda m: end(m)[1], 0.0, 2 * F * L, xtol=1e-6)
    y = end(m0)
    return np.array([L - y[2], y[3]])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, nargs="+", default=[8, 32, 128],
                   help="element counts to compare (default 8 32 128)")
    p.add_argument("--ref-elements", type=int, default=256,
                   help="element count of the continuum formulation's own converged solution (default 256)")
    p.add_argument("--steps", type=int, default=10, help="load steps, both codes (default 10)")
    p.add_argument("--formulation", choices=["structural", "continuum"], default="structural",
                   help="ancf beam formulation (default structural)")
    p.add_argument("--clamp", choices=["section", "all"], default="section",
                   help="ancf clamp: section = r, r_y, r_z fixed (beam theory, as Exudyn's); "
                        "all = every gradient fixed, Model.clamp(0) (default section)")
    a = p.parse_args(argv)
    try:
        import exudyn  # noqa: F401
    except ImportError:
        print("exudyn is not installed: pip install exudyn to run this benchmark")
        return {}

    def run(n):
        return ours(n, a.steps, a.formulation, a.clamp)

    run(2)  # numba compilation outside the timing
    exact = reissner_tip()
    ref_o = exact if a.formulation == "structural" else run(a.ref_elements)[0]
    print(f"Simo-Reissner solution (ux, uy) {exact}, paper (1024 el) {PAPER}; "
          f"ancf ({a.formulation}, clamp {a.clamp}) error against {ref_o}, Exudyn against the Reissner solution")
    out = {}
    print(f"{'ne':>5} {'coords a/x':>11} {'err ancf':>10} {'err exu':>10} {'err ancf@=coords':>22} "
          f"{'t ancf [s]':>10} {'t exu [s]':>10} {'ratio':>6} {'ratio@=coords':>13}")
    for n in a.elements:
        uo, to, no = run(n)
        ux, tx, nx = exudyn_beam(n, a.steps)
        n_eq = max(1, round((nx / 12) - 1))  # ancf elements with about Exudyn's coordinates
        ue, te, _ = run(n_eq)
        eo = float(np.linalg.norm(uo - ref_o))
        ex = float(np.linalg.norm(ux - exact))
        ee = float(np.linalg.norm(ue - ref_o))
        print(f"{n:5d} {no:5d}/{nx:5d} {eo:10.3e} {ex:10.3e} {ee:10.3e} ({n_eq:4d} el) "
              f"{to:10.4f} {tx:10.4f} {to / tx:6.2f} {te / tx:13.2f}")
        out[n] = dict(err_ancf=eo, err_exudyn=ex, err_ancf_equal_coords=ee, t_ancf=to, t_exudyn=tx,
                      t_ancf_equal_coords=te)
    return out


if __name__ == "__main__":
    main()
