#!/usr/bin/env python3
"""Print a digest of the exact bytes of K for every preset, method and solver at fixed poses.

A refactoring that must keep every number the same bit for bit is checked by running this
with the package built before and after it, and comparing the outputs (``diff``)::

    .venv/bin/python scripts/k_digest.py > before.txt   # with the earlier build installed
    .venv/bin/python scripts/k_digest.py > after.txt
    diff before.txt after.txt && echo identical

Each line is a mechanism (the Tripteron, both elbows, its ``to_model()`` and every shipped
preset), a method (``ps.METHODS``; ``msa`` with each of ``ps.SOLVERS``), how many of the 40
seeded poses are regular, and the first 16 hex digits of the SHA-256 of ``K`` ``(40, 6, 6)``
(NaN at irregular poses). Builds of different profiles (dev, release) may differ in the last
bits; compare builds of one profile.
"""

from __future__ import annotations

import hashlib
from typing import Any

import numpy as np

import parastiff as ps

SEED = 12345
POSES = 40


def mechanisms() -> dict[str, Any]:
    robots: dict[str, Any] = {
        "Tripteron()": ps.Tripteron(),
        "Tripteron(elbow=-1)": ps.Tripteron(elbow=-1),
        "Tripteron().to_model()": ps.Tripteron().to_model(),
    }
    for name in ps.Model.presets():
        robots[name] = ps.Model.preset(name)
    return robots


def poses(rng: np.random.Generator, label: str) -> np.ndarray:
    """Points inside the mechanism's workspace: the Tripteron's cube, or around the
    Gough–Stewart platform's home point."""
    if "gough" in label:
        return rng.uniform(-0.05, 0.05, (POSES, 3)) + np.array([0.0, 0.0, 0.8])
    return rng.uniform(0.15, 0.85, (POSES, 3))


def main() -> None:
    rng = np.random.default_rng(SEED)
    for label, robot in mechanisms().items():
        points = poses(rng, label)
        for method in ps.METHODS:
            for solver in list(ps.SOLVERS) if method == "msa" else [None]:
                kw = {} if solver is None else {"solver": solver}
                try:
                    k, ok = robot.stiffness(points, method=method, on_error="nan", **kw)
                except ps.ParastiffError as e:
                    print(f"{label} {method} {solver}: {type(e).__name__}")
                    continue
                digest = hashlib.sha256(np.ascontiguousarray(k).tobytes()).hexdigest()[:16]
                print(f"{label} {method} {solver}: regular {int(ok.sum())}/{len(ok)} {digest}")


if __name__ == "__main__":
    main()
