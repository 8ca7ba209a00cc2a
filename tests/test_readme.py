"""The README's tour runs as written and prints what it claims."""

import contextlib
import io
import os
import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parent.parent / "README.md"


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    """The namespace after running every ``python`` block of the README in order, once (in a
    temporary folder: the tour writes files)."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert blocks, "README has no python example"
    ns: dict = {}
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("readme"))
    with contextlib.ExitStack() as stack:
        stack.callback(os.chdir, here)
        stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
        for code in blocks:
            exec(compile(code, "README.md", "exec"), ns)
    return ns


def test_readme_geometry_claims(tour):
    ns = tour
    n = ns["x"].size  # nodes; a C2 cubic on n - 1 simple knot spans has n + 2 control points
    assert ns["spl"].k == 3 and ns["spl"].c.shape == (n + 2, 3)
    assert np.abs(ns["back"].q - ns["c2"].q).max() < 1e-12
    assert ns["B"].shape == (6 * n, 3 * (n + 2))
    assert np.unique(ns["spl"].t, return_counts=True)[1][1:-1].tolist() == [1] * (n - 2)


def test_readme_mechanics_and_track_claims(tour):
    ns = tour
    tip = ns["res"].mesh.r[-1] - (2.0, 0.0, 0.0)
    # the converged tip of this cantilever (PL^2/EI = 3, EA = 2.07e9), Exudyn
    # Examples/ANCFcantileverTest.py; 16 Cable3 elements are within 2e-6 of it
    np.testing.assert_allclose(tip[:2], [-0.508537304326, -1.207239854550], atol=2e-6)
    assert np.all(np.diff(ns["omega"]) >= 0) and ns["omega"][0] > 0
    pitch = ns["rails"].relative_pitch(ns["u"])
    np.testing.assert_allclose(abs(pitch[1]), 0.12 / 90, rtol=0.01)
    assert abs(pitch[0]) < 1e-12
    assert ns["meshes"]["left"].joints.size == 4


def test_readme_contact_and_cad_claims(tour):
    ns = tour
    nc = ns["nc"]
    # the right wheel's normal forces carry its 10 kN vertical load
    vertical = np.sum(nc.N * np.cos(nc.contacts.contact_angle))
    np.testing.assert_allclose(vertical, 1e4, rtol=0.02)
    assert 0.0 < float(ns["equivalent_conicity"](ns["table"].y, ns["table"].delta_r,
                                                 [0.003])[0]) < 1.0
    assert sorted(f.name for f in ns["files"]) == ["left_rail.stl", "rails.dxf", "rails.igs",
                                                     "rails.stp", "right_rail.stl"]
    assert abs(ns["f"].Fx) > 0.0 and abs(ns["f"].Fx) <= 0.3 * nc.N[0]


def test_readme_beam_claims(tour):
    sec = tour["sec_b"]
    P, L = 62500.0, 2.0
    timoshenko = P * L**3 / (3 * sec.E * sec.I_z) + P * L / (sec.k_y * sec.G * sec.A)
    np.testing.assert_allclose(tour["tip"][1], timoshenko, rtol=1e-6)
