"""Tests of track.io: LandXML 1.2 reader and design tables.

References: LandXML 1.2 schema (element and attribute names), degree of curve (AREMA chord and
AASHTO arc definitions), IFC 4.3 spiral entities (transition laws); tests/data/README.md (the geoviite samples: 79 elements, 23 Line, 19 Curve,
29 clothoid and 8 biquadraticParabola spirals, 71 CantStations, grads, azimuths clockwise from
north, "northing easting").
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.special import fresnel

from track import alignment as al
from track.errors import FormatError
from track.io import (
    build_segment,
    design_table_from_rows,
    element_misfits,
    landxml_records,
    read_design_table,
    read_landxml,
)

DATA = Path(__file__).resolve().parents[1] / "data"
BIG = DATA / "testfile_clothoid_and_parabola.xml"
SIMPLE = DATA / "testfile_simple.xml"
GON = math.pi / 200.0


@pytest.fixture(autouse=True)
def _quiet_continuity():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", al.ContinuityWarning)
        yield


@pytest.fixture(scope="module")
def big():
    return landxml_records(BIG)[0]


def _xml_elements(path):
    """The <CoordGeom> children straight from the XML (independent of the reader)."""
    root = ET.parse(path).getroot()
    cg = next(e for e in root.iter() if e.tag.endswith("CoordGeom"))
    return [e for e in cg]


def _ne(el, tag):
    sub = next(c for c in el if c.tag.endswith(tag))
    n, e = (float(v) for v in sub.text.split()[:2])
    return np.array([e, n])


def _azimuth_to_heading(gon):
    return math.pi / 2 - gon * GON


def _wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


# ------------------------------------------------------------------------------ LandXML
def test_landxml_sample_structure(big):
    """Element counts and total length as tests/data/README.md lists them."""
    kinds = [(r.kind, r.law) for r in big.horizontal]
    assert kinds.count(("line", "")) == 23
    assert kinds.count(("arc", "")) == 19
    assert kinds.count(("spiral", "clothoid")) == 29
    assert kinds.count(("spiral", "helmert")) == 8
    assert_allclose(big.length, 18901.845, atol=1e-6)
    a = read_landxml(BIG)
    assert_allclose(a.length, 18901.845, atol=1e-6)


def _single(rec):
    """A one-element alignment started at the file's own Start point and direction."""
    return al.Alignment([build_segment(rec)], start=(*rec.start, 0.0), heading=rec.heading)


@pytest.mark.parametrize("tag, spi", [("Line", None), ("Curve", None), ("Spiral", "clothoid")])
def test_landxml_elements_reproduce_their_end_points(big, tag, spi):
    """Each Line, Curve and clothoid, integrated from its own <Start> and direction, ends at
    its <End> within 1 mm and at dirEnd within 1e-6 rad (arcs: the direction of
    Center->End, which the mm-rounded coordinates fix only to ~1.5e-6 rad for R >= 799 m)."""
    els = _xml_elements(BIG)
    n = 0
    worst_p, worst_h = 0.0, 0.0
    for el, rec in zip(els, big.horizontal):
        if not el.tag.endswith(tag) or (spi and el.get("spiType") != spi):
            continue
        n += 1
        a = _single(rec)
        end = a.position(a.length)[:2]
        worst_p = max(worst_p, float(np.hypot(*(end - _ne(el, "End")))))
        psi_end = a.euler(a.length)[0]
        if tag == "Line":
            ref = _azimuth_to_heading(float(el.get("dir")))
            assert_allclose(_wrap(a.euler(0.0)[0] - ref), 0.0, atol=1e-12)
        elif tag == "Spiral":
            ref = _azimuth_to_heading(float(el.get("dirEnd")))
            start_ref = _azimuth_to_heading(float(el.get("dirStart")))
            assert_allclose(_wrap(a.euler(0.0)[0] - start_ref), 0.0, atol=1e-12)
        else:
            radial = _ne(el, "End") - _ne(el, "Center")
            sign = 1.0 if el.get("rot") == "ccw" else -1.0
            ref = math.atan2(radial[1], radial[0]) + sign * math.pi / 2
        worst_h = max(worst_h, abs(float(_wrap(psi_end - ref))))
    assert n == {"Line": 23, "Curve": 19, "Spiral": 29}[tag]
    assert worst_p < 1e-3
    assert worst_h < (2e-6 if tag == "Curve" else 1e-6)


