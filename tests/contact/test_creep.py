"""Tests of contact.creep: FASTSIM, Shen-Hedrick-Elkins, Polach, frames, Y/Q and Nadal."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact.creep import (
    CreepForces, fastsim, flexibilities, nadal_limit, polach, shen_hedrick_elkins, to_track,
    y_over_q,
)
from contact.errors import CreepError, LoadError, NoContactError
from contact.kalker import coefficients, linear_forces

G, NU = 8.2e10, 0.28


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1982)


def naive_fastsim(xi, eta, phi, a, b, N, mu, L1, L2, L3, nx, ny, elliptic):
    """Slow, obvious FASTSIM: element-centre tractions, one Python loop per element."""
    Fx = Fy = Mz = 0.0
    dy = 2 * b / ny
    for j in range(ny):
        y = -b + (j + 0.5) * dy
        ay = a * math.sqrt(1 - (y / b) ** 2)
        dx = 2 * ay / nx
        p = np.zeros(2)
        x_prev = ay
        for i in range(nx):
            x = ay - (i + 0.5) * dx
            h = x_prev - x
            xm = 0.5 * (x_prev + x)
            p = p - h * np.array([xi / L1 - phi * y / L3, eta / L2 + phi * xm / L3])
            r = max(0.0, 1 - (x / a) ** 2 - (y / b) ** 2)
            pn = 3 * N / (2 * math.pi * a * b) * math.sqrt(r) if elliptic else \
                2 * N / (math.pi * a * b) * r
            if np.linalg.norm(p) > mu * pn:
                p = p * mu * pn / np.linalg.norm(p)
            Fx += p[0] * dx * dy
            Fy += p[1] * dx * dy
            Mz += (x * p[1] - y * p[0]) * dx * dy
            x_prev = x
    return Fx, Fy, Mz


@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_kernel_matches_naive_reference(rng, bound):
    for _ in range(4):
        a, b = rng.uniform(2e-3, 9e-3, 2)
        N, mu = rng.uniform(1e4, 1e5), rng.uniform(0.1, 0.5)
        xi, eta = rng.uniform(-2e-3, 2e-3, 2)
        phi = rng.uniform(-1.0, 1.0)
        f = fastsim(xi, eta, phi, a, b, N, mu, G, NU, nx=13, ny=9, bound=bound,
                    flexibility="three")
        L1, L2, L3 = flexibilities(a, b, G, NU)
        ref = naive_fastsim(xi, eta, phi, a, b, N, mu, float(L1), float(L2), float(L3), 13, 9,
                            bound == "elliptic")
        assert_allclose([f.Fx, f.Fy, f.Mz], ref, rtol=1e-11, atol=1e-12 * N)


def test_vectorised_equals_scalar_calls(rng):
    xi = rng.uniform(-1e-3, 1e-3, (3, 4))
    eta = rng.uniform(-1e-3, 1e-3, (3, 4))
    phi = rng.uniform(-0.5, 0.5, (3, 1))
    f = fastsim(xi, eta, phi, 6e-3, 5e-3, 5e4, 0.3, nx=20)
    assert f.Fx.shape == (3, 4)
    for i in range(3):
        for j in range(4):
            s = fastsim(xi[i, j], eta[i, j], phi[i, 0], 6e-3, 5e-3, 5e4, 0.3, nx=20)
            assert_allclose([f.Fx[i, j], f.Fy[i, j], f.Mz[i, j]], [s.Fx, s.Fy, s.Mz], rtol=1e-14)


@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
@pytest.mark.parametrize("ratio", [0.3, 1.0, 2.0])
def test_linear_theory_at_small_creepage(bound, ratio):
    # Fx and Fy of FASTSIM with Kalker's three flexibilities tend to the linear theory
    a, b = 6e-3 * math.sqrt(ratio), 6e-3 / math.sqrt(ratio)
    xi, eta, phi = 1e-8, -2e-8, 3e-6
    f = fastsim(xi, eta, phi, a, b, 8e4, 0.3, G, NU, nx=400, bound=bound, flexibility="three")
    Fx, Fy, _ = linear_forces(xi, eta, phi, a, b, G, NU)
    assert_allclose(f.Fx, Fx, rtol=2e-3)
    assert_allclose(f.Fy, Fy, rtol=2e-3)
    # and the lateral part alone, to separate the spin term
    f = fastsim(0.0, 0.0, phi, a, b, 8e4, 0.3, G, NU, nx=400, bound=bound, flexibility="three")
    assert_allclose(f.Fy, linear_forces(0.0, 0.0, phi, a, b, G, NU)[1], rtol=2e-3)


# Pure longitudinal creep curve, Fx / (mu N) against xi (%): Eurosprinter case of Kalker /
# Vollebregt's CONTACT example "tractcurv" (FN = 106.7 kN, a = 6.304 mm, b = 12.61 mm,
# mu = 0.33, G = 82 GPa, nu = 0.28), its FASTSIM (parabolic bound) results.
TRACTCURV_XI = np.array([0.001, 0.04, 0.08, 0.12, 0.16, 0.20, 0.24, 0.28, 0.32, 0.36, 0.40,
                         0.60, 1.0]) / 100
TRACTCURV_FASTSIM = np.array([0.007126, 0.2577, 0.4653, 0.6281, 0.7521, 0.8433, 0.9075,
                              0.9505, 0.9770, 0.9915, 0.9978, 1.000, 1.000])


def test_tabulated_longitudinal_creep_curve():
    a, b, N, mu = 6.304e-3, 12.61e-3, 106.7e3, 0.33
    f = fastsim(TRACTCURV_XI, 0.0, 0.0, a, b, N, mu, G, NU, nx=100)
    r = -f.Fx / (mu * N)
    # the initial slopes differ by 3.1 % (table 0.007126 at 1e-5; Kalker's C11 gives 0.006923,
    # which FASTSIM reproduces): compare raw within 3.5 %, and the curve shape after matching
    # the initial slope within the table's 1 % tolerance
    assert_allclose(r[0], G * a * b * coefficients(a / b, NU).C11 * 1e-5 / (mu * N), rtol=2e-3)
    assert_allclose(r, TRACTCURV_FASTSIM, rtol=3.5e-2)
    s = TRACTCURV_FASTSIM[0] / r[0]
    f = fastsim(TRACTCURV_XI * s, 0.0, 0.0, a, b, N, mu, G, NU, nx=100)
    assert_allclose(-f.Fx / (mu * N), TRACTCURV_FASTSIM, rtol=5e-3)


def _carter_strips(xi, a, b, N, mu):
    """Carter's 2-D curve (Carter 1926) F' = mu N' (2k - k^2), k = xi/xi_c, summed over strips."""
    y = np.linspace(-b, b, 4001)[1:-1]
    w = np.sqrt(1 - (y / b) ** 2)
    p0 = 3 * N / (2 * np.pi * a * b)
    Np = np.pi / 2 * p0 * a * w**2  # 2-D Hertz load per unit width
    xc = 2 * (1 - NU) * mu * p0 * w / G  # saturation creepage of each strip
    k = np.minimum(np.asarray(xi)[..., None] / xc, 1.0)
    return np.trapezoid(mu * Np * (2 * k - k**2), y, axis=-1)


