"""parastiff: stiffness analysis of the Tripteron parallel manipulator.

The 6×6 Cartesian stiffness matrix ``K``, platform deflections and worst-case deflections
by Virtual Joint Modelling (``method="vjm"``) and Matrix Structural Analysis
(``method="msa"``), at one pose or vectorised over many, computed by a Rust core in parallel
with the GIL released.

Conventions (SI units throughout): platform points ``(x, y, z)`` in m, global frame (origin
at the foot of leg Z, workspace the cube ``[0, 1]³``); twists ``[dx, dy, dz, rx, ry, rz]``
(m, rad) and wrenches ``[fx, fy, fz, mx, my, mz]`` (N, N·m) in the global frame at the
platform point; ``w = K t``.

Examples
--------
>>> import numpy as np
>>> import parastiff as ps
>>> robot = ps.Tripteron()                        # the paper's robot
>>> K = robot.stiffness([0.5, 0.5, 0.5], method="vjm")
>>> K.shape
(6, 6)
>>> points = np.array([[0.5, 0.5, 0.5], [0.2, 0.7, 0.4]])
>>> robot.stiffness(points, method="msa", solver="sparse").shape
(2, 6, 6)
>>> robot.max_deflection(points, force=1000.0).shape
(2,)
>>> m, ok = robot.max_deflection([[0.5, 0.5, 0.5], [0.0, 0.0, 0.3]], on_error="nan")
>>> ok.tolist()
[True, False]
>>> m, why = robot.max_deflection([[0.5, 0.5, 0.5], [0.0, 0.0, 0.3]], on_error="status")
>>> why.tolist()                                  # the core's reason for each row
['ok', 'singular']

Errors derive from :class:`ParastiffError` (a :class:`ValueError`):
:class:`UnreachablePoseError`, :class:`SingularPoseError`, :class:`InvalidParameterError`,
:class:`SingularSystemError` and its :class:`UnheldPlatformError` (the legs do not hold the
platform, or too weakly for a derived quantity to be resolved), :class:`IllConditionedError` (a
result that failed its accuracy check), :class:`OutOfMemoryError` (also a :class:`MemoryError`:
a solve's matrices did not fit in memory) and :class:`InternalError` (a bug; please report it).
``METHODS``, ``SOLVERS`` (accepted ``method=`` / ``solver=`` names) and ``STATUSES`` (per-row
status names) come from the core's tables; ``MAX_ELEMENTS_PER_LINK`` (beam elements per link,
``elements_per_link`` and a model file's ``elements``) and ``MAX_DOF`` (joint DOF per leg) are
the core's limits.

Layers: this package is the library (maps, grids, pose status, model sources, output
folders); :mod:`parastiff.plotting` draws, :mod:`parastiff.paper` reproduces the paper and
:mod:`parastiff.cli` is the command line, which nothing else imports.
"""

# No ``from __future__ import annotations`` here: it would bind ``annotations`` in this
# namespace (every public name is in ``__all__`` or a submodule).
from ._errors import (
    IllConditionedError,
    InternalError,
    InvalidModelError,
    InvalidParameterError,
    OutOfMemoryError,
    ParastiffError,
    SingularPoseError,
    SingularSystemError,
    UnheldPlatformError,
    UnreachablePoseError,
)
from ._parastiff import (
    MAX_DOF,
    MAX_ELEMENTS_PER_LINK,
    METHODS,
    SOLVERS,
    STATUSES,
    Mechanism,
    Model,
    Tripteron,
    __version__,
    rpy_matrix,
)
from .grids import Grid, grid, paper_grid
from .map_result import DeflectionMap
from .maps import deflection_map, map_matrices, worst_case_map
from .pose_status import pose_flags
from .tripteron import LEGS

__all__ = [
    "LEGS",
    "MAX_DOF",
    "MAX_ELEMENTS_PER_LINK",
    "METHODS",
    "SOLVERS",
    "STATUSES",
    "DeflectionMap",
    "Grid",
    "IllConditionedError",
    "InternalError",
    "InvalidModelError",
    "InvalidParameterError",
    "Mechanism",
    "Model",
    "OutOfMemoryError",
    "ParastiffError",
    "SingularPoseError",
    "SingularSystemError",
    "Tripteron",
    "UnheldPlatformError",
    "UnreachablePoseError",
    "__version__",
    "deflection_map",
    "grid",
    "map_matrices",
    "paper_grid",
    "pose_flags",
    "rpy_matrix",
    "worst_case_map",
]
