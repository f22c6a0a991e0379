"""params() and metrics() are the tables `tipoff params --json` prints."""

import tipoff
from conftest import deep_same


def test_the_tables_are_the_clis(cli_json):
    printed = cli_json("params", "--json")
    assert deep_same(tipoff.params(), printed["parameters"])
    assert deep_same(tipoff.metrics(), printed["metrics"])
    names = [p["name"] for p in tipoff.params()]
    assert names[:4] == ["EI", "rho_A", "xi", "L"] and len(set(names)) == len(names)
    assert tipoff.metrics()[0]["name"] == "max_pitch_rate"


def test_every_parameter_and_metric_reaches_python():
    """Table-driven: every parameter is accepted by name at its default, and every metric is a
    column of simulate_many (with the rigid run, a value)."""
    defaults = {p["name"]: p["default"] for p in tipoff.params()}
    assert tipoff.simulate(**defaults) == tipoff.simulate()
    frame = tipoff.simulate_many({k: [v] for k, v in defaults.items()}, guideway="both")
    for m in tipoff.metrics():
        assert frame[m["name"]].notna().all(), m["name"]