def test_long_strip_tends_to_carter():
    # a << b: each lateral strip rolls as Carter's cylinder. The initial slope and the
    # saturation agree exactly; in between FASTSIM (Winkler) and Shen-Hedrick-Elkins stay
    # within 6 % of the strip-summed Carter curve (the Winkler strip law is 1 - (1 - k)^3).
    a, b, N, mu = 4e-4, 2e-2, 1e5, 0.3
    xc = 2 * (1 - NU) * mu * 3 * N / (2 * np.pi * a * b) / G
    xi = np.array([0.005, 0.2, 0.5, 0.8, 1.2, 2.0]) * xc
    car = _carter_strips(xi, a, b, N, mu)
    f = fastsim(xi, 0.0, 0.0, a, b, N, mu, G, NU, nx=200)
    assert_allclose(-f.Fx[0], car[0], rtol=1e-2)
    assert_allclose(-f.Fx, car, rtol=6e-2)
    assert_allclose(-f.Fx[-1], mu * N, rtol=1e-3)
    s = shen_hedrick_elkins(xi, 0.0, 0.0, a, b, N, mu, G, NU)
    assert_allclose(-s.Fx, car, rtol=6e-2)


@pytest.mark.parametrize("bound, case, order", [
    ("parabolic", "spin", (0.8, 1.3)), ("elliptic", "spin", (0.8, 1.3)),
    ("parabolic", "longitudinal", (1.8, 2.6)), ("elliptic", "longitudinal", (1.3, 2.2)),
])
def test_grid_convergence_order(bound, case, order):
    a, b, N, mu = 8e-3, 4e-3, 8.2e4, 0.3
    cr = (0.0, -6.25e-4, 0.625) if case == "spin" else (1e-3, 0.0, 0.0)
    comp = "Fy" if case == "spin" else "Fx"
    ref = getattr(fastsim(*cr, a, b, N, mu, G, NU, nx=2560, bound=bound, flexibility="three"),
                  comp)
    ns = np.array([10, 20, 40, 80, 160])
    err = [abs(getattr(fastsim(*cr, a, b, N, mu, G, NU, nx=int(n), bound=bound,
                               flexibility="three"), comp) - ref)
           / abs(ref) for n in ns]
    p = np.polyfit(np.log(2 * a / ns), np.log(err), 1)[0]
    assert order[0] <= p <= order[1], (p, err)


