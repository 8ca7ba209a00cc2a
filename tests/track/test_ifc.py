"""Tests of track.io.read_ifc against ifcopenshell and closed forms.

References: IFC 4.3 ADD2 §5.4.3 (IfcAlignment and its segment design parameters),
ifcopenshell.api.alignment, the buildingSMART IFC alignment tutorial (Section 2) for the
spiral end points; known faults of ifcopenshell 0.9 (plan drift up to ~6.5e-7 m, wrong roll inside cant
transitions; hence cant transitions are checked against the IFC formulas sin(phi) =
(D_L - D_R)/b and z raised by (D_L + D_R)/2, and against ifcopenshell only where the cant is
constant); tests/data/README.md (the buildingSMART Railway Room sample files).

One more ifcopenshell 0.9 fault found here: its HELMERTCURVE evaluation leaves the
second-half law, e.g. a 100 m spiral inf -> 300 m ends at y = 4.850833 m instead of Schramm's
4.851061 m (quadrature of Schramm's law; buildingSMART IFC alignment tutorial; independent quadrature agrees with the latter). HELMERTCURVE
is therefore checked against quadrature, and against ifcopenshell only on its first half.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.special import fresnel

ifcopenshell = pytest.importorskip("ifcopenshell")
import ifcopenshell.api  # noqa: E402
import ifcopenshell.api.alignment as ifc_al  # noqa: E402
import ifcopenshell.geom  # noqa: E402
from ifcopenshell import ifcopenshell_wrapper as ifc_w  # noqa: E402

from track import alignment as al  # noqa: E402
from track.errors import FormatError  # noqa: E402
from track.io import ifc_records, read_ifc  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "data"
CLOTHOID = DATA / "GENERATED__HorizontalAlignment_Clothoid_100.0_inf_300_1_Meter.ifc"
BLOSS = DATA / "GENERATED__HorizontalAlignment_BlossCurve_100.0_inf_300_1_Meter.ifc"
CANT_CONST = DATA / "GENERATED__CantAlignment_ConstantCant_100.0_inf_300_1_Meter.ifc"
CANT_LINEAR = DATA / "GENERATED__CantAlignment_LinearTransition_100.0_inf_300_1_Meter.ifc"
SAMPLES = [CLOTHOID, BLOSS, CANT_CONST, CANT_LINEAR]

# ifcopenshell's plan positions drift by up to ~6.5e-7 m through spirals (ifcopenshell 0.9 cant faults)
TOL_POS_IFCOS = 2e-6
TOL_DIR_IFCOS = 1e-6


@pytest.fixture(autouse=True)
def _quiet_continuity():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", al.ContinuityWarning)
        yield


def ifc_eval(curve, u):
    """ifcopenshell's own evaluation: (m, 4, 4) with columns t, j, k, position."""
    s = ifcopenshell.geom.settings()
    ev = ifc_w.function_item_evaluator(s, ifc_w.map_shape(s, curve))
    return np.array([np.asarray(ev.evaluate(float(x))) for x in np.atleast_1d(u)])


def _open(path):
    from track.io.ifc import open_file

    return open_file(str(path), ifcopenshell)


def _representation(f, kind):
    align = f.by_type("IfcAlignment")[0]
    for rep in align.Representation.Representations:
        item = rep.Items[0]
        if item.is_a() == kind:
            return item
    raise LookupError(kind)


# ------------------------------------------------------------------ sample files (bSI)
def test_sample_clothoid_matches_file_and_fresnel():
    """The file's closing point (99.7225792178275, 5.5445423656288) and Fresnel
    (A & S 7.3): A^2 = R L, end heading L/(2R) = 1/6."""
    a = read_ifc(CLOTHOID)
    assert_allclose(a.position(100.0)[:2], [99.7225792178275, 5.5445423656288], atol=1e-9)
    assert_allclose(a.euler(100.0)[0], 1 / 6, atol=1e-14)
    s = np.linspace(0, 100, 51)
    A = math.sqrt(100 * 300)
    S, C = fresnel(s / (A * math.sqrt(math.pi)))
    assert_allclose(a.position(s)[:, :2], A * math.sqrt(math.pi) * np.c_[C, S], atol=1e-9)


