"""Shared helpers of the Python API tests."""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps

#: Interior of the workspace cube, away from the singular cube edges (docs/conventions.md).
LO, HI = 0.05, 0.95


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    """Max-norm relative difference ``max|a - b| / max|b|``."""
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def regular_points(n: int, seed: int = 0) -> np.ndarray:
    """``n`` random regular poses inside ``[LO, HI]³``, shape (n, 3)."""
    return np.random.default_rng(seed).uniform(LO, HI, size=(n, 3))


@pytest.fixture(scope="session")
def robot() -> ps.Tripteron:
    """The paper's robot."""
    return ps.Tripteron()


@pytest.fixture(scope="session")
def points() -> np.ndarray:
    """Forty regular poses."""
    return regular_points(40)
