"""simulate_many() against the CLI's list study of the same points: its rows equal the rows of
results.csv bit for bit, in order, invalid points included."""

import json

import numpy as np
import pandas as pd
import pytest

import tipoff
from conftest import REPO, assert_columns_equal, read_csv_exact

POINTS_CSV = """L,d,theta_E,thrust_direction,N
8,3.7,0.5,rail,24
10,3.2,30 deg,body,10
12,3.5,0.3,0,24
6,6,0.5,0,24
9,3,0.5,1,0
"""

METRICS = [m["name"] for m in tipoff.metrics()]


def points_frame():
    """The points of POINTS_CSV as a DataFrame, the text values as text."""
    rows = [line.split(",") for line in POINTS_CSV.strip().splitlines()]
    frame = pd.DataFrame(rows[1:], columns=rows[0])
    for col in ("L", "d", "N"):
        frame[col] = frame[col].astype(float)
    return frame


def cli_list_study(cli, tmp_path, **spec):
    """results.csv of the CLI's list study of POINTS_CSV under `spec`."""
    (tmp_path / "points.csv").write_text(POINTS_CSV)
    spec_file = tmp_path / "list.json"
    spec_file.write_text(json.dumps({"name": "list", "points": "points.csv", **spec}))
    cli("sweep", spec_file, "--out", tmp_path / "out", "--quiet")
    return read_csv_exact(tmp_path / "out" / "results.csv")


SETUPS = {
    "elastic": {},
    "both guideways, paper convention": {"guideway": "both", "conventions": "paper"},
    "a motor": {"motor": str(REPO / "sweeps" / "motors" / "progressive.eng")},
}


@pytest.mark.parametrize("setup", list(SETUPS))
def test_rows_equal_the_cli_list_study(cli, tmp_path, setup):
    kwargs = SETUPS[setup]
    table = cli_list_study(cli, tmp_path, **kwargs)
    frame = tipoff.simulate_many(points_frame(), **kwargs)
    names = list(points_frame().columns)
    assert list(frame.columns) == names + ["status", "reason"] + METRICS
    assert frame.index.tolist() == [int(i) for i in table["index"]]
    written = [c for c in frame.columns if c in table]
    assert set(frame.columns) - set(written) <= {"rigid_max_pitch_rate", "elastic_rigid_ratio"}
    assert_columns_equal(frame, table, written)
    for missing in set(frame.columns) - set(written):
        assert frame[missing].isna().all()
    assert frame["status"].tolist() == ["ok", "ok", "ok", "invalid", "invalid"]
    assert "zeta_R + d" in frame["reason"][3] and frame["reason"][0] == ""
    assert frame["theta_E"][1] == np.radians(30)


def test_a_dict_of_arrays_threads_and_order_do_not_change_the_rows():
    frame = points_frame()
    as_dict = {c: frame[c].to_numpy() for c in frame.columns}
    one = tipoff.simulate_many(frame, threads=1)
    pd.testing.assert_frame_equal(one, tipoff.simulate_many(as_dict, threads=2))
    backwards = tipoff.simulate_many(frame.iloc[::-1], threads=2)
    pd.testing.assert_frame_equal(one, backwards.iloc[::-1].reset_index(drop=True))


def test_each_row_is_the_single_simulation():
    frame = tipoff.simulate_many({"L": [9.0, 11.0], "xi": [0.01, 0.05]})
    for i, (L, xi) in enumerate([(9.0, 0.01), (11.0, 0.05)]):
        one = tipoff.simulate(L=L, xi=xi)
        for name in METRICS:
            if name in one:
                assert frame[name][i] == one[name], name