@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_fastsim_saturates_at_mu_n(bound):
    N, mu = 6e4, 0.25
    L1, L2, _ = flexibilities(6e-3, 4e-3, G, NU)
    for cr in [(0.5, 0.0, 0.0), (0.0, -0.5, 0.0), (0.3, 0.4, 0.0)]:
        # three flexibilities: full slip along (xi/L1, eta/L2); blended (one flexibility at
        # saturation): along the creepage
        for flex, d in [("three", np.array([cr[0] / L1, cr[1] / L2])), ("blended", cr[:2])]:
            f = fastsim(*cr, 6e-3, 4e-3, N, mu, G, NU, nx=200, bound=bound, flexibility=flex)
            assert_allclose(f.resultant, mu * N, rtol=2e-3)
            d = -np.asarray(d, dtype=float) / np.hypot(*d)
            assert_allclose(np.array([f.Fx, f.Fy]) / f.resultant, d, atol=1e-6)


@pytest.mark.parametrize("bound, factor", [("parabolic", 8 / 15), ("elliptic", 3 * np.pi / 16)])
def test_full_slip_pure_spin_moment(bound, factor):
    # a = b, full sliding in pure spin: |Mz| = mu int p_n r dA, no net force
    a, N, mu = 5e-3, 5e4, 0.3
    f = fastsim(0.0, 0.0, 1e7, a, a, N, mu, G, NU, nx=400, bound=bound)
    assert_allclose(-f.Mz, factor * mu * N * a, rtol=1e-2)
    assert abs(f.Fy) < 5e-3 * mu * N
    assert abs(f.Fx) < 1e-9 * mu * N


def test_fastsim_symmetry():
    f1 = fastsim(1e-4, 3e-4, 0.2, 7e-3, 5e-3, 7e4, 0.3)
    f2 = fastsim(-1e-4, -3e-4, -0.2, 7e-3, 5e-3, 7e4, 0.3)
    assert_allclose([f1.Fx, f1.Fy, f1.Mz], [-f2.Fx, -f2.Fy, -f2.Mz], rtol=1e-12)


