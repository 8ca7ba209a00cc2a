"""The assembled system of an ANCF cable or beam model, shared by every solver.

A :class:`~ancf.Model` describes the problem (mesh, section, formulation, constraints, loads);
a :class:`System` built from it owns what the solvers compute with: the exact elimination of
the linear constraints ``q = q_p + T d`` (:class:`~ancf.model.Reduction`), the reference
strains, the mass matrix, and the list of force contributions (:attr:`System.contributions`:
the elastic cable, the rigid kink joints, the dead loads and the end moments). The residual
and its band tangent in the free coordinates ``d`` come from one fused numba kernel
(:func:`ancf._kernels._system_eval`) over all contributions; :func:`ancf.solve_static`,
:func:`ancf.solve_dynamic` and :func:`ancf.eigen` accept a Model or a System.

Band matrices use LAPACK ``gbtrf`` storage, shape ``(2 kl + ku + 1, n_free)``, entry
``A[i, j]`` at ``[kl + ku + i - j, j]`` (Anderson et al., *LAPACK Users' Guide*, 3rd ed., 1999,
sec. 5.3.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps
from numpy.typing import ArrayLike, NDArray

from ancf import _kernels
from ancf.errors import ParameterError

__all__ = ["System", "ElasticCable", "KinkJoints", "DeadLoads", "EndMoments"]


#: the Newton outputs of :func:`ancf._kernels._system_eval` when it only evaluates
_NO_HISTORY = np.empty(0)
_NO_INFO = np.zeros(2, dtype=np.int64)
_NO_VELOCITY = np.zeros(0)


# ------------------------------------------------------------------ force contributions
@dataclass(frozen=True)
class ElasticCable:
    """Elastic-line cable forces of every element (``ancf.forces``): element kernel id and
    length orders, the unit-length shape-function derivative tables ``tables`` (``N'`` at
    ``xa`` (na, nf); ``N'``, ``N''`` at ``xb`` (nb, nf)), axial samples ``xa`` (na,) with Gram
    matrices ``Ga`` (ne, na, na),
    bending rule ``xb``, ``wb`` (nb,), stiffnesses, reference strains ``eps0`` (ne, na) and
    ``kap0`` (ne, nb, 3), strain-rate damping coefficients."""

    kernel: int
    lorders: NDArray[np.float64]
    tables: tuple
    xa: NDArray[np.float64]
    Ga: NDArray[np.float64]
    diagonal: bool
    xb: NDArray[np.float64]
    wb: NDArray[np.float64]
    EA: float
    EI: float
    eps0: NDArray[np.float64]
    kap0: NDArray[np.float64]
    damping_axial: float
    damping_bending: float


@dataclass(frozen=True)
class KinkJoints:
    """Rigid kink joints (``ancf.Model``, ``joints="rigid"``): energy
    ``sum_j k_j / 2 |w_j - R0_j u_j|^2`` of the unit slopes ``u``, ``w`` on both sides.

    Attributes
    ----------
    dofs : (m, 6) int
        Slope dofs ``[a, b]`` (left, right) of each joint.
    rotations : (m, 3, 3) float
        Reference rotations ``R0`` taking ``u0`` to ``w0``.
    stiffness : (m,) float
        Penalty factors ``k_j``.
    """

    dofs: NDArray[np.int64]
    rotations: NDArray[np.float64]
    stiffness: NDArray[np.float64]

    def __len__(self) -> int:
        return int(self.dofs.shape[0])


@dataclass(frozen=True)
class DeadLoads:
    """Configuration-independent loads (point forces, gravity, distributed), ``F`` (n_dofs,)."""

    F: NDArray[np.float64]


@dataclass(frozen=True)
class EndMoments:
    """Moments ``M`` (m, 3) on the slope dofs ``dofs`` (m, 3): ``Q = (M x r_x) / |r_x|^2``."""

    dofs: NDArray[np.int64]
    moments: NDArray[np.float64]

    def __len__(self) -> int:
        return int(self.dofs.shape[0])


class System:
    """Reduced residual, tangent and mass of a :class:`~ancf.Model` (``q = q_p + T d``).

    Parameters
    ----------
    model : Model
        Read once: a later change of the model (a new load, a constraint) needs a new System
        (``model.system()`` rebuilds it when the model has changed).

    Attributes
    ----------
    model : Model
    reduction : Reduction
        ``T`` (n_dofs, n_free), ``q_p`` (n_dofs,), band widths ``kl``, ``ku``.
    n : int
        Number of free coordinates.
    contributions : list
        The force contributions :class:`ElasticCable`, :class:`KinkJoints`,
        :class:`DeadLoads`, :class:`EndMoments` (in that order).
    length : float
        The model's size, ``max(x span, extent of the reference positions)`` [m].

    Examples
    --------
    >>> import ancf
    >>> model = ancf.Model(ancf.CableMesh.straight(2.0, 4), ancf.Section(E=2e11, A=1e-2, I=1e-5))
    >>> sys_ = ancf.System(model.clamp(0))
    >>> r = sys_.residual(sys_.project(model.mesh.q))  # the straight reference is at rest
    >>> sys_.n, bool(abs(r).max() < 1e-6 * model.section.EA)
    (25, True)
    """

    def _set_reduction(self, model) -> None:
        """The model, its mesh and the reduction ``q = q_p + T d`` as the kernels take them
        (CSR arrays of ``T``, band widths, element dofs and lengths, the length scale)."""
        self.model = model
        mesh = model.mesh
        self.mesh = mesh
        self.reduction = red = _build_reduction(model)
        T = red.T
        self._T_t = T.T.tocsr()
        self.indptr = T.indptr.astype(np.int64)
        self.indices = T.indices.astype(np.int64)
        self.data = T.data.astype(float)
        self.q_p = np.ascontiguousarray(red.q_p)
        self.n = T.shape[1]
        self.kl = red.kl
        self.ku = red.ku
        self.edofs = np.ascontiguousarray(mesh.element_dofs.astype(np.int64))
        self.lens = np.ascontiguousarray(mesh.element_lengths, dtype=float)
        self.length = float(max(mesh.x[-1] - mesh.x[0], np.ptp(mesh.r, axis=0).max()))
        # T^T T is diagonal when no row of T couples two columns (the usual case: single
        # fixed or tied coordinates); project is then a scaled T^T
        if np.all(np.diff(T.indptr) <= 1):
            self._diag_normal = np.bincount(T.indices, weights=T.data**2, minlength=self.n)
        else:
            TtT = (T.T @ T).tocsr()
            diag = TtT.diagonal()
            self._diag_normal = diag if abs(TtT - sps.diags(diag)).max() == 0 else None

    def __init__(self, model):
        from ancf import forces
        from ancf.model import Model

        if not isinstance(model, Model):
            raise ParameterError(f"System needs an ancf.Model, got {type(model).__name__}")
        self._set_reduction(model)
        mesh = model.mesh
        el = mesh.element
        sec = model.section
        xb, wb = model.bending_quadrature
        if model.relative_strain:
            eps0, kap0 = forces._strains_of(model, self.edofs, mesh.q)
        else:
            eps0 = np.zeros((mesh.n_elements, model.axial_points.size))
            kap0 = np.zeros((mesh.n_elements, xb.size, 3))
        self.elastic = ElasticCable(
            kernel=el.kernel, lorders=el.function_length_orders(),
            tables=(el.shape_functions(model.axial_points, 1.0, 1), el.shape_functions(xb, 1.0, 1),
                    el.shape_functions(xb, 1.0, 2)),
            xa=model.axial_points,
            Ga=model.axial_gram, diagonal=model.axial_diagonal, xb=xb, wb=wb, EA=sec.EA,
            EI=sec.EI, eps0=eps0, kap0=kap0, damping_axial=sec.damping_axial,
            damping_bending=sec.damping_bending,
        )
        self.joints = model.kink_joints
        self.dead = DeadLoads(forces._dead_loads(model))
        slope = 3 * el.vector_index("r_x")
        k = mesh.dofs_per_node
        md = np.array([[i * k + slope + c for c in range(3)] for i, _ in model.end_moments],
                      dtype=np.int64).reshape(-1, 3)
        mM = np.array([M for _, M in model.end_moments], dtype=float).reshape(-1, 3)
        self.moments = EndMoments(md, mM)
        self.contributions = [self.elastic, self.joints, self.dead, self.moments]
        self.F_dead_r = self.reduce(self.dead.F)
        self._mass_e = None
        self._mass_band = None
        self._no_vel = np.zeros(0)

    # ------------------------------------------------------------ coordinates
    def expand(self, d: ArrayLike) -> NDArray[np.float64]:
        """Full coordinates ``q = q_p + T d`` (n_dofs,)."""
        return self.reduction.T @ np.asarray(d, dtype=float) + self.q_p

    def reduce(self, f: ArrayLike) -> NDArray[np.float64]:
        """Reduced vector ``T^T f`` (n_free,) of a full one (n_dofs,)."""
        return self._T_t @ np.asarray(f, dtype=float)

    def project(self, q: ArrayLike) -> NDArray[np.float64]:
        """Free coordinates ``d`` nearest to ``q`` (least squares; exact when ``q`` satisfies
        the constraints)."""
        if self._diag_normal is not None:
            return self.reduce(np.asarray(q, dtype=float) - self.q_p) / self._diag_normal
        return self.reduction.project(q)

    # ------------------------------------------------------------ residual and tangent
    def band(self) -> NDArray[np.float64]:
        """A zero band matrix (2 kl + ku + 1, n_free), Fortran order."""
        return np.zeros((2 * self.kl + self.ku + 1, self.n), order="F")

    def _plain(self, prune: bool) -> bool:
        """True when the kernels get None for the kink joints, the end moments and the
        velocities (``prune`` and a cable model with none of them): they then leave that code
        out, so the first static solve of a plain model compiles only what it needs. Every
        other call passes arrays (empty where absent): one specialisation of the kernels then
        serves every other cable model, static or dynamic."""
        return prune and not len(self.joints) and not len(self.moments)

    def _args(self, prune: bool = True):
        """The kernel arguments of the model (:func:`ancf._kernels._system_eval`), the kink
        joints and end moments None when :meth:`_plain`."""
        e, j, m = self.elastic, self.joints, self.moments
        plain = self._plain(prune)
        # a diagonal axial rule passes None for the Gram flag: the kernels prune the
        # general-Gram branch before typing (see ancf._kernels._cable_element)
        gram = None if e.diagonal else True
        return (self.q_p, self.indptr, self.indices, self.data, self.edofs, self.lens, e.kernel,
                e.lorders, e.tables, e.xa, e.Ga, gram, e.xb, e.wb, e.EA, e.EI, e.eps0, e.kap0,
                None if plain else j.dofs, j.rotations, j.stiffness,
                None if plain else m.dofs, m.moments, self.F_dead_r)

    def _velocities(self, v: ArrayLike | None, prune: bool = True):
        """The velocity argument of :func:`ancf._kernels._system_eval`: ``v`` as a contiguous
        array; without velocities None when :meth:`_plain` (the damping code is left out),
        else an empty array."""
        if v is not None:
            return np.ascontiguousarray(v, dtype=float)
        return None if self._plain(prune) else _NO_VELOCITY

    def _beam_args(self):
        """The beam element data ``(bs, bc)`` of :func:`ancf._kernels._system_eval`: None
        for a cable (``ancf.beam.BeamSystem`` gives its own)."""
        return None, None

    def evaluate(self, d: ArrayLike, lam: float = 1.0, jac: bool = True, v: ArrayLike | None = None,
                 cfac: float = 0.0):
        """Residual ``T^T (f_int + C v - lam (F + Q))`` and its band tangent at ``q_p + T d``.

        Parameters
        ----------
        d : (n_free,) or (n_dofs,) float
            Free coordinates (full coordinates are projected first).
        lam : float
            Load factor of the dead loads and end moments.
        jac : bool
            Also the tangent ``T^T (K + cfac C - lam dQ/dq) T`` in band storage.
        v : (n_free,) float, optional
            Free velocities for the strain-rate damping ``C v``.
        cfac : float
            Factor of the damping matrix in the tangent.

        Returns
        -------
        r : (n_free,) float
        ab : (2 kl + ku + 1, n_free) float or None
        U : float
            Strain energy (elements and kink joints).
        q : (n_dofs,) float
        """
        d = np.asarray(d, dtype=float)
        if d.size == self.q_p.size and d.size != self.n:  # full coordinates given
            d = self.project(d)
        q = np.empty(self.q_p.size)
        r = np.empty(self.n)
        # the unused band of a residual-only call is (2, 2), not (1, 1): numba types an array
        # that is both C- and F-contiguous as C, which would compile a second kernel
        ab = self.band() if jac else np.zeros((2, 2), order="F")
        e = self.elastic
        prune = v is None  # with velocities: the specialisation of the time loop
        vd = self._velocities(v, prune)
        U = _kernels._system_eval(np.ascontiguousarray(d), float(lam), *self._args(prune),
                                  bool(jac), self.kl, self.ku, q, r, ab, vd, e.damping_axial,
                                  e.damping_bending, float(cfac), 0, 0.0, 0.0, 0.0,
                                  _NO_HISTORY, _NO_INFO, *self._beam_args())
        return r, (ab if jac else None), float(U), q

    def residual(self, d: ArrayLike, lam: float = 1.0) -> NDArray[np.float64]:
        """Reduced residual ``T^T (f_int(q) - lam (F + Q(q)))`` (n_free,)."""
        return self.evaluate(d, lam, jac=False)[0]

    def tangent(self, d: ArrayLike, lam: float = 1.0) -> sps.csc_matrix:
        """Reduced tangent ``T^T (K - lam dQ/dq) T`` as a sparse (n_free, n_free) matrix."""
        return self.band_to_sparse(self.evaluate(d, lam, jac=True)[1])

    def strain_energy(self, d: ArrayLike) -> float:
        """Strain energy ``U`` [J] at ``q_p + T d`` (elements and kink joints)."""
        return self.evaluate(d, 0.0, jac=False)[2]

    # ------------------------------------------------------------ mass
    def element_mass(self) -> NDArray[np.float64]:
        """Consistent element mass matrices ``rho A int N^T N dx`` (ne, nd, nd), exact."""
        if self._mass_e is None:
            mesh = self.mesh
            L = mesh.element_lengths
            M1 = mesh.element.mass_integrals(1.0)
            k = mesh.element.function_length_orders()
            Me = M1[None] * L[:, None, None] ** (1.0 + k[:, None] + k[None, :])[None]
            Me = self.model.section.rhoA * Me
            nf = M1.shape[0]
            self._mass_e = np.ascontiguousarray(
                np.einsum("eij,ab->eiajb", Me, np.eye(3)).reshape(L.size, 3 * nf, 3 * nf))
        return self._mass_e

    def mass_band(self) -> NDArray[np.float64]:
        """Reduced mass ``T^T M T`` in band storage (a new array each call)."""
        if self._mass_band is None:
            ab = self.band()
            _kernels._reduce_banded(self.element_mass(), self.edofs, self.indptr, self.indices,
                                    self.data, self.kl, self.ku, ab)
            self._mass_band = ab
        return self._mass_band.copy(order="F")

    def mass(self) -> sps.csc_matrix:
        """Reduced mass ``T^T M T`` as a sparse (n_free, n_free) matrix."""
        return self.band_to_sparse(self.mass_band())

    # ------------------------------------------------------------ linear algebra
    def factor_solve(self, ab: NDArray[np.float64], rhs: ArrayLike) -> NDArray[np.float64]:
        """Solve ``A x = rhs`` for a band matrix ``ab`` (overwritten by its LU factors)."""
        ipiv = np.empty(self.n, dtype=np.int64)
        info = _kernels._band_lu(ab, self.kl, self.ku, ipiv)
        if info != 0:
            raise np.linalg.LinAlgError(f"singular matrix (zero pivot {int(info)})")
        x = np.array(rhs, dtype=float)
        _kernels._band_lu_solve(ab, self.kl, self.ku, ipiv, x)
        return x

    def band_to_sparse(self, ab: NDArray[np.float64]) -> sps.csc_matrix:
        """A band matrix as a sparse (n_free, n_free) matrix."""
        kl, ku = self.kl, self.ku
        rows = np.arange(kl, 2 * kl + ku + 1)
        offsets = kl + ku - rows
        return sps.dia_matrix((ab[kl:], offsets), shape=(self.n, self.n)).tocsc()

    def __repr__(self) -> str:
        return (f"System({self.n} free coordinates, band {self.kl}/{self.ku}, "
                f"{len(self.joints)} kink joints, {len(self.moments)} end moments)")


def as_system(model_or_system) -> System:
    """The System of a Model (its cached ``model.system()``) or the System itself."""
    if isinstance(model_or_system, System):
        return model_or_system
    from ancf.model import Model

    if isinstance(model_or_system, Model):
        return model_or_system.system()
    raise ParameterError(f"expected an ancf.Model or ancf.System, got {type(model_or_system).__name__}")


# ------------------------------------------------------------------ reduction
def _build_reduction(model):
    """The exact elimination ``q = q_p + T d`` of joints, C2 links and constraints (see
    :meth:`ancf.Model.reduction`)."""
    from ancf.model import Reduction

    n = model.mesh.n_dofs
    identity = not model.c2 and model.mesh.joints.size == 0  # B0 = I: skip it
    if identity:
        ar = np.arange(n + 1, dtype=np.int64)
        B0r = (ar, ar[:-1], np.ones(n))
        n0 = n
    else:
        B0 = model.base_basis()
        B0r = (B0.indptr, B0.indices, B0.data)
        n0 = B0.shape[1]
    d_p = np.zeros(n0)
    new_cols: list[tuple[float, NDArray, NDArray]] = []  # (position key, rows, values)
    touched = np.zeros(0, dtype=np.int64)
    constraints = model.constraints
    if constraints:
        # each constraint row c . q[dofs] = g becomes a sparse row over the columns of B0
        rows = []
        for dofs, coef, val in constraints:
            acc: dict[int, float] = {}
            for dof, cf in zip(dofs.tolist(), coef.tolist()):
                for p in range(B0r[0][dof], B0r[0][dof + 1]):
                    c = int(B0r[1][p])
                    acc[c] = acc.get(c, 0.0) + cf * float(B0r[2][p])
            acc = {c: v for c, v in acc.items() if v != 0.0}
            rows.append((np.array(sorted(acc), dtype=np.int64),
                         np.array([acc[c] for c in sorted(acc)]), val))
        touched = np.unique(np.concatenate([c for c, _, _ in rows]))
        # connected groups of rows sharing columns (union-find over the few rows)
        parent = list(range(len(rows)))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        owner: dict[int, int] = {}
        for k, (cols, _, _) in enumerate(rows):
            for c in cols.tolist():
                if c in owner:
                    a, b = find(k), find(owner[c])
                    if a != b:
                        parent[a] = b
                else:
                    owner[c] = k
        groups: dict[int, list[int]] = {}
        for k in range(len(rows)):
            groups.setdefault(find(k), []).append(k)
        for members in groups.values():
            if len(members) == 1 and rows[members[0]][0].size == 1:  # one coordinate fixed
                c0, a0, g0 = rows[members[0]]
                d_p[c0[0]] = g0 / a0[0]
                continue
            cols = np.unique(np.concatenate([rows[k][0] for k in members]))
            pos = {c: j for j, c in enumerate(cols.tolist())}
            As = np.zeros((len(members), cols.size))
            gs = np.array([rows[k][2] for k in members])
            for i, k in enumerate(members):
                for c, v in zip(rows[k][0].tolist(), rows[k][1].tolist()):
                    As[i, pos[c]] += v
            U, sv, Vt = np.linalg.svd(As)
            tol = max(As.shape) * np.finfo(float).eps * (sv[0] if sv.size else 1.0)
            rank = int((sv > tol).sum())
            xs = Vt[:rank].T @ ((U[:, :rank].T @ gs) / sv[:rank])
            if np.linalg.norm(As @ xs - gs) > 1e-9 * (1.0 + np.linalg.norm(gs)):
                raise ParameterError(
                    f"conflicting constraints on coordinates {cols.tolist()} (e.g. a node both "
                    "fixed at two different values)"
                )
            d_p[cols] = xs
            N = Vt[rank:].T
            N = np.where(np.abs(N) < 1e-14, 0.0, N)
            for k in range(N.shape[1]):
                col = N[:, k]
                j = int(np.argmax(np.abs(col)))
                col = col * np.sign(col[j])
                nz = np.flatnonzero(col)
                new_cols.append((float(cols[0]) + 1e-3 * (k + 1), cols[nz], col[nz]))
    untouched = np.setdiff1d(np.arange(n0), touched)
    # T0 with columns ordered by position so that the band structure survives
    keys = np.concatenate([untouched.astype(float), np.array([k for k, _, _ in new_cols])])
    order = np.argsort(keys, kind="stable")
    newpos = np.empty(keys.size, dtype=np.int64)
    newpos[order] = np.arange(keys.size)
    r_i = np.concatenate([untouched] + [r for _, r, _ in new_cols])
    c_i = np.concatenate([newpos[: untouched.size]] + [
        np.full(r.size, newpos[untouched.size + m]) for m, (_, r, _) in enumerate(new_cols)
    ]).astype(np.int64)
    v_i = np.concatenate([np.ones(untouched.size)] + [v for _, _, v in new_cols])
    # T0 in CSR straight from the triplets (rows of T0 are the columns of B0)
    o = np.lexsort((c_i, r_i))
    indptr = np.concatenate([[0], np.cumsum(np.bincount(r_i, minlength=n0))]).astype(np.int64)
    T0 = sps.csr_matrix((v_i[o], c_i[o], indptr), shape=(n0, keys.size))
    if identity:
        T, q_p = T0, d_p
    else:
        T = sps.csr_matrix(B0 @ T0)
        q_p = np.asarray(B0 @ d_p).ravel()
    T.eliminate_zeros()
    T.sort_indices()
    # bandwidth of T^T K T for element-local K (and the dofs coupled by joints and moments)
    ed = model.mesh.element_dofs
    cmin = np.full(n, np.iinfo(np.int64).max)
    cmax = np.full(n, -1)
    rows_of = np.repeat(np.arange(n), np.diff(T.indptr))
    if T.nnz:
        np.minimum.at(cmin, rows_of, T.indices)
        np.maximum.at(cmax, rows_of, T.indices)
    lo = cmin[ed].min(axis=1)
    hi = cmax[ed].max(axis=1)
    jd = model.kink_joints.dofs
    if jd.shape[0]:  # the kink joints couple the slopes of two nodes: in the band too
        lo = np.concatenate([lo, cmin[jd].min(axis=1)])
        hi = np.concatenate([hi, cmax[jd].max(axis=1)])
    ok = hi >= 0
    bw = int((hi[ok] - lo[ok]).max()) if ok.any() else 0
    return Reduction(T=T, q_p=q_p, kl=bw, ku=bw)