def test_landxml_spiral_pi_is_the_tangent_intersection(big):
    """A clothoid's <PI> is where its start and end tangents meet: checks the spiral geometry on
    a point the reader never uses. The intersection of two tangents a small angle delta apart
    moves by about (position error)/delta, so the bound is 1 mm / delta (mm-rounded data)."""
    els = _xml_elements(BIG)
    ratio = []
    for el, rec in zip(els, big.horizontal):
        if not (el.tag.endswith("Spiral") and el.get("spiType") == "clothoid"):
            continue
        a = _single(rec)
        p0, p1 = a.position(0.0)[:2], a.position(a.length)[:2]
        t0, t1 = a.frame(0.0)[:2, 0], a.frame(a.length)[:2, 0]
        lam = np.linalg.solve(np.c_[t0, -t1], p1 - p0)
        delta = abs(a.euler(a.length)[0] - a.euler(0.0)[0])
        miss = float(np.hypot(*(p0 + lam[0] * t0 - _ne(el, "PI"))))
        ratio.append(miss * delta / 1e-3)
    assert len(ratio) == 29
    assert max(ratio) < 1.0


def test_landxml_chain_follows_the_file_up_to_the_biquadratic_spirals(big):
    """The chained alignment passes every element's <Start> within 1 cm until the first
    biquadraticParabola spiral (Q141), the mm rounding of 62 elements adding up."""
    a = read_landxml(BIG)
    u0 = np.concatenate([[0.0], np.cumsum([r.length for r in big.horizontal])[:-1]])
    first_bq = next(i for i, r in enumerate(big.horizontal) if r.law == "helmert")
    starts = np.array([r.start for r in big.horizontal])
    gap = np.hypot(*(a.position(u0)[:, :2] - starts).T)
    assert gap[: first_bq + 1].max() < 1e-2
    assert_allclose(a.position(0.0), [2501278.511, 6664178.112, 0.0], atol=1e-9)


def test_landxml_alignment_stays_on_the_stated_end_points(big):
    """The read alignment passes every element's stated <End> (computed here from the XML
    text, independently of the reader) within the file's accumulated mm rounding, to the
    last element (3.47 m before the elements were checked against their own ends); the
    biquadratic spirals whose formula the file does not state are warned with their miss."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        a = read_landxml(BIG)
    misfit = [str(w.message) for w in caught if w.category.__name__ == "MisfitWarning"]
    assert any("Q142" in m and "0.10" in m for m in misfit)
    assert all("helmert" in m for m in misfit)
    ends = np.array([_ne(el, "End") for el in _xml_elements(BIG)])
    lengths = [float(el.get("length")) for el in _xml_elements(BIG)]
    u_end = np.cumsum(lengths)
    assert_allclose(a.length, u_end[-1], rtol=1e-15)  # stations are the file's
    miss = np.hypot(*(a.position(u_end)[:, :2] - ends).T)
    assert miss.max() < 6e-3
    assert miss[-1] < 6e-3


def _schramm_quad(rec, s):
    """Independent quadrature of Schramm's biquadratic parabola (two quadratic halves)."""

    def f(t):
        return 2 * t * t if t <= 0.5 else 1 - 2 * (1 - t) ** 2

    def psi(x):
        return rec.heading + quad(
            lambda t: rec.k_start + (rec.k_end - rec.k_start) * f(t / rec.length), 0, x,
            points=[rec.length / 2] if x > rec.length / 2 else None, epsabs=1e-14)[0]

    x = quad(lambda t: math.cos(psi(t)), 0, s, epsabs=1e-10, limit=100)[0]
    y = quad(lambda t: math.sin(psi(t)), 0, s, epsabs=1e-10, limit=100)[0]
    return np.array(rec.start) + [x, y], psi(s)


def test_biquadratic_deviation_is_reported(big):
    """The file's biquadraticParabola spirals are read as Schramm's curve. Our curve equals an
    independent quadrature of Schramm's law (1e-6 m); its heading change is L (k_s + k_e)/2, so
    its miss of dirEnd equals the file's own heading deficit; the end-point misses are those
    stated in docs/track_io.md (largest 0.106 m, Q142)."""
    els = _xml_elements(BIG)
    misses = {}
    for el, rec in zip(els, big.horizontal):
        if rec.law != "helmert":
            continue
        a = _single(rec)
        p_ref, psi_ref = _schramm_quad(rec, rec.length)
        assert_allclose(a.position(a.length)[:2], p_ref, atol=1e-6)
        assert_allclose(a.euler(a.length)[0], psi_ref, atol=1e-12)
        d_file = (float(el.get("dirEnd")) - float(el.get("dirStart"))) * GON  # azimuth change
        deficit = abs(rec.length * (rec.k_start + rec.k_end) / 2) - abs(d_file)
        miss_h = abs(float(_wrap(a.euler(a.length)[0] - _azimuth_to_heading(
            float(el.get("dirEnd"))))))
        assert_allclose(miss_h, deficit, atol=1e-8)
        misses[el.get("name")] = float(np.hypot(*(a.position(a.length)[:2] - _ne(el, "End"))))
    assert len(misses) == 8
    # element_misfits reports the same numbers
    rep = {m["source"].split("name=")[1].split("'")[1]: m for m in element_misfits(big)
           if m["law"] == "helmert"}
    for key, miss in misses.items():
        assert_allclose(rep[key]["end_miss"], miss, atol=1e-12)
    others = [m for m in element_misfits(big) if m["law"] != "helmert"]
    assert len(others) == 71 and max(m["end_miss"] for m in others) < 1e-3
    # the docstring states: end-point misses 0.5 mm ... 0.106 m, largest for Q142
    assert max(misses, key=misses.get) == "Q142"
    assert 0.10 < misses["Q142"] < 0.11
    assert 4e-4 < min(misses.values()) < 6e-4


