"""Refusals: TipoffError (a ValueError) with the CLI's message — located, with what would be
valid and the nearest name — for parameters, motor files, rail profiles, points and specs."""

import json

import pandas as pd
import pytest

import tipoff
from conftest import REPO


def refusal(call, *args, **kwargs) -> str:
    with pytest.raises(tipoff.TipoffError) as e:
        call(*args, **kwargs)
    assert isinstance(e.value, ValueError)
    return str(e.value)


def test_an_unknown_parameter_names_the_nearest(cli_error):
    m = refusal(tipoff.simulate, Lx=10)
    assert m.startswith("Lx=10: unknown parameter `Lx`, did you mean `L`?; valid names: EI,")
    assert m.removeprefix("Lx=10: ") in cli_error("simulate", "--set", "Lx=10")


def test_values_are_read_and_checked_as_the_cli_does(cli_error):
    m = refusal(tipoff.simulate, theta_E="thirty")
    assert m == "theta_E='thirty': `thirty` is not an angle: give a number in radians, or with " \
        "deg (e.g. 30deg)"
    assert "give rail or body" in refusal(tipoff.simulate, thrust_direction="forward")
    assert "N = 2.5: a whole number of modes from 1 to 2000" in refusal(tipoff.simulate, N=2.5)
    m = refusal(tipoff.simulate, L=3)
    assert m == cli_error("simulate", "--set", "L=3")
    assert "the front shoe would start off the guideway" in m
    with pytest.raises(TypeError, match="a number or a string"):
        tipoff.simulate(L=None)


def test_setup_names_are_checked():
    assert "valid: paper, consistent" in refusal(tipoff.simulate, conventions="papr")
    assert "unknown variant `bth`" in refusal(tipoff.simulate_many, {"L": [8]}, guideway="bth")
    assert "simulate runs one guideway" in refusal(tipoff.simulate, guideway="both")
    assert "threads=0" in refusal(tipoff.simulate_many, {"L": [8]}, threads=0)


def test_a_bad_motor_file_is_named_with_its_line(cli_error, tmp_path):
    bad = tmp_path / "bad.eng"
    bad.write_text("; a motor\nX 75 500 0 1.0 2.0 T\n0.1 100\n0.2 abc\n")
    m = refusal(tipoff.simulate, motor=bad)
    assert m.startswith(f"{bad}:4: ") and m == cli_error("simulate", "--motor", bad)
    assert str(tmp_path / "none.eng") in refusal(tipoff.simulate, motor=tmp_path / "none.eng")
    motor = REPO / "sweeps" / "motors" / "regressive.eng"
    m = refusal(tipoff.simulate, motor=motor, P_max=8e4)
    assert m.startswith("P_max=80000.0: P_max describes the paper's thrust ramp")
    assert "t_b: t_b describes the paper's thrust ramp and does not apply with a motor" in \
        refusal(tipoff.simulate_many, {"t_b": [0.2]}, motor=motor)


def test_a_bad_rail_profile_is_named(tmp_path):
    bad = tmp_path / "rail.csv"
    bad.write_text("x,height\n0,0\n")
    assert refusal(tipoff.simulate, rail_profile=bad).startswith(f"{bad}:1: no `r` column")


def test_points_that_are_no_list_of_points_are_refused():
    m = refusal(tipoff.simulate_many, {"L": [8, 9], "dd": [3, 3]})
    assert "column 2: `dd` is not a parameter, did you mean `d`?" in m
    assert "points[1]: theta_E: `x` is not an angle" in refusal(
        tipoff.simulate_many, {"theta_E": [0.5, "x"]})
    assert refusal(tipoff.simulate_many, {"N": [10, 2.5]}) == \
        "points[1]: N: 2.5: N takes whole numbers"
    assert "points[0]: d: NaN is not finite" in refusal(
        tipoff.simulate_many, pd.DataFrame({"d": [float("nan")]}))
    assert "has 1 values where L has 2" in refusal(tipoff.simulate_many, {"L": [8, 9], "d": [3]})
    assert "no points" in refusal(tipoff.simulate_many, {"L": []})
    with pytest.raises(TypeError, match="DataFrame or a dict"):
        tipoff.simulate_many([8, 9])
    with pytest.raises(TypeError, match="not an array"):
        tipoff.simulate_many({"L": 8})


def test_a_bad_spec_is_named_with_its_file_and_field(cli_error, tmp_path):
    spec = tmp_path / "bad.json"
    spec.write_text(json.dumps({"name": "bad", "axes": {"L": {"from": 6, "to": 8, "count": 0}}}))
    m = refusal(tipoff.sweep, spec, out=tmp_path / "out")
    assert m.startswith(f"{spec}: $.axes.L") and m == cli_error("sweep", spec)
    m = refusal(tipoff.sweep, {"name": "bad", "axis": {}}, out=tmp_path / "out")
    assert m.startswith("<spec>: $.axis: unknown field `axis`") and "did you mean `axes`?" in m
    m = refusal(tipoff.sweep, {"name": "b", "base": {"Lx": 9}}, out=tmp_path / "out")
    assert "$.base.Lx" in m and "did you mean `L`?" in m
    none = tmp_path / "none.json"
    assert refusal(tipoff.sweep, none).startswith(f"{none}: $: cannot read the spec: ")
    assert "malformed JSON at line 1" in refusal(tipoff.sweep, {"name": float("nan")})
    assert "resume=True and force=True" in refusal(
        tipoff.sweep, {"name": "b"}, out=tmp_path / "o", resume=True, force=True)
    assert not (tmp_path / "out").exists()
