"""A batch in a ``fork()``ed child returns, with the parent's numbers (issue 24, C1).

What broke: after any parallel batch (≥ 100 poses) in the parent, a forked child's next batch
never returned and ignored Ctrl-C: rayon's global pool is copied by ``fork()`` without its
threads. The child now runs its batches in a pool of its own. Each scenario runs in a fresh
interpreter with a timeout, so a regression fails here instead of hanging the suite.
"""

from __future__ import annotations

import multiprocessing
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(
    "fork" not in multiprocessing.get_all_start_methods(), reason="needs fork"
)

SCENARIO = """
import multiprocessing as mp
import numpy as np
import parastiff as ps

def child_stiffness(points):
    return ps.Tripteron().stiffness(points, method="{method}")

if __name__ == "__main__":
    points = np.random.default_rng(1).uniform(0.2, 0.8, (2000, 3))
    robot = ps.Tripteron()
    parent = robot.stiffness(points, method="{method}")  # starts rayon's pool in the parent
    with mp.get_context("fork").Pool(2) as pool:
        children = pool.map(child_stiffness, [points, points[::-1]])
    assert np.array_equal(children[0], parent), "the child's numbers differ"
    assert np.array_equal(children[1], parent[::-1]), "the child's numbers differ"
    print("ok")
"""


@pytest.mark.parametrize("method", ["vjm", "msa"])
def test_a_forked_childs_batch_returns_the_parents_numbers(tmp_path, method):
    script = tmp_path / "scenario.py"
    script.write_text(textwrap.dedent(SCENARIO.format(method=method)))
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"
