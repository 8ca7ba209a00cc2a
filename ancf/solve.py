"""Static, dynamic and eigenvalue solvers for ANCF cable models.

All solvers work in the free coordinates ``d`` of the exact constraint elimination
``q = q_p + T d`` (:meth:`ancf.Model.reduction`). Tangent matrices are assembled by numba
kernels straight into LAPACK band storage (the reduced stiffness of a chain of elements is
banded) and factorised with ``dgbtrf`` / ``dgbtrs``; eigenproblems use LAPACK's dense
symmetric solver for small models and ``scipy.sparse.linalg.eigsh`` in shift-invert mode for
large ones.

- :func:`solve_static`: Newton-Raphson with load stepping; a step that does not converge is
  halved and retried.
- :func:`solve_dynamic`: generalised-alpha method of Chung & Hulbert (1993, J. Appl. Mech.
  60:371) with spectral radius at infinity ``rho_inf``; Newton iterations per step; energy.
- :func:`eigen`: natural frequencies and modes about the reference or any configuration.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
from numpy.typing import ArrayLike, NDArray

from ancf import _kernels
from ancf import forces as _forces
from ancf._config import MECH as TOL
from ancf.errors import ConvergenceError, ParameterError
from ancf.mesh import CableMesh

__all__ = ["DynamicResult", "StaticResult", "eigen", "solve_dynamic", "solve_static"]


def _count(name: str, v, minimum: int = 1) -> int:
    """An integer parameter ``>= minimum`` (bools and non-integral values refused)."""
    if isinstance(v, (bool, np.bool_)):
        raise ParameterError(f"{name} must be an integer, got {v!r}")
    try:
        i = int(v)
        ok = i == v
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or i < minimum:
        need = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"
        raise ParameterError(f"{name} must be {need}, got {v!r}")
    return i


def _real(name: str, v, positive: bool = True) -> float:
    """A finite real parameter (positive unless told otherwise)."""
    if isinstance(v, (bool, np.bool_)):
        raise ParameterError(f"{name} must be a number, got {v!r}")
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {v!r}") from None
    if not np.isfinite(f) or (positive and f <= 0):
        raise ParameterError(f"{name} must be {'positive and ' if positive else ''}finite, got {v!r}")
    return f


def _state(name: str, v, n: int) -> NDArray[np.float64]:
    """A full coordinate vector ``(n,)`` of finite numbers."""
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be an array of numbers of shape ({n},), got {v!r}") from None
    if a.shape != (n,):
        raise ParameterError(f"{name} must have shape ({n},), got {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ParameterError(f"{name} must be finite: {name}[{k}] = {float(a[k])} ({int(bad.sum())} non-finite)")
    return a


class _System:
    """Reduced residuals and band matrices of a model (internal; cached on the model)."""

    @classmethod
    def of(cls, model) -> _System:
        sys_ = model._cache.get("system")
        if sys_ is None:
            sys_ = cls(model)
            model._cache["system"] = sys_
        return sys_

    def __init__(self, model):
        self.model = model
        self.red = model.reduction()
        T = self.red.T
        self.indptr = T.indptr.astype(np.int64)
        self.indices = T.indices.astype(np.int64)
        self.data = T.data.astype(float)
        self.q_p = np.ascontiguousarray(self.red.q_p)
        self.n = T.shape[1]
        self.kl = self.red.kl
        self.ku = self.red.ku
        self.edofs = _forces._edofs(model)
        self.F_dead = _forces.dead_loads(model)
        self.F_dead_r = self.tvec(self.F_dead)
        self.length = float(max(model.mesh.x[-1] - model.mesh.x[0], np.ptp(model.mesh.r, axis=0).max()))
        self.lens = np.ascontiguousarray(model.mesh.element_lengths, dtype=float)
        self.lorders = model.mesh.element.function_length_orders()
        self.xb, self.wb = model.bending_quadrature
        self.eps0, self.kap0 = _forces._reference_strains(model)
        self.jd, self.jR0, self.jk = model._kinks
        self._jf = np.empty((self.jd.shape[0], 6))
        self._jK = np.empty((self.jd.shape[0], 6, 6))
        self._no_band = np.zeros((1, 1), order="F")
        self._no_vel = np.zeros(0)
        TtT = (T.T @ T).tocsr()
        diag = TtT.diagonal()
        self._diag_normal = diag if abs(TtT - sps.diags(diag)).max() == 0 else None

    def expand(self, d) -> NDArray[np.float64]:
        out = np.empty(self.q_p.size)
        _kernels._csr_expand(self.indptr, self.indices, self.data, self.q_p, d, out)
        return out

    def tvec(self, f) -> NDArray[np.float64]:
        out = np.empty(self.n)
        _kernels._csr_tmatvec(self.indptr, self.indices, self.data, np.ascontiguousarray(f, dtype=float), out)
        return out

    def project(self, q) -> NDArray[np.float64]:
        if self._diag_normal is not None:
            return self.tvec(np.asarray(q, dtype=float) - self.q_p) / self._diag_normal
        return self.red.project(q)

    def band(self) -> NDArray[np.float64]:
        return np.zeros((2 * self.kl + self.ku + 1, self.n), order="F")

    def reduce_vec(self, f_e, edofs=None) -> NDArray[np.float64]:
        out = np.zeros(self.n)
        _kernels._reduce_vector(f_e, self.edofs if edofs is None else edofs, self.indptr,
                                self.indices, self.data, out)
        return out

    def add_band(self, ab, k_e, edofs=None, scale=1.0):
        if scale != 1.0:
            k_e = k_e * scale
        _kernels._reduce_banded(k_e, self.edofs if edofs is None else edofs, self.indptr,
                                self.indices, self.data, self.kl, self.ku, ab)

    def internal(self, d, lam, jac=True, vd=None, cfac=0.0):
        """Reduced ``T^T (f_int - lam F)`` and its band tangent at ``q = q_p + T d``.

        Returns ``(r, ab, U, q)``: residual (n_free,), band matrix (or None), strain energy and
        the full coordinates. One fused numba call for the elastic part.
        """
        m = self.model
        d = np.asarray(d, dtype=float)
        if d.size == self.q_p.size and d.size != self.n:  # full coordinates given
            d = self.project(d)
        q = np.empty(self.q_p.size)
        r = np.empty(self.n)
        ab = self.band() if jac else self._no_band
        U = _kernels._cable_system(
            np.ascontiguousarray(d, dtype=float), self.q_p, self.indptr, self.indices, self.data,
            self.edofs, self.lens, m.mesh.element.kernel, self.lorders, m.axial_points, m.axial_gram, m.axial_diagonal,
            self.xb, self.wb, m.section.EA, m.section.EI, self.eps0, self.kap0, jac, self.kl,
            self.ku, q, r, ab, self._no_vel if vd is None else np.ascontiguousarray(vd, dtype=float),
            m.section.damping_axial, m.section.damping_bending, float(cfac),
        )
        if self.jd.shape[0]:
            U += _kernels._kink_joints(q, self.jd, self.jR0, self.jk, jac, self._jf, self._jK)
            _kernels._reduce_vector(self._jf, self.jd, self.indptr, self.indices, self.data, r)
            if jac:
                self.add_band(ab, self._jK, self.jd)
        if lam != 0.0:
            r -= lam * self.F_dead_r
        if m._moments:
            Q, dofs, dQ = _forces.moment_forces(m, q, jac)
            r -= lam * self.tvec(Q)
            if jac:
                self.add_band(ab, np.ascontiguousarray(-lam * dQ), dofs)
        return r, (ab if jac else None), U, q

    def mass_band(self):
        _forces.mass_matrix(self.model)
        me = self.model._cache["mass_e"]
        ab = self.band()
        self.add_band(ab, me)
        return ab

    def factor_solve(self, ab, rhs):
        lu, piv, info = sla.lapack.dgbtrf(ab, self.kl, self.ku, overwrite_ab=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"singular tangent matrix (zero pivot {info})")
        x, info = sla.lapack.dgbtrs(lu, self.kl, self.ku, rhs, piv)
        return x

    def band_to_sparse(self, ab) -> sps.csc_matrix:
        kl, ku = self.kl, self.ku
        rows = np.arange(kl, 2 * kl + ku + 1)
        offsets = kl + ku - rows
        return sps.dia_matrix((ab[kl:], offsets), shape=(self.n, self.n)).tocsc()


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

    def displacement(self, node: int = -1) -> NDArray[np.float64]:
        """Displacement ``r - r_ref`` of a node (default the last), ``(3,)``."""
        n = self.mesh.n_nodes
        return self.mesh.r[node % n] - self._ref.r[node % n]

    _ref: CableMesh = field(default=None, repr=False)


def _newton(system, d, lam, tol, step_tol, max_iter, scale):
    """Newton iterations at load factor ``lam``; returns (ok, d, residual history, how)
    with ``how`` the acceptance ("residual", "update", "round-off floor"; None on failure)."""
    hist = []
    for it in range(max_iter + 1):
        try:
            r, ab, _, _ = system.internal(d, lam, jac=True)
        except ZeroDivisionError:  # a slope collapsed to zero length: reject the step
            return False, d, hist + [float("inf")], None
        res = float(np.linalg.norm(r))
        hist.append(res)
        if not np.isfinite(res):
            return False, d, hist, None
        if res <= tol * scale:
            return True, d, hist, "residual"
        if it == max_iter:
            break
        try:
            dd = system.factor_solve(ab, -r)
        except np.linalg.LinAlgError:
            return False, d, hist, None
        if not np.isfinite(dd).all():
            return False, d, hist, None
        d = d + dd
        step = np.abs(dd).max()
        stalled = len(hist) >= 3 and hist[-1] > 0.5 * hist[-2] and hist[-2] > 0.5 * hist[-3]
        small = step <= step_tol * system.length
        if small or (stalled and step <= TOL.newton_stall * system.length):
            # the Newton update (the error estimate of quadratic convergence) is at round-off
            # level: the residual floor of the stiff axial terms (EA * 1e-16) is reached
            r, _, _, _ = system.internal(d, lam, jac=False)
            res = float(np.linalg.norm(r))
            hist.append(res)
            if res <= tol * scale:
                return True, d, hist, "residual"
            return True, d, hist, "update" if small else "round-off floor"
        if it > 3 and res > 1e6 * hist[0]:
            break
    return False, d, hist, None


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
    model : Model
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
    q_start = model.mesh.q if q0 is None else _state("q0", q0, model.mesh.n_dofs)
    system = _System.of(model)
    d = system.project(q_start)
    # load scale
    F_r = system.F_dead_r.copy()
    if model._moments:
        F_r = F_r + system.tvec(_forces.moment_forces(model, system.expand(d), False)[0])
    scale = float(np.linalg.norm(F_r))
    if scale == 0.0:
        r0, _, _, _ = system.internal(d, 0.0, jac=False)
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
    r, _, U, q = system.internal(d, 1.0, jac=False)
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
    )
    res._ref = model.mesh
    return res


# ------------------------------------------------------------------------------ eigen
def eigen(
    model,
    n: int = 6,
    q: ArrayLike | None = None,
    *,
    loaded: bool = False,
    dense_limit: int = 600,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Natural frequencies and mode shapes, ``K phi = omega^2 M phi`` in the free coordinates.

    Parameters
    ----------
    model : Model
        Needs ``rho > 0``.
    n : int
        Number of lowest modes.
    q : (n_dofs,) float, optional
        Configuration to linearise about (default the reference mesh; e.g. ``res.q`` of a
        static solution for prestressed vibrations).
    loaded : bool
        Include the load stiffness of configuration-dependent loads (end moments) at full load.
    dense_limit : int
        Up to this many free coordinates use a dense LAPACK solve (all modes), above it
        ``scipy.sparse.linalg.eigsh`` in shift-invert mode about ``sigma`` slightly below 0.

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
    if model.section.rho <= 0:
        raise ParameterError("eigen needs a section with positive density rho")
    qv = model.mesh.q if q is None else _state("q", q, model.mesh.n_dofs)
    system = _System.of(model)
    red = system.red
    if n > system.n:
        raise ParameterError(f"n = {n} modes requested but the model has {system.n} free coordinates")
    d = system.project(qv)
    _, Kb, _, _ = system.internal(d, 1.0 if loaded else 0.0, jac=True)
    Mb = system.mass_band()
    K = system.band_to_sparse(Kb)
    M = system.band_to_sparse(Mb)
    K = 0.5 * (K + K.T)
    if system.n <= dense_limit:
        Kd, Md = K.toarray(), M.toarray()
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
    _ref: CableMesh = field(default=None, repr=False)

    @property
    def total(self) -> NDArray[np.float64]:
        """Total energy ``kinetic + strain + potential``, (m,)."""
        return self.kinetic + self.strain + self.potential

    def mesh(self, i: int = -1) -> CableMesh:
        """The deformed mesh at output ``i``."""
        return self._ref.with_q(self.q[i])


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
    newton: str = "full",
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
    iterations with the exact tangent ``(1 - alpha_m)/(beta dt^2) M + (1 - alpha_f) (K +
    gamma/(beta dt) C)`` (the ``q``-dependence of ``C`` left out) until the update is below
    ``tol * L``. Without end moments the whole loop runs in one numba kernel with a banded LU
    solve; with end moments (configuration-dependent, possibly non-symmetric) a Python loop
    with LAPACK ``dgbtrf``.

    Parameters
    ----------
    model : Model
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
    newton : {"full", "modified"}
        ``"full"``: exact iteration matrix at every iteration. ``"modified"``: keep the
        factorised matrix across iterations and steps, refresh it when the iteration contracts
        slowly (fewer Jacobians, more but cheaper iterations, as Exudyn's default). End-moment
        models always use full Newton (Python loop with LAPACK).

    Returns
    -------
    DynamicResult
        ``.t``, ``.q``, ``.v``, energies ``.kinetic``, ``.strain``, ``.potential``, ``.total``.

    Raises
    ------
    ConvergenceError
        When a step's Newton iteration does not converge; the message names the step and
        time, ``.residual`` is the last absolute residual norm ``|M a + T^T (f - F)|`` (free
        coordinates) and ``.history`` the residual norms of that step's iterations (the same
        on the numba and the LAPACK paths).
    """
    t_end = _real("t_end", t_end)
    dt = _real("dt", dt)
    rho_inf = _real("rho_inf", rho_inf, positive=False)
    if not 0.0 <= rho_inf <= 1.0:
        raise ParameterError(f"rho_inf must be in [0, 1], got {rho_inf!r}")
    stride = _count("stride", stride)
    max_iter = _count("max_iter", max_iter)
    tol = _real("tol", tol)
    if newton not in ("full", "modified"):
        raise ParameterError(f"newton must be 'full' or 'modified', got {newton!r}")
    if model.section.rho <= 0:
        raise ParameterError("solve_dynamic needs a section with positive density rho")
    nq = model.mesh.n_dofs
    q0 = None if q0 is None else _state("q0", q0, nq)
    v0 = None if v0 is None else _state("v0", v0, nq)
    system = _System.of(model)
    red = system.red
    T = red.T
    # equal steps ending exactly at t_end: n = ceil(t_end / dt), dt = t_end / n (<= the given dt)
    n_steps = max(1, int(np.ceil(t_end / dt - 1e-9)))
    dt = t_end / n_steps
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 - am + af
    beta = 0.25 * (1.0 - am + af) ** 2
    Mb = system.mass_band()
    Mlu = sla.lapack.dgbtrf(Mb.copy(), system.kl, system.ku)
    qs = model.mesh.q if q0 is None else np.asarray(q0, dtype=float)
    d = system.project(qs)
    vd = np.zeros(system.n) if v0 is None else system.project(np.asarray(v0, dtype=float) + red.q_p)
    r0, _, U0, _ = system.internal(d, 1.0, False)
    ad = sla.lapack.dgbtrs(Mlu[0], system.kl, system.ku, -r0, Mlu[1])[0]
    rows = [0] + [k for k in range(1, n_steps + 1) if k % stride == 0 or k == n_steps]
    D = np.empty((len(rows), system.n))
    Vd = np.empty((len(rows), system.n))
    U = np.empty(len(rows))
    D[0], Vd[0], U[0] = d, vd, U0
    iters = np.zeros(n_steps, dtype=np.int64)
    L = system.length
    status = 1
    njac = np.zeros(1, dtype=np.int64)
    hist = np.full(max_iter, np.nan)
    if not model._moments:
        m = model
        dd, vv, aa = d.copy(), vd.copy(), ad.copy()
        try:
            status = _kernels._ga_run(
                dd, vv, aa, Mb, system.kl, system.ku, system.q_p, system.indptr, system.indices,
                system.data, system.edofs, system.lens, m.mesh.element.kernel, system.lorders, m.axial_points,
                m.axial_gram, m.axial_diagonal, system.xb, system.wb, m.section.EA, m.section.EI,
                system.eps0, system.kap0, system.F_dead_r, n_steps, float(dt), am, af, beta,
                gamma, tol * L, int(max_iter), int(stride), D, Vd, U, iters,
                m.section.damping_axial, m.section.damping_bending, newton == "modified", njac,
                hist, system.jd, system.jR0, system.jk,
            )
        except ZeroDivisionError:
            raise ConvergenceError("generalised-alpha: a slope collapsed to zero length "
                                   "(time step too large for the motion?)") from None
        if status < 0:
            h = [float(x) for x in hist if np.isfinite(x)] or [float("nan")]
            raise ConvergenceError(
                f"generalised-alpha Newton did not converge at t = {-status * dt:.6g} s "
                f"(step {-status}) in {max_iter} iterations (tol {tol:g} * L); last residual "
                f"|M a + f - F| = {h[-1]:.3e}",
                residual=h[-1],
                history=h,
            )
    if status > 0:  # end moments, or a zero pivot without pivoting: LAPACK path
        _ga_python(system, Mb, d, vd, ad, n_steps, dt, am, af, beta, gamma, tol * L, max_iter,
                   stride, D, Vd, U, iters)
    T = red.T
    Q = np.asarray((T @ D.T).T) + red.q_p
    V = np.asarray((T @ Vd.T).T)
    Mr = system.band_to_sparse(Mb)
    EK = 0.5 * np.einsum("ij,ij->i", Vd, np.asarray((Mr @ Vd.T).T))
    EV = -(Q @ system.F_dead)
    ts = np.array(rows, dtype=float) * dt
    ts[-1] = t_end
    EU = U
    out = DynamicResult(t=ts, q=Q, v=V, kinetic=EK, strain=EU, potential=EV, iterations=iters,
                        jacobians=int(njac[0]) if status == 0 else int(iters.sum()), dt=dt)
    out._ref = model.mesh
    return out