def test_sample_bloss_matches_file():
    """The file's closing point (99.7468064174602, 4.98981104238495), end heading 1/6
    (quadrature of the Bloss law)."""
    a = read_ifc(BLOSS)
    assert_allclose(a.position(100.0)[:2], [99.7468064174602, 4.98981104238495], atol=1e-9)
    assert_allclose(a.euler(100.0)[0], 1 / 6, atol=1e-14)


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name.split("_")[3])
def test_samples_plan_vs_ifcopenshell(path):
    """Plan positions and tangents against ifcopenshell's evaluation of the file's own
    IfcCompositeCurve at 101 stations."""
    f = _open(path)
    a = read_ifc(f, layouts=("horizontal",))
    u = np.linspace(0, 100, 101)
    m = ifc_eval(_representation(f, "IfcCompositeCurve"), u)
    assert_allclose(a.position(u)[:, :2], m[:, :2, 3], atol=TOL_POS_IFCOS)
    assert_allclose(a.frame(u)[:, :2, 0], m[:, :2, 0], atol=1e-12)


def test_sample_linear_cant_closed_form():
    """LINEARTRANSITION, right rail 0 -> 0.16 m, b = 1.5 m: D_R = 0.16 u/100; sin(phi) =
    (D_L - D_R)/b; the axis rises by the mean, 0.08 m at the end, which is the z the file's
    IfcSegmentedReferenceCurve EndPoint states. (ifcopenshell's evaluation of this file's
    segmented reference curve puts the end at z = 8.0 m, a reading of the pre-IFC4.x-development
    PR #913 cant-curve encoding, so it is not compared; the file's end Axis is the normalised
    (0, D_R - D_L, b), a tilt of atan instead of asin, 6.0e-4 rad apart.)"""
    f = _open(CANT_LINEAR)
    a = read_ifc(f)
    assert a.rail_head_distance == 1.5
    u = np.linspace(0, 100, 41)
    dr = 0.16 * u / 100
    assert_allclose(a.cant(u), np.c_[np.zeros_like(u), dr], atol=1e-15)
    assert_allclose(a.euler(u)[:, 2], np.arcsin(-dr / 1.5), atol=1e-14)
    assert_allclose(a.frame(u)[:, 2, 1], -dr / 1.5, atol=1e-14)  # j_z = cos(theta) sin(phi)
    assert_allclose(a.position(u)[:, 2], dr / 2, atol=1e-15)
    src = _representation(f, "IfcSegmentedReferenceCurve")
    assert_allclose(a.position(100.0)[2], src.EndPoint.Location.Coordinates[1], atol=1e-12)


def test_sample_constant_cant_artefact_is_refused():
    """The ConstantCant sample types its segment CONSTANTCANT with 0 -> 0.16 m values (a
    generator artefact, tests/data/README.md): the reader names the entity; without the cant
    layout it reads, and matches ifcopenshell's IfcGradientCurve."""
    with pytest.raises(FormatError, match=r"#64=IfcAlignmentCantSegment \(CONSTANTCANT\)"):
        read_ifc(CANT_CONST)
    f = _open(CANT_CONST)
    a = read_ifc(f, layouts=("horizontal", "vertical"))
    u = np.linspace(0, 100, 51)
    m = ifc_eval(_representation(f, "IfcSegmentedReferenceCurve").BaseCurve, u)
    assert_allclose(a.position(u), m[:, :3, 3], atol=TOL_POS_IFCOS)
    assert_allclose(a.frame(u), m[:, :3, :3], atol=TOL_DIR_IFCOS)


