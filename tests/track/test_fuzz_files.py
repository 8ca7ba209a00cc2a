"""Fuzz test of the readers: every sample file of tests/data is mutated (truncation, deleted
elements, numbers changed to NaN, text or 1e300, removed unit declarations) with a fixed seed.

Each outcome must be either a :class:`track.errors.TrackError` or an alignment whose elements
all match the end points the (mutated) file states, read here independently of the reader
(xml.etree for LandXML, ifcopenshell for IFC, the csv/tomllib modules for design tables), with
finite geometry everywhere. Any other exception, a silent drift or a NaN fails the test.
"""

from __future__ import annotations

import csv
import io
import random
import re
import tomllib
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from track.errors import TrackError
from track.io import read_design_table, read_ifc, read_landxml

DATA = Path(__file__).resolve().parents[1] / "data"
SEED = 20261217
#: mutations per operator and file (the large LandXML sample takes 0.5 s a read)
PER_OPERATOR = {"testfile_clothoid_and_parabola.xml": 3}
DEFAULT_PER_OPERATOR = 10
#: how far an accepted alignment may pass a stated end point (m): the files' mm rounding
#: accumulated over the chain (5.4 mm on the 19 km sample)
STATED_END_TOL = 1e-2

_NUMBER = re.compile(r"(?<![#\w.])-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")
_REPLACEMENTS = ["NaN", "nan", "x", "1e300", "-1e300", "INF", ""]


