"""The built-in Tripteron's defaults: its parameters as the core reports them, its legs, its region.

One source for what the command line's help, its robot options, the paper's summary and the
maps say about the paper's robot: the defaults are read from the core
(``Tripteron().params``), never written again in Python.

Example
-------
>>> from parastiff.tripteron import TRIPTERON_DEFAULTS, TRIPTERON_REGION
>>> TRIPTERON_DEFAULTS["link_lengths"], TRIPTERON_DEFAULTS["young_modulus"]
((0.75, 0.75), 70000000000.0)
>>> TRIPTERON_REGION
((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from ._parastiff import Tripteron

__all__ = ["LEGS", "SOLID_SECTION_KEYWORDS", "TRIPTERON_DEFAULTS", "TRIPTERON_REGION"]

#: The legs of the Tripteron, in the order of ``inverse_kinematics`` rows (and of the core's
#: checks).
LEGS: tuple[str, str, str] = ("X", "Y", "Z")

#: The keyword arguments of ``parastiff.Tripteron`` with their defaults (the paper's robot),
#: SI units, in the core's order: what ``Tripteron().params`` reports (read-only).
TRIPTERON_DEFAULTS: Mapping[str, Any] = MappingProxyType(Tripteron().params)

#: The cross-section keywords besides the solid section's ``diameter``.
_OTHER_SECTIONS = ("section", "inner_diameter", "width", "height")

#: The keywords of a Tripteron with the paper's solid circular section, in the core's order:
#: the robot options of the command line and the parameters the paper's summary records.
SOLID_SECTION_KEYWORDS: tuple[str, ...] = tuple(
    k for k in TRIPTERON_DEFAULTS if k not in _OTHER_SECTIONS
)

#: The Tripteron's workspace, the 1 m cube ``(lo, hi)`` in m (``docs/conventions.md``, "Frames,
#: twists, wrenches, K"): the region of its maps.
TRIPTERON_REGION: tuple[tuple[float, float, float], tuple[float, float, float]] = (
    (0.0, 0.0, 0.0),
    (1.0, 1.0, 1.0),
)
