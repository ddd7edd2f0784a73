"""Python-side throughput of ``parastiff.Tripteron.stiffness`` on a batch for every method and
solver of the core's table (``ps.METHODS``, ``ps.SOLVERS``), and the speed-up of two Python
threads calling it concurrently (the binding releases the GIL).

Prints one JSON object.  ``{"available": false, "reason": ...}`` if ``parastiff`` cannot be
imported.  Run under ``RAYON_NUM_THREADS=1`` to see the GIL effect alone (each call then runs
on one core, so two threads can only overlap if the GIL is released).

    python benches/python/py_bindings.py --n 100000
"""

from __future__ import annotations

import argparse
import json
import os
import threading
import time


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    times.sort()
    return times[len(times) // 2]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    try:
        import numpy as np

        import parastiff as ps

        robot = ps.Tripteron()
    except Exception as exc:
        print(json.dumps({"available": False, "reason": f"{type(exc).__name__}: {exc}"}))
        return

    rng = np.random.default_rng(12345)
    points = rng.uniform(0.05, 0.95, size=(args.n, 3))
    # Every method of the core's name table, and "msa" with each solver. The slow paths (the
    # dense/sparse LU, finite-difference VJM: > 20 us per pose in the warm-up) run on 1 % of
    # the batch; "n" in the output says how many poses were timed.
    cases = [(m, {"method": m}) for m in ps.METHODS if m != "msa"]
    cases += [(f"msa/{s}", {"method": "msa", "solver": s}) for s in ps.SOLVERS]
    cases.insert(1, ("msa (default solver)", {"method": "msa"}))
    out = {
        "available": True,
        "n": args.n,
        "rayon_num_threads": os.environ.get("RAYON_NUM_THREADS"),
        "version": getattr(ps, "__version__", None),
        "methods": {},
    }
    for name, kw in cases:
        try:
            robot.stiffness(points[:1000], **kw)  # warm-up (and feature check)
            slow = _median_time(lambda kw=kw: robot.stiffness(points[:1000], **kw), 3) > 20e-3
        except Exception as exc:
            out["methods"][name] = {"error": f"{type(exc).__name__}: {exc}"}
            continue
        pts = points[: max(1, args.n // 100)] if slow else points
        one = _median_time(lambda kw=kw, pts=pts: robot.stiffness(pts, **kw), args.repeats)

        def two_threads(kw=kw, pts=pts) -> None:
            ts = [
                threading.Thread(target=robot.stiffness, args=(pts,), kwargs=kw)
                for _ in range(2)
            ]
            for t in ts:
                t.start()
            for t in ts:
                t.join()

        two = _median_time(two_threads, max(3, args.repeats // 2))
        out["methods"][name] = {
            "n": len(pts),
            "one_call_s": one,
            "poses_per_s": len(pts) / one,
            "two_threads_s": two,
            # Two calls' worth of work in `two` seconds, vs one call in `one` seconds.
            "two_thread_speedup": 2.0 * one / two,
        }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
