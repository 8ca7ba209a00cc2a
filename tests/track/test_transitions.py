"""Tests of track.transitions: IFC blend definitions (IFC 4.3 spiral entities), derivatives against
finite differences, integrals against scipy quadrature, the numba kernels against the numpy
implementation."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from track import _kernels, transitions
from track.errors import SegmentError, StationError

BLENDS = ["linear", "bloss", "cosine", "sine", "helmert", "viennese"]

# Independent transcriptions of the formulas of IFC 4.3 spiral entities (bSI IFC alignment tutorial).
REFERENCE = {
    "linear": lambda x: x,
    "bloss": lambda x: 3 * x**2 - 2 * x**3,
    "cosine": lambda x: (1 - np.cos(np.pi * x)) / 2,
    "sine": lambda x: x - np.sin(2 * np.pi * x) / (2 * np.pi),
    "helmert": lambda x: np.where(x <= 0.5, 2 * x**2, 1 - 2 * (1 - x) ** 2),
    "viennese": lambda x: 35 * x**4 - 84 * x**5 + 70 * x**6 - 20 * x**7,
}


@pytest.mark.parametrize("law", BLENDS)
def test_blend_matches_ifc_definition(law, rng):
    x = np.concatenate([[0.0, 0.5, 1.0], rng.uniform(0, 1, 200)])
    assert_allclose(transitions.blend(law, x), REFERENCE[law](x), rtol=1e-13, atol=1e-15)
    assert_allclose(transitions.blend(law, [0.0, 1.0]), [0.0, 1.0], atol=1e-15)


@pytest.mark.parametrize("law", BLENDS)
def test_blend_monotone(law):
    x = np.linspace(0, 1, 2001)
    assert np.all(np.diff(transitions.blend(law, x)) >= -1e-15)


@pytest.mark.parametrize("law", BLENDS)
@pytest.mark.parametrize("der", [1, 2, 3])
def test_blend_derivatives_vs_central_differences(law, der, rng):
    # away from the Helmert kink at 1/2 (its f'' jumps there)
    x = rng.uniform(0.02, 0.98, 100)
    x = x[np.abs(x - 0.5) > 0.02]
    h = 1e-4
    fd = (transitions.blend(law, x + h, der - 1) - transitions.blend(law, x - h, der - 1)) / (2 * h)
    scale = np.max(np.abs(fd)) + 1.0
    assert_allclose(transitions.blend(law, x, der), fd, atol=2e-6 * scale)


@pytest.mark.parametrize("law", BLENDS)
def test_blend_integral_vs_quad(law):
    x = np.linspace(0, 1, 11)
    ref = [quad(lambda t: float(REFERENCE[law](np.array(t))), 0, xi, epsabs=1e-13,
                epsrel=1e-14, points=[0.5] if 0.5 < xi else None)[0] for xi in x]
    assert_allclose(transitions.blend_integral(law, x), ref, atol=1e-14)
    # symmetric laws (f(1-x) = 1 - f(x)) integrate to 1/2
    assert_allclose(transitions.blend_integral(law, 1.0), 0.5, atol=1e-15)


@pytest.mark.parametrize("law", ["constant"] + BLENDS)
@pytest.mark.parametrize("der", [-1, 0, 1, 2, 3])
def test_kernel_blend_matches_numpy(law, der, rng):
    x = np.concatenate([[0.0, 0.5, 1.0], rng.uniform(0, 1, 64)])
    out = np.empty_like(x)
    _kernels._blend_vec(transitions.law_code(law), x, der, out)
    assert_allclose(out, transitions.blend(law, x, der), rtol=1e-13, atol=1e-12)


def test_constant_is_zero_blend():
    assert_allclose(transitions.blend("constant", [0.0, 0.3, 1.0]), 0.0, atol=0)


@pytest.mark.parametrize("alias, name", [("Clothoid", "linear"), ("biquadratic", "helmert"),
                                         ("HELMERTCURVE", "helmert"), ("sine-curve", "sine"),
                                         ("VienneseBend", "viennese")])
def test_aliases(alias, name):
    assert transitions.canonical_law(alias) == name


def test_unknown_law_names_it():
    with pytest.raises(SegmentError, match="spaghetti"):
        transitions.blend("spaghetti", 0.5)
    with pytest.raises(SegmentError, match="constant"):
        transitions.canonical_law("constant", transitions.HORIZONTAL_LAWS)


@pytest.mark.parametrize("t", [-0.1, 1.1, np.nan])
def test_parameter_outside_unit_interval(t):
    with pytest.raises(StationError):
        transitions.blend("bloss", [0.2, t])


def test_bad_derivative_order():
    with pytest.raises(SegmentError, match="4"):
        transitions.blend("bloss", 0.5, der=4)