# ------------------------------------------------------- alignments written with ifcopenshell
def new_file(length="m", angle="rad"):
    f = ifcopenshell.file(schema="IFC4X3_ADD2")
    ifcopenshell.api.run("root.create_entity", f, ifc_class="IfcProject", name="p")
    if length == "m":
        lu = ifcopenshell.api.run("unit.add_si_unit", f, unit_type="LENGTHUNIT")
    else:
        lu = ifcopenshell.api.run("unit.add_si_unit", f, unit_type="LENGTHUNIT", prefix="MILLI")
    if angle == "rad":
        au = ifcopenshell.api.run("unit.add_si_unit", f, unit_type="PLANEANGLEUNIT")
    else:
        au = ifcopenshell.api.run("unit.add_conversion_based_unit", f, name="degree")
    ifcopenshell.api.run("unit.assign_unit", f, units=[lu, au])
    ctx = ifcopenshell.api.run("context.add_context", f, context_type="Model")
    ifcopenshell.api.run("context.add_context", f, context_type="Model",
                         context_identifier="Axis", target_view="MODEL_VIEW", parent=ctx)
    return f


def write_alignment(f, horizontal, vertical=(), cant=(), start=(0.0, 0.0), heading=0.0,
                    rail_head_distance=1.5, name="A", scale=1.0, angle=1.0):
    """An IfcAlignment from design parameters with ifcopenshell's API (geometry created by
    ifcopenshell). horizontal: (type, R_start, R_end, L) with 0 = infinite radius; vertical:
    (type, L, z0, g0, g1); cant: (type, L, DL0, DL1, DR0, DR1). Lengths in m, angles in rad;
    written in the file's units with ``scale`` (file units per m) and ``angle`` (per rad)."""
    align = ifc_al.create(f, name, include_vertical=bool(vertical) or bool(cant),
                          include_cant=bool(cant))
    if cant:
        layout = ifc_al.get_cant_layout(align)
        layout.RailHeadDistance = rail_head_distance * scale
        d = 0.0
        for typ, L, l0, l1, r0, r1 in cant:
            ifc_al.create_layout_segment(f, layout, f.createIfcAlignmentCantSegment(
                StartDistAlong=d * scale, HorizontalLength=L * scale, StartCantLeft=l0 * scale,
                EndCantLeft=l1 * scale, StartCantRight=r0 * scale, EndCantRight=r1 * scale,
                PredefinedType=typ))
            d += L
    if vertical:
        layout = ifc_al.get_vertical_layout(align)
        d = 0.0
        for typ, L, z0, g0, g1 in vertical:
            ifc_al.create_layout_segment(f, layout, f.createIfcAlignmentVerticalSegment(
                StartDistAlong=d * scale, HorizontalLength=L * scale, StartHeight=z0 * scale,
                StartGradient=g0, EndGradient=g1,
                RadiusOfCurvature=(L / (g1 - g0) * scale if g1 != g0 else None),
                PredefinedType=typ))
            d += L
    layout = ifc_al.get_horizontal_layout(align)
    x, y, psi = start[0], start[1], heading
    for typ, r0, r1, L in horizontal:
        end = ifc_al.create_layout_segment(f, layout, f.createIfcAlignmentHorizontalSegment(
            StartPoint=f.createIfcCartesianPoint((x * scale, y * scale)),
            StartDirection=psi * angle, StartRadiusOfCurvature=float(r0) * scale,
            EndRadiusOfCurvature=float(r1) * scale, SegmentLength=L * scale,
            GravityCenterLineHeight=(0.0 if typ == "VIENNESEBEND" else None),
            PredefinedType=typ))
        x, y = float(end[0, 3]), float(end[1, 3])  # ifcopenshell's geometry is in metres
        psi = math.atan2(end[1, 0], end[0, 0])
    return align


def _plan(law, R=350.0):
    """LINE, spiral inf -> R, arc, spiral R -> inf (not for CUBIC, which starts straight),
    LINE."""
    plan = [("LINE", 0, 0, 60.0), (law, 0, R, 100.0), ("CIRCULARARC", R, R, 80.0)]
    if law != "CUBIC":
        plan.append((law, R, 0, 90.0))
    return plan + [("LINE", 0, 0, 70.0)]


PROFILE = [("CONSTANTGRADIENT", 120.0, 12.0, 0.01, 0.01),
           ("PARABOLICARC", 150.0, 13.2, 0.01, -0.005),
           ("CONSTANTGRADIENT", 130.0, 13.2 + 150 * 0.0025, -0.005, -0.005)]


