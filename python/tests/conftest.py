"""Shared fixtures: the repository, the `tipoff` CLI the package is compared with, and reading
the CLI's CSV files exactly (every number through float(), an empty field NaN)."""

import csv
import json
import math
import os
import subprocess
from pathlib import Path

import pytest

import tipoff

REPO = Path(__file__).resolve().parents[2]

# The tests run against the installed package, never the source tree's (which has no engine).
assert not Path(tipoff.__file__).resolve().is_relative_to(REPO / "python"), tipoff.__file__


def _cli_path() -> Path:
    """$TIPOFF_BIN, or the repository's release binary (built if missing)."""
    given = os.environ.get("TIPOFF_BIN")
    if given:
        path = Path(given)
        assert path.is_file(), f"TIPOFF_BIN={given} is not a file"
        return path
    path = REPO / "target" / "release" / "tipoff"
    if not path.is_file():
        subprocess.run(["cargo", "build", "--release", "--bin", "tipoff"], cwd=REPO, check=True)
    return path


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cli():
    """Runs `tipoff ARGS...` and returns its stdout; a non-zero exit fails the test."""
    path = _cli_path()

    def run(*args, cwd=None):
        done = subprocess.run(
            [str(path), *map(str, args)], cwd=cwd, capture_output=True, text=True
        )
        assert done.returncode == 0, f"tipoff {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


@pytest.fixture(scope="session")
def cli_error():
    """Runs `tipoff ARGS...`, which must fail, and returns its message (stderr without
    `error: `)."""
    path = _cli_path()

    def run(*args):
        done = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        assert done.returncode != 0, f"tipoff {' '.join(map(str, args))} succeeded"
        return done.stderr.strip().removeprefix("error: ")

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args, **kw: json.loads(cli(*args, **kw))


def read_csv_exact(path):
    """A CSV file as {column: [values]}: numbers exactly as written (float()), an empty field
    NaN, other text as it is."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out = {}
    for k, name in enumerate(header):
        fields = [r[k] for r in body]
        try:
            out[name] = [math.nan if f == "" else float(f) for f in fields]
        except ValueError:
            out[name] = fields
    return out


def same(a, b) -> bool:
    """Equal bit for bit (float.hex tells -0.0 from 0.0), NaN equal to NaN (an empty CSV field
    against a missing value)."""
    if isinstance(a, float) and isinstance(b, float):
        return a.hex() == b.hex() or (math.isnan(a) and math.isnan(b))
    return type(a) is type(b) and a == b


def deep_same(a, b) -> bool:
    """[`same`] through dicts and lists, keys in the same order."""
    if isinstance(a, dict) and isinstance(b, dict):
        return list(a) == list(b) and all(deep_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(deep_same(x, y) for x, y in zip(a, b))
    return same(a, b)


def assert_columns_equal(frame, table, columns):
    """Every value of `columns` in the DataFrame `frame` equals the CLI's `table` exactly."""
    for name in columns:
        got = frame[name].tolist()
        want = table[name]
        assert len(got) == len(want), name
        for i, (g, w) in enumerate(zip(got, want)):
            if isinstance(w, float):
                g = float(g)
            assert same(g, w), f"{name}[{i}]: {g!r} != {w!r}"
