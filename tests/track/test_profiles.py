"""Tests of track.profiles: readers, 60E1, inclination, smooth evaluation.

References: EN 13674-1 (60E1 head radii R300 - R80 - R13); the Manchester Contact Benchmark
file MBench_UIC60_v3.prr of eve70a/CONTACT (inclined 1:40, z down, +y field side), checked
here; atan(1/20) = 2.8624 deg, atan(1/40) = 1.4321 deg.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from track.errors import GeometryError, ProfileFormatError, TrackError, UnitError
from track.profiles import RailProfile, inclination_angle, read_columns, read_prr

R_CIRCLE = 0.3


def circle_profile(radius=R_CIRCLE, half_angle=0.12, n=201, **kw):
    """A crown arc through the origin, centre (0, -R): the closed-form reference."""
    a = np.linspace(-half_angle, half_angle, n)
    return RailProfile(np.c_[radius * np.sin(a), radius * (np.cos(a) - 1.0)], **kw)


def kasa_radius(y, z):
    """Algebraic least-squares circle fit (Kasa), an independent curvature reference."""
    A = np.c_[2 * y, 2 * z, np.ones_like(y)]
    c = np.linalg.lstsq(A, y**2 + z**2, rcond=None)[0]
    return np.sqrt(c[2] + c[0] ** 2 + c[1] ** 2)


# ---------------------------------------------------------------------------- inclination
@pytest.mark.parametrize(
    "value, degrees",
    [("1:20", 2.8624), ("1:40", 1.4321), ("1/40", 1.4321), (1 / 20, 2.8624), (None, 0.0)],
)
def test_inclination_angle_matches_track_md(value, degrees):
    # atan(1/20) = 2.8624 deg, atan(1/40) = 1.4321 deg
    assert_allclose(np.degrees(inclination_angle(value)), degrees, atol=5e-5)


@pytest.mark.parametrize("value", ["1:0", "forty", "1:x", float("nan"), 3.0])
def test_inclination_bad_input(value):
    with pytest.raises(GeometryError):
        inclination_angle(value)


def test_inclined_circle_moves_the_highest_point_by_r_sin_alpha():
    # rotating a crown arc about the origin: the top point moves to
    # (R sin a, R (1 - cos a)) (the centre (0, -R) goes to (R sin a, -R cos a)); head leaning
    # to -y means the top goes to +y
    prof = circle_profile().inclined("1:20")
    a = np.arctan(1 / 20)
    y_top = R_CIRCLE * np.sin(a)
    assert_allclose(prof.z(y_top, der=1), 0.0, atol=1e-9)
    assert_allclose(prof.z(y_top), R_CIRCLE * (1 - np.cos(a)), atol=1e-12)
    # slope at the origin is tan(alpha) (the origin stays on the profile)
    assert_allclose(prof.z(0.0), 0.0, atol=1e-15)
    assert_allclose(prof.z(0.0, der=1), np.tan(a), rtol=1e-8)


def test_inclined_round_trip():
    prof = RailProfile.uic60()
    back = prof.inclined("1:20").inclined(-1 / 20)
    assert_allclose(back.points, prof.points, atol=1e-15)


def test_inclined_about_pivot_keeps_pivot():
    prof = circle_profile()
    pivot = (0.0, -0.172)  # rail foot centre
    q = prof.inclined("1:40", pivot=pivot)
    a = np.arctan(1 / 40)
    # the head top moves by the rotation of (0, 0.172) about the foot: (-0.172 sin a, ...)
    assert_allclose(q.points[100], [-0.172 * np.sin(a), -0.172 + 0.172 * np.cos(a)], atol=1e-15)


# ---------------------------------------------------------------------------- evaluation
def test_circle_closed_forms():
    prof = circle_profile()
    y = np.linspace(-0.03, 0.03, 41)
    z_exact = np.sqrt(R_CIRCLE**2 - y**2) - R_CIRCLE
    assert_allclose(prof.z(y), z_exact, atol=1e-11)
    assert_allclose(prof.z(y, der=1), -y / np.sqrt(R_CIRCLE**2 - y**2), atol=1e-7)
    assert_allclose(prof.z(y, der=2), -(R_CIRCLE**2) / (R_CIRCLE**2 - y**2) ** 1.5, rtol=1e-4)
    s = prof.s_of_y(y)
    assert_allclose(prof.curvature(s), 1.0 / R_CIRCLE, rtol=1e-5)
    # outward normal points away from the centre (0, -R)
    n_exact = np.c_[y, z_exact + R_CIRCLE] / R_CIRCLE
    assert_allclose(prof.normal(s), n_exact, atol=1e-7)


def test_s_of_y_inverts_y_of_s(rng):
    prof = RailProfile.uic60()
    lo, hi = prof.graph_range
    y = rng.uniform(lo, hi, 500)
    assert_allclose(prof.evaluate(prof.s_of_y(y))[:, 0], y, atol=1e-12)


def test_graph_derivatives_against_finite_differences():
    prof = RailProfile.uic60()
    y = np.linspace(-0.03, 0.03, 13)
    h = 1e-6
    fd1 = (prof.z(y + h) - prof.z(y - h)) / (2 * h)
    fd2 = (prof.z(y + h) - 2 * prof.z(y) + prof.z(y - h)) / h**2
    assert_allclose(prof.z(y, der=1), fd1, atol=1e-8)
    assert_allclose(prof.z(y, der=2), fd2, rtol=1e-3, atol=1e-2)


def test_parametric_derivatives_against_finite_differences():
    prof = RailProfile.uic60()
    s = np.linspace(0.002, prof.length - 0.002, 17)
    h = 1e-6
    for der in (1, 2, 3):
        fd = (prof.evaluate(s + h, der - 1) - prof.evaluate(s - h, der - 1)) / (2 * h)
        assert_allclose(prof.evaluate(s, der), fd, rtol=1e-4, atol=1e-4 * (1e3 ** (der - 1)))


def test_smoothing_spline_reduces_noise(rng):
    a = np.linspace(-0.12, 0.12, 241)
    pts = np.c_[R_CIRCLE * np.sin(a), R_CIRCLE * (np.cos(a) - 1.0)]
    noisy = pts + rng.normal(scale=2e-6, size=pts.shape)  # 2 micrometre measurement noise
    rough = RailProfile(noisy)
    smooth = RailProfile(noisy, smoothing=1e-8)
    y = np.linspace(-0.025, 0.025, 51)
    err_rough = np.abs(rough.curvature(rough.s_of_y(y)) - 1 / R_CIRCLE).max()
    err_smooth = np.abs(smooth.curvature(smooth.s_of_y(y)) - 1 / R_CIRCLE).max()
    assert err_smooth < 0.2 * err_rough


# ---------------------------------------------------------------------------- 60E1
def test_uic60_upright_is_symmetric_with_origin_on_top():
    prof = RailProfile.uic60()
    y = np.linspace(0.0, 0.034, 69)
    assert_allclose(prof.z(y), prof.z(-y), atol=1e-9)
    assert_allclose(prof.z(0.0), 0.0, atol=1e-12)
    assert_allclose(prof.z(0.0, der=1), 0.0, atol=1e-8)
    assert prof.z(0.0) >= prof.points[:, 1].max() - 1e-12


def test_uic60_file_is_inclined_1_in_40():
    # MBench_UIC60_v3.prr: undoing 1:40 makes the head symmetric; 1:20 or 0 do not
    from importlib import resources

    raw = read_prr(resources.files("track").joinpath("data", "MBench_UIC60_v3.prr"))
    asym = {r: raw.inclined(-r).symmetry_axis()[1] for r in (0.0, 1 / 40, 1 / 20)}
    assert asym[1 / 40] < 1e-9
    assert asym[0.0] > 1e-5 and asym[1 / 20] > 1e-5


def test_uic60_keep_inclination_reproduces_the_file_points():
    from importlib import resources

    raw = read_prr(resources.files("track").joinpath("data", "MBench_UIC60_v3.prr"))
    kept = RailProfile.uic60(inclination="1:40")
    shift = raw.points - kept.points
    assert_allclose(shift, shift[0] + 0 * shift, atol=1e-12)  # a pure translation
    # the head centre of the inclined file is on the gauge side of its highest point by
    # about R300 * sin(1:40) = 7.5 mm (R300 crown tilted by atan(1/40))
    assert_allclose(shift[0, 0], -0.0075, atol=2e-4)


@pytest.mark.parametrize(
    "y_window, radius",
    [((-0.008, 0.008), 0.300), ((0.012, 0.024), 0.080), ((-0.024, -0.012), 0.080),
     ((0.028, 0.034), 0.013), ((-0.034, -0.028), 0.013)],
)
def test_uic60_head_radii(y_window, radius):
    # EN 13674-1: 60E1 head radii R300 (crown) - R80 - R13 (gauge corner)
    prof = RailProfile.uic60()
    y, z = prof.points.T
    sel = (y > y_window[0]) & (y < y_window[1])
    assert_allclose(kasa_radius(y[sel], z[sel]), radius, rtol=2e-3)
    yy = np.linspace(*y_window, 21)
    assert_allclose(1.0 / prof.curvature(prof.s_of_y(yy)), radius, rtol=5e-3)


def test_mirrored():
    prof = RailProfile.uic60(inclination="1:20")
    m = prof.mirrored()
    y = np.linspace(-0.03, 0.03, 31)
    assert_allclose(m.z(y), prof.z(-y), atol=1e-12)
    assert_allclose(m.curvature(m.s_of_y(y)), prof.curvature(prof.s_of_y(-y)), rtol=1e-6)
    assert m.points[0, 0] < m.points[-1, 0]


# ---------------------------------------------------------------------------- readers
def test_read_prr_units_and_axes():
    from importlib import resources

    raw = read_prr(resources.files("track").joinpath("data", "MBench_UIC60_v3.prr"))
    assert raw.points.shape == (495, 2)
    # first file row: -4.3704898E+01  3.8510726E+01 (mm, z down)
    assert_allclose(raw.points[0], [-0.043704898, -0.038510726], atol=1e-12)


PRR_TEMPLATE = """! test file
  header.begin
    version = 1
    type = 0
  header.end
  spline.begin
    units.len.f = {factor}
    mirror.y = {mirror}
    comment = 'a test'
    point.begin
{points}
    point.end
  spline.end
