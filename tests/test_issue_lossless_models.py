"""Regression (issue 23, item 6): ``Model.from_toml(m.to_toml()) == m`` was False for
``Tripteron().to_model()`` (its text was re-derived from compiled rigidities and frames, K
differed by 1 ulp), and pickling went through the same lossy text. Now every preset and every
``to_model()`` round-trips through its text and through pickle: equal, with K bit for bit."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import parastiff as ps

ODD = {
    "link_lengths": (0.7310000000000001, 0.6930000000000001),
    "young_modulus": 6.9e10 + 1,
    "shear_modulus": 2.6e10 / 3,
    "actuator_stiffness": 1e6 / 3,
    "elbow": -1,
    "elements_per_link": 3,
    "singularity_tolerance": 1.1e-6,
}
ROBOTS = {
    "default": {},
    "solid": {**ODD, "section": "solid", "diameter": 0.1234567},
    "hollow": {**ODD, "section": "hollow", "diameter": 0.1234567, "inner_diameter": 0.1 / 3},
    "rectangle": {**ODD, "section": "rectangle", "width": 0.07, "height": 0.1 / 7, "elbow": 1},
}
MODELS = [(f"preset {n}", lambda n=n: ps.Model.preset(n)) for n in ps.Model.presets()] + [
    (f"tripteron {n}", lambda kw=kw: ps.Tripteron(**kw).to_model()) for n, kw in ROBOTS.items()
]
METHODS = [("vjm", None)] + [("msa", s) for s in ("auto", "dense", "sparse", "chain")]


def _poses(m: ps.Model) -> np.ndarray:
    """20 fixed regular poses inside the model's box (the unit cube without one)."""
    ws = m.workspace
    lo, hi = (np.zeros(3), np.ones(3)) if ws is None else (np.array(ws["min"]), np.array(ws["max"]))
    t = np.array([0.25, 0.4, 0.5, 0.6, 0.75])
    i = np.arange(20)
    f = np.stack([t[i % 5], t[(i // 5 + i) % 5], t[(3 * i + 1) % 5]], axis=1)
    return lo + f * (hi - lo)


def _same_stiffness(a: ps.Model, b: ps.Model) -> None:
    pts = _poses(a)
    for method, solver in METHODS:
        ka, kb = a.stiffness(pts, method, solver=solver), b.stiffness(pts, method, solver=solver)
        assert ka.shape == (20, 6, 6)
        assert np.array_equal(ka, kb), (method, solver)
        # bit for bit, signed zeros too
        assert ka.tobytes() == kb.tobytes(), (method, solver)


@pytest.mark.parametrize(("name", "make"), MODELS, ids=[n for n, _ in MODELS])
def test_the_text_round_trip_is_lossless(name: str, make) -> None:
    m = make()
    text = m.to_toml()
    again = ps.Model.from_toml(text)
    assert again == m, name
    assert again.to_toml() == text
    _same_stiffness(m, again)


@pytest.mark.parametrize(("name", "make"), MODELS, ids=[n for n, _ in MODELS])
def test_the_pickle_round_trip_is_lossless(name: str, make) -> None:
    m = make()
    again = pickle.loads(pickle.dumps(m))
    assert again == m and hash(again) == hash(m), name
    assert again.to_toml() == m.to_toml()
    _same_stiffness(m, again)


def test_to_model_writes_the_parameters_as_given() -> None:
    text = ps.Tripteron(**ROBOTS["solid"]).to_model().to_toml()
    for value in ("0.7310000000000001", "0.6930000000000001", "0.1234567", "69000000001.0"):
        assert value in text