def _ga_python(system, Mb, d, vd, ad, n_steps, dt, am, af, beta, gamma, tol_abs, max_iter,
               stride, D, Vd, U, iters):
    """Generalised-alpha loop in Python with LAPACK (pivoting) solves and end moments."""
    kl, ku = system.kl, system.ku
    c_m = (1.0 - am) / (beta * dt * dt)
    Mv = np.empty(system.n)
    row = 1
    delta = np.zeros(1)
    res = np.zeros(1)
    for step in range(n_steps):
        d_pred = d + dt * vd + dt * dt * (0.5 - beta) * ad
        dn = d_pred + beta * dt * dt * ad
        ok = False
        hist = []
        for it in range(max_iter):
            a_new = (dn - d_pred) / (beta * dt * dt)
            d_mid = (1.0 - af) * dn + af * d
            v_mid = (1.0 - af) * (vd + dt * ((1.0 - gamma) * ad + gamma * a_new)) + af * vd
            r, Kb, _, _ = system.internal(d_mid, 1.0, True, v_mid, gamma / (beta * dt))
            _kernels._banded_matvec(Mb, kl, ku, (1.0 - am) * a_new + am * ad, Mv)
            res = Mv + r
            hist.append(float(np.linalg.norm(res)))
            S = Kb * (1.0 - af)
            S[kl:] += c_m * Mb[kl:]
            try:
                delta = system.factor_solve(S, -res)
            except np.linalg.LinAlgError as exc:
                raise ConvergenceError(f"singular iteration matrix at step {step + 1}: {exc}") from None
            dn = dn + delta
            if not np.isfinite(delta).all():
                break
            if np.abs(delta).max() <= tol_abs:
                ok = True
                iters[step] = it + 1
                break
        if not ok:
            raise ConvergenceError(
                f"generalised-alpha Newton did not converge at t = {(step + 1) * dt:.6g} s "
                f"(step {step + 1}) in {max_iter} iterations; last update {np.abs(delta).max():.3e}, "
                f"last residual |M a + f - F| = {hist[-1]:.3e}",
                residual=hist[-1],
                history=hist,
            )
        a_new = (dn - d_pred) / (beta * dt * dt)
        vd = vd + dt * ((1.0 - gamma) * ad + gamma * a_new)
        ad = a_new
        d = dn
        if (step + 1) % stride == 0 or step == n_steps - 1:
            D[row], Vd[row] = d, vd
            U[row] = system.internal(d, 0.0, False)[2]
            row += 1
