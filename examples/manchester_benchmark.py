"""Manchester contact benchmark, case A-2.2: S1002 wheels on UIC60 rails inclined 1:40.
====================================================================================

Shackleton & Iwnicki, "Comparison of wheel-rail contact codes for railway vehicle simulation:
an introduction to the Manchester Contact Benchmark and initial results", Vehicle System
Dynamics 46(1-2), 2008.  Gauge 1435 mm measured 14 mm below the top of each rail, back-to-back
1360 mm (flange backs 70 mm from the taping lines), wheel radius 460 mm, 10 kN vertical load per
wheel, lateral shift 0 ... 10 mm in 0.5 mm steps with a yaw of 2.4 mrad per mm of shift.
G = 82 GPa, nu = 0.28 for both bodies.

For each shift the wheelset's height and roll are solved so that each wheel carries 10 kN
vertically, normal and creep forces together (the creep forces of a flange contact carry part
of the load), the normal load of a wheel being shared between its contact points by their
elastic penetration (rigid search plus Hertz approach, :mod:`contact.equilibrium`).  Steady rolling at V = 2 m/s along the
track, mu = 0.3: contact frames from each rail's own profile frame, creepages of the rigid
wheelset (:mod:`contact.creepage`), FASTSIM 20 x 20 (parabolic bound, blended flexibilities)
on every loaded contact, and the pitch rate at which the total rolling moment of the creep
forces vanishes (:func:`contact.creepage.solve_pitch_rate`).

Conventions of the output (the benchmark's): ``y_mm`` positive towards the right rail (whose
flange engages at large shifts), ``yaw_mrad`` the benchmark's yaw (2.4 mrad/mm times the shift;
a rotation about the downward axis of the benchmark's frame, x forward, y to the right, z down,
i.e. ``-yaw`` about the track's upward axis), ``delta_r_mm`` the rolling radius difference right
minus left (of the contact with the largest normal force on each wheel).  Each contact:
``wheel_y_mm`` from the taping line, positive towards the field side; ``rail_y_mm`` from the
highest point of the inclined rail, positive towards the track centre; ``contact_angle_deg``
positive when the rail normal leans towards the track centre; contacts ordered from the field
side (tread first); only loaded contacts are listed.  ``"creep": [xi, eta, phi_per_mm]`` and
``"Fx"``, ``"Fy"`` (N) in the benchmark's (CONTACT's) convention: the creepages of the rail
relative to the wheel and the creep forces on the rail, along the track's forward direction
and the lateral direction to the right in the contact plane (equivalently the forces on the
wheel along the backward and the leftward directions), spin about the downward normal.  In the package's convention (wheel relative to rail, forces on the wheel,
frame ``[t, l, n]`` with ``l`` to the left and ``n`` up) this is
``(xi, eta, phi, Fx, Fy) -> (-xi, eta, phi, -Fx, Fy)``; Kalker's linear law keeps its sign,
``Fx = -G c^2 C11 xi``, ``Fy = -G c^2 (C22 eta + c C23 phi)``, and a larger rolling radius
gives ``xi > 0``.

Run ``python examples/manchester_benchmark.py [--json PATH]``; ``main()`` returns the cases.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile

import numpy as np

from contact.creep import fastsim
from contact.creepage import contact_frames, creepages, solve_pitch_rate, wheelset_velocity
from contact.equilibrium import Material, equilibrium
from contact.search import TrackSection
from contact.wheels import WheelProfile, Wheelset, WheelsetPose
from track.alignment import Alignment, Line
from track.profiles import RailProfile
from track.rails import RailPair
from track.surface import rail_surfaces

STATION = 5.0


def setup(gauge: float = 1.435, radius: float = 0.46):
    """The benchmark's wheelset and the rails at the station, and the rail's highest point."""
    rails = RailPair(Alignment([Line(10.0)]))
    rail = RailProfile.uic60("1:40").placed_for_gauge(gauge, 2 * rails.left.half_gauge)
    section = TrackSection(rail_surfaces(rails, rail), STATION)
    wheel = WheelProfile.s1002()
    ws = Wheelset(wheel, wheel, back_to_back=1.360, flange_back=-0.070, radius=radius,
                  pose=WheelsetPose(station=STATION))
    return ws, section, float(rail.highest_point()[0])


def _contacts(nc, y_top: float, creep=None) -> list[dict]:
    """JSON rows of the loaded contacts of one wheel; ``creep`` ``(k, 5)`` rows
    ``(xi, eta, phi, Fx, Fy)`` of the loaded contacts in the package's convention."""
    cs = nc.contacts
    out = []
    j = 0
    for k in range(len(cs)):
        if nc.N[k] <= 0.0:
            continue
        row = {"wheel_y_mm": float(cs.wheel_y[k] * 1e3),
               "rail_y_mm": float(-(cs.rail_y[k] - y_top) * 1e3),
               "contact_angle_deg": float(np.degrees(cs.contact_angle[k])),
               "N": float(nc.N[k]), "a_mm": float(nc.a[k] * 1e3),
               "b_mm": float(nc.b[k] * 1e3), "pmax_MPa": float(nc.pmax[k] * 1e-6)}
        if creep is not None:
            xi, eta, phi, Fx, Fy = creep[j]
            row.update({"Fx": float(-Fx), "Fy": float(Fy),
                        "creep": [float(-xi), float(eta), float(phi * 1e-3)]})
        j += 1
        out.append(row)
    return out


