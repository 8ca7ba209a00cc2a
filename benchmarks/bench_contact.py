"""Wheel-rail contact: speed of one wheelset contact evaluation and of Delta r / conicity
tables against a naive vectorised numpy reference, and how the contact points move between
the exact and the ANCF rail surface with element length.

Run by hand: ``python benchmarks/bench_contact.py [--section ...] [--repeat N]``; prints
numbers, asserts nothing.

Case: S1002 wheels (r = 460 mm, back-to-back 1360 mm) on UIC60 rails inclined 1:40, gauge
1435 mm (the Manchester benchmark geometry), 3 mm lateral shift, 0 and 7.2 mrad yaw, a
penetration of about 50 um (about 10 kN per wheel), G = 82 GPa, nu = 0.28.

The naive reference does the same search by brute force in numpy: the contact locus of every
wheel profile point on a fine lateral grid (``--naive-step``, default 2 um, so that its
contact positions reach the accuracy of the kernel's golden-section refinement), the rail
height by linear interpolation of a table on the same grid, all local minima of the gap,
and ``contact.hertz`` (numpy) for the loads and ellipses.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from contact import hertz
from contact.conicity import equivalent_conicity, rolling_radius_table
from contact.equilibrium import CURVATURE_FLOOR, ContactEvaluator, Material, rigid_contact
from contact.search import TrackSection, wheelset_contacts
from contact.wheels import WheelProfile, Wheelset, WheelsetPose
from track.alignment import Alignment, Arc, Line, Spiral
from track.profiles import RailProfile
from track.rails import AncfRailSweep, RailPair
from track.surface import RailSurface, rail_surfaces

STATION = 5.0


def setup():
    rails = RailPair(Alignment([Line(10.0)]))
    rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 1.5)
    sec = TrackSection(rail_surfaces(rails, rail), STATION)
    w = WheelProfile.s1002()
    return Wheelset(w, w, radius=0.46, pose=WheelsetPose(station=STATION)), sec, rail


def median_time(fn, repeat: int) -> float:
    fn()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts))


class NaiveContact:
    """Brute-force numpy version of the locus search and Hertz (the benchmark's reference)."""

    def __init__(self, ws: Wheelset, sec: TrackSection, rail: RailProfile, step: float,
                 material: Material):
        self.ws, self.sec, self.mat = ws, sec, material
        self.wheel = {}
        for side in ("left", "right"):
            p = ws.profile(side)
            lo, hi = p.graph_range
            y = np.linspace(lo, hi, int((hi - lo) / step) + 1)
            self.wheel[side] = (y, p.z(y), p.z(y, der=1), p.z(y, der=2))
        lo, hi = rail.graph_range
        yr = np.linspace(lo, hi, int((hi - lo) / step) + 1)
        self.rail = (yr, rail.z(yr), rail.z(yr, der=1), rail.z(yr, der=2))

    def minima(self, pose: WheelsetPose):
        """Per wheel the gap minima of the locus of every wheel sample: a dict of the sample
        indices ``i``, rail-local points ``L``, rail slopes ``dzr``, penetrations ``pen`` and
        the curvatures ``kw``, ``kr`` (the rail's lateral one floored as in the package)."""
        place = self.sec.placements(self.ws, [pose])
        e = self.ws.taping_line_offset
        yr, zr, dzr, ddzr = self.rail
        out = {}
        for side, r0 in zip(("left", "right"), self.ws.radii):
            M, o = place[side][0][0], place[side][1][0]
            y, z, dz, ddz = self.wheel[side]
            t = M[0]
            R = np.hypot(t[0], t[2])
            th = np.arctan2(t[2], t[0]) + np.arcsin(np.clip(-dz * t[1] / R, -1, 1))
            rho = r0 - z
            p = np.stack([rho * np.sin(th), e + y, -rho * np.cos(th)], axis=1)
            L = p @ M.T + o
            inside = (L[:, 1] > yr[0]) & (L[:, 1] < yr[-1])
            g = np.where(inside, L[:, 2] - np.interp(L[:, 1], yr, zr), np.inf)
            i = np.flatnonzero((g[1:-1] < g[:-2]) & (g[1:-1] <= g[2:])
                               & np.isfinite(g[:-2]) & np.isfinite(g[2:])) + 1
            i = i[g[i] <= g[i].min() + 2e-3] if i.size else i
            Y = L[i, 1]
            s_dzr = np.interp(Y, yr, dzr)
            cr = 1 / np.sqrt(1 + s_dzr**2)
            cw = 1 / np.sqrt(1 + dz[i] ** 2)
            kw = np.stack([cw / rho[i], ddz[i] * cw**3], axis=1)
            kr = np.stack([np.zeros_like(Y), -np.interp(Y, yr, ddzr) * cr**3], axis=1)
            kr[:, 1] = np.where(kw[:, 1] + kr[:, 1] < CURVATURE_FLOOR,
                                CURVATURE_FLOOR - kw[:, 1], kr[:, 1])
            out[side] = dict(i=i, L=L[i], dzr=s_dzr, pen=-g[i] * cr, kw=kw, kr=kr)
        return out

    def evaluate(self, pose: WheelsetPose):
        out = {}
        for side, q in self.minima(pose).items():
            pen = q["pen"]
            on = pen > 0
            N = np.zeros(pen.size)
            a = np.zeros(pen.size)
            if np.any(on):
                A, B = hertz.combined_curvatures(q["kw"][on], q["kr"][on], abs(pose.yaw))
                m = self.mat
                N[on] = hertz.load_from_approach(A, B, pen[on], m.E1, m.nu1, m.E2, m.nu2)
                a[on] = hertz.ellipse(A, B, N[on], m.E1, m.nu1, m.E2, m.nu2).a
            out[side] = (self.wheel[side][0][q["i"]], pen, N, a)
        return out


def section_evaluation(repeat: int, naive_step: float) -> None:
    ws, sec, rail = setup()
    mat = Material.from_shear(82e9, 0.28)
    ev = ContactEvaluator(ws, sec, mat)
    naive = NaiveContact(ws, sec, rail, naive_step, mat)
    C = ContactEvaluator.columns
    print("== one wheelset contact evaluation (both wheels: search + Hertz), median of "
          f"{repeat}")
    for yaw in (0.0, 7.2e-3):
        rigid, _ = rigid_contact(ws, sec, WheelsetPose(station=STATION, y=-0.003, yaw=-yaw))
        pose = replace(rigid, z=rigid.z - 5e-5)
        rows, counts = ev.evaluate(pose)
        ref = naive.evaluate(pose)
        dev_y = dev_n = 0.0
        for w, side in enumerate(("left", "right")):
            r = rows[w, : counts[w]]
            k = int(np.argmax(r[:, C["n"]]))
            kr = int(np.argmax(ref[side][2]))
            dev_y = max(dev_y, abs(r[k, C["yw"]] - ref[side][0][kr]))
            dev_n = max(dev_n, abs(r[k, C["n"]] / ref[side][2][kr] - 1.0))
        t_fast = median_time(lambda: ev.evaluate(pose), repeat)
        t_naive = median_time(lambda: naive.evaluate(pose), max(3, repeat // 50))
        t_api = median_time(lambda: wheelset_contacts(ws, sec, pose), max(3, repeat // 10))
        print(f"  yaw {yaw * 1e3:4.1f} mrad: kernel {t_fast * 1e3:.3f} ms, "
              f"wheelset_contacts (no Hertz) {t_api * 1e3:.3f} ms, naive numpy "
              f"{t_naive * 1e3:.2f} ms (grid {naive_step * 1e6:.0f} um): ratio "
              f"{t_naive / t_fast:.0f}; max deviation of the main contact: wheel position "
              f"{dev_y * 1e6:.2f} um, N {dev_n * 100:.3f} %")


def section_tables(repeat: int, n: int) -> None:
    ws, sec, rail = setup()
    y = np.linspace(-0.009, 0.009, n)
    amps = np.arange(1.0, 7.01, 0.5) * 1e-3

    def fast():
        tab = rolling_radius_table(ws, sec, y)
        return equivalent_conicity(y, tab.delta_r, amps)

    naive = NaiveContact(ws, sec, rail, 1e-5, Material())

    def slow():
        dr = np.empty(y.size)
        for i, v in enumerate(y):
            res = naive.evaluate(WheelsetPose(station=STATION, y=float(v)))
            rr = []
            for side, r0 in zip(("left", "right"), ws.radii):
                yw = res[side][0]
                pen = res[side][1]
                yk = yw[np.argmax(pen)]
                rr.append(r0 - float(ws.profile(side).z(yk)))
            dr[i] = rr[0] - rr[1]
        return equivalent_conicity(y, dr, amps)

    lam_f, lam_s = fast(), slow()
    t_f = median_time(fast, repeat)
    t_s = median_time(slow, 1)
    tab = rolling_radius_table(ws, sec, y)
    t_dr = median_time(lambda: rolling_radius_table(ws, sec, y), repeat)
    t_con = median_time(lambda: equivalent_conicity(y, tab.delta_r, amps), repeat)
    print(f"== Delta r and conicity tables, {n} shifts, 13 amplitudes, median of {repeat}")
    print(f"  package {t_f * 1e3:.1f} ms (Delta r {t_dr * 1e3:.1f} ms, conicity "
          f"{t_con * 1e3:.1f} ms); naive numpy (10 um grid) {t_s * 1e3:.0f} ms: ratio "
          f"{t_s / t_f:.0f}; max conicity difference {np.nanmax(np.abs(lam_f - lam_s)):.2e}")


def section_ancf() -> None:
    """Contact points on the ANCF rail surface against the exact one."""
    rails = RailPair(Alignment([Line(20.0), Spiral(60.0, 0.0, 1 / 250.0),
                                Arc(40.0, 1 / 250.0)]))
    rail = RailProfile.uic60("1:40").placed_for_gauge(1.435, 1.5)
    w = WheelProfile.s1002()
    ws = Wheelset(w, w, radius=0.46)
    u = 57.3
    pose = WheelsetPose(station=u, y=-0.003, yaw=0.002, z=-5e-5)

    def contacts(sweeps):
        sec = TrackSection({s: RailSurface(sweeps[s], rail) for s in ("left", "right")}, u)
        return wheelset_contacts(ws, sec, pose)

    exact = contacts({"left": rails.left, "right": rails.right})
    print("== contact points on the ANCF rail surface vs the exact surface (spiral 1/250, "
          f"u = {u} m, y = -3 mm, yaw 2 mrad)")
    for label, order, hs in (("Cable3 C2", 3, [20.0, 10.0, 5.0, 2.5, 1.25]),
                             ("Cable5", 5, [20.0, 10.0, 5.0, 2.5])):
        err_p, err_d = [], []
        for h in hs:
            c = contacts({s: AncfRailSweep.from_rail(getattr(rails, s), h, order=order)
                          for s in ("left", "right")})
            err_p.append(max(np.abs(c[s].position - exact[s].position).max()
                             for s in ("left", "right")))
            err_d.append(max(np.abs(c[s].penetration - exact[s].penetration).max()
                             for s in ("left", "right")))
            print(f"  {label:9} h = {h:6.2f} m: contact point moves {err_p[-1]:.2e} m, "
                  f"penetration changes {err_d[-1]:.2e} m")
        k = slice(0, 3)
        print(f"  {label:9} fitted order (first three h): position "
              f"{np.polyfit(np.log(hs[k]), np.log(err_p[k]), 1)[0]:.2f}, penetration "
              f"{np.polyfit(np.log(hs[k]), np.log(err_d[k]), 1)[0]:.2f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--section", choices=["all", "evaluation", "tables", "ancf"],
                    default="all", help="which part to run (default all)")
    ap.add_argument("--repeat", type=int, default=500,
                    help="timed repetitions of the fast paths (default 500)")
    ap.add_argument("--naive-step", type=float, default=2.0,
                    help="lateral grid of the naive reference, um (default 2)")
    ap.add_argument("--shifts", type=int, default=200,
                    help="lateral shifts of the Delta r table (default 200)")
    args = ap.parse_args()
    if args.section in ("all", "evaluation"):
        section_evaluation(args.repeat, args.naive_step * 1e-6)
    if args.section in ("all", "tables"):
        section_tables(max(3, args.repeat // 50), args.shifts)
    if args.section in ("all", "ancf"):
        section_ancf()