def test_landxml_cant_is_read(big):
    """Rail elevations at every CantStation equal appliedCant on the outer rail (cw: left) with
    the inner rail at the profile (rotationPoint insideRail); linear ramps are linear and the
    biquadratic ones follow 2 xi^2 (value 1/8 at a quarter)."""
    a = read_landxml(BIG)
    root = ET.parse(BIG).getroot()
    cant = next(e for e in root.iter() if e.tag.endswith("Cant"))
    st = [(float(c.get("station")), float(c.get("appliedCant")), c.get("curvature"),
           c.get("transitionType")) for c in cant]
    assert len(st) == 71
    u = np.array([s[0] for s in st])
    d = a.cant(u)
    outer = np.where([s[2] == "cw" for s in st], d[:, 0], d[:, 1])
    inner = np.where([s[2] == "cw" for s in st], d[:, 1], d[:, 0])
    assert_allclose(outer, [s[1] for s in st], atol=1e-12)
    assert_allclose(inner, 0.0, atol=1e-12)
    assert a.rail_head_distance == pytest.approx(1.524 + 0.065)
    for (u0, h0, side0, tt), (u1, h1, side1, _) in zip(st[:-1], st[1:]):
        if h0 == h1:
            continue
        col = 0 if (side0 if h0 else side1) == "cw" else 1
        xi = 0.25
        f = 2 * xi * xi if tt == "biquadraticParabola" else xi
        got = a.cant(u0 + xi * (u1 - u0))[col]
        assert_allclose(got, h0 + (h1 - h0) * f, atol=1e-12)
    # before the first station there is no cant
    assert_allclose(a.cant(np.array([0.0, 500.0])), 0.0, atol=0)


def test_landxml_simple_names_profile_and_cant():
    """Padded names are stripped; the profile is the grade line from the PVIs with the
    symmetric parabola of the stated length (height at the PVI: z_pvi + (g2 - g1) L / 8)."""
    a = read_landxml(SIMPLE, name="T1")
    assert_allclose(a.length, 617.216021 + 17.269938 + 30.346722, atol=1e-9)
    assert_allclose(a.position(0.0), [25496706.966606, 6673718.296540, 3.48], atol=1e-9)
    g1 = 0.0
    g2 = (21.937 - 3.48) / (2247.612517 - 169.514)
    L = 258.842157
    assert_allclose(a.height(169.514), 3.48 + (g2 - g1) * L / 8, atol=1e-9)
    assert_allclose(a.grade(169.514 - L / 2 - 1.0), g1, atol=1e-15)
    assert_allclose(a.grade(169.514 + L / 2 + 1.0), g2, atol=1e-12)
    u = np.linspace(169.514 - L / 2, 169.514 + L / 2, 7)
    x = u - (169.514 - L / 2)
    assert_allclose(a.height(u), 3.48 + g1 * x + (g2 - g1) * x**2 / (2 * L), atol=1e-9)
    assert_allclose(a.cant(np.linspace(0, a.length, 5)), 0.0, atol=0)
    with pytest.raises(FormatError, match="no <Alignment> named 'T2'"):
        read_landxml(SIMPLE, name="T2")


_HEAD = """<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
<Units><{system} linearUnit="{lin}" angularUnit="{ang}" directionUnit="{ang}"/></Units>
<Alignments><Alignment name="A" staStart="0" length="1">
<CoordGeom>
"""
_TAIL = "</CoordGeom>{extra}</Alignment></Alignments></LandXML>\n"


def _write(tmp_path, body, extra="", lin="meter", ang="grads", system="Metric"):
    p = tmp_path / "a.xml"
    p.write_text(_HEAD.format(lin=lin, ang=ang, system=system) + body + _TAIL.format(extra=extra))
    return p