def creep_forces(eq, section, wheelset, V: float, mu: float, G: float, nu: float,
                 nx: int = 20, bound: str = "parabolic"):
    """Creepages and FASTSIM forces of the loaded contacts at the equilibrium ``eq``, at the
    pitch rate of zero total rolling moment.

    Returns ``({"left": (k, 5), "right": (k, 5)}`` rows ``(xi, eta, phi, Fx, Fy)`` in the
    package's convention, the pitch rate in rad/s, the vertical components of the creep forces
    on the left and right wheel in N).
    """
    sides = ("left", "right")
    P, n, R, a, b, N, side = [], [], [], [], [], [], []
    for s in sides:
        nc = eq[s]
        on = nc.N > 0.0
        P.append(nc.contacts.position[on])
        n.append(nc.contacts.normal[on])
        R += [section.rails[s].profile_frame] * int(on.sum())
        a.append(nc.a[on])
        b.append(nc.b[on])
        N.append(nc.N[on])
        side += [s] * int(on.sum())
    P, n, a, b, N = (np.concatenate(x) for x in (P, n, a, b, N))
    frames = contact_frames(n, np.array(R))
    pose = eq.pose
    axle = section.A @ pose.rotation()[:, 1]
    centre = section.R + section.A @ np.array([0.0, pose.y, np.mean(wheelset.radii) + pose.z])
    v, w = wheelset_velocity(section.A, V)

    def forces(xi, eta, phi):
        f = fastsim(xi, eta, phi, a, b, N, mu, G, nu, nx=nx, bound=bound)
        return f.Fx, f.Fy, f.Mz

    rate, cr = solve_pitch_rate(P, frames, centre, v, w, axle, forces, V=V)
    cr = creepages(P, frames, centre, v, w + rate * axle, V)
    f = fastsim(cr.xi, cr.eta, cr.phi, a, b, N, mu, G, nu, nx=nx, bound=bound)
    rows = np.stack([cr.xi, cr.eta, cr.phi, f.Fx, f.Fy], axis=1)
    side = np.array(side)
    # vertical (track k) component of the creep forces on each wheel
    up = (frames[:, :, 0] * f.Fx[:, None] + frames[:, :, 1] * f.Fy[:, None]) @ section.A[:, 2]
    return {s: rows[side == s] for s in sides}, rate, np.array([up[side == s].sum()
                                                               for s in sides])


def loaded_state(ws, section, pose, load: float, mat, V: float, mu: float, G: float,
                 nu: float, rtol: float = 1e-6, iterations: int = 30):
    """Equilibrium and creep forces with the vertical load carried by the normal and the creep
    forces together: each wheel's share of normal force ``Q_n`` solves
    ``Q_n + F_creep,z(Q_n) = load`` (secant method per wheel; the creep forces of a flange
    contact push the wheel up, so its normal force is smaller than ``load / cos(delta)``).

    Returns ``(Equilibrium, creep rows, pitch rate)`` as :func:`creep_forces`.
    """
    q = np.array([load, load], dtype=float)
    q_prev = r_prev = None
    for _ in range(iterations):
        eq = equilibrium(ws, section, tuple(q), pose, mat)
        cr, rate, up = creep_forces(eq, section, ws, V, mu, G, nu)
        r = q + up - load
        if np.all(np.abs(r) <= rtol * load):
            return eq, cr, rate
        if q_prev is None:
            step = -r
        else:
            slope = np.where(np.abs(q - q_prev) > 0, (r - r_prev) / np.where(
                np.abs(q - q_prev) > 0, q - q_prev, 1.0), 1.0)
            step = -r / np.where(np.abs(slope) > 0.1, slope, 1.0)
        q_prev, r_prev = q, r
        q = np.maximum(q + step, 0.05 * load)
    raise RuntimeError(f"vertical load balance with creep forces did not converge: residual "
                       f"{float(np.max(np.abs(r)))} N")


