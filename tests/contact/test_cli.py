"""The ``ancf-rail`` command: the main job, exports, scenario errors and exit codes."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from numpy.testing import assert_allclose

from contact.cli import main
from contact.scenario import ScenarioError, load_scenario

TABLE = """\
# name = cli test
# rail_head_distance = 1.5
station,radius,superelevation,grade,transition,transition_length,vertical_curve_length
0,inf,0,0,,0,0
40,-400,90,0,clothoid,60,0
160,inf,0,0,clothoid,60,0
260,,,,,,
"""


@pytest.fixture
def table(tmp_path):
    p = tmp_path / "track.csv"
    p.write_text(TABLE)
    return p


def _scenario(tmp_path, body: str):
    p = tmp_path / "scenario.toml"
    p.write_text(body)
    return p


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_run_writes_report_csv_and_exports(tmp_path, table, capsys):
    scen = _scenario(tmp_path, f'[track]\nsource = "{table.name}"\n[rails]\n'
                               'element_length = 10.0\n[output]\nstation_step = 0.5\n'
                               'exports = ["stl", "ply"]\n')
    out = tmp_path / "out"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 0
    for name in ("report.md", "results.csv", "plan.png", "curvature_cant.png",
                 "relative_pitch.png", "ancf_rail_error.png", "left_rail.stl",
                 "right_rail.ply"):
        assert (out / name).is_file(), name
    assert not list(out.glob("*.tmp")), "a temporary file was left behind"
    res = _read_csv(out / "results.csv")
    left = np.column_stack([res["left_x"], res["left_y"], res["left_z"]])
    right = np.column_stack([res["right_x"], res["right_y"], res["right_z"]])
    # the rail heads stay one rail head distance apart at every station
    assert_allclose(np.linalg.norm(left - right, axis=1), 1.5, rtol=0, atol=1e-9)
    u = res["u"]
    assert_allclose(np.diff(u), 0.5, rtol=0, atol=1e-9)
    # relative pitch against the difference of the rails' own grades, by finite differences
    # of the written positions (a right-hand curve, cant on the left rail, ramped over 60 m)
    ds_l = np.linalg.norm(np.diff(left, axis=0), axis=1)
    ds_r = np.linalg.norm(np.diff(right, axis=0), axis=1)
    grade_diff = np.arcsin(np.diff(left[:, 2]) / ds_l) - np.arcsin(np.diff(right[:, 2]) / ds_r)
    mid = 0.5 * (res["relative_pitch"][1:] + res["relative_pitch"][:-1])
    spiral = (u[1:] > 45.0) & (u[1:] < 95.0)
    arc = (u[1:] > 105.0) & (u[1:] < 155.0)
    assert np.abs(mid[spiral]).min() > 1e-3  # cant gradient 0.09 / 60 = 1.5e-3
    assert_allclose(np.abs(mid[spiral]), np.abs(grade_diff[spiral]), rtol=2e-3)
    assert_allclose(mid[arc], 0.0, atol=1e-12)
    report = (out / "report.md").read_text()
    assert "| left |" in report and "![Plan view](plan.png)" in report


def test_run_default_track(tmp_path):
    import trimesh

    out = tmp_path / "default"
    assert main(["run", "--out", str(out), "--quiet", "--no-plots"]) == 0
    for name in ("rails.igs", "rails.stp", "rails.dxf", "left_rail.stl", "right_rail.glb",
                 "results.csv", "report.md"):
        assert (out / name).is_file(), name
    res = _read_csv(out / "results.csv")
    assert res["u"][-1] == pytest.approx(580.0, abs=1e-9)
    mesh = trimesh.load(out / "left_rail.stl")
    assert len(mesh.faces) > 1000
    # outward normals: on the crown of the rail they point up
    up = mesh.face_normals[:, 2] > 0.9
    assert up.sum() > 0.05 * len(mesh.faces)


@pytest.mark.parametrize("body, key, line, value", [
    ('[rails]\norder = 3\nelement_lenght = 5.0\n', "element_lenght", 3, "unknown key"),
    ('[rails]\n\nelement_length = -2.0\n', "element_length", 3, "-2.0"),
    ('[output]\nexports = ["iges", "pdf"]\n', "exports", 2, "'pdf'"),
    ('[output]\nunits = "inch"\n', "units", 2, "'inch'"),
    ('[rails]\norder = 4\n', "order", 2, "4"),
    ('[wheel]\nradius = 0.46\n', "[wheel]", 1, "unknown table"),
    ('[track]\nsource = "nowhere.csv"\n', "source", 2, "nowhere.csv"),
    ('[rails]\nc2 = "yes"\n', "c2", 2, "'yes'"),
])
def test_bad_scenario_exits_2_naming_key_and_line(tmp_path, capsys, body, key, line, value):
    scen = _scenario(tmp_path, body)
    with pytest.raises(ScenarioError, match=rf"line {line}: .*{key}"):
        load_scenario(scen)
    assert main(["run", str(scen), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert key in err and f"line {line}" in err and value in err
    assert not (tmp_path / "o" / "report.md").exists()


def test_toml_syntax_error_exits_2(tmp_path, capsys):
    scen = _scenario(tmp_path, "[rails\nelement_length = 5\n")
    assert main(["run", str(scen), "--quiet"]) == 2
    assert "line 1" in capsys.readouterr().err


def test_export_design_table_to_cad_and_meshes(tmp_path, table):
    ezdxf = pytest.importorskip("ezdxf")
    out = tmp_path / "exp"
    code = main(["export", str(table), "--format", "dxf", "stl", "--out", str(out),
                 "--element-length", "20", "--units", "mm", "--quiet"])
    assert code == 0
    doc = ezdxf.readfile(out / "rails.dxf")
    splines = list(doc.modelspace().query("SPLINE"))
    assert len(splines) == 2
    # the DXF is in mm: the rails start 1.5 m = 1500 mm apart
    starts = np.array([s.control_points[0] for s in splines])
    assert_allclose(np.linalg.norm(starts[0] - starts[1]), 1500.0, rtol=1e-9)
    assert (out / "left_rail.stl").is_file()
    assert not (out / "report.md").read_text().count("![")  # export writes no plots


def test_bad_options_exit_2(tmp_path, table, capsys):
    assert main(["export", str(table), "--element-length", "-1", "--quiet",
                 "--out", str(tmp_path)]) == 2
    assert "-1" in capsys.readouterr().err
    assert main(["export", str(tmp_path / "missing.xml"), "--quiet"]) == 2
    assert "missing.xml" in capsys.readouterr().err


def test_help_documents_every_option(capsys):
    for argv in (["--help"], ["run", "--help"], ["export", "--help"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 0
    text = capsys.readouterr().out
    for opt in ("--out", "--element-length", "--units", "--format", "--no-plots", "--quiet"):
        assert opt in text
