"""simulate() against `tipoff simulate --json`: the same keys in the same order and the same
values, bit for bit; its history against `tipoff simulate --out`."""

import pytest

import tipoff
from conftest import REPO, assert_columns_equal, deep_same, read_csv_exact

MOTORS = sorted((REPO / "sweeps" / "motors").glob("*.eng"))

CASES = {
    "table 1": ([], {}),
    "table 1, paper convention at the paper's N = 10": (
        ["--conventions", "paper", "--set", "N=10"],
        {"conventions": "paper", "N": 10},
    ),
    "a design in the paper convention": (
        ["--conventions", "paper", "--set", "L=10", "--set", "d=3", "--set", "xi=0.05",
         "--set", "theta_E=0.3", "--set", "N=10"],
        {"conventions": "paper", "L": 10, "d": 3, "xi": 0.05, "theta_E": 0.3, "N": 10},
    ),
    "rigid guideway": (["--rigid"], {"guideway": "rigid"}),
    "values as text": (
        ["--set", "theta_E=30deg", "--set", "thrust_direction=body",
         "--set", "thrust_angle=0.002"],
        {"theta_E": "30 deg", "thrust_direction": "body", "thrust_angle": 0.002},
    ),
    "imperfections": (
        ["--set", "thrust_arm=0.003", "--set", "rail_psd=1e-7", "--set", "rail_seed=3",
         "--set", "rail_self_weight=1"],
        {"thrust_arm": 0.003, "rail_psd": 1e-7, "rail_seed": 3, "rail_self_weight": 1},
    ),
}
for motor in MOTORS:
    CASES[f"motor {motor.name}"] = (
        ["--motor", motor, "--set", "L=10"],
        {"motor": motor, "L": 10},
    )


@pytest.mark.parametrize("case", list(CASES))
def test_simulate_equals_the_cli_bit_for_bit(cli_json, case):
    args, kwargs = CASES[case]
    want = cli_json("simulate", "--json", *args)
    got = tipoff.simulate(**kwargs)
    assert list(got) == list(want)
    assert deep_same(got, want), (got, want)
    assert ("motor" in got) == ("motor" in kwargs)


def test_the_motor_report_is_the_clis(cli_json):
    motor = MOTORS[0]
    got = tipoff.simulate(motor=str(motor), thrust_scale=1.02)["motor"]
    want = cli_json("simulate", "--json", "--motor", motor, "--set", "thrust_scale=1.02")["motor"]
    assert deep_same(got, want)
    assert set(got) >= {"name", "total_impulse", "burn_time", "thrust_at_tipoff"}


def test_a_rail_profile_file(cli_json, tmp_path):
    profile = tmp_path / "rail.csv"
    xs = [i * 0.05 for i in range(0, 201)]
    profile.write_text("x,r\n" + "".join(f"{x},{2e-4 * (x % 1.3)}\n" for x in xs))
    want = cli_json("simulate", "--json", "--rail-profile", profile)
    got = tipoff.simulate(rail_profile=profile)
    assert deep_same(got, want)
    assert got != tipoff.simulate()


def test_history_is_the_clis_out_csv(cli, tmp_path):
    out = tmp_path / "history.csv"
    cli("simulate", "--set", "L=9", "--motor", MOTORS[0], "--out", out)
    got = tipoff.simulate(L=9, motor=MOTORS[0], history=True)
    table = read_csv_exact(out)
    history = got.pop("history")
    assert list(history.columns) == list(table)
    assert len(history) == len(table["t"]) == got["steps"] + 2
    assert_columns_equal(history, table, list(table))
    assert deep_same(got, tipoff.simulate(L=9, motor=MOTORS[0]))
    assert set(history["phase"]) == {"two_shoe", "tip_off"}
