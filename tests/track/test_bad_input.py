"""Bad input to the public functions of track, organised by rule (not by function).

1. Sizes are checked before anything is allocated (LimitError naming value and limit).
2. Readers check what files state (each element against its own stated end, units, cut-short
   files, tolerances, required columns).
3. Types are checked at the public boundary: real numbers only (bool, None, complex, strings,
   numeric strings included, ragged lists refused), with the value in the message.
4. No non-finite numbers out of accepted input.

A new public function joins a rule by being listed once in that rule's table.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import track
from track import transitions, units
from track.alignment import Alignment, Arc, Cant, Grade, Line, Spiral, VerticalCurve
from track.errors import FormatError, LimitError, TrackError, plain
from track.io import design_table_from_rows, read, read_design_table, read_ifc, read_landxml

DATA = Path(__file__).resolve().parents[1] / "data"
IFC_CANT = DATA / "GENERATED__CantAlignment_LinearTransition_100.0_inf_300_1_Meter.ifc"
IFC_CLOTHOID = DATA / "GENERATED__HorizontalAlignment_Clothoid_100.0_inf_300_1_Meter.ifc"


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def _landxml(tmp_path, body, units_xml=None):
    if units_xml is None:
        units_xml = ('<Units><Metric linearUnit="meter" angularUnit="grads" '
                     'directionUnit="grads"/></Units>')
    text = ('<?xml version="1.0"?><LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2"'
            f' version="1.2">{units_xml}<Alignments><Alignment name="A"><CoordGeom>{body}'
            '</CoordGeom></Alignment></Alignments></LandXML>')
    p = tmp_path / "a.xml"
    p.write_text(text)
    return p


# azimuth 100 gon = east = +x: a 100 m line from (N, E) = (0, 0) to (0, 100)
LINE = '<Line dir="100" length="{L}"><Start>0 0</Start><End>0 {E}</End></Line>'
ROWS = [dict(station=0, radius="inf"), dict(station=100, radius=500, transition="clothoid",
                                            transition_length=50), dict(station=300)]


# ------------------------------------------------------------------ rule 1: sizes
SIZE_CASES = [
    ("Line(1e13)", lambda tmp: Alignment([Line(1e13)]), 1e13),
    ("Line(1e300)", lambda tmp: Alignment([Line(1e300)]), 1e300),
    ("Bloss 1e6 m to 1e3 1/m", lambda tmp: Alignment([Spiral(1e6, 0.0, 1e3, law="bloss")]),
     1e6),
    ("Spiral 1e300 x 1e300", lambda tmp: Alignment([Spiral(1e300, 0.0, 1e300, law="sine")]),
     1e300),
    ("design table station 1e13",
     lambda tmp: design_table_from_rows([dict(station=0, radius="inf"), dict(station=1e13)]),
     1e13),
    ("LandXML length 1e300",
     lambda tmp: read_landxml(_landxml(tmp, LINE.format(L="1e300", E="100"))), 1e300),
    ("IFC SegmentLength 1E300",
     lambda tmp: read_ifc(_mutated_ifc(tmp, IFC_CLOTHOID, "300., 100., $, .CLOTHOID.",
                                       "300., 1.E300, $, .CLOTHOID.")), 1e300),
]


def _mutated_ifc(tmp, path, old, new):
    text = path.read_bytes().decode("utf-8")
    assert old in text, old
    p = tmp / "m.ifc"
    p.write_bytes(text.replace(old, new).encode("utf-8"))
    return p


@pytest.mark.parametrize("name, call, value", SIZE_CASES, ids=[c[0] for c in SIZE_CASES])
def test_sizes_are_checked_before_allocation(tmp_path, name, call, value):
    """The error names the value and the limit (and how to raise it), before any table is
    built (these calls would ask numpy for 8 GiB to 1e300 bytes)."""
    with pytest.raises(LimitError) as info:
        call(tmp_path)
    msg = str(info.value)
    assert str(track._config.LIMITS.max_table) in msg and "set_limits" in msg
    assert repr(value) in msg, msg


def test_the_size_limit_is_adjustable():
    """A 2e8 m line needs 2e6 arc-length panels: refused at the default limit of 1e6, built
    (to the exact length) once the limit is raised, refused again after restoring it."""
    with pytest.raises(LimitError, match="2000000"):
        Alignment([Line(2e8)])
    old = track.set_limits(max_table=3_000_000)
    try:
        a = Alignment([Line(2e8)])
        np.testing.assert_allclose(a.position(2e8), [2e8, 0.0, 0.0], rtol=0, atol=0)
    finally:
        track.set_limits(**old)
    with pytest.raises(LimitError):
        Alignment([Line(2e8)])
    for bad in (0, -5, 1.5, True, "10"):
        with pytest.raises(TrackError, match="max_table"):
            track.set_limits(max_table=bad)
    with pytest.raises(TrackError, match="unknown limit"):
        track.set_limits(max_points=10)


# ------------------------------------------------------------------ rule 2: readers
def _truncated_before_cant(tmp):
    lines = IFC_CANT.read_bytes().split(b"\n")
    cut = next(i for i, ln in enumerate(lines) if b"IFCALIGNMENTCANT(" in ln)
    p = tmp / "cut.ifc"
    p.write_bytes(b"\n".join(lines[:cut]))
    return p


def _cant_entity_removed(tmp):
    lines = IFC_CANT.read_bytes().split(b"\n")
    p = tmp / "gone.ifc"
    p.write_bytes(b"\n".join(ln for ln in lines if b"IFCALIGNMENTCANT(" not in ln))
    return p


READER_CASES = [
    # (id, call, exception, pattern naming the element / value)
    ("line length 10 but Start->End 617 m",
     lambda tmp: read_landxml(_landxml(tmp, LINE.format(L="10", E="617"))),
     FormatError, r"<Line> #0.*misses its stated end by 607 m"),
    ("line direction off by 1 gon",
     lambda tmp: read_landxml(_landxml(tmp, LINE.format(L="100", E="100").replace(
         'dir="100"', 'dir="101"'))),
     FormatError, r"<Line> #0.*misses its stated end by 1\.57"),
    ("clothoid of length 1e7 between points 100 m apart",
     lambda tmp: read_landxml(_landxml(tmp, '<Spiral length="1e7" radiusStart="INF" '
                                            'radiusEnd="300" rot="ccw" spiType="clothoid" '
                                            'dirStart="100"><Start>0 0</Start><End>5 100</End>'
                                            '</Spiral>')),
     TrackError, r"Spiral"),
    ("bloss spiral whose ends contradict its length",
     lambda tmp: read_landxml(_landxml(tmp, '<Spiral length="100" radiusStart="INF" '
                                            'radiusEnd="300" rot="ccw" spiType="bloss" '
                                            'dirStart="100"><Start>0 0</Start><End>0 150</End>'
                                            '</Spiral>')),
     FormatError, r"<Spiral> #0.*contradict"),
    ("no <Units>", lambda tmp: read_landxml(_landxml(tmp, LINE.format(L="100", E="100"), "")),
     FormatError, r"no <Units>"),
    ("<Units> without linearUnit",
     lambda tmp: read_landxml(_landxml(tmp, LINE.format(L="100", E="100"),
                                       '<Units><Metric angularUnit="grads"/></Units>')),
     FormatError, "linearUnit"),
    ("directionUnit removed from a grads file (read as the schema's radians)",
     lambda tmp: read_landxml(_landxml(tmp, LINE.format(L="100", E="100"),
                                       '<Units><Metric linearUnit="meter" angularUnit="grads"'
                                       '/></Units>')),
     FormatError, r"<Line> #0.*misses its stated end"),
    ("IFC cut short before its cant layout", lambda tmp: read_ifc(_truncated_before_cant(tmp)),
     FormatError, "truncated"),
    ("IFC cant layout entity deleted", lambda tmp: read_ifc(_cant_entity_removed(tmp)),
     FormatError, r"refers to #\d+, which the file does not define"),
    ("design table without curvature/radius/degree",
     lambda tmp: design_table_from_rows([dict(station=0, superelevation=0),
                                         dict(station=100)]),
     FormatError, "no curvature, radius or degree"),
    ("unknown file suffix", lambda tmp: read(tmp / "a.dxf"), FormatError, r"\.dxf"),
    ("unknown format", lambda tmp: read(tmp / "a.xml", format="shp"), FormatError, "'shp'"),
]


@pytest.mark.parametrize("name, call, exc, match", READER_CASES,
                         ids=[c[0] for c in READER_CASES])
def test_readers_check_what_files_state(tmp_path, name, call, exc, match):
    with pytest.raises(exc, match=match):
        call(tmp_path)


BAD_TOLERANCES = [math.nan, -1e-3, math.inf, "0.001", True, type(None)]


@pytest.mark.parametrize("tol", BAD_TOLERANCES, ids=repr)
@pytest.mark.parametrize("reader", ["landxml", "ifc"])
def test_check_tol_nan_negative_or_not_a_number_is_refused(tmp_path, reader, tol):
    """check_tol NaN or negative is refused, not taken as "no check"."""
    with pytest.raises(FormatError, match="check_tol"):
        if reader == "landxml":
            read_landxml(_landxml(tmp_path, LINE.format(L="100", E="100")), check_tol=tol)
        else:
            read_ifc(IFC_CLOTHOID, check_tol=tol)


def test_an_explicit_check_tol_is_used(tmp_path):
    """A 100 m line whose stated end is 1 cm off its length: refused with the file's
    precision (whole-metre coordinates are taken as exact to 1 mm), accepted with 2 cm."""
    p = _landxml(tmp_path, LINE.format(L="100.01", E="100"))
    with pytest.raises(FormatError, match="misses its stated end by 0.01"):
        read_landxml(p)
    a = read_landxml(p, check_tol=0.02)
    np.testing.assert_allclose(a.length, 100.01, rtol=1e-15)


# ------------------------------------------------------------------ rule 3: types
BAD_VALUES = [True, None, "5", "abc", 1 + 2j, [1.0, [2.0]], object()]
_A = Alignment([Line(10.0), Arc(10.0, 0.01)], cant=[Cant(20.0, 0.0, 0.05, 0.0, 0.0)],
               check_curvature=False)

# (name, callable of one value): every real-number parameter of the public API
NUMBER_PARAMETERS = [
    ("Line.length", lambda v: Line(v)),
    ("Arc.length", lambda v: Arc(v, 0.01)),
    ("Arc.curvature", lambda v: Arc(10.0, v)),
    ("Spiral.length", lambda v: Spiral(v, 0.0, 0.01)),
    ("Spiral.k_start", lambda v: Spiral(10.0, v, 0.01)),
    ("Spiral.k_end", lambda v: Spiral(10.0, 0.0, v)),
    ("Grade.length", lambda v: Grade(v, 0.0)),
    ("Grade.grade", lambda v: Grade(10.0, v)),
    ("VerticalCurve.grade_start", lambda v: VerticalCurve(10.0, v, 0.0)),
    ("Cant.left_end", lambda v: Cant(10.0, 0.0, v, 0.0, 0.0)),
    ("Cant.superelevation h_end", lambda v: Cant.superelevation(10.0, 0.0, v, "left")),
    ("Alignment heading", lambda v: Alignment([Line(10.0)], heading=v)),
    ("Alignment rail_head_distance", lambda v: Alignment([Line(10.0)], rail_head_distance=v)),
    ("Alignment start z", lambda v: Alignment([Line(10.0)], start=(0.0, 0.0, v))),
    ("Alignment check_curvature", lambda v: Alignment([Line(10.0)], check_curvature=v)),
    ("Alignment.position", lambda v: _A.position(v)),
    ("Alignment.frame", lambda v: _A.frame(v)),
    ("Alignment.euler", lambda v: _A.euler(v)),
    ("Alignment.placement", lambda v: _A.placement(v)),
    ("Alignment.curvature", lambda v: _A.curvature(v)),
    ("Alignment.cant", lambda v: _A.cant(v)),
    ("Alignment.arc_length", lambda v: _A.arc_length(v)),
    ("Alignment.station_at", lambda v: _A.station_at(v)),
    ("Alignment.segments_at", lambda v: _A.segments_at(v)),
    ("units.convert", lambda v: units.convert(v, "m", "ft")),
    ("units.degree_of_curve_to_radius", lambda v: units.degree_of_curve_to_radius(v)),
    ("units.radius_to_degree_of_curve", lambda v: units.radius_to_degree_of_curve(v)),
    ("units.degree_of_curve_to_curvature", lambda v: units.degree_of_curve_to_curvature(v)),
    ("units.bank_angle", lambda v: units.bank_angle(v)),
    ("units.grade_to_angle", lambda v: units.grade_to_angle(v)),
    ("units.inclination_angle", lambda v: units.inclination_angle(v)),
    ("units.format_station", lambda v: units.format_station(v)),
    ("transitions.blend", lambda v: transitions.blend("bloss", v)),
    ("transitions.blend_integral", lambda v: transitions.blend_integral("cosine", v)),
    ("design_table_from_rows heading", lambda v: design_table_from_rows(ROWS, heading=v)),
    ("design_table_from_rows rail_head_distance",
     lambda v: design_table_from_rows(ROWS, rail_head_distance=v)),
    ("design_table_from_rows start", lambda v: design_table_from_rows(ROWS, start=(0, 0, v))),
]
# (name, callable of one value): file and object parameters
OBJECT_PARAMETERS = [
    ("read_landxml path", lambda v: read_landxml(v)),
    ("read_ifc path_or_file", lambda v: read_ifc(v)),
    ("read_design_table path", lambda v: read_design_table(v)),
    ("design_table_from_rows rows", lambda v: design_table_from_rows(v)),
    ("read path", lambda v: read(v)),
    ("Alignment horizontal", lambda v: Alignment(v)),
    ("Spiral law", lambda v: Spiral(10.0, 0.0, 0.01, law=v)),
    ("units.convert unit", lambda v: units.convert(1.0, v, "m")),
]


def _names(value, msg):
    """The message names the value (plainly) or its type, or the offending entry of a list."""
    if plain(value) in msg or type(value).__name__ in msg or "None" in msg:
        return True
    return isinstance(value, list) and any(plain(v) in msg or type(v).__name__ in msg
                                           for v in value)


@pytest.mark.parametrize("value", BAD_VALUES, ids=lambda v: type(v).__name__ + repr(v)[:8])
@pytest.mark.parametrize("name, call", NUMBER_PARAMETERS + OBJECT_PARAMETERS,
                         ids=[c[0] for c in NUMBER_PARAMETERS + OBJECT_PARAMETERS])
def test_types_are_checked_at_the_public_boundary(name, call, value):
    """Every bad value raises a track error (never TypeError/ValueError of numpy) that names
    it; numeric strings ("5") are refused like any text (the rule of track.errors)."""
    if name == "Alignment check_curvature" and isinstance(value, bool):
        return  # a bool is the right type there
    with pytest.raises(TrackError) as info:
        call(value)
    assert _names(value, str(info.value)), str(info.value)


@settings(max_examples=200, deadline=None)
@given(st.one_of(st.booleans(), st.none(), st.text(max_size=5), st.complex_numbers(),
                 st.lists(st.one_of(st.floats(), st.text(max_size=2)), max_size=3),
                 st.dictionaries(st.text(max_size=2), st.integers(), max_size=2)))
def test_arbitrary_objects_as_lengths_and_stations(value):
    """Anything but a real number (or, for stations, a regular real array inside the
    alignment) raises a TrackError."""
    for call in (Line, lambda v: Arc(v, 0.01), _A.position, units.bank_angle):
        try:
            out = call(value)
        except TrackError:
            continue
        # accepted: only lists of real floats (as stations) may pass
        assert isinstance(value, list) and all(isinstance(x, float) for x in value)
        assert np.all(np.isfinite(np.asarray(out, dtype=float)))


# ------------------------------------------------------------------ rule 4: finite output
NON_FINITE_CASES = [
    ("lengths that overflow", lambda: Alignment([Line(1.7e308), Line(1.7e308)])),
    ("subnormal length", lambda: Line(1e-320)),
    ("subnormal vertical curve", lambda: VerticalCurve(1e-320, 0.0, 0.01)),
    ("grade 1e300", lambda: Grade(10.0, 1e300)),
    ("rail head distance 1e-320", lambda: Alignment([Line(10.0)], rail_head_distance=1e-320)),
    ("convert overflow", lambda: units.convert(1.7e308, "km", "m")),
    ("degree of curve 1e-320", lambda: units.degree_of_curve_to_radius(1e-320)),
    ("station NaN", lambda: _A.position(math.nan)),
    ("station inf", lambda: _A.frame([0.0, math.inf])),
    ("blend NaN", lambda: transitions.blend("bloss", [0.5, math.nan])),
    ("cant NaN", lambda: Cant(10.0, math.nan, 0.0, 0.0, 0.0)),
    ("station outside", lambda: _A.position(20.0 + 1e-6)),
]


@pytest.mark.parametrize("name, call", NON_FINITE_CASES, ids=[c[0] for c in NON_FINITE_CASES])
def test_no_non_finite_numbers_from_accepted_input(name, call):
    with pytest.raises(TrackError):
        call()


_LENGTHS = st.floats(1e-12, 1e12) | st.sampled_from([1e-320, 5e-324, 1e-9, 1.7e308, 1e300])
_CURV = st.floats(-1e3, 1e3) | st.sampled_from([1e-320, -1e300, 1e300])


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["line", "arc", "clothoid", "bloss", "helmert"]),
                          _LENGTHS, _CURV, _CURV), min_size=1, max_size=4),
       st.floats(-1e3, 1e3), st.floats(0.0, 0.2))
def test_accepted_segments_give_finite_geometry(segs, heading, cant):
    """Any lengths and curvatures: either a TrackError, or an alignment whose positions and
    frames at stations over its whole length are finite, and whose frames are rotations."""
    try:
        h = []
        for kind, L, k0, k1 in segs:
            if kind == "line":
                h.append(Line(L))
            elif kind == "arc":
                h.append(Arc(L, k0))
            else:
                h.append(Spiral(L, k0, k1, law="clothoid" if kind == "clothoid" else kind))
        total = sum(s.length for s in h)
        a = Alignment(h, heading=heading, cant=[Cant(total, 0.0, cant, 0.0, 0.0)],
                      check_curvature=False)
    except TrackError:
        return
    u = np.linspace(0.0, a.length, 7)
    p, A = a.position(u), a.frame(u)
    assert np.all(np.isfinite(p)) and np.all(np.isfinite(A))
    np.testing.assert_allclose(np.einsum("mji,mjk->mik", A, A), np.broadcast_to(np.eye(3),
                               A.shape), atol=1e-9)


_CELLS = st.one_of(st.sampled_from(["", "inf", "-inf", "0", "nan", "1e400", "12+345.6", "x",
                                    "clothoid", "bloss", "-300", "500", "100", "1e13"]),
                   st.floats(allow_nan=True, allow_infinity=True).map(repr))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.lists(_CELLS, min_size=6, max_size=6), min_size=0, max_size=5))
def test_design_table_cells_give_a_track_error_or_finite_geometry(rows):
    """Arbitrary cells either give an alignment with finite positions or a TrackError
    (FormatError, LimitError), never another exception."""
    header = ["station", "radius", "superelevation", "grade", "transition", "transition_length"]
    data = [dict(zip(header, r)) for r in rows]
    try:
        a = design_table_from_rows(data)
    except TrackError:
        return
    assert np.all(np.isfinite(a.position(np.linspace(0, a.length, 5))))