def test_landxml_units_feet_and_degrees(tmp_path):
    """A line and a ccw arc in feet and decimal degrees: the arc's end equals the closed form
    x = R sin(s/R), y = R (1 - cos(s/R)) in the line's frame (closed form, buildingSMART IFC alignment tutorial)."""
    ft = 0.3048
    R, s = 1000.0, 300.0  # feet
    # heading: azimuth 90 deg (east); line 100 ft from (N, E) = (0, 0)
    xe, ye = 100 + R * math.sin(s / R), R * (1 - math.cos(s / R))
    body = f"""<Line dir="90" length="100"><Start>0 0</Start><End>0 100</End></Line>
<Curve rot="ccw" radius="{R}" length="{s}"><Start>0 100</Start><Center>{R} 100</Center>
<End>{ye} {xe}</End></Curve>
"""
    a = read_landxml(_write(tmp_path, body, lin="foot", ang="decimal degrees", system="Imperial"))
    assert_allclose(a.length, 400 * ft, rtol=1e-14)
    assert_allclose(a.position(a.length)[:2], [xe * ft, ye * ft], atol=1e-9)
    assert_allclose(a.curvature(a.length - 1.0), 1 / (R * ft), rtol=1e-12)


@pytest.mark.parametrize(
    "body, match",
    [
        ('<Spiral length="10" radiusStart="INF" radiusEnd="100" rot="cw" spiType="radioid" '
         'dirStart="0"><Start>0 0</Start><End>10 0</End></Spiral>', r"<Spiral> #0.*radioid"),
        ('<Curve rot="cw" length="10"><Start>0 0</Start><Center>0 100</Center><End>1 1</End>'
         '</Curve>', r"<Curve> #0.*radius"),
        ('<Curve rot="left" radius="100" length="10"><Start>0 0</Start><Center>0 100</Center>'
         '<End>1 1</End></Curve>', r"<Curve> #0.*rot"),
        ('<Line length="10"><Start>0 0</Start><End>10 0</End></Line>'
         '<Line length="10"><Start>10.5 0</Start><End>20 0</End></Line>',
         r"<Line> #1.*0\.5 m from the previous"),
        ('<Line length="10"><Start>0 x</Start><End>10 0</End></Line>', r"<Line> #0.*Start"),
        ('<Line length="10"><Start>0 0</Start></Line>', r"<Line> #0.*missing <End>"),
        ('<IrregularLine><Start>0 0</Start><End>1 1</End></IrregularLine>',
         r"unsupported <CoordGeom> element <IrregularLine>"),
    ],
)
def test_landxml_malformed_elements_are_named(tmp_path, body, match):
    with pytest.raises(FormatError, match=match):
        read_landxml(_write(tmp_path, body))


def test_landxml_malformed_cant_and_profile(tmp_path):
    line = '<Line length="100"><Start>0 0</Start><End>100 0</End></Line>'
    cant = ('<Cant gauge="1.435" rotationPoint="insideRail"><CantStation station="50" '
            'appliedCant="0.1" curvature="cw"/><CantStation station="40" appliedCant="0" '
            'curvature="cw"/></Cant>')
    with pytest.raises(FormatError, match=r"<CantStation> #1 station='40'.*does not increase"):
        read_landxml(_write(tmp_path, line, extra=cant))
    cant = ('<Cant gauge="1.435" rotationPoint="middle"><CantStation station="50" '
            'appliedCant="0" curvature="cw"/></Cant>')
    with pytest.raises(FormatError, match="rotationPoint 'middle'"):
        read_landxml(_write(tmp_path, line, extra=cant))
    prof = ('<Profile><ProfAlign name="P"><PVI>0 1</PVI><ParaCurve length="80">50 2</ParaCurve>'
            '<ParaCurve length="80">90 1</ParaCurve><PVI>100 1</PVI></ProfAlign></Profile>')
    with pytest.raises(FormatError, match=r"<ParaCurve> #2.*before the previous element ends"):
        read_landxml(_write(tmp_path, line, extra=prof))
    with pytest.raises(FormatError, match="not well-formed"):
        p = tmp_path / "b.xml"
        p.write_text("<LandXML><Alignments>")
        read_landxml(p)
    with pytest.raises(FormatError, match="unknown angle unit"):
        read_landxml(_write(tmp_path, line, ang="mils"))


# -------------------------------------------------------------------------- design tables
DOC = Path(__file__).resolve().parents[2] / "docs" / "track_io.md"


def _doc_block(marker: str) -> str:
    """The fenced code block that follows ``marker`` in ``docs/track_io.md``."""
    text = DOC.read_text(encoding="utf-8")
    rest = text[text.index(marker) + len(marker):]
    body = rest.split("```", 2)[1]
    return body.split("\n", 1)[1]


