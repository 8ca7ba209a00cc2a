"""contact.sweeps: scenario grids through executors, tidy tables."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from contact.errors import ContactError
from contact.sweeps import Case, cases, run_case, sweep, write_table

BASE = Case(step=6.0, tangent_length=10.0, spiral_length=40.0, arc_length=12.0, grid=8,
            rails="exact")
GRID = {"speed": [15.0, 30.0], "cant_gradient": [1e-3, 2e-3]}


def _same(a, b):
    assert list(a) == list(b)
    for k in a:
        if a[k].dtype == object:
            assert a[k].tolist() == b[k].tolist(), k
        else:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.fixture(scope="module")
def serial():
    with ThreadPoolExecutor(max_workers=1) as ex:
        return sweep(GRID, BASE, executor=ex, progress=False)


def test_grid_rows_and_scaling(serial):
    T = serial
    assert T["case"].tolist() == [0, 1, 2, 3]
    assert T["speed"].tolist() == [15.0, 15.0, 30.0, 30.0]
    # the rails' relative pitch follows the cant gradient (small-bank limit: Delta beta ~ h')
    np.testing.assert_allclose(T["max_relative_pitch"], T["cant_gradient"], rtol=0.02)
    # one case row equals a direct run of that case
    one = run_case(cases(GRID, BASE)[3])
    for k, v in one.items():
        np.testing.assert_allclose(T[k][3], v[0], rtol=1e-12, err_msg=k)
    # doubling the cant gradient roughly doubles the lateral creep force difference
    r = T["max_abs_left_Fy_diff"][1] / T["max_abs_left_Fy_diff"][0]
    assert 1.6 < r < 2.4, r


def test_process_pool_gives_the_same_table(serial):
    _same(sweep(GRID, BASE, max_workers=2, progress=False), serial)


@pytest.mark.parametrize("processes", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_dask_local_cluster_gives_the_same_table(serial, processes):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2 if processes else 1, threads_per_worker=1,
                                  processes=processes, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        T = sweep(GRID, BASE, executor=client.get_executor(), progress=False)
    _same(T, serial)


def test_per_station_table_and_files(tmp_path):
    T = sweep({"speed": [20.0]}, BASE, executor=ThreadPoolExecutor(1), summary=False,
              progress=True)
    n = len(T["u"])
    assert n > 5 and T["case"].tolist() == [0] * n and T["speed"].tolist() == [20.0] * n
    p = write_table(T, tmp_path / "t.csv")
    head = p.read_text().splitlines()[0].split(",")
    assert head[:2] == ["case", "speed"] and "left_Fy_exact" in head
    back = np.genfromtxt(p, delimiter=",", names=True, dtype=None, encoding="utf-8")
    np.testing.assert_allclose(back["left_Fy_exact"], T["left_Fy_exact"], rtol=1e-11)
    pa = pytest.importorskip("pyarrow.parquet")
    q = write_table(T, tmp_path / "t.parquet")
    tab = pa.read_table(q)
    np.testing.assert_array_equal(tab.column("left_Fy_exact").to_numpy(), T["left_Fy_exact"])


def test_bad_grid():
    with pytest.raises(ContactError, match="warp"):
        cases({"warp": [1]})
    with pytest.raises(ContactError, match="no values"):
        cases({"speed": []})
    with pytest.raises(ContactError, match="suffix"):
        write_table({"a": np.zeros(1)}, "x.txt")
