"""Static, dynamic and eigenvalue solvers for ANCF cable and beam models.

All solvers take a :class:`~ancf.Model` or its :class:`~ancf.System` and work in the free
coordinates ``d`` of the exact constraint elimination ``q = q_p + T d``. Residuals and tangents
come from the System's one fused numba kernel over its force contributions, assembled straight
into LAPACK band storage (the reduced stiffness of a chain of elements is banded) and
factorised in numba (banded LU with partial pivoting; banded Cholesky for the symmetric
definite iteration matrices of the time loop); the static Newton iterations and the whole
generalised-alpha time loop run inside numba. Eigenproblems use LAPACK's dense
symmetric solver for small models and ``scipy.sparse.linalg.eigsh`` in shift-invert mode for
large ones.

- :func:`solve_static`: Newton-Raphson with load stepping; a step that does not converge is
  halved and retried.
- :func:`solve_dynamic`: generalised-alpha method of Chung & Hulbert (1993, J. Appl. Mech.
  60:371) with spectral radius at infinity ``rho_inf``; Newton iterations per step; energy.
- :func:`eigen`: natural frequencies and modes about the reference or any configuration.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
from numpy.typing import ArrayLike, NDArray

from ancf import _kernels
from ancf._config import MECH as TOL
from ancf.errors import ConvergenceError, ParameterError
from ancf.errors import plain as _plain
from ancf.mesh import CableMesh
from ancf.system import System, as_system

__all__ = ["DynamicResult", "StaticResult", "eigen", "solve_dynamic", "solve_static"]


def _count(name: str, v, minimum: int = 1) -> int:
    """An integer parameter ``>= minimum`` (bools and non-integral values refused)."""
    if isinstance(v, (bool, np.bool_)):
        raise ParameterError(f"{name} must be an integer, got {_plain(v)!r}")
    try:
        i = int(v)
        ok = i == v
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or i < minimum:
        need = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"
        raise ParameterError(f"{name} must be {need}, got {_plain(v)!r}")
    return i


def _real(name: str, v, positive: bool = True) -> float:
    """A finite real parameter (positive unless told otherwise)."""
    if isinstance(v, (bool, np.bool_)):
        raise ParameterError(f"{name} must be a number, got {_plain(v)!r}")
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {_plain(v)!r}") from None
    if not np.isfinite(f) or (positive and f <= 0):
        raise ParameterError(f"{name} must be {'positive and ' if positive else ''}finite, got {_plain(v)!r}")
    return f


def _state(name: str, v, n: int) -> NDArray[np.float64]:
    """A full coordinate vector ``(n,)`` of finite numbers."""
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be an array of numbers of shape ({n},), got {_plain(v)!r}") from None
    if a.shape != (n,):
        raise ParameterError(f"{name} must have shape ({n},), got {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ParameterError(f"{name} must be finite: {name}[{k}] = {float(a[k])} ({int(bad.sum())} non-finite)")
    return a


@dataclass
class StaticResult:
    """Result of :func:`solve_static`.

    Attributes
    ----------
    q : (n_dofs,) float
        Nodal coordinates of the equilibrium.
    mesh : CableMesh
        The deformed mesh (``model.mesh.with_q(q)``).
    load_factors : (k,) float
        Accepted load factors, ending at 1.
    iterations : (k,) int
        Newton iterations of each accepted step.
    history : list of list of float
        Residual norms of every Newton iteration of each accepted step (absolute, reduced).
    residual : float
        Final residual norm relative to the load scale, ``|T^T (f_int - F)| / scale``: the
        quantity that ``tol`` bounds (see :func:`solve_static`). It is ``<= tol`` only when
        ``converged_by == "residual"``; otherwise it is the round-off floor reached (which can
        be far above ``tol`` for tiny loads on stiff, slender cables, e.g. 2.6e4 for a 1 mm
        steel wire of 7.3 m, 128 elements, ``P L^2 / EI = 1e-9``, whose tip deflection still
        equals ``P L^3 / 3 EI`` to 8e-14).
    strain_energy : float
    rejected : int
        Number of load steps that failed and were halved.
    converged_by : str
        How the final (full-load) step was accepted: ``"residual"`` (``residual <= tol``),
        ``"update"`` (Newton update below ``step_tol * L``) or ``"round-off floor"`` (residual
        stalled with an update below ``MECH.newton_stall * L``).
    accepted_by : list of str
        The same for every accepted load step.
    scale : float
        The load scale the relative residual is divided by.
    reference : CableMesh
        The reference configuration (the model's mesh).
    """

    q: NDArray[np.float64]
    mesh: CableMesh
    load_factors: NDArray[np.float64]
    iterations: NDArray[np.int64]
    history: list
    residual: float
    strain_energy: float
    rejected: int = 0
    converged_by: str = "residual"
    accepted_by: list = field(default_factory=list)
    scale: float = 1.0
    reference: CableMesh = field(default=None, repr=False)

    def displacement(self, node: int = -1) -> NDArray[np.float64]:
        """Displacement ``r - r_ref`` of a node (default the last), ``(3,)``."""
        n = self.mesh.n_nodes
        return self.mesh.r[node % n] - self.reference.r[node % n]


_HOW = {1: "residual", 2: "update", 3: "round-off floor"}


def _newton(system: System, d, lam, tol, step_tol, max_iter, scale):
    """Newton iterations at load factor ``lam`` (:func:`ancf._kernels._system_eval`);
    returns (ok, d, residual history, how) with ``how`` the acceptance ("residual",
    "update", "round-off floor"; None on failure)."""
    hist = np.empty(max_iter + 2)
    info = np.zeros(2, dtype=np.int64)
    dn = np.array(d, dtype=float)
    try:
        _kernels._system_eval(
            dn, float(lam), *system._args(), True, system.kl, system.ku,
            np.empty(system.q_p.size), np.empty(system.n), system.band(), system._velocities(None),
            0.0, 0.0, 0.0,
            int(max_iter), tol * scale, step_tol * system.length,
            TOL.newton_stall * system.length, hist, info, *system._beam_args())
    except ZeroDivisionError:  # a slope collapsed to zero length: reject the step
        return False, d, [float("inf")], None
    status, nh = int(info[0]), int(info[1])
    h = [float(v) for v in hist[:nh]]
    if status == 0:
        return False, d, h, None
    return True, dn, h, _HOW[int(status)]


def solve_static(
    model,
    steps: int = 10,
    tol: float = 1e-10,
    *,
    max_iter: int = 25,
    step_tol: float = TOL.newton_step,
    min_step: float = 1e-6,
    q0: ArrayLike | None = None,
) -> StaticResult:
    """Static equilibrium by Newton-Raphson with adaptive load stepping.

    The loads (point forces, gravity, distributed loads, end moments) are scaled by a load
    factor going from 0 to 1 in ``steps`` equal increments. Each increment runs Newton
    iterations on the reduced residual ``T^T (f_int(q) - lam F(q))`` with the exact tangent;
    a step that fails (no convergence in ``max_iter``, divergence or a singular tangent) is
    halved and retried; after two successes in a row the increment doubles again, up to the
    nominal one.

    Parameters
    ----------
    model : Model or System
    steps : int
        Number of nominal load increments.
    tol : float
        Convergence when ``|residual| <= tol * scale``, ``scale = |T^T F|`` at full load (the
        reduced norm of the applied loads; the largest elastic force of the first iteration
        when there are none). Also converged when the Newton update falls below
        ``step_tol * L`` (``L`` the model's size): with the exact tangent the error after
        such an update is of its square, and it is how the solver stops at the round-off
        floor of very stiff axial terms (``EA * 1e-16``), which can exceed ``tol * scale``
        for small loads on slender cables; and when the residual has stopped falling for two
        iterations (round-off floor of the absolute-position bending forces on fine meshes,
        growing like ``n^3``) with an update below ``MECH.newton_stall * L``.
    max_iter : int
        Newton iterations per increment.
    step_tol : float
        See ``tol``.
    min_step : float
        Smallest load increment before giving up.
    q0 : (n_dofs,) float, optional
        Initial guess (default: the model's mesh).

    Returns
    -------
    StaticResult
        ``.q``, ``.mesh`` (deformed), ``.load_factors``, ``.iterations``, ``.history``,
        ``.residual`` (relative: ``|T^T (f_int - F)| / scale``, the quantity ``tol`` bounds)
        and ``.converged_by``: ``"residual"`` when ``residual <= tol``; ``"update"`` or
        ``"round-off floor"`` when one of the round-off acceptances above ended the last step,
        and then ``residual`` is that floor, possibly far above ``tol``.

    Raises
    ------
    ConvergenceError
        With ``residual`` (last relative residual) and ``history`` when the increment falls
        below ``min_step``.
    """
    steps = _count("steps", steps)
    max_iter = _count("max_iter", max_iter)
    tol = _real("tol", tol)
    step_tol = _real("step_tol", step_tol)
    min_step = _real("min_step", min_step)
    system = as_system(model)
    model = system.model
    q_start = model.mesh.q if q0 is None else _state("q0", q0, model.mesh.n_dofs)
    d = system.project(q_start)
    # load scale: the reduced applied loads at the start, |T^T (F + Q(q0))|
    r0 = system.residual(d, 0.0)
    scale = float(np.linalg.norm(system.residual(d, 1.0) - r0))
    if scale == 0.0:
        scale = max(float(np.linalg.norm(r0)), model.section.EI / system.length**2)
    lam = 0.0
    nominal = 1.0 / int(steps)
    dlam = nominal
    factors, iters, history = [], [], []
    rejected = 0
    streak = 0
    last = None
    accepted: list[str] = []
    while lam < 1.0 - 1e-14:
        target = min(1.0, lam + dlam)
        ok, d_new, hist, how = _newton(system, d, target, tol, step_tol, max_iter, scale)
        if ok:
            accepted.append(how)
            d = d_new
            lam = target
            factors.append(lam)
            iters.append(len(hist) - 1)
            history.append(hist)
            streak += 1
            if streak >= 2 and dlam < nominal:
                dlam = min(nominal, 2.0 * dlam)
                streak = 0
        else:
            rejected += 1
            streak = 0
            last = hist
            dlam /= 2.0
            if dlam < min_step:
                res = hist[-1] / scale if hist else float("nan")
                raise ConvergenceError(
                    f"static Newton did not converge: load factor stuck at {lam:.6g} with "
                    f"increment {dlam:.3g} < min_step {min_step:g}; last relative residual "
                    f"{res:.3e} (tol {tol:g})",
                    residual=res,
                    history=history + [last],
                )
    r, _, U, q = system.evaluate(d, 1.0, jac=False)
    res = StaticResult(
        q=q,
        mesh=model.mesh.with_q(q),
        load_factors=np.array(factors),
        iterations=np.array(iters, dtype=np.int64),
        history=history,
        residual=float(np.linalg.norm(r)) / scale,
        strain_energy=U,
        rejected=rejected,
        converged_by=accepted[-1],
        accepted_by=accepted,
        scale=scale,
        reference=model.mesh,
    )
    return res


# ------------------------------------------------------------------------------ eigen
def _band_to_dense(ab: NDArray[np.float64], kl: int, ku: int) -> NDArray[np.float64]:
    """The dense (n, n) matrix of LAPACK band storage ``ab`` (``A[i, j]`` at
    ``ab[kl + ku + i - j, j]``)."""
    nr, n = ab.shape
    rows = np.arange(kl, nr)[:, None]
    j = np.broadcast_to(np.arange(n), (rows.size, n))
    i = j + rows - (kl + ku)
    ok = (i >= 0) & (i < n)
    out = np.zeros((n, n))
    out[i[ok], j[ok]] = ab[kl:][ok]
    return out


def eigen(
    model,
    n: int = 6,
    q: ArrayLike | None = None,
    *,
    loaded: bool = False,
    dense_limit: int = 300,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Natural frequencies and mode shapes, ``K phi = omega^2 M phi`` in the free coordinates.

    Parameters
    ----------
    model : Model or System
        Needs ``rho > 0``.
    n : int
        Number of lowest modes.
    q : (n_dofs,) float, optional
        Configuration to linearise about (default the reference mesh; e.g. ``res.q`` of a
        static solution for prestressed vibrations).
    loaded : bool
        Include the load stiffness of configuration-dependent loads (end moments) at full load.
    dense_limit : int
        Up to this many free coordinates use a dense LAPACK solve (default 300), above it
        ``scipy.sparse.linalg.eigsh`` in shift-invert mode about ``sigma`` slightly below 0
        (faster from about 300 free coordinates on: benchmarks/bench_eigen.py).

    Returns
    -------
    omega : (n,) float
        Angular frequencies [rad/s], ascending. Rigid-body modes give ~0 (round-off negatives
        are set to 0); a clearly negative eigenvalue (unstable configuration) is returned as
        ``-sqrt(-lambda)``.
    modes : (n_dofs, n) float
        Mode shapes in the full coordinates ``q`` (``T phi``), mass-normalised
        (``phi^T M_r phi = 1``).
    """
    n = _count("n", n)
    dense_limit = _count("dense_limit", dense_limit, 0)
    system = as_system(model)
    model = system.model
    if model.section.rho <= 0:
        raise ParameterError("eigen needs a section with positive density rho")
    qv = model.mesh.q if q is None else _state("q", q, model.mesh.n_dofs)
    red = system.reduction
    if n > system.n:
        raise ParameterError(f"n = {n} modes requested but the model has {system.n} free coordinates")
    d = system.project(qv)
    _, Kb, _, _ = system.evaluate(d, 1.0 if loaded else 0.0, jac=True)
    Mb = system.mass_band()
    if system.n <= dense_limit:
        # dense matrices straight from the band storage (no sparse-matrix round trip, which
        # cost more than the eigensolver itself on small models)
        Kd = _band_to_dense(Kb, system.kl, system.ku)
        Md = _band_to_dense(Mb, system.kl, system.ku)
        Kd = 0.5 * (Kd + Kd.T)
        # dense shift-invert: eigenpairs of M phi = mu (K + s M) phi, mu = 1 / (lambda + s),
        # keeps the small eigenvalues accurate relative to themselves (the stiff axial modes
        # make K badly conditioned); plain eigh(K, M) when K + s M is not definite (unstable)
        shift = 1e-6 * np.trace(Kd) / np.trace(Md)
        try:
            mu, phi = sla.eigh(Md, Kd + shift * Md, subset_by_index=(system.n - int(n), system.n - 1))
            lam = 1.0 / mu[::-1] - shift
            phi = phi[:, ::-1]
            phi = phi / np.sqrt(np.einsum("ik,ik->k", phi, Md @ phi))
        except np.linalg.LinAlgError:
            lam, phi = sla.eigh(Kd, Md, subset_by_index=(0, int(n) - 1))
    else:
        from scipy.sparse.linalg import eigsh

        K = system.band_to_sparse(Kb)
        M = system.band_to_sparse(Mb)
        K = 0.5 * (K + K.T)
        scale = abs(K.diagonal()).max() / abs(M.diagonal()).max()
        sigma = -1e-6 * scale * 1e-6
        lam, phi = eigsh(K, k=int(n), M=M, sigma=sigma, which="LM")
        order = np.argsort(lam)
        lam, phi = lam[order], phi[:, order]
        norms = np.sqrt(np.einsum("ik,ik->k", phi, M @ phi))
        phi = phi / norms
    lmax = max(abs(lam).max(), 1.0)
    lam = np.where(np.abs(lam) < 1e-10 * lmax, 0.0, lam)
    omega = np.sign(lam) * np.sqrt(np.abs(lam))
    modes = np.asarray(red.T @ phi)
    return omega, modes


# ------------------------------------------------------------------------------ dynamics
#: Cost charged for forming and factorising the iteration matrix, in residual iterations
#: (residual, mass product, banded back-substitution), by the modified-Newton refresh rules
#: of solve_dynamic. Measured 6-8 for cables of 8-512 elements (benchmarks/bench_flops.py);
#: smaller on purpose since a refresh also shortens the steps after it (docs/mechanics.md).
_JAC_COST = 4.0

@dataclass
class DynamicResult:
    """Result of :func:`solve_dynamic` (states at the output times).

    Attributes
    ----------
    t : (m,) float
    q, v : (m, n_dofs) float
        Coordinates and velocities.
    kinetic, strain, potential : (m,) float
        ``1/2 v^T M v``, the strain energy ``U(q)`` and the potential of the dead loads
        ``-F . q`` (gravity, point and distributed forces; end moments are not included).
    iterations : (n_steps,) int
        Newton iterations per time step.
    jacobians : int
        Iteration-matrix evaluations (= total iterations with full Newton).
    dt : float
        The time step used, ``t_end / ceil(t_end / dt)`` (``<=`` the requested one).
    reference : CableMesh
        The reference configuration (the model's mesh).
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    v: NDArray[np.float64]
    kinetic: NDArray[np.float64]
    strain: NDArray[np.float64]
    potential: NDArray[np.float64]
    iterations: NDArray[np.int64]
    jacobians: int = 0
    dt: float = 0.0
    reference: CableMesh = field(default=None, repr=False)

    @property
    def total(self) -> NDArray[np.float64]:
        """Total energy ``kinetic + strain + potential``, (m,)."""
        return self.kinetic + self.strain + self.potential

    def mesh(self, i: int = -1) -> CableMesh:
        """The deformed mesh at output ``i``."""
        return self.reference.with_q(self.q[i])


def solve_dynamic(
    model,
    t_end: float,
    dt: float,
    *,
    rho_inf: float = 0.9,
    q0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    stride: int = 1,
    tol: float = 1e-10,
    max_iter: int = 20,
    newton: str = "modified",
    max_steps: int = 10_000_000,
    callback: Callable[[float, NDArray[np.float64], NDArray[np.float64]], object] | None = None,
    callback_stride: int = 1,
) -> DynamicResult:
    """Time integration with the generalised-alpha method (Chung & Hulbert 1993).

    Solves ``M a + f_int(q) + C(q) v = F(q)`` in the free coordinates (``C`` the strain-rate
    damping of ``Section.damping_axial`` and ``damping_bending``, zero by default) with

    .. math::

        \\alpha_m = \\frac{2\\rho_\\infty - 1}{\\rho_\\infty + 1}, \\quad
        \\alpha_f = \\frac{\\rho_\\infty}{\\rho_\\infty + 1}, \\quad
        \\gamma = \\tfrac12 - \\alpha_m + \\alpha_f, \\quad
        \\beta = \\tfrac14 (1 - \\alpha_m + \\alpha_f)^2,

    Newmark updates of ``q`` and ``v`` and the balance
    ``M a_{n+1-alpha_m} + f(q_{n+1-alpha_f}) = F`` with ``x_{n+1-alpha} = (1-alpha) x_{n+1} +
    alpha x_n``. Second-order accurate; ``rho_inf = 1`` has no numerical dissipation
    (trapezoidal rule with midpoint forces), smaller values damp the high frequencies. The
    initial acceleration is consistent, ``a_0 = M^-1 (F - f(q_0))``. Each step runs Newton
    iterations with the iteration matrix ``(1 - alpha_m)/(beta dt^2) M + (1 - alpha_f) (K +
    gamma/(beta dt) C)`` (the ``q``-dependence of ``C`` left out; kept from an earlier iterate
    unless ``newton="full"``) until the update is below ``tol * L``. The whole loop, end moments (configuration-dependent, non-symmetric tangent)
    included, runs in one numba kernel with a banded LU with partial pivoting
    (:func:`ancf._kernels._ga_run`).

    Parameters
    ----------
    model : Model or System
        Needs ``rho > 0``. Loads are applied at full value from ``t = 0``.
    t_end, dt : float
        End time and the largest time step [s]. The run takes ``n = ceil(t_end / dt)`` equal
        steps of ``t_end / n`` (``<= dt``, reported as ``DynamicResult.dt``), so the last
        state is exactly at ``t_end`` when ``dt`` does not divide it.
    rho_inf : float
        Spectral radius at infinite frequency, in ``[0, 1]``.
    q0, v0 : (n_dofs,) float, optional
        Initial coordinates (default the mesh) and velocities (default 0); projected onto the
        constraints.
    stride : int
        Store every ``stride``-th step (the first and last states are always stored).
    tol : float
        Newton tolerance on the update, relative to the model's length.
    max_iter : int
    newton : {"modified", "full"}
        ``"modified"`` (default): keep the factorised iteration matrix across iterations and
        steps (fewer matrix evaluations, more but cheaper iterations; the simplified Newton
        iteration of Hairer & Wanner, *Solving ODEs II*, 2nd ed., sec. IV.8, and Exudyn's
        modified Newton) and form it anew at the next iterate when, with ``theta =
        |du_k|_inf / |du_{k-1}|_inf`` its measured contraction rate,

        - within a step: ``theta >= 1``, or the predicted iterations left,
          ``log(tol L / |du_k|) / log(theta)``, exceed ``c + 1`` (``c`` the cost of forming
          and factorising the matrix in residual iterations, ``_JAC_COST`` = 4) or the
          iterations left before ``max_iter``;
        - between steps: the iterations spent beyond those of the step that formed the
          matrix, summed over the steps since, reach ``c`` (a converged step alone never
          triggers a refresh).

        ``"full"``: the exact iteration matrix at every iteration. Both stop when the update
        ``|du|_inf <= tol * L`` (docs/mechanics.md relates this to Exudyn's residual-based
        relative tolerance).
    max_steps : int
        Largest number of time steps ``ceil(t_end / dt)`` accepted (default 10 000 000); a run
        needing more is refused before anything is allocated. Raise it deliberately for long
        runs (and use ``stride`` to keep the stored states small).

    callback : callable, optional
        ``callback(t, q, v)`` with the time [s] and the full coordinates and velocities
        ``(n_dofs,)`` (fresh arrays), called after every ``callback_stride``-th step and after
        the last one; its return value is ignored. The run is advanced in pieces of
        ``callback_stride`` steps in between, the iteration matrix kept across them. With a
        large ``stride`` a long run streams its states without storing them.
    callback_stride : int
        Steps between two callback calls (default 1).

    Returns
    -------
    DynamicResult
        ``.t``, ``.q``, ``.v``, energies ``.kinetic``, ``.strain``, ``.potential``, ``.total``.

    Raises
    ------
    ConvergenceError
        When a step's Newton iteration does not converge; the message names the step and
        time, ``.residual`` is the last absolute residual norm ``|M a + T^T (f - F)|`` (free
        coordinates) and ``.history`` the residual norms of that step's iterations.

    Examples
    --------
    A pinned pendulum falling for 0.1 s; the tip position streamed every 10 steps, only the
    first and last states stored:

    >>> import ancf
    >>> sec = ancf.Section(E=1e7, A=2.5e-3, I=5.2e-7, rho=4000.0)
    >>> model = ancf.Model(ancf.CableMesh.straight(1.0, 4), sec).pin(0).gravity((0.0, -9.81, 0.0))
    >>> tips = []
    >>> res = ancf.solve_dynamic(model, 0.1, 1e-3, stride=100, callback_stride=10,
    ...                          callback=lambda t, q, v: tips.append(q[-6:-3]))
    >>> len(tips), res.t.size
    (10, 2)
    >>> bool(tips[-1][1] < tips[0][1] < 0.0)  # the tip falls
    True
    """
    t_end = _real("t_end", t_end)
    dt = _real("dt", dt)
    rho_inf = _real("rho_inf", rho_inf, positive=False)
    if not 0.0 <= rho_inf <= 1.0:
        raise ParameterError(f"rho_inf must be in [0, 1], got {rho_inf}")
    stride = _count("stride", stride)
    max_iter = _count("max_iter", max_iter)
    tol = _real("tol", tol)
    max_steps = _count("max_steps", max_steps)
    callback_stride = _count("callback_stride", callback_stride)
    if callback is not None and not callable(callback):
        raise ParameterError(f"callback must be callable, got {type(callback).__name__}")
    if newton not in ("full", "modified"):
        raise ParameterError(f"newton must be 'full' or 'modified', got {_plain(newton)!r}")
    system = as_system(model)
    model = system.model
    if model.section.rho <= 0:
        raise ParameterError("solve_dynamic needs a section with positive density rho")
    nq = model.mesh.n_dofs
    q0 = None if q0 is None else _state("q0", q0, nq)
    v0 = None if v0 is None else _state("v0", v0, nq)
    red = system.reduction
    # equal steps ending exactly at t_end: n = ceil(t_end / dt), dt = t_end / n (<= the given dt)
    steps = np.ceil(t_end / dt - 1e-9)
    if not steps <= max_steps:
        raise ParameterError(
            f"t_end / dt = {float(t_end):g} / {float(dt):g} needs {float(steps):.6g} time steps, "
            f"more than max_steps = {int(max_steps)}; use a larger dt or raise max_steps")
    n_steps = max(1, int(steps))
    dt = t_end / n_steps
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 - am + af
    beta = 0.25 * (1.0 - am + af) ** 2
    Mb = system.mass_band()
    qs = model.mesh.q if q0 is None else np.asarray(q0, dtype=float)
    d = system.project(qs)
    vd = np.zeros(system.n) if v0 is None else system.project(np.asarray(v0, dtype=float) + red.q_p)
    r0, _, U0, _ = system.evaluate(d, 1.0, False, v=vd)  # (with the damping force C v0)
    try:
        ad = system.factor_solve(Mb.copy(order="F"), -r0)  # consistent initial acceleration
    except np.linalg.LinAlgError as exc:
        raise ParameterError(f"singular mass matrix: {exc}") from None
    rows = np.unique(np.r_[0, np.arange(stride, n_steps + 1, stride), n_steps])
    D = np.empty((len(rows), system.n))
    Vd = np.empty((len(rows), system.n))
    U = np.empty(len(rows))
    D[0], Vd[0], U[0] = d, vd, U0
    iters = np.zeros(n_steps, dtype=np.int64)
    hist = np.full(max_iter, np.nan)
    e = system.elastic
    dd, vv, aa = d.copy(), vd.copy(), ad.copy()
    ab = system.band()  # the iteration matrix and its LU, kept across steps (and pieces)
    ipiv = np.zeros(system.n, dtype=np.int64)
    # has LU, it_ref, extra iterations, matrix evaluations, next output row, Cholesky
    state = np.array([0.0, -1.0, 0.0, 0.0, 1.0, 0.0])
    modified = newton == "modified"
    every = n_steps if callback is None else callback_stride
    s0 = 0
    while s0 < n_steps:
        k = min(every, n_steps - s0)
        try:
            # absent joints and moments as empty arrays: one time loop for every cable model
            status = _kernels._ga_run(
                dd, vv, aa, Mb, system.kl, system.ku, *system._args(prune=False), k, float(dt), am,
                af, beta, gamma, tol * system.length, int(max_iter), int(stride), D, Vd, U, iters,
                e.damping_axial, e.damping_bending, modified, _JAC_COST, ab, ipiv, state, s0,
                n_steps, hist, *system._beam_args())
        except ZeroDivisionError:
            raise ConvergenceError("generalised-alpha: a slope collapsed to zero length "
                                   "(time step too large for the motion?)") from None
        if status != 0:
            break
        s0 += k
        if callback is not None:
            t_now = t_end if s0 == n_steps else s0 * dt
            callback(t_now, system.expand(dd), np.asarray(red.T @ vv))
    if status != 0:
        step = abs(int(status))
        h = [float(x) for x in hist if np.isfinite(x)] or [float("nan")]
        what = ("did not converge" if status < 0 else "met a singular iteration matrix")
        raise ConvergenceError(
            f"generalised-alpha Newton {what} at t = {step * dt:.6g} s (step {step}) in "
            f"{max_iter} iterations (tol {tol:g} * L); last residual |M a + f - F| = {h[-1]:.3e}",
            residual=h[-1],
            history=h,
        )
    T = red.T
    Q = np.asarray((T @ D.T).T) + red.q_p
    V = np.asarray((T @ Vd.T).T)
    EK = np.empty(len(rows))
    _kernels._band_half_quadratic(Mb, system.kl, system.ku, Vd, EK)
    EV = -(Q @ system.dead.F)
    ts = np.array(rows, dtype=float) * dt
    ts[-1] = t_end
    return DynamicResult(t=ts, q=Q, v=V, kinetic=EK, strain=U, potential=EV, iterations=iters,
                         jacobians=int(state[3]), dt=dt, reference=model.mesh)
