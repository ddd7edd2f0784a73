"""Pickling, multiprocessing, threads and the GIL."""

from __future__ import annotations

import copy
import multiprocessing
import pickle
import sys
import threading
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np

import parastiff as ps
from conftest import regular_points


def _max_deflection(robot: ps.Tripteron, points: np.ndarray) -> np.ndarray:
    return robot.max_deflection(points, force=1000.0)


def test_pickle_round_trip() -> None:
    for robot in [
        ps.Tripteron(),
        ps.Tripteron(link_lengths=(0.8, 0.78), diameter=0.1, elbow=-1, elements_per_link=2),
        ps.Tripteron(inner_diameter=0.05, singularity_tolerance=1e-4),
        ps.Tripteron(width=0.1, height=0.2, young_modulus=2.1e11, shear_modulus=8.1e10),
    ]:
        for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
            clone = pickle.loads(pickle.dumps(robot, protocol=protocol))
            assert type(clone) is ps.Tripteron
            assert clone == robot and clone.params == robot.params
            p = [0.3, 0.6, 0.4]
            np.testing.assert_array_equal(clone.stiffness(p), robot.stiffness(p))
        assert copy.copy(robot) == robot
        assert copy.deepcopy(robot) == robot


def test_through_multiprocessing() -> None:
    robot = ps.Tripteron(diameter=0.12)
    chunks = np.array_split(regular_points(200, seed=9), 4)
    # "spawn": forking a process that already runs rayon worker threads is unsafe.
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        results = list(pool.map(_max_deflection, [robot] * len(chunks), chunks))
    for chunk, result in zip(chunks, results):
        np.testing.assert_array_equal(result, robot.max_deflection(chunk, force=1000.0))


def test_batch_releases_the_gil() -> None:
    """Another Python thread keeps running while a batch of 1e5 poses is computed.

    With a huge switch interval the calling thread never hands the GIL over on its own, so
    the counter can only advance between the two reads if the batch released the GIL.
    """
    robot = ps.Tripteron()
    pts = regular_points(100_000, seed=1)
    counter = 0
    stop = threading.Event()

    def spin() -> None:
        nonlocal counter
        while not stop.is_set():
            counter += 1
            if counter % 1000 == 0:
                stop.wait(1e-4)  # blocks: lets the main thread take the GIL back

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    thread = threading.Thread(target=spin, daemon=True)
    try:
        thread.start()
        before = counter
        k = robot.stiffness(pts, method="vjm")
        after = counter
    finally:
        stop.set()
        sys.setswitchinterval(old)
        thread.join()
    assert k.shape == (100_000, 6, 6)
    assert np.isfinite(k).all()
    assert after > before


def test_threads_share_a_robot() -> None:
    robot = ps.Tripteron()
    chunks = [regular_points(2000, seed=s) for s in range(4)]
    expected = [robot.stiffness(c) for c in chunks]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda c: robot.stiffness(c), chunks))
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(e, g)
