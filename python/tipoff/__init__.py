"""tipoff from Python: the engine of Chou, Cheng & Huang (2013) — a vehicle pitching as it
leaves an elastic launch guideway — called from optimisers, sensitivity tools and notebooks.

- :func:`simulate` runs one launch and returns what ``tipoff simulate --json`` prints;
- :func:`simulate_many` runs many designs on the engine's thread pool, one DataFrame row each;
- :func:`sweep` runs a spec as ``tipoff sweep`` does, into its results directory;
- :func:`params` and :func:`metrics` are the tables ``tipoff params --json`` prints.

Everything is the Rust library's: parameters, checks, files and messages. A refusal raises
:class:`TipoffError` (a ``ValueError``) with the CLI's message.
"""

from __future__ import annotations

import json
import os
import sys
import warnings
from collections.abc import Mapping
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import pandas as pd

from . import _engine
from ._engine import TipoffError

__all__ = ["simulate", "simulate_many", "sweep", "params", "metrics", "TipoffError"]

try:
    from importlib.metadata import version as _version

    __version__ = _version("tipoff")
except Exception:  # pragma: no cover - running from a source tree without metadata
    __version__ = "unknown"

PathLike = Union[str, "os.PathLike[str]"]
Progress = Union[None, bool, Callable[[int, int], Any]]


def _path(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)


def simulate(
    *,
    conventions: Optional[str] = None,
    guideway: Optional[str] = None,
    motor: Optional[PathLike] = None,
    rail_profile: Optional[PathLike] = None,
    history: bool = False,
    **params: Union[float, str],
) -> Dict[str, Any]:
    """One launch: the keys and values ``tipoff simulate --json`` prints, bit for bit.

    ``params`` are the parameters by their table names (``L=10, d=3.2``), each a number in its
    unit or text as ``--set`` takes it (``theta_E="30 deg"``, ``thrust_direction="body"``);
    the rest keep Table 1's values. ``conventions`` is ``"consistent"`` (the default) or
    ``"paper"``; ``guideway`` ``"elastic"`` (the default) or ``"rigid"``; ``motor`` a motor
    file (``FILE`` or ``FILE#NAME``: RASP ``.eng`` or a CSV thrust table), which adds the
    ``"motor"`` report; ``rail_profile`` a measured running surface (CSV of x and r).
    ``history=True`` adds ``"history"``, a DataFrame of the time history with the columns of
    ``tipoff simulate --out``. The GIL is released while the engine runs.
    """
    out = _engine.simulate(
        list(params.items()), conventions, guideway, _path(motor), _path(rail_profile), history
    )
    if history:
        out["history"] = pd.DataFrame(out["history"])
    return out


def _point_columns(points: Any) -> Tuple[List[str], List[List[Any]]]:
    """The parameter names and one list of values per name of a DataFrame or a dict."""
    if isinstance(points, pd.DataFrame):
        names = [str(c) for c in points.columns]
        return names, [points.iloc[:, k].tolist() for k in range(points.shape[1])]
    if isinstance(points, Mapping):
        names, columns = [], []
        for name, values in points.items():
            if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
                raise TypeError(
                    f"points[{name!r}] is not an array of values (one per point): {values!r}"
                )
            names.append(str(name))
            columns.append(values.tolist() if hasattr(values, "tolist") else list(values))
        return names, columns
    raise TypeError(
        "points is a pandas DataFrame or a dict of equal-length arrays of parameter values, "
        f"not {type(points).__name__}"
    )


def simulate_many(
    points: Union[pd.DataFrame, Mapping[str, Any]],
    *,
    conventions: Optional[str] = None,
    guideway: Optional[str] = None,
    motor: Optional[PathLike] = None,
    rail_profile: Optional[PathLike] = None,
    threads: Optional[int] = None,
) -> pd.DataFrame:
    """Many designs at once: a list study of ``points`` run on the engine's thread pool with
    the GIL released, its rows equal to those ``tipoff sweep`` writes for the same list.

    ``points`` is a DataFrame, or a dict of equal-length arrays, of parameter values by name
    (numbers, or text such as ``"30 deg"``); the other parameters keep Table 1's values.
    Returns one row per point, in order: the inputs (angles in radians), ``status`` (``ok``,
    ``invalid`` or ``failed``), ``reason`` (empty when ok) and every metric (NaN where the
    point has no value, or where this setup measures none: the rigid comparisons need
    ``guideway="both"``). A point out of its parameters' ranges is a row with its reason; a
    table that is no list of points (an unknown name, a value that does not read) raises
    :class:`TipoffError`. ``threads`` defaults to one per core. ``conventions``, ``guideway``
    (``"elastic"``, ``"rigid"`` or ``"both"``), ``motor`` and ``rail_profile`` are as in a spec.
    """
    names, columns = _point_columns(points)
    pairs = _engine.simulate_many(
        names, columns, conventions, guideway, _path(motor), _path(rail_profile), threads
    )
    return pd.DataFrame(dict(pairs))