# the examples of the format documentation, so that the documentation itself is what is tested
DEMO_CSV = _doc_block("Example (CSV, default units: m, mm of superelevation, permille of grade):")
DEMO_TOML = _doc_block("The same in TOML:")


def _table(tmp_path, text, suffix=".csv", **kw):
    p = tmp_path / f"t{suffix}"
    p.write_text(text)
    return read_design_table(p, **kw)


def test_design_table_docstring_example_csv_equals_toml(tmp_path):
    """The module docstring's CSV and TOML examples give the same alignment, and the spiral end
    equals the Fresnel closed form (A^2 = R L, Fresnel closed form)."""
    a = _table(tmp_path, DEMO_CSV)
    b = _table(tmp_path, DEMO_TOML, ".toml")
    u = np.linspace(0, 700, 141)
    assert_allclose(a.position(u), b.position(u), atol=0)
    assert_allclose(a.cant(u), b.cant(u), atol=0)
    R, L = 600.0, 90.0
    A = math.sqrt(R * L)
    S, C = fresnel(L / (A * math.sqrt(math.pi)))
    assert_allclose(a.position(190.0)[:2], [100 + A * math.sqrt(math.pi) * C,
                                             A * math.sqrt(math.pi) * S], atol=1e-9)
    # cant: left-hand curve, outer rail right, centre pivot +-h/2, linear over the clothoid
    assert_allclose(a.cant(145.0), [-0.0275, 0.0275], atol=1e-12)
    assert_allclose(a.cant(300.0), [-0.055, 0.055], atol=1e-12)
    # vertical curve 400..500 m from 0 to 5 permille: g = 0.005 (u - 400) / 100
    assert_allclose(a.grade(np.array([399.0, 401.0, 450.0, 500.0, 600.0])),
                    [0.0, 5e-5, 0.0025, 0.005, 0.005], atol=1e-15)


def test_design_table_docstring_example_does_not_tear_the_rails(tmp_path):
    """The demo's grade change under cant is a vertical curve: no RailGapWarning, both rails
    C0 everywhere and meshable. The same table with a grade kink at 400 m (cant 110 mm there)
    tears each rail by b |sin phi| |sin(dtheta/2)| = 0.275 mm, warned with station and gap."""
    from track.rails import RailPair

    with warnings.catch_warnings():
        warnings.simplefilter("error", al.RailGapWarning)
        a = _table(tmp_path, DEMO_CSV)
    assert all(j.c0 for j in a.joint_continuity())
    for rail in RailPair(a):
        assert np.all(rail.joint_continuity() >= 0)
        rail.to_ancf(50.0)
    kink = DEMO_CSV.replace("400,inf,0,5,clothoid,90,100", "400,inf,0,5,clothoid,90,0")
    gap = 1.5 * (0.11 / 1.5) * abs(math.sin(0.5 * math.atan(0.005)))
    assert f"{gap * 1e3:.3f}" == "0.275"
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        with pytest.warns(al.RailGapWarning, match=rf"station 400\.0.*gap of {gap:.6g} m"):
            b = _table(tmp_path, kink)
    assert_allclose(b.joint_continuity(400.0).jumps["rail_left"], gap, rtol=1e-9)


def test_design_table_composite_reference(tmp_path):
    """closed form (Fresnel + arc): line 100, clothoid 100 (inf -> R 500), arc; at s = 300 the point
    is (297.7434413, 23.1647912) with heading 0.3."""
    rows = [dict(station=0, radius="inf"),
            dict(station=100, radius=500, transition="spiral", transition_length=100),
            dict(station=400)]
    a = design_table_from_rows(rows)
    assert_allclose(a.position(300.0)[:2], [297.7434413, 23.1647912], atol=1e-7)
    assert_allclose(a.euler(300.0)[0], 0.3, atol=1e-12)


@pytest.mark.parametrize("definition, radius_m", [("deg_chord", 1746.398), ("deg_arc", 1746.375)])
def test_design_table_degree_of_curve(definition, radius_m):
    """AREMA chord / AASHTO arc definitions: D = 1 deg is R = 5729.651 ft (chord) / 5729.578 ft (arc)."""
    rows = [{"station[ft]": "0+00", f"degree[{definition}]": 0},
            {"station[ft]": "10+00", f"degree[{definition}]": -1, "transition": "clothoid",
             "transition_length[ft]": 300, "superelevation[in]": 4},
            {"station[ft]": "30+00"}]
    a = design_table_from_rows(rows, pivot="inner")
    assert_allclose(a.length, 3000 * 0.3048, rtol=1e-14)
    assert_allclose(a.curvature(2500 * 0.3048), -1 / radius_m, rtol=3e-6)
    # right-hand curve: the left rail is outer; inner pivot keeps the right rail at 0
    assert_allclose(a.cant(2500 * 0.3048), [4 * 0.0254, 0.0], atol=1e-12)


