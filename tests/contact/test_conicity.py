"""Tests of contact.conicity: Delta r tables and EN 15302 Annex B equivalent conicity.

References: the conical 1:20 wheelset (Delta r = 2 tan(gamma) y, conicity tan(gamma) for every
amplitude before flange contact; Klingel wavelength 2 pi sqrt(r0 e0 / tan(gamma))); for a
nonlinear Delta r, the period of the kinematic equation y'' = -Delta r(y) / (2 e0 r0)
integrated independently with scipy's solve_ivp.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from contact.conicity import equivalent_conicity, rolling_radius_table
from contact.errors import ContactError
from contact.wheels import WheelProfile, Wheelset, WheelsetPose
from tests.contact.test_search import STATION, TAPER, crown_rail, section_for


@pytest.fixture(scope="module")
def conical():
    ws = Wheelset(WheelProfile.conical(TAPER), WheelProfile.conical(TAPER), radius=0.46,
                  pose=WheelsetPose(station=STATION))
    return ws, section_for(crown_rail(half_width=0.035))


def test_conical_delta_r_and_conicity(conical):
    ws, sec = conical
    y = np.linspace(-0.006, 0.006, 121)
    tab = rolling_radius_table(ws, sec, y)
    assert_allclose(tab.delta_r, 2 * TAPER * y, atol=5e-9)
    assert_allclose(tab.contact_angle, np.arctan(TAPER), atol=1e-7)
    lam = equivalent_conicity(y, tab.delta_r, np.arange(1, 6) * 1e-3)
    assert_allclose(lam, TAPER, atol=2e-5)


def test_table_mirrors_for_mirrored_shift(conical):
    ws, sec = conical
    y = np.linspace(-0.005, 0.005, 11)
    a = rolling_radius_table(ws, sec, y)
    b = rolling_radius_table(ws, sec, -y)
    assert_allclose(a.delta_r, -b.delta_r, atol=1e-12)
    assert_allclose(a.wheel_y, b.wheel_y[:, ::-1], atol=1e-12)


def test_annex_b_linear_is_exact():
    y = np.linspace(-0.01, 0.01, 201)
    for lam in (0.02, 0.15, 0.4):
        assert_allclose(equivalent_conicity(y, 2 * lam * y, [0.001, 0.004, 0.008]), lam,
                        rtol=1e-9)


def ode_conicity(dr, amplitude, e0=0.75, r0=0.46):
    """Wavelength of y'' = -dr(y) / (2 e0 r0) released at rest from -amplitude (symmetric dr:
    at rest again at +amplitude after half a wavelength); tan(g) = 4 pi^2 e0 r0 / L^2."""

    def rhs(x, s):
        return [s[1], -dr(s[0]) / (2 * e0 * r0)]

    def back(x, s):
        return s[1]

    back.direction = -1.0  # y' crosses zero downwards: the right turning point, half a period
    y1 = -amplitude
    sol = solve_ivp(rhs, (0.0, 500.0), [y1, 0.0], method="DOP853", events=back, rtol=1e-11,
                    atol=1e-14)
    period = 2.0 * sol.t_events[0][0]
    return 4 * np.pi**2 * e0 * r0 / period**2


def test_annex_b_against_ode_period_for_cubic_delta_r():
    # symmetric nonlinear Delta r = 2 lam y + c y^3: turning points at -+a
    lam, c = 0.1, 4000.0

    def dr(y):
        return 2 * lam * y + c * y**3

    y = np.arange(-0.012, 0.01201, 1e-4)
    for a in (0.002, 0.005, 0.008):
        ref = ode_conicity(dr, a)
        assert_allclose(equivalent_conicity(y, dr(y), [a]), ref, rtol=2e-4)


def test_bad_input():
    y = np.linspace(-0.01, 0.01, 21)
    with pytest.raises(ContactError, match="increase"):
        equivalent_conicity(y[::-1], y, [0.001])
    with pytest.raises(ContactError, match="NaN"):
        equivalent_conicity(y, np.where(y > 0, np.nan, y), [0.001])
    with pytest.raises(ContactError, match="zero crossing"):
        equivalent_conicity(y, y + 1.0, [0.001])
    with pytest.raises(ContactError, match="amplitude"):
        equivalent_conicity(y, y, [-0.001])
    # amplitudes beyond the table are NaN, not extrapolated
    assert np.isnan(equivalent_conicity(y, y, [0.02])[0])