@pytest.mark.parametrize("law", ["CLOTHOID", "BLOSSCURVE", "COSINECURVE", "SINECURVE", "CUBIC",
                                 "VIENNESEBEND"])
def test_written_alignment_vs_ifcopenshell(law):
    """LINE, spiral (inf -> R), CIRCULARARC, spiral (R -> inf, not for CUBIC), LINE with a
    grade / parabolic vertical curve / grade profile, away from the origin: positions (3D) and
    the track frame (t, j, k) against ifcopenshell's IfcGradientCurve at 301 stations."""
    f = new_file()
    horizontal = _plan(law)
    length = sum(h[3] for h in horizontal)
    vertical = list(PROFILE)
    vertical[-1] = (*vertical[-1][:1], length - 270.0, *vertical[-1][2:])
    # ifcopenshell maps a Viennese bend with the cant segment of the same index
    cant = ()
    if law == "VIENNESEBEND":
        cant = [("CONSTANTCANT", hh[3], 0, 0, 0, 0) for hh in horizontal]
    align = write_alignment(f, horizontal, vertical, cant, start=(1200.0, -300.0), heading=0.7)
    a = read_ifc(f)
    assert_allclose(a.length, length, rtol=1e-14)
    u = np.linspace(0, length - 1e-6, 301)
    curve = ifc_al.get_curve(align)
    m = ifc_eval(curve, u)
    assert_allclose(a.position(u), m[:, :3, 3], atol=TOL_POS_IFCOS)
    assert_allclose(a.frame(u), m[:, :3, :3], atol=TOL_DIR_IFCOS)


def _quad_spiral(k0, k1, L, f, s, psi0=0.0):
    def psi(x):
        return psi0 + quad(lambda t: k0 + (k1 - k0) * f(t / L), 0, x, points=[L / 2],
                           epsabs=1e-15)[0] if x > 0 else psi0

    return np.array([quad(lambda t: math.cos(psi(t)), 0, s, epsabs=1e-12)[0],
                     quad(lambda t: math.sin(psi(t)), 0, s, epsabs=1e-12)[0]])


def test_written_helmert_vs_quadrature_and_ifcopenshell_first_half():
    """HELMERTCURVE inf -> 300 m, L = 100 (quadrature of Schramm's law; buildingSMART IFC alignment tutorial: half (49.997244, 0.347204),
    end (99.751763, 4.851061)) and back 300 -> inf: Schramm's two quadratic halves by
    independent quadrature (1e-9 m); ifcopenshell only on the first half (see module doc)."""
    f = new_file()
    align = write_alignment(f, [("HELMERTCURVE", 0, 300, 100.0), ("HELMERTCURVE", 300, 0, 100.0)])
    a = read_ifc(f)

    def schramm(t):
        return 2 * t * t if t <= 0.5 else 1 - 2 * (1 - t) ** 2

    s = np.array([10.0, 25.0, 50.0, 75.0, 100.0])
    ref = np.array([_quad_spiral(0, 1 / 300, 100.0, schramm, x) for x in s])
    assert_allclose(a.position(s)[:, :2], ref, atol=1e-9)
    assert_allclose(a.position(np.array([50.0, 100.0]))[:, :2],
                    [[49.997244, 0.347204], [99.751763, 4.851061]], atol=1e-6)
    u = np.linspace(0, 50, 26)
    m = ifc_eval(ifc_al.get_curve(align), u)
    assert_allclose(a.position(u)[:, :2], m[:, :2, 3], atol=TOL_POS_IFCOS)
    # the exit spiral mirrors the entry: end heading 2 * 1/6, curvature back to 0
    assert_allclose(a.euler(200.0)[0], 1 / 3, atol=1e-14)
    assert_allclose(a.curvature(np.array([100.0, 125.0, 150.0, 175.0])),
                    [1 / 300, (1 - 2 / 16) / 300, 0.5 / 300, 2 / 16 / 300], rtol=1e-12)


