"""Python's batch call against the same work in Rust, alternately, in the same minutes.

``parastiff.Tripteron().stiffness(points, method="vjm")`` on ``--n`` points (uniform in
[0.05, 0.95]³, seeded) against ``big_map --poses N --chunk N --quantity stiffness`` (the
same ``batch::stiffness`` on N points of the bench LCG, the same cube, timed inside the
process around the batch call only), both on the default thread pool. Each of ``--rounds``
rounds times one Python call (the median of three) and then one ``big_map`` run, so that a
drift of the host's speed, which on a shared VM moves rates by tens of per cent from minute to
minute, reaches both alike; the figures are the medians over rounds and the median of the
rounds' own ratios.

Prints one JSON object; ``{"available": false, "reason": ...}`` if ``parastiff`` cannot be
imported or ``big_map`` cannot run.

    python benches/python/py_vs_rust.py --big-map target/release/big_map --n 100000
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

# Run as a script, this file's directory is already on the path; imported (tests), make sure.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from side_by_side import median  # one median for both scripts


def python_call_s(robot, points) -> float:
    """The median of three timed ``robot.stiffness`` calls on ``points``, in seconds."""
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        robot.stiffness(points, method="vjm")
        times.append(time.perf_counter() - t0)
    return median(times)


def rust_call_s(big_map: str, n: int) -> float:
    """``big_map``'s own time of its one ``batch::stiffness`` call on ``n`` poses, in seconds."""
    cmd = [big_map, "--poses", str(n), "--chunk", str(n), "--quantity", "stiffness"]
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return float(json.loads(p.stdout.strip().splitlines()[-1])["map_s"])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--big-map", required=True, help="path of the big_map binary")
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    try:
        import numpy as np

        import parastiff as ps

        robot = ps.Tripteron()
        points = np.random.default_rng(12345).uniform(0.05, 0.95, size=(args.n, 3))
        robot.stiffness(points, method="vjm")  # warm-up: pool started, pages touched
        rust_call_s(args.big_map, args.n)
    except Exception as exc:
        print(json.dumps({"available": False, "reason": f"{type(exc).__name__}: {exc}"}))
        return
    py, rust = [], []
    for _ in range(args.rounds):
        py.append(python_call_s(robot, points))
        rust.append(rust_call_s(args.big_map, args.n))
    print(
        json.dumps(
            {
                "available": True,
                "n": args.n,
                "rounds": args.rounds,
                "python_s": py,
                "rust_s": rust,
                "python_poses_per_s": args.n / median(py),
                "rust_poses_per_s": args.n / median(rust),
                # Python's rate over Rust's: the time ratio, round by round.
                "ratio": median([r / p for p, r in zip(py, rust, strict=True)]),
            }
        )
    )


if __name__ == "__main__":
    main()
