"""FASTSIM and the tangential contact chain: timings against a naive numpy reference.

Run by hand: ``python benchmarks/bench_creep.py [--grid 40] [--wheelset-grid 20]
[--contacts 4] [--repeat 200] [--accuracy]``; prints numbers, asserts nothing.

1. FASTSIM alone on one Hertz ellipse (a = 8 mm, b = 4 mm, 82 kN, lateral creep + spin),
   ``grid x grid`` elements: the numba kernel, the validating public :func:`contact.creep.fastsim`
   and a naive numpy version of the same algorithm written here (vectorised over the strips,
   a Python loop along them), with the agreement of their results.
2. The tangential chain of one wheelset (``--contacts`` contact points, two per wheel by
   default): Hertz ellipses from curvatures, contact frames, creepages and FASTSIM
   ``wheelset-grid`` squared on every contact, against the same chain with the naive FASTSIM.
   The contact search itself is not part of this chain (it belongs to ``contact.search``).
3. The full wheelset evaluation (Manchester geometry: S1002 on UIC60 1:40, 3 mm shift,
   7.2 mrad yaw, about 10 kN per wheel, V = 2 m/s, mu = 0.3): contact search, Hertz, contact
   frames from each rail's profile frame, creepages and FASTSIM ``wheelset-grid`` squared on
   every contact in one call (:meth:`contact.equilibrium.ContactEvaluator.evaluate_creep`),
   at a given pitch rate (the multibody case) and with the free-rolling pitch rate solved,
   against a naive numpy version of the whole chain written here (brute-force locus search on
   a ``--naive-step`` grid, ``contact.hertz``, numpy frames and creepages, the naive FASTSIM).
4. With ``--accuracy``: FASTSIM's fitted grid-convergence orders, the pure longitudinal creep
   curve of CONTACT's "tractcurv" example against its published FASTSIM values, and a long
   strip against Carter's 2-D theory summed over strips.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import importlib.util
import os
from dataclasses import replace
from pathlib import Path

from contact import hertz
from contact._creep_kernels import _fastsim_all, _fastsim_one
from contact.equilibrium import CURVATURE_FLOOR, ContactEvaluator, Material, rigid_contact
from contact.kalker import coefficients
from contact.creep import contact_creep, fastsim, flexibilities
from contact.kalker import KALKER_TABLE
from contact.creepage import contact_frames, creepages, wheelset_velocity
from contact.hertz import combined_curvatures, ellipse

G, NU = 82e9, 0.28


def naive_fastsim(xi, eta, phi, a, b, N, mu, L1, L2, L3, nx, ny, elliptic):
    """FASTSIM in plain numpy: all strips at once, a Python loop over the elements."""
    dy = 2 * b / ny
    y = -b + (np.arange(ny) + 0.5) * dy
    s = 1 - (y / b) ** 2
    ay = a * np.sqrt(s)
    dx = 2 * ay / nx
    p0 = 3 * N / (2 * np.pi * a * b) if elliptic else 2 * N / (np.pi * a * b)
    px = np.zeros(ny)
    py = np.zeros(ny)
    Fx = Fy = Mz = 0.0
    for i in range(nx):
        x = ay - (i + 0.5) * dx
        h = np.where(i == 0, 0.5 * dx, dx)
        xm = x + 0.5 * h
        px = px - h * (xi / L1 - phi * y / L3)
        py = py - h * (eta / L2 + phi * xm / L3)
        r = np.maximum(s - (x / a) ** 2, 0.0)
        g = mu * p0 * (np.sqrt(r) if elliptic else r)
        q = np.hypot(px, py)
        f = np.where(q > g, g / np.where(q > 0, q, 1.0), 1.0)
        px, py = px * f, py * f
        Fx += np.sum(px * dx) * dy
        Fy += np.sum(py * dx) * dy
        Mz += np.sum((x * py - y * px) * dx) * dy
    return Fx, Fy, Mz


def best_time(fn, repeat):
    fn()
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def bench_fastsim(grid: int, repeat: int) -> dict:
    a, b, N, mu = 8e-3, 4e-3, 82e3, 0.3
    xi, eta, phi = 0.0, -6.25e-4, 0.625
    L1, L2, L3 = (float(v) for v in flexibilities(a, b, G, NU))
    t_kernel = best_time(lambda: _fastsim_one(a, b, N, mu, xi, eta, phi, L1, L2, L3, grid, grid,
                                              False), repeat)
    t_public = best_time(lambda: fastsim(xi, eta, phi, a, b, N, mu, G, NU, nx=grid,
                                         flexibility="three"), repeat)
    t_naive = best_time(lambda: naive_fastsim(xi, eta, phi, a, b, N, mu, L1, L2, L3, grid, grid,
                                              False), max(3, repeat // 20))
    k = _fastsim_one(a, b, N, mu, xi, eta, phi, L1, L2, L3, grid, grid, False)
    n = naive_fastsim(xi, eta, phi, a, b, N, mu, L1, L2, L3, grid, grid, False)
    diff = max(abs(k[i] - n[i]) for i in range(3)) / max(abs(n[1]), abs(n[2]))
    print(f"== FASTSIM {grid} x {grid}, one contact (parabolic bound)")
    print(f"  numba kernel            {t_kernel * 1e6:9.1f} us")
    print(f"  contact.creep.fastsim   {t_public * 1e6:9.1f} us  (validation + Kalker coefficients)")
    print(f"  naive numpy             {t_naive * 1e6:9.1f} us")
    print(f"  ratio naive / kernel    {t_naive / t_kernel:9.1f}   naive / public "
          f"{t_naive / t_public:6.1f}   max difference / |Fy| {diff:.1e}")
    return dict(kernel_us=t_kernel * 1e6, public_us=t_public * 1e6, naive_us=t_naive * 1e6,
                ratio_kernel=t_naive / t_kernel, ratio_public=t_naive / t_public, diff=diff)


def _wheelset_inputs(m: int):
    r0, e0, V = 0.46, 0.75, 10.0
    side = np.where(np.arange(m) % 2 == 0, 1.0, -1.0)
    gamma = np.where(np.arange(m) < 2, 0.03, 0.9) * side
    r = r0 + 0.002 * side
    P = np.stack([np.zeros(m), side * e0, r0 - r], axis=1)
    n = np.stack([np.zeros(m), -np.sin(gamma), np.cos(gamma)], axis=1)
    k_wheel = np.stack([1 / r, np.full(m, 1 / 0.3)], axis=1)
    k_rail = np.stack([np.zeros(m), np.full(m, 1 / 0.3) * 0.0 + 1 / 0.08], axis=1)
    N = np.full(m, 5e4)
    return dict(P=P, n=n, k_wheel=k_wheel, k_rail=k_rail, N=N, c=np.array([0, 0, r0]), V=V,
                r0=r0)


def _chain(inp, grid, naive):
    A, B = combined_curvatures(inp["k_wheel"], inp["k_rail"])
    h = ellipse(A, B, inp["N"], E1=2 * G * (1 + NU), nu1=NU)
    F = contact_frames(inp["n"], np.eye(3))
    v, w = wheelset_velocity(np.eye(3), inp["V"], lateral_rate=0.01, yaw_rate=0.005,
                             pitch_rate=inp["V"] / inp["r0"])
    cr = creepages(inp["P"], F, inp["c"], v, w)
    if not naive:
        return fastsim(cr.xi, cr.eta, cr.phi, h.a, h.b, h.N, 0.3, G, NU, nx=grid,
                       flexibility="three")
    L1, L2, L3 = flexibilities(h.a, h.b, G, NU)
    return [naive_fastsim(cr.xi[i], cr.eta[i], cr.phi[i], h.a[i], h.b[i], h.N[i], 0.3, L1[i],
                          L2[i], L3[i], grid, grid, False) for i in range(h.a.size)]


def _fused(inp, grid):
    A, B = combined_curvatures(inp["k_wheel"], inp["k_rail"])
    h = ellipse(A, B, inp["N"], E1=2 * G * (1 + NU), nu1=NU)
    v, w = wheelset_velocity(np.eye(3), inp["V"], lateral_rate=0.01, yaw_rate=0.005,
                             pitch_rate=inp["V"] / inp["r0"])
    return contact_creep(inp["P"], inp["n"], np.eye(3), inp["c"], v, w, h.a, h.b, h.N, 0.3, G,
                         NU, nx=grid)[2]


def bench_wheelset(grid: int, m: int, repeat: int) -> dict:
    inp = _wheelset_inputs(m)
    t_pkg = best_time(lambda: _chain(inp, grid, False), repeat)
    t_fused = best_time(lambda: _fused(inp, grid), repeat)
    t_naive = best_time(lambda: _chain(inp, grid, True), max(3, repeat // 20))
    f = _chain(inp, grid, False)
    ref = np.array(_chain(inp, grid, True))
    diff = float(np.max(np.abs(f.Fy - ref[:, 1]) / np.abs(ref[:, 1])))
    # the kernel's share: FASTSIM on all contacts at once
    A, B = combined_curvatures(inp["k_wheel"], inp["k_rail"])
    h = ellipse(A, B, inp["N"], E1=2 * G * (1 + NU), nu1=NU)
    z = np.full(m, 1e-3)
    args = (KALKER_TABLE, z, z, z * 100, h.a, h.b, h.N, np.full(m, 0.3), np.full(m, G),
            np.full(m, NU), 0, grid, grid, False, np.empty((m, 3)))
    t_k = best_time(lambda: _fastsim_all(*args), repeat)
    print(f"== tangential chain of one wheelset: {m} contacts, Hertz + frames + creepages + "
          f"FASTSIM {grid} x {grid} (no search)")
    print(f"  package, step by step   {t_pkg * 1e6:9.1f} us   (FASTSIM kernel on all contacts "
          f"{t_k * 1e6:.1f} us)")
    print(f"  package, contact_creep  {t_fused * 1e6:9.1f} us   (Hertz + one fused call)")
    print(f"  with naive numpy FASTSIM{t_naive * 1e6:9.1f} us")
    print(f"  ratio naive / step by step {t_naive / t_pkg:6.1f}   naive / fused "
          f"{t_naive / t_fused:6.1f}   max rel. difference of Fy {diff:.1e}")
    return dict(package_us=t_pkg * 1e6, fused_us=t_fused * 1e6, naive_us=t_naive * 1e6,
                ratio=t_naive / t_pkg, ratio_fused=t_naive / t_fused, kernel_us=t_k * 1e6,
                diff=diff)


def _bench_contact():
    path = Path(__file__).resolve().parent / "bench_contact.py"
    spec = importlib.util.spec_from_file_location("bench_contact", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def naive_wheelset_creep(naive, pose, V, rate, mu, grid):
    """The whole chain in numpy: brute-force locus search on the naive grid of
    ``bench_contact.NaiveContact``, Hertz (``contact.hertz``), contact frames from each rail's
    profile frame, creepages and the naive FASTSIM; per wheel ``(y_w, N, xi, eta, phi, Fx, Fy)``
    of its loaded contacts."""
    ws, sec, m = naive.ws, naive.sec, naive.mat
    B = pose.rotation()
    axle = sec.A @ B[:, 1]
    c = sec.R + sec.A @ np.array([0.0, pose.y, np.mean(ws.radii) + pose.z])
    v = V * sec.A[:, 0]
    w = rate * axle
    Gk, nuk = m.kalker_constants
    yr, zr = naive.rail[:2]
    out = {}
    for side, q in naive.minima(pose).items():
        on = q["pen"] > 0
        i, L, s_dzr, pen, kw, kr = (q[k][on] for k in ("i", "L", "dzr", "pen", "kw", "kr"))
        Y = L[:, 1]
        cr = 1 / np.sqrt(1 + s_dzr**2)
        A_, B_ = hertz.combined_curvatures(kw, kr, abs(pose.yaw))
        N = hertz.load_from_approach(A_, B_, pen, m.E1, m.nu1, m.E2, m.nu2)
        el = hertz.ellipse(A_, B_, N, m.E1, m.nu1, m.E2, m.nu2)
        rail = sec.rails[side]
        loc = np.stack([L[:, 0], Y, np.interp(Y, yr, zr)], axis=1)
        P = rail.origin + loc @ rail.frame.T
        n = np.stack([np.zeros_like(Y), -s_dzr * cr, cr], axis=1) @ rail.frame.T
        T = rail.profile_frame[:, 0]
        tt = T - (n @ T)[:, None] * n
        tt /= np.linalg.norm(tt, axis=1)[:, None]
        ll = np.cross(n, tt)
        vP = v + np.cross(w, P - c)
        xi, eta, phi = (vP * tt).sum(1) / V, (vP * ll).sum(1) / V, (n @ w) / V
        C = coefficients(el.a / el.b, nuk)
        L1 = 8 * el.a / (3 * C.C11 * Gk)
        L2 = 8 * el.a / (3 * C.C22 * Gk)
        L3 = np.pi * el.a * np.sqrt(el.a / el.b) / (4 * C.C23 * Gk)
        F = np.array([naive_fastsim(xi[k], eta[k], phi[k], el.a[k], el.b[k], N[k], mu, L1[k],
                                    L2[k], L3[k], grid, grid, False) for k in range(N.size)])
        out[side] = np.column_stack([naive.wheel[side][0][i], N, xi, eta, phi, F[:, 0],
                                     F[:, 1]])
    return out


def bench_full(grid: int, repeat: int, naive_step: float) -> dict:
    """Both Manchester poses: 3 mm / 7.2 mrad (tread contacts) and 5 mm / 12 mrad (the right
    wheel on tread and flange root)."""
    return {f"{y * 1e3:g}mm": _bench_full_pose(grid, repeat, naive_step, y, 2.4 * y)
            for y in (3e-3, 5e-3)}


def _bench_full_pose(grid: int, repeat: int, naive_step: float, shift: float,
                     yaw: float) -> dict:
    bc = _bench_contact()
    ws, sec, rail = bc.setup()
    mat = Material.from_shear(G, NU)
    ev = ContactEvaluator(ws, sec, mat)
    naive = bc.NaiveContact(ws, sec, rail, naive_step, mat)
    V, mu = 2.0, 0.3
    rigid, _ = rigid_contact(ws, sec, bc.WheelsetPose(station=bc.STATION, y=-shift, yaw=-yaw))
    pose = replace(rigid, z=rigid.z - 5e-5)
    solved = ev.evaluate_creep(pose, V, mu=mu, nx=grid, flexibility="three")
    rate = solved.pitch_rate
    t_fast = bc.median_time(lambda: ev.evaluate_creep(pose, V, pitch_rate=rate, mu=mu, nx=grid,
                                                      flexibility="three"), repeat)
    t_solve = bc.median_time(lambda: ev.evaluate_creep(pose, V, mu=mu, nx=grid,
                                                       flexibility="three"), repeat)
    t_normal = bc.median_time(lambda: ev.evaluate(pose), repeat)
    t_naive = bc.median_time(lambda: naive_wheelset_creep(naive, pose, V, rate, mu, grid),
                             max(3, repeat // 50))
    r = ev.evaluate_creep(pose, V, pitch_rate=rate, mu=mu, nx=grid, flexibility="three")
    ref = naive_wheelset_creep(naive, pose, V, rate, mu, grid)
    C = ContactEvaluator.columns
    dev = 0.0
    for w, side in enumerate(("left", "right")):
        k = int(np.argmax(r.N[w, :r.counts[w]]))
        q = ref[side][int(np.argmax(ref[side][:, 1]))]
        assert abs(r.rows[w, k, C["yw"]] - q[0]) < 1e-5
        scale = mu * r.N[w, k]
        dev = max(dev, abs(r.Fx[w, k] - q[5]) / scale, abs(r.Fy[w, k] - q[6]) / scale)
    print(f"== full wheelset evaluation (search, Hertz, frames, creepages, FASTSIM {grid} x "
          f"{grid} on {int(r.counts.sum())} contacts; {shift * 1e3:g} mm, {yaw * 1e3:g} mrad), "
          f"median of {repeat}")
    print(f"  evaluate_creep, given pitch rate  {t_fast * 1e3:7.3f} ms   (search + Hertz "
          f"alone {t_normal * 1e3:.3f} ms)")
    print(f"  evaluate_creep, pitch rate solved {t_solve * 1e3:7.3f} ms")
    print(f"  naive numpy chain (grid {naive_step * 1e6:.0f} um) {t_naive * 1e3:9.2f} ms")
    print(f"  ratio naive / given rate {t_naive / t_fast:7.0f}   naive / solved "
          f"{t_naive / t_solve:6.0f}   main contacts: max |dF| / (mu N) {dev:.1e}")
    return dict(fast_ms=t_fast * 1e3, solved_ms=t_solve * 1e3, normal_ms=t_normal * 1e3,
                naive_ms=t_naive * 1e3, ratio=t_naive / t_fast, ratio_solved=t_naive / t_solve,
                dev=dev)


def accuracy() -> dict:
    """Grid convergence orders, the tractcurv curve and the Carter strip limit."""
    from contact.creep import shen_hedrick_elkins

    out: dict = {}
    print("== FASTSIM grid convergence (reference 2560 x 2560; a = 8, b = 4 mm, 82 kN)")
    a, b, N, mu = 8e-3, 4e-3, 8.2e4, 0.3
    ns = np.array([10, 20, 40, 80, 160])
    for bound in ("parabolic", "elliptic"):
        for case, cr, comp in (("lateral+spin", (0.0, -6.25e-4, 0.625), "Fy"),
                               ("longitudinal", (1e-3, 0.0, 0.0), "Fx")):
            def val(n):
                return getattr(fastsim(*cr, a, b, N, mu, G, NU, nx=int(n), bound=bound,
                                       flexibility="three"), comp)
            ref = val(2560)
            err = np.array([abs(val(n) - ref) / abs(ref) for n in ns])
            p = np.polyfit(np.log(2 * a / ns), np.log(err), 1)[0]
            out[f"order_{bound}_{case}"] = float(p)
            print(f"  {bound:9s} {case:12s} order {p:5.2f}   error at 40 x 40 {err[2]:.2e}")
    path = Path(__file__).resolve().parent.parent / "examples" / "fastsim_cases.py"
    spec = importlib.util.spec_from_file_location("fastsim_cases", path)
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    xi = np.asarray(ex.TRACTCURV_XI_PERCENT) / 100
    pub = np.asarray(ex.TRACTCURV_FASTSIM)
    a, b, N, mu = 6.304e-3, 12.61e-3, 106.7e3, 0.33
    r = -fastsim(xi, 0, 0, a, b, N, mu, G, NU, nx=100).Fx / (mu * N)
    s = pub[0] / r[0]
    r2 = -fastsim(xi * s, 0, 0, a, b, N, mu, G, NU, nx=100).Fx / (mu * N)
    out["tractcurv_raw"] = float(np.max(np.abs(r / pub - 1)))
    out["tractcurv_slope_matched"] = float(np.max(np.abs(r2 / pub - 1)))
    print("== tractcurv (106.7 kN, a/b = 0.5, mu = 0.33) vs CONTACT's published FASTSIM")
    print(f"  max rel. deviation {out['tractcurv_raw']:.4f} raw, "
          f"{out['tractcurv_slope_matched']:.4f} with the initial slope matched "
          f"(slope ratio {s:.4f})")
    a, b, N, mu = 4e-4, 2e-2, 1e5, 0.3
    p0 = 3 * N / (2 * np.pi * a * b)
    xc = 2 * (1 - NU) * mu * p0 / G
    k = np.array([0.005, 0.2, 0.5, 0.8, 1.2, 2.0])
    y = np.linspace(-b, b, 4001)[1:-1]
    w = np.sqrt(1 - (y / b) ** 2)
    kk = np.minimum(k[:, None] * xc / (xc * w), 1.0)
    car = np.trapezoid(mu * np.pi / 2 * p0 * a * w**2 * (2 * kk - kk**2), y, axis=1)
    f = -fastsim(k * xc, 0, 0, a, b, N, mu, G, NU, nx=200).Fx
    s = -shen_hedrick_elkins(k * xc, 0, 0, a, b, N, mu, G, NU).Fx
    out["carter_fastsim"] = float(np.max(np.abs(f / car - 1)))
    out["carter_she"] = float(np.max(np.abs(s / car - 1)))
    print("== long strip a/b = 0.02 vs Carter's 2-D curve summed over strips")
    print(f"  max rel. deviation FASTSIM {out['carter_fastsim']:.4f}, "
          f"Shen-Hedrick-Elkins {out['carter_she']:.4f}")
    return out


def main(grid: int = 40, wheelset_grid: int = 20, contacts: int = 4, repeat: int = 200,
         with_accuracy: bool = False, naive_step: float = 2e-6) -> dict:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    out = dict(fastsim=bench_fastsim(grid, repeat),
               wheelset=bench_wheelset(wheelset_grid, contacts, repeat),
               full=bench_full(wheelset_grid, repeat, naive_step))
    if with_accuracy:
        out["accuracy"] = accuracy()
    return out


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--grid", type=int, default=40,
                   help="FASTSIM elements per axis for the single-contact timing (default 40)")
    p.add_argument("--wheelset-grid", type=int, default=20,
                   help="FASTSIM elements per axis in the wheelset chain (default 20)")
    p.add_argument("--contacts", type=int, default=4,
                   help="contact points of the wheelset (default 4: tread and flange per wheel)")
    p.add_argument("--repeat", type=int, default=200,
                   help="repeats, the best time is reported (default 200)")
    p.add_argument("--accuracy", action="store_true",
                   help="also print convergence orders and the creep-curve comparisons")
    p.add_argument("--naive-step", type=float, default=2.0,
                   help="grid of the naive numpy contact search, um (default 2)")
    a = p.parse_args()
    main(a.grid, a.wheelset_grid, a.contacts, a.repeat, a.accuracy, a.naive_step * 1e-6)
