"""Type stubs of the compiled half of the package (python/src/): the public API is tipoff's."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

class TipoffError(ValueError):
    """A refusal of tipoff's, with the CLI's message."""

def reference() -> Dict[str, List[Dict[str, Any]]]: ...
def simulate(
    params: Sequence[Tuple[str, Any]],
    conventions: Optional[str] = None,
    guideway: Optional[str] = None,
    motor: Optional[str] = None,
    rail_profile: Optional[str] = None,
    history: bool = False,
) -> Dict[str, Any]: ...
def _time_library(
    params: Sequence[Tuple[str, Any]], repeat: int, guideway: Optional[str] = None
) -> float: ...
def simulate_many(
    names: List[str],
    columns: List[List[Any]],
    conventions: Optional[str] = None,
    guideway: Optional[str] = None,
    motor: Optional[str] = None,
    rail_profile: Optional[str] = None,
    threads: Optional[int] = None,
) -> List[Tuple[str, List[Any]]]: ...
def sweep(
    spec_file: str,
    spec_text: Optional[str] = None,
    out: Optional[str] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    force: bool = False,
    bar: bool = True,
    progress: Optional[Callable[[int, int], Any]] = None,
    max_points: Optional[int] = None,
) -> Tuple[str, int, int, int]: ...