def test_blended_flexibilities_of_contact_example():
    # a = 8 mm, b = 4 mm, 82 kN, mu 0.3, eta = -6.25e-4, phi = 0.625 1/m: raw values
    # 5.000, 5.233, 4.079e-5 mm^3/N; CONTACT prints blended 4.937, 5.152, 4.090e-5 mm^3/N
    raw = flexibilities(8e-3, 4e-3, G, NU)
    assert_allclose(np.array(raw) * 1e9 * 1e5, [5.000, 5.233, 4.079], rtol=1e-3)
    bl = flexibilities(8e-3, 4e-3, G, NU, "blended", 0.0, -6.25e-4, 0.625, 8.2e4, 0.3)
    assert_allclose(np.array(bl) * 1e9 * 1e5, [4.937, 5.152, 4.090], rtol=1e-2)


def test_weighted_flexibility_is_the_kalker_mean():
    a, b, xi, eta, phi = 6e-3, 4e-3, 1e-3, 2e-3, 0.3
    L1, L2, L3 = flexibilities(a, b, G, NU)
    c = math.sqrt(a * b)
    L = (L1 * xi + L2 * eta + L3 * c * phi) / math.sqrt(xi**2 + eta**2 + (c * phi) ** 2)
    Lw = flexibilities(a, b, G, NU, "weighted", xi, eta, phi)
    assert_allclose(Lw, [L, L, L], rtol=1e-14)


def test_shen_hedrick_elkins():
    a, b, N, mu = 6e-3, 5e-3, 1e5, 0.3
    # small creepage: linear theory
    f = shen_hedrick_elkins(1e-9, 2e-9, 1e-6, a, b, N, mu, G, NU)
    lin = linear_forces(1e-9, 2e-9, 1e-6, a, b, G, NU)
    assert_allclose([f.Fx, f.Fy, f.Mz], lin, rtol=1e-6)
    # the Johnson-Vermeulen cubic in between, exactly mu N beyond beta = 3
    xi = np.array([1e-4, 5e-4, 1e-3, 1e-2])
    f = shen_hedrick_elkins(xi, 0.0, 0.0, a, b, N, mu, G, NU)
    beta = G * a * b * coefficients(a / b, NU).C11 * xi / (mu * N)
    ref = np.where(beta < 3, mu * N * (beta - beta**2 / 3 + beta**3 / 27), mu * N)
    assert_allclose(-f.Fx, ref, rtol=1e-13)
    assert beta[-1] > 3 and -f.Fx[-1] == pytest.approx(mu * N, rel=1e-15)


def test_polach():
    a, b, N, mu = 6e-3, 5e-3, 1e5, 0.3
    # small creepage: Kalker's linear forces, including the spin part of Fy
    for cr in [(1e-7, 0.0, 0.0), (0.0, 1e-7, 0.0), (0.0, 1e-8, 2e-5)]:
        f = polach(*cr, a, b, N, mu, G, NU)
        lin = linear_forces(*cr, a, b, G, NU)
        assert_allclose([f.Fx, f.Fy], lin[:2], rtol=2e-4, atol=1e-9)
    # combined creep: the resultant follows the combined coefficient C_j (Polach 1999, eq. 9)
    k = coefficients(a / b, NU)
    xi, eta = 3e-8, 5e-8
    s = math.hypot(xi, eta)
    f = polach(xi, eta, 0.0, a, b, N, mu, G, NU)
    assert_allclose(f.resultant, G * a * b * math.hypot(k.C11 * xi / s, k.C22 * eta / s) * s,
                    rtol=2e-4)
    # saturation at mu N for large creepage; pure spin gives a vanishing force at full slip
    f = polach(10.0, 0.0, 0.0, a, b, N, mu, G, NU)
    assert_allclose(-f.Fx, mu * N, rtol=1e-4)
    f = polach(0.0, 0.0, 1e5, a, b, N, mu, G, NU)
    assert abs(f.Fy) < 1e-3 * mu * N
    # reduction factors: initial slope (kA + kS)/2 of Kalker's
    f = polach(1e-8, 0.0, 0.0, a, b, N, mu, G, NU, kA=0.6, kS=0.2)
    assert_allclose(f.Fx, 0.4 * linear_forces(1e-8, 0, 0, a, b, G, NU)[0], rtol=1e-5)
    # falling friction: mu0 A at large slip speed
    f = polach(1.0, 0.0, 0.0, a, b, N, mu, G, NU, A=0.4, B=0.6, V=100.0)
    assert_allclose(-f.Fx, 0.4 * mu * N, rtol=1e-3)