def main(shifts_mm=np.arange(0.0, 10.01, 0.5), yaw_per_mm: float = 2.4e-3,
         load: float = 1.0e4, G: float = 82e9, nu: float = 0.28, V: float = 2.0,
         mu: float = 0.3) -> dict:
    """Run case A-2.2; returns ``{"cases": [...], "jump_y_mm": float}``."""
    ws, section, y_top = setup()
    mat = Material.from_shear(G, nu)
    cases = []
    for yb in np.asarray(shifts_mm, dtype=float):
        yaw_b = yaw_per_mm * yb
        pose = WheelsetPose(station=STATION, y=-yb * 1e-3, yaw=-yaw_b)
        eq, cr, rate = loaded_state(ws, section, pose, load, mat, V, mu, G, nu)
        rr = {s: float(eq[s].contacts.rolling_radius[np.argmax(eq[s].N)]) for s in
              ("left", "right")}
        cases.append({"y_mm": float(yb), "yaw_mrad": float(yaw_b * 1e3),
                      "delta_r_mm": (rr["right"] - rr["left"]) * 1e3,
                      "roll_mrad": float(eq.pose.roll * 1e3), "pitch_rate": float(rate),
                      "left": _contacts(eq.left, y_top, cr["left"]),
                      "right": _contacts(eq.right, y_top, cr["right"])})
    # flange contact: the first shift with a right-wheel contact on the flange (angle > 30 deg)
    jump = next((c["y_mm"] for c in cases
                 if any(p["contact_angle_deg"] > 30.0 for p in c["right"])), None)
    return {"cases": cases, "jump_y_mm": jump}


def _write_json(path: str, data: dict) -> None:
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump({"cases": data["cases"]}, fh, indent=1)
    os.replace(tmp, path)


def _print(res: dict) -> None:
    print("y [mm] yaw [mrad] roll [mrad] dr [mm] | wheel y, rail y [mm], angle [deg], N [kN], "
          "a x b [mm], pmax [MPa], xi, eta [1e-3], phi [1/m], Fx, Fy [kN] per contact (L | R)")
    for c in res["cases"]:
        def fmt(lst):
            return "; ".join(f"{p['wheel_y_mm']:6.2f} {p['rail_y_mm']:6.2f} "
                             f"{p['contact_angle_deg']:5.1f} {p['N'] / 1e3:5.2f} "
                             f"{p['a_mm']:4.1f}x{p['b_mm']:4.1f} {p['pmax_MPa']:5.0f} "
                             f"{p['creep'][0] * 1e3:6.2f} {p['creep'][1] * 1e3:6.2f} "
                             f"{p['creep'][2] * 1e3:6.3f} {p['Fx'] / 1e3:5.2f} "
                             f"{p['Fy'] / 1e3:5.2f}"
                             for p in lst)
        print(f"{c['y_mm']:5.1f} {c['yaw_mrad']:6.1f} {c['roll_mrad']:7.3f} "
              f"{c['delta_r_mm']:7.3f} | {fmt(c['left'])} | {fmt(c['right'])}")
    print(f"contact jumps to the flange at y = {res['jump_y_mm']} mm")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", metavar="PATH", help="write the cases as JSON to PATH")
    ap.add_argument("--yaw-per-mm", type=float, default=2.4,
                    help="yaw per mm of lateral shift, mrad/mm (default 2.4)")
    ap.add_argument("--load", type=float, default=10.0, help="vertical load per wheel, kN "
                    "(default 10)")
    ap.add_argument("--speed", type=float, default=2.0, help="forward speed, m/s (default 2)")
    ap.add_argument("--mu", type=float, default=0.3, help="Coulomb friction (default 0.3)")
    args = ap.parse_args()
    res = main(yaw_per_mm=args.yaw_per_mm * 1e-3, load=args.load * 1e3, V=args.speed,
               mu=args.mu)
    _print(res)
    if args.json:
        _write_json(args.json, res)
