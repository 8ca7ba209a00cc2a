"""contact.run: exact against shared rail geometry along tangents, curves and spirals."""

from __future__ import annotations

import numpy as np
import pytest

from contact.errors import ContactError
from contact.run import SharedFrameSweep, Vehicle, run
from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral
from track.profiles import RailProfile
from track.rails import RailPair
from track.scenarios import TrackScenario

FORCES = [f"{s}_{c}" for s in ("left", "right") for c in ("Fx", "Fy", "Fz", "Mz")]


def _track(hand: float = 1.0, R: float = 500.0, Ls: float = 80.0, h: float = 0.12,
           La: float = 60.0, Lt: float = 30.0) -> TrackScenario:
    """Tangent, clothoid with a linear cant ramp, arc, at zero grade; ``hand=-1`` mirrors."""
    k = hand / R
    side = "right" if hand > 0 else "left"
    horizontal = [Line(Lt), Spiral(Ls, 0.0, k), Arc(La, k)]
    cants = [Cant.superelevation(Lt, 0.0, 0.0, side=side),
             Cant.superelevation(Ls, 0.0, h, side=side),
             Cant.superelevation(La, h, h, side=side)]
    al = Alignment(horizontal, [Grade(Lt + Ls + La, 0.0)], cants, rail_head_distance=1.5)
    return TrackScenario("test", al, RailPair(al), RailProfile.uic60(inclination="1:40"))


@pytest.fixture(scope="module")
def track_l():
    return _track(1.0)


@pytest.fixture(scope="module")
def exact_run(track_l):
    u = np.array([10.0, 20.0, 60.0, 90.0, 125.0, 150.0, 160.0])
    return u, run(track_l, stations=u, rails="exact", grid=12, speed=25.0)


def _scale(res, col):
    return max(1.0, float(np.abs(res.table[f"{col}_exact"]).max()))


def test_shared_frame_sweep_is_the_track_frame(track_l):
    sw = SharedFrameSweep(track_l.rails.left, track_l.alignment)
    u = np.array([5.0, 70.0, 120.0])
    s = sw.sweep(u, 1)
    np.testing.assert_allclose(s.frame, track_l.alignment.frame(u), atol=1e-15)
    np.testing.assert_allclose(s.position, track_l.rails.left.position(u), atol=1e-15)
    # frame derivative against a wider central difference
    h = 1e-2
    fd = (track_l.alignment.frame(u + h) - track_l.alignment.frame(u - h)) / (2 * h)
    np.testing.assert_allclose(s.frame_u, fd, atol=1e-6)


def test_difference_vanishes_on_tangent_and_constant_curve(exact_run):
    u, res = exact_run
    T = res.table
    flat = (u < 30.0) | (u > 110.0)  # tangent and arc (constant cant, zero grade)
    assert np.all(np.abs(T["relative_pitch"][flat]) < 1e-12)
    for col in FORCES:
        d = T[f"{col}_exact"][flat] - T[f"{col}_shared"][flat]
        assert np.all(np.abs(d) <= 1e-7 * _scale(res, col)), (col, d)
    assert np.all(np.abs(T["longitudinal_angle_exact"][flat]) < 1e-12)
    assert np.all(np.abs(T["longitudinal_angle_shared"]) < 1e-14)


def test_spiral_difference_appears_with_the_predicted_sign(exact_run):
    u, res = exact_run
    T = res.table
    sp = (u > 30.0) & (u < 110.0)
    # the exact longitudinal directions are pitched by the rails' relative pitch
    np.testing.assert_allclose(T["longitudinal_angle_exact"][sp], T["relative_pitch"][sp],
                               rtol=1e-9, atol=1e-13)
    # cant rising on the right rail: left rail frame pitched down, right up (Delta beta < 0)
    assert np.all(T["relative_pitch"][sp] < -1e-4)
    # shared geometry: the wheels climb with the rails (roll of the track frame) while the
    # contact plane stays level, a spurious lateral creepage of first order in the pitch:
    # eta_shared - eta_exact = beta_side * sin(contact angle) on each wheel (left: +, right:
    # mirrored), beta_L = -beta_R = Delta beta / 2
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        beta = sgn * 0.5 * T["relative_pitch"][sp]
        pred = sgn * beta * np.sin(T[f"{side}_contact_angle_exact"][sp])
        got = T[f"{side}_eta_shared"][sp] - T[f"{side}_eta_exact"][sp]
        np.testing.assert_allclose(got, pred, rtol=0.05)
        assert np.all(np.abs(T[f"{side}_Fy_diff"][sp]) > 1e-3 * _scale(res, f"{side}_Fy"))


