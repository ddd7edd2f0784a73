"""``rpy_matrix`` is the core's roll-pitch-yaw rotation (no Python copy of the formula).

References: the product ``Rz(yaw) · Ry(pitch) · Rx(roll)`` of the elementary rotations written
out here, and the orientation the core itself gives a model from its ``[workspace] rpy``.
"""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps
from parastiff import _parastiff, model_source


def _rx(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


ANGLES = [(0.1, 0, 0), (0, 0.2, 0), (0, 0, 0.3), (0.3, -0.4, 1.2), (-2.5, 1.1, 3.0)]


@pytest.mark.parametrize("rpy", ANGLES)
def test_rpy_matrix_is_rz_ry_rx(rpy):
    r, p, y = rpy
    np.testing.assert_allclose(_parastiff.rpy_matrix(rpy), _rz(y) @ _ry(p) @ _rx(r), atol=2e-15)


def test_model_source_uses_the_bindings_function():
    assert model_source.rpy_matrix is _parastiff.rpy_matrix
    assert ps.rpy_matrix is _parastiff.rpy_matrix  # public, for `orientation=`
    # A positive yaw turns x towards y.
    np.testing.assert_allclose(
        model_source.rpy_matrix((0, 0, np.pi / 2)) @ [1, 0, 0], [0, 1, 0], atol=1e-15
    )


def test_it_is_the_orientation_of_a_models_workspace_rpy():
    """The Gough-Stewart platform turns with its orientation: a model whose ``[workspace] rpy``
    is ``rpy`` gives, at its default orientation, the stiffness at ``rpy_matrix(rpy)``."""
    rpy = (0.05, -0.08, 0.3)
    base = ps.Model.preset("gough-stewart")
    text = base.to_toml()
    at = text.index("[workspace]")
    head, tail = text[:at], text[at:]
    assert "rpy = [0.0, 0.0, 0.0]" in tail.split("[[legs]]")[0]
    text = head + tail.replace("rpy = [0.0, 0.0, 0.0]", f"rpy = {list(rpy)!r}", 1)
    turned = ps.Model.from_toml(text)
    assert turned.workspace["rpy"] == rpy
    p = np.array([0.0, 0.0, 0.8])
    k_default = turned.stiffness(p)
    k_given = base.stiffness(p, orientation=_parastiff.rpy_matrix(rpy))
    np.testing.assert_allclose(k_given, k_default, rtol=1e-12, atol=1e-12 * np.abs(k_default).max())
    # ... and the orientation matters here (so the comparison above can fail).
    assert np.abs(base.stiffness(p) - k_default).max() > 1e-6 * np.abs(k_default).max()


@pytest.mark.parametrize("bad", [(0.0, np.nan, 0.0), (np.inf, 0, 0), (0, 0), [[0, 0, 0]], "abc"])
def test_bad_angles_are_invalid_parameters(bad):
    with pytest.raises(ps.InvalidParameterError) as e:
        _parastiff.rpy_matrix(bad)
    assert e.value.name == "rpy"
