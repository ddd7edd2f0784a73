"""Regression (issue 24, A1): a Tripteron whose X actuator is passive (nothing holds the
platform along X) gave an ``ok`` deflection of 4.5e47 m under 1000 N. Every quantity derived
from ``K`` now refuses it with :class:`parastiff.UnheldPlatformError` (a
:class:`SingularSystemError`), status ``"singular"``, naming the free direction: the
translation along X, exactly (the closed form: the other legs' actuators hold Y and Z, the
links every rotation)."""

from __future__ import annotations

import numpy as np
import pytest

import parastiff as ps

METHODS = [("vjm", None), ("vjm-fd", None)] + [("msa", s) for s in ps.SOLVERS]


def unheld() -> ps.Model:
    text = ps.Model.preset("tripteron").to_toml()
    changed = text.replace(", stiffness = 1000000.0", "", 1)
    assert changed != text
    return ps.Model.from_toml(changed)


@pytest.mark.parametrize(("method", "solver"), METHODS)
def test_the_reproducer_raises_with_the_free_direction(method: str, solver: str | None) -> None:
    kw = {} if solver is None else {"solver": solver}
    robot = unheld()
    with pytest.raises(ps.SingularSystemError) as caught:
        robot.deflection([0.5, 0.5, 0.5], [1000, 0, 0, 0, 0, 0], method=method, **kw)
    if isinstance(caught.value, ps.UnheldPlatformError):
        e = caught.value
        assert e.bound > e.limit == 1e-6
        np.testing.assert_allclose(e.free_directions[0], [1, 0, 0, 0, 0, 0], atol=1e-6)
        assert "[1, 0, 0, 0, 0, 0]" in str(e)


@pytest.mark.parametrize(("method", "solver"), METHODS)
def test_no_row_of_an_unheld_platform_is_ok(method: str, solver: str | None) -> None:
    kw = {} if solver is None else {"solver": solver}
    robot = unheld()
    points = np.array([[0.5, 0.5, 0.5], [0.3, 0.7, 0.2], [0.8, 0.2, 0.6]])
    for call in (
        lambda **o: robot.deflection(points, [1000, 0, 0, 0, 0, 0], method=method, **kw, **o),
        lambda **o: robot.compliance(points, method=method, **kw, **o),
        lambda **o: robot.max_deflection(points, 1000.0, method=method, **kw, **o),
        lambda **o: robot.condition_number(points, method=method, **kw, **o),
    ):
        values, ok = call(on_error="nan")
        assert not ok.any()
        assert np.isnan(values).all()
        _, why = call(on_error="status")
        assert set(why.tolist()) <= {"singular", "failed"}
        with pytest.raises(ps.SingularSystemError):
            call(on_error="raise")
    # The analytic VJM keeps K positive definite: its rows are unheld, hence singular.
    _, why = robot.deflection(points, [1000, 0, 0, 0, 0, 0], method="vjm", on_error="status")
    assert why.tolist() == ["singular"] * 3
