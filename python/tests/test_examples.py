"""The README's "From Python" examples, run as the README writes them (from a directory that
sees the repository's sweeps/ and results/), and what each is said to find."""

import json
import math
import re

import matplotlib
import pytest

from conftest import REPO

matplotlib.use("Agg")


def examples():
    readme = (REPO / "README.md").read_text()
    section = readme.split("\n## From Python\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


@pytest.fixture
def run(tmp_path, monkeypatch):
    """Runs example k in a fresh directory beside links to sweeps/ and results/."""
    for name in ("sweeps", "results"):
        (tmp_path / name).symlink_to(REPO / name)
    monkeypatch.chdir(tmp_path)

    def go(k):
        namespace = {"__name__": "__example__"}
        exec(compile(examples()[k], f"README.md example {k + 1}", "exec"), namespace)
        return namespace

    return go


def test_the_readme_has_three_examples():
    assert len(examples()) == 3


def test_scipy_finds_the_optimum_near_the_grids(run, capsys):
    ns = run(0)
    best, grid = ns["best"], ns["grid"]
    assert best.success
    # Within one grid step (design-L-d: 0.25 m in L, 0.1 m in d), and no worse than the grid.
    assert abs(best.x[0] - grid["L"]) <= 0.25 and abs(best.x[1] - grid["d"]) <= 0.1, best.x
    assert best.fun <= grid["value"]
    assert "scipy: L = " in capsys.readouterr().out


def test_salib_agrees_with_tipoffs_sobol_study(run, repo):
    ns = run(1)
    Si, rows = ns["Si"], ns["rows"]
    assert len(rows) == 512 * 10 and (rows["status"] == "ok").all()
    study = json.loads((repo / "results/sobol-table1/sensitivity.json").read_text())
    params = study["designs"][0]["metrics"]["max_pitch_rate"]["parameters"]
    assert [p["name"] for p in params] == ns["problem"]["names"]
    for k, p in enumerate(params):
        for i in ("S1", "ST"):
            # Two independent estimates, each with its 95 % interval: their difference lies
            # within the interval of a difference.
            gap = abs(Si[i][k] - p[i])
            assert gap <= math.hypot(Si[i + "_conf"][k], p[i + "_conf"]), (p["name"], i)
    # The study's ranking: the thrust's spread first, the rail's roughness last.
    order = sorted(range(8), key=lambda k: -Si["ST"][k])
    assert ns["problem"]["names"][order[0]] == "thrust_scale"
    assert ns["problem"]["names"][order[-1]] == "rail_psd"


def test_a_sweep_is_loaded_and_plotted(run, tmp_path):
    ns = run(2)
    df = ns["df"]
    assert len(df) == 31 and (df["status"] == "ok").all()
    assert (tmp_path / "my-fig13" / "results.csv").is_file()
    assert (tmp_path / "my-fig13" / "pitch-rate-python.png").stat().st_size > 10_000
    line = ns["ax"].get_lines()[0]
    assert list(line.get_ydata()) == df["max_pitch_rate"].tolist()
    again = run(2)["df"]  # a rerun resumes: the same rows, none computed
    assert again.equals(df)