def test_left_and_right_hand_spirals_mirror(track_l):
    u = np.array([20.0, 55.0, 95.0, 140.0])
    a = run(track_l, stations=u, rails="exact", grid=10, lateral_shift=0.002, yaw=1e-3).table
    b = run(_track(-1.0), stations=u, rails="exact", grid=10, lateral_shift=-0.002,
            yaw=-1e-3).table
    np.testing.assert_allclose(b["relative_pitch"], -a["relative_pitch"], atol=1e-12)
    for g in ("exact", "shared"):
        np.testing.assert_allclose(b[f"longitudinal_angle_{g}"], -a[f"longitudinal_angle_{g}"],
                                   atol=1e-12)
        for comp, sgn in (("Fx", 1.0), ("Fy", -1.0), ("Fz", 1.0), ("Mz", -1.0), ("N", 1.0)):
            for s, m in (("left", "right"), ("right", "left")):
                ref = a[f"{s}_{comp}_{g}"]
                np.testing.assert_allclose(b[f"{m}_{comp}_{g}"], sgn * ref,
                                           atol=1e-6 * max(1.0, float(np.abs(ref).max())))


def test_ancf_rails_converge_to_the_exact_rails(track_l):
    u = np.array([45.0, 75.0, 100.0])
    ex = run(track_l, stations=u, rails="exact", grid=10).table
    errs = []
    hs = [10.0, 5.0, 2.5]
    for h in hs:
        an = run(track_l, stations=u, rails="ancf", element_length=h, grid=10).table
        errs.append(max(float(np.abs(an[f"{c}_exact"] - ex[f"{c}_exact"]).max())
                        for c in FORCES))
    assert errs[-1] < errs[0]
    order = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert order > 1.5, (errs, order)


def test_quasistatic_constant_curve_balances_cant_deficiency():
    """Hand check: on a constant curve the lateral wheel-rail forces of the wheelset equal
    m (V^2/R cos(phi) - g sin|phi|), m = 2 Q0 / g, and the yaw moment the steering moment."""
    sc = _track(1.0, R=400.0, h=0.10)
    V = 30.0
    veh = Vehicle(wheel_load=70e3, cg_height=1.0, yaw_stiffness=2e6)
    u = np.array([150.0, 160.0])
    res = run(sc, stations=u, mode="quasistatic", speed=V, vehicle=veh, rails="exact",
              grid=10, tol=1e-6)
    T = res.table
    phi = np.arcsin(0.10 / 1.5)
    m = 2 * 70e3 / 9.80665
    F_hand = m * (V**2 / 400.0 * np.cos(phi) - 9.80665 * np.sin(phi))
    np.testing.assert_allclose(T["cant_deficiency_force"], F_hand, rtol=1e-5)
    for g in ("exact", "shared"):
        Y = T[f"left_Y_{g}"] + T[f"right_Y_{g}"]
        np.testing.assert_allclose(Y, F_hand, rtol=1e-6, atol=1.0)
    # exact = shared on the constant curve, to the tolerance of the force balances
    for col in FORCES:
        np.testing.assert_allclose(T[f"{col}_exact"], T[f"{col}_shared"],
                                   atol=2e-5 * _scale(res, col))
    # load transfer to the outer (right) wheel: F h / (2 e0), carried by the normal forces
    dQ = F_hand * 1.0 / 1.5
    Qn = {s: T[f"{s}_Q_exact"] - T[f"{s}_Fz_exact"] for s in ("left", "right")}
    np.testing.assert_allclose(Qn["right"] - Qn["left"], 2 * dQ, rtol=2e-5)
    np.testing.assert_allclose(Qn["right"] - Qn["left"], 2 * T["cant_deficiency_force"] / 1.5,
                               rtol=1e-9)
    np.testing.assert_allclose(Qn["right"] + Qn["left"], 2 * 70e3, rtol=1e-9)


