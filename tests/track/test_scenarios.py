"""Tests of track.scenarios: the built-in default track against its design values, computed
here by hand (lengths, curvature and cant laws, heights of the graded crest)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from track.errors import TrackError
from track.profiles import RailProfile
from track.rails import RailPair
from track.scenarios import TrackScenario, default_alignment, default_track
from track.surface import RailSurface


def test_default_alignment_design_values():
    al = default_alignment()
    R, Ls, h = 600.0, 90.0, 0.12
    assert_allclose(al.length, 580.0, rtol=0, atol=1e-12)
    assert_allclose(al.joints, [0.0, 100.0, 190.0, 250.0, 350.0, 390.0, 480.0, 580.0],
                    atol=1e-9)
    u = np.array([50.0, 100.0 + 0.25 * Ls, 100.0 + 0.5 * Ls, 290.0, 480.0 - 0.25 * Ls, 530.0])
    # clothoid: curvature linear in the station; linear cant ramp alongside it
    k = al.curvature(u)
    assert_allclose(k, [0.0, 0.25 / R, 0.5 / R, 1 / R, 0.25 / R, 0.0], atol=1e-15)
    cant = al.cant(u)
    ramp = np.array([0.0, 0.25, 0.5, 1.0, 0.25, 0.0]) * h
    # centre pivot: left rail down by h/2, right rail up by h/2 (relative to the grade line)
    assert_allclose(cant[:, 1] - cant[:, 0], ramp, atol=1e-15)
    assert_allclose(cant[:, 1] + cant[:, 0], 0.0, atol=1e-15)
    # grade 0.5 % to station 250, parabolic crest to -0.3 % over 100 m, then -0.3 %
    z = al.height(np.array([250.0, 300.0, 350.0, 580.0]))
    z250 = 250 * 0.005
    z300 = z250 + 50 * 0.005 - 0.5 * (0.008 / 100) * 50**2
    z350 = z250 + 100 * (0.005 - 0.003) / 2
    assert_allclose(z, [z250, z300, z350, z350 - 230 * 0.003], atol=1e-12)


def test_default_track_rails_kink_at_the_four_ramp_ends():
    sc = default_track()
    assert isinstance(sc, TrackScenario) and isinstance(sc.rails, RailPair)
    for rail in sc.rails:
        kinks = rail.breakpoints[rail.breakpoint_continuity == 0]
        assert_allclose(kinks, [100.0, 190.0, 390.0, 480.0], atol=1e-9)
    surf = sc.surfaces()
    assert set(surf) == {"left", "right"} and isinstance(surf["left"], RailSurface)
    # the profile is UIC60 (60E1) inclined at 1:40, or as asked
    assert_allclose(sc.profile.points, RailProfile.uic60(inclination="1:40").points, atol=0)
    upright = default_track(inclination=None).profile
    assert_allclose(upright.points, RailProfile.uic60().points, atol=0)


def test_default_alignment_options_and_bad_input():
    al = default_alignment(radius=300.0, spiral_length=60.0, cant=0.15, arc_length=50.0,
                           tangent_length=20.0, vertical_curve_start=30.0,
                           vertical_curve_length=40.0, rail_head_distance=1.067 + 0.07)
    assert_allclose(al.length, 2 * 20 + 2 * 60 + 50, atol=1e-12)
    assert_allclose(al.curvature(20.0 + 60.0 + 25.0), 1 / 300.0, rtol=1e-14)
    assert_allclose(al.rail_head_distance, 1.137)
    with pytest.raises(TrackError, match="radius -1.0"):
        default_alignment(radius=-1.0)
    with pytest.raises(TrackError, match="spiral_length"):
        default_alignment(spiral_length="long")
    with pytest.raises(TrackError, match="cant 2.0"):
        default_alignment(cant=2.0)
    with pytest.raises(TrackError, match="vertical curve"):
        default_alignment(vertical_curve_start=500.0)
