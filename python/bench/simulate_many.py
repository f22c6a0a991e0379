"""simulate_many() against the CLI's list study of the same points, side by side.

    python python/bench/simulate_many.py [--points 2000] [--threads 2] [--rounds 5]

Each round runs `tipoff sweep` on a list study of the points (the whole command: start-up,
reading the points, the pool, writing results.csv and sweep.json) and `simulate_many` on the
same points in this process (converting them, the pool, the DataFrame), in turn; it prints
both times, their ratio, and the median ratio. The CLI is $TIPOFF_BIN or the repository's
target/release/tipoff.
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import tipoff

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=2000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    cli = os.environ.get("TIPOFF_BIN", str(REPO / "target" / "release" / "tipoff"))
    # Designs spread over design-L-d's box (a fixed seed, so every run times the same points).
    rng = np.random.default_rng(24)
    points = {
        "L": rng.uniform(6, 20, args.points).round(6),
        "d": rng.uniform(2.5, 4.6, args.points).round(6),
        "xi": rng.uniform(0.01, 0.05, args.points).round(6),
    }
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        lines = ["L,d,xi"] + [f"{a},{b},{c}" for a, b, c in zip(*points.values())]
        (tmp / "points.csv").write_text("\n".join(lines) + "\n")
        (tmp / "list.json").write_text(json.dumps({"name": "bench", "points": "points.csv"}))
        ratios = []
        print(f"{args.points} designs on {args.threads} threads; seconds per round")
        print(f"{'round':>5} {'CLI list study':>15} {'simulate_many':>14} {'ratio':>6}")
        for r in range(args.rounds):
            out = tmp / f"out-{r}"
            start = time.perf_counter()
            subprocess.run(
                [cli, "sweep", str(tmp / "list.json"), "--out", str(out), "--quiet",
                 "--threads", str(args.threads)],
                check=True,
            )
            t_cli = time.perf_counter() - start
            start = time.perf_counter()
            frame = tipoff.simulate_many(points, threads=args.threads)
            t_py = time.perf_counter() - start
            ratios.append(t_py / t_cli)
            print(f"{r:>5} {t_cli:>15.3f} {t_py:>14.3f} {t_py / t_cli:>6.3f}")
        written = np.loadtxt(out / "results.csv", delimiter=",", skiprows=1, usecols=6)
        assert (frame["max_pitch_rate"].to_numpy() == written).all(), "rows differ"
        print(f"median ratio simulate_many / CLI: {statistics.median(ratios):.3f} "
              f"(range {min(ratios):.3f}-{max(ratios):.3f}); rows equal")


if __name__ == "__main__":
    main()
