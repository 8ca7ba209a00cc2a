"""Each example exposes main() returning key numbers; check them against what they claim."""

import importlib.util
from pathlib import Path



EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_c2_cubic_rail():
    res = load("c2_cubic_rail").main()
    c1, c2, q = res["C1 cubic"], res["C2 cubic"], res["quintic"]
    # C2 without raising the order: no curvature jump, fewer coordinates than the C1 mesh
    assert c2["curvature_jump"] < 1e-12 < c1["curvature_jump"]
    assert c2["coordinates"] == 3 * (12 + 3) < c1["coordinates"] == 6 * 13
    assert q["curvature_jump"] < 1e-12
    # every mesh is its B-spline to rounding
    for r in res.values():
        assert r["spline_vs_mesh"] < 1e-9
    assert (c1["spline_degree"], c1["spline_controls"]) == (3, 2 * 12 + 2)
    assert (c2["spline_degree"], c2["spline_controls"]) == (3, 12 + 3)
    assert (q["spline_degree"], q["spline_controls"]) == (5, 3 * 12 + 3)
    assert q["position_error"] < c1["position_error"]
    assert c2["position_error"] < 1e-3


def test_default_track(tmp_path):
    mod = load("default_track")
    res = mod.main(element_length=5.0)
    for side in ("left", "right"):
        r = res[side]
        assert r["joints"] == 4  # the four cant ramp ends are kinks of each rail
        assert r["spline_vs_mesh"] < 1e-9
        assert r["position_error"] < 1e-5 and r["curvature_error"] < 1e-6
    # the inner (left) rail of this right-cant, left-hand curve is shorter than the outer one
    assert res["left"]["rail_length"] < res["length"] < res["right"]["rail_length"]
    # relative pitch in the spirals equals the cant gradient in the small-bank limit: the rail
    # heights differ by the cant h, which grows linearly over the ramp length L, so the rail
    # pitches differ by h / L
    assert abs(res["max_relative_pitch"] - res["cant_gradient"]) < 0.01 * res["cant_gradient"]
    written = mod.write_outputs(res, tmp_path)
    import trimesh

    stl = trimesh.load(tmp_path / "left_rail.stl")
    assert stl.faces.shape[0] > 1000
    rows = (tmp_path / "rails.csv").read_text().splitlines()
    assert len(rows) == res["stations"].size + 1
    assert not any(p.suffix == ".tmp" for p in tmp_path.iterdir())
    assert all(p.exists() for p in written)


def test_flexible_pendulum():
    """Energy is conserved with rho_inf = 1 and all three element types agree on the stretch
    (the C2-constrained cubic has no axial hourglass mode)."""
    res = load("flexible_pendulum").main(t_end=0.4, n_elements=8, dt=1e-3)
    stretch = {k: r["max_stretch"] for k, r in res.items()}
    for r in res.values():
        assert r["energy_drift"] < 1e-3
    assert stretch["Cable3"] > 0.05  # a soft cable stretches visibly
    assert abs(stretch["C2 Cable3"] - stretch["Cable5"]) < 0.1 * stretch["Cable5"]
    assert abs(stretch["Cable3"] - stretch["Cable5"]) < 0.1 * stretch["Cable5"]
