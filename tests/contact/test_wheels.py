"""Tests of contact.wheels: S1002 (EN 13715 Annex C), profile files, conical wheels, Wheelset.

References: EN 13715 Annex C section table and its check values (F(0) = 0, F(-55) = 28 mm
flange height, ...); the Manchester benchmark's S1002 file (eve70a/CONTACT) which tabulates
the same function.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact.errors import ContactError, ProfileError, WheelsetError
from contact.wheels import S1002_JOINS, WheelProfile, Wheelset, WheelsetPose, s1002_height


@pytest.fixture(scope="module")
def s1002():
    return WheelProfile.s1002()


# check values of F(s) in mm (EN 13715 Annex C evaluated section by section)
CHECK = [(0.0, 0.0), (10.0, -0.2084), (-10.0, 0.5228), (-26.0, 2.7410), (-35.0, 6.8674),
         (-38.4267, 11.9998), (-39.7645, 15.6754), (-49.6625, 26.7476), (-55.0, 28.000),
         (-62.7647, 25.1493), (-70.0, 9.5193), (32.158, -0.7795), (60.0, -2.6357)]


@pytest.mark.parametrize("s, F", CHECK)
def test_s1002_check_values(s, F, s1002):
    assert_allclose(-s1002_height(s * 1e-3) * 1e3, F, atol=1e-4)
    assert_allclose(-s1002.z(s * 1e-3) * 1e3, F, atol=1e-4)


def test_s1002_joins_are_continuous():
    # C0 to 6e-7 mm except C/D (1.2e-4 mm) and B/C (3.6e-5 mm): the published coefficients
    inner = S1002_JOINS[1:-1] * 1e-3
    left = s1002_height(inner, section=np.arange(7))
    right = s1002_height(inner, section=np.arange(1, 8))
    tol = np.array([1e-6, 1e-6, 1e-6, 1e-6, 1.3e-4, 4e-5, 1e-6]) * 1e-3
    assert np.all(np.abs(left - right) <= tol)
    # slopes agree (C1) at every join except C/D and B/C to ~1e-5
    dl = s1002_height(inner, 1, section=np.arange(7))
    dr = s1002_height(inner, 1, section=np.arange(1, 8))
    assert np.all(np.abs(dl - dr) < 1e-5)


def test_s1002_flank_is_70_degrees():
    y = np.linspace(-39.7, -38.5, 5) * 1e-3
    assert_allclose(np.degrees(np.arctan(s1002_height(y, 1))), 70.0, atol=1e-3)


def test_s1002_derivatives_against_finite_differences():
    y = np.linspace(-0.069, 0.059, 97)
    y = y[np.min(np.abs(y[:, None] - S1002_JOINS[None, :] * 1e-3), axis=1) > 2e-5]
    h = 1e-7
    fd1 = (s1002_height(y + h) - s1002_height(y - h)) / (2 * h)
    fd2 = (s1002_height(y + h, 1) - s1002_height(y - h, 1)) / (2 * h)
    assert_allclose(s1002_height(y, 1), fd1, rtol=1e-6, atol=1e-8)
    assert_allclose(s1002_height(y, 2), fd2, rtol=1e-5, atol=1e-4)


def test_s1002_spline_against_analytic(s1002):
    y = np.linspace(-0.0699, 0.0599, 3001)
    assert_allclose(s1002.z(y), s1002_height(y), atol=2e-7)
    # curvature of the R13 throat arc (section D) and of the R12 flange tip (section G)
    assert_allclose(s1002.at(-0.0365)[2], -1 / 0.013, rtol=1e-3)
    assert_allclose(s1002.at(-0.0560)[2], 1 / 0.012, rtol=1e-3)


def test_mbench_file_matches_analytic():
    # the file tabulates the function to 1.6e-6 mm at its points; between them the spline
    # stays within 1 um except on the steep back of the flange (y < -65 mm, 0.4 mm spacing)
    w = WheelProfile.builtin("S1002-MBench")
    assert_allclose(w.points[:, 1], s1002_height(w.points[:, 0]), atol=1e-8)
    lo, hi = w.graph_range
    y = np.linspace(-0.065, hi, 2001)
    assert_allclose(w.z(y), s1002_height(y), atol=1e-6)


@pytest.mark.parametrize("name", ["EN15302-A", "EN15302-B", "EN15302-H", "EN15302-I"])
def test_en15302_profiles_origin_and_flange(name):
    w = WheelProfile.builtin(name)
    assert_allclose(w.z(0.0), 0.0, atol=5e-6)  # taping line
    # the flange tip is 28 mm below the taping line near y = -55 mm
    y = np.linspace(-0.06, -0.05, 1001)
    assert_allclose(w.z(y).min(), -0.028, atol=5e-5)


def test_normals_point_down_and_curvature_sign(s1002):
    p, n, k = s1002.at(np.array([0.0, -0.055]))
    assert np.all(n[:, 1] < 0.0)  # out of the wheel, towards the rail
    slope = s1002_height(0.0, 1)
    assert_allclose(n[0], np.array([slope, -1.0]) / np.hypot(slope, 1.0), atol=1e-6)


def test_conical_profile_is_exact_on_the_tread():
    c = WheelProfile.conical(taper=0.05)
    y = np.linspace(-0.029, 0.064, 301)
    assert_allclose(c.z(y), 0.05 * y, atol=1e-12)
    assert_allclose(c.z(y, der=1), 0.05, atol=1e-9)
    lo, _ = c.graph_range
    ys = np.linspace(lo, -0.031, 2001)
    assert_allclose(c.z(ys).min(), -0.028, atol=1e-6)  # flange height
    assert_allclose(np.degrees(np.arctan(np.max(c.z(ys, der=1)))), 70.0, atol=0.05)


def test_profile_reading_two_columns(tmp_path):
    y = np.linspace(-70, 60, 200)
    path = tmp_path / "w.txt"
    np.savetxt(path, np.c_[y, -s1002_height(y * 1e-3) * 1e3 * -1])
    w = WheelProfile.from_file(path)
    assert_allclose(w.z(0.01), s1002_height(0.01), atol=2e-6)


@pytest.mark.parametrize("points, pattern", [
    (np.c_[[0.0, 1e-3, np.nan, 3e-3, 4e-3], np.zeros(5)], "not finite"),
    (np.c_[[0.0, 2e-3, 1e-3, 3e-3, 4e-3], [0.0, 0.0, 1e-3, 0.0, 0.0]], "not a function"),
    (np.c_[[0.0, 2e-3, 2e-3, 1e-3, 4e-3, 5e-3], [0.0, 0.0, 1e-3, -1e-3, 0.0, 0.0]],
     "self-intersecting"),
    (np.zeros((3, 3)), "shape"),
])
def test_bad_profiles(points, pattern):
    with pytest.raises(ProfileError, match=pattern):
        WheelProfile(points)


def test_bad_files(tmp_path):
    p = tmp_path / "bad.dat"
    p.write_text("1 2\n3 x\n")
    with pytest.raises(ProfileError, match="line 2"):
        WheelProfile.from_file(p)
    with pytest.raises(ProfileError):
        WheelProfile.builtin("nope")
    with pytest.raises(ProfileError, match="outside"):
        s1002_height(0.07)


def test_wheelset_geometry_and_errors(s1002):
    ws = Wheelset(s1002, s1002, back_to_back=1.36, flange_back=-0.07, radius=(0.459, 0.46))
    assert ws.taping_line_offset == pytest.approx(0.75)
    assert ws.radii == (0.459, 0.46)
    assert ws.with_pose(yaw=0.01).pose.yaw == 0.01
    with pytest.raises(WheelsetError, match="back_to_back"):
        Wheelset(s1002, s1002, back_to_back=float("nan"))
    with pytest.raises(WheelsetError, match="radius"):
        Wheelset(s1002, s1002, radius=-0.4)
    with pytest.raises(WheelsetError, match="WheelProfile"):
        Wheelset("S1002", s1002)
    with pytest.raises(WheelsetError, match="roll"):
        WheelsetPose(roll=3.0)
    with pytest.raises(ContactError, match="y=nan"):
        WheelsetPose(y=float("nan"))


def test_pose_rotation_is_yaw_roll_pitch():
    p = WheelsetPose(roll=0.1, yaw=0.2, pitch=0.3)
    R = p.rotation()
    assert_allclose(R @ R.T, np.eye(3), atol=1e-15)
    # positive roll raises the left (+y) end of the axle
    assert WheelsetPose(roll=0.01).rotation()[2, 1] > 0.0
    # positive yaw turns +x towards +y
    assert WheelsetPose(yaw=0.01).rotation()[1, 0] > 0.0
