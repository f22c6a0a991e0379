"""What a simulate() call costs beyond the simulation itself.

    python python/bench/overhead.py [--calls 300] [--rounds 7]

Each round times `calls` calls of tipoff.simulate() and, in turn, the same runs through the
library alone (tipoff._engine._time_library: the Rust call in a Rust loop, no Python), and
prints the time per call of both and their difference: the binding's overhead (turning the
keywords into parameters, releasing the GIL, the result into a dict). Two runs: Table 1 at the
default N = 24 (about 0.8 ms), and a rigid guideway at dt = 1e-3 (tens of microseconds), where
the difference is not lost in the noise of a longer run. Medians over rounds.
"""

import argparse
import statistics
import time

import tipoff
from tipoff import _engine

CASES = {
    "Table 1, elastic, N = 24": ({}, None),
    "rigid guideway, dt = 1e-3": ({"dt": 1e-3}, "rigid"),
    "rigid, dt = 1e-3, 3 keywords with an angle in degrees": (
        {"dt": 1e-3, "L": 10.0, "theta_E": "30 deg"}, "rigid"),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=300)
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    for name, (params, guideway) in CASES.items():
        py, lib = [], []
        kwargs = dict(params, **({"guideway": guideway} if guideway else {}))
        for _ in range(args.rounds):
            start = time.perf_counter()
            for _ in range(args.calls):
                tipoff.simulate(**kwargs)
            py.append((time.perf_counter() - start) / args.calls)
            lib.append(_engine._time_library(list(params.items()), args.calls, guideway)
                       / args.calls)
        diffs = [p - q for p, q in zip(py, lib)]
        print(f"{name}: simulate() {statistics.median(py) * 1e6:.1f} us, library "
              f"{statistics.median(lib) * 1e6:.1f} us, overhead {statistics.median(diffs) * 1e6:.1f} us "
              f"(rounds {min(diffs) * 1e6:.1f} to {max(diffs) * 1e6:.1f})")


if __name__ == "__main__":
    main()
