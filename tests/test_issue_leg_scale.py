"""Issue 24, E: a leg's rigid offsets that cancel (``+1e6 m`` then ``-1e6 m``: the same
geometry) made every pose of a Gough–Stewart ``singular``, and the error blamed another leg.
The model's length scale (which divides translations in the IK's residual and singularity
measure) summed every offset's length; consecutive offsets now count by the distance they
span together, so the mechanism is judged as the one it is.
"""

from __future__ import annotations

import numpy as np

import parastiff as ps

LINK = '{ link = [0.0, 0.0, 0.45], section = "cylinder" },'


def test_cancelling_offsets_change_nothing() -> None:
    plain = ps.Model.preset("gough-stewart")
    text = plain.to_toml()
    assert text.count(LINK) == 6
    padded = text.replace(
        LINK, LINK + "\n  { rigid = [0.0, 0.0, 1e6] },\n  { rigid = [0.0, 0.0, -1e6] },", 1
    )
    same = ps.Model.from_toml(padded)
    rng = np.random.default_rng(7)
    points = np.column_stack([rng.uniform(-0.1, 0.1, (20, 2)), rng.uniform(0.75, 0.9, 20)])
    np.testing.assert_array_equal(same.status(points), plain.status(points))
    assert (plain.status(points) == "ok").all()
    k_plain, k_same = plain.stiffness(points), same.stiffness(points)
    scale = np.abs(k_plain).max(axis=(1, 2))[:, None, None]
    # The same mechanism: the same K up to the rounding of the posed offsets (1e6 m · ε).
    assert np.max(np.abs(k_same - k_plain) / scale) < 1e-8