BLENDS = {  # IFC 4.3 spiral entities, the cant laws of IfcAlignmentCantSegmentTypeEnum
    "LINEARTRANSITION": lambda t: t,
    "BLOSSCURVE": lambda t: 3 * t**2 - 2 * t**3,
    "COSINECURVE": lambda t: (1 - np.cos(np.pi * t)) / 2,
    "SINECURVE": lambda t: t - np.sin(2 * np.pi * t) / (2 * np.pi),
    "HELMERTCURVE": lambda t: np.where(t <= 0.5, 2 * t**2, 1 - 2 * (1 - t) ** 2),
    "VIENNESEBEND": lambda t: 35 * t**4 - 84 * t**5 + 70 * t**6 - 20 * t**7,
}


@pytest.mark.parametrize("law", list(BLENDS))
def test_written_cant_closed_form_and_ifcopenshell_where_constant(law):
    """Cant about the low rail (right rail 0 -> 0.12 m over 100 m, b = 1.5 m) on a line with
    a 1 % grade: D(u), the bank sin(phi) = (D_L - D_R)/b, the lift (D_L + D_R)/2 from the IFC
    formulas; the frames and positions of ifcopenshell's IfcSegmentedReferenceCurve where the
    cant is constant (ifcopenshell's transitions are faulty, ifcopenshell 0.9 cant faults)."""
    f = new_file()
    h = [("LINE", 0, 0, 300.0)]
    v = [("CONSTANTGRADIENT", 300.0, 5.0, 0.01, 0.01)]
    c = [("CONSTANTCANT", 100.0, 0, 0, 0, 0), (law, 100.0, 0, 0, 0, 0.12),
         ("CONSTANTCANT", 100.0, 0, 0, 0.12, 0.12)]
    align = write_alignment(f, h, v, c, heading=-0.4)
    a = read_ifc(f)
    u = np.linspace(0, 300, 301)
    xi = np.clip((u - 100) / 100, 0, 1)
    dr = 0.12 * BLENDS[law](xi)
    assert_allclose(a.cant(u), np.c_[np.zeros_like(u), dr], atol=1e-14)
    theta = math.atan(0.01)
    assert_allclose(a.euler(u)[:, 2], np.arcsin(-dr / 1.5), atol=1e-13)
    assert_allclose(a.frame(u)[:, 2, 1], math.cos(theta) * (-dr / 1.5), atol=1e-13)
    assert_allclose(a.position(u)[:, 2], 5.0 + 0.01 * u + dr / 2, atol=1e-12)
    const = (u < 100) | (u > 200)
    m = ifc_eval(ifc_al.get_curve(align), u[const])
    assert_allclose(a.position(u[const]), m[:, :3, 3], atol=TOL_POS_IFCOS)
    assert_allclose(a.frame(u[const]), m[:, :3, :3], atol=TOL_DIR_IFCOS)


def test_units_millimetres_and_degrees():
    """The same design in millimetres and degrees reads to the same alignment."""
    design = dict(horizontal=[("LINE", 0, 0, 50.0), ("CLOTHOID", 0, -400, 80.0),
                              ("CIRCULARARC", -400, -400, 60.0)],
                  vertical=[("CONSTANTGRADIENT", 190.0, 3.0, 0.004, 0.004)],
                  cant=[("CONSTANTCANT", 50.0, 0, 0.0, 0, 0.0),
                        ("LINEARTRANSITION", 80.0, 0, 0.1, 0, 0.0),
                        ("CONSTANTCANT", 60.0, 0.1, 0.1, 0, 0.0)],
                  start=(10.0, 20.0), heading=1.1)
    f = new_file()
    write_alignment(f, **design)
    a = read_ifc(f)
    g = new_file("mm", "deg")
    write_alignment(g, **design, scale=1000.0, angle=180 / math.pi)
    b = read_ifc(g)
    assert ifc_records(g)[0].meta["length_scale"] == pytest.approx(1e-3)
    u = np.linspace(0, 190, 39)
    assert_allclose(b.position(u), a.position(u), atol=1e-9)
    assert_allclose(b.frame(u), a.frame(u), atol=1e-12)
    assert b.rail_head_distance == pytest.approx(1.5)