@pytest.mark.parametrize("law, f_quarter", [("bloss", 3 / 16 - 2 / 64),
                                             ("cosine", (1 - math.cos(math.pi / 4)) / 2),
                                             ("helmert", 2 / 16),
                                             ("sine", 0.25 - 1 / (2 * math.pi))])
def test_design_table_transition_laws(law, f_quarter):
    """Curvature and cant follow the blend of IFC 4.3 spiral entities at a quarter of the transition."""
    rows = [dict(station=0, curvature=0.0),
            dict(station=50, curvature=0.002, superelevation=120, transition=law,
                 transition_length=100),
            dict(station=200)]
    a = design_table_from_rows(rows, units={"curvature": "1/m", "superelevation": "mm"})
    assert_allclose(a.curvature(75.0), 0.002 * f_quarter, rtol=1e-12)
    assert_allclose(a.cant(75.0), [-0.06 * f_quarter, 0.06 * f_quarter], atol=1e-14)


@pytest.mark.parametrize("radius", [800.0, -800.0])
@pytest.mark.parametrize("h_mm", [20.0, -20.0])
def test_design_table_adverse_superelevation_keeps_its_sign(radius, h_mm):
    """io docstring: c = D_left - D_right = -h in a left-hand curve, +h in a right-hand one,
    negative h = adverse cant (the outer rail lowered). Closed form: centre pivot, D = +-c/2."""
    rows = [dict(station=0, radius="inf", superelevation=0),
            dict(station=100, radius=radius, superelevation=h_mm, transition="clothoid",
                 transition_length=60),
            dict(station=300)]
    a = design_table_from_rows(rows)
    c = -math.copysign(1.0, radius) * h_mm / 1000.0
    assert_allclose(a.cant(200.0), [c / 2, -c / 2], atol=1e-15)
    # the same cant on the straight row before the curve takes the sense of the next curve
    rows2 = [dict(station=0, radius="inf", superelevation=h_mm),
             dict(station=100, radius=radius, transition="clothoid", transition_length=60),
             dict(station=300)]
    assert_allclose(design_table_from_rows(rows2).cant(50.0), [c / 2, -c / 2], atol=1e-15)


def test_missing_files_are_format_errors(tmp_path):
    """Every reader wraps a missing file in FormatError naming the path."""
    missing = tmp_path / "missing.xml"
    with pytest.raises(FormatError, match="missing.xml"):
        read_landxml(missing)
    with pytest.raises(FormatError, match="missing.xml"):
        landxml_records(missing)
    with pytest.raises(FormatError, match="missing.csv"):
        read_design_table(tmp_path / "missing.csv")


def test_design_table_vertical_curve(tmp_path):
    """Grade 0 -> +10 permille over a 100 m parabola from station 200:
    z = g1 x + (g2 - g1) x^2 / (2 L) (z = g1 x + (g2 - g1) x^2 / (2 L))."""
    text = ("# start = 10, 20, 5\n"
            "station,curvature[1/km],grade[%],vertical_curve_length\n"
            "0,0,0,0\n200,0,1.0,100\n500,,,\n")
    a = _table(tmp_path, text)
    x = np.linspace(0, 100, 11)
    assert_allclose(a.height(200 + x), 5 + 0.01 * x**2 / 200, atol=1e-12)
    assert_allclose(a.height(500.0), 5 + 0.5 + 0.01 * 200, atol=1e-12)
    assert_allclose(a.position(0.0), [10, 20, 5], atol=0)


@pytest.mark.parametrize(
    "text, match",
    [
        ("station,radius\n0,inf\n100,500\n90,\n", r"row 3 \(line 4\), column 'station'.*does not"),
        ("station,radius,transition,transition_length\n0,inf,,0\n100,500,spline,50\n300,,,\n",
         r"row 2 \(line 3\), column 'transition'.*unknown transition law 'spline'"),
        ("station,radius[furlong]\n0,inf\n100,\n", r"column 'radius'.*unknown length unit"),
        ("station,grade[deg]\n0,1\n100,\n", r"column 'grade'.*unknown grade unit"),
        ("station,radius\n0,0\n100,\n", r"row 1 \(line 2\), column 'radius': 0 is not"),
        ("station,radius,curvature\n0,inf,0\n100,,\n", "give one of the columns"),
        ("station,radius,transition_length\n0,inf,0\n100,500,200\n200,,\n",
         r"row 2 \(line 3\), column 'transition_length'.*runs past"),
        ("station,radius,superelevation\n0,inf,0\n100,500,100\n200,,\n",
         r"row 2 \(line 3\), column 'superelevation'.*transition_length 0"),
        ("station,radius,superelevation\n0,inf,50\n100,inf,50\n", "no curve in the table"),
        ("station,radius\n0,inf\n1+2+3,\n", r"row 2 \(line 3\), column 'station'"),
        ("station,radius\n0,inf\n100,500\n", "the last row only marks the end"),
        ("station,speed\n0,1\n100,1\n", "unknown column 'speed'"),
        ("station,radius\n0,abc\n100,\n", r"column 'radius': 'abc' is not a number"),
        ("station,radius\n0,nan\n100,\n", r"column 'radius': NaN"),
        ("station,radius\n0,inf\n", "at least two rows"),
    ],
)
def test_design_table_malformed(tmp_path, text, match):
    with pytest.raises(FormatError, match=match):
        _table(tmp_path, text)