def test_to_track_and_y_over_q_give_nadal(rng):
    # a flange contact at angle gamma, normal load N and the creep force saturated up the
    # flank (mu N): the lateral/vertical ratio is Nadal's limit (force balance, Nadal 1908)
    for gamma, mu in [(np.radians(70.0), 0.3), (np.radians(60.0), 0.5), (np.radians(75.0), 0.1)]:
        # contact frame in the track frame: t along x, normal tilted by gamma in the y-z plane
        n = np.array([0.0, -np.sin(gamma), np.cos(gamma)])  # pushes the wheel to -y and up
        t = np.array([1.0, 0.0, 0.0])
        frame = np.column_stack([t, np.cross(n, t), n])[None]
        N = 1e5
        f = CreepForces(np.array([0.0]), np.array([mu * N]), np.array([0.0]))
        F, M = to_track(f, [N], frame)
        ratio = -y_over_q(F)[0]
        assert_allclose(ratio, nadal_limit(gamma, mu), rtol=1e-13)
    # the values of the closed form (gamma = 70 deg, mu = 0.3 -> 1.3416)
    assert_allclose(nadal_limit(np.radians([70, 70, 72, 75]), [0.3, 0.36, 0.3, 0.3]),
                    [1.3416, 1.2003, 1.4442, 1.6192], atol=1e-4)