"""


def write_prr(tmp_path, rows, factor="1.0e3", mirror="0", name="t.prr"):
    text = PRR_TEMPLATE.format(factor=factor, mirror=mirror,
                               points="\n".join(f"{y} {z}" for y, z in rows))
    p = tmp_path / name
    p.write_text(text)
    return p


def test_read_prr_mirror_and_factor(tmp_path):
    a = np.linspace(-0.1, 0.1, 21)
    rows = np.c_[300 * np.sin(a) + 5.0, -300 * (np.cos(a) - 1.0)]  # mm, z down, shifted
    prof = read_prr(write_prr(tmp_path, rows, factor="1000.", mirror="1"))
    assert_allclose(prof.points[:, 0], np.sort(-rows[:, 0] / 1000), atol=1e-15)
    assert_allclose(prof.z(-0.005), 0.0, atol=1e-15)
    assert_allclose(1 / prof.curvature(prof.s_of_y(-0.005)), 0.3, rtol=1e-4)


def test_read_columns_mm_and_header(tmp_path, rng):
    a = np.linspace(-0.1, 0.1, 31)
    rows = np.c_[300 * np.sin(a), 300 * (np.cos(a) - 1.0)]
    p = tmp_path / "p.txt"
    p.write_text("y_mm, z_mm\n# comment\n" + "\n".join(f"{y:.9f}, {z:.9f}" for y, z in rows))
    prof = read_columns(p)
    assert_allclose(prof.points, rows / 1000, atol=1e-12)
    prof_down = read_columns(p, units="m", z_down=True)
    assert_allclose(prof_down.points, rows * [1, -1], atol=1e-9)
    assert RailProfile.from_file(p).points.shape == (31, 2)


@pytest.mark.parametrize(
    "body, lineno",
    [("1 2\n3 4\n5 x\n7 8\n9 10\n", 3), ("1 2\n3 4 5\n5 6\n7 8\n9 0\n", 2),
     ("1 2\n3 4\nnan 6\n7 8\n9 0\n", 3), ("1 2\n3 4\n\n5 6\n7 8\n9 0\n1 two\n", 7)],
)
def test_read_columns_malformed_line_named(tmp_path, body, lineno):
    p = tmp_path / "bad.dat"
    p.write_text(body)
    with pytest.raises(ProfileFormatError, match=f"line {lineno}"):
        read_columns(p)


def test_read_columns_too_few_and_units(tmp_path):
    p = tmp_path / "few.dat"
    p.write_text("1 2\n3 4\n")
    with pytest.raises(ProfileFormatError, match="2 points"):
        read_columns(p)
    with pytest.raises(UnitError, match="furlong"):
        read_columns(p, units="furlong")


@pytest.mark.parametrize(
    "mutate, pattern",
    [(lambda t: t.replace("    point.end\n", ""), "not closed"),
     (lambda t: t.replace("point.begin", "points.begin"), "line"),
     (lambda t: t.replace("mirror.y = 0", "mirror.y = 2"), "line 8"),
     (lambda t: t.replace("mirror.y = 0", "mirror.y = yes"), "line 8"),
     (lambda t: t.replace("mirror.y = 0", "rotate = 0.1"), "rotate"),
     (lambda t: t.replace("units.len.f = 1.0e3", "units.len.f = -1"), "units.len.f"),
     (lambda t: t.replace("3.0 4.0", "3.0 4.0 5.0 6.0"), "line 12")],
)
def test_read_prr_bad_input(tmp_path, mutate, pattern):
    good = write_prr(tmp_path, [(1.0, 2.0), (3.0, 4.0), (5.0, 6.0), (7.0, 9.0), (9.0, 13.0)])
    assert read_prr(good).points.shape == (5, 2)
    bad = tmp_path / "bad.prr"
    bad.write_text(mutate(good.read_text()))
    with pytest.raises(ProfileFormatError, match=pattern):
        read_prr(bad)


def test_missing_file_and_binary(tmp_path):
    with pytest.raises(ProfileFormatError):
        read_prr(tmp_path / "nope.prr")
    b = tmp_path / "bin.prr"
    b.write_bytes(b"\xff\xfe\x00\x81" * 10)
    with pytest.raises(ProfileFormatError):
        read_prr(b)


@pytest.mark.parametrize(
    "points",
    [np.zeros((5, 3)), np.zeros(10), [[0, 0], [1, np.nan], [2, 0], [3, 0]], [[0, 0]] * 6],
)
def test_rail_profile_bad_points(points):
    with pytest.raises(GeometryError):
        RailProfile(points)


def test_out_of_range_queries():
    prof = circle_profile()
    with pytest.raises(GeometryError, match="graph range"):
        prof.z(1.0)
    with pytest.raises(GeometryError, match="outside"):
        prof.evaluate(-1.0)
    with pytest.raises(GeometryError, match="derivative"):
        prof.evaluate(0.0, der=4)
    with pytest.raises(TrackError):
        prof.z(np.nan)


def test_bad_query_values_named():
    prof = circle_profile()
    with pytest.raises(GeometryError, match=r"lateral coordinate y must be finite, got nan"):
        prof.z(np.nan)
    with pytest.raises(GeometryError, match="profile parameter s must be a real number, got str"):
        prof.evaluate("a")


# ---------------------------------------------------------------------------- shared base
def test_plane_profile_is_the_base_of_rail_profiles():
    from track.profiles import PlaneProfile

    prof = circle_profile()
    assert isinstance(prof, PlaneProfile)
    assert type(prof.mirrored()) is RailProfile and type(prof.translated(0.0, 1.0)) is RailProfile


def test_material_side_flips_normal_and_curvature():
    from track.profiles import PlaneProfile

    class Above(PlaneProfile):
        material_below = False

    pts = circle_profile().points
    below, above = RailProfile(pts), Above(pts)
    s = below.s_of_y(0.01)
    assert_allclose(above.normal(s), -below.normal(s), atol=1e-15)
    assert_allclose(above.curvature(s), -below.curvature(s), atol=1e-12)
    assert_allclose(below.curvature(s), 1 / R_CIRCLE, rtol=1e-6)
    assert type(above.mirrored()) is Above


def test_readers_return_the_requested_profile_class(tmp_path):
    from track.profiles import PlaneProfile

    class Other(PlaneProfile):
        pass

    path = tmp_path / "p.txt"
    np.savetxt(path, circle_profile().points * 1e3)
    assert type(read_columns(path, profile_class=Other)) is Other
    with pytest.raises(GeometryError, match="PlaneProfile"):
        read_columns(path, profile_class=dict)


def test_gauge_point_of_a_circle_and_placement():
    # crown arc R: the point 14 mm below the top lies at y = -sqrt(R^2 - (R - d)^2)
    prof = circle_profile(half_angle=0.4)
    d = 0.014
    g = prof.gauge_point(d)
    assert_allclose(g, [-np.sqrt(R_CIRCLE**2 - (R_CIRCLE - d) ** 2), -d], atol=1e-9)
    placed = prof.placed_for_gauge(gauge=1.435, rail_head_distance=1.5, depth=d)
    assert_allclose(placed.gauge_point(d), [-0.0325, -d], atol=1e-9)
    assert_allclose(placed.highest_point(), [0.0 - 0.0325 - g[0], 0.0], atol=1e-9)
    with pytest.raises(GeometryError):
        prof.gauge_point(-1.0)


def test_uic60_gauge_point_is_on_the_gauge_face():
    # 60E1: the gauge point 14 mm below the top sits near the head's gauge-side edge,
    # about 35 mm from the head centre (head width 72 mm)
    g = RailProfile.uic60().gauge_point()
    assert -0.0365 < g[0] < -0.034
