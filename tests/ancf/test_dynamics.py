"""Generalised-alpha dynamics of cables (Chung & Hulbert 1993; Berzeri & Shabana 2000).

References: the exact harmonic motion of a linear mode (eigenpair from ``ancf.eigen``, checked
in test_eigen.py), conservation of total energy for ``rho_inf = 1`` (no numerical
dissipation), self-convergence in the time step with the integrator's order 2, and the
flexible pendulum of Berzeri & Shabana (published only as plots: energy and convergence checks).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ancf
from ancf.errors import ConvergenceError, ParameterError


def _pendulum(n=4, E=1e6):
    s = ancf.Section(E=E, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    return ancf.Model(ancf.CableMesh.straight(1.0, n), s).pin(0).gravity((0.0, -9.81, 0.0))


@pytest.mark.parametrize("rho_inf", [1.0, 0.6])
def test_linear_mode_oscillates_harmonically_second_order(rho_inf):
    """A small first-mode displacement of a clamped cable follows A phi cos(omega t); the error
    at t = 1 s falls with order 2 in the step."""
    s = ancf.Section(E=1e7, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    model = ancf.Model(ancf.CableMesh.straight(1.0, 6), s).clamp(0)
    omega, phi = ancf.eigen(model, 1)
    amp = 1e-6 * phi[:, 0] / np.abs(phi[:, 0]).max()
    dts = np.array([1e-2, 5e-3, 2.5e-3])
    errs = []
    for dt in dts:
        res = ancf.solve_dynamic(model, 1.0, dt, rho_inf=rho_inf, q0=model.mesh.q + amp, stride=1000)
        exact = model.mesh.q + amp * np.cos(omega[0] * res.t[-1])
        errs.append(np.abs(res.q[-1] - exact).max() / 1e-6)
    p = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert 1.9 < p < 2.1, errs
    assert errs[-1] < 1e-5


def test_pendulum_energy_conserved_with_rho_one():
    """Pinned cable released horizontally under gravity, rho_inf = 1: the total energy
    (kinetic + strain + gravity) drifts by less than 2e-5 of the potential energy released
    over 0.5 s, and the drift falls with order 2 in the step; rho_inf = 0.5 dissipates."""
    model = _pendulum()
    drifts = []
    dts = np.array([2e-3, 1e-3, 5e-4])
    for dt in dts:
        res = ancf.solve_dynamic(model, 0.5, dt, rho_inf=1.0, stride=5)
        released = res.potential[0] - res.potential.min()
        assert released > 0.5 * 0.05**2 * 4000 * 9.81 * 0.3  # it really swings
        drifts.append(np.abs(res.total - res.total[0]).max() / released)
    assert drifts[1] < 2e-5, drifts
    p = np.polyfit(np.log(dts), np.log(drifts), 1)[0]
    assert 1.7 < p < 2.3, drifts
    damped = ancf.solve_dynamic(model, 0.5, 2e-3, rho_inf=0.5, stride=5)
    assert damped.total[-1] < damped.total[0] - 3 * drifts[-1] * released


def test_pendulum_converges_in_time_step_with_order_two():
    """Self-convergence of the nonlinear swing: nodal positions at t = 0.4 s against
    dt = 1.25e-4 s (the steps resolve the highest mode of the 4-element mesh, 243 rad/s)."""
    model = _pendulum()
    ref = ancf.solve_dynamic(model, 0.4, 1.25e-4, rho_inf=1.0, stride=10**6)
    dts = np.array([2e-3, 1e-3, 5e-4])
    errs = [np.abs((ancf.solve_dynamic(model, 0.4, dt, rho_inf=1.0, stride=10**6).q[-1]
                    - ref.q[-1]).reshape(-1, 6)[:, :3]).max() for dt in dts]  # nodal positions
    p = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert 1.75 < p < 2.25, errs
    assert errs[-1] < 2e-5


def test_flexible_pendulum_berzeri_shabana():
    """Berzeri & Shabana: L = 1.2, A = 0.0018, I = 1.215e-8, rho = 5540, E = 0.7e6, pinned, released
    horizontally. Published as plots only: energy is conserved (rho_inf = 1) to 1e-4 of the
    released energy and the cable stretches visibly (tip below the rigid-pendulum reach)."""
    s = ancf.Section(E=0.7e6, A=0.0018, I=1.215e-8, rho=5540.0)
    model = ancf.Model(ancf.CableMesh.straight(1.2, 8), s).pin(0).gravity((0.0, -9.81, 0.0))
    res = ancf.solve_dynamic(model, 0.5, 1e-3, rho_inf=1.0, stride=10)
    released = res.potential[0] - res.potential.min()
    assert np.abs(res.total - res.total[0]).max() < 1e-4 * released
    assert np.linalg.norm(res.mesh(-1).r[-1]) > 1.2 * 1.005
    # outputs: first and last states always stored, stride respected
    assert res.t[0] == 0.0 and res.t[-1] == pytest.approx(0.5) and res.t.size == 51
    assert res.q.shape == (51, model.mesh.n_dofs) and res.iterations.size == 500


def test_c2_and_cable5_pendulums_conserve_energy():
    for kw in ({"order": 5}, {"c2": True}):
        s = ancf.Section(E=1e6, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
        mesh = ancf.CableMesh.straight(1.0, 4, order=kw.pop("order", 3))
        model = ancf.Model(mesh, s, **kw).pin(0).gravity((0.0, -9.81, 0.0))
        res = ancf.solve_dynamic(model, 0.3, 1e-3, rho_inf=1.0, stride=10)
        released = res.potential[0] - res.potential.min()
        assert np.abs(res.total - res.total[0]).max() < 1e-4 * released


def test_dynamic_bad_input():
    model = _pendulum()
    with pytest.raises(ParameterError, match="rho_inf"):
        ancf.solve_dynamic(model, 1.0, 1e-3, rho_inf=1.5)
    with pytest.raises(ParameterError, match="dt"):
        ancf.solve_dynamic(model, 1.0, -1e-3)
    with pytest.raises(ParameterError, match="stride"):
        ancf.solve_dynamic(model, 1.0, 1e-3, stride=0)
    massless = ancf.Model(ancf.CableMesh.straight(1.0, 2), ancf.Section(E=1.0, A=1.0, I=1.0)).pin(0)
    with pytest.raises(ParameterError, match="density"):
        ancf.solve_dynamic(massless, 1.0, 1e-3)
    # NaN or misshapen initial states, non-numeric or non-finite times: ParameterError naming them
    q_nan = model.mesh.q.copy()
    q_nan[7] = np.nan
    with pytest.raises(ParameterError, match=r"q0\[7\] = nan"):
        ancf.solve_dynamic(model, 0.01, 1e-3, q0=q_nan)
    with pytest.raises(ParameterError, match=r"v0 must have shape"):
        ancf.solve_dynamic(model, 0.01, 1e-3, v0=np.zeros(5))
    for bad in ("a", float("nan"), float("inf"), 0.0, -1.0):
        with pytest.raises(ParameterError, match="t_end"):
            ancf.solve_dynamic(model, bad, 1e-3)
        with pytest.raises(ParameterError, match="dt"):
            ancf.solve_dynamic(model, 0.01, bad)
    with pytest.raises(ParameterError, match="max_iter"):
        ancf.solve_dynamic(model, 0.01, 1e-3, max_iter=0)


def test_end_moment_dynamics_conserves_energy_with_moment_potential():
    """A planar tip moment M (conservative in the plane, potential -M theta_tip) applied at
    t = 0 to a clamped cable: kinetic + strain - M theta_tip is conserved with rho_inf = 1
    (the end-moment contribution, configuration-dependent with a non-symmetric tangent, in the
    numba time loop)."""
    s = ancf.Section(E=1e6, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    M = 0.5 * np.pi * s.EI
    model = ancf.Model(ancf.CableMesh.straight(1.0, 4), s).clamp(0).end_moment(-1, (0.0, 0.0, M))
    res = ancf.solve_dynamic(model, 0.3, 5e-4, rho_inf=1.0, stride=20)
    tx, ty = res.q[:, -3], res.q[:, -2]
    theta = np.unwrap(np.arctan2(ty, tx))
    E = res.kinetic + res.strain - M * theta
    swing = np.ptp(res.strain)
    assert swing > 0.1 * M
    assert np.abs(E - E[0]).max() < 1e-4 * swing


def test_bending_damping_gives_modal_damping_ratio():
    """Strain-rate bending damping d_K: about a straight state C = (d_K / EI) K_bending, so a
    mode decays with zeta = d_K omega / (2 EI); the first mode then follows the exact damped
    oscillator exp(-zeta w t) (cos w_d t + zeta / sqrt(1 - zeta^2) sin w_d t)."""
    s = ancf.Section(E=1e7, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    omega, phi = ancf.eigen(ancf.Model(ancf.CableMesh.straight(1.0, 6), s).clamp(0), 1)
    zeta = 0.02
    sd = s.replace(damping_bending=2 * zeta * s.EI / omega[0], damping_axial=1e-3 * s.EA / omega[0])
    model = ancf.Model(ancf.CableMesh.straight(1.0, 6), sd).clamp(0)
    amp = 1e-6 * phi[:, 0] / np.abs(phi[:, 0]).max()
    T = 2 * np.pi / omega[0]
    res = ancf.solve_dynamic(model, 4 * T, T / 400, rho_inf=1.0, q0=model.mesh.q + amp, stride=100)
    j = int(np.argmax(np.abs(amp)))
    x = (res.q[:, j] - model.mesh.q[j]) / amp[j]
    wd = omega[0] * np.sqrt(1 - zeta**2)
    exact = np.exp(-zeta * omega[0] * res.t) * (np.cos(wd * res.t)
                                                + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * res.t))
    assert np.abs(x - exact).max() < 1e-3
    assert x[-1] < 0.65  # really damped (undamped: 1)


def test_damped_start_with_velocity_converges_with_order_two():
    """The initial acceleration balances the damping force of the initial velocity too
    (``M a0 = F - f_int(q0) - C(q0) v0``): a damped cable launched with a small first-mode
    velocity follows the exact damped oscillator, ``v(t) = v0 exp(-zeta w t) (cos w_d t -
    zeta / sqrt(1 - zeta^2) sin w_d t)``, with an error of order 2 in the step at
    rho_inf = 0.8 (an acceleration without ``C v0`` leaves an error of order 1)."""
    s = ancf.Section(E=1e7, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    omega, phi = ancf.eigen(ancf.Model(ancf.CableMesh.straight(1.0, 6), s).clamp(0), 1)
    w, zeta = omega[0], 0.1
    model = ancf.Model(ancf.CableMesh.straight(1.0, 6),
                       s.replace(damping_bending=2 * zeta * s.EI / w)).clamp(0)
    v0 = 1e-6 * w * phi[:, 0] / np.abs(phi[:, 0]).max()
    j = int(np.argmax(np.abs(v0)))
    T = 2 * np.pi / w
    wd = w * np.sqrt(1 - zeta**2)
    ns = np.array([50, 100, 200])
    errs = []
    for n in ns:
        res = ancf.solve_dynamic(model, T, T / n, rho_inf=0.8, v0=v0, tol=1e-14)
        exact = np.exp(-zeta * w * res.t) * (np.cos(wd * res.t)
                                             - zeta / np.sqrt(1 - zeta**2) * np.sin(wd * res.t))
        errs.append(np.abs(res.v[:, j] / v0[j] - exact).max())
    p = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    assert 1.85 < p < 2.15, errs
    assert errs[-1] < 3e-4


def test_modified_newton_matches_full_newton():
    """Modified Newton (iteration matrix kept across steps) reaches the same states as full
    Newton to a tight tolerance with far fewer Jacobians."""
    model = _pendulum(n=6, E=1e7)
    full = ancf.solve_dynamic(model, 0.2, 1e-3, rho_inf=0.8, stride=50, tol=1e-12, newton="full")
    mod = ancf.solve_dynamic(model, 0.2, 1e-3, rho_inf=0.8, stride=50, tol=1e-12, newton="modified")
    default = ancf.solve_dynamic(model, 0.2, 1e-3, rho_inf=0.8, stride=50, tol=1e-12)
    assert default.jacobians == mod.jacobians  # modified Newton is the default
    assert np.abs(mod.q - full.q).max() < 1e-8
    assert full.jacobians == full.iterations.sum()
    assert mod.jacobians < 0.5 * full.jacobians
    with pytest.raises(ParameterError, match="newton"):
        ancf.solve_dynamic(model, 0.1, 1e-3, newton="quasi")


def _pendulum_stretch(**kw):
    """Berzeri & Shabana pendulum, 8 elements, 1 s, dt = 1e-3, rho_inf = 1: |r'| over the
    cable (121 points) at every 10th step, and the energy drift relative to the released."""
    s = ancf.Section(E=0.7e6, A=0.0018, I=1.215e-8, rho=5540.0)
    mesh = ancf.CableMesh.straight(1.2, 8, order=kw.pop("order", 3))
    model = ancf.Model(mesh, s, **kw).pin(0).gravity((0.0, -9.81, 0.0))
    res = ancf.solve_dynamic(model, 1.0, 1e-3, rho_inf=1.0, stride=10)
    xs = np.linspace(0.0, 1.2, 121)
    st = np.array([np.linalg.norm(res.mesh(i).evaluate(xs, 1), axis=1) for i in range(res.t.size)])
    released = res.potential[0] - res.potential.min()
    return st, np.abs(res.total - res.total[0]).max() / released


def test_c2_flexible_pendulum_stretch_matches_cable5():
    """Berzeri-Shabana pendulum, c2=True: the largest stretch max |r'| over cable and time is within
    3 % of Cable5's (measured 1.439 and 1.430), the field is smooth like Cable5's (1st
    percentile of |r'| over cable and time 0.86, Cable5 0.95; largest second difference along
    the cable 0.12, Cable5 0.23; only the free tip's whip dips lower, in every element type)
    and the energy drifts by less than 1e-3 of the released energy. The former nodal C2 rule
    oscillated between 0.007 and 3.65 along the cable (1st percentile 0.15, second
    difference 0.85)."""
    def rough(st):
        return np.abs(np.diff(st, 2, axis=1)).max()

    c2, drift = _pendulum_stretch(c2=True)
    c5, drift5 = _pendulum_stretch(order=5)
    assert drift < 1e-3 and drift5 < 1e-3
    assert abs(c2.max() / c5.max() - 1) < 0.03, (c2.max(), c5.max())
    assert np.percentile(c2, 1) > 0.8 and rough(c2) < 0.4, (np.percentile(c2, 1), rough(c2))
    old, _ = _pendulum_stretch(c2=True, axial_quadrature=("lobatto", 2), axial_blend=0.03)
    # the control: the hourglass this guards against fails all three
    assert old.max() > 2.0 and np.percentile(old, 1) < 0.5 and rough(old) > 0.6


def test_run_ends_exactly_at_t_end_when_dt_does_not_divide_it():
    """t_end = 0.1, dt = 0.03: ceil(0.1 / 0.03) = 4 equal steps of 0.025, ending at 0.1 (not 0.12);
    the states equal those of a run asked for dt = 0.025 directly (with and without an
    end-moment contribution)."""
    for moment in (False, True):
        model = _pendulum()
        if moment:  # a configuration-dependent load in the time loop
            model.end_moment(-1, (0.0, 0.0, 1e-3))
        res = ancf.solve_dynamic(model, 0.1, 0.03)
        assert res.t[-1] == 0.1 and res.iterations.size == 4
        assert_allclose(res.t, [0.0, 0.025, 0.05, 0.075, 0.1], rtol=0, atol=1e-15)
        assert res.dt == pytest.approx(0.025, rel=1e-15)
        ref_run = ancf.solve_dynamic(model, 0.1, 0.025)
        assert_allclose(res.q, ref_run.q, rtol=0, atol=1e-14)


def test_dynamic_convergence_error_reports_residual_on_both_paths():
    """A step that cannot converge (one Newton iteration, tight tolerance) raises
    ConvergenceError with the last residual and the step's residual history, with and without
    an end-moment contribution (here a zero one, which must not change the residual); both
    compute the same first-iteration residual |M a + f - F| = |f(q_0) - F| at step 1."""
    results = []
    for moment in (False, True):
        model = _pendulum()
        if moment:
            model.end_moment(-1, (0.0, 0.0, 0.0))
        with pytest.raises(ConvergenceError, match=r"step 1\b.*last residual") as exc:
            ancf.solve_dynamic(model, 0.1, 0.05, max_iter=1, tol=1e-14)
        e = exc.value
        assert e.residual is not None and np.isfinite(e.residual) and e.residual > 0
        assert len(e.history) == 1 and e.history[-1] == e.residual
        results.append(e.residual)
    assert_allclose(results[0], results[1], rtol=1e-10)


def test_rigid_joint_dynamics_equals_jointless_pendulum():
    """A pinned pendulum with a collinear C0 joint (rigid by default: slope tie in the
    reduction, so also on the numba generalised-alpha path) moves as the jointless one."""
    s = ancf.Section(E=1e6, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    x = np.array([0.0, 0.25, 0.5, 0.5, 0.75, 1.0])
    mesh = ancf.CableMesh(x, np.c_[x, 0 * x, 0 * x], np.tile([1.0, 0.0, 0.0], (6, 1)))
    jointed = ancf.Model(mesh, s).pin(0).gravity((0.0, -9.81, 0.0))
    smooth = _pendulum(4)
    a = ancf.solve_dynamic(jointed, 0.2, 2e-3)
    b = ancf.solve_dynamic(smooth, 0.2, 2e-3)
    assert_allclose(a.q[:, -6:-3], b.q[:, -6:-3], rtol=0, atol=1e-9)


def test_rigid_kink_joint_dynamics_both_paths_conserve_energy():
    """A pinned pendulum kinked 20 deg at its middle (rigid kink joint: direction penalty in the
    strain energy, exact for motion in the kink's plane) swinging in its plane under gravity:
    with and without a (zero) end-moment contribution the motion is the same, total energy (joint energy
    included) is conserved with rho_inf = 1 to the bound of the jointless pendulum test, and
    the joint angle stays at 20 deg (the kink is rigid in its plane)."""
    s = ancf.Section(E=1e7, A=0.05 * 0.05, I=0.05**4 / 12, rho=4000.0)
    x = np.array([0.0, 0.25, 0.5, 0.5, 0.75, 1.0])
    a = np.radians(20.0)
    t = np.tile([1.0, 0.0, 0.0], (6, 1))
    t[3:] = [np.cos(a), np.sin(a), 0.0]
    r = np.c_[x, 0 * x, 0 * x]
    r[3:] = r[2] + (x[3:, None] - 0.5) * t[3:]
    mesh = ancf.CableMesh(x, r, t)
    runs = []
    for moment in (False, True):
        model = ancf.Model(mesh, s).pin(0).gravity((0.0, -9.81, 0.0))
        if moment:
            model.end_moment(-1, (0.0, 0.0, 0.0))
        runs.append(ancf.solve_dynamic(model, 0.3, 1e-3, rho_inf=1.0))
    fast, slow = runs
    assert_allclose(fast.q, slow.q, rtol=0, atol=1e-9)
    released = fast.potential[0] - fast.potential.min()
    assert released > 0.1
    assert np.abs(fast.total - fast.total[0]).max() < 1e-4 * released
    aa, bb = fast.q[:, 15:18], fast.q[:, 21:24]
    ang = np.arccos(np.einsum("ij,ij->i", aa, bb) / np.linalg.norm(aa, axis=1) / np.linalg.norm(bb, axis=1))
    assert np.abs(ang - a).max() < 1e-3 * a


def test_too_many_steps_refused_before_allocating():
    """t_end / dt = 1e15 steps is refused at once (no 1e15-row arrays), naming the step count
    and the adjustable limit; a raised limit lets a longer run through."""
    import time

    model = _pendulum(2)
    t0 = time.perf_counter()
    with pytest.raises(ParameterError, match=r"1e\+15 time steps.*max_steps = 10000000"):
        ancf.solve_dynamic(model, t_end=1e6, dt=1e-9)
    assert time.perf_counter() - t0 < 5.0
    with pytest.raises(ParameterError, match="max_steps = 10"):
        ancf.solve_dynamic(model, t_end=0.011, dt=1e-3, max_steps=10)
    res = ancf.solve_dynamic(model, t_end=0.011, dt=1e-3, max_steps=11, stride=4)
    assert_allclose(res.t, [0.0, 0.004, 0.008, 0.011], rtol=0, atol=1e-15)
    with pytest.raises(ParameterError, match="max_steps"):
        ancf.solve_dynamic(model, t_end=0.01, dt=1e-3, max_steps=0)


def test_callback_streams_the_states_the_run_would_store():
    """callback(t, q, v) every 3rd step (and at the end) sees exactly the states a run storing
    every step keeps (the pieces carry the iteration matrix, so the runs are identical), with
    the times k * dt; it sees fresh arrays; bad callbacks are refused."""
    model = _pendulum(n=4, E=1e7)
    full = ancf.solve_dynamic(model, 0.02, 1e-3, stride=1)
    seen = []
    res = ancf.solve_dynamic(model, 0.02, 1e-3, stride=1000, callback_stride=3,
                             callback=lambda t, q, v: seen.append((t, q, v)))
    ts = np.array([t for t, _, _ in seen])
    steps = np.r_[np.arange(3, 20, 3), 20]
    assert_allclose(ts, steps * 1e-3, rtol=1e-14)
    assert_allclose(np.array([q for _, q, _ in seen]), full.q[steps], rtol=0, atol=1e-15)
    assert_allclose(np.array([v for _, _, v in seen]), full.v[steps], rtol=0, atol=1e-12)
    assert seen[0][1] is not seen[1][1]
    assert res.t.size == 2 and res.jacobians == full.jacobians
    with pytest.raises(ParameterError, match="callback"):
        ancf.solve_dynamic(model, 0.01, 1e-3, callback=3)
    with pytest.raises(ParameterError, match="callback_stride"):
        ancf.solve_dynamic(model, 0.01, 1e-3, callback=print, callback_stride=0)


@pytest.mark.parametrize("order", [3, 5])
def test_time_loop_residual_kernel_equals_system_residual(order):
    """The set-up-free residual of the modified-Newton iterations (ancf._kernels._cable_residual)
    equals System.residual (the general kernel) on a prestrained curved cable at a random
    configuration, to round-off."""
    from ancf import _kernels

    rng = np.random.default_rng(3)
    mesh = ancf.CableMesh.straight(2.0, 5, order=order)
    curved = mesh.with_q(mesh.q + 0.05 * rng.standard_normal(mesh.q.size))
    model = ancf.Model(curved, ancf.Section(E=2e9, A=1e-3, I=1e-7, rho=1000.0),
                       relative_strain=True).pin(0).gravity((0.0, -9.81, 0.0))
    s = ancf.System(model)
    e = s.elastic
    assert e.diagonal
    d = s.project(mesh.q + 0.05 * rng.standard_normal(mesh.q.size))
    ne, na, nb, nf = s.edofs.shape[0], e.xa.size, e.xb.size, e.lorders.size
    A1, B1, B2 = np.empty((ne, na, nf)), np.empty((ne, nb, nf)), np.empty((ne, nb, nf))
    wa, wbl = np.empty((ne, na)), np.empty((ne, nb))
    _kernels._cable_rule_tables(e.kernel, s.lens, e.xa, e.Ga, e.xb, e.wb, A1, B1, B2, wa, wbl)
    q, r = np.empty(s.q_p.size), np.empty(s.n)
    _kernels._cable_residual(d, s.q_p, s.indptr, s.indices, s.data, s.edofs, A1, B1, B2, wa, wbl,
                             e.EA, e.EI, e.eps0, e.kap0, s.F_dead_r, q, r, np.empty((nf, 3)))
    ref = s.residual(d)
    assert np.abs(ref).max() > 1e3  # far from equilibrium: a real comparison
    assert_allclose(r, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    assert_allclose(q, s.expand(d), rtol=0, atol=1e-15)


def test_fast_and_general_residual_paths_give_the_same_motion():
    """A pendulum with a zero end moment runs every residual through the general kernel; without
    it the modified-Newton iterations use the set-up-free kernel: the same motion to the
    Newton tolerance."""
    a = ancf.solve_dynamic(_pendulum(n=6, E=1e7), 0.1, 1e-3, stride=20, tol=1e-12)
    b = ancf.solve_dynamic(_pendulum(n=6, E=1e7).end_moment(-1, (0.0, 0.0, 0.0)), 0.1, 1e-3,
                           stride=20, tol=1e-12)
    assert a.jacobians < a.iterations.sum() / 2  # modified Newton: mostly residual iterations
    assert_allclose(a.q, b.q, rtol=0, atol=1e-10)


@pytest.mark.parametrize("tol", [1e-6, 1e-8])
def test_modified_newton_error_is_bounded_by_the_tolerance(tol):
    """Berzeri-Shabana pendulum (8 elements, 0.3 s): the modified-Newton run at ``tol`` stays
    within 10 tol L of a full-Newton run at 1e-12 (per-step errors below tol L, accumulated
    over 300 steps), forming the iteration matrix in at most a quarter of the steps."""
    s = ancf.Section(E=0.7e6, A=0.0018, I=1.215e-8, rho=5540.0)
    model = ancf.Model(ancf.CableMesh.straight(1.2, 8), s).pin(0).gravity((0.0, -9.81, 0.0))
    ref = ancf.solve_dynamic(model, 0.3, 1e-3, stride=300, tol=1e-12, newton="full")
    mod = ancf.solve_dynamic(model, 0.3, 1e-3, stride=300, tol=tol)
    err = np.abs(mod.q[-1] - ref.q[-1]).max()
    assert err < 10 * tol * 1.2, err
    assert err > 1e-3 * tol  # the tolerance matters: not a converged run in disguise
    assert mod.jacobians < 0.25 * mod.iterations.size


def test_modified_newton_retries_a_failed_step_with_full_newton():
    """max_iter = 3 at tol 1e-10: full Newton converges in every step of the Berzeri-Shabana
    pendulum; the kept matrix does not always, and those steps are retried from the predictor
    with full Newton (their iterations counted over both attempts, > 3), ending at the
    full-Newton states."""
    s = ancf.Section(E=0.7e6, A=0.0018, I=1.215e-8, rho=5540.0)
    model = ancf.Model(ancf.CableMesh.straight(1.2, 8), s).pin(0).gravity((0.0, -9.81, 0.0))
    full = ancf.solve_dynamic(model, 0.3, 1e-3, tol=1e-10, max_iter=3, newton="full", stride=300)
    mod = ancf.solve_dynamic(model, 0.3, 1e-3, tol=1e-10, max_iter=3, stride=300)
    assert full.iterations.max() <= 3
    assert (mod.iterations > 3).any()
    assert_allclose(mod.q[-1], full.q[-1], rtol=0, atol=1e-8)


def test_band_cholesky_solves_like_numpy_and_refuses_indefinite():
    """The banded Cholesky factor and solve of the time loop (ancf._kernels._band_chol) against
    numpy's dense solve on a random symmetric positive definite band matrix (band 5); an
    indefinite one is refused with the failing column."""
    from ancf import _kernels

    rng = np.random.default_rng(7)
    n, k = 30, 5
    A = np.zeros((n, n))
    for o in range(k + 1):
        v = rng.standard_normal(n - o)
        A += np.diag(v, o) + (np.diag(v, -o) if o else 0.0)
    A += (np.abs(A).sum(axis=1).max() + 1.0) * np.eye(n)  # diagonally dominant: definite
    ab = np.zeros((3 * k + 1, n), order="F")
    for j in range(n):
        for i in range(max(0, j - k), min(n, j + k + 1)):
            ab[2 * k + i - j, j] = A[i, j]
    b = rng.standard_normal(n)
    assert _kernels._band_chol(ab, k, k) == 0
    x = b.copy()
    _kernels._band_chol_solve(ab, k, k, x)
    assert_allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-14)
    # indefinite: the 9th diagonal entry made negative; the failed factorisation is undone
    A[8, 8] = -A[8, 8]
    ab2 = np.zeros((3 * k + 1, n), order="F")
    for j in range(n):
        for i in range(max(0, j - k), min(n, j + k + 1)):
            ab2[2 * k + i - j, j] = A[i, j]
    orig = ab2.copy(order="F")
    assert _kernels._band_chol(ab2, k, k) == 9
    _kernels._band_sym_restore(ab2, k, k, orig[2 * k].copy())
    assert_allclose(ab2, orig, rtol=0, atol=0)