def test_design_table_toml_errors(tmp_path):
    with pytest.raises(FormatError, match="unknown top-level keys"):
        _table(tmp_path, "[alignment]\n[rows]\n", ".toml")
    with pytest.raises(FormatError, match=r"\[\[row\]\] 2, column 'station'"):
        _table(tmp_path, "[[row]]\nstation = 0\n[[row]]\nradius = 5\n", ".toml")
    with pytest.raises(FormatError, match="not valid TOML"):
        _table(tmp_path, "[[row]\n", ".toml")
    with pytest.raises(FormatError, match="unknown setting 'colour'"):
        _table(tmp_path, "[alignment]\ncolour = 1\n", ".toml")


def test_design_table_from_dict_equals_toml(tmp_path):
    import tomllib

    b = _table(tmp_path, DEMO_TOML, ".toml")
    c = read_design_table(tomllib.loads(DEMO_TOML))
    u = np.linspace(0, 700, 71)
    assert_allclose(c.position(u), b.position(u), atol=0)
    with pytest.raises(FormatError, match="unknown top-level keys"):
        read_design_table({"rows": []})


def test_landxml_direction_conventions_agree(tmp_path):
    """The same line written with an azimuth (clockwise from north) and with a mathematical
    direction (counter-clockwise from east) reads to the same heading, atan2(dN, dE)."""
    az = _write(tmp_path, '<Line dir="50" length="141.42135623730951"><Start>0 0</Start>'
                          '<End>100 100</End></Line>')
    a = read_landxml(az)
    p = tmp_path / "m.xml"
    p.write_text(az.read_text())
    b = read_landxml(p, direction="math")  # dir 50 gon ccw from east is also north-east
    assert_allclose(a.euler(0.0)[0], math.pi / 4, atol=1e-15)
    assert_allclose(b.euler(0.0)[0], math.pi / 4, atol=1e-15)
    c = read_landxml(_write(tmp_path, '<Line dir="0" length="100"><Start>0 0</Start>'
                                      '<End>100 0</End></Line>'))
    assert_allclose(c.euler(0.0)[0], math.pi / 2, atol=1e-15)  # azimuth 0 = north = +y
    assert_allclose(c.position(100.0)[:2], [0.0, 100.0], atol=1e-12)


def test_landxml_unsymmetric_parabola_and_several_alignments(tmp_path):
    """UnsymParaCurve (lengthIn L1, lengthOut L2, grades g1, g2): the offset below the PVI is
    L1 L2 (g2 - g1) / (2 (L1 + L2)) (textbook unsymmetrical vertical curve), and the ends are
    on the grade lines. A file with two alignments gives a list."""
    line = '<Line length="300"><Start>0 0</Start><End>300 0</End></Line>'
    prof = ('<Profile><ProfAlign name="P"><PVI>0 10</PVI>'
            '<UnsymParaCurve lengthIn="40" lengthOut="60">100 11</UnsymParaCurve>'
            '<PVI>200 10.5</PVI></ProfAlign></Profile>')
    text = (_HEAD.format(lin="meter", ang="grads", system="Metric") + line
            + _TAIL.format(extra=prof))
    text = text.replace("</Alignments>", '<Alignment name="B"><CoordGeom>' + line
                        + "</CoordGeom></Alignment></Alignments>")
    p = tmp_path / "two.xml"
    p.write_text(text)
    both = read_landxml(p)
    assert isinstance(both, list) and len(both) == 2
    a = read_landxml(p, name="A")
    g1, g2, L1, L2 = 0.01, -0.005, 40.0, 60.0
    assert_allclose(a.height(100.0), 11 + L1 * L2 * (g2 - g1) / (2 * (L1 + L2)), atol=1e-12)
    assert_allclose(a.height(np.array([60.0, 160.0, 250.0])),
                    [11 - 40 * g1, 11 + 60 * g2, 11 + 150 * g2], atol=1e-12)
    assert_allclose(a.grade(np.array([30.0, 100.0, 180.0])),
                    [g1, (g1 * L1 + g2 * L2) / (L1 + L2), g2], atol=1e-15)


