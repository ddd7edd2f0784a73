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