def test_ifc_errors_name_the_entity(tmp_path):
    f = new_file()
    write_alignment(f, [("LINE", 0, 0, 100.0)],
                    [("CONSTANTGRADIENT", 50.0, 0.0, 0.0, 0.0),
                     ("CONSTANTGRADIENT", 50.0, 0.0, 0.0, 0.0)])
    seg = [s for s in f.by_type("IfcAlignmentVerticalSegment") if s.HorizontalLength > 0][1]
    seg.PredefinedType = "CIRCULARARC"
    with pytest.raises(FormatError, match=rf"#{seg.id()}=IfcAlignmentVerticalSegment "
                                          r"\(CIRCULARARC\).*not supported"):
        read_ifc(f)
    seg.PredefinedType = "CONSTANTGRADIENT"
    seg.StartHeight = 0.5
    with pytest.raises(FormatError, match=rf"#{seg.id()}=.*StartHeight 0.5"):
        read_ifc(f)
    f = new_file()
    write_alignment(f, [("LINE", 0, 0, 100.0), ("LINE", 0, 0, 100.0)])
    seg = [s for s in f.by_type("IfcAlignmentHorizontalSegment") if s.SegmentLength > 0][1]
    seg.StartPoint = f.createIfcCartesianPoint((100.0, 0.01))
    with pytest.raises(FormatError, match=rf"#{seg.id()}=IfcAlignmentHorizontalSegment \(LINE\)"
                                          r".*1.000e-02 m"):
        read_ifc(f)
    assert read_ifc(f, check_tol=0.02).length == pytest.approx(200.0)
    with pytest.raises(FormatError, match="no IfcAlignment named 'B'"):
        read_ifc(f, name="B")
    bad = tmp_path / "x.ifc"
    bad.write_text("not an ifc file")
    with pytest.raises(FormatError, match="not a readable IFC file"):
        read_ifc(bad)


def test_viennese_bend_with_cant_coupling_is_refused():
    """A VIENNESEBEND with GravityCenterLineHeight over a cant change carries IFC's cant-coupled
    term (IFC 4.3 spiral entities), which the alignment does not model: the reader names the segment."""
    f = new_file()
    plan = [("LINE", 0, 0, 50.0), ("VIENNESEBEND", 0, 500, 100.0), ("CIRCULARARC", 500, 500, 50.0)]
    write_alignment(f, plan, cant=[("CONSTANTCANT", p[3], 0, 0, 0, 0) for p in plan])
    read_ifc(f)  # zero height: the pure seventh-order bend, accepted
    seg = [s for s in f.by_type("IfcAlignmentHorizontalSegment")
           if s.PredefinedType == "VIENNESEBEND"][0]
    seg.GravityCenterLineHeight = 1.8
    read_ifc(f)  # no cant change over the bend: the coupled term vanishes
    cs = [s for s in f.by_type("IfcAlignmentCantSegment") if s.HorizontalLength > 0]
    cs[1].PredefinedType = "VIENNESEBEND"
    cs[1].EndCantRight = 0.1
    cs[2].StartCantRight = cs[2].EndCantRight = 0.1
    with pytest.raises(FormatError, match=rf"#{seg.id()}=IfcAlignmentHorizontalSegment "
                                          r"\(VIENNESEBEND\).*cant-coupled"):
        read_ifc(f)


def test_start_station_from_stationing_referent():
    """The start station comes from the first IfcReferent with Pset_Stationing (ifcopenshell's
    add_stationing_referent); stations u stay distances from the start."""
    f = new_file()
    align = write_alignment(f, [("LINE", 0, 0, 100.0)])
    assert ifc_records(f)[0].start_station == 0.0
    ifc_al.add_stationing_referent(f, "P0", align, 0.0, 1234.5)
    rec = ifc_records(f)[0]
    assert rec.start_station == pytest.approx(1234.5, abs=1e-12)
    assert read_ifc(f).length == pytest.approx(100.0, abs=1e-12)