# ------------------------------------------------------------------ mutation operators
def truncate(text: str, rng: random.Random) -> str:
    return text[: rng.randrange(len(text) // 10, len(text) - 1)]


def delete_element(text: str, rng: random.Random, kind: str) -> str:
    if kind == "xml":
        root = ET.fromstring(text.encode("utf-8"))
        parents = [(p, c) for p in root.iter() for c in p]
        parent, child = rng.choice(parents)
        parent.remove(child)
        return ET.tostring(root, encoding="unicode")
    lines = text.splitlines(keepends=True)
    if kind == "ifc":
        idx = [i for i, ln in enumerate(lines) if ln.lstrip().startswith("#")]
    elif kind == "csv":
        idx = [i for i, ln in enumerate(lines) if ln.strip() and not ln.startswith("#")][1:]
    else:  # toml: a key line
        idx = [i for i, ln in enumerate(lines) if "=" in ln]
    del lines[rng.choice(idx)]
    return "".join(lines)


def change_number(text: str, rng: random.Random) -> str:
    spans = [m.span() for m in _NUMBER.finditer(text)]
    a, b = rng.choice(spans)
    return text[:a] + rng.choice(_REPLACEMENTS) + text[b:]


def remove_units(text: str, rng: random.Random, kind: str) -> str:
    if kind == "xml":
        choices = [r"<Units>.*?</Units>", r'\slinearUnit="[^"]*"', r'\sangularUnit="[^"]*"',
                   r'\sdirectionUnit="[^"]*"']
        return re.sub(rng.choice(choices), "", text, count=1, flags=re.S)
    if kind == "ifc":
        lines = text.splitlines(keepends=True)
        idx = [i for i, ln in enumerate(lines) if re.search(r"IFC(SIUNIT|UNITASSIGNMENT|"
                                                           r"CONVERSIONBASEDUNIT)", ln)]
        del lines[rng.choice(idx)]
        return "".join(lines)
    if kind == "toml":
        return re.sub(r"\[units\].*?(?=\[\[row\]\])", "", text, count=1, flags=re.S)
    return re.sub(r"# rail_head_distance = [^\n]*\n", "", text, count=1)


OPERATORS = ["truncate", "delete", "number", "units"]


def mutate(text: str, op: str, kind: str, rng: random.Random) -> str:
    if op == "truncate":
        return truncate(text, rng)
    if op == "delete":
        return delete_element(text, rng, kind)
    if op == "number":
        return change_number(text, rng)
    return remove_units(text, rng, kind)


# ------------------------------------------------------------------ independent checks
def _finite_geometry(a) -> None:
    u = np.linspace(0.0, a.length, 9)
    assert np.all(np.isfinite(a.position(u))) and np.all(np.isfinite(a.frame(u)))
    assert np.all(np.isfinite(a.cant(u)))


def _tag(el) -> str:
    return el.tag.rsplit("}", 1)[-1]


def check_landxml(text: str, result) -> None:
    """Every element's stated <End> ("northing easting", metres in the samples) is passed by
    the alignment at the end of the matching segment."""
    root = ET.fromstring(text.encode("utf-8"))
    aligns = [a for g in root if _tag(g) == "Alignments" for a in g if _tag(a) == "Alignment"]
    results = result if isinstance(result, list) else [result]
    assert len(results) <= len(aligns)
    if len(results) < len(aligns):  # read by name: the named one only (not used here)
        aligns = aligns[: len(results)]
    for al_el, a in zip(aligns, results):
        _finite_geometry(a)
        cg = next(c for c in al_el if _tag(c) == "CoordGeom")
        els = [e for e in cg if _tag(e) != "Feature"]
        assert len(els) == len(a.horizontal)
        u_end = np.cumsum([s.length for s in a.horizontal])
        for el, u in zip(els, u_end):
            end = next(c for c in el if _tag(c) == "End")
            n, e = (float(v) for v in end.text.split()[:2])
            p = a.position(u)
            miss = float(np.hypot(p[0] - e, p[1] - n))
            assert miss < STATED_END_TOL, (el.get("name"), miss)


def check_ifc(path: Path, result) -> None:
    """Every horizontal segment's stated StartPoint (metres) is the alignment's point at the
    start of the matching segment (within the reader's default 1 mm)."""
    import ifcopenshell
    import ifcopenshell.api.alignment as api

    from track.io.ifc import open_file

    f = open_file(str(path), ifcopenshell)
    results = result if isinstance(result, list) else [result]
    aligns = [al for al in f.by_type("IfcAlignment") if api.get_horizontal_layout(al)]
    for al, a in zip(aligns, results):
        _finite_geometry(a)
        segs = [s.DesignParameters for s in api.get_layout_segments(api.get_horizontal_layout(al))
                if s.DesignParameters.SegmentLength != 0]
        assert len(segs) == len(a.horizontal)
        u0 = a.horizontal_starts[:, 0]  # (n, 4): station, x, y, heading
        p = a.position(u0)
        for dp, q in zip(segs, p):
            x, y = dp.StartPoint.Coordinates[:2]
            assert float(np.hypot(q[0] - x, q[1] - y)) < 1e-3


def check_table(text: str, kind: str, result) -> None:
    """The alignment runs from the first to the last stated station (metres)."""
    if kind == "csv":
        rows = list(csv.reader(io.StringIO("\n".join(
            ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")))))
        stations = [float(r[0]) for r in rows[1:]]
    else:
        stations = [float(r["station"]) for r in tomllib.loads(text)["row"]]
    _finite_geometry(result)
    assert abs(result.length - (stations[-1] - stations[0])) < 1e-9


SAMPLES = sorted(p.name for p in DATA.iterdir()
                 if p.suffix in (".xml", ".ifc", ".csv", ".toml"))


@pytest.mark.parametrize("name", SAMPLES)
def test_mutated_sample_files_give_an_error_or_the_stated_geometry(tmp_path, name):
    path = DATA / name
    kind = {".xml": "xml", ".ifc": "ifc", ".csv": "csv", ".toml": "toml"}[path.suffix]
    text = path.read_bytes().decode("utf-8-sig")
    rng = random.Random(f"{SEED}-{name}")
    n = PER_OPERATOR.get(name, DEFAULT_PER_OPERATOR)
    outcomes = {"error": 0, "accepted": 0}
    for op in OPERATORS:
        for i in range(n):
            mutated = mutate(text, op, kind, rng)
            p = tmp_path / f"{op}{i}{path.suffix}"
            p.write_text(mutated, encoding="utf-8")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    if kind == "xml":
                        result = read_landxml(p)
                    elif kind == "ifc":
                        result = read_ifc(p)
                    else:
                        result = read_design_table(p)
                except TrackError:
                    outcomes["error"] += 1
                    continue
                if kind == "xml":
                    check_landxml(mutated, result)
                elif kind == "ifc":
                    check_ifc(p, result)
                else:
                    check_table(mutated, kind, result)
            outcomes["accepted"] += 1
    assert sum(outcomes.values()) == len(OPERATORS) * n
    print(f"{name}: {outcomes}")
