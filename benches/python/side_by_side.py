"""parastiff against the vectorised NumPy VJM, in one run, on the same poses, per core.

Both are called from Python on the same (N, 3) array of platform points (default N = 10⁵,
uniform in [0.05, 0.95]³, seeded): ``parastiff.Tripteron().stiffness(points, method="vjm")``
and ``vjm_numpy.stiffness(points)`` (``benches/python/vjm_numpy.py``). Per core: run this
script with ``RAYON_NUM_THREADS=1`` and single-threaded BLAS (``OPENBLAS_NUM_THREADS=1``,
``OMP_NUM_THREADS=1``, ``MKL_NUM_THREADS=1``); the report does. The two are timed alternately,
``--repeats`` times each, after one warm-up call each, and the medians compared. The check:
the largest relative difference ``max |K_ps − K_np| / max |K_np|`` over all poses (per-pose
norm: the largest entry of that pose's NumPy K).

Prints one JSON object, with the environment that matters (thread variables, the BLAS
libraries and kernels that ``threadpoolctl`` reports, or why it could not). If ``parastiff``
cannot be imported: ``{"available": false, "reason": ...}``.

    RAYON_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benches/python/side_by_side.py --n 100000
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

THREAD_VARS = [
    "RAYON_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
    "OPENBLAS_CORETYPE",
    "OPENBLAS_L2_SIZE",
]


def median(xs: list[float]) -> float:
    s = sorted(xs)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def max_relative_difference(k_a, k_b) -> float:
    """``max over poses of max|K_a − K_b| / max|K_b|`` for stacks (N, 6, 6)."""
    import numpy as np

    diff = np.abs(k_a - k_b).reshape(len(k_b), -1).max(axis=1)
    scale = np.abs(k_b).reshape(len(k_b), -1).max(axis=1)
    return float((diff / scale).max())


def blas_info() -> list[dict] | str:
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        return "threadpoolctl not installed"
    keep = ("user_api", "internal_api", "version", "num_threads", "architecture", "threading_layer")
    return [{k: i.get(k) for k in keep} for i in threadpool_info()]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="number of poses")
    ap.add_argument("--repeats", type=int, default=5, help="timed calls of each")
    ap.add_argument("--seed", type=int, default=12345)
    args = ap.parse_args()

    import numpy as np

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import vjm_numpy

    try:
        import parastiff as ps

        robot = ps.Tripteron()
    except Exception as exc:
        print(json.dumps({"available": False, "reason": f"{type(exc).__name__}: {exc}"}))
        return

    points = np.random.default_rng(args.seed).uniform(0.05, 0.95, size=(args.n, 3))
    env = {v: os.environ.get(v) for v in THREAD_VARS}

    def run_ps():
        return robot.stiffness(points, method="vjm")

    def run_np():
        return vjm_numpy.stiffness(points)

    k_ps, k_np = run_ps(), run_np()  # warm-up, and the values compared
    t_ps, t_np = [], []
    for _ in range(args.repeats):
        for fn, ts in ((run_ps, t_ps), (run_np, t_np)):
            t0 = time.perf_counter()
            fn()
            ts.append(time.perf_counter() - t0)
    m_ps, m_np = median(t_ps), median(t_np)
    print(
        json.dumps(
            {
                "available": True,
                "n": args.n,
                "repeats": args.repeats,
                "env": env,
                "blas": blas_info(),
                "parastiff_version": getattr(ps, "__version__", None),
                "numpy_version": np.__version__,
                "parastiff_s": m_ps,
                "numpy_s": m_np,
                "parastiff_times_s": t_ps,
                "numpy_times_s": t_np,
                "parastiff_us_per_pose": m_ps / args.n * 1e6,
                "numpy_us_per_pose": m_np / args.n * 1e6,
                "speedup": m_np / m_ps,
                "max_rel_diff": max_relative_difference(np.asarray(k_ps), np.asarray(k_np)),
            }
        )
    )


if __name__ == "__main__":
    main()