_RADII = st.one_of(st.just(math.inf), st.floats(300.0, 5000.0), st.floats(-5000.0, -300.0))
_LAWS = st.sampled_from(["clothoid", "bloss", "cosine", "sine", "helmert", "viennese"])


@st.composite
def _design_tables(draw):
    """Well-formed design tables: increasing stations, radii (inf or |R| >= 300 m), a
    transition into every row, superelevation only on curves, grades (no vertical curves)."""
    n = draw(st.integers(2, 6))
    station = draw(st.floats(-1000.0, 1000.0))
    steps = [draw(st.floats(50.0, 500.0)) for _ in range(n - 1)]
    rows = [dict(station=station, radius="inf", superelevation=0.0, grade=0.0)]
    for i in range(1, n - 1):
        r = draw(_RADII)
        station += steps[i - 1]
        rows.append(dict(station=station, radius="inf" if math.isinf(r) else r,
                         superelevation=0.0 if math.isinf(r) else draw(st.floats(0.0, 150.0)),
                         grade=draw(st.floats(-20.0, 20.0)), transition=draw(_LAWS),
                         transition_length=draw(st.floats(10.0, 0.8 * steps[i]))))
    rows.append(dict(station=station + steps[-1]))
    return rows


@settings(max_examples=150, deadline=None)
@given(_design_tables())
def test_design_table_rows_follow_the_table(rows):
    """Every generated table is read (no example stops before the assertions), and the
    alignment follows the table: its length is the station range; on each held stretch the
    curvature is 1/R and the rail elevations are -+h/2 (centre pivot, c = -sign(k) h); halfway
    through each transition the curvature is the mean of its ends (every symmetric blend has
    f(1/2) = 1/2); the end heading is the closed-form sum of k L over the stretches and
    (k_a + k_b) T / 2 over the transitions."""
    a = design_table_from_rows(rows)
    s0 = rows[0]["station"]
    assert_allclose(a.length, rows[-1]["station"] - s0, rtol=1e-12)
    k = [0.0 if r.get("radius", "inf") == "inf" else 1.0 / r["radius"] for r in rows[:-1]]
    heading = 0.0
    for i, r in enumerate(rows[:-1]):
        a_u = r["station"] - s0
        b_u = rows[i + 1]["station"] - s0
        T = r.get("transition_length", 0.0)
        if T > 0:
            assert_allclose(a.curvature(a_u + T / 2), (k[i - 1] + k[i]) / 2, rtol=1e-9,
                            atol=1e-15)
            heading += (k[i - 1] + k[i]) * T / 2
        mid = a_u + T + (b_u - a_u - T) / 2
        assert_allclose(a.curvature(mid), k[i], rtol=1e-12, atol=1e-15)
        c = -math.copysign(1.0, k[i]) * r["superelevation"] / 1000.0 if k[i] else 0.0
        assert_allclose(a.cant(mid), [c / 2, -c / 2], atol=1e-12)
        heading += k[i] * (b_u - a_u - T)
    assert_allclose(a.euler(a.length)[0], heading, rtol=1e-9, atol=1e-12)


def test_landxml_symmetric_parabola_and_profile_extension(tmp_path):
    """ParaCurve L = 100 at a PVI between grades +1 % and -1 %: z(PVI) = z_pvi + (g2 - g1) L/8,
    ends on the grade lines; a profile starting at station 20 extends its first grade back to
    the alignment start, and one ending before the alignment end extends its last grade."""
    line = '<Line length="400"><Start>0 0</Start><End>400 0</End></Line>'
    prof = ('<Profile><ProfAlign name="P"><PVI>20 10.3</PVI>'
            '<ParaCurve length="100">150 11.6</ParaCurve><PVI>300 10.1</PVI></ProfAlign>'
            '</Profile>')
    a = read_landxml(_write(tmp_path, line, extra=prof))
    g1, g2 = 0.01, -0.01
    assert_allclose(a.height(150.0), 11.6 + (g2 - g1) * 100 / 8, atol=1e-12)
    assert_allclose(a.height(np.array([0.0, 100.0, 200.0, 400.0])),
                    [10.3 - 20 * g1, 11.1, 11.1, 10.1 + 100 * g2], atol=1e-12)
    assert_allclose(a.position(0.0)[2], 10.1, atol=1e-12)
    x = np.linspace(0, 100, 11)
    assert_allclose(a.height(100 + x), 11.1 + g1 * x + (g2 - g1) * x**2 / 200, atol=1e-12)
