"""sweep() against `tipoff sweep`: the same results directory byte for byte, results.csv back
as a DataFrame, the CLI's refusal of a directory holding rows of the spec, resume and force,
progress, and a stop that keeps its rows."""

import json

import pandas as pd
import pytest

import tipoff
from conftest import REPO, assert_columns_equal, read_csv_exact

SPEC = {
    "name": "py-sweep",
    "description": "a small grid for the Python tests",
    "base": {"N": 8, "dt": 2e-4, "xi": 0.03},
    "axes": {"L": {"from": 6, "to": 12, "count": 4}, "d": {"values": [2.5, 3.2, 6.5]}},
    "guideway": "both",
}


def files(directory):
    """Every file of a results directory but runs.log (timings), by name, as bytes."""
    return {
        p.relative_to(directory).as_posix(): p.read_bytes()
        for p in sorted(directory.rglob("*"))
        if p.is_file() and p.name != "runs.log"
    }


def test_the_directory_is_the_clis_byte_for_byte(cli, tmp_path):
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(SPEC))
    cli("sweep", spec_file, "--out", tmp_path / "cli", "--quiet")
    frame = tipoff.sweep(spec_file, out=tmp_path / "py", threads=2)
    ours, theirs = files(tmp_path / "py"), files(tmp_path / "cli")
    assert sorted(ours) == sorted(theirs)
    assert {"results.csv", "sweep.json", "max_pitch_rate-contour.png", "index.html"} <= set(ours)
    for name in theirs:
        assert ours[name] == theirs[name], name
    written = tmp_path / "cli" / "results.csv"
    pd.testing.assert_frame_equal(frame, pd.read_csv(written))
    table = read_csv_exact(written)
    assert list(frame.columns) == list(table)
    assert_columns_equal(frame, table, [c for c in table if c != "reason"])
    assert frame["reason"].fillna("").tolist() == table["reason"]
    assert (frame["status"] == "invalid").sum() == 1  # d = 6.5 does not fit on L = 6


def test_a_spec_as_a_dict_writes_what_its_file_writes(tmp_path):
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(SPEC))
    from_file = tipoff.sweep(spec_file, out=tmp_path / "a")
    from_dict = tipoff.sweep(SPEC, out=tmp_path / "b")
    assert from_dict.equals(from_file)
    assert files(tmp_path / "a")["results.csv"] == files(tmp_path / "b")["results.csv"]


def test_a_directory_holding_its_rows_is_refused_unless_resumed_or_forced(tmp_path):
    out = tmp_path / "out"
    first = tipoff.sweep(SPEC, out=out)
    with pytest.raises(tipoff.TipoffError, match="already holds 12 of the 12 rows") as e:
        tipoff.sweep(SPEC, out=out)
    assert "--resume" in str(e.value) and "resume=True or force=True" in str(e.value)
    assert tipoff.sweep(SPEC, out=out, resume=True).equals(first)
    assert json.loads((out / "runs.log").read_text().splitlines()[-1])["computed"] == 0
    assert tipoff.sweep(SPEC, out=out, force=True).equals(first)
    other = {**SPEC, "name": "other", "axes": {"L": {"values": [8]}}}
    with pytest.raises(tipoff.TipoffError, match="holds results of a different spec"):
        tipoff.sweep(other, out=out, force=True)


def test_progress_is_silent_off_a_terminal_and_reports_when_asked(tmp_path, capfd):
    tipoff.sweep(SPEC, out=tmp_path / "quiet")
    assert capfd.readouterr().err == ""
    seen = []
    tipoff.sweep(SPEC, out=tmp_path / "called", threads=1, progress=lambda d, t: seen.append((d, t)))
    assert seen and seen[-1] == (12, 12)
    tipoff.sweep(SPEC, out=tmp_path / "asked", progress=True)
    assert "12/12 points (100 %)" in capfd.readouterr().err


def test_a_stop_keeps_the_finished_rows_and_resume_goes_on(tmp_path):
    # More points than one thread's chunk (512), so the stop lands after the first of two.
    spec = {**SPEC, "axes": {"L": {"from": 6, "to": 12, "count": 600}}}
    out = tmp_path / "out"
    first = []

    def stop(done, total):
        first.append(done)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tipoff.sweep(spec, out=out, threads=1, progress=stop)
    assert 0 < first[0] < 600
    kept = (out / "results.csv").read_text().splitlines()
    assert len(kept) == 1 + first[0]
    assert json.loads((out / "sweep.json").read_text())["status"] == "running"
    frame = tipoff.sweep(spec, out=out, resume=True)
    assert len(frame) == 600 and frame["index"].tolist() == list(range(600))
    computed = json.loads((out / "runs.log").read_text().splitlines()[-1])["computed"]
    assert computed == 600 - first[0]


def test_a_shipped_spec_runs_from_python(repo, tmp_path):
    frame = tipoff.sweep(repo / "sweeps" / "table1.json", out=tmp_path / "t1")
    assert frame["status"].tolist() == ["ok"]
    assert frame["t_rear_off"][0] == tipoff.simulate(conventions="paper", N=10)["t_rear_off"]
