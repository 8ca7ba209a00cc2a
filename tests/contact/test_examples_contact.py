"""The contact examples: main() numbers and the JSON shapes the acceptance checks read."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
from numpy.testing import assert_allclose

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_manchester_example(tmp_path):
    mod = load("manchester_benchmark")
    res = mod.main(shifts_mm=[0.0, 3.0, 7.0])
    c0, c3, c7 = res["cases"]
    # centred symmetric wheelset: no rolling radius difference, no roll
    assert abs(c0["delta_r_mm"]) < 1e-6 and abs(c0["roll_mrad"]) < 1e-6
    for c in res["cases"]:
        for side in ("left", "right"):
            pts = c[side]
            # each wheel carries 10 kN vertically with normal and creep forces (the lateral
            # creep force of the benchmark convention, on the wheel's contact plane, has the
            # vertical component -+ Fy sin(delta) on the right/left wheel)
            sgn = -1.0 if side == "right" else 1.0
            fz = sum(p["N"] * np.cos(np.radians(p["contact_angle_deg"]))
                     + sgn * p["Fy"] * np.sin(np.radians(p["contact_angle_deg"])) for p in pts)
            assert_allclose(fz, 1e4, rtol=1e-4)
            # contacts ordered from the field side
            ys = [p["wheel_y_mm"] for p in pts]
            assert ys == sorted(ys, reverse=True)
    # at 7 mm the right flange is in contact (steep angle), the left wheel on its tread
    assert max(p["contact_angle_deg"] for p in c7["right"]) > 45.0
    assert max(p["contact_angle_deg"] for p in c7["left"]) < 5.0
    assert c7["delta_r_mm"] > c3["delta_r_mm"] > 0.0
    assert c7["yaw_mrad"] == 2.4 * 7.0
    path = tmp_path / "mb.json"
    mod._write_json(str(path), res)
    data = json.loads(path.read_text())
    keys = {"wheel_y_mm", "rail_y_mm", "contact_angle_deg", "N", "a_mm", "b_mm", "pmax_MPa"}
    assert set(data) == {"cases"}
    assert all(keys <= set(p) for c in data["cases"] for p in c["left"] + c["right"])
    assert {"y_mm", "yaw_mrad", "delta_r_mm", "left", "right"} <= set(data["cases"][0])
    # tangential fields, benchmark sign convention: xi > 0 on the right wheel (larger rolling
    # radius), < 0 on the left, eta > 0 on both (positive shift and yaw)
    for c in data["cases"]:
        for p in c["left"] + c["right"]:
            assert len(p["creep"]) == 3 and all(np.isfinite([p["Fx"], p["Fy"], *p["creep"]]))
    for c in data["cases"][1:]:
        main = {s: max(c[s], key=lambda p: p["N"]) for s in ("left", "right")}
        assert main["right"]["creep"][0] > 0.0 > main["left"]["creep"][0]
        assert main["right"]["creep"][1] > 0.0 and main["left"]["creep"][1] > 0.0


def test_manchester_creep_is_linear_theory_at_small_creepage():
    """With a friction far above saturation FASTSIM is Kalker's linear theory, in the
    benchmark's convention too: Fx = -G c^2 C11 xi, Fy = -G c^2 (C22 eta + c C23 phi)."""
    from contact.equilibrium import Material, equilibrium
    from contact.kalker import linear_forces
    from contact.wheels import WheelsetPose

    mod = load("manchester_benchmark")
    ws, section, _ = mod.setup()
    G, nu = 82e9, 0.28
    pose = WheelsetPose(station=mod.STATION, y=-2e-3, yaw=-4.8e-3)
    eq = equilibrium(ws, section, (1e4, 1e4), pose, Material.from_shear(G, nu))
    rows, rate, _ = mod.creep_forces(eq, section, ws, V=2.0, mu=100.0, G=G, nu=nu, nx=200)
    for s in ("left", "right"):
        nc = eq[s]
        on = nc.N > 0
        c = mod._contacts(nc, 0.0, rows[s])
        xi, eta, phi = (np.array([p["creep"][j] for p in c]) for j in range(3))
        Fx, Fy, _ = linear_forces(xi, eta, phi * 1e3, nc.a[on], nc.b[on], G, nu)
        assert_allclose([p["Fx"] for p in c], Fx, rtol=1e-2)  # grid error 0.5 %
        assert_allclose([p["Fy"] for p in c], Fy, rtol=1e-2)
    assert 2.0 / 0.47 < rate < 2.0 / 0.45


def test_en15302_example(tmp_path):
    mod = load("en15302_conicity")
    res = mod.main(cases=("E1", "E5"))
    y, dr = res["_dr"]["E1"]
    # symmetric case: Delta r is odd in y; E5 adds the (920 - 918)/2 mm radius offset at y=0
    assert_allclose(dr, -dr[::-1], atol=1e-5)  # mm; the gap is flat where the contact jumps
    y5, dr5 = res["_dr"]["E5"]
    assert_allclose(dr5[np.argmin(np.abs(y5))] - dr[np.argmin(np.abs(y))], 1.0, atol=1e-9)
    lam = np.array(res["E1"]["conicity"], dtype=float)
    assert np.all(np.isfinite(lam)) and np.all((lam > 0.0) & (lam < 1.0))
    path = tmp_path / "en.json"
    mod._write_json(str(path), res)
    data = json.loads(path.read_text())
    assert set(data) == {"E1", "E5"}
    assert set(data["E1"]) == {"amplitude_mm", "conicity"}
    assert data["E1"]["amplitude_mm"][0] == 1.0 and data["E1"]["amplitude_mm"][-1] == 7.0
