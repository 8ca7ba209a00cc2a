"""Tests of track.alignment against published reference values (Rathod & Shabana, ASME JCND
1(3) 2006; the buildingSMART IFC alignment tutorial and the bSI IFC-Rail-Unit-Test-Reference-Code
generated files; Fresnel closed forms), scipy quadrature of the defining integrals, explicit rotation products and finite
differences."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.spatial.transform import Rotation

from track import transitions
from track.alignment import (
    Alignment,
    Arc,
    Cant,
    ContinuityWarning,
    CurvatureJumpWarning,
    Grade,
    Line,
    RailGapWarning,
    Spiral,
    VerticalCurve,
)
from track.errors import CantError, ContinuityError, SegmentError, StationError

LAWS = ["clothoid", "bloss", "cosine", "sine", "helmert", "viennese"]


def plan_by_quad(k0: float, k1: float, L: float, law: str, s: float) -> tuple[float, float]:
    """Naive reference: integrate (cos psi, sin psi) of a blend spiral with scipy.quad."""
    name = transitions.canonical_law(law)

    def psi(v: float) -> float:
        return k0 * v + (k1 - k0) * L * float(transitions.blend_integral(name, min(v / L, 1.0)))

    pts = [0.5 * L] if name == "helmert" and s > 0.5 * L else None
    x = quad(lambda v: math.cos(psi(v)), 0, s, epsabs=1e-13, epsrel=1e-13, points=pts)[0]
    y = quad(lambda v: math.sin(psi(v)), 0, s, epsabs=1e-13, epsrel=1e-13, points=pts)[0]
    return x, y


def composite(law: str = "clothoid", pivot: str = "centre") -> Alignment:
    """Line, spiral, arc, spiral, line with vertical curves and a cant ramp on the spirals."""
    k = -1 / 400.0
    h = 0.12
    return Alignment(
        [Line(80.0), Spiral(90.0, 0.0, k, law), Arc(150.0, k), Spiral(90.0, k, 0.0, law),
         Line(60.0)],
        vertical=[Grade(50.0, 0.004), VerticalCurve(120.0, 0.004, -0.01), Grade(200.0, -0.01),
                  VerticalCurve(100.0, -0.01, 0.0)],
        cant=[Cant(80.0, 0, 0, 0, 0, "constant"),
              Cant.superelevation(90.0, 0.0, h, "left", pivot, law="bloss"),
              Cant.superelevation(150.0, h, h, "left", pivot, law="constant"),
              Cant.superelevation(90.0, h, 0.0, "left", pivot, law="cosine")],
        start=(10.0, -5.0, 2.0),
        heading=0.3,
    )


# ----------------------------------------------------------------- published cases


def test_case1_clothoid_end_point():
    # bSI IFC-Rail-Unit-Test-Reference-Code, GENERATED__HorizontalAlignment_Clothoid file; Fresnel: L=100, R inf->300, left: (99.7225792178, 5.5445423656), psi = 1/6
    a = Alignment([Spiral(100.0, 0.0, 1 / 300)])
    assert_allclose(a.position(100.0)[:2], [99.7225792178, 5.5445423656], atol=1e-9)
    assert_allclose(a.euler(100.0)[0], 1 / 6, rtol=1e-15)


def test_case2_clothoid_interior():
    # Fresnel closed form: L=100, R inf->500 at s=50 and s=100
    a = Alignment([Spiral(100.0, 0.0, 1 / 500)])
    assert_allclose(a.position([50.0, 100.0])[:, :2],
                    [[49.9968750904, 0.4166480658], [99.9000462856, 3.3309531384]], atol=1e-9)
    assert_allclose(a.euler([50.0, 100.0])[:, 0], [0.025, 0.1], rtol=1e-14)


def test_case3_clothoid_from_finite_radius():
    # buildingSMART IFC alignment tutorial, Section 2: R 300 -> 1000, L=100, s=50: (49.825201, 3.674404), psi = 0.1375
    a = Alignment([Spiral(100.0, 1 / 300, 1 / 1000)])
    assert_allclose(a.position(50.0)[:2], [49.825201, 3.674404], atol=1e-6)
    assert_allclose(a.euler(50.0)[0], 0.1375, rtol=1e-14)


def test_case4_arc():
    # closed form, buildingSMART IFC alignment tutorial: R=300, s=50, left: (49.76883981, 4.15703053)
    a = Alignment([Arc(50.0, 1 / 300)])
    assert_allclose(a.position(50.0)[:2], [49.76883981, 4.15703053], atol=1e-8)
    s = np.linspace(0, 50, 7)
    assert_allclose(a.position(s)[:, :2],
                    np.column_stack([300 * np.sin(s / 300), 300 * (1 - np.cos(s / 300))]),
                    atol=1e-12)


def test_case5_cubic_parabola():
    # y = x^3/(6RL), IfcPolynomialCurve: y = x^3/(6RL), R=300, L=100 (arc length 100): x=99.727029, y=5.510184,
    # slope 0.165758
    a = Alignment([Spiral(100.0, 0.0, 1 / 300, "cubic_parabola")])
    x, y, _ = a.position(100.0)
    assert_allclose([x, y], [99.727029, 5.510184], atol=1e-6)
    assert_allclose(math.tan(a.euler(100.0)[0]), 0.165758, atol=1e-6)
    # independent: it is the curve y = x^3/(6RL) and its arc length to x is the station
    assert_allclose(y, x**3 / (6 * 300 * 100), rtol=1e-13)
    s = quad(lambda t: math.sqrt(1 + (t * t / (2 * 300 * 100)) ** 2), 0, x, epsabs=1e-13)[0]
    assert_allclose(s, 100.0, atol=1e-9)


def test_cubic_parabola_leaving_is_the_mirror_image():
    # a cubic parabola from a curve to tangent track is the entering one traversed backwards
    fwd = Alignment([Spiral(100.0, 0.0, 1 / 300, "cubic_parabola")])
    end = fwd.position(100.0)
    psi_end = fwd.euler(100.0)[0]
    rev = Alignment([Spiral(100.0, -1 / 300, 0.0, "cubic_parabola")], start=end,
                    heading=psi_end + math.pi)
    s = np.linspace(0, 100, 9)
    assert_allclose(rev.position(s), fwd.position(100 - s), atol=1e-11)
    assert_allclose(rev.euler(s)[:, 0], fwd.euler(100 - s)[:, 0] + math.pi, atol=1e-13)
    assert_allclose(rev.curvature(s), -fwd.curvature(100 - s), atol=1e-15)
    assert_allclose(rev.curvature(s, der=1), fwd.curvature(100 - s, der=1), atol=1e-15)


@pytest.mark.parametrize(
    "law, end, psi",
    [("bloss", (99.746806, 4.989811), 1 / 6),   # bSI tutorial end point
     ("cosine", (99.748455, 4.945821), 1 / 6),  # bSI tutorial end point
     ("sine", (99.756981, 4.701321), 1 / 6),    # bSI tutorial end point
     ("helmert", (99.751763, 4.851061), 1 / 6)],  # bSI tutorial end point
)
def test_cases6to9_transition_end_points(law, end, psi):
    a = Alignment([Spiral(100.0, 0.0, 1 / 300, law)])
    assert_allclose(a.position(100.0)[:2], end, atol=1e-6)
    assert_allclose(a.euler(100.0)[0], psi, rtol=1e-14)


def test_case9_helmert_half_point():
    # quadrature of Schramm's law; buildingSMART IFC alignment tutorial: half (49.997244, 0.347204), psi = 1/36
    a = Alignment([Spiral(100.0, 0.0, 1 / 300, "biquadratic")])
    assert_allclose(a.position(50.0)[:2], [49.997244, 0.347204], atol=1e-6)
    assert_allclose(a.euler(50.0)[0], 1 / 36, rtol=1e-14)


def test_case10_composite_line_clothoid_arc():
    # closed form (Fresnel + arc): Line 100, clothoid 100 (inf->500), arc 200 (R 500), s=300:
    # (297.7434413, 23.1647912), psi = 0.3
    a = Alignment([Line(100.0), Spiral(100.0, 0.0, 1 / 500), Arc(200.0, 1 / 500)])
    assert_allclose(a.position(300.0)[:2], [297.7434413, 23.1647912], atol=1e-7)
    assert_allclose(a.euler(300.0)[0], 0.3, rtol=1e-14)
    # closed form in the arc: centre from the clothoid end (99.9000462856, 3.3309531384, 0.1)
    p0, psi0 = np.array([199.9000462856, 3.3309531384]), 0.1
    centre = p0 + 500 * np.array([-math.sin(psi0), math.cos(psi0)])
    u = np.linspace(200, 400, 5)
    psi = psi0 + (u - 200) / 500
    ref = centre + 500 * np.column_stack([np.sin(psi), -np.cos(psi)])
    assert_allclose(a.position(u)[:, :2], ref, atol=1e-9)


def test_case11_helix():
    # helix closed form: R_h=500, grade 1 %, s=100 (3D): (99.329765, 9.965718, 0.999950);
    # kappa = cos^2(theta)/R_h = 1.9998e-3, tau = sin cos / R_h = 1.9998e-5
    th = math.atan(0.01)
    a = Alignment([Arc(300.0, 1 / 500)], vertical=[Grade(300.0, 0.01)])
    u = 100.0 * math.cos(th)  # station is the horizontal distance
    assert_allclose(a.position(u), [99.329765, 9.965718, 0.999950], atol=1e-6)
    assert_allclose(a.arc_length(u), 100.0, rtol=1e-14)
    r1, r2, r3 = (a.position(u, der=d) for d in (1, 2, 3))
    c = np.cross(r1, r2)
    kappa = np.linalg.norm(c) / np.linalg.norm(r1) ** 3
    tau = np.dot(c, r3) / np.dot(c, c)
    assert_allclose(kappa, math.cos(th) ** 2 / 500, rtol=1e-13)
    assert_allclose(tau, math.sin(th) * math.cos(th) / 500, rtol=1e-12)
    assert_allclose(kappa, 1.9998e-3, atol=1e-7)
    assert_allclose(tau, 1.9998e-5, atol=1e-9)


def test_case13_ifc_cant_frame():
    # IFC 4.3 IfcAlignmentCantSegment, RailHeadDistance: CantRight 0.15, CantLeft 0, RailHeadDistance 1.0, grade 1 %:
    # lateral axis z = -0.14999, up z = 0.98864, axis lift +0.075
    a = Alignment([Line(100.0)], vertical=[Grade(100.0, 0.01)],
                  cant=[Cant(100.0, 0.0, 0.0, 0.15, 0.15, "constant")], rail_head_distance=1.0)
    A = a.frame(50.0)
    assert_allclose(A[2, 1], -0.14999, atol=1e-5)
    assert_allclose(A[2, 2], 0.98864, atol=1e-5)
    assert_allclose(a.position(50.0)[2] - a.height(50.0), 0.075, atol=1e-15)
    assert_allclose(a.height(50.0), 0.5, rtol=1e-15)


def test_case23_parabolic_vertical_curve():
    # z = g1 x + (g2 - g1) x^2 / (2 L): g1=+1 %, g2=-1 %, L_v=200: z(100)=0.5, z(200)=0, R_v = 10000 m
    a = Alignment([Line(200.0)], vertical=[VerticalCurve(200.0, 0.01, -0.01)])
    assert_allclose(a.height([100.0, 200.0]), [0.5, 0.0], atol=1e-14)
    assert_allclose(a.grade([0.0, 100.0, 200.0]), [0.01, 0.0, -0.01], atol=1e-16)
    assert_allclose(1 / abs(a.position(100.0, der=2)[2]), 10000.0, rtol=1e-12)


# ----------------------------------------------------------------- against quadrature


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("k0, k1", [(0.0, 1 / 300), (1 / 300, 1 / 1000), (-1 / 250, 1 / 600)])
def test_spirals_against_scipy_quad(law, k0, k1):
    L = 120.0
    a = Alignment([Spiral(L, k0, k1, law)])
    s = np.array([0.0, 7.3, 33.0, 60.0, 61.7, 99.9, 120.0])
    ref = np.array([plan_by_quad(k0, k1, L, law, si) for si in s])
    assert_allclose(a.position(s)[:, :2], ref, atol=2e-11)


@pytest.mark.parametrize(
    "L, k0, k1",
    [(300.0, 0.0, 1 / 250), (500.0, 0.0, 1 / 400), (250.0, 1 / 1000, 1 / 200),  # 5 panels raw
     (650.0, 0.0, -1 / 250),  # 11 raw
     (100.0, 0.0, 1 / 300), (180.0, 1 / 300, -1 / 600), (700.0, 0.0, 1 / 250)],  # even raw
)
def test_helmert_kink_on_a_panel_boundary(L, k0, k1):
    """Schramm's biquadratic parabola (IFC 4.3 spiral entities) has a curvature-rate jump at xi = 1/2:
    whatever the panel count max(4, ceil(L kmax / 0.25)) (odd or even), positions match
    scipy.quad with ``points=[L/2]`` to 1e-10 m (before the fix ~2e-6 m with odd counts)."""
    a = Alignment([Spiral(L, k0, k1, "helmert")])
    s = np.concatenate([np.linspace(0.0, L, 13), [0.5 * L, 0.595 * L, 0.9 * L]])
    ref = np.array([plan_by_quad(k0, k1, L, "helmert", si) for si in s])
    assert_allclose(a.position(s)[:, :2], ref, rtol=0, atol=1e-10)


def test_near_circular_clothoid_uses_stable_path():
    # curvature change 1e-9 1/m: Fresnel differences would cancel; the quadrature fallback
    # must still agree with the naive integral
    k0, k1, L = 1 / 1000, 1 / 1000 + 1e-9, 200.0
    a = Alignment([Spiral(L, k0, k1)])
    s = np.array([50.0, 200.0])
    ref = np.array([plan_by_quad(k0, k1, L, "clothoid", si) for si in s])
    assert_allclose(a.position(s)[:, :2], ref, atol=1e-10)


def test_composite_chaining_matches_segmentwise_reference():
    a = composite("sine")
    # independent re-chaining from the segment end states computed with scipy.quad
    x, y, psi = 10.0, -5.0, 0.3
    stations, expected = [], []
    u0 = 0.0
    for seg in a.horizontal:
        k0, k1 = seg.k_start, seg.k_end
        law = seg.law if isinstance(seg, Spiral) else "linear"
        for frac in (0.37, 1.0):
            s = frac * seg.length
            lx, ly = plan_by_quad(k0, k1, seg.length, law, s)
            stations.append(u0 + s)
            expected.append([x + math.cos(psi) * lx - math.sin(psi) * ly,
                             y + math.sin(psi) * lx + math.cos(psi) * ly])
        x, y = expected[-1]
        F = float(transitions.blend_integral(law, 1.0))
        psi += k0 * seg.length + (k1 - k0) * seg.length * F
        u0 += seg.length
    assert_allclose(a.position(np.array(stations))[:, :2], expected, atol=1e-9)


@pytest.mark.parametrize("pivot", ["centre", "inner"])
def test_arc_length_against_quad(pivot):
    a = composite("helmert", pivot)

    def speed(v: float) -> float:
        return float(np.linalg.norm(a.position(v, der=1)))

    u = np.array([0.0, 40.0, 150.0, 300.0, 470.0])
    brk = sorted(set(a.joints.tolist()))
    ref = [sum(quad(speed, lo, min(hi, ui), epsabs=1e-12, epsrel=1e-13)[0]
               for lo, hi in zip(brk[:-1], brk[1:]) if lo < ui) for ui in u]
    assert_allclose(a.arc_length(u), ref, atol=1e-9)


# ----------------------------------------------------------------- frame and Euler angles


def test_frame_is_rz_ry_rx_of_euler_angles():
    a = composite("bloss")
    u = np.linspace(0.0, a.length, 37)
    e = a.euler(u)
    R = Rotation.from_euler("ZYX", np.column_stack([e[:, 0], -e[:, 1], e[:, 2]])).as_matrix()
    A = a.frame(u)
    assert_allclose(A, R, atol=1e-14)
    # Rathod & Shabana 2006 closed forms of t and j
    psi, th, ph = e.T
    t = np.column_stack([np.cos(th) * np.cos(psi), np.cos(th) * np.sin(psi), np.sin(th)])
    j = np.column_stack([-np.sin(th) * np.sin(ph) * np.cos(psi) - np.cos(ph) * np.sin(psi),
                         -np.sin(th) * np.sin(ph) * np.sin(psi) + np.cos(ph) * np.cos(psi),
                         np.cos(th) * np.sin(ph)])
    assert_allclose(A[:, :, 0], t, atol=1e-15)
    assert_allclose(A[:, :, 1], j, atol=1e-15)
    assert_allclose(A[:, :, 2], np.cross(t, j), atol=1e-15)


def test_euler_definitions():
    a = composite("cosine", "inner")
    u = np.linspace(0.0, a.length, 41)
    e = a.euler(u)
    d = a.cant(u)
    assert_allclose(np.tan(e[:, 1]), a.grade(u), rtol=1e-14, atol=1e-18)
    assert_allclose(np.sin(e[:, 2]), (d[:, 0] - d[:, 1]) / 1.5, atol=1e-15)
    # centreline = gradient line raised by the mean rail head elevation (IFC 4.3)
    assert_allclose(a.position(u)[:, 2], a.height(u) + d.mean(axis=1), atol=1e-13)


def test_placement_consistent():
    a = composite("sine")
    u = np.linspace(0, a.length, 13)
    P = a.placement(u)
    assert_allclose(P[:, :3, :3], a.frame(u), atol=0)
    assert_allclose(P[:, :3, 3], a.position(u), atol=1e-12)
    assert_allclose(P[:, 3], np.tile([0, 0, 0, 1.0], (13, 1)), atol=0)


# ----------------------------------------------------------------- derivatives


def _interior(a: Alignment, n: int = 40, margin: float = 1e-2) -> np.ndarray:
    u = np.linspace(margin, a.length - margin, n)
    j = a.joints
    return u[np.min(np.abs(u[:, None] - j[None, :]), axis=1) > 5 * margin]


@pytest.mark.parametrize("law", ["clothoid", "bloss", "sine", "helmert", "cubic_parabola"])
def test_position_derivatives_vs_finite_differences(law):
    if law == "cubic_parabola":
        a = Alignment([Line(50.0), Spiral(100.0, 0.0, 1 / 300, law), Arc(60.0, 1 / 300),
                       Spiral(90.0, 1 / 300, 0.0, law)],
                      vertical=[VerticalCurve(300.0, 0.01, -0.02)],
                      cant=[Cant.superelevation(300.0, 0.0, 0.1, "right", "inner", "sine")],
                      check_curvature=False)  # the cubic parabola ends ~4 % off 1/R
    else:
        a = composite(law, "inner")
    u = _interior(a)
    h = 1e-3
    for der in (1, 2, 3):
        fd = (a.position(u + h, der - 1) - a.position(u - h, der - 1)) / (2 * h)
        scale = np.max(np.abs(a.position(u, der)))
        assert_allclose(a.position(u, der), fd, atol=1e-5 * scale + 1e-12, err_msg=f"der {der}")


@pytest.mark.parametrize("law", ["clothoid", "bloss", "cosine", "helmert"])
def test_euler_and_cant_derivatives_vs_finite_differences(law):
    a = composite(law, "inner")
    u = _interior(a)
    h = 1e-3
    for der in (1, 2):
        fd = (a.euler(u + h, der - 1) - a.euler(u - h, der - 1)) / (2 * h)
        scale = np.max(np.abs(a.euler(u, der)), axis=0) + 1e-12
        assert_allclose(a.euler(u, der) / scale, fd / scale, atol=1e-5, err_msg=f"der {der}")
    for der in (1, 2, 3):
        fd = (a.cant(u + h, der - 1) - a.cant(u - h, der - 1)) / (2 * h)
        scale = np.max(np.abs(a.cant(u, der))) + 1e-12
        assert_allclose(a.cant(u, der), fd, atol=1e-5 * scale)
    fd = (a.curvature(u + h) - a.curvature(u - h)) / (2 * h)
    assert_allclose(a.curvature(u, der=1), fd, atol=1e-9)


def test_finite_difference_error_converges_at_order_two():
    # the analytic derivative is the limit of the central difference: error ~ h^2
    a = composite("sine", "inner")
    u = _interior(a, 15, margin=0.5)
    hs = np.array([0.4, 0.2, 0.1, 0.05])
    errs = []
    for h in hs:
        fd = (a.euler(u + h) - a.euler(u - h)) / (2 * h)
        errs.append(np.max(np.abs(fd - a.euler(u, der=1))))
    rate = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert 1.8 < rate < 2.2


def test_angular_velocity_from_euler_rates():
    # Rathod & Shabana 2006: omega = psi' e_Z - theta' Rz(psi) e_y + phi' t (per unit station here);
    # compare with the skew part of dA/du A^T by central differences
    a = composite("cosine")
    u = _interior(a, 20)
    h = 1e-4
    dA = (a.frame(u + h) - a.frame(u - h)) / (2 * h)
    A = a.frame(u)
    W = dA @ np.transpose(A, (0, 2, 1))
    w_fd = np.column_stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]])
    e, de = a.euler(u), a.euler(u, der=1)
    ey = np.column_stack([-np.sin(e[:, 0]), np.cos(e[:, 0]), 0 * e[:, 0]])
    w = (de[:, :1] * np.array([0, 0, 1.0]) - de[:, 1:2] * ey + de[:, 2:3] * A[:, :, 0])
    assert_allclose(w, w_fd, atol=1e-9)


# ----------------------------------------------------------------- spiral with cant ramp


def test_clothoid_with_linear_cant_ramp_closed_form():
    # closed form of the clothoid with a linear cant ramp (FD-checked): R=300, L_s=100, h1=0.150, b=1.5, left-hand curve, zero grade, rotation
    # about the centreline; phi = -asin(h1 s/(L_s b)), phi' = -(h1/L_s)/sqrt(b^2 - h^2);
    # rails r = R +- (b/2) j (table at s=0, 50, 100; the rail tangents belong to track.rails)
    R, Ls, h1, b = 300.0, 100.0, 0.150, 1.5
    a = Alignment([Spiral(Ls, 0.0, 1 / R)],
                  cant=[Cant.superelevation(Ls, 0.0, h1, "right")], rail_head_distance=b)
    s = np.array([0.0, 50.0, 100.0])
    e, de = a.euler(s), a.euler(s, der=1)
    h = h1 * s / Ls
    assert_allclose(e[:, 0], s**2 / (2 * R * Ls), rtol=1e-14)
    assert_allclose(de[:, 0], s / (R * Ls), rtol=1e-14)
    assert_allclose(e[:, 2], -np.arcsin(h / b), atol=1e-15)
    assert_allclose(de[:, 2], -(h1 / Ls) / np.sqrt(b * b - h * h), rtol=1e-13)
    A = a.frame(s)
    ph, ps = e[:, 2], e[:, 0]
    assert_allclose(A[:, :, 1], np.column_stack([-np.cos(ph) * np.sin(ps),
                                                 np.cos(ph) * np.cos(ps), np.sin(ph)]), atol=1e-15)
    assert_allclose(A[:, :, 2], np.column_stack([np.sin(ph) * np.sin(ps),
                                                 -np.sin(ph) * np.cos(ps), np.cos(ph)]), atol=1e-15)
    Rc = a.position(s)
    rl = Rc + 0.5 * b * A[:, :, 1]
    rr = Rc - 0.5 * b * A[:, :, 1]
    assert_allclose(rl, [[0, 0.75, 0], [49.960118, 1.442770, -0.0375],
                         [99.598781, 6.280442, -0.075]], atol=1e-6)
    assert_allclose(rr, [[0, -0.75, 0], [50.022522, -0.054053, 0.0375],
                         [99.846378, 4.808642, 0.075]], atol=1e-6)


def test_rail_heads_at_their_elevations():
    # the rail head points R +- (b/2) j sit at the given elevations over the gradient line
    # (sin phi = (D_L - D_R)/b and the lift (D_L + D_R)/2 together), any pivot
    a = composite("bloss", "inner")
    u = np.linspace(0, a.length, 23)
    R, A, d = a.position(u), a.frame(u), a.cant(u)
    zl = R[:, 2] + 0.75 * A[:, 2, 1]
    zr = R[:, 2] - 0.75 * A[:, 2, 1]
    # at grade the lateral axis has z = cos(theta) sin(phi); elevations are along global Z
    ct = np.cos(np.arctan(a.grade(u)))
    assert_allclose(zl - zr, ct * (d[:, 0] - d[:, 1]), atol=1e-13)
    assert_allclose(0.5 * (zl + zr) - a.height(u), d.mean(axis=1), atol=1e-13)


# ----------------------------------------------------------------- joints


@pytest.mark.filterwarnings("ignore::track.alignment.CurvatureJumpWarning")
def test_joints_and_continuity_report():
    a = Alignment([Line(100.0), Arc(50.0, 1 / 300), Spiral(80.0, 1 / 300, 0.0), Line(20.0)],
                  vertical=[Grade(120.0, 0.0), VerticalCurve(100.0, 0.0, 0.02),
                            VerticalCurve(30.0, 0.02, 0.0)],
                  cant=[Cant(100.0, 0, 0, 0, 0, "constant"),
                        Cant(50.0, 0.0, 0.0, 0.0, 0.06, "linear"),
                        Cant(80.0, 0.0, 0.0, 0.06, 0.0, "linear")])
    assert_allclose(a.joints, [0, 100, 120, 150, 220, 230, 250], atol=0)
    line_arc = a.joint_continuity(100.0)
    assert line_arc.c0 and not line_arc.c1
    assert line_arc.continuous["heading"] and not line_arc.continuous["curvature"]
    assert_allclose(line_arc.jumps["curvature"], 1 / 300, rtol=1e-12)
    assert not line_arc.continuous["cant_rate"]
    assert_allclose(line_arc.jumps["cant_rate"], 0.06 / 50, rtol=1e-12)
    arc_spiral = a.joint_continuity(150.0)
    assert arc_spiral.continuous["curvature"] and not arc_spiral.continuous["curvature_rate"]
    vc = a.joint_continuity(120.0)
    assert vc.continuous["grade"] and not vc.continuous["vertical_curvature"]
    assert vc.order == 0
    assert len(a.joint_continuity()) == 7
    with pytest.raises(StationError, match="not a joint"):
        a.joint_continuity(101.0)


def test_cant_list_ending_with_cant_raises():
    with pytest.raises(ContinuityError, match="150"):
        Alignment([Line(200.0)], cant=[Cant(150.0, 0.0, 0.0, 0.0, 0.06)])


def test_cant_jump_raises():
    with pytest.raises(ContinuityError, match="station 50"):
        Alignment([Line(100.0)], cant=[Cant(50.0, 0, 0.0, 0, 0.05),
                                       Cant(50.0, 0, 0.0, 0.04, 0.0)])


@pytest.mark.parametrize(
    "segments, i, k_left, k_right",
    [([Line(100.0), Arc(50.0, 1 / 300)], 1, 0.0, 1 / 300),  # Line -> Arc
     ([Arc(50.0, 1 / 300), Line(100.0)], 1, 1 / 300, 0.0),  # Arc -> Line
     ([Arc(50.0, 1 / 300), Arc(60.0, 1 / 500)], 1, 1 / 300, 1 / 500),  # compound
     ([Arc(50.0, 1 / 300), Arc(60.0, -1 / 300)], 1, 1 / 300, -1 / 300),  # reverse
     ([Line(100.0), Spiral(50.0, 1 / 500, 1 / 300)], 1, 0.0, 1 / 500),
     ([Spiral(50.0, 0.0, 1 / 300), Arc(20.0, 1 / 400)], 1, 1 / 300, 1 / 400)],
)
def test_curvature_jump_warns_naming_joint_station_and_curvatures(segments, i, k_left, k_right):
    """A warning states any jump: horizontal curvature jumps are a
    CurvatureJumpWarning (a ContinuityWarning) naming joint, station and both curvatures."""
    u = float(sum(s.length for s in segments[:i]))
    match = (rf"joint {i} at station {u!r}: curvature jumps from "
             rf"{re.escape(repr(k_left))} 1/m .* to {re.escape(repr(k_right))} 1/m")
    with pytest.warns(CurvatureJumpWarning, match=match):
        a = Alignment(segments)
    assert issubclass(CurvatureJumpWarning, ContinuityWarning)
    assert_allclose(a.joint_continuity(u).jumps["curvature"], abs(k_right - k_left), rtol=1e-12)
    # silenced by the flag, and by the documented filter category
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Alignment(segments, check_curvature=False)
        warnings.filterwarnings("ignore", category=CurvatureJumpWarning)
        Alignment(segments)


def test_continuity_warning_as_error_from_the_command_line():
    """The warnings are UserWarnings, so ``python -W error::UserWarning`` turns a Line -> Arc
    joint into an error (Python 3.11's -W resolves only built-in categories at start-up;
    ``pytest -W error::track.alignment.ContinuityWarning`` and
    ``warnings.simplefilter("error", ContinuityWarning)`` name the class itself)."""
    import subprocess
    import sys

    code = ("from track.alignment import Alignment, Line, Arc\n"
            "Alignment([Line(10.0), Arc(10.0, 0.01)])\n")
    run = subprocess.run([sys.executable, "-W", "error::UserWarning", "-c", code],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode != 0 and "CurvatureJumpWarning" in run.stderr
    ok = subprocess.run([sys.executable, "-W", "error::UserWarning",
                         "-c", code.replace("0.01)]", "0.01)], check_curvature=False")],
                        capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("error", ContinuityWarning)
        with pytest.raises(CurvatureJumpWarning, match="station 10.0"):
            Alignment([Line(10.0), Arc(10.0, 0.01)])


def test_smooth_design_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = composite("sine")
    for j in a.joint_continuity():
        assert j.c0


def test_grade_kink_warns():
    with pytest.warns(ContinuityWarning, match="grade jumps") as rec:
        a = Alignment([Line(100.0)], vertical=[Grade(50.0, 0.01), Grade(50.0, 0.0)])
    assert not any(issubclass(w.category, RailGapWarning) for w in rec)
    j = a.joint_continuity(50.0)
    assert j.c0 and not j.c1 and j.order == 0  # a kink without cant: rails join
    assert j.jumps["rail_left"] < 1e-12 and j.jumps["rail_right"] < 1e-12


def _rails_by_frame(a: Alignment, u: np.ndarray) -> np.ndarray:
    """Naive rails R +- (b/2) j with j built from the Euler angles (Rathod & Shabana 2006)."""
    psi, th, ph = a.euler(u).T
    j = np.column_stack([-np.sin(th) * np.sin(ph) * np.cos(psi) - np.cos(ph) * np.sin(psi),
                         -np.sin(th) * np.sin(ph) * np.sin(psi) + np.cos(ph) * np.cos(psi),
                         np.cos(th) * np.sin(ph)])
    R = a.position(u)
    b = a.rail_head_distance
    return np.stack([R + 0.5 * b * j, R - 0.5 * b * j])


@pytest.mark.parametrize("g1, g2, h", [(0.02, -0.01, 0.15), (0.0, 0.005, 0.11),
                                        (-0.03, 0.01, 0.08)])
def test_grade_jump_under_cant_tears_the_rails(g1, g2, h):
    """A grade jump under cant turns the banked lateral axis j: each rail jumps by
    b |sin phi| |sin(dtheta/2)| (2.25e-3 m for 2 % -> -1 % under 150 mm). Warned with the
    station and the gap, order -1 (torn); compared with rails from the Euler-angle frame
    extrapolated to the joint from both sides."""
    cant = [Cant.superelevation(200.0, h, h, "right", law="constant")]
    with pytest.warns(RailGapWarning, match=r"station 100\.0: grade jumps .* under cant .*gap "
                      r"of [0-9.e-]+ m"):
        a = Alignment([Arc(200.0, 1 / 400)], vertical=[Grade(100.0, g1), Grade(100.0, g2)],
                      cant=cant)
    b = 1.5
    gap = b * (h / b) * abs(math.sin(0.5 * (math.atan(g2) - math.atan(g1))))
    j = a.joint_continuity(100.0)
    assert j.order == -1 and not j.c0
    assert_allclose([j.jumps["rail_left"], j.jumps["rail_right"]], [gap, gap], rtol=1e-9)
    d = 1e-4  # linear extrapolation, error O(d^2 r'') << gap
    lo = 2 * _rails_by_frame(a, np.array([100.0 - d]))[:, 0] - _rails_by_frame(
        a, np.array([100.0 - 2 * d]))[:, 0]
    hi = 2 * _rails_by_frame(a, np.array([100.0 + d]))[:, 0] - _rails_by_frame(
        a, np.array([100.0 + 2 * d]))[:, 0]
    assert_allclose(np.linalg.norm(hi - lo, axis=1), [gap, gap], rtol=1e-6)


def test_vertical_list_ending_on_a_grade_under_cant_warns():
    """The level rest after a vertical list ending on a non-zero grade is a grade kink; under
    cant it tears the rails too, and the message says the list ends there."""
    with pytest.warns(RailGapWarning, match="station 60.0.*vertical list ends there"):
        a = Alignment([Arc(100.0, -1 / 300)], vertical=[Grade(60.0, 0.01)],
                      cant=[Cant.superelevation(100.0, 0.1, 0.1, "left", law="constant")])
    gap = 0.1 * abs(math.sin(0.5 * math.atan(0.01)))
    assert_allclose(a.joint_continuity(60.0).jumps["rail_left"], gap, rtol=1e-9)


@pytest.mark.filterwarnings("ignore::track.alignment.CurvatureJumpWarning")
def test_joint_takes_right_segment():
    a = Alignment([Line(100.0), Arc(50.0, 1 / 300)])
    assert_allclose(a.curvature([100.0, 150.0]), [1 / 300, 1 / 300], rtol=1e-15)
    assert_allclose(a.segments_at([0.0, 99.0, 100.0, 150.0])[:, 0], [0, 0, 1, 1])
    assert_allclose(a.segments_at(120.0), [1, -1, -1])  # no vertical, no cant given


# ----------------------------------------------------------------- shapes and invariance


def test_shapes():
    a = composite()
    assert a.position(3.0).shape == (3,)
    assert a.frame(3.0).shape == (3, 3)
    assert a.placement(3.0).shape == (4, 4)
    assert a.euler(np.ones((2, 5))).shape == (2, 5, 3)
    assert a.cant(np.ones(4)).shape == (4, 2)
    assert a.curvature(np.ones((2, 3))).shape == (2, 3)
    assert np.ndim(a.arc_length(1.0)) == 0


@settings(max_examples=25, deadline=None)
@given(
    x0=st.floats(-1e4, 1e4), y0=st.floats(-1e4, 1e4), z0=st.floats(-100, 100),
    heading=st.floats(-7, 7), frac=st.floats(0, 1),
)
def test_rigid_motion_invariance(x0, y0, z0, heading, frac):
    segs = [Line(30.0), Spiral(60.0, 0.0, 1 / 250, "bloss"), Arc(40.0, 1 / 250),
            Spiral(50.0, 1 / 250, -1 / 400, "clothoid"), Spiral(40.0, -1 / 400, 0.0, "sine")]
    a0 = Alignment(segs, vertical=[VerticalCurve(220.0, 0.01, -0.005)])
    a1 = Alignment(segs, vertical=[VerticalCurve(220.0, 0.01, -0.005)], start=(x0, y0, z0),
                   heading=heading)
    u = frac * a0.length
    Rz = Rotation.from_euler("z", heading).as_matrix()
    assert_allclose(a1.position(u), Rz @ a0.position(u) + [x0, y0, z0], atol=1e-9)
    assert_allclose(a1.frame(u), Rz @ a0.frame(u), atol=1e-12)


# ----------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Line(0.0), "length must be > 0"),
        (lambda: Line(-3.0), "-3.0"),
        (lambda: Arc(10.0, float("nan")), "finite"),
        (lambda: Arc(10.0, 0.0), "curvature"),
        (lambda: Spiral(10.0, 0.0, 1e-3, "parabolic-ish"), "parabolic-ish"),
        (lambda: Spiral(10.0, 1e-3, 2e-3, "cubic_parabola"), "exactly one"),
        (lambda: Spiral(10.0, 0.0, 0.0, "cubic"), "exactly one"),
        (lambda: Grade(float("inf"), 0.0), "finite"),
        (lambda: Cant(10.0, 0, 0.1, 0, 0, "constant"), "equal start and end"),
        (lambda: Cant(10.0, 0, 0, 0, 0, "zigzag"), "zigzag"),
        (lambda: Alignment([]), "at least one"),
        (lambda: Alignment([Grade(10.0, 0.0)]), "horizontal segment 0"),
        (lambda: Alignment([Line(10.0)], vertical=[Grade(11.0, 0.0)]), "longer"),
        (lambda: Alignment([Line(10.0)], cant=[Cant(5.0, 0, 0, 0, 0), Cant(6.0, 0, 0, 0, 0)]),
         "longer"),
        (lambda: Alignment([Line(10.0)], start=(0, np.nan, 0)), "start"),
    ],
)
def test_bad_segments(make, match):
    with pytest.raises(SegmentError, match=match):
        make()


def test_cant_larger_than_rail_head_distance():
    with pytest.raises(CantError, match="1.5"):
        Alignment([Line(10.0)], cant=[Cant.superelevation(10.0, 1.6, 1.6, "left",
                                                          law="constant")])
    with pytest.raises(CantError, match="side"):
        Cant.superelevation(10.0, 0.0, 0.1, "outer")


@pytest.mark.parametrize("u", [-1.0, 10.5, np.nan])
def test_bad_stations(u):
    a = Alignment([Line(10.0)])
    with pytest.raises(StationError, match="nan|-1.0|10.5"):
        a.position([1.0, u])


@pytest.mark.parametrize(
    "u, match",
    [("abc", "str 'abc'"), ([1.0, "x"], "str 'x'"), (1 + 1j, r"complex \(1\+1j\)"),
     (None, "got None"), ([1.0, None], "None"), (True, "bool True"),
     ([[1.0, 2.0], [3.0]], "regular array"), (["1", "2"], "str '1'"),
     ([1.0, np.inf], "inf"), (np.array([2.0, np.nan]), r"nan \(index 1\)")],
)
def test_bad_station_values_are_station_errors(u, match):
    """Non-real stations raise StationError (a TrackError) naming the value, never a plain
    ValueError/TypeError or a silent NaN."""
    a = Alignment([Line(10.0)])
    for call in (a.position, a.frame, a.placement, a.cant, a.station_at):
        with pytest.raises(StationError, match=match):
            call(u)


@pytest.mark.parametrize(
    "kwargs, match",
    [(dict(horizontal=None), "horizontal must be a sequence.*None"),
     (dict(horizontal=Line(5.0)), "single Line"),
     (dict(horizontal=[Line(5.0)], vertical=None), "vertical must be a sequence"),
     (dict(horizontal=[Line(5.0)], cant=3), "cant must be a sequence.*3"),
     (dict(horizontal=[Line(5.0)], start=("a", 0, 0)), r"start\[0\].*str 'a'"),
     (dict(horizontal=[Line(5.0)], start=(0, 0)), "start")],
)
def test_bad_alignment_arguments_are_segment_errors(kwargs, match):
    with pytest.raises(SegmentError, match=match):
        Alignment(**kwargs)


def test_superelevation_pivots():
    c = Cant.superelevation(10.0, 0.0, 0.1, "right", "centre")
    assert (c.left_end, c.right_end) == (-0.05, 0.05)
    c = Cant.superelevation(10.0, 0.0, 0.1, "left", "inner")
    assert (c.left_end, c.right_end) == (0.1, 0.0)


def test_cubic_parabola_end_curvature_jump_reported_and_warned():
    # y = x^3/(6RL), IfcPolynomialCurve: y'' = x/(RL) at x = 99.727 and slope 0.165758 give an end curvature of
    # 0.99727/(1 + 0.165758^2)^1.5 / 300, not 1/300: reported and warned (about 4 % off)
    k_end = (99.727029 / (300 * 100)) / (1 + 0.165758**2) ** 1.5
    assert f"{k_end:.5f}" == "0.00319"
    with pytest.warns(CurvatureJumpWarning, match=r"station 100\.0: curvature jumps from "
                      r"0\.00319\d* 1/m .* to 0\.00333\d* 1/m .*cubic parabola's end curvature"):
        a = Alignment([Spiral(100.0, 0.0, 1 / 300, "cubic_parabola"), Arc(50.0, 1 / 300)])
    j = a.joint_continuity(100.0)
    assert_allclose(j.jumps["curvature"], 1 / 300 - k_end, rtol=1e-5)
    assert j.c0 and not j.c1


def test_station_at_inverts_arc_length():
    # helix of helix closed form: s = 100 m of 3D arc is the station 100 cos(theta)
    a = Alignment([Arc(300.0, 1 / 500)], vertical=[Grade(300.0, 0.01)])
    assert_allclose(a.station_at(100.0), 100.0 * math.cos(math.atan(0.01)), rtol=1e-13)
    b = composite("bloss", "inner")
    u = np.linspace(0, b.length, 17)
    assert_allclose(b.station_at(b.arc_length(u)), u, atol=1e-9)
    with pytest.raises(StationError, match="arc length"):
        b.station_at(b.arc_length_total + 1.0)


def test_constant_curvature_spiral_is_an_arc():
    s = np.linspace(0, 80, 9)
    sp = Alignment([Spiral(80.0, 1 / 300, 1 / 300, "clothoid")])
    arc = Alignment([Arc(80.0, 1 / 300)])
    assert_allclose(sp.position(s), arc.position(s), atol=1e-11)
    assert_allclose(sp.frame(s), arc.frame(s), atol=1e-13)


def test_unsorted_stations(rng):
    a = composite("cosine")
    u = rng.uniform(0, a.length, 200)
    order = np.argsort(u)
    assert_allclose(a.position(u)[order], a.position(u[order]), atol=0)
    assert_allclose(a.arc_length(u)[order], a.arc_length(u[order]), atol=0)


def test_fused_placement_matches_layer_by_layer_evaluation(rng):
    """The fused kernel behind position/frame/placement (uniform-cell segment lookup, one pass)
    against the layer-by-layer path (np.searchsorted per layout, the horizontal, vertical and
    cant kernels) with the frame from scipy's Rotation (intrinsic ZYX = Rz Ry(-theta) Rx),
    at random-order stations, at every joint and a hair either side; every segment type
    (line, arc, Fresnel and near-circular clothoids, quadrature, Helmert, both cubic
    parabolas) and a 1 mm segment far below the lookup cell size."""
    k = 1 / 300
    a = Alignment(
        [Line(50.0), Spiral(80.0, 0.0, k), Arc(40.0, k), Spiral(60.0, k, 1 / 900, "helmert"),
         Spiral(30.0, 1 / 900, 1 / 900 + 1e-9), Arc(1e-3, 1 / 900), Spiral(70.0, 1 / 900, 0.0,
                                                                            "bloss"),
         Line(1e-3), Spiral(100.0, 0.0, -k, "cubic_parabola"), Arc(30.0, -k),
         Spiral(90.0, -k, 0.0, "cubic_parabola"), Line(40.0)],
        vertical=[Grade(100.0, 0.01), VerticalCurve(150.0, 0.01, -0.02), Grade(1e-3, -0.02),
                  VerticalCurve(200.0, -0.02, 0.0)],
        cant=[Cant(50.0, 0, 0, 0, 0, "constant"),
              Cant.superelevation(80.0, 0.0, 0.1, "right", law="linear"),
              Cant.superelevation(40.0, 0.1, 0.1, "right", law="constant"),
              Cant(160.0, -0.05, 0.0, 0.05, 0.0, "helmert")],
        check_curvature=False)
    j = a.joints
    u = np.concatenate([rng.uniform(0, a.length, 3000), j, np.clip(j - 1e-12, 0, a.length),
                        np.clip(j + 1e-12, 0, a.length), np.nextafter(j, np.inf)[:-1]])
    u = rng.permutation(u)
    x, y, psi, _, _ = a._horizontal(u)
    z, g, _ = a._vertical(u)
    c = a._cant(u)
    R = np.column_stack([x, y, z + c.mean(axis=1)])
    angles = np.column_stack([psi, -np.arctan(g), np.arcsin((c[:, 0] - c[:, 1]) / 1.5)])
    A = Rotation.from_euler("ZYX", angles).as_matrix()
    assert_allclose(a.position(u), R, rtol=0, atol=1e-11)
    assert_allclose(a.frame(u), A, rtol=0, atol=1e-14)
    P = a.placement(u)
    assert_allclose(P[:, :3, :3], A, rtol=0, atol=1e-14)
    assert_allclose(P[:, :3, 3], R, rtol=0, atol=1e-11)
    assert_allclose(P[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (u.size, 1)), atol=0)
    # the lookup itself equals searchsorted (right) - 1, clipped
    from track import _kernels as K

    for (starts, lo, hi), inv in zip(a._lookup, a._inv_cell):
        ref = np.clip(np.searchsorted(starts, u, side="right") - 1, 0, starts.size - 1)
        got = np.array([K._locate(float(v), starts, lo, hi, float(inv)) for v in u[:2000]])
        assert np.array_equal(got, ref[:2000])


@settings(max_examples=30, deadline=None)
@given(length=st.one_of(st.floats(max_value=0.0), st.just(float("nan")),
                        st.just(float("inf"))),
       kind=st.sampled_from(["line", "arc", "spiral", "grade", "vc", "cant"]))
def test_bad_lengths_rejected(length, kind):
    make = {
        "line": lambda: Line(length),
        "arc": lambda: Arc(length, 1e-3),
        "spiral": lambda: Spiral(length, 0.0, 1e-3, "bloss"),
        "grade": lambda: Grade(length, 0.0),
        "vc": lambda: VerticalCurve(length, 0.0, 0.01),
        "cant": lambda: Cant(length, 0, 0, 0, 0),
    }[kind]
    with pytest.raises(SegmentError, match="length"):
        make()


def test_joints_merge_round_off_duplicates():
    # 0.1 + 0.2 != 0.3 in floating point: the vertical end and the horizontal end are one joint
    a = Alignment([Line(0.1), Line(0.2)], vertical=[Grade(0.3, 0.0)],
                  cant=[Cant(0.1, 0, 0, 0, 0, "constant")])
    assert a.joints.size == 3
    assert_allclose(a.joints, [0.0, 0.1, 0.3], atol=1e-15)
    assert a.joints[-1] == a.length
    assert all(j.c2 for j in a.joint_continuity())


def test_given_start_headings_kink_the_chain():
    """Alignment(headings=...): a segment started at a given heading turns the chain there;
    positions stay continuous, the heading jump is the given one (joint_continuity), it is
    warned, and the segment's end is the closed form from its own start heading."""
    with pytest.warns(ContinuityWarning, match=r"joint 1 at station 10.0.*\+0.1 rad"):
        a = Alignment([Line(10.0), Arc(20.0, 0.02)], headings=[None, 0.1])
    j = a.joint_continuity(10.0)
    assert_allclose(j.jumps["heading"], 0.1, rtol=1e-12)
    assert j.jumps["position"] < 1e-12
    psi0, R = 0.1, 50.0
    end = np.array([10.0, 0.0]) + R * np.array([math.sin(psi0 + 0.4) - math.sin(psi0),
                                                 math.cos(psi0) - math.cos(psi0 + 0.4)])
    assert_allclose(a.position(30.0)[:2], end, atol=1e-12)
    with pytest.raises(SegmentError, match="headings has 1 entries for 2"):
        Alignment([Line(10.0), Line(5.0)], headings=[0.0])
    with pytest.raises(SegmentError, match=r"headings\[1\].*str"):
        Alignment([Line(10.0), Line(5.0)], headings=[None, "0.1"])