def test_to_track_rotates_forces(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    frames = np.stack([q, q.T])
    f = CreepForces(np.array([1.0, -2.0]), np.array([3.0, 0.5]), np.array([0.1, 0.2]))
    F, M = to_track(f, np.array([10.0, 20.0]), frames)
    for i in range(2):
        assert_allclose(F[i], frames[i] @ [f.Fx[i], f.Fy[i], [10.0, 20.0][i]], rtol=1e-14)
        assert_allclose(M[i], frames[i][:, 2] * f.Mz[i], rtol=1e-14)
    Y = y_over_q(np.array([[0, 1.0, 4.0], [0, 3.0, 4.0], [0, -1.0, 5.0]]), [1, 1, 0])
    assert_allclose(Y, [-0.2, 0.5], rtol=1e-14)


@pytest.mark.parametrize("kw, err, text", [
    (dict(mu=-0.1), LoadError, "-0.1"),
    (dict(N=-5.0), LoadError, "-5.0"),
    (dict(N=0.0), NoContactError, "N = 0.0"),
    (dict(a=0.0), NoContactError, "0.0"),
    (dict(xi=np.nan), CreepError, "nan"),
    (dict(phi=np.inf), CreepError, "inf"),
])
def test_bad_input(kw, err, text):
    args = dict(xi=1e-3, eta=0.0, phi=0.0, a=5e-3, b=5e-3, N=1e4, mu=0.3)
    args.update(kw)
    for law in (fastsim, shen_hedrick_elkins, polach):
        with pytest.raises(err, match=text):
            law(**args)


def test_no_friction_and_no_creepage_give_zero_forces():
    for law in (fastsim, shen_hedrick_elkins, polach):
        for cr, mu in [((1e-3, 1e-3, 0.1), 0.0), ((0.0, 0.0, 0.0), 0.3)]:
            f = law(*cr, 5e-3, 5e-3, 1e4, mu)
            assert_allclose([f.Fx, f.Fy, f.Mz], 0.0, atol=0.0)


@pytest.mark.parametrize("nx", [0, -3, 2.5, True])
def test_bad_grid(nx):
    with pytest.raises(CreepError, match="grid size"):
        fastsim(1e-3, 0, 0, 5e-3, 5e-3, 1e4, 0.3, nx=nx)


def test_bad_options():
    with pytest.raises(CreepError, match="bound"):
        fastsim(1e-3, 0, 0, 5e-3, 5e-3, 1e4, 0.3, bound="flat")
    with pytest.raises(CreepError, match="flexibility"):
        fastsim(1e-3, 0, 0, 5e-3, 5e-3, 1e4, 0.3, flexibility="two")
    with pytest.raises(CreepError, match="contact angle"):
        nadal_limit(np.radians(95.0), 0.3)
    with pytest.raises(LoadError, match="-0.2"):
        nadal_limit(1.0, -0.2)


def test_fastsim_cases_example(tmp_path):
    import importlib.util
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "fastsim_cases.py"
    spec = importlib.util.spec_from_file_location("fastsim_cases", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "fs.json"
    res = mod.main(json_path=str(out))
    data = json.loads(out.read_text())
    assert set(data) == {"parabolic_40", "elliptic_40", "parabolic_200", "elliptic_200"}
    # the 40 x 40 grid is within 1 % of the 200 x 200 one; the elliptic bound carries less
    for bound in ("parabolic", "elliptic"):
        assert_allclose(data[f"{bound}_40"], data[f"{bound}_200"], rtol=1e-2)
    assert abs(data["elliptic_200"]) < abs(data["parabolic_200"]) < 1.0
    # the linear theory (unsaturated) would exceed the friction limit here
    Fy_lin = linear_forces(0.0, -6.25e-4, 0.625, 8e-3, 4e-3, 82e9, 0.28)[1]
    assert Fy_lin / (0.3 * 82e3) < data["parabolic_200"] < 0
    assert_allclose(res["curve"]["fastsim_parabolic"], res["curve"]["published_fastsim"],
                    rtol=3.5e-2)


def test_contact_creep_equals_the_composition(rng):
    from contact.creep import contact_creep
    from contact.creepage import contact_frames, creepages

    m = 5
    P = rng.normal(size=(m, 3)) * 0.1 + [0, 0.75, 0]
    n = rng.normal(size=(m, 3)) * 0.3 + [0, 0, 1]
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    R = np.stack([q * np.sign(np.linalg.det(q))] * m)
    c, v, w = [0, 0.7, 0.46], [10.0, 0.1, 0.0], [0.01, 21.0, 0.03]
    a, b, N = rng.uniform(3e-3, 8e-3, m), rng.uniform(3e-3, 8e-3, m), rng.uniform(1e4, 9e4, m)
    for direction, flex, bound in [(1.0, "three", "parabolic"), (-1.0, "blended", "elliptic")]:
        fr, cr, f = contact_creep(P, n, R, c, v, w, a, b, N, 0.3, G, NU, nx=17, ny=11,
                                  bound=bound, flexibility=flex, direction=direction)
        F = contact_frames(n, R, direction)
        c2 = creepages(P, F, c, v, w)
        f2 = fastsim(c2.xi, c2.eta, c2.phi, a, b, N, 0.3, G, NU, nx=17, ny=11, bound=bound,
                     flexibility=flex)
        assert_allclose(fr, F, rtol=0, atol=1e-15)
        assert_allclose([cr.xi, cr.eta, cr.phi], [c2.xi, c2.eta, c2.phi], rtol=1e-14, atol=1e-16)
        assert_allclose([f.Fx, f.Fy, f.Mz], [f2.Fx, f2.Fy, f2.Mz], rtol=1e-13, atol=1e-9)
    with pytest.raises(CreepError, match="finite"):
        contact_creep(P, n, R, c, [np.nan, 0, 0], w, a, b, N, 0.3)
    with pytest.raises(LoadError, match="-0.3"):
        contact_creep(P, n, R, c, v, w, a, b, N, -0.3)