def test_bogie_rows_and_bad_input(track_l):
    res = run(track_l, stations=[60.0, 70.0], vehicle=Vehicle(semi_wheelbase=1.25),
              rails="exact", grid=8)
    assert res.table["wheelset"].tolist() == [0, 1, 0, 1]
    np.testing.assert_allclose(res.table["u"], [61.25, 58.75, 71.25, 68.75])
    with pytest.raises(ContactError, match="increase"):
        run(track_l, stations=[5.0, 4.0])
    with pytest.raises(ContactError, match="mode"):
        run(track_l, stations=[5.0], mode="dynamic")
    with pytest.raises(ContactError, match="speed"):
        run(track_l, stations=[5.0], speed=float("nan"))
    with pytest.raises(ContactError, match="lateral_shift"):
        run(track_l, stations=[5.0, 6.0], lateral_shift=[0.0, 0.0, 0.0])
    with pytest.raises(ContactError, match="outside"):
        run(track_l, stations=[1000.0])


def test_main_job_writes_the_wheelset_columns(tmp_path):
    import csv

    from contact.job import run_job
    from contact.scenario import Scenario

    summary = run_job(Scenario(exports=(), station_step=10.0, element_length=10.0, speed=25.0),
                      tmp_path, progress=False, plots=False)
    with open(tmp_path / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    cols = rows[0].keys()
    need = ["u", "relative_pitch", "longitudinal_angle_exact", "longitudinal_angle_shared"] + [
        f"{s}_{c}_{g}" for s in ("left", "right") for c in ("Fx", "Fy", "Mz")
        for g in ("exact", "shared")]
    assert all(c in cols for c in need), [c for c in need if c not in cols]
    rp = np.array([float(r["relative_pitch"]) for r in rows])
    la = np.array([float(r["longitudinal_angle_exact"]) for r in rows])
    # the ANCF rail frames pitch like the exact ones up to the mesh's tangent error
    np.testing.assert_allclose(la, rp, atol=2e-6)
    assert summary["wheelset"]["forces"]["left_Fy"]["max_diff"] > 10.0
    assert "Wheelset run" in (tmp_path / "report.md").read_text()


@pytest.mark.slow
def test_spiral_creep_study_example(tmp_path):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "spiral_creep_study.py"
    spec = importlib.util.spec_from_file_location("spiral_creep_study", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    key = mod.main(["--quick", "--out", str(tmp_path), "--no-plots", "--workers", "1",
                    "--quasistatic"])
    assert key["bogie_max_residual"] <= 1e-5 and key["bogie_stations"] > 80
    # 150 mm over 100 m: relative pitch ~ the cant gradient 1.5 mrad (1/cos(phi) above it)
    assert 1.5 < key["max_relative_pitch_mrad"] < 1.52
    assert abs(key["max_longitudinal_angle_mrad"] - key["max_relative_pitch_mrad"]) < 1e-3
    # the lateral creep force differs at first order, the longitudinal one barely
    assert key["left_Fy_diff_rel"] > 0.05 and key["left_Fx_diff_rel"] < 0.005
    assert 0.9 < key["dFy_per_cant_gradient_slope"] < 1.15
    assert key["ancf_error_order"] > 3.0


def test_batched_rigid_contact_equals_the_per_station_search(track_l):
    """The batched kernel against contact.equilibrium.rigid_contact on the same surfaces."""
    from contact.equilibrium import rigid_contact
    from contact.run import default_wheelset
    from contact.search import TrackSection
    from contact.wheels import WheelsetPose

    u = np.array([45.0, 100.0])
    y, yaw = 0.003, -1.5e-3
    T = run(track_l, stations=u, rails="exact", grid=8, lateral_shift=y, yaw=yaw,
            geometries=("exact",)).table
    ws = default_wheelset()
    surf = track_l.surfaces()
    for i, ui in enumerate(u):
        pose, cs = rigid_contact(ws, TrackSection(surf, float(ui)),
                                 WheelsetPose(station=float(ui), y=y, yaw=yaw))
        assert abs(pose.z - T["z_exact"][i]) < 1e-8
        assert abs(pose.roll - T["roll_exact"][i]) < 1e-8
        for side in ("left", "right"):
            k = int(np.argmin(cs[side].gap))
            assert abs(cs[side].rail_y[k] - T[f"{side}_rail_y_exact"][i]) < 2e-6
            assert abs(cs[side].contact_angle[k] - T[f"{side}_contact_angle_exact"][i]) < 1e-4


def test_scenario_wheelset_table(tmp_path):
    from contact.scenario import ScenarioError, load_scenario

    p = tmp_path / "s.toml"
    p.write_text('[wheelset]\nmode = "quasistatic"\nspeed = 30\ncreep_grid = 12\n'
                 'semi_wheelbase = 1.25\nsurfaces = "exact"\n')
    sc = load_scenario(p)
    assert (sc.mode, sc.speed, sc.creep_grid, sc.semi_wheelbase, sc.surfaces) == (
        "quasistatic", 30.0, 12, 1.25, "exact")
    for body, key in (('mode = "dynamic"', "mode"), ("speed = -1.0", "speed"),
                      ('surfaces = "bspline"', "surfaces"), ("creep_grid = 0", "creep_grid")):
        p.write_text(f"[wheelset]\n{body}\n")
        with pytest.raises(ScenarioError, match=rf"\[wheelset\] {key}"):
            load_scenario(p)


def test_quasistatic_non_strict_reports_the_residual(track_l):
    u = np.array([60.0, 150.0])
    T = run(track_l, stations=u, mode="quasistatic", rails="exact", grid=8, max_iterations=1,
            strict=False).table
    assert T["residual_exact"].shape == (2,) and np.all(T["residual_exact"] > 1e-5)
    with pytest.raises(ContactError, match="station"):
        run(track_l, stations=u, mode="quasistatic", rails="exact", grid=8, max_iterations=1)


# ------------------------------------------------------------------ quasi-static curving
FREIGHT = dict(wheel_load=110.3e3, cg_height=1.8)  # 22.5 t axle, loaded wagon


def _curve(hand: float, R: float = 600.0, h: float = 0.15) -> TrackScenario:
    """Tangent 30 m, clothoid 100 m with a linear cant ramp, arc 60 m (zero grade)."""
    return _track(hand, R=R, Ls=100.0, h=h, La=60.0, Lt=30.0)


def _bogie_moment(sc, res, about="wheelsets"):
    """Naive yaw moment (N m) on a rigid bogie from the contact arrays: the wheel-rail forces
    and spin moments of every contact, and the cant-deficiency forces at the wheelset centres
    (rebuilt from the alignment and the poses).

    ``about="wheelsets"``: each wheelset's moment about its centre and its own track normal
    ``k_i``, plus ``a_i`` times its net lateral force along its ``j_i`` (the balance the model
    states); ``"centre"``: all moments about the bogie centre and the track normal there (the
    rigid-body balance; equal to the former where the track has no twist)."""
    from contact.run import default_wheelset

    al = sc.alignment
    T = res.table
    C = res.contacts["exact"]
    n = C["N"].shape[0]
    uw = T["u"].reshape(n, 2)
    ub = uw.mean(axis=1)
    Ab, Rb = al.frame(ub), al.position(ub)
    r0 = default_wheelset().radius
    M = np.zeros(n)
    for i, a in enumerate((0.9, -0.9)):
        Ai = al.frame(uw[:, i])
        yi, zi = T["y_exact"].reshape(n, 2)[:, i], T["z_exact"].reshape(n, 2)[:, i]
        ci = al.position(uw[:, i]) + np.einsum("nij,nj->ni", Ai, np.stack(
            [np.zeros(n), yi, r0 + zi], axis=1))
        fr = C["frame"][:, i]
        f = (fr[..., 0] * C["Fx"][:, i, ..., None] + fr[..., 1] * C["Fy"][:, i, ..., None]
             + fr[..., 2] * C["N"][:, i, ..., None])
        spin = fr[..., 2] * C["Mz"][:, i, ..., None]
        Freq = T["cant_deficiency_force"].reshape(n, 2)[:, i]
        inert = -Freq[:, None] * Ai[:, :, 1]
        if about == "wheelsets":
            k = Ai[:, :, 2]
            mz = np.cross(C["position"][:, i] - ci[:, None, None, :], f) + spin
            Y = np.einsum("nwki,ni->n", f, Ai[:, :, 1])
            M += np.einsum("nwki,ni->n", mz, k) + a * (Y - Freq)
        else:
            k = Ab[:, :, 2]
            mz = np.cross(C["position"][:, i] - Rb[:, None, None, :], f) + spin
            M += np.einsum("nwki,ni->n", mz, k)
            M += np.einsum("ni,ni->n", np.cross(ci - Rb, inert), k)
    return M


BOGIE_CURVE = dict(R=200.0, h=0.10)
BOGIE_SPEED = 20.0


@pytest.fixture(scope="module")
def bogie_runs():
    """A rigid freight bogie (1.8 m wheelbase) through the spiral and the 200 m arc at
    20 m/s (cant deficiency 206 mm) in a left-hand and the mirrored right-hand curve: the
    leading outer wheel in two-point contact on its flange root and its flange."""
    u = np.array([40.0, 80.0, 110.0, 150.0, 175.0])
    veh = Vehicle(semi_wheelbase=0.9, **FREIGHT)
    out = {}
    for hand in (1.0, -1.0):
        out[hand] = run(_curve(hand, **BOGIE_CURVE), stations=u, mode="quasi-static",
                        speed=BOGIE_SPEED, vehicle=veh, rails="exact", grid=16,
                        geometries=("exact",), tol=1e-5)
    return u, veh, out


def test_quasistatic_bogie_converges_in_flange_contact(bogie_runs):
    _, veh, out = bogie_runs
    T = out[1.0].table
    # strict=True (default): every station converged; the residual column says so
    assert np.all(T["residual_exact"] <= 1e-5)
    lead = T["wheelset"] == 0
    arc = lead & (T["u"] > 131.0)
    # the leading outer (right) wheel runs on its flange root, far from the tread's 3-7 deg,
    # and touches its flange (70 deg) as well: two-point contact, both loaded
    assert np.all(T["right_contact_angle_exact"][arc] > 0.5)
    assert np.all(T["right_YQ_exact"][arc] > 0.3)
    C = out[1.0].contacts["exact"]
    sc = _curve(1.0, **BOGIE_CURVE)
    k = sc.alignment.frame(T["u"]).reshape(-1, 2, 3, 3)[..., :, 2]
    ang = np.arccos(np.clip(np.einsum("nwski,nwi->nwsk", C["normal"], k), -1.0, 1.0))
    arc_st = T["u"][lead] > 131.0
    lead_right = ang[arc_st, 0, 1]
    N_lr = C["N"][arc_st, 0, 1]
    assert np.all(np.sum(N_lr * (lead_right > 1.15), axis=-1) > 1e3)  # flange, > 66 deg
    assert np.all(np.sum(N_lr * (lead_right < 0.8), axis=-1) > 1e4)  # flange root
    # hand check of the lateral balance: all wheels' lateral forces against
    # m (V^2 kappa cos(phi) - g sin(phi)) per wheelset in the arc, m = 2 Q0 / g
    R, h = BOGIE_CURVE["R"], BOGIE_CURVE["h"]
    phi = np.arcsin(h / 1.5)
    m = 2 * veh.wheel_load / 9.80665
    F_hand = m * (BOGIE_SPEED**2 / R * np.cos(phi) - 9.80665 * np.sin(phi))
    Y = (T["left_Y_exact"] + T["right_Y_exact"]).reshape(-1, 2).sum(axis=1)
    ub = T["u"].reshape(-1, 2).mean(axis=1)
    np.testing.assert_allclose(Y[ub > 132.0], 2 * F_hand, rtol=0, atol=1e-5 * veh.wheel_load * 2)
    # naive yaw moments from the contact arrays: the model's balance everywhere, and the
    # rigid-body balance about the bogie centre in the arc (no twist there)
    Qe = veh.wheel_load * 0.75
    M = _bogie_moment(sc, out[1.0])
    assert np.all(np.abs(M) < 2e-5 * Qe), M
    Mc = _bogie_moment(sc, out[1.0], about="centre")
    assert np.all(np.abs(Mc[ub > 132.0]) < 2e-4 * Qe), Mc


def test_quasistatic_bogie_mirrors_left_and_right_hand_curves(bogie_runs):
    out = bogie_runs[2]
    a, b = out[1.0].table, out[-1.0].table
    for col, sgn, atol in (("y_exact", -1.0, 2e-7), ("yaw_exact", -1.0, 2e-7)):
        np.testing.assert_allclose(b[col], sgn * a[col], atol=atol)
    for s, m in (("left", "right"), ("right", "left")):
        np.testing.assert_allclose(b[f"{m}_Y_exact"], -a[f"{s}_Y_exact"], atol=5.0)
        np.testing.assert_allclose(b[f"{m}_Q_exact"], a[f"{s}_Q_exact"], atol=5.0)


def test_quasistatic_single_wheelset_every_station_converges():
    """A single freight wheelset along the whole spiral and arc (the station that failed the
    former finite-difference Newton solver included): strict, so any failure raises."""
    sc = _curve(1.0)
    res = run(sc, step=10.0, mode="quasistatic", speed=80 / 3.6, vehicle=Vehicle(**FREIGHT),
              rails="exact", grid=16, tol=1e-5)
    T = res.table
    for g in ("exact", "shared"):
        assert np.all(T[f"residual_{g}"] <= 1e-5)
        # lateral balance against the cant-deficiency force (hand formula on the arc)
        Y = T[f"left_Y_{g}"] + T[f"right_Y_{g}"]
        np.testing.assert_allclose(Y, T["cant_deficiency_force"], atol=1e-5 * 110.3e3)


def test_share_load_hertz_sharing_and_continuity():
    """Contacts apart: the classic sharing (naive root of sum ((d - g) cos / d1)^1.5 cos = Q);
    a minimum that separates starts unloaded; two minima swapping the lowest keep their
    loads (the rule does not depend on which is lower)."""
    from scipy.optimize import brentq

    from contact.run import _share_load

    cr = np.array([[0.99, 0.95]])
    ap1 = np.array([[2e-8, 5e-8]])
    Q = np.array([8e4])

    def naive(gap):
        def f(d):
            return np.sum((np.maximum(d - gap, 0) * cr / ap1) ** 1.5 * cr) - Q[0]
        d = brentq(f, 0.0, 1e-2, xtol=1e-16)
        return (np.maximum(d - gap, 0) * cr / ap1) ** 1.5

    inf = np.inf
    gap = np.array([[0.0, 2e-5]])
    N = _share_load(gap, np.array([[inf, 1e-3]]), np.array([[-1, 0]]), cr, ap1, Q)
    np.testing.assert_allclose(N, naive(gap), rtol=1e-8)
    np.testing.assert_allclose(np.sum(N * cr), Q, rtol=1e-9)
    # a minimum separating from the slope (col at its own gap) carries nothing, and little
    # just after
    N0 = _share_load(gap, np.array([[inf, 2e-5]]), np.array([[-1, 0]]), cr, ap1, Q)
    N1 = _share_load(gap, np.array([[inf, 2e-5 + 1e-9]]), np.array([[-1, 0]]), cr, ap1, Q)
    assert N0[0, 1] == 0.0 and 0.0 < N1[0, 1] < 1e-4 * Q[0]
    np.testing.assert_allclose(np.sum(N0 * cr), Q, rtol=1e-9)
    # swap: A (slot 0) lower by 1e-12, then B lower by 1e-12, with a low col between them
    c = 3e-6
    Na = _share_load(np.array([[0.0, 1e-12]]), np.array([[inf, c]]), np.array([[-1, 0]]),
                     cr, ap1, Q)
    Nb = _share_load(np.array([[1e-12, 0.0]]), np.array([[c, inf]]), np.array([[1, -1]]),
                     cr, ap1, Q)
    np.testing.assert_allclose(Na, Nb, rtol=1e-5)
    # the joined depth is shared: less on the shallower lobe than apart
    assert Na[0, 1] < naive(np.array([[0.0, 1e-12]]))[0, 1]


def test_bracket_solve_roots_jumps_and_missing_values():
    from contact.run import _bracket_solve

    calls = []

    def fun(x, idx):
        calls.append(idx.size)
        r = np.empty(x.size)
        for k, (xi, i) in enumerate(zip(x, idx)):
            if i == 0:
                r[k] = np.tanh(1e4 * (0.3 - xi))  # steep, decreasing
            elif i == 1:  # a jump from -1 to +2 at 0.5 (decreasing orientation)
                r[k] = (0.5 - xi) + (2.0 if xi < 0.5 else -1.0)
            else:  # no value beyond 0.8, root at 0.7
                r[k] = np.nan if xi > 0.8 else 0.7 - xi
        return r, x[:, None]

    out = _bracket_solve(fun, np.zeros(3), np.full(3, 0.01), 5.0, 1e-10, 1e-12, 200,
                         direction=-np.ones(3), max_step=0.25)
    assert out["ok"].all()
    x = (1 - out["lam"]) * out["a"] + out["lam"] * out["b"]
    np.testing.assert_allclose(x, [0.3, 0.5, 0.7], atol=1e-9)
    # the jump: a convex combination of its two sides with zero residual
    assert abs(out["b"][1] - out["a"][1]) <= 1e-12 and 0.0 < out["lam"][1] < 1.0
    np.testing.assert_allclose(out["lam"][1], 2.0 / 3.0, atol=1e-6)
    assert abs(out["f"][1]) < 1e-9
    assert max(calls) == 3 and out["evals"].max() < 200
