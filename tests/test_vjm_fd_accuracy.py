"""The accuracy docs/conventions.md states for ``method="vjm-fd"``: within 1e-9 relative of
analytic VJM (an independent formulation of the same Jacobians) over each shipped
mechanism's workspace."""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps


def _robots():
    yield "Tripteron()", ps.Tripteron(), ps.grid(6).points
    for name in ps.Model.presets():
        model = ps.Model.preset(name)
        w = model.workspace
        assert w is not None
        yield name, model, ps.Grid.cube(4, lo=w["min"], hi=w["max"]).points


@pytest.mark.parametrize(("name", "robot", "points"), list(_robots()), ids=lambda v: str(v)[:20])
def test_vjm_fd_is_within_1e_9_of_analytic_vjm(name, robot, points) -> None:
    exact, ok = robot.stiffness(points, "vjm", on_error="nan")
    fd, ok_fd = robot.stiffness(points, "vjm-fd", on_error="nan")
    np.testing.assert_array_equal(ok, ok_fd)
    assert ok.sum() >= 0.5 * ok.size, name
    scale = np.abs(exact[ok]).max(axis=(1, 2))
    error = np.abs(fd[ok] - exact[ok]).max(axis=(1, 2)) / scale
    assert error.max() < 1e-9, (name, error.max())
    assert error.max() > 1e-14  # differences, not the analytic Jacobians again
