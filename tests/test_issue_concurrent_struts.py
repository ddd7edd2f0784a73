"""Issue 24, A2: six struts meeting at the platform point. Their rotational stiffness is the
rounding of zero moment arms (about 1e-24 N·m/rad next to 1e7 N/m), which the condition
measure of the equilibrated ``K`` cannot tell from a real one, and every method said ``ok``
for the worst case, 8× to 70× off (exact 6.57e-5 m under 1000 N, returned 5.3e-4 to
4.6e-3 m). The bound of a derived quantity now includes the rounding of the moment arms
(``verify::held::geometric_resolution``, from the mechanism's length scale): the platform is
refused as not held, naming the rotations as its free directions.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import parastiff as ps

POINT = [0.0, 0.0, 0.8]


def _hexapod(arm: float) -> ps.Model:
    """The Gough–Stewart preset with every platform joint at ``arm`` times its own place."""
    text = ps.Model.preset("gough-stewart").to_toml()

    def shrink(m: re.Match[str]) -> str:
        xyz = [float(v) * arm for v in m.group(1).split(",")]
        return "attach = { xyz = [" + ", ".join(repr(v) for v in xyz) + "]"

    return ps.Model.from_toml(re.sub(r"attach = \{ xyz = \[([^\]]*)\]", shrink, text))


@pytest.mark.parametrize("method", ["vjm", "msa", "msa-dense"])
def test_concurrent_struts_are_not_held_in_rotation(method: str) -> None:
    robot = _hexapod(0.0)
    k = robot.stiffness(POINT, method)  # K itself is returned: it is right entry by entry
    assert np.abs(k[3:, 3:]).max() < 1e-12 * np.abs(k[:3, :3]).max()
    for call in (
        lambda: robot.max_deflection(POINT, 1000.0, method),
        lambda: robot.deflection(POINT, [1000.0, 0, 0, 0, 0, 0], method),
        lambda: robot.compliance(POINT, method),
    ):
        with pytest.raises(ps.UnheldPlatformError) as e:
            call()
        free = np.array(e.value.free_directions)
        assert free.shape[1] == 6 and len(free) >= 1
        # The free directions are rotations (about the platform point), not translations.
        assert np.abs(free[:, :3]).max() < 1e-6
    _, status = robot.max_deflection([POINT, POINT], 1000.0, method, on_error="status")
    assert status.tolist() == ["singular", "singular"]


def test_struts_whose_arms_are_small_but_real_are_held() -> None:
    """Arms 1e-3 of the preset's (0.3 mm) are far above their rounding: the worst case is
    returned, and it is the one LAPACK's inverse of the same ``K`` gives (to its bound).
    (It tends to 2.6e-4 m as the arms shrink, not to the 6.6e-5 m of ``K_tt⁻¹`` at exactly
    concurrent struts: the limit is not the concurrent mechanism, which is why that one is
    refused rather than given either number.)"""
    for arm in (1e-2, 1e-3):
        near = _hexapod(arm)
        k = near.stiffness(POINT)
        worst = near.max_deflection(POINT, 1000.0)
        c_tt = np.linalg.inv(k)[:3, :3]
        reference = 1000.0 * np.linalg.eigvalsh(0.5 * (c_tt + c_tt.T)).max()
        assert abs(worst - reference) <= 1e-8 * reference, (arm, worst, reference)
