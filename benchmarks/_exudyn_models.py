"""Exudyn models of the ancf-rail benchmark problems (3D ``ObjectANCFCable``).

Exudyn is optional (extra ``bench``); :func:`load_exudyn` returns ``None`` when it is missing
and every benchmark then prints a message and exits with status 0.

The models follow Exudyn's own examples (``Examples/ANCFcantileverTest.py``,
``TestModels/MiniExamples/ObjectANCFCable.py``): a straight line of ``ObjectANCFCable``
elements on ``NodePointSlope1`` nodes (coordinates ``[r, r_x]``), built with
``exudyn.beams.GenerateStraightLineANCFCable``. The clamp is the coordinate constraint
``[1, 1, 1, 0, 1, 1]`` (position and the two transverse slope components; the slope's length
stays free), the pin ``[1, 1, 1, 0, 0, 0]``.

Exudyn's Newton test: a step converges when ``|R| <= relativeTolerance * |R_0|`` or
``|R| <= absoluteTolerance`` (``|.|`` the 2-norm of the residual, ``R_0`` the residual at the
start of the step). :func:`solve_static` sets ``absoluteTolerance = tol * |F|`` and
``relativeTolerance = tol``, so a tolerance ``tol`` means the same relative force residual in
both codes (see ``benchmarks/README.md``).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np


#: The clock of every timing here (``time.perf_counter``, wall time); the benchmarks' ``--clock
#: cpu`` sets ``time.process_time`` (this process's CPU time: on shared, loaded cores it is
#: not inflated by the other processes; Exudyn and numba run single-threaded here).
CLOCK = time.perf_counter


def set_clock(name: str) -> None:
    """Select the clock: ``"wall"`` (default) or ``"cpu"``."""
    global CLOCK
    CLOCK = time.process_time if name == "cpu" else time.perf_counter


def load_exudyn():
    """Import and return the ``exudyn`` module, or ``None`` when it is not installed.

    ``exudyn.SolverError`` is what its solvers raise when Newton fails."""
    try:
        import exudyn
        import exudyn.beams
        import exudyn.itemInterface
    except ImportError:
        return None
    return exudyn


def add_fast_option(parser) -> None:
    """The ``--exudyn-fast`` switch shared by the Exudyn benchmarks."""
    parser.add_argument("--exudyn-fast", action="store_true",
                        help="use Exudyn's fast build without range checks (exudynCPPfast)")


def add_clock_option(parser) -> None:
    """The ``--clock`` choice (see :data:`CLOCK`)."""
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="wall time or this process's CPU time (steadier on loaded "
                             "cores; default wall)")


def start(fast: bool):
    """Select Exudyn's build and import it; ``(exudyn, variant)``, or ``(None, None)`` after
    printing how to install it (the benchmarks then exit with status 0)."""
    if fast:
        sys.exudynFast = True  # read by exudyn/__init__.py at import
    exudyn = load_exudyn()
    if exudyn is None:
        print("exudyn is not installed: pip install 'ancf-rail[bench]' to run this benchmark")
        return None, None
    return exudyn, ("fast build, no range checks" if fast else "standard build")


@dataclass
class ExudynCable:
    """An assembled Exudyn cable model.

    Attributes
    ----------
    SC, mbs : Exudyn SystemContainer and MainSystem.
    nodes : list of int
        Cable node numbers, from the first to the last.
    load : int or None
        Load number of the tip force (``None`` without one).
    n_dofs : int
        Number of ODE2 coordinates.
    """

    SC: object
    mbs: object
    nodes: list
    load: int | None
    n_dofs: int

    def tip_displacement(self):
        """Displacement ``(3,)`` of the last node."""
        exu = load_exudyn()
        return np.asarray(self.mbs.GetNodeOutput(self.nodes[-1],
                                                 exu.OutputVariableType.Displacement))

    def node_positions(self):
        """Current positions ``(n_nodes, 3)`` of all cable nodes."""
        exu = load_exudyn()
        return np.array([self.mbs.GetNodeOutput(n, exu.OutputVariableType.Position)
                         for n in self.nodes])


def build_cable(n_elements, length, EA, EI, rhoA, *, tip_force=None, gravity=(0.0, 0.0, 0.0),
                constraints0=(1, 1, 1, 0, 1, 1), constraints1=None, reduced_integration=0):
    """Straight cable along ``+x`` from the origin, Exudyn ``ObjectANCFCable``.

    Parameters
    ----------
    n_elements : int
    length, EA, EI, rhoA : float
        L [m], axial stiffness [N], bending stiffness [N m^2], mass per length [kg/m].
    tip_force : (3,) float or None
        Dead force on the last node [N].
    gravity : (3,) float
        Acceleration of the mass-proportional load [m/s^2].
    constraints0 : 6 flags
        Coordinate constraints of the first node ``[x, y, z, r'_x, r'_y, r'_z]``:
        ``(1, 1, 1, 0, 1, 1)`` clamp, ``(1, 1, 1, 0, 0, 0)`` pin.
    constraints1 : 6 flags or None
        The same for the last node (None: free).
    reduced_integration : {0, 1, 2}
        Exudyn's ``useReducedOrderIntegration`` (0: 5 Gauss points for the axial strain and 3
        for curvature; 1: 4 and 2; 2: 3 Lobatto and 2 Gauss, its locking-free option).

    Returns
    -------
    ExudynCable
    """
    exu = load_exudyn()
    if exu is None:
        raise ImportError("exudyn is not installed (pip install 'ancf-rail[bench]')")
    from exudyn.beams import GenerateStraightLineANCFCable
    from exudyn.itemInterface import Force, MarkerNodePosition, ObjectANCFCable

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    template = ObjectANCFCable(physicsMassPerLength=rhoA, physicsBendingStiffness=EI,
                               physicsAxialStiffness=EA,
                               useReducedOrderIntegration=int(reduced_integration))
    nodes, _, _, _, _ = GenerateStraightLineANCFCable(
        mbs, positionOfNode0=[0.0, 0.0, 0.0], positionOfNode1=[float(length), 0.0, 0.0],
        numberOfElements=int(n_elements), cableTemplate=template,
        massProportionalLoad=list(map(float, gravity)),
        fixedConstraintsNode0=list(constraints0),
        fixedConstraintsNode1=None if constraints1 is None else list(constraints1))
    load = None
    if tip_force is not None:
        marker = mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[-1]))
        load = mbs.AddLoad(Force(markerNumber=marker, loadVector=list(map(float, tip_force))))
    mbs.Assemble()
    n_dofs = len(mbs.systemData.GetODE2Coordinates())
    return ExudynCable(SC=SC, mbs=mbs, nodes=list(nodes), load=load, n_dofs=n_dofs)


def _settings(sparse=True):
    exu = load_exudyn()
    s = exu.SimulationSettings()
    s.solutionSettings.writeSolutionToFile = False
    s.solutionSettings.sensorsWritePeriod = 1e10
    s.displayStatistics = False
    s.displayComputationTime = False
    s.linearSolver.solverType = (exu.LinearSolverType.EigenSparse if sparse
                                 else exu.LinearSolverType.EXUdense)
    return s


def solve_static(model, steps, tol, force_scale, max_iterations=25, sparse=True,
                 modified_newton=False):
    """Static solve with ``steps`` equal load steps (linear load factor), full Newton
    (Exudyn's default for statics) unless ``modified_newton``.

    Parameters
    ----------
    model : ExudynCable
    steps : int
        Number of load steps.
    tol : float
        Relative residual tolerance; Exudyn gets ``relativeTolerance = tol`` and
        ``absoluteTolerance = tol * force_scale``.
    force_scale : float
        Norm of the applied load vector [N].
    sparse : bool
        EigenSparse (default) or Exudyn's dense LU.

    Returns
    -------
    seconds : float
        Wall time of ``SolveStatic``.
    converged : bool
    iterations : int
        Newton iterations of all load steps (Exudyn's ``newtonStepsCount``).
    """
    s = _settings(sparse)
    st = s.staticSolver
    st.verboseMode = 0
    st.numberOfLoadSteps = int(steps)
    st.loadStepGeometric = False
    st.adaptiveStep = True
    st.newton.useModifiedNewton = bool(modified_newton)
    st.newton.relativeTolerance = float(tol)
    st.newton.absoluteTolerance = float(tol * force_scale)
    st.newton.maxIterations = int(max_iterations)
    t0 = CLOCK()
    ok = model.mbs.SolveStatic(s)
    seconds = CLOCK() - t0
    return seconds, bool(ok), _iterations(model, "staticSolver")[0]


def _iterations(model, key):
    """(Newton iterations, Jacobian evaluations) of the last solve, -1 if unknown."""
    solver = model.mbs.sys.get(key) if hasattr(model.mbs, "sys") else None
    try:
        return int(solver.it.newtonStepsCount), int(solver.it.newtonJacobiCount)
    except AttributeError:
        return -1, -1


def solve_dynamic(model, t_end, dt, force_scale, spectral_radius=0.9, tol=1e-6,
                  modified_newton=True, sparse=True):
    """Generalised-alpha run with a fixed step.

    Returns ``(seconds, converged, newton_iterations, jacobian_evaluations)``.

    Exudyn's implicit integrator (``GeneralizedAlpha``), ``spectralRadius`` as given,
    ``adaptiveStep`` off so the step stays ``dt``; Newton tolerances ``relativeTolerance =
    tol`` and ``absoluteTolerance = tol * force_scale``; modified Newton (Exudyn's default for
    time integration) unless ``modified_newton=False``. Exudyn cannot reach ``tol = 1e-8`` on
    the pendulum from 32 elements (its Newton stalls), ``1e-6`` works at every size.
    """
    exu = load_exudyn()
    s = _settings(sparse)
    ti = s.timeIntegration
    ti.verboseMode = 0
    ti.endTime = float(t_end)
    ti.numberOfSteps = round(t_end / dt)
    ti.adaptiveStep = False
    ti.solverType = exu.DynamicSolverType.GeneralizedAlpha
    ti.generalizedAlpha.spectralRadius = float(spectral_radius)
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.useModifiedNewton = bool(modified_newton)
    ti.newton.relativeTolerance = float(tol)
    ti.newton.absoluteTolerance = float(tol * force_scale)
    t0 = CLOCK()
    ok = model.mbs.SolveDynamic(s)
    seconds = CLOCK() - t0
    return (seconds, bool(ok)) + _iterations(model, "dynamicSolver")

