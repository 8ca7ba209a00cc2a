"""Tests of track.units against closed forms (degree of curve: AREMA chord and AASHTO arc
definitions; sin(phi) = h/b; equilibrium cant h = b V^2/(g R))."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from track import units
from track.errors import CantError, UnitError

FT = 0.3048


@pytest.mark.parametrize(
    "value, src, dst, expected",
    [
        (60.0, "in", "mm", 1524.0),
        (1.0, "ft", "m", 0.3048),
        (100.0, "km/h", "m/s", 100 / 3.6),
        (60.0, "mph", "km/h", 96.56064),
        (1.5, "percent", "permille", 15.0),
        (25.0, "permille", "ratio", 0.025),
        (200.0, "grad", "deg", 180.0),
        (1.0, "1/km", "1/m", 1e-3),
        (1.0, "station_ft", "ft", 100.0),
    ],
)
def test_convert_known_factors(value, src, dst, expected):
    assert_allclose(units.convert(value, src, dst), expected, rtol=1e-12)


def test_convert_round_trip_and_shape(rng):
    x = rng.uniform(-10, 10, (3, 4))
    back = units.convert(units.convert(x, "mm", "in"), "in", "mm")
    assert back.shape == (3, 4)
    assert_allclose(back, x, rtol=1e-14)


@pytest.mark.parametrize("src, dst", [("furlong", "m"), ("m", "parsec"), ("m", "km/h"),
                                      ("deg", "percent")])
def test_convert_rejects_unknown_or_mixed(src, dst):
    with pytest.raises(UnitError, match="furlong|parsec|cannot convert"):
        units.convert(1.0, src, dst)


def test_convert_rejects_nan():
    with pytest.raises(UnitError, match="NaN"):
        units.convert(np.nan, "m", "mm")


def test_degree_of_curve_case19():
    # AREMA chord / AASHTO arc definitions: D = 1 deg chord / arc -> 5729.651 ft (1746.398 m) / 5729.578 ft (1746.375 m)
    r_chord = units.degree_of_curve_to_radius(1.0, "chord")
    r_arc = units.degree_of_curve_to_radius(1.0, "arc")
    assert_allclose(r_chord / FT, 5729.651, atol=5e-4)
    assert_allclose(r_arc / FT, 5729.578, atol=5e-4)
    assert_allclose(r_chord, 1746.398, atol=5e-4)
    assert_allclose(r_arc, 1746.375, atol=5e-4)
    # D = 5 deg: 1146.279 ft (chord) vs 1145.916 ft (arc)
    assert_allclose(units.degree_of_curve_to_radius(5.0, "chord") / FT, 1146.279, atol=5e-4)
    assert_allclose(units.degree_of_curve_to_radius(5.0, "arc") / FT, 1145.916, atol=5e-4)


@pytest.mark.parametrize("definition", ["chord", "arc"])
def test_degree_of_curve_definitions_and_inverse(definition, rng):
    d = rng.uniform(0.1, 20.0, 50)
    r = units.degree_of_curve_to_radius(d, definition)
    # independent: chord of 100 ft subtends D (chord), or arc of 100 ft subtends D (arc)
    if definition == "chord":
        assert_allclose(2 * r * np.sin(np.radians(d) / 2), 100 * FT, rtol=1e-13)
    else:
        assert_allclose(r * np.radians(d), 100 * FT, rtol=1e-13)
    assert_allclose(units.radius_to_degree_of_curve(r, definition), d, rtol=1e-12)
    k = units.degree_of_curve_to_curvature(-d, definition)
    assert_allclose(k, -1 / r, rtol=1e-13)
    assert_allclose(units.curvature_to_degree_of_curve(k, definition), -d, rtol=1e-12)
    assert units.degree_of_curve_to_curvature(0.0) == 0.0


@pytest.mark.parametrize("bad", [0.0, -1.0, 180.0])
def test_degree_of_curve_domain(bad):
    with pytest.raises(UnitError, match="degree of curve"):
        units.degree_of_curve_to_radius(bad, "chord")
    with pytest.raises(UnitError, match="definition"):
        units.degree_of_curve_to_radius(1.0, "secant")


def test_bank_angle_case12():
    # sin(phi) = h/b: h = 150 mm, b = 1500 mm -> asin(0.1) = 5.7392 deg; with 1435 mm: 6.000 deg
    assert_allclose(np.degrees(units.bank_angle(0.150, 1.5)), 5.7392, atol=5e-5)
    assert_allclose(np.degrees(units.bank_angle(0.150, 1.435)), 6.000, atol=5e-4)
    with pytest.raises(CantError, match="1.6"):
        units.bank_angle(1.6, 1.5)


def test_equilibrium_cant_case20():
    # h = b V^2/(g R): V = 100 km/h, R = 1000 m, b = 1500 mm -> 118.0 mm (11.8 V^2/R)
    v = units.convert(100.0, "km/h", "m/s")
    h = units.equilibrium_cant(v, 1000.0, 1.5)
    assert_allclose(h * 1000, 118.0, atol=0.05)
    assert_allclose(h * 1000, 11.8 * 100**2 / 1000, rtol=3e-3)
    # exact form: resultant normal to the track plane, tan(phi) = v^2/(gR), h = b sin(phi)
    he = units.equilibrium_cant(v, 1000.0, 1.5, exact=True)
    phi = math.atan(v * v / (9.80665 * 1000.0))
    assert_allclose(he, 1.5 * math.sin(phi), rtol=1e-14)
    assert he < h  # sin < tan


def test_cant_deficiency_and_speed_consistent():
    v, r, ha = 120 / 3.6, 800.0, 0.1
    hd = units.cant_deficiency(v, r, ha)
    # independent: deficiency from the unbalanced lateral acceleration a_q = v^2/R - g ha/b
    aq = v * v / r - 9.80665 * ha / 1.5
    assert_allclose(hd, 1.5 * aq / 9.80665, rtol=1e-13)
    assert_allclose(units.unbalanced_acceleration(v, r, ha), aq, rtol=1e-13)
    assert_allclose(units.max_speed(r, ha, hd), v, rtol=1e-13)


def test_arema_coefficient_case21():
    # E = 60 V^2/(g R): 60 in base, chord definition -> 0.0007001
    assert_allclose(units.arema_cant_coefficient(60.0), 0.0007001, atol=5e-8)
    # FRA form E = 0.0007 D V^2 against the SI equilibrium cant for D = 3 deg, 50 mph
    d, vmph = 3.0, 50.0
    e_si = units.equilibrium_cant(
        units.convert(vmph, "mph", "m/s"), units.degree_of_curve_to_radius(d), 60 * 0.0254
    )
    assert_allclose(e_si / 0.0254, 0.0007 * d * vmph**2, rtol=2e-4)


def test_inclination_case22():
    # atan: 1:20 -> 2.8624 deg, 1:40 -> 1.4321 deg
    assert_allclose(np.degrees(units.inclination_angle([20, 40])), [2.8624, 1.4321], atol=5e-5)


def test_grade_angle():
    assert_allclose(units.grade_to_angle(units.convert(1.0, "percent", "ratio")),
                    math.atan(0.01), rtol=1e-15)
    assert_allclose(units.angle_to_grade(math.atan(0.035)), 0.035, rtol=1e-14)
    with pytest.raises(UnitError):
        units.angle_to_grade(2.0)


@pytest.mark.parametrize("text, unit, metres", [("12+345.678", "m", 12345.678),
                                                 ("123+45.67", "ft", 12345.67 * FT),
                                                 ("0+005.000", "m", 5.0)])
def test_station_text(text, unit, metres):
    assert_allclose(units.parse_station(text, unit), metres, rtol=1e-15)
    assert units.format_station(metres, unit, decimals=3 if unit == "m" else 2) == text


@pytest.mark.parametrize("text", ["12345", "1+2+3", "a+12", "1+1000"])
def test_station_text_rejects(text):
    with pytest.raises(UnitError, match="station"):
        units.parse_station(text)
