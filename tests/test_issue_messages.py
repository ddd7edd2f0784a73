"""Issue 24, E: messages that misreported the value they refused.

Before: a 0-d point was reported as shape ``(1,)`` (``numpy.ascontiguousarray`` makes a 0-d
array 1-d), an infinite orientation entry as ``NaN``, and a ``1e200`` m link as
``length = inf`` (its norm overflowed before the check).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import parastiff as ps


@pytest.mark.parametrize("point", [np.float64(0.5), 0.5, np.array(0.5)])
def test_a_0d_point_is_reported_with_its_own_shape(point: object) -> None:
    with pytest.raises(ps.InvalidParameterError, match=r"points = \(\): must have shape") as e:
        ps.Tripteron().stiffness(point)
    assert e.value.name == "points" and e.value.value == ()


def test_an_infinite_orientation_entry_is_reported_as_itself() -> None:
    orientation = np.eye(3)
    orientation[1, 2] = -np.inf
    with pytest.raises(ps.InvalidParameterError, match="orientation = -inf: must be finite") as e:
        ps.Model.preset("tripteron").stiffness([0.5, 0.5, 0.5], orientation=orientation)
    assert e.value.value == -np.inf


def test_a_link_too_long_for_its_norm_is_reported_with_its_length() -> None:
    text = ps.Model.preset("tripteron").to_toml()
    text = re.sub(r"link = \[[^\]]*\]", "link = [1e200, 0.0, 0.0]", text, count=1)
    with pytest.raises(ps.InvalidModelError, match=r"length = 1e200\b") as e:
        ps.Model.from_toml(text)
    assert "inf" not in str(e.value)


def test_show_refuses_a_scale_that_cannot_be_drawn(tmp_path, capsys) -> None:
    """``show --scale 1e308`` printed 11 lines of matplotlib warnings ending in "Singular
    matrix"; now one line names the scale and the most that is drawn."""
    from parastiff import cli

    out = tmp_path / "s.png"
    args = ["show", "--at", "0.5,0.5,0.5", "--wrench", "1000,0,0,0,0,0", "--out", str(out)]
    assert cli.main([*args, "--scale", "1e308"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "scale" in err[0] and "at most 1000" in err[0], err
    assert not out.exists()
    assert cli.main([*args, "--scale", "100"]) == 0 and out.stat().st_size > 0
