"""The README's tour runs as written and prints what it claims."""

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parent.parent / "README.md"


@pytest.fixture(scope="module")
def tour():
    """The namespace after running every ``python`` block of the README in order, once."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert blocks, "README has no python example"
    ns: dict = {}
    with contextlib.redirect_stdout(io.StringIO()):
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