class _TextProgress:
    """A one-line progress report on ``sys.stderr`` for where the CLI's bar cannot draw (a
    notebook's output)."""

    def __init__(self) -> None:
        self.shown = -1

    def __call__(self, done: int, total: int) -> None:
        percent = 100 * done // max(total, 1)
        if percent != self.shown or done == total:
            self.shown = percent
            end = "\n" if done == total else ""
            print(f"\r{done}/{total} points ({percent} %)", end=end, file=sys.stderr, flush=True)


def _progress(progress: Progress) -> Tuple[bool, Optional[Callable[[int, int], Any]]]:
    """Whether the CLI's bar may draw (it does only on a terminal), and what else reports."""
    if progress is None:
        return True, None
    if progress is False:
        return False, None
    if progress is True:
        if sys.stderr is not None and sys.stderr.isatty():
            return True, None
        return False, _TextProgress()
    if callable(progress):
        return False, progress
    raise TypeError("progress is None, True, False or a callable(done, total)")


def _json_default(o: Any) -> Any:
    if hasattr(o, "tolist"):  # numpy scalars and arrays
        return o.tolist()
    if isinstance(o, os.PathLike):
        return os.fspath(o)
    raise TypeError(f"a spec value of type {type(o).__name__} is not JSON")


# pandas before 3 reads floats to the nearest bit only when asked (3 always does, and
# deprecates asking).
_EXACT = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}


def sweep(
    spec: Union[PathLike, Mapping[str, Any]],
    *,
    out: Optional[PathLike] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    force: bool = False,
    progress: Progress = None,
    max_points: Optional[int] = None,
) -> pd.DataFrame:
    """Runs a sweep spec as ``tipoff sweep SPEC`` does and returns its results.csv, as
    ``pandas.read_csv`` reads it (an empty field, such as an ok row's reason, is NaN; every
    number to the bit).

    ``spec`` is a spec file's path or the spec itself as a dict (files it names are then
    found from the working directory). The results directory — ``out``, or
    ``results/<name>/`` — is written exactly as the CLI writes it: results.csv, sweep.json,
    the analyses and the charts. A directory already holding rows of this spec is refused
    (:class:`TipoffError`, the CLI's message) unless ``resume=True`` (keep them, run the rest)
    or ``force=True`` (start over); one holding another spec's results is always refused.
    ``progress``: ``None`` draws the CLI's bar when stderr is a terminal and nothing otherwise
    (a notebook); ``True`` reports on ``sys.stderr`` wherever it is; ``False`` never; a
    callable is called with (rows done, rows in all) after every chunk. Ctrl-C stops the sweep
    with its finished rows kept (``resume=True`` goes on from them). A sweep with failed
    points, or none valid, warns as the CLI exits 1.
    """
    if isinstance(spec, Mapping):
        text: Optional[str] = json.dumps(spec, default=_json_default)
        file = "<spec>"
    else:
        text, file = None, os.fspath(spec)
    bar, report = _progress(progress)
    path, ok, invalid, failed = _engine.sweep(
        file, text, _path(out), threads, resume, force, bar, report, max_points
    )
    if ok == 0 and invalid > 0:
        warnings.warn(
            f"no point of the grid is valid ({invalid} invalid); see the reasons in {path}",
            RuntimeWarning,
            stacklevel=2,
        )
    elif failed > 0:
        warnings.warn(
            f"{failed} points failed; see the reasons in {path}", RuntimeWarning, stacklevel=2
        )
    return pd.read_csv(path, **_EXACT)


def params() -> List[Dict[str, Any]]:
    """Every parameter, as ``tipoff params --json`` lists it (name, unit, kind, default, min,
    max, range, relation, title, description), in table order."""
    return _engine.reference()["parameters"]


def metrics() -> List[Dict[str, Any]]:
    """Every metric, as ``tipoff params --json`` lists it (name, unit, title, description,
    better, needs_rigid), in results.csv order."""
    return _engine.reference()["metrics"]
